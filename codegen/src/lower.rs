//! Lowering: a set of named outputs of one [`ExprPool`] becomes a [`Program`], a linear SSA
//! sequence in dependency order. Common subexpressions fall out for free: a node shared by several
//! outputs is one instruction.
//!
//! Two fusions keep the program readable and cheap: a reciprocal used once, by a product, becomes a
//! division `a / b`; a negation used once, by a sum, becomes a subtraction `a - b`. Integer powers
//! become products by repeated squaring, so no `powi` call reaches the generated code.

use std::collections::HashMap;
use std::fmt;

use crate::expr::{ExprId, ExprPool, Node, SymId};

/// An operand of an [`Instr`]: a literal, a symbol or an earlier temporary.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Operand {
    /// A literal `f64`.
    Const(f64),
    /// An input or runtime parameter.
    Sym(SymId),
    /// The result of instruction number `.0` of the same program.
    Temp(usize),
}

/// One SSA instruction; its result is the temporary numbered by its position.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Instr {
    /// `a + b`.
    Add(Operand, Operand),
    /// `a - b`.
    Sub(Operand, Operand),
    /// `a * b`.
    Mul(Operand, Operand),
    /// `a / b`.
    Div(Operand, Operand),
    /// `-a`.
    Neg(Operand),
    /// `1 / a`.
    Recip(Operand),
    /// `sqrt(a)`.
    Sqrt(Operand),
    /// `atan2(y, x)`.
    Atan2(Operand, Operand),
    /// `sin(a)`.
    Sin(Operand),
    /// `cos(a)`.
    Cos(Operand),
}

/// Operation counts of a [`Program`], per kind. Divisions include reciprocals; transcendental
/// calls are `atan2`, `sin` and `cos`.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct OpCounts {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions and reciprocals.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Square roots.
    pub sqrt: usize,
    /// `atan2`, `sin` and `cos` calls.
    pub transcendental: usize,
}

impl OpCounts {
    /// All operations together.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.neg + self.sqrt + self.transcendental
    }
}

impl fmt::Display for OpCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "add {}, mul {}, div {}, neg {}, sqrt {}, transcendental {}",
            self.add, self.mul, self.div, self.neg, self.sqrt, self.transcendental
        )
    }
}

/// A straight-line program: instructions in dependency order and named outputs.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// The instructions; instruction `i` defines temporary `i` from earlier ones only.
    pub instrs: Vec<Instr>,
    /// The outputs, in the order they were requested.
    pub outputs: Vec<(String, Operand)>,
    /// The symbols the program reads, ascending.
    pub symbols: Vec<SymId>,
}

impl Program {
    /// Counts the operations per kind.
    pub fn counts(&self) -> OpCounts {
        let mut c = OpCounts::default();
        for i in &self.instrs {
            match i {
                Instr::Add(..) | Instr::Sub(..) => c.add += 1,
                Instr::Mul(..) => c.mul += 1,
                Instr::Div(..) | Instr::Recip(..) => c.div += 1,
                Instr::Neg(..) => c.neg += 1,
                Instr::Sqrt(..) => c.sqrt += 1,
                Instr::Atan2(..) | Instr::Sin(..) | Instr::Cos(..) => c.transcendental += 1,
            }
        }
        c
    }

    /// Runs the program in `f64` with one value per symbol of the pool (indexed by
    /// [`SymId::index`]) and returns the outputs in order. A second interpreter, used to check that
    /// lowering preserves values.
    pub fn run(&self, values: &[f64]) -> Vec<f64> {
        let mut t: Vec<f64> = Vec::with_capacity(self.instrs.len());
        for i in &self.instrs {
            let v = |o: Operand, t: &[f64]| match o {
                Operand::Const(c) => c,
                Operand::Sym(s) => values[s.index()],
                Operand::Temp(k) => t[k],
            };
            let r = match *i {
                Instr::Add(a, b) => v(a, &t) + v(b, &t),
                Instr::Sub(a, b) => v(a, &t) - v(b, &t),
                Instr::Mul(a, b) => v(a, &t) * v(b, &t),
                Instr::Div(a, b) => v(a, &t) / v(b, &t),
                Instr::Neg(a) => -v(a, &t),
                Instr::Recip(a) => 1.0 / v(a, &t),
                Instr::Sqrt(a) => v(a, &t).sqrt(),
                Instr::Atan2(y, x) => v(y, &t).atan2(v(x, &t)),
                Instr::Sin(a) => v(a, &t).sin(),
                Instr::Cos(a) => v(a, &t).cos(),
            };
            t.push(r);
        }
        self.outputs
            .iter()
            .map(|(_, o)| match *o {
                Operand::Const(c) => c,
                Operand::Sym(s) => values[s.index()],
                Operand::Temp(k) => t[k],
            })
            .collect()
    }
}

/// Lowers the named outputs of `pool` to a [`Program`].
pub fn lower(pool: &ExprPool, outputs: &[(String, ExprId)]) -> Program {
    let Some(max) = outputs.iter().map(|(_, id)| *id).max() else {
        return Program { instrs: Vec::new(), outputs: Vec::new(), symbols: Vec::new() };
    };
    // Reachability and use counts, walking ids downwards (children have smaller ids).
    let mut uses = vec![0usize; max.index() + 1];
    let mut reached = vec![false; max.index() + 1];
    for (_, id) in outputs {
        uses[id.index()] += 1;
        reached[id.index()] = true;
    }
    for i in (0..=max.index()).rev() {
        if reached[i] {
            for c in pool.node(ExprId(i as u32)).children() {
                uses[c.index()] += 1;
                reached[c.index()] = true;
            }
        }
    }
    // Pick the fusions up front: in `a * (1/b)` and `a + (-b)` the inner node is folded into its
    // only user. When both operands qualify, only the second is fused.
    let single = |id: ExprId, want: fn(Node) -> bool| want(pool.node(id)) && uses[id.index()] == 1;
    let is_recip = |n: Node| matches!(n, Node::Recip(_));
    let is_neg = |n: Node| matches!(n, Node::Neg(_));
    let mut skipped = vec![false; max.index() + 1];
    let mut fused_operand: HashMap<ExprId, (ExprId, ExprId)> = HashMap::new();
    for (i, &live) in reached.iter().enumerate() {
        let id = ExprId(i as u32);
        let want: fn(Node) -> bool = match pool.node(id) {
            _ if !live => continue,
            Node::Mul(..) => is_recip,
            Node::Add(..) => is_neg,
            _ => continue,
        };
        let (Node::Mul(a, b) | Node::Add(a, b)) = pool.node(id) else { unreachable!() };
        let pick = if single(b, want) {
            Some((a, b))
        } else if single(a, want) {
            Some((b, a))
        } else {
            None
        };
        if let Some((kept, inner)) = pick {
            skipped[inner.index()] = true;
            fused_operand.insert(id, (kept, inner));
        }
    }

    let mut lowering = Lowering { pool, map: HashMap::new(), instrs: Vec::new() };
    let mut symbols = Vec::new();
    for i in 0..=max.index() {
        if !reached[i] || skipped[i] {
            continue;
        }
        let id = ExprId(i as u32);
        let node = pool.node(id);
        let operand = match node {
            Node::Const(c) => Operand::Const(c.get()),
            Node::Sym(s) => {
                symbols.push(s);
                Operand::Sym(s)
            }
            Node::Mul(..) | Node::Add(..) if fused_operand.contains_key(&id) => {
                let (kept, inner) = fused_operand[&id];
                let (Node::Recip(m) | Node::Neg(m)) = pool.node(inner) else { unreachable!() };
                let (k, m) = (lowering.get(kept), lowering.get(m));
                lowering.push(if matches!(node, Node::Mul(..)) {
                    Instr::Div(k, m)
                } else {
                    Instr::Sub(k, m)
                })
            }
            Node::Add(a, b) => lowering.binary(Instr::Add, a, b),
            Node::Mul(a, b) => lowering.binary(Instr::Mul, a, b),
            Node::Atan2(y, x) => lowering.binary(Instr::Atan2, y, x),
            Node::Neg(a) => lowering.unary(Instr::Neg, a),
            Node::Recip(a) => lowering.unary(Instr::Recip, a),
            Node::Sqrt(a) => lowering.unary(Instr::Sqrt, a),
            Node::Sin(a) => lowering.unary(Instr::Sin, a),
            Node::Cos(a) => lowering.unary(Instr::Cos, a),
            Node::Powi(a, n) => {
                let base = lowering.get(a);
                lowering.power(base, n)
            }
        };
        lowering.map.insert(id, operand);
    }
    let outputs = outputs.iter().map(|(name, id)| (name.clone(), lowering.get(*id))).collect();
    Program { instrs: lowering.instrs, outputs, symbols }
}

struct Lowering<'a> {
    pool: &'a ExprPool,
    map: HashMap<ExprId, Operand>,
    instrs: Vec<Instr>,
}

impl Lowering<'_> {
    fn get(&self, id: ExprId) -> Operand {
        match self.map.get(&id) {
            Some(o) => *o,
            None => panic!("operand {:?} ({:?}) lowered before use", id, self.pool.node(id)),
        }
    }

    fn push(&mut self, i: Instr) -> Operand {
        self.instrs.push(i);
        Operand::Temp(self.instrs.len() - 1)
    }

    fn binary(&mut self, f: fn(Operand, Operand) -> Instr, a: ExprId, b: ExprId) -> Operand {
        let (a, b) = (self.get(a), self.get(b));
        self.push(f(a, b))
    }

    fn unary(&mut self, f: fn(Operand) -> Instr, a: ExprId) -> Operand {
        let a = self.get(a);
        self.push(f(a))
    }

    /// `base^n` for `n ≥ 2` by repeated squaring: `n = 2` is one product, `n = 3` two.
    fn power(&mut self, base: Operand, n: i32) -> Operand {
        debug_assert!(n >= 2);
        let mut result: Option<Operand> = None;
        let mut square = base;
        let mut n = n as u32;
        loop {
            if n & 1 == 1 {
                result = Some(match result {
                    None => square,
                    Some(r) => self.push(Instr::Mul(r, square)),
                });
            }
            n >>= 1;
            if n == 0 {
                break;
            }
            square = self.push(Instr::Mul(square, square));
        }
        result.expect("n ≥ 1")
    }
}
