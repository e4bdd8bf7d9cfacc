//! How a CSV file separates fields and writes decimals.
//!
//! Excel and LibreOffice write CSV in the conventions of the user's locale: in
//! much of Europe fields are separated by `;` and numbers use a decimal comma
//! (`0,25`). A file says which it uses with directives,
//!
//! ```text
//! # delimiter: ;
//! # decimal: ,
//! ```
//!
//! or, without a `# delimiter:` directive, casebook detects the common case:
//! a header line that holds semicolons and no comma is read as `;`-separated
//! with decimal commas. A file that then mixes the conventions (a
//! comma-separated row, a decimal point) is a file error at the first line
//! that disagrees, never a guess.

/// The conventions of one CSV file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dialect {
    /// The field separator (`,` `;` tab or `|`).
    pub delimiter: u8,
    /// Numbers are written with a decimal comma (`0,25`).
    pub decimal_comma: bool,
    /// The conventions were detected from the header line, not declared.
    pub detected: bool,
}

impl Default for Dialect {
    fn default() -> Self {
        Dialect {
            delimiter: b',',
            decimal_comma: false,
            detected: false,
        }
    }
}

/// A `# delimiter:` or `# decimal:` directive that cannot be read.
#[derive(Debug, Clone, PartialEq)]
pub struct DialectError {
    pub line: u64,
    pub message: String,
    pub help: &'static str,
}

impl Dialect {
    /// A sentence for the matrix page when the file is not plain
    /// comma-separated CSV with decimal points.
    pub fn describe(&self) -> Option<String> {
        if *self == Dialect::default() {
            return None;
        }
        let sep = match self.delimiter {
            b'\t' => "tab-separated".to_string(),
            b',' => "comma-separated".to_string(),
            d => format!("`{}`-separated", char::from(d)),
        };
        let dec = if self.decimal_comma {
            "decimal commas"
        } else {
            "decimal points"
        };
        Some(if self.detected {
            format!(
                "Read as {sep} with {dec}: the header line holds semicolons and no comma (the CSV Excel writes in locales with a decimal comma)."
            )
        } else {
            format!("Read as {sep} with {dec}, as the file's directives say.")
        })
    }
}

/// The conventions of CSV `text` (BOM already removed): its leading
/// `# delimiter:` / `# decimal:` directives, else detection on the header line.
pub fn of(text: &str) -> Result<Dialect, DialectError> {
    let mut delimiter = None;
    let mut decimal = None;
    let mut header = None;
    for (i, line) in text.lines().enumerate() {
        let n = i as u64 + 1;
        let trimmed = line.trim();
        if trimmed.is_empty() {
            continue;
        }
        let Some(rest) = trimmed.strip_prefix('#') else {
            header = Some(trimmed);
            break;
        };
        let Some((key, value)) = rest.split_once(':') else {
            continue;
        };
        match key.trim() {
            "delimiter" => {
                delimiter = Some(match value.trim() {
                    "," => b',',
                    ";" => b';',
                    "tab" | "\\t" => b'\t',
                    "|" => b'|',
                    other => {
                        return Err(DialectError {
                            line: n,
                            message: format!("bad directive: unknown delimiter `{other}`"),
                            help: "write `# delimiter: ;` (or `,`, `|`, `tab`)",
                        });
                    }
                })
            }
            "decimal" => {
                decimal = Some(match value.trim() {
                    "," => (true, n),
                    "." => (false, n),
                    other => {
                        return Err(DialectError {
                            line: n,
                            message: format!("bad directive: unknown decimal mark `{other}`"),
                            help: "write `# decimal: ,` (decimal comma) or `# decimal: .` (decimal point)",
                        });
                    }
                })
            }
            _ => {}
        }
    }
    let detected =
        delimiter.is_none() && header.is_some_and(|h| h.contains(';') && !h.contains(','));
    let delimiter = delimiter.unwrap_or(if detected { b';' } else { b',' });
    let decimal_comma = decimal.map_or(detected, |(comma, _)| comma);
    if decimal_comma && delimiter == b',' {
        return Err(DialectError {
            line: decimal.map_or(1, |(_, line)| line),
            message: "a file with decimal commas cannot also separate fields with commas".into(),
            help: "add `# delimiter: ;` (and save the file `;`-separated), or write decimal points",
        });
    }
    Ok(Dialect {
        delimiter,
        decimal_comma,
        detected,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detection_needs_semicolons_and_no_comma_in_the_header() {
        let d = of("# title: x\ncase;solver;n\na;b;1,5\n").unwrap();
        assert_eq!(
            (d.delimiter, d.decimal_comma, d.detected),
            (b';', true, true)
        );
        assert!(
            d.describe()
                .unwrap()
                .contains("the header line holds semicolons")
        );
        assert_eq!(of("case,solver,n\n").unwrap(), Dialect::default());
        assert_eq!(of("case,solver;x,n\n").unwrap(), Dialect::default());
        assert_eq!(Dialect::default().describe(), None);
    }

    #[test]
    fn directives_override_detection() {
        let d = of("# delimiter: ;\ncase;solver\n").unwrap();
        assert_eq!(
            (d.delimiter, d.decimal_comma, d.detected),
            (b';', false, false)
        );
        let d = of("# decimal: .\ncase;solver\n").unwrap();
        assert_eq!((d.delimiter, d.decimal_comma), (b';', false));
        let d = of("# delimiter: tab\n# decimal: ,\ncase\tsolver\n").unwrap();
        assert_eq!((d.delimiter, d.decimal_comma), (b'\t', true));
        let e = of("# title: t\n# delimiter: semicolon\ncase;solver\n").unwrap_err();
        assert_eq!(e.line, 2);
        assert_eq!(
            of("# t: x\n# decimal: ,\ncase,solver\n").unwrap_err().line,
            2
        );
        assert!(of("# decimal: comma\ncase;solver\n").is_err());
    }
}
