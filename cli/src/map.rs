//! `kinegen map`: a workspace map of a robot: a TOML description evaluated at run time, or a
//! reference robot, R0 (point task, the default), R1 or R2 (pose task); a pose robot is mapped at
//! a fixed platform orientation γ.
//!
//! Over a grid of cell centres covering the bounding box of the intersection of the chains'
//! reach disks, per point: reachable or not ([`check_pose`](ParallelRobot::check_pose)),
//! `cond(J)`, `min_i |r_i|` and the worst-case min-max torque, `max` over load directions of
//! `max_i |τ_i|` with the exact [`min_max`] distribution, for a load of the given magnitude
//! (a pure force through `C` for a pose robot: `W = (F_x, F_y, 0)`). For a pose robot `cond(J)`
//! is that of `J · diag(1, 1, 1/L)`, `L = rms |c_i|` (docs/model.md §9), since raw `J` mixes
//! 1/mm and 1/1 columns.
//!
//! With the actuator rating `τmax` (the same on every actuator; docs/model.md §11) it also maps
//! the exact inradius `ρ(x)` of the wrench capability `{Jᵀτ : |τ_i| ≤ τmax}` (for a pose robot
//! of its force slice at `M_z = 0`) and the exact worst case it implies: the worst-case
//! min-max torque for a load of magnitude `f` is `f τmax / ρ` (the rated min-max utilisation is
//! the gauge of the capability, whose largest value on the unit circle is `1/ρ`). The sampled
//! worst case can only be below it; the map reports by how much. With a load it maps where the
//! rated min-max utilisation is at most 1, and with a preload where [`preloaded`] holds the load.
//! The grid is evaluated in parallel (rayon), one row per task.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{bail, Result};
use kinegen::distribution::__at_jacobian::preload as preloaded;
use kinegen::distribution::kernel::{
    internal_force_signs, max_abs, min_max, rated_min_max, wrench_inradius,
    wrench_inradius_at_moment,
};
use kinegen::distribution::{distribute, DistributionError, Infeasibility, Method};
use kinegen::nalgebra::{Const, DMatrix, SMatrix, SVector, Vector2};
use kinegen::task::TaskDim;
use kinegen::{KinematicsError, ParallelRobot};
use plotters::style::RGBColor;

use crate::heatmap::{self, Heatmap, Scale, Value};
use crate::output::{self, File};
use crate::ratings::{self, Load};
use crate::robots::{parse_robot, Reference, RobotChoice, RobotName, R1, R2};

mod grid;
mod report;

pub use grid::{evaluate_grid, Grid};

/// Arguments of `kinegen map`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Directory for the CSV and the SVG heatmaps (created if missing; a relative path is taken
    /// from the current directory).
    #[arg(long, value_name = "DIR", default_value = "kinegen-out/map")]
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
    /// The robot to map: a TOML description (as `build.rs` compiles; every value a number),
    /// evaluated without compiling it.
    #[arg(value_name = "ROBOT.toml", conflicts_with = "robot")]
    pub file: Option<PathBuf>,
    /// The robot to map by name (r0, r1, r2) or a TOML description, instead of ROBOT.toml.
    #[arg(long, value_name = "r0|r1|r2|FILE", default_value = "r0", value_parser = parse_robot)]
    pub robot: RobotChoice,
    /// The platform orientation γ (degrees) a pose robot is mapped at; ignored for a point robot.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true, value_parser = parse_angle)]
    pub gamma: f64,
    /// The rating τmax of every actuator (N·mm): |τ_i| ≤ τmax. Maps the inradius ρ (N) of the
    /// wrench capability {Jᵀτ : |τ_i| ≤ τmax}, the largest force held in every direction (for a
    /// pose robot together with M_z = 0), and the exact worst-case torque |F|·τmax/ρ beside the
    /// sampled one (docs/model.md §11). [default: the robot's declared `rating` (equal on every
    /// chain), or 300 for a robot that declares none]
    #[arg(long, value_name = "V", value_parser = ratings::parse_tau_max,
          allow_negative_numbers = true)]
    pub tau_max: Option<f64>,
    /// A load FX,FY (N; a pose robot also takes FX,FY,MZ, MZ in N·mm about the platform point
    /// C): maps where the rated min-max torques hold it, max_i |τ_i|/τmax ≤ 1 (docs/model.md
    /// §11).
    #[arg(long, value_name = "FX,FY", value_parser = ratings::parse_load,
          allow_hyphen_values = true)]
    pub load: Option<Load>,
    /// An anti-backlash preload P (N·mm, every actuator, needs --load): maps where the load can
    /// be held with s_i τ_i ≥ P and |τ_i| ≤ τmax, s the robot's internal-force sign pattern at
    /// each point (docs/model.md §11). Needs one actuator more than task coordinates (R0, R2).
    #[arg(long, value_name = "P", requires = "load", value_parser = ratings::parse_preload,
          allow_negative_numbers = true)]
    pub preload: Option<f64>,
    /// Which internal-force sign pattern the preload keeps (the signs of the torques with which
    /// the actuators push against each other without loading the end point): 0, the one with
    /// s_1 = +1 (the first actuator's torque positive), or 1, its opposite.
    #[arg(long, value_name = "0|1", default_value_t = 0, requires = "preload",
          value_parser = clap::value_parser!(u8).range(0..=1))]
    pub preload_signs: u8,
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
    Regular(Metrics),
}

/// The values of a regular grid point.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Metrics {
    /// `cond(J)`, the ratio of its singular values.
    pub cond: f64,
    /// `min_i |r_i|` (mm).
    pub min_arm: f64,
    /// `max` over the sampled load directions of the min-max `max_i |τ_i|` (N·mm).
    pub worst: f64,
    /// The wrench capability's inradius `ρ` (N) with the ratings.
    pub rho: f64,
    /// The exact worst case over every load direction, `f τmax / ρ` (N·mm).
    pub worst_exact: f64,
    /// The rated min-max utilisation of the load, if one was given.
    pub rated: Option<f64>,
    /// Whether the preload, if one was given, holds the load.
    pub preload: Option<PreloadCell>,
}

/// The outcome of [`preloaded`] at a grid point.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum PreloadCell {
    /// Feasible, with the utilisation of the preloaded torques.
    Feasible(f64),
    /// Infeasible, for this reason.
    Infeasible(Infeasibility),
    /// No internal-force sign pattern (the null space of `Jᵀ` is not one-dimensional).
    NoPattern,
}

/// What to evaluate at every grid point besides the geometry.
pub struct Layers<const M: usize> {
    /// The sampled load directions, scaled to the load magnitude (N).
    pub directions: Vec<SVector<f64, M>>,
    /// The load magnitude `f` of the directions (N).
    pub force: f64,
    /// The length `L` that scales the orientation column of `J` for `cond` (1 for a point
    /// robot).
    pub unit: f64,
    /// The rating of every actuator (N·mm).
    pub tau_max: f64,
    /// The load of the rated-feasibility layer.
    pub load: Option<SVector<f64, M>>,
    /// The preload `P` (N·mm) and the sign pattern (0 or 1) of the preload layer.
    pub preload: Option<(f64, usize)>,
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
pub(super) fn pose<const M: usize>(c: Vector2<f64>, gamma: f64) -> SVector<f64, M> {
    SVector::from_fn(|i, _| [c.x, c.y, gamma][i])
}

/// The wrench of a pure force `f` through `C`: `F` or `(F_x, F_y, 0)`.
fn wrench<const M: usize>(f: Vector2<f64>) -> SVector<f64, M> {
    SVector::from_fn(|i, _| [f.x, f.y, 0.0][i])
}

/// `ρ` (N) at the pose of `j` with every rating `tau_max`: the inradius of the point task's
/// wrench capability, or of a pose task's force slice at `M_z = 0`.
fn inradius<const N: usize, const M: usize>(j: &SMatrix<f64, N, M>, tau_max: f64) -> f64 {
    let ratings = SVector::<f64, N>::repeat(tau_max);
    if M == 2 {
        wrench_inradius(&SMatrix::<f64, N, 2>::from_fn(|r, c| j[(r, c)]), &ratings)
    } else {
        wrench_inradius_at_moment(&SMatrix::<f64, N, 3>::from_fn(|r, c| j[(r, c)]), &ratings, 0.0)
    }
}

/// Evaluates one grid point of `robot` at `x`.
pub(super) fn evaluate<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    layers: &Layers<M>,
) -> Point
where
    R: ParallelRobot<N, M>,
    Const<M>: TaskDim,
{
    evaluate_with(robot, x, &robot.jacobian(x), &robot.moment_arms(x), layers)
}

/// [`evaluate`] with `J` and the moment arms at `x` already computed (a row of the grid at a
/// time, on the widest SIMD lanes the CPU has: `kinegen::batch`).
pub(super) fn evaluate_with<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    j: &SMatrix<f64, N, M>,
    arms: &SVector<f64, N>,
    layers: &Layers<M>,
) -> Point
where
    R: ParallelRobot<N, M>,
    Const<M>: TaskDim,
{
    let (directions, unit) = (&layers.directions, layers.unit);
    // The checked call classifies the pose (reach, singular chain, rank of Jᵀ) once.
    match distribute(robot, x, &directions[0], Method::MinMax).map(|d| d.tau) {
        Ok(_) => {}
        Err(DistributionError::Kinematics(KinematicsError::Unreachable { .. })) => {
            return Point::Unreachable
        }
        Err(_) => return Point::Singular,
    }
    let scaled =
        SMatrix::<f64, N, M>::from_fn(|r, c| if c < 2 { j[(r, c)] } else { j[(r, c)] / unit });
    // Const-generic SVD needs dimension bounds the caller cannot name; a dynamic copy is cheap.
    let sv = DMatrix::from_column_slice(N, M, scaled.as_slice()).singular_values();
    let cond = sv.max() / sv.min();
    let min_arm = arms.abs().min();
    let worst = directions.iter().map(|f| max_abs(&min_max(j, f))).fold(0.0, f64::max);
    let rho = inradius(j, layers.tau_max);
    let worst_exact = layers.force * layers.tau_max / rho;
    let tau_max = SVector::<f64, N>::repeat(layers.tau_max);
    let rated = layers.load.map(|w| rated_min_max(j, &w, &tau_max).utilisation);
    let preload = match (layers.load, layers.preload) {
        (Some(w), Some((p, pattern))) => Some(match internal_force_signs(j) {
            None => PreloadCell::NoPattern,
            Some(signs) => {
                match preloaded(j, &w, &ratings::limits(layers.tau_max, signs[pattern], p)) {
                    Ok(r) => PreloadCell::Feasible(r.utilisation),
                    Err(DistributionError::Infeasible { cause, .. }) => {
                        PreloadCell::Infeasible(cause)
                    }
                    Err(_) => PreloadCell::NoPattern,
                }
            }
        }),
        _ => None,
    };
    // A non-finite utilisation (an overflowing load) is drawn as overloaded, not singular.
    if cond.is_finite() && worst.is_finite() && worst_exact.is_finite() && rho > 0.0 {
        Point::Regular(Metrics { cond, min_arm, worst, rho, worst_exact, rated, preload })
    } else {
        Point::Singular
    }
}

/// The reach disks of `robot`'s chains for its end point `C` at orientation `gamma`, and the
/// rms attachment distance `L` (1 for a point robot).
pub(super) fn disks<R, const N: usize, const M: usize>(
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

/// The layers `args` asks for on `robot` at the orientation `gamma` (rad).
pub(super) fn layers<R, const N: usize, const M: usize>(
    robot: &R,
    gamma: f64,
    args: &Args,
    tau_max: f64,
) -> Layers<M>
where
    R: ParallelRobot<N, M>,
{
    Layers {
        directions: loads(args).into_iter().map(wrench).collect(),
        force: args.force,
        unit: disks(robot, gamma).1,
        tau_max,
        load: args.load.map(|l| l.wrench()),
        preload: args.preload.map(|p| (p, usize::from(args.preload_signs))),
    }
}

/// Runs `kinegen map`.
///
/// # Errors
/// A robot without workspace, a failed figure, or the first file that cannot be written.
pub fn run(args: &Args) -> Result<()> {
    let choice = args.file.clone().map_or_else(|| args.robot.clone(), RobotChoice::File);
    match choice {
        RobotChoice::Named(RobotName::R0) => run_for(&Reference, "R0", args),
        RobotChoice::Named(RobotName::R1) => run_for(&R1, "R1", args),
        RobotChoice::Named(RobotName::R2) => run_for(&R2, "R2", args),
        RobotChoice::File(path) => {
            let robot = kinegen_interp::Description::load(&path)?;
            kinegen_interp::with_robot!(&robot, |r| run_for(r, robot.name(), args))
        }
    }
}

fn run_for<R, const N: usize, const M: usize>(robot: &R, label: &str, args: &Args) -> Result<()>
where
    R: ParallelRobot<N, M> + Sync,
    Const<M>: TaskDim,
{
    let start = Instant::now();
    if let Some(load) = args.load {
        if M == 2 && load.mz.is_some() {
            bail!("--load takes FX,FY (N) for {label}, a point robot: no moment");
        }
    }
    if args.preload.is_some() && N != M + 1 {
        bail!(
            "--preload needs exactly one actuator more than task coordinates (R0, R2): {label} \
             has {N} actuators for {M} coordinates, no internal force to preload with"
        );
    }
    let tau_max = ratings::resolve(robot, args.tau_max, label)?;
    let gamma = args.gamma.to_radians();
    let layers = layers(robot, gamma, args, tau_max);
    let grid = evaluate_grid(robot, gamma, args.resolution as usize, &layers)?;
    let evaluated = start.elapsed();
    let name = if M == 3 { format!("{label} at γ = {}°", args.gamma) } else { label.to_string() };

    let bases: Vec<[f64; 2]> = robot.chains().iter().map(|c| c.base).collect();
    let figure = |title: String,
                  bar: &str,
                  scale,
                  categories: &[(&str, RGBColor)],
                  f: &dyn Fn(&Metrics) -> Value| {
        let values = grid
            .points
            .iter()
            .map(|p| match p {
                Point::Unreachable => Value::Blank,
                Point::Singular => Value::Singular,
                Point::Regular(m) => f(m),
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
            categories: categories.iter().map(|(s, c)| (s.to_string(), *c)).collect(),
        })
    };
    let mut files = vec![
        File::text("map.csv", report::csv(&grid)),
        File::text(
            "map_cond.svg",
            figure(format!("{name} workspace: cond(J)"), "cond(J)", Scale::Log10, &[], &|m| {
                Value::Number(m.cond)
            })?,
        ),
        File::text(
            "map_min_moment_arm.svg",
            figure(
                format!("{name} workspace: min_i |r_i|"),
                "min |r_i| (mm)",
                Scale::Linear,
                &[],
                &|m| Value::Number(m.min_arm),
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
                &[],
                &|m| Value::Number(m.worst),
            )?,
        ),
        File::text(
            "map_inradius.svg",
            figure(
                format!("{name} workspace: wrench inradius ρ, τmax = {tau_max} N·mm each"),
                "ρ (N), held in every direction",
                Scale::Log10,
                &[],
                &|m| Value::Number(m.rho),
            )?,
        ),
        File::text(
            "map_worst_torque_gap.svg",
            figure(
                format!(
                    "{name} workspace: sampled ({} directions) vs exact worst case |F|·τmax/ρ",
                    args.directions
                ),
                "(exact − sampled) / exact (%)",
                Scale::Linear,
                &[],
                &|m| Value::Number(100.0 * gap(m)),
            )?,
        ),
    ];
    if let Some(load) = args.load {
        files.push(File::text(
            "map_rated_feasible.svg",
            figure(
                format!("{name} workspace: rated min-max for {load}, τmax = {tau_max} N·mm"),
                "utilisation max_i |τ_i| / τmax",
                Scale::Linear,
                &[("u > 1: the load exceeds the ratings", OVERLOADED)],
                &|m| match m.rated {
                    Some(u) if u <= 1.0 => Value::Number(u),
                    _ => Value::Category(0),
                },
            )?,
        ));
    }
    if let (Some(load), Some(p)) = (args.load, args.preload) {
        files.push(File::text(
            "map_preload_feasible.svg",
            figure(
                format!(
                    "{name}: preload {p} N·mm, sign pattern {}, {load}, τmax = {tau_max} N·mm",
                    args.preload_signs
                ),
                "utilisation max_i |τ_i| / τmax",
                Scale::Linear,
                &[
                    ("the preload cannot be met", PRELOAD_FAILS),
                    ("the load exceeds the ratings", OVERLOADED),
                    ("the preload and the ratings cannot be met together", BOTH_FAIL),
                ],
                &|m| match m.preload {
                    Some(PreloadCell::Feasible(u)) => Value::Number(u),
                    Some(PreloadCell::Infeasible(Infeasibility::Preload)) => Value::Category(0),
                    Some(PreloadCell::Infeasible(Infeasibility::Ratings)) => Value::Category(1),
                    Some(PreloadCell::Infeasible(Infeasibility::PreloadAndRatings)) => {
                        Value::Category(2)
                    }
                    Some(PreloadCell::NoPattern) | None => Value::Singular,
                },
            )?,
        ));
    }
    let written = output::write_all(&args.out, &files)?;

    crate::say!("{}", report::summary(robot, &grid, args, tau_max, &name));
    crate::say!("wrote {} files to {}:\n", written.len(), args.out.display());
    for p in &written {
        crate::say!("  {}\n", p.display());
    }
    crate::say!(
        "evaluated in {:.3} s, done in {:.3} s\n",
        evaluated.as_secs_f64(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Colours of the regions where a load cannot be held.
const OVERLOADED: RGBColor = RGBColor(232, 128, 128);
const PRELOAD_FAILS: RGBColor = RGBColor(250, 196, 120);
const BOTH_FAIL: RGBColor = RGBColor(196, 170, 220);

pub use report::gap;
