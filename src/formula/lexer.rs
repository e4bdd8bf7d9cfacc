//! Lexer: formula text into tokens, each with its byte span.
//!
//! Numbers are decimal (`1`, `2.5`, `.5`, `1e-3`, `6.02E23`); there are no
//! hexadecimal, digit separators or signs inside a number (a leading `-` is
//! the unary operator). A bracketed unit, `[lbf]`, is one token holding the
//! text between the brackets; the parser accepts it only right after a number.

use super::error::FormulaError;
use super::parser::CmpOp;

#[derive(Debug, Clone, PartialEq)]
pub(super) enum Tok {
    Number(f64),
    /// The text between `[` and `]`, untrimmed.
    Unit(String),
    Name(String),
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
    Cmp(CmpOp),
    /// End of the text (its span is empty, at the end).
    End,
}

impl Tok {
    /// How a token is named in "expected …, found …" messages.
    pub(super) fn describe(&self) -> String {
        match self {
            Tok::Number(_) => "a number".into(),
            Tok::Unit(u) => format!("the unit `[{u}]`"),
            Tok::Name(n) => format!("the name `{n}`"),
            Tok::Plus => "`+`".into(),
            Tok::Minus => "`-`".into(),
            Tok::Star => "`*`".into(),
            Tok::Slash => "`/`".into(),
            Tok::Caret => "`^`".into(),
            Tok::LParen => "`(`".into(),
            Tok::RParen => "`)`".into(),
            Tok::Comma => "`,`".into(),
            Tok::Cmp(op) => format!("`{}`", op.symbol()),
            Tok::End => "the end of the formula".into(),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub(super) struct Token {
    pub tok: Tok,
    pub span: (usize, usize),
}

/// Split `text` into tokens, ending with [`Tok::End`].
pub(super) fn lex(text: &str) -> Result<Vec<Token>, FormulaError> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let start = i;
        let one = |tok: Tok| Token {
            tok,
            span: (start, start + 1),
        };
        match c {
            b' ' | b'\t' | b'\r' | b'\n' => {
                i += 1;
                continue;
            }
            b'0'..=b'9' | b'.' => {
                let end = number_end(bytes, i);
                let s = &text[i..end];
                let value: f64 = s.parse().map_err(|_| {
                    FormulaError::new((i, end), format!("`{s}` is not a number"))
                        .help("numbers are written like 2, 2.5, .5 or 1e-3")
                })?;
                out.push(Token {
                    tok: Tok::Number(value),
                    span: (i, end),
                });
                i = end;
                continue;
            }
            b'A'..=b'Z' | b'a'..=b'z' | b'_' => {
                let mut end = i + 1;
                while end < bytes.len()
                    && (bytes[end].is_ascii_alphanumeric() || bytes[end] == b'_')
                {
                    end += 1;
                }
                out.push(Token {
                    tok: Tok::Name(text[i..end].to_string()),
                    span: (i, end),
                });
                i = end;
                continue;
            }
            b'[' => {
                let Some(close) = text[i + 1..].find([']', '[']) else {
                    return Err(FormulaError::new((i, i + 1), "`[` is never closed").help(
                        "a unit is written in brackets after a number, as in `9.81 [m/s^2]`",
                    ));
                };
                let close = i + 1 + close;
                if bytes[close] == b'[' {
                    return Err(FormulaError::new((i, i + 1), "`[` is never closed").help(
                        "a unit is written in brackets after a number, as in `9.81 [m/s^2]`",
                    ));
                }
                out.push(Token {
                    tok: Tok::Unit(text[i + 1..close].to_string()),
                    span: (i, close + 1),
                });
                i = close + 1;
                continue;
            }
            b']' => {
                return Err(FormulaError::new((i, i + 1), "`]` without `[`"));
            }
            b'+' => out.push(one(Tok::Plus)),
            b'-' => out.push(one(Tok::Minus)),
            b'*' => out.push(one(Tok::Star)),
            b'/' => out.push(one(Tok::Slash)),
            b'^' => out.push(one(Tok::Caret)),
            b'(' => out.push(one(Tok::LParen)),
            b')' => out.push(one(Tok::RParen)),
            b',' => out.push(one(Tok::Comma)),
            b'<' | b'>' | b'=' | b'!' => {
                let eq = bytes.get(i + 1) == Some(&b'=');
                let op = match (c, eq) {
                    (b'<', false) => CmpOp::Lt,
                    (b'<', true) => CmpOp::Le,
                    (b'>', false) => CmpOp::Gt,
                    (b'>', true) => CmpOp::Ge,
                    (b'=', true) => CmpOp::Eq,
                    (b'!', true) => CmpOp::Ne,
                    (b'=', false) => {
                        return Err(
                            FormulaError::new((i, i + 1), "`=` is not an operator").help(
                                "compare with `==`; a formula is an expression, not an assignment",
                            ),
                        );
                    }
                    _ => {
                        return Err(FormulaError::new((i, i + 1), "`!` is not an operator")
                            .help("`!=` means not equal"));
                    }
                };
                let len = if eq { 2 } else { 1 };
                out.push(Token {
                    tok: Tok::Cmp(op),
                    span: (i, i + len),
                });
                i += len;
                continue;
            }
            _ => {
                let ch = text[i..].chars().next().unwrap_or('?');
                let end = i + ch.len_utf8();
                return Err(FormulaError::new(
                    (i, end),
                    format!("unexpected character `{ch}`"),
                )
                .help("a formula holds numbers, [units], names, + - * / ^, parentheses, commas and comparisons"));
            }
        }
        i += 1;
    }
    out.push(Token {
        tok: Tok::End,
        span: (text.len(), text.len()),
    });
    Ok(out)
}

/// End of the number starting at `i`: digits, an optional fraction, an
/// optional exponent `e[+-]digits` (an `e` not followed by digits is not part
/// of the number, so `2e` lexes as `2` then the name `e`, an error later).
/// Runs of digits and dots are taken whole so that `1.2.3` is one bad number.
fn number_end(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            return j;
        }
    }
    i
}
