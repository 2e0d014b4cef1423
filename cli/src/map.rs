//! `kinegen map`: a workspace map of a reference robot: R0 (point task, the default), or R1 or
//! R2 (pose task) at a fixed platform orientation γ.
//!
//! Over a grid of cell centres covering the bounding box of the intersection of the chains'
//! reach disks, per point: reachable or not ([`check_pose`](ParallelRobot::check_pose)),
//! `cond(J)`, `min_i |r_i|` and the worst-case min-max torque, `max` over load directions of
//! `max_i |τ_i|` with the exact [`min_max`] distribution, for a load of the given magnitude
//! (a pure force through `C` for a pose robot: `W = (F_x, F_y, 0)`). For a pose robot `cond(J)`
//! is that of `J · diag(1, 1, 1/L)`, `L = rms |c_i|` (docs/model.md §9), since raw `J` mixes
//! 1/mm and 1/1 columns. The grid is evaluated in parallel (rayon), one row per task.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::{bail, Result};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use kinegen::distribution::{distribute, max_abs, min_max, DistributionError, Method, TaskDim};
use kinegen::nalgebra::{Const, DMatrix, SMatrix, SVector, Vector2};
use kinegen::{KinematicsError, ParallelRobot};
use rayon::prelude::*;

use crate::heatmap::{self, Heatmap, Scale, Value};
use crate::output::{self, File};
use crate::robots::{centroid, Reference, R1, R2};

/// The robots `kinegen map` knows.
#[derive(clap::ValueEnum, Copy, Clone, Debug, PartialEq, Eq)]
pub enum RobotName {
    /// R0, the reference robot of the paper's point-task problem (equilateral base, 200 mm links).
    R0,
    /// R1, the classic 3-RRR with a moving platform.
    R1,
    /// R2, a redundant 4-RRR with a moving platform.
    R2,
}

impl RobotName {
    fn label(self) -> &'static str {
        match self {
            RobotName::R0 => "R0",
            RobotName::R1 => "R1",
            RobotName::R2 => "R2",
        }
    }
}

/// Arguments of `kinegen map`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Directory for the CSV and the SVG heatmaps (created if missing).
    #[arg(long, default_value = "target/map")]
    pub out: PathBuf,
    /// Grid points along the longer side of the workspace's bounding box (square cells).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(2..=4000))]
    pub resolution: u32,
    /// Magnitude of the load (N) resisted from every direction.
    #[arg(long, default_value_t = 1.0, value_parser = parse_force, allow_negative_numbers = true)]
    pub force: f64,
    /// Load directions, evenly spaced over the full turn.
    #[arg(long, default_value_t = 72, value_parser = clap::value_parser!(u32).range(1..=3600))]
    pub directions: u32,
    /// The robot to map.
    #[arg(long, value_enum, default_value_t = RobotName::R0)]
    pub robot: RobotName,
    /// The platform orientation γ (degrees) a pose robot is mapped at; ignored for R0.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = parse_angle)]
    pub gamma: f64,
}

fn parse_angle(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("`{s}` is not a finite angle in degrees")),
    }
}

fn parse_force(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|e| format!("`{s}` is not a number: {e}"))?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("the force must be a finite positive number of newtons, got {s}"))
    }
}

/// What the map knows about one grid point.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Point {
    /// Some chain cannot reach it.
    Unreachable,
    /// Reachable, but a chain is singular or `Jᵀ` rank-deficient there.
    Singular,
    /// Reachable and regular.
    Regular {
        /// `cond(J)`, the ratio of its singular values.
        cond: f64,
        /// `min_i |r_i|` (mm).
        min_arm: f64,
        /// `max` over the load directions of the min-max `max_i |τ_i|` (N·mm).
        worst: f64,
    },
}

/// The evaluated grid: `points[iy * nx + ix]` at the cell centre `(x(ix), y(iy))`.
pub struct Grid {
    /// Columns.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// The x extent of the grid (cell edges), mm.
    pub x_range: (f64, f64),
    /// The y extent of the grid (cell edges), mm.
    pub y_range: (f64, f64),
    /// Row-major points.
    pub points: Vec<Point>,
}

impl Grid {
    /// The centre of cell `(ix, iy)`, mm.
    pub fn centre(&self, ix: usize, iy: usize) -> Vector2<f64> {
        let (x0, x1) = self.x_range;
        let (y0, y1) = self.y_range;
        Vector2::new(
            x0 + (ix as f64 + 0.5) * (x1 - x0) / self.nx as f64,
            y0 + (iy as f64 + 0.5) * (y1 - y0) / self.ny as f64,
        )
    }
}

/// The bounding box `((x_min, x_max), (y_min, y_max))` of the intersection of the disks
/// (centre, radius), or `None` if they do not all overlap. For a chain of a point robot the disk
/// is `|C − A_i| ≤ a_i + b_i`; on a platform at orientation γ it is centred at `A_i − R(γ)c_i`.
///
/// The box of a convex intersection of disks is attained at a disk's extreme point (±x, ±y)
/// that lies in every other disk, or at an intersection point of two circles.
pub fn reach_box(disks: &[(Vector2<f64>, f64)]) -> Option<((f64, f64), (f64, f64))> {
    let disks = disks.to_vec();
    let mut candidates = Vec::new();
    for &(c, r) in &disks {
        for d in [Vector2::x(), -Vector2::x(), Vector2::y(), -Vector2::y()] {
            candidates.push(c + r * d);
        }
    }
    for (i, &(c0, r0)) in disks.iter().enumerate() {
        for &(c1, r1) in &disks[i + 1..] {
            let d = c1 - c0;
            let dist = d.norm();
            if dist == 0.0 || dist > r0 + r1 || dist < (r0 - r1).abs() {
                continue;
            }
            let along = (r0 * r0 - r1 * r1 + dist * dist) / (2.0 * dist);
            let h = (r0 * r0 - along * along).max(0.0).sqrt();
            let mid = c0 + d * (along / dist);
            let perp = Vector2::new(-d.y, d.x) * (h / dist);
            candidates.extend([mid + perp, mid - perp]);
        }
    }
    let inside = |p: &Vector2<f64>| disks.iter().all(|&(c, r)| (p - c).norm() <= r * (1.0 + 1e-12));
    let mut b: Option<((f64, f64), (f64, f64))> = None;
    for p in candidates.iter().filter(|p| inside(p)) {
        b = Some(match b {
            None => ((p.x, p.x), (p.y, p.y)),
            Some(((x0, x1), (y0, y1))) => ((x0.min(p.x), x1.max(p.x)), (y0.min(p.y), y1.max(p.y))),
        });
    }
    b.filter(|((x0, x1), (y0, y1))| x1 > x0 && y1 > y0)
}

/// `directions` loads of magnitude `force` (N), evenly spaced over the full turn from `+x`.
fn loads_for(force: f64, directions: usize) -> Vec<Vector2<f64>> {
    (0..directions)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / directions as f64;
            force * Vector2::new(t.cos(), t.sin())
        })
        .collect()
}

fn loads(args: &Args) -> Vec<Vector2<f64>> {
    loads_for(args.force, args.directions as usize)
}

/// The task coordinates of the grid point `c` (mm) at orientation `gamma` (rad): `(x, y)` or
/// `(x, y, γ)`.
fn pose<const M: usize>(c: Vector2<f64>, gamma: f64) -> SVector<f64, M> {
    SVector::from_fn(|i, _| [c.x, c.y, gamma][i])
}

/// The wrench of a pure force `f` through `C`: `F` or `(F_x, F_y, 0)`.
fn wrench<const M: usize>(f: Vector2<f64>) -> SVector<f64, M> {
    SVector::from_fn(|i, _| [f.x, f.y, 0.0][i])
}

/// Evaluates one grid point of `robot` at `x`; `unit` is the length `L` that scales the
/// orientation column of `J` for its condition number (ignored for the point task).
fn evaluate<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    directions: &[SVector<f64, M>],
    unit: f64,
) -> Point
where
    R: ParallelRobot<N, M>,
    Const<M>: TaskDim,
{
    // The checked call classifies the pose (reach, singular chain, rank of Jᵀ) once.
    match distribute(robot, x, &directions[0], Method::MinMax) {
        Ok(_) => {}
        Err(DistributionError::Kinematics(KinematicsError::Unreachable { .. })) => {
            return Point::Unreachable
        }
        Err(_) => return Point::Singular,
    }
    let j: SMatrix<f64, N, M> = robot.jacobian(x);
    let scaled =
        SMatrix::<f64, N, M>::from_fn(|r, c| if c < 2 { j[(r, c)] } else { j[(r, c)] / unit });
    // Const-generic SVD needs dimension bounds the caller cannot name; a dynamic copy is cheap.
    let sv = DMatrix::from_column_slice(N, M, scaled.as_slice()).singular_values();
    let cond = sv.max() / sv.min();
    let min_arm = robot.moment_arms(x).abs().min();
    let worst = directions.iter().map(|f| max_abs(&min_max(&j, f))).fold(0.0, f64::max);
    if cond.is_finite() && worst.is_finite() {
        Point::Regular { cond, min_arm, worst }
    } else {
        Point::Singular
    }
}

/// The reach disks of `robot`'s chains for its end point `C` at orientation `gamma`, and the
/// rms attachment distance `L` (1 for a point robot).
fn disks<R, const N: usize, const M: usize>(
    robot: &R,
    gamma: f64,
) -> (Vec<(Vector2<f64>, f64)>, f64)
where
    R: ParallelRobot<N, M>,
{
    let origin = pose::<M>(Vector2::zeros(), gamma);
    let q = robot.attachment_points(&origin);
    let chains = robot.chains();
    let disks = chains
        .iter()
        .zip(&q)
        .map(|(c, q)| (Vector2::from(c.base) - q, c.proximal + c.distal))
        .collect();
    let l = (q.iter().map(|q| q.norm_squared()).sum::<f64>() / N as f64).sqrt();
    (disks, if l > 0.0 { l } else { 1.0 })
}

/// Evaluates the whole grid in parallel, with a progress bar on a terminal once the run has
/// taken longer than a moment. `directions` must be at least 1.
///
/// # Errors
/// When the chains' reach disks have no common point.
pub fn evaluate_grid<R, const N: usize, const M: usize>(
    robot: &R,
    gamma: f64,
    resolution: usize,
    force: f64,
    directions: usize,
) -> Result<Grid>
where
    R: ParallelRobot<N, M> + Sync,
    Const<M>: TaskDim,
{
    let (disks, unit) = disks(robot, gamma);
    let Some((x_range, y_range)) = reach_box(&disks) else {
        bail!("the chains' reach disks do not overlap: the robot has no workspace");
    };
    let (w, h) = (x_range.1 - x_range.0, y_range.1 - y_range.0);
    let (nx, ny) = if w >= h {
        (resolution, ((resolution as f64 * h / w).round() as usize).max(2))
    } else {
        (((resolution as f64 * w / h).round() as usize).max(2), resolution)
    };
    let loads: Vec<SVector<f64, M>> =
        loads_for(force, directions).into_iter().map(wrench).collect();
    let mut grid = Grid { nx, ny, x_range, y_range, points: Vec::new() };

    let bar = ProgressBar::with_draw_target(Some(ny as u64), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} rows ({eta} left)")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let shown = AtomicBool::new(false);
    let start = Instant::now();
    let on_terminal = std::io::stdout().is_terminal();
    let rows: Vec<Vec<Point>> = (0..ny)
        .into_par_iter()
        .map(|iy| {
            let row = (0..nx)
                .map(|ix| evaluate(robot, &pose(grid.centre(ix, iy), gamma), &loads, unit))
                .collect();
            bar.inc(1);
            if on_terminal
                && start.elapsed() > Duration::from_millis(300)
                && !shown.swap(true, Ordering::Relaxed)
            {
                bar.set_draw_target(ProgressDrawTarget::stdout());
            }
            row
        })
        .collect();
    bar.finish_and_clear();
    grid.points = rows.into_iter().flatten().collect();
    Ok(grid)
}

/// Runs `kinegen map`.
///
/// # Errors
/// A robot without workspace, a failed figure, or the first file that cannot be written.
pub fn run(args: &Args) -> Result<()> {
    match args.robot {
        RobotName::R0 => run_for(&Reference, args),
        RobotName::R1 => run_for(&R1, args),
        RobotName::R2 => run_for(&R2, args),
    }
}

fn run_for<R, const N: usize, const M: usize>(robot: &R, args: &Args) -> Result<()>
where
    R: ParallelRobot<N, M> + Sync,
    Const<M>: TaskDim,
{
    let start = Instant::now();
    let gamma = args.gamma.to_radians();
    let (resolution, directions) = (args.resolution as usize, args.directions as usize);
    let grid = evaluate_grid(robot, gamma, resolution, args.force, directions)?;
    let evaluated = start.elapsed();
    let name = if M == 3 {
        format!("{} at γ = {}°", args.robot.label(), args.gamma)
    } else {
        args.robot.label().to_string()
    };

    let bases: Vec<[f64; 2]> = robot.chains().iter().map(|c| c.base).collect();
    let figure = |title: String, bar: &str, scale, f: &dyn Fn(f64, f64, f64) -> f64| {
        let values = grid
            .points
            .iter()
            .map(|p| match *p {
                Point::Unreachable => Value::Blank,
                Point::Singular => Value::Singular,
                Point::Regular { cond, min_arm, worst } => Value::Number(f(cond, min_arm, worst)),
            })
            .collect();
        heatmap::render(&Heatmap {
            title,
            bar_desc: bar.to_string(),
            scale,
            nx: grid.nx,
            ny: grid.ny,
            x_range: grid.x_range,
            y_range: grid.y_range,
            values,
            bases: &bases,
        })
    };
    let files = vec![
        File::text("map.csv", csv(&grid)),
        File::text(
            "map_cond.svg",
            figure(format!("{name} workspace: cond(J)"), "cond(J)", Scale::Log10, &|c, _, _| c)?,
        ),
        File::text(
            "map_min_moment_arm.svg",
            figure(
                format!("{name} workspace: min_i |r_i|"),
                "min |r_i| (mm)",
                Scale::Linear,
                &|_, r, _| r,
            )?,
        ),
        File::text(
            "map_worst_torque.svg",
            figure(
                format!(
                    "{name} workspace: worst-case min-max torque, |F| = {} N, {} directions",
                    args.force, args.directions
                ),
                "worst-case max_i |τ_i| (N·mm)",
                Scale::Log10,
                &|_, _, w| w,
            )?,
        ),
    ];
    let written = output::write_all(&args.out, &files)?;

    print!("{}", summary(robot, &grid, args, &name));
    println!("wrote {} files to {}:", written.len(), args.out.display());
    for p in &written {
        println!("  {}", p.display());
    }
    println!(
        "evaluated in {:.3} s, done in {:.3} s",
        evaluated.as_secs_f64(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The counts and ranges of the map, and its values at R0's base centroid or a pose robot's
/// home `C = 0`.
fn summary<R, const N: usize, const M: usize>(
    robot: &R,
    grid: &Grid,
    args: &Args,
    name: &str,
) -> String
where
    R: ParallelRobot<N, M>,
    Const<M>: TaskDim,
{
    let total = grid.points.len();
    let unreachable = grid.points.iter().filter(|p| **p == Point::Unreachable).count();
    let singular = grid.points.iter().filter(|p| **p == Point::Singular).count();
    let regular = total - unreachable - singular;
    let mut s = format!(
        "{name} workspace map: {} × {} grid over x {:.2}..{:.2} mm, y {:.2}..{:.2} mm\n\
         {regular} regular, {singular} singular, {unreachable} unreachable of {total} points\n",
        grid.nx, grid.ny, grid.x_range.0, grid.x_range.1, grid.y_range.0, grid.y_range.1
    );
    let regular: Vec<(usize, f64, f64, f64)> = grid
        .points
        .iter()
        .enumerate()
        .filter_map(|(i, p)| match *p {
            Point::Regular { cond, min_arm, worst } => Some((i, cond, min_arm, worst)),
            _ => None,
        })
        .collect();
    let range = |f: fn(&(usize, f64, f64, f64)) -> f64| {
        regular
            .iter()
            .map(f)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(v), hi.max(v)))
    };
    if !regular.is_empty() {
        let (c0, c1) = range(|p| p.1);
        let (r0, r1) = range(|p| p.2);
        let (w0, w1) = range(|p| p.3);
        s += &format!(
            "over the regular points: cond(J) {c0:.3} .. {c1:.3e}, min |r_i| {r0:.3} .. {r1:.2} mm, \
             worst-case min-max torque {w0:.2} .. {w1:.3e} N·mm (|F| = {} N)\n",
            args.force
        );
    }
    let (c, place) =
        if M == 2 { (centroid(), "the base centroid") } else { (Vector2::zeros(), "home") };
    let (_, unit) = disks(robot, args.gamma.to_radians());
    let loads: Vec<SVector<f64, M>> = loads(args).into_iter().map(wrench).collect();
    let x = pose::<M>(c, args.gamma.to_radians());
    if let Point::Regular { cond, min_arm, worst } = evaluate(robot, &x, &loads, unit) {
        s += &format!(
            "at {place} C = ({:.2}, {:.2}) mm: cond(J) {cond:.4}, min |r_i| {min_arm:.2} mm, \
             worst-case min-max torque {worst:.2} N·mm\n",
            c.x, c.y
        );
    }
    s
}

/// One row per grid point; the numeric columns are empty where the point is not regular.
fn csv(grid: &Grid) -> String {
    let mut out = String::from("ix,iy,x_mm,y_mm,status,cond_j,min_abs_r_mm,worst_min_max_nmm\n");
    for (i, p) in grid.points.iter().enumerate() {
        let (ix, iy) = (i % grid.nx, i / grid.nx);
        let x = grid.centre(ix, iy);
        let tail = match *p {
            Point::Unreachable => "unreachable,,,".to_string(),
            Point::Singular => "singular,,,".to_string(),
            Point::Regular { cond, min_arm, worst } => format!("regular,{cond},{min_arm},{worst}"),
        };
        out += &format!("{ix},{iy},{},{},{tail}\n", x.x, x.y);
    }
    out
}
