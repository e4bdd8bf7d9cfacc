//! The solvers, and their registry. Each family lives in its own folder;
//! [`REGISTRY`] lists every solver casebook knows, and the matrix parser,
//! `casebook solvers` and the README reference read it.

pub mod atmosphere;
pub mod boom;
pub mod formula;
pub mod gas;
pub mod heating;
pub mod parachute;
pub mod shock;
pub mod user;

use crate::solver::{Registry, Solver, SolverRef};

/// Every registered solver, in the order `casebook solvers` lists them.
pub static REGISTRY: &Registry = &[
    &parachute::linear::LinearSolver,
    &parachute::two_body::TwoBodySolver,
    &atmosphere::us1976::Us1976Solver,
    &boom::solar::SolarSolver,
    &heating::flat_plate::FlatPlateSolver,
    &heating::glide::GlideSolver,
    &gas::equilibrium_air::EquilibriumAirSolver,
    &shock::oblique::ObliqueShockSolver,
];

/// Every solver, in the order `casebook solvers` lists them.
pub fn registry() -> &'static Registry {
    REGISTRY
}

/// Look a solver up by its registry name.
pub fn find(name: &str) -> Option<&'static dyn Solver> {
    REGISTRY.iter().copied().find(|s| s.name() == name)
}

/// The solvers a run knows: the built-ins, then the solvers declared for
/// this run (a user's `*.solver.toml`), which may not share a built-in's
/// name. The matrix parser resolves the `solver` column against it.
#[derive(Debug, Clone)]
pub struct Catalogue {
    declared: Vec<SolverRef>,
}

impl Catalogue {
    /// The built-in solvers only.
    pub fn builtin() -> Catalogue {
        Catalogue {
            declared: Vec::new(),
        }
    }

    /// The built-ins and `declared` (names already checked unique and
    /// apart from the built-ins').
    pub fn with_declared(declared: Vec<SolverRef>) -> Catalogue {
        Catalogue { declared }
    }

    /// Every solver: the built-ins in registry order, then the declared
    /// ones in the order given.
    pub fn iter(&self) -> impl Iterator<Item = SolverRef> + '_ {
        REGISTRY
            .iter()
            .map(|s| SolverRef::builtin(*s))
            .chain(self.declared.iter().cloned())
    }

    /// The solvers declared for this run.
    pub fn declared(&self) -> &[SolverRef] {
        &self.declared
    }

    /// The solver named `name`.
    pub fn find(&self, name: &str) -> Option<SolverRef> {
        self.iter().find(|s| s.name() == name)
    }

    /// Every name the `solver` column accepts, `formula` included.
    pub fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = self.iter().map(|s| s.name().to_string()).collect();
        names.push(formula::NAME.to_string());
        names
    }
}

impl Default for Catalogue {
    fn default() -> Catalogue {
        Catalogue::builtin()
    }
}

#[cfg(test)]
mod registry_tests {
    /// Every registered solver is found by its name, and only by it.
    #[test]
    fn find_by_registry_name() {
        for s in super::REGISTRY {
            assert_eq!(super::find(s.name()).map(|f| f.name()), Some(s.name()));
        }
        assert!(super::find("parachute.nonesuch").is_none());
        assert!(super::find("").is_none());
    }
}
