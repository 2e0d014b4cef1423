//! `kinegen-bench`: the benchmark table (see `kinegen-bench --help` and the crate's README).
//! Run it in release: `cargo run --release -p kinegen-bench -- [--json] [--quick]`.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    match kinegen_bench::cli::main(&kinegen_bench::cli::Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
