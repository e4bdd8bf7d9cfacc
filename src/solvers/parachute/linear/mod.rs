//! `parachute.linear` — the infinite-mass opening load of "Effect of Suspension
//! Line Elasticity on Parachute Loads": Eq. (2) with `f = (t/t_f)ⁿ`, Eqs. (3),
//! Table 1 and the load amplification factor M of Fig. 2, exact for any real
//! `0 < n ≤ 10`. The mathematics lives in [`model`]; this file maps
//! matrix columns to it.
//!
//! Verification (see the model's tests): closed form (integer n) vs general-n
//! path vs direct adaptive quadrature of Duhamel's integral, agreeing to ≲ 1e-12
//! relative; the n = 1 identity `M = 1 + |sin(π t_f/T)|/(π t_f/T)`; a brute-force
//! maximum by quadrature. The `at_t_tf` input reports E at one instant by both
//! the solver's path and quadrature, so a report can show the check per case.

pub mod model;

use crate::solver::Text;
use crate::solver::{
    Bound, CaseError, Group, Inputs, Outcome, OutputSpec, ParamKind, ParamSpec, Presence, Range,
    Solver,
};
use crate::units::dims;
use model::{ModelError, N_MAX, TAU_QUADRATURE_MAX, TF_T_MAX, TF_T_MIN};
use std::f64::consts::TAU;

/// The `parachute.linear` solver.
pub struct LinearSolver;

/// Two `tf_T` values (given, and from `t_f, k, m1, m2`) must agree this closely.
const TF_T_AGREEMENT: f64 = 1e-9;

/// The range over which the model is verified (see the model's tests).
const N_RANGE: Range = Range {
    min: Bound::Exclusive(0.0),
    max: Bound::Inclusive(N_MAX),
};

const TF_T_RANGE: Range = Range {
    min: Bound::Inclusive(TF_T_MIN),
    max: Bound::Inclusive(TF_T_MAX),
};

static PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: Text::Borrowed("n"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Required,
        range: N_RANGE,
        doc: Text::Borrowed(
            "Drag-area growth exponent, C_DS/C_DS_o = (t/t_f)^n during inflation; any real n in the range.",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("tf_T"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Optional,
        range: TF_T_RANGE,
        doc: Text::Borrowed(
            "Filling time over natural period, t_f/T; give this or all of t_f, k, m1, m2 (their t_f/T must lie in the same range).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("t_f"),
        kind: ParamKind::Number(&dims::TIME),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Filling time, snatch to full inflation."),
    },
    ParamSpec {
        name: Text::Borrowed("k"),
        kind: ParamKind::Number(&dims::SPRING_RATE),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed(
            "Suspension-line spring constant (slope of the linearised force-elongation curve).",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("m1"),
        kind: ParamKind::Number(&dims::MASS),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Parachute mass."),
    },
    ParamSpec {
        name: Text::Borrowed("m2"),
        kind: ParamKind::Number(&dims::MASS),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Payload mass."),
    },
    ParamSpec {
        name: Text::Borrowed("q"),
        kind: ParamKind::Number(&dims::PRESSURE),
        presence: Presence::Optional,
        range: Range::NON_NEGATIVE,
        doc: Text::Borrowed(
            "Dynamic pressure at snatch, q_s (constant: infinite-mass case); with CdS gives F_max.",
        ),
    },
    ParamSpec {
        name: Text::Borrowed("CdS"),
        kind: ParamKind::Number(&dims::AREA),
        presence: Presence::Optional,
        range: Range::POSITIVE,
        doc: Text::Borrowed("Drag area at steady full inflation, C_DS_o; with q gives F_max."),
    },
    ParamSpec {
        name: Text::Borrowed("at_t_tf"),
        kind: ParamKind::Number(&dims::DIMENSIONLESS),
        presence: Presence::Optional,
        range: Range::NON_NEGATIVE,
        doc: Text::Borrowed(
            "A sample time t/t_f at which E is reported by the solver's path and by direct quadrature (Table 1 check).",
        ),
    },
];

crate::outputs! {
    /// The outputs of `parachute.linear`, in results-column order.
    struct Outputs in OUTPUTS {
        M: OutputSpec {
            name: Text::Borrowed("M"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Load amplification factor, max over t >= 0 of E = payload force / steady force (Fig. 2)."),
        },
        t_max_tf: OutputSpec {
            name: Text::Borrowed("t_max_tf"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Time of the (first) maximum over filling time, t_max/t_f."),
        },
        dt_T: OutputSpec {
            name: Text::Borrowed("dt_T"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Delay of the maximum after full inflation, (t_max - t_f)/T, in [0, 1) (the Note: about 1/4)."),
        },
        M_approx: OutputSpec {
            name: Text::Borrowed("M_approx"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("The Note's approximation 1 + nT/(2 pi t_f), only where the Note states it (t_f/T > 2 and n > 1); empty elsewhere."),
        },
        approx_err: OutputSpec {
            name: Text::Borrowed("approx_err"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Relative error of the approximation, (M_approx - M)/M, where M_approx applies."),
        },
        M_approx_raw: OutputSpec {
            name: Text::Borrowed("M_approx_raw"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("1 + nT/(2 pi t_f) for every case, inside the Note's domain or not."),
        },
        approx_err_raw: OutputSpec {
            name: Text::Borrowed("approx_err_raw"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("(M_approx_raw - M)/M for every case."),
        },
        T: OutputSpec {
            name: Text::Borrowed("T"),
            unit: Text::Borrowed("s"),
            doc: Text::Borrowed("Natural period 2 pi/omega, omega^2 = k/m1 + k/m2 (when t_f, k, m1, m2 are given)."),
        },
        t_max: OutputSpec {
            name: Text::Borrowed("t_max"),
            unit: Text::Borrowed("s"),
            doc: Text::Borrowed("Time of the maximum after snatch (when t_f, k, m1, m2 are given)."),
        },
        F_max: OutputSpec {
            name: Text::Borrowed("F_max"),
            unit: Text::Borrowed("N"),
            doc: Text::Borrowed("Peak payload (suspension-line) force k*xi = M q CdS m2/(m1+m2); M q CdS when masses are not given (m2 >> m1)."),
        },
        E_at: OutputSpec {
            name: Text::Borrowed("E_at"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("E at t/t_f = at_t_tf by the solver's path (closed form for integer n, general path otherwise)."),
        },
        E_at_quad: OutputSpec {
            name: Text::Borrowed("E_at_quad"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("E at t/t_f = at_t_tf by direct adaptive quadrature of Duhamel's integral, Eq. (3)."),
        },
        E_at_diff: OutputSpec {
            name: Text::Borrowed("E_at_diff"),
            unit: Text::Borrowed("-"),
            doc: Text::Borrowed("Absolute difference |E_at - E_at_quad|."),
        },
    }
}

/// Physical parameters, when all of `t_f, k, m1, m2` are given.
struct Physical {
    t_f: f64,
    m1: f64,
    m2: f64,
    period: f64,
}

fn model_error(e: ModelError) -> CaseError {
    CaseError::new(e.to_string())
}

/// Resolve `t_f/T` from `tf_T` and/or `t_f, k, m1, m2` (the rule in the
/// solver docs).
fn resolve(inputs: &Inputs<'_>) -> Result<(f64, Option<Physical>), CaseError> {
    const PHYS: [&str; 4] = ["t_f", "k", "m1", "m2"];
    let mut vals = [None; 4];
    for (v, name) in vals.iter_mut().zip(PHYS) {
        *v = inputs.finite(name)?;
    }
    let tf_t = inputs.finite("tf_T")?;
    let missing: Vec<&str> = PHYS
        .iter()
        .zip(vals.iter())
        .filter(|(_, v)| v.is_none())
        .map(|(n, _)| *n)
        .collect();
    let physical = match vals {
        [Some(t_f), Some(k), Some(m1), Some(m2)] => {
            let omega = (k / m1 + k / m2).sqrt();
            Some(Physical {
                t_f,
                m1,
                m2,
                period: TAU / omega,
            })
        }
        [None, None, None, None] => None,
        _ => {
            let what = if tf_t.is_some() {
                "with `tf_T`, either give all of t_f, k, m1, m2 (they must agree with it) or none"
            } else {
                "give `tf_T`, or all of t_f, k, m1, m2"
            };
            return Err(CaseError::new(format!(
                "missing {}: {what}",
                missing
                    .iter()
                    .map(|m| format!("`{m}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
    };
    match (tf_t, physical) {
        (Some(x), None) => Ok((x, None)),
        (None, Some(p)) => Ok((p.t_f / p.period, Some(p))),
        (Some(x), Some(p)) => {
            let y = p.t_f / p.period;
            if (x - y).abs() > TF_T_AGREEMENT * y {
                Err(CaseError::new(format!(
                    "`tf_T` = {x} disagrees with t_f/T = {y} from t_f, k, m1, m2 (relative difference {:.1e} > 1e-9); give one or the other",
                    (x - y).abs() / y
                )))
            } else {
                Ok((y, Some(p)))
            }
        }
        (None, None) => Err(CaseError::new(
            "missing `tf_T`, or all of `t_f`, `k`, `m1`, `m2`: give one of the two",
        )),
    }
}

/// Whether the Note's approximation M ≈ 1 + nT/(2π t_f) is stated for this
/// case: "for t_f/T > 2 and n > 1" (both strict).
pub fn approx_applies(n: f64, tf_t: f64) -> bool {
    tf_t > 2.0 && n > 1.0
}

impl Solver for LinearSolver {
    fn name(&self) -> &'static str {
        "parachute.linear"
    }
    fn title(&self) -> &'static str {
        "Infinite-mass opening load, Eq. (2) and Table 1: amplification factor M for (t/t_f)^n inflation, any real n"
    }
    fn params(&self) -> &'static [ParamSpec] {
        PARAMS
    }
    fn outputs(&self) -> &'static [OutputSpec] {
        OUTPUTS
    }
    fn groups(&self) -> &'static [Group] {
        &[
            Group::AtLeastOne(&["tf_T", "t_f"]),
            Group::AllOrNone(&["t_f", "k", "m1", "m2"]),
            Group::AllOrNone(&["q", "CdS"]),
        ]
    }
    fn solve(&self, inputs: &Inputs<'_>) -> Result<Outcome, CaseError> {
        let n = inputs.require("n")?;
        if !(n.is_finite() && n > 0.0 && n <= N_MAX) {
            return Err(CaseError::new(format!(
                "`n` = {n} is outside the supported range 0 < n <= {N_MAX}"
            )));
        }
        let (tf_t, physical) = resolve(inputs)?;
        if !(TF_T_MIN..=TF_T_MAX).contains(&tf_t) {
            let origin = if physical.is_some() {
                " (from t_f, k, m1, m2)"
            } else {
                ""
            };
            return Err(CaseError::new(format!(
                "t_f/T = {tf_t:e}{origin} is outside the verified range {TF_T_MIN:e} to {TF_T_MAX:e}"
            )));
        }
        let q = inputs.finite("q")?;
        let cds = inputs.finite("CdS")?;
        let at = inputs.finite("at_t_tf")?;

        let peak = model::amplification(n, tf_t).map_err(model_error)?;
        let m = peak.m;
        let m_approx = model::m_approx(n, tf_t);
        // The Note claims the approximation "for t_f/T > 2 and n > 1" only.
        let in_domain = approx_applies(n, tf_t);

        // Payload force = kξ = (k/(m1 ω²)) q CdS E = (m2/(m1+m2)) q CdS E.
        let f_max = match (q, cds) {
            (Some(q), Some(s)) => {
                let share = physical.as_ref().map_or(1.0, |p| p.m2 / (p.m1 + p.m2));
                Some(m * q * s * share)
            }
            (None, None) => None,
            (Some(_), None) => {
                return Err(CaseError::new(
                    "`q` is given without `CdS`: give both for F_max, or neither",
                ));
            }
            (None, Some(_)) => {
                return Err(CaseError::new(
                    "`CdS` is given without `q`: give both for F_max, or neither",
                ));
            }
        };

        let (e_at, e_at_quad, e_at_diff) = match at {
            None => (None, None, None),
            Some(x) => {
                let tau = x * peak.a;
                if tau > TAU_QUADRATURE_MAX {
                    return Err(CaseError::new(format!(
                        "`at_t_tf` = {x} gives omega*t = {tau:e}, beyond the direct-quadrature limit {TAU_QUADRATURE_MAX:e}"
                    )));
                }
                let e = model::state(n, tau, peak.a).map_err(model_error)?.e;
                let eq = model::quadrature_e(n, tau, peak.a)
                    .map_err(model_error)?
                    .value;
                (Some(e), Some(eq), Some((e - eq).abs()))
            }
        };

        let values = Outputs {
            M: Some(m),
            t_max_tf: Some(peak.t_max_over_tf()),
            dt_T: Some(peak.dt_over_period()),
            M_approx: in_domain.then_some(m_approx),
            approx_err: in_domain.then_some((m_approx - m) / m),
            M_approx_raw: Some(m_approx),
            approx_err_raw: Some((m_approx - m) / m),
            T: physical.as_ref().map(|p| p.period),
            t_max: physical.as_ref().map(|p| p.t_f * peak.t_max_over_tf()),
            F_max: f_max,
            E_at: e_at,
            E_at_quad: e_at_quad,
            E_at_diff: e_at_diff,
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

    fn run(pairs: &[(&str, f64)]) -> Result<Outcome, CaseError> {
        let pairs: Vec<(&str, Value)> =
            pairs.iter().map(|(n, v)| (*n, Value::Number(*v))).collect();
        crate::solver::testing::solve_named(&LinearSolver, &pairs)
    }

    fn out(o: &Outcome, name: &str) -> Option<f64> {
        crate::solver::testing::output(&LinearSolver, o, name)
    }

    #[test]
    fn schema_is_consistent() {
        assert_eq!(LinearSolver.name(), "parachute.linear");
        let mut names: Vec<_> = PARAMS.iter().map(|p| &*p.name).collect();
        names.extend(OUTPUTS.iter().map(|o| &*o.name));
        let mut dedup = names.clone();
        dedup.sort();
        dedup.dedup();
        assert_eq!(dedup.len(), names.len());
    }

    #[test]
    fn tf_t_only() {
        let o = run(&[("n", 1.0), ("tf_T", 0.5)]).unwrap();
        let x = std::f64::consts::PI * 0.5;
        assert!((out(&o, "M").unwrap() - (1.0 + x.sin() / x)).abs() < 1e-14);
        assert!(out(&o, "T").is_none() && out(&o, "t_max").is_none());
        assert!(out(&o, "F_max").is_none() && out(&o, "E_at").is_none());
        let m = out(&o, "M").unwrap();
        let ma = out(&o, "M_approx_raw").unwrap();
        assert!((ma - (1.0 + 1.0 / std::f64::consts::PI)).abs() < 1e-15);
        assert!((out(&o, "approx_err_raw").unwrap() - (ma - m) / m).abs() < 1e-15);
        // Outside the Note's domain (n = 1, t_f/T = 0.5) the stated columns are empty.
        assert!(out(&o, "M_approx").is_none() && out(&o, "approx_err").is_none());
    }

    #[test]
    fn m_approx_only_where_the_note_states_it() {
        for (n, tf_t, applies) in [
            (2.0, 2.5, true),
            (4.0, 5.0, true),
            (2.0, 2.0, false),
            (1.0, 3.0, false),
            (2.0, 1.0, false),
        ] {
            let o = run(&[("n", n), ("tf_T", tf_t)]).unwrap();
            let ma = out(&o, "M_approx");
            assert_eq!(ma.is_some(), applies, "n = {n}, t_f/T = {tf_t}");
            if let Some(ma) = ma {
                assert!((ma - (1.0 + n / (std::f64::consts::TAU * tf_t))).abs() < 1e-15);
                assert_eq!(Some(ma), out(&o, "M_approx_raw"));
            }
        }
    }

    #[test]
    fn physical_parameters_and_force() {
        // ω² = k/m1 + k/m2 = 1000/1 + 1000/9 → T = 2π/ω.
        let (k, m1, m2, t_f): (f64, f64, f64, f64) = (1000.0, 1.0, 9.0, 0.2);
        let period = TAU / (k / m1 + k / m2).sqrt();
        let o = run(&[
            ("n", 2.0),
            ("t_f", t_f),
            ("k", k),
            ("m1", m1),
            ("m2", m2),
            ("q", 500.0),
            ("CdS", 2.0),
            ("at_t_tf", 0.8),
        ])
        .unwrap();
        let p = model::amplification(2.0, t_f / period).unwrap();
        assert!((out(&o, "T").unwrap() - period).abs() < 1e-15);
        assert_eq!(out(&o, "M").unwrap(), p.m);
        assert!((out(&o, "t_max").unwrap() - t_f * p.t_max_over_tf()).abs() < 1e-15);
        let f = out(&o, "F_max").unwrap();
        assert!((f - p.m * 500.0 * 2.0 * 0.9).abs() < 1e-9);
        assert!(out(&o, "E_at_diff").unwrap() < 1e-12);
        // Agreeing tf_T is accepted; a disagreeing one is refused.
        let mut pairs = vec![("n", 2.0), ("t_f", t_f), ("k", k), ("m1", m1), ("m2", m2)];
        pairs.push(("tf_T", t_f / period * (1.0 + 1e-12)));
        assert!(run(&pairs).is_ok());
        pairs.pop();
        pairs.push(("tf_T", t_f / period * (1.0 + 1e-6)));
        assert!(run(&pairs).unwrap_err().message.contains("disagrees"));
    }

    #[test]
    fn rule_errors_name_the_problem() {
        let e = run(&[("n", 2.0)]).unwrap_err();
        assert!(e.message.contains("tf_T"), "{e}");
        let e = run(&[("n", 2.0), ("t_f", 1.0), ("k", 1.0)]).unwrap_err();
        assert!(
            e.message.contains("`m1`") && e.message.contains("`m2`"),
            "{e}"
        );
        let e = run(&[("n", 2.0), ("tf_T", 1.0), ("m1", 1.0)]).unwrap_err();
        assert!(e.message.contains("`t_f`"), "{e}");
        let e = run(&[("n", 2.0), ("tf_T", 1e-7)]).unwrap_err();
        assert!(e.message.contains("verified range"), "{e}");
        let e = run(&[("n", 2.0), ("tf_T", 1e5)]).unwrap_err();
        assert!(e.message.contains("verified range"), "{e}");
        let e = run(&[("n", 11.0), ("tf_T", 1.0)]).unwrap_err();
        assert!(e.message.contains("supported range"), "{e}");
        let e = run(&[("n", 2.0), ("tf_T", 1.0), ("q", 1.0)]).unwrap_err();
        assert!(e.message.contains("CdS"), "{e}");
        assert!(run(&[("n", 2.0), ("tf_T", f64::INFINITY)]).is_err());
        assert!(run(&[("n", f64::NAN), ("tf_T", 1.0)]).is_err());
        assert!(run(&[("tf_T", 1.0)]).is_err());
        let e = run(&[("n", 2.0), ("tf_T", 1e4), ("at_t_tf", 100.0)]).unwrap_err();
        assert!(e.message.contains("quadrature"), "{e}");
    }

    #[test]
    fn force_without_masses_is_m_q_cds() {
        let o = run(&[
            ("n", 3.0),
            ("tf_T", 2.0),
            ("q", 100.0),
            ("CdS", 3.0),
            ("at_t_tf", 1.2),
        ])
        .unwrap();
        let m = out(&o, "M").unwrap();
        assert!((out(&o, "F_max").unwrap() - 300.0 * m).abs() < 1e-12);
        assert!(out(&o, "E_at_diff").unwrap() < 1e-11);
    }
}
