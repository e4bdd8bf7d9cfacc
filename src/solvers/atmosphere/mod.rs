//! The atmosphere as solvers.

pub mod us1976;
