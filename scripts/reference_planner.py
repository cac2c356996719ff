#!/usr/bin/env python3
"""Independent reference fixed-path planner for rmures' Table II cells.

What it is
    A yardstick for the project's `resilient_planner`: it plans one fixed path
    per robot (p_i(0) = depot, consecutive nodes equal or adjacent) for the
    Table II model (graph MUSEUM or OFFICE, N robots at the depot, target
    start `uniform_excluding_depot_neighbourhood`, `random_walk` target,
    t_max = 2n, independent pre-deployment failures with probability rho,
    failed robots withdraw, no in-execution failures, capture `node`) and
    minimises the exact RS = E[T] / t_max.

    It is written from docs/semantics.md only; it does not read, import or
    port any Rust planner code (src/algo/planners/). Only numpy is used.

Exact objective
    E[T] = sum_A P(A) E[T | A] over alive sets A, and
    E[T | A] = sum_{t=0}^{t_max-1} P(not caught by step t | A) (T = t_max when
    never caught, so E[T] = sum_{t<t_max} P(T > t)). The state is the uncaught
    target mass per node for every alive set (2^N of them); a step multiplies
    by the random-walk matrix and zeroes the nodes held by that set's robots.
    Backward tables V_t (value of one unit of uncaught mass at a node after the
    capture check of step t) make E = sum_{s<t} |x_s| + x_t . V_t for any t,
    which scores a change of one robot's path on times a+1..b exactly from the
    forward mass at a and the backward values at b.

Search (iterated local search on exact gains)
    1. Construction: robots one at a time, each by a rolling horizon: at step
       t enumerate every h-step walk, score it exactly as if the robot stopped
       detecting after the walk (the alive-set tables without it), commit the
       first move.
    2. Descent: for every robot and window [a, a+w], enumerate every walk
       between the fixed endpoints (free end at the horizon) and take the best
       by exact score (window w = 4, 5-6 when kicks stall); whole-path time
       shifts of one robot (wait inserted at t, step dropped at s, or the
       reverse) and tail exchanges between two robots, both scored exactly
       from the forward/backward tables.
    3. Kicks: perturb one robot's segment (random walk / detour through a
       random node / tail re-plan with another horizon; start times biased to
       early steps, t ~ T U^2), descend locally, then accept by threshold:
       kept if E[T] improves or stays within 0.2% of the best so far
       (--accept; 0 = strict improvement), back to the best after 150 kicks
       without a new best; the best plan found is returned.
    The final plan is re-scored from scratch by the full evaluator.

Run (the interpreter needs numpy):
    python scripts/reference_planner.py --graph museum --robots 4 --rho 0.2 \
        --seconds 240 --seed 1 --out plan.json
    python scripts/reference_planner.py --evaluate docs/results/planners/thorough/table2_planners/results.json
    # all 18 Table II cells (about 75 CPU-min), then the experiment file of their plans:
    python scripts/reference_planner.py --all --seconds 240 --seed 1 --out-dir runs/reference \
        --yaml experiments/table2_reference_plans.yaml
    # rmures' figures for those plans against resilient_planner runs, as markdown:
    python scripts/reference_planner.py --compare docs/results/planners/reference/table2_plans/results.json \
        docs/results/planners/budget/table2_planners/results.json
"""
import argparse
import json
import os
import sys
import time

# one thread: the budget is CPU seconds, and BLAS threads only spin on a busy machine
for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
GRAPHS = os.path.join(os.path.dirname(HERE), "graphs")


# --------------------------------------------------------------------------
# graph and model
# --------------------------------------------------------------------------

def _label(s):
    s = s.strip().strip('"').strip("'")
    try:
        return int(s)
    except ValueError:
        return s


def load_graph(path):
    """Minimal reader for the project's graph YAML (depot, nodes, edges)."""
    depot, nodes, edges = None, None, []
    in_edges = False
    for raw in open(path):
        if raw.lstrip().startswith("#") or not raw.strip():
            continue
        line = raw.rstrip("\n")
        if not line.startswith(" ") and not line.startswith("-"):
            in_edges = False
            key, _, val = line.partition(":")
            key = key.strip()
            if key == "depot":
                depot = _label(val)
            elif key == "nodes":
                nodes = [_label(x) for x in val.strip().strip("[]").split(",") if x.strip()]
            elif key == "edges":
                in_edges = True
        elif in_edges and line.strip().startswith("- ["):
            a, b = line.strip()[2:].strip().strip("[]").split(",")
            edges.append((_label(a), _label(b)))
    if nodes is None:
        nodes = sorted({x for e in edges for x in e}, key=str)
    return nodes, edges, depot


class Model:
    def __init__(self, labels, edges, depot, robots, rho, t_max=None):
        self.labels = list(labels)
        self.idx = {l: i for i, l in enumerate(self.labels)}
        n = self.n = len(self.labels)
        adj = [set() for _ in range(n)]
        for a, b in edges:
            ia, ib = self.idx[a], self.idx[b]
            assert ia != ib, "self-loop"
            adj[ia].add(ib)
            adj[ib].add(ia)
        self.adj = adj
        self.closed = [sorted(adj[i] | {i}) for i in range(n)]
        P = np.zeros((n, n))
        for i in range(n):
            P[i, self.closed[i]] = 1.0 / len(self.closed[i])
        self.P = P
        self.PT = np.ascontiguousarray(P.T)
        dmax = max(len(c) for c in self.closed)
        nb = -np.ones((n, dmax), dtype=np.int64)
        for i in range(n):
            nb[i, :len(self.closed[i])] = self.closed[i]
        self.nb = nb
        # all-pairs hop distances
        dist = np.full((n, n), 10 ** 6, dtype=np.int64)
        for s in range(n):
            dist[s, s] = 0
            frontier = [s]
            d = 0
            while frontier:
                d += 1
                nxt = []
                for u in frontier:
                    for v in adj[u]:
                        if dist[s, v] > d:
                            dist[s, v] = d
                            nxt.append(v)
                frontier = nxt
        self.dist = dist
        self.depot = self.idx[depot]
        self.N = robots
        self.T = t_max if t_max is not None else 2 * n
        # start: uniform over nodes that are neither a robot's start nor adjacent to one
        starts = {self.depot}
        excluded = set(starts)
        for s in starts:
            excluded |= adj[s]
        prior = np.zeros(n)
        ok = [v for v in range(n) if v not in excluded]
        prior[ok] = 1.0 / len(ok)
        self.prior = prior
        # alive sets: bit r set = robot r functioning after deployment
        self.nS = 1 << robots
        w = np.ones(self.nS)
        for A in range(self.nS):
            for r in range(robots):
                w[A] *= (1.0 - rho) if (A >> r) & 1 else rho
        self.w = w
        self.rho = rho
        self.sets_with = [np.array([A for A in range(self.nS) if (A >> r) & 1]) for r in range(robots)]

    def path_index(self, label_paths):
        return np.array([[self.idx[l] for l in p] for p in label_paths], dtype=np.int64)

    def check_paths(self, paths):
        assert paths.shape == (self.N, self.T + 1), paths.shape
        for r in range(self.N):
            assert paths[r, 0] == self.depot, "path must start at the depot"
            for t in range(self.T):
                u, v = paths[r, t], paths[r, t + 1]
                assert u == v or v in self.adj[u], f"robot {r} jumps {u}->{v} at {t}"


def keep_tables(m, paths):
    """keep[A, t, v] = 1 unless a robot of alive set A stands on v at t."""
    T, n = m.T, m.n
    occ_r = np.zeros((m.N, T + 1, n), dtype=bool)
    ar = np.arange(T + 1)
    for r in range(m.N):
        occ_r[r, ar, paths[r]] = True
    occ = np.zeros((m.nS, T + 1, n), dtype=bool)
    for A in range(1, m.nS):
        low = (A & -A).bit_length() - 1
        occ[A] = occ[A & (A - 1)] | occ_r[low]
    return (~occ).astype(np.float64)


def exact_expected_time(m, paths):
    """Exact E[T] of fixed paths (full evaluation, independent of the search tables)."""
    m.check_paths(paths)
    keep = keep_tables(m, paths)
    x = m.prior[None, :] * keep[:, 0]
    et = np.zeros(m.nS)
    for t in range(1, m.T + 1):
        et += x.sum(axis=1)          # P(not caught by step t-1 | A)
        x = (x @ m.P) * keep[:, t]
    return float(et @ m.w)


def exact_rs(m, paths):
    return exact_expected_time(m, paths) / m.T


def monte_carlo_rs(m, paths, episodes, seed):
    """Plain simulation of the episode as semantics.md words it (sanity check)."""
    rng = np.random.default_rng(seed)
    n, T, N = m.n, m.T, m.N
    alive = rng.random((episodes, N)) >= m.rho
    starts = np.flatnonzero(m.prior > 0)
    pos = rng.choice(starts, size=episodes)
    cap = np.full(episodes, T)
    caught = np.zeros(episodes, dtype=bool)

    def check(t):
        hit = np.zeros(episodes, dtype=bool)
        for r in range(N):
            hit |= alive[:, r] & (paths[r, t] == pos)
        new = hit & ~caught
        cap[new] = t
        caught[new] = True

    check(0)
    deg = np.array([len(c) for c in m.closed])
    for t in range(1, T + 1):
        k = (rng.random(episodes) * deg[pos]).astype(np.int64)
        pos = np.where(caught, pos, m.nb[pos, k])
        check(t)
    return cap.mean() / T, 1.96 * cap.std(ddof=1) / np.sqrt(episodes) / T


# --------------------------------------------------------------------------
# search state with forward / backward tables
# --------------------------------------------------------------------------

class State:
    def __init__(self, m, paths):
        self.m = m
        self.paths = paths.copy()
        self.full_refresh()

    # tables -----------------------------------------------------------
    def full_refresh(self):
        m = self.m
        self.keep = keep_tables(m, self.paths)
        self.F = np.empty((m.nS, m.T + 1, m.n))
        self.V = np.empty((m.nS, m.T + 1, m.n))
        self._forward(np.arange(m.nS), 0)
        self._backward(np.arange(m.nS), m.T)
        self._score()

    def _forward(self, sets, t0):
        m, F, keep = self.m, self.F, self.keep
        if t0 == 0:
            F[sets, 0] = m.prior[None, :] * keep[sets, 0]
            t0 = 1
        x = F[sets, t0 - 1]
        for t in range(t0, m.T + 1):
            x = (x @ m.P) * keep[sets, t]
            F[sets, t] = x

    def _backward(self, sets, t0):
        m, V, keep = self.m, self.V, self.keep
        if t0 == m.T:
            V[sets, m.T] = 0.0
            t0 = m.T - 1
        v = V[sets, t0 + 1]
        for t in range(t0, -1, -1):
            v = 1.0 + (keep[sets, t + 1] * v) @ m.PT
            V[sets, t] = v

    def _score(self):
        m = self.m
        self.et = self.F[:, :m.T].sum(axis=(1, 2))
        self.total = float(self.et @ m.w)

    def set_keep_robot(self, r):
        """Recompute keep for the alive sets containing robot r."""
        m = self.m
        sets = m.sets_with[r]
        bit = 1 << r
        base = self.keep[sets ^ bit].copy()          # the others' masks
        ar = np.arange(m.T + 1)
        base[:, ar, self.paths[r]] = 0.0
        self.keep[sets] = base

    def refresh_robot(self, r, t_from=0):
        sets = self.m.sets_with[r]
        self.set_keep_robot(r)
        self._forward(sets, t_from)
        self._backward(sets, self.m.T)
        self._score()

    def snapshot(self):
        return (self.paths.copy(), self.keep.copy(), self.F.copy(), self.V.copy(),
                self.et.copy(), self.total)

    def restore(self, snap):
        self.paths, self.keep, self.F, self.V, self.et, self.total = (
            snap[0].copy(), snap[1].copy(), snap[2].copy(), snap[3].copy(), snap[4].copy(), snap[5])

    # window enumeration ---------------------------------------------------
    def enumerate_window(self, r, a, b, end_node, vend, x0=None, max_prefix=60000):
        """Every walk of robot r on times a+1..b from paths[r, a] (ending at
        end_node at b unless end_node is None), scored exactly over the alive
        sets containing r: sum_{s=a}^{b-1} |x_s| + x_b . vend.
        Returns (walks (K, b-a) node array, weighted scores (K,))."""
        m = self.m
        sets = m.sets_with[r]
        S = len(sets)
        keep_o = self.keep[sets ^ (1 << r)]
        X = (self.F[sets, a] if x0 is None else x0)[None]
        acc = np.zeros((1, S))
        ends = np.array([self.paths[r, a]])
        hist = np.zeros((1, 0), dtype=np.int64)
        for t in range(a + 1, b + 1):
            K = X.shape[0]
            acc = acc + X.sum(axis=2)
            Y = (X.reshape(K * S, m.n) @ m.P).reshape(K, S, m.n)
            Y *= keep_o[:, t][None]
            cand = m.nb[ends]
            valid = cand >= 0
            if end_node is not None:
                valid &= m.dist[np.where(valid, cand, 0), end_node] <= (b - t)
            par, col = np.nonzero(valid)
            if len(par) > max_prefix:      # keep memory bounded
                keep_i = np.random.default_rng(t).choice(len(par), max_prefix, replace=False)
                cur = np.flatnonzero(np.all(hist[par] == self.paths[r, a + 1:t][None], axis=1)
                                     & (cand[par, col] == self.paths[r, t]))
                keep_i = np.union1d(keep_i, cur)
                par, col = par[keep_i], col[keep_i]
            child = cand[par, col]
            X = Y[par]
            X[np.arange(len(par)), :, child] = 0.0
            acc = acc[par]
            ends = child
            hist = np.concatenate([hist[par], child[:, None]], axis=1)
        score = acc + np.einsum("ksn,sn->ks", X, vend)
        return hist, score @ m.w[sets]

    def window_move(self, r, a, w):
        """Best re-route of robot r on (a, b], b = min(a+w, T-1); endpoint fixed
        unless b = T-1 (the position at T never matters; p(T) := p(T-1)).
        Applies it if strictly better. Returns the gain in E[T]."""
        m = self.m
        T = m.T
        b = min(a + w, T - 1)
        if b <= a:
            return 0.0
        sets = m.sets_with[r]
        free = b == T - 1
        end_node = None if free else self.paths[r, b]
        if not free and b - a < 2:
            return 0.0
        hist, sc = self.enumerate_window(r, a, b, end_node, self.V[sets, b])
        cur_seg = self.paths[r, a + 1:b + 1]
        cur = np.flatnonzero(np.all(hist == cur_seg[None], axis=1))
        assert len(cur) == 1, "current walk missing from the enumeration"
        best = int(np.argmin(sc))
        gain = sc[cur[0]] - sc[best]
        if gain > 1e-12 * max(1.0, self.total):
            self.paths[r, a + 1:b + 1] = hist[best]
            if free:
                self.paths[r, T] = self.paths[r, T - 1]
            self.set_keep_robot(r)
            self._forward(sets, a + 1)
            return float(gain)
        return 0.0

    def finish_robot(self, r):
        """Backward tables and scores after a robot's forward-only updates."""
        self._backward(self.m.sets_with[r], self.m.T)
        self._score()

    def sweep_robot(self, r, w, t_lo=0, t_hi=None):
        m = self.m
        t_hi = m.T - 2 if t_hi is None else min(t_hi, m.T - 2)
        gain = 0.0
        for a in range(max(0, t_lo), t_hi + 1):
            gain += self.window_move(r, a, w)
        if gain > 0:
            self.finish_robot(r)
        return gain

    # moves scored from the tables alone ---------------------------------------
    def _cum(self, sets):
        """C[k, t] = sum_{s<t} |F[sets[k], s]| for t = 0..T."""
        m = self.m
        tot = self.F[sets].sum(axis=2)
        C = np.zeros((len(sets), m.T + 1))
        C[:, 1:] = np.cumsum(tot[:, :m.T], axis=1)
        return C

    def exchange_move(self, i, j):
        """Swap the tails of robots i and j after a step t (i takes j's
        positions from t+1 on and vice versa), where both new paths stay
        walks. Only the alive sets holding exactly one of i, j change, and for
        those E = C_t(A) + F_t(A) . V_t(A xor i xor j) exactly. Applies the
        best strict gain; returns it."""
        m = self.m
        T = m.T
        p = self.paths
        bi, bj = 1 << i, 1 << j
        sets = np.array([A for A in range(m.nS) if bool(A & bi) != bool(A & bj)])
        ts = np.arange(T - 1)
        ok = (m.dist[p[i, ts], p[j, ts + 1]] <= 1) & (m.dist[p[j, ts], p[i, ts + 1]] <= 1)
        if not ok.any():
            return 0.0
        C = self._cum(sets)
        other = sets ^ bi ^ bj
        new = C[:, :T - 1] + np.einsum("ktn,ktn->kt", self.F[sets, :T - 1], self.V[other, :T - 1])
        old = self.et[sets]
        gain = (old[:, None] - new).T @ m.w[sets]          # per t
        gain[~ok] = -np.inf
        t = int(np.argmax(gain))
        if gain[t] > 1e-12 * max(1.0, self.total):
            ti = p[i, t + 1:].copy()
            p[i, t + 1:] = p[j, t + 1:]
            p[j, t + 1:] = ti
            self.set_keep_robot(i)
            self.set_keep_robot(j)
            allsets = np.arange(m.nS)
            self._forward(allsets, t + 1)
            self._backward(allsets, T)
            self._score()
            return float(gain[t])
        return 0.0

    def shift_move(self, r, span=48):
        """Time shifts of one robot's segment: delay (wait inserted at t, a
        step dropped at s: q(tau) = p(tau-1) on t < tau <= s) or advance (step
        t dropped, wait inserted at s: q(tau) = p(tau+1) on t <= tau < s).
        The positions after s are unchanged, so E = sum_{tau<s} |x_tau| +
        x_s . V_s with the current V; all (t, s) pairs are scored by one batched
        forward pass per kind (s - t <= span). Applies the best strict gain;
        returns it."""
        m = self.m
        T = m.T
        p = self.paths[r]
        sets = m.sets_with[r]
        S = len(sets)
        keep_o = self.keep[sets ^ (1 << r)]
        F, V = self.F[sets], self.V[sets]
        C = self._cum(sets)
        wts = m.w[sets]
        cur = float(self.et[sets] @ wts)
        best = (1e-12 * max(1.0, self.total), None)
        # delay: trajectory t active from tau = t+1 (x_t = F_t)
        X = np.zeros((T, S, m.n))
        acc = np.zeros((T, S))
        for tau in range(1, T):
            t_new = tau - 1
            X[t_new] = F[:, t_new]
            acc[t_new] = C[:, t_new]
            lo = max(0, tau - span)
            act = slice(lo, tau)
            acc[act] += X[act].sum(axis=2)
            Y = (X[act].reshape(-1, m.n) @ m.P).reshape(tau - lo, S, m.n) * keep_o[:, tau][None]
            Y[:, :, p[tau - 1]] = 0.0
            X[act] = Y
            if m.dist[p[tau - 1], p[tau + 1]] <= 1:
                sc = (acc[act] + np.einsum("ksn,sn->ks", Y, V[:, tau])) @ wts
                k = int(np.argmin(sc))
                if cur - sc[k] > best[0]:
                    best = (cur - sc[k], ("delay", lo + k, tau))
        # advance: trajectory t (1 <= t) active from tau = t (x_{t-1} = F_{t-1})
        X = np.zeros((T, S, m.n))
        acc = np.zeros((T, S))
        valid_t = np.zeros(T, dtype=bool)
        for t in range(1, T - 1):
            valid_t[t] = m.dist[p[t - 1], p[t + 1]] <= 1
        for tau in range(1, T):
            X[tau] = F[:, tau - 1]
            acc[tau] = C[:, tau - 1]
            lo = max(1, tau - span)
            act = slice(lo, tau + 1)
            acc[act] += X[act].sum(axis=2)
            Y = (X[act].reshape(-1, m.n) @ m.P).reshape(tau + 1 - lo, S, m.n) * keep_o[:, tau][None]
            # score with the wait inserted at s = tau (q(tau) = p(tau)); the
            # trajectory started at t = tau would be no change at all
            if tau >= 2:
                sY = np.einsum("ksn,sn->ks", Y, V[:, tau]) - Y[:, :, p[tau]] * V[None, :, tau, p[tau]]
                sc = (acc[act] + sY) @ wts
                sc[~valid_t[lo:tau + 1]] = np.inf
                sc[tau - lo] = np.inf
                k = int(np.argmin(sc))
                if cur - sc[k] > best[0]:
                    best = (cur - sc[k], ("advance", lo + k, tau))
            if tau < T - 1:
                Y[:, :, p[tau + 1]] = 0.0
            X[act] = Y
        if best[1] is None:
            return 0.0
        kind, t, s = best[1]
        q = p.copy()
        if kind == "delay":
            q[t + 1:s + 1] = p[t:s]
        else:
            q[t:s] = p[t + 1:s + 1]
            q[s] = p[s]
        self.paths[r] = q
        self.paths[r, T] = self.paths[r, T - 1]
        for tt in range(T):
            assert m.dist[self.paths[r, tt], self.paths[r, tt + 1]] <= 1, (kind, t, s, tt)
        self.refresh_robot(r, 0)
        return float(best[0])

    # rolling-horizon (re-)planning of one robot ------------------------------
    def rolling_plan(self, r, t0, h, rng=None, noise=0.0):
        """Re-plan robot r from time t0 on (paths[r, :t0+1] kept) by a rolling
        horizon of h steps against the other robots' current paths; each walk
        is scored exactly as if robot r detected nothing after it (tables of
        the sets without r). Changes self.paths[r] and refreshes the tables."""
        m = self.m
        T = m.T
        sets = m.sets_with[r]
        vminus = self.V[sets ^ (1 << r)]          # r absent: unaffected by r's path
        keep_o = self.keep[sets ^ (1 << r)]
        x = self.F[sets, t0].copy()
        t = t0
        while t < T - 1:
            b = min(t + h, T - 1)
            hist, sc = self.enumerate_window(r, t, b, None, vminus[:, b], x0=x)
            if noise > 0 and rng is not None:
                sc = sc * (1.0 + noise * rng.standard_normal(len(sc)))
            best = hist[int(np.argmin(sc))]
            steps = best if b == T - 1 else best[:1]
            for u in steps:
                t += 1
                self.paths[r, t] = u
                x = (x @ m.P) * keep_o[:, t]
                x[:, u] = 0.0
        self.paths[r, T] = self.paths[r, T - 1]
        self.refresh_robot(r, 0)


# --------------------------------------------------------------------------
# the planner
# --------------------------------------------------------------------------

def construct(m, h):
    paths = np.full((m.N, m.T + 1), m.depot, dtype=np.int64)
    st = State(m, paths)
    # Robots not yet planned wait at the depot (the start law puts no mass on
    # the depot or its neighbours; they only catch mass that drifts back
    # there). Every score is exact for the plan as it stands; each robot is
    # then re-planned once against the finished others and kept if better.
    for r in range(m.N):
        st.rolling_plan(r, 0, h)
    for r in range(m.N):
        before = st.total
        snap = st.snapshot()
        st.rolling_plan(r, 0, h)
        if st.total > before:
            st.restore(snap)
    return st


def descend(st, rng, w, robots=None, t_lo=0, t_hi=None, max_rounds=50, deadline=None,
            shifts=True, exchanges=True):
    """Rounds of window re-routes (robots in random order, windows in time
    order), whole-path time shifts and tail exchanges, until a round gains
    nothing (or max_rounds / the deadline)."""
    m = st.m
    robots = list(range(m.N)) if robots is None else list(robots)
    total_gain = 0.0
    for _ in range(max_rounds):
        g = 0.0
        for r in rng.permutation(robots):
            g += st.sweep_robot(int(r), w, t_lo, t_hi)
            if deadline is not None and time.process_time() > deadline:
                return total_gain + g
        if shifts:
            for r in rng.permutation(robots):
                g += st.shift_move(int(r))
        if exchanges:
            for i in range(m.N):
                for j in range(i + 1, m.N):
                    g += st.exchange_move(i, j)
        total_gain += g
        if g <= 1e-12 * st.total:
            break
    return total_gain


def random_segment(m, rng, start, end, length):
    """Random walk of `length` steps from start, ending at end (None: free)."""
    seg = []
    u = start
    for k in range(length):
        rem = length - k - 1
        opts = m.closed[u]
        if end is not None:
            opts = [v for v in opts if m.dist[v, end] <= rem]
        u = opts[rng.integers(len(opts))]
        seg.append(u)
    return seg


def detour_segment(m, rng, start, end, length):
    """start -> shortest path to a random node z -> wait -> shortest path to end."""
    cands = [z for z in range(m.n)
             if m.dist[start, z] + (m.dist[z, end] if end is not None else 0) <= length]
    z = cands[rng.integers(len(cands))]

    def sp(u, v):
        out = []
        while u != v:
            u = min((x for x in m.adj[u] if m.dist[x, v] == m.dist[u, v] - 1),
                    key=lambda x: rng.random())
            out.append(u)
        return out

    first = sp(start, z)
    second = sp(z, end) if end is not None else []
    waits = length - len(first) - len(second)
    seg = first + [z] * waits + second
    if not first and waits > 0:
        pass
    assert len(seg) == length
    return seg


KICKS = ("random_walk", "detour", "tail_replan")


def kick(st, rng, w_base, bias=1.0):
    """Perturb one robot; returns (kind, robot, t_lo, t_hi) of the region touched.
    Start times are drawn as (T - 2) * U^bias: bias > 1 favours early steps,
    where most of the target mass is still uncaught."""
    m = st.m
    T = m.T
    r = int(rng.integers(m.N))
    u = rng.random()

    def when():
        return min(T - 3, int((T - 2) * rng.random() ** bias))

    if u < 0.15:
        t0 = when()
        h = int(rng.integers(3, 6))
        st.rolling_plan(r, t0, h, rng=rng, noise=0.05 * rng.random())
        return "tail_replan", r, t0 - w_base, T
    L = int(rng.integers(4, 17))
    a = when()
    b = min(a + L, T - 1)
    end = None if b == T - 1 else st.paths[r, b]
    if u < 0.55:
        kind, seg = "random_walk", random_segment(m, rng, st.paths[r, a], end, b - a)
    else:
        kind, seg = "detour", detour_segment(m, rng, st.paths[r, a], end, b - a)
    st.paths[r, a + 1:b + 1] = seg
    if b == T - 1:
        st.paths[r, T] = st.paths[r, T - 1]
    st.refresh_robot(r, a + 1)
    return kind, r, a - w_base - 2, b + 2


def plan(m, seconds, seed, log=print, w_base=4, construct_h=4, bias=2.0, accept=0.002):
    """Construction, full descent, then kicks with local descent, each kept
    only if the exact E[T] strictly improves (otherwise the previous plan is
    restored); a full descent (window w_base, shifts, exchanges) after every
    few kept kicks, and a sweep with wider windows when kicks stall."""
    rng = np.random.default_rng(seed)
    t_start = time.process_time()
    deadline = t_start + seconds
    st = construct(m, construct_h)
    log(f"construct h={construct_h}: RS {st.total / m.T:.6f} ({time.process_time() - t_start:.1f}s)")
    descend(st, rng, w_base, deadline=deadline)
    log(f"descent w={w_base}: RS {st.total / m.T:.6f} ({time.process_time() - t_start:.1f}s)")
    stats = {k: [0, 0] for k in KICKS}
    stats["wide_sweeps"] = [0, 0]
    kicks = kept = since = 0
    best_snap, best_total = st.snapshot(), st.total
    while time.process_time() < deadline:
        kicks += 1
        snap = st.snapshot()
        before = st.total
        kind, r, lo, hi = kick(st, rng, w_base, bias)
        descend(st, rng, w_base, t_lo=lo, t_hi=hi, max_rounds=4, shifts=False)
        st.shift_move(r)
        for j in range(m.N):
            if j != r:
                st.exchange_move(min(r, j), max(r, j))
        stats[kind][0] += 1
        if st.total < before - 1e-12 * before or (
                accept > 0 and st.total < best_total * (1 + accept) and st.total != before):
            kept += 1
            stats[kind][1] += 1
            if kept % 5 == 0:
                descend(st, rng, w_base, deadline=deadline)
            if st.total < best_total - 1e-12 * best_total:
                best_snap, best_total = st.snapshot(), st.total
                since = 0
            else:
                since += 1
        else:
            st.restore(snap)
            since += 1
        if accept > 0 and since and since % 150 == 0:
            st.restore(best_snap)
            if since % 100 == 0 and time.process_time() < deadline:
                wide = w_base + 1 + (since // 100 + 1) % 2
                b0 = st.total
                descend(st, rng, wide, max_rounds=1, deadline=deadline)
                stats["wide_sweeps"][0] += 1
                stats["wide_sweeps"][1] += int(st.total < b0)
                log(f"  wide sweep w={wide}: RS {st.total / m.T:.6f}")
        if kicks % 100 == 0:
            log(f"  kicks {kicks} kept {kept} RS {st.total / m.T:.6f} "
                f"({time.process_time() - t_start:.1f}s)")
    if st.total > best_total:
        st.restore(best_snap)
    stats["kicks"], stats["kept"] = kicks, kept
    used = time.process_time() - t_start
    return st, used, stats


# --------------------------------------------------------------------------
# all 18 cells, the experiment file, the comparison
# --------------------------------------------------------------------------

TABLE2_CELLS = [(g, n, r) for g in ("museum", "office") for n in (3, 4, 5) for r in (0.1, 0.2, 0.3)]

YAML_HEAD = """\
# The Table II cells under fixed plans found by an independent planner
# (scripts/reference_planner.py: Python and numpy, written from
# docs/semantics.md alone, without the Rust planners' code; sequential
# construction, then iterated local search on exact gains), evaluated by
# rmures: each cell's `fixed_paths` are that planner's plan for the cell.
# The planner's budget is in CPU seconds, so rerunning it on another
# machine gives other plans; this file, which holds them, reruns bit for
# bit. docs/planners.md ("An independent yardstick") compares the figures
# with `resilient_planner` cell by cell.
# Written by:
#   scripts/reference_planner.py --all --seconds {seconds:g} --seed {seed} --out-dir DIR --yaml experiments/table2_reference_plans.yaml
# Evaluate:
#   cargo run --release -- run experiments/table2_reference_plans.yaml --out docs/results/planners/reference/table2_plans
name: table2_reference_plans
seed: 1
graph: museum
robots: {{count: 3}}
target: {{motion: random_walk, start: uniform_excluding_depot_neighbourhood}}
failure: {{predeployment: 0.1, in_execution: 0.0, failed_robots: withdraw}}
capture: node
horizon: 2n
algorithm: random_walk
evaluation: {{runs: 1000, exact: true}}
sweep:
  graph+robots.count+failure.predeployment+algorithm:
"""


def cell_file(out_dir, g, n, r):
    return os.path.join(out_dir, f"{g}_N{n}_rho{r}.json")


def write_yaml(out_dir, path):
    """The experiment file of the 18 cells' plans (from --all's per-cell files)."""
    rows, seconds, seed = [], 0.0, 1
    for g, n, r in TABLE2_CELLS:
        d = json.load(open(cell_file(out_dir, g, n, r)))
        seconds, seed = max(seconds, d["seconds"]), d["seed"]
        paths = "[" + ", ".join("[" + ", ".join(str(x) for x in p) + "]" for p in d["paths"]) + "]"
        rows.append(f"    - [{g}, {n}, {r}, {{fixed_paths: {{paths: {paths}}}}}]"
                    f"  # {d['seconds']:.0f} CPU s, RS {d['exact_rs']:.10f}")
    with open(path, "w") as f:
        f.write(YAML_HEAD.format(seconds=round(seconds, -1), seed=seed) + "\n".join(rows) + "\n")


def compare(reference, others):
    """Markdown: the reference's exact RS per Table II cell (a rmures
    results.json of fixed_paths) against each other results.json's
    resilient_planner cells, in % of the reference."""
    def cells(path, alg):
        out = {}
        for c in json.load(open(path))["cells"]:
            if c["algorithm"] == alg:
                out[(c["graph"], c["robots"], round(c["rho_pre"], 6))] = c["exact_resiliency_score"]
        return out
    ref = cells(reference, "fixed_paths")
    cols = [(os.path.dirname(p).replace("docs/results/planners/", "") or p,
             cells(p, "resilient_planner")) for p in others]
    print("| cell | reference | " + " | ".join(name for name, _ in cols) + " |")
    print("|---|---|" + "---|" * len(cols))
    at_or_below = [0] * len(cols)
    for g, n, r in TABLE2_CELLS:
        k = (g, n, r)
        if k not in ref:
            continue
        row = [f"{g.upper()} N = {n}, rho {r}", f"{ref[k]:.5f}"]
        for j, (_, c) in enumerate(cols):
            if k in c:
                row.append(f"{c[k]:.5f} ({100 * (c[k] - ref[k]) / ref[k]:+.2f} %)")
                at_or_below[j] += c[k] <= ref[k]
            else:
                row.append("")
        print("| " + " | ".join(row) + " |")
    for (name, c), k in zip(cols, at_or_below):
        print(f"{name}: at or below the reference on {k} of {len(ref)} cells")


# --------------------------------------------------------------------------
# CLI
# --------------------------------------------------------------------------

def model_for(graph, robots, rho, t_max=None):
    path = graph if os.path.exists(graph) else os.path.join(GRAPHS, f"{graph}.yaml")
    labels, edges, depot = load_graph(path)
    return Model(labels, edges, depot, robots, rho, t_max)


def evaluate_file(path, mc=0):
    data = json.load(open(path))
    worst = 0.0
    rows = 0
    for c in data["cells"]:
        paths = c.get("greedy_paths")
        if not paths:
            continue
        m = model_for(c["graph"], c["robots"], c["rho_pre"], c["t_max"])
        assert c.get("rho_exec", 0.0) == 0.0 and c.get("capture", "node") == "node"
        assert c.get("target_motion", "random_walk") == "random_walk"
        assert c.get("failed_robots", "withdraw") == "withdraw"
        p = m.path_index(paths)
        rs = exact_rs(m, p)
        st = State(m, p)     # the search tables must agree too
        ref = c["exact_resiliency_score"]
        rel = abs(rs - ref) / abs(ref)
        rel_tab = abs(st.total / m.T - ref) / abs(ref)
        worst = max(worst, rel, rel_tab)
        line = (f"{c['algorithm']:18s} {c['graph']:7s} N={c['robots']} rho={c['rho_pre']:.1f} "
                f"ours {rs:.15f} file {ref:.15f} rel {rel:.2e} (tables {rel_tab:.2e})")
        if mc:
            mrs, hw = monte_carlo_rs(m, p, mc, 12345 + rows)
            line += f" MC {mrs:.5f}+-{hw:.5f}"
        print(line)
        rows += 1
    print(f"{rows} cells with paths; max relative error {worst:.3e}")
    return worst, rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--graph", default="museum")
    ap.add_argument("--robots", type=int, default=4)
    ap.add_argument("--rho", type=float, default=0.2)
    ap.add_argument("--t-max", type=int, default=None)
    ap.add_argument("--seconds", type=float, default=240.0, help="CPU seconds")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--window", type=int, default=4)
    ap.add_argument("--construct-h", type=int, default=4)
    ap.add_argument("--bias", type=float, default=2.0, help="kick start time ~ U^bias")
    ap.add_argument("--accept", type=float, default=0.002,
                    help="also accept a kick within this relative margin of the best (0: strict)")
    ap.add_argument("--out", default=None)
    ap.add_argument("--evaluate", default=None, help="results.json: re-score every cell's greedy_paths")
    ap.add_argument("--mc", type=int, default=0, help="with --evaluate: also Monte Carlo episodes per cell")
    ap.add_argument("--quiet", action="store_true")
    ap.add_argument("--all", action="store_true",
                    help="plan all 18 Table II cells in turn, one JSON each in --out-dir (kept ones skipped)")
    ap.add_argument("--out-dir", default="runs/reference", help="with --all: where the cells' JSON go")
    ap.add_argument("--yaml", default=None,
                    help="with --all: then write the experiment file of the 18 plans (fixed_paths) here")
    ap.add_argument("--compare", nargs="+", default=None, metavar="RESULTS",
                    help="markdown table: a rmures results.json of the reference plans, then results.json "
                         "files of resilient_planner runs")
    args = ap.parse_args(argv)

    if args.evaluate:
        worst, rows = evaluate_file(args.evaluate, args.mc)
        return 0 if rows and worst < 1e-9 else 1
    if args.compare:
        compare(args.compare[0], args.compare[1:])
        return 0
    if args.all:
        os.makedirs(args.out_dir, exist_ok=True)
        for g, n, r in TABLE2_CELLS:
            out = cell_file(args.out_dir, g, n, r)
            if os.path.exists(out):
                continue
            cell = [f"--graph={g}", f"--robots={n}", f"--rho={r}", f"--seconds={args.seconds}",
                    f"--seed={args.seed}", f"--out={out}", "--quiet"]
            main(cell)
        if args.yaml:
            write_yaml(args.out_dir, args.yaml)
        return 0

    m = model_for(args.graph, args.robots, args.rho, args.t_max)
    log = (lambda *a, **k: None) if args.quiet else (lambda s: print(s, flush=True))
    st, used, stats = plan(m, args.seconds, args.seed, log=log, w_base=args.window,
                           construct_h=args.construct_h, bias=args.bias, accept=args.accept)
    st.paths[:, m.T] = st.paths[:, m.T - 1]
    rs = exact_rs(m, st.paths)                # full re-verification
    assert abs(rs - st.total / m.T) <= 1e-9 * rs, (rs, st.total / m.T)
    print(f"{args.graph} N={args.robots} rho={args.rho}: exact RS {rs:.10f} "
          f"(E[T] {rs * m.T:.6f}, {used:.1f} CPU s)")
    if args.out:
        out = {
            "graph": args.graph, "robots": args.robots, "rho": args.rho, "t_max": m.T,
            "seed": args.seed, "seconds": round(used, 2), "exact_rs": rs,
            "exact_expected_time": rs * m.T, "stats": stats,
            "paths": [[m.labels[v] for v in p] for p in st.paths],
        }
        with open(args.out, "w") as f:
            json.dump(out, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
