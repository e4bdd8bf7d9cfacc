//! Helpers for the end-to-end tests: run the real binary in a temp folder.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn casebook(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_casebook"))
        .args(args)
        .current_dir(dir)
        .env_remove("SOURCE_DATE_EPOCH")
        .env_remove("GITHUB_ACTIONS")
        .env_remove("GITHUB_STEP_SUMMARY")
        .env("CI", "true")
        .output()
        .expect("the casebook binary runs")
}

pub fn code(o: &Output) -> i32 {
    o.status.code().expect("exited normally, not by a signal")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn write(dir: &Path, name: &str, content: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, content).unwrap();
    p
}

/// Every file below `dir`, relative path → bytes, sorted.
pub fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push((
                    p.strip_prefix(dir).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                ));
            }
        }
    }
    out.sort();
    out
}

pub fn bundled_inputs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("inputs")
}

/// A temp folder holding a copy of the bundled `inputs/`.
pub fn with_bundled_inputs() -> tempfile::TempDir {
    let t = tempfile::tempdir().unwrap();
    let dst = t.path().join("inputs");
    std::fs::create_dir(&dst).unwrap();
    for e in std::fs::read_dir(bundled_inputs()).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, dst.join(p.file_name().unwrap())).unwrap();
    }
    t
}

/// Runs the rest of the calling `#[test]` in a process of its own: this test
/// binary again, filtered to that one test. For tests that measure what the
/// process around them shares, such as a child's peak memory: `wait4`'s
/// `ru_maxrss` starts from the spawning process's own peak, which in this
/// binary is the peak of every test that ran before.
macro_rules! alone {
    () => {{
        fn here() {}
        if $crate::common::rerun_alone(std::any::type_name_of_val(&here)) {
            return;
        }
    }};
}
pub(crate) use alone;

/// What `alone!` does: in the test binary, runs the test named by `here`
/// (`it::module::test::here`) again in a child and says true once it passed;
/// in that child, says false so that the test goes on.
pub fn rerun_alone(here: &str) -> bool {
    const VAR: &str = "CASEBOOK_TEST_ALONE";
    let test = here
        .strip_prefix("it::")
        .and_then(|t| t.strip_suffix("::here"))
        .unwrap_or_else(|| panic!("not a test of this crate: {here}"));
    if std::env::var_os(VAR).is_some_and(|v| v == test) {
        return false;
    }
    let out = Command::new(std::env::current_exe().unwrap())
        .args([test, "--exact", "--nocapture", "--test-threads=1"])
        .env(VAR, test)
        .output()
        .expect("the test binary runs");
    let (stdout, stderr) = (stdout(&out), self::stderr(&out));
    eprint!("{stderr}");
    assert!(
        out.status.success() && stdout.contains("test result: ok. 1 passed"),
        "{test}, run alone: {}\n{stdout}{stderr}",
        out.status
    );
    true
}

/// The default job (`casebook` with no arguments) on a copy of the bundled
/// `inputs/`, run once per test process and shared by the tests that only
/// read its report (the CLI's, the JUnit schema's, the browser's): each run
/// is the costliest thing a debug build does here. Its folder is under
/// cargo's target tmp dir; folders a previous test process left are removed.
pub struct DefaultJob {
    /// The folder holding `inputs/` and the report, `reports/`.
    pub dir: PathBuf,
    pub output: Output,
}

impl DefaultJob {
    pub fn reports(&self) -> PathBuf {
        self.dir.join("reports")
    }
}

pub fn default_job() -> &'static DefaultJob {
    static JOB: std::sync::OnceLock<DefaultJob> = std::sync::OnceLock::new();
    JOB.get_or_init(|| {
        let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
        let stale = std::time::Duration::from_secs(3600);
        for e in std::fs::read_dir(tmp).into_iter().flatten().flatten() {
            let old = e
                .metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age > stale);
            if old && e.file_name().to_string_lossy().starts_with("default-job") {
                let _ = std::fs::remove_dir_all(e.path());
            }
        }
        let dir = tempfile::Builder::new()
            .prefix("default-job")
            .tempdir_in(tmp)
            .unwrap()
            .keep();
        let inputs = dir.join("inputs");
        std::fs::create_dir(&inputs).unwrap();
        for e in std::fs::read_dir(bundled_inputs()).unwrap() {
            let p = e.unwrap().path();
            std::fs::copy(&p, inputs.join(p.file_name().unwrap())).unwrap();
        }
        let output = casebook(&dir, &[]);
        DefaultJob { dir, output }
    })
}
