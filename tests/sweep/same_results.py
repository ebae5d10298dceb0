#!/usr/bin/python3
"""same-results: do two hoil-sweep results trees hold the same results?

  same_results.py RESULTS_A RESULTS_B [--ignore wall_seconds,env_steps_per_second]

compares RESULTS_A/results.csv with RESULTS_B/results.csv, and the two curves.csv, cell by cell
(task, algo, budget, seed) and, within a cell's curve, evaluation by evaluation, on every column
but the --ignore'd ones (by default the wall-time columns): the cells are deterministic by seed, so
returns and query counts must match exactly, whether the sweep ran on one machine, under MPI or as
a job array. Exit status: 0 when they match, 1 naming the first differing cell and column, 2 for a
missing or unreadable file.
"""
import argparse
import csv
import sys
from collections import defaultdict
from pathlib import Path

KEY = ["task", "algo", "budget", "seed"]


def read_cells(path):
    """The rows of a CSV file grouped by cell, in file order within a cell; and its columns."""
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            columns = reader.fieldnames or []
    except OSError as e:
        print(f"same-results: {path}: {e.strerror}", file=sys.stderr)
        sys.exit(2)
    missing = [k for k in KEY if k not in columns]
    if missing:
        print(f"same-results: {path}: missing column(s) {', '.join(missing)}", file=sys.stderr)
        sys.exit(2)
    cells = defaultdict(list)
    for row in rows:
        cells[f"{row['task']}/{row['algo']}/budget-{row['budget']}/seed-{row['seed']}"].append(row)
    return cells, columns


def difference(name, a, b, ignored):
    """Where table `name` of tree a differs from tree b, or None."""
    (cells_a, columns_a), (cells_b, columns_b) = read_cells(a / name), read_cells(b / name)
    compared = [c for c in columns_a if c not in ignored]
    if compared != [c for c in columns_b if c not in ignored]:
        return f"{name}: columns {columns_a} against {columns_b}"
    if cells_a.keys() != cells_b.keys():
        return f"{name}: cells {sorted(cells_a)} against {sorted(cells_b)}"
    for cell, rows_a in cells_a.items():
        rows_b = cells_b[cell]
        if len(rows_a) != len(rows_b):
            return f"{name}: cell {cell}: {len(rows_a)} rows against {len(rows_b)}"
        for line, (row_a, row_b) in enumerate(zip(rows_a, rows_b), 1):
            for column in compared:
                if row_a[column] != row_b[column]:
                    return (f"{name}: cell {cell}, its row {line}: column {column} is '{row_a[column]}' in {a}, "
                            f"'{row_b[column]}' in {b}")
    return None


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("a", type=Path, help="a results tree")
    p.add_argument("b", type=Path, help="another results tree")
    p.add_argument("--ignore", default="wall_seconds,env_steps_per_second",
                   help="comma-separated columns not compared (default: the wall-time columns)")
    args = p.parse_args()
    ignored = {c.strip() for c in args.ignore.split(",") if c.strip()}
    for name in ["results.csv", "curves.csv"]:
        if problem := difference(name, args.a, args.b, ignored):
            print(f"same-results: {problem}", file=sys.stderr)
            return 1
    print(f"same-results: {args.a} and {args.b} hold the same results.csv and curves.csv "
          f"(not comparing {', '.join(sorted(ignored))})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
