//! From cells to what the figures draw: each cell's setting (failure model,
//! graph, team size, ρ), its series (the algorithm, plus whatever sweep value
//! tells its variants apart), its value, and the aggregation of seeds.
//!
//! Cells with the same series and setting but different seeds are one point:
//! their mean, with the min-max over the seeds; a single Monte Carlo cell
//! gets its 95 % interval, a single exact one none. The paper's place of a
//! cell comes from [`crate::paper::place`], so a figure overlays exactly the
//! published figures that `rmures compare` puts beside it.

use super::load::{Cell, Run};
use crate::paper::{self, Key, Table};
use std::collections::{BTreeMap, BTreeSet};

/// ρ as an integer key (millionths), so settings can be ordered and compared.
pub type RhoKey = i64;

/// ρ to its key.
pub fn rho_key(rho: f64) -> RhoKey {
    (rho * 1e6).round() as RhoKey
}

/// A key back to ρ.
pub fn rho_of(k: RhoKey) -> f64 {
    k as f64 / 1e6
}

/// How robots fail: the part of a setting no axis shows.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Failures {
    /// Each robot is out before deployment with probability ρ (Table II).
    PreDeployment,
    /// Each robot fails at each step with probability ρ (Table III, the paper's text).
    InExecution,
    /// One of the authors' failure schedules; ρ is its Table III column.
    PaperSchedule,
    /// No failures (ρ = 0).
    None,
    /// Pre-deployment failures (this ρ key) and per-step ones (on the axis).
    Mixed(RhoKey),
    /// A failure schedule that is not the paper's: no ρ.
    Schedule(Vec<u32>),
}

impl Failures {
    /// A title for a figure of such cells.
    pub fn title(&self) -> String {
        match self {
            Failures::PreDeployment => "pre-deployment failures".into(),
            Failures::InExecution => "in-execution failures, independent per step".into(),
            Failures::PaperSchedule => "in-execution failures, the authors' schedules".into(),
            Failures::None => "no failures".into(),
            Failures::Mixed(pre) => format!(
                "pre-deployment failures (ρ = {}) and per-step failures",
                num(rho_of(*pre))
            ),
            Failures::Schedule(s) => format!("failure schedule at steps {s:?}"),
        }
    }
    /// The ρ axis's label.
    pub fn rho_axis(&self) -> &'static str {
        match self {
            Failures::PreDeployment => "ρ (pre-deployment)",
            Failures::InExecution | Failures::Mixed(_) => "ρ (per step)",
            Failures::PaperSchedule => "ρ (the schedule's column)",
            Failures::None | Failures::Schedule(_) => "ρ",
        }
    }
    /// A short form for file names.
    pub fn slug(&self) -> String {
        match self {
            Failures::PreDeployment => "predeployment".into(),
            Failures::InExecution => "in_execution".into(),
            Failures::PaperSchedule => "schedule".into(),
            Failures::None => "no_failures".into(),
            Failures::Mixed(pre) => format!("mixed_pre{pre}"),
            Failures::Schedule(s) => format!(
                "schedule_{}",
                s.iter().map(u32::to_string).collect::<Vec<_>>().join("_")
            ),
        }
    }
}

/// What a figure's y axis shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Quantity {
    /// The resiliency score `E[T] / t_max` (smaller is better).
    Rs,
    /// Mean number of targets caught (several targets; larger is better).
    Caught,
    /// The probability of a capture by `t_max`: shown instead of RS when
    /// every cell of a figure has the same RS (as with `t_max = 1`).
    Capture,
}

impl Quantity {
    /// Whether a smaller figure is better.
    pub fn lower_is_better(self) -> bool {
        self == Quantity::Rs
    }
    /// The y axis's label.
    pub fn axis(self) -> &'static str {
        match self {
            Quantity::Rs => "RS = E[T] / t_max",
            Quantity::Caught => "targets caught",
            Quantity::Capture => "P(capture by t_max)",
        }
    }
}

/// What figures of one kind share: failure model, quantity, targets.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Group {
    /// The failure model.
    pub failures: Failures,
    /// The y quantity.
    pub quantity: Quantity,
    /// Number of targets.
    pub targets: u64,
    /// The target's motion.
    pub motion: String,
}

impl Group {
    /// A title: failure model, and the targets when unusual.
    pub fn title(&self) -> String {
        let mut t = self.failures.title();
        let mut first = t.remove(0).to_uppercase().to_string();
        first.push_str(&t);
        if self.targets > 1 {
            first.push_str(&format!(", {} targets", self.targets));
        }
        if !self.motion.is_empty() && self.motion != "random_walk" {
            first.push_str(&format!(", target {}", self.motion.replace('_', " ")));
        }
        first
    }
    /// A short form for file names.
    pub fn slug(&self) -> String {
        let mut s = self.failures.slug();
        if self.targets > 1 {
            s.push_str(&format!("_{}targets", self.targets));
        }
        if !self.motion.is_empty() && self.motion != "random_walk" {
            s.push('_');
            s.push_str(&slug(&self.motion));
        }
        if self.quantity == Quantity::Capture {
            s.push_str("_capture");
        }
        s
    }
}

/// Everything about a cell but its algorithm and seed.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Setting {
    /// Failure model, quantity, targets.
    pub group: Group,
    /// The graph's name.
    pub graph: String,
    /// Team size.
    pub robots: usize,
    /// The horizon.
    pub t_max: u32,
    /// ρ, where the failure model has one.
    pub rho: Option<RhoKey>,
}

impl Setting {
    /// "MUSEUM, N = 3, ρ = 0.1, t_max = 140": the graph, team size, ρ and horizon.
    pub fn describe(&self) -> String {
        let mut s = format!("{}, N = {}", self.graph.to_uppercase(), self.robots);
        if let Some(r) = self.rho {
            s.push_str(&format!(", ρ = {}", num(rho_of(r))));
        }
        s.push_str(&format!(", t_max = {}", self.t_max));
        s
    }
    /// A short form for file names.
    pub fn slug(&self) -> String {
        let mut s = format!(
            "{}_n{}_{}",
            slug(&self.graph),
            self.robots,
            self.group.slug()
        );
        if let Some(r) = self.rho {
            s.push_str(&format!("_rho{}", num(rho_of(r)).replace('.', "p")));
        }
        s.push_str(&format!("_t{}", self.t_max));
        s
    }
}

/// One cell, placed.
#[derive(Debug, Clone)]
pub struct Entry<'a> {
    /// The run it comes from.
    pub run: &'a Run,
    /// The cell.
    pub cell: &'a Cell,
    /// Its series: the legend's name for it.
    pub series: String,
    /// Its setting.
    pub setting: Setting,
    /// The figure: RS or targets caught (exact where the run has it).
    pub value: f64,
    /// Its Monte Carlo 95 % half-width, when not exact.
    pub ci: Option<f64>,
    /// Its place in the paper's tables, if any.
    pub paper: Option<Key>,
    /// The probability of a capture by `t_max` (exact, or Monte Carlo with
    /// its 95 % half-width), when the cell has it.
    pub capture: Option<(f64, Option<f64>)>,
}

/// A number as short as it reads exactly: `0.1`, `3`, `0.04`.
pub fn num(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        let s = format!("{v}");
        // cap long binary expansions (0.30000000000000004)
        if s.len() > 8 {
            let t = format!("{v:.6}");
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

/// Lower-case letters, digits and `_` only.
pub fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    out.trim_matches('_').to_string()
}

fn failures_of(c: &Cell, paper: Option<&Key>) -> (Failures, Option<RhoKey>) {
    if let Some((Table::InExecutionSchedule, _, _, rho)) = paper {
        return (Failures::PaperSchedule, Some(rho_key(*rho as f64 / 1e4)));
    }
    let exec = c.rho_exec.unwrap_or(0.0);
    match (&c.failure_schedule, c.rho_pre > 0.0, exec > 0.0) {
        (Some(s), _, _) => (Failures::Schedule(s.clone()), None),
        (None, true, false) => (Failures::PreDeployment, Some(rho_key(c.rho_pre))),
        (None, false, true) => (Failures::InExecution, Some(rho_key(exec))),
        (None, false, false) => (Failures::None, Some(0)),
        (None, true, true) => (Failures::Mixed(rho_key(c.rho_pre)), Some(rho_key(exec))),
    }
}

fn value_of(c: &Cell) -> (Quantity, f64, Option<f64>) {
    if c.targets > 1 {
        if let Some(v) = c.exact_mean_targets_captured {
            return (Quantity::Caught, v, None);
        }
        if let Some(v) = c.mean_targets_captured {
            return (Quantity::Caught, v, c.targets_captured_ci95_half_width);
        }
    }
    match c.exact_resiliency_score {
        Some(v) => (Quantity::Rs, v, None),
        None => (
            Quantity::Rs,
            c.resiliency_score,
            c.ci95_half_width.map(|h| h / c.t_max.max(1) as f64),
        ),
    }
}

/// Sweep keys that the setting or the seed already show.
const NOT_SERIES: &[&str] = &["seed", "graph", "robots", "failure", "horizon"];

/// The sweep values that may tell variants of an algorithm apart, as
/// `(name, value)` leaves (`algorithm: {v2dn: {temperature: 10}}` gives
/// `(temperature, 10)`).
fn leaves(sweep: &serde_json::Map<String, serde_json::Value>) -> BTreeMap<String, String> {
    fn flatten(prefix: &str, v: &serde_json::Value, out: &mut BTreeMap<String, String>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    let p = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    flatten(&p, x, out);
                }
            }
            serde_json::Value::Number(n) => {
                out.insert(prefix.into(), n.as_f64().map(num).unwrap_or_default());
            }
            serde_json::Value::String(s) => {
                out.insert(prefix.into(), s.clone());
            }
            other => {
                out.insert(prefix.into(), other.to_string());
            }
        }
    }
    let mut out = BTreeMap::new();
    for (k, v) in sweep {
        let excluded = NOT_SERIES
            .iter()
            .any(|p| k == p || k.starts_with(&format!("{p}.")));
        if excluded {
            continue;
        }
        if k == "algorithm" {
            // `algorithm: name` names it; `algorithm: {name: {params}}` varies it
            if let serde_json::Value::Object(m) = v {
                for params in m.values() {
                    flatten("", params, &mut out);
                }
            }
            continue;
        }
        flatten(k, v, &mut out);
    }
    out
}

/// A parameter's name in a legend.
fn short_name(key: &str) -> &str {
    match key.rsplit('.').next().unwrap_or(key) {
        "temperature" => "τ",
        "epsilon" => "ε",
        "learning_rate" => "lr",
        other => other,
    }
}

/// The series name of every cell of `runs` (`out[run][cell]`): the
/// algorithm, then the sweep values in which its cells of the same setting
/// differ (`v2dn (τ=10)`),
/// then, only if cells of the same name, setting and seed come from
/// different runs, the run's short name (`milp [checks]`).
pub fn series_names(runs: &[Run]) -> Vec<Vec<String>> {
    type Leaves = BTreeMap<String, String>;
    let all: Vec<Vec<(Setting, Leaves)>> = runs
        .iter()
        .map(|r| {
            r.cells
                .iter()
                .map(|c| (setting_of(c).0, leaves(&c.sweep)))
                .collect()
        })
        .collect();
    // per algorithm and setting, the values each sweep leaf takes (absent
    // counts as a value): a leaf names variants where it varies
    // leaf -> the values it takes
    type Seen<'a> = BTreeMap<&'a str, BTreeSet<Option<&'a str>>>;
    let mut values: BTreeMap<(&str, &Setting), Seen> = BTreeMap::new();
    let cells = || {
        runs.iter().enumerate().flat_map(|(r, run)| {
            run.cells
                .iter()
                .enumerate()
                .map(move |(c, cell)| (r, c, cell))
        })
    };
    for (r, c, cell) in cells() {
        let m = values.entry((&cell.algorithm, &all[r][c].0)).or_default();
        for k in all[r][c].1.keys() {
            m.entry(k).or_default();
        }
    }
    for (r, c, cell) in cells() {
        let (setting, leaves) = &all[r][c];
        for (k, set) in values
            .get_mut(&(cell.algorithm.as_str(), setting))
            .into_iter()
            .flatten()
        {
            set.insert(leaves.get(*k).map(String::as_str));
        }
    }
    let mut names: Vec<Vec<String>> = runs
        .iter()
        .map(|r| Vec::with_capacity(r.cells.len()))
        .collect();
    for (r, c, cell) in cells() {
        let (setting, leaves) = &all[r][c];
        let seen = &values[&(cell.algorithm.as_str(), setting)];
        let varying: Vec<String> = leaves
            .iter()
            .filter(|(k, _)| seen[k.as_str()].len() > 1)
            .map(|(k, v)| format!("{}={v}", short_name(k)))
            .collect();
        names[r].push(if varying.is_empty() {
            cell.algorithm.clone()
        } else {
            format!("{} ({})", cell.algorithm, varying.join(", "))
        });
    }
    // the same name, setting and seed in two runs: not seeds of one series
    let mut owners: BTreeMap<(String, Setting, Option<u64>), BTreeSet<usize>> = BTreeMap::new();
    for (r, run) in runs.iter().enumerate() {
        for (c, cell) in run.cells.iter().enumerate() {
            owners
                .entry((names[r][c].clone(), setting_of(cell).0, cell.seed))
                .or_default()
                .insert(r);
        }
    }
    let clashing: BTreeSet<String> = owners
        .into_iter()
        .filter(|(_, rs)| rs.len() > 1)
        .map(|((n, _, _), _)| n)
        .collect();
    for (r, run) in runs.iter().enumerate() {
        for name in names[r].iter_mut() {
            if clashing.contains(name) {
                *name = format!("{name} [{}]", run.short);
            }
        }
    }
    names
}

fn setting_of(c: &Cell) -> (Setting, Option<Key>, f64, Option<f64>) {
    let paper = paper::place(&c.raw).map(|(k, _, _)| k);
    let (failures, rho) = failures_of(c, paper.as_ref());
    let (quantity, value, ci) = value_of(c);
    let setting = Setting {
        group: Group {
            failures,
            quantity,
            targets: c.targets,
            motion: c.target_motion.clone(),
        },
        graph: c.graph.clone(),
        robots: c.robots,
        t_max: c.t_max,
        rho,
    };
    (setting, paper, value, ci)
}

fn capture_of(c: &Cell) -> Option<(f64, Option<f64>)> {
    if let Some(p) = c.exact_capture_probability {
        return Some((p, None));
    }
    let (p, n) = (c.capture_rate?, c.runs? as f64);
    Some((p, Some(1.96 * (p * (1.0 - p) / n.max(1.0)).sqrt())))
}

/// Every cell of `runs`, placed, in input order. Cells of one failure
/// model, graph, N and `t_max` whose RS is all the same (every plan takes
/// `t_max` steps, as with `t_max = 1`) show the capture probability
/// instead, when that varies.
pub fn entries(runs: &[Run]) -> Vec<Entry<'_>> {
    let names = series_names(runs);
    let mut out = Vec::new();
    for (r, run) in runs.iter().enumerate() {
        for (c, cell) in run.cells.iter().enumerate() {
            let (setting, paper, value, ci) = setting_of(cell);
            out.push(Entry {
                run,
                cell,
                series: names[r][c].clone(),
                setting,
                value,
                ci,
                paper,
                capture: capture_of(cell),
            });
        }
    }
    // by panel of the RS-against-rho figure: failure model, graph, N, t_max
    let mut groups: BTreeMap<(Group, String, usize, u32), Vec<usize>> = BTreeMap::new();
    for (i, e) in out.iter().enumerate() {
        let s = &e.setting;
        if s.group.quantity == Quantity::Rs {
            groups
                .entry((s.group.clone(), s.graph.clone(), s.robots, s.t_max))
                .or_default()
                .push(i);
        }
    }
    for members in groups.values() {
        let spread = |f: &dyn Fn(&Entry) -> Option<f64>| {
            let v: Option<Vec<f64>> = members.iter().map(|&i| f(&out[i])).collect();
            v.map(|v| {
                v.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                    - v.iter().cloned().fold(f64::INFINITY, f64::min)
            })
        };
        let flat_rs = spread(&|e| Some(e.value)) == Some(0.0);
        let varying_capture = spread(&|e| e.capture.map(|c| c.0)).is_some_and(|s| s > 0.0);
        if flat_rs && varying_capture {
            for &i in members {
                let e = &mut out[i];
                let (p, ci) = e.capture.expect("checked above");
                e.value = p;
                e.ci = ci;
                e.setting.group.quantity = Quantity::Capture;
            }
        }
    }
    out
}

/// What a point's bar shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spread {
    /// One exact figure: no bar.
    Exact,
    /// One Monte Carlo figure: its 95 % interval.
    Ci95,
    /// Several seeds: their min and max.
    MinMax,
}

/// One plotted point: cells of one series and setting, over seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// Mean of the cells' figures.
    pub mean: f64,
    /// Lower end of the bar.
    pub lo: f64,
    /// Upper end of the bar.
    pub hi: f64,
    /// Number of cells (seeds).
    pub n: usize,
    /// What the bar is.
    pub spread: Spread,
}

/// Aggregates `(value, 95 % half-width)` figures of several seeds.
///
/// # Panics
/// Never on an empty slice: it gives `None`.
pub fn aggregate(values: &[(f64, Option<f64>)]) -> Option<Point> {
    match values {
        [] => None,
        [(v, None)] => Some(Point {
            mean: *v,
            lo: *v,
            hi: *v,
            n: 1,
            spread: Spread::Exact,
        }),
        [(v, Some(h))] => Some(Point {
            mean: *v,
            lo: v - h,
            hi: v + h,
            n: 1,
            spread: Spread::Ci95,
        }),
        many => {
            let n = many.len();
            let mean = many.iter().map(|(v, _)| v).sum::<f64>() / n as f64;
            let lo = many.iter().map(|(v, _)| *v).fold(f64::INFINITY, f64::min);
            let hi = many
                .iter()
                .map(|(v, _)| *v)
                .fold(f64::NEG_INFINITY, f64::max);
            Some(Point {
                mean,
                lo,
                hi,
                n,
                spread: Spread::MinMax,
            })
        }
    }
}

/// The series names in legend order: known algorithms first in a fixed
/// order (so colours are the same in every report), then the rest sorted.
pub fn series_order<'a>(names: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    let set: BTreeSet<&str> = names.into_iter().collect();
    let rank = |n: &str| {
        let alg = n.split([' ', '(']).next().unwrap_or(n);
        super::style::KNOWN
            .iter()
            .position(|k| *k == alg)
            .unwrap_or(usize::MAX)
    };
    let mut v: Vec<String> = set.into_iter().map(String::from).collect();
    v.sort_by(|a, b| {
        rank(a)
            .cmp(&rank(b))
            .then_with(|| natural(a).cmp(&natural(b)))
            .then_with(|| a.cmp(b))
    });
    v
}

/// A sort key that orders numbers inside names by value (`τ=30` before `τ=100`).
fn natural(s: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut text = String::new();
    let mut digits = String::new();
    for c in s.chars() {
        if c.is_ascii_digit() || (c == '.' && !digits.is_empty()) {
            digits.push(c);
        } else {
            if !digits.is_empty() {
                out.push((std::mem::take(&mut text), padded(&digits)));
                digits.clear();
            }
            text.push(c);
        }
    }
    out.push((text, padded(&digits)));
    out
}

/// A non-negative number as text that sorts by value.
fn padded(digits: &str) -> String {
    match digits.parse::<f64>() {
        Ok(v) => format!("{v:030.9}"),
        Err(_) => String::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_short_and_exact() {
        assert_eq!(num(0.1), "0.1");
        assert_eq!(num(3.0), "3");
        assert_eq!(num(0.1 + 0.2), "0.3");
        assert_eq!(num(0.04), "0.04");
        assert_eq!(slug("Grid 10x10/A"), "grid_10x10_a");
    }

    #[test]
    fn seeds_give_min_max_one_monte_carlo_cell_its_interval() {
        let p = aggregate(&[(0.25, Some(0.125))]).unwrap();
        assert_eq!((p.lo, p.hi, p.spread), (0.125, 0.375, Spread::Ci95));
        let p = aggregate(&[(0.2, None)]).unwrap();
        assert_eq!((p.lo, p.hi, p.spread), (0.2, 0.2, Spread::Exact));
        let p = aggregate(&[(0.1, None), (0.4, Some(0.5)), (0.25, None)]).unwrap();
        assert_eq!((p.lo, p.hi, p.n, p.spread), (0.1, 0.4, 3, Spread::MinMax));
        assert!((p.mean - 0.25).abs() < 1e-12);
        assert_eq!(aggregate(&[]), None);
    }

    #[test]
    fn only_sweep_values_that_vary_name_a_variant() {
        let m = |v: serde_json::Value| v.as_object().unwrap().clone();
        let a = m(
            serde_json::json!({"algorithm": {"v2dn": {"epochs": 30000, "temperature": 10}}, "seed": 1,
            "failure.in_execution": 0.1}),
        );
        let l = leaves(&a);
        assert_eq!(l.len(), 2);
        assert_eq!(l["temperature"], "10");
        assert_eq!(short_name("algorithm.v2dn.temperature"), "τ");
        let plain =
            m(serde_json::json!({"algorithm": "fhpe", "graph": "museum", "robots.count": 3}));
        assert!(leaves(&plain).is_empty());
    }

    #[test]
    fn known_algorithms_come_first_in_a_fixed_order() {
        let v = series_order(["zeta", "vdn", "v2dn (τ=100)", "v2dn (τ=30)", "v2dn", "fhpe"]);
        assert_eq!(
            v,
            ["v2dn", "v2dn (τ=30)", "v2dn (τ=100)", "vdn", "fhpe", "zeta"]
        );
    }
}
