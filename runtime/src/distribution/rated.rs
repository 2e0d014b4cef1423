//! Actuator ratings (docs/model.md §11): the rated min-max distribution and the exact wrench
//! capability's inradius, both branch-free and generic over [`Real`] so that maps of them run on
//! SIMD lanes.

use nalgebra::{Const, SMatrix, SVector};

use super::min_max::min_max;
use super::min_max3::cross_accurate;
use super::task::poison;
use crate::__private::c;
use crate::task::TaskDim;
use crate::Real;

/// Torques together with how hard they drive the actuators.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Rated<T, const N: usize> {
    /// The actuator torques `τ` (N·mm).
    pub tau: SVector<T, N>,
    /// The utilisation `u = max_i |τ_i| / τmax_i` (dimensionless): at most 1 when every
    /// actuator is within its rating, above 1 when one is overloaded.
    pub utilisation: T,
}

impl<T: Real, const N: usize> Rated<T, N> {
    /// The load margin `1 / u`: the factor by which the load may grow (same direction) before
    /// an actuator saturates, for the optimum of [`rated_min_max`]; below 1 the load is already
    /// too large for the ratings. Infinite for a zero load.
    pub fn margin(&self) -> T {
        T::one() / self.utilisation
    }
}

/// `u(τ) = max_i |τ_i| / τmax_i`: the utilisation of torques `tau` under ratings `tau_max`
/// (both N·mm). NaN for a NaN entry; branch-free.
pub fn utilisation<T: Real, const N: usize>(tau: &SVector<T, N>, tau_max: &SVector<T, N>) -> T {
    let mut u = T::zero();
    for i in 0..N {
        u = u.simd_max(tau[i].simd_abs() / tau_max[i]);
    }
    u + poison(tau) + poison(tau_max)
}

/// The rated min-max distribution: among the torques with `Jᵀτ = W`, the ones with the smallest
/// utilisation `u = max_i |τ_i| / τmax_i`, for either task (the units of
/// [`min_max`](super::kernel::min_max); ratings `tau_max` in N·mm, each `> 0`).
///
/// With `τ = diag(τmax) τ′` the problem is the exact min-max of `τ′` on the scaled rows
/// `τmax_i J_i` (docs/model.md §11), so the optimum `u*` is exact and closed-form, and the
/// result inherits every property of [`min_max`](super::kernel::min_max): branch-free,
/// allocation-free, generic over [`Real`], a valid optimum in the degenerate (parallel or
/// coplanar rows) case, NaN in NaN out. The optimum is returned also when `u* > 1`: the margin
/// `1/u* < 1` then says by how much the load must shrink; it is not an error. With equal
/// ratings it is the plain min-max.
///
/// # Example
/// ```
/// use kinegen::distribution::kernel::{min_max, rated_min_max};
/// use kinegen::nalgebra::{Matrix3x2, Vector2, Vector3};
///
/// let j = Matrix3x2::<f64>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0);
/// let f = Vector2::new(1.0, 2.0);
/// // Actuator 2 is twice as strong as the others: it takes a larger share.
/// let rated = rated_min_max(&j, &f, &Vector3::new(1.0, 1.0, 2.0));
/// assert!((j.transpose() * rated.tau - f).norm() < 1e-12);
/// // τ = (−1/3, 2/3, 4/3): every actuator at two thirds of its rating.
/// assert!((rated.utilisation - 2.0 / 3.0).abs() < 1e-12);
/// assert!((rated.tau[2] - 4.0 / 3.0).abs() < 1e-12);
/// assert!((rated.margin() - 1.5).abs() < 1e-12);
/// ```
pub fn rated_min_max<T: Real, const N: usize, const M: usize>(
    j: &SMatrix<T, N, M>,
    w: &SVector<T, M>,
    tau_max: &SVector<T, N>,
) -> Rated<T, N>
where
    Const<M>: TaskDim,
{
    let scaled = SMatrix::<T, N, M>::from_fn(|i, k| j[(i, k)] * tau_max[i]);
    let unit = min_max(&scaled, w);
    let mut u = T::zero();
    for i in 0..N {
        u = u.simd_max(unit[i].simd_abs());
    }
    let bad = poison(&unit) + poison(tau_max);
    Rated { tau: unit.component_mul(tau_max).add_scalar(bad), utilisation: u + bad }
}

/// `ρ(x)`, the inradius of the point task's wrench capability
/// `Z = {Jᵀτ : |τ_i| ≤ τmax_i}` (N): the largest force the rated actuators hold in **every**
/// direction (docs/model.md §11),
/// ```text
/// ρ = min_{|v|=1} Σ_i τmax_i |J_i · v| = min_j Σ_{i≠j} τmax_i |J_i × J_j| / |J_j|
/// ```
/// (the minimum over the edge normals `perp(J_j)` of the zonotope `Z`). A force `F` can be held
/// within the ratings iff `F ∈ Z`; every `|F| ≤ ρ` can. `1/ρ` is the worst case over load
/// directions of the rated min-max utilisation per newton.
///
/// Branch-free and allocation-free, generic over [`Real`] (`O(N²)`); rows of zeros are skipped.
/// NaN for a NaN or infinite entry.
///
/// # Example
/// ```
/// use kinegen::distribution::kernel::{rated_min_max, wrench_inradius};
/// use kinegen::nalgebra::{Matrix3x2, Vector2, Vector3};
///
/// let j = Matrix3x2::<f64>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0);
/// let tau_max = Vector3::repeat(1.0);
/// let rho = wrench_inradius(&j, &tau_max);
/// // In the weakest direction, a force of magnitude ρ uses the actuators fully.
/// let v = Vector2::new(1.0, -1.0).normalize();
/// assert!((rated_min_max(&j, &(v * rho), &tau_max).utilisation - 1.0).abs() < 1e-12);
/// ```
pub fn wrench_inradius<T: Real, const N: usize>(
    j: &SMatrix<T, N, 2>,
    tau_max: &SVector<T, N>,
) -> T {
    let mut rho = c::<T>(f64::MAX);
    for jj in 0..N {
        let (x, y) = (j[(jj, 0)], j[(jj, 1)]);
        let norm = (x * x + y * y).simd_sqrt();
        let mut support = T::zero();
        for i in 0..N {
            support += tau_max[i] * (j[(i, 0)] * y - j[(i, 1)] * x).simd_abs();
        }
        let d = support / norm;
        // A zero row has no edge (0/0): it never wins.
        rho = d.simd_min(rho).select(norm.simd_gt(T::zero()), rho);
    }
    rho + poison(j) + poison(tau_max)
}

/// The pose task's inradius about the origin of the force slice of the wrench capability at
/// the moment `mz` (N·mm, about `C`): the largest force (N) that the rated actuators hold in
/// every direction **together with** `M_z = mz`, or `0` when `mz` alone cannot be held (the
/// origin lies outside the slice; docs/model.md §11).
///
/// `Z = {Jᵀτ : |τ_i| ≤ τmax_i}` is a zonotope in `(F_x, F_y, M_z)` whose facets have the normals
/// `y = g_a × g_b` of the generator pairs `g_i = τmax_i J_i`, so
/// `Z = {W : |y·W| ≤ Σ_k |g_k · y| for every pair}`. Each pair bounds the slice by the strip
/// `|y_xy · F + y_z mz| ≤ h`, at distance `(h − |y_z mz|) / |y_xy|` from the origin. Pairs of
/// parallel generators (no facet) and facets parallel to the slice (`y_xy = 0`, a condition on
/// `mz` alone) are handled without a branch. `O(N³)`; generic over [`Real`]; NaN for a NaN
/// entry.
///
/// See [`wrench_polygon_at_moment`](super::kernel::wrench_polygon_at_moment) for the slice itself.
pub fn wrench_inradius_at_moment<T: Real, const N: usize>(
    j: &SMatrix<T, N, 3>,
    tau_max: &SVector<T, N>,
    mz: T,
) -> T {
    let zero = T::zero();
    // The generators once, not once per pair and term.
    let g: [[T; 3]; N] = core::array::from_fn(|i| {
        [j[(i, 0)] * tau_max[i], j[(i, 1)] * tau_max[i], j[(i, 2)] * tau_max[i]]
    });
    let mut rho = c::<T>(f64::MAX);
    let mut moment_ok = zero.simd_le(zero);
    for a in 0..N {
        let ga = g[a];
        for b in a + 1..N {
            let gb = g[b];
            // Accurate to a few ulps of itself: the plain cross product of nearly parallel
            // generators tilts the facet by ε / sin θ, and the slice's edges with it.
            let y = cross_accurate(ga, gb);
            let mut h = zero;
            for gk in &g {
                h += (gk[0] * y[0] + gk[1] * y[1] + gk[2] * y[2]).simd_abs();
            }
            let slack = h - (y[2] * mz).simd_abs();
            let planar = (y[0] * y[0] + y[1] * y[1]).simd_sqrt();
            // A facet parallel to the slice only says whether mz itself is holdable.
            let facet = h.simd_gt(zero);
            moment_ok = moment_ok & (slack.simd_ge(zero) | !facet);
            let d = slack / planar;
            rho = d.simd_min(rho).select(facet & planar.simd_gt(zero), rho);
        }
    }
    let rho = rho.simd_max(zero).select(moment_ok, zero);
    let bad_moment = SVector::<T, 1>::new(mz);
    rho + poison(j) + poison(tau_max) + poison(&bad_moment)
}
