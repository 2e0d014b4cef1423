//! Torque distribution for redundantly actuated robots (docs/model.md §5, §9, §11): which
//! actuator torques `τ` balance an end-effector load `F = Jᵀτ` when there are more actuators than
//! task dimensions.
//!
//! Every solution is `τ = τ_m + N Z` (the paper's Eq. (10)): the minimum-norm torques plus a
//! null-space term that changes nothing at the end-effector. The methods differ in `Z`
//! ([`Method`]): minimum norm, the paper's weighted pseudo-inverse and geometric method, the exact
//! min-max, and with actuator ratings the exact min-max of the utilisation, the preload and the
//! stiffest torques.
//!
//! The module has two layers, each with one rule:
//!
//! - [`kernel`]: the solvers on a Jacobian. **Unchecked**: they take `J` (and the load, the
//!   ratings), never a robot, return plain numbers (no `Result`), are branch-free and generic
//!   over [`Real`](crate::Real) where the method allows it, so they run on SIMD lanes; a
//!   non-finite or singular input gives non-finite output. Names are nouns: what they compute
//!   (`min_norm`, `min_max`, `wrench_inradius`).
//! - The robot-level verbs: [`distribute`], and the methods of a [`Distributor`] (a robot with
//!   its actuator limits: **the robot's declared [`ratings`](crate::ParallelRobot::ratings) by
//!   default**, overridden with [`Distributor::with_ratings`]). **Checked**: they take the robot,
//!   the pose and the load, check the input, the pose and the rank of `J`, and return one result
//!   type, [`Distribution`] (the torques, the utilisation where ratings are known, the stiffness
//!   where asked), or a typed [`DistributionError`]. Every `Ok` balances the load to
//!   [`BALANCE_TOLERANCE`]. Names are verbs: `distribute`, `preload`, `stiffen`.
//!
//! Both tasks share one generic API over the task dimension `M` ([`TaskDim`])
//! and any chain count `N ≥ M` (`N = M` is not redundant: every method returns the unique
//! `J⁻ᵀF`).
//! - Point task, `M = 2` (`ParallelRobot<N, 2>`): `F = (F_x, F_y)` in N, `J` in 1/mm.
//! - Pose task, `M = 3` (`ParallelRobot<N, 3>`): the wrench `W = (F_x, F_y, M_z)` in N, N, N·mm,
//!   `J` (row `i` = `[s_x, s_y, cross(q_i, s_i)] / r_i`) in [1/mm, 1/mm, 1]. The moment `M_z` is
//!   taken **about the moving point `C`** (the platform's reference point), not the fixed
//!   origin: `W = Jᵀτ` holds in that convention (about the origin add `cross(C, F)` to `M_z`).
//!   The paper's geometric method is defined for the point task only.
//!
//! `τ` is in N·mm in both. All linear solves go through one Householder QR factorisation of `J`
//! and one step of iterative refinement, never the Gram matrix `JᵀJ` (docs/model.md §5).
//!
//! ```
//! use kinegen::distribution::{distribute, Distributor, Method};
//! use kinegen::nalgebra::{Vector2, Vector3};
//! use kinegen::reference::R0;
//!
//! let (x, f) = (R0::CENTROID, Vector2::new(1.0, 1.0)); // mm, N
//! let d = distribute(&R0, &x, &f, Method::MinMax)?; // N·mm
//! assert!(d.utilisation.is_none()); // R0 declares no ratings
//! // The same robot with 300 N·mm actuators: every result reports its utilisation.
//! let rated = Distributor::new(&R0).with_ratings(Vector3::repeat(300.0));
//! let r = rated.distribute(&x, &f, Method::RatedMinMax)?;
//! assert!(r.utilisation.unwrap() < 0.5);
//! # Ok::<(), kinegen::distribution::DistributionError>(())
//! ```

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
mod robot;
mod stiffest;
mod task;

use nalgebra::{Const, SMatrix, SVector};

use crate::task::TaskDim;
use crate::ParallelRobot;

pub use error::{DistributionError, BALANCE_TOLERANCE};
pub use limits::{Infeasibility, Limits, Preload};
#[cfg(feature = "alloc")]
pub use polygon::WrenchPolygon;
pub use rated::Rated;
pub use robot::{distribute, Distribution, Distributor, Stiffness};
pub use stiffest::StiffnessTarget;

pub mod kernel {
    //! The solvers on a Jacobian: unchecked, no `Result`, generic over the scalar where the method
    //! allows (see the [module](super) docs for the rule). The checked, robot-level verbs are
    //! [`distribute`](super::distribute) and the methods of [`Distributor`](super::Distributor).
    //!
    //! | kernel | chooses | optimises | paper |
    //! |---|---|---|---|
    //! | [`min_norm`] | `Z = 0` | `‖τ‖₂` | Eq. (10), first term |
    //! | [`weighted_pseudo_inverse`] | weights `w` | `Σ w_i τ_i²` | Eq. (11) |
    //! | [`paper_weighted`] | `w = \|τ_m\|` | (heuristic) | Eq. (11), Sec. 4 |
    //! | [`geometric`] | a virtual geometry | (heuristic) | Sec. 3.2 (point task only) |
    //! | [`geometric_reading`] | another reading of it ([`GeometricReading`]) | (heuristic) | Sec. 3.2 |
    //! | [`min_max`] | the L∞ optimum | `max_i \|τ_i\|` exactly | Eq. (17), Table I |
    //! | [`rated_min_max`] | the L∞ optimum of `τ_i / τmax_i` | the utilisation exactly | — |
    //!
    //! and the measures [`max_abs`], [`utilisation`], [`wrench_inradius`],
    //! [`wrench_inradius_at_moment`], the exact wrench polygons [`wrench_polygon`] and
    //! [`wrench_polygon_at_moment`] (`alloc`), the null-space helpers and [`internal_force_signs`].
    //!
    //! [`min_norm`] and [`min_max`] are the real-time hot path: straight-line, allocation-free and
    //! generic over [`Real`](crate::Real), so they run on SIMD lanes (`simba::simd::WideF64x4`);
    //! that holds for `M = 3` too, including the degenerate case of [`min_max`]. The weighted
    //! methods are branch-free as well; [`geometric`] branches and takes scalar `RealField` types.
    //! A NaN or infinite input reaches every output (NaN in, NaN out, lane by lane on SIMD types,
    //! so lanes can be masked by non-finiteness).

    pub use super::geometric::{
        geometric, geometric_reading, geometric_selection, GeometricReading,
    };
    pub use super::limits::internal_force_signs;
    pub use super::linear::{
        max_abs, min_norm, null_space_basis, null_space_projector, null_vector, paper_weighted,
        weighted_pseudo_inverse,
    };
    pub use super::min_max::{min_max, min_max_value};
    #[cfg(feature = "alloc")]
    pub use super::polygon::{wrench_polygon, wrench_polygon_at_moment};
    pub use super::rated::{
        rated_min_max, utilisation, wrench_inradius, wrench_inradius_at_moment,
    };
}

#[doc(hidden)]
pub mod __at_jacobian {
    //! The preload of [`Distributor::preload`](super::Distributor::preload) on a given `J` (the same checks of the limits and
    //! the same solver), for the project's own tests and benchmarks, which compare it with
    //! independent linear-programme solvers on random Jacobians. Not a stable API.

    pub use super::limits::preloaded as preload;
}

/// A distribution method of [`distribute`] and [`Distributor::distribute`] (docs/model.md §8).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// [`kernel::min_norm`]: `τ = J (JᵀJ)⁻¹ F`, the smallest Euclidean norm.
    MinNorm,
    /// [`kernel::paper_weighted`]: the paper's weighted pseudo-inverse with `W = diag|τ_m|`.
    /// For other weights use [`Distributor::distribute_weighted`].
    WeightedPseudoInverse,
    /// [`kernel::geometric`]: the paper's proposed method (Sec. 3.2, read as "interpretation A"
    /// of docs/model.md §5). Point task only: [`DistributionError::Unsupported`] on a pose robot.
    Geometric,
    /// [`kernel::min_max`]: the exact minimum of `max_i |τ_i|`.
    MinMax,
    /// [`kernel::rated_min_max`] with the [`Distributor`]'s ratings (the robot's declared
    /// [`ratings`](ParallelRobot::ratings) unless overridden): the exact minimum of the
    /// utilisation `max_i |τ_i| / τmax_i` (docs/model.md §11). [`DistributionError::NoRatings`]
    /// without ratings. The optimum is returned also when it overloads an actuator
    /// (`utilisation > 1`; the margin `1/u` says by how much the load must shrink): a caller
    /// sizing motors or scaling a trajectory needs the number. [`Distributor::preload`] enforces
    /// the ratings instead.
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

/// `J` at the finite pose `x` after the pose and rank checks of the verbs.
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
    error::check_rank(&j, crate::task::length_scale(robot, x))?;
    Ok(j)
}
