//! Claims of "Effect of Suspension Line Elasticity on Parachute Loads" about
//! the two-body solution (Eq. 1, Eq. 4, Fig. 3), checked on
//! `parachute.two_body` results.
//!
//! Scope: *Fig. 3 groups* — cases of one matrix that are the same parachute
//! system (every input equal except `altitude`/`rho`) at the same dynamic
//! pressure q_s, at two or more densities. A group is what the Note's Fig. 3
//! shows: "identical parachute systems … at the same dynamic pressure but
//! different altitudes", "operating under nearly infinite mass conditions":
//! a group counts only if every case has m2 ≥ 50 m1 and keeps
//! V_end ≥ 0.9 V_s (the payload loses at most 10 % of its speed over the
//! computed history). A light payload is a finite-mass case the Note's
//! statements do not address.

use super::table::{self, Text};
use super::view::cases_of;
use super::{Claim, Status};
use crate::batch::MatrixResults;
use crate::format::number::fmt_num;

/// Amplitude ratio that counts as "died out": 5 % of the first cycle.
const DIED_OUT: f64 = 0.05;
/// "A few cycles".
const FEW_CYCLES: f64 = 3.0;
/// "Nearly infinite mass": V_end/V_s at least this, and m2/m1 at least
/// [`MASS_RATIO_MIN`].
const NEARLY_INFINITE_MASS: f64 = 0.9;
const MASS_RATIO_MIN: f64 = 50.0;
/// "Lower altitudes" for the dies-out claim: at or below 10,000 ft [m].
const LOW_ALTITUDE_M: f64 = 10_000.0 * 0.3048;
/// Groups named in a claim's detail (the rest are counted).
const DETAIL_GROUPS: usize = 3;
/// 80,000 ft in metres (the Note's threshold).
const ALT_80KFT_M: f64 = 80_000.0 * 0.3048;

struct Point<'a> {
    case: &'a str,
    rho: f64,
    altitude: Option<f64>,
    e_max: f64,
    decrement: Option<f64>,
    extrema: Option<f64>,
    /// Nearly infinite mass (see the module docs).
    heavy: bool,
}

struct Group<'a> {
    matrix: &'a str,
    points: Vec<Point<'a>>,
}

fn groups<'a>(results: &'a [&'a MatrixResults]) -> Vec<Group<'a>> {
    // Key: the matrix, every input except altitude/rho, and q_s (rounded to
    // 1e-9). Groups keep the order in which their first case appears.
    let mut gs: Vec<(&str, Vec<Point>)> = Vec::new();
    // Indexed by key: a sampled matrix has as many keys as cases.
    let mut index: std::collections::HashMap<(&str, String), usize> =
        std::collections::HashMap::new();
    for c in cases_of(results, "parachute.two_body") {
        let (Some(e_max), Some(rho), Some(vs)) =
            (c.output("E_max"), c.output("rho_s"), c.output("V_snatch"))
        else {
            continue;
        };
        let heavy = c
            .output("V_end")
            .is_some_and(|ve| ve >= NEARLY_INFINITE_MASS * vs)
            && matches!((c.number("m1"), c.number("m2")), (Some(a), Some(b)) if b >= MASS_RATIO_MIN * a);
        let q = 0.5 * rho * vs * vs;
        let mut key = format!("q={:.9e}", q);
        for (name, val) in c.inputs() {
            if !matches!(name, "altitude" | "rho" | "V_s" | "q") {
                key.push_str(&format!(";{name}={val:?}"));
            }
        }
        let point = Point {
            case: c.id,
            rho,
            altitude: c.number("altitude"),
            e_max,
            decrement: c.output("log_decrement"),
            extrema: c.output("extrema_after_tf"),
            heavy,
        };
        let g = *index.entry((c.matrix, key)).or_insert_with(|| {
            gs.push((c.matrix, Vec::new()));
            gs.len() - 1
        });
        gs[g].1.push(point);
    }
    let mut out = Vec::new();
    for (matrix, mut pts) in gs {
        pts.sort_by(|a, b| b.rho.total_cmp(&a.rho));
        pts.dedup_by(|a, b| a.rho == b.rho);
        if pts.len() >= 2 && pts.iter().all(|p| p.heavy) {
            out.push(Group {
                matrix,
                points: pts,
            });
        }
    }
    out
}

fn where_(g: &Group, p: &Point) -> String {
    let alt = p
        .altitude
        .map(|a| format!("{} ft", fmt_num((a / 0.3048).round())))
        .unwrap_or_else(|| format!("rho = {} kg/m^3", fmt_num(p.rho)));
    format!("{}/{} ({alt})", g.matrix, p.case)
}

/// Failing groups first, then the others, at most [`DETAIL_GROUPS`] named.
fn summarise(mut parts: Vec<(bool, String)>, groups: usize) -> String {
    parts.sort_by_key(|(ok, _)| *ok);
    let shown: Vec<String> = parts
        .iter()
        .take(DETAIL_GROUPS)
        .map(|(_, p)| p.clone())
        .collect();
    let failed = parts.iter().filter(|(ok, _)| !ok).count();
    let mut s = format!("{groups} group(s), {failed} failing: {}", shown.join("; "));
    if parts.len() > DETAIL_GROUPS {
        s.push_str(&format!("; … and {} more", parts.len() - DETAIL_GROUPS));
    }
    s
}

fn claim((id, statement, check): Text) -> Claim {
    Claim::not_evaluated(
        id,
        table::source(id),
        statement,
        check,
        "no Fig. 3 group (same parachute.two_body system and q_s at ≥ 2 densities, nearly infinite mass: m2 ≥ 50 m1, V_end ≥ 0.9 V_s)",
    )
}

pub fn evaluate(results: &[&MatrixResults]) -> Vec<Claim> {
    let gs = groups(results);
    let mut claims = Vec::new();

    // 1. "Note for both cases that the opening load is amplified".
    let mut c = claim(table::text("parachute.two_body.opening_load_amplified"));
    if !gs.is_empty() {
        let mut worst: Option<(f64, String)> = None;
        let mut n = 0;
        for g in &gs {
            for p in &g.points {
                n += 1;
                if worst.as_ref().is_none_or(|(w, _)| p.e_max < *w) {
                    worst = Some((p.e_max, where_(g, p)));
                }
            }
        }
        let (w, at) = worst.expect("groups are non-empty");
        c.status = Status::passed_if(w > 1.0);
        c.detail = format!(
            "{n} cases in {} group(s); smallest E_max = {:.4} at {at}",
            gs.len(),
            w
        );
    }
    claims.push(c);

    // 2. "the higher altitude case has less damping than the lower".
    let mut c = claim(table::text("parachute.two_body.less_damping_at_altitude"));
    if !gs.is_empty() {
        let mut ok = true;
        let mut parts = Vec::new();
        for g in &gs {
            let d: Vec<Option<f64>> = g.points.iter().map(|p| p.decrement).collect();
            let monotone = d.iter().all(Option::is_some)
                && d.windows(2).all(|w| w[1].unwrap() < w[0].unwrap());
            ok &= monotone;
            let (lo, hi) = (&g.points[0], g.points.last().expect("≥ 2 points"));
            let fmt = |x: Option<f64>| x.map_or("–".to_string(), |v| format!("{v:.3}"));
            parts.push((
                monotone,
                format!(
                    "{}: decrement {} at {} → {} at {}{}",
                    g.matrix,
                    fmt(lo.decrement),
                    where_(g, lo),
                    fmt(hi.decrement),
                    where_(g, hi),
                    if monotone { "" } else { " (not monotone)" }
                ),
            ));
        }
        c.status = Status::passed_if(ok);
        c.detail = summarise(parts, gs.len());
    }
    claims.push(c);

    // 3. Low altitude: high damping, the oscillation dies out within a few cycles.
    let mut c = claim(table::text("parachute.two_body.low_altitude_dies_out"));
    let low: Vec<(&Group, &Point)> = gs
        .iter()
        .flat_map(|g| g.points.iter().map(move |p| (g, p)))
        .filter(|(_, p)| p.altitude.is_some_and(|a| a <= LOW_ALTITUDE_M + 1e-6))
        .collect();
    if !low.is_empty() {
        let need = (1.0 / DIED_OUT).ln() / FEW_CYCLES;
        let parts: Vec<(bool, String)> = low
            .iter()
            .map(|(g, p)| {
                let pass = p.decrement.is_some_and(|d| d >= need);
                (
                    pass,
                    format!(
                        "{}: decrement {} (amplitude ×{} per cycle; {} extrema after full inflation)",
                        where_(g, p),
                        p.decrement.map_or("–".into(), |d| format!("{d:.3}")),
                        p.decrement
                            .map_or("–".into(), |d| format!("{:.3}", (-d).exp())),
                        p.extrema.map_or("–".into(), fmt_num)
                    ),
                )
            })
            .collect();
        let ok = parts.iter().all(|(p, _)| *p);
        c.status = Status::passed_if(ok);
        c.detail = summarise(parts, low.len()).replacen("group(s)", "case(s)", 1);
    } else if !gs.is_empty() {
        c.detail = "no case of a Fig. 3 group at or below 10,000 ft".into();
    }
    claims.push(c);

    // 4. "This altitude or density effect can be noteworthy above about 80,000 ft."
    let high: Vec<(&Group, &Point)> = gs
        .iter()
        .flat_map(|g| g.points.iter().map(move |p| (g, p)))
        .filter(|(_, p)| p.altitude.is_some_and(|a| a >= ALT_80KFT_M - 1e-6))
        .collect();
    let (hi_id, hi_st, hi_ck) = table::text("parachute.two_body.noteworthy_above_80kft");
    if high.is_empty() {
        let mut c = claim((hi_id, hi_st, hi_ck));
        if !gs.is_empty() {
            c.detail = "no case of a Fig. 3 group at or above 80,000 ft".into();
        }
        claims.push(c);
    } else {
        let lowest = high
            .iter()
            .filter_map(|(g, p)| Some((g, p, p.decrement?)))
            .max_by(|a, b| a.2.total_cmp(&b.2));
        let detail = match lowest {
            Some((g, p, d)) => format!(
                "{} cases at or above 80,000 ft; the most damped, {}, has decrement {:.3}: the oscillation takes {:.1} cycles to halve",
                high.len(),
                where_(g, p),
                d,
                std::f64::consts::LN_2 / d
            ),
            None => format!(
                "{} cases at or above 80,000 ft; none with a measured decrement",
                high.len()
            ),
        };
        claims.push(Claim {
            user: None,
            id: hi_id,
            source: table::source(hi_id),
            statement: hi_st,
            check: hi_ck,
            status: Status::Info,
            reason: None,
            detail,
        });
    }
    claims
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_names_failures_first_and_counts_the_rest() {
        let parts = (0..5).map(|i| (i != 3, format!("g{i}"))).collect();
        let s = summarise(parts, 5);
        assert!(s.starts_with("5 group(s), 1 failing: g3; g0; g1"), "{s}");
        assert!(s.ends_with("… and 2 more"), "{s}");
        // Exactly DETAIL_GROUPS parts: all named, nothing "more".
        let parts = (0..DETAIL_GROUPS)
            .map(|i| (true, format!("g{i}")))
            .collect();
        let s = summarise(parts, DETAIL_GROUPS);
        assert!(!s.contains("more"), "{s}");
    }

    use crate::claims::testing::{find, results};

    /// One Fig. 3 group: the same system at `alt_ft` (q_s = 2000 Pa), with
    /// E_max, log_decrement per case, and V_end = `v_end_ratio` V_s.
    fn run(alt_ft: &[f64], e_max: &[f64], decrement: &[f64], v_end_ratio: f64) -> Vec<Claim> {
        let mut csv = String::from(
            "case,solver,altitude [ft],q [Pa],m1 [kg],m2 [kg],k [N/m],CdS [m^2],t_f [s],n\n",
        );
        for (i, a) in alt_ft.iter().enumerate() {
            csv.push_str(&format!(
                "c{i},parachute.two_body,{a},2000,16,1e6,15791,10,0.2,2\n"
            ));
        }
        let rho: Vec<f64> = alt_ft
            .iter()
            .map(|a| crate::physics::atmosphere::density(a * 0.3048).unwrap())
            .collect();
        let r = results("fig3", &csv, |i, name| {
            let v_s = (2.0 * 2000.0 / rho[i]).sqrt();
            match name {
                "E_max" => Some(e_max[i]),
                "rho_s" => Some(rho[i]),
                "V_snatch" => Some(v_s),
                "log_decrement" => Some(decrement[i]),
                "extrema_after_tf" => Some(10.0),
                "V_end" => Some(v_end_ratio * v_s),
                _ => None,
            }
        });
        evaluate(&[&r])
    }

    const ALT: [f64; 3] = [0.0, 50_000.0, 100_000.0];

    #[test]
    fn opening_load_amplified_fails_at_one() {
        let id = "parachute.two_body.opening_load_amplified";
        let d = [2.0, 1.0, 0.5];
        assert_eq!(
            find(&run(&ALT, &[1.5, 1.2, 1.0 + 1e-9], &d, 0.99), id).status,
            Status::Pass
        );
        assert_eq!(
            find(&run(&ALT, &[1.5, 1.0, 1.2], &d, 0.99), id).status,
            Status::Fail
        );
        // Not nearly infinite mass (V_end < 0.9 V_s): no group.
        assert_eq!(
            find(&run(&ALT, &[1.5, 1.2, 1.1], &d, 0.89), id).status,
            Status::NotEvaluated
        );
    }

    #[test]
    fn less_damping_at_altitude_fails_unless_strictly_decreasing() {
        let id = "parachute.two_body.less_damping_at_altitude";
        let e = [1.5, 1.5, 1.5];
        assert_eq!(
            find(&run(&ALT, &e, &[2.0, 1.0, 0.999], 0.99), id).status,
            Status::Pass
        );
        // Equal decrements, or a rise with altitude, fail.
        assert_eq!(
            find(&run(&ALT, &e, &[2.0, 1.0, 1.0], 0.99), id).status,
            Status::Fail
        );
        assert_eq!(
            find(&run(&ALT, &e, &[1.0, 2.0, 0.5], 0.99), id).status,
            Status::Fail
        );
    }

    #[test]
    fn low_altitude_dies_out_needs_decrement_ln20_over_3() {
        let id = "parachute.two_body.low_altitude_dies_out";
        let need = 20f64.ln() / 3.0;
        let e = [1.5, 1.5, 1.5];
        let alts = [10_000.0, 50_000.0, 100_000.0];
        let c = run(&alts, &e, &[need + 1e-6, 0.5, 0.2], 0.99);
        assert_eq!(find(&c, id).status, Status::Pass);
        let c = run(&alts, &e, &[need - 1e-6, 0.5, 0.2], 0.99);
        assert_eq!(find(&c, id).status, Status::Fail);
        // Nothing at or below 10,000 ft: not evaluated, and the detail says
        // the groups were there but too high.
        let c = run(&[20_000.0, 50_000.0], &e, &[3.0, 0.5], 0.99);
        assert_eq!(find(&c, id).status, Status::NotEvaluated);
        assert_eq!(
            find(&c, id).detail,
            "no case of a Fig. 3 group at or below 10,000 ft"
        );
        // The same for the 80,000 ft claim when every case is lower.
        let hi = "parachute.two_body.noteworthy_above_80kft";
        assert_eq!(
            find(&c, hi).detail,
            "no case of a Fig. 3 group at or above 80,000 ft"
        );
        // No group at all: neither claim says anything about altitudes.
        let none = run(&[20_000.0, 50_000.0], &e, &[3.0, 0.5], 0.5);
        for id in [id, hi] {
            assert!(
                !find(&none, id).detail.contains("Fig. 3 group at or"),
                "{id}"
            );
        }
    }

    #[test]
    fn noteworthy_above_80kft_is_information() {
        let id = "parachute.two_body.noteworthy_above_80kft";
        let c = run(&[0.0, 80_000.0], &[1.5, 1.5], &[2.0, 0.7], 0.99);
        let claim = find(&c, id);
        assert_eq!(claim.status, Status::Info);
        assert!(claim.detail.contains("0.700"), "{}", claim.detail);
        let c = run(&[0.0, 79_000.0], &[1.5, 1.5], &[2.0, 0.7], 0.99);
        assert_eq!(find(&c, id).status, Status::NotEvaluated);
    }
}
