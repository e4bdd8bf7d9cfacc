//! Sample statistics: moments, percentiles, distribution-free confidence
//! intervals of percentiles, rank correlations. Pure functions over slices;
//! Sobol' indices ([`sobol`]) and the Kolmogorov–Smirnov test ([`ks`]) in
//! their own modules.

pub mod ks;
pub mod sobol;

/// Mean and sample standard deviation (divisor n − 1, numpy's `ddof=1`), by
/// two passes (no cancellation for large means). SD is NaN for n < 2.
pub fn mean_sd(xs: &[f64]) -> (f64, f64) {
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let ss: f64 = xs.iter().map(|x| (x - mean) * (x - mean)).sum();
    (mean, (ss / (n - 1.0)).sqrt())
}

/// The `p`-quantile (0 ≤ p ≤ 1) of ascending `sorted` data by linear
/// interpolation between order statistics: Hyndman & Fan (1996) definition 7,
/// numpy's default `method="linear"`, R's `type = 7`, Excel's
/// `PERCENTILE.INC`. With h = (n − 1) p: x₍⌊h⌋₎ + (h − ⌊h⌋)(x₍⌊h⌋+1₎ − x₍⌊h⌋₎)
/// (0-based order statistics). NaN for empty data.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    if lo + 1 >= n {
        return sorted[n - 1];
    }
    let f = h - lo as f64;
    sorted[lo] + f * (sorted[lo + 1] - sorted[lo])
}

/// Confidence level of the percentile intervals.
pub const CONFIDENCE: f64 = 0.95;

/// A distribution-free, equal-tailed confidence interval for the `p`-quantile
/// from `n` independent samples, as 1-based ranks of order statistics
/// `(l, u)`: the number B of samples below the true quantile is Binomial(n, p),
/// and P(x₍l₎ ≤ ξ_p < x₍u₎) = P(l ≤ B ≤ u − 1). `l` is the largest rank with
/// P(B < l) ≤ (1 − c)/2 and `u` the smallest with P(B ≥ u) ≤ (1 − c)/2, so the
/// coverage is at least `c` (Conover, Practical Nonparametric Statistics, 3rd
/// ed., §3.2; David & Nagaraja, Order Statistics, §7.1). A bound is `None`
/// when `n` is too small for it (e.g. the upper bound of p99.865 needs
/// n ≥ 2731 at 95 %: 0.99865ⁿ ≤ 0.025).
pub fn quantile_ci_ranks(n: usize, p: f64, c: f64) -> (Option<usize>, Option<usize>) {
    if n == 0 || !(0.0..1.0).contains(&p) || p == 0.0 {
        return (None, None);
    }
    let tail = (1.0 - c) / 2.0;
    let (lo_k, cdf) = binomial_cdf_window(n, p);
    // F(k) = P(B ≤ k).
    let f = |k: i64| -> f64 {
        if k < lo_k as i64 {
            0.0
        } else if k as usize >= lo_k + cdf.len() {
            1.0
        } else {
            cdf[k as usize - lo_k]
        }
    };
    // Largest l in 1..=n with F(l − 1) ≤ tail.
    let mut l = None;
    for k in (1..=n).rev() {
        if f(k as i64 - 1) <= tail {
            l = Some(k);
            break;
        }
        if (k as i64) < lo_k as i64 {
            break;
        }
    }
    // Smallest u in 1..=n with 1 − F(u − 1) ≤ tail.
    let start = lo_k.max(1);
    let u = (start..=n).find(|&k| 1.0 - f(k as i64 - 1) <= tail);
    (l, u)
}

/// The binomial CDF P(B ≤ k), B ~ Binomial(n, p), on the window of k where it
/// is neither 0 nor 1 to double precision (mean ± 40 SD): `(first k, values)`.
fn binomial_cdf_window(n: usize, p: f64) -> (usize, Vec<f64>) {
    let nf = n as f64;
    let sd = (nf * p * (1.0 - p)).sqrt();
    let lo = (nf * p - 40.0 * sd - 40.0).floor().max(0.0) as usize;
    let hi = ((nf * p + 40.0 * sd + 40.0).ceil() as usize).min(n);
    let ln_n = libm::lgamma(nf + 1.0);
    let (lp, lq) = (p.ln(), (-p).ln_1p());
    let mut acc = 0.0;
    let cdf = (lo..=hi)
        .map(|k| {
            let kf = k as f64;
            let ln_pmf = ln_n - libm::lgamma(kf + 1.0) - libm::lgamma(nf - kf + 1.0)
                + kf * lp
                + (nf - kf) * lq;
            acc += ln_pmf.exp();
            acc.min(1.0)
        })
        .collect();
    (lo, cdf)
}

/// The confidence interval of the `p`-quantile of ascending `sorted` data at
/// [`CONFIDENCE`], as values (see [`quantile_ci_ranks`]).
pub fn quantile_ci(sorted: &[f64], p: f64) -> (Option<f64>, Option<f64>) {
    let (l, u) = quantile_ci_ranks(sorted.len(), p, CONFIDENCE);
    (l.map(|r| sorted[r - 1]), u.map(|r| sorted[r - 1]))
}

/// Ranks 1..=n of `xs`, ties given their average rank.
pub fn ranks(xs: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..xs.len()).collect();
    order.sort_by(|&a, &b| xs[a].total_cmp(&xs[b]));
    let mut r = vec![0.0; xs.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && xs[order[j + 1]] == xs[order[i]] {
            j += 1;
        }
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            r[k] = avg;
        }
        i = j + 1;
    }
    r
}

/// Pearson's correlation coefficient; `None` when either side is constant
/// or there are fewer than 3 points.
pub fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len();
    if n < 3 || y.len() != n {
        return None;
    }
    let (mx, my) = (
        x.iter().sum::<f64>() / n as f64,
        y.iter().sum::<f64>() / n as f64,
    );
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        let (dx, dy) = (a - mx, b - my);
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    (sxx > 0.0 && syy > 0.0).then(|| (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}

/// Spearman's rank correlation: Pearson's on the (tie-averaged) ranks.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    pearson(&ranks(x), &ranks(y))
}

/// Why a partial rank correlation coefficient is undefined.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Undefined {
    /// n ≤ inputs + 1: no degrees of freedom left for the partial correlation.
    TooFewSamples,
    /// The output takes one value: no correlation at all.
    ConstantOutput,
    /// The input takes one value.
    ConstantInput,
    /// The input's ranks are a linear combination of these other inputs'
    /// ranks (e.g. two inputs that rise together): with them held fixed the
    /// input does not vary.
    Collinear(Vec<usize>),
    /// The output's ranks are a linear combination of these inputs' ranks
    /// (usually one input: the output is a monotone function of it): with
    /// them held fixed the output does not vary, so its partial correlation
    /// with any other input is 0/0.
    DeterminedBy(Vec<usize>),
}

/// A PRCC: its value, or why it has none.
pub type Prcc = Result<f64, Undefined>;

/// Eigenvalues of a correlation matrix below this (times its order) count as
/// zero: the matrix is singular "within floating tolerance". The symmetric
/// eigensolver's absolute error is a few ε‖R‖ ≤ a few ε·m; the smallest
/// nonzero departure from an exact rank dependence (one adjacent swap in n
/// ranks) gives 1 − ρ = 12/(n³ − n), 1.5·10⁻¹² at n = 20 000, well above it.
const SINGULAR: f64 = 64.0 * f64::EPSILON;

/// Partial rank correlation coefficients of each input with the output: the
/// correlation of input i and the output, both rank-transformed, with the
/// linear effect of the other inputs' ranks removed (Marino, Hogue, Ray &
/// Kirschner, "A methodology for performing global uncertainty and
/// sensitivity analysis in systems biology", J. Theor. Biol. 254:178–196,
/// 2008, §2.3). Computed from the inverse C of the rank correlation matrix
/// of (inputs…, output): PRCC_i = −C_io / √(C_ii C_oo) (the partial-correlation
/// identity, e.g. Whittaker, Graphical Models, 1990, §5.7).
///
/// Where that matrix is singular, the PRCC is defined where the limit is,
/// and undefined (with the reason, [`Undefined`]) only where it truly is:
///
/// * a constant output, or n ≤ inputs + 1: every PRCC undefined;
/// * a constant input: undefined for it; the others are computed without it;
/// * inputs whose ranks are collinear (the input correlation matrix has a
///   zero eigenvalue; the inputs with a weight in its eigenvector): undefined
///   for those inputs. The others are computed conditioning on a maximal
///   independent subset of all inputs, which spans the same ranks, so the
///   partial correlation given "all other inputs" is the same one;
/// * an output whose ranks are a linear combination of the (independent)
///   inputs' ranks — in practice a monotone function of one input, whose
///   ranks equal that input's ranks or their mirror: the residual of the
///   output given the other inputs is then b_i times the residual of input
///   i, so PRCC_i = sign(b_i) = ±1 for each input i with a weight b_i ≠ 0 in
///   the combination (for one input, the sign of the Spearman correlation),
///   while for an input with no weight the output's residual is zero and the
///   PRCC is 0/0: undefined (the partial correlation given a perfect
///   predictor).
///
/// "Singular" means an eigenvalue below [`SINGULAR`] times the order, or, for
/// one input, ranks identical (or mirrored) exactly.
pub fn prcc(inputs: &[&[f64]], output: &[f64]) -> Vec<Prcc> {
    let ranked: Vec<Vec<f64>> = inputs.iter().map(|x| ranks(x)).collect();
    let ranked: Vec<&[f64]> = ranked.iter().map(Vec::as_slice).collect();
    prcc_of_ranks(&ranked, &ranks(output))
}

/// The eigenvectors of the zero eigenvalues of symmetric `r` (see [`SINGULAR`]).
fn null_vectors(r: &nalgebra::DMatrix<f64>) -> Vec<nalgebra::DVector<f64>> {
    let m = r.nrows();
    if m == 0 {
        return Vec::new();
    }
    let e = r.clone().symmetric_eigen();
    (0..m)
        .filter(|&j| e.eigenvalues[j] < SINGULAR * m as f64)
        .map(|j| e.eigenvectors.column(j).into_owned())
        .collect()
}

/// A weight that counts as part of a dependence, relative to the vector's
/// largest (unit eigenvectors; noise is ~1e-8 at the singular threshold).
const WEIGHT: f64 = 1e-6;

/// [`prcc`] of data already rank-transformed (so ranks shared by several
/// outputs are computed once).
pub fn prcc_of_ranks(inputs: &[&[f64]], output: &[f64]) -> Vec<Prcc> {
    let k = inputs.len();
    let n = output.len();
    if k == 0 || n <= k + 1 || inputs.iter().any(|x| x.len() != n) {
        return vec![Err(Undefined::TooFewSamples); k];
    }
    let mut out: Vec<Option<Prcc>> = vec![None; k];
    // Constant output: nothing correlates with it.
    if pearson(output, output).is_none() {
        return vec![Err(Undefined::ConstantOutput); k];
    }
    // Constant inputs drop out.
    let live: Vec<usize> = (0..k)
        .filter(|&i| {
            let constant = pearson(inputs[i], inputs[i]).is_none();
            if constant {
                out[i] = Some(Err(Undefined::ConstantInput));
            }
            !constant
        })
        .collect();
    // The rank correlation matrix of (live inputs…, output), once; index k
    // is the output. Constant inputs have no correlation (their rows are unused).
    let column = |j: usize| if j < k { inputs[j] } else { output };
    let mut full = nalgebra::DMatrix::<f64>::identity(k + 1, k + 1);
    for i in live.iter().copied().chain([k]) {
        for j in live.iter().copied().filter(|&j| j < i) {
            let c = pearson(column(i), column(j)).unwrap_or(0.0);
            full[(i, j)] = c;
            full[(j, i)] = c;
        }
    }
    // The submatrix of inputs `idx` (and the output, last, `with_output`).
    let matrix = |idx: &[usize], with_output: bool| {
        let rows: Vec<usize> = idx
            .iter()
            .copied()
            .chain(with_output.then_some(k))
            .collect();
        nalgebra::DMatrix::<f64>::from_fn(rows.len(), rows.len(), |a, b| full[(rows[a], rows[b])])
    };
    // Collinear inputs: those with a weight in a null vector of their
    // correlation matrix; each is undefined, naming the others of its vector.
    for v in null_vectors(&matrix(&live, false)) {
        let big = v.amax();
        let involved: Vec<usize> = (0..live.len())
            .filter(|&j| v[j].abs() > WEIGHT * big)
            .map(|j| live[j])
            .collect();
        for &i in &involved {
            let others: Vec<usize> = involved.iter().copied().filter(|&o| o != i).collect();
            out[i] = Some(Err(Undefined::Collinear(others)));
        }
    }
    // A maximal independent subset of the live inputs (greedy, in order): it
    // spans the ranks of all of them.
    let mut basis: Vec<usize> = Vec::new();
    for &i in &live {
        basis.push(i);
        if !null_vectors(&matrix(&basis, false)).is_empty() {
            basis.pop();
        }
    }
    // The output determined by the basis: exactly (one input's ranks, or
    // their mirror) or within tolerance (a null vector with the output).
    let mirror = |x: &[f64]| x.iter().zip(output).all(|(a, b)| a + b == (n + 1) as f64);
    let same = |x: &[f64]| x == output;
    let weights: Option<Vec<(usize, f64)>> = basis
        .iter()
        .find_map(|&i| {
            if same(inputs[i]) {
                Some(vec![(i, 1.0)])
            } else if mirror(inputs[i]) {
                Some(vec![(i, -1.0)])
            } else {
                None
            }
        })
        .or_else(|| {
            let v = null_vectors(&matrix(&basis, true)).into_iter().next()?;
            // v·(x…, y) = 0 in standardised ranks: y = −Σ v_j x_j / v_y.
            let vy = v[basis.len()];
            let big = v.amax();
            (vy.abs() > WEIGHT * big).then(|| {
                (0..basis.len())
                    .filter(|&j| v[j].abs() > WEIGHT * big)
                    .map(|j| (basis[j], -v[j] / vy))
                    .collect()
            })
        });
    if let Some(w) = weights {
        let by: Vec<usize> = w.iter().map(|&(i, _)| i).collect();
        for (i, slot) in out.iter_mut().enumerate().filter(|(_, s)| s.is_none()) {
            *slot = Some(match w.iter().find(|&&(j, _)| j == i) {
                Some(&(_, b)) => Ok(b.signum()),
                None => Err(Undefined::DeterminedBy(by.clone())),
            });
        }
    } else if let Some(c) = matrix(&basis, true).try_inverse() {
        let o = basis.len();
        for (j, &i) in basis.iter().enumerate() {
            if out[i].is_some() {
                continue;
            }
            let d = c[(j, j)] * c[(o, o)];
            out[i] = Some(if d > 0.0 && d.is_finite() {
                Ok((-c[(j, o)] / d.sqrt()).clamp(-1.0, 1.0))
            } else {
                Err(Undefined::DeterminedBy(basis.clone()))
            });
        }
    }
    // Every live input not yet decided is outside the basis, so collinear
    // (already set); this only guards the invariant.
    out.into_iter()
        .map(|p| p.unwrap_or(Err(Undefined::Collinear(Vec::new()))))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The value of a defined PRCC.
    fn v(p: &Prcc) -> f64 {
        *p.as_ref().expect("a defined PRCC")
    }

    #[test]
    fn percentiles_match_numpy_linear() {
        // Reference: numpy 2.4.6 `np.percentile(x, q)` (default
        // method="linear"), values as numpy printed them.
        let x = [15.0, 20.0, 35.0, 40.0, 50.0];
        let mut s = x;
        s.sort_by(f64::total_cmp);
        // numpy: percentile(x, [0, 5, 30, 40, 50, 95, 100]) = [15, 16, 23, 29, 35, 48, 50]
        for (p, want) in [
            (0.0, 15.0),
            (0.05, 16.0),
            (0.30, 23.0),
            (0.40, 29.0),
            (0.50, 35.0),
            (0.95, 48.0),
            (1.0, 50.0),
        ] {
            assert!(
                (percentile(&s, p) - want).abs() < 1e-12,
                "p={p}: {}",
                percentile(&s, p)
            );
        }
        let mut y = [0.3, -1.2, 7.5, 2.25, 3.0, 3.0, 11.0, -4.0, 0.0, 5.125];
        y.sort_by(f64::total_cmp);
        // numpy: percentile(y, [1, 5, 50, 95, 99, 99.865])
        for (p, want) in [
            (0.01, -3.748),
            (0.05, -2.74),
            (0.50, 2.625),
            (0.95, 9.424999999999997),
            (0.99, 10.685),
            (0.99865, 10.957474999999999),
        ] {
            let got = percentile(&y, p);
            assert!(
                (got - want).abs() < 1e-12 * want.abs().max(1.0),
                "p={p}: {got} vs {want}"
            );
        }
        // Negative case: the "lower" (nearest-below) estimator gives 20 at p=0.30, not 23.
        assert!((percentile(&s, 0.30) - 20.0).abs() > 1.0);
        assert!(percentile(&[], 0.5).is_nan());
        assert_eq!(percentile(&[3.0], 0.99865), 3.0);
    }

    #[test]
    fn sd_uses_n_minus_1() {
        let (m, s) = mean_sd(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(m, 5.0);
        // Σ(x−m)² = 32, /7.
        assert!((s - (32.0f64 / 7.0).sqrt()).abs() < 1e-15);
    }

    #[test]
    fn order_statistic_intervals() {
        // Median of n = 10 at 95 %: ranks (2, 9), coverage 1 − 2·(11/1024)
        // = 0.97852 (Conover, Table A3; the binomial sums are by hand:
        // P(B ≤ 1) = 11/1024 ≤ 0.025, P(B ≤ 2) = 56/1024 > 0.025).
        assert_eq!(quantile_ci_ranks(10, 0.5, 0.95), (Some(2), Some(9)));
        // n = 200, p = 0.99865: P(B = 200) = 0.99865^200 = 0.763 > 0.025, no upper bound.
        let (l, u) = quantile_ci_ranks(200, 0.99865, 0.95);
        assert!(l.is_some() && u.is_none());
        // Coverage of the interval for n = 10 000, p = 0.99865, checked by an
        // independent direct sum of the binomial pmf (recurrence, not lgamma).
        let n = 10_000;
        let p = 0.99865;
        let (l, u) = quantile_ci_ranks(n, p, 0.95);
        let (l, u) = (l.unwrap(), u.unwrap());
        let q = 1.0 - p;
        // pmf of the number of samples ABOVE the quantile, A = n − B ~ Bin(n, q).
        let mut pmf = vec![0.0f64; n + 1];
        pmf[0] = (n as f64 * (-q).ln_1p()).exp();
        for a in 0..n {
            pmf[a + 1] = pmf[a] * (n - a) as f64 / (a + 1) as f64 * q / p;
        }
        let below = |b: usize| -> f64 { pmf[n - b] }; // P(B = b)
        let p_lt_l: f64 = (0..l).map(below).sum();
        let p_ge_u: f64 = (u..=n).map(below).sum();
        assert!(p_lt_l <= 0.025 && p_ge_u <= 0.025, "{p_lt_l} {p_ge_u}");
        // … and the next-tighter ranks would not be valid.
        assert!(p_lt_l + below(l) > 0.025 && p_ge_u + below(u - 1) > 0.025);
        println!("n=10000 p99865 ranks {l}..{u}, tails {p_lt_l:.5} {p_ge_u:.5}");
    }

    #[test]
    fn ranks_average_ties() {
        assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0]), vec![3.5, 1.0, 3.5, 2.0]);
    }

    /// Independent uniforms from the sampler's ChaCha8 stream.
    fn uniform(n: usize, name: &str) -> Vec<f64> {
        use crate::matrix::distribution::{Sampling, uniforms};
        uniforms(11, "stats-test", name, n, Sampling::Random)
    }

    #[test]
    fn rank_correlations_of_known_cases() {
        let n = 2000;
        let a = uniform(n, "a");
        let b = uniform(n, "b");
        let c = uniform(n, "c");
        // Monotone output of a alone: +1 / −1 whatever the nonlinearity.
        let up: Vec<f64> = a.iter().map(|x| x.powi(3) + 2.0).collect();
        let down: Vec<f64> = a.iter().map(|x| (-5.0 * x).exp()).collect();
        assert!((spearman(&a, &up).unwrap() - 1.0).abs() < 1e-12);
        assert!((spearman(&a, &down).unwrap() + 1.0).abs() < 1e-12);
        // y = a + 0.5 b, c unused: c's Spearman and PRCC ≈ 0 within 4/√N.
        let y: Vec<f64> = a.iter().zip(&b).map(|(x, z)| x + 0.5 * z).collect();
        let tol = 4.0 / (n as f64).sqrt();
        let sc = spearman(&c, &y).unwrap();
        let p = prcc(&[&a, &b, &c], &y);
        println!("unused: spearman {sc}, prcc {:?}", p);
        assert!(sc.abs() < tol && v(&p[2]).abs() < tol);
        // a dominates b in both measures; the PRCC of a is larger than its
        // Spearman (b's share of the variance is partialled out).
        assert!(v(&p[0]) > v(&p[1]) && v(&p[1]) > 0.5);
        assert!(v(&p[0]) > spearman(&a, &y).unwrap());
        // A deterministic monotone function of two inputs: with both
        // partialled, PRCC → ±1 sharply (here y = a − b, exactly linear in
        // the ranks only approximately, so just |PRCC| > 0.9).
        let d: Vec<f64> = a.iter().zip(&b).map(|(x, z)| x - z).collect();
        let q = prcc(&[&a, &b], &d);
        assert!(v(&q[0]) > 0.9 && v(&q[1]) < -0.9, "{q:?}");
        // Negative cases: constant input, too few samples.
        let k = vec![1.0; n];
        assert_eq!(spearman(&k, &y), None);
        let p = prcc(&[&a, &k], &y);
        assert_eq!(p[1], Err(Undefined::ConstantInput));
        // Without the constant input, a's PRCC is its Spearman correlation.
        assert!((v(&p[0]) - spearman(&a, &y).unwrap()).abs() < 1e-12);
        assert_eq!(prcc(&[&a, &b], &k), vec![Err(Undefined::ConstantOutput); 2]);
        assert_eq!(
            prcc(&[&a[..2]], &y[..2]),
            vec![Err(Undefined::TooFewSamples)]
        );
    }

    /// PRCC by its definition, a different method from [`prcc`]'s inverse of
    /// the correlation matrix: rank-transform everything, regress the ranks
    /// of input i and of the output on the ranks of the other inputs (least
    /// squares with an intercept, by nalgebra's SVD), and take Pearson's r of
    /// the two residuals (Marino et al. 2008, §2.3, Eq. 9–10).
    fn prcc_by_residuals(inputs: &[&[f64]], output: &[f64], i: usize) -> f64 {
        let n = output.len();
        let rx: Vec<Vec<f64>> = inputs.iter().map(|x| ranks(x)).collect();
        let ry = ranks(output);
        let others: Vec<usize> = (0..inputs.len()).filter(|&j| j != i).collect();
        let a = nalgebra::DMatrix::from_fn(n, others.len() + 1, |r, c| {
            if c == 0 { 1.0 } else { rx[others[c - 1]][r] }
        });
        let svd = a.clone().svd(true, true);
        let residual = |v: &[f64]| {
            let b = nalgebra::DVector::from_column_slice(v);
            let coef = svd.solve(&b, 1e-12).unwrap();
            (b - &a * coef).iter().copied().collect::<Vec<f64>>()
        };
        pearson(&residual(&rx[i]), &residual(&ry)).unwrap()
    }

    #[test]
    fn a_monotone_function_of_one_input_has_prcc_one_for_it_and_none_for_the_others() {
        // y = f(x1) monotone, x2 and x3 independent of it: the output's ranks
        // are x1's ranks (or their mirror), so with x1 held fixed y does not
        // vary: PRCC(x1) = sign(Spearman) = ±1, PRCC(x2), PRCC(x3) = 0/0.
        let n = 500;
        let (x1, x2, x3) = (uniform(n, "x1"), uniform(n, "x2"), uniform(n, "x3"));
        let up: Vec<f64> = x1.iter().map(|x| (3.0 * x).exp()).collect();
        let down: Vec<f64> = x1.iter().map(|x| 1.0 / (1.0 + x * x)).collect();
        let determined = Err(Undefined::DeterminedBy(vec![0]));
        assert_eq!(prcc(&[&x1, &x2], &up), vec![Ok(1.0), determined.clone()]);
        assert_eq!(
            prcc(&[&x1, &x2, &x3], &down),
            vec![Ok(-1.0), determined.clone(), determined.clone()]
        );
        // The determining input need not come first.
        assert_eq!(
            prcc(&[&x2, &x3, &x1], &up),
            vec![
                Err(Undefined::DeterminedBy(vec![2])),
                Err(Undefined::DeterminedBy(vec![2])),
                Ok(1.0)
            ]
        );
        // Negative case: nearly but not exactly determined (y = x1 + 1e-3 x2)
        // is an ordinary case — both PRCCs defined, x1's below 1, and they
        // match the definition.
        let near: Vec<f64> = x1.iter().zip(&x2).map(|(a, b)| a + 1e-3 * b).collect();
        let p = prcc(&[&x1, &x2], &near);
        let (p1, p2) = (v(&p[0]), v(&p[1]));
        assert!(p1 < 1.0 && p1 > 0.99 && p2 > 0.0, "{p:?}");
        for (i, got) in [p1, p2].into_iter().enumerate() {
            let want = prcc_by_residuals(&[&x1, &x2], &near, i);
            assert!((got - want).abs() < 1e-9, "{i}: {got} vs {want}");
        }
    }

    #[test]
    fn prcc_matches_its_definition_by_rank_regression_residuals() {
        // A non-degenerate case: y = x1 + 0.5 x2² − 0.3 x3 + noise (u, not an
        // input), x4 unused. Both methods are exact identities of the same
        // quantity; they differ by rounding only. The rank correlation matrix
        // of independent inputs is well conditioned (eigenvalues near 1, the
        // output's row adding at most a factor ~1/(1 − R²) ≈ 10), so the two
        // agree to ~1e2 ε·cond ≪ 1e-10, the tolerance.
        let n = 2000;
        let x: Vec<Vec<f64>> = ["a", "b", "c", "d"].iter().map(|k| uniform(n, k)).collect();
        let u = uniform(n, "u");
        let y: Vec<f64> = (0..n)
            .map(|i| x[0][i] + 0.5 * x[1][i] * x[1][i] - 0.3 * x[2][i] + 0.4 * u[i])
            .collect();
        let ins: Vec<&[f64]> = x.iter().map(Vec::as_slice).collect();
        let p = prcc(&ins, &y);
        for (i, got) in p.iter().enumerate() {
            let got = v(got);
            let want = prcc_by_residuals(&ins, &y, i);
            println!("x{i}: prcc {got} by residuals {want}");
            assert!((got - want).abs() < 1e-10, "x{i}: {got} vs {want}");
        }
        assert!(v(&p[0]) > 0.8 && v(&p[2]) < -0.3);
        // Negative case: the residual method notices a changed output.
        let other: Vec<f64> = y.iter().zip(&x[3]).map(|(a, d)| a + 0.2 * d).collect();
        assert!((prcc_by_residuals(&ins, &other, 3) - v(&p[3])).abs() > 0.1);
    }

    #[test]
    fn collinear_inputs_are_undefined_and_the_rest_is_computed() {
        // x2 = x1³ has x1's ranks: the two are collinear, neither has a PRCC;
        // x3's PRCC is computed conditioning on x1 (x1 and x2 span the same
        // ranks), as the definition gives it.
        let n = 800;
        let (x1, x3, u) = (uniform(n, "p"), uniform(n, "q"), uniform(n, "r"));
        let x2: Vec<f64> = x1.iter().map(|x| x.powi(3)).collect();
        let y: Vec<f64> = (0..n).map(|i| x1[i] + x3[i] + 0.5 * u[i]).collect();
        let p = prcc(&[&x1, &x2, &x3], &y);
        assert_eq!(p[0], Err(Undefined::Collinear(vec![1])));
        assert_eq!(p[1], Err(Undefined::Collinear(vec![0])));
        let want = prcc_by_residuals(&[&x1, &x3], &y, 1);
        let got = v(&p[2]);
        assert!((got - want).abs() < 1e-10 && got > 0.5, "{got} vs {want}");
    }
}
