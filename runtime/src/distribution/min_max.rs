//! The exact L∞-optimal distribution (SPEC §5): the torques with the smallest `max_i |τ_i|`.

use nalgebra::{SMatrix, SVector};

use crate::__private::c;
use crate::Real;

/// Two rows count as parallel when the sine of the angle between them is at most
/// `PARALLEL_ULPS · ε` of the scalar type (about `2.3e-13` for `f64`, `1.2e-4` for `f32`).
///
/// Below that the sign of `J_j · y*` is rounding noise; above it the sign is reliable and the
/// plain saturation rule is exact. Freeing a row that is only nearly parallel costs a residual of
/// at most `2 z* Σ |J_j · ŷ*|` in `Jᵀτ = F`, which this bound keeps at rounding level.
const PARALLEL_ULPS: f64 = 1024.0;

#[inline(always)]
fn cross<T: Real>(ax: T, ay: T, bx: T, by: T) -> T {
    ax * by - ay * bx
}

/// The optimal value `z* = min { max_i |τ_i| : Jᵀτ = F }` alone, in the unit of `τ` (N·mm):
/// `z* = max_i |J_i × F| / Σ_j |J_i × J_j|`. Branch-free; see [`min_max`].
pub fn min_max_value<T: Real, const N: usize>(j: &SMatrix<T, N, 2>, f: &SVector<T, 2>) -> T {
    select_dual(j, f).0
}

/// `(z*, J_i*)`: the optimal value and the row `i*` that attains the maximum in
/// `max_i |J_i × F| / Σ_j |J_i × J_j|` (ties: the lowest index), selected without a branch.
#[inline(always)]
fn select_dual<T: Real, const N: usize>(j: &SMatrix<T, N, 2>, f: &SVector<T, 2>) -> (T, T, T) {
    let mut best = -T::one();
    let (mut sx, mut sy) = (T::zero(), T::zero());
    for i in 0..N {
        let (x, y) = (j[(i, 0)], j[(i, 1)]);
        let mut den = T::zero();
        for k in 0..N {
            den += cross(x, y, j[(k, 0)], j[(k, 1)]).simd_abs();
        }
        let q = cross(x, y, f[0], f[1]).simd_abs() / den;
        // Strictly greater: a tie keeps the earlier row; a NaN ratio never wins.
        let better = q.simd_gt(best);
        best = q.select(better, best);
        sx = x.select(better, sx);
        sy = y.select(better, sy);
    }
    (best, sx, sy)
}

/// The exact min-max torques: `τ* = argmin max_i |τ_i|` subject to `Jᵀτ = F`, the quantity the
/// paper's Eq. (17) compares methods by (its Table I), here optimised exactly instead of
/// approached by a heuristic.
///
/// By LP duality (SPEC §5), for the 2-D task space and any `N ≥ 2`:
/// ```text
/// z*  = max_i |J_i × F| / Σ_j |J_i × J_j|        (× the 2-D cross product of rows of J)
/// y*  = sign(J_i* × F) · perp(J_i*)              (i* the arg-max: the optimal dual vertex)
/// τ_j = z* · sign(J_j · y*)     for j ≠ i*       (N − 1 actuators saturated at ±z*)
/// τ_i* from Jᵀτ = F:  τ_i* = J_i* · (F − Σ_{j≠i*} τ_j J_j) / |J_i*|²
/// ```
/// `max_i |τ_i| = z*` and `Jᵀτ = F`. Units: `J` in 1/mm, `F` in N, `τ` in N·mm. For `N = 2` it
/// is the unique solution `J⁻ᵀF`; for `F = 0` it is `0`.
///
/// # The non-unique case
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
/// full-rank input, and when `P = {i*}` the formula is exactly the `τ_i*` above. The optimum is
/// then not unique: compare `max|τ|` and feasibility, not `τ`.
///
/// Branch-free (`simd_gt`/`select`/`copysign`; the arg-max is a running selection),
/// allocation-free and generic over `T: Real`, so it runs lane by lane on SIMD types.
///
/// # Panics
/// Never. At a singular pose (rank-deficient `Jᵀ`) the result is non-finite; use
/// [`distribute`](super::distribute) for a typed error.
///
/// # Example
/// ```
/// use kinegen::distribution::{max_abs, min_max, min_norm};
/// use kinegen::nalgebra::{Matrix3x2, Vector2};
///
/// let j = Matrix3x2::<f64>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0);
/// let f = Vector2::new(1.0, 2.0);
/// let tau = min_max(&j, &f);
/// assert!((j.transpose() * tau - f).norm() < 1e-12);
/// assert!(max_abs(&tau) <= max_abs(&min_norm(&j, &f)));
/// assert!((max_abs(&tau) - 1.0).abs() < 1e-12); // τ = (0, 1, 1)
/// ```
pub fn min_max<T: Real, const N: usize>(j: &SMatrix<T, N, 2>, f: &SVector<T, 2>) -> SVector<T, N> {
    let (z, sx, sy) = select_dual(j, f);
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
