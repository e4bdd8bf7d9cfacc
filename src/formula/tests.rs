//! Every rule with a positive and a negative case, precedence, units,
//! constants, functions against std, error spans and messages, and a
//! property test of printing and re-reading random expression trees.

use super::*;
use crate::physics::constants::{STANDARD_GRAVITY, STEFAN_BOLTZMANN};
use crate::units::dims;
use proptest::prelude::*;

const LBF: f64 = 4.448_221_615_260_5;

/// a, b, c dimensionless; and one name per dimension used below.
fn scope() -> Scope {
    let mut s = Scope::new();
    for (n, d) in [
        ("a", dims::DIMENSIONLESS.exps),
        ("b", dims::DIMENSIONLESS.exps),
        ("c", dims::DIMENSIONLESS.exps),
        ("x", dims::LENGTH.exps),
        ("y", dims::LENGTH.exps),
        ("A", dims::AREA.exps),
        ("V", dims::VOLUME.exps),
        ("F", dims::FORCE.exps),
        ("t", dims::TIME.exps),
        ("m", dims::MASS.exps),
        ("T", dims::TEMPERATURE.exps),
        ("alpha", dims::ANGLE.exps),
        ("n", dims::DIMENSIONLESS.exps),
    ] {
        s.add(n, d).unwrap();
    }
    s
}

/// Values for `scope()`, in slot order.
const VALUES: [f64; 13] = [
    0.5, 2.0, 3.0, 1.5, 2.5, 4.0, 27.0, 100.0, 10.0, 2.0, 300.0, 0.25, 3.0,
];

fn eval(text: &str) -> f64 {
    match compile(text, &scope()) {
        Ok(c) => c.eval(&VALUES),
        Err(e) => panic!("{text}: {e}"),
    }
}

fn dim(text: &str) -> [i8; 5] {
    match compile(text, &scope()) {
        Ok(c) => c.dimension(),
        Err(e) => panic!("{text}: {e}"),
    }
}

fn err(text: &str) -> FormulaError {
    match compile(text, &scope()) {
        Ok(c) => panic!("{text} compiled to {c:?}"),
        Err(e) => e,
    }
}

/// The error's span covers exactly `at` (the first occurrence of it in
/// `text` unless `at` is empty, meaning the end).
fn err_at(text: &str, at: &str) -> FormulaError {
    let e = err(text);
    assert_eq!(e.snippet(text), at, "{text}: {e} at {:?}", e.span);
    e
}

fn close(actual: f64, expected: f64) {
    let tol = 1e-12 * expected.abs().max(1e-300);
    assert!(
        (actual - expected).abs() <= tol,
        "{actual} != {expected} (rel {})",
        (actual - expected).abs() / expected.abs()
    );
}

// ---------------------------------------------------------------------------
// Syntax, precedence and associativity.

#[test]
fn precedence_and_associativity() {
    assert_eq!(eval("2^3^2"), 512.0);
    assert_eq!(eval("(2^3)^2"), 64.0);
    assert_eq!(eval("-2^2"), -4.0);
    assert_eq!(eval("(-2)^2"), 4.0);
    assert_eq!(eval("2*3+4"), 10.0);
    assert_eq!(eval("2+3*4"), 14.0);
    assert_eq!(eval("(2+3)*4"), 20.0);
    assert_eq!(eval("10/2/5"), 1.0);
    assert_eq!(eval("10-2-5"), 3.0);
    assert_eq!(eval("2^-1"), 0.5);
    assert_eq!(eval("-a^2"), -0.25);
    assert_eq!(eval("--3"), 3.0);
    assert_eq!(eval("+3 - -2"), 5.0);
    assert_eq!(eval("2*-3"), -6.0);
    assert_eq!(eval("-2^-2"), -0.25);
}

#[test]
fn numbers() {
    assert_eq!(eval("1"), 1.0);
    assert_eq!(eval("2.5"), 2.5);
    assert_eq!(eval("1e-3"), 1e-3);
    assert_eq!(eval("1E3"), 1000.0);
    assert_eq!(eval("2.5e+2"), 250.0);
    assert_eq!(eval(".5"), 0.5);
    assert_eq!(eval("1."), 1.0);
    err_at("1.2.3", "1.2.3");
    err_at("a + .", ".");
    // `2e` is the number 2 followed by the name e: no implicit product.
    let e = err_at("2e", "e");
    assert!(e.message.contains("expected an operator"), "{e}");
}

#[test]
fn names_and_calls_are_resolved() {
    assert_eq!(eval("a + b * c"), 0.5 + 6.0);
    let mut s = Scope::new();
    s.add("_x1", [0; 5]).unwrap();
    s.add("T_inf2", [0; 5]).unwrap();
    assert_eq!(
        compile("_x1 + T_inf2*2", &s).unwrap().eval(&[1.0, 3.0]),
        7.0
    );
}

#[test]
fn syntax_errors_point_at_the_token() {
    err_at("a +", "");
    err_at("a + * b", "*");
    err_at("(a + b", "(");
    err_at("a + b)", ")");
    err_at("a b", "b");
    err_at("2 x", "x");
    err_at("a $ b", "$");
    err_at("a = b", "=");
    err_at("!a", "!");
    err_at("min(a b)", "b");
    err_at("a + ,", ",");
    err_at("()", ")");
    err_at("a ] b", "]");
    err_at("1 [m", "[");
    err_at("1 [m [s]", "[");
    err_at("a [m]", "[m]");
    err_at("(1 + 2) [m]", "[m]");
    err_at("a < b", "<");
    err_at("(a < b)", "<");
    err_at("max(a, b < c)", "<");
}

#[test]
fn unicode_is_reported_at_a_char_boundary() {
    let e = err_at("a · b", "·");
    assert!(e.message.contains('·'));
}

#[test]
fn deep_nesting_is_refused_not_a_stack_overflow() {
    let deep = format!("{}a{}", "(".repeat(2000), ")".repeat(2000));
    let e = err(&deep);
    assert!(e.message.contains("nests more than"), "{e}");
    let chain = vec!["a"; 1500].join("+");
    assert!(err(&chain).message.contains("nests more than"));
    let signs = format!("{}a", "-".repeat(1000));
    assert!(err(&signs).message.contains("nests more than"));
    // A chain of moderate length is fine, and needs only two stack slots.
    let ok = vec!["a"; 200].join("+");
    close(eval(&ok), 100.0);
}

#[test]
fn the_stack_limit_is_checked_when_compiling() {
    // a+(a+(a+…)) needs one value per level.
    let right = |k: usize| format!("{}a{}", "a+(".repeat(k), ")".repeat(k));
    assert_eq!(eval(&right(63)), 32.0);
    let e = err(&right(64));
    assert!(e.message.contains("stack of 65"), "{e}");
    assert_eq!(e.snippet(&right(64)), right(64));
}

#[test]
fn the_text_length_is_bounded() {
    let long = format!("a{}", " ".repeat(MAX_CHARS));
    assert!(err(&long).message.contains("at most"));
    let fits = format!("a{}", " ".repeat(MAX_CHARS - 1));
    assert_eq!(eval(&fits), 0.5);
}

// ---------------------------------------------------------------------------
// Units and constants.

#[test]
fn unit_literals_are_converted_to_si() {
    close(eval("1 [lbf]"), LBF);
    close(eval("1300 [lbf]"), 1300.0 * LBF);
    close(eval("1 [ft]"), 0.3048);
    close(eval("9.81 [m/s^2]"), 9.81);
    close(eval("2 [-]"), 2.0);
    assert_eq!(dim("1 [lbf]"), dims::FORCE.exps);
    assert_eq!(dim("9.81 [m/s^2]"), dims::ACCELERATION.exps);
    assert_eq!(dim("1 [-]"), [0; 5]);
    assert_eq!(dim("1 [deg]"), dims::ANGLE.exps);
    close(eval("180 [deg]"), std::f64::consts::PI);
    // A unit literal binds to its number before `^`: (2 m)^2.
    close(eval("2 [m]^2"), 4.0);
    assert_eq!(dim("2 [m]^2"), dims::AREA.exps);
}

#[test]
fn unknown_units_are_errors_at_the_unit() {
    let e = err_at("1 [furlong] + x", "[furlong]");
    assert!(e.message.contains("furlong"), "{e}");
    err_at("1 [] + 1", "[]");
    err_at("1 [m/] + 1", "[m/]");
}

#[test]
fn offset_temperatures_are_readings_not_operands() {
    // Alone, compared, or a branch of if: a reading, converted affinely.
    close(eval("32 [degF]"), 273.15);
    close(eval("-40 [degF]"), 233.15);
    close(eval("0 [degC]"), 273.15);
    assert_eq!(eval("if(T > 80 [degF], 1, 0)"), 1.0);
    assert_eq!(eval("if(T > 90 [degF], 1, 0)"), 0.0);
    close(eval("if(a > 0, 32 [degF], T)"), 273.15);
    let c = compile_comparison("T <= 100 [degF]", &scope()).unwrap();
    assert!(c.holds(&VALUES));
    // In arithmetic: refused, pointing at the literal.
    let e = err_at("T + 10 [degF]", "[degF]");
    assert!(e.help.as_deref().unwrap().contains("degR"), "{e}");
    err_at("2 * 0 [degC]", "[degC]");
    err_at("if(T > 80 [degF], 1 [degC], T) + T", "[degC]");
    // Intervals are fine anywhere.
    close(eval("T + 9 [degR]"), 305.0);
    close(eval("T + 5 [K]"), 305.0);
}

#[test]
fn constants() {
    assert_eq!(eval("pi"), std::f64::consts::PI);
    assert_eq!(eval("e"), std::f64::consts::E);
    assert_eq!(eval("g0"), STANDARD_GRAVITY);
    assert_eq!(dim("g0"), dims::ACCELERATION.exps);
    assert_eq!(eval("sigma"), STEFAN_BOLTZMANN);
    let (exps, conv) = crate::units::parse("W/(m^2 K^4)").unwrap();
    assert_eq!(dim("sigma"), exps);
    assert_eq!(conv.scale, 1.0);
    // σT⁴ is a heat flux.
    assert_eq!(dim("sigma * T^4"), dims::HEAT_FLUX.exps);
    // g0 is the lbf's own gravity: 1 lb × g0 = 1 lbf.
    close(eval("1 [lb] * g0"), LBF);
}

#[test]
fn scope_rules() {
    let mut s = Scope::new();
    let a = s.add("a", [0; 5]).unwrap();
    let b = s.add("min", [1, 0, 0, 0, 0]).unwrap();
    assert_eq!((a.index(), b.index()), (0, 1));
    assert_eq!(s.add("a", [0; 5]), Err(ScopeError::Duplicate("a".into())));
    assert_eq!(s.add("pi", [0; 5]), Err(ScopeError::Reserved("pi".into())));
    assert_eq!(
        s.add("sigma", [0; 5]),
        Err(ScopeError::Reserved("sigma".into()))
    );
    assert_eq!(s.add("1x", [0; 5]), Err(ScopeError::NotAName("1x".into())));
    assert_eq!(s.add("", [0; 5]), Err(ScopeError::NotAName("".into())));
    assert_eq!(
        s.add("t f", [0; 5]),
        Err(ScopeError::NotAName("t f".into()))
    );
    assert!(s.add("_t9", [0; 5]).is_ok());
    assert_eq!(s.len(), 3);
    assert!(!s.is_empty() && Scope::new().is_empty());
    assert_eq!(s.get("min"), Some((b, [1, 0, 0, 0, 0])));
    assert_eq!(s.get("nope"), None);
    // A name equal to a function is a value; a call is still the function.
    let f = compile("min + min(min, 2 [m])", &s).unwrap();
    assert_eq!(f.eval(&[0.0, 3.0, 0.0]), 5.0);
    assert_eq!(f.slots(), &[b]);
}

#[test]
fn slots_are_listed_once_in_order() {
    let s = scope();
    let c = compile("c + a*a + c", &s).unwrap();
    let idx: Vec<usize> = c.slots().iter().map(|s| s.index()).collect();
    assert_eq!(idx, vec![0, 2]);
    assert!(compile("1 + pi", &s).unwrap().slots().is_empty());
    // Only as many values as the highest slot read are needed.
    assert_eq!(c.eval(&[1.0, 0.0, 2.0]), 5.0);
}

#[test]
#[should_panic(expected = "formula reads slot 2 of 2 values")]
fn too_few_values_panic_with_a_message() {
    compile("c", &scope()).unwrap().eval(&[1.0, 2.0]);
}

// ---------------------------------------------------------------------------
// Dimension rules: each with a positive and a negative case.

#[test]
fn sums_need_one_dimension() {
    assert_eq!(dim("x + y - 1 [ft]"), dims::LENGTH.exps);
    let e = err_at("F + t", "F + t");
    assert_eq!(e.message, "dimension mismatch: force [N] + time [s]");
    let e = err_at("a - x", "a - x");
    assert_eq!(
        e.message,
        "dimension mismatch: dimensionless quantity [-] - length [m]"
    );
    // A dimension casebook has no name for is written out.
    let e = err("x*t + 1");
    assert_eq!(
        e.message,
        "dimension mismatch: length*time [m s] + dimensionless quantity [-]"
    );
}

#[test]
fn products_add_exponents() {
    assert_eq!(dim("F / A"), dims::PRESSURE.exps);
    assert_eq!(dim("m * x / t^2"), dims::FORCE.exps);
    assert_eq!(dim("x / x"), [0; 5]);
    assert_eq!(dim("1 / t"), dims::FREQUENCY.exps);
    // Exponents beyond i8 are an error, not a wrap.
    let e = err("(x^100) * (x^100)");
    assert!(e.message.contains("out of range"), "{e}");
    assert!(err("(1/x^100) / (x^100)").message.contains("out of range"));
    let mut s = Scope::new();
    s.add("w", [-128, 0, 0, 0, 0]).unwrap();
    assert_eq!(compile("w / w", &s).unwrap().dimension(), [0; 5]);
    assert!(
        compile("w / 1 [m]", &s)
            .unwrap_err()
            .message
            .contains("out of range")
    );
    assert!(
        compile("w * w", &s)
            .unwrap_err()
            .message
            .contains("out of range")
    );
    assert_eq!(compile("w * 1 [m]", &s).unwrap().dimension()[0], -127);
}

#[test]
fn powers_of_quantities() {
    assert_eq!(dim("x^2"), dims::AREA.exps);
    assert_eq!(dim("A^0.5"), dims::LENGTH.exps);
    assert_eq!(dim("V^(1/3)"), dims::LENGTH.exps);
    assert_eq!(dim("x^(2*1)"), dims::AREA.exps);
    assert_eq!(dim("x^0"), [0; 5]);
    assert_eq!(dim("x^-1"), dims::CURVATURE.exps);
    close(eval("A^0.5"), 2.0);
    close(eval("V^(1/3)"), 3.0);
    // Not whole.
    let e = err_at("x^0.5 + 1", "x^0.5");
    assert!(e.message.contains("length [m] to the power 0.5"), "{e}");
    err_at("V^0.5", "V^0.5");
    // Not constant.
    let e = err_at("x^n", "n");
    assert!(e.message.contains("constant power"), "{e}");
    err_at("x^(2*a)", "(2*a)");
    // Out of range.
    assert!(err("x^200").message.contains("in range"));
    // A dimensionless base takes a named exponent.
    close(eval("b^n"), 8.0);
    close(eval("a^b"), 0.25);
    // A dimensional exponent is always wrong.
    let e = err_at("b^x", "x");
    assert!(e.message.contains("exponent must be dimensionless"), "{e}");
    err_at("2^(1 [s])", "(1 [s])");
}

#[test]
fn transcendental_functions_need_plain_numbers() {
    for f in ["exp", "ln", "log10", "sinh", "cosh", "tanh"] {
        assert_eq!(dim(&format!("{f}(a)")), [0; 5], "{f}");
        assert_eq!(dim(&format!("{f}(x/y)")), [0; 5], "{f}");
        let text = format!("{f}(x)");
        let e = err_at(&text, "x");
        assert_eq!(
            e.message,
            format!("`{f}` needs a dimensionless argument, found length [m]")
        );
        err_at(&format!("{f}(alpha)"), "alpha");
    }
}

#[test]
fn trigonometry_takes_angles_and_gives_angles() {
    for f in ["sin", "cos", "tan"] {
        assert_eq!(dim(&format!("{f}(alpha)")), [0; 5]);
        assert_eq!(dim(&format!("{f}(a)")), [0; 5]);
        assert_eq!(dim(&format!("{f}(30 [deg])")), [0; 5]);
        let e = err_at(&format!("1 + {f}(t)"), "t");
        assert!(
            e.message.contains("an angle or a dimensionless argument"),
            "{e}"
        );
    }
    close(eval("sin(30 [deg])"), (30f64).to_radians().sin());
    for f in ["asin", "acos", "atan"] {
        assert_eq!(dim(&format!("{f}(a)")), dims::ANGLE.exps);
        err_at(&format!("{f}(alpha)"), "alpha");
        err_at(&format!("{f}(x)"), "x");
    }
    assert_eq!(dim("atan2(x, y)"), dims::ANGLE.exps);
    assert_eq!(dim("atan2(a, b)"), dims::ANGLE.exps);
    assert_eq!(dim("alpha + asin(a)"), dims::ANGLE.exps);
    let e = err_at("atan2(x, t)", "t");
    assert_eq!(
        e.message,
        "dimension mismatch in `atan2`: length [m] and time [s]"
    );
    // An angle is not a plain number (strip it with / 1 [rad]).
    err_at("asin(a) + 1", "asin(a) + 1");
    assert_eq!(dim("asin(a) / 1 [rad] + 1"), [0; 5]);
}

#[test]
fn roots_divide_exponents() {
    assert_eq!(dim("sqrt(A)"), dims::LENGTH.exps);
    assert_eq!(dim("sqrt(F / (m / x))"), dims::VELOCITY.exps);
    assert_eq!(dim("cbrt(V)"), dims::LENGTH.exps);
    assert_eq!(dim("sqrt(a)"), [0; 5]);
    let e = err_at("sqrt(x)", "x");
    assert!(e.message.contains("even exponents"), "{e}");
    let e = err_at("cbrt(A)", "A");
    assert!(e.message.contains("divisible by 3"), "{e}");
    err_at("cbrt(x*x*x*t)", "x*x*x*t");
    err_at("sqrt(x^-1)", "x^-1");
}

#[test]
fn abs_keeps_and_floor_refuses_quantities() {
    assert_eq!(dim("abs(F)"), dims::FORCE.exps);
    assert_eq!(dim("abs(a)"), [0; 5]);
    assert_eq!(eval("abs(-3 [m])"), 3.0);
    assert_eq!(dim("floor(a)"), [0; 5]);
    assert_eq!(dim("ceil(x / 1 [m])"), [0; 5]);
    let e = err_at("floor(x)", "x");
    assert!(
        e.help.as_deref().unwrap().contains("depends on its unit"),
        "{e}"
    );
    err_at("ceil(t)", "t");
}

#[test]
fn min_max_hypot_need_one_dimension() {
    assert_eq!(dim("min(x, y)"), dims::LENGTH.exps);
    assert_eq!(dim("max(x, y, 1 [ft])"), dims::LENGTH.exps);
    assert_eq!(dim("hypot(x, y)"), dims::LENGTH.exps);
    assert_eq!(eval("min(x, y, 1 [ft])"), 0.3048);
    assert_eq!(eval("max(x, y, 1 [ft])"), 2.5);
    assert_eq!(eval("max(1, 5, 3, 2)"), 5.0);
    assert_eq!(eval("min(4, 5, 3, 2)"), 2.0);
    let e = err_at("min(x, y, t)", "t");
    assert_eq!(
        e.message,
        "dimension mismatch in `min`: length [m] and time [s]"
    );
    err_at("max(F, x)", "x");
    err_at("hypot(x, A)", "A");
}

#[test]
fn min_and_max_propagate_nan() {
    let s = scope();
    let mut v = VALUES;
    v[0] = f64::NAN;
    for text in ["min(a, b)", "min(b, a)", "max(a, b)", "max(b, a)"] {
        assert!(compile(text, &s).unwrap().eval(&v).is_nan(), "{text}");
    }
    assert_eq!(eval("min(-1, 1)"), -1.0);
    assert_eq!(eval("max(-1, 1)"), 1.0);
    assert_eq!(eval("min(2, 2)"), 2.0);
    assert_eq!(eval("max(2, 2)"), 2.0);
}

#[test]
fn if_needs_a_comparison_and_matching_branches() {
    assert_eq!(eval("if(x > y, 1, 2)"), 2.0);
    assert_eq!(eval("if(x < y, 1, 2)"), 1.0);
    assert_eq!(dim("if(a > 0, x, y)"), dims::LENGTH.exps);
    for (op, expected) in [
        ("<", 1.0),
        ("<=", 1.0),
        (">", 0.0),
        (">=", 0.0),
        ("==", 0.0),
        ("!=", 1.0),
    ] {
        assert_eq!(eval(&format!("if(x {op} y, 1, 0)")), expected, "{op}");
        assert_eq!(
            eval(&format!("if(x {op} x, 1, 0)")),
            f64::from(op.contains('=') && op != "!="),
            "{op} equal"
        );
        // Folded at compile time when constant: the same answer.
        assert_eq!(
            eval(&format!("if(1.5 {op} 2.5, 1, 0)")),
            expected,
            "{op} constant"
        );
    }
    let e = err_at("if(x > t, 1, 2)", "x > t");
    assert_eq!(e.message, "dimension mismatch: length [m] > time [s]");
    let e = err_at("if(a > 0, x, t)", "x, t");
    assert!(e.message.contains("length [m] and time [s]"), "{e}");
    let e = err_at("if(a, 1, 2)", "a");
    assert!(e.message.contains("must be a comparison"), "{e}");
    err_at("if(a > 0, 1)", "if(a > 0, 1)");
    err_at("if(a > 0, b > 0, 1)", ">");
    err_at("if(a < b < c, 1, 2)", "<");
    // Only the chosen branch runs; a NaN condition takes the else branch.
    assert_eq!(eval("if(a > 0, 1, ln(-1))"), 1.0);
    let mut v = VALUES;
    v[0] = f64::NAN;
    let f = compile("if(a > 0, 1, 2) + if(a != 0, 10, 20)", &scope()).unwrap();
    assert_eq!(f.eval(&v), 12.0);
    // Nested.
    assert_eq!(eval("if(a > 1, 1, if(b > 1, 2, 3)) * 10"), 20.0);
    assert_eq!(eval("if(a < 1, if(b > 3, 1, 2), 3) + 1"), 3.0);
}

#[test]
fn comparisons_for_requirements() {
    let s = scope();
    let c = compile_comparison("F <= 1300 [lbf]", &s).unwrap();
    assert_eq!(c.op, CmpOp::Le);
    assert_eq!(c.lhs.dimension(), dims::FORCE.exps);
    assert_eq!(c.rhs.dimension(), dims::FORCE.exps);
    assert_eq!(c.lhs.eval(&VALUES), 100.0);
    close(c.rhs.eval(&VALUES), 1300.0 * LBF);
    assert!(c.holds(&VALUES));
    assert!(!compile_comparison("x > y", &s).unwrap().holds(&VALUES));
    assert!(
        compile_comparison("x >= 1.5 [m]", &s)
            .unwrap()
            .holds(&VALUES)
    );
    assert!(compile_comparison("x < y", &s).unwrap().holds(&VALUES));
    let text = "F < t";
    let e = compile_comparison(text, &s).unwrap_err();
    assert_eq!(e.message, "dimension mismatch: force [N] < time [s]");
    assert_eq!(e.snippet(text), "F < t");
    let text = "x + y";
    let e = compile_comparison(text, &s).unwrap_err();
    assert_eq!(e.snippet(text), "x + y");
    assert!(e.message.contains("compares two values"));
    let text = "x == y";
    let e = compile_comparison(text, &s).unwrap_err();
    assert_eq!(e.snippet(text), "==");
    let text = "x != y";
    assert_eq!(
        compile_comparison(text, &s).unwrap_err().snippet(text),
        "!="
    );
    let text = "a < b < c";
    assert_eq!(compile_comparison(text, &s).unwrap_err().snippet(text), "<");
    // The sides' own errors come through.
    let text = "sqrt(x) < y";
    assert_eq!(compile_comparison(text, &s).unwrap_err().snippet(text), "x");
}

#[test]
fn declared_units() {
    let s = scope();
    let f = compile("m * g0", &s).unwrap();
    let conv = check_declared(&f, "lbf").unwrap();
    close(conv.from_si(LBF), 1.0);
    assert_eq!(check_declared(&f, " N ").unwrap(), Conversion::IDENTITY);
    let e = check_declared(&f, "s").unwrap_err();
    assert_eq!(
        e.message,
        "the expression is a force [N] but the column is declared in s (time)"
    );
    assert!(e.help.as_deref().unwrap().contains("lbf"));
    let text = "m * g0";
    assert_eq!(e.snippet(text), text);
    let ratio = compile("x / y", &s).unwrap();
    assert_eq!(check_declared(&ratio, "-").unwrap(), Conversion::IDENTITY);
    let e = check_declared(&ratio, "m").unwrap_err();
    assert_eq!(
        e.message,
        "the expression is a dimensionless quantity [-] but the column is declared in m (length)"
    );
    let area = compile("x*y", &s).unwrap();
    let e = check_declared(&area, "-").unwrap_err();
    assert!(
        e.message.starts_with("the expression is an area [m^2]"),
        "{e}"
    );
    assert!(
        check_declared(&area, "furlong")
            .unwrap_err()
            .message
            .contains("furlong")
    );
    let e = check_declared(&area, "").unwrap_err();
    assert!(e.help.as_deref().unwrap().contains("[m^2]"), "{e}");
    // Temperatures: a lone degF is a reading.
    let t = compile("T", &s).unwrap();
    close(check_declared(&t, "degF").unwrap().from_si(273.15), 32.0);
}

// ---------------------------------------------------------------------------
// Unknown names and functions, arity.

#[test]
fn unknown_names_suggest_the_closest() {
    let mut s = Scope::new();
    for n in ["alpha", "t_f", "CdS", "altitude"] {
        s.add(n, [0; 5]).unwrap();
    }
    let e = compile("2 * alpah", &s).unwrap_err();
    assert_eq!(e.message, "unknown name `alpah`");
    assert_eq!(e.help.as_deref(), Some("did you mean `alpha`?"));
    assert_eq!(e.snippet("2 * alpah"), "alpah");
    let help = |t: &str| compile(t, &s).unwrap_err().help.unwrap();
    assert_eq!(help("tf"), "did you mean `t_f`?");
    assert_eq!(help("cds"), "did you mean `CdS`?");
    assert_eq!(help("altitdue"), "did you mean `altitude`?");
    assert_eq!(help("sigam"), "did you mean `sigma`?");
    assert_eq!(help("PI"), "did you mean `pi`?");
    assert_eq!(
        help("sqrt + 1"),
        "`sqrt` is a function: call it as `sqrt(…)`"
    );
    // Too far, or too short to guess: the known names are listed.
    let h = help("zzzzzz");
    assert!(h.starts_with("known names: `alpha`, `t_f`"), "{h}");
    assert!(h.contains("`sigma`"), "{h}");
    assert!(help("q").starts_with("known names"));
}

#[test]
fn unknown_functions_and_arity() {
    let e = err_at("1 + sqr(A)", "sqr");
    assert_eq!(e.message, "unknown function `sqr`");
    assert_eq!(e.help.as_deref(), Some("did you mean `sqrt`?"));
    assert_eq!(
        err("lg10(a)").help.as_deref(),
        Some("did you mean `log10`?")
    );
    assert_eq!(
        err("iff(a > 0, 1, 2)").help.as_deref(),
        Some("did you mean `if`?")
    );
    assert!(
        err("frobnicate(a)")
            .help
            .unwrap()
            .starts_with("functions: sqrt")
    );
    let e = err_at("x(2)", "x");
    assert!(e.help.unwrap().contains("value, not a function"));
    err_at("pi(2)", "pi");
    let e = err_at("1 + atan2(a)", "atan2(a)");
    assert_eq!(e.message, "`atan2` takes 2 arguments, found 1");
    assert_eq!(
        err("sqrt(a, b)").message,
        "`sqrt` takes 1 argument, found 2"
    );
    assert_eq!(
        err("min(a)").message,
        "`min` takes at least 2 arguments, found 1"
    );
    assert_eq!(err("sin()").message, "`sin` takes 1 argument, found 0");
    assert_eq!(err("if(a > b)").message, "`if` takes 3 arguments, found 1");
}

#[test]
fn suggestions_follow_the_shared_rule() {
    // The formula language suggests through `crate::suggest`, like every
    // other reader: these are its cases as the language sees them.
    use crate::suggest::closest;
    let names = ["beta", "bets", "alpha"];
    assert_eq!(closest("betx", names), Some("beta"));
    assert_eq!(closest("bet", names), Some("beta"));
    assert_eq!(closest("ALPHA", names), Some("alpha"));
    assert_eq!(closest("gamma", names), None);
    assert_eq!(closest("b", ["a"]), None);
    assert_eq!(closest("ab", ["a"]), Some("a"));
    assert_eq!(closest("abcde", ["ab"]), None);
}

#[test]
fn quantities_in_words() {
    use super::error::quantity;
    use crate::units::si_symbol;
    assert_eq!(quantity(dims::FORCE.exps), "force [N]");
    assert_eq!(quantity([0; 5]), "dimensionless quantity [-]");
    assert_eq!(quantity([2, 0, -1, 0, 0]), "length^2/time [m^2/s]");
    assert_eq!(si_symbol([0, 0, -1, -1, 0]), "1/(s K)");
    assert_eq!(si_symbol([-1, 1, -2, 0, 1]), "kg rad/(m s^2)");
    assert_eq!(si_symbol([0; 5]), "-");
    assert_eq!(super::check::an("area [m^2]"), "an area [m^2]");
    assert_eq!(super::check::an("force [N]"), "a force [N]");
}

#[test]
fn display_includes_the_help() {
    let e = err("sqr(a)");
    assert_eq!(
        e.to_string(),
        "unknown function `sqr` (help: did you mean `sqrt`?)"
    );
    let e = FormulaError::new((0, 1), "m");
    assert_eq!(e.to_string(), "m");
    assert_eq!(e.snippet(""), "");
}

// ---------------------------------------------------------------------------
// Functions against std.

#[test]
fn functions_match_std() {
    type F = fn(f64) -> f64;
    let one: [(&str, F); 17] = [
        ("sqrt", f64::sqrt),
        ("cbrt", f64::cbrt),
        ("exp", f64::exp),
        ("ln", f64::ln),
        ("log10", f64::log10),
        ("sin", f64::sin),
        ("cos", f64::cos),
        ("tan", f64::tan),
        ("asin", f64::asin),
        ("acos", f64::acos),
        ("atan", f64::atan),
        ("sinh", f64::sinh),
        ("cosh", f64::cosh),
        ("tanh", f64::tanh),
        ("abs", f64::abs),
        ("floor", f64::floor),
        ("ceil", f64::ceil),
    ];
    for (name, f) in one {
        for x in [0.5, -0.3, 1.7, 2.5] {
            let text = format!("{name}(a)");
            let mut v = VALUES;
            v[0] = x;
            let got = compile(&text, &scope()).unwrap().eval(&v);
            let want = f(x);
            assert!(
                got.to_bits() == want.to_bits(),
                "{name}({x}) = {got}, std {want}"
            );
            // Folded at compile time: the same bits.
            let folded = eval(&format!("{name}({x})"));
            assert!(folded.to_bits() == want.to_bits(), "{name}({x}) folded");
        }
    }
    assert_eq!(eval("hypot(3, 4)"), 5.0);
    assert_eq!(eval("hypot(b, c)"), 2f64.hypot(3.0));
    assert_eq!(eval("atan2(b, c)"), 2f64.atan2(3.0));
    assert_eq!(eval("atan2(1, -1)"), 1f64.atan2(-1.0));
    assert_eq!(eval("sin(0.5)"), 0.5f64.sin());
    assert_eq!(eval("b^c"), 8.0);
    assert!(eval("ln(-1)").is_nan());
    assert_eq!(eval("1/0"), f64::INFINITY);
}

#[test]
fn compiled_formulas_are_shareable() {
    fn send_sync<T: Send + Sync + Clone>() {}
    send_sync::<Compiled>();
    send_sync::<Comparison>();
    send_sync::<Scope>();
    let f = compile("a*b + c/b - n", &scope()).unwrap();
    let f2 = f.clone();
    let got = std::thread::spawn(move || f2.eval(&VALUES)).join().unwrap();
    assert_eq!(got, f.eval(&VALUES));
    assert_eq!(got, 0.5 * 2.0 + 3.0 / 2.0 - 3.0);
}

#[test]
fn constant_subexpressions_are_folded() {
    let f = compile("2 * pi * 1 [ft] + x", &scope()).unwrap();
    assert_eq!(f.ops.len(), 3, "{:?}", f.ops);
    let f = compile("sqrt(4) + min(1, 2, 3) + if(1 < 2, 1, ln(0))", &scope()).unwrap();
    assert_eq!(f.ops, vec![eval::Op::Const(4.0)]);
}

// ---------------------------------------------------------------------------
// Property: print a random tree fully parenthesised, read it back, and
// evaluate both ways.

#[derive(Debug, Clone)]
enum Tree {
    Num(f64),
    Name(usize),
    Neg(Box<Tree>),
    Bin(char, Box<Tree>, Box<Tree>),
    F1(&'static str, Box<Tree>),
    F2(&'static str, Box<Tree>, Box<Tree>),
    If(&'static str, Box<Tree>, Box<Tree>, Box<Tree>, Box<Tree>),
}

const NAMES: [&str; 3] = ["a", "b", "c"];

impl Tree {
    fn print(&self) -> String {
        match self {
            // `{:?}` is the shortest round-trip form (`1e-7`, `0.1`).
            // A negative number is parenthesised: `-5^2` would read `-(5^2)`.
            Tree::Num(v) if v.is_sign_negative() => format!("({v:?})"),
            Tree::Num(v) => format!("{v:?}"),
            Tree::Name(i) => NAMES[*i].to_string(),
            Tree::Neg(a) => format!("(-{})", a.print()),
            Tree::Bin(op, a, b) => format!("({} {op} {})", a.print(), b.print()),
            Tree::F1(f, a) => format!("{f}({})", a.print()),
            Tree::F2(f, a, b) => format!("{f}({}, {})", a.print(), b.print()),
            Tree::If(op, l, r, t, e) => format!(
                "if({} {op} {}, {}, {})",
                l.print(),
                r.print(),
                t.print(),
                e.print()
            ),
        }
    }

    fn eval(&self, v: &[f64; 3]) -> f64 {
        match self {
            Tree::Num(x) => *x,
            Tree::Name(i) => v[*i],
            Tree::Neg(a) => -a.eval(v),
            Tree::Bin(op, a, b) => {
                let (a, b) = (a.eval(v), b.eval(v));
                match op {
                    '+' => a + b,
                    '-' => a - b,
                    '*' => a * b,
                    '/' => a / b,
                    _ => a.powf(b),
                }
            }
            Tree::F1(f, a) => {
                let a = a.eval(v);
                match *f {
                    "sqrt" => a.sqrt(),
                    "exp" => a.exp(),
                    "sin" => a.sin(),
                    "abs" => a.abs(),
                    _ => a.tanh(),
                }
            }
            Tree::F2(f, a, b) => {
                let (a, b) = (a.eval(v), b.eval(v));
                if a.is_nan() || b.is_nan() {
                    return f64::NAN;
                }
                // Ties (+0 and -0) go to the second, as in the evaluator.
                match *f {
                    "min" => {
                        if a < b {
                            a
                        } else {
                            b
                        }
                    }
                    "max" => {
                        if a > b {
                            a
                        } else {
                            b
                        }
                    }
                    _ => a.hypot(b),
                }
            }
            Tree::If(op, l, r, t, e) => {
                let (l, r) = (l.eval(v), r.eval(v));
                let holds = match *op {
                    "<" => l < r,
                    "<=" => l <= r,
                    ">" => l > r,
                    ">=" => l >= r,
                    "==" => l == r,
                    _ => l != r,
                };
                if holds { t.eval(v) } else { e.eval(v) }
            }
        }
    }
}

fn tree() -> impl Strategy<Value = Tree> {
    let leaf = prop_oneof![
        (-1e3f64..1e3).prop_map(Tree::Num),
        (0usize..3).prop_map(Tree::Name),
        prop_oneof![Just(0.5), Just(2.0), Just(1e-7), Just(0.0)].prop_map(Tree::Num),
    ];
    leaf.prop_recursive(5, 48, 4, |inner| {
        let b = || inner.clone().prop_map(Box::new);
        prop_oneof![
            b().prop_map(Tree::Neg),
            (
                prop::sample::select(vec!['+', '-', '*', '/', '^']),
                b(),
                b()
            )
                .prop_map(|(op, x, y)| Tree::Bin(op, x, y)),
            (
                prop::sample::select(vec!["sqrt", "exp", "sin", "abs", "tanh"]),
                b()
            )
                .prop_map(|(f, x)| Tree::F1(f, x)),
            (prop::sample::select(vec!["min", "max", "hypot"]), b(), b())
                .prop_map(|(f, x, y)| Tree::F2(f, x, y)),
            (
                prop::sample::select(vec!["<", "<=", ">", ">=", "==", "!="]),
                b(),
                b(),
                b(),
                b()
            )
                .prop_map(|(op, l, r, t, e)| Tree::If(op, l, r, t, e)),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn printed_trees_read_back(t in tree(), v in prop::array::uniform3(-10f64..10.0)) {
        let mut s = Scope::new();
        for n in NAMES {
            s.add(n, [0; 5]).unwrap();
        }
        let text = t.print();
        let compiled = compile(&text, &s).map_err(|e| TestCaseError::fail(format!("{text}: {e}")))?;
        prop_assert_eq!(compiled.dimension(), [0; 5]);
        let want = t.eval(&v);
        let got = compiled.eval(&v);
        if want.is_finite() {
            let tol = 1e-12 * want.abs().max(f64::MIN_POSITIVE);
            prop_assert!((got - want).abs() <= tol, "{}: {} vs {}", text, got, want);
        }
    }

    #[test]
    fn any_text_compiles_or_errs_with_a_span_inside_it(text in "[-+*/^(),<>=! a-c0-9.e\\[\\]ms]{0,40}") {
        let mut s = Scope::new();
        for n in NAMES {
            s.add(n, [0; 5]).unwrap();
        }
        if let Err(e) = compile(&text, &s) {
            prop_assert!(e.span.0 <= e.span.1 && e.span.1 <= text.len(), "{:?} in {:?}", e.span, text);
            prop_assert!(text.is_char_boundary(e.span.0) && text.is_char_boundary(e.span.1));
        }
    }
}
