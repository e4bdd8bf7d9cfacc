//! Bounds of an .ods workbook's sheets, found before its cells are read.
//!
//! One streamed pass over `content.xml` (OpenDocument 1.3 Part 3 §9.1.2
//! `table:table`, §9.1.3 `table:table-row`, §9.1.4 `table:table-cell`), in
//! bounded memory, that refuses what the cell reader ([`super::cells`])
//! would be asked to hold past the limits: the used cells, with
//! `table:number-rows-repeated` and `table:number-columns-repeated`
//! expanded ([`Limits::max_sheet_cells`]), one cell's XML
//! ([`Limits::max_cell_bytes`]), and a used cell past the sheet grid. It
//! also lists the sheets (name, and hidden by their table style's
//! `table:display="false"`, §17.15 `style:table-properties`), refuses two
//! sheets of one name (a reader that looks sheets up by name would read
//! one of them twice), and lists the sheets with merged cells
//! (`table:number-columns-spanned`, `…-rows-spanned`).
//!
//! The bounding grid of a sheet is not limited: the cell reader holds the
//! used cells only, so a far cell costs what it holds.

use super::super::archive::{Budget, Exceeded};
use super::super::xlsx::chunks::Chunks;
use super::super::xlsx::xml::{self, next_tag};
use super::super::{refusal, region_limit};
use crate::matrix::Limits;
use crate::matrix::error::{FileError, Location};
use std::io::Cursor;
use std::path::Path;

/// Rows and columns of a sheet (as in Excel and LibreOffice since 7.4).
const MAX_ROWS: u64 = 1_048_576;
const MAX_COLUMNS: u64 = 16_384;

/// What the scan found.
#[derive(Debug, Default, PartialEq)]
pub struct Scan {
    /// The sheets, in workbook order.
    pub sheets: Vec<Sheet>,
    /// Sheets with merged cells.
    pub merged: Vec<String>,
    /// Table styles that hide their table (`table:display="false"`).
    hiding_styles: Vec<String>,
    /// The style being read (`style:style`), while inside it.
    style: Option<String>,
}

/// A sheet of the workbook.
#[derive(Debug, PartialEq)]
pub struct Sheet {
    pub name: String,
    pub hidden: bool,
    /// Its `table:style-name`, resolved to `hidden` when the table ends
    /// (automatic styles come first in `content.xml`).
    style: Option<String>,
}

/// The sheet being scanned.
#[derive(Debug, Default)]
struct Table {
    name: String,
    /// 0-based row of the current row element, and its repeat count.
    row: u64,
    repeats: u64,
    /// 0-based column of the next cell of the row.
    col: u64,
    /// The row's last used column, if it has a used cell.
    row_last: Option<u64>,
    used: u64,
    merged: bool,
    /// The current cell's start (offset in the region) and column, when
    /// it is used and not empty-element.
    cell: Option<(usize, u64)>,
}

/// Where the scan stops.
enum Stop {
    File(FileError),
    /// XML the scanner does not read.
    Decline,
}

impl From<super::super::xlsx::Decline> for Stop {
    fn from(_: super::super::xlsx::Decline) -> Self {
        Stop::Decline
    }
}

/// Scan `content.xml` of an .ods package (already checked by
/// [`super::super::archive`]).
pub fn scan(path: &Path, bytes: &[u8], limits: &Limits) -> Result<Scan, FileError> {
    let mut zip = zip::ZipArchive::new(Cursor::new(bytes))
        .map_err(|e| super::super::unreadable(path, e.to_string()))?;
    let part = zip
        .by_name("content.xml")
        .map_err(|e| super::super::unreadable(path, format!("content.xml: {e}")))?;
    let budget = Budget::new(limits);
    let mut chunks = Chunks::new(budget.reader(part, "content.xml"), b"</table:table-row>")
        .with_limit(region_limit(limits));
    let mut out = Scan::default();
    let mut table: Option<Table> = None;
    loop {
        let read = chunks.next_region().map(|r| r.is_some());
        match read {
            Ok(true) => {}
            Ok(false) => return Ok(out),
            Err(_) if chunks.overlong => {
                // One element fills the read buffer: find the cell it is in.
                let partial = chunks.partial();
                let mut t = table.take().unwrap_or_default();
                let _ = step(partial, &mut t, path, limits, true);
                let at = t.cell.map_or((t.row, t.col), |c| (t.row, c.1));
                return Err(long_cell(path, &t.name, at, limits));
            }
            Err(_) => {
                return Err(match chunks.error.take() {
                    Some(e) => match Exceeded::of(&e) {
                        Some(x) => x.clone().file_error(path),
                        None => super::super::unreadable(path, format!("content.xml: {e}")),
                    },
                    None => declined(path),
                });
            }
        }
        match step_all(chunks.region(), &mut table, &mut out, path, limits) {
            Ok(()) => {}
            Err(Stop::File(e)) => return Err(e),
            Err(Stop::Decline) => return Err(declined(path)),
        }
    }
}

/// The error for XML this reader does not read.
pub fn declined(path: &Path) -> FileError {
    FileError::new(
        path,
        "content.xml holds XML that casebook does not read (a DOCTYPE, an entity, CDATA or a malformed tag)",
    )
    .help("open the workbook in LibreOffice and save it again, or export each sheet as CSV UTF-8")
}

/// Scan one region of whole rows.
fn step_all(
    region: &[u8],
    table: &mut Option<Table>,
    out: &mut Scan,
    path: &Path,
    limits: &Limits,
) -> Result<(), Stop> {
    let mut pos = 0;
    while let Some(t) = next_tag(region, &mut pos)? {
        match (t.local, t.end) {
            (b"table", false) if table.is_none() => {
                let mut name = String::new();
                if let Some(v) = xml::attr(t.attrs, b"table:name")? {
                    xml::decode(v, &mut name)?;
                }
                let mut style = None;
                if let Some(v) = xml::attr(t.attrs, b"table:style-name")? {
                    let mut s = String::new();
                    xml::decode(v, &mut s)?;
                    style = Some(s);
                }
                // A table without a name is no sheet (as calamine reads).
                if xml::attr(t.attrs, b"table:name")?.is_some() {
                    if out.sheets.iter().any(|s| s.name == name) {
                        return Err(Stop::File(
                            FileError::new(path, "two sheets have this name")
                                .in_sheet(&name)
                                .help("rename one of them in LibreOffice and save it again"),
                        ));
                    }
                    out.sheets.push(Sheet {
                        name: name.clone(),
                        hidden: false,
                        style,
                    });
                }
                *table = Some(Table {
                    name,
                    ..Table::default()
                });
                if t.empty {
                    finish(table.take(), out);
                }
            }
            // A table inside a cell (a sub-table): its cells are not read.
            (b"table", false) => return Err(Stop::Decline),
            (b"table", true) => finish(table.take(), out),
            (b"style", false) if table.is_none() => {
                let mut name = String::new();
                if let Some(v) = xml::attr(t.attrs, b"style:name")? {
                    xml::decode(v, &mut name)?;
                }
                out.style = (!t.empty).then_some(name);
            }
            (b"style", true) => out.style = None,
            (b"table-properties", false) if table.is_none() => {
                if let (Some(style), Some(v)) = (&out.style, xml::attr(t.attrs, b"table:display")?)
                    && v == b"false"
                {
                    out.hiding_styles.push(style.clone());
                }
            }
            _ => {
                if let Some(tb) = table.as_mut() {
                    tag(&t, pos, tb, path, limits)?;
                }
            }
        }
    }
    Ok(())
}

/// [`step_all`] within one table, for locating the cell of an overlong
/// region (`partial`: the region may end inside a tag).
fn step(
    region: &[u8],
    table: &mut Table,
    path: &Path,
    limits: &Limits,
    partial: bool,
) -> Result<(), Stop> {
    let mut pos = 0;
    loop {
        let t = match next_tag(region, &mut pos) {
            Ok(Some(t)) => t,
            Ok(None) => return Ok(()),
            Err(_) if partial => return Ok(()),
            Err(d) => return Err(d.into()),
        };
        if t.local == b"table" && !t.end {
            let mut name = String::new();
            if let Ok(Some(v)) = xml::attr(t.attrs, b"table:name") {
                let _ = xml::decode(v, &mut name);
            }
            *table = Table {
                name,
                ..Table::default()
            };
            continue;
        }
        tag(&t, pos, table, path, limits)?;
    }
}

fn number(attrs: &[u8], key: &[u8]) -> Result<u64, Stop> {
    match xml::attr(attrs, key)? {
        None => Ok(1),
        Some(v) => std::str::from_utf8(v)
            .ok()
            .and_then(|v| v.trim().parse::<u64>().ok())
            .ok_or(Stop::Decline),
    }
}

/// One tag inside a table; `end` is the offset just past it.
fn tag(t: &xml::Tag, end: usize, tb: &mut Table, path: &Path, limits: &Limits) -> Result<(), Stop> {
    match (t.local, t.end) {
        (b"table-row", false) => {
            tb.repeats = number(t.attrs, b"table:number-rows-repeated")?.max(1);
            tb.col = 0;
            tb.row_last = None;
            if t.empty {
                tb.row = tb.row.saturating_add(tb.repeats);
            }
        }
        (b"table-row", true) => {
            if let Some(last) = tb.row_last {
                let last_row = tb.row.saturating_add(tb.repeats - 1);
                if last_row >= MAX_ROWS {
                    return Err(Stop::File(off_grid(path, &tb.name, (last_row, last))));
                }
            }
            tb.row = tb.row.saturating_add(tb.repeats);
        }
        (b"table-cell" | b"covered-table-cell", false) => {
            let repeats = number(t.attrs, b"table:number-columns-repeated")?.max(1);
            let spanned = |k: &[u8]| number(t.attrs, k).map(|n| n > 1);
            if spanned(b"table:number-columns-spanned")? || spanned(b"table:number-rows-spanned")? {
                tb.merged = true;
            }
            let used = xml::attr(t.attrs, b"office:value-type")?.is_some()
                || xml::attr(t.attrs, b"table:formula")?.is_some();
            if used {
                let last = tb.col.saturating_add(repeats - 1);
                if last >= MAX_COLUMNS {
                    return Err(Stop::File(off_grid(path, &tb.name, (tb.row, last))));
                }
                tb.row_last = Some(last);
                tb.used = tb.used.saturating_add(repeats.saturating_mul(tb.repeats));
                if tb.used > limits.max_sheet_cells {
                    let at = (tb.row, tb.col);
                    return Err(Stop::File(refusal::too_many_cells(
                        path, &tb.name, at, limits,
                    )));
                }
                let start = end.saturating_sub(t.attrs.len() + t.local.len() + 3);
                if t.empty {
                    if end - start > limits.max_cell_bytes {
                        return Err(Stop::File(long_cell(
                            path,
                            &tb.name,
                            (tb.row, tb.col),
                            limits,
                        )));
                    }
                } else {
                    tb.cell = Some((start, tb.col));
                }
            }
            tb.col = tb.col.saturating_add(repeats);
        }
        (b"table-cell" | b"covered-table-cell", true) => {
            if let Some((start, col)) = tb.cell.take()
                && end.saturating_sub(start) > limits.max_cell_bytes
            {
                return Err(Stop::File(long_cell(path, &tb.name, (tb.row, col), limits)));
            }
        }
        _ => {}
    }
    Ok(())
}

/// The end of a table: whether it has merged cells, and whether its style
/// hides it.
fn finish(table: Option<Table>, out: &mut Scan) {
    let Some(tb) = table else { return };
    if tb.merged {
        out.merged.push(tb.name.clone());
    }
    if let Some(sheet) = out.sheets.last_mut()
        && sheet.name == tb.name
    {
        sheet.hidden = sheet
            .style
            .as_ref()
            .is_some_and(|s| out.hiding_styles.contains(s));
    }
}

fn off_grid(path: &Path, sheet: &str, at: (u64, u64)) -> FileError {
    FileError::new(
        path,
        format!(
            "a used cell at row {}, column {} is past the sheet grid (1,048,576 rows, 16,384 columns: A1 to XFD1048576)",
            at.0 + 1,
            at.1 + 1
        ),
    )
    .in_sheet(sheet)
    .help("open the workbook in LibreOffice and save it again (the reader would drop such a cell without a word)")
}

pub(super) fn long_cell(path: &Path, sheet: &str, at: (u64, u64), limits: &Limits) -> FileError {
    FileError::new(
        path,
        format!("cell text longer than {} bytes", limits.max_cell_bytes),
    )
    .in_sheet(sheet)
    .at(Location {
        line: at.0 + 1,
        column: at.1 as usize + 1,
        source_line: String::new(),
        width: 0,
    })
    .help("shorten the cell (a decompression bomb is refused here), or raise --max-cell-bytes if the text is genuine")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    /// An .ods package whose content.xml holds `tables`.
    fn ods(tables: &str) -> Vec<u8> {
        let mut out = zip::ZipWriter::new(Cursor::new(Vec::new()));
        let o = zip::write::SimpleFileOptions::default();
        out.start_file("content.xml", o).unwrap();
        write!(
            out,
            r#"<?xml version="1.0" encoding="UTF-8"?><office:document-content xmlns:office="o" xmlns:table="t" xmlns:text="x" xmlns:style="s"><office:body><office:spreadsheet>{tables}</office:spreadsheet></office:body></office:document-content>"#
        )
        .unwrap();
        out.finish().unwrap().into_inner()
    }

    const CELL: &str = r#"<table:table-cell office:value-type="float" office:value="1"><text:p>1</text:p></table:table-cell>"#;

    fn scanned(tables: &str, limits: &Limits) -> Result<Scan, FileError> {
        scan(Path::new("b.ods"), &ods(tables), limits)
    }

    #[test]
    fn a_plain_table_passes_and_merged_ones_are_listed() {
        let t = format!(
            r#"<table:table table:name="A"><table:table-row>{CELL}{CELL}</table:table-row></table:table><table:table table:name="B &amp; C"><table:table-row><table:table-cell table:number-columns-spanned="2" office:value-type="string"><text:p>x</text:p></table:table-cell><table:covered-table-cell/></table:table-row></table:table>"#
        );
        assert_eq!(
            scanned(&t, &Limits::default()).unwrap().merged,
            vec!["B & C".to_string()]
        );
    }

    #[test]
    fn sheets_are_listed_hidden_by_their_style_and_unique() {
        let t = format!(
            r#"<office:automatic-styles><style:style style:name="ta1" style:family="table"><style:table-properties table:display="true"/></style:style><style:style style:name="ta2" style:family="table"><style:table-properties table:display="false"/></style:style></office:automatic-styles><table:table table:name="A" table:style-name="ta1"><table:table-row>{CELL}</table:table-row></table:table><table:table table:name="B" table:style-name="ta2"/><table:table><table:table-row>{CELL}</table:table-row></table:table><table:table table:name="C"/>"#
        );
        let scan = scanned(&t, &Limits::default()).unwrap();
        let listed: Vec<(&str, bool)> = scan
            .sheets
            .iter()
            .map(|s| (s.name.as_str(), s.hidden))
            .collect();
        // The unnamed table is no sheet.
        assert_eq!(listed, [("A", false), ("B", true), ("C", false)]);
        let twice = format!(
            r#"<table:table table:name="A"><table:table-row>{CELL}</table:table-row></table:table><table:table table:name="A"/>"#
        );
        let e = scanned(&twice, &Limits::default()).unwrap_err();
        assert_eq!(e.message, "two sheets have this name");
        assert_eq!(e.position(), "b.ods[A]");
    }

    #[test]
    fn a_far_cell_is_no_grid() {
        // One empty row repeated a million times, then one used cell: the
        // grid (a million rows) is not limited, the used cells are.
        let t = format!(
            r#"<table:table table:name="Far"><table:table-row>{CELL}</table:table-row><table:table-row table:number-rows-repeated="999998"><table:table-cell/></table:table-row><table:table-row>{CELL}</table:table-row></table:table>"#
        );
        let small = Limits {
            max_grid_cells: 1,
            max_sheet_cells: 2,
            ..Limits::default()
        };
        assert!(scanned(&t, &small).is_ok());
        let smaller = Limits {
            max_sheet_cells: 1,
            ..small
        };
        assert!(
            scanned(&t, &smaller)
                .unwrap_err()
                .message
                .contains("more than 1 cells")
        );
    }

    #[test]
    fn used_cells_past_the_sheet_grid_are_refused() {
        let t = format!(
            r#"<table:table table:name="S"><table:table-row table:number-rows-repeated="1048576"><table:table-cell/></table:table-row><table:table-row>{CELL}</table:table-row></table:table>"#
        );
        let e = scanned(&t, &Limits::default()).unwrap_err();
        assert!(
            e.message
                .contains("row 1048577, column 1 is past the sheet grid"),
            "{}",
            e.message
        );
        let t = format!(
            r#"<table:table table:name="S"><table:table-row><table:table-cell table:number-columns-repeated="16384"/>{CELL}</table:table-row></table:table>"#
        );
        let e = scanned(&t, &Limits::default()).unwrap_err();
        assert!(e.message.contains("column 16385"), "{}", e.message);
    }

    #[test]
    fn long_cells_and_many_cells_are_refused_at_their_cell() {
        let long = "y".repeat(5000);
        let t = format!(
            r#"<table:table table:name="S"><table:table-row>{CELL}<table:table-cell office:value-type="string"><text:p>{long}</text:p></table:table-cell></table:table-row></table:table>"#
        );
        let limits = Limits {
            max_cell_bytes: 4096,
            ..Limits::default()
        };
        let e = scanned(&t, &limits).unwrap_err();
        assert_eq!(e.message, "cell text longer than 4096 bytes");
        assert_eq!(e.position(), "b.ods[S]!B1");
        assert!(scanned(&t, &Limits::default()).is_ok());
        // A cell longer than the whole read buffer: found in the partial region.
        let huge = "z".repeat(70 << 20);
        let t = format!(
            r#"<table:table table:name="S"><table:table-row>{CELL}{CELL}<table:table-cell office:value-type="string"><text:p>{huge}</text:p></table:table-cell></table:table-row></table:table>"#
        );
        let e = scanned(&t, &Limits::default()).unwrap_err();
        assert_eq!(e.position(), "b.ods[S]!C1");
        // Used cells, repeats counted.
        let t = r#"<table:table table:name="S"><table:table-row table:number-rows-repeated="10"><table:table-cell office:value-type="float" office:value="1" table:number-columns-repeated="10"/></table:table-row></table:table>"#;
        let limits = Limits {
            max_sheet_cells: 99,
            ..Limits::default()
        };
        assert!(
            scanned(t, &limits)
                .unwrap_err()
                .message
                .contains("more than 99 cells")
        );
        let limits = Limits {
            max_sheet_cells: 100,
            ..Limits::default()
        };
        assert!(scanned(t, &limits).is_ok());
    }

    #[test]
    fn xml_the_scanner_does_not_read_is_refused() {
        let e = scan(
            Path::new("b.ods"),
            &{
                let mut out = zip::ZipWriter::new(Cursor::new(Vec::new()));
                out.start_file("content.xml", zip::write::SimpleFileOptions::default())
                    .unwrap();
                out.write_all(
                    br#"<?xml version="1.0"?><!DOCTYPE x [<!ENTITY a "aaaa">]><x>&a;</x>"#,
                )
                .unwrap();
                out.finish().unwrap().into_inner()
            },
            &Limits::default(),
        )
        .unwrap_err();
        assert!(e.message.contains("DOCTYPE"), "{}", e.message);
    }
}
