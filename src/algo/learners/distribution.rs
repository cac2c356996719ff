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

/// The atoms `z_k = v_min + k delta`, `k = 0..atoms`.
#[derive(Debug, Clone, Copy, PartialEq)]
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
