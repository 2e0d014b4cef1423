//! Whole-program rewrites run before lowering, each exact in real arithmetic.
//!
//! - Reciprocal sharing: where a program needs both `1/(x·y)` and `1/x`, the second becomes
//!   `y · 1/(x·y)`, a product instead of a division. Divisions (and square roots) set the cost of
//!   kinematics code; the multiplies hide behind them. The rule adds one rounding. It is applied
//!   only when `y` was built before `1/x` (so `y` cannot depend on `1/x` and the rewrite cannot
//!   loop).
//! - Sign sinking: a negation `−(s·r)` becomes `(−s)·r` with the sign taken by a constant inside
//!   `s` (`−(x·(½D²) + y·h) = x·(−½D²) − y·h`), where that costs no operation in the whole
//!   program. Exact in floating point too (negation and a constant's sign are exact), so the
//!   values are the same bit for bit, up to the sign of a zero. What it buys is shape: the entries of `J` all become
//!   products `p·(1/w)` with no negation after them, four of one kind side by side, which the
//!   compiler's vectoriser packs into one register without shuffles (measured: without it
//!   `-C target-cpu=native` made `J` slower than the default build).
//! - Square-root decoupling (only for the methods that ask for it, see `Method::decouple`): a
//!   reciprocal of a product with a square root, `1/(x·√w)`, becomes `√w · 1/(x·w)`. Both are the
//!   same number up to a rounding, but in the second the division no longer waits for the square
//!   root: the two run side by side in the divider instead of one after the other, which shortens
//!   the body's longest dependency chain by a square root's latency at the price of one product
//!   (and where `w = 0` it gives `0·∞ = NaN` where the first gives `∞`: both are not finite).

use std::collections::HashMap;

use crate::expr::{ExprId, ExprPool, Node};
use crate::lower::op_count;

/// Rewrites the sub-DAG under `outputs` and returns the new output ids (same order). Nodes are
/// only added to the pool, so other ids stay valid.
pub fn share_reciprocals(pool: &mut ExprPool, outputs: &[ExprId]) -> Vec<ExprId> {
    let reached = pool.use_counts(outputs, |_| true);
    // For each factor x of a reciprocal 1/(x·y): its cofactor y.
    let mut cofactor: HashMap<ExprId, ExprId> = HashMap::new();
    for (i, &uses) in reached.iter().enumerate() {
        if let (true, Node::Recip(u)) = (uses > 0, pool.node(ExprId(i as u32))) {
            if let Node::Mul(x, y) = pool.node(u) {
                cofactor.entry(x).or_insert(y);
                cofactor.entry(y).or_insert(x);
            }
        }
    }
    if cofactor.is_empty() {
        return outputs.to_vec();
    }
    rebuild(pool, outputs, 0, |pool, id, new| {
        let Node::Recip(x) = pool.node(id) else { return None };
        let y = *cofactor.get(&x).filter(|y| **y < id)?;
        let (x, y) = (new[x.index()], new[y.index()]);
        let xy = pool.mul(x, y);
        let r = pool.recip(xy);
        Some(pool.mul(y, r))
    })
}

/// The outputs of the sub-DAG under `outputs` rebuilt bottom-up from node `from` on: a node is
/// `replace(pool, id, new)` where that gives one (`new[c]` is what each node below already
/// became), and otherwise itself on its children's new ids. Nodes are only added to the pool,
/// so other ids stay valid.
fn rebuild(
    pool: &mut ExprPool,
    outputs: &[ExprId],
    from: usize,
    mut replace: impl FnMut(&mut ExprPool, ExprId, &[ExprId]) -> Option<ExprId>,
) -> Vec<ExprId> {
    let reached = pool.use_counts(outputs, |_| true);
    let mut new: Vec<ExprId> = (0..reached.len() as u32).map(ExprId).collect();
    for (i, &uses) in reached.iter().enumerate().skip(from) {
        if uses == 0 {
            continue;
        }
        let id = ExprId(i as u32);
        new[i] = match replace(pool, id, &new) {
            Some(r) => r,
            None => {
                let node = pool.node(id);
                if node.children().all(|c| new[c.index()] == c) {
                    id
                } else {
                    pool.make(node.map_children(|c| new[c.index()]))
                }
            }
        };
    }
    outputs.iter().map(|o| new[o.index()]).collect()
}

/// The outputs of the sub-DAG under `outputs` with the node `at` read as `by`, which is built on
/// nodes below `at` (children have smaller ids, so nothing below `at` changes).
fn substitute(pool: &mut ExprPool, outputs: &[ExprId], at: ExprId, by: ExprId) -> Vec<ExprId> {
    rebuild(pool, outputs, at.index(), |_, id, _| (id == at).then_some(by))
}

/// Square-root decoupling (see the module doc): every reciprocal `1/(x·√w)` under `outputs`
/// becomes `√w · 1/(x·w)`. Lowering keeps that product a product (`kept_apart`), not the
/// division `√w / (x·w)`, which would wait for the square root again.
pub fn decouple_square_roots(pool: &mut ExprPool, outputs: &[ExprId]) -> Vec<ExprId> {
    rebuild(pool, outputs, 0, |pool, id, new| {
        let Node::Recip(u) = pool.node(id) else { return None };
        let Node::Mul(a, b) = pool.node(u) else { return None };
        let (x, w) = match (pool.node(a), pool.node(b)) {
            (_, Node::Sqrt(w)) => (a, w),
            (Node::Sqrt(w), _) => (b, w),
            _ => return None,
        };
        let (x, w) = (new[x.index()], new[w.index()]);
        let root = pool.sqrt(w);
        let xw = pool.mul(x, w);
        let r = pool.recip(xw);
        Some(pool.mul(root, r))
    })
}

/// Whether `root · (1/den)` is a decoupled reciprocal ([`decouple_square_roots`]): `root = √w`
/// and `den` a product with `w` as a factor. Lowering leaves such a product unfused.
pub(crate) fn kept_apart(pool: &ExprPool, root: ExprId, den: ExprId) -> bool {
    let (Node::Sqrt(w), Node::Mul(a, b)) = (pool.node(root), pool.node(den)) else { return false };
    a == w || b == w
}

/// Sign sinking (see the module doc): each negation of a product under `outputs`, in id order,
/// is replaced by the product with the sign moved inside one factor, if the lowered program then
/// has no more operations than before.
pub fn sink_signs(pool: &mut ExprPool, outputs: &[ExprId]) -> Vec<ExprId> {
    let mut outputs = outputs.to_vec();
    let mut cost = op_count(pool, &outputs);
    let reached = pool.use_counts(&outputs, |_| true);
    let negations: Vec<(ExprId, ExprId)> = (0..reached.len())
        .filter(|&i| reached[i] > 0)
        .filter_map(|i| match pool.node(ExprId(i as u32)) {
            Node::Neg(m) if matches!(pool.node(m), Node::Mul(..)) => Some((ExprId(i as u32), m)),
            _ => None,
        })
        .collect();
    for (neg, product) in negations {
        let Some(sunk) = negated(pool, product, 3) else { continue };
        if matches!(pool.node(sunk), Node::Neg(_)) {
            continue;
        }
        let candidate = substitute(pool, &outputs, neg, sunk);
        let candidate_cost = op_count(pool, &candidate);
        if candidate_cost <= cost {
            (outputs, cost) = (candidate, candidate_cost);
        }
    }
    outputs
}

/// `−e` with the sign taken inside `e` (a constant, a negation, a scaled term, a factor of a
/// product, the first term of a sum), looking at most `depth` levels down; `None` where only a
/// negation of `e` itself would do.
fn negated(pool: &mut ExprPool, e: ExprId, depth: u32) -> Option<ExprId> {
    match pool.node(e) {
        Node::Const(c) => Some(pool.constant(-c.get())),
        Node::Neg(f) => Some(f),
        Node::Mul(a, b) => {
            if let (c, Some(t)) = pool.split_coefficient(e) {
                if c != 1.0 {
                    let k = pool.constant(-c);
                    return Some(pool.mul(k, t));
                }
            }
            let depth = depth.checked_sub(1)?;
            if let Some(na) = negated(pool, a, depth) {
                return Some(pool.mul(na, b));
            }
            negated(pool, b, depth).map(|nb| pool.mul(a, nb))
        }
        Node::Add(a, b) => {
            // −(a + b) = (−a) − b, the subtraction being `(−a) + (−b)` with `−b` fused.
            let depth = depth.checked_sub(1)?;
            if let Some(na) = negated(pool, a, depth) {
                let nb = pool.neg(b);
                return Some(pool.add(na, nb));
            }
            negated(pool, b, depth).map(|nb| {
                let na = pool.neg(a);
                pool.add(na, nb)
            })
        }
        Node::Powi(a, n) if n % 2 != 0 => {
            let na = negated(pool, a, depth.checked_sub(1)?)?;
            Some(pool.powi(na, n))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::uniform;
    use crate::lower::{lower, Instr, Operand, Program};

    #[test]
    fn one_division_serves_both_reciprocals() {
        let mut p = ExprPool::new();
        let a = p.symbol("a");
        let b = p.symbol("b");
        let ab = p.mul(a, b);
        let r_ab = p.recip(ab);
        let r_a = p.recip(a);
        let s = p.add(r_ab, r_a);
        let before = lower(&p, &[s]).counts().div;
        let out = share_reciprocals(&mut p, &[s]);
        let after = lower(&p, &out);
        assert_eq!((before, after.counts().div), (2, 1));
        let v = [1.7, -0.3];
        assert!((p.eval(s, &v) - after.run(&v)[0]).abs() < 1e-12);
    }

    /// `J`'s shape: `−((x·(½d) + y·h)·w)` and `(x·h − y·(½d))·w` for symbols `x, y, d, h, w`.
    fn jacobian_like(p: &mut ExprPool) -> Vec<ExprId> {
        let [x, y, d, h, w] = ["x", "y", "d", "h", "w"].map(|s| p.symbol(s));
        let half = p.constant(0.5);
        let hd = p.mul(half, d);
        let (xhd, yh) = (p.mul(x, hd), p.mul(y, h));
        let sum = p.add(xhd, yh);
        let first = p.mul(sum, w);
        let first = p.neg(first);
        let (xh, yhd) = (p.mul(x, h), p.mul(y, hd));
        let diff = p.sub(xh, yhd);
        let second = p.mul(diff, w);
        vec![first, second]
    }

    /// Pseudo-random values in (−2, 2), away from zero's sign questions.
    fn samples(n: usize, symbols: usize) -> Vec<Vec<f64>> {
        let mut state = 0x5eed;
        (0..n).map(|_| (0..symbols).map(|_| 4.0 * uniform(&mut state) - 2.0).collect()).collect()
    }

    #[test]
    fn signs_sink_into_a_constant_bit_for_bit_and_at_no_cost() {
        let mut p = ExprPool::new();
        let outputs = jacobian_like(&mut p);
        let before = lower(&p, &outputs);
        let sunk = sink_signs(&mut p, &outputs);
        let after = lower(&p, &sunk);
        assert_eq!(before.counts().neg, 1);
        assert_eq!(after.counts().neg, 0, "{after:?}");
        assert!(after.counts().total() <= before.counts().total());
        for v in samples(200, 5) {
            let (b, a) = (before.run(&v), after.run(&v));
            assert!(b.iter().zip(&a).all(|(b, a)| b.to_bits() == a.to_bits()), "{v:?}: {b:?} {a:?}");
        }
    }

    /// Whether instruction `i` of `program` reads, directly or through others, a square root.
    fn waits_for_a_root(program: &Program, i: usize) -> bool {
        program.instrs[i].operands().any(|o| match o {
            Operand::Temp(t) => {
                matches!(program.instrs[t], Instr::Sqrt(_)) || waits_for_a_root(program, t)
            }
            _ => false,
        })
    }

    #[test]
    fn a_decoupled_division_does_not_wait_for_its_square_root() {
        // `J`'s reciprocal shape: q = 1/(d·√w), used by two products and by itself.
        let mut p = ExprPool::new();
        let [d, w, a, b] = ["d", "w", "a", "b"].map(|s| p.symbol(s));
        let root = p.sqrt(w);
        let dr = p.mul(d, root);
        let q = p.recip(dr);
        let (qa, qb) = (p.mul(q, a), p.mul(q, b));
        let outputs = [qa, qb, q];
        let before = lower(&p, &outputs);
        let decoupled = decouple_square_roots(&mut p, &outputs);
        let after = lower(&p, &decoupled);
        let division = |program: &Program| {
            let is_division = |i: &Instr| {
                matches!(i, Instr::Recip(_) | Instr::Div(..))
            };
            let divisions: Vec<usize> =
                (0..program.instrs.len()).filter(|&i| is_division(&program.instrs[i])).collect();
            assert_eq!(divisions.len(), 1, "{program:?}");
            divisions[0]
        };
        assert!(waits_for_a_root(&before, division(&before)));
        assert!(!waits_for_a_root(&after, division(&after)), "{after:?}");
        // One product more (√w · 1/(d·w)), the same square root and division.
        let (b, a) = (before.counts(), after.counts());
        assert_eq!((a.sqrt, a.div, a.mul), (b.sqrt, b.div, b.mul + 1));
        // The same values up to a rounding or two, with w > 0 and d away from 0.
        let mut state = 0xdec0;
        for _ in 0..200 {
            let v: Vec<f64> = (0..4).map(|k| if k < 2 { 0.5 + 4.0 * uniform(&mut state) } else { 4.0 * uniform(&mut state) - 2.0 }).collect();
            for (x, y) in before.run(&v).iter().zip(after.run(&v)) {
                assert!((x - y).abs() <= 4.0 * f64::EPSILON * x.abs(), "{v:?}: {x} {y}");
            }
        }
    }

    #[test]
    fn a_single_use_decoupled_reciprocal_stays_a_product() {
        // Fused into `√w / (d·w)`, the division would read the root again.
        let mut p = ExprPool::new();
        let [d, w] = ["d", "w"].map(|s| p.symbol(s));
        let root = p.sqrt(w);
        let dr = p.mul(d, root);
        let q = p.recip(dr);
        let decoupled = decouple_square_roots(&mut p, &[q]);
        let program = lower(&p, &decoupled);
        assert!(program.instrs.iter().any(|i| matches!(i, Instr::Recip(_))), "{program:?}");
        assert!(!program.instrs.iter().any(|i| matches!(i, Instr::Div(..))), "{program:?}");
    }

    #[test]
    fn a_sign_that_would_cost_an_operation_stays() {
        // −(x·(½t)) beside x·(½t) itself: the sunk form x·(−½t) would need two products of its
        // own to save one negation.
        let mut p = ExprPool::new();
        let [x, t] = ["x", "t"].map(|s| p.symbol(s));
        let half = p.constant(0.5);
        let ht = p.mul(half, t);
        let xht = p.mul(x, ht);
        let negated = p.neg(xht);
        let outputs = [negated, xht];
        assert_eq!(sink_signs(&mut p, &outputs), outputs);
        // Alone, it sinks: x·(−½t) is as many operations as −(x·(½t)).
        let alone = sink_signs(&mut p, &[negated]);
        assert_eq!(lower(&p, &alone).counts().neg, 0);
    }
}
