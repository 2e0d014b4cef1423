//! The `kinegen-bench` command line: its arguments ([`Args`]) and its one entry point
//! ([`main`]), which the `kinegen-bench` binary calls.

use std::path::PathBuf;
use std::time::Duration;

use clap::Parser;

use crate::{counts, Build, Options};

/// Times kinegen's generated code against num-dual, central differences and hand-written code.
///
/// Sweeps the reference robots R0 and R1 and times the actuator-ratings functions and preload
/// solvers (about eight seconds), and prints ns per evaluation, ratios to the generated code,
/// the generator's operation counts, and the solvers' accuracy. Run it with
/// `cargo run --release -p kinegen-bench`: a debug build's numbers mean little.
#[derive(Parser, Debug, Clone, PartialEq, Eq)]
#[command(name = "kinegen-bench", version)]
pub struct Args {
    /// Print the report as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Tiny samples: a smoke run whose numbers are noisy.
    #[arg(long)]
    pub quick: bool,
    /// Samples per case; the median is reported [default: 51, 3 with --quick].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..=100_000))]
    pub samples: Option<u64>,
    /// The target duration of one sample, in ms [default: 2, 0.2 with --quick].
    #[arg(long, value_name = "MS", value_parser = clap::value_parser!(u64).range(1..=60_000))]
    pub sample_ms: Option<u64>,
    /// Print R0's generated code instead of timing anything.
    #[arg(long, conflicts_with_all = ["json", "quick", "samples", "sample_ms", "source_r1"])]
    pub source: bool,
    /// Print R1's generated code instead of timing anything.
    #[arg(long, conflicts_with_all = ["json", "quick", "samples", "sample_ms"])]
    pub source_r1: bool,
    /// Instead of timing anything, compare the kinegen cells of these JSON reports (`--json`
    /// output of one build) with those of the reports given to `--against` (another build):
    /// each cell the fastest of its reports' medians. `bench/native.sh` runs it.
    #[arg(
        long,
        num_args = 1..,
        value_name = "REPORT",
        requires = "against",
        conflicts_with_all = ["json", "quick", "samples", "sample_ms", "source", "source_r1"]
    )]
    pub compare: Vec<PathBuf>,
    /// The second build's JSON reports for `--compare`.
    #[arg(long, num_args = 1.., value_name = "REPORT", requires = "compare")]
    pub against: Vec<PathBuf>,
}

impl Args {
    /// The timing options: [`Options::default`] (or [`Options::quick`] with `--quick`), then
    /// `--samples` and `--sample-ms` over it.
    pub fn options(&self) -> Options {
        let mut options = if self.quick { Options::quick() } else { Options::default() };
        if let Some(n) = self.samples {
            options.samples = usize::try_from(n).unwrap_or(usize::MAX);
        }
        if let Some(ms) = self.sample_ms {
            options.sample_time = Duration::from_millis(ms);
        }
        options
    }
}

/// Runs `kinegen-bench` with `args`: prints the report (a table, or JSON with `--json`), or with
/// `--source` (`--source-r1`) R0's (R1's) generated code, or with `--compare` two builds' cells.
/// A debug build warns on stderr that its numbers mean little.
///
/// # Errors
/// A `--compare` or `--against` file that cannot be read or is not JSON.
pub fn main(args: &Args) -> Result<(), String> {
    if !args.compare.is_empty() {
        let read = |paths: &[PathBuf]| -> Result<Vec<serde_json::Value>, String> {
            paths
                .iter()
                .map(|p| {
                    let text = std::fs::read_to_string(p)
                        .map_err(|e| format!("cannot read {}: {e}", p.display()))?;
                    serde_json::from_str(&text)
                        .map_err(|e| format!("{} is not a JSON report: {e}", p.display()))
                })
                .collect()
        };
        print!("{}", crate::compare::compare(&read(&args.compare)?, &read(&args.against)?));
        return Ok(());
    }
    if args.source {
        print!("{}", counts::generated_source());
        return Ok(());
    }
    if args.source_r1 {
        print!("{}", counts::r1_generated_source());
        return Ok(());
    }
    if Build::current().profile == "debug" {
        eprintln!("warning: a debug build; run with `--release` for meaningful numbers");
    }
    let report = crate::run(&args.options());
    if args.json {
        println!("{}", report.to_json());
    } else {
        print!("{report}");
    }
    Ok(())
}
