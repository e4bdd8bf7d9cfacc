//! Parser: tokens into a syntax tree, by recursive descent.
//!
//! ```text
//! comparison := sum ( CMP sum )?            only as the condition of `if` and
//!                                           in `compile_comparison`
//! sum        := product ( ("+" | "-") product )*
//! product    := unary ( ("*" | "/") unary )*
//! unary      := ("-" | "+") unary | power
//! power      := primary ( "^" unary )?      right-associative
//! primary    := NUMBER [UNIT] | NAME | NAME "(" args ")" | "(" sum ")"
//! args       := comparison ( "," comparison )*
//! ```
//!
//! `^` binds tighter than unary minus and is right-associative, as in
//! mathematics and in most programming languages that have it (Python `**`,
//! Fortran `**`, Julia `^`): `-x^2` is `-(x^2)` and `2^3^2` is `2^9 = 512`.
//! **Excel does the opposite on both counts** — its unary negation binds
//! tighter than `^` (`=-2^2` is 4) and `^` is left-associative (`=2^3^2` is
//! 64); see Microsoft, "Calculation operators and precedence in Excel".
//! A formula copied from a spreadsheet may need parentheses.
//!
//! An exponent may carry its own sign: `2^-1` is `2^(-1)`.

use super::error::FormulaError;
use super::lexer::{Tok, Token};

/// How deep a formula may nest (parentheses, calls, unary signs, and chains
/// of operators, which nest on one side). It bounds the recursion of the
/// parser, the checker and the code generator, so no text can overflow the
/// thread's stack.
pub(super) const MAX_NESTING: usize = 256;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

impl BinOp {
    pub(super) fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Pow => "^",
        }
    }
}

/// A comparison operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CmpOp {
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
}

impl CmpOp {
    /// The operator as written: `<`, `<=`, `>`, `>=`, `==`, `!=`.
    pub fn symbol(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
            CmpOp::Eq => "==",
            CmpOp::Ne => "!=",
        }
    }

    /// Whether `a OP b` holds, with IEEE 754 semantics: any comparison with
    /// NaN is false, except `!=`, which is true.
    #[inline]
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            CmpOp::Lt => a < b,
            CmpOp::Le => a <= b,
            CmpOp::Gt => a > b,
            CmpOp::Ge => a >= b,
            CmpOp::Eq => a == b,
            CmpOp::Ne => a != b,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub(super) struct Expr {
    pub kind: Kind,
    /// Bytes of the whole sub-expression.
    pub span: (usize, usize),
}

#[derive(Debug, Clone, PartialEq)]
pub(super) enum Kind {
    /// A number, with the unit text and its span when one follows it.
    Number {
        value: f64,
        unit: Option<(String, (usize, usize))>,
    },
    Name(String),
    Neg(Box<Expr>),
    /// Unary plus: kept so that `+x` keeps its span; it changes nothing.
    Plus(Box<Expr>),
    Binary {
        op: BinOp,
        op_span: (usize, usize),
        lhs: Box<Expr>,
        rhs: Box<Expr>,
    },
    Compare {
        op: CmpOp,
        op_span: (usize, usize),
        lhs: Box<Expr>,
        rhs: Box<Expr>,
    },
    Call {
        name: String,
        name_span: (usize, usize),
        args: Vec<Expr>,
    },
}

/// Parse a whole formula (no top-level comparison).
pub(super) fn parse_expr(tokens: &[Token]) -> Result<Expr, FormulaError> {
    let mut p = Parser { tokens, pos: 0 };
    let e = p.sum(0)?;
    p.finish()?;
    Ok(e)
}

/// Parse `A OP B` for a requirement: a top-level comparison is required.
pub(super) fn parse_comparison(tokens: &[Token]) -> Result<Expr, FormulaError> {
    let mut p = Parser { tokens, pos: 0 };
    let e = p.comparison(0)?;
    p.finish()?;
    Ok(e)
}

struct Parser<'t> {
    tokens: &'t [Token],
    pos: usize,
}

impl Parser<'_> {
    fn peek(&self) -> &Token {
        // The token list always ends with `End`, which is never consumed.
        &self.tokens[self.pos.min(self.tokens.len() - 1)]
    }

    fn bump(&mut self) -> Token {
        let t = self.peek().clone();
        if t.tok != Tok::End {
            self.pos += 1;
        }
        t
    }

    fn finish(&self) -> Result<(), FormulaError> {
        let t = self.peek();
        match &t.tok {
            Tok::End => Ok(()),
            Tok::RParen => Err(FormulaError::new(t.span, "`)` without a matching `(`")),
            Tok::Cmp(op) => Err(FormulaError::new(
                t.span,
                format!("a comparison (`{}`) is not a value here", op.symbol()),
            )
            .help("comparisons are the condition of `if(COND, A, B)` or a requirement")),
            Tok::Unit(_) => Err(unit_misplaced(t)),
            other => Err(FormulaError::new(
                t.span,
                format!("expected an operator, found {}", other.describe()),
            )
            .help("write multiplication explicitly, e.g. `2*x`")),
        }
    }

    fn nested(&self, depth: usize) -> Result<usize, FormulaError> {
        if depth >= MAX_NESTING {
            let t = self.peek();
            return Err(FormulaError::new(
                t.span,
                format!("the formula nests more than {MAX_NESTING} levels deep"),
            )
            .help("split it into several `let` formulas"));
        }
        Ok(depth + 1)
    }

    fn comparison(&mut self, depth: usize) -> Result<Expr, FormulaError> {
        let lhs = self.sum(depth)?;
        let t = self.peek().clone();
        let Tok::Cmp(op) = t.tok else {
            return Ok(lhs);
        };
        self.bump();
        let rhs = self.sum(depth)?;
        if let Tok::Cmp(_) = self.peek().tok {
            let t2 = self.peek();
            return Err(FormulaError::new(t2.span, "comparisons cannot be chained")
                .help("compare two values at a time; write `a < b < c` as two requirements"));
        }
        let span = (lhs.span.0, rhs.span.1);
        Ok(Expr {
            kind: Kind::Compare {
                op,
                op_span: t.span,
                lhs: Box::new(lhs),
                rhs: Box::new(rhs),
            },
            span,
        })
    }

    fn sum(&mut self, depth: usize) -> Result<Expr, FormulaError> {
        let mut lhs = self.product(depth)?;
        let mut height = 0;
        loop {
            let t = self.peek().clone();
            let op = match t.tok {
                Tok::Plus => BinOp::Add,
                Tok::Minus => BinOp::Sub,
                _ => return Ok(lhs),
            };
            // A left-leaning chain nests one level per operator.
            height = self.nested(depth + height)? - depth;
            self.bump();
            let rhs = self.product(depth + height)?;
            lhs = binary(op, t.span, lhs, rhs);
        }
    }

    fn product(&mut self, depth: usize) -> Result<Expr, FormulaError> {
        let mut lhs = self.unary(depth)?;
        let mut height = 0;
        loop {
            let t = self.peek().clone();
            let op = match t.tok {
                Tok::Star => BinOp::Mul,
                Tok::Slash => BinOp::Div,
                _ => return Ok(lhs),
            };
            height = self.nested(depth + height)? - depth;
            self.bump();
            let rhs = self.unary(depth + height)?;
            lhs = binary(op, t.span, lhs, rhs);
        }
    }

    fn unary(&mut self, depth: usize) -> Result<Expr, FormulaError> {
        let depth = self.nested(depth)?;
        let t = self.peek().clone();
        match t.tok {
            Tok::Minus | Tok::Plus => {
                self.bump();
                let inner = self.unary(depth)?;
                let span = (t.span.0, inner.span.1);
                let kind = if t.tok == Tok::Minus {
                    Kind::Neg(Box::new(inner))
                } else {
                    Kind::Plus(Box::new(inner))
                };
                Ok(Expr { kind, span })
            }
            _ => self.power(depth),
        }
    }

    fn power(&mut self, depth: usize) -> Result<Expr, FormulaError> {
        let base = self.primary(depth)?;
        let t = self.peek().clone();
        if t.tok != Tok::Caret {
            return Ok(base);
        }
        self.bump();
        // The exponent is a `unary`: right-associative, and `2^-1` allowed.
        let exp = self.unary(depth)?;
        Ok(binary(BinOp::Pow, t.span, base, exp))
    }

    fn primary(&mut self, depth: usize) -> Result<Expr, FormulaError> {
        let t = self.bump();
        match t.tok {
            Tok::Number(value) => {
                let next = self.peek().clone();
                if let Tok::Unit(u) = next.tok {
                    self.bump();
                    return Ok(Expr {
                        kind: Kind::Number {
                            value,
                            unit: Some((u, next.span)),
                        },
                        span: (t.span.0, next.span.1),
                    });
                }
                Ok(Expr {
                    kind: Kind::Number { value, unit: None },
                    span: t.span,
                })
            }
            Tok::Name(name) => {
                if self.peek().tok != Tok::LParen {
                    return Ok(Expr {
                        kind: Kind::Name(name),
                        span: t.span,
                    });
                }
                self.bump();
                let mut args = Vec::new();
                if self.peek().tok == Tok::RParen {
                    let close = self.bump();
                    return Ok(call(name, t.span, args, close.span.1));
                }
                loop {
                    args.push(self.comparison(depth)?);
                    let sep = self.bump();
                    match sep.tok {
                        Tok::Comma => continue,
                        Tok::RParen => return Ok(call(name, t.span, args, sep.span.1)),
                        other => {
                            return Err(FormulaError::new(
                                sep.span,
                                format!(
                                    "expected `,` or `)` in the call of `{name}`, found {}",
                                    other.describe()
                                ),
                            ));
                        }
                    }
                }
            }
            Tok::LParen => {
                let inner = self.sum(depth)?;
                let close = self.bump();
                match close.tok {
                    Tok::RParen => Ok(Expr {
                        kind: inner.kind,
                        span: (t.span.0, close.span.1),
                    }),
                    Tok::End => Err(FormulaError::new(t.span, "`(` is never closed")),
                    Tok::Cmp(op) => Err(FormulaError::new(
                        close.span,
                        format!("a comparison (`{}`) is not a value here", op.symbol()),
                    )
                    .help("comparisons are the condition of `if(COND, A, B)` or a requirement")),
                    other => Err(FormulaError::new(
                        close.span,
                        format!("expected `)`, found {}", other.describe()),
                    )),
                }
            }
            Tok::Unit(_) => Err(unit_misplaced(&t)),
            other => Err(FormulaError::new(
                t.span,
                format!("expected a value, found {}", other.describe()),
            )
            .help("a value is a number, a number with a [unit], a name, a call or a parenthesis")),
        }
    }
}

fn binary(op: BinOp, op_span: (usize, usize), lhs: Expr, rhs: Expr) -> Expr {
    let span = (lhs.span.0, rhs.span.1);
    Expr {
        kind: Kind::Binary {
            op,
            op_span,
            lhs: Box::new(lhs),
            rhs: Box::new(rhs),
        },
        span,
    }
}

fn call(name: String, name_span: (usize, usize), args: Vec<Expr>, end: usize) -> Expr {
    Expr {
        kind: Kind::Call {
            name,
            name_span,
            args,
        },
        span: (name_span.0, end),
    }
}

fn unit_misplaced(t: &Token) -> FormulaError {
    FormulaError::new(t.span, "a unit in brackets must follow a number")
        .help("write the number and its unit together, as in `9.81 [m/s^2]`; to give a name a unit, multiply: `x * 1 [m]`")
}
