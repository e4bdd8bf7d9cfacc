//! The JSON-lines protocol between casebook and a user solver's workers,
//! version [`VERSION`] (the README's "User solvers" section is the
//! contract):
//!
//! 1. A worker's first line announces it: `{"casebook_protocol": 1}`.
//! 2. casebook writes one request per line,
//!    `{"id": CASE, "inputs": {NAME: VALUE, …}}`: numbers in the SI unit of
//!    their dimension, integers as integers, choices as their names,
//!    booleans as `true`/`false`, an empty optional parameter as `null`.
//! 3. The worker answers each with one line, in order:
//!    `{"id": CASE, "outputs": {NAME: NUMBER|null, …}, "series": {NAME:
//!    [[x, y], …]}}` (`series` optional; `null`: the output does not apply
//!    to this case) or `{"id": CASE, "error": TEXT}`.
//! 4. At the end casebook closes the worker's stdin; the worker exits.

use super::declaration::SeriesDecl;
use crate::solver::{Inputs, OutputSpec, ParamKind, Series, Text, Value};
use serde_json::{Map, Value as Json};

/// The protocol version this casebook speaks.
pub const VERSION: u64 = 1;
/// Most points of one series accepted from a worker.
pub const MAX_SERIES_POINTS: usize = 1_000_000;
/// Characters of a worker's text quoted in a message.
const QUOTE_CHARS: usize = 200;

/// The request line for one case.
pub fn request(inputs: &Inputs<'_>) -> String {
    let mut values = Map::new();
    for (spec, v) in inputs.specs.iter().zip(inputs.values) {
        let json = match (v, &spec.kind) {
            (None, _) => Json::Null,
            (Some(Value::Number(x)), _) => {
                serde_json::Number::from_f64(*x).map_or(Json::Null, Json::Number)
            }
            (Some(Value::Integer(i)), _) => Json::from(*i),
            (Some(Value::Bool(b)), _) => Json::Bool(*b),
            (Some(Value::Choice(k)), ParamKind::Choice(names)) => names
                .get(*k)
                .map_or(Json::Null, |n| Json::String(n.to_string())),
            (Some(Value::Choice(k)), _) => Json::from(*k),
        };
        values.insert(spec.name.to_string(), json);
    }
    let mut line = Map::new();
    line.insert("id".into(), Json::String(inputs.case.to_string()));
    line.insert("inputs".into(), Json::Object(values));
    Json::Object(line).to_string()
}

/// Whether `line` is the announcement of protocol [`VERSION`]; the reason
/// otherwise.
pub fn handshake(line: &str) -> Result<(), String> {
    let v: Json = serde_json::from_str(line.trim()).map_err(|_| {
        format!(
            "its first line is not the announcement `{{\"casebook_protocol\": {VERSION}}}`: {}",
            quote(line)
        )
    })?;
    match v.get("casebook_protocol").and_then(Json::as_u64) {
        Some(VERSION) => Ok(()),
        Some(other) => Err(format!(
            "it speaks protocol version {other}; this casebook speaks version {VERSION}"
        )),
        None => Err(format!(
            "its first line is not the announcement `{{\"casebook_protocol\": {VERSION}}}`: {}",
            quote(line)
        )),
    }
}

/// How a reply was read.
#[derive(Debug, PartialEq)]
pub enum Reply {
    /// The case's outputs (SI, aligned with the declared outputs) and series.
    Solved(Vec<Option<f64>>, Vec<Series>),
    /// The model's own error for this case: the worker is fine.
    Failed(String),
    /// Not a reply to this request: the worker is restarted.
    Broken(String),
}

/// Read the reply line to the request for case `id`.
pub fn reply(line: &str, id: &str, outputs: &[OutputSpec], series: &[SeriesDecl]) -> Reply {
    let v: Json = match serde_json::from_str(line.trim()) {
        Ok(v) => v,
        Err(_) if non_finite_token(line) => {
            return Reply::Broken(format!(
                "it answered with a non-finite number (NaN and Infinity are not JSON): {}",
                quote(line)
            ));
        }
        Err(_) => {
            return Reply::Broken(format!(
                "it answered with a line that is not JSON: {}",
                quote(line)
            ));
        }
    };
    let Some(obj) = v.as_object() else {
        return Reply::Broken(format!(
            "it answered with JSON that is not an object: {}",
            quote(line)
        ));
    };
    match obj.get("id") {
        Some(Json::String(s)) if s == id => {}
        Some(other) => {
            return Reply::Broken(format!(
                "it answered for case {} instead of this one",
                quote(&other.to_string())
            ));
        }
        None => return Reply::Broken(format!("its answer has no `id`: {}", quote(line))),
    }
    if let Some(e) = obj.get("error") {
        let text = match e {
            Json::String(s) => s.clone(),
            other => other.to_string(),
        };
        return Reply::Failed(cut(&text, 2000));
    }
    let Some(Json::Object(given)) = obj.get("outputs") else {
        return Reply::Broken(format!(
            "its answer has neither `outputs` nor `error`: {}",
            quote(line)
        ));
    };
    if let Some(extra) = given
        .keys()
        .find(|k| !outputs.iter().any(|o| o.name == k.as_str()))
    {
        return Reply::Broken(format!(
            "it returned `{}`, which the declaration does not list",
            cut(extra, 80)
        ));
    }
    let mut values = Vec::with_capacity(outputs.len());
    for o in outputs {
        match given.get(o.name.as_ref()) {
            None => {
                return Reply::Broken(format!(
                    "it did not return the declared output `{}`",
                    o.name
                ));
            }
            Some(Json::Null) => values.push(None),
            Some(Json::Number(n)) => match n.as_f64() {
                Some(x) if x.is_finite() => values.push(Some(x)),
                _ => return Reply::Broken(format!("it returned a non-finite `{}`", o.name)),
            },
            Some(other) => {
                return Reply::Broken(format!(
                    "it returned `{}` = {}, which is not a number",
                    o.name,
                    quote(&other.to_string())
                ));
            }
        }
    }
    let mut out_series = Vec::new();
    match obj.get("series") {
        None | Some(Json::Null) => {}
        Some(Json::Object(given)) => {
            for (name, points) in given {
                let Some(decl) = series.iter().find(|s| s.name == *name) else {
                    return Reply::Broken(format!(
                        "it returned series `{}`, which the declaration does not list",
                        cut(name, 80)
                    ));
                };
                match read_points(points) {
                    Ok(points) => out_series.push(Series {
                        name: Text::Owned(decl.name.clone()),
                        x_label: Text::Owned(decl.x_label.clone()),
                        y_label: Text::Owned(decl.y_label.clone()),
                        points,
                    }),
                    Err(why) => return Reply::Broken(format!("series `{}`: {why}", decl.name)),
                }
            }
            // Declaration order, whatever order the worker wrote them in.
            out_series
                .sort_by_key(|s: &Series| series.iter().position(|d| d.name == s.name.as_ref()));
        }
        Some(_) => return Reply::Broken("its `series` is not an object of point lists".into()),
    }
    Reply::Solved(values, out_series)
}

fn read_points(v: &Json) -> Result<Vec<(f64, f64)>, String> {
    let Json::Array(items) = v else {
        return Err("not a list of [x, y] points".into());
    };
    if items.len() > MAX_SERIES_POINTS {
        return Err(format!("over {MAX_SERIES_POINTS} points"));
    }
    items
        .iter()
        .map(|p| match p.as_array().map(Vec::as_slice) {
            Some([x, y]) => match (x.as_f64(), y.as_f64()) {
                (Some(x), Some(y)) if x.is_finite() && y.is_finite() => Ok((x, y)),
                _ => Err("a point that is not two finite numbers".to_string()),
            },
            _ => Err("a point that is not [x, y]".to_string()),
        })
        .collect()
}

/// `NaN`, `Infinity` or `-Infinity` outside a string (as Python's
/// `json.dumps` writes them).
fn non_finite_token(line: &str) -> bool {
    let mut in_string = false;
    let mut escaped = false;
    let b = line.as_bytes();
    for (i, &c) in b.iter().enumerate() {
        if in_string {
            match c {
                _ if escaped => escaped = false,
                b'\\' => escaped = true,
                b'"' => in_string = false,
                _ => {}
            }
        } else if c == b'"' {
            in_string = true;
        } else if b[i..].starts_with(b"NaN") || b[i..].starts_with(b"Infinity") {
            return true;
        }
    }
    false
}

/// `text` cut to `n` characters, with `…` when cut.
fn cut(text: &str, n: usize) -> String {
    let mut s: String = text.chars().take(n).collect();
    if s.len() < text.len() {
        s.push('…');
    }
    s
}

/// A worker's text, quoted and cut short for a message.
fn quote(text: &str) -> String {
    format!(
        "`{}`",
        cut(text.trim_end_matches(['\n', '\r']), QUOTE_CHARS)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::{ParamSpec, Presence, Range};
    use crate::units::dims;

    fn outputs() -> Vec<OutputSpec> {
        ["F", "X1"]
            .map(|n| OutputSpec {
                name: Text::Borrowed(n),
                unit: Text::Borrowed("N"),
                doc: Text::Borrowed(""),
            })
            .to_vec()
    }

    fn series() -> Vec<SeriesDecl> {
        vec![SeriesDecl {
            name: "h".into(),
            x_label: "t".into(),
            y_label: "F".into(),
        }]
    }

    #[test]
    fn a_request_carries_the_case_and_its_si_inputs() {
        let specs = vec![
            ParamSpec {
                name: Text::Borrowed("q"),
                kind: ParamKind::Number(&dims::PRESSURE),
                presence: Presence::Required,
                range: Range::ANY,
                doc: Text::Borrowed(""),
            },
            ParamSpec {
                name: Text::Borrowed("canopy"),
                kind: ParamKind::Choice(crate::solver::Choices::Owned(vec![
                    "a\"b".into(),
                    "c".into(),
                ])),
                presence: Presence::Optional,
                range: Range::ANY,
                doc: Text::Borrowed(""),
            },
            ParamSpec {
                name: Text::Borrowed("n"),
                kind: ParamKind::Integer,
                presence: Presence::Optional,
                range: Range::ANY,
                doc: Text::Borrowed(""),
            },
        ];
        let values = [Some(Value::Number(1915.2)), Some(Value::Choice(0)), None];
        let line = request(&Inputs {
            case: "fig3.\"1\"",
            specs: &specs,
            values: &values,
        });
        let v: Json = serde_json::from_str(&line).unwrap();
        assert_eq!(v["id"], "fig3.\"1\"", "the id is escaped, not spliced");
        assert_eq!(v["inputs"]["q"], 1915.2);
        assert_eq!(v["inputs"]["canopy"], "a\"b");
        assert_eq!(v["inputs"]["n"], Json::Null);
        assert!(!line.contains('\n'));
    }

    #[test]
    fn the_handshake_names_the_version() {
        assert_eq!(handshake("{\"casebook_protocol\": 1}\n"), Ok(()));
        assert!(
            handshake("{\"casebook_protocol\": 2}")
                .unwrap_err()
                .contains("version 2")
        );
        assert!(handshake("hello").unwrap_err().contains("`hello`"));
        assert!(handshake("{}").is_err());
    }

    #[test]
    fn a_good_reply_gives_si_outputs_and_series() {
        let r = reply(
            r#"{"id": "c1", "outputs": {"X1": null, "F": 12.5}, "series": {"h": [[0, 1], [1, 2.5]]}}"#,
            "c1",
            &outputs(),
            &series(),
        );
        let Reply::Solved(v, s) = r else {
            panic!("{r:?}")
        };
        assert_eq!(v, [Some(12.5), None]);
        assert_eq!(s[0].points, [(0.0, 1.0), (1.0, 2.5)]);
        assert_eq!(s[0].y_label, "F");
        assert_eq!(
            reply(
                r#"{"id":"c1","error":"no convergence"}"#,
                "c1",
                &outputs(),
                &series()
            ),
            Reply::Failed("no convergence".into())
        );
    }

    #[test]
    fn every_bad_reply_is_broken_with_its_reason() {
        for (line, says) in [
            ("Traceback (most recent call last):", "not JSON: `Traceback"),
            (
                r#"{"id": "c1", "outputs": {"F": NaN, "X1": 1}}"#,
                "non-finite",
            ),
            (
                r#"{"id": "c1", "outputs": {"F": Infinity, "X1": 1}}"#,
                "non-finite",
            ),
            (
                r#"{"id": "c1", "outputs": {"F": 1}}"#,
                "declared output `X1`",
            ),
            (
                r#"{"id": "c1", "outputs": {"F": 1, "X1": 1, "G": 2}}"#,
                "`G`",
            ),
            (
                r#"{"id": "c1", "outputs": {"F": "1", "X1": 1}}"#,
                "not a number",
            ),
            (
                r#"{"id": "c2", "outputs": {"F": 1, "X1": 1}}"#,
                "`\"c2\"` instead",
            ),
            (r#"{"outputs": {"F": 1, "X1": 1}}"#, "no `id`"),
            (r#"{"id": "c1"}"#, "neither"),
            (r#"[1, 2]"#, "not an object"),
            (
                r#"{"id": "c1", "outputs": {"F": 1, "X1": 1}, "series": {"k": []}}"#,
                "series `k`",
            ),
            (
                r#"{"id": "c1", "outputs": {"F": 1, "X1": 1}, "series": {"h": [[1]]}}"#,
                "[x, y]",
            ),
            (
                r#"{"id": "c1", "outputs": {"F": 1e999, "X1": 1}}"#,
                "not JSON",
            ),
        ] {
            match reply(line, "c1", &outputs(), &series()) {
                Reply::Broken(why) => assert!(why.contains(says), "{line}: {why}"),
                other => panic!("{line}: {other:?}"),
            }
        }
        let long = "x".repeat(5000);
        let Reply::Broken(why) = reply(&long, "c1", &outputs(), &series()) else {
            panic!()
        };
        assert!(
            why.chars().count() < 300,
            "quoted text is cut: {}",
            why.len()
        );
        assert!(
            !non_finite_token(r#"{"error": "got NaN"}"#),
            "inside a string it is text"
        );
    }
}
