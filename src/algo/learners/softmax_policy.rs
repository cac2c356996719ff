//! Per-robot softmax policies on the history encoding, sampled at test
//! time (CE-PG and mSAC-Searcher's actors): a controller whose robots each
//! draw their move from `softmax_a f_i([s ; onehot(a)])` on their own
//! history, one uniform number per robot per step from the episode's policy
//! stream, so Monte Carlo runs are deterministic for a given seed; and what
//! such a learner hands the runner ([`TrainedPolicies::prepared`]).

use super::encoder::HistoryEncoder;
use super::training::TrainingLog;
use super::weights::LearnerWeights;
use crate::algo::Prepared;
use crate::graph::{Graph, NodeId};
use crate::model::Scenario;
use crate::nn::{softmax, Mlp};
use crate::policy::{pad_paths, Controller, ControllerFactory, Policy};
use crate::rng::unit_f64;
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// The index drawn from `probs` by one uniform number.
pub fn draw(probs: &[f64], rng: &mut ChaCha8Rng) -> usize {
    let u = unit_f64(rng);
    let mut acc = 0.0;
    for (i, &p) in probs.iter().enumerate() {
        acc += p;
        if u < acc {
            return i;
        }
    }
    probs.len() - 1
}

/// Trained policies, sampled at test time: every functioning robot draws
/// its move from its own softmax policy on its own history.
pub struct SoftmaxPolicy {
    nets: Arc<Vec<Mlp>>,
    encoder: HistoryEncoder,
    graph: Arc<Graph>,
    starts: Vec<NodeId>,
}

impl SoftmaxPolicy {
    /// The policies of `nets` (one per robot) on scenario `s`.
    pub fn new(nets: Vec<Mlp>, encoder: HistoryEncoder, s: &Scenario) -> Self {
        SoftmaxPolicy {
            nets: Arc::new(nets),
            encoder,
            graph: s.graph.clone(),
            starts: s.starts.clone(),
        }
    }
}

impl ControllerFactory for SoftmaxPolicy {
    fn start(&self, rng: ChaCha8Rng) -> Box<dyn Controller + '_> {
        let mut z = Vec::new();
        for (net, &p0) in self.nets.iter().zip(&self.starts) {
            self.encoder.start(net, p0, &mut z);
        }
        Box::new(SoftmaxController {
            policy: self,
            z,
            rng,
            scores: Vec::new(),
            probs: Vec::new(),
        })
    }
}

struct SoftmaxController<'p> {
    policy: &'p SoftmaxPolicy,
    z: Vec<f64>,
    rng: ChaCha8Rng,
    scores: Vec<f64>,
    probs: Vec<f64>,
}

impl Controller for SoftmaxController<'_> {
    fn step(&mut self, t: u32, positions: &[NodeId], next: &mut [NodeId]) {
        let pol = self.policy;
        for (i, net) in pol.nets.iter().enumerate() {
            let h = net.hidden();
            let zi = &mut self.z[i * h..(i + 1) * h];
            if t > 1 {
                // the robot's own node at t - 1 joins its history
                pol.encoder.advance(net, positions[i], zi);
            }
            pol.encoder
                .scores(net, &pol.graph, positions[i], zi, &mut self.scores, None);
            self.probs.resize(self.scores.len(), 0.0);
            softmax(&self.scores, &mut self.probs);
            let k = draw(&self.probs, &mut self.rng);
            next[i] = pol.graph.closed_neighbourhood(positions[i])[k] as NodeId;
        }
    }
}

/// A policy learner's trained networks and training figures.
pub struct TrainedPolicies {
    /// The learner's name (for the weights artefact).
    pub name: &'static str,
    /// The encoding the networks read.
    pub encoder: HistoryEncoder,
    /// One policy network (scores) per robot.
    pub nets: Vec<Mlp>,
    /// The training log.
    pub log: TrainingLog,
    /// Epochs trained.
    pub epochs: u64,
    /// Whether failures were sampled in training.
    pub train_failures: bool,
    /// Learning-curve block size.
    pub curve_every: u64,
    /// Whether to write `weights.json`.
    pub save_weights: bool,
    /// What results.json's `test_policy` says Monte Carlo sampled.
    pub test_policy: &'static str,
}

impl TrainedPolicies {
    /// The sampled policies for Monte Carlo, the greedy policies' fixed
    /// paths for the exact figures, results.json's training figures
    /// (`greedy_paths`, `epochs`, `final_<metric>`, `final_return`,
    /// `train_failures`, `test_policy`) and the artefacts (learning curve,
    /// weights).
    pub fn prepared(self, s: &Scenario) -> anyhow::Result<Prepared> {
        let greedy = self
            .encoder
            .greedy_paths(&self.nets, &s.graph, &s.starts, s.t_max);
        let mut extras = self
            .log
            .extras(s, &greedy, self.epochs, self.train_failures);
        extras.insert("test_policy".into(), self.test_policy.into());
        let weights = self
            .save_weights
            .then(|| LearnerWeights::new(self.name, s, self.encoder, 1.0, &self.nets));
        let artifacts = self.log.artifacts(self.curve_every, weights.as_ref())?;
        let mut stand_in = greedy;
        pad_paths(&mut stand_in, s.t_max);
        let sampled = SoftmaxPolicy::new(self.nets, self.encoder, s);
        Ok(Prepared {
            policy: Policy::Controller(Box::new(sampled)),
            extras,
            artifacts,
            exact_stand_in: Some(stand_in),
        })
    }
}
