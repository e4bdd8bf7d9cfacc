//! `casebook diff` end to end: report folders made by real runs, then edited.

mod common;
use common::*;
use std::path::Path;

fn run_matrix(dir: &Path, name: &str, body: &str, out: &str) {
    let sub = dir.join(name);
    std::fs::create_dir_all(&sub).unwrap();
    write(&sub, "m.csv", body);
    let o = casebook(dir, &[&format!("{name}/m.csv"), "-o", out]);
    assert!(code(&o) <= 1, "{}", stderr(&o));
}

const BASE: &str = "# chart: M | x=tf_T | y=M | by=n\ncase,solver,n,tf_T\na,parachute.linear,2,1\nb,parachute.linear,2,0.5\nc,parachute.linear,3,2\n";

fn base_reports() -> tempfile::TempDir {
    let t = tempfile::tempdir().unwrap();
    run_matrix(t.path(), "old", BASE, "old_report");
    run_matrix(t.path(), "same", BASE, "same_report");
    t
}

#[test]
fn identical_reports_are_equal() {
    let t = base_reports();
    let o = casebook(t.path(), &["diff", "old_report", "same_report"]);
    assert_eq!(code(&o), 0, "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("no differences beyond tolerance"));
}

#[test]
fn changes_cases_and_statuses_are_listed() {
    let t = base_reports();
    // b's n changes (input and outputs), c is removed, d added, a fails.
    run_matrix(
        t.path(),
        "new",
        "# chart: M | x=tf_T | y=M | by=n\ncase,solver,n,tf_T\na,parachute.linear,-2,1\nb,parachute.linear,2.5,0.5\nd,parachute.linear,3,2\n",
        "new_report",
    );
    let o = casebook(
        t.path(),
        &["diff", "old_report", "new_report", "--html", "diffpage"],
    );
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let s = stdout(&o);
    for needle in [
        "- case c",
        "+ case d",
        "status a: ok → error",
        "n [-]",
        "M [-]",
        "input changes",
        "output changes",
    ] {
        assert!(s.contains(needle), "`{needle}` missing from:\n{s}");
    }
    // Only b's outputs are compared (a failed on one side).
    assert!(!s.contains("a  M [-]"), "{s}");
    let page = std::fs::read_to_string(t.path().join("diffpage/index.html")).unwrap();
    assert!(page.contains("Outputs changed"));
    // The chart changed, so an overlay with old (dashed) and new curves exists.
    let svg = std::fs::read_to_string(t.path().join("diffpage/m-chart-1.svg")).unwrap();
    assert!(
        svg.contains("old: n = 2") && svg.contains("new: n = 2.5"),
        "overlay legend missing"
    );

    let md = stdout(&casebook(
        t.path(),
        &["diff", "old_report", "new_report", "--format", "md"],
    ));
    assert!(md.starts_with("## casebook diff"));
    assert!(md.contains("| b | M \\[-\\] |"), "{md}");

    let js = stdout(&casebook(
        t.path(),
        &["diff", "old_report", "new_report", "--format", "json"],
    ));
    let v: serde_json::Value = serde_json::from_str(&js).unwrap();
    assert_eq!(v["equal"], false);
    let m = &v["matrices"][0];
    assert_eq!(m["cases_added"][0], "d");
    assert_eq!(m["cases_removed"][0], "c");
    assert_eq!(m["status_changes"][0]["case"], "a");
    let outs = m["output_changes"].as_array().unwrap();
    assert!(outs.iter().all(|c| c["case"] == "b"));
    let mc = outs.iter().find(|c| c["column"] == "M [-]").unwrap();
    let (old, new) = (mc["old"].as_f64().unwrap(), mc["new"].as_f64().unwrap());
    assert!((mc["abs"].as_f64().unwrap() - (new - old).abs()).abs() < 1e-15);
}

/// Rewrite the M value of case `b` in a results.csv, scaled by `factor`.
fn scale_m(report: &Path, factor: f64) {
    let p = report.join("m/results.csv");
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_path(&p)
        .unwrap();
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    let k = rows[0].iter().position(|h| h == "M [-]").unwrap();
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::CRLF)
        .from_path(&p)
        .unwrap();
    for row in rows {
        let mut cells: Vec<String> = row.iter().map(str::to_string).collect();
        if cells[0] == "b" {
            let m: f64 = cells[k].parse().unwrap();
            cells[k] = (m * factor).to_string();
        }
        w.write_record(&cells).unwrap();
    }
    w.flush().unwrap();
}

#[test]
fn tolerances_decide_what_is_a_change() {
    let t = base_reports();
    // 1e-12 relative: last-digit noise, inside the default rtol of 1e-9.
    scale_m(&t.path().join("same_report"), 1.0 + 1e-12);
    assert_eq!(
        code(&casebook(t.path(), &["diff", "old_report", "same_report"])),
        0
    );
    // 1e-6 relative: a real change by default ...
    scale_m(&t.path().join("same_report"), 1.0 + 1e-6);
    let o = casebook(t.path(), &["diff", "old_report", "same_report"]);
    assert_eq!(code(&o), 1);
    assert!(stdout(&o).contains("M [-]"));
    // ... accepted by a looser global or per-column tolerance, not by another column's.
    assert_eq!(
        code(&casebook(
            t.path(),
            &["diff", "old_report", "same_report", "--rtol", "1e-5"]
        )),
        0
    );
    assert_eq!(
        code(&casebook(
            t.path(),
            &["diff", "old_report", "same_report", "--tol", "M=1e-5"]
        )),
        0
    );
    assert_eq!(
        code(&casebook(
            t.path(),
            &["diff", "old_report", "same_report", "--tol", "T=1e-5"]
        )),
        1
    );
    write(t.path(), "tol.txt", "# column rtol atol\nM 1e-5 0\n");
    assert_eq!(
        code(&casebook(
            t.path(),
            &["diff", "old_report", "same_report", "--tol-file", "tol.txt"]
        )),
        0
    );
    // A bad tolerance is a usage error.
    assert_eq!(
        code(&casebook(
            t.path(),
            &["diff", "old_report", "same_report", "--tol", "M"]
        )),
        2
    );
}

#[test]
fn unreadable_reports_are_errors() {
    let t = base_reports();
    let o = casebook(t.path(), &["diff", "old_report", "missing"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("missing is not a folder"),
        "{}",
        stderr(&o)
    );
    // A truncated table is refused, not compared.
    let p = t.path().join("same_report/m/results.csv");
    let bytes = std::fs::read(&p).unwrap();
    std::fs::write(&p, &bytes[..bytes.len() - 20]).unwrap();
    let o = casebook(t.path(), &["diff", "old_report", "same_report"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("results.csv: not a casebook results table"),
        "{}",
        stderr(&o)
    );
    // Another results-format version is refused, not misread.
    let m = t.path().join("old_report/manifest.json");
    let version = format!("\"format_version\": {}", casebook::format::FORMAT_VERSION);
    let text = std::fs::read_to_string(&m)
        .unwrap()
        .replace(&version, "\"format_version\": 99");
    std::fs::write(&m, text).unwrap();
    let o = casebook(t.path(), &["diff", "old_report", "old_report"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("format version 99"), "{}", stderr(&o));
}

#[test]
fn markdown_is_truncated() {
    use casebook::diff::{Change, Diff, MatrixDiff, read::Value, render};
    let changes: Vec<Change> = (0..50_000)
        .map(|i| Change {
            case: format!("case{i}"),
            column: "M [-]".into(),
            role: "output".into(),
            old: Value::Number(1.0),
            new: Value::Number(2.0),
            abs: Some(1.0),
            rel: Some(0.5),
        })
        .collect();
    let d = Diff {
        matrices: vec![MatrixDiff {
            name: "big".into(),
            output_changes: changes,
            ..MatrixDiff::default()
        }],
        ..Diff::default()
    };
    let md = render::markdown(&d);
    assert!(md.len() < render::MARKDOWN_LIMIT);
    assert!(md.contains(" more lines"));
    let small = render::markdown_limited(&d, 2_000);
    assert!(
        small.len() <= 2_000 && small.ends_with("more lines\n"),
        "{small}"
    );
}

#[test]
fn reordered_rows_compare_by_id() {
    let t = base_reports();
    // The same cases in another order: no differences.
    run_matrix(
        t.path(),
        "shuffled",
        "# chart: M | x=tf_T | y=M | by=n\ncase,solver,n,tf_T\nc,parachute.linear,3,2\na,parachute.linear,2,1\nb,parachute.linear,2,0.5\n",
        "shuffled_report",
    );
    let o = casebook(t.path(), &["diff", "old_report", "shuffled_report"]);
    assert_eq!(code(&o), 0, "{}{}", stdout(&o), stderr(&o));
    // Reordered with one case removed, one added and one failing.
    run_matrix(
        t.path(),
        "moved",
        "# chart: M | x=tf_T | y=M | by=n\ncase,solver,n,tf_T\ne,parachute.linear,3,2\nb,parachute.linear,-2,0.5\na,parachute.linear,2,1\n",
        "moved_report",
    );
    let js = stdout(&casebook(
        t.path(),
        &["diff", "old_report", "moved_report", "--format", "json"],
    ));
    let v: serde_json::Value = serde_json::from_str(&js).unwrap();
    let m = &v["matrices"][0];
    assert_eq!(m["cases_added"], serde_json::json!(["e"]));
    assert_eq!(m["cases_removed"], serde_json::json!(["c"]));
    assert_eq!(m["status_changes"][0]["case"], "b");
    assert_eq!(m["status_changes"][0]["new"], "error");
    assert_eq!(m["compared"], 2);
    // The flip back is a status change too.
    let js = stdout(&casebook(
        t.path(),
        &["diff", "moved_report", "old_report", "--format", "json"],
    ));
    let v: serde_json::Value = serde_json::from_str(&js).unwrap();
    assert_eq!(v["matrices"][0]["status_changes"][0]["old"], "error");
}

#[test]
fn markdown_leaves_out_unchanged_matrices() {
    let t = tempfile::tempdir().unwrap();
    let two = |dir: &str, b_n: &str| {
        let sub = t.path().join(dir);
        std::fs::create_dir_all(&sub).unwrap();
        write(&sub, "same.csv", BASE);
        write(
            &sub,
            "edited.csv",
            &BASE.replace(
                "b,parachute.linear,2,",
                &format!("b,parachute.linear,{b_n},"),
            ),
        );
        let o = casebook(t.path(), &[dir, "-o", &format!("{dir}_report")]);
        assert!(code(&o) <= 1, "{}", stderr(&o));
    };
    two("one", "2");
    two("two", "2.5");
    let md = stdout(&casebook(
        t.path(),
        &["diff", "one_report", "two_report", "--format", "md"],
    ));
    assert!(md.contains("### edited"), "{md}");
    assert!(!md.contains("### same"), "{md}");
    assert!(
        md.contains("1 of 2 matrices compared have no differences"),
        "{md}"
    );
}

#[test]
fn old_reports_are_refused_not_misread() {
    let t = base_reports();
    // A report of format version 1 (results.json, no schema) says so.
    let m = t.path().join("old_report/manifest.json");
    let version = format!("\"format_version\": {}", casebook::format::FORMAT_VERSION);
    let text = std::fs::read_to_string(&m).unwrap();
    assert!(text.contains(&version));
    std::fs::write(&m, text.replace(&version, "\"format_version\": 1")).unwrap();
    std::fs::remove_file(t.path().join("old_report/m/results.schema.json")).unwrap();
    let o = casebook(t.path(), &["diff", "old_report", "same_report"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("results format version 1, this casebook reads version"),
        "{}",
        stderr(&o)
    );
    // A current manifest without the schema beside the table: a clear error.
    std::fs::remove_file(t.path().join("same_report/m/results.schema.json")).unwrap();
    let o = casebook(t.path(), &["diff", "same_report", "same_report"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("results.schema.json: cannot read"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn results_json_is_opt_in() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "m.csv", BASE);
    assert_eq!(code(&casebook(t.path(), &["m.csv", "-o", "plain"])), 0);
    assert!(!t.path().join("plain/m/results.json").exists());
    assert!(t.path().join("plain/m/results.schema.json").is_file());
    assert_eq!(
        code(&casebook(t.path(), &["m.csv", "-o", "js", "--json"])),
        0
    );
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(t.path().join("js/m/results.json")).unwrap())
            .unwrap();
    assert_eq!(v["rows"].as_array().unwrap().len(), 3);
    let schema: serde_json::Value =
        serde_json::from_slice(&std::fs::read(t.path().join("js/m/results.schema.json")).unwrap())
            .unwrap();
    assert_eq!(schema["rows"], 3);
    assert_eq!(schema["columns"][4]["name"], "n");
    assert_eq!(schema["columns"][4]["role"], "input");
    // The JSON view carries the same columns as the schema.
    assert_eq!(v["columns"], schema["columns"]);
}
