//! junit.xml parses with a real XML parser and follows the common (Ant/Jenkins)
//! JUnit schema: element and attribute names, required attributes, and counts
//! that match the children. Also the GitHub Actions integration.

mod common;
use common::*;

/// Attributes the common JUnit XSD allows on each element (a subset we use
/// must stay inside these).
fn allowed(element: &str) -> &'static [&'static str] {
    match element {
        "testsuites" => &[
            "name", "tests", "failures", "errors", "skipped", "disabled", "time",
        ],
        "testsuite" => &[
            "name",
            "tests",
            "failures",
            "errors",
            "skipped",
            "disabled",
            "time",
            "timestamp",
            "hostname",
            "id",
            "package",
            "file",
        ],
        "testcase" => &[
            "name",
            "classname",
            "assertions",
            "time",
            "status",
            "file",
            "line",
        ],
        "failure" | "error" => &["message", "type"],
        "skipped" => &["message"],
        _ => &[],
    }
}

fn count(node: roxmltree::Node<'_, '_>, attr: &str) -> usize {
    node.attribute(attr)
        .unwrap_or_else(|| panic!("<{}> lacks `{attr}`", node.tag_name().name()))
        .parse()
        .unwrap()
}

fn check_junit(text: &str) -> (usize, usize, usize) {
    let doc = roxmltree::Document::parse(text).expect("junit.xml is well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "testsuites");
    let (mut tests, mut failures, mut errors) = (0, 0, 0);
    for node in root.descendants().filter(|n| n.is_element()) {
        let name = node.tag_name().name();
        assert!(
            [
                "testsuites",
                "testsuite",
                "testcase",
                "failure",
                "error",
                "skipped"
            ]
            .contains(&name),
            "unexpected element <{name}>"
        );
        for a in node.attributes() {
            assert!(
                allowed(name).contains(&a.name()),
                "<{name}> has attribute `{}`",
                a.name()
            );
        }
    }
    for suite in root.children().filter(|n| n.has_tag_name("testsuite")) {
        assert!(suite.attribute("name").is_some());
        let cases: Vec<_> = suite
            .children()
            .filter(|n| n.has_tag_name("testcase"))
            .collect();
        let has = |tag: &str| {
            cases
                .iter()
                .filter(|c| c.children().any(|x| x.has_tag_name(tag)))
                .count()
        };
        assert_eq!(
            count(suite, "tests"),
            cases.len(),
            "tests count of {:?}",
            suite.attribute("name")
        );
        assert_eq!(count(suite, "failures"), has("failure"));
        assert_eq!(count(suite, "errors"), has("error"));
        assert_eq!(count(suite, "skipped"), has("skipped"));
        for c in &cases {
            assert!(c.attribute("name").is_some() && c.attribute("classname").is_some());
            assert!(c.children().filter(|x| x.is_element()).count() <= 1);
        }
        tests += cases.len();
        failures += has("failure");
        errors += has("error");
    }
    assert_eq!(count(root, "tests"), tests);
    assert_eq!(count(root, "failures"), failures);
    assert_eq!(count(root, "errors"), errors);
    (tests, failures, errors)
}

#[test]
fn junit_of_the_default_job_follows_the_schema() {
    let t = with_bundled_inputs();
    assert_eq!(code(&casebook(t.path(), &[])), 0);
    let text = std::fs::read_to_string(t.path().join("reports/junit.xml")).unwrap();
    let (tests, failures, errors) = check_junit(&text);
    // One testcase per claim plus one per case: every matrix suite holds
    // exactly the cases manifest.json counts for it, up to the listing limit
    // of 10,000 ok cases (a bigger suite, the bundled 20,000-sample
    // dispersion, lists 10,000 and one testcase summing up the rest), and
    // the claims suite every claim, those that differ from the Note as
    // skipped (never failures).
    let manifest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(t.path().join("reports/manifest.json")).unwrap(),
    )
    .unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let suite = |name: &str| {
        doc.root_element()
            .children()
            .find(|n| n.has_tag_name("testsuite") && n.attribute("name") == Some(name))
            .unwrap_or_else(|| panic!("no suite {name}"))
    };
    let mut cases = 0;
    for m in manifest["matrices"].as_array().unwrap() {
        let n = m["cases"].as_u64().unwrap() as usize;
        assert_eq!(m["error"].as_u64(), Some(0), "{m}");
        let listed = if n <= 10_000 { n } else { 10_000 + 1 };
        assert_eq!(
            count(suite(m["name"].as_str().unwrap()), "tests"),
            listed,
            "{m}"
        );
        cases += listed;
    }
    let claims: usize = manifest["claims"]
        .as_object()
        .unwrap()
        .values()
        .map(|v| v.as_u64().unwrap() as usize)
        .sum();
    assert_eq!(tests, cases + claims);
    assert_eq!(count(suite("claims"), "tests"), claims);
    let differs = manifest["claims"]["differs"].as_u64().unwrap() as usize;
    assert!(differs >= 1, "the bundled job has a claim that differs");
    assert_eq!(
        text.matches("<skipped message=\"differs: ").count(),
        differs
    );
    assert_eq!((failures, errors), (0, 0));
    assert!(
        !text.contains("time="),
        "no wall-clock times without SOURCE_DATE_EPOCH"
    );
}

#[test]
fn junit_lists_case_errors_and_failed_claims_and_escapes() {
    let t = tempfile::tempdir().unwrap();
    // n = 1.5 at t_f/T = 2.1 breaks the "M ≈ 1 + nT/(2π t_f)" claim (2.5 %).
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\n\"<a&b>\",parachute.linear,2,1\nbad,parachute.linear,-1,1\nloose,parachute.linear,1.5,2.1\n",
    );
    let o = casebook(t.path(), &["m.csv", "-o", "out"]);
    assert_eq!(code(&o), 1);
    let text = std::fs::read_to_string(t.path().join("out/junit.xml")).unwrap();
    let (_, failures, errors) = check_junit(&text);
    assert_eq!(errors, 1);
    assert_eq!(failures, 1, "{text}");
    assert!(text.contains("name=\"&lt;a&amp;b&gt;\""));
    assert!(text.contains("line=\"3\""));
}

#[test]
fn github_actions_gets_annotations_and_a_step_summary() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\nok,parachute.linear,2,1\nbad,parachute.linear,-1,1\n",
    );
    let summary = t.path().join("summary.txt");
    std::fs::write(&summary, "earlier step\n").unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_casebook"))
        .args(["m.csv", "-o", "out"])
        .current_dir(t.path())
        .env("GITHUB_ACTIONS", "true")
        .env("GITHUB_STEP_SUMMARY", &summary)
        .output()
        .unwrap();
    assert_eq!(code(&o), 1);
    let out = stdout(&o);
    assert!(
        out.contains("::error file=m.csv,line=3,title=case bad failed::"),
        "{out}"
    );
    let s = std::fs::read_to_string(&summary).unwrap();
    assert!(s.starts_with("earlier step\n# casebook report"), "{s}");
    // Without GITHUB_ACTIONS nothing is printed on stdout.
    let o = casebook(t.path(), &["m.csv", "-o", "out"]);
    assert!(stdout(&o).is_empty());
}
