//! # kinegen-bench
//!
//! How fast kinegen's generated code is, against what a user would otherwise write: for the
//! reference robot R0 (SPEC §6) over its 360 circle poses, ns per evaluation of the inverse
//! kinematics, `J`, `J` with `H`, `K` and `min_max`, each computed by
//!
//! 1. the generated code over `f64`;
//! 2. the same over `simba::simd::WideF64x4` (four poses per call, timed per pose);
//! 3. num-dual forward-mode AD over a hand-written trig inverse kinematics;
//! 4. central differences over the same inverse kinematics;
//! 5. a hand-written closed-form nalgebra `J` (and one with the algebra fused by hand);
//!
//! side by side in one run, with each one's ratio to (1), issue 7's targets, and the
//! generator's operation counts. The `kinegen bench` command prints [`run`]'s [`Report`].
//!
//! ```
//! let report = kinegen_bench::run(&kinegen_bench::Options::quick());
//! println!("{report}");           // the table
//! let json = report.to_json();    // the same for machines
//! assert!(json.contains("\"rows\""));
//! ```
//!
//! Every alternative computes the same numbers as the generated code (the crate's tests check
//! it), so the comparison is like for like. `cargo bench -p kinegen-bench` runs the same sweeps
//! under criterion; the `callgrind_loop` binary runs one sweep repeatedly for instruction counts
//! (see the crate's README).

pub mod cases;
pub mod counts;
pub mod diff;
pub mod dual;
pub mod hand;
mod report;
pub mod robot;
mod timing;

pub use cases::{Function, Inputs, Method};
pub use counts::{op_counts, OpCount};
pub use report::{Build, Cell, Report, Row, Target};
pub use timing::{measure, Measurement, Options};

/// Times every function by every method over R0's circle and returns the report (a few seconds
/// with the default [`Options`]).
pub fn run(options: &Options) -> Report {
    let inputs = Inputs::new();
    let cases = cases::cases();
    let measured = measure(&cases, &inputs, options);
    let rows = Function::ALL
        .into_iter()
        .map(|function| {
            let gen = cases
                .iter()
                .zip(&measured)
                .find(|(c, _)| c.function == function && c.method == Method::Generated)
                .map(|(_, m)| m.median_ns);
            let cells = Method::ALL
                .into_iter()
                .filter_map(|method| {
                    let (_, m) = cases
                        .iter()
                        .zip(&measured)
                        .find(|(c, _)| c.function == function && c.method == method)?;
                    let ratio = gen.map_or(f64::NAN, |g| m.median_ns / g);
                    Some(Cell { method, ns: m.median_ns, min_ns: m.min_ns, ratio })
                })
                .collect();
            Row { function, cells }
        })
        .collect::<Vec<_>>();
    Report {
        robot: "R0".to_string(),
        poses: inputs.evaluations(),
        samples: options.samples,
        sample_ms: options.sample_time.as_secs_f64() * 1e3,
        build: Build::current(),
        targets: Report::check_targets(&rows),
        rows,
        op_counts: op_counts(),
    }
}
