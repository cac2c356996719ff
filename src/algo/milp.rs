//! `milp`: Asfora, Banfi and Campbell's (RA-L 2020) receding-horizon MILP
//! planner, solved by HiGHS (baselines.md section 8).
//!
//! Every step, from the team's current nodes `q_s` and the belief `b`
//! (`P(target at v | not caught)`, all robots assumed functioning), it solves
//! over a horizon `h`:
//!
//! ```text
//! min  sum_{tau=1..h} gamma^tau sum_v beta[tau][v]          (= max discounted capture mass)
//! x[s][tau][v] binary, only for v within tau hops of q_s;   sum_v x[s][tau][v] = 1
//! x[s][tau+1][v] <= sum_{u in N[v]} x[s][tau][u]            (moves follow edges or stay)
//! psi[tau][v] in [0, 1],  psi[tau][v] <= sum_s x[s][tau][v] (some robot is at v)
//! beta[tau][v] >= sum_u Gamma(u, v) beta[tau-1][u] - M[tau][v] psi[tau][v],  beta >= 0,  beta[0] = b
//! ```
//!
//! the tractable form of the paper's model (`psi` relaxed, the move
//! variables `y` folded into `x`; at an optimum `beta = alpha (1 - psi)`), and
//! executes the first move. The paper's row uses `M = 1`; here `M[tau][v]`
//! is the belief propagated `tau` steps with no capture, a valid upper bound
//! on `alpha[tau][v]`: the integer optimum is the same, but the LP
//! relaxation no longer zeroes a node's mass with a robot fraction of 1/n,
//! which is what made the `M = 1` model slow to close. Failures are ignored as in the paper's baseline: a
//! failed robot's frozen node is planned for and searched in the belief.
//! Solves are single-threaded with a fixed seed and a node limit (a
//! deterministic bound); the time limit is only a safety net, and hitting it
//! is logged, because a time-limited incumbent depends on the machine.
//! The solver is behind the cargo feature `milp` (HiGHS builds from C++ with
//! cmake); without it the algorithm is known but refuses to run.

use super::planner::{belief, HistoryPlanner, Memoized};
use super::{Algorithm, Policy, PrepareContext, Prepared};
use crate::graph::NodeId;
use crate::model::Scenario;
use serde::{Deserialize, Serialize};

/// `milp: {...}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MilpParams {
    /// Planning horizon `h` (default 5, the paper's).
    #[serde(default = "default_horizon")]
    pub horizon: usize,
    /// Discount `gamma` of future capture mass (default 0.98, the paper's).
    #[serde(default = "default_discount")]
    pub discount: f64,
    /// Relative MIP gap at which a solve stops (deterministic; default 0.01).
    #[serde(default = "default_gap")]
    pub gap: f64,
    /// Branch-and-bound node limit per solve (deterministic; default 500).
    #[serde(default = "default_nodes")]
    pub node_limit: u32,
    /// Wall-clock limit per solve in seconds (a safety net; default 5).
    #[serde(default = "default_time")]
    pub time_limit: f64,
}

fn default_gap() -> f64 {
    0.01
}

fn default_horizon() -> usize {
    5
}
fn default_discount() -> f64 {
    0.98
}
fn default_nodes() -> u32 {
    500
}
fn default_time() -> f64 {
    5.0
}

impl Default for MilpParams {
    fn default() -> Self {
        MilpParams {
            horizon: default_horizon(),
            discount: default_discount(),
            gap: default_gap(),
            node_limit: default_nodes(),
            time_limit: default_time(),
        }
    }
}

/// The `milp` algorithm.
pub struct MilpAlgorithm(pub MilpParams);

/// Is the HiGHS solver compiled in?
pub const AVAILABLE: bool = cfg!(feature = "milp");

impl Algorithm for MilpAlgorithm {
    fn name(&self) -> &'static str {
        "milp"
    }
    fn check(&self, _s: &Scenario) -> Result<(), String> {
        let p = &self.0;
        if !AVAILABLE {
            return Err("algorithm `milp` needs the HiGHS solver: build with `cargo build --release --features milp` (scripts/test sets up cmake and libclang)".into());
        }
        if !(1..=10).contains(&p.horizon) {
            return Err(format!(
                "algorithm.milp.horizon must be in 1..=10, got {}",
                p.horizon
            ));
        }
        if p.discount.is_nan() || p.discount <= 0.0 || p.discount > 1.0 {
            return Err(format!(
                "algorithm.milp.discount must be in (0, 1], got {}",
                p.discount
            ));
        }
        if p.gap.is_nan() || p.gap < 0.0 {
            return Err(format!(
                "algorithm.milp.gap must be non-negative, got {}",
                p.gap
            ));
        }
        if p.time_limit.is_nan() || p.time_limit <= 0.0 {
            return Err("algorithm.milp.time_limit must be positive".into());
        }
        Ok(())
    }
    fn prepare(&self, s: &Scenario, _ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        self.check(s).map_err(anyhow::Error::msg)?;
        let mut extras = serde_json::Map::new();
        extras.insert("milp_horizon".into(), self.0.horizon.into());
        Ok(Prepared {
            policy: Policy::Controller(Box::new(Memoized::new(MilpPlanner {
                s: s.clone(),
                params: self.0.clone(),
            }))),
            extras,
            artifacts: Vec::new(),
        })
    }
}

/// The planner: one MILP per decision.
pub struct MilpPlanner {
    /// The scenario (its graph, target model, horizon).
    pub s: Scenario,
    /// Parameters.
    pub params: MilpParams,
}

/// One solve's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct MilpDecision {
    /// Every robot's next node.
    pub next: Vec<NodeId>,
    /// The solver's relative MIP gap (0 when proven optimal).
    pub gap: f64,
    /// The discounted uncaught mass of the plan (the objective).
    pub objective: f64,
}

impl HistoryPlanner for MilpPlanner {
    fn plan(&self, history: &[Vec<NodeId>]) -> Vec<NodeId> {
        let b = belief::from_history(&self.s, history);
        let q = history.last().expect("a history has the current positions");
        match solve(&self.s, q, &b, &self.params) {
            Ok(d) => d.next,
            Err(e) => {
                tracing::warn!("milp: {e}; robots stay this step");
                q.clone()
            }
        }
    }
}

/// Solves the horizon-`h` MILP from nodes `q` and belief `b`.
#[cfg(feature = "milp")]
pub fn solve(
    s: &Scenario,
    q: &[NodeId],
    b: &[f64],
    p: &MilpParams,
) -> Result<MilpDecision, String> {
    use highs::{Col, HighsModelStatus, RowProblem, Sense};
    let g = &*s.graph;
    let n = g.num_nodes();
    let h = p.horizon;
    let mut pb = RowProblem::new();
    // x[s][tau]: (node, column) for nodes within tau hops; tau = 0 is fixed
    let mut x: Vec<Vec<Vec<(NodeId, Col)>>> = Vec::with_capacity(q.len());
    for &qs in q {
        let mut per_tau = vec![Vec::new()];
        for tau in 1..=h {
            let cols: Vec<(NodeId, Col)> = (0..n)
                .filter(|&v| g.distance(qs, v) as usize <= tau)
                .map(|v| (v, pb.add_integer_column(0.0, 0.0..=1.0)))
                .collect();
            pb.add_row(
                1.0..=1.0,
                cols.iter().map(|&(_, c)| (c, 1.0)).collect::<Vec<_>>(),
            );
            per_tau.push(cols);
        }
        x.push(per_tau);
    }
    for per in &x {
        for tau in 1..h {
            for &(v, c) in &per[tau + 1] {
                // x[tau+1][v] - sum_{u in N[v]} x[tau][u] <= 0
                let mut row = vec![(c, 1.0)];
                for &u in g.closed_neighbourhood(v) {
                    if let Some(&(_, cu)) = per[tau].iter().find(|(w, _)| *w == u as NodeId) {
                        row.push((cu, -1.0));
                    }
                }
                pb.add_row(..=0.0, row);
            }
        }
    }
    // Gamma as incoming lists: into[v] = [(u, Gamma(u, v))], from the belief's motion model
    let mut into: Vec<Vec<(NodeId, f64)>> = vec![Vec::new(); n];
    let mut unit = vec![0.0; n];
    for u in 0..n {
        unit[u] = 1.0;
        for (v, &w) in belief::predict(s, &unit).iter().enumerate() {
            if w > 0.0 {
                into[v].push((u, w));
            }
        }
        unit[u] = 0.0;
    }
    let mut prev_beta: Vec<Option<Col>> = vec![None; n];
    let mut prev_const: Vec<f64> = b.to_vec();
    let mut gamma_tau = 1.0;
    // upper bounds on alpha: the belief propagated with no capture at all
    let mut alpha_max = b.to_vec();
    for tau in 1..=h {
        gamma_tau *= p.discount;
        alpha_max = belief::predict(s, &alpha_max);
        let beta: Vec<Col> = (0..n).map(|_| pb.add_column(gamma_tau, 0.0..)).collect();
        for v in 0..n {
            // psi[tau][v] <= sum_s x[s][tau][v]
            let xs: Vec<Col> = x
                .iter()
                .filter_map(|per| per[tau].iter().find(|(w, _)| *w == v).map(|&(_, c)| c))
                .collect();
            let psi = if xs.is_empty() {
                None
            } else {
                let psi = pb.add_column(0.0, 0.0..=1.0);
                let mut row = vec![(psi, 1.0)];
                row.extend(xs.iter().map(|&c| (c, -1.0)));
                pb.add_row(..=0.0, row);
                Some(psi)
            };
            // beta[tau][v] - sum_u Gamma(u,v) beta[tau-1][u] + alpha_max[v] psi >= constant part
            // (alpha_max[v] bounds alpha[tau][v], so this is the model's big-M row with the
            // tightest valid M: the same integer optimum, a much stronger LP relaxation)
            let mut row = vec![(beta[v], 1.0)];
            let mut constant = 0.0;
            for &(u, w) in &into[v] {
                match prev_beta[u] {
                    Some(c) => row.push((c, -w)),
                    None => constant += w * prev_const[u],
                }
            }
            if let Some(psi) = psi {
                if alpha_max[v] > 0.0 {
                    row.push((psi, alpha_max[v]));
                }
            }
            pb.add_row(constant.., row);
        }
        prev_beta = beta.into_iter().map(Some).collect();
        prev_const = vec![0.0; n];
    }
    let mut model = pb.optimise(Sense::Minimise);
    model.make_quiet();
    model.set_option("threads", 1);
    model.set_option("random_seed", 0);
    model.set_option("mip_max_nodes", p.node_limit as i32);
    model.set_option("mip_rel_gap", p.gap);
    model.set_option("time_limit", p.time_limit);
    let solved = model.solve();
    let status = solved.status();
    match status {
        HighsModelStatus::Optimal
        | HighsModelStatus::ReachedIterationLimit
        | HighsModelStatus::ReachedTimeLimit
        | HighsModelStatus::ReachedSolutionLimit
        | HighsModelStatus::Unknown => {}
        other => return Err(format!("HiGHS returned {other:?}")),
    }
    if status == HighsModelStatus::ReachedTimeLimit {
        tracing::warn!(
            "milp: a solve hit its time limit ({} s); its incumbent depends on the machine",
            p.time_limit
        );
    }
    let sol = solved.get_solution();
    let cols = sol.columns();
    if cols.is_empty() {
        return Err("HiGHS found no feasible plan".into());
    }
    let next = x
        .iter()
        .zip(q)
        .map(|(per, &qs)| {
            per[1]
                .iter()
                .find(|&&(_, c)| cols[c.index()] > 0.5)
                .map(|&(v, _)| v)
                .unwrap_or(qs)
        })
        .collect();
    let gap = solved.mip_gap();
    tracing::debug!(gap, objective = solved.objective_value(), "milp solve");
    Ok(MilpDecision {
        next,
        gap: if gap.is_finite() { gap } else { 0.0 },
        objective: solved.objective_value(),
    })
}

/// Without the `milp` feature there is no solver.
#[cfg(not(feature = "milp"))]
pub fn solve(
    _s: &Scenario,
    _q: &[NodeId],
    _b: &[f64],
    _p: &MilpParams,
) -> Result<MilpDecision, String> {
    Err("rmures was built without the `milp` feature".into())
}
