//! Numbers as text, in one place: for pages and messages, and read back
//! from cells.
//!
//! On a page ([`page_number`]): at most [`SIGNIFICANT`] significant
//! digits, a real minus sign (U+2212), powers of ten written ×10ⁿ with real
//! superscript characters (one unbreakable word: the page never wraps an
//! exponent at its minus sign, and copied text keeps its meaning), and
//! round-off noise shown as 0. results.csv keeps every digit. In messages and
//! labels ([`fmt_num`]): the shortest round-trip text. In chart data labels
//! ([`fmt_sig`]): six significant digits. From a cell ([`parse_number`]): a
//! decimal number as a spreadsheet writes it.

/// Significant digits on a page (the report contract: at most 8).
pub const SIGNIFICANT: usize = 8;

/// A value is round-off noise, and shown as 0, when its magnitude is below
/// this fraction of the largest magnitude in its column (its *scale*).
///
/// Why 1e-10: at [`SIGNIFICANT`] = 8 digits, the column's largest value
/// resolves steps of 1e-8 of itself, so anything smaller than that is below
/// what the column can show next to it; two more decades of margin keep
/// genuinely small data (a density falling 6 decades over an atmosphere, a
/// heat flux over 4) well clear of the cut, while an `f64` cancellation
/// residue (≈ 1e-16 of the operands, e.g. 5.55e-17 in a column of order 1e-1)
/// falls far below it.
pub const NOISE_FRACTION: f64 = 1e-10;

/// Fixed notation is used for magnitudes in `[1e-4, 1e8)`; outside it,
/// mantissa ×10^exponent.
const FIXED_MIN_EXP: i32 = -4;
const FIXED_MAX_EXP: i32 = 8;

/// Superscript form of an exponent: `-7` → `⁻⁷`.
fn superscript(exp: i32) -> String {
    exp.to_string().chars().map(superscript_char).collect()
}

/// Replace ASCII hyphen-minus by the minus sign U+2212.
fn real_minus(s: &str) -> String {
    s.replace('-', "\u{2212}")
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// `v` for a page, given the largest magnitude in its column (`scale`; pass
/// `v.abs()` or 0 when there is no column).
pub fn page_number(v: f64, scale: f64) -> String {
    if !v.is_finite() {
        let text = if v.is_nan() {
            "NaN"
        } else if v > 0.0 {
            "∞"
        } else {
            "−∞"
        };
        return text.into();
    }
    if v == 0.0 || v.abs() < NOISE_FRACTION * scale {
        return "0".into();
    }
    // Round to SIGNIFICANT digits first: the exponent of the *rounded* value
    // decides the notation (9.999999999 rounds to 10, not 9.99…).
    let sci = format!("{v:.*e}", SIGNIFICANT - 1);
    let (m, e) = sci.split_once('e').unwrap_or((&sci, "0"));
    let exp: i32 = e.parse().unwrap_or(0);
    if (FIXED_MIN_EXP..FIXED_MAX_EXP).contains(&exp) {
        let decimals = (SIGNIFICANT as i32 - 1 - exp).max(0) as usize;
        let fixed = format!("{v:.decimals$}");
        real_minus(trim_zeros(&fixed))
    } else {
        format!("{}×10{}", real_minus(trim_zeros(m)), superscript(exp))
    }
}

/// Free text (a claim's measured numbers) with every decimal number of more
/// than [`SIGNIFICANT`] significant digits rounded to the page format, so a
/// claim shows `233.42725`, not `233.42724986811317`. Shorter numbers, ids
/// and words are left as written (`fig2.1.001`, `n = 4`, `1e-3`).
pub fn numbers_in_text(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < bytes.len() {
        let starts = bytes[i].is_ascii_digit()
            && (i == 0
                || !(bytes[i - 1].is_ascii_alphanumeric() || matches!(bytes[i - 1], b'.' | b'_')));
        if !starts {
            let c = text[i..].chars().next().unwrap_or(' ');
            out.push(c);
            i += c.len_utf8();
            continue;
        }
        let mut j = i;
        while j < bytes.len() && bytes[j].is_ascii_digit() {
            j += 1;
        }
        let mut end = j;
        if j + 1 < bytes.len() && bytes[j] == b'.' && bytes[j + 1].is_ascii_digit() {
            end = j + 1;
            while end < bytes.len() && bytes[end].is_ascii_digit() {
                end += 1;
            }
            if end < bytes.len() && matches!(bytes[end], b'e' | b'E') {
                let mut k = end + 1;
                if k < bytes.len() && matches!(bytes[k], b'+' | b'-') {
                    k += 1;
                }
                if k < bytes.len() && bytes[k].is_ascii_digit() {
                    while k < bytes.len() && bytes[k].is_ascii_digit() {
                        k += 1;
                    }
                    end = k;
                }
            }
        }
        let token = &text[i..end];
        // A part of an id or version (`1.2.3`) is not a number.
        let in_id = end < bytes.len()
            && bytes[end] == b'.'
            && bytes.get(end + 1).is_some_and(u8::is_ascii_digit);
        let digits = token
            .split(['e', 'E'])
            .next()
            .unwrap_or("")
            .bytes()
            .filter(u8::is_ascii_digit)
            .skip_while(|&b| b == b'0')
            .count();
        match token.parse::<f64>() {
            Ok(v) if !in_id && digits > SIGNIFICANT && token.contains('.') => {
                out.push_str(&page_number(v, v.abs()))
            }
            _ => out.push_str(token),
        }
        i = end;
    }
    out
}

/// Largest finite magnitude among `values` (0 when there is none).
pub fn scale_of(values: impl IntoIterator<Item = f64>) -> f64 {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(0.0, |m, v| m.max(v.abs()))
}

/// The superscript form of a digit or sign.
pub fn superscript_char(c: char) -> char {
    match c {
        '0' => '⁰',
        '1' => '¹',
        '2' => '²',
        '3' => '³',
        '4' => '⁴',
        '5' => '⁵',
        '6' => '⁶',
        '7' => '⁷',
        '8' => '⁸',
        '9' => '⁹',
        '-' => '⁻',
        '+' => '⁺',
        other => other,
    }
}

/// Shortest round-trip text of a number for messages and labels, without
/// ryu's `.0` on whole numbers (`2`, not `2.0`).
pub fn fmt_num(v: f64) -> String {
    let mut b = ryu::Buffer::new();
    let s = b.format(v);
    s.strip_suffix(".0").unwrap_or(s).to_string()
}

/// A decimal number as a spreadsheet writes it: optional sign, digits, point,
/// exponent. `inf`/`nan` are read (and then rejected as non-finite); a decimal
/// comma is not a number.
pub fn parse_number(t: &str) -> Option<f64> {
    let t = t.trim();
    let body = t.strip_prefix(['+', '-']).unwrap_or(t);
    let ok = !body.is_empty()
        && (body
            .bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'+' | b'-'))
            || matches!(
                body.to_ascii_lowercase().as_str(),
                "inf" | "infinity" | "nan"
            ));
    if ok { t.parse().ok() } else { None }
}

/// Six significant digits for reading; the CSV keeps every digit.
pub fn fmt_sig(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let digits = 5 - a.log10().floor() as i32;
        let s = format!("{v:.*}", digits.max(0) as usize);
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.5e}");
        match s.split_once('e') {
            Some((m, e)) => {
                let m = if m.contains('.') {
                    m.trim_end_matches('0').trim_end_matches('.')
                } else {
                    m
                };
                format!("{m}e{e}")
            }
            None => s,
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn long_numbers_in_text_are_rounded_and_the_rest_kept() {
        use super::numbers_in_text as t;
        assert_eq!(
            t("σT⁴ = 233.42724986811317 (fig2.1.001, n = 4)"),
            "σT⁴ = 233.42725 (fig2.1.001, n = 4)"
        );
        assert_eq!(
            t("0.38416000000000001 and 1.2345678"),
            "0.38416 and 1.2345678"
        );
        assert_eq!(t("607.6348733039957 °R"), "607.63487 °R");
        assert_eq!(
            t("x1.23456789012 v1.2.3456789012"),
            "x1.23456789012 v1.2.3456789012"
        );
        // Negative case: a short number is never touched, a long one always.
        assert_eq!(t("1e-3, 0.5"), "1e-3, 0.5");
        assert_ne!(t("2.00000000000001"), "2.00000000000001");
    }
    use super::*;

    fn text(v: f64, scale: f64) -> String {
        page_number(v, scale)
    }

    #[test]
    fn at_most_eight_significant_digits() {
        assert_eq!(text(233.42724986811317, 0.0), "233.42725");
        assert_eq!(text(1.9993421562398415, 0.0), "1.9993422");
        assert_eq!(text(2.0, 0.0), "2");
        assert_eq!(text(12_345_678.9, 0.0), "12345679");
        assert_eq!(text(0.5, 0.0), "0.5");
        assert_eq!(text(1e-4, 0.0), "0.0001");
    }

    #[test]
    fn rounding_carries_into_the_exponent() {
        assert_eq!(text(9.9999999999, 0.0), "10");
        assert_eq!(text(99_999_999.7, 0.0), "1×10⁸");
    }

    #[test]
    fn scientific_outside_the_fixed_range_with_a_real_minus() {
        assert_eq!(text(-1.5e-7, 0.0), "\u{2212}1.5×10\u{207B}\u{2077}");
        assert_eq!(text(6.02214076e23, 0.0), "6.0221408×10²³");
        assert_eq!(text(1.25e10, 0.0), "1.25×10¹⁰");
        assert_eq!(text(-0.25, 0.0), "\u{2212}0.25");
    }

    #[test]
    fn noise_relative_to_the_column_scale_is_zero() {
        // A cancellation residue in a column of order 0.1 is shown as 0 …
        assert_eq!(text(5.55e-17, 0.1), "0");
        assert_eq!(text(-5.6e-17, 0.1), "0");
        // … but the same number in a column of its own order is data,
        assert_eq!(text(5.55e-17, 6e-17), "5.55×10⁻¹⁷");
        // and six decades below the scale (an atmosphere's density) too.
        assert_eq!(text(6.958e-6, 1.225), "6.958×10⁻⁶");
    }

    #[test]
    fn non_finite_values_are_named() {
        assert_eq!(text(f64::NAN, 1.0), "NaN");
        assert_eq!(text(f64::NEG_INFINITY, 1.0), "−∞");
    }

    #[test]
    fn scale_ignores_non_finite_values() {
        assert_eq!(scale_of([1.0, -3.0, f64::NAN, f64::INFINITY]), 3.0);
        assert_eq!(scale_of(std::iter::empty()), 0.0);
    }
}
