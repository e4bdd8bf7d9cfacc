//! The difference panel of a changed chart: new − old along x, on an axis of
//! its own. Overlaid, a 0.1 % change of a curve moves it by under a pixel of
//! a 436 px plot; the panel's axis spans the differences alone, so the same
//! change fills it.
//!
//! The panel is data ([`ChartData`]), made here and drawn by
//! [`crate::report::charts::stacked`] beneath the overlay, on the overlay's x
//! axis.

use crate::report::charts::{ChartData, Curve};

/// The y title of an absolute panel (the chart's y unit is appended).
pub const ABSOLUTE: &str = "new − old";
/// The y title of a relative panel.
pub const RELATIVE: &str = "(new − old)/old [%]";

/// The difference panel of two versions of one chart, or None when no curve
/// can be compared.
///
/// * Curves are matched by label as stored in `chart-K.json` (before the
///   overlay's "new:"/"old:" prefixes): the k-th new curve of a label with
///   the k-th old curve of that label, so a chart whose legend names two
///   curves alike still pairs them in order. A curve on one side only has no
///   difference and is left out.
/// * The old curve is read at each new point's x: the points of a curve are
///   in x order (`charts::prepare` sorts them), and the old value is
///   interpolated linearly in the scales the overlay draws — the new chart's
///   (ln x on a log x axis, ln y on a log y axis) — so the old value is the
///   point of the old curve as drawn, under the new point. At an x where the
///   old curve has a point its value is taken as stored: unchanged points
///   give exactly 0, never the round-off of an interpolation.
/// * Only within a run of the old curve: in a gap ([`Curve::breaks`]: no
///   data, or a jump) the old curve is not known, and a new point there is
///   left out. Where two runs share an x (a jump between two points of one
///   x), the run nearer the new point's y is taken: the branch it lies on.
/// * With a log y axis the output spans decades and an absolute difference
///   would show only the largest values; the difference is then relative,
///   100 · (new − old)/|old| in %, and a point where the old value is 0 is
///   left out. The same when the y title names several different units
///   ("F [lbf], t [s]"): one axis cannot carry both, a percentage can.
/// * Else the difference is new − old, in the chart's y unit: the text in
///   brackets of its y title ("tip deflection [m]" → "new − old [m]"), none
///   when the title has none (a dimensionless quantity).
/// * The panel curve breaks where the new curve breaks, where the old value
///   comes from another run, and where points were left out, so no line is
///   drawn across what was not compared.
/// * A panel curve keeps the new curve's colour index and markers, and is
///   solid: the overlay draws every new curve solid (its dash marks the old
///   curve), and a panel curve stands for the new one.
/// * The x axis is the new chart's (title, scale, declared range, reference
///   lines); the y axis is linear (differences change sign) and fitted to
///   the data.
pub fn difference(old: &ChartData, new: &ChartData) -> Option<ChartData> {
    let (relative, y_label) = match (new.log_y, y_unit(&new.y_label)) {
        (true, _) | (_, Unit::Several) => (true, RELATIVE.to_string()),
        (false, Unit::None) => (false, ABSOLUTE.to_string()),
        (false, Unit::One(u)) => (false, format!("{ABSOLUTE} [{u}]")),
    };
    let scales = Scales {
        log_x: new.log_x,
        log_y: new.log_y,
        relative,
    };
    let mut taken = vec![false; old.curves.len()];
    let mut curves = Vec::new();
    for c in &new.curves {
        let Some(k) = (0..old.curves.len()).find(|&k| !taken[k] && old.curves[k].label == c.label)
        else {
            continue;
        };
        taken[k] = true;
        let d = curve_difference(&old.curves[k], c, scales);
        if !d.points.is_empty() {
            curves.push(d);
        }
    }
    if curves.is_empty() {
        return None;
    }
    Some(ChartData {
        title: new.title.clone(),
        x_label: new.x_label.clone(),
        y_label,
        log_x: new.log_x,
        log_y: false,
        x_range: new.x_range,
        y_range: None,
        x_marks: new.x_marks.clone(),
        curves,
        legend: Vec::new(),
        columns: Vec::new(),
        marks: Vec::new(),
    })
}

/// The units named in a y title.
#[derive(Debug, PartialEq)]
enum Unit {
    None,
    One(String),
    Several,
}

/// The bracketed units of a y title: `charts::prepare` writes a column's
/// title as `name [unit]` and joins several with ", " (each with its unit).
fn y_unit(title: &str) -> Unit {
    let mut units: Vec<&str> = Vec::new();
    let mut rest = title;
    while let Some(i) = rest.find('[') {
        let Some(j) = rest[i..].find(']') else { break };
        let u = rest[i + 1..i + j].trim();
        if !units.contains(&u) {
            units.push(u);
        }
        rest = &rest[i + j + 1..];
    }
    match units.as_slice() {
        [] => Unit::None,
        [u] => Unit::One(u.to_string()),
        _ => Unit::Several,
    }
}

/// How a chart's curves are compared (see [`difference`]).
#[derive(Debug, Clone, Copy)]
struct Scales {
    log_x: bool,
    log_y: bool,
    relative: bool,
}

fn curve_difference(old: &Curve, new: &Curve, s: Scales) -> Curve {
    let old_runs = old.runs();
    let mut points = Vec::new();
    let mut breaks = Vec::new();
    // (new run, old run) of the last point kept, and whether a point was left
    // out since.
    let mut last = None;
    let mut left_out = false;
    for (r, run) in new.runs().into_iter().enumerate() {
        for &(x, y) in run {
            let at = old_at(&old_runs, x, y, s).and_then(|(k, o)| Some((k, compare(y, o, s)?)));
            let Some((k, d)) = at else {
                left_out = true;
                continue;
            };
            if !points.is_empty() && (left_out || last != Some((r, k))) {
                breaks.push(points.len());
            }
            (last, left_out) = (Some((r, k)), false);
            points.push((x, d));
        }
    }
    Curve {
        label: new.label.clone(),
        colour: new.colour,
        dashed: false,
        points,
        breaks,
        markers: new.markers,
    }
}

/// The old value at `x` and the index of its run: of the runs whose x range
/// holds `x`, the one nearest to `y`.
fn old_at(runs: &[&[(f64, f64)]], x: f64, y: f64, s: Scales) -> Option<(usize, f64)> {
    runs.iter()
        .enumerate()
        .filter_map(|(k, run)| Some((k, interpolate(run, x, s)?)))
        .min_by(|a, b| (a.1 - y).abs().total_cmp(&(b.1 - y).abs()))
}

/// A run (in x order) read at `x`, or None outside its x range.
fn interpolate(run: &[(f64, f64)], x: f64, s: Scales) -> Option<f64> {
    let (first, last) = (run.first()?, run.last()?);
    if !(first.0 <= x && x <= last.0) {
        return None;
    }
    let j = run.partition_point(|p| p.0 < x);
    let b = run[j];
    if b.0 == x {
        return Some(b.1);
    }
    let a = run[j - 1];
    let sx = |v: f64| if s.log_x { v.ln() } else { v };
    let t = (sx(x) - sx(a.0)) / (sx(b.0) - sx(a.0));
    let v = if s.log_y && a.1 > 0.0 && b.1 > 0.0 {
        (a.1.ln() + t * (b.1.ln() - a.1.ln())).exp()
    } else {
        a.1 + t * (b.1 - a.1)
    };
    v.is_finite().then_some(v)
}

/// The difference of a new value from an old one.
fn compare(new: f64, old: f64, s: Scales) -> Option<f64> {
    let d = if s.relative {
        if old == 0.0 {
            return None;
        }
        100.0 * (new - old) / old.abs()
    } else {
        new - old
    };
    d.is_finite().then_some(d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::charts::Markers;

    fn curve(label: &str, colour: usize, points: &[(f64, f64)], breaks: &[usize]) -> Curve {
        Curve {
            label: label.into(),
            colour,
            dashed: false,
            points: points.to_vec(),
            breaks: breaks.to_vec(),
            markers: Markers::Spaced,
        }
    }

    fn chart(y_label: &str, log_x: bool, log_y: bool, curves: Vec<Curve>) -> ChartData {
        ChartData {
            title: "t".into(),
            x_label: "x [s]".into(),
            y_label: y_label.into(),
            log_x,
            log_y,
            x_range: None,
            y_range: None,
            x_marks: vec![],
            curves,
            legend: vec![],
            columns: vec![],
            marks: vec![],
        }
    }

    fn assert_points(got: &[(f64, f64)], want: &[(f64, f64)]) {
        assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
        for (g, w) in got.iter().zip(want) {
            assert!(
                (g.0 - w.0).abs() < 1e-12 && (g.1 - w.1).abs() < 1e-12,
                "{got:?} vs {want:?}"
            );
        }
    }

    #[test]
    fn a_refined_grid_is_compared_with_the_old_chords() {
        // Old y = x² on x = 0…4, new y = x² on x = 0, 0.5, …, 4. At the old
        // points the difference is 0; halfway, the chord of the old curve
        // gives (k² + (k+1)²)/2 = k² + k + 0.5 and the new curve
        // (k + 0.5)² = k² + k + 0.25: −0.25.
        let sq = |x: f64| (x, x * x);
        let old = chart(
            "tip deflection [m]",
            false,
            false,
            vec![curve(
                "a",
                2,
                &(0..5).map(|k| sq(k as f64)).collect::<Vec<_>>(),
                &[],
            )],
        );
        let mut fine = curve(
            "a",
            2,
            &(0..9).map(|k| sq(0.5 * k as f64)).collect::<Vec<_>>(),
            &[],
        );
        fine.dashed = true;
        let new = chart("tip deflection [m]", false, false, vec![fine]);
        let d = difference(&old, &new).unwrap();
        assert_eq!(d.y_label, "new − old [m]");
        assert_eq!(d.x_label, "x [s]");
        assert!(!d.log_y);
        let c = &d.curves[0];
        assert_points(
            &c.points,
            &[
                (0.0, 0.0),
                (0.5, -0.25),
                (1.0, 0.0),
                (1.5, -0.25),
                (2.0, 0.0),
                (2.5, -0.25),
                (3.0, 0.0),
                (3.5, -0.25),
                (4.0, 0.0),
            ],
        );
        // Unchanged points are exactly zero (no interpolation round-off).
        assert!(c.points.iter().step_by(2).all(|p| p.1 == 0.0));
        assert!(c.breaks.is_empty());
        // The overlay's new curve: its colour, solid.
        assert_eq!((c.colour, c.dashed, c.label.as_str()), (2, false, "a"));
    }

    #[test]
    fn log_x_interpolates_in_ln_x() {
        // Old y = log10 x through (1, 0) and (100, 2): straight on a log x
        // axis, where x = 10 lies halfway (y = 1). Linear in x, 10 would be
        // 9/99 of the way (y = 0.18).
        let old = chart(
            "y",
            true,
            false,
            vec![curve("a", 0, &[(1.0, 0.0), (100.0, 2.0)], &[])],
        );
        let new = chart(
            "y",
            true,
            false,
            vec![curve(
                "a",
                0,
                &[(1.0, 0.25), (10.0, 1.5), (1000.0, 3.0)],
                &[],
            )],
        );
        let d = difference(&old, &new).unwrap();
        // No unit in the title: a dimensionless quantity.
        assert_eq!(d.y_label, "new − old");
        assert!(d.log_x);
        // x = 1000 is beyond the old curve: left out.
        assert_points(&d.curves[0].points, &[(1.0, 0.25), (10.0, 0.5)]);
    }

    #[test]
    fn log_y_gives_relative_differences_read_in_ln_y() {
        // Old through (0, 1) and (2, 100) on a log y axis: at x = 1 the drawn
        // segment is at 10 (geometric mean); new 11 is +10 %. Linear in y it
        // would be 50.5 (−78 %). At x = 2 new 90 against 100: −10 %.
        let old = chart(
            "c_f",
            false,
            true,
            vec![curve("a", 1, &[(0.0, 1.0), (2.0, 100.0)], &[])],
        );
        let new = chart(
            "c_f",
            false,
            true,
            vec![curve("a", 1, &[(1.0, 11.0), (2.0, 90.0)], &[])],
        );
        let d = difference(&old, &new).unwrap();
        assert_eq!(d.y_label, "(new − old)/old [%]");
        assert!(!d.log_y);
        assert_points(&d.curves[0].points, &[(1.0, 10.0), (2.0, -10.0)]);
    }

    #[test]
    fn several_units_give_relative_differences_without_zero_olds() {
        // Two columns of different units on one axis: relative. Old 0 at
        // x = 0 has no relative difference; the curve restarts after it.
        let old = chart(
            "F [lbf], t [s]",
            false,
            false,
            vec![curve("a", 0, &[(0.0, 2.0), (1.0, 0.0), (2.0, -4.0)], &[])],
        );
        let new = chart(
            "F [lbf], t [s]",
            false,
            false,
            vec![curve(
                "a",
                0,
                &[(0.0, 3.0), (1.0, 1.0), (1.5, -1.0), (2.0, -5.0)],
                &[],
            )],
        );
        let d = difference(&old, &new).unwrap();
        assert_eq!(d.y_label, RELATIVE);
        // x = 1.5: old −2 (halfway from 0 to −4), new −1: +50 % of |old|.
        assert_points(
            &d.curves[0].points,
            &[(0.0, 50.0), (1.5, 50.0), (2.0, -25.0)],
        );
        assert_eq!(d.curves[0].breaks, [1]);
    }

    #[test]
    fn no_interpolation_across_a_break() {
        // Old runs (0, 0)–(1, 1) and (2, 2)–(3, 3): between x = 1 and 2 the
        // old curve is unknown. Across the gap, x = 1.5 would read 1.5.
        let old = chart(
            "y [K]",
            false,
            false,
            vec![curve(
                "a",
                0,
                &[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (3.0, 3.0)],
                &[2],
            )],
        );
        let new = chart(
            "y [K]",
            false,
            false,
            vec![curve(
                "a",
                0,
                &[(0.5, 1.5), (0.8, 1.8), (1.5, 2.5), (2.5, 3.5)],
                &[],
            )],
        );
        let d = difference(&old, &new).unwrap();
        assert_eq!(d.y_label, "new − old [K]");
        assert_points(&d.curves[0].points, &[(0.5, 1.0), (0.8, 1.0), (2.5, 1.0)]);
        // No line from the first run's difference to the second's.
        assert_eq!(d.curves[0].breaks, [2]);
    }

    #[test]
    fn new_breaks_are_kept_and_a_jump_at_one_x_reads_its_own_branch() {
        // Old jumps at x = 1 from 0 to 10 (two points at x = 1, two runs);
        // new is 0.5 above each branch, with its own break at the jump.
        let old = chart(
            "y",
            false,
            false,
            vec![curve(
                "a",
                0,
                &[(0.0, 0.0), (1.0, 0.0), (1.0, 10.0), (2.0, 10.0)],
                &[2],
            )],
        );
        let new = chart(
            "y",
            false,
            false,
            vec![curve(
                "a",
                0,
                &[(0.5, 0.5), (1.0, 0.5), (1.0, 10.5), (1.5, 10.5)],
                &[2],
            )],
        );
        let d = difference(&old, &new).unwrap();
        assert_points(
            &d.curves[0].points,
            &[(0.5, 0.5), (1.0, 0.5), (1.0, 0.5), (1.5, 0.5)],
        );
        assert_eq!(d.curves[0].breaks, [2]);
        // A break of the new curve alone (the old one is whole) is kept.
        let whole = chart(
            "y",
            false,
            false,
            vec![curve("a", 0, &[(0.0, 0.0), (3.0, 3.0)], &[])],
        );
        let broken = chart(
            "y",
            false,
            false,
            vec![curve(
                "a",
                0,
                &[(0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, 4.0)],
                &[2],
            )],
        );
        let d = difference(&whole, &broken).unwrap();
        assert_eq!(d.curves[0].points.len(), 4);
        assert_eq!(d.curves[0].breaks, [2]);
    }

    #[test]
    fn curves_on_one_side_only_are_left_out() {
        let pts = [(0.0, 1.0), (1.0, 2.0)];
        let old = chart(
            "y [m]",
            false,
            false,
            vec![curve("a", 0, &pts, &[]), curve("gone", 1, &pts, &[])],
        );
        let new = chart(
            "y [m]",
            false,
            false,
            vec![
                curve("added", 0, &pts, &[]),
                curve("a", 3, &[(0.0, 1.5), (1.0, 2.0)], &[]),
            ],
        );
        let d = difference(&old, &new).unwrap();
        assert_eq!(d.curves.len(), 1);
        assert_eq!((d.curves[0].label.as_str(), d.curves[0].colour), ("a", 3));
        assert_points(&d.curves[0].points, &[(0.0, 0.5), (1.0, 0.0)]);
        // Nothing in common: no panel. Nor when x ranges do not meet.
        let other = chart("y [m]", false, false, vec![curve("b", 0, &pts, &[])]);
        assert!(difference(&other, &new).is_none());
        let apart = chart(
            "y [m]",
            false,
            false,
            vec![curve("a", 0, &[(5.0, 1.0), (6.0, 1.0)], &[])],
        );
        assert!(difference(&apart, &new).is_none());
    }

    #[test]
    fn curves_of_one_label_pair_in_order() {
        let old = chart(
            "y",
            false,
            false,
            vec![
                curve("same", 0, &[(0.0, 1.0), (1.0, 1.0)], &[]),
                curve("same", 1, &[(0.0, 5.0), (1.0, 5.0)], &[]),
            ],
        );
        let new = chart(
            "y",
            false,
            false,
            vec![
                curve("same", 0, &[(0.0, 2.0), (1.0, 2.0)], &[]),
                curve("same", 1, &[(0.0, 7.0), (1.0, 7.0)], &[]),
            ],
        );
        let d = difference(&old, &new).unwrap();
        assert_points(&d.curves[0].points, &[(0.0, 1.0), (1.0, 1.0)]);
        assert_points(&d.curves[1].points, &[(0.0, 2.0), (1.0, 2.0)]);
    }

    #[test]
    fn units_from_y_titles() {
        assert_eq!(y_unit("tip deflection [m]"), Unit::One("m".into()));
        assert_eq!(
            y_unit("F_riser [lbf], F_design [lbf]"),
            Unit::One("lbf".into())
        );
        assert_eq!(
            y_unit("heat flux q_w [W/m^{2}]"),
            Unit::One("W/m^{2}".into())
        );
        assert_eq!(y_unit("(T_1 − T_{1,fv})/T_{1,fv}"), Unit::None);
        assert_eq!(y_unit("F [lbf], t [s]"), Unit::Several);
    }
}
