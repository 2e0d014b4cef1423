//! The report: R0's timing table with ratios and the generator's operation counts, then R1's
//! (task "pose") small table and counts ([`Section`]); shown as a text table
//! ([`Display`](fmt::Display)) or JSON ([`Report::to_json`]).

use std::fmt;

use serde::Serialize;

use crate::cases::{Function, Method};
use crate::counts::OpCount;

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
    /// R1's (task "pose") table and operation counts.
    pub r1: Section,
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
        writeln!(f)?;
        write!(f, "{}", self.r1)
    }
}
