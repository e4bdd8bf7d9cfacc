//! A worksheet part's cells, streamed (ECMA-376 Part 1 §18.3.1.99
//! `worksheet`, §18.3.1.80 `sheetData`, §18.3.1.73 `row`, §18.3.1.4 `c`
//! with its `r` reference, `s` style and `t` type, §18.18.11
//! ST_CellType; the value in `v`, §18.3.1.96, or an inline string `is`,
//! §18.3.1.53; a formula `f`, §18.3.1.40). Each cell reads as calamine's
//! `XlsxCellReader` reads it (position, value and type), rows grouped as
//! the calamine reader's cells are: the differential tests hold the two
//! side by side on every test workbook.

use super::super::{SheetCell, SheetRows};
use super::Decline;
use super::chunks::Chunks;
use super::strings::{SharedStrings, rich_text};
use super::styles::Kind;
use super::xml::{self, Tag, next_tag};
use calamine::{CellErrorType, DataRef, ExcelDateTime, ExcelDateTimeType};
use std::io::Read;

/// What the cells' values are read with.
pub struct Context<'c> {
    pub strings: &'c SharedStrings,
    /// The kind of each cell format (`s` indexes it).
    pub kinds: &'c [Kind],
    pub is_1904: bool,
}

/// A cell whose `t` is no type of §18.18.11: not read by calamine either,
/// but reported here with its position.
#[derive(Debug, Clone, PartialEq)]
pub struct UnknownType {
    /// 0-based row and column.
    pub row: u32,
    pub column: u32,
    pub typ: String,
    pub value: String,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum State {
    /// Before `<sheetData>`.
    Prelude,
    Data,
    /// After `</sheetData>`.
    After,
}

/// The cells of one worksheet part, one at a time.
pub struct Cells<'c, R> {
    pub chunks: Chunks<R>,
    /// The current region's length and the scan position in it.
    len: usize,
    pos: usize,
    state: State,
    /// calamine's position for a cell without `r`: the row of the last
    /// `<row r>` (plus the rows closed since), the column after the last cell.
    row_index: u32,
    col_index: u32,
    ctx: &'c Context<'c>,
    /// Set when a cell's type is unknown (the scan then stops).
    pub unknown: Option<UnknownType>,
}

/// One cell: 0-based position, value, and whether it has a formula.
pub type Cell<'c> = ((u32, u32), DataRef<'c>, bool);

impl<'c, R: Read> Cells<'c, R> {
    pub fn new(part: R, ctx: &'c Context<'c>) -> Self {
        Cells {
            chunks: Chunks::new(part, b"</row>"),
            len: 0,
            pos: 0,
            state: State::Prelude,
            row_index: 0,
            col_index: 0,
            ctx,
            unknown: None,
        }
    }

    /// The next cell in document order, `None` at `</sheetData>`.
    pub fn next_cell(&mut self) -> Result<Option<Cell<'c>>, Decline> {
        if self.state == State::After {
            return Ok(None);
        }
        loop {
            if self.pos >= self.len {
                let Some(region) = self.chunks.next_region()? else {
                    return Err(Decline); // truncated: no `</sheetData>`
                };
                self.len = region.len();
                self.pos = 0;
            }
            let xml = self.chunks.region();
            let Some(t) = next_tag(xml, &mut self.pos)? else {
                continue;
            };
            match (self.state, t.local, t.end) {
                (State::Prelude, b"sheetData", false) => {
                    if t.empty {
                        self.state = State::After;
                        return Ok(None);
                    }
                    self.state = State::Data;
                }
                (State::Prelude, ..) => {}
                (_, b"row", false) => {
                    if let Some(r) = xml::attr(t.attrs, b"r")? {
                        self.row_index = reference(r)?.0;
                    }
                    if t.empty {
                        self.row_index += 1;
                        self.col_index = 0;
                    }
                }
                (_, b"row", true) => {
                    self.row_index += 1;
                    self.col_index = 0;
                }
                (_, b"c", false) => {
                    let here = (self.row_index, self.col_index);
                    let cell = cell(xml, &mut self.pos, &t, here, self.ctx, &mut self.unknown)?;
                    self.col_index = cell.0.1 + 1;
                    return Ok(Some(cell));
                }
                (_, b"sheetData", true) => {
                    self.state = State::After;
                    return Ok(None);
                }
                _ => return Err(Decline),
            }
        }
    }

    /// After `</sheetData>`: whether the rest of the part has merged cells
    /// (`mergeCells`, §18.3.1.55), which calamine's reading reports.
    pub fn merged(&mut self) -> Result<bool, Decline> {
        let needle = memchr::memmem::Finder::new(b"mergeCell");
        if needle
            .find(&self.chunks.region()[self.pos.min(self.len)..])
            .is_some()
        {
            return Ok(true);
        }
        // After `</sheetData>` there is no `</row>`: the rest is one region.
        while let Some(region) = self.chunks.next_region()? {
            if needle.find(region).is_some() {
                return Ok(true);
            }
        }
        Ok(false)
    }
}

/// Read the `c` element whose start tag `t` ends at `*pos`.
/// `here`: its position when it has no `r`.
fn cell<'c>(
    xml: &[u8],
    pos: &mut usize,
    t: &Tag,
    here: (u32, u32),
    ctx: &'c Context<'c>,
    unknown: &mut Option<UnknownType>,
) -> Result<Cell<'c>, Decline> {
    let (mut r, mut s, mut typ) = (None, None, None);
    let mut attrs = xml::Attrs { rest: t.attrs };
    while let Some((k, v)) = attrs.next_attr()? {
        match k {
            b"r" => r = Some(v),
            b"s" => s = Some(v),
            b"t" => typ = Some(v),
            _ => {}
        }
    }
    let at = match r {
        Some(r) => match reference(r)? {
            (row, Some(col)) => (row, col),
            (_, None) => return Err(Decline),
        },
        None => here,
    };
    let mut value = DataRef::Empty;
    let (mut formula, mut valued) = (false, false);
    if !t.empty {
        loop {
            let child = next_tag(xml, pos)?.ok_or(Decline)?;
            match (child.local, child.end) {
                (b"c", true) => break,
                (b"v", false) => {
                    let raw = if child.empty {
                        &b""[..]
                    } else {
                        xml::text_until_end(xml, pos, b"v")?
                    };
                    value = match typ {
                        // An inline string's `v` is redundant: its value is `is`.
                        Some(b"inlineStr" | b"is") => DataRef::Empty,
                        _ => match read_v(raw, s, typ, ctx)? {
                            Some(v) => v,
                            None => {
                                *unknown = Some(UnknownType {
                                    row: at.0,
                                    column: at.1,
                                    typ: String::from_utf8_lossy(typ.unwrap_or_default()).into(),
                                    value: String::from_utf8_lossy(raw).into(),
                                });
                                return Err(Decline);
                            }
                        },
                    };
                    valued = true;
                }
                (b"is", false) => {
                    let mut text = String::new();
                    if !child.empty {
                        rich_text(xml, pos, b"is", &mut text)?;
                    }
                    value = DataRef::String(text);
                    valued = true;
                }
                (b"f", false) => {
                    // calamine reads a formula after the value differently
                    // with and without formulas (§18.3.1.4 puts `f` first).
                    if valued {
                        return Err(Decline);
                    }
                    if !child.empty {
                        xml::skip_to_end(xml, pos, b"f")?;
                    }
                    formula = true;
                }
                _ => return Err(Decline),
            }
        }
    }
    Ok((at, value, formula))
}

/// A `v` value by the cell's type; `None`: the type is unknown.
fn read_v<'c>(
    raw: &[u8],
    style: Option<&[u8]>,
    typ: Option<&[u8]>,
    ctx: &Context<'c>,
) -> Result<Option<DataRef<'c>>, Decline> {
    let text = |raw: &[u8]| -> Result<String, Decline> {
        let mut s = String::new();
        xml::decode(raw, &mut s)?;
        Ok(s)
    };
    Ok(Some(match typ {
        Some(b"s") => {
            if raw.is_empty() {
                return Ok(Some(DataRef::Empty));
            }
            let i = index(raw.trim_ascii()).ok_or(Decline)?;
            DataRef::SharedString(ctx.strings.get(i).ok_or(Decline)?)
        }
        Some(b"b") => {
            if memchr::memchr(b'&', raw).is_some() {
                return Err(Decline);
            }
            let v = std::str::from_utf8(raw).map_err(|_| Decline)?.trim();
            if v.is_empty() {
                DataRef::Empty
            } else if v == "0" || v.eq_ignore_ascii_case("false") {
                DataRef::Bool(false)
            } else if v == "1" || v.eq_ignore_ascii_case("true") {
                DataRef::Bool(true)
            } else {
                return Err(Decline);
            }
        }
        Some(b"d") => DataRef::DateTimeIso(text(raw)?),
        Some(b"e") => {
            let v = text(raw)?;
            DataRef::Error(v.parse().unwrap_or(CellErrorType::Other(v)))
        }
        Some(b"str") => {
            let v = text(raw)?;
            let mut out = String::with_capacity(v.len());
            xml::unescape_x(&v, &mut out);
            DataRef::String(out)
        }
        Some(b"n") | None => {
            if raw.is_empty() {
                return Ok(Some(DataRef::Empty));
            }
            let v = number(raw.trim_ascii()).ok_or(Decline)?;
            let kind = match style {
                None => Some(Kind::Number),
                Some(s) => ctx.kinds.get(index(s).ok_or(Decline)?).copied(),
            };
            match kind {
                Some(Kind::DateTime) => DataRef::DateTime(ExcelDateTime::new(
                    v,
                    ExcelDateTimeType::DateTime,
                    ctx.is_1904,
                )),
                Some(Kind::Duration) => DataRef::DateTime(ExcelDateTime::new(
                    v,
                    ExcelDateTimeType::TimeDelta,
                    ctx.is_1904,
                )),
                _ => DataRef::Float(v),
            }
        }
        Some(_) => return Ok(None),
    }))
}

/// A non-negative decimal integer.
fn index(raw: &[u8]) -> Option<usize> {
    if raw.is_empty() || raw.len() > 18 || !raw.iter().all(u8::is_ascii_digit) {
        return None;
    }
    Some(raw.iter().fold(0, |n, &d| n * 10 + usize::from(d - b'0')))
}

/// A number as Excel writes one (`-1.5E-3`): optional minus, digits with an
/// optional fraction, optional exponent. Anything else (`+1`, `inf`, hex) is
/// declined rather than risk reading it unlike calamine's parser.
fn number(raw: &[u8]) -> Option<f64> {
    let mut i = usize::from(raw.first() == Some(&b'-'));
    let digits = |i: &mut usize| {
        let start = *i;
        while raw.get(*i).is_some_and(u8::is_ascii_digit) {
            *i += 1;
        }
        *i - start
    };
    let mut mantissa = digits(&mut i);
    if raw.get(i) == Some(&b'.') {
        i += 1;
        mantissa += digits(&mut i);
    }
    if mantissa == 0 {
        return None;
    }
    if matches!(raw.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(raw.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        if digits(&mut i) == 0 {
            return None;
        }
    }
    if i != raw.len() {
        return None;
    }
    // ASCII by construction; std's parse rounds correctly, as fast_float does.
    std::str::from_utf8(raw).ok()?.parse().ok()
}

/// An A1 reference (`D7`, or a row number alone in `<row r>`): 0-based row
/// and column, within the sheet grid (§18.18.62 ST_Ref; 1,048,576 rows,
/// 16,384 columns).
fn reference(raw: &[u8]) -> Result<(u32, Option<u32>), Decline> {
    let letters = raw.iter().take_while(|b| b.is_ascii_alphabetic()).count();
    let (col, row) = raw.split_at(letters);
    if letters > 3 || row.is_empty() || row.len() > 7 {
        return Err(Decline);
    }
    let col = col.iter().fold(0u32, |n, &b| {
        n * 26 + u32::from(b.to_ascii_uppercase() - b'A') + 1
    });
    let row = index(row).ok_or(Decline)? as u32;
    if row == 0 || row > 1_048_576 || col > 16_384 {
        return Err(Decline);
    }
    Ok((row - 1, col.checked_sub(1)))
}

/// A worksheet's rows, grouped from its cells as the calamine reader's are
/// (consecutive cells of one row; empty cells without a formula dropped).
pub struct Rows<'c, R> {
    pub cells: Cells<'c, R>,
    pending: Option<((u32, u32), DataRef<'c>, bool)>,
    done: bool,
}

impl<'c, R> Rows<'c, R> {
    pub fn new(cells: Cells<'c, R>) -> Self {
        Rows {
            cells,
            pending: None,
            done: false,
        }
    }
}

impl<'c, R: Read> SheetRows<'c> for Rows<'c, R> {
    fn next_row(&mut self, out: &mut Vec<SheetCell<'c>>) -> Result<Option<u32>, String> {
        out.clear();
        let mut row = None;
        loop {
            let next = match self.pending.take() {
                Some(p) => Some(p),
                None if self.done => None,
                None => self.cells.next_cell().map_err(|_| "declined".to_string())?,
            };
            let Some(((r, column), value, formula)) = next else {
                self.done = true;
                return Ok(row);
            };
            match row {
                None => row = Some(r),
                Some(current) if current != r => {
                    self.pending = Some(((r, column), value, formula));
                    return Ok(row);
                }
                Some(_) => {}
            }
            if formula || value != DataRef::Empty {
                out.push(SheetCell {
                    column,
                    value,
                    formula,
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_as_excel_writes_them() {
        for (raw, v) in [
            ("0", 0.0),
            ("-2", -2.0),
            ("0.050100000000000006", 0.050100000000000006),
            ("1E-3", 1e-3),
            ("1.5e+300", 1.5e300),
            (".5", 0.5),
            ("5.", 5.0),
        ] {
            assert_eq!(number(raw.as_bytes()), Some(v), "{raw}");
        }
        for raw in ["", "-", "+1", "1e", "inf", "NaN", "0x10", "1,5", "1 2", "."] {
            assert_eq!(number(raw.as_bytes()), None, "{raw}");
        }
    }

    #[test]
    fn references_within_the_grid() {
        assert_eq!(reference(b"A1").unwrap(), (0, Some(0)));
        assert_eq!(reference(b"d7").unwrap(), (6, Some(3)));
        assert_eq!(reference(b"XFD1048576").unwrap(), (1_048_575, Some(16_383)));
        assert_eq!(reference(b"12").unwrap(), (11, None));
        for bad in ["A0", "XFE1", "A1048577", "A", "1A", "A-1", ""] {
            assert!(reference(bad.as_bytes()).is_err(), "{bad}");
        }
    }
}
