//! Do the samples follow their declarations? Per dispersed input of a
//! sampled row: the declared distribution's mean, SD and percentiles beside
//! the sample's, and a Kolmogorov–Smirnov test; and, with `# correlation:`,
//! the target rank correlations beside the sampled ones.
//!
//! Values are in the column's unit as the header wrote it (the declaration's
//! unit), read back from the cases' SI values.

use super::stats;
use crate::batch::MatrixResults;
use crate::matrix::SampleGroup;
use crate::matrix::correlation;
use crate::solver::{Text, Value};
use crate::stats::ks;

/// A sample whose KS p-value falls below this does not match its
/// declaration. With independent draws one honest sample in a thousand is
/// flagged; a Latin hypercube's KS distance is at most 1/N by construction,
/// so it is flagged only when something is wrong.
pub const KS_ALPHA: f64 = 0.001;

/// The percentiles compared, as (column, probability).
pub const COMPARED: [(&str, f64); 3] = [("p05", 0.05), ("p50", 0.5), ("p95", 0.95)];

/// One dispersed input of one row.
#[derive(Debug, Clone)]
pub struct InputCheck {
    pub input: Text,
    pub unit: String,
    /// The cell as declared, e.g. `normal:10:2`.
    pub distribution: String,
    /// Samples with a value, of `count` drawn.
    pub n: usize,
    pub count: usize,
    pub declared_mean: f64,
    pub declared_sd: f64,
    pub sampled_mean: f64,
    pub sampled_sd: f64,
    /// Aligned with [`COMPARED`]: (declared, sampled).
    pub percentiles: [(f64, f64); 3],
    pub ks: Option<ks::Ks>,
}

impl InputCheck {
    /// The sample matches its declaration: every sample drawn has a value
    /// and the KS test does not reject it at [`KS_ALPHA`].
    pub fn matches(&self) -> bool {
        self.n == self.count && self.ks.is_some_and(|k| k.p >= KS_ALPHA)
    }
}

/// The samples (in the column's unit) of input `i` (position in
/// `g.inputs`) over the group's sample, in case order.
fn samples(r: &MatrixResults, g: &SampleGroup, i: usize) -> Vec<f64> {
    let conv = g.declared[i].conversion;
    g.base()
        .filter_map(|c| match r.matrix.cases.value(c, g.inputs[i]) {
            Some(Value::Number(v)) => Some((v - conv.offset) / conv.scale),
            _ => None,
        })
        .collect()
}

/// The check of every dispersed input of `g`.
pub fn of_group(r: &MatrixResults, g: &SampleGroup) -> Vec<InputCheck> {
    let specs = r.matrix.solvers[g.solver].params();
    g.declared
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let dist = d.distribution;
            let mut x = samples(r, g, i);
            x.sort_by(f64::total_cmp);
            let (declared_mean, declared_sd) = dist.moments();
            let (sampled_mean, sampled_sd) = stats::mean_sd(&x);
            InputCheck {
                input: specs[g.inputs[i]].name.clone(),
                unit: d.unit.clone(),
                distribution: dist.cell(),
                n: x.len(),
                count: g.count,
                declared_mean,
                declared_sd,
                sampled_mean,
                sampled_sd,
                percentiles: COMPARED.map(|(_, p)| (dist.quantile(p), stats::percentile(&x, p))),
                ks: ks::test(&x, |v| dist.cdf(v)),
            }
        })
        .collect()
}

/// Target and sampled rank correlations of a row's correlated inputs.
#[derive(Debug, Clone)]
pub struct CorrelationCheck {
    pub names: Vec<Text>,
    /// Row-major k × k.
    pub target: Vec<f64>,
    pub sampled: Vec<Option<f64>>,
}

/// The correlation check of `g` (`None` when no `# correlation:` applies).
pub fn correlation_of_group(r: &MatrixResults, g: &SampleGroup) -> Option<CorrelationCheck> {
    let target = correlation::target(&r.matrix.directives.correlations).ok()??;
    let specs = r.matrix.solvers[g.solver].params();
    let names: Vec<&str> = g.inputs.iter().map(|&p| &*specs[p].name).collect();
    let (positions, rank) = target.restricted(&names)?;
    let columns: Vec<Vec<f64>> = positions.iter().map(|&i| samples(r, g, i)).collect();
    let k = positions.len();
    let mut sampled = Vec::with_capacity(k * k);
    for a in &columns {
        for b in &columns {
            sampled.push(if a.len() == b.len() {
                crate::stats::spearman(a, b)
            } else {
                None
            });
        }
    }
    Some(CorrelationCheck {
        names: positions
            .iter()
            .map(|&i| specs[g.inputs[i]].name.clone())
            .collect(),
        target: rank.transpose().as_slice().to_vec(),
        sampled,
    })
}
