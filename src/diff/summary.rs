//! What a reviewer reads first: the differences of one matrix summarised by
//! pattern, in memory bounded by the number of patterns, not of cases.
//!
//! * Inputs: grouped by (column, old → new), each with its case count and a
//!   compressed id list (`becu.01 … becu.40`).
//! * Outputs (and statistics): per column, the cases changed, the largest
//!   absolute and relative change and the case of each, the direction (all
//!   up, all down, mixed) and the largest few changes as examples.
//! * Added and removed cases: per matrix row; status changes: per
//!   (old → new).
//!
//! A [`Builder`] receives the differences one at a time, in table order
//! ([`super::stream::Events`]), and can copy each to the full list
//! ([`super::list::FullList`]).

use super::list::{FullList, Kind};
use super::read::{ReadError, Value};
use super::stream::{Event, Events, Pair, row_of};
use super::{Change, cell_change};
use crate::format::results::Role;
use std::collections::{BinaryHeap, HashMap};

/// Runs of consecutive ids kept per id list; the rest are counted.
pub const MAX_RUNS: usize = 3;

/// Distinct groups kept per list (input changes of one column, rows with
/// added cases, …): a regridded sweep read by id makes one group per case,
/// and 10⁷ of them must not be held. Cases beyond are counted.
pub const MAX_GROUPS: usize = 10_000;

/// Case ids, compressed into runs of consecutive table positions: the first
/// [`MAX_RUNS`] runs are kept, the other ids counted.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Ids {
    runs: Vec<IdRun>,
    /// Ids in all, shown or not.
    pub count: u64,
    /// Position of the last id pushed, and whether its run is still shown
    /// (so a later consecutive id extends it).
    last: Option<(u64, bool)>,
}

#[derive(Debug, Clone, PartialEq)]
struct IdRun {
    first: String,
    last: String,
    len: u64,
}

impl Ids {
    pub fn push(&mut self, seq: u64, id: &[u8]) {
        self.count += 1;
        let id = || String::from_utf8_lossy(id).into_owned();
        let continues = matches!(self.last, Some((prev, true)) if prev + 1 == seq);
        let shown = if continues && let Some(run) = self.runs.last_mut() {
            run.last = id();
            run.len += 1;
            true
        } else if self.runs.len() < MAX_RUNS {
            let first = id();
            self.runs.push(IdRun {
                last: first.clone(),
                first,
                len: 1,
            });
            true
        } else {
            false
        };
        self.last = Some((seq, shown));
    }

    /// `becu.01 … becu.40`, `a.1, a.2, b.07 … b.09 and 12 more`.
    pub fn text(&self) -> String {
        let parts: Vec<String> = self
            .runs
            .iter()
            .map(|r| match r.len {
                1 => r.first.clone(),
                2 => format!("{}, {}", r.first, r.last),
                _ => format!("{} … {}", r.first, r.last),
            })
            .collect();
        let shown: u64 = self.runs.iter().map(|r| r.len).sum();
        let mut s = parts.join(", ");
        if self.count > shown {
            s.push_str(&format!(" and {} more", self.count - shown));
        }
        s
    }
}

/// Groups by key, at most [`MAX_GROUPS`] of them, in order of first
/// appearance; cases of further keys are counted in `more_cases`.
#[derive(Debug, Clone, PartialEq)]
pub struct Grouped<G> {
    pub groups: Vec<G>,
    /// Cases of the keys beyond the cap.
    pub more_cases: u64,
    index: HashMap<Vec<u8>, usize>,
}

impl<G> Default for Grouped<G> {
    fn default() -> Self {
        Grouped {
            groups: Vec::new(),
            more_cases: 0,
            index: HashMap::new(),
        }
    }
}

impl<G> Grouped<G> {
    /// The group of `key`, made when new; `None` (counted) past the cap.
    fn entry(&mut self, key: &[u8], make: impl FnOnce() -> G) -> Option<&mut G> {
        let at = match self.index.get(key) {
            Some(&k) => k,
            None if self.groups.len() < MAX_GROUPS => {
                self.groups.push(make());
                self.index.insert(key.to_vec(), self.groups.len() - 1);
                self.groups.len() - 1
            }
            None => {
                self.more_cases += 1;
                return None;
            }
        };
        Some(&mut self.groups[at])
    }

    pub fn is_empty(&self) -> bool {
        self.groups.is_empty() && self.more_cases == 0
    }

    /// Groups beyond the cap count as one each for ordering: the groups
    /// sorted by a key, largest first (a stable sort keeps first appearance
    /// among equals).
    fn sort_by_count(&mut self, count: impl Fn(&G) -> u64) {
        self.groups.sort_by_key(|g| std::cmp::Reverse(count(g)));
        self.index.clear();
    }
}

/// The cases of one matrix row added (or removed).
#[derive(Debug, Clone, PartialEq)]
pub struct RowCases {
    pub row: String,
    pub ids: Ids,
}

/// Cases whose status went from `old` to `new`.
#[derive(Debug, Clone, PartialEq)]
pub struct StatusGroup {
    pub old: String,
    pub new: String,
    /// The failing side's message of the first such case.
    pub message: String,
    pub ids: Ids,
}

/// Cases whose input went from `old` to `new`.
#[derive(Debug, Clone, PartialEq)]
pub struct InputGroup {
    pub old: Value,
    pub new: Value,
    pub ids: Ids,
}

/// The changes of one input column.
#[derive(Debug, Clone, PartialEq)]
pub struct InputColumn {
    /// `name [unit]`.
    pub column: String,
    pub cases: u64,
    pub groups: Grouped<InputGroup>,
    /// Position among the compared columns (the schema's order).
    order: usize,
}

/// Where a column's largest change occurs.
#[derive(Debug, Clone, PartialEq)]
pub struct Extreme {
    pub value: f64,
    pub case: String,
    pub old: Value,
    pub new: Value,
}

/// One change shown as an example.
#[derive(Debug, Clone, PartialEq)]
pub struct Example {
    pub case: String,
    pub old: Value,
    pub new: Value,
    pub abs: Option<f64>,
    pub rel: Option<f64>,
}

/// The changes of one output column (or statistic).
#[derive(Debug, Clone, PartialEq)]
pub struct OutputColumn {
    pub column: String,
    pub cases: u64,
    /// Numbers that grew, shrank; changes that are not between two numbers
    /// (a value that became empty, a changed choice).
    pub up: u64,
    pub down: u64,
    pub other: u64,
    pub max_abs: Option<Extreme>,
    pub max_rel: Option<Extreme>,
    /// The largest changes, largest first (non-numeric changes first of
    /// all: a value that vanished outranks any number), ties in table order.
    pub examples: Vec<Example>,
    heap: Heap,
    order: usize,
}

/// The examples' heap while the column is built; empty once finished, so
/// columns compare by what they show.
#[derive(Debug, Clone, Default)]
struct Heap(BinaryHeap<Ranked>);

impl PartialEq for Heap {
    fn eq(&self, other: &Self) -> bool {
        self.0.len() == other.0.len()
    }
}

impl OutputColumn {
    fn new(column: String, order: usize) -> Self {
        OutputColumn {
            column,
            cases: 0,
            up: 0,
            down: 0,
            other: 0,
            max_abs: None,
            max_rel: None,
            examples: Vec::new(),
            heap: Heap::default(),
            order,
        }
    }

    /// "all up", "all down", "mixed: 3 up, 2 down", with the non-numeric
    /// changes after.
    pub fn direction(&self) -> String {
        let numeric = match (self.up, self.down) {
            (0, 0) => String::new(),
            (_, 0) => "all up".into(),
            (0, _) => "all down".into(),
            (u, d) => format!("mixed: {u} up, {d} down"),
        };
        match (numeric.is_empty(), self.other) {
            (_, 0) => numeric,
            (true, n) => format!("{n} not numeric"),
            (false, n) => format!("{numeric}, {n} not numeric"),
        }
    }

    fn add(&mut self, seq: u64, case: &[u8], old: Value, new: Value, limit: usize) {
        self.cases += 1;
        match (&old, &new) {
            (Value::Number(a), Value::Number(b)) if b > a => self.up += 1,
            (Value::Number(_), Value::Number(_)) => self.down += 1,
            _ => self.other += 1,
        }
        let (abs, rel) = magnitudes(&old, &new);
        let text = || String::from_utf8_lossy(case).into_owned();
        for (value, slot) in [(abs, &mut self.max_abs), (rel, &mut self.max_rel)] {
            if let Some(v) = value
                && slot.as_ref().is_none_or(|e| v > e.value)
            {
                *slot = Some(Extreme {
                    value: v,
                    case: text(),
                    old: old.clone(),
                    new: new.clone(),
                });
            }
        }
        let rank = rel.unwrap_or(f64::INFINITY);
        // Positions only grow, so a later change enters only when larger.
        let enters = self.heap.0.len() < limit || self.heap.0.peek().is_some_and(|w| rank > w.rank);
        if limit > 0 && enters {
            self.heap.0.push(Ranked {
                rank,
                seq,
                example: Example {
                    case: text(),
                    old,
                    new,
                    abs,
                    rel,
                },
            });
            if self.heap.0.len() > limit {
                self.heap.0.pop();
            }
        }
    }

    fn finish(&mut self) {
        let mut v = std::mem::take(&mut self.heap).0.into_vec();
        v.sort();
        self.examples = v.into_iter().map(|r| r.example).collect();
    }
}

/// An example in the heap that keeps a column's `limit` largest changes:
/// ordered best first (larger rank, then earlier in the table), so the
/// heap's top — its greatest — is the worst kept.
#[derive(Debug, Clone, PartialEq)]
struct Ranked {
    rank: f64,
    seq: u64,
    example: Example,
}

impl Eq for Ranked {}

impl Ord for Ranked {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        other
            .rank
            .total_cmp(&self.rank)
            .then(self.seq.cmp(&other.seq))
    }
}

impl PartialOrd for Ranked {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

/// The differences of one matrix, by pattern.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Summary {
    pub added: Grouped<RowCases>,
    pub removed: Grouped<RowCases>,
    pub status: Grouped<StatusGroup>,
    pub inputs: Vec<InputColumn>,
    pub outputs: Vec<OutputColumn>,
    pub statistics: Vec<OutputColumn>,
    /// Cells: inputs and outputs that differ, statistics that differ.
    pub input_cells: u64,
    pub output_cells: u64,
}

impl Summary {
    pub fn cases_added(&self) -> u64 {
        ids_total(&self.added)
    }
    pub fn cases_removed(&self) -> u64 {
        ids_total(&self.removed)
    }
    pub fn status_changes(&self) -> u64 {
        self.status.groups.iter().map(|g| g.ids.count).sum::<u64>() + self.status.more_cases
    }
    pub fn statistic_changes(&self) -> u64 {
        self.statistics.iter().map(|c| c.cases).sum()
    }
    /// Input groups kept (distinct (column, old → new) changes).
    pub fn input_groups(&self) -> u64 {
        self.inputs
            .iter()
            .map(|c| c.groups.groups.len() as u64 + c.groups.more_cases)
            .sum()
    }

    /// Differences counted: cases added and removed, status changes, cells
    /// and statistics.
    pub fn count(&self) -> u64 {
        self.cases_added()
            + self.cases_removed()
            + self.status_changes()
            + self.input_cells
            + self.output_cells
            + self.statistic_changes()
    }

    pub fn is_empty(&self) -> bool {
        self.count() == 0
    }
}

fn ids_total(g: &Grouped<RowCases>) -> u64 {
    g.groups.iter().map(|r| r.ids.count).sum::<u64>() + g.more_cases
}

/// Builds a [`Summary`] from the differences of one matrix, in table order,
/// copying each to the full list when there is one.
pub struct Builder<'a> {
    matrix: String,
    pairs: Vec<Pair>,
    /// Examples kept per column.
    limit: usize,
    summary: Summary,
    /// Pair → index into `summary.inputs` or `summary.outputs`.
    slot: Vec<Option<usize>>,
    list: Option<&'a mut FullList>,
    key: Vec<u8>,
}

impl<'a> Builder<'a> {
    pub fn new(
        matrix: &str,
        pairs: Vec<Pair>,
        limit: usize,
        list: Option<&'a mut FullList>,
    ) -> Self {
        Builder {
            matrix: matrix.to_string(),
            slot: vec![None; pairs.len()],
            pairs,
            limit,
            summary: Summary::default(),
            list,
            key: Vec::new(),
        }
    }

    /// A changed statistic (`stats.csv`: case `ROW/OUTPUT`, column
    /// `stats:NAME`), after the table's differences.
    pub fn statistic(&mut self, seq: u64, c: &Change) -> Result<(), ReadError> {
        if let Some(list) = self.list.as_deref_mut() {
            list.change(&self.matrix, Kind::Statistic, c)?;
        }
        let s = &mut self.summary.statistics;
        let at = match s.iter().position(|o| o.column == c.column) {
            Some(k) => k,
            None => {
                s.push(OutputColumn::new(c.column.clone(), s.len()));
                s.len() - 1
            }
        };
        s[at].add(
            seq,
            c.case.as_bytes(),
            c.old.clone(),
            c.new.clone(),
            self.limit,
        );
        Ok(())
    }

    /// The summary, its lists in schema order and groups largest first.
    pub fn finish(mut self) -> Summary {
        let s = &mut self.summary;
        s.inputs.sort_by_key(|c| c.order);
        s.outputs.sort_by_key(|c| c.order);
        for c in s.outputs.iter_mut().chain(&mut s.statistics) {
            c.finish();
        }
        for c in &mut s.inputs {
            c.groups.sort_by_count(|g| g.ids.count);
        }
        s.added.sort_by_count(|g| g.ids.count);
        s.removed.sort_by_count(|g| g.ids.count);
        s.status.sort_by_count(|g| g.ids.count);
        self.summary
    }

    fn row_cases(g: &mut Grouped<RowCases>, seq: u64, case: &[u8]) {
        let row = row_of(case);
        if let Some(r) = g.entry(row, || RowCases {
            row: String::from_utf8_lossy(row).into_owned(),
            ids: Ids::default(),
        }) {
            r.ids.push(seq, case);
        }
    }
}

impl Events for Builder<'_> {
    fn event(&mut self, seq: u64, e: Event<'_>) -> Result<(), ReadError> {
        if let Some(list) = self.list.as_deref_mut() {
            list.event(&self.matrix, &self.pairs, e)?;
        }
        let s = &mut self.summary;
        match e {
            Event::Added { case, .. } => Self::row_cases(&mut s.added, seq, case),
            Event::Removed { case, .. } => Self::row_cases(&mut s.removed, seq, case),
            Event::Status {
                case,
                old,
                new,
                message,
            } => {
                group_key(&mut self.key, old, new);
                let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
                if let Some(g) = s.status.entry(&self.key, || StatusGroup {
                    old: text(old),
                    new: text(new),
                    message: text(message),
                    ids: Ids::default(),
                }) {
                    g.ids.push(seq, case);
                }
            }
            Event::Cell {
                case,
                pair,
                old,
                new,
            } => {
                let p = &self.pairs[pair];
                let (va, vb) = (Value::parse(old, p.role), Value::parse(new, p.role));
                if p.role == Role::Input {
                    s.input_cells += 1;
                    let at = *self.slot[pair].get_or_insert_with(|| {
                        s.inputs.push(InputColumn {
                            column: p.header.clone(),
                            cases: 0,
                            groups: Grouped::default(),
                            order: pair,
                        });
                        s.inputs.len() - 1
                    });
                    let column = &mut s.inputs[at];
                    column.cases += 1;
                    group_key(&mut self.key, old, new);
                    if let Some(g) = column.groups.entry(&self.key, || InputGroup {
                        old: va,
                        new: vb,
                        ids: Ids::default(),
                    }) {
                        g.ids.push(seq, case);
                    }
                } else {
                    s.output_cells += 1;
                    let at = *self.slot[pair].get_or_insert_with(|| {
                        s.outputs.push(OutputColumn::new(p.header.clone(), pair));
                        s.outputs.len() - 1
                    });
                    s.outputs[at].add(seq, case, va, vb, self.limit);
                }
            }
        }
        Ok(())
    }
}

/// The key of an old → new group, in a reused buffer.
fn group_key(key: &mut Vec<u8>, old: &[u8], new: &[u8]) {
    key.clear();
    key.extend_from_slice(old);
    key.push(0);
    key.extend_from_slice(new);
}

/// |new − old| and the relative change of two cells, when both are numbers.
pub fn magnitudes(old: &Value, new: &Value) -> (Option<f64>, Option<f64>) {
    cell_change(old, new, (0.0, 0.0)).unwrap_or((None, None))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_compress_into_runs_of_consecutive_positions() {
        let mut ids = Ids::default();
        for k in 1..=40 {
            ids.push(k, format!("becu.{k:02}").as_bytes());
        }
        assert_eq!(ids.text(), "becu.01 … becu.40");
        let mut ids = Ids::default();
        for (seq, id) in [
            (3, "a"),
            (4, "b"),
            (9, "c"),
            (20, "d"),
            (21, "e"),
            (22, "f"),
        ] {
            ids.push(seq, id.as_bytes());
        }
        assert_eq!(ids.text(), "a, b, c, d … f");
        // A fourth run is counted, and does not extend when it continues.
        for (seq, id) in [(30, "g"), (31, "h"), (23, "i")] {
            ids.push(seq, id.as_bytes());
        }
        assert_eq!(ids.text(), "a, b, c, d … f and 3 more");
        assert_eq!(ids.count, 9);
    }

    #[test]
    fn a_column_keeps_its_largest_changes_and_where_they_are() {
        let mut c = OutputColumn::new("y [m]".into(), 0);
        let n = Value::Number;
        // rel: 0.5, 0.1, 0.5 (later), 0.25 (abs largest), text.
        c.add(0, b"a", n(1.0), n(2.0), 3);
        c.add(1, b"b", n(10.0), n(9.0), 3);
        c.add(2, b"c", n(-2.0), n(-1.0), 3);
        c.add(3, b"d", n(300.0), n(400.0), 3);
        c.add(4, b"e", n(1.0), Value::Null, 3);
        c.finish();
        let cases: Vec<&str> = c.examples.iter().map(|e| e.case.as_str()).collect();
        assert_eq!(cases, ["e", "a", "c"]);
        assert_eq!(c.max_abs.as_ref().unwrap().case, "d");
        assert_eq!(c.max_abs.as_ref().unwrap().value, 100.0);
        assert_eq!(c.max_rel.as_ref().unwrap().case, "a", "the first of equals");
        assert_eq!((c.up, c.down, c.other, c.cases), (3, 1, 1, 5));
        assert_eq!(c.direction(), "mixed: 3 up, 1 down, 1 not numeric");
        let mut up = OutputColumn::new("y".into(), 0);
        up.add(0, b"a", n(1.0), n(2.0), 0);
        assert_eq!(up.direction(), "all up");
        assert!(up.examples.is_empty());
    }

    #[test]
    fn groups_stop_at_the_cap_and_count_the_rest() {
        let mut g: Grouped<u64> = Grouped::default();
        for k in 0..(MAX_GROUPS as u64 + 5) {
            if let Some(c) = g.entry(&k.to_le_bytes(), || 0) {
                *c += 1;
            }
        }
        *g.entry(&0u64.to_le_bytes(), || 0).unwrap() += 1;
        assert_eq!(g.groups.len(), MAX_GROUPS);
        assert_eq!(g.more_cases, 5);
        assert_eq!(g.groups[0], 2);
    }
}
