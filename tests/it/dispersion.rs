//! Sampled matrices end to end: file errors with positions, determinism
//! across processes, `--jobs` and sharding, and `diff` over stats.csv.

use crate::common;

use crate::common::{casebook, code, stderr, stdout, write};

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

/// A CSV file as header → column index and rows of fields.
fn table(path: &std::path::Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap()
}

/// Exact Ishigami indices for a = 7, b = 0.1 (Ishigami & Homma 1990;
/// Sobol' 1993): (input, S1, ST).
const ISHIGAMI: [(&str, f64, f64); 3] = [
    ("x1", 0.3139, 0.5576),
    ("x2", 0.4424, 0.4424),
    ("x3", 0.0, 0.2437),
];

/// The bundled Ishigami matrix (formula rows, `# sensitivity: sobol`)
/// against the analytic indices. With 16,384 base samples the SD of each
/// estimate is at most 0.008 (numpy, 100 designs), so 0.03 is ≥ 3.7 SD.
/// Whether the 95 % intervals hold the exact values is a statement about
/// many designs, tested by the next test.
#[test]
fn sobol_indices_of_the_ishigami_function_match_the_analytic_ones() {
    let t = tempfile::tempdir().unwrap();
    let input = common::bundled_inputs().join("sobol_ishigami.csv");
    let o = casebook(t.path(), &["run", input.to_str().unwrap(), "-o", "r"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (h, rows) = table(&t.path().join("r/sobol_ishigami/sobol.csv"));
    assert_eq!(
        h.join(","),
        "row,output,input,S1,S1_lo,S1_hi,ST,ST_lo,ST_hi,n,note"
    );
    assert_eq!(rows.len(), 3);
    for (row, (input, s1, st)) in rows.iter().zip(ISHIGAMI) {
        assert_eq!(row[col(&h, "input")], input);
        let v = |c: &str| row[col(&h, c)].parse::<f64>().unwrap();
        println!(
            "{input}: S1 {} [{}, {}] (exact {s1}), ST {} [{}, {}] (exact {st})",
            v("S1"),
            v("S1_lo"),
            v("S1_hi"),
            v("ST"),
            v("ST_lo"),
            v("ST_hi")
        );
        assert!((v("S1") - s1).abs() < 0.03, "{input}: S1 {}", v("S1"));
        assert!((v("ST") - st).abs() < 0.03, "{input}: ST {}", v("ST"));
        // Each interval holds its estimate and is as narrow as N allows
        // (about ±2 SD: ≤ 0.06 wide at this N).
        for (e, lo, hi) in [("S1", "S1_lo", "S1_hi"), ("ST", "ST_lo", "ST_hi")] {
            assert!(
                v(lo) < v(e) && v(e) < v(hi) && v(hi) - v(lo) < 0.06,
                "{input}: {e} {row:?}"
            );
        }
        assert_eq!(row[col(&h, "n")], "16384");
    }
    // Saltelli's design: N·(d + 2) = 16384 · 5 cases, A's ids as before.
    let results = std::fs::read_to_string(t.path().join("r/sobol_ishigami/results.csv")).unwrap();
    assert_eq!(results.lines().count(), 1 + 16384 * 5);
    for id in [
        "ishigami.s00001,",
        "ishigami.b16384,",
        "ishigami.ab1.s00001,",
        "ishigami.ab3.s16384,",
    ] {
        assert!(results.contains(id), "{id}");
    }
    let page = std::fs::read_to_string(t.path().join("r/sobol_ishigami/index.html")).unwrap();
    assert!(
        page.contains("81920 solves in all"),
        "the evaluation count is on the page"
    );
    assert!(page.contains("1000 resamples"));
}

/// The intervals' coverage end to end: 40 independent Ishigami designs
/// (one per row: a row's samples are keyed by its id) of N = 512. Each 95 %
/// interval should hold its exact value in about 38 of 40; fewer than 33
/// for one index, or than 216 of all 240, has probability below 0.1 %
/// (binomial), while intervals that are too narrow or off-centre fall far
/// below.
#[test]
fn sobol_intervals_hold_the_exact_ishigami_indices_at_their_level() {
    let t = tempfile::tempdir().unwrap();
    let pi = "3.141592653589793";
    let u = format!("uniform:-{pi}:{pi}");
    let mut m = String::from(
        "# samples: 512\n# sensitivity: sobol\n# let: f [-] = sin(x1) + 7 * sin(x2)^2 + 0.1 * x3^4 * sin(x1)\ncase,solver,x1,x2,x3\n",
    );
    for r in 1..=40 {
        m.push_str(&format!("i{r:02},formula,{u},{u},{u}\n"));
    }
    write(t.path(), "cover.csv", &m);
    let o = casebook(t.path(), &["run", "cover.csv", "-o", "r"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (h, rows) = table(&t.path().join("r/cover/sobol.csv"));
    assert_eq!(rows.len(), 120);
    let mut held = [0usize; 6];
    for row in &rows {
        let k = ISHIGAMI
            .iter()
            .position(|e| e.0 == row[col(&h, "input")])
            .unwrap();
        let v = |c: &str| row[col(&h, c)].parse::<f64>().unwrap();
        let (_, s1, st) = ISHIGAMI[k];
        held[k] += usize::from(v("S1_lo") <= s1 && s1 <= v("S1_hi"));
        held[3 + k] += usize::from(v("ST_lo") <= st && st <= v("ST_hi"));
    }
    println!("intervals holding the exact value, of 40 (S1 x1..x3, ST x1..x3): {held:?}");
    assert!(held.iter().all(|&h| h >= 33), "{held:?}");
    assert!(held.iter().sum::<usize>() >= 216, "{held:?}");
}

#[test]
fn sobol_indices_are_the_same_across_jobs_and_shards() {
    let t = tempfile::tempdir().unwrap();
    write(
        t.path(),
        "s.csv",
        "# samples: 256\n# sampling: lhs\n# sensitivity: sobol\n# let: y [-] = a * exp(b) * c\n\
         case,solver,a,b,c\nr,formula,uniform:1:2,normal:0:0.5,1;2\n",
    );
    let run = |out: &str, extra: &[&str]| {
        let mut args = vec!["run", "s.csv", "-o", out];
        args.extend(extra);
        let o = casebook(t.path(), &args);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    };
    run("one", &["--jobs", "1"]);
    run("two", &["--jobs", "2"]);
    run("shard1", &["--shard", "1/2"]);
    run("shard2", &["--shard", "2/2"]);
    let o = casebook(t.path(), &["merge", "shard1", "shard2", "-o", "merged"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let one = common::snapshot(&t.path().join("one"));
    assert_eq!(one, common::snapshot(&t.path().join("two")));
    assert_eq!(one, common::snapshot(&t.path().join("merged")));
    // Two sweep points × two inputs; the indices of y do not depend on the
    // factor c (common random numbers: the same samples at both points).
    let (h, rows) = table(&t.path().join("one/s/sobol.csv"));
    assert_eq!(rows.len(), 4, "{rows:?}");
    let s1 = |r: &Vec<String>| r[col(&h, "S1")].clone();
    assert_eq!((rows[0][0].as_str(), rows[2][0].as_str()), ("r.1", "r.2"));
    assert_eq!(s1(&rows[0]), s1(&rows[2]));
}

const CORRELATED: &str = "# samples: 2000\n# seed: 3\n# correlation: t_f, k = 0.7\n# correlation: k, m2 = -0.3\n\
case,solver,n,t_f [s],k [N/m],m1 [kg],m2 [kg]\n\
a,parachute.linear,2,normal:0.1:0.01,uniform:900:1100,1,triangular:80:100:120\n";

/// Spearman's ρ of two columns (average ranks; no ties in continuous samples).
fn spearman(x: &[f64], y: &[f64]) -> f64 {
    let rank = |v: &[f64]| {
        let mut o: Vec<usize> = (0..v.len()).collect();
        o.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
        let mut r = vec![0.0; v.len()];
        for (k, &i) in o.iter().enumerate() {
            r[i] = k as f64;
        }
        r
    };
    let (rx, ry) = (rank(x), rank(y));
    let n = x.len() as f64;
    let m = (n - 1.0) / 2.0;
    let cov: f64 = rx.iter().zip(&ry).map(|(a, b)| (a - m) * (b - m)).sum();
    let var: f64 = rx.iter().map(|a| (a - m) * (a - m)).sum();
    cov / var
}

fn inputs_of(dir: &std::path::Path, names: &[&str]) -> Vec<Vec<f64>> {
    let (h, rows) = table(&dir.join("results.csv"));
    names
        .iter()
        .map(|n| {
            let c = h
                .iter()
                .position(|x| x.split(' ').next() == Some(n))
                .unwrap();
            rows.iter().map(|r| r[c].parse().unwrap()).collect()
        })
        .collect()
}

#[test]
fn correlated_inputs_reach_their_targets_and_keep_their_marginals() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "c.csv", CORRELATED);
    let independent: String = CORRELATED
        .lines()
        .filter(|l| !l.starts_with("# correlation"))
        .map(|l| format!("{l}\n"))
        .collect();
    write(t.path(), "i.csv", &independent);
    for m in ["c.csv", "i.csv"] {
        let o = casebook(t.path(), &["run", m, "-o", &format!("out-{m}")]);
        assert_eq!(code(&o), 0, "{}", stderr(&o));
    }
    let names = ["t_f", "k", "m2"];
    let c = inputs_of(&t.path().join("out-c.csv/c"), &names);
    let i = inputs_of(&t.path().join("out-i.csv/i"), &names);
    // Iman–Conover only reorders: each input's values are the independent run's.
    for (a, b) in c.iter().zip(&i) {
        let (mut a, mut b) = (a.clone(), b.clone());
        a.sort_by(f64::total_cmp);
        b.sort_by(f64::total_cmp);
        assert_eq!(a, b);
    }
    // Sampling error of ρ at N = 2000: (1 − ρ²)/√N ≤ 0.022.
    let tk = spearman(&c[0], &c[1]);
    let km = spearman(&c[1], &c[2]);
    let tm = spearman(&c[0], &c[2]);
    assert!(
        (tk - 0.7).abs() < 0.03 && (km + 0.3).abs() < 0.03,
        "{tk} {km}"
    );
    // t_f and m2 get the correlation the two targets imply through k
    // (the matrix sets it to 0: the Cholesky factor keeps it near 0).
    assert!(tm.abs() < 0.05, "{tm}");
    assert!(
        spearman(&i[0], &i[1]).abs() < 0.05,
        "the independent run is independent"
    );
    // The report says both, and the page shows the matrices side by side.
    let csv = std::fs::read_to_string(t.path().join("out-c.csv/c/correlation.csv")).unwrap();
    assert!(
        csv.starts_with("row,input_a,input_b,target,sampled\r\n"),
        "{csv}"
    );
    assert!(csv.contains("a,t_f,k,0.7,"), "{csv}");
    let page = std::fs::read_to_string(t.path().join("out-c.csv/c/index.html")).unwrap();
    assert!(
        page.contains("Correlated inputs")
            && page.contains(": target")
            && page.contains(": sampled")
    );
    // Deterministic across processes and --jobs.
    let o = casebook(t.path(), &["run", "c.csv", "-o", "again", "--jobs", "1"]);
    assert_eq!(code(&o), 0);
    assert_eq!(
        common::snapshot(&t.path().join("out-c.csv")),
        common::snapshot(&t.path().join("again"))
    );
}

#[test]
fn bad_correlations_are_file_errors_at_their_lines() {
    let t = tempfile::tempdir().unwrap();
    let head = "case,solver,n,t_f [s],k [N/m],m1 [kg],m2 [kg]\n";
    let row = "a,parachute.linear,2,normal:0.1:0.01,uniform:900:1100,1,triangular:80:100:120\n";
    for (directives, position, words) in [
        (
            "# correlation: t_f, k = 0.9\n# correlation: k, m2 = 0.9\n# correlation: t_f, m2 = -0.9\n",
            "bad.csv:2",
            "smallest eigenvalue is -0.8",
        ),
        (
            "# correlation: t_f, kk = 0.5\n",
            "bad.csv:2:21",
            "did you mean `k`",
        ),
        (
            "# correlation: t_f, m1 = 0.5\n",
            "bad.csv:2:16",
            "no row disperses both",
        ),
        (
            "# correlation: t_f, k = 1.5\n",
            "bad.csv:2",
            "outside −1 … 1",
        ),
        (
            "# correlation: t_f = 0.5\n",
            "bad.csv:2",
            "expected `# correlation: A, B = RHO`",
        ),
        (
            "# correlation: t_f, t_f = 0.5\n",
            "bad.csv:2",
            "correlated with itself",
        ),
        (
            "# correlation: t_f, k = 0.5\n# correlation: k, t_f = 0.2\n",
            "bad.csv:3",
            "already set on line 2",
        ),
        (
            "# sensitivity: sobol\n# correlation: t_f, k = 0.5\n",
            "bad.csv:2",
            "Sobol' indices assume independent inputs",
        ),
        ("# sensitivity: morris\n", "bad.csv:2", "expected sobol"),
    ] {
        let body = format!("# samples: 50\n{directives}{head}{row}");
        write(t.path(), "bad.csv", &body);
        let o = casebook(t.path(), &["check", "bad.csv"]);
        let e = stderr(&o);
        assert_eq!(code(&o), 2, "{body}: {e}");
        assert!(e.contains(position) && e.contains(words), "{body}\n{e}");
    }
    // A positive definite target with three pairs passes.
    write(
        t.path(),
        "good.csv",
        &format!(
            "# samples: 50\n# correlation: t_f, k = 0.9\n# correlation: k, m2 = 0.9\n# correlation: t_f, m2 = 0.7\n{head}{row}"
        ),
    );
    let o = casebook(t.path(), &["check", "good.csv"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}

#[test]
fn samples_are_checked_against_their_declarations() {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "m.csv", MATRIX);
    let o = casebook(t.path(), &["run", "m.csv", "-o", "r"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (h, rows) = table(&t.path().join("r/m/inputs.csv"));
    // Row a (its first sweep point only: the samples repeat at a.2) and b.
    let ids: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(ids, ["a.1", "a.1", "a.1", "b"], "{rows:?}");
    let k = rows.iter().find(|r| r[col(&h, "input")] == "k").unwrap();
    assert_eq!(k[col(&h, "unit")], "N/m");
    assert_eq!(k[col(&h, "distribution")], "uniform:900:1100");
    assert_eq!(k[col(&h, "mean_declared")], "1000.0");
    assert_eq!(k[col(&h, "p05_declared")], "910.0");
    // A Latin hypercube: KS distance at most 1/N; every input matches.
    for r in &rows {
        let d: f64 = r[col(&h, "ks_d")].parse().unwrap();
        assert!(d <= 1.0 / 300.0 + 1e-12, "{r:?}");
        assert_eq!(r[col(&h, "matches")], "yes");
    }
    // Negative case: samples outside the parameter's range have no value
    // (their cases fail): the sample is not the declared one, and says so.
    write(
        t.path(),
        "lost.csv",
        "# samples: 500\ncase,solver,n,tf_T\na,parachute.linear,2,normal:0.5:0.3\n",
    );
    let o = casebook(t.path(), &["run", "lost.csv", "-o", "l"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let (h, rows) = table(&t.path().join("l/lost/inputs.csv"));
    assert_eq!(rows[0][col(&h, "matches")], "no", "{rows:?}");
    let page = std::fs::read_to_string(t.path().join("l/lost/index.html")).unwrap();
    assert!(
        page.contains("1 dispersed input does not match its declaration"),
        "page flags it"
    );
}

#[test]
fn design_values_say_whether_n_is_enough() {
    let t = tempfile::tempdir().unwrap();
    // p99's interval needs 368 samples for both bounds.
    write(
        t.path(),
        "m.csv",
        &MATRIX.replace("samples: 300", "samples: 800"),
    );
    let o = casebook(t.path(), &["run", "m.csv", "-o", "r"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let (h, rows) = table(&t.path().join("r/m/convergence.csv"));
    assert_eq!(
        h.join(","),
        "row,output,percentile,n,n_ok,value,ci_lo,ci_hi"
    );
    let ns: Vec<&str> = rows
        .iter()
        .filter(|r| r[0] == "b")
        .map(|r| r[col(&h, "n")].as_str())
        .collect();
    assert_eq!(ns, ["25", "50", "100", "200", "400", "800"]);
    // The last point is the design value of stats.csv.
    let stats = std::fs::read_to_string(t.path().join("r/m/stats.csv")).unwrap();
    let p99 = stats
        .lines()
        .find(|l| l.starts_with("b,M,"))
        .unwrap()
        .split(',')
        .nth(12)
        .unwrap()
        .to_string();
    let last = rows.iter().rfind(|r| r[0] == "b").unwrap();
    assert_eq!(last[col(&h, "value")], p99);
    let page = std::fs::read_to_string(t.path().join("r/m/index.html")).unwrap();
    assert!(
        page.contains("the last doubling (400 → 800 samples) moved it by"),
        "verdict on the page"
    );
    // p99.865 with 300 samples: the interval has no upper bound.
    write(t.path(), "m.csv", &MATRIX.replace("M:p99", "M:p99865"));
    let o = casebook(t.path(), &["run", "m.csv", "-o", "r2"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let page = std::fs::read_to_string(t.path().join("r2/m/index.html")).unwrap();
    assert!(page.contains("needs at least 2731 samples"), "cannot judge");
}
