//! The one training-episode collector every learner samples through.
//!
//! [`EpisodeCollector::collect`] runs one episode by the world's rules
//! ([`crate::model::World`]: the start, failures, the target's move,
//! capture, exactly as the simulator runs them) and asks an [`Actor`] only
//! for each functioning robot's move. It records what every learner needs
//! in a [`Trajectory`] (each robot's positions, the team reward and the end
//! of each transition); an actor keeps whatever else it needs (Q values,
//! action probabilities) through its hooks.
//!
//! Training episodes start the target(s) from the scenario's *training*
//! start distribution ([`World::start_training`]: YAML
//! `target.training_start`, the evaluation's `target.start` when absent),
//! so every learner trains on what the experiment says without code of its
//! own; evaluation always uses `target.start`.
//!
//! The whole episode draws from one stream, in this order: the targets'
//! start nodes, pre-deployment failures, then per step the failures, the
//! targets' move and each functioning robot's move (robot order), so a
//! learner's training is a function of its seed alone.
//!
//! Rewards (semantics.md): `step_reward` for a step without capture,
//! `capture_reward` per target caught. A transition is terminal when the
//! last target is caught or at `t_max`. The episode also ends, without a
//! terminal transition, when every robot has failed; a capture at `t = 0`
//! leaves nothing to learn (no transition).

use crate::graph::NodeId;
use crate::model::{CaptureRule, FailureModel, FailureSampler, Scenario, World};
use rand_chacha::ChaCha8Rng;

/// The team rewards of a transition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rewards {
    /// A step without capture (semantics.md: -1).
    pub step: f64,
    /// Each target caught (paper `r_cap = 100`).
    pub capture: f64,
}

/// What an episode was, for any learner's update.
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    /// `pos[i][k]`: robot `i`'s node at time `k` (`k = 0..=len[i]`).
    pub pos: Vec<Vec<NodeId>>,
    /// `len[i]`: the transitions robot `i` takes part in (a prefix: a robot
    /// takes part until it fails).
    pub len: Vec<usize>,
    /// The team reward of each transition.
    pub rewards: Vec<f64>,
    /// True if transition `k` ends the episode (capture or `t_max`).
    pub terminal: Vec<bool>,
    /// True if transition `k` caught a target.
    pub captured: Vec<bool>,
}

impl Trajectory {
    fn clear(&mut self, robots: usize) {
        self.pos.resize(robots, Vec::new());
        self.pos.iter_mut().for_each(Vec::clear);
        self.len.clear();
        self.len.resize(robots, 0);
        self.rewards.clear();
        self.terminal.clear();
        self.captured.clear();
    }
    /// Number of transitions `H` (steps with a functioning team).
    pub fn steps(&self) -> usize {
        self.rewards.len()
    }
    /// Robot `i`'s action in transition `k`: the node it moved to.
    pub fn dest(&self, i: usize, k: usize) -> NodeId {
        self.pos[i][k + 1]
    }
    /// Robot-steps of the episode (team members times transitions).
    pub fn robot_steps(&self) -> usize {
        self.len.iter().sum()
    }
    /// The undiscounted team return.
    pub fn ret(&self) -> f64 {
        self.rewards.iter().sum()
    }
}

/// A learner's side of an episode: it chooses moves and keeps what its
/// update needs. Hooks other than [`Actor::act`] default to nothing.
pub trait Actor {
    /// `t = 0`: the robots stand on `starts`; the episode goes on.
    fn begin(&mut self, _starts: &[NodeId]) {}
    /// Robot `i`, functioning, chooses its next node from `from` (itself or
    /// a neighbour); `rng` is the episode's stream. The collector records
    /// the move as robot `i`'s transition `len[i]`.
    fn act(&mut self, i: usize, from: NodeId, rng: &mut ChaCha8Rng) -> NodeId;
    /// Every functioning robot (bit `i` of `alive`) has moved to `pos[i]`.
    fn moved(&mut self, _alive: u64, _pos: &[NodeId]) {}
    /// The step's transition ended with `reward`; `terminal` if the episode ends.
    fn transition(&mut self, _reward: f64, _terminal: bool) {}
    /// Every robot failed at the start of a step: the last transition
    /// bootstraps from an empty team.
    fn team_lost(&mut self) {}
}

/// Samples training episodes of one scenario (reusing its buffers).
pub struct EpisodeCollector {
    world: World,
    failures: FailureSampler,
    swap: bool,
    /// The last episode.
    pub traj: Trajectory,
}

impl EpisodeCollector {
    /// A collector for `s` whose robots fail by `failure` (the scenario's
    /// own model, or [`FailureModel::none`] to train without failures).
    pub fn new(s: &Scenario, failure: &FailureModel) -> Self {
        EpisodeCollector {
            world: World::default(),
            failures: FailureSampler::new(failure),
            swap: s.capture == CaptureRule::NodeOrSwap,
            traj: Trajectory::default(),
        }
    }

    /// Samples one episode of `s` into [`EpisodeCollector::traj`], asking `actor` for moves.
    pub fn collect<A: Actor>(
        &mut self,
        s: &Scenario,
        rewards: Rewards,
        rng: &mut ChaCha8Rng,
        actor: &mut A,
    ) {
        let nr = s.num_robots();
        let (w, traj) = (&mut self.world, &mut self.traj);
        traj.clear(nr);
        w.start_training(s, rng);
        w.deploy(&self.failures, rng);
        // t = 0 capture (node rule only): nothing to learn from
        w.capture(0, false);
        if w.targets.is_empty() {
            return;
        }
        for (i, &p0) in w.pos.iter().enumerate() {
            traj.pos[i].push(p0);
        }
        actor.begin(&w.pos);
        for t in 1..=s.t_max {
            if !w.anyone_functions() {
                break;
            }
            // 1. failures
            w.strike(t, &self.failures, rng);
            if !w.anyone_functions() {
                actor.team_lost();
                break;
            }
            // 2. the target(s) move
            w.move_targets(s, rng);
            // 3. the functioning robots move, each on its own history
            w.begin_moves();
            let alive = w.alive;
            for i in 0..nr {
                if alive >> i & 1 == 1 {
                    let dest = actor.act(i, w.pos[i], rng);
                    w.pos[i] = dest;
                    traj.len[i] += 1;
                }
            }
            for i in 0..nr {
                if alive >> i & 1 == 1 {
                    traj.pos[i].push(w.pos[i]);
                }
            }
            actor.moved(alive, &w.pos);
            // 4. capture
            let caught = w.capture(t, self.swap);
            let r = if caught > 0 {
                rewards.capture * caught as f64
            } else {
                rewards.step
            };
            let terminal = w.targets.is_empty() || t == s.t_max;
            traj.rewards.push(r);
            traj.terminal.push(terminal);
            traj.captured.push(caught > 0);
            actor.transition(r, terminal);
            if terminal {
                break;
            }
        }
    }
}
