//! `shock.oblique` — the weak-branch attached plane oblique shock at a given
//! deflection, for equilibrium air (conservation equations solved with the
//! gas model) or a perfect gas (closed form, NACA 1135). The physics is
//! [`crate::physics::shock`], verified there against textbook values, the
//! closed form and an inverse (Huber) Hugoniot calculation.

use crate::physics::atmosphere;
use crate::physics::equilibrium_air::EquilibriumAir;
use crate::physics::gas::{AIR_GAS_CONSTANT, GasModel, GasState, PerfectGas};
use crate::physics::shock;
use crate::solver::Text;
use crate::solver::{
    Bound, CaseError, Group, Inputs, Outcome, OutputSpec, ParamKind, ParamSpec, Presence, Range,
    Solver, Value,
};
use crate::solvers::gas::Gas;
use crate::units::dims;

/// The `shock.oblique` solver.
pub struct ObliqueShockSolver;

static PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: Text::Borrowed("M1"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Optional,
        range: Range {
            min: Bound::Exclusive(1.0),
            max: Bound::Inclusive(50.0),
        },
        doc: Text::Borrowed("Upstream Mach number (with the gas's sound speed); give M1 or V1."),
    },
    ParamSpec {
        name: Text::Borrowed("V1"),
        kind: ParamKind::Number(&dims::VELOCITY),
        presence: Presence::Optional,
        range: Range {
            min: Bound::Exclusive(0.0),
            max: Bound::Inclusive(12_000.0),
        },
        doc: Text::Borrowed("Upstream speed; give M1 or V1."),
    },
    ParamSpec {
        name: Text::Borrowed("altitude"),
        kind: ParamKind::Number(&dims::LENGTH),
        presence: Presence::Optional,
        range: Range {
            min: Bound::Inclusive(atmosphere::Z_MIN),
            max: Bound::Inclusive(atmosphere::Z_MAX),
        },
        doc: Text::Borrowed(
            "Geometric altitude: upstream p and T from the US 1976 atmosphere; give altitude or p1 and T1.",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("p1"),
        kind: ParamKind::Number(&dims::PRESSURE),
        presence: Presence::Optional,
        range: Range {
            min: Bound::Inclusive(1.0),
            max: Bound::Inclusive(1e7),
        },
        doc: Text::Borrowed("Upstream pressure."),
    },
    ParamSpec {
        name: Text::Borrowed("T1"),
        kind: ParamKind::Number(&dims::TEMPERATURE),
        presence: Presence::Optional,
        range: Range {
            min: Bound::Inclusive(150.0),
            max: Bound::Inclusive(3000.0),
        },
        doc: Text::Borrowed("Upstream temperature."),
    },
    ParamSpec {
        name: Text::Borrowed("theta"),
        kind: ParamKind::Number(&dims::ANGLE),
        presence: Presence::Required,
        range: Range {
            min: Bound::Exclusive(0.0),
            max: Bound::Exclusive(std::f64::consts::FRAC_PI_2),
        },
        doc: Text::Borrowed("Flow deflection (wedge half-angle)."),
    },
    Gas::param(
        Gas::Equilibrium,
        "equilibrium (5-species equilibrium air) or perfect (gamma below, R of air).",
    ),
    ParamSpec {
        name: Text::Borrowed("gamma"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Default(Value::Number(1.4)),
        range: Range {
            min: Bound::Exclusive(1.0),
            max: Bound::Inclusive(2.0),
        },
        doc: Text::Borrowed(
            "Ratio of specific heats of the perfect gas (ignored for equilibrium air).",
        ),
    },
];

crate::outputs! {
    /// The outputs of `shock.oblique`, in results-column order.
    struct Outputs in OUTPUTS {
        beta: OutputSpec {
            name: Text::Borrowed("beta"),
            unit: Text::Borrowed("deg"),
            doc: Text::Borrowed("Shock angle (weak branch)."),
        },
        p2: OutputSpec {
            name: Text::Borrowed("p2"),
            unit: Text::Borrowed("Pa"),
            doc: Text::Borrowed("Pressure behind the shock."),
        },
        T2: OutputSpec {
            name: Text::Borrowed("T2"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Temperature behind the shock."),
        },
        rho2: OutputSpec {
            name: Text::Borrowed("rho2"),
            unit: Text::Borrowed("kg/m^3"),
            doc: Text::Borrowed("Density behind the shock."),
        },
        h2: OutputSpec {
            name: Text::Borrowed("h2"),
            unit: Text::Borrowed("J/kg"),
            doc: Text::Borrowed("Enthalpy behind the shock (zero at 0 K)."),
        },
        u2: OutputSpec {
            name: Text::Borrowed("u2"),
            unit: Text::Borrowed("m/s"),
            doc: Text::Borrowed("Speed behind the shock."),
        },
        M2: OutputSpec {
            name: Text::Borrowed("M2"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Mach number behind the shock (equilibrium sound speed)."),
        },
        theta_max: OutputSpec {
            name: Text::Borrowed("theta_max"),
            unit: Text::Borrowed("deg"),
            doc: Text::Borrowed("Maximum deflection of an attached shock at these upstream conditions."),
        },
        p2_p1: OutputSpec {
            name: Text::Borrowed("p2_p1"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Pressure ratio."),
        },
        rho2_rho1: OutputSpec {
            name: Text::Borrowed("rho2_rho1"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Density ratio."),
        },
        V1_out: OutputSpec {
            name: Text::Borrowed("V1_out"),
            unit: Text::Borrowed("m/s"),
            doc: Text::Borrowed("Upstream speed used."),
        },
        M1_out: OutputSpec {
            name: Text::Borrowed("M1_out"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Upstream Mach number used."),
        },
    }
}

impl Solver for ObliqueShockSolver {
    fn name(&self) -> &'static str {
        "shock.oblique"
    }
    fn title(&self) -> &'static str {
        "Attached plane oblique shock (weak branch) in equilibrium air or a perfect gas, with the maximum deflection"
    }
    fn params(&self) -> &'static [ParamSpec] {
        PARAMS
    }
    fn outputs(&self) -> &'static [OutputSpec] {
        OUTPUTS
    }
    fn groups(&self) -> &'static [Group] {
        &[
            Group::ExactlyOne(&["M1", "V1"]),
            Group::ExactlyOne(&["altitude", "p1"]),
            Group::AllOrNone(&["p1", "T1"]),
        ]
    }
    fn solve(&self, inputs: &Inputs<'_>) -> Result<Outcome, CaseError> {
        let theta = inputs.require("theta")?;
        let (p1, t1) = match (
            inputs.number("altitude"),
            inputs.number("p1"),
            inputs.number("T1"),
        ) {
            (Some(z), None, None) => {
                let a = atmosphere::at(z).map_err(CaseError::of)?;
                (a.p, a.t)
            }
            (None, Some(p), Some(t)) => (p, t),
            _ => {
                return Err(CaseError::new(
                    "give `altitude`, or both `p1` and `T1` (not both ways)",
                ));
            }
        };
        let perfect = Gas::of(inputs, Gas::Equilibrium)? == Gas::Perfect;
        let gamma = inputs.number("gamma").unwrap_or(1.4);
        let eq = EquilibriumAir;
        let pg = PerfectGas::new(gamma, AIR_GAS_CONSTANT, 0.72).map_err(CaseError::of)?;
        let gas: &dyn GasModel = if perfect { &pg } else { &eq };
        let up: GasState = gas.state_pt(p1, t1).map_err(CaseError::of)?;
        let v1 = match (inputs.number("M1"), inputs.number("V1")) {
            (Some(m), None) => m * up.a,
            (None, Some(v)) => v,
            _ => return Err(CaseError::new("give `M1` or `V1` (exactly one)")),
        };
        let m1 = v1 / up.a;
        let (beta, s2, u2, m2, theta_max) = if perfect {
            let s = shock::perfect_oblique(m1, theta, gamma).map_err(CaseError::of)?;
            let st = pg
                .state_pt(p1 * s.ratios.p, t1 * s.ratios.t)
                .map_err(CaseError::of)?;
            (s.beta, st, s.m2 * st.a, s.m2, s.theta_max)
        } else {
            let s = shock::oblique(&eq, &up, v1, theta).map_err(CaseError::of)?;
            let (_, tmax) = shock::max_deflection(&eq, &up, v1).map_err(CaseError::of)?;
            (s.beta, s.state, s.u2, s.m2, tmax)
        };
        let values = Outputs {
            beta: Some(beta),
            p2: Some(s2.p),
            T2: Some(s2.t),
            rho2: Some(s2.rho),
            h2: Some(s2.h),
            u2: Some(u2),
            M2: Some(m2),
            theta_max: Some(theta_max),
            p2_p1: Some(s2.p / up.p),
            rho2_rho1: Some(s2.rho / up.rho),
            V1_out: Some(v1),
            M1_out: Some(m1),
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
    use super::*;
    use crate::solver::Value;

    fn run(values: &[(&str, f64)], gas: usize) -> Result<Outcome, CaseError> {
        let mut v: Vec<Option<Value>> = vec![None; PARAMS.len()];
        for (name, x) in values {
            let i = PARAMS.iter().position(|p| p.name == *name).unwrap();
            v[i] = Some(Value::Number(*x));
        }
        v[6] = Some(Value::Choice(gas));
        ObliqueShockSolver.solve(&Inputs {
            case: "test",
            specs: PARAMS,
            values: &v,
        })
    }

    /// The tangential velocity is continuous across an oblique shock
    /// (Anderson, *Modern Compressible Flow*, Eq. 4.4 with w₁ = w₂):
    /// u₂ cos(β − θ) = V₁ cos β, for both gases; and u₂ = M₂ a₂ is below V₁.
    #[test]
    fn tangential_velocity_is_continuous() {
        let out = |o: &Outcome, name| crate::solver::testing::output(&ObliqueShockSolver, o, name);
        for gas in [0, 1] {
            let theta = 15f64.to_radians();
            let o = run(
                &[("M1", 6.0), ("altitude", 20_000.0), ("theta", theta)],
                gas,
            )
            .unwrap();
            let (beta, u2, v1) = (
                out(&o, "beta").unwrap(),
                out(&o, "u2").unwrap(),
                out(&o, "V1_out").unwrap(),
            );
            let (w2, w1) = (u2 * (beta - theta).cos(), v1 * beta.cos());
            assert!((w2 / w1 - 1.0).abs() < 1e-9, "gas {gas}: {w2} vs {w1}");
            assert!(u2 < v1);
        }
    }

    /// Through the solver interface: the textbook perfect-gas case (M = 3,
    /// θ = 20°: β = 37.76°, p₂/p₁ = 3.771, 3 figures) and detachment as a
    /// case error naming the maximum.
    #[test]
    fn solver_perfect_gas_and_detachment() {
        let o = run(
            &[
                ("M1", 3.0),
                ("altitude", 10_000.0),
                ("theta", 20f64.to_radians()),
            ],
            1,
        )
        .unwrap();
        assert!((o.values[0].unwrap().to_degrees() - 37.76).abs() < 0.05);
        assert!((o.values[8].unwrap() / 3.771 - 1.0).abs() < 1e-3);
        let e = run(
            &[
                ("M1", 3.0),
                ("altitude", 10_000.0),
                ("theta", 40f64.to_radians()),
            ],
            1,
        )
        .unwrap_err();
        assert!(
            e.message.contains("detached") && e.message.contains("34.07"),
            "{}",
            e.message
        );
        let o = run(
            &[
                ("V1", 5334.0),
                ("altitude", 60_000.0),
                ("theta", 50f64.to_radians()),
            ],
            0,
        )
        .unwrap();
        assert!(o.values[7].unwrap().to_degrees() > 55.0);
        assert!(run(&[("V1", 5334.0), ("theta", 0.5)], 0).is_err());
    }
}
