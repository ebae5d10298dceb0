#!/usr/bin/python3
"""The summaries of a data-parallel run's ranks (OUT/summary.json, OUT/rank-K/summary.json) agree:
every rank counts all ranks' steps and ends with the same policy, so the same final return.

  check_rank_summaries.py OUT RANKS
"""
import json
import sys
from pathlib import Path


def main():
    out, ranks = Path(sys.argv[1]), int(sys.argv[2])
    paths = [out / "summary.json"] + [out / f"rank-{k}" / "summary.json" for k in range(1, ranks)]
    try:
        summaries = [json.loads(p.read_text()) for p in paths]
    except (OSError, ValueError) as e:
        sys.exit(f"check_rank_summaries: {e}")
    lead = summaries[0]
    if lead.get("ranks") != ranks:
        sys.exit(f"check_rank_summaries: {paths[0]} records {lead.get('ranks')} ranks, expected {ranks}")
    for path, s in zip(paths[1:], summaries[1:]):
        for key in ("env_steps", "final_return_mean", "queries"):
            if s.get(key) != lead.get(key):
                sys.exit(f"check_rank_summaries: {key} is {s.get(key)} in {path} but {lead.get(key)} in {paths[0]}")
    print(f"check_rank_summaries: {ranks} ranks agree: {lead['env_steps']} steps, final return "
          f"{lead['final_return_mean']:.2f}, {lead.get('queries')} queries")


if __name__ == "__main__":
    main()
