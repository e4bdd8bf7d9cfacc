//! The reviewer's tables of a sampled matrix's page, beside the figures of
//! [`super::dispersion_charts`]: Sobol' indices, the samples against their
//! declarations, target against sampled correlations, and whether each
//! design value has settled with N.

use super::dispersion::convergence::Verdict;
use super::dispersion::{GroupStats, inputs, saltelli};
use super::display::DisplayUnits;
use crate::batch::MatrixResults;
use crate::format::number::{fmt_sig, page_number};
use crate::matrix::directives::SensitivityKind;
use minijinja::{Value, context};

/// A number as pages print it (8 digits, a real minus).
fn page(v: f64) -> String {
    page_number(v, v.abs())
}

fn opt(v: Option<f64>) -> String {
    v.map(page).unwrap_or_else(|| "–".into())
}

/// An index with its interval: `0.3128 (0.2983 … 0.3280)`.
fn with_interval(v: f64, (lo, hi): (f64, f64)) -> (String, String) {
    (
        page(round4(v)),
        format!("{}\u{a0}…\u{a0}{}", page(round4(lo)), page(round4(hi))),
    )
}

/// Indices are shown to 4 decimals: their intervals are wider than 1e-3
/// at any N a page would show.
fn round4(v: f64) -> f64 {
    (v * 1e4).round() / 1e4 + 0.0
}

/// A test statistic to 3 significant digits (its sampling noise is larger).
fn sig3(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let f = 10f64.powf(2.0 - v.abs().log10().floor());
    (v * f).round() / f
}

/// The template context of the tables (`dispersion.tables`).
pub fn context(r: &MatrixResults, groups: &[GroupStats], units: &DisplayUnits) -> Value {
    let d = &r.matrix.directives;
    let sobol_rows: Vec<Value> = groups
        .iter()
        .flat_map(|g| {
            g.sobol.iter().map(move |s| match &s.indices {
                Ok(i) => {
                    let (s1, s1_ci) = with_interval(i.s1, i.s1_ci);
                    let (st, st_ci) = with_interval(i.st, i.st_ci);
                    context! { row => g.row.clone(), output => &*s.output, input => &*s.input,
                    n => s.n, s1 => s1, s1_ci => s1_ci, st => st, st_ci => st_ci }
                }
                Err(_) => {
                    context! { row => g.row.clone(), output => &*s.output, input => &*s.input,
                    n => s.n, note => saltelli::note(s) }
                }
            })
        })
        .collect();
    let evaluations: usize = r
        .matrix
        .sample_groups
        .iter()
        .filter(|g| g.sobol)
        .map(|g| g.len())
        .sum();
    let input_rows: Vec<Value> = groups
        .iter()
        .flat_map(|g| {
            g.inputs.iter().map(move |c| {
                context! {
                    row => g.row.clone(), input => &*c.input, unit => c.unit.clone(),
                    distribution => c.distribution.clone(), n => c.n, count => c.count,
                    mean => (page(c.declared_mean), page(c.sampled_mean)),
                    sd => (page(c.declared_sd), page(c.sampled_sd)),
                    percentiles => c.percentiles.iter().map(|&(a, b)| (page(a), page(b))).collect::<Vec<_>>(),
                    ks_d => opt(c.ks.map(|k| sig3(k.d))), ks_p => opt(c.ks.map(|k| sig3(k.p))),
                    matches => c.matches(),
                    lost => c.count - c.n,
                }
            })
        })
        .collect();
    let mismatched = groups
        .iter()
        .flat_map(|g| &g.inputs)
        .filter(|c| !c.matches())
        .count();
    let correlations: Vec<Value> = groups
        .iter()
        .filter_map(|g| g.correlation.as_ref().map(|c| (g, c)))
        .map(|(g, c)| {
            let k = c.names.len();
            let cell = |m: &dyn Fn(usize) -> String| -> Vec<Vec<String>> {
                (0..k)
                    .map(|i| (0..k).map(|j| m(i * k + j)).collect())
                    .collect()
            };
            context! {
                row => g.row.clone(),
                names => c.names.iter().map(|n| n.to_string()).collect::<Vec<_>>(),
                target => cell(&|x| page(round4(c.target[x]))),
                sampled => cell(&|x| opt(c.sampled[x].map(round4))),
            }
        })
        .collect();
    let convergence: Vec<Value> = groups
        .iter()
        .flat_map(|g| {
            g.convergence.iter().map(move |c| {
                let shown = units.of(&c.output);
                let unit = if shown.unit().is_empty() {
                    g.outputs
                        .iter()
                        .find(|o| o.output == c.output)
                        .map_or(String::new(), |o| o.unit.to_string())
                } else {
                    shown.unit_label()
                };
                // A plain number has no unit to print after it.
                let unit = if unit == "-" { String::new() } else { unit };
                let scale = shown.reported_to_display(1.0) - shown.reported_to_display(0.0);
                let full = c.points.last();
                let at = |v: f64| page(shown.reported_to_display(v));
                // "by 1.2 lbf", "by 0.0009" for a plain number.
                let by = |v: f64| {
                    if unit.is_empty() {
                        page(v)
                    } else {
                        format!("{} {unit}", page(v))
                    }
                };
                // The last two subsample sizes (N/2 and N).
                let half = c.points.len().checked_sub(2).map_or(0, |i| c.points[i].n);
                let doubling = format!(
                    "the last doubling ({half} → {} samples) moved it by ",
                    full.map_or(0, |p| p.n)
                );
                let (verdict, settled) = match c.verdict {
                    Verdict::Settled { moved } => (
                        format!(
                            "{}{}, inside its interval at N: N is enough",
                            doubling,
                            by(moved * scale),
                        ),
                        Some(true),
                    ),
                    Verdict::Moving { moved } => (
                        format!(
                            "{}{}, outside its interval at N: more samples are needed",
                            doubling,
                            by(moved * scale),
                        ),
                        Some(false),
                    ),
                    Verdict::NeedsSamples(n) => (
                        format!("its {} % interval needs at least {n} samples to have both bounds: cannot judge", fmt_sig(crate::stats::CONFIDENCE * 100.0)),
                        None,
                    ),
                    Verdict::TooFew => ("too few samples for a doubling".to_string(), None),
                };
                context! {
                    row => g.row.clone(), output => &*c.output, label => c.label.clone(),
                    value => full.map(|p| at(p.value)), unit => unit.clone(),
                    lo => full.and_then(|p| p.lo).map(at), hi => full.and_then(|p| p.hi).map(at),
                    verdict => verdict, settled => settled,
                }
            })
        })
        .collect();
    context! {
        sobol => d.sensitivity == SensitivityKind::Sobol,
        sobol_rows => sobol_rows,
        evaluations => evaluations,
        resamples => crate::stats::sobol::RESAMPLES,
        inputs => input_rows,
        mismatched => mismatched,
        ks_alpha => fmt_sig(inputs::KS_ALPHA),
        correlations => correlations,
        convergence => convergence,
    }
}
