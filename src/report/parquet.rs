//! `results.parquet` (with `--parquet`): the `results.csv` table as an Apache
//! Parquet file, for pandas, polars, DuckDB and Spark users of big matrices.
//!
//! The same table as the CSV, cell for cell ([`RowMaker`]): the same column
//! names (`M [-]`), order and units, numbers as IEEE doubles (the CSV's
//! shortest round-trip text parses back to exactly these bits; `-0` is
//! written as `0` in both), integers as INT64, booleans as BOOLEAN, text and
//! choice names as UTF-8 strings; an empty cell is a null. The file's
//! key-value metadata holds `casebook.schema`, the matrix's
//! `results.schema.json`, so units and roles travel with the file.
//!
//! Format: Apache Parquet, <https://parquet.apache.org/docs/file-format/>,
//! written by the `parquet` crate (Apache Arrow's Rust implementation)
//! without its Arrow layer: flat schema, OPTIONAL columns with definition
//! levels 0/1, Snappy-compressed pages, row groups of [`ROW_GROUP_ROWS`] rows
//! so memory stays bounded by one group. The bytes depend only on the table
//! and the crate version (it writes no time), so the report stays
//! deterministic.

use super::table::{self, Cell, RowMaker};
use crate::batch::MatrixResults;
use crate::format::results::{META, ResultsSchema, Role};
use crate::solver::ParamKind;
use parquet::basic::{Compression, LogicalType, Repetition, Type as Physical};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::{ColumnPath, Type};
use std::io::{self, Write};
use std::sync::Arc;

/// Rows per row group: about 2 MB of doubles per column, big enough for
/// readers' vectorised scans, small enough to keep memory bounded at 10⁷ rows.
pub const ROW_GROUP_ROWS: usize = 65_536;

/// The key of the file metadata entry that holds `results.schema.json`.
pub const SCHEMA_KEY: &str = "casebook.schema";

/// What a column is stored as.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Double,
    Int64,
    Boolean,
    Text,
}

/// One column's values for one row group.
enum Values {
    Double(Vec<f64>),
    Int64(Vec<i64>),
    Boolean(Vec<bool>),
    Text(Vec<ByteArray>),
}

struct ColumnBuffer {
    kind: Kind,
    /// 1 where the row has a value, 0 for a null (every column is OPTIONAL).
    defs: Vec<i16>,
    values: Values,
}

impl ColumnBuffer {
    fn new(kind: Kind) -> Self {
        let values = match kind {
            Kind::Double => Values::Double(Vec::new()),
            Kind::Int64 => Values::Int64(Vec::new()),
            Kind::Boolean => Values::Boolean(Vec::new()),
            Kind::Text => Values::Text(Vec::new()),
        };
        ColumnBuffer {
            kind,
            defs: Vec::new(),
            values,
        }
    }

    fn clear(&mut self) {
        self.defs.clear();
        match &mut self.values {
            Values::Double(v) => v.clear(),
            Values::Int64(v) => v.clear(),
            Values::Boolean(v) => v.clear(),
            Values::Text(v) => v.clear(),
        }
    }

    /// Append one cell; a cell of another type than the column's is an
    /// error, never a silent null.
    fn push(&mut self, cell: &Cell<'_>) -> Result<(), Cell<'static>> {
        let present = !matches!(cell, Cell::Empty);
        match (&mut self.values, *cell) {
            (_, Cell::Empty) => {}
            // The CSV writes -0 as 0: the same here.
            (Values::Double(v), Cell::Number(x)) => v.push(if x == 0.0 { 0.0 } else { x }),
            (Values::Double(v), Cell::Integer(x)) => v.push(x as f64),
            (Values::Int64(v), Cell::Integer(x)) => v.push(x),
            (Values::Boolean(v), Cell::Bool(b)) => v.push(b),
            (Values::Text(v), Cell::Text(t)) => v.push(ByteArray::from(t)),
            (_, Cell::Number(x)) => return Err(Cell::Number(x)),
            (_, Cell::Integer(x)) => return Err(Cell::Integer(x)),
            (_, Cell::Bool(b)) => return Err(Cell::Bool(b)),
            (_, Cell::Text(_)) => return Err(Cell::Text("text")),
        }
        self.defs.push(i16::from(present));
        Ok(())
    }
}

/// The stored type of each column, in [`table::columns`] order: the meta
/// columns, the matrix's inputs, its outputs.
fn kinds(r: &MatrixResults) -> Vec<Kind> {
    let inputs = r.matrix.columns.iter().map(|c| match &c.kind {
        ParamKind::Number(_) => Kind::Double,
        ParamKind::Integer => Kind::Int64,
        ParamKind::Bool => Kind::Boolean,
        ParamKind::Choice(_) => Kind::Text,
    });
    META.iter()
        .map(|_| Kind::Text)
        .chain(inputs)
        .chain(r.outputs.iter().map(|_| Kind::Double))
        .collect()
}

fn parquet_error(e: parquet::errors::ParquetError) -> io::Error {
    io::Error::other(format!("writing results.parquet: {e}"))
}

fn schema(cols: &[table::Column], kinds: &[Kind]) -> parquet::errors::Result<Type> {
    let fields = cols
        .iter()
        .zip(kinds)
        .map(|(c, kind)| {
            let (physical, logical) = match kind {
                Kind::Double => (Physical::DOUBLE, None),
                Kind::Int64 => (Physical::INT64, None),
                Kind::Boolean => (Physical::BOOLEAN, None),
                Kind::Text => (Physical::BYTE_ARRAY, Some(LogicalType::String)),
            };
            Type::primitive_type_builder(&c.header(), physical)
                .with_repetition(Repetition::OPTIONAL)
                .with_logical_type(logical)
                .build()
                .map(Arc::new)
        })
        .collect::<parquet::errors::Result<Vec<_>>>()?;
    Type::group_type_builder("casebook_results")
        .with_fields(fields)
        .build()
}

/// Write `results.parquet` for one matrix.
pub fn write_parquet<W: Write + Send>(r: &MatrixResults, w: W) -> io::Result<()> {
    let cols = table::columns(r);
    let kinds = kinds(r);
    let schema = Arc::new(schema(&cols, &kinds).map_err(parquet_error)?);
    let description = ResultsSchema::new(&r.matrix.name, r.matrix.cases.len() as u64, cols.clone());
    let description = serde_json::to_string(&description).map_err(io::Error::other)?;
    let mut props = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
        .set_key_value_metadata(Some(vec![KeyValue::new(
            SCHEMA_KEY.to_string(),
            description,
        )]));
    // Dictionary pages pay where values repeat (solver, status, a swept
    // input); for numbers that are mostly distinct the writer would build the
    // dictionary and then fall back to plain encoding, at twice the cost.
    for (c, kind) in cols.iter().zip(&kinds) {
        if *kind == Kind::Double && matches!(c.role, Role::Output | Role::Derived) {
            props =
                props.set_column_dictionary_enabled(ColumnPath::from(c.header().as_str()), false);
        }
    }
    let props = props.build();
    let mut writer =
        SerializedFileWriter::new(w, schema, Arc::new(props)).map_err(parquet_error)?;
    let maker = RowMaker::new(r);
    let mut buffers: Vec<ColumnBuffer> = kinds.iter().map(|&k| ColumnBuffer::new(k)).collect();
    let mut cells = Vec::with_capacity(cols.len());
    let n = r.matrix.cases.len();
    for start in (0..n).step_by(ROW_GROUP_ROWS) {
        if crate::interrupt::requested() {
            return Err(io::Error::new(io::ErrorKind::Interrupted, "interrupted"));
        }
        buffers.iter_mut().for_each(ColumnBuffer::clear);
        for i in start..(start + ROW_GROUP_ROWS).min(n) {
            maker.row(i, &mut cells);
            for (k, (b, cell)) in buffers.iter_mut().zip(&cells).enumerate() {
                b.push(cell).map_err(|found| {
                    io::Error::other(format!(
                        "results.parquet: case `{}`, column `{}` holds {found:?} but the column is {:?}",
                        r.matrix.cases.id(i),
                        cols[k].header(),
                        b.kind
                    ))
                })?;
            }
        }
        let mut group = writer.next_row_group().map_err(parquet_error)?;
        for b in &buffers {
            let Some(mut column) = group.next_column().map_err(parquet_error)? else {
                return Err(io::Error::other(
                    "results.parquet: fewer columns than the schema",
                ));
            };
            let defs = Some(b.defs.as_slice());
            match &b.values {
                Values::Double(v) => column.typed::<DoubleType>().write_batch(v, defs, None),
                Values::Int64(v) => column.typed::<Int64Type>().write_batch(v, defs, None),
                Values::Boolean(v) => column.typed::<BoolType>().write_batch(v, defs, None),
                Values::Text(v) => column.typed::<ByteArrayType>().write_batch(v, defs, None),
            }
            .map_err(parquet_error)?;
            column.close().map_err(parquet_error)?;
        }
        group.close().map_err(parquet_error)?;
    }
    writer.close().map_err(parquet_error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cell_of_another_type_is_an_error_not_a_null() {
        let mut doubles = ColumnBuffer::new(Kind::Double);
        assert!(doubles.push(&Cell::Number(-0.0)).is_ok());
        assert!(doubles.push(&Cell::Integer(3)).is_ok());
        assert!(doubles.push(&Cell::Empty).is_ok());
        assert_eq!(doubles.push(&Cell::Text("x")), Err(Cell::Text("text")));
        assert_eq!(doubles.push(&Cell::Bool(true)), Err(Cell::Bool(true)));
        assert_eq!(doubles.defs, [1, 1, 0]);
        let Values::Double(v) = &doubles.values else {
            unreachable!()
        };
        // -0 is written as 0, as in results.csv.
        assert_eq!(
            v.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            [0, 3f64.to_bits()]
        );
        let mut ints = ColumnBuffer::new(Kind::Int64);
        assert_eq!(ints.push(&Cell::Number(1.5)), Err(Cell::Number(1.5)));
        let mut text = ColumnBuffer::new(Kind::Text);
        assert_eq!(text.push(&Cell::Integer(1)), Err(Cell::Integer(1)));
        assert!(text.push(&Cell::Text("ok")).is_ok());
        let mut bools = ColumnBuffer::new(Kind::Boolean);
        assert!(bools.push(&Cell::Bool(false)).is_ok());
        assert_eq!(bools.push(&Cell::Text("true")), Err(Cell::Text("text")));
    }
}
