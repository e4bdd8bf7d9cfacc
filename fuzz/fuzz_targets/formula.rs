//! Formula text → compiled formula (or an error whose span lies in the
//! text), as a let, a requirement and a requirement with statistics; a
//! compiled formula is evaluated on a few slot values. Nothing may panic,
//! and evaluation must end (the stack and instruction count are bounded).
#![no_main]
use casebook::formula::{self, Scope};
use libfuzzer_sys::fuzz_target;

fn scope() -> Scope {
    let mut s = Scope::new();
    for (name, exps) in [
        ("F", [1, 1, -2, 0, 0]),
        ("t", [0, 0, 1, 0, 0]),
        ("x", [0; 5]),
        ("A", [2, 0, 0, 0, 0]),
        ("T", [0, 0, 0, 1, 0]),
        ("th", [0, 0, 0, 0, 1]),
    ] {
        s.add(name, exps).expect("a valid scope");
    }
    s
}

fn span_ok(e: &formula::FormulaError, text: &str) {
    assert!(e.span.0 <= e.span.1 && e.span.1 <= text.len().max(formula::MAX_CHARS));
    let _ = e.snippet(text);
    let _ = e.to_string();
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let scope = scope();
    let values = [1.5, -2.0, 0.0, 300.0, 1e300, f64::NAN];
    let mut slots = vec![0.0; scope.len()];
    match formula::compile(text, &scope) {
        Ok(c) => {
            for v in values {
                slots.iter_mut().for_each(|s| *s = v);
                let _ = c.eval(&slots);
            }
            let _ = formula::check_declared(&c, "lbf");
            let _ = formula::check_declared(&c, "-");
        }
        Err(e) => span_ok(&e, text),
    }
    for stats in [false, true] {
        match formula::compile_requirement(text, &scope, stats) {
            Ok(r) => {
                assert!(stats || r.statistics.is_empty());
                for v in values {
                    // One slot per statistic after the scope's.
                    let slots = vec![v; scope.len() + r.statistics.len()];
                    let _ = r.comparison.holds(&slots);
                }
            }
            Err(e) => span_ok(&e, text),
        }
    }
});
