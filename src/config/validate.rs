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

/// Builds the scenario of one cell, or every problem found.
pub fn scenario(raw: &RawExperiment, graph: Arc<Graph>) -> Result<Scenario, Vec<FieldProblem>> {
    let g = &*graph;
    let mut c = Collect(Vec::new());
    let n_robots = raw.robots.count;

    // robots
    let starts: Vec<NodeId> = match &raw.robots.start {
        None => match g.depot() {
            Some(d) => vec![d; n_robots],
            None => {
                c.push("robots.start", format!("is missing and graph `{}` names no depot: give a start label, or one per robot", g.name()));
                Vec::new()
            }
        },
        Some(StartNodes::All(l)) => node(g, l, "robots.start", &mut c)
            .map(|v| vec![v; n_robots])
            .unwrap_or_default(),
        Some(StartNodes::Each(ls)) => {
            if ls.len() != n_robots {
                c.push("robots.start", format!("has {} labels but robots.count is {n_robots}: give one per robot, or one label for all", ls.len()));
            }
            ls.iter()
                .enumerate()
                .filter_map(|(i, l)| node(g, l, &format!("robots.start[{i}]"), &mut c))
                .collect()
        }
    };

    // horizon
    let t_max = match raw.horizon.resolve(g.num_nodes()) {
        Ok(t) => t,
        Err(e) => {
            c.push("horizon", e);
            1
        }
    };

    // target start
    let n = g.num_nodes();
    let start: Option<Vec<f64>> = match &raw.target.start {
        StartSpec::UniformExcludingDepotNeighbourhood => {
            if starts.len() == n_robots {
                let d = start_distribution(g, &starts);
                if d.is_none() {
                    c.push("target.start", "uniform_excluding_depot_neighbourhood leaves no node: every node is a start node or next to one; use `uniform` or list nodes");
                }
                d
            } else {
                None
            }
        }
        StartSpec::Uniform => Some(vec![1.0 / n as f64; n]),
        StartSpec::Node(l) => node(g, l, "target.start.node", &mut c).map(|v| {
            let mut p = vec![0.0; n];
            p[v] = 1.0;
            p
        }),
        StartSpec::UniformOver(ls) => {
            let mut p = vec![0.0; n];
            let mut ok = true;
            for (i, l) in ls.iter().enumerate() {
                match node(g, l, &format!("target.start.uniform_over[{i}]"), &mut c) {
                    Some(v) if p[v] > 0.0 => {
                        c.push(
                            &format!("target.start.uniform_over[{i}]"),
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
                        "target.start.weights",
                        format!(
                            "weight of node {l} is {x}: weights must be finite and non-negative"
                        ),
                    );
                    ok = false;
                }
                match node(g, l, "target.start.weights", &mut c) {
                    Some(v) => p[v] = *x,
                    None => ok = false,
                }
            }
            let sum: f64 = p.iter().sum();
            if ok && (sum - 1.0).abs() > SUM_TOLERANCE {
                c.push("target.start.weights", format!("weights sum to {sum}, not 1 (within {SUM_TOLERANCE:e}); they are not renormalised"));
                ok = false;
            }
            ok.then_some(p)
        }
    };

    // target motion
    let motion = match &raw.target.motion {
        MotionSpec::RandomWalk => Some(Motion::RandomWalk),
        MotionSpec::Stationary => Some(Motion::Stationary),
        MotionSpec::ReactiveAdversarial => Some(Motion::ReactiveAdversarial),
        MotionSpec::Matrix(rows) => {
            let mut table: Vec<Option<Vec<(NodeId, f64)>>> = vec![None; n];
            let mut ok = true;
            for (ul, row) in &rows.0 {
                let path = format!("target.motion.matrix.{ul}");
                let Some(u) = node(g, ul, &path, &mut c) else {
                    ok = false;
                    continue;
                };
                let mut entries = Vec::new();
                let mut sum = 0.0;
                for (vl, p) in &row.0 {
                    let Some(v) = node(g, vl, &path, &mut c) else {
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
    };

    // failures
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

    if !c.0.is_empty() {
        return Err(c.0);
    }
    let (Some(start), Some(motion)) = (start, motion) else {
        return Err(vec![FieldProblem {
            path: "target".into(),
            message: "invalid target model".into(),
        }]);
    };
    let s = Scenario {
        graph: graph.clone(),
        starts,
        target: TargetModel::new(start, motion, raw.target.count),
        failure: FailureModel {
            predeployment,
            in_execution,
            failed_robots: raw.failure.failed_robots,
        },
        capture: raw.capture,
        t_max,
    };
    let algo = raw.algorithm.build();
    if let Err(e) = algo.check(&s) {
        return Err(vec![FieldProblem {
            path: "algorithm".into(),
            message: e,
        }]);
    }
    Ok(s)
}
