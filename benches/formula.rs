//! Formula evaluation: a compiled `a*b + c/d - f` (`e` is the constant) over 1,000 cases per
//! iteration (target: at least 10^7 evaluations per second on one core),
//! a formula with a function, a power and an `if`, and the cost of compiling.

use casebook::formula::{Scope, compile};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;

const CASES: usize = 1000;

fn scope() -> Scope {
    let mut s = Scope::new();
    for n in ["a", "b", "c", "d", "f"] {
        s.add(n, [0; 5]).expect("distinct names");
    }
    s
}

/// Five values per case, all different, none zero.
fn cases() -> Vec<[f64; 5]> {
    (0..CASES)
        .map(|i| {
            let x = i as f64;
            [1.0 + x, 2.0 + 0.5 * x, 3.0 - 0.001 * x, 0.5 + x, 1e-3 * x]
        })
        .collect()
}

fn formula(c: &mut Criterion) {
    let s = scope();
    let cases = cases();
    let mut g = c.benchmark_group("formula");
    g.throughput(Throughput::Elements(CASES as u64));
    for (name, text) in [
        ("four_operators_x1000", "a*b + c/d - f"),
        ("sqrt_power_if_x1000", "sqrt(a*b) + c^2 - if(d > f, d, f)"),
    ] {
        let f = compile(text, &s).expect("compiles");
        g.bench_function(name, |bench| {
            bench.iter(|| {
                let mut sum = 0.0;
                for v in &cases {
                    sum += f.eval(black_box(v));
                }
                sum
            })
        });
    }
    g.finish();
    c.bench_function("formula/compile", |bench| {
        bench.iter(|| compile(black_box("sqrt(a*b) + c^2 - if(d > f, d, f)"), &s).is_ok())
    });
}

criterion_group!(benches, formula);
criterion_main!(benches);
