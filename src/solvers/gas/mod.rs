//! Gas models as solvers.

pub mod equilibrium_air;
