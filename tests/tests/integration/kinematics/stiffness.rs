//! Stiffness K (exact, conservative congruence) and Ks (the paper's screw model), docs/model.md
//! §3.
//!
//! Oracles: central differences of the restoring load `F(x)` for K and of the frozen-B
//! line-spring wrench `w(x)` for Ks, both written here from their definitions; and the closed
//! form of `K − Ks`, evaluated here from φ, r, s and b (the implementation never uses it).

use kinegen::nalgebra::{Matrix2, SVector, Vector2};
use kinegen::ParallelRobot;
use kinegen_tests::robots::Reference;
use kinegen_tests::sample::{param3, param4, ChainSeed};
use proptest::prelude::*;

fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// Fourth-order central differences of `f` at `x0` (the five-point stencil), column `k` =
/// ∂f/∂x_k.
fn jacobian_cd(f: impl Fn(Vector2<f64>) -> Vector2<f64>, x0: Vector2<f64>, h: f64) -> Matrix2<f64> {
    let mut m = Matrix2::zeros();
    for k in 0..2 {
        let mut e = Vector2::zeros();
        e[k] = h;
        let d =
            (f(x0 - 2.0 * e) - 8.0 * f(x0 - e) + 8.0 * f(x0 + e) - f(x0 + 2.0 * e)) / (12.0 * h);
        m.set_column(k, &d);
    }
    m
}

/// `F(x) = J(x)ᵀ (τ0 + diag(k)(θ(x) − θ(x0)))`, the load the actuators resist after a move.
fn restoring_load<R: ParallelRobot<N, 2>, const N: usize>(
    robot: &R,
    x0: Vector2<f64>,
    tau: SVector<f64, N>,
    k: SVector<f64, N>,
) -> impl Fn(Vector2<f64>) -> Vector2<f64> + '_ {
    let theta0 = robot.inverse_kinematics(&x0);
    move |x| {
        // θ(x) − θ(x0) modulo 2π: a joint angle near ±π must not jump by 2π.
        let tau_2pi = std::f64::consts::TAU;
        let dtheta =
            (robot.inverse_kinematics(&x) - theta0).map(|a| a - tau_2pi * (a / tau_2pi).round());
        robot.jacobian(&x).transpose() * (tau + k.component_mul(&dtheta))
    }
}

/// `w(x) = Σ f_i(x) s_i(x)` with every B_i frozen at its x0 position,
/// `s_i(x) = (x − B_i0)/|x − B_i0|` and `f_i(x) = f_i0 + (k_i / r_i²) s_i0·(x − x0)`.
fn line_spring_wrench<R: ParallelRobot<N, 2>, const N: usize>(
    robot: &R,
    x0: Vector2<f64>,
    tau: SVector<f64, N>,
    k: SVector<f64, N>,
) -> impl Fn(Vector2<f64>) -> Vector2<f64> {
    let b0 = robot.passive_joints(&x0);
    let s0 = robot.distal_directions(&x0);
    let r0 = robot.moment_arms(&x0);
    move |x| {
        let mut w = Vector2::zeros();
        for i in 0..N {
            let s = (x - b0[i]).normalize();
            let f = tau[i] / r0[i] + k[i] / (r0[i] * r0[i]) * s0[i].dot(&(x - x0));
            w += f * s;
        }
        w
    }
}

/// The closed form of docs/model.md §3:
/// `K − Ks = Σ τ_i cot φ_i / (r_i b_i) [(cot φ_i + b_i/r_i) s sᵀ − (s s⊥ᵀ + s⊥ sᵀ)]`.
fn closed_form_gap<R: ParallelRobot<N, 2>, const N: usize>(
    robot: &R,
    x: Vector2<f64>,
    tau: SVector<f64, N>,
) -> Matrix2<f64> {
    let phi = robot.deviation_angles(&x);
    let r = robot.moment_arms(&x);
    let s = robot.distal_directions(&x);
    let chains = robot.chains();
    let mut d = Matrix2::zeros();
    for i in 0..N {
        let b = chains[i].distal;
        let cot = 1.0 / phi[i].tan();
        let (si, sp) = (s[i], perp(s[i]));
        d += tau[i] * cot / (r[i] * b)
            * ((cot + b / r[i]) * si * si.transpose()
                - (si * sp.transpose() + sp * si.transpose()));
    }
    d
}

/// Checks K, Ks and their gap for one robot, pose, torques and stiffnesses.
///
/// Step and tolerance: h = 0.05 mm. The shortest length scale of a sample is the base distance
/// D ≥ 2·100·sin 15° ≈ 52 mm (links 100–300 mm, ψ ≥ 30°), and a plain central difference with
/// its (h/D)² truncation error was seen to reach 2e-6 there; the five-point stencil's error is
/// about (h/D)⁴ ≈ 1e-12 relative, rounding about ε·|F|/h ≈ 2e-16·10/0.05 ≈ 4e-14 N/mm against
/// |K| ≥ 1e-3 N/mm. A relative error of 1e-6 (to the largest entry of K) is a real
/// disagreement, not noise.
fn check<R: ParallelRobot<N, 2>, const N: usize>(
    robot: &R,
    x0: Vector2<f64>,
    tau: SVector<f64, N>,
    k: SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let h = 0.05;
    let kk = robot.stiffness(&x0, &tau, &k);
    let ks = robot.screw_stiffness(&x0, &tau, &k);
    let k_cd = jacobian_cd(restoring_load(robot, x0, tau, k), x0, h);
    let ks_cd = jacobian_cd(line_spring_wrench(robot, x0, tau, k), x0, h);
    let scale = kk.amax().max(ks.amax());
    prop_assert!((kk - k_cd).amax() <= 1e-6 * scale, "K {kk} vs central differences {k_cd}");
    prop_assert!((ks - ks_cd).amax() <= 1e-6 * scale, "Ks {ks} vs central differences {ks_cd}");
    // K and Ks are symmetric by construction (the generator mirrors the upper triangle), so a
    // symmetry assertion here could not fail. Both off-diagonal entries are checked above against
    // independent differences (∂F_y/∂x and ∂F_x/∂y), and kinematics/symmetry.rs checks the
    // premise, the symmetry of each chain's Hessian, with both orders differentiated.
    // The gap is independent of k and equals the closed form (rounding: differences of
    // numbers of size |K|, so 1e-9 relative).
    let gap = closed_form_gap(robot, x0, tau);
    prop_assert!((kk - ks - gap).amax() <= 1e-9 * scale, "K − Ks {} vs {gap}", kk - ks);
    Ok(())
}

fn seed() -> impl Strategy<Value = ChainSeed> {
    [0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64]
}

fn torques<const N: usize>() -> impl Strategy<Value = SVector<f64, N>> {
    proptest::array::uniform::<_, N>(-500.0..500.0f64).prop_map(SVector::from)
}

/// Actuator stiffnesses log-uniform in [1e2, 1e6] N·mm/rad.
fn stiffnesses<const N: usize>() -> impl Strategy<Value = SVector<f64, N>> {
    proptest::array::uniform::<_, N>(2.0..6.0f64)
        .prop_map(|e| SVector::from(e.map(|e| 10f64.powf(e))))
}

proptest! {
    #![proptest_config(kinegen_tests::proptest_config("stiffness"))]

    #[test]
    fn stiffness_three_chains(
        c in [-100.0..100.0f64, -100.0..100.0f64],
        seeds in [seed(), seed(), seed()],
        tau in torques::<3>(),
        k in stiffnesses::<3>(),
    ) {
        let x0 = Vector2::from(c);
        check(&param3(x0, seeds), x0, tau, k)?;
    }

    #[test]
    fn stiffness_four_chains(
        c in [-100.0..100.0f64, -100.0..100.0f64],
        seeds in [seed(), seed(), seed(), seed()],
        tau in torques::<4>(),
        k in stiffnesses::<4>(),
    ) {
        let x0 = Vector2::from(c);
        check(&param4(x0, seeds), x0, tau, k)?;
    }
}

#[test]
fn line_forces_and_lines_are_the_paper_screws() {
    let x = Vector2::new(210.0, 100.0);
    let tau = SVector::<f64, 3>::new(120.0, -80.0, 35.0);
    let f = Reference.line_forces(&x, &tau);
    let r = Reference.moment_arms(&x);
    let s = Reference.distal_directions(&x);
    let lines = Reference.distal_lines(&x);
    let mut load = Vector2::zeros();
    for i in 0..3 {
        assert!((f[i] - tau[i] / r[i]).abs() < 1e-12);
        assert!((lines[i].xy() - s[i]).amax() < 1e-15);
        assert!((lines[i].z - (x.x * s[i].y - x.y * s[i].x)).abs() < 1e-9);
        load += f[i] * s[i];
    }
    // The line forces balance the same load as Jᵀτ.
    let jt_tau = Reference.jacobian(&x).transpose() * tau;
    assert!((load - jt_tau).amax() < 1e-12);
}

/// docs/model.md §3: ‖Ks − K‖/‖K‖ (Frobenius) along the R0 circle with the minimum-norm torques
/// of F = [1, 1] N. Printed for the record and checked against the expected values the README
/// quotes (mean / max ≈ 5.3e-4 / 7.7e-4 at k = 1e5, 5.2e-2 / 7.4e-2 at k = 1e3).
#[test]
fn screw_stiffness_gap_along_the_reference_circle() {
    let centre = Vector2::new(200.0, 115.47005383792515);
    let f = Vector2::new(1.0, 1.0);
    for (k_value, mean_expected, max_expected) in [(1e5, 5.3e-4, 7.7e-4), (1e3, 5.2e-2, 7.4e-2)] {
        let k = SVector::<f64, 3>::repeat(k_value);
        let (mut sum, mut max) = (0.0f64, 0.0f64);
        for i in 0..360 {
            let t = (i as f64).to_radians();
            let x = centre + 50.0 * Vector2::new(t.cos(), t.sin());
            let j = Reference.jacobian(&x);
            // Minimum-norm torques τ = J (JᵀJ)⁻¹ F, computed here with nalgebra's inverse.
            let tau = j * (j.transpose() * j).try_inverse().expect("regular pose") * f;
            let kk = Reference.stiffness(&x, &tau, &k);
            let ks = Reference.screw_stiffness(&x, &tau, &k);
            let gap = (ks - kk).norm() / kk.norm();
            sum += gap;
            max = max.max(gap);
        }
        let mean = sum / 360.0;
        println!("k = {k_value:e} N·mm/rad: ‖Ks − K‖/‖K‖ mean {mean:.3e}, max {max:.3e}");
        // The expected values are quoted to two digits.
        assert!((mean / mean_expected - 1.0).abs() < 0.02, "mean {mean:e}");
        assert!((max / max_expected - 1.0).abs() < 0.02, "max {max:e}");
    }
}
