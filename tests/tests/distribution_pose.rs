//! `kinegen::distribution` for the pose task (docs/model.md §9, M = 3): the check values on R1
//! and R2, property tests over random pose robots with 3, 4 and 5 chains, the exact
//! min-max against an independent vertex enumeration (including constructed coplanar rows, the
//! degenerate case), SIMD lanes, and the checked errors.
//!
//! Robot cases come from `place_pose`: a random pose (γ within ±20°) and per chain a random
//! attachment point, link lengths and interior angle, each base placed so that the chain closes.
//! Wrenches `W = (F_x, F_y, M_z)` (N, N, N·mm, moment about C) have a random direction in the
//! scaled space `(F_x, F_y, M_z / 100 mm)` and a magnitude over six decades. Cases with
//! `cond(J) > 1e4` (distal lines nearly concurrent) are rejected, so that the checks of
//! optimality and homogeneity are not blurred by conditioning; the balance of `Jᵀτ = W` itself
//! is tested up to the rank threshold in `equilibrium.rs`.
//!
//! Direct cases take random rows `J_k = [cos α, sin α, m] / r` (any 3-vector is a pose
//! Jacobian row for some chain); degenerate ones put a group of 3 to N − 1 rows in one plane
//! `y⊥` (some of them parallel copies) and build `W` from torques certified optimal by `y`.

use kinegen::distribution::kernel::{
    max_abs, min_max, min_max_value, min_norm, null_space_basis, null_space_projector,
    paper_weighted, weighted_pseudo_inverse,
};
use kinegen::distribution::{
    distribute, DistributionError, Distributor, Method, BALANCE_TOLERANCE,
};
use kinegen::nalgebra::{Matrix3, SMatrix, SVector, Vector2, Vector3};
use kinegen::{KinematicsError, ParallelRobot};
use kinegen_tests::robots::{PoseParam3, PoseParam4, PoseParam5, R1, R2};
use kinegen_tests::sample::{place_pose, PoseChainSeed};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::TestRunner;
use simba::simd::{SimdValue, WideF64x4};
use std::f64::consts::PI;

/// The methods defined for the pose task, in the order of [`Method::ALL`] without `Geometric`.
const METHODS: [Method; 3] = [Method::MinNorm, Method::WeightedPseudoInverse, Method::MinMax];

fn all<const N: usize>(j: &SMatrix<f64, N, 3>, w: &Vector3<f64>) -> [SVector<f64, N>; 3] {
    [min_norm(j, w), paper_weighted(j, w), min_max(j, w)]
}

fn rel_residual<const N: usize>(
    j: &SMatrix<f64, N, 3>,
    tau: &SVector<f64, N>,
    w: &Vector3<f64>,
) -> f64 {
    (j.transpose() * tau - w).norm() / w.norm()
}

/// `cond(J)` from the eigenvalues of the 3×3 Gram matrix.
fn cond<const N: usize>(j: &SMatrix<f64, N, 3>) -> f64 {
    let e = Matrix3::from(j.transpose() * j).symmetric_eigenvalues();
    (e.max() / e.min()).sqrt()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs())
}

/// Vertex enumeration of the LP `min z s.t. Jᵀτ = W, −z ≤ τ_i ≤ z` in the `N + 1` unknowns
/// `(τ, z)`. A vertex has `N + 1` independent active constraints: the 3 equations and `N − 2`
/// bounds `τ_i = σ_i z` (both bounds of one row are active only at `z = 0`). So for every pair
/// `{a, b}` of rows left inside and every sign pattern `σ` on the others, solve
/// `[Σ σ_i J_i, J_a, J_b] (z, τ_a, τ_b) = W` and keep the feasible solutions
/// (`|τ_a|, |τ_b| ≤ z`). The polyhedron has no lines and `z ≥ 0`, so the optimum is a vertex.
/// Returns `z*` and an optimal `τ`.
fn vertex_min_max<const N: usize>(
    j: &SMatrix<f64, N, 3>,
    w: &Vector3<f64>,
) -> (f64, SVector<f64, N>) {
    let mut best = (f64::INFINITY, SVector::<f64, N>::repeat(f64::NAN));
    for a in 0..N {
        for b in a + 1..N {
            let rest: Vec<usize> = (0..N).filter(|&i| i != a && i != b).collect();
            for mask in 0..1u32 << rest.len() {
                let sign = |bit: usize| if mask >> bit & 1 == 1 { 1.0 } else { -1.0 };
                let mut v = Vector3::zeros();
                for (bit, &i) in rest.iter().enumerate() {
                    v += j.row(i).transpose() * sign(bit);
                }
                let (ja, jb) = (j.row(a).transpose(), j.row(b).transpose());
                let m = Matrix3::from_columns(&[v, ja, jb]);
                if m.determinant().abs() <= 1e-10 * v.norm() * ja.norm() * jb.norm() {
                    continue;
                }
                let s = m.try_inverse().unwrap() * w;
                let z = s[0];
                let inside = s[1].abs() <= z * (1.0 + 1e-10) && s[2].abs() <= z * (1.0 + 1e-10);
                if z >= 0.0 && inside && z < best.0 {
                    let mut tau = SVector::<f64, N>::zeros();
                    for (bit, &i) in rest.iter().enumerate() {
                        tau[i] = sign(bit) * z;
                    }
                    (tau[a], tau[b]) = (s[1], s[2]);
                    best = (z, tau);
                }
            }
        }
    }
    best
}

/// The plain rule of docs/model.md §9 without the degenerate-case reduction, as an oracle of how
/// often the reduction matters: `τ_k = z* sign(J_k · y*)` off the arg-max pair, the pair solved.
fn plain_rule<const N: usize>(j: &SMatrix<f64, N, 3>, w: &Vector3<f64>) -> SVector<f64, N> {
    let mut best = (-1.0, 0, 1, Vector3::zeros());
    for a in 0..N {
        for b in a + 1..N {
            let y = j.row(a).transpose().cross(&j.row(b).transpose());
            let den: f64 = (0..N)
                .filter(|&k| k != a && k != b)
                .map(|k| j.row(k).transpose().dot(&y).abs())
                .sum();
            let q = w.dot(&y).abs() / den;
            let vertex = y.norm() > 1024.0 * f64::EPSILON * j.row(a).norm() * j.row(b).norm();
            if vertex && q > best.0 {
                best = (q, a, b, y * w.dot(&y).signum());
            }
        }
    }
    let (z, a, b, y) = best;
    let mut tau = SVector::<f64, N>::from_fn(|k, _| z * j.row(k).transpose().dot(&y).signum());
    (tau[a], tau[b]) = (0.0, 0.0);
    let rest = w - j.transpose() * tau;
    let (ja, jb) = (j.row(a).transpose(), j.row(b).transpose());
    let m = kinegen::nalgebra::Matrix2::new(ja.dot(&ja), ja.dot(&jb), ja.dot(&jb), jb.dot(&jb));
    let s = m.try_inverse().unwrap_or(kinegen::nalgebra::Matrix2::repeat(f64::NAN))
        * Vector2::new(ja.dot(&rest), jb.dot(&rest));
    (tau[a], tau[b]) = (s[0], s[1]);
    tau
}

/// The properties every full-rank case must have, whatever its chain count.
fn check_matrix<const N: usize>(
    j: &SMatrix<f64, N, 3>,
    w: &Vector3<f64>,
) -> Result<(), TestCaseError> {
    let taus = all(j, w);
    for (m, tau) in METHODS.iter().zip(&taus) {
        prop_assert!(tau.iter().all(|v| v.is_finite()), "{m}: {tau}");
        let res = rel_residual(j, tau, w);
        prop_assert!(res <= 1e-9, "{m}: residual {res:e}, cond {}", cond(j));
    }
    let norm_m = taus[0].norm();
    let peak = max_abs(&taus[2]);
    for (m, tau) in METHODS.iter().zip(&taus) {
        prop_assert!(norm_m <= tau.norm() * (1.0 + 1e-9), "{m} has a smaller norm than min-norm");
        prop_assert!(peak <= max_abs(tau) * (1.0 + 1e-9), "{m} beats min-max: {}", max_abs(tau));
    }
    prop_assert!(close(peak, min_max_value(j, w), 1e-12));
    let (brute, optimum) = vertex_min_max(j, w);
    prop_assert!(close(peak, brute, 1e-9), "min-max {peak} vs vertex enumeration {brute}");
    prop_assert!(rel_residual(j, &optimum, w) <= 1e-8, "the oracle's vertex is infeasible");
    // Equal weights give min-norm; the null-space projector and basis.
    let eq = weighted_pseudo_inverse(j, w, &SVector::repeat(7.5));
    prop_assert!((eq - taus[0]).norm() <= 1e-12 * norm_m);
    let p = null_space_projector(j);
    prop_assert!((j.transpose() * p).norm() <= 1e-9 * j.norm());
    prop_assert!((p * p - p).norm() <= 1e-9 && p == p.transpose());
    prop_assert!((p.trace() - (N as f64 - 3.0)).abs() <= 1e-9);
    // Every method is homogeneous in W (the paper's weights only where τ_m has no zero entry,
    // which would make W = diag|τ_m| a function of the last bits).
    let scale = -37.25;
    let scaled = all(j, &(w * scale));
    let noisy = taus[0].amin() <= 1e-6 * taus[0].amax();
    for (k, (tau, big)) in taus.iter().zip(&scaled).enumerate() {
        if METHODS[k] == Method::WeightedPseudoInverse && noisy {
            continue;
        }
        prop_assert!((big - tau * scale).norm() <= 1e-9 * big.norm(), "{} scale", METHODS[k]);
    }
    if N == 3 {
        // Not redundant: every method is the unique J⁻ᵀW.
        let j3 = Matrix3::from_fn(|r, k| j[(r, k)]);
        let unique = j3.transpose().try_inverse().unwrap() * w;
        for (m, tau) in METHODS.iter().zip(&taus) {
            let diff = (Vector3::from_fn(|r, _| tau[r]) - unique).norm();
            prop_assert!(diff <= 1e-9 * unique.norm(), "{m}: {tau} vs {unique}");
        }
    }
    Ok(())
}

fn check_basis<const N: usize, const K: usize>(
    j: &SMatrix<f64, N, 3>,
) -> Result<(), TestCaseError> {
    let basis: SMatrix<f64, N, K> = null_space_basis(j);
    prop_assert!((j.transpose() * basis).norm() <= 1e-12 * j.norm());
    prop_assert!((basis.transpose() * basis - SMatrix::<f64, K, K>::identity()).norm() <= 1e-12);
    Ok(())
}

/// [`check_matrix`] on the robot's `J`, and [`distribute`] returning exactly the functions'
/// results (and the typed error for the geometric method).
fn check_robot<R: ParallelRobot<N, 3>, const N: usize>(
    robot: &R,
    x: &Vector3<f64>,
    w: &Vector3<f64>,
) -> Result<(), TestCaseError> {
    let psi = robot.link_angles(x);
    prop_assert!(psi.iter().all(|p| p.sin() >= 0.5 - 1e-9), "{psi}");
    let j = robot.jacobian(x);
    check_matrix(&j, w)?;
    for (m, tau) in METHODS.iter().zip(all(&j, w)) {
        prop_assert_eq!(distribute(robot, x, w, *m).map(|d| d.tau), Ok(tau));
    }
    let err = distribute(robot, x, w, Method::Geometric).map(|d| d.tau);
    prop_assert_eq!(
        err,
        Err(DistributionError::Unsupported { method: Method::Geometric, task_dim: 3 })
    );
    Ok(())
}

fn chain_seed() -> impl Strategy<Value = PoseChainSeed> {
    ([0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64], [0.0..1.0f64, 0.0..1.0f64])
}

fn pose() -> impl Strategy<Value = Vector3<f64>> {
    (-100.0..100.0f64, -100.0..100.0f64, -20.0..20.0f64)
        .prop_map(|(x, y, g)| Vector3::new(x, y, g.to_radians()))
}

/// A wrench with a random direction in `(F_x, F_y, M_z / 100 mm)` and a magnitude in
/// `[1e-3, 1e3]` N.
fn wrench() -> impl Strategy<Value = Vector3<f64>> {
    (0.0..2.0 * PI, -1.0..1.0f64, -3.0..3.0f64).prop_map(|(t, h, e)| {
        let r = (1.0 - h * h).sqrt();
        Vector3::new(r * t.cos(), r * t.sin(), 100.0 * h) * 10f64.powf(e)
    })
}

macro_rules! pose_robot {
    ($name:ident, $robot:ident, $n:literal) => {
        fn $name() -> impl Strategy<Value = ($robot, Vector3<f64>, Vector3<f64>)> {
            (pose(), proptest::array::uniform::<_, $n>(chain_seed()), wrench())
                .prop_map(|(x, seeds, w)| {
                    let (base, a, b, c) = place_pose(x, seeds);
                    ($robot { base, a, b, c }, x, w)
                })
                .prop_filter("cond(J) ≤ 1e4", |(r, x, _)| cond(&r.jacobian(x)) <= 1e4)
        }
    };
}

pose_robot!(pose3, PoseParam3, 3);
pose_robot!(pose4, PoseParam4, 4);
pose_robot!(pose5, PoseParam5, 5);

/// A random row `[cos α, sin α, m] / r`: `|r| ∈ [20, 400]` mm, `m ∈ [−100, 100]` mm.
fn direct_row() -> impl Strategy<Value = Vector3<f64>> {
    (0.0..2.0 * PI, 20.0..400.0f64, any::<bool>(), -100.0..100.0f64).prop_map(|(a, r, pos, m)| {
        let r = if pos { r } else { -r };
        Vector3::new(a.cos(), a.sin(), m) / r
    })
}

fn direct<const N: usize>() -> impl Strategy<Value = (SMatrix<f64, N, 3>, Vector3<f64>)> {
    (prop::collection::vec(direct_row(), N), wrench())
        .prop_map(|(rows, w)| (SMatrix::from_fn(|i, k| rows[i][k]), w))
        .prop_filter("cond(J) ≤ 1e4", |(j, _)| cond(j) <= 1e4)
}

/// A case whose min-max optimum is degenerate: rows `P` (a random group of 3 to N − 1 rows) lie
/// in the plane `y⊥` of a random unit `y`, some of them (`copies`) parallel to the group's first
/// row, either sense, scaled. `W = Jᵀτ` with `τ_k = z sign(J_k · y)` off `P` and interior
/// values (`|τ_k| ≤ 0.95 z`) on `P`: `y` certifies the value `z` (`y · W = z Σ |J_k · y|`, the
/// dual bound, met by `τ`). Returns `J`, `W` and `z`.
#[allow(clippy::type_complexity)]
fn degenerate<const N: usize>() -> impl Strategy<Value = (SMatrix<f64, N, 3>, Vector3<f64>, f64)> {
    let group = (3..N).prop_flat_map(|g| prop::sample::subsequence((0..N).collect::<Vec<_>>(), g));
    let normal = (0.0..2.0 * PI, -1.0..1.0f64).prop_map(|(t, h)| {
        Vector3::new((1.0 - h * h).sqrt() * t.cos(), (1.0 - h * h).sqrt() * t.sin(), h / 100.0)
    });
    let in_plane = prop::collection::vec((0.0..2.0 * PI, 0.5..20.0f64), N);
    let copies = prop::collection::vec((0..4u8, any::<bool>(), 0.3..3.0f64), N);
    let interior = prop::collection::vec(-0.95..0.95f64, N);
    (
        prop::collection::vec(direct_row(), N),
        group,
        normal,
        in_plane,
        copies,
        interior,
        -3.0..3.0f64,
    )
        .prop_map(|(rows, group, y, in_plane, copies, interior, e)| {
            let mut j = SMatrix::<f64, N, 3>::from_fn(|i, k| rows[i][k]);
            // An orthonormal basis of y⊥ (y is not normalised, so normalise here).
            let yn = y.normalize();
            let e1 = yn.cross(&Vector3::new(0.3, -0.5, 0.8)).normalize();
            let e2 = yn.cross(&e1);
            let first = group[0];
            for &k in &group {
                let (angle, len) = in_plane[k];
                let row = (e1 * angle.cos() + e2 * angle.sin()) * (len / 200.0);
                j.set_row(k, &row.transpose());
            }
            for &k in &group[1..] {
                let (kind, sense, lambda) = copies[k];
                // A quarter of the group's other rows are parallel copies of its first row.
                if kind == 0 {
                    let row = j.row(first) * if sense { lambda } else { -lambda };
                    j.set_row(k, &row);
                }
            }
            let z = 10f64.powf(e);
            let tau = SVector::<f64, N>::from_fn(|i, _| {
                if group.contains(&i) {
                    z * interior[i]
                } else {
                    z * j.row(i).transpose().dot(&y).signum()
                }
            });
            (j, j.transpose() * tau, z)
        })
        .prop_filter("rank 3, W ≠ 0", |(j, w, _)| cond(j) <= 1e4 && w.norm() > 0.0)
}

fn check_degenerate<const N: usize>(
    j: &SMatrix<f64, N, 3>,
    w: &Vector3<f64>,
    z: f64,
) -> Result<(), TestCaseError> {
    let tau = min_max(j, w);
    prop_assert!(tau.iter().all(|v| v.is_finite()), "{tau}");
    let res = rel_residual(j, &tau, w);
    prop_assert!(res <= 1e-9, "residual {res:e}");
    prop_assert!(close(max_abs(&tau), z, 1e-9), "max|τ| = {} vs z = {z}", max_abs(&tau));
    prop_assert!(close(min_max_value(j, w), z, 1e-9));
    check_matrix(j, w)
}

proptest! {
    #![proptest_config(kinegen_tests::proptest_config("distribution_pose"))]

    #[test]
    fn three_chains((robot, x, w) in pose3()) {
        check_robot(&robot, &x, &w)?;
    }

    #[test]
    fn four_chains((robot, x, w) in pose4()) {
        check_robot(&robot, &x, &w)?;
        check_basis::<4, 1>(&robot.jacobian(&x))?;
    }

    #[test]
    fn five_chains((robot, x, w) in pose5()) {
        check_robot(&robot, &x, &w)?;
        check_basis::<5, 2>(&robot.jacobian(&x))?;
    }

    #[test]
    fn direct_4_chains((j, w) in direct::<4>()) { check_matrix(&j, &w)?; }

    #[test]
    fn direct_5_chains((j, w) in direct::<5>()) { check_matrix(&j, &w)?; }

    #[test]
    fn direct_6_chains((j, w) in direct::<6>()) { check_matrix(&j, &w)?; }

    #[test]
    fn coplanar_4((j, w, z) in degenerate::<4>()) { check_degenerate(&j, &w, z)?; }

    #[test]
    fn coplanar_5((j, w, z) in degenerate::<5>()) { check_degenerate(&j, &w, z)?; }

    #[test]
    fn coplanar_6((j, w, z) in degenerate::<6>()) { check_degenerate(&j, &w, z)?; }

    /// Four problems in the lanes of `WideF64x4` give what `f64` gives, bit for bit.
    #[test]
    fn simd_lanes_agree(cases in prop::collection::vec(direct::<4>(), 4),
                        flat in prop::collection::vec(degenerate::<5>(), 4)) {
        check_lanes(&cases)?;
        check_lanes(&flat.into_iter().map(|(j, w, _)| (j, w)).collect::<Vec<_>>())?;
    }

    /// Anywhere, with any load: an `Ok` holds only finite numbers.
    #[test]
    fn never_nan_in_ok((robot, _, w) in pose4(),
                       x in (-500.0..500.0f64, -500.0..500.0f64, -PI..PI), zero in any::<bool>()) {
        let x = Vector3::new(x.0, x.1, x.2);
        let w = if zero { Vector3::zeros() } else { w };
        for m in Method::ALL {
            if let Ok(tau) = distribute(&robot, &x, &w, m).map(|d| d.tau) {
                prop_assert!(tau.iter().all(|v| v.is_finite()), "{m} at {x}: {tau}");
                let res = (robot.jacobian(&x).transpose() * tau - w).norm();
                // The certified balance (docs/model.md §5), read through one f64 evaluation.
                let j = robot.jacobian(&x);
                let terms = (j.abs().transpose() * tau.abs() + w.abs()).norm();
                let allowance = BALANCE_TOLERANCE * w.norm() + 5.0 * f64::EPSILON * terms;
                prop_assert!(res <= allowance, "{m} at {x}: {res:e}");
            }
        }
    }
}

fn check_lanes<const N: usize>(
    cases: &[(SMatrix<f64, N, 3>, Vector3<f64>)],
) -> Result<(), TestCaseError> {
    let j = SMatrix::<WideF64x4, N, 3>::from_fn(|r, k| {
        WideF64x4::from(core::array::from_fn(|l| cases[l].0[(r, k)]))
    });
    let w = Vector3::<WideF64x4>::from_fn(|r, _| {
        WideF64x4::from(core::array::from_fn(|l| cases[l].1[r]))
    });
    let (lanes_mm, lanes_mn, lanes_z) = (min_max(&j, &w), min_norm(&j, &w), min_max_value(&j, &w));
    for (l, (jl, wl)) in cases.iter().enumerate() {
        let (mm, mn) = (min_max(jl, wl), min_norm(jl, wl));
        prop_assert_eq!(lanes_z.extract(l), min_max_value(jl, wl));
        for i in 0..N {
            prop_assert_eq!(lanes_mm[i].extract(l), mm[i], "min_max lane {} row {}", l, i);
            prop_assert_eq!(lanes_mn[i].extract(l), mn[i], "min_norm lane {} row {}", l, i);
        }
    }
    Ok(())
}

/// docs/model.md §9: the plain rule is wrong in a large share of the degenerate cases, so the
/// test cases do exercise the reduction, which never is.
#[test]
fn the_plain_rule_fails_where_the_reduction_does_not() {
    let mut runner = TestRunner::deterministic();
    let strategy = degenerate::<5>();
    let (mut wrong, total) = (0, 2000);
    for _ in 0..total {
        let (j, w, z) = strategy.new_tree(&mut runner).unwrap().current();
        let plain = plain_rule(&j, &w);
        assert!(plain.iter().all(|v| v.is_finite()), "plain rule NaN");
        if max_abs(&plain) > z * (1.0 + 1e-9) {
            wrong += 1;
        }
        let tau = min_max(&j, &w);
        assert!(close(max_abs(&tau), z, 1e-9) && rel_residual(&j, &tau, &w) <= 1e-9, "{j} {w}");
    }
    eprintln!("plain rule infeasible in {wrong} of {total} degenerate cases");
    assert!(wrong * 10 >= total, "only {wrong} of {total}: the cases are not degenerate");
}

/// The check values of docs/model.md §9 at X = 0 for W = (1, 1, 10) (N, N, N·mm).
#[test]
fn reference_acceptance_numbers() {
    let (x, w) = (Vector3::zeros(), Vector3::new(1.0, 1.0, 10.0));
    let unique = R1.jacobian(&x).transpose().try_inverse().unwrap() * w;
    for m in METHODS {
        let tau = distribute(&R1, &x, &w, m).unwrap().tau;
        let got = max_abs(&tau);
        eprintln!("R1, {m}: max|τ| = {got:.6} N·mm, τ = {:?}", tau.as_slice());
        assert!((got - 165.8667).abs() <= 1e-3, "R1 {m}: {got}");
        assert!((tau - unique).norm() <= 1e-12 * unique.norm(), "R1 {m}: {tau} vs {unique}");
    }
    for (m, want) in METHODS.into_iter().zip([236.5525, 230.0504, 224.0525]) {
        let tau = distribute(&R2, &x, &w, m).unwrap().tau;
        let got = max_abs(&tau);
        eprintln!("R2, {m}: max|τ| = {got:.6} N·mm, τ = {:?}", tau.as_slice());
        assert!((got - want).abs() <= 1e-3, "R2 {m}: {got}, want {want}");
        assert!((R2.jacobian(&x).transpose() * tau - w).norm() <= 1e-12 * w.norm());
    }
}

#[test]
fn geometric_is_unsupported_for_the_pose_task() {
    let (x, w) = (Vector3::zeros(), Vector3::new(1.0, 1.0, 10.0));
    let want = DistributionError::Unsupported { method: Method::Geometric, task_dim: 3 };
    assert_eq!(distribute(&R1, &x, &w, Method::Geometric).map(|d| d.tau), Err(want));
    assert_eq!(distribute(&R2, &x, &w, Method::Geometric).map(|d| d.tau), Err(want));
    assert!(want.to_string().contains("geometric"), "{want}");
    // Even where the pose is unreachable: the method is checked first.
    let far = Vector3::new(1e4, 0.0, 0.0);
    assert_eq!(distribute(&R2, &far, &w, Method::Geometric).map(|d| d.tau), Err(want));
}

#[test]
fn zero_wrench_gives_zero_torques() {
    for m in METHODS {
        let tau = distribute(&R2, &Vector3::zeros(), &Vector3::zeros(), m).unwrap().tau;
        assert_eq!(tau, SVector::<f64, 4>::zeros(), "{m}");
    }
}

#[test]
fn non_finite_input_is_an_error() {
    let w = Vector3::new(1.0, 1.0, 10.0);
    for m in Method::ALL {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for k in 0..3 {
                let mut x = Vector3::zeros();
                x[k] = bad;
                assert_eq!(
                    distribute(&R2, &x, &w, m).map(|d| d.tau),
                    Err(DistributionError::NonFiniteInput)
                );
                let mut load = w;
                load[k] = bad;
                let got = distribute(&R2, &Vector3::zeros(), &load, m).map(|d| d.tau);
                assert_eq!(got, Err(DistributionError::NonFiniteInput), "{m}");
            }
        }
    }
    let got = Distributor::new(&R2)
        .distribute_weighted(&Vector3::new(f64::NAN, 0.0, 0.0), &w, &SVector::repeat(1.0))
        .map(|d| d.tau);
    assert_eq!(got, Err(DistributionError::NonFiniteInput));
}

#[test]
fn unreachable_pose_is_an_error() {
    let w = Vector3::new(1.0, 1.0, 10.0);
    for m in METHODS {
        for x in [Vector3::new(600.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 3.0)] {
            let got = distribute(&R2, &x, &w, m).map(|d| d.tau);
            assert!(
                matches!(
                    got,
                    Err(DistributionError::Kinematics(KinematicsError::Unreachable { .. }))
                ),
                "{m} at {x}: {got:?}"
            );
        }
    }
}

#[test]
fn bad_weights_are_an_error() {
    let (x, w) = (Vector3::zeros(), Vector3::new(1.0, 1.0, 10.0));
    for (i, bad) in [0.0, -1.0, f64::NAN, f64::INFINITY].into_iter().enumerate() {
        let mut weights = SVector::<f64, 4>::repeat(1.0);
        weights[i] = bad;
        let got = Distributor::new(&R2).distribute_weighted(&x, &w, &weights).map(|d| d.tau);
        assert_eq!(got, Err(DistributionError::InvalidWeight { chain: i }));
    }
    let equal =
        Distributor::new(&R2).distribute_weighted(&x, &w, &SVector::repeat(3.0)).unwrap().tau;
    let tau_m = distribute(&R2, &x, &w, Method::MinNorm).unwrap().tau;
    assert!((equal - tau_m).norm() <= 1e-12 * tau_m.norm());
}

fn rot(v: Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// A [`PoseParam4`] at `X = (cx, cy, 0)` whose distal lines all pass through `q`: the moment
/// about `q` cannot be balanced, so `Jᵀ` has rank 2. Every chain has `ψ_i = 90°`.
fn concurrent(q: Vector2<f64>) -> (PoseParam4, Vector3<f64>) {
    let x = Vector3::new(10.0, -20.0, 0.0);
    let c = [[-40.0, -30.0], [50.0, -35.0], [45.0, 40.0], [-30.0, 55.0]];
    let sigma = [1.0, -1.0, 1.0, -1.0]; // PoseParam4's elbows: left, right, left, right
    let (a, b) = ([150.0, 170.0, 160.0, 180.0], [140.0, 130.0, 150.0, 120.0]);
    let mut base = [[0.0; 2]; 4];
    for i in 0..4 {
        let p = x.xy() + Vector2::from(c[i]);
        // The distal link points away from q (s_i = (P_i − q)/|P_i − q|) and B_i sits on the line;
        // the proximal link is s_i turned by ±90° so that sign(r_i) = −σ_i.
        let s = (p - q).normalize();
        let bi = p - s * b[i];
        let u = rot(s, sigma[i] * PI / 2.0);
        let ai = bi - u * a[i];
        base[i] = [ai.x, ai.y];
    }
    (PoseParam4 { base, a, b, c }, x)
}

#[test]
fn concurrent_distal_lines_are_rank_deficient() {
    let w = Vector3::new(1.0, 1.0, 10.0);
    for q in [Vector2::new(10.0, -20.0), Vector2::new(-35.0, 60.0)] {
        let (robot, x) = concurrent(q);
        let psi = robot.link_angles(&x);
        assert!(psi.iter().all(|p| (p - PI / 2.0).abs() < 1e-9), "{psi}");
        let j = robot.jacobian(&x);
        // Row i is [s_i, cross(q_i, s_i)]/r_i and every line passes through q: column 2 is a
        // combination of columns 0 and 1.
        assert!(cond(&j) > 1e12, "cond {}", cond(&j));
        for m in METHODS {
            let got = distribute(&robot, &x, &w, m).map(|d| d.tau);
            let tiny = |k: f64| k.is_nan() || k <= 1e-12;
            assert!(
                matches!(got, Err(DistributionError::RankDeficient { measure }) if tiny(measure)),
                "{m} with the lines through {q}: {got:?}"
            );
        }
        let got = Distributor::new(&robot)
            .distribute_weighted(&x, &w, &SVector::repeat(1.0))
            .map(|d| d.tau);
        assert!(matches!(got, Err(DistributionError::RankDeficient { .. })), "{got:?}");
    }
}
