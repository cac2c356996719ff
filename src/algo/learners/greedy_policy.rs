//! Per-robot networks' greedy policy as a closed-loop controller: what a
//! value learner hands the runner besides its fixed paths.
//!
//! A greedy learner's policy is deterministic, so without exploration it is
//! a set of fixed paths ([`super::encoder::HistoryEncoder::greedy_paths`]),
//! which the runner evaluates exactly. With test-time exploration
//! (`evaluation.epsilon`, [`crate::epsilon`]) a robot's history leaves its
//! path, and its next greedy move depends on the history it really has: this
//! controller recomputes each robot's move from the positions it is given,
//! one network evaluation per candidate move. Without exploration it moves
//! exactly along the greedy paths, so Monte Carlo gives the same episodes.

use super::distribution::{HeadScratch, Support};
use super::encoder::HistoryEncoder;
use crate::graph::{Graph, NodeId};
use crate::model::Scenario;
use crate::nn::Mlp;
use crate::policy::{Controller, ControllerFactory};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// Greedy per-robot networks on the history encoding.
pub struct GreedyNets {
    nets: Arc<Vec<Mlp>>,
    encoder: HistoryEncoder,
    graph: Arc<Graph>,
    starts: Vec<NodeId>,
    /// A categorical head's support: robots then move to the least
    /// expected cost-to-go instead of the largest output.
    support: Option<Support>,
}

impl GreedyNets {
    /// The greedy policy of `nets` (one per robot, scalar output) on `s`.
    pub fn new(nets: Vec<Mlp>, encoder: HistoryEncoder, s: &Scenario) -> Self {
        GreedyNets {
            nets: Arc::new(nets),
            encoder,
            graph: s.graph.clone(),
            starts: s.starts.clone(),
            support: None,
        }
    }

    /// The greedy (least `E[Z]`) policy of categorical heads on `support`
    /// (`pd_fac`, `drl_searcher`).
    pub fn categorical(mut self, support: Support) -> Self {
        self.support = Some(support);
        self
    }
}

impl ControllerFactory for GreedyNets {
    fn start(&self, _rng: ChaCha8Rng) -> Box<dyn Controller + '_> {
        let mut z = Vec::new();
        for (net, &p0) in self.nets.iter().zip(&self.starts) {
            self.encoder.start(net, p0, &mut z);
        }
        Box::new(GreedyController {
            policy: self,
            z,
            sc: HeadScratch::default(),
        })
    }
    fn is_deterministic(&self) -> bool {
        true
    }
}

struct GreedyController<'p> {
    policy: &'p GreedyNets,
    z: Vec<f64>,
    sc: HeadScratch,
}

impl Controller for GreedyController<'_> {
    fn step(&mut self, t: u32, positions: &[NodeId], next: &mut [NodeId]) {
        let pol = self.policy;
        for (i, net) in pol.nets.iter().enumerate() {
            let h = net.hidden();
            let zi = &mut self.z[i * h..(i + 1) * h];
            if t > 1 {
                // the robot's own node at t - 1 joins its history
                pol.encoder.advance(net, positions[i], zi);
            }
            next[i] = match &pol.support {
                None => pol.encoder.greedy(net, &pol.graph, positions[i], zi).0,
                Some(sup) => sup.greedy(
                    &pol.encoder,
                    net,
                    &pol.graph,
                    positions[i],
                    zi,
                    &mut self.sc,
                ),
            };
        }
    }
}
