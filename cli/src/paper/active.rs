//! The lines of `kinegen paper` that bound and qualify the paper's claims on R0: the min-max
//! ceiling on every method's gain, the error of the paper's stiffness model in its active
//! (torque-dependent) part, and how far the paper's internal torque is from the null space.

use anyhow::{Context, Result};
use kinegen::distribution::kernel::{null_space_projector, null_vector};
use kinegen::nalgebra::{Matrix2, Vector3};
use kinegen::ParallelRobot;

use super::{gain, PathDef, Solved};
use crate::robots::Reference;

/// The gains the paper states for its proposed method (percent): against min-norm on the circle
/// and on the line, against weighted on the circle and on the line.
pub const PAPER_GAINS: [f64; 4] = [14.05, 27.04, 6.85, 2.97];

/// The magnitude of the null-space preload of the active-stiffness line (N·mm).
pub const PRELOAD: f64 = 100.0;

/// The one "ceiling" line: with three chains every force-balanced distribution is
/// `τ_m + t·n`, so the exact min-max is a lower bound on every method's peak and its gains over
/// min-norm and weighted bound what any method can gain on R0.
pub fn ceiling(paths: &[PathDef], solved: &[Solved]) -> String {
    let mut vs_min_norm = Vec::new();
    let mut vs_weighted = Vec::new();
    for s in solved {
        let (peak, _) = s.summary();
        vs_min_norm.push(gain(peak[0], peak[3]));
        vs_weighted.push(gain(peak[1], peak[3]));
    }
    let names = paths.iter().map(|p| p.key).collect::<Vec<_>>().join(" / ");
    let fmt = |v: &[f64]| v.iter().map(|g| format!("{g:.2} %")).collect::<Vec<_>>().join(" / ");
    format!(
        "ceiling ({names}): every balanced distribution is τ_m + t·n, so min-max bounds every \
         method: on R0 at most {} below min-norm and {} below weighted; the paper claims {:.2} % / \
         {:.2} % (corrected line gain 21.28 %) and {:.2} % / {:.2} %\n",
        fmt(&vs_min_norm),
        fmt(&vs_weighted),
        PAPER_GAINS[0],
        PAPER_GAINS[1],
        PAPER_GAINS[2],
        PAPER_GAINS[3]
    )
}

/// `(mean, max)` of a non-empty slice.
fn mean_max(v: &[f64]) -> (f64, f64) {
    (v.iter().sum::<f64>() / v.len() as f64, v.iter().copied().fold(0.0, f64::max))
}

/// Along `path`: the relative error of the active part of `Ks`,
/// `‖(Ks − Jᵀ k J) − (K − Jᵀ k J)‖_F / ‖K − Jᵀ k J‖_F`, per sample, for the torques `tau(s)`
/// (N·mm). Both active parts are evaluated with `k = 0`, where `K` and `Ks` are exactly them.
///
/// # Errors
/// A pose where the stiffness cannot be evaluated.
pub fn active_error(
    path: &PathDef,
    tau: impl Fn(usize) -> Result<Vector3<f64>>,
) -> Result<Vec<f64>> {
    let zero = Vector3::zeros();
    path.samples
        .iter()
        .enumerate()
        .map(|(s, sample)| {
            let t = tau(s)?;
            let context = || format!("active stiffness at {} sample {s}", path.key);
            let exact: Matrix2<f64> =
                Reference.try_stiffness(&sample.x, &t, &zero).with_context(context)?;
            let screw =
                Reference.try_screw_stiffness(&sample.x, &t, &zero).with_context(context)?;
            Ok((screw - exact).norm() / exact.norm())
        })
        .collect()
}

/// Along `path`: the fraction `‖(I − P) τ_l‖ / ‖τ_l‖` of the paper's internal torque
/// `τ_l,i = r_i` (equal forces of 1 N along every distal line) that lies outside the null space
/// of `Jᵀ` (`P` its projector): the part that loads the end-effector, `Jᵀ τ_l = Σ_i s_i`.
///
/// # Errors
/// A pose where `J` cannot be evaluated.
pub fn internal_off_null(path: &PathDef) -> Result<Vec<f64>> {
    path.samples
        .iter()
        .enumerate()
        .map(|(s, sample)| {
            let j = Reference
                .try_jacobian(&sample.x)
                .with_context(|| format!("J at {} sample {s}", path.key))?;
            let tau_l = Reference.moment_arms(&sample.x);
            let p = null_space_projector(&j);
            Ok((tau_l - p * tau_l).norm() / tau_l.norm())
        })
        .collect()
}

/// The active-stiffness and internal-torque lines for the circle (`path`, with `solved` its
/// distribution): min-norm torques for the path's load and the pure null-space preload
/// `τ = n/‖n‖ · 100` N·mm, then the internal torque's part outside the null space.
///
/// # Errors
/// A pose where the stiffness or `J` cannot be evaluated.
pub fn notes(path: &PathDef, solved: &Solved) -> Result<Vec<String>> {
    let loaded = active_error(path, |s| Ok(solved.tau[s][0]))?;
    let preload = active_error(path, |s| {
        let j = Reference.try_jacobian(&path.samples[s].x)?;
        let n = null_vector(&j);
        Ok(n / n.norm() * PRELOAD)
    })?;
    let off = internal_off_null(path)?;
    let (lm, lx) = mean_max(&loaded);
    let (pm, px) = mean_max(&preload);
    let (om, ox) = mean_max(&off);
    let centre_off = {
        let c = crate::robots::centroid();
        let j = Reference.try_jacobian(&c)?;
        let t = Reference.moment_arms(&c);
        (t - null_space_projector(&j) * t).norm() / t.norm()
    };
    Ok(vec![
        format!(
            "active stiffness on the {} (the τ-dependent parts K − Jᵀ diag(k) J and Ks − Jᵀ diag(k) J, \
             independent of k): ‖ΔKs − ΔK‖/‖ΔK‖ mean {:.1} %, max {:.1} % with the min-norm \
             torques; mean {:.1} %, max {:.1} % with the null-space preload τ = n/‖n‖ · {PRELOAD:.0} \
             N·mm. The small total gap above is the passive part Jᵀ diag(k) J, identical in both.",
            path.key,
            100.0 * lm,
            100.0 * lx,
            100.0 * pm,
            100.0 * px
        ),
        format!(
            "internal torque τ_l (τ_l,i = r_i·f, equal forces f along the distal lines, which the \
             paper takes to lie in the null space of Jᵀ): on the {} {:.1} % of it lies outside \
             (mean; max {:.1} %), and {} of it at the centroid, where the distal lines are 120° apart.",
            path.key,
            100.0 * om,
            100.0 * ox,
            // Exactly zero in exact arithmetic there; a rounding-level remainder reads as such.
            if centre_off < 1e-12 { "none".to_string() } else { format!("{centre_off:.1e}") }
        ),
    ])
}
