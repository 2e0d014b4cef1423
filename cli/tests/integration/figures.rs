//! The figures as a reader of a robotics paper checks them, read back from the SVG the commands
//! write: tick labels, the circle's angle ticks, the line's axis in x per pass, jumps drawn as
//! breaks, the link-style legend, the log axis of the stiffness gap, and heatmaps with cells of
//! one size, end values on the colour bar, whole base markers and a modest file size.

use std::path::Path;
use std::process::Command;

fn run(args: &[&str], out: &Path) {
    let output = Command::new(env!("CARGO_BIN_EXE_kinegen"))
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("runs");
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
}

fn svg(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The text of every `<text>` element.
fn texts(doc: &roxmltree::Document<'_>) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect()
}

fn is_number(t: &str) -> bool {
    !t.is_empty() && t.parse::<f64>().is_ok()
}

#[test]
fn paper_figures_read_as_a_paper_would() {
    let dir = tempfile::tempdir().unwrap();
    run(&["paper"], dir.path());
    for entry in std::fs::read_dir(dir.path()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "svg") {
            let text = svg(&path);
            let doc = roxmltree::Document::parse(&text).unwrap();
            for t in texts(&doc) {
                assert!(!(is_number(&t) && t.ends_with(".0")), "{}: tick `{t}`", path.display());
            }
        }
    }

    // The circle's angle axis: quarter turns, nothing between.
    let circle = svg(&dir.path().join("fig5b_circle_torques.svg"));
    let doc = roxmltree::Document::parse(&circle).unwrap();
    let ticks = texts(&doc);
    let quarters = ["0", "90", "180", "270", "360"];
    let axes = ticks.windows(5).filter(|w| w.iter().zip(&quarters).all(|(a, b)| a == b)).count();
    assert_eq!(axes, 3, "one x axis of quarter turns per actuator: {ticks:?}");
    assert!(!ticks.iter().any(|x| x == "350" || x == "45"), "{ticks:?}");

    // The line's axis: x in mm on each pass, each pass captioned with its load.
    let line = svg(&dir.path().join("fig6b_line_torques.svg"));
    let doc = roxmltree::Document::parse(&line).unwrap();
    let ticks = texts(&doc);
    assert!(ticks.iter().any(|t| t == "150") && ticks.iter().any(|t| t == "250"), "{ticks:?}");
    assert!(!ticks.iter().any(|t| t == "400" || t == "399"), "sample numbers: {ticks:?}");
    for (p, load) in
        ["F = [1, 0] N", "F = [0, −1] N", "F = [−1, 0] N", "F = [0, −1] N"].iter().enumerate()
    {
        assert!(ticks
            .iter()
            .any(|t| t.starts_with(&format!("pass {}", p + 1)) && t.ends_with(load)));
    }
    assert!(ticks.iter().any(|t| t == "x (mm), pass by pass"), "{ticks:?}");

    // Jumps are breaks: no drawn segment spans more than a tenth of a panel's height. The
    // geometric method jumps on the circle, and each pass of the line changes the load.
    for name in ["fig5b_circle_torques.svg", "fig6b_line_torques.svg"] {
        let text = svg(&dir.path().join(name));
        let doc = roxmltree::Document::parse(&text).unwrap();
        let mut pieces = 0;
        // The curves are drawn 2 px wide, the axes and markers 1 px.
        let curves = doc
            .descendants()
            .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke-width") == Some("2"));
        for line in curves {
            let points: Vec<(f64, f64)> = line
                .attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .filter_map(|p| p.split_once(','))
                .map(|(x, y)| (x.parse().unwrap(), y.parse().unwrap()))
                .collect();
            // A panel is 300 px high; its plot area about 240.
            for w in points.windows(2) {
                assert!((w[1].1 - w[0].1).abs() <= 30.0, "{name}: a steep segment {w:?}");
            }
            pieces += 1;
        }
        assert!(pieces > 3 * 4, "{name}: {pieces} polylines, no breaks");
    }

    // The robot figures say what the line styles mean.
    for name in ["fig5a_circle_path.svg", "fig6a_line_path.svg", "fig3_circle_construction.svg"] {
        let text = svg(&dir.path().join(name));
        assert!(text.contains("solid: proximal links"), "{name}");
        assert!(text.contains("dashed: distal links"), "{name}");
    }

    // The stiffness gap on a logarithmic axis, labelled as one.
    let stiffness = svg(&dir.path().join("stiffness_circle.svg"));
    assert!(!stiffness.contains("log10"), "a log10 label on a linear axis");
    let doc = roxmltree::Document::parse(&stiffness).unwrap();
    assert!(texts(&doc).iter().any(|t| t.starts_with("10⁻") || t.contains("×10⁻")));
}

#[test]
fn heatmaps_have_whole_cells_end_values_and_a_modest_size() {
    let dir = tempfile::tempdir().unwrap();
    run(&["map"], dir.path());
    for name in
        ["map_cond.svg", "map_worst_torque.svg", "map_inradius.svg", "map_worst_torque_gap.svg"]
    {
        let path = dir.path().join(name);
        let size = std::fs::metadata(&path).unwrap().len();
        assert!(size < 400_000, "{name}: {size} bytes");
        let text = svg(&path);
        let doc = roxmltree::Document::parse(&text).unwrap();
        // Cells: strokes of one whole-pixel width on whole pixels.
        let widths: std::collections::BTreeSet<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("path"))
            .filter_map(|n| n.attribute("stroke-width"))
            .collect();
        assert_eq!(widths.len(), 1, "{name}: cell sizes {widths:?}");
        let w: u32 = widths.iter().next().unwrap().parse().expect("a whole number of pixels");
        assert!(w >= 2, "{name}: {w} px cells");
        // The colour bar's two end values, in bold.
        let bold = doc
            .descendants()
            .filter(|n| n.has_tag_name("text") && n.attribute("font-weight") == Some("bold"))
            .filter(|n| n.text().is_some_and(|t| t.trim().parse::<f64>().is_ok()))
            .count();
        assert_eq!(bold, 2, "{name}: end values on the colour bar");
        // Three whole base markers, inside the picture.
        let (width, height): (f64, f64) = (
            doc.root_element().attribute("width").unwrap().parse().unwrap(),
            doc.root_element().attribute("height").unwrap().parse().unwrap(),
        );
        let markers: Vec<roxmltree::Node<'_, '_>> = doc
            .descendants()
            .filter(|n| {
                n.has_tag_name("rect")
                    && n.attribute("fill") == Some("#000000")
                    && n.attribute("width") == Some("10")
                    && n.attribute("height") == Some("10")
            })
            .collect();
        assert_eq!(markers.len(), 3, "{name}: base markers");
        for m in markers {
            let x: f64 = m.attribute("x").unwrap().parse().unwrap();
            let y: f64 = m.attribute("y").unwrap().parse().unwrap();
            assert!(x >= 0.0 && y >= 0.0 && x + 10.0 <= width && y + 10.0 <= height);
        }
        for t in texts(&doc) {
            assert!(!(is_number(&t) && t.ends_with(".0")), "{name}: tick `{t}`");
        }
    }
}
