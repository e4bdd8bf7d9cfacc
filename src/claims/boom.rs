//! Claims of the erratum to "Solar Deflection of Thin-Walled Cylindrical,
//! Extendible Structures": the corrected example values.
//!
//! The erratum states σT_av⁴ = 233.43 and σT_av³ = 0.384 (Btu/(hr ft²) and
//! Btu/(hr ft² °R)). The example's inputs are not in the erratum; the
//! reconstruction (`shared/reference/boom.md`) identifies them as
//! S = 440 Btu/(hr ft²) and α_s/ε_o = 5/3, which is the scope here: every ok
//! `boom.solar` case with the corrected equations and those inputs, with
//! either σ option.

use super::table::{self, Text};
use super::view::cases_of;
use super::{Claim, Status};
use crate::batch::MatrixResults;
use crate::format::number::fmt_num;
use crate::units::{conversion, dims};

/// Relative tolerance for recognising the example's inputs (S, α_s/ε_o).
const INPUT_MATCH: f64 = 1e-9;

struct Example<'a> {
    matrix: &'a str,
    case: &'a str,
    sigma: &'a str,
    /// σT_av⁴ [Btu/(hr ft²)], σT_av³ [Btu/(hr ft² °R)], T_av [°R].
    s4: f64,
    s3: f64,
    t_r: f64,
}

fn examples<'a>(results: &'a [&'a MatrixResults]) -> Vec<Example<'a>> {
    let flux = conversion("Btu/(hr ft^2)", &dims::HEAT_FLUX).expect("known unit");
    let htc =
        conversion("Btu/(hr ft^2 degR)", &dims::HEAT_TRANSFER_COEFFICIENT).expect("known unit");
    let rankine = conversion("degR", &dims::TEMPERATURE).expect("known unit");
    let s_example = flux.to_si(440.0);
    let mut out = Vec::new();
    for c in cases_of(results, "boom.solar") {
        let (Some(s), Some(a), Some(e), Some("corrected"), Some(sigma)) = (
            c.number("S"),
            c.number("alpha_s"),
            c.number("eps_o"),
            c.choice("equations"),
            c.choice("sigma"),
        ) else {
            continue;
        };
        if ((s - s_example) / s_example).abs() > INPUT_MATCH
            || ((a / e) / (5.0 / 3.0) - 1.0).abs() > INPUT_MATCH
        {
            continue;
        }
        let (Some(s4), Some(s3), Some(t)) = (
            c.output("sigma_Tav4"),
            c.output("sigma_Tav3"),
            c.output("T_av"),
        ) else {
            continue;
        };
        out.push(Example {
            matrix: c.matrix,
            case: c.id,
            sigma,
            s4: flux.from_si(s4),
            s3: htc.from_si(s3),
            t_r: rankine.from_si(t),
        });
    }
    out
}

fn claim(
    (id, statement, check): Text,
    ex: &[Example<'_>],
    value: impl Fn(&Example<'_>) -> f64,
    target: f64,
    half_unit: f64,
) -> Claim {
    if ex.is_empty() {
        return Claim::not_evaluated(
            id,
            table::source(id),
            statement,
            check,
            "no boom.solar case with the example's inputs (S = 440 Btu/(hr ft^2), alpha_s/eps_o = 5/3, corrected equations)",
        );
    }
    let ok = ex.iter().all(|x| (value(x) - target).abs() <= half_unit);
    let detail = ex
        .iter()
        .map(|x| {
            format!(
                "{}/{} (sigma = {}): {}",
                x.matrix,
                x.case,
                x.sigma,
                fmt_num(value(x))
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    Claim {
        user: None,
        id,
        source: table::source(id),
        statement,
        check,
        status: Status::passed_if(ok),
        reason: None,
        detail,
    }
}

pub fn evaluate(results: &[&MatrixResults]) -> Vec<Claim> {
    let ex = examples(results);
    let mut claims = vec![
        claim(
            table::text("boom.erratum_sigma_Tav4"),
            &ex,
            |x| x.s4,
            233.43,
            0.005,
        ),
        claim(
            table::text("boom.erratum_sigma_Tav3"),
            &ex,
            |x| x.s3,
            0.384,
            0.0005,
        ),
    ];
    // For information: which σ gives which T_av (the example does not print
    // T_av; the project notes quote ≈ 607.5 °R).
    let (id, statement, check) = table::text("boom.erratum_T_av");
    if ex.is_empty() {
        claims.push(Claim::not_evaluated(
            id,
            table::source(id),
            statement,
            check,
            "no boom.solar case with the example's inputs",
        ));
    } else {
        claims.push(Claim {
            user: None,
            id,
            source: table::source(id),
            statement,
            check,
            status: Status::Info,
            reason: None,
            detail: ex
                .iter()
                .map(|x| {
                    format!(
                        "{}/{} (sigma = {}): {} °R",
                        x.matrix,
                        x.case,
                        x.sigma,
                        fmt_num(x.t_r)
                    )
                })
                .collect::<Vec<_>>()
                .join("; "),
        });
    }
    claims
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::testing::{find, results};

    /// The erratum's example (S = 440 Btu/(hr ft²), α_s/ε_o = 5/3) with
    /// both σ options, reporting σT_av⁴ = `s4` and σT_av³ = `s3` in US units.
    fn run(s4: [f64; 2], s3: [f64; 2], s: f64) -> Vec<Claim> {
        let mut csv = String::from(
            "case,solver,D [in],t_wall [in],L [m],k_wall [W/(m K)],cte [1/K],alpha_s [-],eps_o [-],eps_i [-],S [Btu/(hr ft^2)],sigma,equations\n",
        );
        for sigma in SIGMAS {
            csv.push_str(&format!(
                "{sigma},boom.solar,0.5,0.002,10,107,17.8e-6,0.5,0.3,0.3,{s},{sigma},corrected\n"
            ));
        }
        let flux = conversion("Btu/(hr ft^2)", &dims::HEAT_FLUX).unwrap();
        let htc = conversion("Btu/(hr ft^2 degR)", &dims::HEAT_TRANSFER_COEFFICIENT).unwrap();
        let r = results("erratum", &csv, |i, name| match name {
            "sigma_Tav4" => Some(flux.to_si(s4[i])),
            "sigma_Tav3" => Some(htc.to_si(s3[i])),
            "T_av" => Some(337.5),
            _ => None,
        });
        evaluate(&[&r])
    }

    const SIGMAS: [&str; 2] = ["codata", "handbook_1960s"];

    #[test]
    fn sigma_tav4_fails_beyond_the_last_printed_digit() {
        let id = "boom.erratum_sigma_Tav4";
        let ok3 = [0.384, 0.384];
        assert_eq!(
            find(&run([233.4349, 233.4251], ok3, 440.0), id).status,
            Status::Pass
        );
        assert_eq!(
            find(&run([233.4351, 233.43], ok3, 440.0), id).status,
            Status::Fail
        );
        assert_eq!(
            find(&run([233.43, 233.4249], ok3, 440.0), id).status,
            Status::Fail
        );
        // Another solar flux is not the example, nor is a whole multiple of
        // it (a remainder in place of the relative difference would take it).
        for s in [441.0, 880.0] {
            assert_eq!(
                find(&run([233.43, 233.43], ok3, s), id).status,
                Status::NotEvaluated,
                "S = {s}"
            );
        }
    }

    #[test]
    fn another_absorptance_ratio_is_not_the_example() {
        // α_s/ε_o = 0.6/0.3 = 2, not the erratum's 5/3: however well its
        // outputs match, the case is not the example.
        let csv = "case,solver,D [in],t_wall [in],L [m],k_wall [W/(m K)],cte [1/K],alpha_s [-],eps_o [-],eps_i [-],S [Btu/(hr ft^2)],sigma,equations\n\
                   a,boom.solar,0.5,0.002,10,107,17.8e-6,0.6,0.3,0.3,440,codata,corrected\n";
        let flux = conversion("Btu/(hr ft^2)", &dims::HEAT_FLUX).unwrap();
        let htc = conversion("Btu/(hr ft^2 degR)", &dims::HEAT_TRANSFER_COEFFICIENT).unwrap();
        let r = results("ratio", csv, |_, name| match name {
            "sigma_Tav4" => Some(flux.to_si(233.43)),
            "sigma_Tav3" => Some(htc.to_si(0.384)),
            "T_av" => Some(337.5),
            _ => None,
        });
        let claims = evaluate(&[&r]);
        for id in ["boom.erratum_sigma_Tav4", "boom.erratum_sigma_Tav3"] {
            assert_eq!(find(&claims, id).status, Status::NotEvaluated, "{id}");
        }
    }

    #[test]
    fn sigma_tav3_fails_beyond_the_last_printed_digit() {
        let id = "boom.erratum_sigma_Tav3";
        let ok4 = [233.43, 233.43];
        assert_eq!(
            find(&run(ok4, [0.38449, 0.38351], 440.0), id).status,
            Status::Pass
        );
        assert_eq!(
            find(&run(ok4, [0.38451, 0.384], 440.0), id).status,
            Status::Fail
        );
        assert_eq!(
            find(&run(ok4, [0.384, 0.38349], 440.0), id).status,
            Status::Fail
        );
    }
}
