//! Drawing a prepared chart as SVG.
//!
//! Everything is emitted here rather than through plotters' SVG backend,
//! which (0.3) rounds every coordinate to whole pixels — slow curves then
//! staircase — writes text as single `<text>` elements (no sub- or
//! superscripts), draws legend keys as solid lines whatever the series'
//! dash, and places legends only at fixed positions whatever lies under
//! them. What remains for a drawing layer — lines, polygons, a clip path —
//! is a few lines of SVG, so this module writes it directly: coordinates
//! with two decimals, text via [`super::text`], ticks via [`super::ticks`]
//! and [`super::format`], the legend via [`super::legend`]. The pieces of a
//! chart — axes, ticks, titles, layout, data, legend — are functions of their
//! own, so [`super::stacked`] draws a chart and its panel with the same code.

use super::format::{self, Labels};
use super::legend::{self, Placement, Rect};
use super::style::{self, n};
use super::text::{self, Anchor};
use super::ticks::{self, Ticks};
use super::{ChartData, LegendEntry, Markers};
use std::fmt::Write;

/// The chart's own size in px (pages scale it).
pub const WIDTH: f64 = 820.0;
pub const HEIGHT: f64 = 520.0;
/// Tick labels and legend text, px (≥ 12 at the chart's own size).
pub const TICK_PX: f64 = 15.0;
/// Axis titles, px.
pub const TITLE_PX: f64 = 16.0;
pub(super) const LEGEND_PX: f64 = 15.0;
pub(super) const TICK_LEN: f64 = 5.0;
const KEY_LEN: f64 = 34.0;
/// Height of one row of mark labels above the plot area, px.
const MARK_ROW: f64 = TICK_PX * 1.35;
/// Least horizontal gap between two mark labels of one row, px.
const MARK_GAP: f64 = 8.0;
/// Colours of marks: plain percentiles grey, design values vermillion
/// (Okabe–Ito), so a design value stands out in colour and in weight.
const MARK_COLOUR: &str = "#555";
const STRONG_COLOUR: &str = "#D55E00";
/// Histogram bars: Okabe–Ito blue, slightly transparent so grid lines show.
const COLUMN_COLOUR: &str = "#0072B2";
/// Marker spacing along x, px.
const MARKER_EVERY: f64 = 70.0;
const MARKER_SIZE: f64 = 8.0;

/// One axis: range, scale and ticks.
pub(super) struct Axis {
    pub(super) lo: f64,
    pub(super) hi: f64,
    log: bool,
    pub(super) ticks: Ticks,
    pub(super) labels: Labels,
}

impl Axis {
    /// Position in [0, 1] of value `v`.
    pub(super) fn frac(&self, v: f64) -> f64 {
        if self.log {
            (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }

    /// `widen`: the range is not fixed, so a log axis may grow to end on a
    /// tick rather than crowd its labels.
    fn new(lo: f64, hi: f64, log: bool, min: usize, max: usize, widen: bool) -> Axis {
        let (lo, hi, ticks) = if log {
            ticks::log_widened(lo, hi, min, max, widen)
        } else {
            (lo, hi, ticks::linear(lo, hi, min, max))
        };
        let labels = format::labels(&ticks, log);
        Axis {
            lo,
            hi,
            log,
            ticks,
            labels,
        }
    }

    pub(super) fn widest_label(&self) -> f64 {
        self.labels
            .labels
            .iter()
            .map(|l| text::width(l, TICK_PX))
            .fold(0.0, f64::max)
    }

    /// The axis title with the ×10ⁿ factor of its labels.
    /// With a factor, the title's last `[unit]` becomes `[10ⁿ unit]`
    /// ("altitude [10³ ft]"); a title without a unit gets "×10ⁿ".
    pub(super) fn title(&self, title: &str) -> String {
        let Some(k) = self.labels.factor else {
            return title.to_string();
        };
        match title.rfind('[') {
            Some(i) if title[i..].contains(']') => {
                format!("{}[{} {}", &title[..i], format::power(k), &title[i + 1..])
            }
            _ => format!("{title}  {}", format::factor_note(k)),
        }
    }
}

/// Padded data bounds of an axis.
pub fn bounds(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        if hi <= lo {
            return (lo / 2.0, hi * 2.0);
        }
        let f = (hi / lo).powf(0.03);
        (lo / f, hi * f)
    } else {
        let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
        (lo - 0.04 * span, hi + 0.04 * span)
    }
}

/// The x axis with as many ticks as fit without labels touching.
pub(super) fn x_axis(lo: f64, hi: f64, log: bool, width: f64, widen: bool) -> Axis {
    let mut max = 10;
    loop {
        let a = Axis::new(lo, hi, log, 3, max, widen);
        let n = a.ticks.values.len();
        let fits = a
            .ticks
            .values
            .windows(2)
            .zip(a.labels.labels.windows(2))
            .all(|(v, l)| {
                let gap = (a.frac(v[1]) - a.frac(v[0])) * width;
                gap >= (text::width(&l[0], TICK_PX) + text::width(&l[1], TICK_PX)) / 2.0 + 12.0
            });
        if fits || max <= 3 || n <= 3 {
            return a;
        }
        max = n - 1;
    }
}

/// The entries of the legend: declared, else one per distinct curve label.
fn legend_entries(data: &ChartData) -> Vec<LegendEntry> {
    if !data.legend.is_empty() {
        return data.legend.clone();
    }
    let mut out: Vec<LegendEntry> = Vec::new();
    for c in &data.curves {
        if !out.iter().any(|e| e.label == c.label) {
            out.push(LegendEntry {
                label: c.label.clone(),
                colour: Some(c.colour),
                dashed: c.dashed,
                marker: true,
            });
        }
    }
    out
}

/// The dash pattern of a curve: declared dashes keep their meaning; without
/// them, the style cycle's dash.
fn dash(dashed: bool, colour: usize, declared: bool) -> Option<&'static str> {
    if dashed {
        Some(style::DECLARED_DASH)
    } else if declared {
        None
    } else {
        style::DASHES[colour % style::DASHES.len()]
    }
}

pub(super) fn line_attrs(stroke: &str, dash: Option<&str>, width: f64) -> String {
    let mut s = format!(
        "fill=\"none\" stroke=\"{stroke}\" stroke-width=\"{}\" stroke-linejoin=\"round\" stroke-linecap=\"butt\"",
        n(width)
    );
    if let Some(d) = dash {
        let _ = write!(s, " stroke-dasharray=\"{d}\"");
    }
    s
}

/// Mark labels laid out above the plot: for each mark (row, centre x), and
/// the number of rows. A label is centred on its line (kept inside the
/// chart) in the lowest row where it clears the labels already there.
fn mark_rows(data: &ChartData, x: &Axis, plot: &Rect) -> (Vec<(usize, f64)>, usize) {
    let mut rows: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut out = Vec::new();
    for m in &data.marks {
        let w = text::width(&m.label, TICK_PX);
        let px = plot.x + x.frac(m.x).clamp(0.0, 1.0) * plot.w;
        let cx = px.clamp(4.0 + w / 2.0, WIDTH - 4.0 - w / 2.0);
        let (a, b) = (cx - w / 2.0, cx + w / 2.0);
        let free = |row: &Vec<(f64, f64)>| {
            row.iter()
                .all(|&(l, r)| b + MARK_GAP <= l || a >= r + MARK_GAP)
        };
        let k = match rows.iter().position(free) {
            Some(k) => k,
            None => {
                rows.push(Vec::new());
                rows.len() - 1
            }
        };
        rows[k].push((a, b));
        out.push((k, cx));
    }
    (out, rows.len())
}

/// A pixel box from two corners in any order.
fn px_rect(a: (f64, f64), b: (f64, f64)) -> Rect {
    Rect {
        x: a.0.min(b.0),
        y: a.1.min(b.1),
        w: (a.0 - b.0).abs(),
        h: (a.1 - b.1).abs(),
    }
}

/// The opening of a chart's SVG document: size, title, white background and
/// the clip path of the plot area.
pub(super) fn svg_head(title: &str, w: f64, h: f64, plot: &Rect) -> String {
    format!(
        "{}<defs>{}</defs>\n",
        svg_open(title, w, h),
        clip_path("plot", plot)
    )
}

/// The `<svg>` element, its title and its white background.
pub(super) fn svg_open(title: &str, w: f64, h: f64) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"Helvetica, Arial, 'Liberation Sans', sans-serif\" fill=\"#222\">\n<title>{}</title>\n<rect width=\"{w}\" height=\"{h}\" fill=\"#fff\"/>\n",
        crate::report::escape::xml(title),
        w = n(w),
        h = n(h)
    )
}

/// A clip path `id` of one plot area.
pub(super) fn clip_path(id: &str, plot: &Rect) -> String {
    format!(
        "<clipPath id=\"{id}\"><rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/></clipPath>",
        n(plot.x),
        n(plot.y),
        n(plot.w),
        n(plot.h)
    )
}

/// The plot frame, tagged `plot-area` (the browser test measures data and
/// legend against it).
pub(super) fn frame(plot: &Rect) -> String {
    format!(
        "<rect class=\"plot-area\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\" stroke-width=\"1\"/>\n",
        n(plot.x),
        n(plot.y),
        n(plot.w),
        n(plot.h)
    )
}

/// The legend's box, tagged `legend` (the browser test checks that no data
/// lies under it).
pub(super) fn legend_box(r: &Rect) -> String {
    format!(
        "<rect class=\"legend\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#fff\" fill-opacity=\"0.92\" stroke=\"#bbb\"/>\n",
        n(r.x),
        n(r.y),
        n(r.w),
        n(r.h)
    )
}

/// The x tick marks, grid lines and labels below `plot`.
pub(super) fn x_ticks(s: &mut String, x: &Axis, plot: &Rect) {
    x_ticks_labelled(s, x, plot, true);
}

/// The x tick marks and grid lines of `plot`, with their labels below it
/// when `labels` (a plot stacked over another leaves them to the lower one).
pub(super) fn x_ticks_labelled(s: &mut String, x: &Axis, plot: &Rect, labels: bool) {
    let py1 = plot.y + plot.h;
    for (v, l) in x.ticks.values.iter().zip(&x.labels.labels) {
        let px = plot.x + x.frac(*v) * plot.w;
        let _ = writeln!(
            s,
            "<path d=\"M{0} {1}V{2}M{0} {2}v{3}\" stroke=\"#e5e5e5\" stroke-width=\"1\"/><path d=\"M{0} {2}v{3}\" stroke=\"#444\"/>",
            n(px),
            n(plot.y),
            n(py1),
            n(TICK_LEN)
        );
        if !labels {
            continue;
        }
        s.push_str(&text::svg(
            l,
            px,
            py1 + TICK_LEN + 4.0 + TICK_PX * 0.8,
            TICK_PX,
            Anchor::Middle,
            false,
        ));
        s.push('\n');
    }
}

/// The y tick marks, grid lines and labels left of `plot`.
pub(super) fn y_ticks(s: &mut String, y: &Axis, plot: &Rect) {
    let px0 = plot.x;
    for (v, l) in y.ticks.values.iter().zip(&y.labels.labels) {
        let py = plot.y + (1.0 - y.frac(*v)) * plot.h;
        let _ = writeln!(
            s,
            "<path d=\"M{0} {1}H{2}\" stroke=\"#e5e5e5\" stroke-width=\"1\"/><path d=\"M{0} {1}h-{3}\" stroke=\"#444\"/>",
            n(px0),
            n(py),
            n(plot.x + plot.w),
            n(TICK_LEN)
        );
        s.push_str(&text::svg(
            l,
            px0 - TICK_LEN - 4.0,
            py + TICK_PX * 0.35,
            TICK_PX,
            Anchor::End,
            false,
        ));
        s.push('\n');
    }
}

/// The x axis title, centred under `plot` with its baseline at `baseline`.
pub(super) fn x_title(s: &mut String, x: &Axis, title: &str, plot: &Rect, baseline: f64) {
    s.push_str(&text::svg(
        &x.title(title),
        plot.x + plot.w / 2.0,
        baseline,
        TITLE_PX,
        Anchor::Middle,
        false,
    ));
    s.push('\n');
}

/// The y axis title, turned and centred on `plot`'s height.
pub(super) fn y_title(s: &mut String, y: &Axis, title: &str, plot: &Rect) {
    s.push_str(&text::svg(
        &y.title(title),
        14.0 + TITLE_PX,
        plot.y + plot.h / 2.0,
        TITLE_PX,
        Anchor::Middle,
        true,
    ));
    s.push('\n');
}

/// Space below a line chart's plot: x tick labels and the x title, px.
pub(super) const BOTTOM: f64 = TICK_LEN + 8.0 + TICK_PX + 12.0 + TITLE_PX + 12.0;

/// The x range of a chart: declared, else the padded bounds of its curves,
/// bars and marks.
fn x_extent(data: &ChartData) -> (f64, f64) {
    data.x_range.unwrap_or_else(|| {
        bounds(
            data.curves
                .iter()
                .flat_map(|c| c.points.iter().map(|p| p.0))
                .chain(data.columns.iter().flat_map(|c| [c.x0, c.x1]))
                .chain(data.marks.iter().map(|m| m.x)),
            data.log_x,
        )
    })
}

/// The y axis of a chart: its declared range, else the padded bounds of its
/// curves and bars (a log axis widened to end on a tick).
pub(super) fn y_axis(data: &ChartData) -> Axis {
    let (y0, y1) = data.y_range.unwrap_or_else(|| {
        bounds(
            data.curves
                .iter()
                .flat_map(|c| c.points.iter().map(|p| p.1))
                .chain(data.columns.iter().flat_map(|c| [0.0, c.y])),
            data.log_y,
        )
    });
    Axis::new(y0, y1, data.log_y, 4, 8, data.y_range.is_none())
}

/// A linear axis for a short plot: 4 to 6 ticks inside [lo, hi], as any
/// axis chooses them (at most 6: 25 px apart in a 150 px plot). Inside a
/// range, two neighbouring 1-2-5 steps can give 3 ticks and 7 or more
/// ([0.3, 3.7]: 1, 2, 3 or 0.5 … 3.5); the range is then widened to end on
/// the ticks of the largest step that gives at least 4 ([0, 4]). The next
/// larger step gave at most 3, so the range spans at most 2 of its steps, 5
/// of this one: 4 to 7 ticks.
pub(super) fn short_axis(lo: f64, hi: f64) -> Axis {
    let inside = Axis::new(lo, hi, false, 4, 6, false);
    let span = hi - lo;
    if inside.ticks.values.len() >= 4 || !(span > 0.0 && span.is_finite()) {
        return inside;
    }
    let snap = |step: f64| ((lo / step).floor() * step, (hi / step).ceil() * step);
    let count = |step: f64| {
        let (a, b) = snap(step);
        ((b - a) / step).round() as usize + 1
    };
    // 10ᵉ (at least the span: at most 3 ticks), then 5, 2, 1 × 10ᵉ⁻¹, …
    let top = span.log10().ceil() as i32;
    match (top - 30..=top)
        .rev()
        .flat_map(|e| [10.0, 5.0, 2.0].map(|m| m * 10f64.powi(e - 1)))
        .find(|&step| count(step) >= 4)
    {
        Some(step) => {
            let (a, b) = snap(step);
            Axis::new(a, b, false, 4, count(step), false)
        }
        None => inside,
    }
}

/// The left margin of a plot whose widest y tick label is `widest` px: the
/// y title, the labels, the tick marks.
pub(super) fn left_margin(widest: f64) -> f64 {
    14.0 + TITLE_PX * 1.2 + 10.0 + widest + TICK_LEN + 6.0
}

/// How the curves of a figure are styled.
#[derive(Debug, Clone, Copy)]
pub(super) struct CurveStyle {
    /// Some curve is declared dashed: dashes keep that meaning and the other
    /// curves are solid (no style-cycle dashes).
    declared: bool,
    /// Several curves: markers tell them apart.
    several: bool,
}

impl CurveStyle {
    pub(super) fn of(data: &ChartData) -> CurveStyle {
        CurveStyle {
            declared: data.curves.iter().any(|c| c.dashed),
            // One curve needs no markers to be told apart.
            several: data.curves.len() > 1,
        }
    }
}

/// A point in data units → pixels of `plot`.
fn to_px(x: &Axis, y: &Axis, plot: &Rect, p: (f64, f64)) -> (f64, f64) {
    (
        plot.x + x.frac(p.0) * plot.w,
        plot.y + (1.0 - y.frac(p.1)) * plot.h,
    )
}

/// Every curve run and reference line of `data` as pixel polylines.
fn polylines(data: &ChartData, x: &Axis, y: &Axis, plot: &Rect) -> Vec<Vec<(f64, f64)>> {
    let mut lines = Vec::new();
    for c in &data.curves {
        for run in c.runs() {
            lines.push(run.iter().map(|&p| to_px(x, y, plot, p)).collect());
        }
    }
    for m in data.x_marks.iter().chain(data.marks.iter().map(|m| &m.x)) {
        lines.push(vec![
            to_px(x, y, plot, (*m, y.lo)),
            to_px(x, y, plot, (*m, y.hi)),
        ]);
    }
    lines
}

/// The pixel boxes of `data`'s bars.
fn boxes(data: &ChartData, x: &Axis, y: &Axis, plot: &Rect) -> Vec<Rect> {
    let (y0, y1) = (y.lo, y.hi);
    let column_base = if data.log_y { y0 } else { 0.0f64.clamp(y0, y1) };
    data.columns
        .iter()
        .map(|c| {
            px_rect(
                to_px(x, y, plot, (c.x0, column_base)),
                to_px(x, y, plot, (c.x1, c.y.clamp(y0, y1))),
            )
        })
        .collect()
}

/// A chart's legend: its entries and size.
pub(super) struct Legend {
    entries: Vec<LegendEntry>,
    w: f64,
    h: f64,
    row: f64,
}

impl Legend {
    pub(super) fn of(data: &ChartData) -> Legend {
        let entries = legend_entries(data);
        let w = entries
            .iter()
            .map(|e| text::width(&e.label, LEGEND_PX))
            .fold(0.0, f64::max)
            + KEY_LEN
            + 26.0;
        let row = LEGEND_PX * 1.45;
        let h = entries.len() as f64 * row + 12.0;
        Legend { entries, w, h, row }
    }

    fn shown(&self) -> bool {
        self.entries.len() > 1
    }
}

/// Where a line chart's plot goes: its box, its x axis, its mark labels and
/// its legend.
pub(super) struct Layout {
    pub(super) plot: Rect,
    pub(super) x: Axis,
    mark_at: Vec<(usize, f64)>,
    legend_at: Option<Rect>,
}

/// The layout of `data`'s plot, `left` px from the left, ending `bottom` px
/// above `height`: the plot is as wide as the chart leaves it, below the
/// rows of its mark labels, with the legend in a free corner, else on the
/// right (the plot narrowed for it).
pub(super) fn layout(
    data: &ChartData,
    y: &Axis,
    legend: &Legend,
    left: f64,
    height: f64,
    bottom: f64,
) -> Layout {
    let (x0, x1) = x_extent(data);
    let mut right = 28.0;
    // Mark labels take rows above the plot; their layout depends on the
    // plot's width only, not on its top.
    let plot_for = |right: f64, top: f64| Rect {
        x: left,
        y: top,
        w: WIDTH - left - right,
        h: height - top - bottom,
    };
    let top_for = |rows: usize| {
        if rows == 0 {
            16.0
        } else {
            10.0 + rows as f64 * MARK_ROW + 6.0
        }
    };
    let mut plot = plot_for(right, 16.0);
    let mut x = x_axis(x0, x1, data.log_x, plot.w, data.x_range.is_none());
    let (mut mark_at, rows) = mark_rows(data, &x, &plot);
    plot = plot_for(right, top_for(rows));
    let mut legend_at = None;
    if legend.shown() {
        match legend::place_clear(
            legend.w,
            legend.h,
            &plot,
            &polylines(data, &x, y, &plot),
            &boxes(data, &x, y, &plot),
        ) {
            Placement::Inside(r) => legend_at = Some(r),
            Placement::Outside => {
                right = legend.w + 24.0;
                plot = plot_for(right, 16.0);
                x = x_axis(x0, x1, data.log_x, plot.w, data.x_range.is_none());
                let (at, rows) = mark_rows(data, &x, &plot);
                mark_at = at;
                plot = plot_for(right, top_for(rows));
                legend_at = Some(Rect {
                    x: plot.x + plot.w + 14.0,
                    y: plot.y,
                    w: legend.w,
                    h: legend.h,
                });
            }
        }
    }
    Layout {
        plot,
        x,
        mark_at,
        legend_at,
    }
}

/// Bars, reference lines and curves of `data` in `plot` (the caller clips).
pub(super) fn draw_data(
    s: &mut String,
    data: &ChartData,
    x: &Axis,
    y: &Axis,
    plot: &Rect,
    style: CurveStyle,
) {
    let (y0, y1) = (y.lo, y.hi);
    for r in boxes(data, x, y, plot) {
        let _ = writeln!(
            s,
            "<rect class=\"data\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{COLUMN_COLOUR}\" fill-opacity=\"0.8\" stroke=\"#fff\" stroke-width=\"0.75\"/>",
            n(r.x),
            n(r.y),
            n(r.w),
            n(r.h)
        );
    }
    for &m in &data.x_marks {
        let (a, b) = (to_px(x, y, plot, (m, y0)), to_px(x, y, plot, (m, y1)));
        let _ = writeln!(
            s,
            "<path class=\"data\" d=\"M{} {}L{} {}\" {}/>",
            n(a.0),
            n(a.1),
            n(b.0),
            n(b.1),
            line_attrs("#777", Some("4 4"), 1.2)
        );
    }
    for m in &data.marks {
        let (a, b) = (to_px(x, y, plot, (m.x, y0)), to_px(x, y, plot, (m.x, y1)));
        let (colour, width) = if m.strong {
            (STRONG_COLOUR, 2.0)
        } else {
            (MARK_COLOUR, 1.2)
        };
        let _ = writeln!(
            s,
            "<path class=\"data\" d=\"M{} {}L{} {}\" {}/>",
            n(a.0),
            n(a.1),
            n(b.0),
            n(b.1),
            line_attrs(colour, Some("5 4"), width)
        );
    }
    for c in &data.curves {
        let colour = style::colour(c.colour);
        let mut d = String::new();
        let mut marks = Vec::new();
        // Markers every MARKER_EVERY px of x, in a phase of their own per
        // curve (dashed curves half a period on) so they rarely coincide.
        let phase = 11.0 * (c.colour % 6) as f64 + if c.dashed { MARKER_EVERY / 2.0 } else { 0.0 };
        let mut next_mark = plot.x + 10.0 + phase;
        for run in c.runs() {
            for (k, &p) in run.iter().enumerate() {
                let q = to_px(x, y, plot, p);
                let _ = write!(d, "{}{} {}", if k == 0 { "M" } else { "L" }, n(q.0), n(q.1));
                match c.markers {
                    Markers::Points => marks.push(q),
                    Markers::Spaced if style.several && q.0 >= next_mark => {
                        marks.push(q);
                        next_mark = q.0 + MARKER_EVERY;
                    }
                    Markers::Spaced => {}
                }
            }
        }
        let _ = writeln!(
            s,
            "<path class=\"data\" d=\"{d}\" {}/>",
            line_attrs(colour, dash(c.dashed, c.colour, style.declared), 2.0)
        );
        for (mx, my) in marks {
            s.push_str(&style::marker_svg(
                style::marker(c.colour),
                mx,
                my,
                MARKER_SIZE,
                colour,
                c.dashed,
            ));
        }
        s.push('\n');
    }
}

/// The mark labels of `data`, in their rows above the plot (row 0 nearest
/// to it), and its legend.
pub(super) fn draw_labels_and_legend(
    s: &mut String,
    data: &ChartData,
    lay: &Layout,
    legend: &Legend,
    style: CurveStyle,
) {
    for (m, &(row, cx)) in data.marks.iter().zip(&lay.mark_at) {
        let baseline = lay.plot.y - 6.0 - row as f64 * MARK_ROW - TICK_PX * 0.25;
        let (colour, weight) = if m.strong {
            (STRONG_COLOUR, " font-weight=\"bold\"")
        } else {
            (MARK_COLOUR, "")
        };
        let _ = writeln!(
            s,
            "<g fill=\"{colour}\"{weight}>{}</g>",
            text::svg(&m.label, cx, baseline, TICK_PX, Anchor::Middle, false)
        );
    }
    let Some(r) = lay.legend_at else {
        return;
    };
    let row = legend.row;
    s.push_str(&legend_box(&r));
    for (i, e) in legend.entries.iter().enumerate() {
        let cy = r.y + 6.0 + row * (i as f64 + 0.5);
        let colour = e.colour.map_or("#555", style::colour);
        let dash = dash(
            e.dashed,
            e.colour.unwrap_or(0),
            style.declared || e.colour.is_none(),
        );
        let _ = write!(
            s,
            "<path d=\"M{} {}h{}\" {}/>",
            n(r.x + 8.0),
            n(cy),
            n(KEY_LEN),
            line_attrs(colour, dash, 2.0)
        );
        if e.marker
            && let Some(k) = e.colour
        {
            s.push_str(&style::marker_svg(
                style::marker(k),
                r.x + 8.0 + KEY_LEN / 2.0,
                cy,
                MARKER_SIZE,
                colour,
                e.dashed,
            ));
        }
        s.push_str(&text::svg(
            &e.label,
            r.x + 16.0 + KEY_LEN,
            cy + LEGEND_PX * 0.35,
            LEGEND_PX,
            Anchor::Start,
            false,
        ));
        s.push('\n');
    }
}

/// Draw `data` as a standalone SVG document.
pub fn render(data: &ChartData) -> String {
    let y = y_axis(data);
    let legend = Legend::of(data);
    let lay = layout(
        data,
        &y,
        &legend,
        left_margin(y.widest_label()),
        HEIGHT,
        BOTTOM,
    );
    let style = CurveStyle::of(data);
    let plot = &lay.plot;
    let mut s = svg_head(&data.title, WIDTH, HEIGHT, plot);
    // Grid (majors only) and ticks.
    x_ticks(&mut s, &lay.x, plot);
    y_ticks(&mut s, &y, plot);
    s.push_str(&frame(plot));
    x_title(&mut s, &lay.x, &data.x_label, plot, HEIGHT - 14.0);
    y_title(&mut s, &y, &data.y_label, plot);
    // Bars, reference lines and curves, clipped to the plot area.
    s.push_str("<g clip-path=\"url(#plot)\">\n");
    draw_data(&mut s, data, &lay.x, &y, plot, style);
    s.push_str("</g>\n");
    draw_labels_and_legend(&mut s, data, &lay, &legend, style);
    s.push_str("</svg>\n");
    s
}
