//! SVG charts from `# chart:` directives, drawn with plotters' SVG backend
//! (no font files needed: text is emitted as SVG `<text>`).
//!
//! Data preparation (grouping, sorting, downsampling) is kept apart from
//! drawing so it can be tested without parsing SVG.

use crate::batch::MatrixResults;
use crate::matrix::directives::ChartSpec;
use crate::matrix::fmt_num;
use crate::units::Conversion;
use plotters::coord::Shift;
use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::prelude::*;

/// Series longer than this are reduced (min/max per bucket keeps the envelope)
/// so a million-row matrix still gives a small SVG.
pub const MAX_POINTS_PER_SERIES: usize = 2000;

/// Colour-blind-safe palette (Okabe & Ito, 2008).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
    RGBColor(240, 228, 66),
];

/// One curve, ready to draw.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Curve {
    pub label: String,
    pub colour: usize,
    pub dashed: bool,
    pub points: Vec<(f64, f64)>,
}

/// A chart's prepared data; also written as `chart-K.json` beside the SVG so
/// `diff` can overlay the curves of two reports.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChartData {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub log_x: bool,
    pub log_y: bool,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Dashed vertical reference lines (absent from the JSON when none, so
    /// charts without marks are unchanged).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub x_marks: Vec<f64>,
    pub curves: Vec<Curve>,
}

/// A column's reporting unit, its conversion to SI and its dimension.
fn column_unit(r: &MatrixResults, column: &str) -> Option<(&'static str, Conversion, [i8; 5])> {
    if let Some(c) = r.matrix.columns.iter().find(|c| c.name == column) {
        let exps = match c.kind {
            crate::solver::ParamKind::Number(d) => d.exps,
            _ => [0; 5],
        };
        return Some((c.unit, c.conversion, exps));
    }
    let o = r.outputs.iter().find(|o| o.name == column)?;
    let exps = crate::units::parse(o.unit)
        .map(|(e, _)| e)
        .unwrap_or([0; 5]);
    Some((o.unit, o.conversion, exps))
}

/// How a column's values are charted: in its reporting unit, or in the unit a
/// `unit=COL:UNIT` option asks for.
struct Scale {
    from: Conversion,
    to: Conversion,
    unit: String,
}

impl Scale {
    fn of(r: &MatrixResults, spec: &ChartSpec, column: &str) -> Scale {
        let (unit, from, _) = column_unit(r, column).unwrap_or(("", Conversion::IDENTITY, [0; 5]));
        match spec.units.iter().find(|(c, _)| c == column) {
            Some((_, u)) => match crate::units::parse(u) {
                Ok((_, to)) => Scale {
                    from,
                    to,
                    unit: u.clone(),
                },
                Err(_) => Scale {
                    from,
                    to: from,
                    unit: unit.to_string(),
                },
            },
            None => Scale {
                from,
                to: from,
                unit: unit.to_string(),
            },
        }
    }

    /// A value in the column's reporting unit, in the chart's unit.
    fn apply(&self, v: f64) -> f64 {
        self.to.from_si(self.from.to_si(v))
    }

    fn label(&self, column: &str) -> String {
        if self.unit.is_empty() || self.unit == "-" {
            column.to_string()
        } else {
            format!("{column} [{}]", self.unit)
        }
    }
}

/// Check that a chart names existing columns.
pub fn validate(r: &MatrixResults, spec: &ChartSpec) -> Result<(), String> {
    if let Some(name) = &spec.series {
        let known = r
            .matrix
            .solvers
            .iter()
            .any(|s| s.series().contains(&name.as_str()));
        if !known {
            let all: Vec<&str> = r
                .matrix
                .solvers
                .iter()
                .flat_map(|s| s.series().iter().copied())
                .collect();
            return Err(format!(
                "chart on line {} names series `{name}`, which no solver of this matrix returns (series: {})",
                spec.line,
                if all.is_empty() {
                    "none".to_string()
                } else {
                    all.join(", ")
                }
            ));
        }
    }
    let all = (!spec.x.is_empty())
        .then_some(&spec.x)
        .into_iter()
        .chain(&spec.y)
        .chain(spec.by.iter())
        .chain(&spec.dashed);
    for (col, unit) in &spec.units {
        let Some((_, _, exps)) = column_unit(r, col) else {
            return Err(format!(
                "chart on line {} gives a unit for column `{col}`, which this matrix does not have",
                spec.line
            ));
        };
        match crate::units::parse(unit) {
            Ok((e, _)) if e == exps => {}
            Ok(_) => {
                return Err(format!(
                    "chart on line {}: `{unit}` is not a unit of the same kind as column `{col}`",
                    spec.line
                ));
            }
            Err(e) => return Err(format!("chart on line {}: {e}", spec.line)),
        }
    }
    for c in all {
        if !r.has_column(c) {
            return Err(format!(
                "chart on line {} names column `{c}`, which this matrix does not have",
                spec.line
            ));
        }
    }
    Ok(())
}

/// A series chart: one curve per ok case that returned the series.
fn prepare_series(r: &MatrixResults, spec: &ChartSpec, name: &str) -> ChartData {
    let mut curves = Vec::new();
    let (mut x_label, mut y_label) = (String::new(), String::new());
    for (i, outcome) in r.outcomes.iter().enumerate() {
        let Ok(o) = outcome else { continue };
        let Some(s) = o.series.iter().find(|s| s.name == name) else {
            continue;
        };
        if x_label.is_empty() {
            (x_label, y_label) = (s.x_label.to_string(), s.y_label.to_string());
        }
        let label = match &spec.by {
            Some(by) => format!("{by} = {}", group_key(r, spec, i, by)),
            None => r.matrix.cases[i].id.clone(),
        };
        let points: Vec<(f64, f64)> = s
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
        curves.push(Curve {
            label,
            colour: curves.len() % PALETTE.len(),
            dashed: false,
            points: downsample(points, MAX_POINTS_PER_SERIES),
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
    }
}

/// Group, sort and downsample the data of one chart.
pub fn prepare(r: &MatrixResults, spec: &ChartSpec) -> ChartData {
    if let Some(name) = &spec.series {
        return prepare_series(r, spec, name);
    }
    let n = r.matrix.cases.len();
    let x_col = r.column(&spec.x);
    let y_cols: Vec<Option<crate::batch::ColumnRef>> = spec.y.iter().map(|y| r.column(y)).collect();
    let by_col = spec.by.as_deref().and_then(|b| r.column(b));
    let x_scale = Scale::of(r, spec, &spec.x);
    let y_scales: Vec<Scale> = spec.y.iter().map(|y| Scale::of(r, spec, y)).collect();
    // Groups in order of first appearance, keyed by the `by` value's bits;
    // the label text is made once per group.
    let mut groups: Vec<(Option<u64>, String, Vec<usize>)> = Vec::new();
    for i in 0..n {
        if r.outcomes[i].is_err() {
            continue;
        }
        let key = by_col
            .as_ref()
            .and_then(|c| r.value_at(i, c))
            .map(f64::to_bits);
        match groups.iter_mut().find(|(k, _, _)| *k == key) {
            Some((_, _, v)) => v.push(i),
            None => {
                let label = match &spec.by {
                    Some(by) => group_key(r, spec, i, by),
                    None => String::new(),
                };
                groups.push((key, label, vec![i]));
            }
        }
    }
    let mut curves = Vec::new();
    for (g, (_, key, rows)) in groups.iter().enumerate() {
        for (yk, y) in spec.y.iter().enumerate() {
            let (Some(xc), Some(yc)) = (&x_col, &y_cols[yk]) else {
                continue;
            };
            let mut points: Vec<(f64, f64)> = rows
                .iter()
                .filter_map(|&i| {
                    Some((
                        x_scale.apply(r.value_at(i, xc)?),
                        y_scales[yk].apply(r.value_at(i, yc)?),
                    ))
                })
                .filter(|(x, y)| {
                    x.is_finite()
                        && y.is_finite()
                        && (!spec.log_x || *x > 0.0)
                        && (!spec.log_y || *y > 0.0)
                })
                .collect();
            if points.is_empty() {
                continue;
            }
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            let label = match &spec.by {
                Some(by) => format!("{y}, {by} = {key}"),
                None => y.clone(),
            };
            let colour = if spec.by.is_some() { g } else { yk };
            curves.push(Curve {
                label,
                colour: colour % PALETTE.len(),
                dashed: spec.dashed.contains(y),
                points: downsample(points, MAX_POINTS_PER_SERIES),
            });
        }
    }
    ChartData {
        title: spec.title.clone(),
        x_label: spec
            .x_label
            .clone()
            .unwrap_or_else(|| x_scale.label(&spec.x)),
        y_label: spec.y_label.clone().unwrap_or_else(|| {
            spec.y
                .iter()
                .zip(&y_scales)
                .map(|(y, s)| s.label(y))
                .collect::<Vec<_>>()
                .join(", ")
        }),
        log_x: spec.log_x,
        log_y: spec.log_y,
        x_range: spec.x_range,
        y_range: spec.y_range,
        x_marks: spec.x_marks.clone(),
        curves,
    }
}

fn group_key(r: &MatrixResults, spec: &ChartSpec, i: usize, by: &str) -> String {
    // Choice inputs group by name; numbers by their shortest text.
    let case = &r.matrix.cases[i];
    if let Some(col) = r.matrix.columns.iter().find(|c| c.name == by) {
        let solver = r.matrix.solvers[case.solver];
        if let (Some(p), crate::solver::ParamKind::Choice(names)) =
            (solver.params().iter().position(|p| p.name == by), col.kind)
            && let Some(crate::solver::Value::Choice(k)) = case.values[p]
        {
            return names.get(k).copied().unwrap_or("").to_string();
        }
    }
    let scale = Scale::of(r, spec, by);
    match r.value(i, by) {
        Some(v) if scale.unit.is_empty() || scale.unit == "-" => fmt_num(scale.apply(v)),
        Some(v) => format!("{} {}", fmt_num(scale.apply(v)), scale.unit),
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

fn bounds(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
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

/// Text for SVG: plotters' SVG backend escapes `<`, `>`, `&` and quotes itself
/// (checked by a test here); control characters, not allowed in XML, are
/// replaced here.
fn svg_text(s: &str) -> String {
    crate::report::escape::terminal(s)
}

/// Draw a prepared chart as an SVG document.
pub fn render(data: &ChartData) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (820, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let (x0, x1) = data.x_range.unwrap_or_else(|| {
            bounds(
                data.curves
                    .iter()
                    .flat_map(|c| c.points.iter().map(|p| p.0)),
                data.log_x,
            )
        });
        let (y0, y1) = data.y_range.unwrap_or_else(|| {
            bounds(
                data.curves
                    .iter()
                    .flat_map(|c| c.points.iter().map(|p| p.1)),
                data.log_y,
            )
        });
        let res = match (data.log_x, data.log_y) {
            (false, false) => draw(&root, data, x0..x1, y0..y1, (y0, y1)),
            (true, false) => draw(&root, data, (x0..x1).log_scale(), y0..y1, (y0, y1)),
            (false, true) => draw(&root, data, x0..x1, (y0..y1).log_scale(), (y0, y1)),
            (true, true) => draw(
                &root,
                data,
                (x0..x1).log_scale(),
                (y0..y1).log_scale(),
                (y0, y1),
            ),
        };
        res.map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

type DrawResult = Result<(), DrawingAreaErrorKind<std::io::Error>>;

fn draw<X, Y>(
    root: &DrawingArea<SVGBackend<'_>, Shift>,
    data: &ChartData,
    x: X,
    y: Y,
    (y0, y1): (f64, f64),
) -> DrawResult
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    let mut chart = ChartBuilder::on(root)
        .caption(svg_text(&data.title), ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(svg_text(&data.x_label))
        .y_desc(svg_text(&data.y_label))
        .x_label_formatter(&|v| fmt_tick(*v))
        .y_label_formatter(&|v| fmt_tick(*v))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    let mark_style = ShapeStyle::from(&RGBColor(110, 110, 110)).stroke_width(1);
    for &m in &data.x_marks {
        chart.draw_series(DashedLineSeries::new([(m, y0), (m, y1)], 4, 4, mark_style))?;
    }
    for c in &data.curves {
        let colour = PALETTE[c.colour];
        let style = ShapeStyle::from(&colour).stroke_width(2);
        let legend = move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 22, y)], style);
        for (k, run) in visible_runs(&c.points, data.x_range, data.y_range)
            .into_iter()
            .enumerate()
        {
            let series = if c.dashed {
                chart.draw_series(DashedLineSeries::new(run.iter().copied(), 6, 4, style))?
            } else {
                chart.draw_series(LineSeries::new(run.iter().copied(), style))?
            };
            if k == 0 {
                series.label(svg_text(&c.label)).legend(legend);
            }
        }
    }
    if data.curves.len() > 1 || data.curves.iter().any(|c| !c.label.is_empty()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .draw()?;
    }
    Ok(())
}

/// The runs of consecutive points inside fixed axis ranges: a curve that
/// leaves the plot is broken there instead of being drawn along the border.
fn visible_runs(
    points: &[(f64, f64)],
    x: Option<(f64, f64)>,
    y: Option<(f64, f64)>,
) -> Vec<&[(f64, f64)]> {
    let inside = |p: &(f64, f64)| {
        x.is_none_or(|(a, b)| p.0 >= a && p.0 <= b) && y.is_none_or(|(a, b)| p.1 >= a && p.1 <= b)
    };
    points
        .split(|p| !inside(p))
        .filter(|run| !run.is_empty())
        .collect()
}

/// Tick labels: short and deterministic.
fn fmt_tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let s = format!("{v:.4}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{v:.1e}")
    }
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
        fn series(&self) -> &'static [&'static str] {
            &["history"]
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
                name: "history",
                x_label: "t/t_f",
                y_label: "E",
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
                solvers: vec![&HistorySolver],
                columns: vec![],
                cases: vec![case("low"), case("high"), case("bad")],
                sample_groups: vec![],
            },
            outputs: vec![],
            outcomes: vec![Ok(outcome(1.0)), Ok(outcome(2.0)), Err("failed".into())],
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
        assert!(validate(&r, &spec).is_ok());
        let d = prepare(&r, &spec);
        assert_eq!(d.curves.len(), 2);
        assert_eq!(d.curves[0].label, "low");
        assert_eq!(d.curves[1].points[4], (4.0, 8.0));
        assert_eq!((d.x_label.as_str(), d.y_label.as_str()), ("t/t_f", "E"));
        let unknown = ChartSpec {
            series: Some("nope".into()),
            ..spec
        };
        assert!(
            validate(&r, &unknown)
                .unwrap_err()
                .contains("series: history")
        );
    }

    #[test]
    fn chart_units_convert_and_are_checked() {
        let body =
            "case,solver,n,t_f [ms],k,m1,m2\nc,parachute.linear,2,lin:100:400:4,1000,1,100\n";
        let m = crate::matrix::parse(
            std::path::Path::new("u.csv"),
            body.as_bytes(),
            &Default::default(),
        )
        .unwrap();
        let r = crate::batch::solve(m, &|_| {});
        let spec = ChartSpec {
            x: "t_f".into(),
            y: vec!["t_max".into()],
            units: vec![("t_f".into(), "ms".into()), ("t_max".into(), "ms".into())],
            ..ChartSpec::default()
        };
        assert!(validate(&r, &spec).is_ok());
        let d = prepare(&r, &spec);
        assert_eq!(d.x_label, "t_f [ms]");
        let xs: Vec<f64> = d.curves[0].points.iter().map(|p| p.0).collect();
        assert!(
            xs.iter()
                .zip([100.0, 200.0, 300.0, 400.0])
                .all(|(a, b)| (a - b).abs() < 1e-9),
            "{xs:?}"
        );
        let bad = ChartSpec {
            units: vec![("t_f".into(), "ft".into())],
            ..spec
        };
        assert!(
            validate(&r, &bad)
                .unwrap_err()
                .contains("not a unit of the same kind")
        );
    }

    #[test]
    fn curves_leaving_a_fixed_range_are_broken() {
        let pts = [(0.0, 1.0), (1.0, 5.0), (2.0, 1.5), (3.0, 1.2)];
        let runs = visible_runs(&pts, None, Some((0.0, 2.0)));
        assert_eq!(runs, vec![&pts[0..1], &pts[2..4]]);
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
            }],
        };
        let a = render(&data).unwrap();
        assert!(!a.contains("<script>"), "{a}");
        assert!(a.contains("&lt;script&gt;"));
        assert_eq!(a, render(&data).unwrap());
    }
}
