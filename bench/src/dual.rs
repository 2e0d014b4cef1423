//! Forward-mode automatic differentiation with num-dual over the hand-written trig inverse
//! kinematics [`hand::inverse_kinematics`]: first-order vector duals for `J`, second-order vector
//! duals (value, gradient and Hessian in one pass) for `J` and `H` together and for `K`.

use kinegen::nalgebra::{Matrix2, Matrix3x2, Vector2, Vector3};
use num_dual::{Dual2SVec64, DualSVec64};

use crate::hand;

/// `J` from one evaluation of the inverse kinematics over `DualSVec64<2>` (seeded with `ẋ = e_x`
/// and `e_y` in the two derivative slots).
#[inline]
pub fn jacobian(x: &Vector2<f64>) -> Matrix3x2<f64> {
    let theta = hand::inverse_kinematics(
        DualSVec64::<2>::from_re(x.x).derivative(0),
        DualSVec64::<2>::from_re(x.y).derivative(1),
    );
    let mut j = Matrix3x2::zeros();
    for (i, t) in theta.iter().enumerate() {
        if let Some(g) = &t.eps.0 {
            j.set_row(i, &g.transpose());
        }
    }
    j
}

/// `(J, [∂J/∂x, ∂J/∂y])` from one evaluation over `Dual2SVec64<2>`: the gradient of `θ_i` is row
/// `i` of `J`, its Hessian gives row `i` of both slices (`H[k][(i, p)] = ∂²θ_i/∂x_k∂x_p`).
#[inline]
pub fn jacobian_and_hessian(x: &Vector2<f64>) -> (Matrix3x2<f64>, [Matrix3x2<f64>; 2]) {
    let theta = hand::inverse_kinematics(
        Dual2SVec64::<2>::from_re(x.x).derivative(0),
        Dual2SVec64::<2>::from_re(x.y).derivative(1),
    );
    let mut j = Matrix3x2::zeros();
    let mut h = [Matrix3x2::zeros(); 2];
    for (i, t) in theta.iter().enumerate() {
        if let Some(g) = &t.v1.0 {
            j.set_row(i, g);
        }
        if let Some(hi) = &t.v2.0 {
            for (k, slice) in h.iter_mut().enumerate() {
                slice.set_row(i, &hi.row(k));
            }
        }
    }
    (j, h)
}

/// `K = Jᵀ diag(k) J + Σ_i τ_i ∇²θ_i` from one evaluation over `Dual2SVec64<2>`.
#[inline]
pub fn stiffness(x: &Vector2<f64>, tau: &Vector3<f64>, k: &Vector3<f64>) -> Matrix2<f64> {
    let theta = hand::inverse_kinematics(
        Dual2SVec64::<2>::from_re(x.x).derivative(0),
        Dual2SVec64::<2>::from_re(x.y).derivative(1),
    );
    let mut out = Matrix2::zeros();
    for (i, t) in theta.iter().enumerate() {
        if let Some(g) = &t.v1.0 {
            out += g.transpose() * g * k[i];
        }
        if let Some(hi) = &t.v2.0 {
            out += hi * tau[i];
        }
    }
    out
}
