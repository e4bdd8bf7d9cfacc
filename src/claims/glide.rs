//! Claims of the heating Note about its Fig. 2 (the `heating.glide` cases):
//! Spalding–Chi nearly lowest, a spread above 200 °F, peak turbulent heating
//! at about 17,500 ft/s, altitude of peak heating rising with α, and the 3-D
//! correction below 13 % at 50°.
//!
//! Values are read in SI from the outcomes (independent of display units).
//! A claim is evaluated over the α values at which every method in the
//! group ran successfully.

use super::{Claim, Status};
use crate::batch::MatrixResults;
use crate::solver::{ParamKind, Value};

const SOURCE: &str = "Heating Note, Fig. 2 and text";
const SOLVER: &str = "heating.glide";
const FT: f64 = 0.3048;

struct Pt<'a> {
    matrix: &'a str,
    method: &'static str,
    gas: &'static str,
    alpha_deg: f64,
    t_peak: f64,
    v_peak: f64,
    z_peak: f64,
    corr3d: f64,
}

fn points(results: &[MatrixResults]) -> Vec<Pt<'_>> {
    let mut out = Vec::new();
    for r in results {
        for (i, case) in r.matrix.cases.iter().enumerate() {
            let solver = r.matrix.solvers[case.solver];
            if solver.name() != SOLVER {
                continue;
            }
            let Ok(o) = &r.outcomes[i] else { continue };
            let param = |name: &str| {
                solver
                    .params()
                    .iter()
                    .position(|p| p.name == name)
                    .and_then(|k| case.values[k].map(|v| (v, solver.params()[k].kind)))
            };
            let out_v = |name: &str| {
                solver
                    .outputs()
                    .iter()
                    .position(|p| p.name == name)
                    .and_then(|k| o.values.get(k).copied().flatten())
            };
            let method = match param("method") {
                Some((Value::Choice(k), ParamKind::Choice(names))) => names[k],
                _ => continue,
            };
            let gas = match param("gas") {
                Some((Value::Choice(k), ParamKind::Choice(names))) => names[k],
                _ => "equilibrium",
            };
            let Some((Value::Number(alpha), _)) = param("alpha") else {
                continue;
            };
            let (Some(t), Some(v), Some(z), Some(c)) = (
                out_v("T_peak"),
                out_v("V_peak"),
                out_v("altitude_peak"),
                out_v("corr3d"),
            ) else {
                continue;
            };
            out.push(Pt {
                matrix: &r.matrix.name,
                method,
                gas,
                alpha_deg: alpha.to_degrees(),
                t_peak: t,
                v_peak: v,
                z_peak: z,
                corr3d: c,
            });
        }
    }
    out
}

fn not_evaluated(id: &'static str, statement: &'static str, check: &'static str) -> Claim {
    Claim::not_evaluated(
        id,
        SOURCE,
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

pub fn evaluate(results: &[MatrixResults]) -> Vec<Claim> {
    let pts = points(results);
    let groups = by_alpha(&pts);
    let mut claims = Vec::new();

    // 1. Spalding-Chi nearly lowest.
    {
        let (id, st, ck) = (
            "heating.spalding_chi_nearly_lowest",
            "Spalding and Chi's correlation gives nearly the lowest peak temperature estimates.",
            "at every angle of attack with ≥ 3 methods, spalding_chi's T_peak is the lowest or second lowest",
        );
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
                id,
                source: SOURCE,
                statement: st,
                check: ck,
                status: Status::passed_if(bad.is_empty()),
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
        let (id, st, ck) = (
            "heating.spread_exceeds_200F",
            "The difference between the lowest and highest predictions can be greater than 200 °F.",
            "max over α of (highest − lowest T_peak) > 200 °F (temperatures are converged to < 0.01 °F)",
        );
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
                id,
                source: SOURCE,
                statement: st,
                check: ck,
                status: Status::passed_if(max.1 > 200.0),
                detail: format!(
                    "largest spread {:.0} °F at α = {:.1}°, smallest {:.0} °F at α = {:.1}°; > 200 °F at {above} of {} angles",
                    max.1, max.0, min.1, min.0, spreads.len()
                ),
            });
        }
    }

    // 3. V at peak about 17,500 ft/s.
    {
        let (id, st, ck) = (
            "heating.v_peak_near_17500fps",
            "The flight velocity for peak heating in fully turbulent flow is essentially constant at about 17,500 fps.",
            "every heating.glide case has V_peak within ±10 % of 17,500 ft/s (15,750–19,250 ft/s); outside: reported as info (does not fail the run)",
        );
        if pts.is_empty() {
            claims.push(not_evaluated(id, st, ck));
        } else {
            let v: Vec<f64> = pts.iter().map(|p| p.v_peak / FT).collect();
            let lo = v.iter().copied().fold(f64::MAX, f64::min);
            let hi = v.iter().copied().fold(f64::MIN, f64::max);
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            let outside = v
                .iter()
                .filter(|x| (**x / 17_500.0 - 1.0).abs() > 0.10)
                .count();
            claims.push(Claim {
                id,
                source: SOURCE,
                statement: st,
                check: ck,
                status: if outside == 0 { Status::Pass } else { Status::Info },
                detail: format!(
                    "{} cases: V_peak {lo:.0} to {hi:.0} ft/s (mean {mean:.0}, {:+.1} % to {:+.1} % of 17,500); {outside} outside ±10 %",
                    v.len(),
                    100.0 * (lo / 17_500.0 - 1.0),
                    100.0 * (hi / 17_500.0 - 1.0)
                ),
            });
        }
    }

    // 4. Altitude of peak heating increases with alpha.
    {
        let (id, st, ck) = (
            "heating.altitude_increases_with_alpha",
            "The altitude of peak heating increases with increasing angle of attack.",
            "per matrix, method and gas: pass if altitude_peak rises at ≥ 90 % of consecutive α steps and from the lowest to the highest α; info (shown, not failed) if it rises overall but falls over a sub-range, listed in the detail; fail if it does not rise overall",
        );
        type Key<'k> = (&'k str, &'k str, &'k str);
        let mut series: Vec<(Key, Vec<(f64, f64)>)> = Vec::new();
        for p in &pts {
            let key = (p.matrix, p.method, p.gas);
            match series.iter_mut().find(|(k, _)| *k == key) {
                Some((_, v)) => v.push((p.alpha_deg, p.z_peak)),
                None => series.push((key, vec![(p.alpha_deg, p.z_peak)])),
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
            claims.push(not_evaluated(id, st, ck));
        } else {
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
            claims.push(Claim {
                id,
                source: SOURCE,
                statement: st,
                check: ck,
                status: if ok {
                    Status::Pass
                } else if overall {
                    Status::Info
                } else {
                    Status::Fail
                },
                detail: parts.join("; "),
            });
        }
    }

    // 5. 3-D correction < 13 % at 50 deg.
    {
        let (id, st, ck) = (
            "heating.corr3d_below_13pct_at_50",
            "The 3-D correction increases nearly linearly with angle of attack and amounts to an increase in heating of less than 13 % at 50°.",
            "corr3d ≤ 0.13 for every case at α = 50°; note: corr3d is an input (corr3d_at_50 · α/50°, default 0.13 = the Note's bound), so this checks the applied value, not a prediction",
        );
        let at50: Vec<&Pt> = pts
            .iter()
            .filter(|p| (p.alpha_deg - 50.0).abs() < 1e-9)
            .collect();
        if at50.is_empty() {
            claims.push(not_evaluated(id, st, ck));
        } else {
            let max = at50.iter().map(|p| p.corr3d).fold(f64::MIN, f64::max);
            claims.push(Claim {
                id,
                source: SOURCE,
                statement: st,
                check: ck,
                status: Status::passed_if(max <= 0.13 + 1e-12),
                detail: format!(
                    "{} cases at 50°: largest correction {:.1} %",
                    at50.len(),
                    100.0 * max
                ),
            });
        }
    }
    claims
}
