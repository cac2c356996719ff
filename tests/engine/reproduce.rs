//! The committed results reproduce: a run directory's `config.yaml`, rerun,
//! gives its `results.json` byte for byte (the rule every refactor keeps).
//!
//! The fast run directories are checked here; every one of them, MILP and
//! the slow tables included, by the ignored test below (about two CPU-hours:
//! `cargo test --release --features milp --test engine -- --ignored reproduce`).

use rmures::config;
use rmures::runner::{self, RunOptions};
use std::path::{Path, PathBuf};

/// Reruns `dir/config.yaml` and compares with `dir/results.json`.
fn reproduces(dir: &Path) {
    let want = std::fs::read_to_string(dir.join("results.json"))
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let exp = config::load(&dir.join("config.yaml"), &[]).unwrap_or_else(|e| panic!("{e}"));
    let out = runner::run(&exp, &RunOptions::default(), &())
        .unwrap_or_else(|e| panic!("{}: {e:#}", dir.display()));
    let got = rmures::report::results_json(&exp, &out);
    if got != want {
        let line = got
            .lines()
            .zip(want.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(0);
        panic!(
            "{}: results.json differs from line {}:\n  committed: {}\n  rerun:     {}",
            dir.display(),
            line + 1,
            want.lines().nth(line).unwrap_or(""),
            got.lines().nth(line).unwrap_or("")
        );
    }
}

fn results_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/results")
}

/// Run directories that rerun in seconds: planners, learners, engine checks.
const FAST: &[&str] = &[
    "planners/fig4_planners",
    "planners/table3_planners_schedule_n3_fhpe",
    "learners/fig4_toy_learners",
];

#[test]
fn fast_committed_results_rerun_byte_for_byte() {
    for d in FAST {
        reproduces(&results_root().join(d));
    }
}

/// Every run directory under docs/results (those that need the `milp`
/// feature only in such a build).
#[test]
#[ignore = "reruns every committed result: about two CPU-hours"]
fn every_committed_result_reruns_byte_for_byte() {
    let mut dirs = Vec::new();
    let mut stack = vec![results_root()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.file_name().is_some_and(|n| n == "config.yaml") {
                dirs.push(d.clone());
            }
        }
    }
    dirs.sort();
    let milp_built = rmures::algo::planners::milp::AVAILABLE;
    let mut checked = 0;
    for d in &dirs {
        let text = std::fs::read_to_string(d.join("config.yaml")).unwrap();
        if text.contains("milp:") && !milp_built {
            eprintln!("skipped (needs --features milp): {}", d.display());
            continue;
        }
        eprintln!("rerunning {}", d.display());
        reproduces(d);
        checked += 1;
    }
    assert!(checked > 0, "no run directory under docs/results");
}
