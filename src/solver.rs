//! The [`Solver`] trait and the registry of every solver casebook knows.
//!
//! A solver is declared once: its parameters ([`ParamSpec`]) and outputs
//! ([`OutputSpec`]) are static data, and everything user-facing — `casebook
//! solvers`, the README reference, matrix validation, the column headers of
//! `results.csv` — is generated from that one declaration.
//!
//! Values cross the boundary in SI (angles in radians); the matrix layer
//! converts from the user's units before a solver sees a number, and the report
//! layer converts outputs to their declared display unit.

use crate::units::Dimension;
use std::fmt;

/// What kind of value a parameter takes.
#[derive(Debug, Clone, Copy)]
pub enum ParamKind {
    /// A real number with a physical dimension; cells may carry a unit.
    Number(&'static Dimension),
    /// A whole number (dimensionless), e.g. a grid size.
    Integer,
    /// `true`/`false` (also accepted: `yes`/`no`, `1`/`0`).
    Bool,
    /// One of a fixed set of names, e.g. `method = spalding_chi`.
    Choice(&'static [&'static str]),
}

/// A parameter value after parsing and unit conversion (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    Number(f64),
    Integer(i64),
    Bool(bool),
    /// Index into the parameter's [`ParamKind::Choice`] list.
    Choice(usize),
}

/// Whether a parameter must be given, and what an empty cell means.
#[derive(Debug, Clone, Copy)]
pub enum Presence {
    /// An empty cell (or a missing column) takes this value.
    Default(Value),
    /// May be left empty; the solver decides what absence means (alternatives
    /// such as "`tf_T` or all of `t_f`, `k`, `m1`, `m2`" are checked in `solve`).
    Optional,
    /// Must be given on every row.
    Required,
}

/// One end of a valid range, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    Unbounded,
    Inclusive(f64),
    Exclusive(f64),
}

/// The valid range of a numeric parameter (SI units).
#[derive(Debug, Clone, Copy)]
pub struct Range {
    pub min: Bound,
    pub max: Bound,
}

impl Range {
    pub const ANY: Range = Range {
        min: Bound::Unbounded,
        max: Bound::Unbounded,
    };
    pub const POSITIVE: Range = Range {
        min: Bound::Exclusive(0.0),
        max: Bound::Unbounded,
    };
    pub const NON_NEGATIVE: Range = Range {
        min: Bound::Inclusive(0.0),
        max: Bound::Unbounded,
    };

    /// Whether `v` lies in the range (NaN never does).
    pub fn contains(&self, v: f64) -> bool {
        let lo = match self.min {
            Bound::Unbounded => !v.is_nan(),
            Bound::Inclusive(m) => v >= m,
            Bound::Exclusive(m) => v > m,
        };
        let hi = match self.max {
            Bound::Unbounded => !v.is_nan(),
            Bound::Inclusive(m) => v <= m,
            Bound::Exclusive(m) => v < m,
        };
        lo && hi
    }
}

/// A solver input: one matrix column.
#[derive(Debug, Clone, Copy)]
pub struct ParamSpec {
    pub name: &'static str,
    pub kind: ParamKind,
    pub presence: Presence,
    /// Valid range in SI units (numbers and integers only).
    pub range: Range,
    /// One sentence for `casebook solvers` and the README.
    pub doc: &'static str,
}

/// A scalar solver output: one results column.
#[derive(Debug, Clone, Copy)]
pub struct OutputSpec {
    pub name: &'static str,
    /// Unit the value is *reported* in, as accepted by [`crate::units`]
    /// (`-` for dimensionless). Solvers always return SI; the report converts.
    pub unit: &'static str,
    pub doc: &'static str,
}

/// The resolved inputs of one case, aligned with [`Solver::params`].
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    pub specs: &'static [ParamSpec],
    pub values: &'a [Option<Value>],
}

impl Inputs<'_> {
    fn index(&self, name: &str) -> usize {
        self.specs
            .iter()
            .position(|p| p.name == name)
            .unwrap_or_else(|| panic!("solver asked for undeclared parameter `{name}`"))
    }

    /// The value of a numeric parameter (SI), or `None` when left empty.
    pub fn number(&self, name: &str) -> Option<f64> {
        match self.values[self.index(name)] {
            Some(Value::Number(v)) => Some(v),
            Some(Value::Integer(v)) => Some(v as f64),
            _ => None,
        }
    }

    /// The value of an integer parameter, or `None` when left empty.
    pub fn integer(&self, name: &str) -> Option<i64> {
        match self.values[self.index(name)] {
            Some(Value::Integer(v)) => Some(v),
            _ => None,
        }
    }

    /// The value of a boolean parameter, or `None` when left empty.
    pub fn boolean(&self, name: &str) -> Option<bool> {
        match self.values[self.index(name)] {
            Some(Value::Bool(v)) => Some(v),
            _ => None,
        }
    }

    /// The chosen name of a choice parameter, or `None` when left empty.
    pub fn choice(&self, name: &str) -> Option<&'static str> {
        let i = self.index(name);
        match (self.values[i], self.specs[i].kind) {
            (Some(Value::Choice(c)), ParamKind::Choice(names)) => names.get(c).copied(),
            _ => None,
        }
    }

    /// A numeric parameter that must be finite when given. The matrix layer
    /// already turns NaN/inf cells into case errors; this keeps the same
    /// guarantee for library callers that build [`Inputs`] themselves.
    pub fn finite(&self, name: &str) -> Result<Option<f64>, CaseError> {
        match self.number(name) {
            Some(v) if !v.is_finite() => Err(CaseError::new(format!(
                "`{name}` must be a finite number (got {v})"
            ))),
            other => Ok(other),
        }
    }

    /// A numeric parameter that the solver needs in this case (finite).
    pub fn require(&self, name: &str) -> Result<f64, CaseError> {
        self.finite(name)?
            .ok_or_else(|| CaseError::new(format!("missing required value `{name}`")))
    }
}

/// A named (x, y) series a solver returns for charts, e.g. a force history.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: &'static str,
    pub x_label: &'static str,
    pub y_label: &'static str,
    pub points: Vec<(f64, f64)>,
}

/// What a successful case produces.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Outcome {
    /// Aligned with [`Solver::outputs`]; `None` where an output does not apply
    /// to this case (e.g. `F_max` without `q` and `CdS`). SI units.
    pub values: Vec<Option<f64>>,
    pub series: Vec<Series>,
}

/// Why one case failed. The row is kept with `status=error` and this message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct CaseError {
    pub message: String,
}

impl CaseError {
    pub fn new(message: impl Into<String>) -> Self {
        CaseError {
            message: message.into(),
        }
    }

    /// A case error carrying another error's message (a model's typed error,
    /// say): `result.map_err(CaseError::of)`.
    pub fn of(e: impl std::fmt::Display) -> Self {
        CaseError::new(e.to_string())
    }
}

/// A solver: a pure function from one case's inputs to its outputs.
///
/// Implementations must never panic or loop forever on any input that passed
/// the declared ranges: iteration limits and bracketing turn trouble into a
/// [`CaseError`].
pub trait Solver: Send + Sync {
    /// Registry name as written in the `solver` column, e.g. `parachute.linear`.
    fn name(&self) -> &'static str;
    /// One line saying what it computes and from which source.
    fn title(&self) -> &'static str;
    fn params(&self) -> &'static [ParamSpec];
    fn outputs(&self) -> &'static [OutputSpec];
    /// Names of the series ([`Series::name`]) this solver can return, for
    /// `# chart: … | series=NAME` (none by default).
    fn series(&self) -> &'static [&'static str] {
        &[]
    }
    /// Names of outputs reported in a temperature unit that are differences
    /// (intervals), not absolute temperatures: shown in °R, never °F, under
    /// `run --units us` (none by default).
    fn temperature_differences(&self) -> &'static [&'static str] {
        &[]
    }
    /// The human name of value `choice` of choice parameter `param`, for
    /// tables and legends (`sommer_short` → "Sommer & Short"); `None` shows
    /// the value as written.
    fn choice_label(&self, _param: &str, _choice: &str) -> Option<&'static str> {
        None
    }
    fn solve(&self, inputs: &Inputs<'_>) -> Result<Outcome, CaseError>;
}

impl fmt::Debug for dyn Solver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Solver({})", self.name())
    }
}

/// Every solver, in the order `casebook solvers` lists them.
pub fn registry() -> &'static [&'static dyn Solver] {
    crate::solvers::ALL
}

/// Look a solver up by its registry name.
pub fn find(name: &str) -> Option<&'static dyn Solver> {
    registry().iter().copied().find(|s| s.name() == name)
}

/// Helpers for solver tests: run a solver on named values (declared defaults
/// applied, as the matrix layer does) and read its outputs by name.
pub mod testing {
    use super::*;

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
}
