//! What every command owes its user: a closed pipe ends it quietly, each error is printed once,
//! `--help` states each default once, files go under `--out` (default `kinegen-out/<command>`
//! in the current directory), and user output has consistent names and 1-based chain numbers.

use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn kinegen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_kinegen"))
}

fn fixture(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/toml").join(name)
}

#[test]
fn a_closed_pipe_ends_generate_quietly() {
    // R1's code is far larger than a pipe's buffer, so the writer meets the closed pipe.
    let mut child = kinegen()
        .arg("generate")
        .arg(fixture("r1.toml"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("runs");
    let mut first = String::new();
    {
        let mut reader = BufReader::new(child.stdout.take().expect("stdout"));
        reader.read_line(&mut first).expect("one line");
    } // the reader, and with it the pipe, is dropped here: `| head -1`.
    let out = child.wait_with_output().expect("exits");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(first.starts_with("// @generated"), "{first}");
    assert!(stderr.is_empty(), "not quiet: {stderr}");
    assert!(out.status.success(), "{:?}", out.status);
}

#[test]
fn a_missing_file_is_reported_once() {
    for args in [
        vec!["generate", "no_such_robot.toml"],
        vec!["map", "no_such_robot.toml"],
        vec!["paper", "--robot", "no_such_robot.toml"],
    ] {
        let out = kinegen().args(&args).output().expect("runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        assert!(stderr.starts_with("error: no_such_robot.toml"), "{args:?}: {stderr}");
        assert_eq!(
            stderr.matches("(os error").count(),
            1,
            "{args:?}: the OS error twice: {stderr}"
        );
    }
}

#[test]
fn help_states_each_default_once() {
    for command in ["paper", "map", "forward", "generate"] {
        let out = kinegen().args([command, "--help"]).output().expect("runs");
        let help = String::from_utf8(out.stdout).expect("utf-8");
        // One option per line: its description, then `[default: ..]`.
        for option in help.lines() {
            let mentions = option.to_lowercase().matches("default").count();
            assert!(mentions <= 1, "{command}: a default stated twice:\n{option}");
        }
    }
}

fn run_in(dir: &Path, args: &[&str]) -> Output {
    let out = kinegen().args(args).current_dir(dir).output().expect("runs");
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    out
}

#[test]
fn outputs_go_under_out_with_a_documented_default() {
    let dir = tempfile::tempdir().unwrap();
    run_in(dir.path(), &["map", "--resolution", "8"]);
    assert!(dir.path().join("kinegen-out/map/map.csv").is_file());
    run_in(dir.path(), &["paper", "--samples", "8", "--line-samples", "3"]);
    assert!(dir.path().join("kinegen-out/paper/table.txt").is_file());
    assert!(!dir.path().join("target").exists(), "wrote under ./target");
    let given = dir.path().join("given");
    let out = run_in(dir.path(), &["map", "--resolution", "8", "--out", "given"]);
    assert!(given.join("map.csv").is_file());
    assert!(String::from_utf8_lossy(&out.stdout).contains("given"));
    for command in ["paper", "map"] {
        let out = kinegen().args([command, "--help"]).output().expect("runs");
        let help = String::from_utf8(out.stdout).expect("utf-8");
        assert!(help.contains(&format!("[default: kinegen-out/{command}]")), "{help}");
    }
}

#[test]
fn operation_counts_use_one_column_name() {
    let out = kinegen().args(["generate", "--stats"]).arg(fixture("reference.toml")).output();
    let stdout = String::from_utf8(out.expect("runs").stdout).expect("utf-8");
    let header = stdout.lines().nth(1).expect("header");
    assert!(header.split_whitespace().any(|c| c == "trans"), "{header}");
    assert!(!stdout.contains("transc"), "{stdout}");
    // The generated doc comments use the same name.
    let code = kinegen().arg("generate").arg(fixture("reference.toml")).output().expect("runs");
    let code = String::from_utf8(code.stdout).expect("utf-8");
    assert!(code.contains(" trans (") && !code.contains("transc"));
}

#[test]
fn user_output_numbers_chains_from_one() {
    let dir = tempfile::tempdir().unwrap();
    let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/robots/four_chain.toml");
    let robot = robot.to_str().unwrap();
    run_in(dir.path(), &["paper", "--robot", robot, "--samples", "8", "--line-samples", "3"]);
    let paper = dir.path().join("kinegen-out/paper");
    let path = std::fs::read_to_string(paper.join("fig5a_circle_path.svg")).unwrap();
    for i in 1..=4 {
        assert!(path.contains(&format!(">\nA{i}\n<")), "A{i} missing");
    }
    assert!(!path.contains(">\nA0\n<") && !path.contains(">\nA5\n<"));
    let torques = std::fs::read_to_string(paper.join("fig5b_circle_torques.svg")).unwrap();
    assert!(torques.contains("actuator 1") && torques.contains("actuator 4"));
    assert!(!torques.contains("actuator 0"));
    let csv = std::fs::read_to_string(paper.join("paper.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.contains("min_norm_tau1") && !header.contains("tau0"), "{header}");
    // A path through a hole of the workspace (|a − b| = 70 mm around each base): the failing
    // sample and chain are counted from 1, like the figures' A1–A3.
    let hole = dir.path().join("hole.toml");
    let mut toml = String::from("name = \"Hole\"\n");
    for (x, y) in [(80.0, 0.0), (-40.0, 69.282), (-40.0, -69.282)] {
        toml += &format!(
            "[[chain]]\nbase = [{x}, {y}]\nproximal = 100.0\ndistal = 30.0\nelbow = \"left\"\n"
        );
    }
    std::fs::write(&hole, toml).unwrap();
    let out = kinegen().args(["paper", "--robot"]).arg(&hole).output().expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "the path crosses the hole");
    assert!(stderr.contains("circle sample 1 of 360"), "{stderr}");
    assert!(stderr.contains("chain 1 (A1) cannot reach the pose"), "{stderr}");
    assert!(!stderr.contains("chain 0"), "{stderr}");
}
