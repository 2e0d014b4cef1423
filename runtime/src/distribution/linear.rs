//! The linear methods: minimum norm, weighted pseudo-inverse, the null-space projector and bases.
//!
//! Every function here is straight-line arithmetic over `T: Real`: the 2×2 inverse is written in
//! closed form with its determinant, loops run over the compile-time chain count only, and
//! nothing allocates. At a singular pose (`det(JᵀJ) = 0`) the results are non-finite.

use nalgebra::{SMatrix, SVector};

use crate::__private::c;
use crate::Real;

/// `JᵀJ` as its three distinct entries `(Σ J_i0², Σ J_i0 J_i1, Σ J_i1²)`, each row of `J`
/// weighted by `v_i` (`v = 1` gives the plain Gram matrix).
#[inline(always)]
fn gram<T: Real, const N: usize>(j: &SMatrix<T, N, 2>, v: impl Fn(usize) -> T) -> (T, T, T) {
    let mut a = T::zero();
    let mut b = T::zero();
    let mut d = T::zero();
    for i in 0..N {
        let (x, y) = (j[(i, 0)], j[(i, 1)]);
        let w = v(i);
        a += w * x * x;
        b += w * x * y;
        d += w * y * y;
    }
    (a, b, d)
}

/// `[[a, b], [b, d]]⁻¹ f` in closed form: `(d f_0 − b f_1, a f_1 − b f_0) / (a d − b²)`.
#[inline(always)]
fn solve_sym2<T: Real>((a, b, d): (T, T, T), f: &SVector<T, 2>) -> SVector<T, 2> {
    let inv_det = T::one() / (a * d - b * b);
    SVector::<T, 2>::new((d * f[0] - b * f[1]) * inv_det, (a * f[1] - b * f[0]) * inv_det)
}

/// The minimum-norm torques `τ_m = J (JᵀJ)⁻¹ F = (Jᵀ)⁺ F`: the first term of the paper's Eq. (10).
///
/// Of all `τ` with `Jᵀτ = F` this is the one with the smallest Euclidean norm `‖τ‖₂` (it lies in
/// the range of `J`, orthogonal to the null space of `Jᵀ`). Units: `J` in 1/mm, `F` in N, `τ` in
/// N·mm. For `N = 2` it is the unique solution `J⁻ᵀF`.
///
/// Branch-free and allocation-free, so it runs on SIMD lanes (`simba::simd::WideF64x4`, …).
/// The relative residual of `Jᵀτ = F` is about `ε · cond(J)²` (the Gram matrix is formed).
///
/// # Panics
/// Never. At a singular pose (all rows of `J` parallel) the result is non-finite; use
/// [`distribute`](super::distribute) for a typed error instead.
///
/// # Example
/// ```
/// use kinegen::distribution::min_norm;
/// use kinegen::nalgebra::{Matrix3x2, Vector2};
///
/// let j = Matrix3x2::<f64>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0);
/// let f = Vector2::new(1.0, 2.0);
/// let tau = min_norm(&j, &f);
/// assert!((j.transpose() * tau - f).norm() < 1e-12);
/// ```
pub fn min_norm<T: Real, const N: usize>(j: &SMatrix<T, N, 2>, f: &SVector<T, 2>) -> SVector<T, N> {
    let g = solve_sym2(gram(j, |_| T::one()), f);
    SVector::<T, N>::from_fn(|i, _| j[(i, 0)] * g[0] + j[(i, 1)] * g[1])
}

/// The weighted pseudo-inverse torques `τ = W⁻¹ J (Jᵀ W⁻¹ J)⁻¹ F` with `W = diag(w)`: the
/// paper's Eq. (11).
///
/// Of all `τ` with `Jᵀτ = F` this minimises the weighted norm `τᵀ W τ = Σ w_i τ_i²`: a large
/// weight makes an actuator carry less. Equal weights give [`min_norm`]; scaling every weight by
/// the same factor changes nothing. The weights must be positive (finite and `> 0`); they are
/// dimensionless here (any common unit cancels). Units: `J` in 1/mm, `F` in N, `τ` in N·mm.
///
/// Evaluated in the equivalent null-space form `τ = τ_m + B c` with `B` the orthonormal basis of
/// `ker Jᵀ` ([`null_space_basis`]) and `(Bᵀ W B) c = −Bᵀ W τ_m` (a Cholesky solve of size
/// `N − 2`). That needs no `W⁻¹` and leaves `Jᵀτ = F` as accurate as for [`min_norm`] however
/// uneven the weights are; the range form above squares the weight ratio into the condition
/// number of `Jᵀ W⁻¹ J` and fails outright for ratios near `1e12`, which
/// [`paper_weighted`] produces whenever a minimum-norm torque is nearly zero.
///
/// Branch-free and allocation-free.
///
/// # Panics
/// Never. A singular pose, or weights that vanish on a null-space direction, give non-finite
/// results.
///
/// # Example
/// ```
/// use kinegen::distribution::{min_norm, weighted_pseudo_inverse};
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
pub fn weighted_pseudo_inverse<T: Real, const N: usize>(
    j: &SMatrix<T, N, 2>,
    f: &SVector<T, 2>,
    w: &SVector<T, N>,
) -> SVector<T, N> {
    let tau_m = min_norm(j, f);
    let qr = Householder::new(j);
    let q: [SVector<T, N>; N] = core::array::from_fn(|k| qr.column(k));
    // Columns 2.. of Q span ker Jᵀ. Lower triangle of G = BᵀWB and the right side −BᵀWτ_m.
    let mut g = SMatrix::<T, N, N>::zeros();
    let mut c = SVector::<T, N>::zeros();
    for k in 2..N {
        for l in 2..=k {
            g[(k, l)] = (0..N).fold(T::zero(), |acc, i| acc + w[i] * q[k][i] * q[l][i]);
        }
        c[k] = -(0..N).fold(T::zero(), |acc, i| acc + w[i] * q[k][i] * tau_m[i]);
    }
    // Cholesky G = L Lᵀ in place, then L y = rhs and Lᵀ c = y.
    for k in 2..N {
        let d = (2..k).fold(g[(k, k)], |acc, m| acc - g[(k, m)] * g[(k, m)]).simd_sqrt();
        g[(k, k)] = d;
        for i in k + 1..N {
            g[(i, k)] = (2..k).fold(g[(i, k)], |acc, m| acc - g[(i, m)] * g[(k, m)]) / d;
        }
    }
    for k in 2..N {
        c[k] = (2..k).fold(c[k], |acc, m| acc - g[(k, m)] * c[m]) / g[(k, k)];
    }
    for k in (2..N).rev() {
        c[k] = (k + 1..N).fold(c[k], |acc, m| acc - g[(m, k)] * c[m]) / g[(k, k)];
    }
    (2..N).fold(tau_m, |tau, k| tau + q[k] * c[k])
}

/// The paper's weighted pseudo-inverse: Eq. (11) with `W = diag(|τ_m,i|)`, the magnitudes of the
/// minimum-norm torques (Sec. 4: "Eq. (11) with minimum-norm torques as weighting matrix").
///
/// An actuator that carries much under minimum norm is penalised more, which evens the torques
/// out; it is a heuristic for a small `max|τ_i|`, not an optimum of anything (see [`min_max`]
/// for that). Each weight is clamped below at `1e-12 · max|τ_m|` so that a zero component of
/// `τ_m` cannot divide by zero; the weights are used divided by `max|τ_m|` (which changes
/// nothing, see [`weighted_pseudo_inverse`]) and are all 1 when `F = 0`, so the result is `0`
/// there, not NaN. Units: `J` in 1/mm, `F` in N, `τ` in N·mm.
///
/// Branch-free and allocation-free.
///
/// [`min_max`]: super::min_max
///
/// # Panics
/// Never; non-finite at a singular pose.
pub fn paper_weighted<T: Real, const N: usize>(
    j: &SMatrix<T, N, 2>,
    f: &SVector<T, 2>,
) -> SVector<T, N> {
    let tau_m = min_norm(j, f);
    let peak = max_abs(&tau_m);
    let positive = peak.simd_gt(T::zero());
    let floor = c::<T>(1e-12);
    let w = SVector::<T, N>::from_fn(|i, _| {
        (tau_m[i].simd_abs() / peak).simd_max(floor).select(positive, T::one())
    });
    weighted_pseudo_inverse(j, f, &w)
}

/// `max_i |τ_i|`: the paper's per-pose metric (Eq. (17), Table I), in the unit of `τ` (N·mm).
///
/// Branch-free; NaN entries are ignored on `f64` (IEEE `max`), so check finiteness first where
/// that matters.
pub fn max_abs<T: Real, const N: usize>(tau: &SVector<T, N>) -> T {
    let mut m = T::zero();
    for i in 0..N {
        m = m.simd_max(tau[i].simd_abs());
    }
    m
}

/// The null-space projector `N = I − J (JᵀJ)⁻¹ Jᵀ` (the paper's `I − (Jᵀ)⁺Jᵀ` in Eq. (10)).
///
/// `N` is symmetric and idempotent, `Jᵀ N = 0`, and its rank is `N − 2`: for any `Z`, `N Z`
/// changes the torques without changing the load they balance (`Jᵀ(τ + N Z) = Jᵀτ`).
/// Dimensionless. Branch-free and allocation-free.
///
/// # Panics
/// Never; non-finite at a singular pose.
pub fn null_space_projector<T: Real, const N: usize>(j: &SMatrix<T, N, 2>) -> SMatrix<T, N, N> {
    let (a, b, d) = gram(j, |_| T::one());
    let inv_det = T::one() / (a * d - b * b);
    let (p, q, s) = (d * inv_det, -b * inv_det, a * inv_det);
    SMatrix::<T, N, N>::from_fn(|r, k| {
        // Entry (r, k) and (k, r) from the same expression, so N is exactly symmetric.
        let (r, k) = (r.min(k), r.max(k));
        let (xr, yr, xk, yk) = (j[(r, 0)], j[(r, 1)], j[(k, 0)], j[(k, 1)]);
        let jgj = xr * (p * xk + q * yk) + yr * (q * xk + s * yk);
        let delta = if r == k { T::one() } else { T::zero() };
        delta - jgj
    })
}

/// For three chains, the null space of `Jᵀ` as one vector: the cross product of the two columns
/// of `J`, `n = J_{·0} × J_{·1}` (the generalised cross product; `Jᵀ n = 0` exactly in exact
/// arithmetic). Not normalised: `|n| = σ_1 σ_2` of `J`, in 1/mm², and `n = 0` exactly at a
/// singular pose. Every solution of `Jᵀτ = F` is `τ_m + t·n`.
///
/// Branch-free and allocation-free.
pub fn null_vector<T: Real>(j: &SMatrix<T, 3, 2>) -> SVector<T, 3> {
    let (u, v) = (j.column(0), j.column(1));
    SVector::<T, 3>::new(
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    )
}

/// An orthonormal basis of the null space of `Jᵀ` (its `K = N − 2` columns), from a Householder
/// QR factorisation `J = Q R`: the basis is the last `N − 2` columns of `Q`.
///
/// `K` must equal `N − 2`; it is usually inferred from the annotated result type, and any other
/// value is a compile-time error. Dimensionless. Branch-free (the reflector signs are chosen with
/// `copysign`), allocation-free; non-finite at a singular pose.
///
/// # Example
/// ```
/// use kinegen::distribution::null_space_basis;
/// use kinegen::nalgebra::{SMatrix, Vector2};
///
/// let j = SMatrix::<f64, 4, 2>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0, -1.0, 2.0);
/// let basis: SMatrix<f64, 4, 2> = null_space_basis(&j);
/// assert!((j.transpose() * basis).norm() < 1e-12);
/// assert!((basis.transpose() * basis - SMatrix::<f64, 2, 2>::identity()).norm() < 1e-12);
/// ```
///
/// A `K` other than `N − 2` does not compile:
/// ```compile_fail
/// use kinegen::distribution::null_space_basis;
/// use kinegen::nalgebra::SMatrix;
///
/// let j = SMatrix::<f64, 4, 2>::zeros();
/// let basis: SMatrix<f64, 4, 1> = null_space_basis(&j);
/// ```
pub fn null_space_basis<T: Real, const N: usize, const K: usize>(
    j: &SMatrix<T, N, 2>,
) -> SMatrix<T, N, K> {
    const { assert!(K + 2 == N, "the null space of Jᵀ has N − 2 dimensions: K must be N − 2") };
    let qr = Householder::new(j);
    let mut basis = SMatrix::<T, N, K>::zeros();
    for k in 0..K {
        basis.set_column(k, &qr.column(k + 2));
    }
    basis
}

/// The orthogonal factor `Q = H1 H2` of a Householder QR factorisation `J = Q R`, kept as its
/// two reflectors `H = I − h v vᵀ` (`h = 2 / vᵀv`). Columns `2..N` of `Q` span `ker Jᵀ`.
struct Householder<T, const N: usize> {
    v1: SVector<T, N>,
    h1: T,
    v2: SVector<T, N>,
    h2: T,
}

impl<T: Real, const N: usize> Householder<T, N> {
    fn new(j: &SMatrix<T, N, 2>) -> Self {
        let two = c::<T>(2.0);
        // H1 maps column 0 onto a multiple of e0; the sign is chosen with copysign so that
        // `v1[0]` never cancels.
        let col0 = j.column(0);
        let norm0 = col0.dot(&col0).simd_sqrt();
        let mut v1 = col0.into_owned();
        v1[0] = col0[0] + norm0.simd_copysign(col0[0]);
        let h1 = two / v1.dot(&v1);
        let col1 = j.column(1).into_owned();
        let mut v2 = col1 - v1 * (h1 * v1.dot(&col1));
        // H2 acts on entries 1.. of H1·column 1.
        v2[0] = T::zero();
        let norm1 = v2.dot(&v2).simd_sqrt();
        // `N > 1` is a compile-time condition (a one-chain J has no second row to reflect).
        if N > 1 {
            let t = v2[1];
            v2[1] = t + norm1.simd_copysign(t);
        }
        let h2 = two / v2.dot(&v2);
        Householder { v1, h1, v2, h2 }
    }

    /// Column `e` of `Q`: `H1 H2 e_e`.
    fn column(&self, e: usize) -> SVector<T, N> {
        let mut q = self.v2 * (-self.h2 * self.v2[e]);
        q[e] += T::one();
        q - self.v1 * (self.h1 * self.v1.dot(&q))
    }
}
