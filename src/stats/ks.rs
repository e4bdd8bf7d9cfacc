//! The one-sample Kolmogorov–Smirnov test: does a sample follow a declared
//! distribution?
//!
//! D = sup |F_n(x) − F(x)| over the empirical CDF F_n of the sample
//! (Kolmogorov 1933; Smirnov 1948). Its p-value uses the asymptotic
//! Kolmogorov distribution Q(λ) = 2 Σ (−1)^(k−1) exp(−2k²λ²) at Stephens'
//! small-sample argument λ = (√n + 0.12 + 0.11/√n)·D (Stephens, JRSS B
//! 32:115–122, 1970), evaluated as in Press et al., Numerical Recipes, 3rd
//! ed., §6.14.12 (the series in x = e^(−2λ²) above λ = 1.18, its Jacobi
//! transform below). Accurate to about 0.01 in p for n ≥ 20 against the
//! exact distribution (Marsaglia, Tsang & Wang 2003), which is more than a
//! check at α = 0.001 needs.

use std::f64::consts::PI;

/// The test's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ks {
    pub d: f64,
    pub p: f64,
}

/// The KS statistic and p-value of ascending `sorted` against `cdf`;
/// `None` for an empty sample.
pub fn test(sorted: &[f64], cdf: impl Fn(f64) -> f64) -> Option<Ks> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let nf = n as f64;
    let mut d: f64 = 0.0;
    for (i, &x) in sorted.iter().enumerate() {
        let f = cdf(x);
        d = d.max((i + 1) as f64 / nf - f).max(f - i as f64 / nf);
    }
    let sqrt_n = nf.sqrt();
    let lambda = (sqrt_n + 0.12 + 0.11 / sqrt_n) * d;
    Some(Ks {
        d,
        p: kolmogorov_sf(lambda),
    })
}

/// Q(λ) = P(K > λ) of the Kolmogorov distribution.
pub fn kolmogorov_sf(lambda: f64) -> f64 {
    if lambda <= 0.0 {
        return 1.0;
    }
    if lambda < 1.18 {
        // 1 − (√(2π)/λ) Σ exp(−(2k − 1)² π² / (8λ²)).
        let y = (-PI * PI / (8.0 * lambda * lambda)).exp();
        let y2 = y * y;
        let sum = y * (1.0 + y2.powi(4) + y2.powi(12) + y2.powi(24));
        (1.0 - (2.0 * PI).sqrt() / lambda * sum).clamp(0.0, 1.0)
    } else {
        let x = (-2.0 * lambda * lambda).exp();
        (2.0 * (x - x.powi(4) + x.powi(9))).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform(x: f64) -> f64 {
        x.clamp(0.0, 1.0)
    }

    #[test]
    fn the_statistic_and_p_value_match_scipy() {
        // scipy 1.17.1: kstest([0.05, 0.1, …, 0.95 (19 values), 0.99], 'uniform')
        // and kstest of the squares of the same values (sorted); statistic
        // and pvalue (scipy's exact method at n = 20) printed with repr().
        let x: Vec<f64> = (1..=19).map(|i| i as f64 * 0.05).chain([0.99]).collect();
        let k = test(&x, uniform).unwrap();
        assert!((k.d - SCIPY_D1).abs() < 1e-12, "{}", k.d);
        assert!((k.p - SCIPY_P1).abs() < 0.01, "{}", k.p);
        let mut sq: Vec<f64> = x.iter().map(|v| v * v).collect();
        sq.sort_by(f64::total_cmp);
        let k = test(&sq, uniform).unwrap();
        assert!((k.d - SCIPY_D2).abs() < 1e-12, "{}", k.d);
        assert!((k.p - SCIPY_P2).abs() < 0.01, "{}", k.p);
    }

    const SCIPY_D1: f64 = 0.050000000000000044;
    const SCIPY_P1: f64 = 0.9999999767980384;
    const SCIPY_D2: f64 = 0.25;
    const SCIPY_P2: f64 = 0.13762569836717486;

    #[test]
    fn the_two_forms_of_q_agree_where_they_meet() {
        let below = {
            let y = (-PI * PI / (8.0 * 1.18f64 * 1.18)).exp();
            let y2 = y * y;
            1.0 - (2.0 * PI).sqrt() / 1.18 * y * (1.0 + y2.powi(4) + y2.powi(12) + y2.powi(24))
        };
        let x = (-2.0f64 * 1.18 * 1.18).exp();
        let above = 2.0 * (x - x.powi(4) + x.powi(9));
        assert!((below - above).abs() < 1e-6, "{below} vs {above}");
        // Published: the critical value at α = 0.05 is λ = 1.3581
        // (Smirnov 1948, Table 1), at α = 0.001, 1.9495.
        assert!((kolmogorov_sf(1.3581) - 0.05).abs() < 1e-4);
        assert!((kolmogorov_sf(1.9495) - 0.001).abs() < 2e-5);
        assert_eq!(kolmogorov_sf(0.0), 1.0);
    }

    #[test]
    fn a_shifted_sample_is_rejected_and_its_own_distribution_is_not() {
        use crate::matrix::distribution::{Sampling, parse, samples};
        let d = parse("normal:10:2").unwrap();
        let mut x = samples(&d, 4, "r", "p", 2000, Sampling::Random);
        x.sort_by(f64::total_cmp);
        let own = test(&x, |v| d.cdf(v)).unwrap();
        assert!(own.p > 0.01, "{own:?}");
        // Negative case: the same sample against normal(10.3, 2).
        let shifted = parse("normal:10.3:2").unwrap();
        let other = test(&x, |v| shifted.cdf(v)).unwrap();
        assert!(other.p < 0.001, "{other:?}");
    }
}
