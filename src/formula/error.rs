//! The one error a formula gives: a message, the byte span of the text it is
//! about, and what the user can do next. The matrix reader turns it into a
//! `FileError` (file, line, column and snippet); this module knows nothing of
//! files, so the span is relative to the formula text alone.

use crate::units::{dims, format_exps, si_symbol};
use std::fmt;

/// A formula that does not compile: syntax, an unknown name or function, a
/// wrong argument count, or a dimension rule broken.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FormulaError {
    /// What is wrong, in words (`dimension mismatch: force [N] + time [s]`).
    pub message: String,
    /// Byte offsets `(start, end)` of the offending text in the formula, end
    /// exclusive; `&text[start..end]` is the token or sub-expression at fault.
    pub span: (usize, usize),
    /// What would be accepted, or the name the user probably meant.
    pub help: Option<String>,
    /// The name, when the error is a name the scope does not hold, so that
    /// the caller can say where it is defined (a later `let`).
    pub unknown_name: Option<String>,
}

impl FormulaError {
    pub(super) fn new(span: (usize, usize), message: impl Into<String>) -> Self {
        FormulaError {
            message: message.into(),
            span,
            help: None,
            unknown_name: None,
        }
    }

    pub(super) fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// The text the span covers (empty if the span does not fit `text`).
    pub fn snippet<'t>(&self, text: &'t str) -> &'t str {
        text.get(self.span.0..self.span.1).unwrap_or("")
    }
}

impl fmt::Display for FormulaError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)?;
        if let Some(h) = &self.help {
            write!(f, " (help: {h})")?;
        }
        Ok(())
    }
}

impl std::error::Error for FormulaError {}

/// A dimension in words with its SI unit: `force [N]`, `dimensionless [-]`,
/// or, for exponents casebook has no name for,
/// `length^2/time [m^2/s]`.
pub(super) fn quantity(exps: [i8; 5]) -> String {
    match dims::by_exps(exps) {
        Some(d) => format!("{} [{}]", d.name, d.si_unit),
        None => format!("{} [{}]", format_exps(exps), si_symbol(exps)),
    }
}

/// Optimal-string-alignment distance (Damerau–Levenshtein with adjacent
/// transpositions, each substring edited once), over chars. Names are short,
/// so the O(n·m) table is cheap; it runs only when compiling fails.
pub(super) fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let (n, m) = (a.len(), b.len());
    let mut d = vec![vec![0usize; m + 1]; n + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=n {
        for j in 1..=m {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[n][m]
}

/// The known name closest to `typed`: a name equal but for letter case first,
/// else the nearest within edit distance 2 that is also shorter than `typed`
/// (so a one-letter typo such as `x` does not "suggest" every other one-letter
/// name). Ties go to the first candidate, so the caller's order decides.
pub fn did_you_mean<'c>(
    typed: &str,
    candidates: impl IntoIterator<Item = &'c str> + Clone,
) -> Option<&'c str> {
    if let Some(c) = candidates
        .clone()
        .into_iter()
        .find(|c| c.eq_ignore_ascii_case(typed))
    {
        return Some(c);
    }
    let len = typed.chars().count();
    candidates
        .into_iter()
        .map(|c| (edit_distance(typed, c), c))
        .filter(|&(d, _)| d <= 2 && d < len)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}
