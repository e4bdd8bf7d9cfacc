//! Sobol' indices of a sampled row from its Saltelli blocks (see
//! [`crate::stats::sobol`] for the design and estimators): per output and
//! dispersed input, S1 and ST with 95 % bootstrap intervals.

use crate::batch::MatrixResults;
use crate::matrix::SampleGroup;
use crate::solver::Text;
use crate::stats::sobol::{self, Indices, Undefined};

/// The indices of one output to one input.
#[derive(Debug, Clone)]
pub struct SobolRow {
    pub output: Text,
    pub input: Text,
    /// Rows of the design with the output in every block.
    pub n: usize,
    pub indices: Result<Indices, Undefined>,
}

/// Why a row has no indices, for `sobol.csv` and the page.
pub fn note(r: &SobolRow) -> &'static str {
    match r.indices {
        Ok(_) => "",
        Err(Undefined::TooFewSamples) => {
            "undefined: too few samples with this output in every block"
        }
        Err(Undefined::ConstantOutput) => "undefined: constant output",
    }
}

/// The indices of every output of group `g` (outputs as `(name, k)`:
/// results column name and output index of the group's solver).
pub fn of_group(
    r: &MatrixResults,
    g: &SampleGroup,
    outputs: &[(Text, usize, crate::units::Conversion)],
    seed: u64,
) -> Vec<SobolRow> {
    let Some(b) = g.resample() else {
        return Vec::new();
    };
    let specs = r.matrix.solvers[g.solver].params();
    let d = g.inputs.len();
    let mut out = Vec::new();
    for (name, k, unit) in outputs {
        let value = |i: usize| r.output(i, *k).map(|v| unit.from_si(v));
        let (mut fa, mut fb) = (Vec::with_capacity(g.count), Vec::with_capacity(g.count));
        let mut fi: Vec<Vec<f64>> = vec![Vec::with_capacity(g.count); d];
        let swapped: Vec<_> = (0..d).filter_map(|i| g.swapped(i)).collect();
        // A design row counts when the output exists in all its blocks.
        let mut row = Vec::with_capacity(d);
        'rows: for j in 0..g.count {
            let (Some(a), Some(bv)) = (value(g.first + j), value(b.start + j)) else {
                continue;
            };
            row.clear();
            for block in &swapped {
                match value(block.start + j) {
                    Some(v) => row.push(v),
                    None => continue 'rows,
                }
            }
            fa.push(a);
            fb.push(bv);
            for (f, &v) in fi.iter_mut().zip(&row) {
                f.push(v);
            }
        }
        let slices: Vec<&[f64]> = fi.iter().map(Vec::as_slice).collect();
        let mut rng = sobol::bootstrap_rng(seed, &g.row, name);
        let result = sobol::indices(&fa, &fb, &slices, &mut rng);
        for (i, &p) in g.inputs.iter().enumerate() {
            out.push(SobolRow {
                output: name.clone(),
                input: specs[p].name.clone(),
                n: fa.len(),
                indices: result.as_ref().map(|v| v[i]).map_err(|e| *e),
            });
        }
    }
    out
}
