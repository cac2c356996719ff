//! The algorithm slot: one trait every searcher implements, and the schema
//! entry that names them.
//!
//! An [`Algorithm`] turns a [`Scenario`] into a [`Policy`] (training or
//! planning happens here) plus figures for results.json. The engine knows only
//! two kinds of policy: [`Policy::FixedPaths`], deterministic decentralised
//! policies (a robot sees only its own history, so a deterministic one is a
//! fixed path), which the exact evaluator and the fast simulator handle; and
//! [`Policy::Controller`], anything closed-loop or stochastic, which the
//! simulator steps. New algorithms add a file here and a variant of
//! [`AlgorithmSpec`], and never touch the engine.

pub mod adaptive_planner;
pub mod dense;
pub mod fhpe;
mod fixed_paths;
pub mod milp;
pub mod optimal_paths;
pub mod planner;
pub mod planner_bench;
mod random_walk;
pub mod resilient_planner;
pub mod vdn;

pub use adaptive_planner::AdaptivePlannerAlgorithm;
pub use fhpe::{Fhpe, FhpeParams};
pub use fixed_paths::{FixedPathsAlgorithm, FixedPathsParams};
pub use milp::{MilpAlgorithm, MilpParams};
pub use optimal_paths::{OptimalPaths, OptimalPathsParams};
pub use random_walk::{RandomWalkAlgorithm, RandomWalkParams};
pub use resilient_planner::{ResilientPlanner, ResilientPlannerParams};
pub use vdn::{LearnerAlgorithm, LearnerParams};

use crate::config::tagged::{params_or_default, Tagged};
use crate::graph::NodeId;
use crate::impl_tagged_deserialize;
use crate::model::Scenario;
use rand_chacha::ChaCha8Rng;
use serde::de::MapAccess;
use serde::{Serialize, Serializer};

/// `algorithm:` in an experiment file.
#[derive(Debug, Clone, PartialEq)]
pub enum AlgorithmSpec {
    /// Given paths, one per robot, from `t = 0`.
    FixedPaths(FixedPathsParams),
    /// Searchers that move uniformly at random.
    RandomWalk(RandomWalkParams),
    /// Receding-horizon MILP planner (Asfora et al. 2020), HiGHS.
    Milp(MilpParams),
    /// Finite-horizon path enumeration with sequential allocation (Hollinger et al. 2009).
    Fhpe(FhpeParams),
    /// The best joint fixed-path plan by exhaustive enumeration (tiny instances).
    OptimalPaths(OptimalPathsParams),
    /// Fixed paths optimised against the exact failure-aware `E[T]`.
    ResilientPlanner(ResilientPlannerParams),
    /// `resilient_planner`'s paths, re-planned for the survivors when a failure is seen.
    AdaptivePlanner(ResilientPlannerParams),
    /// V2DN: value decomposition with log-sum-exp mixing (the paper's method).
    V2dn(LearnerParams),
    /// VDN: value decomposition with sum mixing.
    Vdn(LearnerParams),
}

impl Tagged for AlgorithmSpec {
    const WHAT: &'static str = "an algorithm";
    const NAMES: &'static [&'static str] = &[
        "fixed_paths",
        "random_walk",
        "fhpe",
        "milp",
        "optimal_paths",
        "resilient_planner",
        "adaptive_planner",
        "v2dn",
        "vdn",
    ];
    fn from_name(name: &str) -> Option<Self> {
        match name {
            "random_walk" => Some(AlgorithmSpec::RandomWalk(RandomWalkParams::default())),
            "milp" => Some(AlgorithmSpec::Milp(MilpParams::default())),
            "fhpe" => Some(AlgorithmSpec::Fhpe(FhpeParams::default())),
            "optimal_paths" => Some(AlgorithmSpec::OptimalPaths(OptimalPathsParams::default())),
            "resilient_planner" => Some(AlgorithmSpec::ResilientPlanner(
                ResilientPlannerParams::default(),
            )),
            "adaptive_planner" => Some(AlgorithmSpec::AdaptivePlanner(
                ResilientPlannerParams::default(),
            )),
            "v2dn" => Some(AlgorithmSpec::V2dn(LearnerParams::default())),
            "vdn" => Some(AlgorithmSpec::Vdn(LearnerParams::default())),
            _ => None,
        }
    }
    fn from_entry<'de, A: MapAccess<'de>>(name: &str, map: &mut A) -> Result<Self, A::Error> {
        Ok(match name {
            "fixed_paths" => AlgorithmSpec::FixedPaths(map.next_value()?),
            "random_walk" => AlgorithmSpec::RandomWalk(params_or_default(map)?),
            "milp" => AlgorithmSpec::Milp(params_or_default(map)?),
            "fhpe" => AlgorithmSpec::Fhpe(params_or_default(map)?),
            "optimal_paths" => AlgorithmSpec::OptimalPaths(params_or_default(map)?),
            "resilient_planner" => AlgorithmSpec::ResilientPlanner(params_or_default(map)?),
            "adaptive_planner" => AlgorithmSpec::AdaptivePlanner(params_or_default(map)?),
            "v2dn" => AlgorithmSpec::V2dn(params_or_default(map)?),
            "vdn" => AlgorithmSpec::Vdn(params_or_default(map)?),
            other => return Err(serde::de::Error::unknown_variant(other, Self::NAMES)),
        })
    }
}
impl_tagged_deserialize!(AlgorithmSpec);

impl Serialize for AlgorithmSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use crate::config::schema::single_entry;
        match self {
            AlgorithmSpec::FixedPaths(p) => single_entry(s, "fixed_paths", p),
            AlgorithmSpec::RandomWalk(p) => single_entry(s, "random_walk", p),
            AlgorithmSpec::Milp(p) => single_entry(s, "milp", p),
            AlgorithmSpec::Fhpe(p) => single_entry(s, "fhpe", p),
            AlgorithmSpec::OptimalPaths(p) => single_entry(s, "optimal_paths", p),
            AlgorithmSpec::ResilientPlanner(p) => single_entry(s, "resilient_planner", p),
            AlgorithmSpec::AdaptivePlanner(p) => single_entry(s, "adaptive_planner", p),
            AlgorithmSpec::V2dn(p) => single_entry(s, "v2dn", p),
            AlgorithmSpec::Vdn(p) => single_entry(s, "vdn", p),
        }
    }
}

impl AlgorithmSpec {
    /// The algorithm this entry describes.
    pub fn build(&self) -> Box<dyn Algorithm> {
        match self {
            AlgorithmSpec::FixedPaths(p) => Box::new(FixedPathsAlgorithm(p.clone())),
            AlgorithmSpec::RandomWalk(p) => Box::new(RandomWalkAlgorithm(p.clone())),
            AlgorithmSpec::Milp(p) => Box::new(MilpAlgorithm(p.clone())),
            AlgorithmSpec::Fhpe(p) => Box::new(Fhpe(p.clone())),
            AlgorithmSpec::OptimalPaths(p) => Box::new(OptimalPaths(p.clone())),
            AlgorithmSpec::ResilientPlanner(p) => Box::new(ResilientPlanner(p.clone())),
            AlgorithmSpec::AdaptivePlanner(p) => Box::new(AdaptivePlannerAlgorithm(p.clone())),
            AlgorithmSpec::V2dn(p) => Box::new(LearnerAlgorithm {
                params: p.clone(),
                v2dn: true,
            }),
            AlgorithmSpec::Vdn(p) => Box::new(LearnerAlgorithm {
                params: p.clone(),
                v2dn: false,
            }),
        }
    }
    /// The algorithm's name as results.json writes it.
    pub fn name(&self) -> &'static str {
        self.build().name()
    }
}

/// What an algorithm gets besides the scenario.
#[derive(Debug, Clone, Default)]
pub struct PrepareContext {
    /// The experiment's master seed.
    pub seed: u64,
    /// The cell's key (see [`crate::rng`]).
    pub cell_key: u64,
    /// Planners shared by the cells of this run ([`planner::Registry`]).
    pub planners: planner::Registry,
}

/// A file an algorithm wants written beside results.json (learning curves, weights).
#[derive(Debug, Clone)]
pub struct Artifact {
    /// File name inside the output directory.
    pub file_name: String,
    /// Contents.
    pub contents: Vec<u8>,
}

/// What [`Algorithm::prepare`] returns.
pub struct Prepared {
    /// The policy to evaluate.
    pub policy: Policy,
    /// Extra figures for the cell's entry in results.json (no timings here).
    pub extras: serde_json::Map<String, serde_json::Value>,
    /// Extra files.
    pub artifacts: Vec<Artifact>,
}

/// A searcher: from a scenario to a policy.
pub trait Algorithm: Send + Sync {
    /// Name in results.json (`fixed_paths`, `random_walk`, ...).
    fn name(&self) -> &'static str;
    /// Checks the parameters against the scenario before anything runs.
    fn check(&self, _scenario: &Scenario) -> Result<(), String> {
        Ok(())
    }
    /// Trains or plans; returns the policy.
    fn prepare(&self, scenario: &Scenario, ctx: &PrepareContext) -> anyhow::Result<Prepared>;
}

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
