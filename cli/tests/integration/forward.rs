//! `kinegen forward`: the modes it prints are the library's, the figure is valid SVG with one
//! legend entry per mode, and bad angles are rejected.

use std::process::{Command, Output};

use kinegen::forward::assembly_modes;
use kinegen::nalgebra::Vector3;
use kinegen::reference::R1;
use kinegen::ParallelRobot;

fn kinegen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kinegen")).args(args).output().unwrap()
}

#[test]
fn r1_at_home_prints_and_draws_both_modes() {
    let theta = R1.inverse_kinematics(&Vector3::zeros());
    let list = format!("{},{},{}", theta[0], theta[1], theta[2]);
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("figures").join("r1.svg");
    let svg_arg = svg.to_str().unwrap();
    let output = kinegen(&["forward", "--robot", "r1", "--theta", &list, "--figure", svg_arg]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("R1 at θ = ("), "{stdout}");
    assert!(stdout.contains("2 assembly modes"), "{stdout}");
    // One line per mode, the library's modes in the library's order.
    let modes = assembly_modes(&R1, &theta).unwrap();
    let lines: Vec<&str> = stdout.lines().filter(|l| l.trim_start().starts_with("mode ")).collect();
    assert_eq!(lines.len(), modes.len());
    for (line, m) in lines.iter().zip(&modes) {
        assert!(line.contains(&format!("γ = {:.6}°", m.pose.z.to_degrees())), "{line}");
        assert!(line.contains(&format!("x = {:.6} mm", m.pose.x)), "{line}");
        assert!(line.contains("elbows LLL, declared"), "{line}");
    }
    assert!(stdout.contains("γ = -83.267"), "{stdout}");
    assert!(stdout.contains("wrote"), "{stdout}");
    let text = std::fs::read_to_string(&svg).unwrap();
    roxmltree::Document::parse(&text).unwrap();
    assert!(text.contains("mode 1: LLL (declared)") && text.contains("mode 2: LLL (declared)"));
    assert!(!text.contains("mode 3"));
}

#[test]
fn degrees_and_other_robots() {
    // R0 at θ = IK(centroid) in degrees: one mode, the centroid.
    let theta = kinegen::reference::R0.inverse_kinematics(&kinegen::reference::R0::CENTROID);
    let list: Vec<String> = theta.iter().map(|t| t.to_degrees().to_string()).collect();
    let output = kinegen(&["forward", "--theta", &list.join(","), "--degrees"]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}");
    assert!(stdout.contains("R0 at θ") && stdout.contains("1 assembly mode\n"), "{stdout}");
    assert!(
        stdout.contains("x = 200.000000 mm, y = 115.470054 mm, elbows LLL, declared"),
        "{stdout}"
    );
    // R2 needs four angles; with angles no pose closes, the list is empty.
    let output = kinegen(&["forward", "--robot", "r2", "--theta", "3,3,3,3"]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}");
    assert!(stdout.contains("0 assembly modes") && stdout.contains("no pose closes"), "{stdout}");
}

#[test]
fn bad_angles_are_rejected() {
    for (args, needle) in [
        (vec!["forward", "--robot", "r2", "--theta", "1,2,3"], "needs 4 angles"),
        (vec!["forward", "--theta", "1,x,3"], "`x` is not a finite angle"),
        (vec!["forward", "--theta", "1,inf,3"], "`inf` is not a finite angle"),
        (vec!["forward"], "--theta"),
    ] {
        let output = kinegen(&args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(!output.status.success(), "{args:?} succeeded");
        assert!(stderr.contains(needle), "{args:?}: stderr lacks `{needle}`:\n{stderr}");
    }
}
