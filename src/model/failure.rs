//! Robot failures: before deployment, and during execution (independent per
//! step, or on a schedule), and what failed robots do.

use super::FailedRobots;

/// In-execution failures, compiled.
#[derive(Debug, Clone, PartialEq)]
pub enum ExecFailures {
    /// Robot `i` fails at each step `1..=t_max` with probability `p[i]`.
    PerStep(Vec<f64>),
    /// At each listed step one functioning robot, chosen uniformly, fails.
    Schedule(Vec<u32>),
}

/// The failure model of semantics.md.
#[derive(Debug, Clone, PartialEq)]
pub struct FailureModel {
    /// Probability that robot `i` is out before deployment.
    pub predeployment: Vec<f64>,
    /// In-execution failures.
    pub in_execution: ExecFailures,
    /// What failed robots do.
    pub failed_robots: FailedRobots,
}

impl FailureModel {
    /// No failures at all, for `n` robots.
    pub fn none(n: usize) -> Self {
        FailureModel {
            predeployment: vec![0.0; n],
            in_execution: ExecFailures::PerStep(vec![0.0; n]),
            failed_robots: FailedRobots::Withdraw,
        }
    }

    /// True if a robot can fail during execution.
    pub fn has_in_execution(&self) -> bool {
        match &self.in_execution {
            ExecFailures::PerStep(p) => p.iter().any(|&p| p > 0.0),
            ExecFailures::Schedule(s) => !s.is_empty(),
        }
    }

    /// True if failed robots keep detecting.
    pub fn sensors(&self) -> bool {
        self.failed_robots == FailedRobots::StationarySensor
    }
}
