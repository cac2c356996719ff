//! The experiment file's schema: what a user may write, exactly.
//!
//! These are the raw serde types (stage one of two): every struct denies
//! unknown fields, every choice is a [`Tagged`] enum, every number checks its
//! range while parsing, so the YAML parser can point at the line of a mistake.
//! Cross-field rules (labels in the graph, list lengths, paths that follow
//! edges) are checked in stage two, [`crate::config::validate`].
//! Defaults live in one place, the `Default` impls below; docs/yaml.md lists them.

use super::values::{bounded, Horizon, InExecution, PerRobot, Probability};
use crate::algo::AlgorithmSpec;
use crate::graph::GraphFile;
use crate::impl_tagged_deserialize;
use crate::label::Label;
use crate::model::{CaptureRule, FailedRobots};
use crate::tagged::{single_entry, Tagged};
use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

/// Most robots in one team (alive sets are 64-bit masks).
pub const MAX_ROBOTS: u64 = 64;
/// Most targets in one episode.
pub const MAX_TARGETS: u64 = 100_000;
/// Most Monte Carlo runs per cell.
pub const MAX_RUNS: u64 = 1_000_000_000;

/// One experiment file.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawExperiment {
    /// A name for the output directory and tables (default: the file's stem).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The master seed every random stream derives from (default 0).
    #[serde(default)]
    pub seed: u64,
    /// The graph: a built-in name, a path, inline nodes/edges or a generator.
    pub graph: GraphSpec,
    /// The team.
    pub robots: RobotsSpec,
    /// The target(s): motion, start distribution, count.
    #[serde(default)]
    pub target: TargetSpec,
    /// The failure model.
    #[serde(default)]
    pub failure: FailureSpec,
    /// The capture rule (default `node`).
    #[serde(default)]
    pub capture: CaptureRule,
    /// `t_max`: steps, or a multiple of the node count (default `2n`).
    #[serde(default)]
    pub horizon: Horizon,
    /// The algorithm that decides the robots' moves.
    pub algorithm: AlgorithmSpec,
    /// How results are measured.
    #[serde(default)]
    pub evaluation: EvaluationSpec,
    /// Dotted keys to lists of values; the run is their cross product.
    #[serde(default, skip_serializing_if = "Sweep::is_empty")]
    pub sweep: Sweep,
}

/// Where the graph comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum GraphSpec {
    /// A built-in graph (`museum`, `office`, `fig4_toy`, `fig3_corridor`) or a path
    /// to a graph YAML file or an edge-list `.csv`.
    Name(String),
    /// A map: inline nodes/edges, or `grid`, `line`, `file`, `csv`.
    Map(Box<GraphMap>),
}

/// The map form of `graph:`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraphMap {
    /// Inline graph: a name for it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Inline graph: a description.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Inline graph: its provenance.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// The depot (default start node); also overrides a file's depot.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depot: Option<Label>,
    /// Inline graph: node labels.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nodes: Option<Vec<Label>>,
    /// Inline graph: undirected edges as label pairs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub edges: Option<Vec<[Label; 2]>>,
    /// Generator: a `width x height` 4-connected grid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<GridSpec>,
    /// Generator: a path graph.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub line: Option<LineSpec>,
    /// A graph YAML file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    /// An edge-list CSV file (`u,v` per row, optional header).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub csv: Option<String>,
}

impl GraphMap {
    /// The inline part as a graph file, if `edges` is given.
    pub fn inline(&self) -> Option<GraphFile> {
        self.edges.as_ref().map(|edges| GraphFile {
            name: self.name.clone(),
            description: self.description.clone(),
            source: self.source.clone(),
            depot: self.depot.clone(),
            nodes: self.nodes.clone(),
            edges: edges.clone(),
        })
    }
}

/// `grid: {width, height}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
}

/// `line: {length}`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineSpec {
    /// Number of nodes.
    pub length: usize,
}

impl Serialize for GraphSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            GraphSpec::Name(n) => s.serialize_str(n),
            GraphSpec::Map(m) => m.serialize(s),
        }
    }
}

struct GraphSpecVisitor;
impl<'de> Visitor<'de> for GraphSpecVisitor {
    type Value = GraphSpec;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a graph name (museum, office, fig4_toy, fig3_corridor), a path, {nodes: [...], edges: [...]}, {grid: {width, height}}, {line: {length}}, {file: PATH} or {csv: PATH}")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<GraphSpec, E> {
        if v.trim().is_empty() {
            return Err(E::custom("the graph name is empty"));
        }
        Ok(GraphSpec::Name(v.to_string()))
    }
    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<GraphSpec, A::Error> {
        let m = GraphMap::deserialize(de::value::MapAccessDeserializer::new(map))?;
        let sources = [
            m.edges.is_some(),
            m.grid.is_some(),
            m.line.is_some(),
            m.file.is_some(),
            m.csv.is_some(),
        ];
        match sources.iter().filter(|&&b| b).count() {
            1 => {}
            0 if m.nodes.is_some() => return Err(de::Error::missing_field("edges")),
            0 => {
                return Err(de::Error::custom(
                    "graph map needs one of `edges` (with `nodes`), `grid`, `line`, `file`, `csv`",
                ))
            }
            _ => {
                return Err(de::Error::custom(
                    "graph map takes only one of `edges`, `grid`, `line`, `file`, `csv`",
                ))
            }
        }
        if m.edges.is_none()
            && (m.nodes.is_some()
                || m.name.is_some()
                || m.description.is_some()
                || m.source.is_some())
        {
            return Err(de::Error::custom("`nodes`, `name`, `description` and `source` belong to an inline graph (with `edges`)"));
        }
        Ok(GraphSpec::Map(Box::new(m)))
    }
}

impl<'de> Deserialize<'de> for GraphSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(GraphSpecVisitor)
    }
}

/// The team: size and start nodes.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotsSpec {
    /// Number of robots `N` (1..=64).
    #[serde(deserialize_with = "robot_count")]
    pub count: usize,
    /// One start label for all, or one per robot (default: the graph's depot).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start: Option<StartNodes>,
}

fn robot_count<'de, D: Deserializer<'de>>(d: D) -> Result<usize, D::Error> {
    bounded(d, "robots.count", 1, MAX_ROBOTS).map(|v| v as usize)
}

/// `robots.start`: one label for every robot or a list with one per robot.
#[derive(Debug, Clone, PartialEq)]
pub enum StartNodes {
    /// Every robot starts here.
    All(Label),
    /// Robot `i` starts at entry `i`.
    Each(Vec<Label>),
}

impl Serialize for StartNodes {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            StartNodes::All(l) => l.serialize(s),
            StartNodes::Each(v) => v.serialize(s),
        }
    }
}

struct StartNodesVisitor;
impl<'de> Visitor<'de> for StartNodesVisitor {
    type Value = StartNodes;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a node label, or a list with one node label per robot")
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<StartNodes, E> {
        Ok(StartNodes::All(Label::int(v)))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<StartNodes, E> {
        self.visit_i64(v as i64)
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<StartNodes, E> {
        if v.is_empty() {
            return Err(E::custom("a node label may not be empty"));
        }
        Ok(StartNodes::All(Label::text(v)))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<StartNodes, A::Error> {
        let mut v = Vec::new();
        while let Some(l) = seq.next_element::<Label>()? {
            v.push(l);
        }
        if v.is_empty() {
            return Err(de::Error::custom("robots.start is an empty list"));
        }
        Ok(StartNodes::Each(v))
    }
}

impl<'de> Deserialize<'de> for StartNodes {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(StartNodesVisitor)
    }
}

/// The target(s).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    /// How the target moves (default `random_walk`).
    #[serde(default)]
    pub motion: MotionSpec,
    /// Where it starts (default `uniform_excluding_depot_neighbourhood`).
    #[serde(default)]
    pub start: StartSpec,
    /// Where it starts in the learners' training episodes (default: `start`);
    /// evaluation, exact and Monte Carlo, always uses `start`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub training_start: Option<StartSpec>,
    /// Number of independent targets `K` (default 1).
    #[serde(default = "one", deserialize_with = "target_count")]
    pub count: usize,
}

fn one() -> usize {
    1
}

fn target_count<'de, D: Deserializer<'de>>(d: D) -> Result<usize, D::Error> {
    bounded(d, "target.count", 1, MAX_TARGETS).map(|v| v as usize)
}

impl Default for TargetSpec {
    fn default() -> Self {
        TargetSpec {
            motion: MotionSpec::default(),
            start: StartSpec::default(),
            training_start: None,
            count: 1,
        }
    }
}

/// An ordered label-keyed map that rejects duplicate keys.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelMap<V>(pub Vec<(Label, V)>);

impl<V: Serialize> Serialize for LabelMap<V> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

struct LabelMapVisitor<V>(std::marker::PhantomData<V>);
impl<'de, V: Deserialize<'de>> Visitor<'de> for LabelMapVisitor<V> {
    type Value = LabelMap<V>;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a map from node labels to values")
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<LabelMap<V>, A::Error> {
        let mut out: Vec<(Label, V)> = Vec::new();
        while let Some(k) = map.next_key::<Label>()? {
            if out.iter().any(|(l, _)| *l == k) {
                return Err(de::Error::custom(format!("node {k} is listed twice")));
            }
            let v = map.next_value()?;
            out.push((k, v));
        }
        if out.is_empty() {
            return Err(de::Error::custom("the map is empty"));
        }
        Ok(LabelMap(out))
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for LabelMap<V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_map(LabelMapVisitor(std::marker::PhantomData))
    }
}

/// `target.motion`.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum MotionSpec {
    /// Uniform over the neighbours and staying (the paper's protocol).
    #[default]
    RandomWalk,
    /// The target never moves.
    Stationary,
    /// Moves to the closed-neighbourhood node farthest from the nearest functioning robot.
    ReactiveAdversarial,
    /// An explicit row-stochastic matrix over the graph's edges: `{u: {v: p}}`.
    Matrix(LabelMap<LabelMap<f64>>),
}

impl Tagged for MotionSpec {
    const WHAT: &'static str = "a target motion";
    const NAMES: &'static [&'static str] = &[
        "random_walk",
        "stationary",
        "reactive_adversarial",
        "matrix",
    ];
    fn from_name(name: &str) -> Option<Self> {
        match name {
            "random_walk" => Some(MotionSpec::RandomWalk),
            "stationary" => Some(MotionSpec::Stationary),
            "reactive_adversarial" => Some(MotionSpec::ReactiveAdversarial),
            _ => None,
        }
    }
    fn from_entry<'de, A: MapAccess<'de>>(name: &str, map: &mut A) -> Result<Self, A::Error> {
        match name {
            "matrix" => Ok(MotionSpec::Matrix(map.next_value()?)),
            other => {
                map.next_value::<Option<serde::de::IgnoredAny>>()?;
                Self::from_name(other).ok_or_else(|| de::Error::unknown_variant(other, Self::NAMES))
            }
        }
    }
}
impl_tagged_deserialize!(MotionSpec);

impl Serialize for MotionSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            MotionSpec::RandomWalk => s.serialize_str("random_walk"),
            MotionSpec::Stationary => s.serialize_str("stationary"),
            MotionSpec::ReactiveAdversarial => s.serialize_str("reactive_adversarial"),
            MotionSpec::Matrix(m) => single_entry(s, "matrix", m),
        }
    }
}

/// `target.start`.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum StartSpec {
    /// Uniform over nodes that are neither a robot's start node nor adjacent to one.
    #[default]
    UniformExcludingDepotNeighbourhood,
    /// Uniform over all nodes.
    Uniform,
    /// Always this node.
    Node(Label),
    /// Explicit probabilities (must sum to 1 within 1e-9).
    Weights(LabelMap<f64>),
    /// Uniform over the listed nodes.
    UniformOver(Vec<Label>),
}

impl Tagged for StartSpec {
    const WHAT: &'static str = "a target start distribution";
    const NAMES: &'static [&'static str] = &[
        "uniform_excluding_depot_neighbourhood",
        "uniform",
        "node",
        "weights",
        "uniform_over",
    ];
    fn from_name(name: &str) -> Option<Self> {
        match name {
            "uniform_excluding_depot_neighbourhood" => {
                Some(StartSpec::UniformExcludingDepotNeighbourhood)
            }
            "uniform" => Some(StartSpec::Uniform),
            _ => None,
        }
    }
    fn from_entry<'de, A: MapAccess<'de>>(name: &str, map: &mut A) -> Result<Self, A::Error> {
        match name {
            "node" => Ok(StartSpec::Node(map.next_value()?)),
            "weights" => Ok(StartSpec::Weights(map.next_value()?)),
            "uniform_over" => {
                let v: Vec<Label> = map.next_value()?;
                if v.is_empty() {
                    return Err(de::Error::custom("uniform_over needs at least one node"));
                }
                Ok(StartSpec::UniformOver(v))
            }
            other => {
                map.next_value::<Option<serde::de::IgnoredAny>>()?;
                Self::from_name(other).ok_or_else(|| de::Error::unknown_variant(other, Self::NAMES))
            }
        }
    }
}
impl_tagged_deserialize!(StartSpec);

impl Serialize for StartSpec {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            StartSpec::UniformExcludingDepotNeighbourhood => {
                s.serialize_str("uniform_excluding_depot_neighbourhood")
            }
            StartSpec::Uniform => s.serialize_str("uniform"),
            StartSpec::Node(l) => single_entry(s, "node", l),
            StartSpec::Weights(w) => single_entry(s, "weights", w),
            StartSpec::UniformOver(v) => single_entry(s, "uniform_over", v),
        }
    }
}

/// The failure model.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FailureSpec {
    /// Probability that a robot is out before deployment (one, or one per robot).
    #[serde(default)]
    pub predeployment: PerRobot,
    /// Per-step failure probability (one, or one per robot), or `{schedule: [steps]}`.
    #[serde(default)]
    pub in_execution: InExecution,
    /// What a failed robot does (default `withdraw`).
    #[serde(default)]
    pub failed_robots: FailedRobots,
}

/// How results are measured.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluationSpec {
    /// Monte Carlo episodes per cell (default 1000, the paper's protocol).
    #[serde(default = "default_runs", deserialize_with = "run_count")]
    pub runs: u64,
    /// Exact evaluation: `true` requires it, `false` skips it, absent computes
    /// it whenever the policy is deterministic.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exact: Option<bool>,
    /// Memory budget in MiB of exact evaluation and of the planners' tables
    /// (default [`crate::exact::DEFAULT_MEMORY_BUDGET_MIB`]): beyond it exact
    /// evaluation is skipped with a reason (`exact_skipped`) and a planner
    /// switches to its cheaper mode or stops with a clear error.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "memory_budget"
    )]
    pub memory_budget_mib: Option<u64>,
    /// Test-time exploration: each functioning robot replaces its policy's
    /// move by a uniform legal move with this probability (default 0; the
    /// authors' evaluation script uses 0.1). Monte Carlo only.
    #[serde(default, skip_serializing_if = "is_zero_probability")]
    pub epsilon: Probability,
}

fn is_zero_probability(p: &Probability) -> bool {
    p.get() == 0.0
}

impl EvaluationSpec {
    /// The memory budget in MiB, the default if unset.
    pub fn memory_budget_mib(&self) -> u64 {
        self.memory_budget_mib
            .unwrap_or(crate::exact::DEFAULT_MEMORY_BUDGET_MIB)
    }
}

/// The largest `evaluation.memory_budget_mib`: 1 TiB.
pub const MAX_MEMORY_BUDGET_MIB: u64 = 1 << 20;

fn memory_budget<'de, D: Deserializer<'de>>(d: D) -> Result<Option<u64>, D::Error> {
    bounded(d, "evaluation.memory_budget_mib", 1, MAX_MEMORY_BUDGET_MIB).map(Some)
}

fn default_runs() -> u64 {
    1000
}

fn run_count<'de, D: Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
    bounded(d, "evaluation.runs", 1, MAX_RUNS)
}

impl Default for EvaluationSpec {
    fn default() -> Self {
        EvaluationSpec {
            runs: default_runs(),
            exact: None,
            memory_budget_mib: None,
            epsilon: Probability::default(),
        }
    }
}

/// The sweep: dotted keys, in file order, each with its list of values.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sweep(pub Vec<(String, Vec<serde_yaml::Value>)>);

impl Sweep {
    /// True if there is nothing to sweep.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Serialize for Sweep {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

struct SweepVisitor;
impl<'de> Visitor<'de> for SweepVisitor {
    type Value = Sweep;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a map from dotted keys (such as `robots.count`) to lists of values")
    }
    fn visit_unit<E: de::Error>(self) -> Result<Sweep, E> {
        Ok(Sweep::default())
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Sweep, A::Error> {
        let mut out: Vec<(String, Vec<serde_yaml::Value>)> = Vec::new();
        while let Some(k) = map.next_key::<String>()? {
            if out.iter().any(|(e, _)| *e == k) {
                return Err(de::Error::custom(format!(
                    "sweep key `{k}` is listed twice"
                )));
            }
            if k.is_empty() || k.split('.').any(str::is_empty) {
                return Err(de::Error::custom(format!(
                    "sweep key `{k}` is not a dotted key such as `robots.count`"
                )));
            }
            if k == "sweep" || k.starts_with("sweep.") {
                return Err(de::Error::custom("a sweep cannot sweep `sweep`"));
            }
            let v: Vec<serde_yaml::Value> = map.next_value().map_err(|e: A::Error| {
                de::Error::custom(format!("sweep `{k}` must be a list of values: {e}"))
            })?;
            if v.is_empty() {
                return Err(de::Error::custom(format!(
                    "sweep `{k}` has an empty list: give at least one value"
                )));
            }
            check_joint(&k, &v).map_err(de::Error::custom)?;
            out.push((k, v));
        }
        Ok(Sweep(out))
    }
}

/// A joint sweep key (`a+b`, keys varied together): distinct keys, none of
/// them `sweep`, and every value a list with one entry per key.
fn check_joint(k: &str, values: &[serde_yaml::Value]) -> Result<(), String> {
    use crate::config::overrides::JOINT;
    if !k.contains(JOINT) {
        return Ok(());
    }
    let keys: Vec<&str> = k.split(JOINT).collect();
    for (i, key) in keys.iter().enumerate() {
        if key.is_empty() || key.split('.').any(str::is_empty) {
            return Err(format!(
                "sweep `{k}`: `{key}` is not a dotted key (a joint key is `a.b+c.d`)"
            ));
        }
        if *key == "sweep" || key.starts_with("sweep.") {
            return Err("a sweep cannot sweep `sweep`".into());
        }
        if keys[..i].contains(key) {
            return Err(format!("sweep `{k}`: `{key}` is listed twice"));
        }
    }
    for (i, v) in values.iter().enumerate() {
        match v {
            serde_yaml::Value::Sequence(items) if items.len() == keys.len() => {}
            _ => {
                return Err(format!(
                    "sweep `{k}`: value {i} must be a list of {} values, one per key ({}), got {}",
                    keys.len(),
                    keys.join(", "),
                    crate::config::overrides::compact(v)
                ))
            }
        }
    }
    Ok(())
}

impl<'de> Deserialize<'de> for Sweep {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(SweepVisitor)
    }
}
