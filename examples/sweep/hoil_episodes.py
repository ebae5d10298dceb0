#!/usr/bin/python3
"""hoil-episodes: how the episodes of hoil dataset files end, and how far a walker gets.

  hoil_episodes.py [NAME=]FILE.h5 ... [--csv OUT.csv]
  hoil_episodes.py demos=W/demos.h5 initial=W/initial.h5 iwre=runs/hopper/iwre-1/occupancy.h5

reads each dataset file (a work folder's demos.h5 or initial.h5, a run's occupancy.h5) and prints
one row per file, named NAME or by its path: the episodes, their mean length (shortest and
longest), how many ended by a fall (terminated) and how many by the time limit (truncated), the
mean return (sample std), and, for the locomotion tasks, the mean forward speed: the root's x
velocity averaged over every step of every episode, read from the full view. Hopper's, Walker2d's
and Swimmer's rewards pay this speed; Humanoid's pays its centre of mass's, which the root's
follows. Hopper and Walker2d also pay 1 a step for staying up, so a return near the episode's
length with a speed near 0 is a walker that stays up and stays put.

--csv writes the same rows. A missing or foreign file stops it with a message naming the file
(exit status 2). Needs Debian's python3-h5py and python3-numpy.
"""
import argparse
import csv
import math
import sys
from pathlib import Path

from hoil_dataset_file import InputError, open_episodes

# Index of the root's x velocity (qvel[0]) in the full observation, Gymnasium's v4 layout: the
# observation starts with qpos without the root's x (Hopper, Walker2d) or x and y (Swimmer,
# Humanoid), then qvel.
FORWARD_VELOCITY_INDEX = {"Hopper": 5, "Walker2d": 8, "Swimmer": 3, "Humanoid": 22}

FIELDS = ("name", "file", "task", "episodes", "length_mean", "length_min", "length_max", "terminated",
          "truncated", "return_mean", "return_std", "forward_speed_mean")


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def summarise(name, path):
    """One row of FIELDS for the dataset file at path."""
    try:
        import numpy as np
    except ImportError:
        raise InputError("python3-numpy is not installed (scripts/install-deps.sh installs it)") from None
    path = Path(path)
    f, episodes = open_episodes(path)
    with f:
        task = text(f.attrs.get("task", ""))
        forward = FORWARD_VELOCITY_INDEX.get(task)
        lengths, returns, terminated, truncated, speeds = [], [], 0, 0, []
        for _, group in episodes:
            episode = f[group]
            for field in ("rewards", "terminations", "truncations"):
                if field not in episode:
                    raise InputError(f"{path}: {group} has no '{field}' dataset")
            rewards = np.asarray(episode["rewards"], dtype=np.float64)
            if rewards.ndim != 1 or rewards.size == 0:
                raise InputError(f"{path}: {group}/rewards has shape {rewards.shape}, expected (steps,)")
            if not np.isfinite(rewards).all():
                raise InputError(f"{path}: {group}/rewards holds a NaN or an infinity")
            lengths.append(rewards.size)
            returns.append(float(rewards.sum()))
            terminated += bool(np.asarray(episode["terminations"])[-1])
            truncated += bool(np.asarray(episode["truncations"])[-1])
            if forward is not None and "observations/full" in episode:
                full = np.asarray(episode["observations/full"], dtype=np.float64)
                if full.ndim != 2 or full.shape[1] <= forward or full.shape[0] != rewards.size + 1:
                    raise InputError(f"{path}: {group}/observations/full has shape {full.shape}, "
                                     f"expected ({rewards.size + 1}, more than {forward} features)")
                speeds.append(full[1:, forward])  # the velocity after each action
    n = len(returns)
    mean = float(np.mean(returns))
    std = float(np.std(returns, ddof=1)) if n > 1 else 0.0
    speed = float(np.concatenate(speeds).mean()) if speeds else float("nan")
    return {"name": name, "file": str(path), "task": task, "episodes": n, "length_mean": float(np.mean(lengths)),
            "length_min": min(lengths), "length_max": max(lengths), "terminated": terminated, "truncated": truncated,
            "return_mean": mean, "return_std": std, "forward_speed_mean": speed}


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("files", nargs="+", metavar="[NAME=]FILE", help="dataset files, each optionally named")
    p.add_argument("--csv", type=Path, help="also write the rows to this CSV file")
    return p.parse_args(argv)


def main(argv=None):
    args = parse_args(argv)
    rows = []
    try:
        for given in args.files:
            name, _, path = given.partition("=") if "=" in given else ("", "", given)
            rows.append(summarise(name or path, path))
    except InputError as e:
        print(f"hoil_episodes: {e}", file=sys.stderr)
        return 2
    width = max(len("name"), *(len(r["name"]) for r in rows))
    print(f"{'name':<{width}} {'task':<9} {'episodes':>8} {'length (min-max)':>18} {'fell':>5} {'limit':>5} "
          f"{'return':>18} {'forward m/s':>11}")
    for r in rows:
        span = f"{r['length_mean']:.0f} ({r['length_min']}-{r['length_max']})"
        ret = f"{r['return_mean']:.1f} +- {r['return_std']:.1f}"
        speed = "n/a" if math.isnan(r["forward_speed_mean"]) else f"{r['forward_speed_mean']:.2f}"
        print(f"{r['name']:<{width}} {r['task']:<9} {r['episodes']:>8} {span:>18} {r['terminated']:>5} {r['truncated']:>5} "
              f"{ret:>18} {speed:>11}")
    if args.csv:
        args.csv.parent.mkdir(parents=True, exist_ok=True)
        with open(args.csv, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=FIELDS)
            writer.writeheader()
            writer.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
