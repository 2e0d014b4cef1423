//! The generated functions are generic over the scalar: instantiated with `f32` and with the SIMD
//! lane type `simba::simd::WideF64x4`, they agree with `f64` lane by lane, for R0 (literal
//! geometry) and `Param3` (runtime geometry, both elbows).
//!
//! `WideF64x4` runs the same IEEE operations as `f64` on each lane (`+ − × ÷` and `sqrt` are
//! correctly rounded in both, and simba's `atan2` maps the scalar one over the lanes), so the
//! lanes must match `f64` to the last bits; the check allows 4 ulps of each quantity's scale so
//! that a future vectorised `atan2` would not break it. For `f32` see [`F32_TOL`].

use std::f64::consts::PI;

use kinegen::nalgebra::{SVector, Vector2};
use kinegen::{ParallelRobot, Real};
use kinegen_tests::robots::{Param3, Reference};
use simba::simd::{SimdValue, WideF64x4};

/// Every quantity of docs/model.md §3 at `x`, flattened: `(name, chain, value)`. Angles are
/// named with a leading `∠` so they are compared modulo 2π.
fn quantities<T: Real, R: ParallelRobot<N, 2>, const N: usize>(
    robot: &R,
    x: &SVector<T, 2>,
) -> Vec<(String, usize, T)> {
    let mut out = Vec::new();
    let mut push = |name: &str, i: usize, v: T| out.push((name.to_string(), i, v));
    let (theta, b, s, r) = (
        robot.inverse_kinematics(x),
        robot.passive_joints(x),
        robot.distal_directions(x),
        robot.moment_arms(x),
    );
    let (phi, psi, j, h) =
        (robot.deviation_angles(x), robot.link_angles(x), robot.jacobian(x), robot.hessian(x));
    let (j2, h2) = robot.jacobian_and_hessian(x);
    for i in 0..N {
        push("∠theta", i, theta[i]);
        push("∠phi", i, phi[i]);
        push("∠psi", i, psi[i]);
        push("r", i, r[i]);
        for p in 0..2 {
            push("B", i, b[i][p]);
            push("s", i, s[i][p]);
            push("J", i, j[(i, p)]);
            push("J (jacobian_and_hessian)", i, j2[(i, p)]);
            for k in 0..2 {
                push("H", i, h[k][(i, p)]);
                push("H (jacobian_and_hessian)", i, h2[k][(i, p)]);
            }
        }
    }
    out
}

/// The largest `|value|` per `(name, chain)` of an `f64` evaluation; π for angles.
fn scale(reference: &[(String, usize, f64)], name: &str, chain: usize) -> f64 {
    if name.starts_with('∠') {
        return PI;
    }
    reference
        .iter()
        .filter(|(n, c, _)| n == name && *c == chain)
        .map(|(_, _, v)| v.abs())
        .fold(0.0, f64::max)
}

/// The difference of two values of a quantity, modulo 2π for angles.
fn difference(name: &str, a: f64, b: f64) -> f64 {
    let d = a - b;
    if name.starts_with('∠') {
        (d - 2.0 * PI * (d / (2.0 * PI)).round()).abs()
    } else {
        d.abs()
    }
}

/// Relative tolerance of the `f32` instantiation (of each quantity's scale). The input is rounded
/// to `f32` first and the `f64` reference is evaluated at that rounded input, so only the
/// arithmetic differs. Each quantity is a chain of at most about 30 dependent operations (the
/// Hessian's longest), each adding one `f32` rounding (ε₃₂ = 1.2e-7) relative to its operands,
/// amplified by the cancellations of the formulas (`d − (B − A)`, `a²/D² − al²`; a factor of a
/// few at these well-conditioned poses): about `30 · 3 · 1.2e-7 ≈ 1e-5`. Measured worst: 4.9e-7
/// (H), 1.9e-7 (J), 6e-8 (angles).
const F32_TOL: f64 = 1e-5;

/// 4 ulps of `f64`, relative to each quantity's scale (measured: 0, every lane bit-identical).
const WIDE_TOL: f64 = 4.0 * f64::EPSILON;

fn check_f32<R: ParallelRobot<N, 2>, const N: usize>(robot: &R, poses: &[Vector2<f64>]) {
    for x in poses {
        let x32: SVector<f32, 2> = x.map(|v| v as f32);
        let reference = quantities(robot, &x32.map(f64::from));
        let got = quantities(robot, &x32);
        for ((name, i, want), (_, _, got)) in reference.iter().zip(&got) {
            let tol = F32_TOL * scale(&reference, name, *i);
            let diff = difference(name, f64::from(*got), *want);
            assert!(diff <= tol, "f32 at {x:?}, chain {i}: {name} = {got} vs f64 {want}");
        }
    }
}

fn check_wide<R: ParallelRobot<N, 2>, const N: usize>(robot: &R, poses: &[Vector2<f64>]) {
    for batch in poses.chunks(4) {
        let lane = |k: usize, p: usize| batch[p.min(batch.len() - 1)][k];
        let x = SVector::<WideF64x4, 2>::new(
            WideF64x4::from([lane(0, 0), lane(0, 1), lane(0, 2), lane(0, 3)]),
            WideF64x4::from([lane(1, 0), lane(1, 1), lane(1, 2), lane(1, 3)]),
        );
        let got = quantities(robot, &x);
        for (p, pose) in batch.iter().enumerate() {
            let reference = quantities(robot, pose);
            for ((name, i, want), (_, _, got)) in reference.iter().zip(&got) {
                let got = got.extract(p);
                let tol = WIDE_TOL * scale(&reference, name, *i);
                let diff = difference(name, got, *want);
                assert!(diff <= tol, "lane {p} at {pose:?}, chain {i}: {name} = {got} vs {want}");
            }
        }
    }
}

/// Eight poses on the circle of docs/model.md §6 (diameter 100 mm around R0's base centroid).
fn reference_poses() -> Vec<Vector2<f64>> {
    let c = Vector2::new(200.0, 115.47005383792515);
    (0..8)
        .map(|k| {
            let t = f64::from(k) * PI / 4.0 + 0.1;
            c + 50.0 * Vector2::new(t.cos(), t.sin())
        })
        .collect()
}

/// A `Param3` with unequal links: bases on a circle of radius 250 mm at 90°, 210°, 330°.
fn param3() -> Param3 {
    let at = |deg: f64| {
        let t = deg.to_radians();
        [250.0 * t.cos(), 250.0 * t.sin()]
    };
    Param3 {
        base: [at(90.0), at(210.0), at(330.0)],
        a: [200.0, 180.0, 220.0],
        b: [190.0, 210.0, 170.0],
    }
}

/// Seven poses within 40 mm of the centre of `param3`'s bases.
fn param3_poses() -> Vec<Vector2<f64>> {
    let mut poses = vec![Vector2::new(0.0, 0.0)];
    poses.extend((0..6).map(|k| {
        let t = f64::from(k) * PI / 3.0 + 0.3;
        Vector2::new(40.0 * t.cos(), 40.0 * t.sin())
    }));
    poses
}

/// The poses are reachable and well away from singularities, so the comparisons mean something.
fn assert_healthy<R: ParallelRobot<N, 2>, const N: usize>(robot: &R, poses: &[Vector2<f64>]) {
    for x in poses {
        robot.check_pose(x).unwrap_or_else(|e| panic!("{x:?}: {e:?}"));
        let r = robot.moment_arms(x);
        for (i, c) in robot.chains().iter().enumerate() {
            assert!(r[i].abs() >= 0.2 * c.proximal, "{x:?}: chain {i} near singular");
        }
    }
}

#[test]
fn reference_f32_agrees_with_f64() {
    assert_healthy(&Reference, &reference_poses());
    check_f32(&Reference, &reference_poses());
}

#[test]
fn reference_wide_f64x4_agrees_with_f64() {
    check_wide(&Reference, &reference_poses());
}

#[test]
fn param3_f32_agrees_with_f64() {
    assert_healthy(&param3(), &param3_poses());
    check_f32(&param3(), &param3_poses());
}

#[test]
fn param3_wide_f64x4_agrees_with_f64() {
    // Seven poses: the second batch repeats its last pose in the spare lane.
    check_wide(&param3(), &param3_poses());
}
