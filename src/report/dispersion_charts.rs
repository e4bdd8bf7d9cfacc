//! The dispersion section of a sampled matrix's page: per sampled row and
//! charted output a histogram and an empirical CDF with the percentiles
//! marked, and a tornado chart of the rank sensitivities; plus the template
//! context of `includes/dispersion.html` (statistics table, design values).
//!
//! Charted outputs: those named by `# design:` directives, or every output
//! when there are none. The ECDF is drawn by the common chart renderer
//! ([`super::charts::render`]); bars (histogram, tornado) are drawn here with
//! plotters directly.

use super::charts::{self, ChartData, Curve};
use super::dispersion::{CI_PERCENTILES, GroupStats, OutputStats, PERCENTILES};
use super::display::DisplayUnits;
use super::{ReportError, stats, write_file};
use crate::batch::MatrixResults;
use crate::format::number::fmt_sig;
use crate::matrix::distribution::Sampling;
use minijinja::{Value, context};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

const WIDTH: u32 = 820;
const HEIGHT: u32 = 440;
const BAR: RGBColor = RGBColor(0, 114, 178);
const BAR_2: RGBColor = RGBColor(213, 94, 0);
const MARK: RGBColor = RGBColor(90, 90, 90);
const DESIGN: RGBColor = RGBColor(213, 94, 0);

/// How an output's values are shown on the page: the display unit's label
/// (`# units:`, `--units`; see [`DisplayUnits`]), the conversion of a value
/// from the reporting unit (the statistics are computed in results.csv's
/// unit), and the scale alone, for an SD (an interval: °F has an offset that
/// an SD must not get).
fn shown(units: &DisplayUnits, o: &OutputStats) -> (String, impl Fn(f64) -> f64, f64) {
    let d = units.of(&o.output);
    let label = if d.unit().is_empty() {
        o.unit.to_string()
    } else {
        d.unit_label()
    };
    let scale = d.reported_to_display(1.0) - d.reported_to_display(0.0);
    (label, move |v| d.reported_to_display(v), scale)
}

fn axis_label(name: &str, unit: &str) -> String {
    if unit.is_empty() || unit == "-" {
        name.to_string()
    } else {
        format!("{name} [{unit}]")
    }
}

/// A percentile marked on a histogram or ECDF.
struct Mark {
    label: String,
    x: f64,
    design: bool,
}

/// Bins by the Freedman–Diaconis rule (width 2·IQR·n^(−1/3); Freedman &
/// Diaconis, Z. Wahrscheinlichkeitstheorie 57, 1981), kept within 10..=60.
fn bins(sorted: &[f64]) -> (f64, f64, Vec<usize>) {
    let (lo, hi) = (sorted[0], sorted[sorted.len() - 1]);
    if hi <= lo {
        let w = lo.abs().max(1.0) * 1e-3;
        return (lo - w, lo + w, vec![sorted.len()]);
    }
    let iqr = stats::percentile(sorted, 0.75) - stats::percentile(sorted, 0.25);
    let fd = 2.0 * iqr * (sorted.len() as f64).powf(-1.0 / 3.0);
    let k = if fd > 0.0 {
        ((hi - lo) / fd).ceil() as usize
    } else {
        10
    }
    .clamp(10, 60);
    let w = (hi - lo) / k as f64;
    let mut counts = vec![0usize; k];
    for &v in sorted {
        counts[(((v - lo) / w) as usize).min(k - 1)] += 1;
    }
    (lo, hi, counts)
}

fn svg_err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// A histogram (bar heights: fraction of samples per bin) with marks.
fn histogram(title: &str, x_label: &str, xs: &[f64], marks: &[Mark]) -> Result<String, String> {
    let (lo, hi, counts) = bins(xs);
    let n = xs.len() as f64;
    let w = (hi - lo) / counts.len() as f64;
    let top = counts.iter().copied().max().unwrap_or(1) as f64 / n * 1.12;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, HEIGHT)).into_drawing_area();
        root.fill(&WHITE).map_err(svg_err)?;
        let pad = 0.03 * (hi - lo);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(lo - pad..hi + pad, 0.0..top)
            .map_err(svg_err)?;
        chart
            .configure_mesh()
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .x_desc(x_label)
            .y_desc("fraction of samples")
            .x_label_formatter(&|v| fmt_sig(*v))
            .y_label_formatter(&|v| fmt_sig(*v))
            .disable_x_mesh()
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(svg_err)?;
        chart
            .draw_series(counts.iter().enumerate().map(|(i, &c)| {
                let x0 = lo + i as f64 * w;
                Rectangle::new([(x0, 0.0), (x0 + w, c as f64 / n)], BAR.mix(0.75).filled())
            }))
            .map_err(svg_err)?;
        draw_marks(&mut chart, marks, top)?;
        root.present().map_err(svg_err)?;
    }
    Ok(svg)
}

fn draw_marks<DB: DrawingBackend>(
    chart: &mut ChartContext<
        '_,
        DB,
        Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
    >,
    marks: &[Mark],
    top: f64,
) -> Result<(), String> {
    for (k, m) in marks.iter().enumerate() {
        let colour = if m.design { DESIGN } else { MARK };
        let style = ShapeStyle::from(&colour).stroke_width(if m.design { 2 } else { 1 });
        chart
            .draw_series(DashedLineSeries::new(
                [(m.x, 0.0), (m.x, top * 0.93)],
                5,
                4,
                style,
            ))
            .map_err(|e| e.to_string())?;
        // Labels stagger in height so neighbouring marks stay readable.
        let y = top * (0.985 - 0.05 * (k % 3) as f64);
        chart
            .draw_series(std::iter::once(Text::new(
                m.label.clone(),
                (m.x, y),
                ("sans-serif", 16).into_font().color(&colour),
            )))
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The empirical CDF as a step curve, through the common renderer.
fn ecdf(title: &str, x_label: &str, xs: &[f64], marks: &[Mark]) -> Result<String, String> {
    let n = xs.len() as f64;
    let mut points = Vec::with_capacity(2 * xs.len());
    for (i, &x) in xs.iter().enumerate() {
        points.push((x, i as f64 / n));
        points.push((x, (i + 1) as f64 / n));
    }
    let data = ChartData {
        title: title.to_string(),
        x_label: x_label.to_string(),
        y_label: "fraction of samples ≤ x".into(),
        log_x: false,
        log_y: false,
        x_range: None,
        y_range: Some((0.0, 1.0)),
        x_marks: marks.iter().map(|m| m.x).collect(),
        curves: vec![Curve {
            label: String::new(),
            colour: 0,
            dashed: false,
            points: charts::downsample(points, charts::MAX_POINTS_PER_SERIES),
            breaks: vec![],
        }],
        legend: vec![],
    };
    charts::render(&data)
}

/// Horizontal bars of Spearman and PRCC per input, largest |PRCC| on top.
fn tornado(title: &str, bars: &[(&str, Option<f64>, Option<f64>)]) -> Result<String, String> {
    let mut order: Vec<usize> = (0..bars.len()).collect();
    let key = |i: usize| bars[i].2.or(bars[i].1).map_or(0.0, f64::abs);
    order.sort_by(|&a, &b| key(a).total_cmp(&key(b)));
    let k = bars.len();
    let height = 130 + 46 * k as u32;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (WIDTH, height)).into_drawing_area();
        root.fill(&WHITE).map_err(svg_err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(110)
            .build_cartesian_2d(-1.0..1.0, 0.0..k.max(1) as f64)
            .map_err(svg_err)?;
        chart
            .configure_mesh()
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .x_desc("rank correlation with the output")
            .x_label_formatter(&|v| fmt_sig(*v))
            .y_labels(0)
            .disable_y_mesh()
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(svg_err)?;
        let label_font = TextStyle::from(("sans-serif", 16).into_font())
            .pos(Pos::new(HPos::Right, VPos::Center));
        // Slot 0 at the bottom: the largest |PRCC| is drawn last, on top.
        for (slot, &i) in order.iter().enumerate() {
            let y = slot as f64;
            let (name, sp, pr) = bars[i];
            if let Some(v) = pr {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(0.0, y + 0.52), (v, y + 0.86)],
                        BAR.filled(),
                    )))
                    .map_err(svg_err)?;
            }
            if let Some(v) = sp {
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(0.0, y + 0.14), (v, y + 0.48)],
                        BAR_2.mix(0.8).filled(),
                    )))
                    .map_err(svg_err)?;
            }
            chart
                .draw_series(std::iter::once(
                    EmptyElement::at((-1.0, y + 0.5))
                        + Text::new(name.to_string(), (-8, 0), label_font.clone()),
                ))
                .map_err(svg_err)?;
        }
        // Legend (drawn by hand: the bars are not line series).
        let (px, py) = (WIDTH as i32 - 150, 6);
        let font = ("sans-serif", 16).into_font();
        for (j, (label, colour)) in [("PRCC", BAR), ("Spearman", BAR_2)].iter().enumerate() {
            let y = py + 16 * j as i32;
            root.draw(&Rectangle::new(
                [(px, y), (px + 18, y + 12)],
                colour.filled(),
            ))
            .map_err(svg_err)?;
            root.draw(&Text::new(*label, (px + 24, y), font.clone()))
                .map_err(svg_err)?;
        }
        root.present().map_err(svg_err)?;
    }
    Ok(svg)
}

/// The percentiles marked on an output's charts: p05, p50, p95, p99.865 and
/// each design percentile of this output.
fn marks(r: &MatrixResults, o: &OutputStats, conv: &impl Fn(f64) -> f64) -> Vec<Mark> {
    let designs: Vec<_> = r
        .matrix
        .directives
        .design
        .iter()
        .filter(|d| d.output == o.output)
        .collect();
    let mut m: Vec<Mark> = PERCENTILES
        .iter()
        .zip(o.percentiles)
        .filter(|((c, _), _)| matches!(*c, "p05" | "p50" | "p95" | "p99865"))
        .filter(|((c, _), _)| !designs.iter().any(|d| d.label == *c))
        .map(|((c, _), v)| Mark {
            label: c.to_string(),
            x: conv(v),
            design: false,
        })
        .collect();
    for d in designs {
        m.push(Mark {
            label: format!("design {}", d.label),
            x: conv(stats::percentile(&o.sorted, d.probability)),
            design: true,
        });
    }
    m
}

fn opt(v: Option<f64>, conv: &impl Fn(f64) -> f64) -> String {
    v.map(|v| fmt_sig(conv(v))).unwrap_or_else(|| "–".into())
}

/// Write the section's charts into `sub` and return the template context
/// (`None` for a matrix without samples).
pub fn write_section(
    r: &MatrixResults,
    groups: &[GroupStats],
    units: &DisplayUnits,
    sub: &Path,
) -> Result<Option<Value>, ReportError> {
    if groups.is_empty() {
        return Ok(None);
    }
    let d = &r.matrix.directives;
    let charted = |name: &str| d.design.is_empty() || d.design.iter().any(|s| s.output == name);
    let mut table = Vec::new();
    let mut design = Vec::new();
    let mut chart_groups = Vec::new();
    let mut errors = Vec::new();
    for (g, group) in groups.iter().enumerate() {
        let mut figures = Vec::new();
        for o in &group.outputs {
            let (unit, conv, sd_scale) = shown(units, o);
            if !charted(&o.output) {
                // Listed in stats.csv only.
            } else if o.n > 0 {
                table.push(context! {
                    row => group.row.clone(), output => &*o.output, unit => unit.clone(),
                    n => o.n, n_failed => o.n_failed,
                    mean => fmt_sig(conv(o.mean)), sd => fmt_sig(o.sd * sd_scale),
                    min => fmt_sig(conv(o.min)), max => fmt_sig(conv(o.max)),
                    percentiles => o.percentiles.iter().map(|&v| fmt_sig(conv(v))).collect::<Vec<_>>(),
                    ci => o.ci.iter().map(|&(lo, hi)| format!("{}\u{a0}…\u{a0}{}", opt(lo, &conv), opt(hi, &conv))).collect::<Vec<_>>(),
                });
            } else {
                table.push(context! {
                    row => group.row.clone(), output => &*o.output, unit => unit.clone(),
                    n => 0, n_failed => o.n_failed, empty => true,
                });
            }
            for spec in d.design.iter().filter(|s| s.output == o.output) {
                let (lo, hi) = stats::quantile_ci(&o.sorted, spec.probability);
                let value = (o.n > 0).then(|| stats::percentile(&o.sorted, spec.probability));
                let driver = group
                    .sensitivity
                    .iter()
                    .filter(|s| s.output == o.output)
                    .filter_map(|s| s.prcc.or(s.spearman).map(|v| (s, v)))
                    .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
                design.push(context! {
                    row => group.row.clone(), output => &*o.output, label => spec.label.clone(),
                    percent => fmt_sig(spec.probability * 100.0), unit => unit.clone(),
                    value => opt(value, &conv), lo => opt(lo, &conv), hi => opt(hi, &conv),
                    driver => driver.map(|(s, _)| &*s.input),
                    driver_prcc => driver.map(|(_, v)| fmt_sig(v)),
                });
            }
            if o.n == 0 || !charted(&o.output) {
                continue;
            }
            let xs: Vec<f64> = o.sorted.iter().map(|&v| conv(v)).collect();
            let label = axis_label(&o.output, &unit);
            let m = marks(r, o, &conv);
            let stem = format!("dispersion-{}-{}", g + 1, o.output);
            let row = super::escape::replace_controls(&group.row);
            let title = |what: &str| format!("{row} — {what} of {} ({} samples)", o.output, o.n);
            let bars: Vec<(&str, Option<f64>, Option<f64>)> = group
                .sensitivity
                .iter()
                .filter(|s| s.output == o.output)
                .map(|s| (&*s.input, s.spearman, s.prcc))
                .collect();
            let rendered = [
                ("hist", histogram(&title("histogram"), &label, &xs, &m)),
                ("ecdf", ecdf(&title("empirical CDF"), &label, &xs, &m)),
                (
                    "tornado",
                    tornado(&format!("{row} — sensitivity of {}", o.output), &bars),
                ),
            ];
            let mut files = Vec::new();
            for (kind, svg) in rendered {
                match svg {
                    Ok(svg) => {
                        let file = format!("{stem}-{kind}.svg");
                        write_file(&sub.join(&file), svg.as_bytes())?;
                        files.push(file);
                    }
                    Err(e) => errors.push(format!("{stem}-{kind}: {e}")),
                }
            }
            let marked: Vec<String> = m
                .iter()
                .map(|k| format!("{} = {}", k.label, fmt_sig(k.x)))
                .collect();
            // Why a PRCC is empty or exactly ±1, beside the tornado chart.
            let prcc_notes: Vec<String> = group
                .sensitivity
                .iter()
                .filter(|s| s.output == o.output && !s.prcc_note.is_empty())
                .map(|s| format!("{}: {}", s.input, s.prcc_note))
                .collect();
            figures.push(context! {
                output => &*o.output, files => files, marks => marked.join(", "),
                prcc_notes => prcc_notes.join("; "),
            });
        }
        chart_groups.push(context! { row => group.row.clone(), figures => figures });
    }
    Ok(Some(context! {
        samples => d.samples,
        seed => d.seed.unwrap_or(crate::matrix::distribution::DEFAULT_SEED),
        sampling => match d.sampling { Sampling::Random => "random", Sampling::Lhs => "Latin hypercube" },
        confidence => fmt_sig(stats::CONFIDENCE * 100.0),
        percentiles => PERCENTILES.iter().map(|(c, _)| *c).collect::<Vec<_>>(),
        ci_percentiles => CI_PERCENTILES.iter().map(|(c, _)| *c).collect::<Vec<_>>(),
        table => table,
        design => design,
        groups => chart_groups,
        errors => errors,
        all_outputs => d.design.is_empty(),
        tables => super::dispersion_tables::context(r, groups, units),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::UnitSystem;

    /// T_peak [K] shown in °F (`# units: T_peak:degF`): the mean converts
    /// with the offset, the SD with the scale 1.8 alone.
    #[test]
    fn an_affine_display_unit_keeps_the_sd_an_interval() {
        let r = crate::batch::testing::solve_csv(
            "d.csv",
            "# samples: 12\n# units: T_peak:degF\ncase,solver,method,alpha [deg],emissivity\ng,heating.glide,eckert,30,uniform:0.8:0.9\n",
        );
        let groups = super::super::dispersion::analyse(&r);
        let k = groups[0]
            .outputs
            .iter()
            .find(|o| o.output == "T_peak")
            .unwrap();
        assert!(k.n == 12 && k.sd > 1.0, "{k:?}");
        let units = DisplayUnits::resolve(&r, UnitSystem::Si);
        let (label, conv, sd_scale) = shown(&units, k);
        assert_eq!(label, "°F");
        assert!((conv(k.mean) - ((k.mean - 273.15) * 1.8 + 32.0)).abs() < 1e-9 * k.mean);
        assert!((sd_scale - 1.8).abs() < 1e-12, "{sd_scale}");
        // Negative case: the SD converted like a value would be far off.
        assert!((conv(k.sd) - k.sd * sd_scale).abs() > 400.0);
    }
}
