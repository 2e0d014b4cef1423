//! `kinegen`: the command-line front end of kinegen.
//!
//! - `kinegen paper` reproduces the paper's Table I and Figs. 5–6 on the reference robot R0
//!   (docs/model.md §6) with the four torque-distribution methods, and writes a CSV and SVG
//!   figures; `--tau-max` adds the same paths under actuator ratings (docs/model.md §11).
//!   `--robot ROBOT.toml` runs the two paths, scaled to that robot's workspace, on a robot of the
//!   user's own.
//! - `kinegen map [ROBOT.toml]` maps a robot's workspace (R0 by default): reachability, cond(J),
//!   min |r_i| and the worst-case min-max torque over load directions, as SVG heatmaps and a
//!   CSV; with actuator ratings also the exact wrench-capability inradius and where a load, with
//!   or without a preload, can be held.
//! - `kinegen forward --robot r1 --theta a,b,c` lists every assembly mode of a reference robot at
//!   the measured actuator angles (docs/model.md §10), `--figure PATH.svg` draws them.
//! - `kinegen calibrate ROBOT.toml SAMPLES.csv` fits the robot's geometry and encoder offsets to
//!   measured poses (docs/model.md §13) and writes the fitted description.
//! - `kinegen generate ROBOT.toml` prints the code `build.rs` would generate (`--check FILE`
//!   fails on a stale copy, `--stats` prints operation counts).
//!
//! A robot from a TOML file is evaluated without compiling it: the generator's straight-line
//! programs run as tapes (the `kinegen-interp` crate), with the same values as the generated code.
//!
//! Every command computes everything first and writes its files last, each through a temporary
//! file; any failure is printed once, with the path involved, and exits with status 1. Output to
//! a pipe that closes early (`| head`) ends the command quietly.
//!
//! The benchmarks of the generated code against num-dual, central differences and hand-written
//! code are not part of this binary (they would ship num-dual and serde_json to every user);
//! run them with `cargo run --release -p kinegen-bench` (see `--help`).

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod calibrate;
mod forward;
mod generate;
mod heatmap;
mod map;
mod output;
mod paper;
mod plot;
mod ratings;
mod robots;

/// Closed-form kinematics and torque distribution for planar RRR parallel robots.
#[derive(Parser, Debug)]
#[command(name = "kinegen", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// One variant and one match arm per subcommand.
#[derive(Subcommand, Debug)]
enum Command {
    /// Reproduce the paper's Table I and Figs. 5-6 on R0, or its two paths on another robot.
    Paper(paper::Args),
    /// Map a robot's workspace: reachability, cond(J), min |r_i|, worst-case torque, capability.
    Map(map::Args),
    /// List (and draw) every assembly mode of a reference robot at measured actuator angles.
    Forward(forward::Args),
    /// Print the code generated from a TOML robot description (or check or count it).
    Generate(generate::Args),
    /// Fit a TOML robot's geometry and encoder offsets to measured poses.
    Calibrate(calibrate::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Paper(args) => paper::run(args),
        Command::Map(args) => map::run(args),
        Command::Generate(args) => generate::run(args),
        Command::Forward(args) => forward::run(args),
        Command::Calibrate(args) => calibrate::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of a pipe has all it wanted (`kinegen generate robot.toml | head -1`).
        Err(e) if output::is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", output::message(&e));
            ExitCode::FAILURE
        }
    }
}
