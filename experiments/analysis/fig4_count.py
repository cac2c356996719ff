#!/usr/bin/env python3
"""Counts dispersing / conglomerating seeds per (algorithm, rho) in a
fig4_toy_learners results.json:  python3 experiments/analysis/fig4_count.py runs/fig4_toy_learners/results.json"""
import json, sys
from collections import defaultdict

cells = json.load(open(sys.argv[1]))["cells"]
count = defaultdict(lambda: [0, 0, 0])  # disperse, both to A, other
rhos = sorted({c["rho_exec"] for c in cells})
names = []
for c in cells:
    name = c["algorithm"] + (f" tau={c['temperature']:g}" if "temperature" in c else "")
    params = c["sweep"].get("algorithm", {}).get(c["algorithm"], {}) if isinstance(c["sweep"].get("algorithm"), dict) else {}
    if "dispersion" in params:
        name += f" disp={params['dispersion']:g}"
    if name not in names:
        names.append(name)
    a, b = c["greedy_paths"][0][1], c["greedy_paths"][1][1]
    k = 0 if {a, b} == {"A", "B"} else 1 if a == b == "A" else 2
    count[name, c["rho_exec"]][k] += 1
print("dispersing/conglomerating(both A)/other seeds; optimal: disperse iff rho < 0.25")
print(f"{'algorithm':<20}" + "".join(f"rho={r:<10}" for r in rhos))
for n in names:
    print(f"{n:<20}" + "".join(f"{'/'.join(map(str, count[n, r])):<14}" for r in rhos))
