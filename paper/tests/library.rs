//! The library as the CLI calls it: the generic path on R0 is the paper's path, the options only
//! R0 has are refused elsewhere, the files are the ones `docs/` holds, and errors number chains
//! as the figures do. The printed table and the figures' bytes are checked through the binary
//! (`cli/tests/paper.rs`, `cli/tests/figures.rs`).

use kinegen::distribution::{distribute, Method};
use kinegen::nalgebra::Vector2;
use kinegen::reference::{R0, R1};
use kinegen_paper::{
    base_centroid, centroid, distribution_message, placement, reproduce, reproduce_on, Options,
};

/// Fewer samples than the paper's, enough to cover both paths and every pass.
fn small() -> Options {
    Options { samples: 36, line_samples: 10, ..Options::default() }
}

fn file<'a>(report: &'a kinegen_paper::Report, name: &str) -> &'a [u8] {
    &report.files.iter().find(|f| f.name == name).unwrap_or_else(|| panic!("no {name}")).contents
}

/// On R0 the placement is the identity (centred on c, scale exactly 1), so the generic path,
/// which `--robot` takes for every other robot, distributes the same loads at the same poses as
/// the paper's table: the CSVs are the same bytes.
#[test]
fn the_generic_path_on_r0_is_the_papers() {
    let (c, scale) = placement(&R0).expect("R0's centroid is reachable");
    assert_eq!((c, scale), (centroid(), 1.0));
    assert_eq!(base_centroid(&R0), centroid());
    let paper = reproduce(&small()).expect("the paper's run");
    let generic = reproduce_on(&R0, "R0", &small()).expect("the generic run");
    let (a, b) = (file(&paper, "paper.csv"), file(&generic, "paper.csv"));
    assert_eq!(a.iter().filter(|&&c| c == b'\n').count(), 1 + 36 + 4 * 10);
    assert!(a == b, "the generic path's paper.csv differs from the paper's on R0");
}

/// `speed`, the preload and `search` are R0's experiments; on another robot they are refused,
/// not silently ignored. `tau_max` is not: it rates the other robot's actuators.
#[test]
fn options_only_r0_has_are_refused_on_other_robots() {
    let cases = [
        (Options { speed: true, ..small() }, "--speed"),
        (Options { tau_max: Some(300.0), preload: Some(10.0), ..small() }, "--preload"),
        (Options { search: Some(2), ..small() }, "--search"),
    ];
    for (options, flag) in cases {
        let e = reproduce_on(&R1, "R1", &options).err().expect("refused");
        assert_eq!(
            e.to_string(),
            format!("{flag} runs on R0 only (the robot of the paper's table), not on R1")
        );
    }
    let ok = reproduce_on(&R1, "R1", &small()).expect("R1 runs the two paths");
    assert!(ok.table.contains("pose task at γ = 0"), "{}", ok.table);
}

/// The files of a run, in writing order, under the names the guide links to in `docs/`.
#[test]
fn reproduce_writes_the_files_docs_shows() {
    let report = reproduce(&Options { speed: true, ..small() }).expect("the paper's run");
    let names: Vec<&str> = report.files.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "paper.csv",
            "table.txt",
            "fig5a_circle_path.svg",
            "fig5b_circle_torques.svg",
            "fig5c_circle_max_torque.svg",
            "fig6a_line_path.svg",
            "fig6b_line_torques.svg",
            "fig6c_line_max_torque.svg",
            "stiffness_circle.svg",
            "stiffness_active_circle.svg",
            "fig3_circle_construction.svg",
            "fig3_line_construction.svg",
            "psi_along_paths.svg",
            "speed.csv",
            "speed.txt",
            "speed_peaks.svg",
            "speed_fast_lap.svg",
        ]
    );
    let docs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs");
    for name in names.iter().filter(|n| n.ends_with(".svg")) {
        assert!(docs.join(name).exists(), "docs/{name} is missing");
    }
    // The printed table is table.txt followed by each extra's own table.
    let text = |name| String::from_utf8(file(&report, name).to_vec()).expect("UTF-8");
    let (table, speed) = (text("table.txt"), text("speed.txt"));
    assert_eq!(report.table, format!("{table}\n{speed}"));
}

/// Errors name chains from 1 with their base joint, as the figures label them (A1, A2, A3).
#[test]
fn errors_number_chains_as_the_figures_do() {
    let far = Vector2::new(1000.0, 0.0);
    let e = distribute(&R0, &far, &Vector2::new(1.0, 1.0), Method::MinNorm).unwrap_err();
    assert_eq!(
        distribution_message(&e),
        "chain 1 (A1) cannot reach the pose: it is 600 mm outside its workspace"
    );
}

/// With ratings the other robot's table gains each method's peak utilisation, which is its peak
/// torque over the rating when every actuator has the same one; without, the table is as before.
#[test]
fn ratings_add_the_peak_utilisation_on_other_robots() {
    let plain = reproduce_on(&R1, "R1", &small()).expect("R1 runs");
    assert!(!plain.table.contains("peak u"), "{}", plain.table);
    let rated = reproduce_on(&R1, "R1", &Options { tau_max: Some(250.0), ..small() }).expect("R1");
    assert!(rated.table.contains("τmax = (250, 250, 250) N·mm (--tau-max)"), "{}", rated.table);
    let mut rows = 0;
    for line in rated.table.lines().filter(|l| l.starts_with("circle ") || l.starts_with("line ")) {
        let cols: Vec<&str> = line.split_whitespace().collect();
        let peak: f64 = cols[2].parse().expect("peak");
        let u: f64 = cols.last().expect("peak u").parse().expect("a number");
        // The peak is printed to 0.01 N·mm and u to 1e-4.
        assert!((u - peak / 250.0).abs() <= 0.005 / 250.0 + 5e-5, "{line}");
        rows += 1;
    }
    assert_eq!(rows, 2 * 3, "two paths, three methods on a pose robot:\n{}", rated.table);
}
