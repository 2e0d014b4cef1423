//! `kinegen paper`: the command line of the paper's reproduction, which is the library
//! `kinegen-paper`. This module parses the options, picks the robot (R0, R1, R2, or a TOML
//! description whose `(N, M)` [`with_robot!`](crate::with_robot) dispatches on), calls
//! [`kinegen_paper::reproduce`] or [`kinegen_paper::reproduce_on`], prints the table and writes
//! the files.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Result;
use kinegen_paper::{Options, Report};

use crate::output::{self, File};
use crate::ratings;
use crate::robots::{parse_robot, RobotChoice, RobotName, R1, R2};

/// Arguments of `kinegen paper`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The robot: r0 (the paper's table and every figure), or r1, r2 or a TOML description (the
    /// paper's two paths scaled to its workspace: centred on the base centroid c, scaled by the
    /// radius of the largest disk about c every chain reaches relative to R0's, 169.06 mm; a pose
    /// robot at γ = 0 under a pure force).
    #[arg(long, value_name = "r0|r1|r2|FILE", default_value = "r0", value_parser = parse_robot)]
    pub robot: RobotChoice,
    /// Directory for the CSV, the table and the SVG figures (created if missing; a relative
    /// path is taken from the current directory).
    #[arg(long, value_name = "DIR", default_value = "kinegen-out/paper")]
    pub out: PathBuf,
    /// Samples on the circular path (360 is the paper's setting).
    #[arg(long, default_value_t = 360, value_parser = clap::value_parser!(u32).range(3..=1_000_000))]
    pub samples: u32,
    /// Samples per pass of the repeated linear path, end points included.
    #[arg(long, default_value_t = 100, value_parser = clap::value_parser!(u32).range(2..=1_000_000))]
    pub line_samples: u32,
    /// Also run the circle in motion: R0 with moving masses at rest and at lap periods of 4, 2,
    /// 1, 0.5 and 0.25 s, the load of motion added to the paper's (speed.csv, speed_*.svg).
    #[arg(long)]
    pub speed: bool,
    /// Add the rated table: every actuator rated V = τmax (N·mm), per path and method the peak
    /// utilisation max_i |τ_i|/V, the largest load scale carried along the whole path and the
    /// largest torque step between samples, with rated min-max and preloaded rows, and the
    /// numbers at the centroid (rated.csv; conventions: docs/model.md §11). With --robot, every
    /// actuator rated V instead of the robot's declared ratings (which are used by default): the
    /// table adds each method's peak utilisation.
    #[arg(long, value_name = "V", value_parser = ratings::parse_tau_max,
          allow_negative_numbers = true)]
    pub tau_max: Option<f64>,
    /// The preload P (N·mm, every actuator) of the preloaded rows: s_i τ_i ≥ P with the
    /// internal-force signs s (default: 10 % of --tau-max).
    #[arg(long, value_name = "P", requires = "tau_max", value_parser = ratings::parse_preload,
          allow_negative_numbers = true)]
    pub preload: Option<f64>,
    /// The internal-force sign pattern of the preloaded rows (the signs of the torques with
    /// which the actuators push against each other without loading the end point), taken at the
    /// centroid and kept along the paths: 0 (first actuator's torque positive) or 1 (its
    /// opposite). Default: the one whose internal force raises the smallest eigenvalue of the
    /// exact stiffness K at the centroid.
    #[arg(long, value_name = "0|1", requires = "tau_max",
          value_parser = clap::value_parser!(u8).range(0..=1))]
    pub preload_signs: Option<u8>,
    /// Also sample N random robots of R0's family (equilateral base of side 250–600 mm, a_i = b_i
    /// of 100–350 mm per chain, random elbows, path centre within ±40 mm of the base centroid,
    /// cond J ≤ 10 on both paths) and report how often the exact optimum (min-max) reaches the
    /// paper's stated gains over min-norm and weighted on both of its paths.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub search: Option<u32>,
    /// The seed of --search (the same seed gives the same robots and numbers).
    #[arg(long, value_name = "S", default_value_t = 1, requires = "search")]
    pub seed: u64,
}

impl Args {
    /// The library's options from the parsed command line.
    fn options(&self) -> Options {
        Options {
            samples: self.samples as usize,
            line_samples: self.line_samples as usize,
            speed: self.speed,
            tau_max: self.tau_max,
            preload: self.preload,
            preload_signs: self.preload_signs,
            search: self.search,
            seed: self.seed,
        }
    }
}

/// Runs `kinegen paper`.
///
/// # Errors
/// A failed distribution or stiffness evaluation (nothing is written then), a TOML description
/// that cannot be evaluated, or the first file that cannot be written.
pub fn run(args: &Args) -> Result<()> {
    let start = Instant::now();
    let options = args.options();
    let report = match &args.robot {
        RobotChoice::Named(RobotName::R0) => kinegen_paper::reproduce(&options)?,
        RobotChoice::Named(RobotName::R1) => kinegen_paper::reproduce_on(&R1, "R1", &options)?,
        RobotChoice::Named(RobotName::R2) => kinegen_paper::reproduce_on(&R2, "R2", &options)?,
        RobotChoice::File(path) => {
            let robot = kinegen_interp::Description::load(path)?;
            kinegen_interp::with_robot!(&robot, |r| {
                kinegen_paper::reproduce_on(r, robot.name(), &options)
            })?
        }
    };
    let computed = start.elapsed();
    report_and_write(report, &args.out, start, computed)
}

/// Prints the table, writes the files into `out` and says what was written and how long the
/// computing (`computed`) and the whole run (since `start`) took.
fn report_and_write(report: Report, out: &Path, start: Instant, computed: Duration) -> Result<()> {
    crate::say!("{}", report.table);
    let files: Vec<File> =
        report.files.into_iter().map(|f| File { name: f.name, contents: f.contents }).collect();
    let written = output::write_all(out, &files)?;
    crate::say!("\nwrote {} files to {}:\n", written.len(), out.display());
    for p in &written {
        crate::say!("  {}\n", p.display());
    }
    crate::say!(
        "computed in {:.0} ms, done in {:.0} ms\n",
        computed.as_secs_f64() * 1e3,
        start.elapsed().as_secs_f64() * 1e3
    );
    Ok(())
}
