#!/usr/bin/python3
"""hoil-dagger-plot: what a policy on each view imitates, from runs of hoil-dagger.

  hoil_dagger_plot.py DIR [DIR ...] --out dagger.png

reads each DIR/summary.json and DIR/metrics.csv, written by `hoil-dagger ... --out DIR`, and draws
the student's evaluation return against the DAgger iteration: the mean over the runs of each view,
with a band of one sample standard deviation where a view has several runs (seeds), and the
expert's return on the same episodes as a line. It prints a Markdown table of the final and best
returns by view. A missing or malformed file, or runs of different tasks, stop it with a message
(exit status 2). Needs Debian's python3-matplotlib and python3-numpy (/usr/bin/python3).
"""
import argparse
import json
import sys
from collections import defaultdict
from pathlib import Path

from hoil_plot import InputError, band, mean_pm_std, read_table, save

METRIC_COLUMNS = ["iteration", "pairs", "loss", "eval_return_mean"]
SUMMARY_FIELDS = ["task", "view", "seed", "expert_return_mean", "final_return_mean", "best_return_mean"]
NUMBER_FIELDS = ["expert_return_mean", "final_return_mean", "best_return_mean"]
VIEW_NAMES = {"full": "full observation", "expert": "O_E", "learner": "O_L"}


def read_run(folder):
    path = folder / "summary.json"
    try:
        summary = json.loads(path.read_text())
    except FileNotFoundError:
        raise InputError(f"{path}: no such file (run hoil-dagger --out {folder} first)")
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: not JSON ({e})")
    missing = [f for f in SUMMARY_FIELDS if not isinstance(summary, dict) or f not in summary]
    if missing:
        raise InputError(f"{path}: missing field(s) {', '.join(missing)}; not a summary of hoil-dagger")
    for field in NUMBER_FIELDS:
        value = summary[field]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"{path}: field '{field}' is {json.dumps(value)}, not a number")
    rows = read_table(folder / "metrics.csv", METRIC_COLUMNS, METRIC_COLUMNS, METRIC_COLUMNS, made_by="hoil-dagger")
    return summary, rows


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("dirs", type=Path, nargs="+", help="output folders of hoil-dagger")
    p.add_argument("--out", type=Path, required=True, help="the PNG file")
    a = p.parse_args()
    try:
        if a.out.suffix.lower() != ".png":
            raise InputError(f"--out '{a.out}': expected a .png file name")
        folders = [d.resolve() for d in a.dirs]
        for k, folder in enumerate(folders):
            if folder in folders[:k]:
                raise InputError(f"'{a.dirs[k]}' is given twice (it would count as two runs)")
        runs = [read_run(d) for d in a.dirs]
        tasks = sorted({s["task"] for s, _ in runs})
        if len(tasks) > 1:
            raise InputError(f"the runs are of different tasks ({', '.join(tasks)}); plot one task at a time")
    except InputError as e:
        print(f"hoil-dagger-plot: {e}", file=sys.stderr)
        return 2
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    by_view = defaultdict(list)
    for summary, rows in runs:
        by_view[summary["view"]].append((summary, rows))
    fig, ax = plt.subplots(figsize=(7, 4))
    lines = ["| student's view | runs | final return | best return | share of the expert (final) |", "|---|---|---|---|---|"]
    for view, group in sorted(by_view.items()):
        per_seed = {k: ([r["iteration"] for r in rows], [r["eval_return_mean"] for r in rows])
                    for k, (_, rows) in enumerate(group)}
        grid, mean, spread = band(np, per_seed)
        label = VIEW_NAMES.get(view, view)
        ax.plot(grid, mean, label=f"{label} ({len(group)} runs)")
        ax.fill_between(grid, mean - spread, mean + spread, alpha=0.2)
        finals = [s["final_return_mean"] for s, _ in group]
        expert = sum(s["expert_return_mean"] for s, _ in group) / len(group)
        share = f"{100 * sum(finals) / len(finals) / expert:.0f}%" if expert > 0 else "n/a"
        lines.append(f"| {label} | {len(group)} | {mean_pm_std(finals)} | "
                     f"{mean_pm_std([s['best_return_mean'] for s, _ in group])} | {share} |")
    experts = [s["expert_return_mean"] for s, _ in runs]
    ax.axhline(sum(experts) / len(experts), color="black", linestyle="--", label="expert")
    ax.set_xlabel("DAgger iteration (0: cloning the expert's own episodes)")
    ax.set_ylabel("evaluation return")
    ax.set_title(f"{tasks[0]}: DAgger with the expert as teacher, by the student's view")
    ax.legend(fontsize="small")
    try:
        a.out.parent.mkdir(parents=True, exist_ok=True)
        save(plt, fig, a.out, [])
    except OSError as e:
        print(f"hoil-dagger-plot: --out '{a.out}': cannot be written ({e.strerror})", file=sys.stderr)
        return 2
    print("\n".join(lines))
    print(f"hoil-dagger-plot: wrote {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
