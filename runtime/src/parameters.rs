//! The robot's geometric parameters: its runtime (`self.`) scalars, and the generated derivatives
//! of `θ` and `J` with respect to them (docs/model.md §13).

use nalgebra::{SMatrix, SVector};

use crate::{ParallelRobot, Real};

/// A robot whose geometry is read from `P` assignable `f64` places of the robot value (fields and
/// indexed fields such as `self.a[0]`): its parameters `p`, and the derivatives of the inverse
/// kinematics and of the Jacobian with respect to them.
///
/// `#[derive(Robot)]` (and a TOML robot compiled by `build.rs`) implements it beside
/// [`ParallelRobot`] when every runtime value of the geometry keys (`base`, `proximal`, `distal`,
/// `platform`) is such a place; write `parameterized = "required"` in `#[robot(..)]` to turn a
/// value that is not (a method call, arithmetic) into an error pointing at it. A robot with only
/// literal values implements it with `P = 0`. Dynamics keys and ratings never change `θ` and are
/// not parameters.
///
/// The parameters are numbered in declaration order, each once: chain 0's base `x`, base `y`,
/// proximal, distal, platform `c_x`, `c_y` (whichever are runtime values), then chain 1's, and so
/// on. A value used twice (one `self.a` for every proximal link) is one parameter. Units are
/// those of the keys: mm for every geometric parameter.
///
/// The derivatives are, like every generated function, straight-line and generic over the scalar.
/// [`calibrate::fit`](crate::calibrate::fit) uses them to identify the geometry from measured
/// poses.
#[diagnostic::on_unimplemented(
    message = "`{Self}` does not implement `Parameterized<{N}, {M}, {P}>`",
    note = "the derive implements `Parameterized` when every runtime geometry value is an \
            assignable `f64` place such as `self.a[0]`, with `P` the number of distinct ones; \
            `parameterized = \"required\"` in `#[robot(..)]` names a value that is not"
)]
pub trait Parameterized<const N: usize, const M: usize, const P: usize>:
    ParallelRobot<N, M>
{
    /// `p`: the current values of the parameters (mm), in their order.
    fn parameters(&self) -> SVector<f64, P>;

    /// Writes `p` into the robot value's places.
    fn set_parameters(&mut self, p: &SVector<f64, P>);

    /// The parameters' expressions as written, without spaces (`self.a[0]`); a point written whole
    /// (`base = self.base[0]`) gives `self.base[0][0]` and `self.base[0][1]`.
    fn parameter_names() -> [&'static str; P];

    /// `∂θ/∂p` at fixed `x` (rad/mm), `N×P`: column `j` is how the actuator angles that reach `x`
    /// change with parameter `j`.
    fn ik_parameter_jacobian<T: Real>(&self, x: &SVector<T, M>) -> SMatrix<T, N, P>;

    /// `∂J/∂p_j` at fixed `x` for each parameter `j` (the units of `J` per mm).
    fn jacobian_parameter_derivative<T: Real>(&self, x: &SVector<T, M>) -> [SMatrix<T, N, M>; P];
}
