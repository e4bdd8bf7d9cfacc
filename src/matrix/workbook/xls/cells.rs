//! The used cells of a BIFF8 worksheet ([MS-XLS] §2.1.7.20.6, the cell
//! records of a worksheet substream), in row and column order: a sheet
//! costs the cells it holds (a few bytes each, shared strings by index),
//! never its bounding grid.
//!
//! Values are read as calamine reads them: NUMBER (§2.4.180), RK
//! (§2.4.220, `RkNumber` §2.5.218) and MULRK (§2.4.175) numbers, dates
//! where the cell's format shows a date; LABELSST (§2.4.149) shared
//! strings and LABEL (§2.4.148) text; BOOLERR (§2.4.24) booleans and
//! errors; a FORMULA's (§2.4.127) saved value, a string result in the
//! STRING record (§2.4.268) after it. BLANK cells hold nothing. A cell in
//! an embedded chart's substream is not the sheet's.

use super::super::SheetCell;
use super::super::archive::{u16_at, u32_at};
use super::super::xlsx::styles::Kind;
use super::biff::{Globals, Records, rt, unicode_string};
use calamine::{CellErrorType, DataRef, ExcelDateTime, ExcelDateTimeType};
use std::collections::BTreeMap;

/// A cell's value, as small as it can be held.
#[derive(Debug, Clone, PartialEq)]
enum Value {
    Number(f64),
    /// A number the cell's format shows as a date (or a duration).
    Date(f64, bool),
    /// A shared string, by index.
    Shared(u32),
    /// Text of the sheet's own (LABEL, a formula's string), by index.
    Text(u32),
    Bool(bool),
    Error(u8),
    Empty,
}

#[derive(Debug)]
struct Cell {
    row: u32,
    col: u16,
    formula: bool,
    value: Value,
}

/// Why a sheet's cells cannot be read.
#[derive(Debug, PartialEq)]
pub enum Problem {
    /// Two cell records at one position (0-based row, column).
    Twice((u32, u32)),
    /// A shared-string index past the strings the table holds.
    NoString((u32, u32), u32),
    /// A cell format past the XF records.
    NoFormat((u32, u32), u16),
    /// An error code that is none of [MS-XLS] §2.5.97's.
    BadError((u32, u32), u8),
    /// A record cut short (what it is, with its section).
    Short(&'static str),
    /// More cells than the sheet may hold (at the first past the limit).
    TooMany((u32, u32)),
}

/// A worksheet's cells, read and sorted, given one at a time.
pub struct Sheet<'g> {
    globals: &'g Globals,
    max_cells: u64,
    cells: Vec<Cell>,
    texts: Vec<String>,
    next: usize,
    /// The first merged area (rows and columns, 0-based, inclusive).
    pub merged: Option<((u32, u32), (u32, u32))>,
    /// The first numeric cell with a percent format in each column.
    pub percent: BTreeMap<u32, (u32, f64)>,
}

impl<'g> Sheet<'g> {
    /// Read the worksheet substream at `offset` of `stream`, at most
    /// `max_cells` cells.
    pub fn read(
        stream: &[u8],
        offset: usize,
        globals: &'g Globals,
        max_cells: u64,
    ) -> Result<Self, Problem> {
        let mut out = Sheet {
            globals,
            max_cells,
            cells: Vec::new(),
            texts: Vec::new(),
            next: 0,
            merged: None,
            percent: BTreeMap::new(),
        };
        let mut records = Records::at(stream, offset);
        let mut depth = 0usize;
        // The formula cell whose string result the next STRING record holds.
        let mut awaiting: Option<usize> = None;
        while let Some(r) = records.next() {
            match r.typ {
                rt::BOF => {
                    depth += 1;
                    continue;
                }
                rt::EOF => {
                    depth = depth.saturating_sub(1);
                    if depth == 0 {
                        break;
                    }
                    continue;
                }
                _ if depth != 1 => continue,
                _ => {}
            }
            let d = r.data;
            let pos = || -> Option<(u32, u16)> { Some((u32::from(u16_at(d, 0)?), u16_at(d, 2)?)) };
            match r.typ {
                rt::NUMBER => {
                    let (row, col) =
                        pos().ok_or(Problem::Short("NUMBER record ([MS-XLS] §2.4.180)"))?;
                    let v = d
                        .get(6..14)
                        .ok_or(Problem::Short("NUMBER record ([MS-XLS] §2.4.180)"))?;
                    let v = f64::from_le_bytes(v.try_into().expect("8 bytes"));
                    out.number(row, col, u16_at(d, 4).unwrap_or(0), v, false)?;
                }
                rt::RK => {
                    let (row, col) =
                        pos().ok_or(Problem::Short("RK record ([MS-XLS] §2.4.220)"))?;
                    let rk = u32_at(d, 6).ok_or(Problem::Short("RK record ([MS-XLS] §2.4.220)"))?;
                    out.number(row, col, u16_at(d, 4).unwrap_or(0), rk_number(rk), false)?;
                }
                rt::MULRK => {
                    let (row, first) =
                        pos().ok_or(Problem::Short("MULRK record ([MS-XLS] §2.4.175)"))?;
                    if d.len() < 6 {
                        return Err(Problem::Short("MULRK record ([MS-XLS] §2.4.175)"));
                    }
                    for (k, rec) in d[4..d.len() - 2].chunks_exact(6).enumerate() {
                        let col = first
                            .checked_add(k as u16)
                            .ok_or(Problem::Short("MULRK record ([MS-XLS] §2.4.175)"))?;
                        let ixfe = u16::from_le_bytes([rec[0], rec[1]]);
                        let rk = u32::from_le_bytes([rec[2], rec[3], rec[4], rec[5]]);
                        out.number(row, col, ixfe, rk_number(rk), false)?;
                    }
                }
                rt::LABELSST => {
                    let (row, col) =
                        pos().ok_or(Problem::Short("LABELSST record ([MS-XLS] §2.4.149)"))?;
                    let isst = u32_at(d, 6)
                        .ok_or(Problem::Short("LABELSST record ([MS-XLS] §2.4.149)"))?;
                    if isst as usize >= globals.strings.len() {
                        return Err(Problem::NoString((row, u32::from(col)), isst));
                    }
                    out.format(row, col, u16_at(d, 4).unwrap_or(0))?;
                    out.push(row, col, false, Value::Shared(isst))?;
                }
                rt::LABEL | rt::RSTRING => {
                    let (row, col) =
                        pos().ok_or(Problem::Short("LABEL record ([MS-XLS] §2.4.148)"))?;
                    out.format(row, col, u16_at(d, 4).unwrap_or(0))?;
                    let mut segs = vec![d.get(6..).unwrap_or(&[])];
                    segs.extend(records.continues());
                    let text = unicode_string(segs)
                        .ok_or(Problem::Short("LABEL record ([MS-XLS] §2.4.148)"))?;
                    let value = out.text(text);
                    out.push(row, col, false, value)?;
                }
                rt::BOOLERR => {
                    let (row, col) =
                        pos().ok_or(Problem::Short("BOOLERR record ([MS-XLS] §2.4.24)"))?;
                    out.format(row, col, u16_at(d, 4).unwrap_or(0))?;
                    let (Some(&v), Some(&is_error)) = (d.get(6), d.get(7)) else {
                        return Err(Problem::Short("BOOLERR record ([MS-XLS] §2.4.24)"));
                    };
                    let value = if is_error == 0 {
                        Value::Bool(v != 0)
                    } else {
                        error_value(v, (row, col))?
                    };
                    out.push(row, col, false, value)?;
                }
                rt::FORMULA => {
                    let (row, col) =
                        pos().ok_or(Problem::Short("FORMULA record ([MS-XLS] §2.4.127)"))?;
                    let ixfe = u16_at(d, 4).unwrap_or(0);
                    let v = d
                        .get(6..14)
                        .ok_or(Problem::Short("FORMULA record ([MS-XLS] §2.4.127)"))?;
                    awaiting = None;
                    if v[6] == 0xFF && v[7] == 0xFF {
                        out.format(row, col, ixfe)?;
                        let value = match v[0] {
                            // A string: in the STRING record that follows.
                            0x00 => {
                                awaiting = Some(out.cells.len());
                                Value::Empty
                            }
                            0x01 => Value::Bool(v[2] != 0),
                            0x02 => error_value(v[2], (row, col))?,
                            // The empty string.
                            _ => Value::Empty,
                        };
                        out.push(row, col, true, value)?;
                    } else {
                        let x = f64::from_le_bytes(v.try_into().expect("8 bytes"));
                        out.number(row, col, ixfe, x, true)?;
                    }
                }
                rt::STRING => {
                    let mut segs = vec![d];
                    segs.extend(records.continues());
                    if let Some(i) = awaiting.take() {
                        let text = unicode_string(segs)
                            .ok_or(Problem::Short("STRING record ([MS-XLS] §2.4.268)"))?;
                        out.cells[i].value = out.text(text);
                    }
                }
                rt::MERGECELLS if out.merged.is_none() => {
                    let n = u16_at(d, 0)
                        .ok_or(Problem::Short("merged-cells record ([MS-XLS] §2.4.168)"))?;
                    if usize::from(n) * 8 + 2 > d.len() {
                        return Err(Problem::Short("merged-cells record ([MS-XLS] §2.4.168)"));
                    }
                    if n > 0 {
                        let at = |k: usize| u32::from(u16_at(d, 2 + k).unwrap_or(0));
                        out.merged = Some(((at(0), at(2)), (at(4), at(6))));
                    }
                }
                _ => {}
            }
        }
        // Cells in row, then column order; one record a position.
        out.cells.sort_unstable_by_key(|c| (c.row, c.col));
        if let Some(w) = out
            .cells
            .windows(2)
            .find(|w| (w[0].row, w[0].col) == (w[1].row, w[1].col))
        {
            return Err(Problem::Twice((w[0].row, u32::from(w[0].col))));
        }
        Ok(out)
    }

    /// Check a cell's format index.
    fn format(&self, row: u32, col: u16, ixfe: u16) -> Result<(), Problem> {
        if usize::from(ixfe) >= self.globals.formats.len() {
            return Err(Problem::NoFormat((row, u32::from(col)), ixfe));
        }
        Ok(())
    }

    /// A numeric cell: a date where its format shows one.
    fn number(
        &mut self,
        row: u32,
        col: u16,
        ixfe: u16,
        v: f64,
        formula: bool,
    ) -> Result<(), Problem> {
        self.format(row, col, ixfe)?;
        let (kind, percent) = self.globals.formats[usize::from(ixfe)];
        let value = match kind {
            Kind::Number => Value::Number(v),
            Kind::DateTime => Value::Date(v, false),
            Kind::Duration => Value::Date(v, true),
        };
        if percent {
            self.percent.entry(u32::from(col)).or_insert((row, v));
        }
        self.push(row, col, formula, value)
    }

    fn text(&mut self, s: String) -> Value {
        self.texts.push(s);
        Value::Text(self.texts.len() as u32 - 1)
    }

    fn push(&mut self, row: u32, col: u16, formula: bool, value: Value) -> Result<(), Problem> {
        if self.cells.len() as u64 >= self.max_cells {
            return Err(Problem::TooMany((row, u32::from(col))));
        }
        self.cells.push(Cell {
            row,
            col,
            formula,
            value,
        });
        Ok(())
    }

    /// The next cell in row and column order, with its 0-based row.
    pub fn next_cell(&mut self) -> Option<(u32, SheetCell<'static>)> {
        let c = self.cells.get(self.next)?;
        self.next += 1;
        let value = match &c.value {
            Value::Number(v) => DataRef::Float(*v),
            Value::Date(v, duration) => {
                let t = if *duration {
                    ExcelDateTimeType::TimeDelta
                } else {
                    ExcelDateTimeType::DateTime
                };
                DataRef::DateTime(ExcelDateTime::new(*v, t, self.globals.is_1904))
            }
            Value::Shared(i) => DataRef::String(self.globals.strings[*i as usize].clone()),
            Value::Text(i) => DataRef::String(self.texts[*i as usize].clone()),
            Value::Bool(b) => DataRef::Bool(*b),
            Value::Error(e) => DataRef::Error(error_type(*e).expect("checked when read")),
            Value::Empty => DataRef::Empty,
        };
        Some((
            c.row,
            SheetCell {
                column: u32::from(c.col),
                value,
                formula: c.formula,
            },
        ))
    }

    /// The content of a cell as the formula bar shows it, for an error's
    /// snippet (empty where there is none).
    pub fn shown_at(&mut self, at: (u32, u32)) -> String {
        let i = self
            .cells
            .partition_point(|c| (c.row, u32::from(c.col)) < at);
        let keep = self.next;
        self.next = i;
        let shown = match self.next_cell() {
            Some((r, c)) if (r, c.column) == at => super::super::shown(&c.value),
            _ => String::new(),
        };
        self.next = keep;
        shown
    }
}

/// An `RkNumber` (§2.5.218): a 30-bit integer or the high 30 bits of a
/// double, optionally divided by 100.
fn rk_number(rk: u32) -> f64 {
    let v = if rk & 0x02 != 0 {
        f64::from((rk as i32) >> 2)
    } else {
        f64::from_bits(u64::from(rk & 0xFFFF_FFFC) << 32)
    };
    if rk & 0x01 != 0 { v / 100.0 } else { v }
}

/// A `BErr` (§2.5.97).
fn error_type(code: u8) -> Option<CellErrorType> {
    Some(match code {
        0x00 => CellErrorType::Null,
        0x07 => CellErrorType::Div0,
        0x0F => CellErrorType::Value,
        0x17 => CellErrorType::Ref,
        0x1D => CellErrorType::Name,
        0x24 => CellErrorType::Num,
        0x2A => CellErrorType::NA,
        0x2B => CellErrorType::GettingData,
        _ => return None,
    })
}

fn error_value(code: u8, (row, col): (u32, u16)) -> Result<Value, Problem> {
    match error_type(code) {
        Some(_) => Ok(Value::Error(code)),
        None => Err(Problem::BadError((row, u32::from(col)), code)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk_numbers_decode_as_the_spec_says() {
        // [MS-XLS] §2.5.218's examples: integers, and doubles by their
        // high 30 bits, each optionally ×0.01.
        assert_eq!(rk_number(0x0000_0002 | (123 << 2)), 123.0);
        assert_eq!(rk_number(0xFFFF_FFFE), -1.0);
        assert_eq!(rk_number(0x0000_0003 | (12345 << 2)), 123.45);
        let one = (1.0f64.to_bits() >> 32) as u32;
        assert_eq!(rk_number(one), 1.0);
        assert_eq!(rk_number(one | 1), 0.01);
    }

    fn record(typ: u16, data: &[u8]) -> Vec<u8> {
        let mut r = typ.to_le_bytes().to_vec();
        r.extend((data.len() as u16).to_le_bytes());
        r.extend(data);
        r
    }

    fn cell_head(row: u16, col: u16, ixfe: u16) -> Vec<u8> {
        [row.to_le_bytes(), col.to_le_bytes(), ixfe.to_le_bytes()].concat()
    }

    fn globals() -> Globals {
        Globals {
            sheets: Vec::new(),
            formats: vec![
                (Kind::Number, false),
                (Kind::DateTime, false),
                (Kind::Number, true),
            ],
            is_1904: false,
            strings: vec!["s0".into(), "s1".into()],
            claimed: 2,
        }
    }

    /// A worksheet substream of `records` (BOF … EOF).
    fn sheet(records: &[Vec<u8>]) -> Vec<u8> {
        let mut s = record(rt::BOF, &[0, 6, 0x10, 0]);
        for r in records {
            s.extend(r);
        }
        s.extend(record(rt::EOF, &[]));
        s
    }

    fn cells(stream: &[u8]) -> Result<Vec<(u32, u32, String, bool)>, Problem> {
        let g = globals();
        let mut s = Sheet::read(stream, 0, &g, 100)?;
        let mut out = Vec::new();
        while let Some((r, c)) = s.next_cell() {
            out.push((r, c.column, format!("{:?}", c.value), c.formula));
        }
        Ok(out)
    }

    fn number(row: u16, col: u16, ixfe: u16, v: f64) -> Vec<u8> {
        let mut d = cell_head(row, col, ixfe);
        d.extend(v.to_le_bytes());
        record(rt::NUMBER, &d)
    }

    #[test]
    fn cells_of_every_kind_come_sorted_and_far_cells_cost_what_they_hold() {
        let mut sst = cell_head(0, 1, 0);
        sst.extend(1u32.to_le_bytes());
        let mut label = cell_head(1, 0, 0);
        label.extend([2, 0, 0, b'h', b'i']);
        let mut boolean = cell_head(1, 1, 0);
        boolean.extend([1, 0]);
        let mut error = cell_head(1, 2, 0);
        error.extend([0x07, 1]);
        let mut mulrk = cell_head(2, 3, 0);
        mulrk.truncate(4);
        for k in 0..2u32 {
            mulrk.extend(0u16.to_le_bytes());
            mulrk.extend((((k + 5) << 2) | 2).to_le_bytes());
        }
        mulrk.extend(4u16.to_le_bytes());
        let mut formula = cell_head(3, 0, 0);
        formula.extend([0, 0, 0, 0, 0, 0, 0xFF, 0xFF, 0, 0, 0, 0, 0, 0]);
        let mut string = vec![3, 0, 0];
        string.extend(b"abc");
        let s = sheet(&[
            number(65_535, 255, 0, 9.0), // the far corner of a BIFF8 sheet
            number(0, 0, 1, 45_000.0),
            record(rt::LABELSST, &sst),
            // An embedded chart's substream: not the sheet's cells.
            record(rt::BOF, &[0, 6, 0x20, 0]),
            number(9, 9, 0, 1.0),
            record(rt::EOF, &[]),
            record(rt::LABEL, &label),
            record(rt::BOOLERR, &boolean),
            record(rt::BOOLERR, &error),
            record(rt::MULRK, &mulrk),
            record(rt::FORMULA, &formula),
            record(rt::STRING, &string),
        ]);
        let got = cells(&s).unwrap();
        let want: Vec<(u32, u32, &str, bool)> = vec![
            (
                0,
                0,
                "DateTime(ExcelDateTime { value: 45000.0, datetime_type: DateTime, is_1904: false })",
                false,
            ),
            (0, 1, r#"String("s1")"#, false),
            (1, 0, r#"String("hi")"#, false),
            (1, 1, "Bool(true)", false),
            (1, 2, "Error(Div0)", false),
            (2, 3, "Float(5.0)", false),
            (2, 4, "Float(6.0)", false),
            (3, 0, r#"String("abc")"#, true),
            (65_535, 255, "Float(9.0)", false),
        ];
        let got: Vec<(u32, u32, &str, bool)> =
            got.iter().map(|g| (g.0, g.1, g.2.as_str(), g.3)).collect();
        assert_eq!(got, want);
    }

    #[test]
    fn references_that_do_not_resolve_are_problems_at_their_cell() {
        let mut sst = cell_head(4, 2, 0);
        sst.extend(2u32.to_le_bytes());
        assert_eq!(
            cells(&sheet(&[record(rt::LABELSST, &sst)])).unwrap_err(),
            Problem::NoString((4, 2), 2)
        );
        assert_eq!(
            cells(&sheet(&[number(1, 1, 3, 1.0)])).unwrap_err(),
            Problem::NoFormat((1, 1), 3)
        );
        let mut error = cell_head(0, 0, 0);
        error.extend([0x99, 1]);
        assert_eq!(
            cells(&sheet(&[record(rt::BOOLERR, &error)])).unwrap_err(),
            Problem::BadError((0, 0), 0x99)
        );
        let twice = sheet(&[number(2, 2, 0, 1.0), number(2, 2, 0, 2.0)]);
        assert_eq!(cells(&twice).unwrap_err(), Problem::Twice((2, 2)));
        assert_eq!(
            cells(&sheet(&[record(rt::NUMBER, &[0, 0, 0, 0, 0, 0, 1])])).unwrap_err(),
            Problem::Short("NUMBER record ([MS-XLS] §2.4.180)")
        );
        assert_eq!(
            cells(&sheet(&[record(rt::MERGECELLS, &[5, 0, 1])])).unwrap_err(),
            Problem::Short("merged-cells record ([MS-XLS] §2.4.168)")
        );
        let g = globals();
        let three = sheet(&[
            number(0, 0, 0, 1.0),
            number(0, 1, 0, 1.0),
            number(0, 2, 0, 1.0),
        ]);
        assert!(Sheet::read(&three, 0, &g, 3).is_ok());
        assert_eq!(
            Sheet::read(&three, 0, &g, 2).err(),
            Some(Problem::TooMany((0, 2)))
        );
    }

    #[test]
    fn merged_areas_and_percent_cells_are_kept() {
        let merge = [1u16, 1, 2, 2, 2]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect::<Vec<_>>();
        let g = globals();
        let stream = sheet(&[
            record(rt::MERGECELLS, &merge),
            number(3, 4, 2, 0.25),
            number(5, 4, 2, 0.5),
        ]);
        let mut s = Sheet::read(&stream, 0, &g, 100).unwrap();
        assert_eq!(s.merged, Some(((1, 2), (2, 2))));
        assert_eq!(s.percent.get(&4), Some(&(3, 0.25)));
        assert_eq!(s.shown_at((5, 4)), "0.5");
        assert_eq!(s.shown_at((5, 5)), "");
    }
}
