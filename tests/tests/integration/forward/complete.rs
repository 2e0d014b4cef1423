//! Completeness of `kinegen::forward::assembly_modes` (docs/model.md §10) against an independent
//! oracle: multi-start Newton on the loop equations from many random seeds, for many random pose
//! robots. Every closing pose the oracle finds must be in the list.
//!
//! The oracle shares nothing with the library's method: it solves `d_l = |C + R(γ) c_l − B_l| −
//! b_l = 0` (distances, not squares) by Levenberg–Marquardt with its own analytic Jacobian, from
//! seeds spread uniformly over the box the platform can occupy and over the full turn of `γ`, and
//! keeps what closes every chain to 1e-11. A pose counts as listed when a mode is within 1e-6 mm
//! and 1e-7 rad of it: next to a merge of two modes (one case in a thousand has two modes
//! 0.02 mm apart) the oracle's own solution is only that accurate.
//!
//! Size: `KINEGEN_FORWARD_CASES` robots (default 50) × `KINEGEN_FORWARD_SEEDS` seeds each
//! (default 100), about a second in a debug build. The full run:
//! `KINEGEN_FORWARD_CASES=1000 KINEGEN_FORWARD_SEEDS=500 cargo test --release -p kinegen-tests
//! --test integration -- forward::complete --nocapture`.

use std::f64::consts::{PI, TAU};

use kinegen::forward::assembly_modes;
use kinegen::nalgebra::{Matrix3, SVector, Vector2, Vector3};
use kinegen::ParallelRobot;
use kinegen_tests::robots::{PoseParam3, PoseParam4};
use kinegen_tests::sample::{place_pose, PoseChainSeed};

fn env_count(name: &str, default: usize) -> usize {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

use kinegen_tests::sample::SplitMix as Rng;

/// The loop equations at the measured angles: elbows `B_l`, distal lengths `b_l`, attachments
/// `c_l`.
struct Loops<const N: usize> {
    elbow: [Vector2<f64>; N],
    distal: [f64; N],
    attach: [Vector2<f64>; N],
}

impl<const N: usize> Loops<N> {
    fn new<R: ParallelRobot<N, 3>>(robot: &R, theta: &SVector<f64, N>) -> Self {
        let chains = robot.chains();
        Loops {
            elbow: std::array::from_fn(|l| {
                let c = &chains[l];
                Vector2::new(c.base[0], c.base[1])
                    + c.proximal * Vector2::new(theta[l].cos(), theta[l].sin())
            }),
            distal: std::array::from_fn(|l| chains[l].distal),
            attach: std::array::from_fn(|l| Vector2::from(chains[l].platform.unwrap())),
        }
    }

    /// `d_l` and its gradient `(∂/∂x, ∂/∂y, ∂/∂γ)` per chain.
    fn residuals(&self, x: &Vector3<f64>) -> [(f64, Vector3<f64>); N] {
        let (s, c) = x.z.sin_cos();
        std::array::from_fn(|l| {
            let a = self.attach[l];
            let q = Vector2::new(c * a.x - s * a.y, s * a.x + c * a.y);
            let v = Vector2::new(x.x, x.y) + q - self.elbow[l];
            let d = v.norm();
            let u = v / d;
            (d - self.distal[l], Vector3::new(u.x, u.y, u.x * -q.y + u.y * q.x))
        })
    }

    fn closure(&self, x: &Vector3<f64>) -> f64 {
        self.residuals(x)
            .iter()
            .enumerate()
            .map(|(l, (d, _))| d.abs() / self.distal[l])
            .fold(0.0, f64::max)
    }

    /// Levenberg–Marquardt from `x`, run until the cost stops falling (so a solution is as
    /// accurate as rounding allows, also where two modes are about to merge and convergence is
    /// slow); the pose if it then closes every chain to 1e-11.
    fn newton(&self, mut x: Vector3<f64>) -> Option<Vector3<f64>> {
        let mut lambda = 1e-3;
        let cost = |x: &Vector3<f64>| self.residuals(x).iter().map(|(d, _)| d * d).sum::<f64>();
        let mut current = cost(&x);
        for _ in 0..300 {
            let r = self.residuals(&x);
            let mut g = Matrix3::zeros();
            let mut rhs = Vector3::zeros();
            for (d, grad) in &r {
                g += grad * grad.transpose();
                rhs += grad * *d;
            }
            let damped = g + Matrix3::from_diagonal(&g.diagonal()) * lambda;
            let Some(step) = damped.lu().solve(&rhs) else { break };
            let next = x - step;
            let c = cost(&next);
            if c < current {
                x = next;
                current = c;
                lambda = (lambda * 0.3).max(1e-15);
            } else {
                lambda *= 10.0;
                if lambda > 1e8 {
                    break;
                }
            }
        }
        (self.closure(&x) <= 1e-11).then_some(x)
    }
}

/// What the oracle made of one case.
struct Outcome {
    /// Modes `assembly_modes` listed.
    listed: usize,
    /// Of those, how many the oracle found too (how strong the oracle is).
    rediscovered: usize,
    /// Closing poses the oracle found that are not listed.
    missed: Vec<Vector3<f64>>,
}

/// Runs the oracle on one robot at one θ.
fn check_case<R: ParallelRobot<N, 3>, const N: usize>(
    robot: &R,
    theta: &SVector<f64, N>,
    seeds: usize,
    rng: &mut Rng,
) -> Outcome {
    let modes = assembly_modes(robot, theta).expect("a random robot is not degenerate");
    let loops = Loops::new(robot, theta);
    // The platform's reference point is within b_l + |c_l| of every elbow.
    let reach =
        (0..N).map(|l| loops.distal[l] + loops.attach[l].norm()).fold(f64::INFINITY, f64::min);
    let lo = loops.elbow.iter().fold(Vector2::repeat(f64::INFINITY), |m, b| m.inf(b))
        - Vector2::repeat(reach);
    let hi = loops.elbow.iter().fold(Vector2::repeat(f64::NEG_INFINITY), |m, b| m.sup(b))
        + Vector2::repeat(reach);
    let mut missed: Vec<Vector3<f64>> = Vec::new();
    let mut seen = vec![false; modes.len()];
    for _ in 0..seeds {
        let seed = Vector3::new(rng.range(lo.x, hi.x), rng.range(lo.y, hi.y), rng.range(-PI, PI));
        let Some(x) = loops.newton(seed) else { continue };
        let listed = modes.iter().position(|m| {
            let dp = ((m.pose.x - x.x).powi(2) + (m.pose.y - x.y).powi(2)).sqrt();
            let dg = (m.pose.z - x.z).sin().atan2((m.pose.z - x.z).cos()).abs();
            dp <= 1e-6 && dg <= 1e-7
        });
        match listed {
            Some(k) => seen[k] = true,
            None => {
                let twice = missed.iter().any(|m| {
                    (m.xy() - x.xy()).norm() < 1e-6
                        && (m.z - x.z).sin().atan2((m.z - x.z).cos()).abs() < 1e-7
                });
                if !twice {
                    missed.push(x);
                }
            }
        }
    }
    Outcome { listed: modes.len(), rediscovered: seen.iter().filter(|s| **s).count(), missed }
}

fn seed(rng: &mut Rng) -> PoseChainSeed {
    ([rng.unit(), rng.unit(), rng.unit(), rng.unit()], [rng.unit(), rng.unit()])
}

#[test]
fn multi_start_newton_finds_no_missed_mode() {
    let cases = env_count("KINEGEN_FORWARD_CASES", 50);
    let seeds = env_count("KINEGEN_FORWARD_SEEDS", 100);
    let mut rng = Rng(0x5eed_f0e7_a11d_0de5);
    let mut histogram = [0usize; 7];
    let (mut listed, mut rediscovered) = (0, 0);
    let mut misses = Vec::new();
    for case in 0..cases {
        let x =
            Vector3::new(rng.range(-100.0, 100.0), rng.range(-100.0, 100.0), rng.range(-PI, PI));
        // Three of four cases are 3-RRR (where up to six modes exist), every fourth a 4-RRR.
        let outcome = if case % 4 == 3 {
            let (base, a, b, c) = place_pose(x, std::array::from_fn(|_| seed(&mut rng)));
            let robot = PoseParam4 { base, a, b, c };
            let theta = robot.inverse_kinematics(&x);
            check_case(&robot, &theta, seeds, &mut rng)
        } else {
            let (base, a, b, c) = place_pose(x, std::array::from_fn(|_| seed(&mut rng)));
            let robot = PoseParam3 { base, a, b, c };
            let theta = robot.inverse_kinematics(&x);
            check_case(&robot, &theta, seeds, &mut rng)
        };
        histogram[outcome.listed.min(6)] += 1;
        listed += outcome.listed;
        rediscovered += outcome.rediscovered;
        if !outcome.missed.is_empty() {
            misses.push((case, outcome.missed));
        }
    }
    println!(
        "{cases} cases × {seeds} seeds: modes per case (0..=6) {histogram:?}; the oracle \
         rediscovered {rediscovered} of the {listed} listed modes; {} cases with a missed mode",
        misses.len()
    );
    assert!(misses.is_empty(), "modes the oracle found and assembly_modes did not: {misses:?}");
    assert_eq!(histogram[0], 0, "every case has at least its own pose");
}

/// The `θ` of R1 with the most assembly modes (then the most declared ones, then the modes
/// farthest apart, for a readable figure) over a grid of
/// every actuator angle, `KINEGEN_FORWARD_GRID` steps per turn (default 90: 4°, 729,000 angle
/// triples, a few seconds in a release build), confirmed by the oracle (every listed mode
/// rediscovered from 2000 seeds, nothing missed). Prints the histogram of mode counts.
/// `cargo test --release -p kinegen-tests --test integration -- forward::complete --ignored --nocapture`.
#[test]
#[ignore]
fn most_modes_of_r1() {
    use kinegen::reference::R1;
    let n = env_count("KINEGEN_FORWARD_GRID", 90);
    let mut histogram = [0usize; 7];
    let (mut most_declared, mut best, mut best_key) = (0, Vector3::zeros(), (0, 0, 0.0));
    let at = |i: usize| -PI + TAU * i as f64 / n as f64;
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let theta = Vector3::new(at(i), at(j), at(k));
                let modes = assembly_modes(&R1, &theta).expect("R1 is never degenerate here");
                let declared = modes.iter().filter(|m| m.declared).count();
                histogram[modes.len().min(6)] += 1;
                most_declared = most_declared.max(declared);
                // The closest two modes, in mm with γ weighted by the platform radius (60 mm).
                let mut apart = f64::INFINITY;
                for (a, m) in modes.iter().enumerate() {
                    for o in &modes[..a] {
                        let d = m.pose - o.pose;
                        let dg = d.z.sin().atan2(d.z.cos());
                        apart = apart.min((d.xy().norm_squared() + (60.0 * dg).powi(2)).sqrt());
                    }
                }
                let key = (modes.len(), declared, apart);
                if (key.0, key.1) > (best_key.0, best_key.1)
                    || ((key.0, key.1) == (best_key.0, best_key.1) && key.2 > best_key.2)
                {
                    (best, best_key) = (theta, key);
                }
            }
        }
    }
    println!("R1 over {n}³ actuator angles: modes per θ (0..=6) {histogram:?}; at most {most_declared} declared");
    let modes = assembly_modes(&R1, &best).unwrap();
    println!(
        "most: {} modes ({} declared, {:.1} mm apart) at θ = {:?} rad = {:?}°",
        best_key.0,
        best_key.1,
        best_key.2,
        best.as_slice(),
        best.map(f64::to_degrees).as_slice()
    );
    for m in &modes {
        println!(
            "  {:?} γ = {:.4}° elbows {:?} declared {}",
            m.pose.as_slice(),
            m.pose.z.to_degrees(),
            m.elbows,
            m.declared
        );
    }
    let mut rng = Rng(0x0123_4567_89ab_cdef);
    let outcome = check_case(&R1, &best, 2000, &mut rng);
    println!(
        "oracle: rediscovered {} of {}, missed {:?}",
        outcome.rediscovered, outcome.listed, outcome.missed
    );
    assert!(outcome.missed.is_empty() && outcome.rediscovered == outcome.listed);
}
