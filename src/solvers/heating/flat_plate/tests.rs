use super::*;
use crate::physics::constants::STEFAN_BOLTZMANN;
use crate::physics::gas::sutherland_viscosity;
use crate::solvers::heating::analogy::Analogy;
use crate::solvers::heating::incompressible::IncompressibleLaw;
use crate::solvers::heating::methods::Method;
use proptest::prelude::*;

fn gas() -> PerfectGas {
    PerfectGas::air()
}

fn setup<'g>(
    g: &'g PerfectGas,
    method: Method,
    law: IncompressibleLaw,
    mach: f64,
    t_e: f64,
    station: Station,
    recovery: Option<f64>,
) -> Setup<'g> {
    Setup::new(
        g,
        method,
        law,
        Analogy::Colburn,
        mach,
        t_e,
        2000.0,
        station,
        recovery,
    )
    .unwrap()
}

/// M → 0 with T_w = T_e: every method reduces exactly to its incompressible
/// law (Fc = 1, F_Rx = 1: h* = h′ = h_e, the Van Driest integral I = 1, the
/// Spalding–Chi and White–Christoph ratios are 1) — checked at M = 0 to 1e-14
/// and, with an adiabatic wall, at M = 1e-3 to 1e-5 (the compressibility
/// terms are O(M²) = 1e-6 times coefficients ≤ 2).
#[test]
fn m_to_zero_limit_is_the_incompressible_law() {
    let g = gas();
    for method in Method::ALL {
        for law in IncompressibleLaw::ALL {
            for re in [1e5, 1e7, 1e9] {
                let want = law.cf(re).unwrap();
                let s = setup(
                    &g,
                    method,
                    law,
                    0.0,
                    250.0,
                    Station::ReynoldsNumber(re),
                    None,
                );
                let p = s.at_wall_temperature(250.0).unwrap();
                assert!(
                    (p.corr.cf / want - 1.0).abs() < 1e-14,
                    "{} {} M=0: {} vs {want}",
                    method.name(),
                    law.name(),
                    p.corr.cf
                );
                assert!((p.corr.fc - 1.0).abs() < 1e-14 && (p.corr.f_rx - 1.0).abs() < 1e-14);
                let s = setup(
                    &g,
                    method,
                    law,
                    1e-3,
                    250.0,
                    Station::ReynoldsNumber(re),
                    None,
                );
                let p = s.solve(Wall::RatioToRecovery(1.0)).unwrap();
                assert!(
                    (p.corr.cf / want - 1.0).abs() < 1e-5,
                    "{} {} M=1e-3: {} vs {want}",
                    method.name(),
                    law.name(),
                    p.corr.cf
                );
            }
        }
    }
}

/// Van Driest II Fc at an adiabatic wall, γ = 1.4 — the published values
/// quoted in the issue (4 significant digits: tolerance half a unit in the
/// last digit). They hold for r = Pr^(1/3) = 0.72^(1/3) = 0.89628 (the
/// "0.896" is that value rounded): with r = 0.896 exactly, M = 5, 7, 10 give
/// 3.512, 5.662, 9.998 — off in the 4th digit. These are Fc values; F_Rx = (μ_e/μ_w)/Fc depends on the
/// viscosity law and T_e, for which no published values were given, so F_Rx
/// is checked against that definition with Sutherland's law (1e-13).
#[test]
fn van_driest_ii_published_fc() {
    let g = gas();
    for (m, fc, tol) in [
        (2.0, 1.452, 5e-4),
        (5.0, 3.513, 5e-4),
        (7.0, 5.663, 5e-4),
        (10.0, 10.00, 5e-3),
    ] {
        let s = setup(
            &g,
            Method::VanDriestII,
            IncompressibleLaw::KarmanSchoenherr,
            m,
            220.0,
            Station::ReynoldsNumber(1e7),
            None,
        );
        assert!((s.recovery - 0.896).abs() < 5e-4);
        let p = s.solve(Wall::RatioToRecovery(1.0)).unwrap();
        assert!(
            (p.corr.fc - fc).abs() <= tol,
            "M {m}: Fc {} vs {fc}",
            p.corr.fc
        );
        let f_rx = sutherland_viscosity(220.0) / sutherland_viscosity(s.t_aw) / p.corr.fc;
        assert!((p.corr.f_rx / f_rx - 1.0).abs() < 1e-13);
    }
}

/// Each method by the library's enthalpy path vs the published
/// temperature-form formula hand-coded here (perfect gas, where the two must
/// agree to rounding: 1e-12), at a hypersonic cold wall and a hot wall.
#[test]
fn methods_match_their_temperature_form() {
    let g = gas();
    let (m, t_e, re) = (7.0f64, 220.0f64, 3e7f64);
    let mu = sutherland_viscosity;
    let r = 0.72f64.cbrt();
    let taw = t_e * (1.0 + r * 0.2 * m * m);
    let ks = |re: f64| IncompressibleLaw::KarmanSchoenherr.cf(re).unwrap();
    let sg = |re: f64| IncompressibleLaw::SchultzGrunow.cf(re).unwrap();
    for t_w in [300.0, 0.5 * taw, 1.2 * taw] {
        let vd_fc = {
            let a2 = r * 0.2 * m * m * t_e / t_w;
            let b = taw / t_w - 1.0;
            let q = (b * b + 4.0 * a2).sqrt();
            (taw / t_e - 1.0) / (((2.0 * a2 - b) / q).asin() + (b / q).asin()).powi(2)
        };
        // Eckert: T* and Re* = (ρ*/ρ_e)(μ_e/μ*) Re_x; c_f = (ρ*/ρ_e) c_f,SG(Re*).
        let ts = t_e + 0.5 * (t_w - t_e) + 0.22 * (taw - t_e);
        let eck = (t_e / ts) * sg(re * (t_e / ts) * mu(t_e) / mu(ts));
        // Sommer & Short: T′.
        let tp = t_e * (1.0 + 0.035 * m * m + 0.45 * (t_w / t_e - 1.0));
        let ss = (t_e / tp) * ks(re * (t_e / tp) * mu(t_e) / mu(tp));
        // Van Driest II.
        let vd = ks(re * mu(t_e) / mu(t_w) / vd_fc) / vd_fc;
        // Spalding & Chi.
        let frt = (taw / t_e).powf(0.772) * (t_w / t_e).powf(-1.474);
        let sc = ks(re * frt / vd_fc) / vd_fc;
        // White & Christoph, the published explicit formula.
        let s_wc = vd_fc.sqrt();
        let l = (0.06 / s_wc * re * mu(t_e) / mu(t_w) * (t_e / t_w).sqrt()).ln();
        let wc = 0.455 / (s_wc * s_wc * l * l);
        for (method, want) in [
            (Method::Eckert, eck),
            (Method::SommerShort, ss),
            (Method::VanDriestII, vd),
            (Method::SpaldingChi, sc),
            (Method::WhiteChristoph, wc),
        ] {
            let s = setup(
                &g,
                method,
                method.default_law(),
                m,
                t_e,
                Station::ReynoldsNumber(re),
                None,
            );
            let p = s.at_wall_temperature(t_w).unwrap();
            assert!(
                (p.corr.cf / want - 1.0).abs() < 1e-12,
                "{} T_w {t_w}: {} vs {want}",
                method.name(),
                p.corr.cf
            );
            // St = s c_f/2 with s = Pr^(-2/3) (constant Pr), q_w = St ρ u cp ΔT.
            assert!((p.corr.st / (0.5 * 0.72f64.powf(-2.0 / 3.0) * want) - 1.0).abs() < 1e-12);
            let q = p.corr.st * s.cond.edge.rho * s.cond.u_e * g.cp() * (taw - t_w);
            assert!((p.q_w / q - 1.0).abs() < 1e-12);
        }
    }
}

fn radiation_check(s: &Setup<'_>, eps: f64) -> f64 {
    let p = s.radiation_equilibrium(eps).unwrap();
    let rad = eps * STEFAN_BOLTZMANN * p.wall.t.powi(4);
    let resid = (p.q_w - rad).abs() / rad;
    assert!(resid <= 1e-10, "residual {resid:e} at T_w {}", p.wall.t);
    assert!(p.wall.t > 0.0 && p.wall.t < s.t_aw);
    p.wall.t
}

/// The returned radiation-equilibrium T_w is below T_aw and balances the two
/// fluxes to 1e-10 relative (Brent converges T_w to 1e-13 relative; the residual's
/// logarithmic slope is O(5), so ~1e-14 is expected).
#[test]
fn radiation_equilibrium_residual() {
    let g = gas();
    for method in Method::ALL {
        for law in IncompressibleLaw::ALL {
            let s = setup(&g, method, law, 8.0, 250.0, Station::Distance(5.0), None);
            radiation_check(&s, 0.85);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    /// At a fixed random edge state, the radiation-equilibrium T_w satisfies
    /// the balance to 1e-10 and falls strictly as x grows (turbulent heating
    /// decreases along the plate), for every method, law and analogy.
    #[test]
    fn radiation_equilibrium_falls_along_the_plate(
        mach in 0.5f64..15.0,
        t_e in 150.0f64..1500.0,
        log_p in 1.0f64..5.0,
        eps in 0.1f64..=1.0,
        method in 0usize..5,
        law in 0usize..4,
        analogy in 0usize..3,
    ) {
        let g = gas();
        let base = Setup::new(
            &g,
            Method::ALL[method],
            IncompressibleLaw::ALL[law],
            Analogy::ALL[analogy],
            mach,
            t_e,
            10f64.powf(log_p),
            Station::ReynoldsNumber(1e5),
            None,
        ).unwrap();
        let mut prev = f64::INFINITY;
        for k in 0..9 {
            let re = 1e5 * 10f64.powf(0.5 * k as f64);
            let s = base.at_reynolds(re);
            let t = radiation_check(&s, eps);
            prop_assert!(t < prev, "T_w {} not below {} at Re_x {:e}", t, prev, re);
            prev = t;
        }
    }
}

fn run(pairs: &[(&str, Value)]) -> Result<Outcome, CaseError> {
    crate::solver::testing::solve_named(&FlatPlateSolver, pairs)
}

fn out(o: &Outcome, name: &str) -> Option<f64> {
    crate::solver::testing::output(&FlatPlateSolver, o, name)
}

fn num(v: f64) -> Value {
    Value::Number(v)
}

fn base(extra: &[(&'static str, Value)]) -> Vec<(&'static str, Value)> {
    let mut v = vec![
        ("method", Value::Choice(3)),
        ("M_e", num(7.0)),
        ("T_e", num(220.0)),
        ("p_e", num(1000.0)),
        ("Re_x", num(1e7)),
    ];
    v.extend_from_slice(extra);
    v
}

#[test]
fn solver_outputs_and_defaults() {
    let o = run(&base(&[("T_w", num(300.0))])).unwrap();
    assert_eq!(out(&o, "T_wall"), Some(300.0));
    assert!(
        out(&o, "T_ref").is_none(),
        "spalding_chi has no reference temperature"
    );
    let cf = out(&o, "cf").unwrap();
    let st = out(&o, "St").unwrap();
    assert!((2.0 * st / cf - 0.72f64.powf(-2.0 / 3.0)).abs() < 1e-12);
    assert!((out(&o, "cf_inc").unwrap() / (cf * out(&o, "Fc").unwrap()) - 1.0).abs() < 1e-14);
    // x_used reproduces Re_x.
    let x = out(&o, "x_used").unwrap();
    let o2 = run(&[
        ("method", Value::Choice(3)),
        ("M_e", num(7.0)),
        ("T_e", num(220.0)),
        ("p_e", num(1000.0)),
        ("x", num(x)),
        ("T_w", num(300.0)),
    ])
    .unwrap();
    assert!((out(&o2, "Re_x_used").unwrap() / 1e7 - 1.0).abs() < 1e-12);
    assert!((out(&o2, "cf").unwrap() / cf - 1.0).abs() < 1e-10);
    // Eckert reports T*; Tw_Taw = 1 gives no heat-transfer coefficient.
    let o = run(&[
        ("method", Value::Choice(0)),
        ("M_e", num(7.0)),
        ("T_e", num(220.0)),
        ("p_e", num(1000.0)),
        ("Re_x", num(1e7)),
        ("Tw_Taw", num(1.0)),
    ])
    .unwrap();
    assert!(out(&o, "T_ref").unwrap() > 220.0);
    assert!(out(&o, "h").is_none());
    assert_eq!(out(&o, "q_w"), Some(0.0));
    // Radiation equilibrium through the solver.
    let o = run(&base(&[("emissivity", num(0.85))])).unwrap();
    let tw = out(&o, "T_wall").unwrap();
    let q = out(&o, "q_w").unwrap();
    assert!((q / (0.85 * STEFAN_BOLTZMANN * tw.powi(4)) - 1.0).abs() < 1e-10);
}

/// Bad physical input is a case error with a message (never NaN outputs).
#[test]
fn bad_input_is_a_case_error() {
    let cases: Vec<(Vec<(&str, Value)>, &str)> = vec![
        (
            vec![
                ("method", Value::Choice(0)),
                ("M_e", num(-1.0)),
                ("T_e", num(220.0)),
                ("p_e", num(1000.0)),
                ("Re_x", num(1e7)),
                ("T_w", num(300.0)),
            ],
            "M_e",
        ),
        (base(&[("T_w", num(0.0))]), "T_w"),
        (base(&[("T_w", num(-5.0))]), "T_w"),
        (base(&[("emissivity", num(0.0))]), "emissivity"),
        (base(&[("emissivity", num(1.5))]), "emissivity"),
        (
            base(&[("emissivity", num(0.85)), ("T_w", num(5000.0))]),
            "hotter than recovery",
        ),
        (
            base(&[("emissivity", num(0.85)), ("Tw_Taw", num(1.2))]),
            "hotter than recovery",
        ),
        (
            base(&[("emissivity", num(0.85)), ("T_w", num(500.0))]),
            "one wall condition",
        ),
        (base(&[]), "wall condition"),
        (base(&[("T_w", num(300.0)), ("x", num(1.0))]), "not both"),
        (base(&[("T_w", num(f64::NAN))]), "finite"),
    ];
    for (pairs, needle) in cases {
        let e = run(&pairs).unwrap_err();
        assert!(e.message.contains(needle), "{needle}: {}", e.message);
    }
    // M_e = 0 with emissivity: no convective heating, an error not a NaN.
    let e = run(&[
        ("method", Value::Choice(2)),
        ("M_e", num(0.0)),
        ("T_e", num(220.0)),
        ("p_e", num(1000.0)),
        ("Re_x", num(1e7)),
        ("emissivity", num(0.85)),
    ])
    .unwrap_err();
    assert!(e.message.contains("M_e > 0"), "{}", e.message);
    // The declared ranges reject the same values before solve is called.
    let spec = |n: &str| PARAMS.iter().find(|p| p.name == n).unwrap().range;
    assert!(!spec("M_e").contains(-1.0));
    assert!(!spec("T_w").contains(0.0));
    assert!(!spec("emissivity").contains(0.0) && !spec("emissivity").contains(1.0001));
    assert!(spec("emissivity").contains(1.0));
}

#[test]
fn schema_is_consistent() {
    let mut names: Vec<_> = PARAMS.iter().map(|p| &*p.name).collect();
    names.extend(OUTPUTS.iter().map(|o| &*o.name));
    let mut dedup = names.clone();
    dedup.sort();
    dedup.dedup();
    assert_eq!(
        dedup.len(),
        names.len(),
        "input and output names must differ"
    );
    for m in Method::ALL {
        assert_eq!(Method::from_name(m.name()), Some(m));
    }
}
