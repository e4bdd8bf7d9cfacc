//! `gas.equilibrium_air` — the 5-species equilibrium-air model
//! ([`crate::physics::equilibrium_air`]) as a solver, so a matrix can
//! tabulate it: the state at (p, T) or (p, h). Verified in the physics module
//! against published equilibrium-air check values, finite differences and
//! the perfect-gas low-temperature limit.

use crate::physics::equilibrium_air::EquilibriumAir;
use crate::solver::Text;
use crate::solver::{
    Bound, CaseError, Group, Inputs, Outcome, OutputSpec, ParamKind, ParamSpec, Presence, Range,
    Solver,
};
use crate::units::dims;

/// The `gas.equilibrium_air` solver.
pub struct EquilibriumAirSolver;

static PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: Text::Borrowed("p"),
        kind: ParamKind::Number(&dims::PRESSURE),
        presence: Presence::Required,
        range: Range {
            min: Bound::Inclusive(1.0),
            max: Bound::Inclusive(1e7),
        },
        doc: Text::Borrowed("Pressure (verified range 1 Pa to 10 MPa)."),
    },
    ParamSpec {
        name: Text::Borrowed("T"),
        kind: ParamKind::Number(&dims::TEMPERATURE),
        presence: Presence::Optional,
        range: Range {
            min: Bound::Inclusive(150.0),
            max: Bound::Inclusive(15_000.0),
        },
        doc: Text::Borrowed("Temperature (150 to 15,000 K); give T or h."),
    },
    ParamSpec {
        name: Text::Borrowed("h"),
        kind: ParamKind::Number(&dims::SPECIFIC_ENTHALPY),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed(
            "Specific enthalpy, zero at 0 K for undissociated air (N2, O2 ground states); give T or h.",
        ),
    },
];

crate::outputs! {
    /// The outputs of `gas.equilibrium_air`, in results-column order.
    struct Outputs in OUTPUTS {
        T_out: OutputSpec {
            name: Text::Borrowed("T_out"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Temperature (named T_out because T is an input column)."),
        },
        h_out: OutputSpec {
            name: Text::Borrowed("h_out"),
            unit: Text::Borrowed("J/kg"),
            doc: Text::Borrowed("Specific enthalpy, zero at 0 K (named h_out because h is an input column)."),
        },
        h_298: OutputSpec {
            name: Text::Borrowed("h_298"),
            unit: Text::Borrowed("J/kg"),
            doc: Text::Borrowed("Enthalpy relative to undissociated air at 298.15 K and 1 atm (the zero of NASA-9 tables)."),
        },
        rho: OutputSpec {
            name: Text::Borrowed("rho"),
            unit: Text::Borrowed("kg/m^3"),
            doc: Text::Borrowed("Density."),
        },
        Z: OutputSpec {
            name: Text::Borrowed("Z"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Compressibility p M0/(rho R T) = M0/M (M0 = 28.850 g/mol, 79 % N2 + 21 % O2)."),
        },
        gamma_eff: OutputSpec {
            name: Text::Borrowed("gamma_eff"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Effective ratio h/e."),
        },
        a: OutputSpec {
            name: Text::Borrowed("a"),
            unit: Text::Borrowed("m/s"),
            doc: Text::Borrowed("Equilibrium speed of sound."),
        },
        cp: OutputSpec {
            name: Text::Borrowed("cp"),
            unit: Text::Borrowed("J/(kg K)"),
            doc: Text::Borrowed("Equilibrium specific heat (dh/dT)_p (includes the reaction contribution)."),
        },
        cp_frozen: OutputSpec {
            name: Text::Borrowed("cp_frozen"),
            unit: Text::Borrowed("J/(kg K)"),
            doc: Text::Borrowed("Frozen specific heat."),
        },
        mu: OutputSpec {
            name: Text::Borrowed("mu"),
            unit: Text::Borrowed("Pa s"),
            doc: Text::Borrowed("Viscosity: Sutherland times the Wilke/Blottner dissociation correction."),
        },
        k: OutputSpec {
            name: Text::Borrowed("k"),
            unit: Text::Borrowed("W/(m K)"),
            doc: Text::Borrowed("Total thermal conductivity for unit Lewis number, k_frozen cp/cp_frozen."),
        },
        Pr: OutputSpec {
            name: Text::Borrowed("Pr"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Prandtl number mu cp/k (= frozen Prandtl number; 0.72 undissociated)."),
        },
        x_N2: OutputSpec {
            name: Text::Borrowed("x_N2"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Mole fraction of N2."),
        },
        x_O2: OutputSpec {
            name: Text::Borrowed("x_O2"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Mole fraction of O2."),
        },
        x_NO: OutputSpec {
            name: Text::Borrowed("x_NO"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Mole fraction of NO."),
        },
        x_N: OutputSpec {
            name: Text::Borrowed("x_N"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Mole fraction of N."),
        },
        x_O: OutputSpec {
            name: Text::Borrowed("x_O"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Mole fraction of O."),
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
