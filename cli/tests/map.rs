//! `kinegen map` at a small resolution: it runs, writes its files, and its numbers agree with
//! the library at a grid point.

use std::process::Command;

use kinegen::distribution::{distribute, max_abs, Method};
use kinegen::nalgebra::Vector2;
use kinegen::{ParallelRobot, Robot};

#[derive(Robot)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
struct R0;

#[test]
fn map_at_low_resolution_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map");
    let output = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .args(["map", "--resolution", "20", "--force", "2", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("evaluated in"), "{stdout}");

    for name in ["map.csv", "map_cond.svg", "map_min_moment_arm.svg", "map_worst_torque.svg"] {
        let path = out.join(name);
        assert!(path.is_file(), "{name} missing");
        if name.ends_with(".svg") {
            let text = std::fs::read_to_string(&path).unwrap();
            roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }

    let csv = std::fs::read_to_string(out.join("map.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "ix,iy,x_mm,y_mm,status,cond_j,min_abs_r_mm,worst_min_max_nmm"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // R0's reach box is 400 mm square, so the grid is 20 × 20.
    assert_eq!(rows.len(), 400);
    let regular: Vec<&Vec<&str>> = rows.iter().filter(|r| r[4] == "regular").collect();
    assert!(regular.len() > 200, "most of the box is reachable: {}", regular.len());
    assert!(rows.iter().any(|r| r[4] == "unreachable"));

    // Every regular row agrees with the library: reachable, min |r_i|, and the worst case over
    // 72 directions of the checked min-max distribution for |F| = 2 N.
    for r in regular.iter().step_by(17) {
        let x = Vector2::new(r[2].parse().unwrap(), r[3].parse().unwrap());
        assert!(R0.check_pose(&x).is_ok());
        let min_arm: f64 = r[6].parse().unwrap();
        assert!((min_arm - R0.moment_arms(&x).abs().min()).abs() < 1e-9);
        let worst = (0..72)
            .map(|k| {
                let t = (5.0 * k as f64).to_radians();
                let f = Vector2::new(2.0 * t.cos(), 2.0 * t.sin());
                max_abs(&distribute(&R0, &x, &f, Method::MinMax).unwrap())
            })
            .fold(0.0, f64::max);
        let printed: f64 = r[7].parse().unwrap();
        assert!((printed - worst).abs() <= 1e-9 * worst, "{r:?}: {worst}");
    }
}

#[test]
fn map_accepts_a_pose_robot_at_a_fixed_orientation() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map-r1");
    let output = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .args(["map", "--robot", "r1", "--gamma", "-5", "--resolution", "16", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("R1 at γ = -5° workspace map"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("map.csv")).unwrap();
    assert!(csv.lines().skip(1).any(|l| l.contains(",regular,")));
    for name in ["map_cond.svg", "map_min_moment_arm.svg", "map_worst_torque.svg"] {
        let text = std::fs::read_to_string(out.join(name)).unwrap();
        roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
}
