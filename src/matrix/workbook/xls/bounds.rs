//! Bounds and references of an .xls workbook that calamine reads (one
//! that [`super`]'s own reader leaves to it: Excel 5.0/95, BIFF5), found
//! before calamine is given the file.
//!
//! calamine reads every sheet of an .xls workbook whole when it opens the
//! file, into a grid from the first used cell to the last. The BIFF records
//! say where each cell is ([MS-XLS] §2.4: a cell record's first fields are
//! its row and column, §2.5.14 `Cell`), so one NUMBER record at row 65,535,
//! column 255 would cost a grid of 16.7 million cells. This scan walks the
//! workbook stream's records once and refuses, before calamine is given the
//! file, a grid past [`Limits::max_grid_cells`], more used cells than
//! [`Limits::max_sheet_cells`], a cell format (`ixfe`) past the workbook's
//! XF records (§2.4.353), a shared-string index (`isst` of LABELSST,
//! §2.4.149) past the SST's count (§2.4.265), an encrypted or obfuscated
//! workbook (§2.4.117 `FilePass`), and the records calamine 0.40 panics on
//! (a MERGECELLS or SST record cut short). What it records of the
//! shared-string cells is checked again against what calamine read
//! ([`Scan::check_strings`]), since the SST's count is the file's claim.

use super::super::archive::{u16_at, u32_at};
use super::super::{Limits, refusal};
use super::biff::{Records, rt};
use crate::matrix::error::FileError;
use calamine::{Data, Range};
use std::collections::HashMap;
use std::path::Path;

/// What the scan found: the shared-string cells of each worksheet.
#[derive(Debug, Default)]
pub struct Scan {
    strings: HashMap<String, Vec<(u32, u32, u32)>>,
}

/// The sheet being walked.
struct Sheet {
    name: String,
    first_row: u32,
    last_row: u32,
    last_col: u32,
    used: u64,
    strings: Vec<(u32, u32, u32)>,
}

/// A BOUNDSHEET's name ([MS-XLS] §2.5.240 ShortXLUnicodeString in BIFF8;
/// a byte count and Latin-1 bytes in BIFF5).
pub(super) fn sheet_name(data: &[u8], biff8: bool) -> String {
    let n = usize::from(*data.get(6).unwrap_or(&0));
    if !biff8 {
        return data
            .get(7..7 + n)
            .unwrap_or(&[])
            .iter()
            .map(|&b| b as char)
            .collect();
    }
    let wide = data.get(7).is_some_and(|f| f & 1 == 1);
    let chars = data.get(8..).unwrap_or(&[]);
    if wide {
        let units: Vec<u16> = chars
            .chunks_exact(2)
            .take(n)
            .map(|c| u16::from_le_bytes([c[0], c[1]]))
            .collect();
        String::from_utf16_lossy(&units)
    } else {
        chars.iter().take(n).map(|&b| b as char).collect()
    }
}

/// Walk the workbook stream as calamine 0.40 does (a file that is not a
/// compound file, or has no workbook stream, is left to calamine, which
/// says what is wrong): the globals from the stream's start to their EOF,
/// then each sheet that a BOUNDSHEET record points at, from its offset to
/// its EOF, whatever the sheet's type, skipping nested substreams
/// (embedded charts) as calamine skips them.
pub fn scan(path: &Path, bytes: &[u8], limits: &Limits) -> Result<Scan, FileError> {
    let mut out = Scan::default();
    let Some(stream) = super::workbook_stream(bytes) else {
        return Ok(out);
    };
    let (mut xfs, mut sst): (u64, Option<u32>) = (0, None);
    let mut sheets: Vec<(usize, String)> = Vec::new();
    let mut records = Records::at(&stream, 0);
    let biff8 = records
        .clone()
        .next()
        .is_some_and(|r| r.typ == rt::BOF && u16_at(r.data, 0) == Some(0x0600));
    while let Some(r) = records.next() {
        let data = r.data;
        match r.typ {
            // Encrypted or obfuscated records are not cells (calamine
            // 0.40 reads XOR-obfuscated ones as if they were plain).
            rt::FILEPASS => return Err(super::encrypted(path)),
            rt::EOF => break,
            rt::BOUNDSHEET => {
                if let Some(offset) = u32_at(data, 0) {
                    sheets.push((offset as usize, sheet_name(data, biff8)));
                }
            }
            rt::XF => xfs += 1,
            rt::SST => {
                sst = u32_at(data, 4);
                // calamine 0.40 reads as many strings as the table claims
                // and indexes past a table cut short (a panic the fuzzer
                // found): the strings must be there.
                let mut segs = vec![data];
                segs.extend(records.clone().continues());
                if !super::biff::calamine_reads_sst(&segs) {
                    return Err(FileError::new(
                        path,
                        "the shared string table is malformed: a string's fields are cut by a record's end ([MS-XLS] §2.4.265, §2.5.293)",
                    )
                    .help(refusal::RESAVE));
                }
                let held = super::biff::shared_strings(segs).len();
                let claimed = sst.unwrap_or(0);
                if (held as u64) < u64::from(claimed) {
                    return Err(FileError::new(
                        path,
                        format!(
                            "the shared string table is cut short: it holds {held} of the {claimed} strings it claims ([MS-XLS] §2.4.265)"
                        ),
                    )
                    .help(refusal::RESAVE));
                }
            }
            _ => {}
        }
    }
    // The grid cells of the sheets so far: calamine builds every sheet's
    // grid when it opens the file.
    let mut grids = 0u64;
    for (offset, name) in sheets {
        let mut s = Sheet {
            name,
            first_row: u32::MAX,
            last_row: 0,
            last_col: 0,
            used: 0,
            strings: Vec::new(),
        };
        walk_sheet(path, &stream, offset, &mut s, (xfs, sst), limits)?;
        finish(path, &s, limits, &mut grids)?;
        out.strings.insert(s.name, s.strings);
    }
    Ok(out)
}

/// One sheet's records, from `offset` to its EOF, as calamine reads them:
/// the bounds of its cells (a STRING record is a cell at the last
/// FORMULA's position, (0, 0) before any), and the references that must
/// resolve (`xfs` XF records, an SST of `sst` strings).
fn walk_sheet(
    path: &Path,
    stream: &[u8],
    offset: usize,
    s: &mut Sheet,
    (xfs, sst): (u64, Option<u32>),
    limits: &Limits,
) -> Result<(), FileError> {
    let Some(_) = stream.get(offset..) else {
        return Ok(()); // calamine reports the offset past the stream
    };
    let (mut seen_bof, mut depth) = (false, 0usize);
    let mut formula_at = (0u32, 0u32);
    for r in Records::at(stream, offset) {
        let (typ, data, len) = (r.typ, r.data, r.data.len());
        if depth > 0 {
            match typ {
                rt::BOF => depth += 1,
                rt::EOF => depth -= 1,
                _ => {}
            }
            continue;
        }
        let (row, col) = match typ {
            rt::BOF => {
                if seen_bof {
                    depth += 1;
                } else {
                    seen_bof = true;
                }
                continue;
            }
            rt::EOF => return Ok(()),
            // A count of ranges, then 8 bytes a range (§2.4.168): calamine
            // 0.40 indexes past a record cut short (a panic the fuzzer found).
            rt::MERGECELLS if usize::from(u16_at(data, 0).unwrap_or(u16::MAX)) * 8 + 2 > len => {
                return Err(FileError::new(
                    path,
                    "a merged-cells record of the sheet is cut short ([MS-XLS] §2.4.168)",
                )
                .in_sheet(&s.name)
                .help(refusal::RESAVE));
            }
            rt::STRING => formula_at,
            _ => {
                let (Some(row), Some(col)) = (u16_at(data, 0), u16_at(data, 2)) else {
                    continue;
                };
                (u32::from(row), u32::from(col))
            }
        };
        let last = match typ {
            rt::STRING => col,
            rt::FORMULA => {
                formula_at = (row, col);
                col
            }
            rt::NUMBER | rt::RK | rt::LABEL | rt::RSTRING | rt::BOOLERR => col,
            rt::LABELSST => {
                let isst = u32_at(data, 6).unwrap_or(u32::MAX);
                if sst.is_none_or(|n| isst >= n) {
                    return Err(no_string(path, &s.name, (row, col), isst, sst));
                }
                s.strings.push((row, col, isst));
                col
            }
            // colFirst, then 6-byte records, then colLast (§2.4.175).
            rt::MULRK if len >= 6 => u32::from(u16_at(data, len - 2).unwrap_or(0)),
            _ => continue,
        };
        // Each cell's format: ixfe after row and column (MULRK's per
        // column, in its records).
        let formats: Vec<u16> = match typ {
            rt::STRING => Vec::new(),
            rt::MULRK => data[4..len - 2]
                .chunks_exact(6)
                .map(|r| u16::from_le_bytes([r[0], r[1]]))
                .collect(),
            _ => u16_at(data, 4).into_iter().collect(),
        };
        for (k, ixfe) in formats.into_iter().enumerate() {
            if u64::from(ixfe) >= xfs {
                return Err(no_format(path, &s.name, (row, col + k as u32), ixfe, xfs));
            }
        }
        s.used += u64::from(last.saturating_sub(col)) + 1;
        if s.used > limits.max_sheet_cells {
            let at = (u64::from(row), u64::from(col));
            return Err(refusal::too_many_cells(path, &s.name, at, limits));
        }
        s.first_row = s.first_row.min(row);
        s.last_row = s.last_row.max(row);
        s.last_col = s.last_col.max(last);
    }
    Ok(())
}

/// A sheet's grid must be one calamine can build within the limit, and so
/// must the grids of all the sheets so far (`grids`), which calamine
/// builds at once.
fn finish(path: &Path, s: &Sheet, limits: &Limits, grids: &mut u64) -> Result<(), FileError> {
    if s.first_row == u32::MAX {
        return Ok(());
    }
    let span = (
        u64::from(s.first_row),
        u64::from(s.last_row),
        u64::from(s.last_col),
    );
    if let Some(e) = refusal::grid(path, &s.name, "Excel 5.0/95 .xls", span, limits) {
        return Err(e);
    }
    let cells = (span.1 - span.0 + 1) * (span.2 + 1);
    *grids = grids.saturating_add(cells);
    if *grids > limits.max_grid_cells {
        return Err(FileError::new(
            path,
            format!(
                "the grids of the workbook's sheets up to this one total {} cells, more than --max-grid-cells ({})",
                grids, limits.max_grid_cells
            ),
        )
        .in_sheet(&s.name)
        .help("an Excel 5.0/95 workbook is read with every sheet's grid (from column A to its last used column) in memory: save it as .xlsx or as Excel 97–2003 .xls, delete the far cells, or raise --max-grid-cells"));
    }
    Ok(())
}

/// An error at a cell of a file no spreadsheet program writes.
pub(super) fn at_cell(path: &Path, sheet: &str, at: (u32, u32), message: String) -> FileError {
    refusal::at_cell(path, sheet, at, message).help(refusal::RESAVE)
}

pub(super) fn no_string(
    path: &Path,
    sheet: &str,
    at: (u32, u32),
    isst: u32,
    count: Option<u32>,
) -> FileError {
    let table = match count {
        Some(n) => format!("its table has {n} strings"),
        None => "it has no shared string table".into(),
    };
    at_cell(
        path,
        sheet,
        at,
        format!(
            "the cell refers to shared string {isst}, which the workbook does not have ({table})"
        ),
    )
}

pub(super) fn no_format(
    path: &Path,
    sheet: &str,
    at: (u32, u32),
    ixfe: u16,
    count: u64,
) -> FileError {
    at_cell(
        path,
        sheet,
        at,
        format!(
            "the cell's format {ixfe} is not one of the workbook's {count} cell formats (XF records)"
        ),
    )
}

impl Scan {
    /// Every shared-string cell of `sheet` must be in the range calamine
    /// read: a string past what calamine found of the table (a count that
    /// claims more than the table holds) would otherwise read as a blank.
    pub fn check_strings(
        &self,
        path: &Path,
        sheet: &str,
        range: &Range<Data>,
    ) -> Result<(), FileError> {
        for &(row, col, isst) in self.strings.get(sheet).map_or(&[][..], Vec::as_slice) {
            if range
                .get_value((row, col))
                .is_none_or(|d| *d == Data::Empty)
            {
                return Err(at_cell(
                    path,
                    sheet,
                    (row, col),
                    format!(
                        "the cell refers to shared string {isst}, which the workbook's shared string table does not hold"
                    ),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sheet(name: &str, last_row: u32, last_col: u32) -> Sheet {
        Sheet {
            name: name.into(),
            first_row: 0,
            last_row,
            last_col,
            used: 1,
            strings: Vec::new(),
        }
    }

    #[test]
    fn the_grids_of_all_sheets_are_bounded_together() {
        let limits = Limits {
            max_grid_cells: 1000,
            ..Limits::default()
        };
        let path = Path::new("old.xls");
        let mut grids = 0;
        // Two sheets of 500 cells each: within the limit, together too.
        for name in ["A", "B"] {
            finish(path, &sheet(name, 49, 9), &limits, &mut grids).unwrap();
        }
        assert_eq!(grids, 1000);
        // A third of 10 cells passes the total.
        let e = finish(path, &sheet("C", 0, 9), &limits, &mut grids).unwrap_err();
        assert!(
            e.message
                .contains("total 1010 cells, more than --max-grid-cells (1000)"),
            "{}",
            e.message
        );
        assert_eq!(e.position(), "old.xls[C]");
        // One sheet over the limit alone names its span.
        let e = finish(path, &sheet("D", 100, 9), &limits, &mut 0).unwrap_err();
        assert!(e.message.contains("span A1:J101"), "{}", e.message);
    }
}
