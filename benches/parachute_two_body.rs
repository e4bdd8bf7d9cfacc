//! Cost of one `parachute.two_body` case: the bundled Fig. 3 system at
//! 100,000 ft, integrated over full inflation plus 5 natural periods at
//! rtol 1e-9 (with the decrement measurement and a 240-point force history,
//! as the solver does), with Dormand–Prince 8(5,3). About 70 µs on a shared
//! 2-core VM at load 5; `benches/two_body_scipy.sh` compares 400 cases with
//! SciPy's `solve_ivp` case for case.
//!
//! Also the whole pipeline on a 10,000-case altitude × mass-ratio sweep:
//! parse + solve (rayon, all cores) + write results.csv (to a sink).

use casebook::batch;
use casebook::matrix::{self, Limits};
use casebook::physics::atmosphere;
use casebook::report::results;
use casebook::solvers::parachute::two_body::model::{Params, solve};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;

fn fig3_high() -> Params {
    let (ft, lb, lbf) = (0.3048, 0.453_592_37, 4.448_221_615_260_5);
    let rho = atmosphere::density(100_000.0 * ft).unwrap();
    let q = 40.0 * lbf / (ft * ft);
    let mut p = Params {
        rho,
        v_s: (2.0 * q / rho).sqrt(),
        m1: 4.0 * lb,
        m2: 1000.0 * lb,
        k: 500.0 * lbf / ft,
        cds: 10.0 * ft * ft,
        t_f: 0.1,
        n: 2.0,
        t_end: 0.0,
        gamma: None,
        slack: false,
        rtol: 1e-9,
        samples: 240,
    };
    p.t_end = p.t_f + 5.0 * p.period();
    p
}

fn one_case(c: &mut Criterion) {
    let p = fig3_high();
    let mut g = c.benchmark_group("parachute_two_body");
    g.bench_function("fig3_100kft_5_cycles_rtol1e-9", |b| {
        b.iter(|| solve(black_box(&p)).unwrap().e_max)
    });
    g.finish();
}

/// 100 altitudes × 100 payload masses of the Fig. 3 system.
fn sweep_matrix() -> Vec<u8> {
    let s = "case,solver,altitude [ft],q [psf],m1 [lb],m2 [lb],k [lbf/ft],CdS [ft^2],t_f [s],n [-]\n\
             sweep,parachute.two_body,lin:0:150000:100,40,4,log:10:10000:100,500,10,0.1,2\n";
    s.as_bytes().to_vec()
}

fn pipeline(c: &mut Criterion) {
    let bytes = sweep_matrix();
    let mut g = c.benchmark_group("pipeline");
    g.sample_size(10);
    g.bench_function("parachute_two_body_10k_altitude_x_mass_ratio", |b| {
        b.iter(|| {
            let m =
                matrix::parse(Path::new("bench.csv"), &bytes, &Limits::default()).expect("parses");
            assert_eq!(m.cases.len(), 10_000);
            let r = batch::solve(m, &|_| {});
            results::write_csv(&r, std::io::sink()).expect("writes");
            r.ok_count()
        })
    });
    g.finish();
}

criterion_group!(benches, one_case, pipeline);
criterion_main!(benches);
