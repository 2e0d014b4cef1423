//! Prints the benchmark table: `kinegen-bench [--json] [--quick] [--samples N] [--sample-ms MS]`,
//! or `kinegen-bench --source` (`--source-r1`) for R0's (R1's) generated code. Run it in release.

use std::process::ExitCode;
use std::time::Duration;

fn main() -> ExitCode {
    let mut options = kinegen_bench::Options::default();
    let mut json = false;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut number = |name: &str| -> Option<u64> {
            let v = args.next().and_then(|v| v.parse().ok());
            if v.is_none() {
                eprintln!("`{name}` takes a whole number");
            }
            v
        };
        match arg.as_str() {
            "--json" => json = true,
            "--quick" => options = kinegen_bench::Options::quick(),
            "--samples" => match number("--samples") {
                Some(n) => options.samples = n as usize,
                None => return ExitCode::FAILURE,
            },
            "--sample-ms" => match number("--sample-ms") {
                Some(n) => options.sample_time = Duration::from_millis(n),
                None => return ExitCode::FAILURE,
            },
            "--source" => {
                print!("{}", kinegen_bench::counts::generated_source());
                return ExitCode::SUCCESS;
            }
            "--source-r1" => {
                print!("{}", kinegen_bench::counts::r1_generated_source());
                return ExitCode::SUCCESS;
            }
            _ => {
                eprintln!(
                    "usage: kinegen-bench [--json] [--quick] [--samples N] [--sample-ms MS] \
                     | --source | --source-r1"
                );
                return ExitCode::FAILURE;
            }
        }
    }
    if cfg!(debug_assertions) {
        eprintln!("warning: a debug build; run with `--release` for meaningful numbers");
    }
    let report = kinegen_bench::run(&options);
    if json {
        println!("{}", report.to_json());
    } else {
        print!("{report}");
    }
    ExitCode::SUCCESS
}
