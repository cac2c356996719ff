//! The categorical (C51) value learner that `pd_fac` and `drl_searcher`
//! share (baselines.md sections 4-5): per-robot distributions over the
//! cost-to-go, double-DQN targets, replay, Polyak target networks.
//!
//! Each robot `i` owns a network `2n -> hidden -> atoms` on the history
//! encoding ([`super::encoder`]) whose softmax is `p_i(z | s_i, a)`, the
//! distribution of the steps until capture ([`super::distribution`]: 51
//! atoms on `[1, 2n]` by default). Robots act to minimise `E[Z]`,
//! epsilon-greedily in training (no failures by default, as the paper
//! trains every baseline but V2DN), greedily at test time (fixed paths,
//! evaluated exactly). After each episode one batch of transitions from the
//! replay buffer ([`super::replay`]) updates every network by the
//! cross-entropy between a projected target and the prediction:
//!
//! - [`Mixing::Mixture`] (`pd_fac`): the team's distribution is the mixture
//!   `p_tot = sum_i w_i p_i(s_i, a_i)`, `w_i = 1 / |acting team|`, and its
//!   target the projection of `1 + Z'` under the mixture of the next team's
//!   target-network distributions at their double-DQN actions (each robot's
//!   online network picks `argmin E[Z]`, its target network evaluates it);
//!   `1` alone at a capture. One loss per transition. Any expected utility
//!   is linear in the mixture, so the team's greedy joint action is the
//!   robots' individual greedy actions (IGM; tested).
//! - [`Mixing::Independent`] (`drl_searcher`): every robot is its own C51
//!   learner on its own cost `1 + recency` (the recency penalty
//!   `sum_{m >= 1} decay^m [its new node was its node m steps before]`,
//!   baselines.md section 5, when switched on). One loss per robot.
//!
//! A `t_max` cut-off is not a capture and bootstraps from the state it
//! reaches; a robot (or team) that has failed will catch nothing, so its
//! target is all mass at `v_max`.

use super::checks;
use super::distribution::{cross_entropy, mixture, mixture_logit_gradient, HeadScratch, Support};
use super::encoder::HistoryEncoder;
use super::episode::{Actor, EpisodeCollector, Rewards, Trajectory};
use super::greedy_policy::GreedyNets;
use super::replay::Replay;
use super::training::TrainingLog;
use super::weights::LearnerWeights;
use crate::algo::algorithm::report_epochs;
use crate::algo::PrepareContext;
use crate::algo::{Algorithm, ParamProblems, Prepared};
use crate::graph::{Graph, NodeId};
use crate::model::{FailureModel, Scenario};
use crate::nn::head_estimate::HeadEstimate;
use crate::nn::{clip_grad_norm, Mlp, Optimizer, OptimizerKind};
use crate::policy::{pad_paths, Policy};
use crate::rng::{below, stream, unit_f64, Purpose};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// How the robots' distributions make the loss.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mixing {
    /// One team distribution, the mixture of the acting robots' (PD-FAC).
    Mixture,
    /// Independent learners, each on its own cost (DRL-Searcher).
    Independent,
}

/// A trained model: the networks, their encoding and support, the log.
#[derive(Debug, Clone)]
pub struct TrainedHeads {
    /// One network per robot.
    pub nets: Vec<Mlp>,
    /// Their encoding.
    pub encoder: HistoryEncoder,
    /// Their support.
    pub support: Support,
    /// The training log (metric: the batch's mean cross-entropy).
    pub log: TrainingLog,
}

/// Robots act epsilon-greedily on `E[Z]` during training.
struct EpsGreedy<'t> {
    nets: &'t [Mlp],
    /// The networks' `f32` heads where the CPU runs them.
    ests: Option<&'t [HeadEstimate<'t>]>,
    encoder: HistoryEncoder,
    support: Support,
    graph: &'t Graph,
    epsilon: f64,
    z: &'t mut Vec<f64>,
    sc: &'t mut HeadScratch,
}

impl Actor for EpsGreedy<'_> {
    fn begin(&mut self, starts: &[NodeId]) {
        self.z.clear();
        for (net, &p0) in self.nets.iter().zip(starts) {
            self.encoder.start(net, p0, self.z);
        }
    }
    fn act(&mut self, i: usize, from: NodeId, rng: &mut ChaCha8Rng) -> NodeId {
        let moves = self.graph.closed_neighbourhood(from);
        if unit_f64(rng) < self.epsilon {
            return moves[below(rng, moves.len())] as NodeId;
        }
        let net = &self.nets[i];
        let h = net.hidden();
        let zi = &self.z[i * h..(i + 1) * h];
        match self.ests {
            Some(ests) => self.support.greedy_estimated(
                &self.encoder,
                &ests[i],
                self.graph,
                from,
                zi,
                self.sc,
            ),
            None => self
                .support
                .greedy(&self.encoder, net, self.graph, from, zi, self.sc),
        }
    }
    fn moved(&mut self, alive: u64, pos: &[NodeId]) {
        for (i, net) in self.nets.iter().enumerate() {
            if alive >> i & 1 == 1 {
                let h = net.hidden();
                self.encoder
                    .advance(net, pos[i], &mut self.z[i * h..(i + 1) * h]);
            }
        }
    }
}

/// A transition in the replay buffer: an episode and a step of it.
pub type Item = (Arc<Trajectory>, usize);

/// One acting robot's prediction at a transition.
struct Prediction {
    robot: usize,
    probs: Vec<f64>,
    pre: Vec<f64>,
}

/// The trainer of one cell.
pub struct CategoricalTrainer<'a, K: Kind> {
    s: &'a Scenario,
    c: &'a CategoricalParams<K>,
    /// The encoding.
    pub encoder: HistoryEncoder,
    /// The support.
    pub support: Support,
    /// One online network per robot.
    pub nets: Vec<Mlp>,
    /// Their Polyak-averaged copies.
    pub targets: Vec<Mlp>,
    opts: Vec<Optimizer>,
    collector: EpisodeCollector,
    replay: Replay<Item>,
    seed: u64,
    key: u64,
    progress: Option<&'a (dyn Fn(u64, u64) + Sync)>,
    z: Vec<f64>,
    sc: HeadScratch,
    /// The update's gradient buffers, kept between updates: allocated
    /// afresh, half a MiB per update went back to the system and was
    /// faulted in again each time (7 s of system time in a paper-scale
    /// PD-FAC training).
    grads: Vec<Vec<f64>>,
}

impl<'a, K: Kind> CategoricalTrainer<'a, K> {
    /// Networks from `Purpose::Setup` stream `i` (robot `i`); targets
    /// start as copies. `key` is the training streams' coordinate
    /// ([`PrepareContext::trained`]).
    pub fn new(
        s: &'a Scenario,
        c: &'a CategoricalParams<K>,
        ctx: &PrepareContext<'a>,
        key: u64,
    ) -> Self {
        let encoder = HistoryEncoder {
            n: s.num_nodes(),
            beta: c.beta,
        };
        let support = c.support(s.num_nodes());
        let seed = ctx.seed.wrapping_add(c.seed_offset);
        let nets: Vec<Mlp> = (0..s.num_robots())
            .map(|i| {
                let mut rng = stream(seed, key, Purpose::Setup, i as u64);
                Mlp::new(encoder.input_len(), c.hidden, c.atoms, &mut rng)
            })
            .collect();
        let failure = if c.train_failures {
            s.failure.clone()
        } else {
            FailureModel::none(s.num_robots())
        };
        CategoricalTrainer {
            s,
            c,
            encoder,
            support,
            opts: nets
                .iter()
                .map(|m| Optimizer::new(c.optimizer, c.learning_rate, m.num_params()))
                .collect(),
            targets: nets.clone(),
            nets,
            collector: EpisodeCollector::new(s, &failure),
            replay: Replay::new(c.replay_capacity),
            seed,
            key,
            progress: ctx.progress,
            z: Vec::new(),
            sc: HeadScratch::default(),
            grads: Vec::new(),
        }
    }

    /// Runs every epoch and returns the trained model.
    pub fn train(mut self) -> TrainedHeads {
        let mut log = TrainingLog::new("mean_cross_entropy", self.c.epochs);
        let mut picks = Vec::new();
        for epoch in 0..self.c.epochs {
            let mut rng = stream(self.seed, self.key, Purpose::Training, epoch);
            self.sample_episode(&mut rng);
            let traj = Arc::new(self.collector.traj.clone());
            for k in 0..traj.steps() {
                self.replay.push((traj.clone(), k));
            }
            let mut loss = 0.0;
            if self.replay.len() >= self.c.warmup.max(1) {
                self.replay
                    .sample_indices(&mut rng, self.c.batch, &mut picks);
                let batch: Vec<Item> = picks.iter().map(|&i| self.replay.get(i).clone()).collect();
                loss = self.update(&batch);
            }
            log.push(traj.ret(), loss, traj.robot_steps());
            report_epochs(self.progress, epoch + 1, self.c.epochs);
        }
        TrainedHeads {
            nets: self.nets,
            encoder: self.encoder,
            support: self.support,
            log,
        }
    }

    /// Samples one epsilon-greedy episode into the collector.
    pub fn sample_episode(&mut self, rng: &mut ChaCha8Rng) {
        let ests: Option<Vec<HeadEstimate>> = self.nets.iter().map(HeadEstimate::new).collect();
        let mut actor = EpsGreedy {
            nets: &self.nets,
            ests: ests.as_deref(),
            encoder: self.encoder,
            support: self.support,
            graph: &self.s.graph,
            epsilon: self.c.epsilon,
            z: &mut self.z,
            sc: &mut self.sc,
        };
        let rewards = Rewards {
            step: -1.0,
            capture: 100.0,
        };
        self.collector.collect(self.s, rewards, rng, &mut actor);
    }

    /// The last sampled episode.
    pub fn last_episode(&self) -> &Trajectory {
        &self.collector.traj
    }

    /// Robot `i`'s distribution for moving to `dest` after history `path`,
    /// under `net` (its online or target network).
    fn predict(&self, net: &Mlp, path: &[NodeId], dest: NodeId, sc: &mut HeadScratch) -> f64 {
        let mut z = Vec::with_capacity(net.hidden());
        self.encoder.project_path(net, path, &mut z);
        self.support.predict(&self.encoder, net, &z, dest, sc)
    }

    /// Every robot's online history projection at transition `k` (its path
    /// up to step `k`; empty for a robot that does not act then): computed
    /// once per transition and shared by its prediction and its next
    /// distribution ([`HistoryEncoder::advance`] performs the same
    /// operations as projecting the longer path from scratch).
    fn online_projections(&self, traj: &Trajectory, k: usize) -> Vec<Vec<f64>> {
        (0..traj.len.len())
            .map(|i| {
                let mut z = Vec::new();
                if traj.len[i] > k {
                    self.encoder
                        .project_path(&self.nets[i], &traj.pos[i][..=k], &mut z);
                }
                z
            })
            .collect()
    }

    /// Robot `i`'s double-DQN next distribution after transition `k` (at
    /// the end of its path up to step `k + 1`; `zk` its online projection
    /// at step `k`): its online network picks the move of least `E[Z]`, its
    /// target network gives that move's distribution (into `out`).
    #[allow(clippy::too_many_arguments)]
    fn next_distribution(
        &self,
        traj: &Trajectory,
        i: usize,
        k: usize,
        zk: &[f64],
        est: Option<&HeadEstimate>,
        sc: &mut HeadScratch,
        out: &mut Vec<f64>,
    ) {
        let path = &traj.pos[i][..=k + 1];
        let from = path[k + 1];
        let mut z = zk.to_vec();
        self.encoder.advance(&self.nets[i], from, &mut z);
        let g = &self.s.graph;
        let a = match est {
            Some(est) => self
                .support
                .greedy_estimated(&self.encoder, est, g, from, &z, sc),
            None => self
                .support
                .greedy(&self.encoder, &self.nets[i], g, from, &z, sc),
        };
        self.predict(&self.targets[i], path, a, sc);
        out.clear();
        out.extend_from_slice(&sc.probs);
    }

    /// Robot `i`'s cost of transition `k`: 1, plus the recency penalty if on.
    pub fn cost(&self, traj: &Trajectory, i: usize, k: usize) -> f64 {
        let Some(decay) = self.c.recency_decay() else {
            return 1.0;
        };
        let path = &traj.pos[i];
        let new = path[k + 1];
        let mut pen = 0.0;
        let mut w = 1.0;
        for m in 1..=k + 1 {
            w *= decay;
            if path[k + 1 - m] == new {
                pen += w;
            }
        }
        1.0 + pen
    }

    /// The robots acting in transition `k`.
    fn acting(traj: &Trajectory, k: usize) -> Vec<usize> {
        (0..traj.len.len()).filter(|&i| traj.len[i] > k).collect()
    }

    /// The projected targets of transition `k`: one (the team's) for
    /// [`Mixing::Mixture`], one per acting robot (in robot order) for
    /// [`Mixing::Independent`].
    pub fn targets_of(&self, traj: &Trajectory, k: usize) -> Vec<Vec<f64>> {
        self.targets_with(traj, k, &self.online_projections(traj, k), None)
    }

    /// [`CategoricalTrainer::targets_of`] from the transition's online
    /// projections ([`CategoricalTrainer::online_projections`]).
    /// `ests`: the online networks' `f32` heads, if any, for the greedy moves.
    fn targets_with(
        &self,
        traj: &Trajectory,
        k: usize,
        zs: &[Vec<f64>],
        ests: Option<&[HeadEstimate]>,
    ) -> Vec<Vec<f64>> {
        let est = |i: usize| ests.map(|e| &e[i]);
        let atoms = self.support.atoms;
        let at_v_max = || {
            let mut m = vec![0.0; atoms];
            self.support.add_projected(self.support.v_max, 1.0, &mut m);
            m
        };
        let captured = traj.captured[k];
        let cut_off = traj.terminal[k] && !captured;
        // who bootstraps: the team acting next, or at a t_max cut-off the
        // team that just acted (from where it stands)
        let next_team = |i: usize| {
            if cut_off {
                traj.len[i] > k
            } else {
                traj.len[i] > k + 1
            }
        };
        let mut next = Vec::new();
        let mut sc = HeadScratch::default();
        let mut m = vec![0.0; atoms];
        match K::MIXING {
            Mixing::Mixture => {
                if captured {
                    self.support.bellman_target(1.0, true, &[], &mut m);
                    return vec![m];
                }
                let team: Vec<usize> = (0..traj.len.len()).filter(|&i| next_team(i)).collect();
                if team.is_empty() {
                    return vec![at_v_max()];
                }
                let w = 1.0 / team.len() as f64;
                let mut mix = vec![0.0; atoms];
                for &j in &team {
                    self.next_distribution(traj, j, k, &zs[j], est(j), &mut sc, &mut next);
                    mix.iter_mut().zip(&next).for_each(|(x, &p)| *x += w * p);
                }
                self.support.bellman_target(1.0, false, &mix, &mut m);
                vec![m]
            }
            Mixing::Independent => Self::acting(traj, k)
                .into_iter()
                .map(|i| {
                    let cost = self.cost(traj, i, k);
                    if captured {
                        self.support.bellman_target(cost, true, &[], &mut m);
                    } else if !next_team(i) {
                        return at_v_max();
                    } else {
                        self.next_distribution(traj, i, k, &zs[i], est(i), &mut sc, &mut next);
                        self.support.bellman_target(cost, false, &next, &mut m);
                    }
                    m.clone()
                })
                .collect(),
        }
    }

    /// Every acting robot's online prediction at transition `k`, from the
    /// transition's online projections.
    fn predictions(&self, traj: &Trajectory, k: usize, zs: &[Vec<f64>]) -> Vec<Prediction> {
        let mut sc = HeadScratch::default();
        Self::acting(traj, k)
            .into_iter()
            .map(|i| {
                self.support.predict(
                    &self.encoder,
                    &self.nets[i],
                    &zs[i],
                    traj.dest(i, k),
                    &mut sc,
                );
                Prediction {
                    robot: i,
                    probs: sc.probs.clone(),
                    pre: sc.pre.clone(),
                }
            })
            .collect()
    }

    /// The batch's mean cross-entropy for fixed targets `m` (one entry per
    /// item, as [`CategoricalTrainer::targets_of`] gives).
    pub fn loss(&self, batch: &[Item], m: &[Vec<Vec<f64>>]) -> f64 {
        let mut total = 0.0;
        for ((traj, k), mk) in batch.iter().zip(m) {
            let preds = self.predictions(traj, *k, &self.online_projections(traj, *k));
            total += self.item_loss(&preds, mk, None);
        }
        total / batch.len() as f64
    }

    /// One transition's loss from its predictions; with `grads`, also each
    /// prediction's logit gradient (scaled by `scale`).
    fn item_loss(
        &self,
        preds: &[Prediction],
        m: &[Vec<f64>],
        mut grads: Option<(&mut Vec<Vec<f64>>, f64)>,
    ) -> f64 {
        let atoms = self.support.atoms;
        match K::MIXING {
            Mixing::Mixture => {
                let w = vec![1.0 / preds.len() as f64; preds.len()];
                let dists: Vec<&[f64]> = preds.iter().map(|p| p.probs.as_slice()).collect();
                let mut mix = vec![0.0; atoms];
                mixture(&w, &dists, &mut mix);
                if let Some((g, scale)) = grads.as_mut() {
                    for (p, gp) in preds.iter().zip(g.iter_mut()) {
                        gp.resize(atoms, 0.0);
                        mixture_logit_gradient(&m[0], &mix, &p.probs, w[0] * *scale, gp);
                    }
                }
                cross_entropy(&m[0], &mix)
            }
            Mixing::Independent => {
                if let Some((g, scale)) = grads.as_mut() {
                    for ((p, mi), gp) in preds.iter().zip(m).zip(g.iter_mut()) {
                        gp.clear();
                        gp.extend(p.probs.iter().zip(mi).map(|(&q, &t)| *scale * (q - t)));
                    }
                }
                preds
                    .iter()
                    .zip(m)
                    .map(|(p, mi)| cross_entropy(mi, &p.probs))
                    .sum()
            }
        }
    }

    /// The gradient of [`CategoricalTrainer::loss`] for every robot's
    /// network (`grads[i]`, zeroed first); returns the loss.
    pub fn gradients(&self, batch: &[Item], m: &[Vec<Vec<f64>>], grads: &mut [Vec<f64>]) -> f64 {
        let zs: Vec<Vec<Vec<f64>>> = batch
            .iter()
            .map(|(t, k)| self.online_projections(t, *k))
            .collect();
        self.gradients_with(batch, m, &zs, grads)
    }

    /// [`CategoricalTrainer::gradients`] from each item's online
    /// projections ([`CategoricalTrainer::online_projections`]).
    fn gradients_with(
        &self,
        batch: &[Item],
        m: &[Vec<Vec<f64>>],
        zs: &[Vec<Vec<f64>>],
        grads: &mut [Vec<f64>],
    ) -> f64 {
        grads
            .iter_mut()
            .for_each(|g| g.iter_mut().for_each(|x| *x = 0.0));
        let scale = 1.0 / batch.len() as f64;
        let mut total = 0.0;
        let mut go: Vec<Vec<f64>> = Vec::new();
        let mut dpre = Vec::new();
        for (((traj, k), mk), zk) in batch.iter().zip(m).zip(zs) {
            let k = *k;
            let preds = self.predictions(traj, k, zk);
            go.resize(preds.len(), Vec::new());
            total += self.item_loss(&preds, mk, Some((&mut go, scale)));
            for (p, gl) in preds.iter().zip(&go) {
                let i = p.robot;
                let net = &self.nets[i];
                dpre.resize(net.hidden(), 0.0);
                net.backward_from_pre(&p.pre, gl, &mut grads[i], &mut dpre);
                net.add_to_input_column(&mut grads[i], self.encoder.n + traj.dest(i, k), &dpre);
                self.encoder
                    .backward_history(net, &traj.pos[i][..=k], &dpre, &mut grads[i]);
            }
        }
        total * scale
    }

    /// One update from a batch: targets, gradients, one optimiser step per
    /// network, then the targets' Polyak step; returns the batch's loss.
    pub fn update(&mut self, batch: &[Item]) -> f64 {
        let zs: Vec<Vec<Vec<f64>>> = batch
            .iter()
            .map(|(t, k)| self.online_projections(t, *k))
            .collect();
        let ests: Option<Vec<HeadEstimate>> = self.nets.iter().map(HeadEstimate::new).collect();
        let m: Vec<Vec<Vec<f64>>> = batch
            .iter()
            .zip(&zs)
            .map(|((t, k), zk)| self.targets_with(t, *k, zk, ests.as_deref()))
            .collect();
        drop(ests);
        let np = self.nets.first().map_or(0, Mlp::num_params);
        let mut grads = std::mem::take(&mut self.grads);
        grads.resize_with(self.nets.len(), Vec::new);
        grads.iter_mut().for_each(|g| g.resize(np, 0.0));
        // (zeroed by gradients_with)
        let loss = self.gradients_with(batch, &m, &zs, &mut grads);
        let tau = self.c.polyak;
        for (i, g) in grads.iter_mut().enumerate() {
            if let Some(c) = self.c.grad_clip {
                clip_grad_norm(g, c);
            }
            self.opts[i].step(self.nets[i].params_mut(), g);
            for (t, &c) in self.targets[i]
                .params_mut()
                .iter_mut()
                .zip(self.nets[i].params())
            {
                *t = (1.0 - tau) * *t + tau * c;
            }
        }
        self.grads = grads;
        loss
    }
}

/// What tells the two categorical learners apart: their name, mixing and
/// the defaults where the paper (or baselines.md) gives them different ones.
pub trait Kind: Clone + std::fmt::Debug + PartialEq + Default + Send + Sync + 'static {
    /// The YAML name.
    const NAME: &'static str;
    /// How the robots' distributions make the loss.
    const MIXING: Mixing;
    /// The recency penalty's default.
    const RECENCY: bool;
    /// The replay buffer's default capacity.
    const REPLAY: usize;
}

/// Parameters of a categorical learner (all optional; defaults by [`Kind`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default, bound = "")]
pub struct CategoricalParams<K: Kind> {
    /// Training episodes (paper 30000).
    pub epochs: u64,
    /// Hidden units of every robot's network (paper: unspecified; 64).
    pub hidden: usize,
    /// Learning rate (paper 0.01).
    pub learning_rate: f64,
    /// History discount of the encoding (paper 0.9).
    pub beta: f64,
    /// Atoms of the cost-to-go support (paper Table I: 51).
    pub atoms: usize,
    /// The last atom (`null`: `2n`, paper Table I); the first is 1.
    pub v_max: Option<f64>,
    /// Exploration rate in training (paper Table I: 0.1).
    pub epsilon: f64,
    /// Polyak rate of the target networks, per update (code: 0.01).
    pub polyak: f64,
    /// Transitions the replay buffer keeps (`pd_fac` 100000 as its code,
    /// `drl_searcher` 1000 as its code).
    pub replay_capacity: usize,
    /// Transitions stored before the first update (code: 500).
    pub warmup: usize,
    /// Transitions per update (one update per episode; 32).
    pub batch: usize,
    /// `sgd` (paper) or `adam`.
    pub optimizer: OptimizerKind,
    /// Clip each network's gradient to this L2 norm (`null`: no clipping).
    pub grad_clip: Option<f64>,
    /// The recency penalty of DRL-Searcher: each robot's cost adds
    /// `recency_decay^m` for every earlier visit `m` steps before to the
    /// node it moves to (default: on for `drl_searcher`, off for `pd_fac`).
    pub recency: bool,
    /// The penalty's decay (code 0.7).
    pub recency_decay: f64,
    /// Added to the experiment seed for this learner's streams.
    pub seed_offset: u64,
    /// Sample the scenario's failures while training (paper: false).
    pub train_failures: bool,
    /// Learning-curve CSV: one row per block of this many epochs.
    pub curve_every: u64,
    /// Write the trained networks as an artifact (`weights.json`).
    pub save_weights: bool,
    /// Which learner (no YAML key).
    #[serde(skip)]
    pub kind: std::marker::PhantomData<K>,
}

impl<K: Kind> Default for CategoricalParams<K> {
    fn default() -> Self {
        CategoricalParams {
            epochs: 30_000,
            hidden: 64,
            learning_rate: 0.01,
            beta: 0.9,
            atoms: 51,
            v_max: None,
            epsilon: 0.1,
            polyak: 0.01,
            replay_capacity: K::REPLAY,
            warmup: 500,
            batch: 32,
            optimizer: OptimizerKind::Sgd,
            grad_clip: Some(10.0),
            recency: K::RECENCY,
            recency_decay: 0.7,
            seed_offset: 0,
            train_failures: false,
            curve_every: 100,
            save_weights: true,
            kind: std::marker::PhantomData,
        }
    }
}

impl<K: Kind> CategoricalParams<K> {
    /// The recency penalty's decay (`None`: no penalty).
    pub fn recency_decay(&self) -> Option<f64> {
        self.recency.then_some(self.recency_decay)
    }
    /// The support on a graph of `n` nodes.
    pub fn support(&self, n: usize) -> Support {
        Support {
            v_min: 1.0,
            v_max: self.v_max.unwrap_or(2.0 * n as f64),
            atoms: self.atoms,
        }
    }
}

/// A categorical learner (`pd_fac` or `drl_searcher`).
pub struct CategoricalLearner<K: Kind>(pub CategoricalParams<K>);

impl<K: Kind> Algorithm for CategoricalLearner<K> {
    fn name(&self) -> &'static str {
        K::NAME
    }
    fn check_params(&self, pr: &mut ParamProblems) {
        let p = &self.0;
        checks::common(
            pr,
            p.hidden,
            p.learning_rate,
            p.beta,
            p.grad_clip,
            p.curve_every,
        );
        pr.at_least("atoms", p.atoms as u64, 2);
        if let Some(v) = p.v_max {
            pr.require(v > 1.0, "v_max", || {
                format!("must be > 1 (the first atom), or null for 2n; got {v}")
            });
        }
        pr.within("epsilon", p.epsilon, 0.0, 1.0);
        checks::discount(pr, "polyak", p.polyak);
        pr.at_least("replay_capacity", p.replay_capacity as u64, 1);
        pr.at_least("batch", p.batch as u64, 1);
        pr.require(
            p.recency_decay > 0.0 && p.recency_decay < 1.0,
            "recency_decay",
            || format!("must be in (0, 1), got {}", p.recency_decay),
        );
    }
    fn check_scenario(&self, s: &Scenario, pr: &mut ParamProblems) {
        checks::team_size(s, pr);
        pr.require(s.target.count == 1, "", || {
            format!(
                "learns the steps until capture, which needs one target; the scenario has {} \
                 (use v2dn, vdn, ce_pg or msac_searcher for several)",
                s.target.count
            )
        });
    }
    fn prepare(&self, s: &Scenario, ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        let p = &self.0;
        let model = ctx.trained(K::NAME, s, p, !p.train_failures, |key| {
            CategoricalTrainer::new(s, p, ctx, key).train()
        });
        let greedy =
            model
                .support
                .greedy_paths(&model.encoder, &model.nets, &s.graph, &s.starts, s.t_max);
        let mut extras = model.log.extras(s, &greedy, p.epochs, p.train_failures);
        extras.insert(
            "test_policy".into(),
            "greedy: each robot moves to the node of least expected cost-to-go".into(),
        );
        let weights = p.save_weights.then(|| {
            LearnerWeights::new(K::NAME, s, model.encoder, 1.0, &model.nets)
                .categorical(model.support)
        });
        let artifacts = model.log.artifacts(p.curve_every, weights.as_ref())?;
        let mut paths = greedy;
        pad_paths(&mut paths, s.t_max);
        // the same greedy policy, deciding from the robots' real histories
        // (what test-time exploration wraps); exact figures from its paths
        let nets = model.nets.clone();
        let policy = GreedyNets::new(nets, model.encoder, s).categorical(model.support);
        Ok(Prepared {
            policy: Policy::Controller(Box::new(policy)),
            extras,
            artifacts,
            exact_stand_in: Some(paths),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::learners::drl_searcher::DrlSearcherKind;
    use crate::algo::learners::pd_fac::PdFacKind;
    use crate::algo::learners::test_util;
    use crate::nn::mlp::tests::{derivative, fd_agrees};
    use proptest::prelude::*;
    use rand_core::SeedableRng;

    fn config<K: Kind>(hidden: usize, atoms: usize) -> CategoricalParams<K> {
        CategoricalParams {
            epochs: 1,
            hidden,
            atoms,
            epsilon: 0.3,
            replay_capacity: 100,
            warmup: 1,
            batch: 3,
            grad_clip: None,
            train_failures: true,
            ..Default::default()
        }
    }

    fn randomise<K: Kind>(tr: &mut CategoricalTrainer<K>, rng: &mut ChaCha8Rng) {
        for net in tr.nets.iter_mut().chain(tr.targets.iter_mut()) {
            for w in net.params_mut() {
                *w = 2.0 * unit_f64(rng) - 1.0;
            }
        }
    }

    #[allow(clippy::needless_range_loop)]
    fn check<K: Kind>(
        n: usize,
        robots: usize,
        hidden: usize,
        atoms: usize,
        seed: u64,
    ) -> Result<(), TestCaseError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let s = test_util::random_scenario(n, robots, 0.1, &mut rng);
        let c = config::<K>(hidden, atoms);
        let mixing = K::MIXING;
        let ctx = PrepareContext {
            seed,
            cell_key: 9,
            ..Default::default()
        };
        let mut tr = CategoricalTrainer::new(&s, &c, &ctx, 9);
        randomise(&mut tr, &mut rng);
        tr.sample_episode(&mut rng);
        let traj = Arc::new(tr.last_episode().clone());
        prop_assume!(traj.steps() > 0);
        let batch: Vec<Item> = (0..3)
            .map(|_| (traj.clone(), below(&mut rng, traj.steps())))
            .collect();
        let m: Vec<Vec<Vec<f64>>> = batch.iter().map(|(t, k)| tr.targets_of(t, *k)).collect();
        for mk in &m {
            for t in mk {
                prop_assert!((t.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            }
        }
        let np = tr.nets[0].num_params();
        let mut g = vec![vec![0.0; np]; robots];
        let loss = tr.gradients(&batch, &m, &mut g);
        prop_assert!((loss - tr.loss(&batch, &m)).abs() < 1e-12);
        let h = 1e-6;
        for i in 0..robots {
            for j in 0..np {
                let p0 = tr.nets[i].params()[j];
                let fd = derivative(p0, h, |v| {
                    tr.nets[i].params_mut()[j] = v;
                    tr.loss(&batch, &m)
                });
                tr.nets[i].params_mut()[j] = p0;
                prop_assert!(
                    fd_agrees(g[i][j], fd, loss, h),
                    "{mixing:?} robot {i} param {j}: {} vs {fd}",
                    g[i][j]
                );
            }
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(16))]
        /// The cross-entropy through the C51 projection (targets fixed),
        /// the mixture and the encoder, against central differences of the
        /// loss recomputed from the networks, for both mixings.
        #[test]
        fn cross_entropy_gradients_match_finite_differences(
            mixture in any::<bool>(),
            n in 2usize..6,
            robots in 1usize..4,
            hidden in 1usize..5,
            atoms in 2usize..8,
            seed in any::<u64>(),
        ) {
            if mixture {
                check::<PdFacKind>(n, robots, hidden, atoms, seed)?;
            } else {
                check::<DrlSearcherKind>(n, robots, hidden, atoms, seed)?;
            }
        }

        /// PD-FAC's IGM: for random networks, histories and mixture
        /// weights, the joint move minimising the mixture's `E[Z]` is the
        /// robots' individual greedy moves.
        #[test]
        fn the_mixtures_greedy_joint_move_is_the_individual_greedy_moves(
            n in 2usize..7,
            robots in 1usize..4,
            seed in any::<u64>(),
        ) {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let s = test_util::random_scenario(n, robots, 0.0, &mut rng);
            let c = config::<PdFacKind>(4, 11);
            let ctx = PrepareContext::default();
            let mut tr = CategoricalTrainer::new(&s, &c, &ctx, 1);
            randomise(&mut tr, &mut rng);
            let w: Vec<f64> = (0..robots).map(|_| 0.05 + unit_f64(&mut rng)).collect();
            let sup = tr.support;
            let g = &s.graph;
            let mut sc = HeadScratch::default();
            let mut zs = Vec::new();
            let mut options: Vec<Vec<(NodeId, Vec<f64>)>> = Vec::new();
            let mut greedy = Vec::new();
            for i in 0..robots {
                let path: Vec<NodeId> = (0..3).map(|_| below(&mut rng, n) as NodeId).collect();
                let mut z = Vec::new();
                tr.encoder.project_path(&tr.nets[i], &path, &mut z);
                let from = *path.last().unwrap();
                greedy.push(sup.greedy(&tr.encoder, &tr.nets[i], g, from, &z, &mut sc));
                options.push(g.closed_neighbourhood(from).iter().map(|&d| {
                    sup.predict(&tr.encoder, &tr.nets[i], &z, d as NodeId, &mut sc);
                    (d as NodeId, sc.probs.clone())
                }).collect());
                zs.push(z);
            }
            // every joint move, by brute force
            let mut best = (f64::INFINITY, Vec::new());
            let mut idx = vec![0usize; robots];
            loop {
                let dists: Vec<&[f64]> = (0..robots).map(|i| options[i][idx[i]].1.as_slice()).collect();
                let mut mix = vec![0.0; sup.atoms];
                mixture(&w, &dists, &mut mix);
                let e = sup.mean(&mix);
                if e < best.0 - 1e-12 {
                    best = (e, (0..robots).map(|i| options[i][idx[i]].0).collect());
                }
                let mut r = 0;
                while r < robots {
                    idx[r] += 1;
                    if idx[r] < options[r].len() { break; }
                    idx[r] = 0;
                    r += 1;
                }
                if r == robots { break; }
            }
            prop_assert_eq!(best.1, greedy);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]
        /// The greedy move (estimates, then exact means near the least),
        /// with `f64` and with `f32` heads, is the exact loop's first
        /// minimum: random networks and histories, with two moves made
        /// exact ties (the same input column: the first must win), near
        /// ties (one weight of the copy nudged by a part in 1e13, below
        /// the `f64` estimates' resolution, or in 1e6, near the `f32`
        /// heads'), or a NaN output bias (every mean NaN: the robot stays).
        #[test]
        fn greedy_is_the_exact_loops_first_minimum(
            n in 2usize..9,
            hidden in 1usize..70,
            atoms in 2usize..60,
            tie in 0u8..5,
            seed in any::<u64>(),
        ) {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let s = test_util::random_scenario(n, 1, 0.0, &mut rng);
            let c = config::<PdFacKind>(hidden, atoms);
            let ctx = PrepareContext::default();
            let mut tr = CategoricalTrainer::new(&s, &c, &ctx, 1);
            randomise(&mut tr, &mut rng);
            let path: Vec<NodeId> = (0..1 + below(&mut rng, 4)).map(|_| below(&mut rng, n) as NodeId).collect();
            let from = *path.last().unwrap();
            let moves = s.graph.closed_neighbourhood(from).to_vec();
            let net = &mut tr.nets[0];
            if tie == 4 {
                let np = net.num_params();
                net.params_mut()[np - atoms] = f64::NAN;
            } else if tie > 0 && moves.len() > 1 {
                let a = below(&mut rng, moves.len());
                let b = (a + 1 + below(&mut rng, moves.len() - 1)) % moves.len();
                let (ca, cb) = ((n + moves[a] as usize) * hidden, (n + moves[b] as usize) * hidden);
                let col = net.params()[ca..ca + hidden].to_vec();
                net.params_mut()[cb..cb + hidden].copy_from_slice(&col);
                if tie >= 2 {
                    net.params_mut()[cb] *= 1.0 + if tie == 2 { 1e-13 } else { 1e-6 };
                }
            }
            let mut z = Vec::new();
            tr.encoder.project_path(&tr.nets[0], &path, &mut z);
            let mut sc = HeadScratch::default();
            let (sup, g) = (tr.support, &s.graph);
            let exact = sup.greedy_exact(&tr.encoder, &tr.nets[0], g, from, &z, &mut sc).0;
            prop_assert_eq!(sup.greedy(&tr.encoder, &tr.nets[0], g, from, &z, &mut sc), exact);
            if let Some(est) = HeadEstimate::new(&tr.nets[0]) {
                prop_assert_eq!(sup.greedy_estimated(&tr.encoder, &est, g, from, &z, &mut sc), exact);
            }
        }
    }

    /// The recency penalty: `decay^m` for each earlier visit `m` steps back.
    #[test]
    fn the_recency_cost_counts_earlier_visits() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let s = test_util::random_scenario(4, 1, 0.0, &mut rng);
        let c = config::<DrlSearcherKind>(2, 5);
        let ctx = PrepareContext::default();
        let tr = CategoricalTrainer::new(&s, &c, &ctx, 1);
        let traj = Trajectory {
            pos: vec![vec![0, 1, 0, 0]],
            len: vec![3],
            rewards: vec![-1.0; 3],
            terminal: vec![false, false, true],
            captured: vec![false; 3],
        };
        assert_eq!(tr.cost(&traj, 0, 0), 1.0);
        assert!((tr.cost(&traj, 0, 1) - (1.0 + 0.49)).abs() < 1e-12);
        // node 0 at k+1 = 3: seen 1 step and 3 steps before
        assert!((tr.cost(&traj, 0, 2) - (1.0 + 0.7 + 0.343)).abs() < 1e-12);
    }
}
