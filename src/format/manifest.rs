//! `manifest.json`: what a report was made from and what it holds.

use serde::{Deserialize, Serialize};

/// The top-level manifest of a report folder. Holds no paths of the output
/// folder and no times (unless SOURCE_DATE_EPOCH), so it is the same for the
/// same inputs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Always [`super::REPORT_FORMAT`].
    pub format: String,
    pub format_version: u64,
    pub casebook_version: String,
    /// SOURCE_DATE_EPOCH as UTC, when set.
    pub generated: Option<String>,
    pub options: ManifestOptions,
    pub inputs: Vec<InputFile>,
    pub matrices: Vec<ManifestMatrix>,
    pub unreadable: Vec<Unreadable>,
    pub claims: ClaimCounts,
    /// The user solvers the run used (`*.solver.toml`), with what
    /// identifies each model, so that `diff` can say a model changed;
    /// absent when the run used only built-in solvers.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub solvers: Vec<ManifestSolver>,
}

/// A user solver of the run: its name and [`crate::solver::Provenance`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManifestSolver {
    pub name: String,
    #[serde(flatten)]
    pub provenance: crate::solver::Provenance,
}

/// Only options that change the report's content are recorded: `--strict`
/// changes the exit code alone, so a strict CI run and a plain local run give
/// the same bytes (and `--jobs` never changes anything).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManifestOptions {
    pub keep_going: bool,
    /// The `--units` preset the pages and charts use (results files stay SI);
    /// with `auto`, each matrix's choice is [`ManifestMatrix::units`].
    #[serde(default)]
    pub units: crate::units::UnitSystem,
}

/// An input matrix file and its SHA-256 (hex).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InputFile {
    pub file: String,
    /// The worksheet, for a matrix read from a workbook (each sheet is listed
    /// with the workbook's hash); absent for a CSV file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sheet: Option<String>,
    pub sha256: String,
}

/// One matrix of the report: its name, its folder and its case counts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManifestMatrix {
    pub name: String,
    /// See [`super::folder_name`].
    pub folder: String,
    pub cases: u64,
    pub ok: u64,
    pub error: u64,
    /// The unit system its pages use where no `# units:` chooses: the run's
    /// `--units`, or what `auto` chose from the header (`si` or `us`, never
    /// `auto`). Absent in reports written before `--units auto`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units: Option<crate::units::UnitSystem>,
    /// The matrix's own `# check:` requirements (absent when it has none;
    /// the Notes' claims are counted in [`Manifest::claims`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checks: Option<CheckCounts>,
}

/// How many of a matrix's `# check:` requirements pass, fail, or could not
/// be evaluated (no ok case).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckCounts {
    pub pass: u64,
    pub fail: u64,
    pub not_evaluated: u64,
}

/// A matrix file that could not be read (`--keep-going`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Unreadable {
    /// `file:line:col`.
    pub position: String,
    pub message: String,
}

/// How many claims have each status.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClaimCounts {
    pub pass: u64,
    pub fail: u64,
    /// Claims the model does not reproduce (shown with the reason; not a
    /// failure, never green). Absent in reports written before the status.
    #[serde(default)]
    pub differs: u64,
    pub info: u64,
    pub not_evaluated: u64,
}
