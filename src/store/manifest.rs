//! What a run directory holds: the experiment's identity and its cells.
//!
//! The manifest names the experiment (its name and a fingerprint of its
//! resolved configuration), the build of rmures that computed the cells, and
//! every cell with its key: a stable hash of the cell's own resolved
//! configuration (its fields after the sweep and `--set`, its graph, its
//! sweep assignment). A cell's record is stored under its key.

use crate::config::{Cell, Experiment};
use serde::{Deserialize, Serialize};

/// The manifest's format version.
pub const FORMAT: u32 = 1;

/// The build of rmures this is (a hash of its sources, from build.rs).
pub const BUILD: &str = env!("RMURES_BUILD_ID");

/// A run directory's identity (`cells/manifest.json`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    /// [`FORMAT`].
    pub format: u32,
    /// The rmures version that wrote it.
    pub rmures_version: String,
    /// The build that computed the cells ([`BUILD`]).
    pub build: String,
    /// The experiment's name.
    pub experiment: String,
    /// A hash of the experiment's resolved configuration and cell keys.
    pub fingerprint: String,
    /// Every cell of the experiment, in order.
    pub cells: Vec<CellEntry>,
}

/// One cell of the experiment.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct CellEntry {
    /// Its index in the sweep.
    pub index: usize,
    /// [`cell_key`]: the name of its record.
    pub key: String,
    /// Its sweep assignment (`robots.count=3,...`, or `-`).
    pub label: String,
}

impl Manifest {
    /// The manifest of `exp`, as this build computes it.
    pub fn of(exp: &Experiment) -> Self {
        let cells: Vec<CellEntry> = exp
            .cells
            .iter()
            .map(|c| CellEntry {
                index: c.index,
                key: cell_key(c),
                label: c.label(),
            })
            .collect();
        let mut resolved = exp.resolved.clone();
        resolved.name = Some(exp.name.clone());
        let mut text = serde_json::to_string(&resolved).unwrap_or_default();
        for c in &cells {
            text.push('\n');
            text.push_str(&c.key);
        }
        Manifest {
            format: FORMAT,
            rmures_version: env!("CARGO_PKG_VERSION").to_string(),
            build: BUILD.to_string(),
            experiment: exp.name.clone(),
            fingerprint: stable_hash(text.as_bytes()),
            cells,
        }
    }
    /// `name (fingerprint)`, for messages.
    pub fn describe(&self) -> String {
        format!(
            "experiment `{}` ({} cells, fingerprint {})",
            self.experiment,
            self.cells.len(),
            &self.fingerprint[..12.min(self.fingerprint.len())]
        )
    }
}

/// A cell's key: a stable hash of its resolved configuration, its graph
/// and its sweep assignment (which also keys its random streams).
///
/// The graph counts by its contents (nodes, edges, depot), not by how the
/// file named it, and the experiment's name not at all: neither changes a
/// cell's numbers.
pub fn cell_key(cell: &Cell) -> String {
    let mut fields = serde_json::to_value(&cell.raw).unwrap_or_default();
    if let Some(m) = fields.as_object_mut() {
        // shift_remove keeps the other fields' order (remove would swap)
        m.shift_remove("name");
        m.shift_remove("graph");
    }
    let mut text = fields.to_string();
    text.push('\n');
    text.push_str(&cell.scenario.graph.to_dot());
    text.push('\n');
    text.push_str(&cell.label());
    stable_hash(text.as_bytes())
}

/// A 128-bit hash as 32 hex digits: two FNV-1a passes with different
/// offsets, each finished by SplitMix64. The same on every platform and
/// build; not meant to resist a deliberate collision.
pub fn stable_hash(bytes: &[u8]) -> String {
    let pass = |mut h: u64| {
        for &b in bytes {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01B3);
        }
        crate::rng::mix(h ^ bytes.len() as u64)
    };
    format!(
        "{:016x}{:016x}",
        pass(0xcbf2_9ce4_8422_2325),
        pass(0x6c62_272e_07bb_0142)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hash_is_fixed_and_sensitive() {
        assert_eq!(stable_hash(b"").len(), 32);
        assert_eq!(stable_hash(b"abc"), stable_hash(b"abc"));
        assert_ne!(stable_hash(b"abc"), stable_hash(b"abd"));
        // pinned (an independent implementation gives the same digits): a
        // change would orphan every stored cell
        assert_eq!(stable_hash(b"rmures"), "2ffa9629ab780b3b26e0c9b67277f02c");
    }
}
