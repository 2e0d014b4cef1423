//! The task dimensions the solvers support, and the small dense kernels they share: the
//! (weighted) Gram matrix `JᵀJ` and its closed-form inverse for `M = 2` and `M = 3`.

use nalgebra::{Const, SMatrix, SVector};

use crate::Real;

mod sealed {
    pub trait Sealed {}
    impl Sealed for nalgebra::Const<2> {}
    impl Sealed for nalgebra::Const<3> {}
}

/// The task dimensions `M` that [`distribution`](super) supports: `Const<2>` (the point task,
/// `F = (F_x, F_y)` in N) and `Const<3>` (the pose task, `W = (F_x, F_y, M_z)` in N, N, N·mm
/// with the moment about the moving point `C`).
///
/// Every solver is generic over `const M: usize` with the bound `Const<M>: TaskDim`; the bound
/// holds for exactly these two dimensions (the trait is sealed), so another `M` is a type error
/// at the call site rather than a panic:
/// ```compile_fail
/// use kinegen::distribution::min_norm;
/// use kinegen::nalgebra::{SMatrix, SVector};
///
/// let j = SMatrix::<f64, 5, 4>::zeros();
/// let tau = min_norm(&j, &SVector::<f64, 4>::zeros());
/// ```
pub trait TaskDim: sealed::Sealed {}

impl TaskDim for Const<2> {}
impl TaskDim for Const<3> {}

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

/// `JᵀVJ` with `V = diag(v)` (`v = 1` gives the plain Gram matrix), built entry by entry so that
/// it is exactly symmetric.
#[inline(always)]
pub(super) fn gram<T: Real, const N: usize, const M: usize>(
    j: &SMatrix<T, N, M>,
    v: impl Fn(usize) -> T,
) -> SMatrix<T, M, M> {
    let mut g = SMatrix::<T, M, M>::zeros();
    for i in 0..N {
        let w = v(i);
        for p in 0..M {
            for q in p..M {
                g[(p, q)] += w * j[(i, p)] * j[(i, q)];
            }
        }
    }
    for p in 0..M {
        for q in 0..p {
            g[(p, q)] = g[(q, p)];
        }
    }
    g
}

/// The inverse of a symmetric `M×M` matrix in closed form (`M = 2` or `3`): the adjugate over
/// the determinant, `G⁻¹ = adj(G) / det(G)`; exactly symmetric, non-finite when `det(G) = 0`.
///
/// `M = 2`: `[[a, b], [b, d]]⁻¹ = [[d, −b], [−b, a]] / (ad − b²)`. `M = 3`: the cofactors
/// `A = df − e²`, `B = ce − bf`, `C = be − cd`, `D = af − c²`, `E = bc − ae`, `F = ad − b²` of
/// `[[a, b, c], [b, d, e], [c, e, f]]` and `det = aA + bB + cC`.
#[inline(always)]
pub(super) fn inverse_sym<T: Real, const M: usize>(g: &SMatrix<T, M, M>) -> SMatrix<T, M, M>
where
    Const<M>: TaskDim,
{
    let mut inv = SMatrix::<T, M, M>::zeros();
    if M == 2 {
        let (a, b, d) = (g[(0, 0)], g[(0, 1)], g[(1, 1)]);
        let inv_det = T::one() / (a * d - b * b);
        inv[(0, 0)] = d * inv_det;
        inv[(0, 1)] = -b * inv_det;
        inv[(1, 1)] = a * inv_det;
    } else {
        let (a, b, c, d, e, f) = (g[(0, 0)], g[(0, 1)], g[(0, 2)], g[(1, 1)], g[(1, 2)], g[(2, 2)]);
        let (ca, cb, cc) = (d * f - e * e, c * e - b * f, b * e - c * d);
        let inv_det = T::one() / (a * ca + b * cb + c * cc);
        inv[(0, 0)] = ca * inv_det;
        inv[(0, 1)] = cb * inv_det;
        inv[(0, 2)] = cc * inv_det;
        inv[(1, 1)] = (a * f - c * c) * inv_det;
        inv[(1, 2)] = (b * c - a * e) * inv_det;
        inv[(2, 2)] = (a * d - b * b) * inv_det;
    }
    for p in 0..M {
        for q in 0..p {
            inv[(p, q)] = inv[(q, p)];
        }
    }
    inv
}

/// `G⁻¹ f` for a symmetric `G` ([`inverse_sym`]). For `M = 2` this is the closed form
/// `(d f_0 − b f_1, a f_1 − b f_0) / (ad − b²)`, evaluated in that order.
#[inline(always)]
pub(super) fn solve_sym<T: Real, const M: usize>(
    g: &SMatrix<T, M, M>,
    f: &SVector<T, M>,
) -> SVector<T, M>
where
    Const<M>: TaskDim,
{
    if M == 2 {
        let (a, b, d) = (g[(0, 0)], g[(0, 1)], g[(1, 1)]);
        let inv_det = T::one() / (a * d - b * b);
        let mut x = SVector::<T, M>::zeros();
        x[0] = (d * f[0] - b * f[1]) * inv_det;
        x[1] = (a * f[1] - b * f[0]) * inv_det;
        x
    } else {
        let inv = inverse_sym(g);
        SVector::<T, M>::from_fn(|p, _| dot_row(&inv, p, f))
    }
}

/// `m_p · v`: row `p` of `m` times `v`, summed in column order starting from the first product
/// (so no `0 + …` is added).
#[inline(always)]
pub(super) fn dot_row<T: Real, const R: usize, const C: usize>(
    m: &SMatrix<T, R, C>,
    p: usize,
    v: &SVector<T, C>,
) -> T {
    let mut acc = m[(p, 0)] * v[0];
    for k in 1..C {
        acc += m[(p, k)] * v[k];
    }
    acc
}
