//! The used cells of an .ods sheet, streamed from `content.xml` in sheet
//! order: a sheet costs the cells it uses, never its bounding grid (a cell
//! at row 1,000,000, after one repeated empty row, is a few bytes of XML
//! and a few bytes here).
//!
//! A cell's value follows its `office:value-type` (OpenDocument 1.3 Part 3
//! §19.385): `float`, `percentage` and `currency` read `office:value`
//! (§19.377), `date` and `time` their `office:date-value` and
//! `office:time-value`, `boolean` its `office:boolean-value` (`true`,
//! `false`, or XML Schema's `1` and `0`), `string` its `office:string-value`
//! or else its paragraphs (§5.1.3 `text:p`, with `text:s` spaces, §6.1.3,
//! `text:tab` and `text:line-break`; annotations are not content), and an
//! error cell (`office:value-type="error"`, or LibreOffice's
//! `calcext:value-type="error"`) its text. A value attribute that is
//! missing or does not parse is an error at its cell, never a blank or a
//! `false`. Repeated rows and columns (`table:number-rows-repeated`,
//! `…-columns-repeated`) repeat their cells; [`super::bounds`] has bounded
//! their total before this reads them.

use super::super::SheetCell;
use super::super::xlsx::chunks::Chunks;
use super::super::xlsx::xml::{self, Tag};
use calamine::{CellErrorType, DataRef};
use std::io::Read;

/// Why a sheet's cells stopped (the reader says where in `problem`).
pub enum Problem {
    /// A cell whose value cannot be read as it stands (0-based row and
    /// column, the message).
    Cell((u32, u32), String),
    /// Cell text past the cell limit.
    Long((u32, u32)),
    /// XML the reader does not read.
    Declined,
    /// The part could not be read to its end (a read error, an inflate
    /// limit: in the chunks' error).
    Read,
}

/// One used cell of the current row element.
struct Cell {
    column: u32,
    repeats: u32,
    /// Owned: the row's cells are given once per repeat.
    value: DataRef<'static>,
    formula: bool,
}

/// The rows of the current row element still to give.
struct Replay {
    row: u32,
    rows_left: u64,
    /// The next cell, and the next of its column repeats.
    cell: usize,
    repeat: u32,
}

/// A streamed `content.xml`, positioned between sheets or inside one.
pub struct Content<R> {
    chunks: Chunks<R>,
    /// Position in the current region.
    pos: usize,
    /// A region has been read.
    started: bool,
    /// Inside the sheet being read; its next row element's 0-based row.
    in_table: bool,
    row: u64,
    cells: Vec<Cell>,
    replay: Option<Replay>,
    max_cell_bytes: usize,
    /// Why the last call failed.
    pub problem: Option<Problem>,
    /// The first `percentage` cell of each column (0-based column → row
    /// and value), for the `[%]` column check.
    pub percent: std::collections::BTreeMap<u32, (u32, f64)>,
    /// Keep the formula text of the cell at this position (0-based), for
    /// the error about a formula without its value.
    pub formula_at: Option<((u32, u32), Option<String>)>,
}

impl<R: Read> Content<R> {
    pub fn new(chunks: Chunks<R>, max_cell_bytes: usize) -> Self {
        Content {
            chunks,
            pos: 0,
            started: false,
            in_table: false,
            row: 0,
            cells: Vec::new(),
            replay: None,
            max_cell_bytes,
            problem: None,
            percent: Default::default(),
            formula_at: None,
        }
    }

    /// The next tag of the part (text between tags is skipped), reading
    /// region after region; `Ok(None)` at its end. Gives the offset just
    /// past the tag too.
    fn next_tag(&mut self) -> Result<Option<(Tag<'_>, usize)>, Problem> {
        // Where the tag's slices lie in the region: the region is borrowed
        // again to return them, once no more region needs reading.
        let (local, attrs, end, empty, after) = loop {
            if self.started {
                let region = self.chunks.region();
                let mut pos = self.pos;
                if let Some(t) = xml::next_tag(region, &mut pos).map_err(|_| Problem::Declined)? {
                    let base = region.as_ptr() as usize;
                    let at = |s: &[u8]| {
                        (s.as_ptr() as usize).wrapping_sub(base)
                            ..(s.as_ptr() as usize).wrapping_sub(base) + s.len()
                    };
                    let attrs = if t.attrs.is_empty() {
                        0..0
                    } else {
                        at(t.attrs)
                    };
                    break (at(t.local), attrs, t.end, t.empty, pos);
                }
            }
            match self.chunks.next_region().map(|r| r.is_some()) {
                Ok(true) => {
                    self.started = true;
                    self.pos = 0;
                }
                Ok(false) => return Ok(None),
                Err(_) if self.chunks.overlong || self.chunks.error.is_some() => {
                    return Err(Problem::Read);
                }
                Err(_) => return Err(Problem::Declined),
            }
        };
        self.pos = after;
        let region = self.chunks.region();
        let tag = Tag {
            local: &region[local],
            attrs: &region[attrs],
            end,
            empty,
        };
        Ok(Some((tag, after)))
    }

    /// Why reading the part failed, after [`Problem::Read`] (`None`: a row
    /// longer than the region limit).
    pub fn read_error(&mut self) -> Option<std::io::Error> {
        self.chunks.error.take()
    }

    /// Move to the start of sheet `name` (ahead in the part); false when no
    /// sheet of that name follows.
    pub fn seek_table(&mut self, name: &str) -> Result<bool, Problem> {
        self.in_table = false;
        self.replay = None;
        self.cells.clear();
        while let Some((t, _)) = self.next_tag()? {
            if t.local != b"table" || t.end {
                continue;
            }
            let mut found = String::new();
            if let Some(v) = xml::attr(t.attrs, b"table:name").map_err(|_| Problem::Declined)? {
                xml::decode(v, &mut found).map_err(|_| Problem::Declined)?;
            } else {
                continue;
            }
            if found == name {
                self.in_table = !t.empty;
                self.row = 0;
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// The next used cell of the sheet, with its 0-based row; `None` after
    /// the sheet's last.
    pub fn next_cell(&mut self) -> Result<Option<(u32, SheetCell<'static>)>, Problem> {
        loop {
            if let Some(r) = &mut self.replay {
                let c = &self.cells[r.cell];
                let out = (
                    r.row,
                    SheetCell {
                        column: c.column + r.repeat,
                        value: c.value.clone(),
                        formula: c.formula,
                    },
                );
                r.repeat += 1;
                if r.repeat == c.repeats {
                    r.repeat = 0;
                    r.cell += 1;
                    if r.cell == self.cells.len() {
                        r.cell = 0;
                        r.rows_left -= 1;
                        r.row += 1;
                        if r.rows_left == 0 {
                            self.replay = None;
                        }
                    }
                }
                return Ok(Some(out));
            }
            if !self.in_table || !self.next_row()? {
                return Ok(None);
            }
        }
    }

    /// Read the next row element of the sheet into `cells` (and set the
    /// replay of its rows when it has used cells); false at the sheet's end.
    fn next_row(&mut self) -> Result<bool, Problem> {
        loop {
            let Some((t, _)) = self.next_tag()? else {
                return Err(Problem::Declined); // the part ends inside a sheet
            };
            match (t.local, t.end) {
                (b"table", true) => {
                    self.in_table = false;
                    return Ok(false);
                }
                (b"table", false) => return Err(Problem::Declined),
                (b"table-row", false) => {
                    let repeats = count(t.attrs, b"table:number-rows-repeated")?;
                    let empty = t.empty;
                    let row = self.row;
                    self.row = self.row.saturating_add(repeats);
                    if empty {
                        continue;
                    }
                    self.read_row(row)?;
                    if !self.cells.is_empty() {
                        // bounds: a used cell lies within the sheet grid.
                        let row = u32::try_from(row).map_err(|_| Problem::Declined)?;
                        self.replay = Some(Replay {
                            row,
                            rows_left: repeats,
                            cell: 0,
                            repeat: 0,
                        });
                        return Ok(true);
                    }
                }
                _ => {}
            }
        }
    }

    /// The cells of one row element (its start tag read), to its end tag.
    fn read_row(&mut self, row: u64) -> Result<(), Problem> {
        self.cells.clear();
        let row32 = u32::try_from(row).unwrap_or(u32::MAX);
        let mut column: u64 = 0;
        loop {
            let Some((t, after)) = self.next_tag()? else {
                return Err(Problem::Declined);
            };
            match (t.local, t.end) {
                (b"table-row", true) => return Ok(()),
                (b"table-cell" | b"covered-table-cell", false) => {
                    let repeats = count(t.attrs, b"table:number-columns-repeated")?;
                    let at = (row32, u32::try_from(column).unwrap_or(u32::MAX));
                    let attrs = CellAttrs::of(t.attrs)?;
                    let empty = t.empty;
                    let text = if empty {
                        None
                    } else {
                        let mut text = attrs.needs_text().then(String::new);
                        self.cell_content(after, text.as_mut(), at)?;
                        text
                    };
                    let value = attrs.value(text, at)?;
                    let formula = attrs.formula.is_some();
                    if let Some((want, slot)) = &mut self.formula_at
                        && *want == at
                    {
                        *slot = attrs.formula.clone();
                    }
                    if value != DataRef::Empty || formula {
                        let c32 = u32::try_from(column).map_err(|_| Problem::Declined)?;
                        let reps = u32::try_from(repeats).map_err(|_| Problem::Declined)?;
                        if attrs.kind == Some(Kind::Percentage)
                            && let DataRef::Float(v) = value
                        {
                            self.percent.entry(c32).or_insert((row32, v));
                        }
                        self.cells.push(Cell {
                            column: c32,
                            repeats: reps,
                            value,
                            formula,
                        });
                    }
                    column = column.saturating_add(repeats);
                }
                _ => {}
            }
        }
    }

    /// Read a cell's content to its end tag, collecting its paragraphs'
    /// text into `text` when given. `from`: the offset just past the
    /// cell's start tag in the current region.
    fn cell_content(
        &mut self,
        from: usize,
        mut text: Option<&mut String>,
        at: (u32, u32),
    ) -> Result<(), Problem> {
        let max = self.max_cell_bytes;
        // The whole row is in the region (regions end after a row's end
        // tag), so the cell is too.
        let region = self.chunks.region();
        let mut pos = from;
        let (mut paragraph, mut annotation, mut first) = (0u32, 0u32, true);
        loop {
            let lt = match memchr::memchr(b'<', &region[pos..]) {
                Some(i) => pos + i,
                None => return Err(Problem::Declined),
            };
            if let Some(out) = text.as_deref_mut()
                && paragraph > 0
                && annotation == 0
            {
                xml::decode(&region[pos..lt], out).map_err(|_| Problem::Declined)?;
            }
            // Comments and processing instructions inside text.
            if region[lt..].starts_with(b"<!--") || region[lt..].starts_with(b"<?") {
                let close: &[u8] = if region[lt + 1] == b'!' {
                    b"-->"
                } else {
                    b"?>"
                };
                pos = lt
                    + memchr::memmem::find(&region[lt..], close).ok_or(Problem::Declined)?
                    + close.len();
                continue;
            }
            pos = lt;
            let t = xml::next_tag(region, &mut pos)
                .map_err(|_| Problem::Declined)?
                .ok_or(Problem::Declined)?;
            match (t.local, t.end) {
                (b"table-cell" | b"covered-table-cell", true) if annotation == 0 => {
                    self.pos = pos;
                    return Ok(());
                }
                (b"annotation", false) if !t.empty => annotation += 1,
                (b"annotation", true) => annotation = annotation.saturating_sub(1),
                _ if annotation > 0 => {}
                (b"p" | b"h", false) => {
                    if let Some(out) = text.as_deref_mut()
                        && !std::mem::take(&mut first)
                    {
                        out.push('\n');
                    }
                    if !t.empty {
                        paragraph += 1;
                    }
                }
                (b"p" | b"h", true) => paragraph = paragraph.saturating_sub(1),
                (b"s", false) if paragraph > 0 => {
                    let n = count(t.attrs, b"text:c")?;
                    if let Some(out) = text.as_deref_mut() {
                        if (out.len() as u64).saturating_add(n) > max as u64 {
                            return Err(Problem::Long(at));
                        }
                        out.extend(std::iter::repeat_n(' ', n as usize));
                    }
                }
                (b"tab", false) if paragraph > 0 => push(&mut text, '\t'),
                (b"line-break", false) if paragraph > 0 => push(&mut text, '\n'),
                _ => {}
            }
            if text.as_deref().is_some_and(|t| t.len() > max) {
                return Err(Problem::Long(at));
            }
        }
    }
}

fn push(text: &mut Option<&mut String>, c: char) {
    if let Some(out) = text.as_deref_mut() {
        out.push(c);
    }
}

/// A repeat count (absent: 1; zero reads as 1, as LibreOffice does).
fn count(attrs: &[u8], key: &[u8]) -> Result<u64, Problem> {
    match xml::attr(attrs, key).map_err(|_| Problem::Declined)? {
        None => Ok(1),
        Some(v) => std::str::from_utf8(v)
            .ok()
            .and_then(|v| v.trim().parse::<u64>().ok())
            .map(|n| n.max(1))
            .ok_or(Problem::Declined),
    }
}

/// `office:value-type` (§19.385).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Float,
    Percentage,
    Currency,
    Date,
    Time,
    Boolean,
    String,
    /// Excel's error cells.
    Error,
    Void,
}

/// The attributes of a cell that give its value.
struct CellAttrs {
    kind: Option<Kind>,
    /// The raw value-type, for the error about an unknown one.
    kind_text: String,
    value: Option<String>,
    date: Option<String>,
    time: Option<String>,
    boolean: Option<String>,
    string: Option<String>,
    /// LibreOffice's `calcext:value-type="error"`.
    error: bool,
    formula: Option<String>,
}

impl CellAttrs {
    fn of(attrs: &[u8]) -> Result<CellAttrs, Problem> {
        let mut it = xml::Attrs { rest: attrs };
        let mut out = CellAttrs {
            kind: None,
            kind_text: String::new(),
            value: None,
            date: None,
            time: None,
            boolean: None,
            string: None,
            error: false,
            formula: None,
        };
        let decoded = |v: &[u8]| -> Result<String, Problem> {
            let mut s = String::new();
            xml::decode(v, &mut s).map_err(|_| Problem::Declined)?;
            Ok(s)
        };
        while let Some((k, v)) = it.next_attr().map_err(|_| Problem::Declined)? {
            match k {
                b"office:value-type" => {
                    out.kind_text = decoded(v)?;
                    out.kind = match out.kind_text.as_str() {
                        "float" => Some(Kind::Float),
                        "percentage" => Some(Kind::Percentage),
                        "currency" => Some(Kind::Currency),
                        "date" => Some(Kind::Date),
                        "time" => Some(Kind::Time),
                        "boolean" => Some(Kind::Boolean),
                        "string" => Some(Kind::String),
                        "error" => Some(Kind::Error),
                        "void" => Some(Kind::Void),
                        _ => None,
                    };
                }
                b"calcext:value-type" => out.error |= v == b"error",
                b"office:value" => out.value = Some(decoded(v)?),
                b"office:date-value" => out.date = Some(decoded(v)?),
                b"office:time-value" => out.time = Some(decoded(v)?),
                b"office:boolean-value" => out.boolean = Some(decoded(v)?),
                b"office:string-value" => out.string = Some(decoded(v)?),
                b"table:formula" => {
                    let f = decoded(v)?;
                    out.formula = (!f.is_empty()).then_some(f);
                }
                _ => {}
            }
        }
        if out.kind == Some(Kind::Error) {
            out.error = true;
        }
        Ok(out)
    }

    /// The value is the cell's text: a string without its
    /// `office:string-value`, or an error cell.
    fn needs_text(&self) -> bool {
        let string = self.string.as_deref().unwrap_or("");
        (self.kind == Some(Kind::String) && self.string.is_none())
            || (self.error && string.is_empty())
    }

    /// The cell's value (`text`: its paragraphs, when [`Self::needs_text`]).
    fn value(&self, text: Option<String>, at: (u32, u32)) -> Result<DataRef<'static>, Problem> {
        let missing = |attr: &str| {
            Problem::Cell(
                at,
                format!("the cell is of type `{}` but has no {attr}", self.kind_text),
            )
        };
        if self.error {
            let s = text.or_else(|| self.string.clone()).unwrap_or_default();
            return Ok(DataRef::Error(s.parse().unwrap_or(CellErrorType::Other(s))));
        }
        let Some(kind) = self.kind else {
            if self.kind_text.is_empty() {
                return Ok(DataRef::Empty); // no value type: an empty cell
            }
            return Err(Problem::Cell(
                at,
                format!(
                    "the cell's value type `{}` is not one of OpenDocument's (float, percentage, currency, date, time, boolean, string)",
                    self.kind_text
                ),
            ));
        };
        Ok(match kind {
            Kind::Float | Kind::Percentage | Kind::Currency => {
                let raw = self
                    .value
                    .as_deref()
                    .ok_or_else(|| missing("office:value"))?;
                let v = raw.trim().parse::<f64>().map_err(|_| {
                    Problem::Cell(at, format!("office:value `{raw}` is not a number"))
                })?;
                DataRef::Float(v)
            }
            Kind::Date => DataRef::DateTimeIso(
                self.date
                    .clone()
                    .ok_or_else(|| missing("office:date-value"))?,
            ),
            Kind::Time => DataRef::DurationIso(
                self.time
                    .clone()
                    .ok_or_else(|| missing("office:time-value"))?,
            ),
            Kind::Boolean => {
                let raw = self
                    .boolean
                    .as_deref()
                    .ok_or_else(|| missing("office:boolean-value"))?;
                match raw.trim() {
                    "true" | "TRUE" | "1" => DataRef::Bool(true),
                    "false" | "FALSE" | "0" => DataRef::Bool(false),
                    _ => {
                        return Err(Problem::Cell(
                            at,
                            format!("office:boolean-value `{raw}` is not true or false"),
                        ));
                    }
                }
            }
            Kind::String => DataRef::String(match &self.string {
                Some(s) => s.clone(),
                None => text.unwrap_or_default(),
            }),
            Kind::Error => unreachable!("error cells are read above"),
            Kind::Void => DataRef::Empty,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `content.xml` whose spreadsheet holds `tables`.
    fn content(tables: &str) -> Vec<u8> {
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?><office:document-content xmlns:office="o" xmlns:table="t" xmlns:text="x" xmlns:calcext="c"><office:body><office:spreadsheet>{tables}</office:spreadsheet></office:body></office:document-content>"#
        )
        .into_bytes()
    }

    type Got = Vec<(u32, u32, String, bool)>;

    /// The cells of sheet `name`, each as (row, column, `{:?}` of its
    /// value, formula), or the problem.
    fn cells_of(xml: &[u8], name: &str, max: usize) -> Result<Got, Problem> {
        let chunks = Chunks::new(xml, b"</table:table-row>");
        let mut c = Content::new(chunks, max);
        assert!(c.seek_table(name)?, "no sheet {name}");
        let mut out = Vec::new();
        while let Some((r, cell)) = c.next_cell()? {
            out.push((r, cell.column, format!("{:?}", cell.value), cell.formula));
        }
        Ok(out)
    }

    fn row(cells: &str) -> String {
        format!("<table:table-row>{cells}</table:table-row>")
    }

    fn one(cell: &str) -> Result<String, Problem> {
        let xml = content(&format!(
            r#"<table:table table:name="S">{}</table:table>"#,
            row(cell)
        ));
        let got = cells_of(&xml, "S", 1 << 20)?;
        assert!(got.len() <= 1, "{got:?}");
        Ok(got.first().map(|g| g.2.clone()).unwrap_or_default())
    }

    fn at(p: Problem) -> ((u32, u32), String) {
        match p {
            Problem::Cell(at, m) => (at, m),
            Problem::Long(at) => (at, "long".into()),
            Problem::Declined => ((0, 0), "declined".into()),
            Problem::Read => ((0, 0), "read".into()),
        }
    }

    #[test]
    fn values_follow_their_value_type() {
        let cell = |a: &str, content: &str| {
            one(&format!(
                "<table:table-cell {a}>{content}</table:table-cell>"
            ))
            .map_err(at)
        };
        let ok = |a: &str, content: &str| cell(a, content).unwrap();
        assert_eq!(
            ok(
                r#"office:value-type="float" office:value="2.5""#,
                "<text:p>2,5</text:p>"
            ),
            "Float(2.5)"
        );
        assert_eq!(
            ok(r#"office:value-type="percentage" office:value="0.25""#, ""),
            "Float(0.25)"
        );
        assert_eq!(
            ok(r#"office:value-type="currency" office:value="-3E2""#, ""),
            "Float(-300.0)"
        );
        assert_eq!(
            ok(
                r#"office:value-type="date" office:date-value="2026-12-21""#,
                ""
            ),
            r#"DateTimeIso("2026-12-21")"#
        );
        assert_eq!(
            ok(r#"office:value-type="time" office:time-value="PT1H""#, ""),
            r#"DurationIso("PT1H")"#
        );
        for (v, b) in [("true", true), ("1", true), ("false", false), ("0", false)] {
            let got = ok(
                &format!(r#"office:value-type="boolean" office:boolean-value="{v}""#),
                "",
            );
            assert_eq!(got, format!("Bool({b})"));
        }
        // A string's value attribute wins over its paragraphs.
        assert_eq!(
            ok(
                r#"office:value-type="string" office:string-value="a&amp;b""#,
                "<text:p>x</text:p>"
            ),
            r#"String("a&b")"#
        );
        // Paragraphs, spaces, tabs, line breaks and spans; annotations are
        // not content.
        assert_eq!(
            ok(
                r#"office:value-type="string""#,
                r#"<office:annotation><text:p>note</text:p></office:annotation><text:p>a<text:s text:c="3"/>b<text:tab/>c</text:p><text:p><text:span>d</text:span><text:line-break/>e<text:s/>&lt;</text:p>"#
            ),
            r#"String("a   b\tc\nd\ne <")"#
        );
        // Error cells, Excel's and LibreOffice's.
        assert_eq!(
            ok(r#"office:value-type="error""#, "<text:p>#DIV/0!</text:p>"),
            "Error(Div0)"
        );
        assert_eq!(
            ok(
                r#"office:value-type="string" office:string-value="" calcext:value-type="error""#,
                "<text:p>#N/A</text:p>"
            ),
            "Error(NA)"
        );
        // No value type: empty; a formula cell keeps its flag.
        assert_eq!(ok("", "<text:p>ignored</text:p>"), "");
        let xml = content(&format!(
            r#"<table:table table:name="S">{}</table:table>"#,
            row(
                r#"<table:table-cell table:formula="of:=1/0"/><table:table-cell office:value-type="float" office:value="1" table:formula="of:=1"/>"#
            )
        ));
        assert_eq!(
            cells_of(&xml, "S", 100).map_err(at).unwrap(),
            [
                (0, 0, "Empty".into(), true),
                (0, 1, "Float(1.0)".into(), true)
            ]
        );
    }

    #[test]
    fn a_value_that_cannot_be_read_is_an_error_at_its_cell() {
        let cell = |a: &str| {
            let c = format!(r#"<table:table-cell/><table:table-cell {a}/>"#);
            one(&c).map_err(at).unwrap_err()
        };
        assert_eq!(
            cell(r#"office:value-type="float" office:value="2,5""#),
            ((0, 1), "office:value `2,5` is not a number".into())
        );
        assert_eq!(
            cell(r#"office:value-type="float""#),
            (
                (0, 1),
                "the cell is of type `float` but has no office:value".into()
            )
        );
        assert_eq!(
            cell(r#"office:value-type="boolean" office:boolean-value="yes""#),
            (
                (0, 1),
                "office:boolean-value `yes` is not true or false".into()
            )
        );
        assert_eq!(
            cell(r#"office:value-type="boolean""#).1,
            "the cell is of type `boolean` but has no office:boolean-value"
        );
        assert_eq!(
            cell(r#"office:value-type="date""#).1,
            "the cell is of type `date` but has no office:date-value"
        );
        assert_eq!(
            cell(r#"office:value-type="time""#).1,
            "the cell is of type `time` but has no office:time-value"
        );
        assert!(
            cell(r#"office:value-type="money" office:value="1""#)
                .1
                .contains("value type `money` is not one of")
        );
    }

    #[test]
    fn long_text_is_refused_not_read() {
        let cell = |content: &str| {
            let c = format!(
                r#"<table:table-cell office:value-type="string">{content}</table:table-cell>"#
            );
            let xml = content_of(&c);
            cells_of(&xml, "S", 8).map_err(at)
        };
        fn content_of(c: &str) -> Vec<u8> {
            content(&format!(
                r#"<table:table table:name="S">{}</table:table>"#,
                row(c)
            ))
        }
        assert!(cell("<text:p>12345678</text:p>").is_ok());
        assert_eq!(
            cell("<text:p>123456789</text:p>").unwrap_err(),
            ((0, 0), "long".into())
        );
        // A space count is checked before the spaces are made.
        assert_eq!(
            cell(r#"<text:p>a<text:s text:c="4000000000"/></text:p>"#).unwrap_err(),
            ((0, 0), "long".into())
        );
        assert!(cell(r#"<text:p>a<text:s text:c="7"/></text:p>"#).is_ok());
        // Paragraph breaks count too.
        assert_eq!(
            cell("<text:p>1234</text:p><text:p>5678</text:p>").unwrap_err(),
            ((0, 0), "long".into())
        );
    }

    #[test]
    fn repeats_repeat_and_far_cells_cost_what_they_hold() {
        let v =
            |x: u32| format!(r#"<table:table-cell office:value-type="float" office:value="{x}"/>"#);
        let tables = format!(
            r#"<table:table table:name="First">{}</table:table><table:table table:name="S"><table:table-column table:number-columns-repeated="3"/>{}<table:table-row table:number-rows-repeated="2"><table:table-cell/>{}<table:table-cell table:number-columns-repeated="3"/>{}</table:table-row><table:table-row table:number-rows-repeated="999990"><table:table-cell table:number-columns-repeated="1024"/></table:table-row><table:table-header-rows>{}</table:table-header-rows><table:table-row><table:table-cell table:number-columns-repeated="98"/>{}</table:table-row></table:table>"#,
            row(&v(9)),
            row(&v(1)),
            v(2).replace("/>", r#" table:number-columns-repeated="2"/>"#),
            v(3),
            row(&v(4)),
            v(5),
        );
        let xml = content(&tables);
        let got: Vec<(u32, u32, String)> = cells_of(&xml, "S", 100)
            .map_err(at)
            .unwrap()
            .into_iter()
            .map(|g| (g.0, g.1, g.2))
            .collect();
        let f = |r, c, x: f64| (r, c, format!("Float({x:?})"));
        assert_eq!(
            got,
            [
                f(0, 0, 1.0),
                f(1, 1, 2.0),
                f(1, 2, 2.0),
                f(1, 6, 3.0),
                f(2, 1, 2.0),
                f(2, 2, 2.0),
                f(2, 6, 3.0),
                f(999_993, 0, 4.0),
                f(999_994, 98, 5.0),
            ]
        );
        // A sheet not in the part.
        let chunks = Chunks::new(&xml[..], b"</table:table-row>");
        let mut c = Content::new(chunks, 100);
        assert!(c.seek_table("S").map_err(at).unwrap());
        assert!(
            !c.seek_table("First").map_err(at).unwrap(),
            "sheets are found ahead only"
        );
    }

    #[test]
    fn the_formula_of_a_cell_is_kept_when_asked_for() {
        let xml = content(&format!(
            r#"<table:table table:name="S">{}</table:table>"#,
            row(r#"<table:table-cell/><table:table-cell table:formula="of:=[.A1]*2"/>"#)
        ));
        let chunks = Chunks::new(&xml[..], b"</table:table-row>");
        let mut c = Content::new(chunks, 100);
        c.formula_at = Some(((0, 1), None));
        assert!(c.seek_table("S").map_err(at).unwrap());
        while c.next_cell().map_err(at).unwrap().is_some() {}
        assert_eq!(c.formula_at, Some(((0, 1), Some("of:=[.A1]*2".into()))));
    }

    #[test]
    fn only_tables_are_sheets_and_a_table_inside_a_sheet_is_declined() {
        // A named range of the sheet's name (after the tables, as
        // LibreOffice writes them) is not a sheet.
        let xml = content(
            r#"<table:table table:name="S"><table:table-row><table:table-cell office:value-type="float" office:value="1"/></table:table-row></table:table><table:named-expressions><table:named-range table:name="R" table:base-cell-address="$S.$A$1" table:cell-range-address="$S.$A$1"/></table:named-expressions>"#,
        );
        let mut c = Content::new(Chunks::new(&xml[..], b"</table:table-row>"), 100);
        assert!(!c.seek_table("R").map_err(at).unwrap());
        // A table that starts inside a sheet (between its rows): declined,
        // its rows not read as the sheet's.
        let xml = content(
            r#"<table:table table:name="S"><table:table-row><table:table-cell office:value-type="float" office:value="1"/></table:table-row><table:table table:name="T"><table:table-row><table:table-cell office:value-type="float" office:value="2"/></table:table-row></table:table></table:table>"#,
        );
        let mut c = Content::new(Chunks::new(&xml[..], b"</table:table-row>"), 100);
        assert!(c.seek_table("S").map_err(at).unwrap());
        let got = std::iter::from_fn(|| c.next_cell().transpose()).collect::<Result<Vec<_>, _>>();
        assert!(
            matches!(got.map_err(at), Err((_, m)) if m == "declined" ),
            "a nested table"
        );
    }

    #[test]
    fn percentage_cells_are_kept_by_column() {
        let xml = content(
            r#"<table:table table:name="S"><table:table-row><table:table-cell office:value-type="float" office:value="2"/><table:table-cell office:value-type="percentage" office:value="0.25"/></table:table-row><table:table-row><table:table-cell office:value-type="percentage" office:value="0.5"/><table:table-cell office:value-type="percentage" office:value="0.75"/></table:table-row></table:table>"#,
        );
        let mut c = Content::new(Chunks::new(&xml[..], b"</table:table-row>"), 100);
        assert!(c.seek_table("S").map_err(at).unwrap());
        while c.next_cell().map_err(at).unwrap().is_some() {}
        let got: Vec<_> = c.percent.iter().map(|(k, v)| (*k, *v)).collect();
        // Column A's first percentage cell is A2; B's is B1.
        assert_eq!(got, [(0, (1, 0.5)), (1, (0, 0.25))]);
    }

    /// A part whose reading fails after its first bytes (a corrupt
    /// deflate stream, an inflate limit).
    struct Failing<'a>(&'a [u8]);

    impl Read for Failing<'_> {
        fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
            if self.0.is_empty() {
                return Err(std::io::Error::other("inflate failed"));
            }
            let n = self.0.len().min(buf.len());
            buf[..n].copy_from_slice(&self.0[..n]);
            self.0 = &self.0[n..];
            Ok(n)
        }
    }

    #[test]
    fn a_part_that_cannot_be_read_is_a_read_problem_with_its_error() {
        let xml = content(r#"<table:table table:name="S"><table:table-row><table:table-cell/>"#);
        let cut = &xml[..xml.len() - 60];
        let mut c = Content::new(Chunks::new(Failing(cut), b"</table:table-row>"), 100);
        let e = c.seek_table("S").err().map(at);
        assert_eq!(e, Some(((0, 0), "read".to_string())));
        assert_eq!(
            c.read_error().map(|e| e.to_string()).as_deref(),
            Some("inflate failed")
        );
        // A part that ends inside a sheet without a read error is declined.
        let mut c = Content::new(Chunks::new(cut, b"</table:table-row>"), 100);
        let got = c.seek_table("S").and_then(|_| c.next_cell().map(|_| ()));
        assert!(matches!(got.map_err(at), Err((_, m)) if m == "declined"));
        assert!(c.read_error().is_none());
    }

    #[test]
    fn text_between_paragraphs_and_in_comments_is_not_content() {
        let cell = |content: &str| {
            one(&format!(
                r#"<table:table-cell office:value-type="string">{content}</table:table-cell>"#
            ))
            .map_err(at)
            .unwrap()
        };
        assert_eq!(cell("<text:p>a<!-- note -->b</text:p>"), r#"String("ab")"#);
        assert_eq!(
            cell("<text:p>a</text:p>\n  <text:p>b</text:p>"),
            r#"String("a\nb")"#
        );
        assert_eq!(
            cell("<office:annotation/><text:p>x</text:p>"),
            r#"String("x")"#
        );
        assert_eq!(cell("<text:p>a<?pi x?>b</text:p>"), r#"String("ab")"#);
    }
}
