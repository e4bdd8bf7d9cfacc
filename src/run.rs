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
    pub units: crate::units::UnitSystem,
}

/// Everything a run produced, ready to be written as a report.
#[derive(Debug)]
pub struct Run {
    pub matrices: Vec<MatrixResults>,
    pub claims: Vec<Claim>,
    /// Files that could not be read (only with `--keep-going`).
    pub failed_files: Vec<FileError>,
    pub options: RunOptions,
    /// Every figure a `# chart:` asks for that cannot be drawn (nothing to
    /// draw: no ok case has the values): (matrix index, message). Such a
    /// matrix counts as failed on the index, in summary.md and junit.xml,
    /// and the run exits 1. Found once, when the run is assembled.
    pub figure_errors: Vec<(usize, String)>,
}

/// Finds the `# chart:` figures of solved matrices that cannot be drawn:
/// (matrix index, message). Drawing is the report layer's job, so the run
/// takes the check as a parameter rather than importing it
/// ([`crate::report::figure_errors`] is the one casebook uses).
pub type FigureCheck = fn(&[MatrixResults], crate::units::UnitSystem) -> Vec<(usize, String)>;

impl Run {
    /// A run from its solved matrices: checks the claims and finds the
    /// figures that cannot be drawn (with `check`, which the report layer
    /// provides: this layer does not draw), once, for every writer to read.
    pub fn new(
        matrices: Vec<MatrixResults>,
        failed_files: Vec<FileError>,
        options: RunOptions,
        check: FigureCheck,
    ) -> Run {
        let mut claims = claims::evaluate(&matrices);
        claims.extend(claims::user::evaluate(&matrices));
        let figure_errors = check(&matrices, options.units);
        Run {
            matrices,
            claims,
            failed_files,
            options,
            figure_errors,
        }
    }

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
    /// The Notes' claims with status `status` (the matrices' own checks
    /// not counted).
    pub fn notes_with(&self, status: claims::Status) -> usize {
        self.claims
            .iter()
            .filter(|c| c.user.is_none() && c.status == status)
            .count()
    }

    /// The matrices' `# check:` requirements with status `status`.
    pub fn checks_with(&self, status: claims::Status) -> usize {
        self.claims
            .iter()
            .filter(|c| c.user.is_some() && c.status == status)
            .count()
    }

    /// The user's `# check:` requirements that failed.
    pub fn failed_checks(&self) -> usize {
        self.checks_with(claims::Status::Fail)
    }

    /// The exit code: 2 unreadable input, 1 a failed case, a failed
    /// `# check:`, a figure that cannot be drawn (or a failed claim with
    /// `--strict`), 0 otherwise.
    pub fn exit_code(&self) -> u8 {
        if !self.failed_files.is_empty() {
            crate::exit::USAGE
        } else if self.error_count() > 0
            || self.failed_checks() > 0
            || !self.figure_errors.is_empty()
            || (self.options.strict && self.failed_claims() > 0)
        {
            crate::exit::FAILED
        } else {
            crate::exit::OK
        }
    }
}

/// The matrix files named by `paths`: files as given, folders' `*.csv` and
/// workbooks (`*.xlsx`, `*.xlsm`, `*.xls`, `*.ods`; not recursive), sorted by name so
/// runs are deterministic. Spreadsheet programs' lock files (`~$book.xlsx`,
/// `.~lock.book.ods#`) are left out.
pub fn discover(paths: &[PathBuf]) -> Result<Vec<PathBuf>, FileError> {
    let mut files = Vec::new();
    for p in paths {
        if p.is_dir() {
            let entries = std::fs::read_dir(p)
                .map_err(|e| FileError::new(p, format!("cannot read the folder: {e}")))?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.is_file() && is_matrix_file(f))
                .collect();
            found.sort();
            if found.is_empty() {
                return Err(FileError::new(
                    p,
                    "the folder holds no matrix files (.csv, .xlsx, .xlsm, .xls, .ods)",
                )
                .help("name matrix files *.csv (or *.xlsx, *.xlsm, *.xls, *.ods), or pass the files themselves"));
            }
            files.extend(found);
        } else if crate::solvers::user::is_declaration(p) {
            // A solver declaration, read by `solvers::user::discover`.
        } else if p.exists() {
            files.push(p.clone());
        } else {
            return Err(FileError::new(p, "no such file or folder")
                .help("pass matrix .csv files or folders that hold them (default: inputs/)"));
        }
    }
    Ok(files)
}

/// A matrix CSV file or a workbook, by its name.
fn is_matrix_file(f: &Path) -> bool {
    let lock = f
        .file_name()
        .and_then(|n| n.to_str())
        .is_some_and(|n| n.starts_with("~$") || n.starts_with(".~lock"));
    !lock
        && (f.extension().is_some_and(|x| x.eq_ignore_ascii_case("csv"))
            || matrix::workbook::is_workbook(f))
}

/// Parse every file. All file errors are collected (so a user sees every
/// problem at once), not just the first.
pub fn load_all(files: &[PathBuf], limits: &Limits) -> (Vec<matrix::Matrix>, Vec<FileError>) {
    load_all_with(files, limits, &crate::solvers::Catalogue::builtin())
}

/// [`load_all`] with the solvers of `solvers` (the built-ins and those
/// declared for the run).
pub fn load_all_with(
    files: &[PathBuf],
    limits: &Limits,
    solvers: &crate::solvers::Catalogue,
) -> (Vec<matrix::Matrix>, Vec<FileError>) {
    let mut ok = Vec::new();
    let mut errors = Vec::new();
    for f in files {
        match matrix::load_file_with(f, limits, solvers) {
            Ok(m) => ok.extend(m),
            Err(e) => errors.push(e),
        }
    }
    // Two files with the same stem (or a sheet named like another file)
    // would write the same report folder.
    let mut seen: Vec<(String, String, PathBuf)> = Vec::new();
    let mut kept = Vec::new();
    for m in ok {
        let key = crate::format::folder_name(&m.name).to_ascii_lowercase();
        if let Some((_, name, first)) = seen.iter().find(|(k, _, _)| *k == key) {
            let mut e = FileError::new(
                &m.path,
                format!(
                    "matrix `{}` would write the same report folder as matrix `{name}` of {}",
                    m.name,
                    first.display()
                ),
            )
            .help("give matrix files (and sheets) distinct names");
            e.sheet = m.origin.sheet.clone().map(Box::new);
            errors.push(e);
            continue;
        }
        seen.push((key, m.name.clone(), m.path.clone()));
        kept.push(m);
    }
    (kept, errors)
}

/// Solve loaded matrices and check claims.
pub fn solve_all(
    matrices: Vec<matrix::Matrix>,
    failed_files: Vec<FileError>,
    options: RunOptions,
    tick: &(dyn Fn(u64) + Sync),
    check: FigureCheck,
) -> Run {
    let results: Vec<MatrixResults> = matrices
        .into_iter()
        .map(|m| {
            let mut r = batch::solve(m, tick);
            // What a user solver's workers wrote to stderr while this
            // matrix was solved goes to its report folder.
            r.solver_logs = r
                .matrix
                .solvers
                .iter()
                .filter_map(|s| s.take_log().map(|log| (s.name().to_string(), log)))
                .collect();
            r
        })
        .collect();
    Run::new(results, failed_files, options, check)
}

/// Convenience for tests and library users: discover, load, solve (with
/// the report layer's figure check, e.g. [`crate::report::figure_errors`]).
pub fn run_paths(
    paths: &[PathBuf],
    options: RunOptions,
    check: FigureCheck,
) -> Result<Run, Vec<FileError>> {
    let files = discover(paths).map_err(|e| vec![e])?;
    let (matrices, errors) = load_all(&files, &Limits::default());
    if !errors.is_empty() && !options.keep_going {
        return Err(errors);
    }
    Ok(solve_all(matrices, errors, options, &|_| {}, check))
}

/// Display a path with forward slashes (stable across platforms in reports).
pub fn display_path(p: &Path) -> String {
    p.to_string_lossy().replace('\\', "/")
}
