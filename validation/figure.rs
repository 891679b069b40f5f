//! Plot descriptions a benchmark hands to the report writer, and their SVG
//! rendering with plotters (SVG backend only: no fonts or C libraries needed).
//!
//! Every axis carries tick positions chosen here ([`axis_ticks`]: decades, then
//! 1-2-5 x 10^k, then 1..9 x 10^k, then evenly spaced values), so each axis has at
//! least three numeric labels whatever its range. Legends are drawn in a column
//! beside the plotting area, never over the data. The points of each panel are
//! wrapped in `<g class="plot-data" data-area="x0 y0 x1 y1">` (the plotting area in
//! pixels), so a checker can verify that every plotted point lies inside its panel.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SeriesStyle {
    Line,
    Markers,
    LineMarkers,
    /// Dashed reference line.
    Dashed,
}

/// One data series; `y_err` holds (minus, plus) spreads for error bars.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub y_err: Option<Vec<(f64, f64)>>,
    pub style: SeriesStyle,
}

impl Series {
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, style: SeriesStyle) -> Self {
        Self {
            label: label.into(),
            points,
            y_err: None,
            style,
        }
    }
    pub fn with_errors(mut self, y_err: Vec<(f64, f64)>) -> Self {
        self.y_err = Some(y_err);
        self
    }
}

/// A 2-D scalar field drawn as coloured cells (e.g. a rough-wall height map).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Heatmap {
    pub nx: usize,
    pub ny: usize,
    /// Row-major, `values[j * nx + i]`.
    pub values: Vec<f64>,
    /// Physical extent (x, y) for the axes.
    pub extent: (f64, f64),
}

/// A figure: line/marker series, or a heat map.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Figure {
    /// File stem, unique within a benchmark (e.g. `measured-vs-prescribed`).
    pub id: String,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_log: bool,
    pub y_log: bool,
    pub series: Vec<Series>,
    pub heatmap: Option<Heatmap>,
}

impl Figure {
    pub fn new(id: &str, title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            id: id.to_string(),
            title: title.to_string(),
            x_label: x_label.to_string(),
            y_label: y_label.to_string(),
            x_log: false,
            y_log: false,
            series: Vec::new(),
            heatmap: None,
        }
    }
    pub fn log_log(mut self) -> Self {
        self.x_log = true;
        self.y_log = true;
        self
    }
    pub fn with_series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
}

/// One point of an accuracy-cost series: a row's error against the wall time of its run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostPoint {
    pub wall_s: f64,
    /// The row's `error_pct` (per cent, or the metric's units for an `abs` metric).
    pub error: f64,
    /// The row carries a bar (finite tolerance); otherwise it is reported as measured.
    pub gated: bool,
}

/// The Pareto-optimal points of (cost, error) pairs: a point is on the front when no other
/// point has both a lower cost and a lower error. Returns their indices in order of cost
/// (then error); points with a non-finite cost or error are never on it.
pub fn pareto_front(points: &[(f64, f64)]) -> Vec<usize> {
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let mut front: Vec<usize> = (0..points.len())
        .filter(|&i| finite(&points[i]))
        .filter(|&i| {
            let (c, e) = points[i];
            !points.iter().any(|q| finite(q) && q.0 < c && q.1 < e)
        })
        .collect();
    front.sort_by(|&a, &b| {
        points[a]
            .0
            .total_cmp(&points[b].0)
            .then(points[a].1.total_cmp(&points[b].1))
    });
    front
}

/// The rows of one case (and metric) at the resolutions it was run, sorted by run time.
#[derive(Debug, Clone)]
pub struct CostSeries {
    pub label: String,
    pub points: Vec<CostPoint>,
}

/// A horizontal line: a gate's bar (dashed) or the seed's own error (dotted).
#[derive(Debug, Clone)]
pub struct GateLine {
    pub value: f64,
    pub label: String,
    /// Index of the one series the bar belongs to (drawn in its colour), if only one.
    pub series: Option<usize>,
}

/// One panel of an accuracy-cost figure: at most about six series on one axis.
#[derive(Debug, Clone)]
pub struct CostPanel {
    pub title: String,
    pub y_label: String,
    pub series: Vec<CostSeries>,
    pub bars: Vec<GateLine>,
    /// The seed's own errors, drawn as dotted horizontal lines labelled "seed".
    pub seeds: Vec<GateLine>,
    /// Draw the points unjoined and mark the Pareto front over all of them ([`pareto_front`]):
    /// for a figure comparing several options of one scheme.
    pub pareto: bool,
    /// Errors below this (round-off level, or exactly zero) are drawn at it, marked ▼.
    pub floor: f64,
    /// Panels with the same group (one metric family split over several panels) share
    /// their error range, so they compare at a glance.
    pub y_group: usize,
}

impl CostPanel {
    /// Whether an error is drawn at the floor (below it, zero or not finite-positive).
    pub fn is_floored(&self, error: f64) -> bool {
        error.is_nan() || error <= self.floor
    }
}

/// Error against run time as small multiples: one panel per metric family.
#[derive(Debug, Clone)]
pub struct CostFigure {
    pub title: String,
    pub x_label: String,
    pub panels: Vec<CostPanel>,
    /// Caption lines printed under the panels.
    pub notes: Vec<String>,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

const GREY: RGBColor = RGBColor(90, 90, 90);

/// The seed's own error lines (dotted) when they belong to more than one series.
const SEED_COLOUR: RGBColor = RGBColor(20, 20, 20);

/// A perceptually ordered dark-blue -> teal -> yellow ramp (viridis-like endpoints).
fn colour_map(t: f64) -> RGBColor {
    let stops = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = t.clamp(0.0, 1.0) * (stops.len() - 1) as f64;
    let k = (x.floor() as usize).min(stops.len() - 2);
    let f = x - k as f64;
    let lerp = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    RGBColor(
        lerp(stops[k].0, stops[k + 1].0),
        lerp(stops[k].1, stops[k + 1].1),
        lerp(stops[k].2, stops[k + 1].2),
    )
}

/// Axis tick text with at most four significant digits (no float noise such as 0.30000000000000004).
pub fn tick_label(v: f64) -> String {
    tick_label_sig(v, 4)
}

/// Tick text with at most `sig` significant digits (scientific outside 1e-3..1e4).
fn tick_label_sig(v: f64, sig: usize) -> String {
    let a = v.abs();
    if a == 0.0 || !v.is_finite() {
        if v.is_finite() {
            "0".to_string()
        } else {
            format!("{}", v)
        }
    } else if (1e-3..1e4).contains(&a) {
        let decimals = (sig as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
        let text = format!("{:.*}", decimals, v);
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    } else {
        format!("{:.*e}", sig.saturating_sub(3), v)
    }
}

/// How an axis writes its tick labels: significant digits, and whether every label is
/// scientific (a linear axis with any tick outside 1e-3..1e4 writes them all so, rather
/// than mixing `5.0e-4` with `0.001`).
#[derive(Clone, Copy)]
struct LabelFormat {
    sig: usize,
    sci: bool,
}

impl LabelFormat {
    fn label(self, v: f64) -> String {
        if self.sci && v != 0.0 && v.is_finite() {
            format!("{:.*e}", self.sig.saturating_sub(3), v)
        } else {
            tick_label_sig(v, self.sig)
        }
    }
}

/// The fewest significant digits (at least four) that give every tick a distinct label.
fn label_format(ticks: &[f64], log: bool) -> LabelFormat {
    let sci = !log
        && ticks
            .iter()
            .any(|t| *t != 0.0 && !(1e-3..1e4).contains(&t.abs()));
    (4..=12)
        .map(|sig| LabelFormat { sig, sci })
        .find(|f| {
            let labels: Vec<String> = ticks.iter().map(|t| f.label(*t)).collect();
            labels.windows(2).all(|w| w[0] != w[1])
        })
        .unwrap_or(LabelFormat { sig: 12, sci })
}

/// Tick positions for an axis over `lo..hi` (positive for a log axis): decades when the
/// range holds at least three (thinned to at most seven), else 1-2-5 x 10^k, else
/// 1..9 x 10^k (with 1.2 and 1.5 x 10^k where the range ends over 30 % beyond its outer
/// labels), else evenly spaced values; never fewer than three ticks.
pub fn axis_ticks(lo: f64, hi: f64, log: bool) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Vec::new();
    }
    if log && lo > 0.0 {
        log_ticks(lo, hi)
    } else {
        linear_ticks(lo, hi)
    }
}

fn within(v: f64, lo: f64, hi: f64, log: bool) -> bool {
    if log {
        let eps = 1e-9 * (hi.log10() - lo.log10()).abs().max(1e-12);
        let l = v.log10();
        l >= lo.log10() - eps && l <= hi.log10() + eps
    } else {
        let eps = 1e-9 * (hi - lo);
        v >= lo - eps && v <= hi + eps
    }
}

fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let k0 = lo.log10().floor() as i32;
    let k1 = hi.log10().ceil() as i32;
    let decades: Vec<i32> = (k0..=k1)
        .filter(|k| within(10f64.powi(*k), lo, hi, true))
        .collect();
    if decades.len() >= 3 {
        let step = decades.len().div_ceil(7) as i32;
        let thinned: Vec<f64> = decades
            .iter()
            .filter(|k| k.rem_euclid(step) == 0)
            .map(|k| 10f64.powi(*k))
            .collect();
        if thinned.len() >= 3 {
            return thinned;
        }
        return decades.iter().map(|k| 10f64.powi(*k)).collect();
    }
    let ticks_of = |mantissas: &[f64]| -> Vec<f64> {
        (k0..=k1)
            .flat_map(|k| mantissas.iter().map(move |m| m * 10f64.powi(k)))
            .filter(|v| within(*v, lo, hi, true))
            .collect()
    };
    let coarse = ticks_of(&[1.0, 2.0, 5.0]);
    if coarse.len() >= 3 {
        return coarse;
    }
    // 1..9 x 10^k, with 1.2 and 1.5 x 10^k added where the range ends more than 30 % beyond
    // its outer labels (a range of 3-14 would otherwise leave 10-14 unlabelled).
    let covers = |t: &[f64]| match (t.first(), t.last()) {
        (Some(first), Some(last)) => first / lo <= 1.3 && hi / last <= 1.3,
        _ => false,
    };
    let units = ticks_of(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    if units.len() >= 3 && covers(&units) {
        return units;
    }
    let fine = ticks_of(&[1.0, 1.2, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    if fine.len() >= 3 && covers(&fine) {
        return fine;
    }
    if units.len() >= 3 {
        return units;
    }
    linear_ticks(lo, hi)
}

/// Multiples of the largest 1-2-5 step that gives at least four ticks in the range.
fn linear_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    let top = span.log10().ceil() as i32;
    for e in (top - 15..=top).rev() {
        for m in [5.0, 2.0, 1.0] {
            let step = m * 10f64.powi(e);
            let first = (lo / step).ceil() as i64;
            let last = (hi / step).floor() as i64;
            if last - first + 1 >= 4 {
                return (first..=last)
                    .map(|i| i as f64 * step)
                    .filter(|v| within(*v, lo, hi, false))
                    .collect();
            }
        }
    }
    vec![lo, 0.5 * (lo + hi), hi]
}

/// Light grid positions: 1..9 x 10^k on a log axis with decade ticks, else none.
fn light_ticks(lo: f64, hi: f64, log: bool, bold: &[f64]) -> Vec<f64> {
    let decades = bold
        .iter()
        .all(|b| (b.log10() - b.log10().round()).abs() < 1e-9);
    if !log || !decades || lo <= 0.0 {
        return Vec::new();
    }
    let (k0, k1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    (k0..=k1)
        .flat_map(|k| (2..10).map(move |m| m as f64 * 10f64.powi(k)))
        .filter(|v| within(*v, lo, hi, true))
        .collect()
}

/// An axis whose key points are the ticks chosen above, linear or logarithmic.
#[derive(Clone)]
struct TickedAxis {
    lo: f64,
    hi: f64,
    log: bool,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl TickedAxis {
    fn new(lo: f64, hi: f64, log: bool) -> Self {
        let bold = axis_ticks(lo, hi, log);
        let light = light_ticks(lo, hi, log, &bold);
        Self {
            lo,
            hi,
            log,
            bold,
            light,
        }
    }
    fn fraction(&self, v: f64) -> f64 {
        if self.log {
            (v.max(f64::MIN_POSITIVE).log10() - self.lo.log10())
                / (self.hi.log10() - self.lo.log10())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }
    fn format(&self) -> LabelFormat {
        label_format(&self.bold, self.log)
    }
}

impl Ranged for TickedAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let t = self.fraction(*value);
        let t = if t.is_finite() {
            t.clamp(-10.0, 10.0)
        } else {
            0.0
        };
        (limit.0 as f64 + t * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// The padded range of finite values (positive ones on a log axis). A log axis spans at
/// least 0.04 decades (10 %), so a nearly constant series is not drawn as a wall of ticks.
fn range_of(values: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in values {
        if !v.is_finite() || (log && v <= 0.0) {
            continue;
        }
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    if log {
        let (mut l, mut h) = (lo.log10(), hi.log10());
        if h - l < 0.04 {
            let c = 0.5 * (h + l);
            l = c - 0.02;
            h = c + 0.02;
        }
        let pad = (h - l) * 0.06;
        Some((10f64.powf(l - pad), 10f64.powf(h + pad)))
    } else {
        let pad = ((hi - lo) * 0.05).max(1e-12 + hi.abs().max(lo.abs()) * 1e-3);
        Some((lo - pad, hi + pad))
    }
}

// ---------------------------------------------------------------------------------------
// The structure markers: a text element whose content is a marker is replaced by a group
// tag once the SVG is written (plotters' SVG backend has no groups of its own).

const MARK: &str = "ppv-structure-mark";

/// The class of the group holding one panel's plotted points.
pub const DATA_GROUP_CLASS: &str = "plot-data";

fn mark<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, what: &str) -> Result<(), String> {
    area.draw_text(
        &format!("{} {}", MARK, what),
        &TextStyle::from(("sans-serif", 1)),
        (0, 0),
    )
    .map_err(|e| e.to_string())
}

/// Replace every marker text element with the group tag it stands for.
fn apply_marks(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(at) = rest.find(MARK) {
        let Some(open) = rest[..at].rfind("<text") else {
            break;
        };
        let Some(close_rel) = rest[at..].find("</text>") else {
            break;
        };
        let content = rest[at + MARK.len()..at + close_rel].trim();
        out.push_str(&rest[..open]);
        if let Some(area) = content.strip_prefix("open ") {
            out.push_str(&format!(
                "<g class=\"{}\" data-area=\"{}\">",
                DATA_GROUP_CLASS, area
            ));
        } else {
            out.push_str("</g>");
        }
        rest = &rest[at + close_rel + "</text>".len()..];
    }
    out.push_str(rest);
    out
}

// ---------------------------------------------------------------------------------------
// One panel: a plotting area with ticked axes and a legend column beside it.

#[derive(Clone, Copy, PartialEq)]
enum Shape {
    Circle,
    Square,
    Diamond,
    /// Marks a value clipped to the floor.
    TriangleDown,
}

const SHAPES: [Shape; 3] = [Shape::Circle, Shape::Square, Shape::Diamond];

struct Mark {
    at: (f64, f64),
    shape: Shape,
    filled: bool,
    colour: RGBColor,
    size: i32,
}

/// How a line is stroked: data (solid), a gate's bar (dashed), the seed's error (dotted).
#[derive(Clone, Copy, PartialEq)]
enum LineKind {
    Solid,
    Dashed,
    Dotted,
}

struct Line {
    points: Vec<(f64, f64)>,
    colour: RGBColor,
    kind: LineKind,
    width: u32,
}

struct LegendEntry {
    colour: RGBColor,
    /// `Some(kind)` draws a line sample.
    line: Option<LineKind>,
    marker: Option<(Shape, bool)>,
    text: String,
}

struct Panel {
    title: String,
    x_label: String,
    y_label: String,
    x: TickedAxis,
    y: TickedAxis,
    lines: Vec<Line>,
    marks: Vec<Mark>,
    /// (x, low, high, colour) vertical error bars.
    error_bars: Vec<(f64, f64, f64, RGBColor)>,
    /// (y, text, colour, at the left end): a value written above one end of a horizontal line.
    bar_labels: Vec<(f64, String, RGBColor, bool)>,
    legend: Vec<LegendEntry>,
}

const LEGEND_WIDTH: u32 = 290;
const LEGEND_CHARS: usize = 40;

fn err(e: impl ToString) -> String {
    e.to_string()
}

fn draw_mark<DB: DrawingBackend, CT: plotters::coord::CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'_, DB, CT>,
    m: &Mark,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let style = if m.filled {
        m.colour.filled()
    } else {
        m.colour.stroke_width(2)
    };
    let s = m.size;
    match m.shape {
        Shape::Circle => chart
            .draw_series(std::iter::once(
                EmptyElement::at(m.at) + Circle::new((0, 0), s as u32, style),
            ))
            .map(|_| ())
            .map_err(err),
        Shape::Square => chart
            .draw_series(std::iter::once(
                EmptyElement::at(m.at) + Rectangle::new([(-s, -s), (s, s)], style),
            ))
            .map(|_| ())
            .map_err(err),
        Shape::Diamond | Shape::TriangleDown => {
            let s1 = s + 1;
            let pts = if m.shape == Shape::Diamond {
                vec![(0, -s1), (s1, 0), (0, s1), (-s1, 0)]
            } else {
                vec![(-s1, -s), (s1, -s), (0, s1)]
            };
            if m.filled {
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at(m.at) + Polygon::new(pts, style),
                    ))
                    .map(|_| ())
                    .map_err(err)
            } else {
                let mut closed = pts.clone();
                closed.push(pts[0]);
                chart
                    .draw_series(std::iter::once(
                        EmptyElement::at(m.at) + PathElement::new(closed, style),
                    ))
                    .map(|_| ())
                    .map_err(err)
            }
        }
    }
}

/// Split a legend text into lines of at most `width` characters at spaces, hyphens or commas.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut current = String::new();
    let mut word = String::new();
    let flush_word = |current: &mut String, word: &mut String, lines: &mut Vec<String>| {
        if current.chars().count() + word.chars().count() > width && !current.is_empty() {
            lines.push(current.trim_end().to_string());
            current.clear();
        }
        current.push_str(word);
        word.clear();
    };
    for c in text.chars() {
        word.push(c);
        if c == ' ' || c == '-' || c == ',' || c == '_' {
            flush_word(&mut current, &mut word, &mut lines);
        }
    }
    flush_word(&mut current, &mut word, &mut lines);
    if !current.trim().is_empty() {
        lines.push(current.trim_end().to_string());
    }
    lines
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[LegendEntry],
    top: i32,
) -> Result<(), String> {
    let (_, h) = area.dim_in_pixel();
    let text_style = TextStyle::from(("sans-serif", 13))
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let mut y = top;
    let line_h = 15;
    for (k, e) in entries.iter().enumerate() {
        let lines = wrap(&e.text, LEGEND_CHARS);
        if y + line_h * lines.len() as i32 > h as i32 - 4 {
            let left = entries.len() - k;
            area.draw_text(&format!("... {} more", left), &text_style, (8, y))
                .map_err(err)?;
            break;
        }
        if let Some(kind) = e.line {
            if kind != LineKind::Solid {
                let pieces: &[(i32, i32)] = if kind == LineKind::Dashed {
                    &[(4, 10), (14, 20), (24, 30)]
                } else {
                    &[(4, 6), (10, 12), (16, 18), (22, 24), (28, 30)]
                };
                for &(a, b) in pieces {
                    area.draw(&PathElement::new(
                        vec![(a, y), (b, y)],
                        e.colour.stroke_width(2),
                    ))
                    .map_err(err)?;
                }
            } else {
                area.draw(&PathElement::new(
                    vec![(4, y), (30, y)],
                    e.colour.stroke_width(2),
                ))
                .map_err(err)?;
            }
        }
        if let Some((shape, filled)) = e.marker {
            let style = if filled {
                e.colour.filled()
            } else {
                e.colour.stroke_width(2)
            };
            let c = (17, y);
            match shape {
                Shape::Circle => area.draw(&Circle::new(c, 4, style)).map_err(err)?,
                Shape::Square => area
                    .draw(&Rectangle::new(
                        [(c.0 - 4, c.1 - 4), (c.0 + 4, c.1 + 4)],
                        style,
                    ))
                    .map_err(err)?,
                Shape::Diamond => area
                    .draw(&Polygon::new(
                        vec![
                            (c.0, c.1 - 5),
                            (c.0 + 5, c.1),
                            (c.0, c.1 + 5),
                            (c.0 - 5, c.1),
                        ],
                        style,
                    ))
                    .map_err(err)?,
                Shape::TriangleDown => area
                    .draw(&Polygon::new(
                        vec![(c.0 - 5, c.1 - 4), (c.0 + 5, c.1 - 4), (c.0, c.1 + 5)],
                        style,
                    ))
                    .map_err(err)?,
            }
        }
        for (i, l) in lines.iter().enumerate() {
            area.draw_text(l, &text_style, (38, y + i as i32 * line_h))
                .map_err(err)?;
        }
        y += line_h * lines.len() as i32 + 5;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, p: &Panel) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (w, _) = area.dim_in_pixel();
    let (plot_part, legend_part) = area.split_horizontally(w.saturating_sub(LEGEND_WIDTH));
    let mut chart = ChartBuilder::on(&plot_part)
        .caption(&p.title, ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(72)
        .build_cartesian_2d(p.x.clone(), p.y.clone())
        .map_err(err)?;
    let (xd, yd) = (p.x.format(), p.y.format());
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .x_label_formatter(&|v| xd.label(*v))
        .y_label_formatter(&|v| yd.label(*v))
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(err)?;
    let (px, py) = chart.plotting_area().get_pixel_range();
    mark(
        &plot_part,
        &format!("open {} {} {} {}", px.start, py.start, px.end, py.end),
    )?;
    for l in &p.lines {
        if l.points.len() < 2 {
            continue;
        }
        if l.kind != LineKind::Solid {
            let (size, gap) = if l.kind == LineKind::Dashed {
                (8, 5)
            } else {
                (2, 4)
            };
            chart
                .draw_series(DashedLineSeries::new(
                    l.points.clone(),
                    size,
                    gap,
                    l.colour.stroke_width(l.width),
                ))
                .map_err(err)?;
        } else {
            chart
                .draw_series(LineSeries::new(
                    l.points.clone(),
                    l.colour.stroke_width(l.width),
                ))
                .map_err(err)?;
        }
    }
    for (x, lo, hi, colour) in &p.error_bars {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(*x, *lo), (*x, *hi)],
                colour.stroke_width(1),
            )))
            .map_err(err)?;
    }
    for m in &p.marks {
        draw_mark(&mut chart, m)?;
    }
    mark(&plot_part, "close")?;
    let right = TextStyle::from(("sans-serif", 12)).pos(Pos::new(HPos::Right, VPos::Bottom));
    let left = TextStyle::from(("sans-serif", 12)).pos(Pos::new(HPos::Left, VPos::Bottom));
    for (y, text, colour, at_left) in &p.bar_labels {
        let (x, style) = if *at_left {
            (p.x.lo, &left)
        } else {
            (p.x.hi, &right)
        };
        chart
            .draw_series(std::iter::once(Text::new(
                text.clone(),
                (x, *y),
                style.color(colour),
            )))
            .map_err(err)?;
    }
    // The legend column starts level with the plotting area's top.
    let (_, base_y) = plot_part.get_base_pixel();
    draw_legend(&legend_part, &p.legend, py.start - base_y + 6)
}

/// Render a figure to an SVG string. Text is drawn by the SVG viewer, so no
/// font files are read here.
pub fn render_svg(fig: &Figure) -> Result<String, String> {
    let mut svg = String::new();
    {
        let size = if fig.heatmap.is_some() {
            (720, 520)
        } else {
            (720 + LEGEND_WIDTH, 480)
        };
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        if let Some(map) = &fig.heatmap {
            draw_heatmap(&root, fig, map)?;
        } else {
            draw_panel(&root, &series_panel(fig))?;
        }
        root.present().map_err(err)?;
    }
    Ok(apply_marks(&svg))
}

fn draw_heatmap<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    map: &Heatmap,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (lo, hi) = range_of(map.values.iter().copied(), false).unwrap_or((0.0, 1.0));
    let (ex, ey) = (
        if map.extent.0 > 0.0 {
            map.extent.0
        } else {
            1.0
        },
        if map.extent.1 > 0.0 {
            map.extent.1
        } else {
            1.0
        },
    );
    let mut chart = ChartBuilder::on(root)
        .caption(&fig.title, ("sans-serif", 18))
        .margin(12)
        .margin_right(36)
        .x_label_area_size(42)
        .y_label_area_size(72)
        .build_cartesian_2d(
            TickedAxis::new(0.0, ex, false),
            TickedAxis::new(0.0, ey, false),
        )
        .map_err(err)?;
    let (xd, yd) = (
        label_format(&axis_ticks(0.0, ex, false), false),
        label_format(&axis_ticks(0.0, ey, false), false),
    );
    chart
        .configure_mesh()
        .x_desc(&fig.x_label)
        .y_desc(&fig.y_label)
        .x_label_formatter(&|v| xd.label(*v))
        .y_label_formatter(&|v| yd.label(*v))
        .label_style(("sans-serif", 13))
        .disable_mesh()
        .draw()
        .map_err(err)?;
    let (px, py) = chart.plotting_area().get_pixel_range();
    mark(
        root,
        &format!("open {} {} {} {}", px.start, py.start, px.end, py.end),
    )?;
    if map.nx > 0 && map.ny > 0 && map.values.len() >= map.nx * map.ny {
        let dx = ex / map.nx as f64;
        let dy = ey / map.ny as f64;
        let cells = (0..map.ny).flat_map(|j| (0..map.nx).map(move |i| (i, j)));
        chart
            .draw_series(cells.map(|(i, j)| {
                let t = ((map.values[j * map.nx + i] - lo) / (hi - lo).max(1e-300)).clamp(0.0, 1.0);
                Rectangle::new(
                    [
                        (i as f64 * dx, j as f64 * dy),
                        ((i + 1) as f64 * dx, (j + 1) as f64 * dy),
                    ],
                    colour_map(t).filled(),
                )
            }))
            .map_err(err)?;
    }
    mark(root, "close")?;
    Ok(())
}

/// The one panel of a series figure: ranges over every finite point (and error bar).
fn series_panel(fig: &Figure) -> Panel {
    let keep = |p: &(f64, f64)| {
        p.0.is_finite() && p.1.is_finite() && (!fig.x_log || p.0 > 0.0) && (!fig.y_log || p.1 > 0.0)
    };
    let xs = fig
        .series
        .iter()
        .flat_map(|s| s.points.iter().filter(|p| keep(p)).map(|p| p.0));
    let mut ys: Vec<f64> = Vec::new();
    for s in &fig.series {
        for (i, p) in s.points.iter().enumerate() {
            if !keep(p) {
                continue;
            }
            ys.push(p.1);
            if let Some((m, pl)) = s.y_err.as_ref().and_then(|e| e.get(i)) {
                ys.push(p.1 + pl);
                if !fig.y_log || p.1 - m > 0.0 {
                    ys.push(p.1 - m);
                }
            }
        }
    }
    let (x0, x1) = range_of(xs, fig.x_log).unwrap_or((1.0, 10.0));
    let (y0, y1) = range_of(ys.into_iter(), fig.y_log).unwrap_or((1.0, 10.0));
    let mut panel = Panel {
        title: fig.title.clone(),
        x_label: fig.x_label.clone(),
        y_label: fig.y_label.clone(),
        x: TickedAxis::new(x0, x1, fig.x_log),
        y: TickedAxis::new(y0, y1, fig.y_log),
        lines: Vec::new(),
        marks: Vec::new(),
        error_bars: Vec::new(),
        bar_labels: Vec::new(),
        legend: Vec::new(),
    };
    for (k, s) in fig.series.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(keep).collect();
        let (line, marker, size) = match s.style {
            SeriesStyle::Line => (Some(LineKind::Solid), None, 0),
            SeriesStyle::LineMarkers => (Some(LineKind::Solid), Some((Shape::Circle, true)), 3),
            SeriesStyle::Markers => (None, Some((Shape::Circle, true)), 4),
            SeriesStyle::Dashed => (Some(LineKind::Dashed), None, 0),
        };
        if let Some(kind) = line {
            panel.lines.push(Line {
                points: pts.clone(),
                colour,
                kind,
                width: 2,
            });
        }
        if let Some((shape, filled)) = marker {
            panel.marks.extend(pts.iter().map(|p| Mark {
                at: *p,
                shape,
                filled,
                colour,
                size,
            }));
        }
        if let Some(errs) = &s.y_err {
            for (p, (m, pl)) in s.points.iter().zip(errs.iter()) {
                if !keep(p) {
                    continue;
                }
                let lo = if fig.y_log && p.1 - m <= 0.0 {
                    y0
                } else {
                    p.1 - m
                };
                panel
                    .error_bars
                    .push((p.0, lo.max(y0), (p.1 + pl).min(y1), colour));
            }
        }
        panel.legend.push(LegendEntry {
            colour,
            line,
            marker,
            text: s.label.clone(),
        });
    }
    panel
}

// ---------------------------------------------------------------------------------------
// Accuracy against cost: small multiples.

const CELL: (u32, u32) = (800, 400);

/// The errors a panel draws (floored ones at the floor) and its bars.
fn panel_values(p: &CostPanel) -> impl Iterator<Item = f64> + '_ {
    p.series
        .iter()
        .flat_map(|s| s.points.iter().map(|q| q.error.max(p.floor)))
        .chain(p.bars.iter().map(|b| b.value))
        .chain(p.seeds.iter().map(|b| b.value))
}

/// The panel of a cost figure, on the figure's shared time axis and its group's error range.
fn cost_panel(p: &CostPanel, x_label: &str, x: &TickedAxis, y: (f64, f64)) -> Panel {
    let (y0, y1) = y;
    let mut panel = Panel {
        title: p.title.clone(),
        x_label: x_label.to_string(),
        y_label: p.y_label.clone(),
        x: x.clone(),
        y: TickedAxis::new(y0, y1, true),
        lines: Vec::new(),
        marks: Vec::new(),
        error_bars: Vec::new(),
        bar_labels: Vec::new(),
        legend: Vec::new(),
    };
    let mut any_floored = false;
    for (k, s) in p.series.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let shape = SHAPES[k % SHAPES.len()];
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .map(|q| (q.wall_s.clamp(x.lo, x.hi), q.error.max(p.floor)))
            .collect();
        if !p.pareto {
            panel.lines.push(Line {
                points: pts.clone(),
                colour,
                kind: LineKind::Solid,
                width: 2,
            });
        }
        for (q, at) in s.points.iter().zip(pts.iter()) {
            let floored = p.is_floored(q.error);
            any_floored |= floored;
            panel.marks.push(Mark {
                at: *at,
                shape: if floored { Shape::TriangleDown } else { shape },
                filled: q.gated,
                colour,
                size: 4,
            });
        }
        panel.legend.push(LegendEntry {
            colour,
            line: (!p.pareto).then_some(LineKind::Solid),
            marker: Some((shape, true)),
            text: s.label.clone(),
        });
    }
    if p.pareto {
        let all: Vec<(f64, f64)> = p
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .map(|q| (q.wall_s.clamp(x.lo, x.hi), q.error.max(p.floor)))
            .collect();
        let front: Vec<(f64, f64)> = pareto_front(&all).iter().map(|&i| all[i]).collect();
        for at in &front {
            panel.marks.push(Mark {
                at: *at,
                shape: Shape::Circle,
                filled: false,
                colour: BLACK,
                size: 8,
            });
        }
        panel.lines.push(Line {
            points: front,
            colour: BLACK,
            kind: LineKind::Solid,
            width: 1,
        });
        panel.legend.push(LegendEntry {
            colour: BLACK,
            line: Some(LineKind::Solid),
            marker: Some((Shape::Circle, false)),
            text: "Pareto front: no other point both cheaper and more accurate".to_string(),
        });
    }
    for b in &p.bars {
        let colour = b.series.map_or(GREY, |k| PALETTE[k % PALETTE.len()]);
        panel.lines.push(Line {
            points: vec![(x.lo, b.value), (x.hi, b.value)],
            colour,
            kind: LineKind::Dashed,
            width: 2,
        });
        let value = b.label.split(" (").next().unwrap_or(&b.label);
        let value = value.strip_prefix("bar ").unwrap_or(value).to_string();
        panel.bar_labels.push((b.value, value, colour, false));
        panel.legend.push(LegendEntry {
            colour,
            line: Some(LineKind::Dashed),
            marker: None,
            text: b.label.clone(),
        });
    }
    for b in &p.seeds {
        let colour = b.series.map_or(SEED_COLOUR, |k| PALETTE[k % PALETTE.len()]);
        panel.lines.push(Line {
            points: vec![(x.lo, b.value), (x.hi, b.value)],
            colour,
            kind: LineKind::Dotted,
            width: 2,
        });
        let value = b.label.split(" (").next().unwrap_or(&b.label).to_string();
        panel.bar_labels.push((b.value, value, colour, true));
        panel.legend.push(LegendEntry {
            colour,
            line: Some(LineKind::Dotted),
            marker: None,
            text: b.label.clone(),
        });
    }
    if any_floored {
        panel.legend.push(LegendEntry {
            colour: GREY,
            line: None,
            marker: Some((Shape::TriangleDown, true)),
            text: format!("at or below {}: drawn at it", tick_label(p.floor)),
        });
    }
    panel
}

/// Render an accuracy-cost figure: a grid of panels (two per row) on one time axis,
/// each with its legend column, and the caption lines under the grid.
pub fn render_cost_svg(fig: &CostFigure) -> Result<String, String> {
    let n = fig.panels.len().max(1);
    let cols = if n == 1 { 1 } else { 2 };
    let rows = n.div_ceil(cols);
    let width = CELL.0 * cols as u32;
    let caption: Vec<String> = fig
        .notes
        .iter()
        .flat_map(|t| wrap(t, (width as usize / 7).max(40)))
        .collect();
    let head = 40u32;
    let foot = 12 + 17 * caption.len() as u32;
    let height = head + CELL.1 * rows as u32 + foot;
    let xs = fig.panels.iter().flat_map(|p| {
        p.series
            .iter()
            .flat_map(|s| s.points.iter().map(|q| q.wall_s))
    });
    let (x0, x1) = range_of(xs, true).unwrap_or((0.1, 10.0));
    let x = TickedAxis::new(x0, x1, true);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (title, rest) = root.split_vertically(head);
        let (grid, footer) = rest.split_vertically(CELL.1 * rows as u32);
        title
            .draw_text(
                &fig.title,
                &TextStyle::from(("sans-serif", 20))
                    .color(&BLACK)
                    .pos(Pos::new(HPos::Center, VPos::Center)),
                (width as i32 / 2, head as i32 / 2),
            )
            .map_err(err)?;
        let cells = grid.split_evenly((rows, cols));
        for (p, cell) in fig.panels.iter().zip(cells.iter()) {
            let group = fig
                .panels
                .iter()
                .filter(|q| q.y_group == p.y_group)
                .flat_map(panel_values);
            let y = range_of(group, true).unwrap_or((p.floor.max(1e-12), 10.0));
            draw_panel(cell, &cost_panel(p, &fig.x_label, &x, y))?;
        }
        let style = TextStyle::from(("sans-serif", 13)).color(&BLACK);
        for (i, line) in caption.iter().enumerate() {
            footer
                .draw_text(line, &style, (12, 6 + 17 * i as i32))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    Ok(apply_marks(&svg))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_no_float_noise() {
        assert_eq!(tick_label(0.30000000000000004), "0.3");
        assert_eq!(tick_label(9.999999999e-5), "1.0e-4");
        assert_eq!(tick_label(1500.0), "1500");
        assert_eq!(tick_label(0.0125), "0.0125");
        assert_eq!(tick_label(-2.5), "-2.5");
    }

    #[test]
    fn at_least_three_ticks_whatever_the_range() {
        // Many decades: decades only, thinned to at most seven.
        let t = axis_ticks(1e-12, 1e3, true);
        assert!(t.len() >= 3 && t.len() <= 8, "{:?}", t);
        assert!(t
            .iter()
            .all(|v| (v.log10() - v.log10().round()).abs() < 1e-9));
        // About a decade: 1-2-5.
        assert_eq!(
            axis_ticks(0.15, 1.2, true)
                .iter()
                .map(|v| tick_label(*v))
                .collect::<Vec<_>>(),
            ["0.2", "0.5", "1"]
        );
        // Under a decade: 1..9 x 10^k.
        assert_eq!(
            axis_ticks(2.5, 6.5, true)
                .iter()
                .map(|v| tick_label(*v))
                .collect::<Vec<_>>(),
            ["3", "4", "5", "6"]
        );
        // Under a decade across a power of ten: 1.2 and 1.5 x 10^k label the top.
        assert_eq!(
            axis_ticks(2.8, 14.0, true)
                .iter()
                .map(|v| tick_label(*v))
                .collect::<Vec<_>>(),
            ["3", "4", "5", "6", "7", "8", "9", "10", "12"]
        );
        // Well under a decade: evenly spaced.
        let t = axis_ticks(4.2, 4.45, true);
        assert!(t.len() >= 3, "{:?}", t);
        assert!(t.iter().all(|v| (4.2..=4.45).contains(v)));
        // Linear, tiny and negative ranges.
        for (lo, hi) in [(0.0, 1.0), (-3.0, -2.9), (1.0, 1.0 + 1e-9), (-1e6, 2e6)] {
            let t = axis_ticks(lo, hi, false);
            assert!(t.len() >= 3 && t.len() <= 11, "{} {} {:?}", lo, hi, t);
            let f = label_format(&t, false);
            let labels: Vec<String> = t.iter().map(|v| f.label(*v)).collect();
            assert!(labels.windows(2).all(|w| w[0] != w[1]), "{:?}", labels);
        }
        assert!(axis_ticks(1.0, 1.0, false).is_empty());
        // A linear axis does not mix scientific and plain labels.
        let t = axis_ticks(0.0, 1.5e-3, false);
        let f = label_format(&t, false);
        let labels: Vec<String> = t.iter().map(|v| f.label(*v)).collect();
        assert!(
            labels.iter().skip(1).all(|l| l.contains('e')),
            "{:?}",
            labels
        );
    }

    #[test]
    fn legend_text_wraps_at_word_breaks() {
        let lines = wrap("model-a-difelice-divided-smoothed-sampling p = 1.93", 20);
        assert!(lines.len() >= 3);
        assert!(lines.iter().all(|l| l.chars().count() <= 20), "{:?}", lines);
        assert_eq!(
            lines.concat().replace(' ', ""),
            "model-a-difelice-divided-smoothed-samplingp=1.93"
        );
    }

    #[test]
    fn svg_renders_series_and_heatmap() {
        let fig = Figure::new("t", "title", "x", "y").log_log().with_series(
            Series::new("a", vec![(1.0, 2.0), (10.0, 0.2)], SeriesStyle::LineMarkers)
                .with_errors(vec![(0.1, 0.1), (0.01, 0.02)]),
        );
        let svg = render_svg(&fig).unwrap();
        assert!(svg.contains("<svg") && svg.contains("title"));
        assert!(!svg.contains(MARK));
        assert_eq!(svg.matches("<g class=\"plot-data\"").count(), 1);
        assert_eq!(svg.matches("<g ").count(), svg.matches("</g>").count());
        let mut map = Figure::new("h", "height map", "x [m]", "y [m]");
        map.heatmap = Some(Heatmap {
            nx: 2,
            ny: 2,
            values: vec![0.0, 1.0, 2.0, 3.0],
            extent: (1.0, 1.0),
        });
        assert!(render_svg(&map).unwrap().matches("<rect").count() >= 4);
    }

    #[test]
    fn cost_figure_marks_floored_points_and_bars() {
        let panel = CostPanel {
            title: "p".into(),
            y_label: "error [%]".into(),
            series: vec![CostSeries {
                label: "case a".into(),
                points: vec![
                    CostPoint {
                        wall_s: 0.1,
                        error: 0.0,
                        gated: true,
                    },
                    CostPoint {
                        wall_s: 0.2,
                        error: 2.0,
                        gated: false,
                    },
                ],
            }],
            bars: vec![GateLine {
                value: 1.0,
                label: "bar 1 %".into(),
                series: None,
            }],
            seeds: vec![GateLine {
                value: 1.7,
                label: "seed 1.7 % (mean)".into(),
                series: None,
            }],
            pareto: false,
            floor: 1e-6,
            y_group: 0,
        };
        assert!(panel.is_floored(0.0) && panel.is_floored(f64::NAN) && !panel.is_floored(2.0));
        let fig = CostFigure {
            title: "t".into(),
            x_label: "wall time [s]".into(),
            panels: vec![panel.clone(), panel],
            notes: vec!["a caption".into()],
        };
        let svg = render_cost_svg(&fig).unwrap();
        assert_eq!(svg.matches("<g class=\"plot-data\"").count(), 2);
        assert!(svg.contains("at or below 1.0e-6") && svg.contains("bar 1 %"));
        assert!(svg.contains("a caption"));
        // The legend entry and the label at the line's left end.
        assert!(svg.contains("seed 1.7 % (mean)") && svg.matches("seed 1.7 %").count() >= 2);
    }

    #[test]
    fn pareto_front_keeps_the_points_nothing_beats_on_both() {
        // (cost, error)
        let pts = [
            (1.0, 5.0), // cheapest: on the front
            (2.0, 6.0), // beaten by (1, 5)
            (3.0, 1.0), // on the front
            (3.0, 2.0), // same cost as (3, 1): not both lower, so on the front
            (4.0, 0.5), // on the front
            (5.0, 0.7), // beaten by (4, 0.5)
            (f64::NAN, 0.1),
            (0.5, f64::INFINITY),
        ];
        assert_eq!(pareto_front(&pts), vec![0, 2, 3, 4]);
        assert!(pareto_front(&[]).is_empty());
        assert_eq!(pareto_front(&[(1.0, 1.0), (1.0, 1.0)]), vec![0, 1]);
    }
}
