//! `kinegen calibrate ROBOT.toml SAMPLES.csv`: identifies a robot's geometry and encoder offsets
//! from measured poses (docs/model.md §13), prints nominal against fitted values with their
//! standard deviations, and writes the fitted description.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use kinegen::calibrate::{fit_model, Calibration, Options, Sample, Unknown};
use kinegen::nalgebra::SVector;
use kinegen_interp::{GeometryModel, TomlModel};

use crate::output::{self, File};

/// Arguments of `kinegen calibrate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The nominal robot description (TOML, every geometric value a number).
    robot: PathBuf,
    /// The measurements: one line per sample, the pose in the robot's base frame (x, y in mm;
    /// and γ for a pose robot) then one encoder reading per chain, comma-separated. Lines that
    /// do not start with a number (a header, `#` comments) are skipped.
    samples: PathBuf,
    /// Angles (the readings and γ) are in degrees instead of radians.
    #[arg(long)]
    degrees: bool,
    /// Hold these parameters at their nominal values: names as printed (`"chain 1 base x"`),
    /// separated by commas.
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    fix: Vec<String>,
    /// Take the encoder offsets as zero instead of fitting them.
    #[arg(long)]
    no_offsets: bool,
    /// Where to write the fitted description [default: ROBOT's name with `.fitted.toml`, beside it].
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
}

/// Runs `kinegen calibrate`.
///
/// # Errors
/// An unreadable or invalid description or sample file, or a fit that fails (too few samples,
/// an unreachable sample, no convergence).
pub fn run(args: &Args) -> Result<()> {
    let source = std::fs::read_to_string(&args.robot)
        .with_context(|| format!("cannot read {}", args.robot.display()))?;
    let model = GeometryModel::from_toml(&source, &args.robot)?;
    let text = std::fs::read_to_string(&args.samples)
        .with_context(|| format!("cannot read {}", args.samples.display()))?;
    let rows = read_samples(
        &text,
        &args.samples,
        model.chains() + model.dimension(),
        args.degrees,
        model.dimension(),
    )?;
    let mut fixed = Vec::new();
    for name in &args.fix {
        let name = name.trim();
        match model.names().iter().position(|n| n == name) {
            Some(j) => fixed.push(j),
            None => bail!(
                "--fix: no parameter `{name}`; the parameters are {}",
                model.names().iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
            ),
        }
    }
    let options = Options { fixed, fit_offsets: !args.no_offsets, ..Options::default() };
    let report = dispatch(&model, &rows, &options)?;
    crate::say!("{}", report.table);
    let out = args.output.clone().unwrap_or_else(|| fitted_path(&args.robot));
    let dir = out.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let name = out.file_name().context("--output names no file")?.to_string_lossy().into_owned();
    let written = output::write_all(dir, &[File::text(name, model.with_values(&report.fitted))])?;
    for path in written {
        crate::say!("wrote {}\n", path.display());
    }
    Ok(())
}

/// `robot.toml` → `robot.fitted.toml` in the same directory.
fn fitted_path(robot: &Path) -> PathBuf {
    let stem =
        robot.file_stem().map_or_else(|| "robot".into(), |s| s.to_string_lossy().into_owned());
    robot.with_file_name(format!("{stem}.fitted.toml"))
}

/// The numeric rows of a sample file, `width` numbers each (angles converted to radians).
fn read_samples(
    text: &str,
    path: &Path,
    width: usize,
    degrees: bool,
    dimension: usize,
) -> Result<Vec<Vec<f64>>> {
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim();
        let first = line.chars().next();
        if !first.is_some_and(|c| c.is_ascii_digit() || matches!(c, '-' | '+' | '.')) {
            continue;
        }
        let values: Vec<f64> = line
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .with_context(|| format!("{}:{}: not a list of numbers", path.display(), n + 1))?;
        if values.len() != width {
            bail!(
                "{}:{}: {} values, expected {width} (the pose, {dimension} values, then one reading per chain)",
                path.display(),
                n + 1,
                values.len()
            );
        }
        let mut values = values;
        if degrees {
            for v in values.iter_mut().skip(2) {
                *v = v.to_radians();
            }
        }
        rows.push(values);
    }
    if rows.is_empty() {
        bail!("{}: no samples", path.display());
    }
    Ok(rows)
}

/// What the fit printed and found.
struct Report {
    table: String,
    fitted: Vec<f64>,
}

/// Runs the fit with the sizes of `model` as constants.
fn dispatch(model: &GeometryModel, rows: &[Vec<f64>], options: &Options) -> Result<Report> {
    kinegen_interp::with_sizes!(model.name(), (model.chains(), model.dimension()), |N, M| {
        calibrate::<N, M>(model, rows, options)
    })
}

fn calibrate<const N: usize, const M: usize>(
    model: &GeometryModel,
    rows: &[Vec<f64>],
    options: &Options,
) -> Result<Report> {
    let samples: Vec<Sample<N, M>> = rows
        .iter()
        .map(|r| Sample {
            pose: SVector::from_column_slice(&r[..M]),
            angles: SVector::from_column_slice(&r[M..]),
        })
        .collect();
    let mut toml = TomlModel::<N, M>::new(model).expect("dispatched on the model's sizes");
    let c = fit_model(&mut toml, &samples, options)?;
    Ok(Report { table: table(model, &c, samples.len()), fitted: c.parameters.as_slice().to_vec() })
}

/// The printed result: one row per parameter and offset, then the residuals.
fn table<const N: usize>(model: &GeometryModel, c: &Calibration<N>, samples: usize) -> String {
    let mut t = String::new();
    let sd = |u: &Unknown| c.standard_deviation(u);
    let _ = writeln!(
        t,
        "{} samples, {} unknowns, rank {}, {} iterations",
        samples,
        c.unknowns.len(),
        c.rank,
        c.iterations
    );
    let _ = writeln!(
        t,
        "{:<20} {:>14} {:>14} {:>11} {:>10}",
        "parameter", "nominal (mm)", "fitted (mm)", "change", "σ (mm)"
    );
    for (j, name) in model.names().iter().enumerate() {
        let nominal = model.nominal()[j];
        let fitted = c.parameters[j];
        let u = c
            .unknowns
            .iter()
            .find(|u| matches!(u, Unknown::Parameter { index, .. } if *index == j));
        let sigma = match u {
            None => "fixed".to_string(),
            Some(u) => sd(u).map_or("—".into(), |s| format!("{s:.2e}")),
        };
        let _ = writeln!(
            t,
            "{name:<20} {nominal:>14.6} {fitted:>14.6} {:>+11.6} {sigma:>10}",
            fitted - nominal
        );
    }
    if c.unknowns.iter().any(|u| matches!(u, Unknown::Offset(_))) {
        let _ = writeln!(
            t,
            "{:<20} {:>14} {:>14} {:>11} {:>10}",
            "encoder offset", "", "fitted (°)", "", "σ (°)"
        );
        for i in 0..N {
            let sigma =
                sd(&Unknown::Offset(i)).map_or("—".into(), |s| format!("{:.2e}", s.to_degrees()));
            let _ = writeln!(
                t,
                "{:<20} {:>14} {:>14.6} {:>11} {sigma:>10}",
                format!("A{}", i + 1),
                "",
                c.offsets[i].to_degrees(),
                ""
            );
        }
    }
    let _ = writeln!(
        t,
        "rms residual: {:.3e} rad before, {:.3e} rad after ({:.4}° → {:.4}°)",
        c.rms_before,
        c.rms,
        c.rms_before.to_degrees(),
        c.rms.to_degrees()
    );
    if !c.unidentifiable.is_empty() {
        let _ = writeln!(t, "not identifiable from these samples (left at their nominal values):");
        for d in &c.unidentifiable {
            let _ = writeln!(t, "  {d}");
        }
    }
    t
}
