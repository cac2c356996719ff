//! `ce_pg`: REINFORCE with a cross-entropy dispersion term (Guo et al.,
//! T-RO 2023; baselines.md section 3).
//!
//! Each robot `i` owns a softmax policy over its legal moves,
//! `pi_i(a | s) = softmax_a f_i([s ; onehot(a)])`, whose score `f_i` is the
//! same `2n -> hidden -> 1` network on the history encoding as V2DN's value
//! ([`super::encoder`]). One *epoch* samples one episode with every robot
//! drawing from its policy (no exploration noise, no failures by default:
//! the paper trains CE-PG with the whole team), then makes one update of
//! every robot from the loss
//!
//! ```text
//! L_i = (1/H_i) sum_t l_t (-G_t + dispersion * c_t)
//! l_t = log pi_i(a_t | s_t),   c_t = sum_{j != i} pi_j(a_t | s_t)
//! ```
//!
//! with `G_t` the team's discounted return-to-go and `c_t` the other robots'
//! policies evaluated on robot `i`'s own history and action (held constant):
//! minimising pushes a robot away from the moves its team-mates favour. The
//! gradient `dL_i/df(a) = (1/H_i)(-G_t + dispersion c_t)(1[a = a_t] - pi(a))`
//! goes through the encoder's multi-move backward pass.
//!
//! The authors' code's quirks are options (default off): `clamp_log_prob`
//! clamps `l_t` to `[ln 0.1, ln 0.9]` (no gradient outside), `revisit_penalty`
//! adds `-sum_k lambda^k [the robot's new node was its node k steps ago]` to
//! its own return.
//!
//! At test time the policy is sampled (Monte Carlo, a controller); the
//! greedy policy (each robot's highest-scoring move) is a set of fixed paths
//! whose exact figures fill the `exact_*` keys, and whose networks are the
//! `weights.json` artefact `rmures eval` replays.

use super::checks;
use super::encoder::HistoryEncoder;
use super::episode::{Actor, EpisodeCollector, Rewards, Trajectory};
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

/// Parameters of `ce_pg` (all optional).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CePgParams {
    /// Training episodes (paper 30000).
    pub epochs: u64,
    /// Hidden units of each robot's score network (paper: unspecified; 64).
    pub hidden: usize,
    /// Learning rate (paper 0.01).
    pub learning_rate: f64,
    /// History discount of the encoding (paper 0.9).
    pub beta: f64,
    /// Weight of the cross-entropy dispersion term (paper Table I: 0.5; code 0.1).
    pub dispersion: f64,
    /// Discount of the return-to-go (semantics.md: 1; code 0.9).
    pub gamma: f64,
    /// `sgd` (paper) or `adam`.
    pub optimizer: OptimizerKind,
    /// Clip each robot's gradient to this L2 norm (`null`: no clipping).
    pub grad_clip: Option<f64>,
    /// Added to the experiment seed for this learner's streams.
    pub seed_offset: u64,
    /// Sample the scenario's failures while training (paper: false).
    pub train_failures: bool,
    /// Team reward of a step without capture (semantics.md: -1).
    pub step_reward: f64,
    /// Team reward of a capture (paper r_cap = 100).
    pub capture_reward: f64,
    /// The code's quirk: clamp the log-probability to `[ln 0.1, ln 0.9]`.
    pub clamp_log_prob: bool,
    /// The code's quirk: a revisit penalty with this decay `lambda` (code
    /// 0.7) added to each robot's own return (`null`: none).
    pub revisit_penalty: Option<f64>,
    /// Learning-curve CSV: one row per block of this many epochs.
    pub curve_every: u64,
    /// Write the trained networks as an artifact (`weights.json`).
    pub save_weights: bool,
}

impl Default for CePgParams {
    fn default() -> Self {
        CePgParams {
            epochs: 30_000,
            hidden: 64,
            learning_rate: 0.01,
            beta: 0.9,
            dispersion: 0.5,
            gamma: 1.0,
            optimizer: OptimizerKind::Sgd,
            grad_clip: Some(10.0),
            seed_offset: 0,
            train_failures: false,
            step_reward: -1.0,
            capture_reward: 100.0,
            clamp_log_prob: false,
            revisit_penalty: None,
            curve_every: 100,
            save_weights: true,
        }
    }
}

/// The `ce_pg` algorithm.
pub struct CePg(pub CePgParams);

impl Algorithm for CePg {
    fn name(&self) -> &'static str {
        "ce_pg"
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
        pr.non_negative("dispersion", p.dispersion);
        checks::discount(pr, "gamma", p.gamma);
        if let Some(l) = p.revisit_penalty {
            pr.require(l > 0.0 && l < 1.0, "revisit_penalty", || {
                format!("must be in (0, 1) (or null for none), got {l}")
            });
        }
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
            let mut tr = PgTrainer::new(s, p, &ctx);
            let log = tr.train();
            (tr.encoder, tr.nets, log)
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
            test_policy: "sampled softmax policy (Monte Carlo); exact_* figures: the greedy policy",
        }
        .prepared(s)
    }
}

/// What the update needs of one robot's transitions besides the trajectory.
#[derive(Debug, Clone, Default)]
pub struct PgRecord {
    /// `moves[k] = (from, to)`: transition `k`'s scored moves are entries
    /// `from..to` of `dests`, `probs` and of `pre` (blocks of `hidden`).
    pub moves: Vec<(usize, usize)>,
    /// The scored moves' destinations (closed-neighbourhood order).
    pub dests: Vec<NodeId>,
    /// Their probabilities under the policy.
    pub probs: Vec<f64>,
    /// Their pre-activations.
    pub pre: Vec<f64>,
    /// The entry of the move taken in each transition.
    pub taken: Vec<usize>,
}

impl PgRecord {
    fn clear(&mut self) {
        self.moves.clear();
        self.dests.clear();
        self.probs.clear();
        self.pre.clear();
        self.taken.clear();
    }
}

/// Each robot samples its move from its own softmax policy.
struct PolicyActor<'t> {
    nets: &'t [Mlp],
    encoder: HistoryEncoder,
    graph: &'t Graph,
    recs: &'t mut [PgRecord],
    z: &'t mut Vec<f64>,
    scores: &'t mut Vec<f64>,
}

impl Actor for PolicyActor<'_> {
    fn begin(&mut self, starts: &[NodeId]) {
        self.z.clear();
        for (net, &p0) in self.nets.iter().zip(starts) {
            self.encoder.start(net, p0, self.z);
        }
    }
    fn act(&mut self, i: usize, from: NodeId, rng: &mut ChaCha8Rng) -> NodeId {
        let net = &self.nets[i];
        let h = net.hidden();
        let rec = &mut self.recs[i];
        let zi = &self.z[i * h..(i + 1) * h];
        self.encoder
            .scores(net, self.graph, from, zi, self.scores, Some(&mut rec.pre));
        let start = rec.probs.len();
        rec.probs.resize(start + self.scores.len(), 0.0);
        softmax(self.scores, &mut rec.probs[start..]);
        let k = draw(&rec.probs[start..], rng);
        let nb = self.graph.closed_neighbourhood(from);
        rec.dests.extend(nb.iter().map(|&c| c as NodeId));
        rec.moves.push((start, rec.probs.len()));
        rec.taken.push(start + k);
        nb[k] as NodeId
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

/// The trainer of one cell.
pub struct PgTrainer<'a> {
    s: &'a Scenario,
    p: &'a CePgParams,
    encoder: HistoryEncoder,
    /// One score network per robot.
    pub nets: Vec<Mlp>,
    opts: Vec<Optimizer>,
    collector: EpisodeCollector,
    seed: u64,
    cell_key: u64,
    progress: Option<&'a (dyn Fn(u64, u64) + Sync)>,
    /// The last episode's per-robot records.
    pub recs: Vec<PgRecord>,
    grad: Vec<f64>,
    go: Vec<f64>,
    dscratch: Vec<f64>,
    z: Vec<f64>,
    scores: Vec<f64>,
}

impl<'a> PgTrainer<'a> {
    /// Networks initialised from `Purpose::Setup` stream `i` (robot `i`).
    pub fn new(s: &'a Scenario, p: &'a CePgParams, ctx: &PrepareContext<'a>) -> Self {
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
        let failure = if p.train_failures {
            s.failure.clone()
        } else {
            FailureModel::none(nr)
        };
        let np = nets.first().map_or(0, Mlp::num_params);
        PgTrainer {
            s,
            p,
            encoder,
            collector: EpisodeCollector::new(s, &failure),
            nets,
            opts,
            seed,
            cell_key: ctx.cell_key,
            progress: ctx.progress,
            recs: vec![PgRecord::default(); nr],
            grad: vec![0.0; np],
            go: Vec::new(),
            dscratch: Vec::new(),
            z: Vec::new(),
            scores: Vec::new(),
        }
    }

    /// The last episode's trajectory.
    pub fn traj(&self) -> &Trajectory {
        &self.collector.traj
    }

    /// Runs every epoch; returns the log (metric: the mean policy entropy per decision).
    pub fn train(&mut self) -> TrainingLog {
        let mut log = TrainingLog::new("mean_entropy", self.p.epochs);
        for epoch in 0..self.p.epochs {
            let mut rng = stream(self.seed, self.cell_key, Purpose::Training, epoch);
            self.sample_episode(&mut rng);
            let entropy = self.mean_entropy();
            let ret = self.traj().ret();
            self.update();
            log.push(ret, entropy, self.traj().robot_steps());
            report_epochs(self.progress, epoch + 1, self.p.epochs);
        }
        log
    }

    /// Samples one episode from the current policies.
    pub fn sample_episode(&mut self, rng: &mut ChaCha8Rng) {
        self.recs.iter_mut().for_each(PgRecord::clear);
        let mut actor = PolicyActor {
            nets: &self.nets,
            encoder: self.encoder,
            graph: &self.s.graph,
            recs: &mut self.recs,
            z: &mut self.z,
            scores: &mut self.scores,
        };
        let rewards = Rewards {
            step: self.p.step_reward,
            capture: self.p.capture_reward,
        };
        self.collector.collect(self.s, rewards, rng, &mut actor);
    }

    /// Mean entropy of the policies over the episode's decisions.
    fn mean_entropy(&self) -> f64 {
        let (mut sum, mut count) = (0.0, 0usize);
        for rec in &self.recs {
            for &(a, b) in &rec.moves {
                sum -= rec.probs[a..b]
                    .iter()
                    .filter(|&&p| p > 0.0)
                    .map(|&p| p * p.ln())
                    .sum::<f64>();
                count += 1;
            }
        }
        if count == 0 {
            0.0
        } else {
            sum / count as f64
        }
    }

    /// Robot `r`'s return-to-go `G_t` of each of its transitions (the team
    /// reward, plus its own revisit penalty when that option is on).
    pub fn returns_to_go(&self, r: usize) -> Vec<f64> {
        let traj = self.traj();
        let l = traj.len[r];
        let path = &traj.pos[r];
        let mut g = vec![0.0; l];
        let mut acc = 0.0;
        for k in (0..l).rev() {
            let mut rk = traj.rewards[k];
            if let Some(lambda) = self.p.revisit_penalty {
                // the new node p_{k+1} against p_k, p_{k-1}, ...: lambda^j for j steps back
                let new = path[k + 1];
                let mut w = 1.0;
                for j in 1..=k + 1 {
                    w *= lambda;
                    if path[k + 1 - j] == new {
                        rk -= w;
                    }
                }
            }
            acc = rk + self.p.gamma * acc;
            g[k] = acc;
        }
        g
    }

    /// `c_t` of robot `r`'s transitions: the other robots' probabilities of
    /// robot `r`'s move on robot `r`'s own history (their networks).
    pub fn crowding(&mut self, r: usize) -> Vec<f64> {
        let l = self.collector.traj.len[r];
        let mut c = vec![0.0; l];
        let traj = &self.collector.traj;
        let rec = &self.recs[r];
        let mut probs = Vec::new();
        for (j, net) in self.nets.iter().enumerate() {
            if j == r {
                continue;
            }
            self.z.clear();
            self.encoder.start(net, traj.pos[r][0], &mut self.z);
            for (k, ck) in c.iter_mut().enumerate() {
                let from = traj.pos[r][k];
                self.encoder
                    .scores(net, &self.s.graph, from, &self.z, &mut self.scores, None);
                probs.resize(self.scores.len(), 0.0);
                softmax(&self.scores, &mut probs);
                *ck += probs[rec.taken[k] - rec.moves[k].0];
                self.encoder.advance(net, traj.pos[r][k + 1], &mut self.z);
            }
        }
        c
    }

    /// `dL_r/df(a)` for every scored move of robot `r`'s transitions, for
    /// fixed returns `g` and crowding `c`, into `go` (parallel to the record).
    pub fn score_gradients(&self, r: usize, g: &[f64], c: &[f64], go: &mut Vec<f64>) {
        let rec = &self.recs[r];
        go.clear();
        go.resize(rec.probs.len(), 0.0);
        let l = rec.moves.len();
        if l == 0 {
            return;
        }
        let (lo, hi) = (0.1f64.ln(), 0.9f64.ln());
        for (k, &(a, b)) in rec.moves.iter().enumerate() {
            let taken = rec.taken[k];
            if self.p.clamp_log_prob {
                let lp = rec.probs[taken].ln();
                if !(lo..=hi).contains(&lp) {
                    continue; // clamped: no gradient
                }
            }
            let coef = (-g[k] + self.p.dispersion * c[k]) / l as f64;
            for (m, (gm, &pm)) in go[a..b].iter_mut().zip(&rec.probs[a..b]).enumerate() {
                let ind = if a + m == taken { 1.0 } else { 0.0 };
                *gm = coef * (ind - pm);
            }
        }
    }

    /// The loss `L_r` of the recorded episode for fixed `g` and `c`, from the
    /// recorded probabilities.
    pub fn loss(&self, r: usize, g: &[f64], c: &[f64]) -> f64 {
        let rec = &self.recs[r];
        let l = rec.moves.len();
        if l == 0 {
            return 0.0;
        }
        let (lo, hi) = (0.1f64.ln(), 0.9f64.ln());
        let mut sum = 0.0;
        for k in 0..l {
            let mut lp = rec.probs[rec.taken[k]].ln();
            if self.p.clamp_log_prob {
                lp = lp.clamp(lo, hi);
            }
            sum += lp * (-g[k] + self.p.dispersion * c[k]);
        }
        sum / l as f64
    }

    /// The gradient of [`PgTrainer::loss`] for robot `r`'s parameters into `grad`.
    pub fn gradient(&mut self, r: usize, g: &[f64], c: &[f64], grad: &mut [f64]) {
        grad.iter_mut().for_each(|x| *x = 0.0);
        let mut go = std::mem::take(&mut self.go);
        self.score_gradients(r, g, c, &mut go);
        let rec = &self.recs[r];
        self.encoder.backward_moves(
            &self.nets[r],
            &self.collector.traj.pos[r],
            &rec.moves,
            &rec.dests,
            &rec.pre,
            &go,
            grad,
            &mut self.dscratch,
        );
        self.go = go;
    }

    /// One update of every robot from the recorded episode.
    pub fn update(&mut self) {
        let mut grad = std::mem::take(&mut self.grad);
        for r in 0..self.nets.len() {
            if self.collector.traj.len[r] == 0 {
                continue;
            }
            let g = self.returns_to_go(r);
            let c = self.crowding(r);
            self.gradient(r, &g, &c, &mut grad);
            if let Some(clip) = self.p.grad_clip {
                clip_grad_norm(&mut grad, clip);
            }
            self.opts[r].step(self.nets[r].params_mut(), &grad);
        }
        self.grad = grad;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algo::learners::test_util::{self, dense_input};
    use crate::nn::mlp::tests::{clear_kinks, derivative, fd_agrees, fd_step, rel_err};
    use crate::rng::unit_f64;
    use proptest::prelude::*;
    use rand_core::SeedableRng;

    /// Every input robot `r`'s network scores in the recorded episode.
    fn inputs(tr: &PgTrainer<'_>, r: usize, n: usize) -> Vec<Vec<f64>> {
        let rec = &tr.recs[r];
        let mut xs = Vec::new();
        for (k, &(a, b)) in rec.moves.iter().enumerate() {
            for m in a..b {
                xs.push(dense_input(tr.traj(), r, k, rec.dests[m], n, tr.p.beta));
            }
        }
        xs
    }

    /// `L_r` from scratch: dense forward passes of every scored move, the
    /// softmax, fixed `g` and `c`.
    fn dense_loss(net: &Mlp, tr: &PgTrainer<'_>, r: usize, n: usize, g: &[f64], c: &[f64]) -> f64 {
        let rec = &tr.recs[r];
        let l = rec.moves.len();
        let mut cache = net.new_cache();
        let mut sum = 0.0;
        for (k, &(a, b)) in rec.moves.iter().enumerate() {
            let scores: Vec<f64> = (a..b)
                .map(|m| {
                    let x = dense_input(tr.traj(), r, k, rec.dests[m], n, tr.p.beta);
                    net.forward(&x, &mut cache)[0]
                })
                .collect();
            let mut probs = vec![0.0; scores.len()];
            let lse = softmax(&scores, &mut probs);
            let mut lp = scores[rec.taken[k] - a] - lse;
            if tr.p.clamp_log_prob {
                lp = lp.clamp(0.1f64.ln(), 0.9f64.ln());
            }
            sum += lp * (-g[k] + tr.p.dispersion * c[k]);
        }
        sum / l as f64
    }

    fn check_gradient(
        n: usize,
        robots: usize,
        hidden: usize,
        beta: f64,
        dispersion: f64,
        revisit: bool,
        seed: u64,
    ) -> Result<(), TestCaseError> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let s = test_util::random_scenario(n, robots, 0.1, &mut rng);
        let p = CePgParams {
            hidden,
            beta,
            dispersion,
            gamma: 0.9,
            train_failures: true,
            revisit_penalty: revisit.then_some(0.7),
            ..CePgParams::default()
        };
        let ctx = PrepareContext {
            seed,
            cell_key: 5,
            ..Default::default()
        };
        let mut tr = PgTrainer::new(&s, &p, &ctx);
        for net in tr.nets.iter_mut() {
            for w in net.params_mut() {
                *w = 2.0 * unit_f64(&mut rng) - 1.0;
            }
        }
        tr.sample_episode(&mut rng);
        prop_assume!(tr.traj().steps() > 0);
        let mut grad = vec![0.0; tr.nets[0].num_params()];
        for r in 0..robots {
            if tr.traj().len[r] == 0 {
                continue;
            }
            let xs = inputs(&tr, r, n);
            let xr: Vec<&[f64]> = xs.iter().map(Vec::as_slice).collect();
            let mut net = tr.nets[r].clone();
            prop_assume!(clear_kinks(&mut net, &xr));
            tr.nets[r] = net;
        }
        // re-record the same trajectory's scores with the kink-free networks
        for r in 0..robots {
            let l = tr.traj().len[r];
            if l == 0 {
                continue;
            }
            // recompute probabilities and pre-activations of the recorded moves
            let traj = tr.collector.traj.clone();
            let net = tr.nets[r].clone();
            let rec = &mut tr.recs[r];
            rec.pre.clear();
            let mut z = Vec::new();
            tr.encoder.start(&net, traj.pos[r][0], &mut z);
            for k in 0..l {
                let (a, b) = rec.moves[k];
                let scores: Vec<f64> = (a..b)
                    .map(|m| tr.encoder.value(&net, &z, rec.dests[m], Some(&mut rec.pre)))
                    .collect();
                softmax(&scores, &mut rec.probs[a..b]);
                tr.encoder.advance(&net, traj.pos[r][k + 1], &mut z);
            }
        }
        for r in 0..robots {
            if tr.traj().len[r] == 0 {
                continue;
            }
            let gr = tr.returns_to_go(r);
            let c = tr.crowding(r);
            let base = tr.loss(r, &gr, &c);
            let dense = dense_loss(&tr.nets[r], &tr, r, n, &gr, &c);
            prop_assert!(rel_err(base, dense) < 1e-9, "{base} vs {dense}");
            tr.gradient(r, &gr, &c, &mut grad);
            let xs = inputs(&tr, r, n);
            let xr: Vec<&[f64]> = xs.iter().map(Vec::as_slice).collect();
            let mut probe = tr.nets[r].clone();
            for (j, &a) in grad.iter().enumerate() {
                let p0 = probe.params()[j];
                let h = fd_step(&tr.nets[r], j, &xr);
                let fd = derivative(p0, h, |v| {
                    probe.params_mut()[j] = v;
                    dense_loss(&probe, &tr, r, n, &gr, &c)
                });
                probe.params_mut()[j] = p0;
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
        /// REINFORCE with the cross-entropy term, through the multi-move
        /// encoder backward pass, against central differences of the loss
        /// recomputed from dense inputs (every parameter of every robot).
        #[test]
        fn policy_loss_gradient_matches_finite_differences(
            n in 2usize..6,
            robots in 1usize..4,
            hidden in 1usize..6,
            beta in 0.0f64..0.95,
            dispersion in prop_oneof![Just(0.0), 0.0f64..2.0],
            revisit in any::<bool>(),
            seed in any::<u64>(),
        ) {
            check_gradient(n, robots, hidden, beta, dispersion, revisit, seed)?;
        }
    }

    /// Sampling follows the policy: the draw frequencies of one decision
    /// match its probabilities (a chi-square bound at a fixed seed).
    #[test]
    fn draws_follow_the_probabilities() {
        let probs = [0.1, 0.2, 0.3, 0.4];
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut counts = [0usize; 4];
        let n = 40_000;
        for _ in 0..n {
            counts[draw(&probs, &mut rng)] += 1;
        }
        let chi2: f64 = counts
            .iter()
            .zip(probs)
            .map(|(&c, p)| (c as f64 - n as f64 * p).powi(2) / (n as f64 * p))
            .sum();
        // 3 degrees of freedom: P(chi2 > 16.3) = 0.001
        assert!(chi2 < 16.3, "chi2 {chi2}, counts {counts:?}");
    }
}
