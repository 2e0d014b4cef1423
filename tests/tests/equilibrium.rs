//! The equilibrium soak (docs/model.md §5): on R0, a five-bar (`N = M = 2`), R1 and R2, random
//! poses and loads through every checked distribution entry point. Every `Ok` must balance the
//! load to `BALANCE_TOLERANCE` (1e-10 relative) for the **exact** residual (evaluated in
//! double-double), every other outcome must be a typed error, and nothing may panic.
//!
//! The poses are drawn to hit the hard places on purpose: within `10^U(−7, 1)` mm of a base joint
//! (for these robots, where `a_i = b_i`, the inner edge of the workspace), within `10^U(−10, −1)`
//! mm of a chain's outer edge, on either side, and uniformly over the workspace's bounding box.
//! Loads have a random direction and a magnitude over six decades (5 % are zero).
//!
//! Size: `KINEGEN_EQUILIBRIUM_POSES` poses per robot (default 4,000 for CI, a few seconds). The
//! soak run is `KINEGEN_EQUILIBRIUM_POSES=100000 cargo test -p kinegen-tests --test equilibrium
//! -- --nocapture`, which prints the counts.

mod distribution_support;

use std::collections::BTreeMap;

use distribution_support::{amplitude, dd_solve, exact_residual, Dd, FiveBar, Rng};
use kinegen::distribution::kernel::{max_abs, min_max_value};
use kinegen::distribution::{
    distribute, DistributionError, Distributor, Method, BALANCE_TOLERANCE,
};
use kinegen::nalgebra::{Const, DMatrix, SMatrix, SVector, Vector2, Vector3};
use kinegen::task::{TaskDim, RANK_TOLERANCE};
use kinegen::{KinematicsError, ParallelRobot};
use kinegen_tests::robots::{Reference, R1, R2};

fn poses_per_robot() -> usize {
    std::env::var("KINEGEN_EQUILIBRIUM_POSES").ok().and_then(|v| v.parse().ok()).unwrap_or(4000)
}

/// Where a pose was drawn.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Region {
    /// Chain `i`'s attachment point within `10^U(−7, 1)` mm of its inner edge (here: its base).
    NearBase,
    /// Within `10^U(−10, −1)` mm of chain `i`'s outer edge, either side.
    NearEdge,
    /// Uniform over the bounding box.
    Uniform,
}

/// A point `P` for chain `i`'s attachment: near its base joint, near its outer edge, or `None`
/// for a uniform pose.
fn chain_target<const N: usize, const M: usize, R: ParallelRobot<N, M>>(
    robot: &R,
    rng: &mut Rng,
) -> (Region, Option<(usize, Vector2<f64>)>) {
    let chains = robot.chains();
    let i = rng.below(N);
    let c = &chains[i];
    let t = rng.range(0.0, std::f64::consts::TAU);
    let dir = Vector2::new(t.cos(), t.sin());
    let (region, radius) = match rng.below(8) {
        0..=2 => (Region::NearBase, (c.proximal - c.distal).abs() + rng.log(-7.0, 1.0)),
        3..=5 => {
            let delta = rng.log(-10.0, -1.0);
            (
                Region::NearEdge,
                c.proximal + c.distal + if rng.unit() < 0.5 { -delta } else { delta },
            )
        }
        _ => return (Region::Uniform, None),
    };
    (region, Some((i, Vector2::from(c.base) + dir * radius)))
}

/// The bounding box of the bases grown by the longest reach.
fn bounding_box<const N: usize, const M: usize, R: ParallelRobot<N, M>>(robot: &R) -> [f64; 4] {
    let chains = robot.chains();
    let reach = chains.iter().map(|c| c.proximal + c.distal).fold(0.0, f64::max);
    let (mut lo, mut hi) = (Vector2::repeat(f64::INFINITY), Vector2::repeat(f64::NEG_INFINITY));
    for c in &chains {
        lo = lo.inf(&Vector2::from(c.base));
        hi = hi.sup(&Vector2::from(c.base));
    }
    [lo.x - reach, hi.x + reach, lo.y - reach, hi.y + reach]
}

fn point_pose<const N: usize, R: ParallelRobot<N, 2>>(
    robot: &R,
    rng: &mut Rng,
) -> (Region, Vector2<f64>) {
    match chain_target(robot, rng) {
        (region, Some((_, p))) => (region, p),
        (region, None) => {
            let b = bounding_box(robot);
            (region, Vector2::new(rng.range(b[0], b[1]), rng.range(b[2], b[3])))
        }
    }
}

fn platform_pose<const N: usize, R: ParallelRobot<N, 3>>(
    robot: &R,
    rng: &mut Rng,
) -> (Region, Vector3<f64>) {
    let gamma = rng.range(-1.2, 1.2);
    match chain_target(robot, rng) {
        (region, Some((i, p))) => {
            // P_i = C + R(γ) c_i: R(γ) c_i is P_i − C at C = 0.
            let q = robot.attachment_points(&Vector3::new(0.0, 0.0, gamma))[i];
            (region, Vector3::new(p.x - q.x, p.y - q.y, gamma))
        }
        (region, None) => {
            let b = bounding_box(robot);
            (region, Vector3::new(rng.range(b[0], b[1]), rng.range(b[2], b[3]), gamma))
        }
    }
}

fn load<const M: usize>(rng: &mut Rng) -> SVector<f64, M> {
    if rng.unit() < 0.05 {
        return SVector::zeros();
    }
    // A random direction in (F_x, F_y, M_z / 100 mm), magnitude 10^U(−3, 3).
    let mut v = SVector::<f64, M>::from_fn(|_, _| rng.range(-1.0, 1.0));
    while v.norm() < 1e-3 {
        v = SVector::from_fn(|_, _| rng.range(-1.0, 1.0));
    }
    v /= v.norm();
    if M == 3 {
        v[2] *= 100.0;
    }
    v * rng.log(-3.0, 3.0)
}

/// The rank measure of docs/model.md §4 and §9 from the singular values `σ` of the scaled
/// `J' = J · diag(1, 1, 1/L)`, `L = rms_i |P_i − C|` (pose task; the point task is unscaled):
/// `κ = 4 σ₁²σ₂² / (σ₁² + σ₂²)²` for `M = 2`, `27 σ₁²σ₂²σ₃² / (σ₁² + σ₂² + σ₃²)³` for `M = 3`.
fn rank_measure<const N: usize, const M: usize, R: ParallelRobot<N, M>>(
    robot: &R,
    x: &SVector<f64, M>,
    j: &SMatrix<f64, N, M>,
) -> f64 {
    let scale = if M == 3 {
        let p = robot.attachment_points(x);
        let mean_square =
            p.iter().map(|p| (p.x - x[0]).powi(2) + (p.y - x[1]).powi(2)).sum::<f64>() / N as f64;
        1.0 / mean_square.sqrt()
    } else {
        1.0
    };
    let scaled = DMatrix::from_fn(N, M, |r, c| if c == 2 { j[(r, c)] * scale } else { j[(r, c)] });
    let s2: Vec<f64> = scaled.singular_values().iter().map(|s| s * s).collect();
    let (product, sum) = (s2.iter().product::<f64>(), s2.iter().sum::<f64>());
    let m = M as f64;
    m.powf(m) * product / sum.powi(M as i32)
}

/// Outcome counts per method name.
type Counts = BTreeMap<(&'static str, String), usize>;

fn kind(e: &DistributionError) -> String {
    match e {
        DistributionError::Kinematics(KinematicsError::Unreachable { .. }) => "unreachable".into(),
        DistributionError::Kinematics(KinematicsError::Singular { .. }) => "singular".into(),
        DistributionError::Kinematics(k) => format!("kinematics {k:?}"),
        DistributionError::RankDeficient { .. } => "rank-deficient".into(),
        DistributionError::IllConditioned { .. } => "ill-conditioned".into(),
        DistributionError::NonFiniteResult => "non-finite result".into(),
        DistributionError::Unsupported { .. } => "unsupported".into(),
        other => format!("{other:?}"),
    }
}

/// Checks one outcome and counts it. Returns the torques of an `Ok`.
fn check<const N: usize, const M: usize>(
    name: &'static str,
    got: Result<SVector<f64, N>, DistributionError>,
    j: &SMatrix<f64, N, M>,
    w: &SVector<f64, M>,
    counts: &mut Counts,
    context: &dyn Fn() -> String,
) -> Option<SVector<f64, N>> {
    let key = match &got {
        Ok(tau) => {
            assert!(
                tau.iter().all(|v| v.is_finite()),
                "{name}: non-finite Ok {tau} at {}",
                context()
            );
            let res = exact_residual(j, tau, w);
            assert!(
                res <= BALANCE_TOLERANCE * w.norm(),
                "{name}: ‖Jᵀτ − W‖ = {res:e} for ‖W‖ = {:e} (amplitude {:e}) at {}",
                w.norm(),
                amplitude(j, tau, w),
                context()
            );
            // Refined: the residual is at the level of the rounding of one evaluation of Jᵀτ,
            // γ_{N+1} ‖a‖ ≈ (N + 1) u ‖a‖ (measured: at most about 9 u ‖a‖). A solve that is
            // not refined (or refined the wrong way) leaves up to 10⁴ times more here at
            // ill-conditioned poses while still inside the balance tolerance.
            let floor = 32.0 * (N + 1) as f64 * 0.5 * f64::EPSILON * amplitude(j, tau, w);
            assert!(
                res <= floor,
                "{name}: residual {res:e} above the rounding floor {floor:e} at {}",
                context()
            );
            "ok".to_string()
        }
        Err(e) => {
            // Every error is a typed one with finite, meaningful fields where it has any.
            match e {
                DistributionError::IllConditioned { residual, cancellation } => {
                    assert!(residual.is_nan() || *residual > BALANCE_TOLERANCE, "{e:?}");
                    assert!(cancellation.is_nan() || *cancellation >= 1.0 - 1e-12, "{e:?}");
                }
                DistributionError::RankDeficient { measure } => {
                    assert!(measure.is_nan() || *measure <= kinegen::task::RANK_TOLERANCE, "{e:?}")
                }
                _ => {}
            }
            assert!(!e.to_string().is_empty());
            kind(e)
        }
    };
    *counts.entry((name, key)).or_default() += 1;
    got.ok()
}

fn soak<const N: usize, const M: usize, R: ParallelRobot<N, M>>(
    label: &str,
    robot: &R,
    seed: u64,
    pose: impl Fn(&R, &mut Rng) -> (Region, SVector<f64, M>),
) where
    Const<M>: TaskDim,
{
    let mut rng = Rng(seed);
    let count = poses_per_robot();
    let mut counts = Counts::new();
    let mut regions = BTreeMap::<(Region, bool), usize>::new();
    for _ in 0..count {
        // Nine poses in ten are redrawn (up to 200 times) until every chain reaches, so that most
        // of the soak is spent where the solvers run, not on the reach check.
        let (mut region, mut x) = pose(robot, &mut rng);
        if rng.unit() < 0.9 {
            for _ in 0..200 {
                if robot.check_pose(&x).is_ok() {
                    break;
                }
                (region, x) = pose(robot, &mut rng);
            }
        }
        *regions.entry((region, robot.check_pose(&x).is_ok())).or_default() += 1;
        let w = load::<M>(&mut rng);
        let weights = SVector::<f64, N>::from_fn(|_, _| rng.log(-6.0, 6.0));
        let j = robot.jacobian(&x);
        let context = || format!("x = {:?}, W = {:?}", x.as_slice(), w.as_slice());
        let kappa = robot.check_pose(&x).is_ok().then(|| rank_measure(robot, &x, &j));
        let mut oks = Vec::new();
        for m in Method::ALL {
            let got = distribute(robot, &x, &w, m).map(|d| d.tau);
            // The rank check against κ of the scaled J from its singular values (docs/model.md
            // §4, §9), away from the threshold by more than the rounding of either evaluation.
            if let (Some(kappa), false) = (kappa, M == 3 && m == Method::Geometric) {
                let rank_deficient = matches!(got, Err(DistributionError::RankDeficient { .. }));
                if kappa < RANK_TOLERANCE * (1.0 - 1e-5) {
                    assert!(rank_deficient, "{m}: κ = {kappa:e} but {got:?} at {}", context());
                } else if kappa > RANK_TOLERANCE * (1.0 + 1e-5) {
                    assert!(!rank_deficient, "{m}: κ = {kappa:e} but {got:?} at {}", context());
                }
            }
            if M == 3 && m == Method::Geometric {
                assert!(matches!(got, Err(DistributionError::Unsupported { .. })), "{got:?}");
            }
            if let Some(tau) = check(m.name(), got, &j, &w, &mut counts, &context) {
                oks.push((m, tau));
            }
        }
        let got = Distributor::new(robot).distribute_weighted(&x, &w, &weights).map(|d| d.tau);
        check("explicit weights", got, &j, &w, &mut counts, &context);
        // Exact min-max is the optimum among the methods that succeeded, and equals z*.
        if let Some(&(_, best)) = oks.iter().find(|(m, _)| *m == Method::MinMax) {
            let z = min_max_value(&j, &w);
            let peak = max_abs(&best);
            assert!(
                (peak - z).abs() <= 1e-9 * z.max(1e-300),
                "max|τ| {peak} vs z* {z} at {}",
                context()
            );
            for (m, tau) in &oks {
                assert!(
                    peak <= max_abs(tau) * (1.0 + 1e-9) + 1e-300,
                    "{m} beats min-max at {}",
                    context()
                );
            }
        }
        // Not redundant: every method is the unique J⁻ᵀW, to the balance tolerance:
        // τ − J⁻ᵀW = J⁻ᵀ(Jᵀτ − W), so ‖τ − J⁻ᵀW‖ ≤ ‖J⁻ᵀ‖_F · 1e-10 ‖W‖. J⁻ᵀW and J⁻ᵀ are solved
        // in double-double (a normwise-stable f64 solve such as the SVD is not accurate enough
        // for the pose task's unevenly scaled columns).
        if N == M && !oks.is_empty() {
            let jt: [[Dd; M]; M] =
                core::array::from_fn(|r| core::array::from_fn(|c| Dd::new(j[(c, r)])));
            let solve = |b: [Dd; M]| dd_solve(jt, b).map(Dd::to_f64);
            let unique = SVector::<f64, M>::from(solve(core::array::from_fn(|p| Dd::new(w[p]))));
            let inverse_norm = (0..M)
                .map(|k| {
                    let e =
                        solve(core::array::from_fn(|p| Dd::new(if p == k { 1.0 } else { 0.0 })));
                    e.iter().map(|v| v * v).sum::<f64>()
                })
                .sum::<f64>()
                .sqrt();
            for (m, tau) in &oks {
                let diff = SVector::<f64, M>::from_fn(|p, _| tau[p] - unique[p]).norm();
                let bound = inverse_norm * BALANCE_TOLERANCE * w.norm() * (1.0 + 1e-6);
                assert!(diff <= bound, "{m}: {tau} vs J⁻ᵀW {unique} at {}", context());
            }
        }
    }
    let drawn: Vec<String> = regions
        .iter()
        .map(|((r, ok), c)| format!("{r:?} {} {c}", if *ok { "reachable" } else { "rejected" }))
        .collect();
    println!("{label}: {count} poses ({})", drawn.join(", "));
    let mut names: Vec<&str> = counts.keys().map(|(n, _)| *n).collect();
    names.dedup();
    for name in names {
        let line: Vec<String> = counts
            .iter()
            .filter(|((n, _), _)| *n == name)
            .map(|((_, k), c)| format!("{k} {c}"))
            .collect();
        println!("  {name}: {}", line.join(", "));
    }
    let ok: usize = counts.iter().filter(|((_, k), _)| k == "ok").map(|(_, c)| c).sum();
    assert!(ok > 0, "{label}: nothing was accepted");
}

#[test]
fn r0_every_ok_balances_the_load() {
    soak("R0", &Reference, 11, point_pose);
}

#[test]
fn five_bar_every_ok_balances_the_load() {
    soak("five-bar", &FiveBar, 12, point_pose);
}

#[test]
fn r1_every_ok_balances_the_load() {
    soak("R1", &R1, 13, platform_pose);
}

#[test]
fn r2_every_ok_balances_the_load() {
    soak("R2", &R2, 14, platform_pose);
}

/// Where the torques must cancel (two nearly parallel chains made to carry the load by a heavy
/// weight on the third), the rounding of `f64` leaves a residual above the tolerance: the checked
/// call says so with `IllConditioned` instead of returning it, and the check is sharp (the exact
/// residual of the unchecked result is then above the tolerance too, and below it for every `Ok`).
#[test]
fn torques_that_cancel_are_ill_conditioned_not_ok() {
    use kinegen::distribution::kernel::weighted_pseudo_inverse;
    use kinegen_tests::sample::param3;
    let c = Vector2::new(10.0, -20.0);
    let (mut ill, mut ok) = (0, 0);
    for e in 2..=9 {
        let delta = 10f64.powi(-e);
        // Chains 0 and 2 (both elbows left) reach C with the same links and interior angle from
        // directions 2πδ apart: their distal lines are about that far from parallel.
        let robot =
            param3(c, [[0.5, 0.5, 0.5, 0.55], [0.3, 0.6, 0.4, 0.1], [0.5, 0.5, 0.5, 0.55 + delta]]);
        let j = robot.jacobian(&c);
        // Across the two nearly parallel lines: they can carry it only with opposite, large
        // torques.
        let f = Vector2::new(-j[(0, 1)], j[(0, 0)]).normalize() * 37.5;
        for w0 in [1e3, 1e6, 1e9, 1e12, 1e15, 1e18] {
            let w = SVector::<f64, 3>::new(1.0, w0, 1.0);
            let unchecked = weighted_pseudo_inverse(&j, &f, &w);
            let exact = exact_residual(&j, &unchecked, &f) / f.norm();
            match Distributor::new(&robot).distribute_weighted(&c, &f, &w).map(|d| d.tau) {
                Ok(tau) => {
                    assert!(exact_residual(&j, &tau, &f) <= BALANCE_TOLERANCE * f.norm());
                    ok += 1;
                }
                Err(DistributionError::IllConditioned { residual, cancellation }) => {
                    assert!(exact > 0.99 * BALANCE_TOLERANCE, "δ {delta:e}, w0 {w0:e}: {exact:e}");
                    // The reported numbers are the relative residual (certified: the exact one
                    // to rounding) and the cancellation ‖|F| + |J|ᵀ|τ|‖ / ‖F‖.
                    assert!((residual - exact).abs() <= 1e-6 * exact, "{residual:e} vs {exact:e}");
                    let amp = amplitude(&j, &unchecked, &f) / f.norm();
                    assert!(
                        (cancellation - amp).abs() <= 1e-9 * amp,
                        "{cancellation:e} vs {amp:e}"
                    );
                    assert!(cancellation > 1e5, "{cancellation:e}");
                    ill += 1;
                }
                Err(e) => panic!("δ {delta:e}, w0 {w0:e}: {e:?}"),
            }
        }
    }
    println!("{ok} ok, {ill} ill-conditioned");
    assert!(ill > 0 && ok > 0, "{ok} ok, {ill} ill-conditioned");
}
