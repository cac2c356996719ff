#!/usr/bin/env python3
"""How far do a learner's figures move with its training seed? (issue 11)

Reads run directories holding the same learner cells over several training
seeds (e.g. docs/results/learners/table2_learners, its _seed2, _seed3 and
_seeds4to10), groups the cells by algorithm, graph, team size and failure
model, and prints a markdown table of every group with more than three
seeds: the mean, standard deviation, min-max and standard error of the
mean over all its seeds, the mean of seeds 1-3 alone (what a 3-seed table
shows) and whether that lies within two standard errors of the all-seed
mean. The figure is the greedy policy's exact RS (`exact_resiliency_score`;
the Monte Carlo `resiliency_score` where a cell has none). Then a summary
per algorithm, and with `--versus random_walk` (its cells among the
inputs: `random_walk`, or another learner such as `vdn`) how many
pre-deployment cells each learner beats by its 3-seed and by its all-seed
mean, and by more than two standard errors of the difference of the two
means. Usage:

    experiments/analysis/seed_spread.py [--versus random_walk] DIR [DIR ...]

e.g. `experiments/analysis/seed_spread.py docs/results/learners/table2_learners*`
"""
import json
import sys
from collections import defaultdict
from math import sqrt
from pathlib import Path
from statistics import mean, median, stdev

from beats_random_walk import failure_label  # the same failure labels


def figure(c):
    v = c.get("exact_resiliency_score")
    return c["resiliency_score"] if v is None else v


def groups_of(dirs):
    """(algorithm, graph, N, failures) -> {seed: RS}; a seed seen twice is an error."""
    groups = defaultdict(dict)
    for d in dirs:
        for c in json.loads((Path(d) / "results.json").read_text())["cells"]:
            key = (c["algorithm"], c["graph"], c["robots"], failure_label(c))
            if c["seed"] in groups[key]:
                sys.exit(f"{d}: seed {c['seed']} of {key} is already in another input")
            groups[key][c["seed"]] = figure(c)
    return groups


def main(argv):
    versus = None
    if argv[:1] == ["--versus"]:
        versus, argv = argv[1], argv[2:]
    if not argv:
        sys.exit(__doc__)
    groups = groups_of(argv)
    rows = []
    print("| algorithm | graph | N | failures | seeds | mean | sd | min-max | 2 SE | seeds 1-3 | within 2 SE |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for key in sorted(groups):
        seeds = groups[key]
        if key[0] == versus or len(seeds) <= 3 or not {1, 2, 3} <= seeds.keys():
            continue
        v = list(seeds.values())
        m, sd = mean(v), stdev(v)
        se2 = 2 * sd / sqrt(len(v))
        first = mean(seeds[s] for s in (1, 2, 3))
        inside = abs(first - m) <= se2
        rows.append((key, m, sd, max(v) - min(v), max(seeds[s] for s in (1, 2, 3)) - min(seeds[s] for s in (1, 2, 3)), se2, inside))
        print(f"| {key[0]} | {key[1]} | {key[2]} | {key[3]} | {len(v)} | {m:.3f} | {sd:.3f} | "
              f"{min(v):.3f}-{max(v):.3f} | {se2:.3f} | {first:.3f} | {'yes' if inside else '**no**'} |")
    if not rows:
        sys.exit("no cell has more than seeds 1-3")
    print()
    print("| algorithm | cells | median sd | median range, all seeds | median range, seeds 1-3 | median 2 SE | 3-seed mean within 2 SE |")
    print("|---|---|---|---|---|---|---|")
    for alg in sorted({r[0][0] for r in rows}):
        rs = [r for r in rows if r[0][0] == alg]
        print(f"| {alg} | {len(rs)} | {median(r[2] for r in rs):.3f} | {median(r[3] for r in rs):.3f} | "
              f"{median(r[4] for r in rs):.3f} | {median(r[5] for r in rs):.3f} | "
              f"{sum(r[6] for r in rs)} of {len(rs)} |")
    if versus:
        print()
        print(f"Pre-deployment cells where the mean is below `{versus}`'s "
              "(its seeds' mean), by seeds 1-3 / all seeds / all seeds by more than 2 SE "
              "of the difference:")
        print()
        print("| algorithm | cells | seeds 1-3 | all seeds | beyond 2 SE |")
        print("|---|---|---|---|---|")
        counts = defaultdict(lambda: [0, 0, 0, 0])
        for key, m, sd, _, _, se2, _ in rows:
            if not key[3].startswith("pre"):
                continue
            base = groups.get((versus,) + key[1:])
            if not base:
                continue
            bv = list(base.values())
            b = mean(bv)
            b_se2 = 2 * stdev(bv) / sqrt(len(bv)) if len(bv) > 1 else 0.0
            b_first = mean(base[s] for s in (1, 2, 3) if s in base) if base.keys() & {1, 2, 3} else b
            first = mean(groups[key][s] for s in (1, 2, 3))
            c = counts[key[0]]
            c[0] += 1
            c[1] += first < b_first
            c[2] += m < b
            c[3] += m + sqrt(se2**2 + b_se2**2) < b
        for alg, c in sorted(counts.items()):
            print(f"| {alg} | {c[0]} | {c[1]} | {c[2]} | {c[3]} |")


if __name__ == "__main__":
    main(sys.argv[1:])
