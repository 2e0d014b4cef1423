//! Test helpers for downstream users: check any robot's `J` and `H` against central differences.
//!
//! ```
//! # use kinegen::{Robot, nalgebra::Vector2};
//! #[derive(Robot)]
//! #[robot(task = "point")]
//! #[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
//! #[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "right")]
//! struct Pair;
//!
//! let report = kinegen::testing::check_derivatives(&Pair, &[Vector2::new(200.0, 100.0)]);
//! assert!(report.worst() < 1e-6, "{report:?}");
//! ```

use nalgebra::{ComplexField, SVector};

use crate::ParallelRobot;

/// The worst relative errors of [`check_derivatives`] over the poses it was given.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DerivativeReport {
    /// `max |J − J_cd| / max |J|` over the poses, with `J_cd` central differences of `θ`.
    pub jacobian: f64,
    /// `max |H − H_cd| / max |H|`, with `H_cd` central differences of `J`.
    pub hessian: f64,
    /// How many poses were checked.
    pub poses: usize,
}

impl DerivativeReport {
    /// The larger of the two errors.
    pub fn worst(&self) -> f64 {
        self.jacobian.max(self.hessian)
    }
}

/// Compares `J` with central differences of the inverse kinematics and `H` with central
/// differences of `J` at each pose, and returns the worst relative errors (each relative to the
/// largest entry of the exact matrix at that pose).
///
/// The differences are fourth-order (the five-point stencil) with a step chosen per pose,
/// `h = 1e-3 · δ`, where `δ` is the smallest of the mean link length, every chain's distance
/// `D_i = |P_i − A_i|` and every chain's distance to the edge of its annulus
/// `|a_i − b_i| ≤ D_i ≤ a_i + b_i` (near an edge `θ_i` varies like a square root, so the length
/// scale is the distance to it). Their truncation error is about `(h/δ)⁴ = 1e-12` relative, the
/// rounding error about `ε·L/h` (below 1e-10 for `δ ≥ 1e-3·L`), so an error above 1e-6 is a
/// real disagreement. Angle coordinates (`γ` of the pose task) step by `h / L` rad. Poses should
/// be reachable and away from singularities (where derivatives blow up and any finite difference
/// is meaningless); a non-finite result there is reported as an infinite error.
pub fn check_derivatives<R, const N: usize, const M: usize>(
    robot: &R,
    poses: &[SVector<f64, M>],
) -> DerivativeReport
where
    R: ParallelRobot<N, M> + ?Sized,
{
    let chains = robot.chains();
    let scale = chains.iter().map(|c| c.proximal + c.distal).sum::<f64>() / (2 * N) as f64;
    let mut report = DerivativeReport { jacobian: 0.0, hessian: 0.0, poses: poses.len() };
    for x in poses {
        let ends = robot.attachment_points(x);
        let delta = chains.iter().zip(&ends).fold(scale, |delta, (c, p)| {
            let d = ComplexField::hypot(p.x - c.base[0], p.y - c.base[1]);
            let edge =
                (d - ComplexField::abs(c.proximal - c.distal)).min(c.proximal + c.distal - d);
            delta.min(d).min(edge)
        });
        let h = 1e-3 * delta;
        let (j, hess) = robot.jacobian_and_hessian(x);
        let j_scale = j.amax();
        let mut j_err: f64 = 0.0;
        let mut h_err: f64 = 0.0;
        let h_scale = hess.iter().map(|m| m.amax()).fold(0.0, f64::max);
        for k in 0..M {
            // x and y in mm; the orientation γ (k = 2) in rad.
            let h = if k < 2 { h } else { h / scale };
            let mut step = SVector::<f64, M>::zeros();
            step[k] = h;
            // Angles wrap at ±π: differences of θ are taken modulo 2π.
            let th = |t: f64| robot.inverse_kinematics(&(x + step * t));
            let jac = |t: f64| robot.jacobian(&(x + step * t));
            let dtheta = ((th(1.0) - th(-1.0)).map(wrap) * 8.0 - (th(2.0) - th(-2.0)).map(wrap))
                / (12.0 * h);
            let dj = ((jac(1.0) - jac(-1.0)) * 8.0 - (jac(2.0) - jac(-2.0))) / (12.0 * h);
            for i in 0..N {
                j_err = j_err.max(rel(j[(i, k)], dtheta[i], j_scale));
                for p in 0..M {
                    h_err = h_err.max(rel(hess[k][(i, p)], dj[(i, p)], h_scale));
                }
            }
        }
        report.jacobian = report.jacobian.max(j_err);
        report.hessian = report.hessian.max(h_err);
    }
    report
}

/// `a` reduced to `[−π, π]`.
fn wrap(a: f64) -> f64 {
    let tau = 2.0 * core::f64::consts::PI;
    a - tau * ComplexField::floor(a / tau + 0.5)
}

fn rel(exact: f64, numeric: f64, scale: f64) -> f64 {
    let e = ComplexField::abs(exact - numeric) / scale;
    if e.is_nan() {
        f64::INFINITY
    } else {
        e
    }
}
