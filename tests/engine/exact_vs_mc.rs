//! The exact evaluator agrees with Monte Carlo on random small instances:
//! every target motion, start rule, failure model (independent, per robot,
//! scheduled), failed-robot mode, capture rule, and K = 1 or 2 targets.

use super::common::{instances, load};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use rmures::runner::{self, RunOptions};

proptest! {
    #![proptest_config(Config { cases: 48, rng_seed: RngSeed::Fixed(20261213), failure_persistence: None, ..Config::default() })]

    #[test]
    fn exact_lies_inside_the_monte_carlo_interval(inst in instances(3, 5)) {
        let runs = 20_000;
        let yaml = inst.yaml(runs);
        let out = runner::run(&load(&yaml), &RunOptions::default(), &()).unwrap();
        let c = &out.cells[0];
        // 4.5 sigma: 48 cases x 2 checks must not fail by chance
        let p = c.exact_capture_probability.unwrap();
        let se_p = (p * (1.0 - p) / runs as f64).sqrt();
        prop_assert!((c.capture_rate - p).abs() <= 4.5 * se_p + 1e-9, "capture rate {} vs exact {p}\n{yaml}", c.capture_rate);
        if inst.targets == 1 {
            let e = c.exact_mean_capture_time.unwrap();
            let hw = c.ci95_half_width.unwrap();
            prop_assert!((c.mean_capture_time - e).abs() <= 4.5 * hw / 1.96 + 1e-9, "E[T] {} ± {hw} vs exact {e}\n{yaml}", c.mean_capture_time);
        } else {
            let e = c.exact_mean_targets_captured.unwrap().unwrap();
            let hw = c.targets_captured_ci95_half_width.unwrap();
            prop_assert!((c.mean_targets_captured.unwrap() - e).abs() <= 4.5 * hw / 1.96 + 1e-9, "targets {:?} ± {hw} vs exact {e}\n{yaml}", c.mean_targets_captured);
        }
    }
}

#[test]
fn exact_matches_monte_carlo_on_a_museum_plan() {
    let yaml = "graph: museum\nrobots: {count: 5}\nfailure: {predeployment: 0.2, in_execution: 0.01}\nalgorithm: {fixed_paths: {paths: [[1, 9, 10, 11, 28, 29, 34, 35, 36, 37], [1, 9, 10, 12, 16, 17, 13, 10, 18, 19], [1, 9, 10, 27, 49, 50, 52, 53, 56, 64], [1, 7, 6, 7, 8, 7, 1, 2, 3, 2, 4], [1, 9, 10, 20, 21, 22, 23, 24, 25, 26]]}}\nevaluation: {runs: 100000}\n";
    let c = runner::run(&load(yaml), &RunOptions::default(), &())
        .unwrap()
        .cells
        .remove(0);
    let e = c.exact_mean_capture_time.unwrap();
    super::common::within_ci(c.mean_capture_time, c.ci95_half_width.unwrap(), e, 4.0);
}
