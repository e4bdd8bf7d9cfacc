//! One case's resolved inputs, read by parameter name.

use super::error::CaseError;
use super::spec::{ParamKind, ParamSpec, Value};

/// The resolved inputs of one case, aligned with [`Solver::params`](super::Solver::params).
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    /// The case's id (a solver outside casebook is told which case it
    /// solves; the built-ins ignore it).
    pub case: &'a str,
    pub specs: &'a [ParamSpec],
    pub values: &'a [Option<Value>],
}

impl<'a> Inputs<'a> {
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
    pub fn choice(&self, name: &str) -> Option<&'a str> {
        let i = self.index(name);
        let specs: &'a [ParamSpec] = self.specs;
        match (self.values[i], &specs[i].kind) {
            (Some(Value::Choice(c)), ParamKind::Choice(names)) => names.get(c),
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
