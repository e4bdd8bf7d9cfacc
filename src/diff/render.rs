//! Presenting a [`Diff`] for a reviewer: terminal text (coloured on a
//! terminal), Markdown for CI summaries and pull-request comments, JSON, and
//! an HTML page with the old and new curves of each changed chart overlaid.
//!
//! Every format says the same things in the same order, summary first:
//! which matrices differ and how much ([`overview`]); per matrix, the input
//! changes grouped by (column, old → new), the output columns with their
//! largest changes and direction, the cases added, removed or whose status
//! changed, per row; then the largest few changes per column as examples.
//! With `--all`, the complete list follows (read back from the full list,
//! [`super::list`]). The sentences are built once here ([`Section`]); each
//! format only escapes and lays them out.

use super::list::{self, Line};
use super::read::Value;
use super::summary::{Grouped, Ids, OutputColumn, RowCases, Summary};
use super::{Align, Diff, MatrixDiff};
use crate::report::charts::{self, ChartData};
use crate::report::escape::{self, terminal};
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

/// Markdown output stays under this size (GitHub's job-summary limit is 1 MiB).
pub const MARKDOWN_LIMIT: usize = 1 << 20;

/// The HTML page stays under this size, however many cases differ; the
/// examples are cut (and the cut said) until it does.
pub const HTML_LIMIT: usize = 2_000_000;

fn fmt_value(v: &Value) -> String {
    match v {
        Value::Number(x) => crate::format::number::fmt_sig(*x),
        Value::Null => "(empty)".into(),
        other => other.as_text(),
    }
}

fn fmt_abs(v: Option<f64>) -> String {
    v.map_or_else(|| "–".into(), crate::format::number::fmt_sig)
}

/// A relative change in per cent, three significant digits.
fn fmt_rel(v: Option<f64>) -> String {
    v.map_or_else(|| "–".into(), |x| format!("{} %", sig3(100.0 * x)))
}

fn sig3(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    if (-3..6).contains(&e) {
        let digits = (2 - e).max(0) as usize;
        format!("{x:.digits$}")
    } else {
        format!("{x:.2e}")
    }
}

fn plural(n: u64, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// The overview line of a matrix: counts of each kind.
fn counts_line(m: &MatrixDiff) -> String {
    let s = &m.summary;
    let mut parts = Vec::new();
    let inputs = s.inputs.iter().map(|c| c.cases).sum::<u64>();
    if inputs > 0 {
        parts.push(plural(inputs, "input cell", "input cells"));
    }
    if s.output_cells > 0 {
        parts.push(format!(
            "{} in {}",
            plural(s.output_cells, "output cell", "output cells"),
            plural(s.outputs.len() as u64, "column", "columns")
        ));
    }
    for (n, what) in [
        (s.cases_added(), "added"),
        (s.cases_removed(), "removed"),
        (s.status_changes(), "with a new status"),
    ] {
        if n > 0 {
            parts.push(format!("{} {what}", plural(n, "case", "cases")));
        }
    }
    if s.statistic_changes() > 0 {
        parts.push(plural(s.statistic_changes(), "statistic", "statistics"));
    }
    for (c, what) in [(&m.columns_added, "added"), (&m.columns_removed, "removed")] {
        if !c.is_empty() {
            parts.push(format!(
                "{} {what}",
                plural(c.len() as u64, "column", "columns")
            ));
        }
    }
    parts.join(", ")
}

/// What a matrix's section says, as plain text (each format escapes it).
pub struct Section {
    /// `boom_length — 600 differences, 40 of 40 cases compared by id`.
    pub title: String,
    /// One-line summary of counts.
    pub counts: String,
    /// The id alignment looks wrong: what to do.
    pub note: Option<String>,
    /// Column, case and status lines (bullets).
    pub changes: Vec<String>,
    /// Input changes, one bullet per (column, old → new).
    pub inputs: Vec<String>,
    /// Output columns (and statistics): column, cases, direction, largest
    /// abs and where, largest rel and where.
    pub outputs: Vec<[String; 7]>,
    /// Example changes: case, column, old, new, abs, rel.
    pub examples: Vec<[String; 6]>,
    /// Whether some columns have more changes than their examples show.
    pub examples_cut: bool,
}

pub const OUTPUT_HEAD: [&str; 7] = [
    "column",
    "cases",
    "direction",
    "largest |abs|",
    "at",
    "largest |rel|",
    "at",
];
pub const EXAMPLE_HEAD: [&str; 6] = ["case", "column", "old", "new", "abs", "rel"];

/// Groups of cases added or removed, one line per row (the largest
/// `limit`, the rest counted).
fn row_lines(g: &Grouped<RowCases>, what: &str, limit: usize, out: &mut Vec<String>) {
    for r in g.groups.iter().take(limit) {
        if r.ids.count == 1 && r.ids.text() == r.row {
            out.push(format!("case {} {what}", r.row));
            continue;
        }
        out.push(
            format!(
                "{} {what} to row {}: {}",
                plural(r.ids.count, "case", "cases"),
                r.row,
                r.ids.text()
            )
            .replace(" removed to row ", " removed from row "),
        );
    }
    let rest: u64 = g
        .groups
        .iter()
        .skip(limit)
        .map(|r| r.ids.count)
        .sum::<u64>()
        + g.more_cases;
    if rest > 0 {
        out.push(format!(
            "{} {what} in {} other rows",
            plural(rest, "case", "cases"),
            (g.groups.len().saturating_sub(limit) as u64).max(1)
        ));
    }
}

fn ids_text(ids: &Ids) -> String {
    ids.text()
}

impl Section {
    /// `limit`: groups and examples shown per column.
    pub fn of(m: &MatrixDiff, limit: usize) -> Section {
        let s: &Summary = &m.summary;
        let by = match m.align {
            Align::Id => "by id",
            Align::Inputs => "by row and inputs",
        };
        let title = format!(
            "{} — {}, {} compared {by}",
            m.name,
            plural(m.count(), "difference", "differences"),
            plural(m.counts.compared, "case", "cases"),
        );
        let note = m.regridded().then(|| {
            format!(
                "{} of {} cases compared hold other input values under the same id, in {} \
                 different changes: the grid of a sweep changed? `--align inputs` matches \
                 cases by their row and input values, and compares the points both grids have.",
                m.counts.inputs_changed,
                m.counts.compared,
                s.input_groups()
            )
        });
        let mut changes = Vec::new();
        changes.extend(
            m.columns_removed
                .iter()
                .map(|c| format!("column {c} removed")),
        );
        changes.extend(m.columns_added.iter().map(|c| format!("column {c} added")));
        row_lines(&s.added, "added", limit, &mut changes);
        row_lines(&s.removed, "removed", limit, &mut changes);
        for g in s.status.groups.iter().take(limit) {
            changes.push(format!(
                "{} {} → {}: {}{}",
                plural(g.ids.count, "case", "cases"),
                g.old,
                g.new,
                ids_text(&g.ids),
                if g.message.is_empty() {
                    String::new()
                } else {
                    format!(" (first: {})", g.message)
                }
            ));
        }
        let rest: u64 = s
            .status
            .groups
            .iter()
            .skip(limit)
            .map(|g| g.ids.count)
            .sum::<u64>()
            + s.status.more_cases;
        if rest > 0 {
            changes.push(format!(
                "{} with other status changes",
                plural(rest, "case", "cases")
            ));
        }
        let mut inputs = Vec::new();
        for c in &s.inputs {
            for g in c.groups.groups.iter().take(limit) {
                inputs.push(format!(
                    "{} {} → {} in {}: {}",
                    c.column,
                    fmt_value(&g.old),
                    fmt_value(&g.new),
                    plural(g.ids.count, "case", "cases"),
                    ids_text(&g.ids)
                ));
            }
            let rest: u64 = c
                .groups
                .groups
                .iter()
                .skip(limit)
                .map(|g| g.ids.count)
                .sum::<u64>()
                + c.groups.more_cases;
            if rest > 0 {
                inputs.push(format!(
                    "{} in {} more: other values",
                    c.column,
                    plural(rest, "case", "cases")
                ));
            }
        }
        let mut outputs = Vec::new();
        let mut examples = Vec::new();
        let mut examples_cut = false;
        let columns: Vec<&OutputColumn> = s.outputs.iter().chain(&s.statistics).collect();
        for c in &columns {
            let at = |e: &Option<super::summary::Extreme>| {
                e.as_ref().map_or_else(|| "–".into(), |e| e.case.clone())
            };
            outputs.push([
                c.column.clone(),
                c.cases.to_string(),
                c.direction(),
                fmt_abs(c.max_abs.as_ref().map(|e| e.value)),
                at(&c.max_abs),
                fmt_rel(c.max_rel.as_ref().map(|e| e.value)),
                at(&c.max_rel),
            ]);
            let shown = c.examples.len().min(limit);
            examples_cut |= (shown as u64) < c.cases;
            for e in c.examples.iter().take(limit) {
                examples.push([
                    e.case.clone(),
                    c.column.clone(),
                    fmt_value(&e.old),
                    fmt_value(&e.new),
                    fmt_abs(e.abs),
                    fmt_rel(e.rel),
                ]);
            }
        }
        Section {
            title,
            counts: counts_line(m),
            note,
            changes,
            inputs,
            outputs,
            examples,
            examples_cut,
        }
    }
}

/// The first lines of every format: what was compared and the verdict.
fn verdict(d: &Diff) -> String {
    let n = d.count();
    if n == 0 {
        return "No differences beyond tolerance.".into();
    }
    let changed = d.matrices.iter().filter(|m| !m.is_empty()).count();
    format!(
        "{} beyond tolerance, in {changed} of {} matrices compared{}{}.",
        plural(n, "difference", "differences"),
        d.matrices.len(),
        if d.matrices_added.is_empty() {
            String::new()
        } else {
            format!(
                "; {} added",
                plural(d.matrices_added.len() as u64, "matrix", "matrices")
            )
        },
        if d.matrices_removed.is_empty() {
            String::new()
        } else {
            format!(
                "; {} removed",
                plural(d.matrices_removed.len() as u64, "matrix", "matrices")
            )
        },
    )
}

/// The overview table: one row per matrix that differs.
pub const OVERVIEW_HEAD: [&str; 7] = [
    "matrix",
    "compared",
    "differences",
    "inputs",
    "outputs",
    "added / removed",
    "largest |rel|",
];

/// Rows of the overview table, for the matrices that differ.
pub fn overview(d: &Diff) -> Vec<[String; 7]> {
    d.matrices
        .iter()
        .filter(|m| !m.is_empty())
        .map(|m| {
            let s = &m.summary;
            let largest = s
                .outputs
                .iter()
                .filter_map(|c| c.max_rel.as_ref())
                .max_by(|a, b| a.value.total_cmp(&b.value));
            [
                m.name.clone(),
                m.counts.compared.to_string(),
                m.count().to_string(),
                s.input_cells.to_string(),
                s.output_cells.to_string(),
                format!("{} / {}", s.cases_added(), s.cases_removed()),
                largest.map_or_else(
                    || "–".into(),
                    |e| format!("{} ({})", fmt_rel(Some(e.value)), e.case),
                ),
            ]
        })
        .collect()
}

struct Paint {
    on: bool,
}

impl Paint {
    fn wrap(&self, code: &str, s: &str) -> String {
        if self.on {
            format!("\x1b[{code}m{s}\x1b[0m")
        } else {
            s.to_string()
        }
    }
    fn red(&self, s: &str) -> String {
        self.wrap("31", s)
    }
    fn green(&self, s: &str) -> String {
        self.wrap("32", s)
    }
    fn yellow(&self, s: &str) -> String {
        self.wrap("33", s)
    }
    fn bold(&self, s: &str) -> String {
        self.wrap("1", s)
    }
}

/// Columns padded to their widest cell, each cell through `esc`.
fn aligned<const N: usize>(head: [&str; N], rows: &[[String; N]], indent: &str) -> Vec<String> {
    let cells: Vec<[String; N]> = std::iter::once(head.map(str::to_string))
        .chain(rows.iter().map(|r| r.clone().map(|c| terminal(&c))))
        .collect();
    let w: Vec<usize> = (0..N)
        .map(|k| {
            cells
                .iter()
                .map(|r| r[k].chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    cells
        .iter()
        .map(|r| {
            let mut l = String::from(indent);
            for (k, c) in r.iter().enumerate() {
                let pad = w[k] - c.chars().count();
                l.push_str(c);
                l.extend(std::iter::repeat_n(' ', pad + 2));
            }
            l.trim_end().to_string()
        })
        .collect()
}

/// The lines of the full list that belong to `matrix`, read from `lines`
/// (the list is in matrix order, so one pass serves every section).
fn take_lines<'a>(
    lines: &'a mut std::iter::Peekable<Box<dyn Iterator<Item = Result<Line, super::ReadError>>>>,
    matrix: &'a str,
) -> impl Iterator<Item = Result<Line, super::ReadError>> + 'a {
    std::iter::from_fn(move || match lines.peek() {
        Some(Ok(l)) if l.matrix == matrix => lines.next(),
        Some(Err(_)) => lines.next(),
        _ => None,
    })
}

type Lines = std::iter::Peekable<Box<dyn Iterator<Item = Result<Line, super::ReadError>>>>;

fn open_list(all: Option<&Path>) -> Result<Option<Lines>, String> {
    all.map(|p| {
        list::read(p)
            .map(|it| {
                let it: Box<dyn Iterator<Item = Result<Line, super::ReadError>>> = Box::new(it);
                it.peekable()
            })
            .map_err(|e| e.to_string())
    })
    .transpose()
}

/// A line of the full list as an example row.
fn line_row(l: &Line) -> [String; 6] {
    let num = |t: &str| {
        t.parse::<f64>()
            .ok()
            .map_or_else(|| t.to_string(), crate::format::number::fmt_sig)
    };
    let rel = l.rel.parse::<f64>().ok();
    let (column, old, new) = match l.kind.as_str() {
        "added" => ("(case added)".to_string(), String::new(), l.new.clone()),
        "removed" => ("(case removed)".to_string(), l.old.clone(), String::new()),
        "status" => (
            "status".to_string(),
            l.old.clone(),
            if l.message.is_empty() {
                l.new.clone()
            } else {
                format!("{}: {}", l.new, l.message)
            },
        ),
        _ => (l.column.clone(), num(&l.old), num(&l.new)),
    };
    [
        l.case.clone(),
        column,
        old,
        new,
        if l.abs.is_empty() {
            "–".into()
        } else {
            num(&l.abs)
        },
        fmt_rel(rel),
    ]
}

/// The terminal report, written to `out`: the summary and `limit` examples
/// per column; with `all` (the full list's path) every difference after.
pub fn text(
    d: &Diff,
    colour: bool,
    limit: usize,
    all: Option<&Path>,
    out: &mut dyn Write,
) -> Result<(), String> {
    let p = Paint { on: colour };
    let io = |e: std::io::Error| format!("writing the diff: {e}");
    let mut lines = open_list(all)?;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}",
        p.bold(&format!(
            "casebook diff {} → {}",
            terminal(&d.old),
            terminal(&d.new)
        ))
    );
    for c in &d.models_changed {
        let _ = writeln!(
            s,
            "  model {} changed: {}",
            terminal(&c.name),
            terminal(&c.what.join("; "))
        );
    }
    for m in &d.matrices_removed {
        let _ = writeln!(s, "{} matrix {} removed", p.red("-"), terminal(m));
    }
    for m in &d.matrices_added {
        let _ = writeln!(s, "{} matrix {} added", p.green("+"), terminal(m));
    }
    let rows = overview(d);
    if !rows.is_empty() {
        let _ = writeln!(s);
        for (k, l) in aligned(OVERVIEW_HEAD, &rows, "  ").into_iter().enumerate() {
            let _ = writeln!(s, "{}", if k == 0 { p.bold(&l) } else { l });
        }
    }
    let unchanged: Vec<&MatrixDiff> = d.matrices.iter().filter(|m| m.is_empty()).collect();
    if !unchanged.is_empty() {
        let _ = writeln!(
            s,
            "  {} of {} matrices compared have no differences.",
            unchanged.len(),
            d.matrices.len()
        );
    }
    out.write_all(s.as_bytes()).map_err(io)?;
    for m in d.matrices.iter().filter(|m| !m.is_empty()) {
        let sec = Section::of(m, limit);
        let mut s = String::new();
        let _ = writeln!(s, "\n{}", p.bold(&terminal(&sec.title)));
        let _ = writeln!(s, "  {}", terminal(&sec.counts));
        if let Some(n) = &sec.note {
            let _ = writeln!(s, "  {} {}", p.yellow("note:"), terminal(n));
        }
        for c in &sec.changes {
            let _ = writeln!(s, "  {} {}", p.yellow("~"), terminal(c));
        }
        if !sec.inputs.is_empty() {
            let _ = writeln!(s, "  inputs:");
            for l in &sec.inputs {
                let _ = writeln!(s, "    {}", terminal(l));
            }
        }
        if !sec.outputs.is_empty() {
            let _ = writeln!(s, "  outputs:");
            for (k, l) in aligned(OUTPUT_HEAD, &sec.outputs, "    ")
                .into_iter()
                .enumerate()
            {
                let _ = writeln!(s, "{}", if k == 0 { p.bold(&l) } else { l });
            }
        }
        if lines.is_none() && !sec.examples.is_empty() {
            let _ = writeln!(
                s,
                "  largest changes ({limit} per column{}):",
                if sec.examples_cut {
                    "; --all lists every one"
                } else {
                    ""
                }
            );
            for (k, l) in aligned(EXAMPLE_HEAD, &sec.examples, "    ")
                .into_iter()
                .enumerate()
            {
                let _ = writeln!(s, "{}", if k == 0 { p.bold(&l) } else { l });
            }
        }
        out.write_all(s.as_bytes()).map_err(io)?;
        if let Some(lines) = lines.as_mut() {
            writeln!(out, "  all differences:").map_err(io)?;
            // Aligned in blocks, so that memory stays bounded.
            let mut block = Vec::new();
            for l in take_lines(lines, &m.name) {
                let l = l.map_err(|e| e.to_string())?;
                if l.kind == "column" {
                    continue;
                }
                block.push(line_row(&l));
                if block.len() == 1000 {
                    for l in aligned(EXAMPLE_HEAD, &block, "    ") {
                        writeln!(out, "{l}").map_err(io)?;
                    }
                    block.clear();
                }
            }
            for l in aligned(EXAMPLE_HEAD, &block, "    ") {
                writeln!(out, "{l}").map_err(io)?;
            }
        }
    }
    let n = d.count();
    writeln!(
        out,
        "{}",
        if n == 0 {
            p.green("no differences beyond tolerance")
        } else {
            p.red(&format!("{n} differences beyond tolerance"))
        }
    )
    .map_err(io)
}

fn md_table<const N: usize>(head: [&str; N], rows: &[[String; N]], right: &[usize]) -> Vec<String> {
    let head: Vec<String> = head.iter().map(|h| escape::markdown(h)).collect();
    let mut v = vec![format!("| {} |", head.join(" | "))];
    v.push(format!(
        "|{}",
        (0..N)
            .map(|k| if right.contains(&k) { "---:|" } else { "---|" })
            .collect::<String>()
    ));
    v.extend(rows.iter().map(|r| {
        format!(
            "| {} |",
            r.iter()
                .map(|c| escape::markdown(c))
                .collect::<Vec<_>>()
                .join(" | ")
        )
    }));
    v
}

/// Markdown: summary first, then examples (or with `all`, every
/// difference), truncated deterministically with "… N more lines" to stay
/// under [`MARKDOWN_LIMIT`] bytes.
pub fn markdown(d: &Diff, limit: usize, all: Option<&Path>) -> Result<String, String> {
    markdown_limited(d, limit, all, MARKDOWN_LIMIT)
}

pub fn markdown_limited(
    d: &Diff,
    limit: usize,
    all: Option<&Path>,
    bytes: usize,
) -> Result<String, String> {
    let mut out = Bounded::new(bytes);
    out.push("## casebook diff");
    out.push("");
    out.push(&if d.count() == 0 {
        verdict(d)
    } else {
        format!("**{}**", verdict(d))
    });
    out.push("");
    for c in &d.models_changed {
        out.push(&format!(
            "- model {} changed: {}",
            escape::markdown_code(&c.name),
            escape::markdown(&c.what.join("; "))
        ));
    }
    for m in &d.matrices_removed {
        out.push(&format!("- matrix {} removed", escape::markdown_code(m)));
    }
    for m in &d.matrices_added {
        out.push(&format!("- matrix {} added", escape::markdown_code(m)));
    }
    let rows = overview(d);
    if !rows.is_empty() {
        for l in md_table(OVERVIEW_HEAD, &rows, &[1, 2, 3, 4, 6]) {
            out.push(&l);
        }
    }
    // Unchanged matrices are left out (a pull-request comment should show
    // what changed); their number is given once.
    let unchanged = d.matrices.iter().filter(|m| m.is_empty()).count();
    if unchanged > 0 {
        out.push("");
        out.push(&format!(
            "{unchanged} of {} matrices compared have no differences.",
            d.matrices.len()
        ));
    }
    out.push("");
    let mut lines = open_list(all)?;
    for m in d.matrices.iter().filter(|m| !m.is_empty()) {
        let sec = Section::of(m, limit);
        out.push(&format!("### {}", escape::markdown(&sec.title)));
        out.push("");
        out.push(&escape::markdown(&sec.counts));
        if let Some(n) = &sec.note {
            out.push("");
            out.push(&format!("> **Note:** {}", escape::markdown(n)));
        }
        out.push("");
        for c in &sec.changes {
            out.push(&format!("- {}", escape::markdown(c)));
        }
        if !sec.inputs.is_empty() {
            out.push("");
            out.push("Inputs changed:");
            out.push("");
            for l in &sec.inputs {
                out.push(&format!("- {}", escape::markdown(l)));
            }
        }
        if !sec.outputs.is_empty() {
            out.push("");
            out.push("Outputs changed:");
            out.push("");
            for l in md_table(OUTPUT_HEAD, &sec.outputs, &[1, 3, 5]) {
                out.push(&l);
            }
        }
        match lines.as_mut() {
            None if !sec.examples.is_empty() => {
                out.push("");
                out.push(&format!(
                    "Largest changes, {limit} per column{}:",
                    if sec.examples_cut {
                        " (`--all` lists every one, `--csv FILE` writes them)"
                    } else {
                        ""
                    }
                ));
                out.push("");
                for l in md_table(EXAMPLE_HEAD, &sec.examples, &[2, 3, 4, 5]) {
                    out.push(&l);
                }
            }
            None => {}
            Some(lines) => {
                out.push("");
                out.push("All differences:");
                out.push("");
                for l in md_table(EXAMPLE_HEAD, &[], &[2, 3, 4, 5]) {
                    out.push(&l);
                }
                for l in take_lines(lines, &m.name) {
                    let l = l.map_err(|e| e.to_string())?;
                    if l.kind != "column" {
                        let r = line_row(&l);
                        out.push(&format!(
                            "| {} |",
                            r.iter()
                                .map(|c| escape::markdown(c))
                                .collect::<Vec<_>>()
                                .join(" | ")
                        ));
                    }
                }
            }
        }
        out.push("");
    }
    Ok(out.finish())
}

/// Lines kept while they fit in a byte budget; the rest counted, so the cut
/// is deterministic and says how much is missing.
struct Bounded {
    out: String,
    limit: usize,
    dropped: u64,
}

impl Bounded {
    /// Room kept for the closing "… N more lines".
    const RESERVE: usize = 64;

    fn new(limit: usize) -> Self {
        Bounded {
            out: String::new(),
            limit,
            dropped: 0,
        }
    }

    fn push(&mut self, line: &str) {
        if self.dropped > 0 || self.out.len() + line.len() + 1 + Self::RESERVE > self.limit {
            self.dropped += 1;
        } else {
            self.out.push_str(line);
            self.out.push('\n');
        }
    }

    fn finish(mut self) -> String {
        if self.dropped > 0 {
            let _ = writeln!(self.out, "\n… {} more lines", self.dropped);
        }
        self.out
    }
}

fn value_json(v: &Value) -> serde_json::Value {
    match v {
        Value::Null => serde_json::Value::Null,
        Value::Bool(b) => (*b).into(),
        Value::Number(x) => {
            serde_json::Number::from_f64(*x).map_or(serde_json::Value::Null, Into::into)
        }
        Value::Text(t) => t.clone().into(),
    }
}

fn ids_json(ids: &Ids) -> serde_json::Value {
    serde_json::json!({"count": ids.count, "ids": ids.text()})
}

fn rows_json(g: &Grouped<RowCases>) -> serde_json::Value {
    serde_json::json!({
        "count": g.groups.iter().map(|r| r.ids.count).sum::<u64>() + g.more_cases,
        "rows": g.groups.iter().map(|r| serde_json::json!({"row": r.row, "cases": ids_json(&r.ids)})).collect::<Vec<_>>(),
        "other_rows_cases": g.more_cases,
    })
}

fn column_json(c: &OutputColumn) -> serde_json::Value {
    let extreme = |e: &Option<super::summary::Extreme>| {
        e.as_ref().map(|e| {
            serde_json::json!({"value": e.value, "case": e.case, "old": value_json(&e.old), "new": value_json(&e.new)})
        })
    };
    serde_json::json!({
        "column": c.column,
        "cases": c.cases,
        "up": c.up,
        "down": c.down,
        "not_numeric": c.other,
        "direction": c.direction(),
        "max_abs": extreme(&c.max_abs),
        "max_rel": extreme(&c.max_rel),
        "examples": c.examples.iter().map(|e| serde_json::json!({
            "case": e.case, "old": value_json(&e.old), "new": value_json(&e.new), "abs": e.abs, "rel": e.rel,
        })).collect::<Vec<_>>(),
    })
}

fn matrix_json(m: &MatrixDiff) -> serde_json::Value {
    let s = &m.summary;
    serde_json::json!({
        "name": m.name,
        "align": match m.align { Align::Id => "id", Align::Inputs => "inputs" },
        "compared": m.counts.compared,
        "cases_with_inputs_changed": m.counts.inputs_changed,
        "regridded": m.regridded(),
        "differences": m.count(),
        "columns_added": m.columns_added,
        "columns_removed": m.columns_removed,
        "cases_added": rows_json(&s.added),
        "cases_removed": rows_json(&s.removed),
        "status_changes": s.status.groups.iter().map(|g| serde_json::json!({
            "old": g.old, "new": g.new, "message": g.message, "cases": ids_json(&g.ids)})).collect::<Vec<_>>(),
        "input_changes": s.inputs.iter().map(|c| serde_json::json!({
            "column": c.column,
            "cases": c.cases,
            "changes": c.groups.groups.iter().map(|g| serde_json::json!({
                "old": value_json(&g.old), "new": value_json(&g.new), "cases": ids_json(&g.ids)})).collect::<Vec<_>>(),
            "other_changes_cases": c.groups.more_cases,
        })).collect::<Vec<_>>(),
        "output_changes": s.outputs.iter().map(column_json).collect::<Vec<_>>(),
        "stats_changes": s.statistics.iter().map(column_json).collect::<Vec<_>>(),
        "charts_changed": m.charts.iter().map(|c| c.0.clone()).collect::<Vec<_>>(),
    })
}

/// serde_json leaves DEL and the C1 controls raw; escaped (as JSON allows
/// inside strings, the only place they can be) they cannot reach a terminal
/// as such.
fn json_text(v: &serde_json::Value, pretty: bool) -> String {
    let text = if pretty {
        serde_json::to_string_pretty(v)
    } else {
        serde_json::to_string(v)
    }
    .unwrap_or_default();
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() && c != '\n' {
            let _ = write!(out, "\\u{:04x}", c as u32);
        } else {
            out.push(c);
        }
    }
    out
}

/// Machine-readable JSON, written to `out`: the summary per matrix; with
/// `all`, each matrix's `differences` (every line of the full list, one per
/// output line, streamed).
pub fn json(d: &Diff, all: Option<&Path>, out: &mut dyn Write) -> Result<(), String> {
    let io = |e: std::io::Error| format!("writing the diff: {e}");
    let mut lines = open_list(all)?;
    let head = serde_json::json!({
        "format": "casebook-diff",
        "old": d.old,
        "new": d.new,
        "equal": d.is_empty(),
        "differences": d.count(),
        "matrices_added": d.matrices_added,
        "matrices_removed": d.matrices_removed,
        "models_changed": d.models_changed.iter().map(|c| serde_json::json!({"name": c.name, "what": c.what})).collect::<Vec<_>>(),
    });
    let head = json_text(&head, true);
    // The head's closing brace is replaced by the matrices.
    let head = head
        .trim_end()
        .strip_suffix('}')
        .unwrap_or(&head)
        .trim_end();
    write!(out, "{head},\n  \"matrices\": [").map_err(io)?;
    for (k, m) in d.matrices.iter().enumerate() {
        let body = json_text(&matrix_json(m), true);
        let mut body = body.replace('\n', "\n    ");
        if let Some(lines) = lines.as_mut() {
            let cut = body.rfind('}').unwrap_or(body.len());
            body.truncate(cut);
            let body = body.trim_end();
            write!(
                out,
                "{}\n    {body},\n      \"differences\": [",
                if k > 0 { "," } else { "" }
            )
            .map_err(io)?;
            let mut first = true;
            for l in take_lines(lines, &m.name) {
                let l = l.map_err(|e| e.to_string())?;
                let v = serde_json::json!({
                    "case": l.case, "kind": l.kind, "column": l.column, "old": l.old, "new": l.new,
                    "abs": l.abs.parse::<f64>().ok(), "rel": l.rel.parse::<f64>().ok(), "message": l.message,
                });
                write!(
                    out,
                    "{}\n        {}",
                    if first { "" } else { "," },
                    json_text(&v, false)
                )
                .map_err(io)?;
                first = false;
            }
            write!(out, "\n      ]\n    }}").map_err(io)?;
        } else {
            write!(out, "{}\n    {body}", if k > 0 { "," } else { "" }).map_err(io)?;
        }
    }
    writeln!(out, "\n  ]\n}}").map_err(io)
}

/// The old and new curves of a chart on one set of axes: new solid, old dashed.
pub fn overlay(old: &ChartData, new: &ChartData) -> ChartData {
    let mut o = new.clone();
    o.title = format!("{} — old (dashed) vs new", new.title);
    // One legend entry per curve: the old and new ones are told apart there.
    o.legend.clear();
    for c in &mut o.curves {
        c.label = format!("new: {}", c.label);
        c.dashed = false;
    }
    o.curves.extend(old.curves.iter().map(|c| charts::Curve {
        label: format!("old: {}", c.label),
        dashed: true,
        ..c.clone()
    }));
    o
}

/// Write the HTML diff page (overlay charts, and the full list as
/// `differences.csv`, which the caller has written there) into `dir`. The
/// page stays under [`HTML_LIMIT`]: if the examples would make it larger,
/// they are halved until it fits, and the page says so.
pub fn html(d: &Diff, dir: &Path, limit: usize) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let env = crate::report::pages::environment(None)?;
    let mut charts_of = Vec::new();
    for m in d.matrices.iter().filter(|m| !m.is_empty()) {
        let mut chart_files = Vec::new();
        for (stem, old, new) in &m.charts {
            let panel = super::panels::difference(old, new);
            let svg = match &panel {
                Some(panel) => charts::stacked::render_stacked(&overlay(old, new), panel),
                None => charts::render(&overlay(old, new))?,
            };
            let file = format!("{}-{stem}.svg", crate::format::folder_name(&m.name));
            std::fs::write(dir.join(&file), svg)
                .map_err(|e| format!("cannot write {file}: {e}"))?;
            chart_files.push(minijinja::context! {
                file => file,
                title => new.title.clone(),
                panel => match &panel {
                    Some(p) if p.y_label.contains('%') => "relative",
                    Some(_) => "absolute",
                    None => "",
                },
            });
        }
        charts_of.push(chart_files);
    }
    let mut shown = limit;
    let page = loop {
        let page = html_page(d, &env, shown, limit, &charts_of)?;
        if page.len() <= HTML_LIMIT || shown == 0 {
            break page;
        }
        shown /= 2;
    };
    std::fs::write(dir.join("index.html"), page)
        .map_err(|e| format!("cannot write the diff page: {e}"))?;
    let css = crate::report::pages::stylesheet(&env)?;
    std::fs::write(dir.join("style.css"), css)
        .map_err(|e| format!("cannot write style.css: {e}"))?;
    Ok(())
}

fn html_page(
    d: &Diff,
    env: &minijinja::Environment<'_>,
    shown: usize,
    asked: usize,
    charts_of: &[Vec<minijinja::Value>],
) -> Result<String, String> {
    let changed: Vec<&MatrixDiff> = d.matrices.iter().filter(|m| !m.is_empty()).collect();
    let matrices: Vec<minijinja::Value> = changed
        .iter()
        .zip(charts_of)
        .map(|(m, charts)| {
            let sec = Section::of(m, shown);
            minijinja::context! {
                anchor => format!("m-{}", crate::format::folder_name(&m.name)),
                title => sec.title,
                counts => sec.counts,
                note => sec.note,
                changes => sec.changes,
                inputs => sec.inputs,
                outputs => sec.outputs,
                examples => sec.examples,
                examples_cut => sec.examples_cut,
                charts => charts.clone(),
            }
        })
        .collect();
    let overview: Vec<minijinja::Value> = overview(d)
        .into_iter()
        .zip(&changed)
        .map(|(row, m)| {
            minijinja::context! {
                anchor => format!("m-{}", crate::format::folder_name(&m.name)),
                cells => row,
            }
        })
        .collect();
    env.get_template("diff.html")
        .and_then(|t| {
            t.render(minijinja::context! {
                title => "casebook diff",
                root => "",
                version => env!("CARGO_PKG_VERSION"),
                inputs => Vec::<minijinja::Value>::new(),
                old => d.old.clone(),
                new => d.new.clone(),
                verdict => verdict(d),
                differ => d.count() > 0,
                overview_head => OVERVIEW_HEAD,
                overview => overview,
                output_head => OUTPUT_HEAD,
                example_head => EXAMPLE_HEAD,
                unchanged => d.matrices.iter().filter(|m| m.is_empty()).count(),
                compared => d.matrices.len(),
                shown => shown,
                cut => (shown < asked).then_some(asked),
                matrices_added => d.matrices_added.clone(),
                matrices_removed => d.matrices_removed.clone(),
                models_changed => d.models_changed.iter().map(|c| format!("{}: {}", c.name, c.what.join("; "))).collect::<Vec<_>>(),
                matrices => matrices,
            })
        })
        .map_err(|e| format!("rendering diff.html: {e:#}"))
}
