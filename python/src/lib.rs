//! The native module `rmures._core`: a thin layer from Python to the rmures
//! library. The public API is the pure-Python package `rmures` beside it
//! (python/rmures/), which checks arguments and shapes the results; this
//! layer converts values, releases nothing it does not own, and turns every
//! error into a Python exception:
//!
//! - configuration problems become `rmures.ConfigError` (a `ValueError`)
//!   with the CLI's message (file, line, column) and a `problems` list;
//! - bad values (an out-of-range action, an unknown node, a non-finite
//!   number) become `ValueError`, `TypeError` or `IndexError`;
//! - stepping an ended episode raises `rmures.EpisodeOver` (a `RuntimeError`);
//! - failures while running (a policy's illegal move, an exact evaluation
//!   over its limits) become `rmures.RunError` (a `RuntimeError`);
//! - a Rust panic (a bug) is caught at the boundary by [`guard`] and raised
//!   as `rmures.InternalError`; it never unwinds into the interpreter.

use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::{PyIndexError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyInt, PyList, PyString, PyTuple};
use rmures::algo::learners::episode::Rewards;
use rmures::algo::{AlgorithmSpec, FixedPathsAlgorithm, FixedPathsParams};
use rmures::config::{self, Experiment, Override};
use rmures::env::{Batch, BatchOutput, End, Episode, History, StepError, Stepper};
use rmures::exact::{self, ExactLimits};
use rmures::graph::{Graph, NodeId};
use rmures::label::Label;
use rmures::policy::pad_paths;
use rmures::runner::{self, RunOptions};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::sync::Arc;

pyo3::create_exception!(
    rmures,
    ConfigError,
    pyo3::exceptions::PyValueError,
    "An experiment (file, YAML text, dict or overrides) has problems; the message is the CLI's, with file, line and column, and `problems` lists them one by one."
);
pyo3::create_exception!(
    rmures,
    RunError,
    pyo3::exceptions::PyRuntimeError,
    "Running or evaluating failed (a policy's illegal move, an exact evaluation over its limits, an algorithm this build lacks)."
);
pyo3::create_exception!(
    rmures,
    EpisodeOver,
    pyo3::exceptions::PyRuntimeError,
    "The environment's episode has ended (or was never started): call reset() before step()."
);
pyo3::create_exception!(
    rmures,
    InternalError,
    pyo3::exceptions::PyRuntimeError,
    "A bug in rmures (a Rust panic caught at the boundary); please report it with the message."
);

/// Runs `f`, turning a Rust panic into `InternalError`.
fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(InternalError::new_err(format!(
                "rmures internal error (a bug; please report it): {msg}"
            )))
        }
    }
}

/// A `ConfigError` with the CLI's message and its problems as dicts.
fn config_error(py: Python<'_>, e: &config::ConfigError) -> PyErr {
    let err = ConfigError::new_err(e.to_string());
    let problems = PyList::empty(py);
    for p in &e.problems {
        let d = PyDict::new(py);
        let _ = d.set_item("file", &p.file);
        let _ = d.set_item("line", p.line);
        let _ = d.set_item("column", p.column);
        let _ = d.set_item("message", &p.message);
        let _ = d.set_item("note", &p.note);
        let _ = problems.append(d);
    }
    let _ = err.value(py).setattr("problems", problems);
    err
}

fn step_error(e: StepError) -> PyErr {
    match e {
        StepError::Over => EpisodeOver::new_err(e.to_string()),
        StepError::Illegal(_) | StepError::OutOfRange { .. } | StepError::WrongLength { .. } => {
            PyValueError::new_err(e.to_string())
        }
    }
}

fn parse_overrides(py: Python<'_>, file: &str, sets: &[String]) -> PyResult<Vec<Override>> {
    let mut out = Vec::with_capacity(sets.len());
    let mut problems = Vec::new();
    for s in sets {
        match s.parse::<Override>() {
            Ok(o) => out.push(o),
            Err(m) => problems.push(config::Problem::new(file, format!("override {m}"))),
        }
    }
    if problems.is_empty() {
        Ok(out)
    } else {
        Err(config_error(py, &config::ConfigError { problems }))
    }
}

/// Loads and checks an experiment file, with `key=value` overrides (as `--set`).
#[pyfunction]
#[pyo3(signature = (path, overrides))]
fn load_path(py: Python<'_>, path: &str, overrides: Vec<String>) -> PyResult<PyExperiment> {
    guard(|| {
        let sets = parse_overrides(py, path, &overrides)?;
        let exp = config::load(Path::new(path), &sets).map_err(|e| config_error(py, &e))?;
        Ok(PyExperiment { exp: Arc::new(exp) })
    })
}

/// Loads and checks an experiment from YAML text; `file` names it in
/// messages, `dir` is where relative graph paths are looked up, `stem` is
/// its default name.
#[pyfunction]
#[pyo3(signature = (text, file, dir, stem, overrides))]
fn load_text(
    py: Python<'_>,
    text: &str,
    file: &str,
    dir: &str,
    stem: &str,
    overrides: Vec<String>,
) -> PyResult<PyExperiment> {
    guard(|| {
        let sets = parse_overrides(py, file, &overrides)?;
        let exp = config::load_text(file, text, Path::new(dir), stem, &sets)
            .map_err(|e| config_error(py, &e))?;
        Ok(PyExperiment { exp: Arc::new(exp) })
    })
}

/// JSON text to block-style YAML text (for experiments given as dicts).
#[pyfunction]
fn json_to_yaml(json: &str) -> PyResult<String> {
    guard(|| {
        let v: serde_yaml::Value =
            serde_json::from_str(json).map_err(|e| PyValueError::new_err(e.to_string()))?;
        serde_yaml::to_string(&v).map_err(|e| PyValueError::new_err(e.to_string()))
    })
}

/// Runs every cell; returns results.json's text (and writes the run's
/// files into `out` if given).
#[pyfunction]
#[pyo3(signature = (experiment, threads=None, out=None))]
fn run(
    py: Python<'_>,
    experiment: &PyExperiment,
    threads: Option<usize>,
    out: Option<String>,
) -> PyResult<String> {
    guard(|| {
        let exp = experiment.exp.clone();
        // the GIL is released while the cells run (a panic still unwinds to `guard`)
        let result = py.detach(move || -> Result<String, String> {
            let opts = RunOptions {
                threads,
                ..Default::default()
            };
            let output = runner::run(&exp, &opts, &()).map_err(|e| format!("{e:#}"))?;
            if let Some(dir) = &out {
                rmures::report::write_run(Path::new(dir), &exp, &output)
                    .map_err(|e| format!("{e:#}"))?;
            }
            Ok(rmures::report::results_json(&exp, &output))
        });
        result.map_err(RunError::new_err)
    })
}

/// Exact figures of fixed paths (node labels from `t = 0`, one per robot) in
/// cell `cell`'s world, as results.json's `exact_*` fields.
#[pyfunction]
fn exact_paths<'py>(
    py: Python<'py>,
    experiment: &PyExperiment,
    cell: usize,
    paths: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let c = experiment.cell(cell)?;
        let s = &c.scenario;
        let mut labels: Vec<Vec<Label>> = Vec::new();
        for p in paths.try_iter()? {
            let mut row = Vec::new();
            for l in p?.try_iter()? {
                row.push(label_from_py(&l?)?);
            }
            labels.push(row);
        }
        let algo = FixedPathsAlgorithm(FixedPathsParams { paths: labels });
        let mut ids = algo
            .resolve(s)
            .map_err(|(key, msg)| PyValueError::new_err(format!("{key}: {msg}")))?;
        pad_paths(&mut ids, s.t_max);
        let r = exact::evaluate(s, &ids, &ExactLimits::default())
            .map_err(|e| RunError::new_err(e.to_string()))?;
        let d = PyDict::new(py);
        d.set_item("mean_capture_time", r.mean_capture_time)?;
        d.set_item("resiliency_score", r.resiliency_score)?;
        d.set_item("capture_probability", r.capture_probability)?;
        d.set_item("mean_targets_captured", r.mean_targets_captured)?;
        d.set_item("capture_by_step", PyArray1::from_vec(py, r.capture_by_step))?;
        d.set_item("peak_states", r.peak_states)?;
        Ok(d)
    })
}

/// Panics inside [`guard`], so the tests can check that a panic arrives as
/// `InternalError` (and nothing else ever panics on purpose).
#[pyfunction]
fn _panic_for_tests() -> PyResult<()> {
    guard(|| panic!("a deliberate panic for the tests"))
}

/// A graph by built-in name (`museum`, `office`, ...) or path (.yaml or .csv).
#[pyfunction]
fn load_graph(py: Python<'_>, name: &str) -> PyResult<PyGraph> {
    guard(|| {
        let g = config::graphs::load_named(name).map_err(|e| config_error(py, &e))?;
        Ok(PyGraph { g: Arc::new(g) })
    })
}

fn label_to_py<'py>(py: Python<'py>, l: &Label) -> PyResult<Bound<'py, PyAny>> {
    Ok(match l.as_int() {
        Some(i) => i.into_pyobject(py)?.into_any(),
        None => l.as_str().into_pyobject(py)?.into_any(),
    })
}

fn label_from_py(obj: &Bound<'_, PyAny>) -> PyResult<Label> {
    if obj.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(
            "a node label is an int or a str, got a bool",
        ));
    }
    if obj.is_instance_of::<PyInt>() {
        return Ok(Label::int(obj.extract::<i64>()?));
    }
    if obj.is_instance_of::<PyString>() {
        let s: String = obj.extract()?;
        return Ok(Label::text(&s));
    }
    // numpy integers and other objects with __index__
    if let Ok(i) = obj.call_method0("__index__") {
        return Ok(Label::int(i.extract::<i64>()?));
    }
    Err(PyTypeError::new_err(format!(
        "a node label is an int or a str, got {}",
        obj.get_type().name()?
    )))
}

/// A checked experiment: its cells, each a compiled world (`rmures.load` makes one).
#[pyclass(name = "Experiment", module = "rmures", frozen)]
struct PyExperiment {
    exp: Arc<Experiment>,
}

impl PyExperiment {
    fn cell(&self, i: usize) -> PyResult<&config::Cell> {
        self.exp.cells.get(i).ok_or_else(|| {
            PyIndexError::new_err(format!(
                "cell {i} does not exist: the experiment has {} cell(s)",
                self.exp.cells.len()
            ))
        })
    }
}

#[pymethods]
impl PyExperiment {
    /// Its name (the `name` field, or the file's stem).
    #[getter]
    fn name(&self) -> &str {
        &self.exp.name
    }
    /// The file it came from, as named (`<string>` or `<dict>` for text and dicts).
    #[getter]
    fn file(&self) -> &str {
        &self.exp.file
    }
    /// Number of cells of the sweep (1 without a sweep).
    #[getter]
    fn num_cells(&self) -> usize {
        self.exp.cells.len()
    }
    /// The resolved experiment as YAML (defaults written out, overrides applied).
    fn resolved_yaml(&self) -> String {
        rmures::report::resolved_yaml(&self.exp)
    }
    /// Cell `cell`'s facts: index, label (`key=value,...` or `-`), sweep
    /// assignment, algorithm, robots, nodes, t_max, targets, seed.
    #[pyo3(signature = (cell=0))]
    fn cell_info<'py>(&self, py: Python<'py>, cell: usize) -> PyResult<Bound<'py, PyDict>> {
        guard(|| {
            let c = self.cell(cell)?;
            let s = &c.scenario;
            let d = PyDict::new(py);
            d.set_item("index", c.index)?;
            d.set_item("label", c.label())?;
            let sweep = PyDict::new(py);
            for (k, v) in &c.assignment {
                sweep.set_item(k, rmures::config::overrides::compact(v))?;
            }
            d.set_item("sweep", sweep)?;
            d.set_item("algorithm", c.raw.algorithm.name())?;
            d.set_item("robots", s.num_robots())?;
            d.set_item("nodes", s.num_nodes())?;
            d.set_item("t_max", s.t_max)?;
            d.set_item("targets", s.target.count)?;
            d.set_item("seed", c.raw.seed)?;
            let starts = PyList::empty(py);
            for &v in &s.starts {
                starts.append(label_to_py(py, s.graph.label(v))?)?;
            }
            d.set_item("starts", starts)?;
            Ok(d)
        })
    }
    /// The graph of cell `cell`.
    #[pyo3(signature = (cell=0))]
    fn graph(&self, cell: usize) -> PyResult<PyGraph> {
        guard(|| {
            Ok(PyGraph {
                g: self.cell(cell)?.scenario.graph.clone(),
            })
        })
    }
    fn __repr__(&self) -> String {
        format!(
            "<rmures.Experiment {:?} from {:?}: {} cell(s)>",
            self.exp.name,
            self.exp.file,
            self.exp.cells.len()
        )
    }
}

/// A search graph: undirected, connected, unit-cost. Node labels (int or
/// str) as the YAML names them; `index`/`label` convert to and from the
/// dense indices `0..num_nodes` that environments report.
#[pyclass(name = "Graph", module = "rmures", frozen)]
struct PyGraph {
    g: Arc<Graph>,
}

impl PyGraph {
    fn node(&self, label: &Bound<'_, PyAny>) -> PyResult<NodeId> {
        let l = label_from_py(label)?;
        self.g.node(&l).ok_or_else(|| {
            PyValueError::new_err(format!("node {l} is not in graph `{}`", self.g.name()))
        })
    }
}

#[pymethods]
impl PyGraph {
    /// The graph's name.
    #[getter]
    fn name(&self) -> &str {
        self.g.name()
    }
    /// Number of nodes `n`.
    #[getter]
    fn num_nodes(&self) -> usize {
        self.g.num_nodes()
    }
    /// Number of (undirected) edges.
    #[getter]
    fn num_edges(&self) -> usize {
        self.g.num_edges()
    }
    /// The largest degree.
    #[getter]
    fn max_degree(&self) -> usize {
        self.g.max_degree()
    }
    /// Actions per robot in the environments: `max_degree + 1`.
    #[getter]
    fn num_actions(&self) -> usize {
        self.g.max_degree() + 1
    }
    /// The action that stays (the last one, `max_degree`).
    #[getter]
    fn stay_action(&self) -> usize {
        self.g.max_degree()
    }
    /// Node labels, by index.
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for l in self.g.labels() {
            out.append(label_to_py(py, l)?)?;
        }
        Ok(out)
    }
    /// Edges as label pairs, in the order the graph lists them.
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for &(u, v) in self.g.edges() {
            let pair = PyTuple::new(
                py,
                [
                    label_to_py(py, self.g.label(u))?,
                    label_to_py(py, self.g.label(v))?,
                ],
            )?;
            out.append(pair)?;
        }
        Ok(out)
    }
    /// The depot's label, or None.
    #[getter]
    fn depot<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.g
            .depot()
            .map(|d| label_to_py(py, self.g.label(d)))
            .transpose()
    }
    /// The dense index of a node label.
    fn index(&self, label: &Bound<'_, PyAny>) -> PyResult<usize> {
        self.node(label)
    }
    /// The label of a dense index.
    fn label<'py>(&self, py: Python<'py>, index: i64) -> PyResult<Bound<'py, PyAny>> {
        if index < 0 || index as u64 >= self.g.num_nodes() as u64 {
            return Err(PyIndexError::new_err(format!(
                "node index {index} is out of range 0..{}",
                self.g.num_nodes()
            )));
        }
        label_to_py(py, self.g.label(index as usize))
    }
    /// The neighbours of a node (labels), in action order: action `k` moves
    /// to the `k`-th.
    fn neighbours<'py>(
        &self,
        py: Python<'py>,
        node: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyList>> {
        let v = self.node(node)?;
        let out = PyList::empty(py);
        for &u in self.g.neighbours(v) {
            out.append(label_to_py(py, self.g.label(u as usize))?)?;
        }
        Ok(out)
    }
    /// Hop distance between two nodes (labels).
    fn distance(&self, a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<u16> {
        Ok(self.g.distance(self.node(a)?, self.node(b)?))
    }
    /// The action index that moves from node `a` to node `b` (labels; equal
    /// nodes give the stay action).
    fn action(&self, a: &Bound<'_, PyAny>, b: &Bound<'_, PyAny>) -> PyResult<usize> {
        let (u, v) = (self.node(a)?, self.node(b)?);
        if u == v {
            return Ok(self.g.max_degree());
        }
        self.g
            .neighbours(u)
            .iter()
            .position(|&w| w as usize == v)
            .ok_or_else(|| {
                PyValueError::new_err(format!(
                    "nodes {} and {} are not adjacent",
                    self.g.label(u),
                    self.g.label(v)
                ))
            })
    }
    /// `(num_nodes, num_actions)` int64: the node index each action leads to
    /// from each node index (masked-out actions stay).
    fn action_table<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let t = rmures::env::ActionTable::new(&self.g);
        let v: Vec<i64> = t.destinations().iter().map(|&d| d as i64).collect();
        array2(py, v, self.g.num_nodes(), t.num_actions())
    }
    /// `(num_nodes, num_actions)` int8: 1 where the action is legal.
    fn action_masks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i8>>> {
        let t = rmures::env::ActionTable::new(&self.g);
        let v: Vec<i8> = t.masks().iter().map(|&m| m as i8).collect();
        array2(py, v, self.g.num_nodes(), t.num_actions())
    }
    /// The description `rmures graph NAME` prints.
    fn describe(&self) -> String {
        self.g.describe()
    }
    /// Graphviz DOT text (`rmures graph NAME --dot`).
    fn to_dot(&self) -> String {
        self.g.to_dot()
    }
    fn __len__(&self) -> usize {
        self.g.num_nodes()
    }
    fn __repr__(&self) -> String {
        format!(
            "<rmures.Graph {:?}: {} nodes, {} edges>",
            self.g.name(),
            self.g.num_nodes(),
            self.g.num_edges()
        )
    }
}

fn array2<T: numpy::Element>(
    py: Python<'_>,
    v: Vec<T>,
    rows: usize,
    cols: usize,
) -> PyResult<Bound<'_, PyArray2<T>>> {
    Array2::from_shape_vec((rows, cols), v)
        .map(|a| a.into_pyarray(py))
        .map_err(|e| InternalError::new_err(e.to_string()))
}

/// What both environments are built from: a stepper over cell `cell`'s
/// world with the seed given (else the experiment's), and the history
/// discount. Rewards and discount are the values given, else the cell's
/// learner's (`v2dn`/`vdn`), else the paper's (-1, 100, 0.9).
struct EnvParts {
    stepper: Stepper,
    beta: f64,
    cell_key: u64,
    seed: u64,
}

impl EnvParts {
    fn new(
        experiment: &PyExperiment,
        cell: usize,
        seed: Option<u64>,
        history_discount: Option<f64>,
        step_reward: Option<f64>,
        capture_reward: Option<f64>,
    ) -> PyResult<Self> {
        let c = experiment.cell(cell)?;
        let (b, s, r) = match &c.raw.algorithm {
            AlgorithmSpec::V2dn(p) | AlgorithmSpec::Vdn(p) => {
                (p.beta, p.step_reward, p.capture_reward)
            }
            _ => (0.9, -1.0, 100.0),
        };
        let rewards = Rewards {
            step: finite("step_reward", step_reward.unwrap_or(s))?,
            capture: finite("capture_reward", capture_reward.unwrap_or(r))?,
        };
        let beta = finite("history_discount", history_discount.unwrap_or(b))?;
        if !(0.0..=1.0).contains(&beta) {
            return Err(PyValueError::new_err(format!(
                "history_discount must be in [0, 1], got {beta}"
            )));
        }
        let seed = seed.unwrap_or(c.raw.seed);
        Ok(EnvParts {
            stepper: Stepper::new(Arc::new(c.scenario.clone()), seed, c.key, rewards),
            beta,
            cell_key: c.key,
            seed,
        })
    }
}

/// The graph of a stepper's world, for Python.
fn graph_of(s: &Stepper) -> PyGraph {
    PyGraph {
        g: s.scenario().graph.clone(),
    }
}

/// `(step_reward, capture_reward)` of a stepper.
fn rewards_of(s: &Stepper) -> (f64, f64) {
    let r = s.rewards();
    (r.step, r.capture)
}

fn finite(what: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(PyValueError::new_err(format!(
            "{what} must be a finite number, got {v}"
        )))
    }
}

fn end_name(e: Option<End>) -> Option<&'static str> {
    e.map(|e| match e {
        End::Captured => "captured",
        End::Horizon => "horizon",
        End::TeamLost => "team_lost",
    })
}

/// Most slots of one vector environment.
const MAX_ENVS: usize = 1 << 20;

/// Many episodes of one cell stepped together (`rmures.VectorEnv` wraps it).
#[pyclass(name = "VectorEnvCore", module = "rmures._core")]
struct PyVectorEnv {
    batch: Batch,
    cell_key: u64,
    seed: u64,
}

impl PyVectorEnv {
    fn shape(&self) -> (usize, usize, usize) {
        let s = self.batch.stepper();
        (
            self.batch.num_envs(),
            s.scenario().num_robots(),
            s.actions().num_actions(),
        )
    }
}

/// A batch's buffers as fresh numpy arrays (moved, not copied): the view
/// (positions, masks, alive, t, episode), then with `step` what the step did
/// (rewards, terminated, truncated, capture_time, captured).
fn output_to_py(
    py: Python<'_>,
    out: BatchOutput,
    (e, n, a): (usize, usize, usize),
    step: bool,
) -> PyResult<Vec<Bound<'_, PyAny>>> {
    let masks = Array3::from_shape_vec((e, n, a), out.masks)
        .map_err(|x| InternalError::new_err(x.to_string()))?;
    let mut v = vec![
        array2(py, out.positions, e, n)?.into_any(),
        masks.into_pyarray(py).into_any(),
        array2(py, out.alive, e, n)?.into_any(),
        PyArray1::from_vec(py, out.t).into_any(),
        PyArray1::from_vec(py, out.episode).into_any(),
    ];
    if step {
        v.push(PyArray1::from_vec(py, out.rewards).into_any());
        v.push(PyArray1::from_vec(py, out.terminated).into_any());
        v.push(PyArray1::from_vec(py, out.truncated).into_any());
        v.push(PyArray1::from_vec(py, out.capture_time).into_any());
        v.push(PyArray1::from_vec(py, out.captured).into_any());
    }
    Ok(v)
}

#[pymethods]
impl PyVectorEnv {
    #[new]
    #[pyo3(signature = (experiment, cell, num_envs, seed=None, step_reward=None, capture_reward=None))]
    fn new(
        experiment: &PyExperiment,
        cell: usize,
        num_envs: usize,
        seed: Option<u64>,
        step_reward: Option<f64>,
        capture_reward: Option<f64>,
    ) -> PyResult<Self> {
        guard(|| {
            if num_envs == 0 || num_envs > MAX_ENVS {
                return Err(PyValueError::new_err(format!(
                    "num_envs must be in 1..={MAX_ENVS}, got {num_envs}"
                )));
            }
            let parts = EnvParts::new(experiment, cell, seed, None, step_reward, capture_reward)?;
            Ok(PyVectorEnv {
                batch: Batch::new(parts.stepper, num_envs),
                cell_key: parts.cell_key,
                seed: parts.seed,
            })
        })
    }
    /// The seed of the current streams.
    #[getter]
    fn seed(&self) -> u64 {
        self.seed
    }
    /// `(num_envs, num_robots, num_actions)`.
    #[getter]
    fn dims(&self) -> (usize, usize, usize) {
        self.shape()
    }
    /// `t_max`.
    #[getter]
    fn t_max(&self) -> u32 {
        self.batch.stepper().scenario().t_max
    }
    /// The graph.
    #[getter]
    fn graph(&self) -> PyGraph {
        graph_of(self.batch.stepper())
    }
    /// `(step_reward, capture_reward)`.
    #[getter]
    fn rewards(&self) -> (f64, f64) {
        rewards_of(self.batch.stepper())
    }
    /// Every slot back to episode `i` (streams of `seed` if given); returns
    /// (positions, masks, alive, t, episode).
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Vec<Bound<'py, PyAny>>> {
        guard(|| {
            if let Some(s) = seed {
                self.seed = s;
            }
            self.batch.reset(seed.map(|s| (s, self.cell_key)));
            self.observe(py)
        })
    }
    /// The current (positions, masks, alive, t, episode).
    fn observe<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        guard(|| {
            let mut out = self.batch.output();
            self.batch.observe(&mut out);
            output_to_py(py, out, self.shape(), false)
        })
    }
    /// One step with `actions` (int64, `(num_envs, num_robots)`, C order);
    /// returns (positions, masks, alive, t, episode, rewards, terminated,
    /// truncated, capture_time, captured).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArray2<'py, i64>,
    ) -> PyResult<Vec<Bound<'py, PyAny>>> {
        guard(|| {
            let dims = self.shape();
            let (e, n, _) = dims;
            if actions.shape() != [e, n] {
                return Err(PyValueError::new_err(format!(
                    "actions must have shape ({e}, {n}), got {:?}",
                    actions.shape()
                )));
            }
            let acts = actions
                .as_slice()
                .map_err(|_| PyValueError::new_err("actions must be C-contiguous"))?;
            let mut out = self.batch.output();
            self.batch.step(acts, &mut out).map_err(step_error)?;
            output_to_py(py, out, dims, true)
        })
    }
}

/// One episode at a time, for the PettingZoo environment (`rmures.pettingzoo` wraps it).
#[pyclass(name = "ParallelCore", module = "rmures._core")]
struct PyParallel {
    stepper: Stepper,
    episode: Option<Episode>,
    history: History,
    cell_key: u64,
    seed: u64,
    next: u64,
    beta: f64,
}

impl PyParallel {
    fn live(&self) -> PyResult<&Episode> {
        self.episode
            .as_ref()
            .ok_or_else(|| EpisodeOver::new_err("no episode yet: call reset() first"))
    }

    /// (observations, masks, alive flags) of the current episode.
    fn view<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let e = self.live()?;
        let s = self.stepper.scenario();
        let (nr, n) = (s.num_robots(), s.num_nodes());
        let table = self.stepper.actions();
        let a = table.num_actions();
        let mut obs = vec![0f32; nr * 2 * n];
        let mut masks = vec![0i8; nr * a];
        for (i, &p) in e.positions().iter().enumerate() {
            self.history
                .write_observation(i, p, &mut obs[i * 2 * n..(i + 1) * 2 * n]);
            table.write_mask(p, e.alive() >> i & 1 == 1, &mut masks[i * a..(i + 1) * a]);
        }
        let alive: Vec<bool> = (0..nr).map(|i| e.alive() >> i & 1 == 1).collect();
        Ok(vec![
            array2(py, obs, nr, 2 * n)?.into_any(),
            array2(py, masks, nr, a)?.into_any(),
            PyList::new(py, alive)?.into_any(),
        ])
    }
}

#[pymethods]
impl PyParallel {
    #[new]
    #[pyo3(signature = (experiment, cell, seed=None, history_discount=None, step_reward=None, capture_reward=None))]
    fn new(
        experiment: &PyExperiment,
        cell: usize,
        seed: Option<u64>,
        history_discount: Option<f64>,
        step_reward: Option<f64>,
        capture_reward: Option<f64>,
    ) -> PyResult<Self> {
        guard(|| {
            let parts = EnvParts::new(
                experiment,
                cell,
                seed,
                history_discount,
                step_reward,
                capture_reward,
            )?;
            let sc = parts.stepper.scenario();
            Ok(PyParallel {
                history: History::new(sc.num_robots(), sc.num_nodes(), parts.beta),
                stepper: parts.stepper,
                episode: None,
                cell_key: parts.cell_key,
                seed: parts.seed,
                next: 0,
                beta: parts.beta,
            })
        })
    }
    /// Robots `N`.
    #[getter]
    fn num_robots(&self) -> usize {
        self.stepper.scenario().num_robots()
    }
    /// Nodes `n`.
    #[getter]
    fn num_nodes(&self) -> usize {
        self.stepper.scenario().num_nodes()
    }
    /// Actions per robot.
    #[getter]
    fn num_actions(&self) -> usize {
        self.stepper.actions().num_actions()
    }
    /// `t_max`.
    #[getter]
    fn t_max(&self) -> u32 {
        self.stepper.scenario().t_max
    }
    /// Targets `K`.
    #[getter]
    fn num_targets(&self) -> usize {
        self.stepper.scenario().target.count
    }
    /// The history discount `beta`.
    #[getter]
    fn history_discount(&self) -> f64 {
        self.beta
    }
    /// The largest value an observation entry reaches.
    #[getter]
    fn observation_high(&self) -> f64 {
        History::bound(self.beta, self.stepper.scenario().t_max)
    }
    /// Length of the state vector.
    #[getter]
    fn state_len(&self) -> usize {
        self.stepper.state_len()
    }
    /// The graph.
    #[getter]
    fn graph(&self) -> PyGraph {
        graph_of(&self.stepper)
    }
    /// `(step_reward, capture_reward)`.
    #[getter]
    fn rewards(&self) -> (f64, f64) {
        rewards_of(&self.stepper)
    }
    /// Starts the next episode (episode 0 of `seed`'s streams if given);
    /// returns (observations, masks, alive) and runs out an episode in which
    /// no robot functions at once.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Vec<Bound<'py, PyAny>>> {
        guard(|| {
            if let Some(s) = seed {
                self.seed = s;
                self.next = 0;
                self.stepper.reseed(s, self.cell_key);
            }
            let ep = self.next;
            self.next += 1;
            let e = match self.episode.as_mut() {
                Some(e) => {
                    self.stepper.reset(e, ep);
                    e
                }
                None => self.episode.insert(self.stepper.episode(ep)),
            };
            self.history.start(e.positions());
            if e.alive() == 0 {
                self.stepper.run_out(e);
            }
            self.view(py)
        })
    }
    /// One step with one action per robot (those of failed robots are
    /// ignored); returns (observations, masks, alive, reward, failed, end)
    /// with `failed` the robots that failed in this step and `end` None,
    /// "captured", "horizon" or "team_lost".
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: Vec<i64>,
    ) -> PyResult<Vec<Bound<'py, PyAny>>> {
        guard(|| {
            let e = self
                .episode
                .as_mut()
                .ok_or_else(|| EpisodeOver::new_err("no episode yet: call reset() first"))?;
            let st = self.stepper.step_actions(e, &actions).map_err(step_error)?;
            self.history.advance(st.moved, e.positions());
            let mut reward = st.reward;
            if st.end.is_none() && e.alive() == 0 {
                // only sensors are left: nobody acts any more
                reward += self.stepper.run_out(e);
            }
            let end = end_name(e.end());
            let nr = self.stepper.scenario().num_robots();
            let failed: Vec<bool> = (0..nr).map(|i| st.failed >> i & 1 == 1).collect();
            let mut out = self.view(py)?;
            out.push(reward.into_pyobject(py)?.into_any());
            out.push(PyList::new(py, failed)?.into_any());
            out.push(end.into_pyobject(py)?.into_any());
            Ok(out)
        })
    }
    /// The episode's index, its time `t`, and why it ended (or None).
    fn status(&self) -> PyResult<(u64, u32, Option<&'static str>)> {
        let e = self.live()?;
        Ok((e.index(), e.t(), end_name(e.end())))
    }
    /// `(capture_time, captured)` once the episode has ended, else None.
    fn outcome(&self) -> PyResult<Option<(u32, u32)>> {
        let e = self.live()?;
        Ok(self
            .stepper
            .outcome(e)
            .map(|o| (o.capture_time, o.captured)))
    }
    /// Node indices of the robots, the uncaught targets and the sensors.
    fn nodes(&self) -> PyResult<(Vec<usize>, Vec<usize>, Vec<usize>)> {
        let e = self.live()?;
        Ok((
            e.positions().to_vec(),
            e.targets().to_vec(),
            e.sensors().to_vec(),
        ))
    }
    /// The full state vector (float32).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let e = self.live()?;
        let mut v = vec![0f32; self.stepper.state_len()];
        self.stepper.write_state(e, &mut v);
        Ok(PyArray1::from_vec(py, v))
    }
    /// A text picture of the episode.
    fn render(&self) -> PyResult<String> {
        Ok(self.stepper.render(self.live()?))
    }
}

/// The native half of the `rmures` package.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("RunError", py.get_type::<RunError>())?;
    m.add("EpisodeOver", py.get_type::<EpisodeOver>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(load_path, m)?)?;
    m.add_function(wrap_pyfunction!(load_text, m)?)?;
    m.add_function(wrap_pyfunction!(json_to_yaml, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(exact_paths, m)?)?;
    m.add_function(wrap_pyfunction!(load_graph, m)?)?;
    m.add_function(wrap_pyfunction!(_panic_for_tests, m)?)?;
    m.add_class::<PyExperiment>()?;
    m.add_class::<PyGraph>()?;
    m.add_class::<PyVectorEnv>()?;
    m.add_class::<PyParallel>()?;
    Ok(())
}
