//! `rmures bench`: the engine's speed figures, printed.
//!
//! Speed goals live here, not in timed unit tests: Monte Carlo throughput
//! (robot-steps and episodes per second) for fixed paths on MUSEUM with 5
//! robots and `t_max = 140`, and the time of one exact evaluation of the
//! same plan, under pre-deployment and in-execution failures.

use crate::algo::Policy;
use crate::config::graphs::load_named;
use crate::exact::{self, ExactLimits};
use crate::graph::{Graph, NodeId};
use crate::model::{
    CaptureRule, ExecFailures, FailedRobots, FailureModel, Motion, Scenario, TargetModel,
};
use crate::montecarlo;
use crate::rng::{below, stream, Purpose};
use std::fmt::Write as _;
use std::sync::Arc;
use std::time::Instant;

/// Sweeping paths for a benchmark: robot `i` walks greedily towards the
/// nodes it has visited least, with seeded tie-breaks (legal, deterministic,
/// and spread over the graph like a real plan).
pub fn spread_paths(
    g: &Graph,
    start: NodeId,
    robots: usize,
    t_max: u32,
    seed: u64,
) -> Vec<Vec<NodeId>> {
    let mut visits = vec![0u32; g.num_nodes()];
    let mut paths = Vec::new();
    for i in 0..robots {
        let mut rng = stream(seed, i as u64, Purpose::Setup, 0);
        let mut p = vec![start];
        let mut v = start;
        for _ in 0..t_max {
            let nb = g.neighbours(v);
            let least = nb.iter().map(|&u| visits[u as usize]).min().unwrap_or(0);
            let cands: Vec<u32> = nb
                .iter()
                .copied()
                .filter(|&u| visits[u as usize] == least)
                .collect();
            v = cands[below(&mut rng, cands.len())] as NodeId;
            visits[v] += 1;
            p.push(v);
        }
        paths.push(p);
    }
    paths
}

/// The benchmark scenario: MUSEUM, 5 robots at depot 1, the paper's target protocol.
pub fn museum_scenario(robots: usize, failure: FailureModel) -> anyhow::Result<Scenario> {
    let g = Arc::new(load_named("museum")?);
    let depot = g.depot().expect("museum has a depot");
    let starts = vec![depot; robots];
    let start = crate::model::start_distribution(&g, &starts).expect("museum has far nodes");
    let t_max = 2 * g.num_nodes() as u32;
    Ok(Scenario {
        graph: g,
        starts,
        target: TargetModel::new(start, Motion::RandomWalk, 1),
        failure,
        capture: CaptureRule::Node,
        t_max,
    })
}

/// The failure models the benchmarks time: pre-deployment ρ = 0.2,
/// in-execution ρ = 0.04, and in-execution 0.04 with stationary sensors.
pub fn failure_cases(n: usize) -> Vec<(&'static str, FailureModel)> {
    vec![
        (
            "pre-deployment rho = 0.2",
            FailureModel {
                predeployment: vec![0.2; n],
                ..FailureModel::none(n)
            },
        ),
        (
            "in-execution rho = 0.04",
            FailureModel {
                in_execution: ExecFailures::PerStep(vec![0.04; n]),
                ..FailureModel::none(n)
            },
        ),
        (
            "in-execution 0.04, stationary sensors",
            FailureModel {
                in_execution: ExecFailures::PerStep(vec![0.04; n]),
                failed_robots: FailedRobots::StationarySensor,
                ..FailureModel::none(n)
            },
        ),
    ]
}

/// Runs the benchmarks and returns the report.
pub fn run(runs: u64, threads: Option<usize>) -> anyhow::Result<String> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(t) = threads {
        b = b.num_threads(t);
    }
    let pool = b.build()?;
    let mut out = String::new();
    let n = 5;
    let cases = failure_cases(n);
    let _ = writeln!(out, "rmures bench: MUSEUM, {n} robots at depot 1, t_max = 140, random-walk target, fixed spread paths");
    let _ = writeln!(out, "threads: {}", pool.current_num_threads());
    for (name, failure) in cases {
        let s = museum_scenario(n, failure)?;
        let paths = spread_paths(&s.graph, s.starts[0], n, s.t_max, 7);
        let policy = Policy::FixedPaths(paths.clone());
        // warm up, then time
        pool.install(|| montecarlo::evaluate(&s, &policy, 1, 0, 10_000, &|_| {}))?;
        let t = Instant::now();
        let tot = pool.install(|| montecarlo::evaluate(&s, &policy, 1, 0, runs, &|_| {}))?;
        let secs = t.elapsed().as_secs_f64();
        let mut times = Vec::new();
        let mut ex = Ok(None);
        for _ in 0..20 {
            let t = Instant::now();
            ex = exact::evaluate(&s, &paths, &ExactLimits::default()).map(Some);
            times.push(t.elapsed().as_secs_f64());
            if ex.is_err() {
                break;
            }
        }
        times.sort_by(f64::total_cmp);
        let mean_t = tot.sum_t as f64 / tot.runs as f64;
        let _ = writeln!(out, "\n[{name}]");
        let _ = writeln!(
            out,
            "  monte carlo: {runs} episodes in {secs:.3} s = {:.1} M robot-steps/s, {:.2} M episodes/s (mean T {mean_t:.2})",
            tot.robot_steps as f64 / secs / 1e6,
            runs as f64 / secs / 1e6
        );
        let _ = match ex {
            Ok(Some(ex)) => writeln!(
                out,
                "  exact:       {:.3} ms median of 20 (E[T] {:.2}, RS {:.4}, {} failure states)",
                times[times.len() / 2] * 1e3,
                ex.mean_capture_time,
                ex.resiliency_score,
                ex.peak_states
            ),
            Ok(None) => Ok(()),
            Err(e) => writeln!(out, "  exact:       not done after {:.1} s: {e}", times[0]),
        };
    }
    Ok(out)
}
