//! Target models: start distributions and motion (random walk, explicit
//! matrix, stationary, reactive adversarial), compiled to per-node tables.
//!
//! The target's rule of motion lives here once: [`Motion::for_each_move`] is
//! its distribution (the exact and dense evaluators and the planners walk
//! it) and [`TargetModel::step`] samples it (the simulator and the learners'
//! training episodes draw from it). A reactive target is uniform over its
//! adversarial choices; every other target follows its successor table.

use crate::graph::{Graph, NodeId};
use crate::rng::{below, unit_f64};
use rand_core::Rng;

/// What a planner's belief assumes of a reactive target (see [`Motion::belief_motion`]).
static BELIEF_OF_REACTIVE: Motion = Motion::RandomWalk;

/// How the target moves, with per-node tables ready for the hot loops.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// Uniform over `N[v]` (neighbours and staying), `1 / (deg + 1)` each.
    RandomWalk,
    /// Never moves.
    Stationary,
    /// To the node of `N[v]` farthest (in hops) from the nearest functioning
    /// robot at `t - 1`; ties uniform; stays when no robot functions.
    ReactiveAdversarial,
    /// Row `v` lists `(u, p)` with `p > 0`, summing to 1.
    Matrix(Vec<Vec<(NodeId, f64)>>),
}

impl Motion {
    /// True if the target's move depends on the robots.
    pub fn is_reactive(&self) -> bool {
        matches!(self, Motion::ReactiveAdversarial)
    }

    /// The distribution of the next node from `v` for a non-reactive motion.
    ///
    /// Calls `f(u, p)` for each successor with positive probability.
    #[inline]
    pub fn for_each_successor(&self, graph: &Graph, v: NodeId, mut f: impl FnMut(NodeId, f64)) {
        match self {
            Motion::RandomWalk => {
                let nb = graph.closed_neighbourhood(v);
                let p = 1.0 / nb.len() as f64;
                for &u in nb {
                    f(u as NodeId, p);
                }
            }
            Motion::Stationary => f(v, 1.0),
            Motion::Matrix(rows) => {
                for &(u, p) in &rows[v] {
                    f(u, p);
                }
            }
            Motion::ReactiveAdversarial => {
                unreachable!("reactive motion has no fixed successor distribution")
            }
        }
    }

    /// The motion a planner's belief propagates: a reactive target is
    /// modelled as a random walk, since the planner cannot know its rule's
    /// future inputs; any other motion is itself.
    pub fn belief_motion(&self) -> &Motion {
        if self.is_reactive() {
            &BELIEF_OF_REACTIVE
        } else {
            self
        }
    }

    /// The target's rule of motion as a distribution: calls `f(u, p)` for
    /// every next node `u` of a target at `v` with its probability `p > 0`.
    /// `robots` are the functioning robots' nodes at `t - 1` (read by the
    /// reactive rule only: uniform over [`Motion::adversarial_choices`]);
    /// `choices` is scratch.
    #[inline]
    pub fn for_each_move(
        &self,
        graph: &Graph,
        v: NodeId,
        robots: &[NodeId],
        choices: &mut Vec<NodeId>,
        mut f: impl FnMut(NodeId, f64),
    ) {
        if self.is_reactive() {
            Motion::adversarial_choices(graph, v, robots, choices);
            let p = 1.0 / choices.len() as f64;
            for &u in choices.iter() {
                f(u, p);
            }
        } else {
            self.for_each_successor(graph, v, f);
        }
    }

    /// The nodes of `N[v]` that maximise the hop distance to the nearest of
    /// `robots` (written into `out`); all of `v` alone if `robots` is empty.
    pub fn adversarial_choices(graph: &Graph, v: NodeId, robots: &[NodeId], out: &mut Vec<NodeId>) {
        out.clear();
        if robots.is_empty() {
            out.push(v);
            return;
        }
        let mut best = 0u16;
        for &c in graph.closed_neighbourhood(v) {
            let row = graph.distances_from(c as NodeId);
            let d = robots.iter().map(|&r| row[r]).min().unwrap_or(u16::MAX);
            if out.is_empty() || d > best {
                out.clear();
                best = d;
                out.push(c as NodeId);
            } else if d == best {
                out.push(c as NodeId);
            }
        }
    }
}

/// The target model: start distribution, motion, and how many targets.
///
/// The start distribution is the evaluation's (the exact evaluator, the
/// simulator and the planners' prior read it); learners' training episodes
/// may start the target elsewhere ([`TargetModel::with_training_start`],
/// YAML `target.training_start`; the authors' code trains on five nodes and
/// tests on one, baselines.md divergence 2).
#[derive(Debug, Clone, PartialEq)]
pub struct TargetModel {
    /// `P(e_0 = v)` for every node.
    pub start: Vec<f64>,
    /// Cumulative start distribution (for sampling), last entry 1.
    pub start_cdf: Vec<f64>,
    /// The start distribution of training episodes, when it differs from `start`.
    pub training_start: Option<Vec<f64>>,
    /// Its cumulative form (for sampling).
    training_start_cdf: Option<Vec<f64>>,
    /// How the target moves.
    pub motion: Motion,
    /// Number of independent targets `K`.
    pub count: usize,
    /// Cumulative matrix rows (for sampling), parallel to `Motion::Matrix`.
    pub matrix_cdf: Vec<Vec<f64>>,
}

impl TargetModel {
    /// Builds the model and its sampling tables.
    pub fn new(start: Vec<f64>, motion: Motion, count: usize) -> Self {
        let start_cdf = cumulative(&start);
        let matrix_cdf = match &motion {
            Motion::Matrix(rows) => rows
                .iter()
                .map(|r| cumulative(&r.iter().map(|&(_, p)| p).collect::<Vec<_>>()))
                .collect(),
            _ => Vec::new(),
        };
        TargetModel {
            start,
            start_cdf,
            training_start: None,
            training_start_cdf: None,
            motion,
            count,
            matrix_cdf,
        }
    }

    /// The same model whose training episodes start the target(s) by
    /// `start` instead (`None`: as in evaluation).
    pub fn with_training_start(mut self, start: Option<Vec<f64>>) -> Self {
        self.training_start_cdf = start.as_deref().map(cumulative);
        self.training_start = start;
        self
    }

    /// The start distribution of training episodes (the evaluation's unless
    /// [`TargetModel::with_training_start`] set another).
    pub fn training_start(&self) -> &[f64] {
        self.training_start.as_deref().unwrap_or(&self.start)
    }
}

impl TargetModel {
    /// Samples one step of every target in `targets` (in place), in order,
    /// by the rule of [`Motion::for_each_move`]: a random walk draws one
    /// uniform index, a matrix row one uniform number, a reactive target one
    /// index among its adversarial choices when there are several.
    /// `robots` are the functioning robots' nodes at `t - 1`; `choices` is scratch.
    #[inline(always)]
    pub fn step<R: Rng + ?Sized>(
        &self,
        graph: &Graph,
        targets: &mut [NodeId],
        robots: &[NodeId],
        choices: &mut Vec<NodeId>,
        rng: &mut R,
    ) {
        match &self.motion {
            Motion::RandomWalk => {
                for e in targets.iter_mut() {
                    let nb = graph.closed_neighbourhood(*e);
                    *e = nb[below(rng, nb.len())] as NodeId;
                }
            }
            Motion::Stationary => {}
            Motion::Matrix(rows) => {
                for e in targets.iter_mut() {
                    let j = sample_cdf(&self.matrix_cdf[*e], unit_f64(rng));
                    *e = rows[*e][j].0;
                }
            }
            Motion::ReactiveAdversarial => {
                for e in targets.iter_mut() {
                    Motion::adversarial_choices(graph, *e, robots, choices);
                    *e = if choices.len() == 1 {
                        choices[0]
                    } else {
                        choices[below(rng, choices.len())]
                    };
                }
            }
        }
    }

    /// Draws the start node of one target.
    #[inline]
    pub fn sample_start<R: Rng + ?Sized>(&self, rng: &mut R) -> NodeId {
        sample_cdf(&self.start_cdf, unit_f64(rng))
    }

    /// Draws the start node of one target in a training episode (one
    /// uniform number, like [`TargetModel::sample_start`]).
    #[inline]
    pub fn sample_training_start<R: Rng + ?Sized>(&self, rng: &mut R) -> NodeId {
        let cdf = self.training_start_cdf.as_ref().unwrap_or(&self.start_cdf);
        sample_cdf(cdf, unit_f64(rng))
    }
}

/// Running sums with the last entry forced to exactly 1 (so a draw in `[0, 1)` always lands).
pub(crate) fn cumulative(p: &[f64]) -> Vec<f64> {
    let mut acc = 0.0;
    let mut out: Vec<f64> = p
        .iter()
        .map(|&x| {
            acc += x;
            acc
        })
        .collect();
    if let Some(last) = out.iter().rposition(|_| true) {
        // the last positive entry closes the distribution
        let last_pos = p.iter().rposition(|&x| x > 0.0).unwrap_or(last);
        for v in out.iter_mut().skip(last_pos) {
            *v = 1.0;
        }
    }
    out
}

/// Index of the first cumulative entry above `u`.
#[inline]
pub(crate) fn sample_cdf(cdf: &[f64], u: f64) -> usize {
    cdf.partition_point(|&c| c <= u).min(cdf.len() - 1)
}

/// The paper's start distribution: uniform over nodes that are neither a
/// start node nor adjacent to one. `None` if no node is left.
pub fn start_distribution(graph: &Graph, starts: &[NodeId]) -> Option<Vec<f64>> {
    let n = graph.num_nodes();
    let allowed: Vec<bool> = (0..n)
        .map(|v| starts.iter().all(|&s| graph.distance(s, v) > 1))
        .collect();
    let k = allowed.iter().filter(|&&a| a).count();
    if k == 0 {
        return None;
    }
    Some(
        allowed
            .iter()
            .map(|&a| if a { 1.0 / k as f64 } else { 0.0 })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cdf_sampling_hits_every_positive_entry_and_no_zero_one() {
        let cdf = cumulative(&[0.0, 0.25, 0.0, 0.75, 0.0]);
        assert_eq!(sample_cdf(&cdf, 0.0), 1);
        assert_eq!(sample_cdf(&cdf, 0.2499), 1);
        assert_eq!(sample_cdf(&cdf, 0.25), 3);
        assert_eq!(sample_cdf(&cdf, 0.999_999_999), 3);
    }
}
