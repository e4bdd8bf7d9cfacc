//! Claims of "Effect of Suspension Line Elasticity on Parachute Loads" about
//! the infinite-mass solution (Eq. 2, Table 1, Fig. 2).

use super::table;
use super::view::cases_with;
use super::{Claim, Status};
use crate::batch::MatrixResults;
use crate::format::number::fmt_num;

/// (matrix name, case index, tf_T, n, M, dt_T, approx_err) of every ok
/// `parachute.linear` case.
struct Point<'a> {
    matrix: &'a str,
    case: &'a str,
    tf_t: f64,
    n: f64,
    m: f64,
    dt_t: f64,
    approx_err: f64,
}

/// Read afresh by each claim rather than collected: at 10⁷ cases a table of
/// points would be most of a run's memory.
fn points<'a>(results: &'a [&'a MatrixResults]) -> impl Iterator<Item = Point<'a>> + 'a {
    let outputs = ["M", "dt_T", "M_approx_raw", "approx_err_raw"];
    cases_with(results, "parachute.linear", ["n"], outputs).filter_map(|row| {
        let [n] = row.inputs;
        let [m, dt, ma, err] = row.outputs;
        let (n, m, dt, ma, err) = (n?, m?, dt?, ma?, err?);
        // tf_T may be an input or follow from t_f, k, m1, m2; recover it
        // from M_approx_raw = 1 + n/(2π tf_T), which the solver always reports.
        let tf_t = n / (2.0 * std::f64::consts::PI * (ma - 1.0));
        Some(Point {
            matrix: row.case.matrix,
            case: row.case.id,
            tf_t,
            n,
            m,
            dt_t: dt,
            approx_err: err,
        })
    })
}

/// The number of `items` and the last greatest of them by `cmp` (as
/// [`Iterator::max_by`]), in one pass.
fn count_and_max_by<T>(
    items: impl Iterator<Item = T>,
    mut cmp: impl FnMut(&T, &T) -> std::cmp::Ordering,
) -> (usize, Option<T>) {
    let mut count = 0;
    let max = items.inspect(|_| count += 1).max_by(&mut cmp);
    (count, max)
}

fn not_evaluated(id: &'static str, statement: &'static str, check: &'static str) -> Claim {
    Claim::not_evaluated(
        id,
        table::source(id),
        statement,
        check,
        "no parachute.linear case in scope",
    )
}

/// Kendall's τ-a between x and y (O(N²); callers pass at most a few thousand points).
fn kendall_tau(xy: &[(f64, f64)]) -> f64 {
    let n = xy.len();
    let mut s = 0i64;
    for i in 0..n {
        for j in i + 1..n {
            let a = (xy[i].0 - xy[j].0).signum() * (xy[i].1 - xy[j].1).signum();
            s += a as i64;
        }
    }
    s as f64 / (n * (n - 1) / 2) as f64
}

pub fn evaluate(results: &[&MatrixResults]) -> Vec<Claim> {
    // 1. "M varies between 1 and 2".
    let one = || {
        let mut claims = Vec::new();
        let (id, st, ck) = table::text("parachute.M_between_1_and_2");
        let (count, hi) = count_and_max_by(points(results), |a, b| a.m.total_cmp(&b.m));
        if let Some(hi) = hi {
            let lo = points(results).min_by(|a, b| a.m.total_cmp(&b.m)).unwrap();
            let ok = lo.m >= 1.0 && hi.m <= 2.0;
            claims.push(Claim {
                user: None,
                id,
                source: table::source(id),
                statement: st,
                check: ck,
                status: Status::passed_if(ok),
                reason: None,
                detail: format!(
                    "{} cases: min M = {} ({}/{}), max M = {} ({}/{})",
                    count,
                    fmt_num(lo.m),
                    lo.matrix,
                    lo.case,
                    fmt_num(hi.m),
                    hi.matrix,
                    hi.case
                ),
            });
        } else {
            claims.push(not_evaluated(id, st, ck));
        }
        claims
    };

    // 2. "M ... is generally decreasing with increasing t_f/T".
    let two = || {
        let mut claims = Vec::new();
        let (id, st, ck) = table::text("parachute.M_decreases_with_tf_T");
        // (key, cases, every `step`-th (tf_T, M) of them, at most 2000 or so):
        // counted in a first pass, sampled in a second.
        type Group<'a> = ((&'a str, u64), usize, Vec<(f64, f64)>);
        let mut groups: Vec<Group> = Vec::new();
        // Indexed by key: a sampled matrix has as many distinct n as cases.
        let mut index: std::collections::HashMap<(&str, u64), usize> =
            std::collections::HashMap::new();
        for p in points(results) {
            let key = (p.matrix, p.n.to_bits());
            let g = *index.entry(key).or_insert_with(|| {
                groups.push((key, 0, Vec::new()));
                groups.len() - 1
            });
            groups[g].1 += 1;
        }
        let mut seen = vec![0usize; groups.len()];
        for p in points(results) {
            let g = index[&(p.matrix, p.n.to_bits())];
            let step = groups[g].1.div_ceil(2000);
            if seen[g].is_multiple_of(step) {
                groups[g].2.push((p.tf_t, p.m));
            }
            seen[g] += 1;
        }
        groups.retain(|(_, count, _)| *count >= 10);
        if groups.is_empty() {
            claims.push(not_evaluated(id, st, ck));
        } else {
            let mut worst = 1.0f64;
            let mut parts = Vec::new();
            for ((matrix, n), _, sample) in &groups {
                let tau = kendall_tau(sample);
                worst = worst.min(-tau);
                parts.push(format!(
                    "{matrix} n={}: τ = {:.3}",
                    fmt_num(f64::from_bits(*n)),
                    tau
                ));
            }
            claims.push(Claim {
                user: None,
                id,
                source: table::source(id),
                statement: st,
                check: ck,
                status: Status::passed_if(worst >= 0.5),
                reason: None,
                detail: parts.join("; "),
            });
        }
        claims
    };

    // 3. "M occurs shortly after full inflation (at approximately t_f + T/4)".
    let three = || {
        let mut claims = Vec::new();
        let (id, st, ck) = table::text("parachute.t_max_near_tf_plus_T_over_4");
        let (count, w) = count_and_max_by(
            points(results).filter(|p| p.tf_t > 2.0 && p.n > 1.0),
            |a, b| (a.dt_t - 0.25).abs().total_cmp(&(b.dt_t - 0.25).abs()),
        );
        if let Some(w) = w {
            let dev = (w.dt_t - 0.25).abs();
            claims.push(Claim {
                user: None,
                id,
                source: table::source(id),
                statement: st,
                check: ck,
                status: Status::passed_if(dev <= 0.05),
                reason: None,
                detail: format!(
                    "{} cases; worst (t_max − t_f)/T = {} at {}/{} (n = {}, t_f/T = {})",
                    count,
                    fmt_num(w.dt_t),
                    w.matrix,
                    w.case,
                    fmt_num(w.n),
                    format_args!("{:.4}", w.tf_t)
                ),
            });
        } else {
            claims.push(not_evaluated(id, st, ck));
        }
        // The Note states it for every case of Table 1; for n = 1 it does not hold.
        let (n1_count, lo, hi) = points(results)
            .filter(|p| p.tf_t > 2.0 && p.n == 1.0)
            .fold((0, f64::INFINITY, f64::NEG_INFINITY), |(k, lo, hi), p| {
                (k + 1, lo.min(p.dt_t), hi.max(p.dt_t))
            });
        let (n1_id, n1_st, n1_ck) = table::text("parachute.t_max_n1");
        if n1_count == 0 {
            claims.push(Claim::not_evaluated(
                n1_id,
                table::source(n1_id),
                n1_st,
                n1_ck,
                "no parachute.linear case with n = 1 and t_f/T > 2",
            ));
        } else {
            claims.push(Claim {
                user: None,
                id: n1_id,
                source: table::source(n1_id),
                statement: n1_st,
                check: n1_ck,
                status: Status::Info,
                reason: None,
                detail: format!(
                    "{} cases with t_f/T > 2: (t_max − t_f)/T ranges from {:.3} to {:.3}",
                    n1_count, lo, hi
                ),
            });
        }
        claims
    };

    // 4. "For t_f/T > 2 and n > 1, M varies approximately as 1 + nT/(2π t_f)".
    let four = || {
        let mut claims = Vec::new();
        let (id, st, ck) = table::text("parachute.M_approx_large_tf_T");
        let (count, w) = count_and_max_by(
            points(results).filter(|p| p.tf_t > 2.0 && p.n > 1.0),
            |a, b| a.approx_err.abs().total_cmp(&b.approx_err.abs()),
        );
        if let Some(w) = w {
            claims.push(Claim {
                user: None,
                id,
                source: table::source(id),
                statement: st,
                check: ck,
                status: Status::passed_if(w.approx_err.abs() <= 0.01),
                reason: None,
                detail: format!(
                    "{} cases; worst relative error {:.3e} at {}/{} (n = {}, t_f/T = {:.4})",
                    count,
                    w.approx_err,
                    w.matrix,
                    w.case,
                    fmt_num(w.n),
                    w.tf_t
                ),
            });
        } else {
            claims.push(not_evaluated(id, st, ck));
        }
        claims
    };
    // The four claims read every point on their own: read them side by side.
    let ((one, two), (three, four)) =
        rayon::join(|| rayon::join(one, two), || rayon::join(three, four));
    [one, two, three, four].concat()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kendall() {
        let up: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, i as f64)).collect();
        assert_eq!(kendall_tau(&up), 1.0);
        let down: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, -(i as f64))).collect();
        assert_eq!(kendall_tau(&down), -1.0);
        // One concordant pair of 45 (an adjacent swap): τ = −(44 − 1)/45.
        let mut ys: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, -(i as f64))).collect();
        ys.swap(0, 1);
        let ys: Vec<(f64, f64)> = (0..10).map(|i| (i as f64, ys[i].1)).collect();
        assert!((kendall_tau(&ys) - (-43.0 / 45.0)).abs() < 1e-15);
    }

    use crate::claims::testing::{find, results};

    /// Cases `(n, tf_T)` of `parachute.linear` with the outputs `out(i)`
    /// = (M, dt_T, approx_err); M_approx follows from n and tf_T (the claims
    /// recover tf_T from it).
    fn run(cases: &[(f64, f64)], out: impl Fn(usize) -> (f64, f64, f64)) -> Vec<Claim> {
        let mut csv = String::from("case,solver,n,tf_T\n");
        for (i, (n, r)) in cases.iter().enumerate() {
            csv.push_str(&format!("c{i},parachute.linear,{n},{r}\n"));
        }
        let r = results("synthetic", &csv, |i, name| {
            let (m, dt, err) = out(i);
            let (n, tf_t) = cases[i];
            match name {
                "M" => Some(m),
                "dt_T" => Some(dt),
                "approx_err" | "approx_err_raw" => Some(err),
                "M_approx" | "M_approx_raw" => Some(1.0 + n / (std::f64::consts::TAU * tf_t)),
                _ => None,
            }
        });
        evaluate(&[&r])
    }

    fn status(claims: &[Claim], id: &str) -> Status {
        find(claims, id).status
    }

    #[test]
    fn m_between_1_and_2_fails_outside() {
        let cases = [(2.0, 0.5), (2.0, 3.0)];
        let id = "parachute.M_between_1_and_2";
        assert_eq!(
            status(&run(&cases, |i| ([1.0, 2.0][i], 0.25, 0.0)), id),
            Status::Pass
        );
        assert_eq!(
            status(&run(&cases, |i| ([1.0, 2.0 + 1e-9][i], 0.25, 0.0)), id),
            Status::Fail
        );
        assert_eq!(
            status(&run(&cases, |i| ([1.0 - 1e-9, 2.0][i], 0.25, 0.0)), id),
            Status::Fail
        );
        assert_eq!(status(&evaluate(&[]), id), Status::NotEvaluated);
    }

    /// Ten cases of one n whose M falls with t_f/T except for `concordant`
    /// adjacent swaps: τ = (45 − 2c)/45 · (−1). c = 11 gives τ = −0.511
    /// (just inside −0.5), c = 12 gives −0.467 (just outside).
    fn trend(concordant: usize) -> Vec<Claim> {
        let cases: Vec<(f64, f64)> = (0..10).map(|i| (2.0, 0.5 + 0.25 * i as f64)).collect();
        let mut m: Vec<f64> = (0..10).map(|i| 1.9 - 0.05 * i as f64).collect();
        let mut done = 0;
        'outer: for pass in 0..10 {
            for j in 0..9 - pass {
                if done == concordant {
                    break 'outer;
                }
                if m[j] > m[j + 1] {
                    m.swap(j, j + 1);
                    done += 1;
                }
            }
        }
        assert_eq!(done, concordant);
        run(&cases, |i| (m[i], 0.25, 0.0))
    }

    #[test]
    fn m_decreasing_trend_fails_below_tau_half() {
        let id = "parachute.M_decreases_with_tf_T";
        assert_eq!(status(&trend(11), id), Status::Pass);
        assert_eq!(status(&trend(12), id), Status::Fail);
        // Fewer than 10 cases of one n: not evaluated.
        let nine: Vec<(f64, f64)> = (0..9).map(|i| (2.0, 0.5 + i as f64)).collect();
        assert_eq!(
            status(&run(&nine, |i| (1.9 - 0.01 * i as f64, 0.25, 0.0)), id),
            Status::NotEvaluated
        );
    }

    #[test]
    fn t_max_near_quarter_period_fails_beyond_t_over_20() {
        let id = "parachute.t_max_near_tf_plus_T_over_4";
        let cases = [(2.0, 2.5), (3.0, 4.0), (2.0, 1.5), (1.0, 3.0)];
        // Out of scope (t_f/T ≤ 2 or n = 1) cases may be far off.
        let c = run(&cases, |i| (1.1, [0.299, 0.201, 0.9, 0.9][i], 0.0));
        assert_eq!(status(&c, id), Status::Pass);
        let c = run(&cases, |i| (1.1, [0.3001, 0.25, 0.25, 0.25][i], 0.0));
        assert_eq!(status(&c, id), Status::Fail);
        let c = run(&cases, |i| (1.1, [0.25, 0.1999, 0.25, 0.25][i], 0.0));
        assert_eq!(status(&c, id), Status::Fail);
        // n = 1 beyond t_f/T = 2: the informational companion.
        assert_eq!(status(&c, "parachute.t_max_n1"), Status::Info);
        let c = run(&cases[..3], |_| (1.1, 0.25, 0.0));
        assert_eq!(status(&c, "parachute.t_max_n1"), Status::NotEvaluated);
        let c = run(&cases[2..3], |_| (1.1, 0.25, 0.0));
        assert_eq!(status(&c, id), Status::NotEvaluated);
    }

    #[test]
    fn m_approx_fails_beyond_one_percent() {
        let id = "parachute.M_approx_large_tf_T";
        // Out of the Note's domain (t_f/T = 1, or n = 1 exactly): not checked.
        let cases = [(2.0, 2.5), (4.0, 3.0), (2.0, 1.0), (1.0, 2.5)];
        let c = run(&cases, |i| (1.1, 0.25, [0.0099, -0.0099, 0.5, 0.5][i]));
        assert_eq!(status(&c, id), Status::Pass);
        let cases = [(2.0, 2.5), (4.0, 3.0), (2.0, 1.0)];
        let c = run(&cases, |i| (1.1, 0.25, [0.0, -0.0101, 0.0][i]));
        assert_eq!(status(&c, id), Status::Fail);
        let c = run(&cases, |i| (1.1, 0.25, [0.0101, 0.0, 0.0][i]));
        assert_eq!(status(&c, id), Status::Fail);
    }
}
