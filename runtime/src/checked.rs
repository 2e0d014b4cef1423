//! Checked evaluation: typed errors for unreachable, singular and non-finite poses
//! (docs/model.md §4).

use core::fmt;

use nalgebra::{ComplexField, SMatrix, SVector};

use crate::ParallelRobot;

/// A chain is singular at a pose when `|r_i| ≤ SINGULAR_RATIO · a_i`, that is when
/// `|sin ψ_i| ≤ 1e-9`: the distal link points at the base joint (within 1e-9 rad) and the chain's
/// row of `J` exceeds `1e9 / a_i`, past where torques mean anything.
pub const SINGULAR_RATIO: f64 = 1e-9;

/// Why a checked evaluation failed.
#[derive(Copy, Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum KinematicsError {
    /// An input (coordinate, torque or stiffness) is NaN or infinite.
    NonFiniteInput,
    /// A runtime geometry value is not a finite positive length (or a base is not finite).
    InvalidGeometry {
        /// The chain (0-based).
        chain: usize,
    },
    /// The chain cannot close at this pose: `|P_i − A_i|` is outside `[|a_i − b_i|, a_i + b_i]`
    /// (`P_i = C` for the point task).
    Unreachable {
        /// The chain (0-based).
        chain: usize,
        /// How far outside its annulus the point is, in mm (> 0).
        by: f64,
    },
    /// The chain is at (or within [`SINGULAR_RATIO`] of) a singularity: its moment arm vanishes.
    Singular {
        /// The chain (0-based).
        chain: usize,
        /// The signed moment arm `r_i` there, in mm.
        moment_arm: f64,
    },
    /// The pose passed the checks but a result still overflowed to a non-finite number.
    NonFiniteResult,
}

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            KinematicsError::NonFiniteInput => write!(f, "the pose has a non-finite coordinate"),
            KinematicsError::InvalidGeometry { chain } => {
                write!(f, "chain {chain} has a non-finite or non-positive length or base")
            }
            KinematicsError::Unreachable { chain, by } => {
                write!(
                    f,
                    "chain {chain} cannot reach the pose: it is {by:.6} mm outside its workspace"
                )
            }
            KinematicsError::Singular { chain, moment_arm } => {
                write!(f, "chain {chain} is singular at the pose (moment arm {moment_arm:e} mm)")
            }
            KinematicsError::NonFiniteResult => write!(f, "a result is not finite"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for KinematicsError {}

pub(crate) fn check_pose<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
) -> Result<(), KinematicsError>
where
    R: ParallelRobot<N, M> + ?Sized,
{
    if x.iter().any(|v| !v.is_finite()) {
        return Err(KinematicsError::NonFiniteInput);
    }
    let chains = robot.chains();
    let ends = robot.attachment_points(x);
    for (i, c) in chains.iter().enumerate() {
        let ok = c.proximal.is_finite()
            && c.proximal > 0.0
            && c.distal.is_finite()
            && c.distal > 0.0
            && c.base.iter().all(|v| v.is_finite());
        if !ok {
            return Err(KinematicsError::InvalidGeometry { chain: i });
        }
        let d = ComplexField::hypot(ends[i].x - c.base[0], ends[i].y - c.base[1]);
        let outer = c.proximal + c.distal;
        let inner = ComplexField::abs(c.proximal - c.distal);
        if d > outer {
            return Err(KinematicsError::Unreachable { chain: i, by: d - outer });
        }
        if d < inner {
            return Err(KinematicsError::Unreachable { chain: i, by: inner - d });
        }
    }
    let r = robot.moment_arms(x);
    for (i, c) in chains.iter().enumerate() {
        // A NaN moment arm must count as singular too, hence not `abs(r) <= limit`.
        let regular = ComplexField::abs(r[i]) > SINGULAR_RATIO * c.proximal;
        if !regular {
            return Err(KinematicsError::Singular { chain: i, moment_arm: r[i] });
        }
    }
    Ok(())
}

pub(crate) fn finite<const R: usize, const C: usize>(
    m: SMatrix<f64, R, C>,
) -> Result<SMatrix<f64, R, C>, KinematicsError> {
    if m.iter().all(|v| v.is_finite()) {
        Ok(m)
    } else {
        Err(KinematicsError::NonFiniteResult)
    }
}

/// A statics quantity after checking the torques, the stiffnesses and the pose.
pub(crate) fn statics<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    tau: &SVector<f64, N>,
    k: &SVector<f64, N>,
    evaluate: impl FnOnce() -> SMatrix<f64, M, M>,
) -> Result<SMatrix<f64, M, M>, KinematicsError>
where
    R: ParallelRobot<N, M> + ?Sized,
{
    finite_input(tau)?;
    finite_input(k)?;
    robot.check_pose(x)?;
    finite(evaluate())
}

fn finite_input<const R: usize>(v: &SVector<f64, R>) -> Result<(), KinematicsError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(KinematicsError::NonFiniteInput)
    }
}
