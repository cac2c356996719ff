//! Deterministic centralised planners that replan from the team's history,
//! and the memo that makes evaluating them affordable.
//!
//! FHPE- and MILP-style planners decide the team's next moves from the
//! positions seen so far (a failed robot's position stays frozen, which is
//! all they learn of a failure). Such a decision is a pure function of the
//! position history, so [`Memoized`] caches it under a 128-bit hash of the
//! history: episodes that share a history (every episode until its first
//! failure; every episode of one alive set under pre-deployment failures)
//! plan once. The cache only stores what the planner would compute anyway,
//! so results do not depend on which thread filled it.
//!
//! The cache is bounded by the run's memory budget
//! (`evaluation.memory_budget_mib`, [`SharedPlanners::with_memory_budget`]):
//! once its entries would take more, new decisions are computed and not
//! stored (slower, never different), so a long Monte Carlo run of many
//! distinct histories cannot run the machine out of memory.

use crate::graph::NodeId;
use crate::model::Scenario;
use crate::policy::{Controller, ControllerFactory};
use crate::rng::mix;
use rand_chacha::ChaCha8Rng;
use std::any::Any;
use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

/// A planner whose decision depends only on the team's position history.
pub trait HistoryPlanner: Send + Sync {
    /// The desired nodes of every robot at step `t = history.len()`, where
    /// `history[k]` holds every robot's node at time `k` (failed robots frozen).
    fn plan(&self, history: &[Vec<NodeId>]) -> Vec<NodeId>;
    /// Figures about the work done so far (solver calls, limits hit), for
    /// timings.json; `None` if there is nothing to say.
    fn stats(&self) -> Option<serde_json::Value> {
        None
    }
}

/// A cache of pure values computed once per key: a second caller of a key
/// being computed waits for it instead of computing it again, so the number
/// of computations does not depend on how threads interleave. The waiting
/// caller blocks its thread, so a computation must not use rayon itself (a
/// rayon worker blocked here could be the one the computation waits for).
pub struct OnceMap<K, V> {
    map: Mutex<HashMap<K, Arc<OnceLock<V>>>>,
}

impl<K: std::hash::Hash + Eq, V: Clone> OnceMap<K, V> {
    /// An empty map.
    pub fn new() -> Self {
        OnceMap {
            map: Mutex::new(HashMap::new()),
        }
    }
    /// The value of `key`, computed by `make` if nobody has; the flag says
    /// whether this call computed it.
    pub fn get_or_compute(&self, key: K, make: impl FnOnce() -> V) -> (V, bool) {
        self.get_or_compute_within(key, usize::MAX, make)
    }

    /// [`OnceMap::get_or_compute`], storing a new key only while the map
    /// holds fewer than `most` keys (beyond, `make` runs and its value is
    /// returned unstored).
    pub fn get_or_compute_within(
        &self,
        key: K,
        most: usize,
        make: impl FnOnce() -> V,
    ) -> (V, bool) {
        let slot = {
            let mut map = self.map.lock().expect("planner cache");
            match map.get(&key) {
                Some(slot) => slot.clone(),
                None if map.len() >= most => {
                    drop(map);
                    return (make(), true);
                }
                None => map.entry(key).or_default().clone(),
            }
        };
        let mut computed = false;
        let v = slot.get_or_init(|| {
            computed = true;
            make()
        });
        (v.clone(), computed)
    }
}

impl<K: std::hash::Hash + Eq, V: Clone> Default for OnceMap<K, V> {
    fn default() -> Self {
        Self::new()
    }
}

/// A 128-bit hash of a position history (what [`Memoized`] keys decisions on).
pub type HistoryKey = (u64, u64);

const KEY_SEED: HistoryKey = (0x243F_6A88_85A3_08D3, 0x1319_8A2E_0370_7344);

fn absorb(h: HistoryKey, positions: &[NodeId]) -> HistoryKey {
    let (mut a, mut b) = h;
    for &p in positions {
        a = mix(a ^ p as u64);
        b = mix(b.wrapping_add(0x632B_E59B_D9B4_E019) ^ (p as u64).rotate_left(17));
    }
    (mix(a ^ 0xFF), mix(b ^ 0xFE))
}

/// The key of a whole history (the same as [`Memoized`]'s incremental one).
pub fn history_key(history: &[Vec<NodeId>]) -> HistoryKey {
    history.iter().fold(KEY_SEED, |h, p| absorb(h, p))
}

/// A [`HistoryPlanner`] with a shared cache of its decisions.
pub struct Memoized<P> {
    planner: P,
    cache: OnceMap<(u32, u64, u64), Arc<[NodeId]>>,
    /// Most decisions stored (the memory budget over [`entry_bytes`]).
    most: usize,
    plans: AtomicU64,
    hits: AtomicU64,
}

/// Bytes one memoised decision of `robots` robots takes: its nodes, its
/// key and the map's and the shared slot's overhead.
pub fn entry_bytes(robots: usize) -> u64 {
    8 * robots as u64 + 112
}

impl<P: HistoryPlanner> Memoized<P> {
    /// Wraps a planner, with an unbounded cache.
    pub fn new(planner: P) -> Self {
        Self::bounded(planner, usize::MAX)
    }
    /// Wraps a planner, storing at most `most` decisions.
    pub fn bounded(planner: P, most: usize) -> Self {
        Memoized {
            planner,
            cache: OnceMap::new(),
            most,
            plans: AtomicU64::new(0),
            hits: AtomicU64::new(0),
        }
    }
    /// Most decisions this memo stores.
    pub fn capacity(&self) -> usize {
        self.most
    }
    /// How many decisions were planned (cache misses) and reused (hits).
    pub fn counts(&self) -> (u64, u64) {
        (
            self.plans.load(Ordering::Relaxed),
            self.hits.load(Ordering::Relaxed),
        )
    }
    /// The planner.
    pub fn planner(&self) -> &P {
        &self.planner
    }
}

/// Planners shared by the cells of one run (`runner::run`) that need the
/// same one.
///
/// A planner that ignores failures makes the same decisions for every
/// failure model, so cells that differ only in `rho` (a Table II row) can
/// share its decisions: the key must capture everything else the planner
/// depends on ([`failure_blind_key`]). Sharing saves time only: every cached
/// value is what the planner would compute anyway (except for a MILP solve
/// stopped by its time limit, which then serves every cell of the row
/// alike). A registry lives as long as its run, so runs never share.
///
/// It also carries the cell's memory budget for planners' tables
/// (`evaluation.memory_budget_mib`; [`SharedPlanners::memory_bytes`]).
#[derive(Clone)]
pub struct SharedPlanners(
    Arc<Mutex<HashMap<String, Arc<dyn Any + Send + Sync>>>>,
    /// The memory budget of planners' tables, in bytes.
    u64,
);

impl Default for SharedPlanners {
    fn default() -> Self {
        SharedPlanners(
            Arc::default(),
            crate::exact::DEFAULT_MEMORY_BUDGET_MIB << 20,
        )
    }
}

impl std::fmt::Debug for SharedPlanners {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.0.lock().map(|m| m.len()).unwrap_or(0);
        write!(
            f,
            "SharedPlanners({n} planners, budget {} MiB)",
            self.1 >> 20
        )
    }
}

impl SharedPlanners {
    /// The same registry with a memory budget of `bytes` for the tables of
    /// the planners made through it (and for any planner asking
    /// [`SharedPlanners::memory_bytes`]).
    pub fn with_memory_budget(&self, bytes: u64) -> Self {
        SharedPlanners(self.0.clone(), bytes)
    }

    /// The memory budget of a planner's tables, in bytes.
    pub fn memory_bytes(&self) -> u64 {
        self.1
    }

    /// The memoised planner registered under `key`, made by `make` on first
    /// use, with a memo of at most the budget's worth of decisions of
    /// `robots` robots (the budget of the cell that made it).
    pub fn shared<P: HistoryPlanner + 'static>(
        &self,
        key: String,
        robots: usize,
        make: impl FnOnce() -> P,
    ) -> Arc<Memoized<P>> {
        let mut reg = self.0.lock().expect("planner registry");
        if let Some(m) = reg
            .get(&key)
            .and_then(|a| a.clone().downcast::<Memoized<P>>().ok())
        {
            return m;
        }
        let most = (self.1 / entry_bytes(robots)).min(usize::MAX as u64) as usize;
        let m = Arc::new(Memoized::bounded(make(), most));
        reg.insert(key, m.clone());
        m
    }

    /// The value registered under `key`, made by `make` on first use (a
    /// trained model that several cells share). The registry is locked
    /// only to find the key's slot: cells that run at once make values of
    /// different keys at the same time, and a cell asking for a value that
    /// another is making waits for it (it is made once).
    pub fn shared_value<T: Send + Sync + 'static>(
        &self,
        key: String,
        make: impl FnOnce() -> T,
    ) -> Arc<T> {
        let slot = {
            let mut reg = self.0.lock().expect("planner registry");
            let any = reg
                .entry(key)
                .or_insert_with(|| -> Arc<dyn Any + Send + Sync> {
                    Arc::new(OnceLock::<Arc<T>>::new())
                });
            any.clone().downcast::<OnceLock<Arc<T>>>()
        };
        match slot {
            Ok(slot) => slot.get_or_init(|| Arc::new(make())).clone(),
            // a key registered with another type: not shared
            Err(_) => Arc::new(make()),
        }
    }
}

/// The [`SharedPlanners::shared`] key of a failure-ignoring planner or
/// learner: everything of the scenario but its failure model (graph, target
/// model, starts, capture rule, horizon) and its parameters.
pub fn failure_blind_key(name: &str, s: &Scenario, params: &impl std::fmt::Debug) -> String {
    let t = &s.target;
    // the target as its derived Debug wrote it before `training_start`
    // existed (so keys, and the streams learners draw from them, stay), with
    // the training start appended when there is one
    let mut target = format!(
        "TargetModel {{ start: {:?}, start_cdf: {:?}, motion: {:?}, count: {:?}, matrix_cdf: {:?} }}",
        t.start, t.start_cdf, t.motion, t.count, t.matrix_cdf
    );
    if let Some(ts) = &t.training_start {
        target += &format!(" training_start: {ts:?}");
    }
    format!(
        "{name}|{}|{:?}|{target}|{:?}|{:?}|{}|{params:?}",
        s.graph.name(),
        s.graph.edges(),
        s.starts,
        s.capture,
        s.t_max
    )
}

struct MemoController<'a, P> {
    memo: &'a Memoized<P>,
    history: Vec<Vec<NodeId>>,
    h: HistoryKey,
}

impl<P: HistoryPlanner> Controller for MemoController<'_, P> {
    fn step(&mut self, t: u32, positions: &[NodeId], next: &mut [NodeId]) {
        self.history.push(positions.to_vec());
        self.h = absorb(self.h, positions);
        let key = (t, self.h.0, self.h.1);
        let memo = self.memo;
        let (decision, computed) = memo
            .cache
            .get_or_compute_within(key, memo.most, || memo.planner.plan(&self.history).into());
        let counter = if computed { &memo.plans } else { &memo.hits };
        counter.fetch_add(1, Ordering::Relaxed);
        next.copy_from_slice(&decision);
    }
}

impl<P: HistoryPlanner> ControllerFactory for Memoized<P> {
    fn start(&self, _rng: ChaCha8Rng) -> Box<dyn Controller + '_> {
        Box::new(MemoController {
            memo: self,
            history: Vec::new(),
            h: KEY_SEED,
        })
    }
    fn is_deterministic(&self) -> bool {
        true
    }
    fn stats(&self) -> Option<serde_json::Value> {
        let (plans, hits) = self.counts();
        let mut m = serde_json::Map::new();
        m.insert("decisions_planned".into(), plans.into());
        m.insert("decisions_reused".into(), hits.into());
        if let Some(serde_json::Value::Object(inner)) = self.planner.stats() {
            m.extend(inner);
        }
        Some(m.into())
    }
}
