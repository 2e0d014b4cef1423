//! The typed failures of the checked distribution entry points.

use core::fmt;

use nalgebra::{ComplexField, SMatrix, SVector};

use super::{Infeasibility, Method};
use crate::task::{rank_measure, RANK_TOLERANCE};
use crate::KinematicsError;

/// Every `Ok` of [`distribute`](super::distribute) and
/// [`Distributor::distribute_weighted`](super::Distributor::distribute_weighted) balances the load to this relative
/// tolerance: `‖Jᵀτ − F‖₂ ≤ BALANCE_TOLERANCE · ‖F‖₂`, with `J` the robot's
/// [`jacobian`](crate::ParallelRobot::jacobian) at the pose and `Jᵀτ − F` evaluated **exactly**
/// (docs/model.md §5). For the pose task the norm is taken on `W = (F_x, F_y, M_z)` as given (N,
/// N, N·mm).
///
/// The check evaluates the residual with compensated dot products (`TwoProduct`/`TwoSum`, the
/// `Dot2` of Ogita, Rump and Oishi), whose error is at most `u |r_p| + γ_{N+1}² a_p` with
/// `a_p = |F_p| + Σ_i |J_ip| |τ_i|` (`u = ε/2`), and adds that bound, so the guarantee holds for the
/// exact residual, not for one rounded evaluation of it. Evaluated once in plain `f64` (any
/// order), the residual can read up to `γ_{N+1} ‖a‖` more, the rounding of `Jᵀτ` itself.
///
/// Why `1e-10` and not a bound tied to `cond(J)`: the solvers work on QR factors and refine once,
/// which leaves a residual of a few `ε · ‖a‖` (the rounding of `τ` itself), and `‖a‖ / ‖F‖`, the
/// amount by which the torques cancel, is at most about `√(2N) · cond(J)` for minimum norm and
/// exact min-max in the point task; below the rank threshold (`cond(J) ≲ 2·10⁴`) that is
/// `≲ 10⁻¹¹ · ‖F‖`, a hundred times inside the tolerance. A fixed tolerance is then a promise a
/// caller can use; what does not meet it (torques that cancel by more than about `10⁵`, which the
/// weighted and geometric methods can produce, and the pose task near its rank threshold, where
/// the moment column adds the attachment radius to the cancellation) is reported as
/// [`DistributionError::IllConditioned`] instead of returned.
pub const BALANCE_TOLERANCE: f64 = 1e-10;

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
    /// A weight given to [`Distributor::distribute_weighted`](super::Distributor::distribute_weighted) is not a finite
    /// positive number.
    InvalidWeight {
        /// The chain's 0-based index (messages number chains from 1, as figures label `A1`, `A2`, …).
        chain: usize,
    },
    /// Every check passed but a result still overflowed to a non-finite number.
    NonFiniteResult,
    /// The torques do not balance the load to [`BALANCE_TOLERANCE`]: they cancel each other so
    /// much (`Σ_i |τ_i| |J_i|` far above `|F|`) that rounding in `f64` leaves a visible residual
    /// in `Jᵀτ = F` (docs/model.md §5). Happens near the rank threshold and, for the weighted and
    /// geometric methods, where their weights or virtual geometry ask for large opposing torques.
    IllConditioned {
        /// The certified relative residual `‖Jᵀτ − F‖ / ‖F‖` (above [`BALANCE_TOLERANCE`], or
        /// NaN if it could not be evaluated).
        residual: f64,
        /// The cancellation `‖a‖ / ‖F‖`, `a_p = |F_p| + Σ_i |J_ip| |τ_i|`: how many times larger
        /// than the load the terms of `Jᵀτ` are (at least 1).
        cancellation: f64,
    },
    /// [`Method::RatedMinMax`] on a robot that declares no
    /// [`ratings`](crate::ParallelRobot::ratings).
    NoRatings,
    /// A rating in [`Limits`](super::Limits) is not a finite positive number.
    InvalidRating {
        /// The chain's 0-based index (messages number chains from 1, as figures label `A1`, `A2`, …).
        chain: usize,
    },
    /// A preload in [`Limits`](super::Limits) has a sign other than `±1` or a magnitude that is
    /// negative or not finite.
    InvalidPreload {
        /// The chain's 0-based index (messages number chains from 1, as figures label `A1`, `A2`, …).
        chain: usize,
    },
    /// An actuator stiffness given to [`Distributor::stiffen`](super::Distributor::stiffen) is negative or not finite.
    InvalidStiffness {
        /// The chain's 0-based index (messages number chains from 1, as figures label `A1`, `A2`, …).
        chain: usize,
    },
    /// No torques balance the load within the [`Limits`](super::Limits) (docs/model.md §11).
    Infeasible {
        /// Which requirement cannot be met.
        cause: Infeasibility,
        /// The largest `α ∈ [0, 1]` for which the preload `α τpre` (same signs) is feasible
        /// with the ratings; 0 when no preload was asked for, or when even the signs alone
        /// (`α = 0`) cannot be kept within the ratings.
        preload_scale: f64,
        /// `1 / u*` of the rated min-max torques without preload: the factor by which the load
        /// may grow before the ratings alone fail (below 1: they already do).
        load_margin: f64,
    },
    /// The null space has `null_dim ≥ 2` dimensions and the problem needs the linear-programme
    /// solver, which this build leaves out (enable the `lp` feature).
    NeedsSolver {
        /// `N − M`.
        null_dim: usize,
    },
    /// The linear-programme solver gave up (a numerical failure it could not recover from).
    SolverFailed,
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
                write!(f, "the weight of chain {} is not a finite positive number", chain + 1)
            }
            DistributionError::NonFiniteResult => write!(f, "a torque is not finite"),
            DistributionError::IllConditioned { residual, cancellation } => write!(
                f,
                "the torques balance the load only to a relative {residual:e} (the torques \
                 cancel by a factor {cancellation:e}): the pose is too ill-conditioned"
            ),
            DistributionError::NoRatings => write!(
                f,
                "the rated-min-max method needs actuator ratings: declare `rating = ..` on every \
                 chain, or pass ratings to `distribute_rated`"
            ),
            DistributionError::InvalidRating { chain } => {
                write!(f, "the rating of chain {} is not a finite positive number", chain + 1)
            }
            DistributionError::InvalidPreload { chain } => write!(
                f,
                "the preload of chain {} needs a sign of +1 or -1 and a finite magnitude >= 0",
                chain + 1
            ),
            DistributionError::InvalidStiffness { chain } => {
                write!(f, "the actuator stiffness of chain {} is negative or not finite", chain + 1)
            }
            DistributionError::Infeasible { cause, preload_scale, load_margin } => write!(
                f,
                "{cause} (largest feasible preload scale {preload_scale}, load margin \
                 {load_margin})"
            ),
            DistributionError::NeedsSolver { null_dim } => write!(
                f,
                "a null space of {null_dim} dimensions needs the linear-programme solver (the \
                 `lp` feature of kinegen)"
            ),
            DistributionError::SolverFailed => write!(f, "the linear-programme solver failed"),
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
    let measure = rank_measure(j, length);
    // A NaN measure (a zero Jacobian) counts as rank-deficient too.
    if measure.is_nan() || measure <= RANK_TOLERANCE {
        return Err(DistributionError::RankDeficient { measure });
    }
    Ok(())
}

/// `Err(NonFiniteInput)` unless every coordinate of the pose `x` and the load `f` is finite: the
/// first check of every checked entry point.
pub(super) fn finite_input<const M: usize>(
    x: &SVector<f64, M>,
    f: &SVector<f64, M>,
) -> Result<(), DistributionError> {
    if x.iter().chain(f.iter()).all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(DistributionError::NonFiniteInput)
    }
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

/// `Ok(tau)` if `tau` balances `f` on `j` to [`BALANCE_TOLERANCE`], the exact residual certified as
/// documented there; otherwise [`DistributionError::IllConditioned`].
pub(super) fn balanced<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    f: &SVector<f64, M>,
    tau: SVector<f64, N>,
) -> Result<SVector<f64, N>, DistributionError> {
    let u = f64::EPSILON / 2.0;
    let terms = (N + 1) as f64;
    let gamma = terms * u / (1.0 - terms * u);
    let (mut residual, mut amplitude, mut load) = (0.0, 0.0, 0.0);
    for p in 0..M {
        // r_p = F_p − Σ_i J_ip τ_i, compensated (Dot2): the sum s, its error c.
        let (mut s, mut c) = (f[p], 0.0);
        let mut a = ComplexField::abs(f[p]);
        for i in 0..N {
            let (prod, err) = two_product(-j[(i, p)], tau[i]);
            let (sum, carry) = two_sum(s, prod);
            s = sum;
            c += carry + err;
            a += ComplexField::abs(prod);
        }
        let r = s + c;
        residual += r * r;
        amplitude += a * a;
        load += f[p] * f[p];
    }
    let (residual, amplitude, load) =
        (ComplexField::sqrt(residual), ComplexField::sqrt(amplitude), ComplexField::sqrt(load));
    // |r_p| ≤ (|r̂_p| + γ² a_p) / (1 − u); the factor 1 + 1e-12 covers that and the rounding of
    // the norms here (each a relative few ε).
    let certified = (residual + gamma * gamma * amplitude) * (1.0 + 1e-12);
    // Written so that NaN fails.
    if certified <= BALANCE_TOLERANCE * load {
        Ok(tau)
    } else {
        Err(DistributionError::IllConditioned {
            residual: certified / load,
            cancellation: amplitude / load,
        })
    }
}

/// `a · b = p + e` exactly (Dekker's product with Veltkamp's split; no FMA needed, so it is the
/// same with and without `std`). Exact unless `|a|` or `|b|` exceeds about `1e300`.
fn two_product(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    let e = al * bl - (((p - ah * bh) - al * bh) - ah * bl);
    (p, e)
}

/// `a = h + l` with `h` holding the upper 26 bits of the significand.
fn split(a: f64) -> (f64, f64) {
    let t = 134_217_729.0 * a; // 2^27 + 1
    let h = t - (t - a);
    (h, a - h)
}

/// `a + b = s + e` exactly (Knuth's TwoSum).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}
