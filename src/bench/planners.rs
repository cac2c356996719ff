//! Speed figures of the planners (MUSEUM, paper protocol): planning time of
//! `resilient_planner`, time per FHPE decision, time per MILP decision (in a
//! `--features milp` build), and the dense evaluator against
//! [`crate::exact::evaluate`]. `rmures bench --what planners` prints [`report`].

use super::{museum_scenario, spread_paths};
use crate::algo::planners::dense;
use crate::algo::planners::fhpe::{FhpeParams, FhpePlanner};
use crate::algo::planners::resilient::{plan, ResilientPlannerParams};
use crate::exact::{self, ExactLimits};
use crate::model::FailureModel;
use crate::policy::ControllerFactory;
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
