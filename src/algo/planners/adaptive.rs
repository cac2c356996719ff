//! `adaptive_planner`: `resilient_planner`'s fixed paths, re-planned for the
//! survivors whenever a failure is seen.
//!
//! A fixed-path plan must serve every set of robots that may survive. A
//! centralised planner sees the team's positions (semantics.md: a failed
//! robot stays frozen where it failed), so it can notice a failure the first
//! time a robot does not make its planned move, and from then on plan for
//! the robots that are left. This controller:
//!
//! 1. starts from `resilient_planner`'s plan for the whole scenario;
//! 2. each step, compares every robot's node with its planned node; a robot
//!    that is not where the plan put it has failed (functioning robots
//!    follow the plan exactly);
//! 3. when a new failure is seen at time `k`, builds the rest of the episode
//!    as a scenario of its own: the survivors at their nodes, the target
//!    distributed as the belief `P(target at v | no capture up to k)`, the
//!    failures still to come (the survivors' per-step probabilities, or the
//!    schedule's remaining steps), horizon `t_max - k`. It plans that with
//!    `resilient_planner` and keeps the new paths only if their exact
//!    `E[T]` there beats continuing the current plan.
//!
//! Under pre-deployment failures alone the re-plan waits until every robot
//! has been asked to move once (so every robot's state is known); its model
//! of the rest of the episode is then exact, and the controller is never
//! worse than the fixed plan it starts from. With in-execution failures it
//! re-plans at once, with an approximate model: its belief counts a failed
//! robot as searching up to the last move it was seen to make, a robot that
//! fails while its plan keeps it still is only noticed when the plan next
//! moves it, and a robot not yet seen to move is taken to function (its
//! pre-deployment probability is not carried into the re-plan).
//!
//! The controller is a function of the position history, so it is
//! deterministic: under pre-deployment failures it is evaluated exactly, one
//! rollout per alive set. Re-plans are memoised by history, so all episodes
//! that see the same failures share them.

use super::dense::MAX_DENSE_ROBOTS;
use super::memo::{self, history_key, HistoryKey, HistoryPlanner, Memoized, OnceMap};
use super::resilient::{self, ResilientPlanner, ResilientPlannerParams};
use crate::algo::{Algorithm, ParamProblems, PrepareContext, Prepared};
use crate::exact::{self, ExactLimits};
use crate::graph::NodeId;
use crate::model::{CaptureRule, ExecFailures, FailedRobots, FailureModel, Scenario, TargetModel};
use crate::policy::{pad_paths, paths_to_json, Policy};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// The `adaptive_planner` algorithm (the parameters are `resilient_planner`'s,
/// used for the first plan and every re-plan).
pub struct AdaptivePlannerAlgorithm(pub ResilientPlannerParams);

impl Algorithm for AdaptivePlannerAlgorithm {
    fn name(&self) -> &'static str {
        "adaptive_planner"
    }
    fn check_params(&self, problems: &mut ParamProblems) {
        ResilientPlanner(self.0.clone()).check_params(problems);
    }
    fn check_scenario(&self, s: &Scenario, problems: &mut ParamProblems) {
        ResilientPlanner(self.0.clone()).check_scenario(s, problems);
        problems.require(s.num_robots() <= MAX_DENSE_ROBOTS, "", || {
            format!(
                "re-plans with the exact planner (2^N alive sets); robots.count is {}, at most {MAX_DENSE_ROBOTS}",
                s.num_robots()
            )
        });
        problems.require(
            s.failure.failed_robots == FailedRobots::Withdraw,
            "",
            || {
                "re-plans with failed robots withdrawn: use `failure: {failed_robots: withdraw}`"
                    .into()
            },
        );
        problems.require(s.target.count == 1, "", || {
            format!(
                "re-plans from the belief about one target; target.count is {}",
                s.target.count
            )
        });
    }
    fn prepare(&self, s: &Scenario, ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        let budget = ctx.planners.memory_bytes();
        let tables = resilient::exact_table_bytes(s, &self.0);
        if tables > budget {
            anyhow::bail!(
                "adaptive_planner: its exact tables would take {:.2} GiB, more than `evaluation.memory_budget_mib: {}`",
                tables as f64 / (1u64 << 30) as f64,
                budget >> 20
            );
        }
        let planner = AdaptivePlanner::new(s, &self.0);
        let mut extras = serde_json::Map::new();
        extras.insert("initial_paths".into(), paths_to_json(s, &planner.initial));
        if let Ok(e) = exact::evaluate(s, &planner.initial, &ExactLimits::default()) {
            extras.insert(
                "initial_exact_resiliency_score".into(),
                e.resiliency_score.into(),
            );
        }
        Ok(Prepared {
            policy: Policy::Controller(Box::new(Memoized::bounded(
                planner,
                (budget / memo::entry_bytes(s.num_robots())) as usize,
            ))),
            extras,
            artifacts: Vec::new(),
            exact_stand_in: None,
        })
    }
}

/// The controller's planner (a [`HistoryPlanner`]).
pub struct AdaptivePlanner {
    s: Scenario,
    params: ResilientPlannerParams,
    initial: Arc<Vec<Vec<NodeId>>>,
    replans: OnceMap<HistoryKey, Arc<Vec<Vec<NodeId>>>>,
    /// The first time by which the first plan has asked every robot to move
    /// (`None` if some robot is never asked).
    all_asked_to_move: Option<usize>,
    planned: AtomicU64,
    kept: AtomicU64,
}

impl AdaptivePlanner {
    /// Plans the first paths for `s`.
    pub fn new(s: &Scenario, p: &ResilientPlannerParams) -> Self {
        let (mut initial, _) = resilient::plan(s, p);
        pad_paths(&mut initial, s.t_max);
        let first_move = |p: &Vec<NodeId>| (1..p.len()).find(|&j| p[j] != p[j - 1]);
        let all_asked_to_move = initial
            .iter()
            .map(first_move)
            .try_fold(0, |acc, t| t.map(|t| acc.max(t)));
        AdaptivePlanner {
            s: s.clone(),
            params: p.clone(),
            all_asked_to_move,
            initial: Arc::new(initial),
            replans: OnceMap::new(),
            planned: AtomicU64::new(0),
            kept: AtomicU64::new(0),
        }
    }

    /// The plan in force after `history` (every robot's node at every time
    /// `0..=t_max`), and which robots are known to have failed.
    pub fn plan_after(&self, history: &[Vec<NodeId>]) -> (Arc<Vec<Vec<NodeId>>>, Vec<bool>) {
        let nr = self.s.num_robots();
        let pre_only = !self.s.failure.has_in_execution();
        let mut plan = self.initial.clone();
        let mut failed = vec![false; nr];
        let mut pending = false;
        for k in 1..history.len() {
            for r in 0..nr {
                if !failed[r] && history[k][r] != plan[r][k] {
                    failed[r] = true;
                    pending = true;
                }
            }
            // with pre-deployment failures alone, wait until every robot's
            // state is known (each has been asked to move once): then the
            // re-plan's model of the rest of the episode is exact
            if pending && (!pre_only || self.known_by(k)) {
                pending = false;
                let (p, _) = self
                    .replans
                    .get_or_compute(history_key(&history[..=k]), || {
                        self.replan(&history[..=k], &failed, &plan)
                    });
                plan = p;
            }
        }
        (plan, failed)
    }

    /// Has the first plan asked every robot to move by time `k`?
    fn known_by(&self, k: usize) -> bool {
        self.all_asked_to_move.is_some_and(|t| k >= t)
    }

    /// The plan after new failures seen at `k = history.len() - 1`.
    fn replan(
        &self,
        history: &[Vec<NodeId>],
        failed: &[bool],
        plan: &[Vec<NodeId>],
    ) -> Arc<Vec<Vec<NodeId>>> {
        let s = &self.s;
        let k = history.len() - 1;
        let now = &history[k];
        // failed robots freeze; survivors keep their plan unless a better one is found
        let mut out: Vec<Vec<NodeId>> = plan.to_vec();
        for (r, path) in out.iter_mut().enumerate() {
            if failed[r] {
                path[k..].iter_mut().for_each(|v| *v = now[r]);
            }
        }
        let survivors: Vec<usize> = (0..failed.len()).filter(|&r| !failed[r]).collect();
        if survivors.is_empty() || k >= s.t_max as usize {
            return Arc::new(out);
        }
        let Some(sub) = self.rest_of_episode(history, failed, &survivors) else {
            return Arc::new(out);
        };
        self.planned.fetch_add(1, Ordering::Relaxed);
        let (mut fresh, _) = resilient::plan(&sub, &self.params);
        pad_paths(&mut fresh, sub.t_max);
        let keep: Vec<Vec<NodeId>> = survivors.iter().map(|&r| plan[r][k..].to_vec()).collect();
        let limits = ExactLimits::default();
        let score =
            |p: &[Vec<NodeId>]| exact::evaluate(&sub, p, &limits).map(|e| e.mean_capture_time);
        if let (Ok(new), Ok(old)) = (score(&fresh), score(&keep)) {
            if new < old - 1e-12 * old.max(1.0) {
                self.kept.fetch_add(1, Ordering::Relaxed);
                for (j, &r) in survivors.iter().enumerate() {
                    out[r].truncate(k);
                    out[r].extend_from_slice(&fresh[j]);
                }
            }
        }
        Arc::new(out)
    }

    /// The rest of the episode from `k = history.len() - 1` as a scenario of
    /// the survivors (`None` if the target is surely caught already).
    fn rest_of_episode(
        &self,
        history: &[Vec<NodeId>],
        failed: &[bool],
        survivors: &[usize],
    ) -> Option<Scenario> {
        let s = &self.s;
        let k = history.len() - 1;
        let pre_only = !s.failure.has_in_execution();
        // the last time each failed robot searched: its last observed move
        // (a robot never seen to move counts as failed before deployment
        // if it could be, else as searching its start node at t = 0 only)
        let searched_until: Vec<Option<usize>> = (0..failed.len())
            .map(|r| {
                if !failed[r] {
                    return Some(k);
                }
                let moved = (1..=k).rev().find(|&j| history[j][r] != history[j - 1][r]);
                match moved {
                    Some(j) if !pre_only => Some(j),
                    _ if s.failure.predeployment[r] > 0.0 => None,
                    _ => Some(0),
                }
            })
            .collect();
        let searches = |r: usize, j: usize| searched_until[r].is_some_and(|u| j <= u);
        let mut b = s.target.start.clone();
        let mut choices = Vec::new();
        let swaps = s.capture == CaptureRule::NodeOrSwap;
        for (j, pos) in history.iter().enumerate() {
            if j > 0 {
                // one target step, less what a searching robot caught by swapping with it
                let searching: Vec<usize> = (0..pos.len()).filter(|&r| searches(r, j)).collect();
                let robots: Vec<NodeId> = searching.iter().map(|&r| history[j - 1][r]).collect();
                let swapped = |u: NodeId, v: NodeId| {
                    swaps
                        && searching
                            .iter()
                            .any(|&r| history[j - 1][r] == v && pos[r] == u)
                };
                let mut next = vec![0.0; b.len()];
                for (u, &m) in b.iter().enumerate() {
                    if m <= 0.0 {
                        continue;
                    }
                    let mut to = |v: NodeId, p: f64| {
                        if !swapped(u, v) {
                            next[v] += m * p;
                        }
                    };
                    // the reactive rule flees the robots functioning at step j, at p_{j-1}
                    s.target
                        .motion
                        .for_each_move(&s.graph, u, &robots, &mut choices, &mut to);
                }
                b = next;
            }
            for (r, &v) in pos.iter().enumerate() {
                if searches(r, j) {
                    b[v] = 0.0;
                }
            }
        }
        let mass: f64 = b.iter().sum();
        if mass <= 0.0 {
            return None;
        }
        b.iter_mut().for_each(|x| *x /= mass);
        let in_execution = match &s.failure.in_execution {
            ExecFailures::PerStep(p) => {
                ExecFailures::PerStep(survivors.iter().map(|&r| p[r]).collect())
            }
            ExecFailures::Schedule(steps) => ExecFailures::Schedule(
                steps
                    .iter()
                    .filter(|&&t| t as usize > k)
                    .map(|&t| t - k as u32)
                    .collect(),
            ),
        };
        Some(Scenario {
            graph: s.graph.clone(),
            starts: survivors.iter().map(|&r| history[k][r]).collect(),
            target: TargetModel::new(b, s.target.motion.clone(), 1),
            failure: FailureModel {
                predeployment: vec![0.0; survivors.len()],
                in_execution,
                failed_robots: FailedRobots::Withdraw,
            },
            capture: s.capture,
            t_max: s.t_max - k as u32,
        })
    }
}

impl HistoryPlanner for AdaptivePlanner {
    fn plan(&self, history: &[Vec<NodeId>]) -> Vec<NodeId> {
        let (plan, failed) = self.plan_after(history);
        let now = history.len() - 1;
        let t = history.len().min(self.s.t_max as usize);
        (0..failed.len())
            .map(|r| {
                if failed[r] {
                    history[now][r]
                } else {
                    plan[r][t]
                }
            })
            .collect()
    }
    fn stats(&self) -> Option<serde_json::Value> {
        Some(serde_json::json!({
            "replans": self.planned.load(Ordering::Relaxed),
            "replans_kept": self.kept.load(Ordering::Relaxed),
        }))
    }
}
