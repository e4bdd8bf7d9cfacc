//! The evaluator: a flat list of instructions for a small stack machine.
//!
//! A formula is compiled once per matrix and evaluated once per case, so
//! evaluation does no allocation, no name lookup and no dimension work (the
//! dimensions were settled when compiling, as Pint and uom settle them when an
//! expression is built, never per value). The operand stack is an array on
//! the Rust stack of [`MAX_STACK`] values; the compiler refuses a formula that
//! would need more, so the machine never checks for overflow beyond Rust's
//! own bounds checks. A stack machine rather than a tree of boxed closures:
//! one `match` per instruction over a contiguous slice is as fast for
//! formulas of a few operators and keeps `Compiled` plain data (`Send`,
//! `Sync`, `Clone`, printable in a test).

use super::builtins::Func;
use super::parser::{BinOp, CmpOp};

/// The most values a formula may hold on the stack at once. A chain of
/// operators needs two; only nesting on the right (`a+(b+(c+…))`) grows it.
pub(super) const MAX_STACK: usize = 64;

#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Op {
    /// Push a number (SI).
    Const(f64),
    /// Push the value of a slot.
    Load(u32),
    Neg,
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    /// Replace the top with `f(top)`.
    F1(Func),
    /// Pop `b`, replace `a` with `f(a, b)`.
    F2(Func),
    /// Pop `b` and `a`; unless `a OP b`, jump to the instruction given.
    JumpUnless(CmpOp, u32),
    /// Jump to the instruction given.
    Jump(u32),
}

/// The arithmetic of a binary operator, shared by the machine and the
/// compile-time folding of constant sub-expressions, so both give the same
/// bits.
#[inline]
pub(super) fn binop(op: BinOp, a: f64, b: f64) -> f64 {
    match op {
        BinOp::Add => a + b,
        BinOp::Sub => a - b,
        BinOp::Mul => a * b,
        BinOp::Div => a / b,
        BinOp::Pow => a.powf(b),
    }
}

/// Run `ops` with the slot values `slots`. The compiler guarantees a stack
/// of at most [`MAX_STACK`], one value left at the end, and slot indices
/// below `slots.len()` (checked by the caller once per call).
#[inline]
pub(super) fn run(ops: &[Op], slots: &[f64]) -> f64 {
    let mut st = [0.0f64; MAX_STACK];
    let mut sp = 0usize;
    let mut pc = 0usize;
    while let Some(&op) = ops.get(pc) {
        pc += 1;
        match op {
            Op::Const(v) => {
                st[sp] = v;
                sp += 1;
            }
            Op::Load(s) => {
                st[sp] = slots[s as usize];
                sp += 1;
            }
            Op::Neg => st[sp - 1] = -st[sp - 1],
            Op::Add => {
                sp -= 1;
                st[sp - 1] += st[sp];
            }
            Op::Sub => {
                sp -= 1;
                st[sp - 1] -= st[sp];
            }
            Op::Mul => {
                sp -= 1;
                st[sp - 1] *= st[sp];
            }
            Op::Div => {
                sp -= 1;
                st[sp - 1] /= st[sp];
            }
            Op::Pow => {
                sp -= 1;
                st[sp - 1] = st[sp - 1].powf(st[sp]);
            }
            Op::F1(f) => st[sp - 1] = f.apply1(st[sp - 1]),
            Op::F2(f) => {
                sp -= 1;
                st[sp - 1] = f.apply2(st[sp - 1], st[sp]);
            }
            Op::JumpUnless(cmp, to) => {
                sp -= 2;
                if !cmp.holds(st[sp], st[sp + 1]) {
                    pc = to as usize;
                }
            }
            Op::Jump(to) => pc = to as usize,
        }
    }
    st[0]
}
