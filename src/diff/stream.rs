//! Comparing two `results.csv` tables in bounded memory.
//!
//! Both tables are read row by row. While the case ids agree (the usual case:
//! two runs of one matrix list their cases in the same order) rows are
//! compared as they are read, and a cell is parsed only when its text differs
//! (floats are written in shortest round-trip form, so equal text is an equal
//! number). From the first row where the ids disagree, the rest of both
//! tables is split by a hash of the case id into partitions — kept in memory
//! when small, spilled to temporary files otherwise — and each partition is
//! matched on its own: by id, or under [`Align::Inputs`] by sorting on the
//! row and input values. Every row carries its position: each partition's
//! differences go to a run in that order, and the runs are merged, so the
//! differences come out in the order of the new table (removed cases in the
//! order of the old one), exactly as if both tables had been held whole.
//! They go to an [`Events`] sink, one at a time; nothing here holds them.

use super::read::{ReadError, Value};
use super::value::parse_number;
use super::{Tolerances, cell_change};
use crate::format::FormatError;
use crate::format::results::{ResultsSchema, Role};
use csv::ByteRecord;
use std::collections::HashMap;
use std::hash::BuildHasherDefault;
use std::io::{self, BufReader, BufWriter, Read, Seek, Write};
use std::path::{Path, PathBuf};

/// Rows of the old table held in memory per partition while matching.
const ROWS_PER_PARTITION: u64 = 250_000;

/// The commas in `bytes`, 32 at a time (a fixed-size inner loop the
/// compiler turns into vector compares; a plain filter-count was two thirds
/// of the time of comparing two identical tables).
fn count_commas(bytes: &[u8]) -> usize {
    let mut chunks = bytes.chunks_exact(32);
    let mut n = 0;
    for chunk in &mut chunks {
        let mut k = 0u8;
        for &b in chunk {
            k += u8::from(b == b',');
        }
        n += usize::from(k);
    }
    n + chunks.remainder().iter().filter(|&&b| b == b',').count()
}

/// A `results.csv` being read, checked against its schema.
///
/// Records are split without being parsed wherever that is exact: a record
/// with no quote, no lone `\r` and one newline ends at that newline, and its
/// fields are the pieces between commas (what any CSV parser makes of it).
/// Anything else — a quoted field, a blank line, the end of the file — goes
/// through csv-core, the csv crate's own parser, so that boundaries and
/// fields are always the csv crate's. Identical records of two tables are
/// then compared as bytes, unparsed ([`compare_tables`]).
pub struct Table<R: Read> {
    path: PathBuf,
    source: R,
    buf: Vec<u8>,
    /// Unread bytes: `buf[start..end]`.
    start: usize,
    end: usize,
    eof: bool,
    core: csv_core::Reader,
    /// The last record read: `buf[rec_start..rec_end]`, and whether its
    /// fields were parsed into `out`/`ends` (a record csv-core read).
    rec_start: usize,
    rec_end: usize,
    parsed: bool,
    /// csv-core ended the last record at the `\r` of a CRLF: the `\n` is
    /// still to skip.
    ended_at_cr: bool,
    out: Vec<u8>,
    ends: Vec<usize>,
    /// Bytes and fields of `out`/`ends` the parsed record uses.
    parsed_len: (usize, usize),
    width: usize,
    rows: u64,
    expected: u64,
    /// Lines consumed, for error messages.
    line: u64,
}

const WHAT: &str = "results table";

/// The longest record read: a table is casebook's, whose longest cells are
/// error messages; a longer record is a corrupt or hostile file.
const MAX_RECORD: usize = 64 << 20;

/// Bytes read from the source at a time.
const READ_CHUNK: usize = 1 << 20;

impl<R: Read> Table<R> {
    /// Open a table: its header must be the schema's columns.
    pub fn new(path: &Path, source: R, schema: &ResultsSchema) -> Result<Self, ReadError> {
        let mut t = Table {
            path: path.to_path_buf(),
            source,
            buf: vec![0; READ_CHUNK],
            start: 0,
            end: 0,
            eof: false,
            core: csv_core::Reader::new(),
            rec_start: 0,
            rec_end: 0,
            parsed: false,
            ended_at_cr: false,
            out: Vec::new(),
            ends: Vec::new(),
            parsed_len: (0, 0),
            width: schema.columns.len(),
            rows: 0,
            expected: schema.rows,
            line: 0,
        };
        let want: Vec<String> = schema.columns.iter().map(|c| c.header()).collect();
        // A UTF-8 byte-order mark is skipped, as the csv crate does.
        while t.end < 3 && t.fill()? {}
        if t.buf[..t.end].starts_with(b"\xef\xbb\xbf") {
            t.start = 3;
        }
        // A header of another width is not the schema's (not a width error).
        let header = match t.next_record() {
            Ok(true) => {
                let mut h = ByteRecord::new();
                t.fields(&mut h);
                Some(h)
            }
            Ok(false) => None,
            Err(e @ ReadError::Format(FormatError::Io { .. })) => return Err(e),
            Err(_) => None,
        };
        let ok = header.is_some_and(|h| {
            h.len() == want.len() && h.iter().zip(&want).all(|(g, w)| g == w.as_bytes())
        });
        if !ok {
            return Err(ReadError::corrupt(
                path,
                WHAT,
                "the header row is not the columns of results.schema.json",
            ));
        }
        Ok(t)
    }

    /// Read more bytes, moving the unread ones (`buf[start..end]`, which
    /// holds a record being read) to the front; `false` at the end of the
    /// source.
    fn fill(&mut self) -> Result<bool, ReadError> {
        if self.eof {
            return Ok(false);
        }
        if self.start > 0 {
            self.buf.copy_within(self.start..self.end, 0);
            self.end -= self.start;
            self.start = 0;
        }
        if self.buf.len() - self.end < READ_CHUNK / 2 {
            if self.end > MAX_RECORD {
                return Err(self.too_long());
            }
            self.buf.resize(self.end + READ_CHUNK, 0);
        }
        loop {
            match self.source.read(&mut self.buf[self.end..]) {
                Ok(0) => {
                    self.eof = true;
                    return Ok(false);
                }
                Ok(n) => {
                    self.end += n;
                    return Ok(true);
                }
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => return Err(ReadError::io(&self.path, e)),
            }
        }
    }

    /// Find the next record, `buf[rec_start..rec_end]`, checking its width
    /// and the row count; `false` at the end.
    fn next_record(&mut self) -> Result<bool, ReadError> {
        loop {
            let hay = &self.buf[self.start..self.end];
            // The first quote, CR or LF decides: a line of plain fields ends
            // at `\r\n` or `\n`; anything else is csv-core's.
            match memchr::memchr3(b'\n', b'\r', b'"', hay) {
                Some(0) if hay[0] == b'\n' && self.ended_at_cr => {
                    // The `\n` of a CRLF that csv-core ended a record at `\r` before.
                    self.start += 1;
                    self.line += 1;
                    self.ended_at_cr = false;
                    continue;
                }
                Some(i) if hay[i] == b'\r' && i + 1 == hay.len() && !self.eof => {
                    // Is it a CRLF? The next read says.
                    self.fill()?;
                    continue;
                }
                Some(i)
                    if i > 0
                        && (hay[i] == b'\n'
                            || (hay[i] == b'\r' && hay.get(i + 1) == Some(&b'\n'))) =>
                {
                    let body = &hay[..i];
                    let len = if hay[i] == b'\n' { i + 1 } else { i + 2 };
                    let commas = count_commas(body);
                    self.rec_start = self.start;
                    self.rec_end = self.start + len;
                    self.start = self.rec_end;
                    self.parsed = false;
                    self.ended_at_cr = false;
                    self.line += 1;
                    return self.check_width(commas + 1);
                }
                Some(_) => return self.next_parsed(),
                None if self.eof => {
                    return if self.start == self.end {
                        Ok(false)
                    } else {
                        self.next_parsed()
                    };
                }
                None => {
                    self.fill()?;
                }
            }
        }
    }

    /// Read the next record with csv-core (quotes, blank lines, a last
    /// record without newline), its fields into `out`/`ends`.
    fn next_parsed(&mut self) -> Result<bool, ReadError> {
        use csv_core::ReadRecordResult as R;
        let (mut nout, mut nend) = (0, 0);
        if self.out.is_empty() {
            self.out.resize(1024, 0);
        }
        if self.ends.len() < self.width + 1 {
            self.ends.resize(self.width + 1, 0);
        }
        let mut at = self.start;
        loop {
            let (res, nin, o, e) = self.core.read_record(
                &self.buf[at..self.end],
                &mut self.out[nout..],
                &mut self.ends[nend..],
            );
            self.line += memchr::memchr_iter(b'\n', &self.buf[at..at + nin]).count() as u64;
            at += nin;
            nout += o;
            nend += e;
            match res {
                R::Record => {
                    self.rec_start = self.start;
                    self.rec_end = at;
                    self.start = at;
                    self.parsed = true;
                    self.ended_at_cr = at > 0 && self.buf[at - 1] == b'\r';
                    self.parsed_len = (nout, nend);
                    return self.check_width(nend);
                }
                R::End => {
                    self.start = at;
                    return Ok(false);
                }
                R::OutputFull => {
                    if self.out.len() > MAX_RECORD {
                        return Err(self.too_long());
                    }
                    let n = self.out.len();
                    self.out.resize(2 * n, 0);
                }
                R::OutputEndsFull => {
                    if nend > self.width {
                        // More fields than the header has: no need to count them all.
                        return self.check_width(nend + 1);
                    }
                    let n = self.ends.len();
                    self.ends.resize(2 * n, 0);
                }
                R::InputEmpty => {
                    // Keep the record's bytes (moved to the front) for comparing.
                    let moved = self.start;
                    self.fill()?;
                    at -= moved;
                }
            }
        }
    }

    fn too_long(&self) -> ReadError {
        ReadError::corrupt(
            &self.path,
            WHAT,
            format!(
                "line {}: a record longer than {} MiB",
                self.line + 1,
                MAX_RECORD >> 20
            ),
        )
    }

    /// A record of `n` fields was read: it must have the header's width, and
    /// the table no more rows than its schema lists (the header is record 0).
    fn check_width(&mut self, n: usize) -> Result<bool, ReadError> {
        if n != self.width {
            return Err(ReadError::corrupt(
                &self.path,
                WHAT,
                format!(
                    "line {}: {n} fields, the header has {}",
                    self.line, self.width
                ),
            ));
        }
        Ok(true)
    }

    /// The bytes of the last record read.
    fn raw(&self) -> &[u8] {
        &self.buf[self.rec_start..self.rec_end]
    }

    /// The fields of the last record read, into `rec`.
    fn fields(&self, rec: &mut ByteRecord) {
        rec.clear();
        if self.parsed {
            let (nout, nend) = self.parsed_len;
            let mut from = 0;
            for &to in &self.ends[..nend] {
                rec.push_field(&self.out[from..to.min(nout)]);
                from = to;
            }
        } else {
            let line = self.raw();
            let line = line.strip_suffix(b"\n").unwrap_or(line);
            let line = line.strip_suffix(b"\r").unwrap_or(line);
            for f in line.split(|&b| b == b',') {
                rec.push_field(f);
            }
        }
    }

    /// The next row, unparsed (`raw()`); `false` at the end, after checking
    /// that the table holds as many rows as its schema says.
    fn next_row(&mut self) -> Result<bool, ReadError> {
        let more = self.next_record()?;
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

    /// Read the next row into `rec`; `false` at the end.
    fn next(&mut self, rec: &mut ByteRecord) -> Result<bool, ReadError> {
        let more = self.next_row()?;
        if more {
            self.fields(rec);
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

/// How the cases of two tables are matched.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Align {
    /// By case id: two runs of one matrix, whose ids are stable.
    #[default]
    Id,
    /// By row and every input value, numbers equal within [`INPUTS_RTOL`]: a
    /// refined or reordered sweep compares the points both grids have.
    Inputs,
}

/// Relative tolerance within which two input numbers are the same point
/// under [`Align::Inputs`]: far below any grid's spacing, far above the few
/// ulps (2.2e-16 relative each) by which a regenerated grid point may differ.
pub const INPUTS_RTOL: f64 = 1e-12;

/// A pair of columns compared: positions in the old and new tables.
#[derive(Debug, Clone)]
pub struct Pair {
    pub old: usize,
    pub new: usize,
    pub role: Role,
    /// `name [unit]`, as the tables' headers write it.
    pub header: String,
    pub tol: (f64, f64),
}

/// One difference, borrowed from the rows that show it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event<'a> {
    /// A case only the new table has, with its status.
    Added { case: &'a [u8], status: &'a [u8] },
    /// A case only the old table has, with its status.
    Removed { case: &'a [u8], status: &'a [u8] },
    /// A case whose status changed; `message` is the failing side's.
    Status {
        case: &'a [u8],
        old: &'a [u8],
        new: &'a [u8],
        message: &'a [u8],
    },
    /// A cell that differs beyond tolerance: `pair` indexes the compared
    /// columns ([`pairs`]); `case` is the new side's id.
    Cell {
        case: &'a [u8],
        pair: usize,
        old: &'a [u8],
        new: &'a [u8],
    },
}

/// Where the differences go, in a fixed order: by position in the new table
/// (added cases, status changes and cells; a row's cells in column order),
/// then the removed cases by position in the old table — exactly as if both
/// tables had been held whole and walked in order.
///
/// `seq` is the case's position in its table (the new one, or the old one
/// for a removed case): consecutive cases have consecutive positions.
pub trait Events {
    fn event(&mut self, seq: u64, e: Event<'_>) -> Result<(), ReadError>;
}

/// What is counted rather than listed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    /// Cases matched and compared.
    pub compared: u64,
    /// Compared cases with at least one input beyond tolerance (under
    /// [`Align::Id`], a regridded sweep makes this most of them).
    pub inputs_changed: u64,
}

/// Compares matched rows.
struct Comparer {
    pairs: Vec<Pair>,
    align: Align,
    /// Positions of the input columns (the key under [`Align::Inputs`]) in
    /// the old and new tables.
    old_inputs: Vec<usize>,
    new_inputs: Vec<usize>,
}

impl Comparer {
    fn new(pairs: Vec<Pair>, align: Align) -> Self {
        let inputs = pairs.iter().filter(|p| p.role == Role::Input);
        let (old_inputs, new_inputs) = inputs.map(|p| (p.old, p.new)).unzip();
        Comparer {
            pairs,
            align,
            old_inputs,
            new_inputs,
        }
    }

    /// Compare the rows of one case, counting it.
    fn rows(
        &self,
        o: &impl Row,
        n: &impl Row,
        seq: u64,
        counts: &mut Counts,
        sink: &mut impl Events,
    ) -> Result<(), ReadError> {
        counts.compared += 1;
        let (os, ns) = (o.field(2), n.field(2));
        let case = n.field(0);
        if os != ns {
            let message = if ns == b"error" {
                n.field(3)
            } else {
                o.field(3)
            };
            sink.event(
                seq,
                Event::Status {
                    case,
                    old: os,
                    new: ns,
                    message,
                },
            )?;
        }
        // Outputs of a case that failed on either side are not compared: the
        // status change says it all.
        let both_ok = os == b"ok" && ns == b"ok";
        let mut inputs_changed = false;
        for (k, p) in self.pairs.iter().enumerate() {
            let (a, b) = (o.field(p.old), n.field(p.new));
            if a == b || (matches!(p.role, Role::Output | Role::Derived) && !both_ok) {
                continue;
            }
            if cell_change(&Value::parse(a, p.role), &Value::parse(b, p.role), p.tol).is_some() {
                inputs_changed |= p.role == Role::Input;
                sink.event(
                    seq,
                    Event::Cell {
                        case,
                        pair: k,
                        old: a,
                        new: b,
                    },
                )?;
            }
        }
        counts.inputs_changed += u64::from(inputs_changed);
        Ok(())
    }

    /// Whether two rows read in step are the same case.
    fn same_case(&self, o: &impl Row, n: &impl Row) -> bool {
        match self.align {
            Align::Id => o.field(0) == n.field(0),
            Align::Inputs => {
                row_of(o.field(0)) == row_of(n.field(0))
                    && self
                        .old_inputs
                        .iter()
                        .zip(&self.new_inputs)
                        .all(|(&i, &j)| field_order(o.field(i), n.field(j), true).is_eq())
            }
        }
    }

    /// What a row is partitioned by: its id, or under [`Align::Inputs`] its
    /// matrix row (numbers within a tolerance cannot be hashed, so the
    /// points of a row are matched in one partition, by sorting).
    fn partition_key<'r>(&self, rec: &'r ByteRecord) -> &'r [u8] {
        match self.align {
            Align::Id => &rec[0],
            Align::Inputs => row_of(&rec[0]),
        }
    }

    /// Under [`Align::Inputs`]: the old row each new row of a partition
    /// matches. Both sides are sorted by (row, inputs) — exactly, so that the
    /// sort has a total order — and walked together comparing with the
    /// tolerance: points of a grid lie many tolerances apart, so points
    /// equal within it are neighbours in both orders. Equal keys pair up in
    /// table order.
    fn match_inputs(&self, olds: &Flat, news: &Flat) -> Vec<Option<usize>> {
        let numbers = |flat: &Flat, cols: &[usize]| -> Vec<f64> {
            (0..flat.len())
                .flat_map(|r| cols.iter().map(move |&c| (r, c)))
                .map(|(r, c)| parse_number(flat.field(r, c)).unwrap_or(f64::NAN))
                .collect()
        };
        let (on, nn) = (
            numbers(olds, &self.old_inputs),
            numbers(news, &self.new_inputs),
        );
        fn key<'k>(flat: &'k Flat, nums: &'k [f64], cols: &'k [usize], row: usize) -> Key<'k> {
            let w = cols.len();
            Key {
                flat,
                row,
                nums: &nums[row * w..(row + 1) * w],
                cols,
            }
        }
        let sorted = |flat: &Flat, nums: &[f64], cols: &[usize]| {
            let mut idx: Vec<usize> = (0..flat.len()).collect();
            idx.sort_by(|&a, &b| {
                key(flat, nums, cols, a)
                    .cmp(&key(flat, nums, cols, b), false)
                    .then(a.cmp(&b))
            });
            idx
        };
        let (os, ns) = (
            sorted(olds, &on, &self.old_inputs),
            sorted(news, &nn, &self.new_inputs),
        );
        let mut matched = vec![None; news.len()];
        let (mut i, mut j) = (0, 0);
        while i < os.len() && j < ns.len() {
            let (ko, kn) = (
                key(olds, &on, &self.old_inputs, os[i]),
                key(news, &nn, &self.new_inputs, ns[j]),
            );
            match ko.cmp(&kn, true) {
                std::cmp::Ordering::Equal => {
                    matched[ns[j]] = Some(os[i]);
                    i += 1;
                    j += 1;
                }
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
            }
        }
        matched
    }
}

/// A row's place under [`Align::Inputs`]: its matrix row, then its inputs
/// (`nums`: each input as a number, NaN where it is text).
struct Key<'a> {
    flat: &'a Flat,
    row: usize,
    nums: &'a [f64],
    cols: &'a [usize],
}

impl Key<'_> {
    fn cmp(&self, other: &Key<'_>, tolerant: bool) -> std::cmp::Ordering {
        use std::cmp::Ordering;
        let r = row_of(self.flat.field(self.row, 0)).cmp(row_of(other.flat.field(other.row, 0)));
        if r != Ordering::Equal {
            return r;
        }
        for k in 0..self.nums.len() {
            let (x, y) = (self.nums[k], other.nums[k]);
            let c = match (x.is_nan(), y.is_nan()) {
                (false, false) => number_order(x, y, tolerant),
                (false, true) => Ordering::Less,
                (true, false) => Ordering::Greater,
                (true, true) => self
                    .flat
                    .field(self.row, self.cols[k])
                    .cmp(other.flat.field(other.row, other.cols[k])),
            };
            if c != Ordering::Equal {
                return c;
            }
        }
        Ordering::Equal
    }
}

/// Two numbers in order; equal when within [`INPUTS_RTOL`] if `tolerant`.
fn number_order(x: f64, y: f64, tolerant: bool) -> std::cmp::Ordering {
    if tolerant && (x - y).abs() <= INPUTS_RTOL * x.abs().max(y.abs()) {
        std::cmp::Ordering::Equal
    } else {
        x.total_cmp(&y)
    }
}

/// Two input fields in the order of [`Key::cmp`]: numbers before text.
fn field_order(a: &[u8], b: &[u8], tolerant: bool) -> std::cmp::Ordering {
    use std::cmp::Ordering;
    if a == b {
        return Ordering::Equal;
    }
    match (parse_number(a), parse_number(b)) {
        (Some(x), Some(y)) => number_order(x, y, tolerant),
        (Some(_), None) => Ordering::Less,
        (None, Some(_)) => Ordering::Greater,
        (None, None) => a.cmp(b),
    }
}

/// The matrix row a case id belongs to: the id without its sweep suffixes
/// (`.017`, one per swept column) and sample suffixes (`.s00017`, `.b00017`,
/// `.ab2`). `fig2.03.117` → `fig2`; `disp.ab2.s00017` → `disp`. A row whose
/// own name ends in such a segment (`run.2`) reads as `run`: a label for the
/// summary and a partition, never a reason to match two cases whose inputs
/// differ.
pub fn row_of(id: &[u8]) -> &[u8] {
    let mut end = id.len();
    while let Some(dot) = id[..end].iter().rposition(|&b| b == b'.') {
        let seg = &id[dot + 1..end];
        let digits = |s: &[u8]| !s.is_empty() && s.iter().all(u8::is_ascii_digit);
        let suffix = digits(seg)
            || (seg.len() > 1 && matches!(seg[0], b's' | b'b') && digits(&seg[1..]))
            || (seg.len() > 2 && seg.starts_with(b"ab") && digits(&seg[2..]));
        if !suffix || dot == 0 {
            break;
        }
        end = dot;
    }
    &id[..end]
}

/// An event written into a run: `[tag, case, …]` fields of one record.
fn encode(e: &Event<'_>, rec: &mut ByteRecord) {
    rec.clear();
    match *e {
        Event::Added { case, status } => {
            for f in [&b"A"[..], case, status] {
                rec.push_field(f);
            }
        }
        Event::Removed { case, status } => {
            for f in [&b"R"[..], case, status] {
                rec.push_field(f);
            }
        }
        Event::Status {
            case,
            old,
            new,
            message,
        } => {
            for f in [&b"S"[..], case, old, new, message] {
                rec.push_field(f);
            }
        }
        Event::Cell {
            case,
            pair,
            old,
            new,
        } => {
            let pair = (pair as u64).to_le_bytes();
            for f in [&b"C"[..], case, &pair[..], old, new] {
                rec.push_field(f);
            }
        }
    }
}

/// The event [`encode`] wrote into `rec`.
fn decode_event(rec: &ByteRecord) -> Event<'_> {
    match &rec[0] {
        b"A" => Event::Added {
            case: &rec[1],
            status: &rec[2],
        },
        b"R" => Event::Removed {
            case: &rec[1],
            status: &rec[2],
        },
        b"S" => Event::Status {
            case: &rec[1],
            old: &rec[2],
            new: &rec[3],
            message: &rec[4],
        },
        _ => {
            let mut pair = [0u8; 8];
            pair.copy_from_slice(&rec[2]);
            Event::Cell {
                case: &rec[1],
                pair: u64::from_le_bytes(pair) as usize,
                old: &rec[3],
                new: &rec[4],
            }
        }
    }
}

/// The events of one partition, in their order, tagged with the row
/// position that orders them across partitions.
struct Run {
    part: Part,
    rec: ByteRecord,
    scratch: PathBuf,
}

impl Events for Run {
    fn event(&mut self, seq: u64, e: Event<'_>) -> Result<(), ReadError> {
        encode(&e, &mut self.rec);
        self.part
            .push(seq, &self.rec)
            .map_err(io_error(&self.scratch))
    }
}

/// Hand the events of sorted runs to `sink` in `seq` order (a k-way merge:
/// one event per run in memory).
fn merge_runs(runs: Vec<Run>, sink: &mut impl Events) -> Result<(), ReadError> {
    use std::cmp::Reverse;
    let Some(scratch) = runs.first().map(|r| r.scratch.clone()) else {
        return Ok(());
    };
    let mut readers = Vec::with_capacity(runs.len());
    for r in runs {
        readers.push(r.part.reader().map_err(io_error(&scratch))?);
    }
    let mut heads = std::collections::BinaryHeap::new();
    for (k, r) in readers.iter_mut().enumerate() {
        if let Some(seq) = r.next().map_err(io_error(&scratch))? {
            heads.push(Reverse((seq, k)));
        }
    }
    while let Some(Reverse((seq, k))) = heads.pop() {
        sink.event(seq, decode_event(&readers[k].rec))?;
        if let Some(seq) = readers[k].next().map_err(io_error(&scratch))? {
            heads.push(Reverse((seq, k)));
        }
    }
    Ok(())
}

fn io_error(path: &Path) -> impl Fn(io::Error) -> ReadError + '_ {
    move |source| ReadError::io(path, source)
}

/// One side's rows of one partition (or one run of events), encoded as
/// `seq (u64 LE), field count (u32 LE), per field length (u32 LE) + bytes`:
/// in memory, or in a temporary file when the tables are big.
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

    /// A reader of what was pushed, in push order.
    fn reader(self) -> io::Result<PartReader> {
        let source: Box<dyn Read> = match self {
            Part::Memory(v) => Box::new(io::Cursor::new(v)),
            Part::File(w) => {
                let mut file = w.into_inner().map_err(|e| e.into_error())?;
                file.rewind()?;
                Box::new(BufReader::with_capacity(1 << 16, file))
            }
        };
        Ok(PartReader {
            source,
            rec: ByteRecord::new(),
            field: Vec::new(),
        })
    }
}

/// Reads a [`Part`] back one record at a time into one reused record.
struct PartReader {
    source: Box<dyn Read>,
    rec: ByteRecord,
    field: Vec<u8>,
}

impl PartReader {
    /// The next record into `self.rec`, and its seq; `None` at the end.
    fn next(&mut self) -> io::Result<Option<u64>> {
        let mut word = [0u8; 8];
        let mut half = [0u8; 4];
        match self.source.read_exact(&mut word) {
            Ok(()) => {}
            Err(e) if e.kind() == io::ErrorKind::UnexpectedEof => return Ok(None),
            Err(e) => return Err(e),
        }
        self.source.read_exact(&mut half)?;
        self.rec.clear();
        for _ in 0..u32::from_le_bytes(half) {
            self.source.read_exact(&mut half)?;
            self.field.resize(u32::from_le_bytes(half) as usize, 0);
            self.source.read_exact(&mut self.field)?;
            self.rec.push_field(&self.field);
        }
        Ok(Some(u64::from_le_bytes(word)))
    }

    /// Every remaining record into a [`Flat`] arena.
    fn into_flat(mut self) -> io::Result<Flat> {
        let mut flat = Flat::default();
        while let Some(seq) = self.next()? {
            flat.push(seq, self.rec.iter());
        }
        Ok(flat)
    }
}

/// Compare the rows of two tables, their columns matched as `pairs`
/// ([`pairs`]): the differences go to `sink` in the order [`Events`] gives,
/// the compared cases are counted in `counts`.
///
/// While the tables hold the same cases in the same order they are read in
/// step, and a record identical to its counterpart, byte for byte, is
/// counted and not parsed. From the first row where they part, the old table
/// is parsed on a second thread ([`ReadAhead`]) while this one parses the
/// new table and matches the rest partition by partition.
pub fn compare_tables<A: Read + Send, B: Read>(
    mut old: Table<A>,
    mut new: Table<B>,
    pairs: Vec<Pair>,
    align: Align,
    counts: &mut Counts,
    sink: &mut impl Events,
) -> Result<(), ReadError> {
    let cmp = Comparer::new(pairs, align);
    let Some(parted) = compare_in_step(&mut old, &mut new, &cmp, counts, sink)? else {
        return Ok(());
    };
    std::thread::scope(|scope| {
        let old = ReadAhead::start(scope, old);
        compare_in_partitions(old, new, parted, &cmp, counts, sink, ROWS_PER_PARTITION)
    })
}

/// Where two tables part: the rows read and not yet matched (`None` for a
/// table that ended), at position `seq`.
struct Parted {
    old: Option<ByteRecord>,
    new: Option<ByteRecord>,
    seq: u64,
}

/// Compare the rows of two tables in step while they are the same cases;
/// `None` when both ended so, else where they parted.
fn compare_in_step<A: Read, B: Read>(
    old: &mut Table<A>,
    new: &mut Table<B>,
    cmp: &Comparer,
    counts: &mut Counts,
    sink: &mut impl Events,
) -> Result<Option<Parted>, ReadError> {
    let (mut o, mut n) = (ByteRecord::new(), ByteRecord::new());
    let mut seq = 0u64;
    loop {
        let (a, b) = (old.next_row()?, new.next_row()?);
        if a && b && old.raw() == new.raw() {
            counts.compared += 1;
            seq += 1;
            continue;
        }
        if a {
            old.fields(&mut o);
        }
        if b {
            new.fields(&mut n);
        }
        if a && b && cmp.same_case(&o, &n) {
            cmp.rows(&o, &n, seq, counts, sink)?;
            seq += 1;
            continue;
        }
        if !a && !b {
            return Ok(None);
        }
        return Ok(Some(Parted {
            old: a.then_some(o),
            new: b.then_some(n),
            seq,
        }));
    }
}

/// Match the rest of two tables that parted, partition by partition
/// (tests use tiny partitions to exercise the spill files).
fn compare_in_partitions(
    mut old: impl Rows,
    mut new: impl Rows,
    parted: Parted,
    cmp: &Comparer,
    counts: &mut Counts,
    sink: &mut impl Events,
    rows_per_partition: u64,
) -> Result<(), ReadError> {
    let pending_old = parted.old.is_some();
    let pending_new = parted.new.is_some();
    let mut o = parted.old.unwrap_or_default();
    let mut n = parted.new.unwrap_or_default();
    let seq = parted.seq;
    // Partition the rest of both tables (the pending rows included).
    let parts = (old.remaining() + u64::from(pending_old))
        .max(new.remaining() + u64::from(pending_new))
        .div_ceil(rows_per_partition)
        .max(1);
    let spill = parts > 1;
    let scratch = std::env::temp_dir();
    let mut old_parts = Vec::new();
    let mut new_parts = Vec::new();
    for _ in 0..parts {
        old_parts.push(Part::new(spill).map_err(io_error(&scratch))?);
        new_parts.push(Part::new(spill).map_err(io_error(&scratch))?);
    }
    let part_of =
        |rec: &ByteRecord| (crate::format::fnv1a(cmp.partition_key(rec)) % parts) as usize;
    let (mut so, mut sn) = (seq, seq);
    let mut pending = (pending_old, pending_new);
    loop {
        if pending.0 {
            old_parts[part_of(&o)]
                .push(so, &o)
                .map_err(io_error(&scratch))?;
            so += 1;
        }
        if pending.1 {
            new_parts[part_of(&n)]
                .push(sn, &n)
                .map_err(io_error(&scratch))?;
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
    // Each partition's events in new-table order into a run, its removed
    // cases in old-table order into another; the runs are merged after.
    let run = || -> Result<Run, ReadError> {
        Ok(Run {
            part: Part::new(spill).map_err(io_error(&scratch))?,
            rec: ByteRecord::new(),
            scratch: scratch.clone(),
        })
    };
    let (mut runs, mut removed_runs) = (Vec::new(), Vec::new());
    for (op, np) in old_parts.into_iter().zip(new_parts) {
        let (mut events, mut removed) = (run()?, run()?);
        let olds = op
            .reader()
            .and_then(PartReader::into_flat)
            .map_err(io_error(&scratch))?;
        let mut matched = vec![false; olds.len()];
        match cmp.align {
            Align::Id => {
                // A later duplicate id replaces an earlier one, as in a map.
                let mut by_id: HashMap<&[u8], usize, BuildHasherDefault<Fnv>> =
                    HashMap::with_capacity_and_hasher(olds.len(), Default::default());
                for row in 0..olds.len() {
                    by_id.insert(olds.field(row, 0), row);
                }
                let mut reader = np.reader().map_err(io_error(&scratch))?;
                while let Some(s) = reader.next().map_err(io_error(&scratch))? {
                    let r = &reader.rec;
                    match by_id.get(&r[0]) {
                        Some(&row) if !matched[row] => {
                            matched[row] = true;
                            cmp.rows(&olds.row(row), r, s, counts, &mut events)?;
                        }
                        _ => events.event(
                            s,
                            Event::Added {
                                case: &r[0],
                                status: &r[2],
                            },
                        )?,
                    }
                }
            }
            Align::Inputs => {
                let news = np
                    .reader()
                    .and_then(PartReader::into_flat)
                    .map_err(io_error(&scratch))?;
                for (j, m) in cmp.match_inputs(&olds, &news).into_iter().enumerate() {
                    let s = news.seqs[j];
                    match m {
                        Some(row) => {
                            matched[row] = true;
                            cmp.rows(&olds.row(row), &news.row(j), s, counts, &mut events)?;
                        }
                        None => events.event(
                            s,
                            Event::Added {
                                case: news.field(j, 0),
                                status: news.field(j, 2),
                            },
                        )?,
                    }
                }
            }
        }
        // The arena holds the rows in old-table order.
        for row in (0..olds.len()).filter(|&row| !matched[row]) {
            removed.event(
                olds.seqs[row],
                Event::Removed {
                    case: olds.field(row, 0),
                    status: olds.field(row, 2),
                },
            )?;
        }
        runs.push(events);
        removed_runs.push(removed);
    }
    merge_runs(runs, sink)?;
    merge_runs(removed_runs, sink)
}

/// Columns compared: matched by header (name and unit) and role — a unit
/// change makes the values incomparable, so it shows as one column removed
/// and one added. `case` is the key and `status`/`message` are compared as a
/// status change, so no meta column is paired.
pub fn pairs(old: &ResultsSchema, new: &ResultsSchema, tol: &Tolerances) -> Vec<Pair> {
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

    /// Events as text, for comparing.
    #[derive(Default, Debug, PartialEq)]
    struct Log(Vec<String>);

    impl Events for Log {
        fn event(&mut self, _: u64, e: Event<'_>) -> Result<(), ReadError> {
            let t = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
            self.0.push(match e {
                Event::Added { case, status } => format!("+ {} {}", t(case), t(status)),
                Event::Removed { case, status } => format!("- {} {}", t(case), t(status)),
                Event::Status { case, old, new, .. } => {
                    format!("~ {} {}→{}", t(case), t(old), t(new))
                }
                Event::Cell {
                    case,
                    pair,
                    old,
                    new,
                } => format!("{} {pair} {}→{}", t(case), t(old), t(new)),
            });
            Ok(())
        }
    }

    /// Compare two tables read on this thread, and again with the old one
    /// read ahead on another ([`compare_tables`]' way): both must agree,
    /// errors included.
    fn diff(old: &[u8], new: &[u8], per_partition: u64) -> Result<(Log, Counts), ReadError> {
        diff_aligned(old, new, per_partition, Align::Id)
    }

    fn diff_aligned(
        old: &[u8],
        new: &[u8],
        per_partition: u64,
        align: Align,
    ) -> Result<(Log, Counts), ReadError> {
        let rows = |t: &[u8]| t.iter().filter(|&&b| b == b'\n').count() as u64 - 1;
        diff_as(old, new, rows(old), rows(new), per_partition, align)
    }

    fn diff_as(
        old: &[u8],
        new: &[u8],
        old_rows: u64,
        new_rows: u64,
        per_partition: u64,
        align: Align,
    ) -> Result<(Log, Counts), ReadError> {
        let (os, ns) = (schema(old_rows), schema(new_rows));
        let p = Path::new("results.csv");
        let tol = Tolerances::default();
        let cmp = Comparer::new(pairs(&os, &ns, &tol), align);
        let run = |ahead: bool| -> Result<(Log, Counts), ReadError> {
            let (mut ot, mut nt) = (Table::new(p, old, &os)?, Table::new(p, new, &ns)?);
            let (mut log, mut counts) = (Log::default(), Counts::default());
            if let Some(parted) = compare_in_step(&mut ot, &mut nt, &cmp, &mut counts, &mut log)? {
                if ahead {
                    std::thread::scope(|scope| {
                        let ot = ReadAhead::start(scope, ot);
                        compare_in_partitions(
                            ot,
                            nt,
                            parted,
                            &cmp,
                            &mut counts,
                            &mut log,
                            per_partition,
                        )
                    })?;
                } else {
                    compare_in_partitions(
                        ot,
                        nt,
                        parted,
                        &cmp,
                        &mut counts,
                        &mut log,
                        per_partition,
                    )?;
                }
            }
            Ok((log, counts))
        };
        match (run(false), run(true)) {
            (Ok(a), Ok(b)) => {
                assert_eq!(a, b, "read ahead or not, the same differences");
                Ok(a)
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
            let e = diff_as(&t, &t, schema_rows, 2_500, 64, Align::Id)
                .unwrap_err()
                .to_string();
            assert!(e.contains("results.schema.json"), "{schema_rows}: {e}");
        }
    }

    /// The same comparison done the obvious way, whole tables in memory,
    /// matched by id: the events in table order and the counts.
    fn naive(old: &[(String, &str, f64, f64)], new: &[(String, &str, f64, f64)]) -> (Log, Counts) {
        let mut log = Log::default();
        let mut counts = Counts::default();
        for n in new {
            let Some(o) = old.iter().find(|r| r.0 == n.0) else {
                log.0.push(format!("+ {} {}", n.0, n.1));
                continue;
            };
            counts.compared += 1;
            if o.1 != n.1 {
                log.0.push(format!("~ {} {}→{}", n.0, o.1, n.1));
            }
            if o.2 != n.2 {
                log.0.push(format!("{} 0 {}→{}", n.0, o.2, n.2));
                counts.inputs_changed += 1;
            }
            if o.3 != n.3 && o.1 == "ok" && n.1 == "ok" {
                log.0.push(format!("{} 1 {}→{}", n.0, o.3, n.3));
            }
        }
        for o in old.iter().filter(|o| !new.iter().any(|n| n.0 == o.0)) {
            log.0.push(format!("- {} {}", o.0, o.1));
        }
        (log, counts)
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
        for kind in ["+ ", "- ", "~ "] {
            assert!(want.0.0.iter().any(|e| e.starts_with(kind)), "{kind}");
        }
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
        assert_eq!(naive(&old, &new).0.0.last().unwrap(), "- c200 ok");
    }

    #[test]
    fn equal_tables_have_no_changes() {
        let old = rows(0..50);
        let (log, counts) = diff(&table(&old), &table(&old), 4).unwrap();
        assert!(log.0.is_empty() && counts.compared == 50 && counts.inputs_changed == 0);
    }

    /// A sweep of `x` over `n` points of [1, 2] in row `r`, ids `r.001`…;
    /// y = x².
    fn sweep(n: usize, wobble: f64) -> Vec<(String, &'static str, f64, f64)> {
        (0..n)
            .map(|i| {
                let x = (1.0 + i as f64 / (n - 1) as f64) * (1.0 + wobble);
                (format!("r.{:03}", i + 1), "ok", x, x * x)
            })
            .collect()
    }

    /// A refined sweep (5 → 9 points, the new ones between the old) matched
    /// by inputs: the 5 common points compare equal though their ids moved
    /// and their x differ by an ulp or so; the 4 new ones are added. By id,
    /// every common id compares different x and y.
    #[test]
    fn a_refined_sweep_aligned_by_inputs_compares_its_common_points() {
        let old = sweep(5, 0.0);
        let new = sweep(9, 3e-16);
        assert_ne!(old[1].2, new[2].2, "the wobble moves x by an ulp");
        for per in [u64::MAX, 2] {
            let (log, counts) =
                diff_aligned(&table(&old), &table(&new), per, Align::Inputs).unwrap();
            assert_eq!(
                log.0,
                ["+ r.002 ok", "+ r.004 ok", "+ r.006 ok", "+ r.008 ok"],
                "{per}"
            );
            assert_eq!(counts.compared, 5);
        }
        let (log, counts) = diff(&table(&old), &table(&new), u64::MAX).unwrap();
        assert_eq!(counts.compared, 5);
        assert_eq!(counts.inputs_changed, 4, "r.002 … r.005 hold other points");
        assert!(log.0.iter().any(|e| e == "+ r.009 ok"));
        // Beyond the tolerance, points are different points: a wobble of
        // 1e-9 adds all 9 and removes all 5.
        let far = sweep(9, 1e-9);
        let (log, counts) = diff_aligned(&table(&old), &table(&far), 3, Align::Inputs).unwrap();
        assert_eq!(counts.compared, 0);
        assert_eq!(log.0.iter().filter(|e| e.starts_with("+ ")).count(), 9);
        assert_eq!(log.0.iter().filter(|e| e.starts_with("- ")).count(), 5);
    }

    /// Reordered rows and a changed output under inputs alignment: matched
    /// by (row, x), the change is reported on the new table's id, in new
    /// table order; a point in another row never matches.
    #[test]
    fn inputs_alignment_matches_by_row_and_value_in_any_order() {
        let old = sweep(6, 0.0);
        let mut new: Vec<_> = old.iter().rev().cloned().collect();
        for (k, r) in new.iter_mut().enumerate() {
            r.0 = format!("r.{:03}", k + 1);
        }
        new[2].3 += 1.0;
        new[5].0 = "q.001".into();
        let (log, counts) =
            diff_aligned(&table(&old), &table(&new), u64::MAX, Align::Inputs).unwrap();
        let y_old = old[3].3;
        assert_eq!(
            log.0,
            [
                format!("r.003 1 {y_old}→{}", y_old + 1.0),
                "+ q.001 ok".to_string(),
                "- r.001 ok".to_string()
            ]
        );
        assert_eq!(counts.compared, 5);
    }

    /// The inputs' tolerance is relative: 1e-13 apart is one point at any
    /// scale, 1e-9 apart two.
    #[test]
    fn input_numbers_match_within_a_relative_tolerance() {
        use std::cmp::Ordering::*;
        for x in [1e-6, 1.0, 1e6] {
            assert_eq!(number_order(x, x * (1.0 + 1e-13), true), Equal, "{x}");
            assert_eq!(number_order(x * (1.0 + 1e-13), x, true), Equal, "{x}");
            assert_eq!(number_order(x, x * (1.0 + 1e-9), true), Less, "{x}");
            assert_eq!(number_order(x * (1.0 + 1e-9), x, true), Greater, "{x}");
            assert_eq!(number_order(x, x * (1.0 + 1e-13), false), Less, "{x}");
        }
        assert_eq!(number_order(0.0, 1e-300, true), Less);
    }

    #[test]
    fn rows_of_case_ids() {
        for (id, row) in [
            ("fig2.03.117", "fig2"),
            ("disp.ab2.s00017", "disp"),
            ("disp.b00017", "disp"),
            ("becu.01", "becu"),
            ("plain", "plain"),
            ("v1.2a", "v1.2a"),
            ("a.sx", "a.sx"),
            (".5", ".5"),
            ("x.ab", "x.ab"),
        ] {
            assert_eq!(row_of(id.as_bytes()), row.as_bytes(), "{id}");
        }
    }

    #[test]
    fn events_survive_a_run_file() {
        let events = [
            Event::Added {
                case: b"a",
                status: b"ok",
            },
            Event::Removed {
                case: b"b",
                status: b"error",
            },
            Event::Status {
                case: b"c",
                old: b"ok",
                new: b"error",
                message: b"m",
            },
            Event::Cell {
                case: b"d",
                pair: 70_000,
                old: b"1",
                new: b"",
            },
        ];
        let mut rec = ByteRecord::new();
        for e in events {
            encode(&e, &mut rec);
            assert_eq!(decode_event(&rec), e);
        }
    }

    /// Every record as the csv crate reads it.
    fn csv_records(bytes: &[u8]) -> Result<Vec<Vec<Vec<u8>>>, String> {
        let mut r = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(bytes);
        r.byte_records()
            .map(|rec| {
                rec.map(|rec| rec.iter().map(<[u8]>::to_vec).collect())
                    .map_err(|e| e.to_string())
            })
            .collect()
    }

    /// Every record as [`Table`] reads it (header included), or its error.
    fn table_records(bytes: &[u8], width: usize) -> Result<Vec<Vec<Vec<u8>>>, String> {
        let mut s = schema(0);
        s.columns.truncate(width);
        let header: Vec<String> = s.columns.iter().map(|c| c.header()).collect();
        let mut full = header.join(",").into_bytes();
        full.extend_from_slice(b"\r\n");
        full.extend_from_slice(bytes);
        s.rows = u64::MAX;
        let mut t = Table::new(Path::new("t.csv"), &full[..], &s).map_err(|e| e.to_string())?;
        let mut out = vec![header.iter().map(|h| h.as_bytes().to_vec()).collect()];
        let mut rec = ByteRecord::new();
        while t.next_record().map_err(|e| e.to_string())? {
            t.fields(&mut rec);
            out.push(rec.iter().map(<[u8]>::to_vec).collect());
        }
        Ok(out)
    }

    /// Quoted fields with commas, quotes and newlines, CRLF and LF, blank
    /// lines, no newline at the end, a byte-order mark: the records and
    /// fields are the csv crate's, and identical records stay identical
    /// bytes after a quoted one (the CRLF the parser left half read).
    #[test]
    fn records_are_the_csv_crates() {
        for body in [
            &b"a,1\r\nb,2\r\n"[..],
            b"a,1\nb,2",
            b"\"a,\"\"x\"\"\",1\r\nb,2\r\nc,3\r\n",
            b"\"multi\r\nline\",1\r\n\r\nb,\"2\"\n\nc,3",
            b"a,1\r\n\r\n\r\nb,2\r\n",
            b"\"q\",1\r",
        ] {
            let want = csv_records(&[&b"case,solver\r\n"[..], body].concat()).unwrap();
            assert_eq!(
                table_records(body, 2).unwrap(),
                want,
                "{}",
                String::from_utf8_lossy(body)
            );
        }
        // After a quoted record the fast path resumes: raw bytes compare.
        let s = schema(2);
        let t =
            b"case,solver,status,message,x [-],y [-]\r\nq,s,error,\"a, b\",1,2\r\nr,s,ok,,1,2\r\n";
        let mut table = Table::new(Path::new("t"), &t[..], &s).unwrap();
        assert!(table.next_row().unwrap() && table.parsed);
        assert!(table.next_row().unwrap() && !table.parsed);
        assert_eq!(table.raw(), b"r,s,ok,,1,2\r\n");
        assert!(!table.next_row().unwrap());
        // A byte-order mark before the header is skipped.
        let bom = [&b"\xef\xbb\xbf"[..], &t[..]].concat();
        assert!(Table::new(Path::new("t"), &bom[..], &s).is_ok());
    }

    proptest::proptest! {
        /// Random tables of quoted and plain fields (commas, quotes, CR,
        /// LF inside), CRLF or LF, blank lines: read as the csv crate reads
        /// them, or refused where it refuses a ragged row.
        #[test]
        fn records_match_the_csv_crate(
            rows in proptest::collection::vec(
                proptest::collection::vec("[a-c,\"\r\n]{0,4}", 3), 0..12),
            crlf in proptest::bool::ANY,
            blank in 0usize..12,
            chunked in proptest::bool::ANY,
        ) {
            let mut body = Vec::new();
            for (k, row) in rows.iter().enumerate() {
                let fields: Vec<String> = row.iter().map(|f| {
                    if f.contains([',', '"', '\r', '\n']) || f.is_empty() && k % 2 == 0 {
                        format!("\"{}\"", f.replace('"', "\"\""))
                    } else {
                        f.clone()
                    }
                }).collect();
                body.extend_from_slice(fields.join(",").as_bytes());
                body.extend_from_slice(if crlf { b"\r\n" } else { b"\n" });
                if k == blank {
                    body.extend_from_slice(b"\r\n");
                }
            }
            let header = b"case,solver,status\r\n";
            let want = csv_records(&[&header[..], &body].concat());
            let got = if chunked {
                // Through a reader that gives 3 bytes at a time.
                struct Slow<'a>(&'a [u8]);
                impl Read for Slow<'_> {
                    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
                        let n = buf.len().min(3).min(self.0.len());
                        buf[..n].copy_from_slice(&self.0[..n]);
                        self.0 = &self.0[n..];
                        Ok(n)
                    }
                }
                let mut s = schema(u64::MAX);
                s.columns.truncate(3);
                let full = [&header[..], &body].concat();
                let mut t = Table::new(Path::new("t"), Slow(&full), &s).unwrap();
                let mut out = vec![vec![b"case".to_vec(), b"solver".to_vec(), b"status".to_vec()]];
                let mut rec = ByteRecord::new();
                let mut err = None;
                loop {
                    match t.next_record() {
                        Ok(true) => {
                            t.fields(&mut rec);
                            out.push(rec.iter().map(<[u8]>::to_vec).collect());
                        }
                        Ok(false) => break,
                        Err(e) => {
                            err = Some(e.to_string());
                            break;
                        }
                    }
                }
                err.map_or(Ok(out), Err)
            } else {
                table_records(&body, 3)
            };
            match (want, got) {
                (Ok(w), Ok(g)) => proptest::prop_assert_eq!(w, g),
                (Err(_), Err(_)) => {}
                (w, g) => proptest::prop_assert!(false, "csv {:?}, table {:?}", w, g),
            }
        }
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
            diff_as(t, t, rows, rows, 10, Align::Id)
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
