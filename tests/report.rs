//! `rmures report`: run directories made here by tiny experiments through
//! the library, then the figures and the page checked as files: every SVG
//! parses as XML and holds the series it should, the page links every
//! figure and loads nothing from outside, a rerun gives the same bytes, and
//! bad inputs fail with messages that name the file.

use rmures::figures::{self, Options, PathSelection};
use std::path::{Path, PathBuf};

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("rmures-report-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `yaml` (with `--set` overrides) and writes its run directory `root/name`.
fn run_dir(root: &Path, name: &str, yaml: &str, sets: &[&str]) -> PathBuf {
    let sets: Vec<_> = sets.iter().map(|s| s.parse().unwrap()).collect();
    let exp = rmures::config::load_text("inline.yaml", yaml, ".".as_ref(), name, &sets)
        .unwrap_or_else(|e| panic!("{e}"));
    let out = rmures::runner::run(&exp, &Default::default(), &()).unwrap();
    let dir = root.join(name);
    rmures::report::write_run(&dir, &exp, &out).unwrap();
    dir
}

/// Fixed sweeping paths on MUSEUM under pre-deployment failures: cells of
/// the paper's Table II (exact RS, greedy paths).
const SWEEP: &str = r#"
graph: museum
robots: {count: 3, start: 1}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.1}
horizon: 2n
algorithm:
  fixed_paths:
    paths:
      - [1, 2, 4, 2, 3, 2, 1, 7, 8, 7, 6, 7, 1, 9, 10, 19, 18, 26, 25, 24, 20, 21]
      - [1, 5, 1, 9, 10, 12, 15, 14, 11, 28, 29, 34, 35, 49, 50, 52, 53, 56, 64]
      - [1, 9, 10, 27, 49, 50, 48, 47, 48, 50, 51, 50, 52, 53, 55, 54, 55]
evaluation: {runs: 100, exact: true}
sweep:
  failure.predeployment: [0.1, 0.2, 0.3]
"#;

/// Random walks by team size: Monte Carlo only (95 % intervals), several N.
const WALKS: &str = r#"
graph: office
robots: {count: 3}
target: {motion: random_walk, start: uniform_excluding_depot_neighbourhood}
failure: {predeployment: 0.1}
horizon: 2n
algorithm: random_walk
evaluation: {runs: 200}
sweep:
  robots.count: [3, 4]
  failure.predeployment: [0.1, 0.2]
"#;

/// Both learners on the Fig. 3 corridor, two seeds, short training.
const LEARNERS: &str = r#"
graph: fig3_corridor
robots: {count: 2, start: D}
target: {motion: stationary, start: {node: G}}
failure: {predeployment: 0.3}
horizon: 2
algorithm: v2dn
evaluation: {runs: 100, exact: true}
sweep:
  algorithm:
    - {v2dn: {epochs: 200, curve_every: 20, save_weights: false}}
    - {vdn: {epochs: 200, curve_every: 20, save_weights: false}}
  seed: [1, 2]
"#;

/// One cell on the Fig. 4 toy.
const ONE_CELL: &str = r#"
graph: fig4_toy
robots: {count: 2, start: D}
target: {motion: stationary, start: {weights: {A: 0.8, B: 0.2}}}
failure: {in_execution: 0.1}
horizon: 2
algorithm: {fixed_paths: {paths: [[D, A, D], [D, B, D]]}}
evaluation: {runs: 100, exact: true}
"#;

/// `rmures report INPUTS --out OUT` with the default options.
fn report_into(inputs: &[&Path], out: &Path) -> Vec<PathBuf> {
    let opts = Options {
        out: out.to_path_buf(),
        ..Default::default()
    };
    figures::report(inputs, &opts).unwrap()
}

/// The output files by name.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

fn svgs(dir: &Path) -> Vec<(String, String)> {
    files(dir)
        .into_iter()
        .filter(|(n, _)| n.ends_with(".svg"))
        .map(|(n, b)| (n, String::from_utf8(b).unwrap()))
        .collect()
}

/// The texts of a parsed SVG (legends, titles, labels), and its element names.
fn parse_svg(name: &str, svg: &str) -> (Vec<String>, Vec<String>) {
    let doc = roxmltree::Document::parse(svg).unwrap_or_else(|e| panic!("{name} is not XML: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg", "{name}");
    assert_eq!(
        root.tag_name().namespace(),
        Some("http://www.w3.org/2000/svg")
    );
    assert!(root.attribute("width").is_some() && root.attribute("viewBox").is_some());
    let texts = root
        .descendants()
        .filter(|n| n.is_element() && matches!(n.tag_name().name(), "text" | "title"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    let elements = root
        .descendants()
        .filter(|n| n.is_element())
        .map(|n| n.tag_name().name().to_string())
        .collect();
    (texts, elements)
}

/// How many `<polyline>`s are drawn in `colour` (`#RRGGBB`) `width` pixels wide.
fn lines_in(svg: &str, colour: &str, width: u32) -> usize {
    let stroke = format!("stroke=\"{colour}\" stroke-width=\"{width}\"");
    svg.lines()
        .filter(|l| l.starts_with("<polyline") && l.contains(&stroke))
        .count()
}

const V2DN: &str = "#D55E00";
const VDN: &str = "#0072B2";
const FIXED: &str = "#882255";

#[test]
fn a_table_with_seeds_and_several_runs_gives_every_figure_and_the_page_links_them() {
    let root = scratch("full");
    let sweep = run_dir(&root, "sweep", SWEEP, &[]);
    let walks = run_dir(&root, "walks", WALKS, &[]);
    let learners = run_dir(&root, "learners", LEARNERS, &[]);
    let out = root.join("report");
    let written = report_into(&[&sweep, &walks, &learners], &out);
    let svgs = svgs(&out);
    let names: Vec<&str> = svgs.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(written.len(), svgs.len() + 1, "{names:?}");
    for want in ["rs_rho_predeployment.svg", "rs_n_predeployment.svg"] {
        assert!(names.contains(&want), "no {want} in {names:?}");
    }
    // the corridor's cells (a stationary target) are a figure of their own
    assert!(
        names
            .iter()
            .any(|n| n.starts_with("rs_rho_predeployment_stationary")),
        "{names:?}"
    );
    assert!(
        names
            .iter()
            .any(|n| n.starts_with("curves_fig3_corridor_n2")),
        "{names:?}"
    );
    assert!(
        names.iter().any(|n| n.starts_with("paths_museum_n3_")),
        "{names:?}"
    );
    assert!(
        names
            .iter()
            .any(|n| n.starts_with("paths_fig3_corridor_n2_")),
        "{names:?}"
    );
    for (name, svg) in &svgs {
        let (texts, elements) = parse_svg(name, svg);
        assert!(elements.iter().any(|e| e == "title"), "{name}: no <title>");
        assert!(
            elements.iter().filter(|e| *e == "text").count() > 5,
            "{name}: no labels"
        );
        // nothing from outside: the only address is the SVG namespace
        assert_eq!(svg.matches("http").count(), 1, "{name}");
        assert!(!texts.is_empty());
    }
    let get = |n: &str| &svgs.iter().find(|(m, _)| m == n).unwrap().1;
    // RS against rho: our two series (exact fixed paths, Monte Carlo walks) and
    // the paper's points for the same Table II cells: its V2DN
    let rho = get("rs_rho_predeployment.svg");
    let (texts, _) = parse_svg("rho", rho);
    for label in [
        "fixed_paths",
        "random_walk",
        "paper: v2dn",
        "MUSEUM, N = 3",
        "OFFICE, N = 4",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "no `{label}` in {texts:?}"
        );
    }
    assert!(
        texts.iter().any(|t| t.starts_with("ρ (pre-deployment)")),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t == "RS = E[T] / t_max"), "{texts:?}");
    assert!(
        texts
            .iter()
            .any(|t| t.contains("95 % Monte Carlo interval")),
        "{texts:?}"
    );
    // one line for the fixed paths across 3 rho in its panel, plus the legend swatch
    assert_eq!(lines_in(rho, FIXED, 2), 2, "fixed_paths lines");
    // no v2dn of ours, but the paper's: a thin line in each of the 3 panels
    // with several rho (MUSEUM N = 3, OFFICE N = 3 and 4), plus the legend's
    assert_eq!(lines_in(rho, V2DN, 2), 0, "ours has no v2dn in this figure");
    assert_eq!(lines_in(rho, V2DN, 1), 4, "the paper's v2dn lines");
    // RS against N: panels by graph and rho, N on the axis
    let (texts, _) = parse_svg("n", get("rs_n_predeployment.svg"));
    assert!(
        texts.iter().any(|t| t == "team size N (robots)"),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t == "OFFICE, ρ = 0.2"), "{texts:?}");
    // learning curves: one line per learner, bands for the two seeds
    let (cname, curves) = svgs.iter().find(|(n, _)| n.starts_with("curves_")).unwrap();
    let (texts, elements) = parse_svg(cname, curves);
    assert!(texts.iter().any(|t| t == "v2dn (2 seeds)"), "{texts:?}");
    assert!(texts.iter().any(|t| t == "vdn (2 seeds)"), "{texts:?}");
    assert!(
        texts
            .iter()
            .any(|t| t == "mean squared TD error (log scale)"),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t == "training epoch"), "{texts:?}");
    // per learner: a return line and a TD line (the legend draws a third)
    assert_eq!(lines_in(curves, V2DN, 2), 3);
    assert_eq!(lines_in(curves, VDN, 2), 3);
    // bands: two per learner, plus the legend's swatch rectangles
    assert!(elements.iter().filter(|e| *e == "polygon").count() >= 4);
    // greedy paths: every node labelled, a panel per series, robots in the legend
    let (pname, paths) = svgs
        .iter()
        .find(|(n, _)| n.starts_with("paths_museum"))
        .unwrap();
    let (texts, _) = parse_svg(pname, paths);
    for label in ["1", "70", "robot 1", "robot 3", "fixed_paths", "start"] {
        assert!(texts.iter().any(|t| t == label), "{pname}: no `{label}`");
    }
    // the page: links and shows every figure, the paper's tables, no outside loads
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    for (name, _) in &svgs {
        assert!(
            page.contains(&format!("<a href=\"{name}\"><img src=\"{name}\"")),
            "{name} not on the page"
        );
    }
    assert!(
        page.contains("<h3>Table II: pre-deployment failures (RS)</h3>"),
        "no compare table"
    );
    assert!(page.contains("<td>fixed_paths</td>") || page.contains("<th>fixed_paths</th>"));
    for outside in ["<script", "http://", "https://", "@import", "url("] {
        assert!(!page.contains(outside), "the page has `{outside}`");
    }
    assert!(page.starts_with("<!DOCTYPE html>") && page.trim_end().ends_with("</html>"));
    // no temporary files left behind
    assert!(files(&out).iter().all(|(n, _)| !n.ends_with(".partial")));
}

#[test]
fn the_same_inputs_give_the_same_bytes() {
    let root = scratch("bytes");
    let sweep = run_dir(&root, "sweep", SWEEP, &[]);
    let learners = run_dir(&root, "learners", LEARNERS, &[]);
    let report = |out: &Path| {
        let opts = Options {
            out: out.to_path_buf(),
            paths: PathSelection::All,
            ..Default::default()
        };
        figures::report(&[&sweep, &learners], &opts).unwrap();
        files(out)
    };
    let a = report(&root.join("a"));
    let b = report(&root.join("b"));
    assert!(a.len() > 4);
    // the page names its output directory (in the command that remakes it)
    let unnamed = |files: &[(String, Vec<u8>)], out: &str| -> Vec<(String, Vec<u8>)> {
        let out = root.join(out).display().to_string();
        files
            .iter()
            .map(|(n, b)| {
                (
                    n.clone(),
                    String::from_utf8_lossy(b).replace(&out, "OUT").into_bytes(),
                )
            })
            .collect()
    };
    assert_eq!(unnamed(&a, "a"), unnamed(&b, "b"));
    // and into the same directory again: the very same bytes
    assert_eq!(report(&root.join("a")), a);
}

#[test]
fn one_cell_is_enough() {
    let root = scratch("one");
    let dir = run_dir(&root, "one", ONE_CELL, &[]);
    let out = root.join("report");
    report_into(&[&dir], &out);
    let svgs = svgs(&out);
    let names: Vec<&str> = svgs.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names.len(), 2, "{names:?}");
    let (_, rho) = svgs.iter().find(|(n, _)| n.starts_with("rs_rho_")).unwrap();
    let (texts, _) = parse_svg("rho", rho);
    assert!(texts.iter().any(|t| t == "FIG4_TOY, N = 2"), "{texts:?}");
    let (_, paths) = svgs
        .iter()
        .find(|(n, _)| n.starts_with("paths_fig4_toy"))
        .unwrap();
    let (texts, _) = parse_svg("paths", paths);
    for label in ["A", "B", "D", "fixed_paths", "robot 2"] {
        assert!(
            texts.iter().any(|t| t == label),
            "no `{label}` in {texts:?}"
        );
    }
    // robot 1 moves: its path (and its legend swatch)
    assert_eq!(lines_in(paths, "#E69F00", 3), 2);
    let page = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(page.contains("1 run, 1 cell."));
    // not a paper cell: the page says so rather than failing
    assert!(page.contains("No comparison with the paper"), "{page}");
}

#[test]
fn a_results_json_is_accepted_and_loose_copies_say_their_curves_are_missing() {
    let root = scratch("loose");
    let learners = run_dir(&root, "learners", LEARNERS, &[]);
    let loose = root.join("learners_seed1.json");
    std::fs::copy(learners.join("results.json"), &loose).unwrap();
    let r = figures::build(&[learners.join("results.json")], &Options::default()).unwrap();
    assert!(r.figures.iter().any(|f| f.file.starts_with("curves_")));
    assert!(
        !r.notes.iter().any(|n| n.contains("learning curve")),
        "{:?}",
        r.notes
    );
    let none = Options {
        paths: PathSelection::None,
        ..Default::default()
    };
    let r = figures::build(&[&loose], &none).unwrap();
    assert!(!r
        .figures
        .iter()
        .any(|f| f.file.starts_with("curves_") || f.file.starts_with("paths_")));
    assert!(
        r.notes
            .iter()
            .any(|n| n.contains("4 learner cell(s) have no learning curve")),
        "{:?}",
        r.notes
    );
    assert!(r.page.contains("4 learner cell(s) have no learning curve"));
}

#[test]
fn bad_inputs_fail_with_the_file_and_what_was_expected() {
    let root = scratch("bad");
    let good = run_dir(&root, "good", ONE_CELL, &[]);
    let out = root.join("report");
    let err = |inputs: &[PathBuf]| {
        let e = figures::report(
            inputs,
            &Options {
                out: out.clone(),
                ..Default::default()
            },
        )
        .unwrap_err();
        assert!(!out.exists(), "something was written for a failed report");
        format!("{e:#}")
    };
    let missing = root.join("nowhere");
    let e = err(std::slice::from_ref(&missing));
    assert!(e.contains("nowhere") && e.contains("cannot read"), "{e}");
    let empty = root.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let e = err(std::slice::from_ref(&empty));
    assert!(e.contains("no results.json in this directory"), "{e}");
    let bad = root.join("bad.json");
    let cases: [(&str, &[&str]); 4] = [
        ("{\"cells\": [", &["bad.json: not valid JSON", "EOF"]),
        ("{\"name\": \"x\"}", &["no `cells` list"]),
        (
            "{\"cells\": [{\"cell\": 0, \"algorithm\": \"a\"}]}",
            &["cell 0", "missing field `graph`"],
        ),
        ("{\"cells\": []}", &["nothing to draw"]),
    ];
    for (text, wants) in cases {
        std::fs::write(&bad, text).unwrap();
        let e = err(std::slice::from_ref(&bad));
        assert!(wants.iter().all(|w| e.contains(w)), "{text}: {e}");
    }
    let e = err(&[good.clone(), good.join("results.json")]);
    assert!(e.contains("given twice"), "{e}");
    let curves = run_dir(&root, "curves", LEARNERS, &[]);
    std::fs::write(
        curves.join("cell001-learning_curve.csv"),
        "epoch,return,mean_squared_td_error\n20,x,1\n",
    )
    .unwrap();
    let e = err(std::slice::from_ref(&curves));
    assert!(
        e.contains("cell001-learning_curve.csv: line 2") && e.contains("three numbers"),
        "{e}"
    );
    let none: &[PathBuf] = &[];
    assert!(figures::report(none, &Options::default()).is_err());
}

#[test]
fn a_rerun_replaces_its_own_stale_figures_and_keeps_other_files() {
    let root = scratch("stale");
    let dir = run_dir(&root, "one", ONE_CELL, &[]);
    let out = root.join("report");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("paths_old_setting.svg"), "<svg/>").unwrap();
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    std::fs::write(out.join("logo.svg"), "<svg/>").unwrap();
    report_into(&[&dir], &out);
    assert!(!out.join("paths_old_setting.svg").exists());
    assert!(out.join("notes.txt").exists() && out.join("logo.svg").exists());
}

#[test]
fn the_command_line_reports_and_fails_cleanly() {
    let root = scratch("cli");
    let dir = run_dir(&root, "one", ONE_CELL, &[]);
    let out = root.join("report");
    let rmures = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_rmures"))
            .args(args)
            .output()
            .unwrap()
    };
    let (dir, out_s) = (dir.to_str().unwrap(), out.to_str().unwrap());
    let ok = rmures(&["report", dir, "--out", out_s, "--paths", "none"]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(String::from_utf8_lossy(&ok.stderr).contains("index.html"));
    assert!(out.join("index.html").exists());
    assert!(!svgs(&out).iter().any(|(n, _)| n.starts_with("paths_")));
    let nowhere = root.join("nowhere");
    let bad = rmures(&["report", nowhere.to_str().unwrap(), "--out", out_s]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).starts_with("error: "));
    let help = rmures(&["report", "--help"]);
    let help = String::from_utf8_lossy(&help.stdout);
    assert!(
        help.contains("Example:") && help.contains("rmures report runs/quickstart"),
        "{help}"
    );
    let wrong = rmures(&["report", dir, "--out", out_s, "--paths", "some"]);
    assert!(String::from_utf8_lossy(&wrong.stderr).contains("expected auto, all or none"));
}

/// docs/figures is what the command its page shows makes, byte for byte
/// (so the committed figures are current, and that command regenerates them).
#[test]
fn the_committed_figures_are_what_their_page_says_made_them() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("docs/figures");
    let page = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let command = page
        .split("Made by <code>")
        .nth(1)
        .and_then(|s| s.split("</code>").next())
        .expect("the page names the command that made it");
    let mut args = command.split_whitespace();
    assert_eq!((args.next(), args.next()), (Some("rmures"), Some("report")));
    let mut sources = Vec::new();
    let mut opts = Options::default();
    while let Some(a) = args.next() {
        match a {
            "--floor" => opts.floor = Some(root.join(args.next().unwrap())),
            "--out" => opts.out = PathBuf::from(args.next().unwrap()),
            "--paths" => opts.paths = args.next().unwrap().parse().unwrap(),
            s => sources.push(root.join(s)),
        }
    }
    assert_eq!(opts.out, Path::new("docs/figures"));
    let r = figures::build(&sources, &opts).unwrap();
    // the command ran from the package root: the same paths, relative
    let made = r.page.replace(&format!("{}/", root.display()), "");
    assert!(
        made == page,
        "docs/figures/index.html is stale: rerun the command on its last line"
    );
    let committed: Vec<String> = svgs(&dir).into_iter().map(|(n, _)| n).collect();
    let made: Vec<String> = r.figures.iter().map(|f| f.file.clone()).collect();
    let mut sorted = made.clone();
    sorted.sort();
    assert_eq!(
        committed, sorted,
        "docs/figures has other figures than the command makes"
    );
    for f in &r.figures {
        let on_disk = std::fs::read_to_string(dir.join(&f.file)).unwrap();
        assert!(on_disk == f.svg, "docs/figures/{} is stale", f.file);
    }
}

/// A generator's grid keeps its coordinates: node `y W + x + 1` at column
/// x, row y (labels of one column share their x).
#[test]
fn a_grid_is_drawn_at_its_own_coordinates() {
    let root = scratch("grid");
    let yaml = r#"
graph: {grid: {width: 4, height: 3}}
robots: {count: 2, start: 1}
target: {motion: random_walk, start: uniform}
failure: {predeployment: 0.1}
horizon: 8
algorithm: {fixed_paths: {paths: [[1, 2, 3, 4, 8, 12], [1, 5, 9, 10, 11, 12]]}}
evaluation: {runs: 50, exact: true}
"#;
    let dir = run_dir(&root, "grid", yaml, &[]);
    let out = root.join("report");
    report_into(&[&dir], &out);
    let (name, svg) = svgs(&out)
        .into_iter()
        .find(|(n, _)| n.starts_with("paths_grid4x3_n2_"))
        .expect("a path figure on the grid");
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let x_of = |label: &str| -> i32 {
        doc.descendants()
            .find(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some(label))
            .and_then(|n| n.attribute("x"))
            .unwrap_or_else(|| panic!("{name}: no label {label}"))
            .parse()
            .unwrap()
    };
    assert_eq!(x_of("1"), x_of("5"));
    assert_eq!(x_of("5"), x_of("9"));
    assert!(x_of("1") < x_of("2") && x_of("2") < x_of("3") && x_of("3") < x_of("4"));
    assert!(svg.contains("nodes at the generator"));
}
