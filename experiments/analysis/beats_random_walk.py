#!/usr/bin/env python3
"""Does each learner beat `random_walk`, cell by cell? (issue 11)

Reads one or more run directories whose cells hold learners and
`random_walk` over several seeds (e.g. experiments/table23_learners_adam.yaml
or table23_learners_n3.yaml), groups the cells by graph, team size and
failure model, and prints a markdown table: per cell, `random_walk`'s RS
(the mean of its seeds' Monte Carlo figures) and each learner's test RS as
results.json reports it (Monte Carlo of the sampled policy for the policy
learners, of the greedy one for the value learners) as "mean (min-max)" over
the seeds, in bold where the mean is below the random walk's. Then, per
learner, how many of the pre-deployment (Table II) and in-execution
(Table III) cells it beats, and the same by its greedy policy's exact RS
(`exact_resiliency_score`). Usage:

    experiments/analysis/beats_random_walk.py DIR [DIR ...]

e.g. `experiments/analysis/beats_random_walk.py docs/results/learners/table23_learners_adam`
"""
import json
import sys
from collections import defaultdict
from pathlib import Path
from statistics import mean


def failure_label(c):
    """`pre RHO` for a pre-deployment cell, `exec RHO` (or the schedule) otherwise."""
    if isinstance(c["rho_exec"], (int, float)) and c["rho_exec"] == 0:
        return f"pre {c['rho_pre']:g}"
    if c["rho_exec"] is None:
        # results.json names the schedule; older rows only in the sweep
        schedule = c.get("failure_schedule") or c["sweep"].get("failure", {}).get(
            "in_execution", {}
        ).get("schedule")
        return f"schedule {schedule}"
    return f"exec {c['rho_exec']:g}"


def main(dirs):
    cells = []
    for d in dirs:
        cells += json.loads((Path(d) / "results.json").read_text())["cells"]
    groups = defaultdict(lambda: defaultdict(list))
    for c in cells:
        key = (c["graph"], c["robots"], failure_label(c))
        groups[key][c["algorithm"]].append(c)
    learners = sorted({c["algorithm"] for c in cells} - {"random_walk"})
    print("| graph | N | failures | random_walk | " + " | ".join(learners) + " |")
    print("|---|---|---|---|" + "---|" * len(learners))
    wins = defaultdict(lambda: defaultdict(lambda: [0, 0]))
    for key in sorted(groups):
        algs = groups[key]
        if "random_walk" not in algs:
            continue
        rw = mean(c["resiliency_score"] for c in algs["random_walk"])
        table = "II" if key[2].startswith("pre") else "III"  # both readings
        row = [key[0], str(key[1]), key[2], f"{rw:.3f}"]
        for name in learners:
            runs = algs.get(name, [])
            if not runs:
                row.append("-")
                continue
            test = [c["resiliency_score"] for c in runs]
            text = f"{mean(test):.3f} ({min(test):.3f}-{max(test):.3f})"
            row.append(f"**{text}**" if mean(test) < rw else text)
            exact = [c["exact_resiliency_score"] for c in runs if c.get("exact_resiliency_score")]
            for figure, values in (("test", test), ("exact greedy", exact)):
                if values:
                    w = wins[name][(table, figure)]
                    w[0] += mean(values) < rw
                    w[1] += 1
        print("| " + " | ".join(row) + " |")
    print()
    for name in learners:
        parts = [
            f"{figure} RS beats it in {w[0]} of {w[1]} Table {table} cells"
            for (table, figure), w in sorted(wins[name].items())
        ]
        print(f"- {name}: " + "; ".join(parts))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
