#!/usr/bin/python3
"""hoil-plot: figures and a table from a hoil-sweep results tree.

  hoil_plot.py --results results [--out results/plots]

reads RESULTS/results.csv (one row per run) and RESULTS/curves.csv (every evaluation of every
run), both written by hoil_sweep.py, and writes PNG files into --out:
  curves-TASK-budget-B.png  eval return against env steps, mean +- sample std over seeds per algorithm
                            (paper figure 4), with the expert's and pi_1's returns as lines;
  budget-TASK.png           final return against the query budget ratio per algorithm, when the
                            sweep has more than one budget (appendix, budget figure);
  hon-TASK-ALGO.png         Accuracy_H/O/N and Ratio_H/O/N against env steps, mean over seeds, for
                            the algorithms that log them (appendix, H/O/N figure);
  ppo-TASK-budget-B.png     PPO's approx_kl and clip_fraction in the update before each evaluation
                            against env steps, mean over seeds, for the algorithms whose pi_2 PPO
                            updates (how far each update moved the policy);
  tsne-TASK.png             a t-SNE of the O_E view of the demonstrations against pi_1's initial
                            data and against each algorithm's final pi_2 (paper figures 5 and 6;
                            hoil_tsne.py), from the task's work folder and each algorithm's first
                            finished cell (lowest budget, lowest seed) that wrote occupancy.h5;
                            --tsne-points 0 leaves it out.
It prints the results as a Markdown table (final return mean +- sample std over seeds, share of the
expert's return, query ratio, median wall time of pi_2's training over seeds, and where
results.csv has them, hoil-atari's median wall time of the whole run, its data's making included,
and hoil-mujoco's mean length and forward speed of the final pi_2's recorded episodes) and writes it
to OUT/table.md. A missing or malformed
CSV file stops it with a message naming the file, the line and the column (exit status 2).
Needs Debian's python3-matplotlib and python3-numpy (/usr/bin/python3), and python3-h5py for the t-SNE.
"""
import argparse
import csv
import math
import statistics
import sys
from collections import defaultdict
from pathlib import Path

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
import hoil_tsne  # noqa: E402 (after the line above)

RESULT_COLUMNS = ["task", "algo", "budget", "seed", "final_return_mean", "final_return_std", "expert_return_mean",
                  "pi1_return_mean", "query_ratio", "wall_seconds"]
# Optional: hoil-mujoco's figures of the final pi_2's recorded episodes (the speed on locomotion tasks),
# and hoil-atari's wall time of the whole run (each run makes its own data).
EPISODE_COLUMNS = ["occupancy_length_mean", "occupancy_forward_speed_mean"]
WHOLE_RUN_COLUMN = "total_wall_seconds"
CURVE_COLUMNS = ["task", "algo", "budget", "seed", "env_steps", "eval_return_mean"]
HON = ["H", "O", "N"]
PPO_DIAGNOSTICS = ["approx_kl", "clip_fraction"]


class InputError(Exception):
    pass


def read_table(path, required, numeric, present, made_by="hoil_sweep.py"):
    """Rows of a CSV file as dicts; numeric columns as floats (NaN for an empty cell, which the
    `present` columns may not have)."""
    if not path.is_file():
        raise InputError(f"{path}: no such file (run {made_by} first)")
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if header is None:
            raise InputError(f"{path}: empty file, expected a header line")
        missing = [c for c in required if c not in header]
        if missing:
            raise InputError(f"{path}: line 1: missing column(s) {', '.join(missing)}")
        rows = []
        for number, fields in enumerate(reader, start=2):
            if len(fields) != len(header):
                raise InputError(f"{path}: line {number}: {len(fields)} fields, the header has {len(header)}")
            row = dict(zip(header, fields))
            for column in numeric:
                if column not in row:
                    continue
                text = row[column].strip()
                if not text and column in present:
                    raise InputError(f"{path}: line {number}: column '{column}' is empty")
                try:
                    row[column] = float(text) if text else math.nan
                except ValueError:
                    raise InputError(f"{path}: line {number}: column '{column}' is '{text}', not a number")
            rows.append(row)
    if not rows:
        raise InputError(f"{path}: no rows")
    return rows


def refuse_repeated_runs(path, rows):
    """One row per run: a repeated (task, algo, budget, seed) would count as another seed."""
    seen = {}
    for number, row in enumerate(rows, start=2):
        key = (row["task"], row["algo"], row["budget"], row["seed"])
        if key in seen:
            raise InputError(f"{path}: line {number}: the run task {key[0]}, algo {key[1]}, budget {key[2]:g}, "
                             f"seed {key[3]} is also on line {seen[key]}")
        seen[key] = number


def mean_std(values):
    """Mean and sample standard deviation (n - 1) of the non-NaN values; the std of one value is NaN."""
    values = [v for v in values if not math.isnan(v)]
    if not values:
        return math.nan, math.nan
    m = sum(values) / len(values)
    if len(values) == 1:
        return m, math.nan
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1))


def mean_pm_std(values):
    """'mean ± std' for the table, or the mean alone where there is one value."""
    m, s = mean_std(values)
    return f"{m:.1f}" if math.isnan(s) else f"{m:.1f} ± {s:.1f}"


def median_of(rows, column):
    """The median of a column's non-NaN values over rows (NaN where there are none)."""
    values = [r.get(column, math.nan) for r in rows]
    values = [v for v in values if not math.isnan(v)]
    return statistics.median(values) if values else math.nan


def has_values(rows, column):
    """Whether any row has a value (not NaN, not absent) in an optional column."""
    return any(not math.isnan(r.get(column, math.nan)) for r in rows)


def table(results):
    groups = defaultdict(list)
    for r in results:
        groups[(r["task"], r["algo"], r["budget"])].append(r)
    # On Hopper and Walker2d, which pay for staying up, the speed tells standing from moving.
    speeds = has_values(results, "occupancy_forward_speed_mean")
    whole_runs = has_values(results, WHOLE_RUN_COLUMN)
    lines = ["| task | algo | budget | seeds | final return (mean ± sample std) | % expert | query ratio | median wall s |" +
             (" median whole-run s |" if whole_runs else "") + (" episode length | forward m/s |" if speeds else ""),
             "|---|---|---|---|---|---|---|---|" + ("---|" if whole_runs else "") + ("---|---|" if speeds else "")]
    for (task, algo, budget), rows in sorted(groups.items()):
        finals = [r["final_return_mean"] for r in rows]
        final, _ = mean_std(finals)
        expert, _ = mean_std([r["expert_return_mean"] for r in rows])
        # A share of the expert's return means something only where returns are positive (not Reacher).
        share = f"{100 * final / expert:.1f}" if expert > 0 and final >= 0 else "n/a"
        ratio, _ = mean_std([r["query_ratio"] for r in rows])
        wall = median_of(rows, "wall_seconds")
        line = f"| {task} | {algo} | {budget:g} | {len(rows)} | {mean_pm_std(finals)} | {share} | {ratio:.3f} | {wall:.0f} |"
        if whole_runs:
            line += f" {median_of(rows, WHOLE_RUN_COLUMN):.0f} |"
        if speeds:
            length, _ = mean_std([r.get("occupancy_length_mean", math.nan) for r in rows])
            speed, _ = mean_std([r.get("occupancy_forward_speed_mean", math.nan) for r in rows])
            line += f" {length:.0f} | {speed:.2f} |"
        lines.append(line)
    return "\n".join(lines) + "\n"


def seed_curves(curves, task, budget, algo, column):
    """{seed: (steps, values)} for one algorithm, in step order, rows with a value only."""
    by_seed = defaultdict(list)
    for c in curves:
        if c["task"] == task and c["budget"] == budget and c["algo"] == algo and not math.isnan(c.get(column, math.nan)):
            by_seed[c["seed"]].append((c["env_steps"], c[column]))
    return {s: tuple(zip(*sorted(points))) for s, points in by_seed.items()}


def band(np, per_seed):
    """Mean and std over seeds on a common grid of steps covered by every seed (interpolated)."""
    start = max(min(steps) for steps, _ in per_seed.values())
    end = min(max(steps) for steps, _ in per_seed.values())
    grid = np.array(sorted({x for steps, _ in per_seed.values() for x in steps if start <= x <= end}))
    stacked = np.array([np.interp(grid, steps, values) for steps, values in per_seed.values()])
    spread = stacked.std(axis=0, ddof=1) if len(per_seed) > 1 else np.zeros(len(grid))
    return grid, stacked.mean(axis=0), spread


def save(plt, fig, path, written):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    written.append(path)


def plot_curves(plt, np, results, curves, out):
    written = []
    for task, budget in sorted({(c["task"], c["budget"]) for c in curves}):
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for algo in sorted({c["algo"] for c in curves if c["task"] == task and c["budget"] == budget}):
            per_seed = seed_curves(curves, task, budget, algo, "eval_return_mean")
            if not per_seed:
                continue
            grid, mean, std = band(np, per_seed)
            line, = ax.plot(grid, mean, label=f"{algo} ({len(per_seed)} seeds)")
            ax.fill_between(grid, mean - std, mean + std, color=line.get_color(), alpha=0.2)
        rows = [r for r in results if r["task"] == task]
        for column, label, style in [("expert_return_mean", "expert", "--"), ("pi1_return_mean", "π1", ":")]:
            value, _ = mean_std([r[column] for r in rows])
            if not math.isnan(value):
                ax.axhline(value, color="black", linestyle=style, linewidth=1, label=label)
        ax.set(title=f"{task}, query budget {budget:g}", xlabel="π2's environment steps",
               ylabel="evaluation return (mean ± std over seeds)")
        ax.legend(fontsize=8)
        save(plt, fig, out / f"curves-{task}-budget-{budget:g}.png", written)
    return written


def plot_budgets(plt, results, out):
    written = []
    for task in sorted({r["task"] for r in results}):
        rows = [r for r in results if r["task"] == task]
        if len({r["budget"] for r in rows}) < 2:
            continue
        fig, ax = plt.subplots(figsize=(6, 4))
        for algo in sorted({r["algo"] for r in rows}):
            points = []
            for budget in sorted({r["budget"] for r in rows if r["algo"] == algo}, key=float):
                m, s = mean_std([r["final_return_mean"] for r in rows if r["algo"] == algo and r["budget"] == budget])
                points.append((float(budget), m, 0.0 if math.isnan(s) else s))  # no bar for one seed
            xs, ms, ss = zip(*points)
            ax.errorbar(xs, ms, yerr=ss, marker="o", capsize=3, label=algo)
        ax.set(title=f"{task}: final return against query budget", xlabel="query budget (ratio of π2's samples)",
               ylabel="final return (mean ± std over seeds)")
        ax.legend(fontsize=8)
        save(plt, fig, out / f"budget-{task}.png", written)
    return written


def plot_hon(plt, np, curves, out):
    written = []
    for task, algo, budget in sorted({(c["task"], c["algo"], c["budget"]) for c in curves}):
        if not seed_curves(curves, task, budget, algo, "accuracy_H"):
            continue
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        for ax, kind in zip(axes, ["accuracy", "ratio"]):
            for colour, region in enumerate(HON):  # one colour per region in both panels, drawn or not
                per_seed = seed_curves(curves, task, budget, algo, f"{kind}_{region}")
                if per_seed:
                    grid, mean, _ = band(np, per_seed)
                    ax.plot(grid, mean, label=region, color=f"C{colour}")
            ax.set(title=f"{task}, {algo}, budget {budget:g}: {kind.capitalize()}_H/O/N", xlabel="π2's environment steps",
                   ylim=(0, 1))
            ax.legend(fontsize=8)
        save(plt, fig, out / f"hon-{task}-{algo}-budget-{budget:g}.png", written)
    return written


def plot_ppo(plt, np, curves, out):
    written = []
    for task, budget in sorted({(c["task"], c["budget"]) for c in curves}):
        algos = sorted({c["algo"] for c in curves if c["task"] == task and c["budget"] == budget})
        drawn = {algo: [seed_curves(curves, task, budget, algo, column) for column in PPO_DIAGNOSTICS] for algo in algos}
        drawn = {algo: per_column for algo, per_column in drawn.items() if any(per_column)}
        if not drawn:
            continue
        fig, axes = plt.subplots(1, 2, figsize=(11, 4))
        for k, (ax, title) in enumerate(zip(axes, ["approx. KL(π_old ‖ π_new)", "samples clipped"])):
            for colour, (algo, per_column) in enumerate(drawn.items()):
                per_seed = per_column[k]
                if per_seed:
                    grid, mean, _ = band(np, per_seed)
                    ax.plot(grid, mean, label=algo, color=f"C{colour % 10}")
            ax.set(title=f"{task}, budget {budget:g}: PPO's {title}", xlabel="π2's environment steps")
            ax.legend(fontsize=8)
        save(plt, fig, out / f"ppo-{task}-budget-{budget:g}.png", written)
    return written


def plot_tsne(root, results, out, points):
    """tsne-TASK.png for each task whose work folder holds both datasets and whose cells wrote
    occupancy.h5: one panel per algorithm, its first cell by (budget, seed)."""
    written = []
    for task in sorted({r["task"] for r in results}):
        work = root / task / "work"
        if not ((work / "demos.h5").is_file() and (work / "initial.h5").is_file()):
            continue
        policies = {}
        for r in sorted((r for r in results if r["task"] == task), key=lambda r: (r["budget"], int(r["seed"]))):
            occupancy = root / task / r["algo"] / f"budget-{r['budget']:g}" / f"seed-{r['seed']}" / "occupancy.h5"
            if r["algo"] not in policies and occupancy.is_file():
                policies[r["algo"]] = occupancy
        if not policies:
            continue
        path = out / f"tsne-{task}.png"
        print(f"hoil-plot: t-SNE of {task}")
        hoil_tsne.embed_and_plot([("demonstrations", work / "demos.h5"), ("pi_1", work / "initial.h5")] +
                                 [(f"pi_2 {algo}", file) for algo, file in policies.items()],
                                 "expert", points, 30.0, 1000, 1, path)
        written.append(path)
    return written


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--results", required=True, type=Path, help="the results tree of hoil_sweep.py")
    p.add_argument("--out", type=Path, help="where the PNG files go (default RESULTS/plots)")
    p.add_argument("--tsne-points", type=int, default=300, help="observations per set in the t-SNE figure (0: none)")
    a = p.parse_args()
    out = a.out or a.results / "plots"
    try:
        results = read_table(a.results / "results.csv", RESULT_COLUMNS,
                             [c for c in RESULT_COLUMNS + EPISODE_COLUMNS + [WHOLE_RUN_COLUMN]
                              if c not in ("task", "algo", "seed")],
                             ["budget", "final_return_mean"])
        refuse_repeated_runs(a.results / "results.csv", results)
        curves = read_table(a.results / "curves.csv", CURVE_COLUMNS,
                            ["budget", "env_steps", "eval_return_mean"] +
                            [f"{k}_{r}" for k in ("accuracy", "ratio") for r in HON] + PPO_DIAGNOSTICS,
                            ["budget", "env_steps"])
    except InputError as e:
        print(f"hoil-plot: {e}", file=sys.stderr)
        return 2
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        why = "a file of that name is in the way" if out.is_file() else e.strerror
        print(f"hoil-plot: --out '{out}': cannot make it a folder ({why})", file=sys.stderr)
        return 2
    text = table(results)
    (out / "table.md").write_text(text)
    print(text, end="")
    written = (plot_curves(plt, np, results, curves, out) + plot_budgets(plt, results, out) +
               plot_hon(plt, np, curves, out) + plot_ppo(plt, np, curves, out))
    if a.tsne_points > 0:
        try:
            written += plot_tsne(a.results, results, out, a.tsne_points)
        except hoil_tsne.InputError as e:
            print(f"hoil-plot: t-SNE: {e}", file=sys.stderr)
            return 2
    print(f"hoil-plot: wrote {out / 'table.md'} and {len(written)} PNG files: " + ", ".join(p.name for p in written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
