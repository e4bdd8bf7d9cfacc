//! .xls workbooks (Excel 97–2003, BIFF8), read by their own record reader:
//! [`biff`] reads the workbook globals (sheets, formats, shared strings),
//! [`cells`] each worksheet's cells, which go to the sheet reader every
//! format shares.
//!
//! calamine reads every sheet of an .xls file when it opens it, into a grid
//! from the first used cell to the last: one NUMBER record at row 65,535,
//! column 255 costs 16.7 million cells. Read here, a sheet costs the cells
//! it holds. A workbook this reader does not read (BIFF5 and older, an
//! encrypted one, a file that is no compound file) goes to calamine,
//! within the bounds [`bounds`] checks first.

use super::xlsx::Fast;
use super::{
    Grouped, SheetCell, SheetCells, SheetEntry, SheetInput, Stop, assemble, formula_without_value,
    merged_cells, read_sheet, refusal, without_percent_cells,
};
use crate::matrix::error::FileError;
use crate::matrix::{Limits, Matrix};
use std::io::{Cursor, Read};
use std::path::Path;

mod biff;
pub mod bounds;
mod cells;

pub use bounds::{Scan, scan};
use cells::{Problem, Sheet};

/// The `Workbook` stream of a compound file (`Book` in BIFF5), read within
/// the file's size; `None` when there is none.
pub fn workbook_stream(bytes: &[u8]) -> Option<Vec<u8>> {
    let mut cfb = cfb::CompoundFile::open(Cursor::new(bytes)).ok()?;
    let s = cfb
        .open_stream("/Workbook")
        .or_else(|_| cfb.open_stream("/Book"))
        .ok()?;
    let mut stream = Vec::new();
    s.take(bytes.len() as u64 + 1)
        .read_to_end(&mut stream)
        .ok()?;
    Some(stream)
}

/// Read every matrix sheet of a BIFF8 workbook, or decline it.
pub(super) fn parse(
    path: &Path,
    bytes: &[u8],
    sha256: &str,
    limits: &Limits,
    solvers: &crate::solvers::Catalogue,
) -> Result<Vec<Matrix>, Fast> {
    let stream = workbook_stream(bytes).ok_or(Fast::Decline)?;
    let globals = biff::globals(&stream).map_err(|e| match e {
        biff::NotRead::NotBiff8 => Fast::Decline,
        biff::NotRead::Encrypted => Fast::File(encrypted(path)),
    })?;
    // A sheet is found by its name: two of one name would read one twice.
    for (i, s) in globals.sheets.iter().enumerate() {
        if globals.sheets[..i].iter().any(|t| t.name == s.name) {
            return Err(Fast::File(
                FileError::new(path, "two sheets have this name")
                    .in_sheet(&s.name)
                    .help("rename one of them and save the workbook again"),
            ));
        }
    }
    let entries = globals
        .sheets
        .iter()
        .map(|s| SheetEntry {
            name: s.name.clone(),
            worksheet: s.worksheet,
            hidden: s.hidden,
        })
        .collect();
    let read = assemble(
        path,
        entries,
        sha256,
        limits,
        solvers,
        |input: &SheetInput| {
            let name = input.sheet;
            let entry = globals
                .sheets
                .iter()
                .find(|s| s.name == name)
                .expect("assemble reads the listed sheets");
            let mut sheet = Sheet::read(&stream, entry.offset, &globals, limits.max_sheet_cells)
                .map_err(|p| problem(path, name, p, &globals, limits))?;
            let read = read_sheet(&mut Grouped::new(Stream(&mut sheet)), input);
            if matches!(read, Ok(None)) {
                return Ok(None);
            }
            // Merged cells explain a sheet's other problems (blank cells).
            if let Some(((r0, r1), (c0, c1))) = sheet.merged {
                let content = sheet.shown_at((r0, c0));
                return Err(merged_cells(path, name, ((r0, c0), (r1, c1)), content));
            }
            match read {
                Ok(Some(m)) => without_percent_cells(path, name, m, &sheet.percent).map(Some),
                Ok(None) => unreachable!("returned above"),
                Err(Stop::NoValue { row, column }) => {
                    let f = formula_text(path, bytes, name, (row, column), limits);
                    Err(formula_without_value(path, name, row, column, &f))
                }
                Err(Stop::File(mut e)) => {
                    e.sheet.get_or_insert_with(|| Box::new(name.to_string()));
                    Err(e)
                }
            }
        },
    );
    read.map_err(Fast::File)
}

/// The error for an encrypted (or obfuscated) workbook.
pub(super) fn encrypted(path: &Path) -> FileError {
    FileError::new(path, "the workbook is password protected (its records are encrypted)")
        .help("save it without a password (Excel: File › Info › Protect Workbook › Encrypt with Password, clear it), or export each sheet as CSV UTF-8")
}

/// A sheet's cells as the sheet reader takes them.
struct Stream<'s, 'g>(&'s mut Sheet<'g>);

impl SheetCells<'static> for Stream<'_, '_> {
    fn next_cell(&mut self) -> Result<Option<(u32, SheetCell<'static>)>, String> {
        Ok(self.0.next_cell())
    }
}

/// A formula's text, for the error about its missing value: calamine
/// decodes formula tokens, so it reads the workbook, if its grids are
/// within the limits (else the error shows no formula).
fn formula_text(path: &Path, bytes: &[u8], sheet: &str, at: (u32, u32), limits: &Limits) -> String {
    use calamine::Reader;
    if bounds::scan(path, bytes, limits).is_err() {
        return String::new();
    }
    let Ok(mut book) = calamine::Xls::new(Cursor::new(bytes.to_vec())) else {
        return String::new();
    };
    book.worksheet_formula(sheet)
        .ok()
        .and_then(|f| f.get_value(at).cloned())
        .unwrap_or_default()
}

/// The error for a problem of the cell reader.
fn problem(
    path: &Path,
    sheet: &str,
    p: Problem,
    globals: &biff::Globals,
    limits: &Limits,
) -> FileError {
    match p {
        Problem::Twice(at) => bounds::at_cell(
            path,
            sheet,
            at,
            "two cell records are at this cell (the file is malformed)".into(),
        ),
        Problem::NoString(at, isst) => {
            let held = globals.strings.len();
            let claimed = if globals.claimed as usize != held {
                format!(", of the {} it claims", globals.claimed)
            } else {
                String::new()
            };
            bounds::at_cell(
                path,
                sheet,
                at,
                format!(
                    "the cell refers to shared string {isst}, which the workbook does not have (its table holds {held} strings{claimed})"
                ),
            )
        }
        Problem::NoFormat(at, ixfe) => {
            bounds::no_format(path, sheet, at, ixfe, globals.formats.len() as u64)
        }
        Problem::BadError(at, code) => bounds::at_cell(
            path,
            sheet,
            at,
            format!("the cell's error code {code:#04x} is none of Excel's ([MS-XLS] §2.5.97)"),
        ),
        Problem::TooMany(at) => {
            refusal::too_many_cells(path, sheet, (u64::from(at.0), u64::from(at.1)), limits)
        }
        Problem::Short(record) => {
            FileError::new(path, format!("a {record} of the sheet is cut short"))
                .in_sheet(sheet)
                .help(refusal::RESAVE)
        }
    }
}

/// Every worksheet's used cells as this reader gives them (sheet name,
/// then each cell's 0-based position, value and whether it has a formula,
/// in row and column order), for the differential tests against calamine;
/// `Err` when the reader declines the workbook or a sheet has a problem.
pub fn cells(bytes: &[u8]) -> Result<Vec<super::xlsx::SheetCells>, String> {
    let stream = workbook_stream(bytes).ok_or("no workbook stream")?;
    let globals = biff::globals(&stream).map_err(|_| "not BIFF8, or encrypted")?;
    let mut out = Vec::new();
    for s in globals.sheets.iter().filter(|s| s.worksheet) {
        let mut sheet = Sheet::read(&stream, s.offset, &globals, u64::MAX)
            .map_err(|p| format!("sheet {:?}: {p:?}", s.name))?;
        let mut all = Vec::new();
        while let Some((r, c)) = sheet.next_cell() {
            all.push(((r, c.column), calamine::Data::from(c.value), c.formula));
        }
        out.push((s.name.clone(), all));
    }
    Ok(out)
}
