//! `atmosphere.us1976` — the US Standard Atmosphere 1976 (0–86 km) as a
//! solver, so a matrix can tabulate it. The model is [`crate::physics::atmosphere`]
//! (NOAA/NASA/USAF, *U.S. Standard Atmosphere, 1976*), verified there against
//! the standard's published values.

use crate::physics::atmosphere;
use crate::solver::Text;
use crate::solver::{
    Bound, CaseError, Inputs, Outcome, OutputSpec, ParamKind, ParamSpec, Presence, Range, Solver,
};
use crate::units::dims;

/// The `atmosphere.us1976` solver.
pub struct Us1976Solver;

static PARAMS: &[ParamSpec] = &[ParamSpec {
    name: Text::Borrowed("altitude"),
    kind: ParamKind::Number(&dims::LENGTH),
    presence: Presence::Required,
    range: Range {
        min: Bound::Inclusive(atmosphere::Z_MIN),
        max: Bound::Inclusive(atmosphere::Z_MAX),
    },
    doc: Text::Borrowed(
        "Geometric altitude above sea level (the model stops at 86 km; above is an error).",
    ),
}];

crate::outputs! {
    /// The outputs of `atmosphere.us1976`, in results-column order.
    struct Outputs in OUTPUTS {
        H: OutputSpec {
            name: Text::Borrowed("H"),
            unit: Text::Borrowed("m"),
            doc: Text::Borrowed("Geopotential altitude r0 z/(r0 + z), r0 = 6356.766 km."),
        },
        T: OutputSpec {
            name: Text::Borrowed("T"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Temperature (molecular-scale; equal to the kinetic temperature below 80 km, within 0.05 % up to 86 km)."),
        },
        p: OutputSpec {
            name: Text::Borrowed("p"),
            unit: Text::Borrowed("Pa"),
            doc: Text::Borrowed("Pressure."),
        },
        rho: OutputSpec {
            name: Text::Borrowed("rho"),
            unit: Text::Borrowed("kg/m^3"),
            doc: Text::Borrowed("Density."),
        },
        a: OutputSpec {
            name: Text::Borrowed("a"),
            unit: Text::Borrowed("m/s"),
            doc: Text::Borrowed("Speed of sound sqrt(1.4 R T)."),
        },
        mu: OutputSpec {
            name: Text::Borrowed("mu"),
            unit: Text::Borrowed("Pa s"),
            doc: Text::Borrowed("Dynamic viscosity (Sutherland: 1.458e-6 T^1.5/(T + 110.4))."),
        },
    }
}

impl Solver for Us1976Solver {
    fn name(&self) -> &'static str {
        "atmosphere.us1976"
    }
    fn title(&self) -> &'static str {
        "US Standard Atmosphere 1976, 0-86 km geometric altitude: temperature, pressure, density, speed of sound, viscosity"
    }
    fn params(&self) -> &'static [ParamSpec] {
        PARAMS
    }
    fn outputs(&self) -> &'static [OutputSpec] {
        OUTPUTS
    }
    fn solve(&self, inputs: &Inputs<'_>) -> Result<Outcome, CaseError> {
        let z = inputs.require("altitude")?;
        let s = atmosphere::at(z).map_err(CaseError::of)?;
        Ok(Outcome {
            values: Outputs {
                H: Some(s.h),
                T: Some(s.t),
                p: Some(s.p),
                rho: Some(s.rho),
                a: Some(s.a),
                mu: Some(s.mu),
            }
            .values(),
            series: Vec::new(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solver::Value;

    /// The solver reports what the model computes, and the 50 km check value.
    #[test]
    fn maps_the_model() {
        let values = [Some(Value::Number(50_000.0))];
        let o = Us1976Solver
            .solve(&Inputs {
                case: "test",
                specs: PARAMS,
                values: &values,
            })
            .unwrap();
        assert_eq!(o.values.len(), OUTPUTS.len());
        let rho = crate::solver::testing::output(&Us1976Solver, &o, "rho").unwrap();
        assert!((rho / 1.0269e-3 - 1.0).abs() < 1e-4);
        let values = [Some(Value::Number(86_001.0))];
        let e = Us1976Solver
            .solve(&Inputs {
                case: "test",
                specs: PARAMS,
                values: &values,
            })
            .unwrap_err();
        assert!(e.message.contains("86 km"), "{e}");
    }
}
