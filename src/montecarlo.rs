//! Monte Carlo evaluation: many episodes in parallel, summed exactly.
//!
//! Episodes are independent and seeded by their index (see [`crate::rng`]);
//! rayon runs them in chunks, and every chunk's totals are integers (sums of
//! capture times, of their squares, of targets caught), so merging chunks in
//! any order gives the same bits: results do not depend on the thread count.

use crate::model::Scenario;
use crate::policy::Policy;
use crate::sim::{EpisodeOutcome, IllegalMove, Scratch, Simulator};
use rayon::prelude::*;
use serde::Serialize;

/// Episodes per parallel task (and per progress tick).
pub const CHUNK: u64 = 4096;

/// Integer totals over episodes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Totals {
    /// Episodes.
    pub runs: u64,
    /// Sum of `T`.
    pub sum_t: u64,
    /// Sum of `T^2`.
    pub sum_t2: u128,
    /// Sum of targets caught.
    pub sum_caught: u64,
    /// Sum of (targets caught)^2.
    pub sum_caught2: u128,
    /// Robot-steps simulated.
    pub robot_steps: u64,
}

impl Totals {
    /// Adds one episode.
    pub fn add(&mut self, o: EpisodeOutcome) {
        self.runs += 1;
        self.sum_t += o.capture_time as u64;
        self.sum_t2 += (o.capture_time as u128).pow(2);
        self.sum_caught += o.captured as u64;
        self.sum_caught2 += (o.captured as u128).pow(2);
        self.robot_steps += o.robot_steps as u64;
    }
    /// Merges two totals (associative and commutative).
    pub fn merge(self, o: Totals) -> Totals {
        Totals {
            runs: self.runs + o.runs,
            sum_t: self.sum_t + o.sum_t,
            sum_t2: self.sum_t2 + o.sum_t2,
            sum_caught: self.sum_caught + o.sum_caught,
            sum_caught2: self.sum_caught2 + o.sum_caught2,
            robot_steps: self.robot_steps + o.robot_steps,
        }
    }
}

/// The Monte Carlo figures of one cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct McStats {
    /// Episodes.
    pub runs: u64,
    /// Mean capture time.
    pub mean_capture_time: f64,
    /// 95% confidence half-width of the mean (1.96 sample std / sqrt(runs)); `None` for one run.
    pub ci95_half_width: Option<f64>,
    /// Mean capture time / t_max.
    pub resiliency_score: f64,
    /// Fraction of targets caught by t_max.
    pub capture_rate: f64,
    /// Mean number of targets caught.
    pub mean_targets_captured: f64,
    /// Its 95% confidence half-width.
    pub targets_captured_ci95_half_width: Option<f64>,
    /// Robot-steps simulated.
    pub robot_steps: u64,
}

fn mean_and_half_width(sum: u64, sum2: u128, runs: u64) -> (f64, Option<f64>) {
    let n = runs as f64;
    let mean = sum as f64 / n;
    if runs < 2 {
        return (mean, None);
    }
    // n * sum2 - sum^2 is exact in integers; divide once.
    let num = (runs as u128 * sum2).saturating_sub((sum as u128).pow(2));
    let var = num as f64 / (n * (n - 1.0));
    (mean, Some(1.96 * (var / n).sqrt()))
}

impl McStats {
    /// Figures from totals.
    pub fn from_totals(t: &Totals, t_max: u32, targets: usize) -> Self {
        let (mean, hw) = mean_and_half_width(t.sum_t, t.sum_t2, t.runs);
        let (caught, chw) = mean_and_half_width(t.sum_caught, t.sum_caught2, t.runs);
        McStats {
            runs: t.runs,
            mean_capture_time: mean,
            ci95_half_width: hw,
            resiliency_score: mean / t_max as f64,
            capture_rate: caught / targets as f64,
            mean_targets_captured: caught,
            targets_captured_ci95_half_width: chw,
            robot_steps: t.robot_steps,
        }
    }
}

/// Runs episodes `0..runs` of `policy` in parallel (in the current rayon
/// pool); `progress` is called with the number of episodes finished.
pub fn evaluate(
    s: &Scenario,
    policy: &Policy,
    seed: u64,
    cell: u64,
    runs: u64,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Totals, IllegalMove> {
    let sim = Simulator::new(s, seed, cell);
    let chunks = runs.div_ceil(CHUNK);
    (0..chunks)
        .into_par_iter()
        .map_init(Scratch::default, |scratch, c| {
            let mut tot = Totals::default();
            for ep in c * CHUNK..((c + 1) * CHUNK).min(runs) {
                tot.add(sim.run(policy, ep, scratch)?);
            }
            progress(tot.runs);
            Ok(tot)
        })
        .try_reduce(Totals::default, |a, b| Ok(a.merge(b)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_width_matches_the_textbook_formula() {
        let xs = [3u64, 5, 7, 9];
        let sum: u64 = xs.iter().sum();
        let sum2: u128 = xs.iter().map(|&x| (x as u128).pow(2)).sum();
        let (m, hw) = mean_and_half_width(sum, sum2, 4);
        assert_eq!(m, 6.0);
        let var = xs.iter().map(|&x| (x as f64 - 6.0).powi(2)).sum::<f64>() / 3.0;
        assert!((hw.unwrap() - 1.96 * (var / 4.0).sqrt()).abs() < 1e-12);
        assert_eq!(mean_and_half_width(4, 16, 1).1, None);
    }
}
