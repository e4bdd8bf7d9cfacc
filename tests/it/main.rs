//! The integration tests, one crate with a module per area: each file in
//! `tests/` would be its own binary linking the whole library, and one binary
//! links it once. Run one area with `cargo test --test it browser::`.
//!
//! Tests share this process: anything that changes process state (signal
//! handlers, environment, current directory) happens in a spawned `casebook`,
//! never here.

mod browser;
mod cli;
mod common;
mod corpus;
mod declared_names;
mod diff;
mod dispersion;
mod figures;
mod first_matrix;
mod formulas;
mod hostile;
mod interrupt;
mod junit;
mod markdown;
mod pages;
mod parquet;
mod properties;
mod published;
mod readme;
mod readme_examples;
mod robustness;
mod shard;
mod solver_groups;
mod user_solver;
mod workbook;
mod xlsx;
