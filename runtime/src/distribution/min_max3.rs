//! The exact L∞-optimal distribution for the 3-D task space of the pose task (docs/model.md §9),
//! with the degenerate (coplanar-row) case reduced to the 2-D closed form of [`super::min_max`].

use nalgebra::{SMatrix, SVector};

use super::min_max::{abs_max, min_max2, PARALLEL_ULPS};
use crate::__private::c;
use crate::Real;

type V3<T> = [T; 3];

#[inline(always)]
fn row<T: Real, const N: usize>(j: &SMatrix<T, N, 3>, k: usize) -> V3<T> {
    [j[(k, 0)], j[(k, 1)], j[(k, 2)]]
}

#[inline(always)]
fn dot<T: Real>(a: V3<T>, b: V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn cross<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// `a × b` with every component accurate to a few ulps of itself (not of `|a| |b|`): each
/// `x_1 y_2 − x_2 y_1` from exact products (Dekker's `TwoProduct` with Veltkamp's split, plain
/// arithmetic, so the same on every lane type). The plain formula loses the direction of the
/// cross product of nearly parallel rows (a relative `ε / sin θ`), which would leave a residual
/// of that size in `Jᵀτ = W` when such a pair is the optimal vertex (docs/model.md §9).
#[inline(always)]
pub(super) fn cross_accurate<T: Real>(a: V3<T>, b: V3<T>) -> V3<T> {
    let det = |x1: T, y2: T, x2: T, y1: T| {
        let (p, e) = two_product(x1, y2);
        let (q, f) = two_product(x2, y1);
        (p - q) + (e - f)
    };
    [det(a[1], b[2], a[2], b[1]), det(a[2], b[0], a[0], b[2]), det(a[0], b[1], a[1], b[0])]
}

/// `a · b = p + e` exactly (barring overflow): Dekker's product.
#[inline(always)]
fn two_product<T: Real>(a: T, b: T) -> (T, T) {
    let split = |v: T| {
        let t = c::<T>(134_217_729.0) * v; // 2^27 + 1
        let h = t - (t - v);
        (h, v - h)
    };
    let p = a * b;
    let ((ah, al), (bh, bl)) = (split(a), split(b));
    (p, al * bl - (((p - ah * bh) - al * bh) - ah * bl))
}

#[inline(always)]
fn pick<T: Real>(a: V3<T>, cond: T::SimdBool, b: V3<T>) -> V3<T> {
    [a[0].select(cond, b[0]), a[1].select(cond, b[1]), a[2].select(cond, b[2])]
}

/// The optimal dual vertex, selected lane by lane: `z*`, the unoriented normal
/// `y = J_i* × J_j*`, the two rows of `S* = {i*, j*}` and their indices (as `T`, for lane masks).
#[derive(Copy, Clone)]
pub(super) struct Dual<T> {
    /// `z* = |W · y| / Σ_k |J_k · y|`.
    pub(super) z: T,
    y: V3<T>,
    ji: V3<T>,
    jj: V3<T>,
    i: T,
    j: T,
}

/// `max_{i<j} |det[J_i; J_j; W]| / Σ_k |det[J_i; J_j; J_k]|` and its arg-max (ties: the first
/// pair in lexicographic order), with `det[J_i; J_j; v] = v · (J_i × J_j)`.
///
/// A pair whose rows are parallel to rounding (`|J_i × J_j| ≤ 1024 ε |J_i| |J_j|`) is not a
/// vertex: its computed `J_i × J_j` is rounding noise in a random direction, so it never wins
/// (in exact arithmetic its ratio is `0/0`). The vertex it stands for is also spanned by `J_i`
/// and a third row, where the parallel row is coplanar and freed. The sum keeps the terms
/// `k ∈ {i, j}` (zero up to rounding): then every `y`, even a noisy one, has a ratio of at most
/// `z*` by weak duality (`y · W = Σ τ*_k J_k · y ≤ z* Σ |J_k · y|`).
#[inline(always)]
pub(super) fn select_dual<T: Real, const N: usize>(
    j: &SMatrix<T, N, 3>,
    w: &SVector<T, 3>,
) -> Dual<T> {
    select_duals(j, w).0
}

/// The best dual vertex as [`select_dual`], and the runner-up (the largest ratio among the other
/// pairs; `z = −1` and zero rows if there is none), each with its accurate normal and ratio.
#[inline(always)]
fn select_duals<T: Real, const N: usize>(
    j: &SMatrix<T, N, 3>,
    w: &SVector<T, 3>,
) -> (Dual<T>, Dual<T>) {
    let zero = [T::zero(); 3];
    let mut d = Dual { z: -T::one(), y: zero, ji: zero, jj: zero, i: T::zero(), j: T::zero() };
    let mut second = d;
    let wv = [w[0], w[1], w[2]];
    let tol = c::<T>(PARALLEL_ULPS) * T::simd_default_epsilon();
    let pick_dual = |a: Dual<T>, cond: T::SimdBool, b: Dual<T>| Dual {
        z: a.z.select(cond, b.z),
        y: pick(a.y, cond, b.y),
        ji: pick(a.ji, cond, b.ji),
        jj: pick(a.jj, cond, b.jj),
        i: a.i.select(cond, b.i),
        j: a.j.select(cond, b.j),
    };
    for a in 0..N {
        let ja = row(j, a);
        for b in a + 1..N {
            let jb = row(j, b);
            let y = cross(ja, jb);
            let mut den = T::zero();
            for k in 0..N {
                den += dot(row(j, k), y).simd_abs();
            }
            let q = dot(wv, y).simd_abs() / den;
            let vertex = dot(y, y).simd_gt(tol * tol * dot(ja, ja) * dot(jb, jb));
            // Strictly greater: a tie keeps the earlier pair; a NaN ratio never wins.
            let better = q.simd_gt(d.z) & vertex;
            let runner_up = !better & q.simd_gt(second.z) & vertex;
            let here = Dual { z: q, y, ji: ja, jj: jb, i: c::<T>(a as f64), j: c::<T>(b as f64) };
            // The old best becomes the runner-up where a pair beats it.
            second = pick_dual(d, better, pick_dual(here, runner_up, second));
            d = pick_dual(here, better, d);
        }
    }
    // The selected vertices once more with accurate normals, so that z*, y* and the forced
    // torques agree to rounding even for a nearly parallel pair.
    let accurate = |mut d: Dual<T>| {
        d.y = cross_accurate(d.ji, d.jj);
        let mut den = T::zero();
        for k in 0..N {
            den += dot(row(j, k), d.y).simd_abs();
        }
        d.z = dot(wv, d.y).simd_abs() / den;
        d
    };
    (accurate(d), accurate(second))
}

/// [`min_max`](super::kernel::min_max) for `M = 3`; the algorithm and its degenerate case are documented
/// there. Straight-line: the free set `P` (the rows of `S*` and every row coplanar with them) is
/// a lane mask, and the 2-D solve on the projections runs for every input, with the rows outside
/// `P` zeroed (which [`min_max2`] ignores).
///
/// As in [`min_max2`], the torques are built from the best dual vertex and from the runner-up
/// (with the best's `z*`), and the candidate with the smaller `max|τ|` is kept: the two differ
/// only where the runner-up ties `z*` to rounding, where rounding may have picked the vertex
/// whose torques overshoot.
pub(super) fn min_max3<T: Real, const N: usize>(
    j: &SMatrix<T, N, 3>,
    w: &SVector<T, 3>,
) -> SVector<T, N> {
    let (d, mut second) = select_duals(j, w);
    second.z = d.z;
    let a = primal3(j, w, &d);
    let b = primal3(j, w, &second);
    let take_b = abs_max(&b).simd_lt(abs_max(&a));
    SVector::<T, N>::from_fn(|k, _| b[k].select(take_b, a[k]))
}

/// The torques of the 3-D closed form for the dual vertex `d` (see [`min_max`](super::kernel::min_max)).
#[inline(always)]
fn primal3<T: Real, const N: usize>(
    j: &SMatrix<T, N, 3>,
    w: &SVector<T, 3>,
    d: &Dual<T>,
) -> SVector<T, N> {
    let one = T::one();
    let tol = c::<T>(PARALLEL_ULPS) * T::simd_default_epsilon();
    let wv = [w[0], w[1], w[2]];
    // Orient y* so that y* · W ≥ 0.
    let side = one.simd_copysign(dot(wv, d.y));
    let (nii, ny) = (dot(d.ji, d.ji), dot(d.y, d.y));
    let in_s: [T::SimdBool; N] = core::array::from_fn(|k| {
        let k = c::<T>(k as f64);
        k.simd_eq(d.i) | k.simd_eq(d.j)
    });
    // Forced rows: τ_k = z* sign(J_k · y*) unless J_k · y* is rounding noise, that is unless the
    // sine of J_k's angle to the plane Π is at most 1024 ε. (Measured against |y*| |J_k|, not
    // |J_i*| |J_j*| |J_k|: y* is accurate, and a row off Π by more than that sine is not
    // freed, since freeing it leaves τ_k J_k · ŷ* in the residual.)
    let mut forced = SVector::<T, N>::zeros();
    let mut free = in_s;
    let mut r = wv;
    for k in 0..N {
        let jk = row(j, k);
        let g = dot(jk, d.y);
        let coplanar = (g * g).simd_le(tol * tol * ny * dot(jk, jk));
        free[k] = in_s[k] | coplanar;
        let tau = T::zero().select(free[k], d.z * side * one.simd_copysign(g));
        forced[k] = tau;
        for e in 0..3 {
            r[e] -= tau * jk[e];
        }
    }
    // The plane Π = y*⊥ in the orthonormal basis e1 = J_i*/|J_i*|, e2 = y* × J_i*/(|y*||J_i*|).
    let s1 = one / nii.simd_sqrt();
    let s2 = one / (ny * nii).simd_sqrt();
    let e1 = [d.ji[0] * s1, d.ji[1] * s1, d.ji[2] * s1];
    let e2 = {
        let v = cross(d.y, d.ji);
        [v[0] * s2, v[1] * s2, v[2] * s2]
    };
    let p = SMatrix::<T, N, 2>::from_fn(|k, col| {
        let e = if col == 0 { e1 } else { e2 };
        dot(row(j, k), e).select(free[k], T::zero())
    });
    let rp = SVector::<T, 2>::new(dot(r, e1), dot(r, e2));
    let t = min_max2(&p, &rp);
    let mut tau = SVector::<T, N>::from_fn(|k, _| t[k].select(free[k], forced[k]));
    // Re-solve S* from Jᵀτ = W with the other entries fixed: one refinement step on its rows,
    // δ_i J_i* + δ_j J_j* = res (zero in exact arithmetic; it takes the rounding of the
    // projection out of the residual). In the basis (e1, e2) of Π the system is triangular,
    // J_i* = |J_i*| e1 and J_j* · e2 = |y*| / |J_i*| (y* = J_i* × J_j*), both accurate however
    // nearly parallel the two rows are, unlike their 2×2 normal equations.
    let mut res = wv;
    for k in 0..N {
        let jk = row(j, k);
        for e in 0..3 {
            res[e] -= tau[k] * jk[e];
        }
    }
    let norm_i = nii.simd_sqrt();
    let jj_e2 = ny.simd_sqrt() / norm_i;
    let dj = dot(res, e2) / jj_e2;
    let di = (dot(res, e1) - dj * dot(d.jj, e1)) / norm_i;
    for k in 0..N {
        let kk = c::<T>(k as f64);
        let delta = di.select(kk.simd_eq(d.i), dj.select(kk.simd_eq(d.j), T::zero()));
        tau[k] += delta;
    }
    tau
}
