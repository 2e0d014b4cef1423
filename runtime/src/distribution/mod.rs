//! Torque distribution for redundantly actuated robots (SPEC §5): which actuator torques `τ`
//! balance an end-effector load `F = Jᵀτ` when there are more actuators than task dimensions.
//!
//! Every solution is `τ = τ_m + N Z` (the paper's Eq. (10)): the minimum-norm torques plus a
//! null-space term that changes nothing at the end-effector. The methods differ in `Z`:
//!
//! | function | chooses | optimises | paper |
//! |---|---|---|---|
//! | [`min_norm`] | `Z = 0` | `‖τ‖₂` | Eq. (10), first term |
//! | [`weighted_pseudo_inverse`] | weights `w` | `Σ w_i τ_i²` | Eq. (11) |
//! | [`paper_weighted`] | `w = |τ_m|` | (heuristic) | Eq. (11), Sec. 4 |
//! | [`geometric`] | a virtual geometry | (heuristic) | Sec. 3.2 |
//! | [`min_max`] | the L∞ optimum | `max_i |τ_i|` exactly | Eq. (17), Table I |
//!
//! This module owns these solvers for the point task (`M = 2`), any chain count `N ≥ 2`
//! (`N = 2` is not redundant: every method returns the unique `J⁻ᵀF`), and the checked entry
//! point [`distribute`]. Units: `J` in 1/mm, `F` in N, `τ` in N·mm.
//!
//! [`min_norm`] and [`min_max`] are the real-time hot path: straight-line, allocation-free and
//! generic over [`Real`](crate::Real), so they run on SIMD lanes (`simba::simd::WideF64x4`).
//! The weighted methods are too; [`geometric`] branches and takes scalar `RealField` types. The
//! unchecked functions return non-finite numbers at singular poses and never panic;
//! [`distribute`] checks the input and the pose and never returns a non-finite number in an `Ok`.

mod error;
mod geometric;
mod linear;
mod min_max;

use nalgebra::{SMatrix, SVector};

use crate::ParallelRobot;

pub use error::{DistributionError, RANK_TOLERANCE};
pub use geometric::geometric;
pub use linear::{
    max_abs, min_norm, null_space_basis, null_space_projector, null_vector, paper_weighted,
    weighted_pseudo_inverse,
};
pub use min_max::{min_max, min_max_value};

/// A distribution method of [`distribute`] (SPEC §8).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// [`min_norm`]: `τ = J (JᵀJ)⁻¹ F`, the smallest Euclidean norm.
    MinNorm,
    /// [`paper_weighted`]: the paper's weighted pseudo-inverse with `W = diag|τ_m|`. For other
    /// weights use [`distribute_weighted`].
    WeightedPseudoInverse,
    /// [`geometric`]: the paper's proposed method (Sec. 3.2, SPEC §5 interpretation A).
    Geometric,
    /// [`min_max`]: the exact minimum of `max_i |τ_i|`.
    MinMax,
}

impl Method {
    /// Every method, in the order of the paper's Table I, then the exact optimum.
    pub const ALL: [Method; 4] =
        [Method::MinNorm, Method::WeightedPseudoInverse, Method::Geometric, Method::MinMax];

    /// A short lower-case name (`"min-norm"`, `"weighted"`, `"geometric"`, `"min-max"`).
    pub fn name(self) -> &'static str {
        match self {
            Method::MinNorm => "min-norm",
            Method::WeightedPseudoInverse => "weighted",
            Method::Geometric => "geometric",
            Method::MinMax => "min-max",
        }
    }
}

impl core::fmt::Display for Method {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// The torques (N·mm) that balance the load `f` (N) at the pose `x` (mm) by `method`, checked.
///
/// Checks, in order: `x` and `f` finite, the pose reachable and no chain singular
/// ([`ParallelRobot::check_pose`]), `J` finite and `Jᵀ` of full rank (the relative Gram
/// determinant above [`RANK_TOLERANCE`]); then evaluates the method on `J` and checks that every
/// torque is finite. An `Ok` satisfies `Jᵀτ = F` to a relative `ε · cond(J)²` or better.
///
/// # Errors
/// [`DistributionError::NonFiniteInput`] for a NaN or infinite coordinate of `x` or `f`,
/// [`DistributionError::Kinematics`] when the pose fails [`ParallelRobot::check_pose`],
/// [`DistributionError::RankDeficient`] when all rows of `J` are (nearly) parallel, and
/// [`DistributionError::NonFiniteResult`] if a torque still overflows.
///
/// # Example
/// ```
/// use kinegen::distribution::{distribute, max_abs, Method};
/// use kinegen::nalgebra::Vector2;
/// use kinegen::{ParallelRobot, Robot};
///
/// #[derive(Robot)]
/// #[robot(task = "point")]
/// #[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
/// #[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
/// #[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
/// struct Reference;
///
/// let x = Vector2::new(200.0, 115.47005383792515); // mm
/// let f = Vector2::new(1.0, 1.0); // N
/// let tau = distribute(&Reference, &x, &f, Method::MinMax)?; // N·mm
/// assert!((Reference.jacobian(&x).transpose() * tau - f).norm() < 1e-12);
/// assert!((max_abs(&tau) - 144.431).abs() < 0.01);
///
/// let far = Vector2::new(900.0, 0.0);
/// assert!(distribute(&Reference, &far, &f, Method::MinNorm).is_err());
/// # Ok::<(), kinegen::distribution::DistributionError>(())
/// ```
pub fn distribute<R, const N: usize>(
    robot: &R,
    x: &SVector<f64, 2>,
    f: &SVector<f64, 2>,
    method: Method,
) -> Result<SVector<f64, N>, DistributionError>
where
    R: ParallelRobot<N, 2> + ?Sized,
{
    let j = checked_jacobian(robot, x, f)?;
    let tau = match method {
        Method::MinNorm => min_norm(&j, f),
        Method::WeightedPseudoInverse => paper_weighted(&j, f),
        Method::MinMax => min_max(&j, f),
        Method::Geometric => {
            let phi = robot.deviation_angles(x);
            let b = robot.passive_joints(x);
            let chains = robot.chains();
            let u: [SVector<f64, 2>; N] = core::array::from_fn(|i| {
                let base = SVector::<f64, 2>::from(chains[i].base);
                (b[i] - base) / chains[i].proximal
            });
            let a = SVector::<f64, N>::from_fn(|i, _| chains[i].proximal);
            geometric(&j, f, &phi, &u, &a)
        }
    };
    error::finite(tau)
}

/// [`weighted_pseudo_inverse`] with the weights `w`, checked like [`distribute`].
///
/// # Errors
/// As [`distribute`], and [`DistributionError::InvalidWeight`] for a weight that is not a finite
/// positive number.
///
/// # Example
/// ```
/// use kinegen::distribution::{distribute, distribute_weighted, Method};
/// use kinegen::nalgebra::{Vector2, Vector3};
/// use kinegen::Robot;
///
/// #[derive(Robot)]
/// #[robot(task = "point")]
/// #[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
/// #[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
/// #[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
/// struct Reference;
///
/// let (x, f) = (Vector2::new(210.0, 120.0), Vector2::new(1.0, -2.0));
/// let equal = distribute_weighted(&Reference, &x, &f, &Vector3::repeat(2.0))?;
/// let min_norm = distribute(&Reference, &x, &f, Method::MinNorm)?;
/// assert!((equal - min_norm).norm() < 1e-9);
/// assert!(distribute_weighted(&Reference, &x, &f, &Vector3::new(1.0, 0.0, 1.0)).is_err());
/// # Ok::<(), kinegen::distribution::DistributionError>(())
/// ```
pub fn distribute_weighted<R, const N: usize>(
    robot: &R,
    x: &SVector<f64, 2>,
    f: &SVector<f64, 2>,
    w: &SVector<f64, N>,
) -> Result<SVector<f64, N>, DistributionError>
where
    R: ParallelRobot<N, 2> + ?Sized,
{
    if let Some(chain) = w.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(DistributionError::InvalidWeight { chain });
    }
    let j = checked_jacobian(robot, x, f)?;
    error::finite(weighted_pseudo_inverse(&j, f, w))
}

/// `J` at `x` after every check of [`distribute`] before the method runs.
fn checked_jacobian<R, const N: usize>(
    robot: &R,
    x: &SVector<f64, 2>,
    f: &SVector<f64, 2>,
) -> Result<SMatrix<f64, N, 2>, DistributionError>
where
    R: ParallelRobot<N, 2> + ?Sized,
{
    if x.iter().chain(f.iter()).any(|v| !v.is_finite()) {
        return Err(DistributionError::NonFiniteInput);
    }
    robot.check_pose(x).map_err(DistributionError::Kinematics)?;
    let j = error::finite(robot.jacobian(x))?;
    error::check_rank(&j)?;
    Ok(j)
}
