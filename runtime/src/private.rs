//! Helpers used only by generated code. Not part of the public API; may change in any release.
//!
//! They exist so generated bodies read as arithmetic (`__k::sqrt(__t3)`) instead of
//! fully qualified `simba` trait calls, and so one place decides how each operation maps to the
//! scalar type (plain floats, or SIMD lanes).

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::Real;

/// The arithmetic a generated body uses: every [`Real`] (through the blanket impl), and the
/// batch's own SIMD lanes, which are no `Real` (they are not a field type of simba's, only four
/// or eight `f64`s in one register). A body generic over `Arith` is one text that compiles to
/// scalar code for `f64` and to one register-wide instruction per operation for the lanes.
pub trait Arith:
    Copy
    + nalgebra::Scalar
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// `v` in every lane.
    fn constant(v: f64) -> Self;
    /// `1 / self`.
    fn recip(self) -> Self;
    /// `√self`, NaN for a negative value.
    fn sqrt(self) -> Self;
    /// `atan2(self, x)` in `(−π, π]`.
    fn atan2(self, x: Self) -> Self;
    /// `sin(self)`.
    fn sin(self) -> Self;
    /// `cos(self)`.
    fn cos(self) -> Self;
}

impl<T: Real> Arith for T {
    #[inline(always)]
    fn constant(v: f64) -> T {
        <T as simba::scalar::SupersetOf<f64>>::from_subset(&v)
    }
    #[inline(always)]
    fn recip(self) -> T {
        T::one() / self
    }
    #[inline(always)]
    fn sqrt(self) -> T {
        self.simd_sqrt()
    }
    #[inline(always)]
    fn atan2(self, x: T) -> T {
        self.simd_atan2(x)
    }
    #[inline(always)]
    fn sin(self) -> T {
        self.simd_sin()
    }
    #[inline(always)]
    fn cos(self) -> T {
        self.simd_cos()
    }
}

/// The batch's SIMD lanes: [`Arith`] on `LANES` poses side by side, one `f64` per lane.
///
/// # Safety
/// `Self` is `LANES` `f64`s and nothing else (size `8 · LANES`, no padding), lane `l` at byte
/// offset `8 l`: the batch reads and writes results of lanes through that layout.
pub unsafe trait Lanes: Arith {
    /// Poses per value.
    const LANES: usize;
    /// Lane `l` of `f(l)`, for `l < LANES`.
    fn from_fn(f: impl FnMut(usize) -> f64) -> Self;
    /// Lane `l < LANES`.
    fn lane(self, l: usize) -> f64;
    /// Sets lane `l < LANES` to `v`.
    fn set_lane(&mut self, l: usize, v: f64);
}

/// The constant `v` as a `T` (splat to every lane for SIMD types).
#[inline(always)]
pub fn c<T: Arith>(v: f64) -> T {
    T::constant(v)
}

/// `1 / a`.
#[inline(always)]
pub fn recip<T: Arith>(a: T) -> T {
    a.recip()
}

/// `sqrt(a)`; NaN for negative `a` (an unreachable pose).
#[inline(always)]
pub fn sqrt<T: Arith>(a: T) -> T {
    a.sqrt()
}

/// `atan2(y, x)` in `(−π, π]`.
#[inline(always)]
pub fn atan2<T: Arith>(y: T, x: T) -> T {
    y.atan2(x)
}

/// `sin(a)`.
#[inline(always)]
pub fn sin<T: Arith>(a: T) -> T {
    a.sin()
}

/// `cos(a)`.
#[inline(always)]
pub fn cos<T: Arith>(a: T) -> T {
    a.cos()
}

/// Stores a fitted parameter into its place (`Parameterized::set_parameters`); a function rather
/// than an assignment so that a place of the wrong type is reported at the user's expression.
#[inline(always)]
pub fn set(place: &mut f64, value: f64) {
    *place = value;
}
