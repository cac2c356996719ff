//! `drl_searcher`: DRL-Searcher (Guo, Peng, Cao, Jin, TNNLS 2023;
//! baselines.md section 5): independent per-robot categorical (C51)
//! learners with double-DQN targets and no mixing, on PD-FAC's support for
//! parity, with the recency penalty for implicit coordination (a switch,
//! on by default). The learner itself is [`super::categorical`]'s; this file
//! is what makes it DRL-Searcher.

use super::categorical::{CategoricalLearner, CategoricalParams, Kind, Mixing};

/// DRL-Searcher's place in [`super::categorical`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DrlSearcherKind;

impl Kind for DrlSearcherKind {
    const NAME: &'static str = "drl_searcher";
    const MIXING: Mixing = Mixing::Independent;
    const RECENCY: bool = true;
    const REPLAY: usize = 1_000;
}

/// Parameters of `drl_searcher`.
pub type DrlSearcherParams = CategoricalParams<DrlSearcherKind>;
/// The `drl_searcher` algorithm.
pub type DrlSearcher = CategoricalLearner<DrlSearcherKind>;
