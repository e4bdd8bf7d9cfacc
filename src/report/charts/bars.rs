//! Horizontal bars on a categorical y axis: one slot per category (top to
//! bottom as given), one bar per series in each slot, drawn from zero, each
//! with an optional interval as a whisker. The numeric x axis, text, legend
//! placement and palette are the line charts' ([`super::render`],
//! [`super::legend`], [`super::style`]), so a bar chart reads like the others.
//!
//! Categories are labelled at the left, series in a legend placed clear of
//! every bar and whisker (figures.md, "Legends and labels": a legend over
//! data is not acceptable).

use super::legend::{self, Placement, Rect};
use super::render::{self, LEGEND_PX, TICK_LEN, TICK_PX, TITLE_PX, WIDTH};
use super::style::{self, n};
use super::text::{self, Anchor};
use std::fmt::Write;

/// One bar: its value and, when known, the ends of its interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bar {
    pub value: f64,
    pub lo: Option<f64>,
    pub hi: Option<f64>,
}

/// A series of bars: its legend text ([`text`] markup) and style index.
#[derive(Debug, Clone, PartialEq)]
pub struct BarSeries {
    pub label: String,
    pub colour: usize,
}

/// A bar chart, ready to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct BarChart {
    pub title: String,
    /// The numeric axis' title ([`text`] markup).
    pub x_label: String,
    /// The numeric axis' range (fixed: a correlation is read against ±1).
    pub x_range: (f64, f64),
    /// Category labels ([`text`] markup), top to bottom.
    pub categories: Vec<String>,
    pub series: Vec<BarSeries>,
    /// `bars[category][series]`; `None` draws nothing in that place.
    pub bars: Vec<Vec<Option<Bar>>>,
}

/// Thickness of one bar, px.
const BAR_PX: f64 = 16.0;
/// Gap between the bars of one slot, px.
const BAR_GAP: f64 = 2.0;
/// Space between slots, px.
const SLOT_PAD: f64 = 16.0;
/// Whisker caps, px tall.
const CAP_PX: f64 = 10.0;
/// Legend key swatch, px.
const SWATCH: f64 = 16.0;
/// Bar fill opacity: the grid shows through, the colour stays strong.
const FILL_OPACITY: f64 = 0.85;

/// The height of a slot of `series` bars, px.
fn slot_px(series: usize) -> f64 {
    series.max(1) as f64 * BAR_PX + series.saturating_sub(1) as f64 * BAR_GAP + SLOT_PAD
}

/// Draw `c` as a standalone SVG document: 820 px wide, as tall as its
/// categories need.
pub fn render(c: &BarChart) -> String {
    let (x0, x1) = c.x_range;
    let slot = slot_px(c.series.len());
    let top = 16.0;
    let bottom = TICK_LEN + 8.0 + TICK_PX + 12.0 + TITLE_PX + 12.0;
    let plot_h = slot * c.categories.len().max(1) as f64;
    let height = top + plot_h + bottom;
    let widest = c
        .categories
        .iter()
        .map(|l| text::width(l, TICK_PX))
        .fold(0.0, f64::max);
    let left = 14.0 + widest + 10.0;
    let row = LEGEND_PX * 1.45;
    let legend_w = c
        .series
        .iter()
        .map(|s| text::width(&s.label, LEGEND_PX))
        .fold(0.0, f64::max)
        + SWATCH
        + 26.0;
    let legend_h = c.series.len() as f64 * row + 12.0;
    let plot_for = |right: f64| Rect {
        x: left,
        y: top,
        w: WIDTH - left - right,
        h: plot_h,
    };
    let mut plot = plot_for(28.0);
    let mut x = render::x_axis(x0, x1, false, plot.w, false);
    let px = |x: &render::Axis, plot: &Rect, v: f64| plot.x + x.frac(v.clamp(x0, x1)) * plot.w;
    // Bar k of slot i: its top edge and centre line, px.
    let bar_y = |i: usize, k: usize| {
        let y = top + slot * i as f64 + SLOT_PAD / 2.0 + k as f64 * (BAR_PX + BAR_GAP);
        (y, y + BAR_PX / 2.0)
    };
    let zero = 0.0f64.clamp(x0, x1);
    // Every bar's box and every whisker and the zero line as polylines, for
    // the legend's placement.
    let geometry = |x: &render::Axis, plot: &Rect| {
        let mut boxes = Vec::new();
        let mut lines = Vec::new();
        for (i, slot) in c.bars.iter().enumerate() {
            for (k, b) in slot.iter().enumerate() {
                let Some(b) = b else { continue };
                let (y, cy) = bar_y(i, k);
                let (a, e) = (px(x, plot, zero), px(x, plot, b.value));
                boxes.push(Rect {
                    x: a.min(e),
                    y,
                    w: (a - e).abs(),
                    h: BAR_PX,
                });
                let lo = b.lo.map_or(e, |v| px(x, plot, v));
                let hi = b.hi.map_or(e, |v| px(x, plot, v));
                if b.lo.is_some() || b.hi.is_some() {
                    lines.push(vec![(lo, cy), (hi, cy)]);
                    lines.push(vec![(lo, cy - CAP_PX / 2.0), (lo, cy + CAP_PX / 2.0)]);
                    lines.push(vec![(hi, cy - CAP_PX / 2.0), (hi, cy + CAP_PX / 2.0)]);
                }
            }
        }
        let z = px(x, plot, zero);
        lines.push(vec![(z, plot.y), (z, plot.y + plot.h)]);
        (boxes, lines)
    };
    let mut legend_at = None;
    if c.series.len() > 1 {
        let (boxes, lines) = geometry(&x, &plot);
        match legend::place_clear(legend_w, legend_h, &plot, &lines, &boxes) {
            Placement::Inside(r) => legend_at = Some(r),
            Placement::Outside => {
                plot = plot_for(legend_w + 24.0);
                x = render::x_axis(x0, x1, false, plot.w, false);
                legend_at = Some(Rect {
                    x: plot.x + plot.w + 14.0,
                    y: plot.y,
                    w: legend_w,
                    h: legend_h,
                });
            }
        }
    }
    // A legend outside may be taller than a chart of one or two categories.
    let height = legend_at.map_or(height, |r| height.max(r.y + r.h + bottom));

    let mut s = render::svg_head(&c.title, WIDTH, height, &plot);
    render::x_ticks(&mut s, &x, &plot);
    for (i, label) in c.categories.iter().enumerate() {
        let cy = top + slot * (i as f64 + 0.5);
        s.push_str(&text::svg(
            label,
            plot.x - 8.0,
            cy + TICK_PX * 0.35,
            TICK_PX,
            Anchor::End,
            false,
        ));
        s.push('\n');
        if i > 0 {
            // A light separator between slots.
            let _ = writeln!(
                s,
                "<path d=\"M{} {}H{}\" stroke=\"#f0f0f0\" stroke-width=\"1\"/>",
                n(plot.x),
                n(top + slot * i as f64),
                n(plot.x + plot.w)
            );
        }
    }
    s.push_str(&render::frame(&plot));
    s.push_str(&text::svg(
        &x.title(&c.x_label),
        plot.x + plot.w / 2.0,
        height - 14.0,
        TITLE_PX,
        Anchor::Middle,
        false,
    ));
    s.push('\n');
    let z = px(&x, &plot, zero);
    let _ = writeln!(
        s,
        "<path d=\"M{0} {1}V{2}\" stroke=\"#888\" stroke-width=\"1.2\"/>",
        n(z),
        n(plot.y),
        n(plot.y + plot.h)
    );
    let (boxes, _) = geometry(&x, &plot);
    let mut boxes = boxes.into_iter();
    for (i, slot) in c.bars.iter().enumerate() {
        for (k, b) in slot.iter().enumerate() {
            let Some(b) = b else { continue };
            let Some(r) = boxes.next() else { continue };
            let colour = style::colour(c.series.get(k).map_or(k, |s| s.colour));
            let _ = writeln!(
                s,
                "<rect class=\"data bar\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{colour}\" fill-opacity=\"{FILL_OPACITY}\"/>",
                n(r.x),
                n(r.y),
                n(r.w),
                n(r.h)
            );
            if b.lo.is_none() && b.hi.is_none() {
                continue;
            }
            // The interval: a line between its ends, a cap at each end that
            // is known; a missing end is not drawn (no invented bound).
            let (_, cy) = bar_y(i, k);
            let e = px(&x, &plot, b.value);
            let lo = b.lo.map(|v| px(&x, &plot, v));
            let hi = b.hi.map(|v| px(&x, &plot, v));
            let mut d = format!("M{} {}H{}", n(lo.unwrap_or(e)), n(cy), n(hi.unwrap_or(e)));
            for end in [lo, hi].into_iter().flatten() {
                let _ = write!(d, "M{} {}v{}", n(end), n(cy - CAP_PX / 2.0), n(CAP_PX));
            }
            let _ = writeln!(
                s,
                "<path class=\"data whisker\" d=\"{d}\" {}/>",
                render::line_attrs("#222", None, 1.5)
            );
        }
    }
    if let Some(r) = legend_at {
        s.push_str(&render::legend_box(&r));
        for (i, series) in c.series.iter().enumerate() {
            let cy = r.y + 6.0 + row * (i as f64 + 0.5);
            let _ = write!(
                s,
                "<rect x=\"{}\" y=\"{}\" width=\"{SWATCH}\" height=\"{SWATCH}\" fill=\"{}\" fill-opacity=\"{FILL_OPACITY}\"/>",
                n(r.x + 10.0),
                n(cy - SWATCH / 2.0),
                style::colour(series.colour)
            );
            s.push_str(&text::svg(
                &series.label,
                r.x + 18.0 + SWATCH,
                cy + LEGEND_PX * 0.35,
                LEGEND_PX,
                Anchor::Start,
                false,
            ));
            s.push('\n');
        }
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart(bars: Vec<Vec<Option<Bar>>>) -> BarChart {
        BarChart {
            title: "t".into(),
            x_label: "r".into(),
            x_range: (-1.0, 1.0),
            categories: (0..bars.len()).map(|i| format!("x_{i}")).collect(),
            series: vec![
                BarSeries {
                    label: "a".into(),
                    colour: 0,
                },
                BarSeries {
                    label: "b".into(),
                    colour: 1,
                },
            ],
            bars,
        }
    }

    fn bar(value: f64, lo: Option<f64>, hi: Option<f64>) -> Option<Bar> {
        Some(Bar { value, lo, hi })
    }

    /// The `x`, `y`, `width`, `height` of every `<rect class="…CLASS…">`.
    fn rects(svg: &str, class: &str) -> Vec<Rect> {
        svg.split("<rect ")
            .skip(1)
            .filter(|r| r.starts_with(&format!("class=\"{class}")))
            .map(|r| {
                let attr = |a: &str| -> f64 {
                    let i = r.find(&format!(" {a}=\"")).unwrap() + a.len() + 3;
                    r[i..i + r[i..].find('"').unwrap()].parse().unwrap()
                };
                Rect {
                    x: attr("x"),
                    y: attr("y"),
                    w: attr("width"),
                    h: attr("height"),
                }
            })
            .collect()
    }

    #[test]
    fn bars_run_from_zero_and_the_legend_clears_them() {
        let c = chart(vec![
            vec![bar(0.9, None, None), bar(-0.95, None, None)],
            vec![bar(0.5, None, None), bar(0.4, None, None)],
        ]);
        let svg = render(&c);
        let bars = rects(&svg, "data");
        assert_eq!(bars.len(), 4, "{svg}");
        let legend = rects(&svg, "legend");
        assert_eq!(legend.len(), 1);
        assert!(bars.iter().all(|b| !b.meets(&legend[0])), "{svg}");
        // The negative bar ends left of the zero line where the positive
        // one starts.
        assert!((bars[1].x + bars[1].w - bars[0].x).abs() < 0.02, "{bars:?}");
        assert_eq!(svg, render(&c));
    }

    #[test]
    fn a_full_plot_puts_the_legend_outside() {
        // Bars to ±1 in every slot: no corner is free.
        let c = chart(vec![vec![bar(1.0, None, None), bar(-1.0, None, None)]; 3]);
        let svg = render(&c);
        let legend = rects(&svg, "legend")[0];
        let plot = rects(&svg, "plot-area")[0];
        assert!(legend.x > plot.x + plot.w, "{svg}");
    }

    #[test]
    fn whiskers_only_where_an_interval_end_is_known() {
        let c = chart(vec![
            vec![bar(0.5, Some(0.4), Some(0.6)), bar(0.3, None, None)],
            vec![bar(0.2, None, Some(0.25)), None],
        ]);
        let svg = render(&c);
        assert_eq!(svg.matches("class=\"data whisker\"").count(), 2, "{svg}");
        // Both caps on the full interval, one on the half-known one.
        let whiskers: Vec<&str> = svg
            .split("class=\"data whisker\" d=\"")
            .skip(1)
            .map(|r| &r[..r.find('"').unwrap()])
            .collect();
        assert_eq!(whiskers[0].matches('v').count(), 2, "{whiskers:?}");
        assert_eq!(whiskers[1].matches('v').count(), 1, "{whiskers:?}");
        // Three bars drawn: the missing one is not.
        assert_eq!(rects(&svg, "data bar").len(), 3);
        let none = chart(vec![vec![bar(0.5, None, None), bar(0.3, None, None)]]);
        assert!(!render(&none).contains("whisker"));
    }
}
