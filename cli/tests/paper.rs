//! `kinegen paper` end to end: the printed table against an independent recomputation through
//! `kinegen::distribution`, the CSV's shape and contents, and every SVG parsing as XML.

use std::process::Command;

use kinegen::distribution::kernel::{internal_force_signs, max_abs, min_max, wrench_inradius};
use kinegen::distribution::{distribute, Distributor, Method, StiffnessTarget};
use kinegen::nalgebra::{Vector2, Vector3};
use kinegen::{ParallelRobot, Robot};

/// R0 of docs/model.md §6, declared again so the test does not share the CLI's code.
#[derive(Robot)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
struct R0;

const METHODS: [Method; 4] =
    [Method::MinNorm, Method::WeightedPseudoInverse, Method::Geometric, Method::MinMax];

/// A sampled path: its name and (pose, load) per sample.
type Path = (&'static str, Vec<(Vector2<f64>, Vector2<f64>)>);

/// (pose, load) of every sample, by the paths and sampling convention of docs/model.md §6.
fn paths() -> [Path; 2] {
    let c = Vector2::new(200.0, 115.47005383792515);
    let mut circle = Vec::new();
    for k in 0..360 {
        let angle = (k as f64).to_radians();
        circle.push((
            c + Vector2::new(50.0 * angle.cos(), 50.0 * angle.sin()),
            Vector2::new(1.0, 1.0),
        ));
    }
    let mut line = Vec::new();
    let loads = [(1.0, 0.0), (0.0, -1.0), (-1.0, 0.0), (0.0, -1.0)];
    for (pass, &(fx, fy)) in loads.iter().enumerate() {
        for k in 0..100 {
            let x = if pass % 2 == 0 {
                150.0 + k as f64 * 100.0 / 99.0
            } else {
                250.0 - k as f64 * 100.0 / 99.0
            };
            line.push((Vector2::new(x, c.y), Vector2::new(fx, fy)));
        }
    }
    [("circle", circle), ("line", line)]
}

/// Per path: the torques of every method at every sample.
fn torques() -> Vec<(&'static str, Vec<[Vector3<f64>; 4]>)> {
    paths()
        .into_iter()
        .map(|(name, samples)| {
            let tau = samples
                .iter()
                .map(|(x, f)| {
                    METHODS.map(|m| distribute(&R0, x, f, m).expect("R0's paths are regular").tau)
                })
                .collect();
            (name, tau)
        })
        .collect()
}

fn run_paper(out: &std::path::Path) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .args(["paper", "--out"])
        .arg(out)
        .output()
        .expect("the binary runs");
    let stdout = String::from_utf8(output.stdout).expect("utf-8 stdout");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "kinegen paper failed:\n{stdout}\n{stderr}");
    stdout
}

/// `(path, method) -> (peak, mean)` as printed.
fn printed_rows(stdout: &str) -> Vec<(String, String, f64, f64)> {
    stdout
        .lines()
        .filter_map(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            if t.len() < 4 || !(t[0] == "circle" || t[0] == "line") {
                return None;
            }
            Some((t[0].to_string(), t[1].to_string(), t[2].parse().ok()?, t[3].parse().ok()?))
        })
        .collect()
}

#[test]
fn paper_prints_the_library_numbers_and_writes_csv_and_svgs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let stdout = run_paper(&out);

    // The table equals an independent recomputation (printed to 2 decimals).
    let rows = printed_rows(&stdout);
    assert_eq!(rows.len(), 8, "eight table rows expected:\n{stdout}");
    let expected_peaks =
        [("circle", [234.86, 196.29, 244.69, 184.19]), ("line", [154.41, 131.69, 165.34, 128.34])];
    let computed = torques();
    for ((name, tau), (name2, acceptance)) in computed.iter().zip(expected_peaks) {
        assert_eq!(*name, name2);
        for (m, method) in METHODS.iter().enumerate() {
            let values: Vec<f64> = tau.iter().map(|t| max_abs(&t[m])).collect();
            let peak = values.iter().copied().fold(0.0, f64::max);
            let mean = values.iter().sum::<f64>() / values.len() as f64;
            let row = rows
                .iter()
                .find(|r| r.0 == *name && r.1 == method.name())
                .unwrap_or_else(|| panic!("no row for {name} {method}:\n{stdout}"));
            assert!(
                (row.2 - peak).abs() <= 0.0051,
                "{name} {method}: printed peak {} vs {peak}",
                row.2
            );
            assert!(
                (row.3 - mean).abs() <= 0.0051,
                "{name} {method}: printed mean {} vs {mean}",
                row.3
            );
            assert!(
                (peak - acceptance[m]).abs() <= 0.05,
                "{name} {method}: peak {peak} vs {}",
                acceptance[m]
            );
        }
    }
    assert!(stdout.contains("21.28 %"), "the corrected paper ratio is shown:\n{stdout}");
    assert!(!stdout.contains("Ratings"), "no rated table without --tau-max:\n{stdout}");

    // The CSV: expected columns, 360 + 400 rows, the torques of the library.
    let csv = std::fs::read_to_string(out.join("paper.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut expected = vec!["path", "index", "x_mm", "y_mm", "fx_n", "fy_n"];
    let methods = ["min_norm", "weighted", "geometric", "min_max"];
    let names: Vec<String> = methods
        .iter()
        .flat_map(|m| ["tau1", "tau2", "tau3", "max"].map(|c| format!("{m}_{c}")))
        .collect();
    expected.extend(names.iter().map(String::as_str));
    assert_eq!(header, expected);
    let body: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(body.len(), 760);
    assert_eq!(body.iter().filter(|r| r[0] == "circle").count(), 360);
    assert_eq!(body.iter().filter(|r| r[0] == "line").count(), 400);
    let flat: Vec<&[Vector3<f64>; 4]> = computed.iter().flat_map(|(_, t)| t.iter()).collect();
    let all_paths = paths();
    let poses: Vec<&(Vector2<f64>, Vector2<f64>)> =
        all_paths.iter().flat_map(|(_, s)| s.iter()).collect();
    for ((row, tau), (x, f)) in body.iter().zip(&flat).zip(&poses) {
        assert_eq!(row.len(), expected.len());
        let v: Vec<f64> = row[2..].iter().map(|s| s.parse().unwrap()).collect();
        for (got, want) in v[..4].iter().zip([x.x, x.y, f.x, f.y]) {
            assert!((got - want).abs() < 1e-9, "pose or load {got} vs {want}");
        }
        for m in 0..4 {
            for i in 0..3 {
                assert!((v[4 + 4 * m + i] - tau[m][i]).abs() < 1e-9, "{row:?}");
            }
            assert!((v[4 + 4 * m + 3] - max_abs(&tau[m])).abs() < 1e-9);
        }
    }

    // Every SVG is well-formed XML with an <svg> root; the expected figures are there.
    let mut svgs = 0;
    for entry in std::fs::read_dir(&out).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        assert!(!name.ends_with(".tmp"), "temporary file left behind: {name}");
        if name.ends_with(".svg") {
            let text = std::fs::read_to_string(&path).unwrap();
            let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(doc.root_element().tag_name().name(), "svg", "{name}");
            svgs += 1;
        }
    }
    assert_eq!(svgs, 11);
    for name in [
        "fig3_circle_construction.svg",
        "fig3_line_construction.svg",
        "psi_along_paths.svg",
        "fig5a_circle_path.svg",
        "fig5b_circle_torques.svg",
        "fig5c_circle_max_torque.svg",
        "fig6a_line_path.svg",
        "fig6b_line_torques.svg",
        "fig6c_line_max_torque.svg",
        "stiffness_circle.svg",
        "stiffness_active_circle.svg",
        "table.txt",
    ] {
        assert!(out.join(name).is_file(), "{name} missing");
        assert!(stdout.contains(name), "{name} not reported");
    }
}

/// `--speed`: the circle in motion. The printed peaks against an independent recomputation
/// (the test's own circle kinematics and `kinegen::motion`), growing with speed; the at-rest row
/// is the static circle's.
#[test]
fn speed_runs_the_circle_in_motion() {
    use kinegen::motion::distribute_in_motion;
    use kinegen::reference::LoadedR0;
    let dir = tempfile::tempdir().expect("tempdir");
    let out = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .args(["paper", "--speed", "--samples", "72", "--line-samples", "10", "--out"])
        .arg(dir.path())
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(dir.path().join("speed.txt")).expect("speed.txt");
    for svg in ["speed_peaks.svg", "speed_fast_lap.svg"] {
        let s = std::fs::read_to_string(dir.path().join(svg)).expect("svg");
        roxmltree::Document::parse(&s).expect("valid svg");
    }
    let c = Vector2::new(200.0, 115.47005383792515);
    let mut last = [0.0; 4];
    for (row, period) in [f64::INFINITY, 4.0, 2.0, 1.0, 0.5, 0.25].into_iter().enumerate() {
        let omega = std::f64::consts::TAU / period;
        let mut peak = [0.0f64; 4];
        for k in 0..72 {
            let a = std::f64::consts::TAU * k as f64 / 72.0;
            let x = c + 50.0 * Vector2::new(a.cos(), a.sin());
            let xd = 50.0 * omega * Vector2::new(-a.sin(), a.cos());
            let xdd = -50.0 * omega * omega * Vector2::new(a.cos(), a.sin());
            for (m, method) in METHODS.iter().enumerate() {
                let tau = distribute_in_motion(
                    &LoadedR0,
                    &x,
                    &xd,
                    &xdd,
                    &Vector2::new(1.0, 1.0),
                    *method,
                )
                .map(|d| d.tau)
                .expect("distributes");
                peak[m] = peak[m].max(max_abs(&tau));
            }
        }
        let line = text.lines().filter(|l| l.contains("mm/s")).nth(row).expect("a row per period");
        for (m, p) in peak.iter().enumerate() {
            assert!(line.contains(&format!("{p:.2}")), "period {period}: {p:.2} not in {line}");
            if m != 2 && row > 0 {
                // Faster laps need more torque (the geometric method's virtual chains may not).
                assert!(*p > last[m], "period {period}: {p} after {}", last[m]);
            }
        }
        if row == 0 {
            let stat: Vec<f64> = METHODS
                .iter()
                .map(|&method| {
                    (0..72)
                        .map(|k| {
                            let a = std::f64::consts::TAU * k as f64 / 72.0;
                            let x = c + 50.0 * Vector2::new(a.cos(), a.sin());
                            max_abs(
                                &distribute(&R0, &x, &Vector2::new(1.0, 1.0), method).unwrap().tau,
                            )
                        })
                        .fold(0.0, f64::max)
                })
                .collect();
            for (p, s) in peak.iter().zip(&stat) {
                assert!((p - s).abs() <= 1e-9 * s, "at rest {p} vs static {s}");
            }
        }
        last = peak;
    }
}

/// The figures in `docs/` are what `kinegen paper --speed` writes today, byte for byte: refresh
/// them with `cargo run --release -p kinegen-cli -- paper --speed --out docs`.
#[test]
fn docs_figures_are_current() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .args(["paper", "--speed", "--out"])
        .arg(dir.path())
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let docs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs");
    let mut compared = 0;
    for entry in std::fs::read_dir(dir.path()).expect("output") {
        let path = entry.expect("entry").path();
        let Some(name) = path.file_name() else { continue };
        let committed = docs.join(name);
        if committed.exists() {
            let (new, old) = (std::fs::read(&path).unwrap(), std::fs::read(&committed).unwrap());
            assert!(new == old, "docs/{} is stale", name.to_string_lossy());
            compared += 1;
        }
    }
    assert!(compared >= 6, "only {compared} figures compared");
}

/// `--tau-max`: the rated table's rows for every method against the test's own peaks, the
/// continuity check, and the centroid block against the library.
#[test]
fn tau_max_prints_the_rated_table_and_the_centroid_block() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .args(["paper", "--samples", "36", "--line-samples", "10", "--tau-max", "300", "--out"])
        .arg(dir.path())
        .output()
        .expect("runs");
    let stdout = String::from_utf8(out.stdout).expect("utf-8");
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(dir.path().join("rated.txt")).expect("rated.txt");
    assert!(stdout.contains(&text), "rated.txt is what was printed");
    assert!(text.contains("τmax = 300 N·mm on every actuator"), "{text}");
    assert!(text.contains("docs/model.md §11"), "{text}");
    let csv = std::fs::read_to_string(dir.path().join("rated.csv")).expect("rated.csv");
    assert_eq!(csv.lines().count(), 1 + 36 + 40);

    // The four methods: peak u = peak / 300 and load scale = 1 / peak u, on the test's own
    // 36-sample circle.
    let c = Vector2::new(200.0, 115.47005383792515);
    let circle: Vec<Vector2<f64>> = (0..36)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 36.0;
            c + 50.0 * Vector2::new(a.cos(), a.sin())
        })
        .collect();
    let row = |path: &str, label: &str| -> Vec<String> {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{path:<7} {label} ")))
            .unwrap_or_else(|| panic!("no {path} {label} row:\n{text}"));
        line[8 + label.len()..].split_whitespace().map(str::to_string).collect()
    };
    for (m, method) in METHODS.iter().enumerate() {
        let peak = circle
            .iter()
            .map(|x| max_abs(&distribute(&R0, x, &Vector2::new(1.0, 1.0), *method).unwrap().tau))
            .fold(0.0, f64::max);
        let r = row("circle", method.name());
        let (u, scale): (f64, f64) = (r[0].parse().unwrap(), r[1].parse().unwrap());
        assert!((u - peak / 300.0).abs() < 6e-5, "{method}: {u} vs {}", peak / 300.0);
        assert!((scale - 300.0 / peak).abs() < 6e-5, "{method}: {scale}");
        if m == 3 {
            let rated = row("circle", "rated min-max");
            assert_eq!(rated[..2], r[..2], "equal ratings: rated min-max is min-max");
        }
    }
    // Rated min-max and preloaded are continuous: their steps shrink with 4× the samples
    // (about 4× once the sampling resolves the path; this coarse run gets 2.9 to 4); the
    // geometric method's jump does not.
    for path in ["circle", "line"] {
        for label in ["rated min-max", "preloaded (P = 30 N·mm)"] {
            let shrink: f64 = row(path, label)[4].parse().unwrap();
            assert!((2.5..4.5).contains(&shrink), "{path} {label}: {shrink}");
        }
    }
    let shrink: f64 = row("circle", "geometric")[4].parse().unwrap();
    assert!(shrink < 1.1, "the geometric method jumps: {shrink}");
    assert!(text.contains("circle: geometric jumps by"), "{text}");

    // The centroid block.
    let j = R0.jacobian(&c);
    let rho = wrench_inradius(&j, &Vector3::repeat(300.0));
    assert!(text.contains(&format!("wrench inradius ρ = {rho:.4} N")), "{text}");
    // n ∝ (1, 1, 1) at c, so τ_i − τ_j is the same for every solution: the min-max torques
    // (z, −z, ·) leave 300 − 2z for a preload of either sign.
    let z = max_abs(&min_max(&j, &Vector2::new(1.0, 1.0)));
    let pmax = 300.0 - 2.0 * z;
    let [s0, s1] = internal_force_signs(&j).unwrap();
    assert!(text.contains(&format!("pattern 0 (+, +, +): 0 .. {pmax:.4} N·mm")), "{text}");
    assert!(text.contains(&format!("pattern 1 (−, −, −): 0 .. {pmax:.4} N·mm")), "{text}");
    assert_eq!((s0, s1), (Vector3::repeat(1.0), Vector3::repeat(-1.0)));
    let k = Vector3::repeat(1e3);
    let f = Vector2::new(1.0, 1.0);
    let best = Distributor::new(&R0)
        .with_ratings(Vector3::repeat(300.0))
        .stiffen(&c, &f, &k, StiffnessTarget::MinEigenvalue)
        .unwrap()
        .stiffness
        .unwrap();
    assert!(text.contains(&format!("no preload): λ_min(K) = {:.6} N/mm", best.value)), "{text}");
    let at_min_max = R0.stiffness(&c, &min_max(&j, &f), &k).symmetric_eigenvalues().min();
    assert!(text.contains(&format!("at the min-max torques: {at_min_max:.6} N/mm")), "{text}");
    assert!(best.value > at_min_max);
    // The default pattern is the stiffening one, the default preload 10 % of τmax.
    assert!(text.contains("s = (−, −, −) (internal-force pattern 1, the one whose"), "{text}");

    // Ratings too small for the load are a finding, not a failure.
    let out = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .args(["paper", "--samples", "8", "--line-samples", "3", "--tau-max", "1", "--out"])
        .arg(dir.path())
        .output()
        .expect("runs");
    let stdout = String::from_utf8(out.stdout).expect("utf-8");
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.contains("the load exceeds the ratings here"), "{stdout}");
    assert!(stdout.contains("8 of 8"), "the preload is infeasible everywhere:\n{stdout}");
}

/// The readings table: the peaks of the three alternative readings of the geometric method on
/// R0 (N·mm, ±0.01), regression values of this project (the paper publishes none).
#[test]
fn readings_table_pins_the_alternative_readings() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .args(["paper", "--out"])
        .arg(dir.path())
        .output()
        .expect("runs");
    let stdout = String::from_utf8(out.stdout).expect("utf-8");
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    let block = stdout.split("Readings of the geometric method").nth(1).expect("readings table");
    let expected = [
        ("geometric all chains", 229.00, 165.98),
        ("geometric line forces kept", 231.37, 152.98),
        ("geometric mean arm", 230.59, 152.21),
    ];
    for (label, circle, line) in expected {
        let row = block.lines().find(|l| l.starts_with(label)).expect(label);
        let numbers: Vec<f64> =
            row[label.len()..].split_whitespace().map(|v| v.parse().expect("number")).collect();
        assert_eq!(numbers.len(), 2, "{row}");
        assert!((numbers[0] - circle).abs() <= 0.01, "{label} circle: {row}");
        assert!((numbers[1] - line).abs() <= 0.01, "{label} line: {row}");
    }
    assert!(block.lines().any(|l| l.starts_with("geometric A (default)")), "{block}");
}
