//! Integration tests of the experiment engine, one binary with themed modules:
//! the rules of semantics.md one by one, exact evaluation against Monte Carlo
//! and against brute-force enumeration, determinism, sweeps and overrides,
//! bad input, the CLI, and the examples in docs/.

mod bad_input;
mod brute_force;
mod cli;
mod common;
mod determinism;
mod docs_examples;
mod exact_vs_mc;
mod hostile;
mod interrupt;
mod mutations;
mod reproduce;
mod resume;
mod rules;
mod slurm_scripts;
mod sweeps;
