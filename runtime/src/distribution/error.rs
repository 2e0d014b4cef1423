//! The typed failures of the checked distribution entry points.

use core::fmt;

use nalgebra::SMatrix;

use crate::KinematicsError;

/// `Jᵀ` counts as rank-deficient when `κ = 4 det(JᵀJ) / tr(JᵀJ)² ≤ RANK_TOLERANCE`.
///
/// `κ` is scale-free and lies in `[0, 1]`: it is 1 for an isotropic `J` and
/// `4 c² / (1 + c²)² ≈ 4 / c²` for `c = cond(J)`, so the threshold rejects `cond(J) ≳ 2·10⁴`.
/// That is where all distal links are within about `1e-4` rad of parallel (or one moment arm is
/// 10⁴ times the others) and the closed-form solves, which form `JᵀJ`, lose more than `ε · c² ≈
/// 1e-7` of relative accuracy in `Jᵀτ = F`.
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

/// `Err(RankDeficient)` unless `κ = 4 det(JᵀJ) / tr(JᵀJ)²` exceeds [`RANK_TOLERANCE`].
pub(super) fn check_rank<const N: usize>(j: &SMatrix<f64, N, 2>) -> Result<(), DistributionError> {
    let g = j.transpose() * j;
    let trace = g[(0, 0)] + g[(1, 1)];
    let det = g[(0, 0)] * g[(1, 1)] - g[(0, 1)] * g[(1, 0)];
    let measure = 4.0 * det / (trace * trace);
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
