//! Solar thermal deflection of a thin-walled seamless tube — the model of
//! "Solar Deflection of Thin-Walled Cylindrical, Extendible Structures" as
//! corrected by its erratum (σ, not α, in the radiation terms of Eqs. (6),
//! (10) and (15)). The paper itself is not at hand; the model is the
//! reconstruction in `shared/reference/boom.md` (equation numbers a best
//! guess), re-derived here:
//!
//! * **Eq. (6)**, steady circumferential balance per unit wall area, φ from the
//!   subsolar line, R = D/2, S_n = S sin β:
//!   `(k t/R²) T'' + α_s S_n max(cos φ, 0) − ε_o σ T⁴ − q_in(φ) = 0`,
//!   q_in the net infrared flux leaving the inner surface (gray, diffuse
//!   cavity of emissivity ε_i).
//! * **Eq. (10)**, linearisation `σT⁴ ≈ σT_av⁴ + 4σT_av³ (T − T_av)`; the mean
//!   of Eq. (6) (q_in has zero mean: the cavity only redistributes) gives
//!   `ε_o σ T_av⁴ = α_s S_n / π` (the mean of max(cos φ, 0) is 1/π).
//! * **Eq. (15)**, the first harmonic (the cos φ coefficient of max(cos φ, 0)
//!   is 1/2): `T1 = (α_s S_n/2) / (k t/R² + 4 ε_o σ T_av³ + h_in)`,
//!   `h_in = [4 ε_i/(4 − ε_i)] 4σT_av³` (derived in [`cavity_factor`]).
//! * Bending of a thin tube (only the first harmonic has a moment about the
//!   neutral axis): `κ = a_T T1 / R`; tip deflection `κL²/2` (small rotation)
//!   and `(1 − cos κL)/κ` (exact circular arc); slope κL. The boom bows away
//!   from the sun.
//!
//! The independent check is [`finite_volume`]: Eq. (6) with T⁴ exact and the
//! cavity exchange integrated with exact cell-to-cell view factors of the
//! inside of a circular tube ([`view_factor_row`]), solved by Newton's
//! method on a circumferential grid.
//!
//! Not modelled (as in the reconstruction): axial conduction, the boom's own
//! deflection changing the sun angle along its length, planetary infrared and
//! albedo, transient effects, seam/overlap of open-section booms.

use std::f64::consts::PI;

/// The boom and its environment, SI units (angles in radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boom {
    /// Outer diameter D [m].
    pub d: f64,
    /// Wall thickness t [m].
    pub t_wall: f64,
    /// Cantilever length L [m].
    pub length: f64,
    /// Wall thermal conductivity k [W/(m K)].
    pub k_wall: f64,
    /// Linear thermal expansion coefficient a_T [1/K].
    pub cte: f64,
    /// Solar absorptivity α_s of the outer surface.
    pub alpha_s: f64,
    /// Infrared emissivity ε_o of the outer surface (> 0).
    pub eps_o: f64,
    /// Infrared emissivity ε_i of the inner surface; 0 ignores the cavity.
    pub eps_i: f64,
    /// Solar flux S [W/m²].
    pub s: f64,
    /// Angle β between the sun line and the boom axis [rad].
    pub sun_angle: f64,
}

impl Boom {
    /// Mid-wall radius would differ from D/2 by t/2; the thin-wall model uses
    /// R = D/2 throughout (as the reconstruction does).
    pub fn radius(&self) -> f64 {
        0.5 * self.d
    }
    /// Solar flux normal to the boom axis, S_n = S sin β.
    pub fn s_normal(&self) -> f64 {
        self.s * self.sun_angle.sin().max(0.0)
    }
    /// Circumferential conductance k t / R² [W/(m² K)] (Eq. 6).
    pub fn h_cond(&self) -> f64 {
        let r = self.radius();
        self.k_wall * self.t_wall / (r * r)
    }
}

/// The constant that multiplies T⁴ in each equation. The corrected equations
/// use σ in both; the misreadings of the printed text put the absorptivity
/// there instead (see `solar.rs` for how its number is given units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Radiation {
    /// In the mean balance, Eq. (10) [W/(m² K⁴)].
    pub mean: f64,
    /// In the first-harmonic balance, Eq. (15) [W/(m² K⁴)].
    pub harmonic: f64,
}

impl Radiation {
    pub fn corrected(sigma: f64) -> Self {
        Radiation {
            mean: sigma,
            harmonic: sigma,
        }
    }
}

/// The closed-form (linearised) solution, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosedForm {
    /// Mean wall temperature T_av [K] from ε_o X T_av⁴ = α_s S_n/π.
    pub t_av: f64,
    /// X T_av⁴ [W/m²] with X the mean-balance constant (σ when corrected).
    pub x_tav4: f64,
    /// X T_av³ [W/(m² K)] with X the Eq. (15) constant (σ when corrected).
    pub x_tav3: f64,
    /// k t/R² [W/(m² K)].
    pub h_cond: f64,
    /// 4 ε_o X T_av³ [W/(m² K)].
    pub h_rad: f64,
    /// [4ε_i/(4−ε_i)] 4 X T_av³ [W/(m² K)].
    pub h_cav: f64,
    /// First-harmonic amplitude T1 [K].
    pub t1: f64,
    pub bending: Bending,
}

/// Curvature and tip response from a first-harmonic amplitude.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bending {
    /// κ = a_T T1/R [1/m].
    pub curvature: f64,
    /// κL²/2 [m].
    pub tip_deflection: f64,
    /// (1 − cos κL)/κ [m], exact for a circular arc.
    pub tip_deflection_arc: f64,
    /// κL [rad].
    pub tip_slope: f64,
}

/// Bending of the thin tube from the first harmonic T1: the thermal moment of
/// T1 cos φ over the wall, ∫ a_T T y dA / I with y = R cos φ, dA = tR dφ and
/// I = πR³t, is κ = a_T T1/R; higher harmonics have no moment.
pub fn bending(b: &Boom, t1: f64) -> Bending {
    let kappa = b.cte * t1 / b.radius();
    let kl = kappa * b.length;
    // (1 − cos κL)/κ = 2 sin²(κL/2)/κ, free of cancellation for small κL.
    let arc = if kappa == 0.0 {
        0.0
    } else {
        2.0 * (0.5 * kl).sin().powi(2) / kappa
    };
    Bending {
        curvature: kappa,
        tip_deflection: 0.5 * kappa * b.length * b.length,
        tip_deflection_arc: arc,
        tip_slope: kl,
    }
}

/// The exchange factor of a gray diffuse cavity for the first harmonic:
/// the net flux leaving the inner wall is `[4ε/(4−ε)] · E1 cos φ` when the
/// emissive power is `E0 + E1 cos φ`.
///
/// Derivation (view factor of the inside of a long circular tube, Sparrow &
/// Cess / Siegel & Howell's 2-D kernel `dF = cos θ₁ cos θ₂ /(2r) ds₂`): two
/// generators at angular separation Δ are a chord r = 2R sin(Δ/2) apart and
/// both cosines equal sin(Δ/2), so `dF = ¼ |sin(Δ/2)| dφ'`. Its Fourier
/// coefficients are `f_n = ∫ dF cos nΔ = 1/(1 − 4n²)`: f₀ = 1 (closure),
/// f₁ = −1/3. Radiosity J = εE + (1 − ε)G with G = F∗J, for the n = 1 mode:
/// `J₁ = εE₁ / (1 − (1−ε) f₁) = 3εE₁/(4 − ε)`, and the net flux
/// `q₁ = J₁ − G₁ = (1 − f₁) J₁ = 4εE₁/(4 − ε)`. With E₁ = 4σT_av³ T1 this is
/// the h_in of Eq. (15). Checked numerically against the discrete cavity
/// operator (exact crossed-string view factors) in the tests.
pub fn cavity_factor(eps_i: f64) -> f64 {
    4.0 * eps_i / (4.0 - eps_i)
}

/// The closed form, Eqs. (10) and (15), with the constants `rad` (σ for the
/// corrected equations).
pub fn closed_form(b: &Boom, rad: Radiation) -> ClosedForm {
    let absorbed_mean = b.alpha_s * b.s_normal() / PI;
    // ε_o X T_av⁴ = α_s S_n / π.
    let x_tav4_mean = absorbed_mean / b.eps_o;
    let t_av = (x_tav4_mean / rad.mean).powf(0.25);
    let x_tav3 = rad.harmonic * t_av.powi(3);
    let h_cond = b.h_cond();
    let h_rad = 4.0 * b.eps_o * x_tav3;
    let h_cav = cavity_factor(b.eps_i) * 4.0 * x_tav3;
    let t1 = 0.5 * b.alpha_s * b.s_normal() / (h_cond + h_rad + h_cav);
    ClosedForm {
        t_av,
        x_tav4: x_tav4_mean,
        x_tav3,
        h_cond,
        h_rad,
        h_cav,
        t1,
        bending: bending(b, t1),
    }
}

// ---------------------------------------------------------------------------
// Finite-volume solution of the full nonlinear Eq. (6).

/// Why the finite-volume solution failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FvError {
    #[error("finite-volume grid needs 8 to {FV_CELLS_MAX} cells (got {0})")]
    Cells(usize),
    #[error(
        "finite-volume Newton iteration did not converge in {0} iterations (residual {1:.3e} W/m^2)"
    )]
    NoConvergence(usize, f64),
    #[error("finite-volume Jacobian is singular")]
    Singular,
}

/// Largest grid [`finite_volume`] accepts (dense Newton: O(N³) per step).
pub const FV_CELLS_MAX: usize = 512;
/// Newton iteration limit.
const FV_MAX_ITER: usize = 200;

/// The nonlinear circumferential solution.
#[derive(Debug, Clone, PartialEq)]
pub struct FvSolution {
    /// Cell temperatures [K]; cell i is centred on φ_i = 2πi/N (i = 0 subsolar).
    pub t: Vec<f64>,
    /// Circumferential mean [K].
    pub t_mean: f64,
    /// First harmonic (2/N) Σ T_i cos φ_i [K] — the part that bends the tube.
    pub t1: f64,
    pub t_min: f64,
    pub t_max: f64,
    pub iterations: usize,
}

/// Exact view factors F_{0j} of an N-cell circumferential grid on the inside
/// of a long circular tube (cell j spans φ_j ± Δ/2, Δ = 2π/N; the matrix is
/// circulant and symmetric, F_ij = row[(j − i) mod N]).
///
/// `F_ij Δ = ∫_i ∫_j ¼|sin((φ−φ')/2)| dφ' dφ` (the kernel of
/// [`cavity_factor`]), integrated in closed form with the even second
/// antiderivative `H(u) = |u|/2 − sin(|u|/2)` (H'' = ¼ sin(|u|/2) on
/// |u| ≤ 2π, H(0) = H'(0) = 0): `F_ij Δ = H(b_i−a_j) − H(a_i−a_j) −
/// H(b_i−b_j) + H(a_i−b_j)`. The self factor is 1 − chord/arc, as Hottel's
/// crossed strings give for a concave arc; the tests compare every entry with
/// the crossed-string rule.
pub fn view_factor_row(n: usize) -> Vec<f64> {
    let delta = 2.0 * PI / n as f64;
    let h = |u: f64| {
        let a = u.abs();
        0.5 * a - (0.5 * a).sin()
    };
    (0..n)
        .map(|j| {
            // Cell 0 = [−Δ/2, Δ/2], cell j = [jΔ − Δ/2, jΔ + Δ/2].
            let (a0, b0) = (-0.5 * delta, 0.5 * delta);
            let (aj, bj) = (
                j as f64 * delta - 0.5 * delta,
                j as f64 * delta + 0.5 * delta,
            );
            (h(b0 - aj) - h(a0 - aj) - h(b0 - bj) + h(a0 - bj)) / delta
        })
        .collect()
}

/// Hottel's crossed-string view factor between arcs i and j of the grid (unit
/// radius): (crossed − uncrossed)/(2 arc), strings being chords. Used only to
/// check [`view_factor_row`].
pub fn view_factor_crossed_strings(n: usize, i: usize, j: usize) -> f64 {
    let delta = 2.0 * PI / n as f64;
    let chord = |p: f64, q: f64| 2.0 * (0.5 * (p - q)).sin().abs();
    let (ai, bi) = (
        i as f64 * delta - 0.5 * delta,
        i as f64 * delta + 0.5 * delta,
    );
    let (aj, bj) = (
        j as f64 * delta - 0.5 * delta,
        j as f64 * delta + 0.5 * delta,
    );
    if i == j {
        return 1.0 - chord(ai, bi) / delta;
    }
    let crossed = chord(ai, aj) + chord(bi, bj);
    let uncrossed = chord(ai, bj) + chord(bi, aj);
    (crossed - uncrossed) / (2.0 * delta)
}

/// The cavity operator: the net flux leaving the inner wall is
/// `q_in = M E` with E_j = σT_j⁴. From the radiosity balance
/// `J = εE + (1−ε)F J`, `q = (I − F) J`, so `M = ε (I − F)(I − (1−ε)F)⁻¹`.
/// F is circulant and symmetric, so M is too; it is computed on F's real
/// eigenvalues λ_k = Σ_j F_0j cos(2πjk/N): `μ_k = ε(1−λ_k)/(1 − (1−ε)λ_k)`,
/// and returned as its first row `m_j = (1/N) Σ_k μ_k cos(2πjk/N)`.
/// (The tests check it against a direct dense radiosity solve.)
pub fn cavity_row(n: usize, eps_i: f64) -> Vec<f64> {
    if eps_i == 0.0 {
        return vec![0.0; n];
    }
    let f = view_factor_row(n);
    let w = 2.0 * PI / n as f64;
    let mu: Vec<f64> = (0..n)
        .map(|k| {
            let lam: f64 = f
                .iter()
                .enumerate()
                .map(|(j, fj)| fj * (w * ((j * k) % n) as f64).cos())
                .sum();
            eps_i * (1.0 - lam) / (1.0 - (1.0 - eps_i) * lam)
        })
        .collect();
    (0..n)
        .map(|j| {
            mu.iter()
                .enumerate()
                .map(|(k, m)| m * (w * ((j * k) % n) as f64).cos())
                .sum::<f64>()
                / n as f64
        })
        .collect()
}

/// Cell average of max(cos φ, 0) over cell i (exact).
fn solar_cell_average(n: usize, i: usize) -> f64 {
    let delta = 2.0 * PI / n as f64;
    let mut c = i as f64 * delta;
    if c > PI {
        c -= 2.0 * PI;
    }
    let (a, b) = (c - 0.5 * delta, c + 0.5 * delta);
    let (lo, hi) = (a.max(-0.5 * PI), b.min(0.5 * PI));
    if hi <= lo {
        0.0
    } else {
        (hi.sin() - lo.sin()) / delta
    }
}

/// Solve Eq. (6) — σT⁴ exact, the cavity exchange by [`cavity_row`] — on an
/// N-cell grid by damped Newton. Second-order in Δ = 2π/N: conduction by the
/// three-point flux difference between cell centres, the solar input as exact
/// cell averages.
pub fn finite_volume(b: &Boom, sigma: f64, n: usize) -> Result<FvSolution, FvError> {
    if !(8..=FV_CELLS_MAX).contains(&n) {
        return Err(FvError::Cells(n));
    }
    let delta = 2.0 * PI / n as f64;
    let cos: Vec<f64> = (0..n).map(|i| (i as f64 * delta).cos()).collect();
    let summarise = |t: Vec<f64>, iterations| {
        let t_mean = t.iter().sum::<f64>() / n as f64;
        let t1 = 2.0 / n as f64 * t.iter().zip(&cos).map(|(a, c)| a * c).sum::<f64>();
        let t_min = t.iter().copied().fold(f64::INFINITY, f64::min);
        let t_max = t.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        FvSolution {
            t,
            t_mean,
            t1,
            t_min,
            t_max,
            iterations,
        }
    };
    let q_sun = b.alpha_s * b.s_normal();
    if q_sun == 0.0 {
        // No absorbed sunlight and no other source: T = 0 solves Eq. (6).
        return Ok(summarise(vec![0.0; n], 0));
    }
    let c = b.h_cond() / (delta * delta);
    let source: Vec<f64> = (0..n).map(|i| q_sun * solar_cell_average(n, i)).collect();
    let m = cavity_row(n, b.eps_i);
    let cavity = b.eps_i > 0.0;

    // Start from the closed form, kept above a quarter of the mean (Newton on
    // the convex T⁴ term is safest from above).
    let cf = closed_form(b, Radiation::corrected(sigma));
    let mut t: Vec<f64> = cos
        .iter()
        .map(|cs| (cf.t_av + cf.t1 * cs).max(0.25 * cf.t_av))
        .collect();

    // Work arrays, allocated once.
    let mut e = vec![0.0; n];
    let mut r = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    let mut step = vec![0.0; n];
    let mut trial = vec![0.0; n];

    let residual = |t: &[f64], e: &mut [f64], r: &mut [f64]| -> f64 {
        for (ei, ti) in e.iter_mut().zip(t) {
            *ei = sigma * ti.powi(4);
        }
        let mut worst: f64 = 0.0;
        for i in 0..n {
            let (im, ip) = ((i + n - 1) % n, (i + 1) % n);
            let mut q = c * (t[ip] - 2.0 * t[i] + t[im]) + source[i] - b.eps_o * e[i];
            if cavity {
                let mut qin = 0.0;
                for (j, ej) in e.iter().enumerate() {
                    qin += m[(j + n - i) % n] * ej;
                }
                q -= qin;
            }
            r[i] = q;
            worst = worst.max(q.abs());
        }
        worst
    };

    let scale = q_sun.max(1e-300);
    let mut norm = residual(&t, &mut e, &mut r);
    for iter in 1..=FV_MAX_ITER {
        // Jacobian dR/dT.
        jac.iter_mut().for_each(|x| *x = 0.0);
        for i in 0..n {
            let (im, ip) = ((i + n - 1) % n, (i + 1) % n);
            let d4 = 4.0 * sigma * t[i].powi(3);
            jac[i * n + i] += -2.0 * c - b.eps_o * d4;
            jac[i * n + ip] += c;
            jac[i * n + im] += c;
            if cavity {
                for j in 0..n {
                    jac[i * n + j] -= m[(j + n - i) % n] * 4.0 * sigma * t[j].powi(3);
                }
            }
        }
        for (s, ri) in step.iter_mut().zip(&r) {
            *s = -ri;
        }
        lu_solve(&mut jac, &mut step, n)?;
        let t_top = t.iter().copied().fold(0.0, f64::max);
        let dmax = step.iter().fold(0.0_f64, |a, s| a.max(s.abs()));
        if dmax <= 1e-11 * t_top {
            // Converged: the full Newton step is below round-off of T.
            for (ti, si) in t.iter_mut().zip(&step) {
                *ti += si;
            }
            return Ok(summarise(t, iter));
        }
        // Keep temperatures positive: at most a 90 % drop per step.
        let mut lambda: f64 = 1.0;
        for (ti, si) in t.iter().zip(&step) {
            if *si < 0.0 && ti + lambda * si < 0.1 * ti {
                lambda = lambda.min(0.9 * ti / -si);
            }
        }
        // Backtracking on the residual's max norm.
        let mut accepted = false;
        for _ in 0..40 {
            for ((tr, ti), si) in trial.iter_mut().zip(&t).zip(&step) {
                *tr = ti + lambda * si;
            }
            let trial_norm = residual(&trial, &mut e, &mut r);
            if trial_norm < (1.0 - 1e-4 * lambda) * norm || trial_norm <= 1e-13 * scale {
                norm = trial_norm;
                accepted = true;
                break;
            }
            lambda *= 0.5;
        }
        if !accepted {
            // The residual cannot fall further: round-off of its largest
            // terms (conduction c·T, emission ε_o σT⁴, the sun) bounds it.
            let floor = 1e-11 * (q_sun + 4.0 * c * t_top + b.eps_o * sigma * t_top.powi(4));
            if norm <= floor {
                return Ok(summarise(t, iter));
            }
            return Err(FvError::NoConvergence(iter, norm));
        }
        std::mem::swap(&mut t, &mut trial);
        if norm <= 1e-13 * scale {
            return Ok(summarise(t, iter));
        }
    }
    Err(FvError::NoConvergence(FV_MAX_ITER, norm))
}

/// Solve `a x = b` in place (b becomes x) by Gaussian elimination with partial
/// pivoting; `a` (row-major n×n) is destroyed.
fn lu_solve(a: &mut [f64], b: &mut [f64], n: usize) -> Result<(), FvError> {
    for k in 0..n {
        let (p, pv) = (k..n)
            .map(|i| (i, a[i * n + k].abs()))
            .fold((k, -1.0), |acc, x| if x.1 > acc.1 { x } else { acc });
        if pv.is_nan() || pv <= 0.0 || !pv.is_finite() {
            return Err(FvError::Singular);
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            b.swap(k, p);
        }
        let akk = a[k * n + k];
        for i in k + 1..n {
            let f = a[i * n + k] / akk;
            if f != 0.0 {
                for j in k..n {
                    a[i * n + j] -= f * a[k * n + j];
                }
                b[i] -= f * b[k];
            }
        }
    }
    for k in (0..n).rev() {
        let mut s = b[k];
        for j in k + 1..n {
            s -= a[k * n + j] * b[j];
        }
        b[k] = s / a[k * n + k];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    /// Gaussian elimination with a row swap below the first row: the
    /// finite-volume matrices are diagonally dominant and never pivot, so
    /// this system is built to. Step 1 needs no swap (4 is the largest in
    /// column 0); after it the rows read [0, 0.1, 5] and [0, 2.75, 2.5], so
    /// step 2 swaps rows 2 and 3. Solution checked by substitution.
    #[test]
    fn lu_solve_pivots_below_the_first_row() {
        let a0 = [4.0, 1.0, 2.0, 2.0, 0.6, 6.0, 1.0, 3.0, 3.0];
        let x = [1.0, -2.0, 3.0];
        let b0: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a0[i * 3 + j] * x[j]).sum())
            .collect();
        let (mut a, mut b) = (a0.to_vec(), b0.clone());
        super::lu_solve(&mut a, &mut b, 3).unwrap();
        for i in 0..3 {
            assert!(
                (b[i] - x[i]).abs() < 1e-12,
                "x{i} = {} (want {})",
                b[i],
                x[i]
            );
        }
        // Singular: an error, not a division by zero.
        let mut a = vec![1.0, 2.0, 2.0, 4.0];
        let mut b = vec![1.0, 2.0];
        assert!(super::lu_solve(&mut a, &mut b, 2).is_err());
    }

    use super::*;
    use crate::physics::constants::{STEFAN_BOLTZMANN as SIGMA, STEFAN_BOLTZMANN_HANDBOOK_1960S};
    use crate::units::{conversion, dims};

    fn inch(x: f64) -> f64 {
        conversion("in", &dims::LENGTH).unwrap().to_si(x)
    }

    /// A STEM-like boom: D = 0.5 in, t = 0.002 in, L = 10 m, α_s = 0.5,
    /// ε_o = 0.3 (the erratum's α_s/ε_o = 5/3), full sun (1361 W/m²) broadside.
    /// Beryllium copper C17200, heat treated: k = 107 W/(m K) (62 Btu/(hr ft °F),
    /// low end of the Little Falls Alloys data sheet), a_T = 17.8e-6 /K
    /// (20–300 °C, same sheet).
    fn becu() -> Boom {
        Boom {
            d: inch(0.5),
            t_wall: inch(0.002),
            length: 10.0,
            k_wall: 107.0,
            cte: 17.8e-6,
            alpha_s: 0.5,
            eps_o: 0.3,
            eps_i: 0.0,
            s: 1361.0,
            sun_angle: 0.5 * PI,
        }
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    #[test]
    fn view_factors_are_exact() {
        for n in [8, 17, 64, 200] {
            let f = view_factor_row(n);
            // Closure: an enclosure's view factors from one cell sum to 1.
            let sum: f64 = f.iter().sum();
            assert!((sum - 1.0).abs() < 1e-13, "n={n}: {sum}");
            for (j, fj) in f.iter().enumerate() {
                let cs = view_factor_crossed_strings(n, 0, j);
                assert!((fj - cs).abs() < 1e-13, "n={n} j={j}: {fj} vs {cs}");
                assert!(*fj >= 0.0);
                // Symmetry of the circulant row (F_0j = F_0,N−j).
                assert!((fj - f[(n - j) % n]).abs() < 1e-13);
            }
            // Any other row by crossed strings equals the circulant shift.
            assert!((view_factor_crossed_strings(n, 3, 5) - f[2]).abs() < 1e-13);
        }
    }

    #[test]
    fn cavity_operator_matches_direct_radiosity_and_the_exchange_factor() {
        let n = 48;
        let eps = 0.6;
        let m = cavity_row(n, eps);
        // Direct: solve (I − (1−ε)F) J = ε E, q = (I − F) J for a test E.
        let f = view_factor_row(n);
        let fm = |i: usize, j: usize| f[(j + n - i) % n];
        let e: Vec<f64> = (0..n)
            .map(|i| 1.0 + 0.3 * (i as f64).sin() + (0.1 * i as f64).cos())
            .collect();
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = f64::from(u8::from(i == j)) - (1.0 - eps) * fm(i, j);
            }
        }
        let mut jv: Vec<f64> = e.iter().map(|x| eps * x).collect();
        lu_solve(&mut a, &mut jv, n).unwrap();
        for i in 0..n {
            let g: f64 = (0..n).map(|j| fm(i, j) * jv[j]).sum();
            let q_direct = jv[i] - g;
            let q_op: f64 = (0..n).map(|j| m[(j + n - i) % n] * e[j]).sum();
            assert!((q_direct - q_op).abs() < 1e-12, "{q_direct} vs {q_op}");
        }
        // Energy conservation: the cavity only redistributes (Σ q = 0).
        let total: f64 = m.iter().sum();
        assert!(total.abs() < 1e-12, "{total}");
        // First harmonic: M cos φ → [4ε/(4−ε)] cos φ, to O(Δ²) on the grid.
        for (eps, n) in [(1.0, 256), (0.3, 256), (0.05, 256), (1.0, 512)] {
            let m = cavity_row(n, eps);
            let w = 2.0 * PI / n as f64;
            let q0: f64 = (0..n).map(|j| m[j] * (w * j as f64).cos()).sum();
            let r = rel(q0, cavity_factor(eps));
            // Discretisation of the kernel over cells of Δ: ≲ Δ²/4.
            assert!(
                r < 0.25 * w * w,
                "eps={eps} n={n}: {q0} vs {}",
                cavity_factor(eps)
            );
        }
        assert!(cavity_row(16, 0.0).iter().all(|x| *x == 0.0));
    }

    /// The closed form against the full nonlinear balance.
    #[test]
    fn closed_form_matches_finite_volume_for_a_conductive_tube() {
        for eps_i in [0.0, 0.3, 1.0] {
            let b = Boom { eps_i, ..becu() };
            let cf = closed_form(&b, Radiation::corrected(SIGMA));
            let fv = finite_volume(&b, SIGMA, 256).unwrap();
            // Tolerance 0.1 %: the FV grid error at N = 256 is
            // ~Δ²/12 ≈ 5e-5 and the neglected nonlinearity ~(T1/T_av)² ≈ 3e-4
            // here (T1 ≈ 6 K, T_av ≈ 336 K).
            let e1 = rel(cf.t1, fv.t1);
            let e0 = rel(cf.t_av, fv.t_mean);
            assert!(
                e1 < 1e-3,
                "eps_i={eps_i}: T1 {} vs FV {} ({e1:e})",
                cf.t1,
                fv.t1
            );
            assert!(
                e0 < 1e-3,
                "eps_i={eps_i}: T_av {} vs FV {} ({e0:e})",
                cf.t_av,
                fv.t_mean
            );
            let w_fv = bending(&b, fv.t1).tip_deflection;
            assert!(rel(cf.bending.tip_deflection, w_fv) < 1e-3);
            // The cavity term matters at this level: dropping it from the
            // closed form would miss by far more than the tolerance.
            if eps_i == 1.0 {
                let no_cav = closed_form(&Boom { eps_i: 0.0, ..b }, Radiation::corrected(SIGMA));
                assert!(rel(no_cav.t1, fv.t1) > 0.02);
            }
        }
    }

    /// Where the linearisation degrades — lowering k from beryllium
    /// copper through stainless steel to poor (polymer-like) conductors, the
    /// closed-form T1 departs from the nonlinear solution monotonically.
    #[test]
    fn linearisation_degrades_for_poor_conductors() {
        let mut last = 0.0;
        let mut table = Vec::new();
        for k in [107.0, 16.2, 2.0, 0.5, 0.2, 0.05] {
            let b = Boom {
                k_wall: k,
                eps_i: 0.3,
                ..becu()
            };
            let cf = closed_form(&b, Radiation::corrected(SIGMA));
            let fv = finite_volume(&b, SIGMA, 256).unwrap();
            let err = (cf.t1 - fv.t1) / fv.t1;
            table.push((k, cf.t1, fv.t1, err, fv.t_min, fv.t_max));
            assert!(err.abs() > last, "k={k}: |err| {err:e} not above {last:e}");
            last = err.abs();
        }
        for row in &table {
            println!(
                "k = {:6} W/(m K): T1 closed {:9.4} K, FV {:9.4} K, err {:+.3e}, T {:.1}..{:.1} K",
                row.0, row.1, row.2, row.3, row.4, row.5
            );
        }
        // Beryllium copper: 2e-5. Stainless steel (16.2 W/(m K), T1/T_av ≈
        // 4 %) is where it starts to show, at about 0.1 %; a
        // 0.2 W/(m K) wall is off by more than 1 % (the closed form
        // overestimates T1, so the deflection, conservatively).
        assert!(table[0].3.abs() < 1e-4, "{:?}", table[0]);
        assert!((5e-4..2e-3).contains(&table[1].3.abs()), "{:?}", table[1]);
        assert!(table[4].3.abs() > 1e-2, "{:?}", table[4]);
    }

    #[test]
    fn finite_volume_converges_at_second_order() {
        let b = Boom {
            eps_i: 0.5,
            k_wall: 2.0,
            ..becu()
        };
        let t = |n| finite_volume(&b, SIGMA, n).unwrap().t1;
        let (a, c, d) = (t(32), t(64), t(128));
        let ratio = (a - c) / (c - d);
        // Second order: successive differences shrink by ~4.
        assert!((ratio - 4.0).abs() < 0.3, "ratio {ratio}");
        assert!(matches!(
            finite_volume(&b, SIGMA, 4),
            Err(FvError::Cells(4))
        ));
    }

    /// The erratum's example, σT_av⁴ = 233.43 Btu/(hr ft²) and
    /// σT_av³ = 0.384 Btu/(hr ft² °R), from S = 440 Btu/(hr ft²) and
    /// α_s/ε_o = 5/3, with the CODATA σ and with the 1960s handbook σ.
    #[test]
    fn erratum_example_values() {
        let flux = conversion("Btu/(hr ft^2)", &dims::HEAT_FLUX).unwrap();
        let htc = conversion("Btu/(hr ft^2 degR)", &dims::HEAT_TRANSFER_COEFFICIENT).unwrap();
        let rankine = conversion("degR", &dims::TEMPERATURE).unwrap();
        let b = Boom {
            s: flux.to_si(440.0),
            ..becu()
        };
        let mut t_av = Vec::new();
        let mut s3s = Vec::new();
        for sigma in [SIGMA, STEFAN_BOLTZMANN_HANDBOOK_1960S] {
            let cf = closed_form(&b, Radiation::corrected(sigma));
            let s4 = flux.from_si(cf.x_tav4);
            let s3 = htc.from_si(cf.x_tav3);
            // As printed: 233.43 and 0.384 (rounded to the digits printed).
            assert!((s4 - 233.43).abs() < 0.005, "{s4}");
            assert!((s3 - 0.384).abs() < 0.0005, "{s3}");
            // Independently: σT⁴ = (5/3)(440)/π whatever σ is, so
            // σT³ = σ^¼ (σT⁴)^¾ tells the two σ apart (by 2.5e-4 relative,
            // below the printed digit): each option must give its own value
            // to 1e-9.
            let x = 5.0 / 3.0 * 440.0 / PI;
            assert!((s4 - x).abs() < 1e-10);
            let sigma_us = flux.from_si(sigma * crate::units::RANKINE.powi(4));
            let expected = sigma_us.powf(0.25) * x.powf(0.75);
            assert!((s3 / expected - 1.0).abs() < 1e-9, "{s3} vs {expected}");
            s3s.push(s3);
            t_av.push(rankine.from_si(cf.t_av));
        }
        assert!((s3s[1] / s3s[0] - 1.0) > 2e-4, "{s3s:?}");
        // T_av: CODATA 607.64 °R, handbook 607.48 °R (the "≈ 607.5 °R").
        assert!((t_av[0] - 607.64).abs() < 0.01, "{}", t_av[0]);
        assert!((t_av[1] - 607.48).abs() < 0.01, "{}", t_av[1]);
    }

    /// Tip deflection of the erratum's example on the bundled beryllium-copper
    /// boom (D = 0.5 in, t = 0.002 in, L = 10 m, k = 107 W/(m K), a_T =
    /// 17.8e-6 /K, α_s = 0.5, ε_o = ε_i = 0.3, S = 440 Btu/(hr ft²), sun
    /// broadside), worked by hand in the paper's units from the erratum's
    /// printed σT_av³ = 0.384 Btu/(hr ft² °R):
    /// T1 = (α_s S/2)/(k t/R² + 4ε_o·0.384 + [4ε_i/(4 − ε_i)]·4·0.384)
    ///    = 110/(23.742 + 0.4608 + 0.4982) = 4.4533 °R,
    /// κ = a_T T1/R = 2.1139e-3 /ft, w = κL²/2 = 1.1377 ft = 0.34676 m.
    /// The printed 0.384 is rounded (±0.0005, 5e-5 of the denominator), so
    /// the bound is 1e-4 relative. The finite-volume path (N = 256) gives the
    /// same tip deflection within 1e-3 (its grid error, as above).
    #[test]
    fn tip_deflection_by_hand_and_finite_volume() {
        let c = |u: &str, d| conversion(u, d).unwrap();
        let b = Boom {
            s: c("Btu/(hr ft^2)", &dims::HEAT_FLUX).to_si(440.0),
            eps_i: 0.3,
            ..becu()
        };
        let ft = c("ft", &dims::LENGTH);
        let k_us = c("Btu/(hr ft degR)", &dims::CONDUCTIVITY).from_si(b.k_wall);
        let r_ft = ft.from_si(0.5 * b.d);
        let t_ft = ft.from_si(b.t_wall);
        let s3 = 0.384;
        let cavity = 4.0 * 0.3 / (4.0 - 0.3) * 4.0 * s3;
        let t1_r = (0.5 * 440.0 / 2.0) / (k_us * t_ft / (r_ft * r_ft) + 4.0 * 0.3 * s3 + cavity);
        let cte_per_r = b.cte * crate::units::RANKINE;
        let kappa_ft = cte_per_r * t1_r / r_ft;
        let l_ft = ft.from_si(b.length);
        let w_hand = ft.to_si(0.5 * kappa_ft * l_ft * l_ft);
        assert!((w_hand - 0.34676).abs() < 1e-4, "hand {w_hand}");
        let cf = closed_form(&b, Radiation::corrected(SIGMA));
        assert!(
            rel(cf.bending.tip_deflection, w_hand) < 1e-4,
            "{} vs {w_hand}",
            cf.bending.tip_deflection
        );
        let fv = finite_volume(&b, SIGMA, 256).unwrap();
        let w_fv = bending(&b, fv.t1).tip_deflection;
        assert!(rel(w_fv, w_hand) < 1e-3, "{w_fv} vs {w_hand}");
        // Dropping the cavity term (2 % of the denominator) is caught.
        let no_cavity = closed_form(&Boom { eps_i: 0.0, ..b }, Radiation::corrected(SIGMA));
        assert!(rel(no_cavity.bending.tip_deflection, w_hand) > 1e-2);
    }

    #[test]
    fn limits() {
        let b = becu();
        // No sun (S = 0, or the sun along the axis): no bending.
        for nosun in [
            Boom { s: 0.0, ..b },
            Boom {
                sun_angle: 0.0,
                ..b
            },
        ] {
            let cf = closed_form(&nosun, Radiation::corrected(SIGMA));
            assert_eq!(cf.t1, 0.0);
            assert_eq!(cf.bending.tip_deflection, 0.0);
            assert_eq!(cf.bending.tip_deflection_arc, 0.0);
            let fv = finite_volume(&nosun, SIGMA, 16).unwrap();
            assert_eq!(fv.t1, 0.0);
        }
        // ε_i → 0 removes the cavity term continuously.
        let base = closed_form(&b, Radiation::corrected(SIGMA));
        let tiny = closed_form(&Boom { eps_i: 1e-9, ..b }, Radiation::corrected(SIGMA));
        assert_eq!(base.h_cav, 0.0);
        assert!(rel(tiny.t1, base.t1) < 1e-9);
        let fv0 = finite_volume(&b, SIGMA, 64).unwrap();
        let fv_tiny = finite_volume(&Boom { eps_i: 1e-9, ..b }, SIGMA, 64).unwrap();
        assert!(rel(fv_tiny.t1, fv0.t1) < 1e-8);
        // k → ∞: ΔT → 0 like 1/k.
        let stiff = closed_form(&Boom { k_wall: 1e9, ..b }, Radiation::corrected(SIGMA));
        assert!(2.0 * stiff.t1 < 1e-6, "{}", stiff.t1);
        let fv_stiff = finite_volume(&Boom { k_wall: 1e6, ..b }, SIGMA, 64).unwrap();
        assert!(fv_stiff.t_max - fv_stiff.t_min < 1e-3);
        // The mean does not depend on k (ε_o σ T_av⁴ = α_s S_n/π).
        assert_eq!(stiff.t_av, base.t_av);
    }

    #[test]
    fn bending_geometry() {
        let b = becu();
        let bd = bending(&b, 5.0);
        let kappa = b.cte * 5.0 / b.radius();
        assert!(rel(bd.curvature, kappa) < 1e-15);
        assert!(rel(bd.tip_slope, kappa * b.length) < 1e-15);
        // Small κL: the arc and the small-rotation forms agree to O((κL)²).
        let kl = bd.tip_slope;
        assert!(rel(bd.tip_deflection_arc, bd.tip_deflection) < kl * kl / 12.0 * 1.01);
        // Half a circle: κL = π → the tip is 2/κ off the axis.
        let half = Boom {
            length: PI / kappa,
            ..b
        };
        assert!(rel(bending(&half, 5.0).tip_deflection_arc, 2.0 / kappa) < 1e-14);
    }
}
