//! Escaping user text for each output context. Strings from CSV files reach
//! HTML, SVG, XML and Markdown; each sink escapes through these functions.

/// Escape for XML/HTML text and attribute values; control characters other
/// than tab and newline (not allowed in XML 1.0) become U+FFFD.
pub fn xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            '\t' | '\n' => out.push(c),
            c if c.is_control() => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

/// Escape text for Markdown (CommonMark with GitHub's tables,
/// strikethrough and math), for any inline place: a table cell, a list
/// item, a heading. The text renders as it is written: each ASCII character
/// that can start markup (backslash, backtick, `*`, `_`, `[`, `]`, `<`,
/// `>`, `&`, `|`, `#`, `~`, `$`) is backslash-escaped, so `&` never starts
/// an entity and `<` never starts HTML, and a leading list marker (`-`,
/// `+`, `=`, `1.`) is escaped too; leading white space is dropped (it would
/// make a code block), line breaks and tabs become spaces, other control
/// characters U+FFFD. Nothing is HTML-escaped: Markdown is not HTML, and an
/// entity with its `#` escaped (`&\#39;`) renders as its own text.
pub fn markdown(s: &str) -> String {
    let s = s.trim_start();
    let mut out = String::with_capacity(s.len() + 8);
    // A leading ordered-list marker: digits, then `.` or `)`.
    let digits = s.bytes().take_while(u8::is_ascii_digit).count();
    let ordered = digits > 0 && matches!(s.as_bytes().get(digits), Some(b'.' | b')'));
    for (i, c) in s.char_indices() {
        match c {
            '\\' | '`' | '*' | '_' | '[' | ']' | '<' | '>' | '&' | '|' | '#' | '~' | '$' => {
                out.push('\\');
                out.push(c);
            }
            '-' | '+' | '=' if i == 0 => {
                out.push('\\');
                out.push(c);
            }
            '.' | ')' if ordered && i == digits => {
                out.push('\\');
                out.push(c);
            }
            '\n' | '\r' | '\t' => out.push(' '),
            c if c.is_control() => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

/// `s` as a Markdown code span (a name shown in backticks): a fence longer
/// than any run of backticks inside, padded with a space where the text
/// starts or ends with a backtick or a space. Inside a code span backslashes
/// are literal, so the text is not [`markdown`]-escaped; line breaks and
/// tabs become spaces and other control characters U+FFFD. Not for table
/// cells, where GitHub splits a cell at every unescaped `|`.
pub fn markdown_code(s: &str) -> String {
    let text: String = s
        .chars()
        .map(|c| match c {
            '\n' | '\r' | '\t' => ' ',
            c if c.is_control() => '\u{fffd}',
            c => c,
        })
        .collect();
    let mut longest = 0;
    let mut run = 0;
    for c in text.chars() {
        run = if c == '`' { run + 1 } else { 0 };
        longest = longest.max(run);
    }
    let fence = "`".repeat(longest + 1);
    if text.is_empty() {
        return "` `".into();
    }
    let pad = text.starts_with(['`', ' ']) || text.ends_with(['`', ' ']);
    let pad = if pad { " " } else { "" };
    format!("{fence}{pad}{text}{pad}{fence}")
}

/// Control characters other than tab and newline become U+FFFD (for pages
/// and charts, where they are not valid).
pub fn replace_controls(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() && c != '\n' && c != '\t' {
                '\u{fffd}'
            } else {
                c
            }
        })
        .collect()
}

/// A name or value from an input file, for a terminal: control and
/// bidirectional formatting characters shown as escapes (`\x1b`, `\n`,
/// `\u{9b}`, see [`crate::matrix::error::visible`]), so it can neither send
/// escape sequences nor forge a line of output.
pub fn terminal(s: &str) -> String {
    crate::matrix::error::visible(s).into_owned()
}

/// A whole message of ours (which may quote input text), for a terminal: as
/// [`terminal`], but its tabs and line breaks are kept.
pub fn terminal_lines(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if c == '\n' || c == '\t' {
            out.push(c);
        } else {
            crate::matrix::error::push_visible(&mut out, c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes() {
        assert_eq!(
            xml("<a href=\"x\">&'"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;"
        );
        assert_eq!(xml("a\u{1b}[31m"), "a\u{fffd}[31m");
        assert_eq!(markdown("a|b*c"), "a\\|b\\*c");
        assert_eq!(replace_controls("x\u{1b}[2J\n"), "x\u{fffd}[2J\n");
        assert_eq!(terminal("x\u{1b}[2J\n\u{9b}"), "x\\x1b[2J\\n\\u{9b}");
        assert_eq!(terminal_lines("a\u{7}\n\tb"), "a\\x07\n\tb");
    }

    #[test]
    fn markdown_escapes_markup_and_writes_no_entity() {
        assert_eq!(markdown("Chi's <= 1300 [lbf]"), "Chi's \\<= 1300 \\[lbf\\]");
        assert_eq!(markdown("a & b"), "a \\& b");
        assert_eq!(markdown("&#39;"), "\\&\\#39;");
        assert_eq!(markdown("- x"), "\\- x");
        assert_eq!(markdown("  12. x"), "12\\. x");
        assert_eq!(markdown("x - 1. y"), "x - 1. y", "only a leading marker");
        assert_eq!(markdown("a\nb\tc\u{1b}"), "a b c\u{fffd}");
        assert_eq!(markdown("~~$x$~~"), "\\~\\~\\$x\\$\\~\\~");
    }

    #[test]
    fn markdown_code_spans_hold_any_name() {
        assert_eq!(markdown_code("parachute.two_body"), "`parachute.two_body`");
        assert_eq!(markdown_code("a`b"), "``a`b``");
        assert_eq!(markdown_code("`a"), "`` `a ``");
        assert_eq!(markdown_code("a\nb"), "`a b`");
        assert_eq!(markdown_code(""), "` `");
    }
}
