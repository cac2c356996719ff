#!/usr/bin/env python3
"""Fig. 6 (10 x 10 grid, N = 1 ... 15) as markdown tables, from run directories.

Every run directory given holds Fig. 6 cells (experiments/fig6.yaml, one or
more algorithms). For each failure model (pre-deployment, in-execution) this
prints one table: a row per team size N, a column per algorithm, the exact
RS where the run has it, else the Monte Carlo RS with its 95 % half-width
(`0.190 ±0.012`); `-` where no run has the cell. A later directory's cell
replaces an earlier one's for the same algorithm, N and failure model, so
list an exact run after a Monte Carlo one to prefer it. A last line per
table says, per algorithm, whether RS falls at every step of N (the
paper's trend) and where it rises. Usage:

    experiments/analysis/fig6_table.py DIR [DIR ...]

e.g. experiments/analysis/fig6_table.py docs/results/fig6_v2dn docs/results/fig6_vdn
"""
import csv
import sys
from collections import defaultdict
from pathlib import Path


def cells(run: Path):
    with open(run / "results.csv", newline="") as f:
        for row in csv.DictReader(f):
            rho_pre, rho_exec = float(row["rho_pre"] or 0), float(row["rho_exec"] or 0)
            model = f"pre-deployment rho = {rho_pre:g}" if rho_pre > 0 else f"per-step rho = {rho_exec:g}"
            exact = row.get("exact_resiliency_score") or ""
            if exact:
                value, hw, text = float(exact), 0.0, f"{float(exact):.3f}"
            else:
                rs = float(row["resiliency_score"])
                hw = float(row["ci95_half_width"] or 0) / float(row["t_max"])
                value, text = rs, f"{rs:.3f} ±{hw:.3f}"
            yield model, row["algorithm"], int(row["robots"]), (value, hw), text


def trend(values):
    """Where RS rises from N - 1 to N; `(noise)` where the rise is within
    the two figures' 95 % half-widths."""
    rises = []
    for (_, (v, hv)), (n, (w, hw)) in zip(values, values[1:]):
        if w > v:
            rises.append(f"{n} (noise)" if w - v <= hv + hw else str(n))
    return "falls at every N" if not rises else "rises at N = " + ", ".join(rises)


def main(dirs):
    if not dirs:
        sys.exit(__doc__)
    table = defaultdict(dict)  # model -> (alg, N) -> ((value, half-width), text)
    for d in dirs:
        run = Path(d)
        if not (run / "results.csv").is_file():
            sys.exit(f"{run}: no results.csv (not a finished run directory)")
        for model, alg, n, value, text in cells(run):
            table[model][(alg, n)] = (value, text)
    for model in sorted(table, key=lambda m: not m.startswith("pre")):
        t = table[model]
        algs = sorted({a for a, _ in t})
        ns = sorted({n for _, n in t})
        print(f"\n##### Fig. 6, {model} (RS)\n")
        print("| N | " + " | ".join(algs) + " |")
        print("|---|" + "---|" * len(algs))
        for n in ns:
            print(f"| {n} | " + " | ".join(t.get((a, n), (None, "-"))[1] for a in algs) + " |")
        print()
        print("Trend: " + "; ".join(
            f"{a} {trend([(n, t[(a, n)][0]) for n in ns if (a, n) in t])}" for a in algs) + ".")


if __name__ == "__main__":
    main(sys.argv[1:])
