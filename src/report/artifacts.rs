//! CI artifacts: `manifest.json`, `junit.xml`, `summary.md`.

use super::escape::{markdown, xml};
use crate::claims::Status;
use crate::format::folder_name;
use crate::run::{Run, display_path};
use std::fmt::Write;

/// `manifest.json`: version, inputs with SHA-256, options, per-matrix counts
/// (see [`crate::format::manifest::Manifest`]).
pub fn manifest(run: &Run, generated: Option<&str>) -> String {
    use crate::format::manifest::*;
    // The Notes' claims; each matrix counts its own checks.
    let count = |st: Status| run.notes_with(st) as u64;
    let checks = |k: usize| {
        let of = |st: Status| {
            run.claims
                .iter()
                .filter(|c| c.user.as_ref().is_some_and(|u| u.matrix == k) && c.status == st)
                .count() as u64
        };
        let counts = CheckCounts {
            pass: of(Status::Pass),
            fail: of(Status::Fail),
            not_evaluated: of(Status::NotEvaluated),
        };
        (counts.pass + counts.fail + counts.not_evaluated > 0).then_some(counts)
    };
    let m = Manifest {
        format: crate::format::REPORT_FORMAT.into(),
        format_version: u64::from(crate::format::FORMAT_VERSION),
        casebook_version: env!("CARGO_PKG_VERSION").into(),
        generated: generated.map(str::to_string),
        options: ManifestOptions {
            keep_going: run.options.keep_going,
            units: run.options.units,
        },
        inputs: run
            .matrices
            .iter()
            .map(|m| InputFile {
                file: display_path(&m.matrix.path),
                sheet: m.matrix.origin.sheet.clone(),
                sha256: m.matrix.sha256.clone(),
            })
            .collect(),
        matrices: run
            .matrices
            .iter()
            .enumerate()
            .map(|(k, m)| ManifestMatrix {
                name: m.matrix.name.clone(),
                folder: folder_name(&m.matrix.name),
                cases: m.matrix.cases.len() as u64,
                ok: m.ok_count() as u64,
                error: m.error_count() as u64,
                units: Some(m.matrix.unit_system(run.options.units)),
                checks: checks(k),
            })
            .collect(),
        unreadable: run
            .failed_files
            .iter()
            .map(|f| Unreadable {
                position: f.position(),
                message: f.message.clone(),
            })
            .collect(),
        claims: ClaimCounts {
            pass: count(Status::Pass),
            fail: count(Status::Fail),
            differs: count(Status::Differs),
            info: count(Status::Info),
            not_evaluated: count(Status::NotEvaluated),
        },
        solvers: user_solvers(run),
    };
    let mut s = serde_json::to_string_pretty(&m).unwrap_or_default();
    s.push('\n');
    s
}

/// The run's user solvers, by name, once each.
fn user_solvers(run: &Run) -> Vec<crate::format::manifest::ManifestSolver> {
    crate::solvers::user::manifest_entries(run.matrices.iter().map(|m| &m.matrix))
}

/// Test cases written per matrix suite: every failed case up to this many, and
/// ok cases up to this many; the rest are summed up in one more testcase (a CI
/// system that ingests a million test cases per run is no longer useful).
pub const MAX_JUNIT_CASES: usize = 10_000;

/// Which JUnit dialect `junit.xml` is written in (`--junit-style`).
///
/// There is no one JUnit schema; readers differ in what they accept beyond
/// the common core.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum JunitStyle {
    /// Valid against the Jenkins xUnit plugin's `junit-10.xsd` (the strictest
    /// common reader; Jenkins' JUnit plugin, Azure DevOps and CircleCI read
    /// the same elements): no `file` or `line` on `<testcase>`, no `skipped`
    /// on `<testsuites>` (each `<testsuite>` carries its own).
    #[default]
    Jenkins,
    /// As `Jenkins`, plus `file` and `line` on each case's `<testcase>` and
    /// `skipped` on `<testsuites>`: GitLab's unit test report shows `file`
    /// (the matrix file and row line of a case).
    Gitlab,
}

/// `junit.xml` in the common (Ant/Jenkins) JUnit schema: a `<testsuites>` root;
/// a `claims` suite with one testcase per claim (failed claims as `<failure>`,
/// claims whose statement the model does not reproduce (`differs`),
/// informational and not-evaluated ones as `<skipped>` with the measured
/// numbers and, for `differs`, the reason: neither a failure nor a pass); one suite per matrix
/// with one testcase per case (`status=error` cases as `<error>`). No times
/// unless SOURCE_DATE_EPOCH is set (then each suite carries it as `timestamp`).
/// `style` decides the attributes beyond the strict core ([`JunitStyle`]).
pub fn junit(run: &Run, generated: Option<&str>, style: JunitStyle) -> String {
    let gitlab = style == JunitStyle::Gitlab;
    let stamp = generated.map_or(String::new(), |g| {
        format!(" timestamp=\"{}\"", xml(g.trim_end_matches('Z')))
    });
    let mut suites = String::new();
    let mut totals = (0usize, 0usize, 0usize, 0usize); // tests, failures, errors, skipped
    // The Notes' claims; a user's checks go in their matrix's suite.
    let notes: Vec<&crate::claims::Claim> =
        run.claims.iter().filter(|c| c.user.is_none()).collect();
    let claim_fail = notes.iter().filter(|c| c.status == Status::Fail).count();
    let claim_skip = notes
        .iter()
        .filter(|c| {
            matches!(
                c.status,
                Status::Differs | Status::Info | Status::NotEvaluated
            )
        })
        .count();
    let _ = writeln!(
        suites,
        "  <testsuite name=\"claims\" tests=\"{}\" failures=\"{claim_fail}\" errors=\"0\" skipped=\"{claim_skip}\"{stamp}>",
        notes.len()
    );
    totals.0 += notes.len();
    totals.1 += claim_fail;
    totals.3 += claim_skip;
    for c in &notes {
        let _ = write!(
            suites,
            "    <testcase classname=\"claims\" name=\"{}\">",
            xml(c.id)
        );
        match c.status {
            Status::Pass => {}
            Status::Fail => {
                let _ = write!(
                    suites,
                    "<failure message=\"{}\" type=\"claim\">{}\n{}</failure>",
                    xml(c.statement),
                    xml(c.check),
                    xml(&c.detail)
                );
            }
            Status::Differs | Status::Info | Status::NotEvaluated => {
                let why = c.reason.map_or(String::new(), |r| format!(" (why: {r})"));
                let _ = write!(
                    suites,
                    "<skipped message=\"{}: {}{}\"/>",
                    c.status.as_str(),
                    xml(&c.detail),
                    xml(&why)
                );
            }
        }
        suites.push_str("</testcase>\n");
    }
    suites.push_str("  </testsuite>\n");
    let figure_errors = &run.figure_errors;
    for (k, m) in run.matrices.iter().enumerate() {
        let name = xml(&m.matrix.name);
        let file = xml(&display_path(&m.matrix.path));
        // ` file="…"` in the GitLab style; ` line="…"` likewise, per case.
        let file_attr = if gitlab {
            format!(" file=\"{file}\"")
        } else {
            String::new()
        };
        let line_attr = |line: u64| {
            if gitlab {
                format!(" line=\"{line}\"")
            } else {
                String::new()
            }
        };
        let mut body = String::new();
        let (mut tests, mut errors, mut listed_ok, mut listed_err) = (0, 0, 0, 0);
        let mut failures = 0;
        for (_, msg) in figure_errors.iter().filter(|(i, _)| *i == k) {
            tests += 1;
            failures += 1;
            let _ = writeln!(
                body,
                "    <testcase classname=\"{name}\" name=\"figure\"{file_attr}><failure message=\"{}\" type=\"figure\">{file}: {}</failure></testcase>",
                xml(msg),
                xml(msg)
            );
        }
        let mut skipped = 0;
        for c in run
            .claims
            .iter()
            .filter(|c| c.user.as_ref().is_some_and(|u| u.matrix == k))
        {
            tests += 1;
            let _ = write!(
                body,
                "    <testcase classname=\"{name}\" name=\"{}\"{file_attr}{}>",
                xml(c.id),
                line_attr(c.user.as_ref().map_or(0, |u| u.line))
            );
            match c.status {
                Status::Fail => {
                    failures += 1;
                    let _ = write!(
                        body,
                        "<failure message=\"{}\" type=\"check\">{}: {}\n{}</failure>",
                        xml(&c.detail),
                        xml(c.source),
                        xml(c.check),
                        xml(&c.detail)
                    );
                }
                Status::Pass => {}
                _ => {
                    skipped += 1;
                    let _ = write!(
                        body,
                        "<skipped message=\"{}: {}\"/>",
                        c.status.as_str(),
                        xml(&c.detail)
                    );
                }
            }
            body.push_str("</testcase>\n");
        }
        totals.1 += failures;
        let (mut more_ok, mut more_err) = (0usize, 0usize);
        let cases = &m.matrix.cases;
        for i in 0..cases.len() {
            let (id, line) = (cases.id(i), cases.line(i));
            match m.error(i) {
                None if listed_ok < MAX_JUNIT_CASES => {
                    listed_ok += 1;
                    let _ = writeln!(
                        body,
                        "    <testcase classname=\"{name}\" name=\"{}\"{file_attr}{}/>",
                        xml(id),
                        line_attr(line)
                    );
                }
                None => more_ok += 1,
                Some(msg) if listed_err < MAX_JUNIT_CASES => {
                    listed_err += 1;
                    let _ = writeln!(
                        body,
                        "    <testcase classname=\"{name}\" name=\"{}\"{file_attr}{}><error message=\"{}\" type=\"case error\">{file}:{}: {}</error></testcase>",
                        xml(id),
                        line_attr(line),
                        xml(msg),
                        line,
                        xml(msg)
                    );
                }
                Some(_) => more_err += 1,
            }
        }
        tests += listed_ok + listed_err;
        errors += listed_err;
        if more_ok + more_err > 0 {
            tests += 1;
            let _ = write!(
                body,
                "    <testcase classname=\"{name}\" name=\"… {} more cases ({more_ok} ok, {more_err} failed): see results.csv\">",
                more_ok + more_err
            );
            if more_err > 0 {
                errors += 1;
                let _ = write!(
                    body,
                    "<error message=\"{more_err} more failed cases\" type=\"case error\"/>"
                );
            }
            body.push_str("</testcase>\n");
        }
        totals.0 += tests;
        totals.2 += errors;
        totals.3 += skipped;
        let _ = writeln!(
            suites,
            "  <testsuite name=\"{name}\" tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\" skipped=\"{skipped}\"{stamp}>"
        );
        suites.push_str(&body);
        suites.push_str("  </testsuite>\n");
    }
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = write!(
        s,
        "<testsuites name=\"casebook\" tests=\"{}\" failures=\"{}\" errors=\"{}\"",
        totals.0, totals.1, totals.2
    );
    if gitlab {
        let _ = write!(s, " skipped=\"{}\"", totals.3);
    }
    s.push_str(">\n");
    s.push_str(&suites);
    s.push_str("</testsuites>\n");
    s
}

/// Failed cases listed in summary.md.
const MAX_SUMMARY_ERRORS: usize = 50;

/// `summary.md`: fit for a CI job summary or a pull-request comment.
pub fn summary(run: &Run) -> String {
    let mut s = String::from("# casebook report\n\n");
    // The Notes' claims the run evaluated (those of the matrices that opt in).
    let notes: Vec<&crate::claims::Claim> =
        run.claims.iter().filter(|c| c.user.is_none()).collect();
    let _ = writeln!(
        s,
        "{} cases in {} matrices: {} ok, {} failed.{}{}\n",
        run.case_count(),
        run.matrices.len(),
        run.case_count() - run.error_count(),
        run.error_count(),
        if notes.is_empty() {
            String::new()
        } else {
            format!(
                " The Notes' claims: {} pass, {} fail, {} differ from the Note.",
                run.notes_with(Status::Pass),
                run.notes_with(Status::Fail),
                run.notes_with(Status::Differs)
            )
        },
        if run.claims.iter().any(|c| c.user.is_some()) {
            format!(
                " Checks: {} pass, {} fail.",
                run.checks_with(Status::Pass),
                run.failed_checks()
            )
        } else {
            String::new()
        }
    );
    s.push_str("| matrix | cases | ok | failed |\n|---|---:|---:|---:|\n");
    for m in &run.matrices {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            markdown(&m.matrix.name),
            m.matrix.cases.len(),
            m.ok_count(),
            m.error_count()
        );
    }
    let figure_errors = &run.figure_errors;
    if !figure_errors.is_empty() {
        let _ = writeln!(
            s,
            "\n## Figures that could not be drawn\n\n{} figure(s); their matrices count as failed.\n",
            figure_errors.len()
        );
        for (k, msg) in figure_errors {
            let _ = writeln!(
                s,
                "- **{}**: {}",
                markdown(&run.matrices[*k].matrix.name),
                markdown(msg)
            );
        }
    }
    let checks: Vec<&crate::claims::Claim> =
        run.claims.iter().filter(|c| c.user.is_some()).collect();
    if !checks.is_empty() {
        let _ = writeln!(
            s,
            "\n## Checks\n\nThe matrices' own `# check:` requirements: {} pass, {} fail.\n",
            run.checks_with(Status::Pass),
            run.failed_checks()
        );
        s.push_str("| status | matrix | check | requirement | measured |\n|---|---|---|---|---|\n");
        for c in &checks {
            let matrix = c
                .user
                .as_ref()
                .map_or("", |u| run.matrices[u.matrix].matrix.name.as_str());
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} |",
                c.status.as_str(),
                markdown(matrix),
                markdown(&format!("{}: {}", c.id, c.check)),
                markdown(c.statement),
                markdown(&c.detail)
            );
        }
    }
    if !notes.is_empty() {
        s.push_str("\n## Claims\n\n| status | claim | measured |\n|---|---|---|\n");
    }
    for c in notes.iter().filter(|c| c.status != Status::NotEvaluated) {
        let _ = writeln!(
            s,
            "| {} | {} | {} |",
            c.status.as_str(),
            markdown(c.statement),
            markdown(&match c.reason {
                Some(r) => format!("{} — why: {r}", c.detail),
                None => c.detail.clone(),
            })
        );
    }
    let unevaluated: Vec<String> = notes
        .iter()
        .filter(|c| c.status == Status::NotEvaluated)
        .map(|c| format!("`{}`", c.id))
        .collect();
    if !unevaluated.is_empty() {
        let _ = writeln!(
            s,
            "\nNot evaluated (no case of the matrices that opt in is in scope): {}.",
            unevaluated.join(", ")
        );
    }
    let failed: Vec<(&str, &str, &str)> = run
        .matrices
        .iter()
        .flat_map(|m| {
            m.outcomes
                .errors()
                .map(move |(i, e)| (m.matrix.name.as_str(), m.matrix.cases.id(i), e))
        })
        .take(MAX_SUMMARY_ERRORS + 1)
        .collect();
    if !failed.is_empty() {
        s.push_str("\n## Failed cases\n\n| matrix | case | message |\n|---|---|---|\n");
        for (m, c, e) in failed.iter().take(MAX_SUMMARY_ERRORS) {
            let _ = writeln!(s, "| {} | {} | {} |", markdown(m), markdown(c), markdown(e));
        }
        if run.error_count() > MAX_SUMMARY_ERRORS {
            let _ = writeln!(
                s,
                "\n… {} more failed cases in the report.",
                run.error_count() - MAX_SUMMARY_ERRORS
            );
        }
    }
    s
}
