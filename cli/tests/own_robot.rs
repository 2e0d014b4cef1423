//! The commands on a robot of the user's own, from a TOML description evaluated at run time:
//! `kinegen map ROBOT.toml` and `kinegen paper --robot ROBOT.toml`, against the same robot
//! compiled by the derive, and the errors for descriptions the commands cannot evaluate.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use kinegen::distribution::kernel::max_abs;
use kinegen::distribution::{distribute, Method};
use kinegen::nalgebra::Vector2;
use kinegen::{ParallelRobot, Robot};

/// `examples/robots/four_chain.toml`, compiled.
#[derive(Robot)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 250.0, distal = 250.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 250.0, distal = 250.0, elbow = "right")]
#[chain(base = [400.0, 400.0], proximal = 250.0, distal = 250.0, elbow = "left")]
#[chain(base = [0.0, 400.0], proximal = 250.0, distal = 250.0, elbow = "right")]
struct FourChain;

fn four_chain() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/robots/four_chain.toml")
}

fn kinegen(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kinegen")).args(args).output().expect("runs")
}

fn ok(output: &Output) -> String {
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(output.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    stdout
}

#[test]
fn map_of_a_toml_robot_agrees_with_the_compiled_robot() {
    let dir = tempfile::tempdir().unwrap();
    let robot = four_chain();
    let out = kinegen(&[
        "map".as_ref(),
        robot.as_os_str(),
        "--resolution".as_ref(),
        "24".as_ref(),
        "--out".as_ref(),
        dir.path().as_os_str(),
    ]);
    let stdout = ok(&out);
    assert!(stdout.contains("FourChain workspace map"), "{stdout}");
    let csv = std::fs::read_to_string(dir.path().join("map.csv")).unwrap();
    let mut checked = 0;
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let x = Vector2::new(f[2].parse().unwrap(), f[3].parse().unwrap());
        let reachable = FourChain.check_pose(&x).is_ok();
        if f[4] == "regular" {
            let arm: f64 = f[6].parse().unwrap();
            let want = FourChain.moment_arms(&x).abs().min();
            assert!((arm - want).abs() <= 1e-9 * want, "{line}: min |r_i| {want}");
            checked += 1;
        } else if f[4] == "unreachable" {
            assert!(!reachable, "{line}: the compiled robot reaches it");
        }
    }
    assert!(checked > 100, "only {checked} regular points");
    // The same robot by `--robot FILE`.
    let again = kinegen(&[
        "map".as_ref(),
        "--robot".as_ref(),
        robot.as_os_str(),
        "--resolution".as_ref(),
        "24".as_ref(),
        "--out".as_ref(),
        dir.path().join("again").as_os_str(),
    ]);
    ok(&again);
    assert_eq!(std::fs::read_to_string(dir.path().join("again/map.csv")).unwrap(), csv);
}

#[test]
fn paper_on_a_toml_robot_uses_the_documented_scaling() {
    let dir = tempfile::tempdir().unwrap();
    let robot = four_chain();
    let out = kinegen(&[
        "paper".as_ref(),
        "--robot".as_ref(),
        robot.as_os_str(),
        "--samples".as_ref(),
        "36".as_ref(),
        "--line-samples".as_ref(),
        "10".as_ref(),
        "--out".as_ref(),
        dir.path().as_os_str(),
    ]);
    let stdout = ok(&out);
    // The scaling of `--help`: centred on the base centroid, scaled by the reach margin about it
    // relative to R0's, 400 − 400/√3 mm.
    let c = Vector2::new(200.0, 200.0);
    let s = (500.0 - 200.0 * 2f64.sqrt()) / (400.0 - 400.0 / 3f64.sqrt());
    assert!(stdout.contains(&format!("s = {s:.4}")), "{stdout}");
    for (k, method) in Method::ALL.iter().enumerate() {
        let circle = (0..36)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / 36.0;
                let x = c + 50.0 * s * Vector2::new(t.cos(), t.sin());
                max_abs(&distribute(&FourChain, &x, &Vector2::new(1.0, 1.0), *method).unwrap().tau)
            })
            .fold(0.0, f64::max);
        let row = stdout
            .lines()
            .find(|l| l.starts_with(&format!("circle  {:<10} ", method.name())))
            .unwrap_or_else(|| panic!("no row {k}:\n{stdout}"));
        let peak: f64 = row.split_whitespace().nth(2).unwrap().parse().unwrap();
        assert!((peak - circle).abs() <= 0.005 + 1e-9 * circle, "{row}: peak {circle}");
    }
    for name in ["paper.csv", "table.txt", "fig5a_circle_path.svg", "fig6b_line_torques.svg"] {
        assert!(dir.path().join(name).is_file(), "{name} missing");
    }
    let csv = std::fs::read_to_string(dir.path().join("paper.csv")).unwrap();
    assert!(csv.starts_with("path,index,x_mm,y_mm,fx_n,fy_n,min_norm_tau1,"), "{csv}");
    assert!(csv.lines().next().unwrap().contains("min_max_tau4,min_max_max"));
    assert_eq!(csv.lines().count(), 1 + 36 + 40);
}

fn fails(args: &[&std::ffi::OsStr], needle: &str) {
    let out = kinegen(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "expected failure: {stderr}");
    assert!(stderr.contains(needle), "stderr lacks `{needle}`:\n{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.lines().filter(|l| l.starts_with("error")).count(), 1, "{stderr}");
}

#[test]
fn descriptions_the_commands_cannot_evaluate_are_refused_once() {
    let dir = tempfile::tempdir().unwrap();
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/toml");
    let param = fixtures.join("platform_param.toml");
    fails(&["map".as_ref(), param.as_os_str()], "is read from `self`");
    let bad = fixtures.join("unknown_key.toml");
    fails(&["map".as_ref(), bad.as_os_str()], "unknown_key.toml:");
    // One more chain than every command evaluates (`kinegen_interp::CHAINS`).
    let mut nine = String::from("name = \"Nine\"\n");
    for i in 0..9 {
        let a = std::f64::consts::TAU * i as f64 / 9.0;
        nine += &format!(
            "[[chain]]\nbase = [{}, {}]\nproximal = 200.0\ndistal = 200.0\nelbow = \"left\"\n",
            200.0 * a.cos(),
            200.0 * a.sin()
        );
    }
    let path = dir.path().join("nine.toml");
    std::fs::write(&path, nine).unwrap();
    fails(
        &["map".as_ref(), path.as_os_str()],
        "9 chains for 2 task coordinates cannot be evaluated",
    );
    fails(&["paper".as_ref(), "--robot".as_ref(), path.as_os_str()], "9 chains for 2 task");
    fails(&["paper".as_ref(), "--robot".as_ref(), "r9".as_ref()], "neither r0, r1, r2");
    let robot = four_chain();
    fails(
        &["paper".as_ref(), "--robot".as_ref(), robot.as_os_str(), "--speed".as_ref()],
        "--speed runs on R0 only",
    );
}

/// R0 from its TOML description, through the run-time evaluation and the scaled paths (s = 1),
/// gives the table of the compiled R0: the same peaks and means to the printed digit.
#[test]
fn paper_on_r0_from_toml_reproduces_the_compiled_table() {
    let dir = tempfile::tempdir().unwrap();
    let toml = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/toml/reference.toml");
    let args = |out: &Path| -> Vec<std::ffi::OsString> {
        ["paper", "--samples", "72", "--line-samples", "20", "--out"]
            .iter()
            .map(Into::into)
            .chain([out.as_os_str().to_owned()])
            .collect()
    };
    let rows = |stdout: &str| -> Vec<String> {
        stdout
            .lines()
            .filter(|l| l.starts_with("circle  ") || l.starts_with("line    "))
            .map(|l| l.split_whitespace().take(4).collect::<Vec<_>>().join(" "))
            .collect()
    };
    let compiled =
        Command::new(env!("CARGO_BIN_EXE_kinegen")).args(args(&dir.path().join("a"))).output();
    let compiled = rows(&ok(&compiled.expect("runs")));
    let mut from_file = args(&dir.path().join("b"));
    from_file.extend(["--robot".into(), toml.into_os_string()]);
    let interpreted = Command::new(env!("CARGO_BIN_EXE_kinegen")).args(from_file).output();
    let stdout = ok(&interpreted.expect("runs"));
    assert!(stdout.contains("s = 1.0000"), "{stdout}");
    assert_eq!(rows(&stdout), compiled);
    assert_eq!(compiled.len(), 8, "{compiled:?}");
}
