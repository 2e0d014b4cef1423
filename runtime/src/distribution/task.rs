//! Small helpers the solvers share.

use nalgebra::SMatrix;

use crate::Real;

/// `m` with its dimensions restated as `R2×C2`; only called where they equal `R×C` (a
/// compile-time condition: `M == 2` in the branch for the point task), so it is a plain copy the
/// optimiser removes. It lets one generic function hand a `SMatrix<T, N, M>` to the kernel of
/// its dimension.
#[inline(always)]
pub(super) fn retype<T: Real, const R: usize, const C: usize, const R2: usize, const C2: usize>(
    m: &SMatrix<T, R, C>,
) -> SMatrix<T, R2, C2> {
    SMatrix::<T, R2, C2>::from_fn(|r, k| m[(r, k)])
}

/// `Σ (v − v)` over every entry of `m`: `0` when every entry is finite, NaN as soon as one is NaN
/// or infinite (lane by lane on SIMD types). Added to a result, it makes a non-finite input
/// reach every output without a branch, and it cannot overflow (docs/model.md §4).
#[inline(always)]
#[allow(clippy::eq_op)] // `v − v` is the point: 0 for a finite `v`, NaN otherwise.
pub(super) fn poison<T: Real, const R: usize, const C: usize>(m: &SMatrix<T, R, C>) -> T {
    m.iter().fold(T::zero(), |acc, &v| acc + (v - v))
}
