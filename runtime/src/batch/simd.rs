//! The batch's SIMD lanes: four `f64`s in a 256-bit register, eight in a 512-bit one.
//!
//! A generated body evaluated on these types is one register-wide instruction per operation, in
//! the body's own order: the compiler has no packing to choose, so the code is the same in every
//! build (with or without `-C target-cpu=native`). Each operation is the IEEE operation the
//! scalar body performs on each lane (`vaddpd` is four `addsd`, `vsqrtpd` four `sqrtsd`, negation
//! flips the sign bit as `-x` does), and `atan2`, `sin` and `cos` call the scalar functions lane
//! by lane, so a lane's result is the scalar result bit for bit.
//!
//! The arithmetic is AVX (AVX-512F for [`F64x8`]) instructions behind `#[inline(always)]`
//! operators: values of these types exist only inside the batch's functions compiled for those
//! features, into which every operation is inlined. Formatting, comparison and lane access use
//! plain memory and run anywhere.

#[cfg(target_arch = "x86")]
use core::arch::x86::*;
#[cfg(target_arch = "x86_64")]
use core::arch::x86_64::*;
use core::fmt;
use core::ops::{Add, Div, Mul, Neg, Sub};

use nalgebra::SVector;

use super::loops::{scalar, Eval, Sink};
use crate::__private::{Arith, Lanes};

/// The four arithmetic operators of a lane type, each one intrinsic.
macro_rules! binary {
    ($name:ident: $($trait:ident $method:ident $op:ident),*) => {$(
        impl $trait for $name {
            type Output = $name;
            #[inline(always)]
            fn $method(self, b: $name) -> $name {
                // SAFETY: see the module documentation: only reached with the features enabled.
                $name(unsafe { $op(self.0, b.0) })
            }
        }
    )*};
}

macro_rules! lanes {
    ($(#[$doc:meta])* $name:ident($reg:ty, $n:literal): $set1:ident, $add:ident, $sub:ident,
     $mul:ident, $div:ident, $sqrt:ident, $xor:ident) => {
        $(#[$doc])*
        #[derive(Copy, Clone)]
        #[repr(transparent)]
        pub struct $name(pub $reg);

        impl $name {
            /// The lanes as an array (a bit copy).
            #[inline(always)]
            pub fn to_array(self) -> [f64; $n] {
                // SAFETY: the register is `$n` `f64`s; every bit pattern is an `f64`.
                unsafe { core::mem::transmute::<$reg, [f64; $n]>(self.0) }
            }

            /// The lanes of an array (a bit copy).
            #[inline(always)]
            pub fn from_array(a: [f64; $n]) -> $name {
                // SAFETY: as in `to_array`.
                $name(unsafe { core::mem::transmute::<[f64; $n], $reg>(a) })
            }

            /// `f` lane by lane.
            #[inline(always)]
            fn map(self, f: impl Fn(f64) -> f64) -> $name {
                $name::from_array(self.to_array().map(f))
            }
        }

        impl fmt::Debug for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                self.to_array().fmt(f)
            }
        }

        impl PartialEq for $name {
            fn eq(&self, other: &$name) -> bool {
                self.to_array() == other.to_array()
            }
        }

        binary!($name: Add add $add, Sub sub $sub, Mul mul $mul, Div div $div);

        impl Neg for $name {
            type Output = $name;
            #[inline(always)]
            fn neg(self) -> $name {
                // SAFETY: as for the operators. Flipping the sign bit is what `-x` does to an `f64`.
                $name(unsafe { $xor(self.0, $set1(-0.0)) })
            }
        }

        impl Arith for $name {
            #[inline(always)]
            fn constant(v: f64) -> $name {
                // SAFETY: as for the operators.
                $name(unsafe { $set1(v) })
            }
            #[inline(always)]
            fn recip(self) -> $name {
                $name::constant(1.0) / self
            }
            #[inline(always)]
            fn sqrt(self) -> $name {
                // SAFETY: as for the operators.
                $name(unsafe { $sqrt(self.0) })
            }
            #[inline(always)]
            fn atan2(self, x: $name) -> $name {
                let (y, x) = (self.to_array(), x.to_array());
                $name::from_array(core::array::from_fn(|l| <f64 as Arith>::atan2(y[l], x[l])))
            }
            #[inline(always)]
            fn sin(self) -> $name {
                self.map(<f64 as Arith>::sin)
            }
            #[inline(always)]
            fn cos(self) -> $name {
                self.map(<f64 as Arith>::cos)
            }
        }

        // SAFETY: `repr(transparent)` over a register of `$n` `f64`s, lane `l` at offset `8 l`.
        unsafe impl Lanes for $name {
            const LANES: usize = $n;
            #[inline(always)]
            fn from_fn(f: impl FnMut(usize) -> f64) -> $name {
                $name::from_array(core::array::from_fn(f))
            }
            #[inline(always)]
            fn lane(self, l: usize) -> f64 {
                self.to_array()[l]
            }
            #[inline(always)]
            fn set_lane(&mut self, l: usize, v: f64) {
                let mut a = self.to_array();
                a[l] = v;
                *self = $name::from_array(a);
            }
        }
    };
}

lanes! {
    /// Four poses in a 256-bit register (AVX).
    F64x4(__m256d, 4): _mm256_set1_pd, _mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd,
        _mm256_div_pd, _mm256_sqrt_pd, _mm256_xor_pd
}

lanes! {
    /// Eight poses in a 512-bit register (AVX-512F; AVX-512DQ for the sign flip).
    F64x8(__m512d, 8): _mm512_set1_pd, _mm512_add_pd, _mm512_sub_pd, _mm512_mul_pd,
        _mm512_div_pd, _mm512_sqrt_pd, _mm512_xor_pd
}

/// Moves results over lanes into per-pose results: `len` lanes values `rows[e]` (entry `e` of
/// every pose) into words `to + e` of `out[l]` for every lane `l`.
pub(super) trait Transpose<V> {
    /// # Safety
    /// `rows` points to `len` values; `out` has `LANES` elements, each with `to + len` `f64`
    /// words; the CPU has the type's features.
    unsafe fn transpose<O>(rows: *const V, len: usize, out: &mut [O], to: usize);

    /// The inputs of `LANES` poses as one input over lanes.
    ///
    /// # Safety
    /// `x` holds `LANES` inputs (or any number for `M = 0`); the CPU has the type's features.
    unsafe fn gather<const M: usize>(x: &[SVector<f64, M>]) -> SVector<V, M>;
}

/// [`Transpose::gather`] one load per entry and lane. The loads are volatile so that the
/// compiler cannot merge them into a gather instruction (slower than the loads, yet chosen under
/// some CPU tunings).
#[inline(always)]
fn gather_each<V: Lanes, const M: usize>(x: &[SVector<f64, M>]) -> SVector<V, M> {
    // SAFETY: a reference is valid for reads.
    SVector::from_fn(|i, _| V::from_fn(|l| unsafe { core::ptr::read_volatile(&x[l][i]) }))
}

/// The words of `out`'s elements from `to` on, one pointer per lane.
#[inline(always)]
fn words<O, const L: usize>(out: &mut [O], to: usize) -> [*mut f64; L] {
    let base = out.as_mut_ptr();
    // SAFETY (of the pointer arithmetic): `out` has `L` elements (the callers' contract), each
    // with at least `to` words.
    core::array::from_fn(|l| unsafe { base.add(l).cast::<f64>().add(to) })
}

/// Four lanes: 4×4 transposes in 256-bit registers, then pairs and single entries.
pub(super) struct Four;

/// `t[k]` (entry `e + k` of four poses) as four per-pose stores of four words at `e`.
///
/// # Safety
/// AVX; each `w[l]` has words `e..e + 4`.
#[inline(always)]
unsafe fn block4(t: [__m256d; 4], w: &[*mut f64; 4], e: usize) {
    // SAFETY: the caller's contract.
    unsafe {
        let (a0, a1) = (_mm256_unpacklo_pd(t[0], t[1]), _mm256_unpackhi_pd(t[0], t[1]));
        let (a2, a3) = (_mm256_unpacklo_pd(t[2], t[3]), _mm256_unpackhi_pd(t[2], t[3]));
        _mm256_storeu_pd(w[0].add(e), _mm256_permute2f128_pd(a0, a2, 0x20));
        _mm256_storeu_pd(w[1].add(e), _mm256_permute2f128_pd(a1, a3, 0x20));
        _mm256_storeu_pd(w[2].add(e), _mm256_permute2f128_pd(a0, a2, 0x31));
        _mm256_storeu_pd(w[3].add(e), _mm256_permute2f128_pd(a1, a3, 0x31));
    }
}

/// `t[k]` (entry `e + k` of four poses, `k < 2`) as four per-pose stores of two words at `e`.
///
/// # Safety
/// AVX; each `w[l]` has words `e..e + 2`.
#[inline(always)]
unsafe fn pair4(t: [__m256d; 2], w: &[*mut f64; 4], e: usize) {
    // SAFETY: the caller's contract.
    unsafe {
        let (lo, hi) = (_mm256_unpacklo_pd(t[0], t[1]), _mm256_unpackhi_pd(t[0], t[1]));
        _mm_storeu_pd(w[0].add(e), _mm256_castpd256_pd128(lo));
        _mm_storeu_pd(w[1].add(e), _mm256_castpd256_pd128(hi));
        _mm_storeu_pd(w[2].add(e), _mm256_extractf128_pd(lo, 1));
        _mm_storeu_pd(w[3].add(e), _mm256_extractf128_pd(hi, 1));
    }
}

impl Transpose<F64x4> for Four {
    /// Two-coordinate poses (the point task) in two loads and four shuffles.
    #[inline(always)]
    unsafe fn gather<const M: usize>(x: &[SVector<f64, M>]) -> SVector<F64x4, M> {
        if M != 2 {
            return gather_each(x);
        }
        let p = x.as_ptr().cast::<f64>();
        // SAFETY: four poses of two `f64`s are eight consecutive `f64`s; AVX2 (the caller's).
        let (a, b) = unsafe {
            // [x0 y0 x1 y1] and [x2 y2 x3 y3] into [x0 x2 x1 x3] and [y0 y2 y1 y3], reordered.
            let (a, b) = (_mm256_loadu_pd(p), _mm256_loadu_pd(p.add(4)));
            let (lo, hi) = (_mm256_unpacklo_pd(a, b), _mm256_unpackhi_pd(a, b));
            (_mm256_permute4x64_pd(lo, 0b11_01_10_00), _mm256_permute4x64_pd(hi, 0b11_01_10_00))
        };
        SVector::from_fn(|i, _| F64x4(if i == 0 { a } else { b }))
    }

    #[inline(always)]
    unsafe fn transpose<O>(rows: *const F64x4, len: usize, out: &mut [O], to: usize) {
        let w = words::<O, 4>(out, to);
        // SAFETY: `rows` has `len` values; the stores stay within words `to..to + len`.
        unsafe {
            let row = |e: usize| (*rows.add(e)).0;
            let mut e = 0;
            while e + 4 <= len {
                block4([row(e), row(e + 1), row(e + 2), row(e + 3)], &w, e);
                e += 4;
            }
            if e + 2 <= len {
                pair4([row(e), row(e + 1)], &w, e);
                e += 2;
            }
            if e < len {
                let v = (*rows.add(e)).to_array();
                for (w, v) in w.iter().zip(v) {
                    w.add(e).write(v);
                }
            }
        }
    }
}

/// Eight lanes: 8×8 transposes in 512-bit registers, then the 256-bit halves as [`Four`] does.
pub(super) struct Eight;

/// `t[k]` (entry `e + k` of eight poses) as eight per-pose stores of eight words at `e`.
///
/// # Safety
/// AVX-512F; each `w[l]` has words `e..e + 8`.
#[inline(always)]
unsafe fn block8(t: [__m512d; 8], w: &[*mut f64; 8], e: usize) {
    // SAFETY: the caller's contract.
    unsafe {
        // Pairs of entries within each 128-bit chunk, then chunks of two sources, then of two
        // of those: three rounds of eight shuffles.
        let a: [__m512d; 8] = core::array::from_fn(|k| {
            let (x, y) = (t[k & !1], t[k | 1]);
            if k % 2 == 0 {
                _mm512_unpacklo_pd(x, y)
            } else {
                _mm512_unpackhi_pd(x, y)
            }
        });
        let b: [__m512d; 8] = core::array::from_fn(|k| {
            let (x, y) = match k / 2 {
                0 => (a[0], a[2]),
                1 => (a[1], a[3]),
                2 => (a[4], a[6]),
                _ => (a[5], a[7]),
            };
            if k % 2 == 0 {
                _mm512_shuffle_f64x2(x, y, 0b10_00_10_00)
            } else {
                _mm512_shuffle_f64x2(x, y, 0b11_01_11_01)
            }
        });
        // `b[2 i + h]` holds entries `e..e + 4` of the poses `i + 2 h` and `i + 2 h + 4`... in
        // chunks: pose `l` comes from `b[2 (l % 2) + (l / 2) % 2]` and its partner four apart.
        for l in 0..4 {
            let (x, y) = (b[2 * (l % 2) + (l / 2) % 2], b[4 + 2 * (l % 2) + (l / 2) % 2]);
            _mm512_storeu_pd(w[l].add(e), _mm512_shuffle_f64x2(x, y, 0b10_00_10_00));
            _mm512_storeu_pd(w[l + 4].add(e), _mm512_shuffle_f64x2(x, y, 0b11_01_11_01));
        }
    }
}

impl Transpose<F64x8> for Eight {
    /// Two-coordinate poses (the point task) in two loads and two two-source permutes.
    #[inline(always)]
    unsafe fn gather<const M: usize>(x: &[SVector<f64, M>]) -> SVector<F64x8, M> {
        if M != 2 {
            return gather_each(x);
        }
        let p = x.as_ptr().cast::<f64>();
        // SAFETY: eight poses of two `f64`s are sixteen consecutive `f64`s; AVX-512F.
        let (a, b) = unsafe {
            let (a, b) = (_mm512_loadu_pd(p), _mm512_loadu_pd(p.add(8)));
            let even = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0);
            let odd = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
            (_mm512_permutex2var_pd(a, even, b), _mm512_permutex2var_pd(a, odd, b))
        };
        SVector::from_fn(|i, _| F64x8(if i == 0 { a } else { b }))
    }

    #[inline(always)]
    unsafe fn transpose<O>(rows: *const F64x8, len: usize, out: &mut [O], to: usize) {
        let w = words::<O, 8>(out, to);
        let (lo, hi) = ([w[0], w[1], w[2], w[3]], [w[4], w[5], w[6], w[7]]);
        // SAFETY: `rows` has `len` values; the stores stay within words `to..to + len`.
        unsafe {
            let row = |e: usize| (*rows.add(e)).0;
            let half = |e: usize, h: i32| {
                if h == 0 {
                    _mm512_castpd512_pd256(row(e))
                } else {
                    _mm512_extractf64x4_pd(row(e), 1)
                }
            };
            let mut e = 0;
            while e + 8 <= len {
                block8(core::array::from_fn(|k| row(e + k)), &w, e);
                e += 8;
            }
            if e + 4 <= len {
                block4(core::array::from_fn(|k| half(e + k, 0)), &lo, e);
                block4(core::array::from_fn(|k| half(e + k, 1)), &hi, e);
                e += 4;
            }
            if e + 2 <= len {
                pair4([half(e, 0), half(e + 1, 0)], &lo, e);
                pair4([half(e, 1), half(e + 1, 1)], &hi, e);
                e += 2;
            }
            if e < len {
                let v = (*rows.add(e)).to_array();
                for (w, v) in w.iter().zip(v) {
                    w.add(e).write(v);
                }
            }
        }
    }
}

/// The AVX2 and AVX-512 loops: `V::LANES` poses per step through the kernel's body on lanes, the
/// results handed to the sink (per pose through the [`Transpose`]s, or by entry as they are).
///
/// # Safety
/// The CPU must have what `V`'s operations and `S` need (the caller's target features).
#[inline(always)]
unsafe fn lanes<V: Lanes, const M: usize, const E: usize, K: Eval<M, E>, S: Transpose<V>>(
    poses: &[SVector<f64, M>],
    extra: &[SVector<f64, E>],
    sink: &mut impl Sink<K::One>,
    kernel: &K,
) {
    let n = V::LANES;
    for (g, x) in poses.chunks_exact(n).enumerate() {
        let p = g * n;
        let Some(e) = extra.get(p..p + n).or((E == 0).then_some(&[][..])) else {
            continue;
        };
        // SAFETY: `x` and `e` hold `n` poses (or none, for `E = 0`); the caller's features.
        unsafe {
            let (x, e) = (S::gather(x), S::gather(e));
            sink.lanes::<V, S, K::Many<V>>(p, &kernel.lanes(&x, &e));
        }
    }
    scalar(poses, extra, sink, kernel, poses.len() / n * n);
}

/// [`lanes()`] on four lanes compiled for AVX2 and FMA.
///
/// # Safety
/// The CPU must have AVX2 and FMA ([`Simd::Avx2`](super::Simd::Avx2)`.is_available()`).
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn lanes_avx2<const M: usize, const E: usize, K: Eval<M, E>>(
    poses: &[SVector<f64, M>],
    extra: &[SVector<f64, E>],
    sink: &mut impl Sink<K::One>,
    kernel: &K,
) {
    // SAFETY: `F64x4` and its transposes need AVX, which this function has.
    unsafe { lanes::<F64x4, M, E, K, Four>(poses, extra, sink, kernel) }
}

/// [`lanes()`] on eight lanes compiled for AVX-512 besides AVX2 and FMA.
///
/// # Safety
/// The CPU must have AVX-512 F, VL and DQ, AVX2 and FMA ([`Simd::Avx512`](super::Simd::Avx512)`.is_available()`).
#[target_feature(enable = "avx512f,avx512vl,avx512dq,avx2,fma")]
pub(super) unsafe fn lanes_avx512<const M: usize, const E: usize, K: Eval<M, E>>(
    poses: &[SVector<f64, M>],
    extra: &[SVector<f64, E>],
    sink: &mut impl Sink<K::One>,
    kernel: &K,
) {
    // SAFETY: `F64x8` and its transposes need AVX-512 F and DQ, which this function has.
    unsafe { lanes::<F64x8, M, E, K, Eight>(poses, extra, sink, kernel) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Entry `e` of lane `l`, distinct for every pair.
    fn value(e: usize, l: usize) -> f64 {
        (100 * e + l) as f64 + 0.25
    }

    /// Every run length up to 20 entries (whole blocks, pairs and single entries) at every
    /// offset up to 3 words: each word lands in its lane's result, and no other word is written.
    fn transposes<V: Lanes, S: Transpose<V>>() {
        let n = V::LANES;
        for len in 0..=20 {
            for to in 0..4 {
                let rows: Vec<V> = (0..len).map(|e| V::from_fn(|l| value(e, l))).collect();
                let mut out = vec![[-1.0f64; 24]; n];
                // SAFETY: the caller checked the CPU; `out` has `n` results of 24 words.
                unsafe { S::transpose(rows.as_ptr(), len, &mut out, to) };
                for (l, o) in out.iter().enumerate() {
                    for (w, &got) in o.iter().enumerate() {
                        let want =
                            if (to..to + len).contains(&w) { value(w - to, l) } else { -1.0 };
                        assert_eq!(got, want, "lane {l}, word {w}, len {len}, to {to}");
                    }
                }
            }
        }
    }

    /// Inputs of one, two and three coordinates into lanes.
    fn gathers<V: Lanes, S: Transpose<V>>() {
        fn check<V: Lanes, S: Transpose<V>, const M: usize>() {
            let x: Vec<SVector<f64, M>> =
                (0..V::LANES).map(|l| SVector::from_fn(|i, _| value(i, l))).collect();
            // SAFETY: the caller checked the CPU; `x` holds `LANES` poses.
            let g = unsafe { S::gather(&x) };
            for i in 0..M {
                for l in 0..V::LANES {
                    assert_eq!(g[i].lane(l), value(i, l), "M = {M}, coordinate {i}, lane {l}");
                }
            }
        }
        check::<V, S, 1>();
        check::<V, S, 2>();
        check::<V, S, 3>();
    }

    #[test]
    fn four_lanes_move_every_entry_to_its_pose() {
        if std::arch::is_x86_feature_detected!("avx2") {
            transposes::<F64x4, Four>();
            gathers::<F64x4, Four>();
        }
    }

    #[test]
    fn eight_lanes_move_every_entry_to_its_pose() {
        if std::arch::is_x86_feature_detected!("avx512f")
            && std::arch::is_x86_feature_detected!("avx512dq")
        {
            transposes::<F64x8, Eight>();
            gathers::<F64x8, Eight>();
        }
    }
}
