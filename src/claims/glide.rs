//! Claims of the heating Note about its Fig. 2 (the `heating.glide` cases):
//! Spalding–Chi nearly lowest, a spread above 200 °F, peak turbulent heating
//! at about 17,500 ft/s (read from the band of speeds near the flat peak),
//! altitude of peak heating rising with α (at the argmax V_peak and at the
//! reference speed V_ref), and the 3-D correction below 13 % at 50° (an
//! input: information only).
//!
//! Values are read in SI from the outcomes (independent of display units).
//! A claim is evaluated over the α values at which every method in the
//! group ran successfully.

use super::table::{self, Text};
use super::view::cases_of;
use super::{Claim, Status};
use crate::batch::MatrixResults;

const SOLVER: &str = "heating.glide";
const FT: f64 = 0.3048;

struct Pt<'a> {
    matrix: &'a str,
    method: &'a str,
    gas: &'a str,
    alpha_deg: f64,
    t_peak: f64,
    v_peak: f64,
    z_peak: f64,
    corr3d: f64,
    band_lo: f64,
    band_hi: f64,
    /// Altitude at V_ref (`None`: no turbulent heating there).
    z_ref: Option<f64>,
    /// T_peak − T_at_V_ref [K].
    dt_ref: Option<f64>,
}

fn points<'a>(results: &'a [&'a MatrixResults]) -> Vec<Pt<'a>> {
    let mut out = Vec::new();
    for c in cases_of(results, SOLVER) {
        let Some(method) = c.choice("method") else {
            continue;
        };
        let gas = c.choice("gas").unwrap_or("equilibrium");
        let Some(alpha) = c.number("alpha") else {
            continue;
        };
        let (Some(t), Some(v), Some(z), Some(corr), Some(lo), Some(hi)) = (
            c.output("T_peak"),
            c.output("V_peak"),
            c.output("altitude_peak"),
            c.output("corr3d"),
            c.output("V_band_lo"),
            c.output("V_band_hi"),
        ) else {
            continue;
        };
        out.push(Pt {
            matrix: c.matrix,
            method,
            gas,
            alpha_deg: alpha.to_degrees(),
            t_peak: t,
            v_peak: v,
            z_peak: z,
            corr3d: corr,
            band_lo: lo,
            band_hi: hi,
            z_ref: c.output("altitude_at_V_ref"),
            dt_ref: c.output("dT_peak_ref"),
        });
    }
    out
}

fn not_evaluated(id: &'static str, statement: &'static str, check: &'static str) -> Claim {
    Claim::not_evaluated(
        id,
        table::source(id),
        statement,
        check,
        "no heating.glide cases with several methods at one angle of attack",
    )
}

/// Groups of points at one (matrix, α), with ≥ 3 methods.
fn by_alpha<'p, 'a>(pts: &'p [Pt<'a>]) -> Vec<Vec<&'p Pt<'a>>> {
    let mut groups: Vec<Vec<&Pt>> = Vec::new();
    for p in pts {
        match groups.iter_mut().find(|g| {
            g[0].matrix == p.matrix
                && g[0].gas == p.gas
                && (g[0].alpha_deg - p.alpha_deg).abs() < 1e-9
        }) {
            Some(g) => g.push(p),
            None => groups.push(vec![p]),
        }
    }
    groups.retain(|g| g.len() >= 3);
    groups.sort_by(|a, b| a[0].alpha_deg.total_cmp(&b[0].alpha_deg));
    groups
}

fn deg_f(dk: f64) -> f64 {
    dk * 1.8
}

/// Why the altitude at the argmax falls over a sub-range.
const TWO_HUMPS: &str = "T_w(V) is flat near its maximum with two humps that nearly tie at these angles; the argmax V_peak jumps between them, and the altitude with it. At a fixed speed (V_ref) the glide altitude rises with α, since C_L = 2 sin²α cos α does up to 54.7°.";

/// "The altitude of peak heating increases with α", on the altitude `z`.
fn altitude_claim(pts: &[Pt], (id, st, check): Text, z: impl Fn(&Pt) -> Option<f64>) -> Claim {
    type Key<'k> = (&'k str, &'k str, &'k str);
    let mut series: Vec<(Key, Vec<(f64, f64)>)> = Vec::new();
    for p in pts {
        let Some(zp) = z(p) else { continue };
        let key = (p.matrix, p.method, p.gas);
        match series.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push((p.alpha_deg, zp)),
            None => series.push((key, vec![(p.alpha_deg, zp)])),
        }
    }
    // A trend needs at least three distinct α (a dispersion at one α has
    // many cases but no α steps).
    series.retain(|(_, v)| {
        let mut a: Vec<f64> = v.iter().map(|p| p.0).collect();
        a.sort_by(f64::total_cmp);
        a.dedup();
        a.len() >= 3
    });
    if series.is_empty() {
        return not_evaluated(id, st, check);
    }
    let mut ok = true;
    let mut overall = true;
    let mut parts = Vec::new();
    for ((_, method, gas), v) in &mut series {
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        let steps = v.len() - 1;
        let downs: Vec<f64> = v
            .windows(2)
            .filter(|w| w[1].1 < w[0].1)
            .map(|w| w[1].0)
            .collect();
        let down = downs.len();
        let rises = v.last().unwrap().1 > v[0].1;
        overall &= rises;
        ok &= rises && (steps - down) as f64 >= 0.9 * steps as f64;
        let range = match (downs.first(), downs.last()) {
            (Some(a), Some(b)) => format!(" (falls at α between {a:.0}° and {b:.0}°)"),
            _ => String::new(),
        };
        parts.push(format!(
            "{method} ({gas}): {:.0} → {:.0} ft, {down}/{steps} steps down{range}",
            v[0].1 / FT,
            v.last().unwrap().1 / FT
        ));
    }
    let claim = Claim {
        user: None,
        id,
        source: table::source(id),
        statement: st,
        check,
        status: Status::passed_if(ok),
        reason: None,
        detail: parts.join("; "),
    };
    if !ok && overall {
        claim.differs(TWO_HUMPS)
    } else {
        claim
    }
}

pub fn evaluate(results: &[&MatrixResults]) -> Vec<Claim> {
    let pts = points(results);
    let groups = by_alpha(&pts);
    let mut claims = Vec::new();

    // 1. Spalding-Chi nearly lowest.
    {
        let (id, st, ck) = table::text("heating.spalding_chi_nearly_lowest");
        let with_sc: Vec<_> = groups
            .iter()
            .filter(|g| g.iter().any(|p| p.method == "spalding_chi"))
            .collect();
        if with_sc.is_empty() {
            claims.push(not_evaluated(id, st, ck));
        } else {
            let mut lowest = 0;
            let mut bad = Vec::new();
            for g in &with_sc {
                let sc = g
                    .iter()
                    .find(|p| p.method == "spalding_chi")
                    .unwrap()
                    .t_peak;
                let rank = g.iter().filter(|p| p.t_peak < sc).count();
                if rank == 0 {
                    lowest += 1;
                } else if rank > 1 {
                    bad.push(format!("{:.1}°", g[0].alpha_deg));
                }
            }
            claims.push(Claim {
                user: None,
                id,
                source: table::source(id),
                statement: st,
                check: ck,
                status: Status::passed_if(bad.is_empty()),
                reason: None,
                detail: format!(
                    "{} angles: lowest at {lowest}, second lowest at {}, lower than second at {} ({})",
                    with_sc.len(),
                    with_sc.len() - lowest - bad.len(),
                    bad.len(),
                    if bad.is_empty() { "none".into() } else { bad.join(", ") }
                ),
            });
        }
    }

    // 2. Spread > 200 °F somewhere.
    {
        let (id, st, ck) = table::text("heating.spread_exceeds_200F");
        if groups.is_empty() {
            claims.push(not_evaluated(id, st, ck));
        } else {
            let spreads: Vec<(f64, f64)> = groups
                .iter()
                .map(|g| {
                    let hi = g.iter().map(|p| p.t_peak).fold(f64::MIN, f64::max);
                    let lo = g.iter().map(|p| p.t_peak).fold(f64::MAX, f64::min);
                    (g[0].alpha_deg, deg_f(hi - lo))
                })
                .collect();
            let max = spreads.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
            let min = spreads.iter().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
            let above = spreads.iter().filter(|s| s.1 > 200.0).count();
            claims.push(Claim {
                user: None,
                id,
                source: table::source(id),
                statement: st,
                check: ck,
                status: Status::passed_if(max.1 > 200.0),
                reason: None,
                detail: format!(
                    "largest spread {:.0} °F at α = {:.1}°, smallest {:.0} °F at α = {:.1}°; > 200 °F at {above} of {} angles",
                    max.1, max.0, min.1, min.0, spreads.len()
                ),
            });
        }
    }

    // 3. V at peak about 17,500 ft/s, read from the flat peak's band.
    {
        let (id, st, ck) = table::text("heating.v_peak_near_17500fps");
        let perfect = pts.iter().filter(|p| p.gas != "equilibrium").count();
        let pts: Vec<&Pt> = pts.iter().filter(|p| p.gas == "equilibrium").collect();
        if pts.is_empty() {
            claims.push(not_evaluated(id, st, ck));
        } else {
            let (lo_v, hi_v) = (15_750.0 * FT, 19_250.0 * FT);
            let ft = |f: &dyn Fn(&Pt) -> f64, max: bool| {
                pts.iter().map(|p| f(p) / FT).fold(
                    if max { f64::MIN } else { f64::MAX },
                    if max { f64::max } else { f64::min },
                )
            };
            let misses: Vec<String> = pts
                .iter()
                .filter(|p| p.band_hi < lo_v || p.band_lo > hi_v)
                .map(|p| format!("{} at {:.1}°", p.method, p.alpha_deg))
                .collect();
            let holds_ref = pts
                .iter()
                .filter(|p| p.band_lo <= 17_500.0 * FT && 17_500.0 * FT <= p.band_hi)
                .count();
            let dt_max = pts.iter().filter_map(|p| p.dt_ref).fold(f64::NAN, f64::max);
            claims.push(Claim {
                user: None,
                id,
                source: table::source(id),
                statement: st,
                check: ck,
                status: Status::passed_if(misses.is_empty()),
                reason: None,
                detail: format!(
                    "{} cases ({perfect} perfect-gas cases not counted): band from {:.0}–{:.0} to {:.0}–{:.0} ft/s (lowest and highest V_band_lo, then V_band_hi); 17,500 ft/s inside the band in {holds_ref}; T_peak − T(17,500 ft/s) at most {:.1} °F; argmax V_peak {:.0} to {:.0} ft/s; {} miss ±10 %{}",
                    pts.len(),
                    ft(&|p| p.band_lo, false),
                    ft(&|p| p.band_lo, true),
                    ft(&|p| p.band_hi, false),
                    ft(&|p| p.band_hi, true),
                    deg_f(dt_max),
                    ft(&|p| p.v_peak, false),
                    ft(&|p| p.v_peak, true),
                    misses.len(),
                    if misses.is_empty() {
                        String::new()
                    } else {
                        format!(" ({})", misses.join(", "))
                    }
                ),
            });
        }
    }

    // 4. Altitude of peak heating increases with alpha: at the argmax and
    // at V_ref.
    claims.push(altitude_claim(
        &pts,
        table::text("heating.altitude_increases_with_alpha"),
        |p| Some(p.z_peak),
    ));
    claims.push(altitude_claim(
        &pts,
        table::text("heating.altitude_increases_with_alpha_at_V_ref"),
        |p| p.z_ref,
    ));

    // 5. 3-D correction < 13 % at 50 deg: an input of the model, so shown
    // for information (no check that cannot fail).
    {
        let (id, st, ck) = table::text("heating.corr3d_below_13pct_at_50");
        let at50: Vec<&Pt> = pts
            .iter()
            .filter(|p| (p.alpha_deg - 50.0).abs() < 1e-9)
            .collect();
        if at50.is_empty() {
            claims.push(not_evaluated(id, st, ck));
        } else {
            let max = at50.iter().map(|p| p.corr3d).fold(f64::MIN, f64::max);
            claims.push(Claim {
                user: None,
                id,
                source: table::source(id),
                statement: st,
                check: ck,
                status: Status::Info,
                reason: None,
                detail: format!(
                    "{} cases at 50°: correction applied {:.1} %",
                    at50.len(),
                    100.0 * max
                ),
            });
        }
    }
    claims
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::testing::{find, results};

    /// One synthetic heating.glide case: its outputs in SI.
    #[derive(Clone, Copy)]
    struct Case {
        method: &'static str,
        alpha: f64,
        t_peak_f: f64,
        band_fps: (f64, f64),
        z_peak_ft: f64,
        z_ref_ft: f64,
        gas: &'static str,
    }

    fn case(method: &'static str, alpha: f64, t_peak_f: f64) -> Case {
        Case {
            method,
            alpha,
            t_peak_f,
            band_fps: (17_000.0, 18_000.0),
            z_peak_ft: 150_000.0 + 1000.0 * alpha,
            z_ref_ft: 150_000.0 + 1000.0 * alpha,
            gas: "equilibrium",
        }
    }

    fn run(cases: &[Case]) -> Vec<Claim> {
        let mut csv = String::from("case,solver,method,alpha,gas\n");
        for (i, c) in cases.iter().enumerate() {
            csv.push_str(&format!(
                "c{i},heating.glide,{},{},{}\n",
                c.method, c.alpha, c.gas
            ));
        }
        let r = results("fig2", &csv, |i, name| {
            let c = cases[i];
            let k = (c.t_peak_f + 459.67) / 1.8;
            match name {
                "T_peak" => Some(k),
                "V_peak" => Some(0.5 * (c.band_fps.0 + c.band_fps.1) * FT),
                "altitude_peak" => Some(c.z_peak_ft * FT),
                "altitude_at_V_ref" => Some(c.z_ref_ft * FT),
                "corr3d" => Some(0.13 * c.alpha / 50.0),
                "V_band_lo" => Some(c.band_fps.0 * FT),
                "V_band_hi" => Some(c.band_fps.1 * FT),
                "dT_peak_ref" => Some(5.0),
                _ => None,
            }
        });
        evaluate(&[&r])
    }

    /// Three methods at each of `alphas`, with T_peak (°F) from `t`.
    fn grid(alphas: &[f64], t: impl Fn(&str, f64) -> f64) -> Vec<Case> {
        let mut v = Vec::new();
        for &a in alphas {
            for m in ["spalding_chi", "eckert", "van_driest_ii"] {
                v.push(case(m, a, t(m, a)));
            }
        }
        v
    }

    #[test]
    fn spalding_chi_fails_when_third_lowest() {
        let id = "heating.spalding_chi_nearly_lowest";
        let second = grid(&[10.0, 20.0], |m, _| match m {
            "spalding_chi" => 2000.0,
            "eckert" => 1999.99,
            _ => 2300.0,
        });
        assert_eq!(find(&run(&second), id).status, Status::Pass);
        let third = grid(&[10.0, 20.0], |m, a| match (m, a == 20.0) {
            ("spalding_chi", _) => 2000.0,
            ("eckert", _) => 1999.99,
            (_, true) => 1999.98,
            _ => 2300.0,
        });
        assert_eq!(find(&run(&third), id).status, Status::Fail);
        // An angle without spalding_chi is left out, not counted against it.
        let mut without = grid(
            &[10.0],
            |m, _| if m == "spalding_chi" { 1990.0 } else { 2000.0 },
        );
        for m in ["eckert", "van_driest_ii", "white_christoph"] {
            without.push(case(m, 20.0, 1500.0));
        }
        assert_eq!(find(&run(&without), id).status, Status::Pass);
        // Fewer than three methods at an angle: not evaluated.
        let two = [case("spalding_chi", 10.0, 1.0), case("eckert", 10.0, 2.0)];
        assert_eq!(find(&run(&two), id).status, Status::NotEvaluated);
    }

    #[test]
    fn spread_fails_at_200f() {
        let id = "heating.spread_exceeds_200F";
        let spread = |s: f64| {
            grid(&[10.0, 20.0], move |m, a| match (m, a == 20.0) {
                ("spalding_chi", _) => 2000.0,
                ("eckert", true) => 2000.0 + s,
                _ => 2100.0,
            })
        };
        let pass = run(&spread(200.01));
        assert_eq!(find(&pass, id).status, Status::Pass);
        // At 20° the spread is 200.01 °F, at 10° it is 100 °F: one of two.
        let detail = &find(&pass, id).detail;
        assert!(detail.contains("> 200 °F at 1 of 2 angles"), "{detail}");
        assert_eq!(find(&run(&spread(199.99)), id).status, Status::Fail);
    }

    #[test]
    fn v_peak_band_fails_when_it_misses_17500_by_10_percent() {
        let id = "heating.v_peak_near_17500fps";
        let with = |band| {
            let mut c = grid(&[10.0, 20.0], |_, _| 2000.0);
            c[4].band_fps = band;
            run(&c)
        };
        assert_eq!(find(&with((19_249.0, 21_000.0)), id).status, Status::Pass);
        // The detail counts the bands that hold 17,500 ft/s itself.
        let all = find(&with((17_000.0, 18_000.0)), id).detail.clone();
        assert!(all.contains("17,500 ft/s inside the band in 6"), "{all}");
        let five = find(&with((17_501.0, 18_000.0)), id).detail.clone();
        assert!(five.contains("17,500 ft/s inside the band in 5"), "{five}");
        assert_eq!(find(&with((14_000.0, 15_751.0)), id).status, Status::Pass);
        assert_eq!(find(&with((19_251.0, 21_000.0)), id).status, Status::Fail);
        assert_eq!(find(&with((14_000.0, 15_749.0)), id).status, Status::Fail);
    }

    #[test]
    fn v_peak_band_counts_only_equilibrium_air() {
        // A perfect-gas row is a model comparison: its band far from
        // 17,500 ft/s does not fail the Note's statement, while the same row
        // in equilibrium air does.
        let id = "heating.v_peak_near_17500fps";
        let with = |gas| {
            let mut c = grid(&[10.0, 20.0], |_, _| 2000.0);
            c[4].band_fps = (21_000.0, 22_000.0);
            c[4].gas = gas;
            run(&c)
        };
        assert_eq!(find(&with("perfect"), id).status, Status::Pass);
        assert_eq!(find(&with("equilibrium"), id).status, Status::Fail);
    }

    /// Altitudes over 11 angles (10 steps) that fall at `downs` steps, and
    /// end `overall` higher (or lower) than they start.
    fn altitudes(downs: usize, rises_overall: bool, at_ref: bool) -> Vec<Claim> {
        let alphas: Vec<f64> = (0..11).map(|i| 10.0 + 4.0 * i as f64).collect();
        let mut c = grid(&alphas, |_, _| 2000.0);
        for x in &mut c {
            let i = ((x.alpha - 10.0) / 4.0).round() as usize;
            let mut z = 150_000.0 + 1000.0 * i as f64;
            // Dips at steps 2, 4, …: the altitude at α_i falls below α_(i−1).
            if i.is_multiple_of(2) && i > 0 && i / 2 <= downs {
                z -= 1500.0;
            }
            if !rises_overall && i == 10 {
                z = 140_000.0;
            }
            if at_ref {
                x.z_ref_ft = z;
            } else {
                x.z_peak_ft = z;
            }
        }
        run(&c)
    }

    #[test]
    fn altitude_with_alpha_pass_differs_fail() {
        for (id, at_ref) in [
            ("heating.altitude_increases_with_alpha", false),
            ("heating.altitude_increases_with_alpha_at_V_ref", true),
        ] {
            // 1 of 10 steps down: ≥ 90 % rise; the detail counts steps
            // (angles − 1), per method.
            let c = altitudes(1, true, at_ref);
            assert_eq!(find(&c, id).status, Status::Pass, "{id}");
            assert!(
                find(&c, id).detail.contains("1/10 steps down"),
                "{id}: {}",
                find(&c, id).detail
            );
            let c = altitudes(2, true, at_ref);
            let claim = find(&c, id);
            assert_eq!(claim.status, Status::Differs, "{id}");
            assert!(claim.reason.is_some());
            let c = altitudes(0, false, at_ref);
            assert_eq!(find(&c, id).status, Status::Fail, "{id}");
        }
    }

    #[test]
    fn corr3d_is_information_only() {
        let id = "heating.corr3d_below_13pct_at_50";
        let c = run(&grid(&[50.0], |_, _| 2000.0));
        assert_eq!(find(&c, id).status, Status::Info);
        let c = run(&grid(&[40.0], |_, _| 2000.0));
        assert_eq!(find(&c, id).status, Status::NotEvaluated);
    }
}
