//! Exact evaluation of fixed paths: the forward recursion of semantics.md.
//!
//! A deterministic decentralised policy is one fixed path per robot, so the
//! only randomness left is the target's and the failures'. The recursion
//! carries, for every *failure state* — the set of functioning robots and,
//! with `stationary_sensor`, the set of nodes held by sensors — the
//! sub-probability vector `P(target at v, not yet caught, state)`, and steps
//! it through semantics.md's order: failures split states, the target's
//! motion propagates each vector (the reactive rule uses the state's
//! functioning robots), the robots' nodes are zeroed and the removed mass is
//! the capture probability of that step. Then
//! `E[T] = sum_t t P(T = t) + t_max P(no capture by t_max)`.
//!
//! With `withdraw` there are at most `2^N` states, so a 5-robot MUSEUM plan
//! costs `O(t_max 2^N (n + m))`: milliseconds. With `stationary_sensor` and
//! in-execution failures a state also remembers where sensors stand, which
//! can grow large. [`ExactLimits`] bounds the memory (YAML
//! `evaluation.memory_budget_mib`, default [`DEFAULT_MEMORY_BUDGET_MIB`]):
//! before allocating anything the evaluator estimates its state count from
//! the failure model (`2^k` alive sets for `k` robots that can fail, fewer
//! under a schedule) and refuses with [`ExactError::OverBudget`] beyond the
//! budget; states it cannot foresee (sensor positions) are counted as they
//! are created and refused the same way. The runner then keeps the Monte
//! Carlo figures alone and says why (`exact_skipped`), so a 64-robot plan
//! never runs the machine out of memory. For `K` independent targets the expected
//! number caught is `K` times one target's capture probability (each target's
//! marginal is the single-target problem; captures do not interact).

use crate::graph::NodeId;
use crate::model::{CaptureRule, ExecFailures, Scenario};
use crate::policy::ControllerFactory;
use rayon::prelude::*;
use std::collections::HashMap;

/// Exact figures of a fixed-path policy.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactResult {
    /// `E[T]` (single target).
    pub mean_capture_time: f64,
    /// `P(T <= t_max with a capture)` of one target.
    pub capture_probability: f64,
    /// `E[T] / t_max`.
    pub resiliency_score: f64,
    /// `K * capture_probability`: expected number of targets caught.
    pub mean_targets_captured: f64,
    /// `P(T = t)` for `t = 0..=t_max`.
    pub capture_by_step: Vec<f64>,
    /// The largest number of failure states carried at once.
    pub peak_states: usize,
}

/// The default memory budget of exact evaluation and of the planners'
/// tables, in MiB (YAML `evaluation.memory_budget_mib`): well under the
/// memory of a laptop, and far above what every table of the paper needs
/// (a 5-robot MUSEUM plan: 32 states of 70 numbers).
pub const DEFAULT_MEMORY_BUDGET_MIB: u64 = 2048;

/// Bounds on the exact evaluator's work.
#[derive(Debug, Clone, Copy)]
pub struct ExactLimits {
    /// Most failure states at once (each holds `n` numbers).
    pub max_states: usize,
    /// Most bytes the failure states may take ([`DEFAULT_MEMORY_BUDGET_MIB`]).
    pub memory_bytes: u64,
}

impl Default for ExactLimits {
    fn default() -> Self {
        ExactLimits {
            max_states: 1 << 18,
            memory_bytes: DEFAULT_MEMORY_BUDGET_MIB << 20,
        }
    }
}

impl ExactLimits {
    /// The defaults with a memory budget of `mib` MiB.
    pub fn with_memory_mib(mib: u64) -> Self {
        ExactLimits {
            memory_bytes: mib.saturating_mul(1 << 20),
            ..Default::default()
        }
    }

    /// Bytes one failure state of `s` takes: its `n` numbers, its key
    /// (alive set and, with sensors, a node bit set) twice (list and
    /// index), and the hash table's overhead.
    pub fn state_bytes(s: &Scenario) -> u64 {
        let words = if s.failure.sensors() {
            s.num_nodes().div_ceil(64)
        } else {
            0
        };
        (s.num_nodes() * 8 + 2 * (32 + 8 * words) + 48) as u64
    }

    /// Most states `s` may carry: `max_states`, or fewer if the memory
    /// budget runs out first.
    pub fn states_for(&self, s: &Scenario) -> usize {
        let by_memory = self.memory_bytes / Self::state_bytes(s);
        (by_memory.min(self.max_states as u64)) as usize
    }
}

/// How many failure states the recursion of fixed paths in `s` carries at
/// most, estimated from the failure model before anything is allocated:
/// `2^k` alive sets for the `k` robots that can fail (a robot certain to
/// be out before deployment is one state), at most `N - L` robots lost to a
/// schedule of `L` steps. With stationary sensors and in-execution
/// failures the sensors' nodes are more state than this counts; those are
/// counted as they are created ([`ExactError::OverBudget`] either way).
pub fn estimated_states(s: &Scenario) -> f64 {
    let nr = s.num_robots();
    let exec: Vec<f64> = match &s.failure.in_execution {
        ExecFailures::PerStep(p) => p.clone(),
        ExecFailures::Schedule(_) => vec![0.0; nr],
    };
    let uncertain = (0..nr)
        .filter(|&i| {
            let q = s.failure.predeployment[i];
            (q > 0.0 && q < 1.0) || exec[i] > 0.0
        })
        .count();
    let mut states = 2f64.powi(uncertain as i32);
    if let ExecFailures::Schedule(steps) = &s.failure.in_execution {
        let l = steps
            .iter()
            .filter(|&&t| t >= 1 && t <= s.t_max)
            .collect::<std::collections::BTreeSet<_>>()
            .len()
            .min(nr);
        // subsets of every size down to N - L
        let mut subsets = 0f64;
        let mut c = 1f64;
        for j in 0..=l {
            subsets += c;
            c = c * (nr - j) as f64 / (j + 1) as f64;
        }
        states = (states * subsets).min(2f64.powi(nr as i32));
    }
    states
}

/// [`ExactError::OverBudget`] if `states` states of `s` do not fit `limits`.
pub fn check_budget(s: &Scenario, states: f64, limits: &ExactLimits) -> Result<(), ExactError> {
    let most = limits.states_for(s);
    if states > most as f64 {
        return Err(over_budget(s, states, limits, most));
    }
    Ok(())
}

/// A size in GiB for a message: three decimals, or three digits of an
/// exponent when it is astronomical.
fn gib_text(gib: f64) -> String {
    if gib < 1e4 {
        format!("{gib:.3}")
    } else {
        format!("{gib:.3e}")
    }
}

fn over_budget(s: &Scenario, states: f64, limits: &ExactLimits, most: usize) -> ExactError {
    ExactError::OverBudget {
        states,
        gib: states * ExactLimits::state_bytes(s) as f64 / (1u64 << 30) as f64,
        budget_mib: limits.memory_bytes >> 20,
        most,
    }
}

/// Why an exact evaluation was not done.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExactError {
    /// The state space would outgrow the memory budget (estimated before
    /// allocating, or counted as states are created).
    #[error("exact evaluation would carry {states:.3e} failure states (about {} GiB), more than the {most} that `evaluation.memory_budget_mib: {budget_mib}` allows; skipped, the Monte Carlo figures stand alone", gib_text(*.gib))]
    OverBudget {
        /// The states needed (an estimate, or a count so far).
        states: f64,
        /// Their memory in GiB.
        gib: f64,
        /// The budget in MiB.
        budget_mib: u64,
        /// The most states the budget allows.
        most: usize,
    },
    /// A closed-loop policy has too many failure histories to roll out.
    #[error("exact evaluation of a closed-loop policy rolls out one episode per failure history: {rollouts:.3e} of them, more than {limit}; skipped, the Monte Carlo figures stand alone")]
    TooManyRollouts {
        /// The histories (at least this many).
        rollouts: f64,
        /// The most rolled out.
        limit: usize,
    },
    /// Paths do not match the scenario.
    #[error("{0}")]
    BadPaths(String),
    /// The policy cannot be evaluated exactly under this failure model.
    #[error("{0}")]
    NotExact(String),
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct Key {
    alive: u64,
    sensors: Vec<u64>,
}

struct State {
    key: Key,
    mass: Vec<f64>,
}

/// The recursion's working set: states in a deterministic (creation) order.
struct States {
    list: Vec<State>,
    index: HashMap<Key, usize>,
    n: usize,
    words: usize,
    /// Most states: creating one more is [`Full`].
    limit: usize,
}

/// A [`States`] reached its limit: the evaluation stops before allocating more.
#[derive(Debug)]
struct Full;

impl States {
    fn new(n: usize, sensors: bool, limit: usize) -> Self {
        States {
            list: Vec::new(),
            index: HashMap::new(),
            n,
            words: if sensors { n.div_ceil(64) } else { 0 },
            limit,
        }
    }

    fn slot(&mut self, key: Key) -> Result<usize, Full> {
        if let Some(&i) = self.index.get(&key) {
            return Ok(i);
        }
        if self.list.len() >= self.limit {
            return Err(Full);
        }
        let i = self.list.len();
        self.index.insert(key.clone(), i);
        self.list.push(State {
            key,
            mass: vec![0.0; self.n],
        });
        Ok(i)
    }

    /// The key of state `i` after robot `r` at node `at` fails.
    fn failed_key(&self, i: usize, r: usize, at: NodeId) -> Key {
        let mut k = self.list[i].key.clone();
        k.alive &= !(1u64 << r);
        if self.words > 0 {
            k.sensors[at / 64] |= 1u64 << (at % 64);
        }
        k
    }

    /// Moves `frac` of state `i`'s mass to the state where robot `r` (at `at`) has failed.
    fn split(&mut self, i: usize, r: usize, at: NodeId, frac: f64, keep: f64) -> Result<(), Full> {
        let key = self.failed_key(i, r, at);
        let j = self.slot(key)?;
        debug_assert_ne!(i, j);
        let (a, b) = if i < j {
            let (x, y) = self.list.split_at_mut(j);
            (&mut x[i], &mut y[0])
        } else {
            let (x, y) = self.list.split_at_mut(i);
            (&mut y[0], &mut x[j])
        };
        for (src, dst) in a.mass.iter_mut().zip(b.mass.iter_mut()) {
            *dst += *src * frac;
            *src *= keep;
        }
        Ok(())
    }

    /// Drops the states without mass (robots certain to fail before
    /// deployment leave their alive branch empty).
    fn prune(&mut self) {
        self.list.retain(|s| s.mass.iter().any(|&m| m != 0.0));
        self.index = self
            .list
            .iter()
            .enumerate()
            .map(|(i, s)| (s.key.clone(), i))
            .collect();
    }
}

/// Exact evaluation of `paths` (one per robot, each at least one node long,
/// starting at the robot's start node; shorter than `t_max + 1` means staying).
pub fn evaluate(
    s: &Scenario,
    paths: &[Vec<NodeId>],
    limits: &ExactLimits,
) -> Result<ExactResult, ExactError> {
    evaluate_forced(s, paths, limits, None)
}

/// Fixed paths read at any time (a path shorter than `t + 1` stays at its end).
#[derive(Clone, Copy)]
struct PathTable<'a>(&'a [Vec<NodeId>]);

impl PathTable<'_> {
    /// Robot `i`'s node at time `t`.
    #[inline]
    fn at(&self, i: usize, t: u32) -> NodeId {
        let p = &self.0[i];
        p[(t as usize).min(p.len() - 1)]
    }
}

/// Scratch of the move-and-capture step.
#[derive(Default)]
struct StepScratch {
    next_mass: Vec<f64>,
    robots: Vec<NodeId>,
    choices: Vec<NodeId>,
    swaps: Vec<(NodeId, NodeId)>,
}

/// [`evaluate`], with the victim of each schedule step given (`(step,
/// robot)`) instead of drawn uniformly: one failure history of a
/// closed-loop controller ([`evaluate_controller`]).
///
/// The recursion follows semantics.md's step order: the start states after
/// pre-deployment failures, then per step the failures (independent, then
/// the schedule's), and the target's move with the robots' moves and capture.
fn evaluate_forced(
    s: &Scenario,
    paths: &[Vec<NodeId>],
    limits: &ExactLimits,
    victims: Option<&[(u32, usize)]>,
) -> Result<ExactResult, ExactError> {
    check_paths(s, paths)?;
    // nothing is allocated before the state count is known to fit
    check_budget(s, estimated_states(s), limits)?;
    let most = limits.states_for(s);
    // a state the estimate did not foresee (sensor positions) stops it too
    let full = |st: &States| over_budget(s, (st.list.len() + 1) as f64, limits, most);
    let paths = PathTable(paths);
    let t_max = s.t_max;
    let mut by_step = vec![0.0; t_max as usize + 1];
    let mut st = States::new(s.num_nodes(), s.failure.sensors(), most);
    deployed_states(s, paths, &mut st).map_err(|Full| full(&st))?;
    by_step[0] = capture_step(&mut st, |r| paths.at(r, 0));

    let exec_p: Vec<f64> = match &s.failure.in_execution {
        ExecFailures::PerStep(p) => p.clone(),
        ExecFailures::Schedule(_) => vec![0.0; s.num_robots()],
    };
    let schedule: &[u32] = match &s.failure.in_execution {
        ExecFailures::Schedule(v) => v,
        ExecFailures::PerStep(_) => &[],
    };
    let mut scratch = StepScratch {
        next_mass: vec![0.0; s.num_nodes()],
        ..Default::default()
    };
    for t in 1..=t_max {
        // 1. in-execution failures (robots stand at p_{t-1})
        independent_failures(&mut st, &exec_p, paths, t).map_err(|Full| full(&st))?;
        if schedule.contains(&t) {
            st = scheduled_failure(st, s.failure.sensors(), paths, t, victims)
                .map_err(|Full| over_budget(s, (most + 1) as f64, limits, most))?;
        }
        // 2. target moves, 3. robots move, 4. capture
        by_step[t as usize] = move_and_capture(s, &mut st, paths, t, &mut scratch);
    }
    Ok(result(s, by_step, st.list.len()))
}

/// The paths must be one per robot, begin at the start nodes and follow edges.
fn check_paths(s: &Scenario, paths: &[Vec<NodeId>]) -> Result<(), ExactError> {
    let nr = s.num_robots();
    if paths.len() != nr {
        return Err(ExactError::BadPaths(format!(
            "{} paths for {nr} robots",
            paths.len()
        )));
    }
    for (i, p) in paths.iter().enumerate() {
        if p.first() != Some(&s.starts[i]) {
            return Err(ExactError::BadPaths(format!(
                "path {i} does not begin at robot {i}'s start node"
            )));
        }
        if p.windows(2).any(|w| !s.graph.is_move(w[0], w[1])) {
            return Err(ExactError::BadPaths(format!(
                "path {i} jumps between non-adjacent nodes"
            )));
        }
    }
    Ok(())
}

/// `t = 0`: the target's start distribution, split over the alive sets that
/// pre-deployment failures leave (sensors on their start nodes).
fn deployed_states(s: &Scenario, paths: PathTable<'_>, st: &mut States) -> Result<(), Full> {
    let nr = s.num_robots();
    let all: u64 = if nr == 64 { u64::MAX } else { (1u64 << nr) - 1 };
    let first = st.slot(Key {
        alive: all,
        sensors: vec![0; st.words],
    })?;
    st.list[first].mass.copy_from_slice(&s.target.start);
    for (r, &p) in s.failure.predeployment.iter().enumerate() {
        if p > 0.0 {
            for i in 0..st.list.len() {
                if st.list[i].key.alive >> r & 1 == 1 {
                    st.split(i, r, paths.at(r, 0), p, 1.0 - p)?;
                }
            }
        }
    }
    st.prune();
    Ok(())
}

/// Step 1, independent failures: each functioning robot `r` fails with `exec_p[r]`.
fn independent_failures(
    st: &mut States,
    exec_p: &[f64],
    paths: PathTable<'_>,
    t: u32,
) -> Result<(), Full> {
    for (r, &p) in exec_p.iter().enumerate() {
        if p > 0.0 {
            for i in 0..st.list.len() {
                if st.list[i].key.alive >> r & 1 == 1 {
                    st.split(i, r, paths.at(r, t - 1), p, 1.0 - p)?;
                }
            }
        }
    }
    Ok(())
}

/// Step 1, a schedule step: each alive set moves to each of its one-smaller
/// subsets with equal probability (or loses the given victim).
fn scheduled_failure(
    old: States,
    sensors: bool,
    paths: PathTable<'_>,
    t: u32,
    victims: Option<&[(u32, usize)]>,
) -> Result<States, Full> {
    let mut st = States::new(old.n, sensors, old.limit);
    for state in old.list {
        let k = state.key.alive.count_ones();
        if k == 0 {
            let j = st.slot(state.key)?;
            add(&mut st.list[j].mass, &state.mass, 1.0);
            continue;
        }
        let forced = victims.map(|v| v.iter().find(|&&(step, _)| step == t).map(|&(_, r)| r));
        let (w, mut m) = match forced {
            // the given victim, if it still functions in this state
            Some(Some(r)) if state.key.alive >> r & 1 == 1 => (1.0, 1u64 << r),
            Some(_) => {
                let j = st.slot(state.key)?;
                add(&mut st.list[j].mass, &state.mass, 1.0);
                continue;
            }
            None => (1.0 / k as f64, state.key.alive),
        };
        while m != 0 {
            let r = m.trailing_zeros() as usize;
            m &= m - 1;
            let mut key = state.key.clone();
            key.alive &= !(1u64 << r);
            if sensors {
                let v = paths.at(r, t - 1);
                key.sensors[v / 64] |= 1u64 << (v % 64);
            }
            let j = st.slot(key)?;
            add(&mut st.list[j].mass, &state.mass, w);
        }
    }
    Ok(st)
}

/// Steps 2-4 of time `t` for every state: the target moves (by the model's
/// rule, the reactive one fleeing the functioning robots at `p_{t-1}`), the
/// robots move, and the mass they catch (on a node, by a swap, or at a
/// sensor) is removed; returns it. Kept out of line: inlined into
/// `evaluate_forced`, LLVM's choices for the whole recursion varied with
/// unrelated changes (up to 9 % more instructions, callgrind).
#[inline(never)]
fn move_and_capture(
    s: &Scenario,
    st: &mut States,
    paths: PathTable<'_>,
    t: u32,
    sc: &mut StepScratch,
) -> f64 {
    let sensors = s.failure.sensors();
    let swap = s.capture == CaptureRule::NodeOrSwap;
    let g = &*s.graph;
    let mut caught = 0.0;
    for state in st.list.iter_mut() {
        let alive = state.key.alive;
        if alive == 0 && !sensors {
            continue; // nobody can catch this mass any more
        }
        sc.robots.clear();
        sc.swaps.clear();
        let mut m = alive;
        while m != 0 {
            let r = m.trailing_zeros() as usize;
            m &= m - 1;
            sc.robots.push(paths.at(r, t - 1));
            let (from, to) = (paths.at(r, t - 1), paths.at(r, t));
            if swap && from != to && !sc.swaps.contains(&(to, from)) {
                // target moving to -> from while the robot moves from -> to
                sc.swaps.push((to, from));
            }
        }
        sc.next_mass.iter_mut().for_each(|x| *x = 0.0);
        for u in 0..g.num_nodes() {
            let mu = state.mass[u];
            if mu == 0.0 {
                continue;
            }
            let (next_mass, swaps) = (&mut sc.next_mass, &sc.swaps);
            let mut push = |v: NodeId, p: f64| {
                if swap && swaps.contains(&(u, v)) {
                    caught += mu * p;
                } else {
                    next_mass[v] += mu * p;
                }
            };
            s.target
                .motion
                .for_each_move(g, u, &sc.robots, &mut sc.choices, &mut push);
        }
        std::mem::swap(&mut state.mass, &mut sc.next_mass);
        caught += zero_caught(state, sensors, &mut |r| paths.at(r, t));
    }
    caught
}

/// `E[T]`, RS and the capture probability from the capture mass of each step.
fn result(s: &Scenario, by_step: Vec<f64>, peak_states: usize) -> ExactResult {
    let t_max = s.t_max;
    let capture_probability: f64 = by_step.iter().sum();
    let mean_capture_time = by_step
        .iter()
        .enumerate()
        .map(|(t, &p)| t as f64 * p)
        .sum::<f64>()
        + t_max as f64 * (1.0 - capture_probability).max(0.0);
    ExactResult {
        mean_capture_time,
        capture_probability,
        resiliency_score: mean_capture_time / t_max as f64,
        mean_targets_captured: s.target.count as f64 * capture_probability,
        capture_by_step: by_step,
        peak_states,
    }
}

fn add(dst: &mut [f64], src: &[f64], w: f64) {
    for (d, s) in dst.iter_mut().zip(src) {
        *d += s * w;
    }
}

/// Zeroes the nodes held by functioning robots and sensors; returns the mass removed.
fn zero_caught(state: &mut State, sensors: bool, pos: &mut dyn FnMut(usize) -> NodeId) -> f64 {
    let mut caught = 0.0;
    let mut m = state.key.alive;
    while m != 0 {
        let r = m.trailing_zeros() as usize;
        m &= m - 1;
        let v = pos(r);
        caught += state.mass[v];
        state.mass[v] = 0.0;
    }
    if sensors {
        for (w, &bits) in state.key.sensors.iter().enumerate() {
            let mut b = bits;
            while b != 0 {
                let v = w * 64 + b.trailing_zeros() as usize;
                b &= b - 1;
                caught += state.mass[v];
                state.mass[v] = 0.0;
            }
        }
    }
    caught
}

/// Capture at one step for every state (node rule only).
fn capture_step(st: &mut States, mut pos: impl FnMut(usize) -> NodeId) -> f64 {
    let sensors = st.words > 0;
    st.list
        .iter_mut()
        .map(|s| zero_caught(s, sensors, &mut pos))
        .sum()
}

/// Most robots for which alive sets are enumerated.
pub const MAX_ENUMERATED_ROBOTS: usize = 16;

/// Most failure histories [`evaluate_controller`] rolls out (each is one
/// episode of planner decisions: 2^14 covers every alive set of 14 robots,
/// and every schedule history of the paper's tables, at most 3,840).
pub const MAX_HISTORIES: usize = 1 << 14;

impl ExactError {
    /// True if the evaluation was refused for its size (memory budget or
    /// rollouts), not for the policy or the failure model: the runner then
    /// keeps the Monte Carlo figures even under `evaluation.exact: true`.
    pub fn is_out_of_reach(&self) -> bool {
        matches!(
            self,
            ExactError::OverBudget { .. } | ExactError::TooManyRollouts { .. }
        )
    }
}

/// One failure history: the alive set after deployment, its probability,
/// and the `(step, robot)` failures of the schedule.
type History = (u64, f64, Vec<(u32, usize)>);

/// Every way the schedule's steps can pick their victims among `alive`
/// (uniformly among the functioning robots; none once all have failed),
/// pushed with its probability times `p`.
fn schedule_histories(
    alive: u64,
    p: f64,
    steps: &[u32],
    sofar: &mut Vec<(u32, usize)>,
    out: &mut Vec<History>,
) {
    let functioning = sofar.iter().fold(alive, |a, &(_, r)| a & !(1u64 << r));
    match steps.split_first() {
        Some((&t, rest)) if functioning != 0 && out.len() <= MAX_HISTORIES => {
            let w = 1.0 / functioning.count_ones() as f64;
            let mut m = functioning;
            while m != 0 {
                let r = m.trailing_zeros() as usize;
                m &= m - 1;
                sofar.push((t, r));
                schedule_histories(alive, p * w, rest, sofar, out);
                sofar.pop();
            }
        }
        _ => out.push((alive, p, sofar.clone())),
    }
}

/// The trajectory of a deterministic controller when only the robots of
/// `alive` function (the others stay on their start nodes), `t = 0..=t_max`.
pub fn rollout(
    s: &Scenario,
    factory: &dyn ControllerFactory,
    alive: u64,
) -> Result<Vec<Vec<NodeId>>, ExactError> {
    rollout_with_failures(s, factory, alive, &[])
}

/// [`rollout`], with robot `r` failing at step `t` for every `(t, r)` of
/// `failures` (it stays where it stood at `t - 1`).
pub fn rollout_with_failures(
    s: &Scenario,
    factory: &dyn ControllerFactory,
    mut alive: u64,
    failures: &[(u32, usize)],
) -> Result<Vec<Vec<NodeId>>, ExactError> {
    let nr = s.num_robots();
    let mut pos = s.starts.clone();
    let mut next = pos.clone();
    let mut paths: Vec<Vec<NodeId>> = pos.iter().map(|&p| vec![p]).collect();
    if alive == 0 {
        // nobody functions: the episode is over before any decision
        for p in &mut paths {
            p.resize(s.t_max as usize + 1, p[0]);
        }
        return Ok(paths);
    }
    let mut c = factory.start(crate::rng::stream(0, 0, crate::rng::Purpose::Policy, 0));
    for t in 1..=s.t_max {
        for &(_, r) in failures.iter().filter(|&&(step, _)| step == t) {
            alive &= !(1u64 << r);
        }
        if alive == 0 {
            // nobody functions any more: the episode asks for no decision
            for p in &mut paths {
                let last = *p.last().expect("non-empty");
                p.resize(s.t_max as usize + 1, last);
            }
            return Ok(paths);
        }
        next.copy_from_slice(&pos);
        c.step(t, &pos, &mut next);
        for i in 0..nr {
            if alive >> i & 1 == 1 {
                if next[i] >= s.num_nodes() || !s.graph.is_move(pos[i], next[i]) {
                    return Err(ExactError::BadPaths(format!(
                        "the controller moved robot {i} off the graph's edges at step {t}"
                    )));
                }
                pos[i] = next[i];
            }
            paths[i].push(pos[i]);
        }
    }
    Ok(paths)
}

/// Exact evaluation of a deterministic closed-loop policy under
/// pre-deployment failures and failure schedules: one rollout per alive set
/// and per schedule history (which robot fails at each listed step; each
/// history has probability `prod 1 / #functioning`), each evaluated exactly
/// with that history certain, weighted by its probability (baselines.md
/// section 0). Independent per-step failures give every episode its own
/// history, so they are refused.
pub fn evaluate_controller(
    s: &Scenario,
    factory: &dyn ControllerFactory,
    limits: &ExactLimits,
) -> Result<ExactResult, ExactError> {
    if !factory.is_deterministic() {
        return Err(ExactError::NotExact("the policy is stochastic".into()));
    }
    let schedule: Vec<u32> = match &s.failure.in_execution {
        ExecFailures::PerStep(p) if p.iter().any(|&p| p > 0.0) => {
            return Err(ExactError::NotExact(
                "a closed-loop policy reacts to independent per-step failures, so every episode has its own trajectory; exact evaluation covers pre-deployment failures and schedules".into(),
            ))
        }
        ExecFailures::PerStep(_) => Vec::new(),
        ExecFailures::Schedule(v) => {
            let mut v: Vec<u32> = v.iter().copied().filter(|&t| t <= s.t_max).collect();
            v.sort_unstable();
            v.dedup();
            v
        }
    };
    let nr = s.num_robots();
    let uncertain = s
        .failure
        .predeployment
        .iter()
        .filter(|&&q| q > 0.0 && q < 1.0)
        .count();
    if nr > MAX_ENUMERATED_ROBOTS || (1usize << uncertain.min(63)) > MAX_HISTORIES {
        return Err(ExactError::TooManyRollouts {
            rollouts: 2f64.powi(uncertain as i32),
            limit: MAX_HISTORIES,
        });
    }
    let mut total = ExactResult {
        mean_capture_time: 0.0,
        capture_probability: 0.0,
        resiliency_score: 0.0,
        mean_targets_captured: 0.0,
        capture_by_step: vec![0.0; s.t_max as usize + 1],
        peak_states: 0,
    };
    // every (alive set, schedule history) with its probability
    let mut histories: Vec<History> = Vec::new();
    for alive in 0..(1u64 << nr) {
        let p: f64 = (0..nr)
            .map(|i| {
                let q = s.failure.predeployment[i];
                if alive >> i & 1 == 1 {
                    1.0 - q
                } else {
                    q
                }
            })
            .product();
        if p > 0.0 {
            schedule_histories(alive, p, &schedule, &mut Vec::new(), &mut histories);
        }
        if histories.len() > MAX_HISTORIES {
            return Err(ExactError::TooManyRollouts {
                rollouts: histories.len() as f64,
                limit: MAX_HISTORIES,
            });
        }
    }
    // each rollout keeps its capture figures and fills a planner's memo
    // with one decision per step: refuse before rolling out if that
    // outgrows the budget
    let per_rollout = (s.t_max as u64 + 1) * (8 + 8 * nr as u64 + 96);
    let need = histories.len() as u64 * per_rollout;
    if need > limits.memory_bytes {
        return Err(ExactError::OverBudget {
            states: histories.len() as f64,
            gib: need as f64 / (1u64 << 30) as f64,
            budget_mib: limits.memory_bytes >> 20,
            most: (limits.memory_bytes / per_rollout) as usize,
        });
    }
    // histories are rolled out in parallel (a planner's decisions dominate)
    // and summed in their fixed order, so the sum is thread-count independent
    let parts: Vec<(f64, ExactResult)> = histories
        .par_iter()
        .map(|(alive, p, failures)| {
            let paths = rollout_with_failures(s, factory, *alive, failures)?;
            let mut sub = s.clone();
            sub.failure.predeployment = (0..nr)
                .map(|i| if alive >> i & 1 == 1 { 0.0 } else { 1.0 })
                .collect();
            let victims = (!schedule.is_empty()).then_some(failures.as_slice());
            Ok((*p, evaluate_forced(&sub, &paths, limits, victims)?))
        })
        .collect::<Result<_, ExactError>>()?;
    for (p, r) in parts {
        total.mean_capture_time += p * r.mean_capture_time;
        total.capture_probability += p * r.capture_probability;
        for (a, b) in total.capture_by_step.iter_mut().zip(&r.capture_by_step) {
            *a += p * b;
        }
        total.peak_states = total.peak_states.max(r.peak_states);
    }
    total.resiliency_score = total.mean_capture_time / s.t_max as f64;
    total.mean_targets_captured = s.target.count as f64 * total.capture_probability;
    Ok(total)
}
