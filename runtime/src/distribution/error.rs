//! The typed failures of the checked distribution entry points.

use core::fmt;

use nalgebra::SMatrix;

use super::Method;
use crate::KinematicsError;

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

/// Why a checked torque distribution failed.
#[derive(Copy, Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum DistributionError {
    /// A coordinate of the pose or of the load is NaN or infinite.
    NonFiniteInput,
    /// The pose failed [`check_pose`](crate::ParallelRobot::check_pose): unreachable, a chain
    /// singular, or invalid runtime geometry.
    Kinematics(KinematicsError),
    /// `Jᵀ` is (nearly) rank-deficient: every distal line (nearly) parallel, so some loads
    /// cannot be balanced at all.
    RankDeficient {
        /// `κ = 4 det(JᵀJ) / tr(JᵀJ)²` there (at most [`RANK_TOLERANCE`]).
        measure: f64,
    },
    /// A weight given to [`distribute_weighted`](super::distribute_weighted) is not a finite
    /// positive number.
    InvalidWeight {
        /// The chain (0-based).
        chain: usize,
    },
    /// Every check passed but a result still overflowed to a non-finite number.
    NonFiniteResult,
    /// The method is not defined for this task: [`Method::Geometric`], the paper's virtual
    /// geometry, exists for the point task only (docs/model.md §9), so a pose robot gets this
    /// error.
    Unsupported {
        /// The method asked for.
        method: Method,
        /// The task dimension `M` of the robot (3 for the pose task).
        task_dim: usize,
    },
}

impl fmt::Display for DistributionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            DistributionError::NonFiniteInput => {
                write!(f, "the pose or the load has a non-finite coordinate")
            }
            DistributionError::Kinematics(e) => write!(f, "{e}"),
            DistributionError::RankDeficient { measure } => write!(
                f,
                "the Jacobian is rank-deficient at the pose (relative Gram determinant {measure:e})"
            ),
            DistributionError::InvalidWeight { chain } => {
                write!(f, "the weight of chain {chain} is not a finite positive number")
            }
            DistributionError::NonFiniteResult => write!(f, "a torque is not finite"),
            DistributionError::Unsupported { method, task_dim } => write!(
                f,
                "the {method} method is defined for the point task only, not for a task of \
                 dimension {task_dim}"
            ),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for DistributionError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            DistributionError::Kinematics(e) => Some(e),
            _ => None,
        }
    }
}

impl From<KinematicsError> for DistributionError {
    fn from(e: KinematicsError) -> Self {
        DistributionError::Kinematics(e)
    }
}

/// `Err(RankDeficient)` unless the measure `κ` of [`RANK_TOLERANCE`] exceeds it; `length` is
/// the pose task's `L` (mm), unused for the point task.
pub(super) fn check_rank<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    length: f64,
) -> Result<(), DistributionError> {
    let g = j.transpose() * j;
    let measure = if M == 2 {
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
    };
    // A NaN measure (a zero Jacobian) counts as rank-deficient too.
    if measure.is_nan() || measure <= RANK_TOLERANCE {
        return Err(DistributionError::RankDeficient { measure });
    }
    Ok(())
}

/// `Ok(m)` if every entry of `m` is finite.
pub(super) fn finite<const R: usize, const C: usize>(
    m: SMatrix<f64, R, C>,
) -> Result<SMatrix<f64, R, C>, DistributionError> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(m)
    } else {
        Err(DistributionError::NonFiniteResult)
    }
}
