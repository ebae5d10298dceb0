#!/usr/bin/python3
"""hoil-tsne: a t-SNE of occupancies in one observation view (paper figures 5 and 6).

  hoil_tsne.py --demos W/demos.h5 --initial W/initial.h5 [--policy NAME=RUN/occupancy.h5 ...]
               --out tsne.png [--view expert] [--points 500] [--perplexity 30] [--seed 1]

reads the observations of one view (O_E by default, as in the paper) from hoil's dataset files:
the expert's demonstrations and pi_1's initial data (a hoil-mujoco work folder), and the final
pi_2 of each run given with --policy (DIR/occupancy.h5, written by hoil-mujoco). It draws --points
observations of each set at random (seeded), standardises every feature with the mean and
standard deviation of the points drawn, embeds them all together with an exact t-SNE (van der
Maaten and Hinton 2008), and writes one PNG with a panel per comparison, all in that one
embedding: the demonstrations against pi_1 (figure 5), then against each pi_2 (figure 6). The
coordinates go to the same name with .csv (set, episode, step, x, y).

A missing or foreign file, or a file without the view, stops it with a message naming the file
and the group (exit status 2). Needs Debian's python3-h5py, python3-numpy and python3-matplotlib.
"""
import argparse
import sys
from pathlib import Path

from hoil_dataset_file import InputError, open_episodes

VIEWS = ("expert", "learner", "full")


def read_view(path, view):
    """(observations, episode and step indices) of every step of every episode of a dataset file,
    in the Minari layout hoil writes: /episode_<i>/observations/<view>. Each episode holds its
    steps' observations and the one after its last action, in every set alike."""
    import numpy as np
    path = Path(path)
    f, episodes = open_episodes(path)
    with f:
        parts, where = [], []
        width = None
        for index, name in episodes:
            group = f"{name}/observations/{view}"
            if group not in f:
                raise InputError(f"{path}: missing dataset '{group}' (the file holds no '{view}' view)")
            try:
                values = np.asarray(f[group], dtype=np.float64)
            except (TypeError, ValueError) as e:
                raise InputError(f"{path}: '{group}' does not hold numbers ({e})") from None
            if values.ndim != 2 or values.shape[0] == 0:
                raise InputError(f"{path}: '{group}' has shape {values.shape}, expected (steps, features)")
            if width is not None and values.shape[1] != width:
                raise InputError(f"{path}: '{group}' has {values.shape[1]} features, earlier episodes {width}")
            if not np.isfinite(values).all():
                raise InputError(f"{path}: '{group}' holds a NaN or an infinity")
            width = values.shape[1]
            parts.append(values)
            where.extend((index, t) for t in range(values.shape[0]))
    return np.concatenate(parts), where


def affinities(x, perplexity):
    """Symmetric P of t-SNE: for each point a Gaussian over the others whose width is found by
    bisection so that its entropy is log(perplexity), then P = (P_cond + P_cond^T) / 2n."""
    import numpy as np
    n = x.shape[0]
    squared = squared_distances(x)
    target = np.log(perplexity)
    conditional = np.zeros((n, n))
    for i in range(n):
        d = np.delete(squared[i], i)
        low, high, beta = 0.0, np.inf, 1.0
        for _ in range(64):
            w = np.exp(-(d - d.min()) * beta)
            total = w.sum()
            entropy = np.log(total) + beta * ((d - d.min()) * w).sum() / total
            if abs(entropy - target) < 1e-5:
                break
            if entropy > target:
                low = beta
                beta = beta * 2 if high == np.inf else (beta + high) / 2
            else:
                high = beta
                beta = (beta + low) / 2
        conditional[i, np.arange(n) != i] = w / total
    p = (conditional + conditional.T) / (2 * n)
    return np.maximum(p, 1e-12)


def squared_distances(x):
    """|x_i - x_j|^2 for every pair of rows, from the Gram matrix (n x n memory, not n x n x d)."""
    import numpy as np
    norms = (x * x).sum(1)
    return np.maximum(norms[:, None] + norms[None, :] - 2.0 * (x @ x.T), 0.0)


def tsne(x, perplexity=30.0, iterations=1000, seed=1, progress=None):
    """An exact t-SNE of the rows of x into 2-D: gradient descent with momentum (0.5, then 0.8)
    and per-coordinate gains, early exaggeration 12 over the first 250 iterations, learning rate
    max(n / 48, 50) (n / exaggeration / 4, for a gradient that keeps its factor 4); the KL
    divergence is reported every 100 iterations through `progress`."""
    import numpy as np
    n = x.shape[0]
    if n < 4:
        raise InputError(f"t-SNE needs at least 4 points, got {n}")
    perplexity = min(perplexity, (n - 1) / 3)
    p = affinities(x, perplexity)
    rng = np.random.default_rng(seed)
    y = rng.normal(scale=1e-4, size=(n, 2))
    velocity = np.zeros_like(y)
    gains = np.ones_like(y)
    rate = max(n / 48.0, 50.0)
    for it in range(iterations):
        exaggeration = 12.0 if it < 250 else 1.0
        kernel = 1.0 / (1.0 + squared_distances(y))
        np.fill_diagonal(kernel, 0.0)
        q = np.maximum(kernel / kernel.sum(), 1e-12)
        # dKL/dy_i = 4 sum_j (p_ij - q_ij) k_ij (y_i - y_j) = 4 (diag(W 1) - W) y, W = (P - Q) o K
        w = (exaggeration * p - q) * kernel
        gradient = 4.0 * (w.sum(1)[:, None] * y - w @ y)
        same_sign = np.sign(gradient) == np.sign(velocity)
        gains = np.clip(np.where(same_sign, gains * 0.8, gains + 0.2), 0.01, None)
        velocity = (0.5 if it < 250 else 0.8) * velocity - rate * gains * gradient
        y += velocity
        y -= y.mean(0)
        if progress and (it + 1) % 100 == 0:
            progress(it + 1, float((p * np.log(p / q)).sum()))
    return y


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--demos", required=True, type=Path, help="the demonstrations (a work folder's demos.h5)")
    parser.add_argument("--initial", required=True, type=Path, help="pi_1's initial data (a work folder's initial.h5)")
    parser.add_argument("--policy", action="append", default=[], metavar="NAME=FILE",
                        help="a final pi_2's occupancy.h5, with the name its panel gets (repeatable)")
    parser.add_argument("--out", required=True, type=Path, help="the PNG file to write")
    parser.add_argument("--view", default="expert", choices=VIEWS, help="the observation view (default: expert, O_E)")
    parser.add_argument("--points", type=int, default=500, help="observations drawn from each set (default 500)")
    parser.add_argument("--perplexity", type=float, default=30.0)
    parser.add_argument("--iterations", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=1, help="seeds the draws and the embedding")
    a = parser.parse_args()
    try:
        policies = []
        for spec in a.policy:
            name, sep, file = spec.partition("=")
            if not sep or not name or not file:
                raise InputError(f"--policy '{spec}': expected NAME=FILE")
            policies.append((name, Path(file)))
        names = [name for name, _ in policies]
        for name in names:
            if name in ("demonstrations", "pi_1") or names.count(name) > 1:
                raise InputError(f"--policy '{name}': the name is taken; each panel needs its own")
        if a.points < 2:
            raise InputError(f"--points {a.points}: need at least 2")
        if not a.perplexity > 0:
            raise InputError(f"--perplexity {a.perplexity}: must be positive")
        if a.iterations < 1:
            raise InputError(f"--iterations {a.iterations}: need at least 1")
        sets = [("demonstrations", a.demos), ("pi_1", a.initial)] + policies
        written = embed_and_plot(sets, a.view, a.points, a.perplexity, a.iterations, a.seed, a.out)
    except InputError as e:
        print(f"hoil-tsne: {e}", file=sys.stderr)
        return 2
    print(f"hoil-tsne: wrote {written[0]} and {written[1]}")
    return 0


TABLE_HEADER = "set,episode,step,x,y\n"


def require_outputs(out):
    """--out is a PNG file; the table beside it (the same name with .csv) is new or an earlier
    t-SNE table, never another file of that name (a run's metrics.csv, say)."""
    out = Path(out)
    if out.suffix.lower() != ".png":
        raise InputError(f"--out '{out}': expected a .png file name")
    table = out.with_suffix(".csv")
    if table.exists():
        try:
            with open(table) as f:
                first = f.readline()
        except OSError as e:
            raise InputError(f"{table}: cannot be read ({e.strerror})") from None
        if first != TABLE_HEADER:
            raise InputError(f"{table}: exists and is not a t-SNE table (its first line is not "
                             f"'{TABLE_HEADER.strip()}'); the coordinates would replace it: choose another --out")


def embed_and_plot(sets, view, points, perplexity, iterations, seed, out):
    """Reads, draws, embeds and plots `sets` ((name, file), demonstrations first); returns the
    PNG's and the CSV's paths."""
    require_outputs(out)
    import numpy as np
    rng = np.random.default_rng(seed)
    drawn, labels, where = [], [], []
    width = None
    for name, file in sets:
        values, steps = read_view(file, view)
        if width is not None and values.shape[1] != width:
            raise InputError(f"{file}: the '{view}' view has {values.shape[1]} features, {sets[0][1]} has {width}")
        width = values.shape[1]
        pick = np.sort(rng.choice(values.shape[0], size=min(points, values.shape[0]), replace=False))
        drawn.append(values[pick])
        labels.extend([name] * len(pick))
        where.extend(steps[i] for i in pick)
    x = np.concatenate(drawn)
    spread = x.std(0)
    x = (x - x.mean(0)) / np.where(spread > 0, spread, 1.0)
    print(f"hoil-tsne: {x.shape[0]} points ({', '.join(f'{len(d)} {n}' for d, (n, _) in zip(drawn, sets))}), "
          f"{width} features of the '{view}' view")
    y = tsne(x, perplexity, iterations, seed,
             lambda it, kl: print(f"  iteration {it:5d}  KL divergence {kl:.4f}", flush=True))
    out = Path(out)
    table = out.with_suffix(".csv")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        with open(table, "w") as f:
            f.write(TABLE_HEADER)
            for label, (episode, step), (px, py) in zip(labels, where, y):
                f.write(f"{label},{episode},{step},{px:.6g},{py:.6g}\n")
        plot(y, np.array(labels), [n for n, _ in sets], view, out)
    except OSError as e:
        raise InputError(f"{out}: cannot be written ({e})") from None
    return out, table


def plot(y, labels, names, view, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = names[1:]
    fig, axes = plt.subplots(1, len(panels), figsize=(max(5.5, 4.2 * len(panels)), 4.6), squeeze=False)
    for ax, name in zip(axes[0], panels):
        demos = y[labels == names[0]]
        other = y[labels == name]
        ax.scatter(demos[:, 0], demos[:, 1], s=6, alpha=0.5, color="tab:red", label=names[0])
        ax.scatter(other[:, 0], other[:, 1], s=6, alpha=0.5, color="tab:blue", label=name)
        ax.set_title(f"{names[0]} vs {name}")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.legend(loc="best", fontsize=8, markerscale=2)
    fig.suptitle(f"t-SNE of the '{view}' view, one embedding for all panels", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
