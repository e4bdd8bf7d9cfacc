//! One turbulent flat-plate station: edge conditions, a wall condition, and the
//! radiation-equilibrium wall temperature.
//!
//! Definitions (reference collection §0): Re_x = ρ_e u_e x/μ_e with x from the
//! virtual origin; h_aw = h_e + r u_e²/2 with r = Pr^{1/3} by default (Pr at
//! the edge state); q_w = St ρ_e u_e (h_aw − h_w); the heat-transfer
//! coefficient is q_w/(T_aw − T_w).
//!
//! Radiation equilibrium: q_conv(T_w) = ε σ T_w⁴ with σ from
//! [`crate::physics::constants::STEFAN_BOLTZMANN`]. q_conv depends on T_w
//! through h_w, μ_w and the reference state, so every trial T_w re-evaluates
//! the method (the real coupled solve). g(T) = q_conv(T) − εσT⁴ is negative at
//! T = T_aw (q_conv = 0) and positive for a cold enough wall, so a bracket
//! [T_lo, T_aw] is found by halving T_lo from T_aw/2 and the root by
//! [`crate::physics::roots::brent`] to machine precision in T_w (the flux residual then stays below 1e-10 even
//! where T_w is within a fraction of a kelvin of T_aw).

use crate::physics::constants::STEFAN_BOLTZMANN;
use crate::physics::gas::{GasModel, GasState};
use crate::physics::roots::{Tolerance, brent};
use crate::solvers::heating::HeatingError;
use crate::solvers::heating::analogy::Analogy;
use crate::solvers::heating::incompressible::IncompressibleLaw;
use crate::solvers::heating::methods::{Conditions, Correlation, Method};

/// Where along the plate: a Reynolds number or a distance from the virtual
/// origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Station {
    ReynoldsNumber(f64),
    Distance(f64),
}

/// The wall condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wall {
    /// Wall temperature [K].
    Temperature(f64),
    /// T_w / T_aw.
    RatioToRecovery(f64),
    /// Radiation equilibrium with this emissivity, 0 < ε ≤ 1.
    RadiationEquilibrium { emissivity: f64 },
}

/// A method with its law and analogy at one station.
#[derive(Debug, Clone, Copy)]
pub struct Setup<'g> {
    pub method: Method,
    pub law: IncompressibleLaw,
    pub analogy: Analogy,
    pub cond: Conditions<'g>,
    /// Recovery temperature [K] (T at (p_e, h_aw)).
    pub t_aw: f64,
    /// Recovery factor used.
    pub recovery: f64,
    /// Distance from the virtual origin [m] (x = Re_x μ_e/(ρ_e u_e); infinite
    /// when u_e = 0).
    pub x: f64,
}

/// A solved station.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub corr: Correlation,
    pub wall: GasState,
    /// Convective heat flux into the wall [W/m²].
    pub q_w: f64,
    /// q_w / (T_aw − T_w) [W/(m² K)], `None` at an adiabatic wall.
    pub h_coef: Option<f64>,
}

/// Brent's stopping rule for T_w: 1e-13 relative. The residual's logarithmic
/// slope d ln(q_conv/εσT⁴)/d ln T_w is O(5), so the flux balance then holds to
/// ~1e-12 relative, well inside the 1e-10 the tests demand.
const ROOT_TOLERANCE: Tolerance = Tolerance {
    abs: 0.0,
    rel: 4.0 * f64::EPSILON,
    max_iterations: 200,
};

fn input(msg: String) -> HeatingError {
    HeatingError::Input(msg)
}

impl<'g> Setup<'g> {
    /// Edge state from (M_e, T_e, p_e) and the station; `recovery` `None`
    /// means Pr_e^{1/3}.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        gas: &'g dyn GasModel,
        method: Method,
        law: IncompressibleLaw,
        analogy: Analogy,
        mach: f64,
        t_e: f64,
        p_e: f64,
        station: Station,
        recovery: Option<f64>,
    ) -> Result<Self, HeatingError> {
        if !(mach.is_finite() && mach >= 0.0) {
            return Err(input(format!("`M_e` must be >= 0 (got {mach})")));
        }
        if !(t_e.is_finite() && t_e > 0.0) {
            return Err(input(format!("`T_e` must be > 0 K (got {t_e} K)")));
        }
        if !(p_e.is_finite() && p_e > 0.0) {
            return Err(input(format!("`p_e` must be > 0 Pa (got {p_e} Pa)")));
        }
        let edge = gas.state_pt(p_e, t_e)?;
        let u_e = mach * edge.a;
        let r = recovery.unwrap_or_else(|| edge.pr.cbrt());
        if !(r.is_finite() && r > 0.0 && r <= 1.5) {
            return Err(input(format!(
                "recovery factor must be in (0, 1.5] (got {r})"
            )));
        }
        let h_aw = edge.h + 0.5 * r * u_e * u_e;
        let t_aw = gas.state_ph(p_e, h_aw)?.t;
        let mass_flux = edge.rho * u_e;
        let (re_x, x) = match station {
            Station::ReynoldsNumber(re) => {
                if !(re.is_finite() && re > 0.0) {
                    return Err(input(format!("`Re_x` must be > 0 (got {re})")));
                }
                (
                    re,
                    if mass_flux > 0.0 {
                        re * edge.mu / mass_flux
                    } else {
                        f64::INFINITY
                    },
                )
            }
            Station::Distance(x) => {
                if !(x.is_finite() && x > 0.0) {
                    return Err(input(format!("`x` must be > 0 m (got {x} m)")));
                }
                if mass_flux <= 0.0 {
                    return Err(input(
                        "`x` needs a flow: with M_e = 0 the Reynolds number is zero; give `Re_x` or M_e > 0".into(),
                    ));
                }
                (mass_flux * x / edge.mu, x)
            }
        };
        Ok(Setup {
            method,
            law,
            analogy,
            cond: Conditions {
                gas,
                edge,
                u_e,
                h_aw,
                re_x,
            },
            t_aw,
            recovery: r,
            x,
        })
    }

    /// The same setup at another Reynolds number.
    pub fn at_reynolds(&self, re_x: f64) -> Self {
        let mut s = *self;
        s.cond.re_x = re_x;
        let mass_flux = s.cond.edge.rho * s.cond.u_e;
        s.x = if mass_flux > 0.0 {
            re_x * s.cond.edge.mu / mass_flux
        } else {
            f64::INFINITY
        };
        s
    }

    /// The station at wall temperature `t_w` [K].
    pub fn at_wall_temperature(&self, t_w: f64) -> Result<Point, HeatingError> {
        if !(t_w.is_finite() && t_w > 0.0) {
            return Err(input(format!("`T_w` must be > 0 K (got {t_w} K)")));
        }
        let c = &self.cond;
        let wall = c.gas.state_pt(c.edge.p, t_w)?;
        let corr = self.method.evaluate(c, &wall, self.law, self.analogy)?;
        let q_w = corr.st * c.edge.rho * c.u_e * (c.h_aw - wall.h);
        let dt = self.t_aw - t_w;
        let h_coef = (dt != 0.0).then(|| q_w / dt);
        Ok(Point {
            corr,
            wall,
            q_w,
            h_coef,
        })
    }

    /// Convective minus radiated flux at `t_w`, g(T) = q_conv − εσT⁴ [W/m²].
    pub fn radiation_residual(&self, t_w: f64, emissivity: f64) -> Result<f64, HeatingError> {
        let p = self.at_wall_temperature(t_w)?;
        Ok(p.q_w - emissivity * STEFAN_BOLTZMANN * t_w.powi(4))
    }

    /// The radiation-equilibrium station (see the module docs).
    pub fn radiation_equilibrium(&self, emissivity: f64) -> Result<Point, HeatingError> {
        if !(emissivity.is_finite() && emissivity > 0.0 && emissivity <= 1.0) {
            return Err(input(format!(
                "`emissivity` must be in (0, 1] (got {emissivity})"
            )));
        }
        if self.cond.u_e <= 0.0 {
            return Err(input(
                "radiation equilibrium needs a flow (M_e > 0): with M_e = 0 there is no convective heating".into(),
            ));
        }
        let hi = self.t_aw;
        let mut lo = 0.5 * hi;
        let mut found = false;
        for _ in 0..60 {
            if self.radiation_residual(lo, emissivity)? > 0.0 {
                found = true;
                break;
            }
            lo *= 0.5;
        }
        if !found {
            return Err(HeatingError::NoConvergence(format!(
                "radiation equilibrium: no wall temperature between {lo:e} K and T_aw = {hi} K where convective heating exceeds radiation"
            )));
        }
        let mut failure = None;
        let root = brent(
            |t| match self.radiation_residual(t, emissivity) {
                Ok(g) => g,
                Err(e) => {
                    failure.get_or_insert(e);
                    f64::NAN
                }
            },
            lo,
            hi,
            ROOT_TOLERANCE,
        );
        match (root, failure) {
            (_, Some(e)) => Err(e),
            (Ok(t), None) => self.at_wall_temperature(t),
            (Err(e), None) => Err(HeatingError::NoConvergence(format!(
                "radiation equilibrium: {e}"
            ))),
        }
    }

    /// The station for any wall condition.
    pub fn solve(&self, wall: Wall) -> Result<Point, HeatingError> {
        match wall {
            Wall::Temperature(t) => self.at_wall_temperature(t),
            Wall::RatioToRecovery(r) => {
                if !(r.is_finite() && r > 0.0) {
                    return Err(input(format!("`Tw_Taw` must be > 0 (got {r})")));
                }
                self.at_wall_temperature(r * self.t_aw)
            }
            Wall::RadiationEquilibrium { emissivity } => self.radiation_equilibrium(emissivity),
        }
    }
}
