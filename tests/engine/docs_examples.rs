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
    for dir in ["experiments", "experiments/authors_protocol"] {
        for entry in std::fs::read_dir(root.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "yaml") {
                config::load(&path, &[]).unwrap_or_else(|e| panic!("{e}"));
                n += 1;
            }
        }
    }
    assert!(n >= 6);
}

/// The lines of a markdown file's ```sh blocks.
fn sh_lines(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    for line in md.lines() {
        let l = line.trim_start();
        if l.starts_with("```") {
            inside = !inside && l == "```sh";
        } else if inside && !l.is_empty() {
            out.push(l.to_string());
        }
    }
    out
}

#[test]
fn the_sweeps_guide_commands_run() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let md = std::fs::read_to_string(root.join("docs/sweeps.md")).unwrap();
    let d = std::env::temp_dir().join(format!("rmures-sweeps-doc-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("sweep_demo.yaml"), &yaml_blocks(&md)[0]).unwrap();
    let lines = sh_lines(&md);
    assert!(lines.len() >= 6, "{lines:?}");
    let mut outputs = Vec::new();
    for line in &lines {
        let words: Vec<&str> = line.split_whitespace().collect();
        let program = match words[0] {
            "rmures" => env!("CARGO_BIN_EXE_rmures"),
            other => other,
        };
        let out = std::process::Command::new(program)
            .args(&words[1..])
            .current_dir(&d)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{line}: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        outputs.push(String::from_utf8(out.stdout).unwrap());
    }
    // what the guide says the second run prints
    assert!(
        outputs[1].contains("reused from an earlier run of this directory: 6 of 6 cells"),
        "{}",
        outputs[1]
    );
    assert!(d.join("runs/demo-slurm/slurm/array.sbatch").exists());
}
