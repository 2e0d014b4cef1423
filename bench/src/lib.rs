//! # kinegen-bench
//!
//! How fast kinegen's generated code is, against what a user would otherwise write: for the
//! reference robot R0 (docs/model.md §6) over its 360 circle poses, ns per evaluation of the
//! inverse kinematics, `J`, `J` with `H`, `K` and `min_max`, each computed by
//!
//! 1. the generated code over `f64`;
//! 2. the same over `simba::simd::WideF64x4` (four poses per call, timed per pose);
//! 3. num-dual forward-mode AD over a hand-written trig inverse kinematics;
//! 4. central differences over the same inverse kinematics;
//! 5. a hand-written closed-form nalgebra `J` (and one with the algebra fused by hand);
//!
//! side by side in one run, with each one's ratio to (1), and the generator's operation counts.
//! A second, small table does the same for R1 (docs/model.md §9, task "pose"): `J`, `J` with `H`
//! and `K` generated over `f64` and `WideF64x4` over 360 poses `(20 cos t, 20 sin t, 10° sin 2t)`,
//! with central differences over the generated inverse kinematics as a reference alternative.
//! Both tables also time forward kinematics (docs/model.md §10): the generated `forward_step` from
//! the previous pose of the path, and `kinegen::forward::assembly_modes`.
//! The `kinegen-bench` binary ([`cli::main`]) prints [`run`]'s [`Report`].
//!
//! ```
//! let report = kinegen_bench::run(&kinegen_bench::Options::quick());
//! println!("{report}");           // the table
//! let json = report.to_json();    // the same for machines
//! assert!(json.contains("\"rows\"") && json.contains("\"r1\""));
//! ```
//!
//! Every alternative computes the same numbers as the generated code (the crate's tests check
//! it), so the comparison is like for like. `cargo bench -p kinegen-bench` runs the same sweeps
//! under criterion; the `callgrind_loop` binary runs one sweep repeatedly for instruction counts
//! (see the crate's README).

pub mod cases;
pub mod cli;
pub mod counts;
pub mod diff;
pub mod dual;
pub mod hand;
mod report;
pub mod robot;
mod timing;

pub use cases::{Function, Inputs, Method};
pub use counts::{op_counts, OpCount};
pub use report::{Build, Cell, Report, Row, Section};
pub use timing::{measure, Measurement, Options};

/// Times every function by every method over R0's circle, and R1's `J`, `J+H` and `K` over its
/// poses, in one round-robin run, and returns the report (a few seconds with the default
/// [`Options`]).
pub fn run(options: &Options) -> Report {
    let inputs = Inputs::new();
    let r0 = cases::cases();
    let r1 = cases::r1_cases();
    let all: Vec<_> = r0.iter().chain(&r1).copied().collect();
    let measured = measure(&all, &inputs, options);
    let (m0, m1) = measured.split_at(r0.len());
    let rows = table(&Function::ALL, &r0, m0);
    Report {
        robot: "R0".to_string(),
        poses: inputs.evaluations(),
        samples: options.samples,
        sample_ms: options.sample_time.as_secs_f64() * 1e3,
        build: Build::current(),
        rows,
        op_counts: op_counts(),
        r1: Section {
            robot: "R1".to_string(),
            task: "pose".to_string(),
            path: "(x, y, γ) = (20 cos t, 20 sin t, 10° sin 2t) mm, rad".to_string(),
            poses: inputs.r1_poses.len(),
            rows: table(&cases::R1_FUNCTIONS, &r1, m1),
            reference: vec![Method::CentralDiff],
            op_counts: counts::r1_op_counts(),
        },
    }
}

/// One row per function of `functions`, a cell per method measured, ratios to the generated
/// `f64` cell.
fn table(functions: &[Function], cases: &[cases::Case], measured: &[Measurement]) -> Vec<Row> {
    let find = |function: Function, method: Method| {
        cases
            .iter()
            .zip(measured)
            .find(|(c, _)| c.function == function && c.method == method)
            .map(|(_, m)| m)
    };
    functions
        .iter()
        .map(|&function| {
            let gen = find(function, Method::Generated).map(|m| m.median_ns);
            let cells = Method::ALL
                .into_iter()
                .filter_map(|method| {
                    let m = find(function, method)?;
                    let ratio = gen.map_or(f64::NAN, |g| m.median_ns / g);
                    Some(Cell { method, ns: m.median_ns, min_ns: m.min_ns, ratio })
                })
                .collect();
            Row { function, cells }
        })
        .collect()
}
