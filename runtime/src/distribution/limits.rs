//! Ratings and anti-backlash preload (docs/model.md §11): the admissible torques
//! `{τ : Jᵀτ = W, |τ_i| ≤ τmax_i, s_i τ_i ≥ τpre_i}`, the preloaded distribution of least
//! utilisation over them, and the typed diagnosis when the set is empty.
//!
//! Every admissible `τ` is `τ_r + B t`: `τ_r` the rated min-max torques (exact, closed form),
//! `B` an orthonormal basis of the null space of `Jᵀ` (`d = N − M` columns) and `t ∈ ℝᵈ`. So
//! equilibrium holds to rounding whatever `t` is, and each bound is linear in `t`. For `d ≤ 1`
//! (the 3-RRR point robot, the 4-RRR pose robot) the set is an interval of one scalar and
//! everything is closed-form. For `d ≥ 2` it is a linear programme, which [`super::lp`] poses in
//! the torques themselves (the `lp` feature, on by default).

use nalgebra::{Const, SMatrix, SVector};

use super::error::DistributionError;
use super::linear::null_space_projector;
use super::rated::{rated_min_max, utilisation, Rated};
use crate::task::rank_measure;
use crate::task::TaskDim;

/// Ratings and, optionally, an anti-backlash preload for `N` actuators.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Limits<const N: usize> {
    /// `τmax_i`, each actuator's rating (N·mm): `|τ_i| ≤ τmax_i`; finite and `> 0`.
    pub tau_max: SVector<f64, N>,
    /// The preload, if any: `s_i τ_i ≥ τpre_i` for every actuator.
    pub preload: Option<Preload<N>>,
}

/// An anti-backlash preload (Müller's internal preload): each actuator's torque keeps the sign
/// `s_i` with at least the magnitude `τpre_i`, so it never crosses zero and its gears never
/// cross their backlash.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Preload<const N: usize> {
    /// `s_i`, exactly `+1.0` or `−1.0`: the sign each torque keeps. For a one-dimensional null
    /// space [`internal_force_signs`] gives the two patterns the null space can push.
    pub signs: SVector<f64, N>,
    /// `τpre_i ≥ 0` (N·mm): the smallest magnitude each torque keeps. Zeros ask for the signs
    /// alone.
    pub torque: SVector<f64, N>,
}

impl<const N: usize> Limits<N> {
    /// Ratings `tau_max` (N·mm) without preload.
    pub fn new(tau_max: SVector<f64, N>) -> Self {
        Limits { tau_max, preload: None }
    }

    /// The same ratings with the preload `s_i τ_i ≥ τpre_i` (`signs` each `±1`, `torque` in
    /// N·mm, each `≥ 0`).
    pub fn with_preload(self, signs: SVector<f64, N>, torque: SVector<f64, N>) -> Self {
        Limits { preload: Some(Preload { signs, torque }), ..self }
    }

    /// `Ok` if every rating is finite and positive, every sign exactly `±1` and every preload
    /// finite and non-negative.
    ///
    /// # Errors
    /// [`DistributionError::InvalidRating`] or [`DistributionError::InvalidPreload`] naming the
    /// first chain at fault.
    pub fn check(&self) -> Result<(), DistributionError> {
        if let Some(chain) = self.tau_max.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(DistributionError::InvalidRating { chain });
        }
        if let Some(p) = &self.preload {
            let bad = |i: usize| {
                let (s, t) = (p.signs[i], p.torque[i]);
                !(s == 1.0 || s == -1.0) || !(t.is_finite() && t >= 0.0)
            };
            if let Some(chain) = (0..N).find(|&i| bad(i)) {
                return Err(DistributionError::InvalidPreload { chain });
            }
        }
        Ok(())
    }
}

/// Which requirement of [`Limits`] cannot be met, in [`DistributionError::Infeasible`].
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Infeasibility {
    /// No torques balancing the load meet the preload, whatever the ratings: the null space
    /// cannot push every actuator to its sign and magnitude (try the other sign pattern of
    /// [`internal_force_signs`], or a smaller preload).
    Preload,
    /// The load alone exceeds the ratings: even the rated min-max torques, with no preload,
    /// overload an actuator (the load margin is below 1).
    Ratings,
    /// The preload and the ratings can each be met, but not together.
    PreloadAndRatings,
}

impl core::fmt::Display for Infeasibility {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.pad(match self {
            Infeasibility::Preload => {
                "the preload cannot be met by any torques that balance the load"
            }
            Infeasibility::Ratings => "the load exceeds the actuator ratings",
            Infeasibility::PreloadAndRatings => {
                "the preload and the ratings cannot be met together"
            }
        })
    }
}

/// The two internal-force sign patterns `±sign(n)` of the one-dimensional null space `n` of
/// `Jᵀ` (`N = M + 1`: the 3-RRR point robot, the 4-RRR pose robot): the signs an actuator
/// torque takes when the robot pushes against itself without moving the load. A preload
/// with either pattern is achievable for any load if the preload is small against the ratings;
/// the two have opposite effects on the stiffness (the active term `Σ τ_i ∂J_iᵀ/∂x` changes
/// sign), and the wrong one can make `K` indefinite, so the caller picks. The first pattern has
/// `s_0 = +1`. A zero entry of `n` (an actuator the null space cannot reach) gets `+1`.
///
/// `None` unless `N = M + 1` and `J` is finite with a null space of dimension one.
///
/// # Example
/// ```
/// use kinegen::distribution::kernel::internal_force_signs;
/// use kinegen::nalgebra::{Matrix3x2, Vector3};
///
/// let j = Matrix3x2::<f64>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0);
/// let [s, minus_s] = internal_force_signs(&j).unwrap();
/// assert_eq!(s, Vector3::new(1.0, 1.0, -1.0)); // n ∝ (1, 1, −1)
/// assert_eq!(minus_s, -s);
/// ```
pub fn internal_force_signs<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
) -> Option<[SVector<f64, N>; 2]>
where
    Const<M>: TaskDim,
{
    if N != M + 1 || j.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let (basis, d) = null_basis(j);
    if d != 1 {
        return None;
    }
    let n = basis[0];
    let flip = if n[0] < 0.0 { -1.0 } else { 1.0 };
    let s = n.map(|v| if v * flip < 0.0 { -1.0 } else { 1.0 });
    Some([s, -s])
}

/// An orthonormal basis of the null space of `Jᵀ`: the first `d` vectors, `d = N − M` unless
/// `J` is rank-deficient (then fewer). Gram–Schmidt with pivoting on the columns of the
/// null-space projector, which span the null space: each round takes the column with the
/// largest remainder, so the basis is accurate to `ε` (the projector is, from QR).
pub(super) fn null_basis<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
) -> ([SVector<f64, N>; N], usize)
where
    Const<M>: TaskDim,
{
    let mut basis = [SVector::<f64, N>::zeros(); N];
    if N == M {
        return (basis, 0);
    }
    let p: SMatrix<f64, N, N> = null_space_projector(j);
    let mut rest: [SVector<f64, N>; N] = core::array::from_fn(|k| p.column(k).into_owned());
    let mut d = 0;
    while d < N - M {
        let (k, norm) =
            (0..N)
                .map(|k| (k, rest[k].norm()))
                .fold((0, -1.0), |b, (k, n)| if n > b.1 { (k, n) } else { b });
        // The projector's columns have norms up to 1; a remainder at rounding level is no
        // direction.
        if norm.is_nan() || norm <= 1e-8 {
            break;
        }
        let q = rest[k] / norm;
        for r in rest.iter_mut() {
            *r -= q * q.dot(r);
        }
        basis[d] = q;
        d += 1;
    }
    (basis, d)
}

/// One linear bound `a · t ≥ c + α e` on the null-space coordinate (`d ≤ 1`): `α` scales the
/// preload (`e = τpre_i`), `e = 0` for a rating.
#[derive(Copy, Clone, Debug)]
pub(super) struct Bound {
    a: f64,
    c: f64,
    e: f64,
    /// The actuator's rating, the scale of the bound's tolerance.
    scale: f64,
}

/// The bounds of [`Limits`] on `τ = base + t·dir`: ratings first (two per actuator), then the
/// preload (one per actuator) if asked for.
pub(super) fn bounds<'a, const N: usize>(
    base: &SVector<f64, N>,
    dir: &SVector<f64, N>,
    limits: &'a Limits<N>,
    ratings: bool,
    preload: bool,
) -> impl Iterator<Item = Bound> + 'a {
    let (base, dir) = (*base, *dir);
    let rated = (0..N).filter(move |_| ratings).flat_map(move |i| {
        let m = limits.tau_max[i];
        // base + t dir ≥ −m  and  −(base + t dir) ≥ −m
        [
            Bound { a: dir[i], c: -m - base[i], e: 0.0, scale: m },
            Bound { a: -dir[i], c: -m + base[i], e: 0.0, scale: m },
        ]
    });
    let pre = limits.preload.iter().filter(move |_| preload).flat_map(move |p| {
        (0..N).map(move |i| {
            let s = p.signs[i];
            Bound { a: s * dir[i], c: -s * base[i], e: p.torque[i], scale: limits.tau_max[i] }
        })
    });
    rated.chain(pre)
}

/// Relative slack of a bound in units of its actuator's rating: tolerated rounding when a
/// bound is tight (the results meet every bound to `1e-9 · τmax`, far inside this).
const SLACK: f64 = 1e-12;

/// The interval `[lo, hi]` of `t` meeting every bound at preload scale `alpha`, or `None` if it
/// is empty (beyond [`SLACK`]).
pub(super) fn interval(bounds: impl Iterator<Item = Bound>, alpha: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut ok = true;
    for b in bounds {
        let rhs = b.c + alpha * b.e;
        let tol = SLACK * b.scale;
        if b.a > 0.0 {
            lo = lo.max((rhs - tol) / b.a);
        } else if b.a < 0.0 {
            hi = hi.min((rhs - tol) / b.a);
        } else {
            ok &= rhs <= tol;
        }
    }
    (ok && lo <= hi).then_some((lo, hi))
}

/// The largest preload scale `α ∈ [0, 1]` for which the bounds leave an interval of `t`, or
/// `None` if none does (not even `α = 0`, the signs alone). Closed form: every lower bound
/// rises with `α` and every upper one falls, so each lower–upper pair caps `α` by one
/// division.
pub(super) fn largest_scale(bounds: &[Bound]) -> Option<f64> {
    let mut alpha: f64 = 1.0;
    for b in bounds.iter().filter(|b| b.a == 0.0) {
        // 0 ≥ c + α e − tol
        let tol = SLACK * b.scale;
        if b.e > 0.0 {
            alpha = alpha.min((tol - b.c) / b.e);
        } else if b.c > tol {
            return None;
        }
    }
    for lower in bounds.iter().filter(|b| b.a > 0.0) {
        for upper in bounds.iter().filter(|b| b.a < 0.0) {
            // (c_L + α e_L − tol_L)/a_L ≤ (c_U + α e_U − tol_U)/a_U
            let k = lower.e / lower.a - upper.e / upper.a;
            let gap = (upper.c - SLACK * upper.scale) / upper.a
                - (lower.c - SLACK * lower.scale) / lower.a;
            if k > 0.0 {
                alpha = alpha.min(gap / k);
            } else if gap < 0.0 {
                return None;
            }
        }
    }
    (alpha >= 0.0).then_some(alpha)
}

/// The preloaded distribution: among the torques with `Jᵀτ = W`, `|τ_i| ≤ τmax_i` and (if
/// `limits` has one) the preload `s_i τ_i ≥ τpre_i`, the ones of least utilisation
/// `u = max_i |τ_i| / τmax_i` (docs/model.md §11). For either task (the units of
/// [`min_max`](super::kernel::min_max)); `f64` only.
///
/// Without a preload it is [`rated_min_max`] with the ratings enforced. With one, `τ` is the
/// rated min-max torque moved along the null space just far enough to meet the preload: for
/// a one-dimensional (or zero-dimensional) null space that is the clamp of one scalar to an
/// interval, closed-form and allocation-free (equilibrium holds to rounding: the null-space
/// form cannot break it); for `N − M ≥ 2` a linear programme in the torques (the ratings and
/// the preload as variable bounds, `Jᵀτ = W` as equality rows), solved by the simplex method of
/// the `microlp` crate (feature `lp`, on by default), whose vertex solution balances the load
/// to rounding after one minimum-norm correction. Every bound holds to `1e-9 · τmax_i`.
///
/// # Errors
/// [`DistributionError::NonFiniteInput`] for a non-finite entry of `j` or `w`;
/// [`DistributionError::InvalidRating`] / [`DistributionError::InvalidPreload`] from
/// [`Limits::check`]; [`DistributionError::RankDeficient`] when `Jᵀ` has no null space of
/// dimension `N − M` to work in; [`DistributionError::Infeasible`] when no admissible torques
/// exist, with the cause, the largest feasible scale of the given preload and the load margin;
/// [`DistributionError::NeedsSolver`] for `N − M ≥ 2` without the `lp` feature, and
/// [`DistributionError::SolverFailed`] if the solver gives up.
///
/// # Example
/// ```
/// use kinegen::distribution::__at_jacobian::preload as preloaded;
/// use kinegen::distribution::Limits;
/// use kinegen::distribution::kernel::internal_force_signs;
/// use kinegen::nalgebra::{Matrix3x2, Vector2, Vector3};
///
/// let j = Matrix3x2::<f64>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0);
/// let f = Vector2::new(1.0, 2.0);
/// let [s, _] = internal_force_signs(&j).unwrap();
/// let limits = Limits::new(Vector3::repeat(5.0)).with_preload(s, Vector3::repeat(1.0));
/// let r = preloaded(&j, &f, &limits)?;
/// assert!((j.transpose() * r.tau - f).norm() < 1e-12);
/// assert!((0..3).all(|i| s[i] * r.tau[i] >= 1.0 - 1e-9));
/// assert!(r.utilisation <= 1.0);
/// # Ok::<(), kinegen::distribution::DistributionError>(())
/// ```
pub fn preloaded<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    w: &SVector<f64, M>,
    limits: &Limits<N>,
) -> Result<Rated<f64, N>, DistributionError>
where
    Const<M>: TaskDim,
{
    Admissible::new(j, w, limits)?.least_utilisation()
}

/// The admissible set `{τ_r + B t}` of [`preloaded`] at one pose and load, shared with
/// [`stiffest`](super::stiffest).
pub(super) struct Admissible<'a, const N: usize, const M: usize> {
    pub(super) limits: &'a Limits<N>,
    /// `J` and the load `W`, for the linear programmes, which work on the torques directly.
    #[cfg_attr(not(feature = "lp"), allow(dead_code))]
    pub(super) j: SMatrix<f64, N, M>,
    #[cfg_attr(not(feature = "lp"), allow(dead_code))]
    pub(super) w: SVector<f64, M>,
    /// `τ_r`, the rated min-max torques (N·mm).
    pub(super) base: SVector<f64, N>,
    /// `1 / u*` of `τ_r`.
    pub(super) load_margin: f64,
    /// The null-space basis `B`: the first `d` columns.
    pub(super) basis: [SVector<f64, N>; N],
    pub(super) d: usize,
}

/// A point of the null-space coordinates `t` (only the first `d` entries are used).
pub(super) type Coords<const N: usize> = SVector<f64, N>;

impl<'a, const N: usize, const M: usize> Admissible<'a, N, M>
where
    Const<M>: TaskDim,
{
    pub(super) fn new(
        j: &SMatrix<f64, N, M>,
        w: &SVector<f64, M>,
        limits: &'a Limits<N>,
    ) -> Result<Self, DistributionError> {
        if j.iter().chain(w.iter()).any(|v| !v.is_finite()) {
            return Err(DistributionError::NonFiniteInput);
        }
        limits.check()?;
        // `J` alone carries no length scale for the pose task's measure: L = 1 mm here.
        let rank_deficient = || DistributionError::RankDeficient { measure: rank_measure(j, 1.0) };
        let (basis, d) = null_basis(j);
        if d != N - M {
            return Err(rank_deficient());
        }
        let rated = rated_min_max(j, w, &limits.tau_max);
        if !rated.utilisation.is_finite() {
            return Err(rank_deficient());
        }
        Ok(Admissible {
            limits,
            j: *j,
            w: *w,
            base: rated.tau,
            load_margin: 1.0 / rated.utilisation,
            basis,
            d,
        })
    }

    /// `τ = τ_r + B t` and its utilisation.
    pub(super) fn at(&self, t: &Coords<N>) -> Rated<f64, N> {
        let mut tau = self.base;
        for k in 0..self.d {
            tau += self.basis[k] * t[k];
        }
        Rated { utilisation: utilisation(&tau, &self.limits.tau_max), tau }
    }

    /// The direction of the one null-space coordinate (zero when `d = 0`).
    fn dir(&self) -> SVector<f64, N> {
        if self.d == 1 {
            self.basis[0]
        } else {
            SVector::zeros()
        }
    }

    /// For `d ≤ 1`: the interval of `t` meeting every bound, or the diagnosis.
    pub(super) fn line_interval(&self) -> Result<(f64, f64), DistributionError> {
        let dir = self.dir();
        interval(bounds(&self.base, &dir, self.limits, true, true), 1.0)
            .ok_or_else(|| self.line_diagnosis(&dir))
    }

    fn line_diagnosis(&self, dir: &SVector<f64, N>) -> DistributionError {
        let preload_alone = interval(bounds(&self.base, dir, self.limits, false, true), 1.0);
        let all: arrayvec_free::Bounds<N> =
            arrayvec_free::Bounds::collect(bounds(&self.base, dir, self.limits, true, true));
        let scale = largest_scale(all.as_slice()).unwrap_or(0.0);
        self.infeasible(preload_alone.is_some(), scale)
    }

    pub(super) fn infeasible(
        &self,
        preload_alone_ok: bool,
        preload_scale: f64,
    ) -> DistributionError {
        let cause = if self.limits.preload.is_some() && !preload_alone_ok {
            Infeasibility::Preload
        } else if self.load_margin < 1.0 {
            Infeasibility::Ratings
        } else {
            Infeasibility::PreloadAndRatings
        };
        let preload_scale = if self.limits.preload.is_some() { preload_scale } else { 0.0 };
        DistributionError::Infeasible { cause, preload_scale, load_margin: self.load_margin }
    }

    /// The admissible torques of least utilisation.
    pub(super) fn least_utilisation(&self) -> Result<Rated<f64, N>, DistributionError> {
        let mut t = Coords::<N>::zeros();
        if self.d <= 1 {
            // u is convex in t with its minimum at t = 0 (the rated min-max), so over an
            // interval the minimum is at the clamp of 0.
            let (lo, hi) = self.line_interval()?;
            t[0] = 0.0f64.clamp(lo, hi);
            return Ok(self.at(&t));
        }
        if self.limits.preload.is_none() {
            // Without a preload the rated min-max is the optimum; only its utilisation can fail.
            return if self.load_margin >= 1.0 {
                Ok(self.at(&t))
            } else {
                Err(self.infeasible(true, 0.0))
            };
        }
        let tau = super::lp::least_utilisation(self)?;
        Ok(Rated { utilisation: utilisation(&tau, &self.limits.tau_max), tau })
    }
}

/// A fixed-capacity list of the `≤ 3N` bounds of a line, without an allocator.
mod arrayvec_free {
    use super::Bound;

    pub(super) struct Bounds<const N: usize> {
        items: [[Bound; 3]; N],
        len: usize,
    }

    impl<const N: usize> Bounds<N> {
        pub(super) fn collect(it: impl Iterator<Item = Bound>) -> Self {
            let zero = Bound { a: 0.0, c: 0.0, e: 0.0, scale: 0.0 };
            let mut b = Bounds { items: [[zero; 3]; N], len: 0 };
            for item in it {
                b.items[b.len / 3][b.len % 3] = item;
                b.len += 1;
            }
            b
        }

        pub(super) fn as_slice(&self) -> &[Bound] {
            &self.items.as_flattened()[..self.len]
        }
    }
}
