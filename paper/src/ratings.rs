//! Actuator ratings and preload along the paper's paths (the conventions of docs/model.md §11):
//! the two searches the runtime does not offer as one call, the largest preload and the largest
//! load scale that [`preloaded`] still accepts, and how a sign pattern is printed. `kinegen map`
//! builds its preload limits with [`limits`] too.

use kinegen::distribution::__at_jacobian::preload as preloaded;
use kinegen::distribution::{DistributionError, Limits};
use kinegen::nalgebra::{Const, SMatrix, SVector};
use kinegen::task::TaskDim;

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
