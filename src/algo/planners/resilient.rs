//! `resilient_planner`: fixed paths optimised against the exact expected
//! capture time under the scenario's own failure model.
//!
//! A deterministic decentralised policy is a set of fixed paths, and their
//! `E[T]` under any failure model of semantics.md is computed exactly by a
//! forward recursion. This planner optimises that number directly:
//!
//! 1. **Construction**, robot by robot in index order: robot `i` walks step by
//!    step, each step choosing the first node of the best `construct_horizon`-step
//!    walk by the exact objective over that window (the other robots fixed:
//!    earlier robots on their planned paths, later ones waiting at their start
//!    nodes), plus a small terminal term (`construct_horizon` times the mass
//!    near the walk's end that robot `i` could still catch, weighted
//!    `0.5^hops`) that breaks ties when no mass is within reach. With
//!    `construct_score: exact_tail` a walk is scored instead by the exact
//!    `E[T]` of the plan in which robot `i` withdraws right after it, as if
//!    it failed there (the mass left at the walk's end valued by the
//!    backward tables of the alive sets without `i`; under a schedule, with
//!    stationary sensors or a reactive target "failed" is the model's own
//!    failed robot, which is only a score for the search); `construct_passes: 2` then builds each
//!    robot's path once more against the others' finished ones, kept on an
//!    exact gain (the independent planner's construction, docs/planners.md).
//! 2. **Local search** (coordinate descent over path windows): for every
//!    robot and every window of `1..=window` consecutive steps, try every
//!    walk that re-joins the robot's path after the window (or ends freely at
//!    `t_max`) and keep the best strict improvement. Each candidate is scored
//!    exactly but incrementally ([`super::dense`]: the forward vectors before
//!    the window and the backward covectors after it are cached, so a
//!    candidate costs `O(window * 2^N * (n + m))`, with branch-and-bound on
//!    the partial sum). Sweeps repeat until none improves or `max_sweeps`.
//! 3. With stationary sensors *and* in-execution failures the dense state
//!    cannot hold where sensors stand, so steps 1-2 optimise the `withdraw`
//!    approximation and a final polish re-scores windows of 1-2 steps with
//!    [`crate::exact::evaluate`] (at most `polish_evaluations` calls). The
//!    opt-in moves' gains there are the stand-in's, so the plans before them
//!    are polished too and the best exact one is kept ([`best_polished`]).
//!
//! **Scalable mode** ([`super::sampled`]; `mode: auto`, the default,
//! switches over by itself): the exact tables hold `3 (t_max + 1) 2^N n`
//! numbers, so with more than [`MAX_DENSE_ROBOTS`] robots, or when those
//! tables would outgrow the memory budget (`evaluation.memory_budget_mib`),
//! the planner scores plans on `failure_samples` sampled failure histories
//! instead (construction with look-ahead, then ruin-and-recreate rounds,
//! `sampled_rebuilds`). `mode: exact` refuses instead of switching,
//! `mode: sampled` always samples. results.json's `planner_objective` says
//! which mode ran.
//!
//! Everything is deterministic (iteration budgets, no clocks; ties keep the
//! incumbent, then the first candidate in graph order).

#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

use super::dense::{
    at_t, dense_exact_reason, team_at, CaptureFilter, Dense, SparseDelta, MAX_DENSE_ROBOTS,
};
use super::reroute;
use super::sampled::{self, Sampled};
use super::shift;
use super::tables::Tables;
use crate::algo::{Algorithm, ParamProblems, PrepareContext, Prepared};
use crate::exact::{self, ExactLimits};
use crate::graph::{Graph, NodeId};
use crate::model::{FailedRobots, Scenario};
use crate::policy::{pad_paths, paths_to_json, Policy};
use serde::{Deserialize, Serialize};

/// `resilient_planner: {construct_horizon: 4, window: 4, max_sweeps: 30}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ResilientPlannerParams {
    /// Look-ahead (steps) of the construction.
    pub construct_horizon: usize,
    /// How the construction scores a look-ahead walk.
    pub construct_score: ConstructScore,
    /// Passes of the construction: after the first, each robot's path is
    /// built again against the others' finished ones, kept on an exact gain.
    pub construct_passes: usize,
    /// Longest window (steps) the local search re-routes.
    pub window: usize,
    /// Most local-search sweeps.
    pub max_sweeps: usize,
    /// Most exact evaluations of the final polish (stationary sensors with in-execution failures only).
    pub polish_evaluations: usize,
    /// Rounds of ruin and recreate: re-build each robot's whole path
    /// against the others, descend (that robot's windows first), keep if better.
    pub rebuilds: usize,
    /// Look-ahead of the rebuilds' construction (`null`: `construct_horizon`).
    pub rebuild_horizon: Option<usize>,
    /// Exact tables or sampled failure histories (default `auto`: exact
    /// while `N <= 8` and the tables fit the memory budget).
    pub mode: PlannerMode,
    /// Failure histories of the scalable mode.
    pub failure_samples: usize,
    /// Ruin-and-recreate rounds of the scalable mode.
    pub sampled_rebuilds: usize,
    /// Most suffix exchanges between two robots (each followed by a new
    /// local search) after the first local search; 0 for none.
    pub exchanges: usize,
    /// Iterated local search: kicks (one robot's stretch of 3-12 steps
    /// re-routed at random, then a local search around it), each kept only
    /// if the exact `E[T]` strictly improves; 0 for none.
    pub kicks: usize,
    /// Rounds of whole-path re-routes: each robot's route re-planned by a
    /// linearised best response to the others (`reroute`), descended from
    /// and kept only on a strict exact gain; 0 for none.
    pub reroutes: usize,
    /// Guided kicks: re-route one robot's stretch of 6-30 steps by the
    /// linearised best response (`reroute`), descend around it, keep only on
    /// a strict exact gain; 0 for none.
    pub guided_kicks: usize,
    /// Windows of two robots at once, up to this many steps, after every
    /// other move (each pair of robots, every start, scored densely and
    /// kept only on a strict exact gain, then a local search around it);
    /// 0 for none.
    pub pair_window: usize,
    /// Rounds of time shifts (one robot's stretch moved a step later or
    /// earlier, at most `shift_span` steps long; [`super::shift`]), each
    /// kept on a strict exact gain and followed by a local search; after
    /// the kicks.
    pub shifts: usize,
    /// Longest stretch a time shift moves.
    pub shift_span: usize,
    /// After every kick's local search, the kicked robot's best time shift
    /// starting near the kick (and a local search after it), kept with the kick.
    pub kick_shifts: bool,
}

/// `resilient_planner.construct_score`: how the construction scores a
/// robot's look-ahead walk.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstructScore {
    /// The walk's uncaught mass so far, minus the look-ahead times the
    /// mass the robot could still reach near its last node (halved per
    /// hop): a heuristic for what comes after.
    #[default]
    Potential,
    /// The exact `E[T]` of the plan in which the robot withdraws right
    /// after the walk, as if it failed there (the others' paths as they
    /// are): the after-walk value of every alive set's mass is that set's
    /// without the robot.
    ExactTail,
}

/// `resilient_planner.mode`: how plans are scored.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlannerMode {
    /// Exact while it fits (`N <= 8`, tables within the memory budget),
    /// sampled otherwise.
    #[default]
    Auto,
    /// Always exact; more robots or a larger table is an error.
    Exact,
    /// Always on sampled failure histories.
    Sampled,
}

/// Bytes of the exact mode's tables for `s` under `p`: forward,
/// pre-capture and backward vectors of `2^N n` numbers for every step, and
/// the search's scratch (`window + 3` more, and `pair_window + 3` for the
/// pair windows, which hold theirs during a local search); twice the
/// tables where a whole-path move scores a second plan beside the current
/// one or kicks and shifts keep an undo journal (the `exact_tail`
/// construction's own tables, two thirds of one plan's, fit in that or in
/// the first pass's share).
pub fn exact_table_bytes(s: &Scenario, p: &ResilientPlannerParams) -> u64 {
    let ns = 1u64 << s.num_robots().min(62);
    let per_step = ns.saturating_mul(s.num_nodes() as u64 * 8);
    let pairs = if p.pair_window > 0 {
        p.pair_window + 3
    } else {
        0
    };
    // a whole-path move (rebuilds, re-routes, the construction's later
    // passes) holds a second plan's tables while it scores it, and a
    // kick's or a shift's undo journal can save up to about as much
    let journal = p.kicks > 0 || p.guided_kicks > 0 || p.shifts > 0;
    let plans = if journal || p.rebuilds > 0 || p.reroutes > 0 || p.construct_passes > 1 {
        2
    } else {
        1
    };
    per_step.saturating_mul(3 * plans * (s.t_max as u64 + 1) + (p.window + 3 + pairs) as u64)
}

/// Which mode `p` plans `s` with under a budget of `budget` bytes, or why it cannot.
pub fn choose_mode(
    s: &Scenario,
    p: &ResilientPlannerParams,
    budget: u64,
) -> Result<PlannerMode, String> {
    let fits = s.num_robots() <= MAX_DENSE_ROBOTS && exact_table_bytes(s, p) <= budget;
    let sampled_fits = Sampled::table_bytes(s, p.failure_samples, p.construct_horizon) <= budget;
    let over = |what: &str, bytes: u64| {
        format!(
            "resilient_planner: its {what} tables would take {:.2} GiB, more than `evaluation.memory_budget_mib: {}`",
            bytes as f64 / (1u64 << 30) as f64,
            budget >> 20
        )
    };
    match p.mode {
        PlannerMode::Exact if fits => Ok(PlannerMode::Exact),
        PlannerMode::Exact if s.num_robots() > MAX_DENSE_ROBOTS => Err(format!(
            "resilient_planner: mode exact plans with 2^N alive sets, N <= {MAX_DENSE_ROBOTS}; robots.count is {} (mode: auto switches to sampled failure histories)",
            s.num_robots()
        )),
        PlannerMode::Exact => Err(over("exact", exact_table_bytes(s, p))
            + " (mode: auto switches to sampled failure histories)"),
        PlannerMode::Auto if fits => Ok(PlannerMode::Exact),
        _ if sampled_fits => Ok(PlannerMode::Sampled),
        _ => Err(over(
            "sampled",
            Sampled::table_bytes(s, p.failure_samples, p.construct_horizon),
        ) + " (fewer failure_samples would fit)"),
    }
}

impl Default for ResilientPlannerParams {
    fn default() -> Self {
        ResilientPlannerParams {
            construct_horizon: 4,
            construct_score: ConstructScore::Potential,
            construct_passes: 1,
            window: 4,
            max_sweeps: 30,
            polish_evaluations: 3000,
            rebuilds: 0,
            rebuild_horizon: None,
            mode: PlannerMode::Auto,
            failure_samples: 32,
            sampled_rebuilds: 1,
            exchanges: 0,
            kicks: 0,
            reroutes: 0,
            guided_kicks: 0,
            pair_window: 0,
            shifts: 0,
            shift_span: 48,
            kick_shifts: false,
        }
    }
}

/// The `resilient_planner` algorithm.
pub struct ResilientPlanner(pub ResilientPlannerParams);

/// What a planning run did.
#[derive(Debug, Clone, Default)]
pub struct PlanStats {
    /// `E[T]` after construction (planner's objective).
    pub constructed: f64,
    /// `E[T]` after local search (planner's objective).
    pub planned: f64,
    /// Local-search sweeps done.
    pub sweeps: usize,
    /// Improving moves accepted.
    pub accepted: usize,
    /// Candidate windows scored (complete walks).
    pub candidates: u64,
    /// Exact evaluations in the polishes (of every plan polished).
    pub polish_evaluations: usize,
    /// Ruin-and-recreate rebuilds that improved the plan.
    pub rebuilds_kept: usize,
    /// Suffix exchanges between robots accepted.
    pub exchanges: usize,
    /// Exchange candidates scored.
    pub exchange_candidates: u64,
    /// Kicks of the iterated local search that improved the plan.
    pub kicks_kept: usize,
    /// Whole-path re-routes that improved the plan.
    pub reroutes_kept: usize,
    /// Guided kicks that improved the plan.
    pub guided_kept: usize,
    /// Two-robot windows kept.
    pub pair_moves: usize,
    /// Time shifts kept.
    pub shifts_kept: usize,
    /// Kicks kept with a time shift after their descent.
    pub kick_shifts_kept: usize,
}

impl Algorithm for ResilientPlanner {
    fn name(&self) -> &'static str {
        "resilient_planner"
    }
    fn check_params(&self, problems: &mut ParamProblems) {
        problems.at_least("construct_horizon", self.0.construct_horizon as u64, 1);
        problems.at_least("construct_passes", self.0.construct_passes as u64, 1);
        problems.at_least("shift_span", self.0.shift_span as u64, 1);
        let kicks = self.0.kicks + self.0.guided_kicks;
        problems.require(!self.0.kick_shifts || kicks > 0, "kick_shifts", || {
            "shifts the kicked robot after each kick: it needs `kicks` or `guided_kicks` above 0".into()
        });
        problems.at_least("window", self.0.window as u64, 1);
        if let Some(h) = self.0.rebuild_horizon {
            problems.at_least("rebuild_horizon", h as u64, 1);
        }
        problems.at_least("failure_samples", self.0.failure_samples as u64, 1);
        problems.require(self.0.pair_window <= 3, "pair_window", || {
            format!(
                "must be at most 3 (a window of two robots scores every pair of their walks: about 25^steps on MUSEUM), got {}",
                self.0.pair_window
            )
        });
        problems.require(self.0.failure_samples <= 1 << 16, "failure_samples", || {
            format!("must be at most 65536, got {}", self.0.failure_samples)
        });
    }
    fn check_scenario(&self, s: &Scenario, problems: &mut ParamProblems) {
        // several targets are allowed: E[number caught] = K P(capture), and
        // optimising E[T] still favours early capture
        problems.require(
            self.0.mode != PlannerMode::Exact || s.num_robots() <= MAX_DENSE_ROBOTS,
            "mode",
            || {
                format!(
                    "exact plans with 2^N alive sets; robots.count is {}, at most {MAX_DENSE_ROBOTS} (mode: auto samples failure histories beyond)",
                    s.num_robots()
                )
            },
        );
    }
    fn prepare(&self, s: &Scenario, ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        let mode =
            choose_mode(s, &self.0, ctx.planners.memory_bytes()).map_err(anyhow::Error::msg)?;
        if mode == PlannerMode::Sampled {
            return Ok(prepare_sampled(s, &self.0, ctx));
        }
        let (paths, stats) = plan(s, &self.0);
        let limits = ExactLimits {
            memory_bytes: ctx.planners.memory_bytes(),
            ..Default::default()
        };
        let ex = exact::evaluate(s, &paths, &limits).ok();
        let mut extras = serde_json::Map::new();
        extras.insert("greedy_paths".into(), paths_to_json(s, &paths));
        let approx = dense_exact_reason(s).is_some();
        extras.insert(
            "planner_objective".into(),
            (if approx {
                "withdraw approximation, then exact polish"
            } else {
                "exact"
            })
            .into(),
        );
        let tm = s.t_max as f64;
        extras.insert(
            "constructed_resiliency_score".into(),
            (stats.constructed / tm).into(),
        );
        extras.insert(
            "planned_resiliency_score".into(),
            (stats.planned / tm).into(),
        );
        if let Some(e) = ex {
            extras.insert(
                "planned_exact_resiliency_score".into(),
                e.resiliency_score.into(),
            );
        }
        extras.insert("sweeps".into(), stats.sweeps.into());
        extras.insert("accepted_moves".into(), stats.accepted.into());
        extras.insert("candidates_scored".into(), stats.candidates.into());
        extras.insert("rebuilds_kept".into(), stats.rebuilds_kept.into());
        // only when asked for: results of the default search keep their keys
        if self.0.exchanges > 0 {
            extras.insert("exchanges".into(), stats.exchanges.into());
        }
        if self.0.kicks > 0 {
            extras.insert("kicks_kept".into(), stats.kicks_kept.into());
        }
        if self.0.guided_kicks > 0 {
            extras.insert("guided_kicks_kept".into(), stats.guided_kept.into());
        }
        if self.0.reroutes > 0 {
            extras.insert("reroutes_kept".into(), stats.reroutes_kept.into());
        }
        if self.0.pair_window > 0 {
            extras.insert("pair_moves".into(), stats.pair_moves.into());
        }
        if self.0.shifts > 0 {
            extras.insert("shifts_kept".into(), stats.shifts_kept.into());
        }
        if self.0.kick_shifts {
            extras.insert("kick_shifts_kept".into(), stats.kick_shifts_kept.into());
        }
        if approx {
            extras.insert("polish_evaluations".into(), stats.polish_evaluations.into());
        }
        Ok(Prepared {
            policy: Policy::FixedPaths(paths),
            extras,
            artifacts: Vec::new(),
            exact_stand_in: None,
        })
    }
}

/// The scalable mode's plan and its extras.
fn prepare_sampled(s: &Scenario, p: &ResilientPlannerParams, ctx: &PrepareContext) -> Prepared {
    let (paths, st) = sampled::plan(
        s,
        p.failure_samples,
        p.construct_horizon.max(1),
        p.sampled_rebuilds,
        ctx.seed,
        ctx.cell_key,
    );
    let tm = s.t_max as f64;
    let mut extras = serde_json::Map::new();
    extras.insert("greedy_paths".into(), paths_to_json(s, &paths));
    extras.insert(
        "planner_objective".into(),
        format!(
            "sampled: {} failure histories (N = {}; exact tables beyond the budget or N > {MAX_DENSE_ROBOTS})",
            p.failure_samples,
            s.num_robots()
        )
        .into(),
    );
    extras.insert(
        "constructed_resiliency_score".into(),
        (st.constructed / tm).into(),
    );
    extras.insert("planned_resiliency_score".into(), (st.planned / tm).into());
    extras.insert("rebuilds_kept".into(), st.rebuilds_kept.into());
    Prepared {
        policy: Policy::FixedPaths(paths),
        extras,
        artifacts: Vec::new(),
        exact_stand_in: None,
    }
}

/// Plans fixed paths (padded to `t_max + 1`) for `s`.
pub fn plan(s: &Scenario, p: &ResilientPlannerParams) -> (Vec<Vec<NodeId>>, PlanStats) {
    let approx = dense_exact_reason(s).is_some();
    let mut sw = s.clone();
    if approx {
        sw.failure.failed_robots = FailedRobots::Withdraw;
    }
    let mut d = Dense::new(&sw);
    let mut stats = PlanStats::default();
    let paths = construct(&mut d, p.construct_horizon.max(1), p.construct_score);
    let mut tables = Tables::new(&mut d, paths);
    // further passes: each robot's path built again against the others'
    // finished ones, kept on an exact gain (no descent in between)
    let h = p.construct_horizon.max(1);
    let passes = p.construct_passes.saturating_sub(1);
    whole_path_rounds(
        &mut d,
        &mut tables,
        p,
        passes,
        None,
        &mut stats,
        |d, paths, r| {
            let mut cand = paths.to_vec();
            construct_robot(d, &mut cand, r, h, p.construct_score);
            Some(cand)
        },
    );
    tables.settle(&mut d);
    stats.constructed = tables.mean_capture_time();
    local_search(
        &mut d,
        &mut tables,
        p.window.max(1),
        p.max_sweeps,
        &mut stats,
    );
    // on a `withdraw` stand-in the opt-in moves' gains are the stand-in's:
    // the plans before them are polished too, and the best kept (below)
    let opt_in = [
        p.exchanges,
        p.kicks,
        p.guided_kicks,
        p.reroutes,
        p.rebuilds,
        p.shifts,
    ]
    .iter()
    .any(|&x| x > 0);
    let default_plan = (approx && opt_in).then(|| tables.paths.clone());
    // exchanges: two robots swap their path suffixes where their nodes
    // allow it (a move no window of one robot can make), then descend again
    for _ in 0..p.exchanges {
        tables.settle(&mut d);
        let Some((r1, r2, t)) = best_exchange(&mut d, &tables, &mut stats) else {
            break;
        };
        let mut paths = std::mem::take(&mut tables.paths);
        exchange_suffixes(&mut paths, r1, r2, t);
        tables = Tables::new(&mut d, paths);
        stats.exchanges += 1;
        local_search(
            &mut d,
            &mut tables,
            p.window.max(1),
            p.max_sweeps,
            &mut stats,
        );
    }
    iterated_local_search(&mut d, &mut tables, p, &mut stats);
    shift_rounds(&mut d, &mut tables, p, &mut stats);
    reroute_rounds(&mut d, &mut tables, p, &mut stats);
    // ruin and recreate: re-build one robot's path against the others,
    // descend from its windows (others' as changes reach them), keep if better
    let rebuild_h = p.rebuild_horizon.unwrap_or(p.construct_horizon).max(1);
    stats.rebuilds_kept += whole_path_rounds(
        &mut d,
        &mut tables,
        p,
        p.rebuilds,
        Some(p.window.max(1)),
        &mut stats,
        |d, paths, r| {
            let mut cand = paths.to_vec();
            construct_robot(d, &mut cand, r, rebuild_h, p.construct_score);
            Some(cand)
        },
    );
    let before_pairs = (approx && p.pair_window > 0)
        .then(|| tables.paths.clone())
        .filter(|b| default_plan.as_ref() != Some(b));
    pair_descent(&mut d, &mut tables, p, &mut stats);
    tables.settle(&mut d);
    stats.planned = tables.mean_capture_time();
    let mut paths = tables.paths;
    if approx {
        // an earlier plan the later moves left as it was needs no second polish
        let earlier = [default_plan, before_pairs].map(|e| e.filter(|e| *e != paths));
        polish(s, &mut paths, p.polish_evaluations, &mut stats);
        let kept = best_polished(s, p, &mut paths, earlier, &mut stats);
        // a plan from before a move keeps none of that move's gains
        if kept <= Stage::BeforePairs {
            stats.pair_moves = 0;
        }
        if kept == Stage::Default {
            stats.exchanges = 0;
            stats.kicks_kept = 0;
            stats.guided_kept = 0;
            stats.reroutes_kept = 0;
            stats.rebuilds_kept = 0;
            stats.shifts_kept = 0;
            stats.kick_shifts_kept = 0;
        }
        if let Ok(e) = exact::evaluate(s, &paths, &ExactLimits::default()) {
            stats.planned = e.mean_capture_time;
        }
    }
    (paths, stats)
}

/// The stages of [`plan`] whose plans a `withdraw` stand-in compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Stage {
    /// After the default construction and local search.
    Default,
    /// After every opt-in move but the pair windows.
    BeforePairs,
    /// After everything.
    Final,
}

/// On a `withdraw` stand-in (stationary sensors with in-execution
/// failures) a move's gain is the stand-in's, not the scenario's: the plans
/// of the earlier stages (`earlier`: the default search's and the one before
/// the pair windows, where they ran) are polished too, and `paths` (the
/// final plan, polished) becomes the one of least exact `E[T]`, the earliest
/// on a tie, so no opt-in move ends worse than the search without it (a
/// plan the exact evaluation cannot score is never chosen over the final
/// one). Returns the stage kept.
fn best_polished(
    s: &Scenario,
    p: &ResilientPlannerParams,
    paths: &mut Vec<Vec<NodeId>>,
    earlier: [Option<Vec<Vec<NodeId>>>; 2],
    stats: &mut PlanStats,
) -> Stage {
    let e = |paths: &[Vec<NodeId>]| {
        exact::evaluate(s, paths, &ExactLimits::default())
            .map(|e| e.mean_capture_time)
            .ok()
            .filter(|v| !v.is_nan())
            .unwrap_or(f64::INFINITY)
    };
    let mut best = (e(paths), Stage::Final);
    let mut kept = None;
    for (plan, stage) in earlier
        .into_iter()
        .zip([Stage::Default, Stage::BeforePairs])
    {
        let Some(mut plan) = plan else { continue };
        polish(s, &mut plan, p.polish_evaluations, stats);
        let v = e(&plan);
        // least `E[T]`, then the earliest stage (stages order as they run)
        if v.is_finite() && (v, stage) < best {
            best = (v, stage);
            kept = Some(plan);
        }
    }
    if let Some(plan) = kept {
        *paths = plan;
    }
    best.1
}

/// `p.shifts` rounds over the robots: each robot's best time shift
/// ([`shift::best_shift`]), then a local search from its windows near the
/// shift (the others' as its changes reach them), kept on a strict exact
/// gain; stops after a round that keeps none.
fn shift_rounds(d: &mut Dense, tb: &mut Tables, p: &ResilientPlannerParams, stats: &mut PlanStats) {
    let tm = d.s.t_max as usize;
    for _ in 0..p.shifts {
        let mut kept = false;
        for r in 0..d.nr {
            tb.settle(d);
            let before = tb.mean_capture_time();
            let bound = before - 1e-10 * before.max(1.0);
            let Some(sh) = shift::best_shift(d, tb, r, p.shift_span, None, bound) else {
                continue;
            };
            tb.begin();
            tb.apply(r, sh.a, &sh.nodes);
            let reach = p.window.max(1) + 2;
            let b = sh.a + sh.nodes.len() - 1;
            let start = Start::near(Some(r), (sh.a, b), reach, tm);
            local_search_in(d, tb, p.window.max(1), p.max_sweeps, stats, start);
            tb.settle(d);
            if tb.mean_capture_time() < bound {
                tb.commit();
                stats.shifts_kept += 1;
                kept = true;
            } else {
                tb.rollback();
            }
        }
        if !kept {
            break;
        }
    }
}

/// `p.reroutes` rounds: every robot's whole route re-planned by
/// [`reroute::Others::route`] against the others, descended from (its windows
/// first) and kept on a strict exact gain; stops early once a round keeps none.
fn reroute_rounds(
    d: &mut Dense,
    tables: &mut Tables,
    p: &ResilientPlannerParams,
    stats: &mut PlanStats,
) {
    let tm = d.s.t_max as usize;
    if tm == 0 || !reroute::applies(d.s) {
        return;
    }
    let w = Some(p.window.max(1));
    stats.reroutes_kept += whole_path_rounds(d, tables, p, p.reroutes, w, stats, |d, paths, r| {
        let others = reroute::Others::new(d.s, paths, r)?;
        let mut cand = paths.to_vec();
        cand[r][1..].copy_from_slice(&others.route(d.s, &paths[r], 1, tm));
        (cand[r] != paths[r]).then_some(cand)
    });
}

/// Up to `rounds` rounds over the robots: `propose` gives a new plan that
/// changes robot `r`'s whole path (`None`: nothing to try), which is
/// descended from with windows of `window` steps (that robot's windows
/// first, the others' as its changes reach them; `None`: not descended)
/// and kept on a strict exact gain. Stops after a round that keeps none;
/// returns how many were kept. Rebuilds, re-routes and the construction's
/// later passes are this loop with their own proposals.
fn whole_path_rounds(
    d: &mut Dense,
    tables: &mut Tables,
    p: &ResilientPlannerParams,
    rounds: usize,
    window: Option<usize>,
    stats: &mut PlanStats,
    mut propose: impl FnMut(&mut Dense, &[Vec<NodeId>], usize) -> Option<Vec<Vec<NodeId>>>,
) -> usize {
    let mut kept = 0;
    for _ in 0..rounds {
        let mut better = false;
        for r in 0..d.nr {
            let Some(cand) = propose(d, &tables.paths, r) else {
                continue;
            };
            let mut t2 = Tables::new(d, cand);
            if let Some(w) = window {
                let start = Start {
                    robot: Some(r),
                    ..Start::ALL
                };
                local_search_in(d, &mut t2, w, p.max_sweeps, stats, start);
            }
            t2.settle(d);
            tables.settle(d);
            let cur = tables.mean_capture_time();
            if t2.mean_capture_time() < cur - 1e-10 * cur.max(1.0) {
                *tables = t2;
                kept += 1;
                better = true;
            }
        }
        if !better {
            break;
        }
    }
    kept
}

/// Windows of two robots at once (`p.pair_window` steps at most): for every
/// pair `r1 < r2`, start `a` and length, the best combination of their
/// walks that re-join their paths ([`window_dfs`], scored densely against
/// the exact `E[T]`), kept on a strict gain and followed by a local search
/// around it; sweeps until none improves (`p.max_sweeps`). A move no
/// window of one robot can make: both robots' routes change together.
fn pair_descent(d: &mut Dense, tb: &mut Tables, p: &ResilientPlannerParams, stats: &mut PlanStats) {
    let (nr, tm) = (d.nr, d.s.t_max as usize);
    if p.pair_window == 0 || nr < 2 || tm == 0 {
        return;
    }
    let mut bufs = WindowBufs::new(d, p.pair_window);
    let reach = p.window.max(1) + 2;
    for _ in 0..p.max_sweeps {
        let mut improved = false;
        for r1 in 0..nr {
            for r2 in r1 + 1..nr {
                for a in 1..=tm {
                    for l in 1..=p.pair_window.min(tm + 1 - a) {
                        let b = a + l - 1;
                        let robots = [r1, r2];
                        let (walk, candidates) = dense_window(d, tb, &robots, (a, b), &mut bufs);
                        stats.candidates += candidates;
                        if walk.is_empty() {
                            continue;
                        }
                        tb.apply(r1, a, &walk[..l]);
                        tb.apply(r2, a, &walk[l..]);
                        stats.pair_moves += 1;
                        improved = true;
                        let start = Start::near(None, (a, b), reach, tm);
                        local_search_in(d, tb, p.window.max(1), p.max_sweeps, stats, start);
                    }
                }
            }
        }
        if !improved {
            break;
        }
    }
}

/// Robots `r1` and `r2` exchange their nodes at every step after `t`.
fn exchange_suffixes(paths: &mut [Vec<NodeId>], r1: usize, r2: usize, t: usize) {
    let tail: Vec<NodeId> = paths[r1][t + 1..].to_vec();
    let other: Vec<NodeId> = paths[r2][t + 1..].to_vec();
    paths[r1][t + 1..].copy_from_slice(&other);
    paths[r2][t + 1..].copy_from_slice(&tail);
}

/// The best strictly improving suffix exchange `(r1, r2, t)`: robots `r1 <
/// r2` swap their nodes after step `t`, legal when each one's node at `t`
/// is the other's at `t + 1` or next to it. Scored exactly from the cached
/// `M_t` forward to `t_max`, abandoned once the partial sum exceeds the best
/// (every term is non-negative). Ties keep the first in `(t, r1, r2)` order.
fn best_exchange(
    d: &mut Dense,
    tb: &Tables,
    stats: &mut PlanStats,
) -> Option<(usize, usize, usize)> {
    let s = d.s;
    let g = &*s.graph;
    let tm = s.t_max as usize;
    let nr = d.nr;
    let len = d.len();
    let cur = tb.mean_capture_time();
    let mut best = cur - 1e-10 * cur.max(1.0);
    let mut found = None;
    let (mut a, mut b) = (vec![0.0; len], vec![0.0; len]);
    let mut scratch = vec![0.0; len];
    let (mut prev, mut pos) = (Vec::with_capacity(nr), Vec::with_capacity(nr));
    let p = &tb.paths;
    for t in 0..tm.saturating_sub(1) {
        for r1 in 0..nr {
            for r2 in r1 + 1..nr {
                let ok = g.is_move(p[r1][t], p[r2][t + 1]) && g.is_move(p[r2][t], p[r1][t + 1]);
                if !ok || p[r1][t + 1..] == p[r2][t + 1..] {
                    continue;
                }
                stats.exchange_candidates += 1;
                let node = |r: usize, u: usize| -> NodeId {
                    if u <= t {
                        p[r][u]
                    } else if r == r1 {
                        p[r2][u]
                    } else if r == r2 {
                        p[r1][u]
                    } else {
                        p[r][u]
                    }
                };
                a.copy_from_slice(tb.forward(t));
                let mut total = tb.prefix(t);
                for u in t + 1..tm {
                    prev.clear();
                    pos.clear();
                    prev.extend((0..nr).map(|r| node(r, u - 1)));
                    pos.extend((0..nr).map(|r| node(r, u)));
                    d.step_from(u as u32, (&prev, &pos), &a, &mut scratch, &mut b, None);
                    std::mem::swap(&mut a, &mut b);
                    total += d.total(&a);
                    if total >= best {
                        break;
                    }
                }
                if total < best {
                    best = total;
                    found = Some((r1, r2, t));
                }
            }
        }
    }
    found
}

/// Step 1: sequential receding-horizon construction on the exact objective.
fn construct(d: &mut Dense, h: usize, score: ConstructScore) -> Vec<Vec<NodeId>> {
    let s = d.s;
    let tm = s.t_max as usize;
    let mut paths: Vec<Vec<NodeId>> = s.starts.iter().map(|&v| vec![v; tm + 1]).collect();
    for i in 0..d.nr {
        construct_robot(d, &mut paths, i, h, score);
    }
    paths
}

/// Re-builds robot `i`'s whole path by the construction, the others fixed.
fn construct_robot(
    d: &mut Dense,
    paths: &mut [Vec<NodeId>],
    i: usize,
    h: usize,
    score: ConstructScore,
) {
    let s = d.s;
    let tm = s.t_max as usize;
    let mut bufs = WindowBufs::new(d, h);
    let (mut prev, mut pos) = (Vec::new(), Vec::new());
    let start = paths[i][0];
    for q in paths[i].iter_mut() {
        *q = start;
    }
    // `exact_tail`: the backward values of the others' plan, read in the
    // alive sets without robot `i` (which its path does not touch)
    let without_i = (score == ConstructScore::ExactTail).then(|| {
        let mut tb = Tables::without_alpha(d, paths.to_vec());
        tb.ready(d, 0, 0);
        tb
    });
    // where mass cannot leave the alive sets containing robot `i`, the
    // other sets' mass is the same whatever `i` does: the walks are then
    // scored on robot `i`'s sets alone (every score shifts by the same
    // amount, to rounding, far inside the 1e-12 tie margin), and stepped
    // on them alone where a step works set by set (a reactive target, the
    // swap rule; otherwise every set is moved at once anyway)
    let only = (d.delta_sets(i).len() < d.ns).then_some(1 << i);
    d.initial(&mut bufs.m[0]);
    for t in 1..=tm {
        let depth = h.min(tm + 1 - t);
        let mut best = (f64::INFINITY, paths[i][t - 1]);
        let mut walk = vec![0; depth];
        construct_dfs(
            d,
            paths,
            (i, only, without_i.as_ref()),
            t,
            depth,
            0,
            0.0,
            &mut walk,
            &mut bufs,
            &mut best,
        );
        let x = best.1;
        for q in paths[i][t..].iter_mut() {
            *q = x;
        }
        team_at(paths, t - 1, i, paths[i][t - 1], &mut prev);
        team_at(paths, t, i, x, &mut pos);
        let WindowBufs { m, scratch, .. } = &mut bufs;
        scratch.copy_from_slice(&m[0]);
        d.step(t as u32, &prev, &pos, scratch, &mut m[0]);
    }
}

#[allow(clippy::too_many_arguments)]
fn construct_dfs(
    d: &mut Dense,
    paths: &[Vec<NodeId>],
    (i, only, without_i): (usize, Option<u32>, Option<&Tables>),
    t0: usize,
    depth: usize,
    k: usize,
    acc: f64,
    walk: &mut Vec<NodeId>,
    bufs: &mut WindowBufs,
    best: &mut (f64, NodeId),
) {
    let s = d.s;
    let tm = s.t_max as usize;
    let g = &*s.graph;
    let t = t0 + k;
    let from = if k == 0 {
        paths[i][t0 - 1]
    } else {
        walk[k - 1]
    };
    let (mut prev, mut pos) = (Vec::with_capacity(d.nr), Vec::with_capacity(d.nr));
    team_at(paths, t - 1, i, from, &mut prev);
    // every move from `from` shares the target's step up to the capture
    // (without the swap rule)
    let shared = !d.moves_see_new_nodes();
    let mut moved_rows = None;
    if shared {
        let WindowBufs { m, moved, scratch } = &mut *bufs;
        moved_rows = d.step_from_uncaught(t as u32, &prev, (&m[k], scratch), &mut moved[k], only);
    }
    for &x in g.closed_neighbourhood(from) {
        let x = x as NodeId;
        walk[k] = x;
        team_at(paths, t, i, x, &mut pos);
        let WindowBufs { m, moved, scratch } = &mut *bufs;
        let (lo, hi) = m.split_at_mut(k + 1);
        if shared {
            d.capture_into(&moved[k], &pos, &mut hi[0], moved_rows);
        } else {
            d.step_from(t as u32, (&prev, &pos), &lo[k], scratch, &mut hi[0], only);
        }
        let hi = &hi[0];
        let here = if t >= tm {
            0.0
        } else if only.is_some() {
            (0..d.ns)
                .filter(|&a| a >> i & 1 == 1)
                .map(|a| d.set_total(hi, a))
                .fold(0.0, |x, y| x + y)
        } else {
            d.total(hi)
        };
        let acc2 = acc + here;
        if let (true, Some(tb)) = (k + 1 == depth, without_i) {
            // what the walk's mass costs after it with robot i gone
            // (`W_t` counts step t's own term, `here`)
            let (n, ns) = (d.n, d.ns);
            let w = tb.backward(t);
            let mut future = 0.0;
            for a in (0..ns).filter(|&a| only.is_none() || a >> i & 1 == 1) {
                let b = a & !(1 << i);
                for v in 0..n {
                    future += hi[v * ns + a] * w[v * ns + b];
                }
            }
            let score = acc + future;
            if score < best.0 - 1e-12 {
                *best = (score, walk[0]);
            }
        } else if k + 1 == depth {
            // terminal term: mass robot i could still reach, near its last node
            let row = g.distances_from(x);
            let (n, ns) = (d.n, d.ns);
            let mut pot = 0.0;
            for a in (0..ns).filter(|&a| a >> i & 1 == 1) {
                for v in 0..n {
                    let m = hi[v * ns + a];
                    if m > 0.0 {
                        pot += m * HALF_POW[(row[v] as usize).min(63)];
                    }
                }
            }
            let score = acc2 - depth as f64 * pot;
            if score < best.0 - 1e-12 {
                *best = (score, walk[0]);
            }
        } else {
            construct_dfs(
                d,
                paths,
                (i, only, without_i),
                t0,
                depth,
                k + 1,
                acc2,
                walk,
                bufs,
                best,
            );
        }
    }
}

const HALF_POW: [f64; 64] = {
    let mut t = [0.0; 64];
    let mut i = 0;
    let mut x = 1.0;
    while i < 64 {
        t[i] = x;
        x *= 0.5;
        i += 1;
    }
    t
};

/// A window of the dense search: the robots `robots` (one, or two at
/// once) re-route their steps `a..=b` together.
struct Window<'b> {
    robots: &'b [usize],
    a: usize,
    b: usize,
    base: f64,
    best: f64,
    /// The best walks so far, robot after robot (`b - a + 1` nodes each).
    best_walk: Vec<NodeId>,
    /// The walks being built, laid out as `best_walk`.
    walk: Vec<NodeId>,
    bufs: &'b mut WindowBufs,
    candidates: u64,
}

/// The dense window search's state vectors: `m[k]`, the team's mass after
/// the window's first `k` steps; `moved[k]`, the mass of step `k + 1`
/// before its capture (common to every move at that step); scratch.
struct WindowBufs {
    m: Vec<Vec<f64>>,
    moved: Vec<Vec<f64>>,
    scratch: Vec<f64>,
}

impl WindowBufs {
    /// Buffers for windows (or a construction's look-ahead) of up to
    /// `window` steps.
    fn new(d: &Dense, window: usize) -> Self {
        let len = d.len();
        WindowBufs {
            m: vec![vec![0.0; len]; window + 2],
            moved: vec![vec![0.0; len]; window + 1],
            scratch: vec![0.0; len],
        }
    }
}

/// A random walk for steps `a..=b` of `path` from its node at `a - 1` that
/// can still re-join it at `b + 1` (free at `t_max`); `next(m)` draws from `0..m`.
fn random_stretch(
    g: &Graph,
    path: &[NodeId],
    (a, b): (usize, usize),
    next: &mut impl FnMut(usize) -> usize,
) -> Vec<NodeId> {
    let rejoin = path.get(b + 1).copied();
    let mut walk = Vec::with_capacity(b + 1 - a);
    let mut from = path[a - 1];
    for t in a..=b {
        let moves: Vec<NodeId> = g
            .closed_neighbourhood(from)
            .iter()
            .map(|&x| x as NodeId)
            .filter(|&x| rejoin.is_none_or(|y| g.distance(x, y) as usize <= b + 1 - t))
            .collect();
        from = moves[next(moves.len())];
        walk.push(from);
    }
    walk
}

/// Iterated local search: `p.kicks` random and `p.guided_kicks` guided
/// kicks, interleaved evenly. A random kick re-routes one robot's stretch of
/// 3-12 steps by a random walk that re-joins its path; a guided one
/// re-routes a stretch of 6-30 steps by the linearised best response
/// ([`reroute::Others::route`]). Fixed-seed generators pick robot, start,
/// length and walk (deterministic). Each kick is followed by a descent that
/// examines at first only the kicked robot's windows near the kick (window
/// `p.window` after a random kick, at most 3 after a guided one: measured
/// best per CPU second, docs/planners.md), and the result is kept only if
/// the exact `E[T]` strictly improves (else the tables are restored).
fn iterated_local_search(
    d: &mut Dense,
    tb: &mut Tables,
    p: &ResilientPlannerParams,
    stats: &mut PlanStats,
) {
    let s = d.s;
    let g = &*s.graph;
    let tm = s.t_max as usize;
    if tm < 2 || d.nr == 0 {
        return;
    }
    let generator = |seed: u64| {
        let mut state = seed;
        move |m: usize| -> usize {
            state = crate::rng::mix(state);
            (state % m as u64) as usize
        }
    };
    let mut next = generator(0x9E37_79B9_7F4A_7C15);
    let mut next_guided = generator(0x2545_F491_4F6C_DD1D);
    let guided_total = if reroute::applies(s) {
        p.guided_kicks
    } else {
        0
    };
    let total = p.kicks + guided_total;
    // the other robots' tables of the last guided kick's robot (one set of
    // tables at most: half the size of the plan's own)
    let mut cache: Option<reroute::Others> = None;
    for i in 0..total {
        // Bresenham: the guided kicks spread evenly among the random ones
        let guided = (i + 1) * guided_total / total > i * guided_total / total;
        let (r, a, b, walk) = if guided {
            let r = next_guided(d.nr);
            let len = 6 + next_guided(25);
            let a = 1 + next_guided(tm);
            let b = (a + len - 1).min(tm);
            if !cache
                .as_ref()
                .is_some_and(|o| o.robot() == r && o.matches(&tb.paths))
            {
                cache = reroute::Others::new(s, &tb.paths, r);
            }
            let Some(others) = cache.as_ref() else {
                continue;
            };
            (r, a, b, others.route(s, &tb.paths[r], a, b))
        } else {
            let r = next(d.nr);
            let len = 3 + next(10);
            let a = 1 + next(tm);
            let b = (a + len - 1).min(tm);
            (r, a, b, random_stretch(g, &tb.paths[r], (a, b), &mut next))
        };
        if walk[..] == tb.paths[r][a..=b] {
            continue;
        }
        tb.settle(d);
        let before = tb.mean_capture_time();
        tb.begin();
        tb.apply(r, a, &walk);
        let w = if guided {
            p.window.clamp(1, 3)
        } else {
            p.window.max(1)
        };
        let reach = w + 2;
        let start = Start::near(Some(r), (a, b), reach, tm);
        local_search_in(d, tb, w, p.max_sweeps, stats, start);
        let mut shifted = None;
        if p.kick_shifts {
            tb.settle(d);
            let now = tb.mean_capture_time();
            let near = start.steps;
            let bound = now - 1e-10 * now.max(1.0);
            shifted = shift::best_shift(d, tb, r, p.shift_span, near, bound);
            if let Some(sh) = &shifted {
                tb.apply(r, sh.a, &sh.nodes);
                let b = sh.a + sh.nodes.len() - 1;
                let start = Start::near(Some(r), (sh.a, b), reach, tm);
                local_search_in(d, tb, w, p.max_sweeps, stats, start);
            }
        }
        tb.settle(d);
        if tb.mean_capture_time() < before - 1e-10 * before.max(1.0) {
            tb.commit();
            if guided {
                stats.guided_kept += 1;
            } else {
                stats.kicks_kept += 1;
            }
            if shifted.is_some() {
                stats.kick_shifts_kept += 1;
            }
        } else {
            tb.rollback();
        }
    }
}

/// Step 2: best-improvement coordinate descent over windows.
fn local_search(
    d: &mut Dense,
    tb: &mut Tables,
    max_window: usize,
    max_sweeps: usize,
    stats: &mut PlanStats,
) {
    local_search_in(d, tb, max_window, max_sweeps, stats, Start::ALL);
}

/// Which window starts a descent examines first (later sweeps follow the changes).
#[derive(Clone, Copy)]
struct Start {
    /// Steps `lo..=hi` only (`None`: all).
    steps: Option<(usize, usize)>,
    /// This robot's windows only (`None`: every robot's).
    robot: Option<usize>,
}

impl Start {
    const ALL: Start = Start {
        steps: None,
        robot: None,
    };

    /// The window starts within `reach` steps of a change at steps `a..=b`
    /// (clamped to `1..=t_max`), of `robot`'s windows (`None`: everyone's).
    fn near(robot: Option<usize>, (a, b): (usize, usize), reach: usize, tm: usize) -> Start {
        Start {
            steps: Some((a.saturating_sub(reach).max(1), (b + reach).min(tm))),
            robot,
        }
    }
}

/// [`local_search`], examining at first only the window starts of `start`;
/// later sweeps follow the changes.
fn local_search_in(
    d: &mut Dense,
    tb: &mut Tables,
    max_window: usize,
    max_sweeps: usize,
    stats: &mut PlanStats,
    start: Start,
) {
    let tm = d.s.t_max as usize;
    let nr = d.nr;
    let mut bufs = WindowBufs::new(d, max_window);
    let mut deltas = vec![SparseDelta::new(d.n, d.ns); max_window + 1];
    let mut ys = vec![SparseDelta::new(d.n, d.ns); max_window + 1];
    let sets: Vec<Vec<usize>> = (0..nr).map(|r| d.delta_sets(r)).collect();
    let mut filter = CaptureFilter::default();
    // "don't look" bits: a window start is re-examined only after a change
    // nearby in time (of any robot) since it was last examined
    let (lo, hi) = start.steps.unwrap_or((1, tm));
    let mut dirty = vec![vec![false; tm + 1]; nr];
    for (q, row) in dirty.iter_mut().enumerate() {
        if start.robot.is_none_or(|o| o == q) {
            row[lo..=hi].iter_mut().for_each(|x| *x = true);
        }
    }
    let reach = max_window + 2;
    for _ in 0..max_sweeps {
        stats.sweeps += 1;
        let mut improved = false;
        for r in 0..nr {
            for a in 1..=tm {
                if !dirty[r][a] {
                    continue;
                }
                dirty[r][a] = false;
                for l in 1..=max_window {
                    let b = a + l - 1;
                    if b > tm {
                        break;
                    }
                    let (walk, candidates) = if d.local() {
                        tb.ready(d, b, b);
                        // every strict improvement is found (the first
                        // best walk, whatever the threshold below it) ...
                        let mut sw = SparseWindow {
                            r,
                            a,
                            b,
                            best: 0.0,
                            best_walk: Vec::new(),
                            walk: vec![0; l],
                            deltas: &mut deltas,
                            ys: &mut ys,
                            sets: &sets[r],
                            filter: &mut filter,
                            candidates: 0,
                        };
                        sw.deltas[0].clear();
                        sparse_dfs(d, tb, &mut sw, 0, 0.0);
                        // ... and kept if it beats `-1e-10 max(E[T], 1)`;
                        // `E[T] <= t_max`, so only a change above twice the
                        // threshold at `t_max` needs the exact `E[T]`, whose
                        // forward tables would otherwise wait (rare)
                        let kept = !sw.best_walk.is_empty()
                            && (sw.best < -2e-10 * (tm as f64).max(1.0) || {
                                tb.settle(d);
                                let cur = tb.mean_capture_time();
                                sw.best < -1e-10 * cur.max(1.0)
                            });
                        let walk = if kept { sw.best_walk } else { Vec::new() };
                        (walk, sw.candidates)
                    } else {
                        dense_window(d, tb, &[r], (a, b), &mut bufs)
                    };
                    stats.candidates += candidates;
                    if !walk.is_empty() {
                        tb.apply(r, a, &walk);
                        stats.accepted += 1;
                        improved = true;
                        let lo = a.saturating_sub(reach).max(1);
                        let hi = (b + reach).min(tm);
                        for row in dirty.iter_mut() {
                            for x in row[lo..=hi].iter_mut() {
                                *x = true;
                            }
                        }
                    }
                }
            }
        }
        if !improved {
            break;
        }
    }
}

struct SparseWindow<'b> {
    r: usize,
    a: usize,
    b: usize,
    /// Best change of `E[T]` so far (a candidate must beat it).
    best: f64,
    best_walk: Vec<NodeId>,
    walk: Vec<NodeId>,
    deltas: &'b mut Vec<SparseDelta>,
    ys: &'b mut Vec<SparseDelta>,
    /// The alive sets robot `r`'s change can reach ([`Dense::delta_sets`]).
    sets: &'b [usize],
    /// The last step's filter (one, reused: the last step does not recurse).
    filter: &'b mut CaptureFilter,
    candidates: u64,
}

/// Robot `r`'s node before step `a + k` of a window re-routing its steps
/// `a..=b` (`walk` holds the window's first `k` nodes), the node at `b + 1`
/// where the window re-joins its path (none when it runs to `t_max`), and
/// the nodes it may take at that step: neighbours from which it can still
/// re-join. Both window searches
/// enumerate their walks through here.
fn window_moves<'g>(
    g: &'g Graph,
    paths: &[Vec<NodeId>],
    r: usize,
    (a, b): (usize, usize),
    k: usize,
    walk: &[NodeId],
    tm: usize,
) -> (NodeId, Option<NodeId>, impl Iterator<Item = NodeId> + 'g) {
    let t = a + k;
    let from = if k == 0 { paths[r][a - 1] } else { walk[k - 1] };
    let rejoin = (b < tm).then(|| paths[r][b + 1]);
    let moves = g
        .closed_neighbourhood(from)
        .iter()
        .map(|&x| x as NodeId)
        .filter(move |&x| rejoin.is_none_or(|y| g.distance(x, y) as usize <= b + 1 - t));
    (from, rejoin, moves)
}

/// The window search on differences: `Delta_t = M'_t - M_t` stays
/// supported near the changed nodes, and `E' - E = sum_{a <= s < b} |Delta_s| + W_b . Delta_b`
/// (for local scenarios `L_{b+1}` does not depend on the nodes at `b`).
fn sparse_dfs(d: &mut Dense, tb: &Tables, w: &mut SparseWindow, k: usize, acc: f64) {
    let s = d.s;
    let tm = s.t_max as usize;
    let g = &*s.graph;
    let t = w.a + k;
    let r = w.r;
    let (_, _, moves) = window_moves(g, &tb.paths, r, (w.a, w.b), k, &w.walk, tm);
    let old = tb.paths[r][t];
    {
        let (dl, _) = w.deltas.split_at_mut(k + 1);
        d.y_sparse(t as u32, w.sets, &mut dl[k], &mut w.ys[k]);
    }
    let mut pos: Vec<NodeId> = tb.paths.iter().map(|q| q[t]).collect();
    // at the window's last step a move's change is `acc + W_b . Delta_b`;
    // `Delta_b` differs from `Y Delta_{b-1}` only at the few entries the
    // capture rewrites, so that dot product plus their change estimates
    // the score to rounding. A move whose estimate is not below the best
    // by more than any rounding could account for cannot be kept, and is
    // not scored exactly (the same choices, bit for bit, at a fraction of
    // the cost: most moves are worse than the plan)
    let last = (t == w.b).then(|| {
        let wb = tb.backward(t);
        let (dot, abs) = w.ys[k].dot_and_abs(wb);
        let terms = (w.sets.len() * (w.ys[k].supp.len() + 2)) as f64;
        d.capture_filter(&w.ys[k], r, old, &pos, wb, w.sets, w.filter);
        (dot, abs, (2.0 * terms + 8.0) * f64::EPSILON)
    });
    for x in moves {
        w.walk[k] = x;
        pos[r] = x;
        if let Some((dot, abs, rel)) = last {
            let (change, change_abs) =
                w.filter
                    .change(&w.ys[k], (x, old), tb.alpha(t), tb.backward(t));
            let estimate = acc + dot + change;
            let error = rel * (acc.abs() + abs + change_abs) + f64::MIN_POSITIVE;
            if estimate - error >= w.best {
                w.candidates += 1;
                continue;
            }
        }
        d.delta_capture(
            &w.ys[k],
            r,
            x,
            old,
            &pos,
            tb.alpha(t),
            w.sets,
            &mut w.deltas[k + 1],
        );
        if t == w.b {
            w.candidates += 1;
            let change = acc + w.deltas[k + 1].dot(tb.backward(t), w.sets);
            if change < w.best {
                w.best = change;
                w.best_walk = w.walk.clone();
            }
        } else {
            // t < b <= t_max; the next level reads deltas[k + 1]
            let here = w.deltas[k + 1].sum(w.sets);
            sparse_dfs(d, tb, w, k + 1, acc + here);
        }
    }
}

/// The best strict improvement of the exact `E[T]` by the robots `robots`
/// re-routing their steps `a..=b` together ([`window_dfs`] from the
/// tables' `M_{a-1}`): the walks, robot after robot (none if nothing
/// improves), and the candidates scored.
fn dense_window(
    d: &mut Dense,
    tb: &mut Tables,
    robots: &[usize],
    (a, b): (usize, usize),
    bufs: &mut WindowBufs,
) -> (Vec<NodeId>, u64) {
    let tm = d.s.t_max as usize;
    // the dense search compares whole `E[T]`s
    tb.settle(d);
    tb.ready(d, 0, (b + 1).min(tm));
    let cur = tb.mean_capture_time();
    let mut w = Window {
        robots,
        a,
        b,
        base: tb.prefix(a - 1),
        best: cur - 1e-10 * cur.max(1.0),
        best_walk: Vec::new(),
        walk: vec![0; robots.len() * (b + 1 - a)],
        bufs,
        candidates: 0,
    };
    w.bufs.m[0].copy_from_slice(tb.forward(a - 1));
    window_dfs(d, tb, &mut w, 0, 0.0);
    (w.best_walk, w.candidates)
}

/// The dense window search: every combination of the window's robots'
/// moves at step `a + k` (the first robot's outermost, each robot's in
/// [`window_moves`]' order), stepped densely from `M_{a+k-1}`, abandoned
/// once its partial `E[T]` reaches the best (every later term is
/// non-negative), and at the window's last step completed by one more step
/// and the dot product with `W_{b+1}` (or nothing, when it runs to `t_max`).
fn window_dfs(d: &mut Dense, tb: &Tables, w: &mut Window, k: usize, acc: f64) {
    let s = d.s;
    let tm = s.t_max as usize;
    let g = &*s.graph;
    let t = w.a + k;
    let l = w.b + 1 - w.a;
    let m = w.robots.len();
    // each robot's node before this step and its moves at it
    let mut from = [0; 2];
    let mut choices: [Vec<NodeId>; 2] = Default::default();
    // a window that ends before `t_max` re-joins the paths at `b + 1`
    let rejoins = w.b < tm;
    for (j, &r) in w.robots.iter().enumerate() {
        let walk = &w.walk[j * l..(j + 1) * l];
        let (f, _, moves) = window_moves(g, &tb.paths, r, (w.a, w.b), k, walk, tm);
        from[j] = f;
        choices[j].extend(moves);
        if choices[j].is_empty() {
            return;
        }
    }
    let (mut prev, mut pos) = (Vec::with_capacity(d.nr), Vec::with_capacity(d.nr));
    let mut idx = [0usize; 2];
    // the team's nodes before this step are the same for every move at
    // it: without the swap rule so is the target's step up to the capture
    let shared = !d.moves_see_new_nodes();
    // where mass cannot leave the alive sets of the window's robots, the
    // other sets are the plan's (the tables' rows): only theirs are stepped
    let rows = d.rows_for(w.robots.iter().fold(0, |m, &r| m | 1 << r));
    let mut moved_rows = None;
    if shared {
        at_t(&tb.paths, t - 1, &mut prev);
        for (j, &r) in w.robots.iter().enumerate() {
            prev[r] = from[j];
        }
        let bufs = &mut *w.bufs;
        let (m, moved) = (&bufs.m[k], &mut bufs.moved[k]);
        moved_rows = d.step_from_uncaught(t as u32, &prev, (m, &mut bufs.scratch), moved, rows);
        if moved_rows.is_some() {
            bufs.m[k + 1].copy_from_slice(tb.forward(t));
        }
    }
    // at the last step the re-join step writes only `rows`' sets: the
    // others are the plan's at `t + 1`, copied once for every move
    if rows.is_some() && t == w.b && w.b < tm {
        w.bufs.m[k + 2].copy_from_slice(tb.forward(t + 1));
    }
    'combos: loop {
        // afresh for every move: the re-join below swaps them
        at_t(&tb.paths, t - 1, &mut prev);
        at_t(&tb.paths, t, &mut pos);
        for (j, &r) in w.robots.iter().enumerate() {
            let x = choices[j][idx[j]];
            w.walk[j * l + k] = x;
            prev[r] = from[j];
            pos[r] = x;
        }
        {
            let bufs = &mut *w.bufs;
            let (lo, hi) = bufs.m.split_at_mut(k + 1);
            if shared {
                d.capture_into(&bufs.moved[k], &pos, &mut hi[0], moved_rows);
            } else {
                d.step_from(
                    t as u32,
                    (&prev, &pos),
                    &lo[k],
                    &mut bufs.scratch,
                    &mut hi[0],
                    None,
                );
            }
        }
        let here = if t < tm {
            d.total(&w.bufs.m[k + 1])
        } else {
            0.0
        };
        let acc2 = acc + here;
        // every later term is non-negative: a combination already at the
        // best is not completed
        if w.base + acc2 < w.best {
            if t == w.b {
                w.candidates += 1;
                let total = if rejoins {
                    // the team at `t + 1` is on its paths again
                    std::mem::swap(&mut prev, &mut pos);
                    at_t(&tb.paths, t + 1, &mut pos);
                    let bufs = &mut *w.bufs;
                    let (lo, hi) = bufs.m.split_at_mut(k + 2);
                    let (moves, scratch) = ((&prev[..], &pos[..]), &mut bufs.scratch[..]);
                    d.step_from((t + 1) as u32, moves, &lo[k + 1], scratch, &mut hi[0], rows);
                    let dot = d.dot(&hi[0], tb.backward(t + 1));
                    w.base + acc2 + dot
                } else {
                    w.base + acc2
                };
                if total < w.best {
                    w.best = total;
                    w.best_walk = w.walk.clone();
                }
            } else {
                window_dfs(d, tb, w, k + 1, acc2);
            }
        }
        // the next combination, the last robot's move fastest
        for j in (0..m).rev() {
            idx[j] += 1;
            if idx[j] < choices[j].len() {
                continue 'combos;
            }
            idx[j] = 0;
        }
        break;
    }
}

/// Step 3: exact re-scoring of short windows (sensors with in-execution failures).
fn polish(s: &Scenario, paths: &mut [Vec<NodeId>], budget: usize, stats: &mut PlanStats) {
    let limits = ExactLimits::default();
    let Ok(first) = exact::evaluate(s, paths, &limits) else {
        return;
    };
    let mut cur = first.mean_capture_time;
    let g = &*s.graph;
    let tm = s.t_max as usize;
    let mut used = 0usize;
    let mut improved = true;
    while improved && used < budget {
        improved = false;
        for r in 0..paths.len() {
            for a in 1..=tm {
                for l in 1..=2usize {
                    let b = a + l - 1;
                    if b > tm || used >= budget {
                        break;
                    }
                    let from = paths[r][a - 1];
                    let mut cands: Vec<Vec<NodeId>> = Vec::new();
                    for &x in g.closed_neighbourhood(from) {
                        let x = x as NodeId;
                        if l == 1 {
                            cands.push(vec![x]);
                        } else {
                            for &y in g.closed_neighbourhood(x) {
                                cands.push(vec![x, y as NodeId]);
                            }
                        }
                    }
                    let old: Vec<NodeId> = paths[r][a..=b].to_vec();
                    let mut best: Option<(f64, Vec<NodeId>)> = None;
                    for c in cands {
                        if c == old || (b < tm && !g.is_move(c[l - 1], paths[r][b + 1])) {
                            continue;
                        }
                        if used >= budget {
                            break;
                        }
                        paths[r][a..=b].copy_from_slice(&c);
                        used += 1;
                        if let Ok(e) = exact::evaluate(s, paths, &limits) {
                            let thr = best.as_ref().map_or(cur - 1e-10 * cur.max(1.0), |b| b.0);
                            if e.mean_capture_time < thr {
                                best = Some((e.mean_capture_time, c.clone()));
                            }
                        }
                    }
                    match best {
                        Some((v, c)) => {
                            paths[r][a..=b].copy_from_slice(&c);
                            cur = v;
                            stats.accepted += 1;
                            improved = true;
                        }
                        None => paths[r][a..=b].copy_from_slice(&old),
                    }
                }
            }
        }
    }
    stats.polish_evaluations += used;
}

/// Pads and returns; a helper for tests and benches.
pub fn padded(mut paths: Vec<Vec<NodeId>>, t_max: u32) -> Vec<Vec<NodeId>> {
    pad_paths(&mut paths, t_max);
    paths
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scenario(yaml: &str) -> Scenario {
        let exp = crate::config::load_text("inline.yaml", yaml, ".".as_ref(), "inline", &[])
            .expect("a valid experiment");
        exp.cells[0].scenario.clone()
    }

    /// OFFICE with `robots` robots, `t_max` `horizon` and the given target
    /// motion, capture rule and failure model (YAML flow maps).
    fn office(motion: &str, capture: &str, failure: &str, robots: usize, horizon: u32) -> Scenario {
        scenario(&format!(
            "graph: office\nrobots: {{count: {robots}}}\n\
             target: {{motion: {motion}, start: uniform}}\n\
             failure: {failure}\ncapture: {capture}\nhorizon: {horizon}\nalgorithm: resilient_planner\n"
        ))
    }

    /// Every walk of robot `r`'s window `a..=b` that [`window_moves`] allows.
    fn walks(
        g: &Graph,
        paths: &[Vec<NodeId>],
        r: usize,
        (a, b): (usize, usize),
    ) -> Vec<Vec<NodeId>> {
        let tm = paths[r].len() - 1;
        let mut out = vec![Vec::new()];
        for k in 0..=b - a {
            out = out
                .into_iter()
                .flat_map(|w: Vec<NodeId>| {
                    let (_, _, moves) = window_moves(g, paths, r, (a, b), k, &w, tm);
                    moves
                        .map(|x| {
                            let mut w2 = w.clone();
                            w2.push(x);
                            w2
                        })
                        .collect::<Vec<_>>()
                })
                .collect();
        }
        out
    }

    /// The dense window search (reactive target or the swap rule: one
    /// shared target step per state, the other alive sets from the tables)
    /// keeps a walk exactly when brute force finds a strictly better plan,
    /// and the walk it keeps is the brute-force best, to rounding.
    #[test]
    fn dense_windows_keep_the_brute_force_best_walk() {
        let cases = [
            ("reactive_adversarial", "node", "{predeployment: 0.3}"),
            (
                "reactive_adversarial",
                "node_or_swap",
                "{predeployment: 0.3}",
            ),
            ("reactive_adversarial", "node", "{in_execution: 0.1}"),
            ("random_walk", "node_or_swap", "{predeployment: 0.3}"),
            (
                "random_walk",
                "node_or_swap",
                "{predeployment: 0.2, in_execution: {schedule: [3, 12]}}",
            ),
        ];
        let (mut kept, mut windows) = (0, 0);
        for (motion, capture, failure) in cases {
            let s = office(motion, capture, failure, 3, 30);
            let mut d = Dense::new(&s);
            assert!(!d.local());
            let g = &*s.graph;
            let paths = construct(&mut d, 2, ConstructScore::Potential);
            let mut tb = Tables::new(&mut d, paths.clone());
            let mut bufs = WindowBufs::new(&d, 3);
            let tm = s.t_max as usize;
            for r in 0..d.nr {
                for a in (1..=tm).step_by(4) {
                    for b in a..(a + 3).min(tm + 1) {
                        let (walk, _) = dense_window(&mut d, &mut tb, &[r], (a, b), &mut bufs);
                        let cur = tb.mean_capture_time();
                        let mut best = f64::INFINITY;
                        for w in walks(g, &paths, r, (a, b)) {
                            let mut p2 = paths.clone();
                            p2[r][a..=b].copy_from_slice(&w);
                            best = best.min(Tables::new(&mut d, p2).mean_capture_time());
                        }
                        let threshold = cur - 1e-10 * cur.max(1.0);
                        windows += 1;
                        if walk.is_empty() {
                            assert!(
                                best >= threshold - 1e-12,
                                "{capture} {failure}: r {r}, {a}..={b}: missed {best} < {cur}"
                            );
                        } else {
                            let mut p2 = paths.clone();
                            p2[r][a..=b].copy_from_slice(&walk);
                            let e = Tables::new(&mut d, p2).mean_capture_time();
                            assert!(e < threshold && (e - best).abs() <= 1e-12 * best.max(1.0),
                                "{capture} {failure}: r {r}, {a}..={b}: kept {e}, best {best}, plan {cur}");
                            kept += 1;
                        }
                    }
                }
            }
        }
        assert!(
            kept > 10 && windows > 100,
            "only {kept} of {windows} windows improve"
        );
    }

    /// With a look-ahead as long as the horizon the `exact_tail` score of a
    /// walk is its plan's whole `E[T]`, so the construction must give each
    /// robot its brute-force best response to the others' paths (under
    /// pre-deployment and per-step failures, a reactive target and the swap
    /// rule); a second pass keeps each robot's best response and is never
    /// worse than the first.
    #[test]
    fn exact_tail_construction_over_the_whole_horizon_is_the_best_response() {
        let cases = [
            ("random_walk", "node", "{predeployment: 0.3}"),
            ("random_walk", "node", "{in_execution: 0.15}"),
            (
                "reactive_adversarial",
                "node_or_swap",
                "{predeployment: 0.2}",
            ),
        ];
        for (motion, capture, failure) in cases {
            let s = office(motion, capture, failure, 2, 6);
            let mut d = Dense::new(&s);
            let g = &*s.graph;
            let tm = s.t_max as usize;
            let e = |d: &mut Dense, paths: &[Vec<NodeId>]| {
                let mut tb = Tables::new(d, paths.to_vec());
                tb.settle(d);
                tb.mean_capture_time()
            };
            let mut paths: Vec<Vec<NodeId>> = s.starts.iter().map(|&v| vec![v; tm + 1]).collect();
            for r in 0..d.nr {
                construct_robot(&mut d, &mut paths, r, tm, ConstructScore::ExactTail);
                let got = e(&mut d, &paths);
                // every path from its start: a window over steps 1..=t_max
                let mut best = f64::INFINITY;
                for w in walks(g, &paths, r, (1, tm)) {
                    let mut p2 = paths.clone();
                    p2[r][1..].copy_from_slice(&w);
                    best = best.min(e(&mut d, &p2));
                }
                assert!(
                    (got - best).abs() <= 1e-12 * best,
                    "{motion} {capture} {failure}: robot {r} constructed {got}, best response {best}"
                );
            }
            let one = e(&mut d, &paths);
            let p2 = ResilientPlannerParams {
                construct_horizon: tm,
                construct_score: ConstructScore::ExactTail,
                construct_passes: 2,
                max_sweeps: 0,
                ..Default::default()
            };
            let (planned, st) = plan(&s, &p2);
            assert!(
                st.constructed <= one * (1.0 + 1e-12),
                "{failure}: {} > {one}",
                st.constructed
            );
            assert!((e(&mut d, &planned) - st.constructed).abs() <= 1e-12 * one);
        }
    }

    /// A look-ahead walk's `exact_tail` score is the exact `E[T]` of the
    /// plan in which the robot withdraws right after the walk, computed
    /// here apart from the backward tables the score reads: forward, with
    /// the robot's alive sets' mass moved to the sets without it after the
    /// walk's last step. The construction's first step must be the first
    /// node of the best walk, and its score that walk's `E[T]` (exactly
    /// where every alive set is scored; pre-deployment, per-step failures
    /// and both together, a reactive target, the swap rule).
    #[test]
    fn exact_tail_scores_are_the_e_t_with_the_robot_withdrawn_after_the_walk() {
        let cases = [
            ("random_walk", "node", "{predeployment: 0.3}"),
            ("random_walk", "node", "{in_execution: 0.1}"),
            (
                "random_walk",
                "node",
                "{predeployment: 0.2, in_execution: 0.05}",
            ),
            (
                "reactive_adversarial",
                "node_or_swap",
                "{in_execution: 0.1}",
            ),
        ];
        for (motion, capture, failure) in cases {
            let s = office(motion, capture, failure, 3, 16);
            let mut d = Dense::new(&s);
            let g = &*s.graph;
            let tm = s.t_max as usize;
            let (i, h) = (2, 3);
            // robots 0 and 1 on their constructed paths, robot 2 at its start
            let mut paths: Vec<Vec<NodeId>> = s.starts.iter().map(|&v| vec![v; tm + 1]).collect();
            for r in 0..i {
                construct_robot(&mut d, &mut paths, r, 2, ConstructScore::Potential);
            }
            let mut without_i = Tables::without_alpha(&mut d, paths.clone());
            without_i.ready(&mut d, 0, 0);
            let only = (d.delta_sets(i).len() < d.ns).then_some(1 << i);
            let mut bufs = WindowBufs::new(&d, h);
            d.initial(&mut bufs.m[0]);
            let mut best = (f64::INFINITY, paths[i][0]);
            let mut walk = vec![0; h];
            let args = (i, only, Some(&without_i));
            construct_dfs(
                &mut d, &paths, args, 1, h, 0, 0.0, &mut walk, &mut bufs, &mut best,
            );
            // every walk of h steps, withdrawn after it, forward
            let (n, ns, len) = (d.n, d.ns, d.len());
            let (mut prev, mut pos) = (Vec::new(), Vec::new());
            let mut gone = |w: &[NodeId]| {
                let (mut x, mut y, mut scratch) = (vec![0.0; len], vec![0.0; len], vec![0.0; len]);
                d.initial(&mut x);
                let mut e = 0.0;
                for t in 1..tm {
                    let at = |t: usize| {
                        if t == 0 {
                            paths[i][0]
                        } else {
                            w[(t - 1).min(h - 1)]
                        }
                    };
                    team_at(&paths, t - 1, i, at(t - 1), &mut prev);
                    team_at(&paths, t, i, at(t), &mut pos);
                    d.step_from(t as u32, (&prev, &pos), &x, &mut scratch, &mut y, None);
                    std::mem::swap(&mut x, &mut y);
                    if t == h {
                        for v in 0..n {
                            for a in (0..ns).filter(|a| a >> i & 1 == 1) {
                                x[v * ns + (a & !(1 << i))] += x[v * ns + a];
                                x[v * ns + a] = 0.0;
                            }
                        }
                    }
                    e += d.total(&x);
                }
                e
            };
            let mut walks = vec![Vec::new()];
            for _ in 0..h {
                walks = walks
                    .into_iter()
                    .flat_map(|w: Vec<NodeId>| {
                        let last = w.last().copied().unwrap_or(paths[i][0]);
                        g.closed_neighbourhood(last)
                            .iter()
                            .map(|&x| {
                                let mut w2 = w.clone();
                                w2.push(x as NodeId);
                                w2
                            })
                            .collect::<Vec<_>>()
                    })
                    .collect();
            }
            let scored: Vec<(f64, NodeId)> = walks.iter().map(|w| (gone(w), w[0])).collect();
            let least = scored.iter().map(|x| x.0).fold(f64::INFINITY, f64::min);
            let via_first = scored
                .iter()
                .filter(|x| x.1 == best.1)
                .map(|x| x.0)
                .fold(f64::INFINITY, f64::min);
            let tol = 1e-12 * least;
            assert!(
                via_first <= least + tol,
                "{motion} {failure}: first step {} leads to {via_first}, the best walk to {least}",
                best.1
            );
            if only.is_none() {
                assert!(
                    (best.0 - least).abs() <= tol,
                    "{motion} {failure}: scored {}, withdrawn forward {least}",
                    best.0
                );
            }
        }
    }
}
