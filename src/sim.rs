//! One episode, step by step, exactly as semantics.md orders it.
//!
//! [`Simulator::episode`] is the reference: at `t = 0` the target(s) start,
//! pre-deployment failures strike and capture is checked; then for each
//! `t = 1..=t_max`:
//! 1. in-execution failures (independent per step, or the schedule);
//! 2. the target(s) move (the reactive rule looks at the functioning
//!    robots' positions at `t - 1`, after this step's failures);
//! 3. functioning robots move (failed ones stay frozen);
//! 4. capture: a functioning robot on the target's node (or, with
//!    `node_or_swap`, swapping with it along an edge), or a stationary sensor
//!    on it.
//!
//! The episode ends at `t_max`, when every target is caught, or when no robot
//! functions and no sensor is left. Randomness comes from three streams per
//! episode (target, failure, policy; see [`crate::rng`]), so an episode's
//! outcome depends only on `(seed, cell, episode index)`.
//!
//! The rules of steps 1, 2 and 4 are [`crate::model::World`]'s, which the
//! learners' training episodes use too; this loop only orders them.
//! Fixed paths and closed-loop controllers share this one loop through the
//! [`Mover`] trait; the loop is monomorphised for fixed paths, which is what
//! makes the Monte Carlo fast.

use crate::graph::{Graph, NodeId};
use crate::model::{CaptureRule, FailureSampler, Scenario, World};
use crate::policy::{Controller, Policy};
use crate::rng::{Purpose, StreamFactory};
use rand_chacha::ChaCha8Rng;

/// The outcome of one episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EpisodeOutcome {
    /// `T`: the step of the (last) capture, or `t_max` if some target was not caught.
    pub capture_time: u32,
    /// How many targets were caught by `t_max`.
    pub captured: u32,
    /// Robot-steps simulated (functioning robots moved), for throughput figures.
    pub robot_steps: u32,
}

/// A policy broke the rules of motion.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "robot {robot} at step {t}: the policy moved it from {from} to {to}, which are not adjacent"
)]
pub struct IllegalMove {
    /// The robot.
    pub robot: usize,
    /// The step.
    pub t: u32,
    /// Label of its node at `t - 1`.
    pub from: String,
    /// Label of the node it was sent to.
    pub to: String,
}

/// Moves the functioning robots one step.
pub trait Mover {
    /// Writes `next[i]` for every functioning robot `i` (bit `i` of `alive`);
    /// `prev` holds everyone's node at `t - 1`; `next` starts as a copy of it.
    fn advance(
        &mut self,
        t: u32,
        alive: u64,
        prev: &[NodeId],
        next: &mut [NodeId],
    ) -> Result<(), IllegalMove>;
}

/// Robots walking fixed paths (padded to `t_max + 1` nodes).
pub struct PathMover<'a>(pub &'a [Vec<NodeId>]);

impl Mover for PathMover<'_> {
    #[inline(always)]
    fn advance(
        &mut self,
        t: u32,
        alive: u64,
        _prev: &[NodeId],
        next: &mut [NodeId],
    ) -> Result<(), IllegalMove> {
        let mut m = alive;
        while m != 0 {
            let i = m.trailing_zeros() as usize;
            m &= m - 1;
            next[i] = self.0[i][t as usize];
        }
        Ok(())
    }
}

/// A closed-loop controller, with its moves checked against the graph.
pub struct ControllerMover<'a> {
    controller: Box<dyn Controller + 'a>,
    graph: &'a Graph,
    buf: Vec<NodeId>,
}

impl<'a> ControllerMover<'a> {
    /// Wraps a controller for a team of `n` robots.
    pub fn new(controller: Box<dyn Controller + 'a>, graph: &'a Graph, n: usize) -> Self {
        ControllerMover {
            controller,
            graph,
            buf: vec![0; n],
        }
    }
}

impl Mover for ControllerMover<'_> {
    fn advance(
        &mut self,
        t: u32,
        alive: u64,
        prev: &[NodeId],
        next: &mut [NodeId],
    ) -> Result<(), IllegalMove> {
        self.buf.copy_from_slice(prev);
        self.controller.step(t, prev, &mut self.buf);
        for i in 0..prev.len() {
            if alive >> i & 1 == 1 {
                let to = self.buf[i];
                if to >= self.graph.num_nodes() || !self.graph.is_move(prev[i], to) {
                    return Err(IllegalMove {
                        robot: i,
                        t,
                        from: self.graph.label(prev[i]).to_string(),
                        to: if to < self.graph.num_nodes() {
                            self.graph.label(to).to_string()
                        } else {
                            format!("#{to}")
                        },
                    });
                }
                next[i] = to;
            }
        }
        Ok(())
    }
}

/// Reusable per-thread buffers of the episode loop: the world's state.
pub type Scratch = World;

/// Runs episodes of one scenario.
pub struct Simulator<'a> {
    s: &'a Scenario,
    failures: FailureSampler,
    swap: bool,
    target: StreamFactory,
    failure: StreamFactory,
    policy: StreamFactory,
}

impl<'a> Simulator<'a> {
    /// A simulator for `scenario` whose streams derive from `(seed, cell)`.
    pub fn new(s: &'a Scenario, seed: u64, cell: u64) -> Self {
        Simulator {
            s,
            failures: FailureSampler::new(&s.failure),
            swap: s.capture == CaptureRule::NodeOrSwap,
            target: StreamFactory::new(seed, cell, Purpose::Target),
            failure: StreamFactory::new(seed, cell, Purpose::Failure),
            policy: StreamFactory::new(seed, cell, Purpose::Policy),
        }
    }

    /// Episode `ep` of `policy`.
    pub fn run(
        &self,
        policy: &Policy,
        ep: u64,
        scratch: &mut Scratch,
    ) -> Result<EpisodeOutcome, IllegalMove> {
        match policy {
            Policy::FixedPaths(paths) => self.episode(ep, &mut PathMover(paths), scratch),
            Policy::Controller(f) => {
                let c = f.start(self.policy_stream(ep));
                let mut m = ControllerMover::new(c, &self.s.graph, self.s.num_robots());
                self.episode(ep, &mut m, scratch)
            }
        }
    }

    /// The policy stream of episode `ep`.
    pub fn policy_stream(&self, ep: u64) -> ChaCha8Rng {
        self.policy.get(ep)
    }

    /// One episode with the given mover.
    pub fn episode<M: Mover>(
        &self,
        ep: u64,
        mover: &mut M,
        w: &mut World,
    ) -> Result<EpisodeOutcome, IllegalMove> {
        let s = self.s;
        let k = s.target.count;
        let mut trng = self.target.get(ep);
        let mut frng = self.failure.get(ep);

        w.start(s, &mut trng);
        w.deploy(&self.failures, &mut frng);
        let mut robot_steps = 0u32;
        // t = 0: only the node rule can apply
        w.capture(0, false);
        if w.targets.is_empty() {
            return Ok(EpisodeOutcome {
                capture_time: 0,
                captured: k as u32,
                robot_steps,
            });
        }
        for t in 1..=s.t_max {
            if w.nothing_searches() {
                break;
            }
            // 1. in-execution failures
            w.strike(t, &self.failures, &mut frng);
            // 2. the target(s) move
            w.move_targets(s, &mut trng);
            // 3. functioning robots move
            w.begin_moves();
            mover.advance(t, w.alive, &w.prev, &mut w.pos)?;
            robot_steps += w.alive.count_ones();
            // 4. capture
            w.capture(t, self.swap);
            if w.targets.is_empty() {
                return Ok(EpisodeOutcome {
                    capture_time: t,
                    captured: k as u32,
                    robot_steps,
                });
            }
        }
        Ok(EpisodeOutcome {
            capture_time: s.t_max,
            captured: (k - w.targets.len()) as u32,
            robot_steps,
        })
    }
}
