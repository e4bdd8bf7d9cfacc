//! Cost of one `parachute.linear` amplification-factor evaluation.
//! Targets: integer n (closed form) ≤ 1 µs, real n (general path) ≤ 20 µs.
//! The general path is dearest for 0.5 ≲ t_f/T ≲ 5.7, where a = 2π t_f/T falls
//! in the Gauss–Legendre march (n + 3 < a < 36).

use casebook::solvers::parachute::linear::model::amplification;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("parachute_linear");
    for &tf in &[0.01, 1.0, 5.0, 100.0] {
        for &n in &[2.0, 4.0] {
            g.bench_function(format!("integer n={n} tf_T={tf}"), |b| {
                b.iter(|| amplification(black_box(n), black_box(tf)).unwrap())
            });
        }
        for &n in &[0.5, 2.5] {
            g.bench_function(format!("real n={n} tf_T={tf}"), |b| {
                b.iter(|| amplification(black_box(n), black_box(tf)).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
