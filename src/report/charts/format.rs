//! Tick labels: one number format per axis, round-off shown as 0, and a
//! ×10ⁿ factor (moved into the axis title) for very large or small values.
//! Labels are [`super::text`] markup (`10^{5}`).

use super::ticks::Ticks;

/// The labels of one axis and the power of ten factored out of them.
#[derive(Debug, Clone, PartialEq)]
pub struct Labels {
    pub labels: Vec<String>,
    /// Labels show value / 10ⁿ; the axis title says `×10ⁿ`.
    pub factor: Option<i32>,
}

/// Largest magnitude shown without a factor: "100000" would be six digits.
const MAX_PLAIN: f64 = 1e5;
/// Smallest non-zero magnitude shown without a factor.
const MIN_PLAIN: f64 = 1e-2;

/// Labels for linear or log ticks.
pub fn labels(t: &Ticks, log: bool) -> Labels {
    match t.step {
        Some(step) => linear(&t.values, step),
        None if log => log_labels(&t.values),
        None => linear(&t.values, 1.0),
    }
}

/// `−` (U+2212) instead of a hyphen, as typeset.
fn minus(s: String) -> String {
    if let Some(rest) = s.strip_prefix('-') {
        format!("−{rest}")
    } else {
        s
    }
}

fn linear(values: &[f64], step: f64) -> Labels {
    let max = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let factor = (max >= MAX_PLAIN || (max > 0.0 && max < MIN_PLAIN))
        .then(|| 3 * (max.log10() / 3.0).floor() as i32);
    let scale = factor.map_or(1.0, |n| 10f64.powi(n));
    let shown_step = step / scale;
    let decimals = (-(shown_step.log10() + 1e-9).floor()).max(0.0) as usize;
    let labels = values
        .iter()
        .map(|v| {
            let x = v / scale;
            // Round-off near zero prints as 0, never −0.0 or 5.6e-17.
            let x = if x.abs() < 1e-9 * shown_step { 0.0 } else { x };
            minus(format!("{x:.decimals$}"))
        })
        .collect();
    Labels { labels, factor }
}

fn log_labels(values: &[f64]) -> Labels {
    let plain = values.iter().all(|v| (1e-3..MAX_PLAIN).contains(&v.abs()));
    let decades_only = values.iter().all(|&v| mantissa(v).1 == 1);
    // Subdivided decades of very large or small values: plain numbers
    // (0.4, 0.5, … 2) with the power of ten in the axis title, which reads
    // better than a column of 4×10⁻⁴, 5×10⁻⁴ ….
    let factor = (!plain && !decades_only).then(|| {
        let max = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        3 * (max.log10() / 3.0).floor() as i32
    });
    let labels = values
        .iter()
        .map(|&v| {
            let (k, m) = mantissa(v);
            match factor {
                _ if plain => fixed(v, k),
                Some(f) => fixed(v / 10f64.powi(f), k - f),
                None if m == 1 => minus_exp(k),
                None => format!("{m}×{}", minus_exp(k)),
            }
        })
        .collect();
    Labels { labels, factor }
}

/// (k, m) with v ≈ m·10ᵏ, m a whole number 1…9.
fn mantissa(v: f64) -> (i32, i64) {
    let k = (v.log10() + 1e-9).floor() as i32;
    (k, (v / 10f64.powi(k)).round() as i64)
}

/// `v` ≈ m·10ᵏ printed with just the decimals it needs.
fn fixed(v: f64, k: i32) -> String {
    let decimals = (-k).max(0) as usize;
    format!("{v:.decimals$}")
}

/// `10^{k}` with a typographic minus.
fn minus_exp(k: i32) -> String {
    format!("10^{{{}}}", minus(k.to_string()))
}

/// `10ⁿ` as markup.
pub fn power(n: i32) -> String {
    minus_exp(n)
}

/// The `×10ⁿ` note for an axis title.
pub fn factor_note(n: i32) -> String {
    format!("×{}", minus_exp(n))
}

#[cfg(test)]
mod tests {
    use super::super::ticks;
    use super::*;

    #[test]
    fn one_format_per_axis_and_factor() {
        let t = ticks::linear(3e-4, 2e-3, 4, 8);
        let l = labels(&t, false);
        assert_eq!(l.labels, ["0.5", "1.0", "1.5", "2.0"]);
        assert_eq!(l.factor, Some(-3));
        let l = labels(&ticks::linear(0.0, 1e5, 4, 8), false);
        assert_eq!(l.labels, ["0", "20", "40", "60", "80", "100"]);
        assert_eq!(l.factor, Some(3));
        let l = labels(&ticks::linear(0.0, 80_000.0, 4, 8), false);
        assert_eq!(l.labels, ["0", "20000", "40000", "60000", "80000"]);
        assert_eq!(l.factor, None);
    }

    #[test]
    fn round_off_is_zero_and_minus_is_typeset() {
        let l = linear(&[-0.2, -5.551115123125783e-17, 0.2], 0.2);
        assert_eq!(l.labels, ["−0.2", "0.0", "0.2"]);
        assert_eq!(l.factor, None);
    }

    #[test]
    fn log_labels_are_plain_or_powers_of_ten() {
        let l = labels(&ticks::log(0.02, 5.0, 3, 8), true);
        assert_eq!(
            l.labels,
            ["0.02", "0.05", "0.1", "0.2", "0.5", "1", "2", "5"]
        );
        let l = labels(&ticks::log(1e5, 1e9, 4, 10), true);
        assert_eq!(l.labels[0], "10^{5}");
        assert_eq!(l.labels[4], "10^{9}");
        let l = log_labels(&[2e-4, 5e-4, 1e-3, 2e-3]);
        assert_eq!(l.labels, ["0.2", "0.5", "1", "2"]);
        assert_eq!(l.factor, Some(-3));
        let l = log_labels(&[1e-6, 1e-5, 1e-4]);
        assert_eq!(l.labels, ["10^{−6}", "10^{−5}", "10^{−4}"]);
        assert_eq!(l.factor, None);
    }
}
