//! .ods workbooks (OpenDocument 1.3 spreadsheets), read by their own
//! streamed reader: [`bounds`] checks `content.xml` once against the
//! limits and lists the sheets, then [`cells`] gives each sheet's used
//! cells in sheet order to the sheet reader every format shares.
//!
//! calamine's .ods reader builds every sheet's grid, from its first used
//! row to its last, when the file is opened: one cell at row 1,000,000
//! (a few bytes of XML) then costs a million rows. Read here, a sheet
//! costs the cells it uses.

use super::archive::Budget;
use super::xlsx::chunks::Chunks;
use super::{
    Grouped, SheetCell, SheetCells, SheetEntry, SheetInput, Stop, assemble, formula_without_value,
    read_sheet, refusal, region_limit, unreadable, without_percent_cells,
};
use crate::matrix::error::FileError;
use crate::matrix::{Limits, Matrix};
use std::io::{Cursor, Read};
use std::path::Path;

mod bounds;
mod cells;

use cells::{Content, Problem};

/// What `mimetype` holds in an OpenDocument spreadsheet (OpenDocument 1.3
/// Part 2 §3.3).
const MIMETYPE: &[u8] = b"application/vnd.oasis.opendocument.spreadsheet";

/// The part the sheets are in, and the end tag its regions end after.
const CONTENT: &str = "content.xml";
const ROW_END: &[u8] = b"</table:table-row>";

type Zip<'b> = zip::ZipArchive<Cursor<&'b [u8]>>;

/// Read every matrix sheet of an .ods file (its zip structure and inflated
/// sizes already checked by [`super::archive`]).
pub(super) fn parse(
    path: &Path,
    bytes: &[u8],
    sha256: &str,
    limits: &Limits,
    solvers: &crate::solvers::Catalogue,
) -> Result<Vec<Matrix>, FileError> {
    let mut zip = open(path, bytes)?;
    check_package(path, &mut zip, limits)?;
    let scan = bounds::scan(path, bytes, limits)?;
    let entries = scan
        .sheets
        .iter()
        .map(|s| SheetEntry {
            name: s.name.clone(),
            worksheet: true,
            hidden: s.hidden,
        })
        .collect();
    let budget = Budget::new(limits);
    let mut content = content(path, &mut zip, &budget, limits)?;
    assemble(
        path,
        entries,
        sha256,
        limits,
        solvers,
        |input: &SheetInput| {
            let sheet = input.sheet;
            let failed = |c: &mut Content<_>, e: FileError| match c.problem.take() {
                Some(p) => problem(path, sheet, p, c, limits),
                None => e,
            };
            match content.seek_table(sheet) {
                Ok(true) => {}
                Ok(false) => return Err(unreadable(path, format!("sheet {sheet} is not found"))),
                Err(p) => return Err(problem(path, sheet, p, &mut content, limits)),
            }
            let read = read_sheet(&mut Grouped::new(Stream(&mut content)), input);
            if matches!(read, Ok(None)) {
                return Ok(None);
            }
            if scan.merged.iter().any(|s| s == sheet) {
                return Err(FileError::new(path, "the sheet has merged cells")
                .in_sheet(sheet)
                .help("unmerge them (Format › Merge and Unmerge Cells › Unmerge) and fill each cell: a merged cell's value belongs to its first cell only"));
            }
            match read {
                Ok(Some(m)) => without_percent_cells(path, sheet, m, &content.percent).map(Some),
                Ok(None) => unreachable!("returned above"),
                Err(Stop::NoValue { row, column }) => {
                    let f = formula_of(path, bytes, sheet, (row, column), limits)?;
                    Err(formula_without_value(path, sheet, row, column, &f))
                }
                Err(Stop::File(mut e)) => {
                    e = failed(&mut content, e);
                    e.sheet.get_or_insert_with(|| Box::new(sheet.to_string()));
                    Err(e)
                }
            }
        },
    )
}

/// A sheet's cells as the sheet reader takes them; a problem is kept in
/// the content for the error.
struct Stream<'c, R>(&'c mut Content<R>);

impl<R: Read> SheetCells<'static> for Stream<'_, R> {
    fn next_cell(&mut self) -> Result<Option<(u32, SheetCell<'static>)>, String> {
        self.0.next_cell().map_err(|p| {
            self.0.problem = Some(p);
            String::new()
        })
    }
}

fn open<'b>(path: &Path, bytes: &'b [u8]) -> Result<Zip<'b>, FileError> {
    zip::ZipArchive::new(Cursor::new(bytes)).map_err(|e| unreadable(path, e.to_string()))
}

/// `content.xml`, streamed within the workbook's inflate budget.
fn content<'z, 'b, 'd>(
    path: &Path,
    zip: &'z mut Zip<'d>,
    budget: &'b Budget,
    limits: &Limits,
) -> Result<Content<impl Read + use<'z, 'b, 'd>>, FileError> {
    let part = zip
        .by_name(CONTENT)
        .map_err(|e| unreadable(path, format!("{CONTENT}: {e}")))?;
    let chunks =
        Chunks::new(budget.reader(part, CONTENT), ROW_END).with_limit(region_limit(limits));
    Ok(Content::new(chunks, limits.max_cell_bytes))
}

/// The package is an OpenDocument spreadsheet, and not encrypted
/// (OpenDocument 1.3 Part 2 §3.3 `mimetype`, §4.8 `manifest:encryption-data`).
fn check_package(path: &Path, zip: &mut Zip<'_>, limits: &Limits) -> Result<(), FileError> {
    let budget = Budget::new(limits);
    let mut read = |name: &str| -> Result<Vec<u8>, FileError> {
        let part = zip
            .by_name(name)
            .map_err(|e| unreadable(path, format!("{name}: {e}")))?;
        let mut out = Vec::new();
        budget
            .reader(part, name)
            .read_to_end(&mut out)
            .map_err(|e| match super::archive::Exceeded::of(&e) {
                Some(x) => x.clone().file_error(path),
                None => unreadable(path, format!("{name}: {e}")),
            })?;
        Ok(out)
    };
    let mime = read("mimetype")?;
    if mime.trim_ascii() != MIMETYPE {
        return Err(unreadable(
            path,
            format!(
                "it is not an OpenDocument spreadsheet (its mimetype is `{}`)",
                String::from_utf8_lossy(&mime[..mime.len().min(80)])
            ),
        ));
    }
    let manifest = read("META-INF/manifest.xml")?;
    if memchr::memmem::find(&manifest, b"encryption-data").is_some() {
        return Err(FileError::new(path, "the workbook is password protected")
            .help("save it without a password (File › Save As, untick \"Save with password\"), or export each sheet as CSV UTF-8"));
    }
    Ok(())
}

/// The formula of one cell (0-based), for the error about its missing
/// value: the sheet is streamed again to the cell.
fn formula_of(
    path: &Path,
    bytes: &[u8],
    sheet: &str,
    at: (u32, u32),
    limits: &Limits,
) -> Result<String, FileError> {
    let mut zip = open(path, bytes)?;
    let budget = Budget::new(limits);
    let mut content = content(path, &mut zip, &budget, limits)?;
    content.formula_at = Some((at, None));
    let failed = |p, c: &mut Content<_>| problem(path, sheet, p, c, limits);
    if content
        .seek_table(sheet)
        .map_err(|p| failed(p, &mut content))?
    {
        loop {
            match content.next_cell() {
                Ok(Some((r, _))) if r <= at.0 => {}
                Ok(_) => break,
                Err(p) => return Err(failed(p, &mut content)),
            }
        }
    }
    Ok(content.formula_at.and_then(|(_, f)| f).unwrap_or_default())
}

/// The error for a problem of the cell reader.
fn problem<R: Read>(
    path: &Path,
    sheet: &str,
    p: Problem,
    content: &mut Content<R>,
    limits: &Limits,
) -> FileError {
    match p {
        Problem::Cell(at, message) => refusal::at_cell(path, sheet, at, message).help("open the workbook in LibreOffice and save it again (this cell's value cannot be read as it stands)"),
        Problem::Long(at) => bounds::long_cell(
            path,
            sheet,
            (u64::from(at.0), u64::from(at.1)),
            limits,
        ),
        Problem::Declined => bounds::declined(path).in_sheet(sheet),
        Problem::Read => match content.read_error() {
            Some(e) => match super::archive::Exceeded::of(&e) {
                Some(x) => x.clone().file_error(path),
                None => unreadable(path, format!("{CONTENT}: {e}")),
            },
            None => FileError::new(
                path,
                format!(
                    "a row of the sheet is longer than {} bytes of XML",
                    region_limit(limits)
                ),
            )
            .in_sheet(sheet)
            .help("split the row's cells over several rows, or raise --max-cell-bytes"),
        },
    }
}

/// Every sheet's used cells as this reader gives them (as
/// [`super::xls::cells`]), for the differential tests against calamine.
pub fn cells(bytes: &[u8]) -> Result<Vec<super::xlsx::SheetCells>, String> {
    let limits = Limits::default();
    let path = Path::new("differential.ods");
    let scan = bounds::scan(path, bytes, &limits).map_err(|e| e.to_string())?;
    let mut zip = open(path, bytes).map_err(|e| e.to_string())?;
    let budget = Budget::new(&limits);
    let mut content = content(path, &mut zip, &budget, &limits).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for s in &scan.sheets {
        if !content.seek_table(&s.name).map_err(|_| "seek")? {
            return Err(format!("sheet {} not found", s.name));
        }
        let mut all = Vec::new();
        while let Some((r, c)) = content.next_cell().map_err(|_| "cell problem")? {
            all.push(((r, c.column), calamine::Data::from(c.value), c.formula));
        }
        out.push((s.name.clone(), all));
    }
    Ok(out)
}
