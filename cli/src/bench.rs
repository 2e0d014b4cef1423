//! `kinegen bench [--json] [--quick]`: the generated code against num-dual, central differences
//! and hand-written nalgebra on R0, side by side in one run (see the `kinegen-bench` crate).

/// Arguments of `kinegen bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print the report as JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Tiny samples: a smoke run whose numbers are noisy.
    #[arg(long)]
    quick: bool,
}

/// Runs `kinegen bench` (about two seconds; build with `--release` for meaningful numbers).
///
/// # Errors
/// None so far; the signature matches the other subcommands.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let options = if args.quick {
        kinegen_bench::Options::quick()
    } else {
        kinegen_bench::Options::default()
    };
    let report = kinegen_bench::run(&options);
    if args.json {
        println!("{}", report.to_json());
    } else {
        print!("{report}");
    }
    Ok(())
}
