//! File-level diagnostics: errors that stop a run before any solving.
//!
//! Every [`FileError`] names the file, the line and the column, quotes the
//! offending text and says what would be accepted, in the style of rustc and
//! ripgrep:
//!
//! ```text
//! error: unknown unit `furlong` in the header of column 3 (`n`)
//!   --> inputs/bad.csv:3:13
//!    |
//!  3 | case,solver,n [furlong]
//!    |             ^^^^^^^^^^^
//!    = help: accepted units for dimensionless quantity: -, 1, %
//! ```

use std::borrow::Cow;
use std::fmt;
use std::path::{Path, PathBuf};

/// Where in a file something is: 1-based line, 1-based character column.
///
/// In a workbook ([`FileError::sheet`] set) `line` is the 1-based row and
/// `column` the 1-based column of the cell, and `source_line` the cell's
/// content; the position then reads `book.xlsx[Fig 3]!D7`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    pub line: u64,
    /// 1-based character column of the start of the offending text (0 = whole line).
    pub column: usize,
    /// The source line, for the snippet (may be empty when not available).
    pub source_line: String,
    /// Width in characters of the span to underline (≥ 1 when `column` > 0).
    pub width: usize,
}

/// A problem with a whole matrix file. The run stops with exit 2.
#[derive(Debug, Clone, PartialEq)]
pub struct FileError {
    pub file: PathBuf,
    /// The worksheet, when the file is a workbook (boxed: errors travel in
    /// `Result`s, so they are kept small).
    pub sheet: Option<Box<String>>,
    pub location: Option<Location>,
    pub message: String,
    pub help: Option<Box<str>>,
}

impl FileError {
    pub fn new(file: &Path, message: impl Into<String>) -> Self {
        FileError {
            file: file.to_path_buf(),
            sheet: None,
            location: None,
            message: message.into(),
            help: None,
        }
    }

    pub fn at(mut self, location: Location) -> Self {
        self.location = Some(location);
        self
    }

    pub fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into().into_boxed_str());
        self
    }

    /// The error is about worksheet `sheet` of a workbook.
    pub fn in_sheet(mut self, sheet: &str) -> Self {
        self.sheet = Some(Box::new(sheet.to_string()));
        self
    }

    /// `file:line:column` (or just `file`), as editors and CI annotations want;
    /// in a workbook `book.xlsx[Sheet]!D7` (a cell), `book.xlsx[Sheet]!7:7` (a
    /// row) or `book.xlsx[Sheet]`, as spreadsheet users write cell references.
    pub fn position(&self) -> String {
        if let Some(sheet) = &self.sheet {
            let book = format!("{}[{sheet}]", self.file.display());
            return match &self.location {
                Some(l) if l.column > 0 => format!("{book}!{}", cell_name(l.line, l.column)),
                Some(l) => format!("{book}!{0}:{0}", l.line),
                None => book,
            };
        }
        match &self.location {
            Some(l) if l.column > 0 => format!("{}:{}:{}", self.file.display(), l.line, l.column),
            Some(l) => format!("{}:{}", self.file.display(), l.line),
            None => self.file.display().to_string(),
        }
    }
}

impl std::error::Error for FileError {}

impl fmt::Display for FileError {
    /// Every piece of text that came from a file (its name, the sheet, the
    /// snippet, quoted values in the message) is shown [`visible`]: the only
    /// line breaks are the snippet's own.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "error: {}", visible(&self.message))?;
        write!(f, "  --> {}", visible(&self.position()))?;
        if let Some(l) = &self.location
            && !l.source_line.is_empty()
            && self.sheet.is_some()
        {
            // A cell: its name in the gutter, its whole content underlined.
            let name = cell_name(l.line, l.column);
            let pad = " ".repeat(name.chars().count());
            let shown = printable(&l.source_line);
            let width = shown.chars().count().clamp(1, SNIPPET_MAX_CHARS);
            write!(
                f,
                "\n {pad} |\n {name} | {shown}\n {pad} | {}",
                "^".repeat(width)
            )?;
        } else if let Some(l) = &self.location
            && !l.source_line.is_empty()
        {
            let gutter = l.line.to_string().len();
            let pad = " ".repeat(gutter);
            let shown = printable(&l.source_line);
            write!(f, "\n {pad} |\n {} | {}", l.line, shown)?;
            if l.column > 0 {
                // Columns count the file's characters; an escaped one is
                // shown wider, so the caret goes under what is shown.
                let before: String = l.source_line.chars().take(l.column - 1).collect();
                let spanned: String = l
                    .source_line
                    .chars()
                    .skip(l.column - 1)
                    .take(l.width.max(1))
                    .collect();
                let at = visible(&before).chars().count();
                let wide = visible(&spanned).chars().count().max(l.width);
                let caret_pad: String = " ".repeat(at);
                // Underline no further than the snippet shows.
                let room = SNIPPET_MAX_CHARS.saturating_sub(at).max(1);
                write!(
                    f,
                    "\n {pad} | {caret_pad}{}",
                    "^".repeat(wide.clamp(1, room))
                )?;
            }
        }
        if let Some(h) = &self.help {
            write!(f, "\n   = help: {}", visible(h))?;
        }
        Ok(())
    }
}

/// A cell's A1 name from its 1-based row and column: (7, 4) → `D7`.
pub fn cell_name(row: u64, column: usize) -> String {
    let mut letters = Vec::new();
    let mut c = column;
    while c > 0 {
        let rem = (c - 1) % 26;
        letters.push(b'A' + rem as u8);
        c = (c - 1) / 26;
    }
    letters.reverse();
    format!("{}{row}", String::from_utf8_lossy(&letters))
}

/// Lines longer than this are shortened in snippets so a 10 MB cell does not
/// flood the terminal.
const SNIPPET_MAX_CHARS: usize = 200;

/// Make a source line safe to print: shown [`visible`], very long lines cut
/// with an ellipsis.
fn printable(line: &str) -> String {
    let mut out = String::new();
    for c in line.chars().take(SNIPPET_MAX_CHARS) {
        push_visible(&mut out, c);
    }
    if line.chars().count() > SNIPPET_MAX_CHARS {
        out.push('…');
    }
    out
}

/// Quote user text in a message: shortened, shown [`visible`].
pub fn quote(text: &str) -> String {
    const MAX: usize = 60;
    let mut q = String::from("`");
    for c in text.chars().take(MAX) {
        push_visible(&mut q, c);
    }
    if text.chars().count() > MAX {
        q.push('…');
    }
    q.push('`');
    q
}

/// Text from an input file (a file, sheet or column name, a cell) made safe
/// for a terminal and unable to forge a line: every control character (C0,
/// DEL, C1) and every bidirectional formatting character is written as a
/// visible escape, `\n`, `\t`, `\r`, `\x1b`, `\u{9b}`, `\u{202e}`; all else
/// (backslashes too) is kept.
pub fn visible(s: &str) -> Cow<'_, str> {
    if !s.chars().any(needs_escape) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        push_visible(&mut out, c);
    }
    Cow::Owned(out)
}

/// Whether [`visible`] writes `c` as an escape.
pub fn needs_escape(c: char) -> bool {
    c.is_control()
        || matches!(
            c,
            '\u{061c}' | '\u{200e}' | '\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}'
        )
}

/// Push `c` onto `out`, escaped as [`visible`] does.
pub fn push_visible(out: &mut String, c: char) {
    use fmt::Write as _;
    match c {
        '\n' => out.push_str("\\n"),
        '\t' => out.push_str("\\t"),
        '\r' => out.push_str("\\r"),
        c if c <= '\u{7f}' && needs_escape(c) => {
            let _ = write!(out, "\\x{:02x}", c as u32);
        }
        c if needs_escape(c) => {
            let _ = write!(out, "\\u{{{:x}}}", c as u32);
        }
        c => out.push(c),
    }
}

/// The character span `(column, width)` of field `index` (0-based) in a raw CSV
/// line, honouring double quotes. `None` when the line has fewer fields.
pub fn field_span(line: &str, index: usize) -> Option<(usize, usize)> {
    let chars: Vec<char> = line.chars().collect();
    let mut field = 0;
    let mut start = 0;
    let mut in_quotes = false;
    for (i, &c) in chars.iter().enumerate() {
        match c {
            '"' => in_quotes = !in_quotes,
            ',' if !in_quotes => {
                if field == index {
                    return Some((start + 1, (i - start).max(1)));
                }
                field += 1;
                start = i + 1;
            }
            _ => {}
        }
    }
    (field == index).then(|| (start + 1, (chars.len() - start).max(1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_spans_respect_quotes() {
        let line = r#"a,"b,c",d"#;
        assert_eq!(field_span(line, 0), Some((1, 1)));
        assert_eq!(field_span(line, 1), Some((3, 5)));
        assert_eq!(field_span(line, 2), Some((9, 1)));
        assert_eq!(field_span(line, 3), None);
    }

    #[test]
    fn cell_names_are_a1_references() {
        assert_eq!(cell_name(7, 4), "D7");
        assert_eq!(cell_name(1, 26), "Z1");
        assert_eq!(cell_name(1, 27), "AA1");
        assert_eq!(cell_name(3, 702), "ZZ3");
        assert_eq!(cell_name(3, 703), "AAA3");
    }

    #[test]
    fn workbook_errors_name_sheet_and_cell() {
        let e = FileError::new(Path::new("matrices.xlsx"), "bad")
            .in_sheet("Fig 3")
            .at(Location {
                line: 7,
                column: 4,
                source_line: "abc".into(),
                width: 3,
            })
            .help("a number");
        let s = e.to_string();
        assert_eq!(e.position(), "matrices.xlsx[Fig 3]!D7");
        assert!(s.contains(" D7 | abc\n    | ^^^"), "{s}");
        let row = FileError::new(Path::new("m.ods"), "bad")
            .in_sheet("S")
            .at(Location {
                line: 9,
                column: 0,
                source_line: String::new(),
                width: 0,
            });
        assert_eq!(row.position(), "m.ods[S]!9:9");
        assert_eq!(
            FileError::new(Path::new("m.ods"), "x")
                .in_sheet("S")
                .position(),
            "m.ods[S]"
        );
    }

    #[test]
    fn file_text_is_shown_with_visible_escapes() {
        assert_eq!(visible("plain C:\\x"), "plain C:\\x");
        assert_eq!(
            visible("\u{1b}]0;t\u{7}\u{1b}[2J\n\t\r\u{7f}\u{9b}1m\u{202e}"),
            "\\x1b]0;t\\x07\\x1b[2J\\n\\t\\r\\x7f\\u{9b}1m\\u{202e}"
        );
        assert_eq!(quote("a\nb"), "`a\\nb`");
        let e = FileError::new(
            Path::new("b\u{1b}[2J.xlsx"),
            format!("bad {}", quote("\u{7}")),
        )
        .in_sheet("S\nerror: forged")
        .at(Location {
            line: 2,
            column: 3,
            source_line: "x\u{1b}y".into(),
            width: 3,
        })
        .help("h\u{9b}");
        let s = e.to_string();
        assert_eq!(
            s,
            "error: bad `\\x07`\n  --> b\\x1b[2J.xlsx[S\\nerror: forged]!C2\n    |\n C2 | x\\x1by\n    | ^^^^^^\n   = help: h\\u{9b}"
        );
        // In a CSV snippet the caret stays under the text after an escape.
        let e = FileError::new(Path::new("m.csv"), "bad").at(Location {
            line: 1,
            column: 4,
            source_line: "\u{1b}a,bad".into(),
            width: 3,
        });
        let caret = format!("\n   | {}^^^", " ".repeat("\\x1ba,".len()));
        assert!(
            e.to_string().ends_with(&format!(" 1 | \\x1ba,bad{caret}")),
            "{e}"
        );
    }

    #[test]
    fn display_has_position_snippet_and_help() {
        let e = FileError::new(Path::new("m.csv"), "bad thing")
            .at(Location {
                line: 3,
                column: 5,
                source_line: "abc,defg".into(),
                width: 4,
            })
            .help("try this");
        let s = e.to_string();
        assert!(s.contains("m.csv:3:5"), "{s}");
        assert!(s.contains(" 3 | abc,defg"), "{s}");
        assert!(s.contains("    ^^^^"), "{s}");
        assert!(s.contains("help: try this"), "{s}");
    }
}
