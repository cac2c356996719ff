//! RS against ρ (the paper's Fig. 4(b) style) and against team size N
//! (Fig. 6(b) style): one figure per failure model, one panel per graph and
//! N (or graph and ρ), one line per series with its bars, and the paper's
//! published figures for the same cells as hollow squares on dashed lines.
//!
//! The paper's figures come from [`crate::paper::paper_figures`] at each
//! cell's [`crate::paper::place`], so they are exactly the ones `rmures
//! compare` prints beside the same cells. They are drawn for the
//! algorithms of the figure and for the paper's own method, V2DN.

use super::series::{aggregate, num, rho_of, Entry, Group, Point, Quantity, Spread};
use super::style::{self, *};
use super::{Figure, Section};
use crate::paper::{self, Table};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::{BTreeMap, BTreeSet};

/// Panel width, pixels.
const PANEL_W: u32 = 340;
/// Panel height, pixels.
const PANEL_H: u32 = 290;
/// Panels per row, at most.
const COLS: usize = 3;

type Values = Vec<(f64, Option<f64>)>;

/// The cells of one panel: series -> x -> figures, and the paper's points.
#[derive(Default)]
struct PanelData {
    ours: BTreeMap<String, BTreeMap<i64, Values>>,
    paper: BTreeMap<String, BTreeMap<i64, f64>>,
}

/// One panel, ready to draw.
struct Panel {
    title: String,
    ours: Vec<(String, Vec<(f64, Point)>)>,
    paper: Vec<(String, Vec<(f64, f64)>)>,
}

/// Which axis a figure puts cells on.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Axis {
    Rho,
    TeamSize,
}

fn table_name(t: Table) -> &'static str {
    match t {
        Table::PreDeployment => "Table II",
        Table::InExecution => "Table III",
        Table::InExecutionSchedule => "Table III",
        Table::MultiTarget(_) => "Table IV",
        Table::Adversarial(_) => "Table V",
    }
}

/// The RS-against-ρ and RS-against-N figures of `entries`.
///
/// For each group of cells (failure model, quantity, targets) the ρ figure
/// is drawn when a panel has several ρ or no panel has several N, and the N
/// figure when a panel has several N or the cells have no ρ: every cell is
/// in at least one figure.
pub fn figures(
    entries: &[Entry],
    palette: &Colours,
    order: &[String],
) -> anyhow::Result<Vec<Figure>> {
    let mut groups: BTreeMap<&Group, Vec<&Entry>> = BTreeMap::new();
    for e in entries {
        groups.entry(&e.setting.group).or_default().push(e);
    }
    let mut out = Vec::new();
    for (group, members) in groups {
        let bases: BTreeSet<&str> = members.iter().map(|e| style::base(&e.series)).collect();
        let overlay = matches!(group.quantity, Quantity::Rs | Quantity::Caught);
        // the paper's tables that have figures for these cells
        let tables: BTreeSet<Table> = members
            .iter()
            .filter_map(|e| e.paper.as_ref())
            .filter(|k| overlay && !paper::paper_figures(k).is_empty())
            .map(|k| k.0)
            .collect();
        let wanted = |alg: &str| overlay && (alg == "v2dn" || bases.contains(alg));
        // panels by (graph, N, t_max) with x = ρ, and by (graph, ρ) with x = N
        let mut by_rho: BTreeMap<(String, usize, u32), PanelData> = BTreeMap::new();
        let mut by_n: BTreeMap<(String, Option<i64>), PanelData> = BTreeMap::new();
        for e in &members {
            let s = &e.setting;
            let published = e
                .paper
                .as_ref()
                .map(paper::paper_figures)
                .unwrap_or_default();
            let add = |p: &mut PanelData, x: i64| {
                p.ours
                    .entry(e.series.clone())
                    .or_default()
                    .entry(x)
                    .or_default()
                    .push((e.value, e.ci));
                for (alg, v) in &published {
                    if wanted(alg) {
                        p.paper.entry(alg.clone()).or_default().insert(x, *v);
                    }
                }
            };
            if let Some(r) = s.rho {
                add(
                    by_rho
                        .entry((s.graph.clone(), s.robots, s.t_max))
                        .or_default(),
                    r,
                );
            }
            add(
                by_n.entry((s.graph.clone(), s.rho)).or_default(),
                s.robots as i64,
            );
        }
        let several = |p: &PanelData| {
            p.ours
                .values()
                .flat_map(|m| m.keys())
                .collect::<BTreeSet<_>>()
                .len()
                > 1
        };
        let rho_multi = by_rho.values().any(several);
        let n_multi = by_n.values().any(several);
        let all_have_rho = members.iter().all(|e| e.setting.rho.is_some());
        let suffix = if tables.is_empty() {
            String::new()
        } else {
            format!(
                " (the paper's {})",
                tables
                    .iter()
                    .map(|t| table_name(*t))
                    .collect::<BTreeSet<_>>()
                    .into_iter()
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        if all_have_rho && (rho_multi || !n_multi) {
            let t_maxes =
                |g: &str, n: usize| by_rho.keys().filter(|k| k.0 == g && k.1 == n).count();
            let panels: Vec<Panel> = by_rho
                .iter()
                .map(|((g, n, t), p)| {
                    let mut title = format!("{}, N = {n}", g.to_uppercase());
                    if t_maxes(g, *n) > 1 {
                        title.push_str(&format!(", t_max = {t}"));
                    }
                    panel(title, p, order, rho_of)
                })
                .collect();
            let title = format!(
                "{} against ρ: {}{suffix}",
                quantity_name(group.quantity),
                group.title()
            );
            out.push(figure(
                format!("rs_rho_{}.svg", group.slug()),
                Section::Rho,
                &title,
                group,
                Axis::Rho,
                &panels,
                palette,
            )?);
        }
        if n_multi || !all_have_rho {
            let panels: Vec<Panel> = by_n
                .iter()
                .map(|((g, r), p)| {
                    let mut title = g.to_uppercase();
                    if let Some(r) = r {
                        title.push_str(&format!(", ρ = {}", num(rho_of(*r))));
                    }
                    panel(title, p, order, |n| n as f64)
                })
                .collect();
            let title = format!(
                "{} against team size N: {}{suffix}",
                quantity_name(group.quantity),
                group.title()
            );
            out.push(figure(
                format!("rs_n_{}.svg", group.slug()),
                Section::TeamSize,
                &title,
                group,
                Axis::TeamSize,
                &panels,
                palette,
            )?);
        }
    }
    Ok(out)
}

fn quantity_name(q: Quantity) -> &'static str {
    match q {
        Quantity::Rs => "RS",
        Quantity::Caught => "Targets caught",
        Quantity::Capture => "Capture probability",
    }
}

fn panel(title: String, p: &PanelData, order: &[String], x: impl Fn(i64) -> f64) -> Panel {
    let ours = order
        .iter()
        .filter_map(|s| {
            let pts = p.ours.get(s)?;
            let pts: Vec<(f64, Point)> = pts
                .iter()
                .filter_map(|(k, v)| Some((x(*k), aggregate(v)?)))
                .collect();
            Some((s.clone(), pts))
        })
        .collect();
    let paper = p
        .paper
        .iter()
        .map(|(a, pts)| (a.clone(), pts.iter().map(|(k, v)| (x(*k), *v)).collect()))
        .collect();
    Panel { title, ours, paper }
}

/// What the bars of a figure mean, in words.
fn bars_note(panels: &[Panel]) -> String {
    let spreads: BTreeSet<u8> = panels
        .iter()
        .flat_map(|p| p.ours.iter().flat_map(|(_, pts)| pts.iter()))
        .map(|(_, pt)| match pt.spread {
            Spread::Ci95 => 0,
            Spread::MinMax => 1,
            Spread::Exact => 2,
        })
        .collect();
    if spreads.iter().all(|&s| s == 2) {
        return "every figure exact (no bars)".into();
    }
    let words: Vec<&str> = spreads
        .iter()
        .map(|s| match s {
            0 => "95 % Monte Carlo interval of one run",
            1 => "min-max over seeds (the point is their mean)",
            _ => "exact figures have none",
        })
        .collect();
    format!("bars: {}", words.join("; "))
}

fn figure(
    file: String,
    section: Section,
    title: &str,
    group: &Group,
    axis: Axis,
    panels: &[Panel],
    palette: &Colours,
) -> anyhow::Result<Figure> {
    let cols = panels.len().clamp(1, COLS);
    let rows = panels.len().div_ceil(cols).max(1);
    let mut legend: Vec<LegendItem> = Vec::new();
    let mut seen = BTreeSet::new();
    for p in panels {
        for (s, _) in &p.ours {
            if seen.insert(s.clone()) {
                legend.push(LegendItem {
                    swatch: Swatch::Series(palette.look(s)),
                    label: s.clone(),
                });
            }
        }
    }
    let paper_algs = super::series::series_order(
        panels
            .iter()
            .flat_map(|p| p.paper.iter().map(|(a, _)| a.as_str())),
    );
    for a in &paper_algs {
        legend.push(LegendItem {
            swatch: Swatch::Paper(palette.algorithm_colour(a)),
            label: format!("paper: {a}"),
        });
    }
    let note = {
        let mut n = bars_note(panels);
        n.push_str(if group.quantity.lower_is_better() {
            "; lower is better"
        } else {
            "; higher is better"
        });
        n
    };
    let x_label = match axis {
        Axis::Rho => group.failures.rho_axis().to_string(),
        Axis::TeamSize => "team size N (robots)".to_string(),
    };
    let frame = Frame {
        title,
        note: &note,
        legend: &legend,
    };
    let width = frame.width(cols as u32 * PANEL_W);
    let svg = frame.render(width, rows as u32 * PANEL_H, |grid| {
        let areas = grid.split_evenly((rows, cols));
        for (p, area) in panels.iter().zip(&areas) {
            draw_panel(area, p, &x_label, group.quantity, axis, palette)?;
        }
        Ok(())
    })?;
    let caption = format!(
        "{title}. One panel per {}; each line is one series (an algorithm, or a variant of it), {}. {}",
        match axis {
            Axis::Rho => "graph and team size N",
            Axis::TeamSize => "graph and ρ",
        },
        bars_note(panels),
        if paper_algs.is_empty() {
            "The paper has no published figure for these cells.".to_string()
        } else {
            "Hollow squares on thin lines: the paper's published figures for the same cells (Guo et al., R-FAC), for the algorithms shown and for its own method, V2DN.".to_string()
        }
    );
    Ok(Figure {
        file,
        section,
        title: title.to_string(),
        caption,
        svg,
    })
}

/// The x ticks of a panel: the data's own values when few and apart, else round ones.
fn x_ticks(xs: &[f64], lo: f64, hi: f64, integer: bool) -> (Vec<f64>, usize) {
    let gap_ok = xs.windows(2).all(|w| w[1] - w[0] >= (hi - lo) / 14.0);
    if !xs.is_empty() && xs.len() <= 8 && gap_ok {
        let digits = xs
            .iter()
            .map(|x| num(*x).split('.').nth(1).map_or(0, str::len))
            .max()
            .unwrap_or(0);
        return (xs.to_vec(), digits);
    }
    let (t, d) = nice_ticks(lo, hi, 6);
    if integer {
        (t.into_iter().filter(|v| v.fract() == 0.0).collect(), 0)
    } else {
        (t, d)
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    x_label: &str,
    quantity: Quantity,
    axis: Axis,
    palette: &Colours,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let xs: Vec<f64> = {
        let mut v: Vec<f64> = p
            .ours
            .iter()
            .flat_map(|(_, pts)| pts.iter().map(|(x, _)| *x))
            .chain(
                p.paper
                    .iter()
                    .flat_map(|(_, pts)| pts.iter().map(|(x, _)| *x)),
            )
            .collect();
        v.sort_by(f64::total_cmp);
        v.dedup();
        v
    };
    let (xmin, xmax) = (
        xs.first().copied().unwrap_or(0.0),
        xs.last().copied().unwrap_or(1.0),
    );
    let pad = if xmax > xmin {
        (xmax - xmin) * 0.1
    } else if axis == Axis::TeamSize {
        1.0
    } else {
        0.05
    };
    let (x0, x1) = (xmin - pad, xmax + pad);
    let paper_ys = || {
        p.paper
            .iter()
            .flat_map(|(_, pts)| pts.iter().map(|(_, y)| *y))
    };
    let ours = |end: fn(&Point) -> f64| {
        p.ours
            .iter()
            .flat_map(move |(_, pts)| pts.iter().map(move |(_, pt)| end(pt)))
    };
    let ymax = ours(|pt| pt.hi).chain(paper_ys()).fold(0.0f64, f64::max);
    let low = ours(|pt| pt.lo)
        .chain(paper_ys())
        .fold(f64::INFINITY, f64::min);
    // RS and targets caught from 0, so magnitudes compare; a probability
    // around its values (the differences are the point), within 0..1
    let (ymin, top) = if quantity == Quantity::Capture && low.is_finite() {
        let pad = ((ymax - low) * 0.1).max(0.02);
        ((low - pad).max(0.0), (ymax + pad).min(1.0))
    } else {
        (low.min(0.0), if ymax > 0.0 { ymax * 1.08 } else { 1.0 })
    };
    let (yt, yd) = nice_ticks(ymin, top, 5);
    let (xt, xd) = x_ticks(&xs, x0, x1, axis == Axis::TeamSize);
    let xf = move |v: &f64| tick(*v, xd);
    let yf = move |v: &f64| tick(*v, yd);
    let mut chart = Axes {
        x: Ticked::new(x0, x1, xt),
        y: Ticked::new(ymin, top, yt),
        x_desc: x_label,
        y_desc: quantity.axis(),
        x_label: &xf,
        y_label: &yf,
    }
    .chart(area, &p.title, 58)?;
    // the paper's points under ours
    for (alg, pts) in &p.paper {
        let c = palette.algorithm_colour(alg);
        if pts.len() > 1 {
            chart
                .draw_series(LineSeries::new(
                    pts.iter().copied(),
                    c.mix(0.7).stroke_width(1),
                ))
                .map_err(draw_err)?;
        }
        for &xy in pts {
            draw_marker(chart.plotting_area(), Marker::Square, xy, 5, c, false)?;
        }
    }
    let k = p.ours.len();
    let dodge_step = (x1 - x0) * 0.007;
    for (i, (s, pts)) in p.ours.iter().enumerate() {
        let look = palette.look(s);
        let dx = (i as f64 - (k as f64 - 1.0) / 2.0) * dodge_step;
        let at: Vec<(f64, &Point)> = pts.iter().map(|(x, pt)| (x + dx, pt)).collect();
        for (x, pt) in &at {
            if pt.spread != Spread::Exact && pt.hi > pt.lo {
                let bar = look.colour.stroke_width(1);
                let area = chart.plotting_area();
                area.draw(&PathElement::new(vec![(*x, pt.lo), (*x, pt.hi)], bar))
                    .map_err(draw_err)?;
                for y in [pt.lo, pt.hi] {
                    area.draw(
                        &(EmptyElement::at((*x, y)) + PathElement::new(vec![(-4, 0), (4, 0)], bar)),
                    )
                    .map_err(draw_err)?;
                }
            }
        }
        if at.len() > 1 {
            chart
                .draw_series(LineSeries::new(
                    at.iter().map(|(x, pt)| (*x, pt.mean)),
                    look.colour.stroke_width(2),
                ))
                .map_err(draw_err)?;
        }
        for (x, pt) in &at {
            draw_marker(
                chart.plotting_area(),
                look.marker,
                (*x, pt.mean),
                4,
                look.colour,
                true,
            )?;
        }
    }
    Ok(())
}
