//! The seam between file formats and cell parsing.
//!
//! A [`Record`] is one row of cells, whether a CSV record or a worksheet row;
//! the parser reads headers and cases from records alone, so units in
//! headers, sweeps and every other cell syntax are read by one piece of code
//! for every format. A worksheet's numbers arrive as numbers ([`Field::Number`]),
//! never as text to be parsed again.

/// One cell as its format gives it.
#[derive(Debug, Clone, PartialEq)]
pub enum Field<'a> {
    /// Text (every CSV field; a worksheet's text cells).
    Text(&'a str),
    /// A worksheet's numeric cell (or the cached value of its formula).
    Number(f64),
    /// A worksheet's boolean cell.
    Bool(bool),
    /// A worksheet cell no parameter takes as it is: a date, a time, a duration.
    Date,
    /// A formula whose cached value is an error such as `#DIV/0!`.
    FormulaError(String),
}

impl Field<'_> {
    /// Empty or only whitespace (an empty cell takes the parameter's default).
    pub fn is_blank(&self) -> bool {
        matches!(self, Field::Text(t) if t.trim().is_empty())
    }

    /// The text of a text cell (empty otherwise).
    pub fn text(&self) -> &str {
        match self {
            Field::Text(t) => t,
            _ => "",
        }
    }

    /// What the cell holds, for messages: "a date", "the boolean TRUE", …
    pub fn describe(&self) -> String {
        match self {
            Field::Text(t) => format!("the text {}", super::error::quote(t)),
            Field::Number(v) => format!("the number {}", super::fmt_num(*v)),
            Field::Bool(b) => format!("the boolean {}", if *b { "TRUE" } else { "FALSE" }),
            Field::Date => "a date or time".into(),
            Field::FormulaError(e) => format!("the formula error `{e}`"),
        }
    }
}

/// One row of cells.
#[allow(clippy::len_without_is_empty)]
pub trait Record {
    /// Number of cells (fields).
    fn len(&self) -> usize;
    /// Cell `i` (0-based, `i < len()`).
    fn field(&self, i: usize) -> Field<'_>;
}

impl Record for csv::StringRecord {
    fn len(&self) -> usize {
        csv::StringRecord::len(self)
    }
    fn field(&self, i: usize) -> Field<'_> {
        Field::Text(&self[i])
    }
}
