//! .xlsx/.xlsm sheets read without calamine, for speed: calamine's general
//! XML parser took three times as long as the CSV of the same matrix (a
//! 100,000-row sheet, `benches/workbook.sh`), this byte scanner reads only
//! what a matrix needs: the package's sheet list ([`package`]), the shared
//! strings into one arena ([`strings`]), which cell formats are dates
//! ([`styles`]) and each sheet's cells, streamed ([`sheet`]).
//!
//! It reads a workbook exactly as calamine does or not at all: any construct
//! it does not handle, any error (a parser error in a cell, merged cells, a
//! formula without a value, a `[%]` column, a corrupt part) is a [`Decline`],
//! and the workbook is then read again by calamine, whose reading (and
//! error messages, positions and precedence) stays the reference. So an
//! error costs a second reading; a good workbook is read once. Two errors
//! are reported here: a cell of unknown type, which calamine rejects without
//! naming the cell, and a sheet part that cannot be read to its end (its
//! deflate stream or checksum is corrupt), which calamine may not notice
//! when the cells end before the part does.

mod chunks;
mod package;
mod sheet;
mod strings;
mod styles;
mod xml;

use super::{SheetEntry, SheetInput, read_sheet};
use crate::matrix::error::{FileError, Location, quote};
use crate::matrix::{Limits, Matrix};
use std::io::Cursor;
use std::path::Path;

/// The workbook holds something this reader leaves to calamine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Decline;

/// Why the fast reading stopped.
#[derive(Debug)]
pub enum Fast {
    Decline,
    File(FileError),
}

impl From<Decline> for Fast {
    fn from(_: Decline) -> Self {
        Fast::Decline
    }
}

impl From<FileError> for Fast {
    fn from(e: FileError) -> Self {
        Fast::File(e)
    }
}

/// An opened package, with what every sheet is read with.
struct Book<'b> {
    zip: package::Zip<'b>,
    workbook: package::Workbook,
    strings: strings::SharedStrings,
    kinds: Vec<styles::Kind>,
}

impl<'b> Book<'b> {
    fn open(bytes: &'b [u8]) -> Result<Self, Decline> {
        let mut zip = zip::ZipArchive::new(Cursor::new(bytes)).map_err(|_| Decline)?;
        let workbook = package::workbook(&mut zip)?;
        let folder = &workbook.folder;
        let strings = match package::index_of(&zip, &format!("{folder}sharedStrings.xml")) {
            None => strings::SharedStrings::default(),
            Some(i) => strings::SharedStrings::read(zip.by_index(i).map_err(|_| Decline)?)?,
        };
        let kinds = match package::read_part(&mut zip, &format!("{folder}styles.xml"))? {
            None => Vec::new(),
            Some(xml) => styles::read(&xml)?,
        };
        Ok(Book {
            zip,
            workbook,
            strings,
            kinds,
        })
    }
}

/// Read every matrix sheet of an .xlsx/.xlsm file, or decline.
pub(super) fn parse(
    path: &Path,
    bytes: &[u8],
    sha256: &str,
    limits: &Limits,
) -> Result<Vec<Matrix>, Fast> {
    let Book {
        mut zip,
        workbook,
        strings,
        kinds,
    } = Book::open(bytes)?;
    let entries = workbook
        .sheets
        .iter()
        .map(|s| SheetEntry {
            name: s.name.clone(),
            worksheet: s.worksheet,
            hidden: s.hidden,
        })
        .collect();
    let ctx = sheet::Context {
        strings: &strings,
        kinds: &kinds,
        is_1904: workbook.is_1904,
    };
    super::assemble(path, entries, sha256, limits, |input: &SheetInput| {
        // The first sheet of the name, as calamine finds it.
        let part = workbook
            .sheets
            .iter()
            .find(|s| s.name == input.sheet)
            .ok_or(Decline)?;
        let i = package::index_of(&zip, &part.path).ok_or(Decline)?;
        let part = zip.by_index(i).map_err(|_| Decline)?;
        let mut rows = super::Grouped::new(sheet::Cells::new(part, &ctx));
        match read_sheet(&mut rows, input) {
            Ok(None) => Ok(None),
            Ok(Some(m)) if m.percent_columns.is_empty() => match rows.cells.merged() {
                Ok(false) => Ok(Some(m.matrix)),
                Ok(true) => Err(Fast::Decline),
                Err(Decline) => Err(failure(&mut rows.cells, path, input.sheet)),
            },
            Ok(Some(_)) => Err(Fast::Decline),
            Err(_) => Err(failure(&mut rows.cells, path, input.sheet)),
        }
    })
}

/// Why a sheet's reading stopped: an unknown cell type or a part that
/// cannot be read to its end (calamine may stop reading before the end,
/// where the zip's checksum is checked) are errors; anything else declines.
fn failure<R>(cells: &mut sheet::Cells<R>, path: &Path, sheet: &str) -> Fast {
    if let Some(u) = cells.unknown.take() {
        return Fast::File(unknown_type(path, sheet, &u));
    }
    match cells.chunks.error.take() {
        Some(e) => Fast::File(super::unreadable(path, e.to_string()).in_sheet(sheet)),
        None => Fast::Decline,
    }
}

/// A cell whose `t` attribute is none of ECMA-376's cell types.
fn unknown_type(path: &Path, sheet: &str, u: &sheet::UnknownType) -> FileError {
    FileError::new(
        path,
        format!("the cell has the unknown type {}", quote(&format!("t=\"{}\"", u.typ))),
    )
    .in_sheet(sheet)
    .at(Location {
        line: u64::from(u.row) + 1,
        column: u.column as usize + 1,
        width: u.value.chars().count(),
        source_line: u.value.clone(),
    })
    .help("a cell's type is n, s, str, inlineStr, b, e or d (ECMA-376 Part 1 §18.18.11): open the workbook in Excel or LibreOffice and save it again")
}

/// A worksheet's name and cells: 0-based position, value, has a formula.
pub type SheetCells = (String, Vec<((u32, u32), calamine::Data, bool)>);

/// Every worksheet's cells as this reader gives them: sheet name, then each
/// cell's 0-based position, value and whether it has a formula, in document
/// order (empty cells included). For the differential tests against
/// calamine; `Err` when the reader declines the workbook.
pub fn cells(bytes: &[u8]) -> Result<Vec<SheetCells>, String> {
    let mut book = Book::open(bytes).map_err(|_| "declined the package".to_string())?;
    let ctx = sheet::Context {
        strings: &book.strings,
        kinds: &book.kinds,
        is_1904: book.workbook.is_1904,
    };
    let mut out = Vec::new();
    for s in book.workbook.sheets.iter().filter(|s| s.worksheet) {
        let i = package::index_of(&book.zip, &s.path).ok_or("no sheet part")?;
        let part = book.zip.by_index(i).map_err(|e| e.to_string())?;
        let mut cells = sheet::Cells::new(part, &ctx);
        let mut all = Vec::new();
        loop {
            match cells.next_cell() {
                Ok(Some((at, v, f))) => all.push((at, calamine::Data::from(v), f)),
                Ok(None) => break,
                Err(_) => return Err(format!("declined sheet {:?}: {:?}", s.name, cells.unknown)),
            }
        }
        out.push((s.name.clone(), all));
    }
    Ok(out)
}
