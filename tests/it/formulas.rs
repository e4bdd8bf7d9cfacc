//! `# let:`, `# check:` and `formula` rows end to end: values computed from
//! independent arithmetic, every rule with a case that breaks it, and the
//! check's verdict on the page, in summary.md, junit.xml and the exit code.

use crate::common::*;
use casebook::batch::{self, MatrixResults};
use casebook::matrix::{self, Limits};
use std::path::Path;

fn parse(body: &str) -> Result<matrix::Matrix, matrix::FileError> {
    matrix::parse(Path::new("m.csv"), body.as_bytes(), &Limits::default())
}

fn solve(body: &str) -> MatrixResults {
    batch::solve(parse(body).expect("matrix parses"), &|_| {})
}

fn error(body: &str) -> String {
    match parse(body) {
        Ok(_) => panic!("expected a file error for\n{body}"),
        Err(e) => e.to_string(),
    }
}

/// The value of column `name` for case `i`, in SI (the results unit).
fn si(r: &MatrixResults, i: usize, name: &str) -> Option<f64> {
    r.value(i, name)
}

const LINEAR: &str = "case,solver,n,tf_T,q [psf],CdS [ft^2]\n";

#[test]
fn lets_are_computed_from_outputs_and_earlier_lets_in_si() {
    let r = solve(&format!(
        "# let: F_lbf [lbf] = F_max\n# let: F_design [lbf] = 1.5 * F_lbf\n# let: MS [-] = 1300 [lbf] / F_design - 1\n{LINEAR}a,parachute.linear,2,0.5;1;4,40,10\n"
    ));
    assert_eq!(r.matrix.cases.len(), 3);
    const LBF: f64 = 4.448_221_615_260_5;
    for i in 0..3 {
        let f = si(&r, i, "F_max").expect("F_max with q and CdS");
        // results.csv keeps SI: the let in lbf is stored in newtons.
        assert_eq!(si(&r, i, "F_lbf"), Some(f));
        let design = 1.5 * f;
        assert!((si(&r, i, "F_design").unwrap() - design).abs() <= 1e-12 * design);
        let ms = 1300.0 * LBF / design - 1.0;
        assert!((si(&r, i, "MS").unwrap() - ms).abs() < 1e-12, "case {i}");
    }
    let derived: Vec<_> = r
        .outputs
        .iter()
        .filter(|o| o.derived)
        .map(|o| (&*o.name, &*o.unit))
        .collect();
    assert_eq!(derived, [("F_lbf", "N"), ("F_design", "N"), ("MS", "-")]);
    // The declared unit is the page's display unit.
    let units: Vec<_> = r
        .matrix
        .directives
        .units
        .iter()
        .map(|u| (u.column.as_str(), u.unit.as_str()))
        .collect();
    assert_eq!(units, [("F_lbf", "lbf"), ("F_design", "lbf")]);
}

#[test]
fn a_let_that_is_not_finite_fails_its_case_only_and_a_missing_value_leaves_it_empty() {
    // tf_T = 1 gives ln(0) = -inf: that case is an error row naming the let.
    let r = solve(&format!(
        "# let: bad [-] = ln(tf_T - 1)\n{LINEAR}a,parachute.linear,2,2;1;4,40,10\n"
    ));
    assert!(r.is_ok(0) && r.is_ok(2), "{:?}", r.error(0));
    let e = r.error(1).expect("ln(0) fails the case");
    assert!(e.contains("let `bad`") && e.contains("infinite"), "{e}");
    assert_eq!(si(&r, 2, "bad"), Some(3f64.ln()));
    // The square root of a negative number: NaN, also an error.
    let r = solve(&format!(
        "# let: bad [-] = sqrt(tf_T - 1)\n{LINEAR}a,parachute.linear,2,0.5,40,10\n"
    ));
    assert!(
        r.error(0).unwrap().contains("not a number"),
        "{:?}",
        r.error(0)
    );
    // Without q and CdS the solver gives no F_max: the let is empty, the case ok.
    let r = solve("# let: F_lbf [lbf] = F_max\ncase,solver,n,tf_T\na,parachute.linear,2,0.5\n");
    assert!(r.is_ok(0));
    assert_eq!(si(&r, 0, "F_lbf"), None);
    assert!(si(&r, 0, "M").is_some());
}

#[test]
fn every_dimension_rule_is_a_file_error_at_the_offending_token() {
    let cases: &[(&str, &str, &str)] = &[
        (
            "# let: F [N] = F_max + t_max",
            "dimension mismatch: force [N] + time [s]",
            "m.csv:1:16",
        ),
        (
            "# let: F [s] = F_max",
            "the expression is a force [N] but the column is declared in s (time)",
            "m.csv:1:16",
        ),
        (
            "# let: F [-] = exp(F_max)",
            "`exp` needs a dimensionless argument, found force [N]",
            "m.csv:1:20",
        ),
        (
            "# let: F [-] = F_maxx / 1 [N]",
            "unknown name `F_maxx`",
            "m.csv:1:16",
        ),
        ("# let: F [-] = (M", "", "m.csv:1:"),
        ("# let: F [N] = F_max ^ n", "", "m.csv:1:"),
        (
            "# let: M [-] = 1",
            "would name a second column `M`",
            "m.csv:1:8",
        ),
        ("# let: pi [-] = 1", "built-in constant", "m.csv:1:8"),
        ("# check: c | F_max <= 2 [s] | no", "", "m.csv:1:"),
        (
            "# check: c | p99(F_max) <= 2 [N] | no",
            "statistic over a row's samples",
            "m.csv:1:14",
        ),
    ];
    for (line, message, at) in cases {
        let e = error(&format!("{line}\n{LINEAR}a,parachute.linear,2,0.5,40,10\n"));
        assert!(e.contains(message), "{line}: {e}");
        assert!(e.contains(at), "{line}: expected {at} in {e}");
    }
    let e = error(&format!(
        "# let: F [-] = F_maxx / 1 [N]\n{LINEAR}a,parachute.linear,2,0.5,40,10\n"
    ));
    assert!(e.contains("did you mean `F_max`?"), "{e}");
    let e = error(&format!(
        "# let: a [-] = b\n# let: b [-] = 1\n{LINEAR}a,parachute.linear,2,0.5,40,10\n"
    ));
    assert!(
        e.contains("the let on line 2, which comes after this line"),
        "{e}"
    );
    // The same lets in the right order read.
    assert!(
        parse(&format!(
            "# let: b [-] = 1\n# let: a [-] = b\n{LINEAR}a,parachute.linear,2,0.5,40,10\n"
        ))
        .is_ok()
    );
}

#[test]
fn formula_rows_take_their_inputs_dimensions_from_the_header() {
    let r = solve(
        "# let: F [N] = m * a\n# let: ratio [-] = F / 1 [lbf]\ncase,solver,m [lb],a [ft/s^2],note\nx,formula,2;4,32.174,1\n",
    );
    assert_eq!(r.matrix.cases.len(), 2);
    for (i, lb) in [2.0, 4.0].iter().enumerate() {
        // lb ft/s² is lbm·ft/s²; 32.174 ft/s² × 1 lb ≈ 1 lbf (g0 = 32.17405 ft/s²).
        let expected = lb * 0.453_592_37 * 32.174 * 0.3048;
        assert!((si(&r, i, "F").unwrap() - expected).abs() < 1e-9 * expected);
        assert!((si(&r, i, "ratio").unwrap() - expected / 4.448_221_615_260_5).abs() < 1e-12);
    }
    // A unit of the header is checked like any other.
    let e = error("# let: F [N] = m\ncase,solver,m [lb]\nx,formula,2\n");
    assert!(e.contains("the expression is a mass"), "{e}");
}

#[test]
fn checks_gate_the_run_with_their_worst_case_and_margin() {
    let t = tempfile::tempdir().unwrap();
    let body = |limit: &str| {
        format!(
            "# let: F_lbf [lbf] = F_max\n# check: riser | F_lbf <= {limit} [lbf] | the riser holds\n# chart: F | x=tf_T | y=F_lbf\n{LINEAR}a,parachute.linear,2,0.5;1;4,40,10\n"
        )
    };
    // The largest F_max of the three cases, in lbf, from the library.
    let r = solve(&body("1e9"));
    let worst = (0..3)
        .map(|i| si(&r, i, "F_max").unwrap())
        .fold(0.0, f64::max)
        / 4.448_221_615_260_5;
    write(
        t.path(),
        "m.csv",
        &body(&format!("{}", (worst * 1.25).round())),
    );
    let o = casebook(t.path(), &["run", "m.csv", "-o", "ok"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("checks: 1 pass, 0 fail"),
        "{}",
        stderr(&o)
    );
    let summary = std::fs::read_to_string(t.path().join("ok/summary.md")).unwrap();
    assert!(
        summary.contains("## Checks") && summary.contains("3 of 3 cases hold"),
        "{summary}"
    );
    let junit = std::fs::read_to_string(t.path().join("ok/junit.xml")).unwrap();
    assert!(
        junit.contains("<testcase classname=\"m\" name=\"check.riser\"></testcase>"),
        "{junit}"
    );
    // Below the worst load the check fails: exit 1 without --strict.
    let limit = (worst * 0.9).round();
    write(t.path(), "m.csv", &body(&format!("{limit}")));
    let o = casebook(t.path(), &["run", "m.csv", "-o", "fail"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("check failed: check.riser"),
        "{}",
        stderr(&o)
    );
    let junit = std::fs::read_to_string(t.path().join("fail/junit.xml")).unwrap();
    assert!(junit.contains("type=\"check\""), "{junit}");
    let summary = std::fs::read_to_string(t.path().join("fail/summary.md")).unwrap();
    let ms = limit / worst - 1.0;
    let shown = casebook::format::number::fmt_sig(ms);
    assert!(
        summary.contains(&format!("margin of safety {shown}")),
        "{shown} in {summary}"
    );
    assert!(summary.contains(" \\> "), "{summary}");
    let page = std::fs::read_to_string(t.path().join("fail/m/index.html")).unwrap();
    assert!(
        page.contains("claim-check.riser") && page.contains("badge fail"),
        "check on the page"
    );
    let index = std::fs::read_to_string(t.path().join("fail/index.html")).unwrap();
    assert!(index.contains("check.riser"), "check on the index");
}

#[test]
fn a_check_reads_the_statistics_of_a_sampled_row() {
    let body = |limit: &str| {
        format!(
            "# samples: 400\n# seed: 7\n# check: p | p90(y) <= {limit} | p90\n# check: m | mean(y) >= 0.4 | mean\n# let: y [-] = x\ncase,solver,x\nr,formula,uniform:0:1\n"
        )
    };
    let r = solve(&body("1"));
    let mut ys: Vec<f64> = (0..400).map(|i| si(&r, i, "y").unwrap()).collect();
    ys.sort_by(f64::total_cmp);
    let p90 = casebook::stats::percentile(&ys, 0.90);
    assert!((p90 - 0.9).abs() < 0.05, "{p90}");
    let run = casebook::run::Run::new(vec![r], vec![], Default::default(), |_, _| vec![]);
    let checks: Vec<_> = run.claims.iter().filter(|c| c.user.is_some()).collect();
    assert_eq!(checks.len(), 2);
    assert!(
        checks
            .iter()
            .all(|c| c.status == casebook::claims::Status::Pass),
        "{checks:?}"
    );
    // Just below the sample's p90 the check fails, and says by how much.
    let r = solve(&body(&format!("{}", p90 * 0.999)));
    let run = casebook::run::Run::new(vec![r], vec![], Default::default(), |_, _| vec![]);
    let c = run.claims.iter().find(|c| c.id == "check.p").unwrap();
    assert_eq!(c.status, casebook::claims::Status::Fail, "{}", c.detail);
    assert!(
        c.detail.contains("0 of 1 sampled rows hold"),
        "{}",
        c.detail
    );
    assert_eq!(run.exit_code(), casebook::exit::FAILED);
    // The side that reads a column is shown as written with its value; the
    // constant side by its value alone.
    assert!(c.detail.contains("worst r: p90(y) = "), "{}", c.detail);
    assert_eq!(c.detail.matches(" = ").count(), 1, "{}", c.detail);
    // sd, min and max, against the sample's own statistics computed here:
    // each check passes at its value's side of the bound and fails 1 % past it.
    let n = ys.len() as f64;
    let mean = ys.iter().sum::<f64>() / n;
    let sd = (ys.iter().map(|y| (y - mean) * (y - mean)).sum::<f64>() / (n - 1.0)).sqrt();
    let (lo, hi) = (ys[0], ys[ys.len() - 1]);
    for (check, holds) in [
        (format!("sd(y) <= {}", sd * 1.01), true),
        (format!("sd(y) <= {}", sd * 0.99), false),
        (format!("min(y) >= {}", lo * 0.99), true),
        (format!("min(y) >= {}", lo * 1.01), false),
        (format!("max(y) <= {}", hi * 1.01), true),
        (format!("max(y) <= {}", hi * 0.99), false),
    ] {
        let r = solve(&format!(
            "# samples: 400\n# seed: 7\n# check: s | {check} | s\n# let: y [-] = x\ncase,solver,x\nr,formula,uniform:0:1\n"
        ));
        let run = casebook::run::Run::new(vec![r], vec![], Default::default(), |_, _| vec![]);
        let c = run.claims.iter().find(|c| c.id == "check.s").unwrap();
        assert_eq!(
            c.status == casebook::claims::Status::Pass,
            holds,
            "{check}: {}",
            c.detail
        );
    }
    // A per-sample value beside a statistic is refused when read.
    let e = error(
        "# samples: 10\n# let: y [-] = x\n# check: p | p90(y) <= y | no\ncase,solver,x\nr,formula,uniform:0:1\n",
    );
    assert!(e.contains("`y` is a value of each sample"), "{e}");
}

#[test]
fn an_unknown_directive_is_a_warning_and_an_error_with_strict() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "# chrat: M | x=tf_T | y=M\n## Note: a comment\ncase,solver,n,tf_T\na,parachute.linear,2,0.5;1\n",
    );
    let o = casebook(t.path(), &["check", "m.csv"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("`# chrat:` is not a directive (did you mean `# chart:`?)"),
        "{}",
        stderr(&o)
    );
    assert!(
        !stderr(&o).contains("Note"),
        "`##` keeps a comment: {}",
        stderr(&o)
    );
    let o = casebook(t.path(), &["run", "m.csv", "-o", "out"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let page = std::fs::read_to_string(t.path().join("out/m/index.html")).unwrap();
    assert!(
        page.contains("did you mean `# chart:`?"),
        "warning on the page"
    );
    for cmd in [&["check", "m.csv"][..], &["run", "m.csv", "-o", "strict"]] {
        let mut args = cmd.to_vec();
        args.push("--strict");
        let o = casebook(t.path(), &args);
        assert_eq!(code(&o), 2, "{cmd:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("m.csv:1:3"), "{}", stderr(&o));
    }
}

#[test]
fn results_schema_marks_lets_as_derived() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        &format!("# let: F_lbf [lbf] = F_max\n{LINEAR}a,parachute.linear,2,0.5,40,10\n"),
    );
    let o = casebook(
        t.path(),
        &["run", "m.csv", "-o", "out", "--parquet", "--xlsx"],
    );
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let schema = std::fs::read_to_string(t.path().join("out/m/results.schema.json")).unwrap();
    let schema: serde_json::Value = serde_json::from_str(&schema).unwrap();
    let last = schema["columns"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .clone();
    assert_eq!(
        last,
        serde_json::json!({"name": "F_lbf", "unit": "N", "role": "derived"})
    );
    let csv = std::fs::read_to_string(t.path().join("out/m/results.csv")).unwrap();
    assert!(csv.lines().next().unwrap().ends_with(",F_lbf [N]"), "{csv}");
    assert!(t.path().join("out/m/results.parquet").is_file());
    // The same matrix diffs clean against itself, lets included.
    let o = casebook(t.path(), &["run", "m.csv", "-o", "again"]);
    assert_eq!(code(&o), 0);
    let o = casebook(t.path(), &["diff", "out", "again"]);
    assert_eq!(code(&o), 0, "{}", stdout(&o));
}
