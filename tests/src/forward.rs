//! A hand-written `ParallelRobot` for tests: [`Forwarding`] passes every method to a robot (a
//! derived one, say) and lets its [`Edits`] change or observe the few results a test is about,
//! for checks that must see an implementation that is not the generated code (a planted bug
//! the derivative checker must catch, a batch that must go through the robot's own methods).

use kinegen::nalgebra::{SMatrix, SVector};
use kinegen::{ChainGeometry, ParallelRobot, Real};

/// The results a [`Forwarding`] robot may change; each default returns its input unchanged.
pub trait Edits {
    /// The moment arms `r`.
    fn moment_arms<T: Real, const N: usize>(&self, r: SVector<T, N>) -> SVector<T, N> {
        r
    }
    /// `J`, as returned by `jacobian` (`alone`) or as the first result of
    /// `jacobian_and_hessian`.
    fn jacobian<T: Real, const N: usize, const M: usize>(
        &self,
        j: SMatrix<T, N, M>,
        alone: bool,
    ) -> SMatrix<T, N, M> {
        let _ = alone;
        j
    }
    /// `H`, as returned by `hessian` or as the second result of `jacobian_and_hessian`.
    fn hessian<T: Real, const N: usize, const M: usize>(
        &self,
        h: [SMatrix<T, N, M>; M],
    ) -> [SMatrix<T, N, M>; M] {
        h
    }
}

/// `robot`'s every method, through `edits`.
#[derive(Copy, Clone, Debug)]
pub struct Forwarding<R, E> {
    /// The robot every method forwards to.
    pub robot: R,
    /// What changes on the way.
    pub edits: E,
}

impl<R, E, const N: usize, const M: usize> ParallelRobot<N, M> for Forwarding<R, E>
where
    R: ParallelRobot<N, M>,
    E: Edits,
{
    fn chains(&self) -> [ChainGeometry; N] {
        self.robot.chains()
    }
    fn inverse_kinematics<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N> {
        self.robot.inverse_kinematics(x)
    }
    fn attachment_points<T: Real>(&self, x: &SVector<T, M>) -> [SVector<T, 2>; N] {
        self.robot.attachment_points(x)
    }
    fn passive_joints<T: Real>(&self, x: &SVector<T, M>) -> [SVector<T, 2>; N] {
        self.robot.passive_joints(x)
    }
    fn distal_directions<T: Real>(&self, x: &SVector<T, M>) -> [SVector<T, 2>; N] {
        self.robot.distal_directions(x)
    }
    fn moment_arms<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N> {
        self.edits.moment_arms(self.robot.moment_arms(x))
    }
    fn deviation_angles<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N> {
        self.robot.deviation_angles(x)
    }
    fn link_angles<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N> {
        self.robot.link_angles(x)
    }
    fn jacobian<T: Real>(&self, x: &SVector<T, M>) -> SMatrix<T, N, M> {
        self.edits.jacobian(self.robot.jacobian(x), true)
    }
    fn hessian<T: Real>(&self, x: &SVector<T, M>) -> [SMatrix<T, N, M>; M] {
        self.edits.hessian(self.robot.hessian(x))
    }
    fn jacobian_and_hessian<T: Real>(
        &self,
        x: &SVector<T, M>,
    ) -> (SMatrix<T, N, M>, [SMatrix<T, N, M>; M]) {
        let (j, h) = self.robot.jacobian_and_hessian(x);
        (self.edits.jacobian(j, false), self.edits.hessian(h))
    }
    fn distal_lines<T: Real>(&self, x: &SVector<T, M>) -> [SVector<T, 3>; N] {
        self.robot.distal_lines(x)
    }
    fn line_forces<T: Real>(&self, x: &SVector<T, M>, tau: &SVector<T, N>) -> SVector<T, N> {
        self.robot.line_forces(x, tau)
    }
    fn stiffness<T: Real>(
        &self,
        x: &SVector<T, M>,
        tau: &SVector<T, N>,
        k: &SVector<T, N>,
    ) -> SMatrix<T, M, M> {
        self.robot.stiffness(x, tau, k)
    }
    fn screw_stiffness<T: Real>(
        &self,
        x: &SVector<T, M>,
        tau: &SVector<T, N>,
        k: &SVector<T, N>,
    ) -> SMatrix<T, M, M> {
        self.robot.screw_stiffness(x, tau, k)
    }
    fn forward_step<T: Real>(&self, theta: &SVector<T, N>, x: &SVector<T, M>) -> SVector<T, M> {
        self.robot.forward_step(theta, x)
    }
    fn mass_matrix<T: Real>(&self, x: &SVector<T, M>) -> SMatrix<T, M, M> {
        self.robot.mass_matrix(x)
    }
    fn inverse_dynamics<T: Real>(
        &self,
        x: &SVector<T, M>,
        xd: &SVector<T, M>,
        xdd: &SVector<T, M>,
    ) -> SVector<T, M> {
        self.robot.inverse_dynamics(x, xd, xdd)
    }
    fn kinetic_energy<T: Real>(&self, x: &SVector<T, M>, xd: &SVector<T, M>) -> T {
        self.robot.kinetic_energy(x, xd)
    }
    fn potential_energy<T: Real>(&self, x: &SVector<T, M>) -> T {
        self.robot.potential_energy(x)
    }
}
