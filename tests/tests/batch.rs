//! `kinegen::batch` against the scalar generated functions, on every dispatch path this machine
//! can run (`Batch::forced`): bit for bit (the same IEEE operations in the same order, no
//! contraction, the same libm calls), for the point robot R0 and the pose robot R1.
//! Lengths that are not a multiple of four or eight exercise the tails; poses outside the
//! workspace must come out non-finite exactly where the scalar ones do.

use kinegen::batch::kernel::{
    InverseKinematics, Jacobian, JacobianAndHessian, MomentArms, Stiffness,
};
use kinegen::batch::{Batch, ByEntry, LengthMismatch, Simd};
use kinegen::nalgebra::{Matrix2, Matrix3x2, SMatrix, SVector, Vector2, Vector3};
use kinegen::reference::{R0, R1};
use kinegen::{ParallelRobot, Real};
use kinegen_tests::forward::{Edits, Forwarding};
use kinegen_tests::sample::SplitMix;

/// Every path this machine runs, `Scalar` first.
fn paths() -> Vec<Batch> {
    let paths: Vec<Batch> = Simd::ALL.into_iter().filter_map(Batch::forced).collect();
    assert!(paths.len() >= 2, "scalar and portable are always available");
    paths
}

/// `n` points around R0's workspace, some outside it (unreachable: non-finite results).
fn r0_poses(n: usize) -> Vec<Vector2<f64>> {
    let mut rng = SplitMix(0x5eed_ba7c);
    (0..n).map(|_| Vector2::new(-50.0 + 500.0 * rng.unit(), -50.0 + 450.0 * rng.unit())).collect()
}

/// `n` poses of R1 (x, y within 40 mm, γ within ±0.3 rad).
fn r1_poses(n: usize) -> Vec<Vector3<f64>> {
    let mut rng = SplitMix(0x7e1_u64);
    (0..n)
        .map(|_| {
            Vector3::new(80.0 * rng.unit() - 40.0, 80.0 * rng.unit() - 40.0, 0.6 * rng.unit() - 0.3)
        })
        .collect()
}

/// Bit-for-bit, NaN matching NaN.
fn same_entry(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// [`same_entry`] for every entry.
fn same<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> bool {
    a.iter().zip(b.iter()).all(|(x, y)| same_entry(*x, *y))
}

/// Every kernel of `kinegen::batch::kernel` for `robot` at `poses`, on every path and in both
/// layouts, against its
/// own scalar methods bit for bit: per pose, and by entry at the index the batch's
/// documentation gives (the formulas below are the documented ones, not the implementation's).
/// With `j_calls`, also that each `J` batch evaluated the robot's `jacobian` once per pose
/// (`j_calls` counting them).
fn batches_match<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    poses: &[SVector<f64, M>],
    j_calls: Option<&std::cell::Cell<usize>>,
) {
    let n = poses.len();
    let k = SVector::<f64, N>::from_fn(|i, _| 1.0e4 + 1.0e3 * i as f64);
    let taus: Vec<_> = (0..n)
        .map(|p| SVector::<f64, N>::from_fn(|i, _| 40.0 * (i as f64 - 1.0) + p as f64))
        .collect();
    let counted = |run: &mut dyn FnMut(), what: &str| {
        j_calls.inspect(|c| c.set(0));
        run();
        if let Some(c) = j_calls {
            assert_eq!(c.get(), n, "J evaluations ({what})");
        }
    };
    for batch in paths() {
        let path = format!("{:?}", batch.simd());
        // Per pose.
        let (mut theta, mut r) = (vec![SVector::zeros(); n], vec![SVector::zeros(); n]);
        let mut j = vec![SMatrix::zeros(); n];
        let mut jh = vec![(SMatrix::zeros(), [SMatrix::zeros(); M]); n];
        let mut ks = vec![SMatrix::zeros(); n];
        batch.run(robot, InverseKinematics, poses, &mut theta).unwrap();
        batch.run(robot, MomentArms, poses, &mut r).unwrap();
        counted(&mut || batch.run(robot, Jacobian, poses, &mut j).unwrap(), &path);
        batch.run(robot, JacobianAndHessian, poses, &mut jh).unwrap();
        batch.run(robot, Stiffness, (poses, &taus, &k), &mut ks).unwrap();
        // By entry.
        let (mut theta_e, mut r_e) = (vec![f64::NAN; N * n], vec![f64::NAN; N * n]);
        let (mut j_e, mut jh_e) = (vec![f64::NAN; N * M * n], vec![f64::NAN; N * M * (M + 1) * n]);
        let mut ks_e = vec![f64::NAN; M * M * n];
        batch.run(robot, InverseKinematics, poses, ByEntry(&mut theta_e)).unwrap();
        batch.run(robot, MomentArms, poses, ByEntry(&mut r_e)).unwrap();
        counted(&mut || batch.run(robot, Jacobian, poses, ByEntry(&mut j_e)).unwrap(), &path);
        batch.run(robot, JacobianAndHessian, poses, ByEntry(&mut jh_e)).unwrap();
        batch.run(robot, Stiffness, (poses, &taus, &k), ByEntry(&mut ks_e)).unwrap();
        for (p, x) in poses.iter().enumerate() {
            let what = |e: &str| format!("{e} at pose {p} of {n}, {x:?} ({path})");
            let (st, sr) = (robot.inverse_kinematics(x), robot.moment_arms(x));
            let (sj, sh) = robot.jacobian_and_hessian(x);
            let sk = robot.stiffness(x, &taus[p], &k);
            assert!(same(&theta[p], &st) && same(&r[p], &sr), "{}", what("θ, r"));
            assert!(same(&j[p], &robot.jacobian(x)) && same(&jh[p].0, &sj), "{}", what("J"));
            for (d, (b, s)) in jh[p].1.iter().zip(&sh).enumerate() {
                assert!(same(b, s), "{}", what(&format!("H_{d}")));
            }
            assert!(same(&ks[p], &sk), "{}", what("K"));
            for i in 0..N {
                assert!(same_entry(theta_e[i * n + p], st[i]), "{}", what(&format!("θ_{i}")));
                assert!(same_entry(r_e[i * n + p], sr[i]), "{}", what(&format!("r_{i}")));
            }
            for (i, c) in (0..N).flat_map(|i| (0..M).map(move |c| (i, c))) {
                let e = c * N + i;
                assert!(same_entry(j_e[e * n + p], sj[(i, c)]), "{}", what(&format!("J{i}{c}")));
                let (got, want) = (jh_e[e * n + p], sj[(i, c)]);
                assert!(same_entry(got, want), "{}", what(&format!("J+H J{i}{c}")));
                for (d, h) in sh.iter().enumerate() {
                    let e = (d + 1) * N * M + e;
                    assert!(same_entry(jh_e[e * n + p], h[(i, c)]), "{}", what(&format!("H{d}")));
                }
            }
            for (i, c) in (0..M).flat_map(|i| (0..M).map(move |c| (i, c))) {
                let e = c * M + i;
                assert!(same_entry(ks_e[e * n + p], sk[(i, c)]), "{}", what(&format!("K{i}{c}")));
            }
        }
    }
}

/// Lengths on both sides of every lane count and tail, for the point robot R0 (whose `J+H` is a
/// pair of a matrix and an array).
#[test]
fn r0_batches_are_bit_for_bit_the_scalar_code_on_every_path() {
    // The largest sample straddles the workspace boundary, so that non-finite lanes (unreachable
    // poses) are compared beside finite ones.
    let poses = r0_poses(101);
    let outside = poses.iter().filter(|x| !R0.jacobian(x).iter().all(|v| v.is_finite())).count();
    assert!(outside > 5 && poses.len() - outside > 5, "{outside} of 101 outside");
    for n in [0, 1, 3, 4, 5, 7, 8, 9, 15, 17, 64, 101] {
        batches_match(&R0, &r0_poses(n), None);
    }
}

#[test]
fn pose_robot_batches_are_bit_for_bit_the_scalar_code() {
    for n in [0, 1, 5, 9, 23] {
        batches_match(&R1, &r1_poses(n), None);
    }
}

#[test]
fn mismatched_slices_are_an_error_and_write_nothing() {
    let poses = r0_poses(5);
    let mut j = vec![Matrix3x2::repeat(7.0); 4];
    let err = Batch::new().run(&R0, Jacobian, &poses, &mut j).unwrap_err();
    assert_eq!(err, LengthMismatch { poses: 5, expected: 5, other: 4 });
    assert!(j.iter().all(|m| m == &Matrix3x2::repeat(7.0)));
    let mut ks = vec![Matrix2::zeros(); 5];
    let taus = vec![Vector3::zeros(); 6];
    let err = Batch::new().run(&R0, Stiffness, (&poses, &taus, &Vector3::zeros()), &mut ks);
    assert_eq!(err, Err(LengthMismatch { poses: 5, expected: 5, other: 6 }));
    // By entry: `J` of R0 has six entries per pose, so five poses need thirty.
    let mut flat = vec![7.0; 29];
    let err = Batch::new().run(&R0, Jacobian, &poses, ByEntry(&mut flat));
    assert_eq!(err, Err(LengthMismatch { poses: 5, expected: 30, other: 29 }));
    assert!(flat.iter().all(|&v| v == 7.0));
    let mut flat = vec![7.0; 5 * 18 + 1];
    let err = Batch::new().run(&R0, JacobianAndHessian, &poses, ByEntry(&mut flat));
    assert_eq!(err, Err(LengthMismatch { poses: 5, expected: 90, other: 91 }));
    let mut flat = vec![7.0; 20];
    let err =
        Batch::new().run(&R0, Stiffness, (&poses, &taus, &Vector3::zeros()), ByEntry(&mut flat));
    assert_eq!(err, Err(LengthMismatch { poses: 5, expected: 5, other: 6 }), "τ checked too");
    assert!(flat.iter().all(|&v| v == 7.0));
}

#[test]
fn detection_picks_an_available_path() {
    let simd = Simd::detect();
    assert!(simd.is_available() && simd != Simd::Scalar);
    assert_eq!(Batch::new().simd(), simd);
}

/// The edits of a hand-written robot ([`Forwarding`]) that negate the moment arms, so that a
/// batch taking the generated body instead of the robot's own methods would show, and count the
/// robot's `J` evaluations.
struct NegatedArmsCountingJ<'a>(&'a std::cell::Cell<usize>);

impl Edits for NegatedArmsCountingJ<'_> {
    fn moment_arms<T: Real, const N: usize>(&self, r: SVector<T, N>) -> SVector<T, N> {
        -r
    }
    fn jacobian<T: Real, const N: usize, const M: usize>(
        &self,
        j: SMatrix<T, N, M>,
        alone: bool,
    ) -> SMatrix<T, N, M> {
        if alone {
            self.0.set(self.0.get() + 1);
        }
        j
    }
}

/// A hand-written implementation runs on every path through its own scalar methods, one lane at
/// a time, bit for bit (its negated moment arms included), and once per pose.
#[test]
fn a_hand_written_robot_batches_through_its_own_methods() {
    let calls = std::cell::Cell::new(0);
    let robot = Forwarding { robot: R1, edits: NegatedArmsCountingJ(&calls) };
    batches_match(&robot, &r1_poses(19), Some(&calls));
}

/// The lanes twins of `ParallelRobot` (`__<name>_lanes`) and the markers of `batch::kernel`, from
/// their sources: a marker is a `pub struct` or a `Name: method, __method_lanes` line of
/// `pose_kernels!`.
fn twins_and_markers() -> (Vec<String>, Vec<(String, String)>) {
    let robot = include_str!("../../runtime/src/robot.rs");
    let kernel = include_str!("../../runtime/src/batch/kernel.rs");
    let twins = robot
        .lines()
        .filter_map(|l| l.trim().strip_prefix("fn __")?.split_once("_lanes"))
        .map(|(name, _)| format!("__{name}_lanes"))
        .collect();
    // The first identifier `__…_lanes` in `text`.
    let first_twin = |text: &str| {
        let mut words = text.split(|c: char| !(c.is_alphanumeric() || c == '_'));
        words.find(|w| w.starts_with("__") && w.ends_with("_lanes")).map(str::to_string)
    };
    let mut markers = Vec::new();
    for l in kernel.lines().map(str::trim) {
        let marker = |name: &str| !name.is_empty() && name.chars().all(char::is_alphanumeric);
        if let Some(name) = l.strip_prefix("pub struct ").and_then(|r| r.strip_suffix(';')) {
            if marker(name) {
                let after = &kernel[kernel.find(l).unwrap()..];
                markers.push((name.to_string(), first_twin(after).unwrap_or_default()));
            }
        } else if let Some((name, rest)) = l.split_once(": ") {
            let twin = rest.split(", ").nth(1).and_then(first_twin);
            if let (true, Some(twin)) = (marker(name), twin) {
                markers.push((name.to_string(), twin));
            }
        }
    }
    (twins, markers)
}

/// Every lanes twin of the trait has a marker, and [`batches_match`] runs every marker in both
/// layouts: a batched method cannot be added without its checker.
#[test]
fn the_checker_runs_every_kernel_in_both_layouts() {
    let (mut twins, markers) = twins_and_markers();
    let mut covered: Vec<String> = markers.iter().map(|(_, twin)| twin.clone()).collect();
    twins.sort();
    covered.sort();
    assert!(twins.len() >= 5, "the trait's twins: {twins:?}");
    assert_eq!(covered, twins, "a marker per twin: {markers:?}");
    let this = include_str!("batch.rs");
    let checker = this.split("fn batches_match").nth(1).unwrap().split("\n}\n").next().unwrap();
    for (name, _) in &markers {
        let runs: Vec<&str> =
            checker.split(&format!("batch.run(robot, {name}, ")).skip(1).collect();
        let by_entry =
            runs.iter().filter(|r| r.lines().next().unwrap().contains("ByEntry(")).count();
        assert!(runs.len() == 2 && by_entry == 1, "{name}: per pose and by entry in the checker");
    }
}
