//! `kinegen_interp::GeometryModel`, the run-time evaluation of a TOML robot's angles and
//! their parameter Jacobian that `kinegen calibrate` fits, against the compiled robots: the same
//! geometry declared with `#[derive(Robot)]` (`Param3`, `PoseParam3`) gives the same `θ` and
//! `∂θ/∂p`, to rounding (1e-12 rad, 1e-13 rad/mm: the interpreter runs the same straight-line
//! program in f64, so only the order of a few operations may differ).

use std::path::Path;

use kinegen::nalgebra::{Vector2, Vector3};
use kinegen::{ParallelRobot, Parameterized};
use kinegen_interp::GeometryModel;
use kinegen_tests::robots::{Param3, PoseParam3};
use kinegen_tests::sample::{param3, place_pose, SplitMix};

fn toml_point(r: &Param3) -> String {
    let mut s = String::from("name = \"Fitted\"\n# a comment that must survive\n");
    for (i, elbow) in ["left", "right", "left"].iter().enumerate() {
        s += &format!(
            "\n[[chain]]\nbase = [{:?}, {:?}]\nproximal = {:?}\ndistal = {:?}\nelbow = \"{elbow}\"\n",
            r.base[i][0], r.base[i][1], r.a[i], r.b[i]
        );
    }
    s
}

#[test]
fn point_robot_matches_the_compiled_one() {
    let mut rng = SplitMix(40);
    for _ in 0..200 {
        let c = Vector2::new(rng.range(-100.0, 100.0), rng.range(-100.0, 100.0));
        let seeds = [(); 3].map(|_| [rng.unit(), rng.unit(), rng.unit(), rng.unit()]);
        let r = param3(c, seeds);
        let m = GeometryModel::from_toml(&toml_point(&r), Path::new("fitted.toml")).expect("valid");
        assert_eq!((m.chains(), m.dimension()), (3, 2));
        assert_eq!(m.nominal(), r.parameters().as_slice());
        let theta = m.angles(m.nominal(), c.as_slice());
        let compiled = r.inverse_kinematics(&c);
        for i in 0..3 {
            assert!((theta[i] - compiled[i]).abs() < 1e-12);
        }
        let d = m.angle_jacobian(m.nominal(), c.as_slice());
        let dc = r.ik_parameter_jacobian(&c);
        for i in 0..3 {
            for j in 0..12 {
                assert!((d[i * 12 + j] - dc[(i, j)]).abs() < 1e-13, "∂θ{i}/∂p{j}");
            }
        }
    }
}

#[test]
fn pose_robot_matches_the_compiled_one() {
    let mut rng = SplitMix(41);
    for _ in 0..100 {
        let x = Vector3::new(rng.range(-50.0, 50.0), rng.range(-50.0, 50.0), rng.range(-0.5, 0.5));
        let seeds = [(); 3]
            .map(|_| ([rng.unit(), rng.unit(), rng.unit(), rng.unit()], [rng.unit(), rng.unit()]));
        let (base, a, b, c) = place_pose(x, seeds);
        let r = PoseParam3 { base, a, b, c };
        let mut s = String::from("name = \"Fitted\"\ntask = \"pose\"\n");
        for (i, elbow) in ["left", "right", "left"].iter().enumerate() {
            s += &format!(
                "[[chain]]\nbase = [{:?}, {:?}]\nproximal = {:?}\ndistal = {:?}\nelbow = \"{elbow}\"\nplatform = [{:?}, {:?}]\n",
                base[i][0], base[i][1], a[i], b[i], c[i][0], c[i][1]
            );
        }
        let m = GeometryModel::from_toml(&s, Path::new("pose.toml")).expect("valid");
        assert_eq!(m.nominal(), r.parameters().as_slice());
        let theta = m.angles(m.nominal(), x.as_slice());
        let compiled = r.inverse_kinematics(&x);
        let d = m.angle_jacobian(m.nominal(), x.as_slice());
        let dc = r.ik_parameter_jacobian(&x);
        for i in 0..3 {
            assert!((theta[i] - compiled[i]).abs() < 1e-12);
            for j in 0..18 {
                assert!((d[i * 18 + j] - dc[(i, j)]).abs() < 1e-13);
            }
        }
    }
}

#[test]
fn fitted_values_are_written_back_in_place() {
    let r = param3(
        Vector2::new(0.0, 0.0),
        [[0.1, 0.2, 0.3, 0.4], [0.5, 0.6, 0.7, 0.8], [0.9, 0.1, 0.5, 0.3]],
    );
    let source = toml_point(&r);
    let m = GeometryModel::from_toml(&source, Path::new("r.toml")).expect("valid");
    let p: Vec<f64> =
        m.nominal().iter().enumerate().map(|(j, v)| v + 0.125 * j as f64 + 1e-7).collect();
    let written = m.with_values(&p);
    assert!(written.contains("# a comment that must survive"));
    let again = GeometryModel::from_toml(&written, Path::new("r.toml")).expect("still valid");
    assert_eq!(again.nominal(), &p[..]);
    assert_eq!(again.names()[0], "chain 1 base x");
    assert_eq!(again.names()[11], "chain 3 distal");
}

#[test]
fn runtime_values_cannot_be_calibrated_from_the_file() {
    let source = "name = \"R\"\n[[chain]]\nbase = [0.0, 0.0]\nproximal = \"self.a\"\ndistal = 200.0\nelbow = \"left\"\n\
                  [[chain]]\nbase = [400.0, 0.0]\nproximal = 200.0\ndistal = 200.0\nelbow = \"left\"\n";
    let e =
        GeometryModel::from_toml(source, Path::new("r.toml")).expect_err("self. value").to_string();
    assert!(e.starts_with("r.toml:4:12: chain 1 proximal is read from `self`"), "{e}");
}
