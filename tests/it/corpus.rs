//! The malformed/awkward input corpus (`tests/corpus/`, see its README): every
//! matrix file there is run through the real binary in a fresh temp folder and
//! checked against its sidecar `.expect` file, by group:
//!
//! * `ok_*.csv` — exit 0, every row `status=ok`, the listed values;
//! * `reject_*.csv` — exit 2, the `--> FILE:LINE[:COL]` position and the listed
//!   texts on stderr, and nothing written (no `out`, no `.out.tmp-*`);
//! * `caseerr_*.csv` — exit 1, every row kept, the listed statuses, messages
//!   and values.
//!
//! Files that show a known product bug are listed in [`KNOWN_BUGS`]: the walk
//! skips them and an `#[ignore = "BUG: …"]` test per bug runs them with the
//! same checks, so `cargo test --test it corpus:: -- --ignored` shows the bugs.
//!
//! Hand-computed values in the sidecars use these closed forms of the
//! infinite-mass model ξ'' + ω²ξ = ω² f(t/t_f), f = (t/t_f)^n, in τ = ωt and
//! a = ω t_f (E is increasing while filling, so M = 1 + the amplitude of the
//! free oscillation after t_f):
//!
//! * n = 1: E = (τ − sin τ)/a while filling, M = 1 + 2|sin(a/2)|/a;
//! * n = 2: E = (τ² − 2 + 2 cos τ)/a², A = E(a) − 1 = 2(cos a − 1)/a²,
//!   B = E'(a) = 2(a − sin a)/a², M = 1 + √(A² + B²); at integer t_f/T = x,
//!   A = 0 and M = 1 + 1/(πx), with the peak a quarter period after t_f.

use crate::common::*;
use std::path::{Path, PathBuf};
use std::process::Output;

/// Corpus files that show a product bug: skipped by the walk, run by the
/// ignored tests below.
const KNOWN_BUGS: &[&str] = &[];

/// Relative tolerance for numeric checks (hand-computed values in closed form
/// against the solver's own path).
const REL_TOL: f64 = 1e-9;

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus")
}

fn corpus_files() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(corpus_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".csv"))
        .collect();
    names.sort();
    names
}

/// Run `casebook NAME -o out` in a fresh temp folder holding only `bytes` as `NAME`.
fn run_in_temp(name: &str, bytes: &[u8]) -> (tempfile::TempDir, Output) {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join(name), bytes).unwrap();
    let o = casebook(t.path(), &[name, "-o", "out"]);
    (t, o)
}

fn sidecar(name: &str) -> Result<String, String> {
    let p = corpus_dir().join(name.replace(".csv", ".expect"));
    std::fs::read_to_string(&p).map_err(|e| format!("no sidecar {}: {e}", p.display()))
}

/// Check one corpus file; every problem found is returned, not just the first.
fn check_corpus_file(name: &str) -> Vec<String> {
    let bytes = std::fs::read(corpus_dir().join(name)).unwrap();
    let expect = match sidecar(name) {
        Ok(s) => s,
        Err(e) => return vec![e],
    };
    let (t, o) = run_in_temp(name, &bytes);
    let mut fails = Vec::new();
    let err = stderr(&o);
    if err.contains("panicked") {
        fails.push(format!("stderr has a panic:\n{err}"));
    }
    if name.starts_with("reject_") {
        let mut lines = expect.lines();
        let position = lines.next().unwrap_or("").trim().to_string();
        let texts: Vec<String> = lines
            .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
            .map(str::to_string)
            .collect();
        check_rejection(t.path(), name, &o, &position, &texts, &mut fails);
    } else if name.starts_with("ok_") || name.starts_with("caseerr_") {
        check_results(t.path(), name, &o, &expect, &mut fails);
    } else {
        fails.push("file name has none of the prefixes ok_, reject_, caseerr_".into());
    }
    fails
}

/// A file error: exit 2, the position as the `-->` line, the texts, nothing written.
fn check_rejection(
    dir: &Path,
    name: &str,
    o: &Output,
    position: &str,
    texts: &[String],
    fails: &mut Vec<String>,
) {
    let err = stderr(o);
    if code(o) != 2 {
        fails.push(format!(
            "exit code {} instead of 2; stderr:\n{err}",
            code(o)
        ));
    }
    if !position.starts_with(name) {
        fails.push(format!(
            "sidecar position `{position}` does not start with the file name"
        ));
    }
    // Exactly this position: `f.csv:2` must not be satisfied by `f.csv:2:20`.
    if !err.lines().any(|l| l.trim() == format!("--> {position}")) {
        fails.push(format!(
            "stderr lacks the position `--> {position}`:\n{err}"
        ));
    }
    for text in texts {
        if !err.contains(text.as_str()) {
            fails.push(format!("stderr lacks `{text}`:\n{err}"));
        }
    }
    let left: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != name)
        .collect();
    if !left.is_empty() {
        // Covers `out` and the hidden `.out.tmp-*` staging folder.
        fails.push(format!("a rejected file left files behind: {left:?}"));
    }
}

/// One expected results row from an `ok_`/`caseerr_` sidecar.
struct ExpectedRow {
    id: String,
    status: String,
    /// Substrings the message must contain (`~TEXT`).
    message: Vec<String>,
    /// `(column header, value)`; an empty value is an empty cell.
    values: Vec<(String, String)>,
}

fn unescape(s: &str) -> String {
    s.replace("\\n", "\n").replace("\\t", "\t")
}

fn parse_rows(expect: &str) -> Result<Vec<ExpectedRow>, String> {
    let mut rows = Vec::new();
    for line in expect.lines() {
        if line.trim().is_empty() || line.starts_with('#') {
            continue;
        }
        let mut fields = line.split('\t');
        let id = unescape(fields.next().unwrap());
        let status = fields
            .next()
            .ok_or(format!("sidecar line without a status: {line}"))?;
        let mut row = ExpectedRow {
            id,
            status: status.to_string(),
            message: Vec::new(),
            values: Vec::new(),
        };
        for f in fields {
            if let Some(text) = f.strip_prefix('~') {
                row.message.push(text.to_string());
            } else if let Some((col, value)) = f.split_once('=') {
                row.values.push((col.to_string(), value.to_string()));
            } else {
                return Err(format!(
                    "sidecar check `{f}` is neither `~TEXT` nor `COL=VALUE`"
                ));
            }
        }
        rows.push(row);
    }
    Ok(rows)
}

fn close(got: f64, want: f64) -> bool {
    got == want || (got - want).abs() <= REL_TOL * want.abs().max(f64::MIN_POSITIVE)
}

/// A file that parses: exit 0 (`ok_`) or 1 (`caseerr_`), every row kept in
/// order with the expected status, message and values.
fn check_results(dir: &Path, name: &str, o: &Output, expect: &str, fails: &mut Vec<String>) {
    let want_ok = name.starts_with("ok_");
    let want_code = if want_ok { 0 } else { 1 };
    let err = stderr(o);
    if code(o) != want_code {
        fails.push(format!(
            "exit code {} instead of {want_code}; stderr:\n{err}",
            code(o)
        ));
        return;
    }
    let expected = match parse_rows(expect) {
        Ok(r) => r,
        Err(e) => return fails.push(e),
    };
    if expected.is_empty() {
        return fails.push("the sidecar lists no rows".into());
    }
    let stem = name.trim_end_matches(".csv");
    let results = dir.join("out").join(stem).join("results.csv");
    let text = match std::fs::read_to_string(&results) {
        Ok(t) => t,
        Err(e) => return fails.push(format!("cannot read {}: {e}", results.display())),
    };
    let mut reader = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_string)
        .collect();
    if header[..4] != ["case", "solver", "status", "message"] {
        fails.push(format!("results.csv header starts {:?}", &header[..4]));
    }
    let rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    let ids: Vec<&str> = rows.iter().map(|r| &r[0]).collect();
    let want_ids: Vec<&str> = expected.iter().map(|r| r.id.as_str()).collect();
    if ids != want_ids {
        fails.push(format!("case ids {ids:?}, expected {want_ids:?}"));
        return;
    }
    let json =
        std::fs::read_to_string(dir.join("out").join(stem).join("results.schema.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&json).unwrap();
    if json["rows"].as_u64() != Some(rows.len() as u64) {
        fails.push("results.schema.json does not count the results.csv rows".into());
    }
    if !want_ok && !expected.iter().any(|r| r.status == "error") {
        fails.push("a caseerr_ sidecar must expect at least one error row".into());
    }
    for (row, want) in rows.iter().zip(&expected) {
        let id = &want.id;
        if want_ok && want.status != "ok" {
            fails.push(format!("{id}: an ok_ sidecar may only expect ok rows"));
        }
        if &row[1] != "parachute.linear" {
            fails.push(format!("{id}: solver `{}`", &row[1]));
        }
        if row[2] != *want.status {
            fails.push(format!(
                "{id}: status `{}` (message `{}`), expected `{}`",
                &row[2], &row[3], want.status
            ));
        }
        let message = &row[3];
        if want.status == "ok" && !message.is_empty() {
            fails.push(format!("{id}: ok row with message `{message}`"));
        }
        if want.status == "error" && want.message.is_empty() {
            fails.push(format!(
                "{id}: the sidecar must say what the error message names"
            ));
        }
        for text in &want.message {
            if !message.contains(text.as_str()) {
                fails.push(format!("{id}: message `{message}` lacks `{text}`"));
            }
        }
        for (col, value) in &want.values {
            let Some(k) = header.iter().position(|h| h == col) else {
                fails.push(format!("{id}: no column `{col}` in {header:?}"));
                continue;
            };
            let got = &row[k];
            let ok = match (value.parse::<f64>(), got.parse::<f64>()) {
                _ if value.is_empty() => got.is_empty(),
                (Ok(w), Ok(g)) => close(g, w),
                (Ok(_), Err(_)) => false,
                (Err(_), _) => got == value,
            };
            if !ok {
                fails.push(format!("{id}: `{col}` is `{got}`, expected `{value}`"));
            }
        }
    }
}

#[test]
fn corpus_files_behave_as_their_group_says() {
    let files = corpus_files();
    let mut per_group = [0usize; 3];
    let mut report = Vec::new();
    for name in &files {
        for (i, p) in ["ok_", "reject_", "caseerr_"].iter().enumerate() {
            if name.starts_with(p) {
                per_group[i] += 1;
            }
        }
        if KNOWN_BUGS.contains(&name.as_str()) {
            continue;
        }
        for f in check_corpus_file(name) {
            report.push(format!("{name}: {f}"));
        }
    }
    assert!(
        per_group.iter().all(|&n| n >= 10),
        "expected at least 10 files per group, got ok/reject/caseerr = {per_group:?}"
    );
    assert!(
        report.is_empty(),
        "{} corpus failure(s):\n\n{}",
        report.len(),
        report.join("\n\n")
    );
}

#[test]
fn every_corpus_file_has_a_sidecar_and_every_sidecar_a_file() {
    let dir = corpus_dir();
    let mut problems = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().into_owned();
        let (stem, other) = if let Some(stem) = n.strip_suffix(".csv") {
            (stem, "expect")
        } else if let Some(stem) = n.strip_suffix(".expect") {
            (stem, "csv")
        } else {
            continue;
        };
        if !dir.join(format!("{stem}.{other}")).is_file() {
            problems.push(format!("{n} has no .{other}"));
        }
    }
    for bug in KNOWN_BUGS {
        if !dir.join(bug).is_file() {
            problems.push(format!(
                "KNOWN_BUGS lists {bug}, which is not in the corpus"
            ));
        }
    }
    assert!(problems.is_empty(), "{problems:?}");
}

/// The corpus files of one bug, with the walk's checks.
fn assert_corpus_files(names: &[&str]) {
    let mut report = Vec::new();
    for name in names {
        for f in check_corpus_file(name) {
            report.push(format!("{name}: {f}"));
        }
    }
    assert!(report.is_empty(), "{}", report.join("\n\n"));
}

#[test]
fn regression_header_only_error_has_no_line() {
    assert_corpus_files(&[
        "reject_header_only.csv",
        "reject_header_and_comments_only.csv",
    ]);
}

#[test]
fn regression_unclosed_quote_at_end_of_file_is_accepted() {
    assert_corpus_files(&["reject_unbalanced_quote_in_last_field.csv"]);
}

#[test]
fn regression_crlf_line_numbers_are_off_by_one() {
    assert_corpus_files(&["reject_crlf_position.csv", "caseerr_crlf_line_numbers.csv"]);
}

#[test]
fn regression_header_errors_point_at_a_skipped_row_above_the_header() {
    assert_corpus_files(&["reject_empty_row_before_header.csv"]);
}

#[test]
fn regression_position_after_a_multiline_field() {
    assert_corpus_files(&["reject_error_after_multiline_case_id.csv"]);
}

#[test]
fn regression_juxtaposed_unit_symbols_are_multiplied() {
    assert_corpus_files(&["reject_unit_juxtaposed_symbols.csv"]);
}

// ---------------------------------------------------------------------------
// Generated files: bytes that should not be committed as text.

/// Run generated bytes and apply the `reject_` checks.
fn assert_rejected(name: &str, bytes: &[u8], position: &str, texts: &[&str]) -> String {
    let (t, o) = run_in_temp(name, bytes);
    let mut fails = Vec::new();
    let err = stderr(&o);
    if err.contains("panicked") {
        fails.push("stderr has a panic".to_string());
    }
    let texts: Vec<String> = texts.iter().map(|s| s.to_string()).collect();
    check_rejection(t.path(), name, &o, position, &texts, &mut fails);
    // Keep the failure output readable when stderr is huge.
    let shown: String = err.chars().take(2000).collect();
    assert!(
        fails.is_empty(),
        "{name}: {}\n(stderr starts: {shown})",
        fails.join("\n").chars().take(4000).collect::<String>()
    );
    err
}

#[test]
fn non_utf8_bytes_are_a_file_error_at_the_byte() {
    // Latin-1 `é` in a case id (a file saved as "CSV" by an old Excel).
    assert_rejected(
        "latin1_case_id.csv",
        b"case,solver,n,tf_T\ncaf\xe9,parachute.linear,2,1\n",
        "latin1_case_id.csv:2:4",
        &["invalid UTF-8 (byte 0xE9)", "save the file as UTF-8"],
    );
    // Latin-1 `°` in a header unit.
    assert_rejected(
        "latin1_degree.csv",
        b"case,solver,n,tf_T,t_f [\xb0F]\na,parachute.linear,2,1,\n",
        "latin1_degree.csv:1:25",
        &["invalid UTF-8 (byte 0xB0)"],
    );
    // UTF-16LE with its BOM (Excel's "Unicode text").
    let utf16: Vec<u8> = [0xFF, 0xFE]
        .into_iter()
        .chain(
            "case,solver,n,tf_T\n"
                .encode_utf16()
                .flat_map(u16::to_le_bytes),
        )
        .collect();
    assert_rejected(
        "utf16.csv",
        &utf16,
        "utf16.csv:1:1",
        &["invalid UTF-8 (byte 0xFF)"],
    );
    // A stray byte on a later CRLF line, after valid multi-byte text (`ü`).
    assert_rejected(
        "late_byte.csv",
        b"case,solver,n,tf_T\r\n\xc3\xbc,parachute.linear,2,1\r\nb,parachute.linear,2,1\xff\r\n",
        "late_byte.csv:3:23",
        &["invalid UTF-8 (byte 0xFF)"],
    );
    // A truncated multi-byte sequence at the very end of the file.
    assert_rejected(
        "truncated.csv",
        b"case,solver,n,tf_T\na,parachute.linear,2,1\nb\xc3",
        "truncated.csv:3:2",
        &["invalid UTF-8 (byte 0xC3)"],
    );
}

#[test]
fn regression_non_utf8_column_counts_the_bom() {
    // `case,solver,n [` is 15 characters: the bad byte is column 16, as a unit
    // error there would be (the BOM is not a column; see ok_utf8_bom.csv).
    assert_rejected(
        "bom_latin1.csv",
        b"\xef\xbb\xbfcase,solver,n [\xb0],tf_T\na,parachute.linear,2,1\n",
        "bom_latin1.csv:1:16",
        &["invalid UTF-8 (byte 0xB0)"],
    );
}

const TEN_MB: usize = 10_000_000;

fn ten_megabyte_cells() -> Vec<(&'static str, Vec<u8>, &'static str)> {
    let mut number = b"case,solver,n,tf_T\na,parachute.linear,2,".to_vec();
    number.extend(std::iter::repeat_n(b'1', TEN_MB));
    number.push(b'\n');
    let mut id = b"case,solver,n,tf_T\n".to_vec();
    id.extend(std::iter::repeat_n(b'x', TEN_MB));
    id.extend(b",parachute.linear,2,1\n");
    // A quoted cell with commas and line breaks inside it.
    let mut quoted = b"case,solver,n,tf_T\na,\"".to_vec();
    quoted.extend(b"parachute.linear,\n".iter().cycle().take(TEN_MB));
    quoted.extend(b"\",2,1\n");
    vec![
        ("big_number.csv", number, "big_number.csv:2:22"),
        ("big_id.csv", id, "big_id.csv:2:1"),
        ("big_quoted.csv", quoted, "big_quoted.csv:2:3"),
    ]
}

#[test]
fn a_ten_megabyte_cell_is_a_file_error() {
    for (name, bytes, position) in ten_megabyte_cells() {
        assert_rejected(
            name,
            &bytes,
            position,
            &["cell of 10000000 bytes is over the limit of 1048576 bytes"],
        );
    }
}

#[test]
fn regression_ten_megabyte_cell_floods_stderr() {
    for (name, bytes, position) in ten_megabyte_cells() {
        let err = assert_rejected(name, &bytes, position, &["over the limit"]);
        assert!(err.len() < 4096, "{name}: {} bytes on stderr", err.len());
    }
}

#[test]
fn a_cell_just_under_the_limit_is_not_a_size_error() {
    // 1 MiB exactly is allowed; the (long) id is then a valid case.
    let mut bytes = b"case,solver,n,tf_T\n".to_vec();
    bytes.extend(std::iter::repeat_n(b'x', 1 << 20));
    bytes.extend(b",parachute.linear,2,1\n");
    let (t, o) = run_in_temp("mib.csv", &bytes);
    assert_eq!(
        code(&o),
        0,
        "{}",
        stderr(&o).chars().take(2000).collect::<String>()
    );
    let csv = std::fs::read_to_string(t.path().join("out/mib/results.csv")).unwrap();
    let row = csv.lines().nth(1).unwrap();
    assert!(row.starts_with(&format!("{},parachute.linear,ok,", "x".repeat(1 << 20))));
}
