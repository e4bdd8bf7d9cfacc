//! A worksheet part's cells, streamed (ECMA-376 Part 1 §18.3.1.99
//! `worksheet`, §18.3.1.80 `sheetData`, §18.3.1.73 `row`, §18.3.1.4 `c`
//! with its `r` reference, `s` style and `t` type, §18.18.11
//! ST_CellType; the value in `v`, §18.3.1.96, or an inline string `is`,
//! §18.3.1.53; a formula `f`, §18.3.1.40). Each cell reads as calamine's
//! `XlsxCellReader` reads it (position, value and type), rows grouped as
//! the calamine reader's cells are: the differential tests hold the two
//! side by side on every test workbook.

use super::super::{SheetCell, SheetCells};
use super::Decline;
use super::chunks::Chunks;
use super::strings::{SharedStrings, StringRef, rich_text};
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
    /// The longest region of a sheet part held at once ([`Chunks::with_limit`]).
    pub region_limit: usize,
    /// Used cells a sheet may hold (`--max-sheet-cells`).
    pub max_cells: u64,
}

/// A cell that cannot be read as it stands: reported at the cell, never
/// read as something else (calamine reads shared string 0 for an index it
/// cannot parse, and a default format for a style past the table).
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// A `t` that is no type of §18.18.11.
    UnknownType(UnknownType),
    /// A `t="s"` cell whose `v` is no index of the shared string table.
    NoSharedString {
        at: (u32, u32),
        raw: String,
        count: usize,
    },
    /// The shared string the cell refers to is longer than the cell limit.
    LongSharedString {
        at: (u32, u32),
        index: usize,
        len: u64,
    },
    /// An `s` that is no index of the workbook's cell formats (`cellXfs`).
    NoStyle {
        at: (u32, u32),
        raw: String,
        count: usize,
    },
    /// A cell reference past the sheet grid (1,048,576 rows, 16,384 columns).
    OffGrid { raw: String },
    /// A cell (`at`, when its reference was read) or a row whose XML is
    /// longer than the region limit: a cell text bomb.
    Overlong { at: Option<(u32, u32)>, row: u32 },
    /// More used cells than `--max-sheet-cells`.
    TooManyCells { at: (u32, u32) },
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
    /// Set when a cell cannot be read (the scan then stops).
    pub problem: Option<Problem>,
    /// Cells read so far.
    count: u64,
}

/// One cell: 0-based position, value, and whether it has a formula.
pub type Cell<'c> = ((u32, u32), DataRef<'c>, bool);

impl<'c, R: Read> Cells<'c, R> {
    pub fn new(part: R, ctx: &'c Context<'c>) -> Self {
        Cells {
            chunks: Chunks::new(part, b"</row>").with_limit(ctx.region_limit),
            len: 0,
            pos: 0,
            state: State::Prelude,
            row_index: 0,
            col_index: 0,
            ctx,
            problem: None,
            count: 0,
        }
    }

    /// Count a cell against `--max-sheet-cells`.
    #[inline]
    fn counted(&mut self, cell: Cell<'c>) -> Result<Option<Cell<'c>>, Decline> {
        self.count += 1;
        if self.count > self.ctx.max_cells {
            self.problem = Some(Problem::TooManyCells { at: cell.0 });
            return Err(Decline);
        }
        Ok(Some(cell))
    }

    /// The region could not hold the next element: name the cell it is in.
    #[cold]
    fn overlong(&mut self) -> Decline {
        let partial = self.chunks.partial();
        let at = memchr::memmem::rfind(partial, b"<c ").and_then(|i| {
            let tag = &partial[i + 3..partial.len().min(i + 200)];
            let r = memchr::memmem::find(tag, b"r=\"")?;
            let value = &tag[r + 3..];
            let q = memchr::memchr(b'"', value)?;
            match reference(&value[..q]) {
                Ok((row, Some(col))) => Some((row, col)),
                _ => None,
            }
        });
        self.problem = Some(Problem::Overlong {
            at,
            row: at.map_or(self.row_index, |a| a.0),
        });
        Decline
    }

    /// The next cell in document order, `None` at `</sheetData>`: a plain
    /// cell ([`plain_cell`]) right here, anything else by [`Self::scan`].
    #[inline]
    pub fn next_cell(&mut self) -> Result<Option<Cell<'c>>, Decline> {
        if self.state == State::Data && self.pos < self.len {
            let rest = &self.chunks.region()[self.pos..];
            if rest.starts_with(b"<c ")
                && let Some(c) = plain_cell(rest)
            {
                let here = (self.row_index, self.col_index);
                let cell = plain(&c, here, self.ctx, &mut self.problem)?;
                self.pos += c.len;
                self.col_index = cell.0.1 + 1;
                return self.counted(cell);
            }
        }
        self.scan()
    }

    /// The next cell, read by the general scanner (rows, the prelude,
    /// cells of any shape).
    #[inline(never)]
    fn scan(&mut self) -> Result<Option<Cell<'c>>, Decline> {
        if self.state == State::After {
            return Ok(None);
        }
        loop {
            if self.pos >= self.len {
                let read = self.chunks.next_region().map(|r| r.is_some());
                match read {
                    Ok(true) => {}
                    Ok(false) => return Err(Decline), // truncated: no `</sheetData>`
                    Err(_) if self.chunks.overlong => return Err(self.overlong()),
                    Err(d) => return Err(d),
                }
                self.len = self.chunks.region().len();
                self.pos = 0;
            }
            let xml = self.chunks.region();
            if self.state == State::Data {
                // The shapes Excel, LibreOffice and rust_xlsxwriter write for
                // nearly every cell, read without the general tag scanner.
                let rest = &xml[self.pos..];
                if rest.starts_with(b"</row>") {
                    self.pos += 6;
                    self.row_index += 1;
                    self.col_index = 0;
                    continue;
                }
                if rest.starts_with(b"<row ")
                    && let Some((row, len)) = plain_row(rest)
                {
                    self.pos += len;
                    self.row_index = row;
                    continue;
                }
                if rest.starts_with(b"<c ")
                    && let Some(c) = plain_cell(rest)
                {
                    let here = (self.row_index, self.col_index);
                    let cell = plain(&c, here, self.ctx, &mut self.problem)?;
                    self.pos += c.len;
                    self.col_index = cell.0.1 + 1;
                    return self.counted(cell);
                }
            }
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
                        self.row_index = on_grid(r, &mut self.problem)?.0;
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
                    let cell = cell(xml, &mut self.pos, &t, here, self.ctx, &mut self.problem)?;
                    self.col_index = cell.0.1 + 1;
                    return self.counted(cell);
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

/// Check the references of every cell of a worksheet part that calamine
/// would resolve on its own when it reads the workbook instead of
/// [`Cells`]: a shared-string index calamine cannot parse reads as string 0
/// there, and a style past the table as the default format. `Ok(None)`:
/// every reference resolves; `Ok(Some)`: the first that does not; `Err`:
/// XML this scanner does not read (calamine then reads it as it is).
pub fn audit<R: Read>(part: R, ctx: &Context) -> Result<Option<Problem>, Decline> {
    audit_tags(part, ctx).or_else(|unchecked| if unchecked { Err(Decline) } else { Ok(None) })
}

/// [`audit`]; `Err(true)`: XML it cannot check (`<!`: a DOCTYPE or CDATA, or
/// an element longer than a region), `Err(false)`: a malformed or broken
/// part, which calamine refuses on its own.
fn audit_tags<R: Read>(part: R, ctx: &Context) -> Result<Option<Problem>, bool> {
    let mut chunks = Chunks::new(part, b"</row>").with_limit(ctx.region_limit);
    let mut problem = None;
    // The current cell: its position (when it has `r`) and whether it is
    // a shared-string cell.
    let mut cell: Option<((u32, u32), bool)> = None;
    let mut count = 0u64;
    loop {
        let read = chunks.next_region().map(|r| r.is_some());
        match read {
            Ok(true) => {}
            Ok(false) => break,
            Err(_) => return Err(chunks.overlong),
        }
        let xml = chunks.region();
        let mut pos = 0;
        let bang = |pos: usize| {
            memchr::memchr(b'<', &xml[pos.min(xml.len())..]).is_some_and(|lt| {
                xml.get(pos + lt + 1) == Some(&b'!') && xml.get(pos + lt + 2) != Some(&b'-')
            })
        };
        loop {
            let at_tag = pos;
            let t = match next_tag(xml, &mut pos) {
                Ok(Some(t)) => t,
                Ok(None) => break,
                Err(_) => return Err(bang(at_tag)),
            };
            match (t.local, t.end) {
                (b"c", false) => {
                    let (mut r, mut st, mut typ) = (None, None, None);
                    let mut attrs = xml::Attrs { rest: t.attrs };
                    while let Some((k, v)) = attrs.next_attr().map_err(|_| false)? {
                        match k {
                            b"r" => r = Some(v),
                            b"s" => st = Some(v),
                            b"t" => typ = Some(v),
                            _ => {}
                        }
                    }
                    let at = match r {
                        Some(r) => match on_grid(r, &mut problem) {
                            Ok((row, Some(col))) => (row, col),
                            _ => return Ok(problem),
                        },
                        None => (u32::MAX, u32::MAX),
                    };
                    count += 1;
                    if count > ctx.max_cells {
                        return Ok(Some(Problem::TooManyCells { at }));
                    }
                    if check_style(st, at, ctx, &mut problem).is_err() {
                        return Ok(problem);
                    }
                    cell = (!t.empty).then_some((at, typ == Some(b"s")));
                }
                (b"c", true) => cell = None,
                (b"v", false) if !t.empty => {
                    let at_text = pos;
                    let raw =
                        xml::text_until_end(xml, &mut pos, b"v").map_err(|_| bang(at_text))?;
                    if let Some((at, true)) = cell
                        && !raw.is_empty()
                    {
                        let why = match index(raw.trim_ascii()).map(|i| (i, ctx.strings.get(i))) {
                            None | Some((_, Err(StringRef::Missing))) => Unread::NoSharedString,
                            Some((i, Err(StringRef::Long(len)))) => {
                                Unread::LongSharedString(i, len)
                            }
                            Some((_, Ok(_))) => continue,
                        };
                        report(why, at, Some(b"s"), raw, ctx, &mut problem);
                        return Ok(problem);
                    }
                }
                _ => {}
            }
        }
    }
    Ok(None)
}

/// Read the `c` element whose start tag `t` ends at `*pos`.
/// `here`: its position when it has no `r`.
fn cell<'c>(
    xml: &[u8],
    pos: &mut usize,
    t: &Tag,
    here: (u32, u32),
    ctx: &'c Context<'c>,
    problem: &mut Option<Problem>,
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
        Some(r) => match on_grid(r, problem)? {
            (row, Some(col)) => (row, col),
            (_, None) => return Err(Decline),
        },
        None => here,
    };
    check_style(s, at, ctx, problem)?;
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
                            Ok(v) => v,
                            Err(why) => return Err(report(why, at, typ, raw, ctx, problem)),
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

/// A plain cell's position and value; the cell's type and format
/// decide the value as in [`read_v`], which the usual two (a shared
/// string, an unformatted number) skip.
#[inline]
fn plain<'c>(
    c: &PlainCell,
    here: (u32, u32),
    ctx: &'c Context<'c>,
    problem: &mut Option<Problem>,
) -> Result<Cell<'c>, Decline> {
    let at = match c.r {
        Some(r) => match on_grid(r, problem)? {
            (row, Some(col)) => (row, col),
            (_, None) => return Err(Decline),
        },
        None => here,
    };
    check_style(c.s, at, ctx, problem)?;
    let value = match (c.v, c.t) {
        (None, _) | (Some(_), Some(b"inlineStr" | b"is")) => DataRef::Empty,
        (Some(raw), None | Some(b"n")) if c.s.is_none() && !raw.is_empty() => {
            DataRef::Float(number(raw.trim_ascii()).ok_or(Decline)?)
        }
        (Some(raw), _) => match read_v(raw, c.s, c.t, ctx)? {
            Ok(v) => v,
            Err(why) => return Err(report(why, at, c.t, raw, ctx, problem)),
        },
    };
    Ok((at, value, false))
}

/// Why a `v` could not be read as a value.
enum Unread {
    UnknownType,
    NoSharedString,
    LongSharedString(usize, u64),
}

/// Record why the cell at `at` cannot be read, and stop the scan.
#[cold]
fn report(
    why: Unread,
    at: (u32, u32),
    typ: Option<&[u8]>,
    raw: &[u8],
    ctx: &Context,
    problem: &mut Option<Problem>,
) -> Decline {
    *problem = Some(match why {
        Unread::UnknownType => Problem::UnknownType(unknown(at, typ, raw)),
        Unread::NoSharedString => Problem::NoSharedString {
            at,
            raw: String::from_utf8_lossy(raw).into(),
            count: ctx.strings.count(),
        },
        Unread::LongSharedString(index, len) => Problem::LongSharedString { at, index, len },
    });
    Decline
}

/// A cell's `s` must name one of the workbook's cell formats (`cellXfs`,
/// §18.8.10); format 0, the default, always exists.
#[inline]
fn check_style(
    s: Option<&[u8]>,
    at: (u32, u32),
    ctx: &Context,
    problem: &mut Option<Problem>,
) -> Result<(), Decline> {
    let Some(raw) = s else { return Ok(()) };
    match index(raw.trim_ascii()) {
        Some(i) if i == 0 || i < ctx.kinds.len() => Ok(()),
        _ => {
            *problem = Some(Problem::NoStyle {
                at,
                raw: String::from_utf8_lossy(raw).into(),
                count: ctx.kinds.len(),
            });
            Err(Decline)
        }
    }
}

/// [`reference`], with a reference past the sheet grid reported (a
/// malformed one is declined: calamine says what is wrong with it).
#[inline]
fn on_grid(raw: &[u8], problem: &mut Option<Problem>) -> Result<(u32, Option<u32>), Decline> {
    reference(raw).inspect_err(|_| {
        if is_off_grid(raw) {
            *problem = Some(Problem::OffGrid {
                raw: String::from_utf8_lossy(raw).into(),
            });
        }
    })
}

/// A well-formed A1 reference (letters then digits) past 1,048,576 rows or
/// 16,384 columns.
fn is_off_grid(raw: &[u8]) -> bool {
    let letters = raw.iter().take_while(|b| b.is_ascii_alphabetic()).count();
    let digits = &raw[letters..];
    if digits.is_empty() || !digits.iter().all(u8::is_ascii_digit) {
        return false;
    }
    let col = raw[..letters].iter().fold(0u64, |n, b| {
        n.saturating_mul(26)
            .saturating_add(u64::from(b.to_ascii_uppercase() - b'A') + 1)
    });
    let row = digits.iter().fold(0u64, |n, b| {
        n.saturating_mul(10).saturating_add(u64::from(b - b'0'))
    });
    row > 1_048_576 || col > 16_384
}

fn unknown(at: (u32, u32), typ: Option<&[u8]>, raw: &[u8]) -> UnknownType {
    UnknownType {
        row: at.0,
        column: at.1,
        typ: String::from_utf8_lossy(typ.unwrap_or_default()).into(),
        value: String::from_utf8_lossy(raw).into(),
    }
}

/// A cell in its plain shape: `<c` attributes (double-quoted, single
/// spaces) then `/>`, or `><v>…</v></c>`.
struct PlainCell<'a> {
    /// Bytes from `<c` to the end of the element.
    len: usize,
    r: Option<&'a [u8]>,
    s: Option<&'a [u8]>,
    t: Option<&'a [u8]>,
    /// The raw text of `v` (`None`: no `v`).
    v: Option<&'a [u8]>,
}

/// `xml` at `<c `: the cell if it has the plain shape (`None`: read it with
/// the general scanner, which reads every shape the same way). Only `r`,
/// `s` and `t` attributes, double-quoted and one space apart, are plain.
#[inline]
fn plain_cell(xml: &[u8]) -> Option<PlainCell<'_>> {
    let mut c = PlainCell {
        len: 0,
        r: None,
        s: None,
        t: None,
        v: None,
    };
    let mut i = 3;
    loop {
        match *xml.get(i)? {
            key @ (b'r' | b's' | b't') if xml.get(i + 1..i + 3) == Some(b"=\"") => {
                let start = i + 3;
                let mut j = start;
                while *xml.get(j)? != b'"' {
                    j += 1;
                }
                let value = Some(&xml[start..j]);
                match key {
                    b'r' => c.r = value,
                    b's' => c.s = value,
                    _ => c.t = value,
                }
                i = j + 1;
                match *xml.get(i)? {
                    b' ' => i += 1,
                    b'>' | b'/' => {}
                    _ => return None,
                }
            }
            b'>' => {
                i += 1;
                break;
            }
            b'/' if xml.get(i + 1) == Some(&b'>') => {
                c.len = i + 2;
                return Some(c);
            }
            _ => return None,
        }
    }
    if xml.get(i..i + 3) != Some(b"<v>") {
        return None;
    }
    let start = i + 3;
    let mut lt = start;
    while *xml.get(lt)? != b'<' {
        lt += 1;
    }
    if xml.get(lt..lt + 8) != Some(b"</v></c>") {
        return None;
    }
    c.v = Some(&xml[start..lt]);
    c.len = lt + 8;
    Some(c)
}

/// `xml` at `<row `: its `r` (0-based) and length, for a start tag with `r`
/// first and no `>` inside quotes (`None`: the general scanner reads it).
#[inline]
fn plain_row(xml: &[u8]) -> Option<(u32, usize)> {
    if xml.get(5..8) != Some(b"r=\"") {
        return None;
    }
    let mut row = 0u32;
    let mut i = 8;
    while let b @ b'0'..=b'9' = *xml.get(i)? {
        row = row.checked_mul(10)?.checked_add(u32::from(b - b'0'))?;
        i += 1;
    }
    if xml[i] != b'"' || i == 8 || row == 0 || row > 1_048_576 {
        return None;
    }
    // `i` is at the closing quote of `r`: the tag ends at the first `>`
    // after it, unless that `>` is inside a later attribute's quotes.
    let gt = i + memchr::memchr(b'>', &xml[i..])?;
    let quotes = xml[i..gt].iter().filter(|&&b| b == b'"').count();
    if quotes % 2 != 1 || xml[gt - 1] == b'/' {
        return None;
    }
    Some((row - 1, gt + 1))
}

/// A `v` value by the cell's type; `None`: the type is unknown.
#[inline]
fn read_v<'c>(
    raw: &[u8],
    style: Option<&[u8]>,
    typ: Option<&[u8]>,
    ctx: &Context<'c>,
) -> Result<Result<DataRef<'c>, Unread>, Decline> {
    let text = |raw: &[u8]| -> Result<String, Decline> {
        let mut s = String::new();
        xml::decode(raw, &mut s)?;
        Ok(s)
    };
    Ok(Ok(match typ {
        Some(b"s") => {
            if raw.is_empty() {
                return Ok(Ok(DataRef::Empty));
            }
            let Some(i) = index(raw.trim_ascii()) else {
                return Ok(Err(Unread::NoSharedString));
            };
            match ctx.strings.get(i) {
                Ok(s) => DataRef::SharedString(s),
                Err(StringRef::Missing) => return Ok(Err(Unread::NoSharedString)),
                Err(StringRef::Long(len)) => return Ok(Err(Unread::LongSharedString(i, len))),
            }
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
                return Ok(Ok(DataRef::Empty));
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
        Some(_) => return Ok(Err(Unread::UnknownType)),
    }))
}

/// A non-negative decimal integer.
#[inline]
fn index(raw: &[u8]) -> Option<usize> {
    if raw.is_empty() || raw.len() > 18 || !raw.iter().all(u8::is_ascii_digit) {
        return None;
    }
    Some(raw.iter().fold(0, |n, &d| n * 10 + usize::from(d - b'0')))
}

/// A number as Excel writes one (`-1.5E-3`): optional minus, digits with an
/// optional fraction, optional exponent. Anything else (`+1`, `inf`, hex) is
/// declined rather than risk reading it unlike calamine's parser.
#[inline]
fn number(raw: &[u8]) -> Option<f64> {
    // A small whole number (the commonest cell) is exact as f64: skip the
    // general parser.
    if !raw.is_empty() && raw.len() <= 15 && raw.iter().all(u8::is_ascii_digit) {
        return Some(raw.iter().fold(0u64, |n, &d| n * 10 + u64::from(d - b'0')) as f64);
    }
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
#[inline]
fn reference(raw: &[u8]) -> Result<(u32, Option<u32>), Decline> {
    let (mut col, mut row, mut i) = (0u32, 0u32, 0);
    while i < raw.len() && raw[i].is_ascii_alphabetic() {
        col = col * 26 + u32::from(raw[i].to_ascii_uppercase() - b'A') + 1;
        i += 1;
    }
    let digits = raw.len() - i;
    if i > 3 || digits == 0 || digits > 7 {
        return Err(Decline);
    }
    for &b in &raw[i..] {
        if !b.is_ascii_digit() {
            return Err(Decline);
        }
        row = row * 10 + u32::from(b - b'0');
    }
    if row == 0 || row > 1_048_576 || col > 16_384 {
        return Err(Decline);
    }
    Ok((row - 1, col.checked_sub(1)))
}

/// The cells as the rows' source: [`super::super::Grouped`] makes them rows
/// exactly as it does calamine's (a decline ends the reading as an error).
impl<'c, R: Read> SheetCells<'c> for Cells<'c, R> {
    fn next_cell(&mut self) -> Result<Option<(u32, SheetCell<'c>)>, String> {
        let cell = Cells::next_cell(self).map_err(|_| "declined".to_string())?;
        Ok(cell.map(|((row, column), value, formula)| {
            (
                row,
                SheetCell {
                    column,
                    value,
                    formula,
                },
            )
        }))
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
            ("007", 7.0),
            ("999999999999999", 999_999_999_999_999.0),
            ("9007199254740993", 9_007_199_254_740_992.0),
            ("0.050100000000000006", 0.050100000000000006),
            ("1E-3", 1e-3),
            ("1.5e+300", 1.5e300),
            (".5", 0.5),
            ("5.", 5.0),
        ] {
            assert_eq!(number(raw.as_bytes()), Some(v), "{raw}");
            assert_eq!(number(raw.as_bytes()), raw.parse().ok(), "{raw}");
        }
        assert!(number(b"-0").unwrap().is_sign_negative());
        for raw in ["", "-", "+1", "1e", "inf", "NaN", "0x10", "1,5", "1 2", "."] {
            assert_eq!(number(raw.as_bytes()), None, "{raw}");
        }
    }

    #[test]
    fn plain_cells_and_rows() {
        let c = plain_cell(b"<c r=\"B2\" s=\"1\" t=\"s\"><v>4</v></c><c").unwrap();
        assert_eq!(
            (c.r, c.s, c.t, c.v),
            (
                Some(&b"B2"[..]),
                Some(&b"1"[..]),
                Some(&b"s"[..]),
                Some(&b"4"[..])
            )
        );
        assert_eq!(c.len, 34);
        let c = plain_cell(b"<c r=\"B2\" s=\"1\"/>").unwrap();
        assert_eq!((c.v, c.len), (None, 17));
        for other in [
            &b"<c r=\"B2\" cm=\"1\"><v>4</v></c>"[..],
            b"<c r=\"B2\"><f>1</f><v>4</v></c>",
            b"<c r='B2'><v>4</v></c>",
            b"<c r=\"B2\"><v>4</v> </c>",
            b"<c r=\"B2\"><v>4",
        ] {
            assert!(
                plain_cell(other).is_none(),
                "{}",
                String::from_utf8_lossy(other)
            );
        }
        assert_eq!(plain_row(b"<row r=\"12\" spans=\"1:4\"><c"), Some((11, 24)));
        assert_eq!(plain_row(b"<row r=\"12\" x=\">\">"), None);
        assert_eq!(plain_row(b"<row r=\"12\"/>"), None);
        assert_eq!(plain_row(b"<row spans=\"1:4\" r=\"12\">"), None);
        assert_eq!(plain_row(b"<row r=\"0\">"), None);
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
