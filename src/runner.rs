//! Running a checked experiment: prepare each cell's policy, evaluate it by
//! Monte Carlo and, where the policy is fixed paths, exactly.
//!
//! The runner is the library form of `rmures run`; the CLI only adds a
//! progress bar (through [`RunObserver`]) and writes the files. [`run_each`]
//! hands every cell over the moment it is done (what a resumable run
//! directory, [`crate::resume`], keeps on disk) and stops before the next
//! cell once [`RunOptions::cancel`] is raised.

use crate::algo::learners::training::json_f64;
use crate::algo::{Artifact, LearnerWeights, PrepareContext, Prepared, SharedPlanners};
use crate::cancel::Cancel;
use crate::config::{Cell, Experiment};
use crate::epsilon::EpsilonGreedy;
use crate::exact::{self, ExactLimits, ExactResult};
use crate::model::Scenario;
use crate::model::{CaptureRule, ExecFailures, FailedRobots, Motion};
use crate::montecarlo::{self, McStats, Totals};
use crate::policy::Policy;
use anyhow::Context as _;
use serde::{Deserialize, Deserializer, Serialize};
use std::time::Instant;

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Worker threads (default: rayon's, one per core): for cells run at
    /// once ([`cells_at_once`]) and for each cell's episodes.
    pub threads: Option<usize>,
    /// Bounds on exact evaluation.
    pub exact_limits: ExactLimits,
    /// Raised to stop before the next cell (the run fails with
    /// [`crate::cancel::Interrupted`]).
    pub cancel: Cancel,
}

/// Hears about progress; `()` hears nothing.
pub trait RunObserver: Sync {
    /// A sweep of `cells` cells starts, `reused` of them already done before.
    fn sweep_started(&self, _cells: usize, _reused: usize) {}
    /// A cell is taken as done from an earlier run.
    fn cell_reused(&self, _cell: &Cell) {}
    /// A cell begins: its policy is trained or planned.
    fn cell_preparing(&self, _cell: &Cell) {}
    /// A learner of this cell has trained `done` of its `total` epochs.
    fn epochs_done(&self, _cell: &Cell, _done: u64, _total: u64) {}
    /// A cell's policy is ready; `episodes` Monte Carlo runs will follow.
    fn cell_started(&self, _cell: &Cell, _episodes: u64) {}
    /// `n` more of this cell's episodes are done.
    fn episodes_done(&self, _cell: &Cell, _n: u64) {}
    /// A cell is done.
    fn cell_finished(&self, _cell: &Cell, _result: &CellResult) {}
}

impl RunObserver for () {}

/// One row of results.json. Field names are the interface other tools rely on.
///
/// It reads back from its own JSON to the same value (a resumed run's cells
/// come from disk), so serialising a read-back row gives the same bytes.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CellResult {
    /// Index in the sweep.
    pub cell: usize,
    /// The cell's sweep values (empty without a sweep).
    pub sweep: serde_json::Map<String, serde_json::Value>,
    /// Algorithm name.
    pub algorithm: String,
    /// Graph name.
    pub graph: String,
    /// Team size `N`.
    pub robots: usize,
    /// Pre-deployment failure probability (the mean if per robot).
    pub rho_pre: f64,
    /// In-execution per-step probability (the mean if per robot; null under a schedule).
    pub rho_exec: Option<f64>,
    /// Per-robot pre-deployment probabilities, when they differ.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rho_pre_per_robot: Option<Vec<f64>>,
    /// Per-robot in-execution probabilities, when they differ.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rho_exec_per_robot: Option<Vec<f64>>,
    /// Scheduled failure steps, when failures are scheduled.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure_schedule: Option<Vec<u32>>,
    /// What failed robots do.
    pub failed_robots: FailedRobots,
    /// The capture rule.
    pub capture: CaptureRule,
    /// Target motion name.
    #[serde(deserialize_with = "motion_by_name")]
    pub target_motion: StaticName,
    /// Number of targets `K`.
    pub targets: usize,
    /// Horizon.
    pub t_max: u32,
    /// The master seed.
    pub seed: u64,
    /// Monte Carlo episodes.
    pub runs: u64,
    /// Monte Carlo mean of `T` (for `K > 1`: the step the last target was caught, else `t_max`).
    pub mean_capture_time: f64,
    /// Its 95% confidence half-width.
    pub ci95_half_width: Option<f64>,
    /// `mean_capture_time / t_max`.
    pub resiliency_score: f64,
    /// Fraction of targets caught by `t_max`.
    pub capture_rate: f64,
    /// Exact `E[T]` (fixed paths, `K = 1`), else null.
    pub exact_mean_capture_time: Option<f64>,
    /// Exact RS, else null.
    pub exact_resiliency_score: Option<f64>,
    /// Exact probability that a (each) target is caught by `t_max`, else null.
    pub exact_capture_probability: Option<f64>,
    /// `K > 1`: Monte Carlo mean number caught.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_targets_captured: Option<f64>,
    /// `K > 1`: its 95% half-width.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub targets_captured_ci95_half_width: Option<f64>,
    /// `K > 1`: exact expected number caught (fixed paths), else null.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "present"
    )]
    pub exact_mean_targets_captured: Option<Option<f64>>,
    /// Why there is no exact figure, when there is none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_skipped: Option<String>,
    /// Test-time exploration (`evaluation.epsilon`), when positive: the
    /// Monte Carlo figures are then the exploring policy's, and the
    /// `greedy_exact_*` extras the exact figures of the policy without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub test_epsilon: Option<f64>,
    /// The algorithm's own figures (`greedy_paths`, training statistics, ...).
    #[serde(flatten)]
    pub extras: serde_json::Map<String, serde_json::Value>,
}

/// A present field, even `null`, is `Some` (serde would read `null` as `None`).
fn present<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Option<f64>>, D::Error> {
    Option::<f64>::deserialize(d).map(Some)
}

/// A built-in name. (An alias, so that serde does not take the `'static`
/// for a borrow from the input: rows read back from any JSON.)
pub type StaticName = &'static str;

/// The static name of a target motion, as [`motion_name`] writes it.
fn motion_by_name<'de, D: Deserializer<'de>>(d: D) -> Result<&'static str, D::Error> {
    let name = String::deserialize(d)?;
    MOTION_NAMES
        .into_iter()
        .find(|m| *m == name)
        .ok_or_else(|| serde::de::Error::unknown_variant(&name, &MOTION_NAMES))
}

const MOTION_NAMES: [&str; 4] = [
    "random_walk",
    "stationary",
    "reactive_adversarial",
    "matrix",
];

/// Wall-clock figures, kept apart from results.json so reruns compare equal.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct CellTiming {
    /// Cell index.
    pub cell: usize,
    /// Training or planning.
    pub prepare_seconds: f64,
    /// Monte Carlo.
    pub monte_carlo_seconds: f64,
    /// Exact evaluation.
    pub exact_seconds: f64,
    /// Robot-steps simulated per second of Monte Carlo.
    pub robot_steps_per_second: f64,
    /// A planner's own figures (solver calls, limits hit), counted since the
    /// planner was built: cells that share one (a row of `rho` values) count on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planner: Option<serde_json::Value>,
    /// True if the cell was done by an earlier run of the same directory
    /// (the figures above are that run's).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub reused: bool,
}

/// Everything a run produced.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// One row per cell.
    pub cells: Vec<CellResult>,
    /// Timings per cell.
    pub timings: Vec<CellTiming>,
    /// Files from algorithms, per cell.
    pub artifacts: Vec<(usize, Artifact)>,
}

fn motion_name(m: &Motion) -> &'static str {
    MOTION_NAMES[match m {
        Motion::RandomWalk => 0,
        Motion::Stationary => 1,
        Motion::ReactiveAdversarial => 2,
        Motion::Matrix(_) => 3,
    }]
}

fn uniform(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[0] == w[1])
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        0.0
    } else if uniform(v) {
        v[0]
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// Runs every cell of `exp`.
pub fn run(
    exp: &Experiment,
    opts: &RunOptions,
    obs: &dyn RunObserver,
) -> anyhow::Result<RunOutput> {
    let planners = SharedPlanners::default();
    collect(exp, opts, &|cell| run_cell(cell, opts, obs, &planners), obs)
}

/// Runs `cells` (some of an experiment's, in order) and hands each one's
/// result to `done` the moment it is finished; stops with
/// [`crate::cancel::Interrupted`] before the next cell once `opts.cancel` is raised.
pub fn run_each(
    cells: &[&Cell],
    opts: &RunOptions,
    obs: &dyn RunObserver,
    done: &mut (dyn FnMut(&Cell, CellRun) -> anyhow::Result<()> + Send),
) -> anyhow::Result<()> {
    let planners = SharedPlanners::default();
    drive(
        cells,
        opts,
        &|cell| run_cell(cell, opts, obs, &planners),
        obs,
        done,
    )
}

/// Evaluates a trained policy (a learner's `weights.json`) on every cell
/// of `exp` in place of its algorithm: the weights' greedy paths under each
/// cell's failure and target model (`rmures eval`).
pub fn eval_weights(
    exp: &Experiment,
    weights: &LearnerWeights,
    opts: &RunOptions,
    obs: &dyn RunObserver,
) -> anyhow::Result<RunOutput> {
    let each = |cell: &Cell| {
        let t0 = Instant::now();
        let policy = weights.policy_for(&cell.scenario)?;
        let mut extras = serde_json::Map::new();
        if let Some(paths) = policy.fixed_paths() {
            let paths: Vec<Vec<_>> = paths.to_vec();
            extras.insert(
                "greedy_paths".into(),
                crate::policy::paths_to_json(&cell.scenario, &paths),
            );
        }
        extras.insert("policy".into(), weights.describe().into());
        let prepared = if cell.raw.evaluation.epsilon.get() > 0.0 {
            // exploration needs the policy that decides from real histories
            Prepared {
                exact_stand_in: policy.fixed_paths().map(<[_]>::to_vec),
                policy: Policy::Controller(Box::new(weights.controller_for(&cell.scenario)?)),
                extras,
                artifacts: Vec::new(),
            }
        } else {
            Prepared {
                policy,
                extras,
                artifacts: Vec::new(),
                exact_stand_in: None,
            }
        };
        evaluate_cell(
            cell,
            &weights.algorithm,
            prepared,
            t0.elapsed().as_secs_f64(),
            opts,
            obs,
        )
    };
    collect(exp, opts, &each, obs)
}

/// One cell's result, timing and files.
pub type CellRun = (CellResult, CellTiming, Vec<Artifact>);

impl RunOutput {
    /// Cells' runs, in the order given, as one output.
    pub fn from_runs(runs: impl IntoIterator<Item = CellRun>) -> Self {
        let mut out = RunOutput {
            cells: Vec::new(),
            timings: Vec::new(),
            artifacts: Vec::new(),
        };
        for (r, t, a) in runs {
            out.artifacts.extend(a.into_iter().map(|x| (r.cell, x)));
            out.cells.push(r);
            out.timings.push(t);
        }
        out
    }
}

/// Runs every cell of `exp` with `each` into one output.
fn collect(
    exp: &Experiment,
    opts: &RunOptions,
    each: &(dyn Fn(&Cell) -> anyhow::Result<CellRun> + Sync),
    obs: &dyn RunObserver,
) -> anyhow::Result<RunOutput> {
    let cells: Vec<&Cell> = exp.cells.iter().collect();
    let mut runs = Vec::with_capacity(cells.len());
    drive(&cells, opts, each, obs, &mut |_, run| {
        runs.push(run);
        Ok(())
    })?;
    // in sweep order, whichever finished first
    runs.sort_by_key(|r| r.0.cell);
    Ok(RunOutput::from_runs(runs))
}

/// Runs `cells` in a pool of `opts.threads`, several at once (each in
/// parallel inside too: its Monte Carlo episodes), checking `opts.cancel`
/// before each. A cell's result depends on its own streams alone, so which
/// cells run together changes no result; cells that share a trained model
/// wait for the one training it ([`SharedPlanners::shared_value`]). `done`
/// hears of each cell as it finishes, in any order; on an error no further
/// cell starts, and the error of the first failing cell (in sweep order)
/// is returned.
fn drive(
    cells: &[&Cell],
    opts: &RunOptions,
    each: &(dyn Fn(&Cell) -> anyhow::Result<CellRun> + Sync),
    obs: &dyn RunObserver,
    done: &mut (dyn FnMut(&Cell, CellRun) -> anyhow::Result<()> + Send),
) -> anyhow::Result<()> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(t) = opts.threads {
        builder = builder.num_threads(t);
    }
    let pool = builder.build().context("cannot start worker threads")?;
    let at_once = cells_at_once(
        cells,
        pool.current_num_threads(),
        crate::sysinfo::available_mib(),
    );
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::Mutex::new(done);
    // the first failure in sweep order: (position in `cells`, error)
    let failed = std::sync::Mutex::new(None::<(usize, anyhow::Error)>);
    let fail = |i: usize, e: anyhow::Error| {
        let mut f = failed.lock().expect("failure slot");
        if f.as_ref().is_none_or(|(j, _)| i < *j) {
            *f = Some((i, e));
        }
    };
    let worker = || loop {
        if failed.lock().expect("failure slot").is_some() {
            break;
        }
        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let Some(&cell) = cells.get(i) else { break };
        if let Err(e) = opts.cancel.check() {
            fail(i, e.into());
            break;
        }
        obs.cell_preparing(cell);
        let run = each(cell).with_context(|| format!("cell {} ({})", cell.index, cell.label()));
        let kept = run.and_then(|run| {
            obs.cell_finished(cell, &run.0);
            let mut done = done.lock().expect("cell sink");
            (*done)(cell, run)
        });
        if let Err(e) = kept {
            fail(i, e);
        }
    };
    pool.install(|| {
        rayon::scope(|sc| {
            for _ in 1..at_once {
                sc.spawn(|_| worker());
            }
            worker();
        })
    });
    match failed.into_inner().expect("failure slot") {
        Some((_, e)) => Err(e),
        None => Ok(()),
    }
}

/// How many of `cells` run at once on `threads` threads: at most one per
/// thread, and no more than three quarters of the memory available
/// (`available_mib`; one at a time when it is not known) can hold at the
/// largest `evaluation.memory_budget_mib` of them, the most one cell's
/// exact tables and planners' tables may take. It decides only what runs
/// together, never a result.
pub fn cells_at_once(cells: &[&Cell], threads: usize, available_mib: Option<u64>) -> usize {
    let budget = cells
        .iter()
        .map(|c| c.raw.evaluation.memory_budget_mib())
        .max()
        .unwrap_or(1)
        .max(1);
    let by_memory = available_mib.map_or(1, |m| (m / 4 * 3 / budget).max(1));
    threads.min(cells.len()).min(by_memory as usize).max(1)
}

/// Runs one cell (in the current rayon pool); `planners` holds the
/// planners its run's cells share.
pub fn run_cell(
    cell: &Cell,
    opts: &RunOptions,
    obs: &dyn RunObserver,
    planners: &SharedPlanners,
) -> anyhow::Result<CellRun> {
    let s = &cell.scenario;
    let raw = &cell.raw;
    let algo = raw.algorithm.build();
    let t0 = Instant::now();
    let prepared = algo.prepare(
        s,
        &PrepareContext {
            seed: raw.seed,
            cell_key: cell.key,
            planners: planners.with_memory_budget(raw.evaluation.memory_budget_mib() << 20),
            progress: Some(&|done, total| obs.epochs_done(cell, done, total)),
        },
    )?;
    let prepare_seconds = t0.elapsed().as_secs_f64();
    evaluate_cell(cell, algo.name(), prepared, prepare_seconds, opts, obs)
}

/// Evaluates a prepared policy on one cell (Monte Carlo, and exactly where possible).
pub fn evaluate_cell(
    cell: &Cell,
    name: &str,
    prepared: Prepared,
    prepare_seconds: f64,
    opts: &RunOptions,
    obs: &dyn RunObserver,
) -> anyhow::Result<CellRun> {
    let s = &cell.scenario;
    let raw = &cell.raw;
    let runs = raw.evaluation.runs;
    tracing::info!(cell = cell.index, assignment = %cell.label(), algorithm = name, prepare_seconds, "policy ready");

    obs.cell_started(cell, runs);
    // exact first: a deterministic planner's alive-set rollouts run in
    // parallel and fill its decision memo, which the Monte Carlo episodes
    // (following the same few trajectories) then reuse
    let t2 = Instant::now();
    let (exact, exact_skipped) = match &prepared.exact_stand_in {
        Some(paths) => exact_figures(cell, name, &Policy::FixedPaths(paths.clone()), opts)?,
        None => exact_figures(cell, name, &prepared.policy, opts)?,
    };
    let exact_seconds = t2.elapsed().as_secs_f64();
    let epsilon = raw.evaluation.epsilon.get();
    let (mut prepared, exact, exact_skipped) = if epsilon > 0.0 {
        explore(cell, name, prepared, exact, epsilon)?
    } else {
        (prepared, exact, exact_skipped)
    };

    let t1 = Instant::now();
    let totals = montecarlo::evaluate(s, &prepared.policy, raw.seed, cell.key, runs, &|n| {
        obs.episodes_done(cell, n)
    })?;
    let mc_seconds = t1.elapsed().as_secs_f64();
    tracing::info!(
        cell = cell.index,
        mc_seconds,
        exact_seconds,
        "cell evaluated"
    );

    let timing = CellTiming {
        cell: cell.index,
        prepare_seconds,
        monte_carlo_seconds: mc_seconds,
        exact_seconds,
        robot_steps_per_second: if mc_seconds > 0.0 {
            totals.robot_steps as f64 / mc_seconds
        } else {
            0.0
        },
        planner: match &prepared.policy {
            Policy::Controller(f) => f.stats(),
            Policy::FixedPaths(_) => None,
        },
        reused: false,
    };
    let extras = std::mem::take(&mut prepared.extras);
    let mut result = cell_result(cell, name, &totals, exact, exact_skipped, extras);
    result.test_epsilon = (epsilon > 0.0).then_some(epsilon);
    Ok((result, timing, prepared.artifacts))
}

/// Test-time exploration (`evaluation.epsilon > 0`, [`crate::epsilon`]):
/// the prepared controller made epsilon-greedy for Monte Carlo; the exact
/// figures of the policy without exploration move to the `greedy_exact_*`
/// extras, and the cell's own exact figures are skipped with the reason.
fn explore(
    cell: &Cell,
    name: &str,
    mut prepared: Prepared,
    exact: Option<ExactResult>,
    epsilon: f64,
) -> anyhow::Result<(Prepared, Option<ExactResult>, Option<String>)> {
    let s = &cell.scenario;
    let Policy::Controller(inner) = prepared.policy else {
        anyhow::bail!(
            "evaluation.epsilon is {epsilon}, but {name}'s policy is fixed paths, which cannot \
             react to a random move; test-time exploration needs a policy that decides from \
             the robots' positions (every learner's does)"
        );
    };
    if let Some(e) = &exact {
        let x = &mut prepared.extras;
        if s.target.count == 1 {
            x.insert(
                "greedy_exact_mean_capture_time".into(),
                json_f64(e.mean_capture_time),
            );
            x.insert(
                "greedy_exact_resiliency_score".into(),
                json_f64(e.resiliency_score),
            );
        } else {
            x.insert(
                "greedy_exact_mean_targets_captured".into(),
                json_f64(e.mean_targets_captured),
            );
        }
        x.insert(
            "greedy_exact_capture_probability".into(),
            json_f64(e.capture_probability),
        );
    }
    prepared.policy = Policy::Controller(Box::new(EpsilonGreedy::new(
        inner,
        s.graph.clone(),
        epsilon,
        cell.raw.seed,
        cell.key,
    )));
    let why = format!(
        "evaluation.epsilon is {epsilon}: the robots explore at random, so Monte Carlo only \
         (greedy_exact_* are the exact figures without exploration)"
    );
    Ok((prepared, None, Some(why)))
}

/// The exact figures of a policy, or why there are none (`evaluation.exact`:
/// `false` skips, `true` makes a failure an error, unset skips with a
/// reason; a policy too large for `evaluation.memory_budget_mib` or for the
/// rollout limit is skipped with its reason either way).
fn exact_figures(
    cell: &Cell,
    name: &str,
    policy: &Policy,
    opts: &RunOptions,
) -> anyhow::Result<(Option<ExactResult>, Option<String>)> {
    let s = &cell.scenario;
    let wanted = cell.raw.evaluation.exact;
    if wanted == Some(false) {
        return Ok((None, Some("evaluation.exact is false".to_string())));
    }
    let limits = ExactLimits {
        memory_bytes: cell.raw.evaluation.memory_budget_mib() << 20,
        ..opts.exact_limits
    };
    let attempt = match policy {
        Policy::FixedPaths(paths) => exact::evaluate(s, paths, &limits),
        Policy::Controller(f) => exact::evaluate_controller(s, f.as_ref(), &limits),
    };
    match attempt {
        Ok(e) => Ok((Some(e), None)),
        // too large to evaluate exactly: never an error, even if asked for
        // (the Monte Carlo figures stand), but said loudly
        Err(e) if e.is_out_of_reach() => {
            tracing::warn!(cell = cell.index, "{name}: {e}");
            Ok((None, Some(format!("{name}: {e}"))))
        }
        Err(e) if wanted.is_none() => Ok((None, Some(format!("{name}: {e}")))),
        Err(e) => anyhow::bail!("evaluation.exact is true, but {name}: {e}"),
    }
}

/// The failure model's figures for results.json: `(rho_exec, rho_exec_per_robot, failure_schedule)`.
fn exec_figures(s: &Scenario) -> (Option<f64>, Option<Vec<f64>>, Option<Vec<u32>>) {
    match &s.failure.in_execution {
        ExecFailures::PerStep(p) => (Some(mean(p)), (!uniform(p)).then(|| p.clone()), None),
        ExecFailures::Schedule(sch) => (None, None, Some(sch.clone())),
    }
}

/// The cell's row of results.json.
fn cell_result(
    cell: &Cell,
    name: &str,
    totals: &Totals,
    exact: Option<ExactResult>,
    exact_skipped: Option<String>,
    extras: serde_json::Map<String, serde_json::Value>,
) -> CellResult {
    let s = &cell.scenario;
    let raw = &cell.raw;
    let k = s.target.count;
    let mc = McStats::from_totals(totals, s.t_max, k);
    let single = exact.as_ref().filter(|_| k == 1);
    let (rho_exec, rho_exec_per_robot, failure_schedule) = exec_figures(s);
    let pre = &s.failure.predeployment;
    CellResult {
        cell: cell.index,
        sweep: cell
            .assignment
            .iter()
            .map(|(k, v)| (k.clone(), serde_json::to_value(v).unwrap_or_default()))
            .collect(),
        algorithm: name.to_string(),
        graph: s.graph.name().to_string(),
        robots: s.num_robots(),
        rho_pre: mean(pre),
        rho_exec,
        rho_pre_per_robot: (!uniform(pre)).then(|| pre.clone()),
        rho_exec_per_robot,
        failure_schedule,
        failed_robots: s.failure.failed_robots,
        capture: s.capture,
        target_motion: motion_name(&s.target.motion),
        targets: k,
        t_max: s.t_max,
        seed: raw.seed,
        runs: raw.evaluation.runs,
        mean_capture_time: mc.mean_capture_time,
        ci95_half_width: mc.ci95_half_width,
        resiliency_score: mc.resiliency_score,
        capture_rate: mc.capture_rate,
        exact_mean_capture_time: single.map(|e| e.mean_capture_time),
        exact_resiliency_score: single.map(|e| e.resiliency_score),
        exact_capture_probability: exact.as_ref().map(|e| e.capture_probability),
        mean_targets_captured: (k > 1).then_some(mc.mean_targets_captured),
        targets_captured_ci95_half_width: if k > 1 {
            mc.targets_captured_ci95_half_width
        } else {
            None
        },
        exact_mean_targets_captured: (k > 1)
            .then(|| exact.as_ref().map(|e| e.mean_targets_captured)),
        exact_skipped,
        test_epsilon: None,
        extras,
    }
}
