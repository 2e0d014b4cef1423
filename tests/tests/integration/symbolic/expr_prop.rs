//! Property tests of the symbolic engine over random expressions of bounded depth in 2–3 symbols:
//! hash-consing (building twice, or with commuted operands, gives the same id), construction-time
//! simplification keeps values (against a direct `f64` evaluation of the same tree that never
//! touches the pool), `diff` agrees with central differences, and `lower` + `Program::run` agrees
//! with `ExprPool::eval`.
//!
//! Every operation has a safe domain, so each random tree is finite and smooth everywhere:
//! denominators are either `b² + 1/2` or a *non-zero tree* (built only from `t² + c`, `√(t² + 1)`,
//! non-zero constants and, recursively, negation, scaling by a non-zero constant, products,
//! reciprocals, quotients and integer powers of non-zero trees, so its value is bounded away from
//! 0); square roots take `a² + 1`; `atan2` stays off its branch cut (`atan2(y, x² + 1/2)` or
//! `atan2(y² + 1/2, x)`); integer powers are small.
//!
//! ## Reaching every rule
//! The reciprocal rules need reciprocals of arbitrary shapes (`1/(c·t)`, `1/(1/a)`, `1/(−a)`,
//! `1/aⁿ`, `a·(1/a)`), which is what the non-zero trees provide; the sign rules need shapes that
//! a uniform recursion draws rarely (`−(−a − b)`, `−(−b + a·c)`, `−((a − b)·c)`, `(−a)ⁿ` for odd
//! and even `n`), which templates among the recursive cases provide. The test
//! `the_generator_reaches_every_rule` counts, with the engine's rule counters
//! (`ExprPool::rule_hits`), how often each rule of `simplify.rs` fires while the trees of one
//! run are built, and fails if one never does.
//!
//! ## Tolerances
//! Random trees can cancel catastrophically (`(t + 1e3) − t`), so a fixed relative tolerance would
//! be either too loose or flaky. Instead every value comes with a first-order running error bound
//! `e` (Wilkinson-style: each operation adds `|result|` and propagates its operands' bounds by the
//! operation's partial derivatives; `ε·e` bounds the absolute rounding error). Two evaluations of
//! one value by different but equivalent formulas differ by at most about twice that bound, so
//! comparisons use `8·ε·e` (a factor 4 of slack for the second-order terms and for bounds computed
//! on one of the two formulas). The bounds are computed by the test, not by the engine.

use std::collections::HashMap;

use kinegen_codegen::internals::expr::{ExprId, ExprPool, Node};
use kinegen_codegen::internals::lower::{lower, op_count, Instr, Operand, Program};
use kinegen_codegen::internals::sink_signs;
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::FileFailurePersistence;

const EPS: f64 = f64::EPSILON;

/// 256 cases unless `PROPTEST_CASES` asks for more; failures are saved to
/// `tests/proptest-regressions/expr_prop.txt` (commit that file).
fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/expr_prop.txt",
        ))),
        ..ProptestConfig::with_cases(ProptestConfig::default().cases.max(256))
    }
}

/// A random expression; each variant maps to the pool constructors named in its comment.
#[derive(Clone, Debug)]
enum Tree {
    Sym(usize),
    Const(f64),
    /// `add`
    Add(Box<Tree>, Box<Tree>),
    /// `sub`
    Sub(Box<Tree>, Box<Tree>),
    /// `mul`
    Mul(Box<Tree>, Box<Tree>),
    /// `neg`
    Neg(Box<Tree>),
    /// `div(a, b² + 1/2)`
    Div(Box<Tree>, Box<Tree>),
    /// `recip(a² + 1/2)`
    Recip(Box<Tree>),
    /// `sqrt(a² + 1)`
    Sqrt(Box<Tree>),
    /// `powi(a, n)`, `n ∈ {2, 3, 4}`
    Powi(Box<Tree>, i32),
    /// `recip(a)` of a non-zero tree
    RecipNz(Box<Tree>),
    /// `div(a, b)` with `b` a non-zero tree
    DivNz(Box<Tree>, Box<Tree>),
    /// `powi(a, n)` of a non-zero tree, `n ∈ −3..=3`
    PowNz(Box<Tree>, i32),
    /// `powi(a² + 1/2, −n)`, `n ∈ {1, 2}`
    NegPowi(Box<Tree>, i32),
    /// `atan2(y, x² + 1/2)`: the right half-plane
    AtanRight(Box<Tree>, Box<Tree>),
    /// `atan2(y² + 1/2, x)`: the upper half-plane
    AtanUp(Box<Tree>, Box<Tree>),
    /// `sin`
    Sin(Box<Tree>),
    /// `cos`
    Cos(Box<Tree>),
}

impl Tree {
    /// Builds the tree in `pool`; `syms[i]` is the node of symbol `i`.
    fn build(&self, p: &mut ExprPool, syms: &[ExprId]) -> ExprId {
        let half = p.constant(0.5);
        let one = p.constant(1.0);
        match self {
            Tree::Sym(i) => syms[*i],
            Tree::Const(c) => p.constant(*c),
            Tree::Add(a, b) => {
                let (a, b) = (a.build(p, syms), b.build(p, syms));
                p.add(a, b)
            }
            Tree::Sub(a, b) => {
                let (a, b) = (a.build(p, syms), b.build(p, syms));
                p.sub(a, b)
            }
            Tree::Mul(a, b) => {
                let (a, b) = (a.build(p, syms), b.build(p, syms));
                p.mul(a, b)
            }
            Tree::Neg(a) => {
                let a = a.build(p, syms);
                p.neg(a)
            }
            Tree::Div(a, b) => {
                let a = a.build(p, syms);
                let q = square_plus(p, b, syms, half);
                p.div(a, q)
            }
            Tree::Recip(a) => {
                let q = square_plus(p, a, syms, half);
                p.recip(q)
            }
            Tree::Sqrt(a) => {
                let q = square_plus(p, a, syms, one);
                p.sqrt(q)
            }
            Tree::Powi(a, n) | Tree::PowNz(a, n) => {
                let a = a.build(p, syms);
                p.powi(a, *n)
            }
            Tree::RecipNz(a) => {
                let a = a.build(p, syms);
                p.recip(a)
            }
            Tree::DivNz(a, b) => {
                let (a, b) = (a.build(p, syms), b.build(p, syms));
                p.div(a, b)
            }
            Tree::NegPowi(a, n) => {
                let q = square_plus(p, a, syms, half);
                p.powi(q, -n)
            }
            Tree::AtanRight(y, x) => {
                let y = y.build(p, syms);
                let x = square_plus(p, x, syms, half);
                p.atan2(y, x)
            }
            Tree::AtanUp(y, x) => {
                let y = square_plus(p, y, syms, half);
                let x = x.build(p, syms);
                p.atan2(y, x)
            }
            Tree::Sin(a) => {
                let a = a.build(p, syms);
                p.sin(a)
            }
            Tree::Cos(a) => {
                let a = a.build(p, syms);
                p.cos(a)
            }
        }
    }

    /// The same expression with the operands of every `+` and `·` swapped.
    fn commuted(&self) -> Tree {
        let b = |t: &Tree| Box::new(t.commuted());
        match self {
            Tree::Sym(_) | Tree::Const(_) => self.clone(),
            Tree::Add(x, y) => Tree::Add(b(y), b(x)),
            Tree::Mul(x, y) => Tree::Mul(b(y), b(x)),
            Tree::Sub(x, y) => Tree::Sub(b(x), b(y)),
            Tree::Div(x, y) => Tree::Div(b(x), b(y)),
            Tree::DivNz(x, y) => Tree::DivNz(b(x), b(y)),
            Tree::RecipNz(x) => Tree::RecipNz(b(x)),
            Tree::PowNz(x, n) => Tree::PowNz(b(x), *n),
            Tree::AtanRight(x, y) => Tree::AtanRight(b(x), b(y)),
            Tree::AtanUp(x, y) => Tree::AtanUp(b(x), b(y)),
            Tree::Neg(x) => Tree::Neg(b(x)),
            Tree::Recip(x) => Tree::Recip(b(x)),
            Tree::Sqrt(x) => Tree::Sqrt(b(x)),
            Tree::Powi(x, n) => Tree::Powi(b(x), *n),
            Tree::NegPowi(x, n) => Tree::NegPowi(b(x), *n),
            Tree::Sin(x) => Tree::Sin(b(x)),
            Tree::Cos(x) => Tree::Cos(b(x)),
        }
    }

    /// Whether symbol `k` appears.
    fn mentions(&self, k: usize) -> bool {
        match self {
            Tree::Sym(i) => *i == k,
            Tree::Const(_) => false,
            Tree::Add(a, b)
            | Tree::Sub(a, b)
            | Tree::Mul(a, b)
            | Tree::Div(a, b)
            | Tree::DivNz(a, b)
            | Tree::AtanRight(a, b)
            | Tree::AtanUp(a, b) => a.mentions(k) || b.mentions(k),
            Tree::Neg(a)
            | Tree::Recip(a)
            | Tree::Sqrt(a)
            | Tree::Powi(a, _)
            | Tree::PowNz(a, _)
            | Tree::RecipNz(a)
            | Tree::NegPowi(a, _)
            | Tree::Sin(a)
            | Tree::Cos(a) => a.mentions(k),
        }
    }

    /// Direct `f64` evaluation, with no pool involved: the value and its running error bound (in
    /// units of ε).
    fn eval(&self, x: &[f64]) -> Bounded {
        match self {
            Tree::Sym(i) => Bounded::exact(x[*i]),
            Tree::Const(c) => Bounded::exact(*c),
            Tree::Add(a, b) => a.eval(x).add(b.eval(x)),
            Tree::Sub(a, b) => a.eval(x).add(b.eval(x).neg()),
            Tree::Mul(a, b) => a.eval(x).mul(b.eval(x)),
            Tree::Neg(a) => a.eval(x).neg(),
            Tree::Div(a, b) => a.eval(x).mul(b.eval(x).square_plus(0.5).recip()),
            Tree::Recip(a) => a.eval(x).square_plus(0.5).recip(),
            Tree::Sqrt(a) => a.eval(x).square_plus(1.0).sqrt(),
            Tree::Powi(a, n) => a.eval(x).powi(*n),
            Tree::PowNz(a, n) => a.eval(x).powi_any(*n),
            Tree::RecipNz(a) => a.eval(x).recip(),
            Tree::DivNz(a, b) => a.eval(x).mul(b.eval(x).recip()),
            Tree::NegPowi(a, n) => a.eval(x).square_plus(0.5).recip().powi(*n),
            Tree::AtanRight(y, x2) => Bounded::atan2(y.eval(x), x2.eval(x).square_plus(0.5)),
            Tree::AtanUp(y, x2) => Bounded::atan2(y.eval(x).square_plus(0.5), x2.eval(x)),
            Tree::Sin(a) => a.eval(x).sin(),
            Tree::Cos(a) => a.eval(x).cos(),
        }
    }
}

/// `t² + c` in the pool.
fn square_plus(p: &mut ExprPool, t: &Tree, syms: &[ExprId], c: ExprId) -> ExprId {
    let t = t.build(p, syms);
    let t2 = p.powi(t, 2);
    p.add(t2, c)
}

/// A value and a first-order bound `e` on its absolute rounding error, in units of ε.
#[derive(Copy, Clone, Debug)]
struct Bounded {
    v: f64,
    e: f64,
}

impl Bounded {
    fn exact(v: f64) -> Self {
        Bounded { v, e: 0.0 }
    }
    /// Rounds the result of one operation: its own rounding adds `|v|`.
    fn rounded(v: f64, propagated: f64) -> Self {
        Bounded { v, e: propagated + v.abs() }
    }
    fn add(self, o: Self) -> Self {
        Self::rounded(self.v + o.v, self.e + o.e)
    }
    fn neg(self) -> Self {
        Bounded { v: -self.v, e: self.e }
    }
    fn mul(self, o: Self) -> Self {
        Self::rounded(self.v * o.v, o.v.abs() * self.e + self.v.abs() * o.e)
    }
    fn recip(self) -> Self {
        let r = 1.0 / self.v;
        Self::rounded(r, self.e * r * r)
    }
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        Self::rounded(s, self.e / (2.0 * s))
    }
    /// `a^n`, `n ≥ 1`, as the engine lowers it (repeated squaring): at most `n − 1` roundings.
    fn powi(self, n: i32) -> Self {
        let v = self.v.powi(n);
        let d = f64::from(n) * self.v.abs().powi(n - 1);
        Bounded { v, e: d * self.e + f64::from(n) * v.abs() }
    }
    /// `a^n` for any integer `n`: `1` for `n = 0`, `(1/a)^|n|` for `n < 0` (the value computed
    /// directly by `f64::powi`, the bound as a reciprocal and a power).
    fn powi_any(self, n: i32) -> Self {
        match n {
            0 => Bounded::exact(1.0),
            n if n > 0 => self.powi(n),
            n => Bounded { v: self.v.powi(n), ..self.recip().powi(-n) },
        }
    }
    fn square_plus(self, c: f64) -> Self {
        self.powi(2).add(Bounded::exact(c))
    }
    fn atan2(y: Self, x: Self) -> Self {
        let r2 = x.v * x.v + y.v * y.v;
        Self::rounded(y.v.atan2(x.v), (x.v.abs() * y.e + y.v.abs() * x.e) / r2)
    }
    fn sin(self) -> Self {
        Self::rounded(self.v.sin(), self.e)
    }
    fn cos(self) -> Self {
        Self::rounded(self.v.cos(), self.e)
    }
}

/// The same running error bound for any node of a pool (derivatives included), computed by the
/// test from the node structure.
fn pool_bound(p: &ExprPool, id: ExprId, x: &[f64], memo: &mut HashMap<ExprId, Bounded>) -> Bounded {
    if let Some(b) = memo.get(&id) {
        return *b;
    }
    let get = |c: ExprId, memo: &mut HashMap<ExprId, Bounded>| pool_bound(p, c, x, memo);
    let b = match p.node(id) {
        Node::Const(c) => Bounded::exact(c.get()),
        Node::Sym(s) => Bounded::exact(x[s.index()]),
        Node::Add(a, b) => get(a, memo).add(get(b, memo)),
        Node::Mul(a, b) => get(a, memo).mul(get(b, memo)),
        Node::Neg(a) => get(a, memo).neg(),
        Node::Recip(a) => get(a, memo).recip(),
        Node::Powi(a, n) => get(a, memo).powi(n),
        Node::Sqrt(a) => get(a, memo).sqrt(),
        Node::Atan2(y, xx) => Bounded::atan2(get(y, memo), get(xx, memo)),
        Node::Sin(a) => get(a, memo).sin(),
        Node::Cos(a) => get(a, memo).cos(),
    };
    memo.insert(id, b);
    b
}

fn leaf(nsym: usize) -> impl Strategy<Value = Tree> {
    prop_oneof![
        3 => (0..nsym).prop_map(Tree::Sym),
        // Special constants trigger the neutral/absorbing-element rules.
        1 => prop_oneof![Just(0.0), Just(1.0), Just(-1.0), Just(2.0), Just(0.5)].prop_map(Tree::Const),
        1 => (-2.0..2.0f64).prop_map(Tree::Const),
    ]
}

/// Non-zero constants: the special ones the neutral-element rules look for, and others of
/// either sign.
fn nonzero_const() -> impl Strategy<Value = f64> {
    prop_oneof![Just(1.0), Just(-1.0), Just(2.0), Just(0.5), Just(-2.0), 0.5..2.0f64, -2.0..-0.5f64,]
}

/// Non-zero trees (see the module docs) over the general trees `inner`: at most two levels of
/// negation, scaling, products, reciprocals, quotients and powers `−3..=3` above `t² + c`,
/// `√(t² + 1)`, `1/(t² + 1/2)` and non-zero constants.
fn nonzero(inner: BoxedStrategy<Tree>) -> BoxedStrategy<Tree> {
    let b = Box::new;
    let leaf = prop_oneof![
        inner.clone().prop_map(move |t| Tree::Sqrt(b(t))),
        inner.clone().prop_map(move |t| Tree::Recip(b(t))),
        (inner, 0.5..2.0f64)
            .prop_map(move |(t, c)| Tree::Add(b(Tree::Powi(b(t), 2)), b(Tree::Const(c)))),
        nonzero_const().prop_map(Tree::Const),
    ];
    leaf.prop_recursive(2, 6, 2, move |nz| {
        prop_oneof![
            nz.clone().prop_map(move |t| Tree::Neg(b(t))),
            (nonzero_const(), nz.clone())
                .prop_map(move |(c, t)| Tree::Mul(b(Tree::Const(c)), b(t))),
            (nz.clone(), nz.clone()).prop_map(move |(x, y)| Tree::Mul(b(x), b(y))),
            nz.clone().prop_map(move |t| Tree::RecipNz(b(t))),
            (nz.clone(), -3..=3i32).prop_map(move |(t, n)| Tree::PowNz(b(t), n)),
            (nz.clone(), nz.clone()).prop_map(move |(x, y)| Tree::DivNz(b(x), b(y))),
            // a · (1/a)
            nz.prop_map(move |t| Tree::DivNz(b(t.clone()), b(t))),
        ]
    })
    .boxed()
}

/// Templates, one or more per simplification rule whose shape a uniform recursion rarely draws.
/// `p`, `q` and `r` are distinct symbols, the *plain* operands (not a sum, negation, constant or
/// scaled term) the sign-absorbing rules look for; `t` is any tree, `z` a non-zero one.
fn templates(nsym: usize, t: BoxedStrategy<Tree>, z: BoxedStrategy<Tree>) -> BoxedStrategy<Tree> {
    use Tree::*;
    let b = Box::new;
    // Three distinct symbols (the third equals the first when there are only two).
    let pqr = move || {
        (0..nsym, 1..nsym)
            .prop_map(move |(i, d)| (Sym(i), Sym((i + d) % nsym), Sym((i + nsym - 1) % nsym)))
    };
    let t = || t.clone();
    let z = || z.clone();
    let c = || nonzero_const().prop_map(Const);
    let all: Vec<BoxedStrategy<Tree>> = vec![
        // 0 + p, p + 0, 1·p, p·0, −1·p; atan2, sin and cos of constants
        pqr().prop_map(move |(x, _, _)| Add(b(Const(0.0)), b(x))).boxed(),
        pqr().prop_map(move |(x, _, _)| Add(b(x), b(Const(0.0)))).boxed(),
        pqr().prop_map(move |(x, _, _)| Mul(b(Const(1.0)), b(x))).boxed(),
        pqr().prop_map(move |(x, _, _)| Mul(b(x), b(Const(0.0)))).boxed(),
        pqr().prop_map(move |(x, _, _)| Mul(b(Const(-1.0)), b(x))).boxed(),
        (c(), c()).prop_map(move |(y, x)| AtanRight(b(y), b(x))).boxed(),
        c().prop_map(move |x| Sin(b(x))).boxed(),
        c().prop_map(move |x| Cos(b(x))).boxed(),
        // sin p · p: the second operand has the smaller id
        pqr().prop_map(move |(x, _, _)| Mul(b(Sin(b(x.clone()))), b(x))).boxed(),
        // (−p)·t, t·(−p), −(−p)
        (pqr(), t()).prop_map(move |((x, _, _), y)| Mul(b(Neg(b(x))), b(y))).boxed(),
        (t(), pqr()).prop_map(move |(y, (x, _, _))| Mul(b(y), b(Neg(b(x))))).boxed(),
        pqr().prop_map(move |(x, _, _)| Neg(b(Neg(b(x))))).boxed(),
        // (−p)ⁿ, odd and even; (−z)⁻ⁿ
        (pqr(), 2..=5i32).prop_map(move |((x, _, _), n)| Powi(b(Neg(b(x))), n)).boxed(),
        (z(), -3..=-1i32).prop_map(move |(x, n)| PowNz(b(Neg(b(x))), n)).boxed(),
        // −(c·p), −(p − q), −(−p − q), −(−p + q·r), −((p − q)·sin r), −(r·(p − q))
        (c(), pqr()).prop_map(move |(k, (x, _, _))| Neg(b(Mul(b(k), b(x))))).boxed(),
        pqr().prop_map(move |(x, y, _)| Neg(b(Sub(b(x), b(y))))).boxed(),
        pqr().prop_map(move |(x, y, _)| Neg(b(Sub(b(Neg(b(x))), b(y))))).boxed(),
        pqr().prop_map(move |(x, y, w)| Neg(b(Add(b(Neg(b(x))), b(Mul(b(y), b(w))))))).boxed(),
        pqr().prop_map(move |(x, y, w)| Neg(b(Mul(b(Sub(b(x), b(y))), b(Sin(b(w))))))).boxed(),
        pqr().prop_map(move |(x, y, w)| Neg(b(Mul(b(w), b(Sub(b(x), b(y))))))).boxed(),
        // Differences whose negation is not a free flip, so it must stay a negation (the
        // normal-form property checks it): −(c − p), −(c·p − q), −((p + q) − r), −(−p + c),
        // −(−p + c·q), −(−p + (q + r)).
        (c(), pqr()).prop_map(move |(k, (x, _, _))| Neg(b(Sub(b(k), b(x))))).boxed(),
        (c(), pqr()).prop_map(move |(k, (x, y, _))| Neg(b(Sub(b(Mul(b(k), b(x))), b(y))))).boxed(),
        pqr().prop_map(move |(x, y, w)| Neg(b(Sub(b(Add(b(x), b(y))), b(w))))).boxed(),
        (c(), pqr()).prop_map(move |(k, (x, _, _))| Neg(b(Add(b(Neg(b(x))), b(k))))).boxed(),
        (c(), pqr())
            .prop_map(move |(k, (x, y, _))| Neg(b(Add(b(Neg(b(x))), b(Mul(b(k), b(y)))))))
            .boxed(),
        pqr().prop_map(move |(x, y, w)| Neg(b(Add(b(Neg(b(x))), b(Add(b(y), b(w))))))).boxed(),
        // c₁·p + c₂·p, c₁·(c₂·p)
        (c(), c(), pqr())
            .prop_map(move |(k1, k2, (x, _, _))| {
                Add(b(Mul(b(k1), b(x.clone()))), b(Mul(b(k2), b(x))))
            })
            .boxed(),
        (c(), c(), pqr())
            .prop_map(move |(k1, k2, (x, _, _))| Mul(b(k1), b(Mul(b(k2), b(x)))))
            .boxed(),
        // pᵐ·pᵐ⁺¹, p·pⁿ, z³·(1/z), zⁿ·z⁻ⁿ, (tᵐ)ⁿ, (√t)ⁿ for even and odd n
        (pqr(), 2..=3i32)
            .prop_map(move |((x, _, _), m)| Mul(b(Powi(b(x.clone()), m)), b(Powi(b(x), m + 1))))
            .boxed(),
        (pqr(), 2..=4i32)
            .prop_map(move |((x, _, _), n)| Mul(b(x.clone()), b(Powi(b(x), n))))
            .boxed(),
        z().prop_map(move |x| DivNz(b(PowNz(b(x.clone()), 3)), b(x))).boxed(),
        (z(), 1..=3i32)
            .prop_map(move |(x, n)| Mul(b(PowNz(b(x.clone()), n)), b(PowNz(b(x), -n))))
            .boxed(),
        (t(), 2..=3i32, 2..=3i32).prop_map(move |(x, m, n)| Powi(b(Powi(b(x), m)), n)).boxed(),
        (t(), 2..=5i32).prop_map(move |(x, n)| Powi(b(Sqrt(b(x))), n)).boxed(),
        // 1/zⁿ, 1/(−z), 1/(c·z), 1/(1/z)
        (z(), 2..=3i32).prop_map(move |(x, n)| RecipNz(b(PowNz(b(x), n)))).boxed(),
        z().prop_map(move |x| RecipNz(b(Neg(b(x))))).boxed(),
        (c(), z()).prop_map(move |(k, x)| RecipNz(b(Mul(b(k), b(x))))).boxed(),
        z().prop_map(move |x| RecipNz(b(RecipNz(b(x))))).boxed(),
    ];
    proptest::strategy::Union::new(all).boxed()
}

/// Trees of depth ≤ 4 with at most about 24 nodes. A quarter of the binary nodes use one operand
/// twice (`t + t`, `t − t`, `t · t`, ...), which exercises like terms and powers; reciprocals,
/// quotients and negative powers of non-zero trees reach the reciprocal rules; templates reach
/// the sign rules that need a particular shape.
fn tree(nsym: usize) -> impl Strategy<Value = Tree> {
    leaf(nsym).prop_recursive(4, 24, 2, move |inner| {
        let pair = prop_oneof![
            3 => (inner.clone(), inner.clone()),
            1 => inner.clone().prop_map(|a| (a.clone(), a)),
        ];
        let nz = nonzero(inner.clone());
        let b = Box::new;
        let templates = templates(nsym, inner.clone(), nz.clone());
        let basic = prop_oneof![
            pair.clone().prop_map(move |(x, y)| Tree::Add(b(x), b(y))),
            pair.clone().prop_map(move |(x, y)| Tree::Sub(b(x), b(y))),
            pair.clone().prop_map(move |(x, y)| Tree::Mul(b(x), b(y))),
            pair.clone().prop_map(move |(x, y)| Tree::Div(b(x), b(y))),
            pair.clone().prop_map(move |(x, y)| Tree::AtanRight(b(x), b(y))),
            pair.prop_map(move |(x, y)| Tree::AtanUp(b(x), b(y))),
            inner.clone().prop_map(move |x| Tree::Neg(b(x))),
            inner.clone().prop_map(move |x| Tree::Recip(b(x))),
            inner.clone().prop_map(move |x| Tree::Sqrt(b(x))),
            (inner.clone(), 2..=4i32).prop_map(move |(x, n)| Tree::Powi(b(x), n)),
            (inner.clone(), 1..=2i32).prop_map(move |(x, n)| Tree::NegPowi(b(x), n)),
            inner.clone().prop_map(move |x| Tree::Sin(b(x))),
            inner.clone().prop_map(move |x| Tree::Cos(b(x))),
            nz.clone().prop_map(move |x| Tree::RecipNz(b(x))),
            (inner.clone(), nz.clone()).prop_map(move |(x, y)| Tree::DivNz(b(x), b(y))),
            (nz, -3..=3i32).prop_map(move |(x, n)| Tree::PowNz(b(x), n)),
        ];
        prop_oneof![1 => basic, 2 => templates]
    })
}

/// Two to four trees joined by `+`, `−`, `·` or `atan2(·, ·² + 1/2)`: one case holds several
/// independent trees, so one run reaches every rule many times over.
fn forest(nsym: usize) -> impl Strategy<Value = Tree> {
    (prop::collection::vec(tree(nsym), 2..=4), prop::collection::vec(0..4u8, 3)).prop_map(
        |(trees, ops)| {
            let mut it = trees.into_iter();
            let first = it.next().expect("at least two trees");
            it.zip(ops).fold(first, |acc, (t, op)| {
                let (x, y) = (Box::new(acc), Box::new(t));
                match op {
                    0 => Tree::Add(x, y),
                    1 => Tree::Sub(x, y),
                    2 => Tree::Mul(x, y),
                    _ => Tree::AtanRight(x, y),
                }
            })
        },
    )
}

/// A forest over 2 or 3 symbols and a point in `[−1.5, 1.5]ⁿ`.
fn case() -> impl Strategy<Value = (Tree, Vec<f64>)> {
    (2usize..=3).prop_flat_map(|n| (forest(n), prop::collection::vec(-1.5..1.5f64, n)))
}

/// The instructions of `program` whose result nothing reads.
fn dead_instructions(program: &Program) -> Vec<usize> {
    let mut used = vec![false; program.instrs.len()];
    let mut mark = |o: &Operand| {
        if let Operand::Temp(t) = o {
            used[*t] = true;
        }
    };
    for i in &program.instrs {
        match i {
            Instr::Add(a, b)
            | Instr::Sub(a, b)
            | Instr::Mul(a, b)
            | Instr::Div(a, b)
            | Instr::Atan2(a, b) => {
                mark(a);
                mark(b);
            }
            Instr::Neg(a) | Instr::Recip(a) | Instr::Sqrt(a) | Instr::Sin(a) | Instr::Cos(a) => {
                mark(a)
            }
        }
    }
    for o in &program.outputs {
        mark(o);
    }
    (0..used.len()).filter(|&i| !used[i]).collect()
}

/// `(c, t)` with `a = c·t` as the engine reads coefficients: a constant is `(c, None)`,
/// `c·t` and `t·c` are `(c, t)`, `−t` is `(−c′, t′)` for `t = c′·t′`, anything else `(1, a)`.
fn coefficient(p: &ExprPool, a: ExprId) -> (f64, Option<ExprId>) {
    match p.node(a) {
        Node::Const(c) => (c.get(), None),
        Node::Neg(t) => {
            let (c, t) = coefficient(p, t);
            (-c, t)
        }
        Node::Mul(x, y) => match (p.as_const(x), p.as_const(y)) {
            (Some(c), None) => (c, Some(y)),
            (None, Some(c)) => (c, Some(x)),
            _ => (1.0, Some(a)),
        },
        _ => (1.0, Some(a)),
    }
}

/// `(base, exponent)` with `a = baseⁿ`, reading powers and reciprocals.
fn power(p: &ExprPool, a: ExprId) -> (ExprId, i32) {
    match p.node(a) {
        Node::Powi(x, n) => match p.node(x) {
            Node::Recip(y) => (y, -n),
            _ => (x, n),
        },
        Node::Recip(x) => (x, -1),
        _ => (a, 1),
    }
}

/// Whether `−a` for the sum `a` is one of the free flips of `simplify.rs`: `a = −x − b`, or
/// `a = x − b` (either operand order) with `x` plain (not a sum, negation, constant or scaled term).
fn flippable(p: &ExprPool, a: ExprId) -> bool {
    let Node::Add(x, y) = p.node(a) else { return false };
    let plain = |t: ExprId| {
        !matches!(p.node(t), Node::Neg(_) | Node::Const(_) | Node::Add(..))
            && coefficient(p, t).0 == 1.0
    };
    match (p.node(x), p.node(y)) {
        (Node::Neg(_), Node::Neg(_)) => true,
        (_, Node::Neg(_)) if plain(x) => true,
        (Node::Neg(_), _) => plain(y),
        _ => false,
    }
}

/// The first rule of `simplify.rs` whose left-hand side the node `id` still matches, if any: a
/// pool built through the constructors holds only normal forms. (`−(x·y)` with a flippable factor
/// is allowed: `−(x − b)` stores `b + (−x)` for a plain `x` of that shape, which costs nothing.)
fn normal_form_violation(p: &ExprPool, id: ExprId) -> Option<&'static str> {
    let is_const = |a: ExprId| p.as_const(a).is_some();
    let scaled = |a: ExprId| matches!(p.node(a), Node::Mul(..)) && coefficient(p, a).0 != 1.0;
    match p.node(id) {
        Node::Const(_) | Node::Sym(_) => None,
        Node::Add(a, b) => {
            let (ta, tb) = (coefficient(p, a).1, coefficient(p, b).1);
            if a >= b {
                Some("order a + b")
            } else if is_const(a) && is_const(b) {
                Some("fold +")
            } else if p.as_const(a) == Some(0.0) || p.as_const(b) == Some(0.0) {
                Some("0 + a = a")
            } else if ta.is_some() && ta == tb {
                Some("c₁·t + c₂·t = (c₁ + c₂)·t")
            } else {
                None
            }
        }
        Node::Mul(a, b) => {
            let special =
                |x: ExprId| matches!(p.as_const(x), Some(c) if c == 0.0 || c.abs() == 1.0);
            let other = if is_const(a) { b } else { a };
            if a >= b {
                Some("order a · b")
            } else if is_const(a) && is_const(b) {
                Some("fold ·")
            } else if special(a) || special(b) {
                Some("0 · a, 1 · a or −1 · a")
            } else if matches!(p.node(a), Node::Neg(_)) || matches!(p.node(b), Node::Neg(_)) {
                Some("(−a) · b = −(a · b)")
            } else if (is_const(a) || is_const(b))
                && (scaled(other) || matches!(p.node(other), Node::Neg(_)))
            {
                Some("c₁ · (c₂ · t) = (c₁c₂) · t")
            } else if !is_const(a) && !is_const(b) && power(p, a).0 == power(p, b).0 {
                Some("aᵐ · aⁿ = aᵐ⁺ⁿ")
            } else {
                None
            }
        }
        Node::Neg(a) => match p.node(a) {
            Node::Const(_) => Some("fold −"),
            Node::Neg(_) => Some("−(−a) = a"),
            Node::Add(..) if flippable(p, a) => Some("−(a − b) = b − a"),
            Node::Mul(..) if scaled(a) => Some("−(c·t) = (−c)·t"),
            _ => None,
        },
        Node::Recip(a) => match p.node(a) {
            Node::Const(_) => Some("fold 1/"),
            Node::Recip(_) => Some("1/(1/a) = a"),
            Node::Neg(_) => Some("1/(−a) = −(1/a)"),
            Node::Powi(..) => Some("1/aⁿ = (1/a)ⁿ"),
            Node::Mul(..) if scaled(a) => Some("1/(c·t) = (1/c)·(1/t)"),
            _ => None,
        },
        Node::Powi(a, n) => match p.node(a) {
            _ if n < 2 => Some("a⁰, a¹ or a⁻ⁿ"),
            Node::Const(_) => Some("fold aⁿ"),
            Node::Powi(..) => Some("(aᵐ)ⁿ = aᵐⁿ"),
            Node::Neg(_) => Some("(−a)ⁿ = ±aⁿ"),
            Node::Sqrt(_) if n % 2 == 0 => Some("(√a)²ᵏ = aᵏ"),
            _ => None,
        },
        Node::Sqrt(a) | Node::Sin(a) | Node::Cos(a) if is_const(a) => Some("fold √, sin or cos"),
        Node::Atan2(y, x) if is_const(y) && is_const(x) => Some("fold atan2"),
        _ => None,
    }
}

/// A fresh pool with `n` symbols.
fn pool(n: usize) -> (ExprPool, Vec<ExprId>) {
    let mut p = ExprPool::new();
    let syms = (0..n).map(|i| p.symbol(format!("s{i}"))).collect();
    (p, syms)
}

/// `|a − b| ≤ 8·ε·e` (see the module docs), with `e` the larger of the two bounds.
fn close(a: f64, b: f64, e: f64) -> bool {
    (a - b).abs() <= 8.0 * EPS * e
}

proptest! {
    #![proptest_config(config())]

    /// Hash-consing: a second build adds no node and returns the same id; so does a build with
    /// every commutative operation's operands swapped.
    #[test]
    fn interning_twice_gives_the_same_id((t, x) in case()) {
        let (mut p, syms) = pool(x.len());
        let first = t.build(&mut p, &syms);
        let len = p.len();
        prop_assert_eq!(t.build(&mut p, &syms), first);
        prop_assert_eq!(p.len(), len, "the second build interned new nodes");
        prop_assert_eq!(t.commuted().build(&mut p, &syms), first, "a + b and b + a differ");
    }

    /// The pool holds only normal forms: after building a tree and its partial derivatives, no
    /// node they reach matches the left-hand side of a rule (see `normal_form_violation`).
    #[test]
    fn the_pool_holds_only_normal_forms((t, x) in case()) {
        let (mut p, syms) = pool(x.len());
        let f = t.build(&mut p, &syms);
        let mut todo = vec![f];
        for s in &syms {
            todo.push(p.diff(f, *s));
        }
        let mut seen = std::collections::HashSet::new();
        while let Some(id) = todo.pop() {
            if seen.insert(id) {
                if let Some(rule) = normal_form_violation(&p, id) {
                    prop_assert!(false, "{:?} = {:?} is not a normal form: {}", id, p.node(id), rule);
                }
                todo.extend(p.node(id).children());
            }
        }
    }

    /// Simplification keeps values: the pool's interpreter against the direct evaluation.
    #[test]
    fn simplification_preserves_values((t, x) in case()) {
        let (mut p, syms) = pool(x.len());
        let id = t.build(&mut p, &syms);
        let direct = t.eval(&x);
        let engine = p.eval(id, &x);
        let bound = pool_bound(&p, id, &x, &mut HashMap::new());
        prop_assert!(direct.v.is_finite(), "unsafe tree: {}", direct.v);
        prop_assert!(
            close(engine, direct.v, direct.e.max(bound.e)),
            "pool {engine} vs direct {} (bound {:e} ε)", direct.v, direct.e.max(bound.e)
        );
    }

    /// `diff` against central differences of the direct evaluation, per symbol.
    ///
    /// Step `h = ε^(1/3)·max(1, |x_k|)` balances the truncation error `h²|f'''|/6` against the
    /// rounding error `ε·e/h` (both about 4e-11 for a unit-scale function). Neither is known a
    /// priori for a random tree, so both are measured: the rounding part from the running bounds
    /// `e(x ± h)`, the truncation part from a second difference `D(2h)` (`D(2h) − D(h) ≈ 3·h²f'''/6`,
    /// so `|D(2h) − D(h)|` is three times the truncation error of `D(h)`, plus rounding noise).
    /// The tolerance is that estimate, doubled, plus the rounding bound of the symbolic derivative
    /// itself. On smooth cases it is about 1e-9 relative; it only widens where the function itself
    /// makes a finite difference unreliable.
    #[test]
    fn diff_matches_central_differences((t, x) in case()) {
        let (mut p, syms) = pool(x.len());
        let f = t.build(&mut p, &syms);
        for k in 0..x.len() {
            let d = p.diff(f, syms[k]);
            prop_assert_eq!(p.diff(f, syms[k]), d, "diff is not memoized");
            if !t.mentions(k) {
                prop_assert_eq!(p.as_const(d), Some(0.0), "∂f/∂s{} of a tree without s{}", k, k);
                continue;
            }
            let exact = p.eval(d, &x);
            let exact_err = pool_bound(&p, d, &x, &mut HashMap::new()).e;
            let h = EPS.cbrt() * x[k].abs().max(1.0);
            let at = |xk: f64| {
                let mut y = x.clone();
                y[k] = xk;
                t.eval(&y)
            };
            // Divide by the step actually taken: `x ± h` round, `(x + h) − (x − h)` is exact.
            let central = |h: f64| {
                let (xp, xm) = (x[k] + h, x[k] - h);
                let (fp, fm) = (at(xp), at(xm));
                let d = (fp.v - fm.v) / (xp - xm);
                (d, EPS * ((fp.e + fm.e) / (xp - xm) + 2.0 * d.abs()))
            };
            let (d1, r1) = central(h);
            let (d2, r2) = central(2.0 * h);
            // The estimate holds only where the difference resolves the function: its truncation
            // error then shrinks like h² (D(2h) − D(h) ≈ 4·(D(h) − D(h/2))) or both sit at the
            // rounding floor. A random tree can oscillate faster than any step can follow
            // (`cos(g⁶)` with g ≈ 12 turns by tens of radians across 2h); there the finite
            // difference, not `diff`, is what cannot be checked, and the case is set aside.
            let (d0, r0) = central(0.5 * h);
            let (coarse, fine) = ((d2 - d1).abs(), (d1 - d0).abs());
            let floor = 4.0 * (r0 + r1 + r2);
            let resolved = (coarse <= floor && fine <= floor)
                || (fine > 0.0 && (2.0..=8.0).contains(&(coarse / fine)));
            prop_assume!(resolved, "central differences do not resolve ∂f/∂s{}", k);
            let tol = 2.0 * ((d2 - d1).abs() + r1 + r2) + 8.0 * EPS * exact_err;
            prop_assert!(
                (exact - d1).abs() <= tol,
                "∂f/∂s{}: diff {} vs central {} (tolerance {:e}, relative {:e})",
                k, exact, d1, tol, tol / exact.abs()
            );
        }
    }

    /// The count that sign sinking weighs candidates by is the lowering's own.
    #[test]
    fn op_count_is_what_lowering_emits((t, x) in case()) {
        let (mut p, syms) = pool(x.len());
        let id = t.build(&mut p, &syms);
        prop_assert_eq!(op_count(&p, &[id]), lower(&p, &[id]).counts().total());
    }

    /// Sign sinking never costs an operation and keeps every value.
    #[test]
    fn sinking_signs_keeps_values_and_adds_no_operation((t, x) in case()) {
        let (mut p, syms) = pool(x.len());
        let id = t.build(&mut p, &syms);
        let before = lower(&p, &[id]);
        let sunk = sink_signs(&mut p, &[id]);
        let after = lower(&p, &sunk);
        prop_assert!(after.counts().total() <= before.counts().total());
        let (b, a) = (before.run(&x)[0], after.run(&x)[0]);
        // Negation and a constant's sign are exact: equal values (`==` leaves the sign of a zero
        // out, which the rewrite may change), not merely close ones.
        prop_assert!(a == b || (a.is_nan() && b.is_nan()), "{} against {}", a, b);
    }

    /// Lowering keeps values: `Program::run` of `f` and its partial derivatives against
    /// `ExprPool::eval` of the same nodes.
    #[test]
    fn lowering_preserves_values((t, x) in case()) {
        let (mut p, syms) = pool(x.len());
        let f = t.build(&mut p, &syms);
        let mut outputs = vec![f];
        for s in &syms {
            outputs.push(p.diff(f, *s));
        }
        let program = lower(&p, &outputs);
        let run = program.run(&x);
        prop_assert_eq!(run.len(), outputs.len());
        let mut memo = HashMap::new();
        for (k, (id, got)) in outputs.iter().zip(&run).enumerate() {
            let name = if k == 0 { "f".to_string() } else { format!("∂f/∂s{}", k - 1) };
            let want = p.eval(*id, &x);
            let e = pool_bound(&p, *id, &x, &mut memo).e;
            prop_assert!(close(*got, want, e), "{}: program {} vs pool {} (bound {:e} ε)", name, got, want, e);
        }
        // The program reads only the pool's symbols and has no dead instruction.
        prop_assert!(program.symbols.iter().all(|s| s.index() < x.len()));
        prop_assert_eq!(dead_instructions(&program), Vec::<usize>::new());
    }
}

/// The generator reaches every rule of `simplify.rs`: over one run's worth of cases (256, or
/// `PROPTEST_CASES`), building each tree fires every rule counter at least once. Prints the
/// counts (`--nocapture`); the rarest rules fire dozens of times per run, so a miss is not
/// chance.
#[test]
fn the_generator_reaches_every_rule() {
    let cases = config().cases;
    let mut runner = proptest::test_runner::TestRunner::new(config());
    let strategy = case();
    ExprPool::reset_rule_hits();
    for _ in 0..cases {
        let (t, x) = strategy.new_tree(&mut runner).expect("a case").current();
        let (mut p, syms) = pool(x.len());
        t.build(&mut p, &syms);
    }
    let hits = ExprPool::rule_hits();
    let mut sorted = hits.clone();
    sorted.sort_by_key(|h| h.2);
    for (name, formula, n) in &sorted {
        eprintln!("{n:>7}  {name} ({formula})");
    }
    let missing: Vec<_> = hits.iter().filter(|h| h.2 == 0).map(|h| h.0).collect();
    assert!(missing.is_empty(), "rules no case reached in {cases} cases: {missing:?}");
}
