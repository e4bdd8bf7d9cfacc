use super::*;
use crate::solvers::heating::analogy::Analogy;
use crate::solvers::heating::flat_plate::model::{Setup, Station as FpStation};
use crate::solvers::heating::methods::Method;
use crate::units::conversion;

fn case<'g>(gas: &'g dyn GasModel, kind: GasKind, method: Method, alpha_deg: f64) -> GlideCase<'g> {
    let alpha = alpha_deg.to_radians();
    GlideCase {
        gas,
        kind,
        method,
        law: method.default_law(),
        analogy: Analogy::Colburn,
        alpha,
        wing_loading: DEFAULT_WING_LOADING,
        length: DEFAULT_LENGTH,
        emissivity: 0.85,
        re_onset: 1e6,
        re_turb: 2e6,
        corr3d: 0.13 * alpha_deg / 50.0,
        v_min: DEFAULT_V_MIN,
        v_max: DEFAULT_V_MAX,
        scan: SCAN_POINTS,
        x_station: None,
    }
}

/// The SI defaults are the Note's values in US units (checked through
/// `units`, the only place with conversion factors).
#[test]
fn defaults_are_the_notes_values() {
    let c = |u: &str, d| conversion(u, d).unwrap().to_si(1.0);
    assert!((DEFAULT_WING_LOADING / (50.0 * c("psf", &dims::PRESSURE)) - 1.0).abs() < 1e-15);
    assert!((DEFAULT_LENGTH / (200.0 * c("ft", &dims::LENGTH)) - 1.0).abs() < 1e-15);
    assert!((DEFAULT_V_MIN / (10_000.0 * c("ft/s", &dims::VELOCITY)) - 1.0).abs() < 1e-15);
    assert!((DEFAULT_V_MAX / (24_000.0 * c("ft/s", &dims::VELOCITY)) - 1.0).abs() < 1e-15);
}

/// The peak is a maximum: no speed of an independent dense scan (101
/// points over the whole range) and no point of the returned curve is
/// hotter than T_peak (beyond 1e-6 K, the search tolerance's effect on a
/// smooth maximum).
#[test]
fn peak_is_the_maximum_over_the_trajectory() {
    let eq = EquilibriumAir;
    // Includes two-hump cases at high α (the global peak switches humps).
    for (m, a) in [
        (Method::SpaldingChi, 20.0),
        (Method::Eckert, 45.0),
        (Method::VanDriestII, 46.0),
        (Method::SpaldingChi, 49.0),
        (Method::WhiteChristoph, 47.0),
    ] {
        let c = case(&eq, GasKind::Equilibrium, m, a);
        let p = c.peak().unwrap();
        let t = p.station.point.wall.t;
        for &(_, tw) in &p.curve {
            assert!(tw <= t + 1e-6);
        }
        for i in 0..=100 {
            let v = c.v_min + (c.v_max - c.v_min) * i as f64 / 100.0;
            if let Some(s) = c.station(v).unwrap() {
                assert!(
                    s.point.wall.t <= t + 1e-6,
                    "{m:?} {a}: V {v} gives {} > {t}",
                    s.point.wall.t
                );
            }
        }
    }
}

/// Peak over x: T_w decreases monotonically along the fully turbulent
/// centreline at the peak speed, so the maximum is at its start.
#[test]
fn wall_temperature_decreases_along_the_centreline() {
    let eq = EquilibriumAir;
    for m in Method::ALL {
        let c = case(&eq, GasKind::Equilibrium, m, 30.0);
        let p = c.peak().unwrap();
        let v = p.station.v;
        let mut prev = p.station.point.wall.t;
        for k in 1..=20 {
            let x = (p.station.x_ft + (c.length - p.station.x_ft) * k as f64 / 20.0).min(c.length);
            let t = c.wall_temperature_at(v, x).unwrap().unwrap();
            assert!(t < prev, "{m:?}: T_w not decreasing at x = {x}");
            prev = t;
        }
    }
}

/// The station at the peak agrees with the flat-plate model built the
/// other way (edge from (M_e, T_e, p_e), Reynolds number given) — the
/// `heating.flat_plate` path — to 1e-9 in T_w.
#[test]
fn station_matches_the_flat_plate_path() {
    let eq = EquilibriumAir;
    let c = case(&eq, GasKind::Equilibrium, Method::VanDriestII, 25.0);
    let s = c.peak().unwrap().station;
    let setup = Setup::new(
        &eq,
        c.method,
        c.law,
        c.analogy,
        s.u_e / s.edge.a,
        s.edge.t,
        s.edge.p,
        FpStation::ReynoldsNumber(1e6),
        None,
    )
    .unwrap();
    let q = setup
        .radiation_equilibrium(0.85 / (1.0 + c.corr3d))
        .unwrap();
    assert!((q.wall.t / s.point.wall.t - 1.0).abs() < 1e-9);
}

#[test]
fn errors_are_case_errors() {
    let eq = EquilibriumAir;
    let mut c = case(&eq, GasKind::Equilibrium, Method::Eckert, 30.0);
    c.length = 0.01;
    let e = c.peak().unwrap_err().to_string();
    assert!(e.contains("no part of the wing is fully turbulent"), "{e}");
    let pg = PerfectGas::air();
    let c = case(&pg, GasKind::Perfect, Method::Eckert, 50.0);
    let e = c.peak().unwrap_err().to_string();
    assert!(e.contains("detached") && e.contains("maximum"), "{e}");
}

/// The flat peak's band: it holds V_peak; its edges are where T_w crosses
/// T_peak − band_dT (just inside ≥ the threshold, 1 m/s outside below it,
/// unless the edge is the end of the searched range or of turbulent flow);
/// T_at_V_ref is the station at V_ref and never above the peak.
#[test]
fn flat_peak_band_edges_cross_the_threshold() {
    let eq = EquilibriumAir;
    let band = DEFAULT_BAND_DT;
    for (m, a) in [
        (Method::SpaldingChi, 20.0),
        (Method::VanDriestII, 28.0),
        (Method::Eckert, 45.0),
        (Method::WhiteChristoph, 50.0),
    ] {
        let c = case(&eq, GasKind::Equilibrium, m, a);
        let p = c.peak().unwrap();
        let f = c.flat_peak(&p, DEFAULT_V_REF, band).unwrap();
        let t_peak = p.station.point.wall.t;
        let thr = t_peak - band;
        assert!(
            f.band_lo <= p.station.v && p.station.v <= f.band_hi,
            "{m:?} {a}"
        );
        let tw = |v: f64| c.station(v).unwrap().map(|s| s.point.wall.t);
        for (edge, out) in [(f.band_lo, f.band_lo - 1.0), (f.band_hi, f.band_hi + 1.0)] {
            assert!(tw(edge).unwrap() >= thr, "{m:?} {a}: edge {edge}");
            if (c.v_min..=c.v_max).contains(&out) {
                assert!(tw(out).is_none_or(|t| t < thr), "{m:?} {a}: {out} inside");
            }
        }
        let r = f.at_ref.unwrap();
        assert_eq!(Some(r.point.wall.t), tw(DEFAULT_V_REF));
        assert!(r.point.wall.t <= t_peak + 1e-6);
    }
}

/// `peak_limited`: at α = 50° the wing first becomes fully turbulent at the
/// trailing edge near 18,900 ft/s, and the peak sits there; at 20° it is an
/// interior maximum. A fixed station at 10 m pins the 20° peak where that
/// station first becomes fully turbulent, and no speed at which it is not
/// has a station.
#[test]
fn peak_limited_at_the_start_of_turbulent_flow() {
    let eq = EquilibriumAir;
    let limited = |a: f64, x: Option<f64>| {
        let mut c = case(&eq, GasKind::Equilibrium, Method::VanDriestII, a);
        c.x_station = x;
        let p = c.peak().unwrap();
        (
            c.flat_peak(&p, DEFAULT_V_REF, DEFAULT_BAND_DT).unwrap(),
            p,
            c,
        )
    };
    assert!(limited(50.0, None).0.limited);
    assert!(!limited(20.0, None).0.limited);
    let (f, p, c) = limited(20.0, Some(10.0));
    assert!(f.limited);
    assert_eq!(p.station.x_ft, 10.0);
    let free = case(&eq, GasKind::Equilibrium, Method::VanDriestII, 20.0);
    for i in 0..=40 {
        let v = c.v_min + (c.v_max - c.v_min) * i as f64 / 40.0;
        let fixed = c.station(v).unwrap();
        let start = free.station(v).unwrap().map(|s| s.x_ft);
        assert_eq!(fixed.is_some(), start.is_some_and(|x| x <= 10.0), "V {v}");
    }
}

/// The angle of attack is accepted from 2° to 60° inclusive, and no
/// further (the spec's range, in radians).
#[test]
fn alpha_range_is_2_to_60_degrees() {
    let alpha = super::PARAMS
        .iter()
        .find(|p| p.name == "alpha")
        .expect("glide declares alpha");
    for (deg, ok) in [
        (1.99f64, false),
        (2.0, true),
        (45.0, true),
        (60.0, true),
        (60.01, false),
    ] {
        assert_eq!(alpha.range.contains(deg.to_radians()), ok, "{deg} deg");
    }
}

/// The Note's emissivity, 0.85, is the glide's default (in the shared heating
/// spec it is optional, with no default).
#[test]
fn emissivity_defaults_to_the_notes_0_85() {
    let eps = super::PARAMS
        .iter()
        .find(|p| p.name == "emissivity")
        .expect("glide declares emissivity");
    assert!(matches!(
        eps.presence,
        crate::solver::Presence::Default(crate::solver::Value::Number(v)) if v == 0.85
    ));
}
