//! Learning curves (the paper's Fig. 3 and Fig. 9(a) style): team return
//! and mean squared TD error per block of epochs, one line per series (the
//! mean over its seeds) in a min-max band, one figure per training setting.
//!
//! The curves are the `cellNNN-learning_curve.csv` files that v2dn and vdn
//! cells write (block means over `curve_every` epochs). Long curves are
//! merged into at most [`MAX_POINTS`] blocks so a figure stays small; the TD
//! error is drawn on a log scale, since V2DN's and VDN's differ by orders of
//! magnitude.

use super::load::Curve;
use super::series::{Entry, Setting};
use super::style::*;
use super::{Figure, Section};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::collections::BTreeMap;

/// The most points a drawn curve has.
pub const MAX_POINTS: usize = 240;
const PANEL_W: u32 = 480;
const PANEL_H: u32 = 330;

/// Per block: (mean, min, max) over seeds.
pub type Stats = Vec<(f64, f64, f64)>;

/// One series' curves over its seeds: per block, epoch, and the mean, min
/// and max over seeds of return and TD error.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// The last epoch of each block.
    pub epoch: Vec<f64>,
    /// Return: (mean, min, max) over seeds.
    pub ret: Stats,
    /// Mean squared TD error: (mean, min, max) over seeds.
    pub td: Stats,
    /// Number of seeds.
    pub seeds: usize,
}

/// Merges consecutive blocks of `c` so at most `max` remain (block means,
/// each block's epoch the last one's), keeping the first `n` points only.
fn reblock(c: &Curve, n: usize, max: usize) -> Curve {
    let k = n.div_ceil(max.max(1)).max(1);
    let mut out = Curve {
        epoch: Vec::new(),
        ret: Vec::new(),
        td: Vec::new(),
    };
    let mut i = 0;
    while i < n {
        let j = (i + k).min(n);
        let m = (j - i) as f64;
        out.epoch.push(c.epoch[j - 1]);
        out.ret.push(c.ret[i..j].iter().sum::<f64>() / m);
        out.td.push(c.td[i..j].iter().sum::<f64>() / m);
        i = j;
    }
    out
}

/// The band of several seeds' curves, over the epochs they all have.
pub fn band(curves: &[&Curve]) -> Option<Band> {
    let first = curves.first()?;
    // the blocks all curves share (seeds of one setting have the same epochs)
    let n = curves
        .iter()
        .map(|c| {
            c.epoch
                .iter()
                .zip(&first.epoch)
                .take_while(|(a, b)| a == b)
                .count()
        })
        .min()?;
    if n == 0 {
        return None;
    }
    let merged: Vec<Curve> = curves.iter().map(|c| reblock(c, n, MAX_POINTS)).collect();
    let stats = |f: &dyn Fn(&Curve) -> &Vec<f64>, i: usize| {
        let v: Vec<f64> = merged.iter().map(|c| f(c)[i]).collect();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        (mean, lo, hi)
    };
    let len = merged[0].epoch.len();
    Some(Band {
        epoch: merged[0].epoch.clone(),
        ret: (0..len).map(|i| stats(&|c| &c.ret, i)).collect(),
        td: (0..len).map(|i| stats(&|c| &c.td, i)).collect(),
        seeds: curves.len(),
    })
}

/// One learning-curve figure per training setting with curves.
pub fn figures(
    entries: &[Entry],
    palette: &Colours,
    order: &[String],
) -> anyhow::Result<Vec<Figure>> {
    let mut by_setting: BTreeMap<&Setting, BTreeMap<&str, Vec<&Curve>>> = BTreeMap::new();
    for e in entries {
        if let Some(c) = &e.cell.curve {
            by_setting
                .entry(&e.setting)
                .or_default()
                .entry(e.series.as_str())
                .or_default()
                .push(c);
        }
    }
    let mut out = Vec::new();
    for (setting, series) in by_setting {
        let bands: Vec<(String, Band)> = order
            .iter()
            .filter_map(|s| Some((s.clone(), band(series.get(s.as_str())?)?)))
            .collect();
        if bands.is_empty() {
            continue;
        }
        out.push(figure(setting, &bands, palette)?);
    }
    Ok(out)
}

fn figure(
    setting: &Setting,
    bands: &[(String, Band)],
    palette: &Colours,
) -> anyhow::Result<Figure> {
    let title = format!(
        "Learning curves: {}, {}",
        setting.describe(),
        setting.group.failures.title()
    );
    let legend: Vec<LegendItem> = bands
        .iter()
        .map(|(s, b)| {
            let look = palette.look(s);
            LegendItem {
                swatch: if b.seeds > 1 {
                    Swatch::Band(look.colour)
                } else {
                    Swatch::Series(look)
                },
                label: format!(
                    "{s} ({} seed{})",
                    b.seeds,
                    if b.seeds == 1 { "" } else { "s" }
                ),
            }
        })
        .collect();
    let note = "lines: mean over seeds; bands: min-max over seeds; each point a block of epochs";
    let frame = Frame {
        title: &title,
        note,
        legend: &legend,
    };
    let width = frame.width(2 * PANEL_W);
    let svg = frame.render(width, PANEL_H, |grid| {
        let (left, right) = grid.split_horizontally(width / 2);
        draw_panel(
            &left,
            "Team return per episode",
            "team return (undiscounted)",
            bands,
            |b| &b.ret,
            false,
            palette,
        )?;
        draw_panel(
            &right,
            "Mean squared TD error",
            "mean squared TD error (log scale)",
            bands,
            |b| &b.td,
            true,
            palette,
        )?;
        Ok(())
    })?;
    let epochs = bands
        .iter()
        .filter_map(|(_, b)| b.epoch.last())
        .cloned()
        .fold(0.0, f64::max);
    let caption = format!(
        "{title}. Left: the team's undiscounted return per training episode; right: the episode's mean squared TD error (log scale), over {} epochs. Each line is the mean over a series' seeds of the block means in `cellNNN-learning_curve.csv`, the band their min-max.",
        super::series::num(epochs)
    );
    Ok(Figure {
        file: format!("curves_{}.svg", setting.slug()),
        section: Section::Curves,
        title,
        caption,
        svg,
    })
}

/// An epoch tick: `50k` from ten thousand on, else the number.
fn epoch_label(v: f64, digits: usize) -> String {
    if v.abs() >= 10_000.0 {
        format!("{}k", tick(v / 1000.0, 1))
    } else {
        tick(v, digits)
    }
}

/// The smallest positive figure a log axis shows (a TD error of 0 is drawn there).
const LOG_FLOOR: f64 = 1e-6;

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    y_label: &str,
    bands: &[(String, Band)],
    which: fn(&Band) -> &Stats,
    log: bool,
    palette: &Colours,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let lines: Vec<(&str, &Band, &Stats)> = bands
        .iter()
        .map(|(s, b)| (s.as_str(), b, which(b)))
        .collect();
    // on a log axis the chart's y is log10 of the figure
    let y = |v: f64| if log { v.max(LOG_FLOOR).log10() } else { v };
    let lo = lines
        .iter()
        .flat_map(|(_, _, v)| v.iter().map(|t| y(t.1)))
        .fold(f64::INFINITY, f64::min);
    let hi = lines
        .iter()
        .flat_map(|(_, _, v)| v.iter().map(|t| y(t.2)))
        .fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if !(lo.is_finite() && hi.is_finite()) {
        (0.0, 1.0)
    } else if log {
        let (a, b) = (lo.floor(), hi.ceil());
        if a == b {
            (a - 1.0, b + 1.0)
        } else {
            (a, b)
        }
    } else if hi > lo {
        let pad = (hi - lo) * 0.05;
        (lo - pad, hi + pad)
    } else {
        (lo - 1.0, hi + 1.0)
    };
    let (yt, yd) = if log {
        let t: Vec<f64> = log_ticks(10f64.powf(lo), 10f64.powf(hi))
            .iter()
            .map(|v| v.log10())
            .collect();
        (t, 0)
    } else {
        nice_ticks(lo, hi, 5)
    };
    let x1 = lines
        .iter()
        .filter_map(|(_, b, _)| b.epoch.last())
        .cloned()
        .fold(1.0, f64::max);
    let (xt, xd) = nice_ticks(0.0, x1, 5);
    let xf = move |v: &f64| epoch_label(*v, xd);
    let yf = move |v: &f64| {
        if log {
            log_label(10f64.powf(*v))
        } else {
            tick(*v, yd)
        }
    };
    let mut chart = Axes {
        x: Ticked::new(0.0, x1, xt),
        y: Ticked::new(lo, hi, yt),
        x_desc: "training epoch",
        y_desc: y_label,
        x_label: &xf,
        y_label: &yf,
    }
    .chart(area, title, 64)?;
    for &(s, b, v) in &lines {
        let c = palette.look(s).colour;
        if b.seeds > 1 {
            let upper = b.epoch.iter().zip(v).map(|(x, t)| (*x, y(t.2)));
            let lower = b.epoch.iter().zip(v).rev().map(|(x, t)| (*x, y(t.1)));
            let poly: Vec<(f64, f64)> = upper.chain(lower).collect();
            chart
                .draw_series(std::iter::once(Polygon::new(poly, c.mix(0.18).filled())))
                .map_err(draw_err)?;
        }
    }
    for &(s, b, v) in &lines {
        let c = palette.look(s).colour;
        chart
            .draw_series(LineSeries::new(
                b.epoch.iter().zip(v).map(|(x, t)| (*x, y(t.0))),
                c.stroke_width(2),
            ))
            .map_err(draw_err)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curve(n: usize, f: impl Fn(f64) -> f64) -> Curve {
        let epoch: Vec<f64> = (1..=n).map(|i| i as f64 * 100.0).collect();
        Curve {
            ret: epoch.iter().map(|e| f(*e)).collect(),
            td: epoch.iter().map(|e| 2.0 * f(*e)).collect(),
            epoch,
        }
    }

    #[test]
    fn a_band_is_the_mean_min_and_max_over_seeds() {
        let a = curve(4, |_| 1.0);
        let b = curve(4, |_| 3.0);
        let band = band(&[&a, &b]).unwrap();
        assert_eq!(band.seeds, 2);
        assert_eq!(band.epoch, vec![100.0, 200.0, 300.0, 400.0]);
        assert_eq!(band.ret[0], (2.0, 1.0, 3.0));
        assert_eq!(band.td[3], (4.0, 2.0, 6.0));
    }

    #[test]
    fn long_curves_are_merged_into_block_means() {
        let c = curve(1000, |e| e);
        let b = band(&[&c]).unwrap();
        assert!(b.epoch.len() <= MAX_POINTS);
        assert_eq!(
            b.epoch.len(),
            1000usize.div_ceil(1000usize.div_ceil(MAX_POINTS))
        );
        // blocks of 5: epochs 100..=500 average 300
        assert_eq!(b.ret[0].0, 300.0);
        assert_eq!(*b.epoch.last().unwrap(), 100_000.0);
    }

    #[test]
    fn epochs_read_in_thousands() {
        assert_eq!(epoch_label(150_000.0, 0), "150k");
        assert_eq!(epoch_label(12_500.0, 0), "12.5k");
        assert_eq!(epoch_label(5_000.0, 0), "5000");
    }

    #[test]
    fn seeds_are_cut_to_the_epochs_they_share() {
        let a = curve(5, |_| 1.0);
        let b = curve(3, |_| 1.0);
        assert_eq!(band(&[&a, &b]).unwrap().epoch.len(), 3);
        assert_eq!(band(&[]), None);
    }
}
