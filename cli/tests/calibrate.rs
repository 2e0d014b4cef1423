//! `kinegen calibrate`: a TOML robot fitted to samples simulated from a robot built off its
//! drawing (the truth is known, the command sees only the drawing and the samples).

use std::path::Path;
use std::process::Command;

use kinegen_interp::GeometryModel;

fn kinegen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_kinegen"))
}

const NOMINAL: &str = "name = \"Arm\"  # R0\n\
[[chain]]\nbase = [0.0, 0.0]\nproximal = 200.0\ndistal = 200.0\nelbow = \"left\"\n\
[[chain]]\nbase = [400.0, 0.0]\nproximal = 200.0\ndistal = 200.0\nelbow = \"left\"\n\
[[chain]]\nbase = [200.0, 346.41016151377545]\nproximal = 200.0\ndistal = 200.0\nelbow = \"left\"\n";

/// Samples of a robot off the drawing by up to ±0.9 mm, with offsets (0.3°, −0.2°, 0.1°), as CSV
/// with angles in degrees; and the true parameters.
fn simulated() -> (String, Vec<f64>, [f64; 3]) {
    let nominal = GeometryModel::from_toml(NOMINAL, Path::new("arm.toml")).expect("valid");
    let truth: Vec<f64> = nominal
        .nominal()
        .iter()
        .enumerate()
        .map(|(j, v)| v + 0.9 * ((j as f64 * 2.3).sin()))
        .collect();
    let offsets = [0.3f64, -0.2, 0.1];
    let mut csv = String::from("x_mm,y_mm,theta1_deg,theta2_deg,theta3_deg\n");
    for k in 0..30 {
        let t = k as f64 * 0.61;
        let r = 70.0 * ((k % 7) as f64 + 1.0) / 7.0;
        let x = [200.0 + r * t.cos(), 115.47 + r * t.sin()];
        let theta = nominal.angles(&truth, &x);
        let row: Vec<String> = x
            .iter()
            .map(|v| format!("{v:?}"))
            .chain(
                (0..3).map(|i| format!("{:?}", (theta[i] - offsets[i].to_radians()).to_degrees())),
            )
            .collect();
        csv += &(row.join(",") + "\n");
    }
    (csv, truth, offsets)
}

#[test]
fn recovers_the_built_robot_and_writes_it() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (robot, samples) = (dir.path().join("arm.toml"), dir.path().join("samples.csv"));
    let (csv, truth, offsets) = simulated();
    std::fs::write(&robot, NOMINAL).expect("write");
    std::fs::write(&samples, csv).expect("write");
    let out = kinegen()
        .arg("calibrate")
        .arg(&robot)
        .arg(&samples)
        .arg("--degrees")
        .output()
        .expect("runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("30 samples, 15 unknowns, rank 15"), "{stdout}");
    for (i, o) in offsets.iter().enumerate() {
        assert!(
            stdout.contains(&format!("A{}", i + 1)) && stdout.contains(&format!("{o:.6}")),
            "{stdout}"
        );
    }
    let fitted = std::fs::read_to_string(dir.path().join("arm.fitted.toml"))
        .expect("written beside the input");
    assert!(fitted.contains("# R0"), "comments are kept");
    let m = GeometryModel::from_toml(&fitted, Path::new("arm.fitted.toml")).expect("valid");
    for (j, (got, want)) in m.nominal().iter().zip(&truth).enumerate() {
        assert!((got - want).abs() < 1e-6, "{}: {got} vs {want}", m.names()[j]);
    }
}

#[test]
fn fixed_parameters_and_bad_input() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (robot, samples) = (dir.path().join("arm.toml"), dir.path().join("samples.csv"));
    std::fs::write(&robot, NOMINAL).expect("write");
    std::fs::write(&samples, simulated().0).expect("write");
    let run = |extra: &[&str]| {
        let out = kinegen()
            .arg("calibrate")
            .arg(&robot)
            .arg(&samples)
            .args(extra)
            .output()
            .expect("runs");
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (ok, stdout, _) = run(&[
        "--degrees",
        "--fix",
        "chain 1 base x,chain 1 base y",
        "--output",
        dir.path().join("out.toml").to_str().unwrap(),
    ]);
    assert!(ok);
    assert!(stdout.contains("13 unknowns") && stdout.contains("fixed"), "{stdout}");
    let (ok, _, stderr) = run(&["--fix", "chain 9 base x"]);
    assert!(!ok && stderr.contains("no parameter `chain 9 base x`"), "{stderr}");
    std::fs::write(&samples, "1,2,3\n").expect("write");
    let (ok, _, stderr) = run(&[]);
    assert!(!ok && stderr.contains("samples.csv:1: 3 values, expected 5"), "{stderr}");
    std::fs::write(&samples, "200,115,10,20,30\n").expect("write");
    let (ok, _, stderr) = run(&[]);
    assert!(!ok && stderr.contains("too few samples: 3 residuals for 15 unknowns"), "{stderr}");
}
