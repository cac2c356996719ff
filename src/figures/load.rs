//! Reading the inputs of `rmures report`: run directories (or results.json
//! files) and the learning curves beside them.
//!
//! A run directory is what `rmures run` writes (see [`crate::report`]):
//! `results.json`, and for learners `cellNNN-learning_curve.csv` with `NNN`
//! the cell index. A results.json may also be given by path; its learning
//! curves are looked for only when it is named `results.json`, in its
//! directory. Every failure says which file and what was expected, and
//! nothing here panics on bad input.

use anyhow::{bail, Context as _};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// One input: the cells of one results.json.
#[derive(Debug, Clone)]
pub struct Run {
    /// The path as the user gave it (a directory or a file).
    pub source: PathBuf,
    /// The results.json read.
    pub results: PathBuf,
    /// A short name: the directory's name, or the file's stem.
    pub short: String,
    /// The experiment's name (`name` in results.json).
    pub name: String,
    /// Its cells, in file order.
    pub cells: Vec<Cell>,
}

/// The fields of a results.json cell that the figures use.
#[derive(Debug, Clone, Deserialize)]
pub struct Cell {
    /// The cell's index in its run (`cell`).
    #[serde(rename = "cell")]
    pub index: usize,
    /// The algorithm's name.
    pub algorithm: String,
    /// The graph's name (`museum`, `office`, `grid10x10`, ...).
    pub graph: String,
    /// Team size `N`.
    pub robots: usize,
    /// Pre-deployment failure probability.
    #[serde(default)]
    pub rho_pre: f64,
    /// Per-step in-execution failure probability (absent with a schedule).
    #[serde(default)]
    pub rho_exec: Option<f64>,
    /// The steps of a failure schedule, if the cell ran one.
    #[serde(default)]
    pub failure_schedule: Option<Vec<u32>>,
    /// Number of targets.
    #[serde(default = "one")]
    pub targets: u64,
    /// The target's motion model.
    #[serde(default)]
    pub target_motion: String,
    /// The horizon.
    pub t_max: u32,
    /// The seed the cell ran with.
    #[serde(default)]
    pub seed: Option<u64>,
    /// Monte Carlo RS.
    pub resiliency_score: f64,
    /// Exact RS, when the policy could be evaluated exactly.
    #[serde(default)]
    pub exact_resiliency_score: Option<f64>,
    /// Monte Carlo 95 % half-width of `E[T]` (in steps).
    #[serde(default)]
    pub ci95_half_width: Option<f64>,
    /// Monte Carlo mean number of targets caught (several targets).
    #[serde(default)]
    pub mean_targets_captured: Option<f64>,
    /// Exact mean number of targets caught.
    #[serde(default)]
    pub exact_mean_targets_captured: Option<f64>,
    /// Its Monte Carlo 95 % half-width.
    #[serde(default)]
    pub targets_captured_ci95_half_width: Option<f64>,
    /// Monte Carlo episodes.
    #[serde(default)]
    pub runs: Option<u64>,
    /// Monte Carlo fraction of episodes with a capture by `t_max`.
    #[serde(default)]
    pub capture_rate: Option<f64>,
    /// Exact probability of a capture by `t_max`.
    #[serde(default)]
    pub exact_capture_probability: Option<f64>,
    /// Each robot's greedy (planned) path, as node labels.
    #[serde(default, deserialize_with = "label_lists")]
    pub greedy_paths: Option<Vec<Vec<String>>>,
    /// The sweep values of the cell.
    #[serde(default)]
    pub sweep: serde_json::Map<String, serde_json::Value>,
    /// The whole cell as read (for [`crate::paper::place`]).
    #[serde(skip)]
    pub raw: serde_json::Value,
    /// The learning curve beside the results, for learners.
    #[serde(skip)]
    pub curve: Option<Curve>,
}

fn one() -> u64 {
    1
}

/// Labels are integers or strings in results.json; both become text.
fn label_lists<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<Option<Vec<Vec<String>>>, D::Error> {
    let v: Option<Vec<Vec<serde_json::Value>>> = Option::deserialize(d)?;
    v.map(|paths| {
        paths
            .into_iter()
            .map(|p| {
                p.into_iter()
                    .map(|l| match l {
                        serde_json::Value::String(s) => Ok(s),
                        serde_json::Value::Number(n) => Ok(n.to_string()),
                        other => Err(serde::de::Error::custom(format!(
                            "greedy_paths: a node label is a number or a string, not {other}"
                        ))),
                    })
                    .collect()
            })
            .collect()
    })
    .transpose()
}

/// A learning curve: block means per epoch (`cellNNN-learning_curve.csv`).
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// The last epoch of each block.
    pub epoch: Vec<f64>,
    /// Mean team return over the block.
    pub ret: Vec<f64>,
    /// Mean squared TD error over the block.
    pub td: Vec<f64>,
}

/// The header `cellNNN-learning_curve.csv` starts with.
pub const CURVE_HEADER: &str = "epoch,return,mean_squared_td_error";

/// The learning-curve file of cell `index` in run directory `dir`
/// (the naming of [`crate::report::write_run`]).
pub fn curve_path(dir: &Path, index: usize) -> PathBuf {
    dir.join(format!("cell{index:03}-learning_curve.csv"))
}

/// Parses a learning-curve CSV (`file` names it in errors).
pub fn parse_curve(file: &Path, text: &str) -> anyhow::Result<Curve> {
    let mut lines = text.lines();
    match lines.next() {
        Some(h) if h.trim() == CURVE_HEADER => {}
        other => bail!(
            "{}: line 1 is {:?}; expected the header `{CURVE_HEADER}`",
            file.display(),
            other.unwrap_or("")
        ),
    }
    let mut c = Curve {
        epoch: Vec::new(),
        ret: Vec::new(),
        td: Vec::new(),
    };
    for (i, line) in lines.enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').collect();
        let parsed: Option<Vec<f64>> = fields.iter().map(|f| f.trim().parse().ok()).collect();
        match parsed {
            Some(v) if v.len() == 3 => {
                c.epoch.push(v[0]);
                c.ret.push(v[1]);
                c.td.push(v[2]);
            }
            _ => bail!(
                "{}: line {}: `{line}`; expected three numbers `epoch,return,mean_squared_td_error`",
                file.display(),
                i + 2
            ),
        }
    }
    if c.epoch.is_empty() {
        bail!("{}: no data rows after the header", file.display());
    }
    Ok(c)
}

/// Reads one input: a run directory holding results.json, or a results.json file.
pub fn read_run(source: &Path) -> anyhow::Result<Run> {
    let shown = source.display();
    let meta = std::fs::metadata(source).with_context(|| {
        format!("{shown}: cannot read (expected a run directory or a results.json)")
    })?;
    let (results, dir) = if meta.is_dir() {
        let f = source.join("results.json");
        if !f.is_file() {
            bail!(
                "{shown}: no results.json in this directory (expected a run directory written by `rmures run`, or a results.json file)"
            );
        }
        (f, Some(source.to_path_buf()))
    } else {
        let beside = (source.file_name().and_then(|n| n.to_str()) == Some("results.json"))
            .then(|| source.parent().map(Path::to_path_buf).unwrap_or_default());
        (source.to_path_buf(), beside)
    };
    let text = std::fs::read_to_string(&results)
        .with_context(|| format!("{}: cannot read", results.display()))?;
    let mut doc: serde_json::Value = serde_json::from_str(&text).with_context(|| {
        format!(
            "{}: not valid JSON (expected a results.json written by `rmures run`)",
            results.display()
        )
    })?;
    let name = doc
        .get("name")
        .and_then(|n| n.as_str())
        .unwrap_or_default()
        .to_string();
    let raw_cells = match doc.get_mut("cells").map(serde_json::Value::take) {
        Some(serde_json::Value::Array(cells)) => cells,
        _ => bail!(
            "{}: no `cells` list (expected a results.json written by `rmures run`)",
            results.display()
        ),
    };
    let mut cells = Vec::with_capacity(raw_cells.len());
    for (i, raw) in raw_cells.into_iter().enumerate() {
        let mut c: Cell = serde_json::from_value(raw.clone()).with_context(|| {
            format!(
                "{}: cell {i} (the {}th of `cells`) is not a results.json cell",
                results.display(),
                i + 1
            )
        })?;
        c.raw = raw;
        if let Some(dir) = &dir {
            let f = curve_path(dir, c.index);
            if f.is_file() {
                let t = std::fs::read_to_string(&f)
                    .with_context(|| format!("{}: cannot read", f.display()))?;
                c.curve = Some(parse_curve(&f, &t)?);
            }
        }
        cells.push(c);
    }
    if cells.is_empty() {
        bail!("{}: `cells` is empty: nothing to draw", results.display());
    }
    let short = if meta.is_dir() {
        source.file_name()
    } else if dir.is_some() {
        source.parent().and_then(Path::file_name)
    } else {
        source.file_stem()
    }
    .map(|s| s.to_string_lossy().into_owned())
    .unwrap_or_else(|| name.clone());
    Ok(Run {
        source: source.to_path_buf(),
        results,
        short,
        name,
        cells,
    })
}

/// Reads every input, refusing none and the same results.json twice.
pub fn read_runs(sources: &[impl AsRef<Path>]) -> anyhow::Result<Vec<Run>> {
    if sources.is_empty() {
        bail!("no run directory given");
    }
    let mut runs: Vec<Run> = Vec::new();
    let mut seen: Vec<(PathBuf, PathBuf)> = Vec::new();
    for s in sources {
        let run = read_run(s.as_ref())?;
        let canon = run
            .results
            .canonicalize()
            .unwrap_or_else(|_| run.results.clone());
        if let Some((_, first)) = seen.iter().find(|(c, _)| *c == canon) {
            bail!(
                "{} is given twice (also as {}): each run counts once",
                run.results.display(),
                first.display()
            );
        }
        seen.push((canon, run.source.clone()));
        runs.push(run);
    }
    Ok(runs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_curve_parses_and_bad_rows_name_their_line() {
        let f = Path::new("c.csv");
        let c = parse_curve(
            f,
            "epoch,return,mean_squared_td_error\n100,1.5,20\n200,2,3.5\n",
        )
        .unwrap();
        assert_eq!(c.epoch, vec![100.0, 200.0]);
        assert_eq!(c.ret, vec![1.5, 2.0]);
        assert_eq!(c.td, vec![20.0, 3.5]);
        let e = parse_curve(f, "epoch,return,mean_squared_td_error\n100,1.5\n").unwrap_err();
        assert!(e.to_string().contains("c.csv: line 2"), "{e}");
        let e = parse_curve(f, "a,b\n1,2\n").unwrap_err();
        assert!(e.to_string().contains("expected the header"), "{e}");
        assert!(parse_curve(f, CURVE_HEADER).is_err());
    }

    #[test]
    fn curve_files_follow_the_run_writer_naming() {
        assert_eq!(
            curve_path(Path::new("d"), 7),
            Path::new("d").join("cell007-learning_curve.csv")
        );
    }

    #[test]
    fn labels_may_be_numbers_or_strings() {
        let v = serde_json::json!({"cell": 0, "algorithm": "a", "graph": "g", "robots": 1,
            "t_max": 2, "resiliency_score": 0.5, "greedy_paths": [[1, "B", 3]]});
        let c: Cell = serde_json::from_value(v).unwrap();
        assert_eq!(
            c.greedy_paths,
            Some(vec![vec!["1".to_string(), "B".into(), "3".into()]])
        );
        assert_eq!(c.targets, 1);
    }
}
