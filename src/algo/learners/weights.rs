//! The trained-policy artefact: `weights.json`, written by any learner whose
//! policy is one [`Mlp`] per robot on the history encoding
//! ([`super::encoder`]), and loaded by `rmures eval` without knowing which
//! learner wrote it.
//!
//! Format `rmures-learner-weights/1`: the networks, the encoding's `beta`,
//! the graph's node labels (checked against the scenario it is evaluated
//! on) and, for reference, the algorithm, its team mixer's temperature and
//! the training start nodes. The greedy policy of the networks (each robot
//! moves to the neighbour of largest output, or, for the distributional
//! learners' categorical heads, of least expected cost-to-go) is
//! deterministic, so it is a set of fixed paths that the engine evaluates
//! exactly.

use super::distribution::Support;
use super::encoder::HistoryEncoder;
use super::greedy_policy::GreedyNets;
use crate::graph::NodeId;
use crate::model::Scenario;
use crate::nn::Mlp;
use crate::policy::{pad_paths, Policy};
use anyhow::{bail, Context};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The `weights.json` artifact of a trained learner (format `rmures-learner-weights/1`).
///
/// `robots[i]` is robot `i`'s flat [`Mlp`] parameter vector, layout of
/// [`crate::nn::mlp`]: `W1` (`2n x hidden`, column-major, columns
/// `0..n` = history nodes, `n..2n` = destination nodes, both in the order of
/// `node_labels`), `b1` (`hidden`), `W2` (`hidden`, or `atoms x hidden`
/// row-major for a categorical head), `b2` (1, or `atoms`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearnerWeights {
    /// `rmures-learner-weights/1`.
    pub format: String,
    /// The learner that wrote it (`v2dn`, `vdn`, ...).
    pub algorithm: String,
    /// Graph name.
    pub graph: String,
    /// Node labels in index order.
    pub node_labels: Vec<serde_json::Value>,
    /// Encoding discount `beta`.
    pub beta: f64,
    /// Hidden units.
    pub hidden: usize,
    /// The team mixer's log-sum-exp temperature (1 where there is none).
    pub temperature: f64,
    /// Training start nodes (labels), for reference.
    pub starts: Vec<serde_json::Value>,
    /// One flat parameter vector per robot.
    pub robots: Vec<Vec<f64>>,
    /// The atoms of a categorical head (`pd_fac`, `drl_searcher`): the
    /// networks output `p(z | s, a)` logits and robots minimise `E[Z]`;
    /// absent for a scalar value or score network.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub support: Option<Support>,
}

/// Format tag of [`LearnerWeights`].
pub const WEIGHTS_FORMAT: &str = "rmures-learner-weights/1";

impl LearnerWeights {
    /// The artefact of per-robot networks `nets` trained by `algorithm` on `s`.
    pub fn new(
        algorithm: &str,
        s: &Scenario,
        encoder: HistoryEncoder,
        temperature: f64,
        nets: &[Mlp],
    ) -> Self {
        let lab = |v: NodeId| serde_json::to_value(s.graph.label(v)).unwrap_or_default();
        LearnerWeights {
            format: WEIGHTS_FORMAT.into(),
            algorithm: algorithm.into(),
            graph: s.graph.name().into(),
            node_labels: (0..s.num_nodes()).map(lab).collect(),
            beta: encoder.beta,
            hidden: nets.first().map_or(0, Mlp::hidden),
            temperature,
            starts: s.starts.iter().map(|&v| lab(v)).collect(),
            robots: nets.iter().map(|m| m.params().to_vec()).collect(),
            support: None,
        }
    }

    /// The same for networks with a categorical head on `support`.
    pub fn categorical(mut self, support: Support) -> Self {
        self.support = Some(support);
        self
    }

    /// Parses a `weights.json` artifact.
    pub fn from_json(text: &str) -> anyhow::Result<Self> {
        let w: LearnerWeights = serde_json::from_str(text).context("not a learner weights file")?;
        if w.format != WEIGHTS_FORMAT {
            bail!("weights format `{}`, expected `{WEIGHTS_FORMAT}`", w.format);
        }
        Ok(w)
    }

    /// Reads and parses a `weights.json` file (errors name the file).
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        Self::from_json(&text).with_context(|| path.display().to_string())
    }

    /// The networks, checked against a graph of `n` nodes.
    pub fn networks(&self, n: usize) -> anyhow::Result<Vec<Mlp>> {
        let out = self.support.map_or(1, |s| s.atoms);
        let len = 2 * n * self.hidden + self.hidden + out * (self.hidden + 1);
        self.robots
            .iter()
            .enumerate()
            .map(|(i, p)| {
                if p.len() != len {
                    bail!(
                        "robot {i}: {} parameters, expected {len} for {n} nodes and hidden {}",
                        p.len(),
                        self.hidden
                    );
                }
                let mut m = Mlp::zeros(2 * n, self.hidden, out);
                m.params_mut().copy_from_slice(p);
                Ok(m)
            })
            .collect()
    }

    /// The greedy paths (padded to `t_max + 1`) of the weights on scenario
    /// `s` (same graph, same node order, same robot count; start nodes,
    /// failure and target models and `t_max` may differ).
    pub fn greedy_paths(&self, s: &Scenario) -> anyhow::Result<Vec<Vec<NodeId>>> {
        let n = s.num_nodes();
        if self.node_labels.len() != n {
            bail!(
                "weights are for a graph of {} nodes (`{}`), the scenario's has {n}",
                self.node_labels.len(),
                self.graph
            );
        }
        for (v, l) in self.node_labels.iter().enumerate() {
            let here = serde_json::to_value(s.graph.label(v)).unwrap_or_default();
            if here != *l {
                bail!("node {v} is {l} in the weights but {here} in the scenario's graph");
            }
        }
        if self.robots.len() != s.num_robots() {
            bail!(
                "weights have {} robots, the scenario {}",
                self.robots.len(),
                s.num_robots()
            );
        }
        let nets = self.networks(n)?;
        let encoder = HistoryEncoder { n, beta: self.beta };
        let mut paths = match self.support {
            None => encoder.greedy_paths(&nets, &s.graph, &s.starts, s.t_max),
            Some(sup) => sup.greedy_paths(&encoder, &nets, &s.graph, &s.starts, s.t_max),
        };
        pad_paths(&mut paths, s.t_max);
        Ok(paths)
    }

    /// The policy `rmures eval` evaluates: the greedy paths on `s`.
    pub fn policy_for(&self, s: &Scenario) -> anyhow::Result<Policy> {
        Ok(Policy::FixedPaths(self.greedy_paths(s)?))
    }

    /// The same greedy policy as a controller deciding from the robots'
    /// real histories (for test-time exploration), checked like
    /// [`LearnerWeights::greedy_paths`].
    pub fn controller_for(&self, s: &Scenario) -> anyhow::Result<GreedyNets> {
        self.greedy_paths(s)?;
        let n = s.num_nodes();
        let encoder = HistoryEncoder { n, beta: self.beta };
        let greedy = GreedyNets::new(self.networks(n)?, encoder, s);
        Ok(match self.support {
            None => greedy,
            Some(sup) => greedy.categorical(sup),
        })
    }

    /// What results.json says the evaluated policy is.
    pub fn describe(&self) -> String {
        format!("trained {} weights", self.algorithm)
    }
}
