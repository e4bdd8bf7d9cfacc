//! The solver reference, generated from the solvers' own declarations: the
//! text of `casebook solvers` and the Markdown section of the README (a test
//! fails when the README drifts from it).

use crate::matrix::describe_range;
use crate::solver::{ParamKind, ParamSpec, Presence, Solver, Value};
use std::fmt::Write;

fn unit_of(p: &ParamSpec) -> String {
    match &p.kind {
        ParamKind::Number(d) => d.default_unit.to_string(),
        ParamKind::Integer => "-".into(),
        ParamKind::Bool => "true/false".into(),
        ParamKind::Choice(names) => names.join(" \\| "),
    }
}

fn default_of(p: &ParamSpec) -> String {
    match p.presence {
        Presence::Required => "required".into(),
        Presence::Optional => "optional".into(),
        Presence::Default(v) => match (v, &p.kind) {
            (Value::Number(x), ParamKind::Number(d)) => crate::units::conversion(d.default_unit, d)
                .map(|c| crate::format::number::fmt_num(c.from_si(x)))
                .unwrap_or_default(),
            (Value::Number(x), _) => crate::format::number::fmt_num(x),
            (Value::Integer(i), _) => i.to_string(),
            (Value::Bool(b), _) => b.to_string(),
            (Value::Choice(k), ParamKind::Choice(names)) => names.get(k).unwrap_or("").into(),
            (Value::Choice(k), _) => k.to_string(),
        },
    }
}

fn range_of(p: &ParamSpec) -> String {
    match &p.kind {
        ParamKind::Number(_) | ParamKind::Integer => describe_range(&p.range, &p.kind),
        _ => String::new(),
    }
}

/// Markdown reference of one solver (a `###` section with two tables).
pub fn markdown(s: &dyn Solver) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "### `{}`\n\n{}\n", s.name(), s.title());
    out.push_str("| parameter | unit | default | valid range | meaning |\n|---|---|---|---|---|\n");
    for p in s.params() {
        let _ = writeln!(
            out,
            "| `{}` | {} | {} | {} | {} |",
            p.name,
            unit_of(p),
            default_of(p),
            range_of(p),
            p.doc
        );
    }
    if !s.groups().is_empty() {
        let rules: Vec<String> = s.groups().iter().map(|g| g.describe()).collect();
        let _ = writeln!(out, "\nGive {}.", rules.join("; "));
    }
    out.push_str("\n| output | unit | meaning |\n|---|---|---|\n");
    for o in s.outputs() {
        let _ = writeln!(out, "| `{}` | {} | {} |", o.name, o.unit, o.doc);
    }
    out
}

/// The README's generated section: every solver.
pub fn markdown_all() -> String {
    crate::solvers::registry()
        .iter()
        .map(|s| markdown(*s))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The README's claims table: every claim a run evaluates (listed by
/// evaluating them over no results, where each is "not evaluated").
pub fn claims_markdown() -> String {
    let mut out = String::from("| claim | statement | check |\n|---|---|---|\n");
    for c in crate::claims::evaluate_all(&[]) {
        let _ = writeln!(
            out,
            "| `{}` | {} | {} |",
            c.id,
            c.statement.replace('|', "\\|"),
            c.check.replace('|', "\\|")
        );
    }
    out
}

/// Plain text for the terminal.
pub fn text(s: &dyn Solver) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{} — {}\n\nParameters:", s.name(), s.title());
    let w = s.params().iter().map(|p| p.name.len()).max().unwrap_or(0);
    for p in s.params() {
        let _ = writeln!(
            out,
            "  {:w$}  [{}]  {}{}\n  {:w$}  {}",
            p.name,
            unit_of(p).replace("\\|", "|"),
            default_of(p),
            match range_of(p) {
                r if r.is_empty() => String::new(),
                r => format!(", {r}"),
            },
            "",
            p.doc
        );
    }
    if !s.groups().is_empty() {
        out.push_str("\nGive:\n");
        for g in s.groups() {
            let _ = writeln!(out, "  {}", g.describe().replace('`', ""));
        }
    }
    out.push_str("\nOutputs:\n");
    let w = s.outputs().iter().map(|o| o.name.len()).max().unwrap_or(0);
    for o in s.outputs() {
        let _ = writeln!(out, "  {:w$}  [{}]  {}", o.name, o.unit, o.doc);
    }
    out
}

/// One line per solver.
pub fn list() -> String {
    list_with(&[])
}

/// [`list`], then the user solvers `declared` (`--solvers`), each with the
/// declaration it comes from.
pub fn list_with(declared: &[crate::solver::SolverRef]) -> String {
    let reg = crate::solvers::registry();
    let w = reg
        .iter()
        .map(|s| s.name().len())
        .chain(declared.iter().map(|s| s.name().len()))
        .chain([crate::solvers::formula::NAME.len()])
        .max()
        .unwrap_or(0);
    let mut out = String::new();
    for s in reg {
        let _ = writeln!(out, "{:w$}  {}", s.name(), s.title());
    }
    let _ = writeln!(
        out,
        "{:w$}  {}",
        crate::solvers::formula::NAME,
        crate::solvers::formula::TITLE
    );
    if !declared.is_empty() {
        out.push_str("\nUser solvers:\n");
        for s in declared {
            let from = s
                .provenance()
                .map(|p| format!(" ({})", p.declaration))
                .unwrap_or_default();
            let _ = writeln!(out, "{:w$}  {}{from}", s.name(), s.title());
        }
    }
    out.push_str("\n`casebook solvers NAME` shows a solver's parameters and outputs.\n");
    out
}
