#!/usr/bin/env python3
"""How close each protocol's figures are to the paper's (issue 16).

For every run directory given, matches its cells to the paper's Table II or
III (src/paper/figures.yaml) by graph, N and rho (a schedule by its column)
and prints, per run group, column and graph (and all cells), a markdown
row: the number of cells, the most seeds per cell, the mean of
ours - paper and the mean |ours - paper|. Columns are the algorithm, and for
cells with test-time exploration both `ALG eps=E` (Monte Carlo) and
`ALG greedy` (the same training's exact figure). Training seeds of one group
are averaged per cell first. Usage:

    experiments/analysis/protocol_fit.py [--table2 | --schedules] GROUP=DIR[,DIR...] ...

`--table2` keeps only Table II's cells (pre-deployment failures),
`--schedules` only Table III's cells under failure schedules, for run
directories that hold both tables (or both readings of Table III).

e.g. text=docs/results/learners/table2_learners,docs/results/learners/table2_learners_seed2
"""
import json
import sys
from collections import defaultdict
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
FIG = yaml.safe_load((ROOT / "src/paper/figures.yaml").read_text())


def paper_row(c):
    g, n = c["graph"].lower(), c["robots"]
    sched = c.get("failure_schedule")
    if c["targets"] != 1 or "reactive" in c["target_motion"]:
        return None
    if sched:
        rho = next((s["rho"] for s in FIG["schedules"] if s["robots"] == n and s["steps"] == sched), None)
        table = FIG["in_execution"]
    elif c["rho_pre"] > 0:
        rho, table = c["rho_pre"], FIG["predeployment"]
    else:
        rho, table = c["rho_exec"], FIG["in_execution"]
    for r in table:
        if r["graph"] == g and r["robots"] == n and abs(r["rho"] - rho) < 1e-9:
            return r["rs"]
    return None


def figures(c):
    alg = c["algorithm"]
    eps = c.get("test_epsilon")
    if eps is None:
        v = c["exact_resiliency_score"]
        yield alg, (v if v is not None else c["resiliency_score"])
    else:
        yield f"{alg} eps={eps}", c["resiliency_score"]
        if c.get("greedy_exact_resiliency_score") is not None:
            yield f"{alg} greedy", c["greedy_exact_resiliency_score"]


def main():
    args = sys.argv[1:]
    flags = {"--table2", "--schedules"}
    table2_only = "--table2" in args
    schedules_only = "--schedules" in args
    for arg in (a for a in args if a not in flags):
        group, dirs = arg.split("=", 1)
        per = defaultdict(list)  # (column, cell id) -> values over seeds
        paper = {}
        for d in dirs.split(","):
            for c in json.loads((Path(d) / "results.json").read_text())["cells"]:
                rs = paper_row(c)
                if rs is None or (table2_only and not c["rho_pre"] > 0):
                    continue
                if schedules_only and not c.get("failure_schedule"):
                    continue
                cid = (c["graph"], c["robots"], c["rho_pre"], c["rho_exec"], str(c.get("failure_schedule")))
                for col, v in figures(c):
                    per[(col, cid)].append(v)
                    paper[(col, cid)] = rs.get(c["algorithm"])
        cols = defaultdict(list)
        for (col, cid), vs in per.items():
            if paper[(col, cid)] is not None:
                d = sum(vs) / len(vs) - paper[(col, cid)]
                cols[(col, "all")].append(d)
                cols[(col, cid[0].upper())].append(d)
        for (col, graph), diffs in sorted(cols.items()):
            n = len(diffs)
            seeds = max(len(vs) for (c, _), vs in per.items() if c == col)
            print(
                f"| {group} | {col} | {graph} | {n} | {seeds} | {sum(diffs) / n:+.3f} "
                f"| {sum(abs(x) for x in diffs) / n:.3f} |"
            )


if __name__ == "__main__":
    main()
