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
    /// Items longer than the cell limit, by index, with their XML length:
    /// kept out of the arena, and an error at the first cell that uses one.
    long: Vec<(usize, u64)>,
}

/// Why a shared string cannot be given.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StringRef {
    /// No such index.
    Missing,
    /// The item is longer than the cell limit (its length in bytes, at least).
    Long(u64),
}

impl SharedStrings {
    /// String `i`.
    #[inline]
    pub fn get(&self, i: usize) -> Result<&str, StringRef> {
        let end = *self.ends.get(i).ok_or(StringRef::Missing)?;
        let start = if i == 0 { 0 } else { self.ends[i - 1] };
        if start == end
            && let Ok(k) = self.long.binary_search_by_key(&i, |l| l.0)
        {
            return Err(StringRef::Long(self.long[k].1));
        }
        Ok(&self.text[start..end])
    }

    /// A table of `n` empty items: its size only, for checking indices
    /// against a table this reader cannot read.
    pub fn blank(n: usize) -> SharedStrings {
        SharedStrings {
            ends: vec![0; n],
            ..SharedStrings::default()
        }
    }

    /// How many items the table has.
    pub fn count(&self) -> usize {
        self.ends.len()
    }

    /// Read `sharedStrings.xml`: the `si` items of the `sst` element, in
    /// order (streamed, one region of whole items at a time). An item
    /// longer than `max_item` bytes of text, or than `region_limit` bytes of
    /// XML, is not kept (see [`StringRef::Long`]).
    pub fn read(
        part: impl Read,
        max_item: usize,
        region_limit: usize,
    ) -> Result<SharedStrings, Decline> {
        let mut chunks = Chunks::new(part, b"</si>").with_limit(region_limit);
        let mut table = SharedStrings::default();
        let mut in_sst = false;
        loop {
            let read = chunks.next_region().map(|r| r.is_some());
            match read {
                Ok(true) => {}
                Ok(false) => break,
                Err(_) if chunks.overlong => {
                    // One item fills the region: skip it in bounded memory.
                    in_sst |= memchr::memmem::find(chunks.partial(), b"<sst").is_some();
                    let skipped = chunks.skip_past_boundary()?;
                    table.long.push((table.ends.len(), skipped));
                    table.ends.push(table.text.len());
                    continue;
                }
                Err(d) => return Err(d),
            }
            let region = chunks.region();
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
                        table.end_item(max_item);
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
                        table.end_item(max_item);
                    }
                    (true, b"sst", true) => return Ok(table),
                    _ => {}
                }
            }
        }
        Err(Decline) // no `</sst>`: a truncated part
    }

    /// Close the item just appended; one over `max_item` bytes is dropped
    /// from the arena and remembered as long.
    #[inline]
    fn end_item(&mut self, max_item: usize) {
        let start = self.ends.last().copied().unwrap_or(0);
        let len = self.text.len() - start;
        if len > max_item {
            self.text.truncate(start);
            self.long.push((self.ends.len(), len as u64));
        }
        self.ends.push(self.text.len());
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
        let t = SharedStrings::read(xml.as_bytes(), 1 << 20, 1 << 26)?;
        Ok((0..t.count())
            .map(|i| t.get(i).unwrap().to_string())
            .collect())
    }

    #[test]
    fn items_over_the_cell_limit_are_not_kept_and_say_so() {
        let long = "y".repeat(600_000);
        let sst = format!(
            "<sst><si><t>a</t></si><si><t>{long}</t></si><si><r><t>{long}</t></r></si><si><t>b</t></si></sst>"
        );
        // Within the limit: every item as it is.
        let t = SharedStrings::read(sst.as_bytes(), 600_000, 1 << 26).unwrap();
        assert_eq!(t.get(1), Ok(long.as_str()));
        // Over it: plain and rich items alike are long, the others stay.
        let t = SharedStrings::read(sst.as_bytes(), 599_999, 1 << 26).unwrap();
        assert_eq!(t.count(), 4);
        assert_eq!(t.get(0), Ok("a"));
        assert_eq!(t.get(1), Err(StringRef::Long(600_000)));
        assert_eq!(t.get(2), Err(StringRef::Long(600_000)));
        assert_eq!(t.get(3), Ok("b"));
        assert_eq!(t.get(4), Err(StringRef::Missing));
        assert!(t.text.len() < 10, "the long items are not held");
        // An item longer than a region is skipped without being held.
        let t = SharedStrings::read(sst.as_bytes(), 1 << 20, 1 << 18).unwrap();
        assert_eq!(t.count(), 4);
        assert!(matches!(t.get(1), Err(StringRef::Long(n)) if n >= 600_000));
        assert_eq!(t.get(3), Ok("b"));
        // An empty item is not long.
        let t = SharedStrings::read("<sst><si/><si><t>c</t></si></sst>".as_bytes(), 0, 1 << 26)
            .unwrap();
        assert_eq!(t.get(0), Ok(""));
        assert_eq!(t.get(1), Err(StringRef::Long(1)));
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
