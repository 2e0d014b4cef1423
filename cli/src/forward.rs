//! `kinegen forward`: every assembly mode of a reference robot at given actuator angles
//! (docs/model.md §10), printed, and with `--figure` drawn over the base.
//!
//! The angles are the measured `θ` (one per chain, in rad, or in degrees with `--degrees`); the
//! elbows `B_i(θ_i)` follow, and every pose that closes all the loops is listed with its elbows
//! and whether they are the declared ones ([`assembly_modes`]).

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use kinegen::forward::{assembly_modes, AssemblyMode};
use kinegen::nalgebra::{Const, SVector, Vector2};
use kinegen::task::TaskDim;
use kinegen::{Elbow, ParallelRobot};
use plotters::prelude::*;

use crate::output::{self, File};
use crate::plot::{self, draw_base, draw_error, PALETTE};
use crate::robots::RobotName;
use crate::robots::{Reference, R1, R2};

/// Arguments of `kinegen forward`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The robot.
    #[arg(long, value_enum, default_value_t = RobotName::R0)]
    pub robot: RobotName,
    /// The measured actuator angles, one per chain, comma-separated (rad unless --degrees):
    /// three for R0 and R1, four for R2.
    #[arg(long, required = true, allow_hyphen_values = true, value_parser = parse_angles)]
    pub theta: Angles,
    /// The angles are in degrees.
    #[arg(long)]
    pub degrees: bool,
    /// Also draw every mode's links and platform over the base into this SVG file.
    #[arg(long)]
    pub figure: Option<PathBuf>,
}

/// A comma-separated list of finite angles.
#[derive(Clone, Debug, PartialEq)]
pub struct Angles(pub Vec<f64>);

fn parse_angles(s: &str) -> Result<Angles, String> {
    s.split(',')
        .map(|part| match part.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(format!("`{}` is not a finite angle", part.trim())),
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Angles)
}

/// Runs `kinegen forward`.
///
/// # Errors
/// The wrong number of angles for the robot, a forward-kinematics error (the modes are a
/// continuum there), a failed figure or a file that cannot be written.
pub fn run(args: &Args) -> Result<()> {
    let theta: Vec<f64> = if args.degrees {
        args.theta.0.iter().map(|d| d.to_radians()).collect()
    } else {
        args.theta.0.clone()
    };
    match args.robot {
        RobotName::R0 => run_for(&Reference, "R0", &theta, args),
        RobotName::R1 => run_for(&R1, "R1", &theta, args),
        RobotName::R2 => run_for(&R2, "R2", &theta, args),
    }
}

fn run_for<R, const N: usize, const M: usize>(
    robot: &R,
    name: &str,
    theta: &[f64],
    args: &Args,
) -> Result<()>
where
    R: ParallelRobot<N, M>,
    Const<M>: TaskDim,
{
    if theta.len() != N {
        bail!("{name} has {N} chains: --theta needs {N} angles, got {}", theta.len());
    }
    let theta = SVector::<f64, N>::from_column_slice(theta);
    let modes = assembly_modes(robot, &theta)
        .with_context(|| format!("forward kinematics of {name} failed"))?;
    let figure = match &args.figure {
        Some(path) => Some((path, figure(robot, name, &theta, &modes)?)),
        None => None,
    };
    crate::say!("{}", report(robot, name, &theta, &modes));
    if let Some((path, svg)) = figure {
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let Some(file) = path.file_name() else {
            bail!("--figure {} is not a file name", path.display());
        };
        let written = output::write_all(&dir, &[File::text(file.to_string_lossy(), svg)])?;
        for p in written {
            crate::say!("wrote {}\n", p.display());
        }
    }
    Ok(())
}

/// One letter per elbow: `L`eft or `R`ight.
fn elbow_letters(elbows: &[Elbow]) -> String {
    elbows.iter().map(|e| if *e == Elbow::Left { 'L' } else { 'R' }).collect()
}

/// `(x, y)` in mm and, for the pose task, `γ` in degrees.
fn describe<const M: usize>(x: &SVector<f64, M>) -> String {
    if M == 3 {
        format!("x = {:.6} mm, y = {:.6} mm, γ = {:.6}°", x[0], x[1], x[2].to_degrees())
    } else {
        format!("x = {:.6} mm, y = {:.6} mm", x[0], x[1])
    }
}

/// The printed list of modes.
fn report<R, const N: usize, const M: usize>(
    robot: &R,
    name: &str,
    theta: &SVector<f64, N>,
    modes: &[AssemblyMode<N, M>],
) -> String
where
    R: ParallelRobot<N, M>,
{
    let declared: Vec<Elbow> = robot.chains().iter().map(|c| c.elbow).collect();
    let degrees: Vec<String> = theta.iter().map(|t| format!("{:.6}", t.to_degrees())).collect();
    let mut s = format!(
        "{name} at θ = ({})° (declared elbows {}): {} assembly mode{}\n",
        degrees.join(", "),
        elbow_letters(&declared),
        modes.len(),
        if modes.len() == 1 { "" } else { "s" }
    );
    if modes.is_empty() {
        s += "  no pose closes every loop at these angles\n";
    }
    for (k, m) in modes.iter().enumerate() {
        s += &format!(
            "  mode {}: {}, elbows {}, {}\n",
            k + 1,
            describe(&m.pose),
            elbow_letters(&m.elbows),
            if m.declared { "declared" } else { "not declared" }
        );
    }
    s
}

/// The figure: the base and the proximal links (the same in every mode: `θ` fixes the elbows),
/// then each mode's distal links, platform and reference point in its own colour.
fn figure<R, const N: usize, const M: usize>(
    robot: &R,
    name: &str,
    theta: &SVector<f64, N>,
    modes: &[AssemblyMode<N, M>],
) -> Result<String>
where
    R: ParallelRobot<N, M>,
{
    let chains = robot.chains();
    let elbows: Vec<Vector2<f64>> = chains
        .iter()
        .zip(theta.iter())
        .map(|(c, t)| {
            Vector2::new(c.base[0], c.base[1]) + c.proximal * Vector2::new(t.cos(), t.sin())
        })
        .collect();
    let ends: Vec<[Vector2<f64>; N]> =
        modes.iter().map(|m| robot.attachment_points(&m.pose)).collect();
    let all = chains
        .iter()
        .map(|c| (c.base[0], c.base[1]))
        .chain(elbows.iter().map(|b| (b.x, b.y)))
        .chain(ends.iter().flatten().map(|p| (p.x, p.y)))
        .chain(modes.iter().map(|m| (m.pose[0], m.pose[1])));
    let degrees: Vec<String> = theta.iter().map(|t| format!("{:.2}", t.to_degrees())).collect();
    let title = format!(
        "{name}: {} assembly mode{} at θ = ({})°",
        modes.len(),
        if modes.len() == 1 { "" } else { "s" },
        degrees.join(", ")
    );
    plot::robot_chart_at(&title, all, SeriesLabelPosition::UpperRight, |chart| {
        draw_base(chart, &chains)?;
        for (c, b) in chains.iter().zip(&elbows) {
            chart
                .draw_series(LineSeries::new(
                    [(c.base[0], c.base[1]), (b.x, b.y)],
                    BLACK.stroke_width(3),
                ))
                .map_err(draw_error)?;
        }
        for (k, (m, p)) in modes.iter().zip(&ends).enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            for (b, p) in elbows.iter().zip(p) {
                chart
                    .draw_series(LineSeries::new([(b.x, b.y), (p.x, p.y)], color.stroke_width(2)))
                    .map_err(draw_error)?;
            }
            if M == 3 {
                let outline: Vec<(f64, f64)> = p.iter().map(|p| (p.x, p.y)).collect();
                chart
                    .draw_series([Polygon::new(outline.clone(), color.mix(0.25).filled())])
                    .map_err(draw_error)?;
                let mut closed = outline;
                closed.push(closed[0]);
                chart
                    .draw_series(LineSeries::new(closed, color.stroke_width(2)))
                    .map_err(draw_error)?;
            }
            let label = format!(
                "mode {}: {}{}",
                k + 1,
                elbow_letters(&m.elbows),
                if m.declared { " (declared)" } else { "" }
            );
            chart
                .draw_series([Circle::new((m.pose[0], m.pose[1]), 5, color.filled())])
                .map_err(draw_error)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], color.stroke_width(3))
                });
        }
        chart
            .draw_series(elbows.iter().map(|b| Circle::new((b.x, b.y), 4, BLACK.filled())))
            .map_err(draw_error)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_parse() {
        assert_eq!(parse_angles("1, -2.5,3"), Ok(Angles(vec![1.0, -2.5, 3.0])));
        assert!(parse_angles("1,,2").is_err());
        assert!(parse_angles("1,nan").is_err());
    }
}
