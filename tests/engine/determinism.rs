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
