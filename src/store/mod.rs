//! A run directory's cell store: every finished cell is kept on disk the
//! moment it is done, so an interrupted run loses nothing it finished.
//!
//! ```text
//! DIR/cells/manifest.json   the experiment and its cells (manifest)
//! DIR/cells/KEY.json        a finished cell: its results.json row, timings, artefact list (record)
//! DIR/cells/KEY/            that cell's artefacts (weights, learning curves)
//! DIR/cells/.gitignore      `*`: the store is a cache, not a result to commit
//! ```
//!
//! [`Store::open`] decides what an existing directory means for this
//! experiment: the same experiment resumes, a different one is refused
//! (unless forced: then rmures' files there are removed and every cell runs
//! again), cells of another build of rmures are recomputed.

pub mod manifest;
pub mod record;

pub use manifest::{cell_key, CellEntry, Manifest};

use crate::runner::CellRun;
use anyhow::Context as _;
use std::path::{Path, PathBuf};

/// The store's directory inside a run directory.
pub const STORE_DIR: &str = "cells";
const MANIFEST: &str = "manifest.json";

/// A run directory's cell store, open for one experiment.
#[derive(Debug)]
pub struct Store {
    run_dir: PathBuf,
    manifest: Manifest,
}

/// What [`Store::open`] found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Opening {
    /// A new or empty directory (or one without rmures files).
    New,
    /// The directory holds this experiment: its finished cells are reused.
    Resumed,
    /// The directory's cells cannot be reused (why); every cell runs again.
    Recompute(String),
    /// `force`: another experiment's files were removed (which).
    Replaced(String),
}

/// The lines of a config.yaml that are not comments (its header names the file).
fn config_body(text: &str) -> String {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Reads `DIR/cells/manifest.json`: `Ok(None)` if there is none.
fn read_manifest(run_dir: &Path) -> Result<Option<Manifest>, String> {
    let path = run_dir.join(STORE_DIR).join(MANIFEST);
    match std::fs::read_to_string(&path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| format!("{} is not an rmures manifest: {e}", path.display())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("cannot read {}: {e}", path.display())),
    }
}

/// Removes rmures' own files from a run directory (and nothing else).
fn remove_run_files(run_dir: &Path) -> anyhow::Result<()> {
    let store = run_dir.join(STORE_DIR);
    if store.exists() {
        std::fs::remove_dir_all(&store)
            .with_context(|| format!("cannot remove {}", store.display()))?;
    }
    for entry in std::fs::read_dir(run_dir)?.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if crate::report::RUN_FILES.contains(&name.as_str())
            || crate::report::is_artifact_name(&name)
        {
            std::fs::remove_file(entry.path())
                .with_context(|| format!("cannot remove {}", entry.path().display()))?;
        }
    }
    Ok(())
}

impl Store {
    /// Opens (or creates) the store of `run_dir` for the experiment of
    /// `manifest`, whose resolved config is `config_yaml`.
    ///
    /// Refused when the directory holds another experiment: its manifest's
    /// fingerprint differs, or (a run directory from before cell stores) its
    /// config.yaml does. `force` removes rmures' files from the directory
    /// first (its cell store, results files and artefacts; nothing else),
    /// so every cell runs again.
    pub fn open(
        run_dir: &Path,
        manifest: Manifest,
        config_yaml: &str,
        force: bool,
    ) -> anyhow::Result<(Store, Opening)> {
        let d = run_dir.display();
        let refuse = |what: String| -> anyhow::Result<Opening> {
            anyhow::bail!(
                "{d} holds {what}, not {}: choose another --out, or add --force to replace its results",
                manifest.describe()
            )
        };
        if run_dir.exists() && !run_dir.is_dir() {
            anyhow::bail!("{d} is a file, not a directory");
        }
        let ours = run_dir.join(STORE_DIR).exists()
            || crate::report::RUN_FILES
                .iter()
                .any(|f| run_dir.join(f).exists());
        let opening = if force && ours {
            remove_run_files(run_dir)?;
            Opening::Replaced("its earlier results (--force)".into())
        } else {
            Self::judge(run_dir, &manifest, config_yaml, refuse)?
        };
        let store_dir = run_dir.join(STORE_DIR);
        std::fs::create_dir_all(&store_dir)
            .with_context(|| format!("cannot create output directory {}", store_dir.display()))?;
        crate::atomic::remove_partials(run_dir);
        crate::atomic::remove_partials(&store_dir);
        crate::atomic::write(&store_dir.join(".gitignore"), b"*\n")?;
        let text = serde_json::to_string_pretty(&manifest).context("manifest")? + "\n";
        crate::atomic::write(&store_dir.join(MANIFEST), text.as_bytes())?;
        Ok((
            Store {
                run_dir: run_dir.to_path_buf(),
                manifest,
            },
            opening,
        ))
    }

    /// What an existing directory means for the experiment of `manifest`
    /// (`refuse`: it holds another one).
    fn judge(
        run_dir: &Path,
        manifest: &Manifest,
        config_yaml: &str,
        refuse: impl Fn(String) -> anyhow::Result<Opening>,
    ) -> anyhow::Result<Opening> {
        Ok(match read_manifest(run_dir) {
            Ok(Some(old)) if old.fingerprint == manifest.fingerprint => {
                if old.build == manifest.build && old.format == manifest.format {
                    Opening::Resumed
                } else {
                    let store = run_dir.join(STORE_DIR);
                    std::fs::remove_dir_all(&store)
                        .with_context(|| format!("cannot remove {}", store.display()))?;
                    Opening::Recompute(format!(
                        "its cells were computed by another build of rmures ({} build {}; this is {} build {})",
                        old.rmures_version, old.build, manifest.rmures_version, manifest.build
                    ))
                }
            }
            Ok(Some(old)) => refuse(old.describe())?,
            Err(why) => refuse(format!("an unreadable cell store ({why})"))?,
            Ok(None) => match std::fs::read_to_string(run_dir.join("config.yaml")) {
                Ok(old) if config_body(&old) == config_body(config_yaml) => Opening::Recompute(
                    "it holds results of this experiment from a run that kept no cells".into(),
                ),
                Ok(_) => {
                    refuse("the results of another experiment (its config.yaml differs)".into())?
                }
                Err(_) if run_dir.join("results.json").exists() => {
                    refuse("results.json of an unknown experiment (no config.yaml)".into())?
                }
                Err(_) => Opening::New,
            },
        })
    }

    /// The store of an existing run directory, as it is (to read its cells).
    pub fn existing(run_dir: &Path) -> anyhow::Result<Store> {
        match read_manifest(run_dir) {
            Ok(Some(manifest)) => Ok(Store {
                run_dir: run_dir.to_path_buf(),
                manifest,
            }),
            Ok(None) => anyhow::bail!(
                "{} is not a run directory of this rmures (no {STORE_DIR}/{MANIFEST})",
                run_dir.display()
            ),
            Err(why) => anyhow::bail!("{why}"),
        }
    }

    /// The experiment this store holds.
    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// The run directory.
    pub fn run_dir(&self) -> &Path {
        &self.run_dir
    }

    fn cells_dir(&self) -> PathBuf {
        self.run_dir.join(STORE_DIR)
    }

    /// A finished cell, if the store holds a whole record of it (a damaged
    /// one is reported and treated as missing: the cell runs again).
    pub fn load(&self, entry: &CellEntry) -> Option<CellRun> {
        match record::read(&self.cells_dir(), entry) {
            Ok(run) => run,
            Err(e) => {
                tracing::warn!("cell {} will run again: {e:#}", entry.index);
                None
            }
        }
    }

    /// Keeps a finished cell (artefacts first, then its record; each file
    /// atomically, and no stop in between: see [`crate::cancel::Cancel::commit`]).
    pub fn keep(
        &self,
        entry: &CellEntry,
        run: &CellRun,
        cancel: &crate::cancel::Cancel,
    ) -> anyhow::Result<()> {
        let _guard = cancel.commit();
        record::write(&self.cells_dir(), entry, run)
            .with_context(|| format!("cannot keep cell {} ({})", entry.index, entry.label))
    }
}
