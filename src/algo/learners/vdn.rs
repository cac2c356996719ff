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
//! own history, so it is a set of fixed paths
//! ([`HistoryEncoder::greedy_paths`]), evaluated exactly by the runner;
//! Monte Carlo steps the same policy as a controller ([`GreedyNets`]), which
//! test-time exploration (`evaluation.epsilon`) can wrap. The
//! weights are written as the learners' JSON artifact ([`LearnerWeights`]),
//! which `rmures eval` replays on another scenario of the same graph.
//!
//! The episodes come from the shared collector ([`super::episode`]: the
//! world's rules, one stream per epoch); the networks' forward and backward
//! passes go through the history encoder ([`super::encoder`]), so a step
//! costs `O(hidden)` per candidate action.

use super::checks;
use super::encoder::HistoryEncoder;
use super::episode::{Actor, EpisodeCollector, Rewards, Trajectory};
use super::greedy_policy::GreedyNets;
use super::training::{json_f64, TrainingLog};
use super::weights::LearnerWeights;
use crate::algo::algorithm::report_epochs;
use crate::algo::{Algorithm, ParamProblems, PrepareContext, Prepared};
use crate::graph::{Graph, NodeId};
use crate::model::{FailureModel, Scenario};
use crate::nn::{clip_grad_norm, Mlp, Optimizer, OptimizerKind, TeamMixer};
use crate::policy::{pad_paths, Policy};
use crate::rng::{below, stream, Bernoulli, Purpose};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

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
    pub optimizer: OptimizerKind,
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
            optimizer: OptimizerKind::Sgd,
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
    fn check_params(&self, pr: &mut ParamProblems) {
        let p = &self.params;
        checks::common(
            pr,
            p.hidden,
            p.learning_rate,
            p.beta,
            p.grad_clip,
            p.curve_every,
        );
        pr.within("epsilon", p.epsilon, 0.0, 1.0);
        pr.positive("temperature", p.temperature);
        if !self.v2dn && p.temperature != 1.0 {
            pr.push(
                "temperature",
                "the sum mixer has no temperature (v2dn only)",
            );
        }
    }
    fn check_scenario(&self, s: &Scenario, pr: &mut ParamProblems) {
        checks::team_size(s, pr);
    }
    fn prepare(&self, s: &Scenario, ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        let mut tr = Trainer::new(s, &self.params, self.mixer(), self.train_failures(), ctx);
        let log = tr.train();
        let paths_raw = tr.greedy_paths();
        let mut extras = log.extras(s, &paths_raw, self.params.epochs, self.train_failures());
        if self.v2dn {
            extras.insert("temperature".into(), json_f64(self.params.temperature));
        }
        let weights = self.params.save_weights.then(|| {
            LearnerWeights::new(self.name(), s, tr.encoder, tr.mixer.temperature(), &tr.nets)
        });
        let artifacts = log.artifacts(self.params.curve_every, weights.as_ref())?;
        let mut paths = paths_raw;
        pad_paths(&mut paths, s.t_max);
        // the same greedy policy, deciding from the robots' real histories
        // (what test-time exploration wraps); exact figures from its paths
        let greedy = GreedyNets::new(tr.nets, tr.encoder, s);
        Ok(Prepared {
            policy: Policy::Controller(Box::new(greedy)),
            extras,
            artifacts,
            exact_stand_in: Some(paths),
        })
    }
}

/// What the value-decomposition update needs of an episode besides its
/// [`Trajectory`]: the values and pre-activations of the taken actions.
#[derive(Debug, Clone, Default)]
pub struct EpisodeRecord {
    /// `q[i][k]`: `Q_i(s_k, dest)` of robot `i`'s action in transition `k`.
    pub q: Vec<Vec<f64>>,
    /// `pre[i][k * hidden ..]`: hidden pre-activations of that pass.
    pub pre: Vec<Vec<f64>>,
    /// `Q_tot` of the greedy next actions of the team alive at the next
    /// transition (for `td_target: max`); `next_max[k]` bootstraps transition
    /// `k`; 0 when transition `k` is terminal.
    pub next_max: Vec<f64>,
}

impl EpisodeRecord {
    fn clear(&mut self, robots: usize) {
        self.q.resize(robots, Vec::new());
        self.pre.resize(robots, Vec::new());
        for v in [&mut self.q, &mut self.pre] {
            v.iter_mut().for_each(Vec::clear);
        }
        self.next_max.clear();
    }
}

/// The epsilon-greedy decentralised actor of one episode: each robot
/// scores its moves on its own history encoding.
struct ValueActor<'t> {
    nets: &'t [Mlp],
    encoder: HistoryEncoder,
    graph: &'t Graph,
    explore: Bernoulli,
    need_max: bool,
    mixer: TeamMixer,
    rec: &'t mut EpisodeRecord,
    z: &'t mut Vec<f64>,
    maxq: &'t mut Vec<f64>,
    wbuf: &'t mut [f64],
    sbuf: &'t mut [f64],
}

impl Actor for ValueActor<'_> {
    fn begin(&mut self, starts: &[NodeId]) {
        self.z.clear();
        self.maxq.clear();
        for (net, &p0) in self.nets.iter().zip(starts) {
            self.encoder.start(net, p0, self.z);
        }
    }
    fn act(&mut self, i: usize, from: NodeId, rng: &mut ChaCha8Rng) -> NodeId {
        let net = &self.nets[i];
        let h = net.hidden();
        let zi = &self.z[i * h..(i + 1) * h];
        let dest = if self.explore.sample(rng) {
            let nb = self.graph.closed_neighbourhood(from);
            let d = nb[below(rng, nb.len())] as NodeId;
            if self.need_max {
                self.maxq
                    .push(self.encoder.greedy(net, self.graph, from, zi).1);
            }
            d
        } else {
            let (d, q) = self.encoder.greedy(net, self.graph, from, zi);
            if self.need_max {
                self.maxq.push(q);
            }
            d
        };
        let q = self
            .encoder
            .value(net, zi, dest, Some(&mut self.rec.pre[i]));
        self.rec.q[i].push(q);
        dest
    }
    fn moved(&mut self, alive: u64, pos: &[NodeId]) {
        if self.need_max {
            let m = self.maxq.len();
            let v = self
                .mixer
                .mix(self.maxq, &mut self.wbuf[..m], &mut self.sbuf[..m]);
            if let Some(last) = self.rec.next_max.last_mut() {
                *last = v;
            }
            self.maxq.clear();
        }
        for (i, net) in self.nets.iter().enumerate() {
            if alive >> i & 1 == 1 {
                let h = net.hidden();
                self.encoder
                    .advance(net, pos[i], &mut self.z[i * h..(i + 1) * h]);
            }
        }
    }
    fn transition(&mut self, _reward: f64, _terminal: bool) {
        self.rec.next_max.push(0.0);
    }
    fn team_lost(&mut self) {
        // the previous transition bootstraps from the empty team (0)
        if let Some(v) = self.rec.next_max.last_mut() {
            *v = 0.0;
        }
    }
}

/// The trainer of one cell: networks, optimisers, scratch.
pub struct Trainer<'a> {
    s: &'a Scenario,
    p: &'a LearnerParams,
    mixer: TeamMixer,
    encoder: HistoryEncoder,
    /// One network per robot.
    pub nets: Vec<Mlp>,
    opts: Vec<Optimizer>,
    collector: EpisodeCollector,
    seed: u64,
    cell_key: u64,
    progress: Option<&'a (dyn Fn(u64, u64) + Sync)>,
    /// The last episode's values (kept for tests).
    pub rec: EpisodeRecord,
    grad: Vec<f64>,
    go: Vec<f64>,
    dscratch: Vec<f64>,
    z: Vec<f64>,
    maxq: Vec<f64>,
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
        ctx: &PrepareContext<'a>,
    ) -> Self {
        let encoder = HistoryEncoder {
            n: s.num_nodes(),
            beta: p.beta,
        };
        let nr = s.num_robots();
        let seed = ctx.seed.wrapping_add(p.seed_offset);
        let nets: Vec<Mlp> = (0..nr)
            .map(|i| {
                let mut rng = stream(seed, ctx.cell_key, Purpose::Setup, i as u64);
                Mlp::new(encoder.input_len(), p.hidden, 1, &mut rng)
            })
            .collect();
        let opts = nets
            .iter()
            .map(|m| Optimizer::new(p.optimizer, p.learning_rate, m.num_params()))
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
            encoder,
            collector: EpisodeCollector::new(s, &failure),
            nets,
            opts,
            seed,
            cell_key: ctx.cell_key,
            progress: ctx.progress,
            rec: EpisodeRecord::default(),
            grad: vec![0.0; np],
            go: Vec::new(),
            dscratch: Vec::new(),
            z: Vec::with_capacity(nr * p.hidden),
            maxq: Vec::with_capacity(nr),
            qbuf: vec![0.0; nr],
            wbuf: vec![0.0; nr],
            sbuf: vec![0.0; nr],
        }
    }

    /// The last episode's trajectory.
    pub fn traj(&self) -> &Trajectory {
        &self.collector.traj
    }

    /// Runs every epoch; returns the log.
    pub fn train(&mut self) -> TrainingLog {
        let mut log = TrainingLog::new("mean_squared_td_error", self.p.epochs);
        for epoch in 0..self.p.epochs {
            let mut rng = stream(self.seed, self.cell_key, Purpose::Training, epoch);
            self.sample_episode(&mut rng, self.p.epsilon);
            let ret = self.traj().ret();
            let msq = self.update();
            log.push(ret, msq, self.traj().robot_steps());
            report_epochs(self.progress, epoch + 1, self.p.epochs);
        }
        log
    }

    /// Each robot's greedy path (`epsilon = 0`) from its start node, `t = 0..=t_max`.
    pub fn greedy_paths(&self) -> Vec<Vec<NodeId>> {
        let s = self.s;
        self.encoder
            .greedy_paths(&self.nets, &s.graph, &s.starts, s.t_max)
    }

    /// Samples one epsilon-greedy episode (trajectory and values).
    pub fn sample_episode(&mut self, rng: &mut ChaCha8Rng, epsilon: f64) {
        let nr = self.s.num_robots();
        self.rec.clear(nr);
        let mut actor = ValueActor {
            nets: &self.nets,
            encoder: self.encoder,
            graph: &self.s.graph,
            explore: Bernoulli::new(epsilon),
            need_max: self.p.td_target == TdTarget::Max,
            mixer: self.mixer,
            rec: &mut self.rec,
            z: &mut self.z,
            maxq: &mut self.maxq,
            wbuf: &mut self.wbuf,
            sbuf: &mut self.sbuf,
        };
        let rewards = Rewards {
            step: self.p.step_reward,
            capture: self.p.capture_reward,
        };
        self.collector.collect(self.s, rewards, rng, &mut actor);
    }

    /// Recomputes `q` and `pre` of the recorded episode with the current
    /// networks (same trajectory), through the encoder.
    pub fn refresh_forward(&mut self) {
        let traj = &self.collector.traj;
        let mut z = Vec::new();
        for (i, net) in self.nets.iter().enumerate() {
            let (q, pre) = (&mut self.rec.q[i], &mut self.rec.pre[i]);
            q.clear();
            pre.clear();
            z.clear();
            self.encoder.start(net, traj.pos[i][0], &mut z);
            for k in 0..traj.len[i] {
                q.push(self.encoder.value(net, &z, traj.dest(i, k), Some(pre)));
                self.encoder.advance(net, traj.pos[i][k + 1], &mut z);
            }
        }
    }

    /// `Q_tot(k)` and the weights of the team of transition `k` (robots with
    /// `len > k`, in index order), written into `wbuf`.
    fn team_value(&mut self, k: usize) -> (f64, usize) {
        let len = &self.collector.traj.len;
        let mut m = 0;
        for (i, &l) in len.iter().enumerate() {
            if l > k {
                self.qbuf[m] = self.rec.q[i][k];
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
        let hlen = self.traj().steps();
        let qtot: Vec<f64> = (0..hlen).map(|k| self.team_value(k).0).collect();
        let traj = &self.collector.traj;
        (0..hlen)
            .map(|k| {
                let r = traj.rewards[k];
                if traj.terminal[k] {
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
        let l = self.collector.traj.len[r];
        if l == 0 {
            return;
        }
        let scale = match self.p.loss {
            LossForm::Mean => 2.0 / y.len() as f64,
            LossForm::HalfSum => 1.0,
        };
        // dLoss/dQ_r of each transition: the robot's slot in each team is its
        // rank among robots with len > k
        let mut go = std::mem::take(&mut self.go);
        go.clear();
        for (k, &yk) in y.iter().enumerate().take(l) {
            let (qtot, _) = self.team_value(k);
            let slot = (0..r).filter(|&j| self.collector.traj.len[j] > k).count();
            go.push(-scale * (yk - qtot) * self.wbuf[slot]);
        }
        self.encoder.backward(
            &self.nets[r],
            &self.collector.traj.pos[r],
            &self.rec.pre[r],
            &go,
            grad,
            &mut self.dscratch,
        );
        self.go = go;
    }

    /// One update of every robot from the recorded episode; returns its mean
    /// squared TD error (0 for an episode without transitions).
    pub fn update(&mut self) -> f64 {
        let hlen = self.traj().steps();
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
            if self.collector.traj.len[r] == 0 {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::learners::test_util;
    use crate::nn::mlp::tests::{clear_kinks, derivative, fd_agrees, fd_step, rel_err};
    use crate::rng::unit_f64;
    use proptest::prelude::*;
    use rand_core::SeedableRng;

    /// Dense input `[s_k ; onehot(dest)]` of robot `r`'s transition `k`.
    fn dense_input(traj: &Trajectory, r: usize, k: usize, n: usize, beta: f64) -> Vec<f64> {
        test_util::dense_input(traj, r, k, traj.dest(r, k), n, beta)
    }

    /// The per-episode TD loss from scratch: dense forward passes on the
    /// explicit encodings, the mixer, fixed targets `y`.
    fn dense_loss(
        nets: &[Mlp],
        traj: &Trajectory,
        mixer: TeamMixer,
        p: &LearnerParams,
        n: usize,
        y: &[f64],
    ) -> f64 {
        let mut sq = 0.0;
        for (k, &yk) in y.iter().enumerate() {
            let mut q = Vec::new();
            for (r, net) in nets.iter().enumerate() {
                if traj.len[r] > k {
                    let mut c = net.new_cache();
                    q.push(net.forward(&dense_input(traj, r, k, n, p.beta), &mut c)[0]);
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
        let s = test_util::random_scenario(n, robots, 0.15, &mut rng);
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
        prop_assume!(tr.traj().steps() > 0);
        let y = tr.td_targets();
        for r in 0..robots {
            let xs: Vec<Vec<f64>> = (0..tr.traj().len[r])
                .map(|k| dense_input(tr.traj(), r, k, n, beta))
                .collect();
            let xr: Vec<&[f64]> = xs.iter().map(Vec::as_slice).collect();
            prop_assume!(clear_kinks(&mut tr.nets[r], &xr));
        }
        tr.refresh_forward();
        let base = tr.loss(&y);
        let dense = dense_loss(&tr.nets, tr.traj(), mixer, &p, n, &y);
        prop_assert!(rel_err(base, dense) < 1e-10, "{base} vs {dense}");
        let mut grad = vec![0.0; tr.nets[0].num_params()];
        for r in 0..robots {
            tr.gradient(r, &y, &mut grad);
            let xs: Vec<Vec<f64>> = (0..tr.traj().len[r])
                .map(|k| dense_input(tr.traj(), r, k, n, beta))
                .collect();
            let xr: Vec<&[f64]> = xs.iter().map(Vec::as_slice).collect();
            let mut probe = tr.nets.clone();
            for (j, &a) in grad.iter().enumerate() {
                let p0 = tr.nets[r].params()[j];
                let h = fd_step(&tr.nets[r], j, &xr);
                let fd = derivative(p0, h, |v| {
                    probe[r].params_mut()[j] = v;
                    dense_loss(&probe, tr.traj(), mixer, &p, n, &y)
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
