//! Published values that no code in this repository produced, checked end to
//! end through the binary (matrix CSV in, `results.csv` out).
//!
//! * `parachute.linear` and `parachute.two_body` against the textbook
//!   dynamic-load factor of an undamped one-degree-of-freedom system under a
//!   force that rises linearly to its final value in a rise time t_r (the
//!   Note's n = 1 inflation): A. K. Chopra, *Dynamics of Structures*, 4th ed.,
//!   Prentice Hall 2012, §4.4 "Step force with finite rise time", Eq. (4.4.4):
//!   R_d = 1 + |sin(π t_r/T_n)| / (π t_r/T_n) (the same curve as J. M. Biggs,
//!   *Introduction to Structural Dynamics*, McGraw-Hill 1964, Fig. 2.8).
//!   This is independent of the Note's Table 1, from which the code's closed
//!   forms were derived.
//! * `heating.glide`'s glide point against the published US Standard
//!   Atmosphere 1976 (NOAA-S/T 76-1562, Table I, geometric altitude):
//!   ρ(50 km) = 1.0269e-3 kg/m³ and ρ(70 km) = 8.2829e-5 kg/m³. At the speed
//!   where the equilibrium glide L = W (1 − V²/V_c²), V_c = √(g₀ R_E),
//!   R_E = 6356.766 km, needs exactly that density, the solver's
//!   `altitude_at_V_ref` must be the table's altitude.

use crate::common::*;
use std::collections::HashMap;
use std::path::Path;

/// Runs one matrix and returns its results rows as column → value maps.
fn run_matrix(csv: &str) -> Vec<HashMap<String, String>> {
    let t = tempfile::tempdir().unwrap();
    write(t.path(), "m.csv", csv);
    let o = casebook(t.path(), &["run", "m.csv", "-o", "out"]);
    assert_eq!(code(&o), 0, "run failed: {}", stderr(&o));
    read_results(&t.path().join("out/m/results.csv"))
}

fn read_results(path: &Path) -> Vec<HashMap<String, String>> {
    let mut rd = csv::Reader::from_path(path).unwrap();
    let headers = rd.headers().unwrap().clone();
    rd.records()
        .map(|r| {
            let r = r.unwrap();
            headers
                .iter()
                .zip(r.iter())
                // Headers carry their unit, `M [-]`; look columns up by name.
                .map(|(h, v)| (column_name(h).to_string(), v.to_string()))
                .collect()
        })
        .collect()
}

fn column_name(header: &str) -> &str {
    header.split(" [").next().unwrap_or(header)
}

fn number(row: &HashMap<String, String>, col: &str) -> f64 {
    let v = row
        .get(col)
        .unwrap_or_else(|| panic!("no column {col} in {row:?}"));
    v.parse()
        .unwrap_or_else(|_| panic!("{col} = {v:?} is not a number"))
}

/// Chopra (2012) Eq. (4.4.4): maximum dynamic-load factor of an undamped
/// SDOF system for a linear ramp of rise time `r` natural periods.
fn chopra_ramp_dlf(r: f64) -> f64 {
    let x = std::f64::consts::PI * r;
    1.0 + x.sin().abs() / x
}

/// Rise times (in natural periods) on both sides of the curve's zeros at
/// t_r/T = 1 and 2, including the short-rise end where R_d → 2.
const RISE_TIMES: [f64; 6] = [0.1, 0.25, 0.5, 0.75, 1.25, 1.5];

#[test]
fn linear_n1_is_the_textbook_ramp_load_factor() {
    let list: Vec<String> = RISE_TIMES.iter().map(|r| r.to_string()).collect();
    let rows = run_matrix(&format!(
        "case,solver,n,tf_T\nramp,parachute.linear,1,{}\n",
        list.join(";")
    ));
    assert_eq!(rows.len(), RISE_TIMES.len());
    for row in &rows {
        let r = number(row, "tf_T");
        let m = number(row, "M");
        let published = chopra_ramp_dlf(r);
        // The solver's closed form is exact for n = 1; 1e-9 allows for the
        // root finder's tolerance on the time of the maximum (the error in M
        // is second order in it).
        assert!(
            (m - published).abs() < 1e-9,
            "t_f/T = {r}: M = {m}, Chopra Eq. 4.4.4 gives {published}"
        );
    }
}

#[test]
fn linear_ramp_check_tells_n2_apart() {
    // Negative case: the comparison is not so loose that another inflation
    // law passes it. For n = 2 the force rises more slowly at first, and M
    // differs from the ramp's R_d by far more than the tolerance above.
    let rows = run_matrix("case,solver,n,tf_T\nquad,parachute.linear,2,0.25;0.5;1.5\n");
    for row in &rows {
        let r = number(row, "tf_T");
        let m = number(row, "M");
        assert!(
            (m - chopra_ramp_dlf(r)).abs() > 1e-3,
            "n = 2, t_f/T = {r}: M = {m} should not match the ramp value"
        );
    }
}

/// A Fig. 3-like system (m1 16 kg, CdS 10 m², t_f 0.2 s, q 2000 Pa) with a
/// payload 62,500 times the parachute's mass, in air so thin that the
/// aerodynamic damping is negligible: the two-body Eq. (1) becomes the
/// undamped SDOF system under q CdS(t), i.e. Chopra's ramp for n = 1.
fn two_body_rows(rho: &str) -> Vec<HashMap<String, String>> {
    let list: Vec<String> = RISE_TIMES.iter().map(|r| r.to_string()).collect();
    run_matrix(&format!(
        "case,solver,rho [kg/m^3],q [Pa],m1 [kg],m2 [kg],CdS [m^2],t_f [s],n [-],tf_T\n\
         ramp,parachute.two_body,{rho},2000,16,1e6,10,0.2,1,{}\n",
        list.join(";")
    ))
}

#[test]
fn two_body_in_thin_air_is_the_textbook_ramp_load_factor() {
    // ρ = 1e-10 kg/m³: V = √(2q/ρ) = 6,325 km/s and the damping ratio
    // ζ ≈ ρ V CdS/(2 m1 ω) ≤ 6.3e-5 (at the longest period, T = 2 s). The
    // peak comes at most about 2 periods after snatch, so damping lowers it
    // by at most 2π·2·ζ ≈ 8e-4 of the oscillation amplitude (≤ 1), i.e.
    // ≤ 2.5e-4 of E_max ≥ 1.2; m1/m2 = 1.6e-5 and the integrator's rtol 1e-9
    // add less. Tolerance 5e-4 relative. (At ρ = 1e-8 the same bound is
    // 2.5e-3 and the measured shift 1e-3: the damping, not noise, sets it.)
    let rows = two_body_rows("1e-10");
    assert_eq!(rows.len(), RISE_TIMES.len());
    for row in &rows {
        let r = number(row, "tf_over_T");
        let e_max = number(row, "E_max");
        let published = chopra_ramp_dlf(r);
        assert!(
            ((e_max - published) / published).abs() < 5e-4,
            "t_f/T = {r}: E_max = {e_max}, Chopra Eq. 4.4.4 gives {published}"
        );
    }
}

#[test]
fn two_body_ramp_check_sees_sea_level_damping() {
    // Negative case: at sea-level density the same system is heavily damped
    // (ζ of order 1), and the peak falls well below the undamped value, so
    // a solver that dropped the density from the damping would fail the test
    // above's neighbour here.
    let rows = two_body_rows("1.225");
    for row in &rows {
        let r = number(row, "tf_over_T");
        let e_max = number(row, "E_max");
        let published = chopra_ramp_dlf(r);
        assert!(
            (published - e_max) / published > 1e-2,
            "sea level, t_f/T = {r}: E_max = {e_max} should be damped below {published}"
        );
    }
}

/// 50 lbf/ft² in Pa, from the definitions of the pound and the foot.
const WING_LOADING: f64 = 50.0 * 0.453_592_37 * 9.806_65 / (0.3048 * 0.3048);
/// g₀ of the US 1976 atmosphere and its r₀.
const G0: f64 = 9.806_65;
const R_US1976: f64 = 6_356_766.0;

/// The speed at which an equilibrium glide with Newtonian lift at `alpha_deg`
/// needs density `rho`: ρ V² C_L/2 = (W/S)(1 − V²/V_c²), solved for V.
fn glide_speed(alpha_deg: f64, rho: f64, earth_radius: f64) -> f64 {
    let a = alpha_deg.to_radians();
    let cl = 2.0 * a.sin().powi(2) * a.cos();
    let big_a = 2.0 * WING_LOADING / cl;
    (big_a / (rho + big_a / (G0 * earth_radius))).sqrt()
}

/// A row of the published table and the angle of attack it is flown at.
struct GlidePoint {
    alpha_deg: f64,
    /// Published density [kg/m³].
    rho: f64,
    /// Its geometric altitude [m].
    altitude: f64,
    /// Allowed altitude error [m].
    tolerance: f64,
}

/// The tolerance is the
/// altitude equivalent of the table's 5-digit rounding, H_ρ δρ/ρ: 0.39 m at
/// 50 km (H_ρ ≈ 7.9 km, δρ/ρ ≤ 4.9e-5) and 0.04 m at 70 km (H_ρ ≈ 6.2 km,
/// δρ/ρ ≤ 6.0e-6), plus the solver's altitude inversion; rounded up to 0.5 m.
const GLIDE_POINTS: [GlidePoint; 2] = [
    GlidePoint {
        alpha_deg: 10.0,
        rho: 1.0269e-3,
        altitude: 50_000.0,
        tolerance: 0.5,
    },
    GlidePoint {
        alpha_deg: 30.0,
        rho: 8.2829e-5,
        altitude: 70_000.0,
        tolerance: 0.5,
    },
];

fn glide_altitudes(earth_radius: f64) -> Vec<(f64, f64, f64)> {
    let mut csv = String::from("case,solver,method,alpha [deg],V_ref [m/s]\n");
    for (i, p) in GLIDE_POINTS.iter().enumerate() {
        let v = glide_speed(p.alpha_deg, p.rho, earth_radius);
        let alpha = p.alpha_deg;
        csv.push_str(&format!("p{i},heating.glide,eckert,{alpha},{v}\n"));
    }
    let rows = run_matrix(&csv);
    assert_eq!(rows.len(), GLIDE_POINTS.len());
    rows.iter()
        .zip(GLIDE_POINTS.iter())
        .map(|(row, p)| (number(row, "altitude_at_V_ref"), p.altitude, p.tolerance))
        .collect()
}

#[test]
fn glide_altitude_matches_the_published_1976_density_table() {
    for (altitude, published, tol) in glide_altitudes(R_US1976) {
        assert!(
            (altitude - published).abs() < tol,
            "glide altitude {altitude} m, US 1976 table {published} m (± {tol} m)"
        );
    }
}

#[test]
fn glide_table_check_tells_the_earth_radii_apart() {
    // Negative case: with the mean radius 6371.0 km in V_c the speeds shift
    // by 0.1 % and the altitudes by several metres, well outside the
    // tolerance, so the check pins the radius the glide uses.
    for (altitude, published, tol) in glide_altitudes(6_371_000.0) {
        assert!(
            (altitude - published).abs() > 4.0 * tol,
            "glide altitude {altitude} m should miss the table {published} m with the wrong radius"
        );
    }
}
