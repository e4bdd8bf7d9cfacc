//! Incompressible turbulent flat-plate skin-friction laws, local coefficient
//! c_f(Re_x) with x from the virtual origin.
//!
//! * [`IncompressibleLaw::KarmanSchoenherr`] — Kármán–Schoenherr mean law
//!   0.242/√C_F = log₁₀(Re_x C_F) (Schoenherr 1932), made *local* by the exact
//!   derivative c_f = d(Re_x C_F)/dRe_x. Differentiating the implicit law gives
//!   c_f = C_F / (1 + √C_F / (0.121 ln 10)) = C_F / (1 + 3.5893 √C_F)
//!   (derivation in [`karman_schoenherr_local`]). Hopkins & Inouye (AIAA J. 9,
//!   1971) and the NASA Turbulence Modeling Resource use the Re_θ fit
//!   1/c_f = 17.08 (log Re_θ)² + 25.11 log Re_θ + 6.012 of the same law; the
//!   tests check the two agree.
//! * [`IncompressibleLaw::SchultzGrunow`] — c_f = 0.370 (log₁₀ Re_x)^−2.584
//!   (Schultz-Grunow 1940, as given by Schlichting, *Boundary-Layer Theory*,
//!   Eq. 21.19a; the law Eckert 1955 used for turbulent flow).
//! * [`IncompressibleLaw::Spalding`] — Spalding's single-formula law of the
//!   wall (D. B. Spalding, J. Appl. Mech. 28, 1961, 455–458) integrated into a
//!   drag law as in Spalding, Int. J. Heat Mass Transfer 5, 1962, 1133–1138
//!   (citations from memory; the papers were not reachable in this session), y⁺ = u⁺ + e^{−κB}[e^{κu⁺} − 1 − κu⁺ − (κu⁺)²/2 − (κu⁺)³/6]
//!   with κ = 0.4, B = 5.5, integrated with the momentum integral and no wake
//!   term up to u⁺ = λ = √(2/c_f) (the form in the reference collection §1).
//!   With Re_θ(λ) = ∫₀^λ u(1 − u/λ) y⁺′(u) du the momentum integral
//!   dRe_θ/dRe_x = c_f/2 = 1/λ² gives Re_x(λ) = ∫₀^λ λ² Re_θ′ dλ, which by
//!   exchanging the order of integration is Re_x(λ) = ∫₀^λ (λ − u) u² y⁺′(u) du;
//!   with the exponential series of y⁺′ this is the closed form of
//!   [`spalding_re_x`] (a sum of positive terms, no cancellation).
//! * [`IncompressibleLaw::White`] — c_f = 0.455 / ln²(0.06 Re_x) (White,
//!   *Viscous Fluid Flow*, 1974, Eq. 6-70); the incompressible law built into
//!   White & Christoph's compressible formula.

use super::HeatingError;

/// The incompressible laws, by their matrix names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IncompressibleLaw {
    KarmanSchoenherr,
    SchultzGrunow,
    Spalding,
    White,
}

/// Matrix names, in the order of [`IncompressibleLaw::ALL`].
pub const LAW_NAMES: &[&str] = &["karman_schoenherr", "schultz_grunow", "spalding", "white"];

/// Display names, in the order of [`LAW_NAMES`].
pub const LAW_LABELS: &[&str] = &["Kármán–Schoenherr", "Schultz-Grunow", "Spalding", "White"];

/// The laws accept 10 ≤ Re ≤ 1e15 (the transformed Reynolds number F_Rx Re_x
/// of a cold hypersonic wall may lie well below the physical one).
pub const RE_MIN: f64 = 10.0;
pub const RE_MAX: f64 = 1e15;

impl IncompressibleLaw {
    pub const ALL: [IncompressibleLaw; 4] = [
        IncompressibleLaw::KarmanSchoenherr,
        IncompressibleLaw::SchultzGrunow,
        IncompressibleLaw::Spalding,
        IncompressibleLaw::White,
    ];

    pub fn name(self) -> &'static str {
        LAW_NAMES[self as usize]
    }

    pub fn from_name(name: &str) -> Option<Self> {
        LAW_NAMES
            .iter()
            .position(|n| n.eq_ignore_ascii_case(name))
            .map(|i| Self::ALL[i])
    }

    /// Local skin-friction coefficient at Reynolds number `re` (x from the
    /// virtual origin).
    pub fn cf(self, re: f64) -> Result<f64, HeatingError> {
        if !(re.is_finite() && (RE_MIN..=RE_MAX).contains(&re)) {
            return Err(HeatingError::Reynolds {
                law: self.name(),
                re,
            });
        }
        Ok(match self {
            IncompressibleLaw::KarmanSchoenherr => karman_schoenherr_local(re),
            IncompressibleLaw::SchultzGrunow => 0.370 * re.log10().powf(-2.584),
            IncompressibleLaw::Spalding => spalding_local(re)?,
            IncompressibleLaw::White => {
                let l = (0.06 * re).ln();
                0.455 / (l * l)
            }
        })
    }
}

/// 1/(0.121 ln 10) = 3.5893…, the coefficient of the exact local K-S law.
pub const KS_LOCAL_COEFF: f64 = 1.0 / (0.121 * std::f64::consts::LN_10);

/// Kármán–Schoenherr mean coefficient C_F(Re_x): the root of
/// 0.242 s + 2 log₁₀ s − log₁₀ Re = 0 in s = 1/√C_F (strictly increasing in s,
/// so the root is unique), by Newton's method from the Schultz-Grunow mean law;
/// converges in ≤ 6 steps over 10 ≤ Re ≤ 1e15 (capped at 50).
pub fn karman_schoenherr_mean(re: f64) -> f64 {
    let lre = re.log10();
    // Start from the Schultz-Grunow mean law C_F = 0.427 (log Re − 0.407)^−2.64
    // (within a few per cent of K-S over 1e4..1e10), so Newton needs ~3 steps.
    let mut s = if lre > 1.5 {
        ((lre - 0.407).powf(2.64) / 0.427).sqrt()
    } else {
        2.0
    };
    let k = 2.0 / std::f64::consts::LN_10;
    // Newton converges quadratically: once a step is below 1e-8 s the next
    // one is at rounding level, so take it and stop (a 1e-15 test could
    // oscillate at rounding and run to the cap).
    for _ in 0..50 {
        let g = 0.242 * s + 2.0 * s.log10() - lre;
        let ds = g / (0.242 + k / s);
        s = (s - ds).max(0.5 * s);
        if ds.abs() <= 1e-8 * s {
            let g = 0.242 * s + 2.0 * s.log10() - lre;
            s -= g / (0.242 + k / s);
            break;
        }
    }
    1.0 / (s * s)
}

/// Local Kármán–Schoenherr coefficient from the exact derivative of the mean
/// law. With y = Re C_F and the implicit law 0.242 C_F^{−1/2} = log₁₀ y:
/// −0.121 C_F^{−3/2} dC_F = (dRe/Re + dC_F/C_F)/ln 10, so
/// Re dC_F/dRe = −C_F / (1 + 0.121 ln10 C_F^{−1/2}) and
/// c_f = C_F + Re dC_F/dRe = C_F / (1 + √C_F/(0.121 ln 10)).
pub fn karman_schoenherr_local(re: f64) -> f64 {
    let cf_mean = karman_schoenherr_mean(re);
    cf_mean / (1.0 + KS_LOCAL_COEFF * cf_mean.sqrt())
}

/// Spalding's wall-law constants: κ = 0.4, B = 5.5 (Spalding, J. Appl. Mech.
/// 28, 1961, 455–458, as used in the reference collection §1).
pub const SPALDING_KAPPA: f64 = 0.4;
pub const SPALDING_B: f64 = 5.5;

/// Re_x(λ) and dRe_x/dλ for Spalding's law integrated with the momentum
/// integral, λ = √(2/c_f). With c = e^{−κB}, z = κλ and
/// y⁺′(u) = 1 + cκ Σ_{n≥3} (κu)ⁿ/n!:
///
/// Re_x(λ) = λ⁴/12 + (c/κ³) Σ_{n≥3} z^{n+4} / (n! (n+3)(n+4)),
/// dRe_x/dλ = ∫₀^λ u² y⁺′ du = λ³/3 + (c/κ²) Σ_{n≥3} z^{n+3} / (n! (n+3)).
///
/// All terms are positive; the sum stops when a term falls below 1e-17 of the
/// sum past the peak (n > z), at most 400 terms (z ≤ 100 needs ≈ 250).
pub fn spalding_re_x(lambda: f64) -> (f64, f64) {
    let k = SPALDING_KAPPA;
    let c = (-k * SPALDING_B).exp();
    let z = k * lambda;
    // p = zⁿ/n! starting at n = 3.
    let mut p = z * z * z / 6.0;
    let mut n = 3.0;
    let (mut s_re, mut s_d) = (0.0, 0.0);
    for _ in 0..400 {
        let t_re = p * z * z * z * z / ((n + 3.0) * (n + 4.0));
        let t_d = p * z * z * z / (n + 3.0);
        s_re += t_re;
        s_d += t_d;
        if n > z && t_re <= 1e-17 * s_re && t_d <= 1e-17 * s_d {
            break;
        }
        n += 1.0;
        p *= z / n;
    }
    let l2 = lambda * lambda;
    let re = l2 * l2 / 12.0 + c / (k * k * k) * s_re;
    let dre = l2 * lambda / 3.0 + c / (k * k) * s_d;
    (re, dre)
}

/// Local c_f of the Spalding law: solve Re_x(λ) = re for λ (Re_x is strictly
/// increasing in λ) by Newton's method on ln Re_x, safeguarded by a bracket
/// [λ_lo, λ_hi] and bisection; started from White's law (within ~5 %).
fn spalding_local(re: f64) -> Result<f64, HeatingError> {
    let target = re.ln();
    let (mut lo, mut hi) = (1e-3_f64, 400.0_f64);
    let l = (0.06 * re).ln().max(1.0);
    let mut lam = (2.0 * l * l / 0.455).sqrt().clamp(lo * 2.0, hi * 0.5);
    for _ in 0..100 {
        let (r, dr) = spalding_re_x(lam);
        let f = r.ln() - target;
        if f > 0.0 {
            hi = lam;
        } else {
            lo = lam;
        }
        let step = f / (dr / r);
        let mut next = lam - step;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - lam).abs() <= 1e-14 * lam {
            return Ok(2.0 / (next * next));
        }
        lam = next;
    }
    Err(HeatingError::NoConvergence(format!(
        "Spalding law inversion did not converge at Re = {re:e}"
    )))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::quadrature::{Tolerance, integrate};

    /// The published local K-S values (4 significant digits, so the
    /// tolerance is half a unit in the last digit: 0.5e-6 absolute).
    #[test]
    fn karman_schoenherr_local_published_values() {
        for (re, cf) in [(1e6, 3.561e-3), (1e7, 2.457e-3), (1e8, 1.781e-3)] {
            let got = IncompressibleLaw::KarmanSchoenherr.cf(re).unwrap();
            assert!((got - cf).abs() <= 0.5e-6, "Re {re:e}: {got:e} vs {cf:e}");
        }
    }

    /// Independent check of the local K-S law: (a) the mean law is satisfied
    /// to rounding, (b) c_f equals a central finite difference of Re·C_F
    /// (step 1e-4 relative: truncation ~1e-8, rounding ~1e-11 → 1e-7),
    /// (c) the Hopkins–Inouye Re_θ fit at Re_θ = Re_x C_F/2 (momentum integral)
    /// agrees to 0.1 % (the reference collection quotes 0.02 %).
    #[test]
    fn karman_schoenherr_local_two_independent_ways() {
        for re in [1e5, 1e6, 1e7, 1e8, 1e9, 1e10] {
            let cf_m = karman_schoenherr_mean(re);
            let resid = 0.242 / cf_m.sqrt() - (re * cf_m).log10();
            assert!(resid.abs() < 1e-13, "mean law residual {resid}");
            let h = 1e-4 * re;
            let fd = ((re + h) * karman_schoenherr_mean(re + h)
                - (re - h) * karman_schoenherr_mean(re - h))
                / (2.0 * h);
            let cf = karman_schoenherr_local(re);
            assert!((fd / cf - 1.0).abs() < 1e-7, "Re {re:e}: fd {fd} vs {cf}");
            let lt = (re * cf_m / 2.0).log10();
            let fit = 1.0 / (17.08 * lt * lt + 25.11 * lt + 6.012);
            assert!(
                (fit / cf - 1.0).abs() < 1e-3,
                "Re {re:e}: fit {fit} vs {cf}"
            );
        }
        assert!((KS_LOCAL_COEFF - 3.5893).abs() < 1e-4);
    }

    /// Published values in the reference collection (4 digits) for the other
    /// laws; tolerance half a unit in the last digit.
    #[test]
    fn other_laws_reference_values() {
        let table = [
            (
                IncompressibleLaw::SchultzGrunow,
                [3.610e-3, 2.424e-3, 1.716e-3],
            ),
            (IncompressibleLaw::White, [3.759e-3, 2.570e-3, 1.868e-3]),
            (IncompressibleLaw::Spalding, [3.728e-3, 2.585e-3, 1.879e-3]),
        ];
        for (law, vals) in table {
            for (re, cf) in [1e6, 1e7, 1e8].into_iter().zip(vals) {
                let got = law.cf(re).unwrap();
                assert!(
                    (got - cf).abs() <= 0.5e-6,
                    "{}: Re {re:e}: {got:e} vs {cf:e}",
                    law.name()
                );
            }
        }
    }

    /// The closed-form Spalding Re_x(λ) against direct adaptive quadrature of
    /// Re_x(λ) = ∫₀^λ (λ−u) u² y⁺′(u) du with y⁺′ written with exp (not the
    /// series): agreement to 1e-10 relative (quadrature tolerance 1e-12).
    /// Also the Newton inversion returns λ with Re_x(λ) = Re to 1e-12.
    #[test]
    fn spalding_closed_form_vs_quadrature() {
        let k = SPALDING_KAPPA;
        let c = (-k * SPALDING_B).exp();
        let dy = |u: f64| {
            let z = k * u;
            1.0 + c * k * (z.exp() - 1.0 - z - z * z / 2.0)
        };
        for lam in [5.0, 15.0, 25.0, 35.0, 50.0] {
            let q = integrate(
                |u| (lam - u) * u * u * dy(u),
                0.0,
                lam,
                Tolerance::new(0.0, 1e-12),
            )
            .unwrap()
            .value;
            let d = integrate(|u| u * u * dy(u), 0.0, lam, Tolerance::new(0.0, 1e-12))
                .unwrap()
                .value;
            let (re, dre) = spalding_re_x(lam);
            assert!((re / q - 1.0).abs() < 1e-10, "λ {lam}: {re} vs {q}");
            assert!((dre / d - 1.0).abs() < 1e-10, "λ {lam}: {dre} vs {d}");
        }
        for re in [1e3, 1e5, 1e7, 1e9, 1e12] {
            let cf = IncompressibleLaw::Spalding.cf(re).unwrap();
            let (r, _) = spalding_re_x((2.0 / cf).sqrt());
            assert!((r / re - 1.0).abs() < 1e-12, "{r} vs {re}");
        }
    }

    #[test]
    fn laws_are_decreasing_and_reject_bad_reynolds() {
        for law in IncompressibleLaw::ALL {
            let mut prev = f64::INFINITY;
            for i in 0..=60 {
                let re = 10f64.powf(2.0 + 0.2 * i as f64);
                let cf = law.cf(re).unwrap();
                assert!(cf.is_finite() && cf > 0.0 && cf < prev, "{}", law.name());
                prev = cf;
            }
            assert!(law.cf(1.0).is_err());
            assert!(law.cf(f64::NAN).is_err());
            assert!(law.cf(1e16).is_err());
            assert_eq!(IncompressibleLaw::from_name(law.name()), Some(law));
        }
    }
}
