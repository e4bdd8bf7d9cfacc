//! A chart with a panel beneath it on the same x axis: in `casebook diff`,
//! the overlay of a chart's two versions over their difference.
//!
//! One SVG, two plot areas with the same left and right edges (one left
//! margin, wide enough for the wider y tick labels of the two; a legend
//! placed outside narrows both) and one x axis — the top's range, scale and
//! ticks — so a feature of the panel lies straight under its cause. The top
//! keeps its tick marks and grid but no x labels; the x labels and title go
//! under the panel. The top is drawn as [`super::render::render`] would draw
//! it, legend included; the panel has no legend (the top's explains the
//! colours: a panel curve is drawn in the style of the top's), and a thin
//! line at zero.

use super::ChartData;
use super::legend::Rect;
use super::render::{
    self, BOTTOM, CurveStyle, HEIGHT, Legend, WIDTH, bounds, clip_path, draw_data,
    draw_labels_and_legend, frame, layout, left_margin, short_axis, svg_open, x_ticks,
    x_ticks_labelled, x_title, y_axis, y_ticks, y_title,
};
use super::style::n;
use std::fmt::Write;

/// The panel's plot height as a share of the top's: about a third, tall
/// enough for 4 to 7 labelled ticks (25 px apart at least) while the top
/// keeps the size it has alone.
pub const PANEL_SHARE: f64 = 0.35;
/// Between the top plot and the panel: the top's tick marks and a margin
/// for the panel's highest tick label, px.
pub const PANEL_GAP: f64 = 18.0;
/// The zero line: darker than the grid (#e5e5e5), lighter than the frame.
const ZERO_COLOUR: &str = "#777";

/// Draw `top` with `panel` beneath it, sharing its x axis, as one SVG
/// document (820 px wide, taller than a chart alone by the panel).
pub fn render_stacked(top: &ChartData, panel: &ChartData) -> String {
    let y = y_axis(top);
    // Linear, through zero.
    let (lo, hi) = bounds(
        panel
            .curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.1))
            .chain(std::iter::once(0.0)),
        false,
    );
    let py = short_axis(lo, hi);
    let legend = Legend::of(top);
    let left = left_margin(y.widest_label().max(py.widest_label()));
    let lay = layout(top, &y, &legend, left, HEIGHT, BOTTOM);
    let plot = &lay.plot;
    let area = Rect {
        x: plot.x,
        y: plot.y + plot.h + PANEL_GAP,
        w: plot.w,
        h: PANEL_SHARE * plot.h,
    };
    let height = area.y + area.h + BOTTOM;
    let style = CurveStyle::of(top);

    let mut s = svg_open(&top.title, WIDTH, height);
    let _ = writeln!(
        s,
        "<defs>{}{}</defs>",
        clip_path("plot", plot),
        clip_path("panel", &area)
    );
    x_ticks_labelled(&mut s, &lay.x, plot, false);
    y_ticks(&mut s, &y, plot);
    s.push_str(&frame(plot));
    y_title(&mut s, &y, &top.y_label, plot);
    x_ticks(&mut s, &lay.x, &area);
    y_ticks(&mut s, &py, &area);
    s.push_str(&frame(&area));
    y_title(&mut s, &py, &panel.y_label, &area);
    x_title(&mut s, &lay.x, &top.x_label, &area, height - 14.0);
    s.push_str("<g clip-path=\"url(#plot)\">\n");
    draw_data(&mut s, top, &lay.x, &y, plot, style);
    s.push_str("</g>\n<g clip-path=\"url(#panel)\">\n");
    let zero = area.y + (1.0 - py.frac(0.0)) * area.h;
    let _ = writeln!(
        s,
        "<path class=\"data\" d=\"M{} {}H{}\" {}/>",
        n(area.x),
        n(zero),
        n(area.x + area.w),
        render::line_attrs(ZERO_COLOUR, None, 1.0)
    );
    draw_data(&mut s, panel, &lay.x, &py, &area, style);
    s.push_str("</g>\n");
    draw_labels_and_legend(&mut s, top, &lay, &legend, style);
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::charts::{Curve, Markers};

    fn line(colour: usize, dashed: bool, points: Vec<(f64, f64)>) -> Curve {
        Curve {
            label: format!("c{colour}{dashed}"),
            colour,
            dashed,
            points,
            breaks: vec![],
            markers: Markers::Spaced,
        }
    }

    fn chart(y_label: &str, curves: Vec<Curve>) -> ChartData {
        ChartData {
            title: "t".into(),
            x_label: "L [m]".into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            x_range: None,
            y_range: None,
            x_marks: vec![],
            curves,
            legend: vec![],
            columns: vec![],
            marks: vec![],
        }
    }

    /// The value of attribute `name` of an element.
    fn attr(el: &str, name: &str) -> f64 {
        let k = el.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
        el[k..k + el[k..].find('"').unwrap()].parse().unwrap()
    }

    /// (x, y, w, h) of each plot area, top first.
    fn areas(svg: &str) -> Vec<(f64, f64, f64, f64)> {
        svg.lines()
            .filter(|l| l.contains("class=\"plot-area\""))
            .map(|l| {
                (
                    attr(l, "x"),
                    attr(l, "y"),
                    attr(l, "width"),
                    attr(l, "height"),
                )
            })
            .collect()
    }

    /// The x of the vertical grid lines that start at the top edge `y0`.
    fn x_grid(svg: &str, y0: f64) -> Vec<String> {
        let edge = format!(" {}V", n(y0));
        svg.split("<path d=\"M")
            .skip(1)
            .filter_map(|p| {
                let head = &p[..p.find('"').unwrap()];
                head.contains(&edge)
                    .then(|| head[..head.find(' ').unwrap()].to_string())
            })
            .collect()
    }

    /// The tick labels (text elements) with their baseline at `y`.
    fn labels_at(svg: &str, y: f64) -> usize {
        svg.matches(&format!(" y=\"{}\" font-size=\"15\"", n(y)))
            .count()
    }

    fn rising(k: f64) -> Vec<(f64, f64)> {
        (0..=40).map(|i| (i as f64, k * (i * i) as f64)).collect()
    }

    #[test]
    fn the_panel_shares_the_x_axis_and_the_left_margin() {
        // Overlay-like top: a new (solid) and an old (dashed) curve, labels
        // of one digit; the panel's labels (−0.00025 …) are much wider.
        let top = chart(
            "tip deflection [m]",
            vec![line(0, false, rising(1e-3)), line(0, true, rising(1.01e-3))],
        );
        let panel = chart(
            "new − old [m]",
            vec![line(
                0,
                false,
                (0..=40)
                    .map(|i| (i as f64, -2.5e-4 * i as f64 / 40.0))
                    .collect(),
            )],
        );
        let svg = render_stacked(&top, &panel);
        let a = areas(&svg);
        assert_eq!(a.len(), 2, "{svg}");
        let (t, p) = (a[0], a[1]);
        // One left edge, one right edge.
        assert_eq!((t.0, t.2), (p.0, p.2));
        // The panel below the top, about a third of its height.
        assert!(p.1 > t.1 + t.3 && p.1 - (t.1 + t.3) < 30.0, "{a:?}");
        assert!((0.3..=0.4).contains(&(p.3 / t.3)), "{a:?}");
        // The left margin is the panel's (its labels are wider): more than
        // the top's alone.
        let alone = areas(&render::render(&top))[0];
        assert!(t.0 > alone.0, "{} vs {}", t.0, alone.0);
        // The same x ticks at the same pixels.
        let (gt, gp) = (x_grid(&svg, t.1), x_grid(&svg, p.1));
        assert!(gt.len() >= 3, "{svg}");
        assert_eq!(gt, gp);
        // x tick labels under the panel only; ≥ 4 y ticks in each plot.
        let under = |y: f64, h: f64| y + h + 5.0 + 4.0 + 15.0 * 0.8;
        assert_eq!(labels_at(&svg, under(p.1, p.3)), gp.len());
        assert_eq!(labels_at(&svg, under(t.1, t.3)), 0);
        let y_labels = |r: (f64, f64, f64, f64)| {
            svg.split("<text ")
                .skip(1)
                .map(|e| format!(" {}", &e[..e.find('>').unwrap()]))
                .filter(|e| e.contains("text-anchor=\"end\""))
                .map(|e| attr(&e, "y"))
                .filter(|&y| y >= r.1 && y <= r.1 + r.3 + 15.0)
                .count()
        };
        assert!(y_labels(t) >= 4 && y_labels(p) >= 4, "{svg}");
        // One legend, the top's; a zero line in the panel.
        assert_eq!(svg.matches("class=\"legend\"").count(), 1);
        assert!(svg.contains("clip-path=\"url(#panel)\""));
        assert!(svg.contains(&format!(
            "H{}\" fill=\"none\" stroke=\"{ZERO_COLOUR}\"",
            n(p.0 + p.2)
        )));
        // The SVG is as tall as both plots and the x labels.
        assert_eq!(attr(&svg, "height"), p.1 + p.3 + BOTTOM);
    }

    #[test]
    fn a_legend_outside_narrows_both_plots() {
        // Curves filling every corner push the legend out to the right.
        let wall: Vec<(f64, f64)> = (0..=40)
            .map(|i| (i as f64, if i % 2 == 0 { 0.0 } else { 1.0 }))
            .collect();
        let top = chart("y", vec![line(0, false, wall.clone()), line(1, true, wall)]);
        let panel = chart(
            "new − old",
            vec![line(0, false, vec![(0.0, 0.0), (40.0, 1.0)])],
        );
        let svg = render_stacked(&top, &panel);
        let a = areas(&svg);
        assert_eq!((a[0].0, a[0].2), (a[1].0, a[1].2));
        let legend_x = attr(
            svg.lines()
                .find(|l| l.contains("class=\"legend\""))
                .unwrap(),
            "x",
        );
        assert!(legend_x > a[1].0 + a[1].2, "{svg}");
    }

    #[test]
    fn short_axes_have_four_to_seven_ticks() {
        // Inside the data range as on any axis: 0 … 0.2 in steps of 0.05.
        let a = short_axis(-0.0084, 0.218);
        assert_eq!((a.lo, a.hi), (-0.0084, 0.218));
        assert_eq!(a.ticks.values.len(), 5, "{:?}", a.ticks);
        // Inside [0.5, 18.5] steps of 5 give 3 ticks and steps of 2 give 9:
        // the axis ends on the ticks of 5 (0 … 20).
        let a = short_axis(0.5, 18.5);
        assert_eq!(a.ticks.values, [0.0, 5.0, 10.0, 15.0, 20.0]);
        assert_eq!((a.lo, a.hi), (0.0, 20.0));
        let a = short_axis(0.3, 3.7);
        assert_eq!((a.lo, a.hi), (0.0, 4.0));
        for k in 0..2000 {
            // Spans from 10⁻⁶ to 10⁶, at every offset.
            let span = 10f64.powf(-6.0 + 12.0 * k as f64 / 2000.0);
            let lo = -span * ((k % 17) as f64 / 16.0);
            let n = short_axis(lo, lo + span).ticks.values.len();
            assert!((4..=7).contains(&n), "{lo} {span}: {n}");
        }
    }
}
