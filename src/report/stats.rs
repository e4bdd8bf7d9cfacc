//! Sample statistics: moments, percentiles, distribution-free confidence
//! intervals of percentiles, rank correlations. Pure functions over slices.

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
/// n ≥ 2730 at 95 %).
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

/// Partial rank correlation coefficients of each input with the output: the
/// correlation of input i and the output, both rank-transformed, with the
/// linear effect of the other inputs' ranks removed. From the inverse C of the
/// rank correlation matrix of (inputs…, output): PRCC_i = −C_io / √(C_ii C_oo)
/// (Marino, Hogue, Ray & Kirschner, J. Theor. Biol. 254, 2008, §2.3; the
/// partial-correlation identity, e.g. Whittaker, Graphical Models, 1990,
/// §5.7). `None` where the matrix is singular (a constant or duplicated
/// input) or there are too few samples (n ≤ inputs + 1).
pub fn prcc(inputs: &[&[f64]], output: &[f64]) -> Vec<Option<f64>> {
    let ranked: Vec<Vec<f64>> = inputs.iter().map(|x| ranks(x)).collect();
    let ranked: Vec<&[f64]> = ranked.iter().map(Vec::as_slice).collect();
    prcc_of_ranks(&ranked, &ranks(output))
}

/// [`prcc`] of data already rank-transformed (so ranks shared by several
/// outputs are computed once).
pub fn prcc_of_ranks(inputs: &[&[f64]], output: &[f64]) -> Vec<Option<f64>> {
    let k = inputs.len();
    let n = output.len();
    if k == 0 || n <= k + 1 {
        return vec![None; k];
    }
    let mut ranked: Vec<&[f64]> = inputs.to_vec();
    ranked.push(output);
    let m = k + 1;
    let mut r = nalgebra::DMatrix::<f64>::identity(m, m);
    for i in 0..m {
        for j in 0..i {
            let Some(c) = pearson(ranked[i], ranked[j]) else {
                return vec![None; k];
            };
            r[(i, j)] = c;
            r[(j, i)] = c;
        }
    }
    let Some(c) = r.try_inverse() else {
        return vec![None; k];
    };
    (0..k)
        .map(|i| {
            let d = c[(i, i)] * c[(k, k)];
            (d > 0.0 && d.is_finite()).then(|| (-c[(i, k)] / d.sqrt()).clamp(-1.0, 1.0))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
        assert!(sc.abs() < tol && p[2].unwrap().abs() < tol);
        // a dominates b in both measures; the PRCC of a is larger than its
        // Spearman (b's share of the variance is partialled out).
        assert!(p[0].unwrap() > p[1].unwrap() && p[1].unwrap() > 0.5);
        assert!(p[0].unwrap() > spearman(&a, &y).unwrap());
        // A deterministic monotone function of two inputs: with both
        // partialled, PRCC → ±1 sharply (here y = a − b, exactly linear in
        // the ranks only approximately, so just |PRCC| > 0.9).
        let d: Vec<f64> = a.iter().zip(&b).map(|(x, z)| x - z).collect();
        let q = prcc(&[&a, &b], &d);
        assert!(q[0].unwrap() > 0.9 && q[1].unwrap() < -0.9, "{q:?}");
        // Negative cases: constant input, too few samples.
        let k = vec![1.0; n];
        assert_eq!(spearman(&k, &y), None);
        assert_eq!(prcc(&[&a, &k], &y), vec![None, None]);
        assert_eq!(prcc(&[&a[..2]], &y[..2]), vec![None]);
    }
}
