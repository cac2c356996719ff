//! The [`Algorithm`] trait every searcher implements, what it is given
//! ([`PrepareContext`]) and what it returns ([`Prepared`]: a policy for the
//! engine, figures for results.json, files for the run directory), and
//! [`ParamProblems`], how an algorithm reports bad parameters.

use crate::model::Scenario;
use crate::policy::Policy;

pub use super::planners::memo::SharedPlanners;

/// What an algorithm gets besides the scenario.
#[derive(Clone, Default)]
pub struct PrepareContext<'a> {
    /// The experiment's master seed.
    pub seed: u64,
    /// The cell's key (see [`crate::rng`]).
    pub cell_key: u64,
    /// Planners shared by the cells of this run ([`SharedPlanners`]).
    pub planners: SharedPlanners,
    /// Hears a learner's training progress, `(epochs done, epochs)`.
    pub progress: Option<&'a (dyn Fn(u64, u64) + Sync)>,
}

impl std::fmt::Debug for PrepareContext<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PrepareContext")
            .field("seed", &self.seed)
            .field("cell_key", &self.cell_key)
            .field("planners", &self.planners)
            .finish_non_exhaustive()
    }
}

impl PrepareContext<'_> {
    /// A learner's trained model `T`, trained by `train(key)` with `key` its
    /// training streams' coordinate, or reused.
    ///
    /// A learner that trains without failures (`failure_blind`) learns the
    /// same thing in every cell that differs only in its failure model (the
    /// cells of a Table II row, Table III's cells of one graph and team), so
    /// the paper trains one model per graph and team (baselines.md section
    /// 0): its key is then a hash of everything but the failure model and
    /// its parameters ([`super::planners::memo::failure_blind_key`]), and a
    /// run trains it once. Otherwise the key is the cell's own. Either way
    /// the model is a function of the seed and the key alone, so which cell
    /// trains it first changes nothing.
    pub fn trained<T: Send + Sync + 'static>(
        &self,
        name: &str,
        s: &Scenario,
        params: &impl std::fmt::Debug,
        failure_blind: bool,
        train: impl FnOnce(u64) -> T,
    ) -> std::sync::Arc<T> {
        if !failure_blind {
            return std::sync::Arc::new(train(self.cell_key));
        }
        let text = super::planners::memo::failure_blind_key(name, s, params);
        let key = crate::rng::cell_key(&text);
        self.planners
            .shared_value(format!("trained|{}|{text}", self.seed), || train(key))
    }
}

/// Tells a progress listener, if any, that `done` of `total` epochs are
/// done; only every [`PROGRESS_EVERY`] epochs and at the end, so the
/// listener costs nothing measurable.
#[inline]
pub fn report_epochs(progress: Option<&(dyn Fn(u64, u64) + Sync)>, done: u64, total: u64) {
    if let Some(f) = progress {
        if done % PROGRESS_EVERY == 0 || done == total {
            f(done, total);
        }
    }
}

/// How often (in epochs) learners report their training progress.
pub const PROGRESS_EVERY: u64 = 100;

/// A file an algorithm wants written beside results.json (learning curves, weights).
#[derive(Debug, Clone)]
pub struct Artifact {
    /// File name inside the output directory.
    pub file_name: String,
    /// Contents.
    pub contents: Vec<u8>,
}

/// What [`Algorithm::prepare`] returns.
pub struct Prepared {
    /// The policy to evaluate.
    pub policy: Policy,
    /// Extra figures for the cell's entry in results.json (no timings here).
    pub extras: serde_json::Map<String, serde_json::Value>,
    /// Extra files.
    pub artifacts: Vec<Artifact>,
    /// Fixed paths to evaluate exactly in place of a stochastic `policy`
    /// (a policy learner's greedy paths): the cell's `exact_*` figures are
    /// then those of these paths, while Monte Carlo samples `policy`.
    pub exact_stand_in: Option<Vec<Vec<crate::graph::NodeId>>>,
}

/// A searcher: from a scenario to a policy.
pub trait Algorithm: Send + Sync {
    /// Name in results.json (`fixed_paths`, `random_walk`, ...).
    fn name(&self) -> &'static str;
    /// Checks the parameters on their own (ranges, combinations); called
    /// once, when the experiment is loaded, together with every other check.
    fn check_params(&self, _problems: &mut ParamProblems) {}
    /// Checks the parameters against the scenario (team size, graph,
    /// failure model); called once, when the cell's scenario is built.
    fn check_scenario(&self, _scenario: &Scenario, _problems: &mut ParamProblems) {}
    /// True if its policy is stochastic whatever it learns (so
    /// `evaluation.exact: true` is refused when the file is read, not after
    /// the cells before it have run).
    fn stochastic(&self) -> bool {
        false
    }
    /// Trains or plans; returns the policy. The checks above have passed.
    fn prepare(&self, scenario: &Scenario, ctx: &PrepareContext) -> anyhow::Result<Prepared>;
}

/// Problems with one algorithm's parameters, each with its key path
/// (`algorithm.v2dn.learning_rate`), collected so that the loader reports
/// them together with every other problem of the file.
#[derive(Debug, Clone)]
pub struct ParamProblems {
    name: &'static str,
    list: Vec<(String, String)>,
}

impl ParamProblems {
    /// No problems yet, for algorithm `name`.
    pub fn new(name: &'static str) -> Self {
        ParamProblems {
            name,
            list: Vec::new(),
        }
    }
    /// A problem with parameter `key` (`""`: with the algorithm as a whole).
    pub fn push(&mut self, key: &str, message: impl Into<String>) {
        let path = if key.is_empty() {
            format!("algorithm.{}", self.name)
        } else {
            format!("algorithm.{}.{key}", self.name)
        };
        self.list.push((path, message.into()));
    }
    /// `key` must satisfy `ok`; else `message` is its problem.
    pub fn require(&mut self, ok: bool, key: &str, message: impl FnOnce() -> String) {
        if !ok {
            self.push(key, message());
        }
    }
    /// `key` must be finite and `> 0`.
    pub fn positive(&mut self, key: &str, v: f64) {
        self.require(v > 0.0 && v.is_finite(), key, || {
            format!("must be > 0, got {v}")
        });
    }
    /// `key` must be finite and `>= 0`.
    pub fn non_negative(&mut self, key: &str, v: f64) {
        self.require(v >= 0.0 && v.is_finite(), key, || {
            format!("must be >= 0, got {v}")
        });
    }
    /// `key` must lie in `[lo, hi]`.
    pub fn within(&mut self, key: &str, v: f64, lo: f64, hi: f64) {
        self.require((lo..=hi).contains(&v), key, || {
            format!("must be in [{lo}, {hi}], got {v}")
        });
    }
    /// `key` must be at least `min`.
    pub fn at_least(&mut self, key: &str, v: u64, min: u64) {
        self.require(v >= min, key, || format!("must be at least {min}, got {v}"));
    }
    /// The algorithm's name.
    pub fn algorithm(&self) -> &'static str {
        self.name
    }
    /// True if nothing is wrong.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }
    /// `(key path, message)` of every problem, in the order found.
    pub fn into_vec(self) -> Vec<(String, String)> {
        self.list
    }
}
