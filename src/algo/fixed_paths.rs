//! `fixed_paths`: the team follows paths given in the experiment file.
//!
//! The simplest deterministic policy and the exact evaluator's reference
//! case: robot `i` walks `paths[i]` from `t = 0` (so it begins at the robot's
//! start node) and stays at its last node afterwards.

use super::{Algorithm, ParamProblems, PrepareContext, Prepared};
use crate::graph::NodeId;
use crate::label::Label;
use crate::model::Scenario;
use crate::policy::{pad_paths, paths_to_json, Policy};
use serde::{Deserialize, Serialize};

/// `fixed_paths: {paths: [[...], ...]}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedPathsParams {
    /// One path per robot, node labels from `t = 0`.
    pub paths: Vec<Vec<Label>>,
}

/// The `fixed_paths` algorithm.
pub struct FixedPathsAlgorithm(pub FixedPathsParams);

impl FixedPathsAlgorithm {
    /// The paths as node indices, checked against the scenario; a problem
    /// comes as `(key below algorithm.fixed_paths, message)`.
    pub fn resolve(&self, s: &Scenario) -> Result<Vec<Vec<NodeId>>, (String, String)> {
        let paths = &self.0.paths;
        if paths.len() != s.num_robots() {
            return Err((
                "paths".into(),
                format!(
                    "has {} paths but robots.count is {}: give one path per robot",
                    paths.len(),
                    s.num_robots()
                ),
            ));
        }
        let g = &s.graph;
        let mut out = Vec::with_capacity(paths.len());
        for (i, p) in paths.iter().enumerate() {
            let at = |k: usize| format!("paths[{i}][{k}]");
            if p.is_empty() {
                return Err((
                    format!("paths[{i}]"),
                    "is empty: a path starts at the robot's start node".into(),
                ));
            }
            if p.len() > s.t_max as usize + 1 {
                return Err((
                    format!("paths[{i}]"),
                    format!(
                        "has {} nodes but t_max is {}: a path has at most t_max + 1 nodes (t = 0..=t_max)",
                        p.len(),
                        s.t_max
                    ),
                ));
            }
            let mut ids = Vec::with_capacity(p.len());
            for (k, l) in p.iter().enumerate() {
                let v = g
                    .node(l)
                    .ok_or_else(|| (at(k), format!("node {l} is not in graph `{}`", g.name())))?;
                if k == 0 && v != s.starts[i] {
                    return Err((
                        at(0),
                        format!(
                            "robot {i}'s path begins at {l} but the robot starts at {} (a path is given from t = 0)",
                            g.label(s.starts[i])
                        ),
                    ));
                }
                if let Some(&prev) = ids.last() {
                    if !g.is_move(prev, v) {
                        return Err((
                            at(k),
                            format!(
                                "the path jumps from {} to {l}, which are not adjacent",
                                g.label(prev)
                            ),
                        ));
                    }
                }
                ids.push(v);
            }
            out.push(ids);
        }
        Ok(out)
    }
}

impl Algorithm for FixedPathsAlgorithm {
    fn name(&self) -> &'static str {
        "fixed_paths"
    }
    fn check_scenario(&self, s: &Scenario, problems: &mut ParamProblems) {
        if let Err((key, message)) = self.resolve(s) {
            problems.push(&key, message);
        }
    }
    fn prepare(&self, s: &Scenario, _ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        let mut paths = self
            .resolve(s)
            .map_err(|(k, m)| anyhow::anyhow!("algorithm.fixed_paths.{k}: {m}"))?;
        let mut extras = serde_json::Map::new();
        extras.insert("greedy_paths".into(), paths_to_json(s, &paths));
        pad_paths(&mut paths, s.t_max);
        Ok(Prepared {
            policy: Policy::FixedPaths(paths),
            extras,
            artifacts: Vec::new(),
            exact_stand_in: None,
        })
    }
}
