//! Just enough XML 1.0 (W3C, fifth edition) to read the SpreadsheetML parts
//! of an .xlsx package: tags, attributes, character data with the five
//! predefined entities and character references (§4.6, §4.1), and Excel's
//! `_xHHHH_` escapes (ECMA-376 Part 1 §22.9.2.19, ST_Xstring). Anything
//! else (a DOCTYPE, CDATA, a carriage return, a malformed tag) is
//! [`Decline`]d: calamine then reads the file, so a construct this reader
//! does not know never reads differently, it is only read more slowly.

use super::Decline;

/// One tag of a part, found by [`next_tag`].
#[derive(Debug, Clone, Copy)]
pub struct Tag<'a> {
    /// The local name (after any namespace prefix).
    pub local: &'a [u8],
    /// The raw attribute text of a start tag (empty for an end tag).
    pub attrs: &'a [u8],
    /// `</…>`.
    pub end: bool,
    /// `<…/>`: a start tag that is also its end.
    pub empty: bool,
}

/// The next tag at or after `*pos` in `xml` (comments and processing
/// instructions are skipped), `Ok(None)` when no `<` is left; `*pos` moves
/// past the tag. Text between tags is skipped: the callers read the text of
/// the elements that have some with [`text_until_end`].
pub fn next_tag<'a>(xml: &'a [u8], pos: &mut usize) -> Result<Option<Tag<'a>>, Decline> {
    loop {
        let lt = if xml.get(*pos) == Some(&b'<') {
            Some(0)
        } else {
            memchr::memchr(b'<', &xml[*pos..])
        };
        let Some(lt) = lt else {
            *pos = xml.len();
            return Ok(None);
        };
        let start = *pos + lt + 1;
        let rest = &xml[start..];
        if rest.starts_with(b"?") {
            *pos = start + find(rest, b"?>")? + 2;
            continue;
        }
        if rest.starts_with(b"!--") {
            *pos = start + find(rest, b"-->")? + 3;
            continue;
        }
        if rest.starts_with(b"!") {
            return Err(Decline); // DOCTYPE, CDATA
        }
        let end = rest.first() == Some(&b'/');
        let name_start = start + usize::from(end);
        let mut i = name_start;
        while i < xml.len() && !matches!(xml[i], b' ' | b'\t' | b'\n' | b'\r' | b'/' | b'>') {
            i += 1;
        }
        let name = &xml[name_start..i];
        if name.is_empty() {
            return Err(Decline);
        }
        // The tag ends at the first `>` outside a quoted attribute value.
        let attrs_start = i;
        let mut quote = 0u8;
        while i < xml.len() {
            match xml[i] {
                b'"' | b'\'' if quote == 0 => quote = xml[i],
                q if q == quote => quote = 0,
                b'>' if quote == 0 => break,
                _ => {}
            }
            i += 1;
        }
        if i >= xml.len() {
            return Err(Decline);
        }
        let empty = !end && xml[i - 1] == b'/' && i > attrs_start;
        let attrs = &xml[attrs_start..if empty { i - 1 } else { i }];
        *pos = i + 1;
        let local = match memchr::memrchr(b':', name) {
            Some(c) => &name[c + 1..],
            None => name,
        };
        return Ok(Some(Tag {
            local,
            attrs: if end { &[] } else { attrs },
            end,
            empty,
        }));
    }
}

fn find(hay: &[u8], needle: &[u8]) -> Result<usize, Decline> {
    memchr::memmem::find(hay, needle).ok_or(Decline)
}

/// The raw text from `*pos` to the next `<`, which must start the end tag
/// `</local>` of the element whose content it is; `*pos` moves past it.
pub fn text_until_end<'a>(
    xml: &'a [u8],
    pos: &mut usize,
    local: &[u8],
) -> Result<&'a [u8], Decline> {
    let start = *pos;
    let lt = start + memchr::memchr(b'<', &xml[start..]).ok_or(Decline)?;
    if xml.get(lt + 1) != Some(&b'/') {
        return Err(Decline); // markup inside the text (a comment, CDATA)
    }
    let mut after = lt;
    match next_tag(xml, &mut after)? {
        Some(t) if t.end && t.local == local => {}
        _ => return Err(Decline),
    }
    *pos = after;
    Ok(&xml[start..lt])
}

/// Skip to just after the end tag whose local name is `local` (the element's
/// content holds no such tag: SpreadsheetML's `<f>`, `<v>` and `<is>` do not
/// nest themselves).
pub fn skip_to_end(xml: &[u8], pos: &mut usize, local: &[u8]) -> Result<(), Decline> {
    while let Some(t) = next_tag(xml, pos)? {
        if t.end && t.local == local {
            return Ok(());
        }
    }
    Err(Decline)
}

/// The raw value of attribute `key` (matched on its whole name, prefix
/// included) in a start tag's attribute text.
pub fn attr<'a>(attrs: &'a [u8], key: &[u8]) -> Result<Option<&'a [u8]>, Decline> {
    let mut it = Attrs { rest: attrs };
    while let Some((k, v)) = it.next_attr()? {
        if k == key {
            return Ok(Some(v));
        }
    }
    Ok(None)
}

/// An attribute: its name and raw value.
pub type Attr<'a> = (&'a [u8], &'a [u8]);

/// The attributes of a start tag, in order.
pub struct Attrs<'a> {
    pub rest: &'a [u8],
}

impl<'a> Attrs<'a> {
    /// The next `(name, raw value)`.
    pub fn next_attr(&mut self) -> Result<Option<Attr<'a>>, Decline> {
        let r = self.rest.trim_ascii_start();
        if r.is_empty() {
            return Ok(None);
        }
        let eq = memchr::memchr(b'=', r).ok_or(Decline)?;
        let key = r[..eq].trim_ascii_end();
        let after = r[eq + 1..].trim_ascii_start();
        let q = *after.first().ok_or(Decline)?;
        if q != b'"' && q != b'\'' {
            return Err(Decline);
        }
        let close = memchr::memchr(q, &after[1..]).ok_or(Decline)?;
        self.rest = &after[close + 2..];
        Ok(Some((key, &after[1..close + 1])))
    }
}

/// Append raw character data or an attribute value to `out`, replacing the
/// predefined entities and character references. A carriage return (which
/// XML would turn into a line feed) and unknown entities are declined.
pub fn decode(raw: &[u8], out: &mut String) -> Result<(), Decline> {
    let text = std::str::from_utf8(raw).map_err(|_| Decline)?;
    if memchr::memchr(b'\r', raw).is_some() {
        return Err(Decline);
    }
    let mut rest = text;
    while let Some(amp) = rest.find('&') {
        out.push_str(&rest[..amp]);
        let after = &rest[amp + 1..];
        let semi = after.find(';').ok_or(Decline)?;
        let name = &after[..semi];
        match name {
            "lt" => out.push('<'),
            "gt" => out.push('>'),
            "amp" => out.push('&'),
            "apos" => out.push('\''),
            "quot" => out.push('"'),
            _ => {
                let code = if let Some(hex) = name.strip_prefix("#x") {
                    u32::from_str_radix(hex, 16)
                } else if let Some(dec) = name.strip_prefix('#') {
                    dec.parse()
                } else {
                    return Err(Decline);
                };
                let c = code.ok().and_then(char::from_u32).ok_or(Decline)?;
                if c == '\0' || name[1..].starts_with(['+', '-']) {
                    return Err(Decline);
                }
                out.push(c);
            }
        }
        rest = &after[semi + 1..];
    }
    out.push_str(rest);
    Ok(())
}

/// Replace Excel's `_xHHHH_` escapes (a UTF-16 code unit in hex; Excel
/// writes a carriage return as `_x000D_` and a literal `_x000D_` as
/// `_x005F_x000D_`) as calamine does: a surrogate pair becomes its
/// character, a lone surrogate U+FFFD. ECMA-376 Part 1 §22.9.2.19.
pub fn unescape_x(s: &str, out: &mut String) {
    let (mut copied, mut next) = (0, find_escape(s, 0));
    while let Some((index, unit)) = next {
        out.push_str(&s[copied..index]);
        let mut end = index + 7;
        match unit {
            0xD800..=0xDBFF => match parse_escape(s, end) {
                Some(low @ 0xDC00..=0xDFFF) => {
                    let c =
                        0x10000 + ((u32::from(unit) - 0xD800) << 10) + (u32::from(low) - 0xDC00);
                    out.push(char::from_u32(c).unwrap_or(char::REPLACEMENT_CHARACTER));
                    end += 7;
                }
                _ => out.push(char::REPLACEMENT_CHARACTER),
            },
            0xDC00..=0xDFFF => out.push(char::REPLACEMENT_CHARACTER),
            _ => out.push(char::from_u32(u32::from(unit)).unwrap_or(char::REPLACEMENT_CHARACTER)),
        }
        copied = end;
        next = find_escape(s, end);
    }
    out.push_str(&s[copied..]);
}

fn find_escape(s: &str, mut start: usize) -> Option<(usize, u16)> {
    while let Some(offset) = s.get(start..)?.find('_') {
        let index = start + offset;
        if let Some(unit) = parse_escape(s, index) {
            return Some((index, unit));
        }
        start = index + 1;
    }
    None
}

fn parse_escape(s: &str, index: usize) -> Option<u16> {
    let b = s.as_bytes().get(index..index + 7)?;
    if b[0] != b'_' || b[1] != b'x' || b[6] != b'_' || !b[2..6].iter().all(u8::is_ascii_hexdigit) {
        return None;
    }
    u16::from_str_radix(std::str::from_utf8(&b[2..6]).ok()?, 16).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tags_attributes_and_text() {
        let xml = br#"<?xml version="1.0"?><!-- c --><x:row r="2" a='>'><c r="A2"/></x:row>"#;
        let mut pos = 0;
        let t = next_tag(xml, &mut pos).unwrap().unwrap();
        assert_eq!((t.local, t.end, t.empty), (&b"row"[..], false, false));
        assert_eq!(attr(t.attrs, b"a").unwrap(), Some(&b">"[..]));
        assert_eq!(attr(t.attrs, b"r").unwrap(), Some(&b"2"[..]));
        assert_eq!(attr(t.attrs, b"s").unwrap(), None);
        let t = next_tag(xml, &mut pos).unwrap().unwrap();
        assert!(t.empty && t.local == b"c");
        let t = next_tag(xml, &mut pos).unwrap().unwrap();
        assert!(t.end && t.local == b"row");
        assert!(next_tag(xml, &mut pos).unwrap().is_none());
        assert!(next_tag(b"<!DOCTYPE x>", &mut 0).is_err());
        assert!(next_tag(b"<c r=\"A1\"", &mut 0).is_err());
        let mut pos = 0;
        assert_eq!(text_until_end(b"1.5</v>x", &mut pos, b"v").unwrap(), b"1.5");
        assert_eq!(pos, 7);
        assert!(text_until_end(b"1<!-- -->5</v>", &mut 0, b"v").is_err());
        assert!(text_until_end(b"1</f>", &mut 0, b"v").is_err());
        assert!(text_until_end(b"15", &mut 0, b"v").is_err());
    }

    #[test]
    fn entities_and_character_references() {
        let mut s = String::new();
        decode(b"a&amp;b&lt;&gt;&quot;&apos;&#233;&#x263A;", &mut s).unwrap();
        assert_eq!(s, "a&b<>\"'\u{e9}\u{263a}");
        for bad in [
            &b"&nbsp;"[..],
            b"&#0;",
            b"&amp",
            b"a\r\nb",
            b"\xff",
            b"&#xD800;",
        ] {
            assert!(decode(bad, &mut String::new()).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn excel_escapes() {
        for (raw, want) in [
            ("a_x000D_b", "a\rb"),
            ("_x005F_x000D_", "_x000D_"),
            ("_xD83D__xDCF7_", "\u{1f4f7}"),
            ("_xD83D_", "\u{fffd}"),
            ("_xDCF7_x", "\u{fffd}x"),
            ("max_x", "max_x"),
            ("_x12G4_", "_x12G4_"),
        ] {
            let mut s = String::from("<");
            unescape_x(raw, &mut s);
            assert_eq!(s, format!("<{want}"), "{raw}");
        }
    }
}
