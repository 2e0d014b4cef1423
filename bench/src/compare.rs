//! Two builds side by side: the kinegen cells of several JSON reports of each (for example a
//! default build and a `-C target-cpu=native` one, run in turns by `bench/native.sh`), each cell
//! the fastest of its reports' medians, so that a time slice lost to another process in one run
//! does not decide the comparison.

use std::fmt;

use serde::Serialize;
use serde_json::Value;

/// The methods compared: kinegen's own (the alternatives are not what a build flag is about).
const METHODS: [&str; 5] = ["generated", "generated-x4", "batch", "batch-by-entry", "loop"];

/// One kinegen cell in both builds.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComparedCell {
    /// `R0` or `R1`.
    pub robot: String,
    /// The function's name in the report (`j`, `jh`, `k`, …).
    pub function: String,
    /// `generated`, `generated-x4`, `batch`, `batch-by-entry` or `loop`.
    pub method: String,
    /// The fastest median of the first build's reports, ns.
    pub first_ns: f64,
    /// The fastest median of the second build's reports, ns.
    pub second_ns: f64,
    /// `second_ns / first_ns`: above 1 the second build is slower.
    pub ratio: f64,
}

/// Every kinegen cell found in both sets of reports, in the first report's order.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Comparison {
    /// How many reports of each build.
    pub reports: (usize, usize),
    /// The cells.
    pub cells: Vec<ComparedCell>,
}

/// One kinegen cell of a report: `(robot, function, method, ns)`.
type Cell = (String, String, String, f64);

/// The kinegen cells of one report, R0's table then R1's.
fn cells(report: &Value) -> Vec<Cell> {
    let robot = report["robot"].as_str().unwrap_or("R0");
    let r1 = report["r1"]["robot"].as_str().unwrap_or("R1");
    let mut out = Vec::new();
    for (robot, rows) in [(robot, &report["rows"]), (r1, &report["r1"]["rows"])] {
        for row in rows.as_array().into_iter().flatten() {
            let function = row["function"].as_str().unwrap_or("?");
            for c in row["cells"].as_array().into_iter().flatten() {
                let Some(method) = c["method"].as_str().filter(|m| METHODS.contains(m)) else {
                    continue;
                };
                let ns = c["ns"].as_f64().unwrap_or(f64::NAN);
                out.push((robot.to_string(), function.to_string(), method.to_string(), ns));
            }
        }
    }
    out
}

/// The fastest finite `ns` of each cell over `reports`, in the first report's order.
fn fastest(reports: &[Value]) -> Vec<Cell> {
    let all: Vec<Vec<Cell>> = reports.iter().map(cells).collect();
    let Some(first) = all.first() else { return Vec::new() };
    first
        .iter()
        .map(|(r, f, m, _)| {
            let ns = all
                .iter()
                .flatten()
                .filter(|c| (&c.0, &c.1, &c.2) == (r, f, m) && c.3.is_finite())
                .map(|c| c.3)
                .fold(f64::NAN, f64::min);
            (r.clone(), f.clone(), m.clone(), ns)
        })
        .collect()
}

/// Compares the reports of two builds (`first` and `second`, parsed JSON of `kinegen-bench
/// --json`): the cells of the first build's first report that both builds measured.
pub fn compare(first: &[Value], second: &[Value]) -> Comparison {
    let second_ns = fastest(second);
    let cells = fastest(first)
        .into_iter()
        .filter_map(|(robot, function, method, a)| {
            let b =
                second_ns.iter().find(|c| (&c.0, &c.1, &c.2) == (&robot, &function, &method))?.3;
            (a.is_finite() && b.is_finite()).then(|| ComparedCell {
                robot,
                function,
                method,
                first_ns: a,
                second_ns: b,
                ratio: b / a,
            })
        })
        .collect();
    Comparison { reports: (first.len(), second.len()), cells }
}

impl fmt::Display for Comparison {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "kinegen's cells in two builds, ns: the fastest median of {} and {} runs taken in turns",
            self.reports.0, self.reports.1
        )?;
        writeln!(
            f,
            "{:<7}{:<14}{:<15}{:>10}{:>10}{:>9}",
            "robot", "function", "method", "first", "second", "ratio"
        )?;
        for c in &self.cells {
            writeln!(
                f,
                "{:<7}{:<14}{:<15}{:>10.1}{:>10.1}{:>9.2}",
                c.robot, c.function, c.method, c.first_ns, c.second_ns, c.ratio
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A report with R0's `j` row and R1's `jh` row.
    fn report(j: f64, j_batch: f64, dual: f64, r1_jh: f64) -> Value {
        serde_json::json!({
            "robot": "R0",
            "rows": [{"function": "j", "cells": [
                {"method": "generated", "ns": j},
                {"method": "batch", "ns": j_batch},
                {"method": "dual", "ns": dual},
            ]}],
            "r1": {"robot": "R1", "rows": [{"function": "jh", "cells": [
                {"method": "generated", "ns": r1_jh},
            ]}]},
        })
    }

    #[test]
    fn each_cell_is_the_fastest_run_and_only_kinegen_cells_count() {
        let first = [report(6.0, 4.0, 50.0, 40.0), report(5.0, 4.5, 40.0, 41.0)];
        let second = [report(7.0, 3.0, 10.0, 30.0), report(6.5, 3.5, 10.0, f64::NAN)];
        let c = compare(&first, &second);
        assert_eq!(c.reports, (2, 2));
        let got: Vec<_> = c
            .cells
            .iter()
            .map(|c| {
                (c.robot.as_str(), c.function.as_str(), c.method.as_str(), c.first_ns, c.second_ns)
            })
            .collect();
        assert_eq!(
            got,
            [
                ("R0", "j", "generated", 5.0, 6.5),
                ("R0", "j", "batch", 4.0, 3.0),
                ("R1", "jh", "generated", 40.0, 30.0),
            ]
        );
        assert_eq!(c.cells[0].ratio, 6.5 / 5.0);
        let text = c.to_string();
        assert!(text.contains("fastest median of 2 and 2 runs") && text.contains("1.30"), "{text}");
    }
}
