//! The hash-consed expression DAG: [`ExprId`], [`Node`] and [`ExprPool`] (an arena plus an
//! interner).
//!
//! Invariant: a node's children always have smaller ids than the node itself, so the arena order
//! is a topological order and every pass (evaluation, differentiation, lowering) can walk ids
//! upwards without recursion limits.
//!
//! Nodes are only created through the smart constructors of `simplify.rs` (methods of
//! [`ExprPool`] such as [`ExprPool::add`]), which fold constants, drop neutral elements and put
//! the operands of commutative operations in canonical (ascending id) order, so `a + b` and
//! `b + a` are one node.

use std::collections::HashMap;
use std::fmt;

/// A node of an [`ExprPool`]: a small integer, valid only for the pool that made it.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExprId(pub(crate) u32);

impl ExprId {
    /// The position of the node in its pool's arena.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A symbol: an input of a generated function or a runtime parameter.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SymId(pub(crate) u32);

impl SymId {
    /// The position of the symbol in its pool's symbol table, also its slot in the value slice
    /// given to [`ExprPool::eval`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// An `f64` constant that can be hashed: compared by bit pattern, with `-0.0` stored as `0.0`.
#[derive(Copy, Clone, PartialEq, Eq, Hash)]
pub struct Const(u64);

impl Const {
    /// Wraps a value; `-0.0` becomes `0.0` so both intern to one node.
    pub fn new(value: f64) -> Self {
        let value = if value == 0.0 { 0.0 } else { value };
        Const(value.to_bits())
    }

    /// The wrapped value.
    pub fn get(self) -> f64 {
        f64::from_bits(self.0)
    }
}

impl fmt::Debug for Const {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.get())
    }
}

/// One operation of the DAG. Subtraction is `a + (-b)` and division is `a * recip(b)`: with a
/// single reciprocal node per denominator, derivatives of `1/b` reuse `1/b` instead of dividing
/// again, and the division count of a program is the number of distinct reciprocals.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A literal.
    Const(Const),
    /// An input or runtime parameter.
    Sym(SymId),
    /// `a + b`, with `a < b` by id.
    Add(ExprId, ExprId),
    /// `a * b`, with `a < b` by id.
    Mul(ExprId, ExprId),
    /// `-a`.
    Neg(ExprId),
    /// `1 / a`.
    Recip(ExprId),
    /// `a^n` for an integer `n ≥ 2` (negative powers are powers of `recip(a)`).
    Powi(ExprId, i32),
    /// `sqrt(a)`.
    Sqrt(ExprId),
    /// `atan2(y, x)`, the angle of the vector `(x, y)` in `(-π, π]`.
    Atan2(ExprId, ExprId),
    /// `sin(a)`.
    Sin(ExprId),
    /// `cos(a)`.
    Cos(ExprId),
}

impl Node {
    /// The children of the node, in operand order.
    pub fn children(&self) -> impl Iterator<Item = ExprId> {
        let (a, b) = match *self {
            Node::Const(_) | Node::Sym(_) => (None, None),
            Node::Add(a, b) | Node::Mul(a, b) | Node::Atan2(a, b) => (Some(a), Some(b)),
            Node::Neg(a)
            | Node::Recip(a)
            | Node::Powi(a, _)
            | Node::Sqrt(a)
            | Node::Sin(a)
            | Node::Cos(a) => (Some(a), None),
        };
        a.into_iter().chain(b)
    }

    /// The same operation on the children `f` maps them to (operand order kept; a commutative
    /// node built from it may need its operands reordered, which [`ExprPool::make`] does).
    pub fn map_children(self, mut f: impl FnMut(ExprId) -> ExprId) -> Node {
        match self {
            Node::Const(_) | Node::Sym(_) => self,
            Node::Add(a, b) => Node::Add(f(a), f(b)),
            Node::Mul(a, b) => Node::Mul(f(a), f(b)),
            Node::Atan2(y, x) => Node::Atan2(f(y), f(x)),
            Node::Neg(a) => Node::Neg(f(a)),
            Node::Recip(a) => Node::Recip(f(a)),
            Node::Powi(a, n) => Node::Powi(f(a), n),
            Node::Sqrt(a) => Node::Sqrt(f(a)),
            Node::Sin(a) => Node::Sin(f(a)),
            Node::Cos(a) => Node::Cos(f(a)),
        }
    }
}

/// The arena and interner of expression nodes, plus the symbol table.
#[derive(Default, Clone)]
pub struct ExprPool {
    nodes: Vec<Node>,
    interner: HashMap<Node, ExprId>,
    symbols: Vec<String>,
    pub(crate) diff_memo: HashMap<(ExprId, SymId), ExprId>,
}

impl ExprPool {
    /// An empty pool.
    pub fn new() -> Self {
        Self::default()
    }

    /// Declares a new symbol named `name` and returns its node. Names are for display and
    /// emission only; two calls with one name give two distinct symbols.
    pub fn symbol(&mut self, name: impl Into<String>) -> ExprId {
        let sym = SymId(self.symbols.len() as u32);
        self.symbols.push(name.into());
        self.intern(Node::Sym(sym))
    }

    /// The symbol behind a `Sym` node, if it is one.
    pub fn as_symbol(&self, id: ExprId) -> Option<SymId> {
        match self.node(id) {
            Node::Sym(s) => Some(s),
            _ => None,
        }
    }

    /// The name a symbol was declared with.
    pub fn symbol_name(&self, sym: SymId) -> &str {
        &self.symbols[sym.index()]
    }

    /// How many symbols the pool has.
    pub fn symbol_count(&self) -> usize {
        self.symbols.len()
    }

    /// How many nodes the pool has.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the pool has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind an id.
    pub fn node(&self, id: ExprId) -> Node {
        self.nodes[id.index()]
    }

    /// The value of a `Const` node.
    pub fn as_const(&self, id: ExprId) -> Option<f64> {
        match self.node(id) {
            Node::Const(c) => Some(c.get()),
            _ => None,
        }
    }

    /// Returns the id of `node`, adding it if it is new. Callers go through the constructors in
    /// `simplify.rs` (methods of [`ExprPool`] such as [`ExprPool::add`]); this is the raw hash-consing step.
    pub(crate) fn intern(&mut self, node: Node) -> ExprId {
        if let Some(&id) = self.interner.get(&node) {
            return id;
        }
        debug_assert!(node.children().all(|c| c.index() < self.nodes.len()));
        let id = ExprId(self.nodes.len() as u32);
        self.nodes.push(node);
        self.interner.insert(node, id);
        id
    }

    /// The id of `node` if the pool holds it (nothing is added).
    pub fn lookup(&self, node: Node) -> Option<ExprId> {
        self.interner.get(&node).copied()
    }

    /// How often each node up to the largest root is used by the sub-DAG under `roots` (a root
    /// counts once per appearance); 0 means unreached. `descend(id)` decides whether the walk
    /// goes below a reached node. The one traversal of the engine: differentiation, reciprocal
    /// sharing and lowering all walk through it, downwards by id (children have smaller ids), so
    /// deep graphs do not recurse.
    pub fn use_counts(&self, roots: &[ExprId], descend: impl Fn(ExprId) -> bool) -> Vec<usize> {
        let Some(max) = roots.iter().max() else {
            return Vec::new();
        };
        let mut uses = vec![0usize; max.index() + 1];
        for r in roots {
            uses[r.index()] += 1;
        }
        for i in (0..=max.index()).rev() {
            let id = ExprId(i as u32);
            if uses[i] > 0 && descend(id) {
                for c in self.node(id).children() {
                    uses[c.index()] += 1;
                }
            }
        }
        uses
    }

    /// The sub-DAG under `roots` copied into a fresh pool of its own, with the roots' ids there
    /// (in order), in the manner of egg's `extract`: every reached node is re-interned in id
    /// order, so the copy holds exactly the nodes the roots need, numbered `0..` in the order
    /// they were made. The symbol table is copied whole, so a [`SymId`] means the same symbol in
    /// both pools (and evaluation takes the same values).
    ///
    /// What runs on the copy (rewrites, lowering) depends only on these nodes and their order:
    /// not on nodes built for other roots, nor on what other rewrites added to `self`. Children
    /// keep smaller ids than their parents and commutative operands their ascending order, since
    /// the renumbering is monotone; no node is simplified again, so the copy computes the same
    /// values operation for operation.
    pub fn extract(&self, roots: &[ExprId]) -> (ExprPool, Vec<ExprId>) {
        let reached = self.use_counts(roots, |_| true);
        let mut copy = ExprPool { symbols: self.symbols.clone(), ..ExprPool::default() };
        let mut new = vec![ExprId(u32::MAX); reached.len()];
        for (i, &uses) in reached.iter().enumerate() {
            if uses > 0 {
                let node = self.nodes[i].map_children(|c| new[c.index()]);
                new[i] = copy.intern(node);
            }
        }
        let roots = roots.iter().map(|r| new[r.index()]).collect();
        (copy, roots)
    }

    /// Evaluates every node up to and including `max` for the given symbol values (indexed by
    /// [`SymId::index`]). The reference interpreter: plain `f64`, one pass in id order.
    ///
    /// # Panics
    /// If `values` is shorter than the number of symbols.
    pub fn eval_all(&self, max: ExprId, values: &[f64]) -> Vec<f64> {
        assert!(values.len() >= self.symbols.len(), "one value per symbol");
        let mut out: Vec<f64> = Vec::with_capacity(max.index() + 1);
        for node in &self.nodes[..=max.index()] {
            let v = |id: ExprId| out[id.index()];
            let value = match *node {
                Node::Const(c) => c.get(),
                Node::Sym(s) => values[s.index()],
                Node::Add(a, b) => v(a) + v(b),
                Node::Mul(a, b) => v(a) * v(b),
                Node::Neg(a) => -v(a),
                Node::Recip(a) => 1.0 / v(a),
                Node::Powi(a, n) => v(a).powi(n),
                Node::Sqrt(a) => v(a).sqrt(),
                Node::Atan2(y, x) => v(y).atan2(v(x)),
                Node::Sin(a) => v(a).sin(),
                Node::Cos(a) => v(a).cos(),
            };
            out.push(value);
        }
        out
    }

    /// Evaluates one node; see [`ExprPool::eval_all`].
    pub fn eval(&self, id: ExprId, values: &[f64]) -> f64 {
        self.eval_all(id, values)[id.index()]
    }
}

impl fmt::Debug for ExprPool {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ExprPool")
            .field("nodes", &self.nodes.len())
            .field("symbols", &self.symbols)
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extract_copies_exactly_the_reached_nodes_in_order() {
        let mut p = ExprPool::new();
        let [x, y, z] = ["x", "y", "z"].map(|s| p.symbol(s));
        let unrelated = p.mul(y, z);
        let xy = p.add(x, y);
        let _also_unrelated = p.sqrt(unrelated);
        let root = p.recip(xy);
        let square = p.powi(xy, 2);
        let (copy, roots) = p.extract(&[square, root]);
        // x, y, x + y, 1/(x + y), (x + y)²: nothing else, numbered in the order they were made.
        assert_eq!(copy.len(), 5);
        assert_eq!(roots, [ExprId(4), ExprId(3)]);
        assert_eq!(copy.node(ExprId(2)), Node::Add(ExprId(0), ExprId(1)));
        assert_eq!(copy.node(roots[1]), Node::Recip(ExprId(2)));
        // The symbol table whole: a symbol means the same one in both pools.
        assert_eq!(copy.symbol_count(), 3);
        assert_eq!(copy.as_symbol(ExprId(1)), p.as_symbol(y));
        let v = [0.7, -2.5, 9.0];
        for (new, old) in roots.iter().zip([square, root]) {
            assert_eq!(copy.eval(*new, &v).to_bits(), p.eval(old, &v).to_bits());
        }
        // The copy interns as the original: rebuilding a node finds it.
        let mut copy = copy;
        let (cx, cy) = (ExprId(0), ExprId(1));
        assert_eq!(copy.add(cy, cx), ExprId(2));
    }
}
