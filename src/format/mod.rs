//! The report's file formats, in one place: the format version, the file
//! names, the rule that turns a matrix name into its folder name, and the
//! serde types of every JSON file casebook writes and reads back
//! (`manifest.json`, `results.schema.json`, the shard files). The writer,
//! `diff`, `merge` and the fuzz targets all use these types, so a field can
//! only change in one place.

pub mod manifest;
pub mod number;
pub mod results;
pub mod shard;
pub mod templates;

use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Version of the report format (manifest, results schema, results table).
/// Version 2: the canonical table is `results.csv`, described by
/// `results.schema.json`; `results.json` is an opt-in view (`--json`).
pub const FORMAT_VERSION: u32 = 2;

/// `format` field of a report's `manifest.json`.
pub const REPORT_FORMAT: &str = "casebook-report";

/// The report's top-level manifest.
pub const MANIFEST: &str = "manifest.json";
/// The canonical results table of one matrix.
pub const RESULTS_CSV: &str = "results.csv";
/// The typed description of `results.csv`: columns, units, roles, row count.
pub const RESULTS_SCHEMA: &str = "results.schema.json";
/// The opt-in JSON copy of the table (`--json`).
pub const RESULTS_JSON: &str = "results.json";
/// The optional Parquet copy of `results.csv` (`--parquet`).
pub const RESULTS_PARQUET: &str = "results.parquet";
/// One matrix's outcomes in a shard folder.
pub const SHARD_OUTCOMES: &str = "outcomes.json";

/// The data file of the K-th chart of a matrix (1-based).
pub fn chart_json(k: usize) -> String {
    format!("chart-{k}.json")
}

/// 64-bit FNV-1a (Fowler–Noll–Vo; the published, platform-independent
/// hash): buckets case ids for duplicate detection, decides which shard a
/// case belongs to and which partition `diff` spills it to.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Names a report sub-folder may not take: the report's own files, and the
/// device names Windows reserves in any folder.
const RESERVED: &[&str] = &[
    "index.html",
    "style.css",
    "manifest.json",
    "junit.xml",
    "summary.md",
    "results.xlsx",
    "con",
    "prn",
    "aux",
    "nul",
    "com1",
    "com2",
    "com3",
    "com4",
    "com5",
    "com6",
    "com7",
    "com8",
    "com9",
    "lpt1",
    "lpt2",
    "lpt3",
    "lpt4",
    "lpt5",
    "lpt6",
    "lpt7",
    "lpt8",
    "lpt9",
];
/// Where the device names start in [`RESERVED`].
const FIRST_DEVICE: usize = 6;

/// The report sub-folder for a matrix name. Nothing a name holds can make
/// casebook write outside the report folder or over its own files: ASCII
/// letters, digits, `-`, `_` and inner `.` are kept, anything else (path
/// separators, `..`, control characters, look-alike Unicode) becomes `_`; a
/// leading `.` (hidden, and the prefix of casebook's temporary folders) and
/// reserved names get a `_` prefix; the length is capped at 100 characters.
/// Names that collide after this (also ignoring case, for case-insensitive
/// file systems) are a file error when the matrices are loaded.
pub fn folder_name(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .take(100)
        .collect();
    if s.is_empty() {
        s.push_str("matrix");
    }
    let stem = s.split('.').next().unwrap_or("").to_ascii_lowercase();
    if s.starts_with('.')
        || RESERVED.contains(&s.to_ascii_lowercase().as_str())
        || RESERVED[FIRST_DEVICE..].contains(&stem.as_str())
    {
        s.insert(0, '_');
    }
    s
}

/// Why a report's file cannot be read back.
#[derive(Debug, thiserror::Error)]
pub enum FormatError {
    #[error("{path}: cannot read: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: not a casebook {what}: {message}")]
    Corrupt {
        path: PathBuf,
        what: &'static str,
        message: String,
    },
    #[error(
        "{path}: results format version {found}, this casebook reads version {FORMAT_VERSION}; compare reports made by compatible versions (re-run the older one with this casebook)"
    )]
    Version { path: PathBuf, found: u64 },
}

impl FormatError {
    pub fn corrupt(path: &Path, what: &'static str, message: impl Into<String>) -> Self {
        FormatError::Corrupt {
            path: path.to_path_buf(),
            what,
            message: message.into(),
        }
    }

    /// The error for a format-version mismatch, or `Ok` when it matches.
    pub fn check_version(path: &Path, found: u64) -> Result<(), Self> {
        if found == u64::from(FORMAT_VERSION) {
            Ok(())
        } else {
            Err(FormatError::Version {
                path: path.to_path_buf(),
                found,
            })
        }
    }
}

/// Read and parse one JSON file; `what` names the file's kind in errors.
pub fn read_json<T: for<'de> Deserialize<'de>>(
    path: &Path,
    what: &'static str,
) -> Result<T, FormatError> {
    let bytes = std::fs::read(path).map_err(|source| FormatError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_json(path, &bytes, what)
}

/// Parse JSON bytes read from `path` (named in errors).
pub fn parse_json<T: for<'de> Deserialize<'de>>(
    path: &Path,
    bytes: &[u8],
    what: &'static str,
) -> Result<T, FormatError> {
    serde_json::from_slice(bytes).map_err(|e| FormatError::corrupt(path, what, e.to_string()))
}

/// A JSON string literal.
pub fn json_str(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folder_names_stay_inside_the_report() {
        assert_eq!(folder_name("parachute_fig2"), "parachute_fig2");
        assert_eq!(folder_name("../../etc"), "_.._.._etc");
        assert_eq!(folder_name(".."), "_..");
        assert_eq!(folder_name(".hidden"), "_.hidden");
        assert_eq!(folder_name("a/b\\c:d"), "a_b_c_d");
        assert_eq!(folder_name("index.html"), "_index.html");
        assert_eq!(folder_name("CON"), "_CON");
        assert_eq!(folder_name("nul.txt"), "_nul.txt");
        assert_eq!(folder_name("fig２"), "fig_");
        assert_eq!(folder_name(""), "matrix");
        assert_eq!(folder_name(&"x".repeat(300)).len(), 100);
        for hostile in ["..", "../x", "/abs", "a\u{0}b", "\u{202e}rtl", "con"] {
            let n = folder_name(hostile);
            assert!(
                !n.contains('/') && !n.contains('\\') && n != "." && n != "..",
                "{hostile} → {n}"
            );
            assert!(!n.starts_with('.'), "{hostile} → {n}");
        }
        assert_eq!(RESERVED[FIRST_DEVICE], "con");
    }

    #[test]
    fn fnv1a_reference_vectors() {
        // Fowler–Noll–Vo reference test vectors for "" and "a".
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
    }

    #[test]
    fn versions_other_than_ours_are_refused() {
        let p = Path::new("x.json");
        assert!(FormatError::check_version(p, u64::from(FORMAT_VERSION)).is_ok());
        let e = FormatError::check_version(p, 1).unwrap_err().to_string();
        assert!(e.contains("version 1") && e.contains(&format!("version {FORMAT_VERSION}")));
    }
}
