//! Hostile input stays cheap: any file up to 1 MB of deep nesting is
//! refused at once, with the line and column where the limit was passed
//! (the YAML parser's cost grows with the square of the depth).

use std::time::{Duration, Instant};

const HEAD: &str = "graph: museum\nrobots: {count: 2}\nalgorithm: random_walk\n";

fn refused_quickly(what: &str, text: &str) -> String {
    let t0 = Instant::now();
    let e = rmures::config::load_text("deep.yaml", text, ".".as_ref(), "deep", &[])
        .err()
        .unwrap_or_else(|| panic!("{what}: accepted"))
        .to_string();
    let took = t0.elapsed();
    // a guard against the quadratic and all-pairs blow-ups (30 s and more
    // before), not a timing: the suite runs in parallel on 2 busy cores, so
    // the figure itself (milliseconds idle) is not asserted
    assert!(took < Duration::from_secs(5), "{what}: {took:?}");
    e
}

#[test]
fn a_megabyte_of_nesting_is_refused_in_milliseconds_with_its_location() {
    const MB: usize = 1 << 20;
    let brackets = format!("{HEAD}x: {}", "[".repeat(MB - 100));
    let e = refused_quickly("brackets", &brackets);
    assert!(
        e.starts_with("deep.yaml:4:67: nested 65 levels deep here") && e.contains("at most 64"),
        "{e}"
    );
    let maps = format!("{HEAD}x: {}1{}", "{a: ".repeat(MB / 8), "}".repeat(MB / 8));
    assert!(refused_quickly("flow maps", &maps).starts_with("deep.yaml:4:"));
    let mut block = format!("{HEAD}x:\n");
    let mut i = 1;
    while block.len() < MB - 2000 {
        block.push_str(&format!("{}a:\n", " ".repeat(i)));
        i += 1;
    }
    assert!(refused_quickly("indentation", &block).contains("nested 65 levels"));
    let dashes = format!("{HEAD}x:\n{}1\n", "- ".repeat(MB / 2 - 100));
    assert!(refused_quickly("dashes", &dashes).contains("nested 65 levels"));
    // the issue's case: 200 KB of brackets took over 30 s before the cap
    let issue = format!("{HEAD}x: {}{}", "[".repeat(100_000), "]".repeat(100_000));
    refused_quickly("200 KB", &issue);
}

#[test]
fn ordinary_nesting_and_deep_set_values() {
    // a few levels more than any shipped experiment uses load fine
    let ok = format!("{HEAD}sweep:\n  target.motion: [{{matrix: {{1: {{1: 1}}}}}}]\n");
    let e = rmures::config::load_text("ok.yaml", &ok, ".".as_ref(), "ok", &[]);
    assert!(!e.is_err_and(|e| e.to_string().contains("nested")));
    let deep: Result<rmures::config::Override, String> =
        format!("robots.start={}", "[".repeat(5000)).parse();
    let e = deep.unwrap_err();
    assert!(
        e.starts_with("`robots.start=...`: at column 64 the value is nested 65 levels"),
        "{e}"
    );
}

/// A megabyte of inline graph (thousands of nodes, tens of thousands of
/// edges) is refused at once with what is too large, instead of building an
/// all-pairs distance table for seconds; a large sparse grid still loads.
#[test]
fn a_megabyte_of_graph_is_refused_quickly() {
    let n = 4096;
    let mut edges: Vec<String> = (1..n).map(|v| format!("[{},{v}]", v / 2)).collect();
    // chords from a fixed LCG, unique and never tree edges
    let mut seen = std::collections::HashSet::new();
    let mut x: u64 = 12345;
    while seen.len() < 80_000 {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let (a, b) = ((x >> 33) as usize % n, (x >> 13) as usize % n);
        let (a, b) = (a.min(b), a.max(b));
        if b > a + 1 && b / 2 != a && seen.insert((a, b)) {
            edges.push(format!("[{a},{b}]"));
        }
    }
    let nodes: Vec<String> = (0..n).map(|v| v.to_string()).collect();
    let text = format!(
        "graph:\n  nodes: [{}]\n  edges: [{}]\nrobots: {{count: 1, start: 0}}\nalgorithm: random_walk\n",
        nodes.join(","),
        edges.join(",")
    );
    assert!(text.len() > 500_000, "{} bytes", text.len());
    let msg = refused_quickly("a big inline graph", &text);
    assert!(
        msg.contains("too large") && msg.contains("all-pairs"),
        "{msg}"
    );
    let grid =
        "graph: {grid: {width: 60, height: 60}}\nrobots: {count: 1}\nalgorithm: random_walk\n";
    rmures::config::load_text("grid.yaml", grid, ".".as_ref(), "grid", &[]).unwrap();
}
