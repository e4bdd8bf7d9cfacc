//! `casebook diff` end to end: report folders made by real runs, then edited.

use crate::common::*;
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
        "case c removed",
        "case d added",
        "1 case ok → error: a (first: line 3, column 3 `n`: -2 is out of range",
        "n [-] 2 → 2.5 in 1 case: b",
        "M [-]               1      all up",
        "largest changes (10 per column)",
    ] {
        assert!(s.contains(needle), "`{needle}` missing from:\n{s}");
    }
    // Only b's outputs are compared (a failed on one side).
    assert!(!s.contains("a     M [-]"), "{s}");
    let page = std::fs::read_to_string(t.path().join("diffpage/index.html")).unwrap();
    assert!(page.contains("Outputs changed") && page.contains("href=\"#m-m\""));
    // The chart changed, so an overlay with old (dashed) and new curves exists.
    let svg = std::fs::read_to_string(t.path().join("diffpage/m-chart-1.svg")).unwrap();
    assert!(
        svg.contains("old: n = 2") && svg.contains("new: n = 2.5"),
        "overlay legend missing"
    );
    // The full list beside the page: one line per difference.
    let list = std::fs::read_to_string(t.path().join("diffpage/differences.csv")).unwrap();
    assert!(list.starts_with("matrix,case,kind,column,old,new,abs,rel,message\n"));
    assert_eq!(list.lines().count(), 1 + 10, "{list}");
    assert!(
        list.contains("\nm,b,input,n [-],2.0,2.5,0.5,0.2,\n"),
        "{list}"
    );
    assert!(list.contains("\nm,d,added,,,ok,,,\n") && list.contains("\nm,c,removed,,ok,,,,\n"));

    let md = stdout(&casebook(
        t.path(),
        &["diff", "old_report", "new_report", "--format", "md"],
    ));
    assert!(md.starts_with("## casebook diff"));
    assert!(md.contains("| b | M \\[-\\] |"), "{md}");
    assert!(md.contains("| m | 2 | 10 | 2 | 5 | 1 / 1 |"), "{md}");

    let js = stdout(&casebook(
        t.path(),
        &["diff", "old_report", "new_report", "--format", "json"],
    ));
    let v: serde_json::Value = serde_json::from_str(&js).unwrap();
    assert_eq!(v["equal"], false);
    assert_eq!(v["differences"], 10);
    let m = &v["matrices"][0];
    assert_eq!(m["cases_added"]["rows"][0]["row"], "d");
    assert_eq!(m["cases_removed"]["rows"][0]["cases"]["ids"], "c");
    assert_eq!(m["status_changes"][0]["cases"]["ids"], "a");
    let outs = m["output_changes"].as_array().unwrap();
    assert!(
        outs.iter()
            .all(|c| c["examples"][0]["case"] == "b" && c["cases"] == 1)
    );
    let mc = &outs.iter().find(|c| c["column"] == "M [-]").unwrap()["examples"][0];
    let (old, new) = (mc["old"].as_f64().unwrap(), mc["new"].as_f64().unwrap());
    assert!((mc["abs"].as_f64().unwrap() - (new - old).abs()).abs() < 1e-15);
    // --all: every difference, also in the JSON, in the list's order.
    let js = stdout(&casebook(
        t.path(),
        &[
            "diff",
            "old_report",
            "new_report",
            "--format",
            "json",
            "--all",
        ],
    ));
    let v: serde_json::Value = serde_json::from_str(&js).unwrap();
    let all = v["matrices"][0]["differences"].as_array().unwrap();
    assert_eq!(all.len(), 10);
    assert_eq!(all[0]["kind"], "status");
    assert_eq!(all[9]["kind"], "removed");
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

/// A matrix of `n` cases, all in one row swept over tf_T, with n = `k`.
fn sweep(n: usize, k: &str) -> String {
    format!("case,solver,n,tf_T\nr,parachute.linear,{k},lin:0.1:5:{n}\n")
}

/// 20,000 changed cases × 7 columns: the summary keeps exact counts, the
/// Markdown stays under 1 MiB (truncated with `--all`, saying how much was
/// left out), the HTML page under 2 MB, and the full list holds every one.
#[test]
fn pages_stay_bounded_however_many_cases_differ() {
    let t = tempfile::tempdir().unwrap();
    run_matrix(t.path(), "a", &sweep(20_000, "2"), "ra");
    run_matrix(t.path(), "b", &sweep(20_000, "2.5"), "rb");
    let o = casebook(
        t.path(),
        &[
            "diff", "ra", "rb", "--format", "md", "--html", "page", "--csv", "all.csv",
        ],
    );
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let md = stdout(&o);
    assert!(
        md.len() < 20_000,
        "the summary is short: {} bytes",
        md.len()
    );
    assert!(
        md.contains("n \\[-\\] 2 → 2.5 in 20000 cases: r.00001 … r.20000"),
        "{md}"
    );
    let list = std::fs::read_to_string(t.path().join("all.csv")).unwrap();
    let lines = list.lines().count() - 1;
    assert!(
        md.contains(&format!("**{lines} differences beyond tolerance")),
        "{md}"
    );
    assert!(lines > 100_000, "{lines}");
    assert_eq!(
        list,
        std::fs::read_to_string(t.path().join("page/differences.csv")).unwrap()
    );
    let page = std::fs::metadata(t.path().join("page/index.html"))
        .unwrap()
        .len();
    assert!(page < 2_000_000, "{page}");
    let all = stdout(&casebook(
        t.path(),
        &["diff", "ra", "rb", "--format", "md", "--all"],
    ));
    assert!(
        all.len() <= casebook::diff::render::MARKDOWN_LIMIT,
        "{}",
        all.len()
    );
    assert!(
        all.trim_end().ends_with(" more lines"),
        "{}",
        &all[all.len() - 200..]
    );
    // So many example rows that the page would pass 2 MB: cut, and said.
    let o = casebook(
        t.path(),
        &["diff", "ra", "rb", "--html", "big", "--rows", "5000"],
    );
    assert_eq!(code(&o), 1);
    let page = std::fs::read_to_string(t.path().join("big/index.html")).unwrap();
    assert!(page.len() < 2_000_000, "{}", page.len());
    assert!(page.contains("Examples are cut to"), "the cut is said");
    // The text lists --rows examples per column, --all every difference.
    let o = casebook(t.path(), &["diff", "ra", "rb", "--rows", "3"]);
    let s = stdout(&o);
    assert_eq!(s.matches("\n    r.").count(), 3 * 7, "{s}");
    let o = casebook(t.path(), &["diff", "ra", "rb", "--all"]);
    assert_eq!(stdout(&o).matches("\n    r.").count(), lines);
}

/// Refining a sweep: by id, every common id holds another point and the
/// diff says so, suggesting `--align inputs`; aligned by inputs, the common
/// points compare equal and the new ones are added.
#[test]
fn a_refined_sweep_is_aligned_by_its_inputs() {
    let t = tempfile::tempdir().unwrap();
    let log = |n: usize| format!("case,solver,n,tf_T\nr,parachute.linear,2,log:0.02:5:{n}\n");
    run_matrix(t.path(), "a", &log(241), "ra");
    run_matrix(t.path(), "b", &log(481), "rb");
    let by_id = stdout(&casebook(t.path(), &["diff", "ra", "rb"]));
    assert!(
        by_id.contains("240 of 241 cases compared hold other input values"),
        "{by_id}"
    );
    assert!(by_id.contains("--align inputs"), "{by_id}");
    let o = casebook(t.path(), &["diff", "ra", "rb", "--align", "inputs"]);
    assert_eq!(code(&o), 1, "the new points are differences");
    let s = stdout(&o);
    assert!(s.contains("241 cases compared by row and inputs"), "{s}");
    assert!(s.contains("240 cases added to row r"), "{s}");
    assert!(!s.contains("outputs:") && !s.contains("note:"), "{s}");
    // The other way round, the refinement's extra points are removed.
    let s = stdout(&casebook(
        t.path(),
        &["diff", "rb", "ra", "--align", "inputs"],
    ));
    assert!(s.contains("240 cases removed from row r"), "{s}");
    // A deliberate input change is one pattern, not a regrid.
    run_matrix(t.path(), "c", &log(241).replace(",2,", ",3,"), "rc");
    let s = stdout(&casebook(t.path(), &["diff", "ra", "rc"]));
    assert!(s.contains("n [-] 2 → 3 in 241 cases: r.001 … r.241"), "{s}");
    assert!(!s.contains("note:"), "{s}");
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
    assert_eq!(m["cases_added"]["rows"][0]["row"], "e");
    assert_eq!(m["cases_added"]["count"], 1);
    assert_eq!(m["cases_removed"]["rows"][0]["row"], "c");
    assert_eq!(m["status_changes"][0]["cases"]["ids"], "b");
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

/// A derived column only the new report has is listed as added (and in the
/// full list), the matrix named, its other cells still compared.
#[test]
fn columns_on_one_side_are_listed() {
    let t = base_reports();
    run_matrix(
        t.path(),
        "more",
        &format!("# let: twice [-] = 2 * M\n{BASE}"),
        "more_report",
    );
    let o = casebook(
        t.path(),
        &["diff", "old_report", "more_report", "--csv", "list.csv"],
    );
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.starts_with("casebook diff old_report → more_report"),
        "{s}"
    );
    assert!(
        s.contains("m — 1 difference, 3 cases compared by id"),
        "{s}"
    );
    assert!(s.contains("column twice [-] added"), "{s}");
    let list = std::fs::read_to_string(t.path().join("list.csv")).unwrap();
    assert!(list.contains("\nm,,column,twice [-],,added,,,\n"), "{list}");
    let s = stdout(&casebook(t.path(), &["diff", "more_report", "old_report"]));
    assert!(s.contains("column twice [-] removed"), "{s}");
}
