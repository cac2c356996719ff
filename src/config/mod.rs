//! Experiment files: schema, checks, overrides, sweeps.
//!
//! [`load`] is the one entry point: it reads a file, parses it against the
//! schema (stage one, [`schema`]), applies `--set` overrides, expands the
//! sweep into cells, resolves graphs, and builds one checked [`Scenario`] per
//! cell (stage two, [`validate`]). Every problem of every cell is reported at
//! once, each with its file, line and column where known; nothing runs until
//! the whole experiment is valid.

pub mod depth;
pub mod error;
pub mod graphs;
pub mod locate;
pub mod overrides;
pub mod schema;
pub mod validate;
pub mod values;

pub use error::{ConfigError, Problem};
pub use overrides::Override;
pub use schema::RawExperiment;

use crate::graph::Graph;
use crate::model::Scenario;
use crate::rng::cell_key;
use error::Problems;
use graphs::GraphContext;
use locate::line_of;
use serde_yaml::Value;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Most cells one experiment may expand to.
pub const MAX_CELLS: usize = 100_000;

/// A checked experiment, ready to run.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// Its name (the `name` field, or the file's stem).
    pub name: String,
    /// The file it came from, as named.
    pub file: String,
    /// The experiment after `--set` overrides, with every default written out.
    pub resolved: RawExperiment,
    /// The cells of the sweep (one if there is no sweep).
    pub cells: Vec<Cell>,
}

/// One result cell: a point of the sweep.
#[derive(Debug, Clone)]
pub struct Cell {
    /// Position in the sweep's cross product.
    pub index: usize,
    /// The sweep's keys and this cell's values (empty without a sweep).
    pub assignment: Vec<(String, Value)>,
    /// [`cell_key`] of the assignment text: the cell's random-stream coordinate.
    pub key: u64,
    /// The cell's experiment, sweep applied.
    pub raw: RawExperiment,
    /// The compiled world.
    pub scenario: Scenario,
}

impl Cell {
    /// `key=value,...`, or `-` without a sweep.
    pub fn label(&self) -> String {
        if self.assignment.is_empty() {
            "-".into()
        } else {
            overrides::assignment_text(&self.assignment)
        }
    }
}

/// Reads a text file, with messages for what it is not.
pub fn read_text_file(path: &Path) -> Result<String, String> {
    let meta = std::fs::metadata(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".to_string(),
        _ => format!("cannot read: {e}"),
    })?;
    if meta.is_dir() {
        return Err("is a directory, not a file".into());
    }
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
    if let Some(i) = bytes.iter().position(|&b| b == 0) {
        return Err(format!("is not a text file (a NUL byte at offset {i})"));
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        )
    })
}

/// Parses YAML text as an experiment (stage one only), for tests and tools.
pub fn parse_str(file: &str, text: &str) -> Result<RawExperiment, ConfigError> {
    check_depth(file, text)?;
    match serde_yaml::from_str::<RawExperiment>(text) {
        Ok(r) => Ok(r),
        Err(e) => {
            let v: Result<Value, _> = serde_yaml::from_str(text);
            Err(match v {
                Ok(Value::Null) => Problem::new(
                    file,
                    "the file is empty: an experiment needs at least `graph`, `robots` and `algorithm` (see docs/yaml.md)",
                ),
                Ok(v) if !v.is_mapping() => Problem::new(
                    file,
                    "expected a map of experiment fields (graph, robots, algorithm, ...) at the top level",
                )
                .at(Some(1), Some(1)),
                _ => Problem::from_yaml(file, &e),
            }
            .into())
        }
    }
}

/// Refuses text nested too deeply for the YAML parser to handle cheaply ([`depth`]).
pub fn check_depth(file: &str, text: &str) -> Result<(), Problem> {
    depth::check(text)
        .map_err(|(line, column, message)| Problem::new(file, message).at(Some(line), Some(column)))
}

/// Loads and checks an experiment file with `--set` overrides applied in order.
pub fn load(path: &Path, sets: &[Override]) -> Result<Experiment, ConfigError> {
    let file = path.display().to_string();
    let text = read_text_file(path).map_err(|m| Problem::new(&file, m))?;
    let dir = path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."));
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("experiment")
        .to_string();
    load_text(&file, &text, &dir, &stem, sets)
}

/// As [`load`], from text; `dir` is where relative graph paths are looked up.
///
/// The steps: parse (stage one), apply `--set`, check the sweep's size,
/// build and check every cell (stage two, all problems together), name the
/// experiment.
pub fn load_text(
    file: &str,
    text: &str,
    dir: &Path,
    stem: &str,
    sets: &[Override],
) -> Result<Experiment, ConfigError> {
    parse_str(file, text)?;
    let mut doc: Value = serde_yaml::from_str(text).map_err(|e| Problem::from_yaml(file, &e))?;
    apply_overrides(file, &mut doc, sets)?;
    let base: RawExperiment = serde_yaml::from_value(doc.clone()).map_err(|e| {
        let names: Vec<&str> = sets.iter().map(|o| o.text.as_str()).collect();
        Problem::new(
            file,
            format!("after --set {}: {}", names.join(" --set "), e),
        )
    })?;
    let sweep = base.sweep.0.clone();
    check_sweep_size(file, text, &sweep)?;
    if let Value::Mapping(m) = &mut doc {
        m.remove("sweep");
    }
    let mut builder = CellBuilder {
        file,
        text,
        sets,
        ctx: GraphContext {
            file: file.to_string(),
            text: text.to_string(),
            dir: dir.to_path_buf(),
        },
        graphs: HashMap::new(),
        problems: Problems::default(),
    };
    let cells: Vec<Cell> = overrides::cross_product(&sweep)
        .into_iter()
        .enumerate()
        .filter_map(|(index, assignment)| builder.cell(&doc, index, assignment))
        .collect();
    builder.problems.finish()?;
    let mut resolved = base;
    graphs::absolutize(&mut resolved.graph, &builder.ctx);
    let name = experiment_name(file, text, resolved.name.as_deref().unwrap_or(stem))?;
    tracing::debug!(file, cells = cells.len(), "experiment loaded");
    Ok(Experiment {
        name,
        file: file.to_string(),
        resolved,
        cells,
    })
}

/// Applies the `--set` overrides to the document, in order (every problem at once).
fn apply_overrides(file: &str, doc: &mut Value, sets: &[Override]) -> Result<(), ConfigError> {
    let mut problems = Problems::default();
    for o in sets {
        let result = if o.key == "sweep" || o.key.starts_with("sweep.") {
            overrides::set_sweep(doc, &o.key, o.value.clone())
        } else {
            overrides::set_path(doc, &o.key, o.value.clone())
        };
        if let Err(e) = result {
            problems.push(Problem::new(file, format!("--set {}: {e}", o.text)));
        }
    }
    problems.finish()
}

/// Refuses a sweep of more than [`MAX_CELLS`] cells.
fn check_sweep_size(
    file: &str,
    text: &str,
    sweep: &[(String, Vec<Value>)],
) -> Result<(), ConfigError> {
    let count: usize = sweep
        .iter()
        .map(|(_, v)| v.len())
        .try_fold(1usize, |a, b| a.checked_mul(b))
        .unwrap_or(usize::MAX);
    if count > MAX_CELLS {
        return Err(Problem::new(
            file,
            format!("the sweep has {count} cells; at most {MAX_CELLS} are allowed"),
        )
        .at(line_of(text, "sweep"), None)
        .into());
    }
    Ok(())
}

/// The experiment's name, which must be usable as a directory name.
fn experiment_name(file: &str, text: &str, name: &str) -> Result<String, ConfigError> {
    if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." {
        return Err(Problem::new(
            file,
            format!("name `{name}` cannot name an output directory"),
        )
        .at(line_of(text, "name"), None)
        .into());
    }
    Ok(name.to_string())
}

/// Builds the sweep's cells one by one, collecting every problem with its
/// location (the file's line, or the sweep entry or `--set` it came from).
struct CellBuilder<'a> {
    file: &'a str,
    text: &'a str,
    sets: &'a [Override],
    ctx: GraphContext,
    graphs: HashMap<String, Result<Arc<Graph>, Problem>>,
    problems: Problems,
}

impl CellBuilder<'_> {
    /// Cell `index` of the sweep, or `None` with its problems recorded.
    fn cell(
        &mut self,
        doc: &Value,
        index: usize,
        assignment: Vec<(String, Value)>,
    ) -> Option<Cell> {
        let file = self.file;
        let label = overrides::assignment_text(&assignment);
        let mut cell_doc = doc.clone();
        let mut ok = true;
        for (k, v) in &assignment {
            if let Err(e) = overrides::set_path(&mut cell_doc, k, v.clone()) {
                self.problems.push(
                    Problem::new(file, format!("sweep `{k}`: {e}"))
                        .at(sweep_line(self.text, k), None),
                );
                ok = false;
            }
        }
        if !ok {
            return None;
        }
        let raw: RawExperiment = match serde_yaml::from_value(cell_doc) {
            Ok(r) => r,
            Err(e) => {
                let key = assignment
                    .iter()
                    .map(|(k, _)| k.as_str())
                    .find(|k| e.to_string().starts_with(k))
                    .or(assignment.first().map(|(k, _)| k.as_str()))
                    .unwrap_or("");
                self.problems.push(
                    Problem::new(file, format!("sweep `{key}`: {}", strip(&e)))
                        .at(sweep_line(self.text, key), None)
                        .note(format!("in sweep cell {index} ({label})")),
                );
                return None;
            }
        };
        let gkey = serde_json::to_string(&raw.graph).unwrap_or_default();
        let ctx = &self.ctx;
        let graph = self
            .graphs
            .entry(gkey)
            .or_insert_with(|| graphs::resolve(&raw.graph, ctx).map(Arc::new))
            .clone();
        let graph = match graph {
            Ok(g) => g,
            Err(p) => {
                let p = match self.note(&assignment, index, &label, "graph") {
                    Some(n) if p.file == file => p.note(n),
                    _ => p,
                };
                self.problems.push(p);
                return None;
            }
        };
        match validate::scenario(&raw, graph) {
            Ok(scenario) => Some(Cell {
                index,
                key: cell_key(&label),
                assignment,
                raw,
                scenario,
            }),
            Err(fps) => {
                for fp in fps {
                    let p = self.located(&assignment, index, &label, &fp.path, &fp.message);
                    self.problems.push(p);
                }
                None
            }
        }
    }

    /// True if `key` is (inside) a swept field of this cell.
    fn swept(assignment: &[(String, Value)], key: &str) -> bool {
        assignment.iter().any(|(k, _)| {
            key == k || key.starts_with(&format!("{k}.")) || k.starts_with(&format!("{key}."))
        })
    }

    /// Where a value at `key` came from, if not from the file itself.
    fn note(
        &self,
        assignment: &[(String, Value)],
        index: usize,
        label: &str,
        key: &str,
    ) -> Option<String> {
        if Self::swept(assignment, key) {
            Some(format!("in sweep cell {index} ({label})"))
        } else {
            self.sets
                .iter()
                .find(|o| key.starts_with(&o.key) || o.key.starts_with(key))
                .map(|o| format!("value from --set {}", o.text))
        }
    }

    /// A stage-two problem at `path`, with its line (or its sweep entry or `--set`).
    fn located(
        &self,
        assignment: &[(String, Value)],
        index: usize,
        label: &str,
        path: &str,
        message: &str,
    ) -> Problem {
        let msg = if message.starts_with(path) {
            message.to_string()
        } else {
            format!("{path}: {message}")
        };
        let p = Problem::new(self.file, msg);
        match self.note(assignment, index, label, path) {
            Some(n) if Self::swept(assignment, path) => {
                p.at(sweep_line(self.text, path), None).note(n)
            }
            Some(n) => p.note(n),
            None => p.at(line_of(self.text, path), None),
        }
    }
}

fn strip(e: &serde_yaml::Error) -> String {
    error::strip_location(&e.to_string())
}

/// The line of a sweep key (`sweep:` then the key), or of the swept field itself.
fn sweep_line(text: &str, key: &str) -> Option<usize> {
    let start = text.find("sweep")?;
    let rel = text[start..].find(key).map(|i| i + start)?;
    Some(text[..rel].matches('\n').count() + 1)
}
