use super::*;
use crate::physics::gas::PerfectGas;

const ATM: f64 = 101_325.0;

/// Published check values (11-species NASA-9 equilibrium, enthalpy zero =
/// air at 298.15 K; `shared/reference/heating.md`). The 5-species model
/// omits ions, which the reference says matter only above ≈ 8,000 K at
/// 1 atm. The bounds are the ones the README states: 0.6 % in h, 0.2 % in Z.
#[test]
fn published_check_values_within_stated_tolerance() {
    let g = EquilibriumAir;
    let h0 = g.equilibrium_pt(ATM, 298.15).unwrap().h;
    let table = [
        (1.0, 2000.0, 1.995e6, 1.0001),
        (1.0, 4000.0, 7.434e6, 1.1513),
        (1.0, 6000.0, 14.80e6, 1.3163),
        (0.01, 4000.0, 8.560e6, 1.2148),
        (0.01, 6000.0, 32.83e6, 1.8455),
    ];
    for (p_atm, t, h_ref, z_ref) in table {
        let s = g.equilibrium_pt(p_atm * ATM, t).unwrap();
        let dh = (s.h - h0) / h_ref - 1.0;
        let dz = s.z / z_ref - 1.0;
        eprintln!(
            "p={p_atm} atm T={t}: h {:.4} MJ/kg ({:+.3} %), Z {:.4} ({:+.3} %)",
            (s.h - h0) / 1e6,
            100.0 * dh,
            s.z,
            100.0 * dz
        );
        assert!(dh.abs() < 0.006, "h at {p_atm} atm, {t} K: {dh:+e}");
        assert!(dz.abs() < 0.002, "Z at {p_atm} atm, {t} K: {dz:+e}");
    }
}

/// h(T) at fixed p is continuous and strictly increasing from 150 K to
/// 15,000 K on a fine grid (ΔT = 5 K), and its slope is the analytic
/// equilibrium c_p: the secant slope lies between the end-point c_p values
/// within 1 % (a jump or a wrong derivative would violate this).
#[test]
fn enthalpy_continuous_and_monotone() {
    let g = EquilibriumAir;
    for p in [1.0, 1e3, ATM, 1e7] {
        let mut prev = g.equilibrium_pt(p, 150.0).unwrap();
        let mut t = 150.0;
        while t < 15_000.0 {
            t += 5.0;
            let s = g.equilibrium_pt(p, t).unwrap();
            assert!(s.h > prev.h, "h not increasing at p = {p}, T = {t}");
            let slope = (s.h - prev.h) / (s.t - prev.t);
            let (lo, hi) = (prev.cp.min(s.cp), prev.cp.max(s.cp));
            assert!(
                slope >= lo * 0.99 && slope <= hi * 1.01,
                "p = {p}, T = {t}: secant {slope} outside c_p [{lo}, {hi}]"
            );
            let sum: f64 = s.x.iter().sum();
            assert!((sum - 1.0).abs() < 1e-12, "sum x = {sum}");
            prev = s;
        }
    }
}

/// Analytic derivatives against central differences (relative step 1e-5,
/// truncation error ~1e-10, rounding ~1e-9: tolerance 1e-5).
#[test]
fn derivatives_match_finite_differences() {
    let g = EquilibriumAir;
    for (p, t) in [(ATM, 3000.0), (100.0, 4500.0), (1e4, 7000.0), (1e6, 2500.0)] {
        let s = g.equilibrium_pt(p, t).unwrap();
        let dt = 1e-5 * t;
        let (a, b) = (
            g.equilibrium_pt(p, t + dt).unwrap(),
            g.equilibrium_pt(p, t - dt).unwrap(),
        );
        let cp_fd = (a.h - b.h) / (2.0 * dt);
        let rt_fd = (a.rho - b.rho) / (2.0 * dt);
        let dp = 1e-5 * p;
        let (c, d) = (
            g.equilibrium_pt(p + dp, t).unwrap(),
            g.equilibrium_pt(p - dp, t).unwrap(),
        );
        let hp_fd = (c.h - d.h) / (2.0 * dp);
        let rp_fd = (c.rho - d.rho) / (2.0 * dp);
        assert!(
            (s.cp / cp_fd - 1.0).abs() < 1e-5,
            "cp {} vs {}",
            s.cp,
            cp_fd
        );
        assert!((s.rho_t / rt_fd - 1.0).abs() < 1e-5);
        assert!((s.rho_p / rp_fd - 1.0).abs() < 1e-5);
        assert!((s.h_p - hp_fd).abs() < 1e-5 * hp_fd.abs() + 1e-12 * s.h / p);
    }
}

/// The equilibrium sound speed against an independent numerical isentrope:
/// along s = const, dh = dp/ρ, so states at p ± δp with h ± δp/ρ (the
/// O(δp²) enthalpy error cancels in the central difference) give
/// a² = 2δp/(ρ₊ − ρ₋). Relative step 1e-4; tolerance 1e-5.
#[test]
fn sound_speed_matches_numerical_isentrope() {
    let g = EquilibriumAir;
    for (p, t) in [
        (ATM, 300.0),
        (ATM, 3500.0),
        (50.0, 3000.0),
        (1e4, 6000.0),
        (1e6, 9000.0),
    ] {
        let s = g.equilibrium_pt(p, t).unwrap();
        let dp = 1e-4 * p;
        let up = g.equilibrium_ph(p + dp, s.h + dp / s.rho).unwrap();
        let dn = g.equilibrium_ph(p - dp, s.h - dp / s.rho).unwrap();
        let a_fd = (2.0 * dp / (up.rho - dn.rho)).sqrt();
        assert!(
            (s.a / a_fd - 1.0).abs() < 1e-5,
            "p {p} T {t}: a {} vs {}",
            s.a,
            a_fd
        );
    }
}

/// Low-temperature limit: undissociated air with frozen vibration is the
/// perfect gas γ = 1.4 with R = R/M₀ of this mixture (28.850 g/mol), within
/// 0.1 % for h, ρ, a, h/e and c_p at 150–250 K (the vibrational share of c_p
/// of O₂ is < 2e-4 there); viscosity is exactly Sutherland, Pr = 0.72.
#[test]
fn low_temperature_limit_is_the_perfect_gas() {
    let g = EquilibriumAir;
    let pg = PerfectGas::new(1.4, RU / M_AIR, PR_COLD).unwrap();
    for p in [10.0, 1e3, ATM, 1e6] {
        for t in [150.0, 200.0, 250.0] {
            let s = g.equilibrium_pt(p, t).unwrap();
            let gs = g.gas_state(&s);
            let r = pg.state_pt(p, t).unwrap();
            let rel = |a: f64, b: f64| (a / b - 1.0).abs();
            assert!(rel(s.h, r.h) < 1e-3, "h {} vs {}", s.h, r.h);
            assert!(rel(s.rho, r.rho) < 1e-3);
            assert!(rel(s.a, r.a) < 1e-3, "a {} vs {}", s.a, r.a);
            assert!(rel(s.h / s.e(), 1.4) < 1e-3);
            assert!(rel(s.cp, r.cp) < 1e-3);
            assert!(rel(gs.mu, sutherland_viscosity(t)) < 1e-12);
            assert!(rel(gs.pr, 0.72) < 1e-9);
        }
    }
}

/// (p, h) and (ρ, e) invert (p, T) to ~1e-12 over the model's range.
#[test]
fn inverse_state_functions_round_trip() {
    let g = EquilibriumAir;
    for p in [1.0, 300.0, ATM, 1e7] {
        for t in [150.0, 900.0, 2500.0, 4000.0, 6000.0, 9000.0, 15_000.0] {
            let s = g.equilibrium_pt(p, t).unwrap();
            let a = g.equilibrium_ph(p, s.h).unwrap();
            assert!((a.t / t - 1.0).abs() < 1e-10, "ph: T {} vs {t}", a.t);
            let b = g.equilibrium_rho_e(s.rho, s.e()).unwrap();
            assert!(
                (b.t / t - 1.0).abs() < 1e-9,
                "rho_e: T {} vs {t} (p {p})",
                b.t
            );
            assert!((b.p / p - 1.0).abs() < 1e-9, "rho_e: p {} vs {p}", b.p);
        }
    }
}

/// Robustness: a log grid over 1 Pa–10 MPa × 150–15,000 K converges within
/// the iteration limit, with finite, positive states; out-of-range input is
/// a typed error, never a panic or NaN.
#[test]
fn robust_over_the_whole_range() {
    let g = EquilibriumAir;
    let mut worst = 0;
    for i in 0..=28 {
        let p = 10f64.powf(i as f64 * 0.25);
        for j in 0..=40 {
            let t = 150.0 * 100f64.powf(j as f64 / 40.0);
            let s = g.equilibrium_pt(p, t).unwrap();
            worst = worst.max(s.iterations);
            let gs = g.gas_state(&s);
            for v in [gs.h, gs.rho, gs.mu, gs.k, gs.pr, gs.cp, gs.a] {
                assert!(v.is_finite() && v > 0.0, "p {p} T {t}: {gs:?}");
            }
        }
    }
    assert!(worst < 30, "worst Newton iterations {worst}");
    assert!(g.equilibrium_pt(-1.0, 300.0).is_err());
    assert!(g.equilibrium_pt(ATM, f64::NAN).is_err());
    assert!(g.equilibrium_pt(ATM, 30_000.0).is_err());
    assert!(g.equilibrium_ph(ATM, 1e12).is_err());
    assert!(g.equilibrium_ph(ATM, -1.0).is_err());
    assert!(g.state_ph(ATM, f64::INFINITY).is_err());
    assert!(g.equilibrium_rho_e(0.0, 1e6).is_err());
}

/// Physical sanity of the composition: at 1 atm O₂ is about half
/// dissociated near 3,500 K and N₂ near 6,500–7,000 K (Hansen, NASA TR R-50,
/// 1959, Fig. 1 — read approximately), so the checks are on ranges.
#[test]
fn dissociation_sequence() {
    let g = EquilibriumAir;
    let s = g.equilibrium_pt(ATM, 3500.0).unwrap();
    let o_frac = s.x[4] / (s.x[4] + 2.0 * s.x[1] + s.x[2]);
    assert!(
        (0.3..0.7).contains(&o_frac),
        "O atoms free at 3500 K: {o_frac}"
    );
    let s = g.equilibrium_pt(ATM, 7000.0).unwrap();
    let n_frac = s.x[3] / (s.x[3] + 2.0 * s.x[0] + s.x[2]);
    assert!(
        (0.3..0.8).contains(&n_frac),
        "N atoms free at 7000 K: {n_frac}"
    );
    let s = g.equilibrium_pt(ATM, 1000.0).unwrap();
    assert!(s.x[3] < 1e-12 && s.x[4] < 1e-8);
}

/// Transport: above dissociation the viscosity departs from Sutherland's by
/// less than 30 % to 6,000 K at 1 atm (atoms and molecules have similar
/// cross sections; Gupta et al. NASA RP-1232 Fig. 16 shows equilibrium-air μ
/// within ≈ 20 % of an undissociated extrapolation below 6,000 K), and the
/// Prandtl number stays in 0.6–0.8.
#[test]
fn transport_reasonable_to_6000_k() {
    let g = EquilibriumAir;
    for t in [2000.0, 3000.0, 4000.0, 5000.0, 6000.0] {
        let s = g.state_pt(ATM, t).unwrap();
        let ratio = s.mu / sutherland_viscosity(t);
        eprintln!(
            "T {t}: mu {:.4e} ({ratio:.3} x Sutherland), Pr {:.3}, k {:.4}",
            s.mu, s.pr, s.k
        );
        assert!((0.7..1.3).contains(&ratio), "T {t}: {ratio}");
        assert!((0.6..0.8).contains(&s.pr), "T {t}: Pr {}", s.pr);
    }
}

/// Regression: a warm start that made plain bracketed Newton cycle between
/// two points (found in a glide run) converges with the safeguard.
#[test]
fn warm_started_ph_does_not_cycle() {
    let g = EquilibriumAir;
    let (p, h) = (1130.2287323442768, 4345851.295058635);
    let want = g.equilibrium_ph(p, h).unwrap().t;
    for hint in [50.0, 1761.0, 3611.3564323908813, 20_000.0] {
        let t = g.equilibrium_ph_from(p, h, hint).unwrap().t;
        assert!((t / want - 1.0).abs() < 1e-11);
    }
}

/// Wilke's rule (Wilke 1950, J. Chem. Phys. 18, 517, Eq. 14): a pure species
/// is its own mixture (φ_ii = 1), and a binary N₂/O₂ mixture equals the
/// rule worked out by hand, φ_ij = [1 + (μ_i/μ_j)^½ (M_j/M_i)^¼]² /
/// √(8 (1 + M_i/M_j)), here with equal μ so that only the masses enter.
#[test]
fn wilke_mixing_limits() {
    let mu = [1.8e-5, 2.1e-5, 4.0e-5, 3.0e-5, 2.6e-5];
    let k = [0.026, 0.027, 0.05, 0.04, 0.03];
    for i in 0..5 {
        let mut x = [0.0; 5];
        x[i] = 1.0;
        let (m, c) = wilke(&x, &mu, &k);
        assert!((m / mu[i] - 1.0).abs() < 1e-15, "species {i}: {m}");
        assert!((c / k[i] - 1.0).abs() < 1e-15, "species {i}: {c}");
    }
    let x = [0.79, 0.21, 0.0, 0.0, 0.0];
    let (m_n2, m_o2) = (DATA[0].m, DATA[1].m);
    let phi =
        |mi: f64, mj: f64| (1.0 + (mj / mi).powf(0.25)).powi(2) / (8.0 * (1.0 + mi / mj)).sqrt();
    let (p12, p21) = (phi(m_n2, m_o2), phi(m_o2, m_n2));
    let same = [2.0e-5; 5];
    let hand = 0.79 * 2.0e-5 / (0.79 + 0.21 * p12) + 0.21 * 2.0e-5 / (0.21 + 0.79 * p21);
    let (m, _) = wilke(&x, &same, &k);
    assert!((m / hand - 1.0).abs() < 1e-14, "{m} vs {hand}");
}
