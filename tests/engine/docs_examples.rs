//! Every experiment in docs/ and experiments/ loads, and the docs' examples run.

use rmures::config;
use rmures::runner::{self, RunOptions};
use std::path::Path;

fn yaml_blocks(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur: Option<String> = None;
    for line in md.lines() {
        match (&mut cur, line.trim_start()) {
            (None, l) if l.starts_with("```yaml") => cur = Some(String::new()),
            (Some(_), l) if l.starts_with("```") => out.push(cur.take().unwrap()),
            (Some(b), _) => {
                b.push_str(line);
                b.push('\n');
            }
            _ => {}
        }
    }
    out
}

#[test]
fn the_yaml_reference_examples_run() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let md = std::fs::read_to_string(root.join("docs/yaml.md")).unwrap();
    let blocks: Vec<String> = yaml_blocks(&md)
        .into_iter()
        .filter(|b| b.contains("algorithm:"))
        .collect();
    assert!(
        blocks.len() >= 5,
        "docs/yaml.md has too few runnable examples"
    );
    let few: config::Override = "evaluation.runs=200".parse().unwrap();
    for b in blocks {
        let exp = config::load_text("docs/yaml.md", &b, root, "doc", std::slice::from_ref(&few))
            .unwrap_or_else(|e| panic!("{e}\n{b}"));
        runner::run(&exp, &RunOptions::default(), &()).unwrap_or_else(|e| panic!("{e:#}\n{b}"));
    }
}

#[test]
fn every_shipped_experiment_is_valid() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for entry in std::fs::read_dir(root.join("experiments")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "yaml") {
            config::load(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 1);
}
