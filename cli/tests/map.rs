//! `kinegen map` at a small resolution: it runs, writes its files, and its numbers agree with
//! the library at a grid point.

use std::process::Command;

use kinegen::distribution::__at_jacobian::preload as preloaded;
use kinegen::distribution::kernel::{
    internal_force_signs, max_abs, rated_min_max, wrench_inradius,
};
use kinegen::distribution::{distribute, DistributionError, Limits, Method};
use kinegen::nalgebra::{Vector2, Vector3};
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

    for name in [
        "map.csv",
        "map_cond.svg",
        "map_min_moment_arm.svg",
        "map_worst_torque.svg",
        "map_inradius.svg",
        "map_worst_torque_gap.svg",
    ] {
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
        "ix,iy,x_mm,y_mm,status,cond_j,min_abs_r_mm,worst_min_max_nmm,inradius_n,\
         worst_exact_nmm,rated_utilisation,preload_status,preload_utilisation"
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
                max_abs(&distribute(&R0, &x, &f, Method::MinMax).unwrap().tau)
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

/// The exact layers: `ρ` and the rated and preloaded feasibility agree with the library at
/// every regular point, the sampled worst case never exceeds the exact `|F| τmax / ρ` and is
/// within 1 % of it (72 directions miss the worst one by at most 2.5°: a relative
/// `1 − cos 2.5° ≈ 0.1 %`), and the summary prints the largest gap and the shares.
#[test]
fn map_exact_layers_bound_the_sampled_worst_case() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("map");
    let output = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .args(["map", "--resolution", "24", "--force", "2", "--tau-max", "250"])
        .args(["--load", "1.5,-0.5", "--preload", "5", "--preload-signs", "1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&output.stderr));
    for name in ["map_inradius.svg", "map_worst_torque_gap.svg", "map_rated_feasible.svg"]
        .into_iter()
        .chain(["map_preload_feasible.svg"])
    {
        let text = std::fs::read_to_string(out.join(name)).unwrap();
        roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(stdout.contains(name), "{name} not reported");
    }

    let csv = std::fs::read_to_string(out.join("map.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let reachable = rows.iter().filter(|r| r[4] != "unreachable").count();
    let tau_max = Vector3::repeat(250.0);
    let load = Vector2::new(1.5, -0.5);
    let (mut largest_gap, mut rated_ok, mut preload_ok) = (0.0f64, 0, 0);
    for r in rows.iter().filter(|r| r[4] == "regular") {
        let v: Vec<f64> = r[5..11].iter().map(|s| s.parse().unwrap()).collect();
        let (sampled, rho, exact, u) = (v[2], v[3], v[4], v[5]);
        let x = Vector2::new(r[2].parse().unwrap(), r[3].parse().unwrap());
        let j = R0.jacobian(&x);
        let want = wrench_inradius(&j, &tau_max);
        assert!((rho - want).abs() <= 1e-12 * want, "{r:?}: ρ {want}");
        assert!((exact - 2.0 * 250.0 / rho).abs() <= 1e-12 * exact, "{r:?}");
        assert!(sampled <= exact * (1.0 + 1e-12), "{r:?}: sampled above the exact worst case");
        assert!(sampled >= exact * 0.99, "{r:?}: 72 directions within 1 %");
        largest_gap = largest_gap.max((exact - sampled) / exact);
        let want = rated_min_max(&j, &load, &tau_max).utilisation;
        assert!((u - want).abs() <= 1e-12 * want, "{r:?}: u {want}");
        rated_ok += usize::from(u <= 1.0);
        let signs = internal_force_signs(&j).unwrap()[1];
        let limits = Limits::new(tau_max).with_preload(signs, Vector3::repeat(5.0));
        match preloaded(&j, &load, &limits) {
            Ok(p) => {
                assert_eq!(r[11], "feasible", "{r:?}");
                let u: f64 = r[12].parse().unwrap();
                assert!((u - p.utilisation).abs() <= 1e-12, "{r:?}");
                preload_ok += 1;
            }
            Err(DistributionError::Infeasible { .. }) => {
                assert!(["preload", "ratings", "preload_and_ratings"].contains(&r[11]), "{r:?}");
                assert_eq!(r[12], "", "{r:?}");
            }
            Err(e) => panic!("{r:?}: {e}"),
        }
    }
    assert!(largest_gap > 0.0 && largest_gap < 0.002, "largest gap {largest_gap}");
    assert!(preload_ok > 0 && preload_ok < reachable, "the preload region is a proper part");
    assert!(rated_ok > preload_ok, "a preload only shrinks the feasible region");

    let printed = |needle: &str| -> f64 {
        let tail = &stdout
            [stdout.find(needle).unwrap_or_else(|| panic!("{needle}:\n{stdout}")) + needle.len()..];
        tail.split_whitespace().next().unwrap().parse().unwrap()
    };
    let gap = printed("(exact − sampled)/exact = ");
    assert!((gap - 100.0 * largest_gap).abs() < 1e-4, "{gap} vs {largest_gap}");
    let share = |n: usize| format!("{n} of {reachable} reachable points");
    assert!(stdout.contains("rated-feasible for F = (1.5, -0.5) N"), "{stdout}");
    assert!(stdout.contains(&share(rated_ok)), "{} in\n{stdout}", share(rated_ok));
    assert!(stdout.contains(&format!("feasible at {}", share(preload_ok))), "{stdout}");
}

/// The heatmaps in `docs/` are what `kinegen map` writes today, byte for byte: refresh them with
/// `kinegen map --resolution 50 --load 1,1 --preload 5 --preload-signs 1 --out DIR` and copy
/// `map_inradius.svg`, `map_preload_feasible.svg` and `map_worst_torque.svg` into `docs/`.
#[test]
fn docs_map_figures_are_current() {
    let dir = tempfile::tempdir().unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .args(["map", "--resolution", "50", "--load", "1,1", "--preload", "5"])
        .args(["--preload-signs", "1", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let docs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs");
    for name in ["map_inradius.svg", "map_preload_feasible.svg", "map_worst_torque.svg"] {
        let new = std::fs::read(dir.path().join(name)).unwrap();
        let old = std::fs::read(docs.join(name)).unwrap();
        assert!(new == old, "docs/{name} is stale");
    }
}

/// A TOML robot's declared ratings are the map's ratings; `--tau-max` overrides them; ratings
/// that differ between chains are refused with a hint, since the map draws one rating.
#[test]
fn map_uses_the_declared_ratings_unless_told_otherwise() {
    let dir = tempfile::tempdir().unwrap();
    let four = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/robots/four_chain.toml"),
    )
    .unwrap();
    let rated = four.replace("elbow = \"left\"\n", "elbow = \"left\"\nrating = 100.0\n");
    let rated = rated.replace("elbow = \"right\"\n", "elbow = \"right\"\nrating = 100.0\n");
    assert_eq!(rated.matches("rating = 100.0").count(), 4);
    let path = dir.path().join("rated.toml");
    std::fs::write(&path, &rated).unwrap();
    let run = |extra: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_kinegen"))
            .args(["map", "--resolution", "12", "--out"])
            .arg(dir.path().join("out"))
            .arg(&path)
            .args(extra)
            .output()
            .unwrap();
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stdout).into_owned()
                + &String::from_utf8_lossy(&out.stderr),
        )
    };
    let (ok, text) = run(&[]);
    assert!(ok && text.contains("with τmax = 100 N·mm on every actuator"), "{text}");
    let (ok, text) = run(&["--tau-max", "250"]);
    assert!(ok && text.contains("with τmax = 250 N·mm on every actuator"), "{text}");
    let mixed = rated.replacen("rating = 100.0", "rating = 150.0", 1);
    std::fs::write(&path, mixed).unwrap();
    let (ok, text) = run(&[]);
    assert!(!ok && text.contains("declares different ratings (150, 100, 100, 100 N·mm)"), "{text}");
    assert!(text.contains("--tau-max"), "{text}");
    let (ok, text) = run(&["--tau-max", "120"]);
    assert!(ok && text.contains("with τmax = 120 N·mm on every actuator"), "{text}");
}
