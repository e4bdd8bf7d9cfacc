//! Variance-based sensitivity: Sobol' first-order and total indices from
//! Saltelli's design, with percentile-bootstrap confidence intervals.
//!
//! Design (Saltelli, "Making best use of model evaluations to compute
//! sensitivity indices", Comput. Phys. Commun. 145:280–297, 2002): two
//! independent samples A and B of the d inputs (N rows each), and for each
//! input i the matrix A_B^(i), A with its column i taken from B; N·(d + 2)
//! model runs in all.
//!
//! Estimators: Jansen's (Jansen, "Analysis of variance designs for model
//! output", Comput. Phys. Commun. 117:35–43, 1999; Saltelli, Annoni, Azzini,
//! Campolongo, Ratto & Tarantola, "Variance based sensitivity analysis of
//! model output. Design and estimator for the total sensitivity index",
//! Comput. Phys. Commun. 181:259–270, 2010, Table 2 (f) and the first-order
//! form of §2), with f_A, f_B, f_i the outputs on A, B and A_B^(i):
//!
//! * first order: S_i = 1 − mean((f_B − f_i)²) / (2V) — f_B and f_i share
//!   only x_i, so E(f_B − f_i)² = 2(V − V_i);
//! * total: S_Ti = mean((f_A − f_i)²) / (2V) — f_A and f_i share all but x_i;
//! * V, the output variance, over the 2N values of f_A and f_B (divisor 2N),
//!   as SALib does.
//!
//! Both are differences of outputs, so unlike the product form S_i =
//! mean(f_B (f_i − f_A))/V (Saltelli 2010's (b), SALib's `first_order`) they
//! do not grow noisier with the output's mean: on the Ishigami function (mean
//! 3.5) the SD of S₁ and S₂ at N = 8192 is 0.011 and 0.008 against 0.015 and
//! 0.014 for the product form (100 designs, numpy); for an index near 0
//! (S₃) the product form is the less noisy, 0.012 against 0.016.
//!
//! Intervals: percentile bootstrap over the N rows (each resample draws N
//! row indices with replacement and recomputes V and every index from them;
//! Efron & Tibshirani, An Introduction to the Bootstrap, 1993, §13.3).
//! [`RESAMPLES`] = 1000, the count Efron & Tibshirani (§19.3) recommend for
//! percentile intervals, whose 2.5 % tails rest on 25 resamples each.

use rand_chacha::ChaCha8Rng;

/// Bootstrap resamples per interval.
pub const RESAMPLES: usize = 1000;

/// One input's indices, each with its 95 % interval `(lo, hi)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Indices {
    pub s1: f64,
    pub s1_ci: (f64, f64),
    pub st: f64,
    pub st_ci: (f64, f64),
}

/// Why indices could not be estimated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Undefined {
    /// Fewer than [`MIN_ROWS`] rows with every output present.
    TooFewSamples,
    /// The output does not vary: V = 0.
    ConstantOutput,
}

/// Rows needed: with fewer, V and the bootstrap say nothing.
pub const MIN_ROWS: usize = 8;

/// Sums over a set of rows (by index, with repetition) that give V and the
/// indices of every input.
struct Sums<'a> {
    fa: &'a [f64],
    fb: &'a [f64],
    fi: &'a [&'a [f64]],
}

impl Sums<'_> {
    /// (S1, ST) per input over the rows `rows`; `None` when V = 0.
    fn indices(&self, rows: impl Iterator<Item = usize> + Clone, out: &mut [(f64, f64)]) -> bool {
        let (mut n, mut sum, mut sum_sq) = (0.0, 0.0, 0.0);
        // V by two passes (the mean first), free of cancellation.
        for j in rows.clone() {
            sum += self.fa[j] + self.fb[j];
            n += 2.0;
        }
        let mean = sum / n;
        for j in rows.clone() {
            let (a, b) = (self.fa[j] - mean, self.fb[j] - mean);
            sum_sq += a * a + b * b;
        }
        let v = sum_sq / n;
        if v <= 0.0 || !v.is_finite() {
            return false;
        }
        let rows_n = n / 2.0;
        for (i, slot) in out.iter_mut().enumerate() {
            let fi = self.fi[i];
            let (mut first, mut total) = (0.0, 0.0);
            for j in rows.clone() {
                let (db, da) = (self.fb[j] - fi[j], self.fa[j] - fi[j]);
                first += db * db;
                total += da * da;
            }
            *slot = (1.0 - first / rows_n / (2.0 * v), total / rows_n / (2.0 * v));
        }
        true
    }
}

/// The indices of each input from the outputs on A (`fa`), B (`fb`) and
/// each A_B^(i) (`fi[i]`), all of one length N (rows where any output is
/// missing already dropped), with bootstrap intervals drawn from `rng`.
pub fn indices(
    fa: &[f64],
    fb: &[f64],
    fi: &[&[f64]],
    rng: &mut ChaCha8Rng,
) -> Result<Vec<Indices>, Undefined> {
    indices_with(fa, fb, fi, rng, RESAMPLES)
}

/// [`indices`] with `resamples` bootstrap resamples.
pub fn indices_with(
    fa: &[f64],
    fb: &[f64],
    fi: &[&[f64]],
    rng: &mut ChaCha8Rng,
    resamples: usize,
) -> Result<Vec<Indices>, Undefined> {
    let n = fa.len();
    assert!(
        fb.len() == n && fi.iter().all(|f| f.len() == n),
        "ragged Saltelli blocks"
    );
    if n < MIN_ROWS {
        return Err(Undefined::TooFewSamples);
    }
    let d = fi.len();
    let sums = Sums { fa, fb, fi };
    let mut point = vec![(0.0, 0.0); d];
    if !sums.indices(0..n, &mut point) {
        return Err(Undefined::ConstantOutput);
    }
    // Bootstrap: one row set per resample, shared by every input (so the
    // intervals of different inputs are of the same resampled data).
    let mut boot_s1: Vec<Vec<f64>> = vec![Vec::with_capacity(resamples); d];
    let mut boot_st: Vec<Vec<f64>> = vec![Vec::with_capacity(resamples); d];
    let mut rows = vec![0usize; n];
    let mut est = vec![(0.0, 0.0); d];
    for _ in 0..resamples {
        for r in rows.iter_mut() {
            *r = crate::matrix::distribution::below(rng, n as u64) as usize;
        }
        // A resample whose outputs are all equal has no variance: it counts
        // as no information (index 0), which only widens the interval.
        if !sums.indices(rows.iter().copied(), &mut est) {
            est.iter_mut().for_each(|e| *e = (0.0, 0.0));
        }
        for i in 0..d {
            boot_s1[i].push(est[i].0);
            boot_st[i].push(est[i].1);
        }
    }
    let interval = |mut xs: Vec<f64>| {
        xs.sort_by(f64::total_cmp);
        (super::percentile(&xs, 0.025), super::percentile(&xs, 0.975))
    };
    Ok(point
        .iter()
        .zip(boot_s1.into_iter().zip(boot_st))
        .map(|(&(s1, st), (b1, bt))| Indices {
            s1,
            s1_ci: interval(b1),
            st,
            st_ci: interval(bt),
        })
        .collect())
}

/// The generator of one output's bootstrap: ChaCha8 keyed by SHA-256 of
/// `casebook-bootstrap\0`, the seed (u64 LE), the row's id, `\0` and the
/// output's name; so the intervals depend on the data and these alone.
pub fn bootstrap_rng(seed: u64, row: &str, output: &str) -> ChaCha8Rng {
    crate::matrix::distribution::generator(b"casebook-bootstrap\0", seed, row, output, 0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::distribution::{Block, Sampling, uniforms_of};
    use std::f64::consts::PI;

    /// Ishigami & Homma (1990): f = sin x₁ + a sin² x₂ + b x₃⁴ sin x₁, x ~ U(−π, π).
    fn ishigami(x: [f64; 3]) -> f64 {
        let (a, b) = (7.0, 0.1);
        x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
    }

    /// Analytic indices for a = 7, b = 0.1 (Sobol' 1993; e.g. Saltelli et
    /// al., Global Sensitivity Analysis: The Primer, 2008, §4.7):
    /// V = a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2, V₁ = (1 + bπ⁴/5)²/2, V₂ = a²/8,
    /// V₁₃ = b²π⁸ (1/18 − 1/50).
    fn analytic() -> ([f64; 3], [f64; 3]) {
        let (a, b) = (7.0f64, 0.1f64);
        let p4 = PI.powi(4);
        let v = a * a / 8.0 + b * p4 / 5.0 + b * b * p4 * p4 / 18.0 + 0.5;
        let v1 = (1.0 + b * p4 / 5.0).powi(2) / 2.0;
        let v2 = a * a / 8.0;
        let v13 = b * b * p4 * p4 * (1.0 / 18.0 - 1.0 / 50.0);
        ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
    }

    fn design(n: usize, seed: u64, sampling: Sampling) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
        let names = ["x1", "x2", "x3"];
        let col = |block, k: usize| -> Vec<f64> {
            uniforms_of(block, seed, "ishigami", names[k], n, sampling)
                .into_iter()
                .map(|u| -PI + 2.0 * PI * u)
                .collect()
        };
        let a: Vec<Vec<f64>> = (0..3).map(|k| col(Block::A, k)).collect();
        let b: Vec<Vec<f64>> = (0..3).map(|k| col(Block::B, k)).collect();
        let at = |m: &[Vec<f64>], j: usize| [m[0][j], m[1][j], m[2][j]];
        let fa = (0..n).map(|j| ishigami(at(&a, j))).collect();
        let fb = (0..n).map(|j| ishigami(at(&b, j))).collect();
        let fi = (0..3)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let mut x = at(&a, j);
                        x[i] = b[i][j];
                        ishigami(x)
                    })
                    .collect()
            })
            .collect();
        (fa, fb, fi)
    }

    #[test]
    fn analytic_ishigami_indices_are_the_published_ones() {
        // Published: S = 0.3139, 0.4424, 0; ST = 0.5576, 0.4424, 0.2437.
        let (s, st) = analytic();
        for (got, want) in s.iter().zip([0.3139, 0.4424, 0.0]) {
            assert!((got - want).abs() < 5e-5, "{got} vs {want}");
        }
        for (got, want) in st.iter().zip([0.5576, 0.4424, 0.2437]) {
            assert!((got - want).abs() < 5e-5, "{got} vs {want}");
        }
    }

    #[test]
    fn ishigami_estimates_come_within_003_and_intervals_hold_them() {
        let (s, st) = analytic();
        for sampling in [Sampling::Random, Sampling::Lhs] {
            let (fa, fb, fi) = design(16384, 20260101, sampling);
            let fi: Vec<&[f64]> = fi.iter().map(Vec::as_slice).collect();
            let mut rng = bootstrap_rng(1, "ishigami", "f");
            let got = indices(&fa, &fb, &fi, &mut rng).unwrap();
            for i in 0..3 {
                let g = got[i];
                println!("{sampling:?} x{}: {g:?}", i + 1);
                assert!((g.s1 - s[i]).abs() < 0.03, "S1 x{}: {}", i + 1, g.s1);
                assert!((g.st - st[i]).abs() < 0.03, "ST x{}: {}", i + 1, g.st);
                assert!(
                    g.s1_ci.0 <= s[i] && s[i] <= g.s1_ci.1,
                    "S1 x{} CI {:?}",
                    i + 1,
                    g.s1_ci
                );
                assert!(
                    g.st_ci.0 <= st[i] && st[i] <= g.st_ci.1,
                    "ST x{} CI {:?}",
                    i + 1,
                    g.st_ci
                );
            }
        }
    }

    #[test]
    fn bootstrap_intervals_cover_at_about_their_level() {
        // Over 40 independent designs of N = 512, each 95 % interval should
        // hold the analytic value in about 38 of 40 (binomial: fewer than 33
        // has probability < 0.1 %). A broken interval (too narrow, or
        // centred wrong) falls far below.
        let (s, st) = analytic();
        let mut held = [0usize; 6];
        let trials = 40;
        for seed in 0..trials {
            let (fa, fb, fi) = design(512, 1000 + seed as u64, Sampling::Random);
            let fi: Vec<&[f64]> = fi.iter().map(Vec::as_slice).collect();
            let mut rng = bootstrap_rng(seed as u64, "cover", "f");
            let got = indices_with(&fa, &fb, &fi, &mut rng, 400).unwrap();
            for i in 0..3 {
                held[i] += usize::from(got[i].s1_ci.0 <= s[i] && s[i] <= got[i].s1_ci.1);
                held[3 + i] += usize::from(got[i].st_ci.0 <= st[i] && st[i] <= got[i].st_ci.1);
            }
        }
        println!("held {held:?} of {trials}");
        assert!(
            held.iter().all(|&h| h >= 33),
            "coverage {held:?} of {trials}"
        );
    }

    #[test]
    fn the_estimators_match_numpy_and_salib_on_a_fixed_design() {
        // numpy 2.4.6 and SALib 1.6.0 on these arrays (one input), printed
        // with repr():
        //   A = [1, 2, 3, 4, 5, 6, 7, 8.5], B = [2, 1, 4, 3, 6, 5, 8, 7],
        //   AB = [1.5, 2, 2.5, 4.5, 5, 6.5, 7, 8], V = np.var(np.r_[A, B])
        //   Jansen S1: 1 - np.mean((B - AB)**2) / (2*V) → JANSEN_FIRST
        //   SALib.analyze.sobol.total_order(A, AB, B) → SALIB_TOTAL
        let fa = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.5];
        let fb = [2.0, 1.0, 4.0, 3.0, 6.0, 5.0, 8.0, 7.0];
        let fab = [1.5, 2.0, 2.5, 4.5, 5.0, 6.5, 7.0, 8.0];
        let mut rng = bootstrap_rng(0, "r", "f");
        let got = indices_with(&fa, &fb, &[&fab], &mut rng, 10).unwrap();
        assert!((got[0].s1 - JANSEN_FIRST).abs() < 1e-12, "{}", got[0].s1);
        assert!((got[0].st - SALIB_TOTAL).abs() < 1e-12, "{}", got[0].st);
    }

    const JANSEN_FIRST: f64 = 0.8746215494211933;
    const SALIB_TOTAL: f64 = 0.014247551202137132;

    #[test]
    fn undefined_cases_say_why() {
        let mut rng = bootstrap_rng(0, "r", "f");
        let c = [1.0; 10];
        assert_eq!(
            indices(&c, &c, &[&c], &mut rng),
            Err(Undefined::ConstantOutput)
        );
        let few = [1.0, 2.0, 3.0];
        assert_eq!(
            indices(&few, &few, &[&few], &mut rng),
            Err(Undefined::TooFewSamples)
        );
    }

    #[test]
    fn an_input_without_effect_has_zero_indices_and_a_dominant_one_has_one() {
        // f = x₁ exactly: S₁ = 1 (f_B = f_1 row by row), ST₁ ≈ 1.
        let n = 2000;
        let a1 = uniforms_of(Block::A, 3, "r", "x1", n, Sampling::Random);
        let b1 = uniforms_of(Block::B, 3, "r", "x1", n, Sampling::Random);
        let fa = a1.clone();
        let fb = b1.clone();
        let f1 = b1.clone(); // A with x₁ from B
        let f2 = a1.clone(); // A with x₂ from B: unchanged
        let mut rng = bootstrap_rng(0, "r", "f");
        let got = indices_with(&fa, &fb, &[&f1, &f2], &mut rng, 200).unwrap();
        assert!(
            (got[0].s1 - 1.0).abs() < 1e-12 && (got[0].st - 1.0).abs() < 0.1,
            "{:?}",
            got[0]
        );
        // x₂ changes nothing: its total index is exactly 0; its first-order
        // estimate is 0 up to sampling noise (1 − mean((f_B − f_A)²)/2V).
        assert_eq!(got[1].st, 0.0);
        assert!(got[1].s1.abs() < 0.1, "{:?}", got[1]);
        assert!(
            got[1].s1_ci.0 <= 0.0 && 0.0 <= got[1].s1_ci.1,
            "{:?}",
            got[1]
        );
    }
}
