//! Helpers for solver tests: run a solver on named values (declared defaults
//! applied, as the matrix layer does) and read its outputs by name.

use super::{CaseError, Inputs, Outcome, Presence, Solver, Value};

/// Solve with the named parameter values; unnamed parameters take their
/// default, or stay empty.
pub fn solve_named(solver: &dyn Solver, pairs: &[(&str, Value)]) -> Result<Outcome, CaseError> {
    let specs = solver.params();
    let values: Vec<Option<Value>> = specs
        .iter()
        .map(|p| {
            pairs
                .iter()
                .find(|(n, _)| *n == p.name)
                .map(|(_, v)| *v)
                .or(match p.presence {
                    Presence::Default(v) => Some(v),
                    _ => None,
                })
        })
        .collect();
    solver.solve(&Inputs {
        case: "test",
        specs,
        values: &values,
    })
}

/// The named output of an outcome (SI), `None` when it does not apply.
pub fn output(solver: &dyn Solver, o: &Outcome, name: &str) -> Option<f64> {
    let k = solver
        .outputs()
        .iter()
        .position(|s| s.name == name)
        .unwrap_or_else(|| panic!("{} has no output `{name}`", solver.name()));
    o.values[k]
}
