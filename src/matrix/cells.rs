//! Cells: one cell's text as a typed, unit-converted value (number,
//! integer, bool, choice), decimal-comma hints, and how numbers and ranges
//! are written in messages.

use super::*;

impl<'a> Parser<'a> {
    /// A parameter cell of a decimal-comma file with its commas made points;
    /// a decimal point there means the file mixes conventions.
    pub(super) fn decimal_point<'c>(
        &self,
        cell: &'c str,
        spec: &ParamSpec,
        line: u64,
        col: usize,
    ) -> Result<Cow<'c, str>, FileError> {
        if !self.dialect.decimal_comma
            || !matches!(&spec.kind, ParamKind::Number(_) | ParamKind::Integer)
        {
            return Ok(Cow::Borrowed(cell));
        }
        if cell.contains('.') {
            return Err(self
                .cell_error(
                    line,
                    col,
                    format!(
                        "{} has a decimal point, but this file writes decimal commas ({})",
                        error::quote(cell),
                        if self.dialect.detected {
                            "detected: its header line holds semicolons and no comma"
                        } else {
                            "its `# decimal: ,` directive says so"
                        }
                    ),
                )
                .help(format!(
                    "write {} (thousands separators are not read), or declare the file's conventions with `# delimiter: ;` and `# decimal: .`",
                    error::quote(&cell.replace('.', ","))
                )));
        }
        Ok(if cell.contains(',') {
            Cow::Owned(cell.replace(',', "."))
        } else {
            Cow::Borrowed(cell)
        })
    }

    /// Type a worksheet's non-text cell for a parameter: a number goes to
    /// the value as it is (the column's unit conversion applies), a boolean
    /// to a yes/no parameter; dates and formula errors are file errors.
    pub(super) fn typed_cell(
        &self,
        field: &Field<'_>,
        spec: &ParamSpec,
        conversion: Conversion,
        line: u64,
        col: usize,
    ) -> Result<(Option<Value>, Option<String>), FileError> {
        match (field, &spec.kind) {
            (Field::Number(v), ParamKind::Number(_) | ParamKind::Integer) => {
                self.typed(Raw::Number(*v), spec, conversion, line, col)
            }
            (Field::Number(v), _) => {
                self.typed(Raw::Text(&fmt_num(*v)), spec, conversion, line, col)
            }
            (Field::Bool(b), ParamKind::Bool) => Ok((Some(Value::Bool(*b)), None)),
            (Field::Text(t), _) => self.typed(Raw::Text(t), spec, conversion, line, col),
            (other, kind) => {
                let accepted = match kind {
                    ParamKind::Number(dim) => format!(
                        "a number (its unit, {}, goes in the header), or text such as a sweep `1;2;4`; format the cell as a number or text",
                        dim.name
                    ),
                    ParamKind::Integer => "a whole number such as `3`".into(),
                    ParamKind::Bool => "TRUE or FALSE, or one of true, false, yes, no, 1, 0".into(),
                    ParamKind::Choice(names) => format!("one of: {}", names.join(", ")),
                };
                let hint = if matches!(other, Field::FormulaError(_)) {
                    "; fix the formula or type the value"
                } else {
                    ""
                };
                Err(self
                    .cell_error(
                        line,
                        col,
                        format!(
                            "{} is not a valid value for `{}`",
                            other.describe(),
                            spec.name
                        ),
                    )
                    .help(format!("{accepted}{hint}")))
            }
        }
    }

    /// Type one cell item for a parameter. A file error for text that does not
    /// parse; `(None, Some(msg))` for a value that parses but is not allowed.
    pub(super) fn typed(
        &self,
        item: Raw<'_>,
        spec: &ParamSpec,
        conversion: Conversion,
        line: u64,
        col: usize,
    ) -> Result<(Option<Value>, Option<String>), FileError> {
        // Messages are built only on the (rare) error paths: this runs per cell.
        let here = || format!("{} `{}`", self.place(line, col), spec.name);
        // `shown` gives the value as written, for the message only.
        let not_allowed = |v: f64, shown: &dyn Fn() -> String| {
            if !v.is_finite() {
                Some(format!("{}: {} is not a finite number", here(), shown()))
            } else if !spec.range.contains(v) {
                let range = match (&spec.kind, self.header[col].unit.as_deref()) {
                    (ParamKind::Number(_), Some(u)) if !u.is_empty() => {
                        describe_range_in(&spec.range, conversion, u)
                    }
                    _ => describe_range(&spec.range, &spec.kind),
                };
                Some(format!(
                    "{}: {} is out of range; {} must be {range}",
                    here(),
                    shown(),
                    spec.name,
                ))
            } else {
                None
            }
        };
        let bad_text = |text: &str, accepted: String| {
            self.cell_error(
                line,
                col,
                format!(
                    "{} is not a valid value for `{}`",
                    error::quote(text),
                    spec.name
                ),
            )
            .help(accepted)
        };
        match (&spec.kind, item) {
            (ParamKind::Number(_), Raw::Number(raw)) => {
                let si = conversion.to_si(raw);
                match not_allowed(si, &|| fmt_num(raw)) {
                    Some(e) => Ok((None, Some(e))),
                    None => Ok((Some(Value::Number(si)), None)),
                }
            }
            (ParamKind::Number(dim), Raw::Text(t)) => {
                let Some(raw) = parse_number(t) else {
                    return Err(bad_text(
                        t,
                        format!(
                            "a number such as `2.5`, `-1e-3` or a sweep; its unit ({}) goes in the header",
                            dim.name
                        ),
                    ));
                };
                let si = conversion.to_si(raw);
                match not_allowed(si, &|| t.to_string()) {
                    Some(e) => Ok((None, Some(e))),
                    None => Ok((Some(Value::Number(si)), None)),
                }
            }
            (ParamKind::Integer, item) => {
                let v = match item {
                    Raw::Number(v) => Some(v),
                    Raw::Text(t) => parse_number(t),
                };
                match v {
                    Some(v) if v.is_finite() && v.fract() == 0.0 && v.abs() < 9.0e15 => {
                        match not_allowed(v, &|| fmt_num(v)) {
                            Some(e) => Ok((None, Some(e))),
                            None => Ok((Some(Value::Integer(v as i64)), None)),
                        }
                    }
                    _ => Err(bad_text(&item.text(), "a whole number such as `3`".into())),
                }
            }
            (ParamKind::Bool, Raw::Text(t)) => match t.to_ascii_lowercase().as_str() {
                "true" | "yes" | "1" => Ok((Some(Value::Bool(true)), None)),
                "false" | "no" | "0" => Ok((Some(Value::Bool(false)), None)),
                _ => Err(bad_text(t, "one of true, false, yes, no, 1, 0".into())),
            },
            (ParamKind::Choice(names), Raw::Text(t)) => {
                match names.iter().position(|n| n.eq_ignore_ascii_case(t)) {
                    Some(i) => Ok((Some(Value::Choice(i)), None)),
                    None => Err(bad_text(
                        t,
                        format!(
                            "{}one of: {}",
                            crate::suggest::did_you_mean(t, names.iter()),
                            names.join(", ")
                        ),
                    )),
                }
            }
            (ParamKind::Bool | ParamKind::Choice(_), Raw::Number(_)) => Err(self
                .cell_error(
                    line,
                    col,
                    format!("`{}` takes names, not a numeric range", spec.name),
                )
                .help("list the values instead, e.g. `a;b;c`")),
        }
    }
}

/// A cell's value before it is typed: text as written (trimmed), or a
/// number a range or a distribution produced, in the column's unit.
/// Borrowed, so typing a cell allocates nothing.
#[derive(Debug, Clone, Copy)]
pub(super) enum Raw<'t> {
    Text(&'t str),
    Number(f64),
}

impl Raw<'_> {
    /// The value as written, for messages.
    fn text(self) -> String {
        match self {
            Raw::Text(t) => t.to_string(),
            Raw::Number(v) => fmt_num(v),
        }
    }
}

impl sweep::Item {
    pub(super) fn raw(&self) -> Raw<'_> {
        match self {
            sweep::Item::Text(t) => Raw::Text(t),
            sweep::Item::Number(v) => Raw::Number(*v),
        }
    }
}

/// Describe a range in the parameter's default unit, e.g. `> 0 kg`.
pub fn describe_range(r: &Range, kind: &ParamKind) -> String {
    match kind {
        ParamKind::Number(dim) => match units::conversion(dim.default_unit, dim) {
            Ok(c) => describe_range_in(r, c, dim.default_unit),
            Err(_) => describe_range_in(r, Conversion::IDENTITY, dim.si_unit),
        },
        _ => describe_range_in(r, Conversion::IDENTITY, "-"),
    }
}

/// Describe a range in the unit a column is written in (`conversion` is that
/// unit's conversion to SI), so a message uses the user's own unit.
pub fn describe_range_in(r: &Range, conversion: Conversion, unit: &str) -> String {
    let show = |v: f64| {
        let x = fmt_num(conversion.from_si(v));
        if unit.is_empty() || unit == "-" {
            x
        } else {
            format!("{x} {unit}")
        }
    };
    let lo = match r.min {
        Bound::Unbounded => None,
        Bound::Inclusive(v) => Some(format!("≥ {}", show(v))),
        Bound::Exclusive(v) => Some(format!("> {}", show(v))),
    };
    let hi = match r.max {
        Bound::Unbounded => None,
        Bound::Inclusive(v) => Some(format!("≤ {}", show(v))),
        Bound::Exclusive(v) => Some(format!("< {}", show(v))),
    };
    match (lo, hi) {
        (None, None) => "any finite number".into(),
        (Some(l), None) => l,
        (None, Some(h)) => h,
        (Some(l), Some(h)) => format!("{l} and {h}"),
    }
}
