//! User solvers end to end: a `*.solver.toml` declares a model that runs as
//! its own program; casebook keeps its workers and speaks JSON lines to them.
//!
//! The isolation tests use a POSIX `sh` worker (always present), so they run
//! on every machine; the Knacke example needs `python3` and is skipped
//! loudly without it, except under CI, where it fails.

use crate::common::*;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// y = x, except for the cases named after a way to fail.
const WORKER: &str = r#"#!/bin/sh
echo "worker starting" >&2
echo '{"casebook_protocol": 1}'
while IFS= read -r line; do
  id=$(printf '%s\n' "$line" | sed -n 's/.*"id":"\([^"]*\)".*/\1/p')
  x=$(printf '%s\n' "$line" | sed -n 's/.*"x":\([-0-9.eE+]*\).*/\1/p')
  case "$id" in
    crash) echo "boom: the model fell over" >&2; exit 3 ;;
    garbage) echo "Traceback (most recent call last):" ;;
    missing) printf '{"id":"%s","outputs":{}}\n' "$id" ;;
    nan) printf '{"id":"%s","outputs":{"y":NaN}}\n' "$id" ;;
    modelerr) printf '{"id":"%s","error":"no convergence at x = %s"}\n' "$id" "$x" ;;
    hang) sleep 300 & echo $! > sleep.pid; wait ;;
    withseries) printf '{"id":"%s","outputs":{"y":%s},"series":{"h":[[0,0],[1,%s]]}}\n' "$id" "$x" "$x" ;;
    *) printf '{"id":"%s","outputs":{"y":%s}}\n' "$id" "$x" ;;
  esac
done
"#;

fn declaration(workers: Option<u32>, timeout_s: f64) -> String {
    let workers = workers.map_or(String::new(), |w| format!("workers = {w}\n"));
    format!(
        r#"name = "user.echo"
title = "y = x, for tests"
command = ["sh", "worker.sh"]
timeout_s = {timeout_s}
{workers}
[[params]]
name = "x"
unit = "-"
doc = "the input"

[[outputs]]
name = "y"
unit = "-"
doc = "the input again"

[[series]]
name = "h"
x_label = "s"
y_label = "x s"
"#
    )
}

fn setup(matrix: &str, workers: Option<u32>, timeout_s: f64) -> tempfile::TempDir {
    let t = tempfile::tempdir().unwrap();
    std::fs::create_dir(t.path().join("solver")).unwrap();
    write(t.path(), "solver/worker.sh", WORKER);
    write(
        t.path(),
        "solver/echo.solver.toml",
        &declaration(workers, timeout_s),
    );
    write(t.path(), "m.csv", matrix);
    t
}

fn ok_rows(prefix: char, n: usize) -> String {
    (1..=n)
        .map(|i| format!("{prefix}{i:02},user.echo,{i}.25\n"))
        .collect()
}

/// The rows of `results.csv` by case: (status, message, y).
fn rows(dir: &Path) -> Vec<(String, String, String, String)> {
    let mut r = csv::Reader::from_path(dir.join("out/m/results.csv")).unwrap();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            (
                rec[0].to_string(),
                rec[2].to_string(),
                rec[3].to_string(),
                rec[5].to_string(),
            )
        })
        .collect()
}

/// Whether process `pid` still runs (a zombie, killed but not yet reaped
/// by init, does not), waiting up to 2 s for it to go.
fn alive(pid: i32) -> bool {
    let running = || {
        // SAFETY: signal 0 only checks that the process exists.
        let exists = unsafe { libc::kill(pid, 0) == 0 };
        let zombie = std::fs::read_to_string(format!("/proc/{pid}/stat")).is_ok_and(|s| {
            s.rsplit(')')
                .next()
                .is_some_and(|r| r.trim_start().starts_with('Z'))
        });
        exists && !zombie
    };
    let until = Instant::now() + Duration::from_secs(2);
    while running() {
        if Instant::now() > until {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    false
}

#[test]
fn each_failure_stays_in_its_own_case_and_the_worker_is_restarted() {
    let bad = "crash,user.echo,1\ngarbage,user.echo,2\nmissing,user.echo,3\nnan,user.echo,4\nmodelerr,user.echo,5\nhang,user.echo,6\n";
    let matrix = format!(
        "case,solver,x\n{}{bad}{}",
        ok_rows('a', 10),
        ok_rows('b', 20)
    );
    let t = setup(&matrix, Some(2), 1.0);
    let started = Instant::now();
    let out = casebook(
        t.path(),
        &["m.csv", "--solvers", "solver", "-o", "out", "--jobs", "2"],
    );
    assert_eq!(code(&out), 1, "case errors: exit 1\n{}", stderr(&out));
    assert!(
        started.elapsed() < Duration::from_secs(30),
        "the hang costs its timeout, not the run"
    );
    let rows = rows(t.path());
    assert_eq!(rows.len(), 36, "no case is lost");
    let by = |id: &str| rows.iter().find(|r| r.0 == id).unwrap().clone();
    for (id, says) in [
        (
            "crash",
            "the worker exited (exit status 3); its last stderr lines: worker starting | boom: the model fell over",
        ),
        ("garbage", "not JSON: `Traceback (most recent call last):`"),
        ("missing", "did not return the declared output `y`"),
        ("nan", "non-finite"),
        ("modelerr", "no convergence at x = 5.0"),
        ("hang", "timed out after 1 s"),
    ] {
        let (_, status, message, _) = by(id);
        assert_eq!(status, "error", "{id}");
        assert!(message.contains(says), "{id}: {message}");
    }
    for (id, status, message, y) in &rows {
        if id.starts_with('a') || id.starts_with('b') {
            assert_eq!(status, "ok", "{id}: {message}");
            let x: f64 = id[1..].parse::<f64>().unwrap() + 0.25;
            assert_eq!(y.parse::<f64>().unwrap(), x, "{id}");
        }
    }
    for (id, _, message, _) in &rows {
        assert!(
            !message.contains("restarted") || ["garbage", "missing", "nan"].contains(&id.as_str()),
            "{id}: {message}"
        );
    }
    // The hung case's worker was killed with its whole process group: the
    // `sleep` it started is gone too.
    let pid: i32 = std::fs::read_to_string(t.path().join("solver/sleep.pid"))
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    std::thread::sleep(Duration::from_millis(100));
    assert!(
        !alive(pid),
        "the timed-out worker's child {pid} outlived it"
    );
    // The workers' stderr is in the matrix's report folder.
    let log = std::fs::read_to_string(t.path().join("out/m/user.echo.stderr.log")).unwrap();
    assert!(log.contains("boom: the model fell over"), "{log}");
    assert!(log.contains("worker starting"));
    let manifest = std::fs::read_to_string(t.path().join("out/manifest.json")).unwrap();
    assert!(
        manifest.contains("\"declaration\": \"solver/echo.solver.toml\""),
        "{manifest}"
    );
    assert!(
        manifest.contains("\"command\": [\n        \"sh\",\n        \"worker.sh\"\n      ]"),
        "{manifest}"
    );
}

#[test]
fn results_are_identical_whatever_jobs_and_workers() {
    let matrix = format!(
        "case,solver,x\n{}sweep,user.echo,lin:0:1:50\n",
        ok_rows('c', 30)
    );
    let mut seen: Vec<Vec<u8>> = Vec::new();
    for (workers, jobs) in [(Some(1), "1"), (None, "2"), (Some(3), "2")] {
        let t = setup(&matrix, workers, 10.0);
        let out = casebook(
            t.path(),
            &["m.csv", "--solvers", "solver", "-o", "out", "--jobs", jobs],
        );
        assert_eq!(code(&out), 0, "{}", stderr(&out));
        seen.push(std::fs::read(t.path().join("out/m/results.csv")).unwrap());
    }
    assert!(
        seen.windows(2).all(|w| w[0] == w[1]),
        "results.csv differs across --jobs/workers"
    );
}

#[test]
fn shards_merge_to_the_unsharded_results() {
    let matrix = format!("case,solver,x\n{}", ok_rows('c', 40));
    let t = setup(&matrix, None, 10.0);
    let whole = casebook(t.path(), &["m.csv", "--solvers", "solver", "-o", "out"]);
    assert_eq!(code(&whole), 0, "{}", stderr(&whole));
    for k in 1..=2 {
        let o = casebook(
            t.path(),
            &[
                "m.csv",
                "--solvers",
                "solver",
                "--shard",
                &format!("{k}/2"),
                "-o",
                &format!("s{k}"),
            ],
        );
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    }
    let merged = casebook(t.path(), &["merge", "s1", "s2", "-o", "merged"]);
    assert_eq!(code(&merged), 0, "{}", stderr(&merged));
    assert_eq!(
        std::fs::read(t.path().join("out/m/results.csv")).unwrap(),
        std::fs::read(t.path().join("merged/m/results.csv")).unwrap()
    );
    // A declaration changed since the shards ran is refused.
    write(
        t.path(),
        "solver/echo.solver.toml",
        &declaration(Some(1), 10.0),
    );
    let stale = casebook(t.path(), &["merge", "s1", "s2", "-o", "merged2"]);
    assert_eq!(code(&stale), 2);
    assert!(
        stderr(&stale).contains("changed since the shards ran"),
        "{}",
        stderr(&stale)
    );
}

#[test]
fn check_reads_declarations_and_starts_nothing() {
    let t = setup("case,solver,x\na,user.echo,1\n", None, 10.0);
    write(
        t.path(),
        "solver/worker.sh",
        &format!("touch started\n{WORKER}"),
    );
    let out = casebook(t.path(), &["check", "m.csv", "--solvers", "solver"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert!(
        !t.path().join("solver/started").exists(),
        "check started a worker"
    );
    // A bad declaration is a located file error with a suggestion.
    write(
        t.path(),
        "solver/echo.solver.toml",
        &declaration(None, 10.0).replace("title =", "titel ="),
    );
    let out = casebook(t.path(), &["check", "m.csv", "--solvers", "solver"]);
    assert_eq!(code(&out), 2);
    let err = stderr(&out);
    assert!(
        err.contains("echo.solver.toml:2:1") && err.contains("did you mean `title`"),
        "{err}"
    );
    // `solvers` lists and describes a user solver like a built-in.
    write(
        t.path(),
        "solver/echo.solver.toml",
        &declaration(None, 10.0),
    );
    let list = casebook(t.path(), &["solvers", "--solvers", "solver"]);
    assert!(
        stdout(&list).contains(
            "User solvers:\nuser.echo            y = x, for tests (solver/echo.solver.toml)"
        ),
        "{}",
        stdout(&list)
    );
    let one = casebook(t.path(), &["solvers", "user.echo", "--solvers", "solver"]);
    assert!(
        stdout(&one).contains("x  [-]  required"),
        "{}",
        stdout(&one)
    );
    let typo = casebook(t.path(), &["solvers", "user.eco", "--solvers", "solver"]);
    assert!(
        stderr(&typo).contains("did you mean `user.echo`"),
        "{}",
        stderr(&typo)
    );
}

#[test]
fn a_declaration_among_the_inputs_is_read_and_may_not_shadow_a_builtin() {
    let t = setup("case,solver,x\na,user.echo,1\n", None, 10.0);
    let out = casebook(t.path(), &["m.csv", "solver/echo.solver.toml", "-o", "out"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    write(
        t.path(),
        "solver/echo.solver.toml",
        &declaration(None, 10.0).replace("user.echo", "parachute.linear"),
    );
    let out = casebook(t.path(), &["check", "m.csv", "--solvers", "solver"]);
    assert_eq!(code(&out), 2);
    assert!(
        stderr(&out).contains("`parachute.linear` is the name of a built-in solver"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn ctrl_c_ends_hung_workers_and_their_children() {
    let matrix = "case,solver,x\nhang,user.echo,1\n";
    let t = setup(matrix, None, 60.0);
    let child = Command::new(env!("CARGO_BIN_EXE_casebook"))
        .args(["m.csv", "--solvers", "solver", "-o", "out"])
        .current_dir(t.path())
        .env("CI", "true")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pidfile = t.path().join("solver/sleep.pid");
    let until = Instant::now() + Duration::from_secs(20);
    while !pidfile.exists() && Instant::now() < until {
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(50));
    let sleeper: i32 = std::fs::read_to_string(&pidfile)
        .unwrap()
        .trim()
        .parse()
        .unwrap();
    // SAFETY: signal 0 only checks that the process exists.
    assert!(
        unsafe { libc::kill(sleeper, 0) } == 0,
        "the worker's child runs"
    );
    // SAFETY: signalling our own child.
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let t0 = Instant::now();
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        t0.elapsed() < Duration::from_secs(5),
        "Ctrl-C does not wait for the case's timeout"
    );
    std::thread::sleep(Duration::from_millis(100));
    assert!(
        !alive(sleeper),
        "a worker's child outlived the interrupted run"
    );
    assert!(
        !t.path().join("out").exists(),
        "an interrupted run writes no report"
    );
}

/// `python3`, or `None` after saying loudly why the test is skipped (a
/// failure under CI).
fn python() -> Option<&'static str> {
    let ok = Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if ok {
        return Some("python3");
    }
    let msg = "SKIPPED: python3 is not installed, so the Knacke user-solver example is not run (install it: apt-get install -y python3)";
    if std::env::var_os("CI").is_some() {
        panic!("{msg} (CI is set: this test must run)");
    }
    eprintln!("\n{msg}\n");
    None
}

/// Pflanz's X_1 for a drag area ∝ (t/t_f)^n, written here independently of
/// the example's Python (see examples/user-solver/knacke.py).
fn pflanz_x1(a: f64, n: f64) -> f64 {
    let tau = (n * (n + 1.0) * a / (n + 2.0)).powf(1.0 / (n + 1.0));
    if tau < 1.0 {
        tau.powf(n) * ((n + 2.0) / (2.0 * n + 2.0)).powi(2)
    } else {
        (1.0 + 1.0 / ((n + 1.0) * a)).powi(-2)
    }
}

#[test]
fn the_knacke_example_runs_and_agrees_with_two_body_in_the_rigid_limit() {
    if python().is_none() {
        return;
    }
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/user-solver");
    let t = tempfile::tempdir().unwrap();
    let out = casebook(
        t.path(),
        &[example.to_str().unwrap(), "-o", "out", "--strict"],
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    // Every Knacke case: X1 from the ballistic mass ratio it reports, by an
    // independent evaluation of Pflanz's closed form, and F = X1 q CdS.
    let mut r = csv::Reader::from_path(t.path().join("out/fig3_knacke/results.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |name: &str| {
        h.iter()
            .position(|c| c.split(' ').next() == Some(name))
            .unwrap()
    };
    let (a, x1, n, q, cds, f) = (
        col("A"),
        col("X1"),
        col("n"),
        col("q"),
        col("CdS"),
        col("F_max"),
    );
    let mut knacke = 0;
    for rec in r.records() {
        let rec = rec.unwrap();
        if &rec[1] != "user.knacke" {
            continue;
        }
        knacke += 1;
        let num = |k: usize| rec[k].parse::<f64>().unwrap();
        let want = pflanz_x1(num(a), num(n));
        assert!(
            (num(x1) - want).abs() < 1e-12,
            "{}: X1 {} vs {want}",
            &rec[0],
            num(x1)
        );
        let force = want * num(q) * num(cds);
        assert!((num(f) - force).abs() < 1e-9 * force, "{}: F_max", &rec[0]);
    }
    assert_eq!(knacke, 10);
    // The rigid limit of the two-body model is Pflanz's: a riser 200 times
    // stiffer than the filling (t_f/T = 200) and a light canopy (m1 = m2/1000)
    // leave an elastic overshoot of about n T/(2π t_f) = 0.16 %. A light
    // payload (A ≈ 0.5) makes the deceleration matter, so X1 is well below 1.
    let m = "case,solver,rho [kg/m^3],q [Pa],m1 [kg],m2 [kg],m [kg],tf_T [-],CdS [m^2],t_f [s],n [-]\n\
             rigid,parachute.two_body,1.225,2000,0.001,1,,200,1,0.05,2\n\
             pflanz,user.knacke,1.225,2000,,,1.001,,1,0.05,2\n";
    write(t.path(), "rigid.csv", m);
    let out = casebook(
        t.path(),
        &[
            "rigid.csv",
            "--solvers",
            example.to_str().unwrap(),
            "-o",
            "rigid",
        ],
    );
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let mut r = csv::Reader::from_path(t.path().join("rigid/rigid/results.csv")).unwrap();
    let h = r.headers().unwrap().clone();
    let e = h.iter().position(|c| c == "E_max [-]").unwrap();
    let a = h.iter().position(|c| c == "A [-]").unwrap();
    let recs: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    let two_body: f64 = recs[0][e].parse().unwrap();
    let knacke: f64 = recs[1][e].parse().unwrap();
    let ballistic: f64 = recs[1][a].parse().unwrap();
    assert!(
        (0.3..3.0).contains(&ballistic),
        "A = {ballistic}: the deceleration matters"
    );
    assert!(knacke < 0.9, "X1 = {knacke}");
    let rel = (two_body - knacke).abs() / knacke;
    assert!(
        rel < 5e-3,
        "two-body {two_body} vs Knacke/Pflanz {knacke}: {rel:e}"
    );
}

#[test]
fn diff_says_when_a_user_model_changed() {
    let t = setup("case,solver,x\na,user.echo,1\n", None, 10.0);
    let run = |out: &str| {
        let o = casebook(t.path(), &["m.csv", "--solvers", "solver", "-o", out]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    };
    run("old");
    run("same");
    let same = casebook(t.path(), &["diff", "old", "same"]);
    assert_eq!(code(&same), 0);
    assert!(!stdout(&same).contains("model"), "{}", stdout(&same));
    write(
        t.path(),
        "solver/echo.solver.toml",
        &declaration(None, 10.0).replace("the input again", "the input, echoed"),
    );
    run("new");
    let d = casebook(t.path(), &["diff", "old", "new"]);
    // The answers are the same: told, not counted as a difference.
    assert_eq!(code(&d), 0, "{}", stdout(&d));
    assert!(
        stdout(&d).contains("model user.echo changed: declaration SHA-256"),
        "{}",
        stdout(&d)
    );
    let md = casebook(t.path(), &["diff", "old", "new", "--format", "md"]);
    assert!(
        stdout(&md).contains("- model `user.echo` changed"),
        "{}",
        stdout(&md)
    );
}

/// The first ```LANG block after `heading` in the README.
fn readme_block(heading: &str, lang: &str) -> String {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let section = &readme[readme.find(heading).expect("README section")..];
    let open = format!("```{lang}\n");
    let start = section.find(&open).expect("README block") + open.len();
    let len = section[start..].find("```").unwrap();
    section[start..start + len].to_string()
}

#[test]
fn the_readme_declaration_and_worker_run_as_shown() {
    if python().is_none() {
        return;
    }
    let t = tempfile::tempdir().unwrap();
    let toml = readme_block("### User solvers", "toml").replace("knacke.py", "worker.py");
    write(t.path(), "k.solver.toml", &toml);
    write(
        t.path(),
        "worker.py",
        &readme_block("### User solvers", "python"),
    );
    write(
        t.path(),
        "m.csv",
        "case,solver,q [psf],CdS [ft^2]\na,user.knacke,40,10\n",
    );
    let out = casebook(t.path(), &["m.csv", "k.solver.toml", "-o", "out"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let results = std::fs::read_to_string(t.path().join("out/m/results.csv")).unwrap();
    // 1.8 q CdS, in SI inside and in the declared lbf in results.csv.
    let f: f64 = results
        .lines()
        .nth(1)
        .unwrap()
        .rsplit(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((f - 720.0).abs() < 1e-9, "{results}");
}

#[test]
fn lets_checks_series_and_dispersions_work_with_a_user_solver() {
    let matrix = "# samples: 40\n# seed: 7\n\
                  # let: z [-] = 3 * y\n\
                  # check: small | z <= 30 | z stays small\n\
                  # chart: h | series=h\n\
                  case,solver,x\n\
                  withseries,user.echo,2\n\
                  spread,user.echo,normal:5:1\n";
    let t = setup(matrix, None, 10.0);
    let out = casebook(t.path(), &["m.csv", "--solvers", "solver", "-o", "out"]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    let results = std::fs::read_to_string(t.path().join("out/m/results.csv")).unwrap();
    let mut r = csv::Reader::from_reader(results.as_bytes());
    let h = r.headers().unwrap().clone();
    let (x, z) = (
        h.iter().position(|c| c == "x [-]").unwrap(),
        h.iter().position(|c| c == "z [-]").unwrap(),
    );
    let mut n = 0;
    for rec in r.records() {
        let rec = rec.unwrap();
        let (xv, zv): (f64, f64) = (rec[x].parse().unwrap(), rec[z].parse().unwrap());
        assert!((zv - 3.0 * xv).abs() < 1e-12, "{}", &rec[0]);
        n += 1;
    }
    assert_eq!(n, 41, "one case and 40 samples");
    assert!(
        t.path().join("out/m/stats.csv").is_file(),
        "the samples are summarised"
    );
    let chart = std::fs::read_to_string(t.path().join("out/m/chart-1.json")).unwrap();
    assert!(
        chart.contains("withseries"),
        "the series is charted: {chart}"
    );
    let summary = std::fs::read_to_string(t.path().join("out/summary.md")).unwrap();
    assert!(summary.contains("check.small"), "{summary}");
    // Two declarations of one name: both files are named.
    write(
        t.path(),
        "solver/again.solver.toml",
        &declaration(None, 10.0).replace("y = x, for tests", "another"),
    );
    let out = casebook(t.path(), &["check", "m.csv", "--solvers", "solver"]);
    assert_eq!(code(&out), 2);
    assert!(
        stderr(&out).contains("solver `user.echo` is declared here and in"),
        "{}",
        stderr(&out)
    );
}
