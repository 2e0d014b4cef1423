//! Forward kinematics (docs/model.md §10): from measured actuator angles `θ` to the pose.
//!
//! Two questions, two functions:
//!
//! - **Where is the robot now?** [`solve`] iterates the generated
//!   [`forward_step`](ParallelRobot::forward_step) from a guess (the last pose of a controller,
//!   say) to the pose whose inverse kinematics matches `θ`: exact for a non-redundant robot, the
//!   least-squares pose for a redundant one, with the residual `ρ = ‖wrap(θ − IK(x̂))‖` that
//!   flags inconsistent encoders (see [`solve`] for the threshold to use).
//! - **Where could it be?** [`assembly_modes`] returns every pose that closes all the loops for
//!   the measured `θ` (with either elbow on each chain), found by a method that does not skip
//!   one, with the elbows of each and whether they are the declared ones. It needs the `alloc`
//!   feature (on with `std`, the default) since it returns a `Vec`.
//!
//! In a real-time loop call [`forward_step`](ParallelRobot::forward_step) directly, once or twice
//! per tick from the last pose: it is straight-line, generic over the scalar and never panics.
//! [`solve`] is the checked version of that loop; [`assembly_modes`] is for start-up (which mode
//! is the robot in?) and for planning (are there other modes nearby?).
//!
//! Units: lengths in mm, angles in rad. `θ` may hold any real values (each is compared modulo
//! 2π); returned orientations `γ` are wrapped to `(−π, π]` by [`wrap_angle`].
//!
//! ```
//! use kinegen::forward::solve;
//! use kinegen::nalgebra::Vector3;
//! use kinegen::reference::R1;
//! use kinegen::ParallelRobot;
//!
//! // A controller tick: read the encoders, step once from the last estimate.
//! let mut estimate = Vector3::zeros(); // (x, y, γ): mm, mm, rad
//! for tick in 1..=100 {
//!     let t = tick as f64 * 1e-3;
//!     let truth = Vector3::new(20.0 * t, -10.0 * t, 0.1 * t); // where the platform really is
//!     let theta = R1.inverse_kinematics(&truth);                // what the encoders read
//!     estimate = R1.forward_step(&theta, &estimate);
//!     assert!((estimate - truth).norm() < 1e-4); // one step per tick: error ~ C·(0.02 mm)²
//! }
//! // The checked loop, with the residual (rounding-level: R1 is not redundant).
//! let found = solve(&R1, &R1.inverse_kinematics(&Vector3::new(2.0, -1.0, 0.1)), &estimate)?;
//! assert!(found.residual < 1e-12);
//! # Ok::<(), kinegen::forward::ForwardError>(())
//! ```
#![cfg_attr(not(feature = "alloc"), doc = "\n[`assembly_modes`]: crate#features")]

use core::fmt;

use nalgebra::{ComplexField, Const, SVector};

use crate::task::{TaskDim, RANK_TOLERANCE};
use crate::{Elbow, KinematicsError, ParallelRobot};

#[cfg(feature = "alloc")]
mod modes;
#[cfg(feature = "alloc")]
mod resultant;

#[cfg(feature = "alloc")]
pub use modes::assembly_modes;

/// [`solve`] stops once a step is at most this, relative: `sqrt(|Δx, Δy|² / L² + Δγ²) ≤ 1e-12`
/// with `L` the robot's mean chain reach `mean_i (a_i + b_i) / 2` (mm).
pub const STEP_TOLERANCE: f64 = 1e-12;

/// The most [`forward_step`](ParallelRobot::forward_step)s [`solve`] takes before it gives up
/// with [`ForwardError::NoConvergence`]. From a guess inside the basin a non-redundant robot
/// needs about 5 (convergence is quadratic); a redundant robot with inconsistent encoders
/// converges linearly, still within a few tens.
pub const MAX_ITERATIONS: usize = 100;

/// An assembly mode closes chain `i` when `||P_i − B_i| − b_i| ≤ CLOSURE_TOLERANCE · b_i`.
pub const CLOSURE_TOLERANCE: f64 = 1e-9;

/// Two assembly modes are the same mode when their points `C` are at most this far apart (mm)
/// **and** their orientations at most [`ORIENTATION_TOLERANCE`] apart.
pub const POSITION_TOLERANCE: f64 = 1e-6;

/// See [`POSITION_TOLERANCE`] (rad, compared modulo 2π).
pub const ORIENTATION_TOLERANCE: f64 = 1e-9;

/// The pose [`solve`] converged to.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ForwardSolution<const M: usize> {
    /// The pose `x̂`: `(x, y)` in mm, or `(x, y, γ)` with `γ` in rad wrapped to `(−π, π]`.
    /// For a redundant robot, the least-squares pose: `x̂` minimises `‖wrap(θ − IK(x))‖` near the
    /// guess, with the declared elbows.
    pub pose: SVector<f64, M>,
    /// `ρ = ‖wrap(θ − IK(x̂))‖₂` (rad): rounding-level (~1e-15) for consistent encoders, larger
    /// when they disagree. Always rounding-level for a non-redundant robot (`N = M`).
    pub residual: f64,
    /// How many [`forward_step`](ParallelRobot::forward_step)s were taken (at least 1).
    pub iterations: usize,
}

/// One assembly mode of `assembly_modes`: a pose that closes every loop for the measured `θ`.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct AssemblyMode<const N: usize, const M: usize> {
    /// The pose: `(x, y)` in mm, or `(x, y, γ)` with `γ` in rad wrapped to `(−π, π]`.
    pub pose: SVector<f64, M>,
    /// The side of each elbow `B_i(θ_i)`: [`Elbow::Left`] when
    /// `cross(P_i − A_i, B_i − A_i) > 0`. A chain at a singularity, where both sides give the
    /// same `θ_i` (within 1e-9 rad), is reported on its declared side.
    pub elbows: [Elbow; N],
    /// Every elbow on its declared side: exactly the modes with `IK(pose) = θ` (modulo 2π).
    pub declared: bool,
}

/// Why forward kinematics failed (docs/model.md §10).
#[derive(Copy, Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ForwardError {
    /// A measured angle or a coordinate of the guess is NaN or infinite.
    NonFiniteInput,
    /// A runtime geometry value is not a finite positive length (or a base is not finite).
    InvalidGeometry {
        /// The chain's 0-based index (messages number chains from 1, as figures label `A1`, `A2`, …).
        chain: usize,
    },
    /// An iterate of [`solve`] failed [`check_pose`](ParallelRobot::check_pose): unreachable
    /// (the iteration left the workspace) or a chain singular there. Iteration 0 is the guess.
    Kinematics {
        /// The iterate (0 = the guess).
        iteration: usize,
        /// What the check found.
        error: KinematicsError,
    },
    /// An iterate of [`solve`] is at a singularity of the whole robot: `J` (nearly)
    /// rank-deficient, measured as the torque distribution does (the relative Gram determinant
    /// `κ ≤` [`RANK_TOLERANCE`], docs/model.md §4, §9), so the step is undefined. Two assembly
    /// modes merge there.
    RankDeficient {
        /// The iterate (0 = the guess).
        iteration: usize,
        /// `κ` at that iterate.
        measure: f64,
    },
    /// [`solve`] took [`MAX_ITERATIONS`] steps without meeting [`STEP_TOLERANCE`].
    NoConvergence {
        /// Steps taken.
        iterations: usize,
        /// The relative size of the last step (see [`STEP_TOLERANCE`]).
        step: f64,
        /// The residual `ρ` (rad) at the last iterate.
        residual: f64,
    },
    /// The loop equations at this `θ` do not have isolated solutions: the robot has a
    /// continuum of poses there (for example every elbow circle of a point robot is the same
    /// circle, or a pose robot's elbow triangle is congruent to its platform with equal distal
    /// links), so there is no finite list of assembly modes.
    Degenerate,
    /// The eigenvalue solver of `assembly_modes` did not converge on any of its tries (not
    /// observed; reported rather than returning a list that might miss a mode).
    RootFinding,
}

impl fmt::Display for ForwardError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ForwardError::NonFiniteInput => {
                write!(f, "a measured angle or a coordinate of the guess is not finite")
            }
            ForwardError::InvalidGeometry { chain } => {
                write!(f, "chain {} has a non-finite or non-positive length or base", chain + 1)
            }
            ForwardError::Kinematics { iteration, error } => {
                write!(f, "forward kinematics, iterate {iteration}: {error}")
            }
            ForwardError::RankDeficient { iteration, measure } => write!(
                f,
                "forward kinematics, iterate {iteration}: the robot is singular there \
                 (relative Gram determinant of J {measure:e})"
            ),
            ForwardError::NoConvergence { iterations, step, residual } => write!(
                f,
                "forward kinematics did not converge in {iterations} steps (last relative step \
                 {step:e}, residual {residual:e} rad)"
            ),
            ForwardError::Degenerate => write!(
                f,
                "the loop equations have a continuum of solutions at these angles: the \
                 assembly modes are not isolated"
            ),
            ForwardError::RootFinding => {
                write!(f, "the eigenvalue solver for the assembly modes did not converge")
            }
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for ForwardError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ForwardError::Kinematics { error, .. } => Some(error),
            _ => None,
        }
    }
}

/// `a` wrapped to `(−π, π]` (rad): `a − 2πk` for the integer `k` that lands there.
pub fn wrap_angle(a: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    let w = a - TAU * ComplexField::ceil((a - PI) / TAU);
    // Rounding can land a hair outside; fold it back.
    if w <= -PI {
        w + TAU
    } else if w > PI {
        w - TAU
    } else {
        w
    }
}

/// The residual `ρ = ‖wrap(θ − IK(x))‖₂` (rad) of the measured angles `theta` at the pose `x`,
/// with the declared elbows (docs/model.md §10). NaN where `x` is unreachable.
pub fn residual<R, const N: usize, const M: usize>(
    robot: &R,
    theta: &SVector<f64, N>,
    x: &SVector<f64, M>,
) -> f64
where
    R: ParallelRobot<N, M> + ?Sized,
{
    let ik = robot.inverse_kinematics(x);
    let mut sum = 0.0;
    for i in 0..N {
        let d = wrap_angle(theta[i] - ik[i]);
        sum += d * d;
    }
    ComplexField::sqrt(sum)
}

/// Forward kinematics by Gauss–Newton from `guess` (docs/model.md §10): iterates
/// [`forward_step`](ParallelRobot::forward_step), `x ← x + (JᵀJ)⁻¹ Jᵀ wrap(θ − IK(x))`, checking
/// every iterate, until a step is below [`STEP_TOLERANCE`] (relative) **and** the residual has
/// stopped falling (so the last step was taken at the rounding floor, one more than the
/// tolerance alone would take), at most [`MAX_ITERATIONS`] steps.
///
/// `theta` are the measured actuator angles (rad, any real values: every difference is wrapped
/// to `(−π, π]`); `guess` is a pose (mm, and rad for `γ`) in the basin of the wanted solution,
/// typically the last known pose. The result has the declared elbows (it is where `IK` matches
/// `θ`): to find the robot in another assembly mode, or without a guess, use
/// `assembly_modes`. Gauss–Newton is not damped: from a guess outside the basin of the wanted
/// pose (near a singularity, where two modes are close, the basin is small) it may converge to
/// the other mode or leave the workspace, which is reported as [`ForwardError::Kinematics`].
///
/// # The residual and inconsistent encoders
///
/// `ρ = ‖wrap(θ − IK(x̂))‖₂` in [`ForwardSolution::residual`]. To first order the encoder errors
/// `e` split into a part that moves the pose, `J J⁺ e`, and the residual `(I − J J⁺) e`, which
/// lies in the `(N − M)`-dimensional complement of the range of `J`. Consequently:
///
/// - **Not redundant (`N = M`)**: `ρ` is zero (rounding-level) for every reachable `θ`. Encoder
///   errors cannot be detected; they all go into the pose.
/// - **Redundant (`N > M`)**: with independent encoder errors of standard deviation `σ` (rad),
///   `E[ρ²] = (N − M) σ²`. For an encoder with resolution `q` (rad per count) quantisation alone
///   gives `σ = q/√12` and, since every `|e_i| ≤ q/2`, a hard bound `ρ ≤ (q/2)√N`. **Flag the
///   encoders as inconsistent when `ρ > (q/2)√N`** (never a false alarm from quantisation), or,
///   for Gaussian noise of known `σ`, when `ρ > 4σ√(N − M)` (a false alarm rate of about 1e-4
///   for one redundant actuator). Above the rounding floor of ~1e-14 rad any threshold works.
/// - A fault of size `ε` on encoder `i` alone shows as `ρ ≈ |ε| √N_ii`, with
///   `N = I − J J⁺` the null-space projector of docs/model.md §5 (its diagonal sums to
///   `N − M`): an encoder with a small `N_ii` is poorly covered by the others, and its smallest
///   detectable fault is the threshold over `√N_ii`.
///
/// # Errors
/// [`ForwardError::NonFiniteInput`] for a non-finite angle or guess;
/// [`ForwardError::Kinematics`] when the guess or an iterate fails
/// [`check_pose`](ParallelRobot::check_pose) (unreachable, a chain singular, invalid runtime
/// geometry); [`ForwardError::RankDeficient`] at an iterate where the whole robot is singular;
/// [`ForwardError::NoConvergence`] after [`MAX_ITERATIONS`] steps.
///
/// # Example
/// ```
/// use kinegen::forward::solve;
/// use kinegen::nalgebra::Vector3;
/// use kinegen::reference::R1;
/// use kinegen::ParallelRobot;
///
/// let x = Vector3::new(12.0, -7.0, 0.25);          // mm, mm, rad
/// let theta = R1.inverse_kinematics(&x);           // what the encoders read
/// let guess = x + Vector3::new(3.0, -2.0, 0.05);   // the last known pose, say
/// let found = solve(&R1, &theta, &guess)?;
/// assert!((found.pose - x).norm() < 1e-9);
/// assert!(found.residual < 1e-12 && found.iterations < 10);
/// # Ok::<(), kinegen::forward::ForwardError>(())
/// ```
pub fn solve<R, const N: usize, const M: usize>(
    robot: &R,
    theta: &SVector<f64, N>,
    guess: &SVector<f64, M>,
) -> Result<ForwardSolution<M>, ForwardError>
where
    R: ParallelRobot<N, M> + ?Sized,
    Const<M>: TaskDim,
{
    if theta.iter().chain(guess.iter()).any(|v| !v.is_finite()) {
        return Err(ForwardError::NonFiniteInput);
    }
    let chains = robot.chains();
    let reach = chains.iter().map(|c| c.proximal + c.distal).sum::<f64>() / (2 * N) as f64;
    let mut x = wrapped(*guess);
    check_iterate(robot, &x, 0)?;
    let mut rho = residual(robot, theta, &x);
    let mut step = f64::INFINITY;
    for iteration in 1..=MAX_ITERATIONS {
        let next = wrapped(robot.forward_step(theta, &x));
        if next.iter().any(|v| !v.is_finite()) {
            // `x` passed its checks, so the step itself overflowed: report `x` as singular.
            return Err(ForwardError::RankDeficient { iteration: iteration - 1, measure: 0.0 });
        }
        step = relative_step(&next, &x, reach);
        check_iterate(robot, &next, iteration)?;
        let rho_next = residual(robot, theta, &next);
        let falling = rho_next < rho;
        x = next;
        rho = rho_next;
        if step <= STEP_TOLERANCE && !falling {
            return Ok(ForwardSolution { pose: x, residual: rho, iterations: iteration });
        }
    }
    Err(ForwardError::NoConvergence { iterations: MAX_ITERATIONS, step, residual: rho })
}

/// `x` with its orientation (if any) wrapped to `(−π, π]`.
fn wrapped<const M: usize>(mut x: SVector<f64, M>) -> SVector<f64, M> {
    if M == 3 {
        x[2] = wrap_angle(x[2]);
    }
    x
}

/// `sqrt(|Δx, Δy|² / L² + Δγ²)`, the orientation difference taken modulo 2π.
fn relative_step<const M: usize>(a: &SVector<f64, M>, b: &SVector<f64, M>, reach: f64) -> f64 {
    let (dx, dy) = ((a[0] - b[0]) / reach, (a[1] - b[1]) / reach);
    let dg = if M == 3 { wrap_angle(a[2] - b[2]) } else { 0.0 };
    ComplexField::sqrt(dx * dx + dy * dy + dg * dg)
}

/// [`check_pose`](ParallelRobot::check_pose) and the rank of `J` at an iterate of [`solve`].
fn check_iterate<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    iteration: usize,
) -> Result<(), ForwardError>
where
    R: ParallelRobot<N, M> + ?Sized,
{
    robot.check_pose(x).map_err(|error| match error {
        KinematicsError::InvalidGeometry { chain } => ForwardError::InvalidGeometry { chain },
        error => ForwardError::Kinematics { iteration, error },
    })?;
    let measure = rank_measure(robot, x);
    if measure.is_nan() || measure <= RANK_TOLERANCE {
        return Err(ForwardError::RankDeficient { iteration, measure });
    }
    Ok(())
}

/// The relative Gram determinant `κ` of `J` at `x`, as [`RANK_TOLERANCE`] defines it (the
/// measure `distribute` checks).
fn rank_measure<R, const N: usize, const M: usize>(robot: &R, x: &SVector<f64, M>) -> f64
where
    R: ParallelRobot<N, M> + ?Sized,
{
    crate::task::rank_measure(&robot.jacobian(x), crate::task::length_scale(robot, x))
}
