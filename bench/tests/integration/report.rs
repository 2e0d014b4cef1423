//! The report's structure (not its numbers: no timing assertions), the JSON rendering, and the
//! operation counts' source.

use kinegen_bench::counts::r1_op_counts;
use kinegen_bench::{op_counts, run, Function, Method, Options};

#[test]
fn quick_report_has_every_row_and_cell() {
    let report = run(&Options::quick());
    assert_eq!(report.poses, 360);
    assert_eq!(report.rows.len(), Function::ALL.len());
    let cells = |f| report.row(f).expect("row").cells.len();
    // IK: kinegen f64, f64x4, batch, batch by entry and loop, and the hand-written trig.
    assert_eq!(cells(Function::Ik), 6);
    // J, J+H, K: kinegen f64, f64x4, batch, batch by entry and loop, wrenfold per call and in
    // the loop, num-dual, central diff (+ two hand Js).
    assert_eq!(cells(Function::J), 11);
    assert_eq!(cells(Function::Jh), 9);
    assert_eq!(cells(Function::K), 9);
    assert_eq!(cells(Function::MinMax), 2);
    assert_eq!(cells(Function::ForwardStep), 2);
    assert_eq!(cells(Function::Modes), 1);
    for row in &report.rows {
        let gen = row.cell(Method::Generated).expect("generated cell");
        assert_eq!(gen.ratio, 1.0);
        for c in &row.cells {
            assert!(c.ns > 0.0 && c.ns.is_finite() && c.min_ns <= c.ns);
        }
    }

    let text = report.to_string();
    for needle in [
        "kinegen f64x4",
        "kinegen batch",
        "batch by entry",
        "kinegen loop",
        "wrenfold",
        "wrenfold loop",
        "num-dual",
        "central diff",
        "J+H",
        "jacobian",
        " trans ",
        "fwd step",
        "modes",
    ] {
        assert!(text.contains(needle), "table lacks {needle}:\n{text}");
    }
    // Measurements only: no verdicts and no citations of internal documents.
    for needle in ["targets", "MISSED", "issue", "SPEC", "§", "transc"] {
        assert!(!text.contains(needle), "table has {needle}:\n{text}");
    }
    // The divider floor: the generator's counts, the table's times, this CPU's instruction times.
    let floor = &report.floor;
    let functions = [
        (Function::J, "jacobian"),
        (Function::Jh, "jacobian_and_hessian"),
        (Function::K, "stiffness"),
    ];
    assert_eq!(floor.rows.len(), functions.len());
    for (r, (function, method)) in floor.rows.iter().zip(functions) {
        assert_eq!(r.function, function.label());
        let c = report.op_counts.iter().find(|c| c.function == method).expect(method);
        assert_eq!((r.sqrt, r.div), (c.sqrt, c.div));
        let row = report.row(function).expect("row");
        assert_eq!(r.scalar_ns, row.cell(Method::Generated).expect("generated").ns);
        assert_eq!(r.batch_ns, row.cell(Method::Batch).expect("batch").ns);
        assert_eq!(r.by_entry_ns, row.cell(Method::BatchByEntry).expect("by entry").ns);
        if cfg!(target_arch = "x86_64") {
            for ns in [r.one_lane_ns, r.widest_ns] {
                assert!(ns > 0.0 && ns.is_finite(), "{r:?}");
            }
        }
    }
    if cfg!(target_arch = "x86_64") {
        let d = floor.divider.as_ref().expect("measured on x86-64");
        assert_eq!(d.sqrt.iter().map(|w| w.0).take(2).collect::<Vec<_>>(), [1, 2]);
        assert_eq!(d.div.len(), d.sqrt.len());
        assert!(text.contains("square roots and divisions on this CPU"), "{text}");
    }
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).expect("valid JSON");
    assert!(json["floor"]["rows"].as_array().is_some_and(|a| a.len() == 3));
    assert_eq!(json["rows"][2]["function"], "jh");
    assert_eq!(json["rows"][2]["cells"][1]["method"], "generated-x4");
    assert!(json.get("targets").is_none());
}

#[test]
fn quick_report_has_r1_section() {
    let report = run(&Options::quick());
    let r1 = &report.r1;
    assert_eq!((r1.robot.as_str(), r1.task.as_str(), r1.poses), ("R1", "pose", 360));
    let functions: Vec<_> = r1.rows.iter().map(|r| r.function).collect();
    assert_eq!(
        functions,
        [
            Function::J,
            Function::Jh,
            Function::K,
            Function::ForwardStep,
            Function::Modes,
            Function::Mass,
            Function::Dynamics
        ]
    );
    let methods =
        |f| -> Vec<Method> { r1.row(f).expect("row").cells.iter().map(|c| c.method).collect() };
    assert_eq!(methods(Function::J), [Method::Generated, Method::GeneratedX4]);
    assert_eq!(
        methods(Function::Jh),
        [Method::Generated, Method::GeneratedX4, Method::CentralDiff]
    );
    assert_eq!(methods(Function::K), [Method::Generated, Method::GeneratedX4]);
    assert_eq!(methods(Function::ForwardStep), [Method::Generated, Method::GeneratedX4]);
    assert_eq!(methods(Function::Modes), [Method::Generated]);
    assert_eq!(methods(Function::Mass), [Method::Generated, Method::GeneratedX4]);
    assert_eq!(
        methods(Function::Dynamics),
        [Method::Generated, Method::GeneratedX4, Method::CentralDiff]
    );
    assert_eq!(r1.reference, [Method::CentralDiff]);
    for row in &r1.rows {
        assert_eq!(row.cell(Method::Generated).expect("generated").ratio, 1.0);
        for c in &row.cells {
            assert!(c.ns > 0.0 && c.ns.is_finite() && c.min_ns <= c.ns);
        }
    }
    // R0's table is untouched by R1's section.
    assert_eq!(report.rows.len(), Function::ALL.len());

    let text = report.to_string();
    for needle in ["R1 (task \"pose\")", "central diff*", "reference alternative", "(R1)"] {
        assert!(text.contains(needle), "table lacks {needle}:\n{text}");
    }
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).expect("valid JSON");
    assert_eq!(json["r1"]["rows"][1]["function"], "jh");
    assert_eq!(json["r1"]["rows"][1]["cells"][2]["method"], "central-diff");
    assert_eq!(json["r1"]["reference"][0], "central-diff");
    assert!(json["r1"]["op_counts"].as_array().is_some_and(|a| !a.is_empty()));
}

#[test]
fn op_counts_cover_the_benchmarked_methods() {
    let counts = op_counts();
    for name in ["inverse_kinematics", "jacobian", "jacobian_and_hessian", "stiffness"] {
        let c = counts.iter().find(|c| c.function == name).expect(name);
        assert!(
            c.total > 0 && c.total == c.add + c.mul + c.div + c.neg + c.sqrt + c.transcendental
        );
    }
    let ik = counts.iter().find(|c| c.function == "inverse_kinematics").unwrap();
    assert_eq!(ik.transcendental, 3, "one atan2 per chain");
}

#[test]
fn r1_op_counts_cover_the_benchmarked_methods() {
    let counts = r1_op_counts();
    for name in ["inverse_kinematics", "jacobian", "jacobian_and_hessian", "stiffness"] {
        let c = counts.iter().find(|c| c.function == name).expect(name);
        assert!(
            c.total > 0 && c.total == c.add + c.mul + c.div + c.neg + c.sqrt + c.transcendental
        );
    }
    // γ enters through sin γ and cos γ; the inverse kinematics adds one atan2 per chain.
    let j = counts.iter().find(|c| c.function == "jacobian").unwrap();
    let ik = counts.iter().find(|c| c.function == "inverse_kinematics").unwrap();
    assert_eq!(ik.transcendental, j.transcendental + 3);
}
