//! Reciprocal sharing, a whole-program rewrite run before lowering: where a program needs both
//! `1/(x·y)` and `1/x`, the second becomes `y · 1/(x·y)`, a product instead of a division.
//!
//! Divisions (and square roots) set the cost of kinematics code; the multiplies hide behind
//! them. The rule is exact in real arithmetic and adds one rounding. It is applied only when `y`
//! was built before `1/x` (so `y` cannot depend on `1/x` and the rewrite cannot loop).

use std::collections::HashMap;

use crate::expr::{ExprId, ExprPool, Node};

/// Rewrites the sub-DAG under `outputs` and returns the new output ids (same order). Nodes are
/// only added to the pool, so other ids stay valid.
pub fn share_reciprocals(pool: &mut ExprPool, outputs: &[ExprId]) -> Vec<ExprId> {
    let Some(max) = outputs.iter().copied().max() else {
        return Vec::new();
    };
    let mut reached = vec![false; max.index() + 1];
    for o in outputs {
        reached[o.index()] = true;
    }
    for i in (0..=max.index()).rev() {
        if reached[i] {
            for c in pool.node(ExprId(i as u32)).children() {
                reached[c.index()] = true;
            }
        }
    }
    // For each factor x of a reciprocal 1/(x·y): its cofactor y.
    let mut cofactor: HashMap<ExprId, ExprId> = HashMap::new();
    for (i, &live) in reached.iter().enumerate() {
        if let (true, Node::Recip(u)) = (live, pool.node(ExprId(i as u32))) {
            if let Node::Mul(x, y) = pool.node(u) {
                cofactor.entry(x).or_insert(y);
                cofactor.entry(y).or_insert(x);
            }
        }
    }
    if cofactor.is_empty() {
        return outputs.to_vec();
    }
    let mut new: Vec<ExprId> = (0..=max.index() as u32).map(ExprId).collect();
    for i in 0..=max.index() {
        if !reached[i] {
            continue;
        }
        let id = ExprId(i as u32);
        let node = pool.node(id);
        let m = |c: ExprId| new[c.index()];
        new[i] = match node {
            Node::Recip(x) if cofactor.get(&x).is_some_and(|y| *y < id) => {
                let y = cofactor[&x];
                let xy = pool.mul(m(x), m(y));
                let r = pool.recip(xy);
                pool.mul(m(y), r)
            }
            _ if node.children().all(|c| m(c) == c) => id,
            Node::Const(_) | Node::Sym(_) => id,
            Node::Add(a, b) => pool.add(m(a), m(b)),
            Node::Mul(a, b) => pool.mul(m(a), m(b)),
            Node::Neg(a) => pool.neg(m(a)),
            Node::Recip(a) => pool.recip(m(a)),
            Node::Powi(a, n) => pool.powi(m(a), n),
            Node::Sqrt(a) => pool.sqrt(m(a)),
            Node::Atan2(y, x) => pool.atan2(m(y), m(x)),
            Node::Sin(a) => pool.sin(m(a)),
            Node::Cos(a) => pool.cos(m(a)),
        };
    }
    outputs.iter().map(|o| new[o.index()]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lower::lower;

    #[test]
    fn one_division_serves_both_reciprocals() {
        let mut p = ExprPool::new();
        let a = p.symbol("a");
        let b = p.symbol("b");
        let ab = p.mul(a, b);
        let r_ab = p.recip(ab);
        let r_a = p.recip(a);
        let s = p.add(r_ab, r_a);
        let before = lower(&p, &[("s".into(), s)]).counts().div;
        let out = share_reciprocals(&mut p, &[s]);
        let after = lower(&p, &[("s".into(), out[0])]);
        assert_eq!((before, after.counts().div), (2, 1));
        let v = [1.7, -0.3];
        assert!((p.eval(s, &v) - after.run(&v)[0]).abs() < 1e-12);
    }
}
