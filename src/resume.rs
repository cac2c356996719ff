//! Resumable runs: `rmures run FILE --out DIR` as a run directory that
//! keeps every cell the moment it is done and reuses them when rerun.
//!
//! [`DirRun::open`] opens the directory's cell store ([`crate::store`]) for
//! the experiment and reads the cells already done; [`DirRun::run`] runs
//! the missing ones (all, or one shard's), keeping each as it finishes, and
//! once the directory holds every cell of the experiment writes its
//! results files, byte for byte those of an uninterrupted run.

use crate::config::{Cell, Experiment};
use crate::report;
use crate::runner::{self, CellRun, RunObserver, RunOptions, RunOutput};
use crate::shard::Shard;
use crate::store::{Manifest, Opening, Store};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// How to treat the directory.
#[derive(Debug, Clone, Default)]
pub struct DirOptions {
    /// Replace a directory that holds another experiment.
    pub force: bool,
    /// Run only this shard's cells.
    pub shard: Option<Shard>,
}

/// A run directory opened for an experiment, before its missing cells run.
pub struct DirRun<'a> {
    exp: &'a Experiment,
    store: Store,
    opening: Opening,
    shard: Option<Shard>,
    /// Finished cells of the experiment found in the directory, by index.
    done: BTreeMap<usize, CellRun>,
}

/// What a run directory holds after [`DirRun::run`].
#[derive(Debug)]
pub struct Finished {
    /// The cells this run was asked for (all, or the shard's), in order.
    pub output: RunOutput,
    /// Of those, how many were done before.
    pub reused: usize,
    /// Of those, how many ran now.
    pub ran: usize,
    /// Cells of the experiment the directory holds.
    pub held: usize,
    /// Cells of the experiment.
    pub total: usize,
    /// The results files, written when the directory holds every cell.
    pub files: Vec<PathBuf>,
}

impl Finished {
    /// True if the directory holds every cell (and its results files).
    pub fn complete(&self) -> bool {
        self.held == self.total
    }
}

impl<'a> DirRun<'a> {
    /// Opens `dir` for `exp` (created if needed; see [`Store::open`] for
    /// when it is refused), writes its config.yaml and reads its finished cells.
    pub fn open(dir: &Path, exp: &'a Experiment, opts: &DirOptions) -> anyhow::Result<Self> {
        let config = report::resolved_yaml(exp);
        let manifest = Manifest::of(exp);
        let (store, opening) = Store::open(dir, manifest, &config, opts.force)?;
        crate::atomic::write(&dir.join("config.yaml"), config.as_bytes())?;
        let done = store
            .manifest()
            .cells
            .iter()
            .filter_map(|e| store.load(e).map(|run| (e.index, run)))
            .collect();
        tracing::info!(dir = %dir.display(), ?opening, "run directory open");
        Ok(DirRun {
            exp,
            store,
            opening,
            shard: opts.shard,
            done,
        })
    }

    /// What the directory held.
    pub fn opening(&self) -> &Opening {
        &self.opening
    }

    /// The cells this run is for (all, or the shard's).
    pub fn selected(&self) -> Vec<&'a Cell> {
        let exp: &'a Experiment = self.exp;
        exp.cells
            .iter()
            .filter(|c| self.shard.is_none_or(|s| s.contains(c.index)))
            .collect()
    }

    /// Of [`Self::selected`], how many are done already.
    pub fn reused(&self) -> usize {
        self.selected()
            .iter()
            .filter(|c| self.done.contains_key(&c.index))
            .count()
    }

    /// Runs the selected cells not yet done, keeping each as it finishes;
    /// writes the results files if the directory then holds every cell.
    /// An interruption ([`RunOptions::cancel`]) fails with
    /// [`crate::cancel::Interrupted`], the cells finished so far kept.
    pub fn run(mut self, opts: &RunOptions, obs: &dyn RunObserver) -> anyhow::Result<Finished> {
        let selected = self.selected();
        let reused = self.reused();
        let todo: Vec<&Cell> = selected
            .iter()
            .copied()
            .filter(|c| !self.done.contains_key(&c.index))
            .collect();
        obs.sweep_started(selected.len(), reused);
        for c in &selected {
            if self.done.contains_key(&c.index) {
                obs.cell_reused(c);
            }
        }
        tracing::info!(
            cells = selected.len(),
            reused,
            to_run = todo.len(),
            "resumable run"
        );
        let store = &self.store;
        let entries = &store.manifest().cells;
        let mut fresh: Vec<(usize, CellRun)> = Vec::new();
        runner::run_each(&todo, opts, obs, &mut |cell, run| {
            store.keep(&entries[cell.index], &run, &opts.cancel)?;
            fresh.push((cell.index, run));
            Ok(())
        })?;
        let ran = fresh.len();
        self.done.extend(fresh);
        let total = self.exp.cells.len();
        let held = self.done.len();
        let pick = |cells: &[&Cell]| {
            RunOutput::from_runs(
                cells
                    .iter()
                    .filter_map(|c| self.done.get(&c.index).cloned()),
            )
        };
        let output = pick(&selected);
        let files = if held == total {
            let all: Vec<&Cell> = self.exp.cells.iter().collect();
            report::write_run(store.run_dir(), self.exp, &pick(&all))?
        } else {
            Vec::new()
        };
        Ok(Finished {
            output,
            reused,
            ran,
            held,
            total,
            files,
        })
    }
}
