//! The full list of differences as CSV — `matrix, case, kind, column, old,
//! new, abs, rel, message` — one line per difference, in the order the
//! summary reads them: per matrix, its column changes, then its cases in the
//! new table's order (added cases, status changes and cells), the removed
//! cases in the old table's order, then its statistics. Values are the
//! tables' own text (shortest round-trip numbers), so nothing is rounded.
//!
//! Written while the tables are compared, never held: this is where
//! `--all` reads everything back from.

use super::Change;
use super::read::{ReadError, Value};
use super::stream::{Event, Pair};
use super::summary::magnitudes;
use crate::format::results::Role;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The list's header.
pub const HEADER: [&str; 9] = [
    "matrix", "case", "kind", "column", "old", "new", "abs", "rel", "message",
];

/// What a line of the list is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A matrix only one report has (`old`/`new`: `present`, empty).
    Matrix,
    /// A column only one table has.
    Column,
    /// A case only the new table has (`new`: its status).
    Added,
    /// A case only the old table has (`old`: its status).
    Removed,
    /// A status change (`message`: the failing side's).
    Status,
    Input,
    Output,
    /// A statistic of `stats.csv` (case `ROW/OUTPUT`).
    Statistic,
}

impl Kind {
    pub fn as_str(self) -> &'static str {
        match self {
            Kind::Matrix => "matrix",
            Kind::Column => "column",
            Kind::Added => "added",
            Kind::Removed => "removed",
            Kind::Status => "status",
            Kind::Input => "input",
            Kind::Output => "output",
            Kind::Statistic => "statistic",
        }
    }
}

/// The list being written.
pub struct FullList {
    writer: csv::Writer<Box<dyn Write>>,
    path: PathBuf,
    /// Lines written (header excluded).
    pub lines: u64,
}

fn number(v: Option<f64>) -> String {
    v.map_or_else(String::new, |x| ryu::Buffer::new().format(x).to_string())
}

impl FullList {
    /// Create (or truncate) the list at `path`.
    pub fn create(path: &Path) -> Result<Self, ReadError> {
        let file = std::fs::File::create(path).map_err(|e| ReadError::io(path, e))?;
        Self::to_writer(path, Box::new(std::io::BufWriter::new(file)))
    }

    /// A list written to `out` (`path` names it in errors).
    pub fn to_writer(path: &Path, out: Box<dyn Write>) -> Result<Self, ReadError> {
        let mut list = FullList {
            writer: csv::WriterBuilder::new().from_writer(out),
            path: path.to_path_buf(),
            lines: 0,
        };
        list.writer
            .write_record(HEADER)
            .map_err(|e| ReadError::io(path, std::io::Error::other(e)))?;
        Ok(list)
    }

    fn write(&mut self, fields: [&[u8]; 9]) -> Result<(), ReadError> {
        self.lines += 1;
        self.writer
            .write_record(fields)
            .map_err(|e| ReadError::io(&self.path, std::io::Error::other(e)))
    }

    /// A line of text fields.
    pub fn line(
        &mut self,
        matrix: &str,
        case: &str,
        kind: Kind,
        column: &str,
        (old, new): (&str, &str),
    ) -> Result<(), ReadError> {
        self.write([
            matrix.as_bytes(),
            case.as_bytes(),
            kind.as_str().as_bytes(),
            column.as_bytes(),
            old.as_bytes(),
            new.as_bytes(),
            b"",
            b"",
            b"",
        ])
    }

    /// One difference of a table.
    pub fn event(&mut self, matrix: &str, pairs: &[Pair], e: Event<'_>) -> Result<(), ReadError> {
        let m = matrix.as_bytes();
        match e {
            Event::Added { case, status } => {
                self.write([m, case, b"added", b"", b"", status, b"", b"", b""])
            }
            Event::Removed { case, status } => {
                self.write([m, case, b"removed", b"", status, b"", b"", b"", b""])
            }
            Event::Status {
                case,
                old,
                new,
                message,
            } => self.write([m, case, b"status", b"status", old, new, b"", b"", message]),
            Event::Cell {
                case,
                pair,
                old,
                new,
            } => {
                let p = &pairs[pair];
                let (abs, rel) = magnitudes(&Value::parse(old, p.role), &Value::parse(new, p.role));
                let kind = if p.role == Role::Input {
                    Kind::Input
                } else {
                    Kind::Output
                };
                self.write([
                    m,
                    case,
                    kind.as_str().as_bytes(),
                    p.header.as_bytes(),
                    old,
                    new,
                    number(abs).as_bytes(),
                    number(rel).as_bytes(),
                    b"",
                ])
            }
        }
    }

    /// A difference already read into a [`Change`] (a statistic).
    pub fn change(&mut self, matrix: &str, kind: Kind, c: &Change) -> Result<(), ReadError> {
        self.write([
            matrix.as_bytes(),
            c.case.as_bytes(),
            kind.as_str().as_bytes(),
            c.column.as_bytes(),
            c.old.as_text().as_bytes(),
            c.new.as_text().as_bytes(),
            number(c.abs).as_bytes(),
            number(c.rel).as_bytes(),
            b"",
        ])
    }

    /// Flush, reporting a failed write.
    pub fn finish(mut self) -> Result<(), ReadError> {
        self.writer
            .flush()
            .map_err(|e| ReadError::io(&self.path, e))
    }
}

/// One line of a list read back.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Line {
    pub matrix: String,
    pub case: String,
    pub kind: String,
    pub column: String,
    pub old: String,
    pub new: String,
    pub abs: String,
    pub rel: String,
    pub message: String,
}

/// Read a list back, line by line (for `--all`).
pub fn read(
    path: &Path,
) -> Result<impl Iterator<Item = Result<Line, ReadError>> + use<>, ReadError> {
    let corrupt = |m: String| ReadError::corrupt(path, "differences list", m);
    let mut reader = csv::Reader::from_path(path).map_err(|e| corrupt(e.to_string()))?;
    let header = reader.headers().map_err(|e| corrupt(e.to_string()))?;
    if header.iter().ne(HEADER) {
        return Err(corrupt("the header is not the list's".into()));
    }
    let path = path.to_path_buf();
    Ok(reader.into_records().map(move |r| {
        let r = r.map_err(|e| ReadError::corrupt(&path, "differences list", e.to_string()))?;
        let f = |k: usize| r.get(k).unwrap_or("").to_string();
        Ok(Line {
            matrix: f(0),
            case: f(1),
            kind: f(2),
            column: f(3),
            old: f(4),
            new: f(5),
            abs: f(6),
            rel: f(7),
            message: f(8),
        })
    }))
}
