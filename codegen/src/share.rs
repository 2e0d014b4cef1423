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
    // The id each reached node has after the rewrite; nodes below are rebuilt on new children.
    let mut new: Vec<ExprId> = (0..reached.len() as u32).map(ExprId).collect();
    for (i, &uses) in reached.iter().enumerate() {
        if uses == 0 {
            continue;
        }
        let id = ExprId(i as u32);
        let node = pool.node(id);
        new[i] = match node {
            Node::Recip(x) if cofactor.get(&x).is_some_and(|y| *y < id) => {
                let y = cofactor[&x];
                let (x, y) = (new[x.index()], new[y.index()]);
                let xy = pool.mul(x, y);
                let r = pool.recip(xy);
                pool.mul(y, r)
            }
            _ if node.children().all(|c| new[c.index()] == c) => id,
            _ => pool.make(node.map_children(|c| new[c.index()])),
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
        let before = lower(&p, &[s]).counts().div;
        let out = share_reciprocals(&mut p, &[s]);
        let after = lower(&p, &out);
        assert_eq!((before, after.counts().div), (2, 1));
        let v = [1.7, -0.3];
        assert!((p.eval(s, &v) - after.run(&v)[0]).abs() < 1e-12);
    }
}
