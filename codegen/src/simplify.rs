//! Smart constructors: every node enters the pool through these, so simplification happens at
//! construction time and equal expressions share one id.
//!
//! Each rule is exact in real arithmetic on the domain the kinematics uses (finite operands,
//! `sqrt` of non-negative values); none changes a finite result by more than rounding. Each
//! folded operation, each quoted equation below and the operand swap of each commutative
//! node is one rule with its own counter (`ExprPool::rule_hits`, with the `internals` feature),
//! so tests can check that their expression generators reach every rule. Rules:
//! - constant folding for every operation (`+`, `·`, `−`, `1/`, `aⁿ`, `√`, `atan2`, `sin`, `cos`);
//! - neutral and absorbing elements: `0 + a = a`, `a + 0 = a`, `1 · a = a`, `0 · a = 0`,
//!   `−1 · a = −a`, `a¹ = a`, `a⁰ = 1`;
//! - canonical order of commutative operands (ascending id) in `a + b`, `a · b` and `c · t`;
//! - signs move outwards: `(−a) · b = −(a · b)`, `a · (−b) = −(a · b)`, `−(−a) = a`,
//!   `1/(−a) = −(1/a)`, `(−a)ⁿ = aⁿ` for even n and `(−a)ⁿ = −aⁿ` for odd n, and are absorbed
//!   where that is free: `−(c·t) = (−c)·t`, `−(a − b) = b − a` (also when stored as
//!   `−(−b + a) = b − a`), `−(−a − b) = a + b`, `−((a − b) · c) = (b − a) · c`,
//!   `−(c · (a − b)) = c · (b − a)`;
//! - like terms: `c₁·t + c₂·t = (c₁ + c₂)·t` (so a − a = 0), `c₁ · (c₂ · t) = (c₁c₂) · t`
//!   (a constant inside a product of non-constants stays where it is, so (½D²)·x reuses ½D²);
//! - powers: `a · a = a²`, `aᵐ · aⁿ = aᵐ⁺ⁿ`, `a · (1/a) = 1`, `(aᵐ)ⁿ = aᵐⁿ`, `(√a)²ᵏ = aᵏ`,
//!   `1/(1/a) = a`, `1/aⁿ = (1/a)ⁿ`, `a⁻ⁿ = (1/a)ⁿ` (stored as a power of the one reciprocal
//!   of `a`), `1/(c·t) = (1/c)·(1/t)`.

use crate::expr::{Const, ExprId, ExprPool, Node};

/// Declares [`Rule`] and its table of `(name, formula)`, in one order.
macro_rules! rules {
    ($($rule:ident => $formula:literal,)*) => {
        /// One rule of the module doc.
        #[derive(Copy, Clone, Debug, PartialEq, Eq)]
        enum Rule {
            $($rule,)*
        }

        /// `(name, formula)` of every [`Rule`], indexed by the rule. A formula with `=` is quoted
        /// verbatim in the module doc.
        const RULES: &[(&str, &str)] = &[$((stringify!($rule), $formula),)*];
    };
}

rules! {
    FoldAdd => "fold +",
    FoldMul => "fold ·",
    FoldNeg => "fold −",
    FoldRecip => "fold 1/",
    FoldPowi => "fold aⁿ",
    FoldSqrt => "fold √",
    FoldAtan2 => "fold atan2",
    FoldSin => "fold sin",
    FoldCos => "fold cos",
    ZeroPlus => "0 + a = a",
    PlusZero => "a + 0 = a",
    TimesOne => "1 · a = a",
    TimesZero => "0 · a = 0",
    TimesMinusOne => "−1 · a = −a",
    PowOne => "a¹ = a",
    PowZero => "a⁰ = 1",
    OrderAdd => "order a + b",
    OrderMul => "order a · b",
    OrderScale => "order c · t",
    NegTimes => "(−a) · b = −(a · b)",
    TimesNeg => "a · (−b) = −(a · b)",
    NegNeg => "−(−a) = a",
    RecipNeg => "1/(−a) = −(1/a)",
    PowNegEven => "(−a)ⁿ = aⁿ",
    PowNegOdd => "(−a)ⁿ = −aⁿ",
    NegScaled => "−(c·t) = (−c)·t",
    NegDifference => "−(a − b) = b − a",
    NegDifferenceStoredLeft => "−(−b + a) = b − a",
    NegNegatedSum => "−(−a − b) = a + b",
    NegDifferenceTimes => "−((a − b) · c) = (b − a) · c",
    NegTimesDifference => "−(c · (a − b)) = c · (b − a)",
    LikeTerms => "c₁·t + c₂·t = (c₁ + c₂)·t",
    ScaleScaled => "c₁ · (c₂ · t) = (c₁c₂) · t",
    Square => "a · a = a²",
    PowProduct => "aᵐ · aⁿ = aᵐ⁺ⁿ",
    TimesRecip => "a · (1/a) = 1",
    PowPow => "(aᵐ)ⁿ = aᵐⁿ",
    PowSqrt => "(√a)²ᵏ = aᵏ",
    RecipRecip => "1/(1/a) = a",
    RecipPow => "1/aⁿ = (1/a)ⁿ",
    PowNegative => "a⁻ⁿ = (1/a)ⁿ",
    RecipScaled => "1/(c·t) = (1/c)·(1/t)",
}

#[cfg(any(test, feature = "internals"))]
thread_local! {
    /// How often each rule fired on this thread since the last reset.
    static HITS: [core::cell::Cell<u64>; RULES.len()] =
        const { [const { core::cell::Cell::new(0) }; RULES.len()] };
}

/// Counts one firing of `rule` (only for tests: without `internals` this is nothing).
#[inline(always)]
fn hit(rule: Rule) {
    #[cfg(any(test, feature = "internals"))]
    HITS.with(|h| h[rule as usize].set(h[rule as usize].get() + 1));
    #[cfg(not(any(test, feature = "internals")))]
    let _ = rule;
}

/// `(a, b)`, counting `rule`: the operands of a commutative node swapped into ascending order.
fn ordered(rule: Rule, a: ExprId, b: ExprId) -> (ExprId, ExprId) {
    hit(rule);
    (a, b)
}

#[cfg(any(test, feature = "internals"))]
impl ExprPool {
    /// Every simplification rule of this module as `(name, formula)`, and how often it fired on
    /// the calling thread since the last [`reset_rule_hits`](Self::reset_rule_hits), in all pools.
    /// For tests that check which rules an expression generator reaches.
    pub fn rule_hits() -> Vec<(&'static str, &'static str, u64)> {
        HITS.with(|h| RULES.iter().zip(h).map(|(&(n, f), c)| (n, f, c.get())).collect())
    }

    /// Sets every counter of [`rule_hits`](Self::rule_hits) on the calling thread to zero.
    pub fn reset_rule_hits() {
        HITS.with(|h| h.iter().for_each(|c| c.set(0)));
    }
}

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
    pub(crate) fn split_coefficient(&self, a: ExprId) -> (f64, Option<ExprId>) {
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
            hit(Rule::FoldAdd);
            return self.constant(x + y);
        }
        if self.as_const(a) == Some(0.0) {
            hit(Rule::ZeroPlus);
            return b;
        }
        if self.as_const(b) == Some(0.0) {
            hit(Rule::PlusZero);
            return a;
        }
        let (ca, ta) = self.split_coefficient(a);
        let (cb, tb) = self.split_coefficient(b);
        if let (Some(ta), Some(tb)) = (ta, tb) {
            if ta == tb {
                hit(Rule::LikeTerms);
                let c = self.constant(ca + cb);
                return self.mul(c, ta);
            }
        }
        let (a, b) = if a <= b { (a, b) } else { ordered(Rule::OrderAdd, b, a) };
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
            Node::Const(c) => {
                hit(Rule::FoldNeg);
                self.constant(-c.get())
            }
            Node::Neg(x) => {
                hit(Rule::NegNeg);
                x
            }
            // −(x − b) = b − x: a difference absorbs the sign when that costs nothing.
            Node::Add(..) => match self.flip(a) {
                Some(f) => f,
                None => self.intern(Node::Neg(a)),
            },
            Node::Mul(x, y) => {
                if let (c, Some(t)) = self.split_coefficient(a) {
                    if c != 1.0 {
                        hit(Rule::NegScaled);
                        let k = self.constant(-c);
                        return self.mul(k, t);
                    }
                }
                // −(d · y) = (b − x) · y for a factor d = x − b that flips for free.
                if let Some(fx) = self.flip(x) {
                    hit(Rule::NegDifferenceTimes);
                    return self.mul(fx, y);
                }
                if let Some(fy) = self.flip(y) {
                    hit(Rule::NegTimesDifference);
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
            (Node::Neg(p), Node::Neg(q)) => {
                hit(Rule::NegNegatedSum);
                Some(self.add(p, q))
            }
            (_, Node::Neg(b)) if plain(self, x) => {
                hit(Rule::NegDifference);
                let nx = self.intern(Node::Neg(x));
                Some(self.add(b, nx))
            }
            (Node::Neg(b), _) if plain(self, y) => {
                hit(Rule::NegDifferenceStoredLeft);
                let ny = self.intern(Node::Neg(y));
                Some(self.add(b, ny))
            }
            _ => None,
        }
    }

    /// `a · b`.
    pub fn mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => {
                hit(Rule::FoldMul);
                return self.constant(x * y);
            }
            (Some(c), None) => return self.scale(c, b),
            (None, Some(c)) => return self.scale(c, a),
            (None, None) => {}
        }
        if let Node::Neg(x) = self.node(a) {
            hit(Rule::NegTimes);
            let p = self.mul(x, b);
            return self.neg(p);
        }
        if let Node::Neg(y) = self.node(b) {
            hit(Rule::TimesNeg);
            let p = self.mul(a, y);
            return self.neg(p);
        }
        let (base_a, exp_a) = self.split_power(a);
        let (base_b, exp_b) = self.split_power(b);
        if base_a == base_b {
            hit(if a == b {
                Rule::Square
            } else if exp_a + exp_b == 0 {
                Rule::TimesRecip
            } else {
                Rule::PowProduct
            });
            return self.powi(base_a, exp_a + exp_b);
        }
        let (a, b) = if a <= b { (a, b) } else { ordered(Rule::OrderMul, b, a) };
        self.intern(Node::Mul(a, b))
    }

    /// `c · t` for a constant `c` and a non-constant `t`.
    fn scale(&mut self, c: f64, t: ExprId) -> ExprId {
        if c == 0.0 {
            hit(Rule::TimesZero);
            return self.constant(0.0);
        }
        if c == 1.0 {
            hit(Rule::TimesOne);
            return t;
        }
        if c == -1.0 {
            hit(Rule::TimesMinusOne);
            return self.neg(t);
        }
        match self.split_coefficient(t) {
            (_, None) => unreachable!("scale is only called with a non-constant term"),
            (c2, Some(inner)) if c2 != 1.0 => {
                hit(Rule::ScaleScaled);
                self.scale(c * c2, inner)
            }
            _ => {
                let k = self.constant(c);
                let (k, t) = if k <= t { (k, t) } else { ordered(Rule::OrderScale, t, k) };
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
            Node::Const(c) => {
                hit(Rule::FoldRecip);
                self.constant(1.0 / c.get())
            }
            Node::Recip(x) => {
                hit(Rule::RecipRecip);
                x
            }
            Node::Neg(x) => {
                hit(Rule::RecipNeg);
                let r = self.recip(x);
                self.neg(r)
            }
            Node::Powi(x, n) => {
                hit(Rule::RecipPow);
                let r = self.recip(x);
                self.powi(r, n)
            }
            Node::Mul(..) => match self.split_coefficient(a) {
                (c, Some(t)) if c != 1.0 => {
                    hit(Rule::RecipScaled);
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
            0 => {
                hit(Rule::PowZero);
                return self.constant(1.0);
            }
            1 => {
                hit(Rule::PowOne);
                return a;
            }
            // Negative powers are powers of the reciprocal, so `1/a` stays one shared division.
            n if n < 0 => {
                hit(Rule::PowNegative);
                let r = self.recip(a);
                return self.powi(r, -n);
            }
            _ => {}
        }
        match self.node(a) {
            Node::Const(c) => {
                hit(Rule::FoldPowi);
                self.constant(c.get().powi(n))
            }
            Node::Powi(x, m) => {
                hit(Rule::PowPow);
                self.powi(x, m * n)
            }
            Node::Sqrt(x) if n % 2 == 0 => {
                hit(Rule::PowSqrt);
                self.powi(x, n / 2)
            }
            Node::Neg(x) => {
                let p = self.powi(x, n);
                if n % 2 == 0 {
                    hit(Rule::PowNegEven);
                    p
                } else {
                    hit(Rule::PowNegOdd);
                    self.neg(p)
                }
            }
            _ => self.intern(Node::Powi(a, n)),
        }
    }

    /// `sqrt(a)`.
    pub fn sqrt(&mut self, a: ExprId) -> ExprId {
        match self.as_const(a) {
            Some(c) => {
                hit(Rule::FoldSqrt);
                self.constant(c.sqrt())
            }
            None => self.intern(Node::Sqrt(a)),
        }
    }

    /// `atan2(y, x)`.
    pub fn atan2(&mut self, y: ExprId, x: ExprId) -> ExprId {
        match (self.as_const(y), self.as_const(x)) {
            (Some(cy), Some(cx)) => {
                hit(Rule::FoldAtan2);
                self.constant(cy.atan2(cx))
            }
            _ => self.intern(Node::Atan2(y, x)),
        }
    }

    /// `sin(a)`.
    pub fn sin(&mut self, a: ExprId) -> ExprId {
        match self.as_const(a) {
            Some(c) => {
                hit(Rule::FoldSin);
                self.constant(c.sin())
            }
            None => self.intern(Node::Sin(a)),
        }
    }

    /// `cos(a)`.
    pub fn cos(&mut self, a: ExprId) -> ExprId {
        match self.as_const(a) {
            Some(c) => {
                hit(Rule::FoldCos);
                self.constant(c.cos())
            }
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

/// One fixed case per rule, each checked against the interpreter at random points: the rule must
/// fire while the case is built, and `ExprPool::eval` of the simplified node must match the
/// unsimplified formula evaluated directly in `f64`.
#[cfg(test)]
mod rule_cases {
    use super::*;

    /// Builds a case from the symbols `s` and the random constants `k`.
    type Build = fn(&mut ExprPool, [ExprId; 3], [f64; 3]) -> ExprId;
    /// The unsimplified formula at the point `x` with the constants `k`.
    type Direct = fn([f64; 3], [f64; 3]) -> f64;

    /// Every rule with at least one case; several cases per rule where operand shapes differ.
    fn cases() -> Vec<(Rule, Build, Direct)> {
        use Rule::*;
        vec![
            (
                FoldAdd,
                |p, _, k| {
                    let (a, b) = (p.constant(k[0]), p.constant(k[1]));
                    p.add(a, b)
                },
                |_, k| k[0] + k[1],
            ),
            (
                FoldMul,
                |p, _, k| {
                    let (a, b) = (p.constant(k[0]), p.constant(k[1]));
                    p.mul(a, b)
                },
                |_, k| k[0] * k[1],
            ),
            (
                FoldNeg,
                |p, _, k| {
                    let a = p.constant(k[0]);
                    p.neg(a)
                },
                |_, k| -k[0],
            ),
            (
                FoldRecip,
                |p, _, k| {
                    let a = p.constant(k[0]);
                    p.recip(a)
                },
                |_, k| 1.0 / k[0],
            ),
            (
                FoldPowi,
                |p, _, k| {
                    let a = p.constant(k[0]);
                    p.powi(a, 3)
                },
                |_, k| k[0] * k[0] * k[0],
            ),
            (
                FoldPowi,
                |p, _, k| {
                    let a = p.constant(k[0]);
                    p.powi(a, -2)
                },
                |_, k| 1.0 / (k[0] * k[0]),
            ),
            (
                FoldSqrt,
                |p, _, k| {
                    let a = p.constant(k[0].abs());
                    p.sqrt(a)
                },
                |_, k| k[0].abs().sqrt(),
            ),
            (
                FoldAtan2,
                |p, _, k| {
                    let (y, x) = (p.constant(k[0]), p.constant(k[1]));
                    p.atan2(y, x)
                },
                |_, k| k[0].atan2(k[1]),
            ),
            (
                FoldSin,
                |p, _, k| {
                    let a = p.constant(k[0]);
                    p.sin(a)
                },
                |_, k| k[0].sin(),
            ),
            (
                FoldCos,
                |p, _, k| {
                    let a = p.constant(k[0]);
                    p.cos(a)
                },
                |_, k| k[0].cos(),
            ),
            (
                ZeroPlus,
                |p, s, _| {
                    let z = p.constant(0.0);
                    p.add(z, s[0])
                },
                |x, _| 0.0 + x[0],
            ),
            (
                PlusZero,
                |p, s, _| {
                    let z = p.constant(0.0);
                    p.add(s[0], z)
                },
                |x, _| x[0] + 0.0,
            ),
            (
                TimesOne,
                |p, s, _| {
                    let one = p.constant(1.0);
                    p.mul(one, s[0])
                },
                |x, _| 1.0 * x[0],
            ),
            (
                TimesZero,
                |p, s, _| {
                    let z = p.constant(0.0);
                    p.mul(s[0], z)
                },
                |x, _| x[0] * 0.0,
            ),
            (
                TimesMinusOne,
                |p, s, _| {
                    let m = p.constant(-1.0);
                    p.mul(m, s[0])
                },
                |x, _| -x[0],
            ),
            (PowOne, |p, s, _| p.powi(s[0], 1), |x, _| x[0]),
            (PowZero, |p, s, _| p.powi(s[0], 0), |_, _| 1.0),
            (OrderAdd, |p, s, _| p.add(s[1], s[0]), |x, _| x[1] + x[0]),
            (OrderMul, |p, s, _| p.mul(s[1], s[0]), |x, _| x[1] * x[0]),
            // The constant is interned after the product, so it has the larger id.
            (
                OrderScale,
                |p, s, k| {
                    let t = p.mul(s[0], s[1]);
                    let c = p.constant(k[0]);
                    p.mul(t, c)
                },
                |x, k| x[0] * x[1] * k[0],
            ),
            (
                NegTimes,
                |p, s, _| {
                    let n = p.neg(s[0]);
                    p.mul(n, s[1])
                },
                |x, _| (-x[0]) * x[1],
            ),
            (
                TimesNeg,
                |p, s, _| {
                    let n = p.neg(s[1]);
                    p.mul(s[0], n)
                },
                |x, _| x[0] * (-x[1]),
            ),
            (
                NegNeg,
                |p, s, _| {
                    let n = p.neg(s[0]);
                    p.neg(n)
                },
                |x, _| -(-x[0]),
            ),
            (
                RecipNeg,
                |p, s, _| {
                    let n = p.neg(s[0]);
                    p.recip(n)
                },
                |x, _| 1.0 / (-x[0]),
            ),
            (
                RecipNeg,
                |p, s, k| {
                    let t = p.mul(s[0], s[1]);
                    let c = p.constant(k[0]);
                    let d = p.sub(c, t);
                    let n = p.neg(d);
                    let n = p.sin(n);
                    let n = p.neg(n);
                    p.recip(n)
                },
                |x, k| 1.0 / (-(-(k[0] - x[0] * x[1])).sin()),
            ),
            (
                PowNegEven,
                |p, s, _| {
                    let n = p.neg(s[0]);
                    p.powi(n, 2)
                },
                |x, _| (-x[0]) * (-x[0]),
            ),
            (
                PowNegEven,
                |p, s, _| {
                    let n = p.neg(s[0]);
                    p.powi(n, 4)
                },
                |x, _| (-x[0]).powi(4),
            ),
            (
                PowNegOdd,
                |p, s, _| {
                    let n = p.neg(s[0]);
                    p.powi(n, 3)
                },
                |x, _| (-x[0]) * (-x[0]) * (-x[0]),
            ),
            (
                PowNegOdd,
                |p, s, _| {
                    let n = p.neg(s[0]);
                    p.powi(n, 5)
                },
                |x, _| (-x[0]).powi(5),
            ),
            (
                PowNegOdd,
                |p, s, _| {
                    let n = p.neg(s[0]);
                    p.powi(n, -3)
                },
                |x, _| 1.0 / (-x[0]).powi(3),
            ),
            (
                NegScaled,
                |p, s, k| {
                    let c = p.constant(k[0]);
                    let t = p.mul(c, s[0]);
                    p.neg(t)
                },
                |x, k| -(k[0] * x[0]),
            ),
            (
                NegDifference,
                |p, s, _| {
                    let d = p.sub(s[0], s[1]);
                    p.neg(d)
                },
                |x, _| -(x[0] - x[1]),
            ),
            // `−b` is interned before `a·c`, so the sum is stored as `−b + a·c`.
            (
                NegDifferenceStoredLeft,
                |p, s, _| {
                    let nb = p.neg(s[1]);
                    let ac = p.mul(s[0], s[2]);
                    let d = p.add(nb, ac);
                    p.neg(d)
                },
                |x, _| -(-x[1] + x[0] * x[2]),
            ),
            (
                NegNegatedSum,
                |p, s, _| {
                    let (na, nb) = (p.neg(s[0]), p.neg(s[1]));
                    let d = p.add(na, nb);
                    p.neg(d)
                },
                |x, _| -((-x[0]) + (-x[1])),
            ),
            // The difference is interned before `sin c`, so it is the product's first operand.
            (
                NegDifferenceTimes,
                |p, s, _| {
                    let d = p.sub(s[0], s[1]);
                    let c = p.sin(s[2]);
                    let m = p.mul(d, c);
                    p.neg(m)
                },
                |x, _| -((x[0] - x[1]) * x[2].sin()),
            ),
            (
                NegTimesDifference,
                |p, s, _| {
                    let d = p.sub(s[0], s[1]);
                    let m = p.mul(s[2], d);
                    p.neg(m)
                },
                |x, _| -(x[2] * (x[0] - x[1])),
            ),
            (
                LikeTerms,
                |p, s, k| {
                    let (c1, c2) = (p.constant(k[0]), p.constant(k[1]));
                    let t = p.mul(s[0], s[1]);
                    let (a, b) = (p.mul(c1, t), p.mul(c2, t));
                    p.add(a, b)
                },
                |x, k| k[0] * (x[0] * x[1]) + k[1] * (x[0] * x[1]),
            ),
            (
                LikeTerms,
                |p, s, _| {
                    let t = p.sin(s[0]);
                    p.sub(t, t)
                },
                |x, _| x[0].sin() - x[0].sin(),
            ),
            (
                LikeTerms,
                |p, s, k| {
                    let c = p.constant(k[0]);
                    let t = p.mul(c, s[0]);
                    let n = p.neg(s[0]);
                    p.add(n, t)
                },
                |x, k| -x[0] + k[0] * x[0],
            ),
            (
                ScaleScaled,
                |p, s, k| {
                    let (c1, c2) = (p.constant(k[0]), p.constant(k[1]));
                    let t = p.mul(c2, s[0]);
                    p.mul(c1, t)
                },
                |x, k| k[0] * (k[1] * x[0]),
            ),
            (
                ScaleScaled,
                |p, s, k| {
                    let c = p.constant(k[0]);
                    let t = p.mul(s[0], s[1]);
                    let n = p.neg(t);
                    p.mul(c, n)
                },
                |x, k| k[0] * -(x[0] * x[1]),
            ),
            (Square, |p, s, _| p.mul(s[0], s[0]), |x, _| x[0] * x[0]),
            (
                Square,
                |p, s, _| {
                    let r = p.recip(s[0]);
                    p.mul(r, r)
                },
                |x, _| (1.0 / x[0]) * (1.0 / x[0]),
            ),
            (
                PowProduct,
                |p, s, _| {
                    let (a2, a3) = (p.powi(s[0], 2), p.powi(s[0], 3));
                    p.mul(a2, a3)
                },
                |x, _| x[0].powi(2) * x[0].powi(3),
            ),
            (
                PowProduct,
                |p, s, _| {
                    let (a2, r3) = (p.powi(s[0], 2), p.powi(s[0], -3));
                    p.mul(a2, r3)
                },
                |x, _| x[0].powi(2) / x[0].powi(3),
            ),
            (
                PowProduct,
                |p, s, _| {
                    let r = p.recip(s[0]);
                    let r2 = p.powi(r, 2);
                    p.mul(r2, s[0])
                },
                |x, _| (1.0 / x[0]).powi(2) * x[0],
            ),
            (
                TimesRecip,
                |p, s, _| {
                    let r = p.recip(s[0]);
                    p.mul(s[0], r)
                },
                |x, _| x[0] * (1.0 / x[0]),
            ),
            (
                TimesRecip,
                |p, s, _| {
                    let t = p.add(s[0], s[1]);
                    let r = p.recip(t);
                    p.mul(r, t)
                },
                |x, _| (1.0 / (x[0] + x[1])) * (x[0] + x[1]),
            ),
            (
                TimesRecip,
                |p, s, _| {
                    let (a3, r3) = (p.powi(s[0], 3), p.powi(s[0], -3));
                    p.mul(a3, r3)
                },
                |x, _| x[0].powi(3) * x[0].powi(-3),
            ),
            (
                PowPow,
                |p, s, _| {
                    let a2 = p.powi(s[0], 2);
                    p.powi(a2, 3)
                },
                |x, _| (x[0] * x[0]).powi(3),
            ),
            (
                PowPow,
                |p, s, _| {
                    let a3 = p.powi(s[0], 3);
                    p.powi(a3, -2)
                },
                |x, _| 1.0 / (x[0] * x[0] * x[0]).powi(2),
            ),
            (
                PowPow,
                |p, s, _| {
                    let r2 = p.powi(s[0], -2);
                    p.powi(r2, 3)
                },
                |x, _| (1.0 / (x[0] * x[0])).powi(3),
            ),
            (
                PowSqrt,
                |p, s, _| {
                    let (a2, b2) = (p.powi(s[0], 2), p.powi(s[1], 2));
                    let q = p.add(a2, b2);
                    let r = p.sqrt(q);
                    p.powi(r, 2)
                },
                |x, _| {
                    let q = x[0] * x[0] + x[1] * x[1];
                    q.sqrt() * q.sqrt()
                },
            ),
            (
                PowSqrt,
                |p, s, _| {
                    let a2 = p.powi(s[0], 2);
                    let one = p.constant(3.0);
                    let q = p.add(a2, one);
                    let r = p.sqrt(q);
                    p.powi(r, 6)
                },
                |x, _| (x[0] * x[0] + 3.0).sqrt().powi(6),
            ),
            (
                RecipRecip,
                |p, s, _| {
                    let r = p.recip(s[0]);
                    p.recip(r)
                },
                |x, _| 1.0 / (1.0 / x[0]),
            ),
            (
                RecipRecip,
                |p, s, _| {
                    let r = p.recip(s[0]);
                    p.powi(r, -2)
                },
                |x, _| 1.0 / (1.0 / x[0]).powi(2),
            ),
            (
                RecipPow,
                |p, s, _| {
                    let a3 = p.powi(s[0], 3);
                    p.recip(a3)
                },
                |x, _| 1.0 / (x[0] * x[0] * x[0]),
            ),
            (
                RecipPow,
                |p, s, _| {
                    let r = p.recip(s[0]);
                    let r2 = p.powi(r, 2);
                    p.recip(r2)
                },
                |x, _| 1.0 / (1.0 / x[0]).powi(2),
            ),
            (PowNegative, |p, s, _| p.powi(s[0], -3), |x, _| x[0].powi(-3)),
            (
                PowNegative,
                |p, s, _| {
                    let t = p.add(s[0], s[1]);
                    p.powi(t, -1)
                },
                |x, _| 1.0 / (x[0] + x[1]),
            ),
            (
                RecipScaled,
                |p, s, k| {
                    let c = p.constant(k[0]);
                    let t = p.mul(c, s[0]);
                    p.recip(t)
                },
                |x, k| 1.0 / (k[0] * x[0]),
            ),
            (
                RecipScaled,
                |p, s, k| {
                    let c = p.constant(k[0]);
                    let ab = p.mul(s[0], s[1]);
                    let t = p.mul(ab, c);
                    p.recip(t)
                },
                |x, k| 1.0 / (x[0] * x[1] * k[0]),
            ),
            (
                RecipScaled,
                |p, s, k| {
                    let c = p.constant(k[0]);
                    let t = p.mul(c, s[0]);
                    p.powi(t, -2)
                },
                |x, k| 1.0 / (k[0] * x[0]).powi(2),
            ),
        ]
    }

    /// xorshift64*: deterministic points for the unit tests.
    struct Points(u64);

    impl Points {
        /// `±[0.25, 2]`: away from zero, where reciprocals are safe, and from ±1.
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
            let m = 0.25 + 1.75 * (2.0 * u - 1.0).abs();
            if u < 0.5 {
                -m
            } else {
                m
            }
        }
    }

    #[test]
    fn every_rule_keeps_values_at_random_points() {
        let mut pts = Points(0x9e37_79b9_7f4a_7c15);
        for (n, (rule, build, direct)) in cases().into_iter().enumerate() {
            for _ in 0..64 {
                let x = [pts.next(), pts.next(), pts.next()];
                let k = [pts.next(), pts.next(), pts.next()];
                let mut p = ExprPool::new();
                let s = [p.symbol("a"), p.symbol("b"), p.symbol("c")];
                ExprPool::reset_rule_hits();
                let id = build(&mut p, s, k);
                let hits = ExprPool::rule_hits()[rule as usize].2;
                assert!(hits > 0, "case {n}: {rule:?} did not fire");
                let (got, want) = (p.eval(id, &x), direct(x, k));
                assert!(
                    (got - want).abs() <= 1e-13 * (1.0 + want.abs()),
                    "case {n} ({rule:?}) at x = {x:?}, k = {k:?}: simplified {got} vs direct {want}"
                );
            }
        }
    }

    /// No rule fires for an odd power of a square root: `(√q)³` keeps its value `q^1.5`.
    #[test]
    fn odd_powers_of_roots_are_not_simplified() {
        let mut pts = Points(0x2545_f491_4f6c_dd1d);
        for n in [1, 3, 5, -1, -3] {
            for _ in 0..16 {
                let x = pts.next();
                let mut p = ExprPool::new();
                let a = p.symbol("a");
                let a2 = p.powi(a, 2);
                let one = p.constant(1.0);
                let q = p.add(a2, one);
                let r = p.sqrt(q);
                let id = p.powi(r, n);
                let want = (x * x + 1.0).powf(f64::from(n) / 2.0);
                let got = p.eval(id, &[x]);
                assert!((got - want).abs() <= 1e-13 * want.abs(), "(√q)^{n}: {got} vs {want}");
            }
        }
    }

    /// `split_coefficient` reads a constant as a coefficient with no term, and `c·t`, `t·c`, `−t`
    /// and `−(c·t)` as `(c, t)`, `(c, t)`, `(−1, t)` and `(−c, t)`, whatever the interned forms.
    #[test]
    fn split_coefficient_reads_every_form() {
        let mut p = ExprPool::new();
        let a = p.symbol("a");
        let b = p.symbol("b");
        let ab = p.mul(a, b);
        let k = p.constant(-2.5);
        assert_eq!(p.split_coefficient(k), (-2.5, None));
        let t = p.mul(k, ab);
        assert_eq!(p.split_coefficient(t), (-2.5, Some(ab)));
        let t = p.mul(ab, k);
        assert_eq!(p.split_coefficient(t), (-2.5, Some(ab)));
        let n = p.neg(ab);
        assert_eq!(p.split_coefficient(n), (-1.0, Some(ab)));
        assert_eq!(p.split_coefficient(ab), (1.0, Some(ab)));
    }

    /// The counters start from zero after a reset, and count each firing once.
    #[test]
    fn rule_counters_reset_and_count() {
        let mut p = ExprPool::new();
        let a = p.symbol("a");
        let n = p.neg(a);
        let _ = p.neg(n);
        assert!(ExprPool::rule_hits().iter().any(|h| h.2 > 0));
        ExprPool::reset_rule_hits();
        assert!(ExprPool::rule_hits().iter().all(|h| h.2 == 0), "{:?}", ExprPool::rule_hits());
        let n = p.neg(a);
        let _ = p.neg(n);
        let _ = p.neg(n);
        let hits = ExprPool::rule_hits();
        assert_eq!(hits[Rule::NegNeg as usize], ("NegNeg", "−(−a) = a", 2));
        assert_eq!(hits.iter().map(|h| h.2).sum::<u64>(), 2, "{hits:?}");
    }

    #[test]
    fn every_rule_has_a_case() {
        let covered: Vec<Rule> = cases().into_iter().map(|c| c.0).collect();
        for (i, (name, _)) in RULES.iter().enumerate() {
            assert!(covered.iter().any(|&r| r as usize == i), "no case for rule {name}");
        }
    }

    /// The counters and the module doc list the same rules: every formula with `=` in the table
    /// is quoted in the doc, and every quoted formula with `=` in the doc has a counter.
    #[test]
    fn the_rule_table_matches_the_module_doc() {
        let doc: String = include_str!("simplify.rs")
            .lines()
            .filter_map(|l| l.strip_prefix("//!"))
            .collect::<Vec<_>>()
            .join(" ");
        let quoted: Vec<&str> =
            doc.split('`').skip(1).step_by(2).filter(|q| q.contains('=')).collect();
        for (name, formula) in RULES {
            if formula.contains('=') {
                assert!(quoted.contains(formula), "{name}: `{formula}` is not in the module doc");
            }
        }
        for q in quoted {
            assert!(RULES.iter().any(|(_, f)| *f == q), "`{q}` in the module doc has no counter");
        }
    }
}
