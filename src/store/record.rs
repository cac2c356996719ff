//! One finished cell on disk: `cells/KEY.json`, with its artefacts in
//! `cells/KEY/`.
//!
//! The artefacts (weights, learning curves) are written first, the record
//! last: a cell counts as done only once its record exists, and the record
//! lists every artefact with its length and hash, so a cell is never taken
//! with a missing or different file.

use super::manifest::{stable_hash, CellEntry, BUILD};
use crate::algo::Artifact;
use crate::runner::{CellResult, CellRun, CellTiming};
use anyhow::Context as _;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A finished cell.
#[derive(Debug, Serialize, Deserialize)]
pub struct Record {
    /// The cell's key.
    pub key: String,
    /// Its index in the sweep.
    pub cell: usize,
    /// Its sweep assignment.
    pub label: String,
    /// The build that computed it.
    pub build: String,
    /// Its row of results.json.
    pub result: CellResult,
    /// Its timings, from the run that computed it.
    pub timing: CellTiming,
    /// Its artefacts.
    pub artifacts: Vec<ArtifactEntry>,
}

/// An artefact of a record.
#[derive(Debug, Serialize, Deserialize)]
pub struct ArtifactEntry {
    /// The algorithm's file name (`weights.json`).
    pub file_name: String,
    /// Its length.
    pub bytes: usize,
    /// [`stable_hash`] of its contents.
    pub hash: String,
}

/// The record's path in the store directory `cells`.
pub fn record_path(cells: &Path, key: &str) -> PathBuf {
    cells.join(format!("{key}.json"))
}

/// The directory of the record's artefacts.
pub fn artifact_dir(cells: &Path, key: &str) -> PathBuf {
    cells.join(key)
}

/// An artefact's file name must stay inside its directory.
fn safe_name(name: &str) -> bool {
    !name.is_empty()
        && name != "."
        && name != ".."
        && !name.contains(['/', '\\', '\0'])
        && !name.starts_with('.')
}

/// Writes a cell's artefacts, then its record (each file atomically).
pub fn write(cells: &Path, entry: &CellEntry, run: &CellRun) -> anyhow::Result<()> {
    let (result, timing, artifacts) = run;
    let mut listed = Vec::new();
    if !artifacts.is_empty() {
        let dir = artifact_dir(cells, &entry.key);
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create {}", dir.display()))?;
        for a in artifacts {
            anyhow::ensure!(
                safe_name(&a.file_name),
                "cell {}: artefact name `{}` is not a plain file name",
                entry.index,
                a.file_name
            );
            crate::atomic::write(&dir.join(&a.file_name), &a.contents)?;
            listed.push(ArtifactEntry {
                file_name: a.file_name.clone(),
                bytes: a.contents.len(),
                hash: stable_hash(&a.contents),
            });
        }
    }
    let mut timing = timing.clone();
    timing.reused = false;
    let record = Record {
        key: entry.key.clone(),
        cell: entry.index,
        label: entry.label.clone(),
        build: BUILD.to_string(),
        result: result.clone(),
        timing,
        artifacts: listed,
    };
    let text = serde_json::to_string_pretty(&record).context("cell record")? + "\n";
    crate::atomic::write(&record_path(cells, &entry.key), text.as_bytes())
}

/// Reads a cell's record and artefacts: `Ok(None)` if it has none,
/// `Err` (why) if what is there is not a whole record of this cell.
pub fn read(cells: &Path, entry: &CellEntry) -> anyhow::Result<Option<CellRun>> {
    let path = record_path(cells, &entry.key);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", path.display())),
    };
    let rec: Record = serde_json::from_str(&text)
        .with_context(|| format!("{} is not a cell record", path.display()))?;
    anyhow::ensure!(
        rec.key == entry.key && rec.cell == entry.index && rec.result.cell == entry.index,
        "{} belongs to another cell",
        path.display()
    );
    anyhow::ensure!(
        rec.build == BUILD,
        "{} was computed by another build of rmures",
        path.display()
    );
    let dir = artifact_dir(cells, &entry.key);
    let mut artifacts = Vec::new();
    for a in &rec.artifacts {
        anyhow::ensure!(
            safe_name(&a.file_name),
            "{}: bad artefact name",
            path.display()
        );
        let p = dir.join(&a.file_name);
        let contents = std::fs::read(&p).with_context(|| format!("cannot read {}", p.display()))?;
        anyhow::ensure!(
            contents.len() == a.bytes && stable_hash(&contents) == a.hash,
            "{} differs from what its record lists",
            p.display()
        );
        artifacts.push(Artifact {
            file_name: a.file_name.clone(),
            contents,
        });
    }
    let mut timing = rec.timing;
    timing.reused = true;
    Ok(Some((rec.result, timing, artifacts)))
}
