//! The two rule switches of semantics.md that the YAML names directly: what a
//! failed robot does and when a robot catches the target. They live in the
//! model (the schema reads them from here), so the engine needs no config.

use serde::{Deserialize, Serialize};

/// What a failed robot does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailedRobots {
    /// Gone: it detects nothing.
    #[default]
    Withdraw,
    /// Stays where it failed and still detects a target on its node.
    StationarySensor,
}

/// When a robot catches the target.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CaptureRule {
    /// Same node at the same time (the paper).
    #[default]
    Node,
    /// Same node, or robot and target swapping along an edge (the authors' code).
    NodeOrSwap,
}
