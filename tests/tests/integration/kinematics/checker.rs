//! `kinegen::testing::check_derivatives`: no false alarm on correct robots near the edges of
//! their workspace, and planted bugs are still reported.
//!
//! Poses: within 1e-6 to 1e-3 mm (log-uniform) of the outer edge `|P_i − A_i| = a_i + b_i` or the
//! inner edge `|a_i − b_i|` of one chain's annulus (the base joint itself when `a_i = b_i`), on
//! R0, its copy `Reference`, R1, R2 and random `Param3`/`Param4`/`PoseParam3..5` robots (one chain
//! with links of 20 to 300 mm placed near its edge, the others by `sample::place`); for the fixed
//! robots also an eighth across the workspace. No pose is closer than 0.9e-6 mm to any edge.
//! Every pose is checked alone (a false alarm names its pose) and in one list per robot.
//!
//! Count: `KINEGEN_POSES / 25` per robot (default 4,000: 33,000 poses in all, about 5 s in a debug
//! build; raise it for a soak run, e.g. `KINEGEN_POSES=25000000 cargo test --release -p
//! kinegen-tests --test integration -- kinematics::checker` checks 10⁶ per robot). Seed: `KINEGEN_SEED` (default fixed, so a
//! failure reproduces).

use kinegen::nalgebra::{SMatrix, SVector, Vector2, Vector3};
use kinegen::reference::{R0, R1, R2};
use kinegen::testing::{check_derivatives, DerivativeReport, TOLERANCE};
use kinegen::{ChainGeometry, ParallelRobot, Real};
use kinegen_tests::forward::{Edits, Forwarding};
use kinegen_tests::robots::{Param3, Param4, PoseParam3, PoseParam4, PoseParam5, Reference};
use kinegen_tests::sample::{self, SplitMix};

fn env_count(name: &str, default: u64) -> u64 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// Poses per robot.
fn poses_per_robot() -> usize {
    (env_count("KINEGEN_POSES", 100_000) / 25) as usize
}

/// The test poses' randomness: the crate's SplitMix64, seeded per stream (`KINEGEN_SEED` moves
/// every stream), with the draws this file needs on top.
struct Rng(SplitMix);

impl std::ops::Deref for Rng {
    type Target = SplitMix;
    fn deref(&self) -> &SplitMix {
        &self.0
    }
}

impl std::ops::DerefMut for Rng {
    fn deref_mut(&mut self) -> &mut SplitMix {
        &mut self.0
    }
}

impl Rng {
    fn new(stream: u64) -> Self {
        Rng(SplitMix(
            env_count("KINEGEN_SEED", 0x5eed_cafe) ^ stream.wrapping_mul(0x9e37_79b9_7f4a_7c15),
        ))
    }
    /// Log-uniform in `[1e-6, 1e-3]` mm.
    fn edge_distance(&mut self) -> f64 {
        10f64.powf(self.range(-6.0, -3.0))
    }
    /// A link length, log-uniform in `[20, 300]` mm (so one chain's links can differ 15-fold).
    fn link(&mut self) -> f64 {
        10f64.powf(self.range(20f64.log10(), 300f64.log10()))
    }
    fn angle(&mut self) -> f64 {
        self.range(-std::f64::consts::PI, std::f64::consts::PI)
    }
}

/// Where a pose was put, for failure messages (read through `Debug` only).
#[derive(Copy, Clone, Debug)]
#[allow(dead_code)]
enum Near {
    /// Within `by` mm of chain `chain`'s outer edge.
    Outer { chain: usize, by: f64 },
    /// Within `by` mm of chain `chain`'s inner edge (its base joint when `a = b`).
    Inner { chain: usize, by: f64 },
    /// Anywhere in the workspace.
    Anywhere,
}

/// The base-to-attachment distance `by` mm inside chain `c`'s annulus, from the chosen edge.
fn distance(c: &ChainGeometry, outer: bool, by: f64) -> f64 {
    if outer {
        c.proximal + c.distal - by
    } else {
        (c.proximal - c.distal).abs() + by
    }
}

/// Poses closer than this (mm) to any chain's edge are not drawn: the band under test is 1e-6 to
/// 1e-3 mm (a point near one chain's edge, e.g. next to R0's base joint, can come arbitrarily
/// close to another chain's edge).
const MIN_EDGE_DISTANCE: f64 = 0.9e-6;

/// The distance (mm) from the pose to the nearest annulus edge of any chain.
fn edge_distance<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
) -> f64 {
    let ends = robot.attachment_points(x);
    robot
        .chains()
        .iter()
        .zip(&ends)
        .map(|(c, p)| {
            let d = (p - Vector2::from(c.base)).norm();
            (d - (c.proximal - c.distal).abs()).min(c.proximal + c.distal - d)
        })
        .fold(f64::INFINITY, f64::min)
}

/// The pose `(C, γ)` as an `M`-vector.
fn pose<const M: usize>(c: Vector2<f64>, gamma: f64) -> SVector<f64, M> {
    SVector::from_fn(|k, _| [c.x, c.y, gamma][k])
}

/// `R(γ) c`.
fn rotate(gamma: f64, c: [f64; 2]) -> Vector2<f64> {
    let (s, co) = gamma.sin_cos();
    Vector2::new(co * c[0] - s * c[1], s * c[0] + co * c[1])
}

/// Poses of a robot with fixed geometry, near its chains' edges (by rejection: a point near one
/// chain's edge that another chain cannot reach is drawn again) and across its workspace.
fn fixed_robot_poses<R, const N: usize, const M: usize>(
    robot: &R,
    count: usize,
    rng: &mut Rng,
) -> Vec<(SVector<f64, M>, Near)>
where
    R: ParallelRobot<N, M>,
{
    let chains = robot.chains();
    let reach = chains.iter().map(|c| c.proximal + c.distal).fold(0.0, f64::max);
    let (lo, hi) = chains.iter().fold(([f64::MAX; 2], [f64::MIN; 2]), |(lo, hi), c| {
        ([lo[0].min(c.base[0]), lo[1].min(c.base[1])], [hi[0].max(c.base[0]), hi[1].max(c.base[1])])
    });
    let mut out = Vec::with_capacity(count);
    let mut attempts = 0usize;
    while out.len() < count {
        attempts += 1;
        assert!(attempts < 1000 * count + 100_000, "too few reachable poses near the edges");
        let gamma = if M == 3 { rng.range(-0.5, 0.5) } else { 0.0 };
        let kind = rng.bits() % 8;
        let (x, near) = if kind == 0 {
            let c = Vector2::new(
                rng.range(lo[0] - reach, hi[0] + reach),
                rng.range(lo[1] - reach, hi[1] + reach),
            );
            (pose::<M>(c, gamma), Near::Anywhere)
        } else {
            let i = (rng.bits() % N as u64) as usize;
            let by = rng.edge_distance();
            let outer = kind < 4;
            let ch = &chains[i];
            let dir = rng.angle();
            let d = distance(ch, outer, by);
            let p = Vector2::new(ch.base[0] + d * dir.cos(), ch.base[1] + d * dir.sin());
            let c = p - ch.platform.map_or(Vector2::zeros(), |c| rotate(gamma, c));
            let near =
                if outer { Near::Outer { chain: i, by } } else { Near::Inner { chain: i, by } };
            (pose::<M>(c, gamma), near)
        };
        if robot.check_pose(&x).is_ok() && edge_distance(robot, &x) >= MIN_EDGE_DISTANCE {
            out.push((x, near));
        }
    }
    out
}

/// Checks every pose on its own (so a failure names its pose), then all at once; panics on a
/// false alarm and returns the aggregate report.
fn check_all<R, const N: usize, const M: usize>(
    name: &str,
    robot: &R,
    poses: &[(SVector<f64, M>, Near)],
) -> DerivativeReport
where
    R: ParallelRobot<N, M>,
{
    let mut failures = Vec::new();
    for (x, near) in poses {
        let r = check_derivatives(robot, std::slice::from_ref(x));
        if !r.passed() {
            failures.push(format!("{x:?} ({near:?}): {r}"));
        }
    }
    assert!(
        failures.is_empty(),
        "{name}: {} false alarms in {} poses, e.g.\n{}",
        failures.len(),
        poses.len(),
        failures.iter().take(10).cloned().collect::<Vec<_>>().join("\n")
    );
    let xs: Vec<_> = poses.iter().map(|p| p.0).collect();
    let report = check_derivatives(robot, &xs);
    assert!(report.passed(), "{name}: {report}");
    report
}

/// The aggregate of many single-robot reports (for robots whose geometry changes per pose).
#[derive(Default)]
struct Tally {
    poses: usize,
    resolution: f64,
}

impl Tally {
    fn add(&mut self, r: &DerivativeReport) {
        self.poses += r.poses;
        self.resolution = self.resolution.max(r.resolution);
    }
    fn print(&self, name: &str) {
        eprintln!("{name}: {} poses, no false alarm, resolution {:e}", self.poses, self.resolution);
    }
}

fn print(name: &str, r: &DerivativeReport) {
    let mut t = Tally::default();
    t.add(r);
    t.print(name);
}

#[test]
fn no_false_alarm_on_r0_near_its_edges_and_base_joints() {
    let poses = fixed_robot_poses(&R0, poses_per_robot(), &mut Rng::new(0));
    print("R0", &check_all("R0", &R0, &poses));
    // The test robots' copy of R0 (a separate expansion of the same declaration).
    print("Reference", &check_all("Reference", &Reference, &poses[..poses.len() / 4]));
}

#[test]
fn no_false_alarm_on_r1_near_its_edges() {
    let poses = fixed_robot_poses(&R1, poses_per_robot(), &mut Rng::new(1));
    print("R1", &check_all("R1", &R1, &poses));
}

#[test]
fn no_false_alarm_on_r2_near_its_edges() {
    let poses = fixed_robot_poses(&R2, poses_per_robot(), &mut Rng::new(2));
    print("R2", &check_all("R2", &R2, &poses));
}

/// A point-robot chain with its attachment point `p` `by` mm inside an edge of its annulus, in
/// a random direction; for the inner edge, half the time with `a = b`, so that `p` is next to the
/// base joint. Returns `(base, a, b, near)`.
fn edge_chain(p: Vector2<f64>, chain: usize, rng: &mut Rng) -> ([f64; 2], f64, f64, Near) {
    let a = rng.link();
    let outer = rng.coin();
    let b = if !outer && rng.coin() { a } else { rng.link() };
    let by = rng.edge_distance();
    let d = if outer { a + b - by } else { (a - b).abs() + by };
    let dir = rng.angle();
    let near = if outer { Near::Outer { chain, by } } else { Near::Inner { chain, by } };
    ([p.x - d * dir.cos(), p.y - d * dir.sin()], a, b, near)
}

fn seeds<const N: usize>(rng: &mut Rng) -> [sample::ChainSeed; N] {
    std::array::from_fn(|_| std::array::from_fn(|_| rng.unit()))
}

/// `Param3` and `Param4` (runtime geometry, both elbow sides): a random robot per pose, with the
/// other chains placed by `sample::place` (interior angle 30° to 150°).
#[test]
fn no_false_alarm_on_random_point_robots_near_an_edge() {
    let mut rng = Rng::new(3);
    let (mut t3, mut t4) = (Tally::default(), Tally::default());
    for n in 0..poses_per_robot() {
        let c = Vector2::new(rng.range(-100.0, 100.0), rng.range(-100.0, 100.0));
        let mut r3: Param3 = sample::param3(c, seeds(&mut rng));
        let i = n % 3;
        let near;
        (r3.base[i], r3.a[i], r3.b[i], near) = edge_chain(c, i, &mut rng);
        t3.add(&check_all("Param3", &r3, &[(c, near)]));
        let mut r4: Param4 = sample::param4(c, seeds(&mut rng));
        let i = n % 4;
        let near;
        (r4.base[i], r4.a[i], r4.b[i], near) = edge_chain(c, i, &mut rng);
        t4.add(&check_all("Param4", &r4, &[(c, near)]));
    }
    t3.print("Param3");
    t4.print("Param4");
}

/// `PoseParam3`, `PoseParam4` and `PoseParam5` (runtime geometry and attachments): a random robot
/// per pose, placed by `sample::place_pose`, one chain's base moved to put it near an edge.
#[test]
fn no_false_alarm_on_random_pose_robots_near_an_edge() {
    let mut rng = Rng::new(4);
    let mut tally = [Tally::default(), Tally::default(), Tally::default()];
    for n in 0..poses_per_robot() {
        let x =
            Vector3::new(rng.range(-100.0, 100.0), rng.range(-100.0, 100.0), rng.range(-1.0, 1.0));
        let s: [sample::PoseChainSeed; 5] = std::array::from_fn(|_| {
            (std::array::from_fn(|_| rng.unit()), [rng.unit(), rng.unit()])
        });
        let (mut base, mut a, mut b, c) = sample::place_pose(x, s);
        // Chain 0, 1 or 2, so that it is in all three robots.
        let i = n % 3;
        let p = Vector2::new(x.x, x.y) + rotate(x.z, c[i]);
        let near;
        (base[i], a[i], b[i], near) = edge_chain(p, i, &mut rng);
        let case = [(x, near)];
        macro_rules! robot {
            ($t:ident) => {
                $t {
                    base: std::array::from_fn(|j| base[j]),
                    a: std::array::from_fn(|j| a[j]),
                    b: std::array::from_fn(|j| b[j]),
                    c: std::array::from_fn(|j| c[j]),
                }
            };
        }
        tally[0].add(&check_all("PoseParam3", &robot!(PoseParam3), &case));
        tally[1].add(&check_all("PoseParam4", &robot!(PoseParam4), &case));
        tally[2].add(&check_all("PoseParam5", &PoseParam5 { base, a, b, c }, &case));
    }
    for (t, name) in tally.iter().zip(["PoseParam3", "PoseParam4", "PoseParam5"]) {
        t.print(name);
    }
}

// ---------------------------------------------------------------------------------------------
// Planted bugs: a correct robot wrapped in a hand-written impl of the trait that perturbs one
// result (`kinegen_tests::forward`).

/// What the wrapper changes.
#[derive(Copy, Clone, Debug)]
enum Plant {
    /// `J` (in both `jacobian` and `jacobian_and_hessian`) times `1 + rel`.
    Jacobian(f64),
    /// One entry `J[(i, k)]` times `1 + rel`.
    JacobianEntry(usize, usize, f64),
    /// `H` (in both `hessian` and `jacobian_and_hessian`) times `1 + rel`.
    Hessian(f64),
    /// One entry `H[k][(i, p)]` times `1 + rel` (a wrong term in one second derivative).
    HessianEntry(usize, usize, usize, f64),
    /// `jacobian` alone (not `jacobian_and_hessian`) shifted by `rel` times its first row.
    JacobianAlone(f64),
}

fn scaled<T: Real>(v: T, rel: f64) -> T {
    v * kinegen::nalgebra::convert::<f64, T>(1.0 + rel)
}

impl Edits for Plant {
    fn jacobian<T: Real, const N: usize, const M: usize>(
        &self,
        mut j: SMatrix<T, N, M>,
        alone: bool,
    ) -> SMatrix<T, N, M> {
        match *self {
            Plant::Jacobian(rel) => j = j.map(|v| scaled(v, rel)),
            Plant::JacobianEntry(i, k, rel) => j[(i, k)] = scaled(j[(i, k)], rel),
            Plant::JacobianAlone(rel) if alone => {
                let row = j.row(0).into_owned();
                for i in 0..N {
                    for k in 0..M {
                        j[(i, k)] += row[k] * kinegen::nalgebra::convert::<f64, T>(rel);
                    }
                }
            }
            _ => {}
        }
        j
    }
    fn hessian<T: Real, const N: usize, const M: usize>(
        &self,
        mut h: [SMatrix<T, N, M>; M],
    ) -> [SMatrix<T, N, M>; M] {
        match *self {
            Plant::Hessian(rel) => h = h.map(|m| m.map(|v| scaled(v, rel))),
            Plant::HessianEntry(k, i, p, rel) => h[k][(i, p)] = scaled(h[k][(i, p)], rel),
            _ => {}
        }
        h
    }
}

/// Each plant on R0 and R2 at edge poses: the aggregate report fails, and every pose where the
/// planted error exceeds twice the stated resolution plus the tolerance catches it.
#[test]
fn planted_bugs_are_reported() {
    fn run<R: ParallelRobot<N, M> + Copy, const N: usize, const M: usize>(
        name: &str,
        robot: R,
        plants: &[Plant],
        seed: u64,
    ) {
        let count = (poses_per_robot() / 4).max(200);
        let poses = fixed_robot_poses(&robot, count, &mut Rng::new(seed));
        let xs: Vec<_> = poses.iter().map(|p| p.0).collect();
        for &plant in plants {
            let bad = Forwarding { robot, edits: plant };
            let report = check_derivatives(&bad, &xs);
            assert!(!report.passed(), "{name} {plant:?} went unnoticed: {report}");
            let mut caught = 0;
            let mut must = 0;
            for (x, near) in &poses {
                let r = check_derivatives(&bad, std::slice::from_ref(x));
                let rel = match plant {
                    Plant::Jacobian(rel) | Plant::Hessian(rel) | Plant::JacobianAlone(rel) => rel,
                    _ => 0.0,
                };
                if !r.passed() {
                    caught += 1;
                } else {
                    assert!(
                        rel <= 2.0 * r.resolution + TOLERANCE,
                        "{name} {plant:?} missed at {x:?} ({near:?}): {r}"
                    );
                }
                if rel > 2.0 * r.resolution + TOLERANCE {
                    must += 1;
                }
            }
            eprintln!("{name} {plant:?}: caught at {caught} of {} poses ({must} guaranteed by the resolution)", poses.len());
        }
    }
    let plants = [
        Plant::Jacobian(1e-4),
        Plant::JacobianEntry(1, 0, 1e-4),
        Plant::Hessian(1e-4),
        Plant::HessianEntry(0, 1, 1, 1e-4),
        Plant::HessianEntry(1, 2, 1, 1e-4),
        Plant::JacobianAlone(1e-4),
    ];
    run("R0", R0, &plants, 10);
    run("R2", R2, &plants, 12);
}

#[test]
fn an_empty_pose_list_is_not_a_pass() {
    let r = check_derivatives(&R0, &[]);
    assert!(!r.passed());
    assert_eq!(r.poses, 0);
    assert!(r.worst() >= 1e-6, "`report.worst() < 1e-6` must not read as a pass: {r:?}");
    assert!(r.to_string().contains("no poses"), "{r}");
}

#[test]
fn a_pose_outside_the_workspace_is_an_infinite_error() {
    let r = check_derivatives(&R0, &[Vector2::new(1000.0, 0.0)]);
    assert!(!r.passed());
    assert_eq!(r.worst(), f64::INFINITY);
    assert_eq!(r.worst_pose, Some(0));
    // On the edge itself (chain 0 stretched), or a rounding error away from it: not
    // differentiable, or not to double precision.
    for by in [0.0, 1e-12] {
        let d = 400.0 - by;
        let x = Vector2::new(d * 30f64.to_radians().cos(), d * 30f64.to_radians().sin());
        let r = check_derivatives(&R0, &[x, R0::CENTROID]);
        assert!(!r.passed(), "{r}");
        assert_eq!((r.unresolved, r.worst(), r.worst_pose), (1, f64::INFINITY, Some(0)), "{r}");
    }
}

#[test]
fn the_centroid_is_resolved_finely() {
    let r = check_derivatives(&R0, &[R0::CENTROID]);
    assert!(r.passed(), "{r}");
    assert!(r.resolution < 1e-9, "{r}");
}
