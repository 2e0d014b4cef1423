//! The run-time robot against the generated code of the same robot: every method, at random
//! poses, for the reference robots (from the tests' TOML fixtures) and the
//! hand-written four-chain example. The generated code is the oracle: the tapes come from the same
//! lowered programs, so any difference beyond rounding is a bug of the tape or of the wrapper's
//! argument and output layout.

use std::path::{Path, PathBuf};

use kinegen::nalgebra::{SMatrix, SVector};
use kinegen::reference::{LoadedR0, R0, R1, R2};
use kinegen::ParallelRobot;

use super::{Description, RuntimeRobot, CHAINS};
use crate::Error;

use crate::test_rng::SplitMix;

/// The same geometry as `examples/robots/four_chain.toml`, compiled by the derive.
#[derive(kinegen::Robot)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 250.0, distal = 250.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 250.0, distal = 250.0, elbow = "right")]
#[chain(base = [400.0, 400.0], proximal = 250.0, distal = 250.0, elbow = "left")]
#[chain(base = [0.0, 400.0], proximal = 250.0, distal = 250.0, elbow = "right")]
struct FourChain;

/// The largest robot the CLI evaluates: six chains on a moving platform with masses, whose
/// `inverse_dynamics` needs the largest scratch buffer (too large a body for a derive twin in a
/// unit test: its debug build overflows rustc's stack).
const SIX_TOML: &str = r#"
name = "Six"
task = "pose"
platform_mass = 0.2
platform_inertia = 100.0
[[chain]]
base = [300.000, 0.000]
proximal = 200.0
distal = 200.0
elbow = "right"
platform = [60.000, 0.000]
proximal_mass = 0.1
distal_mass = 0.1
proximal_inertia = 100.0
distal_inertia = 100.0
rotor_inertia = 10.0
[[chain]]
base = [150.000, 259.808]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [30.000, 51.962]
proximal_mass = 0.1
distal_mass = 0.1
proximal_inertia = 100.0
distal_inertia = 100.0
rotor_inertia = 10.0
[[chain]]
base = [-150.000, 259.808]
proximal = 200.0
distal = 200.0
elbow = "right"
platform = [-30.000, 51.962]
proximal_mass = 0.1
distal_mass = 0.1
proximal_inertia = 100.0
distal_inertia = 100.0
rotor_inertia = 10.0
[[chain]]
base = [-300.000, 0.000]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [-60.000, 0.000]
proximal_mass = 0.1
distal_mass = 0.1
proximal_inertia = 100.0
distal_inertia = 100.0
rotor_inertia = 10.0
[[chain]]
base = [-150.000, -259.808]
proximal = 200.0
distal = 200.0
elbow = "right"
platform = [-30.000, -51.962]
proximal_mass = 0.1
distal_mass = 0.1
proximal_inertia = 100.0
distal_inertia = 100.0
rotor_inertia = 10.0
[[chain]]
base = [150.000, -259.808]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [30.000, -51.962]
proximal_mass = 0.1
distal_mass = 0.1
proximal_inertia = 100.0
distal_inertia = 100.0
rotor_inertia = 10.0
"#;

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
}

fn runtime<const N: usize, const M: usize>(path: &Path) -> RuntimeRobot<N, M> {
    let robot = Description::load(path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
    robot.robot().expect("sizes")
}

/// A vector of uniform entries in `[lo, hi)`.
fn vector<const K: usize>(rng: &mut SplitMix, lo: f64, hi: f64) -> SVector<f64, K> {
    SVector::from_fn(|_, _| rng.uniform(lo, hi))
}

/// `a` and `b` agree to 1e-12 relative to `1 + |b|`, or are both non-finite.
fn close(what: &str, a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let ok =
            if y.is_finite() { (x - y).abs() <= 1e-12 * (1.0 + y.abs()) } else { !x.is_finite() };
        assert!(ok, "{what}[{i}]: interpreted {x}, generated {y}");
    }
}

fn flat<const R: usize, const C: usize>(m: &[SMatrix<f64, R, C>]) -> Vec<f64> {
    m.iter().flat_map(|m| m.iter().copied()).collect()
}

/// Every method of `a` (interpreted) against `b` (generated) at 200 random poses within
/// `spread` (mm) of `centre`; returns how many were reachable.
fn agree<A, B, const N: usize, const M: usize>(
    a: &A,
    b: &B,
    centre: [f64; 2],
    spread: f64,
    seed: u64,
) -> usize
where
    A: ParallelRobot<N, M>,
    B: ParallelRobot<N, M>,
{
    assert_eq!(a.chains(), b.chains(), "chains");
    assert_eq!(a.ratings(), b.ratings(), "ratings");
    let mut rng = SplitMix(seed);
    let mut finite = 0;
    for _ in 0..200 {
        let mut x: SVector<f64, M> = vector(&mut rng, -spread, spread);
        x[0] += centre[0];
        x[1] += centre[1];
        if M == 3 {
            x[2] = rng.uniform(-0.5, 0.5);
        }
        let (tau, k) = (vector::<N>(&mut rng, -300.0, 300.0), vector::<N>(&mut rng, 1e3, 1e5));
        let (xd, xdd) = (vector::<M>(&mut rng, -50.0, 50.0), vector::<M>(&mut rng, -500.0, 500.0));
        let theta = vector::<N>(&mut rng, -3.0, 3.0);
        let (ai, bi) = (a.inverse_kinematics(&x), b.inverse_kinematics(&x));
        close("inverse_kinematics", ai.as_slice(), bi.as_slice());
        finite += usize::from(bi.iter().all(|v| v.is_finite()));
        close(
            "attachment_points",
            &flat(&a.attachment_points(&x)),
            &flat(&b.attachment_points(&x)),
        );
        close("passive_joints", &flat(&a.passive_joints(&x)), &flat(&b.passive_joints(&x)));
        close(
            "distal_directions",
            &flat(&a.distal_directions(&x)),
            &flat(&b.distal_directions(&x)),
        );
        close("moment_arms", a.moment_arms(&x).as_slice(), b.moment_arms(&x).as_slice());
        close(
            "deviation_angles",
            a.deviation_angles(&x).as_slice(),
            b.deviation_angles(&x).as_slice(),
        );
        close("link_angles", a.link_angles(&x).as_slice(), b.link_angles(&x).as_slice());
        close("jacobian", a.jacobian(&x).as_slice(), b.jacobian(&x).as_slice());
        close("hessian", &flat(&a.hessian(&x)), &flat(&b.hessian(&x)));
        let ((ja, ha), (jb, hb)) = (a.jacobian_and_hessian(&x), b.jacobian_and_hessian(&x));
        close("jacobian_and_hessian.0", ja.as_slice(), jb.as_slice());
        close("jacobian_and_hessian.1", &flat(&ha), &flat(&hb));
        close("distal_lines", &flat(&a.distal_lines(&x)), &flat(&b.distal_lines(&x)));
        close(
            "line_forces",
            a.line_forces(&x, &tau).as_slice(),
            b.line_forces(&x, &tau).as_slice(),
        );
        close(
            "stiffness",
            a.stiffness(&x, &tau, &k).as_slice(),
            b.stiffness(&x, &tau, &k).as_slice(),
        );
        let (sa, sb) = (a.screw_stiffness(&x, &tau, &k), b.screw_stiffness(&x, &tau, &k));
        close("screw_stiffness", sa.as_slice(), sb.as_slice());
        let (fa, fb) = (a.forward_step(&theta, &x), b.forward_step(&theta, &x));
        close("forward_step", fa.as_slice(), fb.as_slice());
        close("mass_matrix", a.mass_matrix(&x).as_slice(), b.mass_matrix(&x).as_slice());
        let (da, db) = (a.inverse_dynamics(&x, &xd, &xdd), b.inverse_dynamics(&x, &xd, &xdd));
        close("inverse_dynamics", da.as_slice(), db.as_slice());
        close("kinetic_energy", &[a.kinetic_energy(&x, &xd)], &[b.kinetic_energy(&x, &xd)]);
        close("potential_energy", &[a.potential_energy(&x)], &[b.potential_energy(&x)]);
        // Another scalar type goes through the same tape.
        let xf: SVector<f32, M> = x.cast();
        let (af, bf) = (a.jacobian(&xf), b.jacobian(&xf));
        for (p, q) in af.iter().zip(bf.iter()) {
            assert!(p == q || (p - q).abs() <= 1e-4 * (1.0 + q.abs()) || !q.is_finite());
        }
    }
    finite
}

#[test]
fn interpreted_matches_generated_code() {
    let fixtures = repo("tests/fixtures/toml");
    let r0: RuntimeRobot<3, 2> = runtime(&fixtures.join("reference.toml"));
    let loaded: RuntimeRobot<3, 2> = runtime(&fixtures.join("loaded_r0.toml"));
    let r1: RuntimeRobot<3, 3> = runtime(&fixtures.join("r1.toml"));
    let r2: RuntimeRobot<4, 3> = runtime(&fixtures.join("r2.toml"));
    let four: RuntimeRobot<4, 2> = runtime(&repo("examples/robots/four_chain.toml"));
    // Most random poses must be reachable, or the comparison would be of NaNs.
    let c0 = R0::CENTROID;
    for (name, finite) in [
        ("R0", agree(&r0, &R0, [c0.x, c0.y], 120.0, 1)),
        ("LoadedR0", agree(&loaded, &LoadedR0, [c0.x, c0.y], 120.0, 2)),
        ("R1", agree(&r1, &R1, [0.0, 0.0], 120.0, 3)),
        ("R2", agree(&r2, &R2, [0.0, 0.0], 50.0, 4)),
        ("FourChain", agree(&four, &FourChain, [200.0, 200.0], 120.0, 5)),
    ] {
        assert!(finite >= 50, "{name}: only {finite} of 200 poses reachable");
    }
}

#[test]
fn runtime_values_are_refused() {
    let path = repo("tests/fixtures/toml/platform_param.toml");
    let e = Description::load(&path).expect_err("reads `self`").to_string();
    assert!(e.contains("platform_param.toml:") && e.contains("is read from `self`"), "{e}");
}

/// The six-chain robot through the wrapper, whose scratch buffer sizes differ by tape, against
/// the same tapes run on a heap buffer of their exact size (the tapes themselves are checked
/// against their programs in kinegen-codegen).
#[test]
fn the_largest_tapes_fit_the_stack_buffers() {
    use crate::F64;
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("six.toml");
    std::fs::write(&path, SIX_TOML).expect("write six.toml");
    let robot = Description::load(&path).expect("six.toml");
    assert!(robot.max_slots() > 256, "not the largest tier: {}", robot.max_slots());
    let six: RuntimeRobot<6, 3> = runtime(&path);
    let direct = |name: &str, inputs: &[f64]| -> Vec<f64> {
        let tape = robot.tape(name).expect("tape");
        let (mut scratch, mut out) = (vec![0.0; tape.slots()], vec![0.0; tape.outputs()]);
        tape.eval::<F64>(inputs, &mut scratch, &mut out);
        out
    };
    let mut rng = SplitMix(11);
    for _ in 0..50 {
        let x = SVector::<f64, 3>::new(rng.uniform(-20.0, 20.0), rng.uniform(-20.0, 20.0), 0.1);
        let (xd, xdd) = (vector::<3>(&mut rng, -50.0, 50.0), vector::<3>(&mut rng, -500.0, 500.0));
        let all = [x.as_slice(), xd.as_slice(), xdd.as_slice()].concat();
        close(
            "inverse_dynamics",
            six.inverse_dynamics(&x, &xd, &xdd).as_slice(),
            &direct("inverse_dynamics", &all),
        );
        close("mass_matrix", six.mass_matrix(&x).as_slice(), &direct("mass_matrix", x.as_slice()));
        // Row-major, as the tape writes matrices.
        close(
            "jacobian",
            six.jacobian(&x).transpose().as_slice(),
            &direct("jacobian", x.as_slice()),
        );
    }
}

/// A point robot of `n` chains (`m = 2`) or a pose robot (`m = 3`) on a circle of bases.
fn ring(n: usize, m: usize) -> String {
    let mut t =
        format!("name = \"Ring{n}x{m}\"\ntask = \"{}\"\n", if m == 2 { "point" } else { "pose" });
    for i in 0..n {
        let a = std::f64::consts::TAU * i as f64 / n as f64;
        t += &format!(
            "[[chain]]\nbase = [{:.3}, {:.3}]\nproximal = 200.0\ndistal = 200.0\nelbow = \"left\"\n",
            250.0 * a.cos(),
            250.0 * a.sin()
        );
        if m == 3 {
            t += &format!("platform = [{:.3}, {:.3}]\n", 40.0 * a.cos(), 40.0 * a.sin());
        }
    }
    t
}

/// `with_robot!` dispatches every size of `CHAINS` to a robot of exactly that size, and refuses
/// the sizes next to the range with `Unsupported`.
#[test]
fn with_robot_covers_every_supported_size() {
    fn sizes(d: &Description) -> Result<(usize, usize, usize), Error> {
        crate::with_robot!(d, |r| {
            let x = SVector::<f64, _>::zeros();
            let j = r.jacobian(&x);
            // The rated robot keeps its ratings through the dispatch.
            Ok((j.nrows(), j.ncols(), r.ratings().map_or(0, |t| t.len())))
        })
    }
    let mut seen = 0;
    for n in CHAINS {
        for m in [2, 3] {
            if n < m {
                continue;
            }
            let d = Description::from_toml(&ring(n, m), "ring.toml").expect("a valid ring");
            assert_eq!(sizes(&d).expect("a supported size"), (n, m, 0), "{n} chains, M = {m}");
            seen += 1;
        }
    }
    assert_eq!(seen, 2 * CHAINS.count() - 1);
    let above = Description::from_toml(&ring(CHAINS.end() + 1, 2), "ring.toml");
    assert!(matches!(above, Err(Error::Unsupported { chains: 9, .. })), "{above:?}");
    let rated = ring(3, 2).replace("elbow = \"left\"\n", "elbow = \"left\"\nrating = 100.0\n");
    let d = Description::from_toml(&rated, "rated.toml").expect("a rated ring");
    assert_eq!(sizes(&d).expect("3 chains"), (3, 2, 3));
    assert_eq!(d.ratings(), Some(&[100.0; 3][..]));
}

#[test]
fn a_robot_of_other_sizes_is_refused() {
    let d = Description::from_toml(&ring(3, 2), "ring.toml").expect("a valid ring");
    let e = d.robot::<4, 2>().expect_err("3 chains, not 4").to_string();
    assert_eq!(e, "Ring3x2 has 3 chains and 2 task coordinates, not 4 and 2");
    assert!(d.robot::<3, 2>().is_ok());
}
