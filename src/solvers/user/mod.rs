//! Solvers a user brings: a `NAME.solver.toml` declares the parameters and
//! outputs of a model that runs as its own program, and casebook keeps
//! worker processes of it alive for the run and speaks JSON lines to them
//! ([`protocol`]). A worker that exits, hangs, or answers with anything but
//! the expected line fails only the case it was solving; it is killed with
//! its process group and a new one takes the next case.
//!
//! Like Dakota's fork interface and OpenMDAO's ExternalCodeComp, the model
//! is any program; unlike them, one process serves many cases, so a Python
//! model costs its JSON round trip per case, not its interpreter's start.

pub mod declaration;
mod log;
pub mod pool;
pub mod protocol;
mod worker;

use crate::matrix::FileError;
use crate::solver::{CaseError, Inputs, Outcome, OutputSpec, ParamSpec, Provenance, Solver};
use crate::solver::{SolverRef, Text};
pub use declaration::Declaration;
pub use pool::{kill_all, live_count, shutdown_all};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

/// A lock, whether or not a thread panicked while holding it (the data a
/// user solver's locks guard — idle workers, logs, the live list — stays
/// valid across a panic).
pub(crate) fn lock<T>(m: &std::sync::Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The file name every declaration ends with.
pub const SUFFIX: &str = ".solver.toml";

/// Whether `path` names a solver declaration.
pub fn is_declaration(path: &Path) -> bool {
    path.file_name()
        .and_then(|n| n.to_str())
        .is_some_and(|n| n.len() > SUFFIX.len() && n.to_ascii_lowercase().ends_with(SUFFIX))
}

/// A solver declared by a `*.solver.toml`.
pub struct UserSolver {
    decl: Declaration,
    series: Vec<Text>,
    pool: Arc<pool::Pool>,
}

impl UserSolver {
    /// The solver of a declaration, starting at most `workers` processes
    /// (the declaration's own `workers` first).
    pub fn new(decl: Declaration, workers: usize) -> UserSolver {
        let launch = pool::Launch {
            program: decl.program.clone(),
            args: decl.command[1..].to_vec(),
            dir: decl.dir.clone(),
            timeout: Duration::from_secs_f64(decl.timeout_s),
        };
        let pool = pool::Pool::new(launch, decl.workers.unwrap_or(workers));
        UserSolver {
            series: decl
                .series
                .iter()
                .map(|s| Text::Owned(s.name.clone()))
                .collect(),
            decl,
            pool,
        }
    }

    pub fn declaration(&self) -> &Declaration {
        &self.decl
    }
}

impl Solver for UserSolver {
    fn name(&self) -> &str {
        &self.decl.name
    }
    fn title(&self) -> &str {
        &self.decl.title
    }
    fn params(&self) -> &[ParamSpec] {
        &self.decl.params
    }
    fn outputs(&self) -> &[OutputSpec] {
        &self.decl.outputs
    }
    fn series(&self) -> &[Text] {
        &self.series
    }
    fn provenance(&self) -> Option<Provenance> {
        Some(Provenance {
            declaration: crate::run::display_path(&self.decl.path),
            sha256: self.decl.sha256.clone(),
            command: self.decl.command.clone(),
        })
    }
    fn take_log(&self) -> Option<String> {
        lock(&self.pool.log).take()
    }

    fn solve(&self, inputs: &Inputs<'_>) -> Result<Outcome, CaseError> {
        let timeout = self.pool.timeout();
        let mut w = self.pool.take().map_err(CaseError::new)?;
        let answer = w
            .send(&protocol::request(inputs))
            .and_then(|()| w.receive(timeout));
        let line = match answer {
            Ok(line) => line,
            Err(f) => {
                self.pool.discard(w);
                return Err(CaseError::new(pool::describe(&f, timeout)));
            }
        };
        match protocol::reply(&line, inputs.case, &self.decl.outputs, &self.decl.series) {
            protocol::Reply::Solved(values, series) => {
                self.pool.give_back(w);
                Ok(Outcome { values, series })
            }
            protocol::Reply::Failed(message) => {
                self.pool.give_back(w);
                Err(CaseError::new(message))
            }
            protocol::Reply::Broken(why) => {
                self.pool.discard(w);
                Err(CaseError::new(format!("{why} (the worker was restarted)")))
            }
        }
    }
}

/// The declarations among `paths` (files given, and the `*.solver.toml` of
/// folders given, not recursive) and in `dirs` (`--solvers`), sorted by
/// path within each folder.
pub fn discover(paths: &[PathBuf], dirs: &[PathBuf]) -> Result<Vec<PathBuf>, FileError> {
    let mut found = Vec::new();
    for p in paths {
        if p.is_dir() {
            found.extend(in_folder(p)?);
        } else if is_declaration(p) {
            found.push(p.clone());
        }
    }
    for d in dirs {
        if d.is_dir() {
            let here = in_folder(d)?;
            if here.is_empty() {
                return Err(FileError::new(d, "the folder holds no solver declarations")
                    .help("name each declaration NAME.solver.toml, or pass the file itself"));
            }
            found.extend(here);
        } else if d.is_file() {
            found.push(d.clone());
        } else {
            return Err(FileError::new(d, "no such file or folder")
                .help("pass a folder of *.solver.toml files, or one such file, to --solvers"));
        }
    }
    let mut seen = std::collections::HashSet::new();
    found.retain(|p| seen.insert(p.clone()));
    Ok(found)
}

fn in_folder(dir: &Path) -> Result<Vec<PathBuf>, FileError> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| FileError::new(dir, format!("cannot read the folder: {e}")))?;
    let mut here: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|f| f.is_file() && is_declaration(f))
        .collect();
    here.sort();
    Ok(here)
}

/// The solvers the files declare, each with at most `workers` processes
/// unless its declaration says; every file error, and two declarations of
/// one name, are reported together.
pub fn load(files: &[PathBuf], workers: usize) -> (Vec<Arc<UserSolver>>, Vec<FileError>) {
    let builtin = |n: &str| crate::solvers::find(n).is_some();
    let mut solvers: Vec<Arc<UserSolver>> = Vec::new();
    let mut errors = Vec::new();
    for f in files {
        match declaration::read(f, &builtin) {
            Ok(d) => {
                if let Some(first) = solvers.iter().find(|s| s.decl.name == d.name) {
                    errors.push(
                        FileError::new(
                            f,
                            format!(
                                "solver `{}` is declared here and in {}",
                                d.name,
                                first.decl.path.display()
                            ),
                        )
                        .help("give each solver its own name"),
                    );
                    continue;
                }
                solvers.push(Arc::new(UserSolver::new(d, workers)));
            }
            Err(e) => errors.push(e),
        }
    }
    (solvers, errors)
}

/// The user solvers `matrices` name, once each and by name, as the
/// manifest (and a shard's manifest) records them.
pub fn manifest_entries<'m>(
    matrices: impl Iterator<Item = &'m crate::matrix::Matrix>,
) -> Vec<crate::format::manifest::ManifestSolver> {
    let mut out: Vec<crate::format::manifest::ManifestSolver> = Vec::new();
    for s in matrices.flat_map(|m| &m.solvers) {
        if let Some(provenance) = s.provenance()
            && !out.iter().any(|o| o.name == s.name())
        {
            out.push(crate::format::manifest::ManifestSolver {
                name: s.name().to_string(),
                provenance,
            });
        }
    }
    out.sort_by(|a, b| a.name.cmp(&b.name));
    out
}

/// The handles the matrix parser resolves names against.
pub fn refs(solvers: &[Arc<UserSolver>]) -> Vec<SolverRef> {
    solvers
        .iter()
        .map(|s| SolverRef::declared(Arc::clone(s) as Arc<dyn Solver>))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::is_declaration;
    use std::path::Path;

    #[test]
    fn declarations_are_named_name_dot_solver_dot_toml() {
        assert!(is_declaration(Path::new("dir/knacke.solver.toml")));
        assert!(is_declaration(Path::new("K.SOLVER.TOML")));
        assert!(
            !is_declaration(Path::new(".solver.toml")),
            "a name before the suffix"
        );
        assert!(!is_declaration(Path::new("knacke.toml")));
        assert!(!is_declaration(Path::new("solver.toml")));
    }
}
