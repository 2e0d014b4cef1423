//! `kinegen generate ROBOT.toml [--check FILE] [--stats]`: the code `build.rs` would generate.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use kinegen_codegen::build::Builder;

/// Arguments of `kinegen generate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The robot description (TOML).
    robot: PathBuf,
    /// Instead of printing the code, fail (exit status 1) when FILE differs from it: a drift
    /// check for a committed copy.
    #[arg(long, value_name = "FILE")]
    check: Option<PathBuf>,
    /// Print the operation counts of each generated function instead of the code.
    #[arg(long)]
    stats: bool,
}

/// Runs `kinegen generate`.
///
/// # Errors
/// A description error (with file, line and column), an unreadable file, or a stale `--check`.
pub fn run(args: &Args) -> Result<()> {
    let mut builder = Builder::new();
    builder.emit_rerun_if_changed(false);
    if args.stats {
        let stats = builder.stats(&args.robot)?;
        crate::say!(
            "{} ({} chains, task {}): operations per call\n",
            stats.name,
            stats.chains,
            stats.task
        );
        crate::say!(
            "{:<22} {:>5} {:>5} {:>5} {:>5} {:>5} {:>6} {:>6}\n",
            "function",
            "add",
            "mul",
            "div",
            "neg",
            "sqrt",
            "trans",
            "total"
        );
        for m in &stats.methods {
            let c = m.counts;
            crate::say!(
                "{:<22} {:>5} {:>5} {:>5} {:>5} {:>5} {:>6} {:>6}\n",
                m.name,
                c.add,
                c.mul,
                c.div,
                c.neg,
                c.sqrt,
                c.transcendental,
                c.total()
            );
        }
        return Ok(());
    }
    let code = builder.generate_to_string(&args.robot)?;
    match &args.check {
        None => crate::say!("{code}"),
        Some(file) => {
            let old = std::fs::read_to_string(file)
                .with_context(|| format!("cannot read {}", file.display()))?;
            if old != code {
                bail!(
                    "{} is stale: it differs from the code generated from {}; regenerate it with \
                     `kinegen generate {} > {}`",
                    file.display(),
                    args.robot.display(),
                    args.robot.display(),
                    file.display()
                );
            }
            crate::say!("{} is up to date with {}\n", file.display(), args.robot.display());
        }
    }
    Ok(())
}
