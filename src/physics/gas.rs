//! Gas models for boundary-layer methods: thermodynamic and transport state
//! from (p, h) or (p, T).
//!
//! The interface is enthalpy-based, so that a real gas
//! ([`crate::physics::equilibrium_air`]) plugs in behind the same [`GasModel`] trait and the
//! heating methods need no second code path: a method asks for the state at a
//! reference *enthalpy* (Eckert's h*), or for the wall state at a wall
//! *temperature*, and reads T, h, ρ, μ, k, Pr, c_p and a from [`GasState`].
//!
//! **Enthalpy zero.** Every model uses h → 0 as T → 0 for the undissociated
//! gas (for the perfect gas h = c_p T exactly; for equilibrium air the energy
//! zero is the N₂ and O₂ ground states, which gives h ≈ c_p T at low
//! temperature). The methods' enthalpy-ratio forms (h_w/h_e, h_aw/h_e, the
//! real-gas substitutions for temperature ratios) rely on this convention, so
//! a model with a different zero must shift its enthalpies before it returns
//! them.

use std::fmt;

/// One thermodynamic and transport state (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasState {
    /// Pressure [Pa].
    pub p: f64,
    /// Temperature [K].
    pub t: f64,
    /// Specific enthalpy [J/kg] (zero at 0 K, see the module docs).
    pub h: f64,
    /// Density [kg/m³].
    pub rho: f64,
    /// Dynamic viscosity [kg/(m s)].
    pub mu: f64,
    /// Thermal conductivity [W/(m K)].
    pub k: f64,
    /// Prandtl number μ c_p / k [-].
    pub pr: f64,
    /// Specific heat at constant pressure [J/(kg K)] (for a reacting gas: the
    /// equilibrium (frozen + reaction) value, (∂h/∂T)_p).
    pub cp: f64,
    /// Speed of sound [m/s] (equilibrium sound speed for a reacting gas).
    pub a: f64,
}

/// Why a state could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GasError {
    #[error("gas model {model}: pressure must be finite and > 0 (got {p} Pa)")]
    Pressure { model: &'static str, p: f64 },
    #[error("gas model {model}: temperature must be finite and > 0 (got {t} K)")]
    Temperature { model: &'static str, t: f64 },
    #[error("gas model {model}: enthalpy must be finite and > 0 (got {h} J/kg)")]
    Enthalpy { model: &'static str, h: f64 },
    #[error("gas model {model}: invalid parameter: {what}")]
    Parameter { model: &'static str, what: String },
}

/// A gas model: everything the flat-plate methods need from the gas.
///
/// Implementations must be pure (no interior state), never panic, and return
/// a [`GasError`] for inputs outside their domain.
pub trait GasModel: Send + Sync + fmt::Debug {
    /// Short name, e.g. `perfect`.
    fn name(&self) -> &'static str;
    /// The state at pressure `p` [Pa] and specific enthalpy `h` [J/kg].
    fn state_ph(&self, p: f64, h: f64) -> Result<GasState, GasError>;
    /// The state at pressure `p` [Pa] and temperature `t` [K].
    fn state_pt(&self, p: f64, t: f64) -> Result<GasState, GasError>;
}

/// Sutherland's law for air, μ = β T^{3/2} / (T + S) with β = 1.458e-6
/// kg/(m s K^{1/2}) and S = 110.4 K: the constants of the U.S. Standard
/// Atmosphere 1976 (NOAA/NASA/USAF, NASA-TM-X-74335), Eq. (51); the same law and
/// S = 110.4 K are used by the NASA Turbulence Modeling Resource's flat-plate
/// Van Driest II verification (TMBWG/turbmodels). Adequate to about 2,000 K.
pub fn sutherland_viscosity(t: f64) -> f64 {
    SUTHERLAND_BETA * t * t.sqrt() / (t + SUTHERLAND_S)
}

/// β of [`sutherland_viscosity`] [kg/(m s K^{1/2})].
pub const SUTHERLAND_BETA: f64 = crate::physics::atmosphere::SUTHERLAND_BETA;
/// S of [`sutherland_viscosity`] [K].
pub const SUTHERLAND_S: f64 = crate::physics::atmosphere::SUTHERLAND_S;

/// Gas constant of air R = R*/M₀ with R* = 8314.32 J/(kmol K) and
/// M₀ = 28.9644 kg/kmol (U.S. Standard Atmosphere 1976), ≈ 287.053 J/(kg K):
/// the atmosphere's own value, defined once there.
pub const AIR_GAS_CONSTANT: f64 = crate::physics::atmosphere::R_AIR;

/// A calorically perfect gas (constant γ, R and Pr) with Sutherland viscosity:
/// h = c_p T, ρ = p/(R T), a = √(γ R T), k = μ c_p / Pr.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerfectGas {
    gamma: f64,
    r: f64,
    pr: f64,
    cp: f64,
}

impl PerfectGas {
    /// Air: γ = 1.4, R = [`AIR_GAS_CONSTANT`], Pr = 0.72.
    pub fn air() -> Self {
        PerfectGas::new(1.4, AIR_GAS_CONSTANT, 0.72).expect("valid constants")
    }

    /// A perfect gas with ratio of specific heats `gamma` (> 1), gas constant
    /// `r` [J/(kg K)] (> 0) and Prandtl number `pr` (> 0).
    pub fn new(gamma: f64, r: f64, pr: f64) -> Result<Self, GasError> {
        let bad = |what: String| GasError::Parameter {
            model: "perfect",
            what,
        };
        if !(gamma.is_finite() && gamma > 1.0) {
            return Err(bad(format!("gamma must be > 1 (got {gamma})")));
        }
        if !(r.is_finite() && r > 0.0) {
            return Err(bad(format!("R must be > 0 (got {r})")));
        }
        if !(pr.is_finite() && pr > 0.0) {
            return Err(bad(format!("Pr must be > 0 (got {pr})")));
        }
        Ok(PerfectGas {
            gamma,
            r,
            pr,
            cp: gamma * r / (gamma - 1.0),
        })
    }

    pub fn gamma(&self) -> f64 {
        self.gamma
    }
    pub fn r(&self) -> f64 {
        self.r
    }
    pub fn pr(&self) -> f64 {
        self.pr
    }
    pub fn cp(&self) -> f64 {
        self.cp
    }

    fn state(&self, p: f64, t: f64) -> GasState {
        let mu = sutherland_viscosity(t);
        GasState {
            p,
            t,
            h: self.cp * t,
            rho: p / (self.r * t),
            mu,
            k: mu * self.cp / self.pr,
            pr: self.pr,
            cp: self.cp,
            a: (self.gamma * self.r * t).sqrt(),
        }
    }

    fn check_p(p: f64) -> Result<(), GasError> {
        if p.is_finite() && p > 0.0 {
            Ok(())
        } else {
            Err(GasError::Pressure {
                model: "perfect",
                p,
            })
        }
    }
}

impl GasModel for PerfectGas {
    fn name(&self) -> &'static str {
        "perfect"
    }

    fn state_ph(&self, p: f64, h: f64) -> Result<GasState, GasError> {
        Self::check_p(p)?;
        if !(h.is_finite() && h > 0.0) {
            return Err(GasError::Enthalpy {
                model: "perfect",
                h,
            });
        }
        Ok(self.state(p, h / self.cp))
    }

    fn state_pt(&self, p: f64, t: f64) -> Result<GasState, GasError> {
        Self::check_p(p)?;
        if !(t.is_finite() && t > 0.0) {
            return Err(GasError::Temperature {
                model: "perfect",
                t,
            });
        }
        Ok(self.state(p, t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sutherland's law against the U.S. Standard Atmosphere 1976 table values
    /// of μ: 1.7894e-5 kg/(m s) at 288.15 K and 1.4216e-5 at 216.65 K (values
    /// as remembered from the 1976 tables, not re-checked against a scan in
    /// this session; published to 5 digits, so 5e-5 relative).
    #[test]
    fn sutherland_matches_standard_atmosphere_table() {
        let cases = [(288.15, 1.7894e-5), (216.65, 1.4216e-5)];
        for (t, mu) in cases {
            let got = sutherland_viscosity(t);
            assert!((got / mu - 1.0).abs() < 5e-5, "T = {t}: {got} vs {mu}");
        }
    }

    /// (p, h) and (p, T) give the same state, and the perfect-gas identities
    /// hold (independent formulas: a² = γ p/ρ, c_p − c_v = R).
    #[test]
    fn perfect_gas_round_trip_and_identities() {
        let g = PerfectGas::new(1.4, 287.0, 0.71).unwrap();
        let s = g.state_pt(5.0e4, 400.0).unwrap();
        let s2 = g.state_ph(5.0e4, s.h).unwrap();
        assert!((s2.t - 400.0).abs() < 1e-12 * 400.0);
        assert!((s.a * s.a - 1.4 * s.p / s.rho).abs() < 1e-10 * s.a * s.a);
        assert!((s.cp - s.cp / 1.4 - 287.0).abs() < 1e-10);
        assert!((s.mu * s.cp / s.k - 0.71).abs() < 1e-14);
        assert!((AIR_GAS_CONSTANT - 287.053).abs() < 1e-3);
    }

    #[test]
    fn bad_states_are_errors() {
        let g = PerfectGas::air();
        assert!(g.state_pt(-1.0, 300.0).is_err());
        assert!(g.state_pt(1e5, 0.0).is_err());
        assert!(g.state_pt(1e5, f64::NAN).is_err());
        assert!(g.state_ph(1e5, -5.0).is_err());
        assert!(PerfectGas::new(1.0, 287.0, 0.7).is_err());
        assert!(PerfectGas::new(1.4, 0.0, 0.7).is_err());
        assert!(PerfectGas::new(1.4, 287.0, f64::INFINITY).is_err());
    }
}
