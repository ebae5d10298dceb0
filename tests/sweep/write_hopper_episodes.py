#!/usr/bin/python3
"""Writes a dataset file in hoil's layout, tagged Hopper, whose answers hoil_episodes.py must give:
two episodes of 3 and 5 steps, the first ended by a fall, the second by the time limit, rewards
of 1 and 2 a step (returns 3 and 10), and a root x velocity (full view, column 5) of 0.5 after
every action of the first episode and 2.5 after every action of the second: the mean over the 8
steps is (3 * 0.5 + 5 * 2.5) / 8 = 1.75. The observation before the first action holds 100, which
the mean must leave out."""
import sys

import h5py
import numpy as np

with h5py.File(sys.argv[1], "w") as f:
    f.attrs["task"] = np.bytes_("Hopper")
    for i, (steps, reward, speed, fell) in enumerate([(3, 1.0, 0.5, True), (5, 2.0, 2.5, False)]):
        episode = f.create_group(f"episode_{i}")
        full = np.zeros((steps + 1, 11), dtype=np.float32)
        full[0, 5] = 100.0
        full[1:, 5] = speed
        episode.create_dataset("observations/full", data=full)
        episode.create_dataset("rewards", data=np.full(steps, reward))
        ends = np.zeros(steps, dtype=bool)
        ends[-1] = True
        episode.create_dataset("terminations", data=ends if fell else np.zeros(steps, dtype=bool))
        episode.create_dataset("truncations", data=np.zeros(steps, dtype=bool) if fell else ends)
