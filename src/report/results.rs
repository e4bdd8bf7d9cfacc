//! `results.csv` (the canonical table), `results.schema.json` (its typed
//! description, see [`crate::format::results`]) and the opt-in `results.json`:
//! the machine-readable results of one matrix.
//!
//! Floats are written in shortest round-trip form (ryu), so equal numbers give
//! equal text and a reader gets back exactly the `f64` that was computed.

use super::table::{self, Cell, RowMaker};
use crate::batch::MatrixResults;
use std::io::{self, Write};

use crate::format::results::ResultsSchema;
use crate::format::{FORMAT_VERSION, json_str};

fn number(buf: &mut ryu::Buffer, v: f64) -> &str {
    // `-0` and `0` are the same result; write one text for both.
    let v = if v == 0.0 { 0.0 } else { v };
    buf.format_finite(v)
}

/// Rows formatted per parallel chunk of `results.csv`.
const CSV_CHUNK_ROWS: usize = 8_192;

fn csv_writer<W: Write>(w: W) -> csv::Writer<W> {
    csv::WriterBuilder::new()
        .terminator(csv::Terminator::CRLF)
        .from_writer(w)
}

/// Format rows `range` of the table as CSV records (no header), straight
/// into bytes: numbers need no quoting, and text is quoted exactly as the
/// csv crate's writer quotes it ([`push_field`]).
fn csv_rows(maker: &RowMaker<'_>, range: std::ops::Range<usize>) -> Vec<u8> {
    use std::io::Write as _;
    let mut out = Vec::with_capacity(range.len() * 160);
    let mut cells = Vec::new();
    let mut buf = ryu::Buffer::new();
    for i in range {
        maker.row(i, &mut cells);
        for (k, cell) in cells.iter().enumerate() {
            if k > 0 {
                out.push(b',');
            }
            match *cell {
                Cell::Empty => {}
                Cell::Text(t) => push_field(&mut out, t.as_bytes()),
                Cell::Number(v) => out.extend_from_slice(number(&mut buf, v).as_bytes()),
                // Writing into a Vec cannot fail.
                Cell::Integer(v) => {
                    let _ = write!(out, "{v}");
                }
                Cell::Bool(b) => out.extend_from_slice(if b { b"true" } else { b"false" }),
            }
        }
        out.extend_from_slice(b"\r\n");
    }
    out
}

/// Append one text field, quoted when it holds a comma, a quote or a line
/// break (a quote doubled inside): the csv crate's `QuoteStyle::Necessary`
/// for a record of more than one field.
fn push_field(out: &mut Vec<u8>, text: &[u8]) {
    if !text
        .iter()
        .any(|&b| matches!(b, b',' | b'"' | b'\r' | b'\n'))
    {
        out.extend_from_slice(text);
        return;
    }
    out.push(b'"');
    for &b in text {
        if b == b'"' {
            out.push(b'"');
        }
        out.push(b);
    }
    out.push(b'"');
}

/// Write `results.csv`. Formatting the floats dominates, so chunks of rows
/// are formatted on all cores and written in order, a bounded window of
/// chunks at a time; the bytes are those of one sequential writer (each
/// record's quoting depends on that record alone).
pub fn write_csv(r: &MatrixResults, mut w: impl Write) -> io::Result<()> {
    let cols = table::columns(r);
    let mut header = csv_writer(Vec::new());
    header.write_record(cols.iter().map(|c| c.header()))?;
    w.write_all(&header.into_inner().map_err(|e| e.into_error())?)?;
    let maker = RowMaker::new(r);
    super::write_pieces_in_order(&mut w, r.matrix.cases.len(), CSV_CHUNK_ROWS, |rows| {
        csv_rows(&maker, rows)
    })?;
    w.flush()
}

/// Write `results.schema.json`.
pub fn write_schema(r: &MatrixResults, w: impl Write) -> io::Result<()> {
    let schema = ResultsSchema::new(
        &r.matrix.name,
        r.matrix.cases.len() as u64,
        table::columns(r),
    );
    let mut w = w;
    serde_json::to_writer_pretty(&mut w, &schema)?;
    w.write_all(b"\n")
}

/// Write `results.json`: column descriptors, then one array per case aligned
/// with the columns (`null` for empty cells).
pub fn write_json(r: &MatrixResults, mut w: impl Write) -> io::Result<()> {
    let cols = table::columns(r);
    write!(
        w,
        "{{\"format\":\"casebook-results\",\"format_version\":{FORMAT_VERSION},\"casebook_version\":{},\"matrix\":{},\"columns\":[",
        json_str(env!("CARGO_PKG_VERSION")),
        json_str(&r.matrix.name)
    )?;
    for (k, c) in cols.iter().enumerate() {
        if k > 0 {
            w.write_all(b",")?;
        }
        write!(
            w,
            "{{\"name\":{},\"unit\":{},\"role\":\"{}\"}}",
            json_str(c.name),
            c.unit.map_or("null".into(), json_str),
            c.role.as_str()
        )?;
    }
    w.write_all(b"],\"rows\":[")?;
    let maker = RowMaker::new(r);
    let mut cells = Vec::with_capacity(cols.len());
    let mut buf = ryu::Buffer::new();
    for i in 0..r.matrix.cases.len() {
        w.write_all(if i == 0 { b"\n[" } else { b",\n[" })?;
        maker.row(i, &mut cells);
        for (k, cell) in cells.iter().enumerate() {
            if k > 0 {
                w.write_all(b",")?;
            }
            match *cell {
                Cell::Empty => w.write_all(b"null")?,
                Cell::Text(t) => serde_json::to_writer(&mut w, t)?,
                Cell::Number(v) => w.write_all(number(&mut buf, v).as_bytes())?,
                Cell::Integer(v) => write!(w, "{v}")?,
                Cell::Bool(b) => w.write_all(if b { b"true" } else { b"false" })?,
            }
        }
        w.write_all(b"]")?;
    }
    w.write_all(b"\n]}\n")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::push_field;

    proptest::proptest! {
        /// A record of text fields reads as the csv crate writes it.
        #[test]
        fn fields_are_quoted_as_the_csv_crate_quotes_them(
            fields in proptest::collection::vec("[a,\"\r\n é#;]{0,6}", 2..5)
        ) {
            let mut ours = Vec::new();
            for (k, f) in fields.iter().enumerate() {
                if k > 0 {
                    ours.push(b',');
                }
                push_field(&mut ours, f.as_bytes());
            }
            ours.extend_from_slice(b"\r\n");
            let mut csv = super::csv_writer(Vec::new());
            csv.write_record(&fields).unwrap();
            proptest::prop_assert_eq!(ours, csv.into_inner().unwrap());
        }
    }
}
