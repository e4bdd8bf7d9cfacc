//! Shock relations as solvers.

pub mod oblique;
