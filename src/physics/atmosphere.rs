//! The U.S. Standard Atmosphere, 1976, from 0 to 86 km geometric altitude.
//!
//! Source: *U.S. Standard Atmosphere, 1976*, NOAA / NASA / USAF, Washington DC,
//! October 1976 (NOAA-S/T 76-1562), Part 1: the defining constants and the
//! seven-layer piecewise-linear profile of molecular-scale temperature in
//! geopotential altitude (its Table 4), the hydrostatic pressure equations
//! (its Eqs. 33a/33b), the equation of state, the speed of sound (Eq. 50) and
//! Sutherland's viscosity law (Eq. 51). The layer table and the check values
//! used in the tests are those of `shared/reference/atmosphere.md`.
//!
//! * Geopotential altitude `H = r₀ z/(r₀ + z)` with `r₀ = 6356.766 km`.
//! * In layer `b` (base `H_b`, lapse rate `L_b`, base temperature `T_b`,
//!   base pressure `p_b`): `T = T_b + L_b (H − H_b)`;
//!   `p = p_b (T/T_b)^(−g₀ M₀/(R* L_b))` for `L_b ≠ 0` and
//!   `p = p_b exp(−g₀ M₀ (H − H_b)/(R* T_b))` for `L_b = 0`.
//! * `ρ = p M₀/(R* T)`, `a = √(γ R* T/M₀)` with `γ = 1.4`,
//!   `μ = β T^{3/2}/(T + S)` with `β = 1.458e-6 kg/(m s K^½)`, `S = 110.4 K`.
//!
//! The base pressures are not typed in: they are chained from the sea-level
//! pressure through the layer equations (as the standard itself derives them),
//! so the profile is continuous at every boundary to rounding; a test checks
//! the chained values against the standard's tabulated `p_b`.
//!
//! **Temperature between 80 and 86 km.** The temperature returned is the
//! molecular-scale temperature `T_M`, which the standard uses in the
//! hydrostatic equation, the equation of state and the speed of sound. Above
//! 80 km the standard's *kinetic* temperature is `T = T_M M/M₀` with `M/M₀`
//! falling slightly below 1 (to about 0.9996 at 86 km — a value recalled, not
//! taken from the reference file); that correction (< 0.05 %, affecting only
//! the reported `T` and `μ`) is not applied here. `p` and `ρ` are unaffected.
//!
//! **Outside 0–86 km** [`at`] returns [`AtmosphereError::OutOfRange`]: above
//! 86 km the 1976 standard changes to a diffusive-equilibrium model with
//! varying composition, which is not implemented; below 0 km the bundled
//! reference gives no data. No extrapolation is ever done silently.

use crate::physics::constants::STANDARD_GRAVITY;
use crate::physics::roots::{self, Tolerance};

/// Universal gas constant as adopted by the 1976 standard, R* [J/(kmol K)]
/// (not the CODATA value: the standard's tables are computed with this one).
pub const R_STAR: f64 = 8314.32;
/// Sea-level mean molecular weight of air, M₀ [kg/kmol] (US 1976).
pub const M0: f64 = 28.9644;
/// Specific gas constant of air, R*/M₀ [J/(kg K)] (≈ 287.053).
pub const R_AIR: f64 = R_STAR / M0;
/// Effective Earth radius for geopotential altitude, r₀ [m] (US 1976).
pub const EARTH_RADIUS: f64 = 6_356_766.0;
/// Ratio of specific heats used for the speed of sound (US 1976).
pub const GAMMA: f64 = 1.4;
/// Sutherland's constant β [kg/(m s K^½)] (US 1976).
pub const SUTHERLAND_BETA: f64 = 1.458e-6;
/// Sutherland's constant S [K] (US 1976).
pub const SUTHERLAND_S: f64 = 110.4;
/// Sea-level pressure [Pa].
pub const P0: f64 = 101_325.0;
/// Sea-level temperature [K].
pub const T0: f64 = 288.15;
/// Lowest geometric altitude accepted [m].
pub const Z_MIN: f64 = 0.0;
/// Highest geometric altitude accepted [m] (top of the 7-layer model).
pub const Z_MAX: f64 = 86_000.0;

/// Layer bases (geopotential, m) and lapse rates (K/m), US 1976 Table 4.
const LAYERS: [(f64, f64); 7] = [
    (0.0, -6.5e-3),
    (11_000.0, 0.0),
    (20_000.0, 1.0e-3),
    (32_000.0, 2.8e-3),
    (47_000.0, 0.0),
    (51_000.0, -2.8e-3),
    (71_000.0, -2.0e-3),
];

/// Why the atmosphere cannot be evaluated.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum AtmosphereError {
    #[error(
        "geometric altitude {0} m is outside the US Standard Atmosphere 1976 range implemented here (0 to 86 km)"
    )]
    OutOfRange(f64),
    #[error("altitude must be a finite number (got {0})")]
    NotFinite(f64),
    #[error(
        "density {0} kg/m^3 is outside the range of the 0-86 km standard atmosphere ({1:e} to {2} kg/m^3)"
    )]
    DensityOutOfRange(f64, f64, f64),
}

/// The standard atmosphere at one altitude (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Geometric altitude z [m].
    pub z: f64,
    /// Geopotential altitude H [m'].
    pub h: f64,
    /// Temperature [K] (molecular-scale; see the module docs above 80 km).
    pub t: f64,
    /// Pressure [Pa].
    pub p: f64,
    /// Density [kg/m³].
    pub rho: f64,
    /// Speed of sound [m/s].
    pub a: f64,
    /// Dynamic viscosity [Pa s].
    pub mu: f64,
}

/// Geopotential altitude H [m] of geometric altitude z [m]: `H = r₀ z/(r₀ + z)`.
pub fn geopotential(z: f64) -> f64 {
    EARTH_RADIUS * z / (EARTH_RADIUS + z)
}

/// `g₀ M₀/R*` [K/m], the hydrostatic constant.
const GMR: f64 = STANDARD_GRAVITY * M0 / R_STAR;

/// Temperature and pressure within layer `b` at geopotential `h`, given the
/// base temperature and pressure.
fn in_layer(b: usize, t_b: f64, p_b: f64, h: f64) -> (f64, f64) {
    let (h_b, lapse) = LAYERS[b];
    let dh = h - h_b;
    if lapse == 0.0 {
        (t_b, p_b * (-GMR * dh / t_b).exp())
    } else {
        let t = t_b + lapse * dh;
        (t, p_b * (t / t_b).powf(-GMR / lapse))
    }
}

/// Base temperature and pressure of every layer, chained from sea level.
fn bases() -> [(f64, f64); 7] {
    let mut out = [(T0, P0); 7];
    for b in 1..7 {
        let (t, p) = out[b - 1];
        out[b] = in_layer(b - 1, t, p, LAYERS[b].0);
    }
    out
}

/// Layer bases are computed once (seven small steps; cheap, but the hot path
/// of a sweep should not repeat them).
fn layer_bases() -> &'static [(f64, f64); 7] {
    static BASES: std::sync::OnceLock<[(f64, f64); 7]> = std::sync::OnceLock::new();
    BASES.get_or_init(bases)
}

/// The standard atmosphere at geometric altitude `z` [m], 0 ≤ z ≤ 86 km.
pub fn at(z: f64) -> Result<State, AtmosphereError> {
    if !z.is_finite() {
        return Err(AtmosphereError::NotFinite(z));
    }
    if !(Z_MIN..=Z_MAX).contains(&z) {
        return Err(AtmosphereError::OutOfRange(z));
    }
    let h = geopotential(z);
    let b = LAYERS.iter().rposition(|(h_b, _)| h >= *h_b).unwrap_or(0);
    let (t_b, p_b) = layer_bases()[b];
    let (t, p) = in_layer(b, t_b, p_b, h);
    Ok(State {
        z,
        h,
        t,
        p,
        rho: p / (R_AIR * t),
        a: (GAMMA * R_AIR * t).sqrt(),
        mu: SUTHERLAND_BETA * t * t.sqrt() / (t + SUTHERLAND_S),
    })
}

/// Density [kg/m³] at geometric altitude `z` [m] (shorthand for [`at`]).
pub fn density(z: f64) -> Result<f64, AtmosphereError> {
    at(z).map(|s| s.rho)
}

/// The geometric altitude [m] at which the standard density equals `rho`
/// [kg/m³]: the inverse of [`density`] over 0–86 km (density decreases
/// strictly with altitude, so the root is unique). Found with Brent's method
/// on `ln ρ(z) − ln ρ`, to about 1e-9 m.
pub fn altitude_for_density(rho: f64) -> Result<f64, AtmosphereError> {
    let lo = density(Z_MAX)?;
    let hi = density(Z_MIN)?;
    if !(rho.is_finite() && rho >= lo && rho <= hi) {
        return Err(AtmosphereError::DensityOutOfRange(rho, lo, hi));
    }
    let target = rho.ln();
    let f = |z: f64| density(z).map_or(f64::NAN, |r| r.ln() - target);
    roots::brent(
        f,
        Z_MIN,
        Z_MAX,
        Tolerance {
            abs: 1e-9,
            rel: 4.0 * f64::EPSILON,
            max_iterations: 200,
        },
    )
    .map_err(|_| AtmosphereError::DensityOutOfRange(rho, lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    /// The standard's published check values (shared/reference/atmosphere.md),
    /// given to 5 significant figures: 1e-4 relative is the bound and
    /// leaves room for the rounding of the printed figures (≤ 6e-5 here).
    #[test]
    fn published_check_values() {
        let s = at(50_000.0).unwrap();
        assert!(rel(s.t, 270.65) < 1e-4, "{s:?}");
        assert!(rel(s.p, 79.779) < 1e-4, "{s:?}");
        assert!(rel(s.rho, 1.0269e-3) < 1e-4, "{s:?}");
        let s = at(70_000.0).unwrap();
        assert!(rel(s.t, 219.585) < 1e-4, "{s:?}");
        assert!(rel(s.p, 5.2209) < 1e-4, "{s:?}");
        assert!(rel(s.rho, 8.2829e-5) < 1e-4, "{s:?}");
        // Sea level: ρ₀ = 1.2250 kg/m³, a₀ = 340.29 m/s, μ₀ = 1.7894e-5 Pa s —
        // the standard's sea-level values as commonly quoted (recalled, not in
        // the reference file; ρ₀ also follows from p₀/(R T₀) by hand).
        let s = at(0.0).unwrap();
        assert!(rel(s.rho, 1.2250) < 1e-4, "{s:?}");
        assert!(rel(s.a, 340.29) < 1e-4, "{s:?}");
        assert!(rel(s.mu, 1.7894e-5) < 1e-4, "{s:?}");
        // Top: T_M = 186.946 K, p = 0.37338 Pa at z = 86 km.
        let s = at(86_000.0).unwrap();
        assert!(rel(s.t, 186.946) < 1e-5, "{s:?}");
        assert!(rel(s.p, 0.37338) < 1e-4, "{s:?}");
        assert!(rel(s.h, 84_852.0) < 1e-5, "{s:?}");
    }

    /// The chained base pressures reproduce the standard's tabulated p_b
    /// (7 significant figures) — an independent check of the layer equations.
    #[test]
    fn chained_bases_match_tabulated() {
        let table = [
            (288.15, 101_325.0),
            (216.65, 22_632.06),
            (216.65, 5_474.889),
            (228.65, 868.0187),
            (270.65, 110.9063),
            (270.65, 66.93887),
            (214.65, 3.956420),
        ];
        for (b, ((t, p), (tt, tp))) in layer_bases().iter().zip(table).enumerate() {
            assert!(rel(*t, tt) < 1e-12, "layer {b}: T {t} vs {tt}");
            assert!(rel(*p, tp) < 2e-6, "layer {b}: p {p} vs {tp}");
        }
    }

    /// Continuity at every layer boundary: approach each geopotential base
    /// from both sides (the geometric altitude of H_b ± 1 mm); T, p and ρ
    /// must agree to what a 2 mm step changes them (≤ 1e-6 relative).
    #[test]
    fn continuous_at_boundaries() {
        for (h_b, _) in LAYERS.iter().skip(1) {
            let z_b = EARTH_RADIUS * h_b / (EARTH_RADIUS - h_b);
            let lo = at(z_b - 1e-3).unwrap();
            let hi = at(z_b + 1e-3).unwrap();
            assert!(rel(lo.t, hi.t) < 1e-6, "T at {h_b}");
            assert!(rel(lo.p, hi.p) < 1e-6, "p at {h_b}: {} {}", lo.p, hi.p);
            assert!(rel(lo.rho, hi.rho) < 1e-6, "rho at {h_b}");
            assert!(rel(lo.mu, hi.mu) < 1e-6 && rel(lo.a, hi.a) < 1e-6);
        }
    }

    #[test]
    fn density_strictly_decreasing_and_inverse() {
        let mut prev = f64::INFINITY;
        for i in 0..=8600 {
            let z = i as f64 * 10.0;
            let r = density(z).unwrap();
            assert!(r < prev, "density not decreasing at {z} m");
            prev = r;
        }
        for z in [
            0.0, 1.0, 10_999.0, 24_384.0, 30_480.0, 50_000.0, 85_999.0, 86_000.0,
        ] {
            let r = density(z).unwrap();
            let back = altitude_for_density(r).unwrap();
            assert!((back - z).abs() < 1e-6, "{z} -> {r} -> {back}");
        }
        assert!(altitude_for_density(2.0).is_err());
        assert!(altitude_for_density(1e-9).is_err());
        assert!(altitude_for_density(f64::NAN).is_err());
    }

    #[test]
    fn outside_the_model_is_an_error() {
        assert_eq!(
            at(86_000.1).unwrap_err(),
            AtmosphereError::OutOfRange(86_000.1)
        );
        assert!(matches!(at(-1.0), Err(AtmosphereError::OutOfRange(_))));
        assert!(matches!(at(f64::NAN), Err(AtmosphereError::NotFinite(_))));
        assert!(matches!(
            at(f64::INFINITY),
            Err(AtmosphereError::NotFinite(_))
        ));
    }
}
