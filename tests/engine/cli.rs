//! The `rmures` binary: what a user sees.

use std::path::PathBuf;
use std::process::Command;

fn rmures() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rmures"))
}

/// Runs `rmures ARGS` in `dir` and asserts that it succeeded.
fn ok(dir: &std::path::Path, args: &[&str]) -> std::process::Output {
    let out = rmures().args(args).current_dir(dir).output().unwrap();
    assert!(
        out.status.success(),
        "rmures {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rmures-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const EXP: &str = "name: cli\ngraph: {nodes: [1, 2, 3], edges: [[1, 2], [2, 3]]}\nrobots: {count: 2, start: [1, 1]}\ntarget: {motion: random_walk, start: {weights: {2: 0.5, 3: 0.5}}, count: 1}\nfailure: {predeployment: [0.1, 0.2], in_execution: [0.05, 0.0], failed_robots: withdraw}\nalgorithm: {fixed_paths: {paths: [[1, 2, 3], [1, 1, 2]]}}\nevaluation: {runs: 20000, exact: true}\n";

#[test]
fn run_writes_results_csv_and_the_resolved_config() {
    let d = scratch("run");
    std::fs::write(d.join("e.yaml"), EXP).unwrap();
    let out = ok(&d, &["run", "e.yaml", "--out", "o", "--threads", "2"]);
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(
        table.contains("fixed_paths") && table.contains("RS exact"),
        "{table}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("o/results.json")).unwrap()).unwrap();
    let cell = &json["cells"][0];
    for key in [
        "algorithm",
        "graph",
        "robots",
        "rho_pre",
        "rho_exec",
        "t_max",
        "runs",
        "mean_capture_time",
        "ci95_half_width",
        "resiliency_score",
        "capture_rate",
        "exact_mean_capture_time",
        "exact_resiliency_score",
        "exact_capture_probability",
    ] {
        assert!(!cell[key].is_null(), "{key} missing in {cell}");
    }
    assert_eq!(cell["robots"], 2);
    assert!(
        std::fs::read_to_string(d.join("o/results.csv"))
            .unwrap()
            .lines()
            .count()
            == 2
    );
    // the resolved config reruns to the same results.json, byte for byte
    let first = std::fs::read(d.join("o/results.json")).unwrap();
    ok(&d, &["run", "o/config.yaml", "--out", "o2", "-q"]);
    assert_eq!(first, std::fs::read(d.join("o2/results.json")).unwrap());
    let one = rmures()
        .args(["run", "e.yaml", "--out", "o3", "-q", "--threads", "1"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert!(one.status.success());
    assert_eq!(first, std::fs::read(d.join("o3/results.json")).unwrap());
}

#[test]
fn a_bad_file_fails_with_its_location_and_writes_nothing() {
    let d = scratch("bad");
    std::fs::write(d.join("e.yaml"), EXP.replace("[0.1, 0.2]", "[0.1, 2.0]")).unwrap();
    let out = rmures()
        .args(["run", "e.yaml", "--out", "o"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.starts_with("error: e.yaml:5:"), "{err}");
    assert!(err.contains("probability must be in [0, 1]"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!d.join("o").exists(), "output written for a bad file");
}

#[test]
fn validate_prints_the_resolved_config_and_cell_count() {
    let d = scratch("validate");
    std::fs::write(
        d.join("e.yaml"),
        format!("{EXP}sweep: {{robots.count: [2], failure.predeployment: [0.1, 0.3]}}\n")
            .replace("[0.1, 0.2]", "0.1"),
    )
    .unwrap();
    let out = ok(&d, &["validate", "e.yaml", "--set", "seed=4"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("seed: 4") && text.contains("valid, 2 cells"),
        "{text}"
    );
    let out = rmures()
        .args(["validate", "e.yaml", "--set", "nonsense"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn graph_describes_and_exports_dot() {
    let out = rmures().args(["graph", "museum"]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("nodes:     70")
            && text.contains("edges:     93")
            && text.contains("depot:     1"),
        "{text}"
    );
    let out = rmures()
        .args(["graph", "office", "--dot"])
        .output()
        .unwrap();
    let dot = String::from_utf8(out.stdout).unwrap();
    assert!(
        dot.starts_with("graph \"office\" {") && dot.matches(" -- ").count() == 65,
        "{dot}"
    );
    let out = rmures().args(["graph", "nowhere"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn help_teaches_with_examples() {
    let out = rmures().arg("--help").output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("Examples:") && text.contains("rmures run experiments/quickstart.yaml"),
        "{text}"
    );
    let out = rmures().args(["run", "--help"]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("--set") && text.contains("--threads"),
        "{text}"
    );
    // the sweep commands teach with examples, one per line
    for (cmd, example) in [
        ("run", "\n  rmures run experiments/table2.yaml --shard 1/4 --out runs/t2-shard1\n"),
        ("merge", "\n  rmures merge runs/a runs/b --out runs/exp"),
        ("slurm", "\n  rmures slurm experiments/table3.yaml --out runs/table3 --tasks 16 --time 04:00:00 --submit\n"),
    ] {
        let out = rmures().args([cmd, "--help"]).output().unwrap();
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.contains("Examples:") && text.contains(example), "{cmd}: {text}");
    }
}

#[test]
fn eval_scores_trained_weights_under_another_failure_model() {
    let d = scratch("eval");
    let exp = "name: tr\ngraph: fig4_toy\nrobots: {count: 2}\ntarget: {motion: stationary, start: {weights: {A: 0.8, B: 0.2}}}\nfailure: {in_execution: 0.1}\nhorizon: 2\nalgorithm: {v2dn: {epochs: 300}}\nevaluation: {runs: 500}\n";
    std::fs::write(d.join("e.yaml"), exp).unwrap();
    ok(&d, &["run", "e.yaml", "--out", "o", "-q"]);
    let trained: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("o/results.json")).unwrap()).unwrap();
    ok(
        &d,
        &[
            "eval",
            "o/cell000-weights.json",
            "e.yaml",
            "--set",
            "failure.in_execution=0.4",
            "--out",
            "ev",
            "-q",
        ],
    );
    let ev: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("ev/results.json")).unwrap()).unwrap();
    // the same greedy paths, scored under the other failure model
    assert_eq!(
        ev["cells"][0]["greedy_paths"],
        trained["cells"][0]["greedy_paths"]
    );
    assert_eq!(ev["cells"][0]["rho_exec"], 0.4);
    assert!(!ev["cells"][0]["exact_capture_probability"].is_null());
    let bad = rmures()
        .args(["eval", "e.yaml", "e.yaml"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("not a learner weights file"));
}

#[test]
fn compare_puts_a_run_beside_the_papers_table() {
    let d = scratch("compare");
    let exp = "name: cmp\ngraph: museum\nrobots: {count: 3}\ntarget: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}\nfailure: {predeployment: 0.1}\nhorizon: 2n\nalgorithm: random_walk\nevaluation: {runs: 200}\nsweep:\n  failure.predeployment: [0.1, 0.2]\n";
    std::fs::write(d.join("e.yaml"), exp).unwrap();
    ok(&d, &["run", "e.yaml", "--out", "o", "--quiet"]);
    let out = ok(&d, &["compare", "o"]);
    let md = String::from_utf8(out.stdout).unwrap();
    assert!(md.contains("Table II: pre-deployment failures"), "{md}");
    // our Monte Carlo figure with its half-width, beside the paper's best (V2DN's 0.169)
    let row = md
        .lines()
        .find(|l| l.starts_with("| MUSEUM | 3 | 0.1 |"))
        .unwrap_or_else(|| panic!("{md}"));
    assert!(row.contains('±') && row.contains("0.169 (v2dn)"), "{row}");
    assert!(
        md.lines().any(|l| l.starts_with("| MUSEUM | 3 | 0.2 |")),
        "{md}"
    );
    // a file that is not a results.json: a clear error, exit code 2
    let bad = rmures()
        .args(["compare", "e.yaml"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("e.yaml: not a results.json"));
}
