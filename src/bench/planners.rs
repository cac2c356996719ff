//! Speed figures of the planners (MUSEUM, paper protocol): planning time of
//! `resilient_planner` (default and thorough search), time per FHPE decision, time per MILP decision (in a
//! `--features milp` build), and the dense evaluator against
//! [`crate::exact::evaluate`]. `rmures bench --what planners` prints [`report`].

use super::{museum_scenario, spread_paths};
use crate::algo::planners::dense;
use crate::algo::planners::fhpe::{FhpeParams, FhpePlanner};
use crate::algo::planners::resilient::{plan, ResilientPlannerParams};
use crate::exact::{self, ExactLimits};
use crate::model::FailureModel;
use crate::policy::ControllerFactory;
use crate::sysinfo::{peak_rss_mib, reset_peak, thread_cpu_seconds};
use std::fmt::Write as _;
use std::time::Instant;

/// Runs the planner benchmarks for `robots` robots and returns the report.
pub fn report(robots: usize) -> anyhow::Result<String> {
    let n = robots;
    let mut out = String::new();
    // the engine bench's first two cases: pre-deployment 0.2, in-execution 0.04
    let cases = super::failure_cases(n).into_iter().take(2);
    let _ = writeln!(
        out,
        "planner bench: MUSEUM, {n} robots at depot 1, t_max = 140, random-walk target, one thread"
    );
    for (name, failure) in cases {
        let s = museum_scenario(n, failure)?;
        let paths = spread_paths(&s.graph, s.starts[0], n, s.t_max, 7);
        let t = Instant::now();
        let e1 = exact::evaluate(&s, &paths, &ExactLimits::default())?.mean_capture_time;
        let te = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let e2 = dense::mean_capture_time(&s, &paths);
        let td = t.elapsed().as_secs_f64();
        let _ = writeln!(out, "\n[{name}]");
        let _ = writeln!(
            out,
            "  exact::evaluate {:.2} ms, dense {:.2} ms, E[T] {e1:.6} vs {e2:.6}",
            te * 1e3,
            td * 1e3
        );
        let t = Instant::now();
        let (p, st) = plan(&s, &ResilientPlannerParams::default());
        let secs = t.elapsed().as_secs_f64();
        let ex = exact::evaluate(&s, &p, &ExactLimits::default())?;
        let _ = writeln!(
            out,
            "  resilient_planner: {secs:.2} s; RS constructed {:.4} -> planned {:.4} (exact {:.4}); {} sweeps, {} moves, {} candidates",
            st.constructed / s.t_max as f64,
            st.planned / s.t_max as f64,
            ex.resiliency_score,
            st.sweeps,
            st.accepted,
            st.candidates
        );
        if name.starts_with("pre") {
            // the thorough search of experiments/table2_planners_thorough.yaml
            let thorough = ResilientPlannerParams {
                kicks: 100,
                guided_kicks: 500,
                ..ResilientPlannerParams::default()
            };
            let c0 = thread_cpu_seconds();
            let t = Instant::now();
            let (p, st) = plan(&s, &thorough);
            let secs = t.elapsed().as_secs_f64();
            let cpu = c0.zip(thread_cpu_seconds()).map_or(secs, |(a, b)| b - a);
            let ex = exact::evaluate(&s, &p, &ExactLimits::default())?;
            let _ = writeln!(
                out,
                "  resilient_planner, thorough search (kicks 100, guided_kicks 500): {cpu:.2} s CPU ({secs:.2} s wall); exact RS {:.4}; {} + {} kicks kept",
                ex.resiliency_score, st.kicks_kept, st.guided_kept
            );
        }
    }
    let s = museum_scenario(n, FailureModel::none(n))?;
    let f =
        crate::algo::planners::memo::Memoized::new(FhpePlanner::new(&s, &FhpeParams::default()));
    let mut c = f.start(crate::rng::stream(0, 0, crate::rng::Purpose::Policy, 0));
    let mut pos = s.starts.clone();
    let mut next = pos.clone();
    let t = Instant::now();
    for step in 1..=s.t_max {
        c.step(step, &pos, &mut next);
        pos.copy_from_slice(&next);
    }
    let secs = t.elapsed().as_secs_f64();
    let _ = writeln!(
        out,
        "\n[fhpe, h = 5, no failures]\n  {:.3} ms per team decision ({} decisions, {n} robots)",
        secs * 1e3 / s.t_max as f64,
        s.t_max
    );
    if crate::algo::planners::milp::AVAILABLE {
        milp_report(&s, &mut out);
    }
    Ok(out)
}

/// Time per MILP decision along the first steps of an episode without
/// failures (the tables' settings, experiments/table2_milp.yaml, every step
/// solved), for both encodings of the model and two LP-iteration budgets
/// (the tables' 500 and a 6x larger one).
fn milp_report(s: &crate::model::Scenario, out: &mut String) {
    use crate::algo::planners::belief;
    use crate::algo::planners::milp::{Formulation, MilpParams, MilpPlanner};
    for budget in [500, 3000] {
        for formulation in [Formulation::Robots, Formulation::TeamFlow] {
            let p = MilpParams {
                node_limit: 50,
                lp_iteration_limit: Some(budget),
                formulation,
                ..MilpParams::default()
            };
            let planner = MilpPlanner::new(s, &p);
            let mut history = vec![s.starts.clone()];
            let (mut times, mut iters, mut gaps) = (Vec::new(), Vec::new(), Vec::new());
            let (mut budget_hits, mut time_hits) = (0, 0);
            for _ in 0..10 {
                let b = belief::from_history(s, &history);
                let t = Instant::now();
                let Ok(d) = planner.solve(history.last().expect("non-empty"), &b) else {
                    let _ = writeln!(out, "\n[milp]\n  a solve failed");
                    return;
                };
                times.push(t.elapsed().as_secs_f64());
                iters.push(d.lp_iterations as f64);
                budget_hits += usize::from(d.hit_lp_iteration_limit);
                time_hits += usize::from(d.hit_time_limit);
                gaps.push(d.gap);
                history.push(d.next);
            }
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
            let max = times.iter().cloned().fold(0.0, f64::max);
            let _ = writeln!(
                out,
                "\n[milp {formulation:?}, h = 5, warm start, node limit 50, LP budget {budget}, no failures]\n  {:.3} s per team decision (mean of the first {} steps, max {:.3} s), {:.0} LP iterations; {budget_hits} stopped by the budget, {time_hits} by the time limit; gaps (relative to the captured mass) {:.4}-{:.4}",
                mean(&times),
                times.len(),
                max,
                mean(&iters),
                gaps.iter().cloned().fold(f64::INFINITY, f64::min),
                gaps.iter().cloned().fold(0.0, f64::max)
            );
        }
    }
}

/// One scale cell: a graph, a team size, a failure model and the Monte
/// Carlo episodes to score it with.
struct ScaleCase {
    name: &'static str,
    graph: &'static str,
    robots: usize,
    failure: &'static str,
    runs: u64,
}

/// The scale cells at team size `n`: MUSEUM for `n <= 8`, the paper's
/// 10x10 grid up to 15 robots (Fig. 6), a 20x20 grid beyond; one
/// pre-deployment and one in-execution cell each, `t_max = n` on grids.
fn scale_cases(n: usize) -> Vec<ScaleCase> {
    let (graph, runs) = match n {
        0..=8 => ("museum", 200),
        9..=15 => ("{grid: {width: 10, height: 10}}\nhorizon: n", 50),
        _ => ("{grid: {width: 20, height: 20}}\nhorizon: n", 10),
    };
    vec![
        ScaleCase {
            name: "pre-deployment 0.2",
            graph,
            robots: n,
            failure: "{predeployment: 0.2}",
            runs,
        },
        ScaleCase {
            name: "in-execution 0.01 per step",
            graph,
            robots: n,
            failure: "{in_execution: 0.01}",
            runs,
        },
    ]
}

/// Time per cell (prepare, exact evaluation, Monte Carlo) and peak memory of
/// `fhpe`, `resilient_planner` and (with `--features milp`) `milp` with
/// `replan_every = horizon` (theta = h) at each team size of `sizes`, run
/// through the real loader and runner, one cell at a time. Exact figures
/// where the memory budget allows, Monte Carlo otherwise.
pub fn scale_report(sizes: &[usize]) -> anyhow::Result<String> {
    use crate::algo::SharedPlanners;
    use crate::runner::{self, RunOptions};
    let mut out = String::new();
    let _ = writeln!(
        out,
        "planner scale bench: one cell at a time, wall-clock seconds (all threads), peak resident MiB of the process during the cell"
    );
    let mut algos = vec!["fhpe", "resilient_planner"];
    if crate::algo::planners::milp::AVAILABLE {
        algos.push("{milp: {replan_every: 5, node_limit: 50}}");
    }
    for &n in sizes {
        for case in scale_cases(n) {
            let _ = writeln!(
                out,
                "\n[{} robots, {}, {}, {} Monte Carlo runs]",
                case.robots,
                case.graph.lines().next().unwrap_or(""),
                case.name,
                case.runs
            );
            for algo in &algos {
                let yaml = format!(
                    "name: scale\ngraph: {}\nrobots: {{count: {}}}\nfailure: {}\nalgorithm: {algo}\nevaluation: {{runs: {}}}\n",
                    case.graph, case.robots, case.failure, case.runs
                );
                let exp = crate::config::load_text("bench.yaml", &yaml, ".".as_ref(), "bench", &[])
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
                reset_peak();
                let t = Instant::now();
                let (res, timing, _) = runner::run_cell(
                    &exp.cells[0],
                    &RunOptions::default(),
                    &(),
                    &SharedPlanners::default(),
                )?;
                let secs = t.elapsed().as_secs_f64();
                let j = serde_json::to_value(&res)?;
                let exact = j["exact_resiliency_score"]
                    .as_f64()
                    .map_or_else(|| "skipped".to_string(), |x| format!("{x:.4}"));
                let _ = writeln!(
                    out,
                    "  {:<18} {secs:8.1} s (prepare {:.1}, exact {:.1}, MC {:.1}); peak {} MiB; RS MC {:.4} ± {:.4}, exact {exact}",
                    algo.split(':').next().unwrap_or(algo).trim_start_matches('{'),
                    timing.prepare_seconds,
                    timing.exact_seconds,
                    timing.monte_carlo_seconds,
                    peak_rss_mib().map_or("?".into(), |m| format!("{m:.0}")),
                    j["resiliency_score"].as_f64().unwrap_or(f64::NAN),
                    j["ci95_half_width"].as_f64().unwrap_or(f64::NAN)
                        / j["t_max"].as_f64().unwrap_or(f64::NAN),
                );
                if let Some(why) = j["exact_skipped"].as_str() {
                    let _ = writeln!(out, "    exact skipped: {why}");
                }
            }
        }
    }
    Ok(out)
}
