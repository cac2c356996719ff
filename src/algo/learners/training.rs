//! What a learner reports of its training: per-epoch returns and TD errors,
//! their tail means (results.json's `final_*` figures) and the learning-curve
//! CSV (block means), the same for every learner.

use std::fmt::Write as _;

/// A float for results.json (`null` if not finite).
pub fn json_f64(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x)
        .map(serde_json::Value::Number)
        .unwrap_or(serde_json::Value::Null)
}

/// Per-epoch training figures.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrainingLog {
    /// Undiscounted team return of each epoch's episode.
    pub returns: Vec<f64>,
    /// Mean squared TD error of each epoch's episode (before its update).
    pub mean_squared_td_errors: Vec<f64>,
    /// Robot-steps (team members times steps) of each episode.
    pub robot_steps: Vec<u32>,
}

/// Means over the last tenth of training.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TailMeans {
    /// Mean return.
    pub ret: f64,
    /// Mean of the per-episode mean squared TD errors.
    pub mean_squared_td_error: f64,
}

impl TrainingLog {
    /// Means of the last `max(1, epochs / 10)` epochs (what
    /// `final_mean_squared_td_error` and `final_return` report).
    pub fn tail_means(&self) -> TailMeans {
        let n = self.returns.len();
        let k = (n / 10).max(1).min(n);
        if k == 0 {
            return TailMeans {
                ret: f64::NAN,
                mean_squared_td_error: f64::NAN,
            };
        }
        let mean = |v: &[f64]| v[n - k..].iter().sum::<f64>() / k as f64;
        TailMeans {
            ret: mean(&self.returns),
            mean_squared_td_error: mean(&self.mean_squared_td_errors),
        }
    }
    /// CSV `epoch,return,mean_squared_td_error`: block means over `every`
    /// epochs, `epoch` = the block's last epoch (1-based).
    pub fn curve_csv(&self, every: u64) -> String {
        let mut out = String::from("epoch,return,mean_squared_td_error\n");
        let every = every.max(1) as usize;
        let n = self.returns.len();
        let mut i = 0;
        while i < n {
            let j = (i + every).min(n);
            let m = (j - i) as f64;
            let r = self.returns[i..j].iter().sum::<f64>() / m;
            let e = self.mean_squared_td_errors[i..j].iter().sum::<f64>() / m;
            let _ = writeln!(out, "{j},{r},{e}");
            i = j;
        }
        out
    }
    /// Total robot-steps.
    pub fn total_robot_steps(&self) -> u64 {
        self.robot_steps.iter().map(|&x| x as u64).sum()
    }
}
