//! Learned policies and what every learner shares.
//!
//! - [`episode`]: the one training-episode collector: it runs the world's
//!   rules ([`crate::model::World`]) and asks the learner only for moves;
//! - [`encoder`]: the discounted-history encoding of a robot's own path,
//!   through the [`crate::nn::Mlp`] API (forward and backward);
//! - [`weights`]: the trained-policy artefact any learner writes and
//!   `rmures eval` loads;
//! - [`training`]: the learning log and curve CSV;
//! - [`checks`]: the parameter checks every learner shares;
//! - [`replay`]: the seeded replay buffer of the off-policy learners;
//! - [`softmax_policy`]: per-robot softmax policies sampled at test time;
//! - [`greedy_policy`]: per-robot networks' greedy policy as a controller
//!   (what test-time exploration, `evaluation.epsilon`, wraps);
//! - [`distribution`]: categorical cost-to-go distributions (support, C51
//!   projection, Bellman target) for the distributional learners;
//! - [`vdn`]: V2DN and VDN (value decomposition, paper Algorithm 1);
//! - [`ce_pg`]: CE-PG (REINFORCE with a cross-entropy dispersion term);
//! - [`msac_searcher`]: mSAC-Searcher (decentralised soft actor-critic);
//! - [`categorical`]: the categorical (C51) cost-to-go learner shared by
//!   [`pd_fac`] (PD-FAC: the robots' distributions mixed) and
//!   [`drl_searcher`] (DRL-Searcher: independent learners, recency penalty).

pub mod categorical;
pub mod ce_pg;
pub mod checks;
pub mod distribution;
pub mod drl_searcher;
pub mod encoder;
pub mod episode;
pub mod greedy_policy;
pub mod msac_searcher;
pub mod pd_fac;
pub mod replay;
pub mod softmax_policy;
#[cfg(test)]
pub(crate) mod test_util;
pub mod training;
pub mod vdn;
pub mod weights;
