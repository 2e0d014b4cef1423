//! The orientations at which three chains of a pose robot close (docs/model.md §10): the real
//! roots of a trigonometric polynomial of degree 3 in `γ`, found as eigenvalues of a companion
//! matrix.
//!
//! Everything here works in normalised coordinates (the caller shifts the origin to the middle
//! of the elbows and divides every length by the robot's size), so the numbers are of order 1.

use nalgebra::{Complex, ComplexField, SMatrix};

use core::f64::consts::{FRAC_1_SQRT_2, PI};

/// One chain of the loop equations: the elbow `B_i`, the distal length `b_i` and the attachment
/// `c_i` in the platform frame, all normalised.
#[derive(Copy, Clone, Debug)]
pub(super) struct Circle {
    pub elbow: [f64; 2],
    pub distal: f64,
    pub attach: [f64; 2],
}

/// Samples of `f` over the full turn (`γ_j = 2πj / SAMPLES`). Eight determine a trigonometric
/// polynomial of degree 3 exactly, and keep the (cancelled, rounding-level) degree-4 part in a
/// bin of its own instead of aliasing it onto degree 3.
pub(super) const SAMPLES: usize = 8;

/// `(cos, sin)` of `2πj / 8`.
const TURN: [[f64; 2]; SAMPLES] = [
    [1.0, 0.0],
    [FRAC_1_SQRT_2, FRAC_1_SQRT_2],
    [0.0, 1.0],
    [-FRAC_1_SQRT_2, FRAC_1_SQRT_2],
    [-1.0, 0.0],
    [-FRAC_1_SQRT_2, -FRAC_1_SQRT_2],
    [0.0, -1.0],
    [FRAC_1_SQRT_2, -FRAC_1_SQRT_2],
];

/// A triple's eliminant `f(γ)` by its samples, and how far from identically zero it is.
#[derive(Copy, Clone, Debug)]
pub(super) struct Eliminant {
    /// `f(γ_j)`.
    pub samples: [f64; SAMPLES],
    /// `max_j |f(γ_j)|` over the largest sum of the magnitudes of its two terms: about 1 for a
    /// well-posed triple, rounding-level where `f ≡ 0` (a continuum of solutions).
    pub measure: f64,
}

/// `R(γ) v` for `(cos γ, sin γ) = cs`.
fn rotate(cs: [f64; 2], v: [f64; 2]) -> [f64; 2] {
    [cs[0] * v[0] - cs[1] * v[1], cs[1] * v[0] + cs[0] * v[1]]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// The eliminant of chains `i, j, k` at the orientation with `(cos γ, sin γ) = cs`, and the sum
/// of the magnitudes of its two terms (docs/model.md §10).
///
/// Chain `l` closes when `|C + R c_l − B_l|² = b_l²`. Subtracting chain `i`'s equation from `j`'s
/// and `k`'s leaves two equations linear in `C`, `e_l · C = k_l` with
/// `e_l = 2 (R c_l − R c_i − B_l + B_i)`; by Cramer `det · C = n` with `det = cross(e_j, e_k)`.
/// Putting `C = n / det` into chain `i`'s equation and multiplying by `det²` gives
/// `f = |n + det·u|² − det² b_i²`, `u = R c_i − B_i`: zero at every `γ` where the three chains
/// close (also where `det = 0`, since then a solution needs `n = 0`). `n` has degree 2 and
/// `det` degree 1 in `(cos γ, sin γ)`, so `f` has degree 4 on its face; its degree-4 part cancels,
/// leaving degree 3 (the classic sextic in `tan(γ/2)`).
fn eliminant_at(c: &[Circle; 3], cs: [f64; 2]) -> (f64, f64) {
    let [ci, cj, ck] = c;
    let ri = rotate(cs, ci.attach);
    let row = |cl: &Circle| {
        let rl = rotate(cs, cl.attach);
        let e = [
            2.0 * (rl[0] - ri[0] - cl.elbow[0] + ci.elbow[0]),
            2.0 * (rl[1] - ri[1] - cl.elbow[1] + ci.elbow[1]),
        ];
        // |C + R c − B|² = |C|² + 2 C·(R c − B) + |c|² + |B|² − 2 B·R c.
        let constant = |cc: &Circle, r: [f64; 2]| {
            dot(cc.attach, cc.attach) + dot(cc.elbow, cc.elbow)
                - 2.0 * dot(cc.elbow, r)
                - cc.distal * cc.distal
        };
        (e, constant(ci, ri) - constant(cl, rl))
    };
    let (ej, kj) = row(cj);
    let (ek, kk) = row(ck);
    let det = cross(ej, ek);
    let n = [kj * ek[1] - kk * ej[1], ej[0] * kk - ek[0] * kj];
    let u = [ri[0] - ci.elbow[0], ri[1] - ci.elbow[1]];
    let w = [n[0] + det * u[0], n[1] + det * u[1]];
    let (a, b) = (dot(w, w), det * det * ci.distal * ci.distal);
    (a - b, a + b)
}

/// The eliminant of the triple `c` sampled over the full turn.
pub(super) fn eliminant(c: &[Circle; 3]) -> Eliminant {
    let mut samples = [0.0; SAMPLES];
    let (mut largest, mut scale) = (0.0f64, 0.0f64);
    for (s, cs) in samples.iter_mut().zip(TURN) {
        let (f, magnitude) = eliminant_at(c, cs);
        *s = f;
        largest = largest.max(ComplexField::abs(f));
        scale = scale.max(magnitude);
    }
    let measure = if scale > 0.0 { largest / scale } else { 0.0 };
    Eliminant { samples, measure }
}

/// Every real root `γ` of the eliminant (up to 6), as orientations in `(−π, π]`; `None` if the
/// eigenvalue solver fails for every placement of the pole.
///
/// 1. The Fourier coefficients `c_k`, `k = 0..3`, of `f(γ) = Σ_{|k| ≤ 3} c_k e^{ikγ}` from the
///    samples (a discrete Fourier transform: exact for a polynomial of degree 3 sampled at 8
///    points).
/// 2. The half-angle substitution about a shifted origin `γ0`, `γ = γ0 + 2 atan t`, turns
///    `(1 + t²)³ f` into a real polynomial `g(t)` of degree 6. Its leading coefficient is
///    `f(γ0 + π)`, the value at the substitution's pole, so `γ0 + π` is put at the sample where
///    `|f|` is largest: no root sits at the pole and `g` is well scaled (`|g_6| ≥ rms f`, the
///    other coefficients are at most about 100 times that).
/// 3. The eigenvalues of `g`'s companion matrix (nalgebra's real Schur decomposition) are all
///    six roots in the complex plane, with multiplicity. Each within 1e-4 of the real axis
///    (measured as `|1 − |e^{iφ}||` on the unit circle, where a double root split by rounding
///    lands ~1e-8 away) is returned; the caller polishes it on the full loop equations and drops
///    any that do not close, so the tolerance only decides how much is tried, never what is
///    accepted.
pub(super) fn real_roots(e: &Eliminant, out: &mut [f64; 6]) -> Option<usize> {
    let coeffs = fourier(&e.samples);
    // Try the pole at the largest sample first, then the others by decreasing |f|.
    let mut order: [usize; SAMPLES] = core::array::from_fn(|j| j);
    order.sort_by(|&a, &b| {
        ComplexField::abs(e.samples[b]).total_cmp(&ComplexField::abs(e.samples[a]))
    });
    for &pole in &order {
        if e.samples[pole] == 0.0 {
            break;
        }
        let gamma0 = 2.0 * PI * pole as f64 / SAMPLES as f64 - PI;
        if let Some(count) = roots_about(&coeffs, gamma0, out) {
            return Some(count);
        }
    }
    None
}

/// `c_k = (1/8) Σ_j f_j e^{−ikγ_j}` for `k = 0..3`.
fn fourier(samples: &[f64; SAMPLES]) -> [Complex<f64>; 4] {
    core::array::from_fn(|k| {
        let mut sum = Complex::new(0.0, 0.0);
        for (j, &f) in samples.iter().enumerate() {
            let [c, s] = TURN[(k * j) % SAMPLES];
            sum += Complex::new(f * c, -f * s);
        }
        sum / SAMPLES as f64
    })
}

/// Coefficients (lowest degree first) of `(1 + it)^p (1 − it)^q`, `p + q = 6`.
fn half_angle_power(p: usize) -> [Complex<f64>; 7] {
    let mut poly = [Complex::new(0.0, 0.0); 7];
    poly[0] = Complex::new(1.0, 0.0);
    for factor in 0..6 {
        let lin = if factor < p { Complex::new(0.0, 1.0) } else { Complex::new(0.0, -1.0) };
        for d in (1..7).rev() {
            let carry = poly[d - 1] * lin;
            poly[d] += carry;
        }
    }
    poly
}

/// The real roots of `f` through the substitution about `gamma0`; `None` if Schur fails.
fn roots_about(c: &[Complex<f64>; 4], gamma0: f64, out: &mut [f64; 6]) -> Option<usize> {
    // f(γ0 + φ) = Σ d_k e^{ikφ}, d_k = c_k e^{ikγ0}; e^{ikφ}(1 + t²)³ = (1 + it)^{3+k}(1 − it)^{3−k}.
    let mut g = [0.0f64; 7];
    for (k, ck) in c.iter().enumerate() {
        let (s, co) = ComplexField::sin_cos(k as f64 * gamma0);
        let d = ck * Complex::new(co, s);
        let q = half_angle_power(3 + k);
        // The k and −k terms are complex conjugates for real t: 2 Re for k > 0.
        let weight = if k == 0 { 1.0 } else { 2.0 };
        for (gm, qm) in g.iter_mut().zip(q) {
            *gm += weight * (d * qm).re;
        }
    }
    let lead = g[6];
    if !(lead.is_finite() && lead != 0.0) {
        return None;
    }
    // Companion matrix of the monic t⁶ + Σ (g_m / g_6) t^m: ones below the diagonal, the
    // negated coefficients in the last column.
    let mut m = SMatrix::<f64, 6, 6>::zeros();
    for r in 1..6 {
        m[(r, r - 1)] = 1.0;
    }
    for r in 0..6 {
        m[(r, 5)] = -g[r] / lead;
    }
    let schur = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, 10_000)?;
    let eigen = schur.complex_eigenvalues();
    let mut count = 0;
    for lambda in eigen.iter() {
        if !(lambda.re.is_finite() && lambda.im.is_finite()) {
            return None;
        }
        // z = (1 + iλ)/(1 − iλ) is e^{iφ}; a real mode has |z| = 1.
        let plus = ComplexField::hypot(1.0 - lambda.im, lambda.re);
        let minus = ComplexField::hypot(1.0 + lambda.im, lambda.re);
        let off_circle = ComplexField::abs(plus - minus) / minus.max(plus);
        if off_circle <= 1e-4 {
            out[count] = super::wrap_angle(gamma0 + 2.0 * ComplexField::atan(lambda.re));
            count += 1;
        }
    }
    Some(count)
}
