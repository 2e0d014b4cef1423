//! Stiffness shaping (docs/model.md §11): among the admissible torques, the ones that make the
//! exact Cartesian stiffness `K` stiffest.

use nalgebra::{ComplexField, Const, Matrix2, Matrix3, SMatrix, SVector, SymmetricEigen};

use super::limits::{Admissible, Coords, Limits};
use super::lp::TorqueFamily;
use super::{checked_jacobian, DistributionError};
use crate::task::length_scale;
use crate::task::TaskDim;
use crate::ParallelRobot;

/// What [`Distributor::stiffen`](super::Distributor::stiffen) maximises over the admissible
/// torques.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum StiffnessTarget<const M: usize> {
    /// `λ_min(K)`, the stiffness in the most compliant direction, of `K` as it is (N/mm for the
    /// point task; for the pose task `K` mixes N/mm, N and N·mm, so prefer the scaled target).
    MinEigenvalue,
    /// `λ_min(D K D)` with `D = diag(1, 1, 1/L)`, `L = rms_i |P_i − C|` the attachment radius
    /// (mm; docs/model.md §9): every entry in N/mm, independent of the length unit. The same as
    /// [`MinEigenvalue`](Self::MinEigenvalue) for the point task.
    ScaledMinEigenvalue,
    /// `vᵀ K v` for the given direction `v` (in the task's coordinates; the value is in the
    /// units of `K` times those of `v` squared): the stiffness along one direction, a linear
    /// function of the torques.
    Direction(SVector<f64, M>),
}

/// The result of [`stiffest`], which `Distributor::stiffen` turns into a `Distribution`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub(super) struct Stiffest<const N: usize, const M: usize> {
    /// The actuator torques (N·mm): `Jᵀτ = W`, within the ratings and the preload.
    pub tau: SVector<f64, N>,
    /// Their utilisation `max_i |τ_i| / τmax_i`.
    pub utilisation: f64,
    /// `K` at these torques, from the robot's generated
    /// [`stiffness`](crate::ParallelRobot::stiffness) (N/mm for the point task).
    pub stiffness: SMatrix<f64, M, M>,
    /// The maximised objective: `λ_min(K)`, `λ_min(D K D)` or `vᵀ K v`.
    pub value: f64,
}

/// Relative width to which the one-dimensional search of the pose task narrows the optimum.
const SEARCH_TOLERANCE: f64 = 1e-13;

/// The stiffest admissible torques of [`Distributor::stiffen`](super::Distributor::stiffen)
/// (which documents the method), with the limits given.
pub(super) fn stiffest<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    w: &SVector<f64, M>,
    k: &SVector<f64, N>,
    limits: &Limits<N>,
    target: StiffnessTarget<M>,
) -> Result<Stiffest<N, M>, DistributionError>
where
    R: ParallelRobot<N, M> + ?Sized,
    Const<M>: TaskDim,
{
    super::error::finite_input(x, w)?;
    if let StiffnessTarget::Direction(v) = &target {
        if v.iter().any(|e| !e.is_finite()) {
            return Err(DistributionError::NonFiniteInput);
        }
    }
    if let Some(chain) = k.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
        return Err(DistributionError::InvalidStiffness { chain });
    }
    let j = checked_jacobian(robot, x)?;
    let space = Admissible::new(&j, w, limits)?;
    let scale = match target {
        StiffnessTarget::ScaledMinEigenvalue if M == 3 => 1.0 / length_scale(robot, x),
        _ => 1.0,
    };
    let d = SMatrix::<f64, M, M>::from_fn(|r, c| {
        if r != c {
            0.0
        } else if r == 2 {
            scale
        } else {
            1.0
        }
    });
    let tau = if space.d <= 1 {
        let (lo, hi) = space.line_interval()?;
        // K along the line τ_r + t b_0 (b_0 = 0 without a null space).
        let dir = if space.d == 1 { space.basis[0] } else { SVector::zeros() };
        let at_base = robot.stiffness(x, &space.base, k);
        let slope = robot.stiffness(x, &(space.base + dir), k) - at_base;
        let (k0, k1) = (d * at_base * d, d * slope * d);
        let mut t = Coords::<N>::zeros();
        t[0] = match target {
            StiffnessTarget::Direction(v) => {
                let slope = (v.transpose() * k1 * v)[0];
                if slope > 0.0 {
                    hi
                } else if slope < 0.0 {
                    lo
                } else {
                    0.0f64.clamp(lo, hi)
                }
            }
            _ if M == 2 => max_min_eigenvalue_2(&k0, &k1).clamp(lo, hi),
            _ => golden_section(|t| min_eigenvalue(&(k0 + k1 * t)), lo, hi),
        };
        space.at(&t).tau
    } else {
        let zero = robot.stiffness(x, &SVector::zeros(), k);
        let torque_family = TorqueFamily {
            k0: zero,
            a: core::array::from_fn(|i| {
                robot.stiffness(x, &SVector::from_fn(|r, _| f64::from(u8::from(r == i))), k) - zero
            }),
        };
        super::lp::stiffest(&space, &torque_family, &d, &target)?
    };
    let rated_u = super::rated::utilisation(&tau, &limits.tau_max);
    let stiffness = robot.stiffness(x, &tau, k);
    let value = match target {
        StiffnessTarget::Direction(v) => (v.transpose() * stiffness * v)[0],
        _ => min_eigenvalue(&(d * stiffness * d)),
    };
    Ok(Stiffest { tau, utilisation: rated_u, stiffness, value })
}

/// `λ_min` of a symmetric `M×M` matrix.
pub(super) fn min_eigenvalue<const M: usize>(k: &SMatrix<f64, M, M>) -> f64
where
    Const<M>: TaskDim,
{
    if M == 2 {
        // Closed form, and exact for the 2×2 maximiser below.
        let (a, b, c) = (k[(0, 0)], k[(0, 1)], k[(1, 1)]);
        (a + c) / 2.0 - ComplexField::hypot((a - c) / 2.0, b)
    } else {
        min_eigenpair(k).0
    }
}

/// `λ_min` of a symmetric `M×M` matrix and a unit eigenvector of it.
pub(super) fn min_eigenpair<const M: usize>(k: &SMatrix<f64, M, M>) -> (f64, SVector<f64, M>)
where
    Const<M>: TaskDim,
{
    // `M` is 2 or 3 (`TaskDim`); nalgebra's eigensolver wants a concrete dimension.
    fn lowest(values: &[f64]) -> (f64, usize) {
        values
            .iter()
            .enumerate()
            .fold((f64::INFINITY, 0), |b, (i, &l)| if l < b.0 { (l, i) } else { b })
    }
    if M == 2 {
        let e = SymmetricEigen::new(Matrix2::from_fn(|r, c| k[(r, c)]));
        let (l, i) = lowest(e.eigenvalues.as_slice());
        (l, SVector::<f64, M>::from_fn(|r, _| e.eigenvectors[(r, i)]))
    } else {
        let e = SymmetricEigen::new(Matrix3::from_fn(|r, c| k[(r, c)]));
        let (l, i) = lowest(e.eigenvalues.as_slice());
        (l, SVector::<f64, M>::from_fn(|r, _| e.eigenvectors[(r, i)]))
    }
}

/// The unconstrained maximiser of `λ_min(k0 + t k1)` for 2×2 symmetric matrices, or `±∞` when
/// it increases without bound that way (0 when it is constant).
///
/// `λ_min = α(t) − |d(t)|` with `α = (a + c)/2` and `d = ((a − c)/2, b)`, both affine. Where
/// `|d₁| > |α₁|` the derivative `α₁ − d₁·d(t)/|d(t)|` vanishes at
/// `t* = t_p + α₁ h / (|d₁| √(|d₁|² − α₁²))`, `t_p` the foot of the perpendicular from the
/// origin to the line `d(t)` and `h` its length; otherwise `λ_min` is monotone.
fn max_min_eigenvalue_2<const M: usize>(k0: &SMatrix<f64, M, M>, k1: &SMatrix<f64, M, M>) -> f64 {
    let alpha1 = (k1[(0, 0)] + k1[(1, 1)]) / 2.0;
    let d0 = [(k0[(0, 0)] - k0[(1, 1)]) / 2.0, k0[(0, 1)]];
    let d1 = [(k1[(0, 0)] - k1[(1, 1)]) / 2.0, k1[(0, 1)]];
    let n1 = ComplexField::hypot(d1[0], d1[1]);
    if n1 <= alpha1.abs() {
        return if alpha1 > 0.0 {
            f64::INFINITY
        } else if alpha1 < 0.0 {
            f64::NEG_INFINITY
        } else {
            0.0
        };
    }
    let tp = -(d0[0] * d1[0] + d0[1] * d1[1]) / (n1 * n1);
    let h = ComplexField::hypot(d0[0] + tp * d1[0], d0[1] + tp * d1[1]);
    tp + alpha1 * h / (n1 * ComplexField::sqrt(n1 * n1 - alpha1 * alpha1))
}

/// The maximiser of a concave `f` on `[lo, hi]` by golden-section search, to a relative
/// [`SEARCH_TOLERANCE`] of the interval (at least `1e-300` absolute).
fn golden_section(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> f64 {
    let ratio = (ComplexField::sqrt(5.0) - 1.0) / 2.0;
    let (mut a, mut b) = (lo, hi);
    let width = (hi - lo).abs().max(1e-300);
    let mut c = b - ratio * (b - a);
    let mut e = a + ratio * (b - a);
    let (mut fc, mut fe) = (f(c), f(e));
    while (b - a) > SEARCH_TOLERANCE * width {
        if fc >= fe {
            b = e;
            e = c;
            fe = fc;
            c = b - ratio * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = e;
            fc = fe;
            e = a + ratio * (b - a);
            fe = f(e);
        }
    }
    // The ends too: the maximum of a concave function on an interval can sit at an end.
    let mid = (a + b) / 2.0;
    [lo, mid, hi]
        .into_iter()
        .map(|t| (f(t), t))
        .fold((f64::NEG_INFINITY, mid), |best, (v, t)| if v > best.0 { (v, t) } else { best })
        .1
}
