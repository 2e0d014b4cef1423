//! Helpers used only by generated code. Not part of the public API; may change in any release.
//!
//! They exist so generated bodies read as arithmetic (`__k::sqrt(__t3)`) instead of
//! fully qualified `simba` trait calls, and so one place decides how each operation maps to the
//! scalar type (plain floats, or SIMD lanes).

use crate::Real;

/// The constant `v` as a `T` (splat to every lane for SIMD types).
#[inline(always)]
pub fn c<T: Real>(v: f64) -> T {
    <T as simba::scalar::SupersetOf<f64>>::from_subset(&v)
}

/// `1 / a`.
#[inline(always)]
pub fn recip<T: Real>(a: T) -> T {
    T::one() / a
}

/// `sqrt(a)`; NaN for negative `a` (an unreachable pose).
#[inline(always)]
pub fn sqrt<T: Real>(a: T) -> T {
    a.simd_sqrt()
}

/// `atan2(y, x)` in `(−π, π]`.
#[inline(always)]
pub fn atan2<T: Real>(y: T, x: T) -> T {
    y.simd_atan2(x)
}

/// `sin(a)`.
#[inline(always)]
pub fn sin<T: Real>(a: T) -> T {
    a.simd_sin()
}

/// `cos(a)`.
#[inline(always)]
pub fn cos<T: Real>(a: T) -> T {
    a.simd_cos()
}

/// Stores a fitted parameter into its place (`Parameterized::set_parameters`); a function rather
/// than an assignment so that a place of the wrong type is reported at the user's expression.
#[inline(always)]
pub fn set(place: &mut f64, value: f64) {
    *place = value;
}
