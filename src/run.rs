//! A whole run: find matrix files, parse them, solve, check claims.

use crate::batch::{self, MatrixResults};
use crate::claims::{self, Claim};
use crate::matrix::{self, FileError, Limits};
use std::path::{Path, PathBuf};

/// Options that change what a run computes or reports (recorded in the manifest).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    pub strict: bool,
    pub keep_going: bool,
    /// The display-unit preset of the pages and charts (`--units`); results
    /// files stay in reporting units whatever it is.
    pub units: crate::report::display::UnitSystem,
}

/// Everything a run produced, ready to be written as a report.
#[derive(Debug)]
pub struct Run {
    pub matrices: Vec<MatrixResults>,
    pub claims: Vec<Claim>,
    /// Files that could not be read (only with `--keep-going`).
    pub failed_files: Vec<FileError>,
    pub options: RunOptions,
}

impl Run {
    pub fn case_count(&self) -> usize {
        self.matrices.iter().map(|m| m.matrix.cases.len()).sum()
    }
    pub fn error_count(&self) -> usize {
        self.matrices.iter().map(|m| m.error_count()).sum()
    }
    pub fn failed_claims(&self) -> usize {
        self.claims
            .iter()
            .filter(|c| c.status == claims::Status::Fail)
            .count()
    }
    /// Every figure a `# chart:` asks for that cannot be drawn (nothing to
    /// draw: no ok case has the values): (matrix index, message). Such a
    /// matrix counts as failed on the index, in summary.md and junit.xml,
    /// and the run exits 1.
    pub fn figure_errors(&self) -> Vec<(usize, String)> {
        let mut out = Vec::new();
        for (k, m) in self.matrices.iter().enumerate() {
            if m.matrix.directives.charts.is_empty() {
                continue;
            }
            let units = crate::report::display::DisplayUnits::resolve(m, self.options.units);
            for spec in &m.matrix.directives.charts {
                if let Err(e) = crate::report::charts::prepare(m, spec, &units) {
                    out.push((k, e));
                }
            }
        }
        out
    }

    /// The exit code: 2 unreadable input, 1 a failed case, a figure that
    /// cannot be drawn (or a failed claim with `--strict`), 0 otherwise.
    pub fn exit_code(&self) -> i32 {
        if !self.failed_files.is_empty() {
            2
        } else if self.error_count() > 0
            || !self.figure_errors().is_empty()
            || (self.options.strict && self.failed_claims() > 0)
        {
            1
        } else {
            0
        }
    }
}

/// The matrix files named by `paths`: files as given, folders' `*.csv`
/// (not recursive), sorted by name so runs are deterministic.
pub fn discover(paths: &[PathBuf]) -> Result<Vec<PathBuf>, FileError> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_dir() {
            let entries = std::fs::read_dir(p)
                .map_err(|e| FileError::new(p, format!("cannot read the folder: {e}")))?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| {
                    f.is_file() && f.extension().is_some_and(|x| x.eq_ignore_ascii_case("csv"))
                })
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(FileError::new(p, "the folder holds no .csv matrix files")
                    .help("name matrix files *.csv, or pass the files themselves"));
            }
            files.extend(found);
        } else if p.exists() {
            files.push(p.clone());
        } else {
            return Err(FileError::new(p, "no such file or folder")
                .help("pass matrix .csv files or folders that hold them (default: inputs/)"));
        }
    }
    Ok(files)
}

/// Parse every file. All file errors are collected (so a user sees every
/// problem at once), not just the first.
pub fn load_all(files: &[PathBuf], limits: &Limits) -> (Vec<matrix::Matrix>, Vec<FileError>) {
    let mut ok = Vec::new();
    let mut errors = Vec::new();
    for f in files {
        match matrix::load(f, limits) {
            Ok(m) => ok.push(m),
            Err(e) => errors.push(e),
        }
    }
    // Two files with the same stem would write the same report folder.
    let mut seen: Vec<(String, PathBuf)> = Vec::new();
    let mut kept = Vec::new();
    for m in ok {
        let key = report_name(&m.name).to_ascii_lowercase();
        if let Some((_, first)) = seen.iter().find(|(k, _)| *k == key) {
            errors.push(
                FileError::new(
                    &m.path,
                    format!(
                        "matrix `{}` would write the same report folder as {}",
                        m.name,
                        first.display()
                    ),
                )
                .help("give matrix files distinct names"),
            );
            continue;
        }
        seen.push((key, m.path.clone()));
        kept.push(m);
    }
    (kept, errors)
}

/// Names a report sub-folder may not take: the report's own files, and the
/// device names Windows reserves in any folder.
const RESERVED: &[&str] = &[
    "index.html",
    "style.css",
    "manifest.json",
    "junit.xml",
    "summary.md",
    "results.xlsx",
    "con",
    "prn",
    "aux",
    "nul",
    "com1",
    "com2",
    "com3",
    "com4",
    "com5",
    "com6",
    "com7",
    "com8",
    "com9",
    "lpt1",
    "lpt2",
    "lpt3",
    "lpt4",
    "lpt5",
    "lpt6",
    "lpt7",
    "lpt8",
    "lpt9",
];

/// The report sub-folder for a matrix name. Nothing a name holds can make
/// casebook write outside the report folder or over its own files: ASCII
/// letters, digits, `-`, `_` and inner `.` are kept, anything else (path
/// separators, `..`, control characters, look-alike Unicode) becomes `_`; a
/// leading `.` (hidden, and the prefix of casebook's temporary folders) and
/// reserved names get a `_` prefix; the length is capped at 100 characters.
/// Names that collide after this (also ignoring case, for case-insensitive
/// file systems) are a file error in [`load_all`].
pub fn report_name(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .take(100)
        .collect();
    if s.is_empty() {
        s.push_str("matrix");
    }
    let stem = s.split('.').next().unwrap_or("").to_ascii_lowercase();
    if s.starts_with('.')
        || RESERVED.contains(&s.to_ascii_lowercase().as_str())
        || RESERVED[6..].contains(&stem.as_str())
    {
        s.insert(0, '_');
    }
    s
}

/// Solve loaded matrices and check claims.
pub fn solve_all(
    matrices: Vec<matrix::Matrix>,
    failed_files: Vec<FileError>,
    options: RunOptions,
    tick: &(dyn Fn(u64) + Sync),
) -> Run {
    let results: Vec<MatrixResults> = matrices
        .into_iter()
        .map(|m| batch::solve(m, tick))
        .collect();
    let claims = claims::evaluate(&results);
    Run {
        matrices: results,
        claims,
        failed_files,
        options,
    }
}

/// Convenience for tests and library users: discover, load, solve.
pub fn run_paths(paths: &[PathBuf], options: RunOptions) -> Result<Run, Vec<FileError>> {
    let files = discover(paths).map_err(|e| vec![e])?;
    let (matrices, errors) = load_all(&files, &Limits::default());
    if !errors.is_empty() && !options.keep_going {
        return Err(errors);
    }
    Ok(solve_all(matrices, errors, options, &|_| {}))
}

/// Display a path with forward slashes (stable across platforms in reports).
pub fn display_path(p: &Path) -> String {
    p.to_string_lossy().replace('\\', "/")
}

#[cfg(test)]
mod tests {
    use super::report_name;

    #[test]
    fn report_names_stay_inside_the_report() {
        assert_eq!(report_name("parachute_fig2"), "parachute_fig2");
        assert_eq!(report_name("../../etc"), "_.._.._etc");
        assert_eq!(report_name(".."), "_..");
        assert_eq!(report_name(".hidden"), "_.hidden");
        assert_eq!(report_name("a/b\\c:d"), "a_b_c_d");
        assert_eq!(report_name("index.html"), "_index.html");
        assert_eq!(report_name("CON"), "_CON");
        assert_eq!(report_name("nul.txt"), "_nul.txt");
        assert_eq!(report_name("fig２"), "fig_");
        assert_eq!(report_name(""), "matrix");
        assert_eq!(report_name(&"x".repeat(300)).len(), 100);
        for hostile in ["..", "../x", "/abs", "a\u{0}b", "\u{202e}rtl", "con"] {
            let n = report_name(hostile);
            assert!(
                !n.contains('/') && !n.contains('\\') && n != "." && n != "..",
                "{hostile} → {n}"
            );
            assert!(!n.starts_with('.'), "{hostile} → {n}");
        }
    }
}
