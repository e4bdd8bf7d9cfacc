//! The cases of a matrix, stored by column so that 10⁷ of them fit in a few
//! hundred megabytes.
//!
//! A case used to be a struct with its own id `String` and a
//! `Vec<Option<Value>>` of every parameter: about 280 B per case before the
//! allocator's overhead, most of it repeating the defaults every row shares.
//! Here the ids are one text arena with end offsets, and each parameter of each
//! solver is one [`ParamColumn`]: a single value while every case agrees (the
//! defaults, a constant column), and from the first case that differs a
//! vector, of `f64` while the values are real numbers. A 10⁷-row `parachute.linear` matrix with two varying columns costs
//! about 45 B per case (id 17, line 8, solver 2, two real values 16).
//!
//! Read a case through the accessors ([`Cases::id`], [`Cases::value`],
//! [`Cases::values_into`] …), which do not allocate; [`Cases::get`] and
//! [`Cases::iter`] build an owned [`Case`] for code where clarity beats speed.

use crate::solver::Value;

/// One case, owned: a row of the matrix, or one point of an expanded sweep
/// row. Built on demand by [`Cases::get`]; the matrix stores its cases by
/// column ([`Cases`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    pub id: String,
    /// 1-based line of the row in the file.
    pub line: u64,
    /// Index into [`super::Matrix::solvers`].
    pub solver: usize,
    /// Aligned with the solver's parameters (SI).
    pub values: Vec<Option<Value>>,
    /// A value problem found while reading (out of range, NaN, missing).
    pub error: Option<String>,
}

/// One parameter of one solver over all cases of the matrix.
#[derive(Debug, Clone, Default)]
enum ParamColumn {
    /// No case of this solver yet.
    #[default]
    Unset,
    /// Every case of this solver so far has this value.
    Constant(Option<Value>),
    /// Real values (or none), 8 B per case: indexed by case, [`ABSENT`] for
    /// `None` and for the cases of other solvers (never read).
    Numbers(Vec<f64>),
    /// Any values, 16 B per case, indexed by case; entries of cases of other
    /// solvers are `None` and never read.
    Dense(Vec<Option<Value>>),
}

/// The bits of a signalling NaN that stands for "no value" in
/// [`ParamColumn::Numbers`]. Parsing and arithmetic only ever produce quiet
/// NaNs, and a value with exactly these bits would be stored densely instead
/// ([`as_number`]), so no real input is mistaken for it.
const ABSENT: u64 = 0x7ff4_ca5e_b00c_0001;

/// `value` as an entry of [`ParamColumn::Numbers`], if it fits there.
fn as_number(value: Option<Value>) -> Option<f64> {
    match value {
        None => Some(f64::from_bits(ABSENT)),
        Some(Value::Number(x)) if x.to_bits() != ABSENT => Some(x),
        _ => None,
    }
}

fn from_number(x: f64) -> Option<Value> {
    (x.to_bits() != ABSENT).then_some(Value::Number(x))
}

/// Equal to the bit: `0.0` and `-0.0` are different inputs (the sign reaches
/// the results table), and a NaN equals itself.
fn same(a: Option<Value>, b: Option<Value>) -> bool {
    match (a, b) {
        (Some(Value::Number(x)), Some(Value::Number(y))) => x.to_bits() == y.to_bits(),
        _ => a == b,
    }
}

impl ParamColumn {
    /// Record `value` for case `i` (the cases before `i` are recorded).
    fn push(&mut self, i: usize, value: Option<Value>) {
        match self {
            ParamColumn::Unset => *self = ParamColumn::Constant(value),
            ParamColumn::Constant(c) if same(*c, value) => {}
            ParamColumn::Constant(c) => {
                *self = match (as_number(*c), as_number(value)) {
                    (Some(c), Some(v)) => {
                        let mut numbers = vec![c; i];
                        numbers.push(v);
                        ParamColumn::Numbers(numbers)
                    }
                    _ => {
                        let mut dense = vec![*c; i];
                        dense.push(value);
                        ParamColumn::Dense(dense)
                    }
                };
            }
            ParamColumn::Numbers(numbers) => match as_number(value) {
                Some(v) => {
                    numbers.resize(i, f64::from_bits(ABSENT));
                    numbers.push(v);
                }
                None => {
                    let mut dense: Vec<Option<Value>> =
                        numbers.iter().map(|&x| from_number(x)).collect();
                    dense.resize(i, None);
                    dense.push(value);
                    *self = ParamColumn::Dense(dense);
                }
            },
            ParamColumn::Dense(d) => {
                d.resize(i, None);
                d.push(value);
            }
        }
    }

    /// Append `later`, the same parameter over the `m` cases that follow
    /// this column's `n`: every value of either reads back at its case, as
    /// if the cases had been pushed one by one.
    fn append(&mut self, n: usize, later: ParamColumn, m: usize) {
        let ours = std::mem::take(self);
        *self = match (ours, later) {
            (ours, ParamColumn::Unset) => ours,
            (ParamColumn::Unset, ParamColumn::Constant(c)) => ParamColumn::Constant(c),
            (ParamColumn::Unset, ParamColumn::Numbers(later)) => {
                let mut numbers = vec![f64::from_bits(ABSENT); n];
                numbers.extend_from_slice(&later);
                ParamColumn::Numbers(numbers)
            }
            (ParamColumn::Unset, ParamColumn::Dense(later)) => {
                let mut dense = vec![None; n];
                dense.extend_from_slice(&later);
                ParamColumn::Dense(dense)
            }
            (ParamColumn::Constant(a), ParamColumn::Constant(b)) if same(a, b) => {
                ParamColumn::Constant(a)
            }
            (ours, later) if ours.is_numeric() && later.is_numeric() => {
                let mut numbers = ours.into_numbers(n);
                numbers.resize(n, f64::from_bits(ABSENT));
                numbers.extend_from_slice(&later.into_numbers(m));
                ParamColumn::Numbers(numbers)
            }
            (ours, later) => {
                let mut dense = ours.into_dense(n);
                dense.resize(n, None);
                dense.extend_from_slice(&later.into_dense(m));
                ParamColumn::Dense(dense)
            }
        };
    }

    /// Whether every value fits in [`ParamColumn::Numbers`].
    fn is_numeric(&self) -> bool {
        match self {
            ParamColumn::Unset | ParamColumn::Numbers(_) => true,
            ParamColumn::Constant(c) => as_number(*c).is_some(),
            ParamColumn::Dense(_) => false,
        }
    }

    /// The column over `n` cases as real numbers (a constant repeated); only
    /// for an [`Self::is_numeric`] column.
    fn into_numbers(self, n: usize) -> Vec<f64> {
        match self {
            ParamColumn::Constant(c) => vec![as_number(c).unwrap_or(f64::from_bits(ABSENT)); n],
            ParamColumn::Numbers(numbers) => numbers,
            ParamColumn::Unset | ParamColumn::Dense(_) => Vec::new(),
        }
    }

    /// The column over `n` cases as any values.
    fn into_dense(self, n: usize) -> Vec<Option<Value>> {
        match self {
            ParamColumn::Unset => Vec::new(),
            ParamColumn::Constant(c) => vec![c; n],
            ParamColumn::Numbers(numbers) => numbers.into_iter().map(from_number).collect(),
            ParamColumn::Dense(d) => d,
        }
    }

    /// The value of case `i`, a case of this column's solver.
    fn get(&self, i: usize) -> Option<Value> {
        match self {
            ParamColumn::Unset => None,
            ParamColumn::Constant(c) => *c,
            ParamColumn::Numbers(numbers) => from_number(numbers[i]),
            ParamColumn::Dense(d) => d[i],
        }
    }

    fn heap_bytes(&self) -> usize {
        match self {
            ParamColumn::Numbers(numbers) => numbers.capacity() * 8,
            ParamColumn::Dense(d) => d.capacity() * std::mem::size_of::<Option<Value>>(),
            _ => 0,
        }
    }

    fn shrink_to_fit(&mut self) {
        match self {
            ParamColumn::Numbers(numbers) => numbers.shrink_to_fit(),
            ParamColumn::Dense(d) => d.shrink_to_fit(),
            _ => {}
        }
    }
}

/// The cases of a matrix, in file order (sweep rows expanded), by column.
#[derive(Debug, Clone, Default)]
pub struct Cases {
    /// Every id, back to back.
    id_text: String,
    /// End of case `i`'s id in `id_text`.
    id_ends: Vec<usize>,
    lines: Vec<u64>,
    solvers: Vec<u16>,
    /// Per solver, per parameter.
    params: Vec<Vec<ParamColumn>>,
    /// The cases with a reading error, in case order.
    errors: Vec<(usize, String)>,
}

impl Cases {
    pub fn len(&self) -> usize {
        self.id_ends.len()
    }

    pub fn is_empty(&self) -> bool {
        self.id_ends.is_empty()
    }

    /// Append a case of `solver`, whose parameters are `values` (one per
    /// parameter of the solver, as every case of that solver has).
    ///
    /// # Panics
    /// When `solver` is over 65,535 (a matrix names at most the registry's
    /// solvers).
    pub fn push(
        &mut self,
        id: &str,
        line: u64,
        solver: usize,
        values: &[Option<Value>],
        error: Option<String>,
    ) {
        let i = self.len();
        self.id_text.push_str(id);
        self.id_ends.push(self.id_text.len());
        self.lines.push(line);
        self.solvers
            .push(u16::try_from(solver).expect("at most 65,535 solvers per matrix"));
        if self.params.len() <= solver {
            self.params.resize_with(solver + 1, Vec::new);
        }
        let columns = &mut self.params[solver];
        if columns.len() < values.len() {
            columns.resize_with(values.len(), ParamColumn::default);
        }
        for (column, &v) in columns.iter_mut().zip(values) {
            column.push(i, v);
        }
        if let Some(e) = error {
            self.errors.push((i, e));
        }
    }

    /// Append `later`, the cases that follow these; `to_ours[s]` is the
    /// index here of `later`'s solver `s`.
    pub fn append(&mut self, later: Cases, to_ours: &[usize]) {
        let (n, m) = (self.len(), later.len());
        let text = self.id_text.len();
        self.id_text.push_str(&later.id_text);
        self.id_ends.extend(later.id_ends.iter().map(|&e| e + text));
        self.lines.extend_from_slice(&later.lines);
        self.solvers.extend(later.solvers.iter().map(|&s| {
            u16::try_from(to_ours[usize::from(s)]).expect("at most 65,535 solvers per matrix")
        }));
        for (s, columns) in later.params.into_iter().enumerate() {
            let ours = to_ours[s];
            if self.params.len() <= ours {
                self.params.resize_with(ours + 1, Vec::new);
            }
            let mine = &mut self.params[ours];
            if mine.len() < columns.len() {
                mine.resize_with(columns.len(), ParamColumn::default);
            }
            for (column, later) in mine.iter_mut().zip(columns) {
                column.append(n, later, m);
            }
        }
        self.errors
            .extend(later.errors.into_iter().map(|(i, e)| (i + n, e)));
    }

    /// The id of case `i`, e.g. `fig2.1.017`.
    pub fn id(&self, i: usize) -> &str {
        let start = if i == 0 { 0 } else { self.id_ends[i - 1] };
        &self.id_text[start..self.id_ends[i]]
    }

    /// 1-based line (or worksheet row) of case `i`'s row.
    pub fn line(&self, i: usize) -> u64 {
        self.lines[i]
    }

    /// Index into [`super::Matrix::solvers`] of case `i`'s solver.
    pub fn solver(&self, i: usize) -> usize {
        usize::from(self.solvers[i])
    }

    /// Parameter `p` of case `i`'s solver (SI); `None` when not given and
    /// without default.
    pub fn value(&self, i: usize, p: usize) -> Option<Value> {
        self.params[self.solver(i)][p].get(i)
    }

    /// Case `i`'s parameters, aligned with its solver's, into `out` (cleared
    /// first; reuse one buffer across cases to avoid allocating).
    pub fn values_into(&self, i: usize, out: &mut Vec<Option<Value>>) {
        out.clear();
        out.extend(self.params[self.solver(i)].iter().map(|c| c.get(i)));
    }

    /// The reading error of case `i` (out of range, NaN, missing value).
    pub fn error(&self, i: usize) -> Option<&str> {
        self.errors
            .binary_search_by_key(&i, |(k, _)| *k)
            .ok()
            .map(|k| self.errors[k].1.as_str())
    }

    /// The cases with a reading error and their errors, in case order.
    pub fn errors(&self) -> impl Iterator<Item = (usize, &str)> {
        self.errors.iter().map(|(i, e)| (*i, e.as_str()))
    }

    /// Case `i`, owned (allocates; see the accessors for loops).
    pub fn get(&self, i: usize) -> Case {
        let mut values = Vec::new();
        self.values_into(i, &mut values);
        Case {
            id: self.id(i).to_string(),
            line: self.line(i),
            solver: self.solver(i),
            values,
            error: self.error(i).map(str::to_string),
        }
    }

    /// Every case, owned, in order (allocates per case).
    pub fn iter(&self) -> impl ExactSizeIterator<Item = Case> + '_ {
        (0..self.len()).map(|i| self.get(i))
    }

    /// Heap bytes held, for the scale notes and tests.
    pub fn heap_bytes(&self) -> usize {
        self.id_text.capacity()
            + self.id_ends.capacity() * std::mem::size_of::<usize>()
            + self.lines.capacity() * 8
            + self.solvers.capacity() * 2
            + self
                .params
                .iter()
                .flatten()
                .map(ParamColumn::heap_bytes)
                .sum::<usize>()
            + self
                .errors
                .iter()
                .map(|(_, e)| 32 + e.capacity())
                .sum::<usize>()
    }

    /// Release the growth slack once every case is pushed.
    pub fn shrink_to_fit(&mut self) {
        self.id_text.shrink_to_fit();
        self.id_ends.shrink_to_fit();
        self.lines.shrink_to_fit();
        self.solvers.shrink_to_fit();
        for c in self.params.iter_mut().flatten() {
            c.shrink_to_fit();
        }
        self.errors.shrink_to_fit();
    }
}

impl FromIterator<Case> for Cases {
    fn from_iter<T: IntoIterator<Item = Case>>(iter: T) -> Self {
        let mut out = Cases::default();
        for c in iter {
            out.push(&c.id, c.line, c.solver, &c.values, c.error);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn n(x: f64) -> Option<Value> {
        Some(Value::Number(x))
    }

    #[test]
    fn cases_read_back_as_pushed_across_solvers_and_columns() {
        let pushed = vec![
            Case {
                id: "a".into(),
                line: 2,
                solver: 0,
                values: vec![n(1.0), n(5.0)],
                error: None,
            },
            Case {
                id: "bb.1".into(),
                line: 3,
                solver: 1,
                values: vec![Some(Value::Bool(true))],
                error: Some("out of range".into()),
            },
            Case {
                id: "bb.2".into(),
                line: 3,
                solver: 0,
                values: vec![n(1.0), n(6.0)],
                error: None,
            },
            Case {
                id: "c".into(),
                line: 4,
                solver: 0,
                values: vec![n(-0.0), None],
                error: None,
            },
            Case {
                id: "d".into(),
                line: 5,
                solver: 1,
                values: vec![Some(Value::Bool(true))],
                error: Some("missing".into()),
            },
        ];
        let cases: Cases = pushed.iter().cloned().collect();
        assert_eq!(cases.len(), 5);
        let back: Vec<Case> = cases.iter().collect();
        assert_eq!(back, pushed);
        // -0.0 is kept as itself, not folded into the constant 1.0 or 0.0.
        assert!(
            matches!(cases.value(3, 0), Some(Value::Number(z)) if z.to_bits() == (-0.0f64).to_bits())
        );
        assert_eq!(cases.error(1), Some("out of range"));
        assert_eq!(cases.error(2), None);
        assert_eq!(
            cases.errors().collect::<Vec<_>>(),
            vec![(1, "out of range"), (4, "missing")]
        );
    }

    #[test]
    fn constant_columns_take_no_space_per_case() {
        let mut cases = Cases::default();
        for i in 0..10_000 {
            cases.push(
                &format!("c{i}"),
                i as u64 + 2,
                0,
                &[n(2.0), n(i as f64)],
                None,
            );
        }
        cases.shrink_to_fit();
        // ids (≈ 4.9 B text + 8 B end) + line 8 + solver 2 + one real column 8.
        let per_case = cases.heap_bytes() as f64 / 10_000.0;
        assert!(per_case < 33.0, "{per_case} B per case");
        assert!(
            per_case > 26.0,
            "{per_case} B per case: the varying column is missing"
        );
        assert_eq!(cases.value(9_999, 0), n(2.0));
        assert_eq!(cases.value(9_999, 1), n(9_999.0));
        // A real column with empty cells stays 8 B per case: "none" is a
        // number there (ABSENT), not a reason for 16-B values.
        let mut gappy = Cases::default();
        for i in 0..10_000 {
            let v = if i % 3 == 0 { None } else { n(i as f64) };
            gappy.push("", 2, 0, &[v], None);
        }
        gappy.shrink_to_fit();
        let per_case = gappy.heap_bytes() as f64 / 10_000.0;
        assert!(
            per_case < 27.0,
            "{per_case} B per case: empty cells made the column dense"
        );
        assert_eq!(gappy.value(3, 0), None);
        assert_eq!(gappy.value(4, 0), n(4.0));
        // A column of other values is 16 B per case, counted, and its growth
        // slack released: 10,000 values grow a 16,384-slot vector.
        let mut flags = Cases::default();
        assert!(flags.is_empty());
        for i in 0..10_000 {
            flags.push("", 2, 0, &[Some(Value::Bool(i % 2 == 0))], None);
        }
        assert!(!flags.is_empty());
        let grown = flags.heap_bytes() as f64 / 10_000.0;
        flags.shrink_to_fit();
        let per_case = flags.heap_bytes() as f64 / 10_000.0;
        assert!(
            (34.0..35.0).contains(&per_case),
            "{per_case} B per case (8 + 8 + 2 + 16)"
        );
        assert!(
            grown > per_case + 5.0,
            "{grown} B per case before shrinking"
        );
    }

    /// Every kind of value, in every order, through every column state
    /// (unset → constant → reals → any), reads back to the bit: checked
    /// against the plain list of cases it replaces.
    #[test]
    fn columns_change_representation_without_changing_a_value() {
        let palette = [
            None,
            n(1.0),
            n(-0.0),
            n(0.0),
            n(f64::NAN),
            n(f64::from_bits(ABSENT)),
            n(f64::INFINITY),
            Some(Value::Integer(-3)),
            Some(Value::Bool(false)),
            Some(Value::Choice(2)),
        ];
        let bits = |v: Option<Value>| match v {
            Some(Value::Number(x)) => format!("N{:x}", x.to_bits()),
            other => format!("{other:?}"),
        };
        // A small LCG (Knuth's MMIX constants): the sequences are fixed.
        let mut state = 12_345u64;
        let mut next = |m: usize| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 33) as usize % m
        };
        for round in 0..200 {
            // Early rounds stay on real values so the `Numbers` state is
            // reached and then left; later ones mix every kind.
            let kinds = if round < 100 { 7 } else { palette.len() };
            let mut model = Vec::new();
            let mut cases = Cases::default();
            for i in 0..next(40) + 1 {
                let solver = next(2);
                let values: Vec<Option<Value>> =
                    (0..2 + solver).map(|_| palette[next(kinds)]).collect();
                let error = (next(7) == 0).then(|| format!("e{i}"));
                cases.push(&format!("c{i}"), i as u64, solver, &values, error.clone());
                model.push((solver, values, error));
            }
            for (i, (solver, values, error)) in model.iter().enumerate() {
                assert_eq!(cases.solver(i), *solver);
                assert_eq!(cases.error(i), error.as_deref());
                for (p, v) in values.iter().enumerate() {
                    assert_eq!(
                        bits(cases.value(i, p)),
                        bits(*v),
                        "round {round} case {i} p {p}"
                    );
                }
            }
        }
    }
}
