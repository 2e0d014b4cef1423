//! `kinegen-bench`: the benchmark table (see `kinegen-bench --help` and the crate's README).
//! Run it in release: `cargo run --release -p kinegen-bench -- [--json] [--quick]`.

use clap::Parser;

fn main() {
    kinegen_bench::cli::main(&kinegen_bench::cli::Args::parse());
}
