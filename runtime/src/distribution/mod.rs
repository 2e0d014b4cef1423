//! Torque distribution for redundantly actuated robots (docs/model.md §5, §9): which actuator
//! torques `τ` balance an end-effector load `F = Jᵀτ` when there are more actuators than task
//! dimensions.
//!
//! Every solution is `τ = τ_m + N Z` (the paper's Eq. (10)): the minimum-norm torques plus a
//! null-space term that changes nothing at the end-effector. The methods differ in `Z`:
//!
//! | function | chooses | optimises | paper |
//! |---|---|---|---|
//! | [`min_norm`] | `Z = 0` | `‖τ‖₂` | Eq. (10), first term |
//! | [`weighted_pseudo_inverse`] | weights `w` | `Σ w_i τ_i²` | Eq. (11) |
//! | [`paper_weighted`] | `w = \|τ_m\|` | (heuristic) | Eq. (11), Sec. 4 |
//! | [`geometric`] | a virtual geometry | (heuristic) | Sec. 3.2 (point task only) |
//! | [`geometric_reading`] | another reading of it ([`GeometricReading`]) | (heuristic) | Sec. 3.2 |
//! | [`min_max`] | the L∞ optimum | `max_i \|τ_i\|` exactly | Eq. (17), Table I |
//!
//! This module owns these solvers and the checked entry point [`distribute`], for both tasks:
//! one generic API over the task dimension `M` ([`TaskDim`]), any chain count `N ≥ M` (`N = M`
//! is not redundant: every method returns the unique `J⁻ᵀF`).
//! - Point task, `M = 2` (`ParallelRobot<N, 2>`): `F = (F_x, F_y)` in N, `J` in 1/mm.
//! - Pose task, `M = 3` (`ParallelRobot<N, 3>`): the wrench `W = (F_x, F_y, M_z)` in N, N, N·mm,
//!   `J` (row `i` = `[s_x, s_y, cross(q_i, s_i)] / r_i`) in [1/mm, 1/mm, 1]. The moment `M_z` is
//!   taken **about the moving point `C`** (the platform's reference point), not the fixed
//!   origin: `W = Jᵀτ` holds in that convention (about the origin add `cross(C, F)` to `M_z`).
//!   The paper's [`geometric`] method is defined for the point task only;
//!   [`distribute`] returns [`DistributionError::Unsupported`] for it on a pose robot.
//!
//! `τ` is in N·mm in both. [`min_norm`] and [`min_max`] are the real-time hot path:
//! straight-line, allocation-free and generic over [`Real`](crate::Real), so they run on SIMD
//! lanes (`simba::simd::WideF64x4`); that holds for `M = 3` too, including the degenerate case
//! of [`min_max`]. The weighted methods are branch-free as well; [`geometric`] branches and takes
//! scalar `RealField` types. The unchecked functions return non-finite numbers at singular
//! poses and never panic, and a NaN or infinite input reaches every output (NaN in, NaN out,
//! lane by lane on SIMD types, so lanes can be masked by non-finiteness). All linear solves go
//! through one Householder QR factorisation of `J` and one step of iterative refinement, never
//! the Gram matrix `JᵀJ` (docs/model.md §5). [`distribute`] checks the input and the pose, never
//! returns a non-finite number in an `Ok`, and certifies that every `Ok` balances the load to
//! [`BALANCE_TOLERANCE`].

mod error;
mod geometric;
mod limits;
mod linear;
mod lp;
mod min_max;
mod min_max3;
#[cfg(feature = "alloc")]
mod polygon;
mod rated;
mod stiffest;
mod task;

use nalgebra::{ComplexField, Const, SMatrix, SVector};

use crate::ParallelRobot;

pub(crate) use error::rank_measure;
pub use error::{DistributionError, BALANCE_TOLERANCE, RANK_TOLERANCE};
pub use geometric::{geometric, geometric_reading, geometric_selection, GeometricReading};
pub use limits::{internal_force_signs, preloaded, Infeasibility, Limits, Preload};
pub use linear::{
    max_abs, min_norm, null_space_basis, null_space_projector, null_vector, paper_weighted,
    weighted_pseudo_inverse,
};
pub use min_max::{min_max, min_max_value};
#[cfg(feature = "alloc")]
pub use polygon::{wrench_polygon, wrench_polygon_at_moment, WrenchPolygon};
pub use rated::{rated_min_max, utilisation, wrench_inradius, wrench_inradius_at_moment, Rated};
pub use stiffest::{stiffest, Stiffest, StiffnessTarget};
pub use task::TaskDim;

/// A distribution method of [`distribute`] (docs/model.md §8).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// [`min_norm`]: `τ = J (JᵀJ)⁻¹ F`, the smallest Euclidean norm.
    MinNorm,
    /// [`paper_weighted`]: the paper's weighted pseudo-inverse with `W = diag|τ_m|`. For other
    /// weights use [`distribute_weighted`].
    WeightedPseudoInverse,
    /// [`geometric`]: the paper's proposed method (Sec. 3.2, read as "interpretation A" of
    /// docs/model.md §5). Point task only: [`DistributionError::Unsupported`] on a pose robot.
    Geometric,
    /// [`min_max`]: the exact minimum of `max_i |τ_i|`.
    MinMax,
    /// [`rated_min_max`] with the robot's declared [`ratings`](ParallelRobot::ratings): the
    /// exact minimum of the utilisation `max_i |τ_i| / τmax_i` (docs/model.md §11).
    /// [`DistributionError::NoRatings`] for a robot that declares none; use
    /// [`distribute_rated`] for ratings known only at run time. The optimum is returned also
    /// when it overloads an actuator; [`distribute_rated`] reports the utilisation.
    RatedMinMax,
}

impl Method {
    /// Every method that needs nothing beyond the robot's geometry, in the order of the paper's
    /// Table I, then the exact optimum ([`Method::RatedMinMax`], which needs declared ratings,
    /// is not among them).
    pub const ALL: [Method; 4] =
        [Method::MinNorm, Method::WeightedPseudoInverse, Method::Geometric, Method::MinMax];

    /// A short lower-case name (`"min-norm"`, `"weighted"`, `"geometric"`, `"min-max"`,
    /// `"rated-min-max"`).
    pub fn name(self) -> &'static str {
        match self {
            Method::MinNorm => "min-norm",
            Method::WeightedPseudoInverse => "weighted",
            Method::Geometric => "geometric",
            Method::MinMax => "min-max",
            Method::RatedMinMax => "rated-min-max",
        }
    }
}

impl core::fmt::Display for Method {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        // `pad`, not `write_str`: honours width, alignment and precision (`{:>10}`) in tables.
        f.pad(self.name())
    }
}

/// The torques (N·mm) that balance the load `f` at the pose `x` by `method`, checked; for either
/// task.
///
/// Point task (`R: ParallelRobot<N, 2>`): `x = (x, y)` in mm, `f = F = (F_x, F_y)` in N. Pose
/// task (`R: ParallelRobot<N, 3>`): `x = X = (x, y, γ)` in mm, mm, rad and
/// `f = W = (F_x, F_y, M_z)` in N, N, N·mm, the moment about the moving point `C`.
///
/// Checks, in order: `x` and `f` finite, the method defined for the task, the pose reachable and
/// no chain singular ([`ParallelRobot::check_pose`]), `J` finite and `Jᵀ` of full rank (the
/// relative Gram determinant above [`RANK_TOLERANCE`]); then evaluates the method on `J`, checks
/// that every torque is finite and certifies that the torques balance the load:
/// **every `Ok` satisfies `‖Jᵀτ − F‖ ≤ BALANCE_TOLERANCE · ‖F‖` (1e-10) for the exact residual**
/// on `J =` [`ParallelRobot::jacobian`] at `x` (see [`BALANCE_TOLERANCE`]; docs/model.md §5).
/// The torques are those of the unchecked function of the method, bit for bit.
///
/// # Errors
/// [`DistributionError::NonFiniteInput`] for a NaN or infinite coordinate of `x` or `f`,
/// [`DistributionError::Unsupported`] for [`Method::Geometric`] on a pose robot,
/// [`DistributionError::Kinematics`] when the pose fails [`ParallelRobot::check_pose`],
/// [`DistributionError::RankDeficient`] when `Jᵀ` is (nearly) rank-deficient (all distal lines
/// nearly parallel, or for the pose task nearly concurrent),
/// [`DistributionError::NonFiniteResult`] if a torque still overflows, and
/// [`DistributionError::IllConditioned`] if the torques do not meet [`BALANCE_TOLERANCE`].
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
///
/// The pose task, with the same function: the reference robot R1 of docs/model.md §9 (three
/// chains, so every method gives the unique `J⁻ᵀW`).
/// ```
/// use kinegen::distribution::{distribute, max_abs, DistributionError, Method};
/// use kinegen::nalgebra::Vector3;
/// use kinegen::Robot;
///
/// #[derive(Robot)]
/// #[robot(task = "pose")]
/// #[chain(base = [0.0, 300.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [0.0, 60.0])]
/// #[chain(base = [-259.8076211353316, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-51.96152422706632, -30.0])]
/// #[chain(base = [259.8076211353316, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [51.96152422706632, -30.0])]
/// struct R1;
///
/// let x = Vector3::zeros(); // (x, y, γ) in mm, mm, rad
/// let w = Vector3::new(1.0, 1.0, 10.0); // (F_x, F_y, M_z about C) in N, N, N·mm
/// let tau = distribute(&R1, &x, &w, Method::MinMax)?;
/// assert!((max_abs(&tau) - 165.8667).abs() < 1e-3);
/// let unsupported = distribute(&R1, &x, &w, Method::Geometric);
/// assert!(matches!(unsupported, Err(DistributionError::Unsupported { .. })));
/// # Ok::<(), kinegen::distribution::DistributionError>(())
/// ```
pub fn distribute<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    f: &SVector<f64, M>,
    method: Method,
) -> Result<SVector<f64, N>, DistributionError>
where
    R: ParallelRobot<N, M> + ?Sized,
    Const<M>: TaskDim,
{
    error::finite_input(x, f)?;
    // `M` is a compile-time constant: the paper's method needs the point task's geometry.
    if method == Method::Geometric && M != 2 {
        return Err(DistributionError::Unsupported { method, task_dim: M });
    }
    // The ratings are checked before the pose, like every other input.
    let tau_max = match method {
        Method::RatedMinMax => {
            let limits = Limits::new(robot.ratings().ok_or(DistributionError::NoRatings)?);
            limits.check()?;
            limits.tau_max
        }
        _ => SVector::zeros(),
    };
    let j = checked_jacobian(robot, x)?;
    let tau = match method {
        Method::RatedMinMax => rated_min_max(&j, f, &tau_max).tau,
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
            // M == 2 here: restate J and F as the point task's types.
            let j2 = SMatrix::<f64, N, 2>::from_fn(|r, k| j[(r, k)]);
            let f2 = SVector::<f64, 2>::new(f[0], f[1]);
            geometric(&j2, &f2, &phi, &u, &a)
        }
    };
    error::balanced(&j, f, error::finite(tau)?)
}

/// [`weighted_pseudo_inverse`] with the weights `w`, checked like [`distribute`]; for either
/// task (the units of [`distribute`]).
///
/// Every `Ok` balances the load to [`BALANCE_TOLERANCE`], as for [`distribute`].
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
pub fn distribute_weighted<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    f: &SVector<f64, M>,
    w: &SVector<f64, N>,
) -> Result<SVector<f64, N>, DistributionError>
where
    R: ParallelRobot<N, M> + ?Sized,
    Const<M>: TaskDim,
{
    if let Some(chain) = w.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(DistributionError::InvalidWeight { chain });
    }
    error::finite_input(x, f)?;
    let j = checked_jacobian(robot, x)?;
    error::balanced(&j, f, error::finite(weighted_pseudo_inverse(&j, f, w))?)
}

/// [`rated_min_max`] with the ratings `tau_max` (N·mm), checked like [`distribute`]; for either
/// task (the units of [`distribute`]). The torques of least utilisation
/// `u = max_i |τ_i| / τmax_i`, with `u` itself: the optimum is returned also when `u > 1`
/// (overloaded; the margin `1/u` says by how much the load must shrink), since a caller
/// sizing motors or scaling a trajectory needs the number. Use [`preloaded`] to have the
/// ratings enforced, with or without a preload.
///
/// Every `Ok` balances the load to [`BALANCE_TOLERANCE`], as for [`distribute`].
///
/// # Errors
/// As [`distribute`], and [`DistributionError::InvalidRating`] for a rating that is not a
/// finite positive number.
///
/// # Example
/// ```
/// use kinegen::distribution::distribute_rated;
/// use kinegen::nalgebra::{Vector2, Vector3};
/// use kinegen::reference::R0;
///
/// let c = Vector2::new(200.0, 115.47005383792515); // mm
/// let rated = distribute_rated(&R0, &c, &Vector2::new(1.0, 1.0), &Vector3::repeat(300.0))?;
/// assert!(rated.utilisation < 0.5 && rated.margin() > 2.0); // F = [1, 1] N is light here
/// # Ok::<(), kinegen::distribution::DistributionError>(())
/// ```
pub fn distribute_rated<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    f: &SVector<f64, M>,
    tau_max: &SVector<f64, N>,
) -> Result<Rated<f64, N>, DistributionError>
where
    R: ParallelRobot<N, M> + ?Sized,
    Const<M>: TaskDim,
{
    Limits::new(*tau_max).check()?;
    error::finite_input(x, f)?;
    let j = checked_jacobian(robot, x)?;
    let rated = rated_min_max(&j, f, tau_max);
    let tau = error::balanced(&j, f, error::finite(rated.tau)?)?;
    Ok(Rated { tau, utilisation: rated.utilisation })
}

/// `J` at the finite pose `x` after the pose and rank checks of [`distribute`].
pub(super) fn checked_jacobian<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
) -> Result<SMatrix<f64, N, M>, DistributionError>
where
    R: ParallelRobot<N, M> + ?Sized,
    Const<M>: TaskDim,
{
    robot.check_pose(x).map_err(DistributionError::Kinematics)?;
    let j = error::finite(robot.jacobian(x))?;
    error::check_rank(&j, length_scale(robot, x))?;
    Ok(j)
}

/// The pose task's length scale `L = rms_i |P_i − C|` (mm) of the rank measure
/// (docs/model.md §9); 1 for the point task, which has none (`P_i = C`).
pub(crate) fn length_scale<R, const N: usize, const M: usize>(robot: &R, x: &SVector<f64, M>) -> f64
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
