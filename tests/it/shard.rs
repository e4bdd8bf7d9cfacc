//! `run --shard K/N` + `merge` give the report of an unsharded run, byte for byte.

use crate::common::*;

#[test]
fn three_shards_merge_into_the_unsharded_report() {
    let t = with_bundled_inputs();
    // A matrix with failing cases too, so errors travel through the shards.
    write(
        &t.path().join("inputs"),
        "mixed.csv",
        "# chart: M | x=tf_T | y=M | by=n\ncase,solver,n,tf_T\nrow,parachute.linear,1;2;-1,lin:0.1:3:30\n",
    );
    assert_eq!(code(&casebook(t.path(), &["run", "-o", "whole"])), 1);
    for k in 1..=3 {
        let o = casebook(
            t.path(),
            &["run", "--shard", &format!("{k}/3"), "-o", &format!("s{k}")],
        );
        assert!(code(&o) <= 1, "{}", stderr(&o));
    }
    let o = casebook(t.path(), &["merge", "s3", "s1", "s2", "-o", "merged"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let (a, b) = (
        snapshot(&t.path().join("whole")),
        snapshot(&t.path().join("merged")),
    );
    assert_eq!(
        a.iter().map(|f| &f.0).collect::<Vec<_>>(),
        b.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for ((p, x), (_, y)) in a.iter().zip(&b) {
        assert!(
            x == y,
            "{} differs between the unsharded and the merged report",
            p.display()
        );
    }
    // Each shard computed only its own cases (together: all of them).
    let count = |k: u32| -> usize {
        let s =
            std::fs::read_to_string(t.path().join(format!("s{k}/parachute_fig2/outcomes.json")))
                .unwrap();
        s.matches("\"i\":").count()
    };
    let per: Vec<usize> = (1..=3).map(count).collect();
    assert_eq!(per.iter().sum::<usize>(), 964);
    assert!(
        per.iter().all(|&c| c > 200),
        "{per:?}: the hash spreads cases evenly"
    );
}

#[test]
fn merge_refuses_incomplete_or_mismatched_shards() {
    let t = with_bundled_inputs();
    for k in 1..=2 {
        assert_eq!(
            code(&casebook(
                t.path(),
                &["run", "--shard", &format!("{k}/2"), "-o", &format!("s{k}")]
            )),
            0
        );
    }
    let o = casebook(t.path(), &["merge", "s1", "-o", "m"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("shard 2/2 is missing"),
        "{}",
        stderr(&o)
    );
    let o = casebook(t.path(), &["merge", "s1", "s1", "-o", "m"]);
    assert_eq!(code(&o), 2);
    // An input edited after the shards ran is detected.
    let f = t.path().join("inputs/parachute_opening_load.csv");
    let text = std::fs::read_to_string(&f).unwrap().replace("2000", "2001");
    std::fs::write(&f, text).unwrap();
    let o = casebook(t.path(), &["merge", "s1", "s2", "-o", "m"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("changed since the shards ran"),
        "{}",
        stderr(&o)
    );
    assert!(!t.path().join("m").exists());
    // A report is not a shard.
    assert_eq!(code(&casebook(t.path(), &["run", "-o", "r"])), 0);
    let o = casebook(t.path(), &["merge", "r", "-o", "m"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("not a casebook shard file") || stderr(&o).contains("is not a shard"),
        "{}",
        stderr(&o)
    );
    let o = casebook(t.path(), &["run", "--shard", "3/2", "-o", "x"]);
    assert_eq!(code(&o), 2);
}

/// `casebook run --shard auto` in a child process with the scheduler's
/// variables set; the shard's manifest says which shard it ran.
fn auto_shard(
    dir: &std::path::Path,
    vars: &[(&str, &str)],
    extra: &[&str],
) -> std::process::Output {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_casebook"));
    cmd.current_dir(dir).env("CI", "true");
    for v in [
        "CI_NODE_INDEX",
        "CI_NODE_TOTAL",
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_MAX",
        "SLURM_ARRAY_TASK_STEP",
        "SLURM_ARRAY_TASK_COUNT",
        "JOB_COMPLETION_INDEX",
    ] {
        cmd.env_remove(v);
    }
    cmd.envs(vars.iter().copied());
    cmd.args(["run", "m.csv", "--shard", "auto", "-o", "s"])
        .args(extra);
    cmd.output().unwrap()
}

#[test]
fn shard_auto_reads_gitlab_slurm_and_kubernetes_indices() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\nrow,parachute.linear,1;2,lin:0.1:3:10\n",
    );
    let shard_of = |o: &std::process::Output| -> String {
        assert_eq!(code(o), 0, "{}", stderr(o));
        let m: serde_json::Value =
            serde_json::from_slice(&std::fs::read(t.path().join("s/manifest.json")).unwrap())
                .unwrap();
        m["shard"].as_str().unwrap().to_string()
    };
    let gitlab = auto_shard(
        t.path(),
        &[("CI_NODE_INDEX", "2"), ("CI_NODE_TOTAL", "3")],
        &[],
    );
    assert_eq!(shard_of(&gitlab), "2/3");
    let slurm = auto_shard(
        t.path(),
        &[
            ("SLURM_ARRAY_TASK_ID", "5"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
        ],
        &[],
    );
    assert_eq!(shard_of(&slurm), "5/8");
    let k8s = auto_shard(
        t.path(),
        &[("JOB_COMPLETION_INDEX", "0")],
        &["--shards", "4"],
    );
    assert_eq!(shard_of(&k8s), "1/4");
    // Nothing set, or the Kubernetes index without a count: usage errors.
    let none = auto_shard(t.path(), &[], &[]);
    assert_eq!(code(&none), 2);
    assert!(
        stderr(&none).contains("no scheduler's job index is set"),
        "{}",
        stderr(&none)
    );
    let k8s = auto_shard(t.path(), &[("JOB_COMPLETION_INDEX", "0")], &[]);
    assert_eq!(code(&k8s), 2);
    assert!(stderr(&k8s).contains("--shards N"), "{}", stderr(&k8s));
}
