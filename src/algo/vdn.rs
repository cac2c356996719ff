//! `v2dn` and `vdn`: value-decomposition learners (paper Algorithm 1).
//!
//! Each robot `i` owns an [`Mlp`] `Q_i([s ; onehot(dest)])` with
//! `s_t = onehot(p_t) + beta s_{t-1}`. One *epoch* samples one episode with
//! epsilon-greedy decentralised execution (each robot sees only its own
//! history), optionally under the scenario's failure model, and then makes
//! one update of every robot's parameters from the TD error of the team value
//! `Q_tot(k) = mix_{i alive at step k+1} Q_i(s^i_k, a^i_{k+1})`:
//!
//! ```text
//! delta_k = r_{k+1} + Q_tot(k+1) - Q_tot(k)     (Q_tot(k+1) held constant)
//! loss    = (1/H) sum_k delta_k^2                (loss: mean, default)
//!         = (1/2) sum_k delta_k^2                (loss: half_sum, Algorithm 1 literally)
//! ```
//!
//! `Q_tot(k+1)` uses the robots alive at step `k+2` (after that step's
//! failures) with their taken actions (SARSA, default) or with their greedy
//! actions (`td_target: max`); it is 0 after a capture, after `t_max` and for
//! an empty team. The mixer is the sum for `vdn` (dead robots contribute 0)
//! and the log-sum-exp `tau log sum exp(Q_i / tau)` for `v2dn` (`tau =
//! temperature`, paper: 1).
//!
//! The trained greedy policy is deterministic and each robot sees only its
//! own history, so it is a set of fixed paths ([`greedy_paths`]), evaluated
//! exactly by the runner. The weights are written as a JSON artifact
//! ([`LearnerWeights`]); [`greedy_paths_from_weights`] replays them on
//! another scenario of the same graph (for `rmures eval`).
//!
//! A step costs `O(hidden)` per candidate action: the history part of the
//! first layer follows `z_t = beta z_{t-1} + W1[:, p_t]`, and the backward
//! pass accumulates the history columns of `W1` by the reverse recursion
//! `U_k = d_k + beta U_{k+1}`, `dW1[:, p_k] += U_k` (`d_k` = gradient at the
//! hidden pre-activation of step `k`).

use super::{pad_paths, paths_to_json, Algorithm, Artifact, Policy, PrepareContext, Prepared};
use crate::graph::{Graph, NodeId};
use crate::model::target::sample_cdf;
use crate::model::{CaptureRule, ExecFailures, FailureModel, FailureSampler, Motion, Scenario};
use crate::nn::{clip_grad_norm, Mixer, Mlp, Optimizer, OptimizerKind};
use crate::rng::{below, stream, unit_f64, Bernoulli, Purpose};
use anyhow::{bail, Context};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// Update rule (`optimizer: sgd | adam`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OptimizerChoice {
    /// Plain SGD (paper).
    #[default]
    Sgd,
    /// Adam (authors' code).
    Adam,
}

/// Bootstrap of the TD target (`td_target: sarsa | max`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TdTarget {
    /// `Q_tot` of the next step's taken actions (paper Algorithm 1).
    #[default]
    Sarsa,
    /// `Q_tot` of every alive robot's greedy next action (IGM: the max of `Q_tot`).
    Max,
}

/// Form of the per-episode loss (`loss: mean | half_sum`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LossForm {
    /// `(1/H) sum_k delta_k^2`, the mean squared TD error.
    #[default]
    Mean,
    /// `(1/2) sum_k delta_k^2`: the gradient `-sum_k delta_k w_i dQ_i` of Algorithm 1.
    HalfSum,
}

/// Parameters of `v2dn` and `vdn` (all optional).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearnerParams {
    /// Training episodes (paper 30000).
    pub epochs: u64,
    /// Hidden units `d` of each robot's MLP (paper: unspecified; 64).
    pub hidden: usize,
    /// Learning rate (paper 0.01).
    pub learning_rate: f64,
    /// Exploration probability, uniform over legal moves (paper 0.1).
    pub epsilon: f64,
    /// History discount of the encoding (paper 0.9).
    pub beta: f64,
    /// `sgd` (paper) or `adam`.
    pub optimizer: OptimizerChoice,
    /// Clip each robot's gradient to this L2 norm (`null`: no clipping).
    pub grad_clip: Option<f64>,
    /// Added to the experiment seed for this learner's streams.
    pub seed_offset: u64,
    /// `sarsa` (paper) or `max`.
    pub td_target: TdTarget,
    /// Sample the scenario's failures while training (default: true for
    /// v2dn, false for vdn; `vdn` with `true` is the paper's VDN of Figs. 3-4).
    pub train_failures: Option<bool>,
    /// Log-sum-exp temperature `tau` of v2dn (paper 1; must be 1 for vdn).
    pub temperature: f64,
    /// Team reward of a step without capture (semantics.md: -1).
    pub step_reward: f64,
    /// Team reward of a capture (paper r_cap = 100).
    pub capture_reward: f64,
    /// `mean` or `half_sum`.
    pub loss: LossForm,
    /// Learning-curve CSV: one row per block of this many epochs (block means).
    pub curve_every: u64,
    /// Write the trained weights as an artifact (`weights.json`).
    pub save_weights: bool,
}

impl Default for LearnerParams {
    fn default() -> Self {
        LearnerParams {
            epochs: 30_000,
            hidden: 64,
            learning_rate: 0.01,
            epsilon: 0.1,
            beta: 0.9,
            optimizer: OptimizerChoice::Sgd,
            grad_clip: Some(10.0),
            seed_offset: 0,
            td_target: TdTarget::Sarsa,
            train_failures: None,
            temperature: 1.0,
            step_reward: -1.0,
            capture_reward: 100.0,
            loss: LossForm::Mean,
            curve_every: 100,
            save_weights: true,
        }
    }
}

/// The team mixer of a learner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TeamMixer {
    /// VDN: `sum_i Q_i`.
    Sum,
    /// V2DN: `tau log sum_i exp(Q_i / tau)`.
    LogSumExp {
        /// Temperature `tau > 0` (paper 1).
        temperature: f64,
    },
}

impl TeamMixer {
    /// `Q_tot` of `q`, writing `dQ_tot/dq_i` into `w` (`scratch` same length).
    pub fn mix(&self, q: &[f64], w: &mut [f64], scratch: &mut [f64]) -> f64 {
        match *self {
            TeamMixer::Sum => Mixer::Sum.mix(q, w),
            TeamMixer::LogSumExp { temperature } => {
                if temperature == 1.0 {
                    return Mixer::LogSumExp.mix(q, w);
                }
                for (s, &v) in scratch.iter_mut().zip(q) {
                    *s = v / temperature;
                }
                temperature * Mixer::LogSumExp.mix(scratch, w)
            }
        }
    }
}

/// `v2dn` or `vdn`.
pub struct LearnerAlgorithm {
    /// Parameters.
    pub params: LearnerParams,
    /// True for v2dn (log-sum-exp), false for vdn (sum).
    pub v2dn: bool,
}

impl LearnerAlgorithm {
    /// The mixer.
    pub fn mixer(&self) -> TeamMixer {
        if self.v2dn {
            TeamMixer::LogSumExp {
                temperature: self.params.temperature,
            }
        } else {
            TeamMixer::Sum
        }
    }
    /// Whether failures are sampled in training.
    pub fn train_failures(&self) -> bool {
        self.params.train_failures.unwrap_or(self.v2dn)
    }
}

impl Algorithm for LearnerAlgorithm {
    fn name(&self) -> &'static str {
        if self.v2dn {
            "v2dn"
        } else {
            "vdn"
        }
    }
    fn check(&self, s: &Scenario) -> Result<(), String> {
        let p = &self.params;
        let me = self.name();
        if p.hidden == 0 {
            return Err(format!("algorithm.{me}.hidden must be at least 1"));
        }
        if !(0.0..=1.0).contains(&p.epsilon) {
            return Err(format!("algorithm.{me}.epsilon must be in [0, 1]"));
        }
        if !(p.learning_rate > 0.0 && p.learning_rate.is_finite()) {
            return Err(format!("algorithm.{me}.learning_rate must be positive"));
        }
        if !(p.beta.is_finite() && p.beta >= 0.0) {
            return Err(format!("algorithm.{me}.beta must be >= 0"));
        }
        if !(p.temperature > 0.0 && p.temperature.is_finite()) {
            return Err(format!("algorithm.{me}.temperature must be positive"));
        }
        if !self.v2dn && p.temperature != 1.0 {
            return Err(
                "algorithm.vdn.temperature: the sum mixer has no temperature (v2dn only)".into(),
            );
        }
        if p.curve_every == 0 {
            return Err(format!("algorithm.{me}.curve_every must be at least 1"));
        }
        if s.num_robots() > 64 {
            return Err(format!("{me}: at most 64 robots"));
        }
        Ok(())
    }
    fn prepare(&self, s: &Scenario, ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        self.check(s).map_err(anyhow::Error::msg)?;
        let mut tr = Trainer::new(s, &self.params, self.mixer(), self.train_failures(), ctx);
        let log = tr.train();
        let paths_raw = greedy_paths(&tr.nets, self.params.beta, &s.graph, &s.starts, s.t_max);
        let mut extras = serde_json::Map::new();
        extras.insert("greedy_paths".into(), paths_to_json(s, &paths_raw));
        extras.insert("epochs".into(), self.params.epochs.into());
        let tail = log.tail_means();
        extras.insert(
            "final_mean_squared_td_error".into(),
            json_f64(tail.mean_squared_td_error),
        );
        extras.insert("final_return".into(), json_f64(tail.ret));
        extras.insert("train_failures".into(), self.train_failures().into());
        if self.v2dn {
            extras.insert("temperature".into(), json_f64(self.params.temperature));
        }
        let mut artifacts = vec![Artifact {
            file_name: "learning_curve.csv".into(),
            contents: log.curve_csv(self.params.curve_every).into_bytes(),
        }];
        if self.params.save_weights {
            let w = LearnerWeights::from_trainer(self.name(), &tr, s);
            artifacts.push(Artifact {
                file_name: "weights.json".into(),
                contents: serde_json::to_vec(&w)?,
            });
        }
        let mut paths = paths_raw;
        pad_paths(&mut paths, s.t_max);
        Ok(Prepared {
            policy: Policy::FixedPaths(paths),
            extras,
            artifacts,
        })
    }
}

fn json_f64(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x)
        .map(serde_json::Value::Number)
        .unwrap_or(serde_json::Value::Null)
}

/// Per-epoch training figures.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TrainingLog {
    /// Undiscounted team return of each epoch's episode.
    pub returns: Vec<f64>,
    /// Mean squared TD error of each epoch's episode (before its update).
    pub mean_squared_td_errors: Vec<f64>,
    /// Robot-steps (team members times steps) of each episode.
    pub robot_steps: Vec<u32>,
}

/// Means over the last tenth of training.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TailMeans {
    /// Mean return.
    pub ret: f64,
    /// Mean of the per-episode mean squared TD errors.
    pub mean_squared_td_error: f64,
}

impl TrainingLog {
    /// Means of the last `max(1, epochs / 10)` epochs (what
    /// `final_mean_squared_td_error` and `final_return` report).
    pub fn tail_means(&self) -> TailMeans {
        let n = self.returns.len();
        let k = (n / 10).max(1).min(n);
        if k == 0 {
            return TailMeans {
                ret: f64::NAN,
                mean_squared_td_error: f64::NAN,
            };
        }
        let mean = |v: &[f64]| v[n - k..].iter().sum::<f64>() / k as f64;
        TailMeans {
            ret: mean(&self.returns),
            mean_squared_td_error: mean(&self.mean_squared_td_errors),
        }
    }
    /// CSV `epoch,return,mean_squared_td_error`: block means over `every`
    /// epochs, `epoch` = the block's last epoch (1-based).
    pub fn curve_csv(&self, every: u64) -> String {
        let mut out = String::from("epoch,return,mean_squared_td_error\n");
        let every = every.max(1) as usize;
        let n = self.returns.len();
        let mut i = 0;
        while i < n {
            let j = (i + every).min(n);
            let m = (j - i) as f64;
            let r = self.returns[i..j].iter().sum::<f64>() / m;
            let e = self.mean_squared_td_errors[i..j].iter().sum::<f64>() / m;
            let _ = writeln!(out, "{j},{r},{e}");
            i = j;
        }
        out
    }
    /// Total robot-steps.
    pub fn total_robot_steps(&self) -> u64 {
        self.robot_steps.iter().map(|&x| x as u64).sum()
    }
}

/// One recorded episode: what the backward pass needs.
#[derive(Debug, Clone, Default)]
pub struct EpisodeRecord {
    /// `pos[i][k]`: robot `i`'s node at time `k` (`k = 0..=len[i]`).
    pub pos: Vec<Vec<NodeId>>,
    /// `len[i]`: number of transitions robot `i` takes part in (a prefix).
    pub len: Vec<usize>,
    /// `dest[i][k] = pos[i][k + 1]`: the action of transition `k`.
    pub dest: Vec<Vec<NodeId>>,
    /// `q[i][k]`: `Q_i(s_k, dest)` of the taken action.
    pub q: Vec<Vec<f64>>,
    /// `pre[i][k * hidden ..]`: hidden pre-activations of that pass.
    pub pre: Vec<Vec<f64>>,
    /// Reward of each transition.
    pub rewards: Vec<f64>,
    /// `Q_tot` of the greedy next actions of the team alive at the next
    /// transition (for `td_target: max`); `next_max[k]` bootstraps transition
    /// `k`; 0 when transition `k` is terminal.
    pub next_max: Vec<f64>,
    /// True if transition `k` ends the episode (capture or `t_max`).
    pub terminal: Vec<bool>,
}

impl EpisodeRecord {
    fn clear(&mut self, robots: usize) {
        self.pos.resize(robots, Vec::new());
        self.dest.resize(robots, Vec::new());
        self.q.resize(robots, Vec::new());
        self.pre.resize(robots, Vec::new());
        self.len.clear();
        self.len.resize(robots, 0);
        for v in [&mut self.pos, &mut self.dest] {
            v.iter_mut().for_each(Vec::clear);
        }
        for v in [&mut self.q, &mut self.pre] {
            v.iter_mut().for_each(Vec::clear);
        }
        self.rewards.clear();
        self.next_max.clear();
        self.terminal.clear();
    }
    /// Number of transitions `H` (with a non-empty team).
    pub fn steps(&self) -> usize {
        self.rewards.len()
    }
}

/// The trainer of one cell: networks, optimisers, scratch.
pub struct Trainer<'a> {
    s: &'a Scenario,
    p: &'a LearnerParams,
    mixer: TeamMixer,
    /// One network per robot.
    pub nets: Vec<Mlp>,
    opts: Vec<Optimizer>,
    failures: FailureSampler,
    seed: u64,
    cell_key: u64,
    /// The last episode (kept for tests).
    pub rec: EpisodeRecord,
    grad: Vec<f64>,
    dscratch: Vec<f64>,
    qbuf: Vec<f64>,
    wbuf: Vec<f64>,
    sbuf: Vec<f64>,
}

impl<'a> Trainer<'a> {
    /// Networks initialised from `Purpose::Setup` stream `i` (robot `i`).
    pub fn new(
        s: &'a Scenario,
        p: &'a LearnerParams,
        mixer: TeamMixer,
        train_failures: bool,
        ctx: &PrepareContext,
    ) -> Self {
        let n = s.num_nodes();
        let nr = s.num_robots();
        let seed = ctx.seed.wrapping_add(p.seed_offset);
        let nets: Vec<Mlp> = (0..nr)
            .map(|i| {
                let mut rng = stream(seed, ctx.cell_key, Purpose::Setup, i as u64);
                Mlp::new(2 * n, p.hidden, 1, &mut rng)
            })
            .collect();
        let kind = match p.optimizer {
            OptimizerChoice::Sgd => OptimizerKind::Sgd,
            OptimizerChoice::Adam => OptimizerKind::Adam,
        };
        let opts = nets
            .iter()
            .map(|m| Optimizer::new(kind, p.learning_rate, m.num_params()))
            .collect();
        let failure = if train_failures {
            s.failure.clone()
        } else {
            FailureModel::none(nr)
        };
        let np = nets.first().map_or(0, Mlp::num_params);
        Trainer {
            s,
            p,
            mixer,
            failures: FailureSampler::new(&failure),
            nets,
            opts,
            seed,
            cell_key: ctx.cell_key,
            rec: EpisodeRecord::default(),
            grad: vec![0.0; np],
            dscratch: Vec::new(),
            qbuf: vec![0.0; nr],
            wbuf: vec![0.0; nr],
            sbuf: vec![0.0; nr],
        }
    }

    /// Runs every epoch; returns the log.
    pub fn train(&mut self) -> TrainingLog {
        let mut log = TrainingLog::default();
        let e = self.p.epochs as usize;
        log.returns.reserve(e);
        log.mean_squared_td_errors.reserve(e);
        log.robot_steps.reserve(e);
        for epoch in 0..self.p.epochs {
            let mut rng = stream(self.seed, self.cell_key, Purpose::Training, epoch);
            self.sample_episode(&mut rng, self.p.epsilon);
            let ret: f64 = self.rec.rewards.iter().sum();
            let msq = self.update();
            log.returns.push(ret);
            log.mean_squared_td_errors.push(msq);
            log.robot_steps
                .push(self.rec.len.iter().sum::<usize>() as u32);
        }
        log
    }

    /// Q value of moving to `dest` from the history projection `z`, with the
    /// pre-activations left in `pre_out` if given.
    #[inline]
    fn q_value(net: &Mlp, z: &[f64], col: usize, pre_out: Option<&mut Vec<f64>>) -> f64 {
        let h = net.hidden();
        let prm = net.params();
        let w1 = &prm[col * h..(col + 1) * h];
        let b1_start = net.input() * h;
        let b1 = &prm[b1_start..b1_start + h];
        let w2 = &prm[b1_start + h..b1_start + 2 * h];
        let b2 = prm[b1_start + 2 * h];
        let mut acc = b2;
        match pre_out {
            None => {
                for u in 0..h {
                    let a = z[u] + w1[u] + b1[u];
                    if a > 0.0 {
                        acc += a * w2[u];
                    }
                }
            }
            Some(out) => {
                for u in 0..h {
                    let a = z[u] + w1[u] + b1[u];
                    out.push(a);
                    if a > 0.0 {
                        acc += a * w2[u];
                    }
                }
            }
        }
        acc
    }

    /// Greedy action (first maximum in closed-neighbourhood order) and its value.
    fn greedy(net: &Mlp, g: &Graph, n: usize, p: NodeId, z: &[f64]) -> (NodeId, f64) {
        let mut best = (p, f64::NEG_INFINITY);
        for &c in g.closed_neighbourhood(p) {
            let q = Self::q_value(net, z, n + c as usize, None);
            if q > best.1 {
                best = (c as NodeId, q);
            }
        }
        best
    }

    /// Samples one epsilon-greedy episode into `self.rec`.
    pub fn sample_episode(&mut self, rng: &mut ChaCha8Rng, epsilon: f64) {
        let s = self.s;
        let g = &*s.graph;
        let n = s.num_nodes();
        let nr = s.num_robots();
        let h = self.p.hidden;
        let beta = self.p.beta;
        let explore = Bernoulli::new(epsilon);
        let need_max = self.p.td_target == TdTarget::Max;
        let rec = &mut self.rec;
        rec.clear(nr);

        let mut targets: Vec<NodeId> = (0..s.target.count)
            .map(|_| sample_cdf(&s.target.start_cdf, unit_f64(rng)))
            .collect();
        let mut prev_targets = targets.clone();
        let mut sensors: Vec<NodeId> = Vec::new();
        let mut alive = self.failures.deploy(rng, &s.starts, &mut sensors);
        let mut pos: Vec<NodeId> = s.starts.clone();
        let mut prev = pos.clone();
        // t = 0 capture (node rule only): nothing to learn from
        targets.retain(|e| {
            !(sensors.contains(e) || (0..nr).any(|i| alive >> i & 1 == 1 && pos[i] == *e))
        });
        if targets.is_empty() {
            return;
        }
        let mut z: Vec<f64> = Vec::with_capacity(nr * h);
        for (i, &p0) in pos.iter().enumerate() {
            rec.pos[i].push(p0);
            z.extend_from_slice(self.nets[i].input_column(p0));
        }
        let mut sched = 0usize;
        let mut robots_buf = Vec::new();
        let mut choices = Vec::new();
        let mut maxq: Vec<f64> = Vec::with_capacity(nr);
        for t in 1..=s.t_max {
            if alive == 0 {
                break;
            }
            // 1. failures
            alive = self
                .failures
                .strike(t, rng, &mut sched, alive, &pos, &mut sensors);
            if alive == 0 {
                // the previous transition bootstraps from the empty team (0)
                if let Some(v) = rec.next_max.last_mut() {
                    *v = 0.0;
                }
                break;
            }
            // 2. target moves
            prev_targets.clear();
            prev_targets.extend_from_slice(&targets);
            match &s.target.motion {
                Motion::RandomWalk => {
                    for e in targets.iter_mut() {
                        let nb = g.closed_neighbourhood(*e);
                        *e = nb[below(rng, nb.len())] as NodeId;
                    }
                }
                Motion::Stationary => {}
                Motion::Matrix(rows) => {
                    for e in targets.iter_mut() {
                        let j = sample_cdf(&s.target.matrix_cdf[*e], unit_f64(rng));
                        *e = rows[*e][j].0;
                    }
                }
                Motion::ReactiveAdversarial => {
                    robots_buf.clear();
                    robots_buf.extend((0..nr).filter(|&i| alive >> i & 1 == 1).map(|i| pos[i]));
                    for e in targets.iter_mut() {
                        Motion::adversarial_choices(g, *e, &robots_buf, &mut choices);
                        *e = if choices.len() == 1 {
                            choices[0]
                        } else {
                            choices[below(rng, choices.len())]
                        };
                    }
                }
            }
            // 3. robots move, epsilon-greedy on their own history
            prev.copy_from_slice(&pos);
            maxq.clear();
            for i in 0..nr {
                if alive >> i & 1 == 0 {
                    continue;
                }
                let net = &self.nets[i];
                let zi = &z[i * h..(i + 1) * h];
                let nb = g.closed_neighbourhood(pos[i]);
                let random = explore.sample(rng);
                let dest = if random {
                    let d = nb[below(rng, nb.len())] as NodeId;
                    if need_max {
                        maxq.push(Self::greedy(net, g, n, pos[i], zi).1);
                    }
                    d
                } else {
                    let (d, q) = Self::greedy(net, g, n, pos[i], zi);
                    if need_max {
                        maxq.push(q);
                    }
                    d
                };
                let q = Self::q_value(net, zi, n + dest, Some(&mut rec.pre[i]));
                rec.q[i].push(q);
                rec.dest[i].push(dest);
                rec.len[i] += 1;
                pos[i] = dest;
            }
            if need_max {
                let m = maxq.len();
                let v = self
                    .mixer
                    .mix(&maxq, &mut self.wbuf[..m], &mut self.sbuf[..m]);
                if let Some(last) = rec.next_max.last_mut() {
                    *last = v;
                }
            }
            // advance the encodings of the robots that moved
            for i in 0..nr {
                if alive >> i & 1 == 1 {
                    rec.pos[i].push(pos[i]);
                    let col = self.nets[i].input_column(pos[i]);
                    for (zu, &w) in z[i * h..(i + 1) * h].iter_mut().zip(col) {
                        *zu = beta * *zu + w;
                    }
                }
            }
            // 4. capture
            let before = targets.len();
            let swap = s.capture == CaptureRule::NodeOrSwap;
            let mut j = targets.len();
            while j > 0 {
                j -= 1;
                let e = targets[j];
                let caught = sensors.contains(&e)
                    || (0..nr).any(|i| {
                        alive >> i & 1 == 1
                            && (pos[i] == e || (swap && prev[i] == e && pos[i] == prev_targets[j]))
                    });
                if caught {
                    targets.swap_remove(j);
                    prev_targets.swap_remove(j);
                }
            }
            let caught = before - targets.len();
            let r = if caught > 0 {
                self.p.capture_reward * caught as f64
            } else {
                self.p.step_reward
            };
            let terminal = targets.is_empty() || t == s.t_max;
            rec.rewards.push(r);
            rec.next_max.push(0.0);
            rec.terminal.push(terminal);
            if terminal {
                break;
            }
        }
    }

    /// Recomputes `q` and `pre` of the recorded episode with the current
    /// networks (same trajectory), through the encoder recursion.
    pub fn refresh_forward(&mut self) {
        let n = self.s.num_nodes();
        let h = self.p.hidden;
        let beta = self.p.beta;
        for i in 0..self.nets.len() {
            let net = &self.nets[i];
            let rec = &mut self.rec;
            rec.q[i].clear();
            rec.pre[i].clear();
            let mut z = net.input_column(rec.pos[i][0]).to_vec();
            for k in 0..rec.len[i] {
                let q = Self::q_value(net, &z, n + rec.dest[i][k], Some(&mut rec.pre[i]));
                rec.q[i].push(q);
                let col = net.input_column(rec.pos[i][k + 1]);
                for u in 0..h {
                    z[u] = beta * z[u] + col[u];
                }
            }
        }
    }

    /// `Q_tot(k)` and the weights of the team of transition `k` (robots with
    /// `len > k`, in index order), written into `w`.
    fn team_value(&mut self, k: usize) -> (f64, usize) {
        let rec = &self.rec;
        let mut m = 0;
        for i in 0..rec.len.len() {
            if rec.len[i] > k {
                self.qbuf[m] = rec.q[i][k];
                m += 1;
            }
        }
        let v = self
            .mixer
            .mix(&self.qbuf[..m], &mut self.wbuf[..m], &mut self.sbuf[..m]);
        (v, m)
    }

    /// TD targets `y_k` of the recorded episode (held constant).
    pub fn td_targets(&mut self) -> Vec<f64> {
        let hlen = self.rec.steps();
        let qtot: Vec<f64> = (0..hlen).map(|k| self.team_value(k).0).collect();
        (0..hlen)
            .map(|k| {
                let r = self.rec.rewards[k];
                if self.rec.terminal[k] {
                    r
                } else {
                    match self.p.td_target {
                        TdTarget::Sarsa => r + qtot.get(k + 1).copied().unwrap_or(0.0),
                        TdTarget::Max => r + self.rec.next_max[k],
                    }
                }
            })
            .collect()
    }

    /// The loss of the recorded episode for fixed targets `y` (from the stored `q`).
    pub fn loss(&mut self, y: &[f64]) -> f64 {
        let hlen = y.len();
        let sq: f64 = (0..hlen)
            .map(|k| (y[k] - self.team_value(k).0).powi(2))
            .sum();
        match self.p.loss {
            LossForm::Mean => sq / hlen.max(1) as f64,
            LossForm::HalfSum => 0.5 * sq,
        }
    }

    /// Gradient of [`Trainer::loss`] for robot `r`'s parameters, for fixed
    /// targets `y`, written into `grad` (length `num_params`).
    pub fn gradient(&mut self, r: usize, y: &[f64], grad: &mut [f64]) {
        grad.iter_mut().for_each(|g| *g = 0.0);
        let hlen = y.len();
        let l = self.rec.len[r];
        if l == 0 {
            return;
        }
        let n = self.s.num_nodes();
        let h = self.p.hidden;
        let scale = match self.p.loss {
            LossForm::Mean => 2.0 / hlen as f64,
            LossForm::HalfSum => 1.0,
        };
        // the robot's slot in each team is its rank among robots with len > k
        let mut dloc = std::mem::take(&mut self.dscratch);
        dloc.clear();
        dloc.resize(l * h, 0.0);
        let input = 2 * n;
        let b1o = input * h;
        let w2o = b1o + h;
        let b2o = w2o + h;
        for k in 0..l {
            let (qtot, _) = self.team_value(k);
            let slot = (0..r).filter(|&j| self.rec.len[j] > k).count();
            let go = -scale * (y[k] - qtot) * self.wbuf[slot];
            let prm = self.nets[r].params();
            let pre = &self.rec.pre[r][k * h..(k + 1) * h];
            grad[b2o] += go;
            let d = &mut dloc[k * h..(k + 1) * h];
            for u in 0..h {
                if pre[u] > 0.0 {
                    grad[w2o + u] += go * pre[u];
                    d[u] = go * prm[w2o + u];
                }
            }
            for u in 0..h {
                grad[b1o + u] += d[u];
            }
            let dc = (n + self.rec.dest[r][k]) * h;
            for u in 0..h {
                grad[dc + u] += d[u];
            }
        }
        // history columns: U_k = d_k + beta U_{k+1}; dW1[:, p_k] += U_k
        let beta = self.p.beta;
        let mut acc = vec![0.0; h];
        for k in (0..l).rev() {
            let d = &dloc[k * h..(k + 1) * h];
            for u in 0..h {
                acc[u] = d[u] + beta * acc[u];
            }
            let c = self.rec.pos[r][k] * h;
            for u in 0..h {
                grad[c + u] += acc[u];
            }
        }
        self.dscratch = dloc;
    }

    /// One update of every robot from the recorded episode; returns its mean
    /// squared TD error (0 for an episode without transitions).
    pub fn update(&mut self) -> f64 {
        let hlen = self.rec.steps();
        if hlen == 0 {
            return 0.0;
        }
        let y = self.td_targets();
        let msq = (0..hlen)
            .map(|k| (y[k] - self.team_value(k).0).powi(2))
            .sum::<f64>()
            / hlen as f64;
        let mut grad = std::mem::take(&mut self.grad);
        for r in 0..self.nets.len() {
            if self.rec.len[r] == 0 {
                continue;
            }
            self.gradient(r, &y, &mut grad);
            if let Some(c) = self.p.grad_clip {
                clip_grad_norm(&mut grad, c);
            }
            self.opts[r].step(self.nets[r].params_mut(), &grad);
        }
        self.grad = grad;
        msq
    }
}

/// Each robot's greedy path (`epsilon = 0`) from its start node, `t = 0..=t_max`
/// (ties: first maximum in closed-neighbourhood order, i.e. neighbours, then staying).
pub fn greedy_paths(
    nets: &[Mlp],
    beta: f64,
    g: &Graph,
    starts: &[NodeId],
    t_max: u32,
) -> Vec<Vec<NodeId>> {
    let n = g.num_nodes();
    nets.iter()
        .zip(starts)
        .map(|(net, &start)| {
            let mut p = start;
            let mut path = vec![p];
            let mut z = net.input_column(p).to_vec();
            for _ in 0..t_max {
                p = Trainer::greedy(net, g, n, p, &z).0;
                path.push(p);
                for (zu, &w) in z.iter_mut().zip(net.input_column(p)) {
                    *zu = beta * *zu + w;
                }
            }
            path
        })
        .collect()
}

/// The `weights.json` artifact of a trained learner (format `rmures-learner-weights/1`).
///
/// `robots[i]` is robot `i`'s flat [`Mlp`] parameter vector, layout of
/// [`crate::nn::mlp`]: `W1` (`2n x hidden`, column-major, columns
/// `0..n` = history nodes, `n..2n` = destination nodes, both in the order of
/// `node_labels`), `b1` (`hidden`), `W2` (`hidden`), `b2` (1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LearnerWeights {
    /// `rmures-learner-weights/1`.
    pub format: String,
    /// `v2dn` or `vdn`.
    pub algorithm: String,
    /// Graph name.
    pub graph: String,
    /// Node labels in index order.
    pub node_labels: Vec<serde_json::Value>,
    /// Encoding discount `beta`.
    pub beta: f64,
    /// Hidden units.
    pub hidden: usize,
    /// Log-sum-exp temperature (v2dn; 1 for vdn).
    pub temperature: f64,
    /// Training start nodes (labels), for reference.
    pub starts: Vec<serde_json::Value>,
    /// One flat parameter vector per robot.
    pub robots: Vec<Vec<f64>>,
}

/// Format tag of [`LearnerWeights`].
pub const WEIGHTS_FORMAT: &str = "rmures-learner-weights/1";

impl LearnerWeights {
    fn from_trainer(name: &str, tr: &Trainer<'_>, s: &Scenario) -> Self {
        let lab = |v: NodeId| serde_json::to_value(s.graph.label(v)).unwrap_or_default();
        LearnerWeights {
            format: WEIGHTS_FORMAT.into(),
            algorithm: name.into(),
            graph: s.graph.name().into(),
            node_labels: (0..s.num_nodes()).map(lab).collect(),
            beta: tr.p.beta,
            hidden: tr.p.hidden,
            temperature: match tr.mixer {
                TeamMixer::Sum => 1.0,
                TeamMixer::LogSumExp { temperature } => temperature,
            },
            starts: s.starts.iter().map(|&v| lab(v)).collect(),
            robots: tr.nets.iter().map(|m| m.params().to_vec()).collect(),
        }
    }

    /// Parses a `weights.json` artifact.
    pub fn from_json(text: &str) -> anyhow::Result<Self> {
        let w: LearnerWeights = serde_json::from_str(text).context("not a learner weights file")?;
        if w.format != WEIGHTS_FORMAT {
            bail!("weights format `{}`, expected `{WEIGHTS_FORMAT}`", w.format);
        }
        Ok(w)
    }

    /// The networks, checked against a graph of `n` nodes.
    pub fn networks(&self, n: usize) -> anyhow::Result<Vec<Mlp>> {
        let len = 2 * n * self.hidden + 2 * self.hidden + 1;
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
                let mut m = Mlp::zeros(2 * n, self.hidden, 1);
                m.params_mut().copy_from_slice(p);
                Ok(m)
            })
            .collect()
    }
}

/// The greedy paths (padded to `t_max + 1`) of trained weights on scenario
/// `s` (same graph, same node order, same robot count; start nodes, failure
/// and target models and `t_max` may differ): the policy `rmures eval` evaluates.
pub fn greedy_paths_from_weights(
    w: &LearnerWeights,
    s: &Scenario,
) -> anyhow::Result<Vec<Vec<NodeId>>> {
    let n = s.num_nodes();
    if w.node_labels.len() != n {
        bail!(
            "weights are for a graph of {} nodes (`{}`), the scenario's has {n}",
            w.node_labels.len(),
            w.graph
        );
    }
    for (v, l) in w.node_labels.iter().enumerate() {
        let here = serde_json::to_value(s.graph.label(v)).unwrap_or_default();
        if here != *l {
            bail!("node {v} is {l} in the weights but {here} in the scenario's graph");
        }
    }
    if w.robots.len() != s.num_robots() {
        bail!(
            "weights have {} robots, the scenario {}",
            w.robots.len(),
            s.num_robots()
        );
    }
    let nets = w.networks(n)?;
    let mut paths = greedy_paths(&nets, w.beta, &s.graph, &s.starts, s.t_max);
    pad_paths(&mut paths, s.t_max);
    Ok(paths)
}

/// Training throughput on MUSEUM (5 robots at depot 1, pre-deployment
/// `rho = 0.2`, paper target protocol): trains v2dn for `epochs` epochs and
/// reports the wall time and robot-steps per second (including backward).
pub fn bench_training(epochs: u64) -> anyhow::Result<String> {
    use crate::model::FailedRobots;
    let failure = FailureModel {
        predeployment: vec![0.2; 5],
        in_execution: ExecFailures::PerStep(vec![0.0; 5]),
        failed_robots: FailedRobots::Withdraw,
    };
    let s = crate::bench::museum_scenario(5, failure)?;
    let params = LearnerParams {
        epochs,
        ..LearnerParams::default()
    };
    let ctx = PrepareContext {
        seed: 1,
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let mut tr = Trainer::new(
        &s,
        &params,
        TeamMixer::LogSumExp { temperature: 1.0 },
        true,
        &ctx,
    );
    let log = tr.train();
    let secs = t0.elapsed().as_secs_f64();
    let steps = log.total_robot_steps();
    Ok(format!(
        "v2dn training, MUSEUM, 5 robots, pre-deployment 0.2, hidden {}, {epochs} epochs: {secs:.2} s, {steps} robot-steps, {:.3e} robot-steps/s (one core, forward + backward), final mean squared TD error {:.3}\n",
        params.hidden,
        steps as f64 / secs,
        log.tail_means().mean_squared_td_error
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::Graph;
    use crate::label::Label;
    use crate::model::{FailedRobots, TargetModel};
    use crate::nn::mlp::tests::{clear_kinks, derivative, fd_agrees, fd_step, rel_err};
    use proptest::prelude::*;
    use rand_core::SeedableRng;
    use std::sync::Arc;

    /// A random connected graph on `n` nodes: a random tree plus a few chords.
    fn random_graph(n: usize, rng: &mut ChaCha8Rng) -> Graph {
        let labels: Vec<Label> = (0..n).map(|i| Label::int(i as i64 + 1)).collect();
        let mut edges = Vec::new();
        for v in 1..n {
            let u = below(rng, v);
            edges.push((labels[u].clone(), labels[v].clone()));
        }
        for _ in 0..n / 2 {
            let (a, b) = (below(rng, n), below(rng, n));
            let e = (labels[a.min(b)].clone(), labels[a.max(b)].clone());
            if a != b
                && !edges
                    .iter()
                    .any(|x| *x == e || (x.1.clone(), x.0.clone()) == e)
            {
                edges.push(e);
            }
        }
        Graph::new("random", labels, &edges, None).unwrap()
    }

    /// Dense input `[s_k ; onehot(dest)]` of robot `r`'s transition `k`.
    fn dense_input(rec: &EpisodeRecord, r: usize, k: usize, n: usize, beta: f64) -> Vec<f64> {
        let mut x = vec![0.0; 2 * n];
        for &p in &rec.pos[r][..=k] {
            x[..n].iter_mut().for_each(|v| *v *= beta);
            x[p] += 1.0;
        }
        x[n + rec.dest[r][k]] = 1.0;
        x
    }

    /// The per-episode TD loss from scratch: dense forward passes on the
    /// explicit encodings, the mixer, fixed targets `y`.
    fn dense_loss(
        nets: &[Mlp],
        rec: &EpisodeRecord,
        mixer: TeamMixer,
        p: &LearnerParams,
        n: usize,
        y: &[f64],
    ) -> f64 {
        let mut sq = 0.0;
        for (k, &yk) in y.iter().enumerate() {
            let mut q = Vec::new();
            for (r, net) in nets.iter().enumerate() {
                if rec.len[r] > k {
                    let mut c = net.new_cache();
                    q.push(net.forward(&dense_input(rec, r, k, n, p.beta), &mut c)[0]);
                }
            }
            let mut w = vec![0.0; q.len()];
            let mut s = vec![0.0; q.len()];
            sq += (yk - mixer.mix(&q, &mut w, &mut s)).powi(2);
        }
        match p.loss {
            LossForm::Mean => sq / y.len() as f64,
            LossForm::HalfSum => 0.5 * sq,
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn check_gradient(
        n: usize,
        robots: usize,
        hidden: usize,
        beta: f64,
        v2dn: bool,
        temperature: f64,
        max_target: bool,
        half_sum: bool,
        seed: u64,
    ) -> Result<(), TestCaseError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let g = Arc::new(random_graph(n, &mut rng));
        let s = Scenario {
            graph: g,
            starts: vec![0; robots],
            target: TargetModel::new(vec![1.0 / n as f64; n], Motion::RandomWalk, 1),
            failure: FailureModel {
                predeployment: vec![0.2; robots],
                in_execution: ExecFailures::PerStep(vec![0.15; robots]),
                failed_robots: FailedRobots::Withdraw,
            },
            capture: CaptureRule::Node,
            t_max: 2 * n as u32,
        };
        let p = LearnerParams {
            hidden,
            beta,
            epsilon: 0.5,
            td_target: if max_target {
                TdTarget::Max
            } else {
                TdTarget::Sarsa
            },
            loss: if half_sum {
                LossForm::HalfSum
            } else {
                LossForm::Mean
            },
            ..LearnerParams::default()
        };
        let mixer = if v2dn {
            TeamMixer::LogSumExp { temperature }
        } else {
            TeamMixer::Sum
        };
        let ctx = PrepareContext {
            seed,
            cell_key: 3,
            ..Default::default()
        };
        let mut tr = Trainer::new(&s, &p, mixer, true, &ctx);
        // parameters uniform in [-1, 1] so that every unit is active somewhere
        for net in tr.nets.iter_mut() {
            for w in net.params_mut() {
                *w = 2.0 * unit_f64(&mut rng) - 1.0;
            }
        }
        tr.sample_episode(&mut rng, p.epsilon);
        prop_assume!(tr.rec.steps() > 0);
        let y = tr.td_targets();
        for r in 0..robots {
            let xs: Vec<Vec<f64>> = (0..tr.rec.len[r])
                .map(|k| dense_input(&tr.rec, r, k, n, beta))
                .collect();
            let xr: Vec<&[f64]> = xs.iter().map(Vec::as_slice).collect();
            prop_assume!(clear_kinks(&mut tr.nets[r], &xr));
        }
        tr.refresh_forward();
        let base = tr.loss(&y);
        let dense = dense_loss(&tr.nets, &tr.rec, mixer, &p, n, &y);
        prop_assert!(rel_err(base, dense) < 1e-10, "{base} vs {dense}");
        let mut grad = vec![0.0; tr.nets[0].num_params()];
        for r in 0..robots {
            tr.gradient(r, &y, &mut grad);
            let xs: Vec<Vec<f64>> = (0..tr.rec.len[r])
                .map(|k| dense_input(&tr.rec, r, k, n, beta))
                .collect();
            let xr: Vec<&[f64]> = xs.iter().map(Vec::as_slice).collect();
            let mut probe = tr.nets.clone();
            for (j, &a) in grad.iter().enumerate() {
                let p0 = tr.nets[r].params()[j];
                let h = fd_step(&tr.nets[r], j, &xr);
                let fd = derivative(p0, h, |v| {
                    probe[r].params_mut()[j] = v;
                    dense_loss(&probe, &tr.rec, mixer, &p, n, &y)
                });
                probe[r].params_mut()[j] = p0;
                prop_assert!(
                    fd_agrees(a, fd, base, h),
                    "robot {r} param {j}: {a} vs fd {fd} (loss {base}, step {h})"
                );
            }
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// The full per-episode TD loss (encoder recursion, mixer, fixed
        /// targets) against fourth-order central differences, every parameter.
        #[test]
        fn episode_loss_gradient_matches_finite_differences(
            n in 2usize..6,
            robots in 1usize..4,
            hidden in 1usize..6,
            beta in 0.0f64..0.95,
            v2dn in any::<bool>(),
            temperature in prop_oneof![Just(1.0), 0.5f64..20.0],
            max_target in any::<bool>(),
            half_sum in any::<bool>(),
            seed in any::<u64>(),
        ) {
            check_gradient(n, robots, hidden, beta, v2dn, temperature, max_target, half_sum, seed)?;
        }
    }
}
