//! Lowering: a set of named outputs of one [`ExprPool`] becomes a [`Program`], a linear SSA
//! sequence in dependency order. Common subexpressions fall out for free: a node shared by several
//! outputs is one instruction.
//!
//! Two fusions keep the program readable and cheap: a reciprocal used once, by a product, becomes a
//! division `a / b` (except a decoupled one, `√w · 1/(x·w)`, whose point is that its division
//! does not wait for `√w`); a negation used once, by a sum, becomes a subtraction `a - b`, and so does a
//! term `(−c)·t` used once by a sum where the program computes `c·t` anyway. Integer powers
//! become products by repeated squaring, so no `powi` call reaches the generated code.
//!
//! Constants sit where a reader expects them: a coefficient before what it scales (`0.5 * t`), a
//! term after the rest of the sum, and a negative term as a subtraction (`x - 400`, not
//! `x + -400`).

use std::collections::HashMap;
use std::fmt;

use crate::expr::{ExprId, ExprPool, Node, SymId};
use crate::share::kept_apart;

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

impl Instr {
    /// The operands, in order (one or two).
    pub fn operands(&self) -> impl Iterator<Item = Operand> {
        let (a, b) = match *self {
            Instr::Add(a, b)
            | Instr::Sub(a, b)
            | Instr::Mul(a, b)
            | Instr::Div(a, b)
            | Instr::Atan2(a, b) => (a, Some(b)),
            Instr::Neg(a) | Instr::Recip(a) | Instr::Sqrt(a) | Instr::Sin(a) | Instr::Cos(a) => {
                (a, None)
            }
        };
        core::iter::once(a).chain(b)
    }
}

/// Operation counts of a generated method's straight-line body, per kind. Divisions include reciprocals; transcendental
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
    pub outputs: Vec<Operand>,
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
            .map(|o| match *o {
                Operand::Const(c) => c,
                Operand::Sym(s) => values[s.index()],
                Operand::Temp(k) => t[k],
            })
            .collect()
    }
}

/// A node folded into its only user, chosen before lowering.
#[derive(Copy, Clone)]
enum Fusion {
    /// `kept * recip(den)` becomes `kept / den`.
    Div { kept: ExprId, den: ExprId },
    /// `kept + neg(sub)`, or `kept + (−c)·t` with `sub = c·t`, becomes `kept - sub`.
    Sub { kept: ExprId, sub: ExprId },
}

/// The number of instructions [`lower`] emits for `outputs` (`Program::counts().total()`),
/// without building them: for passes that weigh many candidate programs.
pub fn op_count(pool: &ExprPool, outputs: &[ExprId]) -> usize {
    let uses = pool.use_counts(outputs, |_| true);
    let (skipped, _) = fusions(pool, &uses);
    (0..uses.len())
        .filter(|&i| uses[i] > 0 && !skipped[i])
        .map(|i| match pool.node(ExprId(i as u32)) {
            Node::Const(_) | Node::Sym(_) => 0,
            // `Lowering::power`: a squaring per bit below the top one, a product per set bit
            // after the first.
            Node::Powi(_, n) => {
                let n = n.unsigned_abs();
                ((u32::BITS - n.leading_zeros()) + n.count_ones()).saturating_sub(2) as usize
            }
            _ => 1,
        })
        .sum()
}

/// The fusions of a program with these use counts, indexed by node: which nodes are folded into
/// their only user (`skipped`) and how each such user is lowered instead.
fn fusions(pool: &ExprPool, uses: &[usize]) -> (Vec<bool>, Vec<Option<Fusion>>) {
    // In `a * (1/b)` and `a + (-b)` the inner node is folded into its only user. When both
    // operands qualify, only the second is fused.
    let single = |id: ExprId| uses[id.index()] == 1;
    let mut skipped = vec![false; uses.len()];
    let mut fusions: Vec<Option<Fusion>> = vec![None; uses.len()];
    for (i, &n) in uses.iter().enumerate() {
        let id = ExprId(i as u32);
        let fusion = match pool.node(id) {
            _ if n == 0 => continue,
            Node::Mul(a, b) => [(a, b), (b, a)].into_iter().find_map(|(kept, inner)| {
                match pool.node(inner) {
                    // A decoupled reciprocal stays a product: fused, its division would wait
                    // for the square root again (`share::kept_apart`).
                    Node::Recip(den) if single(inner) && !kept_apart(pool, kept, den) => {
                        Some((inner, Fusion::Div { kept, den }))
                    }
                    _ => None,
                }
            }),
            Node::Add(a, b) => [(a, b), (b, a)].into_iter().find_map(|(kept, inner)| {
                match pool.node(inner) {
                    Node::Neg(sub) if single(inner) => Some((inner, Fusion::Sub { kept, sub })),
                    // `kept + (−c)·t` is `kept − c·t` where the program computes `c·t` anyway
                    // (before this sum): one product fewer, and the same value, since
                    // `(−c)·t = −(c·t)` exactly.
                    Node::Mul(..) if single(inner) => {
                        let sub = positive_scaled(pool, inner)?;
                        (sub < id && uses.get(sub.index()).is_some_and(|&u| u > 0))
                            .then_some((inner, Fusion::Sub { kept, sub }))
                    }
                    _ => None,
                }
            }),
            _ => None,
        };
        if let Some((inner, fusion)) = fusion {
            skipped[inner.index()] = true;
            fusions[i] = Some(fusion);
        }
    }
    (skipped, fusions)
}

/// For `(−c)·t` with a constant `c > 0`, the node `c·t` if the pool holds it.
fn positive_scaled(pool: &ExprPool, scaled: ExprId) -> Option<ExprId> {
    let (c, Some(t)) = pool.split_coefficient(scaled) else { return None };
    if c >= 0.0 {
        return None;
    }
    let k = pool.lookup(Node::Const(crate::expr::Const::new(-c)))?;
    pool.lookup(Node::Mul(k, t)).or_else(|| pool.lookup(Node::Mul(t, k)))
}

/// Lowers the outputs of `pool` (in order) to a [`Program`].
pub fn lower(pool: &ExprPool, outputs: &[ExprId]) -> Program {
    let uses = pool.use_counts(outputs, |_| true);
    let (skipped, fusions) = fusions(pool, &uses);
    let mut lowering = Lowering { pool, map: HashMap::new(), instrs: Vec::new() };
    let mut symbols = Vec::new();
    for (i, &n) in uses.iter().enumerate() {
        if n == 0 || skipped[i] {
            continue;
        }
        let id = ExprId(i as u32);
        let operand = match (pool.node(id), fusions[i].as_ref()) {
            (_, Some(&Fusion::Div { kept, den })) => lowering.binary(Instr::Div, kept, den),
            (_, Some(&Fusion::Sub { kept, sub })) => lowering.binary(Instr::Sub, kept, sub),
            (Node::Const(c), _) => Operand::Const(c.get()),
            (Node::Sym(s), _) => {
                symbols.push(s);
                Operand::Sym(s)
            }
            (Node::Add(a, b), _) => lowering.sum(a, b),
            (Node::Mul(a, b), _) => lowering.product(a, b),
            (Node::Atan2(y, x), _) => lowering.binary(Instr::Atan2, y, x),
            (Node::Neg(a), _) => lowering.unary(Instr::Neg, a),
            (Node::Recip(a), _) => lowering.unary(Instr::Recip, a),
            (Node::Sqrt(a), _) => lowering.unary(Instr::Sqrt, a),
            (Node::Sin(a), _) => lowering.unary(Instr::Sin, a),
            (Node::Cos(a), _) => lowering.unary(Instr::Cos, a),
            (Node::Powi(a, n), _) => {
                let base = lowering.get(a);
                lowering.power(base, n)
            }
        };
        lowering.map.insert(id, operand);
    }
    let outputs = outputs.iter().map(|id| lowering.get(*id)).collect();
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

    /// `a + b` with a constant term last, and a negative constant term as a subtraction.
    fn sum(&mut self, a: ExprId, b: ExprId) -> Operand {
        let (mut a, mut b) = (self.get(a), self.get(b));
        if matches!(a, Operand::Const(_)) {
            std::mem::swap(&mut a, &mut b);
        }
        self.push(match b {
            Operand::Const(c) if c < 0.0 => Instr::Sub(a, Operand::Const(-c)),
            _ => Instr::Add(a, b),
        })
    }

    /// `a * b` with a constant coefficient first.
    fn product(&mut self, a: ExprId, b: ExprId) -> Operand {
        let (mut a, mut b) = (self.get(a), self.get(b));
        if matches!(b, Operand::Const(_)) {
            std::mem::swap(&mut a, &mut b);
        }
        self.push(Instr::Mul(a, b))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_negatively_scaled_term_subtracts_the_product_already_computed() {
        // a·(c·t) and b + (−c)·t: the second reuses c·t as b − c·t.
        let mut p = ExprPool::new();
        let [a, b, t] = ["a", "b", "t"].map(|s| p.symbol(s));
        let (c, minus_c) = (p.constant(2.5), p.constant(-2.5));
        let ct = p.mul(c, t);
        let first = p.mul(a, ct);
        let nct = p.mul(minus_c, t);
        let second = p.add(b, nct);
        let program = lower(&p, &[first, second]);
        assert_eq!((program.counts().mul, program.counts().add), (2, 1), "{program:?}");
        assert!(matches!(program.instrs.last(), Some(Instr::Sub(..))), "{program:?}");
        assert_eq!(op_count(&p, &[first, second]), program.counts().total());
        let v = [0.7, -1.3, 0.45];
        assert_eq!(program.run(&v), [p.eval(first, &v), p.eval(second, &v)]);
        // Without c·t in the program, (−c)·t stays a product.
        let alone = lower(&p, &[second]);
        assert_eq!((alone.counts().mul, alone.counts().add), (1, 1), "{alone:?}");
    }
}
