//! `gas.equilibrium_air` — the 5-species equilibrium-air model
//! ([`crate::physics::equilibrium_air`]) as a solver, so a matrix can
//! tabulate it: the state at (p, T) or (p, h). Verified in the physics module
//! against published equilibrium-air check values, finite differences and
//! the perfect-gas low-temperature limit.

use crate::physics::equilibrium_air::{EquilibriumAir, SPECIES};
use crate::solver::{
    Bound, CaseError, Group, Inputs, Outcome, OutputSpec, ParamKind, ParamSpec, Presence, Range,
    Solver,
};
use crate::units::dims;

/// The `gas.equilibrium_air` solver.
pub struct EquilibriumAirSolver;

static PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "p",
        kind: ParamKind::Number(&dims::PRESSURE),
        presence: Presence::Required,
        range: Range {
            min: Bound::Inclusive(1.0),
            max: Bound::Inclusive(1e7),
        },
        doc: "Pressure (verified range 1 Pa to 10 MPa).",
    },
    ParamSpec {
        name: "T",
        kind: ParamKind::Number(&dims::TEMPERATURE),
        presence: Presence::Optional,
        range: Range {
            min: Bound::Inclusive(150.0),
            max: Bound::Inclusive(15_000.0),
        },
        doc: "Temperature (150 to 15,000 K); give T or h.",
    },
    ParamSpec {
        name: "h",
        kind: ParamKind::Number(&dims::SPECIFIC_ENTHALPY),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: "Specific enthalpy, zero at 0 K for undissociated air (N2, O2 ground states); give T or h.",
    },
];

static OUTPUTS: &[OutputSpec] = &[
    OutputSpec {
        name: "T_out",
        unit: "K",
        doc: "Temperature (named T_out because T is an input column).",
    },
    OutputSpec {
        name: "h_out",
        unit: "J/kg",
        doc: "Specific enthalpy, zero at 0 K (named h_out because h is an input column).",
    },
    OutputSpec {
        name: "h_298",
        unit: "J/kg",
        doc: "Enthalpy relative to undissociated air at 298.15 K and 1 atm (the zero of NASA-9 tables).",
    },
    OutputSpec {
        name: "rho",
        unit: "kg/m^3",
        doc: "Density.",
    },
    OutputSpec {
        name: "Z",
        unit: "-",
        doc: "Compressibility p M0/(rho R T) = M0/M (M0 = 28.850 g/mol, 79 % N2 + 21 % O2).",
    },
    OutputSpec {
        name: "gamma_eff",
        unit: "-",
        doc: "Effective ratio h/e.",
    },
    OutputSpec {
        name: "a",
        unit: "m/s",
        doc: "Equilibrium speed of sound.",
    },
    OutputSpec {
        name: "cp",
        unit: "J/(kg K)",
        doc: "Equilibrium specific heat (dh/dT)_p (includes the reaction contribution).",
    },
    OutputSpec {
        name: "cp_frozen",
        unit: "J/(kg K)",
        doc: "Frozen specific heat.",
    },
    OutputSpec {
        name: "mu",
        unit: "Pa s",
        doc: "Viscosity: Sutherland times the Wilke/Blottner dissociation correction.",
    },
    OutputSpec {
        name: "k",
        unit: "W/(m K)",
        doc: "Total thermal conductivity for unit Lewis number, k_frozen cp/cp_frozen.",
    },
    OutputSpec {
        name: "Pr",
        unit: "-",
        doc: "Prandtl number mu cp/k (= frozen Prandtl number; 0.72 undissociated).",
    },
    OutputSpec {
        name: "x_N2",
        unit: "-",
        doc: "Mole fraction of N2.",
    },
    OutputSpec {
        name: "x_O2",
        unit: "-",
        doc: "Mole fraction of O2.",
    },
    OutputSpec {
        name: "x_NO",
        unit: "-",
        doc: "Mole fraction of NO.",
    },
    OutputSpec {
        name: "x_N",
        unit: "-",
        doc: "Mole fraction of N.",
    },
    OutputSpec {
        name: "x_O",
        unit: "-",
        doc: "Mole fraction of O.",
    },
];

impl Solver for EquilibriumAirSolver {
    fn name(&self) -> &'static str {
        "gas.equilibrium_air"
    }
    fn title(&self) -> &'static str {
        "Equilibrium air, 5 species (N2, O2, NO, N, O), statistical-mechanics thermodynamics and mixture-rule transport"
    }
    fn params(&self) -> &'static [ParamSpec] {
        PARAMS
    }
    fn outputs(&self) -> &'static [OutputSpec] {
        OUTPUTS
    }
    fn groups(&self) -> &'static [Group] {
        &[Group::ExactlyOne(&["T", "h"])]
    }
    fn solve(&self, inputs: &Inputs<'_>) -> Result<Outcome, CaseError> {
        let g = EquilibriumAir;
        let p = inputs.require("p")?;
        let s = match (inputs.number("T"), inputs.number("h")) {
            (Some(t), None) => g.equilibrium_pt(p, t).map_err(CaseError::of)?,
            (None, Some(h)) => g.equilibrium_ph(p, h).map_err(CaseError::of)?,
            (Some(_), Some(_)) => return Err(CaseError::new("give `T` or `h`, not both")),
            (None, None) => return Err(CaseError::new("missing `T` or `h`: give one")),
        };
        let h0 = g
            .equilibrium_pt(101_325.0, 298.15)
            .map_err(CaseError::of)?
            .h;
        let gs = g.gas_state(&s);
        debug_assert_eq!(SPECIES.len(), 5);
        let mut values = vec![
            Some(s.t),
            Some(s.h),
            Some(s.h - h0),
            Some(s.rho),
            Some(s.z),
            Some(s.h / s.e()),
            Some(s.a),
            Some(s.cp),
            Some(s.cp_frozen),
            Some(gs.mu),
            Some(gs.k),
            Some(gs.pr),
        ];
        values.extend(s.x.iter().map(|&x| Some(x)));
        debug_assert_eq!(values.len(), OUTPUTS.len());
        Ok(Outcome {
            values,
            series: Vec::new(),
        })
    }
}
