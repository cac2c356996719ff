//! First-order optimisers (SGD and Adam) and gradient-norm clipping over flat
//! parameter slices, such as [`Mlp::params_mut`](super::Mlp::params_mut).
//!
//! They work on plain `&mut [f64]` so the same code serves any network shape
//! and the learner stays in charge of how gradients are accumulated.

/// Which update rule an [`Optimizer`] applies (`optimizer: sgd | adam` in
/// a learner's parameters).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum OptimizerKind {
    /// Plain stochastic gradient descent: `p -= lr * g`.
    Sgd,
    /// Adam (Kingma & Ba) with `beta1 = 0.9`, `beta2 = 0.999`, `eps = 1e-8`
    /// and bias correction.
    #[default]
    Adam,
}

/// Adam's first-moment decay.
pub const ADAM_BETA1: f64 = 0.9;
/// Adam's second-moment decay.
pub const ADAM_BETA2: f64 = 0.999;
/// Adam's denominator offset.
pub const ADAM_EPS: f64 = 1e-8;

/// Gradient-descent optimiser state for one parameter vector.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimizer {
    kind: OptimizerKind,
    lr: f64,
    /// Adam first moments (empty for SGD).
    m: Vec<f64>,
    /// Adam second moments (empty for SGD).
    v: Vec<f64>,
    /// `beta1^t` and `beta2^t`, kept as running products (no `powi` overflow).
    beta1_pow: f64,
    beta2_pow: f64,
    steps: u64,
}

impl Optimizer {
    /// An optimiser of the given kind and learning rate for `num_params`
    /// parameters (Adam moments start at 0).
    pub fn new(kind: OptimizerKind, learning_rate: f64, num_params: usize) -> Self {
        let moments = match kind {
            OptimizerKind::Sgd => 0,
            OptimizerKind::Adam => num_params,
        };
        Self {
            kind,
            lr: learning_rate,
            m: vec![0.0; moments],
            v: vec![0.0; moments],
            beta1_pow: 1.0,
            beta2_pow: 1.0,
            steps: 0,
        }
    }

    /// The update rule.
    pub fn kind(&self) -> OptimizerKind {
        self.kind
    }

    /// Current learning rate.
    pub fn learning_rate(&self) -> f64 {
        self.lr
    }

    /// Change the learning rate (e.g. for a schedule); moments are kept.
    pub fn set_learning_rate(&mut self, learning_rate: f64) {
        self.lr = learning_rate;
    }

    /// Number of [`Optimizer::step`] calls so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Forget the Adam moments and the step count.
    pub fn reset(&mut self) {
        self.m.iter_mut().for_each(|x| *x = 0.0);
        self.v.iter_mut().for_each(|x| *x = 0.0);
        self.beta1_pow = 1.0;
        self.beta2_pow = 1.0;
        self.steps = 0;
    }

    /// `params -= update(grad)`: one gradient-DEScent step on a loss whose
    /// gradient is `grad` (same length as `params` and as `num_params`).
    pub fn step(&mut self, params: &mut [f64], grad: &[f64]) {
        debug_assert_eq!(params.len(), grad.len(), "one gradient entry per parameter");
        self.steps += 1;
        match self.kind {
            OptimizerKind::Sgd => {
                for (p, &g) in params.iter_mut().zip(grad) {
                    *p -= self.lr * g;
                }
            }
            OptimizerKind::Adam => {
                debug_assert_eq!(
                    params.len(),
                    self.m.len(),
                    "optimizer built for another size"
                );
                self.beta1_pow *= ADAM_BETA1;
                self.beta2_pow *= ADAM_BETA2;
                let c1 = 1.0 - self.beta1_pow;
                let c2 = 1.0 - self.beta2_pow;
                let moments = self.m.iter_mut().zip(self.v.iter_mut());
                for ((p, &g), (m, v)) in params.iter_mut().zip(grad).zip(moments) {
                    *m = ADAM_BETA1 * *m + (1.0 - ADAM_BETA1) * g;
                    *v = ADAM_BETA2 * *v + (1.0 - ADAM_BETA2) * g * g;
                    let m_hat = *m / c1;
                    let v_hat = *v / c2;
                    *p -= self.lr * m_hat / (v_hat.sqrt() + ADAM_EPS);
                }
            }
        }
    }
}

/// L2 norm of `x`, without overflow or underflow in the squares.
fn l2_norm(x: &[f64]) -> f64 {
    let ss: f64 = x.iter().map(|v| v * v).sum();
    if ss.is_finite() && ss >= 1e-300 {
        return ss.sqrt();
    }
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 || !scale.is_finite() {
        // All zero, or an infinite entry (norm inf); NaN falls through as NaN.
        return if x.iter().any(|v| v.is_nan()) {
            f64::NAN
        } else {
            scale
        };
    }
    scale
        * x.iter()
            .map(|v| (v / scale) * (v / scale))
            .sum::<f64>()
            .sqrt()
}

/// Scale `grad` in place so its L2 norm is at most `max_norm`; returns the
/// norm before clipping.
///
/// `max_norm <= 0`, infinite or NaN disables clipping (no-op). A gradient
/// whose norm is not finite (an infinite or NaN entry) is left unchanged, so
/// the caller can detect it from the returned norm.
pub fn clip_grad_norm(grad: &mut [f64], max_norm: f64) -> f64 {
    let norm = l2_norm(grad);
    let active = max_norm > 0.0 && max_norm.is_finite();
    if active && norm.is_finite() && norm > max_norm {
        let scale = max_norm / norm;
        grad.iter_mut().for_each(|g| *g *= scale);
    }
    norm
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn sgd_step_is_exact() {
        let mut opt = Optimizer::new(OptimizerKind::Sgd, 0.05, 3);
        let mut p = [1.0, -2.0, 0.3];
        let g = [0.7, 0.1, -4.0];
        let expected: Vec<f64> = p.iter().zip(&g).map(|(p, g)| p - 0.05 * g).collect();
        opt.step(&mut p, &g);
        assert_eq!(p.to_vec(), expected);
        assert_eq!(opt.steps(), 1);
    }

    #[test]
    fn adam_first_step_moves_by_lr_against_the_gradient_sign() {
        let mut opt = Optimizer::new(OptimizerKind::Adam, 0.01, 2);
        let mut p = [0.0, 0.0];
        opt.step(&mut p, &[3.0, -1e-3]);
        assert!((p[0] + 0.01).abs() < 1e-9);
        assert!((p[1] - 0.01).abs() < 1e-6);
    }

    #[test]
    fn adam_converges_on_convex_quadratic() {
        // loss = sum_i a_i (p_i - c_i)^2, badly conditioned.
        let a = [1.0, 10.0, 100.0, 0.1];
        let c = [3.0, -1.0, 0.5, 2.0];
        let mut p = [0.0; 4];
        let mut opt = Optimizer::new(OptimizerKind::Adam, 0.05, 4);
        let mut g = [0.0; 4];
        for _ in 0..5000 {
            for i in 0..4 {
                g[i] = 2.0 * a[i] * (p[i] - c[i]);
            }
            opt.step(&mut p, &g);
        }
        for i in 0..4 {
            assert!((p[i] - c[i]).abs() < 1e-3, "p[{i}] = {} vs {}", p[i], c[i]);
        }
        opt.reset();
        assert_eq!(opt.steps(), 0);
    }

    #[test]
    fn clip_scales_to_exactly_max_norm() {
        let mut g = [3.0, 4.0];
        let before = clip_grad_norm(&mut g, 1.0);
        assert_eq!(before, 5.0);
        assert!((g[0] - 0.6).abs() <= 1e-15 && (g[1] - 0.8).abs() <= 1e-15);
        assert!((l2_norm(&g) - 1.0).abs() <= 1e-15);
        let mut g = [1.0; 100];
        assert_eq!(clip_grad_norm(&mut g, 0.5), 10.0);
        assert!((l2_norm(&g) - 0.5).abs() <= 1e-15);
    }

    #[test]
    fn clip_noops() {
        let mut g = [3.0, 4.0];
        assert_eq!(clip_grad_norm(&mut g, 10.0), 5.0);
        assert_eq!(clip_grad_norm(&mut g, 0.0), 5.0);
        assert_eq!(clip_grad_norm(&mut g, -1.0), 5.0);
        assert_eq!(clip_grad_norm(&mut g, f64::INFINITY), 5.0);
        assert_eq!(clip_grad_norm(&mut g, f64::NAN), 5.0);
        assert_eq!(g, [3.0, 4.0]);
        let mut empty: [f64; 0] = [];
        assert_eq!(clip_grad_norm(&mut empty, 1.0), 0.0);
        let mut inf = [f64::INFINITY, 1.0];
        assert_eq!(clip_grad_norm(&mut inf, 1.0), f64::INFINITY);
        assert_eq!(inf, [f64::INFINITY, 1.0]);
    }

    #[test]
    fn clip_handles_extreme_magnitudes() {
        let mut big = [3e200, 4e200];
        assert!((clip_grad_norm(&mut big, 1.0) / 5e200 - 1.0).abs() <= 1e-15);
        assert!((l2_norm(&big) - 1.0).abs() <= 1e-15);
        let mut tiny = [3e-200, 4e-200];
        let n = clip_grad_norm(&mut tiny, 1.0);
        assert!((n / 5e-200 - 1.0).abs() <= 1e-15);
        assert_eq!(tiny, [3e-200, 4e-200]);
    }

    proptest! {
        #[test]
        fn clip_property(
            g in prop::collection::vec(-1e3f64..1e3, 1..50),
            max_norm in 1e-3f64..1e2,
        ) {
            let mut c = g.clone();
            let before = clip_grad_norm(&mut c, max_norm);
            prop_assert!((before - l2_norm(&g)).abs() <= 1e-12 * before.max(1.0));
            let after = l2_norm(&c);
            if before > max_norm {
                prop_assert!((after - max_norm).abs() <= 1e-12 * max_norm);
            } else {
                prop_assert_eq!(&c, &g);
            }
        }
    }
}
