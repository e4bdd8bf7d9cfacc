//! Code generation: a checked tree into the evaluator's instructions, with
//! the deepest stack the instructions need (refused above
//! [`MAX_STACK`](super::eval::MAX_STACK)).

use super::check::Node;
use super::eval::Op;
use super::parser::BinOp;

pub(super) struct Code {
    pub ops: Vec<Op>,
    pub max_depth: usize,
}

pub(super) fn generate(node: &Node) -> Code {
    let mut g = Gen {
        ops: Vec::new(),
        depth: 0,
        max_depth: 0,
    };
    g.node(node);
    debug_assert_eq!(g.depth, 1);
    Code {
        ops: g.ops,
        max_depth: g.max_depth,
    }
}

struct Gen {
    ops: Vec<Op>,
    depth: usize,
    max_depth: usize,
}

impl Gen {
    fn push(&mut self, op: Op, delta: isize) {
        self.ops.push(op);
        self.depth = self.depth.wrapping_add_signed(delta);
        self.max_depth = self.max_depth.max(self.depth);
    }

    fn node(&mut self, n: &Node) {
        match n {
            Node::Const(v) => self.push(Op::Const(*v), 1),
            Node::Load(s) => self.push(Op::Load(s.0), 1),
            Node::Neg(a) => {
                self.node(a);
                self.push(Op::Neg, 0);
            }
            Node::Bin(op, a, b) => {
                self.node(a);
                self.node(b);
                let op = match op {
                    BinOp::Add => Op::Add,
                    BinOp::Sub => Op::Sub,
                    BinOp::Mul => Op::Mul,
                    BinOp::Div => Op::Div,
                    BinOp::Pow => Op::Pow,
                };
                self.push(op, -1);
            }
            Node::F1(f, a) => {
                self.node(a);
                self.push(Op::F1(*f), 0);
            }
            Node::F2(f, a, b) => {
                self.node(a);
                self.node(b);
                self.push(Op::F2(*f), -1);
            }
            Node::If {
                op,
                lhs,
                rhs,
                then,
                els,
            } => {
                self.node(lhs);
                self.node(rhs);
                let jump_unless = self.ops.len();
                self.push(Op::JumpUnless(*op, 0), -2);
                let before = self.depth;
                self.node(then);
                let jump = self.ops.len();
                self.push(Op::Jump(0), 0);
                // The else branch starts from the stack the condition left.
                self.depth = before;
                let else_start = self.ops.len();
                self.node(els);
                let end = self.ops.len();
                self.ops[jump_unless] = Op::JumpUnless(*op, index(else_start));
                self.ops[jump] = Op::Jump(index(end));
            }
        }
    }
}

/// An instruction index as the machine stores it. Formulas are bounded in
/// length (see `MAX_CHARS`), far below `u32::MAX` instructions.
fn index(i: usize) -> u32 {
    u32::try_from(i).expect("formula length is bounded")
}
