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
