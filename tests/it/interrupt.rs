//! A run killed at any moment leaves the previous report exactly as it was.

use crate::common::*;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn start(dir: &std::path::Path, args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_casebook"))
        .args(args)
        .current_dir(dir)
        .env("CI", "true")
        .env_remove("SOURCE_DATE_EPOCH")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

#[test]
fn killed_runs_leave_the_previous_report_intact() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\na,parachute.linear,2,1\n",
    );
    assert_eq!(code(&casebook(t.path(), &["m.csv", "-o", "out"])), 0);
    let before = snapshot(&t.path().join("out"));
    // A long run of the same matrix name: 2,000,000 cases.
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\nbig,parachute.linear,lin:0.5:4:2000,log:0.01:10:1000\n",
    );
    // The signals go at fractions of how long a whole run takes on this
    // machine (reading, solving, writing, the swap), timed first in a
    // folder of its own: fixed delays stopped reaching the end of the run
    // once runs got fast.
    let t0 = Instant::now();
    assert_eq!(code(&casebook(t.path(), &["m.csv", "-o", "timing"])), 0);
    let whole = t0.elapsed().as_secs_f64() * 1000.0;
    let delays: Vec<u64> = [0.02, 0.1, 0.25, 0.45, 0.65, 0.8]
        .iter()
        .map(|f| ((whole * f) as u64).max(20))
        .collect();
    let signals = [libc::SIGINT, libc::SIGTERM, libc::SIGKILL];
    let mut finished_early = 0;
    for (k, ms) in delays.iter().enumerate() {
        let signal = signals[k % signals.len()];
        let child = start(t.path(), &["m.csv", "-o", "out"]);
        std::thread::sleep(Duration::from_millis(*ms));
        let pid = libc::pid_t::try_from(child.id()).unwrap();
        // SAFETY: sending a signal to our own child process.
        unsafe { libc::kill(pid, signal) };
        let t0 = Instant::now();
        let out = child.wait_with_output().unwrap();
        let elapsed = t0.elapsed();
        match out.status.code() {
            Some(0) => {
                // The run finished before the signal: the new report is in place.
                finished_early += 1;
                break;
            }
            Some(130) => {
                let err = String::from_utf8_lossy(&out.stderr);
                assert!(err.contains("interrupt"), "{err}");
                // Stops promptly: reading checks every 65,536 rows, solving
                // every chunk of 256 cases (generous bound for a loaded CI machine).
                assert!(
                    elapsed < Duration::from_secs(10),
                    "took {elapsed:?} to stop"
                );
            }
            None => assert_eq!(signal, libc::SIGKILL),
            other => panic!("unexpected exit {other:?} after signal {signal} at {ms} ms"),
        }
        assert_eq!(
            snapshot(&t.path().join("out")),
            before,
            "the previous report changed after signal {signal} at {ms} ms"
        );
    }
    assert_eq!(
        finished_early, 0,
        "the run was too short to be interrupted at every point ({delays:?} ms of a {whole:.0} ms run)"
    );
    // A complete run replaces the report and removes what killed runs left.
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\nb,parachute.linear,3,1\n",
    );
    assert_eq!(code(&casebook(t.path(), &["m.csv", "-o", "out"])), 0);
    assert_ne!(snapshot(&t.path().join("out")), before);
    let leftovers: Vec<String> = std::fs::read_dir(t.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".out."))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}
