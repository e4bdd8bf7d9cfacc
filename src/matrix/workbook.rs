//! Workbooks as matrix files: `.xlsx`, `.xlsm` (Excel) and `.ods` (LibreOffice).
//!
//! Every worksheet whose first row after its directives names `case` and
//! `solver` is one matrix, named `<file stem>.<sheet name>`; other sheets
//! (notes, charts, lookup tables) are skipped and listed on the report's index.
//! A sheet is read exactly like a CSV file, through the same parser
//! ([`super::record`]): directives are the leading column-A cells that start
//! with `#`, then the header row, then one row per case; rows whose first cell
//! starts with `#` are comments, blank rows and wholly blank columns are
//! skipped. Numeric cells (and formulas' cached values) go to the parameter as
//! numbers, never through text; text cells are parsed as CSV cells are (units
//! in headers, sweeps). Dates and formula errors are file errors, as are merged
//! cells (a merged cell's value belongs to its first cell, the others would
//! silently read as defaults) and formulas saved without their values.
//!
//! Each format has its own reader that holds the cells a sheet uses, never
//! its grid: an .xlsx/.xlsm file is first read by [`xlsx`], a byte scanner
//! that gives calamine's cells at a third of its cost (a 100,000-row sheet
//! then parses in 1.2 to 1.4 times the CPU of its CSV) or declines the
//! file, which calamine then streams: every error, and every construct the
//! scanner does not know, goes through calamine. An .ods file is read by
//! [`ods`], an .xls (BIFF8) file by [`xls`]; calamine, which builds every
//! sheet's grid from its first used cell to its last, reads only the older
//! .xls files (BIFF5), within `--max-grid-cells`. calamine stays the
//! reference: the differential tests compare every reader with it.

use super::error::{FileError, Location, cell_name, quote};
use super::record::{Field, Record};
use super::{Limits, Matrix, Origin, Parser, Source, file_stem, hex};
use crate::solvers::Catalogue;
use calamine::{
    Data, DataRef, Dimensions, Range, Reader, SheetType, SheetVisible, Xls, Xlsx, XlsxCellReader,
};
use sha2::{Digest, Sha256};
use std::io::Cursor;
use std::path::Path;

mod archive;
mod ods;
mod refusal;
mod xls;
mod xlsx;

/// The longest piece of a part's XML held at once (a row of a sheet, an
/// item of the shared strings): four cells at the cell limit, at least
/// 64 MiB. A longer element (a cell that inflates to a gigabyte) is
/// refused at its cell, not read.
fn region_limit(limits: &Limits) -> usize {
    (64usize << 20).max(limits.max_cell_bytes.saturating_mul(4))
}

/// File extensions read as workbooks (case-insensitive).
pub const EXTENSIONS: &[&str] = &["xlsx", "xlsm", "xls", "ods"];

/// Workbook formats that are not read, for a clear error instead of
/// "invalid UTF-8": Excel's binary workbook (calamine reads it, but no
/// program here can write a test file of it, so its reading is untested)
/// and Apple Numbers.
pub const UNREAD_EXTENSIONS: &[&str] = &["xlsb", "numbers"];

/// The error for a workbook format that is not read (by its extension).
pub fn unread_format(path: &Path) -> Option<FileError> {
    let x = path.extension()?.to_str()?;
    UNREAD_EXTENSIONS
        .iter()
        .find(|e| x.eq_ignore_ascii_case(e))?;
    Some(
        FileError::new(path, format!("`.{x}` workbooks are not read"))
            .help("save it as .xlsx (Excel: File › Save As › Excel Workbook), .xls or .ods, or export each sheet as CSV UTF-8: matrix files are .csv, .xlsx, .xlsm, .xls and .ods"),
    )
}

/// True when `path` names a workbook by its extension.
pub fn is_workbook(path: &Path) -> bool {
    path.extension()
        .and_then(|x| x.to_str())
        .is_some_and(|x| EXTENSIONS.iter().any(|e| x.eq_ignore_ascii_case(e)))
}

/// The workbook formats read, by file extension.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Format {
    /// .xlsx and .xlsm (Office Open XML): sheets are streamed.
    Xlsx,
    /// .xls (Excel 97–2003).
    Xls,
    /// .ods (OpenDocument).
    Ods,
}

impl Format {
    fn of(path: &Path) -> Format {
        let is = |x: &str| path.extension().is_some_and(|e| e.eq_ignore_ascii_case(x));
        if is("ods") {
            Format::Ods
        } else if is("xls") {
            Format::Xls
        } else {
            Format::Xlsx
        }
    }
}

/// Where a sheet's matrix lies, for error positions: the header row and the
/// sheet columns the matrix reads.
pub struct Grid {
    sheet: String,
    /// 1-based sheet row of the header (rows above it hold directives).
    header_row: u64,
    /// 0-based sheet column of each field (the header's non-blank cells).
    columns: Vec<u32>,
}

impl Grid {
    /// The sheet column (0-based) of field `field` of 1-based row `row`: a
    /// directive row has one field, its column-A cell.
    fn column(&self, row: u64, field: usize) -> u32 {
        if row < self.header_row {
            return 0;
        }
        self.columns.get(field).copied().unwrap_or(0)
    }

    /// The A1 name of field `field` of 1-based row `row`.
    pub(super) fn cell_name(&self, row: u64, field: usize) -> String {
        cell_name(row, self.column(row, field) as usize + 1)
    }

    /// An error at field `field` of 1-based row `row`. The sheet reader,
    /// which holds the row, quotes the cell's content ([`quote_cell`]).
    pub(super) fn cell_error(
        &self,
        path: &Path,
        row: u64,
        field: usize,
        message: String,
    ) -> FileError {
        FileError::new(path, message)
            .in_sheet(&self.sheet)
            .at(Location {
                line: row,
                column: self.column(row, field) as usize + 1,
                source_line: String::new(),
                width: 0,
            })
    }

    /// An error about the whole of 1-based row `row`.
    pub(super) fn row_error(&self, path: &Path, row: u64, message: String) -> FileError {
        FileError::new(path, message)
            .in_sheet(&self.sheet)
            .at(Location {
                line: row,
                column: 0,
                source_line: String::new(),
                width: 0,
            })
    }
}

/// A cell's content as the user sees it in the formula bar, for snippets.
fn shown(d: &DataRef) -> String {
    match d {
        DataRef::Empty => String::new(),
        DataRef::String(s) => s.clone(),
        DataRef::SharedString(s) => s.to_string(),
        DataRef::Float(v) => super::fmt_num(*v),
        DataRef::Int(v) => v.to_string(),
        DataRef::Bool(b) => if *b { "TRUE" } else { "FALSE" }.into(),
        DataRef::DateTime(d) => format!("(date) {}", d.as_f64()),
        DataRef::DateTimeIso(s) | DataRef::DurationIso(s) => s.clone(),
        DataRef::Error(e) => e.to_string(),
    }
}

fn field<'c>(d: &'c DataRef) -> Field<'c> {
    match d {
        DataRef::Empty => Field::Text(""),
        DataRef::String(s) => Field::Text(s),
        DataRef::SharedString(s) => Field::Text(s),
        DataRef::Float(v) => Field::Number(*v),
        DataRef::Int(v) => Field::Number(*v as f64),
        DataRef::Bool(b) => Field::Bool(*b),
        DataRef::DateTime(_) | DataRef::DateTimeIso(_) | DataRef::DurationIso(_) => Field::Date,
        DataRef::Error(e) => Field::FormulaError(e.to_string()),
    }
}

fn is_blank(d: &DataRef) -> bool {
    match d {
        DataRef::Empty => true,
        DataRef::String(s) => s.trim().is_empty(),
        DataRef::SharedString(s) => s.trim().is_empty(),
        _ => false,
    }
}

fn starts_with_hash<'c>(d: &'c DataRef) -> Option<&'c str> {
    match d {
        DataRef::String(s) => s.trim_start().strip_prefix('#'),
        DataRef::SharedString(s) => s.trim_start().strip_prefix('#'),
        _ => None,
    }
}

/// A cell of a range (an .ods sheet) as the streaming reader hands cells over.
fn data_ref(d: &Data) -> DataRef<'_> {
    match d {
        Data::Empty => DataRef::Empty,
        Data::String(s) => DataRef::SharedString(s),
        Data::Float(v) => DataRef::Float(*v),
        Data::Int(v) => DataRef::Int(*v),
        Data::Bool(b) => DataRef::Bool(*b),
        Data::DateTime(d) => DataRef::DateTime(*d),
        Data::DateTimeIso(s) => DataRef::DateTimeIso(s.clone()),
        Data::DurationIso(s) => DataRef::DurationIso(s.clone()),
        Data::Error(e) => DataRef::Error(e.clone()),
    }
}

/// One worksheet row's table cells, in field order.
struct SheetRow<'r, 'c> {
    cells: &'r [DataRef<'c>],
}

impl Record for SheetRow<'_, '_> {
    fn len(&self) -> usize {
        self.cells.len()
    }
    fn field(&self, i: usize) -> Field<'_> {
        field(&self.cells[i])
    }
}

/// A used cell of a worksheet row: not empty, or holding a formula.
struct SheetCell<'c> {
    /// 0-based sheet column.
    column: u32,
    value: DataRef<'c>,
    formula: bool,
}

/// A worksheet's rows in sheet order, one at a time: an .xlsx sheet is
/// streamed from its XML (never held whole), an .ods sheet comes from the
/// range calamine reads.
trait SheetRows<'c> {
    /// Fill `cells` with the next row's used cells, in column order, and
    /// give its 0-based row; `None` after the last row.
    fn next_row(&mut self, cells: &mut Vec<SheetCell<'c>>) -> Result<Option<u32>, String>;
}

/// A worksheet's cells in document order, each with its 0-based row: what
/// [`Grouped`] makes rows of.
trait SheetCells<'c> {
    fn next_cell(&mut self) -> Result<Option<(u32, SheetCell<'c>)>, String>;
}

/// Cells grouped into rows as calamine's readers group them: consecutive
/// cells of one row make it, empty cells without a formula are dropped.
/// Shared by calamine's streamed reader and our own ([`xlsx`]).
struct Grouped<'c, S> {
    cells: S,
    /// The first cell of the next row, read while looking for the row's end.
    pending: Option<(u32, SheetCell<'c>)>,
    /// The source gave its last cell (it must not be asked again).
    done: bool,
    /// The position (0-based row, column) of the last cell given.
    last: Option<(u32, u32)>,
}

impl<'c, S> Grouped<'c, S> {
    fn new(cells: S) -> Self {
        Grouped {
            cells,
            pending: None,
            done: false,
            last: None,
        }
    }

    /// A sheet's cells come in row order, and in column order within a row
    /// (ECMA-376 Part 1 §18.3.1.73 and §18.3.1.4 say so of SpreadsheetML;
    /// Excel repairs a file whose cells do not). A cell at or before the
    /// last one would be read twice or into the wrong field: refused.
    fn in_order(&mut self, at: (u32, u32)) -> Result<(), String> {
        if let Some(last) = self.last.replace(at)
            && at <= last
        {
            let name = |(r, c): (u32, u32)| cell_name(u64::from(r) + 1, c as usize + 1);
            return Err(format!(
                "cell {} comes after cell {}: a sheet's cells must be in row and column order, each once (the file is malformed)",
                name(at),
                name(last)
            ));
        }
        Ok(())
    }
}

impl<'c, S: SheetCells<'c>> SheetRows<'c> for Grouped<'c, S> {
    fn next_row(&mut self, cells: &mut Vec<SheetCell<'c>>) -> Result<Option<u32>, String> {
        cells.clear();
        let mut row = None;
        loop {
            let next = match self.pending.take() {
                Some(p) => Some(p),
                None if self.done => None,
                None => {
                    let next = self.cells.next_cell()?;
                    if let Some((r, c)) = &next {
                        self.in_order((*r, c.column))?;
                    }
                    next
                }
            };
            let Some((r, cell)) = next else {
                self.done = true;
                return Ok(row);
            };
            match row {
                None => row = Some(r),
                Some(current) if current != r => {
                    self.pending = Some((r, cell));
                    return Ok(row);
                }
                Some(_) => {}
            }
            if cell.formula || cell.value != DataRef::Empty {
                cells.push(cell);
            }
        }
    }
}

/// The cells of an .xlsx/.xlsm worksheet as calamine streams them from its XML.
struct XlsxCells<'a> {
    reader: XlsxCellReader<'a, Cursor<Vec<u8>>>,
    /// Read each cell's formula too (calamine's plain cell reading is
    /// faster, for sheets known to have none).
    formulas: bool,
}

impl<'a> SheetCells<'a> for XlsxCells<'a> {
    fn next_cell(&mut self) -> Result<Option<(u32, SheetCell<'a>)>, String> {
        if self.formulas {
            let c = self
                .reader
                .next_cell_with_formula_metadata()
                .map_err(|e| e.to_string())?;
            return Ok(c.map(|c| {
                let cell = SheetCell {
                    column: c.pos.1,
                    value: c.value,
                    formula: c.formula.is_some(),
                };
                (c.pos.0, cell)
            }));
        }
        let c = self.reader.next_cell().map_err(|e| e.to_string())?;
        Ok(c.map(|c| {
            let (r, column) = c.get_position();
            let cell = SheetCell {
                column,
                value: c.get_value().clone(),
                formula: false,
            };
            (r, cell)
        }))
    }
}

/// The cells of a worksheet read whole (.xls), with its formulas.
struct RangeRows<'r> {
    rows: calamine::Rows<'r, Data>,
    formulas: &'r Range<String>,
    /// 0-based sheet row and column of the range's first cell.
    start: (u32, u32),
    /// 0-based sheet row of the next row.
    next: u32,
}

impl<'r> RangeRows<'r> {
    fn new(range: &'r Range<Data>, formulas: &'r Range<String>) -> Self {
        let start = range.start().unwrap_or((0, 0));
        RangeRows {
            rows: range.rows(),
            formulas,
            start,
            next: start.0,
        }
    }
}

impl<'r> SheetRows<'r> for RangeRows<'r> {
    fn next_row(&mut self, cells: &mut Vec<SheetCell<'r>>) -> Result<Option<u32>, String> {
        cells.clear();
        let Some(row) = self.rows.next() else {
            return Ok(None);
        };
        let r = self.next;
        self.next += 1;
        for (j, d) in row.iter().enumerate() {
            let column = self.start.1 + j as u32;
            let formula = self
                .formulas
                .get_value((r, column))
                .is_some_and(|f| !f.is_empty());
            if formula || *d != Data::Empty {
                cells.push(SheetCell {
                    column,
                    value: data_ref(d),
                    formula,
                });
            }
        }
        Ok(Some(r))
    }
}

/// Why reading a sheet stopped.
enum Stop {
    File(FileError),
    /// A formula cell the matrix reads has no saved value (0-based row and
    /// column): the caller, which can read the formula, reports it.
    NoValue {
        row: u32,
        column: u32,
    },
}

impl From<FileError> for Stop {
    fn from(e: FileError) -> Self {
        Stop::File(e)
    }
}

/// The opened workbook, by format (one per file: the size difference of
/// the readers does not matter).
#[allow(clippy::large_enum_variant)]
enum Book {
    Xlsx(Xlsx<Cursor<Vec<u8>>>),
    Xls(Xls<Cursor<Vec<u8>>>),
}

/// A sheet of a workbook: its name and whether it is read at all.
struct SheetEntry {
    name: String,
    worksheet: bool,
    hidden: bool,
}

impl Book {
    fn sheets(&self) -> Vec<SheetEntry> {
        let meta = match self {
            Book::Xlsx(b) => b.sheets_metadata(),
            Book::Xls(b) => b.sheets_metadata(),
        };
        meta.iter()
            .map(|s| SheetEntry {
                name: s.name.clone(),
                worksheet: s.typ == SheetType::WorkSheet,
                hidden: s.visible != SheetVisible::Visible,
            })
            .collect()
    }

    fn range(&mut self, name: &str) -> Result<Range<Data>, String> {
        match self {
            Book::Xlsx(b) => b.worksheet_range(name).map_err(|e| e.to_string()),
            Book::Xls(b) => b.worksheet_range(name).map_err(|e| e.to_string()),
        }
    }

    fn formulas(&mut self, name: &str) -> Result<Range<String>, String> {
        match self {
            Book::Xlsx(b) => b.worksheet_formula(name).map_err(|e| e.to_string()),
            Book::Xls(b) => b.worksheet_formula(name).map_err(|e| e.to_string()),
        }
    }

    /// The merged regions of a sheet.
    fn merges(&mut self, name: &str) -> Result<Option<Vec<Dimensions>>, String> {
        match self {
            Book::Xlsx(b) => b
                .merge_cells_by_sheet_name(name)
                .map(Some)
                .map_err(|e| e.to_string()),
            Book::Xls(b) => b
                .merge_cells_by_sheet_name(name)
                .map(Some)
                .map_err(|e| e.to_string()),
        }
    }

    /// The content and formula of one cell (0-based), for an error's
    /// snippet: an .xlsx sheet is streamed to the cell (a far cell costs
    /// no grid); .xls sheets are read whole, within `--max-grid-cells`.
    fn cell_at(&mut self, name: &str, at: (u32, u32)) -> Result<(String, String), String> {
        if let Book::Xlsx(b) = self {
            let mut reader = b.worksheet_cells_reader(name).map_err(|e| e.to_string())?;
            while let Some(c) = reader.next_cell_with_formula().map_err(|e| e.to_string())? {
                if c.pos == at {
                    return Ok((shown(&c.value), c.formula.unwrap_or_default()));
                }
            }
            return Ok(Default::default());
        }
        let content = self
            .range(name)?
            .get_value(at)
            .map(|d| shown(&data_ref(d)))
            .unwrap_or_default();
        let formula = self
            .formulas(name)?
            .get_value(at)
            .cloned()
            .unwrap_or_default();
        Ok((content, formula))
    }

    /// Read one sheet's matrix (`None`: the sheet holds none); `formulas`:
    /// the sheet may hold formulas, whose saved values are then checked.
    fn read_sheet(
        &mut self,
        input: &SheetInput,
        formulas: bool,
        xls_strings: Option<&xls::Scan>,
    ) -> Result<Option<SheetMatrix>, Stop> {
        let unreadable = |e: String| Stop::File(unreadable(input.path, e).in_sheet(input.sheet));
        match self {
            Book::Xlsx(b) => {
                let reader = match b.worksheet_cells_reader(input.sheet) {
                    Ok(r) => r,
                    Err(calamine::XlsxError::NotAWorksheet(_)) => return Ok(None),
                    Err(e) => return Err(unreadable(e.to_string())),
                };
                read_sheet(&mut Grouped::new(XlsxCells { reader, formulas }), input)
            }
            Book::Xls(_) => {
                // Read whole: calamine streams only .xlsx sheets.
                let range = self.range(input.sheet).map_err(unreadable)?;
                if let Some(scan) = xls_strings {
                    scan.check_strings(input.path, input.sheet, &range)?;
                }
                let formulas = self.formulas(input.sheet).map_err(unreadable)?;
                read_sheet(&mut RangeRows::new(&range, &formulas), input)
            }
        }
    }
}

fn unreadable(path: &Path, e: String) -> FileError {
    FileError::new(path, format!("cannot read the workbook: {e}")).help(
        "save it from Excel or LibreOffice as .xlsx, .xls or .ods (or export each sheet as CSV UTF-8)",
    )
}

/// Read every matrix sheet of a workbook.
pub fn load(path: &Path, limits: &Limits, solvers: &Catalogue) -> Result<Vec<Matrix>, FileError> {
    let bytes = super::read_bounded(path, limits, "split the matrices into several workbooks")?;
    parse_with(path, bytes, limits, solvers)
}

/// What every sheet of one workbook is read with.
struct SheetInput<'i> {
    path: &'i Path,
    stem: &'i str,
    sheet: &'i str,
    sha256: &'i str,
    limits: &'i Limits,
    solvers: &'i Catalogue,
}

/// Parse workbook bytes; `path` names the file in messages and, with each
/// sheet's name, the matrices. An .xlsx/.xlsm file is first read by
/// [`xlsx`], which gives calamine's reading faster or declines it.
pub fn parse(path: &Path, bytes: Vec<u8>, limits: &Limits) -> Result<Vec<Matrix>, FileError> {
    parse_with(path, bytes, limits, &Catalogue::builtin())
}

/// [`parse`] with the solvers of `solvers` (the built-ins and those
/// declared for the run).
pub fn parse_with(
    path: &Path,
    bytes: Vec<u8>,
    limits: &Limits,
    solvers: &Catalogue,
) -> Result<Vec<Matrix>, FileError> {
    // A reader that panics on a malformed file (calamine has, on a cut
    // .xls record) ends in a file error, not the process.
    let read = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        parse_unguarded(path, bytes, limits, solvers)
    }));
    read.unwrap_or_else(|_| {
        Err(unreadable(
            path,
            "the workbook reader failed on a malformed part of the file".into(),
        ))
    })
}

fn parse_unguarded(
    path: &Path,
    bytes: Vec<u8>,
    limits: &Limits,
    solvers: &Catalogue,
) -> Result<Vec<Matrix>, FileError> {
    let sha256 = hex(&Sha256::digest(&bytes));
    let format = Format::of(path);
    if format != Format::Xls {
        archive::check(path, &bytes, limits)?;
    }
    let fast = match format {
        Format::Xlsx => xlsx::parse(path, &bytes, &sha256, limits, solvers),
        Format::Xls => xls::parse(path, &bytes, &sha256, limits, solvers),
        Format::Ods => Err(xlsx::Fast::Decline),
    };
    match fast {
        Ok(matrices) => return Ok(matrices),
        Err(xlsx::Fast::File(e)) => return Err(e),
        Err(xlsx::Fast::Decline) => {}
    }
    // calamine inflates and allocates as the file says: bound what it can
    // be asked for first (inflated sizes, cell text, the grids it builds,
    // references that would not resolve).
    let mut xls_strings = None;
    match format {
        Format::Xlsx => {
            archive::inflate_all(path, &bytes, limits)?;
            xlsx::audit(path, &bytes, limits)?;
        }
        Format::Ods => {
            archive::inflate_all(path, &bytes, limits)?;
            return ods::parse(path, &bytes, &sha256, limits, solvers);
        }
        Format::Xls => {
            xls_strings = Some(xls::scan(path, &bytes, limits)?);
        }
    }
    // calamine finds merged regions by parsing a sheet's XML once more (as
    // long as reading its cells): look for them only when some sheet has
    // any; and read formulas only when some sheet has them.
    let xml = if format == Format::Xlsx {
        scan_sheet_xml(&bytes)
    } else {
        SheetXml::UNKNOWN
    };
    let open = |e: String| unreadable(path, e);
    let mut book = match format {
        Format::Xlsx => Book::Xlsx(Xlsx::new(Cursor::new(bytes)).map_err(|e| open(e.to_string()))?),
        Format::Xls => Book::Xls(Xls::new(Cursor::new(bytes)).map_err(|e| open(e.to_string()))?),
        Format::Ods => unreachable!("read by ods::parse above"),
    };
    let entries = book.sheets();
    assemble(
        path,
        entries,
        &sha256,
        limits,
        solvers,
        |input: &SheetInput| {
            let sheet = input.sheet;
            let read = book.read_sheet(input, xml.formulas, xls_strings.as_ref());
            if matches!(read, Ok(None)) {
                return Ok(None);
            }
            // Merged cells explain a sheet's other problems (blank cells), so
            // they are reported first.
            if xml.merges {
                merged_error(path, &mut book, sheet)?;
            }
            match read {
                Ok(Some(m)) => {
                    if let Book::Xlsx(x) = &mut book
                        && !m.percent_columns.is_empty()
                    {
                        percent_error(path, x, sheet, &m.percent_columns)?;
                    }
                    Ok(Some(m.matrix))
                }
                Ok(None) => unreachable!("returned above"),
                Err(Stop::NoValue { row, column }) => {
                    let (_, f) = book
                        .cell_at(sheet, (row, column))
                        .map_err(|e| unreadable(path, e).in_sheet(sheet))?;
                    Err(formula_without_value(path, sheet, row, column, &f))
                }
                Err(Stop::File(mut e)) => {
                    e.sheet.get_or_insert_with(|| Box::new(sheet.to_string()));
                    Err(e)
                }
            }
        },
    )
}

/// The matrices of a workbook's sheets, in workbook order: `read` gives a
/// visible worksheet's matrix (`None`: the sheet holds none, it is listed
/// as skipped); hidden sheets are listed and warned about, sheets whose
/// report folders would collide are an error, and so is a workbook without
/// any matrix. Shared by the calamine and the [`xlsx`] readers.
fn assemble<E: From<FileError>>(
    path: &Path,
    entries: Vec<SheetEntry>,
    sha256: &str,
    limits: &Limits,
    solvers: &Catalogue,
    mut read: impl FnMut(&SheetInput) -> Result<Option<Matrix>, E>,
) -> Result<Vec<Matrix>, E> {
    let stem = file_stem(path);
    let mut matrices: Vec<Matrix> = Vec::new();
    let (mut skipped, mut hidden) = (Vec::new(), Vec::new());
    for entry in entries {
        let sheet = entry.name;
        if !entry.worksheet {
            skipped.push(sheet);
            continue;
        }
        // A hidden sheet is one the user does not see in the workbook:
        // running its rows would run cases nobody reviewed.
        if entry.hidden {
            hidden.push(sheet);
            continue;
        }
        let input = SheetInput {
            path,
            stem: &stem,
            sheet: &sheet,
            sha256,
            limits,
            solvers,
        };
        let Some(m) = read(&input)? else {
            skipped.push(sheet);
            continue;
        };
        let folder = crate::format::folder_name(&m.name).to_ascii_lowercase();
        if let Some(first) = matrices
            .iter()
            .find(|o| crate::format::folder_name(&o.name).to_ascii_lowercase() == folder)
        {
            return Err(FileError::new(
                path,
                format!(
                    "sheets {} and {} would write the same report folder `{}`",
                    quote(first.origin.sheet.as_deref().unwrap_or("")),
                    quote(&sheet),
                    crate::format::folder_name(&m.name)
                ),
            )
            .in_sheet(&sheet)
            .help("rename one of the sheets: report folder names keep letters, digits, `-`, `_` and `.`, and ignore case")
            .into());
        }
        matrices.push(m);
    }
    let Some(first) = matrices.first_mut() else {
        let mut names: Vec<String> = skipped.iter().map(|s| quote(s)).collect();
        names.extend(hidden.iter().map(|s| format!("{} (hidden)", quote(s))));
        return Err(FileError::new(
            path,
            format!("no sheet holds a matrix (sheets: {})", names.join(", ")),
        )
        .help("a matrix sheet's first row (after `#` directive cells in column A) names a `case` and a `solver` column; hidden sheets are not read (unhide them to run them)")
        .into());
    };
    for h in &hidden {
        first.warnings.push(format!(
            "sheet {} is hidden and was not read (unhide it to run its cases)",
            quote(h)
        ));
    }
    first.origin.skipped_sheets = skipped;
    first.origin.hidden_sheets = hidden;
    Ok(matrices)
}

/// The cells of every worksheet of an .xlsx/.xlsm file as the fast reader
/// gives them, for the differential tests against calamine (`Err`: the
/// reader declines the file).
#[doc(hidden)]
pub fn xlsx_cells(bytes: &[u8]) -> Result<Vec<xlsx::SheetCells>, String> {
    xlsx::cells(bytes)
}

/// The used cells of every worksheet of an .xls (BIFF8) file as its own
/// reader gives them, for the differential tests against calamine.
#[doc(hidden)]
pub fn xls_cells(bytes: &[u8]) -> Result<Vec<xlsx::SheetCells>, String> {
    xls::cells(bytes)
}

/// The used cells of every sheet of an .ods file as its own reader gives
/// them, for the differential tests against calamine.
#[doc(hidden)]
pub fn ods_cells(bytes: &[u8]) -> Result<Vec<xlsx::SheetCells>, String> {
    ods::cells(bytes)
}

/// The error for the first merged region of a sheet, if it has one.
fn merged_error(path: &Path, book: &mut Book, sheet: &str) -> Result<(), FileError> {
    let merged = book
        .merges(sheet)
        .map_err(|e| unreadable(path, e).in_sheet(sheet))?;
    let Some(m) = merged.as_ref().and_then(|m| m.first()) else {
        return Ok(());
    };
    let content = book
        .cell_at(sheet, m.start)
        .map(|c| c.0)
        .unwrap_or_default();
    Err(merged_cells(path, sheet, (m.start, m.end), content))
}

/// The error for merged cells from `area.0` to `area.1` (0-based row and
/// column), `content` the first cell's.
fn merged_cells(
    path: &Path,
    sheet: &str,
    area: ((u32, u32), (u32, u32)),
    content: String,
) -> FileError {
    let (start, end) = area;
    let first = cell_name(u64::from(start.0) + 1, start.1 as usize + 1);
    let last = cell_name(u64::from(end.0) + 1, end.1 as usize + 1);
    FileError::new(path, format!("cells {first}:{last} are merged"))
        .in_sheet(sheet)
        .at(Location {
            line: u64::from(start.0) + 1,
            column: start.1 as usize + 1,
            source_line: content,
            width: 1,
        })
        .help("unmerge them (Home › Merge & Center › Unmerge Cells) and fill each cell: a merged cell's value belongs to its first cell only, the others would read as empty")
}

/// A numeric cell formatted as a percentage in a `[%]` column: the cell
/// holds the fraction (25 % is 0.25), which the unit would divide by 100
/// again. Only .xlsx/.xlsm sheets give cell formats (calamine reads none
/// for .xls and .ods); this reads the sheet once more, for sheets with a
/// `%` column only.
fn percent_error(
    path: &Path,
    book: &mut Xlsx<Cursor<Vec<u8>>>,
    sheet: &str,
    columns: &[u32],
) -> Result<(), FileError> {
    let open = |e: calamine::XlsxError| unreadable(path, e.to_string()).in_sheet(sheet);
    let mut reader = book.worksheet_cells_reader(sheet).map_err(open)?;
    while let Some((cell, style)) = reader.next_cell_with_style_id().map_err(open)? {
        let (row, column) = cell.get_position();
        let v = match cell.get_value() {
            DataRef::Float(v) => *v,
            DataRef::Int(v) => *v as f64,
            _ => continue,
        };
        let percent = reader
            .styles()
            .get(style)
            .and_then(|s| s.number_format.as_ref())
            .is_some_and(|f| is_percent_format(&f.format_code));
        if percent && columns.contains(&column) {
            return Err(percent_cell(path, sheet, (row, column), v));
        }
    }
    Ok(())
}

/// A sheet's matrix, unless a percentage cell lies in one of its `[%]`
/// columns: `percent` holds the first percentage cell of each sheet column
/// (0-based column → row and value), as the .ods and .xls readers find
/// them; the first in sheet order is the error.
fn without_percent_cells(
    path: &Path,
    sheet: &str,
    m: SheetMatrix,
    percent: &std::collections::BTreeMap<u32, (u32, f64)>,
) -> Result<Matrix, FileError> {
    let first = m
        .percent_columns
        .iter()
        .filter_map(|c| percent.get(c).map(|&(r, v)| (r, *c, v)))
        .min_by_key(|&(r, c, _)| (r, c));
    match first {
        Some((r, c, v)) => Err(percent_cell(path, sheet, (r, c), v)),
        None => Ok(m.matrix),
    }
}

/// The error for a numeric cell (0-based `at`) formatted as a percentage
/// in a `[%]` column.
fn percent_cell(path: &Path, sheet: &str, at: (u32, u32), v: f64) -> FileError {
    let shown = super::fmt_num(v);
    FileError::new(
        path,
        format!(
            "the cell is formatted as a percentage: it holds the fraction {shown}, which the `[%]` column would read as {shown} %"
        ),
    )
    .in_sheet(sheet)
    .at(Location {
        line: u64::from(at.0) + 1,
        column: at.1 as usize + 1,
        width: shown.chars().count(),
        source_line: shown,
    })
    .help("remove the unit from the header (a percentage cell then gives its fraction, 25 % as 0.25), or format the column as Number and type 25 for 25 %")
}

/// True when a number format code shows a percentage: a `%` outside
/// quoted text and backslash escapes (`0.0%`, `0%;[Red]-0%`).
fn is_percent_format(code: &str) -> bool {
    let mut chars = code.chars();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match c {
            '"' => quoted = !quoted,
            '\\' if !quoted => {
                chars.next();
            }
            '%' if !quoted => return true,
            _ => {}
        }
    }
    false
}

/// A formula cell with no cached value reads as blank (calamine gives the
/// cell's saved value; writers that do not compute formulas may save none):
/// say so rather than let the parameter's default stand in for it.
fn formula_without_value(path: &Path, sheet: &str, row: u32, column: u32, f: &str) -> FileError {
    FileError::new(
        path,
        "the formula's saved value is empty: the workbook was saved without calculated values (or the formula gives empty text)",
    )
    .in_sheet(sheet)
    .at(Location {
        line: u64::from(row) + 1,
        column: column as usize + 1,
        source_line: format!("={f}"),
        width: f.chars().count() + 1,
    })
    .help("open the workbook in Excel or LibreOffice and save it (that stores each formula's value), or type the value")
}

/// Put the content of the cell an error points at into its snippet: the
/// parser names cells, the sheet reader holds them (the current row, and the
/// directive and header cells it keeps).
fn quote_cell(
    mut e: FileError,
    kept: &[(u64, u32, String)],
    current: Option<(u64, &[DataRef])>,
    columns: &[u32],
) -> FileError {
    if let Some(loc) = &mut e.location
        && loc.column > 0
        && loc.source_line.is_empty()
    {
        let column = (loc.column - 1) as u32;
        let text = current
            .filter(|(row, _)| *row == loc.line)
            .and_then(|(_, cells)| {
                let f = columns.binary_search(&column).ok()?;
                Some(shown(&cells[f]))
            })
            .or_else(|| {
                kept.iter()
                    .find(|k| k.0 == loc.line && k.1 == column)
                    .map(|k| k.2.clone())
            });
        if let Some(text) = text {
            loc.width = text.chars().count();
            loc.source_line = text;
        }
    }
    e
}

/// Read one worksheet row by row: directives are the leading column-A cells
/// that start with `#`, the first other row is the header (the sheet holds
/// no matrix, `None`, unless it names `case` or `solver`), then one record
/// per row through the parser CSV files use. Only the header and directive
/// cells are kept; a row is dropped once parsed.
fn read_sheet<'c>(
    rows: &mut impl SheetRows<'c>,
    input: &SheetInput,
) -> Result<Option<SheetMatrix>, Stop> {
    let path = input.path;
    let unreadable = |e: String| Stop::File(unreadable(path, e).in_sheet(input.sheet));
    let mut cells: Vec<SheetCell<'c>> = Vec::new();
    // Directive cells: (1-based row, the text after `#`); and the content of
    // the directive and header cells, for snippets.
    let mut directives: Vec<(u64, String)> = Vec::new();
    let mut kept: Vec<(u64, u32, String)> = Vec::new();
    let header = loop {
        let Some(r) = rows.next_row(&mut cells).map_err(unreadable)? else {
            return Ok(None);
        };
        let Some(first) = cells.iter().find(|c| !is_blank(&c.value)) else {
            continue;
        };
        if first.column == 0
            && let Some(rest) = starts_with_hash(&first.value)
        {
            directives.push((u64::from(r) + 1, rest.to_string()));
            kept.push((u64::from(r) + 1, 0, shown(&first.value)));
            continue;
        }
        break r;
    };
    let names = |c: &SheetCell| matches!(field(&c.value).text().trim(), "case" | "solver");
    if !cells.iter().any(names) {
        return Ok(None);
    }
    let header_row = u64::from(header) + 1;
    let columns: Vec<u32> = cells
        .iter()
        .filter(|c| !is_blank(&c.value))
        .map(|c| c.column)
        .collect();
    kept.extend(
        cells
            .iter()
            .map(|c| (header_row, c.column, shown(&c.value))),
    );
    // Sheet column → field (`NONE`: not a column of the table).
    const NONE: u32 = u32::MAX;
    let mut field_of = vec![NONE; columns.last().map_or(0, |&c| c as usize + 1)];
    for (f, &c) in columns.iter().enumerate() {
        field_of[c as usize] = f as u32;
    }
    let grid = Grid {
        sheet: input.sheet.to_string(),
        header_row,
        columns,
    };
    let columns = &grid.columns;
    let mut parser = Parser::new(
        path,
        Source::Sheet(&grid),
        Default::default(),
        input.limits,
        input.solvers,
    );
    let quoted = |e: FileError| quote_cell(e, &kept, None, columns);
    for (row, rest) in &directives {
        parser.directive(rest, *row, 1).map_err(quoted)?;
    }
    let mut dense: Vec<DataRef<'c>> = vec![DataRef::Empty; columns.len()];
    let mut reserved = None;
    let mut r = header;
    let mut read = 0u64;
    loop {
        read += 1;
        if read.is_multiple_of(65_536) && crate::interrupt::requested() {
            return Err(FileError::new(path, "interrupted").into());
        }
        let row = u64::from(r) + 1;
        // A comment row: its first cell (in or left of the table's first
        // column) starts with `#`.
        let comment = r != header
            && cells
                .iter()
                .find(|c| !is_blank(&c.value))
                .is_some_and(|c| c.column <= columns[0] && starts_with_hash(&c.value).is_some());
        if !comment {
            dense.iter_mut().for_each(|d| *d = DataRef::Empty);
            for c in cells.iter_mut() {
                match field_of.get(c.column as usize) {
                    Some(&f) if f != NONE => {
                        if c.formula && is_blank(&c.value) {
                            return Err(Stop::NoValue {
                                row: r,
                                column: c.column,
                            });
                        }
                        dense[f as usize] = std::mem::take(&mut c.value);
                    }
                    _ if is_blank(&c.value) => {}
                    // A cell outside the table: a column without a name
                    // (as a CSV row with more fields than the header).
                    _ => {
                        let n = columns.partition_point(|&k| k < c.column) + 1;
                        let content = kept
                            .iter()
                            .find(|k| k.0 == header_row && k.1 == c.column)
                            .map(|k| k.2.clone())
                            .unwrap_or_default();
                        return Err(FileError::new(path, format!("column {n} has no name"))
                            .in_sheet(input.sheet)
                            .at(Location {
                                line: header_row,
                                column: c.column as usize + 1,
                                width: content.chars().count(),
                                source_line: content,
                            })
                            .help("every header cell needs a column name")
                            .into());
                    }
                }
            }
            parser
                .record(&SheetRow { cells: &dense }, row, &mut reserved)
                .map_err(|e| quote_cell(e, &kept, Some((row, &dense)), columns))?;
        }
        match rows.next_row(&mut cells).map_err(unreadable)? {
            Some(next) => r = next,
            None => break,
        }
    }
    parser.finish(reserved.is_some()).map_err(quoted)?;
    parser.check_sampling().map_err(quoted)?;
    let matrix_columns = parser.columns().map_err(quoted)?;
    let percent_columns = parser
        .header
        .iter()
        .filter(|h| h.unit.as_deref().map(str::trim) == Some("%"))
        .map(|h| columns[h.field])
        .collect();
    let origin = Origin {
        sheet: Some(input.sheet.to_string()),
        ..Origin::default()
    };
    let m = parser
        .into_matrix(
            format!("{}.{}", input.stem, input.sheet),
            input.sha256.to_string(),
            matrix_columns,
            origin,
        )
        .map_err(quoted)?;
    Ok(Some(SheetMatrix {
        matrix: m,
        percent_columns,
    }))
}

/// A sheet's matrix, with what the caller checks after reading it.
struct SheetMatrix {
    matrix: Matrix,
    /// 0-based sheet columns whose header unit is `%`.
    percent_columns: Vec<u32>,
}

/// What a byte search of an .xlsx/.xlsm file's decompressed worksheet XML
/// finds (several times faster than calamine's XML parse of it).
#[derive(Debug, Clone, Copy, PartialEq)]
struct SheetXml {
    /// Some worksheet has a `mergeCell` element.
    merges: bool,
    /// Some worksheet may have a formula (an `f` element ends in `f>`:
    /// `</f>`, or `<f>` in a namespace prefix; a shared formula's other
    /// cells, `<f … si="0"/>`, only come with its first cell's `</f>`).
    formulas: bool,
}

impl SheetXml {
    /// What to assume when the archive cannot be searched: calamine then
    /// reads it properly (or reports why not).
    const UNKNOWN: SheetXml = SheetXml {
        merges: true,
        formulas: true,
    };
}

/// Search every worksheet of an .xlsx/.xlsm file (streamed through a small
/// buffer) for merged cells and formulas. A needle's false positives (the
/// text in an inline string) only cost the slower reading.
fn scan_sheet_xml(bytes: &[u8]) -> SheetXml {
    use memchr::memmem::Finder;
    use std::io::Read;
    let (merge, formula) = (Finder::new(b"mergeCell"), Finder::new(b"f>"));
    let Ok(mut zip) = zip::ZipArchive::new(Cursor::new(bytes)) else {
        return SheetXml::UNKNOWN;
    };
    let mut found = SheetXml {
        merges: false,
        formulas: false,
    };
    let overlap = merge.needle().len() - 1;
    let mut buf = vec![0u8; 1 << 16];
    for i in 0..zip.len() {
        let Ok(mut f) = zip.by_index(i) else {
            return SheetXml::UNKNOWN;
        };
        let is_sheet = f
            .name()
            .is_ok_and(|n| n.starts_with("xl/worksheets/") && n.ends_with(".xml"));
        if !is_sheet {
            continue;
        }
        // `kept` bytes at the start of `buf` are the previous read's tail,
        // so a needle split across two reads is still found.
        let mut kept = 0;
        loop {
            let n = match f.read(&mut buf[kept..]) {
                Ok(0) => break,
                Ok(n) => n,
                Err(_) => return SheetXml::UNKNOWN,
            };
            let end = kept + n;
            found.merges |= merge.find(&buf[..end]).is_some();
            found.formulas |= formula.find(&buf[..end]).is_some();
            if found.merges && found.formulas {
                return found;
            }
            kept = overlap.min(end);
            buf.copy_within(end - kept..end, 0);
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::is_percent_format;

    #[test]
    fn percent_formats_are_told_from_text_and_escapes() {
        for code in ["0%", "0.00%", "0.0%;[Red]-0.0%", "#,##0.0 %"] {
            assert!(is_percent_format(code), "{code}");
        }
        for code in ["General", "0.00", "0.0\"%\"", "0\\%", "yyyy-mm-dd"] {
            assert!(!is_percent_format(code), "{code}");
        }
    }
}
