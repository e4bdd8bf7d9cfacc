//! Reading a report folder back: `manifest.json` and each matrix's
//! `results.json` (and `chart-K.json`), with clear errors for anything that is
//! missing, corrupt or of another results-format version.

use crate::report::results::FORMAT_VERSION;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Why a report folder cannot be compared.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{0} is not a folder")]
    NotAFolder(PathBuf),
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
        "{path}: results format version {found}, this casebook reads version {FORMAT_VERSION}; compare reports made by compatible versions"
    )]
    Version { path: PathBuf, found: u64 },
}

/// One cell of a results table as read back.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Value {
    Null,
    Bool(bool),
    Number(f64),
    Text(String),
}

impl Value {
    pub fn as_text(&self) -> String {
        match self {
            Value::Null => String::new(),
            Value::Bool(b) => b.to_string(),
            Value::Number(v) => {
                let mut b = ryu::Buffer::new();
                b.format(*v).to_string()
            }
            Value::Text(t) => t.clone(),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Column {
    pub name: String,
    pub unit: Option<String>,
    pub role: String,
}

impl Column {
    pub fn header(&self) -> String {
        match &self.unit {
            Some(u) if !u.is_empty() => format!("{} [{u}]", self.name),
            _ => self.name.clone(),
        }
    }
}

/// `results.json` of one matrix.
#[derive(Debug, Clone, Deserialize)]
pub struct Results {
    pub format: String,
    pub format_version: u64,
    pub matrix: String,
    pub columns: Vec<Column>,
    pub rows: Vec<Vec<Value>>,
}

#[derive(Debug, Clone, Deserialize)]
struct ManifestMatrix {
    name: String,
    folder: String,
}

#[derive(Debug, Clone, Deserialize)]
struct Manifest {
    format: String,
    format_version: u64,
    matrices: Vec<ManifestMatrix>,
}

/// One matrix of a report folder.
#[derive(Debug, Clone)]
pub struct MatrixData {
    pub name: String,
    pub folder: String,
    pub results: Results,
    /// `chart-K.json` files in K order: (file stem, data).
    pub charts: Vec<(String, crate::report::charts::ChartData)>,
    /// `stats.csv`, for sampled matrices.
    pub stats: Option<super::stats::StatsTable>,
}

/// A whole report folder.
#[derive(Debug, Clone)]
pub struct ReportData {
    pub root: PathBuf,
    pub matrices: Vec<MatrixData>,
}

fn read_json<T: for<'de> Deserialize<'de>>(
    path: &Path,
    what: &'static str,
) -> Result<T, ReadError> {
    let bytes = std::fs::read(path).map_err(|source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_slice(&bytes).map_err(|e| ReadError::Corrupt {
        path: path.to_path_buf(),
        what,
        message: e.to_string(),
    })
}

/// Parse and check one `results.json` (`path` names it in errors). Never
/// panics, whatever the bytes (fuzzed in `fuzz/`).
pub fn parse_results(rpath: &Path, bytes: &[u8]) -> Result<Results, ReadError> {
    let results: Results = serde_json::from_slice(bytes).map_err(|e| ReadError::Corrupt {
        path: rpath.to_path_buf(),
        what: "results file",
        message: e.to_string(),
    })?;
    let rpath = rpath.to_path_buf();
    if results.format != "casebook-results" {
        return Err(ReadError::Corrupt {
            path: rpath,
            what: "results file",
            message: format!("format is `{}`", results.format),
        });
    }
    if results.format_version != u64::from(FORMAT_VERSION) {
        return Err(ReadError::Version {
            path: rpath,
            found: results.format_version,
        });
    }
    let width = results.columns.len();
    if let Some(bad) = results.rows.iter().position(|r| r.len() != width) {
        return Err(ReadError::Corrupt {
            path: rpath,
            what: "results file",
            message: format!(
                "row {} has {} cells, the columns are {width}",
                bad + 1,
                results.rows[bad].len()
            ),
        });
    }
    let names: Vec<&str> = results
        .columns
        .iter()
        .take(4)
        .map(|c| c.name.as_str())
        .collect();
    if names != ["case", "solver", "status", "message"] {
        return Err(ReadError::Corrupt {
            path: rpath,
            what: "results file",
            message: "the first columns must be case, solver, status, message".into(),
        });
    }
    Ok(results)
}

/// Read a report folder written by `casebook run`.
pub fn read(root: &Path) -> Result<ReportData, ReadError> {
    if !root.is_dir() {
        return Err(ReadError::NotAFolder(root.to_path_buf()));
    }
    let mpath = root.join("manifest.json");
    let manifest: Manifest = read_json(&mpath, "manifest")?;
    if manifest.format != "casebook-report" {
        return Err(ReadError::Corrupt {
            path: mpath,
            what: "manifest",
            message: format!("format is `{}`", manifest.format),
        });
    }
    if manifest.format_version != u64::from(FORMAT_VERSION) {
        return Err(ReadError::Version {
            path: mpath,
            found: manifest.format_version,
        });
    }
    let mut matrices = Vec::new();
    for m in manifest.matrices {
        let dir = root.join(&m.folder);
        let rpath = dir.join("results.json");
        let bytes = std::fs::read(&rpath).map_err(|source| ReadError::Io {
            path: rpath.clone(),
            source,
        })?;
        let results = parse_results(&rpath, &bytes)?;
        let mut charts = Vec::new();
        for k in 1.. {
            let cpath = dir.join(format!("chart-{k}.json"));
            if !cpath.is_file() {
                break;
            }
            charts.push((format!("chart-{k}"), read_json(&cpath, "chart data file")?));
        }
        let stats = super::stats::read(&dir)?;
        matrices.push(MatrixData {
            name: m.name,
            folder: m.folder,
            results,
            charts,
            stats,
        });
    }
    Ok(ReportData {
        root: root.to_path_buf(),
        matrices,
    })
}
