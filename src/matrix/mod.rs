//! Matrix ingestion: a CSV test matrix → typed, unit-converted cases.
//!
//! The format (RFC 4180, optional UTF-8 BOM, CRLF or LF):
//!
//! ```text
//! # title: Fig. 2                      ← leading `#` lines: directives or comments
//! case,solver,n [-],tf_T [-]           ← header: column names, optional [unit]
//! fig2,parachute.linear,1;2;3;4,log:0.02:5:200
//! ```
//!
//! * `case` (unique id) and `solver` are required columns; every other column
//!   is a parameter of the row's solver. An empty cell takes the default.
//! * Cells are read as text and typed per parameter, so a bad value is an
//!   error for that case, not a crash.
//! * Sweep cells ([`sweep`]) expand a row to the cartesian product of its
//!   sweeps; the last swept column varies fastest. Expanded case ids are
//!   `ID.i.j…` with one 1-based, zero-padded index per swept column (in column
//!   order), e.g. `fig2.1.017`.
//! * Distribution cells ([`distribution`]) with `# samples: N` expand a row
//!   to N seeded samples, crossed with its sweeps (sweeps outermost): ids
//!   `ID[.i.j…].s00001` … The samples are the same at every sweep point of
//!   the row (common random numbers), so sweep points compare like for like.
//! * Rows starting with `#` after the header are comments; rows whose cells are
//!   all empty (spreadsheet leftovers) are skipped.
//!
//! Two kinds of problems: a [`FileError`] (the file does not parse — stop, exit 2)
//! and a case error (a value parses but is not allowed — kept in
//! [`Case::error`], the run goes on).

pub mod dialect;
pub mod directives;
pub mod distribution;
pub mod error;
pub mod record;
pub mod references;
pub mod sweep;
pub mod workbook;

use crate::solver::{Bound, ParamKind, ParamSpec, Presence, Range, Registry, Solver, Value};
use crate::units::{self, Conversion};
use dialect::Dialect;
use directives::Directives;
pub use error::{FileError, Location};
use record::{Field, Record};
use sha2::{Digest, Sha256};
use std::borrow::Cow;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Limits that keep a typo or a hostile file from exhausting memory.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub max_file_bytes: u64,
    pub max_cell_bytes: usize,
    /// Cases one matrix may expand to.
    pub max_cases: usize,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_file_bytes: 2 << 30,
            max_cell_bytes: 1 << 20,
            max_cases: 20_000_000,
        }
    }
}

/// One resolved input column of the results table.
#[derive(Debug, Clone, Copy)]
pub struct InputColumn {
    pub name: &'static str,
    pub kind: ParamKind,
    /// Unit values are reported in (the dimension's default unit).
    pub unit: &'static str,
    pub conversion: Conversion,
}

/// One case: a row of the matrix, or one point of an expanded sweep row.
#[derive(Debug, Clone)]
pub struct Case {
    pub id: String,
    /// 1-based line of the row in the file.
    pub line: u64,
    /// Index into [`Matrix::solvers`].
    pub solver: usize,
    /// Aligned with the solver's parameters (SI).
    pub values: Vec<Option<Value>>,
    /// A value problem found while reading (out of range, NaN, missing).
    pub error: Option<String>,
}

/// Where a matrix came from, beyond its file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Origin {
    /// The worksheet, when the file is a workbook.
    pub sheet: Option<String>,
    /// Sheets of the same workbook that hold no matrix (no `case`/`solver`
    /// header row), recorded on the workbook's first matrix only.
    pub skipped_sheets: Vec<String>,
    /// How CSV text was read when it is not comma-separated with decimal
    /// points, e.g. "`;`-separated with decimal commas (detected: …)".
    pub read_as: Option<String>,
}

/// The samples of one row at one sweep point: consecutive cases
/// `first..first + count` of the matrix, which the statistics summarise.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleGroup {
    /// The case id without the sample suffix, e.g. `fig3.2`.
    pub row: String,
    /// 1-based line of the row.
    pub line: u64,
    /// Index into [`Matrix::solvers`].
    pub solver: usize,
    pub first: usize,
    pub count: usize,
    /// The dispersed parameters (indices into the solver's parameters).
    pub inputs: Vec<usize>,
}

/// A parsed matrix file.
#[derive(Debug)]
pub struct Matrix {
    /// The file stem (`<file stem>.<sheet>` for a worksheet): names the
    /// report sub-folder.
    pub name: String,
    pub path: PathBuf,
    /// SHA-256 of the file bytes, hex.
    pub sha256: String,
    pub directives: Directives,
    pub warnings: Vec<String>,
    /// Distinct solvers in first-appearance order.
    pub solvers: Vec<&'static dyn Solver>,
    /// Input columns of the results table (union over `solvers`).
    pub columns: Vec<InputColumn>,
    pub cases: Vec<Case>,
    pub origin: Origin,
    /// Rows with distribution cells, one group per sweep point (empty for
    /// matrices without samples).
    pub sample_groups: Vec<SampleGroup>,
}

impl Matrix {
    /// The file, with the sheet for a workbook: `book.xlsx[Fig 3]`.
    pub fn source_name(&self) -> String {
        let file = self.path.to_string_lossy().replace('\\', "/");
        match &self.origin.sheet {
            Some(sheet) => format!("{file}[{sheet}]"),
            None => file,
        }
    }

    /// The position in [`Matrix::columns`] of each parameter of solver `s`.
    pub fn column_map(&self, s: usize) -> Vec<usize> {
        self.solvers[s]
            .params()
            .iter()
            .map(|p| {
                self.columns
                    .iter()
                    .position(|c| c.name == p.name)
                    .expect("every parameter has a column")
            })
            .collect()
    }
}

/// Read and validate one matrix file: a CSV file gives one matrix, a
/// workbook ([`workbook::is_workbook`]) one per sheet that holds one.
pub fn load_file(path: &Path, limits: &Limits) -> Result<Vec<Matrix>, FileError> {
    if workbook::is_workbook(path) {
        workbook::load(path, limits)
    } else {
        load(path, limits).map(|m| vec![m])
    }
}

/// Read and validate one matrix CSV file.
pub fn load(path: &Path, limits: &Limits) -> Result<Matrix, FileError> {
    let bytes = read_bounded(path, limits, "split the matrix into several files")?;
    parse(path, &bytes, limits)
}

/// The bytes of an input file, refused from its size alone when it is over
/// `--max-file-bytes` (`help` says how to split it).
pub(crate) fn read_bounded(path: &Path, limits: &Limits, help: &str) -> Result<Vec<u8>, FileError> {
    let meta = std::fs::metadata(path)
        .map_err(|e| FileError::new(path, format!("cannot read the file: {e}")))?;
    if meta.len() > limits.max_file_bytes {
        return Err(FileError::new(
            path,
            format!(
                "the file is {} bytes, over the limit of {} bytes",
                meta.len(),
                limits.max_file_bytes
            ),
        )
        .help(help));
    }
    std::fs::read(path).map_err(|e| FileError::new(path, format!("cannot read the file: {e}")))
}

/// Parse matrix bytes; `path` names the file in messages and gives the matrix name.
pub fn parse(path: &Path, bytes: &[u8], limits: &Limits) -> Result<Matrix, FileError> {
    parse_with(path, bytes, limits, crate::solvers::REGISTRY)
}

/// [`parse`] against a given set of solvers: the `solver` column names one of
/// `registry`.
pub fn parse_with(
    path: &Path,
    bytes: &[u8],
    limits: &Limits,
    registry: &'static Registry,
) -> Result<Matrix, FileError> {
    let text = decode(path, bytes)?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let dialect = dialect::of(text).map_err(|e| {
        FileError::new(path, e.message)
            .at(Location {
                line: e.line,
                column: 0,
                source_line: source_line_of(text, e.line).to_string(),
                width: 0,
            })
            .help(e.help)
    })?;
    let mut parser = Parser::new(
        path,
        Source::Text {
            text,
            delimiter: dialect.delimiter,
        },
        dialect,
        limits,
        registry,
    );
    // Hash the file on another core while parsing (SHA-256 of a large file
    // costs as much as reading it).
    let (sha256, parsed) = rayon::join(
        || hex(&Sha256::digest(bytes)),
        || -> Result<Vec<InputColumn>, FileError> {
            parser.directives()?;
            parser.rows()?;
            parser.check_sampling()?;
            parser.columns()
        },
    );
    let columns = parsed?;
    let origin = Origin {
        read_as: dialect.describe(),
        ..Origin::default()
    };
    parser.into_matrix(file_stem(path), sha256, columns, origin)
}

/// The file name without its extension: a matrix's name.
pub(crate) fn file_stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "matrix".into())
}

pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn decode<'a>(path: &Path, bytes: &'a [u8]) -> Result<&'a str, FileError> {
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

/// A swept parameter of a row: its index, its values and each value's case error.
type SweptColumn = (usize, Vec<Option<Value>>, Vec<Option<String>>);

/// A dispersed parameter of a row: its index, its samples and each sample's case error.
struct DispersedColumn {
    index: usize,
    values: Vec<Option<Value>>,
    errors: Vec<Option<String>>,
}

/// How one header column maps onto one solver's parameters.
#[derive(Debug, Clone, Copy)]
enum Binding {
    /// The `case` or `solver` column.
    Reserved,
    /// Not a parameter of this solver: its cells must be empty.
    Foreign,
    Param {
        index: usize,
        conversion: Conversion,
    },
}

struct HeaderColumn {
    name: String,
    unit: Option<String>,
    field: usize,
}

/// What the parser reads records from, for error positions and snippets.
enum Source<'a> {
    /// CSV text: errors point at `file:line:column` and quote the line.
    Text { text: &'a str, delimiter: u8 },
    /// A worksheet: errors point at `book.xlsx[Sheet]!D7` and quote the cell.
    Sheet(&'a workbook::Grid),
}

/// The line `line` (1-based) of `text`, without its line end.
fn source_line_of(text: &str, line: u64) -> &str {
    text.split('\n')
        .nth(line.saturating_sub(1) as usize)
        .unwrap_or("")
        .trim_end_matches('\r')
}

struct Parser<'a> {
    path: &'a Path,
    source: Source<'a>,
    dialect: Dialect,
    limits: &'a Limits,
    /// The solvers a `solver` cell may name.
    registry: &'static Registry,
    directives: Directives,
    warnings: Vec<String>,
    solvers: Vec<&'static dyn Solver>,
    /// Per solver (aligned with `solvers`), per header column.
    bindings: Vec<Vec<Binding>>,
    header: Vec<HeaderColumn>,
    cases: Vec<Case>,
    sample_groups: Vec<SampleGroup>,
    /// Duplicate detection without copying ids: FNV-1a hash of an id → the
    /// first case with that hash; cases whose hash collides with a different
    /// id are kept in `id_collisions`.
    ids: HashMap<u64, u32>,
    id_collisions: Vec<u32>,
    /// Per-row scratch: which parameters the row gave (reused, no allocation).
    given: Vec<bool>,
    /// 1-based line of the header row.
    header_line_no: u64,
}

/// Column positions of `case` and `solver`.
struct Reserved {
    case: usize,
    solver: usize,
}

/// Number of line feeds in `bytes` (LF and CRLF files alike).
fn count_newlines(bytes: &[u8]) -> u64 {
    bytes.iter().filter(|&&b| b == b'\n').count() as u64
}

/// The line and character column of the first quote left open at the end of
/// the file (RFC 4180 quoting; `#` comment lines are skipped), if any.
fn unclosed_quote(text: &str) -> Option<(u64, usize)> {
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

impl<'a> Parser<'a> {
    fn new(
        path: &'a Path,
        source: Source<'a>,
        dialect: Dialect,
        limits: &'a Limits,
        registry: &'static Registry,
    ) -> Self {
        Parser {
            path,
            source,
            dialect,
            limits,
            registry,
            directives: Directives::default(),
            warnings: Vec::new(),
            solvers: Vec::new(),
            bindings: Vec::new(),
            header: Vec::new(),
            cases: Vec::new(),
            sample_groups: Vec::new(),
            ids: HashMap::new(),
            id_collisions: Vec::new(),
            given: Vec::new(),
            header_line_no: 1,
        }
    }

    fn into_matrix(
        self,
        name: String,
        sha256: String,
        columns: Vec<InputColumn>,
        origin: Origin,
    ) -> Result<Matrix, FileError> {
        let (path, source) = (self.path, self.source);
        let matrix = Matrix {
            name,
            path: path.to_path_buf(),
            sha256,
            directives: self.directives,
            warnings: self.warnings,
            solvers: self.solvers,
            columns,
            cases: self.cases,
            origin,
            sample_groups: self.sample_groups,
        };
        // Names in directives (charts, `# units:`, `# columns:`) must exist.
        if let Err(p) = references::check(&matrix) {
            let e = match source {
                Source::Sheet(grid) => grid.cell_error(path, p.at.line, 0, p.message),
                Source::Text { text, .. } => FileError::new(path, p.message).at(Location {
                    line: p.at.line,
                    column: p.at.column,
                    source_line: source_line_of(text, p.at.line).to_string(),
                    width: p.at.name.chars().count().max(1),
                }),
            };
            return Err(e.help(p.help));
        }
        Ok(matrix)
    }

    /// The CSV text (empty for a worksheet).
    fn text(&self) -> &'a str {
        match self.source {
            Source::Text { text, .. } => text,
            Source::Sheet(_) => "",
        }
    }

    /// Byte offset where 1-based line `line` starts.
    fn line_start(&self, line: u64) -> usize {
        if line <= 1 {
            return 0;
        }
        let mut seen = 1;
        for (i, b) in self.text().bytes().enumerate() {
            if b == b'\n' {
                seen += 1;
                if seen == line {
                    return i + 1;
                }
            }
        }
        self.text().len()
    }

    fn source_line(&self, line: u64) -> &'a str {
        let text: &'a str = self.text();
        let rest = &text[self.line_start(line)..];
        let end = rest.find('\n').unwrap_or(rest.len());
        rest[..end].trim_end_matches('\r')
    }

    /// An error pointing at field `field` (0-based) of the record that starts
    /// on line `line`. The field is found quote-aware, so a quoted line break
    /// in an earlier field moves it to its real line.
    fn cell_error(&self, line: u64, field: usize, message: String) -> FileError {
        let delimiter = match self.source {
            Source::Text { delimiter, .. } => char::from(delimiter),
            Source::Sheet(grid) => return grid.cell_error(self.path, line, field, message),
        };
        let start = self.line_start(line);
        let text = &self.text()[start..];
        // Phase 1: where the field starts.
        let mut found = (field == 0).then_some((0usize, line, 1usize));
        let (mut l, mut col, mut idx, mut in_quotes) = (line, 0usize, 0usize, false);
        for (off, c) in text.char_indices() {
            if found.is_some() {
                break;
            }
            col += 1;
            match c {
                '"' => in_quotes = !in_quotes,
                c if c == delimiter && !in_quotes => {
                    idx += 1;
                    if idx == field {
                        found = Some((off + 1, l, col + 1));
                    }
                }
                '\n' if !in_quotes => break,
                '\n' => {
                    l += 1;
                    col = 0;
                }
                _ => {}
            }
        }
        let Some((off, field_line, column)) = found else {
            return self.line_error(line, message);
        };
        // Phase 2: its width on that line.
        let mut width = 0;
        let mut in_quotes = false;
        for c in text[off..].chars() {
            match c {
                '"' => in_quotes = !in_quotes,
                c if c == delimiter && !in_quotes => break,
                '\n' | '\r' => break,
                _ => {}
            }
            width += 1;
        }
        FileError::new(self.path, message).at(Location {
            line: field_line,
            column,
            source_line: self.source_line(field_line).to_string(),
            width: width.max(1),
        })
    }

    fn line_error(&self, line: u64, message: String) -> FileError {
        if let Source::Sheet(grid) = self.source {
            return grid.row_error(self.path, line, message);
        }
        FileError::new(self.path, message).at(Location {
            line,
            column: 0,
            source_line: self.source_line(line).to_string(),
            width: 0,
        })
    }

    fn directives(&mut self) -> Result<(), FileError> {
        for (i, line) in self.text().lines().enumerate() {
            let trimmed = line.trim_start();
            if trimmed.is_empty() {
                continue;
            }
            let Some(rest) = trimmed.strip_prefix('#') else {
                break;
            };
            // Character column of `rest` in the line: the indent and the `#`.
            let base = line.chars().count() - rest.chars().count() + 1;
            self.directive(rest, i as u64 + 1, base)?;
        }
        Ok(())
    }

    /// One directive (the text after `#`) on line or row `n`; `base` is the
    /// 1-based character column where `rest` starts.
    fn directive(&mut self, rest: &str, n: u64, base: usize) -> Result<(), FileError> {
        if let Err(msg) = directives::parse_line_at(&mut self.directives, rest, n, base) {
            let e = match self.source {
                Source::Sheet(_) => self.cell_error(n, 0, format!("bad directive: {msg}")),
                Source::Text { .. } => self.line_error(n, format!("bad directive: {msg}")),
            };
            return Err(e);
        }
        if let Some(samples) = self.directives.samples
            && samples > self.limits.max_cases
        {
            return Err(self
                .line_error(
                    n,
                    format!(
                        "bad directive: {samples} samples is over the limit of {} cases",
                        self.limits.max_cases
                    ),
                )
                .help("use fewer samples or split the matrix"));
        }
        Ok(())
    }

    fn rows(&mut self) -> Result<(), FileError> {
        if let Some((line, column)) = unclosed_quote(self.text()) {
            return Err(FileError::new(self.path, "a quoted field is never closed")
                .at(Location {
                    line,
                    column,
                    source_line: self.source_line(line).to_string(),
                    width: 1,
                })
                .help("close the field with a double quote; a quote inside a field is written twice (\"\"), and a field holding a quote must be quoted"));
        }
        // Line numbers come from byte offsets (the csv crate's own line count
        // is off for CRLF files), counted incrementally: O(file size) in all.
        let text: &'a str = self.text();
        let bytes = text.as_bytes();
        let (mut counted_byte, mut counted_line) = (0usize, 1u64);
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .comment(Some(b'#'))
            .delimiter(self.dialect.delimiter)
            .from_reader(bytes);
        let mut record = csv::StringRecord::new();
        let mut reserved = None;
        loop {
            let more = reader.read_record(&mut record).map_err(|e| {
                let byte = e.position().map_or(0, |p| p.byte() as usize).min(bytes.len());
                let line = count_newlines(&bytes[..byte]) + 1;
                self.line_error(line, format!("cannot read CSV: {e}"))
                    .help("fields with commas, quotes or line breaks must be enclosed in double quotes; a quote inside is written twice (\"\")")
            })?;
            if !more {
                break;
            }
            // A big file takes seconds to read: let Ctrl-C stop it promptly.
            if self.cases.len().is_multiple_of(65_536) && crate::interrupt::requested() {
                return Err(FileError::new(self.path, "interrupted"));
            }
            let mut byte = record
                .position()
                .map_or(counted_byte, |p| p.byte() as usize)
                .clamp(counted_byte, bytes.len());
            // The reader's position is where it started looking: skip the line
            // ends, blank lines and `#` comment lines it passed over.
            loop {
                match bytes.get(byte) {
                    Some(b'\r' | b'\n') => byte += 1,
                    Some(b'#') => {
                        byte = bytes[byte..]
                            .iter()
                            .position(|&b| b == b'\n')
                            .map_or(bytes.len(), |i| byte + i + 1);
                    }
                    _ => break,
                }
            }
            counted_line += count_newlines(&bytes[counted_byte..byte]);
            counted_byte = byte;
            self.record(&record, counted_line, &mut reserved)?;
        }
        self.finish(reserved.is_some())
    }

    /// One record (a CSV record or a worksheet row) on line or row `line`:
    /// the header if none was read yet, else a row of cases.
    fn record<R: Record>(
        &mut self,
        record: &R,
        line: u64,
        reserved: &mut Option<Reserved>,
    ) -> Result<(), FileError> {
        let too_big = (0..record.len()).find(|&i| match record.field(i) {
            Field::Text(t) => t.len() > self.limits.max_cell_bytes,
            _ => false,
        });
        if let Some(field) = too_big {
            return Err(self
                .cell_error(
                    line,
                    field,
                    format!(
                        "cell of {} bytes is over the limit of {} bytes",
                        record.field(field).text().len(),
                        self.limits.max_cell_bytes
                    ),
                )
                .help(
                    "a cell holds one value or a sweep; check the file is the matrix you meant",
                ));
        }
        if (0..record.len()).all(|i| record.field(i).is_blank()) {
            return Ok(());
        }
        match reserved {
            None => *reserved = Some(self.header(record, line)?),
            Some(r) => self.row(record, line, r)?,
        }
        Ok(())
    }

    /// After the last record: a header and at least one case were read.
    fn finish(&self, has_header: bool) -> Result<(), FileError> {
        if !has_header {
            return Err(FileError::new(self.path, "the file has no header row")
                .help("a matrix needs a header row with `case` and `solver` columns"));
        }
        if self.cases.is_empty() {
            return Err(self
                .line_error(
                    self.header_line_no,
                    "the file has a header but no cases".into(),
                )
                .help("add one row per case below the header"));
        }
        Ok(())
    }

    fn header<R: Record>(&mut self, record: &R, line: u64) -> Result<Reserved, FileError> {
        self.header_line_no = line;
        let mut seen: HashMap<String, usize> = HashMap::new();
        for field in 0..record.len() {
            let raw = match record.field(field) {
                Field::Text(t) => Cow::Borrowed(t),
                Field::Number(v) => Cow::Owned(fmt_num(v)),
                other => {
                    return Err(self
                        .cell_error(
                            line,
                            field,
                            format!("a header cell holds {}", other.describe()),
                        )
                        .help("header cells hold column names as text, e.g. `altitude [ft]`"));
                }
            };
            let raw = raw.trim();
            let (name, unit) = match raw.find('[') {
                Some(open) if raw.ends_with(']') => (
                    raw[..open].trim().to_string(),
                    Some(raw[open + 1..raw.len() - 1].trim().to_string()),
                ),
                _ if raw.contains('[') || raw.contains(']') => {
                    return Err(self
                        .cell_error(
                            line,
                            field,
                            format!("cannot read column header {}", error::quote(raw)),
                        )
                        .help("write a unit in brackets after the name, e.g. `altitude [ft]`"));
                }
                _ => (raw.to_string(), None),
            };
            if name.is_empty() {
                return Err(self
                    .cell_error(line, field, format!("column {} has no name", field + 1))
                    .help("every header cell needs a column name"));
            }
            if let Some(first) = seen.insert(name.clone(), field) {
                return Err(self
                    .cell_error(
                        line,
                        field,
                        format!(
                            "column `{name}` appears twice (columns {} and {})",
                            first + 1,
                            field + 1
                        ),
                    )
                    .help("each column name may appear once"));
            }
            self.header.push(HeaderColumn { name, unit, field });
        }
        let find = |n: &str| self.header.iter().position(|h| h.name == n);
        let (Some(case), Some(solver)) = (find("case"), find("solver")) else {
            let missing: Vec<&str> = ["case", "solver"]
                .into_iter()
                .filter(|n| find(n).is_none())
                .collect();
            return Err(self
                .line_error(
                    line,
                    format!("the header has no `{}` column", missing.join("` or `")),
                )
                .help("the header row must name a `case` column (unique id) and a `solver` column, e.g. `case,solver,n,tf_T`"));
        };
        for r in [case, solver] {
            if self.header[r].unit.is_some() {
                return Err(self
                    .cell_error(
                        line,
                        r,
                        format!("column `{}` takes no unit", self.header[r].name),
                    )
                    .help("remove the brackets"));
            }
        }
        Ok(Reserved { case, solver })
    }

    /// The solver index for a solver name, binding the header on first use.
    fn solver_index(&mut self, name: &str, line: u64, field: usize) -> Result<usize, FileError> {
        if let Some(i) = self.solvers.iter().position(|s| s.name() == name) {
            return Ok(i);
        }
        let Some(solver) = self.registry.iter().copied().find(|s| s.name() == name) else {
            let known: Vec<&str> = self.registry.iter().map(|s| s.name()).collect();
            return Err(self
                .cell_error(
                    line,
                    field,
                    format!("unknown solver {}", error::quote(name)),
                )
                .help(format!(
                    "known solvers: {} (`casebook solvers` lists them)",
                    known.join(", ")
                )));
        };
        let header_line = self.header_line();
        let mut binding = Vec::with_capacity(self.header.len());
        for h in &self.header {
            if h.name == "case" || h.name == "solver" {
                binding.push(Binding::Reserved);
                continue;
            }
            let Some(index) = solver.params().iter().position(|p| p.name == h.name) else {
                binding.push(Binding::Foreign);
                continue;
            };
            let conversion = match solver.params()[index].kind {
                ParamKind::Number(dim) => units::conversion(h.unit.as_deref().unwrap_or(""), dim)
                    .map_err(|e| {
                    self.cell_error(header_line, h.field, format!("column `{}`: {e}", h.name))
                        .help(format!(
                            "`{}` of {} is a {}; write e.g. `{} [{}]`",
                            h.name,
                            solver.name(),
                            dim.name,
                            h.name,
                            dim.common_units.first().copied().unwrap_or(dim.si_unit)
                        ))
                })?,
                _ => {
                    if let Some(u) = h.unit.as_deref().filter(|u| !u.is_empty() && *u != "-") {
                        return Err(self
                            .cell_error(
                                header_line,
                                h.field,
                                format!("column `{}` takes no unit, got `[{u}]`", h.name),
                            )
                            .help("remove the brackets"));
                    }
                    Conversion::IDENTITY
                }
            };
            binding.push(Binding::Param { index, conversion });
        }
        self.solvers.push(solver);
        self.bindings.push(binding);
        Ok(self.solvers.len() - 1)
    }

    fn header_line(&self) -> u64 {
        self.header_line_no
    }

    fn row<R: Record>(&mut self, record: &R, line: u64, r: &Reserved) -> Result<(), FileError> {
        if record.len() != self.header.len() {
            if let Some(e) = self.mixed_delimiters(record, line) {
                return Err(e);
            }
            return Err(self
                .line_error(
                    line,
                    format!(
                        "row has {} fields but the header has {}",
                        record.len(),
                        self.header.len()
                    ),
                )
                .help("every row needs one field per header column (empty fields are fine: `a,,c`); quote fields that contain commas"));
        }
        let id = self.reserved_text(record, line, r.case)?;
        let id = id.trim();
        if id.is_empty() {
            return Err(self
                .cell_error(line, r.case, "empty case id".into())
                .help("every row needs a unique `case` id"));
        }
        let solver_name = self.reserved_text(record, line, r.solver)?;
        let solver_name = solver_name.trim();
        if solver_name.is_empty() {
            return Err(self
                .cell_error(line, r.solver, "empty solver name".into())
                .help("name the solver for this row, e.g. `parachute.linear`"));
        }
        let s = self.solver_index(solver_name, line, r.solver)?;
        let solver = self.solvers[s];
        let specs = solver.params();
        let mut values: Vec<Option<Value>> = vec![None; specs.len()];
        let mut given = std::mem::take(&mut self.given);
        given.clear();
        given.resize(specs.len(), false);
        let mut error: Option<String> = None;
        let mut sweeps: Vec<SweptColumn> = Vec::new();
        let mut dispersed: Vec<DispersedColumn> = Vec::new();
        for (col, binding) in self.bindings[s].iter().enumerate() {
            let field = record.field(col);
            match *binding {
                Binding::Reserved => {}
                Binding::Foreign => {
                    if !field.is_blank() {
                        return Err(self
                            .cell_error(
                                line,
                                col,
                                format!(
                                    "`{}` is not a parameter of {}",
                                    self.header[col].name,
                                    solver.name()
                                ),
                            )
                            .help(format!(
                                "parameters of {}: {}; leave this cell empty",
                                solver.name(),
                                param_names(specs)
                            )));
                    }
                }
                Binding::Param { index, conversion } => {
                    if field.is_blank() {
                        continue;
                    }
                    given[index] = true;
                    let spec = &specs[index];
                    let cell = match field {
                        Field::Text(t) => self.decimal_point(t.trim(), spec, line, col)?,
                        typed => {
                            let (v, e) = self.typed_cell(&typed, spec, conversion, line, col)?;
                            values[index] = v;
                            if error.is_none() {
                                error = e;
                            }
                            continue;
                        }
                    };
                    let cell: &str = &cell;
                    if distribution::is_distribution(cell) {
                        dispersed
                            .push(self.dispersed(cell, id, spec, index, conversion, line, col)?);
                    } else if sweep::is_sweep(cell) {
                        let items = sweep::expand(cell, self.limits.max_cases).map_err(|e| {
                            self.cell_error(
                                line,
                                col,
                                format!("malformed sweep {}: {}", error::quote(cell), e.message),
                            )
                            .help(e.help)
                        })?;
                        let mut vals = Vec::with_capacity(items.len());
                        let mut errs = Vec::with_capacity(items.len());
                        for item in &items {
                            let (v, e) = self.typed(item, spec, conversion, line, col)?;
                            vals.push(v);
                            errs.push(e);
                        }
                        sweeps.push((index, vals, errs));
                    } else {
                        let (v, e) = self.typed(
                            &sweep::Item::Text(cell.to_string()),
                            spec,
                            conversion,
                            line,
                            col,
                        )?;
                        values[index] = v;
                        if error.is_none() {
                            error = e;
                        }
                    }
                }
            }
        }
        for (i, spec) in specs.iter().enumerate() {
            if given[i] {
                continue;
            }
            match spec.presence {
                Presence::Default(v) => values[i] = Some(v),
                Presence::Required if error.is_none() => {
                    error = Some(format!(
                        "missing required value `{}` ({}): {}",
                        spec.name,
                        self.place(line, usize::MAX),
                        spec.doc
                    ));
                }
                _ => {}
            }
        }
        self.given = given;
        if sweeps.is_empty() && dispersed.is_empty() {
            self.push_case(id.to_string(), line, s, values, error, r)?;
            return Ok(());
        }
        let samples = if dispersed.is_empty() {
            1
        } else {
            self.directives.samples.unwrap_or(1)
        };
        let total = sweeps
            .iter()
            .try_fold(samples, |acc, (_, v, _)| acc.checked_mul(v.len()))
            .filter(|&t| self.cases.len().saturating_add(t) <= self.limits.max_cases);
        let Some(total) = total else {
            return Err(self
                .line_error(
                    line,
                    format!(
                        "the sweeps and samples of this row expand to more than {} cases",
                        self.limits.max_cases
                    ),
                )
                .help("reduce the sweep counts or samples, or split the row"));
        };
        let points = total / samples;
        let widths: Vec<usize> = sweeps
            .iter()
            .map(|(_, v, _)| v.len().to_string().len())
            .collect();
        let sample_width = samples.to_string().len().max(5);
        let mut idx = vec![0usize; sweeps.len()];
        let mut point_id = String::with_capacity(id.len() + 16);
        let mut case_id = String::with_capacity(id.len() + 24);
        for _ in 0..points {
            let mut vals = values.clone();
            let mut err = error.clone();
            point_id.clear();
            point_id.push_str(id);
            for (k, (param, options, errs)) in sweeps.iter().enumerate() {
                vals[*param] = options[idx[k]];
                if err.is_none() {
                    err.clone_from(&errs[idx[k]]);
                }
                use std::fmt::Write;
                let _ = write!(point_id, ".{:0w$}", idx[k] + 1, w = widths[k]);
            }
            if dispersed.is_empty() {
                self.push_case(point_id.clone(), line, s, vals, err, r)?;
            } else {
                self.sample_groups.push(SampleGroup {
                    row: point_id.clone(),
                    line,
                    solver: s,
                    first: self.cases.len(),
                    count: samples,
                    inputs: dispersed.iter().map(|d| d.index).collect(),
                });
                for j in 0..samples {
                    let mut sample = vals.clone();
                    let mut sample_err = err.clone();
                    for d in &dispersed {
                        sample[d.index] = d.values[j];
                        if sample_err.is_none() {
                            sample_err.clone_from(&d.errors[j]);
                        }
                    }
                    case_id.clear();
                    case_id.push_str(&point_id);
                    use std::fmt::Write;
                    let _ = write!(case_id, ".s{:0w$}", j + 1, w = sample_width);
                    self.push_case(case_id.clone(), line, s, sample, sample_err, r)?;
                }
            }
            for k in (0..idx.len()).rev() {
                idx[k] += 1;
                if idx[k] < sweeps[k].1.len() {
                    break;
                }
                idx[k] = 0;
            }
        }
        Ok(())
    }

    /// Read a distribution cell and draw its samples (typed and converted to SI;
    /// a sample outside the parameter's range is that case's error).
    #[allow(clippy::too_many_arguments)]
    fn dispersed(
        &self,
        cell: &str,
        row: &str,
        spec: &ParamSpec,
        index: usize,
        conversion: Conversion,
        line: u64,
        col: usize,
    ) -> Result<DispersedColumn, FileError> {
        if !matches!(spec.kind, ParamKind::Number(_)) {
            return Err(self
                .cell_error(
                    line,
                    col,
                    format!("`{}` is not a real-valued parameter and cannot be dispersed", spec.name),
                )
                .help("distributions apply to real-valued parameters; list the values as a sweep instead, e.g. `1;2;3`"));
        }
        let dist = distribution::parse(cell).map_err(|e| {
            self.cell_error(
                line,
                col,
                format!("bad distribution {}: {}", error::quote(cell), e.message),
            )
            .help(e.help)
        })?;
        let Some(n) = self.directives.samples else {
            return Err(self
                .cell_error(
                    line,
                    col,
                    format!("distribution {} but no `# samples:` directive", error::quote(cell)),
                )
                .help("add a line `# samples: N` (e.g. `# samples: 1000`) above the header; `# seed: S` and `# sampling: random|lhs` are optional"));
        };
        let seed = self.directives.seed.unwrap_or(distribution::DEFAULT_SEED);
        let raw = distribution::samples(&dist, seed, row, spec.name, n, self.directives.sampling);
        let mut values = Vec::with_capacity(n);
        let mut errors = Vec::with_capacity(n);
        for x in raw {
            let (v, e) = self.typed(&sweep::Item::Number(x), spec, conversion, line, col)?;
            values.push(v);
            errors.push(e);
        }
        Ok(DispersedColumn {
            index,
            values,
            errors,
        })
    }

    /// Checks once all rows are read: `# design:` names an output of a solver
    /// of this matrix; `# samples:` without distribution cells is a warning.
    fn check_sampling(&mut self) -> Result<(), FileError> {
        for d in &self.directives.design {
            let known = self
                .solvers
                .iter()
                .any(|s| s.outputs().iter().any(|o| o.name == d.output));
            if !known {
                let outputs: Vec<&str> = self
                    .solvers
                    .iter()
                    .flat_map(|s| s.outputs().iter().map(|o| o.name))
                    .collect();
                return Err(self
                    .line_error(
                        d.line,
                        format!(
                            "bad directive: design output `{}` is not an output of this matrix",
                            d.output
                        ),
                    )
                    .help(format!("outputs: {}", outputs.join(", "))));
            }
        }
        if self.directives.samples.is_some() && self.sample_groups.is_empty() {
            self.warnings.push(
                "`# samples:` is given but no cell holds a distribution (e.g. `normal:MEAN:SD`)"
                    .into(),
            );
        }
        Ok(())
    }

    fn push_case(
        &mut self,
        id: String,
        line: u64,
        solver: usize,
        values: Vec<Option<Value>>,
        error: Option<String>,
        r: &Reserved,
    ) -> Result<(), FileError> {
        if let Some(first) = self.duplicate_of(&id) {
            let first = self.cases[first as usize].line;
            return Err(self
                .cell_error(
                    line,
                    r.case,
                    format!(
                        "duplicate case id {} (first used on line {first})",
                        error::quote(&id)
                    ),
                )
                .help("case ids must be unique within a matrix (sweep rows add `.i.j` suffixes)"));
        }
        self.cases.push(Case {
            id,
            line,
            solver,
            values,
            error,
        });
        Ok(())
    }

    /// The index of an earlier case with this id, recording the id otherwise.
    fn duplicate_of(&mut self, id: &str) -> Option<u32> {
        let next = self.cases.len() as u32;
        let h = crate::format::fnv1a(id.as_bytes());
        match self.ids.entry(h) {
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert(next);
                None
            }
            std::collections::hash_map::Entry::Occupied(e) => {
                let first = *e.get();
                if self.cases[first as usize].id == id {
                    return Some(first);
                }
                let earlier = self
                    .id_collisions
                    .iter()
                    .copied()
                    .find(|&c| self.cases[c as usize].id == id);
                if earlier.is_none() {
                    self.id_collisions.push(next);
                }
                earlier
            }
        }
    }

    /// Where field `col` of line `line` is, for case-error messages:
    /// `line 3, column 4`, or in a worksheet `cell D3` (`row 3` for the
    /// whole row, `col` = `usize::MAX`).
    fn place(&self, line: u64, col: usize) -> String {
        match (&self.source, col) {
            (Source::Sheet(_), usize::MAX) => format!("row {line}"),
            (Source::Sheet(grid), _) => format!("cell {}", grid.cell_name(line, col)),
            (Source::Text { .. }, usize::MAX) => format!("line {line}"),
            (Source::Text { .. }, _) => format!("line {line}, column {}", col + 1),
        }
    }

    /// The text of a `case` or `solver` cell; a worksheet number (`1`) is
    /// read as its shortest text.
    fn reserved_text<'r, R: Record>(
        &self,
        record: &'r R,
        line: u64,
        col: usize,
    ) -> Result<Cow<'r, str>, FileError> {
        match record.field(col) {
            Field::Text(t) => Ok(Cow::Borrowed(t)),
            Field::Number(v) => Ok(Cow::Owned(fmt_num(v))),
            other => Err(self
                .cell_error(
                    line,
                    col,
                    format!("`{}` holds {}", self.header[col].name, other.describe()),
                )
                .help(if self.header[col].name == "case" {
                    "a case id is text or a number, e.g. `fig3`"
                } else {
                    "a solver name is text, e.g. `parachute.linear`"
                })),
        }
    }

    /// A parameter cell of a decimal-comma file with its commas made points;
    /// a decimal point there means the file mixes conventions.
    fn decimal_point<'c>(
        &self,
        cell: &'c str,
        spec: &ParamSpec,
        line: u64,
        col: usize,
    ) -> Result<Cow<'c, str>, FileError> {
        if !self.dialect.decimal_comma
            || !matches!(spec.kind, ParamKind::Number(_) | ParamKind::Integer)
        {
            return Ok(Cow::Borrowed(cell));
        }
        if cell.contains('.') {
            return Err(self
                .cell_error(
                    line,
                    col,
                    format!(
                        "{} has a decimal point, but this file writes decimal commas ({})",
                        error::quote(cell),
                        if self.dialect.detected {
                            "detected: its header line holds semicolons and no comma"
                        } else {
                            "its `# decimal: ,` directive says so"
                        }
                    ),
                )
                .help(format!(
                    "write {} (thousands separators are not read), or declare the file's conventions with `# delimiter: ;` and `# decimal: .`",
                    error::quote(&cell.replace('.', ","))
                )));
        }
        Ok(if cell.contains(',') {
            Cow::Owned(cell.replace(',', "."))
        } else {
            Cow::Borrowed(cell)
        })
    }

    /// A CSV row with a single field where the header has several, because
    /// it separates fields the other way: the first line that disagrees.
    fn mixed_delimiters<R: Record>(&self, record: &R, line: u64) -> Option<FileError> {
        let Source::Text { delimiter, .. } = self.source else {
            return None;
        };
        if record.len() != 1 || self.header.len() < 2 {
            return None;
        }
        let (other, ours, theirs) = match delimiter {
            b';' => (',', "`;`-separated", "comma-separated"),
            b',' => (';', "comma-separated", "`;`-separated"),
            _ => return None,
        };
        if !record.field(0).text().contains(other) {
            return None;
        }
        Some(
            self.line_error(
                line,
                format!("line {line} is {theirs}, but the header is {ours}: the file mixes two conventions"),
            )
            .help("save the whole file with one convention; `# delimiter: ;` and `# decimal: ,` declare the European one"),
        )
    }

    /// Type a worksheet's non-text cell for a parameter: a number goes to
    /// the value as it is (the column's unit conversion applies), a boolean
    /// to a yes/no parameter; dates and formula errors are file errors.
    fn typed_cell(
        &self,
        field: &Field<'_>,
        spec: &ParamSpec,
        conversion: Conversion,
        line: u64,
        col: usize,
    ) -> Result<(Option<Value>, Option<String>), FileError> {
        match (field, spec.kind) {
            (Field::Number(v), ParamKind::Number(_) | ParamKind::Integer) => {
                self.typed(&sweep::Item::Number(*v), spec, conversion, line, col)
            }
            (Field::Number(v), _) => {
                self.typed(&sweep::Item::Text(fmt_num(*v)), spec, conversion, line, col)
            }
            (Field::Bool(b), ParamKind::Bool) => Ok((Some(Value::Bool(*b)), None)),
            (Field::Text(t), _) => self.typed(
                &sweep::Item::Text(t.to_string()),
                spec,
                conversion,
                line,
                col,
            ),
            (other, kind) => {
                let accepted = match kind {
                    ParamKind::Number(dim) => format!(
                        "a number (its unit, {}, goes in the header), or text such as a sweep `1;2;4`; format the cell as a number or text",
                        dim.name
                    ),
                    ParamKind::Integer => "a whole number such as `3`".into(),
                    ParamKind::Bool => "TRUE or FALSE, or one of true, false, yes, no, 1, 0".into(),
                    ParamKind::Choice(names) => format!("one of: {}", names.join(", ")),
                };
                let hint = if matches!(other, Field::FormulaError(_)) {
                    "; fix the formula or type the value"
                } else {
                    ""
                };
                Err(self
                    .cell_error(
                        line,
                        col,
                        format!(
                            "{} is not a valid value for `{}`",
                            other.describe(),
                            spec.name
                        ),
                    )
                    .help(format!("{accepted}{hint}")))
            }
        }
    }

    /// Type one cell item for a parameter. A file error for text that does not
    /// parse; `(None, Some(msg))` for a value that parses but is not allowed.
    fn typed(
        &self,
        item: &sweep::Item,
        spec: &ParamSpec,
        conversion: Conversion,
        line: u64,
        col: usize,
    ) -> Result<(Option<Value>, Option<String>), FileError> {
        // Messages are built only on the (rare) error paths: this runs per cell.
        let here = || format!("{} `{}`", self.place(line, col), spec.name);
        let not_allowed = |v: f64, shown: &str| {
            if !v.is_finite() {
                Some(format!("{}: {shown} is not a finite number", here()))
            } else if !spec.range.contains(v) {
                let range = match (spec.kind, self.header[col].unit.as_deref()) {
                    (ParamKind::Number(_), Some(u)) if !u.is_empty() => {
                        describe_range_in(&spec.range, conversion, u)
                    }
                    _ => describe_range(&spec.range, spec.kind),
                };
                Some(format!(
                    "{}: {shown} is out of range; {} must be {range}",
                    here(),
                    spec.name,
                ))
            } else {
                None
            }
        };
        let bad_text = |text: &str, accepted: String| {
            self.cell_error(
                line,
                col,
                format!(
                    "{} is not a valid value for `{}`",
                    error::quote(text),
                    spec.name
                ),
            )
            .help(accepted)
        };
        match (spec.kind, item) {
            (ParamKind::Number(_), sweep::Item::Number(raw)) => {
                let si = conversion.to_si(*raw);
                match not_allowed(si, &fmt_num(*raw)) {
                    Some(e) => Ok((None, Some(e))),
                    None => Ok((Some(Value::Number(si)), None)),
                }
            }
            (ParamKind::Number(dim), sweep::Item::Text(t)) => {
                let Some(raw) = parse_number(t) else {
                    return Err(bad_text(
                        t,
                        format!(
                            "a number such as `2.5`, `-1e-3` or a sweep; its unit ({}) goes in the header",
                            dim.name
                        ),
                    ));
                };
                let si = conversion.to_si(raw);
                match not_allowed(si, t) {
                    Some(e) => Ok((None, Some(e))),
                    None => Ok((Some(Value::Number(si)), None)),
                }
            }
            (ParamKind::Integer, item) => {
                let v = match item {
                    sweep::Item::Number(v) => Some(*v),
                    sweep::Item::Text(t) => parse_number(t),
                };
                match v {
                    Some(v) if v.is_finite() && v.fract() == 0.0 && v.abs() < 9.0e15 => {
                        match not_allowed(v, &fmt_num(v)) {
                            Some(e) => Ok((None, Some(e))),
                            None => Ok((Some(Value::Integer(v as i64)), None)),
                        }
                    }
                    _ => Err(bad_text(
                        &item_text(item),
                        "a whole number such as `3`".into(),
                    )),
                }
            }
            (ParamKind::Bool, sweep::Item::Text(t)) => match t.to_ascii_lowercase().as_str() {
                "true" | "yes" | "1" => Ok((Some(Value::Bool(true)), None)),
                "false" | "no" | "0" => Ok((Some(Value::Bool(false)), None)),
                _ => Err(bad_text(t, "one of true, false, yes, no, 1, 0".into())),
            },
            (ParamKind::Choice(names), sweep::Item::Text(t)) => {
                match names.iter().position(|n| n.eq_ignore_ascii_case(t)) {
                    Some(i) => Ok((Some(Value::Choice(i)), None)),
                    None => Err(bad_text(t, format!("one of: {}", names.join(", ")))),
                }
            }
            (ParamKind::Bool | ParamKind::Choice(_), sweep::Item::Number(_)) => Err(self
                .cell_error(
                    line,
                    col,
                    format!("`{}` takes names, not a numeric range", spec.name),
                )
                .help("list the values instead, e.g. `a;b;c`")),
        }
    }

    /// The resolved input columns: union of the solvers' parameters, checked
    /// for consistency, and no header column left unused.
    fn columns(&self) -> Result<Vec<InputColumn>, FileError> {
        let mut cols: Vec<InputColumn> = Vec::new();
        for solver in &self.solvers {
            for p in solver.params() {
                if let Some(c) = cols.iter().find(|c| c.name == p.name) {
                    if !same_kind(c.kind, p.kind) {
                        return Err(FileError::new(
                            self.path,
                            format!(
                                "column `{}` means different things to the solvers in this matrix",
                                p.name
                            ),
                        )
                        .help("put rows of these solvers in separate matrix files"));
                    }
                    continue;
                }
                let (unit, conversion) = match p.kind {
                    ParamKind::Number(dim) => (
                        dim.default_unit,
                        units::conversion(dim.default_unit, dim).unwrap_or(Conversion::IDENTITY),
                    ),
                    ParamKind::Integer => ("-", Conversion::IDENTITY),
                    _ => ("", Conversion::IDENTITY),
                };
                cols.push(InputColumn {
                    name: p.name,
                    kind: p.kind,
                    unit,
                    conversion,
                });
            }
        }
        let header_line = self.header_line();
        for (col, h) in self.header.iter().enumerate() {
            let used = self
                .bindings
                .iter()
                .any(|b| !matches!(b[col], Binding::Foreign));
            if !used {
                let mut accepted: Vec<&str> = Vec::new();
                for s in &self.solvers {
                    for p in s.params() {
                        if !accepted.contains(&p.name) {
                            accepted.push(p.name);
                        }
                    }
                }
                return Err(self
                    .cell_error(header_line, h.field, format!("unknown column `{}`", h.name))
                    .help(format!(
                        "columns accepted here: case, solver, {}",
                        accepted.join(", ")
                    )));
            }
        }
        Ok(cols)
    }
}

fn same_kind(a: ParamKind, b: ParamKind) -> bool {
    match (a, b) {
        (ParamKind::Number(x), ParamKind::Number(y)) => x.exps == y.exps,
        (ParamKind::Integer, ParamKind::Integer) | (ParamKind::Bool, ParamKind::Bool) => true,
        (ParamKind::Choice(x), ParamKind::Choice(y)) => x == y,
        _ => false,
    }
}

fn item_text(item: &sweep::Item) -> String {
    match item {
        sweep::Item::Text(t) => t.clone(),
        sweep::Item::Number(v) => fmt_num(*v),
    }
}

fn param_names(specs: &[ParamSpec]) -> String {
    specs.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
}

/// Shortest round-trip text of a number for messages and labels, without
/// ryu's `.0` on whole numbers (`2`, not `2.0`).
pub fn fmt_num(v: f64) -> String {
    let mut b = ryu::Buffer::new();
    let s = b.format(v);
    s.strip_suffix(".0").unwrap_or(s).to_string()
}

/// A decimal number as a spreadsheet writes it: optional sign, digits, point,
/// exponent. `inf`/`nan` are read (and then rejected as non-finite); a decimal
/// comma is not a number.
pub fn parse_number(t: &str) -> Option<f64> {
    let t = t.trim();
    let body = t.strip_prefix(['+', '-']).unwrap_or(t);
    let ok = !body.is_empty()
        && (body
            .bytes()
            .all(|b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'E' | b'+' | b'-'))
            || matches!(
                body.to_ascii_lowercase().as_str(),
                "inf" | "infinity" | "nan"
            ));
    if ok { t.parse().ok() } else { None }
}

/// Describe a range in the parameter's default unit, e.g. `> 0 kg`.
pub fn describe_range(r: &Range, kind: ParamKind) -> String {
    match kind {
        ParamKind::Number(dim) => match units::conversion(dim.default_unit, dim) {
            Ok(c) => describe_range_in(r, c, dim.default_unit),
            Err(_) => describe_range_in(r, Conversion::IDENTITY, dim.si_unit),
        },
        _ => describe_range_in(r, Conversion::IDENTITY, "-"),
    }
}

/// Describe a range in the unit a column is written in (`conversion` is that
/// unit's conversion to SI), so a message uses the user's own unit.
pub fn describe_range_in(r: &Range, conversion: Conversion, unit: &str) -> String {
    let show = |v: f64| {
        let x = fmt_num(conversion.from_si(v));
        if unit.is_empty() || unit == "-" {
            x
        } else {
            format!("{x} {unit}")
        }
    };
    let lo = match r.min {
        Bound::Unbounded => None,
        Bound::Inclusive(v) => Some(format!("≥ {}", show(v))),
        Bound::Exclusive(v) => Some(format!("> {}", show(v))),
    };
    let hi = match r.max {
        Bound::Unbounded => None,
        Bound::Inclusive(v) => Some(format!("≤ {}", show(v))),
        Bound::Exclusive(v) => Some(format!("< {}", show(v))),
    };
    match (lo, hi) {
        (None, None) => "any finite number".into(),
        (Some(l), None) => l,
        (None, Some(h)) => h,
        (Some(l), Some(h)) => format!("{l} and {h}"),
    }
}
