#!/usr/bin/env python3
"""How many robots of each learner's greedy policy park, and what it costs.

A robot *parks* when its greedy path stays on one node from some step on to
t_max (it never moves again). Greedy policies of learners on the discounted
history encoding can do this: once a robot has stayed a few steps its history
is close to a fixed point, so its greedy move stays the same. For each cell
of the given results.json files this prints the learner, graph, team, rho,
seed, exact RS, the team's coverage (distinct nodes on its greedy paths,
all robots together) and how many robots park (and from which step on;
rho_exec 0 for failure schedules), then the mean exact RS of the cells with
and without parked robots and the mean coverage, per learner and team size.

    python3 experiments/analysis/parking.py docs/results/learners/table2_learners*/results.json

Pure Python 3, no packages.
"""
import json
import sys
from collections import defaultdict


def parked_from(path, t_max):
    """The first step from which the path never moves, or None if it moves at the end."""
    path = list(path) + [path[-1]] * (t_max + 1 - len(path))
    t = len(path) - 1
    while t > 0 and path[t - 1] == path[t]:
        t -= 1
    return t if t < t_max // 2 else None


def main(files):
    rows = []
    for f in files:
        for c in json.load(open(f))["cells"]:
            paths = c.get("greedy_paths")
            rs = c.get("exact_resiliency_score")
            if not paths or rs is None:
                continue
            parked = [parked_from(p, c["t_max"]) for p in paths]
            n_parked = sum(p is not None for p in parked)
            covered = len(set().union(*(set(p) for p in paths)))
            rows.append((c["algorithm"], c["graph"], c["robots"], c.get("rho_pre") or 0.0, c.get("rho_exec") or 0.0, c["seed"], rs, n_parked, parked, covered))
    print(f"{'learner':<14} {'graph':<7} {'N':>2} {'rho_pre':>7} {'rho_exec':>8} {'seed':>4} {'exact RS':>8} {'covers':>6}  parked robots (from step)")
    for r in rows:
        steps = ", ".join(str(p) for p in r[8] if p is not None)
        print(f"{r[0]:<14} {r[1]:<7} {r[2]:>2} {r[3]:>7.2f} {r[4]:>8.2f} {r[5]:>4} {r[6]:>8.3f} {r[9]:>6}  {r[7]}" + (f" ({steps})" if steps else ""))
    by = defaultdict(lambda: ([], []))
    for r in rows:
        by[r[0]][1 if r[7] else 0].append(r[6])
    print()
    print(f"{'learner':<14} {'cells':>5} {'with parked':>11} {'RS, none parked':>15} {'RS, some parked':>15}")
    mean = lambda v: f"{sum(v) / len(v):.3f}" if v else "-"
    for k, (free, parked) in sorted(by.items()):
        print(f"{k:<14} {len(free) + len(parked):>5} {len(parked):>11} {mean(free):>15} {mean(parked):>15}")
    cover = defaultdict(list)
    for r in rows:
        cover[(r[0], r[1], r[2])].append(r[9])
    print()
    print(f"{'learner':<14} {'graph':<7} {'N':>2} {'cells':>5} {'mean nodes covered by the team':>31}")
    for (alg, graph, n), v in sorted(cover.items()):
        print(f"{alg:<14} {graph:<7} {n:>2} {len(v):>5} {sum(v) / len(v):>31.1f}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
