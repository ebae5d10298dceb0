#!/usr/bin/python3
"""hoil-trace: a figure of one game played by a trained RAM policy.

  hoil_trace.py DIR [--bytes 0,2 --names climber_x,floor] [--out DIR/trace.png]

reads DIR/trace.csv, written by `hoil-atari --algo play --policy FILE --out DIR` (a row a step of
the first game: step, action, reward, lives, ram_0 .. ram_127), and draws against the step the
score so far with the lives left, the chosen RAM bytes (each game's addresses are in its header,
include/hoil/env/arcade/GAME.hpp), and the action taken. A missing or malformed trace, or a byte
outside 0-127, stops it with a message (exit status 2).
Needs Debian's python3-matplotlib (/usr/bin/python3).
"""
import argparse
import sys
from pathlib import Path

from hoil_plot import InputError, read_table, save

RAM_SIZE = 128
STEP_COLUMNS = ["step", "action", "reward", "lives"]


def chosen_bytes(text, names):
    try:
        addresses = [int(b) for b in text.split(",")] if text else []
    except ValueError:
        raise InputError(f"--bytes {text}: not a list of numbers")
    bad = [b for b in addresses if not 0 <= b < RAM_SIZE]
    if bad:
        raise InputError(f"--bytes: {bad[0]} is outside the RAM's 0-{RAM_SIZE - 1}")
    labels = names.split(",") if names else [f"ram_{b}" for b in addresses]
    if len(labels) != len(addresses):
        raise InputError(f"--names gives {len(labels)} names for {len(addresses)} bytes")
    return list(zip(addresses, labels))


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("dir", type=Path, help="the output folder of hoil-atari --algo play")
    p.add_argument("--bytes", default="", help="RAM addresses to draw, comma-separated")
    p.add_argument("--names", default="", help="a name for each of --bytes, comma-separated")
    p.add_argument("--out", type=Path, help="the PNG file (default DIR/trace.png)")
    a = p.parse_args()
    try:
        if a.out is not None and a.out.suffix.lower() != ".png":
            raise InputError(f"--out '{a.out}': expected a .png file name")
        plotted = chosen_bytes(a.bytes, a.names)
        columns = STEP_COLUMNS + [f"ram_{b}" for b, _ in plotted]
        rows = read_table(a.dir / "trace.csv", columns, columns, columns, made_by="hoil-atari --algo play")
    except InputError as e:
        print(f"hoil-trace: {e}", file=sys.stderr)
        return 2
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    steps = [r["step"] for r in rows]
    score, total = [], 0.0
    for r in rows:
        total += r["reward"]
        score.append(total)
    panels = 3 if plotted else 2
    fig, axes = plt.subplots(panels, 1, figsize=(9, 2.4 * panels), sharex=True)
    axes[0].plot(steps, score, color="C0")
    axes[0].set_ylabel("score")
    lives = axes[0].twinx()
    lives.step(steps, [r["lives"] for r in rows], color="C3", where="post")
    lives.set_ylabel("lives", color="C3")
    for address, label in plotted:
        axes[1].plot(steps, [r[f"ram_{address}"] for r in rows], label=f"{label} (byte {address})")
    if plotted:
        axes[1].set_ylabel("RAM byte")
        axes[1].legend(loc="upper right", fontsize="small")
    axes[-1].plot(steps, [r["action"] for r in rows], ".", markersize=2, color="C2")
    axes[-1].set_ylabel("action")
    axes[-1].set_xlabel("step")
    axes[0].set_title(f"{a.dir.name}: one game, {len(rows)} steps, score {total:g}")
    out = a.out or a.dir / "trace.png"
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        save(plt, fig, out, [])
    except OSError as e:
        print(f"hoil-trace: --out '{out}': cannot be written ({e.strerror})", file=sys.stderr)
        return 2
    print(f"hoil-trace: wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
