//! Calibrating a mis-built R0 (docs/model.md §13): the robot as built has its bases and link
//! lengths up to 1 mm off the drawing and encoder zero offsets up to 0.5°. A pose sensor measures
//! the end-effector at 30 poses (0.01 mm noise) while the encoders read the angles (1e-4 rad
//! noise). `kinegen::calibrate::fit` identifies the geometry and offsets from the drawing; the
//! pose error of forward kinematics over the workspace shows what that buys.
//!
//! Run with `cargo run --release -p calibration`; `-- --write DIR` also writes the drawing as
//! `DIR/r0.toml` and the samples as `DIR/samples.csv` (x, y in mm, readings in rad), the input
//! of `kinegen calibrate DIR/r0.toml DIR/samples.csv`.

use calibration::{Arm, Random, CENTROID};
use kinegen::calibrate::{fit, Options, Sample, Unknown};
use kinegen::forward;
use kinegen::nalgebra::{SVector, Vector2};
use kinegen::{ParallelRobot, Parameterized};

fn main() {
    let mut rng = Random(0x5eed_2026);
    let nominal = Arm::nominal();
    let mut built = nominal;
    built.set_parameters(&nominal.parameters().map(|p| p + rng.range(-1.0, 1.0)));
    let offsets = SVector::<f64, 3>::from_fn(|_, _| rng.range(-0.5, 0.5).to_radians());

    // 30 poses within 80 mm of the centroid; the sensor and the encoders both add noise.
    let samples: Vec<Sample<3, 2>> = (0..30)
        .map(|_| {
            let (r, t) = (80.0 * rng.unit().sqrt(), std::f64::consts::TAU * rng.unit());
            let x = Vector2::new(CENTROID[0] + r * t.cos(), CENTROID[1] + r * t.sin());
            let theta = built.inverse_kinematics(&x) - offsets;
            Sample {
                pose: x + Vector2::new(0.01 * rng.normal(), 0.01 * rng.normal()),
                angles: theta + SVector::from_fn(|_, _| 1e-4 * rng.normal()),
            }
        })
        .collect();

    if let Some(dir) = write_dir() {
        if let Err(e) = write(&dir, &nominal, &samples) {
            eprintln!("cannot write {}: {e}", dir.display());
            std::process::exit(1);
        }
        println!("wrote {0}/r0.toml and {0}/samples.csv", dir.display());
    }

    let mut model = nominal;
    let c = match fit(&mut model, &samples, &Options::default()) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("calibration failed: {e}");
            std::process::exit(1);
        }
    };
    println!(
        "{} samples, rank {} of {} unknowns, {} iterations",
        samples.len(),
        c.rank,
        c.unknowns.len(),
        c.iterations
    );
    println!(
        "{:<16} {:>12} {:>12} {:>12} {:>10} {:>8}",
        "parameter", "nominal", "true", "fitted", "σ", "|err|/σ"
    );
    let names = Arm::parameter_names();
    for (k, u) in c.unknowns.iter().enumerate() {
        let sd = c.standard_deviations().map_or(f64::NAN, |s| s[k]);
        let (name, nom, truth, fitted, unit) = match *u {
            Unknown::Parameter { index, .. } => (
                names[index].to_string(),
                nominal.parameters()[index],
                built.parameters()[index],
                model.parameters()[index],
                1.0,
            ),
            Unknown::Offset(i) => (
                format!("offset A{} (°)", i + 1),
                0.0,
                offsets[i],
                c.offsets[i],
                180.0 / std::f64::consts::PI,
            ),
        };
        println!(
            "{name:<16} {:>12.4} {:>12.4} {:>12.4} {:>10.2e} {:>8.2}",
            nom * unit,
            truth * unit,
            fitted * unit,
            sd * unit,
            (fitted - truth).abs() / sd
        );
    }
    println!(
        "rms residual: {:.2e} rad before, {:.2e} rad after (encoder noise 1e-4 rad)",
        c.rms_before, c.rms
    );

    // Forward kinematics from the encoders of the built robot, over a grid of the workspace.
    let (mut before, mut after) = (Errors::default(), Errors::default());
    for i in -6..=6 {
        for j in -6..=6 {
            let x =
                Vector2::new(CENTROID[0] + 12.0 * f64::from(i), CENTROID[1] + 12.0 * f64::from(j));
            let reading = built.inverse_kinematics(&x) - offsets;
            let pose_of = |robot: &Arm, o: &SVector<f64, 3>| {
                forward::solve(robot, &(reading + o), &Vector2::from(CENTROID))
                    .map(|s| (s.pose - x).norm())
            };
            if let (Ok(e0), Ok(e1)) =
                (pose_of(&nominal, &SVector::zeros()), pose_of(&model, &c.offsets))
            {
                before.add(e0);
                after.add(e1);
            }
        }
    }
    println!("pose error over a 144 mm square grid about the centroid ({} poses):", before.count);
    println!("{:<24} {:>10} {:>10}", "", "mean (mm)", "max (mm)");
    println!("{:<24} {:>10.4} {:>10.4}", "nominal model", before.mean(), before.max);
    println!("{:<24} {:>10.4} {:>10.4}", "calibrated model", after.mean(), after.max);
}

/// Mean and maximum of a set of pose errors.
#[derive(Default)]
struct Errors {
    sum: f64,
    max: f64,
    count: usize,
}

impl Errors {
    fn add(&mut self, e: f64) {
        self.sum += e;
        self.max = self.max.max(e);
        self.count += 1;
    }

    fn mean(&self) -> f64 {
        self.sum / self.count as f64
    }
}

/// The directory after `--write`, if given.
fn write_dir() -> Option<std::path::PathBuf> {
    let args: Vec<String> = std::env::args().collect();
    args.iter().position(|a| a == "--write").and_then(|i| args.get(i + 1)).map(Into::into)
}

/// The drawing as a TOML description and the samples as CSV.
fn write(dir: &std::path::Path, nominal: &Arm, samples: &[Sample<3, 2>]) -> std::io::Result<()> {
    use std::fmt::Write as _;
    std::fs::create_dir_all(dir)?;
    let mut toml = String::from("# R0 as drawn\nname = \"R0\"\n");
    for i in 0..3 {
        let _ = write!(
            toml,
            "\n[[chain]]\nbase = [{:?}, {:?}]\nproximal = {:?}\ndistal = {:?}\nelbow = \"left\"\n",
            nominal.base[i][0], nominal.base[i][1], nominal.a[i], nominal.b[i]
        );
    }
    std::fs::write(dir.join("r0.toml"), toml)?;
    let mut csv = String::from("x_mm,y_mm,theta1_rad,theta2_rad,theta3_rad\n");
    for s in samples {
        let _ = writeln!(
            csv,
            "{:?},{:?},{:?},{:?},{:?}",
            s.pose.x, s.pose.y, s.angles[0], s.angles[1], s.angles[2]
        );
    }
    std::fs::write(dir.join("samples.csv"), csv)
}
