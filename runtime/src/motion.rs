//! Torque distribution in motion (docs/model.md §12): moving the robot along `x(t)` the actuators
//! balance `W = W_dyn + F`, the load of motion and weight plus the static load `F` (the wrench the
//! end-effector exerts on its surroundings), and any distribution method splits `W`.
//!
//! ```
//! use kinegen::distribution::Method;
//! use kinegen::motion::distribute_in_motion;
//! use kinegen::nalgebra::Vector2;
//! use kinegen::reference::{LoadedR0, R0};
//!
//! let x = R0::CENTROID;
//! let (xd, xdd) = (Vector2::new(300.0, 0.0), Vector2::new(0.0, 2000.0)); // mm/s, mm/s²
//! let f = Vector2::new(1.0, 1.0); // N
//! let tau = distribute_in_motion(&LoadedR0, &x, &xd, &xdd, &f, Method::MinMax)?;
//! let at_rest = distribute_in_motion(&LoadedR0, &x, &Vector2::zeros(), &Vector2::zeros(), &f, Method::MinMax)?;
//! assert!(tau.peak() > at_rest.peak()); // accelerating the masses costs torque
//! # Ok::<(), kinegen::distribution::DistributionError>(())
//! ```

use nalgebra::{Const, SVector};

use crate::checked::{self, KinematicsError};
use crate::distribution::{Distribution, DistributionError, Distributor, Method};
use crate::task::TaskDim;
use crate::ParallelRobot;

/// `W_dyn + F` at pose `x` with velocity `xd` and acceleration `xdd` (units of
/// [`ParallelRobot::inverse_dynamics`]), checked.
///
/// # Errors
/// [`KinematicsError::NonFiniteInput`] for a non-finite input, the errors of
/// [`ParallelRobot::check_pose`], and [`KinematicsError::NonFiniteResult`] if the load overflows.
pub fn motion_load<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    xd: &SVector<f64, M>,
    xdd: &SVector<f64, M>,
    f: &SVector<f64, M>,
) -> Result<SVector<f64, M>, KinematicsError>
where
    R: ParallelRobot<N, M> + ?Sized,
{
    if xd.iter().chain(xdd.iter()).chain(f.iter()).any(|v| !v.is_finite()) {
        return Err(KinematicsError::NonFiniteInput);
    }
    robot.check_pose(x)?;
    checked::finite(robot.inverse_dynamics(x, xd, xdd) + f)
}

/// The actuator torques (N·mm) that carry the robot through `x` with velocity `xd` and
/// acceleration `xdd` while it exerts `f`: [`Distributor::distribute`] (the robot's declared
/// ratings giving the utilisation) on [`motion_load`].
///
/// # Errors
/// As [`motion_load`] (as [`DistributionError::Kinematics`]) and as
/// [`Distributor::distribute`].
pub fn distribute_in_motion<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    xd: &SVector<f64, M>,
    xdd: &SVector<f64, M>,
    f: &SVector<f64, M>,
    method: Method,
) -> Result<Distribution<N, M>, DistributionError>
where
    R: ParallelRobot<N, M> + ?Sized,
    Const<M>: TaskDim,
{
    let w = motion_load(robot, x, xd, xdd, f).map_err(DistributionError::Kinematics)?;
    Distributor::new(robot).distribute(x, &w, method)
}
