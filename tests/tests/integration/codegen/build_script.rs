//! A bad description in a build script: clean compiler-style errors for Cargo, no panic.
//!
//! `robot_build_script` (in `src/bin/`) is a build script's `main`; it runs here on a copy of
//! `examples/haptic-shift/robot.toml` with four mistakes, in a directory of its own with
//! `OUT_DIR` set, as Cargo runs a build script. Cargo turns each `cargo::error=` line into an
//! `error: <crate>: <message>` line and fails the build once the script returns; the guide's
//! chapter on build scripts shows that output, and this test checks it against what the script
//! prints.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/toml").join(name)
}

/// Runs the build script on `description` copied to `robot.toml` in a fresh directory; returns
/// its output and the directory.
fn run_build_script(description: &Path, case: &str) -> (Output, PathBuf) {
    let dir =
        std::env::temp_dir().join(format!("kinegen-build-script-{case}-{}", std::process::id()));
    let out_dir = dir.join("out");
    std::fs::create_dir_all(&out_dir).expect("temp dir");
    std::fs::copy(description, dir.join("robot.toml")).expect("copy");
    let output = Command::new(env!("CARGO_BIN_EXE_robot_build_script"))
        .arg("robot.toml")
        .current_dir(&dir)
        .env("OUT_DIR", &out_dir)
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("runs");
    (output, dir)
}

/// The guide's sample output, without Cargo's `error: <crate>: ` prefix and its closing line.
fn guide_errors() -> Vec<String> {
    let chapter = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/guide/build-script.md");
    let guide = std::fs::read_to_string(&chapter).expect("docs/guide/build-script.md");
    guide
        .lines()
        .filter_map(|l| l.strip_prefix("error: haptic-shift@0.1.0: "))
        .map(str::to_string)
        .collect()
}

#[test]
fn a_bad_description_gives_cargo_errors_and_no_panic() {
    let (out, dir) = run_build_script(&fixture("haptic_shift_mistakes.toml"), "bad");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    // No panic, no backtrace: the script returns normally and Cargo fails the build.
    assert!(out.status.success(), "{:?}\n{stderr}", out.status);
    assert!(!stderr.contains("panicked") && stderr.is_empty(), "stderr: {stderr}");
    let errors: Vec<&str> =
        stdout.lines().filter_map(|l| l.strip_prefix("cargo::error=")).collect();
    // Every mistake at once, each at its line and column, with a correction where one fits.
    assert_eq!(
        errors,
        [
            "robot.toml:5:3: unknown table `chian`; did you mean `[[chain]]`?",
            "robot.toml:13:1: unknown key `proximl`; did you mean `proximal`?",
            "robot.toml:15:9: `elbow` expects `\"left\"` or `\"right\"`, found `\"lft\"`; did you \
             mean `\"left\"`?",
            "robot.toml:20:10: `distal` must be a finite length > 0 mm, found -5",
        ],
        "{stdout}"
    );
    assert_eq!(errors, guide_errors(), "docs/guide/build-script.md's sample output is stale");
    // Every other line is an instruction Cargo knows.
    for line in stdout.lines().filter(|l| !l.starts_with("cargo::error=")) {
        assert!(line.starts_with("cargo:rerun-if-changed="), "unexpected output `{line}`");
    }
    // Nothing written for a robot with mistakes.
    assert_eq!(std::fs::read_dir(dir.join("out")).expect("out dir").count(), 0);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_good_description_writes_its_file_and_reports_nothing() {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/haptic-shift/robot.toml");
    let (out, dir) = run_build_script(&example, "good");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && out.stderr.is_empty(), "{out:?}");
    assert_eq!(stdout.trim(), "cargo:rerun-if-changed=robot.toml");
    let code = std::fs::read_to_string(dir.join("out/haptic_shift.rs")).expect("generated");
    assert!(code.starts_with("// @generated"));
    let _ = std::fs::remove_dir_all(dir);
}
