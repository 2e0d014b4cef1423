//! Actuator ratings and preload on the command line, shared by `kinegen map` and
//! `kinegen paper` (the conventions of docs/model.md §11): the flags' parsers, and the two
//! searches the library does not offer as one call: the largest preload and the largest load
//! scale that [`preloaded`] still accepts.

use kinegen::distribution::__at_jacobian::preload as preloaded;
use kinegen::distribution::{DistributionError, Limits};
use kinegen::nalgebra::{Const, SMatrix, SVector};
use kinegen::task::TaskDim;
use kinegen::ParallelRobot;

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

/// A sign pattern as `(+, −, +)`.
pub fn signs_label<const N: usize>(s: &SVector<f64, N>) -> String {
    let signs: Vec<&str> = s.iter().map(|v| if *v < 0.0 { "−" } else { "+" }).collect();
    format!("({})", signs.join(", "))
}

/// Ratings `tau_max` on every actuator with the preload `s_i τ_i ≥ p`.
pub fn limits<const N: usize>(tau_max: f64, signs: SVector<f64, N>, p: f64) -> Limits<N> {
    Limits::new(SVector::repeat(tau_max)).with_preload(signs, SVector::repeat(p))
}

/// The largest preload `P` (N·mm, the same on every actuator, signs `signs`) for which
/// [`preloaded`] balances `w` within the ratings `tau_max`, or `None` if not even the signs
/// alone (`P = 0`) can be kept.
///
/// `P ≤ τmax` always; one call at `P = τmax` answers it: either it succeeds, or its
/// [`DistributionError::Infeasible`] carries `preload_scale`, the largest feasible fraction of
/// the preload asked for. The answer is confirmed by a second call at that preload.
pub fn max_preload<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    w: &SVector<f64, M>,
    tau_max: f64,
    signs: SVector<f64, N>,
) -> Option<f64>
where
    Const<M>: TaskDim,
{
    let p = match preloaded(j, w, &limits(tau_max, signs, tau_max)) {
        Ok(_) => tau_max,
        Err(DistributionError::Infeasible { preload_scale, .. }) => preload_scale * tau_max,
        Err(_) => return None,
    };
    preloaded(j, w, &limits(tau_max, signs, p)).is_ok().then_some(p)
}

/// The largest `α ≥ 0` for which [`preloaded`] balances `α w` within `limits` (by bisection to
/// a relative `1e-12`), or `None` if not even `α = 0` (the preload alone) is admissible.
///
/// The admissible `(α, τ)` form a convex set, so the admissible `α` are an interval; the
/// ratings alone cap it at the load margin `1/u*` of the rated min-max torques.
pub fn max_load_scale<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    w: &SVector<f64, M>,
    limits: &Limits<N>,
) -> Option<f64>
where
    Const<M>: TaskDim,
{
    let ok = |a: f64| preloaded(j, &(w * a), limits).is_ok();
    if !ok(0.0) {
        return None;
    }
    let margin = kinegen::distribution::kernel::rated_min_max(j, w, &limits.tau_max).margin();
    if !margin.is_finite() {
        return Some(f64::INFINITY);
    }
    let (mut lo, mut hi) = (0.0, margin * (1.0 + 1e-9));
    if ok(hi) {
        return Some(hi);
    }
    while hi - lo > 1e-12 * hi {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}
