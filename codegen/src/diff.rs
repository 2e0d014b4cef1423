//! Symbolic differentiation. Derivatives are built with the smart constructors of
//! `simplify.rs` in the same pool, so a function and its derivatives share subexpressions
//! (a derivative of `1/b` reuses the node `1/b`, a derivative of `sqrt(a)` reuses `sqrt(a)`), and
//! results are memoized per `(node, symbol)`.

use std::collections::HashMap;

use crate::expr::{ExprId, ExprPool, Node, SymId};

impl ExprPool {
    /// `∂e/∂s` for the symbol behind `wrt`.
    ///
    /// # Panics
    /// If `wrt` is not a symbol node.
    pub fn diff(&mut self, e: ExprId, wrt: ExprId) -> ExprId {
        let sym = self.as_symbol(wrt).expect("differentiate with respect to a symbol node");
        self.diff_sym(e, sym)
    }

    /// `∂e/∂sym`. Iterative over the arena (children have smaller ids), so deep expressions do
    /// not recurse.
    pub fn diff_sym(&mut self, e: ExprId, sym: SymId) -> ExprId {
        if let Some(&d) = self.diff_memo.get(&(e, sym)) {
            return d;
        }
        // The sub-DAG below `e`, stopping at nodes already differentiated; then each node once,
        // in id order, so its children's derivatives exist.
        let memo = &self.diff_memo;
        let needed = self.use_counts(&[e], |id| !memo.contains_key(&(id, sym)));
        for (i, &uses) in needed.iter().enumerate() {
            let id = ExprId(i as u32);
            if uses > 0 && !self.diff_memo.contains_key(&(id, sym)) {
                let d = self.diff_node(id, sym);
                self.diff_memo.insert((id, sym), d);
            }
        }
        self.diff_memo[&(e, sym)]
    }

    /// One rule per node kind; the children's derivatives are already memoized.
    fn diff_node(&mut self, id: ExprId, sym: SymId) -> ExprId {
        // ∂s/∂s = 1, ∂t/∂s = 0 for another symbol t.
        let of_symbol = |p: &mut Self, s: SymId| p.constant(if s == sym { 1.0 } else { 0.0 });
        self.chain_rule(id, &|p: &Self, c: ExprId| p.diff_memo[&(c, sym)], &of_symbol)
    }

    /// The directional derivatives `Σ_i ∂e/∂s_i · v_i` of every root `e`, for the seeds
    /// `(s_i, v_i)` (a symbol and an expression each), in one forward sweep shared by all
    /// roots: one pass instead of one partial derivative per seed. Memoized for this call only.
    pub fn directional(&mut self, roots: &[ExprId], seeds: &[(SymId, ExprId)]) -> Vec<ExprId> {
        let reached = self.use_counts(roots, |_| true);
        let mut memo: HashMap<ExprId, ExprId> = HashMap::new();
        for (i, &uses) in reached.iter().enumerate() {
            if uses == 0 {
                continue;
            }
            let id = ExprId(i as u32);
            // A seeded symbol moves by its seed, any other not at all.
            let of_symbol = |p: &mut Self, s: SymId| match seeds.iter().find(|(t, _)| *t == s) {
                Some(&(_, v)) => v,
                None => p.constant(0.0),
            };
            let d = self.chain_rule(id, &|_: &Self, c: ExprId| memo[&c], &of_symbol);
            memo.insert(id, d);
        }
        roots.iter().map(|r| memo[r]).collect()
    }

    /// The derivative of node `id` from its children's derivatives `d(child)` and the
    /// derivative of a symbol `of_symbol(s)`: one rule per node kind, shared by
    /// [`ExprPool::diff_sym`] and [`ExprPool::directional`].
    fn chain_rule(
        &mut self,
        id: ExprId,
        d: &dyn Fn(&Self, ExprId) -> ExprId,
        of_symbol: &dyn Fn(&mut Self, SymId) -> ExprId,
    ) -> ExprId {
        match self.node(id) {
            // ∂c = 0
            Node::Const(_) => self.constant(0.0),
            Node::Sym(s) => of_symbol(self, s),
            // ∂(a + b) = ∂a + ∂b
            Node::Add(a, b) => {
                let (da, db) = (d(self, a), d(self, b));
                self.add(da, db)
            }
            // ∂(a·b) = ∂a·b + a·∂b
            Node::Mul(a, b) => {
                let (da, db) = (d(self, a), d(self, b));
                let l = self.mul(da, b);
                let r = self.mul(a, db);
                self.add(l, r)
            }
            // ∂(−a) = −∂a
            Node::Neg(a) => {
                let da = d(self, a);
                self.neg(da)
            }
            // ∂(1/a) = −(1/a)²·∂a, reusing the reciprocal
            Node::Recip(a) => {
                let da = d(self, a);
                let r2 = self.powi(id, 2);
                let p = self.mul(r2, da);
                self.neg(p)
            }
            // ∂(aⁿ) = n·aⁿ⁻¹·∂a
            Node::Powi(a, n) => {
                let da = d(self, a);
                let p = self.powi(a, n - 1);
                let k = self.constant(f64::from(n));
                let kp = self.mul(k, p);
                self.mul(kp, da)
            }
            // ∂√a = ∂a / (2√a), reusing √a
            Node::Sqrt(a) => {
                let da = d(self, a);
                let r = self.recip(id);
                let half = self.constant(0.5);
                let hr = self.mul(half, r);
                self.mul(hr, da)
            }
            // ∂atan2(y, x) = (x·∂y − y·∂x) / (x² + y²)
            Node::Atan2(y, x) => {
                let (dy, dx) = (d(self, y), d(self, x));
                let l = self.mul(x, dy);
                let r = self.mul(y, dx);
                let num = self.sub(l, r);
                let x2 = self.powi(x, 2);
                let y2 = self.powi(y, 2);
                let den = self.add(x2, y2);
                self.div(num, den)
            }
            // ∂sin a = cos a·∂a
            Node::Sin(a) => {
                let da = d(self, a);
                let c = self.cos(a);
                self.mul(c, da)
            }
            // ∂cos a = −sin a·∂a
            Node::Cos(a) => {
                let da = d(self, a);
                let s = self.sin(a);
                let p = self.mul(s, da);
                self.neg(p)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::expr::{ExprId, ExprPool};

    /// Central difference of `f` at `x` with step `h`.
    fn central(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
        (f(x + h) - f(x - h)) / (2.0 * h)
    }

    /// Builds `f(a)` in a fresh pool, differentiates it, and compares with a central difference.
    fn check(build: impl Fn(&mut ExprPool, crate::expr::ExprId) -> crate::expr::ExprId, x: f64) {
        let mut p = ExprPool::new();
        let a = p.symbol("a");
        let f = build(&mut p, a);
        let df = p.diff(f, a);
        let exact = p.eval(df, &[x]);
        let numeric = central(|v| p.eval(f, &[v]), x, 1e-5);
        assert!((exact - numeric).abs() <= 1e-7 * (1.0 + exact.abs()), "{exact} vs {numeric}");
    }

    #[test]
    fn rule_add_mul() {
        check(
            |p, a| {
                let a2 = p.mul(a, a);
                let three = p.constant(3.0);
                let t = p.mul(three, a);
                p.add(a2, t)
            },
            1.3,
        );
    }

    #[test]
    fn rule_recip_and_powi() {
        check(|p, a| p.powi(a, -3), 0.7);
        check(|p, a| p.recip(a), -1.9);
        check(|p, a| p.powi(a, 5), 1.1);
    }

    #[test]
    fn rule_sqrt() {
        check(|p, a| p.sqrt(a), 2.5);
    }

    #[test]
    fn rule_atan2() {
        check(
            |p, a| {
                let one = p.constant(1.5);
                let y = p.mul(a, a);
                let x = p.sub(one, a);
                p.atan2(y, x)
            },
            0.4,
        );
    }

    #[test]
    fn rule_trig() {
        check(|p, a| p.sin(a), 0.3);
        check(|p, a| p.cos(a), 2.0);
    }

    #[test]
    fn rule_other_symbol_is_zero() {
        let mut p = ExprPool::new();
        let a = p.symbol("a");
        let b = p.symbol("b");
        let f = p.mul(b, b);
        let d = p.diff(f, a);
        assert_eq!(p.as_const(d), Some(0.0));
    }

    /// Deterministic points in `±[0.3, 1.8]` (xorshift64*).
    struct Points(u64);

    impl Points {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
            let m = 0.3 + 1.5 * (2.0 * u - 1.0).abs();
            if u < 0.5 {
                -m
            } else {
                m
            }
        }
    }

    type Build = fn(&mut ExprPool, ExprId, ExprId) -> ExprId;
    /// `(∂f/∂a, ∂f/∂b)` at `(a, b)`, derived by hand.
    type Partials = fn(f64, f64) -> (f64, f64);

    /// Each rule, alone and inside the chain rule, in two symbols; against hand-derived partial
    /// derivatives at random points.
    #[test]
    fn partial_derivatives_match_hand_derived_ones() {
        let cases: Vec<(&str, Build, Partials)> = vec![
            ("a + b", |p, a, b| p.add(a, b), |_, _| (1.0, 1.0)),
            ("a · b", |p, a, b| p.mul(a, b), |a, b| (b, a)),
            (
                "−(a·b)",
                |p, a, b| {
                    let m = p.mul(a, b);
                    p.neg(m)
                },
                |a, b| (-b, -a),
            ),
            (
                "1/(a·b)",
                |p, a, b| {
                    let m = p.mul(a, b);
                    p.recip(m)
                },
                |a, b| (-1.0 / (a * a * b), -1.0 / (a * b * b)),
            ),
            (
                "a³·b",
                |p, a, b| {
                    let a3 = p.powi(a, 3);
                    p.mul(a3, b)
                },
                |a, b| (3.0 * a * a * b, a * a * a),
            ),
            (
                "(a + b)⁻²",
                |p, a, b| {
                    let s = p.add(a, b);
                    p.powi(s, -2)
                },
                |a, b| (-2.0 / (a + b).powi(3), -2.0 / (a + b).powi(3)),
            ),
            (
                "√(a² + b²)",
                |p, a, b| {
                    let (a2, b2) = (p.powi(a, 2), p.powi(b, 2));
                    let s = p.add(a2, b2);
                    p.sqrt(s)
                },
                |a, b| {
                    let r = (a * a + b * b).sqrt();
                    (a / r, b / r)
                },
            ),
            (
                "atan2(a·b, a − b)",
                |p, a, b| {
                    let y = p.mul(a, b);
                    let x = p.sub(a, b);
                    p.atan2(y, x)
                },
                |a, b| {
                    // d atan2(y, x) = (x dy − y dx)/(x² + y²)
                    let (y, x) = (a * b, a - b);
                    let r2 = x * x + y * y;
                    ((x * b - y) / r2, (x * a + y) / r2)
                },
            ),
            (
                "sin(a·b)",
                |p, a, b| {
                    let m = p.mul(a, b);
                    p.sin(m)
                },
                |a, b| ((a * b).cos() * b, (a * b).cos() * a),
            ),
            (
                "cos(a + 2b)",
                |p, a, b| {
                    let two = p.constant(2.0);
                    let tb = p.mul(two, b);
                    let s = p.add(a, tb);
                    p.cos(s)
                },
                |a, b| (-(a + 2.0 * b).sin(), -2.0 * (a + 2.0 * b).sin()),
            ),
        ];
        let mut pts = Points(0x9e37_79b9_7f4a_7c15);
        for (name, build, partials) in cases {
            for _ in 0..32 {
                let (x, y) = (pts.next(), pts.next());
                let mut p = ExprPool::new();
                let (a, b) = (p.symbol("a"), p.symbol("b"));
                let f = build(&mut p, a, b);
                let (da, db) = (p.diff(f, a), p.diff(f, b));
                let got = (p.eval(da, &[x, y]), p.eval(db, &[x, y]));
                let want = partials(x, y);
                for (g, w, s) in [(got.0, want.0, "a"), (got.1, want.1, "b")] {
                    assert!(
                        (g - w).abs() <= 1e-12 * (1.0 + w.abs()),
                        "∂({name})/∂{s} at ({x}, {y}): {g} vs {w}"
                    );
                }
            }
        }
    }

    /// Differentiating `f` touches only the nodes below it: a node outside its sub-DAG gets no
    /// derivative (which would add nodes to the pool and shift the ids, hence the operand order,
    /// of everything built later).
    #[test]
    fn diff_walks_only_the_sub_dag() {
        let mut p = ExprPool::new();
        let a = p.symbol("a");
        let b = p.symbol("b");
        let unrelated = p.sin(a);
        let ab = p.mul(a, b);
        let f = p.cos(ab);
        let before = p.len();
        let df = p.diff(f, a);
        let sym = p.as_symbol(a).unwrap();
        assert!(!p.diff_memo.contains_key(&(unrelated, sym)));
        assert!(p.diff_memo.contains_key(&(ab, sym)));
        // Memoized: asking again adds nothing.
        let len = p.len();
        assert_eq!(p.diff(f, a), df);
        assert_eq!(p.len(), len);
        assert!(len > before);
    }

    /// A chain deeper than a test thread's stack allows for recursion differentiates fine.
    #[test]
    fn deep_chains_do_not_recurse() {
        let mut p = ExprPool::new();
        let a = p.symbol("a");
        let half = p.constant(0.5);
        let mut f = a;
        for _ in 0..50_000 {
            let s = p.sin(f);
            f = p.mul(half, s);
        }
        let df = p.diff(f, a);
        // ∂/∂a of (½ sin)ⁿ(a) at a = 0 is 2⁻ⁿ, which underflows to 0 for n = 50,000.
        assert_eq!(p.eval(df, &[0.0]), 0.0);
    }

    #[test]
    fn derivative_of_recip_reuses_it() {
        let mut p = ExprPool::new();
        let a = p.symbol("a");
        let s = p.sqrt(a);
        let r = p.recip(s);
        let before = p.len();
        let _ = p.diff(r, a);
        // 1/√a appears again inside its own derivative: no second reciprocal of √a.
        assert_eq!(p.recip(s), r);
        assert!(p.len() > before);
    }
}
