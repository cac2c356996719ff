//! Run directories: every finished cell is kept; an interrupted run resumes
//! to the same bytes as an uninterrupted one; shards merge to those bytes;
//! another experiment's directory, mixed shards and missing cells are
//! refused with errors that name them.

use super::common::load;
use rmures::cancel::Interrupted;
use rmures::config::{Cell, Experiment};
use rmures::report;
use rmures::resume::{DirOptions, DirRun, Finished};
use rmures::runner::{self, CellResult, RunObserver, RunOptions};
use rmures::shard::Shard;
use rmures::store::Opening;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// 6 cells: per-robot and scheduled failures, two targets (an exact figure
/// that is null), so the stored rows cover every optional field.
const EXP: &str = "name: resume\nseed: 3\ngraph: {nodes: [1, 2, 3, 4], edges: [[1, 2], [2, 3], [3, 4], [4, 1]]}\nrobots: {count: 2, start: [1, 1]}\ntarget: {motion: random_walk, start: uniform, count: 1}\nfailure: {predeployment: [0.1, 0.3], in_execution: 0.05}\nhorizon: 5\nalgorithm: {fixed_paths: {paths: [[1, 2, 3], [1, 4, 3]]}}\nevaluation: {runs: 3000}\nsweep:\n  target.count: [1, 2]\n  failure.in_execution: [0.05, {schedule: [2]}, [0.1, 0.0]]\n";

/// A tiny learner: its cells carry weights and a learning curve.
const LEARNER: &str = "name: learner\nseed: 7\ngraph: {grid: {width: 3, height: 2}}\nrobots: {count: 2, start: 1}\ntarget: {motion: random_walk, start: uniform}\nfailure: {predeployment: 0.2}\nhorizon: 4\nalgorithm: {v2dn: {epochs: 60, hidden: 4}}\nevaluation: {runs: 200}\nsweep:\n  seed: [1, 2, 3]\n";

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rmures-resume-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The files of a plain, uninterrupted run written with `write_run`.
fn plain(exp: &Experiment, dir: &Path) -> Vec<(String, Vec<u8>)> {
    let out = runner::run(exp, &RunOptions::default(), &()).unwrap();
    report::write_run(dir, exp, &out).unwrap();
    files(dir)
}

/// Every top-level file of a run directory but timings.json, by name.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.path().is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "timings.json")
        .map(|n| (n.clone(), std::fs::read(dir.join(&n)).unwrap()))
        .collect();
    v.sort();
    v
}

fn run_dir(
    dir: &Path,
    exp: &Experiment,
    opts: &DirOptions,
    ro: &RunOptions,
) -> anyhow::Result<Finished> {
    DirRun::open(dir, exp, opts)?.run(ro, &())
}

/// Raises the cancel flag once `after` cells are done.
struct StopAfter {
    after: usize,
    done: AtomicUsize,
    opts: RunOptions,
}

impl RunObserver for StopAfter {
    fn cell_finished(&self, _c: &Cell, _r: &CellResult) {
        if self.done.fetch_add(1, Ordering::SeqCst) + 1 == self.after {
            self.opts.cancel.request(rmures::cancel::SIGINT);
        }
    }
}

/// Cut after two cells and resumed: the same bytes as a run never cut. On
/// one thread exactly the two finished cells are kept; on two, cells run
/// at once and the ones in flight when the cut comes finish and are kept too.
#[test]
fn an_interrupted_run_resumes_to_the_same_bytes() {
    for threads in [1, 2] {
        // more cells than can be in flight when the cut comes
        let learners = LEARNER.replace("seed: [1, 2, 3]", "seed: [1, 2, 3, 4, 5]");
        for (name, yaml) in [("fixed", EXP), ("learner", learners.as_str())] {
            let exp = load(yaml);
            let want = plain(&exp, &scratch(&format!("{name}-plain-{threads}")));
            let dir = scratch(&format!("{name}-cut-{threads}"));
            let stop = StopAfter {
                after: 2,
                done: AtomicUsize::new(0),
                opts: RunOptions {
                    threads: Some(threads),
                    ..Default::default()
                },
            };
            let e = DirRun::open(&dir, &exp, &DirOptions::default())
                .unwrap()
                .run(&stop.opts, &stop)
                .unwrap_err();
            assert_eq!(
                e.downcast_ref::<Interrupted>().map(|i| i.signal),
                Some(rmures::cancel::SIGINT),
                "{e:#}"
            );
            assert!(
                !dir.join("results.json").exists(),
                "results of an unfinished run"
            );
            let run = DirRun::open(&dir, &exp, &DirOptions::default()).unwrap();
            assert_eq!(run.opening(), &Opening::Resumed);
            let reused = run.reused();
            if threads == 1 {
                assert_eq!(reused, 2);
            } else {
                assert!((2..=threads + 1).contains(&reused), "{reused} reused");
            }
            let done = run.run(&RunOptions::default(), &()).unwrap();
            assert_eq!(
                (done.reused, done.ran, done.complete()),
                (reused, exp.cells.len() - reused, true)
            );
            assert_eq!(
                files(&dir),
                want,
                "{name}, {threads} threads: resumed run differs from a plain run"
            );
            // the reused rows read back to the same values, so the table marks them
            assert_eq!(
                done.output.timings.iter().filter(|t| t.reused).count(),
                reused
            );
            assert!(report::table(&done.output).contains(&format!(
                "reused from an earlier run of this directory: {reused} of"
            )));
            // once complete, a rerun reuses everything and writes the same bytes
            let again =
                run_dir(&dir, &exp, &DirOptions::default(), &RunOptions::default()).unwrap();
            assert_eq!(again.reused, exp.cells.len());
            assert_eq!(files(&dir), want);
        }
    }
}

#[test]
fn learner_artefacts_are_kept_with_their_cell() {
    let exp = load(LEARNER);
    let dir = scratch("artefacts");
    run_dir(&dir, &exp, &DirOptions::default(), &RunOptions::default()).unwrap();
    let store = dir.join("cells");
    let dirs: Vec<_> = std::fs::read_dir(&store)
        .unwrap()
        .flatten()
        .filter(|e| e.path().is_dir())
        .collect();
    assert_eq!(dirs.len(), 3, "one artefact directory per cell");
    for d in &dirs {
        let mut names: Vec<String> = std::fs::read_dir(d.path())
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["learning_curve.csv", "weights.json"]);
    }
    // a damaged artefact makes its cell run again, and the result is whole
    let weights = dirs[0].path().join("weights.json");
    std::fs::write(&weights, b"{\"half\":").unwrap();
    let done = run_dir(&dir, &exp, &DirOptions::default(), &RunOptions::default()).unwrap();
    assert_eq!((done.reused, done.ran), (2, 1));
    assert!(std::fs::read_to_string(&weights).unwrap().len() > 100);
}

#[test]
fn stored_rows_read_back_to_the_same_json() {
    let exp = load(EXP);
    let out = runner::run(&exp, &RunOptions::default(), &()).unwrap();
    for c in &out.cells {
        let text = serde_json::to_string(c).unwrap();
        let back: CellResult = serde_json::from_str(&text).unwrap();
        assert_eq!(serde_json::to_string(&back).unwrap(), text);
    }
    let two = out.cells.iter().find(|c| c.targets == 2).unwrap();
    assert!(serde_json::to_string(two)
        .unwrap()
        .contains("\"exact_mean_targets_captured\":"));
}

#[test]
fn another_experiment_is_refused_unless_forced() {
    let dir = scratch("other");
    let exp = load(EXP);
    run_dir(&dir, &exp, &DirOptions::default(), &RunOptions::default()).unwrap();
    let other = load(&EXP.replace("runs: 3000", "runs: 2000"));
    let e = DirRun::open(&dir, &other, &DirOptions::default())
        .err()
        .unwrap();
    let msg = format!("{e:#}");
    assert!(
        msg.contains("holds experiment `resume`") && msg.contains("--force"),
        "{msg}"
    );
    let forced = DirRun::open(
        &dir,
        &other,
        &DirOptions {
            force: true,
            shard: None,
        },
    )
    .unwrap();
    assert!(matches!(forced.opening(), Opening::Replaced(_)));
    assert_eq!(forced.reused(), 0);
    forced.run(&RunOptions::default(), &()).unwrap();
    assert_eq!(files(&dir), plain(&other, &scratch("other-plain")));

    // a run directory from before cell stores: the same experiment recomputes, another is refused
    let old = scratch("old-style");
    plain(&exp, &old);
    let run = DirRun::open(&old, &exp, &DirOptions::default()).unwrap();
    assert!(matches!(run.opening(), Opening::Recompute(_)));
    let old2 = scratch("old-style-other");
    plain(&other, &old2);
    let e = DirRun::open(&old2, &exp, &DirOptions::default())
        .err()
        .unwrap();
    assert!(format!("{e:#}").contains("config.yaml differs"), "{e:#}");
}

#[test]
fn shards_merge_to_the_bytes_of_one_run_and_bad_merges_are_refused() {
    let exp = load(EXP);
    let want = plain(&exp, &scratch("shard-plain"));
    let shard_dirs: Vec<PathBuf> = (0..4).map(|i| scratch(&format!("shard{i}"))).collect();
    for (i, d) in shard_dirs.iter().enumerate() {
        let s = Shard { index: i, count: 4 };
        let done = run_dir(
            d,
            &exp,
            &DirOptions {
                force: false,
                shard: Some(s),
            },
            &RunOptions::default(),
        )
        .unwrap();
        let got: Vec<usize> = done.output.cells.iter().map(|c| c.cell).collect();
        let expect: Vec<usize> = (0..exp.cells.len()).filter(|c| c % 4 == i).collect();
        assert_eq!(got, expect);
        assert!(!done.complete() && !d.join("results.json").exists());
    }
    let out = scratch("merged");
    rmures::merge::merge(&shard_dirs, &out, false).unwrap();
    assert_eq!(files(&out), want, "merged shards differ from one run");
    // the merged directory is a complete run directory: a rerun reuses every cell
    let again = run_dir(&out, &exp, &DirOptions::default(), &RunOptions::default()).unwrap();
    assert_eq!(again.reused, exp.cells.len());

    let e = rmures::merge::merge(&shard_dirs[..3], &scratch("merged-missing"), false).unwrap_err();
    let msg = format!("{e:#}");
    assert!(
        msg.contains("1 of the 6 cells")
            && msg.contains("3 (target.count=2,failure.in_execution=0.05)"),
        "{msg}"
    );
    let other = scratch("shard-other");
    let exp2 = load(&EXP.replace("seed: 3", "seed: 4"));
    run_dir(
        &other,
        &exp2,
        &DirOptions::default(),
        &RunOptions::default(),
    )
    .unwrap();
    let mut mixed = shard_dirs.clone();
    mixed.push(other.clone());
    let e = rmures::merge::merge(&mixed, &scratch("merged-mixed"), false).unwrap_err();
    let msg = format!("{e:#}");
    assert!(
        msg.contains("different experiments") && msg.contains(&other.display().to_string()),
        "{msg}"
    );
    let e = rmures::merge::merge(&[scratch("nothing-here")], &scratch("merged-none"), false)
        .unwrap_err();
    assert!(format!("{e:#}").contains("not a run directory"), "{e:#}");
}

#[test]
fn cell_keys_ignore_how_the_graph_and_name_were_written() {
    // what `rmures slurm` does: the resolved config, name written out, run
    // from a file of the same stem elsewhere, is the same experiment with the same cells
    let exp = load(&EXP.replace("name: resume\n", ""));
    let mut snap = exp.clone();
    snap.resolved.name = Some(exp.name.clone());
    let yaml = report::resolved_yaml(&snap);
    let again = rmures::config::load_text(
        "elsewhere/test.yaml",
        &yaml,
        "elsewhere".as_ref(),
        "test",
        &[],
    )
    .unwrap();
    let a = rmures::store::Manifest::of(&exp);
    let b = rmures::store::Manifest::of(&again);
    assert_eq!(a.cells, b.cells);
    assert_eq!(a.fingerprint, b.fingerprint);
    let c = rmures::store::Manifest::of(&load(&EXP.replace("horizon: 5", "horizon: 6")));
    assert!(a.cells.iter().zip(&c.cells).all(|(x, y)| x.key != y.key));
    assert_ne!(a.fingerprint, c.fingerprint);
}
