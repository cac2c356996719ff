#!/usr/bin/env python3
"""Markdown table: exact RS of our V2DN / VDN cells beside the paper's figures.

python3 experiments/analysis/tables_vs_paper.py PAPER_CSV RESULTS_JSON [RESULTS_JSON ...]
PAPER_CSV: the paper's Table II or III as CSV (graph,robots,rho_*,V2DN,VDN,...).
Several results files with the same cells (e.g. training seeds) are
averaged: mean (min-max). For schedule runs, rho is read from the schedule's position in baselines.md's
list (0.04, 0.06, 0.08)."""
import csv, json, sys

SCHED = {
    3: {(8, 21): 0.04, (6, 14): 0.06, (4, 10): 0.08},
    4: {(6, 15, 28): 0.04, (4, 10, 18): 0.06, (3, 7, 13): 0.08},
    5: {(5, 11, 20, 33): 0.04, (3, 7, 13, 21): 0.06, (2, 6, 9, 16): 0.08},
}
paper = {}
for row in csv.DictReader(open(sys.argv[1])):
    rho = float(row.get("rho_pre") or row.get("rho_exec"))
    paper[row["graph"].lower(), int(row["robots"]), rho] = row
ours = {}
for f in sys.argv[2:]:
    for c in json.load(open(f))["cells"]:
        if c.get("failure_schedule"):
            rho = SCHED[c["robots"]][tuple(c["failure_schedule"])]
        elif c["rho_pre"] > 0:
            rho = c["rho_pre"]
        else:
            rho = c["rho_exec"]
        ours.setdefault((c["graph"].lower(), c["robots"], round(rho, 4), c["algorithm"]), []).append(c)
print("| graph | N | rho | V2DN ours | V2DN paper | VDN ours | VDN paper |")
print("|---|---|---|---|---|---|---|")
for (g, n, rho), row in sorted(paper.items()):
    def cell(a):
        cs = ours.get((g, n, round(rho, 4), a))
        if not cs:
            return ""
        v = [c["exact_resiliency_score"] for c in cs]
        if len(v) == 1:
            return f"{v[0]:.3f}"
        return f"{sum(v) / len(v):.3f} ({min(v):.2f}-{max(v):.2f})"
    v2, vd = cell("v2dn"), cell("vdn")
    if v2 or vd:
        print(f"| {g} | {n} | {rho:g} | {v2} | {row['V2DN']} | {vd} | {row['VDN']} |")
