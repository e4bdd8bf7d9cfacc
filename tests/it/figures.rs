//! No silent gaps: directives naming what does not exist are file errors,
//! and a figure a run cannot draw fails the matrix everywhere it is counted.

use crate::common::*;

const ROWS: &str = "case,solver,n,tf_T\nc,parachute.linear,2,lin:0.5:5:4\n";

#[test]
fn check_reports_an_unknown_chart_column_with_its_position() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        &format!("# chart: M | x=tf_T | y=Mmax\n{ROWS}"),
    );
    let o = casebook(t.path(), &["check", "m.csv"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("m.csv:1:25"), "{}", stderr(&o));
    assert!(stderr(&o).contains("column `Mmax`"), "{}", stderr(&o));
    // The same file is refused by run, and no report is written.
    let o = casebook(t.path(), &["run", "m.csv", "-o", "out"]);
    assert_eq!(code(&o), 2);
    assert!(!t.path().join("out").exists());
}

#[test]
fn check_reports_a_units_directive_of_the_wrong_dimension() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "m.csv", &format!("# units: t_max:lbf\n{ROWS}"));
    let o = casebook(t.path(), &["check", "m.csv"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("m.csv:1:16"), "{}", stderr(&o));
    assert!(stderr(&o).contains("measures force"), "{}", stderr(&o));
}

#[test]
fn a_figure_that_cannot_be_drawn_fails_the_matrix() {
    let t = tempfile::tempdir().unwrap();
    // F_max needs q and CdS, which no case gives: nothing to draw.
    write(
        t.path(),
        "m.csv",
        &format!("# chart: F | x=tf_T | y=F_max\n{ROWS}"),
    );
    let o = casebook(t.path(), &["run", "m.csv", "-o", "out"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let out = t.path().join("out");
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        summary.contains("Figures that could not be drawn"),
        "{summary}"
    );
    let junit = std::fs::read_to_string(out.join("junit.xml")).unwrap();
    assert!(junit.contains("type=\"figure\""), "{junit}");
    assert!(junit.contains("failures=\"1\""), "{junit}");
    let index = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(index.contains("1 figure not drawn"), "{index}");
    // A drawable chart of the same matrix passes.
    write(
        t.path(),
        "m.csv",
        &format!("# chart: M | x=tf_T | y=M\n{ROWS}"),
    );
    let o = casebook(t.path(), &["run", "m.csv", "-o", "out"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}

#[test]
fn units_preset_changes_pages_not_results() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "a.csv",
        "# chart: T | x=altitude | y=T\ncase,solver,altitude [km]\na,atmosphere.us1976,0;5;10;15\n",
    );
    let si = casebook(t.path(), &["run", "a.csv", "-o", "si"]);
    assert_eq!(code(&si), 0, "{}", stderr(&si));
    let us = casebook(t.path(), &["run", "a.csv", "-o", "us", "--units", "us"]);
    assert_eq!(code(&us), 0, "{}", stderr(&us));
    let read = |d: &str, f: &str| std::fs::read_to_string(t.path().join(d).join(f)).unwrap();
    assert_eq!(read("si", "a/results.csv"), read("us", "a/results.csv"));
    assert!(read("us", "manifest.json").contains("\"units\": \"us\""));
    assert!(read("si", "manifest.json").contains("\"units\": \"si\""));
    let svg = read("us", "a/chart-1.svg");
    assert!(svg.contains("[°F]") && svg.contains("[ft]"), "{svg}");
    assert!(read("si", "a/chart-1.svg").contains("[K]"));
}
