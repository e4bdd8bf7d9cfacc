//! Comparing two `results.csv` tables in bounded memory.
//!
//! Both tables are read row by row. While the case ids agree (the usual case:
//! two runs of one matrix list their cases in the same order) rows are
//! compared as they are read, and a cell is parsed only when its text differs
//! (floats are written in shortest round-trip form, so equal text is an equal
//! number). From the first row where the ids disagree, the rest of both
//! tables is split by a hash of the case id into partitions — kept in memory
//! when small, spilled to temporary files otherwise — and each partition is
//! matched by id on its own. Every row carries its position, so the changes
//! come out in the order of the new table (removed cases in the order of the
//! old one), exactly as if both tables had been held whole.

use super::read::{ReadError, Value};
use super::{Change, MatrixDiff, StatusChange, Tolerances, cell_change};
use crate::format::FormatError;
use crate::format::results::{ResultsSchema, Role};
use csv::ByteRecord;
use std::collections::HashMap;
use std::hash::BuildHasherDefault;
use std::io::{self, BufReader, BufWriter, Read, Seek, Write};
use std::path::{Path, PathBuf};

/// Rows of the old table held in memory per partition while matching.
const ROWS_PER_PARTITION: u64 = 250_000;

/// A `results.csv` being read, checked against its schema.
pub struct Table<R: Read> {
    path: PathBuf,
    reader: csv::Reader<R>,
    rows: u64,
    expected: u64,
}

const WHAT: &str = "results table";

impl<R: Read> Table<R> {
    /// Open a table: its header must be the schema's columns.
    pub fn new(path: &Path, source: R, schema: &ResultsSchema) -> Result<Self, ReadError> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .buffer_capacity(1 << 20)
            .from_reader(source);
        let mut header = ByteRecord::new();
        let found = reader
            .read_byte_record(&mut header)
            .map_err(|e| csv_error(path, e))?;
        let want: Vec<String> = schema.columns.iter().map(|c| c.header()).collect();
        let got: Vec<&[u8]> = header.iter().collect();
        if !found
            || got.len() != want.len()
            || got.iter().zip(&want).any(|(g, w)| *g != w.as_bytes())
        {
            return Err(ReadError::corrupt(
                path,
                WHAT,
                "the header row is not the columns of results.schema.json",
            ));
        }
        Ok(Table {
            path: path.to_path_buf(),
            reader,
            rows: 0,
            expected: schema.rows,
        })
    }

    /// Read the next row into `rec`; `false` at the end (after checking that
    /// the table holds as many rows as its schema says).
    fn next(&mut self, rec: &mut ByteRecord) -> Result<bool, ReadError> {
        let more = self
            .reader
            .read_byte_record(rec)
            .map_err(|e| csv_error(&self.path, e))?;
        if more {
            self.rows += 1;
            if self.rows > self.expected {
                return Err(self.count_error());
            }
        } else if self.rows != self.expected {
            return Err(self.count_error());
        }
        Ok(more)
    }

    fn count_error(&self) -> ReadError {
        ReadError::corrupt(
            &self.path,
            WHAT,
            if self.rows > self.expected {
                format!(
                    "it holds more rows than the {} that results.schema.json lists (edited?)",
                    self.expected
                )
            } else {
                format!(
                    "it holds {} rows, results.schema.json lists {} (truncated?)",
                    self.rows, self.expected
                )
            },
        )
    }

    fn remaining(&self) -> u64 {
        self.expected.saturating_sub(self.rows)
    }
}

fn csv_error(path: &Path, e: csv::Error) -> ReadError {
    match e.into_kind() {
        csv::ErrorKind::Io(source) => ReadError::Format(FormatError::Io {
            path: path.to_path_buf(),
            source,
        }),
        csv::ErrorKind::UnequalLengths {
            pos,
            expected_len,
            len,
        } => ReadError::corrupt(
            path,
            WHAT,
            format!(
                "line {}: {len} fields, the header has {expected_len}",
                pos.map_or(0, |p| p.line())
            ),
        ),
        other => ReadError::corrupt(path, WHAT, format!("{other:?}")),
    }
}

/// Where the compared rows come from: a [`Table`] read on this thread, or one
/// read ahead on another ([`ReadAhead`]).
trait Rows {
    /// The next row into `rec`; `false` at the end of the table.
    fn next(&mut self, rec: &mut ByteRecord) -> Result<bool, ReadError>;
    /// Rows its schema lists that are not read yet.
    fn remaining(&self) -> u64;
}

impl<R: Read> Rows for Table<R> {
    fn next(&mut self, rec: &mut ByteRecord) -> Result<bool, ReadError> {
        Table::next(self, rec)
    }

    fn remaining(&self) -> u64 {
        Table::remaining(self)
    }
}

/// Rows per batch handed from the read-ahead thread.
const READ_AHEAD_ROWS: usize = 1_024;
/// Batches in flight: bounds the read-ahead's memory (a few MiB).
const READ_AHEAD_BATCHES: usize = 8;

/// A table parsed on another thread, batch by batch, so that the two tables
/// of a comparison are parsed on two cores (parsing is two thirds of the
/// work). Rows, errors and the row-count check arrive in table order, exactly
/// as [`Table::next`] gives them; spent batches go back for reuse.
struct ReadAhead {
    batches: std::sync::mpsc::Receiver<Result<Vec<ByteRecord>, ReadError>>,
    spent: std::sync::mpsc::Sender<Vec<ByteRecord>>,
    batch: Vec<ByteRecord>,
    /// Next row of `batch` to hand out.
    at: usize,
    expected: u64,
    read: u64,
}

impl ReadAhead {
    /// Start reading `table` on a thread of `scope`.
    fn start<'s, R: Read + Send + 's>(
        scope: &'s std::thread::Scope<'s, '_>,
        mut table: Table<R>,
    ) -> ReadAhead {
        let (send, batches) = std::sync::mpsc::sync_channel(READ_AHEAD_BATCHES);
        let (spent, reuse) = std::sync::mpsc::channel::<Vec<ByteRecord>>();
        let expected = table.expected;
        scope.spawn(move || {
            loop {
                let mut batch = reuse.try_recv().unwrap_or_default();
                batch.resize_with(READ_AHEAD_ROWS, ByteRecord::new);
                let mut filled = 0;
                let mut end = false;
                while filled < READ_AHEAD_ROWS {
                    match table.next(&mut batch[filled]) {
                        Ok(true) => filled += 1,
                        Ok(false) => {
                            end = true;
                            break;
                        }
                        Err(e) => {
                            // The rows before the error first, as a plain
                            // reader would give them.
                            batch.truncate(filled);
                            let _ = send.send(Ok(batch));
                            let _ = send.send(Err(e));
                            return;
                        }
                    }
                }
                batch.truncate(filled);
                // A closed channel means the comparison stopped: so do we.
                // At the end the channel closes (after the last rows), which
                // the reader takes as the end of the table; a panic here is
                // re-raised by the scope, never taken for an end.
                if (!batch.is_empty() && send.send(Ok(batch)).is_err()) || end {
                    return;
                }
            }
        });
        ReadAhead {
            batches,
            spent,
            batch: Vec::new(),
            at: 0,
            expected,
            read: 0,
        }
    }
}

impl Rows for ReadAhead {
    fn next(&mut self, rec: &mut ByteRecord) -> Result<bool, ReadError> {
        while self.at == self.batch.len() {
            let spent = std::mem::take(&mut self.batch);
            let _ = self.spent.send(spent);
            self.at = 0;
            match self.batches.recv() {
                Ok(Ok(batch)) => self.batch = batch,
                Ok(Err(e)) => return Err(e),
                // Closed: the table ended (checked against its schema).
                Err(_) => return Ok(false),
            }
        }
        std::mem::swap(rec, &mut self.batch[self.at]);
        self.at += 1;
        self.read += 1;
        Ok(true)
    }

    fn remaining(&self) -> u64 {
        self.expected.saturating_sub(self.read)
    }
}

/// A row's fields by position: a CSV record as read, or a row held in a
/// partition's arena.
trait Row {
    fn field(&self, i: usize) -> &[u8];
}

impl Row for ByteRecord {
    fn field(&self, i: usize) -> &[u8] {
        &self[i]
    }
}

/// One row of a [`Flat`] arena.
struct FlatRow<'a> {
    flat: &'a Flat,
    row: usize,
}

impl Row for FlatRow<'_> {
    fn field(&self, i: usize) -> &[u8] {
        self.flat.field(self.row, i)
    }
}

/// Rows of one partition in one allocation: every field's bytes end to end,
/// each field's end offset, and each row's position in its table. (A record
/// per row would cost several allocations per row.)
#[derive(Default)]
struct Flat {
    bytes: Vec<u8>,
    ends: Vec<usize>,
    seqs: Vec<u64>,
    width: usize,
}

impl Flat {
    fn push(&mut self, seq: u64, fields: impl Iterator<Item = impl AsRef<[u8]>>) {
        let before = self.ends.len();
        for f in fields {
            self.bytes.extend_from_slice(f.as_ref());
            self.ends.push(self.bytes.len());
        }
        self.width = self.ends.len() - before;
        self.seqs.push(seq);
    }

    fn len(&self) -> usize {
        self.seqs.len()
    }

    fn field(&self, row: usize, i: usize) -> &[u8] {
        let k = row * self.width + i;
        let start = if k == 0 { 0 } else { self.ends[k - 1] };
        &self.bytes[start..self.ends[k]]
    }

    fn row(&self, row: usize) -> FlatRow<'_> {
        FlatRow { flat: self, row }
    }
}

/// FNV-1a as a `Hasher`, for the id → row maps of a partition (the ids are
/// short; SipHash's DoS resistance buys nothing here).
#[derive(Default)]
struct Fnv(u64);

impl std::hash::Hasher for Fnv {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        let h = if self.0 == 0 {
            0xcbf2_9ce4_8422_2325
        } else {
            self.0
        };
        self.0 = bytes
            .iter()
            .fold(h, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3));
    }
}

/// A pair of columns compared: positions in the old and new tables.
struct Pair {
    old: usize,
    new: usize,
    role: Role,
    header: String,
    tol: (f64, f64),
}

/// Compares matched rows, collecting the differences.
struct Comparer {
    pairs: Vec<Pair>,
}

/// Where a difference goes, tagged with the row position that orders it.
trait Sink {
    fn status(&mut self, seq: u64, s: StatusChange);
    fn change(&mut self, seq: u64, input: bool, c: Change);
}

impl Sink for MatrixDiff {
    fn status(&mut self, _: u64, s: StatusChange) {
        self.status_changes.push(s);
    }
    fn change(&mut self, _: u64, input: bool, c: Change) {
        if input {
            self.input_changes.push(c);
        } else {
            self.output_changes.push(c);
        }
    }
}

fn text(field: &[u8]) -> String {
    String::from_utf8_lossy(field).into_owned()
}

impl Comparer {
    /// Compare the rows of one case (same id) and count it as compared.
    fn rows(&self, o: &impl Row, n: &impl Row, seq: u64, sink: &mut impl Sink) {
        let (os, ns) = (o.field(2), n.field(2));
        if os != ns {
            let message = if ns == b"error" {
                n.field(3)
            } else {
                o.field(3)
            };
            sink.status(
                seq,
                StatusChange {
                    case: text(n.field(0)),
                    old: text(os),
                    new: text(ns),
                    message: text(message),
                },
            );
        }
        // Outputs of a case that failed on either side are not compared: the
        // status change says it all.
        let both_ok = os == b"ok" && ns == b"ok";
        for p in &self.pairs {
            let (a, b) = (o.field(p.old), n.field(p.new));
            if a == b || (matches!(p.role, Role::Output | Role::Derived) && !both_ok) {
                continue;
            }
            let (va, vb) = (Value::parse(a, p.role), Value::parse(b, p.role));
            if let Some((abs, rel)) = cell_change(&va, &vb, p.tol) {
                sink.change(
                    seq,
                    p.role == Role::Input,
                    Change {
                        case: text(n.field(0)),
                        column: p.header.clone(),
                        role: p.role.as_str().to_string(),
                        old: va,
                        new: vb,
                        abs,
                        rel,
                    },
                );
            }
        }
    }
}

/// The differences found after the tables diverged, each with the position
/// (row number in its table) that orders it.
#[derive(Default)]
struct Tagged {
    added: Vec<(u64, String)>,
    removed: Vec<(u64, String)>,
    status: Vec<(u64, StatusChange)>,
    inputs: Vec<(u64, Change)>,
    outputs: Vec<(u64, Change)>,
}

impl Sink for Tagged {
    fn status(&mut self, seq: u64, s: StatusChange) {
        self.status.push((seq, s));
    }
    fn change(&mut self, seq: u64, input: bool, c: Change) {
        if input {
            self.inputs.push((seq, c));
        } else {
            self.outputs.push((seq, c));
        }
    }
}

impl Tagged {
    /// Append to `d` in row order (stable: a row's columns stay in order).
    fn append_to(mut self, d: &mut MatrixDiff) {
        fn sorted<T>(mut v: Vec<(u64, T)>) -> impl Iterator<Item = T> {
            v.sort_by_key(|(seq, _)| *seq);
            v.into_iter().map(|(_, x)| x)
        }
        d.cases_added
            .extend(sorted(std::mem::take(&mut self.added)));
        d.cases_removed
            .extend(sorted(std::mem::take(&mut self.removed)));
        d.status_changes.extend(sorted(self.status));
        d.input_changes.extend(sorted(self.inputs));
        d.output_changes.extend(sorted(self.outputs));
    }
}

/// One side's rows of one partition, encoded as `seq (u64 LE), field count
/// (u32 LE), per field length (u32 LE) + bytes`: in memory, or in a
/// temporary file when the tables are big.
enum Part {
    Memory(Vec<u8>),
    File(BufWriter<std::fs::File>),
}

impl Part {
    fn new(spill: bool) -> io::Result<Self> {
        Ok(if spill {
            Part::File(BufWriter::with_capacity(1 << 16, tempfile::tempfile()?))
        } else {
            Part::Memory(Vec::new())
        })
    }

    fn push(&mut self, seq: u64, rec: &ByteRecord) -> io::Result<()> {
        fn encode(w: &mut impl Write, seq: u64, rec: &ByteRecord) -> io::Result<()> {
            w.write_all(&seq.to_le_bytes())?;
            w.write_all(&(rec.len() as u32).to_le_bytes())?;
            for f in rec {
                w.write_all(&(f.len() as u32).to_le_bytes())?;
                w.write_all(f)?;
            }
            Ok(())
        }
        match self {
            Part::Memory(v) => encode(v, seq, rec),
            Part::File(w) => encode(w, seq, rec),
        }
    }

    /// Every row pushed, in push order, decoded into one reused record.
    fn drain(self, mut each: impl FnMut(u64, &ByteRecord)) -> io::Result<()> {
        match self {
            Part::Memory(v) => decode(&v[..], &mut each),
            Part::File(w) => {
                let mut file = w.into_inner().map_err(|e| e.into_error())?;
                file.rewind()?;
                decode(BufReader::with_capacity(1 << 16, file), &mut each)
            }
        }
    }
}

fn decode(mut r: impl Read, each: &mut impl FnMut(u64, &ByteRecord)) -> io::Result<()> {
    let mut rec = ByteRecord::new();
    let mut field = Vec::new();
    let mut word = [0u8; 8];
    let mut half = [0u8; 4];
    loop {
        match r.read_exact(&mut word) {
            Ok(()) => {}
            Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => return Ok(()),
            Err(e) => return Err(e),
        }
        r.read_exact(&mut half)?;
        rec.clear();
        for _ in 0..u32::from_le_bytes(half) {
            r.read_exact(&mut half)?;
            field.resize(u32::from_le_bytes(half) as usize, 0);
            r.read_exact(&mut field)?;
            rec.push_field(&field);
        }
        each(u64::from_le_bytes(word), &rec);
    }
}

/// Compare the rows of two tables whose columns have been matched; fills the
/// case and cell differences of `d` (its column lists are left as they are).
///
/// The old table is parsed on a second thread ([`ReadAhead`]) while this one
/// parses the new table and compares.
pub fn compare_tables<A: Read + Send, B: Read>(
    old: Table<A>,
    new: Table<B>,
    old_schema: &ResultsSchema,
    new_schema: &ResultsSchema,
    tol: &Tolerances,
    d: &mut MatrixDiff,
) -> Result<(), ReadError> {
    compare_read_ahead(old, new, old_schema, new_schema, tol, d, ROWS_PER_PARTITION)
}

/// [`compare_tables`] with the partition size as a parameter.
fn compare_read_ahead<A: Read + Send, B: Read>(
    old: Table<A>,
    new: Table<B>,
    old_schema: &ResultsSchema,
    new_schema: &ResultsSchema,
    tol: &Tolerances,
    d: &mut MatrixDiff,
    rows_per_partition: u64,
) -> Result<(), ReadError> {
    std::thread::scope(|scope| {
        let old = ReadAhead::start(scope, old);
        compare_in_partitions(old, new, old_schema, new_schema, tol, d, rows_per_partition)
    })
}

/// [`compare_tables`] with the partition size as a parameter (tests use tiny
/// partitions to exercise the spill files).
fn compare_in_partitions(
    mut old: impl Rows,
    mut new: impl Rows,
    old_schema: &ResultsSchema,
    new_schema: &ResultsSchema,
    tol: &Tolerances,
    d: &mut MatrixDiff,
    rows_per_partition: u64,
) -> Result<(), ReadError> {
    let cmp = Comparer {
        pairs: pairs(old_schema, new_schema, tol),
    };
    let (mut o, mut n) = (ByteRecord::new(), ByteRecord::new());
    let mut seq = 0u64;
    // Same order: compare as read.
    let (more_old, more_new) = loop {
        let (a, b) = (old.next(&mut o)?, new.next(&mut n)?);
        if !(a && b && o[0] == n[0]) {
            break (a, b);
        }
        d.compared += 1;
        cmp.rows(&o, &n, seq, d);
        seq += 1;
    };
    if !more_old && !more_new {
        return Ok(());
    }
    // Diverged: partition the rest of both tables by id.
    let parts = old
        .remaining()
        .max(new.remaining())
        .div_ceil(rows_per_partition)
        .max(1);
    let spill = parts > 1;
    let io_err = |path: &Path| {
        let path = path.to_path_buf();
        move |source| {
            ReadError::Format(FormatError::Io {
                path: path.clone(),
                source,
            })
        }
    };
    let scratch = std::env::temp_dir();
    let mut old_parts = Vec::new();
    let mut new_parts = Vec::new();
    for _ in 0..parts {
        old_parts.push(Part::new(spill).map_err(io_err(&scratch))?);
        new_parts.push(Part::new(spill).map_err(io_err(&scratch))?);
    }
    let part_of = |rec: &ByteRecord| (crate::format::fnv1a(&rec[0]) % parts) as usize;
    let (mut so, mut sn) = (seq, seq);
    let mut pending = (more_old, more_new);
    loop {
        if pending.0 {
            old_parts[part_of(&o)]
                .push(so, &o)
                .map_err(io_err(&scratch))?;
            so += 1;
        }
        if pending.1 {
            new_parts[part_of(&n)]
                .push(sn, &n)
                .map_err(io_err(&scratch))?;
            sn += 1;
        }
        pending = (
            pending.0 && old.next(&mut o)?,
            pending.1 && new.next(&mut n)?,
        );
        if !pending.0 && !pending.1 {
            break;
        }
    }
    let mut tagged = Tagged::default();
    for (op, np) in old_parts.into_iter().zip(new_parts) {
        let mut olds = Flat::default();
        op.drain(|s, r| olds.push(s, r.iter()))
            .map_err(io_err(&scratch))?;
        // A later duplicate id replaces an earlier one, as in a map.
        let mut by_id: HashMap<&[u8], usize, BuildHasherDefault<Fnv>> =
            HashMap::with_capacity_and_hasher(olds.len(), Default::default());
        for row in 0..olds.len() {
            by_id.insert(olds.field(row, 0), row);
        }
        let mut matched = vec![false; olds.len()];
        np.drain(|s, r| match by_id.get(&r[0]) {
            Some(&row) if !matched[row] => {
                matched[row] = true;
                d.compared += 1;
                cmp.rows(&olds.row(row), r, s, &mut tagged);
            }
            _ => tagged.added.push((s, text(&r[0]))),
        })
        .map_err(io_err(&scratch))?;
        tagged.removed.extend(
            by_id
                .values()
                .filter(|&&row| !matched[row])
                .map(|&row| (olds.seqs[row], text(olds.field(row, 0)))),
        );
    }
    tagged.append_to(d);
    Ok(())
}

/// Columns compared: matched by header (name and unit) and role — a unit
/// change makes the values incomparable, so it shows as one column removed
/// and one added. `case` is the key and `status`/`message` are compared as a
/// status change, so no meta column is paired.
fn pairs(old: &ResultsSchema, new: &ResultsSchema, tol: &Tolerances) -> Vec<Pair> {
    old.columns
        .iter()
        .enumerate()
        .filter(|(_, c)| c.role != Role::Meta)
        .filter_map(|(i, c)| {
            let header = c.header();
            new.columns
                .iter()
                .position(|n| n.role == c.role && n.header() == header)
                .map(|j| Pair {
                    old: i,
                    new: j,
                    role: c.role,
                    tol: tol.for_column(&c.name),
                    header,
                })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::results::Column;

    fn schema(rows: u64) -> ResultsSchema {
        let col = |name: &str, unit: Option<&str>, role| Column {
            name: name.to_string(),
            unit: unit.map(str::to_string),
            role,
        };
        ResultsSchema {
            format: "casebook-results-schema".into(),
            format_version: u64::from(crate::format::FORMAT_VERSION),
            casebook_version: String::new(),
            matrix: "m".into(),
            rows,
            columns: vec![
                col("case", None, Role::Meta),
                col("solver", None, Role::Meta),
                col("status", None, Role::Meta),
                col("message", None, Role::Meta),
                col("x", Some("-"), Role::Input),
                col("y", Some("-"), Role::Output),
            ],
        }
    }

    /// A table of `(id, status, x, y)` rows.
    fn table(rows: &[(String, &str, f64, f64)]) -> Vec<u8> {
        let mut s = String::from("case,solver,status,message,x [-],y [-]\r\n");
        for (id, st, x, y) in rows {
            let msg = if *st == "error" { "bad" } else { "" };
            s.push_str(&format!("{id},s,{st},{msg},{x},{y}\r\n"));
        }
        s.into_bytes()
    }

    /// Compare two tables read on this thread, and again with the old one
    /// read ahead on another ([`compare_tables`]' way): both must agree,
    /// errors included.
    fn diff(old: &[u8], new: &[u8], per_partition: u64) -> Result<MatrixDiff, ReadError> {
        let rows = |t: &[u8]| t.iter().filter(|&&b| b == b'\n').count() as u64 - 1;
        diff_as(old, new, rows(old), rows(new), per_partition)
    }

    fn diff_as(
        old: &[u8],
        new: &[u8],
        old_rows: u64,
        new_rows: u64,
        per_partition: u64,
    ) -> Result<MatrixDiff, ReadError> {
        let (os, ns) = (schema(old_rows), schema(new_rows));
        let p = Path::new("results.csv");
        let (mut plain, mut ahead) = (MatrixDiff::default(), MatrixDiff::default());
        let tol = Tolerances::default();
        let a = compare_in_partitions(
            Table::new(p, old, &os)?,
            Table::new(p, new, &ns)?,
            &os,
            &ns,
            &tol,
            &mut plain,
            per_partition,
        );
        let b = compare_read_ahead(
            Table::new(p, old, &os)?,
            Table::new(p, new, &ns)?,
            &os,
            &ns,
            &tol,
            &mut ahead,
            per_partition,
        );
        match (a, b) {
            (Ok(()), Ok(())) => {
                assert_eq!(plain, ahead, "read ahead or not, the same differences");
                Ok(plain)
            }
            (Err(x), Err(y)) => {
                assert_eq!(x.to_string(), y.to_string());
                Err(x)
            }
            (x, y) => panic!("read ahead {y:?}, plain {x:?}"),
        }
    }

    /// Tables around the read-ahead batch size, same order and diverging,
    /// and a table that is longer or shorter than its schema past the first
    /// batch: the read-ahead hands over every row and the error in order.
    #[test]
    fn read_ahead_keeps_every_row_and_error_across_batches() {
        for n in [0, 1, 1_023, 1_024, 1_025, 2_048, 3_001] {
            let old = rows(0..n);
            let mut new = old.clone();
            if n > 1_500 {
                new[1_500].3 += 1.0;
                new.swap(1_100, 2_000);
            }
            assert_eq!(
                diff(&table(&old), &table(&new), 64).unwrap(),
                naive(&old, &new),
                "{n} rows"
            );
        }
        let t = table(&rows(0..2_500));
        for schema_rows in [2_499, 2_501, 1_024] {
            let e = diff_as(&t, &t, schema_rows, 2_500, 64)
                .unwrap_err()
                .to_string();
            assert!(e.contains("results.schema.json"), "{schema_rows}: {e}");
        }
    }

    /// The same comparison done the obvious way, whole tables in memory.
    fn naive(old: &[(String, &str, f64, f64)], new: &[(String, &str, f64, f64)]) -> MatrixDiff {
        let mut d = MatrixDiff::default();
        let find = |id: &str| old.iter().find(|r| r.0 == id);
        d.cases_removed = old
            .iter()
            .filter(|o| !new.iter().any(|n| n.0 == o.0))
            .map(|o| o.0.clone())
            .collect();
        for n in new {
            let Some(o) = find(&n.0) else {
                d.cases_added.push(n.0.clone());
                continue;
            };
            d.compared += 1;
            if o.1 != n.1 {
                d.status_changes.push(StatusChange {
                    case: n.0.clone(),
                    old: o.1.into(),
                    new: n.1.into(),
                    message: "bad".into(),
                });
            }
            let change = |col: &str, role: &str, a: f64, b: f64| Change {
                case: n.0.clone(),
                column: col.into(),
                role: role.into(),
                old: Value::Number(a),
                new: Value::Number(b),
                abs: Some((b - a).abs()),
                rel: Some((b - a).abs() / a.abs().max(b.abs())),
            };
            if o.2 != n.2 {
                d.input_changes.push(change("x [-]", "input", o.2, n.2));
            }
            if o.3 != n.3 && o.1 == "ok" && n.1 == "ok" {
                d.output_changes.push(change("y [-]", "output", o.3, n.3));
            }
        }
        d
    }

    fn rows(ids: impl Iterator<Item = usize>) -> Vec<(String, &'static str, f64, f64)> {
        ids.map(|i| (format!("c{i}"), "ok", i as f64 + 1.0, 2.0 * i as f64 + 1.0))
            .collect()
    }

    #[test]
    fn reordered_added_removed_and_flipped_match_the_naive_comparison() {
        let old = rows(0..400);
        // Reversed, 10 removed, 7 added, some values and statuses changed.
        let mut new: Vec<_> = old
            .iter()
            .rev()
            .filter(|r| r.0 != "c5" && !r.0.ends_with("7"))
            .cloned()
            .collect();
        new.retain(|r| r.0 != "c391");
        new.extend(rows(1000..1007));
        for (k, r) in new.iter_mut().enumerate() {
            if k % 37 == 0 {
                r.3 *= 1.5;
            }
            if k % 53 == 0 {
                r.2 += 1.0;
            }
            if k % 71 == 0 {
                r.1 = "error";
            }
        }
        let want = naive(&old, &new);
        assert!(!want.cases_added.is_empty() && !want.cases_removed.is_empty());
        assert!(!want.status_changes.is_empty() && !want.output_changes.is_empty());
        let (ot, nt) = (table(&old), table(&new));
        // In memory (one partition) and spilled to files (many).
        for per in [u64::MAX, 1_000, 16, 1] {
            assert_eq!(
                diff(&ot, &nt, per).unwrap(),
                want,
                "rows per partition {per}"
            );
        }
    }

    #[test]
    fn same_order_fast_path_and_a_late_divergence() {
        let old = rows(0..300);
        let mut new = old.clone();
        new[10].3 += 1.0;
        assert_eq!(
            diff(&table(&old), &table(&new), 8).unwrap(),
            naive(&old, &new)
        );
        // Same order up to row 200, then one case missing.
        new.remove(200);
        assert_eq!(
            diff(&table(&old), &table(&new), 8).unwrap(),
            naive(&old, &new)
        );
        assert_eq!(naive(&old, &new).cases_removed, ["c200"]);
    }

    #[test]
    fn equal_text_is_never_parsed_and_equal_tables_have_no_changes() {
        let old = rows(0..50);
        let d = diff(&table(&old), &table(&old), 4).unwrap();
        assert!(d.is_empty() && d.compared == 50);
    }

    #[test]
    fn tables_that_disagree_with_their_schema_are_refused() {
        let t = table(&rows(0..5));
        let p = Path::new("results.csv");
        // Header not the schema's columns.
        let bad = String::from_utf8(t.clone())
            .unwrap()
            .replacen("x [-]", "x [m]", 1);
        assert!(Table::new(p, bad.as_bytes(), &schema(5)).is_err());
        // The error of comparing table `t` with itself under a schema of `rows` rows.
        let self_diff_error = |t: &[u8], rows: u64| {
            let s = schema(rows);
            compare_in_partitions(
                Table::new(p, t, &s).unwrap(),
                Table::new(p, t, &s).unwrap(),
                &s,
                &s,
                &Tolerances::default(),
                &mut MatrixDiff::default(),
                10,
            )
            .unwrap_err()
            .to_string()
        };
        // Fewer or more rows than the schema says.
        for rows in [4, 6] {
            let e = self_diff_error(&t, rows);
            assert!(e.contains("results.schema.json"), "{e}");
        }
        // A ragged row.
        let ragged = [&t[..], b"c9,s,ok,\r\n"].concat();
        let e = self_diff_error(&ragged, 6);
        assert!(e.contains("fields"), "{e}");
    }
}
