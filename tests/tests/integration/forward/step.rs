//! The generated `forward_step` (one Gauss–Newton step of forward kinematics, docs/model.md §10)
//! against oracles computed here from the other generated functions and nalgebra: the step
//! itself, quadratic convergence, the least-squares pose of a redundant robot with a bad
//! encoder, wrapping of the measured angles, and SIMD lanes.

use std::f64::consts::{PI, TAU};

use kinegen::nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector2, Vector3};
use kinegen::ParallelRobot;
use kinegen_tests::robots::{Reference, R1, R2};
use simba::simd::{SimdValue, WideF64x4};

/// `wrap(d)` to `(−π, π]`.
fn wrap(d: f64) -> f64 {
    d.sin().atan2(d.cos())
}

/// The step as docs/model.md §10 defines it, `δ = (JᵀJ)⁻¹ Jᵀ d = J⁺ d`, from
/// `inverse_kinematics` and `jacobian`, as the least-squares solution of `J δ = d` by SVD of `J`
/// (not the generated adjugate of `JᵀJ`, and better conditioned: cond(J), not cond(J)²).
fn oracle_step<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    theta: &SVector<f64, N>,
    x: &SVector<f64, M>,
) -> SVector<f64, M> {
    let j: SMatrix<f64, N, M> = robot.jacobian(x);
    let d = (theta - robot.inverse_kinematics(x)).map(wrap);
    let j = DMatrix::from_iterator(N, M, j.iter().copied());
    let d = DVector::from_iterator(N, d.iter().copied());
    let step = j.svd(true, true).solve(&d, 1e-300).expect("svd solves");
    x + SVector::<f64, M>::from_iterator(step.iter().copied())
}

/// R0's base centroid (mm), the centre of the paper's paths.
const CENTROID: Vector2<f64> = Vector2::new(200.0, 115.47005383792515);

/// Two steps from `x` agree: the generated one solves the normal equations, so it carries an
/// error of about `cond(JᵀJ)·ε·|δ|`; cond(JᵀJ) stays below ~1e4 on these poses (R1's raw
/// cond(J) is 68 at its centre, 86 at the worst pose here), so 1e-10·|δ| leaves a margin of
/// about 50, plus the rounding of `x + δ` itself.
fn step_close<const M: usize>(
    a: &SVector<f64, M>,
    b: &SVector<f64, M>,
    x: &SVector<f64, M>,
) -> bool {
    let (da, db) = (a - x, b - x);
    (da - db).norm() <= 1e-10 * db.norm() + 4.0 * f64::EPSILON * x.norm()
}

fn close<const M: usize>(a: &SVector<f64, M>, b: &SVector<f64, M>, tol: f64) -> bool {
    (a - b).norm() <= tol * (1.0 + b.norm())
}

#[test]
fn the_step_matches_its_formula() {
    let theta0 = Reference.inverse_kinematics(&CENTROID);
    for k in 0..50 {
        let t = k as f64;
        let x = CENTROID + Vector2::new(30.0 * (0.7 * t).sin(), 25.0 * (1.1 * t).cos());
        let theta = theta0.map(|v| v + 0.05 * (t * 0.3).sin());
        let (got, want) = (Reference.forward_step(&theta, &x), oracle_step(&Reference, &theta, &x));
        assert!(step_close(&got, &want, &x), "R0 at {x}: {got} vs {want}");
    }
    for robot_case in 0..2 {
        for k in 0..50 {
            let t = k as f64;
            let x = Vector3::new(20.0 * (0.7 * t).sin(), 15.0 * (1.3 * t).cos(), 0.3 * t.sin());
            let x0 = x + Vector3::new(2.0, -1.5, 0.02);
            if robot_case == 0 {
                let theta = R1.inverse_kinematics(&x);
                let got = R1.forward_step(&theta, &x0);
                assert!(step_close(&got, &oracle_step(&R1, &theta, &x0), &x0), "R1 at {x0}");
            } else {
                let theta = R2.inverse_kinematics(&x);
                let got = R2.forward_step(&theta, &x0);
                assert!(step_close(&got, &oracle_step(&R2, &theta, &x0), &x0), "R2 at {x0}");
            }
        }
    }
}

/// From a guess a few mm and degrees off, the error shrinks by squares: e_{k+1} ≤ C e_k².
#[test]
fn convergence_is_quadratic() {
    let x = Vector3::new(12.0, -7.0, 0.25);
    let theta = R1.inverse_kinematics(&x);
    let mut guess = x + Vector3::new(3.0, -2.0, 0.05);
    let mut errors = vec![(guess - x).norm()];
    for _ in 0..4 {
        guess = R1.forward_step(&theta, &guess);
        errors.push((guess - x).norm());
    }
    println!("errors {errors:?}");
    for k in 0..2 {
        // Quadratic: the exponent of the error roughly doubles (C ≈ 1e-2 here, so allow 1e-1).
        assert!(errors[k + 1] <= 1e-1 * errors[k] * errors[k], "{errors:?}");
    }
    assert!(errors[3] < 1e-9, "{errors:?}");
}

/// Measured angles are wrapped: adding multiples of 2π changes nothing (to rounding).
#[test]
fn measured_angles_are_wrapped() {
    let x = CENTROID + Vector2::new(10.0, -5.0);
    let theta = Reference.inverse_kinematics(&x);
    let guess = x + Vector2::new(1.0, 1.0);
    let a = Reference.forward_step(&theta, &guess);
    let shifted = theta + SVector::<f64, 3>::new(TAU, -2.0 * TAU, 3.0 * TAU);
    let b = Reference.forward_step(&shifted, &guess);
    assert!(close(&a, &b, 1e-12), "{a} vs {b}");
    // A measurement near ±π on the other side of the cut still gives a small step.
    let theta = SVector::<f64, 3>::new(PI - 1e-9, -PI + 1e-9, 0.0);
    let step = Reference.forward_step(&theta, &guess) - guess;
    assert!(step.iter().all(|v| v.is_finite()));
}

/// R2 (four chains, one redundant) with a 1e-3 rad error on one encoder: the fixed point of the
/// step is the least-squares pose, where `Jᵀ wrap(θ − θ(x)) = 0`. Checked against the same
/// minimisation done by the test's own SVD steps, and against the linearised prediction of the
/// residual, `r ≈ (I − J J⁺) e` for the encoder error `e`.
#[test]
fn a_bad_encoder_gives_the_least_squares_pose() {
    let x = Vector3::new(5.0, 8.0, -0.1);
    let mut theta = R2.inverse_kinematics(&x);
    theta[2] += 1e-3;
    let (mut guess, mut oracle) = (x, x);
    for _ in 0..20 {
        guess = R2.forward_step(&theta, &guess);
        oracle = oracle_step(&R2, &theta, &oracle);
    }
    assert!((guess - oracle).norm() <= 1e-10, "{guess} vs {oracle}");
    let j = R2.jacobian(&guess);
    let residual = (theta - R2.inverse_kinematics(&guess)).map(wrap);
    let gradient = j.transpose() * residual;
    assert!(gradient.norm() <= 1e-12 * j.norm() * residual.norm(), "gradient {gradient}");
    let j0 = R2.jacobian(&x);
    let mut e = SVector::<f64, 4>::zeros();
    e[2] = 1e-3;
    let pinv = j0.pseudo_inverse(1e-15).expect("full rank");
    let predicted = e - j0 * (pinv * e);
    // The linearisation drops `H δx²`: |δx| = |J⁺e| ≈ 0.2 mm and |H| ≈ 1e-4 /mm² here, so about
    // 4e-6 rad, under 1e-2 of |r| ≈ 7e-4 rad.
    assert!((residual - predicted).norm() <= 1e-2 * predicted.norm(), "{residual} vs {predicted}");
    assert!(residual.norm() > 1e-4, "the inconsistency shows in the residual");
}

/// On f64x4 lanes the step equals the f64 step lane by lane. Not to the bit: `wide`'s `sin` and
/// `cos` are polynomial approximations a few ulps from the scalar ones, and the step passes that
/// on amplified by its sensitivity to `θ` (about 1e2 mm/rad at these poses), so lanes differ by
/// up to ~1e-15 relative (seen); 1e-12 leaves a wide margin while a lane mix-up is O(1).
#[test]
fn lanes_match_f64() {
    let xs: Vec<Vector3<f64>> = (0..4)
        .map(|l| Vector3::new(3.0 * l as f64, -2.0 * l as f64, 0.1 * l as f64 - 0.15))
        .collect();
    let thetas: Vec<SVector<f64, 3>> = xs.iter().map(|x| R1.inverse_kinematics(x)).collect();
    let guesses: Vec<Vector3<f64>> = xs.iter().map(|x| x + Vector3::new(1.0, 0.5, 0.01)).collect();
    let lanes = |f: &dyn Fn(usize, usize) -> f64, n: usize| {
        SVector::<WideF64x4, 3>::from_fn(|i, _| {
            let _ = n;
            WideF64x4::from([f(0, i), f(1, i), f(2, i), f(3, i)])
        })
    };
    let theta = lanes(&|l, i| thetas[l][i], 3);
    let guess = lanes(&|l, i| guesses[l][i], 3);
    let wide = R1.forward_step(&theta, &guess);
    for l in 0..4 {
        let scalar = R1.forward_step(&thetas[l], &guesses[l]);
        for i in 0..3 {
            let w = wide[i].extract(l);
            assert!((w - scalar[i]).abs() <= 1e-12 * (1.0 + scalar[i].abs()), "lane {l}, {i}");
        }
    }
}

/// At an unreachable pose the step is non-finite, never a panic.
#[test]
fn an_unreachable_pose_gives_non_finite() {
    let theta = Reference.inverse_kinematics(&CENTROID);
    let far = Vector2::new(5000.0, 0.0);
    assert!(Reference.forward_step(&theta, &far).iter().any(|v: &f64| !v.is_finite()));
}
