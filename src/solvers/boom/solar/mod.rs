//! `boom.solar` — solar thermal deflection of a thin-walled cylindrical boom,
//! "Solar Deflection of Thin-Walled Cylindrical, Extendible Structures" with
//! its erratum applied (σ, the Stefan–Boltzmann constant, where the printed
//! Eqs. (6), (10), (15) and the example had α). The mathematics lives in
//! [`model`]; this file maps matrix columns to it.
//!
//! Options:
//! * `sigma = codata | handbook_1960s` — σ from
//!   [`constants::STEFAN_BOLTZMANN`] (CODATA 2018, exact) or the 1960s
//!   handbook value [`constants::STEFAN_BOLTZMANN_HANDBOOK_1960S_US`].
//! * `equations = corrected | alpha_throughout | alpha_in_eq15` — the
//!   erratum's corrected equations, or the printed ones as an engineer could
//!   have read them: α_s in place of σ in Eqs. (10) and (15), or only in
//!   Eq. (15) (Eqs. (6)/(10) corrected, (15) missed). The printed equations
//!   are dimensionally inconsistent (α_s is a pure number where σ carries
//!   W/(m² K⁴)); they are evaluated as the paper's reader would have, in the
//!   paper's US customary units — α_s taken as a number of
//!   Btu/(hr ft² °R⁴) — and the result converted to SI. `w_ratio` compares
//!   each reading's tip deflection with the corrected one for the same boom.
//! * `fv_cells = N` — also solve the full nonlinear Eq. (6) on N cells
//!   ([`model::finite_volume`]) and report the linearisation error.
//!
//! The default S = 1361 W/m² is the IAU 2015 Resolution B3 nominal total
//! solar irradiance, which rounds the SORCE/TIM value 1360.8 ± 0.5 W/m² of
//! Kopp & Lean, *Geophys. Res. Lett.* 38, L01706 (2011). The erratum's
//! example used 440 Btu/(hr ft²) ≈ 1388 W/m², a pre-satellite value.

pub mod model;

use crate::physics::constants;
use crate::solver::{
    Bound, CaseError, Inputs, Outcome, OutputSpec, ParamKind, ParamSpec, Presence, Range, Solver,
    Value,
};
use crate::solver::{Choices, Text};
use crate::units::dims;
use model::{Boom, FV_CELLS_MAX, Radiation};
use std::f64::consts::PI;

/// The `boom.solar` solver.
pub struct SolarSolver;

/// Choices of the `sigma` parameter.
pub const SIGMA_CHOICES: &[&str] = &["codata", "handbook_1960s"];
/// Choices of the `equations` parameter.
pub const EQUATION_CHOICES: &[&str] = &["corrected", "alpha_throughout", "alpha_in_eq15"];

/// Nominal total solar irradiance [W/m²] (IAU 2015 Resolution B3; Kopp &
/// Lean 2011 measured 1360.8 ± 0.5 W/m²).
pub const SOLAR_CONSTANT: f64 = 1361.0;

/// Thin-wall model: the wall must be thin against the diameter.
pub const T_OVER_D_MAX: f64 = 0.1;

const fn incl(lo: f64, hi: f64) -> Range {
    Range {
        min: Bound::Inclusive(lo),
        max: Bound::Inclusive(hi),
    }
}
const fn pos_to(hi: f64) -> Range {
    Range {
        min: Bound::Exclusive(0.0),
        max: Bound::Inclusive(hi),
    }
}

static PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: Text::Borrowed("D"),
        kind: ParamKind::Number(&dims::LENGTH),
        presence: Presence::Required,
        range: pos_to(10.0),
        doc: Text::Borrowed("Outer diameter of the tube (R = D/2 in the thin-wall model)."),
    },
    ParamSpec {
        name: Text::Borrowed("t_wall"),
        kind: ParamKind::Number(&dims::LENGTH),
        presence: Presence::Required,
        range: pos_to(0.1),
        doc: Text::Borrowed("Wall thickness; the thin-wall model requires t_wall/D <= 0.1."),
    },
    ParamSpec {
        name: Text::Borrowed("L"),
        kind: ParamKind::Number(&dims::LENGTH),
        presence: Presence::Required,
        range: pos_to(1000.0),
        doc: Text::Borrowed("Cantilever length (root clamped, tip free)."),
    },
    ParamSpec {
        name: Text::Borrowed("k_wall"),
        kind: ParamKind::Number(&dims::CONDUCTIVITY),
        presence: Presence::Required,
        range: pos_to(1.0e4),
        doc: Text::Borrowed("Thermal conductivity of the wall (circumferential conduction)."),
    },
    ParamSpec {
        name: Text::Borrowed("cte"),
        kind: ParamKind::Number(&dims::THERMAL_EXPANSION),
        presence: Presence::Required,
        range: incl(-1.0e-4, 1.0e-4),
        doc: Text::Borrowed("Linear thermal expansion coefficient of the wall."),
    },
    ParamSpec {
        name: Text::Borrowed("alpha_s"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Required,
        range: incl(0.0, 1.0),
        doc: Text::Borrowed("Solar absorptivity of the outer surface."),
    },
    ParamSpec {
        name: Text::Borrowed("eps_o"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Required,
        range: pos_to(1.0),
        doc: Text::Borrowed("Infrared emissivity of the outer surface."),
    },
    ParamSpec {
        name: Text::Borrowed("eps_i"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Required,
        range: incl(0.0, 1.0),
        doc: Text::Borrowed(
            "Infrared emissivity of the inner surface (gray diffuse cavity exchange); 0 ignores internal radiation.",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("S"),
        kind: ParamKind::Number(&dims::HEAT_FLUX),
        presence: Presence::Default(Value::Number(SOLAR_CONSTANT)),
        range: incl(0.0, 1.0e6),
        doc: Text::Borrowed(
            "Solar flux; default 1361 W/m^2, the IAU 2015 B3 nominal solar irradiance (Kopp & Lean 2011: 1360.8 +/- 0.5). The erratum's example used 440 Btu/(hr ft^2).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("sun_angle"),
        kind: ParamKind::Number(&dims::ANGLE),
        presence: Presence::Default(Value::Number(0.5 * PI)),
        range: incl(0.0, PI),
        doc: Text::Borrowed(
            "Angle between the sun line and the boom axis (90 deg = broadside); the normal flux is S sin(sun_angle).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("sigma"),
        kind: ParamKind::Choice(Choices::Static(SIGMA_CHOICES)),
        presence: Presence::Default(Value::choice(SIGMA_CHOICES, "codata")),
        range: Range::ANY,
        doc: Text::Borrowed(
            "Stefan-Boltzmann constant: codata (5.670374419e-8 W/(m^2 K^4), exact; 0.1712295e-8 Btu/(hr ft^2 degR^4)) or handbook_1960s (0.1714e-8 Btu/(hr ft^2 degR^4), 0.1 % higher).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("equations"),
        kind: ParamKind::Choice(Choices::Static(EQUATION_CHOICES)),
        presence: Presence::Default(Value::choice(EQUATION_CHOICES, "corrected")),
        range: Range::ANY,
        doc: Text::Borrowed(
            "corrected (the erratum: sigma in Eqs. 6, 10, 15), or a misreading of the printed text evaluated in its US units: alpha_throughout (alpha_s for sigma in Eqs. 10 and 15) or alpha_in_eq15 (only Eq. 15 uncorrected).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("fv_cells"),
        kind: ParamKind::Integer,
        presence: Presence::Optional,
        range: incl(8.0, FV_CELLS_MAX as f64),
        doc: Text::Borrowed(
            "If given: also solve the full nonlinear circumferential balance (T^4 exact, cavity exchange integrated) on this many cells and report the *_fv outputs (corrected equations only).",
        ),
    },
];

crate::outputs! {
    /// The outputs of `boom.solar`, in results-column order.
    struct Outputs in OUTPUTS {
        T_av: OutputSpec {
            name: Text::Borrowed("T_av"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Mean wall temperature from eps_o sigma T_av^4 = alpha_s S sin(sun_angle)/pi (Eq. 10)."),
        },
        T_av_R: OutputSpec {
            name: Text::Borrowed("T_av_R"),
            unit: Text::Borrowed("degR"),
            doc: Text::Borrowed("T_av in the erratum's unit, degrees Rankine."),
        },
        sigma_Tav4: OutputSpec {
            name: Text::Borrowed("sigma_Tav4"),
            unit: Text::Borrowed("W/m^2"),
            doc: Text::Borrowed("sigma T_av^4 (with a misreading: the constant it puts in Eq. 10 times T_av^4)."),
        },
        sigma_Tav4_US: OutputSpec {
            name: Text::Borrowed("sigma_Tav4_US"),
            unit: Text::Borrowed("Btu/(hr ft^2)"),
            doc: Text::Borrowed("sigma_Tav4 in the erratum's units (corrected example: 233.43)."),
        },
        sigma_Tav3: OutputSpec {
            name: Text::Borrowed("sigma_Tav3"),
            unit: Text::Borrowed("W/(m^2 K)"),
            doc: Text::Borrowed("sigma T_av^3 (with a misreading: the constant it puts in Eq. 15 times T_av^3)."),
        },
        sigma_Tav3_US: OutputSpec {
            name: Text::Borrowed("sigma_Tav3_US"),
            unit: Text::Borrowed("Btu/(hr ft^2 degR)"),
            doc: Text::Borrowed("sigma_Tav3 in the erratum's units (corrected example: 0.384)."),
        },
        h_cond: OutputSpec {
            name: Text::Borrowed("h_cond"),
            unit: Text::Borrowed("W/(m^2 K)"),
            doc: Text::Borrowed("Circumferential conductance k t/R^2 in Eq. 15."),
        },
        h_rad: OutputSpec {
            name: Text::Borrowed("h_rad"),
            unit: Text::Borrowed("W/(m^2 K)"),
            doc: Text::Borrowed("Outer radiation term 4 eps_o sigma T_av^3 in Eq. 15."),
        },
        h_cav: OutputSpec {
            name: Text::Borrowed("h_cav"),
            unit: Text::Borrowed("W/(m^2 K)"),
            doc: Text::Borrowed("Cavity exchange term [4 eps_i/(4 - eps_i)] 4 sigma T_av^3 in Eq. 15."),
        },
        T1: OutputSpec {
            name: Text::Borrowed("T1"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("First-harmonic amplitude of the wall temperature, T = T_av + T1 cos(phi) + ... (Eq. 15)."),
        },
        dT: OutputSpec {
            name: Text::Borrowed("dT"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Diametral temperature difference 2 T1 (sunlit minus shaded generator)."),
        },
        curvature: OutputSpec {
            name: Text::Borrowed("curvature"),
            unit: Text::Borrowed("1/m"),
            doc: Text::Borrowed("Thermal curvature cte T1/R = cte dT/D; the boom bows away from the sun."),
        },
        tip_deflection: OutputSpec {
            name: Text::Borrowed("tip_deflection"),
            unit: Text::Borrowed("m"),
            doc: Text::Borrowed("Tip deflection curvature L^2/2 (small rotation)."),
        },
        tip_deflection_arc: OutputSpec {
            name: Text::Borrowed("tip_deflection_arc"),
            unit: Text::Borrowed("m"),
            doc: Text::Borrowed("Tip deflection of the exact circular arc, (1 - cos(curvature L))/curvature."),
        },
        tip_slope: OutputSpec {
            name: Text::Borrowed("tip_slope"),
            unit: Text::Borrowed("deg"),
            doc: Text::Borrowed("Tip slope curvature L."),
        },
        w_ratio: OutputSpec {
            name: Text::Borrowed("w_ratio"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Tip deflection with the selected equations over that of the corrected equations, same boom (1 when corrected)."),
        },
        T_av_fv: OutputSpec {
            name: Text::Borrowed("T_av_fv"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Circumferential mean temperature of the nonlinear finite-volume solution (with fv_cells)."),
        },
        T_min_fv: OutputSpec {
            name: Text::Borrowed("T_min_fv"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Coldest cell of the finite-volume solution (with fv_cells)."),
        },
        T_max_fv: OutputSpec {
            name: Text::Borrowed("T_max_fv"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("Hottest cell of the finite-volume solution (with fv_cells)."),
        },
        T1_fv: OutputSpec {
            name: Text::Borrowed("T1_fv"),
            unit: Text::Borrowed("K"),
            doc: Text::Borrowed("First harmonic of the finite-volume solution, the part that bends the tube (with fv_cells)."),
        },
        tip_deflection_fv: OutputSpec {
            name: Text::Borrowed("tip_deflection_fv"),
            unit: Text::Borrowed("m"),
            doc: Text::Borrowed("Small-rotation tip deflection from T1_fv (with fv_cells)."),
        },
        linearisation_err: OutputSpec {
            name: Text::Borrowed("linearisation_err"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("(T1 - T1_fv)/T1_fv: error of the closed form against the nonlinear solution (with fv_cells)."),
        },
    }
}

/// The SI value of one Btu/(hr ft² °R⁴): what a pure number in the printed
/// (α-for-σ) equations means when evaluated in the paper's units.
fn misread_unit() -> f64 {
    constants::BTU_PER_HR_FT2_R4
}

/// The constants of Eqs. (10) and (15) for a reading of the text.
pub fn radiation(equations: &str, sigma: f64, alpha_s: f64) -> Radiation {
    let alpha = alpha_s * misread_unit();
    match equations {
        "alpha_throughout" => Radiation {
            mean: alpha,
            harmonic: alpha,
        },
        "alpha_in_eq15" => Radiation {
            mean: sigma,
            harmonic: alpha,
        },
        _ => Radiation::corrected(sigma),
    }
}

/// σ for the `sigma` choice.
pub fn sigma_value(choice: &str) -> f64 {
    match choice {
        "handbook_1960s" => constants::STEFAN_BOLTZMANN_HANDBOOK_1960S,
        _ => constants::STEFAN_BOLTZMANN,
    }
}

impl Solver for SolarSolver {
    fn name(&self) -> &'static str {
        "boom.solar"
    }
    fn title(&self) -> &'static str {
        "Solar thermal deflection of a thin-walled tube, Eqs. (6), (10), (15) with the erratum's sigma; optional nonlinear finite-volume check"
    }
    fn params(&self) -> &'static [ParamSpec] {
        PARAMS
    }
    fn outputs(&self) -> &'static [OutputSpec] {
        OUTPUTS
    }
    fn temperature_differences(&self) -> &'static [&'static str] {
        &["dT"]
    }
    fn solve(&self, inputs: &Inputs<'_>) -> Result<Outcome, CaseError> {
        let num = |name: &str| inputs.require(name);
        let b = Boom {
            d: num("D")?,
            t_wall: num("t_wall")?,
            length: num("L")?,
            k_wall: num("k_wall")?,
            cte: num("cte")?,
            alpha_s: num("alpha_s")?,
            eps_o: num("eps_o")?,
            eps_i: num("eps_i")?,
            s: num("S")?,
            sun_angle: num("sun_angle")?,
        };
        // The declared ranges are checked by the matrix layer; the solver
        // re-checks what it divides by, and the thin-wall condition.
        for (name, v) in [
            ("D", b.d),
            ("t_wall", b.t_wall),
            ("k_wall", b.k_wall),
            ("eps_o", b.eps_o),
        ] {
            if v.is_nan() || v <= 0.0 {
                return Err(CaseError::new(format!("`{name}` must be > 0 (got {v})")));
            }
        }
        if !(0.0..=1.0).contains(&b.eps_i) || !(0.0..=1.0).contains(&b.alpha_s) {
            return Err(CaseError::new("`alpha_s` and `eps_i` must lie in [0, 1]"));
        }
        if b.t_wall > T_OVER_D_MAX * b.d {
            return Err(CaseError::new(format!(
                "t_wall/D = {:.3} exceeds {T_OVER_D_MAX}: the thin-wall model does not apply",
                b.t_wall / b.d
            )));
        }
        let sigma = sigma_value(inputs.choice("sigma").unwrap_or("codata"));
        let equations = inputs.choice("equations").unwrap_or("corrected");
        let cf = model::closed_form(&b, radiation(equations, sigma, b.alpha_s));
        let corrected = model::closed_form(&b, Radiation::corrected(sigma));
        let w_ratio = if corrected.bending.tip_deflection == 0.0 {
            None
        } else {
            Some(cf.bending.tip_deflection / corrected.bending.tip_deflection)
        };

        let fv = match inputs.integer("fv_cells") {
            Some(n) if equations == "corrected" => {
                let n = usize::try_from(n)
                    .map_err(|_| CaseError::new(format!("`fv_cells` = {n} must be positive")))?;
                Some(
                    model::finite_volume(&b, sigma, n)
                        .map_err(|e| CaseError::new(e.to_string()))?,
                )
            }
            _ => None,
        };
        let (fv_mean, fv_min, fv_max, fv_t1, fv_w, lin_err) = match &fv {
            Some(s) => (
                Some(s.t_mean),
                Some(s.t_min),
                Some(s.t_max),
                Some(s.t1),
                Some(model::bending(&b, s.t1).tip_deflection),
                (s.t1 != 0.0).then(|| (cf.t1 - s.t1) / s.t1),
            ),
            None => (None, None, None, None, None, None),
        };

        let values = Outputs {
            T_av: Some(cf.t_av),
            T_av_R: Some(cf.t_av),
            sigma_Tav4: Some(cf.x_tav4),
            sigma_Tav4_US: Some(cf.x_tav4),
            sigma_Tav3: Some(cf.x_tav3),
            sigma_Tav3_US: Some(cf.x_tav3),
            h_cond: Some(cf.h_cond),
            h_rad: Some(cf.h_rad),
            h_cav: Some(cf.h_cav),
            T1: Some(cf.t1),
            dT: Some(2.0 * cf.t1),
            curvature: Some(cf.bending.curvature),
            tip_deflection: Some(cf.bending.tip_deflection),
            tip_deflection_arc: Some(cf.bending.tip_deflection_arc),
            tip_slope: Some(cf.bending.tip_slope),
            w_ratio,
            T_av_fv: fv_mean,
            T_min_fv: fv_min,
            T_max_fv: fv_max,
            T1_fv: fv_t1,
            tip_deflection_fv: fv_w,
            linearisation_err: lin_err,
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
    use crate::units::{conversion, parse};

    fn run(pairs: &[(&str, Value)]) -> Result<Outcome, CaseError> {
        crate::solver::testing::solve_named(&SolarSolver, pairs)
    }

    fn out(o: &Outcome, name: &str) -> Option<f64> {
        crate::solver::testing::output(&SolarSolver, o, name)
    }

    /// Display value of an output (as the report shows it).
    fn shown(o: &Outcome, name: &str) -> f64 {
        let spec = OUTPUTS.iter().find(|s| s.name == name).unwrap();
        let (_, c) = parse(&spec.unit).unwrap();
        c.from_si(out(o, name).unwrap())
    }

    fn n(v: f64) -> Value {
        Value::Number(v)
    }

    /// The erratum's example boom: 0.5-in tube, α_s = 0.5, ε_o = 0.3, S = 440
    /// Btu/(hr ft²), beryllium copper.
    fn erratum(extra: &[(&'static str, Value)]) -> Result<Outcome, CaseError> {
        let inch = |x| conversion("in", &dims::LENGTH).unwrap().to_si(x);
        let s = conversion("Btu/(hr ft^2)", &dims::HEAT_FLUX)
            .unwrap()
            .to_si(440.0);
        let mut p = vec![
            ("D", n(inch(0.5))),
            ("t_wall", n(inch(0.002))),
            ("L", n(10.0)),
            ("k_wall", n(107.0)),
            ("cte", n(17.8e-6)),
            ("alpha_s", n(0.5)),
            ("eps_o", n(0.3)),
            ("eps_i", n(0.3)),
            ("S", n(s)),
        ];
        p.extend_from_slice(extra);
        run(&p)
    }

    #[test]
    fn schema_is_consistent() {
        let mut names: Vec<_> = PARAMS.iter().map(|p| &*p.name).collect();
        names.extend(OUTPUTS.iter().map(|o| &*o.name));
        let k = names.len();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), k);
        for o in OUTPUTS {
            assert!(parse(&o.unit).is_ok(), "{}", o.unit);
        }
    }

    #[test]
    fn erratum_example_in_us_units_both_sigmas() {
        for (c, t_r) in [(0, 607.64), (1, 607.48)] {
            let o = erratum(&[("sigma", Value::Choice(c))]).unwrap();
            assert!((shown(&o, "sigma_Tav4_US") - 233.43).abs() < 0.005);
            assert!((shown(&o, "sigma_Tav3_US") - 0.384).abs() < 0.0005);
            assert!(
                (shown(&o, "T_av_R") - t_r).abs() < 0.01,
                "{}",
                shown(&o, "T_av_R")
            );
            assert_eq!(out(&o, "w_ratio"), Some(1.0));
        }
    }

    /// The misreadings, worked by hand in the paper's units (°R, Btu, hr, ft):
    /// α throughout: ε_o α_s T⁴ = α_s S/π → T_av = (S/(π ε_o))^¼ = 4.65 "°R",
    /// and 4 ε_o α_s T_av³ becomes the radiation term; α in Eq. (15) only:
    /// 4 ε_o α_s (607.64 °R)³ ≈ 1.3e8 Btu/(hr ft² °R) swamps conduction, so
    /// T1 all but vanishes.
    #[test]
    fn misreadings_against_hand_values() {
        let htc = conversion("Btu/(hr ft^2 degR)", &dims::HEAT_TRANSFER_COEFFICIENT).unwrap();
        let o = erratum(&[("equations", Value::Choice(1))]).unwrap();
        let t_av_r = (440.0 / (PI * 0.3_f64)).powf(0.25);
        assert!((shown(&o, "T_av_R") / t_av_r - 1.0).abs() < 1e-12);
        // αT⁴ = 233.43 is the same number: the mean balance fixes X·T⁴.
        assert!((shown(&o, "sigma_Tav4_US") - 233.43).abs() < 0.005);
        assert!((shown(&o, "sigma_Tav3_US") / (0.5 * t_av_r.powi(3)) - 1.0).abs() < 1e-12);
        let h_rad_us = 4.0 * 0.3 * 0.5 * t_av_r.powi(3);
        assert!((htc.from_si(out(&o, "h_rad").unwrap()) / h_rad_us - 1.0).abs() < 1e-12);
        let w = out(&o, "w_ratio").unwrap();
        assert!(w > 0.0 && w < 1.0, "{w}");

        let o15 = erratum(&[("equations", Value::Choice(2))]).unwrap();
        assert!((shown(&o15, "T_av_R") - 607.64).abs() < 0.01);
        let h15 = htc.from_si(out(&o15, "h_rad").unwrap());
        assert!((h15 / (4.0 * 0.3 * 0.5 * 607.6356_f64.powi(3)) - 1.0).abs() < 1e-5);
        assert!(out(&o15, "w_ratio").unwrap() < 1e-5);
    }

    #[test]
    fn finite_volume_outputs() {
        let o = erratum(&[("fv_cells", Value::Integer(128))]).unwrap();
        let e = out(&o, "linearisation_err").unwrap();
        assert!(e.abs() < 1e-3, "{e}");
        assert!(out(&o, "T_min_fv").unwrap() < out(&o, "T_max_fv").unwrap());
        // Not for the misreadings (dimensionally inconsistent equations).
        let o = erratum(&[
            ("fv_cells", Value::Integer(128)),
            ("equations", Value::Choice(1)),
        ])
        .unwrap();
        assert!(out(&o, "T1_fv").is_none());
    }

    #[test]
    fn defaults_and_errors() {
        // Default S and broadside sun: T_av from 1361 W/m².
        let o = run(&[
            ("D", n(0.0127)),
            ("t_wall", n(5.08e-5)),
            ("L", n(10.0)),
            ("k_wall", n(16.2)),
            ("cte", n(17.3e-6)),
            ("alpha_s", n(0.5)),
            ("eps_o", n(0.3)),
            ("eps_i", n(0.0)),
        ])
        .unwrap();
        let t = out(&o, "T_av").unwrap();
        let expect = (0.5 * 1361.0 / (PI * 0.3 * constants::STEFAN_BOLTZMANN)).powf(0.25);
        assert!((t / expect - 1.0).abs() < 1e-14);
        assert!(out(&o, "tip_deflection").unwrap() > 0.0);
        // Thin-wall violation and missing values are case errors.
        let e = run(&[
            ("D", n(0.01)),
            ("t_wall", n(0.002)),
            ("L", n(1.0)),
            ("k_wall", n(16.2)),
            ("cte", n(17.3e-6)),
            ("alpha_s", n(0.5)),
            ("eps_o", n(0.3)),
            ("eps_i", n(0.0)),
        ])
        .unwrap_err();
        assert!(e.message.contains("thin-wall"), "{e}");
        assert!(run(&[("D", n(0.01))]).is_err());
        // No sun: no bending, w_ratio undefined.
        let o = erratum(&[("sun_angle", n(0.0))]).unwrap();
        assert_eq!(out(&o, "tip_deflection"), Some(0.0));
        assert_eq!(out(&o, "w_ratio"), None);
    }
}
