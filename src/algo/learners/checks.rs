//! The parameter checks every learner shares: network size, learning rate,
//! history discount, gradient clipping, curve blocks, and the team size the
//! 64-bit alive masks allow, and discounts in `(0, 1]`.

use crate::algo::ParamProblems;
use crate::model::Scenario;

/// `hidden >= 1`, `learning_rate > 0`, `beta >= 0`, `grad_clip > 0` when
/// set, `curve_every >= 1`.
pub fn common(
    pr: &mut ParamProblems,
    hidden: usize,
    learning_rate: f64,
    beta: f64,
    grad_clip: Option<f64>,
    curve_every: u64,
) {
    pr.at_least("hidden", hidden as u64, 1);
    pr.positive("learning_rate", learning_rate);
    pr.non_negative("beta", beta);
    if let Some(c) = grad_clip {
        pr.positive("grad_clip", c);
    }
    pr.at_least("curve_every", curve_every, 1);
}

/// At most 64 robots (alive sets are 64-bit masks).
pub fn team_size(s: &Scenario, pr: &mut ParamProblems) {
    pr.require(s.num_robots() <= 64, "", || {
        format!("at most 64 robots, got {}", s.num_robots())
    });
}

/// A discount `key` in `(0, 1]`.
pub fn discount(pr: &mut ParamProblems, key: &str, v: f64) {
    pr.require(v > 0.0 && v <= 1.0, key, || {
        format!("must be in (0, 1], got {v}")
    });
}
