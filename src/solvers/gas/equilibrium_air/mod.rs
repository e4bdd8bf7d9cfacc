//! `gas.equilibrium_air` — the 5-species equilibrium-air model
//! ([`crate::physics::equilibrium_air`]) as a solver, so a matrix can
//! tabulate it: the state at (p, T) or (p, h). Verified in the physics module
//! against published equilibrium-air check values, finite differences and
//! the perfect-gas low-temperature limit.

use crate::physics::equilibrium_air::EquilibriumAir;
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

crate::outputs! {
    /// The outputs of `gas.equilibrium_air`, in results-column order.
    struct Outputs in OUTPUTS {
        T_out: OutputSpec {
            name: "T_out",
            unit: "K",
            doc: "Temperature (named T_out because T is an input column).",
        },
        h_out: OutputSpec {
            name: "h_out",
            unit: "J/kg",
            doc: "Specific enthalpy, zero at 0 K (named h_out because h is an input column).",
        },
        h_298: OutputSpec {
            name: "h_298",
            unit: "J/kg",
            doc: "Enthalpy relative to undissociated air at 298.15 K and 1 atm (the zero of NASA-9 tables).",
        },
        rho: OutputSpec {
            name: "rho",
            unit: "kg/m^3",
            doc: "Density.",
        },
        Z: OutputSpec {
            name: "Z",
            unit: "-",
            doc: "Compressibility p M0/(rho R T) = M0/M (M0 = 28.850 g/mol, 79 % N2 + 21 % O2).",
        },
        gamma_eff: OutputSpec {
            name: "gamma_eff",
            unit: "-",
            doc: "Effective ratio h/e.",
        },
        a: OutputSpec {
            name: "a",
            unit: "m/s",
            doc: "Equilibrium speed of sound.",
        },
        cp: OutputSpec {
            name: "cp",
            unit: "J/(kg K)",
            doc: "Equilibrium specific heat (dh/dT)_p (includes the reaction contribution).",
        },
        cp_frozen: OutputSpec {
            name: "cp_frozen",
            unit: "J/(kg K)",
            doc: "Frozen specific heat.",
        },
        mu: OutputSpec {
            name: "mu",
            unit: "Pa s",
            doc: "Viscosity: Sutherland times the Wilke/Blottner dissociation correction.",
        },
        k: OutputSpec {
            name: "k",
            unit: "W/(m K)",
            doc: "Total thermal conductivity for unit Lewis number, k_frozen cp/cp_frozen.",
        },
        Pr: OutputSpec {
            name: "Pr",
            unit: "-",
            doc: "Prandtl number mu cp/k (= frozen Prandtl number; 0.72 undissociated).",
        },
        x_N2: OutputSpec {
            name: "x_N2",
            unit: "-",
            doc: "Mole fraction of N2.",
        },
        x_O2: OutputSpec {
            name: "x_O2",
            unit: "-",
            doc: "Mole fraction of O2.",
        },
        x_NO: OutputSpec {
            name: "x_NO",
            unit: "-",
            doc: "Mole fraction of NO.",
        },
        x_N: OutputSpec {
            name: "x_N",
            unit: "-",
            doc: "Mole fraction of N.",
        },
        x_O: OutputSpec {
            name: "x_O",
            unit: "-",
            doc: "Mole fraction of O.",
        },
    }
}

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
        // Mole fractions in the order of `SPECIES`: N2, O2, NO, N, O.
        let [x_n2, x_o2, x_no, x_n, x_o] = s.x;
        let values = Outputs {
            T_out: Some(s.t),
            h_out: Some(s.h),
            h_298: Some(s.h - h0),
            rho: Some(s.rho),
            Z: Some(s.z),
            gamma_eff: Some(s.h / s.e()),
            a: Some(s.a),
            cp: Some(s.cp),
            cp_frozen: Some(s.cp_frozen),
            mu: Some(gs.mu),
            k: Some(gs.k),
            Pr: Some(gs.pr),
            x_N2: Some(x_n2),
            x_O2: Some(x_o2),
            x_NO: Some(x_no),
            x_N: Some(x_n),
            x_O: Some(x_o),
        }
        .values();
        Ok(Outcome {
            values,
            series: Vec::new(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::Outputs;
    use crate::physics::equilibrium_air::SPECIES;

    /// The mole-fraction outputs follow the model's species order.
    #[test]
    fn mole_fractions_follow_the_species() {
        let names: Vec<String> = SPECIES.iter().map(|s| format!("x_{s}")).collect();
        assert_eq!(Outputs::NAMES[Outputs::NAMES.len() - 5..], names);
    }
}
