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
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "error: {}", self.message)?;
        write!(f, "  --> {}", self.position())?;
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
                let caret_pad: String = " ".repeat(l.column - 1);
                // Underline no further than the snippet shows.
                let room = SNIPPET_MAX_CHARS.saturating_sub(l.column - 1).max(1);
                write!(
                    f,
                    "\n {pad} | {caret_pad}{}",
                    "^".repeat(l.width.clamp(1, room))
                )?;
            }
        }
        if let Some(h) = &self.help {
            write!(f, "\n   = help: {h}")?;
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

/// Make a source line safe to print: control characters become `�`, very long
/// lines are cut with an ellipsis.
fn printable(line: &str) -> String {
    let mut out: String = line
        .chars()
        .take(SNIPPET_MAX_CHARS)
        .map(|c| {
            if c.is_control() && c != '\t' {
                '\u{fffd}'
            } else {
                c
            }
        })
        .collect();
    if line.chars().count() > SNIPPET_MAX_CHARS {
        out.push('…');
    }
    out
}

/// Quote user text in a message: shortened, control characters replaced.
pub fn quote(text: &str) -> String {
    const MAX: usize = 60;
    let mut q: String = text
        .chars()
        .take(MAX)
        .map(|c| if c.is_control() { '\u{fffd}' } else { c })
        .collect();
    if text.chars().count() > MAX {
        q.push('…');
    }
    format!("`{q}`")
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
