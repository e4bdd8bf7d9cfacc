//! The outcomes of one matrix as one compact table: every case's outputs in
//! one flat array (NaN where an output is absent), and the few error texts
//! and series beside it, keyed by case.
//!
//! A `Vec<Result<Outcome, String>>` costs one heap allocation per case plus
//! 16 bytes per output (`Option<f64>`) and a 48-byte slot: about 240 bytes a
//! case for eleven outputs, most of a 10⁷-case run's memory. Here a case costs
//! 8 bytes per output and nothing else unless it failed or returned series.
//! NaN can stand for "absent" because [`solve_case`](super::solve_case)
//! refuses non-finite outputs, and JSON (the shard files) cannot carry one.
//!
//! The table is stored in blocks of consecutive cases (the chunks the cases
//! were solved in), and a block keeps only the outputs some case of it has:
//! a solver's optional outputs (parachute.linear reports 13, of which a
//! matrix without masses fills 7) cost nothing where no case reports them,
//! so a 10⁷-case run holds 56 B of outputs a case, not 104.

use crate::solver::{Outcome, Series};

/// The outcomes of a matrix's cases, by case index.
#[derive(Debug, Clone, Default)]
pub struct OutcomeTable {
    len: usize,
    /// Cases per block (every block but the last holds this many).
    block_len: usize,
    blocks: Vec<Block>,
    /// The failed cases and their error text, by ascending case index.
    errors: Vec<(usize, String)>,
    /// The ok cases that returned series, by ascending case index.
    series: Vec<(usize, Vec<Series>)>,
}

/// The outputs of consecutive cases, keeping only the outputs that one of
/// them has.
#[derive(Debug, Clone, Default)]
struct Block {
    /// Per output (`width` of them): its column in `values`, or [`NOT_KEPT`].
    column: Box<[u32]>,
    /// Columns kept.
    kept: usize,
    /// `cases × kept` outputs in SI, case-major; NaN = absent or failed.
    values: Box<[f64]>,
}

/// [`Block::column`] of an output no case of the block has.
const NOT_KEPT: u32 = u32::MAX;

impl Block {
    /// The block of `dense`, `cases × stride` outputs (the first `width` of
    /// each case's `stride` slots are outputs).
    fn compact(dense: &[f64], stride: usize, width: usize) -> Block {
        let has = |k: usize| dense.chunks(stride).any(|row| !row[k].is_nan());
        let mut column = vec![NOT_KEPT; width].into_boxed_slice();
        let mut kept = 0;
        for (k, c) in column.iter_mut().enumerate() {
            if has(k) {
                *c = kept as u32;
                kept += 1;
            }
        }
        let mut values = Vec::with_capacity(dense.len() / stride.max(1) * kept);
        for row in dense.chunks(stride) {
            values.extend(
                column
                    .iter()
                    .zip(row)
                    .filter(|(c, _)| **c != NOT_KEPT)
                    .map(|(_, v)| *v),
            );
        }
        Block {
            column,
            kept,
            values: values.into_boxed_slice(),
        }
    }
}

/// One case's outputs, read by position in its solver's outputs.
#[derive(Debug, Clone, Copy)]
pub struct Outputs<'a> {
    block: Option<&'a Block>,
    /// The case's row in the block.
    row: usize,
}

impl Outputs<'_> {
    /// Output `k` in SI; `None` when absent, failed, or beyond the width.
    pub fn get(&self, k: usize) -> Option<f64> {
        let b = self.block?;
        let c = *b.column.get(k)?;
        if c == NOT_KEPT {
            return None;
        }
        let v = b.values[self.row * b.kept + c as usize];
        (!v.is_nan()).then_some(v)
    }
}

/// The part of an [`OutcomeTable`] that one chunk of cases fills.
pub struct ChunkFill<'a> {
    first: usize,
    stride: usize,
    width: usize,
    values: &'a mut [f64],
    errors: Vec<(usize, String)>,
    series: Vec<(usize, Vec<Series>)>,
}

impl ChunkFill<'_> {
    /// The number of cases in this chunk.
    pub fn len(&self) -> usize {
        self.values.len() / self.stride
    }

    /// Whether the chunk holds no case.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// The case index of the chunk's `k`-th case.
    pub fn case(&self, k: usize) -> usize {
        self.first + k
    }

    /// Record the outcome of the chunk's `k`-th case.
    pub fn set(&mut self, k: usize, outcome: Result<Outcome, String>) {
        let i = self.first + k;
        match outcome {
            Ok(o) => {
                let row = &mut self.values[k * self.stride..k * self.stride + self.width];
                for (slot, v) in row.iter_mut().zip(&o.values) {
                    *slot = v.unwrap_or(f64::NAN);
                }
                if !o.series.is_empty() {
                    self.series.push((i, o.series));
                }
            }
            Err(e) => self.errors.push((i, e)),
        }
    }
}

/// An [`OutcomeTable`] filled case by case in any order (as `merge` reads
/// the shards), remembering which cases it has.
///
/// It is built compact from the start: each block of [`BUILDER_BLOCK`]
/// cases keeps only the outputs some case of it has set so far, and makes
/// room for another output when a case brings one (once per block for a
/// solver whose cases all fill the same outputs). A merge of 10⁷ cases then
/// holds what the finished table holds, never a dense `cases × width` copy
/// beside it — the shards hand the cases out by id hash, so no block is
/// complete before the last shard is read.
pub struct TableBuilder {
    width: usize,
    blocks: Vec<Block>,
    seen: Vec<bool>,
    errors: Vec<(usize, String)>,
    series: Vec<(usize, Vec<Series>)>,
}

impl TableBuilder {
    /// Room for `len` cases of up to `width` outputs, none set yet.
    pub fn new(len: usize, width: usize) -> Self {
        let empty = || Block {
            column: vec![NOT_KEPT; width].into_boxed_slice(),
            kept: 0,
            values: Box::default(),
        };
        TableBuilder {
            width,
            blocks: (0..len.div_ceil(BUILDER_BLOCK)).map(|_| empty()).collect(),
            seen: vec![false; len],
            errors: Vec::new(),
            series: Vec::new(),
        }
    }

    /// Whether case `i` is in range and not set yet.
    pub fn is_free(&self, i: usize) -> bool {
        self.seen.get(i) == Some(&false)
    }

    /// Record the outcome of case `i`; `false` (and nothing recorded) when
    /// `i` is out of range or already set.
    pub fn set(&mut self, i: usize, outcome: Result<Outcome, String>) -> bool {
        match self.seen.get_mut(i) {
            Some(seen) if !*seen => *seen = true,
            _ => return false,
        }
        match outcome {
            Ok(o) => {
                let values = &o.values[..o.values.len().min(self.width)];
                let first = i - i % BUILDER_BLOCK;
                let rows = BUILDER_BLOCK.min(self.seen.len() - first);
                let block = &mut self.blocks[i / BUILDER_BLOCK];
                block.keep(values, rows);
                let row = &mut block.values[(i - first) * block.kept..][..block.kept];
                for (k, v) in values.iter().enumerate() {
                    if let Some(v) = v {
                        row[block.column[k] as usize] = *v;
                    }
                }
                if !o.series.is_empty() {
                    self.series.push((i, o.series));
                }
            }
            Err(e) => self.errors.push((i, e)),
        }
        true
    }

    /// The number of cases not set.
    pub fn missing(&self) -> usize {
        self.seen.iter().filter(|s| !**s).count()
    }

    /// The table; cases never set count as solved with no outputs.
    pub fn finish(mut self) -> OutcomeTable {
        self.errors.sort_by_key(|(i, _)| *i);
        self.series.sort_by_key(|(i, _)| *i);
        OutcomeTable {
            len: self.seen.len(),
            block_len: BUILDER_BLOCK,
            blocks: self.blocks,
            errors: self.errors,
            series: self.series,
        }
    }
}

impl Block {
    /// Make room (NaN) in all `rows` cases for each output `values` has that
    /// the block does not keep yet.
    fn keep(&mut self, values: &[Option<f64>], rows: usize) {
        let new = |(k, v): (usize, &Option<f64>)| v.is_some() && self.column[k] == NOT_KEPT;
        let added = values.iter().enumerate().filter(|&kv| new(kv)).count();
        if added == 0 {
            return;
        }
        let kept = self.kept + added;
        let mut grown = vec![f64::NAN; rows * kept];
        if self.kept > 0 {
            for (to, from) in grown.chunks_mut(kept).zip(self.values.chunks(self.kept)) {
                to[..self.kept].copy_from_slice(from);
            }
        }
        let mut next = self.kept as u32;
        for (k, v) in values.iter().enumerate() {
            if v.is_some() && self.column[k] == NOT_KEPT {
                self.column[k] = next;
                next += 1;
            }
        }
        self.kept = kept;
        self.values = grown.into_boxed_slice();
    }
}

/// Cases per block of a table a [`TableBuilder`] finishes.
const BUILDER_BLOCK: usize = 256;

impl OutcomeTable {
    /// A table of `len` cases with room for `width` outputs each, filled in
    /// parallel chunks of `chunk` cases by `fill` (each case exactly once, in
    /// any order within its chunk), on the current rayon pool.
    pub fn fill_parallel(
        len: usize,
        width: usize,
        chunk: usize,
        fill: impl Fn(&mut ChunkFill<'_>) + Sync,
    ) -> Self {
        use rayon::prelude::*;
        let stride = width.max(1);
        let chunk = chunk.max(1);
        let parts: Vec<_> = (0..len.div_ceil(chunk))
            .into_par_iter()
            .map(|c| {
                let first = c * chunk;
                let cases = chunk.min(len - first);
                // Filled densely, then kept compact: one chunk of dense
                // outputs per thread at a time.
                let mut dense = vec![f64::NAN; cases * stride];
                let mut part = ChunkFill {
                    first,
                    stride,
                    width,
                    values: &mut dense,
                    errors: Vec::new(),
                    series: Vec::new(),
                };
                fill(&mut part);
                // Within a chunk cases may be set in any order.
                part.errors.sort_unstable_by_key(|(i, _)| *i);
                part.series.sort_unstable_by_key(|(i, _)| *i);
                let (errors, series) = (part.errors, part.series);
                (Block::compact(&dense, stride, width), errors, series)
            })
            .collect();
        let (mut blocks, mut errors, mut series) = (Vec::new(), Vec::new(), Vec::new());
        for (b, e, s) in parts {
            blocks.push(b);
            errors.extend(e);
            series.extend(s);
        }
        OutcomeTable {
            len,
            block_len: chunk,
            blocks,
            errors,
            series,
        }
    }

    /// A table from one outcome per case, in case order.
    pub fn from_outcomes(width: usize, outcomes: Vec<Result<Outcome, String>>) -> Self {
        let mut b = TableBuilder::new(outcomes.len(), width);
        for (i, o) in outcomes.into_iter().enumerate() {
            b.set(i, o);
        }
        b.finish()
    }

    /// The number of cases.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the table holds no case.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The error text of case `i`, `None` when it solved.
    pub fn error(&self, i: usize) -> Option<&str> {
        let k = self.errors.binary_search_by_key(&i, |(c, _)| *c).ok()?;
        Some(&self.errors[k].1)
    }

    /// Whether case `i` solved.
    pub fn is_ok(&self, i: usize) -> bool {
        i < self.len && self.error(i).is_none()
    }

    /// The failed cases and their error texts, in case order.
    pub fn errors(&self) -> impl Iterator<Item = (usize, &str)> {
        self.errors.iter().map(|(i, e)| (*i, e.as_str()))
    }

    /// The number of failed cases.
    pub fn error_count(&self) -> usize {
        self.errors.len()
    }

    /// Case `i`'s outputs in SI, aligned with its solver's outputs (and
    /// padded to the widest solver of the matrix); absent when failed.
    pub fn outputs(&self, i: usize) -> Outputs<'_> {
        let block = (i < self.len)
            .then(|| self.blocks.get(i / self.block_len.max(1)))
            .flatten();
        Outputs {
            block,
            row: i % self.block_len.max(1),
        }
    }

    /// Output `k` (in its solver's outputs) of case `i` in SI; `None` when
    /// absent or when the case failed.
    pub fn output(&self, i: usize, k: usize) -> Option<f64> {
        self.outputs(i).get(k)
    }

    /// Heap bytes of the outputs, for the scale notes and tests.
    pub fn heap_bytes(&self) -> usize {
        self.blocks
            .iter()
            .map(|b| b.values.len() * 8 + b.column.len() * 4)
            .sum()
    }

    /// The series case `i` returned (none when it failed).
    pub fn series(&self, i: usize) -> &[Series] {
        match self.series.binary_search_by_key(&i, |(c, _)| *c) {
            Ok(k) => &self.series[k].1,
            Err(_) => &[],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(values: &[Option<f64>]) -> Result<Outcome, String> {
        Ok(Outcome {
            values: values.to_vec(),
            series: vec![],
        })
    }

    fn with_series(name: &'static str) -> Result<Outcome, String> {
        Ok(Outcome {
            values: vec![Some(1.0)],
            series: vec![Series {
                name: name.into(),
                x_label: "x".into(),
                y_label: "y".into(),
                points: vec![(0.0, 1.0)],
            }],
        })
    }

    #[test]
    fn reads_back_outputs_errors_and_series_by_case() {
        let t = OutcomeTable::from_outcomes(
            2,
            vec![
                ok(&[Some(1.5), None]),
                Err("bad".into()),
                with_series("s"),
                ok(&[Some(-0.0), Some(2.0)]),
            ],
        );
        assert_eq!(t.len(), 4);
        assert_eq!((t.output(0, 0), t.output(0, 1)), (Some(1.5), None));
        assert!(t.is_ok(0) && !t.is_ok(1) && t.is_ok(3));
        assert_eq!((t.error(0), t.error(1)), (None, Some("bad")));
        assert_eq!(t.output(1, 0), None, "a failed case has no outputs");
        assert_eq!(
            t.output(2, 1),
            None,
            "a shorter outcome leaves the rest absent"
        );
        assert_eq!(t.output(3, 0).map(f64::to_bits), Some((-0.0f64).to_bits()));
        assert_eq!(t.output(3, 2), None, "beyond the width");
        assert_eq!(t.series(2)[0].name, "s");
        assert!(t.series(0).is_empty() && t.series(1).is_empty());
        assert_eq!(t.errors().collect::<Vec<_>>(), vec![(1, "bad")]);
        assert_eq!(t.error_count(), 1);
        assert!(!t.is_ok(4), "out of range is not ok");
        assert_eq!(t.outputs(4).get(0), None);
    }

    #[test]
    fn parallel_fill_matches_sequential_fill_whatever_the_chunking() {
        let outcome = |i: usize| match i % 7 {
            0 => Err(format!("e{i}")),
            3 => with_series(if i.is_multiple_of(2) { "even" } else { "odd" }),
            _ => ok(&[Some(i as f64), i.is_multiple_of(2).then_some(0.5)]),
        };
        let n = 1000;
        let seq = OutcomeTable::from_outcomes(2, (0..n).map(outcome).collect());
        for chunk in [1, 3, 256, 5000] {
            // Cases set in reverse order within each chunk.
            let par = OutcomeTable::fill_parallel(n, 2, chunk, |part| {
                for k in (0..part.len()).rev() {
                    part.set(k, outcome(part.case(k)));
                }
            });
            for i in 0..n {
                assert_eq!(par.error(i), seq.error(i), "chunk {chunk}, case {i}");
                for k in 0..2 {
                    assert_eq!(par.output(i, k), seq.output(i, k));
                }
                assert_eq!(par.series(i), seq.series(i));
            }
            assert_eq!(par.error_count(), seq.error_count());
        }
    }

    #[test]
    fn output_less_solvers_still_fill() {
        let t = OutcomeTable::fill_parallel(3, 0, 2, |part| {
            for k in 0..part.len() {
                part.set(k, with_series("h"));
            }
        });
        assert_eq!(t.len(), 3);
        assert!((0..3).all(|i| t.is_ok(i) && t.series(i).len() == 1));
        assert_eq!(t.output(0, 0), None);
    }

    #[test]
    fn builder_takes_cases_in_any_order_once() {
        let mut b = TableBuilder::new(3, 1);
        assert!(b.set(2, Err("late".into())));
        assert!(b.set(0, ok(&[Some(4.0)])));
        assert!(!b.is_free(0) && b.is_free(1) && !b.is_free(3));
        assert!(!b.set(0, Err("again".into())), "a case is set once");
        assert!(!b.set(3, ok(&[])), "out of range");
        assert_eq!(b.missing(), 1);
        assert!(b.set(1, Err("early".into())));
        let t = b.finish();
        assert_eq!(t.output(0, 0), Some(4.0));
        assert_eq!(
            t.errors().collect::<Vec<_>>(),
            vec![(1, "early"), (2, "late")]
        );
    }

    #[test]
    fn a_block_keeps_only_the_outputs_its_cases_have() {
        // 13 outputs declared; every case fills 0..7, one case in 300 also 9.
        let outcome = |i: usize| {
            let mut v = vec![None; 13];
            for (k, slot) in v.iter_mut().enumerate().take(7) {
                *slot = Some((i * 13 + k) as f64);
            }
            if i.is_multiple_of(300) {
                v[9] = Some(-(i as f64));
            }
            ok(&v)
        };
        let n = 10_240;
        let t = OutcomeTable::fill_parallel(n, 13, 256, |part| {
            for k in 0..part.len() {
                part.set(k, outcome(part.case(k)));
            }
        });
        for i in 0..n {
            for k in 0..13 {
                let want = match k {
                    0..7 => Some((i * 13 + k) as f64),
                    9 if i.is_multiple_of(300) => Some(-(i as f64)),
                    _ => None,
                };
                assert_eq!(t.output(i, k), want, "case {i}, output {k}");
            }
        }
        // 7 outputs a case, and 8 where a block holds a case with output 9
        // (35 of the 40 blocks): not the 13 declared.
        let per_case = t.heap_bytes() as f64 / n as f64;
        assert!(per_case < 8.0 * 8.0 + 1.0, "{per_case} B a case");
        assert!(per_case > 7.0 * 8.0, "{per_case} B a case");
    }
    #[test]
    fn builder_is_compact_in_any_order_and_reads_as_the_parallel_fill() {
        // 13 outputs declared; every case fills 0..7, one case in 300 also 9
        // (its block grows a column after others were set), every 7th fails.
        let outcome = |i: usize| {
            if i % 7 == 5 {
                return Err(format!("e{i}"));
            }
            let mut v = vec![None; 13];
            for (k, slot) in v.iter_mut().enumerate().take(7) {
                *slot = Some((i * 13 + k) as f64);
            }
            if i.is_multiple_of(300) {
                v[9] = Some(-(i as f64));
            }
            ok(&v)
        };
        let n = 10_000;
        let par = OutcomeTable::fill_parallel(n, 13, 256, |part| {
            for k in 0..part.len() {
                part.set(k, outcome(part.case(k)));
            }
        });
        // Cases in the order of a hash, as the shards hand them out.
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by_key(|&i| (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let mut b = TableBuilder::new(n, 13);
        for &i in &order {
            assert!(b.set(i, outcome(i)));
        }
        let t = b.finish();
        for i in 0..n {
            assert_eq!(t.error(i), par.error(i), "case {i}");
            for k in 0..14 {
                assert_eq!(t.output(i, k), par.output(i, k), "case {i}, output {k}");
            }
        }
        let per_case = t.heap_bytes() as f64 / n as f64;
        assert!(per_case < 8.0 * 8.0 + 1.0, "{per_case} B a case");
        assert!(per_case > 7.0 * 8.0, "{per_case} B a case");
        assert_eq!(t.heap_bytes(), par.heap_bytes(), "the same blocks");
    }
}
