#!/usr/bin/python3
"""hoil-sweep: a grid of hoil-mujoco or hoil-atari runs (tasks x algorithms x seeds x budgets) as
parallel processes, resumable, with one combined CSV; on one machine, under MPI or as a Slurm job array.

  hoil_sweep.py --binary build/release/examples/hoil-mujoco --results results \\
      --tasks Hopper,Swimmer --algos iwre,gail,iw --seeds 1,2,3 --budgets 0.1 --steps 1000000
  hoil_sweep.py --binary build/release/examples/hoil-atari --results results \\
      --tasks bricks,dodge,climb --algos iwre,gail,ppo --seeds 1,2,3 --steps 2000000

Each cell runs `hoil-mujoco --task T --algo A --seed S --budget B --steps N --out CELL --work WORK`
with CELL = RESULTS/T/A/budget-B/seed-S and WORK = RESULTS/T/work (the task's cached expert,
demonstrations, pi_1 and initial data, shared by its cells). A --binary that answers --list-games
is hoil-atari: its tasks are the built-in games it lists, and a cell runs `hoil-atari --game T
--algo A --seed S --budget B --steps N --out CELL` (it makes its data in memory: no work folder).
Every task and algorithm is checked against what the binary lists (--list-tasks or --list-games,
and --list-algos) before any cell runs.
A cell is finished when its summary.json holds a final return; finished cells are skipped, and a
cell stopped part-way continues from its checkpoint (--resume), so an interrupted sweep resumes
where it stopped (a finished cell whose recorded command differs from this sweep's stops it
before anything runs).
At most --jobs cells run at once (default: the cores this process may use); while a task's work
folder is not prepared, one of its cells prepares it and the others wait. Each cell's output
goes to CELL/log.txt and its outcome to CELL/sweep.json. At the end RESULTS/results.csv holds one
row per finished cell (its summary) and RESULTS/curves.csv every evaluation of every finished cell
(its metrics.csv), both with the cell's task, algo, budget and seed first; hoil_plot.py draws them.
They cover the whole results tree: this grid's cells, then those that earlier grids left there.
Exit status: 0 when every cell finished, 1 when some failed (named on stderr), 2 for bad input.

Under MPI, `mpirun -np N /usr/bin/python3 hoil_sweep.py ...` (Open MPI, or MPICH; no mpi4py: the
rank comes from OMPI_COMM_WORLD_RANK/SIZE or PMI_RANK/SIZE) deals the unfinished cells round-robin
over the N ranks, the cells that prepare the tasks' work folders first, then the others in grid
order; each rank runs its share --jobs at a time. A cell whose work folder another rank prepares
waits for it, for at most --wait-timeout seconds. Rank 0 waits until every cell has finished or
failed, then writes the CSVs; the other ranks print what they ran and exit, 1 if one of their
cells failed (only once rank 0 has written the CSVs: mpirun ends the whole job when a process
exits non-zero). The ranks recognise each other's records (CELL/sweep.json, RESULTS/gathered.json)
by an id the launcher gives them all (Open MPI's PMIX_NAMESPACE and
OMPI_MCA_orte_precondition_transports); where it gives none (MPICH's Hydra), set HOIL_SWEEP_LAUNCH
to a value unique to the launch, e.g.
  HOIL_SWEEP_LAUNCH=$(date +%s%N) mpiexec -np 4 /usr/bin/python3 hoil_sweep.py ...
Open MPI binds each rank to a core by default; with --jobs above 1 add --bind-to none.

On a Slurm cluster, --emit-job-array FILE writes a job-array script with one task per cell of the
grid; task K runs `--cell K`, the K-th cell in grid order counting from 0 (tasks outermost, then
algos, budgets, seeds). The tasks share SLURM_ARRAY_JOB_ID as their launch id; running --cell by
hand, give every cell of one launch the same HOIL_SWEEP_LAUNCH. When every task has ended,
`--gather` with the same grid options writes results.csv and curves.csv from the results tree
without running anything; FILE's header shows both sbatch commands.
"""
import argparse
import concurrent.futures
import csv
import json
import os
import shlex
import subprocess
import sys
import threading
import time
import uuid
from pathlib import Path
from typing import NamedTuple

# occupancy_*: hoil-mujoco's (its final pi_2's recorded episodes; the speed on locomotion tasks
# only); total_wall_seconds: hoil-atari's (the whole run, its data made in memory, where
# wall_seconds is pi_2's training alone). Empty for a cell whose summary has none.
SUMMARY_FIELDS = ["env_steps", "wall_seconds", "env_steps_per_second", "expert_return_mean", "pi1_return_mean",
                  "final_return_mean", "final_return_std", "queries", "query_ratio", "occupancy_length_mean",
                  "occupancy_forward_speed_mean", "total_wall_seconds"]
KEY_FIELDS = ["task", "algo", "budget", "seed"]
# The launchers' rank and size variables, and the variables a launcher sets alike for every process
# of one launch (joined, they tell this launch's records from an earlier one's).
RANK_VARIABLES = [("OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"), ("PMI_RANK", "PMI_SIZE")]
LAUNCH_VARIABLES = ["HOIL_SWEEP_LAUNCH", "PMIX_NAMESPACE", "OMPI_MCA_orte_precondition_transports",
                    "SLURM_ARRAY_JOB_ID"]
SETTLED = ("finished", "failed")
LONGEST_POLL_SECONDS = 5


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


def write_json(path, value):
    """Written whole and renamed into place, so that a process polling it never reads half of it."""
    temporary = path.with_name(path.name + ".tmp")
    temporary.write_text(json.dumps(value) + "\n")
    os.replace(temporary, path)


def read_json(path):
    try:
        value = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return value if isinstance(value, dict) else None


class Launch(NamedTuple):
    """This process's place among the processes started together (by mpirun, or as a job array)."""
    rank: int
    size: int
    id: str

    def tag(self):
        return f"rank {self.rank} of {self.size}: " if self.size > 1 else ""


def detect_launch():
    rank, size = 0, 1
    for rank_name, size_name in RANK_VARIABLES:
        if rank_name in os.environ and size_name in os.environ:
            try:
                rank, size = int(os.environ[rank_name]), int(os.environ[size_name])
            except ValueError:
                fail(f"{rank_name}='{os.environ[rank_name]}' and {size_name}='{os.environ[size_name]}' "
                     "are not a rank and a size")
            if not 0 <= rank < size:
                fail(f"{rank_name}={rank} is not a rank of {size_name}={size} processes")
            break
    shared = [os.environ[name] for name in LAUNCH_VARIABLES if os.environ.get(name)]
    if not shared and size > 1:
        fail(f"rank {rank} of {size}, but the launcher sets none of {', '.join(LAUNCH_VARIABLES[1:])}; "
             "set HOIL_SWEEP_LAUNCH to a value unique to this launch, e.g. HOIL_SWEEP_LAUNCH=$(date +%s%N) mpiexec ...")
    # Alone, this process only needs an id no earlier run has used.
    return Launch(rank, size, "/".join(shared) if shared else uuid.uuid4().hex)


class Driver(NamedTuple):
    """What --binary is: hoil-mujoco (tasks by --task, a shared work folder per task) or hoil-atari
    (built-in games by --game, data made in memory by each cell)."""
    name: str
    task_option: str
    shared_work: bool
    tasks: tuple  # the names the binary offers
    algos: tuple


def detect_driver(binary):
    """hoil-atari answers --list-games with its games' names, hoil-mujoco --list-tasks with its
    tasks'; each answers --list-algos with the algorithms it trains."""
    def listed(option):
        try:
            answer = subprocess.run([str(binary), option], capture_output=True, text=True, timeout=60,
                                    env=cell_environment())
        except (OSError, subprocess.TimeoutExpired) as e:
            fail(f"--binary {binary} does not run: {e}")
        return tuple(answer.stdout.split()) if answer.returncode == 0 else ()

    def driver(name, task_option, shared_work, tasks):
        algos = listed("--list-algos")
        if not algos:
            fail(f"--binary {binary} ({name}) does not list its algorithms (--list-algos): build it from this source")
        return Driver(name, task_option, shared_work, tasks, algos)

    games = listed("--list-games")
    if games:
        return driver("hoil-atari", "--game", False, games)
    tasks = listed("--list-tasks")
    if tasks:
        return driver("hoil-mujoco", "--task", True, tasks)
    fail(f"--binary {binary} is neither hoil-mujoco nor hoil-atari (it answers neither --list-tasks nor --list-games)")


class Cell:
    def __init__(self, task, algo, budget, seed, results, driver):
        self.task, self.algo, self.budget, self.seed, self.driver = task, algo, budget, seed, driver
        self.folder = results / task / algo / budget_name(budget) / f"seed-{seed}"
        self.work = results / task / "work"

    def name(self):
        return f"{self.task}/{self.algo}/{budget_name(self.budget)}/seed-{self.seed}"

    def prepared(self):
        # initial.h5 is the last thing hoil-mujoco prepares (prepare.json comes first), renamed into place.
        return not self.driver.shared_work or (self.work / "initial.h5").exists()

    def summary(self):
        """The cell's summary if it finished, else None (missing, partly written or foreign)."""
        summary = read_json(self.folder / "summary.json")
        if summary is None or "final_return_mean" not in summary:
            return None
        if summary.get("task") != self.task or summary.get("algo") != self.algo:
            return None
        return summary

    def state(self, launch_id):
        """'running', 'finished' or 'failed' as recorded in CELL/sweep.json by this launch, else None."""
        record = read_json(self.folder / "sweep.json")
        return record.get("state") if record is not None and record.get("launch") == launch_id else None

    def record(self, launch_id, state, reason=""):
        self.folder.mkdir(parents=True, exist_ok=True)
        write_json(self.folder / "sweep.json", {"launch": launch_id, "state": state, "reason": reason})

    def other_settings(self, summary, binary, steps, extra):
        """The command line recorded in a finished cell's summary, when its options differ from this sweep's."""
        recorded = str(summary.get("command_line", ""))
        words = recorded.split(" ")
        if "--resume" in words[:-1]:  # a cell resumed from its checkpoint ran the same command
            at = words.index("--resume")
            words = words[:at] + words[at + 2:]
        wanted = " ".join(self.command(binary, steps, extra)[1:]).split(" ")
        if words[1:] == wanted:
            return None
        ran, would = option_values(words[1:]), option_values(wanted)
        differ = [k for k in dict.fromkeys(list(ran) + list(would)) if ran.get(k) != would.get(k)]
        if not differ:  # the same options in another order
            return f"it ran '{recorded}', its options in another order"
        shown = "; ".join(f"{k} {ran.get(k, '(absent)')} where this sweep has {would.get(k, '(absent)')}" for k in differ)
        moved = set(differ) <= {"--out", "--work"}
        return f"it ran '{recorded}': {shown}" + (": the results tree was moved or copied since" if moved else "")

    def command(self, binary, steps, extra):
        work = ["--work", str(self.work)] if self.driver.shared_work else []
        return [str(binary), self.driver.task_option, self.task, "--algo", self.algo, "--seed", str(self.seed),
                "--budget", f"{self.budget:g}", "--steps", str(steps), "--out", str(self.folder)] + work + extra


def option_values(words):
    """A command line's options as {option: value} ('' for a flag), in order."""
    values, i = {}, 0
    while i < len(words):
        takes_value = words[i].startswith("--") and i + 1 < len(words) and not words[i + 1].startswith("--")
        values[words[i]] = words[i + 1] if takes_value else ""
        i += 2 if takes_value else 1
    return values


def wait_until(remaining, timeout):
    """Polls remaining(), a count of what is awaited, until it is 0 (True); gives up (False) once it
    has not fallen for timeout seconds. The polls thin out, to spare a shared file system."""
    delay, last, since = 0.1, remaining(), time.monotonic()
    while last:
        time.sleep(delay)
        delay = min(2 * delay, LONGEST_POLL_SECONDS)
        now = remaining()
        if now < last:
            since = time.monotonic()
        elif time.monotonic() - since > timeout:
            return False
        last = now
    return True


def cell_environment():
    """This process's environment without the MPI launcher's variables: a cell is one process of its
    own (hoil-mujoco built with MPI would otherwise try to join this rank's launch, and wait)."""
    launcher = ("OMPI_", "PMIX_", "PMI_", "HYDRA_", "MPI_LOCALRANKID", "MPI_LOCALNRANKS")
    return {k: v for k, v in os.environ.items() if not k.startswith(launcher)}


def task_preparers(pending):
    """Task -> its first pending cell, the one that prepares the task's work folder (if it is not prepared)."""
    first = {}
    for c in pending:
        first.setdefault(c.task, c)
    return first


def deal(pending, preparers, launch):
    """This process's share of the pending cells: the preparers dealt round-robin over the ranks first,
    so that the tasks are prepared in parallel, then the other cells."""
    ordered = list(preparers.values()) + [c for c in pending if preparers[c.task] is not c]
    return ordered[launch.rank::launch.size]


class Runner:
    """Runs this process's share of the cells, --jobs at a time. A cell whose task's work folder is not
    prepared waits for the task's preparer (on whichever process holds it) to prepare it; the share
    comes preparers first, so a waiting cell holds one of --jobs, never one that a preparer needs."""

    def __init__(self, binary, steps, extra, launch, preparers, share, wait_timeout):
        self.binary, self.steps, self.extra, self.launch, self.wait_timeout = binary, steps, extra, launch, wait_timeout
        self.preparers, self.order = preparers, share
        self.lock = threading.Lock()
        self.done = 0

    def run(self, jobs):
        with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
            return [c for c, ok in zip(self.order, pool.map(self.run_cell, self.order)) if not ok]

    def run_cell(self, cell):
        if cell.summary() is not None:  # finished by an earlier launch that had this launch's id
            return self.settle(cell, True, 0, "")
        preparer = self.preparers[cell.task]
        if preparer is not cell and not cell.prepared():
            start = time.monotonic()
            if problem := self.wait_for_preparation(cell, preparer):
                return self.settle(cell, False, time.monotonic() - start, problem)
        cell.record(self.launch.id, "running")
        start = time.monotonic()
        command = cell.command(self.binary, self.steps, self.extra)
        # A cell stopped part-way (killed, or a sweep interrupted) continues from its checkpoint.
        resuming = (cell.folder / "checkpoint").exists()
        if resuming:
            command += ["--resume", str(cell.folder)]
        with open(cell.folder / "log.txt", "a" if resuming else "w") as log:
            try:
                outcome = f"exit {subprocess.call(command, stdout=log, stderr=subprocess.STDOUT, env=cell_environment())}"
            except OSError as e:
                outcome = f"cannot start {self.binary}: {e.strerror}"
        ok = outcome == "exit 0" and cell.summary() is not None
        return self.settle(cell, ok, time.monotonic() - start, f"{outcome}; see {cell.folder / 'log.txt'}")

    def wait_for_preparation(self, cell, preparer):
        """None once the work folder is prepared, else why the cell is not run."""
        def remaining():
            return 0 if cell.prepared() or preparer.state(self.launch.id) in SETTLED else 1
        if not wait_until(remaining, self.wait_timeout):
            return (f"not run: {cell.work} was not prepared within --wait-timeout {self.wait_timeout:g} s "
                    f"(by {preparer.name()}; see {preparer.folder / 'log.txt'})")
        if not cell.prepared():
            return f"not run: {cell.task} was not prepared; see {preparer.folder / 'log.txt'}"
        return None

    def settle(self, cell, ok, seconds, failure):
        cell.record(self.launch.id, "finished" if ok else "failed", "" if ok else failure)
        with self.lock:
            self.done += 1
            status = "done" if ok else f"FAILED ({failure})"
            print(f"  {self.launch.tag()}[{self.done}/{len(self.order)}] {cell.name()}: {status} in {seconds:.0f} s",
                  flush=True)
        return ok


def read_metrics(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def earlier_cells(results, cells, driver):
    """The cells of the results tree outside this grid (an earlier grid's), in name order."""
    grid = {c.folder for c in cells}
    found = []
    for folder in sorted(results.glob("*/*/budget-*/seed-*")):
        task, algo, budget, seed = folder.relative_to(results).parts
        try:
            cell = Cell(task, algo, float(budget[len("budget-"):]), int(seed[len("seed-"):]), results, driver)
        except ValueError:
            continue
        if cell.folder == folder and folder not in grid:
            found.append(cell)
    return found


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


def report_combined(results, cells, failed, what="failed"):
    """Writes the CSVs, over this grid's finished cells and those of earlier grids in the same tree,
    and names this grid's cells that did not finish; the exit status."""
    earlier = earlier_cells(results, cells, cells[0].driver)
    written = write_combined(results, cells + earlier)
    finished = sum(1 for c in cells if c.summary() is not None)
    more = written - finished
    also = f" (and {more} of earlier grids in {results})" if more else ""
    print(f"hoil-sweep: {finished} of {len(cells)} cells finished{also}; wrote {results / 'results.csv'} and "
          f"{results / 'curves.csv'}", flush=True)
    if failed:
        print(f"hoil-sweep: {what} cells: " + ", ".join(c.name() for c in failed), file=sys.stderr)
        return 1
    return 0


def gathered(results, launch_id):
    return (read_json(results / "gathered.json") or {}).get("launch") == launch_id


def unsettled(cells, launch_id):
    return [c for c in cells if c.state(launch_id) not in SETTLED]


def finish_rank_0(results, cells, pending, share, launch, wait_timeout):
    """Rank 0, once its own cells have run: waits for the other ranks' cells, then writes the CSVs."""
    others = [c for c in pending if c not in share]
    if others:
        print(f"hoil-sweep: {launch.tag()}waiting for the other ranks' {len(others)} cells", flush=True)
    if not wait_until(lambda: len(unsettled(others, launch.id)), wait_timeout):
        print(f"hoil-sweep: {launch.tag()}no cell settled within --wait-timeout {wait_timeout:g} s; giving up on "
              + ", ".join(c.name() for c in unsettled(others, launch.id)), file=sys.stderr)
    failed = [c for c in pending if c.state(launch.id) != "finished"]
    status = report_combined(results, cells, failed)
    if launch.size > 1:
        write_json(results / "gathered.json", {"launch": launch.id})
    return status


def finish_other_rank(results, pending, share, failed, launch, wait_timeout):
    """A rank above 0 reports its cells; one with failures exits non-zero only after rank 0 has written the CSVs."""
    print(f"hoil-sweep: {launch.tag()}ran {len(share)} cell(s), {len(share) - len(failed)} finished: "
          + (", ".join(c.name() for c in share) or "none") + "; rank 0 writes the CSVs", flush=True)
    if not failed:
        return 0
    print(f"hoil-sweep: {launch.tag()}failed cells: " + ", ".join(c.name() for c in failed),
          file=sys.stderr, flush=True)
    if not wait_until(lambda: 0 if gathered(results, launch.id) else 1 + len(unsettled(pending, launch.id)),
                      wait_timeout):
        print(f"hoil-sweep: {launch.tag()}rank 0 did not write the CSVs within --wait-timeout {wait_timeout:g} s",
              file=sys.stderr)
    return 1


def grid_options(a, results, binary):
    """The options that name this grid (and its results tree), for the commands of a job array."""
    return (["--binary", str(binary), "--results", str(results), "--tasks", a.tasks, "--algos", a.algos,
             "--seeds", a.seeds, "--budgets", a.budgets, "--steps", str(a.steps),
             "--wait-timeout", f"{a.wait_timeout:g}"])


def emit_job_array(path, a, results, binary, extra, count):
    script = [sys.executable, str(Path(__file__).resolve())] + grid_options(a, results, binary)
    after = " " + shlex.join(["--"] + extra) if extra else ""
    run_cell = shlex.join(script) + ' --cell "$SLURM_ARRAY_TASK_ID"' + after
    gather = shlex.join(script + ["--gather"]) + after
    path = path.resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    gather_log = shlex.quote(str(results / "slurm-gather-%j.out"))
    path.write_text(f"""#!/bin/bash
# A Slurm job array of a hoil-sweep grid, one task per cell (written by hoil_sweep.py --emit-job-array).
# Submit it, then gather results.csv and curves.csv once every task has ended:
#   job=$(sbatch --parsable {shlex.quote(str(path))})
#   sbatch --dependency=afterany:$job --output={gather_log} --wrap {shlex.quote(gather)}
# Add the #SBATCH lines your cluster needs (--time, --partition, --mem) below these.
#SBATCH --job-name=hoil-sweep
#SBATCH --array=0-{count - 1}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output={results / 'slurm-%A_%a.out'}
exec {run_cell}
""")
    print(f"hoil-sweep: wrote {path}: a Slurm job array of {count} cells (--array=0-{count - 1}); "
          f"submit it with sbatch, then gather with: {gather}", flush=True)
    return 0


def parse_arguments():
    description, _, epilog = __doc__.partition("\n\n")
    p = argparse.ArgumentParser(description=description, epilog=epilog,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--binary", required=True, type=Path, help="the hoil-mujoco or hoil-atari executable")
    p.add_argument("--results", required=True, type=Path, help="the results tree")
    p.add_argument("--tasks", required=True, help="comma-separated, e.g. Hopper,Swimmer (hoil-atari: games, e.g. bricks,dodge)")
    p.add_argument("--algos", required=True, help="comma-separated, e.g. iwre,gail,iw")
    p.add_argument("--seeds", default="1", help="comma-separated integers (default 1)")
    p.add_argument("--budgets", default="0.1", help="comma-separated query budget ratios in (0, 1] (default 0.1)")
    p.add_argument("--steps", type=int, default=1_000_000, help="pi_2's environment steps per cell")
    p.add_argument("--jobs", type=int, default=len(os.sched_getaffinity(0)),
                   help="cells at once (on each MPI rank; default: the cores this process may use)")
    p.add_argument("--wait-timeout", type=float, default=86400, metavar="SECONDS",
                   help="how long a cell waits for its work folder, and rank 0 for a cell of another rank to "
                        "settle, before giving up (default 86400)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--cell", type=int, metavar="K",
                      help="run only the K-th cell of the grid (from 0, in grid order); writes no CSV")
    mode.add_argument("--gather", action="store_true",
                      help="run nothing: write results.csv and curves.csv from the cells finished so far")
    mode.add_argument("--emit-job-array", type=Path, metavar="FILE",
                      help="run nothing: write a Slurm job-array script with one --cell task per cell")
    p.add_argument("extra", nargs=argparse.REMAINDER,
                   help="after --: further options of --binary for every cell (e.g. -- --eval-every 20000)")
    return p.parse_args()


def main():
    a = parse_arguments()
    launch = detect_launch()
    if not (a.binary.is_file() and os.access(a.binary, os.X_OK)):
        fail(f"--binary {a.binary} is not an executable file")
    if a.jobs < 1 or a.steps < 1 or not a.wait_timeout > 0:
        fail("--jobs, --steps and --wait-timeout must be positive")
    tasks = parse_list(a.tasks, str, "tasks")
    algos = parse_list(a.algos, str, "algos")
    seeds = parse_list(a.seeds, int, "seeds")
    if any(s < 0 for s in seeds):
        fail(f"--seeds: seeds are whole numbers of 0 or more, got '{a.seeds}'")
    budgets = parse_list(a.budgets, float, "budgets")
    for b in budgets:
        if not 0 < b <= 1:
            fail(f"--budgets: {b:g} is outside (0, 1]")
    if a.extra and a.extra[0] != "--":
        fail(f"unexpected argument '{a.extra[0]}'; options for --binary's runs go after --")
    extra = a.extra[1:]
    for option in ["--task", "--game", "--algo", "--seed", "--budget", "--steps", "--out", "--work"]:
        if any(token == option or token.startswith(option + "=") for token in extra):
            fail(f"{option} is set by the sweep for each cell; do not pass it after --")
    driver = detect_driver(a.binary)
    for t in tasks:
        if t not in driver.tasks:
            kind = "game" if driver.name == "hoil-atari" else "task"
            fail(f"--tasks: '{t}' is not a {kind} of {driver.name} (it offers {', '.join(driver.tasks)})")
    if driver.name == "hoil-atari" and "expert" in algos:
        fail("--algos: hoil-atari's 'expert' scores the scripted expert and trains nothing; every cell's row "
             "already holds the expert's score (expert_return_mean)")
    for al in algos:
        if al not in driver.algos:
            fail(f"--algos: '{al}' is not an algorithm of {driver.name} (it trains {', '.join(driver.algos)})")
    count = len(tasks) * len(algos) * len(budgets) * len(seeds)
    if a.cell is not None and not 0 <= a.cell < count:
        fail(f"--cell {a.cell} is outside the grid's {count} cells (0 to {count - 1})")
    if launch.size > 1 and (a.cell is not None or a.gather or a.emit_job_array):
        fail(f"--cell, --gather and --emit-job-array are for one process, not rank {launch.rank} of {launch.size}; "
             "run them without mpirun")

    try:
        a.results.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        fail(f"--results '{a.results}': cannot make it a folder "
             f"({'a file of that name is in the way' if a.results.is_file() else e.strerror})")
    results = a.results.resolve()  # cells' --out and --work, as recorded in their summaries
    binary = a.binary.resolve()
    if a.emit_job_array:
        return emit_job_array(a.emit_job_array, a, results, binary, extra, count)
    cells = [Cell(t, al, b, s, results, driver) for t in tasks for al in algos for b in budgets for s in seeds]
    # Pending: unfinished, or finished by this launch. Every process of the launch finds the same
    # cells pending, however far the others have got, so they agree on the shares and the preparers.
    pending = []
    for c in cells:
        summary = c.summary()
        if summary is None or c.state(launch.id) is not None:
            pending.append(c)
        elif recorded := c.other_settings(summary, binary, a.steps, extra):
            fail(f"{c.name()} finished with other settings ({recorded}); "
                 f"use another --results folder, or remove {c.folder} to run it again")
    if a.gather:
        return report_combined(results, cells, [c for c in cells if c.summary() is None], "unfinished")

    preparers = task_preparers(pending)
    if a.cell is not None:
        cell = cells[a.cell]
        share = [cell] if cell in pending else []
        print(f"hoil-sweep: cell {a.cell} of {count}, {cell.name()}: "
              + ("to run" if share else "finished already (skipped)") + f" -> {results}", flush=True)
    else:
        share = deal(pending, preparers, launch)
        on_rank = f", {len(share)} on this rank" if launch.size > 1 else ""
        print(f"hoil-sweep: {launch.tag()}{len(cells)} cells, {len(cells) - len(pending)} finished already (skipped), "
              f"{len(pending)} to run{on_rank}, {a.jobs} at a time -> {results}", flush=True)
    failed = Runner(binary, a.steps, extra, launch, preparers, share, a.wait_timeout).run(a.jobs)

    if a.cell is not None:
        return 1 if failed else 0
    if launch.rank > 0:
        return finish_other_rank(results, pending, share, failed, launch, a.wait_timeout)
    return finish_rank_0(results, cells, pending, share, launch, a.wait_timeout)


if __name__ == "__main__":
    sys.exit(main())
