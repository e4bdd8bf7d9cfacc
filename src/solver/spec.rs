//! The declaration of a solver: its parameters (kind, presence, range) and
//! its scalar outputs. A built-in solver declares them as static data; a
//! solver declared at run time (a user's `*.solver.toml`) owns them. Text
//! in a declaration is therefore [`Text`]: borrowed from the binary for the
//! built-ins, owned for the rest, read the same way by every layer.

use crate::units::Dimension;
use std::borrow::Cow;

/// Text of a declaration: a literal of a built-in solver or a string read
/// from a user's declaration. Built-ins write `Text::Borrowed("…")`, which
/// a static can hold (a constructor, not a call, so nothing is dropped at
/// compile time).
pub type Text = Cow<'static, str>;

/// The literal of a built-in's declaration text, for checks at compile
/// time (text read at run time is never asked for).
pub const fn literal(t: &Text) -> &'static str {
    match t {
        Cow::Borrowed(s) => s,
        Cow::Owned(_) => panic!("not a literal"),
    }
}

/// The names a choice parameter accepts, in order (a value is an index).
#[derive(Debug, Clone)]
pub enum Choices {
    /// A built-in solver's list.
    Static(&'static [&'static str]),
    /// A list read from a declaration.
    Owned(Vec<String>),
}

impl Choices {
    pub fn len(&self) -> usize {
        match self {
            Choices::Static(c) => c.len(),
            Choices::Owned(c) => c.len(),
        }
    }
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Name `i`, if the list has one.
    pub fn get(&self, i: usize) -> Option<&str> {
        match self {
            Choices::Static(c) => c.get(i).copied(),
            Choices::Owned(c) => c.get(i).map(String::as_str),
        }
    }
    pub fn iter(&self) -> impl Iterator<Item = &str> {
        (0..self.len()).filter_map(|i| self.get(i))
    }
    /// The index of `name`.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.iter().position(|c| c == name)
    }
    /// The names joined by `sep`.
    pub fn join(&self, sep: &str) -> String {
        self.iter().collect::<Vec<_>>().join(sep)
    }
}

impl PartialEq for Choices {
    fn eq(&self, other: &Choices) -> bool {
        self.iter().eq(other.iter())
    }
}

/// What kind of value a parameter takes.
#[derive(Debug, Clone)]
pub enum ParamKind {
    /// A real number with a physical dimension; cells may carry a unit.
    Number(&'static Dimension),
    /// A whole number (dimensionless), e.g. a grid size.
    Integer,
    /// `true`/`false` (also accepted: `yes`/`no`, `1`/`0`).
    Bool,
    /// One of a fixed set of names, e.g. `method = spalding_chi`.
    Choice(Choices),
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

impl Value {
    /// The choice `name` of `names`, found when the spec is compiled: a
    /// default is written by name (`Value::choice(GAS_MODELS, "perfect")`),
    /// never by position, and a name not in the list fails the build.
    pub const fn choice(names: &[&str], name: &str) -> Value {
        let mut i = 0;
        while i < names.len() {
            if same_text(names[i], name) {
                return Value::Choice(i);
            }
            i += 1;
        }
        panic!("a default choice that is not in the parameter's list")
    }
}

/// Text equality, usable in constants (spec checks at compile time).
pub const fn same_text(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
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
#[derive(Debug, Clone)]
pub struct ParamSpec {
    pub name: Text,
    pub kind: ParamKind,
    pub presence: Presence,
    /// Valid range in SI units (numbers and integers only).
    pub range: Range,
    /// One sentence for `casebook solvers` and the README.
    pub doc: Text,
}

/// A rule over several optional parameters that no single parameter can
/// state, such as "exactly one of `k`, `T`, `tf_T`". A solver declares its
/// groups ([`crate::solver::Solver::groups`]); `casebook solvers` and the
/// README list them, and a test breaks each rule on the bundled cases and
/// expects a case error. The solver's `solve` says in its own words why a
/// case breaks one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// Exactly one of these is given.
    ExactlyOne(&'static [&'static str]),
    /// At least one of these is given (several may be, if they agree).
    AtLeastOne(&'static [&'static str]),
    /// All of these are given, or none.
    AllOrNone(&'static [&'static str]),
}

impl Group {
    /// The parameters the rule is about.
    pub fn names(&self) -> &'static [&'static str] {
        match *self {
            Group::ExactlyOne(n) | Group::AtLeastOne(n) | Group::AllOrNone(n) => n,
        }
    }

    /// Whether the rule holds, given which parameters a case gives.
    pub fn holds(&self, given: impl Fn(&str) -> bool) -> bool {
        let n = self.names().iter().filter(|p| given(p)).count();
        match self {
            Group::ExactlyOne(_) => n == 1,
            Group::AtLeastOne(_) => n >= 1,
            Group::AllOrNone(names) => n == 0 || n == names.len(),
        }
    }

    /// The rule in words, e.g. "exactly one of `k`, `T`, `tf_T`".
    pub fn describe(&self) -> String {
        let list = self
            .names()
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ");
        match self {
            Group::ExactlyOne(_) => format!("exactly one of {list}"),
            Group::AtLeastOne(_) => format!("at least one of {list}"),
            Group::AllOrNone(_) => format!("all or none of {list}"),
        }
    }
}

/// A scalar solver output: one results column.
#[derive(Debug, Clone)]
pub struct OutputSpec {
    pub name: Text,
    /// Unit the value is *reported* in, as accepted by [`crate::units`]
    /// (`-` for dimensionless). Solvers always return SI; the report converts.
    pub unit: Text,
    pub doc: Text,
}

#[cfg(test)]
mod tests {
    use super::Value;

    #[test]
    fn groups_hold_as_stated() {
        use super::Group;
        let one = Group::ExactlyOne(&["k", "T"]);
        assert!(one.holds(|n| n == "k"));
        assert!(!one.holds(|_| true));
        assert!(!one.holds(|_| false));
        let all = Group::AllOrNone(&["q", "CdS"]);
        assert!(all.holds(|_| true) && all.holds(|_| false));
        assert!(!all.holds(|n| n == "q"));
        let some = Group::AtLeastOne(&["tf_T", "t_f"]);
        assert!(some.holds(|_| true) && !some.holds(|_| false));
        assert_eq!(one.describe(), "exactly one of `k`, `T`");
    }

    #[test]
    fn choices_are_found_by_name() {
        const NAMES: &[&str] = &["equilibrium", "perfect"];
        assert_eq!(Value::choice(NAMES, "perfect"), Value::Choice(1));
        assert_eq!(Value::choice(NAMES, "equilibrium"), Value::Choice(0));
        let missing = std::panic::catch_unwind(|| Value::choice(NAMES, "perfec"));
        assert!(missing.is_err(), "a name not in the list is refused");
    }
}
