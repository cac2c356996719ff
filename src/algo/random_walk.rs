//! `random_walk`: searchers that move uniformly at random.
//!
//! The simplest baseline: each functioning robot moves to a uniform node of
//! its closed neighbourhood `N[p]` (or of its open neighbourhood with
//! `stay: false`), using only its own position.

use super::{Algorithm, PrepareContext, Prepared};
use crate::graph::{Graph, NodeId};
use crate::model::Scenario;
use crate::policy::{Controller, ControllerFactory, Policy};
use crate::rng::below;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// `random_walk: {stay: true}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomWalkParams {
    /// Whether staying is one of the uniform choices (default true).
    #[serde(default = "yes")]
    pub stay: bool,
}

fn yes() -> bool {
    true
}

impl Default for RandomWalkParams {
    fn default() -> Self {
        RandomWalkParams { stay: true }
    }
}

/// The `random_walk` algorithm.
pub struct RandomWalkAlgorithm(pub RandomWalkParams);

struct Walkers {
    graph: Arc<Graph>,
    stay: bool,
}

struct WalkerEpisode<'a> {
    walkers: &'a Walkers,
    rng: ChaCha8Rng,
}

impl ControllerFactory for Walkers {
    fn start(&self, rng: ChaCha8Rng) -> Box<dyn Controller + '_> {
        Box::new(WalkerEpisode { walkers: self, rng })
    }
}

impl Controller for WalkerEpisode<'_> {
    fn step(&mut self, _t: u32, positions: &[NodeId], next: &mut [NodeId]) {
        for (p, n) in positions.iter().zip(next.iter_mut()) {
            let choices = if self.walkers.stay {
                self.walkers.graph.closed_neighbourhood(*p)
            } else {
                self.walkers.graph.neighbours(*p)
            };
            *n = choices[below(&mut self.rng, choices.len())] as NodeId;
        }
    }
}

impl Algorithm for RandomWalkAlgorithm {
    fn name(&self) -> &'static str {
        "random_walk"
    }
    fn stochastic(&self) -> bool {
        true
    }
    fn prepare(&self, s: &Scenario, _ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        Ok(Prepared {
            policy: Policy::Controller(Box::new(Walkers {
                graph: s.graph.clone(),
                stay: self.0.stay,
            })),
            extras: serde_json::Map::new(),
            artifacts: Vec::new(),
            exact_stand_in: None,
        })
    }
}
