//! The searchers: every algorithm of the paper and ours, behind one trait.
//!
//! An [`Algorithm`] turns a [`crate::model::Scenario`] into a
//! [`crate::policy::Policy`] (training or planning happens here) plus figures
//! for results.json. The engine sees algorithms only through
//! [`crate::policy`]; the YAML names them through the one table in
//! [`registry`].
//!
//! - [`algorithm`]: the trait, what it is given and returns, parameter checks;
//! - [`registry`]: the table of names, parameter types and constructors;
//! - [`planners`]: model-based planners (FHPE, MILP, failure-aware, exhaustive);
//! - [`learners`]: learned policies (V2DN, VDN) and what they share;
//! - `fixed_paths`, `random_walk`: the two reference policies.
//!
//! Adding an algorithm is one file in `planners/` or `learners/` plus one row
//! in [`registry`] (docs/architecture.md says what else, if anything).

pub mod algorithm;
mod fixed_paths;
pub mod learners;
pub mod planners;
mod random_walk;
pub mod registry;

pub use algorithm::{Algorithm, Artifact, ParamProblems, PrepareContext, Prepared, SharedPlanners};
pub use fixed_paths::{FixedPathsAlgorithm, FixedPathsParams};
pub use learners::weights::LearnerWeights;
pub use random_walk::{RandomWalkAlgorithm, RandomWalkParams};
pub use registry::AlgorithmSpec;
