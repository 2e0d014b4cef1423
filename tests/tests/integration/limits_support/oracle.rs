//! Linear-programming oracles for the ratings and preload API, written from the definitions and
//! sharing nothing with the runtime: the equilibrium set `{τ : Jᵀτ = W}` is parametrised by
//! pivoting on the best-conditioned `M×M` block of `J` (not by the runtime's QR null space), and
//! every programme is solved by enumerating the vertices of its polyhedron. The problems have at
//! most four unknowns and sixteen rows, so enumeration is cheap and obviously correct: each
//! polyhedron here is pointed (its rows span the space of unknowns), so a bounded optimum sits
//! on a vertex, and a vertex is a feasible solution of `n` linearly independent active rows.

// Dense elimination on tiny fixed arrays reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

use kinegen::nalgebra::{SMatrix, SVector};

/// Most unknowns of any programme here (the null-space coordinates plus one).
pub const MAXV: usize = 4;

/// A point of the unknowns; entries past the programme's dimension are zero.
pub type Point = [f64; MAXV];

/// Solves the leading `n×n` system `a x = b` in place by Gaussian elimination with partial
/// pivoting, leaving `x` in `b`; `false` when a pivot is at rounding level of the largest
/// entry (the rows do not determine a point).
pub fn gauss(a: &mut [[f64; MAXV]; MAXV], b: &mut Point, n: usize) -> bool {
    let mut scale = 0.0f64;
    for row in a.iter().take(n) {
        for v in row.iter().take(n) {
            scale = scale.max(v.abs());
        }
    }
    if !(scale > 0.0 && scale.is_finite()) {
        return false;
    }
    for col in 0..n {
        let mut p = col;
        for r in col + 1..n {
            if a[r][col].abs() > a[p][col].abs() {
                p = r;
            }
        }
        let pivot = a[p][col].abs();
        if pivot.is_nan() || pivot <= 1e-13 * scale {
            return false;
        }
        a.swap(p, col);
        b.swap(p, col);
        for r in col + 1..n {
            let f = a[r][col] / a[col][col];
            for c in col..n {
                a[r][c] -= f * a[col][c];
            }
            b[r] -= f * b[col];
        }
    }
    for col in (0..n).rev() {
        let mut s = b[col];
        for c in col + 1..n {
            s -= a[col][c] * b[c];
        }
        b[col] = s / a[col][col];
    }
    b.iter().take(n).all(|v| v.is_finite())
}

/// `{x ∈ ℝⁿ : g_r · x ≤ h_r for every row r}`.
#[derive(Clone, Debug)]
pub struct Polyhedron {
    pub n: usize,
    pub g: Vec<Point>,
    pub h: Vec<f64>,
    /// For a bound on one actuator's torque: `(actuator, sign, rating)`, the row bounding
    /// `sign · τ_i` from above (a rating) or from below (a preload).
    pub tag: Vec<Option<(usize, f64, bool)>>,
}

/// Whether two bounds of one actuator cannot both be active at a vertex that matters: a
/// rating from above and from below (`τ_i = u τmax_i = −u τmax_i` needs `u = 0`, or
/// `τmax_i = −τmax_i`), or a preload `s τ_i ≥ α τpre_i` with the rating on the other side
/// (`s τ_i = −u τmax_i`, so `u = 0` or `α τpre_i < 0`). Callers handle `u* = 0` themselves and
/// clamp `α` at 0, so skipping these pairs loses no optimum, and halves the enumeration.
fn exclusive(a: Option<(usize, f64, bool)>, b: Option<(usize, f64, bool)>) -> bool {
    match (a, b) {
        (Some((i, sa, ra)), Some((k, sb, rb))) if i == k => match (ra, rb) {
            (true, true) => sa != sb,
            (true, false) | (false, true) => sa == -sb,
            (false, false) => false,
        },
        _ => false,
    }
}

impl Polyhedron {
    pub fn new(n: usize) -> Self {
        assert!((1..=MAXV).contains(&n));
        Polyhedron { n, g: Vec::new(), h: Vec::new(), tag: Vec::new() }
    }

    pub fn push(&mut self, g: Point, h: f64) {
        self.g.push(g);
        self.h.push(h);
        self.tag.push(None);
    }

    /// A bound on actuator `i`: `sign · τ_i ≤ …` (`rating`) or `sign · τ_i ≥ …` (a preload).
    pub fn push_bound(&mut self, g: Point, h: f64, i: usize, sign: f64, rating: bool) {
        self.g.push(g);
        self.h.push(h);
        self.tag.push(Some((i, sign, rating)));
    }

    /// Whether `x` meets every row, to a relative `1e-10` of the row's terms (the rows here are
    /// dimensionless, torques over ratings, so their terms are of order one).
    pub fn contains(&self, x: &Point) -> bool {
        self.g.iter().zip(&self.h).all(|(g, &h)| {
            let mut lhs = 0.0;
            let mut size = h.abs();
            for k in 0..self.n {
                lhs += g[k] * x[k];
                size += (g[k] * x[k]).abs();
            }
            lhs - h <= 1e-10 * size + 1e-14
        })
    }

    /// Calls `visit` on every vertex (once per independent active subset: a degenerate vertex
    /// may come more than once). `keep(x)` is asked before the feasibility test of a candidate:
    /// a maximisation skips the test for candidates that would not improve.
    ///
    /// Depth-first over the `n`-subsets of rows in increasing order, eliminating each new row
    /// against the ones before it (so a prefix's work is shared by all its subsets) and pivoting
    /// on the new row's largest remaining entry; a row that its prefix already determines (its
    /// remainder at rounding level of its own entries) ends the branch, since every subset
    /// containing that prefix is singular. The columns are first scaled to a largest entry of
    /// 1: the unknowns have different units (torques and a ratio), and a small coefficient is
    /// small only against the others of its column.
    fn search(&self, keep: &mut dyn FnMut(&Point) -> bool, visit: &mut dyn FnMut(&Point)) {
        let mut scale = [0.0f64; MAXV];
        for g in &self.g {
            for k in 0..self.n {
                scale[k] = scale[k].max(g[k].abs());
            }
        }
        if scale[..self.n].iter().any(|&c| !(c > 0.0 && c.is_finite())) {
            return; // a column of zeros: no vertex
        }
        let mut reduced = [[0.0; MAXV + 1]; MAXV];
        let mut pivots = [0usize; MAXV];
        let mut chosen = [0usize; MAXV];
        self.descend(0, 0, &scale, &mut reduced, &mut pivots, &mut chosen, keep, visit);
    }

    #[allow(clippy::too_many_arguments)]
    fn descend(
        &self,
        depth: usize,
        from: usize,
        scale: &Point,
        reduced: &mut [[f64; MAXV + 1]; MAXV],
        pivots: &mut [usize; MAXV],
        chosen: &mut [usize; MAXV],
        keep: &mut dyn FnMut(&Point) -> bool,
        visit: &mut dyn FnMut(&Point),
    ) {
        let n = self.n;
        if depth == n {
            // Back substitution: row k has entries only in the columns pivoted at k or later.
            let mut x = [0.0; MAXV];
            for k in (0..n).rev() {
                let mut s = reduced[k][n];
                for later in k + 1..n {
                    s -= reduced[k][pivots[later]] * x[pivots[later]];
                }
                x[pivots[k]] = s / reduced[k][pivots[k]];
            }
            for k in 0..n {
                x[k] /= scale[k];
            }
            if x.iter().all(|v| v.is_finite()) && keep(&x) && self.contains(&x) {
                visit(&x);
            }
            return;
        }
        let rows = self.g.len();
        for r in from..rows + depth + 1 - n {
            if chosen[..depth].iter().any(|&q| exclusive(self.tag[q], self.tag[r])) {
                continue;
            }
            let mut row = [0.0; MAXV + 1];
            for k in 0..n {
                row[k] = self.g[r][k] / scale[k];
            }
            row[n] = self.h[r];
            let size = row[..n].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for k in 0..depth {
                let f = row[pivots[k]] / reduced[k][pivots[k]];
                if f != 0.0 {
                    for c in 0..=n {
                        row[c] -= f * reduced[k][c];
                    }
                }
            }
            let mut pc = usize::MAX;
            let mut best = 0.0;
            for c in 0..n {
                if !pivots[..depth].contains(&c) && row[c].abs() > best {
                    best = row[c].abs();
                    pc = c;
                }
            }
            if size.is_nan() || best <= 1e-12 * size {
                continue;
            }
            reduced[depth] = row;
            pivots[depth] = pc;
            chosen[depth] = r;
            self.descend(depth + 1, r + 1, scale, reduced, pivots, chosen, keep, visit);
        }
    }

    pub fn for_each_vertex(&self, mut visit: impl FnMut(&Point)) {
        self.search(&mut |_| true, &mut visit);
    }

    pub fn vertices(&self) -> Vec<Point> {
        let mut out = Vec::new();
        self.for_each_vertex(|x| out.push(*x));
        out
    }

    /// `max c · x` and a maximiser, `None` if there is no vertex (an empty polyhedron; callers
    /// only ask where the objective is bounded).
    pub fn maximise(&self, c: &Point) -> Option<(f64, Point)> {
        let n = self.n;
        let value = |x: &Point| (0..n).map(|k| c[k] * x[k]).sum::<f64>();
        let best = std::cell::Cell::new(None::<(f64, Point)>);
        self.search(&mut |x| best.get().is_none_or(|(b, _)| value(x) > b), &mut |x| {
            best.set(Some((value(x), *x)))
        });
        best.get()
    }
}

/// `{τ : Jᵀτ = W} = {a + B t}`, `t ∈ ℝᵈ` (`d = N − M`): the actuators off the pivot block are
/// the coordinates (`τ_f = t_k`), the pivot block's torques follow from `J_Pᵀ τ_P = W − J_Fᵀ t`.
#[derive(Clone, Copy, Debug)]
pub struct Affine<const N: usize> {
    pub d: usize,
    pub m: usize,
    pub pivots: [usize; 3],
    pub free: [usize; 3],
    pub a: [f64; N],
    /// `b[i][k]`: `∂τ_i / ∂t_k`.
    pub b: [[f64; 3]; N],
}

fn det(a: &[[f64; 3]; 3], m: usize) -> f64 {
    if m == 2 {
        a[0][0] * a[1][1] - a[0][1] * a[1][0]
    } else {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    }
}

impl<const N: usize> Affine<N> {
    /// The parametrisation on the `M` rows of `J` whose normalised determinant is largest;
    /// `None` if every block is singular (`Jᵀ` rank-deficient).
    pub fn new<const M: usize>(j: &SMatrix<f64, N, M>, w: &SVector<f64, M>) -> Option<Self> {
        let mut best = (0.0, [0usize; 3]);
        let mut subset = [0usize; 3];
        fn walk<const N: usize, const M: usize>(
            j: &SMatrix<f64, N, M>,
            from: usize,
            depth: usize,
            subset: &mut [usize; 3],
            best: &mut (f64, [usize; 3]),
        ) {
            if depth == M {
                let mut a = [[0.0; 3]; 3];
                for (r, &i) in subset.iter().take(M).enumerate() {
                    let norm = j.row(i).norm();
                    for c in 0..M {
                        a[r][c] = j[(i, c)] / norm;
                    }
                }
                let v = det(&a, M).abs();
                if v > best.0 {
                    *best = (v, *subset);
                }
                return;
            }
            for i in from..N {
                subset[depth] = i;
                walk(j, i + 1, depth + 1, subset, best);
            }
        }
        walk(j, 0, 0, &mut subset, &mut best);
        if best.0 <= 1e-12 {
            return None;
        }
        let pivots = best.1;
        let mut free = [0usize; 3];
        let mut d = 0;
        for i in 0..N {
            if !pivots[..M].contains(&i) {
                free[d] = i;
                d += 1;
            }
        }
        let mut aff = Affine { d, m: M, pivots, free, a: [0.0; N], b: [[0.0; 3]; N] };
        aff.a = aff.particular(j, w);
        for k in 0..d {
            // J_Pᵀ y = J_f: τ_P changes by −y per unit of τ_f.
            let f = free[k];
            let y = aff.pivot_solve(j, &SVector::<f64, M>::from_fn(|c, _| j[(f, c)]));
            for r in 0..M {
                aff.b[pivots[r]][k] = -y[r];
            }
            aff.b[f][k] = 1.0;
        }
        Some(aff)
    }

    /// `y` with `J_Pᵀ y = v`.
    fn pivot_solve<const M: usize>(&self, j: &SMatrix<f64, N, M>, v: &SVector<f64, M>) -> Point {
        let mut a = [[0.0; MAXV]; MAXV];
        let mut b = [0.0; MAXV];
        for r in 0..M {
            for c in 0..M {
                a[r][c] = j[(self.pivots[c], r)];
            }
            b[r] = v[r];
        }
        assert!(gauss(&mut a, &mut b, M), "pivot block singular");
        b
    }

    /// The torques `a(W)` with `t = 0` (linear in `W`).
    pub fn particular<const M: usize>(
        &self,
        j: &SMatrix<f64, N, M>,
        w: &SVector<f64, M>,
    ) -> [f64; N] {
        let y = self.pivot_solve(j, w);
        let mut a = [0.0; N];
        for r in 0..M {
            a[self.pivots[r]] = y[r];
        }
        a
    }

    pub fn tau(&self, t: &Point) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.a[i] + (0..self.d).map(|k| self.b[i][k] * t[k]).sum::<f64>())
    }

    /// The null vector (`d = 1`): `∂τ/∂t`.
    pub fn null_vector(&self) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.b[i][0])
    }
}

/// Ratings `τmax` and an optional preload `(s, τpre)`.
#[derive(Clone, Copy, Debug)]
pub struct Spec<const N: usize> {
    pub tau_max: SVector<f64, N>,
    pub preload: Option<(SVector<f64, N>, SVector<f64, N>)>,
}

/// `g · (t, extra)` rows for `±τ_i / τmax_i`: the coefficients on `t` and the constant.
fn torque_row<const N: usize>(
    aff: &Affine<N>,
    m: &SVector<f64, N>,
    i: usize,
    sign: f64,
) -> (Point, f64) {
    let mut g = [0.0; MAXV];
    for k in 0..aff.d {
        g[k] = sign * aff.b[i][k] / m[i];
    }
    (g, sign * aff.a[i] / m[i])
}

/// `min u` subject to `|τ_i| ≤ u τmax_i` (unknowns `(t, u)`), and optionally the preload.
fn utilisation_lp<const N: usize>(aff: &Affine<N>, spec: &Spec<N>, preload: bool) -> Polyhedron {
    let n = aff.d + 1;
    let mut p = Polyhedron::new(n);
    for i in 0..N {
        for sign in [1.0, -1.0] {
            let (mut g, c) = torque_row(aff, &spec.tau_max, i, sign);
            g[aff.d] = -1.0;
            p.push_bound(g, -c, i, sign, true);
        }
    }
    if preload {
        if let Some((s, pre)) = &spec.preload {
            for i in 0..N {
                // s_i τ_i ≥ τpre_i  ⇔  −s_i τ_i / m_i ≤ −τpre_i / m_i
                let (g, c) = torque_row(aff, &spec.tau_max, i, -s[i]);
                p.push_bound(g, -pre[i] / spec.tau_max[i] - c, i, s[i], false);
            }
        }
    }
    p
}

fn unit(k: usize) -> Point {
    let mut c = [0.0; MAXV];
    c[k] = 1.0;
    c
}

/// The rated min-max optimum `u* = min max_i |τ_i| / τmax_i` over `Jᵀτ = W`, and its torques.
pub fn rated<const N: usize>(aff: &Affine<N>, spec: &Spec<N>) -> (f64, SVector<f64, N>) {
    if aff.a.iter().all(|&v| v == 0.0) {
        return (0.0, SVector::zeros()); // no load: τ = 0 (the enumeration skips u = 0)
    }
    let lp = utilisation_lp(aff, spec, false);
    let (v, x) = lp.maximise(&unit(aff.d).map(|v| -v)).expect("the rated programme is bounded");
    (-v, aff.tau(&x))
}

/// The least utilisation under the preload, `None` if the preload alone is infeasible. Its
/// value above 1 means that the ratings cannot be met with it.
pub fn preloaded<const N: usize>(
    aff: &Affine<N>,
    spec: &Spec<N>,
) -> Option<(f64, SVector<f64, N>)> {
    let no_preload = spec.preload.is_none_or(|(_, p)| p.iter().all(|&v| v == 0.0));
    if aff.a.iter().all(|&v| v == 0.0) && no_preload {
        return Some((0.0, SVector::zeros())); // τ = 0 (the enumeration skips u = 0)
    }
    let lp = utilisation_lp(aff, spec, true);
    lp.maximise(&unit(aff.d).map(|v| -v)).map(|(v, x)| (-v, aff.tau(&x)))
}

/// `max σ ≤ 1` with `s_i τ_i − τpre_i ≥ σ τmax_i` for every `i` over `Jᵀτ = W`: positive iff
/// the preload alone (no ratings) can be met with room, negative iff it cannot be met at all.
///
/// Solved through its dual, because the primal's witnesses can be enormous (near-parallel
/// rows let the null space reach an actuator only by torques `1/δ` times the others, which no
/// `f64` vertex computes to the preload's tolerance). By Farkas, with `y_i s_i = J_i · z`
/// (the multipliers orthogonal to the null space of `Jᵀ` lie in the range of `J`),
/// `σ* = min(1, −max { φ(z) : z ∈ C, Σ_i τmax_i |J_i · z| = 1 })`, where
/// `C = {z : s_i J_i · z ≥ 0 ∀i}` and `φ(z) = Σ_i τpre_i s_i J_i · z − W · z`. `φ` is linear, so
/// its maximum over the section of the cone `C` sits on an extreme ray: for `M = 2` a
/// direction `±perp(J_i)`, for `M = 3` a direction `±J_a × J_b`; `C = {0}` (the `s_i J_i`
/// positively span) gives `σ* = 1`. 0 (ambiguous) where rounding decides the cone.
pub fn preload_margin<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    w: &SVector<f64, M>,
    spec: &Spec<N>,
) -> f64 {
    let (s, pre) = spec.preload.expect("a preload");
    let m = &spec.tau_max;
    let rowv = |i: usize| SVector::<f64, M>::from_fn(|k, _| j[(i, k)]);
    // Each ray with the rows it is orthogonal to by construction, and the size of its
    // rounding: `|J_a| |J_b|` for a cross product (whose own size can be far smaller, for
    // near-parallel rows), `|J_a|` for a perpendicular (exact).
    let mut rays: Vec<(SVector<f64, M>, [usize; 2], f64)> = Vec::new();
    for a in 0..N {
        if M == 2 {
            let z = SVector::from_fn(|k, _| if k == 0 { -j[(a, 1)] } else { j[(a, 0)] });
            rays.push((z, [a, a], rowv(a).norm()));
        } else {
            for b in a + 1..N {
                let (u, v) = (rowv(a), rowv(b));
                let z = SVector::from_fn(|k, _| {
                    let (p, q) = ((k + 1) % 3, (k + 2) % 3);
                    u[p] * v[q] - u[q] * v[p]
                });
                rays.push((z, [a, b], u.norm() * v.norm()));
            }
        }
    }
    // Twice: with the rows a hair outside the cone counted in (`band < 0`) and those a hair
    // inside counted out (`band > 0`); the hair, 1e-14 of the products' size, is some 50
    // roundings. Where the two disagree on the sign, the geometry (rows nearly parallel, the
    // cone nearly empty) decides feasibility below rounding: 0, ambiguous.
    let margin = |band: f64| {
        let mut best = f64::NEG_INFINITY;
        for (r, rows, rounding) in &rays {
            for z in [*r, -*r] {
                let size: f64 = (0..N).map(|i| m[i] * rowv(i).dot(&z).abs()).sum();
                if size.is_nan() || size <= 0.0 {
                    continue;
                }
                // The defining rows are on the cone's boundary exactly.
                let inside = (0..N).all(|i| {
                    rows.contains(&i) || s[i] * rowv(i).dot(&z) >= band * rowv(i).norm() * rounding
                });
                if inside {
                    let phi = (0..N)
                        .filter(|i| !rows.contains(i))
                        .map(|i| pre[i] * s[i] * rowv(i).dot(&z))
                        .sum::<f64>()
                        - w.dot(&z);
                    best = best.max(phi / size);
                }
            }
        }
        (-best).min(1.0)
    };
    let (lenient, strict) = (margin(-1e-14), margin(1e-14));
    if (lenient > 0.0) == (strict > 0.0) {
        lenient
    } else {
        0.0
    }
}

/// The largest `α ∈ [0, 1]` with `|τ_i| ≤ τmax_i` and `s_i τ_i ≥ α τpre_i`; 0 if there is none.
///
/// The feasible `α` form an interval unbounded below (a smaller preload is easier, `τpre ≥ 0`),
/// so the answer is `min(α_hi, 1)` of the programme with only `α ≤ 1`, or 0 if `α_hi < 0`.
/// `slack` relaxes every bound by `slack · τmax_i` (the tolerance a result may use).
pub fn preload_scale<const N: usize>(aff: &Affine<N>, spec: &Spec<N>, slack: f64) -> f64 {
    let (s, pre) = spec.preload.expect("a preload");
    let m = &spec.tau_max;
    let mut p = Polyhedron::new(aff.d + 1);
    for i in 0..N {
        for sign in [1.0, -1.0] {
            let (g, c) = torque_row(aff, m, i, sign);
            p.push_bound(g, 1.0 + slack - c, i, sign, true);
        }
        let (mut g, c) = torque_row(aff, m, i, -s[i]);
        g[aff.d] = pre[i] / m[i];
        p.push_bound(g, slack - c, i, s[i], false);
    }
    p.push(unit(aff.d), 1.0);
    p.maximise(&unit(aff.d)).map_or(0.0, |(v, _)| v.max(0.0))
}

/// The vertices (as torques) of the admissible set: ratings and, if given, the preload.
pub fn admissible_vertices<const N: usize>(
    aff: &Affine<N>,
    spec: &Spec<N>,
) -> Vec<SVector<f64, N>> {
    admissible_set(aff, spec).vertices().iter().map(|t| aff.tau(t)).collect()
}

/// The admissible set in the coordinates `t` (`d ≥ 1`).
pub fn admissible_set<const N: usize>(aff: &Affine<N>, spec: &Spec<N>) -> Polyhedron {
    let m = &spec.tau_max;
    let mut p = Polyhedron::new(aff.d);
    for i in 0..N {
        for sign in [1.0, -1.0] {
            let (g, c) = torque_row(aff, m, i, sign);
            p.push_bound(g, 1.0 - c, i, sign, true);
        }
        if let Some((s, pre)) = &spec.preload {
            let (g, c) = torque_row(aff, m, i, -s[i]);
            p.push_bound(g, -pre[i] / m[i] - c, i, s[i], false);
        }
    }
    p
}

/// The pose task's ray: the largest `r` with `(r v, mz) ∈ Z = {Jᵀτ : |τ_i| ≤ τmax_i}`, `None`
/// if no point of the line `{(r v, mz)}` is in `Z`.
pub fn ray<const N: usize>(
    j: &SMatrix<f64, N, 3>,
    tau_max: &SVector<f64, N>,
    v: [f64; 2],
    mz: f64,
) -> Option<f64> {
    let base = kinegen::nalgebra::Vector3::new(0.0, 0.0, mz);
    let aff = Affine::new(j, &base)?;
    let a1 = aff.particular(j, &kinegen::nalgebra::Vector3::new(v[0], v[1], 0.0));
    let mut p = Polyhedron::new(aff.d + 1);
    for i in 0..N {
        for sign in [1.0, -1.0] {
            let (mut g, c) = torque_row(&aff, tau_max, i, sign);
            g[aff.d] = sign * a1[i] / tau_max[i];
            p.push_bound(g, 1.0 - c, i, sign, true);
        }
    }
    p.maximise(&unit(aff.d)).map(|(r, _)| r)
}
