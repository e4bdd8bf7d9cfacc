//! The formula language of `# let:` and `# check:`: arithmetic on quantities
//! with units, checked for dimensions once, when the formula is compiled, and
//! evaluated per case without allocation.
//!
//! ```text
//! 2.5 * q * CdS                          names are the scope's (SI values)
//! m * g0 + 1300 [lbf]                    a number with a [unit] is converted to SI
//! sqrt(k / m) * t_f                      functions: see below
//! if(T > 1000 [degF], 1, 0)              the condition is a comparison
//! sigma * eps * T^4                      constants: pi, e, g0, sigma
//! ```
//!
//! * Numbers: `1`, `2.5`, `.5`, `1e-3`. A bracketed unit right after a
//!   number (`9.81 [m/s^2]`, `[-]` for none) is parsed by
//!   [`crate::units::parse`] and the value is converted to SI.
//! * Names: `[A-Za-z_][A-Za-z0-9_]*`, the [`Scope`]'s names and the
//!   constants `pi`, `e`, `g0` (standard gravity, m/s²) and `sigma`
//!   (Stefan–Boltzmann, W m⁻² K⁻⁴, from [`crate::physics::constants`]).
//! * Operators, loosest first: `+ -`; `* /`; unary `- +`; `^`. The first two
//!   are left-associative; **`^` is right-associative and binds tighter than
//!   unary minus**: `-x^2` is `-(x^2)`, `2^3^2` is 512, as in mathematics.
//!   Excel differs on both (`=-2^2` is 4, `=2^3^2` is 64; Microsoft,
//!   "Calculation operators and precedence in Excel").
//! * Comparisons `< <= > >= == !=` only as the condition of
//!   `if(COND, A, B)` (which evaluates only the branch chosen; a NaN makes
//!   every comparison false but `!=`), and, without `==`/`!=`, at the top of
//!   a requirement ([`compile_comparison`]).
//! * Functions: `sqrt cbrt exp ln log10 sin cos tan asin acos atan atan2
//!   sinh cosh tanh abs floor ceil min max hypot`; `min` and `max` take two
//!   or more arguments and propagate NaN.
//!
//! # Dimensions
//!
//! Checked when compiling, never per evaluation (as Pint and uom do):
//! `+ -`, comparisons, the branches of `if` and the arguments of `min max
//! hypot atan2` need one dimension; `exp ln log10 sinh cosh tanh` a
//! dimensionless argument; `sin cos tan` an angle or a plain number (angle is
//! a base dimension in casebook, see [`crate::units`]); `asin acos atan
//! atan2` give an angle; `sqrt` halves the exponents and `cbrt` divides them
//! by three (refused when they do not divide); `abs` keeps the dimension;
//! `floor` and `ceil` need a dimensionless argument, because their result
//! depends on the unit (`floor` of 1.5 m is 1 m, of the same 150 cm it is
//! 1.5 m). `x^p` with a dimensional `x` needs a constant `p` that makes the
//! exponents whole (`A^0.5` of an area is a length; of a length it is an
//! error). A temperature with an offset (`100 [degF]`) may stand alone or be
//! compared, never take part in arithmetic (see `check`).
//!
//! # Evaluation
//!
//! [`Compiled::eval`] takes the slot values in SI, indexed by [`Slot`], and
//! returns the SI value. NaN and infinities are returned as they come; the
//! caller decides what a non-finite value means for a case.
//!
//! ```
//! use casebook::formula::{Scope, compile};
//! let mut scope = Scope::new();
//! let m = scope.add("m", [0, 1, 0, 0, 0]).unwrap();
//! let f = compile("m * g0 + 1 [lbf]", &scope).unwrap();
//! assert_eq!(f.dimension(), [1, 1, -2, 0, 0]);
//! let mut slots = vec![0.0; scope.len()];
//! slots[m.index()] = 2.0;
//! assert!((f.eval(&slots) - (2.0 * 9.80665 + 4.4482216152605)).abs() < 1e-12);
//! ```

mod builtins;
mod check;
mod compile;
mod error;
mod eval;
mod lexer;
mod parser;

pub use error::FormulaError;
pub use parser::CmpOp;

use crate::units::{self, Conversion};
use check::{Checker, an};
use error::quantity;
use std::collections::HashMap;

/// The longest formula text accepted, in bytes. It bounds the tokens, the
/// tree and the instructions a formula can ask for.
pub const MAX_CHARS: usize = 4096;

/// Where a name's value sits in the slice given to [`Compiled::eval`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Slot(u32);

impl Slot {
    /// The index into the values slice.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Why a name cannot join a [`Scope`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ScopeError {
    #[error("`{0}` is declared twice")]
    Duplicate(String),
    #[error("`{0}` is a built-in constant of formulas; rename the column")]
    Reserved(String),
    #[error(
        "`{0}` cannot be used in a formula: a name is a letter or `_` followed by letters, digits or `_`"
    )]
    NotAName(String),
}

/// The names a formula may use, each with its dimension and its slot. The
/// caller builds it once per matrix (columns, earlier `let`s, solver outputs)
/// and fills a values slice in the same order per case.
///
/// A name may equal a function name (`min`): a call is told apart by its
/// parenthesis. It may not equal a constant (`pi`, `e`, `g0`, `sigma`),
/// which would otherwise change meaning silently.
#[derive(Debug, Clone, Default)]
pub struct Scope {
    names: Vec<(String, [i8; 5])>,
    index: HashMap<String, Slot>,
}

impl Scope {
    pub fn new() -> Self {
        Scope::default()
    }

    /// Declare `name` with dimension `exps`; its slot is the next index.
    pub fn add(&mut self, name: &str, exps: [i8; 5]) -> Result<Slot, ScopeError> {
        if !is_name(name) {
            return Err(ScopeError::NotAName(name.to_string()));
        }
        if builtins::constant(name).is_some() {
            return Err(ScopeError::Reserved(name.to_string()));
        }
        if self.index.contains_key(name) {
            return Err(ScopeError::Duplicate(name.to_string()));
        }
        let slot = Slot(u32::try_from(self.names.len()).expect("fewer than 2^32 names"));
        self.names.push((name.to_string(), exps));
        self.index.insert(name.to_string(), slot);
        Ok(slot)
    }

    /// The slot and dimension of `name`.
    pub fn get(&self, name: &str) -> Option<(Slot, [i8; 5])> {
        self.index.get(name).map(|&s| (s, self.names[s.index()].1))
    }

    /// The number of names (the length of the values slice).
    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// The names in slot order.
    pub fn names(&self) -> impl Iterator<Item = &str> + Clone {
        self.names.iter().map(|(n, _)| n.as_str())
    }
}

/// Whether `s` is a name formulas can use: a letter or `_`, then letters,
/// digits or `_`.
pub fn is_name(s: &str) -> bool {
    let mut b = s.bytes();
    b.next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == b'_')
        && b.all(|c| c.is_ascii_alphanumeric() || c == b'_')
}

/// A compiled formula: instructions, the dimension of its value, and the
/// slots it reads. Plain data: `Send + Sync`, evaluated from any thread.
#[derive(Debug, Clone, PartialEq)]
pub struct Compiled {
    ops: Vec<eval::Op>,
    dimension: [i8; 5],
    slots: Vec<Slot>,
    /// One more than the highest slot read (0 if none).
    needs: usize,
    /// The bytes of the formula text the expression covers.
    span: (usize, usize),
}

impl Compiled {
    /// The dimension exponents of the value (L, M, T, Θ, angle).
    pub fn dimension(&self) -> [i8; 5] {
        self.dimension
    }

    /// The bytes `(start, end)` of the formula text this expression covers
    /// (one side of a requirement, for a [`Comparison`]).
    pub fn span(&self) -> (usize, usize) {
        self.span
    }

    /// The slots the formula reads, ascending and without repeats (for
    /// ordering `let`s by their dependencies).
    pub fn slots(&self) -> &[Slot] {
        &self.slots
    }

    /// The value for the slot values `slots` (SI), in SI.
    ///
    /// # Panics
    ///
    /// If `slots` is shorter than one past the highest slot the formula reads.
    #[inline]
    pub fn eval(&self, slots: &[f64]) -> f64 {
        assert!(
            slots.len() >= self.needs,
            "formula reads slot {} of {} values",
            self.needs - 1,
            slots.len()
        );
        eval::run(&self.ops, slots)
    }
}

/// `A OP B`: a requirement, both sides compiled and of one dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    pub lhs: Compiled,
    pub op: CmpOp,
    pub rhs: Compiled,
}

impl Comparison {
    /// Whether the requirement holds for these slot values (false when
    /// either side is NaN).
    pub fn holds(&self, slots: &[f64]) -> bool {
        self.op.holds(self.lhs.eval(slots), self.rhs.eval(slots))
    }
}

/// Compile a formula against `scope`.
pub fn compile(text: &str, scope: &Scope) -> Result<Compiled, FormulaError> {
    let tokens = tokens(text)?;
    let expr = parser::parse_expr(&tokens)?;
    let checked = Checker {
        scope,
        statistics: None,
    }
    .check(&expr, true)?;
    finish(&checked.node, checked.exps, expr.span)
}

/// Compile a requirement `A OP B`, OP one of `< <= > >=`, with A and B of
/// one dimension. `==` and `!=` are refused: computed values are rarely
/// exactly equal, and a requirement that passes by rounding luck is worse
/// than none.
pub fn compile_comparison(text: &str, scope: &Scope) -> Result<Comparison, FormulaError> {
    compile_requirement(text, scope, false).map(|r| r.comparison)
}

/// A statistic of a column over the samples of one row at one sweep point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Statistic {
    /// `pNN`: the quantile at probability `0.NN…` (`p99865` = 0.99865), as
    /// `# design:` writes it.
    Percentile(f64),
    Mean,
    /// The sample standard deviation (n − 1).
    Sd,
    Min,
    Max,
}

impl Statistic {
    /// The statistic a call `name(…)` with `args` arguments stands for:
    /// `mean`, `sd`, `pNN` (two digits or more) with one argument, and `min`,
    /// `max` with exactly one (with two or more they are the functions).
    pub fn named(name: &str, args: usize) -> Option<Statistic> {
        if args != 1 {
            return None;
        }
        match name {
            "mean" => Some(Statistic::Mean),
            "sd" => Some(Statistic::Sd),
            "min" => Some(Statistic::Min),
            "max" => Some(Statistic::Max),
            _ => percentile_label(name).map(Statistic::Percentile),
        }
    }
}

/// The probability of a percentile label `pNN…`: the digits after `p` read
/// with the decimal point after the second (`p05` = 0.05, `p99865` =
/// 0.99865); `None` unless there are two digits or more and the value lies
/// strictly between 0 and 1.
pub fn percentile_label(label: &str) -> Option<f64> {
    let digits = label.strip_prefix('p')?;
    if digits.len() < 2 || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let p: f64 = format!("0.{digits}").parse().ok()?;
    (p > 0.0 && p < 1.0).then_some(p)
}

/// One statistic a requirement reads: of the values of `column` over a
/// row's samples, placed in the values slice at `scope.len() + k` for the
/// `k`-th entry of [`Requirement::statistics`].
#[derive(Debug, Clone, PartialEq)]
pub struct StatRef {
    pub statistic: Statistic,
    pub column: Slot,
    /// As written, e.g. `p99865(F_max)`.
    pub label: String,
    /// The bytes of the call in the requirement's text.
    pub span: (usize, usize),
}

/// A requirement and the statistics it reads (none unless compiled with
/// statistics allowed).
#[derive(Debug, Clone, PartialEq)]
pub struct Requirement {
    pub comparison: Comparison,
    pub statistics: Vec<StatRef>,
}

/// Compile a requirement `A OP B` ([`compile_comparison`]); with
/// `statistics`, calls such as `p99(F_max)` or `mean(x)` of a scope name are
/// allowed and given the slots after the scope's.
pub fn compile_requirement(
    text: &str,
    scope: &Scope,
    statistics: bool,
) -> Result<Requirement, FormulaError> {
    let tokens = tokens(text)?;
    let expr = parser::parse_comparison(&tokens)?;
    let parser::Kind::Compare {
        op,
        op_span,
        lhs,
        rhs,
    } = &expr.kind
    else {
        return Err(
            FormulaError::new(expr.span, "a requirement compares two values")
                .help("write `A < B`, `A <= B`, `A > B` or `A >= B`, e.g. `F_max <= 1300 [lbf]`"),
        );
    };
    if matches!(op, CmpOp::Eq | CmpOp::Ne) {
        return Err(FormulaError::new(
            *op_span,
            format!("a requirement cannot use `{}`", op.symbol()),
        )
        .help("use <, <=, > or >=; for equality within a tolerance, `abs(a - b) <= 1e-6 [m]`"));
    }
    let collected = std::cell::RefCell::new(Vec::new());
    let checker = Checker {
        scope,
        statistics: statistics.then_some(&collected),
    };
    let (l, r) = checker.compared(lhs, rhs, *op, expr.span)?;
    Ok(Requirement {
        comparison: Comparison {
            lhs: finish(&l.node, l.exps, lhs.span)?,
            op: *op,
            rhs: finish(&r.node, r.exps, rhs.span)?,
        },
        statistics: collected.into_inner(),
    })
}

/// The conversion from a formula's SI value to the unit declared for its
/// column (`[-]`: dimensionless), or an error naming both dimensions. A lone
/// `degC`/`degF` is an absolute temperature (affine); a column of
/// temperature differences is declared in `K` or `degR`.
pub fn check_declared(compiled: &Compiled, unit_text: &str) -> Result<Conversion, FormulaError> {
    let unit = unit_text.trim();
    let dimension = compiled.dimension;
    if unit.is_empty() {
        return Err(FormulaError::new(
            compiled.span,
            format!(
                "the column has no unit, and the expression is {}",
                an(&quantity(dimension))
            ),
        )
        .help(format!(
            "declare the unit in brackets: `[{}]`",
            units::si_symbol(dimension)
        )));
    }
    let (exps, conv) = units::parse(unit).map_err(|e| {
        let err = FormulaError::new(compiled.span, format!("the column's unit `[{unit}]`: {e}"));
        match e.did_you_mean() {
            hint if hint.is_empty() => err,
            hint => err.help(hint.trim_end()),
        }
    })?;
    if exps != dimension {
        let accepted = match units::dims::by_exps(dimension) {
            Some(d) => d.common_units.join(", "),
            None => units::si_symbol(dimension),
        };
        return Err(FormulaError::new(
            compiled.span,
            format!(
                "the expression is {} but the column is declared in {unit} ({})",
                an(&quantity(dimension)),
                units::describe(exps)
            ),
        )
        .help(format!("declare the column in a unit such as {accepted}")));
    }
    Ok(conv)
}

fn tokens(text: &str) -> Result<Vec<lexer::Token>, FormulaError> {
    if text.len() > MAX_CHARS {
        return Err(FormulaError::new(
            (MAX_CHARS, text.len()),
            format!("a formula may have at most {MAX_CHARS} bytes"),
        )
        .help("split it into several `let` formulas"));
    }
    lexer::lex(text)
}

fn finish(
    node: &check::Node,
    dimension: [i8; 5],
    span: (usize, usize),
) -> Result<Compiled, FormulaError> {
    let code = compile::generate(node);
    if code.max_depth > eval::MAX_STACK {
        return Err(FormulaError::new(
            span,
            format!(
                "the formula needs a stack of {} values, more than the {} allowed",
                code.max_depth,
                eval::MAX_STACK
            ),
        )
        .help("nest less on the right: `a+(b+(c+…))` needs one value per level, `a+b+c+…` two"));
    }
    let mut slots: Vec<Slot> = code
        .ops
        .iter()
        .filter_map(|op| match op {
            eval::Op::Load(s) => Some(Slot(*s)),
            _ => None,
        })
        .collect();
    slots.sort_unstable();
    slots.dedup();
    let needs = slots.last().map_or(0, |s| s.index() + 1);
    Ok(Compiled {
        ops: code.ops,
        dimension,
        slots,
        needs,
        span,
    })
}

#[cfg(test)]
mod tests;
