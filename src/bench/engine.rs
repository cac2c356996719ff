//! Engine speed: Monte Carlo throughput (robot-steps and episodes per
//! second) for fixed paths on MUSEUM with 5 robots and `t_max = 140`, and the
//! time of one exact evaluation of the same plan, under pre-deployment and
//! in-execution failures (`rmures bench --what engine`).

use super::{failure_cases, museum_scenario, spread_paths};
use crate::exact::{self, ExactLimits};
use crate::montecarlo;
use crate::policy::Policy;
use std::fmt::Write as _;
use std::time::Instant;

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
