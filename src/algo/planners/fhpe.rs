//! `fhpe`: finite-horizon path enumeration with sequential allocation
//! (Hollinger et al. 2009), as specified in baselines.md section 7.
//!
//! The planner uses the belief `b_t(v) = P(target at v | no capture so far)`
//! of [`belief`]: the scenario's start distribution (zeroed on the robots'
//! start nodes, the capture check at `t = 0`) propagated with the scenario's
//! target motion (`random_walk`, `stationary`, `matrix`; for
//! `reactive_adversarial`, which depends on the robots, a random-walk belief).
//! At each step, robots `k = 1..N` in index order each enumerate every walk
//! `v_1..v_h` (`v_tau` in the closed neighbourhood of `v_{tau-1}`) from their
//! current node, scoring the team of robots `1..k` (earlier walks fixed) by
//! `J = sum_tau gamma^tau c_tau` with `alpha_tau = m_{tau-1} Gamma`,
//! `m_tau = alpha_tau (1 - occ_tau)`, `c_tau = |alpha_tau| - |m_tau|`; the best
//! walk is kept (ties: the lexicographically smallest node-index sequence)
//! and every robot executes its first move.
//!
//! Failures are ignored in planning: a failed robot's frozen node is planned
//! for and treated as searched in the belief (see [`belief::condition`] for
//! the case where that empties it).
//!
//! The planner is a function of the position history only, so it is
//! deterministic; its decisions are memoised by [`Memoized`] and shared by
//! every cell that differs only in its failure model.

#![allow(clippy::needless_range_loop, clippy::too_many_arguments)]

use super::belief;
use super::memo::{self, HistoryPlanner, Memoized};
use crate::algo::{Algorithm, ParamProblems, PrepareContext, Prepared};
use crate::graph::{Graph, NodeId};
use crate::model::Scenario;
use crate::policy::Policy;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// `fhpe: {horizon: 5, discount: 0.98}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FhpeParams {
    /// Planning horizon `h` (steps).
    pub horizon: usize,
    /// Discount `gamma`.
    pub discount: f64,
}

impl Default for FhpeParams {
    fn default() -> Self {
        FhpeParams {
            horizon: 5,
            discount: 0.98,
        }
    }
}

/// The `fhpe` algorithm.
pub struct Fhpe(pub FhpeParams);

impl Algorithm for Fhpe {
    fn name(&self) -> &'static str {
        "fhpe"
    }
    fn check_params(&self, problems: &mut ParamProblems) {
        let p = &self.0;
        problems.require((1..=8).contains(&p.horizon), "horizon", || {
            format!(
                "must be in 1..=8 (walk enumeration grows as degree^h), got {}",
                p.horizon
            )
        });
        problems.require(p.discount > 0.0 && p.discount <= 1.0, "discount", || {
            format!("must be in (0, 1], got {}", p.discount)
        });
    }
    fn prepare(&self, s: &Scenario, ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        // failures are ignored, so cells differing only in them share decisions
        let key = memo::failure_blind_key("fhpe", s, &self.0);
        let planner: Arc<Memoized<FhpePlanner>> = ctx
            .planners
            .shared(key, s.num_robots(), || FhpePlanner::new(s, &self.0));
        let mut extras = serde_json::Map::new();
        extras.insert(
            "belief_motion".into(),
            (if s.target.motion.is_reactive() {
                "random_walk (the target is reactive)"
            } else {
                "the target's motion"
            })
            .into(),
        );
        extras.insert("horizon".into(), self.0.horizon.into());
        extras.insert("discount".into(), self.0.discount.into());
        Ok(Prepared {
            policy: Policy::Controller(Box::new(planner)),
            extras,
            artifacts: Vec::new(),
            exact_stand_in: None,
        })
    }
}

/// The FHPE team planner (a [`HistoryPlanner`]).
pub struct FhpePlanner {
    s: Scenario,
    graph: Arc<Graph>,
    h: usize,
    discounts: Vec<f64>,
    sorted_nb: Vec<Vec<NodeId>>,
    // the belief motion's successor table (CSR), in `for_each_successor` order
    succ_start: Vec<usize>,
    succ: Vec<(u32, f64)>,
}

impl FhpePlanner {
    /// The planner for `s`.
    pub fn new(s: &Scenario, p: &FhpeParams) -> Self {
        let g = s.graph.clone();
        let sorted_nb = (0..g.num_nodes())
            .map(|v| {
                let mut nb: Vec<NodeId> = g
                    .closed_neighbourhood(v)
                    .iter()
                    .map(|&u| u as NodeId)
                    .collect();
                nb.sort_unstable();
                nb
            })
            .collect();
        let motion = s.target.motion.belief_motion();
        let (mut succ_start, mut succ) = (vec![0], Vec::new());
        for u in 0..g.num_nodes() {
            motion.for_each_successor(&g, u, |v, p| succ.push((v as u32, p)));
            succ_start.push(succ.len());
        }
        FhpePlanner {
            succ_start,
            succ,
            s: s.clone(),
            h: p.horizon,
            discounts: (0..=p.horizon).map(|k| p.discount.powi(k as i32)).collect(),
            sorted_nb,
            graph: g,
        }
    }

    fn propagate(&self, m: &[f64], out: &mut [f64]) {
        out.iter_mut().for_each(|x| *x = 0.0);
        for (u, &mu) in m.iter().enumerate() {
            if mu != 0.0 {
                for &(v, p) in &self.succ[self.succ_start[u]..self.succ_start[u + 1]] {
                    out[v as usize] += mu * p;
                }
            }
        }
    }

    /// One sequential-allocation decision: every robot's next node.
    pub fn decide(&self, belief: &[f64], positions: &[NodeId], next: &mut [NodeId]) {
        for (k, walk) in self.walks(belief, positions).iter().enumerate() {
            next[k] = walk[1];
        }
    }

    /// The sequential-allocation plan itself: every robot's walk
    /// `v_0 = positions[k], v_1, .., v_h` (the MILP's warm start).
    pub fn walks(&self, belief: &[f64], positions: &[NodeId]) -> Vec<Vec<NodeId>> {
        let n = self.graph.num_nodes();
        let h = self.h;
        let nr = positions.len();
        let mut occ = vec![vec![false; n]; h + 1];
        let mut occ_list: Vec<Vec<NodeId>> = vec![Vec::new(); h + 1];
        let mut ws = Work {
            alpha: vec![vec![0.0; n]; h + 1],
            m: vec![vec![0.0; n]; h + 1],
            walk: vec![0; h + 1],
            best: Vec::new(),
            best_j: f64::NEG_INFINITY,
        };
        ws.m[0].copy_from_slice(belief);
        let mut walks = Vec::with_capacity(nr);
        for k in 0..nr {
            ws.walk[0] = positions[k];
            ws.best.clear();
            ws.best_j = f64::NEG_INFINITY;
            self.dfs(1, 0.0, &occ, &occ_list, &mut ws);
            let best = ws.best.clone();
            for tau in 1..=h {
                let v = best[tau];
                if !occ[tau][v] {
                    occ[tau][v] = true;
                    occ_list[tau].push(v);
                }
            }
            walks.push(best);
        }
        walks
    }

    fn dfs(&self, tau: usize, j: f64, occ: &[Vec<bool>], occ_list: &[Vec<NodeId>], ws: &mut Work) {
        let h = self.h;
        {
            let (m, alpha) = (&ws.m[tau - 1], &mut ws.alpha[tau]);
            self.propagate(m, alpha);
        }
        let base: f64 = occ_list[tau].iter().map(|&v| ws.alpha[tau][v]).sum();
        let from = ws.walk[tau - 1];
        let gamma = self.discounts[tau];
        for &v in &self.sorted_nb[from] {
            let c = base + if occ[tau][v] { 0.0 } else { ws.alpha[tau][v] };
            let j2 = j + gamma * c;
            ws.walk[tau] = v;
            if tau == h {
                if j2 > ws.best_j {
                    ws.best_j = j2;
                    ws.best.clear();
                    ws.best.extend_from_slice(&ws.walk);
                }
            } else {
                {
                    let (lo, hi) = ws.m.split_at_mut(tau);
                    let _ = lo;
                    hi[0].copy_from_slice(&ws.alpha[tau]);
                    for &u in &occ_list[tau] {
                        hi[0][u] = 0.0;
                    }
                    hi[0][v] = 0.0;
                }
                self.dfs(tau + 1, j2, occ, occ_list, ws);
            }
        }
    }
}

struct Work {
    alpha: Vec<Vec<f64>>,
    m: Vec<Vec<f64>>,
    walk: Vec<NodeId>,
    best: Vec<NodeId>,
    best_j: f64,
}

impl HistoryPlanner for FhpePlanner {
    fn plan(&self, history: &[Vec<NodeId>]) -> Vec<NodeId> {
        let b = belief::from_history(&self.s, history);
        let positions = history.last().expect("a history has the current positions");
        let mut next = positions.clone();
        self.decide(&b, positions, &mut next);
        next
    }
}
