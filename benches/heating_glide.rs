//! One `heating.glide` case (α = 30°, Spalding–Chi, equilibrium air, full
//! peak search) and its building blocks: an equilibrium-air (p, T) state and
//! an equilibrium-air oblique shock. Target: ≤ 20 ms per glide case.

use casebook::physics::equilibrium_air::EquilibriumAir;
use casebook::physics::gas::GasModel;
use casebook::physics::shock;
use casebook::solvers::heating::analogy::Analogy;
use casebook::solvers::heating::glide::model::{GasKind, GlideCase};
use casebook::solvers::heating::glide::{
    DEFAULT_LENGTH, DEFAULT_V_MAX, DEFAULT_V_MIN, DEFAULT_WING_LOADING, SCAN_POINTS,
};
use casebook::solvers::heating::methods::Method;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let eq = EquilibriumAir;
    c.bench_function("equilibrium_air state_pt 1 atm 4000 K", |b| {
        b.iter(|| {
            eq.state_pt(black_box(101_325.0), black_box(4000.0))
                .unwrap()
        })
    });
    let up = eq.state_pt(25.0, 250.0).unwrap();
    c.bench_function("equilibrium_air oblique shock 5.5 km/s 30 deg", |b| {
        b.iter(|| shock::oblique(&eq, &up, black_box(5500.0), 30f64.to_radians()).unwrap())
    });
    let case = GlideCase {
        gas: &eq,
        kind: GasKind::Equilibrium,
        method: Method::SpaldingChi,
        law: Method::SpaldingChi.default_law(),
        analogy: Analogy::Colburn,
        alpha: 30f64.to_radians(),
        wing_loading: DEFAULT_WING_LOADING,
        length: DEFAULT_LENGTH,
        emissivity: 0.85,
        re_onset: 1e6,
        re_turb: 2e6,
        corr3d: 0.13 * 30.0 / 50.0,
        v_min: DEFAULT_V_MIN,
        v_max: DEFAULT_V_MAX,
        scan: SCAN_POINTS,
        x_station: None,
    };
    c.bench_function(
        "heating.glide one case (30 deg, spalding_chi, equilibrium)",
        |b| b.iter(|| black_box(&case).peak().unwrap()),
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
