//! One episode's world state and the rules that advance it: the start at
//! `t = 0`, and steps 1 (failures), 2 (the target moves) and 4 (capture) of
//! semantics.md.
//!
//! The simulator ([`crate::sim`]) and the learners' training episodes
//! (`algo::learners::episode`) both run their episodes through this one
//! implementation, so the world's rules exist once; only step 3, the
//! robots' moves, belongs to the caller. Every rule draws from the stream it
//! is handed, so the simulator can keep separate target and failure streams
//! while a learner uses one stream for its whole episode.

use super::{FailureSampler, Scenario};
use crate::graph::NodeId;
use rand_core::Rng;

/// The state of one episode, with the scratch its rules need (reused across
/// episodes: no allocation once warm).
#[derive(Debug, Default, Clone)]
pub struct World {
    /// The uncaught targets' nodes.
    pub targets: Vec<NodeId>,
    /// Their nodes before this step's move (parallel to `targets`; read by
    /// the swap rule).
    pub prev_targets: Vec<NodeId>,
    /// Nodes of failed robots that still detect (`stationary_sensor`).
    pub sensors: Vec<NodeId>,
    /// Every robot's node (a failed robot's stays where it failed).
    pub pos: Vec<NodeId>,
    /// Every robot's node at `t - 1` (set by [`World::begin_moves`]).
    pub prev: Vec<NodeId>,
    /// The functioning robots (bit `i` = robot `i`).
    pub alive: u64,
    cursor: usize,
    robots: Vec<NodeId>,
    choices: Vec<NodeId>,
}

impl World {
    /// `t = 0`, first half: the targets draw their start nodes (one draw each
    /// from `rng`) and the robots stand on their start nodes.
    #[inline]
    pub fn start<R: Rng + ?Sized>(&mut self, s: &Scenario, rng: &mut R) {
        self.start_from(s, rng, false);
    }

    /// [`World::start`] for a learner's training episode: the targets draw
    /// from the training start distribution
    /// ([`super::TargetModel::training_start`]), which is the evaluation's
    /// unless the experiment sets `target.training_start`.
    #[inline]
    pub fn start_training<R: Rng + ?Sized>(&mut self, s: &Scenario, rng: &mut R) {
        self.start_from(s, rng, true);
    }

    #[inline]
    fn start_from<R: Rng + ?Sized>(&mut self, s: &Scenario, rng: &mut R, training: bool) {
        self.targets.clear();
        for _ in 0..s.target.count {
            self.targets.push(if training {
                s.target.sample_training_start(rng)
            } else {
                s.target.sample_start(rng)
            });
        }
        self.prev_targets.clear();
        self.pos.clear();
        self.pos.extend_from_slice(&s.starts);
        self.prev.clear();
        self.prev.extend_from_slice(&s.starts);
        self.sensors.clear();
        self.cursor = 0;
    }

    /// `t = 0`, second half: pre-deployment failures (one draw per robot from `rng`).
    #[inline]
    pub fn deploy<R: Rng + ?Sized>(&mut self, failures: &FailureSampler, rng: &mut R) {
        self.alive = failures.deploy(rng, &self.pos, &mut self.sensors);
    }

    /// Step 1 of time `t`: in-execution failures (independent, or the schedule).
    #[inline]
    pub fn strike<R: Rng + ?Sized>(&mut self, t: u32, failures: &FailureSampler, rng: &mut R) {
        self.alive = failures.strike(
            t,
            rng,
            &mut self.cursor,
            self.alive,
            &self.pos,
            &mut self.sensors,
        );
    }

    /// Step 2: every target moves by [`super::TargetModel::step`]; the
    /// reactive rule flees the functioning robots at their nodes `p_{t-1}`.
    #[inline(always)]
    pub fn move_targets<R: Rng + ?Sized>(&mut self, s: &Scenario, rng: &mut R) {
        self.prev_targets.clear();
        self.prev_targets.extend_from_slice(&self.targets);
        self.robots.clear();
        if s.target.motion.is_reactive() {
            let mut m = self.alive;
            while m != 0 {
                let i = m.trailing_zeros() as usize;
                m &= m - 1;
                self.robots.push(self.pos[i]);
            }
        }
        s.target.step(
            &s.graph,
            &mut self.targets,
            &self.robots,
            &mut self.choices,
            rng,
        );
    }

    /// Before step 3: remembers every robot's node at `t - 1` in `prev`;
    /// the caller then writes the functioning robots' moves into `pos`.
    #[inline(always)]
    pub fn begin_moves(&mut self) {
        self.prev.copy_from_slice(&self.pos);
    }

    /// Step 4 (and the check at `t = 0` with `swap = false`): removes every
    /// target caught by a functioning robot on its node, by a swap along an
    /// edge when `swap`, or by a sensor; returns how many were caught.
    #[inline(always)]
    pub fn capture(&mut self, t: u32, swap: bool) -> usize {
        let before = self.targets.len();
        let mut j = self.targets.len();
        while j > 0 {
            j -= 1;
            let e = self.targets[j];
            let mut caught = self.sensors.contains(&e);
            let mut m = self.alive;
            while !caught && m != 0 {
                let i = m.trailing_zeros() as usize;
                m &= m - 1;
                caught = self.pos[i] == e
                    || (swap && t > 0 && self.prev[i] == e && self.pos[i] == self.prev_targets[j]);
            }
            if caught {
                self.targets.swap_remove(j);
                if swap {
                    self.prev_targets.swap_remove(j);
                }
            }
        }
        before - self.targets.len()
    }

    /// True if some robot functions.
    #[inline(always)]
    pub fn anyone_functions(&self) -> bool {
        self.alive != 0
    }

    /// True if nothing can catch a target any more (no robot functions, no sensor).
    #[inline(always)]
    pub fn nothing_searches(&self) -> bool {
        self.alive == 0 && self.sensors.is_empty()
    }
}
