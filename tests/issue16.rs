//! Issue 16: the authors' evaluation protocol's two engine features, a
//! training-time target start (`target.training_start`) and test-time
//! exploration (`evaluation.epsilon`), and joint sweep keys (a graph with
//! its own depot and target start).

use rmures::algo::learners::episode::{Actor, EpisodeCollector, Rewards};
use rmures::config::{self, Experiment};
use rmures::graph::NodeId;
use rmures::report::results_json;
use rmures::rng::{stream, Purpose};
use rmures::runner::{self, CellResult, RunOptions};

fn load(yaml: &str, sets: &[&str]) -> Result<Experiment, config::ConfigError> {
    let sets: Vec<config::Override> = sets.iter().map(|s| s.parse().unwrap()).collect();
    config::load_text("issue16.yaml", yaml, ".".as_ref(), "issue16", &sets)
}

fn run(yaml: &str, sets: &[&str], threads: usize) -> (Experiment, Vec<CellResult>, String) {
    let exp = load(yaml, sets).unwrap_or_else(|e| panic!("{e}"));
    let out = runner::run(
        &exp,
        &RunOptions {
            threads: Some(threads),
            ..Default::default()
        },
        &(),
    )
    .unwrap();
    let json = results_json(&exp, &out);
    (exp, out.cells, json)
}

fn err(yaml: &str, sets: &[&str]) -> String {
    match load(yaml, sets) {
        Ok(_) => panic!("accepted:\n{yaml}\n{sets:?}"),
        Err(e) => e.to_string(),
    }
}

/// A line 1 - 2 - ... - 7, one robot in the middle, a target that never moves.
const LINE: &str = "
graph: {line: {length: 7}}
robots: {count: 1, start: 4}
target: {motion: stationary, start: {node: 7}}
horizon: 6
algorithm: {fixed_paths: {paths: [[4, 5, 6, 7]]}}
evaluation: {runs: 200}
";

/// Always walks towards the higher labels (index + 1), staying at the end.
struct Rightwards(usize);
impl Actor for Rightwards {
    fn act(&mut self, _i: usize, from: NodeId, _rng: &mut rand_chacha::ChaCha8Rng) -> NodeId {
        (from + 1).min(self.0 - 1)
    }
}

const REWARDS: Rewards = Rewards {
    step: -1.0,
    capture: 100.0,
};

/// The training episodes' target starts where `training_start` says; the
/// evaluation (exact and Monte Carlo) still starts it at `start`.
#[test]
fn training_episodes_see_the_training_start_and_evaluation_the_evaluation_start() {
    let rewards_of = |sets: &[&str]| {
        let exp = load(LINE, sets).unwrap();
        let s = &exp.cells[0].scenario;
        let mut c = EpisodeCollector::new(s, &s.failure);
        let mut rng = stream(1, 2, Purpose::Training, 0);
        c.collect(s, REWARDS, &mut rng, &mut Rightwards(7));
        (c.traj.rewards.clone(), c.traj.terminal.clone())
    };
    // evaluation start only: the target is at 7, caught on arrival at t = 3
    assert_eq!(
        rewards_of(&[]),
        (vec![-1.0, -1.0, 100.0], vec![false, false, true])
    );
    // training start 5: caught at t = 1 in training
    let (r, term) = rewards_of(&["target.training_start={node: 5}"]);
    assert_eq!((r, term), (vec![100.0], vec![true]));
    // training start 1 (behind the walker): never caught, to t_max
    let (r, term) = rewards_of(&["target.training_start={node: 1}"]);
    assert_eq!(r, vec![-1.0; 6]);
    assert_eq!(term.last(), Some(&true));

    // evaluation ignores the training start: the path to 7 catches at t = 3
    for sets in [&[][..], &["target.training_start={node: 1}"][..]] {
        let (_, cells, _) = run(LINE, sets, 1);
        assert_eq!(cells[0].exact_mean_capture_time, Some(3.0), "{sets:?}");
        assert_eq!(cells[0].mean_capture_time, 3.0, "{sets:?}");
    }
}

/// A learner trained on a target at one end walks to that end, whatever the
/// evaluation start: trained at 1 it never meets the evaluation's target at 7.
#[test]
fn a_learner_learns_the_training_start_and_is_scored_on_the_evaluation_start() {
    let v2dn = "algorithm={v2dn: {epochs: 1500, epsilon: 0.3, hidden: 16}}";
    let (_, same, _) = run(LINE, &[v2dn], 1);
    let (_, far, _) = run(LINE, &[v2dn, "target.training_start={node: 1}"], 1);
    let path = |c: &CellResult| c.extras["greedy_paths"][0].clone();
    assert_eq!(
        same[0].exact_capture_probability,
        Some(1.0),
        "{}",
        path(&same[0])
    );
    assert_eq!(same[0].exact_mean_capture_time, Some(3.0));
    assert_eq!(
        far[0].exact_capture_probability,
        Some(0.0),
        "{}",
        path(&far[0])
    );
    assert_eq!(far[0].extras["greedy_paths"][0][3], serde_json::json!(1));
    assert_eq!(far[0].resiliency_score, 1.0);
}

/// A small experiment with every kind of test policy: a greedy learner
/// (fixed paths, stepped as a controller), a sampled policy learner and a
/// closed-loop planner.
const SMALL: &str = "
name: eps
seed: 3
graph: {grid: {width: 3, height: 3}}
robots: {count: 2}
failure: {predeployment: 0.1, in_execution: 0.02}
horizon: 12
algorithm: {v2dn: {epochs: 300, hidden: 8}}
evaluation: {runs: 3000}
sweep:
  algorithm: [{v2dn: {epochs: 300, hidden: 8}}, {ce_pg: {epochs: 300, hidden: 8}}, fhpe]
";

#[test]
fn epsilon_zero_is_no_exploration_byte_for_byte() {
    let (_, _, plain) = run(SMALL, &[], 2);
    let (_, _, zero) = run(SMALL, &["evaluation.epsilon=0"], 2);
    let (_, _, zero_int) = run(SMALL, &["evaluation.epsilon=0.0"], 1);
    assert_eq!(plain, zero);
    assert_eq!(plain, zero_int);
    assert!(!plain.contains("test_epsilon"));
}

#[test]
fn epsilon_is_deterministic_across_threads_and_changes_the_figures() {
    let (_, greedy, _) = run(SMALL, &[], 2);
    let (_, cells, one) = run(SMALL, &["evaluation.epsilon=0.3"], 1);
    let (_, _, three) = run(SMALL, &["evaluation.epsilon=0.3"], 3);
    assert_eq!(one, three, "1 vs 3 threads differ");
    let (_, _, again) = run(SMALL, &["evaluation.epsilon=0.3"], 2);
    assert_eq!(one, again, "rerun differs");
    for (g, e) in greedy.iter().zip(&cells) {
        assert_eq!(e.test_epsilon, Some(0.3));
        assert_eq!(e.exact_resiliency_score, None, "{}", e.algorithm);
        assert!(e.exact_skipped.as_deref().unwrap().contains("epsilon"));
        // the same trained policy: its greedy exact figure is the epsilon = 0 run's
        assert_eq!(
            e.extras
                .get("greedy_exact_resiliency_score")
                .and_then(|v| v.as_f64()),
            g.exact_resiliency_score,
            "{}",
            e.algorithm
        );
        assert_ne!(e.mean_capture_time, g.mean_capture_time, "{}", e.algorithm);
    }
    // the greedy learner explores off its paths: a different RS, beyond the
    // Monte Carlo interval (here better: the short-trained greedy policy parks)
    let v = &cells[0];
    let rs = v.resiliency_score;
    let half = v.ci95_half_width.unwrap() / v.t_max as f64;
    let g = greedy[0].exact_resiliency_score.unwrap();
    assert!(
        (rs - g).abs() > half,
        "epsilon 0.3: {rs} +- {half} vs greedy {g}"
    );
}

#[test]
fn epsilon_and_training_start_problems_are_located() {
    let e = err(SMALL, &["evaluation.epsilon=1.5"]);
    assert!(e.contains("probability must be in [0, 1], got 1.5"), "{e}");
    let e = err(
        SMALL,
        &[
            "evaluation.epsilon=0.1",
            "sweep.algorithm=[resilient_planner]",
        ],
    );
    assert!(e.contains("evaluation.epsilon"), "{e}");
    assert!(e.contains("plays fixed paths"), "{e}");
    let e = err(SMALL, &["evaluation.epsilon=0.1", "evaluation.exact=true"]);
    assert!(e.contains("evaluation.exact is true"), "{e}");
    let e = err(LINE, &["target.training_start={node: 9}"]);
    assert!(e.contains("target.training_start.node"), "{e}");
    assert!(e.contains("node 9 is not in graph"), "{e}");
    let e = err(LINE, &["target.training_start={weights: {1: 0.5, 2: 0.4}}"]);
    assert!(e.contains("target.training_start.weights"), "{e}");
    assert!(e.contains("not 1"), "{e}");
}

const JOINT: &str = "
graph: museum
robots: {count: 3}
target: {motion: random_walk}
capture: node_or_swap
algorithm: random_walk
evaluation: {runs: 100}
sweep:
  graph+robots.start+target.start:
    - [museum, 10, {node: 66}]
    - [office, 44, {node: 54}]
  failure.predeployment: [0.1, 0.3]
";

#[test]
fn a_joint_sweep_key_sets_its_fields_together() {
    let exp = load(JOINT, &[]).unwrap();
    assert_eq!(exp.cells.len(), 4);
    let c = &exp.cells[2];
    assert_eq!(
        c.label(),
        "graph=\"office\",robots.start=44,target.start={\"node\":54},failure.predeployment=0.1"
    );
    let s = &c.scenario;
    assert_eq!(s.graph.name(), "office");
    let start = s.graph.label(s.starts[0]).to_string();
    assert_eq!(start, "44");
    let e0 = s.target.start.iter().position(|&p| p == 1.0).unwrap();
    assert_eq!(s.graph.label(e0).to_string(), "54");
    // the same cell written with the keys swept one by one has the same random key
    let single = "
graph: office
robots: {count: 3, start: 44}
target: {motion: random_walk, start: {node: 54}}
capture: node_or_swap
algorithm: random_walk
evaluation: {runs: 100}
sweep:
  graph: [office]
  robots.start: [44]
  target.start: [{node: 54}]
  failure.predeployment: [0.1]
";
    assert_eq!(load(single, &[]).unwrap().cells[0].key, c.key);
    // a value that is not one entry per key is refused at its line
    let bad = JOINT.replace("[office, 44, {node: 54}]", "[office, 44]");
    let e = err(&bad, &[]);
    assert!(e.contains("must be a list of 3 values"), "{e}");
    assert!(e.contains("issue16.yaml:9"), "{e}");
}

/// `rmures eval` of a learner's weights under exploration scores the same
/// policy as the run that trained it: the same Monte Carlo figure, and the
/// greedy exact figure beside it.
#[test]
fn evaluating_weights_with_epsilon_matches_the_training_run() {
    let one = "
seed: 4
graph: {grid: {width: 3, height: 3}}
robots: {count: 2}
failure: {predeployment: 0.2}
horizon: 10
algorithm: {v2dn: {epochs: 200, hidden: 8}}
evaluation: {runs: 2000, epsilon: 0.2}
";
    let exp = load(one, &[]).unwrap();
    let out = runner::run(&exp, &RunOptions::default(), &()).unwrap();
    let (_, w) = out
        .artifacts
        .iter()
        .find(|(_, a)| a.file_name == "weights.json")
        .unwrap();
    let weights =
        rmures::algo::LearnerWeights::from_json(std::str::from_utf8(&w.contents).unwrap()).unwrap();
    let ev = runner::eval_weights(&exp, &weights, &RunOptions::default(), &()).unwrap();
    let (a, b) = (&out.cells[0], &ev.cells[0]);
    assert_eq!(a.mean_capture_time, b.mean_capture_time);
    assert_eq!(b.test_epsilon, Some(0.2));
    assert_eq!(
        a.extras["greedy_exact_resiliency_score"],
        b.extras["greedy_exact_resiliency_score"]
    );
}
