//! What the engine runs: a team [`Policy`], either fixed paths or a
//! closed-loop [`Controller`] started afresh each episode by a
//! [`ControllerFactory`].
//!
//! These are the only types the engine (`sim`, `exact`, `montecarlo`) knows
//! of the algorithms: every algorithm hands the engine one of these, so the
//! engine never imports an algorithm. A robot sees only its own history, so a
//! deterministic decentralised policy is a set of fixed paths, which the exact
//! evaluator and the fast simulator handle; anything closed-loop or stochastic
//! is a controller that the simulator steps.

use crate::graph::NodeId;
use crate::model::Scenario;
use rand_chacha::ChaCha8Rng;

/// A policy of the whole team.
pub enum Policy {
    /// One path per robot, `t = 0..=t_max` (padded by staying); robot `i`
    /// follows `paths[i]` while it functions. Deterministic and decentralised.
    FixedPaths(Vec<Vec<NodeId>>),
    /// A closed-loop or stochastic controller, started afresh each episode.
    Controller(Box<dyn ControllerFactory>),
}

impl Policy {
    /// The fixed paths, if the policy is one.
    pub fn fixed_paths(&self) -> Option<&[Vec<NodeId>]> {
        match self {
            Policy::FixedPaths(p) => Some(p),
            Policy::Controller(_) => None,
        }
    }
}

/// Starts a [`Controller`] for one episode.
pub trait ControllerFactory: Send + Sync {
    /// A controller for one episode; `rng` is the episode's policy stream.
    fn start(&self, rng: ChaCha8Rng) -> Box<dyn Controller + '_>;
    /// True if the controller never draws from its stream, so its moves are a
    /// function of the positions alone (then, without in-execution failures,
    /// it has one trajectory per alive set and can be evaluated exactly;
    /// see [`crate::exact::evaluate_controller`]).
    fn is_deterministic(&self) -> bool {
        false
    }
    /// Figures about the work done so far (e.g. solver calls), for
    /// timings.json; `None` if there is nothing to say.
    fn stats(&self) -> Option<serde_json::Value> {
        None
    }
}

impl<T: ControllerFactory + ?Sized> ControllerFactory for std::sync::Arc<T> {
    fn start(&self, rng: ChaCha8Rng) -> Box<dyn Controller + '_> {
        (**self).start(rng)
    }
    fn is_deterministic(&self) -> bool {
        (**self).is_deterministic()
    }
    fn stats(&self) -> Option<serde_json::Value> {
        (**self).stats()
    }
}

/// Chooses the team's moves step by step.
pub trait Controller {
    /// Step `t` (from 1): `positions[i]` is robot `i`'s node at `t - 1` (a
    /// failed robot's node is frozen where it failed; nothing else tells of a
    /// failure). Write every robot's next node into `next`; each must be
    /// `positions[i]` or a neighbour. Only functioning robots' moves apply.
    fn step(&mut self, t: u32, positions: &[NodeId], next: &mut [NodeId]);
}

/// Pads paths (already checked to start right and follow edges) to `t_max + 1` nodes.
pub fn pad_paths(paths: &mut [Vec<NodeId>], t_max: u32) {
    for p in paths.iter_mut() {
        let last = *p.last().expect("paths are non-empty");
        p.resize(t_max as usize + 1, last);
    }
}

/// Converts index paths to the label lists results.json reports.
pub fn paths_to_json(scenario: &Scenario, paths: &[Vec<NodeId>]) -> serde_json::Value {
    serde_json::Value::Array(
        paths
            .iter()
            .map(|p| {
                serde_json::Value::Array(
                    p.iter()
                        .map(|&v| serde_json::to_value(scenario.graph.label(v)).unwrap_or_default())
                        .collect(),
                )
            })
            .collect(),
    )
}
