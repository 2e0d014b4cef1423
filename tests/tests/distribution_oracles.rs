//! Independent oracles for the distribution methods (docs/model.md §5, §9), aimed at the places
//! where a wrong solver could still pass the other tests:
//!
//! - [`paper_weighted`] against a direct evaluation of `W⁻¹J(JᵀW⁻¹J)⁻¹F` with
//!   `W = diag(max(|τ_m,i|, 1e-12 · max|τ_m|))` in double-double arithmetic, on cases where a
//!   minimum-norm torque is `10^U(−16, −1)` of the largest (so the clamp is active or nearly so),
//!   exactly zero, or all of `τ_m` is zero;
//! - [`min_max`] on rows `10^U(−12, −6)` rad from parallel (2-D) or from coplanar (3-D), just
//!   above the tolerance under which the solver frees them, against vertex enumeration of the LP;
//! - [`geometric`] against an implementation written here from the text of docs/model.md §5
//!   ("interpretation A") on SVD pseudo-inverses, on random robots and direct cases, ties
//!   included.

mod distribution_support;

use distribution_support::{dd_solve, exact_residual, Dd};
use kinegen::distribution::kernel::{
    geometric, max_abs, min_max, min_max_value, min_norm, paper_weighted,
};
use kinegen::distribution::BALANCE_TOLERANCE;
use kinegen::nalgebra::{
    Const, DMatrix, DVector, Matrix2, Matrix3, SMatrix, SVector, Vector2, Vector3,
};
use kinegen::task::TaskDim;
use kinegen::ParallelRobot;
use kinegen_tests::sample::{self, ChainSeed};
use proptest::prelude::*;
use std::f64::consts::PI;

fn rot(v: Vector2<f64>, angle: f64) -> Vector2<f64> {
    let (s, c) = angle.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// `cond(J)` from its singular values.
fn cond<const N: usize, const M: usize>(j: &SMatrix<f64, N, M>) -> f64 {
    let sv = DMatrix::from_fn(N, M, |r, c| j[(r, c)]).singular_values();
    sv.max() / sv.min()
}

/// A random row: point task `s / r`, pose task `[s, m] / r` (`|r| ∈ [20, 400]` mm,
/// `m ∈ [−100, 100]` mm).
fn row<const M: usize>() -> impl Strategy<Value = SVector<f64, M>> {
    (0.0..2.0 * PI, 20.0..400.0f64, any::<bool>(), -100.0..100.0f64).prop_map(|(a, r, pos, m)| {
        let r = if pos { r } else { -r };
        SVector::<f64, M>::from_fn(|k, _| [a.cos(), a.sin(), m][k] / r)
    })
}

fn rows<const N: usize, const M: usize>() -> impl Strategy<Value = SMatrix<f64, N, M>> {
    prop::collection::vec(row::<M>(), N)
        .prop_map(|rows| SMatrix::from_fn(|i, k| rows[i][k]))
        .prop_filter("cond(J) ≤ 1e3", |j| cond(j) <= 1e3)
}

// ---------------------------------------------------------------------------------------------
// paper_weighted

/// The paper's weighted torques evaluated directly from their definition, in double-double:
/// `τ = W⁻¹ J (Jᵀ W⁻¹ J)⁻¹ F`, `W = diag(max(|τ_m,i|, 1e-12 · max|τ_m|))`, with `τ_m` given
/// (the minimum-norm torques, tested on their own elsewhere; the weights of a `τ_m` entry at
/// rounding level are a function of its last bits, so the oracle must use the same `τ_m`).
/// `τ_m = 0` (no load) gives `τ = 0`.
fn paper_weighted_oracle<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    f: &SVector<f64, M>,
    tau_m: &SVector<f64, N>,
) -> SVector<f64, N> {
    let peak = tau_m.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    if peak == 0.0 {
        return SVector::zeros();
    }
    let w: Vec<Dd> = tau_m.iter().map(|t| Dd::new(t.abs().max(1e-12 * peak))).collect();
    let mut g = [[Dd::ZERO; M]; M];
    for (i, wi) in w.iter().enumerate() {
        for p in 0..M {
            for q in 0..M {
                g[p][q] = g[p][q] + Dd::new(j[(i, p)]) * Dd::new(j[(i, q)]) / *wi;
            }
        }
    }
    let y = dd_solve(g, core::array::from_fn(|p| Dd::new(f[p])));
    SVector::from_fn(|i, _| {
        let mut acc = Dd::ZERO;
        for p in 0..M {
            acc = acc + Dd::new(j[(i, p)]) * y[p];
        }
        (acc / w[i]).to_f64()
    })
}

/// `F` for which `τ_m,0` is `ratio` times the largest minimum-norm torque: `τ_m = J g` with
/// `g = g⊥ + ρ J_0 / |J_0|²`, `g⊥ ⊥ J_0`, so `τ_m,0 = J_0 · g = ρ`.
fn small_first_torque<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    direction: &SVector<f64, M>,
    ratio: f64,
    scale: f64,
) -> SVector<f64, M> {
    let j0 = j.row(0).transpose();
    let perp = direction - j0 * (j0.dot(direction) / j0.norm_squared());
    let g_perp = perp / (j * perp).amax() * scale;
    let g = g_perp + j0 * (ratio * (j * g_perp).amax() / j0.norm_squared());
    j.transpose() * (j * g)
}

fn check_paper_weighted<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    f: &SVector<f64, M>,
) -> Result<(), TestCaseError>
where
    Const<M>: TaskDim,
{
    let tau_m = min_norm(j, f);
    let got = paper_weighted(j, f);
    let want = paper_weighted_oracle(j, f, &tau_m);
    prop_assert!(got.iter().all(|v| v.is_finite()), "{got}");
    let err = (got - want).norm();
    prop_assert!(
        err <= 1e-9 * want.norm(),
        "paper_weighted {got} vs the direct formula {want}: {:e} relative (τ_m = {tau_m})",
        err / want.norm()
    );
    let res = exact_residual(j, &got, f);
    prop_assert!(res <= BALANCE_TOLERANCE * f.norm(), "residual {res:e}");
    Ok(())
}

/// A random direction for `g⊥` and the exponent of the ratio `τ_m,0 / max|τ_m|`.
fn small_case<const N: usize, const M: usize>(
) -> impl Strategy<Value = (SMatrix<f64, N, M>, SVector<f64, M>)> {
    (
        rows::<N, M>(),
        prop::collection::vec(-1.0..1.0f64, M),
        -16.0..-1.0f64,
        any::<bool>(),
        -3.0..3.0f64,
    )
        .prop_map(|(j, d, e, sign, s)| {
            let ratio = if sign { 10f64.powf(e) } else { -(10f64.powf(e)) };
            let d = SVector::<f64, M>::from_column_slice(&d);
            let f = small_first_torque(&j, &d, ratio, 10f64.powf(s));
            (j, f)
        })
        .prop_filter("F ≠ 0", |(_, f)| f.norm() > 0.0 && f.iter().all(|v| v.is_finite()))
}

/// Row 0 is `(a, 0[, 0])` and no other row has a first entry, and `F_0 = 0`: then `τ_0 = 0` in
/// every solution, and the QR solve gives exactly `τ_m,0 = 0` (its weight is the clamp).
fn exact_zero_case<const N: usize, const M: usize>(
) -> impl Strategy<Value = (SMatrix<f64, N, M>, SVector<f64, M>)> {
    (rows::<N, M>(), 0.001..0.05f64, prop::collection::vec(-1.0..1.0f64, M))
        .prop_map(|(mut j, a, f)| {
            for i in 1..N {
                j[(i, 0)] = 0.0;
            }
            j.set_row(0, &SMatrix::<f64, 1, M>::from_fn(|_, k| if k == 0 { a } else { 0.0 }));
            let mut f = SVector::<f64, M>::from_column_slice(&f);
            f[0] = 0.0;
            (j, f)
        })
        .prop_filter("full rank", |(j, f)| cond(j) <= 1e4 && f.norm() > 0.0)
}

proptest! {
    #![proptest_config(kinegen_tests::proptest_config("distribution_oracles"))]

    #[test]
    fn paper_weighted_small_torque_3x2((j, f) in small_case::<3, 2>()) { check_paper_weighted(&j, &f)?; }

    #[test]
    fn paper_weighted_small_torque_4x2((j, f) in small_case::<4, 2>()) { check_paper_weighted(&j, &f)?; }

    #[test]
    fn paper_weighted_small_torque_5x2((j, f) in small_case::<5, 2>()) { check_paper_weighted(&j, &f)?; }

    #[test]
    fn paper_weighted_small_torque_4x3((j, f) in small_case::<4, 3>()) { check_paper_weighted(&j, &f)?; }

    #[test]
    fn paper_weighted_small_torque_5x3((j, f) in small_case::<5, 3>()) { check_paper_weighted(&j, &f)?; }

    #[test]
    fn paper_weighted_exact_zero((a, b) in (exact_zero_case::<3, 2>(), exact_zero_case::<5, 3>())) {
        let (j, f) = a;
        prop_assert_eq!(min_norm(&j, &f)[0], 0.0);
        check_paper_weighted(&j, &f)?;
        let (j, f) = b;
        prop_assert_eq!(min_norm(&j, &f)[0], 0.0);
        check_paper_weighted(&j, &f)?;
    }

    #[test]
    fn paper_weighted_generic((j3, f3) in (rows::<3, 2>(), prop::array::uniform2(-10.0..10.0f64)),
                              (j5, f5) in (rows::<5, 3>(), prop::array::uniform3(-10.0..10.0f64))) {
        check_paper_weighted(&j3, &Vector2::from(f3))?;
        check_paper_weighted(&j5, &Vector3::from(f5))?;
        // No load: every weight is 1 and the result is exactly zero.
        prop_assert_eq!(paper_weighted(&j3, &Vector2::zeros()), SVector::<f64, 3>::zeros());
    }
}

// ---------------------------------------------------------------------------------------------
// min_max near the parallel-row tolerance

/// Vertex enumeration of `min z s.t. Jᵀτ = F, |τ_i| ≤ z` for `M = 2`: every vertex has `N − 1`
/// entries at `±z` and one free entry `t`, `[Σ σ_i J_i, J_k] (z, t) = F`.
fn vertices_2<const N: usize>(j: &SMatrix<f64, N, 2>, f: &Vector2<f64>) -> f64 {
    let mut best = f64::INFINITY;
    for k in 0..N {
        for mask in 0..1u32 << (N - 1) {
            let mut v = Vector2::zeros();
            for (bit, i) in (0..N).filter(|&i| i != k).enumerate() {
                v += j.row(i).transpose() * if mask >> bit & 1 == 1 { 1.0 } else { -1.0 };
            }
            let m = Matrix2::from_columns(&[v, j.row(k).transpose()]);
            if let Some(inv) = m.try_inverse() {
                let zt = inv * f;
                if zt[0] >= 0.0 && zt[1].abs() <= zt[0] * (1.0 + 1e-9) {
                    best = best.min(zt[0]);
                }
            }
        }
    }
    best
}

/// The same for `M = 3`: two rows `a < b` free, the others at `±z`.
fn vertices_3<const N: usize>(j: &SMatrix<f64, N, 3>, w: &Vector3<f64>) -> f64 {
    let mut best = f64::INFINITY;
    for a in 0..N {
        for b in a + 1..N {
            let rest: Vec<usize> = (0..N).filter(|&i| i != a && i != b).collect();
            for mask in 0..1u32 << rest.len() {
                let mut v = Vector3::zeros();
                for (bit, &i) in rest.iter().enumerate() {
                    v += j.row(i).transpose() * if mask >> bit & 1 == 1 { 1.0 } else { -1.0 };
                }
                let m = Matrix3::from_columns(&[v, j.row(a).transpose(), j.row(b).transpose()]);
                if let Some(inv) = m.try_inverse() {
                    let s = inv * w;
                    let inside =
                        s[1].abs() <= s[0] * (1.0 + 1e-9) && s[2].abs() <= s[0] * (1.0 + 1e-9);
                    if s[0] >= 0.0 && inside {
                        best = best.min(s[0]);
                    }
                }
            }
        }
    }
    best
}

fn check_min_max<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    f: &SVector<f64, M>,
    brute: f64,
) -> Result<(), TestCaseError>
where
    Const<M>: TaskDim,
{
    let tau = min_max(j, f);
    prop_assert!(tau.iter().all(|v| v.is_finite()), "{tau}");
    let res = exact_residual(j, &tau, f);
    prop_assert!(res <= BALANCE_TOLERANCE * f.norm(), "residual {:e} relative", res / f.norm());
    let peak = max_abs(&tau);
    prop_assert!(
        (peak - brute).abs() <= 1e-9 * brute,
        "max|τ| {peak} vs vertex enumeration {brute}"
    );
    prop_assert!((min_max_value(j, f) - brute).abs() <= 1e-9 * brute);
    Ok(())
}

/// Rows `p ≠ q` at `10^U(−12, −6)` rad from parallel (either sense), the others random.
fn near_parallel<const N: usize>() -> impl Strategy<Value = (SMatrix<f64, N, 2>, Vector2<f64>)> {
    (
        rows::<N, 2>(),
        0..N,
        1..N,
        -12.0..-6.0f64,
        any::<bool>(),
        any::<bool>(),
        0.2..5.0f64,
        prop::array::uniform2(-1.0..1.0f64),
    )
        .prop_map(|(mut j, p, dq, e, sense, side, scale, f)| {
            let q = (p + dq) % N;
            let angle = 10f64.powf(e) * if side { 1.0 } else { -1.0 };
            let jp = Vector2::new(j[(p, 0)], j[(p, 1)]);
            let jq = rot(jp, angle) * scale * if sense { 1.0 } else { -1.0 };
            j[(q, 0)] = jq.x;
            j[(q, 1)] = jq.y;
            (j, Vector2::from(f))
        })
        .prop_filter("full rank, F ≠ 0", |(j, f)| cond(j) <= 1e4 && f.norm() > 1e-3)
}

/// Row `q` at `10^U(−12, −6)` rad from the plane of rows `p1`, `p2`; or rows `p1`, `p2` at that
/// angle from parallel.
fn near_coplanar<const N: usize>() -> impl Strategy<Value = (SMatrix<f64, N, 3>, Vector3<f64>)> {
    (
        rows::<N, 3>(),
        prop::sample::subsequence((0..N).collect::<Vec<_>>(), 3),
        -12.0..-6.0f64,
        any::<bool>(),
        (-2.0..2.0f64, -2.0..2.0f64),
        any::<bool>(),
        prop::array::uniform3(-1.0..1.0f64),
    )
        .prop_map(|(mut j, idx, e, side, (al, be), parallel, w)| {
            let (p1, p2, q) = (idx[0], idx[1], idx[2]);
            let delta = 10f64.powf(e) * if side { 1.0 } else { -1.0 };
            let (j1, j2) = (j.row(p1).transpose(), j.row(p2).transpose());
            let normal = j1.cross(&j2).normalize();
            if parallel {
                // J_p2 = λ J_p1 tilted by δ towards a direction orthogonal to J_p1.
                let ortho = normal.cross(&j1).normalize();
                let row = (j1.normalize() * delta.cos() + ortho * delta.sin())
                    * (al.abs() + 0.3)
                    * j1.norm();
                j.set_row(p2, &row.transpose());
            } else {
                let inplane = j1 * al + j2 * be;
                let row = inplane + normal * (delta * inplane.norm());
                j.set_row(q, &row.transpose());
            }
            (j, Vector3::new(w[0], w[1], 100.0 * w[2]))
        })
        .prop_filter("full rank, W ≠ 0", |(j, w)| cond(j) <= 1e5 && w.norm() > 1e-3)
}

/// Exactly parallel rows along the `y` axis (`x = 0` exactly, either sense) that the optimum
/// frees: `F` is built from `τ_k = z sign(J_k · y)` off the group and interior values on it, with
/// `y = perp(J_p)` certifying `z` (as in `distribution.rs`, but with rows whose first entry is
/// exactly zero, where a product with it is exact and a quotient is `0/0`).
fn axis_parallel<const N: usize>() -> impl Strategy<Value = (SMatrix<f64, N, 2>, Vector2<f64>, f64)>
{
    (
        rows::<N, 2>(),
        prop::collection::vec((0.002..0.05f64, any::<bool>(), -0.95..0.95f64), 2),
        -3.0..3.0f64,
    )
        .prop_map(|(mut j, group, e)| {
            for (k, &(len, sense, _)) in group.iter().enumerate() {
                j[(k, 0)] = 0.0;
                j[(k, 1)] = if sense { len } else { -len };
            }
            let y = Vector2::new(-j[(0, 1)], 0.0);
            let z = 10f64.powf(e);
            let tau = SVector::<f64, N>::from_fn(|i, _| {
                if i < 2 {
                    z * group[i].2
                } else {
                    z * j.row(i).transpose().dot(&y).signum()
                }
            });
            (j, j.transpose() * tau, z)
        })
        .prop_filter("full rank", |(j, f, _)| cond(j) <= 1e4 && f.norm() > 0.0)
}

proptest! {
    #![proptest_config(kinegen_tests::proptest_config("distribution_oracles"))]

    #[test]
    fn min_max_axis_parallel_4((j, f, z) in axis_parallel::<4>()) {
        check_min_max(&j, &f, z)?;
        prop_assert!((vertices_2(&j, &f) - z).abs() <= 1e-9 * z);
    }

    #[test]
    fn min_max_near_parallel_3((j, f) in near_parallel::<3>()) { check_min_max(&j, &f, vertices_2(&j, &f))?; }

    #[test]
    fn min_max_near_parallel_4((j, f) in near_parallel::<4>()) { check_min_max(&j, &f, vertices_2(&j, &f))?; }

    #[test]
    fn min_max_near_parallel_5((j, f) in near_parallel::<5>()) { check_min_max(&j, &f, vertices_2(&j, &f))?; }

    #[test]
    fn min_max_near_coplanar_4((j, w) in near_coplanar::<4>()) { check_min_max(&j, &w, vertices_3(&j, &w))?; }

    #[test]
    fn min_max_near_coplanar_5((j, w) in near_coplanar::<5>()) { check_min_max(&j, &w, vertices_3(&j, &w))?; }
}

// ---------------------------------------------------------------------------------------------
// geometric, interpretation A

/// `(Jᵀ)⁺ F` by SVD.
fn pinv_solve<const N: usize>(j: &SMatrix<f64, N, 2>, f: &Vector2<f64>) -> DVector<f64> {
    let jt = DMatrix::from_fn(2, N, |r, c| j[(c, r)]);
    jt.pseudo_inverse(0.0).unwrap() * DVector::from_column_slice(f.as_slice())
}

/// docs/model.md §5, interpretation A, written from the text: the chains with the largest and
/// the smallest `ψ_i = π − |φ_i|` (ties: the lowest index), `ψ_v` their mean; their distal
/// directions turned to `φ_v = sign(φ_i)(π − ψ_v)` from `u_i`, `r_v = a_i sin φ_v`; `τ_v` the
/// minimum-norm torques of that virtual Jacobian and `τ = τ_m + (I − (Jᵀ)⁺Jᵀ) τ_v`, all by SVD.
fn geometric_oracle<const N: usize>(
    j: &SMatrix<f64, N, 2>,
    f: &Vector2<f64>,
    phi: &SVector<f64, N>,
    u: &[Vector2<f64>; N],
    a: &SVector<f64, N>,
) -> SVector<f64, N> {
    let psi: Vec<f64> = phi.iter().map(|p| PI - p.abs()).collect();
    let mut largest = 0;
    let mut smallest = 0;
    for (i, &p) in psi.iter().enumerate() {
        if p > psi[largest] {
            largest = i;
        }
        if p < psi[smallest] {
            smallest = i;
        }
    }
    let tau_m = pinv_solve(j, f);
    let psi_v = 0.5 * (psi[largest] + psi[smallest]);
    let mut jv = *j;
    if psi[largest] != psi[smallest] {
        for i in [largest, smallest] {
            let phi_v = phi[i].signum() * (PI - psi_v);
            let angle = u[i].y.atan2(u[i].x) + phi_v;
            let r_v = a[i] * phi_v.sin();
            jv[(i, 0)] = angle.cos() / r_v;
            jv[(i, 1)] = angle.sin() / r_v;
        }
    }
    let tau_v = pinv_solve(&jv, f);
    let jt = DMatrix::from_fn(2, N, |r, c| j[(c, r)]);
    let projector = DMatrix::<f64>::identity(N, N) - jt.clone().pseudo_inverse(0.0).unwrap() * jt;
    let tau = tau_m + projector * tau_v;
    SVector::from_column_slice(tau.as_slice())
}

/// `(J, F, φ, u, a)` of one pose.
type GeoCase<const N: usize> =
    (SMatrix<f64, N, 2>, Vector2<f64>, SVector<f64, N>, [Vector2<f64>; N], SVector<f64, N>);

fn from_robot<const N: usize, R: ParallelRobot<N, 2>>(
    robot: &R,
    x: &Vector2<f64>,
    f: Vector2<f64>,
) -> GeoCase<N> {
    let chains = robot.chains();
    let b = robot.passive_joints(x);
    (
        robot.jacobian(x),
        f,
        robot.deviation_angles(x),
        core::array::from_fn(|i| (b[i] - Vector2::from(chains[i].base)) / chains[i].proximal),
        SVector::from_fn(|i, _| chains[i].proximal),
    )
}

/// Per chain `(direction of s_i, |r_i|, sign of r_i, |φ_i|)`; `ties` makes chain 1 copy chain
/// 0's `|φ|` (a tie for the largest or the smallest ψ, resolved to the lowest index).
fn direct_geo<const N: usize>() -> impl Strategy<Value = GeoCase<N>> {
    (
        prop::collection::vec((0.0..2.0 * PI, 20.0..400.0f64, any::<bool>(), 0.21..PI - 0.21), N),
        prop::array::uniform2(-10.0..10.0f64),
        0..3u8,
    )
        .prop_map(|(mut rows, f, ties)| {
            if ties == 0 && N > 2 {
                rows[1].3 = rows[0].3;
            }
            let s: [Vector2<f64>; N] =
                core::array::from_fn(|i| Vector2::new(rows[i].0.cos(), rows[i].0.sin()));
            let r: [f64; N] =
                core::array::from_fn(|i| if rows[i].2 { rows[i].1 } else { -rows[i].1 });
            let phi = SVector::<f64, N>::from_fn(|i, _| rows[i].3.copysign(r[i]));
            (
                SMatrix::from_fn(|i, k| s[i][k] / r[i]),
                Vector2::from(f),
                phi,
                core::array::from_fn(|i| rot(s[i], -phi[i])),
                SVector::from_fn(|i, _| r[i] / phi[i].sin()),
            )
        })
}

fn check_geometric<const N: usize>(case: &GeoCase<N>) -> Result<(), TestCaseError> {
    let (j, f, phi, u, a) = case;
    if cond(j) > 1e3 || f.norm() == 0.0 {
        return Ok(());
    }
    let got = geometric(j, f, phi, u, a);
    let want = geometric_oracle(j, f, phi, u, a);
    let scale = want.norm().max(min_norm(j, f).norm());
    prop_assert!((got - want).norm() <= 1e-9 * scale, "geometric {got} vs the oracle {want}");
    let res = exact_residual(j, &got, f);
    prop_assert!(res <= BALANCE_TOLERANCE * f.norm(), "residual {:e} relative", res / f.norm());
    Ok(())
}

fn seeds<const N: usize>() -> impl Strategy<Value = [ChainSeed; N]> {
    prop::array::uniform::<_, N>(prop::array::uniform4(0.0..1.0f64))
}

proptest! {
    #![proptest_config(kinegen_tests::proptest_config("distribution_oracles"))]

    #[test]
    fn geometric_random_robots(c in (-200.0..200.0f64, -200.0..200.0f64), s3 in seeds::<3>(), s4 in seeds::<4>(),
                               f in prop::array::uniform2(-10.0..10.0f64)) {
        let (c, f) = (Vector2::new(c.0, c.1), Vector2::from(f));
        check_geometric(&from_robot(&sample::param3(c, s3), &c, f))?;
        check_geometric(&from_robot(&sample::param4(c, s4), &c, f))?;
    }

    #[test]
    fn geometric_direct_2(case in direct_geo::<2>()) { check_geometric(&case)?; }

    #[test]
    fn geometric_direct_3(case in direct_geo::<3>()) { check_geometric(&case)?; }

    #[test]
    fn geometric_direct_4(case in direct_geo::<4>()) { check_geometric(&case)?; }

    #[test]
    fn geometric_direct_5(case in direct_geo::<5>()) { check_geometric(&case)?; }
}
