//! The exact L∞-optimal distribution (docs/model.md §5, §9): the torques with the smallest
//! `max_i |τ_i|`. This file holds the public entry points and the closed form of the 2-D task
//! space; [`super::min_max3`] holds the 3-D one, which reduces its degenerate case to this one.

use nalgebra::{Const, SMatrix, SVector};

use super::min_max3;
use super::task::{poison, retype};
use crate::__private::c;
use crate::task::TaskDim;
use crate::Real;

/// Two rows count as parallel when the sine of the angle between them is at most
/// `PARALLEL_ULPS · ε` of the scalar type (about `2.3e-13` for `f64`, `1.2e-4` for `f32`).
///
/// Below that the sign of `J_j · y*` is rounding noise; above it the sign is reliable and the
/// plain saturation rule is exact. Freeing a row that is only nearly parallel costs a residual of
/// at most `2 z* Σ |J_j · ŷ*|` in `Jᵀτ = F`, which this bound keeps at rounding level.
pub(super) const PARALLEL_ULPS: f64 = 1024.0;

#[inline(always)]
fn cross<T: Real>(ax: T, ay: T, bx: T, by: T) -> T {
    ax * by - ay * bx
}

/// The optimal value `z* = min { max_i |τ_i| : Jᵀτ = F }` alone, in the unit of `τ` (N·mm).
///
/// `M = 2`: `z* = max_i |J_i × F| / Σ_j |J_i × J_j|`. `M = 3`:
/// `z* = max_{i<j} |det[J_i; J_j; W]| / Σ_k |det[J_i; J_j; J_k]|`. Branch-free; see
/// [`min_max`]. NaN when any entry of `J` or `F` is NaN or infinite.
///
/// # Example
/// ```
/// use kinegen::distribution::kernel::{max_abs, min_max, min_max_value};
/// use kinegen::nalgebra::{Matrix4x3, Vector3};
///
/// let j = Matrix4x3::<f64>::new(1.0, 0.0, 2.0, 0.0, 1.0, -1.0, 1.0, 1.0, 0.5, -1.0, 2.0, 3.0);
/// let w = Vector3::new(1.0, 2.0, 10.0);
/// assert!((min_max_value(&j, &w) - max_abs(&min_max(&j, &w))).abs() < 1e-12);
/// ```
pub fn min_max_value<T: Real, const N: usize, const M: usize>(
    j: &SMatrix<T, N, M>,
    f: &SVector<T, M>,
) -> T
where
    Const<M>: TaskDim,
{
    let z = if M == 2 {
        select_dual::<T, N>(&retype(j), &retype(f)).0
    } else {
        min_max3::select_dual::<T, N>(&retype(j), &retype(f)).z
    };
    // The running arg-max skips NaN ratios: without this an all-NaN J would give −1.
    z + poison(j) + poison(f)
}

/// `(z*, J_i*)`: the optimal value and the row `i*` that attains the maximum in
/// `max_i |J_i × F| / Σ_j |J_i × J_j|` (ties: the lowest index), selected without a branch.
#[inline(always)]
fn select_dual<T: Real, const N: usize>(j: &SMatrix<T, N, 2>, f: &SVector<T, 2>) -> (T, T, T) {
    select_duals(j, f).0
}

/// The best dual vertex `(z*, J_i*)` as [`select_dual`], and the runner-up `(z₂, J_i₂)` (the
/// largest ratio among the other rows; `(−1, 0, 0)` if there is none).
#[inline(always)]
fn select_duals<T: Real, const N: usize>(
    j: &SMatrix<T, N, 2>,
    f: &SVector<T, 2>,
) -> ((T, T, T), (T, T, T)) {
    let mut best = (-T::one(), T::zero(), T::zero());
    let mut second = best;
    for i in 0..N {
        let (x, y) = (j[(i, 0)], j[(i, 1)]);
        let mut den = T::zero();
        for k in 0..N {
            den += cross(x, y, j[(k, 0)], j[(k, 1)]).simd_abs();
        }
        let q = cross(x, y, f[0], f[1]).simd_abs() / den;
        // Strictly greater: a tie keeps the earlier row; a NaN ratio never wins.
        let better = q.simd_gt(best.0);
        let runner_up = !better & q.simd_gt(second.0);
        // The old best becomes the runner-up where a row beats it.
        second = (
            best.0.select(better, q.select(runner_up, second.0)),
            best.1.select(better, x.select(runner_up, second.1)),
            best.2.select(better, y.select(runner_up, second.2)),
        );
        best = (q.select(better, best.0), x.select(better, best.1), y.select(better, best.2));
    }
    (best, second)
}

/// The exact min-max torques: `τ* = argmin max_i |τ_i|` subject to `Jᵀτ = F`, the quantity the
/// paper's Eq. (17) compares methods by (its Table I), here optimised exactly instead of
/// approached by a heuristic. One function for the point task (`M = 2`, `F` in N, `J` in 1/mm)
/// and the pose task (`M = 3`, `F = W = (F_x, F_y, M_z)` in N, N, N·mm with the moment about the
/// moving point `C`, `J` in [1/mm, 1/mm, 1]); `τ` in N·mm.
///
/// It is the linear programme `min z s.t. Jᵀτ = F, −z ≤ τ_i ≤ z`, whose dual is
/// `max yᵀF s.t. Σ_i |J_i · y| ≤ 1`: so `z* = max_y yᵀF / Σ_i |J_i · y|`, attained at a vertex
/// `y*` of the dual polytope, where `M − 1` rows of `J` are orthogonal to `y*`. For every optimum
/// `τ`, complementary slackness gives `τ_k = z* · sign(J_k · y*)` wherever `J_k · y* ≠ 0`.
///
/// # The 2-D task space (docs/model.md §5), any `N ≥ 2`
/// ```text
/// z*  = max_i |J_i × F| / Σ_j |J_i × J_j|        (× the 2-D cross product of rows of J)
/// y*  = sign(J_i* × F) · perp(J_i*)              (i* the arg-max: the optimal dual vertex)
/// τ_j = z* · sign(J_j · y*)     for j ≠ i*       (N − 1 actuators saturated at ±z*)
/// τ_i* from Jᵀτ = F:  τ_i* = J_i* · (F − Σ_{j≠i*} τ_j J_j) / |J_i*|²
/// ```
/// `max_i |τ_i| = z*` and `Jᵀτ = F`. For `N = 2` it is the unique solution `J⁻ᵀF`; for
/// `F = 0` it is `0`.
///
/// When another row `J_j` is parallel to `J_i*` (so `J_j · y* = 0`) complementary slackness does
/// not fix `τ_j`, and the sign above is rounding noise: the plain rule can then return a
/// `|τ_i*|` above `z*`. Here every row parallel to `J_i*` (the sine of the
/// angle between them at most `1024 ε`; `i*` itself is one) is freed. The others are forced:
/// `τ_j = z* sign(J_j · y*)` holds for every optimum. The freed rows `P` then only have to
/// balance the rest `R = F − Σ_{j∉P} τ_j J_j`, which is parallel to `J_i*`; with
/// `c_j = J_j · J_i*` they take the equal-magnitude split
/// ```text
/// τ_j = sign(c_j) · (R · J_i*) / Σ_{k∈P} |c_k|      for j ∈ P
/// ```
/// which satisfies `Σ_P τ_j c_j = R · J_i*`, and `|τ_j| ≤ z*` because some optimum exists (its
/// freed entries have `|τ_j| ≤ z*` and the same weighted sum). So the result is a valid optimum
/// (the one that spreads the load evenly over the parallel actuators), never NaN for a finite,
/// full-rank input, and when `P = {i*}` the formula is exactly the `τ_i*` above.
///
/// # The 3-D task space (docs/model.md §9), any `N ≥ 3`
/// The dual vertices are `y ∝ J_i × J_j` (the 3-D cross product) for the pairs `i < j`, so
/// ```text
/// z*  = max_{i<j} |det[J_i; J_j; W]| / Σ_k |det[J_i; J_j; J_k]|     (pair S* = {i*, j*})
/// y*  = sign(W · (J_i* × J_j*)) · (J_i* × J_j*)                      (so that y* · W ≥ 0)
/// τ_k = z* · sign(J_k · y*)     for k ∉ S*                          (N − 2 saturated at ±z*)
/// τ_S* from Jᵀτ = W:  [J_i* J_j*] τ_S* = W − Σ_{k∉S*} τ_k J_k
/// ```
/// The degenerate case is another row coplanar with `S*` (`J_k · y* = 0`,
/// `|J_k · y*| ≤ 1024 ε |y*| |J_k|`, the sine of its angle to the plane at most `1024 ε`). Then
/// the sign of `J_k · y*` is noise and the plain rule returns an infeasible `|τ_S*| > z*` in a large share of such cases
/// (docs/model.md §9; the tests construct coplanar cases, parallel rows included). Instead
/// every coplanar row joins `S*` in the free set `P`; the forced rows are exact as above, and
/// what is left, `R = W − Σ_{k∉P} τ_k J_k`, lies in the plane `Π = y*⊥`. The freed rows solve the
/// same problem one dimension lower: with the orthonormal basis `e_1 = J_i*/|J_i*|`,
/// `e_2 = y* × J_i* / (|y*| |J_i*|)` of `Π`, the 2-D closed form above on the projections
/// `(J_k · e_1, J_k · e_2)`, `k ∈ P`, and the load `(R · e_1, R · e_2)` (its own parallel-row case
/// included). Its optimum is at most `z*` (the freed entries of any 3-D optimum are feasible for
/// it), so the result has `max|τ| = z*`. Finally `τ_S*` is re-solved from `Jᵀτ = W` with the
/// other entries fixed, as one refinement step `J_S* δ_S* = W − Jᵀτ` solved in the basis
/// `(e_1, e_2)` (where it is triangular), which takes the rounding of the projection out of the
/// residual. The normal `y*` of the selected pair is evaluated once more with exact products, so
/// that `z*`, the forced signs and the residual stay at rounding level even when `J_i*` and
/// `J_j*` are nearly parallel (the plain cross product loses a relative `ε / sin θ` there). A pair of rows parallel to
/// rounding (`|J_i × J_j| ≤ 1024 ε |J_i| |J_j|`) is never selected: its cross product is noise;
/// the vertex it stands for is found through a third row, with the parallel row freed.
/// Without a coplanar row `P = S*`, the 2-D problem has two independent rows and one solution, and
/// the two paths agree; the code always takes the general one, so there is no branch.
///
/// In both dimensions the optimum is then not unique: compare `max|τ|` and feasibility, not `τ`.
///
/// # Ties between dual vertices
/// Where two dual vertices tie (a load on the boundary of the set that `max|τ| ≤ z*` can hold,
/// where two of its faces meet) rounding decides which one the arg-max picks, and with nearly
/// parallel rows the torques built from the other could be the better ones: those from the
/// picked vertex overshoot `z*` by the rounding divided by the sine of the rows' angle. So the
/// torques are built from the best and from the runner-up vertex, and the ones with the
/// smaller `max|τ|` are kept (a lane-wise select; it roughly doubles the cost of building them).
/// For `N = M` every optimum is the unique `J⁻ᵀF`.
///
/// Branch-free (`simd_gt`/`select`/`copysign`; the arg-max is a running selection, the free set a
/// lane mask), allocation-free and generic over `T: Real`, so it runs lane by lane on SIMD types.
/// Cost: `O(N²)` for `M = 2`, `O(N³)` for `M = 3` (`N(N − 1)/2` pairs, `N` determinants each).
///
/// # Panics
/// Never. At a singular pose (rank-deficient `Jᵀ`) the result is non-finite, and a NaN or
/// infinite entry of `J` or `F` makes every entry NaN (lane by lane); use
/// [`distribute`](super::distribute) for a typed error.
///
/// # Example
/// ```
/// use kinegen::distribution::kernel::{max_abs, min_max, min_norm};
/// use kinegen::nalgebra::{Matrix3x2, Matrix4x3, Vector2, Vector3};
///
/// let j = Matrix3x2::<f64>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0);
/// let f = Vector2::new(1.0, 2.0);
/// let tau = min_max(&j, &f);
/// assert!((j.transpose() * tau - f).norm() < 1e-12);
/// assert!(max_abs(&tau) <= max_abs(&min_norm(&j, &f)));
/// assert!((max_abs(&tau) - 1.0).abs() < 1e-12); // τ = (0, 1, 1)
///
/// // The pose task, degenerate: rows 0, 1 and 3 lie in the plane orthogonal to the optimal
/// // dual y* = (0, 0, 1). τ_2 = 1 is forced; rows 0, 1, 3 share (0.8, 0.1), not uniquely.
/// let j = Matrix4x3::<f64>::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0);
/// let w = Vector3::new(0.8, 0.1, 1.0);
/// let tau = min_max(&j, &w);
/// assert!((j.transpose() * tau - w).norm() < 1e-12);
/// assert!((max_abs(&tau) - 1.0).abs() < 1e-12 && (tau[2] - 1.0).abs() < 1e-12);
/// ```
pub fn min_max<T: Real, const N: usize, const M: usize>(
    j: &SMatrix<T, N, M>,
    f: &SVector<T, M>,
) -> SVector<T, N>
where
    Const<M>: TaskDim,
{
    let tau = if M == 2 {
        min_max2::<T, N>(&retype(j), &retype(f))
    } else {
        min_max3::min_max3::<T, N>(&retype(j), &retype(f))
    };
    // NaN in, NaN out (docs/model.md §4): the arg-max and the lane masks skip NaN comparisons,
    // which would otherwise turn an unreachable pose into finite torques.
    tau.add_scalar(poison(j) + poison(f))
}

/// The 2-D closed form of [`min_max`] (docs/model.md §5), also the lower-dimensional solve of the
/// 3-D degenerate case. Rows of zeros are ignored (their ratio is `0/0`, they add nothing to the
/// sums), and their own entries of the result are meaningless.
///
/// The torques are built from the best dual vertex and, as well, from the runner-up with the
/// same `z*`, and the candidate with the smaller `max|τ|` is kept (lane by lane). The two differ
/// only where the runner-up's ratio ties `z*` to rounding: at a load on the boundary where two
/// edges of the capability zonotope meet, and with nearly parallel rows, where the vertex that
/// rounding picks can be the wrong one and the torques built from it overshoot `z*` by the
/// rounding divided by the sine of the rows' angle (a relative `1e-7` seen in the tests).
#[inline(always)]
pub(super) fn min_max2<T: Real, const N: usize>(
    j: &SMatrix<T, N, 2>,
    f: &SVector<T, 2>,
) -> SVector<T, N> {
    let ((z, sx, sy), (_, sx2, sy2)) = select_duals(j, f);
    let a = primal2(j, f, z, sx, sy);
    let b = primal2(j, f, z, sx2, sy2);
    let (ua, ub) = (abs_max(&a), abs_max(&b));
    // Strictly smaller: without a tie (or with NaN) the best vertex's torques stand.
    let take_b = ub.simd_lt(ua);
    SVector::<T, N>::from_fn(|k, _| b[k].select(take_b, a[k]))
}

/// `max_i |τ_i|` without the NaN poisoning of [`max_abs`](super::kernel::max_abs) (a NaN entry makes it
/// NaN through the comparison of [`min_max2`], which then keeps the other candidate).
#[inline(always)]
pub(super) fn abs_max<T: Real, const N: usize>(tau: &SVector<T, N>) -> T {
    let mut m = T::zero();
    for i in 0..N {
        m = m.simd_max(tau[i].simd_abs());
    }
    m + super::task::poison(tau)
}

/// The torques of the 2-D closed form for the dual vertex `y* ∝ perp(s)` with value `z`: the
/// rows not parallel to `s` saturated at `±z`, the parallel ones (`s` itself among them) sharing
/// the rest (see [`min_max`]).
#[inline(always)]
fn primal2<T: Real, const N: usize>(
    j: &SMatrix<T, N, 2>,
    f: &SVector<T, 2>,
    z: T,
    sx: T,
    sy: T,
) -> SVector<T, N> {
    let one = T::one();
    let sine = c::<T>(PARALLEL_ULPS) * T::simd_default_epsilon();
    let sel2 = sx * sx + sy * sy;
    // perp(J_i*) · J_k = J_i* × J_k, and whether row k is parallel to J_i* (i* itself is).
    let g: [T; N] = core::array::from_fn(|k| cross(sx, sy, j[(k, 0)], j[(k, 1)]));
    let free: [T::SimdBool; N] = core::array::from_fn(|k| {
        let (x, y) = (j[(k, 0)], j[(k, 1)]);
        (g[k] * g[k]).simd_le(sine * sine * sel2 * (x * x + y * y))
    });
    // sign(J_i* × F): the orientation of y* = sign · perp(J_i*).
    let side = one.simd_copysign(cross(sx, sy, f[0], f[1]));
    let mut saturated = SVector::<T, N>::zeros();
    let (mut rx, mut ry) = (f[0], f[1]);
    let mut spread = T::zero();
    for k in 0..N {
        let (x, y) = (j[(k, 0)], j[(k, 1)]);
        let tau = T::zero().select(free[k], z * side * one.simd_copysign(g[k]));
        saturated[k] = tau;
        rx -= tau * x;
        ry -= tau * y;
        spread += (sx * x + sy * y).simd_abs().select(free[k], T::zero());
    }
    let share = (rx * sx + ry * sy) / spread;
    SVector::<T, N>::from_fn(|k, _| {
        let ck = sx * j[(k, 0)] + sy * j[(k, 1)];
        (share * one.simd_copysign(ck)).select(free[k], saturated[k])
    })
}
