//! `resilient_planner`'s time shifts (`shifts`, issue 14): one robot's
//! stretch of its path moved one step later or earlier in time, a move
//! the window search cannot make (it changes every node of a long stretch
//! at once) and the one the independent planner of docs/planners.md had
//! that this planner lacked.
//!
//! - a *delay* at `t` to `s` waits at `t` and drops the step at `s`: the
//!   robot stands at `p(tau - 1)` for `t < tau <= s` (legal when `p(s - 1)`
//!   and `p(s + 1)` are one move apart, or `s = t_max`);
//! - an *advance* at `t` to `s` drops the step at `t` and waits at `s`: the
//!   robot stands at `p(tau + 1)` for `t <= tau < s` and at `p(s)` at `s`
//!   (legal when `p(t - 1)` and `p(t + 1)` are one move apart).
//!
//! For one `t`, every `s` shares the stretch up to it, so one dense pass
//! from the plan's `M_t` (or `M_{t-1}`) scores all of them: after the
//! shifted step `tau` one more step back onto the plan and the dot product
//! with the tables' `W` give the exact `E[T]` of ending the shift there.
//! Every score is exact (to rounding) for any model the dense evaluator
//! holds (reactive targets and the swap rule included); the caller keeps
//! a shift only on a strict gain of the recomputed tables.

use super::dense::{team_at, Dense};
use super::tables::Tables;
use crate::graph::NodeId;

/// A shift of robot `robot`: its nodes at steps `a..a + nodes.len()`
/// become `nodes`; `total` is the plan's exact `E[T]` after it.
#[derive(Debug, Clone, PartialEq)]
pub struct Shift {
    /// The robot shifted.
    pub robot: usize,
    /// Its first changed step.
    pub a: usize,
    /// Its nodes from step `a` on.
    pub nodes: Vec<NodeId>,
    /// The plan's exact `E[T]` after the shift.
    pub total: f64,
}

/// The best shift of robot `r` by at most `span` steps whose first
/// changed step lies in `starts` (inclusive; `None`: anywhere), if one
/// beats `bound` (the plan's `E[T]` less its tie margin).
pub fn best_shift(
    d: &mut Dense,
    tb: &mut Tables,
    r: usize,
    span: usize,
    starts: Option<(usize, usize)>,
    bound: f64,
) -> Option<Shift> {
    let tm = d.s.t_max as usize;
    if tm < 2 || span == 0 {
        return None;
    }
    let (lo, hi) = starts.unwrap_or((1, tm));
    // every `W` read is at a step after the first changed one
    tb.settle(d);
    tb.ready(d, 0, lo.max(1));
    let sc = d.s;
    let g = &*sc.graph;
    let mut pass = Pass::new(d, bound);
    let p = tb.paths[r].clone();
    // delays: the wait at `t`, so the first changed step is `t + 1`
    for t in lo.saturating_sub(1)..hi.min(tm) {
        pass.run(
            d,
            tb,
            r,
            t,
            span.min(tm - t),
            |tau| p[tau - 1],
            |s| (s == tm || g.is_move(p[s - 1], p[s + 1])).then(|| p[t..s].to_vec()),
        );
    }
    // advances: the step at `t` dropped (`t >= 1`), the wait at `s`
    for t in lo.max(1)..=hi.min(tm - 1) {
        if !g.is_move(p[t - 1], p[t + 1]) {
            continue;
        }
        let last = t.saturating_add(span).min(tm);
        pass.run(
            d,
            tb,
            r,
            t - 1,
            last - t,
            |tau| p[tau + 1],
            |s| Some(p[t + 1..=s + 1].to_vec()),
        );
    }
    pass.best
}

/// One dense pass's buffers and the best shift so far.
struct Pass {
    x: Vec<f64>,
    y: Vec<f64>,
    scratch: Vec<f64>,
    prev: Vec<NodeId>,
    pos: Vec<NodeId>,
    bound: f64,
    best: Option<Shift>,
}

impl Pass {
    fn new(d: &Dense, bound: f64) -> Self {
        let len = d.len();
        Pass {
            x: vec![0.0; len],
            y: vec![0.0; len],
            scratch: vec![0.0; len],
            prev: Vec::with_capacity(d.nr),
            pos: Vec::with_capacity(d.nr),
            bound,
            best: None,
        }
    }

    /// From the plan's `M_{t0}`, robot `r` stands at `node(tau)` at steps
    /// `t0 + 1 ..= t0 + steps` (the others on their paths). After step
    /// `tau`, `end(tau)` gives the shifted nodes from `t0 + 1` when the
    /// shift may end there (the robot back on its path at `tau + 1`), and
    /// that ending is scored exactly.
    #[allow(clippy::too_many_arguments)]
    fn run(
        &mut self,
        d: &mut Dense,
        tb: &Tables,
        r: usize,
        t0: usize,
        steps: usize,
        node: impl Fn(usize) -> NodeId,
        end: impl Fn(usize) -> Option<Vec<NodeId>>,
    ) {
        let tm = d.s.t_max as usize;
        let paths = &tb.paths;
        self.x.copy_from_slice(tb.forward(t0));
        let mut acc = tb.prefix(t0);
        let mut at = paths[r][t0];
        for tau in t0 + 1..=t0 + steps {
            team_at(paths, tau - 1, r, at, &mut self.prev);
            at = node(tau);
            team_at(paths, tau, r, at, &mut self.pos);
            let moves = (&self.prev[..], &self.pos[..]);
            d.step_from(
                tau as u32,
                moves,
                &self.x,
                &mut self.scratch,
                &mut self.y,
                None,
            );
            std::mem::swap(&mut self.x, &mut self.y);
            if tau < tm {
                acc += d.total(&self.x);
            }
            // every later term is non-negative
            let best = self.best.as_ref().map_or(self.bound, |b| b.total);
            if acc >= best {
                return;
            }
            let Some(nodes) = end(tau) else { continue };
            let total = if tau == tm {
                acc
            } else {
                // back on the plan at `tau + 1`: the plan's own steps on
                team_at(paths, tau, r, at, &mut self.prev);
                team_at(paths, tau + 1, r, paths[r][tau + 1], &mut self.pos);
                let moves = (&self.prev[..], &self.pos[..]);
                let t1 = (tau + 1) as u32;
                d.step_from(t1, moves, &self.x, &mut self.scratch, &mut self.y, None);
                acc + d.dot(&self.y, tb.backward(tau + 1))
            };
            if total < best {
                self.best = Some(Shift {
                    robot: r,
                    a: t0 + 1,
                    nodes,
                    total,
                });
            }
        }
    }
}
