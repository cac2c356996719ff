//! What a learner reports of its training: per-epoch returns and TD errors,
//! their tail means (results.json's `final_*` figures) and the learning-curve
//! CSV (block means), the same for every learner.

use super::weights::LearnerWeights;
use crate::algo::algorithm::Artifact;
use crate::graph::NodeId;
use crate::model::Scenario;
use crate::policy::paths_to_json;
use std::fmt::Write as _;

/// A float for results.json (`null` if not finite).
pub fn json_f64(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x)
        .map(serde_json::Value::Number)
        .unwrap_or(serde_json::Value::Null)
}

/// Per-epoch training figures: the return and one learner-specific metric
/// (value learners: the mean squared TD error; policy learners: the mean
/// policy entropy).
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingLog {
    /// Undiscounted team return of each epoch's episode.
    pub returns: Vec<f64>,
    /// The metric's name: the curve CSV's third column.
    pub metric_name: &'static str,
    /// The metric of each epoch's episode (before its update).
    pub metric: Vec<f64>,
    /// Robot-steps (team members times steps) of each episode.
    pub robot_steps: Vec<u32>,
}

/// Means over the last tenth of training.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TailMeans {
    /// Mean return.
    pub ret: f64,
    /// Mean of the per-episode metric.
    pub metric: f64,
}

impl TrainingLog {
    /// An empty log of `epochs` epochs whose metric is `metric_name`.
    pub fn new(metric_name: &'static str, epochs: u64) -> Self {
        let e = epochs as usize;
        TrainingLog {
            returns: Vec::with_capacity(e),
            metric_name,
            metric: Vec::with_capacity(e),
            robot_steps: Vec::with_capacity(e),
        }
    }
    /// Records one epoch.
    pub fn push(&mut self, ret: f64, metric: f64, robot_steps: usize) {
        self.returns.push(ret);
        self.metric.push(metric);
        self.robot_steps.push(robot_steps as u32);
    }
    /// Means of the last `max(1, epochs / 10)` epochs (what `final_return`
    /// and `final_<metric>` report).
    pub fn tail_means(&self) -> TailMeans {
        let n = self.returns.len();
        let k = (n / 10).max(1).min(n);
        if k == 0 {
            return TailMeans {
                ret: f64::NAN,
                metric: f64::NAN,
            };
        }
        let mean = |v: &[f64]| v[n - k..].iter().sum::<f64>() / k as f64;
        TailMeans {
            ret: mean(&self.returns),
            metric: mean(&self.metric),
        }
    }
    /// CSV `epoch,return,<metric>`: block means over `every` epochs,
    /// `epoch` = the block's last epoch (1-based).
    pub fn curve_csv(&self, every: u64) -> String {
        let mut out = format!("epoch,return,{}\n", self.metric_name);
        let every = every.max(1) as usize;
        let n = self.returns.len();
        let mut i = 0;
        while i < n {
            let j = (i + every).min(n);
            let m = (j - i) as f64;
            let r = self.returns[i..j].iter().sum::<f64>() / m;
            let e = self.metric[i..j].iter().sum::<f64>() / m;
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

impl TrainingLog {
    /// results.json's training figures of a learner, in this order:
    /// `greedy_paths`, `epochs`, `final_<metric>`, `final_return`,
    /// `train_failures` (a learner appends its own after them).
    pub fn extras(
        &self,
        s: &Scenario,
        greedy: &[Vec<NodeId>],
        epochs: u64,
        train_failures: bool,
    ) -> serde_json::Map<String, serde_json::Value> {
        let mut extras = serde_json::Map::new();
        extras.insert("greedy_paths".into(), paths_to_json(s, greedy));
        extras.insert("epochs".into(), epochs.into());
        let tail = self.tail_means();
        extras.insert(format!("final_{}", self.metric_name), json_f64(tail.metric));
        extras.insert("final_return".into(), json_f64(tail.ret));
        extras.insert("train_failures".into(), train_failures.into());
        extras
    }

    /// A learner's artefacts: the learning curve (blocks of `curve_every`)
    /// and, if given, the weights.
    pub fn artifacts(
        &self,
        curve_every: u64,
        weights: Option<&LearnerWeights>,
    ) -> anyhow::Result<Vec<Artifact>> {
        let mut artifacts = vec![Artifact {
            file_name: "learning_curve.csv".into(),
            contents: self.curve_csv(curve_every).into_bytes(),
        }];
        if let Some(w) = weights {
            artifacts.push(Artifact {
                file_name: "weights.json".into(),
                contents: serde_json::to_vec(w)?,
            });
        }
        Ok(artifacts)
    }
}
