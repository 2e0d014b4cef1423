//! The paper's geometric method (Sec. 3.2), as docs/model.md §5 reads it ("interpretation A").

use nalgebra::{RealField, SMatrix, SVector};

use super::linear::{min_norm, Qr};
use super::task::poison;

/// The paper's proposed distribution (Sec. 3.2 and Eq. (10) with a geometric `Z`), read as
/// "interpretation A" of docs/model.md §5.
///
/// 1. `ψ_i = π − |φ_i|`; take the chains `h` and `l` with the largest and the smallest `ψ_i`
///    (ties: the lowest index) and the virtual interior angle `ψ_v = (ψ_h + ψ_l) / 2` (the
///    paper's `ψ_virtual = (ψ_max + ψ_min)/2`).
/// 2. Build a virtual Jacobian `J_v`: for `i ∈ {h, l}` rotate the distal direction about `B_i`,
///    keeping the elbow side, so that the interior angle becomes `ψ_v`:
///    `φ_v,i = sign(φ_i)(π − ψ_v)`, `s_v,i = rot(φ_v,i) u_i`, `r_v,i = a_i sin φ_v,i`, and row
///    `i` of `J_v` is `s_v,iᵀ / r_v,i`; the other rows are those of `J`.
/// 3. `τ_v = J_v (J_vᵀJ_v)⁻¹ F` (the virtual geometry's minimum-norm torques) is the paper's
///    arbitrary vector `Z`, and `τ = τ_m + (I − J(JᵀJ)⁻¹Jᵀ) τ_v` (Eq. (10)).
///
/// The projection is evaluated on the Householder QR factors of `J` (`Q [0; (Qᵀτ_v)_{2..}]`, so
/// it is exactly `0` for `N = 2`, where the method returns `J⁻ᵀF` like every other), and the sum
/// is refined once on the residual, `τ += Q₁R⁻ᵀ(F − Jᵀτ)` (docs/model.md §5): a large `τ_v`
/// (a virtual geometry close to singular) cannot unbalance `F` beyond the rounding of `Jᵀτ`
/// itself. [`distribute`](super::distribute) certifies the result against
/// [`BALANCE_TOLERANCE`](super::BALANCE_TOLERANCE).
///
/// It optimises nothing exactly: the paper's aim is a smaller `max|τ_i|` than minimum norm
/// (Eq. (17)). Where all `ψ_i` are equal it returns `τ_m` (bit for bit).
///
/// On the reference robot R0 (docs/model.md §6) it is not better than minimum norm: on both of
/// the paper's paths its peak `max|τ_i|` is above that of minimum norm, and further above those
/// of [`paper_weighted`](super::kernel::paper_weighted) and the exact [`min_max`](super::kernel::min_max) (the
/// README's table gives the numbers). The paper reports the opposite ordering for its own
/// geometry; its virtual geometry is not fully specified, and this is the project's reading of
/// it, kept for comparison.
///
/// The project keeps three other readings of Sec. 3.2 for comparison: [`GeometricReading`] and
/// [`geometric_reading`] (this function is its [`A`](GeometricReading::A)).
///
/// Inputs per chain: `phi` the signed deviation angles `φ_i` (rad,
/// [`deviation_angles`](crate::ParallelRobot::deviation_angles)), `u` the proximal directions
/// `u_i = (B_i − A_i)/a_i` (unit), `a` the proximal lengths (mm). Units: `J` in 1/mm, `F` in N,
/// `τ` in N·mm.
///
/// Unlike the other methods this one branches (to pick the two chains), so it is generic over
/// scalar `RealField` types (`f32`, `f64`) rather than SIMD lanes.
///
/// # Panics
/// Never; non-finite at a singular pose (real or virtual: `φ_v,i = 0` needs `ψ_v = π`), and NaN
/// everywhere when any input entry is NaN or infinite.
pub fn geometric<T: RealField + Copy, const N: usize>(
    j: &SMatrix<T, N, 2>,
    f: &SVector<T, 2>,
    phi: &SVector<T, N>,
    u: &[SVector<T, 2>; N],
    a: &SVector<T, N>,
) -> SVector<T, N> {
    geometric_reading(j, f, phi, u, a, GeometricReading::A)
}

/// A reading of the paper's Sec. 3.2, which leaves the virtual geometry open to more than one
/// interpretation (docs/model.md §5). Every reading picks the same two chains `h`, `l` (largest
/// and smallest `ψ_i = π − |φ_i|`, ties: the lowest index) and the same virtual interior angle
/// `ψ_v = (ψ_h + ψ_l)/2`, and returns `τ = τ_m + N Z` with `N = I − J(JᵀJ)⁻¹Jᵀ`, so every
/// reading balances the load; they differ in the arbitrary vector `Z` (N·mm).
///
/// [`A`](GeometricReading::A) is the default ([`geometric`]): it is the only reading in which
/// the paper's "virtual Jacobian" is a Jacobian of a geometry (the two chains' distal lines
/// rotated, the others kept) and `Z` its minimum-norm solution, with nothing added that the
/// paper does not state; the others are kept to show how much the numbers depend on the reading.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum GeometricReading {
    /// Interpretation A: the distal directions of `h` and `l` rotated to `ψ_v`, `Z = τ_v` the
    /// minimum-norm torques of that virtual Jacobian.
    A,
    /// "All chains": every chain's distal direction rotated to `ψ_v` (not only `h` and `l`),
    /// then `Z = τ_v` as in A.
    AllChains,
    /// "Line forces kept": the minimum-norm line forces `f_i = τ_m,i / r_i` (N, `r_i = a_i sin φ_i`
    /// the real moment arm, mm) are kept and applied at the virtual arm
    /// `r_v,i = a_i sin φ_v,i`, `φ_v,i = sign(φ_i)(π − ψ_v)`, of `h` and `l`:
    /// `Z_i = f_i r_v,i` there and `Z_i = τ_m,i` for the other chains.
    LineForces,
    /// "Mean arm": as [`LineForces`](GeometricReading::LineForces) with the virtual arm of `h`
    /// and `l` the mean of their real arms, `r_v,i = sign(r_i)(|r_h| + |r_l|)/2` (mm).
    MeanArm,
}

impl GeometricReading {
    /// Every reading, the default first.
    pub const ALL: [GeometricReading; 4] = [
        GeometricReading::A,
        GeometricReading::AllChains,
        GeometricReading::LineForces,
        GeometricReading::MeanArm,
    ];

    /// A short lower-case name (`"A"`, `"all chains"`, `"line forces kept"`, `"mean arm"`).
    pub fn name(self) -> &'static str {
        match self {
            GeometricReading::A => "A",
            GeometricReading::AllChains => "all chains",
            GeometricReading::LineForces => "line forces kept",
            GeometricReading::MeanArm => "mean arm",
        }
    }
}

/// The two chains the geometric method selects: `(h, l)`, the largest and the smallest
/// `ψ_i = π − |φ_i|` (rad), ties to the lowest index.
pub fn geometric_selection<T: RealField + Copy, const N: usize>(
    phi: &SVector<T, N>,
) -> (usize, usize) {
    let psi = phi.map(|p| T::pi() - p.abs());
    let (mut high, mut low) = (0, 0);
    for i in 1..N {
        if psi[i] > psi[high] {
            high = i;
        }
        if psi[i] < psi[low] {
            low = i;
        }
    }
    (high, low)
}

/// The geometric method under one of its [`GeometricReading`]s (inputs, units, rounding and
/// failure modes as [`geometric`], which is the [`A`](GeometricReading::A) reading).
///
/// Where all `ψ_i` are equal every reading returns `τ_m` (bit for bit).
///
/// # Panics
/// Never; non-finite at a singular pose (real or virtual), NaN everywhere when any input entry
/// is NaN or infinite.
pub fn geometric_reading<T: RealField + Copy, const N: usize>(
    j: &SMatrix<T, N, 2>,
    f: &SVector<T, 2>,
    phi: &SVector<T, N>,
    u: &[SVector<T, 2>; N],
    a: &SVector<T, N>,
    reading: GeometricReading,
) -> SVector<T, N> {
    let bad = poison(j)
        + poison(f)
        + poison(phi)
        + poison(a)
        + u.iter().fold(T::zero(), |acc, u| acc + poison(u));
    let psi = phi.map(|p| T::pi() - p.abs());
    let (high, low) = geometric_selection(phi);
    let qr = Qr::new(j);
    let tau_m = qr.min_norm(j, f);
    if psi[high] == psi[low] {
        return tau_m.add_scalar(bad);
    }
    let two = T::one() + T::one();
    let psi_v = (psi[high] + psi[low]) / two;
    let z = match reading {
        GeometricReading::A | GeometricReading::AllChains => {
            let mut virtual_j = *j;
            for i in 0..N {
                if reading == GeometricReading::A && i != high && i != low {
                    continue;
                }
                let phi_v = (T::pi() - psi_v).copysign(phi[i]);
                let (sin, cos) = phi_v.sin_cos();
                let s = SVector::<T, 2>::new(
                    cos * u[i][0] - sin * u[i][1],
                    sin * u[i][0] + cos * u[i][1],
                );
                let r = a[i] * sin;
                virtual_j[(i, 0)] = s[0] / r;
                virtual_j[(i, 1)] = s[1] / r;
            }
            min_norm(&virtual_j, f)
        }
        GeometricReading::LineForces | GeometricReading::MeanArm => {
            let r = SVector::<T, N>::from_fn(|i, _| a[i] * phi[i].sin());
            let mean = (r[high].abs() + r[low].abs()) / two;
            let mut z = tau_m;
            for i in [high, low] {
                let r_v = if reading == GeometricReading::LineForces {
                    a[i] * (T::pi() - psi_v).copysign(phi[i]).sin()
                } else {
                    mean.copysign(r[i])
                };
                z[i] = tau_m[i] / r[i] * r_v;
            }
            z
        }
    };
    qr.refine(j, f, tau_m + qr.project_null(&z)).add_scalar(bad)
}
