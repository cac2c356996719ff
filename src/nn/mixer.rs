//! Value-decomposition mixers: how the per-robot values `Q_i` of the
//! functioning robots combine into the team value `Q_tot`, together with the
//! partial derivatives `dQ_tot/dQ_i` that backpropagation needs.
//!
//! Both mixers are strictly increasing in every `Q_i`, so each robot greedily
//! maximising its own `Q_i` also maximises `Q_tot` (the IGM property that lets
//! value-decomposition methods act in a decentralised way). Failed robots are
//! simply left out of the slice handed to [`Mixer::mix`].

/// How per-robot values are combined into the team value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Mixer {
    /// `Q_tot = sum_i Q_i` (VDN); every weight is exactly 1.
    #[default]
    Sum,
    /// `Q_tot = log(sum_i exp Q_i)`, a smooth maximum; the weights are the
    /// softmax of `q`, each clamped to at least `f64::MIN_POSITIVE`.
    LogSumExp,
}

impl Mixer {
    /// `Q_tot` of the functioning robots' values `q`, writing `dQ_tot/dq_i`
    /// into `weights` (same length as `q`).
    ///
    /// * [`Mixer::Sum`]: the sum; weights all exactly 1.
    /// * [`Mixer::LogSumExp`]: `m + ln_1p(sum_{i != argmax} exp(q_i - m))`
    ///   with `m = max q`, so it never overflows for finite `q` of any
    ///   magnitude and is `>= max q`; weights are `softmax(q)`, finite and
    ///   summing to 1. A weight that would underflow to 0 (e.g. `q = [-1e4, 1e4]`)
    ///   is clamped to `f64::MIN_POSITIVE` so every weight is `> 0`; the clamp
    ///   changes the sum by at most `len * 2.2e-308`. If the maximum is
    ///   infinite, `Q_tot` is that infinity and the weight is shared equally
    ///   among the entries equal to it (others get `f64::MIN_POSITIVE`).
    ///
    /// A one-robot team gives `Q_tot == q[0]` exactly for both mixers; an
    /// empty team gives 0 and writes no weights. A NaN in `q` gives NaN.
    pub fn mix(&self, q: &[f64], weights: &mut [f64]) -> f64 {
        debug_assert_eq!(q.len(), weights.len(), "one weight per value");
        let Some((&first, rest)) = q.split_first() else {
            return 0.0;
        };
        match self {
            Mixer::Sum => {
                weights.iter_mut().for_each(|w| *w = 1.0);
                rest.iter().fold(first, |acc, &v| acc + v)
            }
            Mixer::LogSumExp => log_sum_exp(q, weights),
        }
    }

    /// `Q_tot` of `q` without the derivatives (see [`Mixer::mix`]).
    pub fn value(&self, q: &[f64]) -> f64 {
        let Some((&first, rest)) = q.split_first() else {
            return 0.0;
        };
        match self {
            Mixer::Sum => rest.iter().fold(first, |acc, &v| acc + v),
            Mixer::LogSumExp => {
                let (imax, m) = argmax(q);
                if !m.is_finite() {
                    return m;
                }
                m + rest_exp_sum(q, imax, m).ln_1p()
            }
        }
    }
}

/// Index and value of the first maximum of a non-empty `q` (NaN entries are
/// skipped unless `q[0]` is NaN).
fn argmax(q: &[f64]) -> (usize, f64) {
    q.iter().copied().enumerate().skip(1).fold(
        (0, q[0]),
        |(bi, bm), (i, v)| if v > bm { (i, v) } else { (bi, bm) },
    )
}

/// `sum_{i != imax} exp(q_i - m)`.
fn rest_exp_sum(q: &[f64], imax: usize, m: f64) -> f64 {
    q.iter()
        .enumerate()
        .filter(|&(i, _)| i != imax)
        .map(|(_, &v)| (v - m).exp())
        .sum()
}

/// Max-shifted log-sum-exp of a non-empty `q` with clamped softmax weights.
fn log_sum_exp(q: &[f64], weights: &mut [f64]) -> f64 {
    let (imax, m) = argmax(q);
    if m.is_nan() {
        weights.iter_mut().for_each(|w| *w = f64::NAN);
        return f64::NAN;
    }
    if m.is_infinite() {
        let ties = q.iter().filter(|&&v| v == m).count().max(1);
        let share = 1.0 / ties as f64;
        for (w, &v) in weights.iter_mut().zip(q) {
            *w = if v == m { share } else { f64::MIN_POSITIVE };
        }
        return m;
    }
    let rest = rest_exp_sum(q, imax, m);
    let total = 1.0 + rest;
    for (i, (w, &v)) in weights.iter_mut().zip(q).enumerate() {
        let e = if i == imax { 1.0 } else { (v - m).exp() };
        *w = (e / total).max(f64::MIN_POSITIVE);
    }
    m + rest.ln_1p()
}

/// A policy's softmax: `out = exp(x - lse)` with `lse = log sum exp x`
/// (max-shifted, no clamping: probabilities sum to 1 to rounding); returns
/// `lse`. An empty `x` returns negative infinity.
pub fn softmax(x: &[f64], out: &mut [f64]) -> f64 {
    debug_assert_eq!(x.len(), out.len(), "one output per input");
    let m = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !m.is_finite() {
        return m;
    }
    let mut sum = 0.0;
    for (o, &v) in out.iter_mut().zip(x) {
        *o = (v - m).exp();
        sum += *o;
    }
    for o in out.iter_mut() {
        *o /= sum;
    }
    m + sum.ln()
}

/// The team mixer of a value-decomposition learner: [`Mixer`] with the
/// log-sum-exp temperature `tau`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TeamMixer {
    /// VDN: `sum_i Q_i`.
    Sum,
    /// V2DN: `tau log sum_i exp(Q_i / tau)`.
    LogSumExp {
        /// Temperature `tau > 0` (paper 1).
        temperature: f64,
    },
}

impl TeamMixer {
    /// `Q_tot` of `q`, writing `dQ_tot/dq_i` into `w` (`scratch` same length).
    pub fn mix(&self, q: &[f64], w: &mut [f64], scratch: &mut [f64]) -> f64 {
        match *self {
            TeamMixer::Sum => Mixer::Sum.mix(q, w),
            TeamMixer::LogSumExp { temperature } => {
                if temperature == 1.0 {
                    return Mixer::LogSumExp.mix(q, w);
                }
                for (s, &v) in scratch.iter_mut().zip(q) {
                    *s = v / temperature;
                }
                temperature * Mixer::LogSumExp.mix(scratch, w)
            }
        }
    }
    /// The temperature (1 for the sum, which has none).
    pub fn temperature(&self) -> f64 {
        match *self {
            TeamMixer::Sum => 1.0,
            TeamMixer::LogSumExp { temperature } => temperature,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nn::mlp::tests::{clear_kinks, derivative, fd_agrees, fd_step};
    use crate::nn::Mlp;
    use proptest::prelude::*;
    use rand_chacha::ChaCha8Rng;
    use rand_core::{Rng, SeedableRng};

    const BOTH: [Mixer; 2] = [Mixer::Sum, Mixer::LogSumExp];

    fn team_q() -> impl Strategy<Value = Vec<f64>> {
        let entry = prop_oneof![
            1 => Just(1e4),
            1 => Just(-1e4),
            1 => Just(0.0),
            6 => -1e4f64..=1e4,
        ];
        prop::collection::vec(entry, 1..=8)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        #[test]
        fn igm_weights_are_valid(q in team_q()) {
            let mut w = vec![f64::NAN; q.len()];
            let max = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);

            let lse = Mixer::LogSumExp.mix(&q, &mut w);
            prop_assert!(lse.is_finite());
            prop_assert!(lse >= max, "{} < max {}", lse, max);
            prop_assert!(w.iter().all(|&x| x.is_finite() && x > 0.0), "{:?}", w);
            let total: f64 = w.iter().sum();
            prop_assert!((total - 1.0).abs() <= 1e-12, "sum {}", total);
            prop_assert_eq!(lse, Mixer::LogSumExp.value(&q));

            let sum = Mixer::Sum.mix(&q, &mut w);
            prop_assert!(sum.is_finite());
            prop_assert!(w.iter().all(|&x| x == 1.0));
            prop_assert_eq!(sum, Mixer::Sum.value(&q));
        }

        /// Raising one robot's value never lowers `Q_tot` (monotone mixing).
        #[test]
        fn mixing_is_monotone(q in team_q(), pick in any::<prop::sample::Index>(), up in 1e-6f64..10.0) {
            let mut raised = q.clone();
            let i = pick.index(q.len());
            raised[i] += up;
            for mixer in BOTH {
                prop_assert!(mixer.value(&raised) >= mixer.value(&q));
            }
        }

        #[test]
        fn one_robot_team_is_identity(
            q0 in prop_oneof![Just(1e4), Just(-1e4), -1e4f64..=1e4, -1e300f64..=1e300],
        ) {
            for mixer in BOTH {
                let mut w = [0.0];
                prop_assert_eq!(mixer.mix(&[q0], &mut w), q0);
                prop_assert_eq!(w[0], 1.0);
            }
        }

        #[test]
        fn lse_weights_are_its_derivative(q in prop::collection::vec(-5.0f64..5.0, 1..=8)) {
            let mut w = vec![0.0; q.len()];
            Mixer::LogSumExp.mix(&q, &mut w);
            let mut scratch = vec![0.0; q.len()];
            for i in 0..q.len() {
                let h = 1e-5;
                let mut qp = q.clone();
                qp[i] += h;
                let up = Mixer::LogSumExp.mix(&qp, &mut scratch);
                qp[i] = q[i] - h;
                let dn = Mixer::LogSumExp.mix(&qp, &mut scratch);
                let fd = (up - dn) / (2.0 * h);
                prop_assert!((fd - w[i]).abs() <= 1e-8, "i {}: weight {} vs fd {}", i, w[i], fd);
            }
        }

        /// Full VDN/V2DN TD-loss chain: mixer weights times per-robot
        /// `backward_sparse` equals finite differences of the loss.
        #[test]
        fn td_loss_gradient_matches_finite_differences(
            robots in 1usize..=4,
            n in 2usize..7,
            hidden in 1usize..8,
            output in 1usize..3,
            steps in 1usize..6,
            beta in 0.0f64..0.95,
            seed in any::<u64>(),
        ) {
            check_td_gradient(robots, n, hidden, output, steps, beta, seed)?;
        }
    }

    /// One case of the TD-loss chain test, for both mixers.
    fn check_td_gradient(
        robots: usize,
        n: usize,
        hidden: usize,
        output: usize,
        steps: usize,
        beta: f64,
        seed: u64,
    ) -> Result<(), TestCaseError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut unif = |lo: f64, hi: f64| {
            lo + (hi - lo) * ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
        };
        let episode = Episode::random(robots, n, hidden, output, steps, beta, &mut unif);
        let mut nets = episode.nets.clone();
        for (net, xs) in nets.iter_mut().zip(&episode.inputs) {
            let xs: Vec<&[f64]> = xs.iter().map(Vec::as_slice).collect();
            prop_assume!(clear_kinks(net, &xs));
        }
        for mixer in BOTH {
            let targets = episode.targets(&nets, mixer);
            let analytic = episode.gradients(&nets, mixer, &targets);
            let value = episode.loss(&nets, mixer, &targets);
            let mut probe = nets.clone();
            for (r, grad) in analytic.iter().enumerate() {
                let xs: Vec<&[f64]> = episode.inputs[r].iter().map(Vec::as_slice).collect();
                for (j, &a) in grad.iter().enumerate() {
                    let p = nets[r].params()[j];
                    let h = fd_step(&nets[r], j, &xs);
                    let fd = derivative(p, h, |v| {
                        probe[r].params_mut()[j] = v;
                        episode.loss(&probe, mixer, &targets)
                    });
                    probe[r].params_mut()[j] = p;
                    prop_assert!(
                        fd_agrees(a, fd, value, h),
                        "{mixer:?} robot {r} param {j}: {a} vs fd {fd}"
                    );
                }
            }
        }
        Ok(())
    }

    /// A random short episode for a team of robots, each with its own net.
    struct Episode {
        nets: Vec<Mlp>,
        /// `inputs[r][t]`: robot `r`'s dense input `[s_t ; onehot(dest_t)]`.
        inputs: Vec<Vec<Vec<f64>>>,
        /// `alive[r][t]`: robot `r` still functions at step `t`.
        alive: Vec<Vec<bool>>,
        rewards: Vec<f64>,
    }

    impl Episode {
        fn random(
            robots: usize,
            n: usize,
            hidden: usize,
            output: usize,
            steps: usize,
            beta: f64,
            unif: &mut impl FnMut(f64, f64) -> f64,
        ) -> Self {
            let node = |u: &mut dyn FnMut(f64, f64) -> f64| (u(0.0, n as f64) as usize).min(n - 1);
            let mut nets = Vec::new();
            let mut inputs = Vec::new();
            let mut alive = Vec::new();
            for _ in 0..robots {
                let mut net = Mlp::zeros(2 * n, hidden, output);
                for p in net.params_mut() {
                    *p = unif(-1.0, 1.0);
                }
                nets.push(net);
                let fail = (unif(0.0, steps as f64 + 1.0) as usize).min(steps);
                alive.push(
                    (0..steps)
                        .map(|t| t < fail || unif(0.0, 1.0) < 0.3)
                        .collect(),
                );
                let mut s = vec![0.0; n];
                let mut xs = Vec::new();
                for _ in 0..steps {
                    s.iter_mut().for_each(|v| *v *= beta);
                    s[node(unif)] += 1.0;
                    let mut x = s.clone();
                    x.resize(2 * n, 0.0);
                    x[n + node(unif)] = 1.0;
                    xs.push(x);
                }
                inputs.push(xs);
            }
            let rewards = (0..steps).map(|_| unif(-2.0, 2.0)).collect();
            Self {
                nets,
                inputs,
                alive,
                rewards,
            }
        }

        fn steps(&self) -> usize {
            self.rewards.len()
        }

        /// Q values of the robots alive at `t` (value = output 0) and their indices.
        fn team_q(&self, nets: &[Mlp], t: usize) -> (Vec<f64>, Vec<usize>) {
            let mut q = Vec::new();
            let mut who = Vec::new();
            for (r, net) in nets.iter().enumerate() {
                if self.alive[r][t] {
                    let mut cache = net.new_cache();
                    q.push(net.forward(&self.inputs[r][t], &mut cache)[0]);
                    who.push(r);
                }
            }
            (q, who)
        }

        fn q_tot(&self, nets: &[Mlp], mixer: Mixer, t: usize) -> f64 {
            let (q, _) = self.team_q(nets, t);
            let mut w = vec![0.0; q.len()];
            mixer.mix(&q, &mut w)
        }

        /// `y_t = r_t + Q_tot(t+1)`, with `Q_tot := 0` after the last step:
        /// plain numbers, not differentiated.
        fn targets(&self, nets: &[Mlp], mixer: Mixer) -> Vec<f64> {
            (0..self.steps())
                .map(|t| {
                    let next = if t + 1 < self.steps() {
                        self.q_tot(nets, mixer, t + 1)
                    } else {
                        0.0
                    };
                    self.rewards[t] + next
                })
                .collect()
        }

        /// `mean_t (y_t - Q_tot(t))^2`.
        fn loss(&self, nets: &[Mlp], mixer: Mixer, targets: &[f64]) -> f64 {
            let t_len = self.steps() as f64;
            (0..self.steps())
                .map(|t| (targets[t] - self.q_tot(nets, mixer, t)).powi(2))
                .sum::<f64>()
                / t_len
        }

        /// Analytic gradient of [`Episode::loss`] for every robot's parameters.
        fn gradients(&self, nets: &[Mlp], mixer: Mixer, targets: &[f64]) -> Vec<Vec<f64>> {
            let mut grads: Vec<Vec<f64>> = nets.iter().map(|m| vec![0.0; m.num_params()]).collect();
            let t_len = self.steps() as f64;
            for (t, &y) in targets.iter().enumerate() {
                let (q, who) = self.team_q(nets, t);
                let mut w = vec![0.0; q.len()];
                let qtot = mixer.mix(&q, &mut w);
                let dl_dqtot = -2.0 * (y - qtot) / t_len;
                for (&r, &wk) in who.iter().zip(&w) {
                    let net = &nets[r];
                    let x = &self.inputs[r][t];
                    let mut cache = net.new_cache();
                    net.forward(x, &mut cache);
                    let mut go = vec![0.0; net.output()];
                    go[0] = dl_dqtot * wk;
                    let nz: Vec<(usize, f64)> = x
                        .iter()
                        .copied()
                        .enumerate()
                        .filter(|&(_, v)| v != 0.0)
                        .collect();
                    net.backward_sparse(&nz, &cache, &go, &mut grads[r]);
                }
            }
            grads
        }
    }

    /// Every team of up to 5 robots whose values are exactly -1e4, 0 or 1e4.
    #[test]
    fn igm_exact_extremes_exhaustive() {
        let levels = [-1e4, 0.0, 1e4];
        for size in 1..=5u32 {
            for code in 0..3usize.pow(size) {
                let q: Vec<f64> = (0..size)
                    .map(|i| levels[code / 3usize.pow(i) % 3])
                    .collect();
                let max = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let mut w = vec![0.0; q.len()];
                let lse = Mixer::LogSumExp.mix(&q, &mut w);
                assert!(lse.is_finite() && lse >= max, "{q:?} -> {lse}");
                assert!(
                    w.iter().all(|&x| x.is_finite() && x > 0.0),
                    "{q:?} -> {w:?}"
                );
                assert!(
                    (w.iter().sum::<f64>() - 1.0).abs() <= 1e-12,
                    "{q:?} -> {w:?}"
                );
                let sum = Mixer::Sum.mix(&q, &mut w);
                assert_eq!(sum, q.iter().sum::<f64>());
                assert!(w.iter().all(|&x| x == 1.0));
            }
        }
    }

    #[test]
    fn empty_team_is_zero_and_writes_nothing() {
        for mixer in BOTH {
            let mut w: [f64; 0] = [];
            assert_eq!(mixer.mix(&[], &mut w), 0.0);
            assert_eq!(mixer.value(&[]), 0.0);
        }
    }

    #[test]
    fn lse_underflowing_weight_is_clamped_positive() {
        let mut w = [0.0; 2];
        let q = Mixer::LogSumExp.mix(&[-1e4, 1e4], &mut w);
        assert_eq!(q, 1e4);
        assert_eq!(w, [f64::MIN_POSITIVE, 1.0]);
        let mut w3 = [0.0; 3];
        let q = Mixer::LogSumExp.mix(&[-1e300, 1e300, 1e300], &mut w3);
        assert_eq!(q, 1e300); // ln 2 is far below one ulp of 1e300
        assert_eq!(w3, [f64::MIN_POSITIVE, 0.5, 0.5]);
    }

    #[test]
    fn lse_known_values_and_extremes() {
        let mut w = [0.0; 2];
        let q = Mixer::LogSumExp.mix(&[0.0, 0.0], &mut w);
        assert!((q - 2f64.ln()).abs() < 1e-15);
        assert_eq!(w, [0.5, 0.5]);
        let q = Mixer::LogSumExp.mix(&[1e4, 1e4], &mut w);
        assert!((q - (1e4 + 2f64.ln())).abs() < 1e-11);
        let q = Mixer::LogSumExp.mix(&[f64::MAX, f64::MAX], &mut w);
        assert_eq!(q, f64::MAX); // no overflow: MAX + ln 2 rounds to MAX
        assert!(w.iter().all(|&x| x > 0.0 && x.is_finite()));
        let q = Mixer::LogSumExp.mix(&[f64::INFINITY, 3.0], &mut w);
        assert_eq!(q, f64::INFINITY);
        assert_eq!(w, [1.0, f64::MIN_POSITIVE]);
    }
}
