//! The batch's loops, and the traits between them and the kernels and layouts they run: a result
//! as runs of words ([`Segments`]), one generated function on a pose or on lanes ([`Eval`]), and
//! where its results go ([`Sink`]). The items are `pub` within this private module so that the
//! hidden methods of the public, sealed [`Kernel`](super::kernel::Kernel) and
//! [`Layout`](super::Layout) traits can name them; no user can.

use nalgebra::{SMatrix, SVector};

#[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
use super::simd;
use super::{LengthMismatch, Simd};
#[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
use crate::__private::Lanes;

/// How many poses one step of the portable loop takes.
const LANES: usize = 4;

/// The most `f64` entries one result may have for the portable loop (results with more, such as
/// `J+H` of a robot with more than ten chains and a pose task, take the scalar loop).
const MAX_ENTRIES: usize = 128;

/// A result made of values of `W` (`f64`, or one of the batch's lanes) in at most two contiguous
/// runs: a matrix or an array of matrices is one run, a pair of them two. The lane loops match a
/// result over lanes with the same result over `f64` run by run, since a pair's fields may lie
/// in either order.
///
/// # Safety
/// Each run `(offset, len)` of [`Segments::runs`] is `len` initialised `W`s starting `offset`
/// `W`s into the value, the runs do not overlap and cover every byte, and the runs of a result
/// over lanes and of the same result over `f64` hold the same entries in the same order.
pub unsafe trait Segments<W>: Copy {
    /// `(offset, len)` in `W`s of each run, in the order of the result's fields; an unused
    /// second run has `len` 0.
    fn runs() -> [(usize, usize); 2];

    /// The number of entries (`W`s).
    #[inline(always)]
    fn entries() -> usize {
        let r = Self::runs();
        r[0].1 + r[1].1
    }

    /// The offset in `W`s of entry `e < entries()` in the fields' order: the first run's
    /// entries, then the second's (the order [`Batch`]'s outputs by entry use, whatever order
    /// the compiler laid the fields out in).
    #[inline(always)]
    fn word(e: usize) -> usize {
        let r = Self::runs();
        if e < r[0].1 {
            r[0].0 + e
        } else {
            r[1].0 + e - r[0].1
        }
    }
}

// SAFETY: `SMatrix<W, R, C>` is `ArrayStorage<W, R, C>`, a `[[W; R]; C]` (`repr(C)`), entry
// `(r, c)` at `c R + r` whatever `W` is.
unsafe impl<W: Copy, const R: usize, const C: usize> Segments<W> for SMatrix<W, R, C> {
    fn runs() -> [(usize, usize); 2] {
        [(0, R * C), (0, 0)]
    }
}

// SAFETY: an array of matrices is their runs back to back, without padding.
unsafe impl<W: Copy, const R: usize, const C: usize, const K: usize> Segments<W>
    for [SMatrix<W, R, C>; K]
{
    fn runs() -> [(usize, usize); 2] {
        [(0, R * C * K), (0, 0)]
    }
}

// SAFETY: each field is one run (`A` and `B` are matrices or arrays of them) at its own offset,
// which `offset_of!` gives whatever order the compiler chose; both fields have the alignment of
// `W` and sizes that are multiples of it, so there is no padding.
unsafe impl<W: Copy, A: Segments<W>, B: Segments<W>> Segments<W> for (A, B) {
    fn runs() -> [(usize, usize); 2] {
        // Each field one run: a pair of pairs would need more than two.
        assert!(A::runs()[1].1 == 0 && B::runs()[1].1 == 0, "a field of a pair is one run");
        let w = core::mem::size_of::<W>();
        let a = (core::mem::offset_of!((A, B), 0) / w, A::runs()[0].1);
        let b = (core::mem::offset_of!((A, B), 1) / w, B::runs()[0].1);
        [a, b]
    }
}

/// One generated function as the loops call it: on one pose (the scalar and portable loops) and
/// on the lanes of several (the AVX2 and AVX-512 loops). `#[inline(always)]` (and the generated
/// methods' own) puts the body inside the loop, compiled for the loop's target features.
pub trait Eval<const M: usize, const E: usize> {
    /// The per-pose result.
    type One: Segments<f64>;
    /// The result over lanes: [`Eval::One`] with `V` in place of `f64`.
    #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
    type Many<V: Lanes>: Segments<V>;
    /// Whether [`Simd::Avx512`] evaluates this kernel on eight lanes. Only where it was measured
    /// to pay: a body whose divisions and square roots dominate gains nothing from wider
    /// registers (their throughput per lane is the same from 128 to 512 bits on current x86) and
    /// loses the clock that 512-bit code costs.
    #[cfg_attr(
        not(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64"))),
        allow(dead_code)
    )]
    const WIDE: bool = false;
    /// At the pose `x` with its extra input `e`.
    fn one(&self, x: &SVector<f64, M>, e: &SVector<f64, E>) -> Self::One;
    /// At the poses of the lanes of `x`, with their extra inputs `e`.
    #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
    fn lanes<V: Lanes>(&self, x: &SVector<V, M>, e: &SVector<V, E>) -> Self::Many<V>;
}

/// The extra input of pose `p` (zeros where there is none).
#[inline(always)]
fn extra_at<const E: usize>(extra: &[SVector<f64, E>], p: usize) -> SVector<f64, E> {
    extra.get(p).copied().unwrap_or_else(SVector::zeros)
}

/// Where the loops put their results: one result per pose ([`PerPose`]) or entry by entry
/// ([`Entries`]).
pub trait Sink<T: Segments<f64>> {
    /// Whether the output fits `poses` poses.
    fn check(&self, poses: usize) -> Result<(), LengthMismatch>;

    /// The result `v` of pose `p`.
    fn one(&mut self, p: usize, v: &T);

    /// The results of the poses `p..p + LANES`, lane-major: `scratch[w][l]` is word `w` of
    /// pose `p + l`'s result.
    fn four(&mut self, p: usize, scratch: &[[f64; LANES]]);

    /// The results over lanes `r` of the poses `p..p + V::LANES`.
    ///
    /// # Safety
    /// `U` is `T` with `V` in place of `f64` (the same runs of the same lengths); `p + V::LANES`
    /// is at most the number of poses [`Sink::check`] accepted; the CPU has what `V` and `S`
    /// need.
    #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
    unsafe fn lanes<V: Lanes, S: simd::Transpose<V>, U: Segments<V>>(&mut self, p: usize, r: &U);
}

/// One result per pose, `out[p]` for pose `p`.
pub struct PerPose<'a, T>(pub &'a mut [T]);

impl<T: Segments<f64>> Sink<T> for PerPose<'_, T> {
    fn check(&self, poses: usize) -> Result<(), LengthMismatch> {
        let other = self.0.len();
        (other == poses).then_some(()).ok_or(LengthMismatch { poses, expected: poses, other })
    }

    #[inline(always)]
    fn one(&mut self, p: usize, v: &T) {
        self.0[p] = *v;
    }

    #[inline(always)]
    fn four(&mut self, p: usize, scratch: &[[f64; LANES]]) {
        for (l, slot) in self.0[p..p + LANES].iter_mut().enumerate() {
            let w = (slot as *mut T).cast::<f64>();
            for (e, s) in scratch.iter().enumerate() {
                // SAFETY: `T: Segments<f64>`, so every word of `*slot` is an `f64`, and
                // `scratch` has one row per word (the portable loop's).
                unsafe { w.add(e).write(s[l]) };
            }
        }
    }

    #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
    #[inline(always)]
    unsafe fn lanes<V: Lanes, S: simd::Transpose<V>, U: Segments<V>>(&mut self, p: usize, r: &U) {
        let (many, one) = (U::runs(), T::runs());
        let rows = (r as *const U).cast::<V>();
        // SAFETY: `check` made `self.0` one result per pose, and the caller passes
        // `p + V::LANES` poses at most. (Unchecked: a bounds check here made the four-lane
        // `J+H` and `K` loops keep fewer values in registers, about 8 instructions per pose.)
        let o = unsafe { self.0.get_unchecked_mut(p..p + V::LANES) };
        // SAFETY: run `(from, len)` of `r` is `len` lanes, each `V::LANES` `f64`s (`V: Lanes`),
        // and the same run of every `T` starts `to` `f64`s in (`Segments`); `o` holds `V::LANES`
        // results. The two runs are written out rather than looped over so that, with every
        // offset a constant, the result stays in registers.
        unsafe {
            S::transpose(rows.add(many[0].0), many[0].1, o, one[0].0);
            if many[1].1 > 0 {
                S::transpose(rows.add(many[1].0), many[1].1, o, one[1].0);
            }
        }
    }
}

/// Entry by entry: entry `e` of pose `p` at `out[e · poses + p]`, the entries in the order of
/// [`Segments::word`]. Checked to be `entries · poses` long before any loop writes.
pub struct Entries<'a> {
    /// The output, `entries · poses` long once checked.
    pub out: &'a mut [f64],
    /// The number of poses: the stride from one entry to the next.
    pub poses: usize,
}

impl<T: Segments<f64>> Sink<T> for Entries<'_> {
    fn check(&self, poses: usize) -> Result<(), LengthMismatch> {
        // (Saturating: no slice that long can exist, so a product past `usize::MAX` never fits.)
        let (expected, other) = (T::entries().saturating_mul(poses), self.out.len());
        (other == expected).then_some(()).ok_or(LengthMismatch { poses, expected, other })
    }

    #[inline(always)]
    fn one(&mut self, p: usize, v: &T) {
        let v = (v as *const T).cast::<f64>();
        for e in 0..T::entries() {
            // SAFETY: `T: Segments<f64>`: word `T::word(e)` of `*v` is an initialised `f64`.
            self.out[e * self.poses + p] = unsafe { v.add(T::word(e)).read() };
        }
    }

    #[inline(always)]
    fn four(&mut self, p: usize, scratch: &[[f64; LANES]]) {
        for e in 0..T::entries() {
            self.out[e * self.poses + p..][..LANES].copy_from_slice(&scratch[T::word(e)]);
        }
    }

    #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
    #[inline(always)]
    unsafe fn lanes<V: Lanes, S: simd::Transpose<V>, U: Segments<V>>(&mut self, p: usize, r: &U) {
        let rows = (r as *const U).cast::<V>();
        let out = self.out.as_mut_ptr();
        for e in 0..U::entries() {
            // SAFETY: `check` made `out` `entries · poses` long and the loops pass
            // `p + V::LANES <= poses`, so the `V::LANES` words at `e · poses + p` are in it; row
            // `U::word(e)` of `r` is an initialised `V` (`Segments`), `V::LANES` `f64`s.
            unsafe {
                let to = out.add(e * self.poses + p).cast::<V>();
                to.write_unaligned(rows.add(U::word(e)).read());
            }
        }
    }
}

/// The scalar loop, from pose `from` on.
#[inline(always)]
pub fn scalar<const M: usize, const E: usize, K: Eval<M, E>>(
    poses: &[SVector<f64, M>],
    extra: &[SVector<f64, E>],
    sink: &mut impl Sink<K::One>,
    kernel: &K,
    from: usize,
) {
    for (p, x) in poses.iter().enumerate().skip(from) {
        sink.one(p, &kernel.one(x, &extra_at(extra, p)));
    }
}

/// The portable loop: four inlined evaluations of the scalar body per step, their results moved
/// through a lane-major scratch buffer (entry `e` of the four poses side by side) so that the
/// compiler's superword vectoriser sees four isomorphic bodies ending in four adjacent stores
/// and may pack them into whatever registers the build's target features have.
#[inline(always)]
fn packed<const M: usize, const E: usize, K: Eval<M, E>>(
    poses: &[SVector<f64, M>],
    extra: &[SVector<f64, E>],
    sink: &mut impl Sink<K::One>,
    kernel: &K,
) {
    const L: usize = LANES;
    let entries = K::One::entries();
    if entries > MAX_ENTRIES {
        return scalar(poses, extra, sink, kernel, 0);
    }
    let mut scratch = [[0.0f64; L]; MAX_ENTRIES];
    let zeros = [SVector::<f64, E>::zeros(); L];
    for (c, x) in poses.chunks_exact(L).enumerate() {
        // Every check before the four bodies, so that they are one basic block (the vectoriser
        // works within one).
        let p = c * L;
        let e = if E == 0 { Some(&zeros[..]) } else { extra.get(p..p + L) };
        let (Ok(x), Some(Ok(e))) = (<&[_; L]>::try_from(x), e.map(<&[_; L]>::try_from)) else {
            continue;
        };
        for l in 0..L {
            let v = kernel.one(&x[l], &e[l]);
            let v = (&v as *const K::One).cast::<f64>();
            for (e, s) in scratch[..entries].iter_mut().enumerate() {
                // SAFETY: `K::One: Segments<f64>`, so its `entries` words are initialised `f64`s.
                s[l] = unsafe { v.add(e).read() };
            }
        }
        sink.four(p, &scratch[..entries]);
    }
    scalar(poses, extra, sink, kernel, poses.len() / L * L);
}

/// Runs `kernel` over `poses` and the per-pose `extra` (empty for none) into `sink` on the path
/// `simd`, after checking every length.
///
/// # Safety
/// `simd` is available on this CPU ([`Simd::is_available`]; a [`Batch`](super::Batch) holds
/// only such a path).
#[inline(always)]
pub unsafe fn run<const M: usize, const E: usize, K: Eval<M, E>>(
    simd: Simd,
    poses: &[SVector<f64, M>],
    extra: &[SVector<f64, E>],
    mut sink: impl Sink<K::One>,
    kernel: &K,
) -> Result<(), LengthMismatch> {
    let n = poses.len();
    sink.check(n)?;
    if E > 0 && extra.len() != n {
        return Err(LengthMismatch { poses: n, expected: n, other: extra.len() });
    }
    let sink = &mut sink;
    match simd {
        Simd::Scalar => scalar(poses, extra, sink, kernel, 0),
        Simd::Portable => packed(poses, extra, sink, kernel),
        #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
        // SAFETY: the caller's: the CPU has AVX2 and FMA.
        Simd::Avx2 => unsafe { simd::lanes_avx2(poses, extra, sink, kernel) },
        #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
        // SAFETY: as for `Avx2`, with AVX-512 F, VL and DQ as well.
        Simd::Avx512 if K::WIDE => unsafe { simd::lanes_avx512(poses, extra, sink, kernel) },
        #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
        // SAFETY: a CPU with AVX-512 has AVX2 and FMA too (`is_available` checks them all).
        Simd::Avx512 => unsafe { simd::lanes_avx2(poses, extra, sink, kernel) },
        #[cfg(not(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64"))))]
        Simd::Avx2 | Simd::Avx512 => packed(poses, extra, sink, kernel),
    }
    Ok(())
}
