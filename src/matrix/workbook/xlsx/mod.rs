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

pub(super) mod chunks;
mod package;
mod sheet;
mod strings;
pub(super) mod styles;
pub(super) mod xml;

use super::archive::{Budget, Exceeded};
use super::{SheetEntry, SheetInput, read_sheet, region_limit};
use crate::matrix::error::{FileError, Location, quote};
use crate::matrix::{Limits, Matrix};
use std::io::{Cursor, Read};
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
    /// Open the package; every part is read through `budget` (a part over
    /// a limit declines: the calamine path then names the limit).
    fn open(bytes: &'b [u8], limits: &Limits, budget: &Budget) -> Result<Self, Decline> {
        let mut zip = zip::ZipArchive::new(Cursor::new(bytes)).map_err(|_| Decline)?;
        let workbook = package::workbook(&mut zip)?;
        let folder = &workbook.folder;
        let name = format!("{folder}sharedStrings.xml");
        let strings = match package::index_of(&zip, &name) {
            None => strings::SharedStrings::default(),
            Some(i) => strings::SharedStrings::read(
                budget.reader(zip.by_index(i).map_err(|_| Decline)?, &name),
                limits.max_cell_bytes,
                region_limit(limits),
            )?,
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

/// How many times a start tag `<name` (followed by `>`, ` ` or `/`) occurs
/// in a part, streamed: the table sizes of a part this reader cannot read
/// (CDATA in a shared string), for [`audit`].
fn count_start_tags(mut part: impl Read, name: &[u8]) -> Option<usize> {
    let mut needle = b"<".to_vec();
    needle.extend_from_slice(name);
    let finder = memchr::memmem::Finder::new(&needle);
    let mut buf = vec![0u8; 1 << 16];
    let (mut kept, mut count) = (0usize, 0usize);
    loop {
        let n = part.read(&mut buf[kept..]).ok()?;
        let end = kept + n;
        let mut decided = 0;
        for i in finder.find_iter(&buf[..end]) {
            match buf.get(i + needle.len()).filter(|_| i + needle.len() < end) {
                Some(b'>' | b' ' | b'/' | b'\t' | b'\n' | b'\r') => count += 1,
                Some(_) => {}
                None if n == 0 => {}
                None => break, // decided with the next read
            }
            decided = i + 1;
        }
        if n == 0 {
            return Some(count);
        }
        // Keep what may hold a needle not yet decided.
        let from = decided.max(end.saturating_sub(needle.len()));
        buf.copy_within(from..end, 0);
        kept = end - from;
    }
}

/// Read every matrix sheet of an .xlsx/.xlsm file, or decline.
pub(super) fn parse(
    path: &Path,
    bytes: &[u8],
    sha256: &str,
    limits: &Limits,
    solvers: &crate::solvers::Catalogue,
) -> Result<Vec<Matrix>, Fast> {
    let budget = Budget::new(limits);
    let Book {
        mut zip,
        workbook,
        strings,
        kinds,
    } = Book::open(bytes, limits, &budget)?;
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
        region_limit: region_limit(limits),
        max_cells: limits.max_sheet_cells,
    };
    super::assemble(
        path,
        entries,
        sha256,
        limits,
        solvers,
        |input: &SheetInput| {
            // The first sheet of the name, as calamine finds it.
            let part = workbook
                .sheets
                .iter()
                .find(|s| s.name == input.sheet)
                .ok_or(Decline)?;
            let i = package::index_of(&zip, &part.path).ok_or(Decline)?;
            let name = part.path.clone();
            let part = budget.reader(zip.by_index(i).map_err(|_| Decline)?, &name);
            let mut rows = super::Grouped::new(sheet::Cells::new(part, &ctx));
            match read_sheet(&mut rows, input) {
                Ok(None) => Ok(None),
                Ok(Some(m)) if m.percent_columns.is_empty() => match rows.cells.merged() {
                    Ok(false) => Ok(Some(m.matrix)),
                    Ok(true) => Err(Fast::Decline),
                    Err(Decline) => Err(failure(&mut rows.cells, path, input.sheet, limits)),
                },
                Ok(Some(_)) => Err(Fast::Decline),
                Err(_) => Err(failure(&mut rows.cells, path, input.sheet, limits)),
            }
        },
    )
}

/// Why a sheet's reading stopped: a cell that cannot be read as it stands
/// ([`sheet::Problem`]), an inflate limit, or a part that cannot be read to
/// its end (calamine may stop reading before the end, where the zip's
/// checksum is checked) are errors; anything else declines.
fn failure<R>(cells: &mut sheet::Cells<R>, path: &Path, sheet: &str, limits: &Limits) -> Fast {
    if let Some(p) = cells.problem.take() {
        return Fast::File(problem(path, sheet, p, limits));
    }
    match cells.chunks.error.take() {
        Some(e) => match Exceeded::of(&e) {
            Some(x) => Fast::File(x.clone().file_error(path).in_sheet(sheet)),
            None => Fast::File(super::unreadable(path, e.to_string()).in_sheet(sheet)),
        },
        None => Fast::Decline,
    }
}

/// The error at a cell (0-based `at`) with the content shown.
fn at_cell(path: &Path, sheet: &str, at: (u32, u32), message: String, shown: &str) -> FileError {
    FileError::new(path, message).in_sheet(sheet).at(Location {
        line: u64::from(at.0) + 1,
        column: at.1 as usize + 1,
        width: shown.chars().count().max(1),
        source_line: shown.to_string(),
    })
}

use super::refusal::{self, RESAVE};

/// The file error for a cell the scanner could not read as it stands.
fn problem(path: &Path, sheet: &str, p: sheet::Problem, limits: &Limits) -> FileError {
    use sheet::Problem as P;
    match p {
        P::UnknownType(u) => unknown_type(path, sheet, &u),
        P::NoSharedString { at, raw, count } => at_cell(
            path,
            sheet,
            at,
            format!(
                "the cell refers to shared string {}, which the workbook does not have (its table has {count} strings, indices 0 to {})",
                quote(&raw),
                count as i64 - 1
            ),
            &format!("<v>{raw}</v>"),
        )
        .help(RESAVE),
        P::LongSharedString { at, index, len } => at_cell(
            path,
            sheet,
            at,
            format!(
                "cell text longer than {} bytes (shared string {index} is {len} bytes or more)",
                limits.max_cell_bytes
            ),
            &format!("<v>{index}</v>"),
        )
        .help("shorten the cell, or raise --max-cell-bytes if the text is genuine"),
        P::NoStyle { at, raw, count } => at_cell(
            path,
            sheet,
            at,
            format!(
                "the cell's format {} is not one of the workbook's {count} cell formats",
                quote(&format!("s=\"{raw}\""))
            ),
            &format!("s=\"{raw}\""),
        )
        .help(RESAVE),
        P::OffGrid { raw } => FileError::new(
            path,
            format!(
                "the cell reference {} is past the sheet grid (1,048,576 rows, 16,384 columns: A1 to XFD1048576)",
                quote(&raw)
            ),
        )
        .in_sheet(sheet)
        .help(RESAVE),
        P::Overlong { at: Some(at), .. } => FileError::new(
            path,
            format!(
                "cell text longer than {} bytes (its XML fills the {}-byte read buffer)",
                limits.max_cell_bytes,
                region_limit(limits)
            ),
        )
        .in_sheet(sheet)
        .at(Location {
            line: u64::from(at.0) + 1,
            column: at.1 as usize + 1,
            width: 0,
            source_line: String::new(),
        })
        .help("shorten the cell (a decompression bomb is refused here), or raise --max-cell-bytes if the text is genuine"),
        P::Overlong { at: None, row } => FileError::new(
            path,
            format!(
                "row {} of the sheet is longer than {} bytes of XML",
                row + 1,
                region_limit(limits)
            ),
        )
        .in_sheet(sheet)
        .help("split the row's cells, or raise --max-cell-bytes (the read buffer is four times it, at least 64 MiB)"),
        P::TooManyCells { at } => {
            refusal::too_many_cells(path, sheet, (u64::from(at.0), u64::from(at.1)), limits)
        }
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

/// Before calamine reads an .xlsx/.xlsm file this reader declined: every
/// worksheet's shared-string and style references must resolve
/// ([`sheet::audit`]), since calamine would read an unparsable index as
/// shared string 0. A package this reader cannot open is left to calamine
/// (which refuses an index past its table, without naming the cell).
pub(super) fn audit(path: &Path, bytes: &[u8], limits: &Limits) -> Result<(), FileError> {
    let budget = Budget::new(limits);
    let mut book = match Book::open(bytes, limits, &budget) {
        Ok(book) => book,
        Err(Decline) => {
            // A table this reader cannot read (CDATA in a shared string):
            // its size is still the count of its items.
            let Ok(mut zip) = zip::ZipArchive::new(Cursor::new(bytes)) else {
                return Ok(());
            };
            let Ok(workbook) = package::workbook(&mut zip) else {
                return Ok(());
            };
            let folder = workbook.folder.clone();
            let mut count = |name: &str, tag: &[u8]| {
                let i = package::index_of(&zip, &format!("{folder}{name}"))?;
                count_start_tags(budget.reader(zip.by_index(i).ok()?, name), tag)
            };
            let strings = count("sharedStrings.xml", b"si").unwrap_or(0);
            // Every `xf` (cell and style formats alike): a generous count.
            let formats = count("styles.xml", b"xf").unwrap_or(1 << 20);
            Book {
                zip,
                workbook,
                strings: strings::SharedStrings::blank(strings),
                kinds: vec![styles::Kind::Number; formats.min(1 << 20)],
            }
        }
    };
    let ctx = sheet::Context {
        strings: &book.strings,
        kinds: &book.kinds,
        is_1904: book.workbook.is_1904,
        region_limit: region_limit(limits),
        max_cells: limits.max_sheet_cells,
    };
    for s in book.workbook.sheets.iter().filter(|s| s.worksheet) {
        let Some(i) = package::index_of(&book.zip, &s.path) else {
            continue;
        };
        let Ok(part) = book.zip.by_index(i) else {
            continue;
        };
        match sheet::audit(budget.reader(part, &s.path), &ctx) {
            Ok(None) => {}
            Ok(Some(p)) => {
                let mut e = problem(path, &s.name, p, limits);
                // A cell without `r` has no position the audit can give.
                if e.location
                    .as_ref()
                    .is_some_and(|l| l.line > u64::from(u32::MAX))
                {
                    e.location = None;
                }
                return Err(e);
            }
            // calamine would read what could not be checked: refuse it.
            Err(Decline) => {
                return Err(FileError::new(
                    path,
                    format!(
                        "the sheet part {} holds XML that casebook does not check (a DOCTYPE, an entity declaration, CDATA or a malformed tag)",
                        quote(&s.path)
                    ),
                )
                .in_sheet(&s.name)
                .help(RESAVE));
            }
        }
    }
    Ok(())
}

/// A worksheet's name and cells: 0-based position, value, has a formula.
pub type SheetCells = (String, Vec<((u32, u32), calamine::Data, bool)>);

/// Every worksheet's cells as this reader gives them: sheet name, then each
/// cell's 0-based position, value and whether it has a formula, in document
/// order (empty cells included). For the differential tests against
/// calamine; `Err` when the reader declines the workbook.
pub fn cells(bytes: &[u8]) -> Result<Vec<SheetCells>, String> {
    let limits = Limits::default();
    let budget = Budget::new(&limits);
    let mut book =
        Book::open(bytes, &limits, &budget).map_err(|_| "declined the package".to_string())?;
    let ctx = sheet::Context {
        strings: &book.strings,
        kinds: &book.kinds,
        is_1904: book.workbook.is_1904,
        region_limit: region_limit(&limits),
        max_cells: limits.max_sheet_cells,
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
                Err(_) => return Err(format!("declined sheet {:?}: {:?}", s.name, cells.problem)),
            }
        }
        out.push((s.name.clone(), all));
    }
    Ok(out)
}
