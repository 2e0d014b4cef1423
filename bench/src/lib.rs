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
//! 6. `kinegen::batch` over the whole slice of poses (`J`, `J+H`, `K`), on the widest lanes the
//!    CPU offers at run time;
//! 7. wrenfold 0.5.3's generated Rust for the same formulas ([`wrenfold`]);
//!
//! side by side in one run, with each one's ratio to (1), and the generator's operation counts.
//! A second, small table does the same for R1 (docs/model.md §9, task "pose"): `J`, `J` with `H`
//! and `K` generated over `f64` and `WideF64x4` over 360 poses `(20 cos t, 20 sin t, 10° sin 2t)`,
//! with central differences over the generated inverse kinematics as a reference alternative.
//! Both tables also time forward kinematics (docs/model.md §10): the generated `forward_step` from
//! the previous pose of the path, and `kinegen::forward::assembly_modes`.
//! A third table ([`limits`]) times the actuator-ratings API of `kinegen::distribution`
//! (docs/model.md §11) at one pose of R0, R2 and the five-chain [`robot::P5`], and compares
//! solvers of the preload linear programme: kinegen's `preloaded`, microlp and clarabel on the
//! natural formulation, in time and accuracy.
//! The `kinegen-bench` binary ([`cli::main`]) prints [`run`]'s [`Report`].
//!
//! ```
//! let report = kinegen_bench::run(&kinegen_bench::Options::quick());
//! println!("{report}");           // the table
//! let json = report.to_json();    // the same for machines
//! assert!(json.contains("\"rows\"") && json.contains("\"r1\"") && json.contains("\"limits\""));
//! ```
//!
//! Every alternative computes the same numbers as the generated code (the crate's tests check
//! it), so the comparison is like for like. `cargo bench -p kinegen-bench` runs the same sweeps
//! under criterion; the `callgrind_loop` binary runs one sweep repeatedly for instruction counts
//! (see the crate's README).

pub mod cases;
pub mod cli;
pub mod compare;
pub mod counts;
pub mod diff;
pub mod dual;
pub mod floor;
pub mod hand;
pub mod limits;
pub mod parameters;
mod report;
pub mod robot;
mod slice_cases;
mod timing;
pub mod wrenfold;

pub use cases::{Function, Inputs, Method};
pub use counts::{op_counts, OpCount};
pub use limits::Solver;
pub use report::{
    BenchRobot, Build, Cell, LimitsCell, LimitsRow, LimitsSection, Report, Row, Section, SolverRow,
};
pub use timing::{measure, measure_sweeps, Measurement, Options, Sweep, MIN_SAMPLES, SLOW_BUDGET};

/// Times every function by every method over R0's circle, R1's `J`, `J+H` and `K` over its
/// poses, and the ratings functions and preload solvers at their poses, in one round-robin run,
/// and returns the report (about eight seconds with the default [`Options`]). The solver
/// comparison's accuracy is computed after the timing, untimed.
pub fn run(options: &Options) -> Report {
    let inputs = Inputs::new();
    let r0 = cases::cases();
    let r1 = cases::r1_cases();
    let lim = limits::limits_cases();
    // kinegen's rows of the solver comparison are the `preloaded` cells, timed once.
    let solvers: Vec<_> =
        limits::solver_cases().into_iter().filter(|c| c.solver != Solver::Kinegen).collect();
    let all: Vec<Sweep> = r0
        .iter()
        .chain(&r1)
        .map(|c| Sweep { sweep: c.sweep, evaluations: inputs.evaluations() })
        .chain(lim.iter().map(|c| Sweep { sweep: c.sweep, evaluations: c.calls }))
        .chain(solvers.iter().map(|c| Sweep { sweep: c.sweep, evaluations: limits::CALLS }))
        .collect();
    let measured = measure_sweeps(&all, &inputs, options);
    let (m0, rest) = measured.split_at(r0.len());
    let (m1, rest) = rest.split_at(r1.len());
    let (ml, ms) = rest.split_at(lim.len());
    let rows = table(&Function::ALL, &r0, m0);
    let op_counts = op_counts();
    let floor = floor_section(&rows, &op_counts, options);
    Report {
        robot: "R0".to_string(),
        poses: inputs.evaluations(),
        samples: options.samples,
        sample_ms: options.sample_time.as_secs_f64() * 1e3,
        build: Build::current(),
        rows,
        op_counts,
        floor,
        r1: Section {
            robot: "R1".to_string(),
            task: "pose".to_string(),
            path: "(x, y, γ) = (20 cos t, 20 sin t, 10° sin 2t) mm, rad".to_string(),
            poses: inputs.r1_poses.len(),
            rows: table(&cases::R1_FUNCTIONS, &r1, m1),
            reference: vec![Method::CentralDiff],
            op_counts: counts::r1_op_counts(),
        },
        limits: limits_section(&inputs, &lim, ml, &solvers, ms),
        parameters: parameters::measure(&inputs, options),
    }
}

/// The ratings table from its measured cells, and the solver comparison from its measured
/// rows (kinegen's taken from the `preloaded` cells) with each row's accuracy.
fn limits_section(
    inputs: &Inputs,
    lim: &[limits::LimitsCase],
    ml: &[Measurement],
    solvers: &[limits::SolverCase],
    ms: &[Measurement],
) -> LimitsSection {
    use limits::{Bench, LimitsFunction};
    let rows = LimitsFunction::ALL
        .into_iter()
        .map(|function| LimitsRow {
            function,
            cells: Bench::ALL
                .into_iter()
                .filter_map(|robot| {
                    let (_, m) = lim
                        .iter()
                        .zip(ml)
                        .find(|(c, _)| c.function == function && c.robot == robot)?;
                    let error = limits::cell_error(function, robot, &inputs.limits);
                    let (ns, min_ns, samples) = (m.median_ns, m.min_ns, m.samples);
                    Some(LimitsCell { robot, ns, min_ns, samples, error })
                })
                .collect(),
        })
        .collect::<Vec<_>>();
    let kinegen = |robot| {
        let row = rows.iter().find(|r| r.function == limits::comparison_row(robot))?;
        row.cell(robot).map(|c| (c.ns, c.min_ns))
    };
    let solver_rows = [Bench::R0, Bench::P5]
        .into_iter()
        .flat_map(|robot| {
            let (kns, kmin) = kinegen(robot).unwrap_or((f64::NAN, f64::NAN));
            let accuracy: Vec<_> =
                Solver::ALL.into_iter().zip(limits::solver_accuracy(robot)).collect();
            let own = solvers.iter().zip(ms).filter(move |(c, _)| c.robot == robot);
            core::iter::once((Solver::Kinegen, kns, kmin))
                .chain(own.map(|(c, m)| (c.solver, m.median_ns, m.min_ns)))
                .map(move |(solver, ns, min_ns)| {
                    let accuracy = accuracy
                        .iter()
                        .find(|(s, _)| *s == solver)
                        .map(|(_, a)| a.clone())
                        .unwrap_or_default();
                    SolverRow { robot, solver, ns, min_ns, ratio: ns / kns, accuracy }
                })
        })
        .collect();
    LimitsSection {
        samples: ml.iter().chain(ms).map(|m| m.samples).max().unwrap_or(0),
        tau_max: limits::TAU_MAX,
        preload: limits::PRELOAD,
        stiffness: limits::ACTUATOR_STIFFNESS,
        robots: vec![
            BenchRobot {
                robot: Bench::R0,
                setup: "R0 at c = (200, 115.47) mm, F = (1, 1) N, preload signs \
                        internal_force_signs[0]"
                    .to_string(),
            },
            BenchRobot {
                robot: Bench::R2,
                setup: "R2 at X = 0, W = (1, 1, 10) N, N, N·mm (M_z = 10 N·mm for \
                        *_at_moment), preload signs internal_force_signs[0]"
                    .to_string(),
            },
            BenchRobot {
                robot: Bench::P5,
                setup: "5 chains, bases on a pentagon of radius 230.9 mm about c, links 200 mm, \
                        at c, F = (1, 1) N, preload signs sign(P·1) = +1"
                    .to_string(),
            },
        ],
        rows,
        accuracy_poses: "c and the 360 circle poses c + 50 (cos t, sin t) mm".to_string(),
        solvers: solver_rows,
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

/// The divider floor of `J`, `J+H` and `K` ([`floor`]) beside their generated and batch times.
fn floor_section(rows: &[Row], counts: &[OpCount], options: &Options) -> floor::FloorSection {
    // About 2 ms per width at the default sample time, as long as one timing sample.
    let iterations = (options.sample_time.as_secs_f64() * 1e9 / 16.0).max(1000.0) as u64;
    let divider = floor::measure(iterations, options.samples.min(7));
    let functions = [
        (Function::J, "jacobian"),
        (Function::Jh, "jacobian_and_hessian"),
        (Function::K, "stiffness"),
    ];
    let rows = functions
        .into_iter()
        .filter_map(|(function, method)| {
            let count = counts.iter().find(|c| c.function == method)?;
            let row = rows.iter().find(|r| r.function == function)?;
            let ns =
                |m: Method| row.cells.iter().find(|c| c.method == m).map_or(f64::NAN, |c| c.ns);
            let (one_lane_ns, widest_ns) = divider.as_ref().map_or((f64::NAN, f64::NAN), |d| {
                let ((s1, d1), (sw, dw)) = (d.scalar(), d.widest_per_lane());
                let (s, v) = (count.sqrt as f64, count.div as f64);
                (s * s1 + v * d1, s * sw + v * dw)
            });
            Some(floor::FloorRow {
                function: function.label().to_string(),
                sqrt: count.sqrt,
                div: count.div,
                one_lane_ns,
                widest_ns,
                scalar_ns: ns(Method::Generated),
                batch_ns: ns(Method::Batch),
                by_entry_ns: ns(Method::BatchByEntry),
            })
        })
        .collect();
    floor::FloorSection { divider, rows }
}
