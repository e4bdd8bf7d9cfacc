//! Which cell formats show a number as a date or time: a date typed into a
//! number column must stay a file error. A cell's `s` attribute indexes the
//! `cellXfs` records of `styles.xml` (ECMA-376 Part 1 §18.8.10, `xf`
//! §18.8.45); each names a number format (`numFmtId`), built in (§18.8.30
//! lists the ids) or custom (`numFmts`, §18.8.31; format codes §18.8.31's
//! grammar). The classification is calamine's (0.40, `src/formats.rs`,
//! MIT licence, © Johann Tuffe), ported rule for rule because calamine keeps
//! it private; the differential tests compare the two on every fixture.

use super::Decline;
use super::xml::{self, next_tag};
use std::collections::HashMap;

/// What a cell format makes of a number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    Number,
    DateTime,
    Duration,
}

/// The kind of each `cellXfs` record, by index.
pub fn read(styles_xml: &[u8]) -> Result<Vec<Kind>, Decline> {
    let mut custom: HashMap<&[u8], String> = HashMap::new();
    let mut kinds = Vec::new();
    let (mut in_num_fmts, mut in_cell_xfs) = (false, false);
    let mut pos = 0;
    while let Some(t) = next_tag(styles_xml, &mut pos)? {
        match (t.local, t.end) {
            (b"numFmts", false) => in_num_fmts = !t.empty,
            (b"numFmts", true) => in_num_fmts = false,
            (b"cellXfs", false) => in_cell_xfs = !t.empty,
            (b"cellXfs", true) => in_cell_xfs = false,
            (b"numFmt", false) if in_num_fmts => {
                if let (Some(id), Some(code)) = (
                    xml::attr(t.attrs, b"numFmtId")?,
                    xml::attr(t.attrs, b"formatCode")?,
                ) {
                    let mut s = String::new();
                    xml::decode(code, &mut s)?;
                    custom.insert(id, s);
                }
            }
            (b"xf", false) if in_cell_xfs => {
                kinds.push(match xml::attr(t.attrs, b"numFmtId")? {
                    None => Kind::Number,
                    Some(id) => match custom.get(id) {
                        Some(code) => custom_kind(code),
                        None => builtin_kind(id),
                    },
                });
            }
            _ => {}
        }
    }
    Ok(kinds)
}

/// Built-in formats by id (§18.8.30): 14–22 and 45, 47 are dates and
/// times, 46 (`[h]:mm:ss`) a duration; 27–36 and 50–58 are East Asian
/// dates. Compared as written, as calamine does (`014` is not 14).
pub fn builtin_kind(id: &[u8]) -> Kind {
    match id {
        b"14" | b"15" | b"16" | b"17" | b"18" | b"19" | b"20" | b"21" | b"22" | b"45" | b"47" => {
            Kind::DateTime
        }
        b"27" | b"28" | b"29" | b"30" | b"31" | b"32" | b"33" | b"34" | b"35" | b"36" | b"50"
        | b"51" | b"52" | b"53" | b"54" | b"55" | b"56" | b"57" | b"58" => Kind::DateTime,
        b"46" => Kind::Duration,
        _ => Kind::Number,
    }
}

/// A custom format code's kind: the first section (up to `;`) has a date or
/// time token outside quotes, escapes and `[…]` (`[h]`, `[mm]`, `[s]`
/// make a duration). calamine's `detect_custom_number_format`.
pub fn custom_kind(format: &str) -> Kind {
    let mut escaped = false;
    let mut is_quote = false;
    let mut brackets = 0u8;
    let mut prev = ' ';
    let mut hms = false;
    let mut ap = false;
    let mut a_run = 0u8;
    let mut skip = 0u8;
    for (i, s) in format.char_indices() {
        if skip > 0 {
            skip -= 1;
            continue;
        }
        if !escaped && !is_quote && brackets == 0 && s.eq_ignore_ascii_case(&'a') {
            a_run += 1;
            if a_run == 3 {
                return Kind::DateTime;
            }
        } else {
            a_run = 0;
        }
        match (s, escaped, is_quote, ap, brackets) {
            (_, true, ..) => escaped = false,
            ('"', _, true, _, _) => is_quote = false,
            (_, _, true, _, _) => (),
            ('_' | '\\' | '*', ..) => escaped = true,
            ('"', _, _, _, _) => is_quote = true,
            (';', ..) => return Kind::Number,
            ('[', ..) => brackets += 1,
            (']', .., 1) if hms => return Kind::Duration,
            (']', ..) => brackets = brackets.saturating_sub(1),
            ('a' | 'A', _, _, false, 0) => ap = true,
            ('p' | 'm' | '/' | 'P' | 'M', _, _, true, 0) => return Kind::DateTime,
            (
                'd' | 'm' | 'h' | 'y' | 's' | 'b' | 'D' | 'M' | 'H' | 'Y' | 'S' | 'B',
                _,
                _,
                false,
                0,
            ) => {
                return Kind::DateTime;
            }
            ('g' | 'G', _, _, _, 0)
                if format
                    .get(i..i + 7)
                    .is_some_and(|w| w.eq_ignore_ascii_case("general")) =>
            {
                skip = 6;
            }
            ('e' | 'E', _, _, false, 0) if !format[i + 1..].starts_with(['+', '-']) => {
                return Kind::DateTime;
            }
            ('g' | 'G', _, _, false, 0) => return Kind::DateTime,
            _ => {
                if !(hms && s.eq_ignore_ascii_case(&prev)) {
                    hms = prev == '[' && matches!(s, 'm' | 'h' | 's' | 'M' | 'H' | 'S');
                }
            }
        }
        prev = s;
    }
    Kind::Number
}

#[cfg(test)]
mod tests {
    use super::*;

    /// calamine's own table (0.40 `formats.rs` `test_is_date_format`), a
    /// sample of each rule.
    #[test]
    fn custom_codes_classify_as_calamine_does() {
        for (code, kind) in [
            ("ha/p\\\\m", Kind::DateTime),
            ("DD/MM/YY", Kind::DateTime),
            ("H:MM:SS;@", Kind::DateTime),
            ("m\"M\"d\"D\";@", Kind::DateTime),
            ("*-yyyy-mm-dd", Kind::DateTime),
            ("\"*\"yyyy\\-mm\\-dd", Kind::DateTime),
            ("aaa", Kind::DateTime),
            ("\\(aaa\\)", Kind::DateTime),
            ("bbbb", Kind::DateTime),
            ("e", Kind::DateTime),
            ("ggg", Kind::DateTime),
            ("[$-411]ggge", Kind::DateTime),
            ("yyyy-mm-dd", Kind::DateTime),
            ("[h]", Kind::Duration),
            ("[ss]", Kind::Duration),
            ("[h]:mm;[=0]\\-", Kind::Duration),
            ("[>=100][Magenta][s].00", Kind::Duration),
            ("\\Y000000", Kind::Number),
            ("0_ ;[Red]\\-0\\ ", Kind::Number),
            ("#,##0.0####\" YMD\"", Kind::Number),
            ("[>=100][Magenta]General", Kind::Number),
            ("\"$\"#,##0_);[Red](\"$\"#,##0)", Kind::Number),
            ("0\"x\"*d", Kind::Number),
            ("\\a\\a", Kind::Number),
            ("[$-411]0", Kind::Number),
            ("0\\e", Kind::Number),
            ("0.0e+00", Kind::Number),
            ("##0.0E-0", Kind::Number),
            ("\"$\"General", Kind::Number),
            ("0.0%", Kind::Number),
        ] {
            assert_eq!(custom_kind(code), kind, "{code}");
        }
    }

    #[test]
    fn cell_xfs_by_builtin_and_custom_ids() {
        let xml = br#"<styleSheet><numFmts count="2"><numFmt numFmtId="164" formatCode="yyyy\-mm\-dd"/><numFmt numFmtId="165" formatCode="0.0&quot;m&quot;"/></numFmts><cellStyleXfs><xf numFmtId="14"/></cellStyleXfs><cellXfs count="7"><xf numFmtId="0"/><xf numFmtId="14" applyNumberFormat="1"/><xf numFmtId="164"/><xf numFmtId="165"><alignment/></xf><xf numFmtId="46"/><xf/><xf numFmtId="014"/></cellXfs><dxfs><dxf><numFmt numFmtId="166" formatCode="d"/></dxf></dxfs></styleSheet>"#;
        use Kind::*;
        assert_eq!(
            read(xml).unwrap(),
            [Number, DateTime, DateTime, Number, Duration, Number, Number]
        );
    }
}
