#!/usr/bin/env python3
"""Table II: the planners' default search against the thorough one (issue 14).

Reads four run directories: the default and the thorough Table II runs (each
holding `resilient_planner` and `adaptive_planner` cells, or several
directories joined with a comma) and the default and thorough failure-free
team-size runs (experiments/team_size_no_failures*.yaml). Prints a markdown
table, a row per Table II cell: the exact RS of both planners under both
searches, the alive-set floor estimated from each team-size run
(`rho^N + sum_k C(N, k) (1 - rho)^k rho^(N - k) OPT_k`, with the best plan
found for `k` robots standing in for `OPT_k`; `rmures compare` prints the
paper's columns beside them). Then one line per planner: how
many cells the thorough search improved and by how much on average, and
whether `adaptive_planner` is ever worse than `resilient_planner`. Usage:

    experiments/analysis/thorough_table.py DEFAULT_T2[,DIR..] THOROUGH_T2 DEFAULT_TEAM THOROUGH_TEAM
    experiments/analysis/thorough_table.py --per-step DEFAULT_T3[,DIR..] THOROUGH_T3
    experiments/analysis/thorough_table.py --adaptive DEFAULT_T3 THOROUGH_ADAPTIVE THOROUGH_RESILIENT

The second form compares Table III (per-step failures, keyed by `rho_exec`,
or the authors' failure schedules, keyed by the schedule):
`resilient_planner`'s exact RS under both searches, no floor (a policy that
sees failures happen is not bounded by the team sizes'). The third form
puts `adaptive_planner`'s exact RS under both searches beside the thorough
`resilient_planner`'s and says where the closed loop is worse than the
fixed paths (it should be nowhere: it knows more).

e.g. (docs/results.md, "The thorough search"):

    P=docs/results/planners
    experiments/analysis/thorough_table.py \\
        $P/table2_planners_resilient_planner,$P/table2_planners_adaptive_planner \\
        $P/thorough/table2_planners $P/team_size_no_failures $P/thorough/team_size_no_failures
"""
import csv
import json
import sys
from math import comb
from pathlib import Path

PLANNERS = ("resilient_planner", "adaptive_planner")


def rows(dirs: str):
    for d in dirs.split(","):
        path = Path(d) / "results.csv"
        if not path.exists():
            sys.exit(f"{path}: no results.csv (is {d} a finished run directory?)")
        with open(path, newline="") as f:
            yield from csv.DictReader(f)


def exact(row) -> float:
    value = row.get("exact_resiliency_score") or ""
    if not value:
        sys.exit(f"cell {row.get('graph')} N={row.get('robots')}: no exact RS")
    return float(value)


def failure_key(row, rho: str):
    """The cell's failure level: `rho` as a number, or a schedule's steps."""
    if row[rho]:
        return float(row[rho])
    schedule = json.loads(row["sweep"]).get("failure.in_execution", {})
    if not isinstance(schedule, dict) or "schedule" not in schedule:
        sys.exit(f"cell {row['cell']} of {row['graph']}: no {rho} and no schedule")
    return tuple(schedule["schedule"])


def exact_figures(dirs: str, rho: str = "rho_pre"):
    """The planners' exact RS by ((graph, N, failure level), planner)."""
    out = {}
    for row in rows(dirs):
        if row["algorithm"] in PLANNERS:
            key = (row["graph"].lower(), int(row["robots"]), failure_key(row, rho))
            if (key, row["algorithm"]) in out:
                sys.exit(f"{dirs}: two {row['algorithm']} cells for {key} (one run directory per cell set)")
            out[(key, row["algorithm"])] = exact(row)
    return out


def fmt(x) -> str:
    """An RS as printed (`-` for a missing cell)."""
    return "-" if x is None else f"{x:.4f}"


def level(rho) -> str:
    """A cell's failure level as printed: the number, or the schedule's steps."""
    return f"{rho:g}" if isinstance(rho, float) else "steps " + ", ".join(map(str, rho))


def in_order(keys):
    """Cells by graph, team and failure level (numbers and schedules alike)."""
    return sorted(keys, key=lambda k: (k[0], k[1], str(k[2])))


def gains_line(planner: str, gains, worse_too: bool = False) -> str:
    """How often and by how much the thorough search beat the default one."""
    better = sum(x > 1e-12 for x in gains)
    line = (
        f"- {planner}: the thorough search is better in {better} of {len(gains)} cells, "
        f"by {100 * sum(gains) / len(gains):.1f} % on average (at most {100 * max(gains):.1f} %"
    )
    if worse_too:
        line += f", worse by at most {100 * max(0.0, -min(gains)):.1f} %"
    return line + ")."


def per_step(argv):
    """Table III reading 1: resilient_planner, default against thorough."""
    if len(argv) != 2:
        sys.exit(__doc__)
    default, thorough = exact_figures(argv[0], "rho_exec"), exact_figures(argv[1], "rho_exec")
    p = PLANNERS[0]
    cells = in_order(key for key, q in thorough if q == p)
    print(f"| graph | N | rho or schedule | {p} default | {p} thorough | change |")
    print("|---|---|---|---|---|---|")
    gains = []
    for key in cells:
        graph, n, rho = key
        d, t = default.get((key, p)), thorough[(key, p)]
        change = "-" if d is None else f"{100 * (t - d) / d:+.1f} %"
        print(f"| {graph.upper()} | {n} | {level(rho)} | {fmt(d)} | {t:.4f} | {change} |")
        if d is not None:
            gains.append((d - t) / d)
    print()
    if gains:
        print(gains_line(p, gains, worse_too=True))


def team(dirs: str):
    return {(r["graph"].lower(), int(r["robots"])): exact(r) for r in rows(dirs)}


def floor(opt, graph, n, rho):
    try:
        return rho**n + sum(
            comb(n, k) * (1 - rho) ** k * rho ** (n - k) * opt[(graph, k)] for k in range(1, n + 1)
        )
    except KeyError:
        return None


def adaptive(argv):
    """Table III: adaptive_planner default and thorough, resilient_planner thorough."""
    if len(argv) != 3:
        sys.exit(__doc__)
    default, thorough, fixed = (exact_figures(d, "rho_exec") for d in argv)
    a, r = PLANNERS[1], PLANNERS[0]
    cells = in_order(key for key, q in fixed if q == r)
    print(f"| graph | N | rho or schedule | {a} default | {a} thorough | {r} thorough |")
    print("|---|---|---|---|---|---|")
    gains, worse = [], []
    for key in cells:
        graph, n, rho = key
        d, t, f = default.get((key, a)), thorough.get((key, a)), fixed[(key, r)]
        print(f"| {graph.upper()} | {n} | {level(rho)} | {fmt(d)} | {fmt(t)} | {f:.4f} |")
        if d is not None and t is not None:
            gains.append((d - t) / d)
        if t is not None and t > f + 1e-12:
            worse.append(f"{graph.upper()} N={n} {level(rho)}")
    print()
    if gains:
        print(gains_line(a, gains))
    compared = sum(thorough.get((key, a)) is not None for key in cells)
    print(
        f"- {a} (thorough) is worse than {r} (thorough) in "
        + (", ".join(worse) if worse else "no cell")
        + f" (of the {compared} of {len(cells)} cells with both figures)."
    )


def main(argv):
    if argv[:1] == ["--per-step"]:
        return per_step(argv[1:])
    if argv[:1] == ["--adaptive"]:
        return adaptive(argv[1:])
    if len(argv) != 4:
        sys.exit(__doc__)
    default, thorough = exact_figures(argv[0]), exact_figures(argv[1])
    team_default, team_thorough = team(argv[2]), team(argv[3])
    cells = sorted({key for key, _ in thorough})
    head = ["graph", "N", "rho"]
    head += [f"{p} {s}" for p in PLANNERS for s in ("default", "thorough")]
    head += ["floor (default team sizes)", "floor (thorough team sizes)"]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    gains = {p: [] for p in PLANNERS}
    adaptive_worse = []
    for key in cells:
        graph, n, rho = key
        line = [graph.upper(), str(n), f"{rho:g}"]
        for p in PLANNERS:
            d, t = default.get((key, p)), thorough.get((key, p))
            line += [fmt(d), fmt(t)]
            if d is not None and t is not None:
                gains[p].append((d - t) / d)
        r, a = thorough.get((key, PLANNERS[0])), thorough.get((key, PLANNERS[1]))
        if r is not None and a is not None and a > r + 1e-12:
            adaptive_worse.append(key)
        line += [fmt(floor(team_default, graph, n, rho)), fmt(floor(team_thorough, graph, n, rho))]
        print("| " + " | ".join(line) + " |")
    print()
    for p, g in gains.items():
        if g:
            print(gains_line(p, g))
    print(
        "- adaptive_planner (thorough) is worse than resilient_planner (thorough) in "
        + (", ".join(f"{g} N={n} rho={r:g}" for g, n, r in adaptive_worse) if adaptive_worse else "no cell")
        + "."
    )


if __name__ == "__main__":
    main(sys.argv[1:])
