//! `kinegen generate`: prints the code, `--check` detects drift, `--stats` counts operations.

use std::process::Command;

fn kinegen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_kinegen"))
}

fn robot() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/haptic-shift/robot.toml")
}

#[test]
fn check_passes_on_a_fresh_file_and_fails_on_a_stale_one() {
    let out = kinegen().arg("generate").arg(robot()).output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let code = String::from_utf8(out.stdout).expect("utf-8");
    assert!(code.starts_with("// @generated"));
    assert!(code.contains("use ::kinegen as __kinegen;"));
    assert!(code.contains("impl __kinegen::ParallelRobot<3, 2> for HapticShift"));

    let dir = tempfile::tempdir().expect("tempdir");
    let fresh = dir.path().join("fresh.rs");
    std::fs::write(&fresh, &code).expect("write");
    let ok =
        kinegen().arg("generate").arg(robot()).arg("--check").arg(&fresh).output().expect("runs");
    assert!(ok.status.success(), "{}", String::from_utf8_lossy(&ok.stderr));

    let stale = dir.path().join("stale.rs");
    std::fs::write(&stale, code.replace("120.0", "121.0")).expect("write");
    let bad =
        kinegen().arg("generate").arg(robot()).arg("--check").arg(&stale).output().expect("runs");
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("is stale"));
}

#[test]
fn stats_lists_every_function() {
    let out = kinegen().arg("generate").arg(robot()).arg("--stats").output().expect("runs");
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).expect("utf-8");
    for f in
        ["inverse_kinematics", "jacobian", "jacobian_and_hessian", "stiffness", "screw_stiffness"]
    {
        assert!(text.lines().any(|l| l.starts_with(f)), "{f} missing in\n{text}");
    }
}

#[test]
fn a_bad_description_is_reported_with_its_position() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("bad.toml");
    std::fs::write(&bad, "name = \"Bad\"\n[[chain]]\nbase = [0.0, 0.0]\nproximal = -1.0\n")
        .expect("write");
    let out = kinegen().arg("generate").arg(&bad).output().expect("runs");
    assert!(!out.status.success());
    // Every mistake at once, in file order.
    let err = String::from_utf8_lossy(&out.stderr);
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 4, "{err}");
    assert!(lines[0].contains("bad.toml:2:1: chain 1 is missing `distal`"), "{err}");
    assert!(lines[1].contains("bad.toml:2:1: chain 1 is missing `elbow`"), "{err}");
    assert!(lines[2].contains("bad.toml:2:3: a point robot needs at least two chains"), "{err}");
    assert!(lines[3].contains("bad.toml:4:12: `proximal` must be a finite length > 0"), "{err}");
}
