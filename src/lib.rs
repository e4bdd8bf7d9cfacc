//! casebook: batch engineering reports from CSV test matrices.

pub mod batch;
pub mod ci;
pub mod claims;
pub mod diff;
pub mod exit;
pub mod format;
pub mod formula;
pub mod interrupt;
pub mod matrix;
pub mod physics;
pub mod reference;
pub mod report;
pub mod run;
pub mod shard;
pub mod solver;
pub mod solvers;
pub mod stats;
pub mod suggest;
pub mod units;
