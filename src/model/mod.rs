//! The world of semantics.md, compiled: one [`Scenario`] per result cell.
//!
//! A scenario is what the simulator, the exact evaluator and every algorithm
//! see: the graph, the robots' start nodes, the target model, the failure
//! model, the capture rule and `t_max`, all as dense indices and numbers.
//! It is built and checked from the YAML by [`crate::config::validate`].

mod failure;
mod rules;
pub(crate) mod target;
mod world;

pub use failure::{ExecFailures, FailureModel, FailureSampler};
pub use rules::{CaptureRule, FailedRobots};
pub use target::{start_distribution, Motion, TargetModel};
pub use world::World;

use crate::graph::{Graph, NodeId};
use std::sync::Arc;

/// Everything an episode needs to know about the world.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The search graph.
    pub graph: Arc<Graph>,
    /// Start node of each robot (`N = starts.len()`).
    pub starts: Vec<NodeId>,
    /// The target model.
    pub target: TargetModel,
    /// The failure model.
    pub failure: FailureModel,
    /// The capture rule.
    pub capture: CaptureRule,
    /// The horizon `t_max` (steps `1..=t_max` follow `t = 0`).
    pub t_max: u32,
}

impl Scenario {
    /// Number of robots `N`.
    pub fn num_robots(&self) -> usize {
        self.starts.len()
    }
    /// Number of nodes `n`.
    pub fn num_nodes(&self) -> usize {
        self.graph.num_nodes()
    }
}
