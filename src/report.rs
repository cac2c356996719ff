//! Writing a run's results: results.json, results.csv, timings.json, the
//! resolved config, algorithm artefacts, and the terminal table.
//!
//! results.json is deterministic (no timings, no paths, no dates), so a rerun
//! of the same file gives the same bytes. Every file is written to a
//! temporary name and renamed into place, so a failed write leaves no
//! half-written file behind.

use crate::config::Experiment;
use crate::runner::{CellResult, RunOutput};
use anyhow::Context as _;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Serialize)]
struct ResultsFile<'a> {
    rmures_version: &'static str,
    name: &'a str,
    cells: &'a [CellResult],
}

/// The bytes of results.json.
pub fn results_json(exp: &Experiment, out: &RunOutput) -> String {
    results_json_named(&exp.name, out)
}

/// The bytes of results.json of an experiment called `name`.
pub fn results_json_named(name: &str, out: &RunOutput) -> String {
    let v = serde_json::to_value(ResultsFile {
        rmures_version: env!("CARGO_PKG_VERSION"),
        name,
        cells: &out.cells,
    })
    .expect("results serialise");
    let mut s = String::new();
    pretty(&v, 0, &mut s);
    s.push('\n');
    s
}

/// Pretty JSON with lists of scalars (paths, curves) kept on one line.
pub fn pretty(v: &serde_json::Value, indent: usize, out: &mut String) {
    use serde_json::Value;
    let pad = |n: usize| "  ".repeat(n);
    match v {
        Value::Array(a) if a.iter().all(|x| !x.is_array() && !x.is_object()) => {
            out.push_str(&serde_json::to_string(v).expect("json"));
        }
        Value::Array(a) if a.is_empty() => out.push_str("[]"),
        Value::Array(a) => {
            out.push_str("[\n");
            for (i, x) in a.iter().enumerate() {
                out.push_str(&pad(indent + 1));
                pretty(x, indent + 1, out);
                out.push_str(if i + 1 < a.len() { ",\n" } else { "\n" });
            }
            out.push_str(&pad(indent));
            out.push(']');
        }
        Value::Object(m) if m.is_empty() => out.push_str("{}"),
        Value::Object(m) => {
            out.push_str("{\n");
            for (i, (k, x)) in m.iter().enumerate() {
                out.push_str(&pad(indent + 1));
                out.push_str(&serde_json::to_string(k).expect("json"));
                out.push_str(": ");
                pretty(x, indent + 1, out);
                out.push_str(if i + 1 < m.len() { ",\n" } else { "\n" });
            }
            out.push_str(&pad(indent));
            out.push('}');
        }
        scalar => out.push_str(&serde_json::to_string(scalar).expect("json")),
    }
}

fn opt(v: Option<f64>) -> String {
    v.map(|x| x.to_string()).unwrap_or_default()
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// The bytes of results.csv (the scalar columns of results.json).
pub fn results_csv(out: &RunOutput) -> String {
    let mut s = String::from(
        "cell,sweep,algorithm,graph,robots,rho_pre,rho_exec,failed_robots,capture,target_motion,targets,t_max,runs,mean_capture_time,ci95_half_width,resiliency_score,capture_rate,exact_mean_capture_time,exact_resiliency_score,exact_capture_probability,mean_targets_captured,exact_mean_targets_captured\n",
    );
    for c in &out.cells {
        let sweep = serde_json::to_string(&c.sweep).unwrap_or_default();
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            c.cell,
            csv_field(&sweep),
            c.algorithm,
            csv_field(&c.graph),
            c.robots,
            c.rho_pre,
            opt(c.rho_exec),
            serde_json::to_value(c.failed_robots)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default(),
            serde_json::to_value(c.capture)
                .ok()
                .and_then(|v| v.as_str().map(String::from))
                .unwrap_or_default(),
            c.target_motion,
            c.targets,
            c.t_max,
            c.runs,
            c.mean_capture_time,
            opt(c.ci95_half_width),
            c.resiliency_score,
            c.capture_rate,
            opt(c.exact_mean_capture_time),
            opt(c.exact_resiliency_score),
            opt(c.exact_capture_probability),
            opt(c.mean_targets_captured),
            opt(c.exact_mean_targets_captured.flatten()),
        );
    }
    s
}

/// The resolved experiment as YAML, with a header naming its origin.
pub fn resolved_yaml(exp: &Experiment) -> String {
    let body = serde_yaml::to_string(&exp.resolved).unwrap_or_default();
    format!(
        "# Resolved by rmures {} from {} (defaults written out, --set applied).\n# Rerun with: rmures run <this file>\n{body}",
        env!("CARGO_PKG_VERSION"),
        exp.file
    )
}

/// Writes every output file into `dir` (created if needed).
pub fn write_run(dir: &Path, exp: &Experiment, out: &RunOutput) -> anyhow::Result<Vec<PathBuf>> {
    write_run_named(dir, &exp.name, resolved_yaml(exp).as_bytes(), out)
}

/// The results files of a run directory (besides the cells' artefacts,
/// `cellNNN-NAME`, and the cell store `cells/`).
pub const RUN_FILES: [&str; 4] = ["results.json", "results.csv", "config.yaml", "timings.json"];

/// True if `name` is a cell artefact's file name in a run directory (`cell012-weights.json`).
pub fn is_artifact_name(name: &str) -> bool {
    name.len() > 8
        && name.starts_with("cell")
        && name[4..7].bytes().all(|b| b.is_ascii_digit())
        && name.as_bytes()[7] == b'-'
}

/// As [`write_run`], for an experiment called `name` whose resolved
/// config.yaml is `config_yaml` (a merge of shards has no [`Experiment`]).
pub fn write_run_named(
    dir: &Path,
    name: &str,
    config_yaml: &[u8],
    out: &RunOutput,
) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create output directory {}", dir.display()))?;
    let mut files: Vec<(String, Vec<u8>)> = vec![
        (
            "results.json".into(),
            results_json_named(name, out).into_bytes(),
        ),
        ("results.csv".into(), results_csv(out).into_bytes()),
        ("config.yaml".into(), config_yaml.to_vec()),
        (
            "timings.json".into(),
            (serde_json::to_string_pretty(&out.timings).unwrap_or_default() + "\n").into_bytes(),
        ),
    ];
    for (cell, a) in &out.artifacts {
        files.push((format!("cell{cell:03}-{}", a.file_name), a.contents.clone()));
    }
    write_files(dir, &files)
}

/// Writes `files` (name, bytes) into the existing directory `dir`: all to
/// temporary names first, then each renamed into place, so a failed write
/// leaves no half-written file ([`crate::atomic::write_all`]).
pub fn write_files(dir: &Path, files: &[(String, Vec<u8>)]) -> anyhow::Result<Vec<PathBuf>> {
    crate::atomic::write_all(dir, files)
}

fn f3(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.3}")).unwrap_or_else(|| "-".into())
}

/// A readable table of the cells; cells reused from an earlier run are
/// marked `*` and counted below the table.
pub fn table(out: &RunOutput) -> String {
    let mut rows: Vec<[String; 11]> = vec![[
        "cell",
        "sweep",
        "algorithm",
        "N",
        "rho_pre",
        "rho_exec",
        "runs",
        "E[T] (MC)",
        "RS (MC)",
        "RS exact",
        "P(capture)",
    ]
    .map(String::from)];
    let reused = out.timings.iter().filter(|t| t.reused).count();
    for (i, c) in out.cells.iter().enumerate() {
        let mark = if out.timings.get(i).is_some_and(|t| t.reused) {
            "*"
        } else {
            ""
        };
        let sweep = if c.sweep.is_empty() {
            "-".to_string()
        } else {
            c.sweep
                .iter()
                .map(|(k, v)| format!("{}={}", k.rsplit('.').next().unwrap_or(k), v))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let p = c.exact_capture_probability.unwrap_or(c.capture_rate);
        rows.push([
            format!("{}{mark}", c.cell),
            sweep,
            c.algorithm.clone(),
            c.robots.to_string(),
            format!("{:.3}", c.rho_pre),
            c.rho_exec
                .map(|r| format!("{r:.3}"))
                .unwrap_or_else(|| "sched".into()),
            c.runs.to_string(),
            match c.ci95_half_width {
                Some(h) => format!("{:.2} ± {:.2}", c.mean_capture_time, h),
                None => format!("{:.2}", c.mean_capture_time),
            },
            format!("{:.3}", c.resiliency_score),
            f3(c.exact_resiliency_score),
            format!(
                "{p:.3}{}",
                if c.exact_capture_probability.is_some() {
                    ""
                } else {
                    " (MC)"
                }
            ),
        ]);
    }
    let widths: Vec<usize> = (0..11)
        .map(|j| rows.iter().map(|r| r[j].chars().count()).max().unwrap_or(0))
        .collect();
    let mut s = String::new();
    for (i, r) in rows.iter().enumerate() {
        let line: Vec<String> = r
            .iter()
            .zip(&widths)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect();
        let _ = writeln!(s, "{}", line.join("  ").trim_end());
        if i == 0 {
            let _ = writeln!(
                s,
                "{}",
                widths
                    .iter()
                    .map(|w| "-".repeat(*w))
                    .collect::<Vec<_>>()
                    .join("  ")
            );
        }
    }
    if reused > 0 {
        let _ = writeln!(
            s,
            "* reused from an earlier run of this directory: {reused} of {} cells",
            out.cells.len()
        );
    }
    s
}
