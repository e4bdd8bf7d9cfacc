//! The dispersion section of a sampled matrix's page: per sampled row and
//! charted output a histogram and an empirical CDF with the percentiles
//! marked, and a tornado chart of the rank sensitivities; plus the template
//! context of `includes/dispersion.html` (statistics table, design values).
//!
//! Charted outputs: those named by `# design:` directives, or every output
//! when there are none. The charts are drawn by [`super::dispersion_figures`].

use super::dispersion::{CI_PERCENTILES, GroupStats, OutputStats, PERCENTILES};
use super::dispersion_figures::{
    ConvergencePoint, Estimate, Mark, convergence, ecdf, histogram, sobol, tornado,
};
use super::display::DisplayUnits;
use super::{ReportError, stats, write_file};
use crate::batch::MatrixResults;
use crate::format::number::fmt_sig;
use crate::matrix::distribution::Sampling;
use minijinja::{Value, context};
use std::path::Path;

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

/// The dispersion section as written: the template context of
/// `includes/dispersion.html` and the chart files written, in page order
/// (the index takes its thumbnail from them).
pub struct Section {
    pub context: Value,
    pub files: Vec<String>,
}

/// Write the section's charts into `sub` and return the template context
/// and the files (`None` for a matrix without samples).
pub fn write_section(
    r: &MatrixResults,
    groups: &[GroupStats],
    units: &DisplayUnits,
    sub: &Path,
) -> Result<Option<Section>, ReportError> {
    if groups.is_empty() {
        return Ok(None);
    }
    let mut written = Vec::new();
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
            let mut rendered = vec![
                (
                    "hist".to_string(),
                    histogram(&title("histogram"), &label, &xs, &m),
                ),
                (
                    "ecdf".to_string(),
                    ecdf(&title("empirical CDF"), &label, &xs, &m),
                ),
                (
                    "tornado".to_string(),
                    tornado(&format!("{row} — sensitivity of {}", o.output), &bars),
                ),
            ];
            // Sobol' indices beside the tornado.
            let sobol_bars: Vec<(&str, Option<Estimate>, Option<Estimate>)> = group
                .sobol
                .iter()
                .filter(|s| s.output == o.output)
                .map(|s| {
                    let i = s.indices.as_ref().ok();
                    let est = |v: f64, (lo, hi): (f64, f64)| Estimate {
                        value: v,
                        lo: Some(lo),
                        hi: Some(hi),
                    };
                    (
                        &*s.input,
                        i.map(|i| est(i.s1, i.s1_ci)),
                        i.map(|i| est(i.st, i.st_ci)),
                    )
                })
                .collect();
            if !sobol_bars.is_empty() {
                rendered.push((
                    "sobol".to_string(),
                    sobol(
                        &format!("{row} — Sobol' indices of {}", o.output),
                        &sobol_bars,
                    ),
                ));
            }
            // Each design value against N.
            for c in group.convergence.iter().filter(|c| c.output == o.output) {
                let points: Vec<ConvergencePoint> = c
                    .points
                    .iter()
                    .map(|p| ConvergencePoint {
                        n: p.n,
                        value: conv(p.value),
                        lo: p.lo.map(&conv),
                        hi: p.hi.map(&conv),
                    })
                    .collect();
                rendered.push((
                    format!("convergence-{}", c.label),
                    convergence(
                        &format!(
                            "{row} — {} of {} against the sample count",
                            c.label, o.output
                        ),
                        &axis_label(&format!("{} of {}", c.label, o.output), &unit),
                        &points,
                    ),
                ));
            }
            let mut files = Vec::new();
            for (kind, svg) in rendered {
                match svg {
                    Ok(svg) => {
                        let file = format!("{stem}-{kind}.svg");
                        write_file(&sub.join(&file), svg.as_bytes())?;
                        written.push(file.clone());
                        let caption = match kind.as_str() {
                            "hist" => "Histogram",
                            "ecdf" => "Empirical CDF",
                            "tornado" => "Tornado: PRCC and Spearman per dispersed input",
                            "sobol" => {
                                "Sobol' indices: first order S<sub>1</sub> and total S<sub>T</sub> per dispersed input, with 95&nbsp;% bootstrap intervals"
                            }
                            _ => {
                                "Design value against the number of samples (nested subsamples of the run), with its 95&nbsp;% interval"
                            }
                        };
                        files.push(context! { file => file, kind => kind, caption => caption });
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
    let context = context! {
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
    };
    Ok(Some(Section {
        context,
        files: written,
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
