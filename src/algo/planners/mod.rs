//! Model-based planners: they read the scenario's model (graph, target,
//! failures) and plan, without training.
//!
//! - [`fhpe`]: finite-horizon path enumeration (Hollinger et al. 2009);
//! - [`milp`]: the receding-horizon MILP (Asfora et al. 2020), feature `milp`;
//! - [`resilient`]: fixed paths optimised against the exact failure-aware `E[T]`;
//! - [`adaptive`]: `resilient`'s paths re-planned for the survivors;
//! - [`optimal_paths`]: the best joint fixed-path plan by enumeration (tiny instances);
//! - [`reroute`]: `resilient`'s whole-path re-route of one robot (a linearised best response);
//! - [`dense`]: the incremental exact evaluator the planners search with;
//! - [`tables`]: one plan's evaluator tables, updated lazily, with an undo journal;
//! - [`shift`]: `resilient`'s time shifts of one robot's stretch (a move of the exact search);
//! - [`sampled`]: `resilient`'s scalable mode on sampled failure histories;
//! - [`memo`]: history planners, their decision memo and the per-run registry;
//! - [`belief`]: the one belief update FHPE and the MILP plan on.

pub mod adaptive;
pub mod belief;
pub mod dense;
pub mod fhpe;
pub mod memo;
pub mod milp;
pub mod optimal_paths;
pub mod reroute;
pub mod resilient;
pub mod sampled;
pub mod shift;
pub mod tables;
