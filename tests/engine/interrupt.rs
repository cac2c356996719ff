//! The binary under signals and on rerun: SIGINT and SIGTERM stop a run
//! promptly with 130 / 143 and a one-line resume hint, the finished cells
//! stay, and the same command then completes to the bytes of an
//! uninterrupted run, saying how many cells it reused.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn rmures() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rmures"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rmures-int-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// 8 cells of a few tenths of a second each (release build).
const SLOW: &str = "name: slow\ngraph: museum\nrobots: {count: 3}\nfailure: {predeployment: 0.1}\nalgorithm: random_walk\nevaluation: {runs: 100000}\nsweep:\n  seed: [1, 2, 3, 4, 5, 6, 7, 8]\n";

fn records(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("cells"))
        .map(|r| {
            r.flatten()
                .filter(|e| {
                    let n = e.file_name().to_string_lossy().into_owned();
                    n.ends_with(".json") && n != "manifest.json"
                })
                .count()
        })
        .unwrap_or(0)
}

/// Starts a run, sends `signal` once `cells` cells are kept, returns its exit code and stderr.
fn interrupt(d: &Path, signal: &str, cells: usize) -> (Option<i32>, String, Duration) {
    let child = rmures()
        .args(["run", "slow.yaml", "--out", "o", "--threads", "1"])
        .current_dir(d)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while records(&d.join("o")) < cells {
        assert!(t0.elapsed() < Duration::from_secs(120), "no cell finished");
        std::thread::sleep(Duration::from_millis(10));
    }
    let sent = Instant::now();
    let ok = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8(out.stderr).unwrap(),
        sent.elapsed(),
    )
}

#[test]
fn signals_stop_keep_the_finished_cells_and_the_same_command_resumes() {
    let d = scratch("signals");
    std::fs::write(d.join("slow.yaml"), SLOW).unwrap();
    let plain = rmures()
        .args(["run", "slow.yaml", "--out", "plain", "-q"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert!(plain.status.success());

    let (code, err, took) = interrupt(&d, "-INT", 1);
    assert_eq!(code, Some(130), "{err}");
    // prompt: the cell in flight is abandoned after a 0.5 s grace; the bound
    // leaves room for a busy CI machine, far below the run's own length
    assert!(took < Duration::from_secs(8), "took {took:?} to stop");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "one line: {err}");
    assert!(
        lines[0].starts_with("interrupted by SIGINT: the finished cells are kept in o;")
            && lines[0]
                .ends_with("run the same command again: rmures run slow.yaml --out o --threads 1"),
        "{err}"
    );
    let kept = records(&d.join("o"));
    assert!((1..8).contains(&kept), "{kept} cells kept");
    assert!(!d.join("o/results.json").exists());

    let (code, err, _) = interrupt(&d, "-TERM", kept + 1);
    assert_eq!(code, Some(143), "{err}");
    assert!(err.contains("interrupted by SIGTERM"), "{err}");
    // kill -9: no handler runs, and still nothing finished is lost
    let kept = records(&d.join("o"));
    let (code, _, _) = interrupt(&d, "-KILL", kept + 1);
    assert_eq!(code, None, "killed by a signal");
    let kept = records(&d.join("o"));
    assert!(kept < 8, "the sweep finished before kill -9");

    let out = rmures()
        .args(["run", "slow.yaml", "--out", "o", "--threads", "1"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(
        err.contains(&format!("resuming o: {kept} of 8 cells already done")),
        "{err}"
    );
    assert!(
        table.contains(&format!(
            "reused from an earlier run of this directory: {kept} of 8 cells"
        )) && table.contains(&format!("(8 cells: {} run now, {kept} reused)", 8 - kept)),
        "{table}"
    );
    // standard error is not a terminal here: no progress bar was drawn
    assert!(!err.contains('\r') && !err.contains('\u{1b}'), "{err:?}");
    assert_eq!(
        std::fs::read(d.join("o/results.json")).unwrap(),
        std::fs::read(d.join("plain/results.json")).unwrap()
    );
}

#[test]
fn another_experiment_in_the_directory_is_refused_and_force_replaces_it() {
    let d = scratch("force");
    let small = SLOW.replace("runs: 100000", "runs: 300");
    std::fs::write(d.join("slow.yaml"), &small).unwrap();
    let run = |extra: &[&str]| {
        rmures()
            .args(["run", "slow.yaml", "--out", "o", "-q"])
            .args(extra)
            .current_dir(&d)
            .output()
            .unwrap()
    };
    assert!(run(&[]).status.success());
    std::fs::write(d.join("slow.yaml"), small.replace("runs: 300", "runs: 301")).unwrap();
    let out = run(&[]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with("error: o holds experiment `slow` (8 cells, fingerprint ")
            && err.contains("--force"),
        "{err}"
    );
    assert!(run(&["--force"]).status.success());
    let json = std::fs::read_to_string(d.join("o/results.json")).unwrap();
    assert!(json.contains("\"runs\": 301"));
}

#[test]
fn shards_from_the_command_line_merge_to_the_bytes_of_one_run() {
    let d = scratch("shards");
    std::fs::write(
        d.join("slow.yaml"),
        SLOW.replace("runs: 100000", "runs: 500"),
    )
    .unwrap();
    let ok = |args: &[&str]| {
        let out = rmures().args(args).current_dir(&d).output().unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    ok(&["run", "slow.yaml", "--out", "one", "-q"]);
    let text = ok(&["run", "slow.yaml", "--shard", "0/3", "--out", "s0"]);
    assert!(
        text.contains("shard 0/3 done (3 cells: 3 run now, 0 reused)"),
        "{text}"
    );
    ok(&["run", "slow.yaml", "--shard", "1/3", "--out", "s1", "-q"]);
    let out = rmures()
        .args(["merge", "s0", "s1", "--out", "m"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains(
            "2 of the 8 cells of `slow` are in none of the directories: 2 (seed=3), 5 (seed=6)"
        ),
        "{err}"
    );
    assert!(!d.join("m/results.json").exists());
    ok(&["run", "slow.yaml", "--shard", "2/3", "--out", "s2", "-q"]);
    let text = ok(&["merge", "s0", "s1", "s2", "--out", "m"]);
    assert!(text.contains("merged 8 cells from 3 directories"), "{text}");
    assert_eq!(
        std::fs::read(d.join("m/results.json")).unwrap(),
        std::fs::read(d.join("one/results.json")).unwrap()
    );
    let out = rmures()
        .args(["run", "slow.yaml", "--shard", "3/3"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("expected I/K with 0 <= I < K"));
}
