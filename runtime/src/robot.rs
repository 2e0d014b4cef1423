//! The trait generated code implements, and the declared geometry it reports.

use nalgebra::{SMatrix, SVector};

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
}

/// A planar parallel robot with `N` RRR chains and an `M`-dimensional task space (`M = 2` for the
/// point task: `x = (x, y)` in mm).
///
/// Implemented by `#[derive(Robot)]` with straight-line code generic over the scalar `T`: every
/// method works on `f64`, `f32` or SIMD lanes, never branches on data and never panics. At an
/// unreachable or singular pose the results are non-finite; use the `try_` methods for typed
/// errors instead.
pub trait ParallelRobot<const N: usize, const M: usize> {
    /// The declared geometry of every chain, with runtime parameters read from `self`.
    fn chains(&self) -> [ChainGeometry; N];

    /// `θ`: the actuated joint angles (rad, counter-clockwise from +x) that place the
    /// end-effector at `x`.
    fn inverse_kinematics<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N>;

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

    /// Checks that every chain can reach `x` and none is singular there.
    ///
    /// # Errors
    /// [`KinematicsError::NonFiniteInput`] for a non-finite coordinate,
    /// [`KinematicsError::InvalidGeometry`] for a runtime length that is not a finite positive
    /// number, [`KinematicsError::Unreachable`] when `|C − A_i|` is outside
    /// `[|a_i − b_i|, a_i + b_i]`, [`KinematicsError::Singular`] when
    /// `|r_i| ≤` [`SINGULAR_RATIO`](checked::SINGULAR_RATIO)` · a_i`.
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
