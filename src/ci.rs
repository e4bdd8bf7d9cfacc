//! Talking to CI systems: the GitHub Actions job summary and workflow
//! annotations. (GitLab and others read `junit.xml` from the report folder.)

use crate::run::{Run, display_path};
use std::fmt::Write;

/// Annotations printed at most (GitHub shows 10 per step and 50 per job).
pub const MAX_ANNOTATIONS: usize = 50;

/// Escape a workflow-command message (`%`, CR, LF), as GitHub's toolkit does.
fn escape_data(s: &str) -> String {
    s.replace('%', "%25")
        .replace('\r', "%0D")
        .replace('\n', "%0A")
}

/// Escape a workflow-command property value (also `:` and `,`).
fn escape_property(s: &str) -> String {
    escape_data(s).replace(':', "%3A").replace(',', "%2C")
}

/// `::error file=…,line=…,title=…::message` lines for failed cases, for stdout
/// when `GITHUB_ACTIONS` is set.
pub fn github_annotations(run: &Run) -> String {
    let mut out = String::new();
    let mut n = 0;
    let total = run.error_count();
    'all: for m in &run.matrices {
        let file = escape_property(&display_path(&m.matrix.path));
        for (i, msg) in m.outcomes.errors() {
            if n == MAX_ANNOTATIONS {
                let _ = writeln!(
                    out,
                    "::warning title=casebook::{} more failed cases: see the report",
                    total - n
                );
                break 'all;
            }
            let cases = &m.matrix.cases;
            let _ = writeln!(
                out,
                "::error file={file},line={},title={}::{}",
                cases.line(i),
                escape_property(&format!(
                    "case {} failed",
                    crate::report::escape::terminal(cases.id(i))
                )),
                escape_data(&crate::report::escape::terminal_lines(msg))
            );
            n += 1;
        }
    }
    for c in run
        .claims
        .iter()
        .filter(|c| c.status == crate::claims::Status::Fail)
    {
        let _ = writeln!(
            out,
            "::error title={}::{}",
            escape_property(&format!(
                "claim failed: {}",
                crate::report::escape::terminal(c.id)
            )),
            escape_data(&crate::report::escape::terminal_lines(&format!(
                "{} — {}",
                c.statement, c.detail
            )))
        );
    }
    out
}

/// Append the report's summary.md to `$GITHUB_STEP_SUMMARY`.
pub fn append_step_summary(path: &std::path::Path, summary: &str) -> std::io::Result<()> {
    use std::io::Write as _;
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)?;
    f.write_all(summary.as_bytes())?;
    f.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn workflow_command_escaping() {
        assert_eq!(escape_data("50% a\nb"), "50%25 a%0Ab");
        assert_eq!(escape_property("a:b,c"), "a%3Ab%2Cc");
    }
}
