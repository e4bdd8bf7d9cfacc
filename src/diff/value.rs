//! What the readers of a report folder share: a cell of a results table
//! as read back, and why a folder cannot be read. Kept apart from
//! [`super::read`] so that the stats reader ([`super::stats`]), which
//! [`super::read`] calls, does not import its caller.

use crate::format::FormatError;
use crate::format::results::Role;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Why a report folder cannot be compared.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{0} is not a folder")]
    NotAFolder(PathBuf),
    #[error(transparent)]
    Format(#[from] FormatError),
}

impl ReadError {
    pub fn corrupt(path: &Path, what: &'static str, message: impl Into<String>) -> Self {
        ReadError::Format(FormatError::corrupt(path, what, message))
    }

    /// An I/O error reading or writing `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        ReadError::Format(FormatError::Io {
            path: path.to_path_buf(),
            source,
        })
    }
}

/// One cell of a results table as read back.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Value {
    Null,
    Bool(bool),
    Number(f64),
    Text(String),
}

impl Value {
    pub fn as_text(&self) -> String {
        match self {
            Value::Null => String::new(),
            Value::Bool(b) => b.to_string(),
            Value::Number(v) => {
                let mut b = ryu::Buffer::new();
                b.format(*v).to_string()
            }
            Value::Text(t) => t.clone(),
        }
    }

    /// A `results.csv` field as a value: the `meta` columns are text; in the
    /// others an empty field is `Null`, `true`/`false` a boolean, a finite
    /// decimal number a number, and anything else (a choice) text.
    pub fn parse(field: &[u8], role: Role) -> Value {
        if role == Role::Meta {
            return Value::Text(String::from_utf8_lossy(field).into_owned());
        }
        match field {
            b"" => Value::Null,
            b"true" => Value::Bool(true),
            b"false" => Value::Bool(false),
            _ => match parse_number(field) {
                Some(v) => Value::Number(v),
                None => Value::Text(String::from_utf8_lossy(field).into_owned()),
            },
        }
    }
}

/// A field that is a finite decimal number (what [`Value::parse`] reads as
/// [`Value::Number`]), without allocating.
pub fn parse_number(field: &[u8]) -> Option<f64> {
    match field {
        [c, ..] if c.is_ascii_digit() || matches!(c, b'-' | b'+' | b'.') => {
            std::str::from_utf8(field)
                .ok()
                .and_then(|t| t.parse::<f64>().ok())
                .filter(|v| v.is_finite())
        }
        _ => None,
    }
}
