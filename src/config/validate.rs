//! Stage two: from a parsed cell to the [`Scenario`] the engine runs.
//!
//! Checks every rule that needs the graph or several fields at once — start
//! labels, per-robot list lengths, start distributions that sum to 1,
//! matrices that are row-stochastic and follow edges, schedules within the
//! horizon, the algorithm's own parameters — and reports *all* of them, each
//! with the dotted path of the offending field.

use super::schema::{MotionSpec, RawExperiment, StartNodes, StartSpec};
use super::values::InExecution;
use crate::graph::{Graph, NodeId};
use crate::label::Label;
use crate::model::{start_distribution, ExecFailures, FailureModel, Motion, Scenario, TargetModel};
use std::sync::Arc;

/// A problem at a dotted path of the experiment.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldProblem {
    /// `failure.predeployment`, `target.start.weights`, ...
    pub path: String,
    /// What is wrong.
    pub message: String,
}

struct Collect(Vec<FieldProblem>);

impl Collect {
    fn push(&mut self, path: &str, message: impl Into<String>) {
        self.0.push(FieldProblem {
            path: path.to_string(),
            message: message.into(),
        });
    }
}

/// Tolerance for probabilities that must sum to 1.
pub const SUM_TOLERANCE: f64 = 1e-9;

fn node(g: &Graph, l: &Label, path: &str, c: &mut Collect) -> Option<NodeId> {
    let v = g.node(l);
    if v.is_none() {
        let sample: Vec<String> = g.labels().iter().take(6).map(|l| l.to_string()).collect();
        c.push(
            path,
            format!(
                "node {l} is not in graph `{}` (its nodes are {}{})",
                g.name(),
                sample.join(", "),
                if g.num_nodes() > 6 { ", ..." } else { "" }
            ),
        );
    }
    v
}

/// Builds the scenario of one cell, or every problem found (the
/// algorithm's parameter checks included).
pub fn scenario(raw: &RawExperiment, graph: Arc<Graph>) -> Result<Scenario, Vec<FieldProblem>> {
    let g = &*graph;
    let mut c = Collect(Vec::new());
    let n_robots = raw.robots.count;
    let starts = robot_starts(raw, g, &mut c);
    let t_max = horizon(raw, g, &mut c);
    let complete = (starts.len() == n_robots).then_some(&starts[..]);
    let start = target_start(&raw.target.start, "target.start", g, complete, &mut c);
    let training_start = raw
        .target
        .training_start
        .as_ref()
        .map(|spec| target_start(spec, "target.training_start", g, complete, &mut c));
    let motion = target_motion(raw, g, &mut c);
    let failure = failure_model(raw, t_max, &mut c);
    exploration(raw, &mut c);
    for (path, message) in raw.algorithm.check_params() {
        c.push(&path, message);
    }
    if !c.0.is_empty() {
        return Err(c.0);
    }
    let training_start = match training_start {
        None => None,
        Some(Some(p)) => Some(p),
        Some(None) => {
            return Err(vec![FieldProblem {
                path: "target.training_start".into(),
                message: "invalid training start".into(),
            }])
        }
    };
    let (Some(start), Some(motion)) = (start, motion) else {
        return Err(vec![FieldProblem {
            path: "target".into(),
            message: "invalid target model".into(),
        }]);
    };
    let s = Scenario {
        graph: graph.clone(),
        starts,
        target: TargetModel::new(start, motion, raw.target.count)
            .with_training_start(training_start),
        failure,
        capture: raw.capture,
        t_max,
    };
    for (path, message) in raw.algorithm.check_scenario(&s) {
        c.push(&path, message);
    }
    if raw.evaluation.exact == Some(true) && raw.algorithm.build().stochastic() {
        c.push(
            "evaluation.exact",
            format!(
                "is true, but {}'s policy is stochastic, so it has no exact figures: \
                 leave `exact` out (exact figures are then computed wherever they exist)",
                raw.algorithm.name()
            ),
        );
    }
    if !c.0.is_empty() {
        return Err(c.0);
    }
    Ok(s)
}

/// Algorithms whose policy is fixed paths: they cannot react to a random
/// move, so test-time exploration refuses them (the runner checks the
/// policy itself too).
const FIXED_PATH_ALGORITHMS: [&str; 3] = ["fixed_paths", "resilient_planner", "optimal_paths"];

/// `evaluation.epsilon`: exploring is Monte Carlo only, and needs a policy
/// that decides from the robots' positions.
fn exploration(raw: &RawExperiment, c: &mut Collect) {
    let eps = raw.evaluation.epsilon.get();
    if eps == 0.0 {
        return;
    }
    if raw.evaluation.exact == Some(true) {
        c.push("evaluation.epsilon", format!("is {eps} but evaluation.exact is true: exploring robots move at random, so there are no exact figures (the policy's without exploration are reported as greedy_exact_*); drop `exact: true`"));
    }
    let name = raw.algorithm.name();
    if FIXED_PATH_ALGORITHMS.contains(&name) {
        c.push("evaluation.epsilon", format!("is {eps} but `{name}` plays fixed paths, which cannot react to a random move; test-time exploration is for policies that decide from the robots' positions (the learners, fhpe, milp, adaptive_planner, random_walk)"));
    }
}

/// `robots.start`: one node per robot (the graph's depot by default).
fn robot_starts(raw: &RawExperiment, g: &Graph, c: &mut Collect) -> Vec<NodeId> {
    let n_robots = raw.robots.count;
    match &raw.robots.start {
        None => match g.depot() {
            Some(d) => vec![d; n_robots],
            None => {
                c.push("robots.start", format!("is missing and graph `{}` names no depot: give a start label, or one per robot", g.name()));
                Vec::new()
            }
        },
        Some(StartNodes::All(l)) => node(g, l, "robots.start", c)
            .map(|v| vec![v; n_robots])
            .unwrap_or_default(),
        Some(StartNodes::Each(ls)) => {
            if ls.len() != n_robots {
                c.push("robots.start", format!("has {} labels but robots.count is {n_robots}: give one per robot, or one label for all", ls.len()));
            }
            ls.iter()
                .enumerate()
                .filter_map(|(i, l)| node(g, l, &format!("robots.start[{i}]"), c))
                .collect()
        }
    }
}

/// `horizon`: `t_max` (1 after a problem, so the other checks can go on).
fn horizon(raw: &RawExperiment, g: &Graph, c: &mut Collect) -> u32 {
    match raw.horizon.resolve(g.num_nodes()) {
        Ok(t) => t,
        Err(e) => {
            c.push("horizon", e);
            1
        }
    }
}

/// `target.start` or `target.training_start` (at `at`): the start
/// distribution over the nodes (`starts`: the robots' start nodes, `None`
/// if they have problems of their own).
fn target_start(
    spec: &StartSpec,
    at: &str,
    g: &Graph,
    starts: Option<&[NodeId]>,
    c: &mut Collect,
) -> Option<Vec<f64>> {
    let n = g.num_nodes();
    match spec {
        StartSpec::UniformExcludingDepotNeighbourhood => {
            let d = start_distribution(g, starts?);
            if d.is_none() {
                c.push(at, "uniform_excluding_depot_neighbourhood leaves no node: every node is a start node or next to one; use `uniform` or list nodes");
            }
            d
        }
        StartSpec::Uniform => Some(vec![1.0 / n as f64; n]),
        StartSpec::Node(l) => node(g, l, &format!("{at}.node"), c).map(|v| {
            let mut p = vec![0.0; n];
            p[v] = 1.0;
            p
        }),
        StartSpec::UniformOver(ls) => {
            let mut p = vec![0.0; n];
            let mut ok = true;
            for (i, l) in ls.iter().enumerate() {
                match node(g, l, &format!("{at}.uniform_over[{i}]"), c) {
                    Some(v) if p[v] > 0.0 => {
                        c.push(
                            &format!("{at}.uniform_over[{i}]"),
                            format!("node {l} is listed twice"),
                        );
                        ok = false;
                    }
                    Some(v) => p[v] = 1.0 / ls.len() as f64,
                    None => ok = false,
                }
            }
            ok.then_some(p)
        }
        StartSpec::Weights(w) => {
            let mut p = vec![0.0; n];
            let mut ok = true;
            for (l, x) in &w.0 {
                if !x.is_finite() || *x < 0.0 {
                    c.push(
                        &format!("{at}.weights"),
                        format!(
                            "weight of node {l} is {x}: weights must be finite and non-negative"
                        ),
                    );
                    ok = false;
                }
                match node(g, l, &format!("{at}.weights"), c) {
                    Some(v) => p[v] = *x,
                    None => ok = false,
                }
            }
            let sum: f64 = p.iter().sum();
            if ok && (sum - 1.0).abs() > SUM_TOLERANCE {
                c.push(&format!("{at}.weights"), format!("weights sum to {sum}, not 1 (within {SUM_TOLERANCE:e}); they are not renormalised"));
                ok = false;
            }
            ok.then_some(p)
        }
    }
}

/// `target.motion`: the compiled motion (a matrix checked against the graph).
fn target_motion(raw: &RawExperiment, g: &Graph, c: &mut Collect) -> Option<Motion> {
    let n = g.num_nodes();
    match &raw.target.motion {
        MotionSpec::RandomWalk => Some(Motion::RandomWalk),
        MotionSpec::Stationary => Some(Motion::Stationary),
        MotionSpec::ReactiveAdversarial => Some(Motion::ReactiveAdversarial),
        MotionSpec::Matrix(rows) => {
            let mut table: Vec<Option<Vec<(NodeId, f64)>>> = vec![None; n];
            let mut ok = true;
            for (ul, row) in &rows.0 {
                let path = format!("target.motion.matrix.{ul}");
                let Some(u) = node(g, ul, &path, c) else {
                    ok = false;
                    continue;
                };
                let mut entries = Vec::new();
                let mut sum = 0.0;
                for (vl, p) in &row.0 {
                    let Some(v) = node(g, vl, &path, c) else {
                        ok = false;
                        continue;
                    };
                    if !p.is_finite() || *p < 0.0 {
                        c.push(&path, format!("entry {ul} -> {vl} is {p}: entries must be finite and non-negative"));
                        ok = false;
                    } else if *p > 0.0 && !g.is_move(u, v) {
                        c.push(&path, format!("entry {ul} -> {vl} is {p} but {vl} is not {ul} or one of its neighbours: the target moves along edges"));
                        ok = false;
                    } else if *p > 0.0 {
                        entries.push((v, *p));
                    }
                    sum += p;
                }
                if (sum - 1.0).abs() > SUM_TOLERANCE {
                    c.push(&path, format!("row {ul} sums to {sum}, not 1 (within {SUM_TOLERANCE:e}); rows are not renormalised"));
                    ok = false;
                }
                table[u] = Some(entries);
            }
            let missing: Vec<String> = (0..n)
                .filter(|&v| table[v].is_none())
                .map(|v| g.label(v).to_string())
                .collect();
            if !missing.is_empty() && ok {
                c.push(
                    "target.motion.matrix",
                    format!(
                        "has no row for node(s) {}: give every node a row (`{{v: 1.0}}` to stay)",
                        missing.join(", ")
                    ),
                );
                ok = false;
            }
            ok.then(|| Motion::Matrix(table.into_iter().map(Option::unwrap_or_default).collect()))
        }
    }
}

/// `failure`: per-robot probabilities or the schedule, checked against `t_max`.
fn failure_model(raw: &RawExperiment, t_max: u32, c: &mut Collect) -> FailureModel {
    let n_robots = raw.robots.count;
    let predeployment = raw
        .failure
        .predeployment
        .for_robots(n_robots)
        .unwrap_or_else(|e| {
            c.push("failure.predeployment", e);
            vec![0.0; n_robots]
        });
    let in_execution = match &raw.failure.in_execution {
        InExecution::PerStep(p) => {
            ExecFailures::PerStep(p.for_robots(n_robots).unwrap_or_else(|e| {
                c.push("failure.in_execution", e);
                vec![0.0; n_robots]
            }))
        }
        InExecution::Schedule(steps) => {
            if let Some(&t) = steps.iter().find(|&&t| t > t_max) {
                c.push(
                    "failure.in_execution.schedule",
                    format!("step {t} is beyond t_max = {t_max}"),
                );
            }
            ExecFailures::Schedule(steps.clone())
        }
    };
    FailureModel {
        predeployment,
        in_execution,
        failed_robots: raw.failure.failed_robots,
    }
}
