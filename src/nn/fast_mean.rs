//! A fast *estimate* of a softmax's mean, `sum_k e^{x_k - m} z_k / sum_k
//! e^{x_k - m}` with `z_k = z_0 + k delta`, for decisions that only compare
//! such means (the categorical learners' greedy move, [`Support::greedy`]).
//!
//! The exact path (`softmax` then the mean) calls the C library's `exp`
//! once per atom and divides once per atom; here `exp` is a 4-wide
//! polynomial (AVX2 when the CPU has it) and there is one division. The
//! estimate is *not* the exact path's bits, so it never enters a result:
//! [`mean_error_bound`] bounds how far the two can be apart, and a caller
//! that compares estimates must recompute exactly every candidate within
//! twice that bound of the best one (the decision is then the exact path's,
//! bit for bit). The bound is derived in [`mean_error_bound`]'s doc and the
//! estimate's `exp` is checked against the C library's in the tests.
//!
//! [`Support::greedy`]: crate::algo::learners::distribution::Support::greedy

/// The relative error bound of the estimate's `exp` that
/// [`mean_error_bound`] assumes (the tests check half of it). A decision
/// needs no more: the estimates only sort out the moves that cannot be
/// the least.
pub const EXP_REL_ERROR: f64 = 4e-11;

const LOG2E: f64 = std::f64::consts::LOG2_E;
/// fdlibm's split of ln 2: `k * LN2_HI` is exact for `|k| < 2^20`.
const LN2_HI: f64 = f64::from_bits(0x3FE6_2E42_FEE0_0000);
const LN2_LO: f64 = f64::from_bits(0x3DEA_39EF_3579_3C76);
/// `1.5 * 2^52`: adding it rounds to an integer held in the low bits.
const SHIFT: f64 = 6_755_399_441_055_744.0;
/// Below this argument the estimate's `exp` is 0 (true value below
/// `e^-708`, about `1.5 * 2^-1022`).
const LOWEST: f64 = -708.0;
/// Taylor coefficients `1 / i!`, `i = 9 ..= 0`: for `|r| <= ln 2 / 2` the
/// truncation error is below `1e-11` relative.
const POLY: [f64; 10] = [
    1.0 / 362_880.0,
    1.0 / 40_320.0,
    1.0 / 5_040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    0.5,
    1.0,
    1.0,
];

/// `e^x` for `x <= 0` (0 below [`LOWEST`]), scalar: the portable copy.
#[inline(always)]
pub fn exp_nonpositive(x: f64) -> f64 {
    if x < LOWEST {
        return 0.0;
    }
    let kf = x * LOG2E + SHIFT;
    let k = kf - SHIFT;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    let mut p = POLY[0];
    for &c in &POLY[1..] {
        p = p * r + c;
    }
    let ki = (kf.to_bits() as i64) - (SHIFT.to_bits() as i64);
    p * f64::from_bits(((ki + 1023) as u64) << 52)
}

/// How far the exact path's mean and [`softmax_mean_estimate`]'s can be
/// apart, for `atoms` atoms with `|z_k| <= z_abs_max` and finite logits.
///
/// Both start from the same `x_k = fl(l_k - m)` (`m` the largest logit, so
/// the largest term is `e^0 = 1` and the normaliser is at least 1), so both
/// approximate the same `E = sum e^{x_k} z_k / sum e^{x_k}`. With unit
/// roundoff `u = EPSILON / 2` and to first order: the exact path's `exp`
/// (within 1 ulp, counted as `2u`), its sum of `atoms` positive terms
/// (`(atoms - 1) u`), its divisions (`u`), products (`u`) and the mean's sum
/// (`(atoms - 1) u` of `sum p_k |z_k| <= z_abs_max`) give at most
/// `(2 atoms + 3) u z_abs_max`; the estimate (its `exp` within
/// [`EXP_REL_ERROR`], which enters the numerator and the normaliser, two
/// sums, products, one division) at most `(2 EXP_REL_ERROR + (2 atoms + 2)
/// u) z_abs_max`. Terms below `e^-708 < 2^-1020` that either path flushes
/// or holds as subnormals change a mean by less than `atoms 2^-1020
/// z_abs_max`. The bound returned is twice the sum, plus that.
pub fn mean_error_bound(atoms: usize, z_abs_max: f64) -> f64 {
    let a = atoms as f64;
    let first_order = 2.0 * EXP_REL_ERROR + (4.0 * a + 5.0) * (f64::EPSILON / 2.0);
    (2.0 * first_order + a * 4.0 * f64::MIN_POSITIVE) * z_abs_max
}

/// [`softmax_mean_estimate`]'s loop: `out = (sum_k e^{l_k - m} z_k,
/// sum_k e^{l_k - m})`, four atoms at a time (AVX2 if the CPU has it).
fn sums(logits: &[f64], m: f64, z0: f64, delta: f64, out: &mut [f64; 2]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU has AVX2 and FMA (checked just above).
        unsafe { sums_avx2(logits, m, z0, delta, out) };
        return;
    }
    sums_portable(logits, m, z0, delta, out)
}

/// [`sums`] one atom at a time.
fn sums_portable(logits: &[f64], m: f64, z0: f64, delta: f64, out: &mut [f64; 2]) {
    let (mut num, mut den) = (0.0, 0.0);
    for (k, &x) in logits.iter().enumerate() {
        let e = exp_nonpositive(x - m);
        num += e * (z0 + k as f64 * delta);
        den += e;
    }
    *out = [num, den];
}

/// [`sums`] in AVX2 lanes with fused multiply-adds (its bits need not be
/// the portable copy's): [`exp_nonpositive`]'s steps on four atoms at
/// once (a lane below [`LOWEST`] is zeroed by a mask, a NaN one makes the
/// sums NaN), the tail one by one.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn sums_avx2(logits: &[f64], m: f64, z0: f64, delta: f64, out: &mut [f64; 2]) {
    use std::arch::x86_64::*;
    let (vm, vlog2e, vshift) = (
        _mm256_set1_pd(m),
        _mm256_set1_pd(LOG2E),
        _mm256_set1_pd(SHIFT),
    );
    let (vhi, vlo, vlowest) = (
        _mm256_set1_pd(LN2_HI),
        _mm256_set1_pd(LN2_LO),
        _mm256_set1_pd(LOWEST),
    );
    let bias = _mm256_set1_epi64x(1023 - SHIFT.to_bits() as i64);
    let (vz0, vdelta, four) = (
        _mm256_set1_pd(z0),
        _mm256_set1_pd(delta),
        _mm256_set1_pd(4.0),
    );
    // the atoms' indices, so `z_k = z0 + k delta` is the exact path's
    let mut vk = _mm256_setr_pd(0.0, 1.0, 2.0, 3.0);
    let (mut num, mut den) = (_mm256_setzero_pd(), _mm256_setzero_pd());
    let mut nan = _mm256_setzero_pd();
    let chunks = logits.chunks_exact(4);
    let rest = chunks.remainder();
    for ch in chunks {
        // SAFETY: `ch` holds four f64.
        let x = _mm256_sub_pd(unsafe { _mm256_loadu_pd(ch.as_ptr()) }, vm);
        let keep = _mm256_cmp_pd::<_CMP_GE_OQ>(x, vlowest);
        nan = _mm256_or_pd(nan, _mm256_cmp_pd::<_CMP_UNORD_Q>(x, x));
        let kf = _mm256_add_pd(_mm256_mul_pd(x, vlog2e), vshift);
        let k = _mm256_sub_pd(kf, vshift);
        let r = _mm256_fnmadd_pd(k, vlo, _mm256_fnmadd_pd(k, vhi, x));
        let mut p = _mm256_set1_pd(POLY[0]);
        for &c in &POLY[1..] {
            p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(c));
        }
        let scale = _mm256_slli_epi64::<52>(_mm256_add_epi64(_mm256_castpd_si256(kf), bias));
        let e = _mm256_and_pd(_mm256_mul_pd(p, _mm256_castsi256_pd(scale)), keep);
        num = _mm256_fmadd_pd(e, _mm256_add_pd(vz0, _mm256_mul_pd(vk, vdelta)), num);
        den = _mm256_add_pd(den, e);
        vk = _mm256_add_pd(vk, four);
    }
    let (mut n4, mut d4) = ([0.0; 4], [0.0; 4]);
    // SAFETY: both arrays hold four f64.
    unsafe {
        _mm256_storeu_pd(n4.as_mut_ptr(), num);
        _mm256_storeu_pd(d4.as_mut_ptr(), den);
    }
    let (mut n, mut d) = (
        (n4[0] + n4[1]) + (n4[2] + n4[3]),
        (d4[0] + d4[1]) + (d4[2] + d4[3]),
    );
    let base = logits.len() - rest.len();
    for (l, &x) in rest.iter().enumerate() {
        let e = exp_nonpositive(x - m);
        n += e * (z0 + (base + l) as f64 * delta);
        d += e;
    }
    // a NaN logit makes the sums NaN, as in the portable copy
    if _mm256_movemask_pd(nan) != 0 {
        d = f64::NAN;
    }
    *out = [n, d];
}

/// An estimate of the mean of `z_k = z0 + k delta` under `softmax(logits)`,
/// within [`mean_error_bound`] of the exact path's, or `None` where a logit
/// is not finite (the caller then takes the exact path).
pub fn softmax_mean_estimate(logits: &[f64], z0: f64, delta: f64) -> Option<f64> {
    let m = logits.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut s = [0.0; 2];
    sums(logits, m, z0, delta, &mut s);
    let e = s[0] / s[1];
    // a NaN logit (skipped by the max) or an infinite one makes `e` NaN
    (m.is_finite() && e.is_finite()).then_some(e)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::softmax;
    use proptest::prelude::*;

    /// The relative error of the estimate's `exp` (both copies) against the
    /// C library's over `[LOWEST, 0]`: a fixed grid, both ends and random
    /// points.
    #[test]
    fn exp_is_within_its_error_bound() {
        let mut worst: f64 = 0.0;
        let mut check = |x: f64| {
            let b = x.exp();
            // the dispatched loop's exp: four equal atoms sum to exactly 4 e^x
            let mut s = [0.0; 2];
            sums(&[x; 4], 0.0, 0.0, 1.0, &mut s);
            for a in [exp_nonpositive(x), s[1] / 4.0] {
                worst = worst.max((a - b).abs() / b);
            }
        };
        for i in 0..=2_000_000 {
            check(LOWEST * i as f64 / 2_000_000.0);
        }
        for x in [
            0.0,
            -0.0,
            -1e-300,
            -f64::MIN_POSITIVE,
            LOWEST,
            -0.5 * std::f64::consts::LN_2,
        ] {
            check(x);
        }
        let mut s = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..1_000_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            check(-((s >> 11) as f64 / (1u64 << 53) as f64) * -LOWEST);
        }
        // half the budget is left (the C library is within 1 ulp)
        assert!(
            worst <= 0.5 * EXP_REL_ERROR,
            "worst relative error {worst:e}"
        );
        assert_eq!(exp_nonpositive(LOWEST - 1.0), 0.0);
        assert_eq!(exp_nonpositive(f64::NEG_INFINITY), 0.0);
    }

    proptest! {
        /// The estimate is within the bound of the exact path (softmax,
        /// then the mean's sum), for both copies of the loop, logits of
        /// any spread (so some terms underflow) and any atom count.
        #[test]
        fn estimate_is_within_the_bound_of_the_exact_mean(
            logits in proptest::collection::vec(-800.0f64..50.0, 1..80),
            scale in prop_oneof![Just(1e-3), Just(1.0), Just(30.0)],
            z0 in -5.0f64..5.0,
            delta in 0.01f64..10.0,
        ) {
            let l: Vec<f64> = logits.iter().map(|x| x * scale).collect();
            let mut p = vec![0.0; l.len()];
            softmax(&l, &mut p);
            let exact: f64 = p.iter().enumerate().map(|(k, &p)| p * (z0 + k as f64 * delta)).sum();
            let zmax = z0.abs().max((z0 + (l.len() - 1) as f64 * delta).abs());
            let bound = mean_error_bound(l.len(), zmax) / 2.0;
            let est = softmax_mean_estimate(&l, z0, delta).unwrap();
            prop_assert!((est - exact).abs() <= bound, "{est} vs {exact}, bound {bound:e}");
            let m = l.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let mut s = [0.0; 2];
            sums_portable(&l, m, z0, delta, &mut s);
            prop_assert!((s[0] / s[1] - exact).abs() <= bound);
        }
    }

    #[test]
    fn a_non_finite_logit_gives_no_estimate() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut l = vec![0.5, -1.0, 2.0];
            l[1] = bad;
            let e = softmax_mean_estimate(&l, 1.0, 1.0);
            // -inf alone is a zero-probability atom: a finite estimate
            assert_eq!(e.is_some(), bad == f64::NEG_INFINITY, "{bad}: {e:?}");
        }
    }
}
