//! Where the legend goes: in a corner of the plot area that provably holds no
//! data — no drawn segment of any curve, no reference line and no filled box
//! (a bar) meets the legend's box (tested segment by segment and box by box,
//! not sampled) — else outside the plot area, on the right (ggplot2's
//! default). matplotlib's `loc="best"` minimises overlap instead; here any
//! overlap disqualifies a corner (figures.md, "Legends and labels").

/// An axis-aligned rectangle in SVG pixels (y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
}

impl Rect {
    fn right(&self) -> f64 {
        self.x + self.w
    }
    fn bottom(&self) -> f64 {
        self.y + self.h
    }
    /// Whether the two boxes share an area (touching edges do not count).
    pub fn meets(&self, o: &Rect) -> bool {
        self.x < o.right() && o.x < self.right() && self.y < o.bottom() && o.y < self.bottom()
    }
    fn grow(&self, d: f64) -> Rect {
        Rect {
            x: self.x - d,
            y: self.y - d,
            w: self.w + 2.0 * d,
            h: self.h + 2.0 * d,
        }
    }
}

/// Where a legend of a given size was put.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Placement {
    /// Inside the plot area, at this box.
    Inside(Rect),
    /// Outside the plot area: the plot must leave room on the right.
    Outside,
}

/// Inset of a corner legend from the plot frame, px.
const INSET: f64 = 8.0;
/// Clearance kept between the legend box and any data, px.
const CLEARANCE: f64 = 3.0;

/// Whether segment a–b meets rectangle `r` (Liang–Barsky clipping).
pub fn segment_hits(a: (f64, f64), b: (f64, f64), r: &Rect) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.x),
        (dx, r.right() - a.0),
        (-dy, a.1 - r.y),
        (dy, r.bottom() - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

/// Place a `w`×`h` legend in `plot`, given every drawn polyline (in pixels;
/// a one-point polyline is a marker). Corners are tried upper right, upper
/// left, lower right, lower left.
pub fn place(w: f64, h: f64, plot: &Rect, polylines: &[Vec<(f64, f64)>]) -> Placement {
    place_clear(w, h, plot, polylines, &[])
}

/// [`place`], also keeping clear of filled `boxes` (bars, in pixels): a bar's
/// outline alone would let a legend sit inside a tall bar unnoticed.
pub fn place_clear(
    w: f64,
    h: f64,
    plot: &Rect,
    polylines: &[Vec<(f64, f64)>],
    boxes: &[Rect],
) -> Placement {
    if w + 2.0 * INSET > plot.w || h + 2.0 * INSET > plot.h {
        return Placement::Outside;
    }
    let (l, r) = (plot.x + INSET, plot.right() - INSET - w);
    let (t, b) = (plot.y + INSET, plot.bottom() - INSET - h);
    for (x, y) in [(r, t), (l, t), (r, b), (l, b)] {
        let rect = Rect { x, y, w, h };
        let zone = rect.grow(CLEARANCE);
        let free = polylines.iter().all(|line| match line.as_slice() {
            [p] => !segment_hits(*p, *p, &zone),
            pts => pts.windows(2).all(|s| !segment_hits(s[0], s[1], &zone)),
        }) && boxes.iter().all(|b| !b.meets(&zone));
        if free {
            return Placement::Inside(rect);
        }
    }
    Placement::Outside
}

#[cfg(test)]
mod tests {
    use super::*;

    const PLOT: Rect = Rect {
        x: 0.0,
        y: 0.0,
        w: 400.0,
        h: 300.0,
    };

    #[test]
    fn segments_and_rectangles() {
        let r = Rect {
            x: 10.0,
            y: 10.0,
            w: 10.0,
            h: 10.0,
        };
        assert!(segment_hits((0.0, 15.0), (30.0, 15.0), &r));
        assert!(!segment_hits((0.0, 0.0), (30.0, 5.0), &r));
        // A diagonal passing the corner outside.
        assert!(!segment_hits((0.0, 9.0), (9.0, 0.0), &r));
        assert!(segment_hits((15.0, 15.0), (15.0, 15.0), &r));
    }

    #[test]
    fn a_corner_with_data_is_never_chosen() {
        // A rising line from lower left to upper right: both of those corners
        // hold data, the upper left is free.
        let line = vec![vec![(0.0, 300.0), (400.0, 0.0)]];
        match place(100.0, 60.0, &PLOT, &line) {
            Placement::Inside(r) => assert_eq!((r.x, r.y), (8.0, 8.0)),
            p => panic!("{p:?}"),
        }
        // Data along the top and the bottom everywhere: no corner is free.
        let lines = vec![
            vec![(0.0, 20.0), (400.0, 20.0)],
            vec![(0.0, 280.0), (400.0, 280.0)],
        ];
        assert_eq!(place(100.0, 60.0, &PLOT, &lines), Placement::Outside);
        // A single marker inside the upper-right box disqualifies it.
        let marker = vec![vec![(350.0, 30.0)], vec![(0.0, 150.0), (50.0, 150.0)]];
        match place(100.0, 60.0, &PLOT, &marker) {
            Placement::Inside(r) => assert_eq!((r.x, r.y), (8.0, 8.0)),
            p => panic!("{p:?}"),
        }
    }

    #[test]
    fn a_corner_over_a_bar_is_never_chosen() {
        // A tall bar in the upper right holds the legend's whole box inside
        // it: no outline crosses the box, the filled area does.
        let bar = Rect {
            x: 250.0,
            y: 0.0,
            w: 150.0,
            h: 300.0,
        };
        match place_clear(100.0, 60.0, &PLOT, &[], &[bar]) {
            Placement::Inside(r) => assert_eq!((r.x, r.y), (8.0, 8.0)),
            p => panic!("{p:?}"),
        }
        // Without the box the upper right would have been taken.
        match place(100.0, 60.0, &PLOT, &[]) {
            Placement::Inside(r) => assert_eq!((r.x, r.y), (292.0, 8.0)),
            p => panic!("{p:?}"),
        }
        let wide = Rect {
            w: 400.0,
            x: 0.0,
            ..bar
        };
        assert_eq!(
            place_clear(100.0, 60.0, &PLOT, &[], &[wide]),
            Placement::Outside
        );
    }

    #[test]
    fn too_big_goes_outside() {
        assert_eq!(place(500.0, 60.0, &PLOT, &[]), Placement::Outside);
    }
}
