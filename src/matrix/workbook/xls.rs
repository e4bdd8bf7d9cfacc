//! Bounds and references of an .xls workbook, found before calamine reads it.
//!
//! calamine reads every sheet of an Excel 97–2003 workbook whole when it
//! opens the file, into a grid from the first used cell to the last. The
//! BIFF records say where each cell is ([MS-XLS] §2.4: a cell record's first
//! fields are its row and column, §2.5.14 `Cell`), so one NUMBER record at
//! row 65,535, column 16,000 would cost a grid of a billion cells. This scan
//! walks the `Workbook` stream's records once and refuses, before calamine
//! is given the file, a grid past [`Limits::max_grid_cells`], more used
//! cells than [`Limits::max_sheet_cells`], a cell format (`ixfe`) past the
//! workbook's XF records (§2.4.353), and a shared-string index (`isst` of
//! LABELSST, §2.4.149) past the SST's count (§2.4.265): calamine would drop
//! such a cell, and the parameter would take its default. What it records
//! of the shared-string cells is checked again against what calamine read
//! ([`Scan::check_strings`]), since the SST's count is the file's claim.

use super::archive::{u16_at, u32_at};
use super::{Limits, refusal};
use crate::matrix::error::{FileError, Location};
use calamine::{Data, Range};
use std::collections::HashMap;
use std::io::{Cursor, Read};
use std::path::Path;

/// Record types ([MS-XLS] §2.3).
mod rt {
    pub const BOF: u16 = 0x0809;
    pub const EOF: u16 = 0x000A;
    pub const FILEPASS: u16 = 0x002F;
    pub const BOUNDSHEET: u16 = 0x0085;
    pub const XF: u16 = 0x00E0;
    pub const SST: u16 = 0x00FC;
    pub const NUMBER: u16 = 0x0203;
    pub const RK: u16 = 0x027E;
    pub const LABELSST: u16 = 0x00FD;
    pub const LABEL: u16 = 0x0204;
    pub const RSTRING: u16 = 0x00D6;
    pub const BOOLERR: u16 = 0x0205;
    pub const FORMULA: u16 = 0x0006;
    pub const MULRK: u16 = 0x00BD;
    pub const MERGECELLS: u16 = 0x00E5;
}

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
fn sheet_name(data: &[u8], biff8: bool) -> String {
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

/// Walk the workbook stream (a file that is not a compound file, or has
/// no workbook stream, is left to calamine, which says what is wrong).
pub fn scan(path: &Path, bytes: &[u8], limits: &Limits) -> Result<Scan, FileError> {
    let mut out = Scan::default();
    let Ok(mut cfb) = cfb::CompoundFile::open(Cursor::new(bytes)) else {
        return Ok(out);
    };
    let mut stream = Vec::new();
    let opened = cfb
        .open_stream("/Workbook")
        .or_else(|_| cfb.open_stream("/Book"));
    let Ok(s) = opened else { return Ok(out) };
    if s.take(bytes.len() as u64 + 1)
        .read_to_end(&mut stream)
        .is_err()
    {
        return Ok(out);
    }
    let (mut xfs, mut sst): (u64, Option<u32>) = (0, None);
    let mut names: HashMap<u32, String> = HashMap::new();
    let mut biff8 = true;
    let mut sheet: Option<Sheet> = None;
    let mut pos = 0usize;
    while pos + 4 <= stream.len() {
        let typ = u16_at(&stream, pos).unwrap_or(0);
        let len = usize::from(u16_at(&stream, pos + 2).unwrap_or(0));
        let at = pos;
        let Some(data) = stream.get(pos + 4..pos + 4 + len) else {
            break;
        };
        pos += 4 + len;
        match typ {
            // Encrypted records are not cells: calamine refuses the file.
            rt::FILEPASS => return Ok(Scan::default()),
            rt::BOF => {
                let kind = u16_at(data, 2).unwrap_or(0);
                if at == 0 {
                    biff8 = u16_at(data, 0) == Some(0x0600);
                }
                if kind == 0x0010 {
                    sheet = Some(Sheet {
                        name: names.get(&(at as u32)).cloned().unwrap_or_default(),
                        first_row: u32::MAX,
                        last_row: 0,
                        last_col: 0,
                        used: 0,
                        strings: Vec::new(),
                    });
                }
            }
            rt::EOF => {
                if let Some(s) = sheet.take() {
                    finish(path, &s, limits)?;
                    out.strings.insert(s.name, s.strings);
                }
            }
            rt::BOUNDSHEET => {
                if let Some(offset) = u32_at(data, 0) {
                    names.insert(offset, sheet_name(data, biff8));
                }
            }
            rt::XF if sheet.is_none() => xfs += 1,
            // A count of ranges, then 8 bytes a range (§2.4.168): calamine
            // 0.40 indexes past a record cut short (a panic the fuzzer found).
            rt::MERGECELLS if usize::from(u16_at(data, 0).unwrap_or(u16::MAX)) * 8 + 2 > len => {
                let sheet = sheet.as_ref().map_or("", |s| s.name.as_str());
                return Err(FileError::new(
                    path,
                    "a merged-cells record of the sheet is cut short ([MS-XLS] §2.4.168)",
                )
                .in_sheet(sheet)
                .help(refusal::RESAVE));
            }
            rt::SST if sheet.is_none() => sst = u32_at(data, 4),
            _ => {
                let Some(s) = sheet.as_mut() else { continue };
                let (Some(row), Some(col)) = (u16_at(data, 0), u16_at(data, 2)) else {
                    continue;
                };
                let (row, col) = (u32::from(row), u32::from(col));
                let last = match typ {
                    rt::NUMBER | rt::RK | rt::LABEL | rt::RSTRING | rt::BOOLERR | rt::FORMULA => {
                        col
                    }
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
                // Each cell's format: ixfe after row and column (MULRK's
                // per column, in its records).
                let formats: Vec<u16> = if typ == rt::MULRK {
                    data[4..len - 2]
                        .chunks_exact(6)
                        .map(|r| u16::from_le_bytes([r[0], r[1]]))
                        .collect()
                } else {
                    u16_at(data, 4).into_iter().collect()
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
        }
    }
    Ok(out)
}

/// A sheet's grid must be one calamine can build within the limit.
fn finish(path: &Path, s: &Sheet, limits: &Limits) -> Result<(), FileError> {
    if s.first_row == u32::MAX {
        return Ok(());
    }
    let span = (
        u64::from(s.first_row),
        u64::from(s.last_row),
        u64::from(s.last_col),
    );
    match refusal::grid(path, &s.name, ".xls", span, limits) {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

fn at_cell(path: &Path, sheet: &str, at: (u32, u32), message: String) -> FileError {
    FileError::new(path, message)
        .in_sheet(sheet)
        .at(Location {
            line: u64::from(at.0) + 1,
            column: at.1 as usize + 1,
            source_line: String::new(),
            width: 0,
        })
        .help(refusal::RESAVE)
}

fn no_string(path: &Path, sheet: &str, at: (u32, u32), isst: u32, count: Option<u32>) -> FileError {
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

fn no_format(path: &Path, sheet: &str, at: (u32, u32), ixfe: u16, count: u64) -> FileError {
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
