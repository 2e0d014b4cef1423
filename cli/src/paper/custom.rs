//! `kinegen paper --robot ROBOT`: the paper's two experiments on another robot (a TOML
//! description, or R1 and R2), with the paths scaled to its workspace.
//!
//! Placement: both paths are centred on the robot's base centroid `c` (the mean of
//! `A_i − c_i`, `c_i` a pose robot's attachment offset; a pose robot holds `γ = 0` and carries a
//! pure force, `W = (F, 0)`). They are scaled by `s = ρ / ρ_R0`, where
//! `ρ = min_i (a_i + b_i − |c − (A_i − c_i)|)` is the radius of the largest disk about `c` that
//! every chain reaches (`ρ_R0 = 400 − 400/√3 ≈ 169.06` mm), so on R0 they are the paper's
//! paths: a circle of diameter `100·s` mm about `c` and a line from `c.x − 50·s` to
//! `c.x + 50·s` mm at `y = c.y`. The loads and the sampling are R0's.

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use kinegen::distribution::kernel::max_abs;
use kinegen::distribution::{distribute, Method};
use kinegen::nalgebra::{Const, SVector, Vector2};
use kinegen::task::TaskDim;
use kinegen::ParallelRobot;

use super::{circle_at, figures, gain, repeated_line_at, Args, PathDef, METHODS};
use crate::output::{self, File};
use crate::plot;
use crate::robots::{base_centroid, centroid, Reference};

/// `ρ = min_i (a_i + b_i − |c − (A_i − c_i)|)` (mm) of `robot` about `c`.
fn margin<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    c: Vector2<f64>,
) -> f64 {
    robot
        .chains()
        .iter()
        .map(|ch| {
            let q = ch.platform.map_or(Vector2::zeros(), Vector2::from);
            ch.proximal + ch.distal - (c - (Vector2::from(ch.base) - q)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The centre `c` (mm) and the scale `s` of the paper's paths on `robot`.
///
/// # Errors
/// When the base centroid is outside some chain's reach.
pub fn placement<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
) -> Result<(Vector2<f64>, f64)> {
    let c = base_centroid(robot);
    let rho = margin(robot, c);
    if rho.is_nan() || rho <= 0.0 {
        bail!(
            "the base centroid ({:.2}, {:.2}) mm is out of reach of some chain: the paper's paths \
             are centred there",
            c.x,
            c.y
        );
    }
    Ok((c, rho / margin(&Reference, centroid())))
}

/// Runs the paper's experiments on `robot`, named `label`.
///
/// # Errors
/// An option only R0 has, a pose where a method fails (with the path, sample and method), or the
/// first file that cannot be written.
pub fn run<R, const N: usize, const M: usize>(robot: &R, label: &str, args: &Args) -> Result<()>
where
    R: ParallelRobot<N, M>,
    Const<M>: TaskDim,
{
    for (given, option) in [
        (args.speed, "--speed"),
        (args.tau_max.is_some(), "--tau-max"),
        (args.search.is_some(), "--search"),
    ] {
        if given {
            bail!("{option} runs on R0 only (the robot of the paper's table), not on {label}");
        }
    }
    let start = Instant::now();
    let (c, scale) = placement(robot)?;
    let paths = [
        circle_at(args.samples as usize, c, scale),
        repeated_line_at(args.line_samples as usize, c, scale),
    ];
    // The geometric method is defined for the point task only.
    let methods: Vec<usize> =
        (0..METHODS.len()).filter(|&m| M == 2 || METHODS[m].0 != Method::Geometric).collect();
    let solved = paths
        .iter()
        .map(|p| solve(robot, p, &methods))
        .collect::<Result<Vec<Vec<Vec<SVector<f64, N>>>>>>()?;

    let mut table = format!(
        "The paper's paths on {label} ({N} chains, {}), centred on its base centroid \
         c = ({:.2}, {:.2}) mm and scaled by s = {:.4} (the reach margin about c relative to R0's)\n",
        if M == 2 { "point task" } else { "pose task at γ = 0, W = (F, 0)" },
        c.x,
        c.y,
        scale
    );
    let _ = writeln!(
        table,
        "m(x) = max_i |τ_i| in N·mm; gain = (peak_ref − peak)/peak_ref, > 0 is better"
    );
    for p in &paths {
        let _ = writeln!(table, "  {}", p.title);
    }
    let _ = writeln!(
        table,
        "\n{:<7} {:<10} {:>8} {:>8} {:>12} {:>12}\n{}",
        "path",
        "method",
        "peak",
        "mean",
        "vs min-norm",
        "vs weighted",
        "-".repeat(62)
    );
    let mut files = Vec::new();
    let mut csv = String::from("path,index,x_mm,y_mm,fx_n,fy_n");
    for &m in &methods {
        let name = METHODS[m].0.name().replace('-', "_");
        for i in 1..=N {
            let _ = write!(csv, ",{name}_tau{i}");
        }
        let _ = write!(csv, ",{name}_max");
    }
    csv.push('\n');
    for (path, tau) in paths.iter().zip(&solved) {
        let n = tau.len() as f64;
        let peak: Vec<f64> = (0..methods.len())
            .map(|k| tau.iter().map(|t| max_abs(&t[k])).fold(0.0, f64::max))
            .collect();
        for (k, &m) in methods.iter().enumerate() {
            let mean = tau.iter().map(|t| max_abs(&t[k])).sum::<f64>() / n;
            let versus = |r: usize| {
                if k <= r {
                    format!("{:>12}", "—")
                } else {
                    format!("{:+10.2} %", gain(peak[r], peak[k]))
                }
            };
            let _ = writeln!(
                table,
                "{:<7} {:<10} {:>8.2} {:>8.2} {} {}",
                path.key,
                METHODS[m].0.name(),
                peak[k],
                mean,
                versus(0),
                versus(1)
            );
        }
        for (i, (sample, t)) in path.samples.iter().zip(tau).enumerate() {
            let _ = write!(
                csv,
                "{},{i},{},{},{},{}",
                path.key, sample.x.x, sample.x.y, sample.f.x, sample.f.y
            );
            for tk in t {
                for v in tk.iter() {
                    let _ = write!(csv, ",{v}");
                }
                let _ = write!(csv, ",{}", max_abs(tk));
            }
            csv.push('\n');
        }
        files.extend(figures::robot_path_figures(robot, label, path, &methods, &|s, m| {
            let k = methods.iter().position(|&x| x == m).unwrap_or(0);
            tau[s][k].as_slice().to_vec()
        })?);
    }
    files.insert(0, File::text("paper.csv", csv));
    files.insert(1, File::text("table.txt", table.clone()));
    let computed = start.elapsed();
    super::report_and_write(&table, &args.out, &files, start, computed)
}

/// The torques `[sample][k]` of `methods[k]` along `path` (checked).
fn solve<R, const N: usize, const M: usize>(
    robot: &R,
    path: &PathDef,
    methods: &[usize],
) -> Result<Vec<Vec<SVector<f64, N>>>>
where
    R: ParallelRobot<N, M>,
    Const<M>: TaskDim,
{
    path.samples
        .iter()
        .enumerate()
        .map(|(s, sample)| {
            let x = SVector::<f64, M>::from_fn(|i, _| [sample.x.x, sample.x.y, 0.0][i]);
            let w = SVector::<f64, M>::from_fn(|i, _| [sample.f.x, sample.f.y, 0.0][i]);
            methods
                .iter()
                .map(|&m| {
                    let method = METHODS[m].0;
                    distribute(robot, &x, &w, method)
                        .map(|d| d.tau)
                        .map_err(|e| anyhow!(output::distribution_message(&e)))
                        .with_context(|| {
                            format!(
                                "{} sample {} of {} at ({}, {}) mm, method {method}",
                                path.key,
                                s + 1,
                                path.samples.len(),
                                plot::number_with(sample.x.x, 3),
                                plot::number_with(sample.x.y, 3)
                            )
                        })
                })
                .collect()
        })
        .collect()
}
