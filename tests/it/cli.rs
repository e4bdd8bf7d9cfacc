//! End-to-end tests of the command line, each in its own temp folder.

use crate::common::*;

#[test]
fn default_job_runs_bundled_inputs_and_writes_the_report() {
    let job = default_job();
    let o = &job.output;
    assert_eq!(code(o), 0, "{}", stderr(o));
    let r = job.reports();
    for f in [
        "index.html",
        "style.css",
        "manifest.json",
        "junit.xml",
        "summary.md",
    ] {
        assert!(r.join(f).is_file(), "missing {f}");
    }
    // Every bundled matrix (read from the folder, not a list kept by hand)
    // has its page, its table, and a chart per `# chart:` directive.
    let mut matrices = 0;
    for e in std::fs::read_dir(bundled_inputs()).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_none_or(|x| x != "csv") {
            continue;
        }
        matrices += 1;
        let m = p.file_stem().unwrap().to_str().unwrap().to_string();
        for f in ["index.html", "results.csv", "results.schema.json"] {
            assert!(r.join(&m).join(f).is_file(), "missing {m}/{f}");
        }
        let charts = std::fs::read_to_string(&p)
            .unwrap()
            .lines()
            .take_while(|l| l.starts_with('#'))
            .filter(|l| l.starts_with("# chart:"))
            .count();
        for k in 1..=charts {
            assert!(
                r.join(&m).join(format!("chart-{k}.svg")).is_file(),
                "missing {m}/chart-{k}.svg"
            );
        }
    }
    assert!(matrices >= 15, "{matrices} bundled matrices");
    assert!(stderr(o).contains("wrote reports"), "{}", stderr(o));
    // No claim fails on the bundled matrices; one differs from the Note
    // (shown, counted, but not a failure even with --strict).
    let t = with_bundled_inputs();
    let o = casebook(t.path(), &["run", "--strict", "-o", "strict"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(stderr(&o).contains(" 0 fail, 1 differ"), "{}", stderr(&o));
}

#[test]
fn two_runs_give_byte_identical_reports() {
    // The shared default job (all cores; two threads at least) against a
    // run of its own process on one thread.
    let job = default_job();
    assert_eq!(code(&job.output), 0, "{}", stderr(&job.output));
    let t = with_bundled_inputs();
    assert_eq!(
        code(&casebook(t.path(), &["run", "-o", "a", "--jobs", "1"])),
        0
    );
    let (a, b) = (snapshot(&t.path().join("a")), snapshot(&job.reports()));
    assert_eq!(a.len(), b.len());
    for ((pa, ba), (pb, bb)) in a.iter().zip(&b) {
        assert_eq!(pa, pb);
        assert!(ba == bb, "{} differs between runs", pa.display());
    }
}

/// --strict fails on a failed claim only: n = 1.5 at t_f/T = 2.1 breaks
/// "M ≈ 1 + nT/(2π t_f)" (2.5 % > 1 %) while every case is ok.
#[test]
fn strict_fails_on_a_failed_claim() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "# claims: parachute.linear\ncase,solver,n,tf_T\nloose,parachute.linear,1.5,2.1\n",
    );
    let o = casebook(t.path(), &["m.csv", "-o", "a"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let o = casebook(t.path(), &["m.csv", "-o", "b", "--strict"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("claim failed"), "{}", stderr(&o));
    // The same case in a matrix that does not opt in to the Note's claims:
    // nothing of the Note judges it, and the run says no word of claims.
    write(
        t.path(),
        "own.csv",
        "case,solver,n,tf_T\nloose,parachute.linear,1.5,2.1\n",
    );
    let o = casebook(t.path(), &["own.csv", "-o", "c", "--strict"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(!stderr(&o).contains("claim"), "{}", stderr(&o));
    let index = std::fs::read_to_string(t.path().join("c/index.html")).unwrap();
    assert!(!index.contains("id=\"claims\""), "no claims section");
    assert!(
        !index.contains("not evaluated"),
        "no claim listed as not evaluated"
    );
    let md = std::fs::read_to_string(t.path().join("c/summary.md")).unwrap();
    assert!(!md.contains("## Claims") && !md.contains("Claims:"), "{md}");
    // An unknown claim name is a file error that `check` reports.
    write(
        t.path(),
        "typo.csv",
        "# claims: parachute.lineer\ncase,solver,n,tf_T\na,parachute.linear,1.5,2.1\n",
    );
    let o = casebook(t.path(), &["check", "typo.csv"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("typo.csv:1")
            && stderr(&o).contains("unknown claims `parachute.lineer`")
            && stderr(&o).contains("did you mean `parachute.linear`?"),
        "{}",
        stderr(&o)
    );
}

/// `diff --format md` of the same two reports prints the same bytes in two
/// processes (the Markdown truncation is deterministic).
#[test]
fn diff_markdown_is_identical_across_processes() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\na,parachute.linear,2,lin:1:3:201\n",
    );
    assert_eq!(code(&casebook(t.path(), &["m.csv", "-o", "a"])), 0);
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\na,parachute.linear,2.1,lin:1:3:201\n",
    );
    assert_eq!(code(&casebook(t.path(), &["m.csv", "-o", "b"])), 0);
    let md = || stdout(&casebook(t.path(), &["diff", "a", "b", "--format", "md"]));
    let (x, y) = (md(), md());
    assert!(x.contains("differences beyond tolerance"), "{x}");
    assert_eq!(x, y);
}

#[test]
fn check_validates_without_writing() {
    let t = with_bundled_inputs();
    let o = casebook(t.path(), &["check"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert!(
        stdout(&o).contains("parachute_fig2.csv: 964 cases"),
        "{}",
        stdout(&o)
    );
    assert!(!t.path().join("reports").exists());
}

#[test]
fn solvers_lists_and_describes() {
    let t = tempfile::tempdir().unwrap();
    let o = casebook(t.path(), &["solvers"]);
    assert_eq!(code(&o), 0);
    assert!(stdout(&o).contains("parachute.linear"));
    let o = casebook(t.path(), &["solvers", "parachute.linear"]);
    assert_eq!(code(&o), 0);
    let s = stdout(&o);
    for needle in ["Parameters:", "tf_T", "Outputs:", "M_approx"] {
        assert!(s.contains(needle), "{needle} missing from:\n{s}");
    }
    let o = casebook(t.path(), &["solvers", "no.such"]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("known solvers: parachute.linear"));
}

#[test]
fn a_case_error_keeps_its_row_and_exits_1() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\ngood,parachute.linear,2,1\nbad,parachute.linear,-1,1\n",
    );
    let o = casebook(t.path(), &["m.csv", "-o", "out"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let csv = std::fs::read_to_string(t.path().join("out/m/results.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert!(
        lines[0].starts_with("case,solver,status,message,n [-],tf_T [-]"),
        "{}",
        lines[0]
    );
    assert!(
        lines[1].starts_with("good,parachute.linear,ok,,2.0,1.0,"),
        "{}",
        lines[1]
    );
    assert!(
        lines[2].starts_with("bad,parachute.linear,error,"),
        "{}",
        lines[2]
    );
    assert!(lines[2].contains("out of range"), "{}", lines[2]);
}

#[test]
fn a_file_error_exits_2_names_the_place_and_writes_nothing() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "case,solver,n [furlong],tf_T\na,parachute.linear,2,1\n",
    );
    let o = casebook(t.path(), &["m.csv", "-o", "out"]);
    assert_eq!(code(&o), 2);
    let e = stderr(&o);
    assert!(e.contains("m.csv:1:13"), "{e}");
    assert!(e.contains("furlong"), "{e}");
    assert!(!t.path().join("out").exists());
}

#[test]
fn keep_going_runs_the_readable_matrices() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "good.csv",
        "case,solver,n,tf_T\na,parachute.linear,2,1\n",
    );
    write(
        t.path(),
        "bad.csv",
        "case,solver,n,tf_T\na,parachute.linear,two,1\n",
    );
    let o = casebook(t.path(), &[".", "-o", "out", "--keep-going"]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(t.path().join("out/good/results.csv").is_file());
    let index = std::fs::read_to_string(t.path().join("out/index.html")).unwrap();
    assert!(index.contains("could not be read"));
}

#[test]
fn html_escapes_case_ids_on_every_page() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "x.csv",
        "# title: <b>bold</b> title\ncase,solver,n,tf_T\n<script>alert(1)</script>,parachute.linear,2,1\n\"<img src=x onerror=alert(2)>\",parachute.linear,-2,1\n",
    );
    let o = casebook(t.path(), &["x.csv", "-o", "out"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    for page in ["out/index.html", "out/x/index.html"] {
        let html = std::fs::read_to_string(t.path().join(page)).unwrap();
        assert!(
            !html.contains("<script>alert"),
            "{page} has a raw script tag"
        );
        assert!(!html.contains("<img src=x"), "{page} has a raw img tag");
        assert!(!html.contains("<b>bold"), "{page} has raw title markup");
    }
    let page = std::fs::read_to_string(t.path().join("out/x/index.html")).unwrap();
    assert!(
        page.contains("&lt;script&gt;alert(1)&lt;"),
        "the id is shown, escaped"
    );
    let junit = std::fs::read_to_string(t.path().join("out/junit.xml")).unwrap();
    assert!(!junit.contains("<img src=x"));
    let md = std::fs::read_to_string(t.path().join("out/summary.md")).unwrap();
    assert!(
        !md.replace("\\<", "").contains("<img src=x"),
        "`<` is escaped"
    );
}

#[test]
fn refuses_to_replace_a_folder_that_is_not_a_report() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\na,parachute.linear,2,1\n",
    );
    std::fs::create_dir(t.path().join("precious")).unwrap();
    write(&t.path().join("precious"), "thesis.tex", "do not lose me");
    let o = casebook(t.path(), &["m.csv", "-o", "precious"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("not a casebook report"),
        "{}",
        stderr(&o)
    );
    assert!(t.path().join("precious/thesis.tex").is_file());
    // A previous report is replaced, and no temporary folders are left behind.
    assert_eq!(code(&casebook(t.path(), &["m.csv", "-o", "out"])), 0);
    assert_eq!(code(&casebook(t.path(), &["m.csv", "-o", "out"])), 0);
    let leftovers: Vec<_> = std::fs::read_dir(t.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn units_at_the_edges() {
    // The same system in SI and in US units gives the same M and T.
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "u.csv",
        "case,solver,n,t_f [ms],k [lbf/in],m1 [lb],m2 [slug],q [psf],CdS [ft^2]\n\
         us,parachute.linear,2,500,100,10,50,100,200\n",
    );
    // 100 lbf/in = 17512.684 N/m; 10 lb = 4.5359237 kg; 50 slug = 729.6951 kg.
    let k = 100.0 * 0.45359237 * 9.80665 / 0.0254;
    let m2 = 50.0 * 0.45359237 * 9.80665 / 0.3048;
    write(
        t.path(),
        "si.csv",
        &format!(
            "case,solver,n,t_f [s],k [N/m],m1 [kg],m2 [kg],q [Pa],CdS [m^2]\nsi,parachute.linear,2,0.5,{k},4.5359237,{m2},{},{}\n",
            100.0 * 0.45359237 * 9.80665 / (0.3048 * 0.3048),
            200.0 * 0.3048 * 0.3048
        ),
    );
    assert_eq!(
        code(&casebook(t.path(), &["u.csv", "si.csv", "-o", "out"])),
        0
    );
    let row = |m: &str| -> Vec<f64> {
        let csv = std::fs::read_to_string(t.path().join(format!("out/{m}/results.csv"))).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let values: Vec<&str> = lines.next().unwrap().split(',').collect();
        ["M [-]", "T [s]", "F_max [N]"]
            .iter()
            .map(|h| {
                values[header.iter().position(|x| x == h).unwrap()]
                    .parse()
                    .unwrap()
            })
            .collect()
    };
    let (a, b) = (row("u"), row("si"));
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-12 * y.abs(), "{a:?} vs {b:?}");
    }
}

#[test]
fn global_options_go_before_or_after_the_subcommand() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "m.csv",
        "case,solver,n,tf_T\na,parachute.linear,2,1\n",
    );
    for args in [
        &["-q", "run", "m.csv", "-o", "a"][..],
        &["--strict", "-q", "run", "m.csv", "-o", "b"],
        &["run", "m.csv", "-o", "c", "--strict", "-q"],
        &["-q", "--strict", "m.csv", "-o", "d"],
    ] {
        let o = casebook(t.path(), args);
        assert_eq!(code(&o), 0, "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).is_empty(), "{args:?} is quiet: {}", stderr(&o));
    }
    // Without -q the run says what it wrote.
    let o = casebook(t.path(), &["run", "m.csv", "-o", "e"]);
    assert!(stderr(&o).contains("wrote e"), "{}", stderr(&o));
    // An option of `run` before another subcommand is refused, not ignored.
    let o = casebook(t.path(), &["-o", "x", "diff", "a", "b"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("`--output` is an option of `run`"),
        "{}",
        stderr(&o)
    );
}
