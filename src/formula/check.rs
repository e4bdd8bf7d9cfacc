//! The dimension check: a syntax tree and a scope into a tree of resolved
//! operations ([`Node`]) with the dimension of the whole, or the first rule
//! broken. Names become slots here, and every sub-expression without a name
//! is folded into one number, with the evaluator's own arithmetic.
//!
//! The rules (quantity calculus, as in Pint and uom):
//!
//! * `+`, `-`, comparisons, the branches of `if`, and the arguments of `min`,
//!   `max`, `hypot` and `atan2` need one dimension;
//! * `*` and `/` add and subtract exponents;
//! * `^` with a dimensional base needs a constant exponent (no names) that
//!   makes every exponent whole: the square of a length is an area, the
//!   `^0.5` of an area a length, the `^0.5` of a length is refused; a
//!   dimensionless base takes any dimensionless exponent;
//! * the functions follow their row in `builtins::FUNCTIONS`.
//!
//! A unit with an offset (a lone `degC` or `degF`) is a temperature *reading*:
//! `100 [degF]` is 310.93 K. Adding one or scaling one is ambiguous (is
//! `T + 10 [degF]` ten degrees more, or T plus 260.93 K?), so, as Pint does
//! with its `OffsetUnitCalculusError`, such a literal is accepted only where
//! it is read as a temperature: as the whole formula, a side of a comparison
//! or a branch of `if` in such a place. Differences are written in `K` or
//! `degR`.

use super::builtins::{self, Func, Rule};
use super::error::{FormulaError, quantity};
use super::eval::binop;
use super::parser::{BinOp, CmpOp, Expr, Kind};
use super::{Scope, Slot};
use crate::suggest::closest;
use crate::units;

/// A resolved, dimension-checked operation tree.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Node {
    Const(f64),
    Load(Slot),
    Neg(Box<Node>),
    Bin(BinOp, Box<Node>, Box<Node>),
    F1(Func, Box<Node>),
    F2(Func, Box<Node>, Box<Node>),
    If {
        op: CmpOp,
        lhs: Box<Node>,
        rhs: Box<Node>,
        then: Box<Node>,
        els: Box<Node>,
    },
}

/// A checked sub-expression: its tree and its dimension.
pub(super) struct Checked {
    pub node: Node,
    pub exps: [i8; 5],
}

const DIMENSIONLESS: [i8; 5] = [0; 5];
const ANGLE: [i8; 5] = units::dims::ANGLE.exps;

pub(super) struct Checker<'s> {
    pub scope: &'s Scope,
    /// Where the statistics of a requirement (`p99(F_max)`, `mean(x)`) are
    /// collected; `None` where they are not allowed (a `let`, or a matrix
    /// without samples), which `statistics_allowed` explains.
    pub statistics: Option<&'s std::cell::RefCell<Vec<super::StatRef>>>,
}

impl Checker<'_> {
    /// Check `e`. `reading` is true where a temperature with an offset may
    /// stand (see the module documentation).
    pub(super) fn check(&self, e: &Expr, reading: bool) -> Result<Checked, FormulaError> {
        match &e.kind {
            Kind::Number { value, unit: None } => Ok(constant(*value, DIMENSIONLESS)),
            Kind::Number {
                value,
                unit: Some((u, span)),
            } => literal(*value, u, *span, reading),
            Kind::Name(name) => self.name(name, e.span),
            Kind::Plus(inner) => self.check(inner, reading),
            Kind::Neg(inner) => {
                // `-40 [degF]` is minus forty degrees Fahrenheit, not the
                // negative of 40 °F in kelvin: the sign belongs to the number.
                if let Kind::Number {
                    value,
                    unit: Some((u, span)),
                } = &inner.kind
                {
                    return literal(-value, u, *span, reading);
                }
                let c = self.check(inner, false)?;
                Ok(Checked {
                    node: fold1(c.node, Node::Neg, |x| -x),
                    exps: c.exps,
                })
            }
            Kind::Binary {
                op,
                op_span,
                lhs,
                rhs,
            } => self.binary(*op, *op_span, lhs, rhs, e.span),
            Kind::Compare { op_span, op, .. } => Err(FormulaError::new(
                *op_span,
                format!("a comparison (`{}`) is not a value", op.symbol()),
            )
            .help("a comparison is the condition of `if(COND, A, B)`, e.g. `if(x > 0, x, 0)`")),
            Kind::Call {
                name,
                name_span,
                args,
            } => self.call(name, *name_span, args, e.span, reading),
        }
    }

    fn name(&self, name: &str, span: (usize, usize)) -> Result<Checked, FormulaError> {
        if let Some((slot, exps)) = self.scope.get(name) {
            return Ok(Checked {
                node: Node::Load(slot),
                exps,
            });
        }
        if let Some(c) = builtins::constant(name) {
            return Ok(constant(c.value, c.exps));
        }
        let mut err = FormulaError::new(span, format!("unknown name `{name}`"));
        err.unknown_name = Some(name.to_string());
        if builtins::function(name).is_some() || name == "if" {
            return Err(err.help(format!("`{name}` is a function: call it as `{name}(…)`")));
        }
        let known = self.value_names();
        Err(match closest(name, known.iter().copied()) {
            Some(s) => err.help(format!("did you mean `{s}`?")),
            None => err.help(format!("known names: {}", list(&known))),
        })
    }

    /// The scope's names, then the constants.
    fn value_names(&self) -> Vec<&str> {
        self.scope
            .names()
            .chain(builtins::CONSTANTS.iter().map(|c| c.name))
            .collect()
    }

    fn binary(
        &self,
        op: BinOp,
        op_span: (usize, usize),
        lhs: &Expr,
        rhs: &Expr,
        span: (usize, usize),
    ) -> Result<Checked, FormulaError> {
        let l = self.check(lhs, false)?;
        let r = self.check(rhs, false)?;
        let exps = match op {
            BinOp::Add | BinOp::Sub => {
                same(l.exps, r.exps, span, op.symbol())?;
                l.exps
            }
            BinOp::Mul | BinOp::Div => {
                let sign: i16 = if op == BinOp::Mul { 1 } else { -1 };
                let mut out = [0i8; 5];
                for (o, (a, b)) in out.iter_mut().zip(l.exps.iter().zip(r.exps)) {
                    // In i16, so that no exponent a caller declares can overflow.
                    *o = i8::try_from(i16::from(*a) + sign * i16::from(b))
                        .ok()
                        .filter(|x| *x != i8::MIN)
                        .ok_or_else(|| {
                            FormulaError::new(
                                op_span,
                                format!(
                                    "the dimension of {} {} {} is out of range",
                                    quantity(l.exps),
                                    op.symbol(),
                                    quantity(r.exps)
                                ),
                            )
                        })?;
                }
                out
            }
            BinOp::Pow => power(&l, &r, rhs.span, span)?,
        };
        let node = match (&l.node, &r.node) {
            (Node::Const(a), Node::Const(b)) => Node::Const(binop(op, *a, *b)),
            _ => Node::Bin(op, Box::new(l.node), Box::new(r.node)),
        };
        Ok(Checked { node, exps })
    }

    fn call(
        &self,
        name: &str,
        name_span: (usize, usize),
        args: &[Expr],
        span: (usize, usize),
        reading: bool,
    ) -> Result<Checked, FormulaError> {
        if name == "if" {
            return self.if_(args, span, reading);
        }
        // `min(x)` outside a sampled check is the function, short of an
        // argument; `mean(x)` or `p99(x)` there is a statistic out of place.
        if let Some(statistic) = super::Statistic::named(name, args.len())
            && (self.statistics.is_some() || builtins::function(name).is_none())
        {
            return self.statistic(statistic, name, name_span, args, span);
        }
        let Some(f) = builtins::function(name) else {
            let err = FormulaError::new(name_span, format!("unknown function `{name}`"));
            if self.scope.get(name).is_some() || builtins::constant(name).is_some() {
                return Err(err.help(format!(
                    "`{name}` is a value, not a function; to multiply, write `{name}*(…)`"
                )));
            }
            let names: Vec<&str> = builtins::function_names().collect();
            return Err(match closest(name, names.iter().copied()) {
                Some(s) => err.help(format!("did you mean `{s}`?")),
                None => err.help(format!("functions: {}", names.join(", "))),
            });
        };
        let ok = match f.arity {
            builtins::Arity::Exactly(n) => args.len() == n,
            builtins::Arity::AtLeast(n) => args.len() >= n,
        };
        if !ok {
            let wanted = match f.arity {
                builtins::Arity::Exactly(1) => "1 argument".to_string(),
                builtins::Arity::Exactly(n) => format!("{n} arguments"),
                builtins::Arity::AtLeast(n) => format!("at least {n} arguments"),
            };
            return Err(FormulaError::new(
                span,
                format!("`{name}` takes {wanted}, found {}", args.len()),
            ));
        }
        let mut checked = Vec::with_capacity(args.len());
        for a in args {
            checked.push(self.check(a, false)?);
        }
        let first = checked[0].exps;
        let wrong = |i: usize, needs: &str| {
            FormulaError::new(
                args[i].span,
                format!(
                    "`{name}` needs {needs}, found {}",
                    quantity(checked[i].exps)
                ),
            )
        };
        let exps = match f.rule {
            Rule::Dimensionless | Rule::UnitDependent | Rule::ToAngle => {
                if first != DIMENSIONLESS {
                    let e = wrong(0, "a dimensionless argument");
                    return Err(if f.rule == Rule::UnitDependent {
                        e.help(format!(
                            "`{name}` of a quantity depends on its unit; divide by the unit first, e.g. `{name}(x / 1 [m])`"
                        ))
                    } else {
                        e.help("divide by a reference value to make it a plain number")
                    });
                }
                if f.rule == Rule::ToAngle {
                    ANGLE
                } else {
                    DIMENSIONLESS
                }
            }
            Rule::OfAngle => {
                if first != DIMENSIONLESS && first != ANGLE {
                    return Err(wrong(0, "an angle or a dimensionless argument"));
                }
                DIMENSIONLESS
            }
            Rule::Keep => first,
            Rule::Root(n) => {
                if first.iter().any(|e| e % n != 0) {
                    let what = if n == 2 {
                        "even exponents"
                    } else {
                        "exponents divisible by 3"
                    };
                    return Err(wrong(0, &format!("an argument with {what}"))
                        .help("the root of a quantity must itself be a quantity, e.g. sqrt of an area is a length"));
                }
                first.map(|e| e / n)
            }
            Rule::Same | Rule::SameToAngle => {
                for (i, c) in checked.iter().enumerate().skip(1) {
                    if c.exps != first {
                        return Err(FormulaError::new(
                            args[i].span,
                            format!(
                                "dimension mismatch in `{name}`: {} and {}",
                                quantity(first),
                                quantity(c.exps)
                            ),
                        )
                        .help(format!("the arguments of `{name}` must have one dimension")));
                    }
                }
                if f.rule == Rule::SameToAngle {
                    ANGLE
                } else {
                    first
                }
            }
        };
        let mut nodes = checked.into_iter().map(|c| c.node);
        let mut node = nodes.next().expect("arity checked");
        match nodes.next() {
            None => node = fold1(node, |n| Node::F1(f.func, n), |x| f.func.apply1(x)),
            Some(second) => {
                node = fold2(f.func, node, second);
                // min and max of more than two, left to right.
                for n in nodes {
                    node = fold2(f.func, node, n);
                }
            }
        }
        Ok(Checked { node, exps })
    }

    /// `pNN(COL)`, `mean(COL)`, `sd(COL)`, `min(COL)` or `max(COL)`: a
    /// statistic of a column over the samples of a row, given its own slot
    /// after the scope's (one per distinct statistic and column).
    fn statistic(
        &self,
        statistic: super::Statistic,
        name: &str,
        name_span: (usize, usize),
        args: &[Expr],
        span: (usize, usize),
    ) -> Result<Checked, FormulaError> {
        let Some(cell) = self.statistics else {
            return Err(FormulaError::new(
                name_span,
                format!("`{name}(…)` is a statistic over a row's samples, and this formula has none"),
            )
            .help("statistics are for `# check:` lines of a matrix with `# samples:`; a `# let:` is computed per case"));
        };
        let column = match &args[0].kind {
            Kind::Name(n) => n,
            _ => {
                return Err(FormulaError::new(
                    args[0].span,
                    format!("`{name}(…)` takes a column name"),
                )
                .help(format!(
                    "write e.g. `{name}(F_max)`; for an expression, declare it with `# let:` first"
                )));
            }
        };
        let Some((column_slot, exps)) = self.scope.get(column) else {
            return self.name(column, args[0].span);
        };
        let mut list = cell.borrow_mut();
        let k = match list
            .iter()
            .position(|s| s.statistic == statistic && s.column == column_slot)
        {
            Some(k) => k,
            None => {
                list.push(super::StatRef {
                    statistic,
                    column: column_slot,
                    label: format!("{name}({column})"),
                    span,
                });
                list.len() - 1
            }
        };
        let slot = Slot(u32::try_from(self.scope.len() + k).expect("fewer than 2^32 names"));
        Ok(Checked {
            node: Node::Load(slot),
            exps,
        })
    }

    fn if_(
        &self,
        args: &[Expr],
        span: (usize, usize),
        reading: bool,
    ) -> Result<Checked, FormulaError> {
        if args.len() != 3 {
            return Err(FormulaError::new(
                span,
                format!("`if` takes 3 arguments, found {}", args.len()),
            )
            .help("write `if(CONDITION, VALUE_IF_TRUE, VALUE_IF_FALSE)`"));
        }
        let Kind::Compare {
            op,
            lhs: cl,
            rhs: cr,
            ..
        } = &args[0].kind
        else {
            return Err(FormulaError::new(
                args[0].span,
                "the condition of `if` must be a comparison",
            )
            .help(
                "compare two values with <, <=, >, >=, == or !=, e.g. `if(x > 0 [m], x, 0 [m])`",
            ));
        };
        let (lhs, rhs) = self.compared(cl, cr, *op, args[0].span)?;
        let then = self.check(&args[1], reading)?;
        let els = self.check(&args[2], reading)?;
        if then.exps != els.exps {
            return Err(FormulaError::new(
                (args[1].span.0, args[2].span.1),
                format!(
                    "dimension mismatch in the branches of `if`: {} and {}",
                    quantity(then.exps),
                    quantity(els.exps)
                ),
            )
            .help("both branches of `if` must have one dimension"));
        }
        let node = match (&lhs.node, &rhs.node) {
            (Node::Const(a), Node::Const(b)) if op.holds(*a, *b) => then.node,
            (Node::Const(_), Node::Const(_)) => els.node,
            _ => Node::If {
                op: *op,
                lhs: Box::new(lhs.node),
                rhs: Box::new(rhs.node),
                then: Box::new(then.node),
                els: Box::new(els.node),
            },
        };
        Ok(Checked {
            node,
            exps: then.exps,
        })
    }

    /// The two sides of a comparison, checked to have one dimension.
    pub(super) fn compared(
        &self,
        lhs: &Expr,
        rhs: &Expr,
        op: CmpOp,
        span: (usize, usize),
    ) -> Result<(Checked, Checked), FormulaError> {
        let l = self.check(lhs, true)?;
        let r = self.check(rhs, true)?;
        same(l.exps, r.exps, span, op.symbol())?;
        Ok((l, r))
    }
}

fn constant(value: f64, exps: [i8; 5]) -> Checked {
    Checked {
        node: Node::Const(value),
        exps,
    }
}

/// A number with a unit, converted to SI.
fn literal(
    value: f64,
    unit: &str,
    span: (usize, usize),
    reading: bool,
) -> Result<Checked, FormulaError> {
    let (exps, conv) = units::parse(unit).map_err(|e| {
        let err = FormulaError::new(span, e.to_string());
        match e {
            units::UnitError::Unknown { .. } => err.help(format!(
                "{}a unit is an expression of known atoms, e.g. `[lbf/ft]`, `[m/s^2]`, `[-]`",
                e.did_you_mean()
            )),
            _ => err,
        }
    })?;
    if conv.offset != 0.0 && !reading {
        return Err(FormulaError::new(
            span,
            format!("`[{}]` is a temperature reading with an offset, which cannot take part in arithmetic", unit.trim()),
        )
        .help("write a temperature difference in K or degR (10 °F of difference is `10 [degR]`); a reading such as `100 [degF]` may stand alone or be compared: `T > 100 [degF]`"));
    }
    Ok(constant(conv.to_si(value), exps))
}

/// `a ^ b`: the dimension rule of a power.
fn power(
    base: &Checked,
    exponent: &Checked,
    exp_span: (usize, usize),
    span: (usize, usize),
) -> Result<[i8; 5], FormulaError> {
    if exponent.exps != DIMENSIONLESS {
        return Err(FormulaError::new(
            exp_span,
            format!(
                "an exponent must be dimensionless, found {}",
                quantity(exponent.exps)
            ),
        ));
    }
    if base.exps == DIMENSIONLESS {
        return Ok(DIMENSIONLESS);
    }
    let Node::Const(p) = exponent.node else {
        return Err(FormulaError::new(
            exp_span,
            format!(
                "{} can only be raised to a constant power, not one that depends on names",
                an(&quantity(base.exps))
            ),
        )
        .help("make the base dimensionless first, e.g. `(x / 1 [m])^n`"));
    };
    let mut out = [0i8; 5];
    for (o, &e) in out.iter_mut().zip(&base.exps) {
        let x = f64::from(e) * p;
        let r = x.round();
        if (x - r).abs() > 1e-9 || !(-127.0..=127.0).contains(&r) {
            return Err(FormulaError::new(
                span,
                format!(
                    "{} to the power {p} is not a quantity (its exponents would not be whole numbers in range)",
                    quantity(base.exps)
                ),
            )
            .help("powers of quantities must come out whole: the ^0.5 of an area is a length, of a length it is not"));
        }
        *o = r as i8;
    }
    Ok(out)
}

/// Equal dimensions for `+`, `-` and comparisons.
fn same(l: [i8; 5], r: [i8; 5], span: (usize, usize), op: &str) -> Result<(), FormulaError> {
    if l == r {
        return Ok(());
    }
    Err(FormulaError::new(
        span,
        format!("dimension mismatch: {} {op} {}", quantity(l), quantity(r)),
    )
    .help(format!("both sides of `{op}` must have the same dimension")))
}

fn fold1(node: Node, wrap: impl FnOnce(Box<Node>) -> Node, f: impl FnOnce(f64) -> f64) -> Node {
    match node {
        Node::Const(x) => Node::Const(f(x)),
        n => wrap(Box::new(n)),
    }
}

fn fold2(func: Func, a: Node, b: Node) -> Node {
    match (&a, &b) {
        (Node::Const(x), Node::Const(y)) => Node::Const(func.apply2(*x, *y)),
        _ => Node::F2(func, Box::new(a), Box::new(b)),
    }
}

/// "a force [N]", "an area [m^2]".
pub(super) fn an(q: &str) -> String {
    let vowel = q.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {q}", if vowel { "an" } else { "a" })
}

/// Up to twelve names, comma-separated.
fn list(names: &[&str]) -> String {
    let mut s = names
        .iter()
        .take(12)
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > 12 {
        s.push_str(", …");
    }
    s
}
