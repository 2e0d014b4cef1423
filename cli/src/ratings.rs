//! Actuator ratings and preload on the command line, shared by `kinegen map` and
//! `kinegen paper` (the conventions of docs/model.md §11): the flags' parsers and the load they
//! read. The searches along a path are the paper library's ([`kinegen_paper::ratings`]).

use kinegen::nalgebra::SVector;
use kinegen::ParallelRobot;

pub use kinegen_paper::ratings::limits;

/// `--tau-max`: a finite rating `> 0` (N·mm).
pub fn parse_tau_max(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("the rating must be a finite positive torque in N·mm, got `{s}`")),
    }
}

/// The rating every actuator gets when neither `--tau-max` nor the robot gives one (N·mm).
pub const DEFAULT_TAU_MAX: f64 = 300.0;

/// The equal rating (N·mm) a command uses on every actuator of `robot`: `given` (`--tau-max`)
/// if any, else the robot's declared ratings, else [`DEFAULT_TAU_MAX`].
///
/// # Errors
/// Declared ratings that differ between chains, which the equal-rating maps and tables cannot
/// draw: the message asks for `--tau-max`.
pub fn resolve<R, const N: usize, const M: usize>(
    robot: &R,
    given: Option<f64>,
    label: &str,
) -> anyhow::Result<f64>
where
    R: ParallelRobot<N, M> + ?Sized,
{
    if let Some(t) = given {
        return Ok(t);
    }
    match robot.ratings() {
        None => Ok(DEFAULT_TAU_MAX),
        Some(r) if r.iter().all(|v| *v == r[0]) => Ok(r[0]),
        Some(r) => anyhow::bail!(
            "{label} declares different ratings ({} N·mm); these results assume one rating on \
             every actuator: give it with --tau-max",
            r.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// `--preload`: a finite magnitude `≥ 0` (N·mm).
pub fn parse_preload(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("the preload must be a finite torque >= 0 in N·mm, got `{s}`")),
    }
}

/// A load given as `FX,FY` (N) or, for a pose robot, `FX,FY,MZ` (N, N, N·mm about `C`).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Load {
    /// `F_x` (N).
    pub fx: f64,
    /// `F_y` (N).
    pub fy: f64,
    /// `M_z` (N·mm about `C`), if given.
    pub mz: Option<f64>,
}

impl Load {
    /// The load as the task's wrench: `F`, or `(F_x, F_y, M_z)` with `M_z = 0` unless given.
    pub fn wrench<const M: usize>(&self) -> SVector<f64, M> {
        SVector::from_fn(|i, _| [self.fx, self.fy, self.mz.unwrap_or(0.0)][i])
    }
}

impl std::fmt::Display for Load {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "F = ({}, {}) N", number(self.fx), number(self.fy))?;
        if let Some(mz) = self.mz {
            write!(f, ", M_z = {} N·mm", number(mz))?;
        }
        Ok(())
    }
}

/// `v` as typed for ordinary magnitudes, in scientific notation for very large or small ones.
fn number(v: f64) -> String {
    if v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// `--load`: two or three finite numbers separated by commas.
pub fn parse_load(s: &str) -> Result<Load, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if !(2..=3).contains(&parts.len()) {
        return Err(format!(
            "the load is FX,FY in N (a pose robot also takes FX,FY,MZ, MZ in N·mm), got `{s}`"
        ));
    }
    let mut v = [0.0; 3];
    for (slot, p) in v.iter_mut().zip(&parts) {
        *slot = match p.parse::<f64>() {
            Ok(x) if x.is_finite() => x,
            _ => return Err(format!("`{p}` in the load `{s}` is not a finite number")),
        };
    }
    Ok(Load { fx: v[0], fy: v[1], mz: (parts.len() == 3).then_some(v[2]) })
}
