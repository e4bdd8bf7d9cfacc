//! Sampled matrices end to end: file errors with positions, determinism
//! across processes, `--jobs` and sharding, and `diff` over stats.csv.

mod common;

use common::{casebook, code, stderr, stdout, write};

const MATRIX: &str = "# samples: 300\n# seed: 9\n# sampling: lhs\n# design: M:p99\n\
case,solver,n,t_f [s],k [N/m],m1 [kg],m2 [kg]\n\
a,parachute.linear,2;3,normal:0.1:0.01,uniform:900:1100,1,triangular:80:100:120\n\
b,parachute.linear,2,truncnormal:0.1:0.02:0.05:0.2,1000,1,100\n";

#[test]
fn samples_are_identical_across_processes_jobs_and_shards() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "m.csv", MATRIX);
    let run = |out: &str, jobs: &str| {
        let o = casebook(t.path(), &["run", "m.csv", "-o", out, "--jobs", jobs]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    };
    run("one", "1");
    run("two", "2");
    let one = common::snapshot(&t.path().join("one"));
    assert_eq!(one, common::snapshot(&t.path().join("two")));
    let stats = std::fs::read_to_string(t.path().join("one/m/stats.csv")).unwrap();
    // Three sampled rows (a at two sweep points, b) × the outputs of parachute.linear.
    assert!(stats.lines().any(|l| l.starts_with("a.1,M,")), "{stats}");
    assert!(stats.lines().any(|l| l.starts_with("a.2,M,")));
    assert!(stats.lines().any(|l| l.starts_with("b,M,")));
    let sens = std::fs::read_to_string(t.path().join("one/m/sensitivity.csv")).unwrap();
    assert!(sens.starts_with("row,output,input,spearman,prcc,prcc_note\r\n"));
    assert!(sens.contains("a.1,M,t_f,") && sens.contains("a.1,M,m2,"));
    let page = std::fs::read_to_string(t.path().join("one/m/index.html")).unwrap();
    assert!(page.contains("Design values") && page.contains("dispersion-1-M-tornado.svg"));
    // Sharded and merged: the same report.
    for k in ["1/2", "2/2"] {
        let dir = format!("shard{}", &k[..1]);
        let o = casebook(t.path(), &["run", "m.csv", "--shard", k, "-o", &dir]);
        assert!(code(&o) == 0, "{}", stderr(&o));
    }
    let o = casebook(t.path(), &["merge", "shard1", "shard2", "-o", "merged"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(one, common::snapshot(&t.path().join("merged")));
    // diff: equal reports are equal; another seed changes the statistics.
    let o = casebook(t.path(), &["diff", "one", "two"]);
    assert_eq!(code(&o), 0, "{}", stdout(&o));
    write(t.path(), "m.csv", &MATRIX.replace("seed: 9", "seed: 10"));
    run("reseeded", "2");
    let o = casebook(t.path(), &["diff", "one", "reseeded", "--format", "json"]);
    assert_eq!(code(&o), 1, "{}", stdout(&o));
    assert!(stdout(&o).contains("\"stats_changes\": [") && stdout(&o).contains("stats:p99"));
}

#[test]
fn bad_distributions_are_file_errors_with_positions() {
    let t = tempfile::tempdir().unwrap();
    let head = "case,solver,n,tf_T\n";
    for (body, position, words) in [
        (
            format!("# samples: 10\n{head}a,parachute.linear,2,normal:1:0\n"),
            "bad.csv:3:22",
            "SD > 0",
        ),
        (
            format!("# samples: 10\n{head}a,parachute.linear,2,uniform:3:1\n"),
            "bad.csv:3:22",
            "LO < HI",
        ),
        (
            format!("# samples: 10\n{head}a,parachute.linear,2,truncnormal:1:0.1:2:3\n"),
            "bad.csv:3:22",
            "neighbourhood of the mean",
        ),
        (
            format!("{head}a,parachute.linear,2,normal:1:0.1\n"),
            "bad.csv:2:22",
            "no `# samples:` directive",
        ),
        (
            "# samples: 0\ncase,solver\n".to_string(),
            "bad.csv:1",
            "≥ 1",
        ),
        (
            format!("# samples: 30000000\n{head}a,parachute.linear,2,1\n"),
            "bad.csv:1",
            "over the limit",
        ),
        (
            format!("# samples: 10\n# design: nope:p99\n{head}a,parachute.linear,2,normal:1:0.1\n"),
            "bad.csv:2",
            "design output `nope`",
        ),
        (
            "# samples: 10\ncase,solver,method,alpha\na,heating.glide,normal:1:1,30\n".to_string(),
            "bad.csv:3:17",
            "cannot be dispersed",
        ),
    ] {
        write(t.path(), "bad.csv", &body);
        let o = casebook(t.path(), &["check", "bad.csv"]);
        let e = stderr(&o);
        assert_eq!(code(&o), 2, "{body}: {e}");
        assert!(e.contains(position) && e.contains(words), "{body}\n{e}");
    }
}

#[test]
fn out_of_range_samples_fail_their_case_only() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "# samples: 500\ncase,solver,n,tf_T\na,parachute.linear,2,normal:0.5:0.3\n",
    );
    let o = casebook(t.path(), &["run", "m.csv", "-o", "r"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let stats = std::fs::read_to_string(t.path().join("r/m/stats.csv")).unwrap();
    let line = stats.lines().find(|l| l.starts_with("a,M,")).unwrap();
    let f: Vec<&str> = line.split(',').collect();
    let (n, failed): (usize, usize) = (f[3].parse().unwrap(), f[4].parse().unwrap());
    // P(tf_T ≤ 0) = Φ(−5/3) = 0.0478: about 24 of 500 fail.
    assert!(n + failed == 500 && (5..60).contains(&failed), "{line}");
}

#[test]
fn an_output_fixed_by_one_input_has_prcc_one_for_it_and_a_reason_for_the_others() {
    // gas.equilibrium_air at a dispersed T and p: T_out is T itself, so its
    // ranks are T's: PRCC(T_out, T) = 1 and PRCC(T_out, p) is undefined (with
    // T held fixed T_out does not vary). Before, the singular rank
    // correlation matrix left both empty without a word.
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "g.csv",
        "# samples: 60\n# seed: 3\ncase,solver,p [Pa],T [K]\ng,gas.equilibrium_air,uniform:5e4:2e5,uniform:300:3000\n",
    );
    let o = casebook(t.path(), &["run", "g.csv", "-o", "out"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let sens = std::fs::read_to_string(t.path().join("out/g/sensitivity.csv")).unwrap();
    assert!(
        sens.starts_with("row,output,input,spearman,prcc,prcc_note\r\n"),
        "{sens}"
    );
    assert!(
        sens.contains("g,T_out,T,1.0,1.0,output determined by this input\r\n"),
        "{sens}"
    );
    let p_row = sens.lines().find(|l| l.starts_with("g,T_out,p,")).unwrap();
    assert!(
        p_row.ends_with(",,undefined: output determined by T"),
        "{p_row}"
    );
    // An output of both inputs keeps ordinary PRCCs and no note.
    let h_rows: Vec<&str> = sens.lines().filter(|l| l.starts_with("g,rho,")).collect();
    assert_eq!(h_rows.len(), 2);
    for l in h_rows {
        let f: Vec<&str> = l.split(',').collect();
        let v: f64 = f[4].parse().unwrap();
        assert!(v.abs() < 1.0 && v.abs() > 0.1 && f[5].is_empty(), "{l}");
    }
    let page = std::fs::read_to_string(t.path().join("out/g/index.html")).unwrap();
    assert!(
        page.contains("p: undefined: output determined by T"),
        "the page says why"
    );
}
