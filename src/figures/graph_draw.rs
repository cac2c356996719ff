//! The search graph with each robot's greedy path drawn on it (the paper's
//! Fig. 4(a) and Fig. 9(b, c) style): one figure per setting, one panel per
//! series (its lowest seed), robots in distinct colours.
//!
//! Graphs are found by name (the built-ins, `gridWxH`, `lineN`), else in
//! the run's resolved `config.yaml`; positions come from
//! [`super::graph_layout`]. Each robot's path is offset sideways by its own
//! amount, so robots sharing a corridor stay visible; its start is a square,
//! its end a disc with the robot's number.

use super::graph_layout::{edge_walks, layout};
use super::load::Run;
use super::series::{num, Entry, Quantity, Setting};
use super::style::*;
use super::{Figure, PathSelection, Section};
use crate::graph::Graph;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::{BTreeMap, BTreeSet};

/// Graphs with at most this many nodes count as small: bigger nodes and
/// labels, and every setting drawn under [`PathSelection::Auto`].
pub const SMALL: usize = 30;
/// Height of a panel's two title lines, pixels.
const TOP: i32 = 42;
/// Graphs with more nodes than this are not drawn.
pub const MAX_DRAWN: usize = 400;

/// A graph by name, or from the run's resolved config.
pub fn load_graph(name: &str, run: &Run) -> Result<Graph, String> {
    let parse = |s: &str| s.parse::<usize>().ok();
    if let Some((w, h)) = name.strip_prefix("grid").and_then(|d| d.split_once('x')) {
        if let (Some(w), Some(h)) = (parse(w), parse(h)) {
            return crate::graph::grid(w, h).map_err(|e| e.to_string());
        }
    }
    if let Some(n) = name.strip_prefix("line").and_then(parse) {
        return crate::graph::line(n).map_err(|e| e.to_string());
    }
    if crate::config::graphs::builtin_names().contains(&name) {
        return crate::config::graphs::load_named(name).map_err(|e| e.to_string());
    }
    let config = run.results.with_file_name("config.yaml");
    if run.results.file_name().and_then(|n| n.to_str()) == Some("results.json") && config.is_file()
    {
        let exp = crate::config::load(&config, &[]).map_err(|e| format!("{e:#}"))?;
        if let Some(c) = exp.cells.iter().find(|c| c.scenario.graph.name() == name) {
            return Ok((*c.scenario.graph).clone());
        }
        return Err(format!("{} has no graph named `{name}`", config.display()));
    }
    Err(format!(
        "`{name}` is not a built-in graph and {} has no config.yaml beside it",
        run.results.display()
    ))
}

/// The path figures of `entries`, by `selection`; what could not be drawn
/// goes to `notes`.
pub fn figures(
    entries: &[Entry],
    order: &[String],
    selection: PathSelection,
    notes: &mut Vec<String>,
) -> anyhow::Result<Vec<Figure>> {
    if selection == PathSelection::None {
        return Ok(Vec::new());
    }
    // per setting, per series: the cell with the lowest seed
    let mut by_setting: BTreeMap<&Setting, BTreeMap<&str, &Entry>> = BTreeMap::new();
    for e in entries.iter().filter(|e| e.cell.greedy_paths.is_some()) {
        let slot = by_setting
            .entry(&e.setting)
            .or_default()
            .entry(e.series.as_str())
            .or_insert(e);
        if e.cell.seed < slot.cell.seed {
            *slot = e;
        }
    }
    let mut graphs: BTreeMap<String, Option<Graph>> = BTreeMap::new();
    for (s, series) in &by_setting {
        if graphs.contains_key(&s.graph) {
            continue;
        }
        let run = series.values().next().expect("non-empty").run;
        let g = match load_graph(&s.graph, run) {
            Ok(g) if g.num_nodes() > MAX_DRAWN => {
                notes.push(format!(
                    "Paths on `{}` are not drawn: {} nodes is more than {MAX_DRAWN}.",
                    s.graph,
                    g.num_nodes()
                ));
                None
            }
            Ok(g) => Some(g),
            Err(e) => {
                notes.push(format!("Paths on `{}` are not drawn: {e}", s.graph));
                None
            }
        };
        graphs.insert(s.graph.clone(), g);
    }
    let chosen = choose(by_setting.keys().copied(), selection, &graphs);
    let mut layouts: BTreeMap<&str, Vec<(f64, f64)>> = BTreeMap::new();
    let mut out = Vec::new();
    for (setting, series) in &by_setting {
        if !chosen.contains(setting) {
            continue;
        }
        let Some(g) = graphs.get(&setting.graph).and_then(Option::as_ref) else {
            continue;
        };
        let pos = layouts
            .entry(setting.graph.as_str())
            .or_insert_with(|| layout(g));
        let panels: Vec<&Entry> = order
            .iter()
            .filter_map(|s| series.get(s.as_str()).copied())
            .collect();
        out.push(figure(setting, g, pos, &panels, notes)?);
    }
    Ok(out)
}

/// Which settings get a figure: all, or (auto) all on small graphs and on
/// each large graph one per failure model: the most robots, then the least ρ.
fn choose<'a>(
    settings: impl Iterator<Item = &'a Setting>,
    selection: PathSelection,
    graphs: &BTreeMap<String, Option<Graph>>,
) -> BTreeSet<&'a Setting> {
    let mut best: BTreeMap<(String, &super::series::Group), &'a Setting> = BTreeMap::new();
    let mut out = BTreeSet::new();
    for s in settings {
        let small = graphs
            .get(&s.graph)
            .and_then(Option::as_ref)
            .is_some_and(|g| g.num_nodes() <= SMALL);
        if selection == PathSelection::All || small {
            out.insert(s);
            continue;
        }
        let slot = best.entry((s.graph.clone(), &s.group)).or_insert(s);
        let rank = |x: &Setting| (std::cmp::Reverse(x.robots), x.rho, x.t_max);
        if rank(s) < rank(slot) {
            *slot = s;
        }
    }
    out.extend(best.into_values());
    out
}

fn figure(
    setting: &Setting,
    g: &Graph,
    pos: &[(f64, f64)],
    panels: &[&Entry],
    notes: &mut Vec<String>,
) -> anyhow::Result<Figure> {
    let small = g.num_nodes() <= SMALL;
    let (pw, cols) = if small { (320u32, 3) } else { (480u32, 2) };
    let cols = panels.len().clamp(1, cols);
    let rows = panels.len().div_ceil(cols).max(1);
    let title = format!(
        "Greedy paths: {}, {}",
        setting.describe(),
        setting.group.failures.title()
    );
    let note = format!(
        "paths of t_max = {} step{}; {}",
        setting.t_max,
        if setting.t_max == 1 { "" } else { "s" },
        if generator_graph(g) {
            "nodes at the generator's coordinates"
        } else {
            "node positions from the hop distances (a fixed layout: the graph has no coordinates)"
        }
    );
    // the legend, then the width that fits the frame
    let robots = panels
        .iter()
        .filter_map(|e| e.cell.greedy_paths.as_ref().map(Vec::len))
        .max()
        .unwrap_or(0);
    let mut legend: Vec<LegendItem> = (0..robots)
        .map(|r| LegendItem {
            swatch: Swatch::Path(ROBOT_COLOURS[r % ROBOT_COLOURS.len()]),
            label: format!("robot {}", r + 1),
        })
        .collect();
    legend.push(LegendItem {
        swatch: Swatch::Start,
        label: "start".into(),
    });
    legend.push(LegendItem {
        swatch: Swatch::End,
        label: "end of the path (robot number)".into(),
    });
    let frame = Frame {
        title: &title,
        note: &note,
        legend: &legend,
    };
    let width = frame.width(cols as u32 * pw);
    // as tall as the layout needs at the panel's width
    let ph = {
        let (x0, x1, y0, y1) = bounds(pos);
        let aspect = if x1 > x0 { (y1 - y0) / (x1 - x0) } else { 1.0 };
        let margin = if small { 40.0 } else { 22.0 };
        let inner = (width / cols as u32) as f64 - 2.0 * margin;
        let h = TOP as f64 + 2.0 * margin + aspect * inner;
        h.clamp(if small { 150.0 } else { 300.0 }, 520.0).round() as u32
    };
    // node ids of every path, unknown labels reported
    let mut paths: Vec<Vec<Vec<usize>>> = Vec::new();
    for e in panels {
        let mut ps = Vec::new();
        for (r, p) in e.cell.greedy_paths.iter().flatten().enumerate() {
            let ids: Vec<usize> = p
                .iter()
                .filter_map(|l| g.node(&crate::label::Label::text(l)))
                .collect();
            if ids.len() < p.len() {
                notes.push(format!(
                    "{} cell {}: robot {}'s path names nodes that `{}` does not have; drawn without them.",
                    e.run.results.display(),
                    e.cell.index,
                    r + 1,
                    g.name()
                ));
            }
            ps.push(ids);
        }
        paths.push(ps);
    }
    let svg = frame.render(width, rows as u32 * ph, |grid| {
        let areas = grid.split_evenly((rows, cols));
        for ((e, ps), area) in panels.iter().zip(&paths).zip(&areas) {
            draw_panel(area, &panel_title(e), g, pos, ps, small)?;
        }
        Ok(())
    })?;
    let caption = format!(
        "{title}. Each panel is one series' greedy (planned) paths, from its lowest seed: robot i's path in its colour, offset sideways so that robots sharing a door stay visible; a square marks where robots start, a numbered disc where each path ends. Node positions are a deterministic stress layout of the hop distances{}.",
        if generator_graph(g) {
            " (grids and lines at their own coordinates)"
        } else {
            ""
        }
    );
    Ok(Figure {
        file: format!("paths_{}.svg", setting.slug()),
        section: Section::Paths,
        title,
        caption,
        svg,
    })
}

/// The layout's extent: min x, max x, min y, max y.
fn bounds(pos: &[(f64, f64)]) -> (f64, f64, f64, f64) {
    pos.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), p| (a.min(p.0), b.max(p.0), c.min(p.1), d.max(p.1)),
    )
}

fn generator_graph(g: &Graph) -> bool {
    g.name().starts_with("grid") || g.name().starts_with("line")
}

/// A panel's two title lines: the series, then seed and figure.
fn panel_title(e: &Entry) -> (String, String) {
    let mut t = String::new();
    if let Some(s) = e.cell.seed {
        t.push_str(&format!("seed {s}: "));
    }
    let what = match e.setting.group.quantity {
        Quantity::Rs => "RS",
        Quantity::Caught => "caught",
        Quantity::Capture => "P(capture)",
    };
    t.push_str(&format!("{what} {:.3}", e.value));
    match e.ci {
        Some(h) => t.push_str(&format!(" ± {} (95 %)", num((h * 1000.0).round() / 1000.0))),
        None => t.push_str(" (exact)"),
    }
    (e.series.clone(), t)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &(String, String),
    g: &Graph,
    pos: &[(f64, f64)],
    paths: &[Vec<usize>],
    small: bool,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as f64, h as f64);
    area.draw(&Text::new(
        title.0.clone(),
        (10, 11),
        text(PANEL_TITLE, BLACK).pos(Pos::new(HPos::Left, VPos::Center)),
    ))
    .map_err(draw_err)?;
    area.draw(&Text::new(
        title.1.clone(),
        (10, 29),
        text(LABEL, DARK).pos(Pos::new(HPos::Left, VPos::Center)),
    ))
    .map_err(draw_err)?;
    area.draw(&Rectangle::new(
        [(2, TOP - 2), (w as i32 - 3, h as i32 - 3)],
        GREY.mix(0.6),
    ))
    .map_err(draw_err)?;
    // fit the layout in the box below the title, keeping its aspect ratio
    let margin = if small { 40.0 } else { 22.0 };
    let (x0, x1, y0, y1) = bounds(pos);
    let (bw, bh) = (w - 2.0 * margin, h - TOP as f64 - 2.0 * margin);
    let sx = if x1 > x0 {
        bw / (x1 - x0)
    } else {
        f64::INFINITY
    };
    let sy = if y1 > y0 {
        bh / (y1 - y0)
    } else {
        f64::INFINITY
    };
    let mut s = sx.min(sy);
    if !s.is_finite() {
        s = 1.0;
    }
    if small {
        s = s.min(110.0);
    }
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let px: Vec<(f64, f64)> = pos
        .iter()
        .map(|p| {
            (
                w / 2.0 + (p.0 - cx) * s,
                TOP as f64 + margin + bh / 2.0 + (p.1 - cy) * s,
            )
        })
        .collect();
    let ip = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
    for walk in edge_walks(g) {
        let line: Vec<(i32, i32)> = walk.iter().map(|&v| ip(px[v])).collect();
        area.draw(&PathElement::new(line, GREY.stroke_width(1)))
            .map_err(draw_err)?;
    }
    let n = paths.len();
    let sep = if small { 6.0 } else { 3.0 };
    for (r, p) in paths.iter().enumerate() {
        let off = (r as f64 - (n as f64 - 1.0) / 2.0) * sep;
        let line = offset_path(p, &px, off);
        if line.len() > 1 {
            let c = ROBOT_COLOURS[r % ROBOT_COLOURS.len()];
            area.draw(&PathElement::new(
                line.into_iter().map(ip).collect::<Vec<_>>(),
                c.mix(0.85).stroke_width(if small { 3 } else { 2 }),
            ))
            .map_err(draw_err)?;
        }
    }
    let node_r = if small { 9 } else { 3 };
    for p in &px {
        area.draw(&Circle::new(
            ip(*p),
            node_r,
            RGBColor(0x77, 0x77, 0x77).filled(),
        ))
        .map_err(draw_err)?;
        if small {
            area.draw(&Circle::new(ip(*p), node_r - 2, WHITE.filled()))
                .map_err(draw_err)?;
        }
    }
    let starts: BTreeSet<usize> = paths.iter().filter_map(|p| p.first().copied()).collect();
    for &v in &starts {
        let (x, y) = ip(px[v]);
        let k = node_r + 4;
        area.draw(&Rectangle::new(
            [(x - k, y - k), (x + k, y + k)],
            BLACK.stroke_width(2),
        ))
        .map_err(draw_err)?;
    }
    let label_style = if small {
        text(LABEL, BLACK).pos(Pos::new(HPos::Center, VPos::Center))
    } else {
        text(font_px(9.5), DARK).pos(Pos::new(HPos::Left, VPos::Bottom))
    };
    for (v, p) in px.iter().enumerate() {
        let (x, y) = ip(*p);
        let at = if small { (x, y) } else { (x + 3, y - 2) };
        area.draw(&Text::new(
            g.label(v).as_str().to_string(),
            at,
            label_style.clone(),
        ))
        .map_err(draw_err)?;
    }
    // ends: a numbered disc per robot, fanned out when robots end together
    let mut at_node: BTreeMap<usize, usize> = BTreeMap::new();
    let end_r = if small { 8 } else { 6 };
    for (r, p) in paths.iter().enumerate() {
        let Some(&v) = p.last() else { continue };
        let k = at_node.entry(v).or_insert(0);
        let (x, y) = ip(px[v]);
        let dx = (*k as i32) * (2 * end_r - 2) + if small { node_r + end_r } else { end_r };
        let c = ROBOT_COLOURS[r % ROBOT_COLOURS.len()];
        let at = (x + dx, y + if small { -node_r - 4 } else { end_r });
        area.draw(&Circle::new(at, end_r, c.filled()))
            .map_err(draw_err)?;
        area.draw(&Text::new(
            (r + 1).to_string(),
            at,
            text(if small { font_px(11.0) } else { font_px(10.0) }, WHITE)
                .pos(Pos::new(HPos::Center, VPos::Center)),
        ))
        .map_err(draw_err)?;
        *k += 1;
    }
    Ok(())
}

/// A path's points, each move shifted `off` pixels to one side of the edge
/// (the same side whichever way the edge is walked); stays are dropped.
pub fn offset_path(path: &[usize], px: &[(f64, f64)], off: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for w in path.windows(2) {
        let (a, b) = (w[0], w[1]);
        if a == b {
            continue;
        }
        let (lo, hi) = (a.min(b), a.max(b));
        let (dx, dy) = (px[hi].0 - px[lo].0, px[hi].1 - px[lo].1);
        let len = (dx * dx + dy * dy).sqrt();
        let (nx, ny) = if len > 0.0 {
            (-dy / len * off, dx / len * off)
        } else {
            (0.0, 0.0)
        };
        out.push((px[a].0 + nx, px[a].1 + ny));
        out.push((px[b].0 + nx, px[b].1 + ny));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_edge_is_offset_to_the_same_side_both_ways() {
        let px = [(0.0, 0.0), (10.0, 0.0)];
        let there = offset_path(&[0, 1], &px, 2.0);
        let back = offset_path(&[1, 0], &px, 2.0);
        assert_eq!(there, vec![(0.0, 2.0), (10.0, 2.0)]);
        assert_eq!(back, vec![(10.0, 2.0), (0.0, 2.0)]);
        assert!(offset_path(&[0, 0, 0], &px, 2.0).is_empty());
    }
}
