//! The R-FAC paper's published figures (Tables II-V and the authors' failure
//! schedules), carried in the project's own format (`src/paper/figures.yaml`,
//! compiled into the binary), and the comparison of runs against them that
//! `rmures compare` prints.
//!
//! A cell is matched to the paper by what it ran: several targets are Table
//! IV, a reactive target Table V, a failure schedule Table III as the
//! authors' code ran it, per-step in-execution failures Table III as the
//! paper's text states it, pre-deployment failures Table II. Cells of
//! several results files with the same key and algorithm (training seeds)
//! are averaged and shown as `mean (min-max)`.

use anyhow::Context as _;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::sync::OnceLock;

/// One RS row of Table II or III.
#[derive(Debug, Clone, Deserialize)]
pub struct RsRow {
    /// `museum` or `office`.
    pub graph: String,
    /// Team size `N`.
    pub robots: usize,
    /// The failure probability of the row.
    pub rho: f64,
    /// Every algorithm's RS, by rmures's algorithm names.
    pub rs: BTreeMap<String, f64>,
}

/// One row of Table IV (multi-target) or V (adversarial): V2DN only.
#[derive(Debug, Clone, Deserialize)]
pub struct V2dnRow {
    /// `predeployment` or `in_execution`.
    pub failure: String,
    /// `museum` or `office`.
    pub graph: String,
    /// Team size `N`.
    pub robots: usize,
    /// The failure probability of the row.
    pub rho: f64,
    /// Table IV: mean number of the 20 targets caught.
    #[serde(default)]
    pub v2dn_caught: Option<f64>,
    /// Table V: RS against the reactive target.
    #[serde(default)]
    pub v2dn_rs: Option<f64>,
}

/// One of the authors' failure schedules.
#[derive(Debug, Clone, Deserialize)]
pub struct Schedule {
    /// Team size `N`.
    pub robots: usize,
    /// The Table III column it stands for.
    pub rho: f64,
    /// The steps at which one functioning robot fails.
    pub steps: Vec<u32>,
}

/// Everything in `src/paper/figures.yaml`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Figures {
    /// Table II.
    pub predeployment: Vec<RsRow>,
    /// Table III.
    pub in_execution: Vec<RsRow>,
    /// Table IV.
    pub multi_target: Vec<V2dnRow>,
    /// Table V.
    pub adversarial: Vec<V2dnRow>,
    /// The authors' schedules (baselines.md divergence 7).
    pub schedules: Vec<Schedule>,
}

/// The paper's figures.
pub fn figures() -> &'static Figures {
    static F: OnceLock<Figures> = OnceLock::new();
    F.get_or_init(|| {
        serde_yaml::from_str(include_str!("paper/figures.yaml"))
            .expect("src/paper/figures.yaml parses (tested)")
    })
}

/// Which of the paper's tables a cell belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Table {
    /// Table II: pre-deployment failures.
    PreDeployment,
    /// Table III as the paper's text states it: independent per-step failures.
    InExecution,
    /// Table III as the authors' code ran it: failure schedules.
    InExecutionSchedule,
    /// Table IV: 20 targets (`true`: pre-deployment failures).
    MultiTarget(bool),
    /// Table V: the reactive adversarial target (`true`: pre-deployment failures).
    Adversarial(bool),
}

impl Table {
    fn title(self) -> String {
        let pre = |p: bool| if p { "pre-deployment" } else { "in-execution" };
        match self {
            Table::PreDeployment => "Table II: pre-deployment failures (RS)".into(),
            Table::InExecution => {
                "Table III, the paper's text: independent per-step failures (RS)".into()
            }
            Table::InExecutionSchedule => {
                "Table III, the authors' code: failure schedules (RS)".into()
            }
            Table::MultiTarget(p) => {
                format!("Table IV: targets caught of 20, {} failures", pre(p))
            }
            Table::Adversarial(p) => {
                format!(
                    "Table V: reactive adversarial target, {} failures (RS)",
                    pre(p)
                )
            }
        }
    }
    /// Is a larger figure better (targets caught)?
    fn larger_is_better(self) -> bool {
        matches!(self, Table::MultiTarget(_))
    }
}

/// A cell's place in the paper: table, graph, `N`, `rho` (rounded to 1e-4).
pub type Key = (Table, String, usize, i64);

fn rho_key(rho: f64) -> i64 {
    (rho * 1e4).round() as i64
}

/// The paper's figures for a key: every algorithm's, by name.
pub fn paper_figures(key: &Key) -> BTreeMap<String, f64> {
    let f = figures();
    let (table, graph, robots, rho) = key;
    let same = |g: &str, n: usize, r: f64| g == graph && n == *robots && rho_key(r) == *rho;
    let rs_rows = |rows: &[RsRow]| {
        rows.iter()
            .find(|r| same(&r.graph, r.robots, r.rho))
            .map(|r| r.rs.clone())
            .unwrap_or_default()
    };
    let v2dn_rows = |rows: &[V2dnRow], pre: bool, caught: bool| {
        rows.iter()
            .find(|r| (r.failure == "predeployment") == pre && same(&r.graph, r.robots, r.rho))
            .and_then(|r| if caught { r.v2dn_caught } else { r.v2dn_rs })
            .map(|v| BTreeMap::from([("v2dn".to_string(), v)]))
            .unwrap_or_default()
    };
    match table {
        Table::PreDeployment => rs_rows(&f.predeployment),
        Table::InExecution | Table::InExecutionSchedule => rs_rows(&f.in_execution),
        Table::MultiTarget(pre) => v2dn_rows(&f.multi_target, *pre, true),
        Table::Adversarial(pre) => v2dn_rows(&f.adversarial, *pre, false),
    }
}

/// One result of ours for a key.
#[derive(Debug, Clone)]
struct Ours {
    values: Vec<f64>,
    /// Monte Carlo half-width of the 95 % interval, when the figure is not
    /// exact (the widest of the values').
    ci: Option<f64>,
}

/// Where a results.json cell sits in the paper, and its figure (exact where
/// the run has one) with the Monte Carlo 95 % half-width otherwise.
pub fn place(cell: &serde_json::Value) -> Option<(Key, f64, Option<f64>)> {
    let num = |k: &str| cell.get(k).and_then(serde_json::Value::as_f64);
    let graph = cell.get("graph")?.as_str()?.to_lowercase();
    let robots = cell.get("robots")?.as_u64()? as usize;
    let targets = cell.get("targets").and_then(|v| v.as_u64()).unwrap_or(1);
    let rho_pre = num("rho_pre").unwrap_or(0.0);
    let rho_exec = num("rho_exec").unwrap_or(0.0);
    let schedule: Option<Vec<u32>> = cell
        .get("failure_schedule")
        .and_then(|v| serde_json::from_value(v.clone()).ok());
    let reactive = cell
        .get("target_motion")
        .and_then(|v| v.as_str())
        .is_some_and(|m| m.contains("reactive"));
    let t_max = num("t_max").unwrap_or(1.0);
    let rs = || {
        num("exact_resiliency_score")
            .map(|v| (v, None))
            .or_else(|| {
                Some((
                    num("resiliency_score")?,
                    num("ci95_half_width").map(|c| c / t_max),
                ))
            })
    };
    let pre = rho_pre > 0.0;
    let rho = if pre { rho_pre } else { rho_exec };
    let (table, rho, (value, ci)) = if targets == 20 {
        let caught = num("exact_mean_targets_captured")
            .map(|v| (v, None))
            .or_else(|| {
                Some((
                    num("mean_targets_captured")?,
                    num("targets_captured_ci95_half_width"),
                ))
            })?;
        (Table::MultiTarget(pre), rho, caught)
    } else if targets > 1 {
        return None; // the paper's multi-target table has 20 targets
    } else if reactive {
        (Table::Adversarial(pre), rho, rs()?)
    } else if let (Some(steps), false) = (schedule, pre) {
        let s = figures()
            .schedules
            .iter()
            .find(|s| s.robots == robots && s.steps == steps)?;
        (Table::InExecutionSchedule, s.rho, rs()?)
    } else if rho_exec > 0.0 && !pre {
        (Table::InExecution, rho_exec, rs()?)
    } else if pre && rho_exec == 0.0 {
        (Table::PreDeployment, rho_pre, rs()?)
    } else {
        return None;
    };
    Some(((table, graph, robots, rho_key(rho)), value, ci))
}

/// The cells of a results.json file (or of a run directory holding one).
pub fn read_cells(f: &Path) -> anyhow::Result<Vec<serde_json::Value>> {
    let path = if f.is_dir() {
        f.join("results.json")
    } else {
        f.to_path_buf()
    };
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("{}: cannot read", path.display()))?;
    let mut v: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a results.json", path.display()))?;
    match v.get_mut("cells").map(serde_json::Value::take) {
        Some(serde_json::Value::Array(cells)) => Ok(cells),
        _ => anyhow::bail!("{}: no `cells` list (not a results.json)", path.display()),
    }
}

/// Table II's alive-set floor. Under pre-deployment failures any policy's RS
/// is the mixture over the deployed team of what it achieves with that team,
/// and with no failures left a policy observes only "not caught yet", so its
/// best is a fixed plan: `RS >= rho^N + sum_k C(N, k) (1 - rho)^k rho^(N - k)
/// OPT_k`. `team[(graph, k)]` holds our best no-failure RS with `k` robots,
/// an upper bound on `OPT_k`, so the result estimates the floor.
pub fn alive_set_floor(
    team: &BTreeMap<(String, usize), f64>,
    graph: &str,
    n: usize,
    rho: f64,
) -> Option<f64> {
    let mut floor = rho.powi(n as i32);
    let mut choose = 1.0;
    for k in 1..=n {
        choose *= (n + 1 - k) as f64 / k as f64;
        let opt = team.get(&(graph.to_string(), k))?;
        floor += choose * (1.0 - rho).powi(k as i32) * rho.powi((n - k) as i32) * opt;
    }
    Some(floor)
}

/// The no-failure figures of a team-size run (`experiments/team_size_no_failures.yaml`),
/// by (graph, robots).
pub fn team_sizes(f: &Path) -> anyhow::Result<BTreeMap<(String, usize), f64>> {
    let mut out = BTreeMap::new();
    for c in read_cells(f)? {
        let num = |k: &str| c.get(k).and_then(serde_json::Value::as_f64);
        let failure_free = num("rho_pre") == Some(0.0)
            && num("rho_exec") == Some(0.0)
            && c.get("targets").and_then(|v| v.as_u64()) == Some(1);
        let (Some(g), Some(n), Some(rs)) = (
            c.get("graph").and_then(|v| v.as_str()),
            c.get("robots").and_then(|v| v.as_u64()),
            num("exact_resiliency_score").or_else(|| num("resiliency_score")),
        ) else {
            continue;
        };
        if failure_free {
            let e = out.entry((g.to_lowercase(), n as usize)).or_insert(rs);
            *e = e.min(rs);
        }
    }
    if out.is_empty() {
        anyhow::bail!(
            "{}: no failure-free single-target cell to take team sizes from",
            f.display()
        );
    }
    Ok(out)
}

/// The markdown comparison of every cell of `files` (results.json files, or
/// directories holding one) with the paper: one table per paper table, one
/// row per paper cell we have, one column per algorithm of ours, then the
/// paper's figures for the same algorithms, its best figure and whether the
/// best of ours beats it. With `floor` (a [`team_sizes`] run), Table II
/// rows also show the [`alive_set_floor`].
pub fn compare(files: &[impl AsRef<Path>], floor: Option<&Path>) -> anyhow::Result<String> {
    let team = floor.map(team_sizes).transpose()?;
    let mut ours: BTreeMap<Key, BTreeMap<String, Ours>> = BTreeMap::new();
    let mut algos: Vec<String> = Vec::new();
    let mut unplaced = 0usize;
    for f in files {
        for c in &read_cells(f.as_ref())? {
            let Some(alg) = c.get("algorithm").and_then(|a| a.as_str()) else {
                continue;
            };
            let Some((key, value, ci)) = place(c) else {
                unplaced += 1;
                continue;
            };
            for (column, value, ci) in columns(c, alg, key.0, value, ci) {
                if !algos.contains(&column) {
                    algos.push(column.clone());
                }
                let e = ours
                    .entry(key.clone())
                    .or_default()
                    .entry(column)
                    .or_insert(Ours {
                        values: Vec::new(),
                        ci: None,
                    });
                e.values.push(value);
                // the widest interval of the values (a mean with any Monte Carlo
                // value in it is not exact)
                e.ci = match (e.ci, ci) {
                    (Some(a), Some(b)) => Some(a.max(b)),
                    (a, b) => a.or(b),
                };
            }
        }
    }
    let mut out = String::new();
    let mut current: Option<Table> = None;
    for (key, got) in &ours {
        let paper = paper_figures(key);
        if paper.is_empty() {
            unplaced += got.values().map(|o| o.values.len()).sum::<usize>();
            continue;
        }
        let table = key.0;
        let better = |a: f64, b: f64| {
            if table.larger_is_better() {
                a > b
            } else {
                a < b
            }
        };
        let cols: Vec<&String> = algos
            .iter()
            .filter(|a| ours_in_table(&ours, table, a))
            .collect();
        let mut paper_cols: Vec<&String> = Vec::new();
        for a in &cols {
            if let Some((name, _)) = paper.get_key_value(base_name(a)) {
                if !paper_cols.contains(&name) {
                    paper_cols.push(name);
                }
            }
        }
        if current != Some(table) {
            current = Some(table);
            let _ = writeln!(out, "\n### {}\n", table.title());
            let mut head = vec!["graph".to_string(), "N".into(), "rho".into()];
            head.extend(cols.iter().map(|a| a.to_string()));
            head.extend(paper_cols.iter().map(|a| format!("paper {a}")));
            let with_floor = team.is_some() && table == Table::PreDeployment;
            if with_floor {
                head.push("alive-set floor".into());
            }
            head.push("paper best".into());
            head.push("ours beat it".into());
            let _ = writeln!(out, "| {} |", head.join(" | "));
            let _ = writeln!(out, "|{}", "---|".repeat(head.len()));
        }
        let (best_alg, best) = paper
            .iter()
            .fold(None::<(&String, f64)>, |acc, (a, &v)| match acc {
                Some((_, b)) if !better(v, b) => acc,
                _ => Some((a, v)),
            })
            .expect("non-empty");
        let mut row = vec![
            key.1.to_uppercase(),
            key.2.to_string(),
            format!("{}", key.3 as f64 / 1e4),
        ];
        let mut figures: Vec<(f64, Option<f64>)> = Vec::new();
        for a in &cols {
            row.push(match got.get(*a) {
                None => "-".into(),
                Some(o) => {
                    let mean = o.values.iter().sum::<f64>() / o.values.len() as f64;
                    figures.push((mean, o.ci));
                    fmt_ours(o, mean)
                }
            });
        }
        row.extend(paper_cols.iter().map(|a| format!("{:.3}", paper[*a])));
        if let (Some(team), Table::PreDeployment) = (&team, table) {
            row.push(
                alive_set_floor(team, &key.1, key.2, key.3 as f64 / 1e4)
                    .map_or("-".into(), |f| format!("{f:.3}")),
            );
        }
        row.push(format!("{best:.3} ({best_alg})"));
        row.push(verdict(&figures, best, table.larger_is_better()).into());
        let _ = writeln!(out, "| {} |", row.join(" | "));
    }
    if unplaced > 0 {
        let _ = writeln!(
            out,
            "\n({unplaced} cell(s) match no cell of the paper's tables and are left out.)"
        );
    }
    if current.is_none() {
        anyhow::bail!("no cell of these results matches a cell of the paper's Tables II-V");
    }
    Ok(out)
}

/// Do our `figures` (value, Monte Carlo 95 % half-width if not exact) beat
/// the paper's `best`? `**yes**` when one does beyond its interval (an exact
/// one by its value), `within noise` when one does only by its mean, `no`
/// when none does, `-` with none.
fn verdict(figures: &[(f64, Option<f64>)], best: f64, larger_is_better: bool) -> &'static str {
    let beats = |v: f64| if larger_is_better { v > best } else { v < best };
    let sure = |&(v, ci): &(f64, Option<f64>)| {
        let ci = ci.unwrap_or(0.0);
        beats(if larger_is_better { v - ci } else { v + ci })
    };
    if figures.is_empty() {
        "-"
    } else if figures.iter().any(sure) {
        "**yes**"
    } else if figures.iter().any(|&(v, _)| beats(v)) {
        "within noise"
    } else {
        "no"
    }
}

/// The columns a cell fills: its algorithm's figure; under test-time
/// exploration (`test_epsilon`) that Monte Carlo figure as `ALG eps=E` and the
/// same policy's greedy exact figure (`greedy_exact_*`) as `ALG greedy`.
fn columns(
    c: &serde_json::Value,
    alg: &str,
    table: Table,
    value: f64,
    ci: Option<f64>,
) -> Vec<(String, f64, Option<f64>)> {
    let Some(eps) = c.get("test_epsilon").and_then(serde_json::Value::as_f64) else {
        return vec![(alg.to_string(), value, ci)];
    };
    let mut out = vec![(format!("{alg} eps={eps}"), value, ci)];
    let greedy = match table {
        Table::MultiTarget(_) => "greedy_exact_mean_targets_captured",
        _ => "greedy_exact_resiliency_score",
    };
    if let Some(g) = c.get(greedy).and_then(serde_json::Value::as_f64) {
        out.push((format!("{alg} greedy"), g, None));
    }
    out
}

/// The algorithm of a column (`v2dn` of `v2dn eps=0.1`).
fn base_name(column: &str) -> &str {
    column.split(' ').next().unwrap_or(column)
}

fn ours_in_table(ours: &BTreeMap<Key, BTreeMap<String, Ours>>, table: Table, alg: &str) -> bool {
    ours.iter()
        .any(|(k, g)| k.0 == table && g.contains_key(alg))
}

fn fmt_ours(o: &Ours, mean: f64) -> String {
    let mut s = format!("{mean:.3}");
    if o.values.len() > 1 {
        let lo = o.values.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = o.values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        // the spread and how many figures (training seeds) it is over:
        // tables mix cells of 3 seeds with cells of more
        let _ = write!(s, " ({lo:.3}-{hi:.3}, n={})", o.values.len());
    } else if let Some(ci) = o.ci {
        let _ = write!(s, " ±{ci:.3}");
    }
    s
}

/// The line that opens the block [`write_into`] replaces.
pub const BLOCK_BEGIN: &str = "<!-- rmures compare: begin -->";
/// The line that closes it.
pub const BLOCK_END: &str = "<!-- rmures compare: end -->";

/// Replace the text between the [`BLOCK_BEGIN`] and [`BLOCK_END`] lines of
/// `file` (a markdown document, e.g. docs/results.md) with `text`, so that
/// documented tables are regenerated by one command rather than pasted. The
/// file is written to a temporary name and renamed into place: a failure
/// leaves it as it was.
pub fn write_into(file: &Path, text: &str) -> anyhow::Result<()> {
    let doc =
        std::fs::read_to_string(file).with_context(|| format!("cannot read {}", file.display()))?;
    let lines: Vec<&str> = doc.lines().collect();
    let line_of = |marker: &str| {
        let hits: Vec<usize> = lines
            .iter()
            .enumerate()
            .filter(|(_, l)| l.trim() == marker)
            .map(|(i, _)| i)
            .collect();
        match hits[..] {
            [one] => Ok(one),
            [] => anyhow::bail!(
                "{}: no line `{marker}`; put the block's two marker lines where the tables belong",
                file.display()
            ),
            _ => anyhow::bail!(
                "{}: `{marker}` appears on lines {}; it must appear once",
                file.display(),
                hits.iter()
                    .map(|i| (i + 1).to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }
    };
    let (begin, end) = (line_of(BLOCK_BEGIN)?, line_of(BLOCK_END)?);
    if end < begin {
        anyhow::bail!(
            "{}: `{BLOCK_END}` (line {}) comes before `{BLOCK_BEGIN}` (line {})",
            file.display(),
            end + 1,
            begin + 1
        );
    }
    // keep the file's line ending and whether it ends with one
    let eol = if doc.contains("\r\n") { "\r\n" } else { "\n" };
    let mut out: Vec<&str> = lines[..=begin].to_vec();
    out.push("");
    out.extend(text.trim().lines());
    out.push("");
    out.extend(&lines[end..]);
    let mut out = out.join(eol);
    if doc.ends_with('\n') {
        out.push_str(eol);
    }
    let name = file
        .file_name()
        .map_or("doc".into(), |n| n.to_string_lossy().into_owned());
    let tmp = file.with_file_name(format!(".{name}.partial"));
    let written = std::fs::write(&tmp, out)
        .with_context(|| format!("cannot write {}", tmp.display()))
        .and_then(|()| {
            std::fs::rename(&tmp, file).with_context(|| format!("cannot write {}", file.display()))
        });
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_figures_parse_and_are_complete() {
        let f = figures();
        assert_eq!(f.predeployment.len(), 18);
        assert_eq!(f.in_execution.len(), 18);
        assert_eq!(f.multi_target.len(), 36);
        assert_eq!(f.adversarial.len(), 36);
        assert_eq!(f.schedules.len(), 9);
        for r in f.predeployment.iter().chain(&f.in_execution) {
            assert_eq!(r.rs.len(), 8, "{r:?}");
            assert!(r.rs.values().all(|&v| v > 0.0 && v < 1.0));
        }
        // spot checks against the paper
        assert_eq!(f.predeployment[0].rs["v2dn"], 0.169);
        let key = (Table::InExecutionSchedule, "museum".to_string(), 3, 400);
        assert_eq!(paper_figures(&key)["v2dn"], 0.214);
        for s in &f.schedules {
            assert_eq!(s.steps.len(), s.robots - 1);
        }
    }

    #[test]
    fn the_floor_mixes_team_sizes_binomially() {
        let team = BTreeMap::from([(("g".to_string(), 1), 0.5), (("g".to_string(), 2), 0.3)]);
        // rho^2 * 1 + 2 rho (1 - rho) * 0.5 + (1 - rho)^2 * 0.3, at rho = 0.1
        let want = 0.01 + 0.18 * 0.5 + 0.81 * 0.3;
        assert!((alive_set_floor(&team, "g", 2, 0.1).unwrap() - want).abs() < 1e-12);
        assert_eq!(alive_set_floor(&team, "g", 3, 0.1), None);
    }

    #[test]
    fn a_monte_carlo_figure_beats_the_paper_only_beyond_its_interval() {
        // smaller is better
        assert_eq!(verdict(&[(0.20, None)], 0.21, false), "**yes**");
        assert_eq!(verdict(&[(0.20, Some(0.02))], 0.21, false), "within noise");
        assert_eq!(verdict(&[(0.20, Some(0.005))], 0.21, false), "**yes**");
        assert_eq!(
            verdict(&[(0.25, None), (0.20, Some(0.02))], 0.21, false),
            "within noise"
        );
        assert_eq!(
            verdict(&[(0.20, Some(0.02)), (0.209, None)], 0.21, false),
            "**yes**"
        );
        assert_eq!(
            verdict(&[(0.22, None), (0.23, Some(0.1))], 0.21, false),
            "no"
        );
        assert_eq!(verdict(&[], 0.21, false), "-");
        // larger is better (targets caught)
        assert_eq!(verdict(&[(15.0, Some(0.3))], 14.5, true), "**yes**");
        assert_eq!(verdict(&[(15.0, Some(0.6))], 14.5, true), "within noise");
        assert_eq!(verdict(&[(14.0, None)], 14.5, true), "no");
    }

    #[test]
    fn write_into_replaces_only_the_block_and_refuses_a_missing_marker() {
        let dir = std::env::temp_dir().join(format!("rmures-write-into-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("doc.md");
        let doc = format!("# Title\nintro\n{BLOCK_BEGIN}\nold table\nmore\n{BLOCK_END}\ntail\n");
        std::fs::write(&f, &doc).unwrap();
        write_into(&f, "| new |\n").unwrap();
        let got = std::fs::read_to_string(&f).unwrap();
        assert_eq!(
            got,
            format!("# Title\nintro\n{BLOCK_BEGIN}\n\n| new |\n\n{BLOCK_END}\ntail\n")
        );
        // idempotent
        write_into(&f, "| new |").unwrap();
        assert_eq!(std::fs::read_to_string(&f).unwrap(), got);
        // a file without the end marker is refused and left untouched
        std::fs::write(&f, format!("a\n{BLOCK_BEGIN}\nb\n")).unwrap();
        let e = write_into(&f, "x").unwrap_err().to_string();
        assert!(e.contains("no line") && e.contains(BLOCK_END), "{e}");
        assert_eq!(
            std::fs::read_to_string(&f).unwrap(),
            format!("a\n{BLOCK_BEGIN}\nb\n")
        );
        // so are duplicated and reversed markers
        let dup = format!("{BLOCK_BEGIN}\n{BLOCK_END}\n{BLOCK_BEGIN}\n");
        std::fs::write(&f, &dup).unwrap();
        let e = write_into(&f, "x").unwrap_err().to_string();
        assert!(e.contains("lines 1, 3"), "{e}");
        std::fs::write(&f, format!("{BLOCK_END}\n{BLOCK_BEGIN}\n")).unwrap();
        let e = write_into(&f, "x").unwrap_err().to_string();
        assert!(e.contains("comes before"), "{e}");
        // CRLF files stay CRLF, and a file without a final newline gets none
        std::fs::write(&f, format!("t\r\n  {BLOCK_BEGIN} \r\nold\r\n{BLOCK_END}")).unwrap();
        write_into(&f, "a\nb").unwrap();
        assert_eq!(
            std::fs::read_to_string(&f).unwrap(),
            format!("t\r\n  {BLOCK_BEGIN} \r\n\r\na\r\nb\r\n\r\n{BLOCK_END}")
        );
        assert!(!dir.join(".doc.md.partial").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_exploring_cell_fills_its_monte_carlo_and_its_greedy_column() {
        let dir = std::env::temp_dir().join(format!("rmures-eps-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("results.json");
        let cells = serde_json::json!({"cells": [{"algorithm": "v2dn", "graph": "museum",
            "robots": 3, "targets": 1, "t_max": 140, "rho_pre": 0.1, "rho_exec": 0.0,
            "target_motion": "random_walk", "resiliency_score": 0.25, "ci95_half_width": 2.8,
            "exact_resiliency_score": null, "test_epsilon": 0.1,
            "greedy_exact_resiliency_score": 0.2}]});
        std::fs::write(&f, cells.to_string()).unwrap();
        let out = compare(&[&f], None).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(
            out.contains("| v2dn eps=0.1 | v2dn greedy | paper v2dn |"),
            "{out}"
        );
        assert!(
            out.contains("| MUSEUM | 3 | 0.1 | 0.250 ±0.020 | 0.200 | 0.169 |"),
            "{out}"
        );
    }

    #[test]
    fn several_files_of_one_cell_give_its_mean_spread_and_count() {
        let dir = std::env::temp_dir().join(format!("rmures-seeds-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let files: Vec<_> = [0.2, 0.4, 0.3]
            .iter()
            .enumerate()
            .map(|(seed, rs)| {
                let f = dir.join(format!("seed{seed}.json"));
                let cells = serde_json::json!({"cells": [{"algorithm": "vdn", "graph": "office",
                    "robots": 4, "targets": 1, "t_max": 120, "rho_pre": 0.2, "rho_exec": 0.0,
                    "target_motion": "random_walk", "seed": seed, "resiliency_score": 0.9,
                    "ci95_half_width": 1.0, "exact_resiliency_score": rs}]});
                std::fs::write(&f, cells.to_string()).unwrap();
                f
            })
            .collect();
        let three = compare(&files, None).unwrap();
        let one = compare(&files[..1], None).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        assert!(
            three.contains("| OFFICE | 4 | 0.2 | 0.300 (0.200-0.400, n=3) |"),
            "{three}"
        );
        assert!(one.contains("| OFFICE | 4 | 0.2 | 0.200 |"), "{one}");
    }

    #[test]
    fn cells_find_their_table() {
        let cell = |extra: serde_json::Value| {
            let mut c = serde_json::json!({"graph": "museum", "robots": 3, "targets": 1, "t_max": 140,
                "rho_pre": 0.0, "rho_exec": 0.0, "target_motion": "random_walk",
                "resiliency_score": 0.3, "ci95_half_width": 1.4, "exact_resiliency_score": null});
            c.as_object_mut()
                .unwrap()
                .extend(extra.as_object().unwrap().clone());
            c
        };
        let k = |c| place(&c).map(|(k, v, ci)| (k.0, k.3, v, ci.is_some()));
        assert_eq!(
            k(cell(
                serde_json::json!({"rho_pre": 0.2, "exact_resiliency_score": 0.25})
            )),
            Some((Table::PreDeployment, 2000, 0.25, false))
        );
        assert_eq!(
            k(cell(serde_json::json!({"rho_exec": 0.06}))),
            Some((Table::InExecution, 600, 0.3, true))
        );
        assert_eq!(
            k(cell(
                serde_json::json!({"rho_exec": null, "failure_schedule": [4, 10]})
            )),
            Some((Table::InExecutionSchedule, 800, 0.3, true))
        );
        assert_eq!(
            k(cell(
                serde_json::json!({"rho_pre": 0.1, "target_motion": "reactive_adversarial"})
            )),
            Some((Table::Adversarial(true), 1000, 0.3, true))
        );
        assert_eq!(k(cell(serde_json::json!({}))), None); // no failures: not in the paper
        let caught = serde_json::json!({"rho_pre": 0.2, "targets": 20, "mean_targets_captured": 15.0,
            "targets_captured_ci95_half_width": 0.3});
        assert_eq!(
            k(cell(caught)),
            Some((Table::MultiTarget(true), 2000, 15.0, true))
        );
        assert_eq!(
            k(cell(serde_json::json!({"rho_pre": 0.2, "targets": 5}))),
            None
        );
        assert_eq!(
            k(cell(serde_json::json!({"failure_schedule": [9, 9]}))),
            None
        );
    }
}
