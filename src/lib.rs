//! # rmures: resilient multirobot efficient search experiments
//!
//! A team of robots searches a graph for a moving target while robots fail
//! silently, before deployment or at any step. `rmures` runs such
//! experiments from declarative YAML files, deterministically: the same file
//! and seed give byte-identical `results.json`, whatever the thread count.
//!
//! The model is fixed in `docs/semantics.md`; the pieces:
//! - [`config`]: the YAML schema, checks with file/line errors, `--set`, sweeps;
//! - [`graph`]: graphs (built-in MUSEUM and OFFICE, files, CSV, generators);
//! - [`model`]: the compiled world of one cell ([`model::Scenario`]);
//! - [`sim`] and [`montecarlo`]: episodes and their parallel evaluation;
//! - [`exact`]: exact evaluation of fixed paths;
//! - [`env`]: the simulator's episode one step at a time, for environments
//!   (the Python package's PettingZoo and vectorised ones);
//! - [`policy`]: what the engine runs (fixed paths or a controller);
//!   [`epsilon`]: test-time exploration around any controller;
//! - [`algo`]: the [`algo::Algorithm`] trait, the registry and the searchers;
//! - [`nn`]: small MLPs with hand-written backprop, mixers, optimizers;
//! - [`runner`] and [`report`]: running an experiment and writing its files;
//! - [`figures`]: `rmures report`, figures and a page from run directories.
//! - [`resume`], [`store`], [`atomic`]: run directories that keep every cell
//!   the moment it is done and resume after an interruption ([`cancel`],
//!   [`signals`]), with a progress display ([`progress`]);
//! - [`shard`], [`merge`], [`slurm`]: a sweep split into shards, on one
//!   machine or as a SLURM job array, merged into the same bytes;
//! - [`sysinfo`]: free memory, peak memory and CPU time from /proc.
//!
//! ```
//! let yaml = r#"
//! graph: {nodes: [1, 2, 3], edges: [[1, 2], [2, 3]]}
//! robots: {count: 1, start: 1}
//! target: {motion: stationary, start: {node: 3}}
//! horizon: 4
//! algorithm: {fixed_paths: {paths: [[1, 2, 3]]}}
//! evaluation: {runs: 100}
//! "#;
//! let exp = rmures::config::load_text("inline.yaml", yaml, ".".as_ref(), "inline", &[]).unwrap();
//! let out = rmures::runner::run(&exp, &Default::default(), &()).unwrap();
//! assert_eq!(out.cells[0].exact_mean_capture_time, Some(2.0));
//! assert_eq!(out.cells[0].mean_capture_time, 2.0);
//! ```
//!
//! Determinism: every random number comes from a ChaCha8 stream keyed by
//! `(seed, cell, purpose)` with the episode index as stream number
//! ([`rng`]); Monte Carlo totals are integers merged associatively.
#![warn(missing_docs)]

pub mod algo;
pub mod atomic;
pub mod bench;
pub mod cancel;
pub mod config;
pub mod env;
pub mod epsilon;
pub mod exact;
pub mod figures;
pub mod graph;
pub mod label;
pub mod merge;
pub mod model;
pub mod montecarlo;
pub mod nn;
pub mod paper;
pub mod policy;
pub mod progress;
pub mod report;
pub mod resume;
pub mod rng;
pub mod runner;
pub mod shard;
pub mod signals;
pub mod sim;
pub mod slurm;
pub mod store;
pub mod sysinfo;
pub mod tagged;
