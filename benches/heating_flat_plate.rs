//! One radiation-equilibrium flat-plate point per method (perfect gas, each
//! method's default incompressible law, Colburn analogy): the target is
//! ≤ 5 µs per point.

use casebook::physics::gas::PerfectGas;
use casebook::solvers::heating::analogy::Analogy;
use casebook::solvers::heating::flat_plate::model::{Setup, Station};
use casebook::solvers::heating::methods::Method;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let gas = PerfectGas::air();
    let mut group = c.benchmark_group("heating_radiation_equilibrium");
    for method in Method::ALL {
        let setup = Setup::new(
            &gas,
            method,
            method.default_law(),
            Analogy::Colburn,
            7.0,
            220.0,
            1000.0,
            Station::ReynoldsNumber(1e7),
            None,
        )
        .unwrap();
        group.bench_function(method.name(), |b| {
            b.iter(|| {
                black_box(&setup)
                    .radiation_equilibrium(black_box(0.85))
                    .unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
