//! The solver contract: the [`Solver`] trait, the static spec of parameters
//! and outputs, a case's inputs, its outcome and its error. The registry of
//! every solver lives beside the solvers ([`crate::solvers::REGISTRY`]);
//! nothing here imports a solver.
//!
//! A solver is declared once: its parameters ([`ParamSpec`]) and outputs
//! ([`OutputSpec`]) are static data, and everything user-facing — `casebook
//! solvers`, the README reference, matrix validation, the column headers of
//! `results.csv` — is generated from that one declaration.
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
pub use spec::{Bound, Group, OutputSpec, ParamKind, ParamSpec, Presence, Range, Value, same_text};
use std::fmt;

/// Text interned once per distinct value, for labels read or built at run
/// time (series labels read back from shards, qualified output column names)
/// where the solver contract holds `&'static str` (the solvers' own literals).
/// Each distinct text is allocated once for the life of the process.
pub fn intern(s: &str) -> &'static str {
    use std::collections::HashSet;
    use std::sync::{Mutex, OnceLock};
    static TABLE: OnceLock<Mutex<HashSet<&'static str>>> = OnceLock::new();
    let mut t = TABLE
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(&x) = t.get(s) {
        return x;
    }
    let x: &'static str = Box::leak(s.to_string().into_boxed_str());
    t.insert(x);
    x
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
    /// Rules over several parameters ("exactly one of `T`, `h`"); none by
    /// default.
    fn groups(&self) -> &'static [Group] {
        &[]
    }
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

/// A set of solvers, looked up by name (the registry is
/// [`crate::solvers::REGISTRY`]).
pub type Registry = [&'static dyn Solver];

impl fmt::Debug for dyn Solver {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Solver({})", self.name())
    }
}
