//! Central differences over the hand-written trig inverse kinematics
//! [`hand::inverse_kinematics`]: `J` from two evaluations per column, `J` and `H` together from
//! the nine-point stencil (second differences of `θ`), `K` assembled from those.

use kinegen::nalgebra::{Matrix2, Matrix3x2, Vector2, Vector3};

use crate::hand;

/// The step of [`jacobian`] (mm): about `ε^(1/3)` times the link length, where truncation
/// (`h²`) and rounding (`ε/h`) errors balance.
pub const STEP_J: f64 = 1.0e-3;

/// The step of the nine-point stencil (mm): about `ε^(1/4)` times the link length, where the
/// second differences' truncation (`h²`) and rounding (`ε/h²`) errors balance.
pub const STEP_H: f64 = 2.0e-2;

#[inline]
fn ik(x: f64, y: f64) -> [f64; 3] {
    hand::inverse_kinematics(x, y)
}

/// `J` by central differences: `J[(i, k)] = (θ_i(x + h e_k) − θ_i(x − h e_k)) / 2h`, four
/// evaluations of the inverse kinematics.
#[inline]
pub fn jacobian(x: &Vector2<f64>) -> Matrix3x2<f64> {
    let h = STEP_J;
    let (xp, xm) = (ik(x.x + h, x.y), ik(x.x - h, x.y));
    let (yp, ym) = (ik(x.x, x.y + h), ik(x.x, x.y - h));
    let s = 0.5 / h;
    Matrix3x2::from_fn(|i, k| if k == 0 { (xp[i] - xm[i]) * s } else { (yp[i] - ym[i]) * s })
}

/// `(J, [∂J/∂x, ∂J/∂y])` from the nine-point stencil: central first differences, second
/// differences `(θ(x + h e_k) − 2θ(x) + θ(x − h e_k)) / h²` and the mixed
/// `(θ(+,+) − θ(+,−) − θ(−,+) + θ(−,−)) / 4h²`; nine evaluations of the inverse kinematics.
#[inline]
pub fn jacobian_and_hessian(x: &Vector2<f64>) -> (Matrix3x2<f64>, [Matrix3x2<f64>; 2]) {
    let h = STEP_H;
    let c = ik(x.x, x.y);
    let (xp, xm) = (ik(x.x + h, x.y), ik(x.x - h, x.y));
    let (yp, ym) = (ik(x.x, x.y + h), ik(x.x, x.y - h));
    let (pp, pm) = (ik(x.x + h, x.y + h), ik(x.x + h, x.y - h));
    let (mp, mm) = (ik(x.x - h, x.y + h), ik(x.x - h, x.y - h));
    let (s1, s2, s11) = (0.5 / h, 1.0 / (h * h), 0.25 / (h * h));
    let j =
        Matrix3x2::from_fn(|i, k| if k == 0 { (xp[i] - xm[i]) * s1 } else { (yp[i] - ym[i]) * s1 });
    let hxx = |i: usize| (xp[i] - 2.0 * c[i] + xm[i]) * s2;
    let hyy = |i: usize| (yp[i] - 2.0 * c[i] + ym[i]) * s2;
    let hxy = |i: usize| (pp[i] - pm[i] - mp[i] + mm[i]) * s11;
    let dx = Matrix3x2::from_fn(|i, p| if p == 0 { hxx(i) } else { hxy(i) });
    let dy = Matrix3x2::from_fn(|i, p| if p == 0 { hxy(i) } else { hyy(i) });
    (j, [dx, dy])
}

/// `K = Jᵀ diag(k) J + Σ_i τ_i ∇²θ_i` from [`jacobian_and_hessian`].
#[inline]
pub fn stiffness(x: &Vector2<f64>, tau: &Vector3<f64>, k: &Vector3<f64>) -> Matrix2<f64> {
    let (j, [dx, dy]) = jacobian_and_hessian(x);
    let mut out = j.transpose() * Matrix3x2::from_fn(|i, p| k[i] * j[(i, p)]);
    let (ht_x, ht_y) = (dx.transpose() * tau, dy.transpose() * tau);
    out.set_column(0, &(out.column(0) + ht_x));
    out.set_column(1, &(out.column(1) + ht_y));
    out
}
