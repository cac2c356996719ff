//! `rmures merge DIR... --out DIR`: shards (or any run directories of one
//! experiment) assembled into one run directory.
//!
//! Every input must hold the same experiment, computed by the same build;
//! every cell must be in one of them. The output is a complete run
//! directory (cell store included, so `rmures run` on it reuses every
//! cell) whose results.json is byte for byte that of one run of the sweep.

use crate::runner::{CellRun, RunOutput};
use crate::store::{Manifest, Store};
use anyhow::Context as _;
use std::path::{Path, PathBuf};

/// What a merge wrote.
#[derive(Debug)]
pub struct Merged {
    /// The experiment's cells, from the inputs.
    pub output: RunOutput,
    /// The experiment's manifest.
    pub manifest: Manifest,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// Merges the run directories `inputs` into `out` (`force`: replace
/// another experiment's results there).
pub fn merge(inputs: &[PathBuf], out: &Path, force: bool) -> anyhow::Result<Merged> {
    anyhow::ensure!(
        !inputs.is_empty(),
        "nothing to merge: name the shard directories"
    );
    let stores = inputs
        .iter()
        .map(|d| Store::existing(d))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let first = stores[0].manifest().clone();
    let mut odd = Vec::new();
    for s in &stores[1..] {
        let m = s.manifest();
        if m.fingerprint != first.fingerprint {
            odd.push(format!("{} holds {}", s.run_dir().display(), m.describe()));
        } else if m.build != first.build {
            odd.push(format!(
                "{} was computed by rmures {} build {}",
                s.run_dir().display(),
                m.rmures_version,
                m.build
            ));
        }
    }
    anyhow::ensure!(
        odd.is_empty(),
        "the directories hold different experiments or builds: {} holds {} (rmures {} build {}), but {}",
        stores[0].run_dir().display(),
        first.describe(),
        first.rmures_version,
        first.build,
        odd.join("; ")
    );
    let mut runs: Vec<CellRun> = Vec::new();
    let mut missing = Vec::new();
    for e in &first.cells {
        match stores.iter().find_map(|s| s.load(e)) {
            Some(run) => runs.push(run),
            None => missing.push(format!("{} ({})", e.index, e.label)),
        }
    }
    if !missing.is_empty() {
        anyhow::bail!(
            "{} of the {} cells of `{}` are in none of the directories: {}; run them (rmures run FILE --shard I/K --out DIR, or resubmit the failed SLURM tasks) and merge again",
            missing.len(),
            first.cells.len(),
            first.experiment,
            missing.join(", ")
        );
    }
    let config = inputs
        .iter()
        .find_map(|d| std::fs::read_to_string(d.join("config.yaml")).ok())
        .with_context(|| "no config.yaml in any of the directories".to_string())?;
    let (store, _) = Store::open(out, first.clone(), &config, force)?;
    let cancel = crate::cancel::Cancel::new();
    for (e, run) in first.cells.iter().zip(&runs) {
        if store.load(e).is_none() {
            store.keep(e, run, &cancel)?;
        }
    }
    let mut output = RunOutput::from_runs(runs);
    for t in &mut output.timings {
        t.reused = false;
    }
    let files = crate::report::write_run_named(out, &first.experiment, config.as_bytes(), &output)?;
    Ok(Merged {
        output,
        manifest: first,
        files,
    })
}
