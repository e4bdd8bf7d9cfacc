//! Tick positions and tick labels of one axis.
//!
//! * Linear axes: nice 1-2-2.5-5 steps, as matplotlib's `MaxNLocator` with
//!   `steps=[1, 2, 2.5, 5, 10]` (its `AutoLocator`): the largest step that
//!   still puts at least `min` ticks inside the axis range.
//! * Log axes, as matplotlib's `LogLocator` with `subs`: decades when they
//!   alone give `min` ticks; otherwise the subs 1, 2, 5 (then 1, 2, 3, 5, then
//!   1…9) of each decade; an axis narrower than that gets linear ticks.
//!
//! Labels ([`super::format`]) use one format per axis.

/// Where the ticks of one axis go (in data units, inside the axis range).
#[derive(Debug, Clone, PartialEq)]
pub struct Ticks {
    pub values: Vec<f64>,
    /// The linear step (for the label format); `None` on a log-spaced axis.
    pub step: Option<f64>,
}

/// The nice steps of one decade, larger first (1-2-5).
const STEPS: [f64; 3] = [5.0, 2.0, 1.0];

/// Values within this fraction of a step of zero are zero (round-off of
/// `k · step`, e.g. −5.6e-17 for 0.1 · 3 − 0.3).
const ZERO_SNAP: f64 = 1e-9;

/// The nice steps from the smallest ≥ 10·`raw` down to `raw` / 100.
fn steps_from(raw: f64) -> impl Iterator<Item = f64> {
    let e = raw.log10().floor() as i32;
    (e - 2..=e + 1).rev().flat_map(|k| {
        let scale = 10f64.powi(k);
        STEPS.iter().map(move |m| m * scale)
    })
}

/// The multiples of `step` in `[lo, hi]`, snapped so that round-off near zero
/// is exactly zero.
fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    if last < first || last - first > 1000 {
        return Vec::new();
    }
    (first..=last)
        .map(|k| {
            let v = k as f64 * step;
            if v.abs() < ZERO_SNAP * step { 0.0 } else { v }
        })
        .collect()
}

/// Linear ticks: the largest nice step giving at least `min + 1` ticks in
/// `[lo, hi]` (one more than the minimum reads better), else at least `min`,
/// never more than `max`.
pub fn linear(lo: f64, hi: f64, min: usize, max: usize) -> Ticks {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) {
        return Ticks {
            values: vec![lo],
            step: None,
        };
    }
    let raw = (hi - lo) / max.max(2) as f64;
    let candidates: Vec<(f64, Vec<f64>)> = steps_from(raw)
        .map(|step| (step, multiples(lo, hi, step)))
        .filter(|(_, v)| v.len() <= max)
        .collect();
    let pick = |n: usize| candidates.iter().find(|(_, v)| v.len() >= n).cloned();
    let (step, values) = pick((min + 1).min(max))
        .or_else(|| pick(min))
        .or_else(|| candidates.last().cloned())
        .unwrap_or((hi - lo, vec![lo, hi]));
    Ticks {
        values,
        step: Some(step),
    }
}

/// Subdivisions of a decade tried in turn on a log axis spanning too few
/// decades.
const SUBS: [&[f64]; 3] = [
    &[1.0, 2.0, 5.0],
    &[1.0, 2.0, 3.0, 5.0],
    &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
];

/// How far (as a factor) a log axis may be widened to end on a tick.
const MAX_WIDEN: f64 = 1.5;

/// Log ticks in `[lo, hi]` (both > 0): at least `min` of them.
pub fn log(lo: f64, hi: f64, min: usize, max: usize) -> Ticks {
    log_widened(lo, hi, min, max, false).2
}

/// Log ticks as [`log`], but an axis that would otherwise need the crowded
/// 1…9 subdivision may be widened by up to [`MAX_WIDEN`] at either end to the
/// next 1-2-5 or 1-2-3-5 tick: (new lo, new hi, ticks).
pub fn log_widened(lo: f64, hi: f64, min: usize, max: usize, widen: bool) -> (f64, f64, Ticks) {
    if !(lo > 0.0 && hi > lo && lo.is_finite() && hi.is_finite()) {
        return (lo, hi, linear(lo, hi, min, max));
    }
    let (d0, d1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let inside = |v: f64, lo: f64, hi: f64| v >= lo * (1.0 - 1e-12) && v <= hi * (1.0 + 1e-12);
    let decades: Vec<f64> = (d0..=d1)
        .map(|k| 10f64.powi(k))
        .filter(|&v| inside(v, lo, hi))
        .collect();
    if decades.len() >= min {
        // Many decades: every n-th, so labels do not crowd.
        let stride = decades.len().div_ceil(max.max(1));
        let values = decades.iter().copied().step_by(stride.max(1)).collect();
        return (lo, hi, Ticks { values, step: None });
    }
    for (k, subs) in SUBS.iter().enumerate() {
        let grid: Vec<f64> = (d0 - 1..=d1 + 1)
            .flat_map(|d| subs.iter().map(move |s| s * 10f64.powi(d)))
            .collect();
        let ends = if widen && k + 1 < SUBS.len() {
            let below = grid
                .iter()
                .rev()
                .copied()
                .find(|&g| g <= lo)
                .filter(|&g| lo / g <= MAX_WIDEN);
            let above = grid
                .iter()
                .copied()
                .find(|&g| g >= hi)
                .filter(|&g| g / hi <= MAX_WIDEN);
            vec![(lo, hi), (below.unwrap_or(lo), above.unwrap_or(hi))]
        } else {
            vec![(lo, hi)]
        };
        for (a, b) in ends {
            let values: Vec<f64> = grid.iter().copied().filter(|&v| inside(v, a, b)).collect();
            if values.len() >= min && values.len() <= max {
                return (a, b, Ticks { values, step: None });
            }
        }
    }
    (lo, hi, linear(lo, hi, min, max))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-12 * y.abs().max(1e-300))
    }

    #[test]
    fn small_values_get_nice_steps_and_enough_ticks() {
        // heating_methods' St: one label for 3e-4 … 2e-3 before.
        let t = linear(3e-4, 2e-3, 4, 8);
        assert!(close(&t.values, &[5e-4, 1e-3, 1.5e-3, 2e-3]), "{t:?}");
        let t = linear(3e-4, 2e-3, 4, 10);
        assert!(
            close(
                &t.values,
                &[4e-4, 6e-4, 8e-4, 1e-3, 1.2e-3, 1.4e-3, 1.6e-3, 1.8e-3, 2e-3]
            ),
            "{t:?}"
        );
    }

    #[test]
    fn zero_to_1e5() {
        let t = linear(0.0, 1e5, 4, 8);
        assert!(close(&t.values, &[0.0, 2e4, 4e4, 6e4, 8e4, 1e5]), "{t:?}");
    }

    #[test]
    fn values_around_zero_snap_to_zero() {
        let t = linear(-0.3, 0.3, 4, 8);
        assert!(t.values.contains(&0.0), "{t:?}");
        assert!(
            t.values.iter().all(|v| *v == 0.0 || v.abs() > 1e-3),
            "{t:?}"
        );
        // A range that straddles zero with round-off-sized data ticks at 0.
        let t = linear(-1.2e-16, 1.0, 4, 8);
        assert_eq!(t.values[0], 0.0);
    }

    #[test]
    fn negative_ranges() {
        let t = linear(-7.3, -2.1, 4, 8);
        assert!(close(&t.values, &[-7.0, -6.0, -5.0, -4.0, -3.0]), "{t:?}");
    }

    #[test]
    fn one_decade_log_axis_labels_subs() {
        // q_w of the radiation-equilibrium chart: inside one decade.
        let t = log(1.3e4, 9.0e4, 4, 10);
        assert!(
            close(&t.values, &[2e4, 3e4, 4e4, 5e4, 6e4, 7e4, 8e4, 9e4]),
            "{t:?}"
        );
        let t = log(1.5e4, 9.0e4, 3, 10);
        assert!(close(&t.values, &[2e4, 3e4, 5e4]), "{t:?}");
        // Many decades: decades only.
        let t = log(1e5, 1e9, 4, 10);
        assert!(close(&t.values, &[1e5, 1e6, 1e7, 1e8, 1e9]), "{t:?}");
    }

    #[test]
    fn narrow_log_axes_widen_to_a_tick_instead_of_crowding() {
        // heating_methods' St: 3.1e-4 … 2.2e-3.
        let (lo, hi, t) = log_widened(3.1e-4, 2.2e-3, 4, 8, true);
        assert!(close(&t.values, &[3e-4, 5e-4, 1e-3, 2e-3, 3e-3]), "{t:?}");
        assert!(close(&[lo, hi], &[3e-4, 3e-3]), "{lo} {hi}");
        // Not allowed to widen: the 1…9 subdivision.
        let (lo, _, t) = log_widened(3.1e-4, 2.2e-3, 4, 8, false);
        assert_eq!(lo, 3.1e-4);
        assert_eq!(t.values.len(), 8, "{t:?}");
    }

    #[test]
    fn x_axis_needs_only_three() {
        let t = log(0.02, 5.0, 3, 8);
        assert!(
            close(&t.values, &[0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0]),
            "{t:?}"
        );
    }
}
