//! Task-level measures shared by the torque distribution and forward kinematics: the task
//! dimensions the solvers support ([`TaskDim`]), the pose task's length scale and the relative
//! Gram determinant that decides when `J` is rank-deficient (docs/model.md §5, §9).

use nalgebra::{ComplexField, Const, SMatrix, SVector};

use crate::ParallelRobot;

mod sealed {
    pub trait Sealed {}
    impl Sealed for nalgebra::Const<2> {}
    impl Sealed for nalgebra::Const<3> {}
}

/// The task dimensions `M` that [`distribution`](crate::distribution) and [`forward`](crate::forward) supports: `Const<2>` (the point task,
/// `F = (F_x, F_y)` in N) and `Const<3>` (the pose task, `W = (F_x, F_y, M_z)` in N, N, N·mm
/// with the moment about the moving point `C`).
///
/// Every solver is generic over `const M: usize` with the bound `Const<M>: TaskDim`; the bound
/// holds for exactly these two dimensions (the trait is sealed), so another `M` is a type error
/// at the call site rather than a panic:
/// ```compile_fail
/// use kinegen::distribution::kernel::min_norm;
/// use kinegen::nalgebra::{SMatrix, SVector};
///
/// let j = SMatrix::<f64, 5, 4>::zeros();
/// let tau = min_norm(&j, &SVector::<f64, 4>::zeros());
/// ```
pub trait TaskDim: sealed::Sealed {}

impl TaskDim for Const<2> {}
impl TaskDim for Const<3> {}

/// `Jᵀ` counts as rank-deficient when the relative Gram determinant `κ ≤ RANK_TOLERANCE`.
///
/// Point task (`M = 2`): `κ = 4 det(G) / tr(G)²` with `G = JᵀJ`. `κ` is scale-free and lies in
/// `[0, 1]`: it is 1 for an isotropic `J` and `4 c² / (1 + c²)² ≈ 4 / c²` for `c = cond(J)`, so
/// the threshold rejects `cond(J) ≳ 2·10⁴`. That is where all distal links are within about
/// `1e-4` rad of parallel (or one moment arm is 10⁴ times the others) and the closed-form solves,
/// which form `JᵀJ`, lose more than `ε · c² ≈ 1e-7` of relative accuracy in `Jᵀτ = F`.
///
/// Pose task (`M = 3`): the columns of `J` have different units (1/mm, 1/mm, 1), so the measure
/// is taken on the scaled Jacobian `J' = J · diag(1, 1, 1/L)` of docs/model.md §9, with
/// `L = rms_i |P_i − C|` (the attachment radius, mm): `κ = 27 det(G') / tr(G')³` with
/// `G' = J'ᵀJ'`, in `[0, 1]`, independent of the length unit and of the frame's orientation, 1
/// for an isotropic `J'` and about `3.4 / c'²` for `c' = cond(J')`, so the same threshold
/// rejects `c' ≳ 2·10⁴`. It vanishes where the distal lines all meet in one point (no moment
/// about it can be balanced) or are all parallel, and it is NaN (rejected too) when every
/// `P_i = C`.
pub const RANK_TOLERANCE: f64 = 1e-8;

/// The relative Gram determinant `κ` of `J` that [`RANK_TOLERANCE`] bounds: `4 det G / tr² G`
/// for the point task, `27 det G / tr³ G` of `G = (J D)ᵀ(J D)`, `D = diag(1, 1, 1/L)`, for the
/// pose task (`length` is `L`, mm; docs/model.md §9). 1 for a perfectly conditioned `J`.
pub fn rank_measure<const N: usize, const M: usize>(j: &SMatrix<f64, N, M>, length: f64) -> f64 {
    let g = j.transpose() * j;
    if M == 2 {
        let trace = g[(0, 0)] + g[(1, 1)];
        let det = g[(0, 0)] * g[(1, 1)] - g[(0, 1)] * g[(1, 0)];
        4.0 * det / (trace * trace)
    } else {
        // G' = D G D with D = diag(1, 1, 1/L).
        let d = [1.0, 1.0, 1.0 / length];
        let m = |r: usize, k: usize| g[(r, k)] * d[r] * d[k];
        let det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
            - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
            + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
        let trace = m(0, 0) + m(1, 1) + m(2, 2);
        27.0 * det / (trace * trace * trace)
    }
}

/// The pose task's length scale `L = rms_i |P_i − C|` (mm) of the rank measure
/// (docs/model.md §9); 1 for the point task, which has none (`P_i = C`).
pub fn length_scale<R, const N: usize, const M: usize>(robot: &R, x: &SVector<f64, M>) -> f64
where
    R: ParallelRobot<N, M> + ?Sized,
{
    if M == 2 {
        return 1.0;
    }
    let square: f64 = robot
        .attachment_points(x)
        .iter()
        .map(|p| (p[0] - x[0]) * (p[0] - x[0]) + (p[1] - x[1]) * (p[1] - x[1]))
        .sum();
    ComplexField::sqrt(square / N as f64)
}
