//! The one table of algorithms: YAML name, parameter type, constructor.
//!
//! `algorithm:` in an experiment file is an [`AlgorithmSpec`]: a name, as a
//! bare word (`algorithm: fhpe`, every parameter at its default) or a one-key
//! map (`algorithm: {v2dn: {epochs: 5000}}`). The [`algorithms!`] table below
//! generates the enum, its parsing (with file/line errors for unknown names
//! and bad parameters), its serialisation, its names and its constructor, so
//! adding an algorithm is one file plus one row here. A row marked `required`
//! has no default parameters (the bare name is refused).

use super::learners::categorical::CategoricalLearner;
use super::learners::ce_pg::{CePg, CePgParams};
use super::learners::drl_searcher::DrlSearcherParams;
use super::learners::msac_searcher::{MsacParams, MsacSearcher};
use super::learners::pd_fac::PdFacParams;
use super::learners::vdn::{LearnerAlgorithm, LearnerParams};
use super::planners::adaptive::AdaptivePlannerAlgorithm;
use super::planners::fhpe::{Fhpe, FhpeParams};
use super::planners::milp::{MilpAlgorithm, MilpParams};
use super::planners::optimal_paths::{OptimalPaths, OptimalPathsParams};
use super::planners::resilient::{ResilientPlanner, ResilientPlannerParams};
use super::{Algorithm, FixedPathsAlgorithm, FixedPathsParams, ParamProblems};
use super::{RandomWalkAlgorithm, RandomWalkParams};
use crate::impl_tagged_deserialize;
use crate::model::Scenario;
use crate::tagged::{params_or_default, single_entry, Tagged};
use serde::de::MapAccess;
use serde::{Serialize, Serializer};

/// Generates [`AlgorithmSpec`] from rows `Variant("name", Params, default | required) => constructor`.
macro_rules! algorithms {
    ($( $(#[$doc:meta])* $variant:ident($name:literal, $params:ty, $dflt:ident) => $build:expr; )*) => {
        /// `algorithm:` in an experiment file: one variant per registered algorithm.
        #[derive(Debug, Clone, PartialEq)]
        pub enum AlgorithmSpec {
            $( $(#[$doc])* $variant($params), )*
        }

        impl AlgorithmSpec {
            /// Every registered name, in table order.
            pub const NAMES: &'static [&'static str] = &[$($name),*];

            /// The algorithm's name as the YAML and results.json write it.
            pub fn name(&self) -> &'static str {
                match self {
                    $( AlgorithmSpec::$variant(_) => $name, )*
                }
            }

            /// The algorithm this entry describes.
            pub fn build(&self) -> Box<dyn Algorithm> {
                match self {
                    $( AlgorithmSpec::$variant(p) => {
                        let make: fn(&$params) -> Box<dyn Algorithm> = $build;
                        make(p)
                    } )*
                }
            }
        }

        impl Tagged for AlgorithmSpec {
            const WHAT: &'static str = "an algorithm";
            const NAMES: &'static [&'static str] = AlgorithmSpec::NAMES;
            fn from_name(name: &str) -> Option<Self> {
                match name {
                    $( $name => algorithms!(@bare $dflt, $variant, $params), )*
                    _ => None,
                }
            }
            fn from_entry<'de, A: MapAccess<'de>>(name: &str, map: &mut A) -> Result<Self, A::Error> {
                Ok(match name {
                    $( $name => AlgorithmSpec::$variant(algorithms!(@entry $dflt, map)), )*
                    other => return Err(serde::de::Error::unknown_variant(other, Self::NAMES)),
                })
            }
        }

        impl Serialize for AlgorithmSpec {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                match self {
                    $( AlgorithmSpec::$variant(p) => single_entry(s, $name, p), )*
                }
            }
        }
    };
    (@bare default, $variant:ident, $params:ty) => { Some(AlgorithmSpec::$variant(<$params>::default())) };
    (@bare required, $variant:ident, $params:ty) => { None };
    (@entry default, $map:ident) => { params_or_default($map)? };
    (@entry required, $map:ident) => { $map.next_value()? };
}

algorithms! {
    /// Given paths, one per robot, from `t = 0`.
    FixedPaths("fixed_paths", FixedPathsParams, required) => |p| Box::new(FixedPathsAlgorithm(p.clone()));
    /// Searchers that move uniformly at random.
    RandomWalk("random_walk", RandomWalkParams, default) => |p| Box::new(RandomWalkAlgorithm(p.clone()));
    /// Finite-horizon path enumeration with sequential allocation (Hollinger et al. 2009).
    Fhpe("fhpe", FhpeParams, default) => |p| Box::new(Fhpe(p.clone()));
    /// Receding-horizon MILP planner (Asfora et al. 2020), HiGHS.
    Milp("milp", MilpParams, default) => |p| Box::new(MilpAlgorithm(p.clone()));
    /// The best joint fixed-path plan by exhaustive enumeration (tiny instances).
    OptimalPaths("optimal_paths", OptimalPathsParams, default) => |p| Box::new(OptimalPaths(p.clone()));
    /// Fixed paths optimised against the exact failure-aware `E[T]`.
    ResilientPlanner("resilient_planner", ResilientPlannerParams, default) => |p| Box::new(ResilientPlanner(p.clone()));
    /// `resilient_planner`'s paths, re-planned for the survivors when a failure is seen.
    AdaptivePlanner("adaptive_planner", ResilientPlannerParams, default) => |p| Box::new(AdaptivePlannerAlgorithm(p.clone()));
    /// V2DN: value decomposition with log-sum-exp mixing (the paper's method).
    V2dn("v2dn", LearnerParams, default) => |p| Box::new(LearnerAlgorithm { params: p.clone(), v2dn: true });
    /// VDN: value decomposition with sum mixing.
    Vdn("vdn", LearnerParams, default) => |p| Box::new(LearnerAlgorithm { params: p.clone(), v2dn: false });
    /// CE-PG: REINFORCE with a cross-entropy dispersion term (Guo et al. 2023).
    CePg("ce_pg", CePgParams, default) => |p| Box::new(CePg(p.clone()));
    /// mSAC-Searcher: decentralised soft actor-critic with additive critics (Pu et al. 2021).
    MsacSearcher("msac_searcher", MsacParams, default) => |p| Box::new(MsacSearcher(p.clone()));
    /// PD-FAC: distributional value factorisation, mixture of categorical cost-to-go (Sheng et al. 2022).
    PdFac("pd_fac", PdFacParams, default) => |p| Box::new(CategoricalLearner(p.clone()));
    /// DRL-Searcher: independent categorical learners with a recency penalty (Guo et al. 2023).
    DrlSearcher("drl_searcher", DrlSearcherParams, default) => |p| Box::new(CategoricalLearner(p.clone()));
}
impl_tagged_deserialize!(AlgorithmSpec);

impl AlgorithmSpec {
    /// The parameter checks that need no scenario: every problem, with its key path.
    pub fn check_params(&self) -> Vec<(String, String)> {
        let algo = self.build();
        let mut problems = ParamProblems::new(self.name());
        algo.check_params(&mut problems);
        problems.into_vec()
    }
    /// The parameter checks against a scenario: every problem, with its key path.
    pub fn check_scenario(&self, s: &Scenario) -> Vec<(String, String)> {
        let algo = self.build();
        let mut problems = ParamProblems::new(self.name());
        algo.check_scenario(s, &mut problems);
        problems.into_vec()
    }
}
