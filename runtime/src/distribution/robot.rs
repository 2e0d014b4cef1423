//! The checked, robot-level layer: [`Distributor`] (a robot with its actuator limits) and its
//! verbs, all returning one [`Distribution`].

use nalgebra::{Const, SMatrix, SVector};

use super::error::{self, DistributionError};
use super::geometric::geometric;
use super::limits::{Admissible, Limits, Preload};
use super::linear::{min_norm, paper_weighted, weighted_pseudo_inverse};
use super::min_max::min_max;
use super::rated::{rated_min_max, utilisation, wrench_inradius, wrench_inradius_at_moment};
use super::stiffest::{stiffest, StiffnessTarget};
use super::task::retype;
use super::{checked_jacobian, Method};
use crate::task::TaskDim;
use crate::ParallelRobot;

/// What every robot-level verb returns: the torques, and what is known about them.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Distribution<const N: usize, const M: usize> {
    /// The actuator torques `τ` (N·mm); they balance the load to
    /// [`BALANCE_TOLERANCE`](super::BALANCE_TOLERANCE).
    pub tau: SVector<f64, N>,
    /// `u = max_i |τ_i| / τmax_i` (dimensionless) when the [`Distributor`] has ratings: at most
    /// 1 when every actuator is within its rating. `None` without ratings.
    pub utilisation: Option<f64>,
    /// The exact stiffness at these torques, for [`Distributor::stiffen`]; `None` otherwise.
    pub stiffness: Option<Stiffness<M>>,
}

impl<const N: usize, const M: usize> Distribution<N, M> {
    /// The load margin `1 / u`: the factor by which the load may grow (same direction) before
    /// an actuator saturates at these torques; `None` without ratings, infinite for a zero load.
    pub fn margin(&self) -> Option<f64> {
        self.utilisation.map(|u| 1.0 / u)
    }

    /// `max_i |τ_i|` (N·mm), the peak torque.
    pub fn peak(&self) -> f64 {
        self.tau.amax()
    }
}

/// The exact Cartesian stiffness of [`Distributor::stiffen`]'s torques and the value of its
/// target.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Stiffness<const M: usize> {
    /// `K = Jᵀ diag(k) J + Σ_i τ_i ∂(J_iᵀ)/∂x` (N/mm, …) at the chosen torques.
    pub matrix: SMatrix<f64, M, M>,
    /// The target's value at them: `λ_min` (of the scaled `K` for
    /// [`StiffnessTarget::ScaledMinEigenvalue`]) or `vᵀKv` for a direction.
    pub value: f64,
}

/// A robot with the limits its actuators have: the ratings `τmax` (N·mm) and, optionally, an
/// anti-backlash preload. The checked, robot-level verbs of the distribution are its methods.
///
/// [`Distributor::new`] takes the robot's declared [`ratings`](ParallelRobot::ratings) (a TOML
/// or derive robot with `rating = ..` on every chain) or none; [`with_ratings`](Self::with_ratings)
/// overrides them. With ratings every [`Distribution`] reports its utilisation, and the rated
/// verbs ([`Method::RatedMinMax`], [`preload`](Self::preload), [`stiffen`](Self::stiffen),
/// [`wrench_inradius`](Self::wrench_inradius)) use them; without, those return
/// [`DistributionError::NoRatings`].
///
/// Every verb checks, in order: the input finite, the limits valid, the method defined for the
/// task, the pose reachable and no chain singular ([`ParallelRobot::check_pose`]), `J` finite
/// and `Jᵀ` of full rank (the relative Gram determinant above
/// [`RANK_TOLERANCE`](crate::task::RANK_TOLERANCE)); then evaluates the kernel on `J`, checks
/// that every torque is finite and certifies that the torques balance the load: **every `Ok`
/// satisfies `‖Jᵀτ − F‖ ≤ BALANCE_TOLERANCE · ‖F‖`** for the exact residual (see
/// [`BALANCE_TOLERANCE`](super::BALANCE_TOLERANCE); docs/model.md §5). The torques are those of
/// the kernel, bit for bit.
///
/// # Example
/// ```
/// use kinegen::distribution::{Distributor, Method, StiffnessTarget};
/// use kinegen::distribution::kernel::internal_force_signs;
/// use kinegen::nalgebra::{Vector2, Vector3};
/// use kinegen::reference::R0;
/// use kinegen::ParallelRobot;
///
/// let (x, f) = (R0::CENTROID, Vector2::new(1.0, 1.0)); // mm, N
/// let motors = Distributor::new(&R0).with_ratings(Vector3::repeat(300.0)); // N·mm
/// let rated = motors.distribute(&x, &f, Method::RatedMinMax)?;
/// assert!(rated.margin().unwrap() > 2.0); // F = [1, 1] N is light here
///
/// // A preload of 5 N·mm that keeps every torque negative, and the stiffest such torques.
/// let [_, s] = internal_force_signs(&R0.jacobian(&x)).unwrap();
/// let motors = motors.with_preload(s, Vector3::repeat(5.0));
/// let least = motors.preload(&x, &f)?; // least utilisation
/// let k = Vector3::repeat(1e3); // N·mm/rad
/// let best = motors.stiffen(&x, &f, &k, StiffnessTarget::MinEigenvalue)?;
/// let lambda = |tau| R0.stiffness(&x, tau, &k).symmetric_eigenvalues().min();
/// assert!(best.stiffness.unwrap().value > lambda(&least.tau)); // N/mm: stiffer
/// assert!((0..3).all(|i| s[i] * best.tau[i] >= 5.0 - 1e-9));
/// # Ok::<(), kinegen::distribution::DistributionError>(())
/// ```
#[derive(Copy, Clone, Debug)]
pub struct Distributor<'r, R: ?Sized, const N: usize, const M: usize> {
    robot: &'r R,
    ratings: Option<SVector<f64, N>>,
    preload: Option<Preload<N>>,
}

impl<'r, R, const N: usize, const M: usize> Distributor<'r, R, N, M>
where
    R: ParallelRobot<N, M> + ?Sized,
    Const<M>: TaskDim,
{
    /// `robot` with its declared ratings (none if it declares none) and no preload.
    pub fn new(robot: &'r R) -> Self {
        Distributor { robot, ratings: robot.ratings(), preload: None }
    }

    /// The same robot with the ratings `tau_max` (N·mm) instead of the declared ones.
    pub fn with_ratings(self, tau_max: SVector<f64, N>) -> Self {
        Distributor { ratings: Some(tau_max), ..self }
    }

    /// The same robot and ratings with the anti-backlash preload `s_i τ_i ≥ τpre_i` (`signs`
    /// each exactly `±1`, `torque` in N·mm, each `≥ 0`), which [`preload`](Self::preload) and
    /// [`stiffen`](Self::stiffen) enforce. For a one-dimensional null space
    /// [`internal_force_signs`](super::kernel::internal_force_signs) gives the two sign patterns
    /// it can push.
    pub fn with_preload(self, signs: SVector<f64, N>, torque: SVector<f64, N>) -> Self {
        Distributor { preload: Some(Preload { signs, torque }), ..self }
    }

    /// The same robot with the ratings and preload of `limits` (checked by every verb).
    pub fn with_limits(self, limits: Limits<N>) -> Self {
        Distributor { ratings: Some(limits.tau_max), preload: limits.preload, ..self }
    }

    /// The robot.
    pub fn robot(&self) -> &'r R {
        self.robot
    }

    /// The ratings `τmax` (N·mm) the verbs use, if any.
    pub fn ratings(&self) -> Option<SVector<f64, N>> {
        self.ratings
    }

    /// The ratings and preload as [`Limits`], checked.
    fn limits(&self) -> Result<Limits<N>, DistributionError> {
        let limits = Limits {
            tau_max: self.ratings.ok_or(DistributionError::NoRatings)?,
            preload: self.preload,
        };
        limits.check()?;
        Ok(limits)
    }

    /// The checked ratings, if any.
    fn checked_ratings(&self) -> Result<Option<SVector<f64, N>>, DistributionError> {
        match self.ratings {
            Some(r) => Limits::new(r).check().map(|()| Some(r)),
            None => Ok(None),
        }
    }

    /// `tau` balanced and finite, with its utilisation under the ratings.
    fn finish(
        &self,
        j: &SMatrix<f64, N, M>,
        w: &SVector<f64, M>,
        tau: SVector<f64, N>,
        ratings: Option<SVector<f64, N>>,
    ) -> Result<Distribution<N, M>, DistributionError> {
        let tau = error::balanced(j, w, error::finite(tau)?)?;
        Ok(Distribution {
            tau,
            utilisation: ratings.map(|r| utilisation(&tau, &r)),
            stiffness: None,
        })
    }

    /// The torques (N·mm) that balance the load `w` at the pose `x` by `method`, checked.
    ///
    /// Point task (`R: ParallelRobot<N, 2>`): `x = (x, y)` in mm, `w = F = (F_x, F_y)` in N.
    /// Pose task (`R: ParallelRobot<N, 3>`): `x = X = (x, y, γ)` in mm, mm, rad and
    /// `w = W = (F_x, F_y, M_z)` in N, N, N·mm, the moment about the moving point `C`.
    ///
    /// # Errors
    /// [`DistributionError::NonFiniteInput`] for a NaN or infinite coordinate of `x` or `w`,
    /// [`DistributionError::InvalidRating`] for a rating that is not a finite positive number,
    /// [`DistributionError::NoRatings`] for [`Method::RatedMinMax`] without ratings,
    /// [`DistributionError::Unsupported`] for [`Method::Geometric`] on a pose robot,
    /// [`DistributionError::Kinematics`] when the pose fails [`ParallelRobot::check_pose`],
    /// [`DistributionError::RankDeficient`] when `Jᵀ` is (nearly) rank-deficient (all distal
    /// lines nearly parallel, or for the pose task nearly concurrent),
    /// [`DistributionError::NonFiniteResult`] if a torque still overflows, and
    /// [`DistributionError::IllConditioned`] if the torques do not meet the balance tolerance.
    pub fn distribute(
        &self,
        x: &SVector<f64, M>,
        w: &SVector<f64, M>,
        method: Method,
    ) -> Result<Distribution<N, M>, DistributionError> {
        error::finite_input(x, w)?;
        let ratings = self.checked_ratings()?;
        // `M` is a compile-time constant: the paper's method needs the point task's geometry.
        if method == Method::Geometric && M != 2 {
            return Err(DistributionError::Unsupported { method, task_dim: M });
        }
        if method == Method::RatedMinMax && ratings.is_none() {
            return Err(DistributionError::NoRatings);
        }
        let robot = self.robot;
        let j = checked_jacobian(robot, x)?;
        let tau = match method {
            Method::RatedMinMax => {
                rated_min_max(&j, w, &ratings.unwrap_or_else(SVector::zeros)).tau
            }
            Method::MinNorm => min_norm(&j, w),
            Method::WeightedPseudoInverse => paper_weighted(&j, w),
            Method::MinMax => min_max(&j, w),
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
                geometric(&retype(&j), &retype(w), &phi, &u, &a)
            }
        };
        self.finish(&j, w, tau, ratings)
    }

    /// [`weighted_pseudo_inverse`](super::kernel::weighted_pseudo_inverse) with the weights
    /// `weights` (each finite and positive; the smallest `Σ w_i τ_i²`), checked like
    /// [`distribute`](Self::distribute).
    ///
    /// # Errors
    /// As [`distribute`](Self::distribute), and [`DistributionError::InvalidWeight`] for a
    /// weight that is not a finite positive number.
    pub fn distribute_weighted(
        &self,
        x: &SVector<f64, M>,
        w: &SVector<f64, M>,
        weights: &SVector<f64, N>,
    ) -> Result<Distribution<N, M>, DistributionError> {
        if let Some(chain) = weights.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(DistributionError::InvalidWeight { chain });
        }
        error::finite_input(x, w)?;
        let ratings = self.checked_ratings()?;
        let j = checked_jacobian(self.robot, x)?;
        self.finish(&j, w, weighted_pseudo_inverse(&j, w, weights), ratings)
    }

    /// The torques of least utilisation among those that balance `w` at `x` **within** the
    /// ratings and the preload, if one was given (docs/model.md §11): the admissible set
    /// `{τ : Jᵀτ = W, |τ_i| ≤ τmax_i, s_i τ_i ≥ τpre_i}` is `τ_r + B t`, with `τ_r` the rated
    /// min-max torques and `B` a basis of the null space of `Jᵀ`; closed-form for a null space of
    /// one dimension, a linear programme (the `lp` feature) for more. Without a preload it is the
    /// rated min-max, with an error instead of an overloaded `Ok`.
    ///
    /// # Errors
    /// As [`distribute`](Self::distribute); [`DistributionError::NoRatings`] without ratings,
    /// [`DistributionError::InvalidPreload`] for a sign other than `±1` or a negative preload,
    /// [`DistributionError::Infeasible`] when no admissible torques exist, with the cause, the
    /// largest feasible scale of the preload and the load margin;
    /// [`DistributionError::NeedsSolver`] for `N − M ≥ 2` without the `lp` feature, and
    /// [`DistributionError::SolverFailed`] if the solver gives up.
    pub fn preload(
        &self,
        x: &SVector<f64, M>,
        w: &SVector<f64, M>,
    ) -> Result<Distribution<N, M>, DistributionError> {
        error::finite_input(x, w)?;
        let limits = self.limits()?;
        let j = checked_jacobian(self.robot, x)?;
        let r = Admissible::new(&j, w, &limits)?.least_utilisation()?;
        self.finish(&j, w, r.tau, Some(limits.tau_max))
    }

    /// The stiffest admissible torques: among the torques [`preload`](Self::preload) admits,
    /// the ones maximising `target` of the exact stiffness
    /// `K = Jᵀ diag(k) J + Σ_i τ_i ∂(J_iᵀ)/∂x` of the robot's generated
    /// [`stiffness`](ParallelRobot::stiffness), with actuator stiffnesses `k` (N·mm/rad). The
    /// result carries `K` and the target's value.
    ///
    /// `K` is affine in the torques, so over the admissible set `λ_min(K)` is concave and `vᵀKv`
    /// linear: the problem is convex (docs/model.md §11). With a one-dimensional null space it is
    /// closed-form (point task) or a golden-section search to a relative `1e-13` of the interval
    /// (pose task); with more (feature `lp`) a linear programme for a direction and a
    /// cutting-plane method for `λ_min`, which costs tens of milliseconds for five chains: plan
    /// with it, do not call it per control tick. Where the objective is flat the
    /// least-utilisation torques are kept.
    ///
    /// # Errors
    /// As [`preload`](Self::preload), and [`DistributionError::InvalidStiffness`] for an
    /// actuator stiffness that is negative or not finite.
    pub fn stiffen(
        &self,
        x: &SVector<f64, M>,
        w: &SVector<f64, M>,
        k: &SVector<f64, N>,
        target: StiffnessTarget<M>,
    ) -> Result<Distribution<N, M>, DistributionError> {
        let limits = self.limits()?;
        let s = stiffest(self.robot, x, w, k, &limits, target)?;
        Ok(Distribution {
            tau: s.tau,
            utilisation: Some(s.utilisation),
            stiffness: Some(Stiffness { matrix: s.stiffness, value: s.value }),
        })
    }

    /// The inradius of the exact wrench capability at `x` under the ratings: the largest load
    /// (N; for the pose task the largest force with `M_z = 0`, see
    /// [`wrench_inradius_at_moment`](Self::wrench_inradius_at_moment)) the actuators hold in
    /// every direction (docs/model.md §11).
    ///
    /// # Errors
    /// [`DistributionError::NonFiniteInput`], [`DistributionError::NoRatings`],
    /// [`DistributionError::InvalidRating`], and the pose and rank errors of
    /// [`distribute`](Self::distribute).
    pub fn wrench_inradius(&self, x: &SVector<f64, M>) -> Result<f64, DistributionError> {
        self.wrench_inradius_at_moment(x, 0.0)
    }

    /// The inradius (N) of the force slice at the moment `mz` (N·mm about `C`) of the pose
    /// task's wrench capability; for the point task `mz` must be 0 and this is
    /// [`wrench_inradius`](Self::wrench_inradius).
    ///
    /// # Errors
    /// As [`wrench_inradius`](Self::wrench_inradius); [`DistributionError::NonFiniteInput`]
    /// also for a non-finite or, on a point robot, non-zero `mz`.
    pub fn wrench_inradius_at_moment(
        &self,
        x: &SVector<f64, M>,
        mz: f64,
    ) -> Result<f64, DistributionError> {
        if !mz.is_finite() || (M == 2 && mz != 0.0) {
            return Err(DistributionError::NonFiniteInput);
        }
        error::finite_input(x, &SVector::zeros())?;
        let tau_max = self.checked_ratings()?.ok_or(DistributionError::NoRatings)?;
        let j = checked_jacobian(self.robot, x)?;
        // `M` is 2 or 3 (`TaskDim`): restate J as the kernel's type.
        let r = if M == 2 {
            wrench_inradius::<f64, N>(&retype(&j), &tau_max)
        } else {
            wrench_inradius_at_moment::<f64, N>(&retype(&j), &tau_max, mz)
        };
        if r.is_finite() {
            Ok(r)
        } else {
            Err(DistributionError::NonFiniteResult)
        }
    }
}

/// The torques that balance the load `w` at the pose `x` by `method`:
/// [`Distributor::new`]`(robot).`[`distribute`](Distributor::distribute)`(x, w, method)`, the
/// robot's declared ratings (if any) giving the utilisation. For ratings known only at run time,
/// a preload or the stiffness, use a [`Distributor`].
///
/// # Errors
/// As [`Distributor::distribute`].
///
/// # Example
/// ```
/// use kinegen::distribution::{distribute, Method};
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
/// let tau = distribute(&Reference, &x, &f, Method::MinMax)?.tau; // N·mm
/// assert!((Reference.jacobian(&x).transpose() * tau - f).norm() < 1e-12);
/// assert!((tau.amax() - 144.431).abs() < 0.01);
///
/// let far = Vector2::new(900.0, 0.0);
/// assert!(distribute(&Reference, &far, &f, Method::MinNorm).is_err());
/// # Ok::<(), kinegen::distribution::DistributionError>(())
/// ```
///
/// The pose task, with the same function: the reference robot R1 of docs/model.md §9 (three
/// chains, so every method gives the unique `J⁻ᵀW`).
/// ```
/// use kinegen::distribution::{distribute, DistributionError, Method};
/// use kinegen::nalgebra::Vector3;
/// use kinegen::reference::R1;
///
/// let x = Vector3::zeros(); // (x, y, γ) in mm, mm, rad
/// let w = Vector3::new(1.0, 1.0, 10.0); // (F_x, F_y, M_z about C) in N, N, N·mm
/// let d = distribute(&R1, &x, &w, Method::MinMax)?;
/// assert!((d.peak() - 165.8667).abs() < 1e-3);
/// let unsupported = distribute(&R1, &x, &w, Method::Geometric);
/// assert!(matches!(unsupported, Err(DistributionError::Unsupported { .. })));
/// # Ok::<(), kinegen::distribution::DistributionError>(())
/// ```
pub fn distribute<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    w: &SVector<f64, M>,
    method: Method,
) -> Result<Distribution<N, M>, DistributionError>
where
    R: ParallelRobot<N, M> + ?Sized,
    Const<M>: TaskDim,
{
    Distributor::new(robot).distribute(x, w, method)
}
