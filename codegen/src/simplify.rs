//! Smart constructors: every node enters the pool through these, so simplification happens at
//! construction time and equal expressions share one id.
//!
//! Each rule is exact in real arithmetic on the domain the kinematics uses (finite operands,
//! `sqrt` of non-negative values); none changes a finite result by more than rounding. Rules:
//! - constant folding for every operation;
//! - neutral and absorbing elements: `0 + a = a`, `1 · a = a`, `0 · a = 0`, `−1 · a = −a`, `a^1 = a`;
//! - canonical order of commutative operands (ascending id);
//! - signs move outwards: `(−a) · b = −(a · b)`, `−(−a) = a`, `1/(−a) = −(1/a)`, and are
//!   absorbed where that is free: `−(a − b) = b − a`, `−((a − b) · c) = (b − a) · c`;
//! - like terms: `c₁·t + c₂·t = (c₁ + c₂)·t` (so `a − a = 0`), `c₁ · (c₂ · t) = (c₁c₂) · t`
//!   (a constant inside a product of non-constants stays where it is, so `(½D²)·x` reuses `½D²`);
//! - powers: `a · a = a²`, `aᵐ · aⁿ = aᵐ⁺ⁿ`, `(aᵐ)ⁿ = aᵐⁿ`, `(√a)²ᵏ = aᵏ`, `a · (1/a) = 1`,
//!   `1/(1/a) = a`, `a⁻ⁿ = 1/aⁿ = (1/a)ⁿ` (stored as a power of the one reciprocal of `a`).

use crate::expr::{Const, ExprId, ExprPool, Node};

impl ExprPool {
    /// The node `node` built through the constructor of its kind, so a node rebuilt with new
    /// children is simplified and interned like any other.
    pub fn make(&mut self, node: Node) -> ExprId {
        match node {
            Node::Const(_) | Node::Sym(_) => self.intern(node),
            Node::Add(a, b) => self.add(a, b),
            Node::Mul(a, b) => self.mul(a, b),
            Node::Neg(a) => self.neg(a),
            Node::Recip(a) => self.recip(a),
            Node::Powi(a, n) => self.powi(a, n),
            Node::Sqrt(a) => self.sqrt(a),
            Node::Atan2(y, x) => self.atan2(y, x),
            Node::Sin(a) => self.sin(a),
            Node::Cos(a) => self.cos(a),
        }
    }

    /// The constant `value`.
    pub fn constant(&mut self, value: f64) -> ExprId {
        self.intern(Node::Const(Const::new(value)))
    }

    /// Splits `a` into `(coefficient, term)` with `a = coefficient · term`; the term is `None`
    /// for a constant.
    fn split_coefficient(&self, a: ExprId) -> (f64, Option<ExprId>) {
        match self.node(a) {
            Node::Const(c) => (c.get(), None),
            Node::Neg(t) => {
                let (c, t) = self.split_coefficient(t);
                (-c, t)
            }
            Node::Mul(x, y) => match (self.as_const(x), self.as_const(y)) {
                (Some(c), None) => (c, Some(y)),
                (None, Some(c)) => (c, Some(x)),
                _ => (1.0, Some(a)),
            },
            _ => (1.0, Some(a)),
        }
    }

    /// `a + b`.
    pub fn add(&mut self, a: ExprId, b: ExprId) -> ExprId {
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.constant(x + y);
        }
        if self.as_const(a) == Some(0.0) {
            return b;
        }
        if self.as_const(b) == Some(0.0) {
            return a;
        }
        let (ca, ta) = self.split_coefficient(a);
        let (cb, tb) = self.split_coefficient(b);
        if let (Some(ta), Some(tb)) = (ta, tb) {
            if ta == tb {
                let c = self.constant(ca + cb);
                return self.mul(c, ta);
            }
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    /// `a − b`, stored as `a + (−b)`.
    pub fn sub(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// The sum of all terms (`0` for none).
    pub fn sum(&mut self, terms: impl IntoIterator<Item = ExprId>) -> ExprId {
        let zero = self.constant(0.0);
        terms.into_iter().fold(zero, |acc, t| self.add(acc, t))
    }

    /// `−a`.
    pub fn neg(&mut self, a: ExprId) -> ExprId {
        match self.node(a) {
            Node::Const(c) => self.constant(-c.get()),
            Node::Neg(x) => x,
            // −(x − b) = b − x: a difference absorbs the sign when that costs nothing.
            Node::Add(..) => match self.flip(a) {
                Some(f) => f,
                None => self.intern(Node::Neg(a)),
            },
            Node::Mul(x, y) => {
                if let (c, Some(t)) = self.split_coefficient(a) {
                    if c != 1.0 {
                        let k = self.constant(-c);
                        return self.mul(k, t);
                    }
                }
                // −(d · y) = (b − x) · y for a factor d = x − b that flips for free.
                if let Some(fx) = self.flip(x) {
                    return self.mul(fx, y);
                }
                if let Some(fy) = self.flip(y) {
                    return self.mul(x, fy);
                }
                self.intern(Node::Neg(a))
            }
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// `b − x` for `a = x − b` when flipping adds no operation: `x` is a plain term (its
    /// negation is a `Neg` node, which lowering fuses into the subtraction), or `a = −x − b`
    /// (giving `x + b`). `None` otherwise, e.g. for `c·t − b`, whose flip needs a new `(−c)·t`.
    fn flip(&mut self, a: ExprId) -> Option<ExprId> {
        let Node::Add(x, y) = self.node(a) else { return None };
        let plain = |p: &Self, t: ExprId| {
            !matches!(p.node(t), Node::Neg(_) | Node::Const(_) | Node::Add(..))
                && p.split_coefficient(t).0 == 1.0
        };
        match (self.node(x), self.node(y)) {
            (Node::Neg(p), Node::Neg(q)) => Some(self.add(p, q)),
            (_, Node::Neg(b)) if plain(self, x) => {
                let nx = self.intern(Node::Neg(x));
                Some(self.add(b, nx))
            }
            (Node::Neg(b), _) if plain(self, y) => {
                let ny = self.intern(Node::Neg(y));
                Some(self.add(b, ny))
            }
            _ => None,
        }
    }

    /// `a · b`.
    pub fn mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => return self.constant(x * y),
            (Some(c), None) => return self.scale(c, b),
            (None, Some(c)) => return self.scale(c, a),
            (None, None) => {}
        }
        if let Node::Neg(x) = self.node(a) {
            let p = self.mul(x, b);
            return self.neg(p);
        }
        if let Node::Neg(y) = self.node(b) {
            let p = self.mul(a, y);
            return self.neg(p);
        }
        let (base_a, exp_a) = self.split_power(a);
        let (base_b, exp_b) = self.split_power(b);
        if base_a == base_b {
            return self.powi(base_a, exp_a + exp_b);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    /// `c · t` for a constant `c` and a non-constant `t`.
    fn scale(&mut self, c: f64, t: ExprId) -> ExprId {
        if c == 0.0 {
            return self.constant(0.0);
        }
        if c == 1.0 {
            return t;
        }
        if c == -1.0 {
            return self.neg(t);
        }
        match self.split_coefficient(t) {
            (_, None) => unreachable!("scale is only called with a non-constant term"),
            (c2, Some(inner)) if c2 != 1.0 => self.scale(c * c2, inner),
            _ => {
                let k = self.constant(c);
                let (k, t) = if k <= t { (k, t) } else { (t, k) };
                self.intern(Node::Mul(k, t))
            }
        }
    }

    /// Splits `a` into `(base, exponent)` with `a = base^exponent`, reading `Powi` and `Recip`.
    fn split_power(&self, a: ExprId) -> (ExprId, i32) {
        match self.node(a) {
            Node::Powi(x, n) => match self.node(x) {
                Node::Recip(y) => (y, -n),
                _ => (x, n),
            },
            Node::Recip(x) => (x, -1),
            _ => (a, 1),
        }
    }

    /// `1 / a`.
    pub fn recip(&mut self, a: ExprId) -> ExprId {
        match self.node(a) {
            Node::Const(c) => self.constant(1.0 / c.get()),
            Node::Recip(x) => x,
            Node::Neg(x) => {
                let r = self.recip(x);
                self.neg(r)
            }
            Node::Powi(x, n) => {
                let r = self.recip(x);
                self.powi(r, n)
            }
            Node::Mul(..) => match self.split_coefficient(a) {
                (c, Some(t)) if c != 1.0 => {
                    let r = self.recip(t);
                    self.scale(1.0 / c, r)
                }
                _ => self.intern(Node::Recip(a)),
            },
            _ => self.intern(Node::Recip(a)),
        }
    }

    /// `a / b`, stored as `a · (1/b)`.
    pub fn div(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let r = self.recip(b);
        self.mul(a, r)
    }

    /// `a^n` for any integer `n`.
    pub fn powi(&mut self, a: ExprId, n: i32) -> ExprId {
        match n {
            0 => return self.constant(1.0),
            1 => return a,
            // Negative powers are powers of the reciprocal, so `1/a` stays one shared division.
            n if n < 0 => {
                let r = self.recip(a);
                return self.powi(r, -n);
            }
            _ => {}
        }
        match self.node(a) {
            Node::Const(c) => self.constant(c.get().powi(n)),
            Node::Powi(x, m) => self.powi(x, m * n),
            Node::Sqrt(x) if n % 2 == 0 => self.powi(x, n / 2),
            Node::Neg(x) => {
                let p = self.powi(x, n);
                if n % 2 == 0 {
                    p
                } else {
                    self.neg(p)
                }
            }
            _ => self.intern(Node::Powi(a, n)),
        }
    }

    /// `sqrt(a)`.
    pub fn sqrt(&mut self, a: ExprId) -> ExprId {
        match self.as_const(a) {
            Some(c) => self.constant(c.sqrt()),
            None => self.intern(Node::Sqrt(a)),
        }
    }

    /// `atan2(y, x)`.
    pub fn atan2(&mut self, y: ExprId, x: ExprId) -> ExprId {
        match (self.as_const(y), self.as_const(x)) {
            (Some(cy), Some(cx)) => self.constant(cy.atan2(cx)),
            _ => self.intern(Node::Atan2(y, x)),
        }
    }

    /// `sin(a)`.
    pub fn sin(&mut self, a: ExprId) -> ExprId {
        match self.as_const(a) {
            Some(c) => self.constant(c.sin()),
            None => self.intern(Node::Sin(a)),
        }
    }

    /// `cos(a)`.
    pub fn cos(&mut self, a: ExprId) -> ExprId {
        match self.as_const(a) {
            Some(c) => self.constant(c.cos()),
            None => self.intern(Node::Cos(a)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pool() -> (ExprPool, ExprId, ExprId) {
        let mut p = ExprPool::new();
        let a = p.symbol("a");
        let b = p.symbol("b");
        (p, a, b)
    }

    #[test]
    fn commutative_operands_intern_once() {
        let (mut p, a, b) = pool();
        assert_eq!(p.add(a, b), p.add(b, a));
        assert_eq!(p.mul(a, b), p.mul(b, a));
    }

    #[test]
    fn constants_fold() {
        let mut p = ExprPool::new();
        let two = p.constant(2.0);
        let three = p.constant(3.0);
        let s = p.add(two, three);
        let m = p.mul(s, three);
        assert_eq!(p.as_const(m), Some(15.0));
        let r = p.recip(two);
        assert_eq!(p.as_const(r), Some(0.5));
    }

    #[test]
    fn neutral_and_absorbing_elements() {
        let (mut p, a, _) = pool();
        let zero = p.constant(0.0);
        let one = p.constant(1.0);
        assert_eq!(p.add(a, zero), a);
        assert_eq!(p.mul(one, a), a);
        assert_eq!(p.mul(a, zero), zero);
        assert_eq!(p.powi(a, 1), a);
        let a0 = p.powi(a, 0);
        assert_eq!(p.as_const(a0), Some(1.0));
    }

    #[test]
    fn double_negation_and_like_terms() {
        let (mut p, a, b) = pool();
        let na = p.neg(a);
        assert_eq!(p.neg(na), a);
        let zero = p.sub(a, a);
        assert_eq!(p.as_const(zero), Some(0.0));
        let ab = p.mul(a, b);
        let two_ab = p.add(ab, ab);
        let three = p.constant(3.0);
        let three_ab = p.mul(three, ab);
        let five_ab = p.add(two_ab, three_ab);
        assert_eq!(p.split_coefficient(five_ab), (5.0, Some(ab)));
    }

    #[test]
    fn powers_combine() {
        let (mut p, a, _) = pool();
        let a2 = p.mul(a, a);
        assert_eq!(p.node(a2), Node::Powi(a, 2));
        let a3 = p.mul(a2, a);
        assert_eq!(p.node(a3), Node::Powi(a, 3));
        let ra = p.recip(a);
        assert_eq!(p.mul(a2, ra), a);
        assert_eq!(p.recip(ra), a);
        let s = p.sqrt(a);
        assert_eq!(p.powi(s, 2), a);
    }

    #[test]
    fn differences_absorb_negation() {
        let (mut p, a, b) = pool();
        let d = p.sub(a, b);
        let nd = p.neg(d);
        assert_eq!(nd, p.sub(b, a));
        let c = p.symbol("c");
        let dc = p.mul(d, c);
        let ndc = p.neg(dc);
        let ba = p.sub(b, a);
        assert_eq!(ndc, p.mul(ba, c));
    }

    #[test]
    fn signs_move_outwards() {
        let (mut p, a, b) = pool();
        let na = p.neg(a);
        let m = p.mul(na, b);
        let ab = p.mul(a, b);
        assert_eq!(m, p.neg(ab));
        let r = p.recip(na);
        let ra = p.recip(a);
        assert_eq!(r, p.neg(ra));
    }
}
