//! Reading a big CSV matrix on every core: the rows after the header are cut
//! into pieces at line starts, each piece is read by its own [`Parser`], and
//! the pieces' cases are joined in file order.
//!
//! A cut is a guess: a line break inside a quoted field does not end a
//! record, and a piece that starts there reads nonsense. So no cut is
//! trusted until the piece before it has been read: a piece is kept only if
//! the first record it read starts exactly where the previous piece's
//! reader found its next record. Both readers are then at the start of the
//! same record (csv-core's `StartRecord` state, after the same blank and
//! comment lines), so the piece read what a sequential reader would have. A
//! piece that fails the check is read again from the true position. The
//! result is that of [`Parser::read_records`] over the whole body, by
//! construction; a property test checks it against that reader with pieces
//! of a few bytes.
//!
//! Every CSV body is read this way, a small one as a single piece, so that
//! ids are checked by one sort of their hashes at the end (no table per id).
//! Problems are left to the sequential reader: when a trusted piece reports
//! an error, two cases share an id, or the pieces' sweeps together expand to
//! more than `--max-cases`, the pieces are dropped and the file is read
//! again from its header on one core, so the error reported is the first in
//! file order with its exact line and column, worded as always.

use super::*;
use rayon::prelude::*;
use std::sync::Arc;
use std::sync::atomic::AtomicUsize;

/// Bytes of the body a piece holds (the last piece of a window may be
/// shorter). Big enough that a piece's fixed costs (a parser, a reader, the
/// solvers bound once more) vanish beside its rows; small enough that a
/// window of pieces in flight stays a few megabytes.
pub(super) const PIECE_BYTES: usize = 1 << 20;

/// Pieces read at once per thread: the cases of a window are joined before
/// the next window starts, which bounds the memory held in pieces.
const PIECES_PER_THREAD: usize = 4;

/// How far [`Parser::read_records`] reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Until {
    /// Up to and including the header row.
    Header,
    /// Up to the first record that starts at or after this byte.
    Before(usize),
    /// To the end of the text.
    End,
}

/// Where a reader stopped: the byte where the first record it did not read
/// starts (past blank and `#` comment lines), and that byte's line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Stopped {
    pub next: usize,
    pub line: u64,
}

/// Where the record a reader at the start of a record (at `byte`) reads
/// actually starts: past the line ends and the `#` comment lines csv-core
/// skips in its `StartRecord` state (a comment runs to `\n`).
pub(super) fn record_start(bytes: &[u8], mut byte: usize) -> usize {
    loop {
        match bytes.get(byte) {
            Some(b'\r' | b'\n') => byte += 1,
            Some(b'#') => {
                byte = memchr::memchr(b'\n', &bytes[byte..]).map_or(bytes.len(), |i| byte + i + 1);
            }
            _ => return byte,
        }
    }
}

/// A piece of the body as one [`Parser`] read it.
struct Piece<'a> {
    /// Where its reader started, assumed to be the start of a record.
    from: usize,
    parser: Parser<'a>,
    result: Result<Stopped, FileError>,
}

impl<'a> Parser<'a> {
    /// A parser for a piece of this one's body: the same file, header and
    /// directives, no cases, no solvers bound yet, and no duplicate check
    /// (the joined cases are checked at once).
    fn piece_parser(&self, shared_sweeps: &Arc<AtomicUsize>) -> Parser<'a> {
        Parser {
            path: self.path,
            source: self.source,
            dialect: self.dialect,
            limits: self.limits,
            registry: self.registry,
            directives: self.directives.clone(),
            warnings: Vec::new(),
            solvers: Vec::new(),
            bindings: Vec::new(),
            header: self.header.clone(),
            cases: Cases::default(),
            sample_groups: Vec::new(),
            ids: HashMap::new(),
            id_collisions: Vec::new(),
            given: Vec::new(),
            gives: Vec::new(),
            values: Vec::new(),
            header_line_no: self.header_line_no,
            correlation: self.correlation.clone(),
            piece_bytes: self.piece_bytes,
            pieces: 0,
            in_piece: Some(shared_sweeps.clone()),
        }
    }

    /// Read one piece from `from` (on `line`) to the first record at or
    /// after `stop`.
    fn read_piece(
        &self,
        bytes: &'a [u8],
        from: usize,
        line: u64,
        stop: Until,
        shared: &Arc<AtomicUsize>,
        r: &Reserved,
    ) -> Piece<'a> {
        let mut parser = self.piece_parser(shared);
        let mut reserved = Some(*r);
        let result = parser.read_records(bytes, from, line, stop, &mut reserved);
        Piece {
            from,
            parser,
            result,
        }
    }

    /// Read the body (from `body`) in pieces on every core; a body under two
    /// pieces, or a run on one core, as one piece. `false` when the body is
    /// still to be read (not CSV text, `piece_bytes` 0 — the sequential
    /// reader, which tests compare with — or a problem the sequential reader
    /// reports); the parser's cases are then as they were.
    pub(super) fn rows_in_parallel(
        &mut self,
        bytes: &'a [u8],
        body: Stopped,
        r: &Reserved,
    ) -> bool {
        // A small body, or one core, is one piece all the same: a piece checks
        // ids once at the end (a sort of their hashes), where the sequential
        // reader keeps a table entry per id as it goes — 16 B a case and more
        // while the table grows, which for a sweep row of 10⁷ cases was more
        // than the cases themselves.
        let threads = rayon::current_num_threads().max(1);
        let piece = self.piece_bytes;
        if piece == 0 || !matches!(self.source, Source::Text { .. }) {
            return false;
        }
        // The cuts: the line start at or after every `piece` bytes, each
        // with its line (counted from the previous cut).
        let mut cuts: Vec<(usize, u64)> = vec![(body.next, body.line)];
        while let Some(&(at, line)) = cuts.last() {
            let Some(nl) = bytes
                .get(at + piece..)
                .and_then(|rest| memchr::memchr(b'\n', rest))
            else {
                break;
            };
            let cut = at + piece + nl + 1;
            if cut >= bytes.len() {
                break;
            }
            cuts.push((cut, line + count_newlines(&bytes[at..cut])));
        }
        let shared = Arc::new(AtomicUsize::new(0));
        let stop_of = |k: usize| {
            cuts.get(k + 1)
                .map_or(Until::End, |&(c, _)| Until::Before(c))
        };
        // Where the next record truly starts, and its line.
        let mut next = Stopped {
            next: record_start(bytes, body.next),
            line: body.line + count_newlines(&bytes[body.next..record_start(bytes, body.next)]),
        };
        let window = threads * PIECES_PER_THREAD;
        let ok = (|| {
            for first in (0..cuts.len()).step_by(window) {
                let last = (first + window).min(cuts.len());
                let pieces: Vec<Piece<'a>> = (first..last)
                    .into_par_iter()
                    .map(|k| self.read_piece(bytes, cuts[k].0, cuts[k].1, stop_of(k), &shared, r))
                    .collect();
                for (k, mut piece) in (first..last).zip(pieces) {
                    if record_start(bytes, piece.from) != next.next {
                        // The cut fell inside a quoted field: read the piece
                        // again from where its first record truly starts.
                        piece =
                            self.read_piece(bytes, next.next, next.line, stop_of(k), &shared, r);
                    }
                    let Ok(stopped) = piece.result else {
                        return false;
                    };
                    next = stopped;
                    self.absorb(piece.parser);
                    if self.cases.len() > self.limits.max_cases {
                        return false;
                    }
                }
            }
            !self.has_duplicate()
        })();
        if ok {
            self.pieces = cuts.len();
        } else {
            self.cases = Cases::default();
            self.solvers.clear();
            self.bindings.clear();
            self.gives.clear();
            self.sample_groups.clear();
        }
        ok
    }

    /// Append a piece's cases, solvers and sample groups to this parser's.
    fn absorb(&mut self, piece: Parser<'a>) {
        let to_ours: Vec<usize> = piece
            .solvers
            .into_iter()
            .zip(piece.bindings)
            .map(|(solver, binding)| {
                match self.solvers.iter().position(|s| s.name() == solver.name()) {
                    Some(i) => i,
                    None => {
                        self.solvers.push(solver);
                        self.bindings.push(binding);
                        self.solvers.len() - 1
                    }
                }
            })
            .collect();
        for (k, g) in piece.gives.iter().enumerate() {
            let ours = to_ours[k];
            if self.gives.len() <= ours {
                self.gives.resize_with(ours + 1, || Gives::new(0));
            }
            if self.gives[ours].rows == 0 {
                self.gives[ours] = g.clone();
            } else {
                self.gives[ours].join(g);
            }
        }
        let base = self.cases.len();
        self.cases.append(piece.cases, &to_ours);
        self.sample_groups
            .extend(piece.sample_groups.into_iter().map(|mut g| {
                g.first += base;
                g.solver = to_ours[g.solver];
                g
            }));
    }

    /// Whether two cases share an id. Hashes on every core and a sort of
    /// the hashes: no table per id. Only the ids of hashes that occur twice
    /// are compared, sorted by their text, so a file crafted for FNV
    /// collisions costs a sort, not a square.
    fn has_duplicate(&self) -> bool {
        let cases = &self.cases;
        let hash = |i: usize| crate::format::fnv1a(cases.id(i).as_bytes());
        let mut hashes: Vec<u64> = (0..cases.len()).into_par_iter().map(hash).collect();
        hashes.par_sort_unstable();
        let mut twice: Vec<u64> = hashes
            .windows(2)
            .filter(|w| w[0] == w[1])
            .map(|w| w[0])
            .collect();
        drop(hashes);
        if twice.is_empty() {
            return false;
        }
        twice.dedup();
        let mut ids: Vec<&str> = (0..cases.len())
            .filter(|&i| twice.binary_search(&hash(i)).is_ok())
            .map(|i| cases.id(i))
            .collect();
        ids.sort_unstable();
        ids.windows(2).any(|w| w[0] == w[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// What a test compares of a parse: every case to the bit, the sample
    /// groups, solvers, input columns and warnings; or the error as printed.
    fn outcome(r: &Result<(Matrix, usize), FileError>) -> String {
        match r {
            Ok((m, _)) => format!(
                "{:?}",
                (
                    m.cases.iter().map(|c| format!("{c:?}")).collect::<Vec<_>>(),
                    &m.sample_groups,
                    m.solvers
                        .iter()
                        .map(|s| s.name().to_string())
                        .collect::<Vec<_>>(),
                    m.columns
                        .iter()
                        .map(|c| c.name.to_string())
                        .collect::<Vec<_>>(),
                    &m.warnings,
                )
            ),
            Err(e) => format!("error: {e}"),
        }
    }

    fn parse_both(text: &str, piece: usize, max_cases: usize) -> (String, String, usize, usize) {
        let limits = Limits {
            max_cases,
            ..Limits::default()
        };
        let path = Path::new("m.csv");
        let registry = Catalogue::builtin();
        let one = parse_text(path, text.as_bytes(), &limits, &registry, 0);
        // Four threads whatever the machine, so the pieces are read apart.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(4)
            .build()
            .unwrap();
        let many = pool.install(|| parse_text(path, text.as_bytes(), &limits, &registry, piece));
        let cases = one.as_ref().map_or(0, |(m, _)| m.cases.len());
        let pieces = many.as_ref().map_or(0, |(_, p)| *p);
        (outcome(&one), outcome(&many), cases, pieces)
    }

    /// One line of a generated matrix (ids are numbered as they are drawn).
    fn line() -> impl Strategy<Value = String> {
        let cell = prop::sample::select(vec![
            "1",
            "2.5",
            "1;2",
            "lin:1:3:3",
            "",
            "x",
            "-1",
            "\"3\"",
            "\"1;\n2\"",
            "\"2,5\"",
            "normal:2:0.1",
            "uniform:1:3",
        ]);
        let id = prop::sample::select(vec![
            "c",
            "\"q\n#not a comment, \"\"quoted\"\"\"",
            "\"r\r\n,\n\"",
            "dup",
            "\"#h\"",
        ]);
        prop_oneof![
            6 => (id, cell.clone(), cell, prop::bool::weighted(0.1)).prop_map(|(id, n, tf, extra)| {
                format!("{id}@,parachute.linear,{n},{tf}{}", if extra { ",9" } else { "" })
            }),
            1 => prop::sample::select(vec!["1000", "\"20000\"", "lin:0:3000:3", "x"])
                .prop_map(|h| format!("a@,atmosphere.us1976,,,{h}")),
            1 => prop::sample::select(vec![
                "# a comment with an odd quote \" and a comma,",
                "#",
                "",
                "   ",
                ",,,,",
            ])
            .prop_map(str::to_string),
        ]
    }

    fn matrix() -> impl Strategy<Value = (String, usize, usize)> {
        (
            prop::collection::vec(line(), 1..40),
            prop::bool::ANY,
            1usize..48,
            prop::sample::select(vec![30usize, 1000]),
            prop::bool::weighted(0.7),
        )
            .prop_map(|(lines, crlf, piece, max_cases, sampled)| {
                let nl = if crlf { "\r\n" } else { "\n" };
                // Distribution cells need `# samples:`; without it they are
                // an error, which both readers must report alike.
                let samples = if sampled {
                    format!("# samples: 3{nl}")
                } else {
                    String::new()
                };
                let mut text =
                    format!("# title: t{nl}{samples}case,solver,n [-],tf_T [-],altitude [m]{nl}");
                for (i, l) in lines.iter().enumerate() {
                    // Unique ids but for `dup`, which every `dup` row shares.
                    let l = l.replace("dup@", "dup").replace('@', &i.to_string());
                    // parachute.linear rows end with an empty altitude, or
                    // (`extra`) a value there, which is an error.
                    let l = if l.contains("atmosphere") || l.ends_with(",9") {
                        l
                    } else {
                        l + ","
                    };
                    text.push_str(&l);
                    text.push_str(nl);
                }
                (text, piece, max_cases)
            })
    }

    /// Which rows give a parameter is joined across pieces: a required
    /// value given only by the last row passes, one given by no row is the
    /// same file error, naming every row of the solver.
    #[test]
    fn what_rows_give_is_joined_across_pieces() {
        let rows = |last_n: &str| {
            let mut text = String::from("case,solver,n,tf_T\n");
            for i in 0..200 {
                text.push_str(&format!("c{i},parachute.linear,,1\n"));
            }
            text.push_str(&format!("last,parachute.linear,{last_n},1\n"));
            text
        };
        let (one, many, _, pieces) = parse_both(&rows("2"), 256, 1000);
        assert!(pieces > 2, "read in pieces");
        assert!(!one.starts_with("error"), "{one}");
        assert_eq!(one, many);
        let (one, many, _, _) = parse_both(&rows(""), 256, 1000);
        assert!(one.contains("no parachute.linear row gives `n`"), "{one}");
        assert!(one.contains("its 201 rows (lines 2 to 202)"), "{one}");
        assert_eq!(one, many);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// Cut anywhere, read apart and joined, a file reads as it does on
        /// one core: the same cases to the bit, or the same first error.
        #[test]
        fn pieces_read_as_the_sequential_reader((text, piece, max_cases) in matrix()) {
            let (one, many, cases, pieces) = parse_both(&text, piece, max_cases);
            prop_assert_eq!(&one, &many, "piece {} bytes\n{}", piece, text);
            // A file that reads without a problem is read in pieces (a small
            // one as one piece), unless its sweeps come close to the case
            // limit (then the shared count may send it to the sequential
            // reader).
            if !one.starts_with("error") && 2 * cases <= max_cases {
                prop_assert!(pieces > 0, "read sequentially\n{}", text);
            }
        }
    }
    #[test]
    fn a_sweep_row_is_one_piece_and_a_duplicate_it_makes_is_found_in_file_order() {
        let registry = Catalogue::builtin();
        let limits = Limits::default();
        let path = Path::new("m.csv");
        let read = |text: &str| parse_text(path, text.as_bytes(), &limits, &registry, PIECE_BYTES);
        let sweep = "case,solver,n,tf_T\nrow,parachute.linear,2,lin:0.1:3:5000\n";
        let (m, pieces) = read(sweep).unwrap();
        assert_eq!((m.cases.len(), pieces), (5000, 1), "read as one piece");
        // `row.0007` comes from the sweep on line 2 and again on line 3: the
        // error is the sequential reader's, at line 3, naming line 2.
        let dup = format!("{sweep}row.0007,parachute.linear,1,1\nbad,parachute.linear,x,1\n");
        let e = read(&dup).unwrap_err().to_string();
        assert!(
            e.contains("duplicate case id") && e.contains("first used on line 2"),
            "{e}"
        );
        assert!(e.contains(":3:"), "{e}");
        let seq = parse_text(path, dup.as_bytes(), &limits, &registry, 0).unwrap_err();
        assert_eq!(e, seq.to_string());
    }
}
