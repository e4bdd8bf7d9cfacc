//! Reading a `NAME.solver.toml` declaration: the TOML is checked key by key
//! first (an unknown key is an error at its line and column, with the key
//! it was probably meant to be), then read with serde into [`Raw`], whose
//! values keep their spans, and validated into a [`Declaration`] (SI
//! ranges and defaults, dimensions from the units).

use crate::matrix::{FileError, Location};
use crate::solver::{Bound, Choices, OutputSpec, ParamKind, ParamSpec, Presence, Range, Text};
use crate::solver::{Value, same_text};
use crate::suggest::closest;
use crate::units::{self, Conversion, dims};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use toml::Spanned;

/// Largest declaration file read (a declaration is a few hundred bytes).
pub const MAX_DECLARATION_BYTES: u64 = 1 << 20;
/// Most parameters, outputs or series one solver may declare.
pub const MAX_ITEMS: usize = 1000;
/// Longest `timeout_s` accepted: one day.
pub const MAX_TIMEOUT_S: f64 = 86_400.0;
/// Most workers one solver may ask for.
pub const MAX_WORKERS: usize = 256;

const TOP_KEYS: &[&str] = &[
    "name",
    "title",
    "command",
    "workers",
    "timeout_s",
    "params",
    "outputs",
    "series",
];
const PARAM_KEYS: &[&str] = &[
    "name", "unit", "kind", "choices", "default", "optional", "min", "max", "doc",
];
const OUTPUT_KEYS: &[&str] = &["name", "unit", "doc"];
const SERIES_KEYS: &[&str] = &["name", "x_label", "y_label", "doc"];

/// A validated declaration.
#[derive(Debug, Clone)]
pub struct Declaration {
    /// The file, as given.
    pub path: PathBuf,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: String,
    pub name: String,
    pub title: String,
    /// As declared.
    pub command: Vec<String>,
    /// The program to start: `command[0]`, resolved against the
    /// declaration's folder when it is a relative path (`./model`,
    /// `bin/model`); a bare name (`python3`) is looked up on `PATH`.
    pub program: PathBuf,
    /// The folder the workers run in: the declaration's.
    pub dir: PathBuf,
    /// `None`: `--jobs`.
    pub workers: Option<usize>,
    pub timeout_s: f64,
    pub params: Vec<ParamSpec>,
    pub outputs: Vec<OutputSpec>,
    pub series: Vec<SeriesDecl>,
}

/// A series the solver may return.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesDecl {
    pub name: String,
    pub x_label: String,
    pub y_label: String,
}

#[derive(Deserialize)]
struct Raw {
    name: Spanned<String>,
    title: Option<String>,
    command: Spanned<Vec<String>>,
    workers: Option<Spanned<i64>>,
    timeout_s: Option<Spanned<f64>>,
    #[serde(default)]
    params: Vec<RawParam>,
    #[serde(default)]
    outputs: Vec<RawOutput>,
    #[serde(default)]
    series: Vec<RawSeries>,
}

#[derive(Deserialize)]
struct RawParam {
    name: Spanned<String>,
    unit: Option<Spanned<String>>,
    kind: Option<Spanned<String>>,
    choices: Option<Spanned<Vec<String>>>,
    default: Option<Spanned<toml::Value>>,
    optional: Option<bool>,
    min: Option<Spanned<f64>>,
    max: Option<Spanned<f64>>,
    doc: Option<String>,
}

#[derive(Deserialize)]
struct RawOutput {
    name: Spanned<String>,
    unit: Spanned<String>,
    doc: Option<String>,
}

#[derive(Deserialize)]
struct RawSeries {
    name: Spanned<String>,
    x_label: Option<String>,
    y_label: Option<String>,
}

/// Read and validate the declaration at `path`; `builtin` says whether a
/// name is a built-in solver's (which a declaration may not shadow).
pub fn read(path: &Path, builtin: &dyn Fn(&str) -> bool) -> Result<Declaration, FileError> {
    let meta = std::fs::metadata(path)
        .map_err(|e| FileError::new(path, format!("cannot read the declaration: {e}")))?;
    if meta.len() > MAX_DECLARATION_BYTES {
        return Err(FileError::new(
            path,
            format!(
                "the declaration is {} bytes, over the {MAX_DECLARATION_BYTES}-byte limit",
                meta.len()
            ),
        ));
    }
    let bytes = std::fs::read(path)
        .map_err(|e| FileError::new(path, format!("cannot read the declaration: {e}")))?;
    parse(path, &bytes, builtin)
}

/// [`read`] from the file's bytes.
pub fn parse(
    path: &Path,
    bytes: &[u8],
    builtin: &dyn Fn(&str) -> bool,
) -> Result<Declaration, FileError> {
    use sha2::{Digest, Sha256};
    let text = std::str::from_utf8(bytes)
        .map_err(|e| FileError::new(path, format!("the declaration is not UTF-8 text: {e}")))?;
    let at = |span: std::ops::Range<usize>, message: String| at(path, text, span, message);
    check_keys(text).map_err(|(span, message, help)| {
        let e = at(span, message);
        match help {
            Some(h) => e.help(h),
            None => e,
        }
    })?;
    let raw: Raw = toml::from_str(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        at(span, e.message().trim().to_string())
    })?;
    let name = raw.name.get_ref().trim().to_string();
    if !valid_solver_name(&name) {
        return Err(
            at(raw.name.span(), format!("`{name}` is not a solver name"))
                .help("use letters, digits, `_`, `-` and `.`, e.g. `user.knacke`"),
        );
    }
    if builtin(&name) || name == crate::solvers::formula::NAME {
        return Err(at(
            raw.name.span(),
            format!("`{name}` is the name of a built-in solver"),
        )
        .help(format!("give your solver its own name, e.g. `user.{name}`")));
    }
    let command = raw.command.get_ref().clone();
    let Some(program) = command.first().filter(|p| !p.trim().is_empty()) else {
        return Err(at(raw.command.span(), "`command` is empty".into()).help(
            "give the program and its arguments, e.g. `command = [\"python3\", \"model.py\"]`",
        ));
    };
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let program_path = Path::new(program);
    let program = if program_path.is_relative() && program_path.components().count() > 1 {
        dir.join(program_path)
    } else {
        program_path.to_path_buf()
    };
    let workers = match raw.workers {
        None => None,
        Some(w) => {
            let n = *w.get_ref();
            if !(1..=MAX_WORKERS as i64).contains(&n) {
                return Err(at(
                    w.span(),
                    format!("`workers` is {n}; it must be 1 to {MAX_WORKERS}"),
                )
                .help("leave it out to start as many workers as `--jobs`"));
            }
            Some(n as usize)
        }
    };
    let timeout_s = match raw.timeout_s {
        None => 60.0,
        Some(t) => {
            let v = *t.get_ref();
            if !(v > 0.0 && v <= MAX_TIMEOUT_S) {
                return Err(at(
                    t.span(),
                    format!("`timeout_s` is {v}; it must be over 0 and at most {MAX_TIMEOUT_S} s"),
                ));
            }
            v
        }
    };
    if raw.params.len() + raw.outputs.len() + raw.series.len() > MAX_ITEMS {
        return Err(FileError::new(
            path,
            format!("the declaration has over {MAX_ITEMS} parameters, outputs and series"),
        ));
    }
    let mut names: Vec<(String, std::ops::Range<usize>)> = Vec::new();
    let mut unique = |n: &Spanned<String>, what: &str| -> Result<String, FileError> {
        let name = n.get_ref().trim().to_string();
        if !crate::formula::is_name(&name) || name == "case" || name == "solver" {
            return Err(at(n.span(), format!("`{name}` cannot name a {what}"))
                .help("a name is a letter or `_` followed by letters, digits and `_` (not `case` or `solver`), so that formulas can use it"));
        }
        if names.iter().any(|(m, _)| *m == name) {
            return Err(at(n.span(), format!("`{name}` is declared twice"))
                .help("parameters, outputs and series each need their own name"));
        }
        names.push((name.clone(), n.span()));
        Ok(name)
    };
    let mut params = Vec::with_capacity(raw.params.len());
    for p in &raw.params {
        let name = unique(&p.name, "parameter")?;
        params.push(param(p, name, &at)?);
    }
    let mut outputs = Vec::with_capacity(raw.outputs.len());
    for o in &raw.outputs {
        let name = unique(&o.name, "output")?;
        let unit = o.unit.get_ref().trim();
        units::parse(unit).map_err(|e| {
            at(o.unit.span(), format!("output `{name}`: {e}")).help(format!(
                "{}write the unit as in a matrix header, e.g. `lbf`, `N`, `m/s`, `-` for a plain number",
                e.did_you_mean()
            ))
        })?;
        outputs.push(OutputSpec {
            name: Text::Owned(name),
            unit: Text::Owned(unit.to_string()),
            doc: Text::Owned(o.doc.clone().unwrap_or_default()),
        });
    }
    let mut series = Vec::with_capacity(raw.series.len());
    for s in &raw.series {
        let name = unique(&s.name, "series")?;
        series.push(SeriesDecl {
            x_label: s.x_label.clone().unwrap_or_else(|| "x".into()),
            y_label: s.y_label.clone().unwrap_or_else(|| name.clone()),
            name,
        });
    }
    if outputs.is_empty() && series.is_empty() {
        return Err(FileError::new(path, "the declaration has no `[[outputs]]`")
            .help("declare each output: `[[outputs]]` with `name`, `unit` and `doc`"));
    }
    Ok(Declaration {
        path: path.to_path_buf(),
        sha256: crate::matrix::hex(&Sha256::digest(bytes)),
        title: raw.title.unwrap_or_else(|| name.clone()),
        name,
        command,
        program,
        dir,
        workers,
        timeout_s,
        params,
        outputs,
        series,
    })
}

/// One `[[params]]` table as a parameter spec: its kind and dimension, its
/// range and default in SI.
fn param(
    p: &RawParam,
    name: String,
    at: &dyn Fn(std::ops::Range<usize>, String) -> FileError,
) -> Result<ParamSpec, FileError> {
    let kind_name = p.kind.as_ref().map_or("number", |k| k.get_ref().as_str());
    let kind_span = p.kind.as_ref().map_or(p.name.span(), Spanned::span);
    let no_unit = |what: &str| -> Result<(), FileError> {
        match &p.unit {
            Some(u) if !matches!(u.get_ref().trim(), "" | "-") => Err(at(
                u.span(),
                format!("parameter `{name}` is {what} and takes no unit"),
            )),
            _ => Ok(()),
        }
    };
    let no_range = |what: &str| -> Result<(), FileError> {
        match p.min.as_ref().or(p.max.as_ref()) {
            Some(m) => Err(at(
                m.span(),
                format!("parameter `{name}` is {what}: `min` and `max` are for numbers"),
            )),
            None => Ok(()),
        }
    };
    let (kind, conversion) = match kind_name {
        "number" => {
            let Some(unit) = &p.unit else {
                return Err(at(
                    p.name.span(),
                    format!("parameter `{name}` has no `unit`"),
                )
                .help("give its unit, e.g. `unit = \"lbf/ft^2\"`, or `unit = \"-\"` for a plain number"));
            };
            let text = unit.get_ref().trim();
            let (exps, conversion) = if text.is_empty() || text == "-" {
                ([0; 5], Conversion::IDENTITY)
            } else {
                units::parse(text).map_err(|e| {
                    at(unit.span(), format!("parameter `{name}`: {e}")).help(format!(
                        "{}write the unit as in a matrix header, e.g. `lbf`, `ft^2`, `slug/ft^3`, `-`",
                        e.did_you_mean()
                    ))
                })?
            };
            let dim = dims::of_exps(exps)
                .map_err(|e| at(unit.span(), format!("parameter `{name}`: {e}")))?;
            (ParamKind::Number(dim), conversion)
        }
        "integer" => {
            no_unit("an integer")?;
            (ParamKind::Integer, Conversion::IDENTITY)
        }
        "bool" => {
            no_unit("a yes/no value")?;
            no_range("a yes/no value")?;
            (ParamKind::Bool, Conversion::IDENTITY)
        }
        "choice" => {
            no_unit("a choice")?;
            no_range("a choice")?;
            let Some(choices) = &p.choices else {
                return Err(at(
                    kind_span,
                    format!("choice parameter `{name}` has no `choices`"),
                )
                .help("list them: `choices = [\"solid_flat\", \"ringslot\"]`"));
            };
            let list: Vec<String> = choices
                .get_ref()
                .iter()
                .map(|c| c.trim().to_string())
                .collect();
            if list.is_empty()
                || list
                    .iter()
                    .enumerate()
                    .any(|(i, c)| c.is_empty() || list[..i].contains(c))
            {
                return Err(at(
                    choices.span(),
                    format!("choice parameter `{name}` needs distinct, non-empty choices"),
                ));
            }
            (
                ParamKind::Choice(Choices::Owned(list)),
                Conversion::IDENTITY,
            )
        }
        other => {
            let known = ["number", "integer", "bool", "choice"];
            let mut e = at(
                kind_span,
                format!("parameter `{name}` has unknown kind `{other}`"),
            );
            e = e.help(match closest(other, known) {
                Some(m) => format!("did you mean `{m}`? kinds: number, integer, bool, choice"),
                None => "kinds: number (the default), integer, bool, choice".into(),
            });
            return Err(e);
        }
    };
    if p.choices.is_some() && kind_name != "choice" {
        let c = p.choices.as_ref().map(Spanned::span).unwrap_or_default();
        return Err(at(
            c,
            format!("parameter `{name}` has `choices` but is not a choice"),
        )
        .help("add `kind = \"choice\"`"));
    }
    let bound = |b: &Option<Spanned<f64>>| -> Result<Bound, FileError> {
        match b {
            None => Ok(Bound::Unbounded),
            Some(v) if v.get_ref().is_finite() => {
                Ok(Bound::Inclusive(conversion.to_si(*v.get_ref())))
            }
            Some(v) => Err(at(
                v.span(),
                format!("parameter `{name}`: a bound must be finite"),
            )),
        }
    };
    let range = Range {
        min: bound(&p.min)?,
        max: bound(&p.max)?,
    };
    if let (Bound::Inclusive(lo), Bound::Inclusive(hi)) = (range.min, range.max)
        && lo > hi
    {
        let span = p.max.as_ref().map(Spanned::span).unwrap_or_default();
        return Err(at(
            span,
            format!("parameter `{name}`: `max` is below `min`"),
        ));
    }
    let presence = match &p.default {
        None if p.optional == Some(true) => Presence::Optional,
        None => Presence::Required,
        Some(d) => {
            let v = default_value(d.get_ref(), &kind, conversion).ok_or_else(|| {
                at(
                    d.span(),
                    format!(
                        "parameter `{name}`: default {} is not a value of its kind",
                        d.get_ref()
                    ),
                )
            })?;
            if let Value::Number(x) = v
                && !range.contains(x)
            {
                return Err(at(
                    d.span(),
                    format!("parameter `{name}`: the default is out of its range"),
                ));
            }
            Presence::Default(v)
        }
    };
    Ok(ParamSpec {
        name: Text::Owned(name),
        kind,
        presence,
        range,
        doc: Text::Owned(p.doc.clone().unwrap_or_default()),
    })
}

/// A default as a value of `kind` (a number in the declared unit, converted to SI).
fn default_value(v: &toml::Value, kind: &ParamKind, c: Conversion) -> Option<Value> {
    match (kind, v) {
        (ParamKind::Number(_), toml::Value::Float(x)) if x.is_finite() => {
            Some(Value::Number(c.to_si(*x)))
        }
        (ParamKind::Number(_), toml::Value::Integer(x)) => Some(Value::Number(c.to_si(*x as f64))),
        (ParamKind::Integer, toml::Value::Integer(x)) => Some(Value::Integer(*x)),
        (ParamKind::Bool, toml::Value::Boolean(b)) => Some(Value::Bool(*b)),
        (ParamKind::Choice(names), toml::Value::String(s)) => names.position(s).map(Value::Choice),
        _ => None,
    }
}

/// What a `solver` cell may name: letters, digits, `_`, `-`, `.`.
fn valid_solver_name(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 64
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
        && !same_text(name, ".")
}

/// Every key of the file is one casebook reads: `Err((span, message,
/// help))` at the first that is not, with the key it was probably meant to be.
#[allow(clippy::type_complexity)]
fn check_keys(text: &str) -> Result<(), (std::ops::Range<usize>, String, Option<String>)> {
    use toml::de::{DeTable, DeValue};
    let Ok(doc) = DeTable::parse(text) else {
        // A syntax error: serde's reading reports it with its position.
        return Ok(());
    };
    let check = |table: &DeTable<'_>, known: &[&str], within: &str| {
        for (key, _) in table.iter() {
            let k: &str = key.get_ref();
            if !known.contains(&k) {
                let help = match closest(k, known.iter().copied()) {
                    Some(m) => format!("did you mean `{m}`? keys {within}: {}", known.join(", ")),
                    None => format!("keys {within}: {}", known.join(", ")),
                };
                return Err((key.span(), format!("unknown key `{k}`"), Some(help)));
            }
        }
        Ok(())
    };
    let top = doc.get_ref();
    check(top, TOP_KEYS, "of a solver declaration")?;
    for (section, known) in [
        ("params", PARAM_KEYS),
        ("outputs", OUTPUT_KEYS),
        ("series", SERIES_KEYS),
    ] {
        let Some(v) = top.get(section) else { continue };
        if let DeValue::Array(items) = v.get_ref() {
            for item in items.iter() {
                if let DeValue::Table(t) = item.get_ref() {
                    check(t, known, &format!("of a `[[{section}]]` table"))?;
                }
            }
        }
    }
    Ok(())
}

/// A file error at the byte span `span` of `text`.
fn at(path: &Path, text: &str, span: std::ops::Range<usize>, message: String) -> FileError {
    let start = span.start.min(text.len());
    let before = &text[..start];
    let line = before.matches('\n').count() as u64 + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let source_line = text[line_start..].lines().next().unwrap_or("").to_string();
    let column = text[line_start..start].chars().count() + 1;
    let end = span.end.clamp(start, text.len());
    let width = text[start..end]
        .lines()
        .next()
        .map_or(1, |s| s.chars().count().max(1));
    FileError::new(path, message).at(Location {
        line,
        column,
        source_line,
        width,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_text(text: &str) -> Result<Declaration, FileError> {
        parse(Path::new("dir/m.solver.toml"), text.as_bytes(), &|n| {
            n == "parachute.linear"
        })
    }

    const GOOD: &str = r#"
name = "user.knacke"
title = "Knacke"
command = ["python3", "knacke.py"]
timeout_s = 5

[[params]]
name = "q"
unit = "lbf/ft^2"
min = 0
doc = "dynamic pressure"

[[params]]
name = "canopy"
kind = "choice"
choices = ["solid", "ringslot"]
default = "ringslot"

[[outputs]]
name = "F_o"
unit = "lbf"
doc = "opening force"
"#;

    #[test]
    fn a_declaration_reads_into_si_specs() {
        let d = read_text(GOOD).unwrap();
        assert_eq!(d.name, "user.knacke");
        assert_eq!(
            d.program,
            PathBuf::from("python3"),
            "a bare name is looked up on PATH"
        );
        assert_eq!(d.dir, PathBuf::from("dir"));
        assert_eq!(d.timeout_s, 5.0);
        assert_eq!(d.workers, None);
        assert_eq!(d.params.len(), 2);
        match &d.params[0].kind {
            ParamKind::Number(dim) => assert_eq!(dim.exps, dims::PRESSURE.exps),
            k => panic!("{k:?}"),
        }
        assert_eq!(d.params[0].range.min, Bound::Inclusive(0.0));
        assert!(matches!(d.params[0].presence, Presence::Required));
        assert!(matches!(
            d.params[1].presence,
            Presence::Default(Value::Choice(1))
        ));
        assert_eq!(d.outputs[0].unit, "lbf");
        assert_eq!(d.sha256.len(), 64);
    }

    #[test]
    fn a_relative_program_path_is_resolved_against_the_folder() {
        let d = read_text(&GOOD.replace("[\"python3\", \"knacke.py\"]", "[\"./model\", \"-q\"]"))
            .unwrap();
        assert_eq!(d.program, PathBuf::from("dir/./model"));
        assert_eq!(d.command, ["./model", "-q"]);
    }

    #[test]
    fn bounds_and_defaults_are_converted_to_si() {
        let d = read_text(&GOOD.replace("min = 0", "min = 1\ndefault = 2")).unwrap();
        let psf = 47.880_258_980_335_84;
        assert!(matches!(d.params[0].range.min, Bound::Inclusive(v) if (v - psf).abs() < 1e-9));
        assert!(
            matches!(d.params[0].presence, Presence::Default(Value::Number(v)) if (v - 2.0 * psf).abs() < 1e-9)
        );
    }

    fn error(text: &str) -> FileError {
        read_text(text).expect_err("refused")
    }

    #[test]
    fn an_unknown_key_is_located_with_a_suggestion() {
        let e = error(&GOOD.replace("title =", "titel ="));
        let loc = e.location.as_ref().unwrap();
        assert_eq!((loc.line, loc.column, loc.width), (3, 1, 5));
        assert!(e.message.contains("unknown key `titel`"), "{}", e.message);
        assert!(
            e.help.as_deref().unwrap().contains("did you mean `title`"),
            "{e:?}"
        );
        let e = error(&GOOD.replace("doc = \"opening force\"", "dco = \"opening force\""));
        assert!(
            e.help.as_deref().unwrap().contains("did you mean `doc`"),
            "{e:?}"
        );
        assert_eq!(e.location.unwrap().line, 22);
    }

    #[test]
    fn an_unknown_unit_is_named() {
        let e = error(&GOOD.replace("unit = \"lbf\"", "unit = \"lbff\""));
        assert!(e.message.contains("lbff"), "{}", e.message);
        assert_eq!(e.location.unwrap().line, 21);
        let e = error(&GOOD.replace("unit = \"lbf/ft^2\"", "unit = \"furlong\""));
        assert!(
            e.message.contains("furlong") && e.message.contains("`q`"),
            "{}",
            e.message
        );
    }

    #[test]
    fn a_builtin_name_is_refused_with_a_prefix_suggested() {
        let e = error(&GOOD.replace("user.knacke", "parachute.linear"));
        assert!(e.message.contains("built-in"), "{}", e.message);
        assert!(e.help.unwrap().contains("user.parachute.linear"));
        let e = error(&GOOD.replace("user.knacke", "formula"));
        assert!(e.message.contains("built-in"), "{}", e.message);
    }

    #[test]
    fn bad_values_are_refused_where_they_are() {
        for (from, to, says) in [
            ("timeout_s = 5", "timeout_s = 0", "timeout_s"),
            ("timeout_s = 5", "timeout_s = 5\nworkers = 0", "workers"),
            ("[\"python3\", \"knacke.py\"]", "[]", "command"),
            (
                "kind = \"choice\"",
                "kind = \"chioce\"",
                "did you mean `choice`",
            ),
            ("default = \"ringslot\"", "default = \"cross\"", "default"),
            ("min = 0", "min = 0\nmax = -1", "below"),
            ("name = \"canopy\"", "name = \"q\"", "twice"),
            ("name = \"F_o\"", "name = \"F o\"", "cannot name"),
            ("unit = \"lbf/ft^2\"\n", "", "no `unit`"),
            ("title = \"Knacke\"", "title = 3", "invalid type"),
        ] {
            assert!(GOOD.contains(from), "{from}");
            let e = error(&GOOD.replacen(from, to, 1));
            let all = format!("{} {}", e.message, e.help.clone().unwrap_or_default());
            assert!(all.contains(says), "{from} → {to}: {all}");
            assert!(e.location.is_some(), "{from} → {to}: located");
        }
    }

    #[test]
    fn a_declaration_without_outputs_is_refused() {
        let text = GOOD.split("[[outputs]]").next().unwrap();
        assert!(error(text).message.contains("no `[[outputs]]`"));
    }
}
