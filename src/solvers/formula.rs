//! `solver = formula`: a row with no physics. Every other column of the row
//! is an input whose dimension comes from its header's unit (no unit:
//! dimensionless), and the row's outputs are the matrix's `# let:` columns.
//! A quick trade study, and the test bed for analytic functions (Ishigami's,
//! for the sensitivity indices).
//!
//! The parameters depend on the header, so the solver is built per matrix
//! ([`for_columns`]) and owns its parameters.

use crate::solver::{CaseError, Inputs, Outcome, OutputSpec, ParamKind, ParamSpec, Presence};
use crate::solver::{Range, Solver, SolverRef, Text};
use crate::units::{self, Dimension, dims};
use std::sync::Arc;

/// What the `solver` column says.
pub const NAME: &str = "formula";

/// One line for `casebook solvers` and the README.
pub const TITLE: &str = "No physics: the row's columns are inputs (dimension from the header's unit), its outputs the matrix's `# let:` columns";

/// The formula solver of one header.
struct FormulaSolver {
    params: Vec<ParamSpec>,
}

impl Solver for FormulaSolver {
    fn name(&self) -> &str {
        NAME
    }
    fn title(&self) -> &str {
        TITLE
    }
    fn params(&self) -> &[ParamSpec] {
        &self.params
    }
    fn outputs(&self) -> &[OutputSpec] {
        &[]
    }
    fn solve(&self, _inputs: &Inputs<'_>) -> Result<Outcome, CaseError> {
        Ok(Outcome::default())
    }
}

/// The formula solver for the header columns `columns` (name, unit as
/// written; `case` and `solver` left out). `Err((k, message))` when the
/// unit of column `k` cannot be read.
pub fn for_columns(columns: &[(&str, Option<&str>)]) -> Result<SolverRef, (usize, String)> {
    let mut params = Vec::with_capacity(columns.len());
    for (k, (name, unit)) in columns.iter().enumerate() {
        params.push(ParamSpec {
            name: Text::Owned(name.to_string()),
            kind: ParamKind::Number(dimension_of(unit.unwrap_or("")).map_err(|e| (k, e))?),
            presence: Presence::Optional,
            range: Range::ANY,
            doc: Text::Borrowed("an input of the formula rows"),
        });
    }
    Ok(SolverRef::declared(Arc::new(FormulaSolver { params })))
}

/// The dimension a header unit gives a formula input: none (or `-`) is
/// dimensionless; any other unit its dimension ([`dims::of_exps`]).
fn dimension_of(unit: &str) -> Result<&'static Dimension, String> {
    let unit = unit.trim();
    if unit.is_empty() || unit == "-" {
        return Ok(&dims::DIMENSIONLESS);
    }
    let (exps, _) = units::parse(unit).map_err(|e| match e.did_you_mean() {
        hint if hint.is_empty() => e.to_string(),
        hint => format!("{e} ({})", hint.trim_end()),
    })?;
    dims::of_exps(exps).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_take_the_dimension_of_their_unit() {
        let s = for_columns(&[("F", Some("lbf")), ("n", None), ("nu", Some("m^2/s"))]).unwrap();
        let exps: Vec<[i8; 5]> = s
            .params()
            .iter()
            .map(|p| match &p.kind {
                ParamKind::Number(d) => d.exps,
                _ => panic!("formula inputs are numbers"),
            })
            .collect();
        assert_eq!(exps, vec![[1, 1, -2, 0, 0], [0; 5], [2, 0, -1, 0, 0]]);
        let names: Vec<&str> = s.params().iter().map(|p| &*p.name).collect();
        assert_eq!(names, ["F", "n", "nu"]);
        assert!(s.outputs().is_empty());
        let other = for_columns(&[("F", Some("N"))]).unwrap();
        assert_eq!(other.params().len(), 1);
    }

    #[test]
    fn an_unreadable_unit_names_its_column() {
        let e = for_columns(&[("a", Some("m")), ("b", Some("furlong"))])
            .err()
            .unwrap();
        assert_eq!(e.0, 1);
        assert!(e.1.contains("furlong"), "{}", e.1);
    }
}
