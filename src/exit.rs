//! The process exit codes of `casebook`, in one place (see the CLI contract
//! in the README).

/// Everything ran and every case is ok (`diff`: equal within tolerance).
pub const OK: u8 = 0;
/// Some case failed, a claim failed under `--strict`, or (`diff`) the reports
/// differ.
pub const FAILED: u8 = 1;
/// Bad usage, or input that cannot be read or is invalid; nothing written.
pub const USAGE: u8 = 2;
/// Stopped by Ctrl-C or SIGTERM (128 + SIGINT, as shells report it).
pub const INTERRUPTED: u8 = 130;
