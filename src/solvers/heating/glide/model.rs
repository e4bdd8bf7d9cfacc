//! The heating Note's Fig. 2 case: peak radiation-equilibrium temperature on
//! the centreline of a flat delta wing on an equilibrium glide, at peak
//! fully turbulent heating, by one flat-plate method.
//!
//! For one flight speed V (reference collection §9):
//! 1. glide point ρ∞(V) and altitude ([`crate::physics::glide`]);
//! 2. edge state behind the plane oblique shock at deflection α
//!    ([`crate::physics::shock`]; equilibrium air numerically, the perfect
//!    gas in closed form);
//! 3. Reynolds number per metre ρ_e u_e/μ_e; transition onset (virtual
//!    origin) at x_tr = Re_onset μ_e/(ρ_e u_e), fully turbulent from
//!    x_ft = Re_turb μ_e/(ρ_e u_e); the turbulent Reynolds number is measured
//!    from the virtual origin, Re_x,turb = ρ_e u_e (x − x_tr)/μ_e;
//! 4. radiation equilibrium (1 + c₃D) q_conv(T_w) = ε σ T_w⁴ with the 2-D
//!    method's q_conv (solved as q_conv = (ε/(1 + c₃D)) σ T_w⁴ by
//!    [`crate::solvers::heating::flat_plate::model::Setup::radiation_equilibrium`]); the
//!    recovery factor is Pr_e^{1/3} (edge Prandtl number).
//!
//! **Peak over x.** The edge state is uniform along the centreline (plane
//! shock), so x enters only through Re_x,turb; every method's c_f,inc
//! decreases with Re, so T_w decreases monotonically along the fully
//! turbulent part and its maximum is at x_ft (Re_x = Re_turb; Re_x,turb =
//! Re_turb − Re_onset). A test checks this monotonicity by sampling x. If
//! x_ft lies beyond the trailing edge there is no fully turbulent flow at
//! that V.
//!
//! **Peak over the trajectory.** T_w,max(V) is maximised over
//! [V_min, V_max] by Brent's minimiser ([`crate::physics::minimize`]) on the
//! bracket around each local maximum of a uniform scan (up to three; the
//! curve has two humps at high α, and the global peak switches between
//! them), keeping the best; the scan locates the brackets and gives the
//! chart's curve, the maximum itself is converged to 1e-4 m/s in V. Speeds where the wing has no fully turbulent flow or the glide leaves
//! the 0–86 km atmosphere count as "no turbulent heating" there.
//!
//! **Flat peak.** T_w,max(V) is flat near its maximum: at high α two humps
//! nearly tie and the argmax `V_peak` jumps between them, while T_w at a
//! fixed reference speed stays close to the peak. [`GlideCase::flat_peak`]
//! reports T_w at `V_ref` (the Note's "essentially constant at about
//! 17,500 fps") and the band of speeds whose T_w lies within `band_dT` of
//! the peak: the lowest and highest evaluated speeds inside it (scan and
//! refinement points, and the peak), each widened by bisection to 0.01 m/s
//! towards the next evaluated speed outside it. A dip below the band between
//! two humps is inside [V_band_lo, V_band_hi]; the band is its hull. With a
//! fixed station `x_station`, speeds at which the flow there is not yet fully
//! turbulent have no turbulent heating, and the peak may be pinned where the
//! station first becomes fully turbulent (`peak_limited`).
//!
//! **3-D correction.** c₃D = corr3d_at_50 · α/50° (linear in α through zero;
//! the Note says only that the correction "increases nearly linearly with
//! angle of attack and amounts to an increase in heating of less than 13 % at
//! 50°"; the default 0.13 is the Note's bound, i.e. the largest correction
//! consistent with it).

use crate::physics::equilibrium_air::EquilibriumAir;
use crate::physics::gas::{GasModel, GasState};
use crate::physics::glide::{self, GlideError};
use crate::physics::minimize::{self, Options};
use crate::physics::shock::{self, ShockError};
use crate::solvers::heating::HeatingError;
use crate::solvers::heating::analogy::Analogy;
use crate::solvers::heating::flat_plate::model::{Point, Setup};
use crate::solvers::heating::incompressible::IncompressibleLaw;
use crate::solvers::heating::methods::{Conditions, Method};

/// The gas used for the shock and the boundary layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GasKind {
    /// Equilibrium air for the shock (the boundary layer uses `gas`).
    Equilibrium,
    /// γ = 1.4 perfect gas (shock in closed form).
    Perfect,
}

/// One glide case.
#[derive(Debug, Clone, Copy)]
pub struct GlideCase<'g> {
    pub gas: &'g dyn GasModel,
    pub kind: GasKind,
    pub method: Method,
    pub law: IncompressibleLaw,
    pub analogy: Analogy,
    /// Angle of attack = shock deflection [rad].
    pub alpha: f64,
    /// W/S [Pa].
    pub wing_loading: f64,
    /// Centreline length [m].
    pub length: f64,
    pub emissivity: f64,
    pub re_onset: f64,
    pub re_turb: f64,
    /// 3-D correction at this α (c₃D).
    pub corr3d: f64,
    pub v_min: f64,
    pub v_max: f64,
    /// Scan points locating the bracket (≥ 3).
    pub scan: usize,
    /// A fixed station [m from the apex]; `None`: the start of fully
    /// turbulent flow at each speed.
    pub x_station: Option<f64>,
}

/// The flatness of the peak over speed (module docs, "Flat peak").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatPeak {
    /// The station at the reference speed (`None`: no turbulent heating
    /// there, or outside the atmosphere model).
    pub at_ref: Option<Station>,
    /// Lowest and highest speed with T_w ≥ T_peak − band_dT [m/s].
    pub band_lo: f64,
    pub band_hi: f64,
    /// The peak sits where the station first becomes fully turbulent (a
    /// speed just beyond it has no turbulent heating at the station).
    pub limited: bool,
}

/// Why a glide case failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GlideCaseError {
    #[error("at V = {v:.1} m/s: {source}")]
    Shock { v: f64, source: ShockError },
    #[error("at V = {v:.1} m/s: {source}")]
    Heating { v: f64, source: HeatingError },
    #[error("at V = {v:.1} m/s: {source}")]
    Glide { v: f64, source: GlideError },
    #[error(
        "no part of the wing is fully turbulent anywhere on the trajectory searched (V = {v_min:.0} to {v_max:.0} m/s): Re_x = {re_turb:e} is not reached within the {length} m centreline"
    )]
    NeverTurbulent {
        v_min: f64,
        v_max: f64,
        re_turb: f64,
        length: f64,
    },
    #[error("{0}")]
    Input(String),
    #[error("peak search: {0}")]
    Search(String),
}

/// The fully turbulent station at one speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    pub v: f64,
    pub glide: glide::GlidePoint,
    pub beta: f64,
    pub edge: GasState,
    pub u_e: f64,
    /// The station, from the leading edge [m]: the start of fully turbulent
    /// flow, or the fixed `x_station` (then downstream of that start).
    pub x_ft: f64,
    /// Virtual origin (transition onset) [m].
    pub x_tr: f64,
    pub t_aw: f64,
    pub point: Point,
    /// Convective heating including the 3-D correction [W/m²].
    pub q: f64,
}

/// The peak of a case.
#[derive(Debug, Clone, PartialEq)]
pub struct Peak {
    pub station: Station,
    /// (V, T_w) of every speed evaluated with turbulent flow, sorted by V.
    pub curve: Vec<(f64, f64)>,
    pub evaluations: usize,
}

impl GlideCase<'_> {
    /// Edge state behind the plane shock at speed `v`.
    fn edge(&self, v: f64, up: &GasState) -> Result<(f64, GasState, f64), GlideCaseError> {
        let sh = |source| GlideCaseError::Shock { v, source };
        match self.kind {
            GasKind::Equilibrium => {
                let s = shock::oblique(&EquilibriumAir, up, v, self.alpha).map_err(sh)?;
                Ok((s.beta, s.state, s.u2))
            }
            GasKind::Perfect => {
                let m = v / up.a;
                let s = shock::perfect_oblique(m, self.alpha, 1.4).map_err(sh)?;
                let p2 = up.p * s.ratios.p;
                let t2 = up.t * s.ratios.t;
                let e = self
                    .gas
                    .state_pt(p2, t2)
                    .map_err(|e| sh(ShockError::Gas(e)))?;
                Ok((s.beta, e, s.m2 * e.a))
            }
        }
    }

    /// The station at the start of fully turbulent flow at speed `v`, or
    /// `None` when there is none on the wing (or the glide leaves the
    /// atmosphere model).
    pub fn station(&self, v: f64) -> Result<Option<Station>, GlideCaseError> {
        let g = match glide::glide_point(v, self.alpha, self.wing_loading) {
            Ok(g) => g,
            Err(GlideError::Atmosphere(_)) => return Ok(None),
            Err(source) => return Err(GlideCaseError::Glide { v, source }),
        };
        let heat = |source| GlideCaseError::Heating { v, source };
        let up = self
            .gas
            .state_pt(g.atm.p, g.atm.t)
            .map_err(|e| heat(e.into()))?;
        let (beta, edge, u_e) = self.edge(v, &up)?;
        let per_m = edge.rho * u_e / edge.mu;
        let x_tr = self.re_onset / per_m;
        let x_ft = self.re_turb / per_m;
        let x = self.x_station.unwrap_or(x_ft);
        if x_ft > x || x > self.length {
            return Ok(None);
        }
        self.solve_at(v, g, beta, edge, u_e, x_tr, x).map(Some)
    }

    #[allow(clippy::too_many_arguments)]
    fn solve_at(
        &self,
        v: f64,
        g: glide::GlidePoint,
        beta: f64,
        edge: GasState,
        u_e: f64,
        x_tr: f64,
        x: f64,
    ) -> Result<Station, GlideCaseError> {
        let heat = |source| GlideCaseError::Heating { v, source };
        let per_m = edge.rho * u_e / edge.mu;
        let r = edge.pr.cbrt();
        let h_aw = edge.h + 0.5 * r * u_e * u_e;
        let t_aw = self
            .gas
            .state_ph(edge.p, h_aw)
            .map_err(|e| heat(e.into()))?
            .t;
        let setup = Setup {
            method: self.method,
            law: self.law,
            analogy: self.analogy,
            cond: Conditions {
                gas: self.gas,
                edge,
                u_e,
                h_aw,
                re_x: per_m * (x - x_tr),
            },
            t_aw,
            recovery: r,
            x: x - x_tr,
        };
        let point = setup
            .radiation_equilibrium(self.emissivity / (1.0 + self.corr3d))
            .map_err(heat)?;
        Ok(Station {
            v,
            glide: g,
            beta,
            edge,
            u_e,
            x_ft: x,
            x_tr,
            t_aw,
            q: (1.0 + self.corr3d) * point.q_w,
            point,
        })
    }

    /// Wall temperature at distance `x` from the leading edge at speed `v`
    /// (for the monotonicity check along the plate); `None` where x is not
    /// in the fully turbulent part.
    pub fn wall_temperature_at(&self, v: f64, x: f64) -> Result<Option<f64>, GlideCaseError> {
        let Some(s) = self.station(v)? else {
            return Ok(None);
        };
        if x < s.x_ft || x > self.length {
            return Ok(None);
        }
        let st = self.solve_at(v, s.glide, s.beta, s.edge, s.u_e, s.x_tr, x)?;
        Ok(Some(st.point.wall.t))
    }

    /// The flat peak's measures (module docs): the station at `v_ref`, the
    /// band of speeds within `band_dt` [K, a temperature difference] of the
    /// peak, and whether the peak is pinned at the start of turbulent flow.
    pub fn flat_peak(
        &self,
        peak: &Peak,
        v_ref: f64,
        band_dt: f64,
    ) -> Result<FlatPeak, GlideCaseError> {
        let at_ref = self.station(v_ref)?;
        let t_peak = peak.station.point.wall.t;
        let threshold = t_peak - band_dt;
        let inside = |v: f64| -> Result<bool, GlideCaseError> {
            Ok(self
                .station(v)?
                .is_some_and(|s| s.point.wall.t >= threshold))
        };
        // The evaluated curve (scan and refinements, sorted by V) with the
        // peak itself: its first and last points inside the band, each
        // widened by bisection towards the neighbouring evaluated speed
        // outside it (or the end of the searched range).
        let dv = (self.v_max - self.v_min) / (self.scan.max(3) - 1) as f64;
        let v_peak = peak.station.v;
        let in_band: Vec<f64> = peak
            .curve
            .iter()
            .filter(|p| p.1 >= threshold)
            .map(|p| p.0)
            .chain([v_peak])
            .collect();
        let lo_in = in_band.iter().copied().fold(f64::INFINITY, f64::min);
        let hi_in = in_band.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let below = peak
            .curve
            .iter()
            .map(|p| p.0)
            .filter(|&v| v < lo_in)
            .fold(f64::NEG_INFINITY, f64::max)
            .max(lo_in - dv)
            .max(self.v_min);
        let above = peak
            .curve
            .iter()
            .map(|p| p.0)
            .filter(|&v| v > hi_in)
            .fold(f64::INFINITY, f64::min)
            .min(hi_in + dv)
            .min(self.v_max);
        let band_lo = Self::band_edge(lo_in, below, &inside)?;
        let band_hi = Self::band_edge(hi_in, above, &inside)?;
        // Pinned: a speed 1 m/s (≈ 3 ft/s, far above the 1e-4 m/s search
        // tolerance) to either side, within the searched range, has no
        // turbulent heating at the station.
        let step = 1.0;
        let mut limited = false;
        for v in [v_peak - step, v_peak + step] {
            if (self.v_min..=self.v_max).contains(&v) && self.station(v)?.is_none() {
                limited = true;
            }
        }
        Ok(FlatPeak {
            at_ref,
            band_lo,
            band_hi,
            limited,
        })
    }

    /// The band's edge between `inner` (inside it) and `outer`: `outer` if
    /// that is inside too (the end of the searched range), else bisection to
    /// 0.01 m/s (at most 60 halvings).
    fn band_edge(
        inner: f64,
        outer: f64,
        inside: &dyn Fn(f64) -> Result<bool, GlideCaseError>,
    ) -> Result<f64, GlideCaseError> {
        if outer == inner || inside(outer)? {
            return Ok(outer);
        }
        let (mut a, mut b) = (inner, outer);
        for _ in 0..60 {
            if (a - b).abs() <= 0.01 {
                break;
            }
            let m = 0.5 * (a + b);
            if inside(m)? {
                a = m;
            } else {
                b = m;
            }
        }
        Ok(a)
    }

    /// The peak over x and over the trajectory (see the module docs).
    pub fn peak(&self) -> Result<Peak, GlideCaseError> {
        if !(self.v_min > 0.0 && self.v_max > self.v_min) {
            return Err(GlideCaseError::Input(format!(
                "the velocity range must satisfy 0 < V_min < V_max (got {} to {} m/s)",
                self.v_min, self.v_max
            )));
        }
        let n = self.scan.max(3);
        let mut curve = Vec::with_capacity(n + 60);
        let dv = (self.v_max - self.v_min) / (n - 1) as f64;
        let mut scan: Vec<Option<Station>> = Vec::with_capacity(n);
        for i in 0..n {
            let v = self.v_min + dv * i as f64;
            let s = self.station(v)?;
            if let Some(s) = &s {
                curve.push((v, s.point.wall.t));
            }
            scan.push(s);
        }
        let mut evaluations = n;
        let tw = |k: usize| {
            scan[k]
                .as_ref()
                .map_or(f64::NEG_INFINITY, |s| s.point.wall.t)
        };
        // Every local maximum of the scan (the curve can have two humps at
        // high α, where the peak switches between them), best first; each is
        // refined by Brent's minimiser on its bracket and the best kept.
        let mut humps: Vec<usize> = (0..n)
            .filter(|&i| {
                scan[i].is_some()
                    && (i == 0 || tw(i) >= tw(i - 1))
                    && (i + 1 == n || tw(i) >= tw(i + 1))
            })
            .collect();
        if humps.is_empty() {
            return Err(GlideCaseError::NeverTurbulent {
                v_min: self.v_min,
                v_max: self.v_max,
                re_turb: self.re_turb,
                length: self.length,
            });
        }
        humps.sort_by(|&a, &b| tw(b).total_cmp(&tw(a)));
        humps.truncate(3);
        let mut best: Option<Station> = None;
        for &i in &humps {
            let lo = self.v_min + dv * i.saturating_sub(1) as f64;
            let hi = (self.v_min + dv * (i + 1) as f64).min(self.v_max);
            let failure = std::cell::RefCell::new(None);
            let mut refined: Option<Station> = None;
            let m = minimize::minimize(
                |v| match self.station(v) {
                    Ok(Some(s)) => {
                        curve.push((v, s.point.wall.t));
                        let t = s.point.wall.t;
                        if refined.as_ref().is_none_or(|r| t > r.point.wall.t) {
                            refined = Some(s);
                        }
                        -t
                    }
                    Ok(None) => f64::NAN,
                    Err(e) => {
                        failure.borrow_mut().get_or_insert(e);
                        f64::NAN
                    }
                },
                lo,
                hi,
                Options {
                    abs: 1e-4,
                    rel: 1e-9,
                    max_iterations: 100,
                    stop_below: None,
                },
            );
            if let Some(e) = failure.into_inner() {
                return Err(e);
            }
            let m = m.map_err(|e| GlideCaseError::Search(e.to_string()))?;
            evaluations += m.evaluations;
            for cand in [refined, scan[i]].into_iter().flatten() {
                if best
                    .as_ref()
                    .is_none_or(|b| cand.point.wall.t > b.point.wall.t)
                {
                    best = Some(cand);
                }
            }
        }
        let station = best.expect("at least one hump has a station");
        curve.sort_by(|a, b| a.0.total_cmp(&b.0));
        curve.dedup_by(|a, b| a.0 == b.0);
        Ok(Peak {
            station,
            curve,
            evaluations,
        })
    }
}

#[cfg(test)]
mod band_tests {
    use super::GlideCase;
    use std::cell::Cell;

    /// Bisection stops at 0.01 m/s: over a 3,000 m/s bracket that is
    /// ⌈log₂(3000/0.01)⌉ = 19 halvings (plus the check of the outer end), not
    /// the 60 the loop allows; the edge found is inside the band and within
    /// 0.01 m/s of the true edge.
    #[test]
    fn band_edge_bisects_to_a_hundredth_of_a_metre_per_second() {
        let edge = 5_432.109_876;
        let calls = Cell::new(0);
        let inside = |v: f64| {
            calls.set(calls.get() + 1);
            Ok(v <= edge)
        };
        let found = GlideCase::band_edge(4_000.0, 7_000.0, &inside).unwrap();
        assert!(found <= edge && edge - found <= 0.01, "edge {found}");
        assert!(calls.get() <= 21, "{} evaluations", calls.get());
        // The outer end inside the band is the edge itself.
        let all_inside = |_: f64| Ok(true);
        assert_eq!(
            GlideCase::band_edge(4_000.0, 7_000.0, &all_inside).unwrap(),
            7_000.0
        );
    }
}
