//! `parachute.two_body` — the full nonlinear two-body Eq. (1) of "Effect of
//! Suspension Line Elasticity on Parachute Loads", integrated numerically with
//! density from the US Standard Atmosphere 1976: the Note's Fig. 3 (force
//! histories at two altitudes, same q_s) and its altitude damping effect. The
//! mathematics lives in [`model`]; this file maps matrix
//! columns to it.
//!
//! Verification (see the model's tests): (a) the infinite-mass,
//! constant-velocity limit reproduces `parachute.linear`'s closed form to
//! ≤ 1e-6; (b) the drag impulse equals the momentum lost (and equals an
//! independent quadrature of the drag over the dense force history);
//! (c) convergence as the tolerance tightens; (d) the measured logarithmic
//! decrement agrees with the prediction linearised about the post-inflation
//! equilibrium within 0.5 % where damping is light.

pub mod model;

use super::linear::model as linear_model;
use crate::physics::atmosphere;
use crate::solver::Text;
use crate::solver::{
    Bound, CaseError, Group, Inputs, Outcome, OutputSpec, ParamKind, ParamSpec, Presence, Range,
    Series, Solver, Value,
};
use crate::units::dims;
use model::Params;
use std::f64::consts::FRAC_PI_2;

/// The `parachute.two_body` solver.
pub struct TwoBodySolver;

/// Default end of the integration: full inflation plus this many periods.
pub const DEFAULT_CYCLES_AFTER_INFLATION: f64 = 8.0;
/// Force-history points per natural period, and the bounds on the total.
const SAMPLES_PER_PERIOD: f64 = 40.0;
const SAMPLES_MIN: usize = 200;
const SAMPLES_MAX: usize = 4000;

/// Force-history points for an integration over `[0, t_end]` of a system of
/// natural period `period`: 40 per period, at least 200, at most 4000.
pub fn default_samples(t_end: f64, period: f64) -> usize {
    ((SAMPLES_PER_PERIOD * t_end / period).ceil() as usize).clamp(SAMPLES_MIN, SAMPLES_MAX)
}

static PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: Text::Borrowed("altitude"),
        kind: ParamKind::Number(&dims::LENGTH),
        presence: Presence::Optional,
        range: Range {
            min: Bound::Inclusive(atmosphere::Z_MIN),
            max: Bound::Inclusive(atmosphere::Z_MAX),
        },
        doc: Text::Borrowed(
            "Deployment altitude (geometric); density from the US Standard Atmosphere 1976. Give this or `rho`.",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("rho"),
        kind: ParamKind::Number(&dims::DENSITY),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Air density, held constant (instead of `altitude`)."),
    },
    ParamSpec {
        name: Text::Borrowed("q"),
        kind: ParamKind::Number(&dims::PRESSURE),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Dynamic pressure at snatch, q_s = rho V_s^2/2. Give this or `V_s`."),
    },
    ParamSpec {
        name: Text::Borrowed("V_s"),
        kind: ParamKind::Number(&dims::VELOCITY),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Velocity of both bodies at snatch (instead of `q`)."),
    },
    ParamSpec {
        name: Text::Borrowed("m1"),
        kind: ParamKind::Number(&dims::MASS),
        presence: Presence::Required,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Parachute mass."),
    },
    ParamSpec {
        name: Text::Borrowed("m2"),
        kind: ParamKind::Number(&dims::MASS),
        presence: Presence::Required,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Payload mass."),
    },
    ParamSpec {
        name: Text::Borrowed("k"),
        kind: ParamKind::Number(&dims::SPRING_RATE),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed(
            "Suspension-line spring constant. Give exactly one of `k`, `T`, `tf_T`.",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("T"),
        kind: ParamKind::Number(&dims::TIME),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Natural period 2 pi/omega, omega^2 = k/m1 + k/m2 (instead of `k`)."),
    },
    ParamSpec {
        name: Text::Borrowed("tf_T"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Filling time over natural period, t_f/T (instead of `k`)."),
    },
    ParamSpec {
        name: Text::Borrowed("CdS"),
        kind: ParamKind::Number(&dims::AREA),
        presence: Presence::Required,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Drag area at steady full inflation, C_DS_o."),
    },
    ParamSpec {
        name: Text::Borrowed("t_f"),
        kind: ParamKind::Number(&dims::TIME),
        presence: Presence::Required,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Filling time, snatch to full inflation."),
    },
    ParamSpec {
        name: Text::Borrowed("n"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Required,
        range: Range {
            min: Bound::Exclusive(0.0),
            max: Bound::Inclusive(10.0),
        },
        doc: Text::Borrowed("Drag-area growth exponent, C_DS/C_DS_o = (t/t_f)^n during inflation."),
    },
    ParamSpec {
        name: Text::Borrowed("t_end_tf"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Optional,
        range: Range {
            min: Bound::Exclusive(1.0),
            max: Bound::Inclusive(1e4),
        },
        doc: Text::Borrowed(
            "End of the integration over filling time, t_end/t_f; empty: full inflation plus 8 natural periods (at most 2000 periods are integrated).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("gamma"),
        kind: ParamKind::Number(&dims::ANGLE),
        presence: Presence::Optional,
        range: Range {
            min: Bound::Inclusive(-FRAC_PI_2),
            max: Bound::Inclusive(FRAC_PI_2),
        },
        doc: Text::Borrowed(
            "Flight-path angle (positive climbing, -90 deg straight down); when given, gravity's along-path component -g0 sin(gamma) acts on both bodies. Empty: gravity neglected, as in the Note.",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("slack"),
        kind: ParamKind::Bool,
        presence: Presence::Default(Value::Bool(false)),
        range: Range::ANY,
        doc: Text::Borrowed(
            "A line that carries no compression (force k max(xi, 0)); off: a linear spring both ways, as in the Note.",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("rtol"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Default(Value::Number(1e-9)),
        range: Range {
            min: Bound::Inclusive(1e-13),
            max: Bound::Inclusive(1e-3),
        },
        doc: Text::Borrowed("Relative tolerance of the Dormand-Prince integration."),
    },
];

crate::outputs! {
    /// The outputs of `parachute.two_body`, in results-column order.
    struct Outputs in OUTPUTS {
        E_max: OutputSpec {
            name: Text::Borrowed("E_max"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Peak payload (line) force over q_s CdS_o, max over [0, t_end]."),
        },
        t_max_tf: OutputSpec {
            name: Text::Borrowed("t_max_tf"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Time of the peak over filling time."),
        },
        M_linear: OutputSpec {
            name: Text::Borrowed("M_linear"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("parachute.linear's M (infinite mass, constant q) for the same n and t_f/T (when 1e-6 <= t_f/T <= 1e4)."),
        },
        log_decrement: OutputSpec {
            name: Text::Borrowed("log_decrement"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Measured logarithmic decrement per period of the load oscillation after full inflation, from successive peak-to-trough heights (empty when there are too few extrema, or the line went slack)."),
        },
        zeta_linear: OutputSpec {
            name: Text::Borrowed("zeta_linear"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Linearised damping ratio about the post-inflation equilibrium (roots of s^3 + b s^2 + omega^2 s + b k/m2, b = rho CdS_o V/m1 with V the centre-of-mass velocity at full inflation; about rho V CdS_o/(2 m1 omega))."),
        },
        log_decrement_linear: OutputSpec {
            name: Text::Borrowed("log_decrement_linear"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("The logarithmic decrement the linearisation predicts, 2 pi sigma/omega_d (empty when zeta_linear >= 1)."),
        },
        extrema_after_tf: OutputSpec {
            name: Text::Borrowed("extrema_after_tf"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Number of local extrema (peaks and troughs) of E after full inflation up to t_end; an oscillation that has died into the slow drift of the mean load leaves none."),
        },
        V_end: OutputSpec {
            name: Text::Borrowed("V_end"),
            unit: Text::Borrowed("m/s"),
            doc: Text::Borrowed("Payload velocity at t_end."),
        },
        E_end: OutputSpec {
            name: Text::Borrowed("E_end"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("E at t_end (steady value (m2/(m1+m2)) q/q_s)."),
        },
        F_max: OutputSpec {
            name: Text::Borrowed("F_max"),
            unit: Text::Borrowed("N"),
            doc: Text::Borrowed("Peak payload force, E_max q_s CdS_o."),
        },
        rho_s: OutputSpec {
            name: Text::Borrowed("rho_s"),
            unit: Text::Borrowed("kg/m^3"),
            doc: Text::Borrowed("Air density used (from the altitude, or as given)."),
        },
        V_snatch: OutputSpec {
            name: Text::Borrowed("V_snatch"),
            unit: Text::Borrowed("m/s"),
            doc: Text::Borrowed("Snatch velocity sqrt(2 q_s/rho)."),
        },
        Mach_s: OutputSpec {
            name: Text::Borrowed("Mach_s"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Snatch Mach number (when the altitude is given); the model has no compressibility effects."),
        },
        T_period: OutputSpec {
            name: Text::Borrowed("T_period"),
            unit: Text::Borrowed("s"),
            doc: Text::Borrowed("Natural period 2 pi/omega."),
        },
        tf_over_T: OutputSpec {
            name: Text::Borrowed("tf_over_T"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("t_f/T."),
        },
    }
}

/// Exactly one of the named optional numbers.
fn one_of<'a>(inputs: &Inputs<'_>, names: &[&'a str]) -> Result<(&'a str, f64), CaseError> {
    let given: Vec<(&str, f64)> = names
        .iter()
        .filter_map(|n| inputs.number(n).map(|v| (*n, v)))
        .collect();
    let list = names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ");
    match given.as_slice() {
        [one] if one.1.is_finite() => Ok(*one),
        [one] => Err(CaseError::new(format!(
            "`{}` must be a finite number (got {})",
            one.0, one.1
        ))),
        [] => Err(CaseError::new(format!("give one of {list}"))),
        _ => Err(CaseError::new(format!("give only one of {list}"))),
    }
}

impl Solver for TwoBodySolver {
    fn name(&self) -> &'static str {
        "parachute.two_body"
    }
    fn title(&self) -> &'static str {
        "Two-body parachute-payload dynamics, Eq. (1) integrated (Dormand-Prince 8(5,3)) with the 1976 standard atmosphere: opening load, Fig. 3 force histories, damping of the load oscillation"
    }
    fn params(&self) -> &'static [ParamSpec] {
        PARAMS
    }
    fn outputs(&self) -> &'static [OutputSpec] {
        OUTPUTS
    }
    fn groups(&self) -> &'static [Group] {
        &[
            Group::ExactlyOne(&["altitude", "rho"]),
            Group::ExactlyOne(&["q", "V_s"]),
            Group::ExactlyOne(&["k", "T", "tf_T"]),
        ]
    }
    fn series(&self) -> &[Text] {
        const SERIES: &[Text] = &[Text::Borrowed("E_history")];
        SERIES
    }
    fn solve(&self, inputs: &Inputs<'_>) -> Result<Outcome, CaseError> {
        let m1 = inputs.require("m1")?;
        let m2 = inputs.require("m2")?;
        let cds = inputs.require("CdS")?;
        let t_f = inputs.require("t_f")?;
        let n = inputs.require("n")?;
        let (which, v) = one_of(inputs, &["altitude", "rho"])?;
        let (rho, sound) = if which == "altitude" {
            let s = atmosphere::at(v).map_err(|e| CaseError::new(e.to_string()))?;
            (s.rho, Some(s.a))
        } else {
            (v, None)
        };
        let (which, v) = one_of(inputs, &["q", "V_s"])?;
        let v_s = if which == "q" {
            (2.0 * v / rho).sqrt()
        } else {
            v
        };
        // ω² = k/m1 + k/m2 ⇒ k = ω² m1 m2/(m1 + m2).
        let (which, v) = one_of(inputs, &["k", "T", "tf_T"])?;
        let k_of_period = |period: f64| {
            let w = std::f64::consts::TAU / period;
            w * w * m1 * m2 / (m1 + m2)
        };
        let k = match which {
            "k" => v,
            "T" => k_of_period(v),
            _ => k_of_period(t_f / v),
        };
        let gamma = inputs.number("gamma");
        let slack = inputs.boolean("slack").unwrap_or(false);
        let rtol = inputs.number("rtol").unwrap_or(1e-9);
        let mut p = Params {
            rho,
            v_s,
            m1,
            m2,
            k,
            cds,
            t_f,
            n,
            t_end: 0.0,
            gamma,
            slack,
            rtol,
            samples: 0,
        };
        let period = p.period();
        p.t_end = match inputs.number("t_end_tf") {
            Some(x) => x * t_f,
            None => t_f + DEFAULT_CYCLES_AFTER_INFLATION * period,
        };
        p.samples = default_samples(p.t_end, period);
        let sol = model::solve(&p).map_err(CaseError::of)?;
        let tf_t = t_f / period;
        let m_linear = if (linear_model::TF_T_MIN..=linear_model::TF_T_MAX).contains(&tf_t) {
            linear_model::amplification(n, tf_t).ok().map(|pk| pk.m)
        } else {
            None
        };
        let q_s = p.q_s();
        let values = Outputs {
            E_max: Some(sol.e_max),
            t_max_tf: Some(sol.t_max / t_f),
            M_linear: m_linear,
            log_decrement: sol.log_decrement,
            zeta_linear: Some(sol.damping.zeta),
            log_decrement_linear: sol.damping.log_decrement,
            extrema_after_tf: Some(sol.extrema_after_tf as f64),
            V_end: Some(sol.v2_end),
            E_end: Some(sol.e_end),
            F_max: Some(sol.e_max * q_s * cds),
            rho_s: Some(rho),
            V_snatch: Some(v_s),
            Mach_s: sound.map(|a| v_s / a),
            T_period: Some(period),
            tf_over_T: Some(tf_t),
        }
        .values();
        Ok(Outcome {
            values,
            series: vec![Series {
                name: Text::Borrowed("E_history"),
                x_label: Text::Borrowed("t/t_f"),
                y_label: Text::Borrowed("E = payload force/(q_s CdS_o)"),
                points: sol.history,
            }],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(pairs: &[(&str, f64)]) -> Result<Outcome, CaseError> {
        let pairs: Vec<(&str, Value)> = pairs
            .iter()
            .map(|(n, v)| {
                let bool_param = PARAMS
                    .iter()
                    .any(|p| p.name == *n && matches!(&p.kind, ParamKind::Bool));
                (
                    *n,
                    if bool_param {
                        Value::Bool(*v != 0.0)
                    } else {
                        Value::Number(*v)
                    },
                )
            })
            .collect();
        crate::solver::testing::solve_named(&TwoBodySolver, &pairs)
    }

    fn out(o: &Outcome, name: &str) -> Option<f64> {
        crate::solver::testing::output(&TwoBodySolver, o, name)
    }

    const BASE: [(&str, f64); 7] = [
        ("m1", 2.0),
        ("m2", 500.0),
        ("k", 7000.0),
        ("CdS", 1.0),
        ("t_f", 0.1),
        ("n", 2.0),
        ("q", 2000.0),
    ];

    #[test]
    fn schema_is_consistent() {
        let mut names: Vec<_> = PARAMS.iter().map(|p| &*p.name).collect();
        names.extend(OUTPUTS.iter().map(|o| &*o.name));
        let mut dedup = names.clone();
        dedup.sort();
        dedup.dedup();
        assert_eq!(dedup.len(), names.len());
        assert_eq!(TwoBodySolver.series(), &["E_history"]);
    }

    /// `altitude` and the equivalent `rho`, `q` and the equivalent `V_s`, `k`
    /// and the equivalent `T` / `tf_T` give the same case (to the integration
    /// tolerance: identical inputs up to rounding).
    #[test]
    fn alternative_inputs_agree() {
        let rho = atmosphere::density(9144.0).unwrap();
        let mut a = BASE.to_vec();
        a.push(("altitude", 9144.0));
        let oa = run(&a).unwrap();
        let v_s = (2.0 * 2000.0 / rho).sqrt();
        let w2: f64 = 7000.0 / 2.0 + 7000.0 / 500.0;
        let period = std::f64::consts::TAU / w2.sqrt();
        let b: Vec<(&str, f64)> = vec![
            ("m1", 2.0),
            ("m2", 500.0),
            ("T", period),
            ("CdS", 1.0),
            ("t_f", 0.1),
            ("n", 2.0),
            ("V_s", v_s),
            ("rho", rho),
        ];
        let ob = run(&b).unwrap();
        for name in ["E_max", "t_max_tf", "log_decrement", "zeta_linear", "V_end"] {
            let (x, y) = (out(&oa, name).unwrap(), out(&ob, name).unwrap());
            assert!((x - y).abs() <= 1e-7 * x.abs(), "{name}: {x} vs {y}");
        }
        assert!(out(&oa, "Mach_s").is_some() && out(&ob, "Mach_s").is_none());
        let mut c = b.clone();
        c.retain(|(n, _)| *n != "T");
        c.push(("tf_T", 0.1 / period));
        let oc = run(&c).unwrap();
        let (x, y) = (out(&oa, "E_max").unwrap(), out(&oc, "E_max").unwrap());
        assert!((x - y).abs() <= 1e-7 * x, "{x} vs {y}");
        assert_eq!(oa.series[0].name, "E_history");
        assert!(oa.series[0].points.len() >= SAMPLES_MIN);
    }

    /// `tf_over_T` is t_f over the natural period 2π/√(k/m1 + k/m2), and
    /// `M_linear` is parachute.linear's M at that ratio (the infinite-mass
    /// reference the page compares E_max with).
    #[test]
    fn m_linear_is_the_linear_solvers_m_at_tf_over_t() {
        let mut a = BASE.to_vec();
        a.push(("rho", 0.5));
        let o = run(&a).unwrap();
        let period = std::f64::consts::TAU / (7000.0f64 / 2.0 + 7000.0 / 500.0).sqrt();
        let tf_t = out(&o, "tf_over_T").unwrap();
        assert!((tf_t - 0.1 / period).abs() < 1e-12 * tf_t, "t_f/T = {tf_t}");
        let m = crate::solvers::parachute::linear::model::amplification(2.0, 0.1 / period)
            .unwrap()
            .m;
        assert_eq!(out(&o, "M_linear"), Some(m));
    }

    #[test]
    fn rule_errors_name_the_problem() {
        let e = run(&BASE).unwrap_err();
        assert!(e.message.contains("`altitude`"), "{e}");
        let mut p = BASE.to_vec();
        p.push(("altitude", 0.0));
        p.push(("rho", 1.2));
        assert!(run(&p).unwrap_err().message.contains("only one"));
        let mut p = BASE.to_vec();
        p.push(("altitude", 0.0));
        p.push(("T", 0.1));
        assert!(run(&p).unwrap_err().message.contains("`tf_T`"));
        let mut p = BASE.to_vec();
        p.push(("altitude", 90_000.0));
        assert!(run(&p).unwrap_err().message.contains("86 km"));
        let mut p = BASE.to_vec();
        p.push(("rho", 1.2));
        p.push(("t_end_tf", 1e4));
        assert!(run(&p).unwrap_err().message.contains("periods"));
        let mut p = BASE.to_vec();
        p[0] = ("m1", f64::NAN);
        p.push(("rho", 1.2));
        assert!(run(&p).is_err());
    }

    /// Gravity straight down adds g0 to the deceleration balance: with a
    /// steady drag the payload velocity at the end is higher than without.
    /// The slack option never makes the line push: on a system whose linear
    /// spring does go into compression (equal masses, fast inflation: E
    /// dips to −0.028 after full inflation), with `slack` E ≥ 0 throughout
    /// and no decrement is reported (the line went slack).
    #[test]
    fn options_behave() {
        let mut p = BASE.to_vec();
        p.push(("rho", 1.225));
        let plain = run(&p).unwrap();
        let mut g = p.clone();
        g.push(("gamma", -FRAC_PI_2));
        let down = run(&g).unwrap();
        let t_end = 0.1 + 8.0 * out(&plain, "T_period").unwrap();
        let dv = out(&down, "V_end").unwrap() - out(&plain, "V_end").unwrap();
        // Drag grows with the extra speed, so the gain is a little under g0 t_end.
        assert!(dv > 0.9 * 9.80665 * t_end && dv < 9.80665 * t_end, "{dv}");
        let compressed: Vec<(&str, f64)> = vec![
            ("m1", 2.0),
            ("m2", 2.0),
            ("k", 7000.0),
            ("CdS", 1.0),
            ("t_f", 0.05),
            ("n", 1.0),
            ("q", 2000.0),
            ("rho", 1.225),
        ];
        let min_e = |o: &Outcome| {
            o.series[0]
                .points
                .iter()
                .map(|(_, e)| *e)
                .fold(f64::INFINITY, f64::min)
        };
        let taut = run(&compressed).unwrap();
        assert!(min_e(&taut) < -0.02, "{}", min_e(&taut));
        let mut s = compressed.clone();
        s.push(("slack", 1.0));
        let slack = run(&s).unwrap();
        assert!(min_e(&slack) >= 0.0, "{}", min_e(&slack));
        assert!(out(&slack, "log_decrement").is_none());
        assert!(out(&slack, "E_end").unwrap() != out(&taut, "E_end").unwrap());
    }
}
