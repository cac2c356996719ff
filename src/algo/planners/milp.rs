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
//! executes the first move (or, with `replan_every: theta`, the plan's next
//! `theta` moves before solving again: Asfora's `theta`, where `theta = h` is
//! the cheap variant). The paper's row uses `M = 1`; here `M[tau][v]`
//! is the belief propagated `tau` steps with no capture, a valid upper bound
//! on `alpha[tau][v]`: the integer optimum is the same, but the LP
//! relaxation no longer zeroes a node's mass with a robot fraction of 1/n,
//! which is what made the `M = 1` model slow to close. Failures are ignored as in the paper's baseline: a
//! failed robot's frozen node is planned for and searched in the belief.
//! Two encodings of the team's moves (`formulation`): Asfora's binaries
//! `x[s][tau][v]` per robot (`robots`), or, by default, one integer flow
//! `f[tau][u -> v]` of identical robots on the time-expanded graph
//! (`team_flow`), with `sum_v f[0][u -> v]` = the robots at `u` and flow
//! conservation, and the robots at `v` at `tau` in the `psi` row. Robots are
//! interchangeable in the model (a perfect sensor, one capture rule), so
//! every integral flow splits into one walk per robot and the two have the
//! same integer optimum; the flow has no symmetry between co-located
//! robots, and HiGHS closes it 4-17 times faster (`rmures bench --what
//! planners`). The objective is minimised as minus the discounted captured
//! mass (a column fixed at 1 carries the constant), so the relative gap is
//! Asfora's, relative to what the plan catches.
//! Solves are single-threaded with a fixed seed and stop at deterministic
//! limits: the relative gap, a node limit and an LP-iteration budget
//! (`lp_iteration_limit`, enforced by a HiGHS callback), so a rerun gives
//! byte-identical results whatever the load and thread count. At HiGHS's
//! defaults the root node's cut rounds and sub-MIP heuristics run for
//! seconds before the first branching, so the node limit alone never binds
//! and a wall-clock limit would decide every plan; the time limit is now only
//! a safety net, and hitting it is logged once and counted (timings.json),
//! because a time-limited incumbent depends on the machine. Each solve's incumbent is seeded with FHPE's
//! sequential-allocation plan from the same belief (`warm_start`), so a
//! stopped solve still returns a plan at least that good under the MILP's
//! objective. Decisions ignore failures, so cells differing only in their
//! failure model share one memo ([`memo::SharedPlanners`]).
//! The solver is behind the cargo feature `milp` (HiGHS builds from C++ with
//! cmake); without it the algorithm is known but refuses to run.

use super::belief;
use super::fhpe::{FhpeParams, FhpePlanner};
use super::memo::{self, history_key, HistoryKey, HistoryPlanner, OnceMap};
use crate::algo::{Algorithm, ParamProblems, PrepareContext, Prepared};
use crate::graph::NodeId;
use crate::model::Scenario;
use crate::policy::Policy;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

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
    /// Relative MIP gap at which a solve stops (deterministic; default 0.01),
    /// relative to the plan's discounted captured mass (Asfora's objective).
    #[serde(default = "default_gap")]
    pub gap: f64,
    /// Branch-and-bound node limit per solve (deterministic; default 500).
    #[serde(default = "default_nodes")]
    pub node_limit: u32,
    /// LP-iteration budget per solve (deterministic; default 500): HiGHS
    /// is interrupted at its next limit check once the solve, its cut
    /// rounds and its heuristics have used this many simplex iterations.
    /// Single-threaded iteration counts do not depend on the machine, so,
    /// unlike the time limit, this stop keeps results bit-for-bit.
    /// `null` removes it.
    #[serde(default = "default_lp_iterations")]
    pub lp_iteration_limit: Option<u64>,
    /// Wall-clock limit per solve in seconds (a safety net; default 60).
    /// A solve stopped by it depends on the machine: it is logged and
    /// counted in timings.json.
    #[serde(default = "default_time")]
    pub time_limit: f64,
    /// Seed each solve's incumbent with FHPE's sequential-allocation plan
    /// from the same belief (default true): the model and its optimum are
    /// unchanged, but the node limit then stops at a plan at least as good.
    #[serde(default = "default_warm_start")]
    pub warm_start: bool,
    /// Replan every `theta` steps (Asfora's `theta`; default 1, replanning
    /// every step), executing the plan's next `theta` moves in between;
    /// `theta = horizon` is the cheap variant.
    #[serde(default = "default_replan_every")]
    pub replan_every: usize,
    /// How the team's moves are encoded (default `team_flow`).
    #[serde(default)]
    pub formulation: Formulation,
}

/// `milp.formulation`: two encodings of the same model (the same integer
/// optimum; they differ only in how fast HiGHS closes it).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Formulation {
    /// Asfora's: a binary `x[s][tau][v]` per robot, time and node. Robots
    /// at one node are interchangeable, so the model is highly symmetric.
    Robots,
    /// One integer flow `f[tau][u -> v]` (how many robots move `u -> v`)
    /// on the time-expanded graph; any integral flow splits into one walk
    /// per robot, so the symmetry is gone.
    #[default]
    TeamFlow,
}

fn default_replan_every() -> usize {
    1
}

fn default_warm_start() -> bool {
    true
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
    60.0
}
fn default_lp_iterations() -> Option<u64> {
    Some(500)
}

impl Default for MilpParams {
    fn default() -> Self {
        MilpParams {
            horizon: default_horizon(),
            discount: default_discount(),
            gap: default_gap(),
            node_limit: default_nodes(),
            lp_iteration_limit: default_lp_iterations(),
            time_limit: default_time(),
            warm_start: default_warm_start(),
            replan_every: default_replan_every(),
            formulation: Formulation::default(),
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
    fn check_params(&self, pr: &mut ParamProblems) {
        let p = &self.0;
        pr.require(AVAILABLE, "", || {
            "needs the HiGHS solver: build with `cargo build --release --features milp` (scripts/test sets up cmake and libclang)".into()
        });
        pr.require((1..=10).contains(&p.horizon), "horizon", || {
            format!("must be in 1..=10, got {}", p.horizon)
        });
        pr.require(p.discount > 0.0 && p.discount <= 1.0, "discount", || {
            format!("must be in (0, 1], got {}", p.discount)
        });
        pr.non_negative("gap", p.gap);
        pr.require(
            (1..=p.horizon).contains(&p.replan_every),
            "replan_every",
            || {
                format!(
                    "must be in 1..=horizon ({}), got {}",
                    p.horizon, p.replan_every
                )
            },
        );
        pr.positive("time_limit", p.time_limit);
        pr.require(
            p.lp_iteration_limit != Some(0),
            "lp_iteration_limit",
            || "must be positive (or null for none), got 0".into(),
        );
    }
    fn prepare(&self, s: &Scenario, ctx: &PrepareContext) -> anyhow::Result<Prepared> {
        let mut extras = serde_json::Map::new();
        extras.insert("milp_horizon".into(), self.0.horizon.into());
        extras.insert("milp_replan_every".into(), self.0.replan_every.into());
        if let Ok(opts) = std::env::var("RMURES_HIGHS_OPTS") {
            extras.insert("highs_options_from_environment".into(), opts.into());
        }
        // the decisions ignore failures: cells differing only in their
        // failure model share them
        let key = memo::failure_blind_key("milp", s, &self.0);
        let planner = ctx
            .planners
            .shared(key, s.num_robots(), || MilpPlanner::new(s, &self.0));
        Ok(Prepared {
            policy: Policy::Controller(Box::new(planner)),
            extras,
            artifacts: Vec::new(),
            exact_stand_in: None,
        })
    }
}

/// The planner: one MILP per decision.
pub struct MilpPlanner {
    /// The scenario (its graph, target model, horizon).
    pub s: Scenario,
    /// Parameters.
    pub params: MilpParams,
    /// FHPE with the same horizon and discount, for the warm starts.
    warm: Option<FhpePlanner>,
    /// Every solve's plan, by the history it was made from.
    plans: OnceMap<HistoryKey, Arc<Vec<Vec<NodeId>>>>,
    stats: SolveStats,
}

#[derive(Default)]
struct SolveStats {
    solves: AtomicU64,
    time_limit_hits: AtomicU64,
    lp_iteration_limit_hits: AtomicU64,
    lp_iterations: AtomicU64,
    failures: AtomicU64,
    /// The largest gap, as f64 bits (gaps are non-negative, so bit order is value order).
    max_gap_bits: AtomicU64,
}

impl MilpPlanner {
    /// The planner for `s`.
    pub fn new(s: &Scenario, p: &MilpParams) -> Self {
        let fhpe = FhpeParams {
            horizon: p.horizon,
            discount: p.discount,
        };
        MilpPlanner {
            s: s.clone(),
            params: p.clone(),
            warm: p.warm_start.then(|| FhpePlanner::new(s, &fhpe)),
            plans: OnceMap::new(),
            stats: SolveStats::default(),
        }
    }

    /// The plan made at the end of `history` (solved once per history).
    fn plan_from(&self, history: &[Vec<NodeId>]) -> Arc<Vec<Vec<NodeId>>> {
        let (plan, _) = self.plans.get_or_compute(history_key(history), || {
            let b = belief::from_history(&self.s, history);
            let q = history.last().expect("a history has the current positions");
            let st = &self.stats;
            st.solves.fetch_add(1, Ordering::Relaxed);
            Arc::new(match self.solve(q, &b) {
                Ok(d) => {
                    if d.hit_time_limit {
                        st.time_limit_hits.fetch_add(1, Ordering::Relaxed);
                    }
                    if d.hit_lp_iteration_limit {
                        st.lp_iteration_limit_hits.fetch_add(1, Ordering::Relaxed);
                    }
                    st.lp_iterations
                        .fetch_add(d.lp_iterations, Ordering::Relaxed);
                    st.max_gap_bits
                        .fetch_max(d.gap.max(0.0).to_bits(), Ordering::Relaxed);
                    d.walks
                }
                Err(e) => {
                    tracing::warn!("milp: {e}; robots stay");
                    st.failures.fetch_add(1, Ordering::Relaxed);
                    q.iter()
                        .map(|&v| vec![v; self.params.horizon + 1])
                        .collect()
                }
            })
        });
        plan
    }

    /// One decision from nodes `q` and belief `b`.
    pub fn solve(&self, q: &[NodeId], b: &[f64]) -> Result<MilpDecision, String> {
        let warm = self.warm.as_ref().map(|f| f.walks(b, q));
        solve(&self.s, q, b, &self.params, warm.as_deref())
    }
}

/// One solve's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct MilpDecision {
    /// Every robot's next node.
    pub next: Vec<NodeId>,
    /// The solver's relative MIP gap on the captured mass (0 when proven optimal).
    pub gap: f64,
    /// The discounted captured mass of the plan (what HiGHS maximises).
    pub captured: f64,
    /// The discounted uncaught mass of the plan (the objective).
    pub objective: f64,
    /// Every robot's planned walk `q, v_1, .., v_h`.
    pub walks: Vec<Vec<NodeId>>,
    /// Did the solve stop at its time limit (so its plan depends on the machine)?
    pub hit_time_limit: bool,
    /// Did the solve stop at its LP-iteration budget (a deterministic stop)?
    pub hit_lp_iteration_limit: bool,
    /// The simplex iterations the solve used (its cut rounds and heuristics included).
    pub lp_iterations: u64,
}

impl HistoryPlanner for MilpPlanner {
    fn plan(&self, history: &[Vec<NodeId>]) -> Vec<NodeId> {
        // the last replanning time t0 (a multiple of theta) and the move due now
        let t = history.len() - 1;
        let k = t % self.params.replan_every;
        let plan = self.plan_from(&history[..=t - k]);
        let q = &history[t];
        q.iter()
            .zip(plan.iter())
            .map(|(&v, walk)| match walk.get(k + 1) {
                // a robot that failed since the plan was made is not where it was meant to be
                Some(&w) if walk[k] == v && self.s.graph.is_move(v, w) => w,
                _ => v,
            })
            .collect()
    }
    fn stats(&self) -> Option<serde_json::Value> {
        let st = &self.stats;
        Some(serde_json::json!({
            "milp_solves": st.solves.load(Ordering::Relaxed),
            "milp_time_limit_hits": st.time_limit_hits.load(Ordering::Relaxed),
            "milp_lp_iteration_limit_hits": st.lp_iteration_limit_hits.load(Ordering::Relaxed),
            "milp_lp_iterations": st.lp_iterations.load(Ordering::Relaxed),
            "milp_failed_solves": st.failures.load(Ordering::Relaxed),
            "milp_max_gap": f64::from_bits(st.max_gap_bits.load(Ordering::Relaxed)),
        }))
    }
}

/// Columns and their warm-start values, in creation order.
#[cfg(feature = "milp")]
struct Builder {
    pb: highs::RowProblem,
    init: Vec<f64>,
}

#[cfg(feature = "milp")]
impl Builder {
    fn integer(&mut self, hi: f64, init: f64) -> highs::Col {
        self.init.push(init);
        self.pb.add_integer_column(0.0, 0.0..=hi)
    }
    fn continuous(&mut self, cost: f64, hi: f64, init: f64) -> highs::Col {
        self.init.push(init);
        self.pb.add_column(cost, 0.0..=hi)
    }
}

/// What a solve plans for: the graph, the robots' nodes, the horizon and
/// the warm start's walks.
#[cfg(feature = "milp")]
#[derive(Clone, Copy)]
struct Team<'a> {
    g: &'a crate::graph::Graph,
    q: &'a [NodeId],
    h: usize,
    warm: Option<&'a [Vec<NodeId>]>,
}

/// How the team's moves are encoded; the capture part is common.
#[cfg(feature = "milp")]
enum Moves {
    /// `x[s][tau]`: (node, column) per robot, for nodes within `tau` hops.
    Robots(Vec<Vec<Vec<(NodeId, highs::Col)>>>),
    /// `f[tau]`: ((u, v), column), the number of robots moving `u -> v`
    /// between `tau` and `tau + 1`; `into[tau][v]`: the columns flowing
    /// into `(tau + 1, v)`, in creation order.
    Flow {
        f: Vec<Vec<((NodeId, NodeId), highs::Col)>>,
        into: Vec<Vec<Vec<highs::Col>>>,
    },
}

#[cfg(feature = "milp")]
impl Moves {
    /// Asfora's per-robot binaries.
    fn robots(bd: &mut Builder, team: &Team) -> Self {
        let Team { g, q, h, warm } = *team;
        let n = g.num_nodes();
        let mut x: Vec<Vec<Vec<(NodeId, highs::Col)>>> = Vec::with_capacity(q.len());
        for (r, &qs) in q.iter().enumerate() {
            let mut per_tau = vec![Vec::new()];
            for tau in 1..=h {
                let cols: Vec<(NodeId, highs::Col)> = (0..n)
                    .filter(|&v| g.distance(qs, v) as usize <= tau)
                    .map(|v| {
                        (
                            v,
                            bd.integer(1.0, f64::from(warm.map(|w| w[r][tau]) == Some(v))),
                        )
                    })
                    .collect();
                bd.pb.add_row(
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
                    bd.pb.add_row(..=0.0, row);
                }
            }
        }
        Moves::Robots(x)
    }

    /// One integer flow of identical robots on the time-expanded graph.
    fn flow(bd: &mut Builder, team: &Team) -> Self {
        let Team { g, q, h, warm } = *team;
        let n = g.num_nodes();
        let size = q.len() as f64;
        // supply at tau = 0, then the nodes some robot can be at
        let mut level = vec![0.0; n];
        for &v in q {
            level[v] += 1.0;
        }
        let mut f: Vec<Vec<((NodeId, NodeId), highs::Col)>> = Vec::with_capacity(h);
        let mut into: Vec<Vec<Vec<highs::Col>>> = Vec::with_capacity(h);
        let none: Vec<Vec<highs::Col>> = vec![Vec::new(); n];
        for tau in 0..h {
            // the previous layer's inflow columns, by node
            let inflow = tau.checked_sub(1).map_or(&none, |t| &into[t]);
            let mut layer = Vec::new();
            let mut next_in: Vec<Vec<highs::Col>> = vec![Vec::new(); n];
            for u in 0..n {
                if tau == 0 && level[u] == 0.0 || tau > 0 && inflow[u].is_empty() {
                    continue;
                }
                let mut out = Vec::new();
                for &v in g.closed_neighbourhood(u) {
                    let v = v as NodeId;
                    let used = warm.map_or(0, |w| {
                        w.iter().filter(|w| w[tau] == u && w[tau + 1] == v).count()
                    });
                    let c = bd.integer(size, used as f64);
                    out.push((c, 1.0));
                    next_in[v].push(c);
                    layer.push(((u, v), c));
                }
                if tau == 0 {
                    bd.pb.add_row(level[u]..=level[u], out);
                } else {
                    // what flows out of u is what flowed in
                    out.extend(inflow[u].iter().map(|&c| (c, -1.0)));
                    bd.pb.add_row(0.0..=0.0, out);
                }
            }
            f.push(layer);
            into.push(next_in);
        }
        Moves::Flow { f, into }
    }

    /// The columns counting the robots at `v` at time `tau >= 1`.
    fn at(&self, tau: usize, v: NodeId) -> Vec<highs::Col> {
        match self {
            Moves::Robots(x) => x
                .iter()
                .filter_map(|per| per[tau].iter().find(|(w, _)| *w == v).map(|&(_, c)| c))
                .collect(),
            Moves::Flow { into, .. } => into[tau - 1][v].clone(),
        }
    }

    /// Every robot's walk `q, v_1, .., v_h` in the solution `cols`.
    fn walks(&self, g: &crate::graph::Graph, q: &[NodeId], cols: &[f64]) -> Vec<Vec<NodeId>> {
        match self {
            Moves::Robots(x) => x
                .iter()
                .zip(q)
                .map(|(per, &qs)| {
                    let mut walk = vec![qs];
                    for cols_tau in &per[1..] {
                        let prev = *walk.last().expect("non-empty");
                        let v = cols_tau
                            .iter()
                            .find(|&&(_, c)| cols[c.index()] > 0.5)
                            .map(|&(v, _)| v)
                            .filter(|&v| g.is_move(prev, v))
                            .unwrap_or(prev);
                        walk.push(v);
                    }
                    walk
                })
                .collect(),
            Moves::Flow { f, .. } => {
                // decompose the flow into paths, robots in order, edges in creation order
                let mut left: Vec<Vec<i64>> = f
                    .iter()
                    .map(|layer| {
                        layer
                            .iter()
                            .map(|&(_, c)| cols[c.index()].round() as i64)
                            .collect()
                    })
                    .collect();
                q.iter()
                    .map(|&qs| {
                        let mut walk = vec![qs];
                        for (tau, layer) in f.iter().enumerate() {
                            let u = *walk.last().expect("non-empty");
                            let pick = layer
                                .iter()
                                .zip(&left[tau])
                                .position(|(&((a, _), _), &k)| a == u && k > 0);
                            let v = match pick {
                                Some(i) => {
                                    left[tau][i] -= 1;
                                    layer[i].0 .1
                                }
                                None => u,
                            };
                            walk.push(v);
                        }
                        walk
                    })
                    .collect()
            }
        }
    }
}

/// Solves the horizon-`h` MILP from nodes `q` and belief `b`: builds the
/// robots' moves and the capture rows, configures HiGHS (warm start,
/// budget), solves, and reads the decision.
#[cfg(feature = "milp")]
pub fn solve(
    s: &Scenario,
    q: &[NodeId],
    b: &[f64],
    p: &MilpParams,
    warm: Option<&[Vec<NodeId>]>,
) -> Result<MilpDecision, String> {
    use highs::{RowProblem, Sense};
    let g = &*s.graph;
    let mut bd = Builder {
        pb: RowProblem::new(),
        init: Vec::new(),
    };
    let team = Team {
        g,
        q,
        h: p.horizon,
        warm,
    };
    let moves = match p.formulation {
        Formulation::Robots => Moves::robots(&mut bd, &team),
        Formulation::TeamFlow => Moves::flow(&mut bd, &team),
    };
    let offset = add_capture_rows(&mut bd, s, &team, &moves, b, p.discount);
    let Builder { pb, init } = bd;
    let mut model = pb.optimise(Sense::Minimise);
    configure(&mut model, p);
    if warm.is_some() {
        if let Err(e) = model.try_set_solution(Some(&init), None, None, None) {
            tracing::warn!("milp: HiGHS refused the warm start ({e:?}); solving without it");
        }
    }
    let mut budget = lp_budget::Budget::new(p.lp_iteration_limit);
    let solved = budget.solve(model)?;
    let (hit_time_limit, hit_lp_iteration_limit) = stop_reason(&solved, &budget, p)?;
    let walks = moves.walks(g, q, solved.get_solution().columns());
    let next = walks.iter().map(|w| w[1]).collect();
    let (gap, captured, objective) = gap_and_objective(&solved, offset);
    tracing::debug!(gap, objective, captured, "milp solve");
    Ok(MilpDecision {
        next,
        gap,
        captured,
        objective,
        walks,
        hit_time_limit,
        hit_lp_iteration_limit,
        lp_iterations: budget.lp_iterations(),
    })
}

/// The target's motion as incoming lists, `into[v] = [(u, Gamma(u, v))]`,
/// from the belief's motion model.
#[cfg(feature = "milp")]
fn incoming_motion(s: &Scenario) -> Vec<Vec<(NodeId, f64)>> {
    let n = s.num_nodes();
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
    into
}

/// The uncaught-mass columns `beta[tau][v]` and their rows for `tau =
/// 1..=h` (with the warm plan's values as the initial solution); returns the
/// objective's constant offset `sum_tau gamma^tau sum_v alpha_max[tau][v]`,
/// carried by a column fixed at 1 so that the objective is minus the
/// discounted captured mass.
#[cfg(feature = "milp")]
fn add_capture_rows(
    bd: &mut Builder,
    s: &Scenario,
    team: &Team<'_>,
    moves: &Moves,
    b: &[f64],
    discount: f64,
) -> f64 {
    use highs::Col;
    let n = s.num_nodes();
    let q = team.q;
    let at = |r: usize, tau: usize| team.warm.map(|w| w[r][tau]);
    let into = incoming_motion(s);
    let mut prev_beta: Vec<Option<Col>> = vec![None; n];
    let mut prev_const: Vec<f64> = b.to_vec();
    let mut gamma_tau = 1.0;
    let mut offset = 0.0;
    // upper bounds on alpha: the belief propagated with no capture at all
    let mut alpha_max = b.to_vec();
    // the warm plan's uncaught mass (beta at tau - 1)
    let mut warm_beta = b.to_vec();
    for tau in 1..=team.h {
        gamma_tau *= discount;
        alpha_max = belief::predict(s, &alpha_max);
        offset += gamma_tau * alpha_max.iter().sum::<f64>();
        let mut occupied = vec![false; n];
        for r in 0..q.len() {
            if let Some(v) = at(r, tau) {
                occupied[v] = true;
            }
        }
        warm_beta = belief::predict(s, &warm_beta);
        for v in 0..n {
            if occupied[v] {
                warm_beta[v] = (warm_beta[v] - alpha_max[v]).max(0.0);
            }
        }
        let beta: Vec<Col> = (0..n)
            .map(|v| bd.continuous(gamma_tau, f64::INFINITY, warm_beta[v]))
            .collect();
        for v in 0..n {
            // psi[tau][v] <= the number of robots at v
            let xs = moves.at(tau, v);
            let psi = if xs.is_empty() {
                None
            } else {
                let psi = bd.continuous(0.0, 1.0, f64::from(occupied[v]));
                let mut row = vec![(psi, 1.0)];
                row.extend(xs.iter().map(|&c| (c, -1.0)));
                bd.pb.add_row(..=0.0, row);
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
            bd.pb.add_row(constant.., row);
        }
        prev_beta = beta.into_iter().map(Some).collect();
        prev_const = vec![0.0; n];
    }
    // the objective as minus the discounted capture mass, so that the relative
    // gap is relative to what the plan catches (the uncaught mass is mostly
    // out of reach and would make a 1 % gap a loose one)
    bd.init.push(1.0);
    bd.pb.add_column(-offset, 1.0..=1.0);
    offset
}

/// HiGHS's options: one thread, a fixed seed, the limits; then the
/// diagnostic overrides of `RMURES_HIGHS_OPTS` (recorded in results.json's extras).
#[cfg(feature = "milp")]
fn configure(model: &mut highs::Model, p: &MilpParams) {
    model.make_quiet();
    if std::env::var_os("RMURES_HIGHS_LOG").is_some() {
        model.set_option("output_flag", true);
        model.set_option("log_to_console", true);
    }
    model.set_option("threads", 1);
    model.set_option("random_seed", 0);
    model.set_option("mip_max_nodes", p.node_limit as i32);
    model.set_option("mip_rel_gap", p.gap);
    model.set_option("time_limit", p.time_limit);
    if let Ok(opts) = std::env::var("RMURES_HIGHS_OPTS") {
        for kv in opts.split(',').filter(|x| !x.is_empty()) {
            let (k, v) = kv.split_once('=').unwrap_or((kv, ""));
            if let Ok(x) = v.parse::<i32>() {
                model.set_option(k, x);
            } else if let Ok(x) = v.parse::<f64>() {
                model.set_option(k, x);
            } else if let Ok(x) = v.parse::<bool>() {
                model.set_option(k, x);
            } else {
                model.set_option(k, v);
            }
        }
    }
}

/// Why the solve stopped, `(hit_time_limit, hit_lp_iteration_limit)`, or
/// an error when HiGHS failed or found no feasible plan.
#[cfg(feature = "milp")]
fn stop_reason(
    solved: &highs::SolvedModel,
    budget: &lp_budget::Budget,
    p: &MilpParams,
) -> Result<(bool, bool), String> {
    use highs::HighsModelStatus;
    let status = solved.status();
    match status {
        HighsModelStatus::Optimal
        | HighsModelStatus::ReachedIterationLimit
        | HighsModelStatus::ReachedTimeLimit
        | HighsModelStatus::ReachedSolutionLimit
        | HighsModelStatus::ReachedInterrupt
        | HighsModelStatus::Unknown => {}
        other => return Err(format!("HiGHS returned {other:?}")),
    }
    let hit_lp_iteration_limit = status == HighsModelStatus::ReachedInterrupt;
    if hit_lp_iteration_limit && !budget.hit() {
        return Err("HiGHS was interrupted by something other than the LP-iteration budget".into());
    }
    let hit_time_limit = status == HighsModelStatus::ReachedTimeLimit;
    if hit_time_limit {
        warn_time_limit_once(p.time_limit);
    }
    if solved.primal_solution_status() != highs::HighsSolutionStatus::Feasible {
        return Err("HiGHS found no feasible plan".into());
    }
    Ok((hit_time_limit, hit_lp_iteration_limit))
}

/// `(gap, captured, objective)`: the gap relative to the captured mass,
/// computed here (HiGHS divides by its objective, which is ~0, and the gap
/// meaningless, when the plan catches nothing; a bound within HiGHS's
/// absolute gap, 1e-6, closes it).
#[cfg(feature = "milp")]
fn gap_and_objective(solved: &highs::SolvedModel, offset: f64) -> (f64, f64, f64) {
    let upper = solved.objective_value();
    let lower = solved
        .double_info_value(c"mip_dual_bound")
        .unwrap_or(f64::NEG_INFINITY);
    let captured = -upper;
    let gap = if upper - lower <= 1e-6 {
        0.0
    } else {
        (upper - lower) / captured.abs().max(1e-12)
    };
    (gap, captured, upper + offset)
}

/// One warning per process: every later hit is only counted (timings.json's
/// `milp_time_limit_hits`), so a long run does not flood the terminal.
#[cfg(feature = "milp")]
fn warn_time_limit_once(seconds: f64) {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        tracing::warn!(
            "milp: a solve hit its time limit ({seconds} s), so its incumbent depends on the \
             machine and the run is not reproducible; later hits are counted in timings.json \
             (milp_time_limit_hits). Raise time_limit or lower lp_iteration_limit."
        )
    });
}

/// The deterministic LP-iteration budget: a HiGHS MIP-interrupt callback
/// that stops the solve once its simplex iterations reach the limit. HiGHS
/// calls it at its own limit checks (between root cut rounds, between
/// nodes), so the stop point is a function of the model alone when the
/// solve is single-threaded.
#[cfg(feature = "milp")]
mod lp_budget {
    use highs::{Model, SolvedModel};
    use highs_sys::{HighsCallbackDataIn, HighsCallbackDataOut};
    use std::os::raw::{c_char, c_int, c_void};

    /// The limit, whether it fired, and the solve's simplex iterations so far.
    pub struct Budget {
        limit: Option<i64>,
        hit: bool,
        seen: i64,
    }

    impl Budget {
        pub fn new(limit: Option<u64>) -> Self {
            Budget {
                limit: limit.map(|n| i64::try_from(n).unwrap_or(i64::MAX)),
                hit: false,
                seen: 0,
            }
        }

        /// The solve's simplex iterations (its heuristics' and sub-MIPs' included).
        pub fn lp_iterations(&self) -> u64 {
            self.seen.max(0) as u64
        }

        /// Did the budget stop the solve?
        pub fn hit(&self) -> bool {
            self.hit
        }

        /// Solve `model` under the budget. The callback is registered for
        /// the solve only: it is removed before the model is returned, so no
        /// later use of the model can reach this `Budget` through HiGHS.
        pub fn solve(&mut self, mut model: Model) -> Result<SolvedModel, String> {
            let ptr = model.as_mut_ptr();
            // SAFETY: `ptr` is the live HiGHS instance owned by `model`. The
            // pointer handed to HiGHS is to `self`, which is mutably borrowed
            // (so neither moved nor read elsewhere) until this function
            // returns, and the callback is unregistered before that; the
            // callback runs only inside `model.solve()`, on this thread
            // (threads = 1; HiGHS never calls it from sub-MIPs).
            let ok = unsafe {
                highs_sys::Highs_setCallback(
                    ptr,
                    Some(on_mip_check),
                    (self as *mut Budget).cast::<c_void>(),
                ) == highs_sys::kHighsStatusOk
                    && highs_sys::Highs_startCallback(ptr, highs_sys::kHighsCallbackMipInterrupt)
                        == highs_sys::kHighsStatusOk
            };
            if !ok {
                return Err("HiGHS refused the LP-iteration budget's callback".into());
            }
            let mut solved = model.solve();
            // SAFETY: as above; a null callback and data unregister it.
            unsafe {
                highs_sys::Highs_setCallback(solved.as_mut_ptr(), None, std::ptr::null_mut());
            }
            // HiGHS's own count covers any iterations after the last check
            self.seen = self.seen.max(solved.simplex_iteration_count());
            Ok(solved)
        }
    }

    unsafe extern "C" fn on_mip_check(
        kind: c_int,
        _message: *const c_char,
        out: *const HighsCallbackDataOut,
        input: *mut HighsCallbackDataIn,
        user: *mut c_void,
    ) {
        if kind != highs_sys::kHighsCallbackMipInterrupt
            || out.is_null()
            || input.is_null()
            || user.is_null()
        {
            return;
        }
        // SAFETY: `user` is the `Budget` registered in `Budget::solve`, alive
        // and not otherwise borrowed during the solve; HiGHS passes valid structs.
        unsafe {
            let budget = &mut *user.cast::<Budget>();
            budget.seen = (*out).mip_total_lp_iterations;
            if let Some(limit) = budget.limit {
                if budget.seen >= limit {
                    (*input).user_interrupt = 1;
                    budget.hit = true;
                }
            }
        }
    }
}

/// Without the `milp` feature there is no solver.
#[cfg(not(feature = "milp"))]
pub fn solve(
    _s: &Scenario,
    _q: &[NodeId],
    _b: &[f64],
    _p: &MilpParams,
    _warm: Option<&[Vec<NodeId>]>,
) -> Result<MilpDecision, String> {
    Err("rmures was built without the `milp` feature".into())
}
