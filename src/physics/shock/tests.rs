use super::*;
use crate::physics::atmosphere;
use crate::physics::equilibrium_air::EquilibriumAir;
use crate::physics::gas::PerfectGas;

fn deg(x: f64) -> f64 {
    x.to_radians()
}

/// Textbook values (NACA 1135 charts; Anderson, *Modern Compressible Flow*,
/// 3rd ed., Example 4.2: M = 3, θ = 20° → β = 37.8°, p₂/p₁ = 3.77), given to
/// 3 figures, hence 0.05° and 0.1 %. θ_max(M = 3) = 34.07° at β = 65.24°
/// (NACA 1135 Fig. 4, to 0.01°).
#[test]
fn perfect_gas_textbook_values() {
    let s = perfect_oblique(3.0, deg(20.0), 1.4).unwrap();
    assert!(
        (s.beta.to_degrees() - 37.76).abs() < 0.05,
        "{}",
        s.beta.to_degrees()
    );
    assert!((s.ratios.p / 3.771 - 1.0).abs() < 1e-3, "{}", s.ratios.p);
    assert!((s.m2 - 1.99).abs() < 0.01, "M2 {}", s.m2);
    assert!(
        (s.theta_max.to_degrees() - 34.07).abs() < 0.01,
        "{}",
        s.theta_max.to_degrees()
    );
    assert!((s.beta_max.to_degrees() - 65.24).abs() < 0.01);
    // Normal shock, M = 2: exact fractions p 9/2, ρ 8/3, T 27/16, M₂ = 1/√3.
    let n = perfect_normal(2.0, 1.4);
    assert!((n.p - 4.5).abs() < 1e-14 && (n.rho - 8.0 / 3.0).abs() < 1e-14);
    assert!((n.t - 27.0 / 16.0).abs() < 1e-14 && (n.m2 - 3f64.sqrt().recip()).abs() < 1e-14);
    // Detached: the error names the maximum.
    let e = perfect_oblique(3.0, deg(35.0), 1.4).unwrap_err();
    assert!(e.to_string().contains("34.07"), "{e}");
}

fn upstream(gas: &dyn GasModel, z: f64) -> GasState {
    let a = atmosphere::at(z).unwrap();
    gas.state_pt(a.p, a.t).unwrap()
}

/// The numerical solver (conservation equations through the GasModel trait)
/// with the perfect gas reproduces the closed forms: β, p₂, ρ₂ to 1e-9 and
/// θ_max to 1e-8 rad (Brent tolerances 1e-12 in ε, 1e-9 in β).
#[test]
fn numerical_solver_matches_closed_form_for_perfect_gas() {
    let g = PerfectGas::air();
    let up = upstream(&g, 30_000.0);
    for m in [1.5, 3.0, 8.0, 20.0] {
        let v = m * up.a;
        let (bmax, tmax) = max_deflection(&g, &up, v).unwrap();
        assert!(
            (bmax - perfect_beta_max(m, 1.4)).abs() < 1e-6,
            "M {m}: beta_max"
        );
        assert!((tmax - perfect_theta(m, perfect_beta_max(m, 1.4), 1.4)).abs() < 1e-8);
        for th in [1.0, 5.0, 10.0, 0.95 * tmax.to_degrees()] {
            let a = oblique(&g, &up, v, deg(th)).unwrap();
            let b = perfect_oblique(m, deg(th), 1.4).unwrap();
            assert!((a.beta - b.beta).abs() < 1e-9 * b.beta, "M {m} θ {th}");
            assert!((a.state.p / up.p / b.ratios.p - 1.0).abs() < 1e-9);
            assert!((a.state.rho / up.rho / b.ratios.rho - 1.0).abs() < 1e-9);
            assert!((a.m2 / b.m2 - 1.0).abs() < 1e-8);
        }
        let err = oblique(&g, &up, v, tmax + 1e-3).unwrap_err();
        assert!(matches!(err, ShockError::Detached { .. }), "{err}");
    }
}

/// Normal-shock limit: the numerical normal shock equals the closed form
/// (to 1e-10), the deflection at β = 90° is zero, and the weak β tends to
/// the Mach angle as θ → 0; M → ∞ gives ρ₂/ρ₁ → (γ+1)/(γ−1) = 6.
#[test]
fn normal_shock_limit() {
    let g = PerfectGas::air();
    let up = upstream(&g, 20_000.0);
    for m in [1.05, 2.0, 10.0] {
        let ns = normal_shock(&g, &up, m * up.a).unwrap();
        let r = perfect_normal(m, 1.4);
        assert!((ns.state.p / up.p / r.p - 1.0).abs() < 1e-10);
        assert!((1.0 / ns.eps / r.rho - 1.0).abs() < 1e-10);
        assert!((ns.state.t / up.t / r.t - 1.0).abs() < 1e-10);
        assert!(deflection(&g, &up, m * up.a, FRAC_PI_2).unwrap().abs() < 1e-12);
    }
    let s = perfect_oblique(4.0, 1e-7, 1.4).unwrap();
    assert!((s.beta - 0.25f64.asin()).abs() < 1e-5);
    assert!((perfect_normal(1e5, 1.4).rho - 6.0).abs() < 1e-8);
}

/// Equilibrium-air normal shocks against an independent calculation:
/// Huber's inverse method (NACA TN 4352, 1958) — specify T₂, solve the
/// Hugoniot h₂ − h₁ = ½(p₂ − p₁)(1/ρ₁ + 1/ρ₂) for p₂ with (p, T) state
/// functions, then u₁² = (p₂ − p₁)/(ρ₁(1 − ρ₁/ρ₂)). The forward solver (ε
/// iteration with (p, h) functions) at that u₁ must return the same T₂ and
/// p₂ to 1e-8 (both converge to ~1e-12). Physical checks: the equilibrium
/// density ratio exceeds the perfect-gas limit 6 once dissociation sets in,
/// and T₂ is far below the perfect-gas value.
#[test]
fn equilibrium_normal_shock_vs_inverse_hugoniot() {
    let g = EquilibriumAir;
    let up = upstream(&g, 50_000.0);
    for t2 in [2500.0, 4000.0, 6000.0, 8000.0] {
        let hug = |p2: f64| {
            let s = g.state_pt(p2, t2).unwrap();
            s.h - up.h - 0.5 * (p2 - up.p) * (1.0 / up.rho + 1.0 / s.rho)
        };
        let p2 = brent(hug, up.p * 1.0001, up.p * 1e5, Tolerance::default()).unwrap();
        let s2 = g.state_pt(p2, t2).unwrap();
        let u1 = ((p2 - up.p) / (up.rho * (1.0 - up.rho / s2.rho))).sqrt();
        let ns = normal_shock(&g, &up, u1).unwrap();
        eprintln!(
            "T2 {t2}: u1 {u1:.1} m/s, p2/p1 {:.2}, rho2/rho1 {:.3}",
            p2 / up.p,
            1.0 / ns.eps
        );
        assert!(
            (ns.state.t / t2 - 1.0).abs() < 1e-8,
            "T2 {} vs {t2}",
            ns.state.t
        );
        assert!((ns.state.p / p2 - 1.0).abs() < 1e-8);
        if t2 >= 4000.0 {
            assert!(1.0 / ns.eps > 6.0);
            let pg = perfect_normal(u1 / up.a, 1.4);
            assert!(ns.state.t < 0.8 * pg.t * up.t);
        }
    }
}

/// At the Note's conditions (≈ 5.3 km/s, 60 km) a perfect-gas wedge shock
/// detaches near 45° while equilibrium air stays attached to about 59°
/// (reference collection, "Transport" paragraph); checked as ranges.
#[test]
fn equilibrium_air_attaches_beyond_perfect_gas() {
    let pg = PerfectGas::air();
    let eq = EquilibriumAir;
    let v = 5334.0;
    let up_pg = upstream(&pg, 60_000.0);
    let up_eq = upstream(&eq, 60_000.0);
    let (_, t_pg) = max_deflection(&pg, &up_pg, v).unwrap();
    let (b_eq, t_eq) = max_deflection(&eq, &up_eq, v).unwrap();
    eprintln!(
        "theta_max perfect {:.3}, equilibrium {:.3}",
        t_pg.to_degrees(),
        t_eq.to_degrees()
    );
    assert!((44.0..46.5).contains(&t_pg.to_degrees()));
    assert!((55.0..63.0).contains(&t_eq.to_degrees()));
    let s = oblique(&eq, &up_eq, v, deg(50.0)).unwrap();
    // Attached, on the weak branch: the deflection lies below the shock
    // angle, which lies below that of maximum deflection; the flow behind
    // it moves on (M2 > 0, finite).
    assert!(
        s.beta > deg(50.0) && s.beta < b_eq,
        "beta {} (max-deflection beta {})",
        s.beta.to_degrees(),
        b_eq.to_degrees()
    );
    assert!(s.m2 > 0.0 && s.m2.is_finite(), "M2 {}", s.m2);
    assert!(matches!(
        oblique(&pg, &up_pg, v, deg(50.0)),
        Err(ShockError::Detached { .. })
    ));
}

#[test]
fn bad_input_is_an_error() {
    let g = PerfectGas::air();
    let up = upstream(&g, 10_000.0);
    assert!(matches!(
        oblique(&g, &up, 0.5 * up.a, 0.1),
        Err(ShockError::Subsonic { .. })
    ));
    assert!(oblique(&g, &up, 3.0 * up.a, f64::NAN).is_err());
    assert!(perfect_oblique(0.9, 0.1, 1.4).is_err());
    assert!(normal_shock(&g, &up, f64::NAN).is_err());
}

/// A gas behind `&dyn GasModel` (as the shock.oblique solver passes it)
/// gives the same shock as the concrete type and as the closed form.
#[test]
fn trait_object_gas_gives_the_same_shock() {
    let g = PerfectGas::air();
    let up = upstream(&g, 30_000.0);
    let dyn_g: &dyn GasModel = &g;
    let v = 3.0 * up.a;
    let a = oblique(dyn_g, &up, v, deg(20.0)).unwrap();
    let b = oblique(&g, &up, v, deg(20.0)).unwrap();
    let c = perfect_oblique(3.0, deg(20.0), 1.4).unwrap();
    assert!((a.beta - b.beta).abs() < 1e-12 * b.beta);
    assert!((a.state.rho / up.rho / c.ratios.rho - 1.0).abs() < 1e-9);
    let n = normal_shock(dyn_g, &up, v).unwrap();
    assert!((1.0 / n.eps / perfect_normal(3.0, 1.4).rho - 1.0).abs() < 1e-9);
}
