//! The trait generated code implements, and the declared geometry it reports.

use nalgebra::{SMatrix, SVector};

use crate::__private::Lanes;
use crate::checked::{self, KinematicsError};
use crate::Real;

/// The elbow side of a chain: where `B_i` lies relative to the directed line `A_i → C`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Elbow {
    /// Left of `A_i → C`: `σ_i = +1`, `r_i < 0`.
    Left,
    /// Right of `A_i → C`: `σ_i = −1`, `r_i > 0`.
    Right,
}

impl Elbow {
    /// `σ_i`: `+1.0` for left, `−1.0` for right.
    pub fn sigma(self) -> f64 {
        match self {
            Elbow::Left => 1.0,
            Elbow::Right => -1.0,
        }
    }
}

/// The geometry of one chain as declared (runtime parameters read from the robot value).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ChainGeometry {
    /// `A_i`, the actuated base joint, in mm.
    pub base: [f64; 2],
    /// `a_i`, the proximal link length (`A_i` to `B_i`), in mm.
    pub proximal: f64,
    /// `b_i`, the distal link length (`B_i` to `C`), in mm.
    pub distal: f64,
    /// The elbow side.
    pub elbow: Elbow,
    /// `c_i`, the attachment point in the platform frame (mm), for the pose task; `None` for
    /// the point task.
    pub platform: Option<[f64; 2]>,
}

/// A planar parallel robot with `N` RRR chains and an `M`-dimensional task space: `M = 2` for the
/// point task (`x = (x, y)` in mm), `M = 3` for the pose task (`X = (x, y, γ)`: the platform's
/// reference point in mm and its orientation in rad).
///
/// For the pose task `J` is `N×3` with row `i` = `[s_x, s_y, cross(q_i, s_i)] / r_i`
/// (`q_i = R(γ) c_i`), and the statics `W = (F_x, F_y, M_z) = Jᵀ τ` take the moment **about the
/// moving point `C`** (N·mm). About `C` the stiffness `K` is symmetric; about the fixed origin it
/// would not be.
///
/// Implemented by `#[derive(Robot)]` with straight-line code generic over the scalar `T`: every
/// method works on `f64`, `f32` or SIMD lanes, never branches on data and never panics. At an
/// unreachable or singular pose the results are non-finite; use the `try_` methods for typed
/// errors instead.
pub trait ParallelRobot<const N: usize, const M: usize> {
    /// The declared geometry of every chain, with runtime parameters read from `self`.
    fn chains(&self) -> [ChainGeometry; N];

    /// `τmax`, the actuators' torque ratings (N·mm), when the robot declares them (`rating = ..`
    /// on every chain); `None` otherwise. [`Method::RatedMinMax`](crate::distribution::Method)
    /// uses them; the functions of [`distribution`](crate::distribution) that take ratings
    /// explicitly accept any (docs/model.md §11).
    fn ratings(&self) -> Option<SVector<f64, N>> {
        None
    }

    /// `θ`: the actuated joint angles (rad, counter-clockwise from +x) that place the
    /// end-effector at `x`.
    fn inverse_kinematics<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N>;

    /// `P_i`: where each distal link ends (mm): the end-effector `C` for the point task,
    /// `C + R(γ) c_i` for the pose task.
    fn attachment_points<T: Real>(&self, x: &SVector<T, M>) -> [SVector<T, 2>; N];

    /// `B_i`: the passive elbow joints (mm).
    fn passive_joints<T: Real>(&self, x: &SVector<T, M>) -> [SVector<T, 2>; N];

    /// `s_i = (C − B_i)/b_i`: the unit distal directions (the paper's line vectors ŝ_i).
    fn distal_directions<T: Real>(&self, x: &SVector<T, M>) -> [SVector<T, 2>; N];

    /// `r_i = cross(B_i − A_i, s_i)`: the signed moment arms (mm), `sign(r_i) = −σ_i`,
    /// `|r_i| = a_i sin ψ_i`.
    fn moment_arms<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N>;

    /// `φ_i = atan2(cross(u_i, s_i), u_i·s_i)` in `(−π, π]`: the signed deviation of the distal
    /// link from the proximal one (rad); `r_i = a_i sin φ_i`.
    fn deviation_angles<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N>;

    /// `ψ_i = π − |φ_i|` in `[0, π]`: the interior angle at `B_i` (rad), the paper's ψ_i.
    fn link_angles<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N>;

    /// `J` (1/mm for the point task): row `i` is `∇θ_i = s_iᵀ / r_i`; `θ̇ = J ẋ` and the torques
    /// `τ` balance the load `F = Jᵀ τ`.
    fn jacobian<T: Real>(&self, x: &SVector<T, M>) -> SMatrix<T, N, M>;

    /// `H = [∂J/∂x_0, ∂J/∂x_1, …]` (1/mm² for the point task). Each chain's slice is the
    /// symmetric Hessian of `θ_i`: `H[k][(i, p)] = H[p][(i, k)]`.
    fn hessian<T: Real>(&self, x: &SVector<T, M>) -> [SMatrix<T, N, M>; M];

    /// `J` and `H` from one straight-line body that shares their common work; cheaper than
    /// calling [`jacobian`](Self::jacobian) and [`hessian`](Self::hessian) apart.
    fn jacobian_and_hessian<T: Real>(
        &self,
        x: &SVector<T, M>,
    ) -> (SMatrix<T, N, M>, [SMatrix<T, N, M>; M]);

    /// Planar Plücker coordinates of each distal line (the paper's screws ŝ_i):
    /// `[s_x, s_y, cross(C, s_i)]`, the unit direction and its moment about the origin (mm).
    fn distal_lines<T: Real>(&self, x: &SVector<T, M>) -> [SVector<T, 3>; N];

    /// `f_i = τ_i / r_i`: the force (N) each distal line carries for actuator torques `tau`
    /// (N·mm), signed along `s_i`; the load balanced is `F = Σ f_i s_i = Jᵀ τ`.
    fn line_forces<T: Real>(&self, x: &SVector<T, M>, tau: &SVector<T, N>) -> SVector<T, N>;

    /// `K`, the exact Cartesian stiffness (N/mm) for actuator torques `tau` (N·mm) and actuator
    /// stiffnesses `k` (N·mm/rad), in the conservative-congruence form
    /// `K = Jᵀ diag(k) J + Σ_i τ_i ∂(J_iᵀ)/∂x`.
    ///
    /// It is the derivative at `x0` of the restoring load
    /// `F(x) = J(x)ᵀ (τ0 + diag(k)(θ(x) − θ(x0)))` and is symmetric (each `∂J_i/∂x` is a
    /// Hessian of `θ_i`). The second term, the *active* stiffness, depends on the torques only:
    /// preload changes the stiffness of a redundantly actuated robot even where `J` does not.
    /// This is the form to use for anything quantitative; see
    /// [`screw_stiffness`](Self::screw_stiffness) for the paper's model.
    fn stiffness<T: Real>(
        &self,
        x: &SVector<T, M>,
        tau: &SVector<T, N>,
        k: &SVector<T, N>,
    ) -> SMatrix<T, M, M>;

    /// `Ks`, the paper's screw-theory stiffness (its Eq. 7 reduced to the plane), N/mm:
    /// `Ks = Jᵀ diag(k) J + Σ_i (τ_i / (r_i b_i)) s_i⊥ s_i⊥ᵀ`, `s_i⊥ = perp(s_i)`.
    ///
    /// Each distal line is a spring of stiffness `k_i / r_i²` along `s_i` carrying the force
    /// `f_i = τ_i / r_i` and pivoting about `B_i`, which the model holds fixed. It is **not** the
    /// exact stiffness [`stiffness`](Self::stiffness): it drops `∂r_i/∂x` and the motion of
    /// `B_i`. The difference is independent of `k`,
    /// `K − Ks = Σ_i τ_i cot φ_i / (r_i b_i) · [(cot φ_i + b_i / r_i) s_i s_iᵀ − (s_i s_i⊥ᵀ + s_i⊥ s_iᵀ)]`,
    /// and term `i` vanishes where `ψ_i = 90°` or where `τ_i = 0`. The passive part `Jᵀ diag(k) J` grows with `k`
    /// and the difference does not, so relative to `K` the gap shrinks for stiff actuators and
    /// grows for compliant ones, where the torque-dependent part that `Ks` models differently
    /// weighs more (docs/model.md §3; the guide's statics chapter quotes the gap measured on R0). The passive part
    /// is the same in `K` and `Ks`: compared on the torque-dependent parts alone,
    /// `‖(Ks − Jᵀ diag(k) J) − (K − Jᵀ diag(k) J)‖ / ‖K − Jᵀ diag(k) J‖`, the model is off by
    /// about 50 % on average along R0's circle (`kinegen paper` prints the numbers).
    fn screw_stiffness<T: Real>(
        &self,
        x: &SVector<T, M>,
        tau: &SVector<T, N>,
        k: &SVector<T, N>,
    ) -> SMatrix<T, M, M>;

    /// One Gauss–Newton step of forward kinematics (docs/model.md §10): from the pose `x`
    /// towards the pose whose inverse kinematics is the measured `theta` (rad, any real value;
    /// each difference is wrapped to `(−π, π]`),
    /// `x + (JᵀJ)⁻¹ Jᵀ wrap(θ − θ(x))`.
    ///
    /// This is what a controller calls once or twice per tick from the last pose: the step
    /// shares its work with `θ(x)` and `J` in one straight-line body, and from a nearby pose it
    /// converges quadratically. For a redundant robot (`N > M`) its fixed point is the
    /// least-squares pose. Like every generated method it never branches: where `JᵀJ` is
    /// singular or `x` is unreachable the result is non-finite. The orientation is not wrapped.
    fn forward_step<T: Real>(&self, theta: &SVector<T, N>, x: &SVector<T, M>) -> SVector<T, M>;

    /// `M(x)`, the task-space mass matrix (docs/model.md §12): kg for the position block, kg·mm
    /// between position and orientation, kg·mm² for the orientation, such that the kinetic
    /// energy of every declared body is `T = ½ ẋᵀ M ẋ` (kg·mm²/s²). Symmetric, and positive
    /// definite when every moving body has mass; zero for a massless robot.
    fn mass_matrix<T: Real>(&self, x: &SVector<T, M>) -> SMatrix<T, M, M>;

    /// `W_dyn = 1e-3 · (M ẍ + c(x, ẋ) + ∂V/∂x)`: the load (N, and N·mm about `C` for the pose
    /// task) the actuators must add to the static load `F` so the robot follows `x(t)` with
    /// velocity `xd` (mm/s, rad/s) and acceleration `xdd` (mm/s², rad/s²); `c` holds the
    /// Coriolis and centrifugal loads, `∂V/∂x` the weights. Distribute `W_dyn + F` with any
    /// method of [`distribution`](crate::distribution). Derived symbolically from the kinetic and
    /// potential energy (docs/model.md §12).
    fn inverse_dynamics<T: Real>(
        &self,
        x: &SVector<T, M>,
        xd: &SVector<T, M>,
        xdd: &SVector<T, M>,
    ) -> SVector<T, M>;

    /// `1e-3 · T`: the kinetic energy (N·mm) of every declared body at velocity `xd`.
    fn kinetic_energy<T: Real>(&self, x: &SVector<T, M>, xd: &SVector<T, M>) -> T;

    /// `1e-3 · V = −1e-3 Σ m g·centre`: the potential energy (N·mm) of every weight, measured
    /// from the origin, so `ẋᵀ W_dyn = d(T + V)/dt`.
    fn potential_energy<T: Real>(&self, x: &SVector<T, M>) -> T;

    /// [`inverse_kinematics`](Self::inverse_kinematics) on the batch's SIMD lanes
    /// ([`crate::batch`]). Generated code gives it the same body; this default evaluates lane by
    /// lane, for implementations written by hand.
    #[doc(hidden)]
    #[inline(always)]
    fn __inverse_kinematics_lanes<T: Lanes>(&self, x: &SVector<T, M>) -> SVector<T, N> {
        lanewise(|l| self.inverse_kinematics(&lane_of(x, l)))
    }

    /// [`moment_arms`](Self::moment_arms) on SIMD lanes; see
    /// [`__inverse_kinematics_lanes`](Self::__inverse_kinematics_lanes).
    #[doc(hidden)]
    #[inline(always)]
    fn __moment_arms_lanes<T: Lanes>(&self, x: &SVector<T, M>) -> SVector<T, N> {
        lanewise(|l| self.moment_arms(&lane_of(x, l)))
    }

    /// [`jacobian`](Self::jacobian) on SIMD lanes; see
    /// [`__inverse_kinematics_lanes`](Self::__inverse_kinematics_lanes).
    #[doc(hidden)]
    #[inline(always)]
    fn __jacobian_lanes<T: Lanes>(&self, x: &SVector<T, M>) -> SMatrix<T, N, M> {
        lanewise(|l| self.jacobian(&lane_of(x, l)))
    }

    /// [`jacobian_and_hessian`](Self::jacobian_and_hessian) on SIMD lanes; see
    /// [`__inverse_kinematics_lanes`](Self::__inverse_kinematics_lanes).
    #[doc(hidden)]
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    fn __jacobian_and_hessian_lanes<T: Lanes>(
        &self,
        x: &SVector<T, M>,
    ) -> (SMatrix<T, N, M>, [SMatrix<T, N, M>; M]) {
        let mut j = SMatrix::from_element(T::constant(0.0));
        let mut h = [j; M];
        for l in 0..T::LANES {
            let (jl, hl) = self.jacobian_and_hessian(&lane_of(x, l));
            set_lane(&mut j, l, &jl);
            for (h, hl) in h.iter_mut().zip(&hl) {
                set_lane(h, l, hl);
            }
        }
        (j, h)
    }

    /// [`stiffness`](Self::stiffness) on SIMD lanes; see
    /// [`__inverse_kinematics_lanes`](Self::__inverse_kinematics_lanes).
    #[doc(hidden)]
    #[inline(always)]
    fn __stiffness_lanes<T: Lanes>(
        &self,
        x: &SVector<T, M>,
        tau: &SVector<T, N>,
        k: &SVector<T, N>,
    ) -> SMatrix<T, M, M> {
        lanewise(|l| self.stiffness(&lane_of(x, l), &lane_of(tau, l), &lane_of(k, l)))
    }

    /// Checks that every chain can reach `x` and none is singular there.
    ///
    /// # Errors
    /// [`KinematicsError::NonFiniteInput`] for a non-finite coordinate,
    /// [`KinematicsError::InvalidGeometry`] for a runtime length that is not a finite positive
    /// number, [`KinematicsError::Unreachable`] when `|C − A_i|` is outside
    /// `[|a_i − b_i|, a_i + b_i]`, [`KinematicsError::Singular`] when
    /// `|r_i| ≤` [`SINGULAR_RATIO`](crate::SINGULAR_RATIO)` · a_i`.
    fn check_pose(&self, x: &SVector<f64, M>) -> Result<(), KinematicsError> {
        checked::check_pose(self, x)
    }

    /// [`inverse_kinematics`](Self::inverse_kinematics) after [`check_pose`](Self::check_pose).
    ///
    /// # Errors
    /// As [`check_pose`](Self::check_pose), or [`KinematicsError::NonFiniteResult`] if a
    /// result still overflows.
    fn try_inverse_kinematics(
        &self,
        x: &SVector<f64, M>,
    ) -> Result<SVector<f64, N>, KinematicsError> {
        self.check_pose(x)?;
        checked::finite(self.inverse_kinematics(x))
    }

    /// [`jacobian`](Self::jacobian) after [`check_pose`](Self::check_pose).
    ///
    /// # Errors
    /// As [`try_inverse_kinematics`](Self::try_inverse_kinematics).
    fn try_jacobian(&self, x: &SVector<f64, M>) -> Result<SMatrix<f64, N, M>, KinematicsError> {
        self.check_pose(x)?;
        checked::finite(self.jacobian(x))
    }

    /// [`stiffness`](Self::stiffness) after [`check_pose`](Self::check_pose).
    ///
    /// # Errors
    /// As [`try_inverse_kinematics`](Self::try_inverse_kinematics), and
    /// [`KinematicsError::NonFiniteInput`] for a non-finite torque or stiffness.
    fn try_stiffness(
        &self,
        x: &SVector<f64, M>,
        tau: &SVector<f64, N>,
        k: &SVector<f64, N>,
    ) -> Result<SMatrix<f64, M, M>, KinematicsError> {
        checked::statics(self, x, tau, k, || self.stiffness(x, tau, k))
    }

    /// [`screw_stiffness`](Self::screw_stiffness) after [`check_pose`](Self::check_pose).
    ///
    /// # Errors
    /// As [`try_stiffness`](Self::try_stiffness).
    fn try_screw_stiffness(
        &self,
        x: &SVector<f64, M>,
        tau: &SVector<f64, N>,
        k: &SVector<f64, N>,
    ) -> Result<SMatrix<f64, M, M>, KinematicsError> {
        checked::statics(self, x, tau, k, || self.screw_stiffness(x, tau, k))
    }

    /// [`mass_matrix`](Self::mass_matrix) after [`check_pose`](Self::check_pose).
    ///
    /// # Errors
    /// As [`try_inverse_kinematics`](Self::try_inverse_kinematics).
    fn try_mass_matrix(&self, x: &SVector<f64, M>) -> Result<SMatrix<f64, M, M>, KinematicsError> {
        self.check_pose(x)?;
        checked::finite(self.mass_matrix(x))
    }

    /// [`inverse_dynamics`](Self::inverse_dynamics) after [`check_pose`](Self::check_pose).
    ///
    /// # Errors
    /// As [`try_inverse_kinematics`](Self::try_inverse_kinematics), and
    /// [`KinematicsError::NonFiniteInput`] for a non-finite velocity or acceleration.
    fn try_inverse_dynamics(
        &self,
        x: &SVector<f64, M>,
        xd: &SVector<f64, M>,
        xdd: &SVector<f64, M>,
    ) -> Result<SVector<f64, M>, KinematicsError> {
        crate::motion::motion_load(self, x, xd, xdd, &SVector::zeros())
    }

    /// [`hessian`](Self::hessian) after [`check_pose`](Self::check_pose).
    ///
    /// # Errors
    /// As [`try_inverse_kinematics`](Self::try_inverse_kinematics).
    fn try_hessian(&self, x: &SVector<f64, M>) -> Result<[SMatrix<f64, N, M>; M], KinematicsError> {
        self.check_pose(x)?;
        let h = self.hessian(x);
        for slice in &h {
            checked::finite(*slice)?;
        }
        Ok(h)
    }
}

/// Lane `l` of a vector or matrix of lanes (the trait's lane-by-lane defaults).
#[inline(always)]
fn lane_of<T: Lanes, const R: usize, const C: usize>(
    m: &SMatrix<T, R, C>,
    l: usize,
) -> SMatrix<f64, R, C> {
    m.map(|v| v.lane(l))
}

/// The vector or matrix of lanes whose lane `l` is `f(l)`, each lane evaluated once.
#[inline(always)]
fn lanewise<T: Lanes, const R: usize, const C: usize>(
    f: impl Fn(usize) -> SMatrix<f64, R, C>,
) -> SMatrix<T, R, C> {
    let mut out = SMatrix::from_element(T::constant(0.0));
    for l in 0..T::LANES {
        set_lane(&mut out, l, &f(l));
    }
    out
}

/// Writes `v` into lane `l` of `out`.
#[inline(always)]
fn set_lane<T: Lanes, const R: usize, const C: usize>(
    out: &mut SMatrix<T, R, C>,
    l: usize,
    v: &SMatrix<f64, R, C>,
) {
    for (o, v) in out.iter_mut().zip(v.iter()) {
        o.set_lane(l, *v);
    }
}
