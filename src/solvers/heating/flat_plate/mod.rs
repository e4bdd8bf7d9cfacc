//! `heating.flat_plate` — one turbulent flat-plate station by a named method
//! (the heating Note's comparison of methods for fully turbulent flow). The
//! physics lives in [`super::methods`] and [`model`]; this
//! file maps matrix columns to it.
//!
//! Verification (tests below and in the model files): the M → 0 limit of every
//! method is its incompressible law; Van Driest II Fc against published values;
//! the local Kármán–Schoenherr law against published values and a finite
//! difference of the mean law; the Spalding law closed form against quadrature;
//! the radiation-equilibrium residual and the monotone decrease of T_w along
//! the plate as a property test over random edge states; bad input as case
//! errors.

pub mod model;

use super::spec;
use crate::physics::gas::{AIR_GAS_CONSTANT, GasModel, PerfectGas};
use crate::solver::Text;
use crate::solver::{
    Bound, CaseError, Group, Inputs, Outcome, OutputSpec, ParamKind, ParamSpec, Presence, Range,
    Solver, Value,
};
use crate::solvers::gas::Gas;
use crate::units::dims;
use model::{Point, Setup, Station, Wall};

/// The `heating.flat_plate` solver.
pub struct FlatPlateSolver;

/// The gas model of a case.
pub fn build_gas(gas: Gas, gamma: f64, r: f64, pr: f64) -> Result<Box<dyn GasModel>, CaseError> {
    match gas {
        Gas::Perfect => Ok(Box::new(
            PerfectGas::new(gamma, r, pr).map_err(|e| CaseError::new(e.to_string()))?,
        )),
        Gas::Equilibrium => Ok(Box::new(crate::physics::equilibrium_air::EquilibriumAir)),
    }
}

const RE_X_RANGE: Range = Range {
    min: Bound::Inclusive(1e3),
    max: Bound::Inclusive(1e12),
};

static PARAMS: &[ParamSpec] = &[
    spec::METHOD,
    spec::INCOMP_LAW,
    spec::ANALOGY,
    Gas::param(
        Gas::Perfect,
        "Gas model: perfect (calorically perfect, gamma, R, Pr constant; Sutherland viscosity) or equilibrium (5-species equilibrium air; gamma, R, Pr ignored).",
    ),
    ParamSpec {
        name: Text::Borrowed("M_e"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Required,
        range: Range {
            min: Bound::Inclusive(0.0),
            max: Bound::Inclusive(30.0),
        },
        doc: Text::Borrowed("Boundary-layer edge Mach number."),
    },
    ParamSpec {
        name: Text::Borrowed("T_e"),
        kind: ParamKind::Number(&dims::TEMPERATURE),
        presence: Presence::Required,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Edge static temperature."),
    },
    ParamSpec {
        name: Text::Borrowed("p_e"),
        kind: ParamKind::Number(&dims::PRESSURE),
        presence: Presence::Required,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Edge static pressure (the boundary layer's pressure)."),
    },
    ParamSpec {
        name: Text::Borrowed("Re_x"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Optional,
        range: RE_X_RANGE,
        doc: Text::Borrowed(
            "Edge Reynolds number rho_e u_e x/mu_e, x from the virtual origin; give this or x.",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("x"),
        kind: ParamKind::Number(&dims::LENGTH),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed(
            "Distance from the virtual origin of the turbulent boundary layer; give this or Re_x.",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("T_w"),
        kind: ParamKind::Number(&dims::TEMPERATURE),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Wall temperature; give exactly one of T_w, Tw_Taw, emissivity."),
    },
    ParamSpec {
        name: Text::Borrowed("Tw_Taw"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed(
            "Wall temperature over recovery temperature, T_w/T_aw (perfect gas: = h_w/h_aw).",
        ),
    },
    spec::EMISSIVITY,
    ParamSpec {
        name: Text::Borrowed("Pr"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Default(Value::Number(0.72)),
        range: Range {
            min: Bound::Inclusive(0.3),
            max: Bound::Inclusive(10.0),
        },
        doc: Text::Borrowed("Prandtl number of the perfect gas."),
    },
    ParamSpec {
        name: Text::Borrowed("gamma"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Default(Value::Number(1.4)),
        range: Range {
            min: Bound::Exclusive(1.0),
            max: Bound::Inclusive(2.0),
        },
        doc: Text::Borrowed("Ratio of specific heats of the perfect gas."),
    },
    ParamSpec {
        name: Text::Borrowed("R"),
        kind: ParamKind::Number(&dims::SPECIFIC_HEAT),
        presence: Presence::Default(Value::Number(AIR_GAS_CONSTANT)),
        range: Range::POSITIVE,
        doc: Text::Borrowed(
            "Gas constant of the perfect gas (default air, R*/M0 of the US Standard Atmosphere 1976).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("recovery"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Optional,
        range: Range {
            min: Bound::Exclusive(0.0),
            max: Bound::Inclusive(1.5),
        },
        doc: Text::Borrowed(
            "Recovery factor r in h_aw = h_e + r u_e^2/2; empty: Pr^(1/3) (Pr at the edge).",
        ),
    },
];

crate::outputs! {
    /// The outputs of `heating.flat_plate`, in results-column order.
    struct Outputs in OUTPUTS {
        cf: spec::CF,
        St: spec::ST,
        s: OutputSpec {
            name: Text::Borrowed("s"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Reynolds-analogy factor 2St/cf used."),
        },
        cf_inc: OutputSpec {
            name: Text::Borrowed("cf_inc"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Incompressible-equivalent skin friction Fc cf = cf_inc(F_Rx Re_x)."),
        },
        Fc: OutputSpec {
            name: Text::Borrowed("Fc"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Compressibility transformation Fc (cf Fc = cf_inc(F_Rx Re_x)); rho_e/rho_ref for reference-state methods."),
        },
        F_Rx: OutputSpec {
            name: Text::Borrowed("F_Rx"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Reynolds-number transformation F_Rx = F_Rth/Fc."),
        },
        F_Rth: OutputSpec {
            name: Text::Borrowed("F_Rth"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Momentum-thickness Reynolds-number transformation F_Rtheta."),
        },
        T_ref: OutputSpec {
            name: Text::Borrowed("T_ref"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Reference temperature T* (eckert) or T' (sommer_short)."),
        },
        T_aw: spec::T_AW,
        T_wall: OutputSpec {
            name: Text::Borrowed("T_wall"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Wall temperature (given, from Tw_Taw, or radiation equilibrium); named T_wall because T_w is the input column."),
        },
        hw_haw: OutputSpec {
            name: Text::Borrowed("hw_haw"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Wall-to-recovery enthalpy ratio h_w/h_aw (the Note's table parameter)."),
        },
        q_w: OutputSpec {
            name: Text::Borrowed("q_w"),
            unit: Text::Borrowed("W/m^2"),
            doc: Text::Borrowed("Convective heat flux into the wall, St rho_e u_e (h_aw - h_w)."),
        },
        h: OutputSpec {
            name: Text::Borrowed("h"),
            unit: Text::Borrowed("W/(m^2 K)"),
            doc: Text::Borrowed("Heat-transfer coefficient q_w/(T_aw - T_w) (empty at an adiabatic wall)."),
        },
        Re_x_used: OutputSpec {
            name: Text::Borrowed("Re_x_used"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Edge Reynolds number used (the input Re_x, or rho_e u_e x/mu_e)."),
        },
        x_used: OutputSpec {
            name: Text::Borrowed("x_used"),
            unit: Text::Borrowed("m"),
            doc: Text::Borrowed("Distance from the virtual origin (the input x, or Re_x mu_e/(rho_e u_e))."),
        },
        u_e: spec::U_E,
        rho_e: spec::RHO_E,
    }
}

impl Solver for FlatPlateSolver {
    fn name(&self) -> &'static str {
        "heating.flat_plate"
    }
    fn choice_label(&self, param: &str, choice: &str) -> Option<&'static str> {
        super::choice_label(param, choice)
    }
    fn title(&self) -> &'static str {
        "Turbulent flat-plate skin friction and heating by a named method, with the radiation-equilibrium wall temperature"
    }
    fn params(&self) -> &'static [ParamSpec] {
        PARAMS
    }
    fn outputs(&self) -> &'static [OutputSpec] {
        OUTPUTS
    }
    fn groups(&self) -> &'static [Group] {
        &[
            Group::ExactlyOne(&["Re_x", "x"]),
            Group::ExactlyOne(&["T_w", "Tw_Taw", "emissivity"]),
        ]
    }
    fn solve(&self, inputs: &Inputs<'_>) -> Result<Outcome, CaseError> {
        let (method, law, analogy) = super::correlation_choice(inputs)?;
        let gas_choice = Gas::of(inputs, Gas::Perfect)?;
        let pr = inputs.finite("Pr")?.unwrap_or(0.72);
        let gamma = inputs.finite("gamma")?.unwrap_or(1.4);
        let r_gas = inputs.finite("R")?.unwrap_or(AIR_GAS_CONSTANT);
        if !(0.3..=10.0).contains(&pr) {
            return Err(CaseError::new(format!(
                "`Pr` must be in [0.3, 10] (got {pr})"
            )));
        }
        let gas = build_gas(gas_choice, gamma, r_gas, pr)?;

        let mach = inputs.require("M_e")?;
        if !(mach.is_finite() && mach >= 0.0) {
            return Err(CaseError::new(format!("`M_e` must be >= 0 (got {mach})")));
        }
        let t_e = inputs.require("T_e")?;
        let p_e = inputs.require("p_e")?;
        let station = match (inputs.finite("Re_x")?, inputs.finite("x")?) {
            (Some(re), None) => Station::ReynoldsNumber(re),
            (None, Some(x)) => Station::Distance(x),
            (Some(_), Some(_)) => {
                return Err(CaseError::new("give `Re_x` or `x`, not both"));
            }
            (None, None) => return Err(CaseError::new("missing `Re_x` or `x`: give one")),
        };
        let recovery = inputs.finite("recovery")?;
        let setup = Setup::new(
            gas.as_ref(),
            method,
            law,
            analogy,
            mach,
            t_e,
            p_e,
            station,
            recovery,
        )
        .map_err(CaseError::of)?;
        if let Station::ReynoldsNumber(re) = station
            && !RE_X_RANGE.contains(re)
        {
            return Err(CaseError::new(format!(
                "`Re_x` = {re:e} is outside the supported range 1e3 to 1e12"
            )));
        }

        let t_w = inputs.finite("T_w")?;
        let ratio = inputs.finite("Tw_Taw")?;
        let eps = inputs.finite("emissivity")?;
        let wall = match (t_w, ratio, eps) {
            (Some(t), None, None) => Wall::Temperature(t),
            (None, Some(r), None) => Wall::RatioToRecovery(r),
            (None, None, Some(e)) => Wall::RadiationEquilibrium { emissivity: e },
            (None, None, None) => {
                return Err(CaseError::new(
                    "missing wall condition: give one of `T_w`, `Tw_Taw`, `emissivity`",
                ));
            }
            (t, r, Some(_)) => {
                let tw = t.or(r.map(|r| r * setup.t_aw)).unwrap_or(0.0);
                if tw > setup.t_aw {
                    return Err(CaseError::new(format!(
                        "a wall hotter than recovery (T_w = {tw:.6} K > T_aw = {:.6} K) cannot be in radiation equilibrium: with `emissivity` leave `T_w` and `Tw_Taw` empty",
                        setup.t_aw
                    )));
                }
                return Err(CaseError::new(
                    "give one wall condition: `emissivity` (radiation equilibrium) or `T_w` or `Tw_Taw`, not several",
                ));
            }
            (Some(_), Some(_), None) => {
                return Err(CaseError::new("give `T_w` or `Tw_Taw`, not both"));
            }
        };
        let p: Point = setup.solve(wall).map_err(CaseError::of)?;
        let values = Outputs {
            cf: Some(p.corr.cf),
            St: Some(p.corr.st),
            s: Some(p.corr.s),
            cf_inc: Some(p.corr.cf_inc),
            Fc: Some(p.corr.fc),
            F_Rx: Some(p.corr.f_rx),
            F_Rth: Some(p.corr.f_rth),
            T_ref: p.corr.reference.map(|s| s.t),
            T_aw: Some(setup.t_aw),
            T_wall: Some(p.wall.t),
            hw_haw: Some(p.wall.h / setup.cond.h_aw),
            q_w: Some(p.q_w),
            h: p.h_coef,
            Re_x_used: Some(setup.cond.re_x),
            x_used: setup.x.is_finite().then_some(setup.x),
            u_e: Some(setup.cond.u_e),
            rho_e: Some(setup.cond.edge.rho),
        }
        .values();
        if let Some(bad) = values.iter().flatten().find(|v| !v.is_finite()) {
            return Err(CaseError::new(format!(
                "internal: a non-finite output ({bad}) — please report this case"
            )));
        }
        Ok(Outcome {
            values,
            series: Vec::new(),
        })
    }
}

#[cfg(test)]
mod tests;
