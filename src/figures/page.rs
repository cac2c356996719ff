//! The report's `index.html`: one self-contained page (inline CSS, no
//! script, no font, no network) that shows every figure (each an `<img>`
//! of its SVG file, linked to it), the `rmures compare` tables against the
//! paper, the numbers behind the points, and notes on what was not drawn.
//!
//! Nothing in it depends on the time or the machine: the same inputs give
//! the same bytes.

use super::load::Run;
use super::series::{aggregate, num, rho_of, Entry, Group, Spread};
use super::style::escape;
use super::{Figure, Section};
use std::collections::BTreeMap;
use std::fmt::Write as _;

const STYLE: &str = "body{font-family:sans-serif;max-width:1060px;margin:1.5em auto;padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em}h2{font-size:1.3em;margin-top:2em;border-bottom:1px solid #ddd}h3{font-size:1.05em}
figure{margin:1.5em 0}img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{font-size:.9em;color:#444;margin-top:.3em}
table{border-collapse:collapse;font-size:.85em;margin:.8em 0}th,td{border:1px solid #ccc;padding:.2em .5em;text-align:right}
th{background:#f3f3f3}td:first-child,th:first-child{text-align:left}
code{background:#f5f5f5;padding:0 .2em}nav li{margin:.1em 0}.note{color:#555}";

/// The sections in page order: id, heading, what they hold.
const SECTIONS: &[(Section, &str, &str, &str)] = &[
    (
        Section::Rho,
        "rho",
        "RS against ρ",
        "The paper's Fig. 4(b) style: each series' figure at each failure probability, with the paper's published figures where it has them.",
    ),
    (
        Section::TeamSize,
        "team-size",
        "RS against team size N",
        "The paper's Fig. 6(b) style: the same cells by team size.",
    ),
    (
        Section::Curves,
        "curves",
        "Learning curves",
        "The paper's Fig. 3 and Fig. 9(a) style: return and TD error during training.",
    ),
    (
        Section::Paths,
        "paths",
        "Greedy paths on the search graph",
        "The paper's Fig. 4(a) and Fig. 9(b, c) style: where each robot's planned path goes.",
    ),
];

/// The size an SVG declares (`width` and `height` of its first element).
pub fn svg_size(svg: &str) -> Option<(u32, u32)> {
    let head = &svg[..svg.find('>')?];
    let attr = |name: &str| -> Option<u32> {
        let at = head.find(&format!(" {name}=\""))? + name.len() + 3;
        head[at..].split('"').next()?.parse().ok()
    };
    Some((attr("width")?, attr("height")?))
}

/// Markdown of `rmures compare` (headings, pipe tables, `**bold**`,
/// paragraphs) as HTML.
pub fn markdown_tables(md: &str) -> String {
    let cells = |line: &str| -> Vec<String> {
        line.trim()
            .trim_matches('|')
            .split('|')
            .map(|c| inline(c.trim()))
            .collect()
    };
    let mut out = String::new();
    let mut rows: Vec<&str> = Vec::new();
    let flush = |rows: &mut Vec<&str>, out: &mut String| {
        if rows.is_empty() {
            return;
        }
        out.push_str("<table>\n");
        for (i, r) in rows.iter().enumerate() {
            if i == 1 && r.chars().all(|c| matches!(c, '|' | '-' | ':' | ' ')) {
                continue;
            }
            let tag = if i == 0 { "th" } else { "td" };
            out.push_str("<tr>");
            for c in cells(r) {
                let _ = write!(out, "<{tag}>{c}</{tag}>");
            }
            out.push_str("</tr>\n");
        }
        out.push_str("</table>\n");
        rows.clear();
    };
    for line in md.lines() {
        let t = line.trim();
        if t.starts_with('|') {
            rows.push(t);
            continue;
        }
        flush(&mut rows, &mut out);
        if let Some(h) = t.strip_prefix("### ") {
            let _ = writeln!(out, "<h3>{}</h3>", inline(h));
        } else if !t.is_empty() {
            let _ = writeln!(out, "<p class=\"note\">{}</p>", inline(t));
        }
    }
    flush(&mut rows, &mut out);
    out
}

/// Escapes text and turns `**x**` into bold.
fn inline(s: &str) -> String {
    let e = escape(s);
    let mut out = String::new();
    for (i, part) in e.split("**").enumerate() {
        if i % 2 == 1 {
            let _ = write!(out, "<strong>{part}</strong>");
        } else {
            out.push_str(part);
        }
    }
    out
}

/// The table of every plotted point: one row per series and setting.
fn points_table(entries: &[Entry], order: &[String]) -> String {
    type Row = (String, usize, Option<i64>, u32);
    type Values = Vec<(f64, Option<f64>)>;
    // per group: rows of settings, a column per series
    let mut groups: BTreeMap<&Group, BTreeMap<Row, BTreeMap<&str, Values>>> = BTreeMap::new();
    for e in entries {
        let s = &e.setting;
        groups
            .entry(&s.group)
            .or_default()
            .entry((s.graph.to_uppercase(), s.robots, s.rho, s.t_max))
            .or_default()
            .entry(e.series.as_str())
            .or_default()
            .push((e.value, e.ci));
    }
    let mut out = String::new();
    for (group, rows) in groups {
        let cols: Vec<&String> = order
            .iter()
            .filter(|s| rows.values().any(|r| r.contains_key(s.as_str())))
            .collect();
        let _ = writeln!(
            out,
            "<h3>{}: {}</h3>\n<table>\n<tr><th>graph</th><th>N</th><th>ρ</th><th>t_max</th>{}</tr>",
            escape(&group.title()),
            escape(group.quantity.axis()),
            cols.iter()
                .map(|c| format!("<th>{}</th>", escape(c)))
                .collect::<String>()
        );
        for ((graph, n, rho, t_max), series) in &rows {
            let _ = write!(
                out,
                "<tr><td>{}</td><td>{n}</td><td>{}</td><td>{t_max}</td>",
                escape(graph),
                rho.map(|r| num(rho_of(r))).unwrap_or_else(|| "-".into()),
            );
            for c in &cols {
                let cell = series
                    .get(c.as_str())
                    .and_then(|v| aggregate(v))
                    .map(|p| match p.spread {
                        Spread::Exact => format!("{:.3}", p.mean),
                        Spread::Ci95 => format!("{:.3} ±{:.3}", p.mean, (p.hi - p.lo) / 2.0),
                        Spread::MinMax => {
                            format!("{:.3} ({:.3}-{:.3}, {} seeds)", p.mean, p.lo, p.hi, p.n)
                        }
                    })
                    .unwrap_or_else(|| "-".into());
                let _ = write!(out, "<td>{cell}</td>");
            }
            out.push_str("</tr>\n");
        }
        out.push_str("</table>\n");
    }
    out
}

/// The whole page.
pub fn page(
    runs: &[Run],
    entries: &[Entry],
    order: &[String],
    figures: &[Figure],
    compare: Option<&str>,
    notes: &[String],
    command: &str,
) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>rmures report</title>\n<style>\n{STYLE}\n</style>\n</head>\n<body>\n<h1>rmures report</h1>"
    );
    let cells: usize = runs.iter().map(|r| r.cells.len()).sum();
    let _ = writeln!(
        h,
        "<p>{} run{}, {cells} cell{}. RS is the resiliency score E[T] / t_max of the R-FAC paper (Guo et al., IEEE T-RO): the expected capture time over the horizon, smaller is better; exact where the run evaluated the policy exactly, else Monte Carlo.</p>",
        runs.len(),
        if runs.len() == 1 { "" } else { "s" },
        if cells == 1 { "" } else { "s" }
    );
    // a long list of inputs folds away (no script: <details>)
    let fold = runs.len() > 6;
    if fold {
        let _ = writeln!(h, "<details><summary>The {} inputs</summary>", runs.len());
    }
    h.push_str("<ul>\n");
    for r in runs {
        let curves = r.cells.iter().filter(|c| c.curve.is_some()).count();
        let _ = writeln!(
            h,
            "<li><code>{}</code>: experiment <code>{}</code>, {} cell{}{}</li>",
            escape(&r.source.display().to_string()),
            escape(&r.name),
            r.cells.len(),
            if r.cells.len() == 1 { "" } else { "s" },
            if curves > 0 {
                format!(
                    ", {curves} learning curve{}",
                    if curves == 1 { "" } else { "s" }
                )
            } else {
                String::new()
            }
        );
    }
    h.push_str("</ul>\n");
    if fold {
        h.push_str("</details>\n");
    }
    h.push_str("<nav><h2>Contents</h2>\n<ul>\n");
    if compare.is_some() {
        h.push_str("<li><a href=\"#paper\">Against the paper's tables</a></li>\n");
    }
    for (section, id, heading, _) in SECTIONS {
        let figs: Vec<&Figure> = figures.iter().filter(|f| f.section == *section).collect();
        if figs.is_empty() {
            continue;
        }
        let _ = writeln!(h, "<li><a href=\"#{id}\">{heading}</a>\n<ul>");
        for f in figs {
            let _ = writeln!(
                h,
                "<li><a href=\"#{}\">{}</a></li>",
                anchor(&f.file),
                escape(&f.title)
            );
        }
        h.push_str("</ul></li>\n");
    }
    h.push_str("<li><a href=\"#numbers\">The plotted numbers</a></li>\n");
    if !notes.is_empty() {
        h.push_str("<li><a href=\"#notes\">Notes</a></li>\n");
    }
    h.push_str("</ul>\n</nav>\n");
    if let Some(md) = compare {
        h.push_str("<section id=\"paper\">\n<h2>Against the paper's tables</h2>\n<p>The tables of <code>rmures compare</code> for the same inputs: exact RS unless a ± gives the Monte Carlo 95 % half-width, several seeds as mean (min-max, n = how many); <em>paper best</em> is the best figure of any algorithm in the paper.</p>\n");
        h.push_str(&markdown_tables(md));
        h.push_str("</section>\n");
    }
    for (section, id, heading, blurb) in SECTIONS {
        let figs: Vec<&Figure> = figures.iter().filter(|f| f.section == *section).collect();
        if figs.is_empty() {
            continue;
        }
        let _ = writeln!(
            h,
            "<section id=\"{id}\">\n<h2>{heading}</h2>\n<p>{}</p>",
            escape(blurb)
        );
        for f in figs {
            let (w, ht) = svg_size(&f.svg).unwrap_or((960, 600));
            let file = escape(&f.file);
            let _ = writeln!(
                h,
                "<figure id=\"{}\">\n<a href=\"{file}\"><img src=\"{file}\" width=\"{w}\" height=\"{ht}\" alt=\"{}\"></a>\n<figcaption>{}</figcaption>\n</figure>",
                anchor(&f.file),
                escape(&f.title),
                escape(&f.caption)
            );
        }
        h.push_str("</section>\n");
    }
    h.push_str("<section id=\"numbers\">\n<h2>The plotted numbers</h2>\n<p>Every point of the figures: the mean over a series' cells (seeds) in one setting; exact unless a ± gives the Monte Carlo 95 % half-width of one run; several seeds as mean (min-max, how many seeds).</p>\n");
    h.push_str(&points_table(entries, order));
    h.push_str("</section>\n");
    if !notes.is_empty() {
        h.push_str("<section id=\"notes\">\n<h2>Notes</h2>\n<ul>\n");
        for n in notes {
            let _ = writeln!(h, "<li>{}</li>", escape(n));
        }
        h.push_str("</ul>\n</section>\n");
    }
    let _ = writeln!(
        h,
        "<p class=\"note\">Made by <code>{}</code>; the same inputs give the same files.</p>\n</body>\n</html>",
        escape(command)
    );
    h
}

/// A figure's anchor on the page.
fn anchor(file: &str) -> String {
    format!("fig-{}", file.trim_end_matches(".svg"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compare_markdown_becomes_tables() {
        let md = "\n### Table II: x\n\n| graph | N |\n|---|---|\n| MUSEUM | **yes** |\n\n(2 cell(s) match no cell.)\n";
        let h = markdown_tables(md);
        assert!(h.contains("<h3>Table II: x</h3>"), "{h}");
        assert!(h.contains("<tr><th>graph</th><th>N</th></tr>"), "{h}");
        assert!(
            h.contains("<tr><td>MUSEUM</td><td><strong>yes</strong></td></tr>"),
            "{h}"
        );
        assert!(!h.contains("---"), "{h}");
        assert!(
            h.contains("<p class=\"note\">(2 cell(s) match no cell.)</p>"),
            "{h}"
        );
    }

    #[test]
    fn an_svg_declares_its_size() {
        let s = "<svg width=\"640\" height=\"480\" viewBox=\"0 0 640 480\" xmlns=\"http://www.w3.org/2000/svg\">\n</svg>";
        assert_eq!(svg_size(s), Some((640, 480)));
        assert_eq!(svg_size("<svg>"), None);
    }
}
