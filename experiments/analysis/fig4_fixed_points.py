#!/usr/bin/env python3
"""Fig. 4 toy: which greedy profiles are TD fixed points of a tabular learner.

Two robots at D, actions {A, B, D}, one step, target at A w.p. 0.8 / B w.p. 0.2,
each robot out w.p. rho before it moves. Robot i plays its greedy action w.p.
1 - eps + eps/3 and each other action w.p. eps/3 (epsilon-greedy, uniform over
legal moves). For a fixed greedy profile (g1, g2) the TD targets are the
expected team rewards (100 on capture, -1 otherwise), so training converges to
the weighted least-squares fit of Q_tot = mix(Q_i of the alive robots) to them.
A profile is a fixed point if the fitted Q_i are greedy-consistent with it.
mix: 'sum' (VDN with failures) or 'lse' with temperature tau (V2DN).
The fit starts from Q = 0 (the log-sum-exp fit is not convex: it can have
several local fits). "--" means neither pure profile is a fixed point (the
greedy profile keeps switching; which one training ends in then depends on
the function approximator and the seed).
Pure Python, no dependencies:  python3 experiments/analysis/fig4_fixed_points.py
"""
import itertools, math

ACTS = "ABD"
P_T = {"A": 0.8, "B": 0.2}

def mix(qs, kind, tau):
    if kind == "sum":
        return sum(qs), [1.0] * len(qs)
    m = max(qs)
    e = [math.exp((q - m) / tau) for q in qs]
    s = sum(e)
    return m + tau * math.log(s), [x / s for x in e]

def fit(profile, rho, eps, kind, tau, iters=3000, lr=0.5):
    pa = lambda g, a: (1 - eps + eps / 3) if a == g else eps / 3
    cases = []  # (weight, alive robots, actions, expected reward)
    for alive in [(0,), (1,), (0, 1)]:
        pal = (rho if 0 not in alive else 1 - rho) * (rho if 1 not in alive else 1 - rho)
        for acts in itertools.product(ACTS, repeat=len(alive)):
            w = pal
            for r, a in zip(alive, acts):
                w *= pa(profile[r], a)
            p_cap = sum(p for node, p in P_T.items() if node in acts)
            cases.append((w, alive, acts, 100 * p_cap - (1 - p_cap)))
    mass = [[sum(w for w, al, ac, _ in cases for rr, aa in zip(al, ac) if rr == r and aa == a)
             for a in ACTS] for r in range(2)]
    q = [[0.0] * 3 for _ in range(2)]
    for _ in range(iters):
        g = [[0.0] * 3 for _ in range(2)]
        for w, alive, acts, y in cases:
            qs = [q[r][ACTS.index(a)] for r, a in zip(alive, acts)]
            v, ws = mix(qs, kind, tau)
            for (r, a), wi in zip(zip(alive, acts), ws):
                g[r][ACTS.index(a)] += -2 * w * (y - v) * wi
        # per-entry step normalised by the entry's data weight (a diagonal Newton step)
        for r in range(2):
            for j in range(3):
                q[r][j] -= lr * g[r][j] / (2 * mass[r][j])
    return q

def consistent(profile, q):
    return all(max(range(3), key=lambda j: q[r][j]) == ACTS.index(profile[r]) for r in range(2))

if __name__ == "__main__":
    eps = 0.1
    print(f"epsilon = {eps}; D = disperse (A, B) is a fixed point, C = conglomerate (A, A) is one")
    print("mixer        " + "  ".join(f"rho={r:<4}" for r in (0.1, 0.2, 0.25, 0.3, 0.4)))
    for kind, tau in [("sum", 1)] + [("lse", t) for t in (1, 3, 10, 30, 100, 300)]:
        row = []
        for rho in (0.1, 0.2, 0.25, 0.3, 0.4):
            d = consistent("AB", fit("AB", rho, eps, kind, tau))
            c = consistent("AA", fit("AA", rho, eps, kind, tau))
            row.append(("D" if d else "-") + ("C" if c else "-"))
        name = "vdn (sum)" if kind == "sum" else f"v2dn tau={tau}"
        print(f"{name:<13}" + "  ".join(f"{x:<8}" for x in row))
