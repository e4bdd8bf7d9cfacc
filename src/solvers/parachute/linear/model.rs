//! The pure mathematics of `parachute.linear`: the infinite-mass opening load of
//! "Effect of Suspension Line Elasticity on Parachute Loads", Eq. (2), Eqs. (3)
//! and Table 1, for any real drag-area exponent `n > 0`.
//!
//! # Model (derived here; the scanned Note has OCR errors)
//!
//! Eq. (1) combined gives Eq. (2), `ξ'' + ω²ξ = (q_s C_DS_o/m₁) f(t/t_f)` with
//! `ω² = k/m₂ + k/m₁`, `T = 2π/ω`, `f(x) = xⁿ` for `x ≤ 1` and `1` after, and
//! `ξ(0) = ξ'(0) = 0`. With the normalised force `E = m₁ω²ξ/(q_s C_DS_o)` (→ 1 in
//! steady state), the time `τ = ωt` and `a = ωt_f = 2π t_f/T`, this is
//! `E'' + E = f(τ/a)` (′ = d/dτ), solved by Duhamel's integral, Eq. (3):
//!
//! * for `τ ≤ a`: `E(τ) = a⁻ⁿ Iₙ(τ)`, `E'(τ) = a⁻ⁿ Cₙ(τ)`, with
//!   `Iₙ(τ) = ∫₀^τ sin(τ−s) sⁿ ds` and `Cₙ(τ) = ∫₀^τ cos(τ−s) sⁿ ds`;
//! * for `τ > a`: `E = 1 + (E_f − 1) cos(τ−a) + E'_f sin(τ−a)` (free oscillation
//!   about the steady load from the state `E_f, E'_f` at full inflation).
//!
//! The kernels are evaluated by three regimes (`Î = Iₙ/τⁿ`, `Ĉ = Cₙ/τⁿ`):
//!
//! 1. **Power series** (`τ ≤ n + 3`), from expanding sin/cos(τ−s) and the Beta
//!    integral: `Iₙ = Γ(n+1) Σₖ (−1)ᵏ τ^{n+2k+2}/Γ(n+2k+3)`,
//!    `Cₙ = Γ(n+1) Σₖ (−1)ᵏ τ^{n+2k+1}/Γ(n+2k+2)`. Below `τ = n + 3` the terms
//!    decrease from the first, so the alternating sum does not cancel.
//! 2. **Closed form / asymptotic series** (`τ > n + 3` for integer `n`; `τ ≥ 36`
//!    for real `n`): `Iₙ(τ) = Σⱼ (−1)ʲ [n]₂ⱼ τ^{n−2j} − Γ(n+1) cos(τ − nπ/2)` and
//!    `Cₙ(τ) = Σⱼ (−1)ʲ [n]₂ⱼ₊₁ τ^{n−2j−1} + Γ(n+1) sin(τ − nπ/2)`, where
//!    `[n]ₘ = n(n−1)…(n−m+1)`. The sums are the particular solution
//!    `(1 + D²)⁻¹ τⁿ` and the Γ terms the homogeneous part fixed by
//!    `∫₀^∞ sⁿ e^{−is} ds = Γ(n+1) e^{−iπ(n+1)/2}` (Abel sense). For integer `n`
//!    the sums terminate and the result is exact for every τ: this is Table 1
//!    for all n (n = 1..4 reproduce the Note's rows). For real `n` they are
//!    asymptotic; truncated at the smallest term the error at `τ ≥ 36` is below
//!    1e-16 (the smallest term is ≈ Γ(m−n)/|Γ(−n)| τ^{−m} at m ≈ τ).
//! 3. **Gauss–Legendre march** (`n + 3 < τ < 36`, real `n`): `K(τ) = ∫₀^τ sⁿ e^{−is} ds`
//!    advanced from the series value at `τ = n + 3` with the 16-point Gauss rule on
//!    panels of length ≤ 4 (the integrand is entire there, so the rule is exact to
//!    rounding), and `e^{iτ} K(τ) = Cₙ + i Iₙ`.
//!
//! The Note's own Table 1 expressions (naively evaluated) lose all accuracy at
//! small `a` — see [`table1_e`] and the tests.
//!
//! # The maximum M (load amplification factor, Fig. 2)
//!
//! Integrating Duhamel's integral by parts, `E = f − Re W`, `E' = Im W` with
//! `W(τ) = ∫₀^τ f'(s) e^{i(τ−s)} ds`. After full inflation `W` only rotates, so
//! `E = 1 + R cos(τ − a − φ)` with `R = |W(a)| = √((E_f−1)² + E'_f²)` and
//! `φ = atan2(E'_f, E_f − 1)`: the post-inflation maximum is `1 + R`, first reached
//! at `τ_max = a + φ` (`φ` taken in `[0, 2π)`).
//!
//! **The inflation phase never exceeds it** (for every monotone `f`, so every
//! `n > 0`): `d|W|²/dτ = 2 f' Re W`, hence `|d|W|/dτ| ≤ f'` and
//! `|W(τ)| ≤ |W(a)| + f(a) − f(τ) = R + 1 − f(τ)`; so for `τ ≤ a`,
//! `E ≤ f + |W(τ)| ≤ 1 + R`, with equality only at `τ = a` when `φ = 0`. The
//! search region "`f + bound > M_post`" of a bracketing search is therefore always
//! empty and `M = 1 + R` exactly. `R = |W(a)| ≤ ∫₀^a f' = 1`, so `M ∈ [1, 2]`.
//! The tests verify this by brute force (dense sampling of the inflation phase).
//!
//! For `n = 1`: `R = |sin(π t_f/T)|/(π t_f/T)` (so `M = 1` exactly at integer
//! `t_f/T`, where the maximum is flat and [`Peak::tau_max`] is reported as `a`).
//! For large `t_f/T` and `n > 1`, `W(a) ≈ i f'(a) = i n/a`, giving the Note's
//! `M ≈ 1 + nT/(2π t_f)` and `t_max ≈ t_f + T/4`.
//!
//! Nothing here allocates; every loop has a fixed iteration cap.

use crate::physics::quadrature::{self, Estimate, GL16_NODES, GL16_WEIGHTS, QuadError, Tolerance};
use std::f64::consts::{FRAC_PI_2, TAU};

/// Largest exponent `n` accepted (the verified range is `0 < n ≤ 10`).
pub const N_MAX: f64 = 10.0;
/// Largest integer exponent with a closed form here (Table 1 generalised).
pub const CLOSED_FORM_N_MAX: u32 = 10;
/// Smallest `t_f/T` accepted by [`amplification`] (verified in the tests).
pub const TF_T_MIN: f64 = 1e-6;
/// Largest `t_f/T` accepted by [`amplification`] (verified in the tests).
pub const TF_T_MAX: f64 = 1e4;
/// Largest `τ` for [`quadrature_e`] (cost grows linearly with τ).
pub const TAU_QUADRATURE_MAX: f64 = 1e6;
/// Below this amplitude `R = M − 1` the post-inflation history is flat to
/// rounding and the time of the maximum is reported as full inflation.
pub const FLAT_AMPLITUDE: f64 = 1e-12;

/// Switch to the asymptotic series for real `n` (see module docs).
const TAU_ASYMPTOTIC: f64 = 36.0;
/// Maximum panel length of the Gauss–Legendre march.
const PANEL: f64 = 4.0;
/// Chunk length for the direct Duhamel quadrature (one K15 panel resolves it).
const QUAD_CHUNK: f64 = 2.0;

/// Why a model evaluation was refused.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ModelError {
    #[error("exponent n = {0} is outside the supported range 0 < n ≤ 10")]
    Exponent(f64),
    #[error("closed forms are implemented for integer n = 1..=10 (got n = {0})")]
    ClosedFormExponent(f64),
    #[error("t_f/T = {0} is outside the verified range 1e-6 ..= 1e4")]
    FillRatio(f64),
    #[error("a = ω·t_f must be finite and > 0 (got {0})")]
    Inflation(f64),
    #[error("τ = ω·t must be finite and ≥ 0 (got {0})")]
    Time(f64),
    #[error("τ = ω·t = {0:e} exceeds the direct-quadrature limit 1e6")]
    QuadratureTime(f64),
    #[error("direct quadrature failed: {0}")]
    Quadrature(QuadError),
}

/// Which evaluation path produced a result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Terminating closed form (integer n ≤ 10) with the small-τ series switch.
    ClosedForm,
    /// Series / Gauss–Legendre march / asymptotic series, any real n.
    General,
}

/// The normalised force and its τ-derivative at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// `E(τ)`.
    pub e: f64,
    /// `dE/dτ` (`dE/dt = ω dE/dτ`).
    pub de: f64,
    /// `E − f(τ/a)`, computed without cancellation where the path allows.
    pub dev: f64,
}

/// The load amplification factor and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// `M = max_{t ≥ 0} E = 1 + R`.
    pub m: f64,
    /// `R = M − 1` (the oscillation amplitude after full inflation).
    pub amplitude: f64,
    /// `a = ω t_f = 2π t_f/T`.
    pub a: f64,
    /// `ω t_max`, the first time the maximum is reached.
    pub tau_max: f64,
    /// `φ = ω (t_max − t_f) ∈ [0, 2π)`.
    pub phase: f64,
    /// `E` at full inflation.
    pub e_f: f64,
    /// `dE/dτ` at full inflation.
    pub de_f: f64,
    pub method: Method,
}

impl Peak {
    /// `t_max/t_f = τ_max/a`.
    pub fn t_max_over_tf(&self) -> f64 {
        self.tau_max / self.a
    }
    /// `(t_max − t_f)/T = φ/2π`.
    pub fn dt_over_period(&self) -> f64 {
        self.phase / TAU
    }
}

/// The Note's approximation (Fig. 2 discussion and Conclusion 1):
/// `M ≈ 1 + nT/(2π t_f) = 1 + n/a`.
pub fn m_approx(n: f64, tf_t: f64) -> f64 {
    1.0 + n / (TAU * tf_t)
}

/// The path [`amplification`] and [`state`] use for `n`: the closed form for
/// integer `n ≤ 10`, the general path otherwise.
pub fn method_for(n: f64) -> Method {
    if n.fract() == 0.0 && (1.0..=CLOSED_FORM_N_MAX as f64).contains(&n) {
        Method::ClosedForm
    } else {
        Method::General
    }
}

// ---------------------------------------------------------------------------
// Kernels
// ---------------------------------------------------------------------------

/// `c = Cₙ(τ)/τⁿ`, `s = Iₙ(τ)/τⁿ`, `s_m1 = s − 1`.
#[derive(Debug, Clone, Copy)]
struct Kernels {
    c: f64,
    s: f64,
    s_m1: f64,
}

/// Where the power series is used: its terms decrease from the first below here.
#[inline]
fn series_limit(n: f64) -> f64 {
    n + 3.0
}

/// Power series of `Î`, `Ĉ` (regime 1). Terms: `Î = τ² Σ tₖ`,
/// `t₀ = 1/((n+1)(n+2))`, `tₖ₊₁ = −tₖ τ²/((n+2k+3)(n+2k+4))`; `Ĉ = τ Σ uₖ`,
/// `u₀ = 1/(n+1)`, `uₖ₊₁ = −uₖ τ²/((n+2k+2)(n+2k+3))`.
fn series_kernels(n: f64, tau: f64) -> Kernels {
    let t2 = tau * tau;
    let mut t = 1.0 / ((n + 1.0) * (n + 2.0));
    let mut u = 1.0 / (n + 1.0);
    let (mut si, mut sc) = (t, u);
    // At τ ≤ n + 3 ≤ 13 the ratio is < 1 and falls like 1/k²: ~40 terms at most.
    for k in 0..200 {
        let kf = k as f64;
        t *= -t2 / ((n + 2.0 * kf + 3.0) * (n + 2.0 * kf + 4.0));
        u *= -t2 / ((n + 2.0 * kf + 2.0) * (n + 2.0 * kf + 3.0));
        si += t;
        sc += u;
        if t.abs() <= 1e-18 * si.abs() && u.abs() <= 1e-18 * sc.abs() {
            break;
        }
    }
    let s = t2 * si;
    Kernels {
        c: tau * sc,
        s,
        s_m1: s - 1.0,
    }
}

/// `cos(τ − nπ/2)` and `sin(τ − nπ/2)`, with `nπ/2` reduced exactly (mod 2π).
#[inline]
fn shifted_cos_sin(n: f64, tau: f64) -> (f64, f64) {
    let (st, ct) = tau.sin_cos();
    let r = n.rem_euclid(4.0); // exact
    let (sp, cp) = if r == 0.0 {
        (0.0, 1.0)
    } else if r == 1.0 {
        (1.0, 0.0)
    } else if r == 2.0 {
        (0.0, -1.0)
    } else if r == 3.0 {
        (-1.0, 0.0)
    } else {
        (r * FRAC_PI_2).sin_cos()
    };
    (ct * cp + st * sp, st * cp - ct * sp)
}

/// Regime 2 for real `n` (asymptotic, `τ ≥ 36`): particular series truncated at
/// its smallest term, plus the homogeneous Γ term.
fn asymptotic_kernels(n: f64, tau: f64) -> Kernels {
    // b_m = [n]_m τ^{-m}; Î − 1 = Σ_{j≥1} (−1)^j b_{2j}; Ĉ = Σ_j (−1)^j b_{2j+1}.
    let inv = 1.0 / tau;
    let mut b = 1.0;
    let mut s_m1 = 0.0;
    let mut c = 0.0;
    for m in 1..200u32 {
        let next = b * (n - (m as f64 - 1.0)) * inv;
        if next == 0.0 {
            break; // integer n: the series terminates (exact)
        }
        if next.abs() > b.abs() && m as f64 > n + 1.0 {
            break; // optimal truncation: terms started to grow
        }
        b = next;
        let positive = matches!(m % 4, 0 | 1);
        let term = if positive { b } else { -b };
        if m % 2 == 0 {
            s_m1 += term;
        } else {
            c += term;
        }
        if b.abs() < 1e-18 {
            break;
        }
    }
    let g = libm::tgamma(n + 1.0) * tau.powf(-n);
    let (cs, sn) = shifted_cos_sin(n, tau);
    let s_m1 = s_m1 - g * cs;
    Kernels {
        c: c + g * sn,
        s: 1.0 + s_m1,
        s_m1,
    }
}

/// Regime 3 (real `n`, `n + 3 < τ < 36`): march `K̂ = τ⁻ⁿ ∫₀^τ sⁿ e^{−is} ds`
/// from the series value at `τ₀ = n + 3` by 16-point Gauss–Legendre panels.
fn march_kernels(n: f64, tau: f64) -> Kernels {
    let tau0 = series_limit(n);
    let k0 = series_kernels(n, tau0);
    let scale0 = (tau0 / tau).powf(n);
    let (c0, i0) = (k0.c * scale0, k0.s * scale0);
    let (s0, co0) = tau0.sin_cos();
    // K̂(τ₀) = e^{−iτ₀}(C + iI) τ⁻ⁿ
    let mut kr = co0 * c0 + s0 * i0;
    let mut ki = co0 * i0 - s0 * c0;
    let panels = ((tau - tau0) / PANEL).ceil().max(1.0);
    let h = (tau - tau0) / panels;
    let inv_tau = 1.0 / tau;
    for p in 0..(panels as usize) {
        let lo = tau0 + p as f64 * h;
        let c = lo + 0.5 * h;
        let hh = 0.5 * h;
        let (mut sr, mut si) = (0.0, 0.0);
        for (x, w) in GL16_NODES.iter().zip(GL16_WEIGHTS.iter()) {
            for s in [c - hh * x, c + hh * x] {
                let pw = (s * inv_tau).powf(n);
                let (sn, cs) = s.sin_cos();
                sr += w * pw * cs;
                si -= w * pw * sn;
            }
        }
        kr += sr * hh;
        ki += si * hh;
    }
    let (st, ct) = tau.sin_cos();
    let c = ct * kr - st * ki;
    let s = st * kr + ct * ki;
    Kernels {
        c,
        s,
        s_m1: s - 1.0,
    }
}

/// Kernels by the general path (any real n).
fn general_kernels(n: f64, tau: f64) -> Kernels {
    if tau <= series_limit(n) {
        series_kernels(n, tau)
    } else if tau < TAU_ASYMPTOTIC {
        march_kernels(n, tau)
    } else {
        asymptotic_kernels(n, tau)
    }
}

/// Kernels by the closed form for integer `n` (Table 1 generalised): the
/// terminating sums, exact for all τ; the series below `τ = n + 3`, where the
/// closed form cancels catastrophically.
fn closed_kernels(n: u32, tau: f64) -> Kernels {
    let nf = n as f64;
    if tau <= series_limit(nf) {
        return series_kernels(nf, tau);
    }
    // b_m = [n]_m τ^{-m}, m = 0..=n; b_n = n! τ^{-n}.
    let inv = 1.0 / tau;
    let mut b = 1.0;
    let mut s_m1 = 0.0;
    let mut c = 0.0;
    for m in 1..=n {
        b *= (nf - (m as f64 - 1.0)) * inv;
        let term = if matches!(m % 4, 0 | 1) { b } else { -b };
        if m % 2 == 0 {
            s_m1 += term;
        } else {
            c += term;
        }
    }
    let g = b; // n!/τⁿ
    let (st, ct) = tau.sin_cos();
    // cos(τ − nπ/2), sin(τ − nπ/2) by n mod 4 (exact).
    let (cs, sn) = match n % 4 {
        0 => (ct, st),
        1 => (st, -ct),
        2 => (-ct, -st),
        _ => (-st, ct),
    };
    let s_m1 = s_m1 - g * cs;
    Kernels {
        c: c + g * sn,
        s: 1.0 + s_m1,
        s_m1,
    }
}

// ---------------------------------------------------------------------------
// Public evaluation
// ---------------------------------------------------------------------------

fn check_n(n: f64) -> Result<(), ModelError> {
    if n.is_finite() && n > 0.0 && n <= N_MAX {
        Ok(())
    } else {
        Err(ModelError::Exponent(n))
    }
}

fn check_times(tau: f64, a: f64) -> Result<(), ModelError> {
    if !(a.is_finite() && a > 0.0) {
        return Err(ModelError::Inflation(a));
    }
    if !(tau.is_finite() && tau >= 0.0) {
        return Err(ModelError::Time(tau));
    }
    Ok(())
}

/// Assemble the state at τ from the kernels at `min(τ, a)` (Eq. (3)).
fn assemble(n: f64, tau: f64, a: f64, kern: impl Fn(f64) -> Kernels) -> State {
    if tau <= a {
        let k = kern(tau);
        let rho = (tau / a).powf(n);
        State {
            e: rho * k.s,
            de: rho * k.c,
            dev: rho * k.s_m1,
        }
    } else {
        let k = kern(a);
        let theta = tau - a;
        let (sn, cs) = theta.sin_cos();
        let half = (0.5 * theta).sin();
        // E = 1 + (E_f − 1) cos θ + E'_f sin θ, written as
        // E_f cos θ + 2 sin²(θ/2) + E'_f sin θ so that small E (small a, just
        // after inflation) keeps its relative accuracy; E − 1 from the first form.
        State {
            e: k.s * cs + 2.0 * half * half + k.c * sn,
            de: -k.s_m1 * sn + k.c * cs,
            dev: k.s_m1 * cs + k.c * sn,
        }
    }
}

/// `E`, `dE/dτ` by the closed form for integer `n ∈ 1..=10` (Table 1 and its
/// generalisation; small-τ series switch), at `τ = ωt` with `a = ωt_f`.
pub fn closed_form_state(n: u32, tau: f64, a: f64) -> Result<State, ModelError> {
    if !(1..=CLOSED_FORM_N_MAX).contains(&n) {
        return Err(ModelError::ClosedFormExponent(n as f64));
    }
    check_times(tau, a)?;
    Ok(assemble(n as f64, tau, a, |t| closed_kernels(n, t)))
}

/// `E(τ)` by the closed form (see [`closed_form_state`]).
pub fn closed_form_e(n: u32, tau: f64, a: f64) -> Result<f64, ModelError> {
    closed_form_state(n, tau, a).map(|s| s.e)
}

/// `E`, `dE/dτ` by the general path for any real `0 < n ≤ 10`.
pub fn general_state(n: f64, tau: f64, a: f64) -> Result<State, ModelError> {
    check_n(n)?;
    check_times(tau, a)?;
    Ok(assemble(n, tau, a, |t| general_kernels(n, t)))
}

/// `E(τ)` by the general path (see [`general_state`]).
pub fn general_e(n: f64, tau: f64, a: f64) -> Result<f64, ModelError> {
    general_state(n, tau, a).map(|s| s.e)
}

/// `E`, `dE/dτ` by the path [`method_for`] selects (the solver's path).
pub fn state(n: f64, tau: f64, a: f64) -> Result<State, ModelError> {
    match method_for(n) {
        Method::ClosedForm => closed_form_state(n as u32, tau, a),
        Method::General => general_state(n, tau, a),
    }
}

/// Direct adaptive quadrature (G7–K15) of Duhamel's integral, Eq. (3):
/// `E(τ) = ∫₀^τ sin(τ−s) f(s/a) ds` (`kernel = sin`) or
/// `E'(τ) = ∫₀^τ cos(τ−s) f(s/a) ds` (`kernel = cos`), independent of the
/// series and closed forms. Integrated in the lag `u = τ − s`; the range is split
/// at `s = a` (the kink of `f`) and into chunks of length ≤ 2; each chunk is integrated to `1e-12` relative or
/// `1e-13 · ∫|integrand|` absolute (10× above the rounding floor).
fn duhamel_quadrature(n: f64, tau: f64, a: f64, cosine: bool) -> Result<Estimate, ModelError> {
    check_n(n)?;
    check_times(tau, a)?;
    if tau > TAU_QUADRATURE_MAX {
        return Err(ModelError::QuadratureTime(tau));
    }
    // In the lag variable u = τ − s. The nodes themselves carry rounding of
    // ≈ ε·τ, so the absolute accuracy floor of this path is ~1e-16·τ
    // (≈ 5e-12 at τ = 6e4, measured); the GK tolerance is far below that.
    let f = |u: f64| {
        let s = tau - u;
        if s < a { (s / a).max(0.0).powf(n) } else { 1.0 }
    };
    let integrand = |u: f64| {
        let k = if cosine { u.cos() } else { u.sin() };
        k * f(u)
    };
    // ∫ over [u0, u1] of a bound on |kernel|: min(1, u) for sin, 1 for cos.
    let kernel_mass = |u0: f64, u1: f64| -> f64 {
        if cosine {
            u1 - u0
        } else if u1 <= 1.0 {
            0.5 * (u1 * u1 - u0 * u0)
        } else if u0 >= 1.0 {
            u1 - u0
        } else {
            0.5 * (1.0 - u0 * u0) + (u1 - 1.0)
        }
    };
    let mut total = Estimate {
        value: 0.0,
        abs_error: 0.0,
        subdivisions: 0,
        evaluations: 0,
    };
    // Split at the kink of f (s = a, i.e. u = τ − a).
    let kink = (tau - a).max(0.0);
    let segments = [(0.0, kink), (kink, tau)];
    for &(lo, hi) in &segments {
        if hi <= lo {
            continue;
        }
        let chunks = ((hi - lo) / QUAD_CHUNK).ceil().max(1.0);
        let h = (hi - lo) / chunks;
        for i in 0..(chunks as usize) {
            let u0 = lo + i as f64 * h;
            let u1 = if i + 1 == chunks as usize { hi } else { u0 + h };
            let fmax = f(u0); // f is non-increasing in u
            let tol = Tolerance::new(1e-13 * fmax * kernel_mass(u0, u1), 1e-12);
            let est =
                quadrature::integrate(integrand, u0, u1, tol).map_err(ModelError::Quadrature)?;
            total.value += est.value;
            total.abs_error += est.abs_error;
            total.subdivisions += est.subdivisions;
            total.evaluations += est.evaluations;
        }
    }
    Ok(total)
}

/// `E(τ)` by direct adaptive quadrature of Duhamel's integral (Eq. (3)), with
/// its error estimate. Independent of [`closed_form_e`] and [`general_e`];
/// cost grows linearly with τ (≤ [`TAU_QUADRATURE_MAX`]). Accurate to ~1e-12
/// relative for τ ≲ 10³; beyond, node rounding limits the absolute error to
/// ~1e-16·τ.
pub fn quadrature_e(n: f64, tau: f64, a: f64) -> Result<Estimate, ModelError> {
    duhamel_quadrature(n, tau, a, false)
}

/// `dE/dτ` by direct adaptive quadrature (`∫₀^τ cos(τ−s) f(s/a) ds`).
pub fn quadrature_de(n: f64, tau: f64, a: f64) -> Result<Estimate, ModelError> {
    duhamel_quadrature(n, tau, a, true)
}

/// The Note's Table 1 as printed (after OCR correction), evaluated naively:
/// `n = 1..=4`, both columns (`τ ≤ a` and `τ > a`). Kept to document and test
/// the table; it cancels catastrophically for small `a` (see tests) and is not
/// used by the solver. `None` for other `n`.
pub fn table1_e(n: u32, tau: f64, a: f64) -> Option<f64> {
    let x = tau / a;
    let (s, c) = tau.sin_cos();
    let (sd, cd) = (tau - a).sin_cos();
    let inflating = tau <= a;
    Some(match (n, inflating) {
        (1, true) => x - s / a,
        (1, false) => 1.0 + sd / a - s / a,
        (2, true) => x * x - 2.0 / (a * a) * (1.0 - c),
        (2, false) => 1.0 + 2.0 / a * sd + 2.0 / (a * a) * c - 2.0 / (a * a) * cd,
        (3, true) => x.powi(3) - 6.0 / a.powi(3) * (tau - s),
        (3, false) => {
            1.0 + (3.0 / a - 6.0 / a.powi(3)) * sd + 6.0 / a.powi(3) * s - 6.0 / (a * a) * cd
        }
        (4, true) => x.powi(4) - 24.0 / a.powi(4) * (tau * tau / 2.0 - 1.0 + c),
        (4, false) => {
            1.0 + (4.0 / a - 24.0 / a.powi(3)) * sd
                - 24.0 / a.powi(4) * c
                - (12.0 / (a * a) - 24.0 / a.powi(4)) * cd
        }
        _ => return None,
    })
}

/// The load amplification factor `M` for exponent `n` and fill ratio
/// `t_f/T` (Fig. 2), by the path [`method_for`] selects.
pub fn amplification(n: f64, tf_t: f64) -> Result<Peak, ModelError> {
    amplification_by(n, tf_t, method_for(n))
}

/// [`amplification`] by a chosen path (`ClosedForm` requires integer `n ≤ 10`).
///
/// `M = 1 + R`, `R = √((E_f − 1)² + E'_f²)`, `τ_max = a + atan2(E'_f, E_f − 1)`
/// (mod 2π); the inflation phase cannot exceed this (module docs).
pub fn amplification_by(n: f64, tf_t: f64, method: Method) -> Result<Peak, ModelError> {
    check_n(n)?;
    if !(tf_t.is_finite() && (TF_T_MIN..=TF_T_MAX).contains(&tf_t)) {
        return Err(ModelError::FillRatio(tf_t));
    }
    let a = TAU * tf_t;
    let k = match method {
        Method::ClosedForm => {
            if method_for(n) != Method::ClosedForm {
                return Err(ModelError::ClosedFormExponent(n));
            }
            closed_kernels(n as u32, a)
        }
        Method::General => general_kernels(n, a),
    };
    // At τ = a: E_f − 1 = Î − 1, E'_f = Ĉ.
    let amplitude = k.s_m1.hypot(k.c);
    let phase = if amplitude <= FLAT_AMPLITUDE {
        0.0
    } else {
        let p = k.c.atan2(k.s_m1);
        if p < 0.0 { p + TAU } else { p }
    };
    // Guard against atan2 returning exactly 2π after the shift (p = −0 is mapped to 0).
    let phase = if phase >= TAU { 0.0 } else { phase };
    Ok(Peak {
        m: 1.0 + amplitude,
        amplitude,
        a,
        tau_max: a + phase,
        phase,
        e_f: k.s,
        de_f: k.c,
        method,
    })
}

#[cfg(test)]
mod tests {
    //! Verification of the three independent paths against each other, the
    //! Note's Table 1, exact identities, limits and a brute-force maximum.
    use super::*;
    use std::f64::consts::PI;

    const NS: [f64; 9] = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0];
    const TFS: [f64; 12] = [
        1e-4, 1e-3, 1e-2, 0.05, 0.1, 0.3, 1.0, 2.0, 5.0, 10.0, 30.0, 100.0,
    ];

    fn rel(x: f64, y: f64) -> f64 {
        let d = (x - y).abs();
        if d == 0.0 {
            0.0
        } else {
            d / x.abs().max(y.abs())
        }
    }

    /// Sample instants: inside the inflation phase (including tiny τ, where E is
    /// ~1e-20 and only relative accuracy is meaningful), at full inflation and
    /// just after it.
    fn samples(a: f64) -> [f64; 10] {
        [
            1e-3 * a,
            0.1 * a,
            0.37 * a,
            0.5 * a,
            0.9 * a,
            a,
            a * (1.0 + 1e-3),
            a + 0.5,
            a + FRAC_PI_2,
            a + 3.0,
        ]
    }

    /// The three paths agree on E to 1e-9 relative over the whole grid.
    ///
    /// Tolerance: the series, closed form and march are accurate to ~1e-14
    /// relative; the quadrature is requested to 1e-12 relative per chunk plus
    /// 1e-13·∫|integrand| absolute, i.e. ≲ 1e-13·τ ≈ 7e-11 at τ ≈ 700 (E ≥ 1 − R
    /// there). 1e-9 is the accuracy the solver promises for M, with margin.
    /// dE/dτ crosses zero, so it is compared on the scale |E| + |E'| (both are
    /// components of the same oscillation and carry the same absolute error).
    #[test]
    fn closed_general_and_quadrature_agree() {
        let (mut max_qg, mut max_cg, mut max_cq, mut max_d) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for &n in &NS {
            for &tf in &TFS {
                let a = TAU * tf;
                for tau in samples(a) {
                    let g = general_state(n, tau, a).unwrap();
                    let q = quadrature_e(n, tau, a).unwrap().value;
                    let dq = quadrature_de(n, tau, a).unwrap().value;
                    let r = rel(g.e, q);
                    assert!(
                        r <= 1e-9,
                        "n={n} tf/T={tf} τ={tau}: general {} vs quad {q} ({r:e})",
                        g.e
                    );
                    max_qg = max_qg.max(r);
                    let rd = (g.de - dq).abs() / (g.e.abs() + g.de.abs());
                    assert!(rd <= 1e-9, "n={n} tf/T={tf} τ={tau}: E' {} vs {dq}", g.de);
                    max_d = max_d.max(rd);
                    if method_for(n) == Method::ClosedForm {
                        let c = closed_form_state(n as u32, tau, a).unwrap();
                        let r = rel(c.e, g.e);
                        assert!(
                            r <= 1e-9,
                            "n={n} tf/T={tf} τ={tau}: closed {} vs general {}",
                            c.e,
                            g.e
                        );
                        max_cg = max_cg.max(r);
                        max_cq = max_cq.max(rel(c.e, q));
                        let rd = (c.de - g.de).abs() / (c.e.abs() + c.de.abs());
                        assert!(rd <= 1e-9);
                    }
                }
            }
        }
        eprintln!(
            "max rel diff E: general–quad {max_qg:.2e}, closed–general {max_cg:.2e}, closed–quad {max_cq:.2e}; E' general–quad {max_d:.2e}"
        );
    }

    /// M and τ_max by the closed form and by the general path (integer n):
    /// both are ~1e-14 accurate, so 1e-9 has ample margin; and E(τ_max) = M.
    #[test]
    fn amplification_closed_vs_general() {
        let (mut worst, mut worst_r) = (0.0f64, 0.0f64);
        for n in 1..=6u32 {
            for &tf in TFS.iter().chain([1e-6, 1e-5, 0.7, 3.3, 1e3, 1e4].iter()) {
                let c = amplification_by(n as f64, tf, Method::ClosedForm).unwrap();
                let g = amplification_by(n as f64, tf, Method::General).unwrap();
                worst = worst.max(rel(c.m, g.m));
                assert!(rel(c.m, g.m) <= 1e-9, "n={n} tf={tf}: {} vs {}", c.m, g.m);
                // R itself (M − 1) also agrees, except where it is ~0 (n = 1,
                // integer t_f/T: the phase is then undefined).
                if c.amplitude > 1e-6 {
                    worst_r = worst_r.max(rel(c.amplitude, g.amplitude));
                    assert!(rel(c.amplitude, g.amplitude) <= 1e-9, "n={n} tf={tf}");
                    assert!(
                        (c.tau_max - g.tau_max).abs() <= 1e-9 * c.tau_max,
                        "n={n} tf={tf}"
                    );
                }
                let at = closed_form_state(n, c.tau_max, c.a).unwrap();
                assert!(
                    rel(at.e, c.m) <= 1e-13,
                    "E(τ_max) = {} vs M = {}",
                    at.e,
                    c.m
                );
                assert!(at.de.abs() <= 1e-12, "dE/dτ at the maximum = {}", at.de);
            }
        }
        eprintln!("max rel diff closed–general: M {worst:.2e}, R = M − 1 {worst_r:.2e}");
    }

    /// n = 1: M = 1 + |sin(π t_f/T)|/(π t_f/T) exactly (derived in the module
    /// docs). Both paths evaluate it to rounding (~1e-15), checked to 1e-12.
    #[test]
    fn n1_identity() {
        let mut worst = 0.0f64;
        for i in 0..=200 {
            let tf = 10f64.powf(-6.0 + 10.0 * i as f64 / 200.0);
            let x = PI * tf;
            let exact = 1.0 + x.sin().abs() / x;
            for method in [Method::ClosedForm, Method::General] {
                let m = amplification_by(1.0, tf, method).unwrap().m;
                worst = worst.max(rel(m, exact));
                assert!(rel(m, exact) <= 1e-12, "tf={tf} {method:?}: {m} vs {exact}");
            }
        }
        // At integer t_f/T the history after inflation is flat: M = 1, t_max = t_f.
        let p = amplification(1.0, 3.0).unwrap();
        assert!(p.amplitude < 1e-15 && p.tau_max == p.a);
        eprintln!("n=1 identity worst rel error {worst:.2e}");
    }

    /// Limits: M → 2 as t_f/T → 0 (2 − M = O(a²) ≈ 4e-11 at 1e-6), M → 1 as
    /// t_f/T → ∞ with the Note's M − 1 ≈ n/a for n > 1 (correction O(1/a)), and
    /// M ∈ [1, 2] everywhere (R ≤ ∫f' = 1).
    #[test]
    fn limits_and_bounds() {
        for &n in NS.iter().chain([0.01, 0.1, 8.0, 9.5, 10.0].iter()) {
            let small = amplification(n, TF_T_MIN).unwrap();
            assert!(2.0 - small.m < 1e-9 && small.m <= 2.0, "n={n}: {}", small.m);
            let big = amplification(n, TF_T_MAX).unwrap();
            let a = big.a;
            // n ≥ 1: R ≈ n/a; n < 1: the Γ(n+1) a^{-n} term of the impulse at s = 0 dominates.
            let scale = (n / a).max(libm::tgamma(n + 1.0) * a.powf(-n));
            assert!(big.amplitude <= 2.0 * scale, "n={n}: R = {}", big.amplitude);
            if n > 1.0 {
                // |R − n/a| ≤ Γ(n+1) a^{-n} (the f''(0)-type end correction,
                // dominant for 1 < n < 2) + O(n²/a²).
                let dev = (big.amplitude - n / a).abs();
                let bound = 1.5 * libm::tgamma(n + 1.0) * a.powf(-n) + n * n / (a * a);
                assert!(
                    dev <= bound,
                    "n={n}: R = {}, n/a = {}",
                    big.amplitude,
                    n / a
                );
                // t_max ≈ t_f + T/4.
                assert!((big.dt_over_period() - 0.25).abs() < 1e-3);
            }
            for i in 0..=100 {
                let tf = 10f64.powf(-6.0 + 10.0 * i as f64 / 100.0);
                let p = amplification(n, tf).unwrap();
                assert!((1.0..=2.0).contains(&p.m), "n={n} tf={tf}: M = {}", p.m);
                assert!((0.0..TAU).contains(&p.phase));
            }
        }
    }

    /// Independent brute-force maximum: sample E by direct quadrature over one
    /// period after full inflation (64 points) and over the inflation phase,
    /// then refine the best sample by golden-section search on the quadrature
    /// values. Agreement of M to 1e-9 (quadrature accurate to ~1e-12; golden
    /// section converges to the noise level). τ_max is only determined to
    /// ~√(1e-12/R), so it is checked to 1e-4.
    #[test]
    fn brute_force_maximum() {
        let cases = [
            (0.5, 0.05),
            (1.0, 0.3),
            (2.5, 1.0),
            (4.0, 2.0),
            (1.5, 5.0),
            (3.0, 0.01),
            (6.0, 0.1),
        ];
        for (n, tf) in cases {
            let p = amplification(n, tf).unwrap();
            let a = p.a;
            let e = |t: f64| quadrature_e(n, t, a).unwrap().value;
            let mut best = (0.0, f64::NEG_INFINITY);
            let mut grid = Vec::new();
            for i in 0..=64 {
                grid.push(a * i as f64 / 64.0);
                grid.push(a + TAU * i as f64 / 64.0);
            }
            for &t in &grid {
                let v = e(t);
                if v > best.1 {
                    best = (t, v);
                }
            }
            let h = (TAU / 64.0).max(a / 64.0);
            let (mut lo, mut hi) = ((best.0 - h).max(0.0), best.0 + h);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            let (mut f1, mut f2) = (e(x1), e(x2));
            for _ in 0..60 {
                if f1 > f2 {
                    hi = x2;
                    x2 = x1;
                    f2 = f1;
                    x1 = hi - g * (hi - lo);
                    f1 = e(x1);
                } else {
                    lo = x1;
                    x1 = x2;
                    f1 = f2;
                    x2 = lo + g * (hi - lo);
                    f2 = e(x2);
                }
            }
            let (tb, mb) = if f1 > f2 { (x1, f1) } else { (x2, f2) };
            eprintln!(
                "brute force n={n} tf/T={tf}: rel diff M {:.1e}, |Δτ_max| {:.1e}",
                rel(mb, p.m),
                (tb - p.tau_max).abs()
            );
            assert!(rel(mb, p.m) <= 1e-9, "n={n} tf={tf}: brute {mb} vs {}", p.m);
            assert!(
                (tb - p.tau_max).abs() <= 1e-4 * p.tau_max,
                "n={n} tf={tf}: τ {tb} vs {}",
                p.tau_max
            );
        }
    }

    /// The inflation phase never beats the post-inflation maximum (module
    /// docs): dense sampling (spacing ≤ 0.2, ≥ 30 per period) of the general
    /// path over [0, a] checks E ≤ M and the inner inequality
    /// |W(τ)| = hypot(E − f, E') ≤ R + 1 − f(τ) (slack 1e-12: rounding).
    #[test]
    fn inflation_phase_never_exceeds_m() {
        for &n in NS.iter().chain([0.1, 0.25, 0.75].iter()) {
            for &tf in &TFS {
                let p = amplification(n, tf).unwrap();
                let a = p.a;
                let steps = ((a / 0.2).ceil() as usize).clamp(50, 4000);
                for i in 0..=steps {
                    let tau = a * i as f64 / steps as f64;
                    let s = general_state(n, tau, a).unwrap();
                    let f = (tau / a).powf(n);
                    assert!(
                        s.e <= p.m + 1e-12,
                        "n={n} tf={tf} τ={tau}: E={} > M={}",
                        s.e,
                        p.m
                    );
                    let w = s.dev.hypot(s.de);
                    assert!(w <= p.amplitude + 1.0 - f + 1e-12, "n={n} tf={tf} τ={tau}");
                }
            }
        }
    }

    /// Table 1 of the Note (OCR-corrected, both columns) equals the derived
    /// closed forms where it is well conditioned: τ ≥ 2 and a ≥ 1.9, where the
    /// naive n = 4 row loses at most ~720 ε/τ⁶ ≈ 1e-15 (checked to 1e-11).
    #[test]
    fn table1_matches_derivation() {
        for n in 1..=4u32 {
            for &tf in &[0.3, 1.0, 2.0, 5.0, 30.0] {
                let a = TAU * tf;
                for tau in samples(a).into_iter().filter(|&t| t >= 2.0) {
                    let t = table1_e(n, tau, a).unwrap();
                    let c = closed_form_e(n, tau, a).unwrap();
                    assert!(
                        rel(t, c) <= 1e-11,
                        "n={n} tf={tf} τ={tau}: table {t} vs {c}"
                    );
                }
            }
        }
        assert!(table1_e(5, 1.0, 1.0).is_none());
    }

    /// Why the series switch exists: evaluated naively, Table 1's n = 4 row at
    /// t_f/T = 1e-3 (a ≈ 6.3e-3) divides a rounding error of ~1e-16 in
    /// `τ²/2 − 1 + cos τ` (true value ≈ τ⁴/24 ≈ 6.5e-11) by a⁴/24 ≈ 6.5e-11:
    /// E ≈ a²/30 ≈ 1.3e-6 is then wrong by 10 % or more. The closed form with
    /// the switch matches quadrature to 1e-9 at the same points.
    #[test]
    fn naive_table1_n4_is_wrong_at_small_fill_ratio() {
        let a = TAU * 1e-3;
        let mut worst = 0.0f64;
        for k in 1..=10 {
            let tau = a * k as f64 / 10.0;
            let q = quadrature_e(4.0, tau, a).unwrap().value;
            let c = closed_form_e(4, tau, a).unwrap();
            assert!(rel(c, q) <= 1e-9);
            worst = worst.max(rel(table1_e(4, tau, a).unwrap(), q));
        }
        eprintln!("naive Table 1 n=4 at tf/T=1e-3: worst rel error {worst:.2}");
        assert!(worst > 0.1, "naive n=4 error only {worst}");
    }

    /// The general path is continuous across its regime switches (series →
    /// march at n + 3, march → asymptotic at 36): the two neighbouring methods
    /// evaluated at the same τ agree to 1e-13 relative on Î and 1e-13 absolute
    /// on Ĉ (their own accuracies are ~1e-15).
    #[test]
    fn regime_switches_are_seamless() {
        for &n in NS.iter().chain([0.01, 0.3, 7.5, 9.5, 10.0].iter()) {
            let t0 = series_limit(n);
            for tau in [t0 + 0.01, t0 + 1.0] {
                // the march from t0 vs the series continued past its switch point
                let m = march_kernels(n, tau);
                let s = series_kernels(n, tau);
                assert!(
                    rel(m.s, s.s) <= 1e-13 && (m.c - s.c).abs() <= 1e-13,
                    "n={n} τ={tau}"
                );
            }
            for tau in [36.0, 40.0, 50.0] {
                let m = march_kernels(n, tau);
                let s = asymptotic_kernels(n, tau);
                assert!(
                    (m.s_m1 - s.s_m1).abs() <= 1e-13 && (m.c - s.c).abs() <= 1e-13,
                    "n={n} τ={tau}: march ({}, {}) asymptotic ({}, {})",
                    m.s_m1,
                    m.c,
                    s.s_m1,
                    s.c
                );
            }
        }
    }

    /// Outer corners of the accepted range (n ∈ [0.01, 10], t_f/T ∈ [1e-6, 1e4])
    /// against quadrature at full inflation (E_f, E'_f determine M). At
    /// t_f/T = 1e4 (τ ≈ 6.3e4) the quadrature's absolute accuracy is ~1e-11
    /// (node rounding ε·τ), so M is compared to 1e-9 relative; R = M − 1 ≈ 7e-5
    /// is then only checked to ~1e-6 by quadrature — for integer n the closed
    /// form checks the general path's R there to 1e-9
    /// (`amplification_closed_vs_general`).
    #[test]
    fn range_corners_against_quadrature() {
        for &(n, tf) in &[
            (0.01, 1e-6),
            (10.0, 1e-6),
            (0.01, 1.0),
            (10.0, 1.0),
            (9.5, 3.0),
            (0.1, 1e4),
            (4.5, 1e4),
        ] {
            let p = amplification(n, tf).unwrap();
            let e = quadrature_e(n, p.a, p.a).unwrap().value;
            let de = quadrature_de(n, p.a, p.a).unwrap().value;
            let m = 1.0 + (e - 1.0).hypot(de);
            assert!(rel(m, p.m) <= 1e-9, "n={n} tf={tf}: quad M {m} vs {}", p.m);
            eprintln!(
                "corner n={n} tf/T={tf}: rel diff M {:.1e}, R {:.1e}",
                rel(m, p.m),
                rel(m - 1.0, p.amplitude)
            );
        }
    }

    #[test]
    fn invalid_inputs_are_errors_not_panics() {
        assert!(matches!(
            amplification(0.0, 1.0),
            Err(ModelError::Exponent(_))
        ));
        assert!(amplification(f64::NAN, 1.0).is_err());
        assert!(amplification(10.5, 1.0).is_err());
        assert!(matches!(
            amplification(2.0, 1e-7),
            Err(ModelError::FillRatio(_))
        ));
        assert!(amplification(2.0, 2e4).is_err());
        assert!(amplification(2.0, f64::INFINITY).is_err());
        assert!(amplification_by(2.5, 1.0, Method::ClosedForm).is_err());
        assert!(closed_form_e(0, 1.0, 1.0).is_err());
        assert!(closed_form_e(11, 1.0, 1.0).is_err());
        assert!(general_e(2.0, -1.0, 1.0).is_err());
        assert!(general_e(2.0, 1.0, 0.0).is_err());
        assert!(quadrature_e(2.0, 2e6, 1.0).is_err());
        assert_eq!(general_e(2.0, 0.0, 1.0).unwrap(), 0.0);
        assert_eq!(quadrature_e(2.0, 0.0, 1.0).unwrap().value, 0.0);
    }
}
