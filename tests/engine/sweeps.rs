//! Sweeps expand to their cross product in order; `--set` overrides any
//! field at any depth, including inside a sweep's cells.

use super::common::{load, load_with, run};

const BASE: &str = "graph: fig4_toy\nrobots: {count: 2}\ntarget: {motion: stationary, start: {weights: {A: 0.8, B: 0.2}}}\nhorizon: 1\nalgorithm: {fixed_paths: {paths: [[D, A], [D, B]]}}\nevaluation: {runs: 100}\n";

#[test]
fn a_sweep_is_the_cross_product_last_key_fastest() {
    let y = format!(
        "{BASE}sweep:\n  failure.in_execution: [0.1, 0.2, 0.3]\n  capture: [node, node_or_swap]\n"
    );
    let cells = run(&y);
    assert_eq!(cells.len(), 6);
    let got: Vec<(f64, String)> = cells
        .iter()
        .map(|c| {
            (
                c.rho_exec.unwrap(),
                serde_json::to_value(c.capture)
                    .unwrap()
                    .as_str()
                    .unwrap()
                    .to_string(),
            )
        })
        .collect();
    assert_eq!(got[0], (0.1, "node".to_string()));
    assert_eq!(got[1], (0.1, "node_or_swap".to_string()));
    assert_eq!(got[5], (0.3, "node_or_swap".to_string()));
    for c in &cells {
        let rho = c.rho_exec.unwrap();
        assert!((c.exact_capture_probability.unwrap() - (1.0 - rho)).abs() < 1e-12);
        assert_eq!(c.sweep.len(), 2);
    }
}

#[test]
fn sweeps_can_replace_whole_algorithms_and_graphs() {
    let y = "graph: museum\nrobots: {count: 2}\nalgorithm: random_walk\nevaluation: {runs: 200}\nsweep:\n  graph: [museum, office, {grid: {width: 4, height: 3}}]\n";
    let cells = run(y);
    let graphs: Vec<&str> = cells.iter().map(|c| c.graph.as_str()).collect();
    assert_eq!(graphs, ["museum", "office", "grid4x3"]);
    let t: Vec<u32> = cells.iter().map(|c| c.t_max).collect();
    assert_eq!(t, [140, 120, 24]);
    let y = format!(
        "{BASE}sweep:\n  algorithm: [random_walk, {{fixed_paths: {{paths: [[D, A], [D, A]]}}}}]\n"
    );
    let names: Vec<String> = run(&y).into_iter().map(|c| c.algorithm).collect();
    assert_eq!(names, ["random_walk", "fixed_paths"]);
}

#[test]
fn set_overrides_scalars_lists_and_nested_maps() {
    let e = load_with(
        BASE,
        &[
            "failure.in_execution=0.3",
            "robots.start=[D, D]",
            "seed=9",
            "evaluation.runs=7",
        ],
    )
    .unwrap();
    let c = &e.cells[0];
    assert_eq!(c.raw.seed, 9);
    assert_eq!(c.raw.evaluation.runs, 7);
    assert_eq!(
        c.scenario.failure.in_execution,
        rmures::model::ExecFailures::PerStep(vec![0.3, 0.3])
    );
    let e = load_with(BASE, &["target.start={node: B}"]).unwrap();
    assert_eq!(e.cells[0].scenario.target.start, vec![0.0, 0.0, 1.0]);
    // the resolved config records the override
    let yaml =
        rmures::report::resolved_yaml(&load_with(BASE, &["failure.predeployment=0.4"]).unwrap());
    assert!(yaml.contains("predeployment: 0.4"), "{yaml}");
}

#[test]
fn set_applies_before_the_sweep_and_bad_sets_are_reported() {
    let y = format!("{BASE}sweep:\n  failure.in_execution: [0.1, 0.2]\n");
    let e = load_with(&y, &["failure.predeployment=0.5"]).unwrap();
    assert_eq!(e.cells.len(), 2);
    assert!(e
        .cells
        .iter()
        .all(|c| c.scenario.failure.predeployment == vec![0.5, 0.5]));
    let err = load_with(BASE, &["robots.count=abc"])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("--set robots.count=abc") && err.contains("invalid type"),
        "{err}"
    );
    let err = load_with(BASE, &["robots.cont=3"]).unwrap_err().to_string();
    assert!(err.contains("unknown field `cont`"), "{err}");
    let err = load_with(BASE, &["horizon.x=3"]).unwrap_err().to_string();
    assert!(
        err.contains("`horizon` is the value `1`, not a map"),
        "{err}"
    );
}

#[test]
fn a_resolved_config_reruns_to_the_same_cells() {
    let y = format!("{BASE}sweep:\n  failure.in_execution: [0.1, 0.2]\n");
    let e = load(&y);
    let text = rmures::report::resolved_yaml(&e);
    let again = load(&text);
    assert_eq!(again.cells.len(), 2);
    for (a, b) in e.cells.iter().zip(&again.cells) {
        assert_eq!(a.key, b.key);
        assert_eq!(a.scenario.failure, b.scenario.failure);
        assert_eq!(a.scenario.target, b.scenario.target);
    }
}
