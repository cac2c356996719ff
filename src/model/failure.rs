//! Robot failures: before deployment, and during execution (independent per
//! step, or on a schedule), and what failed robots do.

use super::FailedRobots;
use crate::graph::NodeId;
use crate::rng::{below, Bernoulli};
use rand_core::Rng;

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

/// Draws the failures of one episode, step by step, in semantics.md's order:
/// the one sampler of the simulator and of the learners' training episodes.
#[derive(Debug, Clone)]
pub struct FailureSampler {
    pre: Vec<Bernoulli>,
    exec: Vec<Bernoulli>,
    any_exec: bool,
    schedule: Vec<u32>,
    sensors: bool,
}

impl FailureSampler {
    /// The sampler of a failure model.
    pub fn new(f: &FailureModel) -> Self {
        let (exec, schedule) = match &f.in_execution {
            ExecFailures::PerStep(p) => {
                (p.iter().map(|&p| Bernoulli::new(p)).collect(), Vec::new())
            }
            ExecFailures::Schedule(s) => {
                (vec![Bernoulli::new(0.0); f.predeployment.len()], s.clone())
            }
        };
        FailureSampler {
            pre: f.predeployment.iter().map(|&p| Bernoulli::new(p)).collect(),
            any_exec: exec.iter().any(|b: &Bernoulli| !b.is_never()),
            exec,
            schedule,
            sensors: f.sensors(),
        }
    }

    /// `t = 0`: the functioning robots' mask after pre-deployment failures
    /// (one draw per robot); failed robots become sensors on their start
    /// nodes when failed robots are sensors.
    #[inline]
    pub fn deploy<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
        starts: &[NodeId],
        sensors: &mut Vec<NodeId>,
    ) -> u64 {
        let n = starts.len();
        let mut alive: u64 = if n == 64 { u64::MAX } else { (1u64 << n) - 1 };
        for (i, b) in self.pre.iter().enumerate() {
            if b.sample(rng) {
                alive &= !(1u64 << i);
                if self.sensors {
                    sensors.push(starts[i]);
                }
            }
        }
        alive
    }

    /// Step 1 of time `t`: independent failures (one draw per functioning
    /// robot that can fail), then the schedule's failure if `t` is listed
    /// (`cursor` walks the schedule). A robot failing here becomes a sensor on
    /// its node `pos[i] = p_{t-1}` when failed robots are sensors. Returns the
    /// functioning robots' mask.
    #[inline]
    pub fn strike<R: Rng + ?Sized>(
        &self,
        t: u32,
        rng: &mut R,
        cursor: &mut usize,
        mut alive: u64,
        pos: &[NodeId],
        sensors: &mut Vec<NodeId>,
    ) -> u64 {
        if self.any_exec {
            let mut m = alive;
            while m != 0 {
                let i = m.trailing_zeros() as usize;
                m &= m - 1;
                let b = &self.exec[i];
                if !b.is_never() && b.sample(rng) {
                    alive &= !(1u64 << i);
                    if self.sensors {
                        sensors.push(pos[i]);
                    }
                }
            }
        }
        if *cursor < self.schedule.len() && self.schedule[*cursor] == t {
            *cursor += 1;
            let count = alive.count_ones() as usize;
            if count > 0 {
                let mut m = alive;
                for _ in 0..below(rng, count) {
                    m &= m - 1;
                }
                let i = m.trailing_zeros() as usize;
                alive &= !(1u64 << i);
                if self.sensors {
                    sensors.push(pos[i]);
                }
            }
        }
        alive
    }
}
