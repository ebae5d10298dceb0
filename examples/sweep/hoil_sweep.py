#!/usr/bin/python3
"""hoil-sweep: a grid of hoil-mujoco runs (tasks x algorithms x seeds x budgets) as parallel
processes, resumable, with one combined CSV.

  hoil_sweep.py --binary build/release/examples/hoil-mujoco --results results \
      --tasks Hopper,Swimmer --algos iwre,gail,iw --seeds 1,2,3 --budgets 0.1 --steps 1000000

Each cell runs `hoil-mujoco --task T --algo A --seed S --budget B --steps N --out CELL --work WORK`
with CELL = RESULTS/T/A/budget-B/seed-S and WORK = RESULTS/T/work (the task's cached expert,
demonstrations, pi_1 and initial data, shared by its cells). A cell is finished when its
summary.json holds a final return; finished cells are skipped, and a cell stopped part-way
continues from its checkpoint (--resume), so an interrupted sweep resumes where it stopped (a
finished cell whose recorded command differs from this sweep's stops it
before anything runs). At most --jobs cells run at once (default: the number of cores); while a
task's work folder is not prepared, one of its cells prepares it before the others start.
Each cell's output goes to CELL/log.txt. At the end RESULTS/results.csv holds one row per
finished cell (its summary) and RESULTS/curves.csv every evaluation of every finished cell (its
metrics.csv), both with the cell's task, algo, budget and seed first; hoil_plot.py draws them.
Exit status: 0 when every cell finished, 1 when some failed (named on stderr), 2 for bad input.
"""
import argparse
import concurrent.futures
import csv
import json
import os
import subprocess
import sys
import threading
import time
from pathlib import Path

SUMMARY_FIELDS = ["env_steps", "wall_seconds", "env_steps_per_second", "expert_return_mean", "pi1_return_mean",
                  "final_return_mean", "final_return_std", "queries", "query_ratio"]
KEY_FIELDS = ["task", "algo", "budget", "seed"]


def fail(message):
    print(f"hoil-sweep: {message}", file=sys.stderr)
    sys.exit(2)


def parse_list(text, convert, what):
    items = [t.strip() for t in text.split(",") if t.strip()]
    if not items:
        fail(f"--{what} is empty")
    try:
        values = [convert(t) for t in items]
    except ValueError:
        fail(f"--{what}: cannot read '{text}' as a comma-separated list of {convert.__name__} values")
    if len(set(values)) != len(values):
        fail(f"--{what} names a value twice: '{text}'")
    return values


def budget_name(budget):
    return f"budget-{budget:g}"


class Cell:
    def __init__(self, task, algo, budget, seed, results):
        self.task, self.algo, self.budget, self.seed = task, algo, budget, seed
        self.folder = results / task / algo / budget_name(budget) / f"seed-{seed}"
        self.work = results / task / "work"

    def name(self):
        return f"{self.task}/{self.algo}/{budget_name(self.budget)}/seed-{self.seed}"

    def prepared(self):
        # initial.h5 is the last thing hoil-mujoco prepares (prepare.json comes first).
        return (self.work / "initial.h5").exists()

    def summary(self):
        """The cell's summary if it finished, else None (missing, partly written or foreign)."""
        try:
            summary = json.loads((self.folder / "summary.json").read_text())
        except (OSError, ValueError):
            return None
        if not isinstance(summary, dict) or "final_return_mean" not in summary:
            return None
        if summary.get("task") != self.task or summary.get("algo") != self.algo:
            return None
        return summary

    def other_settings(self, summary, binary, steps, extra):
        """The command line recorded in a finished cell's summary, when its options differ from this sweep's."""
        recorded = str(summary.get("command_line", ""))
        words = recorded.split(" ")
        if "--resume" in words[:-1]:  # a cell resumed from its checkpoint ran the same command
            at = words.index("--resume")
            words = words[:at] + words[at + 2:]
        wanted = " ".join(self.command(binary, steps, extra)[1:])
        return None if words[1:] == wanted.split(" ") else recorded

    def command(self, binary, steps, extra):
        return [str(binary), "--task", self.task, "--algo", self.algo, "--seed", str(self.seed), "--budget",
                f"{self.budget:g}", "--steps", str(steps), "--out", str(self.folder), "--work", str(self.work)] + extra


def run_cell(cell, binary, steps, extra, progress):
    cell.folder.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    command = cell.command(binary, steps, extra)
    # A cell stopped part-way (killed, or a sweep interrupted) continues from its checkpoint.
    resuming = (cell.folder / "checkpoint").exists()
    if resuming:
        command += ["--resume", str(cell.folder)]
    with open(cell.folder / "log.txt", "a" if resuming else "w") as log:
        code = subprocess.call(command, stdout=log, stderr=subprocess.STDOUT)
    seconds = time.monotonic() - start
    ok = code == 0 and cell.summary() is not None
    progress(cell, ok, seconds, f"exit {code}; see {cell.folder / 'log.txt'}")
    return ok


def read_metrics(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def write_combined(results, cells):
    """results.csv and curves.csv from the finished cells, written whole and renamed into place."""
    rows, curves, curve_fields = [], [], []
    for cell in cells:
        summary = cell.summary()
        if summary is None:
            continue
        key = {"task": cell.task, "algo": cell.algo, "budget": f"{cell.budget:g}", "seed": cell.seed}
        rows.append({**key, **{f: summary.get(f, "") for f in SUMMARY_FIELDS}})
        metrics = cell.folder / "metrics.csv"
        if metrics.exists():
            for m in read_metrics(metrics):
                for f in m:
                    if f not in curve_fields:
                        curve_fields.append(f)
                curves.append({**key, **m})
    for name, fields, data in [("results.csv", KEY_FIELDS + SUMMARY_FIELDS, rows),
                               ("curves.csv", KEY_FIELDS + curve_fields, curves)]:
        temporary = results / (name + ".tmp")
        with open(temporary, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=fields, restval="")
            writer.writeheader()
            writer.writerows(data)
        os.replace(temporary, results / name)
    return len(rows)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--binary", required=True, type=Path, help="the hoil-mujoco executable")
    p.add_argument("--results", required=True, type=Path, help="the results tree")
    p.add_argument("--tasks", required=True, help="comma-separated, e.g. Hopper,Swimmer")
    p.add_argument("--algos", required=True, help="comma-separated, e.g. iwre,gail,iw")
    p.add_argument("--seeds", default="1", help="comma-separated integers (default 1)")
    p.add_argument("--budgets", default="0.1", help="comma-separated query budget ratios in (0, 1] (default 0.1)")
    p.add_argument("--steps", type=int, default=1_000_000, help="pi_2's environment steps per cell")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="cells at once (default: cores)")
    p.add_argument("extra", nargs=argparse.REMAINDER,
                   help="after --: further hoil-mujoco options for every cell (e.g. -- --eval-every 20000)")
    a = p.parse_args()

    if not (a.binary.is_file() and os.access(a.binary, os.X_OK)):
        fail(f"--binary {a.binary} is not an executable file")
    if a.jobs < 1 or a.steps < 1:
        fail("--jobs and --steps must be positive")
    tasks = parse_list(a.tasks, str, "tasks")
    algos = parse_list(a.algos, str, "algos")
    seeds = parse_list(a.seeds, int, "seeds")
    budgets = parse_list(a.budgets, float, "budgets")
    for b in budgets:
        if not 0 < b <= 1:
            fail(f"--budgets: {b:g} is outside (0, 1]")
    if a.extra and a.extra[0] != "--":
        fail(f"unexpected argument '{a.extra[0]}'; options for hoil-mujoco go after --")
    extra = a.extra[1:]
    for option in ["--task", "--algo", "--seed", "--budget", "--steps", "--out", "--work"]:
        if any(token == option or token.startswith(option + "=") for token in extra):
            fail(f"{option} is set by the sweep for each cell; do not pass it after --")

    a.results.mkdir(parents=True, exist_ok=True)
    results = a.results.resolve()  # cells' --out and --work, as recorded in their summaries
    binary = a.binary.resolve()
    cells = [Cell(t, al, b, s, results) for t in tasks for al in algos for b in budgets for s in seeds]
    pending = []
    for c in cells:
        summary = c.summary()
        if summary is None:
            pending.append(c)
        elif recorded := c.other_settings(summary, binary, a.steps, extra):
            fail(f"{c.name()} finished with other settings ({recorded}); "
                 f"use another --results folder, or remove {c.folder} to run it again")
    print(f"hoil-sweep: {len(cells)} cells, {len(cells) - len(pending)} finished already (skipped), "
          f"{len(pending)} to run, {a.jobs} at a time -> {results}", flush=True)

    lock = threading.Lock()
    done = [0]
    failed = []

    def progress(cell, ok, seconds, failure):
        with lock:
            done[0] += 1
            status = "done" if ok else f"FAILED ({failure})"
            print(f"  [{done[0]}/{len(pending)}] {cell.name()}: {status} in {seconds:.0f} s", flush=True)
            if not ok:
                failed.append(cell)

    # The first pending cell of each task whose work folder is not prepared yet prepares it; those
    # run first, in parallel across tasks, then everything else.
    first, rest, seen = [], [], set()
    for c in pending:
        (rest if c.prepared() or c.task in seen else first).append(c)
        seen.add(c.task)
    def run(cell):
        return run_cell(cell, binary, a.steps, extra, progress)

    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        list(pool.map(run, first))
        # A task whose preparation failed is not prepared again by every one of its cells at once.
        preparers = {c.task: c for c in first}
        for c in rest:
            if not c.prepared():
                progress(c, False, 0, f"not run: {c.task} was not prepared; see {preparers[c.task].folder / 'log.txt'}")
        list(pool.map(run, [c for c in rest if c.prepared()]))

    finished = write_combined(results, cells)
    print(f"hoil-sweep: {finished} of {len(cells)} cells finished; wrote {results / 'results.csv'} and "
          f"{results / 'curves.csv'}", flush=True)
    if failed:
        print("hoil-sweep: failed cells: " + ", ".join(c.name() for c in failed), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
