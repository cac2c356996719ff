//! `pd_fac`: PD-FAC (Sheng, Guo, Yau, Zhou, RA-L 2022; baselines.md section
//! 4), distributional value factorisation: each robot predicts a categorical
//! distribution of the cost-to-go (51 atoms on `[1, 2n]`), the team's is
//! their mixture, trained by the C51 cross-entropy with double-DQN targets,
//! replay and Polyak target networks; robots act on the least expected
//! cost-to-go. The learner itself is [`super::categorical`]'s; this file is
//! what makes it PD-FAC.

use super::categorical::{CategoricalLearner, CategoricalParams, Kind, Mixing};

/// PD-FAC's place in [`super::categorical`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PdFacKind;

impl Kind for PdFacKind {
    const NAME: &'static str = "pd_fac";
    const MIXING: Mixing = Mixing::Mixture;
    const RECENCY: bool = false;
    const REPLAY: usize = 100_000;
}

/// Parameters of `pd_fac`.
pub type PdFacParams = CategoricalParams<PdFacKind>;
/// The `pd_fac` algorithm.
pub type PdFac = CategoricalLearner<PdFacKind>;
