//! Step-wise episodes for environments: the engine's world, advanced one
//! step at a time by moves that come from outside (a PettingZoo environment,
//! a batched vector environment, a learner written elsewhere).
//!
//! [`Stepper`] runs exactly the episode of [`crate::sim::Simulator::episode`]:
//! the same per-episode streams (`Purpose::Target` and `Purpose::Failure`
//! of [`crate::rng`], stream number = episode index), drawn in the same
//! order (the targets' start nodes, pre-deployment failures, then per step
//! the failures and the targets' move) through the same [`World`] rules; only
//! step 3, the functioning robots' moves, comes from the caller. So a
//! fixed-path policy stepped through it gives the simulator's outcome,
//! episode by episode (the tests below check it).
//!
//! - Actions ([`ActionTable`]): `max_degree + 1` per robot; action `k <
//!   deg(v)` moves to the `k`-th neighbour of `v` (edge order, the graph's
//!   closed-neighbourhood order), the last action, [`ActionTable::stay`],
//!   stays; every other action is masked out and also stays.
//! - Rewards (semantics.md): `capture_reward` per target caught in a step,
//!   else `step_reward` (the learners' [`Rewards`]).
//! - An episode ends ([`End`]) when every target is caught, at `t_max`, or
//!   when no robot functions and no stationary sensor is left. Failed robots
//!   that are sensors keep the episode going with nobody to move.
//! - [`History`]: each robot's discounted-history encoding of its own path
//!   (the learners' network input, `s_k = onehot(p_k) + beta s_{k-1}`).
//! - [`Batch`]: many episodes at once with automatic reset, for training
//!   loops that need millions of steps (slot `i` runs episodes `i`, `i + E`,
//!   `i + 2E`, ... of `E` slots, so its episodes are the simulator's).
//!
//! The module sits beside the runner: it uses the engine's types and the
//! learners' [`Rewards`], and nothing in the engine imports it. The Python
//! package (python/, docs/python.md) runs its environments on it.

use crate::algo::learners::episode::Rewards;
use crate::graph::{Graph, NodeId};
use crate::model::{CaptureRule, FailureSampler, Scenario, World};
use crate::rng::{Purpose, StreamFactory};
use crate::sim::{EpisodeOutcome, IllegalMove};
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;
use std::fmt::Write as _;
use std::sync::Arc;

/// The discrete actions of a graph: per node, where each action leads and
/// whether it is legal (a mask).
#[derive(Debug, Clone)]
pub struct ActionTable {
    width: usize,
    dest: Vec<u32>,
    mask: Vec<u8>,
}

impl ActionTable {
    /// The table of `g`: `max_degree + 1` actions per node.
    pub fn new(g: &Graph) -> Self {
        let width = g.max_degree() + 1;
        let n = g.num_nodes();
        let mut dest = vec![0u32; n * width];
        let mut mask = vec![0u8; n * width];
        for v in 0..n {
            let (row, legal) = (
                &mut dest[v * width..(v + 1) * width],
                &mut mask[v * width..(v + 1) * width],
            );
            row.fill(v as u32);
            for (k, &u) in g.neighbours(v).iter().enumerate() {
                row[k] = u;
                legal[k] = 1;
            }
            legal[width - 1] = 1;
        }
        ActionTable { width, dest, mask }
    }
    /// Actions per robot (`max_degree + 1`).
    pub fn num_actions(&self) -> usize {
        self.width
    }
    /// The action that stays (the last one).
    pub fn stay(&self) -> usize {
        self.width - 1
    }
    /// Where action `a` (`< num_actions`) leads from `v` (a masked-out action stays).
    #[inline(always)]
    pub fn dest(&self, v: NodeId, a: usize) -> NodeId {
        self.dest[v * self.width + a] as NodeId
    }
    /// The legal actions at `v` (1 legal, 0 masked out).
    #[inline(always)]
    pub fn mask(&self, v: NodeId) -> &[u8] {
        &self.mask[v * self.width..(v + 1) * self.width]
    }
    /// The mask of a robot at `v` into `out`: the legal actions if it
    /// functions, else only staying.
    #[inline]
    pub fn write_mask(&self, v: NodeId, functioning: bool, out: &mut [i8]) {
        if functioning {
            for (m, &x) in out.iter_mut().zip(self.mask(v)) {
                *m = x as i8;
            }
        } else {
            out.fill(0);
            out[self.width - 1] = 1;
        }
    }
    /// The action that moves from `from` to `to`, if they are equal or adjacent.
    pub fn action(&self, from: NodeId, to: NodeId) -> Option<usize> {
        if from == to {
            return Some(self.stay());
        }
        (0..self.width - 1).find(|&a| self.mask(from)[a] == 1 && self.dest(from, a) == to)
    }
    /// Every node's destinations, row by row (`n x num_actions`).
    pub fn destinations(&self) -> &[u32] {
        &self.dest
    }
    /// Every node's mask, row by row (`n x num_actions`).
    pub fn masks(&self) -> &[u8] {
        &self.mask
    }
}

/// Why an episode ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum End {
    /// Every target was caught.
    Captured,
    /// `t_max` was reached with a target uncaught.
    Horizon,
    /// No robot functions and no sensor is left: nothing can catch a target.
    TeamLost,
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// The team reward.
    pub reward: f64,
    /// Targets caught in this step.
    pub caught: u32,
    /// Robots that failed in this step (bit `i` = robot `i`).
    pub failed: u64,
    /// Robots that moved (functioned after this step's failures).
    pub moved: u64,
    /// Set if the episode ended in this step.
    pub end: Option<End>,
}

/// Input a step cannot take.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum StepError {
    /// The episode has already ended.
    #[error("the episode has ended; reset it before stepping again")]
    Over,
    /// Not one entry per robot.
    #[error("{given} actions for {robots} robots: give one per robot")]
    WrongLength {
        /// Entries given.
        given: usize,
        /// Robots.
        robots: usize,
    },
    /// An action index outside `0..num_actions`.
    #[error("{what}action {action} is out of range: actions are 0..={last} (the last one stays)")]
    OutOfRange {
        /// Where it was (`"env 3, robot 1: "`), for batches.
        what: String,
        /// The action given.
        action: i64,
        /// The largest action.
        last: usize,
    },
    /// A node move that does not follow an edge.
    #[error(transparent)]
    Illegal(#[from] IllegalMove),
}

/// One episode's state: the world, its two random streams, the time.
#[derive(Debug, Clone)]
pub struct Episode {
    world: World,
    trng: ChaCha8Rng,
    frng: ChaCha8Rng,
    index: u64,
    t: u32,
    end: Option<End>,
    robot_steps: u32,
}

impl Episode {
    /// Every robot's node (a failed robot's stays where it failed).
    pub fn positions(&self) -> &[NodeId] {
        &self.world.pos
    }
    /// The functioning robots (bit `i` = robot `i`).
    pub fn alive(&self) -> u64 {
        self.world.alive
    }
    /// The uncaught targets' nodes.
    pub fn targets(&self) -> &[NodeId] {
        &self.world.targets
    }
    /// Nodes of failed robots that still detect (`stationary_sensor`).
    pub fn sensors(&self) -> &[NodeId] {
        &self.world.sensors
    }
    /// The episode's index (its streams' number).
    pub fn index(&self) -> u64 {
        self.index
    }
    /// Steps taken (`t`; 0 after reset).
    pub fn t(&self) -> u32 {
        self.t
    }
    /// Why it ended, once it has.
    pub fn end(&self) -> Option<End> {
        self.end
    }
    /// True once it has ended.
    pub fn is_over(&self) -> bool {
        self.end.is_some()
    }
}

/// Advances episodes of one scenario: the simulator's episode, step by step.
#[derive(Debug, Clone)]
pub struct Stepper {
    s: Arc<Scenario>,
    failures: FailureSampler,
    swap: bool,
    target: StreamFactory,
    failure: StreamFactory,
    actions: ActionTable,
    rewards: Rewards,
}

impl Stepper {
    /// A stepper for `s` whose streams derive from `(seed, cell)`, as
    /// [`crate::sim::Simulator::new`]'s do.
    pub fn new(s: Arc<Scenario>, seed: u64, cell: u64, rewards: Rewards) -> Self {
        Stepper {
            failures: FailureSampler::new(&s.failure),
            swap: s.capture == CaptureRule::NodeOrSwap,
            target: StreamFactory::new(seed, cell, Purpose::Target),
            failure: StreamFactory::new(seed, cell, Purpose::Failure),
            actions: ActionTable::new(&s.graph),
            rewards,
            s,
        }
    }
    /// Streams from another seed (same cell) for later resets.
    pub fn reseed(&mut self, seed: u64, cell: u64) {
        self.target = StreamFactory::new(seed, cell, Purpose::Target);
        self.failure = StreamFactory::new(seed, cell, Purpose::Failure);
    }
    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.s
    }
    /// The action table of its graph.
    pub fn actions(&self) -> &ActionTable {
        &self.actions
    }
    /// The rewards.
    pub fn rewards(&self) -> Rewards {
        self.rewards
    }

    /// Episode `ep`, reset.
    pub fn episode(&self, ep: u64) -> Episode {
        let mut e = Episode {
            world: World::default(),
            trng: ChaCha8Rng::from_seed([0; 32]),
            frng: ChaCha8Rng::from_seed([0; 32]),
            index: ep,
            t: 0,
            end: None,
            robot_steps: 0,
        };
        self.reset(&mut e, ep);
        e
    }

    /// `t = 0` of episode `ep` in `e` (reusing its buffers): the targets
    /// start, pre-deployment failures strike, capture is checked. The episode
    /// may be over at once (a target starting on a robot, or nobody to search).
    pub fn reset(&self, e: &mut Episode, ep: u64) {
        let s = &*self.s;
        e.trng = self.target.get(ep);
        e.frng = self.failure.get(ep);
        e.index = ep;
        e.t = 0;
        e.robot_steps = 0;
        let w = &mut e.world;
        w.start(s, &mut e.trng);
        w.deploy(&self.failures, &mut e.frng);
        w.capture(0, false);
        e.end = if w.targets.is_empty() {
            Some(End::Captured)
        } else if s.t_max == 0 {
            Some(End::Horizon)
        } else if w.nothing_searches() {
            Some(End::TeamLost)
        } else {
            None
        };
    }

    /// One step of `e`: failures, the targets' move, each functioning robot
    /// `i` moves to `dest(i, its node)` (which must be legal: nothing is
    /// checked here), capture.
    #[inline]
    pub fn step_with(
        &self,
        e: &mut Episode,
        mut dest: impl FnMut(usize, NodeId) -> NodeId,
    ) -> Result<Step, StepError> {
        if e.end.is_some() {
            return Err(StepError::Over);
        }
        let s = &*self.s;
        let w = &mut e.world;
        e.t += 1;
        let t = e.t;
        let before = w.alive;
        // 1. in-execution failures, 2. the targets move
        w.strike(t, &self.failures, &mut e.frng);
        w.move_targets(s, &mut e.trng);
        // 3. the functioning robots move
        w.begin_moves();
        let mut m = w.alive;
        while m != 0 {
            let i = m.trailing_zeros() as usize;
            m &= m - 1;
            w.pos[i] = dest(i, w.prev[i]);
        }
        e.robot_steps += w.alive.count_ones();
        // 4. capture
        let caught = w.capture(t, self.swap) as u32;
        let end = if w.targets.is_empty() {
            Some(End::Captured)
        } else if t >= s.t_max {
            Some(End::Horizon)
        } else if w.nothing_searches() {
            Some(End::TeamLost)
        } else {
            None
        };
        e.end = end;
        Ok(Step {
            reward: if caught > 0 {
                self.rewards.capture * caught as f64
            } else {
                self.rewards.step
            },
            caught,
            failed: before & !w.alive,
            moved: w.alive,
            end,
        })
    }

    /// One step with action indices, one per robot (those of failed robots
    /// are ignored but must be in range too); nothing changes if one is out of range.
    pub fn step_actions(&self, e: &mut Episode, actions: &[i64]) -> Result<Step, StepError> {
        let nr = self.s.num_robots();
        if actions.len() != nr {
            return Err(StepError::WrongLength {
                given: actions.len(),
                robots: nr,
            });
        }
        check_actions(actions, self.actions.num_actions(), |_| String::new())?;
        let table = &self.actions;
        self.step_with(e, |i, from| table.dest(from, actions[i] as usize))
    }

    /// One step with each robot's next node (itself or a neighbour; only
    /// functioning robots' entries apply, and those are checked first).
    pub fn step_nodes(&self, e: &mut Episode, next: &[NodeId]) -> Result<Step, StepError> {
        let nr = self.s.num_robots();
        if next.len() != nr {
            return Err(StepError::WrongLength {
                given: next.len(),
                robots: nr,
            });
        }
        let g = &self.s.graph;
        let mut m = e.world.alive;
        while m != 0 {
            let i = m.trailing_zeros() as usize;
            m &= m - 1;
            let (from, to) = (e.world.pos[i], next[i]);
            if to >= g.num_nodes() || !g.is_move(from, to) {
                return Err(IllegalMove {
                    robot: i,
                    t: e.t + 1,
                    from: g.label(from).to_string(),
                    to: if to < g.num_nodes() {
                        g.label(to).to_string()
                    } else {
                        format!("#{to}")
                    },
                }
                .into());
            }
        }
        self.step_with(e, |i, _| next[i])
    }

    /// Steps an episode in which no robot functions to its end (stationary
    /// sensors may still catch a target); returns the rewards collected.
    pub fn run_out(&self, e: &mut Episode) -> f64 {
        let mut total = 0.0;
        while e.end.is_none() && e.world.alive == 0 {
            match self.step_with(e, |_, from| from) {
                Ok(st) => total += st.reward,
                Err(_) => break,
            }
        }
        total
    }

    /// The outcome of an ended episode, as [`crate::sim::Simulator::run`] reports it.
    pub fn outcome(&self, e: &Episode) -> Option<EpisodeOutcome> {
        let end = e.end?;
        let k = self.s.target.count;
        Some(EpisodeOutcome {
            capture_time: if end == End::Captured {
                e.t
            } else {
                self.s.t_max
            },
            captured: (k - e.world.targets.len()) as u32,
            robot_steps: e.robot_steps,
        })
    }

    /// Length of [`Stepper::write_state`]'s vector: `N n + 2 n + 1`.
    pub fn state_len(&self) -> usize {
        let n = self.s.num_nodes();
        self.s.num_robots() * n + 2 * n + 1
    }

    /// The full state as numbers: per robot a one-hot of its node if it
    /// functions (zeros once failed), then the number of uncaught targets
    /// on each node, the number of sensors on each node, and `t / t_max`.
    pub fn write_state(&self, e: &Episode, out: &mut [f32]) {
        let n = self.s.num_nodes();
        let nr = self.s.num_robots();
        out.fill(0.0);
        for i in 0..nr {
            if e.world.alive >> i & 1 == 1 {
                out[i * n + e.world.pos[i]] = 1.0;
            }
        }
        for &v in &e.world.targets {
            out[nr * n + v] += 1.0;
        }
        for &v in &e.world.sensors {
            out[nr * n + n + v] += 1.0;
        }
        out[nr * n + 2 * n] = e.t as f32 / self.s.t_max.max(1) as f32;
    }

    /// A text picture of the episode: the time, every robot, the targets.
    pub fn render(&self, e: &Episode) -> String {
        let s = &*self.s;
        let g = &*s.graph;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "t = {}/{}  graph {}  targets caught {}/{}{}",
            e.t,
            s.t_max,
            g.name(),
            s.target.count - e.world.targets.len(),
            s.target.count,
            match e.end {
                None => "",
                Some(End::Captured) => "  (over: all caught)",
                Some(End::Horizon) => "  (over: horizon)",
                Some(End::TeamLost) => "  (over: team lost)",
            }
        );
        for (i, &p) in e.world.pos.iter().enumerate() {
            let status = if e.world.alive >> i & 1 == 1 {
                "searching"
            } else if s.failure.sensors() {
                "failed (sensor)"
            } else {
                "failed"
            };
            let _ = writeln!(out, "  robot_{i:<3} at {:<6} {status}", g.label(p).as_str());
        }
        let targets: Vec<&str> = e
            .world
            .targets
            .iter()
            .map(|&v| g.label(v).as_str())
            .collect();
        let _ = writeln!(out, "  target(s) at {}", targets.join(", "));
        out
    }
}

/// Checks that every action lies in `0..num_actions`; `what(k)` names entry `k`.
fn check_actions(
    actions: &[i64],
    num_actions: usize,
    what: impl Fn(usize) -> String,
) -> Result<(), StepError> {
    match actions
        .iter()
        .position(|&a| a < 0 || a as u64 >= num_actions as u64)
    {
        None => Ok(()),
        Some(k) => Err(StepError::OutOfRange {
            what: what(k),
            action: actions[k],
            last: num_actions - 1,
        }),
    }
}

/// Each robot's discounted-history encoding of its own path (paper, and
/// [`crate::algo::learners::encoder`]): `s_0 = onehot(p_0)`, and each step a
/// functioning robot takes, `s_k = onehot(p_k) + beta s_{k-1}`.
#[derive(Debug, Clone)]
pub struct History {
    n: usize,
    beta: f64,
    values: Vec<f64>,
}

impl History {
    /// Histories of `robots` robots on `n` nodes with discount `beta`.
    pub fn new(robots: usize, n: usize, beta: f64) -> Self {
        History {
            n,
            beta,
            values: vec![0.0; robots * n],
        }
    }
    /// The largest value an entry can reach within `t_max` steps.
    pub fn bound(beta: f64, t_max: u32) -> f64 {
        if beta < 1.0 {
            1.0 / (1.0 - beta)
        } else {
            t_max as f64 + 1.0
        }
    }
    /// `t = 0`: each robot at its node.
    pub fn start(&mut self, positions: &[NodeId]) {
        self.values.fill(0.0);
        for (i, &p) in positions.iter().enumerate() {
            self.values[i * self.n + p] = 1.0;
        }
    }
    /// The robots of `moved` stepped to `positions`.
    pub fn advance(&mut self, moved: u64, positions: &[NodeId]) {
        let mut m = moved;
        while m != 0 {
            let i = m.trailing_zeros() as usize;
            m &= m - 1;
            let h = &mut self.values[i * self.n..(i + 1) * self.n];
            h.iter_mut().for_each(|x| *x *= self.beta);
            h[positions[i]] += 1.0;
        }
    }
    /// Robot `i`'s encoding.
    pub fn robot(&self, i: usize) -> &[f64] {
        &self.values[i * self.n..(i + 1) * self.n]
    }
    /// Robot `i`'s observation `[onehot(p) ; s]` (length `2n`) into `out`.
    pub fn write_observation(&self, i: usize, p: NodeId, out: &mut [f32]) {
        let (node, hist) = out.split_at_mut(self.n);
        node.fill(0.0);
        node[p] = 1.0;
        for (o, &h) in hist.iter_mut().zip(self.robot(i)) {
            *o = h as f32;
        }
    }
}

/// What [`Batch`] shows and reports: one entry per slot (and per robot,
/// and per action), flat and row-major. [`Batch::observe`] writes the first
/// five fields, [`Batch::step`] all of them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BatchOutput {
    /// `[slot][robot]`: node index.
    pub positions: Vec<i64>,
    /// `[slot][robot][action]`: 1 if legal (a failed robot may only stay).
    pub masks: Vec<i8>,
    /// `[slot][robot]`: functioning.
    pub alive: Vec<bool>,
    /// `[slot]`: steps taken in the current episode.
    pub t: Vec<i64>,
    /// `[slot]`: the current episode's index.
    pub episode: Vec<i64>,
    /// `[slot]`: the team reward of the step (0 for an episode that was over at `t = 0`).
    pub rewards: Vec<f64>,
    /// `[slot]`: the episode ended by capture or by losing the team.
    pub terminated: Vec<bool>,
    /// `[slot]`: the episode ended at the horizon.
    pub truncated: Vec<bool>,
    /// `[slot]`: `T` of the episode that ended (-1 if none did).
    pub capture_time: Vec<i64>,
    /// `[slot]`: targets caught in the episode that ended (-1 if none did).
    pub captured: Vec<i64>,
}

impl BatchOutput {
    /// Buffers for `slots` slots of `robots` robots with `actions` actions each.
    pub fn new(slots: usize, robots: usize, actions: usize) -> Self {
        BatchOutput {
            positions: vec![0; slots * robots],
            masks: vec![0; slots * robots * actions],
            alive: vec![false; slots * robots],
            t: vec![0; slots],
            episode: vec![0; slots],
            rewards: vec![0.0; slots],
            terminated: vec![false; slots],
            truncated: vec![false; slots],
            capture_time: vec![-1; slots],
            captured: vec![-1; slots],
        }
    }
}

/// Many episodes stepped together, each slot reset as soon as its episode ends.
///
/// Slot `i` of `E` runs episodes `i, i + E, i + 2E, ...`, so the first `k`
/// episodes of every slot are episodes `0..kE` of the simulator. An episode
/// that is over at `t = 0` shows for one step (no robot functions, `t = 0`);
/// the next step reports it ended with reward 0 and resets the slot.
#[derive(Debug, Clone)]
pub struct Batch {
    stepper: Stepper,
    episodes: Vec<Episode>,
}

impl Batch {
    /// `num_envs` slots, reset to episodes `0..num_envs`.
    pub fn new(stepper: Stepper, num_envs: usize) -> Self {
        let episodes = (0..num_envs as u64).map(|ep| stepper.episode(ep)).collect();
        Batch { stepper, episodes }
    }
    /// The stepper.
    pub fn stepper(&self) -> &Stepper {
        &self.stepper
    }
    /// The slots' episodes.
    pub fn episodes(&self) -> &[Episode] {
        &self.episodes
    }
    /// Slots.
    pub fn num_envs(&self) -> usize {
        self.episodes.len()
    }
    /// Every slot back to episode `i`, with streams of `seed` if given.
    pub fn reset(&mut self, seed: Option<(u64, u64)>) {
        if let Some((seed, cell)) = seed {
            self.stepper.reseed(seed, cell);
        }
        for (i, e) in self.episodes.iter_mut().enumerate() {
            self.stepper.reset(e, i as u64);
        }
    }

    /// Buffers the size of this batch.
    pub fn output(&self) -> BatchOutput {
        let s = &self.stepper;
        BatchOutput::new(
            self.episodes.len(),
            s.s.num_robots(),
            s.actions.num_actions(),
        )
    }

    /// Writes every slot's positions, masks, alive flags, time and episode.
    pub fn observe(&self, out: &mut BatchOutput) {
        for k in 0..self.episodes.len() {
            self.observe_slot(k, out);
        }
    }

    fn observe_slot(&self, k: usize, out: &mut BatchOutput) {
        let e = &self.episodes[k];
        let nr = e.world.pos.len();
        let table = &self.stepper.actions;
        let a = table.num_actions();
        for (i, &p) in e.world.pos.iter().enumerate() {
            let j = k * nr + i;
            out.positions[j] = p as i64;
            let alive = e.world.alive >> i & 1 == 1;
            out.alive[j] = alive;
            table.write_mask(p, alive, &mut out.masks[j * a..(j + 1) * a]);
        }
        out.t[k] = e.t as i64;
        out.episode[k] = e.index as i64;
    }

    /// One step of every slot with `actions[slot * N + robot]` (all in
    /// `0..num_actions`, else nothing changes); `out` (of [`Batch::output`]'s
    /// size) reports the step, ended episodes included, and shows the slots
    /// afterwards, ended ones reset.
    pub fn step(&mut self, actions: &[i64], out: &mut BatchOutput) -> Result<(), StepError> {
        let nr = self.stepper.s.num_robots();
        let slots = self.episodes.len();
        if actions.len() != slots * nr {
            return Err(StepError::WrongLength {
                given: actions.len(),
                robots: slots * nr,
            });
        }
        let a = self.stepper.actions.num_actions();
        check_actions(actions, a, |j| {
            format!("env {}, robot {}: ", j / nr, j % nr)
        })?;
        for k in 0..slots {
            let e = &mut self.episodes[k];
            out.rewards[k] = if e.end.is_some() {
                0.0 // over at t = 0: reported now, with nothing done
            } else {
                let row = &actions[k * nr..(k + 1) * nr];
                let table = &self.stepper.actions;
                self.stepper
                    .step_with(e, |i, from| table.dest(from, row[i] as usize))?
                    .reward
            };
            match (e.end, self.stepper.outcome(e)) {
                (Some(end), Some(o)) => {
                    out.terminated[k] = end != End::Horizon;
                    out.truncated[k] = end == End::Horizon;
                    out.capture_time[k] = o.capture_time as i64;
                    out.captured[k] = o.captured as i64;
                    let next = e.index + slots as u64;
                    self.stepper.reset(e, next);
                }
                _ => {
                    out.terminated[k] = false;
                    out.truncated[k] = false;
                    out.capture_time[k] = -1;
                    out.captured[k] = -1;
                }
            }
            self.observe_slot(k, out);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config;
    use crate::montecarlo::{self, Totals};
    use crate::policy::Policy;
    use crate::sim::{Scratch, Simulator};

    const REWARDS: Rewards = Rewards {
        step: -1.0,
        capture: 100.0,
    };

    /// Worlds with every rule that draws: per-step and scheduled failures,
    /// sensors, the reactive target, several targets, the swap rule.
    const WORLDS: &[&str] = &[
        "failure: {predeployment: 0.2, in_execution: 0.03}",
        "failure: {predeployment: 0.1, in_execution: {schedule: [3, 9, 20]}}",
        "failure: {predeployment: 0.3, in_execution: 0.05, failed_robots: stationary_sensor}",
        "target: {motion: reactive_adversarial}\nfailure: {in_execution: 0.02}",
        "target: {count: 4}\nfailure: {predeployment: 0.2, in_execution: 0.02}\ncapture: node_or_swap",
        "target: {motion: random_walk, start: uniform}\nfailure: {predeployment: 0.95}",
    ];

    fn experiment(world: &str) -> config::Experiment {
        let yaml = format!(
            "graph: museum\nrobots: {{count: 3, start: 1}}\n{world}\nhorizon: 40\n\
             algorithm: {{fixed_paths: {{paths: [[1, 2, 4, 2, 3], [1, 5, 1, 9, 10, 12, 15], [1, 9, 10, 27, 49, 50]]}}}}\n\
             evaluation: {{runs: 3000}}\nseed: 7\n"
        );
        config::load_text("env.yaml", &yaml, ".".as_ref(), "env", &[]).unwrap()
    }

    /// One world's scenario, its fixed-path policy and a stepper over it.
    struct Case {
        s: Arc<Scenario>,
        policy: Policy,
        stepper: Stepper,
        seed: u64,
        key: u64,
    }

    fn case(world: &str) -> Case {
        let exp = experiment(world);
        let cell = &exp.cells[0];
        let s = Arc::new(cell.scenario.clone());
        let algo = cell.raw.algorithm.build();
        let policy = algo.prepare(&s, &Default::default()).unwrap().policy;
        let (seed, key) = (cell.raw.seed, cell.key);
        Case {
            stepper: Stepper::new(s.clone(), seed, key, REWARDS),
            s,
            policy,
            seed,
            key,
        }
    }

    #[test]
    fn stepping_fixed_paths_gives_the_simulators_outcomes_episode_by_episode() {
        for world in WORLDS {
            let Case {
                s,
                policy,
                stepper,
                seed,
                key,
            } = case(world);
            let p = policy.fixed_paths().unwrap();
            let sim = Simulator::new(&s, seed, key);
            let mut scratch = Scratch::default();
            let mut e = stepper.episode(0);
            let mut next = vec![0; s.num_robots()];
            for ep in 0..3000 {
                stepper.reset(&mut e, ep);
                while !e.is_over() {
                    let t = e.t() as usize + 1;
                    for (i, path) in p.iter().enumerate() {
                        next[i] = path[t];
                    }
                    stepper.step_nodes(&mut e, &next).unwrap();
                }
                let want = sim.run(&policy, ep, &mut scratch).unwrap();
                assert_eq!(stepper.outcome(&e), Some(want), "{world}: episode {ep}");
            }
        }
    }

    #[test]
    fn a_batch_of_fixed_path_actions_totals_the_monte_carlo_exactly() {
        for world in WORLDS {
            let Case {
                s,
                policy,
                stepper,
                seed,
                key,
            } = case(world);
            let p = policy.fixed_paths().unwrap();
            let (slots, per_slot) = (50usize, 20u64);
            let table = stepper.actions().clone();
            let mut batch = Batch::new(stepper, slots);
            let nr = s.num_robots();
            let mut view = batch.output();
            batch.observe(&mut view);
            let mut totals = Totals::default();
            let mut done = vec![0u64; slots];
            let mut actions = vec![0i64; slots * nr];
            while done.iter().any(|&d| d < per_slot) {
                for k in 0..slots {
                    for (i, path) in p.iter().enumerate() {
                        let j = k * nr + i;
                        let from = view.positions[j] as usize;
                        let to = path[view.t[k] as usize + 1];
                        actions[j] = if view.alive[j] {
                            table.action(from, to).unwrap() as i64
                        } else {
                            table.stay() as i64
                        };
                    }
                }
                batch.step(&actions, &mut view).unwrap();
                for (k, d) in done.iter_mut().enumerate() {
                    if view.capture_time[k] >= 0 && *d < per_slot {
                        *d += 1;
                        totals.add(EpisodeOutcome {
                            capture_time: view.capture_time[k] as u32,
                            captured: view.captured[k] as u32,
                            robot_steps: 0,
                        });
                    }
                }
            }
            let runs = slots as u64 * per_slot;
            let mc = montecarlo::evaluate(&s, &policy, seed, key, runs, &|_| {}).unwrap();
            assert_eq!(
                (totals.runs, totals.sum_t, totals.sum_t2, totals.sum_caught),
                (mc.runs, mc.sum_t, mc.sum_t2, mc.sum_caught),
                "{world}"
            );
        }
    }

    #[test]
    fn actions_follow_edge_order_and_bad_input_changes_nothing() {
        let Case { s, stepper, .. } = case("failure: {in_execution: 0.0}");
        let table = stepper.actions();
        let g = &s.graph;
        assert_eq!(table.num_actions(), g.max_degree() + 1);
        for v in 0..g.num_nodes() {
            for (k, &u) in g.neighbours(v).iter().enumerate() {
                assert_eq!(table.dest(v, k), u as usize);
                assert_eq!(table.action(v, u as usize), Some(k));
            }
            for k in g.degree(v)..table.num_actions() {
                assert_eq!(table.dest(v, k), v, "masked-out actions stay");
            }
            assert_eq!(
                table.mask(v).iter().map(|&m| m as usize).sum::<usize>(),
                g.degree(v) + 1
            );
        }
        let mut e = stepper.episode(3);
        let before = (e.positions().to_vec(), e.t());
        let bad = stepper.step_actions(&mut e, &[0, 99, 0]).unwrap_err();
        assert!(
            bad.to_string().contains("action 99 is out of range"),
            "{bad}"
        );
        assert!(stepper.step_actions(&mut e, &[0, -1, 0]).is_err());
        assert!(matches!(
            stepper.step_actions(&mut e, &[0, 0]),
            Err(StepError::WrongLength { .. })
        ));
        let far = g.node(&crate::label::Label::int(70)).unwrap();
        assert!(matches!(
            stepper.step_nodes(&mut e, &[far, far, far]),
            Err(StepError::Illegal(_))
        ));
        assert_eq!((e.positions().to_vec(), e.t()), before);
        let stay = table.stay() as i64;
        while !e.is_over() {
            let st = stepper.step_actions(&mut e, &[stay, stay, stay]).unwrap();
            assert!(st.reward == -1.0 || st.reward == 100.0);
        }
        assert_eq!(
            stepper.step_actions(&mut e, &[0, 0, 0]),
            Err(StepError::Over)
        );
    }

    #[test]
    fn history_discounts_each_robots_own_path() {
        let mut h = History::new(2, 3, 0.5);
        h.start(&[0, 2]);
        h.advance(0b01, &[1, 2]);
        h.advance(0b11, &[1, 1]);
        assert_eq!(h.robot(0), &[0.25, 1.5, 0.0]);
        assert_eq!(h.robot(1), &[0.0, 1.0, 0.5]);
        let mut obs = [9.0f32; 6];
        h.write_observation(0, 1, &mut obs);
        assert_eq!(obs, [0.0, 1.0, 0.0, 0.25, 1.5, 0.0]);
    }
}
