//! Correlated inputs: `# correlation: A, B = RHO` sets a target rank
//! (Spearman) correlation between two dispersed inputs, imposed on each row's
//! samples by the Iman–Conover method.
//!
//! Iman & Conover, "A distribution-free approach to inducing rank
//! correlation among input variables", Communications in Statistics —
//! Simulation and Computation 11(3):311–334, 1982. The method only reorders
//! each input's samples, so every marginal stays exactly as drawn (a Latin
//! hypercube keeps one sample per stratum):
//!
//! 1. scores: the van der Waerden scores Φ⁻¹(i/(N + 1)), i = 1…N, in an
//!    independent random order for each correlated input (a matrix R, N × k);
//! 2. R's own correlation T = Q Qᵀ (Cholesky) is corrected away and the
//!    target C = P Pᵀ put in: R* = R (Q⁻¹)ᵀ Pᵀ, whose correlation is exactly C;
//! 3. each input's samples are rearranged to have the ranks of R*'s column.
//!
//! The target is a rank correlation; R* has normal scores, whose Pearson
//! correlation r relates to the Spearman correlation by ρ_S = (6/π)·asin(r/2)
//! (Pearson 1907; Kruskal, JASA 53:814–861, 1958, §5.3). So the scores get
//! r = 2·sin(π ρ_S / 6), and the samples' rank correlation comes out at ρ_S
//! rather than at the slightly different value the scores' correlation would
//! give (the difference is at most 0.018, at |ρ| ≈ 0.6).
//!
//! The score order of input `A` of row `R` comes from ChaCha8 keyed by
//! SHA-256 of `casebook-correlation\0`, the seed, the row's id, `\0` and the
//! input's name (stream 0; Fisher–Yates as for a Latin hypercube): the result
//! depends on the seed, the row and the inputs, never on `--jobs`, sharding
//! or the column order.

use super::directives::CorrelationSpec;
use super::distribution::{generator, normal_quantile, permutation};
use nalgebra::DMatrix;

/// The target rank correlations of every input named by `# correlation:`.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// The inputs, in order of first mention.
    pub names: Vec<String>,
    /// Spearman targets, symmetric, unit diagonal, positive definite.
    pub rank: DMatrix<f64>,
}

/// Why the directives do not give a usable target.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetError {
    /// The first directive's line, where the error is shown.
    pub line: u64,
    pub message: String,
    pub help: String,
}

/// The Pearson correlation of normal scores with rank correlation `rho`.
pub fn scores_correlation(rho: f64) -> f64 {
    2.0 * (std::f64::consts::PI * rho / 6.0).sin()
}

/// Eigenvalues at or below this count as not positive: Cholesky of such a
/// matrix would leave the target unreachable within rounding.
const POSITIVE: f64 = 1e-10;

/// The target matrix of the directives (`None` without any), checked to be a
/// correlation matrix: positive definite for the ranks and for the scores.
pub fn target(specs: &[CorrelationSpec]) -> Result<Option<Target>, TargetError> {
    let Some(first) = specs.first() else {
        return Ok(None);
    };
    let mut names: Vec<String> = Vec::new();
    let index = |n: &str, names: &mut Vec<String>| match names.iter().position(|m| m == n) {
        Some(i) => i,
        None => {
            names.push(n.to_string());
            names.len() - 1
        }
    };
    let pairs: Vec<(usize, usize, f64)> = specs
        .iter()
        .map(|s| (index(&s.a, &mut names), index(&s.b, &mut names), s.rho))
        .collect();
    let k = names.len();
    let mut rank = DMatrix::<f64>::identity(k, k);
    for &(i, j, rho) in &pairs {
        rank[(i, j)] = rho;
        rank[(j, i)] = rho;
    }
    let lines: Vec<String> = specs.iter().map(|s| s.line.to_string()).collect();
    let smallest = |m: &DMatrix<f64>| {
        m.clone()
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    };
    let lambda = smallest(&rank);
    if lambda <= POSITIVE {
        return Err(TargetError {
            line: first.line,
            message: format!(
                "the correlations of `# correlation:` (lines {}) do not form a positive definite matrix: its smallest eigenvalue is {}",
                lines.join(", "),
                crate::format::number::fmt_sig(lambda)
            ),
            help: "no joint distribution has these correlations (e.g. A with B and B with C strongly positive but A with C strongly negative); weaken the conflicting pairs".into(),
        });
    }
    let scores = rank.map(scores_correlation);
    let lambda = smallest(&scores);
    if lambda <= POSITIVE {
        return Err(TargetError {
            line: first.line,
            message: format!(
                "the rank correlations of `# correlation:` (lines {}) need normal scores whose correlation matrix is not positive definite (smallest eigenvalue {})",
                lines.join(", "),
                crate::format::number::fmt_sig(lambda)
            ),
            help: "the targets lie at the edge of what rank correlations allow; weaken the strongest pairs slightly".into(),
        });
    }
    Ok(Some(Target { names, rank }))
}

impl Target {
    /// The target restricted to the named inputs of one row that it
    /// correlates: (positions in `inputs`, their Spearman targets). `None`
    /// when fewer than two of them are correlated with something.
    pub fn restricted(&self, inputs: &[&str]) -> Option<(Vec<usize>, DMatrix<f64>)> {
        let here: Vec<(usize, usize)> = inputs
            .iter()
            .enumerate()
            .filter_map(|(pos, n)| self.names.iter().position(|m| m == n).map(|t| (pos, t)))
            .collect();
        if here.len() < 2 {
            return None;
        }
        let m = DMatrix::from_fn(here.len(), here.len(), |i, j| {
            self.rank[(here[i].1, here[j].1)]
        });
        // Inputs of the row that the target leaves independent of each other
        // need no reordering.
        if m == DMatrix::identity(here.len(), here.len()) {
            return None;
        }
        Some((here.iter().map(|&(p, _)| p).collect(), m))
    }
}

/// The (0-based) ranks of `xs`, ties broken by position (the Iman–Conover
/// rearrangement needs a permutation).
fn order_ranks(xs: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..xs.len()).collect();
    order.sort_by(|&a, &b| xs[a].total_cmp(&xs[b]).then(a.cmp(&b)));
    let mut r = vec![0; xs.len()];
    for (rank, &i) in order.iter().enumerate() {
        r[i] = rank;
    }
    r
}

/// Reorder `columns` (each the N samples of one input, all of equal length)
/// so that their rank correlation approaches `rank_target` (Spearman,
/// positive definite). `names` key each column's score order (see the module
/// docs). Every column keeps exactly its values.
pub fn impose(
    columns: &mut [Vec<f64>],
    names: &[&str],
    rank_target: &DMatrix<f64>,
    seed: u64,
    row: &str,
) {
    let k = columns.len();
    let n = columns.first().map_or(0, Vec::len);
    if k < 2 {
        return;
    }
    // With fewer samples than inputs + 1 the scores' correlation is
    // singular: it has no Cholesky factor below, and nothing is imposed.
    let base: Vec<f64> = (1..=n)
        .map(|i| normal_quantile(i as f64 / (n as f64 + 1.0)))
        .collect();
    let mut r = DMatrix::<f64>::zeros(n, k);
    for (j, name) in names.iter().enumerate() {
        let perm = permutation(
            &mut generator(b"casebook-correlation\0", seed, row, name, 0),
            n,
        );
        for i in 0..n {
            r[(i, j)] = base[perm[i]];
        }
    }
    let t = correlation(&r);
    let c = rank_target.map(scores_correlation);
    let (Some(q), Some(p)) = (t.cholesky(), c.cholesky()) else {
        return;
    };
    // R* = R (Q⁻¹)ᵀ Pᵀ = R (P Q⁻¹)ᵀ.
    let Some(q_inv) = q.l().try_inverse() else {
        return;
    };
    let star = &r * (p.l() * q_inv).transpose();
    for (j, col) in columns.iter_mut().enumerate() {
        let ranks = order_ranks(star.column(j).as_slice());
        let mut sorted = col.clone();
        sorted.sort_by(f64::total_cmp);
        for (v, &rank) in col.iter_mut().zip(&ranks) {
            *v = sorted[rank];
        }
    }
}

/// Pearson correlation matrix of the columns of `x`.
fn correlation(x: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, k) = x.shape();
    let mut centred = x.clone();
    for j in 0..k {
        let mean = x.column(j).sum() / n as f64;
        for i in 0..n {
            centred[(i, j)] -= mean;
        }
    }
    let cov = centred.transpose() * &centred;
    DMatrix::from_fn(k, k, |i, j| {
        cov[(i, j)] / (cov[(i, i)] * cov[(j, j)]).sqrt()
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::distribution::{Sampling, parse, samples};
    use crate::stats::spearman;

    fn spec(a: &str, b: &str, rho: f64, line: u64) -> CorrelationSpec {
        CorrelationSpec {
            a: a.into(),
            b: b.into(),
            rho,
            line,
            columns: (1, 1),
        }
    }

    fn draw(cell: &str, name: &str, n: usize, sampling: Sampling) -> Vec<f64> {
        samples(&parse(cell).unwrap(), 9, "row", name, n, sampling)
    }

    #[test]
    fn imposed_rank_correlation_reaches_the_target_and_keeps_the_marginals() {
        let n = 4000;
        for sampling in [Sampling::Random, Sampling::Lhs] {
            let mut cols = vec![
                draw("lognormal:1:0.5", "a", n, sampling),
                draw("uniform:0:1", "b", n, sampling),
                draw("normal:5:1", "c", n, sampling),
            ];
            let before: Vec<Vec<f64>> = cols
                .iter()
                .map(|c| {
                    let mut s = c.clone();
                    s.sort_by(f64::total_cmp);
                    s
                })
                .collect();
            let t = target(&[spec("a", "b", 0.7, 3), spec("b", "c", -0.4, 4)])
                .unwrap()
                .unwrap();
            impose(&mut cols, &["a", "b", "c"], &t.rank, 9, "row");
            for (c, b) in cols.iter().zip(&before) {
                let mut s = c.clone();
                s.sort_by(f64::total_cmp);
                assert_eq!(&s, b, "a marginal changed");
            }
            // Sampling error of Spearman's ρ at N = 4000 is about
            // (1 − ρ²)/√N ≤ 0.016; the method itself adds less.
            let ab = spearman(&cols[0], &cols[1]).unwrap();
            let bc = spearman(&cols[1], &cols[2]).unwrap();
            let ac = spearman(&cols[0], &cols[2]).unwrap();
            assert!((ab - 0.7).abs() < 0.03, "{sampling:?} ab {ab}");
            assert!((bc + 0.4).abs() < 0.03, "{sampling:?} bc {bc}");
            assert!(ac.abs() < 0.05, "{sampling:?} ac {ac}");
        }
        // Negative case: without imposing, the draws are independent.
        let a = draw("lognormal:1:0.5", "a", n, Sampling::Random);
        let b = draw("uniform:0:1", "b", n, Sampling::Random);
        assert!(spearman(&a, &b).unwrap().abs() < 0.05);
    }

    #[test]
    fn the_score_conversion_hits_the_rank_target_better_than_none() {
        // With r = ρ_S used directly for the scores (no conversion), ρ = 0.6
        // lands near (6/π)·asin(0.3) = 0.5824; with it, at 0.6.
        let n = 20_000;
        let mut cols = vec![
            draw("uniform:0:1", "a", n, Sampling::Lhs),
            draw("uniform:0:1", "b", n, Sampling::Lhs),
        ];
        let t = target(&[spec("a", "b", 0.6, 1)]).unwrap().unwrap();
        impose(&mut cols, &["a", "b"], &t.rank, 9, "row");
        let got = spearman(&cols[0], &cols[1]).unwrap();
        assert!((got - 0.6).abs() < 0.008, "{got}");
        assert!((6.0 / std::f64::consts::PI * (0.3f64).asin() - 0.6).abs() > 0.015);
        assert!((scores_correlation(0.6) - 0.618034).abs() < 1e-6);
        assert!((scores_correlation(1.0) - 1.0).abs() < 1e-15);
        assert_eq!(scores_correlation(0.0), 0.0);
    }

    #[test]
    fn a_matrix_that_is_not_positive_definite_is_refused_with_its_eigenvalue() {
        // ρ_ab = ρ_bc = 0.9 forces ρ_ac ≥ 0.62; −0.9 is impossible.
        let e = target(&[
            spec("a", "b", 0.9, 5),
            spec("b", "c", 0.9, 6),
            spec("a", "c", -0.9, 7),
        ])
        .unwrap_err();
        assert_eq!(e.line, 5);
        assert!(e.message.contains("lines 5, 6, 7"), "{}", e.message);
        // Its eigenvalues are 1.9, 1.9 and 1 − 2·0.9 = −0.8.
        assert!(
            e.message.contains("smallest eigenvalue is -0.8"),
            "{}",
            e.message
        );
        // ρ = 1 is singular, not positive definite.
        assert!(target(&[spec("a", "b", 1.0, 2)]).is_err());
        // The possible one passes.
        assert!(
            target(&[
                spec("a", "b", 0.9, 5),
                spec("b", "c", 0.9, 6),
                spec("a", "c", 0.7, 7)
            ])
            .unwrap()
            .is_some()
        );
        assert_eq!(target(&[]).unwrap(), None);
    }

    #[test]
    fn restriction_keeps_the_row_inputs_that_are_correlated() {
        let t = target(&[spec("a", "b", 0.5, 1), spec("c", "d", 0.2, 2)])
            .unwrap()
            .unwrap();
        let (pos, m) = t.restricted(&["x", "b", "a", "c"]).unwrap();
        assert_eq!(pos, vec![1, 2, 3]);
        assert_eq!(m[(0, 1)], 0.5);
        assert_eq!(m[(0, 2)], 0.0);
        // Exactly one pair.
        let (pos, m) = t.restricted(&["b", "x", "a"]).unwrap();
        assert_eq!(pos, vec![0, 2]);
        assert_eq!((m[(0, 1)], m[(1, 0)], m[(0, 0)]), (0.5, 0.5, 1.0));
        // Only c of the pair c–d: nothing correlated here.
        assert!(t.restricted(&["c", "x"]).is_none());
        assert!(t.restricted(&["a", "c"]).is_none());
    }

    #[test]
    fn too_few_samples_leave_the_order_alone() {
        let t = target(&[spec("a", "b", 0.9, 1)]).unwrap().unwrap();
        for n in 0..=2 {
            let mut cols = vec![
                draw("uniform:0:1", "a", n, Sampling::Random),
                draw("uniform:0:1", "b", n, Sampling::Random),
            ];
            let before = cols.clone();
            impose(&mut cols, &["a", "b"], &t.rank, 9, "row");
            assert_eq!(cols, before, "n = {n}");
        }
        // From n = 3 (inputs + 1) on, the order follows the target: with
        // ρ = 0.9 the two columns' ranks agree in most of 50 rows of 3.
        let mut agree = 0;
        for r in 0..50 {
            let mut cols = vec![
                draw("uniform:0:1", "a", 3, Sampling::Random),
                draw("uniform:0:1", "b", 3, Sampling::Random),
            ];
            impose(&mut cols, &["a", "b"], &t.rank, r, "row");
            agree += usize::from(spearman(&cols[0], &cols[1]).unwrap() > 0.0);
        }
        assert!(agree >= 40, "{agree} of 50");
    }

    #[test]
    fn the_reordering_is_deterministic_and_keyed_by_row() {
        let t = target(&[spec("a", "b", 0.5, 1)]).unwrap().unwrap();
        let run = |row: &str| {
            let mut cols = vec![
                draw("uniform:0:1", "a", 100, Sampling::Random),
                draw("uniform:0:1", "b", 100, Sampling::Random),
            ];
            impose(&mut cols, &["a", "b"], &t.rank, 9, row);
            cols
        };
        assert_eq!(run("r1"), run("r1"));
        assert_ne!(run("r1"), run("r2"));
    }
}
