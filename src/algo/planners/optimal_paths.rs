//! `optimal_paths`: the best joint fixed-path plan, by exhaustive enumeration.
//!
//! Every robot's path is a walk of `t_max` steps (moves or stays) from its
//! start node; every joint plan is scored by [`crate::exact::evaluate`] and
//! the smallest `E[T]` is returned (first in enumeration order on ties).
//! Robots that are interchangeable (same start node and same failure
//! probabilities) give the same `E[T]` under any permutation of their paths,
//! so only plans whose walk indices are non-decreasing within such a group are
//! scored; the optimum is unchanged. `check` refuses scenarios whose reduced
//! plan count exceeds `max_plans`. For tests and tiny instances only.

#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

use crate::algo::{Algorithm, ParamProblems, PrepareContext, Prepared};
use crate::exact::{self, ExactLimits};
use crate::graph::NodeId;
use crate::model::{ExecFailures, Scenario};
use crate::policy::{paths_to_json, Policy};
use serde::{Deserialize, Serialize};

/// `optimal_paths: {max_plans: 2000000}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OptimalPathsParams {
    /// Most joint plans to score.
    pub max_plans: f64,
}

impl Default for OptimalPathsParams {
    fn default() -> Self {
        OptimalPathsParams { max_plans: 2e6 }
    }
}

/// The `optimal_paths` algorithm.
pub struct OptimalPaths(pub OptimalPathsParams);

fn walk_count(s: &Scenario, start: NodeId) -> f64 {
    let g = &*s.graph;
    let mut c = vec![0.0f64; s.num_nodes()];
    c[start] = 1.0;
    for _ in 0..s.t_max {
        let mut nxt = vec![0.0; c.len()];
        for (u, &x) in c.iter().enumerate() {
            if x > 0.0 {
                for &v in g.closed_neighbourhood(u) {
                    nxt[v as usize] += x;
                }
            }
        }
        c = nxt;
    }
    c.iter().sum()
}

/// Group index of each robot (interchangeable robots share one).
fn groups(s: &Scenario) -> Vec<usize> {
    let nr = s.num_robots();
    let exec = |i: usize| match &s.failure.in_execution {
        ExecFailures::PerStep(p) => p[i],
        ExecFailures::Schedule(_) => 0.0,
    };
    let mut g = vec![0; nr];
    for i in 0..nr {
        g[i] = (0..i)
            .find(|&j| {
                s.starts[j] == s.starts[i]
                    && s.failure.predeployment[j] == s.failure.predeployment[i]
                    && exec(j) == exec(i)
            })
            .map_or(i, |j| g[j]);
    }
    g
}

/// Number of joint plans scored (after the symmetry reduction).
pub fn plan_count(s: &Scenario) -> f64 {
    let gr = groups(s);
    let mut total = 1.0;
    for (i, &gi) in gr.iter().enumerate() {
        if gi != i {
            continue;
        }
        let k = gr.iter().filter(|&&x| x == gi).count() as f64;
        let w = walk_count(s, s.starts[i]);
        // multisets of size k from w walks: C(w + k - 1, k)
        let mut c = 1.0;
        for j in 0..k as usize {
            c *= (w + j as f64) / (j as f64 + 1.0);
        }
        total *= c;
    }
    total
}

/// Every walk of `t_max` steps from `start`, in graph order.
pub fn all_walks(s: &Scenario, start: NodeId) -> Vec<Vec<NodeId>> {
    let mut out = Vec::new();
    let mut cur = vec![start];
    fn rec(s: &Scenario, cur: &mut Vec<NodeId>, out: &mut Vec<Vec<NodeId>>) {
        if cur.len() == s.t_max as usize + 1 {
            out.push(cur.clone());
            return;
        }
        let u = *cur.last().unwrap();
        for &v in s.graph.closed_neighbourhood(u) {
            cur.push(v as NodeId);
            rec(s, cur, out);
            cur.pop();
        }
    }
    rec(s, &mut cur, &mut out);
    out
}

/// The optimal plan and its `E[T]`, and how many plans were scored.
pub fn optimum(s: &Scenario) -> anyhow::Result<(Vec<Vec<NodeId>>, f64, u64)> {
    let nr = s.num_robots();
    let gr = groups(s);
    let walks: Vec<Vec<Vec<NodeId>>> = (0..nr).map(|i| all_walks(s, s.starts[i])).collect();
    let limits = ExactLimits::default();
    let mut search = Search {
        s,
        gr: &gr,
        walks: &walks,
        limits,
        idx: vec![0; nr],
        plan: (0..nr).map(|i| walks[i][0].clone()).collect(),
        best: None,
        scored: 0,
    };
    search.rec(0)?;
    let (e, bi) = search.best.expect("at least one plan");
    let paths = (0..nr).map(|r| walks[r][bi[r]].clone()).collect();
    Ok((paths, e, search.scored))
}

struct Search<'a> {
    s: &'a Scenario,
    gr: &'a [usize],
    walks: &'a [Vec<Vec<NodeId>>],
    limits: ExactLimits,
    idx: Vec<usize>,
    plan: Vec<Vec<NodeId>>,
    best: Option<(f64, Vec<usize>)>,
    scored: u64,
}

impl Search<'_> {
    fn rec(&mut self, i: usize) -> anyhow::Result<()> {
        let nr = self.idx.len();
        if i == nr {
            let e = exact::evaluate(self.s, &self.plan, &self.limits)?.mean_capture_time;
            self.scored += 1;
            if self.best.as_ref().is_none_or(|b| e < b.0 - 1e-12) {
                self.best = Some((e, self.idx.clone()));
            }
            return Ok(());
        }
        let lo = (0..i)
            .rev()
            .find(|&j| self.gr[j] == self.gr[i])
            .map_or(0, |j| self.idx[j]);
        for w in lo..self.walks[i].len() {
            self.idx[i] = w;
            self.plan[i].clone_from(&self.walks[i][w]);
            self.rec(i + 1)?;
        }
        Ok(())
    }
}

impl Algorithm for OptimalPaths {
    fn name(&self) -> &'static str {
        "optimal_paths"
    }
    fn check_scenario(&self, s: &Scenario, problems: &mut ParamProblems) {
        let c = plan_count(s);
        problems.require(c <= self.0.max_plans, "max_plans", || {
            format!(
                "optimal_paths would score {c:.3e} joint plans (walks of t_max = {} steps for {} robots, after merging interchangeable robots), more than max_plans = {:.3e}: use a smaller graph, horizon or team, or raise algorithm.optimal_paths.max_plans",
                s.t_max,
                s.num_robots(),
                self.0.max_plans
            )
        });
    }
    fn prepare(&self, s: &Scenario, _ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        let (paths, e, scored) = optimum(s)?;
        let mut extras = serde_json::Map::new();
        extras.insert("greedy_paths".into(), paths_to_json(s, &paths));
        extras.insert("optimal_mean_capture_time".into(), e.into());
        extras.insert("plans_scored".into(), scored.into());
        Ok(Prepared {
            policy: Policy::FixedPaths(paths),
            extras,
            artifacts: Vec::new(),
            exact_stand_in: None,
        })
    }
}
