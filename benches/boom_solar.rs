//! Cost of `boom.solar`: the closed form (Eqs. 10, 15 and bending; expected
//! well under 1 µs) and the nonlinear finite-volume check (dense Newton,
//! O(N³) per iteration; expected ~ms at N = 128).

use casebook::physics::constants::STEFAN_BOLTZMANN;
use casebook::solvers::boom::solar::model::{Boom, Radiation, closed_form, finite_volume};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn boom(k_wall: f64, eps_i: f64) -> Boom {
    Boom {
        d: 0.0127,
        t_wall: 5.08e-5,
        length: 10.0,
        k_wall,
        cte: 17.8e-6,
        alpha_s: 0.5,
        eps_o: 0.3,
        eps_i,
        s: 1361.0,
        sun_angle: 0.5 * std::f64::consts::PI,
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("boom_solar");
    let b = boom(107.0, 0.3);
    g.bench_function("closed_form", |bn| {
        bn.iter(|| closed_form(black_box(&b), Radiation::corrected(STEFAN_BOLTZMANN)))
    });
    for &(k, eps_i) in &[(107.0, 0.3), (0.2, 0.0)] {
        for &n in &[64usize, 128, 256] {
            let b = boom(k, eps_i);
            g.bench_function(format!("finite_volume k={k} eps_i={eps_i} N={n}"), |bn| {
                bn.iter(|| finite_volume(black_box(&b), STEFAN_BOLTZMANN, n).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
