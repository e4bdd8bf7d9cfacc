//! Reading a report folder back: `manifest.json`, each matrix's
//! `results.schema.json` (and `chart-K.json`), with clear errors for anything
//! that is missing, corrupt or of another format version. The tables
//! themselves (`results.csv`) are streamed by [`super::stream`], never held.

use crate::format::manifest::ManifestMatrix;
use crate::format::results::ResultsSchema;
use crate::format::{self, FormatError};
use serde::Deserialize;
use std::path::{Path, PathBuf};

pub use super::value::{ReadError, Value};

/// One matrix of a report folder: where its table is and what it holds.
#[derive(Debug, Clone)]
pub struct MatrixData {
    pub name: String,
    pub folder: String,
    /// `results.csv`.
    pub table: PathBuf,
    /// `results.schema.json`, checked.
    pub schema: ResultsSchema,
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
    /// The user solvers the run used (manifest `solvers`).
    pub solvers: Vec<crate::format::manifest::ManifestSolver>,
}

/// Only the fields every version of the manifest has, checked before the
/// rest so that another version is reported as such.
#[derive(Deserialize)]
struct Head {
    format: String,
    format_version: u64,
}

#[derive(Deserialize)]
struct Matrices {
    matrices: Vec<ManifestMatrix>,
    #[serde(default)]
    solvers: Vec<crate::format::manifest::ManifestSolver>,
}

/// Read a report folder written by `casebook run` (its schemas and charts;
/// the tables are streamed when compared).
pub fn read(root: &Path) -> Result<ReportData, ReadError> {
    if !root.is_dir() {
        return Err(ReadError::NotAFolder(root.to_path_buf()));
    }
    let mpath = root.join(format::MANIFEST);
    let head: Head = format::read_json(&mpath, "manifest")?;
    if head.format != format::REPORT_FORMAT {
        return Err(ReadError::corrupt(
            &mpath,
            "manifest",
            format!("format is `{}`", head.format),
        ));
    }
    FormatError::check_version(&mpath, head.format_version)?;
    let manifest: Matrices = format::read_json(&mpath, "manifest")?;
    let mut matrices = Vec::new();
    for m in manifest.matrices {
        if format::folder_name(&m.folder) != m.folder {
            return Err(ReadError::corrupt(
                &mpath,
                "manifest",
                format!("`{}` is not a matrix folder name", m.folder),
            ));
        }
        let dir = root.join(&m.folder);
        let spath = dir.join(format::RESULTS_SCHEMA);
        let bytes = std::fs::read(&spath).map_err(|source| FormatError::Io {
            path: spath.clone(),
            source,
        })?;
        let schema = ResultsSchema::parse(&spath, &bytes)?;
        let mut charts = Vec::new();
        for k in 1.. {
            let cpath = dir.join(format::chart_json(k));
            if !cpath.is_file() {
                break;
            }
            charts.push((
                format!("chart-{k}"),
                format::read_json(&cpath, "chart data file")?,
            ));
        }
        let stats = super::stats::read(&dir)?;
        matrices.push(MatrixData {
            name: m.name,
            folder: m.folder,
            table: dir.join(format::RESULTS_CSV),
            schema,
            charts,
            stats,
        });
    }
    Ok(ReportData {
        root: root.to_path_buf(),
        matrices,
        solvers: manifest.solvers,
    })
}
