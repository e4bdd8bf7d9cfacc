//! Conversion: a unit expression for a dimension into a [`Conversion`] to
//! and from SI, with the limits that keep parsing bounded.

use super::grammar::*;
use super::*;

// ---------------------------------------------------------------------------
// Conversion.

/// The conversion for `unit` (header text between the brackets) into the SI
/// unit of `dim`. An empty string means `dim.default_unit`.
pub fn conversion(unit: &str, dim: &Dimension) -> Result<Conversion, UnitError> {
    let trimmed = unit.trim();
    let text = if trimmed.is_empty() {
        dim.default_unit
    } else {
        trimmed
    };
    let accepted = || dim.common_units.to_vec();
    let (exps, conv) = parse(text).map_err(|e| match e {
        UnitError::Unknown {
            unit, suggestion, ..
        } => UnitError::Unknown {
            // A whole unit mistyped is nearest one of the column's own;
            // an atom of a compound unit, nearest an atom.
            suggestion: (unit == text)
                .then(|| crate::suggest::closest(&unit, dim.common_units.iter().copied()))
                .flatten()
                .or(suggestion),
            unit,
            dimension: dim.name,
            accepted: accepted(),
        },
        UnitError::Syntax { unit, reason } => UnitError::Syntax {
            unit,
            reason: format!(
                "{reason}; accepted units for {}: {}",
                dim.name,
                dim.common_units.join(", ")
            ),
        },
        other => other,
    })?;
    if exps != dim.exps {
        return Err(UnitError::WrongDimension {
            unit: text.to_string(),
            found: describe(exps),
            expected: dim.name,
            accepted: accepted(),
        });
    }
    if dim.absolute_temperature {
        Ok(conv)
    } else {
        // A temperature difference: a lone degF is an interval, not a scale.
        Ok(Conversion {
            scale: conv.scale,
            offset: 0.0,
        })
    }
}

/// Parse any unit expression: its dimension exponents and its conversion to
/// SI. A lone absolute-temperature unit (`degF`) is affine.
///
/// An unknown atom gives [`UnitError::Unknown`] with `dimension` "any
/// quantity" and every known atom as `accepted`; [`conversion`] narrows that
/// to the column's dimension.
pub fn parse(unit: &str) -> Result<([i8; 5], Conversion), UnitError> {
    let text = unit.trim();
    let syntax = |reason: String| UnitError::Syntax {
        unit: shorten(text),
        reason,
    };
    if text.is_empty() {
        return Err(syntax("the unit is empty".into()));
    }
    if text.chars().nth(MAX_CHARS).is_some() {
        return Err(syntax(format!(
            "a unit may have at most {MAX_CHARS} characters"
        )));
    }
    if text == "-" {
        return Ok(([0; 5], Conversion::IDENTITY));
    }
    let tokens = lex(text).map_err(syntax)?;
    let mut parser = Parser {
        tokens,
        pos: 0,
        depth: 0,
    };
    let term = parser.quotient().map_err(|e| match e {
        ParseError::Syntax(reason) => syntax(reason),
        ParseError::Unknown(atom) => {
            let accepted = atom_symbols();
            UnitError::Unknown {
                suggestion: crate::suggest::closest(&atom, accepted.iter().copied()),
                unit: atom,
                dimension: "any quantity",
                accepted,
            }
        }
    })?;
    if let Some(tok) = parser.peek() {
        let reason = match tok {
            Tok::RParen => "unbalanced parenthesis: `)` without `(`".to_string(),
            t => format!("unexpected {t}"),
        };
        return Err(syntax(reason));
    }
    let mut exps = [0i8; 5];
    for (out, e) in exps.iter_mut().zip(term.exps) {
        *out = i8::try_from(e).map_err(|_| syntax(format!("exponent larger than {MAX_EXP}")))?;
    }
    if !(term.scale.is_finite() && term.scale > 0.0) {
        return Err(syntax("conversion factor out of range".into()));
    }
    let offset = term.lone.map_or(0.0, |a| a.offset);
    Ok((
        exps,
        Conversion {
            scale: term.scale,
            offset,
        },
    ))
}
