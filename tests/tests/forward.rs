//! Forward kinematics (docs/model.md §10): `kinegen::forward::assembly_modes` and
//! `kinegen::forward::solve` against definitions computed here.
//!
//! - Round trip over random robots (point task with 2 to 5 chains, pose task with 3 to 5, both
//!   elbows) at random well-conditioned poses: `assembly_modes(IK(x))` lists `x` as a declared
//!   mode; every mode closes every loop (checked from the declared geometry, not the generated
//!   code); the declared modes are exactly those with `IK(mode) = θ`; no mode twice; the
//!   documented order; `γ = π` and `θ` outside `(−π, π]`.
//! - The acceptance values of the reference robots R0, its five-bar and R1.
//! - Redundant robots with a bad encoder: `solve` returns the least-squares pose and its
//!   residual, both checked against an independent minimisation.
//! - Typed errors.
//!
//! The completeness of `assembly_modes` against a multi-start oracle is in `forward_complete.rs`.

use std::f64::consts::{PI, TAU};

use kinegen::forward::{
    assembly_modes, residual, solve, wrap_angle, AssemblyMode, ForwardError, MAX_ITERATIONS,
};
use kinegen::nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector2, Vector3};
use kinegen::reference::{R0, R1, R2};
use kinegen::{Elbow, KinematicsError, ParallelRobot, Robot};
use kinegen_tests::robots::{Param3, Param4, PoseParam3, PoseParam4, PoseParam5};
use kinegen_tests::sample::{place, place_pose, ChainSeed, PoseChainSeed};
use proptest::prelude::*;

/// A five-bar (two chains) with run-time geometry, elbows left and right.
#[derive(Robot, Debug, Clone, Copy, PartialEq)]
#[robot(task = "point")]
#[chain(base = self.base[0], proximal = self.a[0], distal = self.b[0], elbow = "left")]
#[chain(base = self.base[1], proximal = self.a[1], distal = self.b[1], elbow = "right")]
struct Param2 {
    base: [[f64; 2]; 2],
    a: [f64; 2],
    b: [f64; 2],
}

/// Five chains with run-time geometry, elbows left, right, right, left, right.
#[derive(Robot, Debug, Clone, Copy, PartialEq)]
#[robot(task = "point")]
#[chain(base = self.base[0], proximal = self.a[0], distal = self.b[0], elbow = "left")]
#[chain(base = self.base[1], proximal = self.a[1], distal = self.b[1], elbow = "right")]
#[chain(base = self.base[2], proximal = self.a[2], distal = self.b[2], elbow = "right")]
#[chain(base = self.base[3], proximal = self.a[3], distal = self.b[3], elbow = "left")]
#[chain(base = self.base[4], proximal = self.a[4], distal = self.b[4], elbow = "right")]
struct Param5 {
    base: [[f64; 2]; 5],
    a: [f64; 5],
    b: [f64; 5],
}

/// R0's first two chains: the five-bar of the acceptance test.
#[derive(Robot, Debug, Clone, Copy)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct FiveBar;

/// `B_i(θ_i) = A_i + a_i (cos θ_i, sin θ_i)` and `P_i = C + R(γ) c_i`, from the declared
/// geometry (not the generated code); the largest `||P_i − B_i| − b_i| / b_i`.
fn closure<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    theta: &SVector<f64, N>,
    x: &SVector<f64, M>,
) -> f64 {
    let gamma = if M == 3 { x[2] } else { 0.0 };
    let (s, c) = gamma.sin_cos();
    robot
        .chains()
        .iter()
        .zip(theta.iter())
        .map(|(ch, &t)| {
            let b = Vector2::new(
                ch.base[0] + ch.proximal * t.cos(),
                ch.base[1] + ch.proximal * t.sin(),
            );
            let q = ch.platform.unwrap_or([0.0; 2]);
            let p = Vector2::new(x[0] + c * q[0] - s * q[1], x[1] + s * q[0] + c * q[1]);
            ((p - b).norm() - ch.distal).abs() / ch.distal
        })
        .fold(0.0, f64::max)
}

/// `max_i |wrap(θ_i − IK_i(x))|` (rad).
fn ik_gap<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    theta: &SVector<f64, N>,
    x: &SVector<f64, M>,
) -> f64 {
    let ik = robot.inverse_kinematics(x);
    (0..N).map(|i| wrap(theta[i] - ik[i]).abs()).fold(0.0, f64::max)
}

/// `a` reduced to `(−π, π]` by `atan2` (independent of `wrap_angle`).
fn wrap(a: f64) -> f64 {
    a.sin().atan2(a.cos())
}

/// Position (mm) and orientation (rad) distance of two poses.
fn distance<const M: usize>(a: &SVector<f64, M>, b: &SVector<f64, M>) -> (f64, f64) {
    let p = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let g = if M == 3 { wrap(a[2] - b[2]).abs() } else { 0.0 };
    (p, g)
}

/// The relative Gram determinant of `J · diag(1, 1, 1/L)` (docs/model.md §9), in `[0, 1]`.
fn conditioning<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
) -> f64 {
    let j: SMatrix<f64, N, M> = robot.jacobian(x);
    let ends = robot.attachment_points(x);
    let l = (ends.iter().map(|p| (p.x - x[0]).powi(2) + (p.y - x[1]).powi(2)).sum::<f64>()
        / N as f64)
        .sqrt();
    let scaled = DMatrix::from_fn(N, M, |r, c| if c < 2 { j[(r, c)] } else { j[(r, c)] / l });
    let sv = scaled.singular_values();
    sv.min() / sv.max()
}

/// Every property of the round trip at the pose `x` of `robot` (docs/model.md §10).
fn round_trip<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    x: SVector<f64, M>,
) -> Result<Vec<AssemblyMode<N, M>>, TestCaseError>
where
    kinegen::nalgebra::Const<M>: kinegen::task::TaskDim,
{
    let theta = robot.inverse_kinematics(&x);
    prop_assume!(theta.iter().all(|t| t.is_finite()));
    prop_assume!(robot.check_pose(&x).is_ok());
    // Well-conditioned: cond(J') below 1e3 (the modes are then well separated from merging).
    prop_assume!(conditioning(robot, &x) > 1e-3);
    let modes = assembly_modes(robot, &theta).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    let declared: Vec<Elbow> = robot.chains().iter().map(|c| c.elbow).collect();
    // x is there, declared.
    let hit = modes.iter().find(|m| {
        let (p, g) = distance(&m.pose, &x);
        p <= 1e-9 && g <= 1e-9
    });
    prop_assert!(hit.is_some(), "x = {x} missing from {modes:?}");
    prop_assert!(hit.unwrap().declared);
    for (k, m) in modes.iter().enumerate() {
        prop_assert!(m.pose.iter().all(|v| v.is_finite()));
        if M == 3 {
            prop_assert!(m.pose[2] > -PI && m.pose[2] <= PI, "γ not wrapped: {}", m.pose[2]);
        }
        let e = closure(robot, &theta, &m.pose);
        prop_assert!(e <= 1e-9, "mode {k} closes only to {e:e}: {m:?}");
        // Declared exactly where IK(mode) = θ, and the flag agrees with the elbows.
        let gap = ik_gap(robot, &theta, &m.pose);
        prop_assert_eq!(m.declared, gap <= 1e-9, "mode {} gap {:e}: {:?}", k, gap, m);
        prop_assert_eq!(m.declared, m.elbows.iter().zip(&declared).all(|(a, b)| a == b));
        // The elbows are where B_i lies (independent of the library's classification, for
        // chains away from their singularity).
        let ends = robot.attachment_points(&m.pose);
        for (i, ch) in robot.chains().iter().enumerate() {
            let a = Vector2::from(ch.base);
            let b = a + ch.proximal * Vector2::new(theta[i].cos(), theta[i].sin());
            let (ap, ab) = (ends[i] - a, b - a);
            let cross = ap.x * ab.y - ap.y * ab.x;
            if cross.abs() > 1e-6 * ap.norm() * ch.proximal {
                let side = if cross > 0.0 { Elbow::Left } else { Elbow::Right };
                prop_assert_eq!(m.elbows[i], side, "mode {} chain {}", k, i);
            }
        }
        // Nothing twice.
        for other in &modes[..k] {
            let (p, g) = distance(&m.pose, &other.pose);
            prop_assert!(p > 1e-6 || g > 1e-9, "mode listed twice: {m:?} {other:?}");
        }
    }
    // The documented order: declared first, then fewer elbows off, then γ, x, y ascending.
    let key = |m: &AssemblyMode<N, M>| {
        let off = m.elbows.iter().zip(&declared).filter(|(a, b)| a != b).count();
        (!m.declared, off, [if M == 3 { m.pose[2] } else { 0.0 }, m.pose[0], m.pose[1]])
    };
    for w in modes.windows(2) {
        let (a, b) = (key(&w[0]), key(&w[1]));
        prop_assert!(
            (a.0, a.1) < (b.0, b.1)
                || ((a.0, a.1) == (b.0, b.1)
                    && a.2.partial_cmp(&b.2) != Some(std::cmp::Ordering::Greater)),
            "order: {:?}",
            modes
        );
    }
    // θ outside (−π, π]: the same modes.
    let shifted =
        theta + SVector::<f64, N>::from_fn(|i, _| TAU * [3.0, -2.0, 5.0, -7.0, 1.0][i % 5]);
    let again = assembly_modes(robot, &shifted).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    // (Compared as sets: a mode at γ = ±π may sort first or last, as rounding puts it.)
    prop_assert_eq!(again.len(), modes.len());
    for a in &again {
        let twin = modes.iter().find(|b| {
            let (p, g) = distance(&a.pose, &b.pose);
            p <= 1e-8 && g <= 1e-9
        });
        prop_assert!(twin.is_some(), "{a:?} not in {modes:?}");
        prop_assert_eq!(a.elbows, twin.unwrap().elbows);
    }
    Ok(modes)
}

fn chain_seed() -> impl Strategy<Value = ChainSeed> {
    [0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64]
}

fn pose_chain_seed() -> impl Strategy<Value = PoseChainSeed> {
    (chain_seed(), [0.0..1.0f64, 0.0..1.0f64])
}

fn point() -> impl Strategy<Value = Vector2<f64>> {
    (-100.0..100.0f64, -100.0..100.0f64).prop_map(|(x, y)| Vector2::new(x, y))
}

/// Any orientation, `γ = π` and its neighbours included.
fn platform_pose() -> impl Strategy<Value = Vector3<f64>> {
    let gamma = prop_oneof![
        4 => -PI..PI,
        1 => Just(PI),
        1 => Just(-PI),
        1 => (-1e-9..1e-9f64).prop_map(|d| PI + d),
    ];
    (-100.0..100.0f64, -100.0..100.0f64, gamma).prop_map(|(x, y, g)| Vector3::new(x, y, g))
}

/// Point-robot geometry from seeds (`sample::place` around `c`).
fn point_geometry<const N: usize>(
    c: Vector2<f64>,
    seeds: [ChainSeed; N],
) -> ([[f64; 2]; N], [f64; N], [f64; N]) {
    let (mut base, mut a, mut b) = ([[0.0; 2]; N], [0.0; N], [0.0; N]);
    for (i, s) in seeds.into_iter().enumerate() {
        (base[i], a[i], b[i]) = place(c, s);
    }
    (base, a, b)
}

proptest! {
    #![proptest_config(kinegen_tests::proptest_config("forward"))]

    #[test]
    fn point_two_chains(c in point(), seeds in [chain_seed(), chain_seed()]) {
        let (base, a, b) = point_geometry(c, seeds);
        let modes = round_trip(&Param2 { base, a, b }, c)?;
        prop_assert!(modes.len() <= 2);
    }

    #[test]
    fn point_three_chains(c in point(), seeds in [chain_seed(), chain_seed(), chain_seed()]) {
        let (base, a, b) = point_geometry(c, seeds);
        round_trip(&Param3 { base, a, b }, c)?;
    }

    #[test]
    fn point_four_chains(c in point(), seeds in [chain_seed(), chain_seed(), chain_seed(), chain_seed()]) {
        let (base, a, b) = point_geometry(c, seeds);
        round_trip(&Param4 { base, a, b }, c)?;
    }

    #[test]
    fn point_five_chains(c in point(),
                         seeds in [chain_seed(), chain_seed(), chain_seed(), chain_seed(), chain_seed()]) {
        let (base, a, b) = point_geometry(c, seeds);
        round_trip(&Param5 { base, a, b }, c)?;
    }

    #[test]
    fn pose_three_chains(x in platform_pose(), seeds in [pose_chain_seed(), pose_chain_seed(), pose_chain_seed()]) {
        let (base, a, b, c) = place_pose(x, seeds);
        let modes = round_trip(&PoseParam3 { base, a, b, c }, x)?;
        prop_assert!(modes.len() <= 6);
    }

    #[test]
    fn pose_four_chains(x in platform_pose(),
                        seeds in [pose_chain_seed(), pose_chain_seed(), pose_chain_seed(), pose_chain_seed()]) {
        let (base, a, b, c) = place_pose(x, seeds);
        round_trip(&PoseParam4 { base, a, b, c }, x)?;
    }

    #[test]
    fn pose_five_chains(x in platform_pose(),
                        seeds in [pose_chain_seed(), pose_chain_seed(), pose_chain_seed(), pose_chain_seed(), pose_chain_seed()]) {
        let (base, a, b, c) = place_pose(x, seeds);
        round_trip(&PoseParam5 { base, a, b, c }, x)?;
    }

    /// From a guess within a few mm and degrees, `solve` returns a declared mode with its
    /// residual at rounding, or a typed error; and the pose itself whenever the guess is within a
    /// tenth of the way to any other mode and well-conditioned too (Gauss–Newton's basins are not
    /// balls: near a singularity a neighbouring mode can be less than a mm away, and a guess
    /// towards it may be sent anywhere).
    #[test]
    fn solve_from_a_nearby_guess(x in platform_pose(), seeds in [pose_chain_seed(), pose_chain_seed(), pose_chain_seed()],
                                 offset in (-3.0..3.0f64, -3.0..3.0f64, -0.03..0.03f64)) {
        let (base, a, b, c) = place_pose(x, seeds);
        let robot = PoseParam3 { base, a, b, c };
        let theta = robot.inverse_kinematics(&x);
        let guess = x + Vector3::new(offset.0, offset.1, offset.2);
        prop_assume!(robot.check_pose(&guess).is_ok());
        let modes = assembly_modes(&robot, &theta).map_err(|e| TestCaseError::fail(format!("{e}")))?;
        // Distances with γ weighted by 100 mm/rad.
        let apart = |m: &Vector3<f64>, n: &Vector3<f64>| {
            let (p, g) = distance(m, n);
            (p * p + (100.0 * g).powi(2)).sqrt()
        };
        let nearest_other = modes
            .iter()
            .map(|m| apart(&m.pose, &x))
            .filter(|d| *d > 1e-6)
            .fold(f64::INFINITY, f64::min);
        let inside = apart(&guess, &x) < 0.1 * nearest_other
            && conditioning(&robot, &x) > 1e-2
            && conditioning(&robot, &guess) > 1e-2;
        let found = match solve(&robot, &theta, &guess) {
            Ok(found) => found,
            Err(e) => {
                prop_assert!(!inside, "{e} from a guess well inside the basin");
                let typed = matches!(
                    e,
                    ForwardError::Kinematics { .. }
                        | ForwardError::RankDeficient { .. }
                        | ForwardError::NoConvergence { .. }
                );
                prop_assert!(typed, "{e:?}");
                return Ok(());
            }
        };
        prop_assert!(found.pose[2] > -PI && found.pose[2] <= PI);
        prop_assert!(found.residual <= 1e-12, "{found:?}");
        prop_assert!(found.iterations <= 30, "{found:?}");
        let listed = modes.iter().any(|m| {
            let (p, g) = distance(&m.pose, &found.pose);
            m.declared && p <= 1e-8 && g <= 1e-10
        });
        prop_assert!(listed, "{found:?} is not a declared mode of {modes:?}");
        if inside {
            let (p, g) = distance(&found.pose, &x);
            prop_assert!(p <= 1e-9 && g <= 1e-11, "{found:?} vs {x}");
            prop_assert!(found.iterations <= 12, "{found:?}");
        }
    }
}

/// R0 at θ = IK(centroid): exactly one mode, the centroid, declared.
#[test]
fn r0_at_its_centroid_has_one_mode() {
    let theta = R0.inverse_kinematics(&R0::CENTROID);
    let modes = assembly_modes(&R0, &theta).unwrap();
    assert_eq!(modes.len(), 1, "{modes:?}");
    assert!((modes[0].pose - R0::CENTROID).norm() < 1e-10, "{modes:?}");
    assert!(modes[0].declared);
    assert_eq!(modes[0].elbows, [Elbow::Left; 3]);
}

/// R0's first two chains (a five-bar) at the same θ: two modes, the centroid and its mirror
/// image across the line through the elbows `B_0 B_1`. Both are declared: the mirror image
/// keeps each elbow on its side of its own line `A_i → C` (checked below from the geometry).
#[test]
fn the_five_bar_of_r0_has_two_modes_there() {
    let theta = FiveBar.inverse_kinematics(&R0::CENTROID);
    let modes = assembly_modes(&FiveBar, &theta).unwrap();
    println!("five-bar modes at θ = IK(centroid): {modes:?}");
    assert_eq!(modes.len(), 2, "{modes:?}");
    let b = FiveBar.passive_joints(&R0::CENTROID);
    // The reflection of C across the line B_0 B_1.
    let (d, v) = ((b[1] - b[0]).normalize(), R0::CENTROID - b[0]);
    let mirror = b[0] + d * (2.0 * v.dot(&d)) - v;
    for target in [R0::CENTROID, mirror] {
        assert!(modes.iter().any(|m| (m.pose - target).norm() < 1e-9), "{target} in {modes:?}");
    }
    for m in &modes {
        assert!(m.declared);
        assert!(ik_gap(&FiveBar, &theta, &m.pose) < 1e-12);
    }
}

/// R1 at θ = IK(0): the home pose and a second declared mode at γ ≈ −83.27°, nothing else.
#[test]
fn r1_at_home_has_its_two_modes() {
    let theta = R1.inverse_kinematics(&Vector3::zeros());
    let modes = assembly_modes(&R1, &theta).unwrap();
    for m in &modes {
        println!("R1 mode: {:?} γ = {:.4}°", m.pose.as_slice(), m.pose.z.to_degrees());
    }
    assert_eq!(modes.len(), 2, "{modes:?}");
    assert!(modes.iter().any(|m| m.pose.norm() < 1e-10 && m.declared));
    let other = modes.iter().find(|m| m.pose.norm() > 1e-3).unwrap();
    assert!((other.pose.z.to_degrees() + 83.27).abs() < 0.005, "{other:?}");
    assert!(other.declared && closure(&R1, &theta, &other.pose) < 1e-12);
    // Declared modes come first, then by γ: the −83.27° mode, then home.
    assert!(modes[0].pose.z < modes[1].pose.z);
}

/// R2 (four chains) at θ = IK(0): the home pose is a declared mode, and every mode closes all
/// four loops.
#[test]
fn r2_at_home() {
    let theta = R2.inverse_kinematics(&Vector3::zeros());
    let modes = assembly_modes(&R2, &theta).unwrap();
    println!("R2 modes at θ = IK(0): {modes:?}");
    assert!(modes.iter().any(|m| m.pose.norm() < 1e-10 && m.declared));
    for m in &modes {
        assert!(closure(&R2, &theta, &m.pose) <= 1e-9);
    }
}

/// No pose closes the loops: an empty list, not an error.
#[test]
fn no_closing_pose_is_an_empty_list() {
    // Elbows 800 mm apart with 200 mm distal links.
    let theta = SVector::<f64, 3>::new(PI, 0.0, PI / 2.0);
    assert!(assembly_modes(&R0, &theta).unwrap().is_empty());
    // R2 with one encoder off by 1e-3 rad: four circles no longer share a pose.
    let mut theta = R2.inverse_kinematics(&Vector3::new(5.0, 8.0, -0.1));
    theta[2] += 1e-3;
    assert!(assembly_modes(&R2, &theta).unwrap().is_empty());
}

/// The typed errors of both functions, and their messages.
#[test]
fn errors_are_typed() {
    let nan = SVector::<f64, 3>::new(0.0, f64::NAN, 0.0);
    assert_eq!(assembly_modes(&R1, &nan), Err(ForwardError::NonFiniteInput));
    assert_eq!(solve(&R1, &nan, &Vector3::zeros()), Err(ForwardError::NonFiniteInput));
    let theta = R1.inverse_kinematics(&Vector3::zeros());
    let inf = Vector3::new(f64::INFINITY, 0.0, 0.0);
    assert_eq!(solve(&R1, &theta, &inf), Err(ForwardError::NonFiniteInput));
    // A guess out of reach.
    let far = Vector3::new(1000.0, 0.0, 0.0);
    assert!(matches!(
        solve(&R1, &theta, &far),
        Err(ForwardError::Kinematics { iteration: 0, error: KinematicsError::Unreachable { .. } })
    ));
    // Invalid run-time geometry.
    let bad = Param3 {
        base: [[0.0, 0.0], [400.0, 0.0], [200.0, 300.0]],
        a: [200.0, -1.0, 200.0],
        b: [200.0; 3],
    };
    let t = SVector::<f64, 3>::zeros();
    assert_eq!(assembly_modes(&bad, &t), Err(ForwardError::InvalidGeometry { chain: 1 }));
    assert_eq!(
        solve(&bad, &t, &Vector2::new(200.0, 100.0)),
        Err(ForwardError::InvalidGeometry { chain: 1 })
    );
    // A continuum: both chains of a five-bar on one base with equal angles and links.
    let twin = Param2 { base: [[0.0, 0.0], [0.0, 0.0]], a: [150.0, 150.0], b: [120.0, 120.0] };
    let t = SVector::<f64, 2>::new(0.3, 0.3);
    assert_eq!(assembly_modes(&twin, &t), Err(ForwardError::Degenerate));
    // Every message is a sentence.
    let errors = [
        ForwardError::NonFiniteInput,
        ForwardError::InvalidGeometry { chain: 1 },
        ForwardError::Kinematics { iteration: 2, error: KinematicsError::NonFiniteResult },
        ForwardError::RankDeficient { iteration: 3, measure: 1e-12 },
        ForwardError::NoConvergence { iterations: MAX_ITERATIONS, step: 1e-3, residual: 0.1 },
        ForwardError::Degenerate,
        ForwardError::RootFinding,
    ];
    for e in errors {
        let text = e.to_string();
        assert!(text.len() > 20 && !text.ends_with('.'), "{text}");
    }
    let source = std::error::Error::source(&errors[2]).map(|s| s.to_string());
    assert_eq!(source, Some(KinematicsError::NonFiniteResult.to_string()));
}

/// A pose robot whose elbow triangle is a translated copy of its platform, all distal links
/// equal: the platform can circle about without turning, so the modes are a continuum.
#[test]
fn a_translating_platform_is_degenerate() {
    let c = [[0.0, 60.0], [-52.0, -30.0], [52.0, -30.0]];
    let theta: [f64; 3] = [1.9, -2.3, 0.4];
    let a = [200.0; 3];
    // B_i = c_i + (10, 20): choose A_i so that B_i(θ_i) lands there.
    let base: [[f64; 2]; 3] = std::array::from_fn(|i| {
        [c[i][0] + 10.0 - a[i] * theta[i].cos(), c[i][1] + 20.0 - a[i] * theta[i].sin()]
    });
    let robot = PoseParam3 { base, a, b: [150.0; 3], c };
    let t = SVector::<f64, 3>::from(theta);
    assert_eq!(assembly_modes(&robot, &t), Err(ForwardError::Degenerate));
}

/// A singular guess: `solve` names the iterate and what is wrong there.
#[test]
fn a_singular_guess_is_reported() {
    // R0 at a point where chain 0 is stretched straight: |C − A_0| = a + b.
    let x = Vector2::new(400.0 * 0.6, 400.0 * 0.8);
    let theta = R0.inverse_kinematics(&R0::CENTROID);
    let err = solve(&R0, &theta, &x).unwrap_err();
    assert!(
        matches!(
            err,
            ForwardError::Kinematics {
                iteration: 0,
                error: KinematicsError::Singular { chain: 0, .. }
            }
        ),
        "{err:?}"
    );
}

/// The least-squares pose of a redundant robot by the test's own Gauss–Newton: the Jacobian of
/// `θ(x)` by central differences of `inverse_kinematics` (not the generated `J` or
/// `forward_step`), the step by SVD.
fn least_squares<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    theta: &SVector<f64, N>,
    mut x: SVector<f64, M>,
) -> SVector<f64, M> {
    let r = |x: &SVector<f64, M>| (theta - robot.inverse_kinematics(x)).map(wrap);
    for _ in 0..60 {
        let mut j = DMatrix::<f64>::zeros(N, M);
        for k in 0..M {
            let h = if k < 2 { 1e-4 } else { 1e-6 };
            let mut e = SVector::<f64, M>::zeros();
            e[k] = h;
            // dθ/dx = −dr/dx.
            let d = (r(&(x - e)) - r(&(x + e))) / (2.0 * h);
            for i in 0..N {
                j[(i, k)] = d[i];
            }
        }
        let rv = DVector::from_iterator(N, r(&x).iter().copied());
        let step = j.svd(true, true).solve(&rv, 1e-300).unwrap();
        for k in 0..M {
            x[k] += step[k];
        }
    }
    x
}

/// A 1e-3 rad error on one encoder of a redundant robot: `solve` returns the least-squares pose
/// and its residual, checked against the test's own minimisation and against the first-order
/// prediction `ρ ≈ |e| √N_ii` with `N = I − J J⁺`.
fn bad_encoder<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    x: SVector<f64, M>,
    encoder: usize,
) where
    kinegen::nalgebra::Const<M>: kinegen::task::TaskDim,
{
    let mut theta = robot.inverse_kinematics(&x);
    theta[encoder] += 1e-3;
    let found = solve(robot, &theta, &x).unwrap();
    let oracle = least_squares(robot, &theta, x);
    let (p, g) = distance(&found.pose, &oracle);
    assert!(p <= 1e-8 && g <= 1e-10, "{found:?} vs {oracle}");
    // The residual at the oracle's pose, computed here.
    let rho = (theta - robot.inverse_kinematics(&oracle)).map(wrap).norm();
    assert!((found.residual - rho).abs() <= 1e-9 * rho, "{} vs {rho}", found.residual);
    assert!((residual(robot, &theta, &found.pose) - found.residual).abs() <= 1e-15);
    // First order: ρ = |e| √N_ii, N = I − J J⁺ at x. The second-order terms are about
    // |H| |δx|² ≈ 1e-6 of |e| here.
    let j: SMatrix<f64, N, M> = robot.jacobian(&x);
    let jd = DMatrix::from_fn(N, M, |r, c| j[(r, c)]);
    let pinv = jd.clone().pseudo_inverse(1e-15).unwrap();
    let projector = DMatrix::<f64>::identity(N, N) - &jd * pinv;
    let predicted = 1e-3 * projector[(encoder, encoder)].sqrt();
    assert!((rho - predicted).abs() <= 1e-2 * predicted, "{rho} vs {predicted}");
    assert!(rho > 1e-5, "the inconsistency shows in the residual: {rho}");
    println!(
        "bad encoder {encoder}: ρ = {rho:.6e} rad (first order {predicted:.6e}), {} steps",
        found.iterations
    );
}

#[test]
fn redundant_robots_give_the_least_squares_pose() {
    for encoder in 0..4 {
        bad_encoder(&R2, Vector3::new(5.0, 8.0, -0.1), encoder);
    }
    let robot = {
        let c = Vector2::new(20.0, -10.0);
        let seeds = [
            [0.2, 0.7, 0.4, 0.1],
            [0.5, 0.3, 0.6, 0.35],
            [0.8, 0.9, 0.5, 0.6],
            [0.4, 0.1, 0.3, 0.85],
        ];
        let (base, a, b) = point_geometry(c, seeds);
        (Param4 { base, a, b }, c)
    };
    for encoder in 0..4 {
        bad_encoder(&robot.0, robot.1, encoder);
    }
    let x = Vector3::new(-15.0, 12.0, 0.2);
    let seeds: [PoseChainSeed; 5] = [
        ([0.2, 0.7, 0.4, 0.1], [0.1, 0.9]),
        ([0.5, 0.3, 0.6, 0.3], [0.8, 0.7]),
        ([0.8, 0.9, 0.5, 0.5], [0.9, 0.2]),
        ([0.4, 0.1, 0.3, 0.7], [0.3, 0.1]),
        ([0.6, 0.5, 0.7, 0.9], [0.5, 0.5]),
    ];
    let (base, a, b, c) = place_pose(x, seeds);
    for encoder in 0..5 {
        bad_encoder(&PoseParam5 { base, a, b, c }, x, encoder);
    }
}

/// `wrap_angle` lands in `(−π, π]` and differs from its input by a multiple of 2π.
#[test]
fn wrap_angle_is_half_open() {
    assert_eq!(wrap_angle(PI), PI);
    assert_eq!(wrap_angle(-PI), PI);
    assert_eq!(wrap_angle(0.0), 0.0);
    assert_eq!(wrap_angle(3.0 * PI), PI);
    for k in -2000..2000 {
        let a = k as f64 * 0.0137 + 1e-3 * (k as f64).sin();
        let w = wrap_angle(a);
        assert!(w > -PI && w <= PI, "{a} -> {w}");
        let turns = (a - w) / TAU;
        assert!((turns - turns.round()).abs() < 1e-9, "{a} -> {w}");
    }
}

/// Assembly modes of the pose robot at γ = π exactly, both sides of the cut.
#[test]
fn the_cut_at_pi() {
    let seeds: [PoseChainSeed; 3] = [
        ([0.3, 0.6, 0.5, 0.1], [0.2, 0.8]),
        ([0.7, 0.4, 0.4, 0.45], [0.9, 0.3]),
        ([0.5, 0.5, 0.6, 0.75], [0.4, 0.1]),
    ];
    for gamma in [PI, -PI, PI - 1e-12, -PI + 1e-12] {
        let x = Vector3::new(10.0, -5.0, gamma);
        let (base, a, b, c) = place_pose(x, seeds);
        let robot = PoseParam3 { base, a, b, c };
        let theta = robot.inverse_kinematics(&x);
        let modes = assembly_modes(&robot, &theta).unwrap();
        assert!(
            modes.iter().any(|m| m.declared
                && distance(&m.pose, &x).0 < 1e-9
                && distance(&m.pose, &x).1 < 1e-9),
            "γ = {gamma}: {modes:?}"
        );
        let found = solve(&robot, &theta, &Vector3::new(11.0, -4.0, gamma - 0.01)).unwrap();
        assert!(distance(&found.pose, &x).1 < 1e-12 && found.pose.z > -PI && found.pose.z <= PI);
    }
}
