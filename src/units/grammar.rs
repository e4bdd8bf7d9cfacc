//! The unit grammar: lexer and recursive-descent parser of unit expressions
//! (`Btu/(hr ft^2 degR)`, `kg m^-3`, `m·s⁻¹`), as described in the module
//! doc of `units`.

use super::atoms::*;

// ---------------------------------------------------------------------------
// Lexer.

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Tok<'a> {
    Atom(&'a str),
    Number(&'a str),
    LParen,
    RParen,
    Slash,
    Times,
    Caret,
    Minus,
    Plus,
    /// A run of superscript characters, already a number: `⁻¹` = -1.
    Super(i32),
}

impl std::fmt::Display for Tok<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Tok::Atom(s) | Tok::Number(s) => write!(f, "`{s}`"),
            Tok::LParen => f.write_str("`(`"),
            Tok::RParen => f.write_str("`)`"),
            Tok::Slash => f.write_str("`/`"),
            Tok::Times => f.write_str("`*`"),
            Tok::Caret => f.write_str("`^`"),
            Tok::Minus => f.write_str("`-`"),
            Tok::Plus => f.write_str("`+`"),
            Tok::Super(n) => write!(f, "superscript exponent {n}"),
        }
    }
}

pub(super) fn superscript_digit(c: char) -> Option<i32> {
    let d = match c {
        '⁰' => 0,
        '¹' => 1,
        '²' => 2,
        '³' => 3,
        '⁴' => 4,
        '⁵' => 5,
        '⁶' => 6,
        '⁷' => 7,
        '⁸' => 8,
        '⁹' => 9,
        _ => return None,
    };
    Some(d)
}

pub(super) fn is_atom_char(c: char) -> bool {
    c.is_alphabetic() || c == '°'
}

pub(super) fn lex(text: &str) -> Result<Vec<Tok<'_>>, String> {
    let mut tokens = Vec::new();
    let mut chars = text.char_indices().peekable();
    // Consume a run of chars matching `pred` starting at `start`; its slice.
    let run = |chars: &mut std::iter::Peekable<std::str::CharIndices<'_>>,
               start: usize,
               pred: fn(char) -> bool| {
        let mut end = text.len();
        while let Some(&(i, c)) = chars.peek() {
            if !pred(c) {
                end = i;
                break;
            }
            chars.next();
        }
        &text[start..end]
    };
    // Two factors must be separated by a space or an operator: `m^2m` or `%%`
    // is far more likely a typo than a product.
    let mut space_before = false;
    while let Some(&(i, c)) = chars.peek() {
        let tok = match c {
            c if c.is_whitespace() => {
                chars.next();
                space_before = true;
                continue;
            }
            c if is_atom_char(c) => Tok::Atom(run(&mut chars, i, is_atom_char)),
            '%' => {
                chars.next();
                Tok::Atom("%")
            }
            c if c.is_ascii_digit() => Tok::Number(run(&mut chars, i, |c| c.is_ascii_digit())),
            '⁻' | '¹' | '²' | '³' | '⁰' | '⁴'..='⁹' => {
                Tok::Super(lex_superscript(&mut chars)?)
            }
            _ => {
                chars.next();
                match c {
                    '(' => Tok::LParen,
                    ')' => Tok::RParen,
                    '/' => Tok::Slash,
                    '*' | '·' | '⋅' | '×' => Tok::Times,
                    '^' => Tok::Caret,
                    '-' | '−' => Tok::Minus,
                    '+' => Tok::Plus,
                    _ => {
                        return Err(format!(
                            "unexpected character `{c}`; write products with a space, `*` or `·`, \
                             quotients with `/`, powers with `^2` or `²`"
                        ));
                    }
                }
            }
        };
        let starts_factor = matches!(tok, Tok::Atom(_) | Tok::LParen);
        // After `)` or a superscript (`m²K`) the boundary is visible; after a
        // letter or an ASCII exponent digit it is not.
        let prev_ends_factor = matches!(tokens.last(), Some(Tok::Atom(_) | Tok::Number(_)));
        if starts_factor && prev_ends_factor && !space_before {
            return Err(format!(
                "`{}` follows the previous symbol without a separator; write products with a space, `*` or `·`",
                &text[i..].chars().take(8).collect::<String>()
            ));
        }
        space_before = false;
        tokens.push(tok);
    }
    Ok(tokens)
}

/// `⁻¹²` → -12. Called with the first superscript character next.
pub(super) fn lex_superscript(
    chars: &mut std::iter::Peekable<std::str::CharIndices<'_>>,
) -> Result<i32, String> {
    let negative = chars.next_if(|&(_, c)| c == '⁻').is_some();
    let mut value: i32 = 0;
    let mut digits = 0;
    while let Some((_, c)) = chars.peek().copied() {
        let Some(d) = superscript_digit(c) else { break };
        chars.next();
        digits += 1;
        value = value * 10 + d;
        if value > MAX_EXP {
            return Err(format!("exponent larger than {MAX_EXP}"));
        }
    }
    if digits == 0 {
        return Err("superscript `⁻` must be followed by superscript digits, as in `m⁻¹`".into());
    }
    Ok(if negative { -value } else { value })
}

// ---------------------------------------------------------------------------
// Parser.

pub(super) enum ParseError {
    Syntax(String),
    /// An atom that is not in the table.
    Unknown(String),
}

pub(super) fn syn<T>(reason: impl Into<String>) -> Result<T, ParseError> {
    Err(ParseError::Syntax(reason.into()))
}

/// The value of a (sub)expression.
#[derive(Clone, Copy)]
pub(super) struct Term {
    pub(super) exps: [i32; 5],
    pub(super) scale: f64,
    /// The atom, if this term is exactly one atom to the first power.
    pub(super) lone: Option<&'static Atom>,
}

impl Term {
    const ONE: Term = Term {
        exps: [0; 5],
        scale: 1.0,
        lone: None,
    };

    fn combine(self, other: Term, sign: i32) -> Result<Term, ParseError> {
        let mut exps = self.exps;
        for (e, o) in exps.iter_mut().zip(other.exps) {
            *e += sign * o;
        }
        let scale = if sign > 0 {
            self.scale * other.scale
        } else {
            self.scale / other.scale
        };
        checked(Term {
            exps,
            scale,
            lone: None,
        })
    }

    fn pow(self, n: i32) -> Result<Term, ParseError> {
        if n == 1 {
            return Ok(self);
        }
        checked(Term {
            exps: self.exps.map(|e| e * n),
            scale: self.scale.powi(n),
            lone: None,
        })
    }
}

/// Keep exponents within `i8`; |e| ≤ MAX_EXP before each operation keeps the
/// intermediate arithmetic far from `i32` overflow.
pub(super) fn checked(t: Term) -> Result<Term, ParseError> {
    if t.exps.iter().any(|e| e.abs() > MAX_EXP) {
        return syn(format!("a combined exponent exceeds {MAX_EXP}"));
    }
    Ok(t)
}

pub(super) struct Parser<'a> {
    pub(super) tokens: Vec<Tok<'a>>,
    pub(super) pos: usize,
    pub(super) depth: usize,
}

impl<'a> Parser<'a> {
    pub(super) fn peek(&self) -> Option<Tok<'a>> {
        self.tokens.get(self.pos).copied()
    }

    fn eat(&mut self, tok: Tok<'_>) -> bool {
        let hit = self.peek() == Some(tok);
        if hit {
            self.pos += 1;
        }
        hit
    }

    /// `quotient := product ("/" product)*`
    pub(super) fn quotient(&mut self) -> Result<Term, ParseError> {
        let mut acc = self.product()?;
        while self.eat(Tok::Slash) {
            let den = self.product()?;
            acc = acc.combine(den, -1)?;
        }
        Ok(acc)
    }

    /// `product := power ([*·] power)*`, juxtaposition included.
    fn product(&mut self) -> Result<Term, ParseError> {
        let mut acc = self.power()?;
        loop {
            let explicit = self.eat(Tok::Times);
            let starts_factor = matches!(
                self.peek(),
                Some(Tok::Atom(_) | Tok::Number(_) | Tok::LParen)
            );
            if !(explicit || starts_factor) {
                return Ok(acc);
            }
            acc = acc.combine(self.power()?, 1)?;
        }
    }

    /// `power := primary [exponent]`
    fn power(&mut self) -> Result<Term, ParseError> {
        let base = self.primary()?;
        match self.exponent()? {
            Some(n) => base.pow(n),
            None => Ok(base),
        }
    }

    fn exponent(&mut self) -> Result<Option<i32>, ParseError> {
        if let Some(Tok::Super(n)) = self.peek() {
            self.pos += 1;
            return Ok(Some(n));
        }
        if !self.eat(Tok::Caret) {
            return Ok(None);
        }
        let negative = if self.eat(Tok::Minus) {
            true
        } else {
            self.eat(Tok::Plus);
            false
        };
        let Some(Tok::Number(digits)) = self.peek() else {
            let after = self
                .peek()
                .map_or("end of text".to_string(), |t| t.to_string());
            return syn(format!(
                "`^` must be followed by an integer exponent such as `^2` or `^-1`, not {after}"
            ));
        };
        self.pos += 1;
        let n = match digits.parse::<i32>() {
            Ok(n) if n <= MAX_EXP => n,
            _ => return syn(format!("exponent larger than {MAX_EXP}")),
        };
        Ok(Some(if negative { -n } else { n }))
    }

    /// `primary := ATOM | "1" | "(" quotient ")"`
    fn primary(&mut self) -> Result<Term, ParseError> {
        let Some(tok) = self.peek() else {
            return syn(
                match self.pos.checked_sub(1).and_then(|p| self.tokens.get(p)) {
                    Some(prev) => format!("expected a unit after {prev}"),
                    None => "expected a unit".to_string(),
                },
            );
        };
        self.pos += 1;
        match tok {
            Tok::Atom(symbol) => match lookup_atom(symbol) {
                Some(a) => Ok(Term {
                    exps: a.exps.map(i32::from),
                    scale: a.scale,
                    lone: Some(a),
                }),
                None => Err(ParseError::Unknown(symbol.to_string())),
            },
            Tok::Number("1") => Ok(Term::ONE),
            Tok::Number(n) => syn(format!(
                "the number `{n}` cannot be a factor (only `1`, as in `1/K`); \
                 write powers as `m^2` or `m²`"
            )),
            Tok::LParen => self.group(),
            Tok::RParen if self.tokens.get(self.pos.wrapping_sub(2)) == Some(&Tok::LParen) => {
                syn("empty parentheses `()`")
            }
            Tok::RParen => syn("unbalanced parenthesis: `)` without `(`"),
            t => syn(format!("expected a unit, found {t}")),
        }
    }

    /// After `(`: `quotient ")"`, bounded in depth.
    fn group(&mut self) -> Result<Term, ParseError> {
        if self.depth >= MAX_DEPTH {
            return syn(format!("parentheses nested deeper than {MAX_DEPTH} levels"));
        }
        self.depth += 1;
        let inner = self.quotient()?;
        self.depth -= 1;
        if !self.eat(Tok::RParen) {
            return syn(match self.peek() {
                None => "unbalanced parenthesis: `(` without `)`".to_string(),
                Some(t) => format!("expected `)`, found {t}"),
            });
        }
        Ok(inner)
    }
}

/// Longest unit text accepted (characters).
pub(super) const MAX_CHARS: usize = 200;
/// Deepest parenthesis nesting accepted.
pub(super) const MAX_DEPTH: usize = 16;
/// Largest exponent magnitude, per literal and in the result (fits `i8`).
pub(super) const MAX_EXP: i32 = 100;

/// The unit text for an error message, cut short if very long.
pub(super) fn shorten(text: &str) -> String {
    const KEEP: usize = 40;
    match text.char_indices().nth(KEEP) {
        Some((i, _)) => format!("{}…", &text[..i]),
        None => text.to_string(),
    }
}
