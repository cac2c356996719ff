//! Same file and seed give byte-identical results.json, whatever the thread
//! count; a cell's numbers do not depend on the other cells of its sweep.

use super::common::load;
use rmures::report::results_json;
use rmures::runner::{self, RunOptions};

const EXP: &str = "name: det\nseed: 5\ngraph: museum\nrobots: {count: 3}\nfailure: {predeployment: 0.2, in_execution: 0.02, failed_robots: stationary_sensor}\nalgorithm: random_walk\nevaluation: {runs: 9000}\nsweep:\n  target.motion: [random_walk, reactive_adversarial]\n";

fn json(yaml: &str, threads: usize) -> String {
    let exp = load(yaml);
    let out = runner::run(
        &exp,
        &RunOptions {
            threads: Some(threads),
            ..Default::default()
        },
        &(),
    )
    .unwrap();
    results_json(&exp, &out)
}

#[test]
fn results_are_identical_across_reruns_and_thread_counts() {
    let one = json(EXP, 1);
    assert_eq!(one, json(EXP, 1), "rerun differs");
    assert_eq!(one, json(EXP, 2), "1 vs 2 threads differ");
    assert_eq!(one, json(EXP, 3), "1 vs 3 threads differ");
    assert!(
        !one.contains("seconds"),
        "results.json must hold no timings"
    );
}

#[test]
fn fixed_path_results_are_identical_across_thread_counts() {
    let y = "graph: office\nrobots: {count: 2}\nfailure: {in_execution: {schedule: [5, 9]}}\nalgorithm: {fixed_paths: {paths: [[43, 44, 45], [43, 44, 58, 42]]}}\nevaluation: {runs: 12345}\n";
    assert_eq!(json(y, 1), json(y, 2));
}

#[test]
fn a_different_seed_changes_the_monte_carlo_figures() {
    let a = json(EXP, 2);
    let b = json(&EXP.replace("seed: 5", "seed: 6"), 2);
    assert_ne!(a, b);
}

#[test]
fn a_cell_does_not_depend_on_the_other_cells() {
    let cell = |yaml: &str, motion: &str| {
        let exp = load(yaml);
        let out = runner::run(&exp, &RunOptions::default(), &()).unwrap();
        out.cells
            .into_iter()
            .find(|c| c.target_motion == motion)
            .unwrap()
            .mean_capture_time
    };
    let both = cell(EXP, "reactive_adversarial");
    let alone = cell(
        &EXP.replace(
            "[random_walk, reactive_adversarial]",
            "[reactive_adversarial]",
        ),
        "reactive_adversarial",
    );
    assert_eq!(both, alone);
}

#[test]
fn closed_loop_planners_are_identical_across_thread_counts() {
    // pre-deployment failures and a schedule: exact rollouts per failure
    // history run in parallel, Monte Carlo episodes share the decision memo
    let y = "graph: {grid: {width: 4, height: 3}}\nrobots: {count: 3, start: [1, 1, 1]}\nfailure: {predeployment: 0.2, in_execution: {schedule: [3, 6]}}\nhorizon: 14\nalgorithm: fhpe\nevaluation: {runs: 3000}\nsweep:\n  algorithm: [fhpe, adaptive_planner]\n";
    let one = json(y, 1);
    assert_eq!(one, json(y, 2), "1 vs 2 threads differ");
    assert_eq!(one, json(y, 3), "1 vs 3 threads differ");
    assert!(one.contains("adaptive_planner") && one.contains("exact_resiliency_score"));
}

/// Cells run several at once on several threads: a sweep of planners,
/// failure-blind learners that share one training per team, and learners
/// that train per cell gives the bytes of one cell after the other, and the
/// cells of a shared training wait for the one training it.
#[test]
fn cells_run_at_once_give_the_bytes_of_cells_run_one_by_one() {
    let y = "name: at-once\nseed: 2\ngraph: {grid: {width: 3, height: 3}}\nrobots: {count: 2}\ntarget: {start: uniform}\nfailure: {predeployment: 0.2}\nhorizon: 8\nalgorithm: random_walk\nevaluation: {runs: 400, memory_budget_mib: 64}\nsweep:\n  algorithm: [{ce_pg: {epochs: 120}}, {v2dn: {epochs: 120}}, fhpe, {resilient_planner: {window: 2}}]\n  failure.predeployment: [0.1, 0.2, 0.3]\n";
    let one = json(y, 1);
    assert_eq!(one, json(y, 2), "1 vs 2 threads differ");
    assert_eq!(one, json(y, 4), "1 vs 4 threads differ");
}

/// A value several cells share is made once, even when they ask at once,
/// and values of other keys are made meanwhile.
#[test]
fn a_shared_value_is_made_once_however_many_cells_ask_at_once() {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let reg = rmures::algo::SharedPlanners::default();
    let (made, inside, most_inside) = (
        AtomicUsize::new(0),
        AtomicUsize::new(0),
        AtomicUsize::new(0),
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap();
    let got: Vec<u64> = pool.install(|| {
        (0..32u64)
            .into_par_iter()
            .map(|i| {
                *reg.shared_value(format!("key {}", i % 3), || {
                    made.fetch_add(1, Ordering::SeqCst);
                    let now = inside.fetch_add(1, Ordering::SeqCst) + 1;
                    most_inside.fetch_max(now, Ordering::SeqCst);
                    std::thread::sleep(std::time::Duration::from_millis(50));
                    inside.fetch_sub(1, Ordering::SeqCst);
                    10 + i % 3
                })
            })
            .collect()
    });
    assert_eq!(made.load(Ordering::SeqCst), 3);
    // the registry is not locked while a value is made
    assert!(
        most_inside.load(Ordering::SeqCst) >= 2,
        "made one at a time"
    );
    assert!(got.iter().enumerate().all(|(i, &v)| v == 10 + i as u64 % 3));
}

/// How many cells run at once: one per thread, no more than the cells, and
/// no more than three quarters of the free memory holds at the largest
/// cell budget (one when the free memory is unknown).
#[test]
fn cells_at_once_respect_threads_cells_and_memory() {
    use rmures::runner::cells_at_once;
    let exp = load("graph: museum\nrobots: {count: 2}\nalgorithm: random_walk\nevaluation: {runs: 10, memory_budget_mib: 1000}\nsweep:\n  seed: [1, 2, 3, 4, 5]\n");
    let cells: Vec<_> = exp.cells.iter().collect();
    assert_eq!(cells_at_once(&cells, 8, Some(1 << 20)), 5);
    assert_eq!(cells_at_once(&cells, 2, Some(1 << 20)), 2);
    assert_eq!(cells_at_once(&cells, 8, Some(3000)), 2);
    assert_eq!(cells_at_once(&cells, 8, Some(100)), 1);
    assert_eq!(cells_at_once(&cells, 8, None), 1);
    assert_eq!(cells_at_once(&cells[..0], 8, Some(1 << 20)), 1);
}

/// With two threads two cells are in flight at once (a cell begins before
/// the one begun before it ends). The first cell waits (up to 60 s) for a
/// second to begin, so the test does not depend on how the OS schedules the
/// pool's threads on a loaded machine; a runner that ran one cell at a time
/// would keep it waiting and fail.
#[test]
fn two_threads_run_two_cells_at_once() {
    use rmures::config::Cell;
    use rmures::runner::{CellResult, RunObserver};
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::time::{Duration, Instant};
    #[derive(Default)]
    struct InFlight {
        now: AtomicUsize,
        most: AtomicUsize,
        begun: AtomicUsize,
    }
    impl RunObserver for InFlight {
        fn cell_preparing(&self, _c: &Cell) {
            let now = self.now.fetch_add(1, Ordering::SeqCst) + 1;
            self.most.fetch_max(now, Ordering::SeqCst);
            let first = self.begun.fetch_add(1, Ordering::SeqCst) == 0;
            let t0 = Instant::now();
            while first
                && self.most.load(Ordering::SeqCst) < 2
                && t0.elapsed() < Duration::from_secs(60)
            {
                std::thread::sleep(Duration::from_millis(5));
            }
        }
        fn cell_finished(&self, _c: &Cell, _r: &CellResult) {
            self.now.fetch_sub(1, Ordering::SeqCst);
        }
    }
    let exp = load("graph: museum\nrobots: {count: 2}\nalgorithm: {v2dn: {epochs: 300}}\nevaluation: {runs: 50, memory_budget_mib: 64}\nsweep:\n  seed: [1, 2, 3, 4]\n");
    // two cells run at once only where the free memory holds two of their
    // budgets (64 MiB each, at most three quarters of what is free)
    let cells: Vec<&Cell> = exp.cells.iter().collect();
    let free = rmures::sysinfo::available_mib();
    if runner::cells_at_once(&cells, 2, free) < 2 {
        eprintln!("skipped: {free:?} MiB free holds one cell at a time");
        return;
    }
    let seen = InFlight::default();
    let opts = RunOptions {
        threads: Some(2),
        ..Default::default()
    };
    runner::run(&exp, &opts, &seen).unwrap();
    assert_eq!(seen.most.load(Ordering::SeqCst), 2, "two cells in flight");
}
