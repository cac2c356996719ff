//! `rmures slurm` on a real SLURM: a one-node cluster on localhost
//! (scripts/slurm-env.sh: Debian's slurm-wlm and munge, installed when
//! missing, the daemons started by hand), a 12-cell sweep as a 4-task job
//! array plus the merge job, checked byte for byte against a local run; then
//! one task cancelled mid-way (scancel) and the sweep resubmitted, which
//! completes it without redoing the cells that task had finished.
//!
//! The daemons are stopped by PID and the files removed by a guard, also
//! when the test fails. Set RMURES_SKIP_SLURM=1 to skip it on a machine
//! where SLURM cannot be installed (it needs root and apt-get).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant, SystemTime};

/// 12 cells: seed (3 values) x evaluation.runs (4 values, varying fastest),
/// so cell i has the runs value i mod 4 and shard 2/4 holds the three slow cells.
const EXP: &str = "name: slurm_sweep\ngraph: museum\nrobots: {count: 3}\nfailure: {predeployment: 0.1}\nalgorithm: random_walk\nevaluation: {runs: 1000}\nsweep:\n  seed: [1, 2, 3]\n  evaluation.runs: [1000, 2000, 600000, 3000]\n";

/// The cluster's directory and daemons; dropping it cancels every job,
/// stops the daemons by PID and removes the directory.
struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
}

impl Cluster {
    fn start(dir: PathBuf) -> Cluster {
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let cluster = Cluster {
            conf: dir.join("slurm/slurm.conf"),
            dir,
        };
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/slurm-env.sh");
        let out = Command::new("bash")
            .arg(script)
            .arg("start")
            .arg(cluster.dir.join("slurm"))
            .output()
            .expect("bash runs");
        assert!(
            out.status.success(),
            "scripts/slurm-env.sh start failed (set RMURES_SKIP_SLURM=1 to skip this test where SLURM cannot be installed):\n{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        cluster
    }

    /// A SLURM client command against this cluster.
    fn cmd(&self, program: &str) -> Command {
        let mut c = Command::new(program);
        c.env("SLURM_CONF", &self.conf);
        c
    }

    /// `rmures ARGS` in the cluster's directory, against this cluster.
    fn rmures(&self, args: &[&str]) -> Output {
        let out = self
            .cmd(env!("CARGO_BIN_EXE_rmures"))
            .args(args)
            .current_dir(&self.dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "rmures {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        out
    }

    /// The jobs SLURM still knows as pending or running, as `id state`.
    fn queue(&self) -> String {
        let out = self
            .cmd("squeue")
            .args(["-h", "-r", "-o", "%i %T"])
            .output()
            .unwrap();
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// Waits until `ok()` holds, or fails with the queue and the logs.
    fn wait(&self, what: &str, limit: Duration, ok: impl Fn() -> bool) {
        let t0 = Instant::now();
        while !ok() {
            if t0.elapsed() > limit {
                panic!(
                    "timed out after {limit:?} waiting for {what}\nqueue:\n{}\nlogs:\n{}",
                    self.queue(),
                    self.logs()
                );
            }
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// Waits for merge job `merge` of the sweep in `dir`, then compares its
    /// results.json with `local`'s bytes.
    fn merged(&self, dir: &str, merge: &str, local: &[u8]) {
        let results = self.dir.join(dir).join("results.json");
        self.wait(
            &format!("merge job {merge}"),
            Duration::from_secs(120),
            || results.exists() && !self.queue().contains(merge),
        );
        assert!(
            std::fs::read(&results).unwrap() == local,
            "{dir}: merged results.json differs from the local run's"
        );
    }

    fn logs(&self) -> String {
        let mut s = String::new();
        for d in [
            self.dir.join("sweep/slurm/logs"),
            self.dir.join("again/slurm/logs"),
        ] {
            for e in std::fs::read_dir(d).into_iter().flatten().flatten() {
                s += &format!(
                    "--- {}\n{}\n",
                    e.path().display(),
                    std::fs::read_to_string(e.path()).unwrap_or_default()
                );
            }
        }
        let ctld =
            std::fs::read_to_string(self.dir.join("slurm/slurmctld.log")).unwrap_or_default();
        let tail: Vec<&str> = ctld.lines().rev().take(30).collect();
        s += "--- slurmctld.log (last lines, newest first)\n";
        s += &tail.join("\n");
        s
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        // let no job outlive the cluster, then stop the daemons by PID
        let _ = self.cmd("scancel").arg("--user=root").output();
        let t0 = Instant::now();
        while !self.queue().trim().is_empty() && t0.elapsed() < Duration::from_secs(15) {
            std::thread::sleep(Duration::from_millis(200));
        }
        for daemon in ["slurmd", "slurmctld", "munged"] {
            let pid_file = self.dir.join("slurm").join(format!("{daemon}.pid"));
            let Ok(pid) = std::fs::read_to_string(&pid_file) else {
                continue;
            };
            let pid = pid.trim().to_string();
            let _ = Command::new("kill").arg(&pid).status();
            let t0 = Instant::now();
            while Command::new("kill")
                .args(["-0", &pid])
                .stderr(std::process::Stdio::null())
                .status()
                .is_ok_and(|s| s.success())
            {
                if t0.elapsed() > Duration::from_secs(5) {
                    let _ = Command::new("kill").args(["-9", &pid]).status();
                    break;
                }
                std::thread::sleep(Duration::from_millis(50));
            }
        }
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The id `rmures slurm --submit` printed for `what` (`job array` or `merge job`).
fn job_id(stdout: &str, what: &str) -> String {
    let at = stdout
        .find(what)
        .unwrap_or_else(|| panic!("no `{what}` in:\n{stdout}"));
    stdout[at + what.len()..]
        .split_whitespace()
        .next()
        .unwrap()
        .to_string()
}

/// The records (finished cells) in a run directory's store, with their modification times.
fn records(dir: &Path) -> Vec<(String, SystemTime)> {
    let mut v: Vec<(String, SystemTime)> = std::fs::read_dir(dir.join("cells"))
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| {
            let n = e.file_name().to_string_lossy().into_owned();
            n.ends_with(".json") && n != "manifest.json"
        })
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                e.metadata().unwrap().modified().unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn a_job_array_and_its_merge_match_a_local_run_and_survive_a_cancelled_task() {
    if std::env::var_os("RMURES_SKIP_SLURM").is_some_and(|v| v == "1") {
        eprintln!("RMURES_SKIP_SLURM=1: the SLURM test is skipped");
        return;
    }
    let cluster = Cluster::start(
        std::env::temp_dir().join(format!("rmures-slurm-test-{}", std::process::id())),
    );
    let d = &cluster.dir;
    std::fs::write(d.join("exp.yaml"), EXP).unwrap();
    cluster.rmures(&["run", "exp.yaml", "--out", "local", "-q"]);
    let local = std::fs::read(d.join("local/results.json")).unwrap();

    // case 1: the whole sweep as a 4-task array plus the merge job
    let out = cluster.rmures(&[
        "slurm", "exp.yaml", "--out", "sweep", "--tasks", "4", "--time", "00:10:00", "--submit",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    let merge = job_id(&text, "merge job ");
    assert!(text.contains("tasks 0-3"), "{text}");
    for f in ["array.sbatch", "merge.sbatch"] {
        assert!(d.join("sweep/slurm").join(f).exists(), "{f} missing");
    }
    cluster.merged("sweep", &merge, &local);

    // case 2: task 2 (the slow shard) cancelled after its first cell, then resubmitted
    let out = cluster.rmures(&[
        "slurm", "exp.yaml", "--out", "again", "--tasks", "4", "--submit",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    let array = job_id(&text, "job array ");
    let first_merge = job_id(&text, "merge job ");
    let shard2 = d.join("again/shards/2");
    cluster.wait("shard 2's first cell", Duration::from_secs(120), || {
        !records(&shard2).is_empty()
    });
    let cancel = cluster
        .cmd("scancel")
        .arg(format!("{array}_2"))
        .output()
        .unwrap();
    assert!(cancel.status.success(), "{cancel:?}");
    cluster.wait(
        "the cancelled task and the killed merge job to leave the queue",
        Duration::from_secs(60),
        || {
            let q = cluster.queue();
            !q.contains(&format!("{array}_2 ")) && !q.contains(&first_merge)
        },
    );
    let kept = records(&shard2);
    assert!(
        !kept.is_empty() && kept.len() < 3,
        "task 2 should have stopped mid-way with 1 or 2 of its 3 cells, has {}",
        kept.len()
    );
    assert!(
        !d.join("again/results.json").exists(),
        "merged without shard 2"
    );

    let out = cluster.rmures(&[
        "slurm", "exp.yaml", "--out", "again", "--tasks", "4", "--submit",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("(tasks 2)"),
        "only shard 2 should be resubmitted:\n{text}"
    );
    let merge = job_id(&text, "merge job ");
    cluster.merged("again", &merge, &local);
    // the cells task 2 had finished were reused, not redone
    let after = records(&shard2);
    for k in &kept {
        assert!(after.contains(k), "record {} was rewritten", k.0);
    }
    let log = std::fs::read_dir(d.join("again/slurm/logs"))
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("shard-2-"))
        .map(|e| std::fs::read_to_string(e.path()).unwrap())
        .collect::<String>();
    assert!(
        log.contains(&format!("{} reused", kept.len())),
        "the resubmitted task should say it reused {} cells:\n{log}",
        kept.len()
    );
}
