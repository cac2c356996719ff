//! `rmures slurm`: a sweep as a SLURM job array of shards plus a merge job.
//!
//! [`write`] puts three files in `DIR/slurm/`: `FILE.yaml` (the resolved
//! experiment under the original file's name, so later edits of the
//! original cannot mix two experiments), `array.sbatch` (task `I` of `K` runs shard `I/K` into
//! `DIR/shards/I`) and `merge.sbatch` (merges the shards into `DIR`; it is
//! submitted with `--dependency=afterok` on the array and killed if a task
//! fails). [`submit`] submits them with `sbatch --parsable`, only the
//! shards not yet complete: after failed, cancelled or timed-out tasks the
//! same command completes the sweep without redoing finished cells (each
//! shard directory resumes). The scripts use only standard sbatch options.

use crate::config::Experiment;
use crate::report;
use crate::shard::Shard;
use crate::store::{Manifest, Store};
use anyhow::Context as _;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// What to write into the scripts.
#[derive(Debug, Clone)]
pub struct SlurmOptions {
    /// Array tasks (shards), at least 1.
    pub tasks: usize,
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time` (`HH:MM:SS`, or any sbatch form such as `D-HH:MM`).
    pub time: Option<String>,
    /// `--cpus-per-task`, also the run's `--threads`.
    pub cpus: usize,
    /// More `#SBATCH` lines (`--mem=4G`, or a whole `#SBATCH --qos=long`).
    pub extra: Vec<String>,
    /// The rmures binary the tasks run.
    pub rmures: PathBuf,
    /// Replace another experiment's files in the directory.
    pub force: bool,
}

/// The files of a SLURM sweep.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The run directory (absolute): merged results land here.
    pub dir: PathBuf,
    /// The experiment's manifest.
    pub manifest: Manifest,
    /// Array tasks.
    pub tasks: usize,
    /// `DIR/slurm/array.sbatch`.
    pub array: PathBuf,
    /// `DIR/slurm/merge.sbatch`.
    pub merge: PathBuf,
}

/// What [`submit`] submitted.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Submitted {
    /// The array job's id and the tasks submitted (none if every shard was complete).
    pub array: Option<(String, Vec<usize>)>,
    /// The merge job's id (none if the directory already holds the merged results).
    pub merge: Option<String>,
}

/// Single-quotes for bash.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// sbatch's time forms: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`, `D-H:M:S`.
fn check_time(t: &str) -> anyhow::Result<()> {
    let bad = || anyhow::anyhow!("--time `{t}`: expected HH:MM:SS (or D-HH:MM:SS, MM, MM:SS)");
    let (days, rest) = match t.split_once('-') {
        Some((d, r)) => (Some(d), r),
        None => (None, t),
    };
    let fields: Vec<&str> = rest.split(':').collect();
    let numeric = |s: &str| !s.is_empty() && s.len() <= 4 && s.bytes().all(|b| b.is_ascii_digit());
    if days.is_some_and(|d| !numeric(d)) || fields.len() > 3 || !fields.iter().all(|f| numeric(f)) {
        return Err(bad());
    }
    Ok(())
}

/// The `#SBATCH` lines both scripts share.
fn common_lines(o: &SlurmOptions) -> anyhow::Result<String> {
    let mut s = String::new();
    if let Some(p) = &o.partition {
        anyhow::ensure!(
            !p.is_empty() && !p.contains(char::is_whitespace),
            "--partition `{p}`: expected a partition name"
        );
        let _ = writeln!(s, "#SBATCH --partition={p}");
    }
    if let Some(t) = &o.time {
        check_time(t)?;
        let _ = writeln!(s, "#SBATCH --time={t}");
    }
    for line in &o.extra {
        anyhow::ensure!(
            !line.contains(['\n', '\r']),
            "--sbatch `{line}`: one option per line"
        );
        let line = line.trim();
        if line.starts_with("#SBATCH") {
            let _ = writeln!(s, "{line}");
        } else {
            anyhow::ensure!(
                line.starts_with('-'),
                "--sbatch `{line}`: expected an sbatch option such as --mem=4G"
            );
            let _ = writeln!(s, "#SBATCH {line}");
        }
    }
    Ok(s)
}

/// `DIR/shards/I`.
pub fn shard_dir(dir: &Path, index: usize) -> PathBuf {
    dir.join("shards").join(index.to_string())
}

/// Writes `DIR/slurm/{FILE.yaml,array.sbatch,merge.sbatch}` for `exp`.
pub fn write(exp: &Experiment, dir: &Path, o: &SlurmOptions) -> anyhow::Result<Plan> {
    anyhow::ensure!(o.tasks >= 1, "--tasks must be at least 1");
    anyhow::ensure!(o.cpus >= 1, "--cpus must be at least 1");
    let cells = exp.cells.len();
    anyhow::ensure!(
        o.tasks <= cells,
        "--tasks {}: the experiment has only {cells} cell{} (at most one task per cell)",
        o.tasks,
        if cells == 1 { "" } else { "s" }
    );
    let common = common_lines(o)?;
    // the tasks run a snapshot of the resolved experiment (name written out)
    let mut snapshot = exp.clone();
    snapshot.resolved.name = Some(exp.name.clone());
    let config = report::resolved_yaml(&snapshot);
    let manifest = Manifest::of(exp);
    if o.force {
        let _ = std::fs::remove_dir_all(dir.join("shards"));
    }
    Store::open(dir, manifest.clone(), &report::resolved_yaml(exp), o.force)?;
    let dir =
        std::fs::canonicalize(dir).with_context(|| format!("cannot resolve {}", dir.display()))?;
    let shown = dir.display().to_string();
    anyhow::ensure!(
        !shown.contains(char::is_whitespace),
        "{shown}: #SBATCH lines cannot hold a path with spaces; choose an --out without them"
    );
    let slurm = dir.join("slurm");
    std::fs::create_dir_all(slurm.join("logs"))
        .with_context(|| format!("cannot create {}", slurm.display()))?;
    // the same file stem: a graph without a name is named after it
    let stem = Path::new(&exp.file)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("experiment");
    let experiment = slurm.join(format!("{stem}.yaml"));
    crate::atomic::write(&experiment, config.as_bytes())?;
    let rmures = quote(&o.rmures.display().to_string());
    let k = o.tasks;
    let name = &exp.name;
    let header = format!(
        "#!/bin/bash\n# Written by rmures {} (`rmures slurm`) for experiment `{name}`: {cells} cells in {k} shards.\n# Submit both with `rmures slurm ... --submit`, or by hand:\n#   jid=$(sbatch --parsable {shown}/slurm/array.sbatch)\n#   sbatch --dependency=afterok:$jid {shown}/slurm/merge.sbatch\n",
        env!("CARGO_PKG_VERSION")
    );
    let array = format!(
        "{header}# Task I runs the cells i with i mod {k} = I into {shown}/shards/I; a rerun skips the cells\n# already done there, so resubmitting failed or timed-out tasks (--array=3,7) completes the sweep.\n#SBATCH --job-name=rmures-{name}\n#SBATCH --array=0-{last}\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task={cpus}\n#SBATCH --output={shown}/slurm/logs/shard-%a-%A.out\n{common}set -eu\nexec {rmures} run {exp_file} --shard \"$SLURM_ARRAY_TASK_ID/{k}\" --out {shards}\"$SLURM_ARRAY_TASK_ID\" --threads {cpus}\n",
        last = k - 1,
        cpus = o.cpus,
        exp_file = quote(&experiment.display().to_string()),
        shards = quote(&format!("{shown}/shards/")),
    );
    let merge = format!(
        "{header}# Merges the shards into {shown} once every array task has succeeded (killed if one fails).\n#SBATCH --job-name=rmures-{name}-merge\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n#SBATCH --kill-on-invalid-dep=yes\n#SBATCH --output={shown}/slurm/logs/merge-%j.out\n{common}set -eu\nexec {rmures} merge {shards}* --out {out}\n",
        shards = quote(&format!("{shown}/shards/")),
        out = quote(&shown),
    );
    let plan = Plan {
        array: slurm.join("array.sbatch"),
        merge: slurm.join("merge.sbatch"),
        dir: dir.clone(),
        manifest,
        tasks: k,
    };
    crate::atomic::write(&plan.array, array.as_bytes())?;
    crate::atomic::write(&plan.merge, merge.as_bytes())?;
    Ok(plan)
}

/// True if `dir` holds every cell of `manifest` that `shard` (if any) selects.
fn holds(dir: &Path, manifest: &Manifest, shard: Option<Shard>) -> bool {
    let Ok(store) = Store::existing(dir) else {
        return false;
    };
    store.manifest().fingerprint == manifest.fingerprint
        && store.manifest().build == manifest.build
        && manifest
            .cells
            .iter()
            .filter(|e| shard.is_none_or(|s| s.contains(e.index)))
            .all(|e| store.load(e).is_some())
}

/// The shards whose directories do not yet hold all their cells.
pub fn incomplete(plan: &Plan) -> Vec<usize> {
    (0..plan.tasks)
        .filter(|&i| {
            let shard = Shard {
                index: i,
                count: plan.tasks,
            };
            !holds(&shard_dir(&plan.dir, i), &plan.manifest, Some(shard))
        })
        .collect()
}

/// Runs `sbatch --parsable ARGS`; the job id it prints.
fn sbatch(args: &[String]) -> anyhow::Result<String> {
    let out = Command::new("sbatch")
        .arg("--parsable")
        .args(args)
        .output()
        .context("cannot run sbatch (is SLURM installed, and sbatch on PATH?)")?;
    anyhow::ensure!(
        out.status.success(),
        "sbatch --parsable {} failed: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr).trim()
    );
    let text = String::from_utf8_lossy(&out.stdout);
    // `--parsable` prints `jobid` or `jobid;cluster`
    let id = text.trim().split(';').next().unwrap_or("").to_string();
    anyhow::ensure!(
        !id.is_empty() && id.bytes().all(|b| b.is_ascii_digit()),
        "sbatch printed `{}`, not a job id",
        text.trim()
    );
    Ok(id)
}

/// `0-3` style ranges of sorted task ids: `0,2-4,7`.
pub fn ranges(ids: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut i = 0;
    while i < ids.len() {
        let mut j = i;
        while j + 1 < ids.len() && ids[j + 1] == ids[j] + 1 {
            j += 1;
        }
        parts.push(if i == j {
            ids[i].to_string()
        } else {
            format!("{}-{}", ids[i], ids[j])
        });
        i = j + 1;
    }
    parts.join(",")
}

/// Submits the incomplete shards as an array and the merge job after it.
pub fn submit(plan: &Plan) -> anyhow::Result<Submitted> {
    let todo = incomplete(plan);
    let array_path = plan.array.display().to_string();
    let merge_path = plan.merge.display().to_string();
    if todo.is_empty() {
        if holds(&plan.dir, &plan.manifest, None) && plan.dir.join("results.json").exists() {
            return Ok(Submitted {
                array: None,
                merge: None,
            });
        }
        let id = sbatch(&[merge_path])?;
        return Ok(Submitted {
            array: None,
            merge: Some(id),
        });
    }
    let mut args = Vec::new();
    if todo.len() < plan.tasks {
        args.push(format!("--array={}", ranges(&todo)));
    }
    args.push(array_path);
    let array = sbatch(&args)?;
    let merge = sbatch(&[format!("--dependency=afterok:{array}"), merge_path])?;
    Ok(Submitted {
        array: Some((array, todo)),
        merge: Some(merge),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_times_and_quotes() {
        assert_eq!(ranges(&[0, 1, 2, 3]), "0-3");
        assert_eq!(ranges(&[0, 2, 3, 4, 7]), "0,2-4,7");
        assert_eq!(ranges(&[5]), "5");
        for ok in ["01:00:00", "30", "10:00", "2-00:00:00", "1-12"] {
            assert!(check_time(ok).is_ok(), "{ok}");
        }
        for bad in ["", "1h", "1:2:3:4", "a-01:00", "01::00"] {
            assert!(check_time(bad).is_err(), "{bad}");
        }
        assert_eq!(quote("it's"), r"'it'\''s'");
    }
}
