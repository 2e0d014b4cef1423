//! The report: R0's timing table with ratios and the generator's operation counts, then R1's
//! (task "pose") small table and counts ([`Section`]), then the actuator-ratings table and the
//! preload solver comparison ([`LimitsSection`]); shown as a text table
//! ([`Display`](fmt::Display)) or JSON ([`Report::to_json`]).

use std::fmt;

use serde::Serialize;

use crate::cases::{Function, Method};
use crate::counts::OpCount;
use crate::floor::FloorSection;
use crate::limits::{Accuracy, Bench, LimitsFunction, Solver};
use crate::parameters::ParameterSection;

/// One timed cell: a function computed by a method.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    /// How it was computed.
    pub method: Method,
    /// Median ns per evaluation (per pose for lanes).
    pub ns: f64,
    /// Fastest sample, ns per evaluation.
    pub min_ns: f64,
    /// `ns` over the generated `f64` cell's `ns`: above 1 the alternative is slower.
    pub ratio: f64,
}

/// One function's row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// The function.
    pub function: Function,
    /// Its cells, in [`Method::ALL`] order, only the methods measured.
    pub cells: Vec<Cell>,
}

impl Row {
    /// The cell of `method`, if measured.
    pub fn cell(&self, method: Method) -> Option<&Cell> {
        self.cells.iter().find(|c| c.method == method)
    }
}

/// How the measured code was compiled.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Build {
    /// `release` or `debug` (then the numbers mean little).
    pub profile: String,
    /// The x86 SIMD features compiled in, of `sse2`, `avx`, `avx2`, `fma`, `avx512f`.
    pub target_features: Vec<String>,
}

impl Build {
    /// This crate's build.
    pub fn current() -> Build {
        let profile = if cfg!(debug_assertions) { "debug" } else { "release" };
        let features = [
            ("sse2", cfg!(target_feature = "sse2")),
            ("avx", cfg!(target_feature = "avx")),
            ("avx2", cfg!(target_feature = "avx2")),
            ("fma", cfg!(target_feature = "fma")),
            ("avx512f", cfg!(target_feature = "avx512f")),
        ];
        Build {
            profile: profile.to_string(),
            target_features: features
                .into_iter()
                .filter(|(_, on)| *on)
                .map(|(name, _)| name.to_string())
                .collect(),
        }
    }
}

/// A further robot's small table: R1 (task "pose") in this crate's report. Its times come from
/// the same round-robin run as R0's.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Section {
    /// The robot (`R1`).
    pub robot: String,
    /// Its task (`pose`).
    pub task: String,
    /// The poses swept, in words.
    pub path: String,
    /// Evaluations per sweep (360 poses).
    pub poses: usize,
    /// The timing table (`J`, `J+H`, `K`).
    pub rows: Vec<Row>,
    /// Methods timed as a reference alternative only, marked `*` in the table: `central-diff`,
    /// over the generated `inverse_kinematics` (R0's differentiates the hand-written one).
    pub reference: Vec<Method>,
    /// The generator's operation counts per generated method.
    pub op_counts: Vec<OpCount>,
}

impl Section {
    /// The row of `function`, if measured.
    pub fn row(&self, function: Function) -> Option<&Row> {
        self.rows.iter().find(|r| r.function == function)
    }
}

/// Everything one run measured.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// The robot (`R0`).
    pub robot: String,
    /// Evaluations per sweep (the 360 circle poses).
    pub poses: usize,
    /// Samples per case (the median is reported).
    pub samples: usize,
    /// Target duration of one sample, ms.
    pub sample_ms: f64,
    /// How this crate was compiled: `release` or `debug`, and the SIMD target features enabled
    /// (`sse2` is the x86-64 default; `-C target-cpu=native` adds `avx2`, `fma`, …).
    pub build: Build,
    /// The timing table.
    pub rows: Vec<Row>,
    /// The generator's operation counts per generated method.
    pub op_counts: Vec<OpCount>,
    /// The floor square roots and divisions put under `J`, `J+H` and `K`, beside their times.
    pub floor: FloorSection,
    /// R1's (task "pose") table and operation counts.
    pub r1: Section,
    /// The actuator-ratings table and the preload solver comparison.
    pub limits: LimitsSection,
    /// The parameter derivatives (docs/model.md §13).
    pub parameters: ParameterSection,
}

/// One timed cell of the ratings table: a function on a robot.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LimitsCell {
    /// The robot.
    pub robot: Bench,
    /// Median ns per call.
    pub ns: f64,
    /// Fastest sample, ns per call.
    pub min_ns: f64,
    /// Samples of the median: the report's, or fewer for a slow cell (marked `‡`).
    pub samples: usize,
    /// The error the call returns, if any (marked `†` in the table): then `ns` times the
    /// diagnosis.
    pub error: Option<String>,
}

/// One function's row of the ratings table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LimitsRow {
    /// The function.
    pub function: LimitsFunction,
    /// Its cells, in [`Bench::ALL`] order, only the robots it applies to.
    pub cells: Vec<LimitsCell>,
}

impl LimitsRow {
    /// The cell of `robot`, if measured.
    pub fn cell(&self, robot: Bench) -> Option<&LimitsCell> {
        self.cells.iter().find(|c| c.robot == robot)
    }
}

/// A robot of the ratings table and where it is benchmarked.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BenchRobot {
    /// The robot.
    pub robot: Bench,
    /// Its pose and load, in words.
    pub setup: String,
}

/// One row of the solver comparison: a solver on one robot's preload problem.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SolverRow {
    /// The robot.
    pub robot: Bench,
    /// The solver.
    pub solver: Solver,
    /// Median ns per solve at the robot's timed pose (problem construction included).
    pub ns: f64,
    /// Fastest sample, ns per solve.
    pub min_ns: f64,
    /// `ns` over kinegen's `preloaded` on the same robot: above 1 the solver is slower.
    pub ratio: f64,
    /// Its answers against kinegen's over the accuracy poses.
    pub accuracy: Accuracy,
}

/// The actuator-ratings table and the preload solver comparison, timed in the same
/// round-robin run as the kinematics tables.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LimitsSection {
    /// Samples per cell (the median is reported), as the kinematics tables'.
    pub samples: usize,
    /// Every actuator's rating (N·mm).
    pub tau_max: f64,
    /// Every actuator's preload (N·mm).
    pub preload: f64,
    /// Every actuator's stiffness (N·mm/rad).
    pub stiffness: f64,
    /// The robots, in column order.
    pub robots: Vec<BenchRobot>,
    /// The timing table.
    pub rows: Vec<LimitsRow>,
    /// The accuracy poses of the solver comparison, in words.
    pub accuracy_poses: String,
    /// The solver comparison.
    pub solvers: Vec<SolverRow>,
}

impl LimitsSection {
    /// The row of `function`, if measured.
    pub fn row(&self, function: LimitsFunction) -> Option<&LimitsRow> {
        self.rows.iter().find(|r| r.function == function)
    }

    /// The comparison row of `solver` on `robot`, if measured.
    pub fn solver(&self, robot: Bench, solver: Solver) -> Option<&SolverRow> {
        self.solvers.iter().find(|r| r.robot == robot && r.solver == solver)
    }
}

/// An error measure: `0` when exactly zero, else three significant digits.
fn small(v: f64) -> String {
    if v == 0.0 {
        "0".to_string()
    } else {
        format!("{v:.2e}")
    }
}

impl fmt::Display for LimitsSection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "actuator ratings: τmax = {} N·mm, preload {} N·mm, k = {} N·mm/rad per actuator; \
             ns per call (d = dimension of the null space)",
            self.tau_max, self.preload, self.stiffness
        )?;
        for r in &self.robots {
            writeln!(f, "  {}: {}", r.robot.label(), r.setup)?;
        }
        const NAME: usize = 26;
        const COL: usize = 12;
        write!(f, "{:<NAME$}", "function")?;
        for b in Bench::ALL {
            write!(f, "{:>COL$}", b.label())?;
        }
        writeln!(f)?;
        for row in &self.rows {
            write!(f, "{:<NAME$}", row.function.label())?;
            for b in Bench::ALL {
                let text = row.cell(b).map_or("—".to_string(), |c| {
                    let mark = match (&c.error, c.samples < self.samples) {
                        (Some(_), _) => "†",
                        (None, true) => "‡",
                        _ => " ",
                    };
                    format!("{:.1}{mark}", c.ns)
                });
                write!(f, "{text:>COL$}")?;
            }
            writeln!(f)?;
        }
        for row in &self.rows {
            for c in row.cells.iter().filter(|c| c.error.is_some()) {
                let e = c.error.as_deref().unwrap_or_default();
                writeln!(f, "† {} on {}: Err: {e}", row.function.label(), c.robot.label())?;
            }
            for c in row.cells.iter().filter(|c| c.error.is_none() && c.samples < self.samples) {
                let (name, robot) = (row.function.label(), c.robot.label());
                writeln!(f, "‡ {name} on {robot}: median of {} samples of one call", c.samples)?;
            }
        }
        writeln!(f)?;
        writeln!(
            f,
            "preload LP: min u s.t. Jᵀτ = W, |τ_i| ≤ u τmax_i, s_i τ_i ≥ τpre_i; ns per solve at \
             the timed pose, (×r) = time / kinegen preloaded;"
        )?;
        writeln!(
            f,
            "accuracy against kinegen, worst over {}: Δu = |u − u_kinegen|, resid = \
             ‖Jᵀτ − W‖/‖W‖, viol = worst bound violation / τmax",
            self.accuracy_poses
        )?;
        writeln!(
            f,
            "{:<10}{:<20}{:>20}{:>10}{:>10}{:>10}{:>10}{:>9}",
            "robot", "solver", "ns/solve", "u", "max Δu", "resid", "viol", "not opt"
        )?;
        for r in &self.solvers {
            let time = if r.solver == Solver::Kinegen {
                format!("{:.1}", r.ns)
            } else {
                format!("{:.1} (×{:.1})", r.ns, r.ratio)
            };
            let a = &r.accuracy;
            writeln!(
                f,
                "{:<10}{:<20}{:>20}{:>10.6}{:>10}{:>10}{:>10}{:>9}",
                r.robot.label(),
                r.solver.label(),
                time,
                a.u,
                small(a.du),
                small(a.residual),
                small(a.violation),
                format!("{}/{}", a.not_optimal, a.poses)
            )?;
        }
        for robot in Bench::ALL {
            let rows: Vec<&SolverRow> = self.solvers.iter().filter(|r| r.robot == robot).collect();
            let Some(first) = rows.first() else { continue };
            let a = &first.accuracy;
            let Some(error) = &a.kinegen_error else { continue };
            let found: Vec<String> = rows
                .iter()
                .filter(|r| r.accuracy.disagree > 0)
                .map(|r| format!("{} at {}", r.solver.label(), r.accuracy.disagree))
                .collect();
            let others = if found.is_empty() {
                "no other solver finds admissible torques there".to_string()
            } else {
                format!("admissible torques (u ≤ 1) found there by {}", found.join(", "))
            };
            writeln!(
                f,
                "{}: kinegen's preloaded returns Err at {} of {} poses (first: {error}), skipped; \
                 {others}",
                robot.label(),
                a.skipped,
                a.skipped + a.poses
            )?;
        }
        Ok(())
    }
}

impl Report {
    /// The row of `function`, if measured.
    pub fn row(&self, function: Function) -> Option<&Row> {
        self.rows.iter().find(|r| r.function == function)
    }

    /// The report as pretty-printed JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a report always serialises")
    }
}

const FIRST: usize = 9;
const WIDTH: usize = 17;

/// The table of `rows`: one column per method measured in any row, `reference` methods marked `*`.
fn write_table(f: &mut fmt::Formatter<'_>, rows: &[Row], reference: &[Method]) -> fmt::Result {
    let methods: Vec<Method> =
        Method::ALL.into_iter().filter(|m| rows.iter().any(|r| r.cell(*m).is_some())).collect();
    write!(f, "{:<FIRST$}", "function")?;
    for m in &methods {
        let mark = if reference.contains(m) { "*" } else { "" };
        write!(f, "{:>WIDTH$}", format!("{}{mark}", m.label()))?;
    }
    writeln!(f)?;
    for row in rows {
        write!(f, "{:<FIRST$}", row.function.label())?;
        for m in &methods {
            let text = match row.cell(*m) {
                None => "—".to_string(),
                Some(c) if c.method == Method::Generated => format!("{:.1}", c.ns),
                Some(c) => format!("{:.1} (×{:.2})", c.ns, c.ratio),
            };
            write!(f, "{text:>WIDTH$}")?;
        }
        writeln!(f)?;
    }
    Ok(())
}

/// The generator's operation counts of `robot`.
fn write_counts(f: &mut fmt::Formatter<'_>, robot: &str, counts: &[OpCount]) -> fmt::Result {
    if counts.is_empty() {
        return Ok(());
    }
    writeln!(f, "\ngenerator operation counts ({robot})")?;
    writeln!(
        f,
        "  {:<29}{:>6}{:>6}{:>6}{:>6}{:>6}{:>6}{:>7}",
        "function", "add", "mul", "div", "neg", "sqrt", "trans", "total"
    )?;
    for c in counts {
        writeln!(
            f,
            "  {:<29}{:>6}{:>6}{:>6}{:>6}{:>6}{:>6}{:>7}",
            c.function, c.add, c.mul, c.div, c.neg, c.sqrt, c.transcendental, c.total
        )?;
    }
    Ok(())
}

impl fmt::Display for Section {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} (task \"{}\"), {} poses {}: ns per evaluation (per pose for f64x4); \
             (×r) = time / kinegen f64",
            self.robot, self.task, self.poses, self.path
        )?;
        write_table(f, &self.rows, &self.reference)?;
        for m in &self.reference {
            let what = match m {
                Method::CentralDiff => {
                    "central differences (19-point stencil) over the generated inverse_kinematics"
                }
                _ => m.label(),
            };
            writeln!(f, "* reference alternative: {what}")?;
        }
        write_counts(f, &self.robot, &self.op_counts)
    }
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{}, {} circle poses: median of {} samples of ~{} ms, ns per evaluation \
             (per pose for f64x4); (×r) = time / kinegen f64",
            self.robot, self.poses, self.samples, self.sample_ms
        )?;
        let features = self.build.target_features.join(", ");
        writeln!(f, "build: {}, target features: {}", self.build.profile, features)?;
        write_table(f, &self.rows, &[])?;
        write_counts(f, &self.robot, &self.op_counts)?;
        write!(f, "{}", self.floor)?;
        writeln!(f)?;
        write!(f, "{}", self.r1)?;
        writeln!(f)?;
        write!(f, "{}", self.limits)?;
        writeln!(f)?;
        write!(f, "{}", self.parameters)
    }
}

impl fmt::Display for FloorSection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Some(d) = &self.divider else { return Ok(()) };
        let widths = |v: &[(usize, f64)]| {
            v.iter().map(|(l, ns)| format!("{ns:.2} ({l})")).collect::<Vec<_>>().join(", ")
        };
        writeln!(f, "\nsquare roots and divisions on this CPU, ns per instruction (lanes):")?;
        writeln!(f, "  sqrt {}; div {}", widths(&d.sqrt), widths(&d.div))?;
        writeln!(
            f,
            "  the floor they alone set per pose, one lane per instruction and every lane of the \
             widest, against the measured times (ns)"
        )?;
        writeln!(
            f,
            "  {:<10}{:>6}{:>6}{:>10}{:>10}{:>14}{:>15}{:>16}",
            "function",
            "sqrt",
            "div",
            "1 lane",
            "widest",
            "kinegen f64",
            "kinegen batch",
            "batch by entry"
        )?;
        for r in &self.rows {
            writeln!(
                f,
                "  {:<10}{:>6}{:>6}{:>10.1}{:>10.1}{:>14.1}{:>15.1}{:>16.1}",
                r.function,
                r.sqrt,
                r.div,
                r.one_lane_ns,
                r.widest_ns,
                r.scalar_ns,
                r.batch_ns,
                r.by_entry_ns
            )?;
        }
        Ok(())
    }
}
