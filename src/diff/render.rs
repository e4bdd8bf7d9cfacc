//! Presenting a [`Diff`]: terminal text (coloured on a terminal), Markdown for
//! CI summaries and pull-request comments, JSON, and an HTML page with the old
//! and new curves of each changed chart overlaid.

use super::read::Value;
use super::{Change, Diff, MatrixDiff};
use crate::report::charts::{self, ChartData};
use crate::report::escape::{markdown_cell, terminal};
use std::fmt::Write;
use std::path::Path;

/// Markdown output stays under this size (GitHub's job-summary limit is 1 MiB).
pub const MARKDOWN_LIMIT: usize = 1 << 20;

fn fmt_value(v: &Value) -> String {
    match v {
        Value::Number(x) => crate::format::number::fmt_sig(*x),
        other => other.as_text(),
    }
}

fn fmt_opt(v: Option<f64>) -> String {
    v.map_or_else(|| "–".into(), |x| format!("{x:.3e}"))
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

/// The terminal report; `limit` changes listed per kind and matrix.
pub fn text(d: &Diff, colour: bool, limit: usize) -> String {
    let p = Paint { on: colour };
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
    for m in &d.matrices {
        if m.is_empty() {
            let _ = writeln!(
                s,
                "  matrix {}: {} cases, no differences",
                terminal(&m.name),
                m.compared
            );
            continue;
        }
        let _ = writeln!(
            s,
            "{}",
            p.bold(&format!(
                "matrix {}: {} differences in {} cases compared",
                terminal(&m.name),
                m.count(),
                m.compared
            ))
        );
        let more = |s: &mut String, n: usize| {
            if n > limit {
                let _ = writeln!(s, "    … {} more", n - limit);
            }
        };
        for c in &m.columns_removed {
            let _ = writeln!(s, "  {} column {}", p.red("-"), terminal(c));
        }
        for c in &m.columns_added {
            let _ = writeln!(s, "  {} column {}", p.green("+"), terminal(c));
        }
        for c in m.cases_removed.iter().take(limit) {
            let _ = writeln!(s, "  {} case {}", p.red("-"), terminal(c));
        }
        more(&mut s, m.cases_removed.len());
        for c in m.cases_added.iter().take(limit) {
            let _ = writeln!(s, "  {} case {}", p.green("+"), terminal(c));
        }
        more(&mut s, m.cases_added.len());
        for c in m.status_changes.iter().take(limit) {
            let _ = writeln!(
                s,
                "  {} status {}: {} → {}{}",
                p.yellow("~"),
                terminal(&c.case),
                c.old,
                if c.new == "ok" {
                    p.green(&c.new)
                } else {
                    p.red(&c.new)
                },
                if c.message.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", terminal(&c.message))
                }
            );
        }
        more(&mut s, m.status_changes.len());
        for (label, list) in [
            ("input", &m.input_changes),
            ("output", &m.output_changes),
            ("statistic", &m.stats_changes),
        ] {
            if list.is_empty() {
                continue;
            }
            let rows: Vec<[String; 6]> = list
                .iter()
                .take(limit)
                .map(|c| {
                    [
                        terminal(&c.case),
                        terminal(&c.column),
                        fmt_value(&c.old),
                        fmt_value(&c.new),
                        fmt_opt(c.abs),
                        fmt_opt(c.rel),
                    ]
                })
                .collect();
            let head = ["case", "column", "old", "new", "abs", "rel"];
            let w: Vec<usize> = (0..6)
                .map(|k| {
                    rows.iter()
                        .map(|r| r[k].chars().count())
                        .max()
                        .unwrap_or(0)
                        .max(head[k].len())
                })
                .collect();
            let _ = writeln!(s, "  {} changes:", label);
            let line = |cells: [&str; 6]| {
                let mut l = String::from("   ");
                for (k, c) in cells.iter().enumerate() {
                    let _ = write!(l, " {c:<w$}", w = w[k]);
                }
                l.trim_end().to_string()
            };
            let _ = writeln!(s, "{}", p.bold(&line(head)));
            for r in &rows {
                let _ = writeln!(s, "{}", line([&r[0], &r[1], &r[2], &r[3], &r[4], &r[5]]));
            }
            more(&mut s, list.len());
        }
    }
    let n = d.count();
    let _ = writeln!(
        s,
        "{}",
        if n == 0 {
            p.green("no differences beyond tolerance")
        } else {
            p.red(&format!("{n} differences beyond tolerance"))
        }
    );
    s
}

/// Markdown, truncated deterministically with "… N more" to stay under
/// [`MARKDOWN_LIMIT`] bytes.
pub fn markdown(d: &Diff) -> String {
    markdown_limited(d, MARKDOWN_LIMIT)
}

fn change_row(c: &Change) -> String {
    format!(
        "| {} | {} | {} | {} | {} | {} |",
        markdown_cell(&c.case),
        markdown_cell(&c.column),
        markdown_cell(&fmt_value(&c.old)),
        markdown_cell(&fmt_value(&c.new)),
        fmt_opt(c.abs),
        fmt_opt(c.rel)
    )
}

pub fn markdown_limited(d: &Diff, limit: usize) -> String {
    // Every line is produced first; then as many as fit are kept, and the
    // rest counted, so truncation is deterministic.
    let mut lines: Vec<String> = Vec::new();
    let n = d.count();
    lines.push("## casebook diff".into());
    lines.push(String::new());
    lines.push(if n == 0 {
        "No differences beyond tolerance.".into()
    } else {
        format!("**{n} differences beyond tolerance.**")
    });
    lines.push(String::new());
    for c in &d.models_changed {
        lines.push(format!(
            "- model `{}` changed: {}",
            markdown_cell(&c.name),
            markdown_cell(&c.what.join("; "))
        ));
    }
    for m in &d.matrices_removed {
        lines.push(format!("- matrix `{}` removed", markdown_cell(m)));
    }
    for m in &d.matrices_added {
        lines.push(format!("- matrix `{}` added", markdown_cell(m)));
    }
    // Unchanged matrices are left out (a pull-request comment should show
    // what changed); their number is given once.
    let unchanged = d.matrices.iter().filter(|m| m.is_empty()).count();
    if unchanged > 0 {
        lines.push(format!(
            "{unchanged} of {} matrices compared have no differences.",
            d.matrices.len()
        ));
        lines.push(String::new());
    }
    for m in d.matrices.iter().filter(|m| !m.is_empty()) {
        lines.push(format!(
            "### {} — {} differences, {} cases compared",
            markdown_cell(&m.name),
            m.count(),
            m.compared
        ));
        lines.push(String::new());
        for c in &m.columns_removed {
            lines.push(format!("- column {} removed", markdown_cell(c)));
        }
        for c in &m.columns_added {
            lines.push(format!("- column {} added", markdown_cell(c)));
        }
        for c in &m.cases_removed {
            lines.push(format!("- case {} removed", markdown_cell(c)));
        }
        for c in &m.cases_added {
            lines.push(format!("- case {} added", markdown_cell(c)));
        }
        for c in &m.status_changes {
            lines.push(format!(
                "- case {}: {} → {} {}",
                markdown_cell(&c.case),
                c.old,
                c.new,
                markdown_cell(&c.message)
            ));
        }
        for (title, list) in [
            ("Inputs changed", &m.input_changes),
            ("Outputs changed", &m.output_changes),
            ("Statistics changed", &m.stats_changes),
        ] {
            if list.is_empty() {
                continue;
            }
            lines.push(String::new());
            lines.push(format!("{title}:"));
            lines.push(String::new());
            lines.push("| case | column | old | new | abs | rel |".into());
            lines.push("|---|---|---:|---:|---:|---:|".into());
            lines.extend(list.iter().map(change_row));
        }
        lines.push(String::new());
    }
    let mut out = String::new();
    let reserve = 64;
    for (k, l) in lines.iter().enumerate() {
        if out.len() + l.len() + 1 + reserve > limit {
            let _ = writeln!(out, "\n… {} more lines", lines.len() - k);
            return out;
        }
        out.push_str(l);
        out.push('\n');
    }
    out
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

fn changes_json(list: &[Change]) -> serde_json::Value {
    list.iter()
        .map(|c| {
            serde_json::json!({
                "case": c.case, "column": c.column, "old": value_json(&c.old), "new": value_json(&c.new),
                "abs": c.abs, "rel": c.rel,
            })
        })
        .collect()
}

/// Machine-readable JSON.
pub fn json(d: &Diff) -> String {
    let matrices: Vec<serde_json::Value> = d
        .matrices
        .iter()
        .map(|m| {
            serde_json::json!({
                "name": m.name,
                "compared": m.compared,
                "differences": m.count(),
                "columns_added": m.columns_added,
                "columns_removed": m.columns_removed,
                "cases_added": m.cases_added,
                "cases_removed": m.cases_removed,
                "status_changes": m.status_changes.iter().map(|c| serde_json::json!({
                    "case": c.case, "old": c.old, "new": c.new, "message": c.message})).collect::<Vec<_>>(),
                "input_changes": changes_json(&m.input_changes),
                "output_changes": changes_json(&m.output_changes),
                "stats_changes": changes_json(&m.stats_changes),
                "charts_changed": m.charts.iter().map(|c| c.0.clone()).collect::<Vec<_>>(),
            })
        })
        .collect();
    let v = serde_json::json!({
        "format": "casebook-diff",
        "old": d.old,
        "new": d.new,
        "equal": d.is_empty(),
        "differences": d.count(),
        "matrices_added": d.matrices_added,
        "matrices_removed": d.matrices_removed,
        "models_changed": d.models_changed.iter().map(|c| serde_json::json!({"name": c.name, "what": c.what})).collect::<Vec<_>>(),
        "matrices": matrices,
    });
    let text = serde_json::to_string_pretty(&v).unwrap_or_default();
    // serde_json leaves DEL and the C1 controls raw; escaped (as JSON
    // allows inside strings, the only place they can be) they cannot reach a
    // terminal as such.
    let mut out = String::with_capacity(text.len() + 1);
    for c in text.chars() {
        if c.is_control() && c != '\n' {
            let _ = write!(out, "\\u{:04x}", c as u32);
        } else {
            out.push(c);
        }
    }
    out.push('\n');
    out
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

/// Write the HTML diff page (and overlay charts) into `dir`.
pub fn html(d: &Diff, dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let env = crate::report::pages::environment(None)?;
    let mut matrices = Vec::new();
    for m in &d.matrices {
        let mut chart_files = Vec::new();
        for (stem, old, new) in &m.charts {
            let svg = match super::panels::difference(old, new) {
                Some(panel) => charts::stacked::render_stacked(&overlay(old, new), &panel),
                None => charts::render(&overlay(old, new))?,
            };
            let file = format!("{}-{stem}.svg", crate::format::folder_name(&m.name));
            std::fs::write(dir.join(&file), svg)
                .map_err(|e| format!("cannot write {file}: {e}"))?;
            chart_files.push(minijinja::context! { file => file, title => new.title.clone() });
        }
        let rows = |list: &[Change]| -> Vec<minijinja::Value> {
            list.iter()
                .map(|c| {
                    minijinja::context! {
                        case => c.case.clone(), column => c.column.clone(), old => fmt_value(&c.old),
                        new => fmt_value(&c.new), abs => fmt_opt(c.abs), rel => fmt_opt(c.rel),
                    }
                })
                .collect()
        };
        matrices.push(minijinja::context! {
            name => m.name.clone(),
            compared => m.compared,
            count => m.count(),
            md => m_summary(m),
            inputs => rows(&m.input_changes),
            outputs => rows(&m.output_changes),
            stats => rows(&m.stats_changes),
            charts => chart_files,
        });
    }
    let page = env
        .get_template("diff.html")
        .and_then(|t| {
            t.render(minijinja::context! {
                title => "casebook diff",
                root => "",
                version => env!("CARGO_PKG_VERSION"),
                inputs => Vec::<minijinja::Value>::new(),
                old => d.old.clone(),
                new => d.new.clone(),
                count => d.count(),
                matrices_added => d.matrices_added.clone(),
                matrices_removed => d.matrices_removed.clone(),
                models_changed => d.models_changed.iter().map(|c| format!("{}: {}", c.name, c.what.join("; "))).collect::<Vec<_>>(),
                matrices => matrices,
            })
        })
        .map_err(|e| format!("rendering diff.html: {e:#}"))?;
    std::fs::write(dir.join("index.html"), page)
        .map_err(|e| format!("cannot write the diff page: {e}"))?;
    let css = crate::report::pages::stylesheet(&env)?;
    std::fs::write(dir.join("style.css"), css)
        .map_err(|e| format!("cannot write style.css: {e}"))?;
    Ok(())
}

/// Added/removed/status lines of a matrix for the HTML page.
fn m_summary(m: &MatrixDiff) -> Vec<String> {
    let mut v = Vec::new();
    v.extend(
        m.columns_removed
            .iter()
            .map(|c| format!("column {c} removed")),
    );
    v.extend(m.columns_added.iter().map(|c| format!("column {c} added")));
    v.extend(m.cases_removed.iter().map(|c| format!("case {c} removed")));
    v.extend(m.cases_added.iter().map(|c| format!("case {c} added")));
    v.extend(
        m.status_changes
            .iter()
            .map(|c| format!("case {}: {} → {} {}", c.case, c.old, c.new, c.message)),
    );
    v
}
