//! Bad arguments and unwritable output directories: a message and a non-zero exit, never a
//! report of files written.

use std::process::{Command, Output};

fn kinegen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kinegen")).args(args).output().unwrap()
}

fn assert_fails(output: &Output, needle: &str) {
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "expected failure:\n{stdout}\n{stderr}");
    assert!(stderr.contains(needle), "stderr lacks `{needle}`:\n{stderr}");
    assert!(!stderr.contains("panicked"), "a panic, not an error:\n{stderr}");
    assert!(!stdout.contains("wrote"), "reported files despite failing:\n{stdout}");
}

#[test]
fn an_out_dir_under_a_regular_file_fails_with_the_path() {
    let file = tempfile::NamedTempFile::new().unwrap();
    let out = file.path().join("sub");
    let out = out.to_str().unwrap();
    for command in ["paper", "map"] {
        let mut args = vec![command, "--out", out];
        if command == "map" {
            args.extend(["--resolution", "8"]);
        }
        let output = kinegen(&args);
        assert_fails(&output, "error: cannot create the output directory");
        assert_fails(&output, out);
    }
}

#[test]
fn bad_arguments_are_rejected() {
    assert_fails(&kinegen(&["paper", "--samples", "0"]), "--samples");
    assert_fails(&kinegen(&["paper", "--samples", "many"]), "--samples");
    assert_fails(&kinegen(&["map", "--force", "-1"]), "finite positive");
    assert_fails(&kinegen(&["map", "--force", "inf"]), "finite positive");
    assert_fails(&kinegen(&["map", "--resolution", "1"]), "--resolution");
    for (args, needle) in [
        (vec!["--tau-max", "0"], "finite positive torque"),
        (vec!["--tau-max", "-300"], "finite positive torque"),
        (vec!["--tau-max", "nan"], "finite positive torque"),
        (vec!["--load", "1"], "the load is FX,FY"),
        (vec!["--load", "1,x"], "`x` in the load"),
        (vec!["--load", "1,2,3,4"], "the load is FX,FY"),
        (vec!["--load", "1,2,3"], "a point robot"),
        (vec!["--preload", "5"], "--load"),
        (vec!["--load", "1,1", "--preload", "-1"], "finite torque >= 0"),
        (vec!["--load", "1,1", "--preload", "1", "--preload-signs", "2"], "--preload-signs"),
        (vec!["--load", "1,1", "--preload-signs", "1"], "--preload"),
        (vec!["--robot", "r1", "--load", "1,1", "--preload", "1"], "one actuator more"),
    ] {
        let mut all = vec!["map", "--resolution", "4", "--out", "/nonexistent/never-written"];
        all.extend(args);
        assert_fails(&kinegen(&all), needle);
    }
    for (args, needle) in [
        (vec!["--tau-max", "0"], "finite positive torque"),
        (vec!["--tau-max", "inf"], "finite positive torque"),
        (vec!["--preload", "10"], "--tau-max"),
        (vec!["--tau-max", "300", "--preload", "-2"], "finite torque >= 0"),
        (vec!["--tau-max", "300", "--preload-signs", "x"], "--preload-signs"),
    ] {
        let mut all = vec!["paper", "--out", "/nonexistent/never-written"];
        all.extend(args);
        assert_fails(&kinegen(&all), needle);
    }
    assert_fails(&kinegen(&["frobnicate"]), "frobnicate");
    assert_fails(&kinegen(&[]), "Usage");
}
