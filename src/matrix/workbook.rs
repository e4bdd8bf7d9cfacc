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
//! Reading uses calamine: pure Rust (no LibreOffice or Python at run time),
//! reads the cached values of formulas, covers xlsx/xlsm/ods with one API, and
//! is actively maintained.

use super::error::{FileError, Location, cell_name, quote};
use super::record::{Field, Record};
use super::{Limits, Matrix, Origin, Parser, Source, file_stem, hex};
use calamine::{Data, Ods, Range, Reader, Xlsx};
use sha2::{Digest, Sha256};
use std::io::Cursor;
use std::path::Path;

/// File extensions read as workbooks (case-insensitive).
pub const EXTENSIONS: &[&str] = &["xlsx", "xlsm", "ods"];

/// True when `path` names a workbook by its extension.
pub fn is_workbook(path: &Path) -> bool {
    path.extension()
        .and_then(|x| x.to_str())
        .is_some_and(|x| EXTENSIONS.iter().any(|e| x.eq_ignore_ascii_case(e)))
}

/// One worksheet's used cells, with the sheet columns the matrix reads.
pub struct Grid {
    sheet: String,
    range: Range<Data>,
    /// Absolute 0-based sheet column of each field (wholly blank columns left out).
    columns: Vec<u32>,
}

impl Grid {
    /// 0-based sheet row and column of the range's first cell.
    fn origin(&self) -> (u32, u32) {
        self.range.start().unwrap_or((0, 0))
    }

    fn cell(&self, row: u64, column: u32) -> Option<&Data> {
        let row = u32::try_from(row.checked_sub(1)?).ok()?;
        self.range.get_value((row, column))
    }

    /// The sheet column (0-based) of field `field`.
    fn column(&self, field: usize) -> u32 {
        self.columns
            .get(field)
            .copied()
            .unwrap_or(self.origin().1 + field as u32)
    }

    /// The A1 name of field `field` of 1-based row `row`.
    pub(super) fn cell_name(&self, row: u64, field: usize) -> String {
        cell_name(row, self.column(field) as usize + 1)
    }

    /// An error at field `field` of 1-based row `row`, quoting the cell.
    pub(super) fn cell_error(
        &self,
        path: &Path,
        row: u64,
        field: usize,
        message: String,
    ) -> FileError {
        let column = self.column(field);
        let content = self.cell(row, column).map(shown).unwrap_or_default();
        let width = content.chars().count();
        FileError::new(path, message)
            .in_sheet(&self.sheet)
            .at(Location {
                line: row,
                column: column as usize + 1,
                source_line: content,
                width,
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
fn shown(d: &Data) -> String {
    match d {
        Data::Empty => String::new(),
        Data::String(s) => s.clone(),
        Data::Float(v) => super::fmt_num(*v),
        Data::Int(v) => v.to_string(),
        Data::Bool(b) => if *b { "TRUE" } else { "FALSE" }.into(),
        Data::DateTime(d) => format!("(date) {}", d.as_f64()),
        Data::DateTimeIso(s) | Data::DurationIso(s) => s.clone(),
        Data::Error(e) => e.to_string(),
    }
}

fn field(d: &Data) -> Field<'_> {
    match d {
        Data::Empty => Field::Text(""),
        Data::String(s) => Field::Text(s),
        Data::Float(v) => Field::Number(*v),
        Data::Int(v) => Field::Number(*v as f64),
        Data::Bool(b) => Field::Bool(*b),
        Data::DateTime(_) | Data::DateTimeIso(_) | Data::DurationIso(_) => Field::Date,
        Data::Error(e) => Field::FormulaError(e.to_string()),
    }
}

/// One worksheet row seen through the grid's column map.
struct SheetRow<'a> {
    cells: &'a [Data],
    /// Field → 0-based index into `cells`.
    columns: &'a [usize],
}

impl Record for SheetRow<'_> {
    fn len(&self) -> usize {
        self.columns.len()
    }
    fn field(&self, i: usize) -> Field<'_> {
        field(&self.cells[self.columns[i]])
    }
}

fn is_blank(d: &Data) -> bool {
    match d {
        Data::Empty => true,
        Data::String(s) => s.trim().is_empty(),
        _ => false,
    }
}

fn starts_with_hash(d: &Data) -> Option<&str> {
    match d {
        Data::String(s) => s.trim_start().strip_prefix('#'),
        _ => None,
    }
}

/// The opened workbook, by format (one per file: the size difference of
/// the readers does not matter).
#[allow(clippy::large_enum_variant)]
enum Book {
    Xlsx(Xlsx<Cursor<Vec<u8>>>),
    Ods(Ods<Cursor<Vec<u8>>>),
}

impl Book {
    fn sheet_names(&self) -> Vec<(String, bool)> {
        let meta = match self {
            Book::Xlsx(b) => b.sheets_metadata(),
            Book::Ods(b) => b.sheets_metadata(),
        };
        meta.iter()
            .map(|s| (s.name.clone(), s.typ == calamine::SheetType::WorkSheet))
            .collect()
    }

    fn range(&mut self, name: &str) -> Result<Range<Data>, String> {
        match self {
            Book::Xlsx(b) => b.worksheet_range(name).map_err(|e| e.to_string()),
            Book::Ods(b) => b.worksheet_range(name).map_err(|e| e.to_string()),
        }
    }

    fn formulas(&mut self, name: &str) -> Result<Range<String>, String> {
        match self {
            Book::Xlsx(b) => b.worksheet_formula(name).map_err(|e| e.to_string()),
            Book::Ods(b) => b.worksheet_formula(name).map_err(|e| e.to_string()),
        }
    }
}

/// Read every matrix sheet of a workbook.
pub fn load(path: &Path, limits: &Limits) -> Result<Vec<Matrix>, FileError> {
    let bytes = super::read_bounded(path, limits, "split the matrices into several workbooks")?;
    parse(path, bytes, limits)
}

/// Parse workbook bytes; `path` names the file in messages and, with each
/// sheet's name, the matrices.
pub fn parse(path: &Path, bytes: Vec<u8>, limits: &Limits) -> Result<Vec<Matrix>, FileError> {
    let sha256 = hex(&Sha256::digest(&bytes));
    let ods = path
        .extension()
        .is_some_and(|x| x.eq_ignore_ascii_case("ods"));
    let spans = if ods {
        ods_merged_sheets(&bytes)
    } else {
        Vec::new()
    };
    // calamine finds merged regions by parsing a sheet's XML once more (as
    // long as reading its cells): look for them only when some sheet has any.
    let xlsx_merges = !ods && xlsx_has_merged_cells(&bytes);
    let unreadable = |e: String| {
        FileError::new(path, format!("cannot read the workbook: {e}")).help(
            "save it from Excel or LibreOffice as .xlsx or .ods (or export each sheet as CSV UTF-8)",
        )
    };
    let mut book = if ods {
        Book::Ods(Ods::new(Cursor::new(bytes)).map_err(|e| unreadable(e.to_string()))?)
    } else {
        Book::Xlsx(Xlsx::new(Cursor::new(bytes)).map_err(|e| unreadable(e.to_string()))?)
    };
    let stem = file_stem(path);
    let mut matrices: Vec<Matrix> = Vec::new();
    let mut skipped = Vec::new();
    for (sheet, is_worksheet) in book.sheet_names() {
        if !is_worksheet {
            skipped.push(sheet);
            continue;
        }
        let range = book
            .range(&sheet)
            .map_err(|e| unreadable(e).in_sheet(&sheet))?;
        let Some(layout) = layout(&range) else {
            skipped.push(sheet);
            continue;
        };
        if spans.contains(&sheet) {
            return Err(FileError::new(path, "the sheet has merged cells")
                .in_sheet(&sheet)
                .help("unmerge them (Format › Merge and Unmerge Cells › Unmerge) and fill each cell: a merged cell's value belongs to its first cell only"));
        }
        if let Book::Xlsx(x) = &mut book
            && xlsx_merges
        {
            let merged = x
                .merge_cells_by_sheet_name(&sheet)
                .map_err(|e| unreadable(e.to_string()).in_sheet(&sheet))?;
            if let Some(m) = merged.first() {
                let first = cell_name(u64::from(m.start.0) + 1, m.start.1 as usize + 1);
                let last = cell_name(u64::from(m.end.0) + 1, m.end.1 as usize + 1);
                return Err(FileError::new(path, format!("cells {first}:{last} are merged"))
                    .in_sheet(&sheet)
                    .at(Location {
                        line: u64::from(m.start.0) + 1,
                        column: m.start.1 as usize + 1,
                        source_line: range.get_value(m.start).map(shown).unwrap_or_default(),
                        width: 1,
                    })
                    .help("unmerge them (Home › Merge & Center › Unmerge Cells) and fill each cell: a merged cell's value belongs to its first cell only, the others would read as empty"));
            }
        }
        if layout.has_empty {
            let formulas = book
                .formulas(&sheet)
                .map_err(|e| unreadable(e).in_sheet(&sheet))?;
            check_cached_values(path, &sheet, &range, &formulas)?;
        }
        let m =
            parse_sheet(path, &stem, &sheet, range, layout, &sha256, limits).map_err(|mut e| {
                e.sheet.get_or_insert_with(|| Box::new(sheet.clone()));
                e
            })?;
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
            .help("rename one of the sheets: report folder names keep letters, digits, `-`, `_` and `.`, and ignore case"));
        }
        matrices.push(m);
    }
    let Some(first) = matrices.first_mut() else {
        return Err(FileError::new(
            path,
            format!(
                "no sheet holds a matrix (sheets: {})",
                skipped.iter().map(|s| quote(s)).collect::<Vec<_>>().join(", ")
            ),
        )
        .help("a matrix sheet's first row (after `#` directive cells in column A) names a `case` and a `solver` column"));
    };
    first.origin.skipped_sheets = skipped;
    Ok(matrices)
}

/// Where a sheet's matrix is: its header row and the columns it uses.
struct Layout {
    /// 0-based index (in the range) of the header row.
    header: usize,
    /// Range-relative indices of the columns read (wholly blank ones left out).
    columns: Vec<usize>,
    /// Some cell of the header or a data row is blank (a formula saved
    /// without its value reads as blank: then formulas are checked).
    has_empty: bool,
}

/// The layout of a matrix sheet, or `None` when the sheet holds no matrix:
/// it is empty, or its first row after the directives names neither `case`
/// nor `solver`.
fn layout(range: &Range<Data>) -> Option<Layout> {
    let first_col = range.start()?.1;
    let mut header = None;
    for (i, row) in range.rows().enumerate() {
        if row.iter().all(is_blank) {
            continue;
        }
        if first_col == 0 && starts_with_hash(&row[0]).is_some() {
            continue;
        }
        header = Some(i);
        break;
    }
    let header = header?;
    let names = |d: &Data| matches!(d, Data::String(s) if matches!(s.trim(), "case" | "solver"));
    if !range.rows().nth(header)?.iter().any(names) {
        return None;
    }
    let width = range.width();
    let mut used = vec![false; width];
    let mut has_empty = false;
    for row in range.rows().skip(header) {
        if row.iter().all(is_blank) || starts_with_hash(&row[0]).is_some() {
            continue;
        }
        for (u, d) in used.iter_mut().zip(row) {
            let blank = is_blank(d);
            *u |= !blank;
            has_empty |= blank;
        }
    }
    Some(Layout {
        header,
        columns: (0..width).filter(|&c| used[c]).collect(),
        has_empty,
    })
}

/// A formula cell with no cached value reads as blank (calamine gives the
/// cell's saved value; rust_xlsxwriter and other writers that do not compute
/// formulas save an empty one): say so rather than let the parameter's
/// default stand in for it.
fn check_cached_values(
    path: &Path,
    sheet: &str,
    range: &Range<Data>,
    formulas: &Range<String>,
) -> Result<(), FileError> {
    let Some((r0, c0)) = formulas.start() else {
        return Ok(());
    };
    for (i, row) in formulas.rows().enumerate() {
        for (j, f) in row.iter().enumerate() {
            if f.is_empty() {
                continue;
            }
            let at = (r0 + i as u32, c0 + j as u32);
            if range.get_value(at).is_none_or(is_blank) {
                return Err(FileError::new(
                    path,
                    "the formula's saved value is empty: the workbook was saved without calculated values (or the formula gives empty text)",
                )
                .in_sheet(sheet)
                .at(Location {
                    line: u64::from(at.0) + 1,
                    column: at.1 as usize + 1,
                    source_line: format!("={f}"),
                    width: f.chars().count() + 1,
                })
                .help("open the workbook in Excel or LibreOffice and save it (that stores each formula's value), or type the value"));
            }
        }
    }
    Ok(())
}

fn parse_sheet(
    path: &Path,
    stem: &str,
    sheet: &str,
    range: Range<Data>,
    layout: Layout,
    sha256: &str,
    limits: &Limits,
) -> Result<Matrix, FileError> {
    let (r0, c0) = range.start().unwrap_or((0, 0));
    let grid = Grid {
        sheet: sheet.to_string(),
        columns: layout.columns.iter().map(|&c| c0 + c as u32).collect(),
        range,
    };
    let mut parser = Parser::new(
        path,
        Source::Sheet(&grid),
        Default::default(),
        limits,
        crate::solvers::REGISTRY,
    );
    let row_no = |i: usize| u64::from(r0) + i as u64 + 1;
    if c0 == 0 {
        for (i, row) in grid.range.rows().enumerate().take(layout.header) {
            if let Some(rest) = starts_with_hash(&row[0]) {
                parser.directive(rest, row_no(i), 1)?;
            }
        }
    }
    let mut reserved = None;
    for (i, cells) in grid.range.rows().enumerate().skip(layout.header) {
        if i % 65_536 == 0 && crate::interrupt::requested() {
            return Err(FileError::new(path, "interrupted"));
        }
        if i > layout.header && starts_with_hash(&cells[0]).is_some() {
            continue;
        }
        let record = SheetRow {
            cells,
            columns: &layout.columns,
        };
        parser.record(&record, row_no(i), &mut reserved)?;
    }
    parser.finish(reserved.is_some())?;
    let columns = parser.columns()?;
    let origin = Origin {
        sheet: Some(sheet.to_string()),
        ..Origin::default()
    };
    parser.into_matrix(
        format!("{stem}.{sheet}"),
        sha256.to_string(),
        columns,
        origin,
    )
}

/// True when some worksheet of an .xlsx/.xlsm file has a `<mergeCell>`
/// element (a byte search of the decompressed XML, several times faster than
/// calamine's XML parse of it). Unreadable entries count as having merges, so
/// calamine then looks properly.
fn xlsx_has_merged_cells(bytes: &[u8]) -> bool {
    use std::io::Read;
    let Ok(mut zip) = zip::ZipArchive::new(Cursor::new(bytes)) else {
        return true;
    };
    let mut xml = Vec::new();
    for i in 0..zip.len() {
        let Ok(mut f) = zip.by_index(i) else {
            return true;
        };
        let is_sheet = f
            .name()
            .is_ok_and(|n| n.starts_with("xl/worksheets/") && n.ends_with(".xml"));
        if !is_sheet {
            continue;
        }
        xml.clear();
        if f.read_to_end(&mut xml).is_err() {
            return true;
        }
        if xml.windows(10).any(|w| w == b"<mergeCell") {
            return true;
        }
    }
    false
}

/// Sheets of an .ods file with merged cells (`table:number-columns-spanned`
/// or `…-rows-spanned` above 1 in `content.xml`): calamine reads the covered
/// cells as empty and exposes no merged regions for ods.
fn ods_merged_sheets(bytes: &[u8]) -> Vec<String> {
    use std::io::Read;
    let Ok(mut zip) = zip::ZipArchive::new(Cursor::new(bytes)) else {
        return Vec::new();
    };
    let mut xml = String::new();
    match zip.by_name("content.xml") {
        Ok(mut f) => {
            if f.read_to_string(&mut xml).is_err() {
                return Vec::new();
            }
        }
        Err(_) => return Vec::new(),
    }
    let mut out = Vec::new();
    for table in xml.split("<table:table ").skip(1) {
        let body = table.split("</table:table>").next().unwrap_or("");
        let Some(name) = attribute(body, "table:name") else {
            continue;
        };
        let merged = [
            "table:number-columns-spanned=\"",
            "table:number-rows-spanned=\"",
        ]
        .iter()
        .any(|a| {
            body.split(a)
                .skip(1)
                .any(|rest| rest.split('"').next().is_some_and(|n| n != "1"))
        });
        if merged {
            out.push(name);
        }
    }
    out
}

/// The unescaped value of XML attribute `name` in the start tag `tag`.
fn attribute(tag: &str, name: &str) -> Option<String> {
    let start = tag.find(&format!("{name}=\""))? + name.len() + 2;
    let end = start + tag[start..].find('"')?;
    Some(
        tag[start..end]
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&apos;", "'")
            .replace("&amp;", "&"),
    )
}
