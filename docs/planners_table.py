#!/usr/bin/env python3
"""Prints the planners' tables of docs/planners.md from results/*/results.json
and the paper's Tables II and III (shared/data/paper/*.csv).
Usage: python3 docs/planners_table.py PAPER_DIR RESULTS_DIR"""
import csv, json, os, sys

paper_dir, res_dir = sys.argv[1], sys.argv[2]
ALGS = ["V2DN", "VDN", "CE-PG", "PD-FAC", "DRL-Searcher", "MILP", "FHPE", "mSAC-Searcher"]


def paper(name, key):
    out = {}
    for row in csv.DictReader(open(os.path.join(paper_dir, name))):
        vals = {a: float(row[a]) for a in ALGS}
        best = min(vals, key=vals.get)
        out[(row["graph"].lower(), int(row["robots"]), float(row[key]))] = (vals["FHPE"], vals[best], best)
    return out


def load(dirname):
    """Cells of results/DIRNAME and of results/DIRNAME_<graph>_n<N> (split runs)."""
    out = []
    for d in sorted(os.listdir(res_dir)):
        if d == dirname or d.startswith(dirname + "_"):
            p = os.path.join(res_dir, d, "results.json")
            if os.path.exists(p):
                out += json.load(open(p))["cells"]
    return out


def rs(c):
    e = c.get("exact_resiliency_score")
    return (e, "exact") if e is not None else (c["resiliency_score"], "mc")


def fmt(v):
    return "-" if v is None else f"{v:.3f}"


def table(title, pap, rows_key, sources):
    # sources: list of (label, dirname, rho_of(cell))
    cells = {}
    for label, d, rho_of in sources:
        for c in load(d):
            k = (c["graph"], c["robots"], round(rho_of(c), 4))
            cells.setdefault(k, {})[label] = (rs(c), c)
    print(f"\n### {title}\n")
    print("| graph | N | rho | resilient_planner | fhpe (ours) | paper FHPE | paper best (algorithm) | planner beats paper best | fhpe beats paper best |")
    print("|---|---|---|---|---|---|---|---|---|")
    for k in sorted(pap):
        g, n, rho = k
        got = cells.get((g, n, round(rho, 4)), {})
        rp = got.get("resilient_planner")
        fh = got.get("fhpe")
        pf, pb, pa = pap[k]
        rpv = rp[0][0] if rp else None
        fhv = fh[0][0] if fh else None
        fh_s = "-" if fh is None else fmt(fhv) + ("" if fh[0][1] == "exact" else f" ±{fh[1]['ci95_half_width'] / fh[1]['t_max']:.3f}")
        beat = "-" if rpv is None else ("**yes**" if rpv < pb else "no")
        fbeat = "-" if fhv is None else ("**yes**" if fhv < pb else "no")
        print(f"| {g.upper()} | {n} | {rho} | {fmt(rpv)} | {fh_s} | {pf:.3f} | {pb:.3f} ({pa}) | {beat} | {fbeat} |")


SCHED = {
    3: {(8, 21): 0.04, (6, 14): 0.06, (4, 10): 0.08},
    4: {(6, 15, 28): 0.04, (4, 10, 18): 0.06, (3, 7, 13): 0.08},
    5: {(5, 11, 20, 33): 0.04, (3, 7, 13, 21): 0.06, (2, 6, 9, 16): 0.08},
}


def sched_rho(c):
    return SCHED[c["robots"]][tuple(c["failure_schedule"])]


t2 = paper("table2_predeployment_rs.csv", "rho_pre")
t3 = paper("table3_in_execution_rs.csv", "rho_exec")
table("Table II, pre-deployment failures", t2, "rho_pre",
      [(a, f"table2_planners_{a}", lambda c: c["rho_pre"]) for a in ("resilient_planner", "fhpe")])
table("Table III, reading 1: independent per-step failures (the paper's text)", t3, "rho_exec",
      [(a, f"table3_planners_{a}", lambda c: c["rho_exec"]) for a in ("resilient_planner", "fhpe")])
table("Table III, reading 2: the authors' failure schedules (baselines.md divergence 7)", t3, "rho_exec",
      [(a, f"table3_planners_schedule_n{n}_{a}", sched_rho) for a in ("resilient_planner", "fhpe") for n in (3, 4, 5)])

# planning times
print("\n### Planning time per cell (resilient_planner, one thread, shared machine)\n")
print("| experiment | graph | N | rho | prepare seconds |")
print("|---|---|---|---|---|")
for d in sorted(os.listdir(res_dir)):
    if "resilient_planner" not in d:
        continue
    tp = os.path.join(res_dir, d, "timings.json")
    if not os.path.exists(tp):
        continue
    tim = json.load(open(tp))
    tim = tim["cells"] if isinstance(tim, dict) else tim
    cells = load(d)
    for c, t in zip(cells, tim):
        rho = c.get("rho_exec") if c.get("rho_exec") else c["rho_pre"]
        if c.get("failure_schedule"):
            rho = f"schedule {c['failure_schedule']}"
        print(f"| {d} | {c['graph'].upper()} | {c['robots']} | {rho} | {t['prepare_seconds']:.1f} |")
