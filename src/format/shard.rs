//! The files of a shard folder (`run --shard K/N`): a `manifest.json` and per
//! matrix an `outcomes.json`, read back by `merge`.

use super::manifest::InputFile;
use serde::{Deserialize, Serialize};

/// `format` field of a shard's `manifest.json`.
pub const SHARD_FORMAT: &str = "casebook-shard";
/// `format` field of a shard's `outcomes.json`.
pub const OUTCOMES_FORMAT: &str = "casebook-shard-outcomes";

/// A shard folder's `manifest.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardManifest {
    /// Always [`SHARD_FORMAT`].
    pub format: String,
    pub casebook_version: String,
    /// `K/N`.
    pub shard: String,
    pub keep_going: bool,
    /// The `--units` preset (shards written without it were SI).
    #[serde(default)]
    pub units: crate::units::UnitSystem,
    /// Every matrix file of the run, in run order (readable or not).
    pub files: Vec<String>,
    pub inputs: Vec<InputFile>,
    /// The user solvers the matrices name: `merge` reads their
    /// declarations again (and refuses one that changed).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub solvers: Vec<super::manifest::ManifestSolver>,
}

/// A series of one case, labels included.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesData {
    pub name: String,
    pub x_label: String,
    pub y_label: String,
    pub points: Vec<(f64, f64)>,
}

/// The outcome of one case: SI values (shortest round-trip floats, so nothing
/// is lost) and series, or the error text.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseOutcome {
    /// The case's index in its matrix.
    pub i: usize,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub values: Option<Vec<Option<f64>>>,
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub series: Vec<SeriesData>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub error: Option<String>,
}

/// One matrix's `outcomes.json` in a shard folder.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MatrixOutcomes {
    /// Always [`OUTCOMES_FORMAT`].
    pub format: String,
    pub matrix: String,
    /// Cases of the whole matrix (not only this shard's).
    pub cases: usize,
    pub outcomes: Vec<CaseOutcome>,
}
