//! `heating.glide` — the heating Note's Fig. 2 case: peak centreline
//! radiation-equilibrium temperature of a flat delta wing on an equilibrium
//! glide, at peak fully turbulent heating, by one method. The physics is in
//! [`model`]; this file maps matrix columns to it.
//!
//! Verification (tests in `glide/tests.rs`): the peak is a maximum of the
//! returned T_w(V) curve and of a dense independent scan; T_w decreases along
//! the fully turbulent centreline (peak over x at its start); the station at
//! the peak reproduces `heating.flat_plate` run with the same edge state
//! (two code paths); the glide and shock pieces have their own tests.

pub mod model;

use super::spec;
use crate::physics::equilibrium_air::EquilibriumAir;
use crate::physics::gas::{GasModel, PerfectGas};
use crate::physics::glide::newtonian_cl;
use crate::solver::Text;
use crate::solver::{
    Bound, CaseError, Inputs, Outcome, OutputSpec, ParamKind, ParamSpec, Presence, Range, Series,
    Solver, Value,
};
use crate::solvers::gas::Gas;
use crate::units::dims;
use model::{GasKind, GlideCase};

/// The `heating.glide` solver.
pub struct GlideSolver;

/// 50 lbf/ft² in Pa (50 × 0.45359237 × 9.80665 / 0.3048²; a test checks it
/// against `units`).
pub const DEFAULT_WING_LOADING: f64 = 2_394.012_949_016_792;
/// 200 ft in m.
pub const DEFAULT_LENGTH: f64 = 60.96;
/// Searched speeds: 10,000 to 24,000 ft/s in m/s.
pub const DEFAULT_V_MIN: f64 = 3048.0;
pub const DEFAULT_V_MAX: f64 = 7315.2;
/// The Note's speed of peak turbulent heating, 17,500 ft/s in m/s.
pub const DEFAULT_V_REF: f64 = 5334.0;
/// Default band half-width: 10 °F as a temperature difference (10 °R), in K.
pub const DEFAULT_BAND_DT: f64 = 50.0 / 9.0;
/// Points of the bracketing scan (and of the chart curve, before refinement).
pub const SCAN_POINTS: usize = 15;

static PARAMS: &[ParamSpec] = &[
    spec::METHOD,
    ParamSpec {
        name: Text::Borrowed("alpha"),
        kind: ParamKind::Number(&dims::ANGLE),
        presence: Presence::Required,
        range: Range {
            min: Bound::Inclusive(2.0 * std::f64::consts::PI / 180.0),
            max: Bound::Inclusive(60.0 * std::f64::consts::PI / 180.0),
        },
        doc: Text::Borrowed(
            "Angle of attack = flow deflection of the plane oblique shock on the windward centreline (2 to 60 deg).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("wing_loading"),
        kind: ParamKind::Number(&dims::PRESSURE),
        presence: Presence::Default(Value::Number(DEFAULT_WING_LOADING)),
        range: Range::POSITIVE,
        doc: Text::Borrowed(
            "Planform loading W/S (the Note: 50 lbf/ft^2; write `psf` or `lbf/ft^2`).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("length"),
        kind: ParamKind::Number(&dims::LENGTH),
        presence: Presence::Default(Value::Number(DEFAULT_LENGTH)),
        range: Range::POSITIVE,
        doc: Text::Borrowed(
            "Centreline length from the apex to the trailing edge (the Note: 200 ft).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("sweep"),
        kind: ParamKind::Number(&dims::ANGLE),
        presence: Presence::Default(Value::Number(80.0 * std::f64::consts::PI / 180.0)),
        range: Range {
            min: Bound::Inclusive(0.0),
            max: Bound::Exclusive(std::f64::consts::FRAC_PI_2),
        },
        doc: Text::Borrowed(
            "Leading-edge sweep (the Note: 80 deg). Recorded only: the centreline model is 2-D (plane shock) and the 3-D effect is the corr3d_at_50 correction.",
        ),
    },
    ParamSpec {
        presence: Presence::Default(Value::Number(0.85)),
        doc: Text::Borrowed("Surface emissivity of the radiation-equilibrium wall."),
        ..spec::EMISSIVITY
    },
    ParamSpec {
        name: Text::Borrowed("Re_onset"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Default(Value::Number(1e6)),
        range: Range {
            min: Bound::Inclusive(1e3),
            max: Bound::Inclusive(1e9),
        },
        doc: Text::Borrowed(
            "Transition-onset Reynolds number rho_e u_e x/mu_e; also the virtual origin of the turbulent boundary layer.",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("Re_turb"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Default(Value::Number(2e6)),
        range: Range {
            min: Bound::Inclusive(1e3),
            max: Bound::Inclusive(1e10),
        },
        doc: Text::Borrowed(
            "Reynolds number from which the flow is fully turbulent (must exceed Re_onset).",
        ),
    },
    spec::ANALOGY,
    spec::INCOMP_LAW,
    Gas::param(
        Gas::Equilibrium,
        "equilibrium (5-species equilibrium air for the shock and the boundary layer) or perfect (gamma 1.4; the shock detaches near 45 deg).",
    ),
    ParamSpec {
        name: Text::Borrowed("corr3d_at_50"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Default(Value::Number(0.13)),
        range: Range {
            min: Bound::Inclusive(0.0),
            max: Bound::Inclusive(1.0),
        },
        doc: Text::Borrowed(
            "3-D centreline heating correction at alpha = 50 deg; applied as 1 + corr3d_at_50 alpha/50deg (linear through zero; the Note: 'less than 13 % at 50 deg').",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("V_min"),
        kind: ParamKind::Number(&dims::VELOCITY),
        presence: Presence::Default(Value::Number(DEFAULT_V_MIN)),
        range: Range::POSITIVE,
        doc: Text::Borrowed("Lowest flight speed searched for the peak (default 10,000 ft/s)."),
    },
    ParamSpec {
        name: Text::Borrowed("V_max"),
        kind: ParamKind::Number(&dims::VELOCITY),
        presence: Presence::Default(Value::Number(DEFAULT_V_MAX)),
        range: Range::POSITIVE,
        doc: Text::Borrowed(
            "Highest flight speed searched (default 24,000 ft/s; below circular velocity 25,904 ft/s).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("V_ref"),
        kind: ParamKind::Number(&dims::VELOCITY),
        presence: Presence::Default(Value::Number(DEFAULT_V_REF)),
        range: Range {
            min: Bound::Exclusive(0.0),
            max: Bound::Inclusive(7620.0),
        },
        doc: Text::Borrowed(
            "Reference speed at which T_w is also reported (default 17,500 ft/s, the Note's speed of peak heating; at most 25,000 ft/s).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("band_dT"),
        kind: ParamKind::Number(&dims::TEMPERATURE_DIFFERENCE),
        presence: Presence::Default(Value::Number(DEFAULT_BAND_DT)),
        range: Range::POSITIVE,
        doc: Text::Borrowed(
            "Temperature difference below the peak that defines the speed band V_band_lo..V_band_hi (default 10 degF, an interval: 5.56 K).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("x_station"),
        kind: ParamKind::Number(&dims::LENGTH),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed(
            "Fixed centreline station (distance from the apex, at most `length`); speeds at which it is not fully turbulent have no turbulent heating. Empty: the start of fully turbulent flow at each speed.",
        ),
    },
];

crate::outputs! {
    /// The outputs of `heating.glide`, in results-column order.
    struct Outputs in OUTPUTS {
        T_peak: OutputSpec {
            name: Text::Borrowed("T_peak"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Peak centreline radiation-equilibrium temperature over the fully turbulent part and the trajectory."),
        },
        V_peak: OutputSpec {
            name: Text::Borrowed("V_peak"),
            unit: Text::Borrowed("m/s"),
            doc: Text::Borrowed("Flight speed at the peak."),
        },
        altitude_peak: OutputSpec {
            name: Text::Borrowed("altitude_peak"),
            unit: Text::Borrowed("m"),
            doc: Text::Borrowed("Geometric altitude at the peak (US 1976 atmosphere)."),
        },
        x_peak: OutputSpec {
            name: Text::Borrowed("x_peak"),
            unit: Text::Borrowed("m"),
            doc: Text::Borrowed("Distance from the apex of the peak: the start of fully turbulent flow (Re_x = Re_turb)."),
        },
        q_peak: OutputSpec {
            name: Text::Borrowed("q_peak"),
            unit: Text::Borrowed("W/m^2"),
            doc: Text::Borrowed("Convective heating at the peak, including the 3-D correction (= eps sigma T_peak^4)."),
        },
        p_e: OutputSpec {
            name: Text::Borrowed("p_e"),
            unit: Text::Borrowed("Pa"),
            doc: Text::Borrowed("Edge pressure behind the plane shock at the peak."),
        },
        T_e: OutputSpec {
            name: Text::Borrowed("T_e"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Edge temperature at the peak."),
        },
        h_e: OutputSpec {
            name: Text::Borrowed("h_e"),
            unit: Text::Borrowed("J/kg"),
            doc: Text::Borrowed("Edge enthalpy at the peak (zero: N2, O2 ground states at 0 K)."),
        },
        u_e: OutputSpec {
            doc: Text::Borrowed("Edge velocity at the peak."),
            ..spec::U_E
        },
        M_e: OutputSpec {
            name: Text::Borrowed("M_e"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Edge Mach number u_e/a_e (equilibrium sound speed) at the peak."),
        },
        rho_e: OutputSpec {
            doc: Text::Borrowed("Edge density at the peak."),
            ..spec::RHO_E
        },
        beta: OutputSpec {
            name: Text::Borrowed("beta"),
            unit: Text::Borrowed("deg"),
            doc: Text::Borrowed("Shock angle at the peak."),
        },
        T_aw: OutputSpec {
            doc: Text::Borrowed("Adiabatic-wall temperature at the peak (r = Pr_e^(1/3))."),
            ..spec::T_AW
        },
        corr3d: OutputSpec {
            name: Text::Borrowed("corr3d"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("3-D correction applied, corr3d_at_50 alpha/50deg."),
        },
        CL: OutputSpec {
            name: Text::Borrowed("CL"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Newtonian lift coefficient 2 sin^2(alpha) cos(alpha)."),
        },
        cf: OutputSpec {
            doc: Text::Borrowed("Skin friction at the peak."),
            ..spec::CF
        },
        St: OutputSpec {
            doc: Text::Borrowed("Stanton number (2-D, edge based) at the peak."),
            ..spec::ST
        },
    // The flat peak (model.rs, "Flat peak").
        T_at_V_ref: OutputSpec {
            name: Text::Borrowed("T_at_V_ref"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Centreline radiation-equilibrium temperature at V_ref (empty when the station is not fully turbulent there)."),
        },
        altitude_at_V_ref: OutputSpec {
            name: Text::Borrowed("altitude_at_V_ref"),
            unit: Text::Borrowed("m"),
            doc: Text::Borrowed("Glide altitude at V_ref."),
        },
        dT_peak_ref: OutputSpec {
            name: Text::Borrowed("dT_peak_ref"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("T_peak - T_at_V_ref, a temperature difference (K interval; x 1.8 for degF)."),
        },
        V_band_lo: OutputSpec {
            name: Text::Borrowed("V_band_lo"),
            unit: Text::Borrowed("m/s"),
            doc: Text::Borrowed("Lowest speed with T_w within band_dT of T_peak (to 0.01 m/s)."),
        },
        V_band_hi: OutputSpec {
            name: Text::Borrowed("V_band_hi"),
            unit: Text::Borrowed("m/s"),
            doc: Text::Borrowed("Highest speed with T_w within band_dT of T_peak (to 0.01 m/s)."),
        },
        peak_limited: OutputSpec {
            name: Text::Borrowed("peak_limited"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("1 when the peak is pinned where the station first becomes fully turbulent (a speed 1 m/s beyond it has none), else 0."),
        },
    }
}

/// Series of T_w,max(V): one point per evaluated speed with turbulent flow.
pub const SERIES: &[Text] = &[Text::Borrowed("Tw_vs_V")];

impl Solver for GlideSolver {
    fn name(&self) -> &'static str {
        "heating.glide"
    }
    fn choice_label(&self, param: &str, choice: &str) -> Option<&'static str> {
        super::choice_label(param, choice)
    }
    fn temperature_differences(&self) -> &'static [&'static str] {
        &["dT_peak_ref"]
    }
    fn title(&self) -> &'static str {
        "Peak centreline radiation-equilibrium temperature of a flat delta wing on an equilibrium glide at peak turbulent heating (heating Note, Fig. 2)"
    }
    fn params(&self) -> &'static [ParamSpec] {
        PARAMS
    }
    fn outputs(&self) -> &'static [OutputSpec] {
        OUTPUTS
    }
    fn series(&self) -> &[Text] {
        SERIES
    }
    fn solve(&self, inputs: &Inputs<'_>) -> Result<Outcome, CaseError> {
        let (method, law, analogy) = super::correlation_choice(inputs)?;
        let num = |name: &str, default: f64| -> Result<f64, CaseError> {
            Ok(inputs.finite(name)?.unwrap_or(default))
        };
        let alpha = inputs.require("alpha")?;
        let re_onset = num("Re_onset", 1e6)?;
        let re_turb = num("Re_turb", 2e6)?;
        if re_turb <= re_onset {
            return Err(CaseError::new(format!(
                "`Re_turb` ({re_turb:e}) must exceed `Re_onset` ({re_onset:e}): the turbulent Reynolds number is measured from the transition onset"
            )));
        }
        let corr3d = num("corr3d_at_50", 0.13)? * alpha / 50f64.to_radians();
        let eq = EquilibriumAir;
        let pg = PerfectGas::air();
        let (gas, kind): (&dyn GasModel, GasKind) = match Gas::of(inputs, Gas::Equilibrium)? {
            Gas::Perfect => (&pg, GasKind::Perfect),
            Gas::Equilibrium => (&eq, GasKind::Equilibrium),
        };
        let case = GlideCase {
            gas,
            kind,
            method,
            law,
            analogy,
            alpha,
            wing_loading: num("wing_loading", DEFAULT_WING_LOADING)?,
            length: num("length", DEFAULT_LENGTH)?,
            emissivity: num("emissivity", 0.85)?,
            re_onset,
            re_turb,
            corr3d,
            v_min: num("V_min", DEFAULT_V_MIN)?,
            v_max: num("V_max", DEFAULT_V_MAX)?,
            scan: SCAN_POINTS,
            x_station: inputs.finite("x_station")?,
        };
        if let Some(x) = case.x_station
            && x > case.length
        {
            return Err(CaseError::new(format!(
                "`x_station` ({x} m) lies behind the trailing edge (length {} m)",
                case.length
            )));
        }
        let peak = case.peak().map_err(CaseError::of)?;
        let flat = case
            .flat_peak(
                &peak,
                num("V_ref", DEFAULT_V_REF)?,
                num("band_dT", DEFAULT_BAND_DT)?,
            )
            .map_err(CaseError::of)?;
        let at_ref = flat.at_ref.as_ref();
        let s = &peak.station;
        let t = s.point.wall.t;
        let values = Outputs {
            T_peak: Some(t),
            V_peak: Some(s.v),
            altitude_peak: Some(s.glide.atm.z),
            x_peak: Some(s.x_ft),
            q_peak: Some(s.q),
            p_e: Some(s.edge.p),
            T_e: Some(s.edge.t),
            h_e: Some(s.edge.h),
            u_e: Some(s.u_e),
            M_e: Some(s.u_e / s.edge.a),
            rho_e: Some(s.edge.rho),
            beta: Some(s.beta),
            T_aw: Some(s.t_aw),
            corr3d: Some(corr3d),
            CL: Some(newtonian_cl(alpha)),
            cf: Some(s.point.corr.cf),
            St: Some(s.point.corr.st),
            T_at_V_ref: at_ref.map(|r| r.point.wall.t),
            altitude_at_V_ref: at_ref.map(|r| r.glide.atm.z),
            dT_peak_ref: at_ref.map(|r| t - r.point.wall.t),
            V_band_lo: Some(flat.band_lo),
            V_band_hi: Some(flat.band_hi),
            peak_limited: Some(if flat.limited { 1.0 } else { 0.0 }),
        }
        .values();
        if let Some(bad) = values.iter().flatten().find(|v| !v.is_finite()) {
            return Err(CaseError::new(format!(
                "internal: a non-finite output ({bad}) — please report this case"
            )));
        }
        Ok(Outcome {
            values,
            series: vec![Series {
                name: Text::Borrowed("Tw_vs_V"),
                x_label: Text::Borrowed("V [m/s]"),
                y_label: Text::Borrowed("T_w at the start of fully turbulent flow [K]"),
                points: peak.curve,
            }],
        })
    }
}

#[cfg(test)]
mod tests;
