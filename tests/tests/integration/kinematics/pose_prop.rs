//! The pose task (docs/model.md §9) against its definitions: J and H against central differences
//! of θ and J, K against central differences of the restoring wrench, Ks against central
//! differences of the frozen-B line-spring wrench, K − Ks against the closed form
//! `Σ G_iᵀ ΔK_i G_i`, and the exact reduction to the point task when every `c_i = 0`.
//!
//! All derivatives use the five-point stencil with h = 0.05 (mm for x, y; rad·(1 mm) scaled:
//! 0.05/100 rad for γ). Truncation is about (h/D)⁴ ≈ 1e-12 relative for the shortest base
//! distance D ≈ 52 mm of a sample, rounding about ε·|W|/h ≈ 1e-13; a relative error of 1e-6 to
//! the largest entry is a real disagreement. γ is kept within ±20°.

use kinegen::nalgebra::{Matrix2, Matrix2x3, Matrix3, SMatrix, SVector, Vector2, Vector3};
use kinegen::ParallelRobot;
use kinegen_tests::robots::{Param3, PoseParam3, PoseParam4, PoseParam5};
use kinegen_tests::sample::{place_pose, PoseChainSeed};
use proptest::prelude::*;

/// Step per coordinate: mm for x, y; rad for γ (a platform of ~100 mm turns 0.05 mm).
const STEP: [f64; 3] = [0.05, 0.05, 0.0005];

/// Five-point central differences of `f` at `x0`; column `k` is ∂f/∂X_k.
fn diff<const R: usize>(
    f: impl Fn(Vector3<f64>) -> SVector<f64, R>,
    x0: Vector3<f64>,
) -> SMatrix<f64, R, 3> {
    let mut m = SMatrix::<f64, R, 3>::zeros();
    for k in 0..3 {
        let mut e = Vector3::zeros();
        e[k] = STEP[k];
        let d = (f(x0 - 2.0 * e) - 8.0 * f(x0 - e) + 8.0 * f(x0 + e) - f(x0 + 2.0 * e))
            / (12.0 * STEP[k]);
        m.set_column(k, &d);
    }
    m
}

/// `a` reduced to `(−π, π]`.
fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - tau * (a / tau).round()
}

fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

fn close<const R: usize, const C: usize>(
    what: &str,
    exact: &SMatrix<f64, R, C>,
    numeric: &SMatrix<f64, R, C>,
    scale: f64,
) -> Result<(), TestCaseError> {
    let err = (exact - numeric).amax();
    prop_assert!(
        err <= 1e-6 * scale,
        "{what}: error {err:e} (scale {scale:e})\n{exact}\n{numeric}"
    );
    Ok(())
}

fn check<R: ParallelRobot<N, 3>, const N: usize>(
    robot: &R,
    x0: Vector3<f64>,
    tau: SVector<f64, N>,
    k: SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let (j, h) = robot.jacobian_and_hessian(&x0);
    prop_assert_eq!(j, robot.jacobian(&x0));
    // J against θ(X): each row is ∇θ_i. θ is taken relative to θ(x0) modulo 2π, so a joint
    // angle near ±π does not jump inside the stencil.
    let theta0 = robot.inverse_kinematics(&x0);
    let dtheta = |x: Vector3<f64>| (robot.inverse_kinematics(&x) - theta0).map(wrap);
    let j_cd = diff(dtheta, x0);
    close("J", &j, &j_cd, j.amax())?;
    // H against J, slice by slice (its symmetry is by construction; kinematics/symmetry.rs
    // checks the premise).
    let hs = h.iter().map(|m| m.amax()).fold(0.0, f64::max);
    for kk in 0..3 {
        let col = diff(|x| robot.jacobian(&x).column(kk).into_owned(), x0);
        for i in 0..N {
            for p in 0..3 {
                // ∂J_{i,kk}/∂X_p = H[p][(i, kk)].
                let err = (h[p][(i, kk)] - col[(i, p)]).abs();
                prop_assert!(err <= 1e-6 * hs, "H[{p}][({i},{kk})]: {err:e}");
            }
        }
    }
    // K: d/dX of W(X) = J(X)ᵀ (τ0 + diag(k)(θ(X) − θ(X0))).
    let kk = robot.stiffness(&x0, &tau, &k);
    let k_cd = diff(|x| robot.jacobian(&x).transpose() * (tau + k.component_mul(&dtheta(x))), x0);
    close("K", &kk, &k_cd, kk.amax())?;
    // Ks: d/dX of the frozen-B line-spring wrench of docs/model.md §9.
    let b0 = robot.passive_joints(&x0);
    let r0 = robot.moment_arms(&x0);
    let chains = robot.chains();
    let ks = robot.screw_stiffness(&x0, &tau, &k);
    let ks_cd = diff(
        |x| {
            let p = robot.attachment_points(&x);
            let mut w = Vector3::zeros();
            for i in 0..N {
                let d = p[i] - b0[i];
                let u = d / d.norm();
                let f = tau[i] / r0[i] + k[i] / (r0[i] * r0[i]) * (d.norm() - chains[i].distal);
                let q = p[i] - x.xy();
                w += f * Vector3::new(u.x, u.y, q.x * u.y - q.y * u.x);
            }
            w
        },
        x0,
    );
    close("Ks", &ks, &ks_cd, ks.amax().max(kk.amax()))?;
    // K − Ks = Σ G_iᵀ ΔK_i G_i, G_i = [I₂ | perp(q_i)], ΔK_i the point-task gap at P_i.
    let phi = robot.deviation_angles(&x0);
    let s = robot.distal_directions(&x0);
    let p = robot.attachment_points(&x0);
    let mut gap = Matrix3::zeros();
    for i in 0..N {
        let (b, cot) = (chains[i].distal, 1.0 / phi[i].tan());
        let (si, sp) = (s[i], perp(s[i]));
        let dk: Matrix2<f64> = tau[i] * cot / (r0[i] * b)
            * ((cot + b / r0[i]) * si * si.transpose()
                - (si * sp.transpose() + sp * si.transpose()));
        let q = perp(p[i] - x0.xy());
        let g = Matrix2x3::new(1.0, 0.0, q.x, 0.0, 1.0, q.y);
        gap += g.transpose() * dk * g;
    }
    close("K − Ks", &(kk - ks), &gap, kk.amax().max(ks.amax()))?;
    Ok(())
}

fn chain_seed() -> impl Strategy<Value = PoseChainSeed> {
    ([0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64], [0.0..1.0f64, 0.0..1.0f64])
}

fn pose() -> impl Strategy<Value = Vector3<f64>> {
    (-100.0..100.0f64, -100.0..100.0f64, -20.0..20.0f64)
        .prop_map(|(x, y, g)| Vector3::new(x, y, g.to_radians()))
}

fn vec_in<const N: usize>(lo: f64, hi: f64) -> impl Strategy<Value = SVector<f64, N>> {
    proptest::array::uniform::<_, N>(lo..hi).prop_map(SVector::from)
}

fn stiffnesses<const N: usize>() -> impl Strategy<Value = SVector<f64, N>> {
    vec_in::<N>(2.0, 6.0).prop_map(|e| e.map(|e| 10f64.powf(e)))
}

proptest! {
    #![proptest_config(kinegen_tests::proptest_config("pose_prop"))]

    #[test]
    fn three_chains(x in pose(), seeds in [chain_seed(), chain_seed(), chain_seed()],
                    tau in vec_in::<3>(-500.0, 500.0), k in stiffnesses::<3>()) {
        let (base, a, b, c) = place_pose(x, seeds);
        check(&PoseParam3 { base, a, b, c }, x, tau, k)?;
    }

    #[test]
    fn four_chains(x in pose(), seeds in [chain_seed(), chain_seed(), chain_seed(), chain_seed()],
                   tau in vec_in::<4>(-500.0, 500.0), k in stiffnesses::<4>()) {
        let (base, a, b, c) = place_pose(x, seeds);
        check(&PoseParam4 { base, a, b, c }, x, tau, k)?;
    }

    #[test]
    fn five_chains(x in pose(), seeds in [chain_seed(), chain_seed(), chain_seed(), chain_seed(), chain_seed()],
                   tau in vec_in::<5>(-500.0, 500.0), k in stiffnesses::<5>()) {
        let (base, a, b, c) = place_pose(x, seeds);
        check(&PoseParam5 { base, a, b, c }, x, tau, k)?;
    }

    /// With every c_i = 0 the pose robot is the point robot plus a zero γ column, exactly.
    #[test]
    fn zero_attachments_reduce_to_the_point_task(x in pose(), seeds in [chain_seed(), chain_seed(), chain_seed()],
                                                tau in vec_in::<3>(-500.0, 500.0), k in stiffnesses::<3>()) {
        let seeds = seeds.map(|(s, _)| (s, [0.5, 0.5]));
        let (base, a, b, c) = place_pose(x, seeds);
        let pose_robot = PoseParam3 { base, a, b, c };
        let point_robot = Param3 { base, a, b };
        let xy = x.xy();
        prop_assert_eq!(pose_robot.inverse_kinematics(&x), point_robot.inverse_kinematics(&xy));
        let (jp, jq) = (pose_robot.jacobian(&x), point_robot.jacobian(&xy));
        prop_assert_eq!(jp.fixed_columns::<2>(0).into_owned(), jq);
        prop_assert!(jp.column(2).iter().all(|v| *v == 0.0));
        let (kp, kq) = (pose_robot.stiffness(&x, &tau, &k), point_robot.stiffness(&xy, &tau, &k));
        prop_assert!((kp.fixed_view::<2, 2>(0, 0) - kq).amax() <= 1e-12 * kq.amax());
        let (sp, sq) = (pose_robot.screw_stiffness(&x, &tau, &k), point_robot.screw_stiffness(&xy, &tau, &k));
        prop_assert!((sp.fixed_view::<2, 2>(0, 0) - sq).amax() <= 1e-12 * sq.amax());
    }
}
