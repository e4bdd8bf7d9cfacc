//! Result-set comparison: two report folders → what changed, beyond tolerance.
//!
//! Matrices are matched by name and cases by id. Reported: matrices and cases
//! added or removed, status changes (ok ↔ error), inputs that differ for the
//! same case (which makes the comparison of its outputs suspect), and outputs
//! that differ beyond tolerance, with old and new values and the absolute and
//! relative change. Two numbers `a`, `b` are equal within tolerance when
//! `|a − b| ≤ atol + rtol · max(|a|, |b|)`.
//!
//! The tables are streamed ([`stream`]): memory stays bounded whatever their
//! size; only the differences found are held.

pub mod panels;
pub mod read;
pub mod render;
pub mod stats;
pub mod stream;
pub mod value;

use crate::format::results::Role;
use read::{MatrixData, ReadError, ReportData, Value};
use std::collections::HashMap;

/// Default relative tolerance: far above the last-digit noise of double
/// precision (~1e-16) and of libm differences between platforms (~1e-15), far
/// below any change an engineer would care about.
pub const DEFAULT_RTOL: f64 = 1e-9;
/// Default absolute tolerance, for values that should be zero.
pub const DEFAULT_ATOL: f64 = 1e-12;

/// Tolerances: global, with per-column overrides.
#[derive(Debug, Clone)]
pub struct Tolerances {
    pub rtol: f64,
    pub atol: f64,
    /// Column name → (rtol, atol).
    pub columns: HashMap<String, (f64, f64)>,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            rtol: DEFAULT_RTOL,
            atol: DEFAULT_ATOL,
            columns: HashMap::new(),
        }
    }
}

impl Tolerances {
    pub fn for_column(&self, name: &str) -> (f64, f64) {
        self.columns
            .get(name)
            .copied()
            .unwrap_or((self.rtol, self.atol))
    }

    /// Parse one `COLUMN=RTOL[,ATOL]` override.
    pub fn add_override(&mut self, spec: &str) -> Result<(), String> {
        let bad = || {
            format!(
                "tolerance `{spec}`: expected COLUMN=RTOL or COLUMN=RTOL,ATOL (e.g. T_peak=1e-6)"
            )
        };
        let (name, value) = spec.split_once('=').ok_or_else(bad)?;
        let (name, value) = (name.trim(), value.trim());
        let mut parts = value.split(',').map(str::trim);
        let rtol: f64 = parts.next().and_then(|v| v.parse().ok()).ok_or_else(bad)?;
        let atol: f64 = match parts.next() {
            Some(v) => v.parse().map_err(|_| bad())?,
            None => self.atol,
        };
        if name.is_empty()
            || parts.next().is_some()
            || !(rtol >= 0.0 && atol >= 0.0)
            || !rtol.is_finite()
            || !atol.is_finite()
        {
            return Err(bad());
        }
        self.columns.insert(name.to_string(), (rtol, atol));
        Ok(())
    }

    /// Read a tolerance file: one `COLUMN RTOL [ATOL]` per line, `#` comments.
    pub fn add_file(&mut self, text: &str) -> Result<(), String> {
        for (i, line) in text.lines().enumerate() {
            let line = line.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let f: Vec<&str> = line.split_whitespace().collect();
            let spec = match f.as_slice() {
                [name, rtol] => format!("{name}={rtol}"),
                [name, rtol, atol] => format!("{name}={rtol},{atol}"),
                _ => {
                    return Err(format!(
                        "line {}: expected `COLUMN RTOL [ATOL]`, got `{line}`",
                        i + 1
                    ));
                }
            };
            self.add_override(&spec)
                .map_err(|e| format!("line {}: {e}", i + 1))?;
        }
        Ok(())
    }
}

/// One value that differs.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    pub case: String,
    /// Column header, e.g. `M [-]`.
    pub column: String,
    /// `input` or `output`.
    pub role: String,
    pub old: Value,
    pub new: Value,
    /// |new − old| and |new − old|/max(|old|, |new|), when both are numbers.
    pub abs: Option<f64>,
    pub rel: Option<f64>,
}

/// A case whose status changed.
#[derive(Debug, Clone, PartialEq)]
pub struct StatusChange {
    pub case: String,
    pub old: String,
    pub new: String,
    /// The error message on the side that failed.
    pub message: String,
}

/// Differences within one matrix present in both reports.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MatrixDiff {
    pub name: String,
    pub columns_added: Vec<String>,
    pub columns_removed: Vec<String>,
    pub cases_added: Vec<String>,
    pub cases_removed: Vec<String>,
    pub status_changes: Vec<StatusChange>,
    pub input_changes: Vec<Change>,
    pub output_changes: Vec<Change>,
    /// Statistics of sampled rows that differ (`stats.csv`).
    pub stats_changes: Vec<Change>,
    /// Cases compared (present on both sides).
    pub compared: usize,
    /// Charts whose curves differ: (chart stem, old, new).
    pub charts: Vec<(
        String,
        crate::report::charts::ChartData,
        crate::report::charts::ChartData,
    )>,
}

impl MatrixDiff {
    pub fn is_empty(&self) -> bool {
        self.columns_added.is_empty()
            && self.columns_removed.is_empty()
            && self.cases_added.is_empty()
            && self.cases_removed.is_empty()
            && self.status_changes.is_empty()
            && self.input_changes.is_empty()
            && self.output_changes.is_empty()
            && self.stats_changes.is_empty()
    }

    /// Number of reported differences.
    pub fn count(&self) -> usize {
        self.columns_added.len()
            + self.columns_removed.len()
            + self.cases_added.len()
            + self.cases_removed.len()
            + self.status_changes.len()
            + self.input_changes.len()
            + self.output_changes.len()
            + self.stats_changes.len()
    }
}

/// The comparison of two report folders.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Diff {
    pub old: String,
    pub new: String,
    pub matrices_added: Vec<String>,
    pub matrices_removed: Vec<String>,
    pub matrices: Vec<MatrixDiff>,
    /// User solvers whose declaration or command differ between the runs
    /// (told, not counted: the results say whether the model's answers
    /// changed).
    pub models_changed: Vec<ModelChange>,
}

/// A user solver whose model changed between two reports.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelChange {
    pub name: String,
    /// "declaration SHA-256 d4886… → 3c1f0…", "command `python3 a.py` → `python3 b.py`".
    pub what: Vec<String>,
}

/// The user solvers of both runs whose declaration hash or command differ.
fn models_changed(old: &ReportData, new: &ReportData) -> Vec<ModelChange> {
    let short = |h: &str| h.chars().take(12).collect::<String>();
    new.solvers
        .iter()
        .filter_map(|n| {
            let o = old.solvers.iter().find(|o| o.name == n.name)?;
            let mut what = Vec::new();
            if o.provenance.sha256 != n.provenance.sha256 {
                what.push(format!(
                    "declaration SHA-256 {} → {}",
                    short(&o.provenance.sha256),
                    short(&n.provenance.sha256)
                ));
            }
            if o.provenance.command != n.provenance.command {
                what.push(format!(
                    "command `{}` → `{}`",
                    o.provenance.command.join(" "),
                    n.provenance.command.join(" ")
                ));
            }
            (!what.is_empty()).then(|| ModelChange {
                name: n.name.clone(),
                what,
            })
        })
        .collect()
}

impl Diff {
    pub fn is_empty(&self) -> bool {
        self.matrices_added.is_empty()
            && self.matrices_removed.is_empty()
            && self.matrices.iter().all(MatrixDiff::is_empty)
    }

    pub fn count(&self) -> usize {
        self.matrices_added.len()
            + self.matrices_removed.len()
            + self.matrices.iter().map(MatrixDiff::count).sum::<usize>()
    }
}

/// Whether two cells are equal within tolerance (numbers) or exactly (text).
pub(crate) fn cell_change(
    old: &Value,
    new: &Value,
    (rtol, atol): (f64, f64),
) -> Option<(Option<f64>, Option<f64>)> {
    match (old, new) {
        (Value::Number(a), Value::Number(b)) => {
            let d = (b - a).abs();
            let scale = a.abs().max(b.abs());
            if d <= atol + rtol * scale {
                None
            } else {
                Some((Some(d), (scale > 0.0).then(|| d / scale)))
            }
        }
        (a, b) if a == b => None,
        _ => Some((None, None)),
    }
}

/// Compare one matrix present in both reports, streaming both tables.
pub fn compare_matrix(
    old: &MatrixData,
    new: &MatrixData,
    tol: &Tolerances,
) -> Result<MatrixDiff, ReadError> {
    let open = |m: &MatrixData| {
        std::fs::File::open(&m.table)
            .map_err(|source| {
                ReadError::Format(crate::format::FormatError::Io {
                    path: m.table.clone(),
                    source,
                })
            })
            .and_then(|f| stream::Table::new(&m.table, f, &m.schema))
    };
    let (ot, nt) = (open(old)?, open(new)?);
    let mut d = MatrixDiff {
        name: new.name.clone(),
        ..column_changes(&old.schema, &new.schema)
    };
    stream::compare_tables(ot, nt, &old.schema, &new.schema, tol, &mut d)?;
    // stats.csv is small (one row per matrix row and output): read whole.
    if old.stats.is_some() || new.stats.is_some() {
        let empty = stats::StatsTable::default();
        d.stats_changes = stats::compare(
            old.stats.as_ref().unwrap_or(&empty),
            new.stats.as_ref().unwrap_or(&empty),
            tol,
        );
    }
    d.charts = changed_charts(old, new, tol);
    Ok(d)
}

/// The columns only one of two tables has (matched by header).
pub fn column_changes(
    old: &crate::format::results::ResultsSchema,
    new: &crate::format::results::ResultsSchema,
) -> MatrixDiff {
    let (oc, nc) = (&old.columns, &new.columns);
    let only = |a: &[crate::format::results::Column], b: &[crate::format::results::Column]| {
        a.iter()
            .filter(|c| c.role != Role::Meta && !b.iter().any(|n| n.header() == c.header()))
            .map(|c| c.header())
            .collect()
    };
    MatrixDiff {
        columns_removed: only(oc, nc),
        columns_added: only(nc, oc),
        ..MatrixDiff::default()
    }
}

/// Charts whose data differ (beyond the global tolerance), kept for the HTML
/// overlay.
fn changed_charts(
    old: &MatrixData,
    new: &MatrixData,
    tol: &Tolerances,
) -> Vec<(
    String,
    crate::report::charts::ChartData,
    crate::report::charts::ChartData,
)> {
    let mut out = Vec::new();
    for (stem, new_chart) in &new.charts {
        if let Some((_, old_chart)) = old.charts.iter().find(|(s, _)| s == stem)
            && charts_differ(old_chart, new_chart, (tol.rtol, tol.atol))
        {
            out.push((stem.clone(), old_chart.clone(), new_chart.clone()));
        }
    }
    out
}

fn charts_differ(
    a: &crate::report::charts::ChartData,
    b: &crate::report::charts::ChartData,
    tol: (f64, f64),
) -> bool {
    if a.curves.len() != b.curves.len() {
        return true;
    }
    a.curves.iter().zip(&b.curves).any(|(x, y)| {
        x.label != y.label
            || x.points.len() != y.points.len()
            || x.points.iter().zip(&y.points).any(|(p, q)| {
                cell_change(&Value::Number(p.0), &Value::Number(q.0), tol).is_some()
                    || cell_change(&Value::Number(p.1), &Value::Number(q.1), tol).is_some()
            })
    })
}

/// Compare two report folders.
pub fn compare(old: &ReportData, new: &ReportData, tol: &Tolerances) -> Result<Diff, ReadError> {
    let mut d = Diff {
        old: old.root.display().to_string(),
        new: new.root.display().to_string(),
        models_changed: models_changed(old, new),
        ..Diff::default()
    };
    d.matrices_removed = old
        .matrices
        .iter()
        .filter(|m| !new.matrices.iter().any(|n| n.name == m.name))
        .map(|m| m.name.clone())
        .collect();
    for m in &new.matrices {
        match old.matrices.iter().find(|o| o.name == m.name) {
            Some(o) => d.matrices.push(compare_matrix(o, m, tol)?),
            None => d.matrices_added.push(m.name.clone()),
        }
    }
    Ok(d)
}
