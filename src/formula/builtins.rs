//! The built-in constants and functions, one row each, with the dimension
//! rule each follows. Adding a function is adding a row here and an arm in
//! [`Func::apply1`] or [`Func::apply2`].
//!
//! The rules are those of quantity calculus as Pint and uom enforce them
//! (Pint: `DimensionalityError` for `exp` of a length; uom: `sqrt` defined
//! only where every exponent is even), with one casebook particular: angle is
//! a base dimension (see [`crate::units`]), so `sin` accepts an angle as well
//! as a plain number, and the inverse functions return an angle, which a
//! `[deg]` column can then hold. Strip an angle with `/ 1 [rad]`.

use crate::physics::constants::{STANDARD_GRAVITY, STEFAN_BOLTZMANN};
use crate::units::dims;

/// A named constant: its SI value and dimension.
pub(super) struct Constant {
    pub name: &'static str,
    pub value: f64,
    pub exps: [i8; 5],
}

/// The constants a formula may name. A scope cannot declare these names.
pub(super) const CONSTANTS: &[Constant] = &[
    Constant {
        name: "pi",
        value: std::f64::consts::PI,
        exps: [0; 5],
    },
    Constant {
        name: "e",
        value: std::f64::consts::E,
        exps: [0; 5],
    },
    // Standard gravity, m/s² (CGPM 1901, exact).
    Constant {
        name: "g0",
        value: STANDARD_GRAVITY,
        exps: dims::ACCELERATION.exps,
    },
    // Stefan–Boltzmann, W m⁻² K⁻⁴ = kg s⁻³ K⁻⁴.
    Constant {
        name: "sigma",
        value: STEFAN_BOLTZMANN,
        exps: [0, 1, -3, -4, 0],
    },
];

pub(super) fn constant(name: &str) -> Option<&'static Constant> {
    CONSTANTS.iter().find(|c| c.name == name)
}

/// A built-in function, as evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Func {
    Sqrt,
    Cbrt,
    Exp,
    Ln,
    Log10,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Abs,
    Floor,
    Ceil,
    Min,
    Max,
    Hypot,
    Atan2,
}

impl Func {
    /// A one-argument function. (Two-argument ones are never called here.)
    #[inline]
    pub(super) fn apply1(self, x: f64) -> f64 {
        match self {
            Func::Sqrt => x.sqrt(),
            Func::Cbrt => x.cbrt(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Log10 => x.log10(),
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
            Func::Sinh => x.sinh(),
            Func::Cosh => x.cosh(),
            Func::Tanh => x.tanh(),
            Func::Abs => x.abs(),
            Func::Floor => x.floor(),
            Func::Ceil => x.ceil(),
            Func::Min | Func::Max | Func::Hypot | Func::Atan2 => f64::NAN,
        }
    }

    /// A two-argument function (`min` and `max` of more arguments are folded
    /// pairwise, left to right).
    #[inline]
    pub(super) fn apply2(self, a: f64, b: f64) -> f64 {
        match self {
            Func::Min => min_nan(a, b),
            Func::Max => max_nan(a, b),
            Func::Hypot => a.hypot(b),
            Func::Atan2 => a.atan2(b),
            _ => f64::NAN,
        }
    }
}

/// The smaller of `a` and `b`, NaN if either is NaN. `f64::min` returns the
/// other argument when one is NaN (IEEE minNum), which would hide a failed
/// input behind a plausible number; a NaN here reaches the caller instead.
#[inline]
fn min_nan(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else if b <= a {
        b
    } else {
        f64::NAN
    }
}

/// The larger of `a` and `b`, NaN if either is NaN (see [`min_nan`]).
#[inline]
fn max_nan(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else if b >= a {
        b
    } else {
        f64::NAN
    }
}

/// How many arguments a function takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Arity {
    Exactly(usize),
    AtLeast(usize),
}

/// The dimension rule of a function.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Rule {
    /// Argument and result dimensionless (`exp`, `ln`, `sinh`, …): the
    /// series `1 + x + x²/2 + …` only adds up if `x` has no dimension.
    Dimensionless,
    /// Argument an angle or dimensionless, result dimensionless (`sin`).
    OfAngle,
    /// Argument dimensionless, result an angle (`asin`).
    ToAngle,
    /// Result has the argument's dimension (`abs`).
    Keep,
    /// Argument dimensionless, result too, because the result depends on the
    /// unit (`floor(1.5 m)` is 1 m but `floor(150 cm)` is 1.5 m).
    UnitDependent,
    /// The n-th root: every exponent must divide by n (`sqrt`, `cbrt`).
    Root(i8),
    /// All arguments of one dimension, the result too (`min`, `hypot`).
    Same,
    /// Both arguments of one dimension, the result an angle (`atan2`).
    SameToAngle,
}

pub(super) struct Builtin {
    pub name: &'static str,
    pub func: Func,
    pub arity: Arity,
    pub rule: Rule,
}

const fn row(name: &'static str, func: Func, arity: Arity, rule: Rule) -> Builtin {
    Builtin {
        name,
        func,
        arity,
        rule,
    }
}

use Arity::{AtLeast, Exactly};

/// Every function but `if`, which is special (its condition is a comparison
/// and only the chosen branch is evaluated).
pub(super) const FUNCTIONS: &[Builtin] = &[
    row("sqrt", Func::Sqrt, Exactly(1), Rule::Root(2)),
    row("cbrt", Func::Cbrt, Exactly(1), Rule::Root(3)),
    row("exp", Func::Exp, Exactly(1), Rule::Dimensionless),
    row("ln", Func::Ln, Exactly(1), Rule::Dimensionless),
    row("log10", Func::Log10, Exactly(1), Rule::Dimensionless),
    row("sin", Func::Sin, Exactly(1), Rule::OfAngle),
    row("cos", Func::Cos, Exactly(1), Rule::OfAngle),
    row("tan", Func::Tan, Exactly(1), Rule::OfAngle),
    row("asin", Func::Asin, Exactly(1), Rule::ToAngle),
    row("acos", Func::Acos, Exactly(1), Rule::ToAngle),
    row("atan", Func::Atan, Exactly(1), Rule::ToAngle),
    row("atan2", Func::Atan2, Exactly(2), Rule::SameToAngle),
    row("sinh", Func::Sinh, Exactly(1), Rule::Dimensionless),
    row("cosh", Func::Cosh, Exactly(1), Rule::Dimensionless),
    row("tanh", Func::Tanh, Exactly(1), Rule::Dimensionless),
    row("abs", Func::Abs, Exactly(1), Rule::Keep),
    row("floor", Func::Floor, Exactly(1), Rule::UnitDependent),
    row("ceil", Func::Ceil, Exactly(1), Rule::UnitDependent),
    row("min", Func::Min, AtLeast(2), Rule::Same),
    row("max", Func::Max, AtLeast(2), Rule::Same),
    row("hypot", Func::Hypot, Exactly(2), Rule::Same),
];

pub(super) fn function(name: &str) -> Option<&'static Builtin> {
    FUNCTIONS.iter().find(|f| f.name == name)
}

/// Every function name, `if` included, for suggestions.
pub(super) fn function_names() -> impl Iterator<Item = &'static str> + Clone {
    FUNCTIONS
        .iter()
        .map(|f| f.name)
        .chain(std::iter::once("if"))
}
