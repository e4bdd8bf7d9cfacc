//! Decoding: the bytes of a matrix file as text (UTF-8, or a clear error
//! naming the first invalid byte), and the line-level scans that run before
//! CSV parsing (newline count, an unclosed quote, one source line).

use super::*;

pub(super) fn decode<'a>(path: &Path, bytes: &'a [u8]) -> Result<&'a str, FileError> {
    if bytes.iter().all(|b| b.is_ascii_whitespace()) {
        return Err(FileError::new(path, "the file is empty").help(
            "a matrix needs a header row with `case` and `solver` columns, then one row per case",
        ));
    }
    std::str::from_utf8(bytes).map_err(|e| {
        let good = &bytes[..e.valid_up_to()];
        let line = good.iter().filter(|&&b| b == b'\n').count() as u64 + 1;
        let line_start = good.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let prefix = String::from_utf8_lossy(&good[line_start..]);
        // Columns are counted without the BOM, as everywhere else.
        let prefix = prefix.strip_prefix('\u{feff}').unwrap_or(&prefix);
        let rest_end = bytes[line_start..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |i| line_start + i);
        FileError::new(
            path,
            format!("invalid UTF-8 (byte 0x{:02X})", bytes[e.valid_up_to()]),
        )
        .at(Location {
            line,
            column: prefix.chars().count() + 1,
            source_line: String::from_utf8_lossy(&bytes[line_start..rest_end])
                .trim_end()
                .to_string(),
            width: 1,
        })
        .help("save the file as UTF-8 (in Excel: \"CSV UTF-8 (comma delimited)\")")
    })
}

/// The line `line` (1-based) of `text`, without its line end.
pub(super) fn source_line_of(text: &str, line: u64) -> &str {
    text.split('\n')
        .nth(line.saturating_sub(1) as usize)
        .unwrap_or("")
        .trim_end_matches('\r')
}

/// Number of line feeds in `bytes` (LF and CRLF files alike).
pub(super) fn count_newlines(bytes: &[u8]) -> u64 {
    memchr::memchr_iter(b'\n', bytes).count() as u64
}

/// The line and character column of the first quote left open at the end of
/// the file (RFC 4180 quoting; `#` comment lines are skipped), if any.
pub(super) fn unclosed_quote(text: &str) -> Option<(u64, usize)> {
    // Bytes, not chars: the quote, the line feed and `#` are ASCII, so only
    // the open quote's column needs the text decoded.
    let bytes = text.as_bytes();
    let mut open: Option<usize> = None;
    let mut at = 0;
    while at < bytes.len() {
        if open.is_none() && bytes[at] == b'#' {
            // A comment line: quotes in it open nothing.
            at = memchr::memchr(b'\n', &bytes[at..]).map_or(bytes.len(), |i| at + i + 1);
            continue;
        }
        // Up to the end of the line, a quote toggling at a time; a line
        // feed inside quotes is part of the field.
        loop {
            let Some(i) = memchr::memchr2(b'"', b'\n', &bytes[at..]) else {
                at = bytes.len();
                break;
            };
            let p = at + i;
            at = p + 1;
            if bytes[p] == b'"' {
                open = if open.is_some() { None } else { Some(p) };
            } else if open.is_none() {
                break;
            }
        }
    }
    open.map(|p| {
        let line_start = memchr::memrchr(b'\n', &bytes[..p]).map_or(0, |i| i + 1);
        (
            count_newlines(&bytes[..p]) + 1,
            text[line_start..=p].chars().count(),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quote scan as first written, a char at a time: the oracle.
    fn unclosed_quote_by_chars(text: &str) -> Option<(u64, usize)> {
        let (mut line, mut col) = (1u64, 0usize);
        let mut open: Option<(u64, usize)> = None;
        let mut at_line_start = true;
        let mut in_comment = false;
        for c in text.chars() {
            col += 1;
            if c == '\n' {
                line += 1;
                col = 0;
                at_line_start = open.is_none();
                in_comment = false;
                continue;
            }
            if in_comment {
                continue;
            }
            if at_line_start && c == '#' {
                in_comment = true;
                continue;
            }
            at_line_start = false;
            if c == '"' {
                open = match open {
                    Some(_) => None,
                    None => Some((line, col)),
                };
            }
        }
        open
    }

    #[test]
    fn an_open_quote_is_found_where_it_opens() {
        assert_eq!(unclosed_quote("a,b\n\"x\ny"), Some((2, 1)));
        assert_eq!(unclosed_quote("a,b\n\"x\"\ny"), None);
        assert_eq!(unclosed_quote("# it's \"\na,é\"b"), Some((2, 4)));
        assert_eq!(unclosed_quote("\"a\n# in quotes\"\n\"b"), Some((3, 1)));
    }

    proptest::proptest! {
        #[test]
        fn the_byte_scan_agrees_with_the_char_scan(text in "[a#\"\n\r é,]{0,40}") {
            proptest::prop_assert_eq!(unclosed_quote(&text), unclosed_quote_by_chars(&text));
        }
    }
}
