//! Is N enough? For each design value (`# design: OUTPUT:pXX`), the
//! percentile and its confidence interval over nested subsamples of the run
//! — the first N/2ᵏ samples, which are themselves samples of the declared
//! distributions — at no extra solves; and whether the last doubling
//! (N/2 → N) moved the design value by less than its interval at N.
//!
//! With a Latin hypercube the first N/2 samples are not a hypercube of
//! their own, but each is still drawn from the declared marginals, so the
//! subsample estimates are valid (if less efficient than a fresh design).

use super::stats;
use crate::batch::MatrixResults;
use crate::matrix::SampleGroup;
use crate::matrix::directives::DesignSpec;
use crate::solver::Text;

/// The smallest subsample shown.
pub const MIN_SUBSAMPLE: usize = 16;

/// One subsample size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    /// Samples drawn (the prefix length); `ok` of them have the output.
    pub n: usize,
    pub ok: usize,
    pub value: f64,
    pub lo: Option<f64>,
    pub hi: Option<f64>,
}

/// What the last doubling says.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// The N/2 estimate lies inside the interval at N.
    Settled { moved: f64 },
    /// It lies outside.
    Moving { moved: f64 },
    /// The interval at N has no bound on one side: N must be at least this.
    NeedsSamples(usize),
    /// Too few samples for a doubling.
    TooFew,
}

/// The convergence of one design value of one row.
#[derive(Debug, Clone)]
pub struct Convergence {
    pub output: Text,
    pub label: String,
    pub probability: f64,
    /// Ascending n.
    pub points: Vec<Point>,
    pub verdict: Verdict,
}

/// The sample counts of the nested subsamples: N, ⌈N/2⌉, … ≥ [`MIN_SUBSAMPLE`], ascending.
pub fn sizes(count: usize) -> Vec<usize> {
    let mut n = vec![count];
    let mut m = count;
    while m.div_ceil(2) >= MIN_SUBSAMPLE && m > 1 {
        m = m.div_ceil(2);
        n.push(m);
    }
    n.reverse();
    n
}

/// The smallest sample count whose interval has both bounds for `p`: the
/// upper bound needs P(all n samples below ξ_p) = pⁿ ≤ (1 − c)/2, the lower
/// one (1 − p)ⁿ ≤ (1 − c)/2 (see [`stats::quantile_ci_ranks`]).
pub fn needed(p: f64) -> usize {
    let tail = ((1.0 - stats::CONFIDENCE) / 2.0).ln();
    let upper = (tail / p.ln()).ceil();
    let lower = (tail / (-p).ln_1p()).ceil();
    upper.max(lower).max(1.0) as usize
}

/// The convergence of design value `d` over group `g` (output `k` of its
/// solver, in the reporting unit `unit`).
pub fn of_design(
    r: &MatrixResults,
    g: &SampleGroup,
    d: &DesignSpec,
    name: &Text,
    k: usize,
    unit: crate::units::Conversion,
) -> Convergence {
    let mut points = Vec::new();
    let mut sorted = Vec::with_capacity(g.count);
    for n in sizes(g.count) {
        sorted.clear();
        sorted
            .extend((g.first..g.first + n).filter_map(|i| r.output(i, k).map(|v| unit.from_si(v))));
        sorted.sort_by(f64::total_cmp);
        if sorted.is_empty() {
            continue;
        }
        let (lo, hi) = stats::quantile_ci(&sorted, d.probability);
        points.push(Point {
            n,
            ok: sorted.len(),
            value: stats::percentile(&sorted, d.probability),
            lo,
            hi,
        });
    }
    let verdict = match points.as_slice() {
        [.., half, full] if full.n == g.count => match (full.lo, full.hi) {
            (Some(lo), Some(hi)) => {
                let moved = full.value - half.value;
                if (lo..=hi).contains(&half.value) {
                    Verdict::Settled { moved }
                } else {
                    Verdict::Moving { moved }
                }
            }
            _ => Verdict::NeedsSamples(needed(d.probability)),
        },
        _ => Verdict::TooFew,
    };
    Convergence {
        output: name.clone(),
        label: d.label.clone(),
        probability: d.probability,
        points,
        verdict,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_halve_down_to_the_minimum() {
        assert_eq!(sizes(100), vec![25, 50, 100]);
        assert_eq!(
            sizes(20000),
            vec![20, 40, 79, 157, 313, 625, 1250, 2500, 5000, 10000, 20000]
        );
        assert_eq!(sizes(10), vec![10]);
        assert_eq!(sizes(32), vec![16, 32]);
    }

    #[test]
    fn the_interval_of_p99865_needs_2731_samples() {
        // (1 − 0.99865)^n ... the upper bound needs 0.99865ⁿ ≤ 0.025:
        // n ≥ ln 0.025 / ln 0.99865 = 2730.7.
        // Two ways: the closed form, and the interval's own ranks at n and n − 1.
        for p in [0.99865, 0.99, 0.5, 0.01] {
            let n = needed(p);
            let (l, u) = stats::quantile_ci_ranks(n, p, stats::CONFIDENCE);
            assert!(l.is_some() && u.is_some(), "p {p}: n {n}");
            let (l, u) = stats::quantile_ci_ranks(n - 1, p, stats::CONFIDENCE);
            assert!(l.is_none() || u.is_none(), "p {p}: n − 1 = {}", n - 1);
        }
        assert_eq!(needed(0.99865), 2731);
        assert_eq!(needed(0.5), 6);
    }
}
