//! SVG charts from `# chart:` directives.
//!
//! One job per file: [`ticks`] (where ticks go), [`format`] (their labels),
//! [`text`] (sub/superscript markup and text widths), [`style`] (palette,
//! dashes, markers), [`legend`] (where the legend goes), [`render`] (the SVG
//! of a chart on two numeric axes: curves, and vertical bars — [`Column`] —
//! for histograms), [`bars`] (horizontal bars on a categorical axis, with
//! interval whiskers), [`stacked`] (a chart over a panel on its x axis).
//! This file prepares the data — grouping, units, legend names, gaps,
//! downsampling — apart from drawing, so it can be tested without SVG.
//!
//! # Gaps
//!
//! A curve is broken (drawn as separate runs, [`Curve::breaks`]) where
//! consecutive points are not connected physically:
//!
//! * where a row of the group has no value for the column (an output left
//!   empty outside the domain its statement covers, e.g. `M_approx`);
//! * at a jump: between neighbours whose |Δy| exceeds a quarter of the
//!   curve's y span and whose slope exceeds 6 × the curve's typical slope
//!   (a branch switch of an argmax, say). A smooth steep stretch keeps its
//!   many comparable slopes and is not broken. See [`jump_breaks`].

pub mod automatic;
pub mod bars;
pub mod format;
pub mod legend;
pub mod render;
pub mod stacked;
pub mod style;
pub mod text;
pub mod ticks;

use crate::batch::MatrixResults;
use crate::format::number::fmt_num;
use crate::matrix::directives::ChartSpec;
use crate::report::display::{Display, DisplayUnits};

/// Series longer than this are reduced (min/max per bucket keeps the envelope)
/// so a million-row matrix still gives a small SVG.
pub const MAX_POINTS_PER_SERIES: usize = 2000;

/// One curve, ready to draw.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Curve {
    /// Legend text ([`text`] markup).
    pub label: String,
    /// Style index: colour, marker and (unless the chart declares dashes)
    /// dash pattern of [`style`].
    pub colour: usize,
    /// A declared dashed curve (an approximation or reference).
    pub dashed: bool,
    pub points: Vec<(f64, f64)>,
    /// Indices `i` where a new run starts: no line from point i−1 to i.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub breaks: Vec<usize>,
    /// Where its markers go.
    #[serde(default, skip_serializing_if = "Markers::is_spaced")]
    pub markers: Markers,
}

/// Where a curve's markers go.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Markers {
    /// Every 70 px of x, and only when the chart has several curves: they
    /// tell dense curves apart in greyscale.
    #[default]
    Spaced,
    /// On every point: few points, each a result of its own (an estimate at
    /// a sample size), and a run of one point is still seen.
    Points,
}

impl Markers {
    fn is_spaced(&self) -> bool {
        *self == Markers::Spaced
    }
}

/// A vertical bar from y = 0 to `y` over `[x0, x1]` (a histogram bin).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Column {
    pub x0: f64,
    pub x1: f64,
    pub y: f64,
}

/// A labelled vertical reference line (a percentile): dashed, its label
/// above the plot area so it never covers data; `strong` ones (a design
/// value) are drawn thicker and in vermillion.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct XMark {
    pub x: f64,
    /// [`text`] markup.
    pub label: String,
    pub strong: bool,
}

impl Curve {
    /// The connected runs of the curve.
    pub fn runs(&self) -> Vec<&[(f64, f64)]> {
        let mut out = Vec::new();
        let mut start = 0;
        for &b in &self.breaks {
            if b > start && b <= self.points.len() {
                out.push(&self.points[start..b]);
                start = b;
            }
        }
        if start < self.points.len() {
            out.push(&self.points[start..]);
        }
        out
    }
}

/// One legend entry: its text and key (colour index, or neutral grey for an
/// entry that stands for a line style shared by all colours).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LegendEntry {
    pub label: String,
    pub colour: Option<usize>,
    pub dashed: bool,
    pub marker: bool,
}

/// A chart's prepared data; also written as `chart-K.json` beside the SVG so
/// `diff` can overlay the curves of two reports.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChartData {
    pub title: String,
    /// Axis titles ([`text`] markup), units included.
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Dashed vertical reference lines (absent from the JSON when none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub x_marks: Vec<f64>,
    pub curves: Vec<Curve>,
    /// The legend, when it is not one entry per curve.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub legend: Vec<LegendEntry>,
    /// Vertical bars, drawn under the curves.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub columns: Vec<Column>,
    /// Labelled reference lines.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub marks: Vec<XMark>,
}

/// Draw a prepared chart as an SVG document.
pub fn render(data: &ChartData) -> Result<String, String> {
    Ok(render::render(data))
}

/// A column name as markup: one underscore is a subscript (`T_peak`,
/// `M_approx`); a name with several (`log_decrement_linear`) is literal.
pub fn column_markup(name: &str) -> String {
    if name.matches('_').count() == 1 {
        name.to_string()
    } else {
        text::literal(name)
    }
}

/// An axis title from a column: its name as markup (`T_peak` → T with
/// subscript peak) and its display unit.
fn column_title(column: &str, d: &Display) -> String {
    let unit = d.unit_label();
    let name = column_markup(column);
    if unit.is_empty() {
        name
    } else {
        format!("{name} [{unit}]")
    }
}

/// An axis title from an `xlabel=`/`ylabel=` option: as written when it
/// already gives a unit in brackets, else with the column's display unit
/// appended, so a title follows `# units:` and `--units`.
fn declared_title(label: &str, d: &Display) -> String {
    let unit = d.unit_label();
    if label.contains('[') || unit.is_empty() {
        label.to_string()
    } else {
        format!("{label} [{unit}]")
    }
}

/// A `by` value as the legend prints it, and its declared name if any: a
/// `label=` keyed by the value (or, for several `by` columns, by the values
/// joined with ", "), else `by = value` (`method = eckert, gas = air`).
fn legend_name(spec: &ChartSpec, parts: &[String]) -> String {
    let key = parts.join(", ");
    let number = key.split(' ').next().unwrap_or(&key);
    match spec
        .labels
        .iter()
        .find(|(k, _)| *k == key || (parts.len() == 1 && k == number))
    {
        Some((_, name)) => name.clone(),
        None => {
            let by = spec.by_columns();
            if by.is_empty() {
                text::literal(&key)
            } else {
                by.iter()
                    .zip(parts)
                    .map(|(b, v)| format!("{b} = {}", text::literal(v)))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        }
    }
}

/// A series chart: one curve per ok case that returned the series.
fn prepare_series(
    r: &MatrixResults,
    spec: &ChartSpec,
    name: &str,
    units: &DisplayUnits,
) -> ChartData {
    let mut curves = Vec::new();
    let (mut x_label, mut y_label) = (String::new(), String::new());
    for i in 0..r.matrix.cases.len() {
        let Some(s) = r.series(i).iter().find(|s| s.name == name) else {
            continue;
        };
        if x_label.is_empty() {
            (x_label, y_label) = (s.x_label.to_string(), s.y_label.to_string());
        }
        let by = spec.by_columns();
        let parts: Vec<String> = if by.is_empty() {
            vec![r.matrix.cases.id(i).to_string()]
        } else {
            by.iter().map(|b| group_key(r, units, i, b)).collect()
        };
        let label = match spec.labels.iter().find(|(k, _)| *k == r.matrix.cases.id(i)) {
            Some((_, n)) => n.clone(),
            None if by.is_empty() => text::literal(&parts[0]),
            None => legend_name(spec, &parts),
        };
        // In x order: a solver may return points in evaluation order (a scan
        // and then its refinement).
        let mut points: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|(x, y)| {
                x.is_finite()
                    && y.is_finite()
                    && (!spec.log_x || *x > 0.0)
                    && (!spec.log_y || *y > 0.0)
            })
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let points = downsample(points, MAX_POINTS_PER_SERIES);
        curves.push(Curve {
            label,
            colour: curves.len(),
            dashed: false,
            breaks: jump_breaks(&points),
            points,
            markers: Markers::Spaced,
        });
    }
    ChartData {
        title: spec.title.clone(),
        x_label: spec.x_label.clone().unwrap_or(x_label),
        y_label: spec.y_label.clone().unwrap_or(y_label),
        log_x: spec.log_x,
        log_y: spec.log_y,
        x_range: spec.x_range,
        y_range: spec.y_range,
        x_marks: spec.x_marks.clone(),
        curves,
        legend: Vec::new(),
        columns: Vec::new(),
        marks: Vec::new(),
    }
}

/// Group, convert to display units, sort and downsample the data of one
/// chart. An error when nothing can be drawn (no ok case has both values).
pub fn prepare(
    r: &MatrixResults,
    spec: &ChartSpec,
    units: &DisplayUnits,
) -> Result<ChartData, String> {
    let units = &units.with_chart_units(&spec.units);
    let data = match &spec.series {
        Some(name) => prepare_series(r, spec, name, units),
        None => prepare_columns(r, spec, units),
    };
    if data.curves.iter().all(|c| c.points.is_empty()) {
        let what = match &spec.series {
            Some(name) => format!("series `{name}`"),
            None => format!("`{}` against `{}`", spec.y.join("`, `"), spec.x),
        };
        return Err(format!(
            "chart on line {} has nothing to draw: no ok case has {what}{}",
            spec.line,
            if spec.log_x || spec.log_y {
                " with positive values on its log axes"
            } else {
                ""
            }
        ));
    }
    Ok(data)
}

/// One curve group of a `by=` chart: the `by` values' bits (the key), their
/// legend texts, and the cases in it.
type Group = (Vec<Option<u64>>, Vec<String>, Vec<usize>);

fn prepare_columns(r: &MatrixResults, spec: &ChartSpec, units: &DisplayUnits) -> ChartData {
    let n = r.matrix.cases.len();
    let x_col = r.column(&spec.x);
    let y_cols: Vec<Option<crate::batch::ColumnRef>> = spec.y.iter().map(|y| r.column(y)).collect();
    let by = spec.by_columns();
    let by_cols: Vec<Option<crate::batch::ColumnRef>> = by
        .iter()
        .map(|b| if *b == BY_SOLVER { None } else { r.column(b) })
        .collect();
    let x_disp = units.of(&spec.x);
    let y_disp: Vec<Display> = spec.y.iter().map(|y| units.of(y)).collect();
    // Groups in order of first appearance, keyed by the `by` value's bits;
    // the label text is made once per group.
    let mut groups: Vec<Group> = Vec::new();
    let mut key = Vec::with_capacity(by.len());
    for i in 0..n {
        if !r.is_ok(i) {
            continue;
        }
        key.clear();
        key.extend(by.iter().zip(&by_cols).map(|(b, c)| {
            if *b == BY_SOLVER {
                Some(r.matrix.cases.solver(i) as u64)
            } else {
                c.as_ref().and_then(|c| r.value_at(i, c)).map(f64::to_bits)
            }
        }));
        match groups.iter_mut().find(|(k, _, _)| *k == key) {
            Some((_, _, v)) => v.push(i),
            None => {
                let parts = by.iter().map(|b| group_key(r, units, i, b)).collect();
                groups.push((key.clone(), parts, vec![i]));
            }
        }
    }
    let several_y = spec.y.len() > 1;
    // With groups and several y columns and no declared dashes, the y columns
    // after the first are told apart by dashes (colour marks the group).
    let dashed_y = |yk: usize, y: &String| {
        spec.dashed.contains(y)
            || (spec.dashed.is_empty() && several_y && spec.by.is_some() && yk > 0)
    };
    let y_name = |y: &str| match spec.labels.iter().find(|(k, _)| k == y) {
        Some((_, name)) => name.clone(),
        None => column_markup(y),
    };
    let mut curves = Vec::new();
    let mut legend = Vec::new();
    for (g, (_, key, rows)) in groups.iter().enumerate() {
        if spec.by.is_some() {
            legend.push(LegendEntry {
                label: legend_name(spec, key),
                colour: Some(g),
                dashed: false,
                marker: true,
            });
        }
        for (yk, y) in spec.y.iter().enumerate() {
            let (Some(xc), Some(yc)) = (&x_col, &y_cols[yk]) else {
                continue;
            };
            // (x, y or None) in x order; a missing y breaks the curve.
            let mut raw: Vec<(f64, Option<f64>)> = rows
                .iter()
                .filter_map(|&i| {
                    let x = x_disp.reported_to_display(r.value_at(i, xc)?);
                    let y = r.value_at(i, yc).map(|v| y_disp[yk].reported_to_display(v));
                    let ok_x = x.is_finite() && (!spec.log_x || x > 0.0);
                    ok_x.then_some((x, y.filter(|y| y.is_finite() && (!spec.log_y || *y > 0.0))))
                })
                .collect();
            raw.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut points = Vec::with_capacity(raw.len());
            let mut breaks = Vec::new();
            let mut gap = false;
            for (x, y) in raw {
                match y {
                    Some(y) => {
                        if gap && !points.is_empty() {
                            breaks.push(points.len());
                        }
                        gap = false;
                        points.push((x, y));
                    }
                    None => gap = true,
                }
            }
            if points.is_empty() {
                continue;
            }
            let (points, breaks) = if points.len() > MAX_POINTS_PER_SERIES {
                let p = downsample(points, MAX_POINTS_PER_SERIES);
                let b = jump_breaks(&p);
                (p, b)
            } else {
                let mut b = breaks;
                b.extend(jump_breaks(&points));
                b.sort_unstable();
                b.dedup();
                (points, b)
            };
            let label = match (&spec.by, several_y) {
                (Some(_), true) => format!("{}, {}", y_name(y), legend_name(spec, key)),
                (Some(_), false) => legend_name(spec, key),
                (None, _) => y_name(y),
            };
            curves.push(Curve {
                label,
                colour: if spec.by.is_some() { g } else { yk },
                dashed: dashed_y(yk, y),
                points,
                breaks,
                markers: Markers::Spaced,
            });
        }
    }
    // With groups and several y columns, the legend names the groups (by
    // colour and marker) and then each further y column by its line style.
    if spec.by.is_some() && several_y {
        for (yk, y) in spec.y.iter().enumerate() {
            legend.push(LegendEntry {
                label: y_name(y),
                colour: None,
                dashed: dashed_y(yk, y),
                marker: false,
            });
        }
    } else {
        legend.clear();
    }
    ChartData {
        title: spec.title.clone(),
        x_label: match &spec.x_label {
            Some(l) => declared_title(l, &x_disp),
            None => column_title(&spec.x, &x_disp),
        },
        y_label: match &spec.y_label {
            Some(l) => declared_title(l, &y_disp[0]),
            None => {
                if several_y && spec.by.is_some() {
                    column_title(&spec.y[0], &y_disp[0])
                } else {
                    spec.y
                        .iter()
                        .zip(&y_disp)
                        .map(|(y, d)| column_title(y, d))
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            }
        },
        log_x: spec.log_x,
        log_y: spec.log_y,
        x_range: spec.x_range,
        y_range: spec.y_range,
        x_marks: spec.x_marks.clone(),
        curves,
        legend,
        columns: Vec::new(),
        marks: Vec::new(),
    }
}

/// Jump rule (see the module doc): indices `i` where the step from point
/// i−1 to i exceeds a quarter of the curve's y span and its slope exceeds
/// 6 × the typical slope: the larger of the median |Δy/Δx| and the mean
/// slope (y span / x span). Slopes, not steps, so unevenly spaced points — a
/// scan refined near its peak — are judged alike.
pub fn jump_breaks(points: &[(f64, f64)]) -> Vec<usize> {
    if points.len() < 8 {
        return Vec::new();
    }
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    let slope = |w: &[(f64, f64)]| {
        let dx = (w[1].0 - w[0].0).abs();
        let dy = (w[1].1 - w[0].1).abs();
        if dx > 0.0 {
            dy / dx
        } else if dy > 0.0 {
            f64::INFINITY
        } else {
            0.0
        }
    };
    let mut slopes: Vec<f64> = points.windows(2).map(slope).collect();
    slopes.sort_by(f64::total_cmp);
    let median = slopes[slopes.len() / 2];
    // Refined points crowd where a curve is flat; the curve's mean slope
    // keeps the median of those from making every ordinary step a "jump".
    let x_span = points[points.len() - 1].0 - points[0].0;
    let typical = if x_span > 0.0 {
        median.max((hi - lo) / x_span)
    } else {
        median
    };
    let min_step = 0.25 * (hi - lo);
    points
        .windows(2)
        .enumerate()
        .filter(|(_, w)| {
            (w[1].1 - w[0].1).abs() > min_step && slope(w) > 6.0 * typical && min_step > 0.0
        })
        .map(|(k, _)| k + 1)
        .collect()
}

/// `by=solver`: one curve per solver of the matrix, named by the solver.
pub const BY_SOLVER: &str = "solver";

fn group_key(r: &MatrixResults, units: &DisplayUnits, i: usize, by: &str) -> String {
    // Choice inputs group by name; numbers by their shortest text.
    let cases = &r.matrix.cases;
    if by == BY_SOLVER {
        return r.matrix.solvers[cases.solver(i)].name().to_string();
    }
    if let Some(col) = r.matrix.columns.iter().find(|c| c.name == by) {
        let solver = &r.matrix.solvers[cases.solver(i)];
        if let (Some(p), crate::solver::ParamKind::Choice(names)) =
            (solver.params().iter().position(|p| p.name == by), &col.kind)
            && let Some(crate::solver::Value::Choice(k)) = cases.value(i, p)
        {
            return names.get(k).unwrap_or("").to_string();
        }
    }
    let d = units.of(by);
    let unit = d.unit_label();
    match r.value(i, by) {
        Some(v) => {
            // Display values rounded to 8 significant digits, as on pages.
            let v = d.reported_to_display(v);
            let v: f64 = format!("{v:.7e}").parse().unwrap_or(v);
            if unit.is_empty() {
                fmt_num(v)
            } else {
                format!("{} {unit}", fmt_num(v))
            }
        }
        None => "–".into(),
    }
}

/// Keep at most about `max` points: the first and last, and the minimum and
/// maximum of each bucket in x order (so peaks survive).
pub fn downsample(points: Vec<(f64, f64)>, max: usize) -> Vec<(f64, f64)> {
    if points.len() <= max || max < 4 {
        return points;
    }
    let buckets = max / 2 - 1;
    let size = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(max);
    out.push(points[0]);
    for chunk in points[1..points.len() - 1].chunks(size) {
        let (mut lo, mut hi) = (0, 0);
        for (k, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = k;
            }
            if p.1 > chunk[hi].1 {
                hi = k;
            }
        }
        let (a, b) = (lo.min(hi), lo.max(hi));
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out.push(points[points.len() - 1]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downsample_keeps_ends_and_extremes() {
        let pts: Vec<(f64, f64)> = (0..10_000)
            .map(|i| (i as f64, if i == 5_000 { 100.0 } else { (i % 7) as f64 }))
            .collect();
        let d = downsample(pts, 200);
        assert!(d.len() <= 200, "{}", d.len());
        assert_eq!(d[0], (0.0, 0.0));
        assert_eq!(d.last().unwrap().0, 9_999.0);
        assert!(d.contains(&(5_000.0, 100.0)));
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0));
    }

    struct HistorySolver;
    impl crate::solver::Solver for HistorySolver {
        fn name(&self) -> &'static str {
            "test.history"
        }
        fn title(&self) -> &'static str {
            "a solver returning a series"
        }
        fn params(&self) -> &'static [crate::solver::ParamSpec] {
            &[]
        }
        fn outputs(&self) -> &'static [crate::solver::OutputSpec] {
            &[]
        }
        fn series(&self) -> &[crate::solver::Text] {
            const SERIES: &[crate::solver::Text] = &[crate::solver::Text::Borrowed("history")];
            SERIES
        }
        fn solve(
            &self,
            _: &crate::solver::Inputs<'_>,
        ) -> Result<crate::solver::Outcome, crate::solver::CaseError> {
            unreachable!("the test builds outcomes directly")
        }
    }

    fn history_results() -> MatrixResults {
        use crate::matrix::{Case, Matrix};
        use crate::solver::{Outcome, Series};
        let case = |id: &str| Case {
            id: id.into(),
            line: 2,
            solver: 0,
            values: vec![],
            error: None,
        };
        let outcome = |k: f64| Outcome {
            values: vec![],
            series: vec![Series {
                name: "history".into(),
                x_label: "t/t_f".into(),
                y_label: "E".into(),
                points: (0..5).map(|i| (i as f64, k * i as f64)).collect(),
            }],
        };
        MatrixResults {
            matrix: Matrix {
                name: "m".into(),
                path: "m.csv".into(),
                sha256: String::new(),
                directives: Default::default(),
                warnings: vec![],
                formulas: Default::default(),
                unknown_directives: vec![],
                solvers: vec![crate::solver::SolverRef::builtin(&HistorySolver)],
                columns: vec![],
                cases: [case("low"), case("high"), case("bad")]
                    .into_iter()
                    .collect(),
                origin: Default::default(),
                sample_groups: vec![],
            },
            outputs: vec![],
            outcomes: crate::batch::OutcomeTable::from_outcomes(
                0,
                vec![Ok(outcome(1.0)), Ok(outcome(2.0)), Err("failed".into())],
            ),
            solver_logs: vec![],
        }
    }

    #[test]
    fn series_charts_have_one_curve_per_ok_case() {
        let r = history_results();
        let spec = ChartSpec {
            series: Some("history".into()),
            title: "E".into(),
            ..ChartSpec::default()
        };
        let d = prepare(&r, &spec, &DisplayUnits::resolve(&r, Default::default())).unwrap();
        assert_eq!(d.curves.len(), 2);
        assert_eq!(d.curves[0].label, "low");
        assert_eq!(d.curves[1].points[4], (4.0, 8.0));
        assert_eq!((d.x_label.as_str(), d.y_label.as_str()), ("t/t_f", "E"));
    }

    #[test]
    fn chart_units_convert_and_are_checked() {
        let body =
            "case,solver,n,t_f [ms],k,m1,m2\nc,parachute.linear,2,lin:100:400:4,1000,1,100\n";
        let r = crate::batch::testing::solve_csv("u.csv", body);
        let spec = ChartSpec {
            x: "t_f".into(),
            y: vec!["t_max".into()],
            units: vec![("t_f".into(), "ms".into()), ("t_max".into(), "ms".into())],
            ..ChartSpec::default()
        };
        let d = prepare(&r, &spec, &DisplayUnits::resolve(&r, Default::default())).unwrap();
        assert_eq!(d.x_label, "t_f [ms]");
        let xs: Vec<f64> = d.curves[0].points.iter().map(|p| p.0).collect();
        assert!(
            xs.iter()
                .zip([100.0, 200.0, 300.0, 400.0])
                .all(|(a, b)| (a - b).abs() < 1e-9),
            "{xs:?}"
        );
    }

    #[test]
    fn jumps_break_smooth_steep_curves_do_not() {
        // A peak that switches branch: a step of 10 among steps of 0.1.
        let mut pts: Vec<(f64, f64)> = (0..20).map(|i| (i as f64, 0.1 * i as f64)).collect();
        for p in pts.iter_mut().skip(10) {
            p.1 += 10.0;
        }
        assert_eq!(jump_breaks(&pts), vec![10]);
        // Steep but smooth (every step alike): no break.
        let steep: Vec<(f64, f64)> = (0..20).map(|i| (i as f64, 50.0 * i as f64)).collect();
        assert!(jump_breaks(&steep).is_empty());
        // A sparse end of a scan refined near its peak: big step, ordinary slope.
        let mut refined: Vec<(f64, f64)> = (0..20)
            .map(|i| (10.0 + 0.1 * i as f64, 1.0 + 0.05 * i as f64))
            .collect();
        refined.insert(0, (0.0, -10.0));
        assert!(
            jump_breaks(&refined).is_empty(),
            "{:?}",
            jump_breaks(&refined)
        );
        let c = Curve {
            label: String::new(),
            colour: 0,
            dashed: false,
            points: pts.clone(),
            breaks: vec![10],
            markers: Markers::Spaced,
        };
        assert_eq!(c.runs(), vec![&pts[..10], &pts[10..]]);
    }

    #[test]
    fn missing_values_break_the_curve_and_empty_charts_are_errors() {
        let body = "case,solver,n,tf_T\nc,parachute.linear,2,0.5;1;3;4;5\n";
        let r = crate::batch::testing::solve_csv("g.csv", body);
        let units = DisplayUnits::resolve(&r, Default::default());
        let spec = ChartSpec {
            x: "tf_T".into(),
            y: vec!["M_approx".into()],
            ..ChartSpec::default()
        };
        let d = prepare(&r, &spec, &units).unwrap();
        // M_approx applies only where t_f/T > 2: three points, no line to the others.
        assert_eq!(d.curves[0].points.len(), 3);
        assert_eq!(d.curves[0].points[0].0, 3.0);
        let none = ChartSpec {
            x: "tf_T".into(),
            y: vec!["F_max".into()],
            line: 4,
            ..ChartSpec::default()
        };
        let e = prepare(&r, &none, &units).unwrap_err();
        assert!(e.contains("line 4") && e.contains("nothing to draw"), "{e}");
    }

    /// `by=A,B`: one curve per combination, named by both values.
    #[test]
    fn several_by_columns_give_one_curve_per_combination() {
        let body = "case,solver,n,tf_T,at_t_tf\nc,parachute.linear,1;2,lin:0.5:5:4,1;2\n";
        let r = crate::batch::testing::solve_csv("g.csv", body);
        let units = DisplayUnits::resolve(&r, Default::default());
        let spec = ChartSpec {
            x: "tf_T".into(),
            y: vec!["M".into()],
            by: Some("n,at_t_tf".into()),
            labels: vec![("2, 2".into(), "both two".into())],
            ..ChartSpec::default()
        };
        let d = prepare(&r, &spec, &units).unwrap();
        let names: Vec<&str> = d.curves.iter().map(|c| c.label.as_str()).collect();
        assert_eq!(
            names,
            [
                "n = 1, at_t_tf = 1",
                "n = 1, at_t_tf = 2",
                "n = 2, at_t_tf = 1",
                "both two"
            ]
        );
        assert!(
            d.curves.iter().all(|c| c.points.len() == 4),
            "{:?}",
            d.curves
        );
        // One column alone still groups by that column only.
        let one = ChartSpec {
            by: Some("n".into()),
            ..spec.clone()
        };
        assert_eq!(prepare(&r, &one, &units).unwrap().curves.len(), 2);
    }

    #[test]
    fn legend_names_groups_and_line_styles() {
        let body = "case,solver,n,tf_T\nc,parachute.linear,1;2,lin:0.5:5:10\n";
        let r = crate::batch::testing::solve_csv("g.csv", body);
        let units = DisplayUnits::resolve(&r, Default::default());
        let spec = ChartSpec {
            x: "tf_T".into(),
            y: vec!["M".into(), "M_approx".into()],
            by: Some("n".into()),
            dashed: vec!["M_approx".into()],
            labels: vec![("2".into(), "n = 2 (two)".into())],
            ..ChartSpec::default()
        };
        let d = prepare(&r, &spec, &units).unwrap();
        let names: Vec<&str> = d.legend.iter().map(|e| e.label.as_str()).collect();
        assert_eq!(names, ["n = 1", "n = 2 (two)", "M", "M_approx"]);
        assert!(d.legend[3].dashed && d.legend[3].colour.is_none());
        assert!(!d.legend[2].dashed);
        let svg = render(&d).unwrap();
        // The legend key of the dashed entry is dashed.
        assert!(
            svg.matches("stroke-dasharray=\"6 4\"").count() >= 2,
            "{svg}"
        );
    }

    #[test]
    fn render_escapes_text_and_is_deterministic() {
        let data = ChartData {
            title: "<script>alert(1)</script> & more".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            log_x: true,
            log_y: false,
            x_range: None,
            y_range: Some((0.0, 3.0)),
            x_marks: vec![1.0],
            curves: vec![Curve {
                label: "a<b".into(),
                colour: 0,
                dashed: true,
                points: vec![(0.1, 1.0), (1.0, 2.0), (10.0, 1.5)],
                breaks: vec![],
                markers: Markers::Spaced,
            }],
            legend: vec![],
            columns: vec![],
            marks: vec![],
        };
        let a = render(&data).unwrap();
        assert!(!a.contains("<script>"), "{a}");
        assert!(a.contains("&lt;script&gt;"));
        assert_eq!(a, render(&data).unwrap());
    }

    #[test]
    fn no_text_under_12_px() {
        let data = ChartData {
            title: "t".into(),
            x_label: "Re_x".into(),
            y_label: "q_w [W/m^{2}]".into(),
            log_x: true,
            log_y: false,
            x_range: None,
            y_range: None,
            x_marks: vec![],
            curves: (0..3)
                .map(|k| Curve {
                    label: format!("T_{k}"),
                    colour: k,
                    dashed: false,
                    points: vec![(1e5, 1e-4 * k as f64), (1e9, 2e-3)],
                    breaks: vec![],
                    markers: Markers::Spaced,
                })
                .collect(),
            legend: vec![],
            columns: vec![],
            marks: vec![],
        };
        let svg = render(&data).unwrap();
        let sizes: Vec<f64> = svg
            .split("font-size=\"")
            .skip(1)
            .map(|r| r[..r.find('"').unwrap()].parse().unwrap())
            .collect();
        assert!(sizes.len() > 10, "{svg}");
        assert!(sizes.iter().all(|&px| px >= 12.0), "{sizes:?}");
        // Superscripts are drawn (10⁵ on the log axis); the factor is in the unit.
        assert!(svg.contains("baseline") || svg.contains("dy=\"-"), "{svg}");
        assert!(svg.contains("> [10</tspan>"), "{svg}");
    }
}
