//! Random mutations of valid experiment files (lines deleted, duplicated,
//! swapped, values retyped, random bytes inserted) through the binary: each
//! is either run (a whole results.json) or rejected with an error naming the
//! file, in bounded time; never a panic, a hang or a half-written result.

use proptest::prelude::*;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BASES: [&str; 2] = [
    "name: m\nseed: 2\ngraph: {nodes: [1, 2, 3, 4], edges: [[1, 2], [2, 3], [3, 4]]}\nrobots:\n  count: 2\n  start: [1, 1]\ntarget: {motion: random_walk, start: uniform, count: 1}\nfailure:\n  predeployment: [0.1, 0.2]\n  in_execution: 0.05\n  failed_robots: withdraw\nhorizon: 5\nalgorithm: {fixed_paths: {paths: [[1, 2, 3], [1, 2]]}}\nevaluation: {runs: 40, exact: true}\nsweep:\n  failure.predeployment: [0.0, 0.3]\n",
    "graph: {grid: {width: 3, height: 2}}\nrobots: {count: 2, start: 1}\ntarget:\n  motion: stationary\n  start: uniform\nfailure: {in_execution: {schedule: [2]}}\nhorizon: 4\nalgorithm: random_walk\nevaluation:\n  runs: 30\nsweep:\n  robots.count: [1, 2]\n  capture: [node, node_or_swap]\n",
];

const VALUES: [&str; 12] = [
    "0",
    "-1",
    "3",
    "0.5",
    "x",
    "[1, 2]",
    "{a: 1}",
    "null",
    "true",
    "\"\"",
    "[[1, 2], [2]]",
    "12",
];

#[derive(Debug, Clone)]
enum Edit {
    Delete(usize),
    Duplicate(usize),
    Swap(usize, usize),
    Retype(usize, usize),
    Bytes(usize, Vec<u8>),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        2 => any::<usize>().prop_map(Edit::Delete),
        1 => any::<usize>().prop_map(Edit::Duplicate),
        2 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::Swap(a, b)),
        4 => (any::<usize>(), 0..VALUES.len()).prop_map(|(a, v)| Edit::Retype(a, v)),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..6)).prop_map(|(a, b)| Edit::Bytes(a, b)),
    ]
}

/// Applies the edits to the file's bytes.
fn mutate(base: &str, edits: &[Edit]) -> Vec<u8> {
    let mut lines: Vec<Vec<u8>> = base.lines().map(|l| l.as_bytes().to_vec()).collect();
    for e in edits {
        let n = lines.len().max(1);
        match e {
            Edit::Delete(i) if !lines.is_empty() => {
                lines.remove(i % n);
            }
            Edit::Duplicate(i) if !lines.is_empty() => {
                let l = lines[i % n].clone();
                lines.insert(i % n, l);
            }
            Edit::Swap(a, b) if !lines.is_empty() => lines.swap(a % n, b % n),
            Edit::Retype(i, v) if !lines.is_empty() => {
                let l = &mut lines[i % n];
                let at = l
                    .windows(2)
                    .position(|w| w == b": ")
                    .map(|p| p + 2)
                    .unwrap_or(l.len());
                l.truncate(at);
                l.extend_from_slice(VALUES[*v].as_bytes());
            }
            Edit::Bytes(i, bytes) if !lines.is_empty() => {
                let l = &mut lines[i % n];
                let at = i % (l.len() + 1);
                l.splice(at..at, bytes.iter().copied());
            }
            _ => {}
        }
    }
    let mut out = lines.join(&b'\n');
    out.push(b'\n');
    out
}

fn scratch() -> PathBuf {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let i = N.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let d = std::env::temp_dir().join(format!("rmures-mut-{}-{i}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn a_mutated_file_runs_or_is_rejected_with_its_location(base in 0..BASES.len(), edits in prop::collection::vec(edit(), 1..3)) {
        let bytes = mutate(BASES[base], &edits);
        let d = scratch();
        std::fs::write(d.join("m.yaml"), &bytes).unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_rmures"))
            .args(["run", "m.yaml", "--out", "o", "-q", "--threads", "1"])
            .current_dir(&d)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let t0 = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if t0.elapsed() > Duration::from_secs(30) {
                let _ = child.kill();
                panic!("hung on:\n{}", String::from_utf8_lossy(&bytes));
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let mut err = String::new();
        std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
        let text = String::from_utf8_lossy(&bytes).into_owned();
        prop_assert!(!err.contains("panicked"), "panic on:\n{}\n{}", text, err);
        let results = d.join("o/results.json");
        match status.code() {
            Some(0) => {
                let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&results).unwrap()).unwrap();
                prop_assert!(!json["cells"].as_array().unwrap().is_empty());
            }
            Some(2) => {
                prop_assert!(err.starts_with("error: m.yaml"), "unlocated error on:\n{}\n{}", text, err);
                // a rejected file writes nothing; a run that failed in a cell keeps only its store
                prop_assert!(!results.exists(), "results.json after an error:\n{}", err);
                prop_assert!(!d.join("o").exists() || err.contains(": cell "), "output directory for a rejected file:\n{}\n{}", text, err);
            }
            other => prop_assert!(false, "exit {:?} on:\n{}\n{}", other, text, err),
        }
        let _ = std::fs::remove_dir_all(&d);
    }
}
