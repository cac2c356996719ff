//! `msac_searcher`: decentralised soft actor-critic (Pu et al. 2021,
//! "decomposed multi-agent SAC"; baselines.md section 6), twisted for MuRES.
//!
//! Each robot `i` owns a stochastic actor `pi_i(a | s_i) = softmax_a
//! f_i([s_i ; onehot(a)])` and a critic `Q_i(s_i, a)`, both `2n -> hidden ->
//! 1` networks on the history encoding ([`super::encoder`]); the team's value
//! is the sum `Q_tot = sum_{i alive} Q_i` (monotone, so decentralised greedy
//! choices agree with it). Episodes are sampled from the actors (no failures
//! by default, as the paper trains every baseline but V2DN) into a replay
//! buffer ([`super::replay`]); after each episode one batch updates
//!
//! ```text
//! critic: (Q_tot(s, a) - y)^2,
//!         y = r + gamma sum_{i alive next} sum_a' pi_i(a'|s'_i) [Qbar_i(s'_i, a') - temp log pi_i(a'|s'_i)]
//!         (y = r at a capture, at t_max or when no robot is left)
//! actor:  sum_a pi_i(a|s_i) [temp log pi_i(a|s_i) - Q_i(s_i, a)]
//! ```
//!
//! with `Qbar` target critics that follow the critics by Polyak averaging,
//! batch means, and the entropy temperature `temp = 0.5` (Table I's balance
//! parameter). For a fixed `Q` the actor loss is minimised by `softmax(Q /
//! temp)` (tested). At test time the actors are sampled (Monte Carlo); the
//! greedy actors' fixed paths give the `exact_*` figures and the
//! `weights.json` artefact.

use super::checks;
use super::encoder::HistoryEncoder;
use super::episode::{Actor, EpisodeCollector, Rewards, Trajectory};
use super::replay::Replay;
use super::softmax_policy::{draw, TrainedPolicies};
use super::training::TrainingLog;
use crate::algo::algorithm::report_epochs;
use crate::algo::{Algorithm, ParamProblems, PrepareContext, Prepared};
use crate::graph::{Graph, NodeId};
use crate::model::{FailureModel, Scenario};
use crate::nn::{clip_grad_norm, softmax, Mlp, Optimizer, OptimizerKind};
use crate::rng::{stream, Purpose};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Parameters of `msac_searcher` (all optional).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MsacParams {
    /// Training episodes (paper 30000).
    pub epochs: u64,
    /// Hidden units of every actor and critic (paper: unspecified; 64).
    pub hidden: usize,
    /// Learning rate of actors and critics (paper 0.01).
    pub learning_rate: f64,
    /// History discount of the encoding (paper 0.9).
    pub beta: f64,
    /// Entropy temperature (paper Table I's balance parameter: 0.5).
    pub temperature: f64,
    /// TD discount (baselines.md's choice: 0.99).
    pub gamma: f64,
    /// Polyak rate of the target critics (0.01).
    pub polyak: f64,
    /// Transitions the replay buffer keeps.
    pub replay_capacity: usize,
    /// Transitions stored before the first update.
    pub warmup: usize,
    /// Transitions per update (one update per episode).
    pub batch: usize,
    /// `sgd` (paper) or `adam`.
    pub optimizer: OptimizerKind,
    /// Clip each network's gradient to this L2 norm (`null`: no clipping).
    pub grad_clip: Option<f64>,
    /// Added to the experiment seed for this learner's streams.
    pub seed_offset: u64,
    /// Sample the scenario's failures while training (paper: false).
    pub train_failures: bool,
    /// Team reward of a step without capture (semantics.md: -1).
    pub step_reward: f64,
    /// Team reward of a capture (paper r_cap = 100).
    pub capture_reward: f64,
    /// Learning-curve CSV: one row per block of this many epochs.
    pub curve_every: u64,
    /// Write the trained actors as an artifact (`weights.json`).
    pub save_weights: bool,
}

impl Default for MsacParams {
    fn default() -> Self {
        MsacParams {
            epochs: 30_000,
            hidden: 64,
            learning_rate: 0.01,
            beta: 0.9,
            temperature: 0.5,
            gamma: 0.99,
            polyak: 0.01,
            replay_capacity: 10_000,
            warmup: 500,
            batch: 32,
            optimizer: OptimizerKind::Sgd,
            grad_clip: Some(10.0),
            seed_offset: 0,
            train_failures: false,
            step_reward: -1.0,
            capture_reward: 100.0,
            curve_every: 100,
            save_weights: true,
        }
    }
}

/// The `msac_searcher` algorithm.
pub struct MsacSearcher(pub MsacParams);

impl Algorithm for MsacSearcher {
    fn name(&self) -> &'static str {
        "msac_searcher"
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
        pr.positive("temperature", p.temperature);
        checks::discount(pr, "gamma", p.gamma);
        checks::discount(pr, "polyak", p.polyak);
        pr.at_least("replay_capacity", p.replay_capacity as u64, 1);
        pr.at_least("batch", p.batch as u64, 1);
    }
    fn check_scenario(&self, s: &Scenario, pr: &mut ParamProblems) {
        checks::team_size(s, pr);
    }
    fn prepare(&self, s: &Scenario, ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        let p = &self.0;
        let model = ctx.trained(self.name(), s, p, !p.train_failures, |key| {
            let ctx = PrepareContext {
                cell_key: key,
                ..ctx.clone()
            };
            let mut tr = SacTrainer::new(s, p, &ctx);
            let log = tr.train();
            (tr.encoder, tr.actors, log)
        });
        let (encoder, nets, log) = (*model).clone();
        TrainedPolicies {
            name: self.name(),
            encoder,
            nets,
            log,
            epochs: p.epochs,
            train_failures: p.train_failures,
            curve_every: p.curve_every,
            save_weights: p.save_weights,
            test_policy: "sampled actors (Monte Carlo); exact_* figures: the greedy actors",
        }
        .prepared(s)
    }
}

/// `dL/df_a` of the actor loss `L = sum_a pi_a (temp log pi_a - q_a)` with
/// respect to the actor's scores `f` (`pi = softmax f`), for fixed `q`:
/// `pi_a (u_a - sum_b pi_b u_b)`, `u_a = temp log pi_a - q_a`, into `out`.
pub fn actor_score_gradient(probs: &[f64], q: &[f64], temp: f64, out: &mut [f64]) {
    let u = |a: usize| temp * probs[a].max(f64::MIN_POSITIVE).ln() - q[a];
    let mean: f64 = (0..probs.len()).map(|a| probs[a] * u(a)).sum();
    for (a, o) in out.iter_mut().enumerate() {
        *o = probs[a] * (u(a) - mean);
    }
}

/// The actor loss `sum_a pi_a (temp log pi_a - q_a)`.
pub fn actor_loss(probs: &[f64], q: &[f64], temp: f64) -> f64 {
    probs
        .iter()
        .zip(q)
        .map(|(&p, &qa)| p * (temp * p.max(f64::MIN_POSITIVE).ln() - qa))
        .sum()
}

/// Each robot samples from its actor during training.
struct SampleActor<'t> {
    actors: &'t [Mlp],
    encoder: HistoryEncoder,
    graph: &'t Graph,
    z: &'t mut Vec<f64>,
    scores: &'t mut Vec<f64>,
    probs: &'t mut Vec<f64>,
}

impl Actor for SampleActor<'_> {
    fn begin(&mut self, starts: &[NodeId]) {
        self.z.clear();
        for (net, &p0) in self.actors.iter().zip(starts) {
            self.encoder.start(net, p0, self.z);
        }
    }
    fn act(&mut self, i: usize, from: NodeId, rng: &mut ChaCha8Rng) -> NodeId {
        let net = &self.actors[i];
        let h = net.hidden();
        let zi = &self.z[i * h..(i + 1) * h];
        self.encoder
            .scores(net, self.graph, from, zi, self.scores, None);
        self.probs.resize(self.scores.len(), 0.0);
        softmax(self.scores, self.probs);
        let k = draw(self.probs, rng);
        self.graph.closed_neighbourhood(from)[k] as NodeId
    }
    fn moved(&mut self, alive: u64, pos: &[NodeId]) {
        for (i, net) in self.actors.iter().enumerate() {
            if alive >> i & 1 == 1 {
                let h = net.hidden();
                self.encoder
                    .advance(net, pos[i], &mut self.z[i * h..(i + 1) * h]);
            }
        }
    }
}

/// One robot's part of a sampled transition: its scored moves at the state.
#[derive(Debug, Clone, Default)]
struct RobotPass {
    /// Its moves (closed neighbourhood of its node) and their critic values.
    dests: Vec<NodeId>,
    q: Vec<f64>,
    /// Critic pre-activations of every move (blocks of `hidden`).
    critic_pre: Vec<f64>,
    /// Actor probabilities and pre-activations of every move.
    probs: Vec<f64>,
    actor_pre: Vec<f64>,
    /// The taken move's entry.
    taken: usize,
}

/// The trainer of one cell.
pub struct SacTrainer<'a> {
    s: &'a Scenario,
    p: &'a MsacParams,
    encoder: HistoryEncoder,
    /// One actor per robot.
    pub actors: Vec<Mlp>,
    /// One critic per robot.
    pub critics: Vec<Mlp>,
    /// The critics' Polyak-averaged copies.
    pub targets: Vec<Mlp>,
    actor_opts: Vec<Optimizer>,
    critic_opts: Vec<Optimizer>,
    collector: EpisodeCollector,
    replay: Replay<(Arc<Trajectory>, usize)>,
    seed: u64,
    cell_key: u64,
    progress: Option<&'a (dyn Fn(u64, u64) + Sync)>,
    z: Vec<f64>,
    scores: Vec<f64>,
    probs: Vec<f64>,
    dscratch: Vec<f64>,
}

impl<'a> SacTrainer<'a> {
    /// Actors from `Purpose::Setup` stream `i`, critics from stream `N + i`
    /// (robot `i`); targets start as copies of the critics.
    pub fn new(s: &'a Scenario, p: &'a MsacParams, ctx: &PrepareContext<'a>) -> Self {
        let encoder = HistoryEncoder {
            n: s.num_nodes(),
            beta: p.beta,
        };
        let nr = s.num_robots();
        let seed = ctx.seed.wrapping_add(p.seed_offset);
        let make = |k: usize| {
            let mut rng = stream(seed, ctx.cell_key, Purpose::Setup, k as u64);
            Mlp::new(encoder.input_len(), p.hidden, 1, &mut rng)
        };
        let actors: Vec<Mlp> = (0..nr).map(make).collect();
        let critics: Vec<Mlp> = (0..nr).map(|i| make(nr + i)).collect();
        let opt = |m: &Mlp| Optimizer::new(p.optimizer, p.learning_rate, m.num_params());
        let failure = if p.train_failures {
            s.failure.clone()
        } else {
            FailureModel::none(nr)
        };
        SacTrainer {
            s,
            p,
            encoder,
            actor_opts: actors.iter().map(opt).collect(),
            critic_opts: critics.iter().map(opt).collect(),
            targets: critics.clone(),
            actors,
            critics,
            collector: EpisodeCollector::new(s, &failure),
            replay: Replay::new(p.replay_capacity),
            seed,
            cell_key: ctx.cell_key,
            progress: ctx.progress,
            z: Vec::new(),
            scores: Vec::new(),
            probs: Vec::new(),
            dscratch: Vec::new(),
        }
    }

    /// Runs every epoch; returns the log (metric: the batch's mean squared TD error).
    pub fn train(&mut self) -> TrainingLog {
        let mut log = TrainingLog::new("mean_squared_td_error", self.p.epochs);
        let mut picks = Vec::new();
        for epoch in 0..self.p.epochs {
            let mut rng = stream(self.seed, self.cell_key, Purpose::Training, epoch);
            self.sample_episode(&mut rng);
            let traj = Arc::new(self.collector.traj.clone());
            for k in 0..traj.steps() {
                self.replay.push((traj.clone(), k));
            }
            let mut msq = 0.0;
            if self.replay.len() >= self.p.warmup.max(1) {
                self.replay
                    .sample_indices(&mut rng, self.p.batch, &mut picks);
                let batch: Vec<(Arc<Trajectory>, usize)> =
                    picks.iter().map(|&i| self.replay.get(i).clone()).collect();
                msq = self.update(&batch);
            }
            log.push(traj.ret(), msq, traj.robot_steps());
            report_epochs(self.progress, epoch + 1, self.p.epochs);
        }
        log
    }

    /// Samples one episode from the actors.
    pub fn sample_episode(&mut self, rng: &mut ChaCha8Rng) {
        let mut actor = SampleActor {
            actors: &self.actors,
            encoder: self.encoder,
            graph: &self.s.graph,
            z: &mut self.z,
            scores: &mut self.scores,
            probs: &mut self.probs,
        };
        let rewards = Rewards {
            step: self.p.step_reward,
            capture: self.p.capture_reward,
        };
        self.collector.collect(self.s, rewards, rng, &mut actor);
    }

    /// Robot `i`'s moves at time `k` of `traj`, scored by its critic and actor.
    fn robot_pass(&self, traj: &Trajectory, i: usize, k: usize) -> RobotPass {
        let path = &traj.pos[i][..=k];
        let from = path[k];
        let g = &self.s.graph;
        let mut pass = RobotPass::default();
        let mut z = Vec::new();
        self.encoder.project_path(&self.critics[i], path, &mut z);
        for &c in g.closed_neighbourhood(from) {
            let c = c as NodeId;
            pass.dests.push(c);
            pass.q.push(
                self.encoder
                    .value(&self.critics[i], &z, c, Some(&mut pass.critic_pre)),
            );
        }
        self.encoder.project_path(&self.actors[i], path, &mut z);
        let mut scores = Vec::new();
        self.encoder.scores(
            &self.actors[i],
            g,
            from,
            &z,
            &mut scores,
            Some(&mut pass.actor_pre),
        );
        pass.probs = vec![0.0; scores.len()];
        softmax(&scores, &mut pass.probs);
        if k < traj.len[i] {
            let dest = traj.pos[i][k + 1];
            pass.taken = pass.dests.iter().position(|&d| d == dest).unwrap_or(0);
        }
        pass
    }

    /// The soft value `sum_a' pi(a') [Qbar(a') - temp log pi(a')]` of robot
    /// `i` at time `k` of `traj` (its actor and target critic).
    fn soft_value(&self, traj: &Trajectory, i: usize, k: usize) -> f64 {
        let path = &traj.pos[i][..=k];
        let from = path[k];
        let g = &self.s.graph;
        let mut z = Vec::new();
        self.encoder.project_path(&self.actors[i], path, &mut z);
        let mut scores = Vec::new();
        self.encoder
            .scores(&self.actors[i], g, from, &z, &mut scores, None);
        let mut probs = vec![0.0; scores.len()];
        softmax(&scores, &mut probs);
        self.encoder.project_path(&self.targets[i], path, &mut z);
        let mut qbar = Vec::new();
        self.encoder
            .scores(&self.targets[i], g, from, &z, &mut qbar, None);
        probs
            .iter()
            .zip(&qbar)
            .map(|(&p, &q)| p * (q - self.p.temperature * p.max(f64::MIN_POSITIVE).ln()))
            .sum()
    }

    /// The soft TD target `y` of transition `k` of `traj`.
    pub fn target(&self, traj: &Trajectory, k: usize) -> f64 {
        let r = traj.rewards[k];
        if traj.terminal[k] {
            return r;
        }
        let next: f64 = (0..traj.len.len())
            .filter(|&i| traj.len[i] > k + 1)
            .map(|i| self.soft_value(traj, i, k + 1))
            .sum();
        r + self.p.gamma * next
    }

    /// The critics' loss `mean_b (Q_tot - y_b)^2` of a batch for fixed targets `y`.
    pub fn critic_loss(&self, batch: &[(Arc<Trajectory>, usize)], y: &[f64]) -> f64 {
        batch
            .iter()
            .zip(y)
            .map(|((traj, k), &yb)| {
                let qtot: f64 = (0..traj.len.len())
                    .filter(|&i| traj.len[i] > *k)
                    .map(|i| {
                        let pass = self.robot_pass(traj, i, *k);
                        pass.q[pass.taken]
                    })
                    .sum();
                (qtot - yb).powi(2)
            })
            .sum::<f64>()
            / batch.len() as f64
    }

    /// The actors' loss: the batch mean of every acting robot's
    /// `sum_a pi (temp log pi - Q)`, with the critics' values held constant.
    pub fn actor_loss(&self, batch: &[(Arc<Trajectory>, usize)]) -> f64 {
        batch
            .iter()
            .map(|(traj, k)| {
                (0..traj.len.len())
                    .filter(|&i| traj.len[i] > *k)
                    .map(|i| {
                        let pass = self.robot_pass(traj, i, *k);
                        actor_loss(&pass.probs, &pass.q, self.p.temperature)
                    })
                    .sum::<f64>()
            })
            .sum::<f64>()
            / batch.len() as f64
    }

    /// The gradients of [`SacTrainer::critic_loss`] and [`SacTrainer::actor_loss`]
    /// for every robot's critic and actor (`critic_grads[i]`, `actor_grads[i]`);
    /// returns the batch's mean squared TD error.
    pub fn gradients(
        &mut self,
        batch: &[(Arc<Trajectory>, usize)],
        y: &[f64],
        critic_grads: &mut [Vec<f64>],
        actor_grads: &mut [Vec<f64>],
    ) -> f64 {
        let b = batch.len() as f64;
        critic_grads
            .iter_mut()
            .chain(actor_grads.iter_mut())
            .for_each(|g| g.iter_mut().for_each(|x| *x = 0.0));
        let mut dscratch = std::mem::take(&mut self.dscratch);
        let mut msq = 0.0;
        for ((traj, k), &yb) in batch.iter().zip(y) {
            let k = *k;
            let acting: Vec<usize> = (0..traj.len.len()).filter(|&i| traj.len[i] > k).collect();
            let passes: Vec<RobotPass> = acting
                .iter()
                .map(|&i| self.robot_pass(traj, i, k))
                .collect();
            let qtot: f64 = passes.iter().map(|p| p.q[p.taken]).sum();
            msq += (qtot - yb).powi(2) / b;
            // moves of step k only; earlier steps carry no gradient of their
            // own, so the history gets step k's gradient (backward_history)
            for (&i, pass) in acting.iter().zip(&passes) {
                let path = &traj.pos[i][..=k];
                let m = pass.dests.len();
                // critic: only the taken move, d/dQ_i = 2 (Q_tot - y) / B
                let h = self.critics[i].hidden();
                let t = pass.taken;
                let critic = &self.critics[i];
                dscratch.resize(2 * h, 0.0);
                let (d, tmp) = dscratch.split_at_mut(h);
                critic.backward_scalar_from_pre(
                    &pass.critic_pre[t * h..(t + 1) * h],
                    2.0 * (qtot - yb) / b,
                    &mut critic_grads[i],
                    d,
                );
                critic.add_to_input_column(&mut critic_grads[i], self.encoder.n + pass.dests[t], d);
                self.encoder
                    .backward_history(critic, path, d, &mut critic_grads[i]);
                // actor: every move, with the critic's values held constant
                let mut go = vec![0.0; m];
                actor_score_gradient(&pass.probs, &pass.q, self.p.temperature, &mut go);
                go.iter_mut().for_each(|g| *g /= b);
                let actor = &self.actors[i];
                d.iter_mut().for_each(|x| *x = 0.0);
                for (j, (&dest, &g)) in pass.dests.iter().zip(&go).enumerate() {
                    actor.backward_scalar_from_pre(
                        &pass.actor_pre[j * h..(j + 1) * h],
                        g,
                        &mut actor_grads[i],
                        tmp,
                    );
                    actor.add_to_input_column(&mut actor_grads[i], self.encoder.n + dest, tmp);
                    d.iter_mut().zip(tmp.iter()).for_each(|(x, &v)| *x += v);
                }
                self.encoder
                    .backward_history(actor, path, d, &mut actor_grads[i]);
            }
        }
        self.dscratch = dscratch;
        msq
    }

    /// One update from a batch: targets, both losses' gradients, one step of
    /// every optimiser, then the targets' Polyak step; returns the batch's
    /// mean squared TD error.
    pub fn update(&mut self, batch: &[(Arc<Trajectory>, usize)]) -> f64 {
        let y: Vec<f64> = batch.iter().map(|(t, k)| self.target(t, *k)).collect();
        let np = self.critics.first().map_or(0, Mlp::num_params);
        let nr = self.critics.len();
        let mut cg = vec![vec![0.0; np]; nr];
        let mut ag = vec![vec![0.0; np]; nr];
        let msq = self.gradients(batch, &y, &mut cg, &mut ag);
        for i in 0..nr {
            if let Some(c) = self.p.grad_clip {
                clip_grad_norm(&mut cg[i], c);
                clip_grad_norm(&mut ag[i], c);
            }
            self.critic_opts[i].step(self.critics[i].params_mut(), &cg[i]);
            self.actor_opts[i].step(self.actors[i].params_mut(), &ag[i]);
            let tau = self.p.polyak;
            for (t, &c) in self.targets[i]
                .params_mut()
                .iter_mut()
                .zip(self.critics[i].params())
            {
                *t = (1.0 - tau) * *t + tau * c;
            }
        }
        msq
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::learners::test_util;
    use crate::nn::mlp::tests::{derivative, fd_agrees};
    use crate::rng::unit_f64;
    use proptest::prelude::*;
    use rand_core::SeedableRng;

    /// For fixed critic values the actor loss is minimised by
    /// `softmax(q / temp)`: its score gradient vanishes there, every other
    /// point of the simplex has a larger loss, and gradient descent on the
    /// scores from a random start gets there.
    #[test]
    fn the_actor_optimum_is_the_softmax_of_q_over_the_temperature() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        for temp in [0.1, 0.5, 1.0, 2.0] {
            let q: Vec<f64> = (0..5).map(|_| 4.0 * unit_f64(&mut rng) - 2.0).collect();
            let scaled: Vec<f64> = q.iter().map(|x| x / temp).collect();
            let (mut best, mut g) = (vec![0.0; 5], vec![0.0; 5]);
            softmax(&scaled, &mut best);
            actor_score_gradient(&best, &q, temp, &mut g);
            assert!(g.iter().all(|x| x.abs() < 1e-12), "gradient {g:?}");
            let l_best = actor_loss(&best, &q, temp);
            for _ in 0..1000 {
                let w: Vec<f64> = (0..5)
                    .map(|_| -unit_f64(&mut rng).max(1e-300).ln())
                    .collect();
                let sum: f64 = w.iter().sum();
                let other: Vec<f64> = w.iter().map(|x| x / sum).collect();
                assert!(actor_loss(&other, &q, temp) >= l_best - 1e-12);
            }
            if temp >= 0.5 {
                let mut f: Vec<f64> = (0..5).map(|_| unit_f64(&mut rng)).collect();
                let mut probs = vec![0.0; 5];
                for _ in 0..50_000 {
                    softmax(&f, &mut probs);
                    actor_score_gradient(&probs, &q, temp, &mut g);
                    f.iter_mut().zip(&g).for_each(|(x, d)| *x -= d / temp);
                }
                softmax(&f, &mut probs);
                for (a, b) in probs.iter().zip(&best) {
                    assert!((a - b).abs() < 1e-6, "temp {temp}: {probs:?} vs {best:?}");
                }
            }
        }
    }

    fn check(
        n: usize,
        robots: usize,
        hidden: usize,
        temp: f64,
        seed: u64,
    ) -> Result<(), TestCaseError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let s = test_util::random_scenario(n, robots, 0.1, &mut rng);
        let p = MsacParams {
            hidden,
            temperature: temp,
            train_failures: true,
            ..MsacParams::default()
        };
        let ctx = PrepareContext {
            seed,
            cell_key: 9,
            ..Default::default()
        };
        let mut tr = SacTrainer::new(&s, &p, &ctx);
        for net in tr
            .actors
            .iter_mut()
            .chain(tr.critics.iter_mut())
            .chain(tr.targets.iter_mut())
        {
            for w in net.params_mut() {
                *w = 2.0 * unit_f64(&mut rng) - 1.0;
            }
        }
        tr.sample_episode(&mut rng);
        let traj = Arc::new(tr.collector.traj.clone());
        prop_assume!(traj.steps() > 0);
        let batch: Vec<(Arc<Trajectory>, usize)> = (0..3)
            .map(|_| (traj.clone(), crate::rng::below(&mut rng, traj.steps())))
            .collect();
        let y: Vec<f64> = batch.iter().map(|(t, k)| tr.target(t, *k)).collect();
        let np = tr.critics[0].num_params();
        let mut cg = vec![vec![0.0; np]; robots];
        let mut ag = vec![vec![0.0; np]; robots];
        tr.gradients(&batch, &y, &mut cg, &mut ag);
        let h = 1e-6;
        for i in 0..robots {
            for j in 0..np {
                let c0 = tr.critics[i].params()[j];
                let base = tr.critic_loss(&batch, &y);
                let fd = derivative(c0, h, |v| {
                    tr.critics[i].params_mut()[j] = v;
                    tr.critic_loss(&batch, &y)
                });
                tr.critics[i].params_mut()[j] = c0;
                prop_assert!(
                    fd_agrees(cg[i][j], fd, base, h),
                    "critic {i} param {j}: {} vs {fd}",
                    cg[i][j]
                );
                let a0 = tr.actors[i].params()[j];
                let base = tr.actor_loss(&batch);
                let fd = derivative(a0, h, |v| {
                    tr.actors[i].params_mut()[j] = v;
                    tr.actor_loss(&batch)
                });
                tr.actors[i].params_mut()[j] = a0;
                prop_assert!(
                    fd_agrees(ag[i][j], fd, base, h),
                    "actor {i} param {j}: {} vs {fd}",
                    ag[i][j]
                );
            }
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(16))]
        /// The critic's squared soft TD error (fixed targets) and the actor
        /// loss (fixed critic values), through the encoder, against central
        /// differences of the losses recomputed from the networks.
        #[test]
        fn critic_and_actor_gradients_match_finite_differences(
            n in 2usize..6,
            robots in 1usize..4,
            hidden in 1usize..5,
            temp in 0.1f64..2.0,
            seed in any::<u64>(),
        ) {
            check(n, robots, hidden, temp, seed)?;
        }
    }
}
