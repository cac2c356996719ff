//! Whole-path re-routing of one robot by a linearised best response
//! (`resilient_planner.reroutes`, issue 14).
//!
//! The window moves of the local search change a few steps of one path; a
//! robot whose whole route is in the wrong part of the graph needs a move
//! that re-plans all of it at once. This module proposes such a route in
//! one dynamic programme over `(t, node)`:
//! 1. the team without robot `r` is evaluated exactly, the target moving
//!    also where none of them is left (its forward vectors
//!    `M_t(A', v)` and backward covectors `W_t(A', v)` over the others'
//!    alive sets `A'`);
//! 2. robot `r` alive at `t` (probability `(1 - rho_pre) (1 - rho_exec)^t`)
//!    standing on `w` catches `M_t(A', w)`, worth `W_t(A', w)` steps each:
//!    the first-order gain `G_t(w) = sum_A' M_t(A', w) W_t(A', w)`;
//! 3. arriving from `v`, the mass it caught at `v` one step before and that
//!    would have moved to `w` is not there again: `C_t(v, w) = sum_A'
//!    M_{t-1}(A', v) Gamma(v, w) W_t(A', w)` where no other robot of `A'`
//!    stands on `w` (so staying does not count a resting target twice);
//! 4. the walk from `r`'s start maximising `sum_t (G_t - C_t)` is found by
//!    Viterbi (ties: the smallest predecessor; at `t_max`, the path's own
//!    end, else the smallest node); for a stretch `a..=b` of the
//!    path, the walk from `r`'s node at `a - 1` that re-joins it at `b + 1`.
//!
//! The gain is only a proposal: the planner scores the route exactly,
//! descends from it and keeps it on a strict exact gain. It applies to the
//! scenarios the dense evaluator handles locally (a non-reactive target,
//! `node` capture), `withdraw` failures and independent per-step (not
//! scheduled) failures; elsewhere it proposes nothing.

#![allow(clippy::needless_range_loop)]

use super::dense::Dense;
use super::tables::Tables;
use crate::graph::NodeId;
use crate::model::{CaptureRule, ExecFailures, Scenario};

/// One step's first-order gains ([`Others::step`]).
struct Step {
    gain: Vec<f64>,
    occupied: Vec<bool>,
}

/// `Gamma(v, x)` of the target's motion.
fn motion_prob(s: &Scenario, v: NodeId, x: NodeId) -> f64 {
    let mut p = 0.0;
    s.target.motion.for_each_successor(&s.graph, v, |y, q| {
        if y == x {
            p += q;
        }
    });
    p
}

/// The scenario without robot `r` (its start and failure probabilities removed).
fn without(s: &Scenario, r: usize) -> Option<Scenario> {
    let mut o = s.clone();
    o.starts.remove(r);
    o.failure.predeployment.remove(r);
    match &mut o.failure.in_execution {
        ExecFailures::PerStep(p) => {
            p.remove(r);
        }
        ExecFailures::Schedule(_) => return None,
    }
    Some(o)
}

/// Robot `r`'s probability of functioning at `t = 0..=t_max`.
fn survival(s: &Scenario, r: usize) -> Vec<f64> {
    let per_step = match &s.failure.in_execution {
        ExecFailures::PerStep(p) => p[r],
        ExecFailures::Schedule(_) => 0.0,
    };
    let mut alive = 1.0 - s.failure.predeployment[r];
    (0..=s.t_max)
        .map(|t| {
            if t > 0 {
                alive *= 1.0 - per_step;
            }
            alive
        })
        .collect()
}

/// Does the linearisation apply to `s` (a local, `withdraw`, per-step scenario)?
pub fn applies(s: &Scenario) -> bool {
    !s.target.motion.is_reactive()
        && s.capture == CaptureRule::Node
        && !s.failure.sensors()
        && matches!(s.failure.in_execution, ExecFailures::PerStep(_))
}

/// The exact tables of the team without robot `r`, for [`Others::route`].
pub struct Others {
    r: usize,
    rest: Tables,
    ns: usize,
    alive: Vec<f64>,
}

impl Others {
    /// The team of `paths` without robot `r`; `None` where the
    /// linearisation does not apply ([`applies`]).
    pub fn new(s: &Scenario, paths: &[Vec<NodeId>], r: usize) -> Option<Self> {
        if !applies(s) {
            return None;
        }
        let others = without(s, r)?;
        let mut rest: Vec<Vec<NodeId>> = paths.to_vec();
        rest.remove(r);
        let mut d = Dense::new(&others);
        // where the target is when none of the others is left matters here
        d.unwatched_moves = true;
        Some(Others {
            r,
            ns: d.ns,
            rest: Tables::without_alpha(&mut d, rest),
            alive: survival(s, r),
        })
    }

    /// The robot these tables leave out.
    pub fn robot(&self) -> usize {
        self.r
    }

    /// True if `paths` puts the other robots where these tables have them.
    pub fn matches(&self, paths: &[Vec<NodeId>]) -> bool {
        let mut others = paths.iter().enumerate().filter(|&(j, _)| j != self.r);
        self.rest
            .paths
            .iter()
            .all(|p| others.next().map(|(_, q)| q) == Some(p))
    }

    /// `G_t(x)` for every node, and where the others stand at `t` in each
    /// of their alive sets.
    fn step(&self, s: &Scenario, t: usize) -> Step {
        let (n, ns) = (s.num_nodes(), self.ns);
        let tb = &self.rest;
        let (m, w) = (tb.forward(t), tb.backward(t));
        let mut occupied = vec![false; ns * n];
        for set in 0..ns {
            for (j, p) in tb.paths.iter().enumerate() {
                if set >> j & 1 == 1 {
                    occupied[set * n + p[t]] = true;
                }
            }
        }
        let gain = (0..n)
            .map(|v| (0..ns).map(|set| m[v * ns + set] * w[v * ns + set]).sum())
            .collect();
        Step { gain, occupied }
    }

    /// The linearised gain of robot `r` moving `v -> x` into step `t`,
    /// where the target moves `v -> x` with probability `p`:
    /// `alive_t (G_t(x) - C_t(v, x))`.
    fn edge(&self, s: &Scenario, st: &Step, t: usize, (v, x): (NodeId, NodeId), p: f64) -> f64 {
        let (n, ns) = (s.num_nodes(), self.ns);
        let (m_prev, w) = (self.rest.forward(t - 1), self.rest.backward(t));
        let moved: f64 = (0..ns)
            .filter(|&set| !st.occupied[set * n + x])
            .map(|set| m_prev[v * ns + set] * p * w[x * ns + set])
            .sum();
        self.alive[t] * (st.gain[x] - moved)
    }

    /// The linearised gain of robot `r` taking `walk` at steps `a..=b` of
    /// `path` (and re-joining it at `b + 1`): what [`Others::route`] maximises.
    pub fn gain(&self, s: &Scenario, path: &[NodeId], a: usize, walk: &[NodeId]) -> f64 {
        let tm = s.t_max as usize;
        let b = a + walk.len() - 1;
        let at = |t: usize| {
            if t < a {
                path[t]
            } else if t <= b {
                walk[t - a]
            } else {
                path[t]
            }
        };
        (a..=(b + 1).min(tm))
            .map(|t| {
                let (v, x) = (at(t - 1), at(t));
                let st = self.step(s, t);
                self.edge(s, &st, t, (v, x), motion_prob(s, v, x))
            })
            .sum()
    }

    /// Robot `r`'s best walk for steps `a..=b` by the linearised gain, from
    /// its node at `a - 1` on `path` and re-joining `path` at `b + 1` (free
    /// at `t_max`); `1 <= a <= b <= t_max`.
    pub fn route(&self, s: &Scenario, path: &[NodeId], a: usize, b: usize) -> Vec<NodeId> {
        let g = &*s.graph;
        let (n, tm) = (s.num_nodes(), s.t_max as usize);
        let last = (b + 1).min(tm);
        let mut value = vec![f64::NEG_INFINITY; n];
        value[path[a - 1]] = 0.0;
        let mut from: Vec<Vec<u32>> = vec![vec![0; n]; last + 1 - a];
        let mut next = vec![0.0; n];
        for t in a..=last {
            let st = self.step(s, t);
            next.iter_mut().for_each(|x| *x = f64::NEG_INFINITY);
            for v in 0..n {
                if value[v] == f64::NEG_INFINITY {
                    continue;
                }
                for &x in g.closed_neighbourhood(v) {
                    let x = x as NodeId;
                    // the re-joining walk must reach path[b + 1] in time
                    if b < tm && g.distance(x, path[b + 1]) as usize > b + 1 - t {
                        continue;
                    }
                    let cand = value[v] + self.edge(s, &st, t, (v, x), motion_prob(s, v, x));
                    // strict: the smallest predecessor wins ties
                    if cand > next[x] {
                        next[x] = cand;
                        from[t - a][x] = v as u32;
                    }
                }
            }
            std::mem::swap(&mut value, &mut next);
        }
        // the end node at `last` (the re-joining node, or the best, smallest on ties)
        // (step t_max is worth nothing, so on ties keep the path's own end
        // rather than propose a change there alone)
        let end = if b < tm {
            path[b + 1]
        } else {
            let keep = path[tm];
            (0..n).fold(keep, |e, v| {
                if value[v] > value[e] || value[v] == value[e] && v < e && e != keep {
                    v
                } else {
                    e
                }
            })
        };
        let mut walk = vec![end; last + 1 - a];
        for t in (a + 1..=last).rev() {
            walk[t - 1 - a] = from[t - a][walk[t - a]] as NodeId;
        }
        walk.truncate(b + 1 - a);
        walk
    }
}
