//! `kinegen::distribution` (docs/model.md §5): the check values on R0, property tests over random
//! geometries with 2 to 5 chains, independent brute-force optima, SIMD lanes and checked errors.
//!
//! Random cases come in two kinds. Robot cases build a `Param3`/`Param4` around a random pose:
//! per chain a random `a_i`, `b_i`, interior angle `ψ_i ∈ [0.21, π − 0.21]` (so
//! `|r_i|/a_i = sin ψ_i ≥ 0.2`) and direction, with `A_i` placed where that closes the chain:
//! reachable by construction, where rejection sampling of bases and poses would discard most
//! draws (the test checks `sin ψ_i ≥ 0.2` on the robot all the same).
//! Direct cases (any N, the only source of 5 chains) take random unit rows `s_i`, signed moment
//! arms `r_i` and deviation angles `φ_i`, and set `a_i = r_i / sin φ_i`, `u_i = rot(−φ_i) s_i`.
//! Both reject `cond(J) > 1e3` (all distal lines nearly parallel), so that the checks of
//! optimality and homogeneity below are not blurred by conditioning; the balance of `Jᵀτ = F`
//! itself is tested up to the rank threshold in `equilibrium.rs` and `distribution_oracles.rs`.

use kinegen::distribution::kernel::{
    geometric, geometric_reading, max_abs, min_max, min_max_value, min_norm, null_space_basis,
    null_space_projector, null_vector, paper_weighted, weighted_pseudo_inverse, GeometricReading,
};
use kinegen::distribution::{
    distribute, DistributionError, Distributor, Method, BALANCE_TOLERANCE,
};
use kinegen::nalgebra::{Matrix2, SMatrix, SVector, Vector2};
use kinegen::{KinematicsError, ParallelRobot};
use kinegen_tests::robots::{Param3, Param4, Reference};
use proptest::prelude::*;
use simba::simd::{SimdValue, WideF64x4};
use std::f64::consts::PI;

/// Everything the methods need at one pose, from a robot or built directly.
#[derive(Clone, Debug)]
struct Case<const N: usize> {
    j: SMatrix<f64, N, 2>,
    phi: SVector<f64, N>,
    u: [Vector2<f64>; N],
    a: SVector<f64, N>,
    f: Vector2<f64>,
}

impl<const N: usize> Case<N> {
    fn from_robot<R: ParallelRobot<N, 2>>(robot: &R, x: &Vector2<f64>, f: Vector2<f64>) -> Self {
        let chains = robot.chains();
        let b = robot.passive_joints(x);
        Case {
            j: robot.jacobian(x),
            phi: robot.deviation_angles(x),
            u: core::array::from_fn(|i| {
                (b[i] - Vector2::from(chains[i].base)) / chains[i].proximal
            }),
            a: SVector::from_fn(|i, _| chains[i].proximal),
            f,
        }
    }

    /// The four methods of [`Method::ALL`], in that order.
    fn all(&self) -> [SVector<f64, N>; 4] {
        let (j, f) = (&self.j, &self.f);
        [
            min_norm(j, f),
            paper_weighted(j, f),
            geometric(j, f, &self.phi, &self.u, &self.a),
            min_max(j, f),
        ]
    }

    fn cond(&self) -> f64 {
        // cond(J)² is the ratio of the eigenvalues of the 2×2 Gram matrix JᵀJ.
        let g = self.j.transpose() * self.j;
        let (half, det) = (g.trace() / 2.0, g.determinant());
        let root = (half * half - det).max(0.0).sqrt();
        ((half + root) / (half - root)).sqrt()
    }
}

fn rel_residual<const N: usize>(
    j: &SMatrix<f64, N, 2>,
    tau: &SVector<f64, N>,
    f: &Vector2<f64>,
) -> f64 {
    (j.transpose() * tau - f).norm() / f.norm()
}

fn rot(v: Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

fn force() -> impl Strategy<Value = Vector2<f64>> {
    (0.0..2.0 * PI, -3.0..3.0f64).prop_map(|(t, e)| Vector2::new(t.cos(), t.sin()) * 10f64.powf(e))
}

/// Per chain: `(a, b, ψ, direction of C − A)`.
fn chain_params() -> impl Strategy<Value = (f64, f64, f64, f64)> {
    (50.0..300.0f64, 50.0..300.0f64, 0.21..PI - 0.21, 0.0..2.0 * PI)
}

/// A robot whose chain `i` reaches `c` with interior angle `ψ_i`, and its bases, `a`, `b`.
fn geometry<const N: usize>(
    c: Vector2<f64>,
    p: &[(f64, f64, f64, f64)],
) -> ([[f64; 2]; N], [f64; N], [f64; N]) {
    let mut base = [[0.0; 2]; N];
    for (i, &(a, b, psi, dir)) in p.iter().enumerate() {
        let d = (a * a + b * b - 2.0 * a * b * psi.cos()).sqrt();
        base[i] = [c.x - d * dir.cos(), c.y - d * dir.sin()];
    }
    (base, core::array::from_fn(|i| p[i].0), core::array::from_fn(|i| p[i].1))
}

fn pose() -> impl Strategy<Value = Vector2<f64>> {
    (-200.0..200.0f64, -200.0..200.0f64).prop_map(|(x, y)| Vector2::new(x, y))
}

fn param3() -> impl Strategy<Value = (Param3, Vector2<f64>, Vector2<f64>)> {
    (pose(), prop::collection::vec(chain_params(), 3), force())
        .prop_map(|(x, p, f)| {
            let (base, a, b) = geometry::<3>(x, &p);
            (Param3 { base, a, b }, x, f)
        })
        .prop_filter("cond(J) ≤ 1e3", |(r, x, f)| Case::from_robot(r, x, *f).cond() <= 1e3)
}

fn param4() -> impl Strategy<Value = (Param4, Vector2<f64>, Vector2<f64>)> {
    (pose(), prop::collection::vec(chain_params(), 4), force())
        .prop_map(|(x, p, f)| {
            let (base, a, b) = geometry::<4>(x, &p);
            (Param4 { base, a, b }, x, f)
        })
        .prop_filter("cond(J) ≤ 1e3", |(r, x, f)| Case::from_robot(r, x, *f).cond() <= 1e3)
}

/// Per chain: direction of `s_i`, `|r_i|` (mm), the sign of `r_i`, `|φ_i|` (rad).
fn direct_chain() -> impl Strategy<Value = (f64, f64, bool, f64)> {
    (0.0..2.0 * PI, 20.0..400.0f64, any::<bool>(), 0.21..PI - 0.21)
}

fn direct_case<const N: usize>(rows: &[(f64, f64, bool, f64)], f: Vector2<f64>) -> Case<N> {
    let s: [Vector2<f64>; N] =
        core::array::from_fn(|i| Vector2::new(rows[i].0.cos(), rows[i].0.sin()));
    let r: [f64; N] = core::array::from_fn(|i| if rows[i].2 { rows[i].1 } else { -rows[i].1 });
    let phi = SVector::from_fn(|i, _| rows[i].3.copysign(r[i]));
    Case {
        j: SMatrix::from_fn(|i, k| s[i][k] / r[i]),
        u: core::array::from_fn(|i| rot(s[i], -phi[i])),
        a: SVector::from_fn(|i, _| r[i] / phi[i].sin()),
        phi,
        f,
    }
}

fn direct<const N: usize>() -> impl Strategy<Value = Case<N>> {
    (prop::collection::vec(direct_chain(), N), force())
        .prop_map(|(rows, f)| direct_case::<N>(&rows, f))
        .prop_filter("cond(J) ≤ 1e3", |c| c.cond() <= 1e3)
}

/// A case whose min-max optimum is not unique: rows `P` (a random group of 2 to N − 1 rows) are
/// parallel, and `F` is balanced by `±z` on every other row and interior values on `P`, with
/// the signs certified optimal by the dual `y = perp(J_p)`. Returns the case and `z`.
fn degenerate<const N: usize>() -> impl Strategy<Value = (Case<N>, f64)> {
    let group = (2..N).prop_flat_map(|g| prop::sample::subsequence((0..N).collect::<Vec<_>>(), g));
    let senses = prop::collection::vec(any::<bool>(), N);
    let interior = prop::collection::vec(-0.95..0.95f64, N);
    (prop::collection::vec(direct_chain(), N), group, senses, interior, any::<bool>(), -3.0..3.0f64)
        .prop_map(|(mut rows, group, senses, interior, scaled_row, e)| {
            let p = group[0];
            for &k in &group[1..] {
                // Same line, either sense; half the cases scale J_p instead of building s/r anew.
                rows[k].0 = rows[p].0 + if senses[k] { 0.0 } else { PI };
            }
            let mut case = direct_case::<N>(&rows, Vector2::zeros());
            if scaled_row {
                for &k in &group[1..] {
                    let lambda = case.j.row(k).norm() / case.j.row(p).norm();
                    let sense = case.j.row(k).dot(&case.j.row(p)).signum();
                    let row = case.j.row(p) * (sense * lambda);
                    case.j.set_row(k, &row);
                }
            }
            let y = Vector2::new(-case.j[(p, 1)], case.j[(p, 0)]);
            let z = 10f64.powf(e);
            let tau = SVector::<f64, N>::from_fn(|i, _| {
                if group.contains(&i) {
                    z * interior[i]
                } else {
                    z * case.j.row(i).transpose().dot(&y).signum()
                }
            });
            case.f = case.j.transpose() * tau;
            (case, z)
        })
        .prop_filter("rank 2, F ≠ 0", |(c, _)| c.cond() <= 1e3 && c.f.norm() > 0.0)
}

/// Vertex enumeration of `min z s.t. Jᵀτ = F, |τ_i| ≤ z`: every vertex has `N − 1` entries at
/// `±z` and one free entry `t`, so `[Σ σ_i J_i, J_k] (z, t) = F` over every `k` and sign pattern.
fn vertex_min_max<const N: usize>(j: &SMatrix<f64, N, 2>, f: &Vector2<f64>) -> f64 {
    let mut best = f64::INFINITY;
    for k in 0..N {
        for mask in 0..1u32 << (N - 1) {
            let mut v = Vector2::zeros();
            for (bit, i) in (0..N).filter(|&i| i != k).enumerate() {
                let sign = if mask >> bit & 1 == 1 { 1.0 } else { -1.0 };
                v += j.row(i).transpose() * sign;
            }
            let m = Matrix2::from_columns(&[v, j.row(k).transpose()]);
            if m.determinant().abs() <= 1e-12 * v.norm() * j.row(k).norm() {
                continue;
            }
            let zt = m.try_inverse().unwrap() * f;
            if zt[0] >= 0.0 && zt[1].abs() <= zt[0] * (1.0 + 1e-10) {
                best = best.min(zt[0]);
            }
        }
    }
    best
}

/// For three chains: `min_t max_i |τ_m,i + t n_i|` on the null-space line, from every breakpoint
/// of the piecewise-linear envelope, cross-checked by a dense scan refined by ternary search.
fn line_min_max(j: &SMatrix<f64, 3, 2>, f: &Vector2<f64>) -> f64 {
    let (tm, n) = (min_norm(j, f), null_vector(j).normalize());
    let m = |t: f64| max_abs(&(tm + n * t));
    let mut breaks = Vec::new();
    for i in 0..3 {
        breaks.push(-tm[i] / n[i]);
        for k in i + 1..3 {
            breaks.push(-(tm[i] - tm[k]) / (n[i] - n[k]));
            breaks.push(-(tm[i] + tm[k]) / (n[i] + n[k]));
        }
    }
    breaks.retain(|t| t.is_finite());
    let exact = breaks.iter().map(|&t| m(t)).fold(f64::INFINITY, f64::min);
    let (lo, hi) = breaks.iter().fold((0.0f64, 0.0f64), |(l, h), &t| (l.min(t), h.max(t)));
    let (lo, hi) = (lo - 1.0 - (hi - lo), hi + 1.0 + (hi - lo));
    let step = (hi - lo) / 4000.0;
    let k = (0..=4000)
        .min_by(|&a, &b| m(lo + a as f64 * step).total_cmp(&m(lo + b as f64 * step)))
        .unwrap();
    let (mut a, mut b) = (lo + (k as f64 - 1.0) * step, lo + (k as f64 + 1.0) * step);
    for _ in 0..200 {
        let (c, d) = (a + (b - a) / 3.0, b - (b - a) / 3.0);
        if m(c) < m(d) {
            b = d
        } else {
            a = c
        }
    }
    let scanned = m((a + b) / 2.0);
    assert!(
        scanned >= exact * (1.0 - 1e-12) && scanned <= exact * (1.0 + 1e-9),
        "scan {scanned} vs breakpoints {exact}"
    );
    exact
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs())
}

/// The properties every case must have, whatever its chain count.
fn check_case<const N: usize>(c: &Case<N>) -> Result<(), TestCaseError> {
    let taus = c.all();
    for (m, tau) in Method::ALL.iter().zip(&taus) {
        prop_assert!(tau.iter().all(|v| v.is_finite()), "{m}: {tau}");
        let res = rel_residual(&c.j, tau, &c.f);
        prop_assert!(res <= 1e-9, "{m}: residual {res:e}, cond {}", c.cond());
    }
    let norm_m = taus[0].norm();
    let peak = max_abs(&taus[3]);
    for (m, tau) in Method::ALL.iter().zip(&taus) {
        prop_assert!(norm_m <= tau.norm() * (1.0 + 1e-9), "{m} has a smaller norm than min-norm");
        prop_assert!(
            peak <= max_abs(tau) * (1.0 + 1e-9),
            "{m} beats min-max: {} < {peak}",
            max_abs(tau)
        );
    }
    prop_assert!(close(peak, min_max_value(&c.j, &c.f), 1e-12));
    let brute = vertex_min_max(&c.j, &c.f);
    prop_assert!(close(peak, brute, 1e-9), "min-max {peak} vs vertex enumeration {brute}");
    // Equal weights give min-norm, and every method is homogeneous in F.
    let w = weighted_pseudo_inverse(&c.j, &c.f, &SVector::repeat(7.5));
    prop_assert!((w - taus[0]).norm() <= 1e-12 * norm_m);
    // Homogeneity holds for the paper's weights only where they are not set by rounding noise
    // (a minimum-norm torque near zero makes W = diag|τ_m| a function of the last bits).
    let scale = -37.25;
    let scaled = Case { f: c.f * scale, ..c.clone() }.all();
    let noisy = taus[0].amin() <= 1e-6 * taus[0].amax();
    for (i, (tau, big)) in taus.iter().zip(&scaled).enumerate() {
        let m = Method::ALL[i];
        if m == Method::WeightedPseudoInverse && noisy {
            continue;
        }
        prop_assert!((big - tau * scale).norm() <= 1e-9 * big.norm(), "{m} is not homogeneous");
    }
    // The null space: N is a symmetric idempotent projector onto ker Jᵀ.
    let p = null_space_projector(&c.j);
    prop_assert!((c.j.transpose() * p).norm() <= 1e-9 * c.j.norm());
    prop_assert!((p * p - p).norm() <= 1e-9 && p == p.transpose());
    prop_assert!((p.trace() - (N as f64 - 2.0)).abs() <= 1e-9);
    Ok(())
}

fn check_basis<const N: usize, const K: usize>(c: &Case<N>) -> Result<(), TestCaseError> {
    let basis: SMatrix<f64, N, K> = null_space_basis(&c.j);
    prop_assert!((c.j.transpose() * basis).norm() <= 1e-12 * c.j.norm());
    prop_assert!((basis.transpose() * basis - SMatrix::<f64, K, K>::identity()).norm() <= 1e-12);
    Ok(())
}

proptest! {
    #![proptest_config(kinegen_tests::proptest_config("distribution"))]

    #[test]
    fn param3_properties((robot, x, f) in param3()) {
        let psi = robot.link_angles(&x);
        let c = Case::from_robot(&robot, &x, f);
        for i in 0..3 {
            prop_assert!(psi[i].sin() >= 0.2 && c.a[i] == robot.a[i]);
        }
        check_case(&c)?;
        check_basis::<3, 1>(&c)?;
        prop_assert!((c.j.transpose() * null_vector(&c.j)).norm() <= 1e-12 * c.j.norm().powi(3));
        let peak = max_abs(&min_max(&c.j, &f));
        let line = line_min_max(&c.j, &f);
        prop_assert!(close(peak, line, 1e-9), "min-max {peak} vs null-line scan {line}");
        // The checked entry point returns exactly what the functions compute.
        for (m, tau) in Method::ALL.iter().zip(c.all()) {
            prop_assert_eq!(distribute(&robot, &x, &f, *m).map(|d| d.tau), Ok(tau));
        }
    }

    #[test]
    fn param4_properties((robot, x, f) in param4()) {
        let c = Case::from_robot(&robot, &x, f);
        check_case(&c)?;
        check_basis::<4, 2>(&c)?;
        for (m, tau) in Method::ALL.iter().zip(c.all()) {
            prop_assert_eq!(distribute(&robot, &x, &f, *m).map(|d| d.tau), Ok(tau));
        }
    }

    #[test]
    fn direct_3_chains(c in direct::<3>()) {
        check_case(&c)?;
        let line = line_min_max(&c.j, &c.f);
        prop_assert!(close(max_abs(&min_max(&c.j, &c.f)), line, 1e-9));
    }

    #[test]
    fn direct_4_chains(c in direct::<4>()) {
        check_case(&c)?;
    }

    #[test]
    fn direct_5_chains(c in direct::<5>()) {
        check_case(&c)?;
        check_basis::<5, 3>(&c)?;
    }

    /// N = 2 is not redundant: every method returns the unique J⁻ᵀF.
    #[test]
    fn two_chains_unique(c in direct::<2>()) {
        let unique = c.j.transpose().try_inverse().unwrap() * c.f;
        for (m, tau) in Method::ALL.iter().zip(c.all()) {
            prop_assert!((tau - unique).norm() <= 1e-9 * unique.norm(), "{m}: {tau} vs {unique}");
        }
    }

    #[test]
    fn non_unique_3((c, z) in degenerate::<3>()) { check_degenerate(&c, z)?; }

    #[test]
    fn non_unique_4((c, z) in degenerate::<4>()) { check_degenerate(&c, z)?; }

    #[test]
    fn non_unique_5((c, z) in degenerate::<5>()) { check_degenerate(&c, z)?; }

    /// Four random problems in the lanes of `WideF64x4` give what `f64` gives, lane by lane.
    #[test]
    fn simd_lanes_agree(cases in prop::collection::vec(direct::<3>(), 4), flat in prop::collection::vec(degenerate::<4>(), 4)) {
        check_lanes(&cases)?;
        check_lanes(&flat.into_iter().map(|(c, _)| c).collect::<Vec<_>>())?;
    }

    /// Anywhere, with any load: an `Ok` holds only finite numbers.
    #[test]
    fn never_nan_in_ok((robot, _, f) in param3(), x in (-700.0..700.0f64, -700.0..700.0f64), zero in any::<bool>()) {
        let x = Vector2::new(x.0, x.1);
        let f = if zero { Vector2::zeros() } else { f };
        for m in Method::ALL {
            if let Ok(tau) = distribute(&robot, &x, &f, m).map(|d| d.tau) {
                prop_assert!(tau.iter().all(|v| v.is_finite()), "{m} at {x}: {tau}");
                // The certified balance (docs/model.md §5), read through one f64 evaluation of
                // the residual, which may add the rounding of Jᵀτ itself, γ₄ Σ|J||τ| + |F|.
                let j = robot.jacobian(&x);
                let res = (j.transpose() * tau - f).norm();
                let terms = (j.abs().transpose() * tau.abs() + f.abs()).norm();
                let allowance = BALANCE_TOLERANCE * f.norm() + 4.0 * f64::EPSILON * terms;
                prop_assert!(res <= allowance, "{m} at {x}: {res:e}");
            }
        }
    }
}

fn check_degenerate<const N: usize>(c: &Case<N>, z: f64) -> Result<(), TestCaseError> {
    let tau = min_max(&c.j, &c.f);
    prop_assert!(tau.iter().all(|v| v.is_finite()), "{tau}");
    prop_assert!(
        rel_residual(&c.j, &tau, &c.f) <= 1e-9,
        "residual {:e}",
        rel_residual(&c.j, &tau, &c.f)
    );
    prop_assert!(close(max_abs(&tau), z, 1e-9), "max|τ| = {} vs z = {z}", max_abs(&tau));
    prop_assert!(close(vertex_min_max(&c.j, &c.f), z, 1e-9));
    if N == 3 {
        let j3 = SMatrix::<f64, 3, 2>::from_fn(|r, k| c.j[(r, k)]);
        prop_assert!(close(line_min_max(&j3, &c.f), z, 1e-9));
    }
    check_case(c)
}

fn check_lanes<const N: usize>(cases: &[Case<N>]) -> Result<(), TestCaseError> {
    let j = SMatrix::<WideF64x4, N, 2>::from_fn(|r, k| {
        WideF64x4::from(core::array::from_fn(|l| cases[l].j[(r, k)]))
    });
    let f = Vector2::<WideF64x4>::from_fn(|r, _| {
        WideF64x4::from(core::array::from_fn(|l| cases[l].f[r]))
    });
    let (lanes_mm, lanes_mn) = (min_max(&j, &f), min_norm(&j, &f));
    for (l, c) in cases.iter().enumerate() {
        let (mm, mn) = (min_max(&c.j, &c.f), min_norm(&c.j, &c.f));
        for i in 0..N {
            prop_assert_eq!(lanes_mm[i].extract(l), mm[i], "min_max lane {} row {}", l, i);
            prop_assert_eq!(lanes_mn[i].extract(l), mn[i], "min_norm lane {} row {}", l, i);
        }
    }
    Ok(())
}

fn centroid() -> Vector2<f64> {
    Vector2::new(200.0, 115.47005383792515)
}

/// The check values of docs/model.md §6: R0 at its centroid, F = [1, 1] N, max|τ_i| in N·mm.
#[test]
fn reference_acceptance_numbers() {
    let f = Vector2::new(1.0, 1.0);
    let expected = [175.218, 153.580, 175.218, 144.431];
    for (m, want) in Method::ALL.into_iter().zip(expected) {
        let tau = distribute(&Reference, &centroid(), &f, m).unwrap().tau;
        let got = max_abs(&tau);
        eprintln!("R0 centroid, {m}: max|τ| = {got:.6} N·mm, τ = {:?}", tau.as_slice());
        assert!((got - want).abs() <= 0.01, "{m}: max|τ| = {got}, want {want}");
    }
}

/// All ψ_i are equal at R0's centroid, so the geometric method is minimum norm there.
#[test]
fn geometric_is_min_norm_where_all_psi_are_equal() {
    let f = Vector2::new(0.3, -1.7);
    let c = Case::from_robot(&Reference, &centroid(), f);
    let (g, m) = (c.all()[2], min_norm(&c.j, &f));
    assert!((g - m).norm() <= 1e-12 * m.norm(), "{g} vs {m}");
}

#[test]
fn zero_load_gives_zero_torques() {
    for m in Method::ALL {
        let tau = distribute(&Reference, &centroid(), &Vector2::zeros(), m).unwrap().tau;
        assert_eq!(tau, SVector::<f64, 3>::zeros(), "{m}");
    }
}

#[test]
fn non_finite_input_is_an_error() {
    let f = Vector2::new(1.0, 1.0);
    for m in Method::ALL {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let x = Vector2::new(bad, 100.0);
            assert_eq!(
                distribute(&Reference, &x, &f, m).map(|d| d.tau),
                Err(DistributionError::NonFiniteInput)
            );
            let load = Vector2::new(1.0, bad);
            let got = distribute(&Reference, &centroid(), &load, m).map(|d| d.tau);
            assert_eq!(got, Err(DistributionError::NonFiniteInput), "{m}");
        }
    }
}

#[test]
fn unreachable_pose_is_an_error() {
    let got =
        distribute(&Reference, &Vector2::new(900.0, 0.0), &Vector2::new(1.0, 1.0), Method::MinMax)
            .map(|d| d.tau);
    assert!(
        matches!(got, Err(DistributionError::Kinematics(KinematicsError::Unreachable { .. }))),
        "{got:?}"
    );
    let err = got.unwrap_err();
    assert!(err.to_string().contains("cannot reach"), "{err}");
    assert!(std::error::Error::source(&err).is_some());
}

/// Chain 0 fully stretched (`|C − A_0| = a_0 + b_0`): its moment arm vanishes.
#[test]
fn chain_singular_pose_is_an_error() {
    let x = Vector2::new(30f64.to_radians().cos(), 30f64.to_radians().sin()) * 400.0;
    for m in Method::ALL {
        let got = distribute(&Reference, &x, &Vector2::new(1.0, 1.0), m).map(|d| d.tau);
        assert!(matches!(got, Err(DistributionError::Kinematics(_))), "{m}: {got:?}");
    }
}

/// Every distal line along the x axis through C: Jᵀ has rank 1.
#[test]
fn parallel_distal_lines_are_rank_deficient() {
    let (c, a, b) = (Vector2::new(10.0, 20.0), [150.0, 120.0, 180.0], [100.0, 140.0, 90.0]);
    let sigma = [1.0, -1.0, 1.0]; // Param3's elbows: left, right, left
    let mut base = [[0.0; 2]; 3];
    for i in 0..3 {
        // B_i on the x axis through C (alternating sides), A_i off it on the elbow's side.
        let bi = c + Vector2::new(if i == 1 { b[i] } else { -b[i] }, 0.0);
        let mut ai = bi - rot(Vector2::new(1.0, 0.0), 1.1 + 0.3 * i as f64) * a[i];
        let side = |ai: Vector2<f64>| {
            let (d, e) = (c - ai, bi - ai);
            (d.x * e.y - d.y * e.x).signum()
        };
        if side(ai) != sigma[i] {
            ai = Vector2::new(ai.x, 2.0 * c.y - ai.y);
        }
        base[i] = [ai.x, ai.y];
    }
    let robot = Param3 { base, a, b };
    let s = robot.distal_directions(&c);
    assert!(s.iter().all(|s| s.y.abs() < 1e-12), "{s:?}");
    for m in Method::ALL {
        let got = distribute(&robot, &c, &Vector2::new(1.0, 1.0), m).map(|d| d.tau);
        assert!(
            matches!(got, Err(DistributionError::RankDeficient { measure }) if measure < 1e-20),
            "{m}: {got:?}"
        );
    }
    let got = Distributor::new(&robot)
        .distribute_weighted(&c, &Vector2::new(1.0, 0.0), &SVector::repeat(1.0))
        .map(|d| d.tau);
    assert!(matches!(got, Err(DistributionError::RankDeficient { .. })), "{got:?}");
}

#[test]
fn bad_weights_are_an_error() {
    let f = Vector2::new(1.0, 1.0);
    for (i, bad) in [0.0, -1.0, f64::NAN].into_iter().enumerate() {
        let mut w = SVector::<f64, 3>::repeat(1.0);
        w[i] = bad;
        let got =
            Distributor::new(&Reference).distribute_weighted(&centroid(), &f, &w).map(|d| d.tau);
        assert_eq!(got, Err(DistributionError::InvalidWeight { chain: i }));
    }
}

/// The peak of max|τ_i| over `samples` for each method, in the order of [`Method::ALL`].
fn peaks(samples: &[(Vector2<f64>, Vector2<f64>)]) -> [f64; 4] {
    Method::ALL.map(|m| {
        samples.iter().fold(0.0f64, |peak, (x, f)| {
            peak.max(max_abs(&distribute(&Reference, x, f, m).unwrap().tau))
        })
    })
}

/// The paths of docs/model.md §6 on R0. These peaks are this implementation's own measurements
/// (regression values shown in the guide's table, not published numbers): the paper's geometric
/// method, read as interpretation A, is worse than minimum norm on both paths.
#[test]
fn reference_paths() {
    let circle: Vec<_> = (0..360)
        .map(|k| {
            let t = (k as f64).to_radians();
            (centroid() + Vector2::new(t.cos(), t.sin()) * 50.0, Vector2::new(1.0, 1.0))
        })
        .collect();
    let loads = [[1.0, 0.0], [0.0, -1.0], [-1.0, 0.0], [0.0, -1.0]];
    let line: Vec<_> = (0..400)
        .map(|k| {
            let (pass, s) = (k / 100, (k % 100) as f64 / 99.0);
            let s = if pass % 2 == 0 { s } else { 1.0 - s };
            (Vector2::new(150.0 + 100.0 * s, centroid().y), Vector2::from(loads[pass]))
        })
        .collect();
    let expected = [
        ("circle", circle, [234.861, 196.288, 244.690, 184.194]),
        ("line", line, [154.408, 131.693, 165.344, 128.344]),
    ];
    for (name, samples, want) in expected {
        let got = peaks(&samples);
        eprintln!("{name}: peaks {got:?} (min-norm, weighted, geometric, min-max)");
        for k in 0..4 {
            assert!(
                (got[k] - want[k]).abs() <= 0.01,
                "{name}, {}: {} vs {}",
                Method::ALL[k],
                got[k],
                want[k]
            );
        }
    }
}

/// The two chains the geometric method selects, recomputed: largest and smallest
/// `ψ_i = π − |φ_i|`, ties to the lowest index.
fn selected(phi: &SVector<f64, 3>) -> (usize, usize) {
    let psi: Vec<f64> = phi.iter().map(|p| PI - p.abs()).collect();
    let mut high = 0;
    let mut low = 0;
    for (i, &p) in psi.iter().enumerate() {
        if p > psi[high] {
            high = i;
        }
        if p < psi[low] {
            low = i;
        }
    }
    (high, low)
}

/// Every reading of the geometric method recomputed from its definition with explicit
/// pseudo-inverses (`J (JᵀJ)⁻¹`), not the runtime's QR factors.
fn reading_by_definition(c: &Case<3>, reading: GeometricReading) -> SVector<f64, 3> {
    let pinv = |j: &SMatrix<f64, 3, 2>| j * (j.transpose() * j).try_inverse().unwrap();
    let tau_m = pinv(&c.j) * c.f;
    let projector = SMatrix::<f64, 3, 3>::identity() - pinv(&c.j) * c.j.transpose();
    let (h, l) = selected(&c.phi);
    let psi = |i: usize| PI - c.phi[i].abs();
    let psi_v = 0.5 * (psi(h) + psi(l));
    let phi_v = |i: usize| (PI - psi_v) * c.phi[i].signum();
    let z = match reading {
        GeometricReading::A | GeometricReading::AllChains => {
            let mut jv = c.j;
            for i in 0..3 {
                if reading == GeometricReading::AllChains || i == h || i == l {
                    let s = rot(c.u[i], phi_v(i));
                    let r = c.a[i] * phi_v(i).sin();
                    jv.set_row(i, &(s / r).transpose());
                }
            }
            pinv(&jv) * c.f
        }
        GeometricReading::LineForces | GeometricReading::MeanArm => {
            let r: Vec<f64> = (0..3).map(|i| c.a[i] * c.phi[i].sin()).collect();
            let mut z = tau_m;
            for i in [h, l] {
                let line_force = tau_m[i] / r[i];
                let r_v = if reading == GeometricReading::LineForces {
                    c.a[i] * phi_v(i).sin()
                } else {
                    r[i].signum() * 0.5 * (r[h].abs() + r[l].abs())
                };
                z[i] = line_force * r_v;
            }
            z
        }
    };
    tau_m + projector * z
}

/// Each reading balances the load, equals its definition recomputed at poses on both of the
/// paper's paths, and is minimum norm where all `ψ_i` are equal (R0's centroid).
#[test]
fn geometric_readings_balance_match_their_definitions_and_reduce_to_min_norm() {
    let c0 = centroid();
    let poses = [
        c0 + 50.0 * Vector2::new(0.3f64.cos(), 0.3f64.sin()),
        c0 + 50.0 * Vector2::new(1.7f64.cos(), 1.7f64.sin()),
        c0 + 50.0 * Vector2::new(4.0f64.cos(), 4.0f64.sin()),
        Vector2::new(150.0, c0.y),
        Vector2::new(230.0, c0.y),
    ];
    let loads = [Vector2::new(1.0, 1.0), Vector2::new(0.0, -1.0), Vector2::new(-0.4, 2.0)];
    for reading in GeometricReading::ALL {
        for x in &poses {
            for f in &loads {
                let c = Case::from_robot(&Reference, x, *f);
                let got = geometric_reading(&c.j, f, &c.phi, &c.u, &c.a, reading);
                assert!(rel_residual(&c.j, &got, f) <= BALANCE_TOLERANCE, "{reading:?} at {x}");
                let want = reading_by_definition(&c, reading);
                assert!(
                    (got - want).norm() <= 1e-9 * (1.0 + want.norm()),
                    "{reading:?} at {x}, F = {f}: {got} vs {want}"
                );
                // A reading that changes nothing would not test its definition.
                if reading != GeometricReading::A {
                    let a = geometric_reading(&c.j, f, &c.phi, &c.u, &c.a, GeometricReading::A);
                    assert!((got - a).norm() > 1e-6, "{reading:?} at {x} is reading A");
                }
            }
        }
        let f = Vector2::new(0.3, -1.7);
        let c = Case::from_robot(&Reference, &c0, f);
        let got = geometric_reading(&c.j, &f, &c.phi, &c.u, &c.a, reading);
        let m = min_norm(&c.j, &f);
        assert!((got - m).norm() <= 1e-12 * m.norm(), "{reading:?}: {got} vs {m}");
    }
    let c = Case::from_robot(&Reference, &poses[1], Vector2::new(1.0, 1.0));
    assert_eq!(
        geometric(&c.j, &c.f, &c.phi, &c.u, &c.a),
        geometric_reading(&c.j, &c.f, &c.phi, &c.u, &c.a, GeometricReading::A),
        "geometric is reading A"
    );
}
