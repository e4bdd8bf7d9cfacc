//! Colours, line styles and markers: a cycle on the Okabe–Ito palette
//! (Okabe & Ito 2008, "Color Universal Design") in which every entry also
//! differs in marker and, where the chart does not reserve dashes for its own
//! meaning, in dash pattern — so curves stay distinct in greyscale print and
//! for colour-blind readers. Yellow (#F0E442) is left out: too weak on white.

/// Okabe–Ito, in the order used: blue, vermillion, bluish green, reddish
/// purple, orange, sky blue, black.
pub const PALETTE: [&str; 7] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
];

/// Dash patterns (SVG `stroke-dasharray`, px) of the style cycle.
pub const DASHES: [Option<&str>; 4] = [None, Some("7 4"), Some("2 3"), Some("8 3 2 3")];

/// The dash of a curve that a chart declares dashed (`dashed=COL`): an
/// approximation or a reference.
pub const DECLARED_DASH: &str = "6 4";

/// Marker shapes of the style cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
    TriangleDown,
}

pub const MARKERS: [Marker; 5] = [
    Marker::Circle,
    Marker::Square,
    Marker::Triangle,
    Marker::Diamond,
    Marker::TriangleDown,
];

/// The colour of style `k`.
pub fn colour(k: usize) -> &'static str {
    PALETTE[k % PALETTE.len()]
}

/// The marker of style `k`.
pub fn marker(k: usize) -> Marker {
    MARKERS[k % MARKERS.len()]
}

/// SVG for a marker centred at (x, y), size `s` px (about its width);
/// `hollow` (for dashed curves) draws it white with a coloured outline.
pub fn marker_svg(m: Marker, x: f64, y: f64, s: f64, colour: &str, hollow: bool) -> String {
    let paint = if hollow {
        format!("#fff\" stroke=\"{colour}\" stroke-width=\"1.5")
    } else {
        colour.to_string()
    };
    let fill = paint.as_str();
    let h = s / 2.0;
    match m {
        Marker::Circle => format!(
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{fill}\"/>",
            n(x),
            n(y),
            n(h)
        ),
        Marker::Square => format!(
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{fill}\"/>",
            n(x - h * 0.9),
            n(y - h * 0.9),
            n(s * 0.9),
            n(s * 0.9)
        ),
        Marker::Triangle => polygon(
            &[(x, y - h * 1.1), (x + h, y + h * 0.8), (x - h, y + h * 0.8)],
            fill,
        ),
        Marker::TriangleDown => polygon(
            &[(x, y + h * 1.1), (x + h, y - h * 0.8), (x - h, y - h * 0.8)],
            fill,
        ),
        Marker::Diamond => polygon(
            &[(x, y - h * 1.2), (x + h, y), (x, y + h * 1.2), (x - h, y)],
            fill,
        ),
    }
}

fn polygon(points: &[(f64, f64)], fill: &str) -> String {
    let p: Vec<String> = points
        .iter()
        .map(|(x, y)| format!("{},{}", n(*x), n(*y)))
        .collect();
    format!("<polygon points=\"{}\" fill=\"{fill}\"/>", p.join(" "))
}

/// A coordinate with two decimals (sub-pixel), without trailing zeros.
pub fn n(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}
