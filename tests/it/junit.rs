//! junit.xml parses with a real XML parser and follows the Jenkins xUnit
//! plugin's `junit-10.xsd` by default (`--junit-style jenkins`): element and
//! attribute names, required attributes, attribute types, and counts that
//! match the children. `--junit-style gitlab` adds `file` and `line`. Also the
//! GitHub Actions integration.

use crate::common::*;

/// The rules of one element of `junit-10.xsd`.
struct Rule {
    element: &'static str,
    /// Every attribute the schema declares on the element.
    attributes: &'static [&'static str],
    /// Those with `use="required"`.
    required: &'static [&'static str],
    /// Child elements the schema allows.
    children: &'static [&'static str],
}

/// `junit-10.xsd` of the Jenkins xUnit plugin, restated: github.com/jenkinsci/xunit-plugin,
/// `src/main/resources/org/jenkinsci/plugins/xunit/types/model/xsd/junit-10.xsd`
/// as last changed by commit ae25da5089d4f94ac6c4669bf736e4d416cc4665
/// (2018-12-15, JENKINS-54228; unchanged through xunit-3.1.6, the plugin's
/// master in November 2025). Earlier versions (up to 80acfef, May 2018) still
/// declared `file`, `line`, `status`, `assertions` … on `<testcase>`; the
/// current one declares only `name` (required), `time`, `classname` and
/// `group`, and `<testsuites>` has no `skipped` or `disabled`. Every
/// attribute is `xs:string` except `time` on `<testsuite>`/`<testsuites>`,
/// which is `SUREFIRE_TIME` (`(([0-9]{0,3},)*[0-9]{3}|[0-9]{0,3})*(\.[0-9]{0,3})?`).
/// `rerunFailure`, `rerunError`, `flakyFailure`, `flakyError` (children of
/// `<testcase>`) and their `stackTrace` are left out: casebook never writes them,
/// so here they count as unexpected.
const JUNIT_10: &[Rule] = &[
    Rule {
        element: "testsuites",
        attributes: &["name", "time", "tests", "failures", "errors"],
        required: &[],
        children: &["testsuite"],
    },
    Rule {
        element: "testsuite",
        attributes: &[
            "name",
            "tests",
            "failures",
            "errors",
            "group",
            "time",
            "skipped",
            "timestamp",
            "hostname",
            "id",
            "package",
            "file",
            "log",
            "url",
            "version",
        ],
        required: &["name", "tests", "failures", "errors"],
        children: &[
            "testsuite",
            "properties",
            "testcase",
            "system-out",
            "system-err",
        ],
    },
    Rule {
        element: "properties",
        attributes: &[],
        required: &[],
        children: &["property"],
    },
    Rule {
        element: "property",
        attributes: &["name", "value"],
        required: &["name", "value"],
        children: &[],
    },
    Rule {
        element: "testcase",
        attributes: &["name", "time", "classname", "group"],
        required: &["name"],
        children: &["skipped", "error", "failure", "system-out", "system-err"],
    },
    Rule {
        element: "failure",
        attributes: &["type", "message"],
        required: &[],
        children: &[],
    },
    Rule {
        element: "error",
        attributes: &["type", "message"],
        required: &[],
        children: &[],
    },
    Rule {
        element: "skipped",
        attributes: &["type", "message"],
        required: &[],
        children: &[],
    },
    Rule {
        element: "system-out",
        attributes: &[],
        required: &[],
        children: &[],
    },
    Rule {
        element: "system-err",
        attributes: &[],
        required: &[],
        children: &[],
    },
];

/// A time `SUREFIRE_TIME` accepts: checked as `DIGITS[.D{0,3}]`, a subset of
/// the pattern's language (which also allows thousands commas), so a time
/// passing here passes the schema.
fn surefire_time(t: &str) -> bool {
    let (int, frac) = t.split_once('.').unwrap_or((t, ""));
    !int.is_empty()
        && int.bytes().all(|b| b.is_ascii_digit())
        && frac.len() <= 3
        && frac.bytes().all(|b| b.is_ascii_digit())
}

/// Every violation of [`JUNIT_10`] in `text` (empty: the document is valid
/// for the rules restated there), root `<testsuites>` required.
fn junit_10_violations(text: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(text).expect("junit.xml is well-formed XML");
    let mut out = Vec::new();
    let root = doc.root_element();
    if root.tag_name().name() != "testsuites" {
        out.push(format!("root is <{}>", root.tag_name().name()));
    }
    for node in root.descendants().filter(|n| n.is_element()) {
        let name = node.tag_name().name();
        let Some(rule) = JUNIT_10.iter().find(|r| r.element == name) else {
            out.push(format!("unexpected element <{name}>"));
            continue;
        };
        for a in node.attributes() {
            if !rule.attributes.contains(&a.name()) {
                out.push(format!("<{name}> has attribute `{}`", a.name()));
            }
            if a.name() == "time" && !surefire_time(a.value()) {
                out.push(format!(
                    "<{name}> time=`{}` is not SUREFIRE_TIME",
                    a.value()
                ));
            }
        }
        for r in rule.required {
            if node.attribute(*r).is_none() {
                out.push(format!("<{name}> lacks required `{r}`"));
            }
        }
        for c in node.children().filter(|n| n.is_element()) {
            if !rule.children.contains(&c.tag_name().name()) {
                out.push(format!("<{}> inside <{name}>", c.tag_name().name()));
            }
        }
    }
    out
}

fn count(node: roxmltree::Node<'_, '_>, attr: &str) -> usize {
    node.attribute(attr)
        .unwrap_or_else(|| panic!("<{}> lacks `{attr}`", node.tag_name().name()))
        .parse()
        .unwrap()
}

/// The counts of every suite and of the root match their testcases.
fn check_counts(text: &str) -> (usize, usize, usize) {
    let doc = roxmltree::Document::parse(text).expect("junit.xml is well-formed XML");
    let root = doc.root_element();
    let (mut tests, mut failures, mut errors) = (0, 0, 0);
    for suite in root.children().filter(|n| n.has_tag_name("testsuite")) {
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
            assert!(c.attribute("classname").is_some());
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

/// The default style: valid for `junit-10.xsd`, counts consistent.
fn check_junit(text: &str) -> (usize, usize, usize) {
    let v = junit_10_violations(text);
    assert!(v.is_empty(), "junit.xml breaks junit-10.xsd: {v:#?}");
    check_counts(text)
}

#[test]
fn the_restated_schema_rejects_what_junit_10_rejects() {
    // Negative cases of the checker itself, one per rule kind.
    let ok = "<testsuites><testsuite name=\"s\" tests=\"1\" failures=\"0\" errors=\"0\" time=\"1234.5\"><testcase name=\"c\"><skipped type=\"t\"/></testcase></testsuite></testsuites>";
    assert_eq!(junit_10_violations(ok), Vec::<String>::new());
    for (bad, why) in [
        (
            ok.replace("<testcase name", "<testcase file=\"m.csv\" name"),
            "attribute `file`",
        ),
        (
            ok.replace("<testcase name", "<testcase line=\"3\" name"),
            "attribute `line`",
        ),
        (
            ok.replace("<testsuites>", "<testsuites skipped=\"0\">"),
            "attribute `skipped`",
        ),
        (
            ok.replace(" failures=\"0\"", ""),
            "lacks required `failures`",
        ),
        (
            ok.replace("<testcase name=\"c\">", "<testcase>"),
            "lacks required `name`",
        ),
        (ok.replace("1234.5", "1.2345"), "not SUREFIRE_TIME"),
        (
            ok.replace("<skipped type=\"t\"/>", "<skip/>"),
            "unexpected element <skip>",
        ),
        (
            ok.replace("<skipped type=\"t\"/>", "<testcase name=\"d\"/>"),
            "<testcase> inside <testcase>",
        ),
    ] {
        let v = junit_10_violations(&bad);
        assert!(v.iter().any(|e| e.contains(why)), "{bad}: {v:?}");
    }
}

#[test]
fn junit_of_the_default_job_follows_the_schema() {
    let job = default_job();
    assert_eq!(code(&job.output), 0, "{}", stderr(&job.output));
    let text = std::fs::read_to_string(job.reports().join("junit.xml")).unwrap();
    let (tests, failures, errors) = check_junit(&text);
    // One testcase per claim plus one per case: every matrix suite holds
    // exactly the cases manifest.json counts for it, up to the listing limit
    // of 10,000 ok cases (a bigger suite, the bundled 20,000-sample
    // dispersion, lists 10,000 and one testcase summing up the rest), and
    // the claims suite every claim, those that differ from the Note as
    // skipped (never failures).
    let manifest: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(job.reports().join("manifest.json")).unwrap(),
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
        // A matrix's own checks are testcases of its suite too.
        let checks: usize = m["checks"].as_object().map_or(0, |c| {
            c.values().map(|v| v.as_u64().unwrap() as usize).sum()
        });
        let listed = checks + if n <= 10_000 { n } else { 10_000 + 1 };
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
        "# claims: parachute.linear\ncase,solver,n,tf_T\n\"<a&b>\",parachute.linear,2,1\nbad,parachute.linear,-1,1\nloose,parachute.linear,1.5,2.1\n",
    );
    let o = casebook(t.path(), &["m.csv", "-o", "out"]);
    assert_eq!(code(&o), 1);
    let text = std::fs::read_to_string(t.path().join("out/junit.xml")).unwrap();
    let (_, failures, errors) = check_junit(&text);
    assert_eq!(errors, 1);
    assert_eq!(failures, 1, "{text}");
    assert!(text.contains("name=\"&lt;a&amp;b&gt;\""));
    // The default (Jenkins) style names the row in the error's text only.
    assert!(
        !text.contains("line=\"4\"") && text.contains("m.csv:4: "),
        "{text}"
    );
}

#[test]
fn the_gitlab_style_adds_file_and_line_in_run_and_merge() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\na,parachute.linear,2,1\nbad,parachute.linear,-1,1\nc,parachute.linear,3,0.5\n",
    );
    let o = casebook(t.path(), &["m.csv", "-o", "out", "--junit-style", "gitlab"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let gitlab = std::fs::read_to_string(t.path().join("out/junit.xml")).unwrap();
    check_counts(&gitlab);
    assert!(
        gitlab.contains("name=\"bad\" file=\"m.csv\" line=\"3\"><error"),
        "{gitlab}"
    );
    assert!(
        gitlab.contains("name=\"a\" file=\"m.csv\" line=\"2\"/>"),
        "{gitlab}"
    );
    let doc = roxmltree::Document::parse(&gitlab).unwrap();
    let skipped = doc
        .root_element()
        .attribute("skipped")
        .expect("the root's skipped");
    let suites: usize = doc
        .root_element()
        .children()
        .filter_map(|n| n.attribute("skipped"))
        .map(|v| v.parse::<usize>().unwrap())
        .sum();
    assert_eq!(skipped.parse::<usize>().unwrap(), suites);
    // …which junit-10.xsd refuses: exactly those attributes.
    let v = junit_10_violations(&gitlab);
    assert!(!v.is_empty());
    assert!(
        v.iter().all(|e| e.ends_with("attribute `file`")
            || e.ends_with("attribute `line`")
            || e == "<testsuites> has attribute `skipped`"),
        "{v:#?}"
    );
    // Without file and line (and the root's skipped) it is the default output.
    let o = casebook(
        t.path(),
        &["m.csv", "-o", "jenkins", "--junit-style", "jenkins"],
    );
    assert_eq!(code(&o), 1);
    let jenkins = std::fs::read_to_string(t.path().join("jenkins/junit.xml")).unwrap();
    check_junit(&jenkins);
    let root_skipped = format!(" skipped=\"{skipped}\">\n  <testsuite name=\"claims\"");
    let stripped = gitlab.replace(" file=\"m.csv\"", "").replacen(
        &root_skipped,
        ">\n  <testsuite name=\"claims\"",
        1,
    );
    let stripped: String = stripped
        .split(" line=\"")
        .enumerate()
        .map(|(k, part)| {
            if k == 0 {
                part
            } else {
                &part[part.find('"').unwrap() + 1..]
            }
        })
        .collect();
    assert_eq!(stripped, jenkins);
    // merge writes junit.xml in either style too.
    for k in ["1/2", "2/2"] {
        let dir = format!("s{}", &k[..1]);
        let o = casebook(t.path(), &["run", "m.csv", "--shard", k, "-o", &dir]);
        assert!(code(&o) <= 1, "{}", stderr(&o));
    }
    let o = casebook(
        t.path(),
        &["merge", "s1", "s2", "-o", "mg", "--junit-style", "gitlab"],
    );
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(t.path().join("mg/junit.xml")).unwrap(),
        gitlab
    );
    let o = casebook(t.path(), &["merge", "s1", "s2", "-o", "mj"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(t.path().join("mj/junit.xml")).unwrap(),
        jenkins
    );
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
