//! The statistics of a sampled matrix: per sampled row (at each sweep point)
//! and output, the moments, percentiles and their confidence intervals
//! (`stats.csv`), and the rank sensitivity of each output to each dispersed
//! input (`sensitivity.csv`); Sobol' indices (`sobol.csv`, with `#
//! sensitivity: sobol`), the samples against their declarations
//! (`inputs.csv`), target against sampled rank correlations
//! (`correlation.csv`) and the convergence of each design value
//! (`convergence.csv`). Computed from the results alone, so a merged sharded
//! run gives the same files as one run.

pub mod convergence;
pub mod inputs;
pub mod saltelli;

use super::stats;
use crate::batch::MatrixResults;
use crate::solver::{Text, Value};
use rayon::prelude::*;
use std::io::{self, Write};

/// The percentiles of `stats.csv`, as (column, probability).
pub const PERCENTILES: [(&str, f64); 6] = [
    ("p01", 0.01),
    ("p05", 0.05),
    ("p50", 0.50),
    ("p95", 0.95),
    ("p99", 0.99),
    ("p99865", 0.99865),
];

/// The percentiles given a confidence interval in `stats.csv`.
pub const CI_PERCENTILES: [(&str, f64); 2] = [("p99", 0.99), ("p99865", 0.99865)];

/// One output of one sampled row.
#[derive(Debug, Clone)]
pub struct OutputStats {
    pub output: Text,
    /// The output's reporting unit (SI, or the unit a solver declares for an
    /// output in a Note's own unit), as in results.csv.
    pub unit: Text,
    /// Successful samples with a value.
    pub n: usize,
    /// Samples whose case failed.
    pub n_failed: usize,
    pub mean: f64,
    pub sd: f64,
    pub min: f64,
    pub max: f64,
    /// Aligned with [`PERCENTILES`].
    pub percentiles: [f64; 6],
    /// Aligned with [`CI_PERCENTILES`]: (lower, upper) bounds.
    pub ci: [(Option<f64>, Option<f64>); 2],
    /// The values, ascending (for charts and design percentiles).
    pub sorted: Vec<f64>,
}

/// The rank sensitivity of one output to one dispersed input.
#[derive(Debug, Clone)]
pub struct Sensitivity {
    pub output: Text,
    pub input: Text,
    pub spearman: Option<f64>,
    pub prcc: Option<f64>,
    /// Why `prcc` is empty, or why it is exactly ±1 (the output is a
    /// monotone function of this input); empty otherwise (see
    /// [`stats::prcc`] for the rule).
    pub prcc_note: String,
}

/// The note of a PRCC in `sensitivity.csv` and on the page; `name` gives the
/// name of a dispersed input by its index among them.
fn prcc_note<'n>(p: &stats::Prcc, name: impl Fn(usize) -> &'n str) -> String {
    use stats::Undefined;
    let list = |ix: &[usize]| ix.iter().map(|&i| name(i)).collect::<Vec<_>>().join(", ");
    match p {
        Ok(v) if v.abs() == 1.0 => "output determined by this input".into(),
        Ok(_) => String::new(),
        Err(Undefined::TooFewSamples) => "undefined: too few samples".into(),
        Err(Undefined::ConstantOutput) => "undefined: constant output".into(),
        Err(Undefined::ConstantInput) => "undefined: constant input".into(),
        Err(Undefined::Collinear(others)) if others.is_empty() => {
            "undefined: collinear with other inputs".into()
        }
        Err(Undefined::Collinear(others)) => format!("undefined: collinear with {}", list(others)),
        Err(Undefined::DeterminedBy(by)) => {
            format!("undefined: output determined by {}", list(by))
        }
    }
}

/// The statistics of one sampled row at one sweep point.
#[derive(Debug, Clone)]
pub struct GroupStats {
    pub row: String,
    pub line: u64,
    pub outputs: Vec<OutputStats>,
    /// Output-major, inputs in column order.
    pub sensitivity: Vec<Sensitivity>,
    /// Sobol' indices, output-major (empty without `# sensitivity: sobol`).
    pub sobol: Vec<saltelli::SobolRow>,
    /// The dispersed inputs against their declarations (at the row's first
    /// sweep point only: the samples are the same at every point).
    pub inputs: Vec<inputs::InputCheck>,
    pub correlation: Option<inputs::CorrelationCheck>,
    /// One per `# design:` of an output of this row.
    pub convergence: Vec<convergence::Convergence>,
}

/// The statistics of every sampled row of a matrix (empty when none).
pub fn analyse(r: &MatrixResults) -> Vec<GroupStats> {
    let groups = &r.matrix.sample_groups;
    let seed = r
        .matrix
        .directives
        .seed
        .unwrap_or(crate::matrix::distribution::DEFAULT_SEED);
    groups
        .par_iter()
        .enumerate()
        .map(|(gi, g)| {
            let first_of_row = gi == 0 || groups[gi - 1].line != g.line;
            let solver = &r.matrix.solvers[g.solver];
            let cases = g.first..g.first + g.count;
            let n_failed = cases.clone().filter(|&i| !r.is_ok(i)).count();
            let specs = solver.params();
            let mut outputs = Vec::new();
            let mut sensitivity = Vec::new();
            let mut columns = Vec::new();
            let mut convergence = Vec::new();
            // The input ranks of the previous output, reused when the same
            // samples have this output (the usual case).
            let mut ranked: Option<(Vec<usize>, Vec<Vec<f64>>)> = None;
            // The solver's outputs, then the matrix's lets.
            let width = solver.outputs().len() + r.matrix.formulas.lets.len();
            for k in 0..width {
                let Some(column) = r.outputs.iter().find(|c| c.per_solver[g.solver] == Some(k))
                else {
                    continue;
                };
                // Values in the output's reporting unit, as in results.csv
                // (converting each value first keeps an affine unit's SD an interval).
                let unit = column.conversion;
                // Named as its column of results.csv (qualified when it must be).
                let name = &column.name;
                columns.push((name.clone(), k, unit));
                for d in r
                    .matrix
                    .directives
                    .design
                    .iter()
                    .filter(|d| d.output == **name)
                {
                    convergence.push(convergence::of_design(r, g, d, name, k, unit));
                }
                // The samples that have this output, and its values.
                let mut used = Vec::with_capacity(g.count);
                let mut y = Vec::with_capacity(g.count);
                for i in cases.clone() {
                    let Some(v) = r.output(i, k) else { continue };
                    used.push(i);
                    y.push(unit.from_si(v));
                }
                if ranked.as_ref().is_none_or(|(u, _)| *u != used) {
                    let x: Vec<Vec<f64>> = g
                        .inputs
                        .iter()
                        .map(|&p| {
                            let col: Vec<f64> = used
                                .iter()
                                .map(|&i| match r.matrix.cases.value(i, p) {
                                    Some(Value::Number(v)) => v,
                                    _ => f64::NAN,
                                })
                                .collect();
                            stats::ranks(&col)
                        })
                        .collect();
                    ranked = Some((used, x));
                }
                let x = ranked.as_ref().map(|(_, x)| x.as_slice()).unwrap_or(&[]);
                let ry = stats::ranks(&y);
                let ins: Vec<&[f64]> = x.iter().map(Vec::as_slice).collect();
                let partial = stats::prcc_of_ranks(&ins, &ry);
                for ((rx, &p), prcc) in x.iter().zip(&g.inputs).zip(partial) {
                    sensitivity.push(Sensitivity {
                        output: name.clone(),
                        input: specs[p].name.clone(),
                        // Spearman's ρ: Pearson's r of the ranks.
                        spearman: stats::pearson(rx, &ry),
                        prcc_note: prcc_note(&prcc, |i| &specs[g.inputs[i]].name),
                        prcc: prcc.ok(),
                    });
                }
                let mut sorted = y;
                sorted.sort_by(f64::total_cmp);
                let (mean, sd) = stats::mean_sd(&sorted);
                let percentiles = PERCENTILES.map(|(_, p)| stats::percentile(&sorted, p));
                let ci = CI_PERCENTILES.map(|(_, p)| stats::quantile_ci(&sorted, p));
                outputs.push(OutputStats {
                    output: name.clone(),
                    unit: column.unit.clone(),
                    n: sorted.len(),
                    n_failed,
                    mean,
                    sd,
                    min: sorted.first().copied().unwrap_or(f64::NAN),
                    max: sorted.last().copied().unwrap_or(f64::NAN),
                    percentiles,
                    ci,
                    sorted,
                });
            }
            GroupStats {
                row: g.row.clone(),
                line: g.line,
                outputs,
                sensitivity,
                sobol: saltelli::of_group(r, g, &columns, seed),
                inputs: if first_of_row {
                    inputs::of_group(r, g)
                } else {
                    Vec::new()
                },
                correlation: first_of_row
                    .then(|| inputs::correlation_of_group(r, g))
                    .flatten(),
                convergence,
            }
        })
        .collect()
}

/// Shortest round-trip text (ryu), as in results.csv; empty for NaN/None.
fn num(buf: &mut ryu::Buffer, v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() => buf
            .format_finite(if v == 0.0 { 0.0 } else { v })
            .to_string(),
        _ => String::new(),
    }
}

/// The header of `stats.csv`.
pub fn stats_header() -> Vec<String> {
    let mut h: Vec<String> = [
        "row", "output", "unit", "n", "n_failed", "mean", "sd", "min",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    h.extend(PERCENTILES.iter().map(|(c, _)| c.to_string()));
    h.push("max".into());
    for (c, _) in CI_PERCENTILES {
        h.push(format!("{c}_ci_lo"));
        h.push(format!("{c}_ci_hi"));
    }
    h
}

/// Write `stats.csv`: one row per (sampled row, output), SI units.
pub fn write_stats_csv(groups: &[GroupStats], w: impl Write) -> io::Result<()> {
    let mut csv = csv::WriterBuilder::new()
        .terminator(csv::Terminator::CRLF)
        .from_writer(w);
    csv.write_record(stats_header())?;
    let mut b = ryu::Buffer::new();
    for g in groups {
        for o in &g.outputs {
            let some = |v: f64| (o.n > 0).then_some(v);
            let mut rec = vec![
                g.row.clone(),
                o.output.to_string(),
                o.unit.to_string(),
                o.n.to_string(),
                o.n_failed.to_string(),
                num(&mut b, some(o.mean)),
                num(&mut b, some(o.sd)),
                num(&mut b, some(o.min)),
            ];
            rec.extend(o.percentiles.iter().map(|&p| num(&mut b, some(p))));
            rec.push(num(&mut b, some(o.max)));
            for (lo, hi) in o.ci {
                rec.push(num(&mut b, lo));
                rec.push(num(&mut b, hi));
            }
            csv.write_record(&rec)?;
        }
    }
    csv.flush()
}

/// Write `sensitivity.csv`: `row, output, input, spearman, prcc, prcc_note`.
pub fn write_sensitivity_csv(groups: &[GroupStats], w: impl Write) -> io::Result<()> {
    let mut csv = csv::WriterBuilder::new()
        .terminator(csv::Terminator::CRLF)
        .from_writer(w);
    csv.write_record(["row", "output", "input", "spearman", "prcc", "prcc_note"])?;
    let mut b = ryu::Buffer::new();
    for g in groups {
        for s in &g.sensitivity {
            csv.write_record([
                g.row.clone(),
                s.output.to_string(),
                s.input.to_string(),
                num(&mut b, s.spearman),
                num(&mut b, s.prcc),
                s.prcc_note.clone(),
            ])?;
        }
    }
    csv.flush()
}

fn writer(w: impl Write) -> csv::Writer<impl Write> {
    csv::WriterBuilder::new()
        .terminator(csv::Terminator::CRLF)
        .from_writer(w)
}

/// Write `sobol.csv`: `row, output, input, S1, S1_lo, S1_hi, ST, ST_lo,
/// ST_hi, n, note` (`n`: design rows with the output in every block).
pub fn write_sobol_csv(groups: &[GroupStats], w: impl Write) -> io::Result<()> {
    let mut csv = writer(w);
    csv.write_record([
        "row", "output", "input", "S1", "S1_lo", "S1_hi", "ST", "ST_lo", "ST_hi", "n", "note",
    ])?;
    let mut b = ryu::Buffer::new();
    for g in groups {
        for s in &g.sobol {
            let i = s.indices.as_ref().ok();
            let mut rec = vec![g.row.clone(), s.output.to_string(), s.input.to_string()];
            for v in [
                i.map(|i| i.s1),
                i.map(|i| i.s1_ci.0),
                i.map(|i| i.s1_ci.1),
                i.map(|i| i.st),
                i.map(|i| i.st_ci.0),
                i.map(|i| i.st_ci.1),
            ] {
                rec.push(num(&mut b, v));
            }
            rec.push(s.n.to_string());
            rec.push(saltelli::note(s).to_string());
            csv.write_record(&rec)?;
        }
    }
    csv.flush()
}

/// Write `inputs.csv`: per dispersed input of each sampled row, the
/// declared and the sampled mean, SD and percentiles (in the column's unit)
/// and the KS test.
pub fn write_inputs_csv(groups: &[GroupStats], w: impl Write) -> io::Result<()> {
    let mut csv = writer(w);
    let mut header: Vec<String> = ["row", "input", "unit", "distribution", "n", "n_drawn"]
        .map(String::from)
        .to_vec();
    for what in ["mean", "sd"] {
        header.push(format!("{what}_declared"));
        header.push(format!("{what}_sampled"));
    }
    for (c, _) in inputs::COMPARED {
        header.push(format!("{c}_declared"));
        header.push(format!("{c}_sampled"));
    }
    header.extend(["ks_d", "ks_p", "matches"].map(String::from));
    csv.write_record(&header)?;
    let mut b = ryu::Buffer::new();
    for g in groups {
        for c in &g.inputs {
            let mut rec = vec![
                g.row.clone(),
                c.input.to_string(),
                c.unit.clone(),
                c.distribution.clone(),
                c.n.to_string(),
                c.count.to_string(),
            ];
            for v in [c.declared_mean, c.sampled_mean, c.declared_sd, c.sampled_sd] {
                rec.push(num(&mut b, Some(v)));
            }
            for (d, s) in c.percentiles {
                rec.push(num(&mut b, Some(d)));
                rec.push(num(&mut b, Some(s)));
            }
            rec.push(num(&mut b, c.ks.map(|k| k.d)));
            rec.push(num(&mut b, c.ks.map(|k| k.p)));
            rec.push(if c.matches() { "yes" } else { "no" }.into());
            csv.write_record(&rec)?;
        }
    }
    csv.flush()
}

/// Write `correlation.csv`: `row, input_a, input_b, target, sampled` (rank
/// correlations; each pair once).
pub fn write_correlation_csv(groups: &[GroupStats], w: impl Write) -> io::Result<()> {
    let mut csv = writer(w);
    csv.write_record(["row", "input_a", "input_b", "target", "sampled"])?;
    let mut b = ryu::Buffer::new();
    for g in groups {
        let Some(c) = &g.correlation else { continue };
        let k = c.names.len();
        for i in 0..k {
            for j in i + 1..k {
                csv.write_record([
                    g.row.clone(),
                    c.names[i].to_string(),
                    c.names[j].to_string(),
                    num(&mut b, Some(c.target[i * k + j])),
                    num(&mut b, c.sampled[i * k + j]),
                ])?;
            }
        }
    }
    csv.flush()
}

/// Write `convergence.csv`: `row, output, percentile, n, n_ok, value,
/// ci_lo, ci_hi` per nested subsample of each design value.
pub fn write_convergence_csv(groups: &[GroupStats], w: impl Write) -> io::Result<()> {
    let mut csv = writer(w);
    csv.write_record([
        "row",
        "output",
        "percentile",
        "n",
        "n_ok",
        "value",
        "ci_lo",
        "ci_hi",
    ])?;
    let mut b = ryu::Buffer::new();
    for g in groups {
        for c in &g.convergence {
            for p in &c.points {
                csv.write_record([
                    g.row.clone(),
                    c.output.to_string(),
                    c.label.clone(),
                    p.n.to_string(),
                    p.ok.to_string(),
                    num(&mut b, Some(p.value)),
                    num(&mut b, p.lo),
                    num(&mut b, p.hi),
                ])?;
            }
        }
    }
    csv.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(body: &str) -> MatrixResults {
        crate::batch::testing::solve_csv("d.csv", body)
    }

    #[test]
    fn linear_dispersion_statistics_and_sensitivity() {
        // tf_T drives M monotonically down (Eq. 2; M ≈ 1 + nT/(2π t_f)), so
        // Spearman(tf_T, M) = −1 exactly at fixed n.
        let r = run(
            "# samples: 400\n# seed: 5\ncase,solver,n,tf_T\nd,parachute.linear,2;3,uniform:0.2:2\n",
        );
        let g = analyse(&r);
        assert_eq!(g.len(), 2);
        assert_eq!((g[0].row.as_str(), g[1].row.as_str()), ("d.1", "d.2"));
        let m = g[0].outputs.iter().find(|o| o.output == "M").unwrap();
        assert_eq!((m.n, m.n_failed), (400, 0));
        assert!(m.min <= m.percentiles[0] && m.percentiles[5] <= m.max);
        let s = g[0]
            .sensitivity
            .iter()
            .find(|s| s.output == "M" && s.input == "tf_T")
            .unwrap();
        assert!((s.spearman.unwrap() + 1.0).abs() < 1e-12, "{s:?}");
        let mut out = Vec::new();
        write_stats_csv(&g, &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let header = text.lines().next().unwrap();
        assert_eq!(
            header,
            "row,output,unit,n,n_failed,mean,sd,min,p01,p05,p50,p95,p99,p99865,max,p99_ci_lo,p99_ci_hi,p99865_ci_lo,p99865_ci_hi"
        );
        // n = 400 is too few for an upper bound on p99.865 (needs ≥ 2731).
        let row = text.lines().find(|l| l.starts_with("d.1,M,")).unwrap();
        assert!(row.ends_with(','), "{row}");
        // The same samples at both sweep points (common random numbers).
        let tf = |i: usize| r.value(i, "tf_T").unwrap();
        assert_eq!(tf(0), tf(400));
    }

    #[test]
    fn out_of_range_samples_are_case_errors() {
        // n ≤ 10 for parachute.linear? (Its range applies to the sample.)
        let r = run("# samples: 200\ncase,solver,n,tf_T\nd,parachute.linear,normal:1:1,1\n");
        let g = analyse(&r);
        let m = g[0].outputs.iter().find(|o| o.output == "M").unwrap();
        assert!(
            m.n_failed > 0 && m.n + m.n_failed == 200,
            "{} {}",
            m.n,
            m.n_failed
        );
        let (i, e) = r.outcomes.errors().next().unwrap();
        assert!(e.contains("out of range"));
        assert_eq!(r.matrix.cases.id(i).len(), "d.s00001".len());
    }
}
