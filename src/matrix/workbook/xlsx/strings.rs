//! The shared string table (ECMA-376 Part 1 §18.4.9 `sst`, §18.4.8 `si`):
//! every text cell of an Excel sheet is an index into it. Read once into one
//! arena (100,000 strings are one allocation, not 100,000).

use super::Decline;
use super::chunks::Chunks;
use super::xml::{self, next_tag};
use std::io::Read;

/// The strings, end to end, and where each ends.
#[derive(Debug, Default)]
pub struct SharedStrings {
    text: String,
    ends: Vec<usize>,
}

impl SharedStrings {
    /// String `i` (`None`: no such index).
    pub fn get(&self, i: usize) -> Option<&str> {
        let end = *self.ends.get(i)?;
        let start = if i == 0 { 0 } else { self.ends[i - 1] };
        Some(&self.text[start..end])
    }

    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// Read `sharedStrings.xml`: the `si` items of the `sst` element, in
    /// order (streamed, one region of whole items at a time).
    pub fn read(part: impl Read) -> Result<SharedStrings, Decline> {
        let mut chunks = Chunks::new(part, b"</si>");
        let mut table = SharedStrings::default();
        let mut in_sst = false;
        while let Some(region) = chunks.next_region()? {
            let mut pos = 0;
            loop {
                // The plain item, `<si><t>text</t></si>`, without the general
                // scanner.
                let rest = &region[pos..];
                if in_sst && rest.starts_with(b"<si><t>") {
                    let lt = 7 + memchr::memchr(b'<', &rest[7..]).ok_or(Decline)?;
                    let raw = &rest[7..lt];
                    if rest[lt..].starts_with(b"</t></si>")
                        && memchr::memchr2(b'&', b'\r', raw).is_none()
                    {
                        let text = std::str::from_utf8(raw).map_err(|_| Decline)?;
                        xml::unescape_x(text.trim_matches([' ', '\t', '\n']), &mut table.text);
                        table.ends.push(table.text.len());
                        pos += lt + 9;
                        continue;
                    }
                }
                let Some(t) = next_tag(region, &mut pos)? else {
                    break;
                };
                match (in_sst, t.local, t.end) {
                    (false, b"sst", false) if t.empty => return Ok(table),
                    (false, b"sst", false) => in_sst = true,
                    (true, b"si", false) => {
                        if !t.empty {
                            rich_text(region, &mut pos, b"si", &mut table.text)?;
                        }
                        table.ends.push(table.text.len());
                    }
                    (true, b"sst", true) => return Ok(table),
                    _ => {}
                }
            }
        }
        Err(Decline) // no `</sst>`: a truncated part
    }
}

/// Append the text of a string item (`si`, or an inline string `is`,
/// §18.3.1.53) whose start tag ends at `*pos`, up to its end tag `</closing>`:
/// its `t` elements (§18.4.12) in order, the plain one or the runs' (`r`,
/// §18.4.4), but not the phonetic runs (`rPh`, §18.4.6). Each `t` loses its
/// leading and trailing ASCII whitespace unless it has
/// `xml:space="preserve"`, then its `_xHHHH_` escapes: as calamine does.
pub fn rich_text(
    xml: &[u8],
    pos: &mut usize,
    closing: &[u8],
    out: &mut String,
) -> Result<(), Decline> {
    let mut phonetic = false;
    let mut one = String::new();
    while let Some(t) = next_tag(xml, pos)? {
        match (t.local, t.end) {
            (l, true) if l == closing => return Ok(()),
            (b"rPh", false) => phonetic = !t.empty,
            (b"rPh", true) => phonetic = false,
            (b"t", false) if !phonetic => {
                one.clear();
                if !t.empty {
                    xml::decode(xml::text_until_end(xml, pos, b"t")?, &mut one)?;
                }
                let preserve = xml::attr(t.attrs, b"xml:space")? == Some(b"preserve");
                let kept = if preserve {
                    one.as_str()
                } else {
                    one.trim_matches([' ', '\t', '\r', '\n'])
                };
                xml::unescape_x(kept, out);
            }
            _ => {}
        }
    }
    Err(Decline)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(xml: &str) -> Result<Vec<String>, Decline> {
        let t = SharedStrings::read(xml.as_bytes())?;
        Ok((0..t.len())
            .map(|i| t.get(i).unwrap().to_string())
            .collect())
    }

    #[test]
    fn plain_rich_phonetic_and_escaped_items() {
        let sst = r#"<?xml version="1.0"?><sst xmlns="x" count="5"><si><t>plain</t></si><si><r><rPr><b/></rPr><t xml:space="preserve">rich </t></r><r><t>text</t></r></si><si/><si><t>  trimmed&#10;</t><rPh sb="0" eb="1"><t>ふりがな</t></rPh><phoneticPr fontId="1"/></si><si><t xml:space="preserve"> a &amp; b_x000D_ </t></si></sst>"#;
        assert_eq!(
            read(sst).unwrap(),
            ["plain", "rich text", "", "trimmed", " a & b\r "]
        );
        assert_eq!(read("<sst><si><t>x</t></si>").unwrap_err(), Decline);
        assert_eq!(
            read("<sst><si><t><![CDATA[x]]></t></si></sst>").unwrap_err(),
            Decline
        );
        assert_eq!(read("<sst/>").unwrap(), Vec::<String>::new());
    }
}
