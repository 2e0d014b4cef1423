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

/// One forwarded method: through the edits for the four results they may change, straight to
/// the robot for every other.
macro_rules! forward {
    ($self:ident, moment_arms, $shape:ident, $x:ident) => {
        $self.edits.moment_arms($self.robot.moment_arms($x))
    };
    ($self:ident, jacobian, $shape:ident, $x:ident) => {
        $self.edits.jacobian($self.robot.jacobian($x), true)
    };
    ($self:ident, hessian, $shape:ident, $x:ident) => {
        $self.edits.hessian($self.robot.hessian($x))
    };
    ($self:ident, jacobian_and_hessian, $shape:ident, $x:ident) => {{
        let (j, h) = $self.robot.jacobian_and_hessian($x);
        ($self.edits.jacobian(j, false), $self.edits.hessian(h))
    }};
    ($self:ident, $name:ident, $shape:ident, $($arg:ident),+) => {
        $self.robot.$name($($arg),+)
    };
}

impl<R, E, const N: usize, const M: usize> ParallelRobot<N, M> for Forwarding<R, E>
where
    R: ParallelRobot<N, M>,
    E: Edits,
{
    fn chains(&self) -> [ChainGeometry; N] {
        self.robot.chains()
    }

    kinegen_interp::parallel_robot_methods!(forward);
}
