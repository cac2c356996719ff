//! Deterministic centralised planners that replan from the team's history,
//! and the memo that makes evaluating them affordable.
//!
//! FHPE- and MILP-style planners decide the team's next moves from the
//! positions seen so far (a failed robot's position stays frozen, which is
//! all they learn of a failure). Such a decision is a pure function of the
//! position history, so [`Memoized`] caches it under a 128-bit hash of the
//! history: episodes that share a history (every episode until its first
//! failure; every episode of one alive set under pre-deployment failures)
//! plan once. The cache only stores what the planner would compute anyway,
//! so results do not depend on which thread filled it.

use super::{Controller, ControllerFactory};
use crate::graph::NodeId;
use crate::model::Scenario;
use crate::rng::mix;
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

/// A planner whose decision depends only on the team's position history.
pub trait HistoryPlanner: Send + Sync {
    /// The desired nodes of every robot at step `t = history.len()`, where
    /// `history[k]` holds every robot's node at time `k` (failed robots frozen).
    fn plan(&self, history: &[Vec<NodeId>]) -> Vec<NodeId>;
}

/// Decisions by (step, 128-bit history hash).
type DecisionCache = Mutex<HashMap<(u32, u64, u64), Arc<[NodeId]>>>;

/// A [`HistoryPlanner`] with a shared cache of its decisions.
pub struct Memoized<P> {
    planner: P,
    cache: DecisionCache,
    plans: AtomicU64,
    hits: AtomicU64,
}

impl<P: HistoryPlanner> Memoized<P> {
    /// Wraps a planner.
    pub fn new(planner: P) -> Self {
        Memoized {
            planner,
            cache: Mutex::new(HashMap::new()),
            plans: AtomicU64::new(0),
            hits: AtomicU64::new(0),
        }
    }
    /// How many decisions were planned (cache misses) and reused (hits).
    pub fn counts(&self) -> (u64, u64) {
        (
            self.plans.load(Ordering::Relaxed),
            self.hits.load(Ordering::Relaxed),
        )
    }
    /// The planner.
    pub fn planner(&self) -> &P {
        &self.planner
    }
}

struct MemoController<'a, P> {
    memo: &'a Memoized<P>,
    history: Vec<Vec<NodeId>>,
    h: (u64, u64),
}

fn absorb(h: (u64, u64), positions: &[NodeId]) -> (u64, u64) {
    let (mut a, mut b) = h;
    for &p in positions {
        a = mix(a ^ p as u64);
        b = mix(b.wrapping_add(0x632B_E59B_D9B4_E019) ^ (p as u64).rotate_left(17));
    }
    (mix(a ^ 0xFF), mix(b ^ 0xFE))
}

impl<P: HistoryPlanner> Controller for MemoController<'_, P> {
    fn step(&mut self, t: u32, positions: &[NodeId], next: &mut [NodeId]) {
        self.history.push(positions.to_vec());
        self.h = absorb(self.h, positions);
        let key = (t, self.h.0, self.h.1);
        let cached = self
            .memo
            .cache
            .lock()
            .expect("planner cache")
            .get(&key)
            .cloned();
        let decision = match cached {
            Some(d) => {
                self.memo.hits.fetch_add(1, Ordering::Relaxed);
                d
            }
            None => {
                let d: Arc<[NodeId]> = self.memo.planner.plan(&self.history).into();
                self.memo.plans.fetch_add(1, Ordering::Relaxed);
                self.memo
                    .cache
                    .lock()
                    .expect("planner cache")
                    .insert(key, d.clone());
                d
            }
        };
        next.copy_from_slice(&decision);
    }
}

impl<P: HistoryPlanner> ControllerFactory for Memoized<P> {
    fn start(&self, _rng: ChaCha8Rng) -> Box<dyn Controller + '_> {
        Box::new(MemoController {
            memo: self,
            history: Vec::new(),
            h: (0x243F_6A88_85A3_08D3, 0x1319_8A2E_0370_7344),
        })
    }
    fn is_deterministic(&self) -> bool {
        true
    }
}

/// The planners' belief: `P(target at v | not caught so far)`, assuming every
/// robot functions and searches its node.
pub mod belief {
    use super::*;
    use crate::model::Motion;

    /// Zeroes `occupied` and rescales to sum 1 (all zeros if nothing is left).
    pub fn condition(b: &mut [f64], occupied: &[NodeId]) {
        for &v in occupied {
            b[v] = 0.0;
        }
        let sum: f64 = b.iter().sum();
        if sum > 0.0 {
            b.iter_mut().for_each(|x| *x /= sum);
        }
    }

    /// One step of the target's motion model (a reactive target is
    /// modelled as a random walk, since the planner cannot know its rule's
    /// future inputs).
    pub fn predict(s: &Scenario, b: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; b.len()];
        let motion = if s.target.motion.is_reactive() {
            &Motion::RandomWalk
        } else {
            &s.target.motion
        };
        for (u, &m) in b.iter().enumerate() {
            if m > 0.0 {
                motion.for_each_successor(&s.graph, u, |v, p| out[v] += m * p);
            }
        }
        out
    }

    /// The belief after the history `history[0..]` (positions at `t = 0, 1, ...`).
    pub fn from_history(s: &Scenario, history: &[Vec<NodeId>]) -> Vec<f64> {
        let mut b = s.target.start.clone();
        for (t, pos) in history.iter().enumerate() {
            if t > 0 {
                b = predict(s, &b);
            }
            condition(&mut b, pos);
        }
        b
    }
}
