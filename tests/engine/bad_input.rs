//! Every malformed experiment gets one clear message naming the file, the
//! line (and column where the parser knows it) and what was expected.

use rmures::config;

const GOOD: &str = "graph: {nodes: [1, 2, 3], edges: [[1, 2], [2, 3]]}
robots: {count: 2, start: [1, 1]}
target: {motion: random_walk, start: {weights: {2: 0.5, 3: 0.5}}, count: 1}
failure: {predeployment: [0.1, 0.2], in_execution: [0.05, 0.0], failed_robots: withdraw}
algorithm: {fixed_paths: {paths: [[1, 2, 3], [1, 1, 2]]}}
evaluation: {runs: 20000, exact: true}
";

fn err(yaml: &str) -> config::ConfigError {
    match config::load_text("bad.yaml", yaml, ".".as_ref(), "bad", &[]) {
        Ok(_) => panic!("accepted:\n{yaml}"),
        Err(e) => e,
    }
}

/// `(what, yaml, expected text, expected line)`
fn cases() -> Vec<(&'static str, String, &'static str, Option<usize>)> {
    let r = |from: &str, to: &str| {
        assert!(GOOD.contains(from), "{from}");
        GOOD.replacen(from, to, 1)
    };
    vec![
        (
            "misspelled nested field",
            r("failed_robots", "failed_robot"),
            "unknown field `failed_robot`, expected one of",
            Some(4),
        ),
        (
            "misspelled top field",
            format!("{GOOD}seeed: 3\n"),
            "unknown field `seeed`",
            Some(7),
        ),
        (
            "misspelled deep field",
            r("fixed_paths: {paths", "fixed_paths: {path"),
            "unknown field `path`, expected `paths`",
            Some(5),
        ),
        (
            "wrong type",
            r("count: 2,", "count: two,"),
            "invalid type: string \"two\"",
            Some(2),
        ),
        (
            "probability above 1",
            r("[0.1, 0.2]", "[0.1, 1.2]"),
            "probability must be in [0, 1], got 1.2",
            Some(4),
        ),
        (
            "negative probability",
            r("[0.05, 0.0]", "[-0.05, 0.0]"),
            "probability must be in [0, 1]",
            Some(4),
        ),
        (
            "NaN probability",
            r("[0.05, 0.0]", "[.nan, 0.0]"),
            "got NaN",
            Some(4),
        ),
        (
            "per-robot list too long",
            r("[0.1, 0.2]", "[0.1, 0.2, 0.3]"),
            "has 3 probabilities but robots.count is 2",
            Some(4),
        ),
        (
            "start list too short",
            r("start: [1, 1]", "start: [1]"),
            "has 1 labels but robots.count is 2",
            Some(2),
        ),
        (
            "start label not in graph",
            r("start: [1, 1]", "start: [1, 9]"),
            "node 9 is not in graph",
            Some(2),
        ),
        (
            "self-loop",
            r("[2, 3]]}", "[2, 3], [3, 3]]}"),
            "self-loop",
            Some(1),
        ),
        (
            "duplicate edge",
            r("[2, 3]]}", "[2, 3], [3, 2]]}"),
            "appears twice",
            Some(1),
        ),
        (
            "disconnected graph",
            r("nodes: [1, 2, 3]", "nodes: [1, 2, 3, 4]"),
            "disconnected",
            Some(1),
        ),
        (
            "edge to an unknown node",
            r("[2, 3]]}", "[2, 5]]}"),
            "names node 5, which is not in `nodes`",
            Some(1),
        ),
        (
            "weights not summing to 1",
            r("3: 0.5}", "3: 0.4}"),
            "weights sum to 0.9",
            Some(3),
        ),
        (
            "empty weights",
            r("{weights: {2: 0.5, 3: 0.5}}", "{weights: {}}"),
            "the map is empty",
            Some(3),
        ),
        (
            "duplicate weight key",
            r("{2: 0.5, 3: 0.5}", "{2: 0.5, 2: 0.5}"),
            "listed twice",
            Some(3),
        ),
        (
            "weight for unknown node",
            r("{2: 0.5, 3: 0.5}", "{2: 0.5, 7: 0.5}"),
            "node 7 is not in graph",
            Some(3),
        ),
        (
            "empty uniform_over",
            r("{weights: {2: 0.5, 3: 0.5}}", "{uniform_over: []}"),
            "at least one node",
            Some(3),
        ),
        (
            "off-edge matrix entry",
            r(
                "motion: random_walk",
                "motion: {matrix: {1: {3: 1.0}, 2: {2: 1.0}, 3: {3: 1}}}",
            ),
            "not 1 or one of its neighbours",
            Some(3),
        ),
        (
            "non-stochastic matrix row",
            r(
                "motion: random_walk",
                "motion: {matrix: {1: {2: 0.5}, 2: {2: 1.0}, 3: {3: 1}}}",
            ),
            "row 1 sums to 0.5",
            Some(3),
        ),
        (
            "negative matrix entry",
            r(
                "motion: random_walk",
                "motion: {matrix: {1: {1: 1.5, 2: -0.5}, 2: {2: 1.0}, 3: {3: 1}}}",
            ),
            "non-negative",
            Some(3),
        ),
        (
            "matrix missing a row",
            r(
                "motion: random_walk",
                "motion: {matrix: {1: {1: 1}, 2: {2: 1.0}}}",
            ),
            "no row for node(s) 3",
            Some(3),
        ),
        (
            "path that jumps",
            r("[[1, 2, 3], [1, 1, 2]]", "[[1, 3], [1, 1, 2]]"),
            "jumps from 1 to 3",
            Some(5),
        ),
        (
            "path not at the start node",
            r("[1, 1, 2]]", "[2, 1, 2]]"),
            "begins at 2 but the robot starts at 1",
            Some(5),
        ),
        (
            "wrong number of paths",
            r(", [1, 1, 2]]", "]"),
            "has 1 paths but robots.count is 2",
            Some(5),
        ),
        (
            "path longer than the horizon",
            format!("{GOOD}horizon: 1\n"),
            "at most t_max + 1 nodes",
            Some(5),
        ),
        (
            "zero robots",
            r("count: 2,", "count: 0,"),
            "must be in 1..=64, got 0",
            Some(2),
        ),
        (
            "absurd robot count",
            r("count: 2,", "count: 1000,"),
            "must be in 1..=64",
            Some(2),
        ),
        (
            "zero targets",
            r("count: 1}", "count: 0}"),
            "target.count must be in",
            Some(3),
        ),
        (
            "zero runs",
            r("runs: 20000", "runs: 0"),
            "evaluation.runs must be in",
            Some(6),
        ),
        (
            "absurd runs",
            r("runs: 20000", "runs: 99999999999"),
            "evaluation.runs must be in",
            Some(6),
        ),
        (
            "unknown graph name",
            r(
                "graph: {nodes: [1, 2, 3], edges: [[1, 2], [2, 3]]}",
                "graph: musem",
            ),
            "unknown graph `musem`",
            Some(1),
        ),
        (
            "missing graph file",
            r(
                "graph: {nodes: [1, 2, 3], edges: [[1, 2], [2, 3]]}",
                "graph: no/such.yaml",
            ),
            "no such file",
            None,
        ),
        (
            "unknown algorithm",
            r("fixed_paths:", "fixed_path:"),
            "unknown variant `fixed_path`, expected one of `fixed_paths`, `random_walk`",
            Some(5),
        ),
        (
            "unknown MILP formulation",
            r(
                "{fixed_paths: {paths: [[1, 2, 3], [1, 1, 2]]}}",
                "{milp: {formulation: flow}}",
            ),
            "unknown variant `flow`, expected `robots` or `team_flow`",
            Some(5),
        ),
        (
            "unknown motion",
            r("random_walk,", "random_wlk,"),
            "unknown variant `random_wlk`",
            Some(3),
        ),
        (
            "unknown capture rule",
            format!("{GOOD}capture: nodes\n"),
            "unknown variant `nodes`, expected `node` or `node_or_swap`",
            Some(7),
        ),
        (
            "unknown failed-robot mode",
            r("withdraw", "vanish"),
            "unknown variant `vanish`",
            Some(4),
        ),
        (
            "bad horizon",
            format!("{GOOD}horizon: 2m\n"),
            "multiple of n such as `2n`",
            Some(7),
        ),
        (
            "zero horizon",
            format!("{GOOD}horizon: 0\n"),
            "horizon must be in",
            Some(7),
        ),
        (
            "schedule out of order",
            r(
                "in_execution: [0.05, 0.0]",
                "in_execution: {schedule: [4, 2]}",
            ),
            "strictly increasing",
            Some(4),
        ),
        (
            "schedule beyond t_max",
            r(
                "in_execution: [0.05, 0.0]",
                "in_execution: {schedule: [2, 99]}",
            ),
            "step 99 is beyond t_max = 6",
            Some(4),
        ),
        (
            "type error from a missing comma",
            r("count: 2, start", "count: 2 start"),
            "invalid type: string \"2 start\"",
            Some(2),
        ),
        (
            "YAML syntax error",
            r("start: [1, 1]}", "start: [1, 1]"),
            "did not find expected ',' or '}'",
            Some(3),
        ),
        (
            "tab indentation",
            "graph: museum\nrobots:\n  count: 2\n\tstart: 1\nalgorithm: random_walk\n".to_string(),
            "tab character",
            Some(4),
        ),
        (
            "duplicate key",
            format!("{GOOD}seed: 1\nseed: 2\n"),
            "duplicate",
            Some(1),
        ),
        ("empty file", String::new(), "the file is empty", None),
        (
            "comments only",
            "# nothing\n".to_string(),
            "the file is empty",
            None,
        ),
        (
            "a list at the top",
            "- 1\n- 2\n".to_string(),
            "expected a map of experiment fields",
            Some(1),
        ),
        (
            "missing algorithm",
            GOOD.lines()
                .filter(|l| !l.starts_with("algorithm"))
                .map(|l| format!("{l}\n"))
                .collect(),
            "missing field `algorithm`",
            Some(1),
        ),
        (
            "sweep of an unknown key",
            format!("{GOOD}sweep: {{robots.cont: [1, 2]}}\n"),
            "sweep `robots.cont`: unknown field `cont`",
            Some(7),
        ),
        (
            "sweep with a bad value",
            format!("{GOOD}sweep: {{failure.predeployment: [0.1, 7]}}\n"),
            "probability must be in [0, 1], got 7",
            Some(7),
        ),
        (
            "sweep with an empty list",
            format!("{GOOD}sweep: {{seed: []}}\n"),
            "empty list",
            Some(7),
        ),
        (
            "sweep with a scalar",
            format!("{GOOD}sweep: {{seed: 3}}\n"),
            "must be a list of values",
            Some(7),
        ),
        (
            "exact figures of a stochastic policy",
            r(
                "algorithm: {fixed_paths: {paths: [[1, 2, 3], [1, 1, 2]]}}",
                "algorithm: random_walk",
            ),
            "evaluation.exact: is true, but random_walk's policy is stochastic",
            Some(6),
        ),
        (
            "start excluding everything",
            r(
                "start: {weights: {2: 0.5, 3: 0.5}}",
                "start: uniform_excluding_depot_neighbourhood",
            )
            .replace("start: [1, 1]", "start: [2, 2]")
            .replace("[[1, 2, 3], [1, 1, 2]]", "[[2], [2]]"),
            "leaves no node",
            Some(3),
        ),
    ]
}

#[test]
fn every_bad_file_gets_a_located_message() {
    let mut failures = Vec::new();
    for (what, yaml, expect, line) in cases() {
        let e = err(&yaml);
        let text = e.to_string();
        let p = &e.problems[0];
        if !text.contains(expect)
            || (line.is_some() && p.line != line)
            || !text.starts_with("bad.yaml") && p.file == "bad.yaml"
        {
            failures.push(format!(
                "{what}: expected `{expect}` at line {line:?}, got line {:?}:\n  {text}",
                p.line
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn all_problems_are_reported_at_once() {
    let yaml = GOOD
        .replace("start: [1, 1]", "start: [1, 9]")
        .replace("3: 0.5}", "3: 0.4}");
    let e = err(&yaml);
    assert_eq!(e.problems.len(), 2, "{e}");
}

/// Issue 10: an algorithm's parameter problems carry their key path and
/// line, all of them, in the same error as the scenario's own problems.
#[test]
fn parameter_problems_have_key_paths_and_come_with_the_others() {
    let yaml = GOOD.replace("start: [1, 1]", "start: [1, 9]").replace(
        "algorithm: {fixed_paths: {paths: [[1, 2, 3], [1, 1, 2]]}}",
        "algorithm:\n  v2dn:\n    learning_rate: -1\n    epsilon: 2\n    hidden: 0",
    );
    let e = err(&yaml);
    let text = e.to_string();
    for want in [
        "algorithm.v2dn.learning_rate: must be > 0, got -1",
        "algorithm.v2dn.epsilon: must be in [0, 1], got 2",
        "algorithm.v2dn.hidden: must be at least 1, got 0",
        "robots.start[1]",
    ] {
        assert!(text.contains(want), "missing `{want}` in:\n{text}");
    }
    assert_eq!(e.problems.len(), 4, "{text}");
    let lr = e
        .problems
        .iter()
        .find(|p| p.message.contains("learning_rate"))
        .unwrap();
    assert_eq!(lr.line, Some(7), "{text}");
    // a scenario-dependent check (team size) names the algorithm
    // (resilient_planner switches to sampled failure histories beyond 8
    // robots since issue 14; adaptive_planner still refuses)
    let big = GOOD
        .replace("count: 2, start: [1, 1]", "count: 9, start: 1")
        .replace(
            "algorithm: {fixed_paths: {paths: [[1, 2, 3], [1, 1, 2]]}}",
            "algorithm: adaptive_planner",
        )
        .replace(
            "predeployment: [0.1, 0.2], in_execution: [0.05, 0.0]",
            "predeployment: 0.1",
        );
    let text = err(&big).to_string();
    assert!(
        text.contains(
            "algorithm.adaptive_planner: re-plans with the exact planner (2^N alive sets)"
        ),
        "{text}"
    );
}

#[test]
fn files_that_are_not_experiments_are_refused_cleanly() {
    let dir = std::env::temp_dir().join(format!("rmures-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bin = dir.join("binary.yaml");
    std::fs::write(&bin, [0u8, 159, 146, 150]).unwrap();
    let e = config::load(&bin, &[]).unwrap_err().to_string();
    assert!(e.contains("not a text file"), "{e}");
    let e = config::load(&dir, &[]).unwrap_err().to_string();
    assert!(e.contains("is a directory"), "{e}");
    let e = config::load(&dir.join("missing.yaml"), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.yaml: no such file"), "{e}");
    let latin1 = dir.join("latin1.yaml");
    std::fs::write(&latin1, b"name: caf\xe9\n").unwrap();
    let e = config::load(&latin1, &[]).unwrap_err().to_string();
    assert!(e.contains("not UTF-8"), "{e}");
    // a graph file with its own mistake is reported in that file, with its line
    std::fs::write(
        dir.join("g.yaml"),
        "nodes: [1, 2]\nedges: [[1, 2]]\ndepto: 1\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("exp.yaml"),
        "graph: g.yaml\nrobots: {count: 1, start: 1}\nalgorithm: random_walk\n",
    )
    .unwrap();
    let e = config::load(&dir.join("exp.yaml"), &[]).unwrap_err();
    assert!(
        e.problems[0].file.ends_with("g.yaml") && e.problems[0].line == Some(3),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
