//! `results.schema.json`: the typed description of a matrix's `results.csv`.
//!
//! `results.csv` is the canonical table (RFC 4180, CRLF line ends, a header
//! row of `name [unit]`, floats in shortest round-trip form). The schema beside
//! it says what each column is, so `diff` and `merge` need not guess from the
//! header text, and how many rows the CSV holds, so a truncated table is
//! refused rather than compared.

use serde::{Deserialize, Serialize};
use std::path::Path;

use super::{FORMAT_VERSION, FormatError};

/// `format` field of a results schema.
pub const SCHEMA_FORMAT: &str = "casebook-results-schema";

/// The first four columns of every results table, in this order.
pub const META: [&str; 4] = ["case", "solver", "status", "message"];

/// Separator of a qualified output column name, `SOLVER:OUTPUT`.
pub const QUALIFIER: char = ':';

/// The name of solver `solver`'s output `output` when it must be qualified:
/// `SOLVER:OUTPUT`, e.g. `atmosphere.us1976:p` (header `atmosphere.us1976:p [Pa]`).
///
/// Column names of a results table are unique (exact string equality of the
/// header, as polars and pandas compare them), whatever solvers a matrix
/// mixes. Inputs keep their parameter names (one column per name, the union
/// of the solvers' parameters). An output keeps its own name unless that name
/// is also an input column of the matrix, or another solver of the matrix
/// declares an output of that name in another unit; then every solver's
/// output of that name gets its own column named by this function. Outputs of
/// the same name and unit share one column. The rule reads only the set of
/// solvers and their declarations, so the names do not depend on row order
/// (the column order follows the solvers' first rows, as it always has).
pub fn qualified(solver: &str, output: &str) -> String {
    format!("{solver}{QUALIFIER}{output}")
}

/// What a column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    /// `case`, `solver`, `status`, `message`.
    Meta,
    /// A solver parameter as resolved (defaults applied).
    Input,
    /// A solver output.
    Output,
    /// A `# let:` column, computed from a case's inputs and outputs.
    Derived,
}

impl Role {
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Meta => "meta",
            Role::Input => "input",
            Role::Output => "output",
            Role::Derived => "derived",
        }
    }
}

/// A column of the results table: name, unit (`None` for text columns) and
/// role. The writer uses the borrowed form (`Column<&'static str>`, the
/// solvers' own names), readers the owned one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Column<S = String> {
    pub name: S,
    pub unit: Option<S>,
    pub role: Role,
}

impl<S: AsRef<str>> Column<S> {
    /// `name [unit]` as in the CSV header.
    pub fn header(&self) -> String {
        match &self.unit {
            Some(u) if !u.as_ref().is_empty() => format!("{} [{}]", self.name.as_ref(), u.as_ref()),
            _ => self.name.as_ref().to_string(),
        }
    }
}

/// `results.schema.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResultsSchema<S = String> {
    /// Always [`SCHEMA_FORMAT`].
    pub format: S,
    pub format_version: u64,
    pub casebook_version: S,
    pub matrix: S,
    /// Data rows of `results.csv` (the header not counted).
    pub rows: u64,
    pub columns: Vec<Column<S>>,
}

impl ResultsSchema {
    /// Parse and check a schema (`path` names it in errors). Never panics,
    /// whatever the bytes (fuzzed in `fuzz/`).
    pub fn parse(path: &Path, bytes: &[u8]) -> Result<Self, FormatError> {
        const WHAT: &str = "results schema";
        // The version is checked before the rest, so a schema of another
        // version is reported as such even when its fields differ.
        #[derive(Deserialize)]
        struct Head {
            format: String,
            format_version: u64,
        }
        let head: Head = super::parse_json(path, bytes, WHAT)?;
        if head.format != SCHEMA_FORMAT {
            return Err(FormatError::corrupt(
                path,
                WHAT,
                format!("format is `{}`", head.format),
            ));
        }
        FormatError::check_version(path, head.format_version)?;
        let schema: ResultsSchema = super::parse_json(path, bytes, WHAT)?;
        let names: Vec<&str> = schema
            .columns
            .iter()
            .take(4)
            .map(|c| c.name.as_str())
            .collect();
        if names != META || schema.columns.iter().take(4).any(|c| c.role != Role::Meta) {
            return Err(FormatError::corrupt(
                path,
                WHAT,
                "the first columns must be case, solver, status, message",
            ));
        }
        Ok(schema)
    }
}

impl<'a> ResultsSchema<&'a str> {
    /// The schema the writer serialises for a table of `rows` rows.
    pub fn new(matrix: &'a str, rows: u64, columns: Vec<Column<&'a str>>) -> Self {
        ResultsSchema {
            format: SCHEMA_FORMAT,
            format_version: u64::from(FORMAT_VERSION),
            casebook_version: env!("CARGO_PKG_VERSION"),
            matrix,
            rows,
            columns,
        }
    }
}
