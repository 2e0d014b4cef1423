//! The readings table of `kinegen paper`: the peak of `m(x) = max_i |τ_i|` (N·mm) on both paths
//! for each reading of the paper's geometric method (Sec. 3.2; docs/model.md §5), beside
//! minimum norm, the weighted method and the exact min-max.

use std::fmt::Write as _;

use anyhow::{ensure, Context, Result};
use kinegen::distribution::kernel::{geometric_reading, max_abs, GeometricReading};
use kinegen::distribution::BALANCE_TOLERANCE;
use kinegen::nalgebra::{Matrix3x2, Vector2, Vector3};
use kinegen::ParallelRobot;

use super::{PathDef, Solved};
use crate::robots::Reference;

/// What the geometric method needs at one pose of R0.
pub struct Inputs {
    /// The Jacobian `J` (1/mm).
    pub j: Matrix3x2<f64>,
    /// The signed deviation angles `φ_i` (rad).
    pub phi: Vector3<f64>,
    /// The proximal directions `u_i = (B_i − A_i)/a_i` (unit).
    pub u: [Vector2<f64>; 3],
    /// The proximal lengths `a_i` (mm).
    pub a: Vector3<f64>,
}

/// The geometric method's inputs at the end-effector position `x` (mm) of R0.
///
/// # Errors
/// A pose outside the workspace or at a singularity.
pub fn inputs(x: &Vector2<f64>) -> Result<Inputs> {
    let j = Reference.try_jacobian(x).with_context(|| format!("Jacobian at {x:?} mm"))?;
    let phi = Reference.deviation_angles(x);
    let b = Reference.passive_joints(x);
    let chains = Reference.chains();
    let u = std::array::from_fn(|i| (b[i] - Vector2::from(chains[i].base)) / chains[i].proximal);
    let a = Vector3::from_fn(|i, _| chains[i].proximal);
    Ok(Inputs { j, phi, u, a })
}

/// The torques (N·mm) of `reading` for the load `f` (N) at `x` (mm), checked finite and
/// balanced to [`BALANCE_TOLERANCE`].
///
/// # Errors
/// A bad pose, or torques that are not finite or do not balance the load.
pub fn torques(
    x: &Vector2<f64>,
    f: &Vector2<f64>,
    reading: GeometricReading,
) -> Result<Vector3<f64>> {
    let p = inputs(x)?;
    let tau = geometric_reading(&p.j, f, &p.phi, &p.u, &p.a, reading);
    let residual = (p.j.transpose() * tau - f).norm();
    ensure!(
        tau.iter().all(|t| t.is_finite()) && residual <= BALANCE_TOLERANCE * f.norm(),
        "reading {} at {x:?} mm: τ = {tau:?}, residual {residual:e} N",
        reading.name()
    );
    Ok(tau)
}

/// The peak of `m(x)` (N·mm) of every reading along `path`, in [`GeometricReading::ALL`] order.
///
/// # Errors
/// The first sample a reading fails on.
pub fn peaks(path: &PathDef) -> Result<[f64; 4]> {
    let mut peak = [0.0; 4];
    for (s, sample) in path.samples.iter().enumerate() {
        for (slot, reading) in peak.iter_mut().zip(GeometricReading::ALL) {
            let tau = torques(&sample.x, &sample.f, reading)
                .with_context(|| format!("{} sample {s}", path.key))?;
            *slot = f64::max(*slot, max_abs(&tau));
        }
    }
    Ok(peak)
}

/// The readings table: one row per method or reading, the peak of `m(x)` per path (N·mm).
pub fn table(paths: &[PathDef], solved: &[Solved], readings: &[[f64; 4]]) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "Readings of the geometric method (paper Sec. 3.2, docs/model.md §5): peak m(x) in N·mm"
    );
    let _ = write!(t, "{:<28}", "method");
    for p in paths {
        let _ = write!(t, " {:>9}", p.key);
    }
    let _ = writeln!(t);
    let _ = writeln!(t, "{}", "-".repeat(28 + 10 * paths.len()));
    let summaries: Vec<[f64; 4]> = solved.iter().map(|s| s.summary().0).collect();
    let mut row = |label: &str, value: &dyn Fn(usize) -> f64| {
        let _ = write!(t, "{label:<28}");
        for k in 0..paths.len() {
            let _ = write!(t, " {:>9.2}", value(k));
        }
        let _ = writeln!(t);
    };
    row("min-norm", &|k| summaries[k][0]);
    row("weighted", &|k| summaries[k][1]);
    for (r, reading) in GeometricReading::ALL.iter().enumerate() {
        let label = match reading {
            GeometricReading::A => "geometric A (default)".to_string(),
            other => format!("geometric {}", other.name()),
        };
        row(&label, &|k| readings[k][r]);
    }
    row("min-max", &|k| summaries[k][3]);
    t
}
