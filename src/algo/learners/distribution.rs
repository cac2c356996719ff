//! Categorical distributions over the cost-to-go for the distributional
//! learners (`pd_fac`, `drl_searcher`; baselines.md sections 4-5): the
//! support, the C51 projection, and the distributional Bellman target.
//!
//! The support is `M` atoms `z_k = v_min + k delta` on `[v_min, v_max]`
//! (paper: 51 atoms on `[1, 2n]`), the cost-to-go `Z` being the steps until
//! capture. The target of a transition is `Tz = cost + z'` under the next
//! state's distribution, or `Tz = cost` when this step captured; a `t_max`
//! cut-off is not a capture and bootstraps like any other step. `Tz` is
//! clamped to the support and projected onto it (C51): an atom between `z_l`
//! and `z_{l+1}` splits its mass in proportion to its distance.
//!
//! A network's categorical head ([`Support::predict`]) is one [`Mlp`] with
//! `atoms` outputs on the history encoding: the softmax of its logits for a
//! move is `p(z | s, a)`; a robot acts to minimise `E[Z]`
//! ([`Support::greedy`], first minimum in closed-neighbourhood order).

use super::encoder::HistoryEncoder;
use crate::graph::{Graph, NodeId};
use crate::nn::head_estimate::HeadEstimate;
use crate::nn::{fast_mean, softmax, Mlp};
use serde::{Deserialize, Serialize};

/// The atoms `z_k = v_min + k delta`, `k = 0..atoms`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Support {
    /// The first atom.
    pub v_min: f64,
    /// The last atom.
    pub v_max: f64,
    /// How many atoms (at least 2).
    pub atoms: usize,
}

impl Support {
    /// The spacing `delta` between atoms.
    pub fn delta(&self) -> f64 {
        (self.v_max - self.v_min) / (self.atoms - 1) as f64
    }
    /// Atom `k`.
    pub fn z(&self, k: usize) -> f64 {
        self.v_min + k as f64 * self.delta()
    }
    /// `E[Z]` of `probs`.
    pub fn mean(&self, probs: &[f64]) -> f64 {
        probs.iter().enumerate().map(|(k, &p)| p * self.z(k)).sum()
    }
    /// Adds `mass` at value `x` (clamped to the support) onto `out`, split
    /// between the two nearest atoms.
    pub fn add_projected(&self, x: f64, mass: f64, out: &mut [f64]) {
        let b = ((x.clamp(self.v_min, self.v_max) - self.v_min) / self.delta())
            .clamp(0.0, (self.atoms - 1) as f64);
        let l = b.floor() as usize;
        let u = b.ceil() as usize;
        if l == u {
            out[l] += mass;
        } else {
            out[l] += mass * (u as f64 - b);
            out[u] += mass * (b - l as f64);
        }
    }
    /// The projected target of a transition whose step costs `cost`: all
    /// mass at `cost` if `captured`, else `cost + z'` under `next`.
    pub fn bellman_target(&self, cost: f64, captured: bool, next: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|m| *m = 0.0);
        if captured {
            self.add_projected(cost, 1.0, out);
            return;
        }
        for (k, &p) in next.iter().enumerate() {
            if p != 0.0 {
                self.add_projected(cost + self.z(k), p, out);
            }
        }
    }
}

/// Buffers of one categorical-head pass.
#[derive(Debug, Clone, Default)]
pub struct HeadScratch {
    /// Hidden pre-activations of the last pass.
    pub pre: Vec<f64>,
    act: Vec<f64>,
    logits: Vec<f64>,
    /// `p(z | s, a)` of the last pass.
    pub probs: Vec<f64>,
    /// [`Support::greedy`]'s logits of every move, one after another.
    move_logits: Vec<f64>,
    /// [`Support::greedy`]'s estimated `E[Z]` of every move.
    estimates: Vec<f64>,
    /// [`Support::greedy_estimated`]'s margin of every move's estimate.
    margins: Vec<f64>,
}

impl Support {
    /// `p(z | s, dest)` of `net`'s head from the history projection `z`
    /// into `sc.probs` (pre-activations in `sc.pre`); returns `E[Z]`.
    pub fn predict(
        &self,
        enc: &HistoryEncoder,
        net: &Mlp,
        z: &[f64],
        dest: NodeId,
        sc: &mut HeadScratch,
    ) -> f64 {
        let h = net.hidden();
        sc.pre.resize(h, 0.0);
        sc.act.resize(h, 0.0);
        sc.logits.resize(self.atoms, 0.0);
        sc.probs.resize(self.atoms, 0.0);
        net.outputs_from_projection_plus(z, enc.n + dest, &mut sc.pre, &mut sc.act, &mut sc.logits);
        softmax(&sc.logits, &mut sc.probs);
        self.mean(&sc.probs)
    }

    /// The move from `p` of least `E[Z]` (first minimum in
    /// closed-neighbourhood order), the same move as
    /// [`Support::greedy_exact`] computes: each move's `E[Z]` is first
    /// estimated ([`crate::nn::fast_mean`]), and only the moves within twice
    /// the estimate's error bound of the least estimate are scored exactly
    /// ([`first_least`]). `sc`'s passes are left unspecified.
    pub fn greedy(
        &self,
        enc: &HistoryEncoder,
        net: &Mlp,
        g: &Graph,
        p: NodeId,
        z: &[f64],
        sc: &mut HeadScratch,
    ) -> NodeId {
        let moves = g.closed_neighbourhood(p);
        let a = self.atoms;
        sc.pre.resize(net.hidden(), 0.0);
        sc.act.resize(net.hidden(), 0.0);
        sc.move_logits.resize(moves.len() * a, 0.0);
        sc.estimates.clear();
        let delta = self.delta();
        for (&c, logits) in moves.iter().zip(sc.move_logits.chunks_exact_mut(a)) {
            net.outputs_from_projection_plus(
                z,
                enc.n + c as usize,
                &mut sc.pre,
                &mut sc.act,
                logits,
            );
            match fast_mean::softmax_mean_estimate(logits, self.v_min, delta) {
                Some(e) => sc.estimates.push(e),
                // a non-finite logit: the exact loop, as it always ran
                None => return self.greedy_exact(enc, net, g, p, z, sc).0,
            }
        }
        let bound = fast_mean::mean_error_bound(a, self.v_min.abs().max(self.v_max.abs()));
        sc.margins.clear();
        sc.margins.resize(moves.len(), bound);
        let (estimates, margins) = (
            std::mem::take(&mut sc.estimates),
            std::mem::take(&mut sc.margins),
        );
        sc.probs.resize(a, 0.0);
        let best = first_least(p, moves, &estimates, &margins, |j| {
            softmax(&sc.move_logits[j * a..(j + 1) * a], &mut sc.probs);
            self.mean(&sc.probs)
        });
        (sc.estimates, sc.margins) = (estimates, margins);
        best
    }

    /// [`Support::greedy`] with the head's logits estimated too
    /// ([`HeadEstimate`], `f32`): each move's margin adds the support's
    /// width times its logits' error bound (a logit change of `L` moves the
    /// mean by at most `width L / 2`) to the mean's bound (whose factor 2
    /// covers the exact path's own rounding of the exact logits), and the
    /// moves whose estimate is within the margins of the least are scored
    /// exactly ([`Support::predict`]), so the move is the exact loop's.
    pub fn greedy_estimated(
        &self,
        enc: &HistoryEncoder,
        est: &HeadEstimate,
        g: &Graph,
        p: NodeId,
        z: &[f64],
        sc: &mut HeadScratch,
    ) -> NodeId {
        let net = est.net();
        let moves = g.closed_neighbourhood(p);
        let a = self.atoms;
        sc.pre.resize(net.hidden(), 0.0);
        sc.act.resize(net.hidden(), 0.0);
        sc.logits.resize(a, 0.0);
        sc.estimates.clear();
        sc.margins.clear();
        let (delta, width) = (self.delta(), (self.v_max - self.v_min).abs());
        let base = fast_mean::mean_error_bound(a, self.v_min.abs().max(self.v_max.abs()));
        for &c in moves {
            net.hidden_from_projection_plus(z, enc.n + c as usize, &mut sc.pre, &mut sc.act);
            let logit_bound = est.logits(&sc.act, &mut sc.logits);
            match fast_mean::softmax_mean_estimate(&sc.logits, self.v_min, delta) {
                Some(e) if logit_bound.is_finite() => {
                    sc.estimates.push(e);
                    sc.margins.push(base + width * logit_bound);
                }
                // a logit beyond f32 or not finite: the exact loop
                _ => return self.greedy_exact(enc, net, g, p, z, sc).0,
            }
        }
        let (estimates, margins) = (
            std::mem::take(&mut sc.estimates),
            std::mem::take(&mut sc.margins),
        );
        let best = first_least(p, moves, &estimates, &margins, |j| {
            self.predict(enc, net, z, moves[j] as NodeId, sc)
        });
        (sc.estimates, sc.margins) = (estimates, margins);
        best
    }

    /// [`Support::greedy`] by its definition: every move's `E[Z]` from its
    /// exact softmax ([`Support::predict`]), the move and that expectation.
    pub fn greedy_exact(
        &self,
        enc: &HistoryEncoder,
        net: &Mlp,
        g: &Graph,
        p: NodeId,
        z: &[f64],
        sc: &mut HeadScratch,
    ) -> (NodeId, f64) {
        let mut best = (p, f64::INFINITY);
        for &c in g.closed_neighbourhood(p) {
            let e = self.predict(enc, net, z, c as NodeId, sc);
            if e < best.1 {
                best = (c as NodeId, e);
            }
        }
        best
    }
}

/// The exact loop's move (first strict minimum of the exact means in
/// closed-neighbourhood order, `p` if none is below infinity) from
/// estimates of the moves' means within `margins` of the exact ones: the
/// moves whose estimate is within its margin of the least upper end
/// `min_j (estimates_j + margins_j)` are the only ones that can be the
/// least, and `exact(j)` scores them, in order (one move, most of the time:
/// none is then scored).
fn first_least(
    p: NodeId,
    moves: &[u32],
    estimates: &[f64],
    margins: &[f64],
    mut exact: impl FnMut(usize) -> f64,
) -> NodeId {
    let upper = (0..moves.len())
        .map(|j| estimates[j] + margins[j])
        .fold(f64::INFINITY, f64::min);
    let near = (0..moves.len()).filter(|&j| estimates[j] - margins[j] <= upper);
    let mut count = near.clone();
    if let (Some(only), None) = (count.next(), count.next()) {
        return moves[only] as NodeId;
    }
    let mut best = (p, f64::INFINITY);
    for j in near {
        let e = exact(j);
        if e < best.1 {
            best = (moves[j] as NodeId, e);
        }
    }
    best.0
}

impl Support {
    /// Each robot's path of least expected cost-to-go at every step
    /// (`t = 0..=t_max`): the greedy policy of categorical heads.
    pub fn greedy_paths(
        &self,
        enc: &HistoryEncoder,
        nets: &[Mlp],
        g: &Graph,
        starts: &[NodeId],
        t_max: u32,
    ) -> Vec<Vec<NodeId>> {
        let sc = std::cell::RefCell::new(HeadScratch::default());
        enc.greedy_paths_by(nets, starts, t_max, |net, p, z| {
            self.greedy(enc, net, g, p, z, &mut sc.borrow_mut())
        })
    }
}

/// The mixture `sum_i w_i dists[i]` into `out` (cleared first).
pub fn mixture(weights: &[f64], dists: &[&[f64]], out: &mut [f64]) {
    out.iter_mut().for_each(|m| *m = 0.0);
    for (&w, d) in weights.iter().zip(dists) {
        for (m, &p) in out.iter_mut().zip(d.iter()) {
            *m += w * p;
        }
    }
}

/// The cross-entropy `-sum_k target_k ln p_k`.
pub fn cross_entropy(target: &[f64], p: &[f64]) -> f64 {
    -target
        .iter()
        .zip(p)
        .filter(|(&m, _)| m != 0.0)
        .map(|(&m, &q)| m * q.max(f64::MIN_POSITIVE).ln())
        .sum::<f64>()
}

/// `d/dl_i` of `cross_entropy(target, sum_j w_j softmax(l_j))` at robot
/// `i`'s logits, where `probs = softmax(l_i)`, `w` its weight and `mix`
/// the mixture: `-w p_k (g_k - sum_j p_j g_j)`, `g = target / mix`. With one
/// robot of weight 1 this is `p - target`. Written into `out`.
pub fn mixture_logit_gradient(target: &[f64], mix: &[f64], probs: &[f64], w: f64, out: &mut [f64]) {
    let g = |k: usize| {
        if target[k] == 0.0 {
            0.0
        } else {
            target[k] / mix[k].max(f64::MIN_POSITIVE)
        }
    };
    let mean: f64 = (0..probs.len()).map(|k| probs[k] * g(k)).sum();
    for (k, o) in out.iter_mut().enumerate() {
        *o = -w * probs[k] * (g(k) - mean);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The projection by its definition: atom `k` gets the mass of every
    /// value within one spacing of it, weighted by the triangle kernel.
    fn brute_force(s: &Support, values: &[(f64, f64)]) -> Vec<f64> {
        (0..s.atoms)
            .map(|k| {
                values
                    .iter()
                    .map(|&(x, p)| {
                        let x = x.clamp(s.v_min, s.v_max);
                        p * (1.0 - (x - s.z(k)).abs() / s.delta()).max(0.0)
                    })
                    .sum()
            })
            .collect()
    }

    proptest! {
        /// The projection conserves mass and equals the brute-force kernel
        /// projection, for values inside and outside the support.
        #[test]
        fn projection_conserves_mass_and_matches_brute_force(
            atoms in 2usize..60,
            v_min in 0.0f64..5.0,
            width in 1.0f64..300.0,
            values in proptest::collection::vec((-50.0f64..400.0, 0.0f64..1.0), 1..30),
        ) {
            let s = Support { v_min, v_max: v_min + width, atoms };
            let total: f64 = values.iter().map(|v| v.1).sum();
            prop_assume!(total > 0.0);
            let values: Vec<(f64, f64)> = values.iter().map(|&(x, p)| (x, p / total)).collect();
            let mut out = vec![0.0; atoms];
            for &(x, p) in &values {
                s.add_projected(x, p, &mut out);
            }
            let sum: f64 = out.iter().sum();
            prop_assert!((sum - 1.0).abs() < 1e-12, "mass {sum}");
            let bf = brute_force(&s, &values);
            for k in 0..atoms {
                prop_assert!((out[k] - bf[k]).abs() < 1e-12, "atom {k}: {} vs {}", out[k], bf[k]);
            }
        }

        /// The Bellman target: a capture puts everything at the step's cost;
        /// otherwise the next distribution shifts by the cost (a `t_max`
        /// cut-off included), its mean by exactly the cost while nothing is clamped.
        #[test]
        fn bellman_target_shifts_or_stops(
            next in proptest::collection::vec(0.0f64..1.0, 51),
        ) {
            let s = Support { v_min: 1.0, v_max: 140.0, atoms: 51 };
            let total: f64 = next.iter().sum();
            prop_assume!(total > 0.0);
            let mut next: Vec<f64> = next.iter().map(|p| p / total).collect();
            let mut out = vec![0.0; 51];
            s.bellman_target(1.0, true, &next, &mut out);
            prop_assert_eq!(out[0], 1.0);
            prop_assert!((out.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            // keep the shifted mass inside the support: empty the last atoms
            let keep = 51 - (1.0 / s.delta()).ceil() as usize - 1;
            let tail: f64 = next[keep..].iter().sum();
            next[keep..].iter_mut().for_each(|p| *p = 0.0);
            next[0] += tail;
            s.bellman_target(1.0, false, &next, &mut out);
            prop_assert!((out.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            prop_assert!((s.mean(&out) - (1.0 + s.mean(&next))).abs() < 1e-9);
        }
    }
}
