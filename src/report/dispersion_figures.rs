//! The charts of a Monte Carlo dispersion, drawn through the report's own SVG
//! layer ([`super::charts`]) so they share the line charts' ticks, number
//! formats, text sizes, palette and legend placement: a histogram and an
//! empirical CDF of an output with its percentiles marked, a tornado chart of
//! rank correlations, a chart of Sobol indices with their intervals, and the
//! convergence of a percentile estimate with the number of samples.
//!
//! Each function checks its data and returns `Err` when there is nothing
//! sound to draw (no values, non-finite values), never an empty chart.

use super::charts::bars::{self, Bar, BarChart, BarSeries};
use super::charts::{self, ChartData, Column, Curve, LegendEntry, Markers, XMark};
use super::stats;
use crate::format::number::fmt_sig;

/// A percentile marked on a histogram or ECDF (vertical dashed line + label; `design` ones stand out).
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    pub label: String,
    pub x: f64,
    pub design: bool,
}

/// A value with an optional interval (whisker) around it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    pub value: f64,
    pub lo: Option<f64>,
    pub hi: Option<f64>,
}

/// A percentile estimate from the first `n` samples, with its interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvergencePoint {
    pub n: usize,
    pub value: f64,
    pub lo: Option<f64>,
    pub hi: Option<f64>,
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

/// Samples that can be drawn: some, all finite, in ascending order (the
/// bins and the ECDF read them as sorted).
fn check_samples(sorted: &[f64], marks: &[Mark]) -> Result<(), String> {
    if sorted.is_empty() {
        return Err("no samples to draw".into());
    }
    if let Some(v) = sorted.iter().find(|v| !v.is_finite()) {
        return Err(format!("a sample is not a finite number ({v})"));
    }
    if sorted.windows(2).any(|w| w[1] < w[0]) {
        return Err("the samples are not sorted".into());
    }
    if let Some(m) = marks.iter().find(|m| !m.x.is_finite()) {
        return Err(format!(
            "mark `{}` is not a finite number ({})",
            m.label, m.x
        ));
    }
    Ok(())
}

fn x_marks(marks: &[Mark]) -> Vec<XMark> {
    marks
        .iter()
        .map(|m| XMark {
            x: m.x,
            label: m.label.clone(),
            strong: m.design,
        })
        .collect()
}

fn chart(title: &str, x_label: &str, y_label: &str) -> ChartData {
    ChartData {
        title: title.to_string(),
        x_label: x_label.to_string(),
        y_label: y_label.to_string(),
        log_x: false,
        log_y: false,
        x_range: None,
        y_range: None,
        x_marks: Vec::new(),
        curves: Vec::new(),
        legend: Vec::new(),
        columns: Vec::new(),
        marks: Vec::new(),
    }
}

/// The histogram's data: one column per bin, its height the fraction of
/// samples in the bin (so the heights sum to 1 whatever the bin count).
fn histogram_data(
    title: &str,
    x_label: &str,
    sorted: &[f64],
    marks: &[Mark],
) -> Result<ChartData, String> {
    check_samples(sorted, marks)?;
    let (lo, hi, counts) = bins(sorted);
    let n = sorted.len() as f64;
    let w = (hi - lo) / counts.len() as f64;
    let columns: Vec<Column> = counts
        .iter()
        .enumerate()
        .map(|(i, &c)| Column {
            x0: lo + i as f64 * w,
            x1: lo + (i + 1) as f64 * w,
            y: c as f64 / n,
        })
        .collect();
    let top = columns.iter().map(|c| c.y).fold(0.0, f64::max);
    Ok(ChartData {
        // From zero: bar heights are read from their base.
        y_range: Some((0.0, top * 1.08)),
        columns,
        marks: x_marks(marks),
        ..chart(title, x_label, "fraction of samples")
    })
}

/// A histogram of `sorted` (ascending) samples, bar heights the fraction of
/// samples per Freedman–Diaconis bin, with `marks` as labelled dashed lines.
pub fn histogram(
    title: &str,
    x_label: &str,
    sorted: &[f64],
    marks: &[Mark],
) -> Result<String, String> {
    charts::render(&histogram_data(title, x_label, sorted, marks)?)
}

fn ecdf_data(
    title: &str,
    x_label: &str,
    sorted: &[f64],
    marks: &[Mark],
) -> Result<ChartData, String> {
    check_samples(sorted, marks)?;
    let n = sorted.len() as f64;
    let mut points = Vec::with_capacity(2 * sorted.len());
    for (i, &x) in sorted.iter().enumerate() {
        points.push((x, i as f64 / n));
        points.push((x, (i + 1) as f64 / n));
    }
    Ok(ChartData {
        y_range: Some((0.0, 1.0)),
        curves: vec![Curve {
            label: String::new(),
            colour: 0,
            dashed: false,
            points: charts::downsample(points, charts::MAX_POINTS_PER_SERIES),
            breaks: vec![],
            markers: Markers::Spaced,
        }],
        marks: x_marks(marks),
        ..chart(title, x_label, "fraction of samples ≤ x")
    })
}

/// The empirical CDF of `sorted` (ascending) samples as a step curve, with
/// `marks` as labelled dashed lines.
pub fn ecdf(title: &str, x_label: &str, sorted: &[f64], marks: &[Mark]) -> Result<String, String> {
    charts::render(&ecdf_data(title, x_label, sorted, marks)?)
}

/// A horizontal bar chart of two series per input, inputs in `order`.
fn two_series(
    title: &str,
    x_label: &str,
    x_range: (f64, f64),
    names: [&str; 2],
    rows: Vec<(&str, [Option<Bar>; 2])>,
) -> BarChart {
    BarChart {
        title: title.to_string(),
        x_label: x_label.to_string(),
        x_range,
        categories: rows.iter().map(|r| charts::column_markup(r.0)).collect(),
        series: names
            .iter()
            .enumerate()
            .map(|(k, l)| BarSeries {
                label: l.to_string(),
                colour: k,
            })
            .collect(),
        bars: rows.into_iter().map(|r| r.1.to_vec()).collect(),
    }
}

fn finite(what: &str, name: &str, v: Option<f64>) -> Result<(), String> {
    match v {
        Some(v) if !v.is_finite() => {
            Err(format!("{what} of `{name}` is not a finite number ({v})"))
        }
        _ => Ok(()),
    }
}

fn tornado_data(
    title: &str,
    bars: &[(&str, Option<f64>, Option<f64>)],
) -> Result<BarChart, String> {
    if bars.is_empty() {
        return Err("no dispersed input to rank".into());
    }
    for &(name, sp, pr) in bars {
        finite("the Spearman correlation", name, sp)?;
        finite("the PRCC", name, pr)?;
    }
    if bars.iter().all(|b| b.1.is_none() && b.2.is_none()) {
        return Err("no rank correlation could be computed for any input".into());
    }
    // Largest |PRCC| on top (Spearman where the PRCC is undefined); ties
    // keep the inputs' order.
    let key = |b: &(&str, Option<f64>, Option<f64>)| b.2.or(b.1).map_or(0.0, f64::abs);
    let mut order: Vec<&(&str, Option<f64>, Option<f64>)> = bars.iter().collect();
    order.sort_by(|a, b| key(b).total_cmp(&key(a)));
    let bar = |v: Option<f64>| {
        v.map(|value| Bar {
            value,
            lo: None,
            hi: None,
        })
    };
    Ok(two_series(
        title,
        "rank correlation with the output",
        (-1.0, 1.0),
        ["PRCC", "Spearman"],
        order
            .into_iter()
            .map(|&(name, sp, pr)| (name, [bar(pr), bar(sp)]))
            .collect(),
    ))
}

/// Spearman and PRCC per input (name, spearman, prcc), largest |PRCC| on top, x from −1 to 1.
pub fn tornado(title: &str, bars: &[(&str, Option<f64>, Option<f64>)]) -> Result<String, String> {
    Ok(bars::render(&tornado_data(title, bars)?))
}

/// An axis end rounded outward to a multiple of 0.1 (the tick step of an
/// index axis), so the axis ends on a tick.
fn outward(v: f64, up: bool) -> f64 {
    let k = v * 10.0;
    let k = if up {
        (k - 1e-9).ceil()
    } else {
        (k + 1e-9).floor()
    };
    k / 10.0
}

fn sobol_data(
    title: &str,
    bars: &[(&str, Option<Estimate>, Option<Estimate>)],
) -> Result<BarChart, String> {
    if bars.is_empty() {
        return Err("no dispersed input to attribute variance to".into());
    }
    for &(name, s1, st) in bars {
        for (what, e) in [("S1", s1), ("ST", st)] {
            if let Some(e) = e {
                finite(what, name, Some(e.value))?;
                finite(&format!("the lower bound of {what}"), name, e.lo)?;
                finite(&format!("the upper bound of {what}"), name, e.hi)?;
            }
        }
    }
    if bars.iter().all(|b| b.1.is_none() && b.2.is_none()) {
        return Err("no Sobol index could be estimated for any input".into());
    }
    // The axis holds [0, 1] (an index is a share of the variance) and every
    // estimate and bound, which sampling error may put a little outside.
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for e in bars.iter().flat_map(|b| [b.1, b.2]).flatten() {
        for v in [Some(e.value), e.lo, e.hi].into_iter().flatten() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    let range = (outward(lo, false), outward(hi, true));
    let key = |b: &(&str, Option<Estimate>, Option<Estimate>)| {
        b.2.or(b.1).map_or(f64::NEG_INFINITY, |e| e.value)
    };
    let mut order: Vec<&(&str, Option<Estimate>, Option<Estimate>)> = bars.iter().collect();
    order.sort_by(|a, b| key(b).total_cmp(&key(a)));
    let bar = |e: Option<Estimate>| {
        e.map(|e| Bar {
            value: e.value,
            lo: e.lo,
            hi: e.hi,
        })
    };
    Ok(two_series(
        title,
        "Sobol index",
        range,
        ["first order S_{1}", "total S_{T}"],
        order
            .into_iter()
            .map(|&(name, s1, st)| (name, [bar(s1), bar(st)]))
            .collect(),
    ))
}

/// Sobol first-order (S1) and total (ST) index per input, each bar with its
/// 95 % interval as a whisker; inputs ordered by ST, largest on top (by S1
/// where ST is missing); x axis "Sobol index" over [0, 1] widened to 0.1
/// steps to hold every estimate and bound; a legend clear of the bars.
pub fn sobol(
    title: &str,
    bars: &[(&str, Option<Estimate>, Option<Estimate>)],
) -> Result<String, String> {
    Ok(bars::render(&sobol_data(title, bars)?))
}

fn convergence_data(
    title: &str,
    y_label: &str,
    points: &[ConvergencePoint],
) -> Result<ChartData, String> {
    if points.is_empty() {
        return Err("no estimate to draw".into());
    }
    for p in points {
        if p.n == 0 {
            return Err("an estimate from 0 samples".into());
        }
        let what = format!("n = {}", p.n);
        finite("the estimate", &what, Some(p.value))?;
        finite("the lower bound", &what, p.lo)?;
        finite("the upper bound", &what, p.hi)?;
    }
    let mut points = points.to_vec();
    points.sort_by_key(|p| p.n);
    // A bound's curve has a point where the bound exists and a break across
    // any n where it does not: nothing is drawn for a missing bound.
    let bound = |get: fn(&ConvergencePoint) -> Option<f64>| {
        let mut pts = Vec::new();
        let mut breaks = Vec::new();
        let mut gap = false;
        for p in &points {
            match get(p) {
                Some(v) => {
                    if gap && !pts.is_empty() {
                        breaks.push(pts.len());
                    }
                    gap = false;
                    pts.push((p.n as f64, v));
                }
                None => gap = true,
            }
        }
        Curve {
            label: String::new(),
            colour: 0,
            dashed: true,
            points: pts,
            breaks,
            markers: Markers::Points,
        }
    };
    let interval = format!("{} % interval", fmt_sig(stats::CONFIDENCE * 100.0));
    let mut curves = vec![Curve {
        label: "estimate".into(),
        colour: 0,
        dashed: false,
        points: points.iter().map(|p| (p.n as f64, p.value)).collect(),
        breaks: vec![],
        markers: Markers::Points,
    }];
    let mut legend = vec![LegendEntry {
        label: "estimate".into(),
        colour: Some(0),
        dashed: false,
        marker: true,
    }];
    for c in [bound(|p| p.lo), bound(|p| p.hi)] {
        if !c.points.is_empty() {
            curves.push(Curve {
                label: interval.clone(),
                ..c
            });
        }
    }
    if curves.len() > 1 {
        legend.push(LegendEntry {
            label: interval,
            colour: Some(0),
            dashed: true,
            marker: true,
        });
    }
    Ok(ChartData {
        // Nested subsamples n = N/2^k are evenly spaced on a log axis.
        log_x: true,
        curves,
        legend,
        ..chart(title, "samples n", y_label)
    })
}

/// A percentile estimate against the number of samples n (nested subsamples
/// n = N/2^k … N): the estimate as a solid line with markers, its 95 %
/// interval as dashed lines (hollow markers) where the bounds exist, on a
/// log x axis "samples n"; a legend clear of the data.
pub fn convergence(
    title: &str,
    y_label: &str,
    points: &[ConvergencePoint],
) -> Result<String, String> {
    charts::render(&convergence_data(title, y_label, points)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Samples with a smooth, deterministic spread (a logistic quantile
    /// function at evenly spaced probabilities).
    fn samples(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let p = (i as f64 + 0.5) / n as f64;
                10.0 + (p / (1.0 - p)).ln()
            })
            .collect()
    }

    fn marks() -> Vec<Mark> {
        vec![
            Mark {
                label: "p05".into(),
                x: 7.1,
                design: false,
            },
            Mark {
                label: "p95".into(),
                x: 12.9,
                design: false,
            },
            Mark {
                label: "design p99".into(),
                x: 13.0,
                design: true,
            },
        ]
    }

    fn font_sizes(svg: &str) -> Vec<f64> {
        svg.split("font-size=\"")
            .skip(1)
            .map(|r| r[..r.find('"').unwrap()].parse().unwrap())
            .collect()
    }

    #[test]
    fn histogram_heights_are_fractions_summing_to_one() {
        for n in [7, 300, 5000] {
            let d = histogram_data("h", "x", &samples(n), &marks()).unwrap();
            let sum: f64 = d.columns.iter().map(|c| c.y).sum();
            assert!((sum - 1.0).abs() < 1e-12, "n = {n}: {sum}");
            // Bins tile the data's range without gaps.
            assert!(d.columns.windows(2).all(|w| w[0].x1 == w[1].x0));
            assert_eq!(d.y_range.unwrap().0, 0.0);
        }
    }

    #[test]
    fn freedman_diaconis_bins_stay_within_10_to_60() {
        // Few samples: the rule alone would give fewer than 10 bins.
        let few = samples(12);
        let iqr = stats::percentile(&few, 0.75) - stats::percentile(&few, 0.25);
        let fd = 2.0 * iqr * 12f64.powf(-1.0 / 3.0);
        assert!(((few[11] - few[0]) / fd).ceil() < 10.0);
        assert_eq!(bins(&few).2.len(), 10);
        // Many samples with long tails: more than 60, capped.
        let many = samples(200_000);
        assert_eq!(bins(&many).2.len(), 60);
        // In between, the rule itself.
        let mid = bins(&samples(2000)).2.len();
        assert!(mid > 10 && mid < 60, "{mid}");
        // A constant output: one bin holding every sample.
        let (lo, hi, c) = bins(&[3.0; 5]);
        assert!(lo < 3.0 && hi > 3.0 && c == vec![5]);
    }

    #[test]
    fn marks_are_labelled_above_the_plot_and_design_stands_out() {
        let svg = histogram("h", "T_peak [K]", &samples(500), &marks()).unwrap();
        for m in marks() {
            assert!(svg.contains(&format!(">{}</tspan>", m.label)), "{svg}");
        }
        assert_eq!(svg.matches("font-weight=\"bold\"").count(), 1, "{svg}");
        assert_eq!(svg.matches("stroke=\"#D55E00\"").count(), 1, "{svg}");
        // p95 and design p99 are too close for one row: two rows of labels.
        let y_of = |label: &str| -> f64 {
            let i = svg.find(&format!(">{label}</tspan>")).unwrap();
            let t = svg[..i].rfind("<text x=\"").unwrap();
            let r = &svg[t..];
            let y = r.find(" y=\"").unwrap() + 4;
            r[y..y + r[y..].find('"').unwrap()].parse().unwrap()
        };
        assert_ne!(y_of("p95"), y_of("design p99"));
        assert_eq!(y_of("p05"), y_of("p95"));
        let plot_top = |svg: &str| -> f64 {
            let r = &svg[svg.find("class=\"plot-area\"").unwrap()..];
            let y = r.find(" y=\"").unwrap() + 4;
            r[y..y + r[y..].find('"').unwrap()].parse().unwrap()
        };
        assert!(y_of("design p99") < plot_top(&svg) && y_of("p95") < plot_top(&svg));
        // Without marks the plot starts where a line chart's does.
        let plain = histogram("h", "x", &samples(500), &[]).unwrap();
        assert_eq!(plot_top(&plain), 16.0);
    }

    #[test]
    fn ecdf_steps_from_zero_to_one() {
        let d = ecdf_data("e", "x", &samples(40), &marks()).unwrap();
        let p = &d.curves[0].points;
        assert_eq!((p[0].1, p[p.len() - 1].1), (0.0, 1.0));
        assert!(p.windows(2).all(|w| w[1].1 >= w[0].1 && w[1].0 >= w[0].0));
        assert_eq!(d.marks.len(), 3);
    }

    #[test]
    fn nothing_to_draw_is_an_error() {
        assert!(histogram("h", "x", &[], &[]).is_err());
        assert!(ecdf("e", "x", &[], &[]).is_err());
        assert!(histogram("h", "x", &[1.0, f64::NAN], &[]).is_err());
        assert!(
            ecdf("e", "x", &[2.0, 1.0], &[])
                .unwrap_err()
                .contains("sorted")
        );
        let bad_mark = [Mark {
            label: "p50".into(),
            x: f64::INFINITY,
            design: false,
        }];
        assert!(histogram("h", "x", &[1.0, 2.0], &bad_mark).is_err());
        assert!(tornado("t", &[]).is_err());
        assert!(tornado("t", &[("a", None, None)]).is_err());
        assert!(tornado("t", &[("a", Some(f64::NAN), Some(0.2))]).is_err());
        assert!(sobol("s", &[]).is_err());
        assert!(sobol("s", &[("a", None, None)]).is_err());
        let nan = Estimate {
            value: 0.5,
            lo: Some(f64::NAN),
            hi: None,
        };
        assert!(sobol("s", &[("a", Some(nan), None)]).is_err());
        assert!(convergence("c", "y", &[]).is_err());
        let p = |n, value| ConvergencePoint {
            n,
            value,
            lo: None,
            hi: None,
        };
        assert!(convergence("c", "y", &[p(0, 1.0)]).is_err());
        assert!(convergence("c", "y", &[p(10, f64::NAN)]).is_err());
        // The positive cases of the same shapes draw.
        assert!(histogram("h", "x", &[1.0, 2.0], &[]).is_ok());
        assert!(tornado("t", &[("a", None, Some(0.2))]).is_ok());
        assert!(convergence("c", "y", &[p(10, 1.0)]).is_ok());
    }

    #[test]
    fn tornado_puts_the_largest_prcc_on_top() {
        let bars = [
            ("k", Some(0.1), Some(0.2)),
            ("t_f", Some(-0.7), Some(-0.9)),
            ("m2", Some(0.5), None),
            ("cd", Some(0.3), Some(0.4)),
        ];
        let c = tornado_data("t", &bars).unwrap();
        // |PRCC| 0.9, 0.4, 0.2; m2 has no PRCC and ranks by its Spearman 0.5.
        assert_eq!(c.categories, ["t_f", "m2", "cd", "k"]);
        assert_eq!(c.bars[0][0].unwrap().value, -0.9);
        assert!(c.bars[1][0].is_none() && c.bars[1][1].unwrap().value == 0.5);
        // The order does not depend on the inputs' order.
        let mut rev = bars;
        rev.reverse();
        assert_eq!(tornado_data("t", &rev).unwrap().categories, c.categories);
        // In the SVG, top to bottom.
        let svg = tornado("t", &bars).unwrap();
        let at = |s: &str| svg.find(s).unwrap();
        assert!(at(">t</tspan><tspan dy") < at(">m2<") && at(">m2<") < at(">cd<"));
        assert_eq!(svg, tornado("t", &bars).unwrap());
    }

    fn est(value: f64, lo: Option<f64>, hi: Option<f64>) -> Option<Estimate> {
        Some(Estimate { value, lo, hi })
    }

    #[test]
    fn sobol_orders_by_total_index_and_draws_known_intervals_only() {
        let bars = [
            (
                "a",
                est(0.1, Some(0.05), Some(0.15)),
                est(0.2, Some(0.1), Some(0.3)),
            ),
            (
                "b",
                est(0.6, Some(0.5), Some(0.7)),
                est(0.7, None, Some(1.08)),
            ),
            ("c", est(-0.02, None, None), est(0.01, Some(-0.12), None)),
        ];
        let c = sobol_data("s", &bars).unwrap();
        assert_eq!(c.categories, ["b", "a", "c"]);
        // [0, 1] widened to 0.1 steps around −0.12 and 1.08.
        assert!(
            (c.x_range.0 + 0.2).abs() < 1e-12 && (c.x_range.1 - 1.1).abs() < 1e-12,
            "{:?}",
            c.x_range
        );
        let svg = sobol("s", &bars).unwrap();
        // Six bars, five of them with some bound.
        assert_eq!(svg.matches("class=\"data bar\"").count(), 6);
        assert_eq!(svg.matches("class=\"data whisker\"").count(), 5, "{svg}");
        assert!(
            svg.contains(">first order S</tspan><tspan dy=\"3.75\" font-size=\"12.3\">1</tspan>"),
            "{svg}"
        );
        assert!(svg.contains(">total S</tspan><tspan dy=\"3.75\" font-size=\"12.3\">T</tspan>"));
        // Within [0, 1] the axis is exactly [0, 1].
        let inside = [("a", est(0.3, Some(0.2), Some(0.4)), est(0.5, None, None))];
        assert_eq!(sobol_data("s", &inside).unwrap().x_range, (0.0, 1.0));
    }

    #[test]
    fn convergence_draws_only_the_bounds_that_exist() {
        let pts: Vec<ConvergencePoint> = [
            (1000, Some(9.0), Some(11.0)),
            (125, None, None),
            (250, Some(8.0), None),
            (500, Some(8.5), Some(12.0)),
        ]
        .into_iter()
        .map(|(n, lo, hi)| ConvergencePoint {
            n,
            value: 10.0,
            lo,
            hi,
        })
        .collect();
        let d = convergence_data("c", "p99 [K]", &pts).unwrap();
        assert!(d.log_x);
        assert_eq!(d.curves.len(), 3);
        let xs = |k: usize| d.curves[k].points.iter().map(|p| p.0).collect::<Vec<_>>();
        assert_eq!(xs(0), [125.0, 250.0, 500.0, 1000.0]);
        // The lower bound from n = 250, the upper from n = 500: no invented values.
        assert_eq!(xs(1), [250.0, 500.0, 1000.0]);
        assert_eq!(xs(2), [500.0, 1000.0]);
        assert!(d.curves[1].dashed && !d.curves[0].dashed);
        assert_eq!(d.legend.len(), 2);
        // A bound missing in the middle breaks its line there.
        let mut gap = pts.clone();
        gap[0].lo = None; // n = 1000 keeps its upper bound only
        gap[3].lo = None;
        gap.push(ConvergencePoint {
            n: 2000,
            value: 10.0,
            lo: Some(9.5),
            hi: None,
        });
        let d = convergence_data("c", "y", &gap).unwrap();
        assert_eq!(d.curves[1].points.len(), 2);
        assert_eq!(d.curves[1].breaks, [1]);
        // No bound anywhere: the estimate alone, and no legend.
        let bare: Vec<ConvergencePoint> = pts
            .iter()
            .map(|p| ConvergencePoint {
                lo: None,
                hi: None,
                ..*p
            })
            .collect();
        let d = convergence_data("c", "y", &bare).unwrap();
        assert_eq!((d.curves.len(), d.legend.len()), (1, 1));
        let svg = convergence("c", "y", &bare).unwrap();
        assert!(!svg.contains("class=\"legend\""));
        // Markers on every estimate: four filled circles.
        assert_eq!(svg.matches("<circle").count(), 4, "{svg}");
    }

    #[test]
    fn every_chart_keeps_text_at_12_px_or_more() {
        let pts: Vec<ConvergencePoint> = (0..6)
            .map(|k| ConvergencePoint {
                n: 1000 >> k,
                value: 10.0 + k as f64 * 0.1,
                lo: (k < 4).then_some(9.0),
                hi: (k < 2).then_some(11.0),
            })
            .collect();
        let svgs = [
            histogram("h", "T_peak [K]", &samples(400), &marks()).unwrap(),
            ecdf("e", "T_peak [K]", &samples(400), &marks()).unwrap(),
            tornado(
                "t",
                &[("t_f", Some(0.4), Some(0.5)), ("k", Some(-0.2), None)],
            )
            .unwrap(),
            sobol(
                "s",
                &[(
                    "t_f",
                    est(0.4, Some(0.3), Some(0.5)),
                    est(0.5, Some(0.4), Some(0.6)),
                )],
            )
            .unwrap(),
            convergence("c", "p99 [K]", &pts).unwrap(),
        ];
        for svg in &svgs {
            let sizes = font_sizes(svg);
            assert!(sizes.len() > 5, "{svg}");
            assert!(sizes.iter().all(|&px| px >= 12.0), "{sizes:?}");
        }
    }
}
