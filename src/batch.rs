//! Solving: every case of every matrix, in parallel, order preserved.

use crate::matrix::Matrix;
use crate::solver::Text;
use crate::solver::{Inputs, Outcome, Series, Value};
use crate::units::{self, Conversion};
use std::panic::{AssertUnwindSafe, catch_unwind};

mod outcomes;
pub use outcomes::{ChunkFill, OutcomeTable, Outputs, TableBuilder};

/// One output column of a matrix's results (union over its solvers; named
/// by [`crate::matrix::output_names`]).
#[derive(Debug, Clone)]
pub struct OutputColumn {
    /// The column's name in the results table (unique among its columns).
    pub name: Text,
    /// The output's name as its solvers declare it.
    pub output: Text,
    pub unit: Text,
    /// From SI to `unit`.
    pub conversion: Conversion,
    /// Per solver of the matrix: the index of this output in its outputs
    /// (a let's index is after its solver's outputs).
    pub per_solver: Vec<Option<usize>>,
    /// A `# let:` column (role `derived`) rather than a solver's output.
    pub derived: bool,
}

impl OutputColumn {
    /// The column's role in the results schema.
    pub fn role(&self) -> crate::format::results::Role {
        if self.derived {
            crate::format::results::Role::Derived
        } else {
            crate::format::results::Role::Output
        }
    }
}

/// A column resolved for fast access (see [`MatrixResults::column`]).
#[derive(Debug, Clone)]
pub enum ColumnRef {
    Input {
        /// Per solver: the parameter index.
        per_solver: Vec<Option<usize>>,
        conversion: Conversion,
    },
    Output {
        /// Per solver: the output index.
        per_solver: Vec<Option<usize>>,
        conversion: Conversion,
    },
}

/// A solved matrix: its cases and their outcomes, aligned.
#[derive(Debug)]
pub struct MatrixResults {
    pub matrix: Matrix,
    pub outputs: Vec<OutputColumn>,
    /// Aligned with `matrix.cases`; the error text for failed cases.
    pub outcomes: OutcomeTable,
    /// (solver, text): what a user solver's workers wrote to stderr while
    /// this matrix was solved, cut to a bound; written beside its results.
    pub solver_logs: Vec<(String, String)>,
}

impl MatrixResults {
    pub fn ok_count(&self) -> usize {
        self.outcomes.len() - self.error_count()
    }

    pub fn error_count(&self) -> usize {
        self.outcomes.error_count()
    }

    /// Whether case `i` solved.
    pub fn is_ok(&self, i: usize) -> bool {
        self.outcomes.is_ok(i)
    }

    /// The error text of case `i`, `None` when it solved.
    pub fn error(&self, i: usize) -> Option<&str> {
        self.outcomes.error(i)
    }

    /// Output `k` of case `i`'s solver, in SI; `None` when absent or failed.
    pub fn output(&self, i: usize, k: usize) -> Option<f64> {
        self.outcomes.output(i, k)
    }

    /// The series case `i` returned (none when it failed).
    pub fn series(&self, i: usize) -> &[Series] {
        self.outcomes.series(i)
    }

    /// Resolve a column name once, for fast repeated [`MatrixResults::value_at`].
    pub fn column(&self, column: &str) -> Option<ColumnRef> {
        if let Some(col) = self.matrix.columns.iter().find(|c| c.name == column) {
            let per_solver = self
                .matrix
                .solvers
                .iter()
                .map(|s| s.params().iter().position(|p| p.name == col.name))
                .collect();
            return Some(ColumnRef::Input {
                per_solver,
                conversion: col.conversion,
            });
        }
        let out = self.outputs.iter().find(|o| o.name == column)?;
        Some(ColumnRef::Output {
            per_solver: out.per_solver.clone(),
            conversion: out.conversion,
        })
    }

    /// The value of a column for case `i`, in the column's reporting unit;
    /// `None` when absent, failed or not numeric (choices give their index).
    pub fn value_at(&self, i: usize, column: &ColumnRef) -> Option<f64> {
        let cases = &self.matrix.cases;
        match column {
            ColumnRef::Input {
                per_solver,
                conversion,
            } => match cases.value(i, per_solver[cases.solver(i)]?)? {
                Value::Number(v) => Some(conversion.from_si(v)),
                Value::Integer(v) => Some(v as f64),
                Value::Bool(b) => Some(f64::from(u8::from(b))),
                Value::Choice(k) => Some(k as f64),
            },
            ColumnRef::Output {
                per_solver,
                conversion,
            } => {
                let v = self.output(i, per_solver[cases.solver(i)]?)?;
                Some(conversion.from_si(v))
            }
        }
    }

    /// The value of a named column for case `i` (see [`MatrixResults::value_at`]).
    pub fn value(&self, i: usize, column: &str) -> Option<f64> {
        self.value_at(i, &self.column(column)?)
    }

    /// Whether `column` names an input or output column of this matrix.
    pub fn has_column(&self, column: &str) -> bool {
        self.matrix.columns.iter().any(|c| c.name == column)
            || self.outputs.iter().any(|o| o.name == column)
    }
}

/// The output columns of a matrix: union of its solvers' outputs, with the
/// unique names of [`crate::matrix::output_names`].
pub fn output_columns(matrix: &Matrix) -> Vec<OutputColumn> {
    matrix
        .output_names()
        .into_iter()
        .map(|o| OutputColumn {
            conversion: units::parse(&o.unit)
                .map(|(_, c)| c)
                .unwrap_or(Conversion::IDENTITY),
            name: o.name,
            output: o.output,
            unit: o.unit,
            per_solver: o.per_solver,
            derived: o.derived,
        })
        .collect()
}

/// Per-chunk scratch of [`solve_case`], reused across cases so that solving
/// allocates nothing per case for it.
#[derive(Debug, Default)]
pub struct Scratch {
    inputs: Vec<Option<Value>>,
    slots: Vec<f64>,
}

/// Solve one case: its reading error, the solver's error, a panic (reported
/// as an internal error rather than killing the batch), a non-finite output
/// or a non-finite let all become the case's error text. The case's lets
/// follow its solver's outputs in the outcome's values.
pub fn solve_case(matrix: &Matrix, i: usize, scratch: &mut Scratch) -> Result<Outcome, String> {
    let Scratch { inputs, slots } = scratch;
    let cases = &matrix.cases;
    if let Some(e) = cases.error(i) {
        return Err(e.to_string());
    }
    let solver = &*matrix.solvers[cases.solver(i)];
    cases.values_into(i, inputs);
    let inputs = Inputs {
        case: cases.id(i),
        specs: solver.params(),
        values: inputs,
    };
    let mut outcome = catch_unwind(AssertUnwindSafe(|| solver.solve(&inputs)))
        .map_err(|p| {
            let what = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_default();
            format!(
                "internal error in {} (please report): {what}",
                solver.name()
            )
        })?
        .map_err(|e| e.message)?;
    for (v, spec) in outcome.values.iter().zip(solver.outputs()) {
        if let Some(v) = v
            && !v.is_finite()
        {
            return Err(format!(
                "{} produced a non-finite `{}`",
                solver.name(),
                spec.name
            ));
        }
    }
    if !matrix.formulas.lets.is_empty() {
        let s = cases.solver(i);
        // Lets sit after the solver's declared outputs.
        outcome.values.resize(solver.outputs().len(), None);
        matrix
            .formulas
            .apply(s, inputs.values, &mut outcome.values, slots)?;
    }
    Ok(outcome)
}

/// Solve every case of `matrix` on the current rayon pool, calling `tick`
/// with the number of cases finished in each chunk (for a progress bar).
pub fn solve(matrix: Matrix, tick: &(dyn Fn(u64) + Sync)) -> MatrixResults {
    const CHUNK: usize = 256;
    let outcomes =
        OutcomeTable::fill_parallel(matrix.cases.len(), matrix.output_width(), CHUNK, |part| {
            // After Ctrl-C the remaining chunks are skipped; the run is then
            // abandoned without writing a report.
            let stop = crate::interrupt::requested();
            let mut scratch = Scratch::default();
            for k in 0..part.len() {
                let outcome = if stop {
                    Err("interrupted".to_string())
                } else {
                    solve_case(&matrix, part.case(k), &mut scratch)
                };
                part.set(k, outcome);
            }
            tick(part.len() as u64);
        });
    let outputs = output_columns(&matrix);
    MatrixResults {
        matrix,
        outputs,
        outcomes,
        solver_logs: Vec::new(),
    }
}

/// Test helper for the layers above: a matrix parsed from CSV text (as the
/// file `file`, whose stem names the matrix) and solved.
#[cfg(test)]
pub(crate) mod testing {
    use super::MatrixResults;

    pub fn solve_csv(file: &str, body: &str) -> MatrixResults {
        let m = crate::matrix::parse(
            std::path::Path::new(file),
            body.as_bytes(),
            &Default::default(),
        )
        .expect("test matrix parses");
        super::solve(m, &|_| {})
    }
}
