//! The look shared by every figure: colours (one per series, the same in
//! every report for the known algorithms), markers, fonts, the legend strip,
//! and the SVG finishing touches (a `<title>`, fixed number formatting).
//!
//! Fonts are only named (`sans-serif`): the SVG backend writes `<text>`
//! elements that the viewer renders, so no font file is needed or read.

use anyhow::Context as _;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::{CoordTranslate, Shift};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::collections::BTreeMap;

/// The font family every text uses.
pub const FONT: &str = "sans-serif";
/// Plotters' font size for `px` pixels: its SVG backend writes `size / 1.24`,
/// so these sizes come out as round pixel counts (`font-size="12"`).
pub const fn font_px(px: f64) -> f64 {
    px * 1.24
}
/// Tick labels: 12 px.
pub const TICK: f64 = font_px(12.0);
/// Axis titles and legend text: 12.5 px.
pub const LABEL: f64 = font_px(12.5);
/// Panel titles: 14 px.
pub const PANEL_TITLE: f64 = font_px(14.0);
/// Figure titles: 16 px.
pub const TITLE: f64 = font_px(16.0);

/// Algorithms with a colour of their own, in legend order.
pub const KNOWN: &[&str] = &[
    "v2dn",
    "vdn",
    "adaptive_planner",
    "resilient_planner",
    "fhpe",
    "milp",
    "optimal_paths",
    "random_walk",
    "fixed_paths",
];

/// The known algorithms' colours (colour-blind safe, after Okabe and Ito).
const KNOWN_COLOURS: &[RGBColor] = &[
    RGBColor(0xD5, 0x5E, 0x00), // v2dn: vermillion
    RGBColor(0x00, 0x72, 0xB2), // vdn: blue
    RGBColor(0x22, 0x22, 0x22), // adaptive_planner: near black
    RGBColor(0x00, 0x9E, 0x73), // resilient_planner: green
    RGBColor(0xE6, 0x9F, 0x00), // fhpe: orange
    RGBColor(0xCC, 0x79, 0xA7), // milp: pink
    RGBColor(0x56, 0xB4, 0xE9), // optimal_paths: sky blue
    RGBColor(0x88, 0x88, 0x88), // random_walk: grey
    RGBColor(0x88, 0x22, 0x55), // fixed_paths: wine
];

/// Colours for everything else (after Paul Tol's muted scheme).
const EXTRA_COLOURS: &[RGBColor] = &[
    RGBColor(0x33, 0x22, 0x88),
    RGBColor(0x44, 0xAA, 0x99),
    RGBColor(0x99, 0x99, 0x33),
    RGBColor(0xAA, 0x44, 0x99),
    RGBColor(0x66, 0x11, 0x00),
    RGBColor(0x11, 0x77, 0x33),
    RGBColor(0x88, 0xCC, 0xEE),
    RGBColor(0x66, 0x99, 0xCC),
];

/// Robot colours in path drawings.
pub const ROBOT_COLOURS: &[RGBColor] = &[
    RGBColor(0xE6, 0x9F, 0x00),
    RGBColor(0x00, 0x72, 0xB2),
    RGBColor(0x00, 0x9E, 0x73),
    RGBColor(0xD5, 0x5E, 0x00),
    RGBColor(0xCC, 0x79, 0xA7),
    RGBColor(0x56, 0xB4, 0xE9),
    RGBColor(0x33, 0x22, 0x88),
    RGBColor(0x99, 0x99, 0x33),
];

/// Light grey of edges and grid lines.
pub const GREY: RGBColor = RGBColor(0xBB, 0xBB, 0xBB);
/// Text grey.
pub const DARK: RGBColor = RGBColor(0x33, 0x33, 0x33);

/// A point marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    /// A disc.
    Circle,
    /// A square.
    Square,
    /// An upward triangle.
    Triangle,
    /// A diamond.
    Diamond,
}

const MARKERS: [Marker; 4] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Diamond,
];

/// A series' look.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Look {
    /// Its colour.
    pub colour: RGBColor,
    /// Its marker.
    pub marker: Marker,
}

/// Colours and markers of every series, fixed for one report.
#[derive(Debug, Clone, Default)]
pub struct Colours {
    looks: BTreeMap<String, Look>,
    algorithm: BTreeMap<String, RGBColor>,
}

impl Colours {
    /// Gives each series (in legend order) a look: the first series of a known
    /// algorithm gets that algorithm's colour, others the next spare colour.
    pub fn new(series: &[String]) -> Colours {
        let mut p = Colours::default();
        let mut spare = 0usize;
        for (i, s) in series.iter().enumerate() {
            let alg = base(s);
            let own = KNOWN
                .iter()
                .position(|k| *k == alg)
                .map(|k| KNOWN_COLOURS[k])
                .filter(|c| !p.looks.values().any(|l| l.colour == *c));
            let colour = own.unwrap_or_else(|| {
                let c = EXTRA_COLOURS[spare % EXTRA_COLOURS.len()];
                spare += 1;
                c
            });
            p.algorithm.entry(alg.to_string()).or_insert(colour);
            p.looks.insert(
                s.clone(),
                Look {
                    colour,
                    marker: MARKERS[i % MARKERS.len()],
                },
            );
        }
        p
    }
    /// A series' look (grey circles for an unknown name).
    pub fn look(&self, series: &str) -> Look {
        self.looks.get(series).copied().unwrap_or(Look {
            colour: GREY,
            marker: Marker::Circle,
        })
    }
    /// The colour of an algorithm's published points: its first series'
    /// colour, or its own colour when we did not run it.
    pub fn algorithm_colour(&self, alg: &str) -> RGBColor {
        self.algorithm.get(alg).copied().unwrap_or_else(|| {
            KNOWN
                .iter()
                .position(|k| *k == alg)
                .map(|k| KNOWN_COLOURS[k])
                .unwrap_or(DARK)
        })
    }
}

/// The algorithm of a series name (`v2dn (τ=10)` is `v2dn`).
pub fn base(series: &str) -> &str {
    series.split([' ', '(']).next().unwrap_or(series)
}

/// A text style.
pub fn text(size: f64, colour: RGBColor) -> TextStyle<'static> {
    TextStyle {
        font: (FONT, size).into_font(),
        color: colour.to_backend_color(),
        pos: Pos::default(),
    }
}

/// About how wide `s` is drawn at plotters font `size` (SVG px).
pub fn text_width(s: &str, size: f64) -> i32 {
    (s.chars().count() as f64 * size / 1.24 * 0.56).ceil() as i32
}

/// Draws a marker at `at` (in `area`'s coordinates), `r` pixels in radius.
pub fn draw_marker<DB: DrawingBackend, CT: CoordTranslate>(
    area: &DrawingArea<DB, CT>,
    m: Marker,
    at: CT::From,
    r: i32,
    colour: RGBColor,
    filled: bool,
) -> anyhow::Result<()>
where
    CT::From: Clone,
    DB::ErrorType: 'static,
{
    let style = if filled {
        colour.filled()
    } else {
        colour.stroke_width(2)
    };
    let outline = |pts: Vec<(i32, i32)>| {
        if filled {
            area.draw(&(EmptyElement::at(at.clone()) + Polygon::new(pts, style)))
        } else {
            area.draw(&(EmptyElement::at(at.clone()) + PathElement::new(pts, style)))
        }
    };
    match m {
        Marker::Circle => {
            area.draw(&(EmptyElement::at(at.clone()) + Circle::new((0, 0), r, style)))
        }
        Marker::Square => area.draw(
            &(EmptyElement::at(at.clone())
                + Rectangle::new([(-r + 1, -r + 1), (r - 1, r - 1)], style)),
        ),
        Marker::Triangle => outline(vec![
            (0, -r - 1),
            (r + 1, r - 1),
            (-r - 1, r - 1),
            (0, -r - 1),
        ]),
        Marker::Diamond => outline(vec![
            (0, -r - 1),
            (r + 1, 0),
            (0, r + 1),
            (-r - 1, 0),
            (0, -r - 1),
        ]),
    }
    .map_err(draw_err)
}

/// What a legend entry's swatch shows.
#[derive(Debug, Clone, PartialEq)]
pub enum Swatch {
    /// A line with a filled marker: one of our series.
    Series(Look),
    /// A thin line with a hollow square: the paper's published points.
    Paper(RGBColor),
    /// A translucent band.
    Band(RGBColor),
    /// A thick line (a robot's path).
    Path(RGBColor),
    /// A hollow square (a start node).
    Start,
    /// A filled disc (the end of a path).
    End,
}

/// One legend entry.
#[derive(Debug, Clone, PartialEq)]
pub struct LegendItem {
    /// Its swatch.
    pub swatch: Swatch,
    /// Its text.
    pub label: String,
}

const SWATCH_W: i32 = 28;
const ITEM_GAP: i32 = 22;
const ROW_H: i32 = 22;

fn rows(items: &[LegendItem], width: i32) -> Vec<Vec<(i32, &LegendItem)>> {
    let mut rows: Vec<Vec<(i32, &LegendItem)>> = vec![Vec::new()];
    let mut x = 10;
    for it in items {
        let w = SWATCH_W + 6 + text_width(&it.label, LABEL);
        let row = rows.last_mut().expect("one row");
        if !row.is_empty() && x + w > width - 10 {
            rows.push(Vec::new());
            x = 10;
        }
        rows.last_mut().expect("one row").push((x, it));
        x += w + ITEM_GAP;
    }
    rows
}

/// The height a legend of `items` needs in a strip `width` pixels wide.
pub fn legend_height(items: &[LegendItem], width: i32) -> i32 {
    if items.is_empty() {
        return 0;
    }
    rows(items, width).len() as i32 * ROW_H + 8
}

/// Draws `items` as a legend strip across `area`, wrapping rows.
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    items: &[LegendItem],
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let width = area.dim_in_pixel().0 as i32;
    let style = text(LABEL, DARK).pos(Pos::new(HPos::Left, VPos::Center));
    for (r, row) in rows(items, width).into_iter().enumerate() {
        let y = 4 + r as i32 * ROW_H + ROW_H / 2;
        for (x, it) in row {
            let mid = (x + SWATCH_W / 2, y);
            let line = |s: ShapeStyle| PathElement::new(vec![(x, y), (x + SWATCH_W, y)], s);
            match &it.swatch {
                Swatch::Series(look) => {
                    area.draw(&line(look.colour.stroke_width(2)))
                        .map_err(draw_err)?;
                    draw_marker(area, look.marker, mid, 4, look.colour, true)?;
                }
                Swatch::Paper(c) => {
                    area.draw(&line(c.mix(0.7).stroke_width(1)))
                        .map_err(draw_err)?;
                    draw_marker(area, Marker::Square, mid, 5, *c, false)?;
                }
                Swatch::Band(c) => {
                    area.draw(&Rectangle::new(
                        [(x, y - 6), (x + SWATCH_W, y + 6)],
                        c.mix(0.2).filled(),
                    ))
                    .map_err(draw_err)?;
                    area.draw(&line(c.stroke_width(2))).map_err(draw_err)?;
                }
                Swatch::Path(c) => area.draw(&line(c.stroke_width(3))).map_err(draw_err)?,
                Swatch::Start => area
                    .draw(&Rectangle::new(
                        [(mid.0 - 5, y - 5), (mid.0 + 5, y + 5)],
                        BLACK.stroke_width(2),
                    ))
                    .map_err(draw_err)?,
                Swatch::End => area
                    .draw(&Circle::new(mid, 5, DARK.filled()))
                    .map_err(draw_err)?,
            }
            area.draw(&Text::new(
                it.label.clone(),
                (x + SWATCH_W + 6, y),
                style.clone(),
            ))
            .map_err(draw_err)?;
        }
    }
    Ok(())
}

/// The narrowest a figure is, pixels.
pub const MIN_WIDTH: u32 = 680;
/// The widest a figure is made to fit its title, pixels.
pub const MAX_WIDTH: u32 = 1020;

/// What every figure has around its panels: a title, a grey note under it,
/// and a legend strip; its width fits the title and the note.
pub struct Frame<'a> {
    /// The title (also the SVG's `<title>`).
    pub title: &'a str,
    /// One line under the title: what bars, bands or positions mean.
    pub note: &'a str,
    /// The legend.
    pub legend: &'a [LegendItem],
}

/// Height of the title and note strip, pixels.
const HEAD: u32 = 48;

impl Frame<'_> {
    /// The figure's width for panels `panels` pixels wide in all: widened
    /// (up to [`MAX_WIDTH`]) to [`MIN_WIDTH`] and to fit title and note.
    pub fn width(&self, panels: u32) -> u32 {
        let need =
            (text_width(self.title, TITLE).max(text_width(self.note, LABEL)) + 28).max(0) as u32;
        panels.max(MIN_WIDTH).max(need.min(MAX_WIDTH))
    }
    /// Renders the figure: the frame, then `body` draws the panels in the
    /// area below the legend, `body_height` pixels tall.
    pub fn render(
        &self,
        width: u32,
        body_height: u32,
        body: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> anyhow::Result<()>,
    ) -> anyhow::Result<String> {
        let legend_h = legend_height(self.legend, width as i32) as u32;
        render_svg((width, HEAD + legend_h + body_height), self.title, |root| {
            let (top, rest) = root.split_vertically(HEAD);
            let (t, n) = top.split_vertically(28);
            draw_line(&t, self.title, text(TITLE, BLACK))?;
            draw_line(&n, self.note, text(LABEL, DARK))?;
            let (leg, grid) = rest.split_vertically(legend_h);
            draw_legend(&leg, self.legend)?;
            body(&grid)
        })
    }
}

/// One line of text, left-aligned and centred in the height of `area`.
fn draw_line<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    line: &str,
    style: TextStyle<'static>,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let h = area.dim_in_pixel().1 as i32;
    let style = style.pos(Pos::new(HPos::Left, VPos::Center));
    area.draw(&Text::new(line.to_string(), (12, h / 2), style))
        .map_err(draw_err)
}

/// A drawing error as an [`anyhow::Error`].
pub fn draw_err<E: std::error::Error + Send + Sync + 'static>(e: E) -> anyhow::Error {
    anyhow::anyhow!("drawing failed: {e}")
}

/// Renders an SVG of `size` with `draw`, and puts `title` in its `<title>`
/// (what viewers show as its name, and what tests look for).
pub fn render_svg(
    size: (u32, u32),
    title: &str,
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> anyhow::Result<()>,
) -> anyhow::Result<String> {
    let mut buf = String::new();
    {
        let root = SVGBackend::with_string(&mut buf, size).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    let open = buf
        .find(">\n")
        .context("the SVG backend wrote no <svg> element")?;
    let mut t = String::new();
    escape_into(&mut t, title);
    buf.insert_str(open + 2, &format!("<title>{t}</title>\n"));
    Ok(buf)
}

/// XML/HTML escaping of text and attribute values.
pub fn escape_into(out: &mut String, s: &str) {
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
}

/// [`escape_into`] into a new string.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    escape_into(&mut out, s);
    out
}

/// A tick label: at most `digits` decimals, trailing zeros dropped.
pub fn tick(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Decimals that tell ticks `step` apart.
pub fn digits_for(step: f64) -> usize {
    if step.is_nan() || step <= 0.0 || !step.is_finite() {
        return 2;
    }
    (-step.log10().floor()).clamp(0.0, 6.0) as usize
}

/// A linear `f64` axis over `lo..hi` with ticks (and grid lines) exactly
/// at `ticks`, labelled by the mesh's formatter.
#[derive(Debug, Clone)]
pub struct Ticked {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
}

impl Ticked {
    /// The axis `lo..hi` with these ticks (those outside are dropped).
    pub fn new(lo: f64, hi: f64, ticks: Vec<f64>) -> Ticked {
        let ticks = ticks
            .into_iter()
            .filter(|t| *t >= lo - 1e-12 && *t <= hi + 1e-12)
            .collect();
        Ticked { lo, hi, ticks }
    }
}

impl Ranged for Ticked {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;
    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        // as plotters maps its own f64 axes
        if self.hi == self.lo {
            return (limit.1 - limit.0) / 2;
        }
        let t = (v - self.lo) / (self.hi - self.lo);
        let len = limit.1 - limit.0;
        if len >= 0 {
            limit.0 + (len as f64 * t + 1e-3).floor() as i32
        } else {
            limit.0 + (len as f64 * t - 1e-3).ceil() as i32
        }
    }
    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }
    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// A panel's two axes: ranges with their ticks, titles and tick labels.
pub struct Axes<'a> {
    /// The x axis.
    pub x: Ticked,
    /// The y axis.
    pub y: Ticked,
    /// The x axis's title.
    pub x_desc: &'a str,
    /// The y axis's title.
    pub y_desc: &'a str,
    /// x tick labels.
    pub x_label: &'a dyn Fn(&f64) -> String,
    /// y tick labels.
    pub y_label: &'a dyn Fn(&f64) -> String,
}

impl Axes<'_> {
    /// A chart titled `caption` on `area` with these axes and light grid lines
    /// at the ticks; `y_area` is the room for the y tick labels.
    pub fn chart<'c, DB: DrawingBackend>(
        self,
        area: &'c DrawingArea<DB, Shift>,
        caption: &str,
        y_area: u32,
    ) -> anyhow::Result<ChartContext<'c, DB, Cartesian2d<Ticked, Ticked>>>
    where
        DB::ErrorType: 'static,
    {
        let mut chart = ChartBuilder::on(area)
            .margin(8)
            .margin_right(18)
            .caption(caption, text(PANEL_TITLE, BLACK))
            .x_label_area_size(46)
            .y_label_area_size(y_area)
            .build_cartesian_2d(self.x, self.y)
            .map_err(draw_err)?;
        chart
            .configure_mesh()
            .x_desc(self.x_desc)
            .y_desc(self.y_desc)
            .label_style(text(TICK, DARK))
            .axis_desc_style(text(LABEL, DARK))
            .bold_line_style(BLACK.mix(0.1))
            .light_line_style(TRANSPARENT)
            .axis_style(DARK)
            .x_label_formatter(self.x_label)
            .y_label_formatter(self.y_label)
            .draw()
            .map_err(draw_err)?;
        Ok(chart)
    }
}

/// Round tick positions over `lo..hi`: steps of 1, 2 or 5 times a power of
/// ten, about `n` of them, and the decimals that label them.
pub fn nice_ticks(lo: f64, hi: f64, n: usize) -> (Vec<f64>, usize) {
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 || !span.is_finite() {
        return (vec![lo], 2);
    }
    let raw = span / n.max(1) as f64;
    let mag = 10f64.powi(raw.log10().floor() as i32);
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let ticks = (first..=last).map(|i| i as f64 * step).collect();
    (ticks, digits_for(step))
}

/// Ticks at the powers of ten within `lo..hi` (at least the two ends' decades).
pub fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let a = lo.log10().ceil() as i32;
    let b = hi.log10().floor() as i32;
    (a..=b).map(|e| 10f64.powi(e)).collect()
}

/// A power-of-ten tick label: `0.01`, `1`, `1000`, `1e5`.
pub fn log_label(v: f64) -> String {
    let e = v.log10().round() as i32;
    if (-3..=5).contains(&e) {
        tick(v, (-e).max(0) as usize)
    } else {
        format!("1e{e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_algorithms_keep_their_colour_and_variants_get_others() {
        let s: Vec<String> = ["v2dn", "v2dn (τ=10)", "vdn", "zz"]
            .map(String::from)
            .to_vec();
        let p = Colours::new(&s);
        assert_eq!(p.look("v2dn").colour, KNOWN_COLOURS[0]);
        assert_eq!(p.look("vdn").colour, KNOWN_COLOURS[1]);
        assert_ne!(p.look("v2dn (τ=10)").colour, KNOWN_COLOURS[0]);
        assert_ne!(p.look("zz").colour, p.look("v2dn (τ=10)").colour);
        assert_eq!(p.algorithm_colour("fhpe"), KNOWN_COLOURS[4]);
        // only variants: the first takes the algorithm's colour
        let p = Colours::new(&["v2dn (ε=0)".to_string(), "v2dn (ε=0.1)".to_string()]);
        assert_eq!(p.look("v2dn (ε=0)").colour, KNOWN_COLOURS[0]);
        assert_eq!(p.algorithm_colour("v2dn"), KNOWN_COLOURS[0]);
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(0.100000001, 2), "0.1");
        assert_eq!(tick(3.0, 0), "3");
        assert_eq!(tick(-0.0001, 2), "0");
        assert_eq!(digits_for(0.05), 2);
        assert_eq!(digits_for(10.0), 0);
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
        let (t, d) = nice_ticks(0.0, 0.43, 5);
        assert_eq!(t, vec![0.0, 0.1, 0.2, 0.30000000000000004, 0.4]);
        assert_eq!(d, 1);
        assert_eq!(tick(t[3], d), "0.3");
        assert_eq!(log_ticks(0.3, 700.0), vec![1.0, 10.0, 100.0]);
        assert_eq!(log_label(0.01), "0.01");
        assert_eq!(log_label(1e5), "100000");
        assert_eq!(log_label(1e6), "1e6");
    }

    #[test]
    fn legends_wrap_into_rows() {
        let it = |l: &str| LegendItem {
            swatch: Swatch::End,
            label: l.into(),
        };
        let items: Vec<LegendItem> = (0..10).map(|i| it(&format!("series number {i}"))).collect();
        assert!(legend_height(&items, 2000) < legend_height(&items, 400));
        assert_eq!(legend_height(&[], 400), 0);
    }
}
