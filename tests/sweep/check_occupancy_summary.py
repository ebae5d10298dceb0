#!/usr/bin/python3
"""Checks a hoil-mujoco run's summary.json against its occupancy.h5, read independently by
examples/sweep/hoil_episodes.py: the recorded episodes' mean return, mean length and (on a
locomotion task) mean forward speed must agree to 1e-9, relatively. Exit status 1 names what differs.

  check_occupancy_summary.py RUN_DIR"""
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples" / "sweep"))
from hoil_episodes import summarise  # noqa: E402

run = Path(sys.argv[1])
summary = json.loads((run / "summary.json").read_text())
row = summarise("occupancy", run / "occupancy.h5")
failures = []
for key, field in (("occupancy_return_mean", "return_mean"), ("occupancy_length_mean", "length_mean"),
                   ("occupancy_forward_speed_mean", "forward_speed_mean")):
    if key not in summary:
        failures.append(f"summary.json has no '{key}'")
    elif not math.isclose(summary[key], row[field], rel_tol=1e-9, abs_tol=1e-12):
        failures.append(f"{key} is {summary[key]!r}, hoil_episodes.py reads {row[field]!r}")
    else:
        print(f"{key}: {summary[key]!r} (hoil_episodes.py: {row[field]!r})")
for failure in failures:
    print(f"check_occupancy_summary: {run}: {failure}", file=sys.stderr)
sys.exit(1 if failures else 0)
