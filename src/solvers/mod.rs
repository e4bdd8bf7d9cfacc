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

use crate::solver::{Registry, Solver};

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
