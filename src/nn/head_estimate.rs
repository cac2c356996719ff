//! A categorical head's second layer in `f32` (AVX2 with fused
//! multiply-adds), with a bound on how far its logits are from the exact
//! `f64` ones: the first stage of the categorical learners' greedy move
//! ([`Support::greedy_estimated`]).
//!
//! The exact second layer loads each active unit's row of 51 `f64` weights
//! (13 AVX2 vectors); here the row is 7 vectors of `f32`, and the five
//! robots' heads fit the cache twice over. The logits are *not* the exact
//! ones: [`HeadEstimate::logits`] returns a bound `L` on
//! `|logit - exact logit|`, and a caller comparing means of softmaxes
//! widens its margin by `(v_max - v_min) L` (the mean moves by at most the
//! support's width times the largest logit change), then decides exactly
//! among the moves within it, so the decision keeps its bits.
//!
//! [`Support::greedy_estimated`]: crate::algo::learners::distribution::Support::greedy_estimated

use super::mlp::{active_units, Mlp, UNIT_BLOCK};

/// The largest head this runs (`8 MAX_VECTORS` outputs); larger ones take
/// the exact path.
const MAX_VECTORS: usize = 16;

/// A snapshot of one network's second layer in `f32`. It borrows the
/// network, so the network cannot change while the snapshot lives.
#[derive(Debug, Clone)]
pub struct HeadEstimate<'n> {
    net: &'n Mlp,
    /// Row length of `w2`: the outputs rounded up to a multiple of 8.
    stride: usize,
    /// `W2` in `f32`, unit-major, rows padded with zeros to `stride`.
    w2: Vec<f32>,
    /// `b2` in `f32`, padded with zeros to `stride`.
    b2: Vec<f32>,
    /// `max_k |W2[u][k]|` of every unit `u`.
    row_max: Vec<f64>,
    /// `max_k |b2[k]|`.
    b2_max: f64,
    /// `max |W2|`.
    w2_max: f64,
}

impl<'n> HeadEstimate<'n> {
    /// The snapshot of `net`, or `None` where this CPU lacks AVX2 or FMA or
    /// the head has no output or more than 128 (callers take the exact path).
    pub fn new(net: &'n Mlp) -> Option<Self> {
        if !Self::supported() || net.output() == 0 || net.output() > 8 * MAX_VECTORS {
            return None;
        }
        let (w2, b2) = net.second_layer_params();
        let o = net.output();
        let stride = o.div_ceil(8) * 8;
        let mut rows = vec![0.0f32; net.hidden() * stride];
        let mut row_max = Vec::with_capacity(net.hidden());
        for (row, w) in rows.chunks_exact_mut(stride).zip(w2.chunks_exact(o)) {
            row.iter_mut().zip(w).for_each(|(r, &w)| *r = w as f32);
            row_max.push(w.iter().fold(0.0f64, |m, w| m.max(w.abs())));
        }
        let mut bias = vec![0.0f32; stride];
        bias.iter_mut().zip(b2).for_each(|(r, &b)| *r = b as f32);
        let w2_max = row_max.iter().fold(0.0f64, |m, &w| m.max(w));
        Some(HeadEstimate {
            w2_max,
            net,
            stride,
            w2: rows,
            b2: bias,
            row_max,
            b2_max: b2.iter().fold(0.0f64, |m, b| m.max(b.abs())),
        })
    }

    /// Whether this CPU runs the estimate.
    fn supported() -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            false
        }
    }

    /// The network it was taken of.
    pub fn net(&self) -> &'n Mlp {
        self.net
    }

    /// Estimated logits `b2 + W2 act` (for the hidden activations `act`,
    /// as [`Mlp::hidden_from_projection_plus`] gives them) into `out`, and a
    /// bound on every logit's distance from the exact second layer's.
    ///
    /// The bound: with `k` active units and `u = 2^-24`, the estimate
    /// rounds each weight, bias and activation to `f32` once (relative
    /// `u` each) and each of its `k` fused multiply-adds once, so to first
    /// order every logit is within `(k + 3) u S` of `b2 + W2 act`, where
    /// `S = |b2| + sum_u |W2[u]| act_u`, at most `max|b2| + sum_u
    /// max|W2[u]| act_u`; the exact layer's own `k` roundings in `f64` add
    /// less than `(k + 1) 2^-53 S`. The bound returned is `(k + 5) u S`,
    /// 1 % more, plus `(k + 1) 1e-44 (1 + max|W2| + sum act)` for values
    /// that `f32` holds as subnormals. An activation or weight beyond
    /// `f32`'s range gives an infinite or NaN logit, which the caller must
    /// take as "no estimate".
    pub fn logits(&self, act: &[f64], out: &mut [f64]) -> f64 {
        let o = self.net.output();
        let mut sums = [0.0f32; 8 * MAX_VECTORS];
        // SAFETY: `new` returned a snapshot only where the CPU has AVX2
        // and FMA, and the stride is a multiple of 8 of at most 8 MAX_VECTORS.
        let (s, k, total) = unsafe {
            match self.stride / 8 {
                1 => self.sums::<1>(act, &mut sums),
                2 => self.sums::<2>(act, &mut sums),
                3 => self.sums::<3>(act, &mut sums),
                4 => self.sums::<4>(act, &mut sums),
                5 => self.sums::<5>(act, &mut sums),
                6 => self.sums::<6>(act, &mut sums),
                7 => self.sums::<7>(act, &mut sums),
                8 => self.sums::<8>(act, &mut sums),
                9 => self.sums::<9>(act, &mut sums),
                10 => self.sums::<10>(act, &mut sums),
                11 => self.sums::<11>(act, &mut sums),
                12 => self.sums::<12>(act, &mut sums),
                13 => self.sums::<13>(act, &mut sums),
                14 => self.sums::<14>(act, &mut sums),
                15 => self.sums::<15>(act, &mut sums),
                _ => self.sums::<16>(act, &mut sums),
            }
        };
        out[..o]
            .iter_mut()
            .zip(&sums)
            .for_each(|(x, &v)| *x = f64::from(v));
        let k = k as f64;
        let u = f64::from(f32::EPSILON) / 2.0;
        (k + 5.0) * u * 1.01 * (self.b2_max + s) + (k + 1.0) * 1e-44 * (1.0 + self.w2_max + total)
    }

    /// The `f32` sums of `V` vectors of 8 outputs into `out`; returns
    /// `sum_u max|W2[u]| act_u`, the active units' count and `sum_u act_u`.
    ///
    /// # Safety
    ///
    /// The CPU must have AVX2 and FMA, and `8 V` must be the stride.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn sums<const V: usize>(
        &self,
        act: &[f64],
        out: &mut [f32; 8 * MAX_VECTORS],
    ) -> (f64, usize, f64) {
        use std::arch::x86_64::*;
        debug_assert_eq!(self.stride, 8 * V);
        let h = self.net.hidden();
        let act = &act[..h];
        let mut acc = [_mm256_setzero_ps(); V];
        for (v, a) in acc.iter_mut().enumerate() {
            // SAFETY: `b2` holds `stride = 8 V` numbers.
            *a = unsafe { _mm256_loadu_ps(self.b2.as_ptr().add(8 * v)) };
        }
        let (mut s, mut k, mut total) = (0.0, 0, 0.0);
        let mut idx = [0; UNIT_BLOCK];
        for (at, chunk) in (0..).step_by(UNIT_BLOCK).zip(act.chunks(UNIT_BLOCK)) {
            for &u in active_units(chunk, &mut idx) {
                let u = at + usize::from(u);
                let a = act[u];
                s += a * self.row_max[u];
                total += a;
                k += 1;
                let va = _mm256_set1_ps(a as f32);
                let row = self.w2[u * self.stride..(u + 1) * self.stride].as_ptr();
                for (v, x) in acc.iter_mut().enumerate() {
                    // SAFETY: the row holds `8 V` numbers.
                    *x = _mm256_fmadd_ps(va, unsafe { _mm256_loadu_ps(row.add(8 * v)) }, *x);
                }
            }
        }
        for (v, a) in acc.iter().enumerate() {
            // SAFETY: `out` holds `8 MAX_VECTORS >= 8 V` numbers.
            unsafe { _mm256_storeu_ps(out.as_mut_ptr().add(8 * v), *a) };
        }
        (s, k, total)
    }

    #[cfg(not(target_arch = "x86_64"))]
    unsafe fn sums<const V: usize>(
        &self,
        _: &[f64],
        _: &mut [f32; 8 * MAX_VECTORS],
    ) -> (f64, usize, f64) {
        unreachable!("no snapshot without AVX2")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand_chacha::ChaCha8Rng;
    use rand_core::SeedableRng;

    proptest! {
        /// Every estimated logit is within the bound of the exact second
        /// layer's, for random networks and activations of very different
        /// sizes (products and weights that `f32` holds as subnormals or
        /// flushes among them), every head width up to 128.
        #[test]
        fn logits_are_within_their_bound(
            hidden in 1usize..300,
            outputs in 1usize..129,
            scale in prop_oneof![Just(1e-45), Just(1e-40), Just(1e-30), Just(1.0), Just(1e6)],
            act_scale in prop_oneof![Just(1e-40), Just(1.0), Just(1e12)],
            seed in any::<u64>(),
        ) {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut net = Mlp::new(4, hidden, outputs, &mut rng);
            let mut s = seed | 1;
            let mut next = || {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            };
            for w in net.params_mut() {
                *w = next() * scale;
            }
            let Some(est) = HeadEstimate::new(&net) else {
                return Ok(()); // a CPU without AVX2 and FMA: nothing to check
            };
            let act: Vec<f64> = (0..hidden).map(|_| next().max(0.0) * 3.0 * act_scale).collect();
            let mut exact = vec![0.0; outputs];
            let (w2, b2) = net.second_layer_params();
            crate::nn::mlp::second_layer(w2, b2, &act, &mut exact);
            let mut approx = vec![0.0; outputs];
            let bound = est.logits(&act, &mut approx);
            for k in 0..outputs {
                prop_assert!(
                    (approx[k] - exact[k]).abs() <= bound,
                    "output {k}: {} vs {}, bound {bound:e}", approx[k], exact[k]
                );
            }
        }
    }

    #[test]
    fn more_than_128_outputs_have_no_snapshot() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        assert!(HeadEstimate::new(&Mlp::new(2, 3, 129, &mut rng)).is_none());
    }
}
