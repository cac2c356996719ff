//! Test-time exploration (`evaluation.epsilon`): any closed-loop policy,
//! made epsilon-greedy over the legal moves.
//!
//! The authors' evaluation script keeps `epsilon = 0.1` at test time
//! (baselines.md divergence 14). [`EpsilonGreedy`] wraps a
//! [`ControllerFactory`]: at every step each robot's move is the wrapped
//! controller's, except that with probability `epsilon` it is replaced by a
//! move drawn uniformly from the robot's closed neighbourhood (neighbours
//! and staying). Each robot draws one coin per step, and a second number
//! when the coin says explore, in robot order, from the episode's
//! [`Purpose::Exploration`] stream, so the episode is a function of
//! `(seed, cell, episode)` whatever the thread count, and the wrapped
//! controller's own stream is untouched. The wrapped controller sees the
//! robots' real positions at the next step, so a learner's policy reads a
//! history that includes the random moves: it must decide from the
//! positions it is given (every learner's controller does; fixed paths
//! cannot, and the runner refuses them).
//!
//! The result is stochastic, so it is evaluated by Monte Carlo only.

use crate::graph::{Graph, NodeId};
use crate::policy::{Controller, ControllerFactory};
use crate::rng::{below, Bernoulli, Purpose, StreamFactory};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// A controller factory whose robots explore with probability `epsilon`.
pub struct EpsilonGreedy {
    inner: Box<dyn ControllerFactory>,
    graph: Arc<Graph>,
    coin: Bernoulli,
    streams: StreamFactory,
}

impl EpsilonGreedy {
    /// `inner`, exploring with probability `epsilon` on `graph`; the
    /// exploration streams derive from `(seed, cell)`.
    pub fn new(
        inner: Box<dyn ControllerFactory>,
        graph: Arc<Graph>,
        epsilon: f64,
        seed: u64,
        cell: u64,
    ) -> Self {
        EpsilonGreedy {
            inner,
            graph,
            coin: Bernoulli::new(epsilon),
            streams: StreamFactory::new(seed, cell, Purpose::Exploration),
        }
    }
}

impl ControllerFactory for EpsilonGreedy {
    fn start(&self, rng: ChaCha8Rng) -> Box<dyn Controller + '_> {
        // the policy stream's number is the episode index (crate::sim)
        let explore = self.streams.get(rng.get_stream());
        Box::new(Exploring {
            inner: self.inner.start(rng),
            graph: &self.graph,
            coin: self.coin,
            rng: explore,
        })
    }
    fn stats(&self) -> Option<serde_json::Value> {
        self.inner.stats()
    }
}

struct Exploring<'a> {
    inner: Box<dyn Controller + 'a>,
    graph: &'a Graph,
    coin: Bernoulli,
    rng: ChaCha8Rng,
}

impl Controller for Exploring<'_> {
    fn step(&mut self, t: u32, positions: &[NodeId], next: &mut [NodeId]) {
        self.inner.step(t, positions, next);
        for (i, &p) in positions.iter().enumerate() {
            if self.coin.sample(&mut self.rng) {
                let nb = self.graph.closed_neighbourhood(p);
                next[i] = nb[below(&mut self.rng, nb.len())] as NodeId;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Always stays.
    struct Stay;
    impl ControllerFactory for Stay {
        fn start(&self, _rng: ChaCha8Rng) -> Box<dyn Controller + '_> {
            Box::new(StayController)
        }
    }
    struct StayController;
    impl Controller for StayController {
        fn step(&mut self, _t: u32, positions: &[NodeId], next: &mut [NodeId]) {
            next.copy_from_slice(positions);
        }
    }

    fn line(n: usize) -> Arc<Graph> {
        Arc::new(crate::graph::line(n).unwrap())
    }

    #[test]
    fn explores_about_epsilon_of_the_time_with_legal_moves_only() {
        let g = line(5);
        let f = EpsilonGreedy::new(Box::new(Stay), g.clone(), 0.3, 7, 9);
        let (mut moved, mut steps) = (0usize, 0usize);
        for ep in 0..200u64 {
            let mut c = f.start(crate::rng::stream(7, 9, Purpose::Policy, ep));
            let mut pos = vec![2usize, 0];
            let mut next = vec![0; 2];
            for t in 1..=50 {
                c.step(t, &pos, &mut next);
                for i in 0..2 {
                    assert!(g.is_move(pos[i], next[i]), "{} -> {}", pos[i], next[i]);
                    moved += usize::from(next[i] != pos[i]);
                    steps += 1;
                }
                pos.copy_from_slice(&next);
            }
        }
        // a move happens when exploring picks another node: 0.3 * (deg / (deg + 1)),
        // between 0.3 * 1/2 (ends) and 0.3 * 2/3 (inside)
        let rate = moved as f64 / steps as f64;
        assert!((0.14..0.21).contains(&rate), "rate {rate}");
    }
}
