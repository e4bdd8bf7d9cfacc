use super::atoms::*;
use super::conversion::*;
use super::dims::*;
use super::grammar::MAX_DEPTH;
use super::*;
use proptest::prelude::*;
use std::f64::consts::PI;

fn to_si(unit: &str, dim: &Dimension, v: f64) -> f64 {
    match conversion(unit, dim) {
        Ok(c) => c.to_si(v),
        Err(e) => panic!("{unit}: {e}"),
    }
}

fn scale(unit: &str) -> f64 {
    match parse(unit) {
        Ok((_, c)) => c.scale,
        Err(e) => panic!("{unit}: {e}"),
    }
}

fn exps(unit: &str) -> [i8; 5] {
    match parse(unit) {
        Ok((e, _)) => e,
        Err(e) => panic!("{unit}: {e}"),
    }
}

fn assert_rel(actual: f64, expected: f64, rel: f64) {
    let err = ((actual - expected) / expected).abs();
    assert!(
        err <= rel,
        "{actual} vs {expected}: relative error {err:e} > {rel:e}"
    );
}

fn syntax_reason(unit: &str) -> String {
    match parse(unit) {
        Err(UnitError::Syntax { reason, .. }) => reason,
        other => panic!("{unit:?}: expected a syntax error, got {other:?}"),
    }
}

// --- known conversions, expectations from the definitions -------------

#[test]
fn lengths_and_masses() {
    assert_eq!(to_si("ft", &LENGTH, 1.0), 0.3048);
    assert_eq!(to_si("in", &LENGTH, 1.0), 0.0254);
    assert_eq!(to_si("mi", &LENGTH, 1.0), 1609.344);
    assert_eq!(to_si("nmi", &LENGTH, 1.0), 1852.0);
    assert_eq!(to_si("lb", &MASS, 1.0), 0.453_592_37);
    assert_eq!(to_si("lbm", &MASS, 1.0), 0.453_592_37);
    // slug = lbf s^2/ft = 14.593 902 937 206 4 kg
    assert_rel(to_si("slug", &MASS, 1.0), 14.593_902_937_206_364, 1e-15);
    assert_rel(scale("lbf s^2/ft"), scale("slug"), 1e-15);
    assert_rel(to_si("lbf", &FORCE, 1.0), 4.448_221_615_260_5, 1e-15);
    assert_eq!(to_si("hr", &TIME, 2.0), 7200.0);
    assert_eq!(to_si("h", &TIME, 1.0), 3600.0);
}

#[test]
fn pressures() {
    assert_rel(to_si("psf", &PRESSURE, 1.0), 47.880_258_980_335_84, 1e-15);
    assert_rel(
        to_si("lbf/ft^2", &PRESSURE, 1.0),
        47.880_258_980_335_84,
        1e-15,
    );
    // psi = 0.45359237*9.80665/0.0254^2
    assert_rel(to_si("psi", &PRESSURE, 1.0), 6_894.757_293_168_361, 1e-15);
    assert_rel(
        to_si("lbf/in²", &PRESSURE, 1.0),
        6_894.757_293_168_361,
        1e-15,
    );
    assert_eq!(to_si("atm", &PRESSURE, 1.0), 101_325.0);
    assert_eq!(to_si("bar", &PRESSURE, 1.0), 1e5);
    assert_eq!(to_si("kPa", &PRESSURE, 1.0), 1e3);
}

#[test]
fn thermal_compounds() {
    let q = to_si("Btu/(hr ft^2)", &HEAT_FLUX, 1.0);
    assert!((q - 3.154_591).abs() < 5e-7, "{q}");
    let k = to_si("Btu/(hr ft °R)", &CONDUCTIVITY, 1.0);
    assert!((k - 1.730_735).abs() < 5e-7, "{k}");
    assert_rel(
        to_si("Btu/(hr·ft²·°R)", &HEAT_TRANSFER_COEFFICIENT, 1.0),
        to_si("Btu/(hr ft^2 degR)", &HEAT_TRANSFER_COEFFICIENT, 1.0),
        1e-15,
    );
    // IT Btu/lb = 1055.05585262/0.45359237 = 2326 J/kg exactly.
    assert_rel(to_si("Btu/lb", &SPECIFIC_ENTHALPY, 1.0), 2326.0, 1e-15);
    // Btu/(lb °R) = 2326 * 9/5 = 4186.8 J/(kg K) = IT cal/(g K).
    assert_rel(to_si("Btu/(lb degR)", &SPECIFIC_HEAT, 1.0), 4186.8, 1e-15);
    assert_rel(scale("cal/(g K)"), 4186.8, 1e-15);
}

#[test]
fn stefan_boltzmann_units() {
    // σ itself lives only in `physics::constants` (its tests convert it with
    // this parser and compare published figures); here: the factor of
    // Btu/(hr ft² °R⁴) is the product of the exact definitions.
    let us = conversion(
        "Btu/(hr ft^2 °R^4)",
        &Dimension {
            exps: [0, 1, -3, -4, 0],
            ..HEAT_FLUX
        },
    )
    .map(|c| c.to_si(1.0));
    let exact = BTU / (HOUR * FOOT * FOOT * RANKINE.powi(4));
    assert_rel(us.unwrap_or(f64::NAN), exact, 1e-15);
    assert_eq!(exps("W/(m²K⁴)"), [0, 1, -3, -4, 0]);
    assert_rel(scale("W/(m² K⁴)"), 1.0, 0.0);
}

#[test]
fn absolute_temperatures_are_affine() {
    let t = |unit, v| to_si(unit, &TEMPERATURE, v);
    let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    close(t("°F", 32.0), 273.15);
    close(t("degF", 212.0), 373.15);
    close(t("°C", 0.0), 273.15);
    close(t("degC", 100.0), 373.15);
    close(t("°R", 491.67), 273.15);
    close(t("degR", 0.0), 0.0);
    close(t("K", 300.0), 300.0);
    close(t("(degF)", 32.0), 273.15);
    close(t("", 300.0), 300.0);
    // parse() itself treats a lone temperature as absolute
    let (_, c) = parse("degC").unwrap_or((UNKNOWN_EXPS, Conversion::IDENTITY));
    assert_eq!(c.offset, 273.15);
}

const UNKNOWN_EXPS: [i8; 5] = [9; 5];

#[test]
fn temperatures_in_compounds_and_differences_are_intervals() {
    let d = |unit| conversion(unit, &TEMPERATURE_DIFFERENCE);
    assert_eq!(
        d("degF"),
        Ok(Conversion {
            scale: 5.0 / 9.0,
            offset: 0.0
        })
    );
    assert_eq!(d("°C"), Ok(Conversion::IDENTITY));
    assert_eq!(d("degR").map(|c| c.offset), Ok(0.0));
    assert_rel(to_si("1/degF", &THERMAL_EXPANSION, 1.0), 1.8, 1e-15);
    assert_eq!(to_si("1/degC", &THERMAL_EXPANSION, 1.0), 1.0);
    let (_, c) = parse("degC^1 m/m").unwrap_or((UNKNOWN_EXPS, Conversion::IDENTITY));
    assert_eq!(c.offset, 0.0);
    let (_, c) = parse("degF^2").unwrap_or((UNKNOWN_EXPS, Conversion::IDENTITY));
    assert_eq!(c.offset, 0.0);
}

#[test]
fn bare_c_and_f_are_rejected() {
    for unit in ["C", "F", "deg C", "deg F", "°K", "R"] {
        assert!(
            matches!(
                conversion(unit, &TEMPERATURE),
                Err(UnitError::Unknown { .. })
            ),
            "{unit}"
        );
    }
}

#[test]
fn dimensionless_and_angles() {
    assert_eq!(conversion("-", &DIMENSIONLESS), Ok(Conversion::IDENTITY));
    assert_eq!(conversion("1", &DIMENSIONLESS), Ok(Conversion::IDENTITY));
    assert_eq!(conversion("", &DIMENSIONLESS), Ok(Conversion::IDENTITY));
    assert_eq!(conversion("  ", &DIMENSIONLESS), Ok(Conversion::IDENTITY));
    assert_eq!(to_si("%", &DIMENSIONLESS, 50.0), 0.5);
    assert_eq!(to_si("", &ANGLE, 180.0), PI);
    assert_eq!(to_si("deg", &ANGLE, 180.0), PI);
    assert_eq!(to_si("°", &ANGLE, 90.0), PI / 2.0);
    assert_eq!(to_si("rad", &ANGLE, 1.0), 1.0);
    // angle is its own base: deg never passes as a pure number
    assert!(matches!(
        conversion("deg", &DIMENSIONLESS),
        Err(UnitError::WrongDimension { .. })
    ));
    assert!(matches!(
        conversion("-", &ANGLE),
        Err(UnitError::WrongDimension { .. })
    ));
}

#[test]
fn brief_examples_parse() {
    let cases: &[(&str, &Dimension)] = &[
        ("Btu/(hr ft^2)", &HEAT_FLUX),
        ("Btu/(hr·ft²·°R)", &HEAT_TRANSFER_COEFFICIENT),
        ("lbf/ft^2", &PRESSURE),
        ("W/(m^2 K)", &HEAT_TRANSFER_COEFFICIENT),
        ("kg/m^3", &DENSITY),
        ("slug/ft^3", &DENSITY),
        ("ft/s", &VELOCITY),
        ("N/m", &SPRING_RATE),
        ("lbf/in", &SPRING_RATE),
        ("J/kg", &SPECIFIC_ENTHALPY),
        ("Btu/lb", &SPECIFIC_ENTHALPY),
        ("W/(m K)", &CONDUCTIVITY),
        ("1/K", &THERMAL_EXPANSION),
        ("1/m", &CURVATURE),
        ("Pa s", &VISCOSITY),
        ("Pa*s", &VISCOSITY),
        ("N s/m^2", &VISCOSITY),
        ("m s^-1", &VELOCITY),
        ("m s⁻¹", &VELOCITY),
        ("kg m/s^2", &FORCE),
        ("(kg)(m)/(s)^2", &FORCE),
        ("ft lbf", &ENERGY),
        ("kn", &VELOCITY),
        ("deg/s", &ANGULAR_RATE),
    ];
    for (unit, dim) in cases {
        assert!(
            conversion(unit, dim).is_ok(),
            "{unit}: {:?}",
            conversion(unit, dim)
        );
    }
    assert_rel(scale("kn"), 1852.0 / 3600.0, 1e-15);
    assert_rel(scale("mph"), 0.44704, 1e-15);
    assert_eq!(scale("ft/s"), scale("fps"));
}

#[test]
fn adjacent_symbols_need_a_separator() {
    for bad in ["%%", "m^2m", "ftlbf", "m^2(s)"] {
        assert!(
            matches!(
                parse(bad),
                Err(UnitError::Syntax { .. } | UnitError::Unknown { .. })
            ),
            "{bad} should be rejected"
        );
    }
    for good in ["m² K", "m²K", "(kg)(m)/s^2", "m^2 K", "m*K"] {
        assert!(parse(good).is_ok(), "{good} should parse");
    }
}

#[test]
fn products_bind_tighter_than_division() {
    let same = |a: &str, b: &str| {
        assert_eq!(parse(a), parse(b), "{a} vs {b}");
        assert!(parse(a).is_ok(), "{a}");
    };
    same("W/m^2 K", "W/(m^2 K)");
    same("W/m·K", "W/(m K)");
    same("W/m*K", "W/(m K)");
    same("J/kg K", "J/(kg K)");
    same("Btu/hr/ft^2", "Btu/(hr ft^2)");
    same("m/s/s", "m/s^2");
    same("kg m/s^2", "(kg m)/(s^2)");
    same("m²K", "m^2 K");
    same("m^+2", "m^2");
    assert_eq!(exps("W/m^2 K"), HEAT_TRANSFER_COEFFICIENT.exps);
    assert_eq!(exps("m/m m"), [-1, 0, 0, 0, 0]);
}

// --- errors -------------------------------------------------------------

#[test]
fn unknown_unit_lists_the_dimensions_units() {
    match conversion("furlong", &LENGTH) {
        Err(UnitError::Unknown {
            unit,
            dimension,
            accepted,
            suggestion,
        }) => {
            assert_eq!(unit, "furlong");
            assert_eq!(dimension, "length");
            assert_eq!(accepted, LENGTH.common_units);
            assert_eq!(suggestion, None, "no unit is near `furlong`");
        }
        other => panic!("{other:?}"),
    }
    let e = conversion("Btu/(hr ftt^2)", &HEAT_FLUX);
    assert!(matches!(&e, Err(UnitError::Unknown { unit, .. }) if unit == "ftt"));
    let msg = e.err().map(|e| e.to_string()).unwrap_or_default();
    assert!(
        msg.contains("ftt") && msg.contains("Btu/(hr ft^2)"),
        "{msg}"
    );
    // Near misses name the unit meant: the column's own for a whole unit,
    // an atom for a part of a compound one.
    let hint = |u: &str, d| conversion(u, d).unwrap_err().did_you_mean();
    assert_eq!(hint("lbff", &FORCE), "did you mean `lbf`? ");
    assert_eq!(hint("Btu/(hr ftt^2)", &HEAT_FLUX), "did you mean `ft`? ");
    assert_eq!(
        hint("Kg", &MASS),
        "did you mean `kg`? ",
        "letter case first"
    );
    assert_eq!(hint("qqq", &MASS), "");
    // Without a dimension, parse lists every atom.
    match parse("furlong") {
        Err(UnitError::Unknown { accepted, .. }) => {
            assert!(accepted.contains(&"nmi") && accepted.contains(&"°R"));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn wrong_dimension_names_both() {
    match conversion("psi", &LENGTH) {
        Err(e @ UnitError::WrongDimension { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("pressure") && msg.contains("length"), "{msg}");
            assert!(msg.contains("nmi"), "{msg}");
            let UnitError::WrongDimension {
                found,
                expected,
                accepted,
                unit,
            } = e
            else {
                unreachable!()
            };
            assert_eq!(
                (unit.as_str(), found.as_str(), expected),
                ("psi", "pressure", "length")
            );
            assert_eq!(accepted, LENGTH.common_units);
        }
        other => panic!("{other:?}"),
    }
    match conversion("m^2/s", &LENGTH) {
        Err(UnitError::WrongDimension { found, .. }) => {
            assert_eq!(found, "quantity of dimension length^2/time")
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        conversion("W/m^2", &HEAT_TRANSFER_COEFFICIENT),
        Err(UnitError::WrongDimension { found, .. }) if found == "heat flux"
    ));
}

#[test]
fn syntax_errors() {
    for unit in [
        "(m",
        "m)",
        "m^x",
        "m/",
        "/m",
        "()",
        "m^",
        "m^2.5",
        "kg**m",
        "m$",
        "2 m",
        "m^-",
        "m^^2",
        "m²^2",
        "⁻",
        "m⁻",
        "(m))",
        "m//s",
        "*m",
        "m^999",
        "m^99 m^99",
    ] {
        let reason = syntax_reason(unit);
        assert!(!reason.is_empty(), "{unit}");
    }
    assert!(syntax_reason("(m").contains("unbalanced"));
    assert!(syntax_reason("m)").contains("unbalanced"));
    assert!(syntax_reason("m/").contains("after `/`"));
    assert!(syntax_reason("m^x").contains("integer exponent"));
    assert!(syntax_reason("()").contains("empty parentheses"));
    // conversion adds what the column accepts
    match conversion("kg/(m^3", &DENSITY) {
        Err(UnitError::Syntax { reason, .. }) => assert!(reason.contains("slug/ft^3")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn hostile_input_is_bounded() {
    let deep = format!("{}m{}", "(".repeat(10_000), ")".repeat(10_000));
    assert!(syntax_reason(&deep).contains("characters"));
    let nested = format!("{}m{}", "(".repeat(50), ")".repeat(50));
    assert!(syntax_reason(&nested).contains("nested"));
    let ok = format!("{}m{}", "(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH));
    assert_eq!(exps(&ok), LENGTH.exps);
    let huge = "m ".repeat(1_000_000);
    match parse(&huge) {
        Err(UnitError::Syntax { unit, .. }) => assert!(unit.chars().count() < 50),
        other => panic!("{other:?}"),
    }
    assert!(syntax_reason("").contains("empty"));
    // scale overflow is reported, not returned as inf
    assert!(parse("nmi^100").is_err());
    assert!(parse("mi^60 nmi^40").is_err());
}

// --- tables ------------------------------------------------------------

#[test]
fn every_listed_unit_parses_to_its_dimension() {
    for dim in all() {
        for unit in dim
            .common_units
            .iter()
            .chain([&dim.si_unit, &dim.default_unit])
        {
            match parse(unit) {
                Ok((e, _)) => assert_eq!(e, dim.exps, "{unit} in {}", dim.name),
                Err(err) => panic!("{unit} in {}: {err}", dim.name),
            }
            assert!(conversion(unit, dim).is_ok(), "{unit} in {}", dim.name);
        }
        assert_eq!(
            conversion(dim.si_unit, dim),
            Ok(Conversion::IDENTITY),
            "{}",
            dim.name
        );
        let default_is_si = dim.default_unit == dim.si_unit;
        assert_eq!(default_is_si, dim.name != "angle", "{}", dim.name);
    }
}

#[test]
fn atoms_are_unique_and_tokenize_whole() {
    for (i, a) in ATOMS.iter().enumerate() {
        assert!(
            ATOMS[..i].iter().all(|b| b.symbol != a.symbol),
            "{}",
            a.symbol
        );
        assert!(a.scale.is_finite() && a.scale > 0.0, "{}", a.symbol);
        assert!(parse(a.symbol).is_ok(), "{}", a.symbol);
    }
}

#[test]
fn exps_formatting() {
    assert_eq!(format_exps([0; 5]), "dimensionless");
    assert_eq!(format_exps([1, 0, -1, 0, 0]), "length/time");
    assert_eq!(format_exps([-1, 1, -2, 0, 0]), "mass/(length*time^2)");
    assert_eq!(format_exps([0, 0, 0, -1, 0]), "1/temperature");
    assert_eq!(format_exps([0, 0, -1, 0, 1]), "angle/time");
    assert_eq!(describe([-1, 1, -2, 0, 0]), "pressure");
    assert_eq!(describe([0, 0, 0, 1, 0]), "temperature");
}

// --- properties ----------------------------------------------------------

fn all_pairs() -> Vec<(&'static Dimension, &'static str)> {
    all()
        .iter()
        .flat_map(|d| d.common_units.iter().map(move |u| (*d, *u)))
        .collect()
}

/// Finite values spanning 60 decades, both signs.
fn wide_value() -> impl Strategy<Value = f64> {
    (-1.0f64..1.0, -30i32..30).prop_map(|(m, e)| m * 10f64.powi(e))
}

proptest! {
    /// `from_si(to_si(v))` is four roundings (×, +, −, ÷), each at most
    /// u = 2⁻⁵³ relative to its own result. Propagated back to `v` that is
    /// ≤ u·(4|v| + |offset/scale|): the relative part is below 1e-15
    /// (≈ 4.5 ε), and near an affine offset the cancellation in `si −
    /// offset` costs up to an ulp of the offset, hence the absolute part.
    #[test]
    fn round_trip((dim, unit) in prop::sample::select(all_pairs()), v in wide_value()) {
        let c = conversion(unit, dim);
        prop_assert!(c.is_ok(), "{unit}: {c:?}");
        let c = c.unwrap_or(Conversion::IDENTITY);
        let back = c.from_si(c.to_si(v));
        let tol = 1e-15 * v.abs() + 4.0 * f64::EPSILON * (c.offset / c.scale).abs();
        prop_assert!((back - v).abs() <= tol, "{unit}: {v} -> {back}");
    }

    #[test]
    fn arbitrary_text_never_panics(s in any::<String>()) {
        let _ = parse(&s);
        let _ = conversion(&s, &HEAT_FLUX);
    }

    #[test]
    fn unit_like_text_never_panics(s in "[ a-zA-Z°·*/^()0-9²³⁻¹%-]{0,40}") {
        let r = parse(&s);
        if let Ok((_, c)) = r {
            prop_assert!(c.scale.is_finite() && c.scale > 0.0);
        }
        let _ = conversion(&s, &TEMPERATURE);
    }
}

/// `--units auto`'s vote: which system a written unit belongs to.
#[test]
fn unit_families() {
    use super::{Family, UnitSystem, family};
    for (unit, f) in [
        ("ft", Family::UsCustomary),
        ("lbf/ft^2", Family::UsCustomary),
        ("psf", Family::UsCustomary),
        ("Btu/(hr ft² °R)", Family::UsCustomary),
        ("ft/s", Family::UsCustomary),
        ("degF", Family::UsCustomary),
        ("slug/ft^3", Family::UsCustomary),
        ("m", Family::Metric),
        ("W/(m K)", Family::Metric),
        ("1/K", Family::Metric),
        ("kg/m^3", Family::Metric),
        ("degC", Family::Metric),
        ("lbf/m", Family::Metric),
        ("s", Family::Neutral),
        ("deg", Family::Neutral),
        ("-", Family::Neutral),
        ("%", Family::Neutral),
        ("kt", Family::Neutral),
    ] {
        assert_eq!(family(unit), Some(f), "{unit}");
    }
    assert_eq!(family("furlong"), None);
    // An empty unit text (no unit written) is neutral, not "not a unit".
    assert_eq!(family(""), Some(Family::Neutral));
    assert_eq!(family("  "), Some(Family::Neutral));
    assert_eq!(UnitSystem::auto(["ft", "lb", "s", "-"]), UnitSystem::Us);
    assert_eq!(UnitSystem::auto(["ft", "m"]), UnitSystem::Si);
    assert_eq!(UnitSystem::auto(["s", "-"]), UnitSystem::Si);
    assert_eq!(UnitSystem::auto([]), UnitSystem::Si);
    assert_eq!(UnitSystem::auto(["ft", "furlong"]), UnitSystem::Si);
}
