//! Bracketed scalar root finding: Brent's method.
//!
//! R. P. Brent, *Algorithms for Minimization without Derivatives*, Prentice-Hall
//! 1973, ch. 4 (the `zero` procedure): inverse quadratic interpolation and
//! secant steps, falling back to bisection whenever they do not shrink the
//! bracket fast enough, so convergence is guaranteed for any continuous
//! function with a sign change, in at most about (log2(span/tol))² evaluations.
//! An iteration limit turns a pathological function into a typed error rather
//! than a hang.

/// Why a root could not be found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RootError {
    #[error("no sign change between {a} (f = {fa}) and {b} (f = {fb})")]
    NotBracketed { a: f64, b: f64, fa: f64, fb: f64 },
    #[error("the function is not finite at {x}")]
    NotFinite { x: f64 },
    #[error("no convergence in {iterations} iterations (bracket [{a}, {b}])")]
    NoConvergence { iterations: usize, a: f64, b: f64 },
}

/// Stopping rule: |bracket| ≤ 2 (rel·|x| + abs).
#[derive(Debug, Clone, Copy)]
pub struct Tolerance {
    pub abs: f64,
    pub rel: f64,
    pub max_iterations: usize,
}

impl Default for Tolerance {
    /// Converge to about machine precision (4ε relative) within 200 iterations.
    fn default() -> Self {
        Tolerance {
            abs: 0.0,
            rel: 4.0 * f64::EPSILON,
            max_iterations: 200,
        }
    }
}

/// A root of `f` in `[a, b]`, where `f(a)` and `f(b)` differ in sign (or one
/// is zero).
pub fn brent(
    mut f: impl FnMut(f64) -> f64,
    a: f64,
    b: f64,
    tol: Tolerance,
) -> Result<f64, RootError> {
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (f(a), f(b));
    if !fa.is_finite() {
        return Err(RootError::NotFinite { x: a });
    }
    if !fb.is_finite() {
        return Err(RootError::NotFinite { x: b });
    }
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.signum() == fb.signum() {
        return Err(RootError::NotBracketed { a, b, fa, fb });
    }
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..tol.max_iterations {
        if fb.signum() == fc.signum() {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            (a, b, c) = (b, c, b);
            (fa, fb, fc) = (fb, fc, fb);
        }
        let tol1 = 2.0 * tol.rel * b.abs() + 0.5 * tol.abs;
        let m = 0.5 * (c - b);
        if m.abs() <= tol1 || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            // Interpolate: secant when a == c, inverse quadratic otherwise.
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let q = fa / fc;
                let r = fb / fc;
                (
                    s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0)),
                    (q - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol1 * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        (a, fa) = (b, fb);
        b += if d.abs() > tol1 { d } else { tol1.copysign(m) };
        fb = f(b);
        if !fb.is_finite() {
            return Err(RootError::NotFinite { x: b });
        }
    }
    Err(RootError::NoConvergence {
        iterations: tol.max_iterations,
        a: b.min(c),
        b: b.max(c),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_known_roots_to_machine_precision() {
        let r = brent(|x| x * x - 2.0, 0.0, 2.0, Tolerance::default()).unwrap();
        assert!((r - std::f64::consts::SQRT_2).abs() <= 4.0 * f64::EPSILON * r);
        let r = brent(f64::cos, 1.0, 2.0, Tolerance::default()).unwrap();
        assert!((r - std::f64::consts::FRAC_PI_2).abs() <= 8.0 * f64::EPSILON);
        // A stiff one: x^9 has a flat root at 0; the bracket must still shrink.
        let r = brent(
            |x| x.powi(9),
            -1.0,
            2.0,
            Tolerance {
                abs: 1e-12,
                ..Tolerance::default()
            },
        )
        .unwrap();
        assert!(r.abs() < 1e-3, "{r}");
        // T⁴ radiation balance: eps σ T⁴ = q → T = (q/(eps σ))^(1/4).
        let (q, eps, sigma) = (1.0e5, 0.85, crate::physics::constants::STEFAN_BOLTZMANN);
        let r = brent(
            |t| eps * sigma * t.powi(4) - q,
            100.0,
            5000.0,
            Tolerance::default(),
        )
        .unwrap();
        let exact = (q / (eps * sigma)).powf(0.25);
        assert!((r / exact - 1.0).abs() < 1e-14, "{r} vs {exact}");
    }

    #[test]
    fn typed_errors_not_hangs() {
        assert!(matches!(
            brent(|x| x * x + 1.0, -1.0, 1.0, Tolerance::default()),
            Err(RootError::NotBracketed { .. })
        ));
        assert!(matches!(
            brent(
                |x| if x > 0.5 { f64::NAN } else { x - 0.7 },
                0.0,
                1.0,
                Tolerance::default()
            ),
            Err(RootError::NotFinite { .. })
        ));
        let few = Tolerance {
            max_iterations: 3,
            ..Tolerance::default()
        };
        assert!(matches!(
            brent(|x| x.powi(3) - 0.1, 0.0, 10.0, few),
            Err(RootError::NoConvergence { .. })
        ));
    }

    /// The same iterates as an independent implementation of Brent's
    /// algorithm: SciPy's `brentq` (SciPy 1.17.1, `scipy/optimize/Zeros/brentq.c`,
    /// C. Harris), which takes the same interpolation-or-bisection decisions
    /// (Brent 1973, ch. 4: an interpolated step must fall within ¾ of the
    /// bracket and be under half the step before last). Its stopping rule
    /// `|bracket|/2 < (xtol + rtol·|x|)/2` is ours with abs = xtol and
    /// rel = rtol/4. Reference values from
    /// `brentq(f, a, b, xtol=1e-12, rtol=16*eps, full_output=True)`: the root
    /// and `function_calls` (our count includes the two end points, as
    /// SciPy's does). Each point evaluated also lies in the starting bracket.
    #[test]
    fn same_evaluations_as_scipy_brentq() {
        fn signed_pow(x: f64, k: f64) -> f64 {
            x.abs().powf(k).copysign(x)
        }
        type F = fn(f64) -> f64;
        let cases: [(&str, F, f64, f64, f64, usize); 6] = [
            (
                "x^8",
                |x| signed_pow(x, 8.0) - 0.37,
                0.0,
                5.0,
                0.8831311742799497,
                15,
            ),
            (
                "x^0.25",
                |x| signed_pow(x, 0.25) - 0.37,
                -0.9,
                10.0,
                0.01874161,
                17,
            ),
            ("x^0.5", |x| signed_pow(x, 0.5) - 0.37, -1.0, 3.0, 0.1369, 9),
            (
                "tanh",
                |x| (1.25 * (x - 0.3)).tanh() + 0.1,
                -0.9,
                10.0,
                0.21973172181513645,
                11,
            ),
            ("exp", |x| x.exp() - 1.0e4, 0.0, 20.0, 9.21034037197618, 14),
            (
                "1/x",
                |x| 1.0 / x - 3.0,
                0.01,
                100.0,
                0.33333333333333237,
                18,
            ),
        ];
        let tol = Tolerance {
            abs: 1e-12,
            rel: 4.0 * f64::EPSILON,
            max_iterations: 200,
        };
        for (name, f, a, b, root, calls) in cases {
            let mut seen = Vec::new();
            let r = brent(
                |x| {
                    seen.push(x);
                    f(x)
                },
                a,
                b,
                tol,
            )
            .unwrap();
            assert!((r - root).abs() <= 2e-12, "{name}: {r} vs SciPy {root}");
            assert_eq!(seen.len(), calls, "{name}: evaluations vs SciPy's");
            assert!(
                seen.iter().all(|&x| (a..=b).contains(&x)),
                "{name}: {seen:?}"
            );
        }
    }
}
