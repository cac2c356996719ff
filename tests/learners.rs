//! V2DN / VDN learners: the Fig. 4 crossover via the exact evaluator,
//! determinism of training, weights round trip, and (ignored) speed.

use rmures::algo::LearnerWeights;
use rmures::config::load_text;
use rmures::runner::{run, RunOutput};

fn run_yaml(yaml: &str, sets: &[&str]) -> RunOutput {
    let sets: Vec<_> = sets.iter().map(|s| s.parse().unwrap()).collect();
    let exp = load_text("inline.yaml", yaml, ".".as_ref(), "inline", &sets).unwrap();
    run(&exp, &Default::default(), &()).unwrap()
}

const FIG4: &str = r#"
graph: fig4_toy
robots: {count: 2, start: D}
target: {motion: stationary, start: {weights: {A: 0.8, B: 0.2}}}
failure: {in_execution: 0.1}
horizon: 1
algorithm: {fixed_paths: {paths: [[D, A], [D, B]]}}
evaluation: {runs: 200}
"#;

/// Disperse (A + B) captures w.p. 1 - rho, both to A w.p. 0.8 (1 - rho^2):
/// dispersing is better exactly when rho < 0.25.
#[test]
fn fig4_crossover_at_quarter_is_exact() {
    for rho in [0.0, 0.05, 0.1, 0.2, 0.24, 0.25, 0.26, 0.3, 0.4, 0.6, 0.9] {
        let r = format!("failure.in_execution={rho}");
        let disp = run_yaml(FIG4, &[&r]).cells[0]
            .exact_capture_probability
            .unwrap();
        let cong = run_yaml(FIG4, &[&r, "algorithm.fixed_paths.paths=[[D, A], [D, A]]"]).cells[0]
            .exact_capture_probability
            .unwrap();
        assert!((disp - (1.0 - rho)).abs() < 1e-12, "rho {rho}: {disp}");
        assert!(
            (cong - 0.8 * (1.0 - rho * rho)).abs() < 1e-12,
            "rho {rho}: {cong}"
        );
        if rho < 0.25 {
            assert!(disp > cong, "rho {rho}");
        } else if rho > 0.25 {
            assert!(disp < cong, "rho {rho}");
        } else {
            assert!((disp - cong).abs() < 1e-12);
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(32))]
    /// The same for random rho: the sign of disperse - conglomerate is the sign of 0.25 - rho.
    #[test]
    fn fig4_crossover_random_rho(rho in 0.0f64..0.999) {
        let r = format!("failure.in_execution={rho}");
        let disp = run_yaml(FIG4, &[&r]).cells[0].exact_capture_probability.unwrap();
        let cong = run_yaml(FIG4, &[&r, "algorithm.fixed_paths.paths=[[D, A], [D, A]]"]).cells[0]
            .exact_capture_probability
            .unwrap();
        let gap = disp - cong; // = (1 - rho)(1 - 0.8 (1 + rho)) = 0.8 (1 - rho)(0.25 - rho)
        proptest::prop_assert!((gap - 0.8 * (1.0 - rho) * (0.25 - rho)).abs() < 1e-12);
        proptest::prop_assert_eq!(gap > 0.0, rho < 0.25);
    }
}

const SMALL: &str = r#"
graph: {grid: {width: 3, height: 3}}
robots: {count: 3, start: 1}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.2, in_execution: 0.05}
horizon: 2n
algorithm: {v2dn: {epochs: 300, hidden: 8}}
evaluation: {runs: 200}
seed: 7
"#;

#[test]
fn training_is_deterministic() {
    for algo in [
        "algorithm={v2dn: {epochs: 300, hidden: 8}}",
        "algorithm={vdn: {epochs: 300, hidden: 8, td_target: max, optimizer: adam}}",
    ] {
        let a = run_yaml(SMALL, &[algo]);
        let b = run_yaml(SMALL, &[algo]);
        let ja = serde_json::to_string(&a.cells).unwrap();
        let jb = serde_json::to_string(&b.cells).unwrap();
        assert_eq!(ja, jb);
        let wa: Vec<_> = a
            .artifacts
            .iter()
            .map(|(_, x)| x.contents.clone())
            .collect();
        let wb: Vec<_> = b
            .artifacts
            .iter()
            .map(|(_, x)| x.contents.clone())
            .collect();
        assert_eq!(wa, wb);
        assert!(a.cells[0].extras.contains_key("greedy_paths"));
        // another seed trains differently
        let c = run_yaml(SMALL, &[algo, "seed=8"]);
        let wc: Vec<_> = c
            .artifacts
            .iter()
            .map(|(_, x)| x.contents.clone())
            .collect();
        assert_ne!(wa, wc);
    }
}

#[test]
fn weights_replay_gives_the_greedy_paths() {
    let out = run_yaml(SMALL, &[]);
    let (_, art) = out
        .artifacts
        .iter()
        .find(|(_, a)| a.file_name == "weights.json")
        .unwrap();
    let w = LearnerWeights::from_json(std::str::from_utf8(&art.contents).unwrap()).unwrap();
    // same scenario, another failure model: same paths (the policy ignores failures)
    let exp = load_text(
        "inline.yaml",
        SMALL,
        ".".as_ref(),
        "inline",
        &["failure.predeployment=0.5".parse().unwrap()],
    )
    .unwrap();
    let paths = w.greedy_paths(&exp.cells[0].scenario).unwrap();
    let labels: Vec<Vec<serde_json::Value>> = paths
        .iter()
        .map(|p| {
            p.iter()
                .map(|&v| serde_json::to_value(exp.cells[0].scenario.graph.label(v)).unwrap())
                .collect()
        })
        .collect();
    assert_eq!(
        serde_json::to_value(&labels).unwrap(),
        out.cells[0].extras["greedy_paths"]
    );
    let csv = out
        .artifacts
        .iter()
        .find(|(_, a)| a.file_name == "learning_curve.csv")
        .unwrap();
    let text = std::str::from_utf8(&csv.1.contents).unwrap();
    assert!(text.starts_with("epoch,return,mean_squared_td_error\n"));
    assert_eq!(text.lines().count(), 1 + 3);
}

/// Paper-scale training time: `cargo test --release --test learners -- --ignored --nocapture`.
#[test]
#[ignore]
fn bench_paper_scale_training() {
    print!("{}", rmures::bench::training::report(30_000).unwrap());
}

/// Runs `yaml` on 1 thread (recording every cell's training progress) and
/// on 2, checks that results.json and every artefact are byte-identical, and
/// returns the experiment, the 1-thread run and the progress seen:
/// `(cell, epochs done, epochs)`.
fn run_on_one_and_two_threads(
    yaml: &str,
) -> (
    rmures::config::Experiment,
    RunOutput,
    Vec<(usize, u64, u64)>,
) {
    use rmures::config::Cell;
    use rmures::runner::{RunObserver, RunOptions};
    use std::sync::Mutex;
    struct Epochs(Mutex<Vec<(usize, u64, u64)>>);
    impl RunObserver for Epochs {
        fn epochs_done(&self, cell: &Cell, done: u64, total: u64) {
            self.0.lock().unwrap().push((cell.index, done, total));
        }
    }
    let exp = load_text("inline.yaml", yaml, ".".as_ref(), "inline", &[]).unwrap();
    let opts = |t| RunOptions {
        threads: Some(t),
        ..Default::default()
    };
    let seen = Epochs(Mutex::new(Vec::new()));
    let one = run(&exp, &opts(1), &seen).unwrap();
    let two = run(&exp, &opts(2), &()).unwrap();
    assert_eq!(
        rmures::report::results_json(&exp, &one),
        rmures::report::results_json(&exp, &two)
    );
    assert_eq!(one.artifacts.len(), two.artifacts.len());
    for (a, b) in one.artifacts.iter().zip(&two.artifacts) {
        assert_eq!(a.1.contents, b.1.contents, "{}", a.1.file_name);
    }
    let seen = seen.0.into_inner().unwrap();
    (exp, one, seen)
}

/// The `weights.json` artefact of `cell`.
fn weights_of(out: &RunOutput, cell: usize) -> LearnerWeights {
    let art = out
        .artifacts
        .iter()
        .find(|(c, a)| *c == cell && a.file_name == "weights.json")
        .unwrap();
    LearnerWeights::from_json(std::str::from_utf8(&art.1.contents).unwrap()).unwrap()
}

/// Issue 11: the policy learners are deterministic for a seed on any thread
/// count (results.json and every artefact), report their greedy policy's
/// exact figures beside the sampled policy's Monte Carlo ones, and their
/// weights replay the greedy paths; issue 13: learners report their
/// training progress to the run's observer.
#[test]
fn policy_learners_are_deterministic_and_report_progress() {
    let yaml = r#"
graph: {grid: {width: 3, height: 3}}
robots: {count: 2}
target: {start: uniform}
failure: {predeployment: 0.2}
algorithm: ce_pg
evaluation: {runs: 300}
sweep:
  algorithm: [{ce_pg: {epochs: 250}}, {msac_searcher: {epochs: 150, warmup: 20, batch: 8}}]
"#;
    let (exp, one, seen) = run_on_one_and_two_threads(yaml);
    assert_eq!(
        seen,
        vec![
            (0, 100, 250),
            (0, 200, 250),
            (0, 250, 250),
            (1, 100, 150),
            (1, 150, 150)
        ]
    );
    for (cell, name) in one.cells.iter().zip(["ce_pg", "msac_searcher"]) {
        assert_eq!(cell.algorithm, name);
        assert!(
            cell.exact_resiliency_score.is_some(),
            "{name}: no exact figures"
        );
        assert!(cell.extras["test_policy"]
            .as_str()
            .unwrap()
            .contains("Monte Carlo"));
        let w = weights_of(&one, cell.cell);
        assert_eq!(w.algorithm, name);
        let paths = w.greedy_paths(&exp.cells[cell.cell].scenario).unwrap();
        let labels: Vec<Vec<serde_json::Value>> = paths
            .iter()
            .map(|p| {
                p.iter()
                    .map(|&v| serde_json::to_value(exp.cells[0].scenario.graph.label(v)).unwrap())
                    .collect()
            })
            .collect();
        let reported = cell.extras["greedy_paths"].as_array().unwrap();
        for (got, want) in labels.iter().zip(reported) {
            assert_eq!(
                &got[..want.as_array().unwrap().len()],
                want.as_array().unwrap().as_slice()
            );
        }
    }
}

/// Issue 11: the categorical learners (`pd_fac`, `drl_searcher`) train one
/// model per graph and team when they train without failures, so the cells
/// of a Table II row share it (trained once: only the first reports
/// progress; same greedy paths); they are deterministic on any thread
/// count, their greedy policy is scored exactly, their weights replay it,
/// and several targets are refused with the parameter's key path.
#[test]
fn categorical_learners_share_one_model_per_team_and_replay_their_weights() {
    let yaml = r#"
graph: {grid: {width: 3, height: 3}}
robots: {count: 2}
target: {start: uniform}
failure: {predeployment: 0.2}
algorithm: pd_fac
evaluation: {runs: 300}
sweep:
  algorithm: [{pd_fac: {epochs: 200, warmup: 20, batch: 8}}, {drl_searcher: {epochs: 200, warmup: 20, batch: 8}}]
  failure.predeployment: [0.1, 0.3]
"#;
    let (exp, one, seen) = run_on_one_and_two_threads(yaml);
    let trained: Vec<usize> = seen.iter().map(|e| e.0).collect();
    assert!(trained.contains(&0) && trained.contains(&2), "{trained:?}");
    assert!(
        !trained.contains(&1) && !trained.contains(&3),
        "{trained:?}"
    );
    for pair in one.cells.chunks(2) {
        assert_eq!(
            pair[0].extras["greedy_paths"],
            pair[1].extras["greedy_paths"]
        );
        assert_ne!(
            pair[0].exact_resiliency_score, pair[1].exact_resiliency_score,
            "another rho, another score"
        );
    }
    for (cell, name) in one.cells.iter().zip(["pd_fac", "pd_fac", "drl_searcher"]) {
        assert_eq!(cell.algorithm, name);
        let exact = cell.exact_resiliency_score.expect("exact figures");
        let w = weights_of(&one, cell.cell);
        assert!(w.support.is_some());
        let s = &exp.cells[cell.cell].scenario;
        let paths = w.greedy_paths(s).unwrap();
        let replayed = rmures::exact::evaluate(s, &paths, &Default::default()).unwrap();
        assert_eq!(replayed.resiliency_score, exact, "{name}: weights replay");
    }
    let bad = yaml.replace(
        "target: {start: uniform}",
        "target: {start: uniform, count: 2}",
    );
    let e = load_text("inline.yaml", &bad, ".".as_ref(), "inline", &[]).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("algorithm.pd_fac") && text.contains("needs one target"),
        "{text}"
    );
}
