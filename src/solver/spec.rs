//! The static declaration of a solver: its parameters (kind, presence,
//! range) and its scalar outputs.

use crate::units::Dimension;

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
