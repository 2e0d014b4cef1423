//! The linear methods: minimum norm, weighted pseudo-inverse, the null-space projector and bases.
//!
//! Every function here is straight-line arithmetic over `T: Real` and any supported task
//! dimension `M` ([`TaskDim`]): loops run over the compile-time chain count and task dimension
//! only, and nothing allocates. They all work on one Householder QR factorisation `J = Q R`
//! ([`Qr`]), never on the Gram matrix `JᵀJ`: the Gram matrix squares `cond(J)` into the
//! rounding (a relative `ε · cond(J)²` in `Jᵀτ = F`, 1e-8 at the `cond(J) ≈ 2·10⁴` that the rank
//! check of [`distribute`](super::distribute) still accepts), the QR factors do not
//! (docs/model.md §5). At a singular pose the results are non-finite, and a NaN or infinite
//! input makes every output non-finite (lane by lane on SIMD types).

use nalgebra::{Const, SMatrix, SVector};

use super::task::poison;
use crate::__private::c;
use crate::task::TaskDim;
use crate::Real;

/// The minimum-norm torques `τ_m = J (JᵀJ)⁻¹ F = (Jᵀ)⁺ F`: the first term of the paper's Eq. (10).
///
/// Of all `τ` with `Jᵀτ = F` this is the one with the smallest Euclidean norm `‖τ‖₂` (it lies in
/// the range of `J`, orthogonal to the null space of `Jᵀ`). Units: point task (`M = 2`) `J` in
/// 1/mm, `F` in N; pose task (`M = 3`) `J` in [1/mm, 1/mm, 1], `F = W = (F_x, F_y, M_z)` in N,
/// N, N·mm (moment about `C`); `τ` in N·mm. For `N = M` it is the unique solution `J⁻ᵀF`.
///
/// Evaluated from the Householder QR factorisation `J = Q R` as `τ = Q₁ R⁻ᵀ F` (`Q₁` the first
/// `M` columns of `Q`), followed by one step of iterative refinement on the residual,
/// `τ += Q₁ R⁻ᵀ (F − Jᵀτ)` (docs/model.md §5). Householder QR is backward stable column by
/// column, so the result does not depend on the mixed column units of the pose task, and after
/// the refinement the residual of `Jᵀτ = F` is at the level of rounding in evaluating `Jᵀτ`
/// itself, about `ε · Σ_i |τ_i| ‖J_i‖` (at most `√(2N) · cond(J) · ε · ‖F‖` for the point
/// task). [`distribute`](super::distribute) certifies it against
/// [`BALANCE_TOLERANCE`](super::BALANCE_TOLERANCE).
///
/// Branch-free and allocation-free, so it runs on SIMD lanes (`simba::simd::WideF64x4`, …).
///
/// # Panics
/// Never. At a singular pose (all rows of `J` parallel) the result is non-finite; a NaN or
/// infinite entry of `J` or `F` makes every entry NaN. Use [`distribute`](super::distribute) for
/// a typed error instead.
///
/// # Example
/// ```
/// use kinegen::distribution::kernel::min_norm;
/// use kinegen::nalgebra::{Matrix3x2, Vector2};
///
/// let j = Matrix3x2::<f64>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0);
/// let f = Vector2::new(1.0, 2.0);
/// let tau = min_norm(&j, &f);
/// assert!((j.transpose() * tau - f).norm() < 1e-12);
///
/// // The pose task: four chains, a wrench (F_x, F_y, M_z) in N, N, N·mm.
/// use kinegen::nalgebra::{Matrix4x3, Vector3};
/// let j = Matrix4x3::<f64>::new(1.0, 0.0, 2.0, 0.0, 1.0, -1.0, 1.0, 1.0, 0.5, -1.0, 2.0, 3.0);
/// let w = Vector3::new(1.0, 2.0, 10.0);
/// assert!((j.transpose() * min_norm(&j, &w) - w).norm() < 1e-12);
/// ```
pub fn min_norm<T: Real, const N: usize, const M: usize>(
    j: &SMatrix<T, N, M>,
    f: &SVector<T, M>,
) -> SVector<T, N>
where
    Const<M>: TaskDim,
{
    let qr = Qr::new(j);
    qr.min_norm(j, f).add_scalar(poison(j) + poison(f))
}

/// The weighted pseudo-inverse torques `τ = W⁻¹ J (Jᵀ W⁻¹ J)⁻¹ F` with `W = diag(w)`: the
/// paper's Eq. (11).
///
/// Of all `τ` with `Jᵀτ = F` this minimises the weighted norm `τᵀ W τ = Σ w_i τ_i²`: a large
/// weight makes an actuator carry less. Equal weights give [`min_norm`]; scaling every weight by
/// the same factor changes nothing. The weights must be positive (finite and `> 0`); they are
/// dimensionless here (any common unit cancels). Units as in [`min_norm`] (point or pose
/// task); `τ` in N·mm.
///
/// Evaluated in the equivalent null-space form `τ = τ_m + B c` with `B` the orthonormal basis of
/// `ker Jᵀ` ([`null_space_basis`]) and `(Bᵀ W B) c = −Bᵀ W τ_m` (a Cholesky solve of size
/// `N − M`), then one step of iterative refinement on the residual as in [`min_norm`]. That
/// needs no `W⁻¹` and leaves `Jᵀτ = F` as accurate as for [`min_norm`] however uneven the
/// weights are; the range form above squares the weight ratio into the condition number of
/// `Jᵀ W⁻¹ J` and fails outright for ratios near `1e12`, which [`paper_weighted`] produces
/// whenever a minimum-norm torque is nearly zero.
///
/// Any task dimension of [`TaskDim`]; for `N = M` it returns `J⁻ᵀF` whatever the weights.
/// Branch-free and allocation-free.
///
/// # Panics
/// Never. A singular pose, or weights that vanish on a null-space direction, give non-finite
/// results; a NaN or infinite entry of `J`, `F` or `w` makes every entry NaN.
///
/// # Example
/// ```
/// use kinegen::distribution::kernel::{min_norm, weighted_pseudo_inverse};
/// use kinegen::nalgebra::{Matrix3x2, Vector2, Vector3};
///
/// let j = Matrix3x2::<f64>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0);
/// let f = Vector2::new(1.0, 2.0);
/// let equal = weighted_pseudo_inverse(&j, &f, &Vector3::repeat(3.0));
/// assert!((equal - min_norm(&j, &f)).norm() < 1e-12);
/// // A heavy weight on actuator 0 moves its share onto the others.
/// let tau = weighted_pseudo_inverse(&j, &f, &Vector3::new(1e6, 1.0, 1.0));
/// assert!((j.transpose() * tau - f).norm() < 1e-12 && tau[0].abs() < 1e-5);
/// ```
pub fn weighted_pseudo_inverse<T: Real, const N: usize, const M: usize>(
    j: &SMatrix<T, N, M>,
    f: &SVector<T, M>,
    w: &SVector<T, N>,
) -> SVector<T, N>
where
    Const<M>: TaskDim,
{
    let qr = Qr::new(j);
    let tau_m = qr.min_norm(j, f);
    weighted(&qr, j, f, &tau_m, w).add_scalar(poison(j) + poison(f) + poison(w))
}

/// The null-space form of [`weighted_pseudo_inverse`] on a factorised `J` and its minimum-norm
/// torques `tau_m`, refined once.
#[inline(always)]
fn weighted<T: Real, const N: usize, const M: usize>(
    qr: &Qr<T, N, M>,
    j: &SMatrix<T, N, M>,
    f: &SVector<T, M>,
    tau_m: &SVector<T, N>,
    w: &SVector<T, N>,
) -> SVector<T, N> {
    let q: [SVector<T, N>; N] = core::array::from_fn(|k| qr.column(k));
    // Columns M.. of Q span ker Jᵀ. Lower triangle of G = BᵀWB and the right side −BᵀWτ_m.
    let mut g = SMatrix::<T, N, N>::zeros();
    let mut c = SVector::<T, N>::zeros();
    for k in M..N {
        for l in M..=k {
            g[(k, l)] = (0..N).fold(T::zero(), |acc, i| acc + w[i] * q[k][i] * q[l][i]);
        }
        c[k] = -(0..N).fold(T::zero(), |acc, i| acc + w[i] * q[k][i] * tau_m[i]);
    }
    // Cholesky G = L Lᵀ in place, then L y = rhs and Lᵀ c = y.
    for k in M..N {
        let d = (M..k).fold(g[(k, k)], |acc, m| acc - g[(k, m)] * g[(k, m)]).simd_sqrt();
        g[(k, k)] = d;
        for i in k + 1..N {
            g[(i, k)] = (M..k).fold(g[(i, k)], |acc, m| acc - g[(i, m)] * g[(k, m)]) / d;
        }
    }
    for k in M..N {
        c[k] = (M..k).fold(c[k], |acc, m| acc - g[(k, m)] * c[m]) / g[(k, k)];
    }
    for k in (M..N).rev() {
        c[k] = (k + 1..N).fold(c[k], |acc, m| acc - g[(m, k)] * c[m]) / g[(k, k)];
    }
    let tau = (M..N).fold(*tau_m, |tau, k| tau + q[k] * c[k]);
    qr.refine(j, f, tau)
}

/// The weight floor of [`paper_weighted`], relative to `max|τ_m|` (docs/model.md §5).
pub(super) const PAPER_WEIGHT_FLOOR: f64 = 1e-12;

/// The paper's weighted pseudo-inverse: Eq. (11) with `W = diag(|τ_m,i|)`, the magnitudes of the
/// minimum-norm torques (Sec. 4: "Eq. (11) with minimum-norm torques as weighting matrix").
///
/// An actuator that carries much under minimum norm is penalised more, which evens the torques
/// out; it is a heuristic for a small `max|τ_i|`, not an optimum of anything (see [`min_max`]
/// for that). Each weight is clamped below at `1e-12 · max|τ_m|` so that a zero component of
/// `τ_m` cannot divide by zero; the weights are used divided by `max|τ_m|` (which changes
/// nothing, see [`weighted_pseudo_inverse`]) and are all 1 when `F = 0`, so the result is `0`
/// there, not NaN. Units as in [`min_norm`] (point or pose task); `τ` in N·mm.
///
/// Branch-free and allocation-free; evaluated and refined like [`weighted_pseudo_inverse`], on
/// one QR factorisation of `J`.
///
/// [`min_max`]: super::kernel::min_max
///
/// # Panics
/// Never; non-finite at a singular pose, NaN everywhere for a NaN or infinite input.
pub fn paper_weighted<T: Real, const N: usize, const M: usize>(
    j: &SMatrix<T, N, M>,
    f: &SVector<T, M>,
) -> SVector<T, N>
where
    Const<M>: TaskDim,
{
    let qr = Qr::new(j);
    let tau_m = qr.min_norm(j, f);
    let peak = max_abs(&tau_m);
    let positive = peak.simd_gt(T::zero());
    let floor = c::<T>(PAPER_WEIGHT_FLOOR);
    let w = SVector::<T, N>::from_fn(|i, _| {
        (tau_m[i].simd_abs() / peak).simd_max(floor).select(positive, T::one())
    });
    weighted(&qr, j, f, &tau_m, &w).add_scalar(poison(j) + poison(f))
}

/// `max_i |τ_i|`: the paper's per-pose metric (Eq. (17), Table I), in the unit of `τ` (N·mm).
///
/// Branch-free. A NaN or infinite entry makes the result NaN (IEEE `max` alone would skip a
/// NaN), so a non-finite lane stays non-finite.
pub fn max_abs<T: Real, const N: usize>(tau: &SVector<T, N>) -> T {
    let mut m = T::zero();
    for i in 0..N {
        m = m.simd_max(tau[i].simd_abs());
    }
    m + poison(tau)
}

/// The null-space projector `N = I − J (JᵀJ)⁻¹ Jᵀ` (the paper's `I − (Jᵀ)⁺Jᵀ` in Eq. (10)).
///
/// `N` is symmetric and idempotent, `Jᵀ N = 0`, and its rank is `N − M`: for any `Z`, `N Z`
/// changes the torques without changing the load they balance (`Jᵀ(τ + N Z) = Jᵀτ`).
/// Dimensionless. Branch-free and allocation-free; any task dimension of [`TaskDim`]. Evaluated
/// as the equal `I − Q₁Q₁ᵀ` (`Q₁` the first `M` columns of the Householder `Q` of `J`, see
/// [`null_space_basis`]), accurate to `ε` whatever `cond(J)`; the Gram form above would lose
/// `ε · cond(J)²`.
///
/// # Panics
/// Never; non-finite at a singular pose, NaN everywhere for a NaN or infinite entry of `J`.
pub fn null_space_projector<T: Real, const N: usize, const M: usize>(
    j: &SMatrix<T, N, M>,
) -> SMatrix<T, N, N>
where
    Const<M>: TaskDim,
{
    let qr = Qr::new(j);
    let q: [SVector<T, N>; M] = core::array::from_fn(|k| qr.column(k));
    let bad = poison(j);
    // Entry (r, k) and (k, r) from the same expression, so N is exactly symmetric. `r == k` is a
    // compile-time index comparison, not a branch on data.
    SMatrix::<T, N, N>::from_fn(|r, k| {
        let (r, k) = (r.min(k), r.max(k));
        let delta = if r == k { T::one() } else { T::zero() };
        q.iter().fold(delta, |acc, qk| acc - qk[r] * qk[k]) + bad
    })
}

/// For three chains, the null space of `Jᵀ` as one vector: the cross product of the two columns
/// of `J`, `n = J_{·0} × J_{·1}` (the generalised cross product; `Jᵀ n = 0` exactly in exact
/// arithmetic). Not normalised: `|n| = σ_1 σ_2` of `J`, in 1/mm², and `n = 0` exactly at a
/// singular pose. Every solution of `Jᵀτ = F` is `τ_m + t·n`.
///
/// Branch-free and allocation-free; NaN everywhere for a NaN or infinite entry of `J`.
pub fn null_vector<T: Real>(j: &SMatrix<T, 3, 2>) -> SVector<T, 3> {
    let (u, v) = (j.column(0), j.column(1));
    SVector::<T, 3>::new(
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    )
    .add_scalar(poison(j))
}

/// An orthonormal basis of the null space of `Jᵀ` (its `K = N − M` columns), from a Householder
/// QR factorisation `J = Q R`: the basis is the last `N − M` columns of `Q`.
///
/// `K` must equal `N − M`; it is usually inferred from the annotated result type, and any other
/// value is a compile-time error. Dimensionless. Branch-free (the reflector signs are chosen with
/// `copysign`), allocation-free; non-finite at a singular pose, NaN everywhere for a NaN or
/// infinite entry of `J`.
///
/// # Example
/// ```
/// use kinegen::distribution::kernel::null_space_basis;
/// use kinegen::nalgebra::{SMatrix, Vector2};
///
/// let j = SMatrix::<f64, 4, 2>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0, -1.0, 2.0);
/// let basis: SMatrix<f64, 4, 2> = null_space_basis(&j);
/// assert!((j.transpose() * basis).norm() < 1e-12);
/// assert!((basis.transpose() * basis - SMatrix::<f64, 2, 2>::identity()).norm() < 1e-12);
///
/// // The pose task (M = 3): five chains leave a two-dimensional null space.
/// let j = SMatrix::<f64, 5, 3>::from_fn(|i, k| ((3 * i + k) as f64).sin());
/// let basis: SMatrix<f64, 5, 2> = null_space_basis(&j);
/// assert!((j.transpose() * basis).norm() < 1e-12);
/// ```
///
/// A `K` other than `N − 2` does not compile:
/// ```compile_fail
/// use kinegen::distribution::kernel::null_space_basis;
/// use kinegen::nalgebra::SMatrix;
///
/// let j = SMatrix::<f64, 4, 2>::zeros();
/// let basis: SMatrix<f64, 4, 1> = null_space_basis(&j);
/// ```
pub fn null_space_basis<T: Real, const N: usize, const M: usize, const K: usize>(
    j: &SMatrix<T, N, M>,
) -> SMatrix<T, N, K>
where
    Const<M>: TaskDim,
{
    const { assert!(K + M == N, "the null space of Jᵀ has N − M dimensions: K must be N − M") };
    let qr = Qr::new(j);
    let bad = poison(j);
    let mut basis = SMatrix::<T, N, K>::zeros();
    for k in 0..K {
        basis.set_column(k, &qr.column(k + M).add_scalar(bad));
    }
    basis
}

/// A Householder QR factorisation `J = Q R` (docs/model.md §5): `Q = H_0 H_1 ⋯ H_{M−1}` kept as
/// its `M` reflectors `H_k = I − h_k v_k v_kᵀ` (`h_k = 2 / v_kᵀv_k`), and the `M×M` upper
/// triangle `R`. Columns `0..M` of `Q` (`Q₁`) span the range of `J`, columns `M..N` span
/// `ker Jᵀ`. Branch-free (the reflector signs come from `copysign`); non-finite for a
/// rank-deficient `J`.
pub(super) struct Qr<T, const N: usize, const M: usize> {
    v: [SVector<T, N>; M],
    h: [T; M],
    r: SMatrix<T, M, M>,
}

impl<T: Real, const N: usize, const M: usize> Qr<T, N, M> {
    pub(super) fn new(j: &SMatrix<T, N, M>) -> Self {
        let two = c::<T>(2.0);
        let mut v = [SVector::<T, N>::zeros(); M];
        let mut h = [T::zero(); M];
        let mut r = SMatrix::<T, M, M>::zeros();
        for k in 0..M {
            // H_k acts on entries k.. of H_{k−1} ⋯ H_0 · column k; entries ..k are R's column k.
            let mut x = j.column(k).into_owned();
            for l in 0..k {
                x -= v[l] * (h[l] * v[l].dot(&x));
            }
            for e in 0..k.min(N) {
                r[(e, k)] = x[e];
                x[e] = T::zero();
            }
            let norm = x.dot(&x).simd_sqrt();
            // `k < N` is a compile-time condition (fewer chains than task dimensions leave no
            // row to reflect, and R is singular). The sign is chosen with copysign so that
            // `x[k]` never cancels; H_k maps x to −sign(x_k) ‖x‖ e_k.
            if k < N {
                let t = x[k];
                let alpha = norm.simd_copysign(t);
                x[k] = t + alpha;
                r[(k, k)] = -alpha;
            }
            h[k] = two / x.dot(&x);
            v[k] = x;
        }
        Qr { v, h, r }
    }

    /// `Q z`: `H_0 (H_1 ⋯ (H_{M−1} z))`.
    fn q(&self, mut z: SVector<T, N>) -> SVector<T, N> {
        for l in (0..M).rev() {
            z -= self.v[l] * (self.h[l] * self.v[l].dot(&z));
        }
        z
    }

    /// `Qᵀ z`: `H_{M−1} (⋯ (H_0 z))`.
    fn qt(&self, mut z: SVector<T, N>) -> SVector<T, N> {
        for l in 0..M {
            z -= self.v[l] * (self.h[l] * self.v[l].dot(&z));
        }
        z
    }

    /// Column `e` of `Q`: `Q e_e`.
    pub(super) fn column(&self, e: usize) -> SVector<T, N> {
        let mut z = SVector::<T, N>::zeros();
        z[e] = T::one();
        self.q(z)
    }

    /// The minimum-norm solution of `Jᵀτ = f`: `Rᵀ y = f` by forward substitution, `τ = Q [y; 0]`.
    pub(super) fn solve(&self, f: &SVector<T, M>) -> SVector<T, N> {
        let mut y = SVector::<T, N>::zeros();
        for k in 0..M.min(N) {
            let mut acc = f[k];
            for l in 0..k {
                acc -= self.r[(l, k)] * y[l];
            }
            y[k] = acc / self.r[(k, k)];
        }
        self.q(y)
    }

    /// One step of iterative refinement: `τ + Q₁ R⁻ᵀ (f − Jᵀτ)`.
    pub(super) fn refine(
        &self,
        j: &SMatrix<T, N, M>,
        f: &SVector<T, M>,
        tau: SVector<T, N>,
    ) -> SVector<T, N> {
        let r =
            SVector::<T, M>::from_fn(|p, _| (0..N).fold(f[p], |acc, i| acc - j[(i, p)] * tau[i]));
        tau + self.solve(&r)
    }

    /// [`min_norm`] without the NaN propagation: solved, then refined once.
    pub(super) fn min_norm(&self, j: &SMatrix<T, N, M>, f: &SVector<T, M>) -> SVector<T, N> {
        self.refine(j, f, self.solve(f))
    }

    /// The projection `(I − Q₁Q₁ᵀ) z` onto `ker Jᵀ`, as `Q [0; (Qᵀz)_{M..}]`: exactly zero for
    /// `N = M`, whatever `z`.
    pub(super) fn project_null(&self, z: &SVector<T, N>) -> SVector<T, N> {
        let mut y = self.qt(*z);
        for k in 0..M.min(N) {
            y[k] = T::zero();
        }
        self.q(y)
    }
}
