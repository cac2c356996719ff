//! `rmures report`: figures and a page from run directories.
//!
//! [`report`] reads run directories (or results.json files), draws one SVG
//! per figure and writes them with an `index.html` that shows them all,
//! beside the `rmures compare` tables. Every file is deterministic (the
//! same inputs give the same bytes) and written atomically.
//!
//! The pieces, in the order the data flows:
//! - [`load`]: reading results.json and learning curves, with clear errors;
//! - [`series`]: each cell's setting and series, and seeds aggregated;
//! - [`style`]: colours, markers, fonts, legends shared by every figure;
//! - [`rs_plots`]: RS against ρ and against team size, with the paper's points;
//! - [`curves`]: learning curves;
//! - [`graph_layout`] and [`graph_draw`]: the search graph with greedy paths;
//! - [`page`]: the HTML page.
//!
//! Figures are drawn with `plotters`' SVG backend alone (no font files:
//! text is SVG `<text>` that the viewer renders).
//!
//! ```no_run
//! use rmures::figures::{report, Options};
//! let opts = Options { out: "report".into(), ..Default::default() };
//! let files = report(&["docs/results/planners/table2_planners_fhpe"], &opts).unwrap();
//! println!("wrote {} files", files.len());
//! ```

pub mod curves;
pub mod graph_draw;
pub mod graph_layout;
pub mod load;
pub mod page;
pub mod rs_plots;
pub mod series;
pub mod style;

use anyhow::{bail, Context as _};
use std::path::{Path, PathBuf};

/// Which page section a figure goes to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Section {
    /// RS against ρ.
    Rho,
    /// RS against team size.
    TeamSize,
    /// Learning curves.
    Curves,
    /// Greedy paths on the graph.
    Paths,
}

/// One drawn figure.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Its file name in the output directory (`*.svg`).
    pub file: String,
    /// Where the page shows it.
    pub section: Section,
    /// Its title (also the SVG's `<title>`).
    pub title: String,
    /// The page's caption under it.
    pub caption: String,
    /// The SVG document.
    pub svg: String,
}

/// Which settings get a path drawing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PathSelection {
    /// Every setting on small graphs (at most [`graph_draw::SMALL`] nodes);
    /// on larger ones, one per graph and failure model (most robots, least ρ).
    #[default]
    Auto,
    /// Every setting with greedy paths.
    All,
    /// None.
    None,
}

impl std::str::FromStr for PathSelection {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "auto" => Ok(PathSelection::Auto),
            "all" => Ok(PathSelection::All),
            "none" => Ok(PathSelection::None),
            other => Err(format!("`{other}`: expected auto, all or none")),
        }
    }
}

/// What [`report`] does.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// The output directory (created if needed).
    pub out: PathBuf,
    /// A failure-free team-size run, for the compare tables' alive-set
    /// floor (see [`crate::paper::alive_set_floor`]).
    pub floor: Option<PathBuf>,
    /// Which path drawings to make.
    pub paths: PathSelection,
}

/// The report's files, before writing: SVGs, then `index.html`.
#[derive(Debug, Clone)]
pub struct Report {
    /// The figures, in page order.
    pub figures: Vec<Figure>,
    /// `index.html`.
    pub page: String,
    /// What could not be drawn, and why.
    pub notes: Vec<String>,
}

/// The file-name prefixes of the figures, so a rerun can drop figures it no
/// longer makes.
pub const FIGURE_PREFIXES: &[&str] = &["rs_rho_", "rs_n_", "curves_", "paths_"];

/// Builds the report of `sources` (run directories or results.json files);
/// `opts.out` is only named on the page (in the command that remakes it).
pub fn build(sources: &[impl AsRef<Path>], opts: &Options) -> anyhow::Result<Report> {
    let (floor, paths) = (opts.floor.as_deref(), opts.paths);
    let runs = load::read_runs(sources)?;
    let entries = series::entries(&runs);
    let order = series::series_order(entries.iter().map(|e| e.series.as_str()));
    let palette = style::Colours::new(&order);
    let mut notes = Vec::new();
    let mut figures = rs_plots::figures(&entries, &palette, &order)?;
    figures.extend(curves::figures(&entries, &palette, &order)?);
    figures.extend(graph_draw::figures(&entries, &order, paths, &mut notes)?);
    let mut seen = std::collections::BTreeSet::new();
    for f in &figures {
        if !seen.insert(f.file.clone()) {
            bail!("two figures would be written to {}", f.file);
        }
    }
    let learners_without_curves = entries
        .iter()
        .filter(|e| matches!(e.cell.algorithm.as_str(), "v2dn" | "vdn") && e.cell.curve.is_none())
        .count();
    if learners_without_curves > 0 {
        notes.push(format!(
            "{learners_without_curves} learner cell(s) have no learning curve: curves are read from `cellNNN-learning_curve.csv` beside a results.json named results.json (a run directory)."
        ));
    }
    if let Some(f) = floor {
        crate::paper::team_sizes(f).context("--floor")?;
    }
    let compare = match crate::paper::compare(sources, floor) {
        Ok(md) => Some(md),
        Err(e) => {
            notes.push(format!("No comparison with the paper: {e:#}."));
            None
        }
    };
    let page = page::page(
        &runs,
        &entries,
        &order,
        &figures,
        compare.as_deref(),
        &notes,
        &command_line(sources, opts),
    );
    Ok(Report {
        figures,
        page,
        notes,
    })
}

/// The `rmures report` command that makes this report (the page shows it,
/// so the page says how to regenerate it).
pub fn command_line(sources: &[impl AsRef<Path>], opts: &Options) -> String {
    let mut c = String::from("rmures report");
    for s in sources {
        c.push(' ');
        c.push_str(&s.as_ref().display().to_string());
    }
    if let Some(f) = &opts.floor {
        c.push_str(&format!(" --floor {}", f.display()));
    }
    match opts.paths {
        PathSelection::Auto => {}
        PathSelection::All => c.push_str(" --paths all"),
        PathSelection::None => c.push_str(" --paths none"),
    }
    c.push_str(&format!(" --out {}", opts.out.display()));
    c
}

/// Writes `r` into `out`: every SVG and `index.html`, atomically (all to
/// temporary names, then renamed). Figures of an earlier report in `out`
/// that this one does not make (files named like figures) are removed.
pub fn write(r: &Report, out: &Path) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create output directory {}", out.display()))?;
    let mut files: Vec<(String, Vec<u8>)> = r
        .figures
        .iter()
        .map(|f| (f.file.clone(), f.svg.clone().into_bytes()))
        .collect();
    files.push(("index.html".into(), r.page.clone().into_bytes()));
    let written = crate::report::write_files(out, &files)?;
    let keep: std::collections::BTreeSet<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    let entries =
        std::fs::read_dir(out).with_context(|| format!("cannot list {}", out.display()))?;
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let ours = name.ends_with(".svg") && FIGURE_PREFIXES.iter().any(|p| name.starts_with(p));
        if ours && !keep.contains(name.as_str()) {
            std::fs::remove_file(e.path()).with_context(|| {
                format!("cannot remove the stale figure {}", e.path().display())
            })?;
        }
    }
    Ok(written)
}

/// [`build`] then [`write()`]: the whole `rmures report`.
pub fn report(sources: &[impl AsRef<Path>], opts: &Options) -> anyhow::Result<Vec<PathBuf>> {
    let r = build(sources, opts)?;
    write(&r, &opts.out)
}
