//! Sampled matrices: drawing, solving and summarising 10,000 two-body samples
//! (the bundled example's size; target: under 1 s of solving on 2 cores), and
//! 1,000,000 `parachute.linear` samples through parse + solve + results.csv +
//! statistics (the scale target of plain runs: ≤ 3 s on 2 cores).

use casebook::batch;
use casebook::matrix::{self, Limits};
use casebook::report::{dispersion, results};
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use std::path::Path;

const TWO_BODY: &str = "# samples: 10000\n# seed: 1965\n\
case,solver,altitude [ft],q [psf],m1 [lb],m2 [lb],k [lbf/ft],CdS [ft^2],t_f [s],n [-],t_end_tf [-]\n\
sea_level,parachute.two_body,0,normal:40:2,uniform:3.6:4.4,1000,normal:500:50,10,normal:0.1:0.01,triangular:1.5:2:2.5,3\n";

const LINEAR: &str = "# samples: 1000000\n# sampling: lhs\n\
case,solver,n [-],tf_T [-]\nd,parachute.linear,triangular:1:2:4,lognormal:0.5:0.6\n";

fn parse(text: &str) -> matrix::Matrix {
    matrix::parse(Path::new("bench.csv"), text.as_bytes(), &Limits::default()).expect("parses")
}

fn dispersion(c: &mut Criterion) {
    let mut g = c.benchmark_group("dispersion");
    g.sample_size(10);
    g.bench_function("two_body_10k_draw", |b| {
        b.iter(|| parse(TWO_BODY).cases.len())
    });
    g.bench_function("two_body_10k_solve", |b| {
        b.iter_batched(
            || parse(TWO_BODY),
            |m| batch::solve(m, &|_| {}).ok_count(),
            BatchSize::LargeInput,
        )
    });
    let solved = batch::solve(parse(TWO_BODY), &|_| {});
    g.bench_function("two_body_10k_statistics", |b| {
        b.iter(|| dispersion::analyse(&solved).len())
    });
    g.bench_function("linear_1M_parse_solve_write_statistics", |b| {
        b.iter(|| {
            let r = batch::solve(parse(LINEAR), &|_| {});
            results::write_csv(&r, std::io::sink()).expect("writes");
            let s = dispersion::analyse(&r);
            dispersion::write_stats_csv(&s, std::io::sink()).expect("writes");
            s.len()
        })
    });
    g.finish();
}

criterion_group!(benches, dispersion);
criterion_main!(benches);
