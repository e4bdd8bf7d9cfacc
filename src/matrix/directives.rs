//! `#` directive lines at the top of a matrix file.
//!
//! ```text
//! # title: Fig. 2 — load amplification factor
//! # description: M vs t_f/T for n = 1..4 (free text; may repeat)
//! # chart: Load amplification | x=tf_T | y=M,M_approx | by=n | dashed=M_approx | log=x
//! # include: parachute-table1
//! # columns: n, tf_T, M                 ← columns of the HTML table (the CSV has all)
//! ```
//!
//! Lines starting with `#` whose key is not one of these are comments.
//! Chart options: `x=COL` and `y=COL[,COL…]` (inputs or outputs), `by=COL`
//! (one curve per distinct value), `dashed=COL[,COL…]`, `log=x|y|xy`,
//! `series=NAME` (plot a series the solver returns, one curve per case, e.g. a
//! force history; `by=COL` then labels the curves by that column),
//! `xrange=LOW..HIGH`, `yrange=LOW..HIGH`, `xlabel=…`, `ylabel=…`, `xmark=X[,X…]`, `unit=COL:UNIT[,COL:UNIT…]` (chart
//! these columns in another unit, e.g. `unit=altitude:ft`)
//! (dashed vertical reference lines). The first option without `=` is the chart title.
//!
//! Sampled matrices (see [`super::distribution`]):
//!
//! ```text
//! # samples: 10000                      ← samples per row with distribution cells
//! # seed: 42                            ← default DEFAULT_SEED
//! # sampling: lhs                       ← random (default) or lhs (Latin hypercube)
//! # design: E_max:p99865                ← show this percentile of an output as the design value
//! ```

use super::distribution::Sampling;

/// A `# design: OUTPUT:pXX` directive: the percentile of an output a design
/// is set to (`p99865` = 99.865 %, the one-sided 3σ level).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSpec {
    pub output: String,
    /// The percentile as written, e.g. `p99865`.
    pub label: String,
    /// The probability, e.g. 0.99865.
    pub probability: f64,
    pub line: u64,
}

/// A chart requested by a `# chart:` line.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ChartSpec {
    pub title: String,
    pub x: String,
    pub y: Vec<String>,
    pub by: Option<String>,
    pub dashed: Vec<String>,
    pub log_x: bool,
    pub log_y: bool,
    pub x_label: Option<String>,
    pub y_label: Option<String>,
    /// Fixed axis ranges (`xrange=0..5`); data outside is clipped.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Plot a series the solver returns (e.g. a force history), one curve per
    /// case, instead of scalar columns across cases.
    pub series: Option<String>,
    /// Vertical reference lines at these x values (`xmark=80000`), in the
    /// x column's unit, e.g. a threshold the Note names.
    pub x_marks: Vec<f64>,
    /// Units to chart columns in (`unit=altitude:ft,V_peak:ft/s`), instead of
    /// the columns' reporting units.
    pub units: Vec<(String, String)>,
    /// 1-based line of the directive, for error messages.
    pub line: u64,
}

/// Everything the directives of one matrix say.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Directives {
    pub title: Option<String>,
    pub description: Vec<String>,
    pub charts: Vec<ChartSpec>,
    pub includes: Vec<String>,
    /// Columns of the HTML results table (`# columns: n, tf_T, M`).
    pub columns: Option<Vec<String>>,
    /// `# samples: N`.
    pub samples: Option<usize>,
    /// `# seed: S`.
    pub seed: Option<u64>,
    pub sampling: Sampling,
    pub design: Vec<DesignSpec>,
}

/// Built-in page fragments a matrix may `# include:`.
pub const INCLUDES: &[&str] = &[
    "parachute-table1",
    "parachute-fig2",
    "parachute-fig3",
    "boom-erratum",
    "heating-methods",
    "heating-data-ranges",
    "heating-fig2",
];

/// Parse one directive line (without the leading `#`). `Ok(false)` means the
/// line is a plain comment.
pub fn parse_line(d: &mut Directives, text: &str, line: u64) -> Result<bool, String> {
    let text = text.trim();
    let Some((key, value)) = text.split_once(':') else {
        return Ok(false);
    };
    let value = value.trim();
    match key.trim() {
        "title" => d.title = Some(value.to_string()),
        "description" => d.description.push(value.to_string()),
        "include" => {
            if !INCLUDES.contains(&value) {
                return Err(format!(
                    "unknown include `{value}`; available: {}",
                    INCLUDES.join(", ")
                ));
            }
            d.includes.push(value.to_string());
        }
        "chart" => d.charts.push(parse_chart(value, line)?),
        "columns" => d.columns = Some(list(value)),
        "samples" => {
            d.samples = Some(
                value
                    .parse::<usize>()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or_else(|| {
                        format!(
                            "samples `{value}`: expected a whole number ≥ 1, e.g. `# samples: 1000`"
                        )
                    })?,
            );
        }
        "seed" => {
            d.seed = Some(value.parse::<u64>().map_err(|_| {
                format!("seed `{value}`: expected a whole number from 0 to 18446744073709551615")
            })?);
        }
        "sampling" => {
            d.sampling = match value.to_ascii_lowercase().as_str() {
                "random" => Sampling::Random,
                "lhs" => Sampling::Lhs,
                _ => return Err(format!("sampling `{value}`: expected random or lhs")),
            }
        }
        "design" => d.design.push(parse_design(value, line)?),
        _ => return Ok(false),
    }
    Ok(true)
}

/// `OUTPUT:pXX`, the digits after `p` read as a percentage with the decimal
/// point after the second digit (`p05` = 5 %, `p99865` = 99.865 %).
fn parse_design(value: &str, line: u64) -> Result<DesignSpec, String> {
    let bad = || {
        format!(
            "design `{value}`: expected OUTPUT:pXX, e.g. `E_max:p99865` (99.865 %) or `q_peak:p99`"
        )
    };
    let (output, label) = value.split_once(':').ok_or_else(bad)?;
    let (output, label) = (output.trim(), label.trim());
    let digits = label.strip_prefix('p').ok_or_else(bad)?;
    if output.is_empty() || digits.len() < 2 || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad());
    }
    let probability = format!("0.{digits}").parse::<f64>().map_err(|_| bad())?;
    if !(probability > 0.0 && probability < 1.0) {
        return Err(bad());
    }
    Ok(DesignSpec {
        output: output.to_string(),
        label: label.to_string(),
        probability,
        line,
    })
}

fn list(v: &str) -> Vec<String> {
    v.split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

fn parse_range(v: &str) -> Result<(f64, f64), String> {
    let bad = || format!("axis range `{v}`: expected LOW..HIGH with LOW < HIGH, e.g. 1..2.2");
    let (a, b) = v.split_once("..").ok_or_else(bad)?;
    let (a, b): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if a.is_finite() && b.is_finite() && a < b {
        Ok((a, b))
    } else {
        Err(bad())
    }
}

fn parse_chart(value: &str, line: u64) -> Result<ChartSpec, String> {
    let mut c = ChartSpec {
        line,
        ..ChartSpec::default()
    };
    for (i, part) in value.split('|').map(str::trim).enumerate() {
        match part.split_once('=') {
            None if i == 0 => c.title = part.to_string(),
            None => {
                return Err(format!(
                    "chart option `{part}` is not of the form key=value"
                ));
            }
            Some((k, v)) => {
                let v = v.trim();
                match k.trim() {
                    "x" => c.x = v.to_string(),
                    "series" => c.series = Some(v.to_string()),
                    "y" => c.y = list(v),
                    "by" => c.by = Some(v.to_string()),
                    "dashed" => c.dashed = list(v),
                    "log" => match v {
                        "x" => c.log_x = true,
                        "y" => c.log_y = true,
                        "xy" | "yx" => (c.log_x, c.log_y) = (true, true),
                        _ => return Err(format!("chart option log={v}: expected x, y or xy")),
                    },
                    "xrange" => c.x_range = Some(parse_range(v)?),
                    "yrange" => c.y_range = Some(parse_range(v)?),
                    "xlabel" => c.x_label = Some(v.to_string()),
                    "unit" => {
                        for item in v.split(',').map(str::trim).filter(|i| !i.is_empty()) {
                            let (col, unit) = item.split_once(':').ok_or_else(|| {
                                format!("chart option unit={v}: expected COLUMN:UNIT[,COLUMN:UNIT], e.g. unit=altitude:ft")
                            })?;
                            c.units
                                .push((col.trim().to_string(), unit.trim().to_string()));
                        }
                    }
                    "xmark" => {
                        for m in list(v) {
                            let x: f64 = m
                                .parse()
                                .ok()
                                .filter(|x: &f64| x.is_finite())
                                .ok_or_else(|| {
                                    format!(
                                        "chart option xmark={v}: expected numbers, e.g. xmark=80000"
                                    )
                                })?;
                            c.x_marks.push(x);
                        }
                    }
                    "ylabel" => c.y_label = Some(v.to_string()),
                    other => {
                        return Err(format!(
                            "unknown chart option `{other}`; accepted: x, y, series, by, dashed, log, xrange, yrange, xlabel, ylabel, xmark, unit, xmark"
                        ));
                    }
                }
            }
        }
    }
    if c.series.is_none() && (c.x.is_empty() || c.y.is_empty()) {
        return Err("a chart needs x=COLUMN and y=COLUMN[,COLUMN…], or series=NAME".into());
    }
    Ok(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chart_directive() {
        let mut d = Directives::default();
        assert!(
            parse_line(
                &mut d,
                " chart: Fig 2 | x=tf_T | y=M, M_approx | by=n | dashed=M_approx | log=x",
                2
            )
            .unwrap()
        );
        let c = &d.charts[0];
        assert_eq!(c.title, "Fig 2");
        assert_eq!(c.y, vec!["M", "M_approx"]);
        assert_eq!(c.by.as_deref(), Some("n"));
        assert!(c.log_x && !c.log_y);
    }

    #[test]
    fn comments_and_errors() {
        let mut d = Directives::default();
        assert!(!parse_line(&mut d, " just a comment", 1).unwrap());
        assert!(!parse_line(&mut d, " Note: a remark", 1).unwrap());
        assert!(parse_line(&mut d, " chart: t | x=a", 1).is_err());
        assert!(parse_line(&mut d, " chart: t | x=a | y=b | log=z", 1).is_err());
        assert!(parse_line(&mut d, " include: nope", 1).is_err());
        assert!(parse_line(&mut d, " chart: t | x=a | y=b | xmark=high", 1).is_err());
        assert!(parse_line(&mut d, " chart: t | x=a | y=b | xmark=80000, 1e5", 1).unwrap());
        assert_eq!(d.charts.last().unwrap().x_marks, vec![80000.0, 1e5]);
    }

    #[test]
    fn sampling_directives() {
        let mut d = Directives::default();
        for line in [
            "samples: 100",
            "seed: 7",
            "sampling: LHS",
            "design: E_max:p99865",
            "design: q:p05",
        ] {
            assert!(parse_line(&mut d, line, 1).unwrap(), "{line}");
        }
        assert_eq!(
            (d.samples, d.seed, d.sampling),
            (Some(100), Some(7), Sampling::Lhs)
        );
        assert_eq!(d.design[0].probability, 0.99865);
        assert_eq!(d.design[1].probability, 0.05);
        for bad in [
            "samples: 0",
            "samples: -3",
            "samples: 1e3",
            "seed: x",
            "sampling: sobol",
            "design: E_max",
            "design: E_max:99",
            "design: E_max:p9",
            "design: :p99",
            "design: E:p00",
        ] {
            assert!(parse_line(&mut d, bad, 1).is_err(), "{bad}");
        }
    }
}
