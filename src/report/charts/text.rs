//! Chart text: a small markup for sub- and superscripts, drawn as SVG
//! `<tspan>`s with explicit `dy` shifts (plotters emits plain `<text>` only),
//! and a width estimate used to lay labels out without overlaps.
//!
//! Markup: `_x` / `^x` sets the following run of letters and digits (or a
//! `{…}` group) as a subscript / superscript: `T_peak [°F]`, `t_f/T`,
//! `10^{−3}`, `W/m^{2}`. Everything else is literal; text is XML-escaped here.

use super::style::n;
use crate::report::escape::xml;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shift {
    Normal,
    Sub,
    Sup,
}

/// Markup → runs of (text, shift).
pub fn parse(s: &str) -> Vec<(String, Shift)> {
    let mut out: Vec<(String, Shift)> = Vec::new();
    let mut cur = String::new();
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        let shift = match c {
            '\\' => {
                cur.extend(chars.next());
                continue;
            }
            '_' => Shift::Sub,
            '^' => Shift::Sup,
            _ => {
                cur.push(c);
                continue;
            }
        };
        let mut run = String::new();
        if chars.peek() == Some(&'{') {
            chars.next();
            for d in chars.by_ref() {
                if d == '}' {
                    break;
                }
                run.push(d);
            }
        } else {
            while let Some(&d) = chars.peek() {
                if d.is_alphanumeric() || (run.is_empty() && matches!(d, '-' | '−' | '+')) {
                    run.push(d);
                    chars.next();
                } else {
                    break;
                }
            }
        }
        if run.is_empty() {
            cur.push(c);
            continue;
        }
        if !cur.is_empty() {
            out.push((std::mem::take(&mut cur), Shift::Normal));
        }
        out.push((run, shift));
    }
    if !cur.is_empty() {
        out.push((cur, Shift::Normal));
    }
    out
}

/// Markup that shows `s` literally (a case id or a choice name such as
/// `van_driest_ii` keeps its underscores).
pub fn literal(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if matches!(c, '_' | '^' | '\\') {
            out.push('\\');
        }
        out.push(c);
    }
    out
}

/// Size of sub- and superscripts relative to the text: 0.82 × 15 px ≥ 12 px,
/// the smallest text a chart may have at its own size.
const SCRIPT: f64 = 0.82;

/// Approximate advance width of one character in ems (Helvetica/Arial-like
/// metrics; a slight overestimate is safe for overlap tests).
fn char_em(c: char) -> f64 {
    match c {
        'i' | 'j' | 'l' | '.' | ',' | ':' | ';' | '\'' | '|' | '!' => 0.28,
        'f' | 't' | 'r' | ' ' | '(' | ')' | '[' | ']' | '/' | '-' => 0.36,
        'm' | 'w' | '%' => 0.86,
        'M' | 'W' | '×' | '—' => 0.92,
        '0'..='9' | '−' | '+' | '=' | '°' | '≈' | '<' | '>' => 0.58,
        c if c.is_uppercase() => 0.70,
        _ => 0.56,
    }
}

/// Estimated width in px of markup `s` at font size `px`.
pub fn width(s: &str, px: f64) -> f64 {
    parse(s)
        .iter()
        .map(|(t, shift)| {
            let k = if *shift == Shift::Normal { 1.0 } else { SCRIPT };
            t.chars().map(char_em).sum::<f64>() * k * px
        })
        .sum()
}

/// Horizontal anchoring of a text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

/// An SVG `<text>` element for markup `s` with its baseline at (x, y);
/// `rotate` turns it −90° about (x, y) (a y-axis title).
pub fn svg(s: &str, x: f64, y: f64, px: f64, anchor: Anchor, rotate: bool) -> String {
    let anchor = match anchor {
        Anchor::Start => "start",
        Anchor::Middle => "middle",
        Anchor::End => "end",
    };
    let transform = if rotate {
        format!(" transform=\"rotate(-90 {} {})\"", n(x), n(y))
    } else {
        String::new()
    };
    let mut body = String::new();
    let mut level = 0.0f64;
    for (t, shift) in parse(s) {
        let target = match shift {
            Shift::Normal => 0.0,
            Shift::Sub => 0.25 * px,
            Shift::Sup => -0.38 * px,
        };
        let dy = target - level;
        level = target;
        let size = if shift == Shift::Normal {
            String::new()
        } else {
            format!(" font-size=\"{}\"", n(px * SCRIPT))
        };
        let dy = if dy == 0.0 {
            String::new()
        } else {
            format!(" dy=\"{}\"", n(dy))
        };
        body.push_str(&format!("<tspan{dy}{size}>{}</tspan>", xml(&t)));
    }
    format!(
        "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{anchor}\"{transform}>{body}</text>",
        n(x),
        n(y),
        n(px)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup() {
        assert_eq!(
            parse("T_peak [°F]"),
            [
                ("T".into(), Shift::Normal),
                ("peak".into(), Shift::Sub),
                (" [°F]".into(), Shift::Normal)
            ]
        );
        assert_eq!(parse("10^{−3}")[1], ("−3".into(), Shift::Sup));
        assert_eq!(parse("t_f/T")[2], ("/T".into(), Shift::Normal));
        // A lone underscore or caret is literal.
        assert_eq!(parse("a _ b"), [("a _ b".into(), Shift::Normal)]);
        assert_eq!(
            parse(&literal("van_driest_ii")),
            [("van_driest_ii".into(), Shift::Normal)]
        );
    }

    #[test]
    fn svg_escapes_and_shifts() {
        let s = svg("a<b^2", 1.0, 2.0, 12.0, Anchor::Start, false);
        assert!(s.contains("a&lt;b"), "{s}");
        assert!(s.contains("dy=\"-4.56\""), "{s}");
        assert!(width("10^{5}", 12.0) < width("100000", 12.0));
    }
}
