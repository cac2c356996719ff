//! `rmures slurm` without a cluster: the scripts it writes (only standard
//! sbatch options, the extra lines passed through) and what it asks of
//! sbatch, through a stand-in `sbatch` on PATH that records its arguments.
//! tests/slurm.rs runs the same on a real SLURM.

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rmures-sbatch-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("bin")).unwrap();
    d
}

/// A stand-in sbatch: appends its arguments to `calls`, prints the next job id.
fn fake_sbatch(d: &Path) {
    let script = format!(
        "#!/bin/sh\necho \"$*\" >> {0}/calls\nn=$(wc -l < {0}/calls)\necho \"$((100 + n));cluster\"\n",
        d.display()
    );
    let p = d.join("bin/sbatch");
    std::fs::write(&p, script).unwrap();
    Command::new("chmod").arg("+x").arg(&p).status().unwrap();
}

fn rmures(d: &Path, args: &[&str]) -> std::process::Output {
    let path = format!(
        "{}:{}",
        d.join("bin").display(),
        std::env::var("PATH").unwrap_or_default()
    );
    Command::new(env!("CARGO_BIN_EXE_rmures"))
        .args(args)
        .env("PATH", path)
        .current_dir(d)
        .output()
        .unwrap()
}

/// `rmures ARGS`, which must succeed; its standard output.
fn ok(d: &Path, args: &[&str]) -> String {
    let out = rmures(d, args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

const EXP: &str = "name: arr\ngraph: {nodes: [1, 2, 3], edges: [[1, 2], [2, 3]]}\nrobots: {count: 1, start: 1}\nalgorithm: {fixed_paths: {paths: [[1, 2, 3]]}}\nevaluation: {runs: 100}\nsweep:\n  seed: [1, 2, 3, 4, 5]\n";

#[test]
fn scripts_hold_the_options_and_resubmission_asks_only_for_unfinished_shards() {
    let d = scratch("opts");
    fake_sbatch(&d);
    std::fs::write(d.join("arr.yaml"), EXP).unwrap();
    let args = [
        "slurm",
        "arr.yaml",
        "--out",
        "out",
        "--tasks",
        "3",
        "--partition",
        "short",
        "--time",
        "01:30:00",
        "--cpus",
        "2",
        "--sbatch=--mem=2G",
        "--sbatch",
        "#SBATCH --qos=low",
    ];
    let text = ok(&d, &args);
    assert!(
        text.contains("submit with: rmures slurm arr.yaml") && text.contains("--submit"),
        "{text}"
    );
    assert!(!d.join("calls").exists(), "submitted without --submit");
    let array = std::fs::read_to_string(d.join("out/slurm/array.sbatch")).unwrap();
    let merge = std::fs::read_to_string(d.join("out/slurm/merge.sbatch")).unwrap();
    for line in [
        "#SBATCH --array=0-2",
        "#SBATCH --cpus-per-task=2",
        "#SBATCH --partition=short",
        "#SBATCH --time=01:30:00",
        "#SBATCH --mem=2G",
        "#SBATCH --qos=low",
        "--shard \"$SLURM_ARRAY_TASK_ID/3\"",
        "--threads 2",
    ] {
        assert!(array.contains(line), "{line} missing in\n{array}");
    }
    assert!(
        merge.contains("#SBATCH --kill-on-invalid-dep=yes") && merge.contains(" merge "),
        "{merge}"
    );
    assert!(
        merge.contains("#SBATCH --partition=short") && !merge.contains("--array"),
        "{merge}"
    );
    // every #SBATCH line comes before the first command
    for script in [&array, &merge] {
        let first_cmd = script.lines().position(|l| l == "set -eu").unwrap();
        assert!(script
            .lines()
            .skip(first_cmd)
            .all(|l| !l.starts_with("#SBATCH")));
    }

    let mut submit: Vec<&str> = args.to_vec();
    submit.push("--submit");
    let text = ok(&d, &submit);
    assert!(
        text.contains("submitted job array 101 (tasks 0-2) and merge job 102"),
        "{text}"
    );
    let calls = std::fs::read_to_string(d.join("calls")).unwrap();
    let calls: Vec<&str> = calls.lines().collect();
    assert!(
        calls[0].starts_with("--parsable ") && calls[0].ends_with("out/slurm/array.sbatch"),
        "{calls:?}"
    );
    assert!(
        calls[1].starts_with("--parsable --dependency=afterok:101 "),
        "{calls:?}"
    );

    // shard 1 done (as its task would leave it): resubmitting asks for 0 and 2 only
    let exp = d.join("out/slurm/arr.yaml").display().to_string();
    ok(
        &d,
        &["run", &exp, "--shard", "1/3", "--out", "out/shards/1", "-q"],
    );
    let text = ok(&d, &submit);
    assert!(text.contains("(tasks 0,2)"), "{text}");
    let calls = std::fs::read_to_string(d.join("calls")).unwrap();
    assert!(
        calls
            .lines()
            .nth(2)
            .unwrap()
            .starts_with("--parsable --array=0,2 "),
        "{calls}"
    );

    let bad = rmures(&d, &["slurm", "arr.yaml", "--out", "out", "--tasks", "9"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("only 5 cells"));
    let bad = rmures(
        &d,
        &[
            "slurm", "arr.yaml", "--out", "out", "--tasks", "2", "--time", "soon",
        ],
    );
    assert!(String::from_utf8_lossy(&bad.stderr).contains("expected HH:MM:SS"));
}
