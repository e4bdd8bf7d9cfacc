//! The solver contract: the [`Solver`] trait, the static spec of parameters
//! and outputs, a case's inputs, its outcome and its error. The registry of
//! every solver lives beside the solvers ([`crate::solvers::REGISTRY`]);
//! nothing here imports a solver.
//!
//! A solver is declared once: its parameters ([`ParamSpec`]) and outputs
//! ([`OutputSpec`]), and everything user-facing — `casebook solvers`, the
//! README reference, matrix validation, the column headers of `results.csv`
//! — is generated from that one declaration. A built-in's declaration is
//! static data; a solver declared at run time (a formula header, a user's
//! `*.solver.toml`) owns its declaration, and the layers above hold either
//! through a [`SolverRef`].
//!
//! Values cross the boundary in SI (angles in radians); the matrix layer
//! converts from the user's units before a solver sees a number, and the report
//! layer converts outputs to their declared display unit.

mod error;
mod inputs;
mod outcome;
pub mod outputs;
mod spec;
pub mod testing;

pub use error::CaseError;
pub use inputs::Inputs;
pub use outcome::{Outcome, Series};
pub use spec::{
    Bound, Choices, Group, OutputSpec, ParamKind, ParamSpec, Presence, Range, Text, Value, literal,
    same_text,
};
use std::fmt;

/// A solver: a pure function from one case's inputs to its outputs.
///
/// Implementations must never panic or loop forever on any input that passed
/// the declared ranges: iteration limits and bracketing turn trouble into a
/// [`CaseError`].
pub trait Solver: Send + Sync {
    /// Registry name as written in the `solver` column, e.g. `parachute.linear`.
    fn name(&self) -> &str;
    /// One line saying what it computes and from which source.
    fn title(&self) -> &str;
    fn params(&self) -> &[ParamSpec];
    fn outputs(&self) -> &[OutputSpec];
    /// Rules over several parameters ("exactly one of `T`, `h`"); none by
    /// default.
    fn groups(&self) -> &[Group] {
        &[]
    }
    /// Names of the series ([`Series::name`]) this solver can return, for
    /// `# chart: … | series=NAME` (none by default).
    fn series(&self) -> &[Text] {
        &[]
    }
    /// Names of outputs reported in a temperature unit that are differences
    /// (intervals), not absolute temperatures: shown in °R, never °F, under
    /// `run --units us` (none by default).
    fn temperature_differences(&self) -> &[&str] {
        &[]
    }
    /// The human name of value `choice` of choice parameter `param`, for
    /// tables and legends (`sommer_short` → "Sommer & Short"); `None` shows
    /// the value as written.
    fn choice_label(&self, _param: &str, _choice: &str) -> Option<&str> {
        None
    }
    /// What identifies this solver's model beyond casebook's version, for
    /// the manifest (a user solver's declaration hash and command); `None`
    /// for a built-in, which the version identifies.
    fn provenance(&self) -> Option<Provenance> {
        None
    }
    /// Text the solver gathered while solving that belongs in the report
    /// folder of the matrix just solved (a user solver's workers' stderr),
    /// taken once; `None` when there is none.
    fn take_log(&self) -> Option<String> {
        None
    }
    fn solve(&self, inputs: &Inputs<'_>) -> Result<Outcome, CaseError>;
}

/// A set of solvers, looked up by name (the registry is
/// [`crate::solvers::REGISTRY`]).
pub type Registry = [&'static dyn Solver];

/// What the manifest records of a solver declared outside casebook.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Provenance {
    /// The declaration file, as given.
    pub declaration: String,
    /// SHA-256 of the declaration file's bytes.
    pub sha256: String,
    /// The command, as declared.
    pub command: Vec<String>,
}

/// A solver as the layers above hold it: a built-in (static) or one
/// declared at run time (shared). Cloning is cheap; it derefs to the solver.
#[derive(Clone)]
pub struct SolverRef(Held);

#[derive(Clone)]
enum Held {
    Builtin(&'static dyn Solver),
    Declared(std::sync::Arc<dyn Solver>),
}

impl SolverRef {
    /// A built-in solver.
    pub const fn builtin(s: &'static dyn Solver) -> SolverRef {
        SolverRef(Held::Builtin(s))
    }
    /// A solver declared at run time.
    pub fn declared(s: std::sync::Arc<dyn Solver>) -> SolverRef {
        SolverRef(Held::Declared(s))
    }
    /// Whether two handles hold the same solver.
    pub fn same(&self, other: &SolverRef) -> bool {
        std::ptr::addr_eq(&**self as *const dyn Solver, &**other as *const dyn Solver)
    }
}

impl std::ops::Deref for SolverRef {
    type Target = dyn Solver;
    fn deref(&self) -> &(dyn Solver + 'static) {
        match &self.0 {
            Held::Builtin(s) => *s,
            Held::Declared(s) => &**s,
        }
    }
}

impl fmt::Debug for SolverRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Solver({})", self.name())
    }
}

impl fmt::Debug for dyn Solver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Solver({})", self.name())
    }
}
