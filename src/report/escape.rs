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

/// Escape for a Markdown table cell: HTML-escaped (GitHub renders inline
/// HTML), pipes and backslashes escaped, line breaks folded, and Markdown
/// emphasis/link characters neutralised.
pub fn markdown_cell(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in xml(s).chars() {
        match c {
            '|' => out.push_str("\\|"),
            '\\' | '`' | '*' | '_' | '[' | ']' | '#' => {
                out.push('\\');
                out.push(c);
            }
            '\n' | '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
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
        assert_eq!(markdown_cell("a|b*c"), "a\\|b\\*c");
        assert_eq!(replace_controls("x\u{1b}[2J\n"), "x\u{fffd}[2J\n");
        assert_eq!(terminal("x\u{1b}[2J\n\u{9b}"), "x\\x1b[2J\\n\\u{9b}");
        assert_eq!(terminal_lines("a\u{7}\n\tb"), "a\\x07\n\tb");
    }
}
