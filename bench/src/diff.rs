//! Central differences over the hand-written trig inverse kinematics
//! [`hand::inverse_kinematics`]: `J` from two evaluations per column, `J` and `H` together from
//! the nine-point stencil (second differences of `θ`), `K` assembled from those. For the pose
//! task, [`pose_jacobian_and_hessian`]: the 19-point stencil over a robot's generated
//! `inverse_kinematics` (R1's reference alternative).

use core::f64::consts::{PI, TAU};

use kinegen::nalgebra::{Matrix2, Matrix3, Matrix3x2, Vector2, Vector3};
use kinegen::ParallelRobot;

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

/// The step of [`pose_jacobian_and_hessian`] in `x` and `y` (mm), as [`STEP_H`] for the point
/// task.
pub const POSE_STEP: f64 = 2.0e-2;

/// The length (mm) that turns [`POSE_STEP`] into the step in `γ`: `POSE_STEP / POSE_LENGTH` rad
/// moves a platform point at this distance from `C` as far as the step in `x` or `y` moves it.
/// R1's attachment radius (rms `|c_i|`).
pub const POSE_LENGTH: f64 = 60.0;

/// `d` wrapped to `(−π, π]`: differences of angles that straddle the `atan2` cut.
#[inline]
fn wrap(d: f64) -> f64 {
    if d > PI {
        d - TAU
    } else if d <= -PI {
        d + TAU
    } else {
        d
    }
}

/// `(J, [∂J/∂x, ∂J/∂y, ∂J/∂γ])` of a three-chain pose robot by central differences over its
/// generated `inverse_kinematics`: the 19-point stencil (the centre, `±h_k e_k`, and
/// `±h_k e_k ± h_l e_l` for each pair), first differences for `J`, second and mixed differences
/// for `H` (`H[k][(i, p)] = ∂²θ_i/∂X_k∂X_p`); steps `h = (`[`POSE_STEP`]`, POSE_STEP,
/// POSE_STEP / `[`POSE_LENGTH`]`)`. Differences of `θ` are wrapped to `(−π, π]`.
#[inline]
pub fn pose_jacobian_and_hessian<R: ParallelRobot<3, 3>>(
    robot: &R,
    x: &Vector3<f64>,
) -> (Matrix3<f64>, [Matrix3<f64>; 3]) {
    let h = [POSE_STEP, POSE_STEP, POSE_STEP / POSE_LENGTH];
    let c = robot.inverse_kinematics(x);
    // θ(x + Σ s_k h_k e_k) − θ(x), wrapped.
    let d = |s: [f64; 3]| {
        let at = Vector3::new(x.x + s[0] * h[0], x.y + s[1] * h[1], x.z + s[2] * h[2]);
        (robot.inverse_kinematics(&at) - c).map(wrap)
    };
    let unit = |k: usize, s: f64| {
        let mut v = [0.0; 3];
        v[k] = s;
        v
    };
    let plus: [Vector3<f64>; 3] = core::array::from_fn(|k| d(unit(k, 1.0)));
    let minus: [Vector3<f64>; 3] = core::array::from_fn(|k| d(unit(k, -1.0)));
    let mut j = Matrix3::zeros();
    let mut hs = [Matrix3::zeros(); 3];
    for k in 0..3 {
        j.set_column(k, &((plus[k] - minus[k]) * (0.5 / h[k])));
        hs[k].set_column(k, &((plus[k] + minus[k]) * (1.0 / (h[k] * h[k]))));
        for l in k + 1..3 {
            let pair = |a: f64, b: f64| {
                let mut s = [0.0; 3];
                (s[k], s[l]) = (a, b);
                d(s)
            };
            let mixed = (pair(1.0, 1.0) - pair(1.0, -1.0) - pair(-1.0, 1.0) + pair(-1.0, -1.0))
                * (0.25 / (h[k] * h[l]));
            hs[k].set_column(l, &mixed);
            hs[l].set_column(k, &mixed);
        }
    }
    (j, hs)
}

/// `W_dyn` from the generated `mass_matrix` and `potential_energy` alone, as a user holding only
/// `M(x)` and `V(x)` would compute it: `∂M/∂x_i` and `∂V/∂x_k` by central differences
/// (`2M` evaluations of each; steps 1e-3 mm and 1e-5 rad), the Coriolis loads by the Christoffel
/// formula `c_k = Σ_ij (∂M_kj/∂x_i − ½ ∂M_ij/∂x_k) ẋ_i ẋ_j`, then `1e-3 (M ẍ + c + ∂V/∂x)`
/// (docs/model.md §12). The reference alternative of the dynamics benchmarks.
#[inline]
pub fn inverse_dynamics<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    x: &kinegen::nalgebra::SVector<f64, M>,
    xd: &kinegen::nalgebra::SVector<f64, M>,
    xdd: &kinegen::nalgebra::SVector<f64, M>,
) -> kinegen::nalgebra::SVector<f64, M> {
    let step = |k: usize| if k == 2 { 1e-5 } else { 1e-3 };
    let mut dm = [kinegen::nalgebra::SMatrix::<f64, M, M>::zeros(); M];
    let mut dv = kinegen::nalgebra::SVector::<f64, M>::zeros();
    for k in 0..M {
        let (mut p, mut m) = (*x, *x);
        p[k] += step(k);
        m[k] -= step(k);
        let s = 0.5 / step(k);
        dm[k] = (robot.mass_matrix(&p) - robot.mass_matrix(&m)) * s;
        dv[k] = (robot.potential_energy(&p) - robot.potential_energy(&m)) * s;
    }
    let mut w = robot.mass_matrix(x) * xdd;
    for k in 0..M {
        let mut c = 0.0;
        for i in 0..M {
            for j in 0..M {
                c += (dm[i][(k, j)] - 0.5 * dm[k][(i, j)]) * xd[i] * xd[j];
            }
        }
        // The potential energy is already in N·mm (1e-3 of kg·mm²/s²).
        w[k] += c + 1e3 * dv[k];
    }
    w * 1e-3
}
