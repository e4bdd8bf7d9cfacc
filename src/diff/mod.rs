//! Result-set comparison: two report folders → what changed, beyond
//! tolerance, summarised for a reviewer.
//!
//! Matrices are matched by name and cases by id, or with [`Align::Inputs`]
//! by row and input values. Two numbers `a`, `b` are equal within tolerance
//! when `|a − b| ≤ atol + rtol · max(|a|, |b|)`.
//!
//! The data flow keeps memory bounded whatever the tables' size and however
//! many cases differ:
//!
//! * [`stream`] reads both tables and hands each difference, in table order,
//!   to an [`stream::Events`] sink; it holds none of them;
//! * [`summary`] is that sink: it groups them by pattern (inputs by column
//!   and old → new, outputs per column, cases per row) and keeps the largest
//!   few per column as examples, and copies each to the full list
//!   ([`list`], a CSV) when one is asked for;
//! * [`render`] writes the summary as text, Markdown, JSON or an HTML page
//!   (with [`panels`]' difference panels under each overlay chart).

pub mod list;
pub mod panels;
pub mod read;
pub mod render;
pub mod stats;
pub mod stream;
pub mod summary;
pub mod value;

use crate::format::results::Role;
use read::{MatrixData, ReadError, ReportData, Value};
use std::collections::HashMap;
pub use stream::{Align, Counts};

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

/// One value that differs (a statistic of `stats.csv`; the tables'
/// differences are streamed as [`stream::Event`]s instead).
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    pub case: String,
    /// Column header, e.g. `M [-]`.
    pub column: String,
    /// `input`, `output` or `stats`.
    pub role: String,
    pub old: Value,
    pub new: Value,
    /// |new − old| and |new − old|/max(|old|, |new|), when both are numbers.
    pub abs: Option<f64>,
    pub rel: Option<f64>,
}

/// How two reports are compared.
#[derive(Debug, Clone)]
pub struct Options {
    pub tol: Tolerances,
    pub align: Align,
    /// Example changes kept per column (`--rows`).
    pub examples: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tol: Tolerances::default(),
            align: Align::Id,
            examples: DEFAULT_EXAMPLES,
        }
    }
}

/// Example changes shown per column unless `--rows` says otherwise.
pub const DEFAULT_EXAMPLES: usize = 10;

/// Differences within one matrix present in both reports.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MatrixDiff {
    pub name: String,
    pub columns_added: Vec<String>,
    pub columns_removed: Vec<String>,
    /// Cases compared, and how many of them had inputs that differ.
    pub counts: Counts,
    pub align: Align,
    pub summary: summary::Summary,
    /// Charts whose curves differ: (chart stem, old, new).
    pub charts: Vec<(
        String,
        crate::report::charts::ChartData,
        crate::report::charts::ChartData,
    )>,
}

impl MatrixDiff {
    pub fn is_empty(&self) -> bool {
        self.columns_added.is_empty() && self.columns_removed.is_empty() && self.summary.is_empty()
    }

    /// Number of reported differences.
    pub fn count(&self) -> u64 {
        (self.columns_added.len() + self.columns_removed.len()) as u64 + self.summary.count()
    }

    /// Whether matching by id looks wrong: most cases compared hold other
    /// input values under the same id, and those changes follow no pattern
    /// — more than 10 distinct old → new changes, and at least √n of them
    /// for n cases — as when a sweep's grid changed (Fig. 2 refined from 241
    /// to 481 points: 960 cases, 240 distinct changes). A deliberate input
    /// change (α_s 0.5 → 0.52 in every case) is one pattern, and is not
    /// flagged.
    pub fn regridded(&self) -> bool {
        let changed = self.counts.inputs_changed;
        let distinct = self.summary.input_groups();
        self.align == Align::Id
            && 2 * changed > self.counts.compared
            && distinct > 10
            && distinct.saturating_mul(distinct) >= changed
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

    pub fn count(&self) -> u64 {
        (self.matrices_added.len() + self.matrices_removed.len()) as u64
            + self.matrices.iter().map(MatrixDiff::count).sum::<u64>()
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

/// Compare one matrix present in both reports, streaming both tables; every
/// difference is also written to `list` when there is one.
pub fn compare_matrix(
    old: &MatrixData,
    new: &MatrixData,
    opts: &Options,
    mut list: Option<&mut list::FullList>,
) -> Result<MatrixDiff, ReadError> {
    let open = |m: &MatrixData| {
        std::fs::File::open(&m.table)
            .map_err(|e| ReadError::io(&m.table, e))
            .and_then(|f| stream::Table::new(&m.table, f, &m.schema))
    };
    let (ot, nt) = (open(old)?, open(new)?);
    let mut d = MatrixDiff {
        name: new.name.clone(),
        align: opts.align,
        ..column_changes(&old.schema, &new.schema)
    };
    if let Some(list) = list.as_deref_mut() {
        for (cols, kind) in [(&d.columns_removed, "removed"), (&d.columns_added, "added")] {
            for c in cols {
                let sides = if kind == "added" {
                    ("", kind)
                } else {
                    (kind, "")
                };
                list.line(&d.name, "", list::Kind::Column, c, sides)?;
            }
        }
    }
    let pairs = stream::pairs(&old.schema, &new.schema, &opts.tol);
    let mut builder = summary::Builder::new(&d.name, pairs.clone(), opts.examples, list);
    stream::compare_tables(ot, nt, pairs, opts.align, &mut d.counts, &mut builder)?;
    // stats.csv is small (one row per matrix row and output): read whole.
    if old.stats.is_some() || new.stats.is_some() {
        let empty = stats::StatsTable::default();
        let changes = stats::compare(
            old.stats.as_ref().unwrap_or(&empty),
            new.stats.as_ref().unwrap_or(&empty),
            &opts.tol,
        );
        for (k, c) in changes.iter().enumerate() {
            builder.statistic(k as u64, c)?;
        }
    }
    d.summary = builder.finish();
    d.charts = changed_charts(old, new, &opts.tol);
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

/// Compare two report folders; every difference is also written to `list`
/// when there is one.
pub fn compare(
    old: &ReportData,
    new: &ReportData,
    opts: &Options,
    mut list: Option<&mut list::FullList>,
) -> Result<Diff, ReadError> {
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
    if let Some(list) = list.as_deref_mut() {
        for m in &d.matrices_removed {
            list.line(m, "", list::Kind::Matrix, "", ("present", ""))?;
        }
    }
    for m in &new.matrices {
        match old.matrices.iter().find(|o| o.name == m.name) {
            Some(o) => d
                .matrices
                .push(compare_matrix(o, m, opts, list.as_deref_mut())?),
            None => {
                if let Some(list) = list.as_deref_mut() {
                    list.line(&m.name, "", list::Kind::Matrix, "", ("", "present"))?;
                }
                d.matrices_added.push(m.name.clone())
            }
        }
    }
    Ok(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::results::Role;
    use stream::{Event, Events, Pair};

    /// A matrix diff whose `changed` cases of `compared` hold input changes
    /// in `distinct` different old → new values.
    fn diff(compared: u64, changed: u64, distinct: u64) -> MatrixDiff {
        let pair = Pair {
            old: 4,
            new: 4,
            role: Role::Input,
            header: "x [-]".into(),
            tol: (0.0, 0.0),
        };
        let mut b = summary::Builder::new("m", vec![pair], 3, None);
        for k in 0..changed {
            let (old, new) = (format!("{}", k % distinct), format!("{}.5", k % distinct));
            let case = format!("r.{k}");
            b.event(
                k,
                Event::Cell {
                    case: case.as_bytes(),
                    pair: 0,
                    old: old.as_bytes(),
                    new: new.as_bytes(),
                },
            )
            .unwrap();
        }
        MatrixDiff {
            counts: Counts {
                compared,
                inputs_changed: changed,
            },
            summary: b.finish(),
            ..MatrixDiff::default()
        }
    }

    /// Most cases, more than 10 distinct changes and at least √n of them:
    /// each condition at its edge.
    #[test]
    fn a_regridded_sweep_is_told_from_a_deliberate_change() {
        assert!(diff(100, 51, 11).regridded());
        assert!(!diff(100, 50, 11).regridded(), "half is not most");
        assert!(
            !diff(100, 100, 10).regridded(),
            "10 distinct changes are a pattern"
        );
        assert!(diff(121, 121, 11).regridded(), "11² = 121 cases");
        assert!(!diff(122, 122, 11).regridded(), "11² < 122 cases");
        assert!(!diff(100, 100, 1).regridded());
        let mut by_inputs = diff(100, 51, 11);
        by_inputs.align = Align::Inputs;
        assert!(!by_inputs.regridded());
        assert_eq!(diff(100, 51, 11).summary.input_groups(), 11);
    }
}
