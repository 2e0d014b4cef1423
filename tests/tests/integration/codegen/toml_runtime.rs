//! A TOML pose robot whose only runtime values are its platform attachment points: the build
//! script leaves the struct to the user (it reads `self.c`), and the generated code reads it.

use kinegen::nalgebra::Vector3;
use kinegen::reference::R1;
use kinegen::ParallelRobot;

/// The struct the description's `self.c[..]` expressions read.
pub struct PlatformParam {
    c: [[f64; 2]; 3],
}

include!(concat!(env!("OUT_DIR"), "/platform_param.rs"));

/// R1's attachment points (mm).
const R1_PLATFORM: [[f64; 2]; 3] =
    [[0.0, 60.0], [-51.96152422706632, -30.0], [51.96152422706632, -30.0]];

fn poses() -> impl Iterator<Item = Vector3<f64>> {
    (0..25).map(|k| {
        let t = k as f64;
        Vector3::new(20.0 * (0.7 * t).sin(), 15.0 * (1.3 * t).cos(), 0.2 * (0.4 * t).sin())
    })
}

/// With R1's attachment points it is R1: the runtime parameters reach every function (the
/// literal folding of R1 changes roundings only).
#[test]
fn with_r1_attachments_it_matches_r1() {
    let robot = PlatformParam { c: R1_PLATFORM };
    for x in poses() {
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        let (t, t1) = (robot.inverse_kinematics(&x), R1.inverse_kinematics(&x));
        assert!(t.iter().zip(t1.iter()).all(|(a, b)| close(*a, *b)), "θ at {x}: {t} vs {t1}");
        let (j, j1) = (robot.jacobian(&x), R1.jacobian(&x));
        assert!(j.iter().zip(j1.iter()).all(|(a, b)| close(*a, *b)), "J at {x}: {j} vs {j1}");
        let p = robot.attachment_points(&x);
        let p1 = R1.attachment_points(&x);
        assert!(p.iter().zip(&p1).all(|(a, b)| (a - b).norm() <= 1e-12), "P at {x}");
    }
    assert_eq!(robot.chains()[1].platform, Some(R1_PLATFORM[1]));
}

/// Moving an attachment point moves that chain's end point by exactly that much at `γ = 0`, and
/// the literal coordinate (chain 2's y) stays.
#[test]
fn the_attachment_points_are_read_from_the_value() {
    let mut c = R1_PLATFORM;
    c[0] = [5.0, 70.0];
    c[2][1] = 1234.0; // not read: chain 2's y is the literal -30
    let robot = PlatformParam { c };
    let x = Vector3::new(3.0, -2.0, 0.0);
    let p = robot.attachment_points(&x);
    assert_eq!([p[0].x, p[0].y], [8.0, 68.0]);
    assert_eq!(p[2].y, -32.0);
    assert_ne!(robot.inverse_kinematics(&x)[0], R1.inverse_kinematics(&x)[0]);
    assert_eq!(robot.chains()[2].platform, Some([c[2][0], -30.0]));
}
