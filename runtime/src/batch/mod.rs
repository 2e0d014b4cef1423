//! Slices of poses at once, on the widest SIMD lanes the CPU offers, chosen at run time.
//!
//! A [`Batch`] evaluates a generated function at several poses side by side. On x86 with AVX2
//! (detected at run time, so without `RUSTFLAGS`) the generated body runs on four-lane values,
//! each operation one 256-bit instruction for four poses (one `vsqrtpd` for a chain's square
//! root at four poses); where the CPU has AVX-512, the stiffness takes eight poses at once in
//! 512-bit registers ([`Simd::Avx512`]). The derive emits each batched function's body once,
//! generic over its number type, so the scalar method and the lanes run the same text. The
//! instructions are written out rather than left to the compiler's vectoriser, which makes the
//! code the same in every build: `-C target-cpu=native` changes the scheduling, not the shape.
//! [`Simd::Portable`] is a four-pose loop over the scalar body that the vectoriser may pack
//! with the build's own target features, and [`Simd::Scalar`] one pose at a time.
//!
//! Every path computes the same IEEE operations in the same order on each pose (a lane
//! operation is the scalar operation on each lane, nothing is reassociated, and Rust never
//! contracts a multiply and an add into an FMA), and calls the same libm for `atan2`, `sin` and
//! `cos`, lane by lane, so every path gives the scalar results bit for bit.
//!
//! A plain loop over the scalar method into a slice is the thing to compare with: with nothing
//! between two calls the compiler overlaps them, and on x86-64 it may already pack two poses
//! per 128-bit register. The batch gains most over that where a body is long and its results
//! are few (the stiffness: four entries per pose), and least where its results are many
//! (`J` and `H`, eighteen per pose for the point task, each moved from lanes into its pose's
//! matrices) or its body is short (`J`). The README's performance section has the measured
//! times of all three.
//!
//! # Outputs by entry
//!
//! Moving four poses' results from lanes into four matrices takes shuffles, which compete with
//! the arithmetic for the same execution port. The `*_by_entry` functions skip them: they store
//! each entry of every pose contiguously (a structure of arrays), entry `e` of pose `p` at
//! `out[e · poses.len() + p]`, so that one lane value is one store. The entries of a result are
//! numbered as its matrices store them, column by column (nalgebra's order), and for `J` and `H`
//! the entries of `J` come first, then those of `H_0`, `H_1`, …. This is the layout to pick when
//! the results feed another batch computation, a plot or a columnar file rather than per-pose
//! matrix code; the values are the same bit for bit.
//!
//! ```
//! use kinegen::batch::Batch;
//! use kinegen::nalgebra::Vector2;
//! use kinegen::reference::R0;
//! use kinegen::ParallelRobot;
//!
//! let poses: Vec<Vector2<f64>> = (0..10).map(|k| Vector2::new(180.0 + k as f64, 110.0)).collect();
//! let n = poses.len();
//! let mut jh = vec![0.0; 3 * 2 * 3 * n]; // J and H_0, H_1: 18 entries per pose
//! Batch::new().jacobians_and_hessians_by_entry(&R0, &poses, &mut jh)?;
//! let (j, h) = R0.jacobian_and_hessian(&poses[4]);
//! // `J[(2, 1)]` is entry 1 · 3 + 2 = 5; `H_1[(0, 1)]` is entry 2 · 6 + 1 · 3 + 0 = 15.
//! assert_eq!(jh[5 * n + 4], j[(2, 1)]);
//! assert_eq!(jh[15 * n + 4], h[1][(0, 1)]);
//! # Ok::<(), kinegen::batch::LengthMismatch>(())
//! ```
//!
//! Results go into caller-provided slices: the loops do not allocate. A pose that is unreachable
//! or singular gives non-finite entries in its own output only, as for the scalar functions.
//! Run-time detection needs the `std` feature; without it [`Simd::Avx2`] is not available and
//! [`Batch::new`] takes the portable path. A robot whose `ParallelRobot` implementation is
//! written by hand runs on the lanes too, one lane at a time through its scalar methods.
//!
//! ```
//! use kinegen::batch::{Batch, Simd};
//! use kinegen::nalgebra::{Matrix3x2, Vector2};
//! use kinegen::reference::R0;
//! use kinegen::ParallelRobot;
//!
//! let poses: Vec<Vector2<f64>> = (0..10).map(|k| Vector2::new(180.0 + k as f64, 110.0)).collect();
//! let mut j = vec![Matrix3x2::zeros(); poses.len()];
//! Batch::new().jacobians(&R0, &poses, &mut j)?;
//! assert_eq!(j[3], R0.jacobian(&poses[3]));
//! // The portable path, whatever the CPU:
//! Batch::forced(Simd::Portable).unwrap().jacobians(&R0, &poses, &mut j)?;
//! # Ok::<(), kinegen::batch::LengthMismatch>(())
//! ```

use core::fmt;

use nalgebra::{SMatrix, SVector};

use crate::ParallelRobot;

#[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
mod simd;

#[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
use crate::__private::Lanes;

/// How many poses one step of the portable loop takes.
const LANES: usize = 4;

/// The most `f64` entries one result may have for the portable loop (results with more, such as
/// `J+H` of a robot with more than ten chains and a pose task, take the scalar loop).
const MAX_ENTRIES: usize = 128;

/// A way of evaluating a batch.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Simd {
    /// One pose at a time over `f64`.
    Scalar,
    /// Four poses side by side, compiled for the build's target features (SSE2, two lanes, on a
    /// default x86-64 build).
    Portable,
    /// Four poses side by side on 256-bit lanes, compiled for AVX2 and FMA (x86 and x86-64 with
    /// `std`, where the CPU has both; detected at run time). FMA is enabled for the compiler's
    /// choice of other instructions; no multiply and add is fused.
    Avx2,
    /// [`Simd::Avx2`], except that the stiffness takes eight poses side by side compiled for
    /// AVX-512 (F, VL and DQ; x86 and x86-64 with `std`, where the CPU has them besides AVX2 and
    /// FMA; detected at run time). The other functions stay on four lanes: their divisions and
    /// square roots, whose throughput per lane is the same in 256- and 512-bit registers, set
    /// their speed, and 512-bit code runs at a lower clock on many CPUs.
    Avx512,
}

impl Simd {
    /// Every path, narrowest first.
    pub const ALL: [Simd; 4] = [Simd::Scalar, Simd::Portable, Simd::Avx2, Simd::Avx512];

    /// Whether this CPU and build can run the path.
    pub fn is_available(self) -> bool {
        match self {
            Simd::Scalar | Simd::Portable => true,
            Simd::Avx2 => avx2_detected(),
            Simd::Avx512 => avx2_detected() && avx512_detected(),
        }
    }

    /// The widest available path.
    pub fn detect() -> Simd {
        [Simd::Avx512, Simd::Avx2].into_iter().find(|s| s.is_available()).unwrap_or(Simd::Portable)
    }
}

#[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
fn avx2_detected() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

#[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
fn avx512_detected() -> bool {
    std::arch::is_x86_feature_detected!("avx512f")
        && std::arch::is_x86_feature_detected!("avx512vl")
        && std::arch::is_x86_feature_detected!("avx512dq")
}

#[cfg(not(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64"))))]
fn avx2_detected() -> bool {
    false
}

#[cfg(not(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64"))))]
fn avx512_detected() -> bool {
    false
}

/// A slice whose length does not fit the number of poses.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct LengthMismatch {
    /// The number of poses.
    pub poses: usize,
    /// The length the slice should have: `poses` for a slice of per-pose values, `poses` times
    /// the entries of one result for an output by entry.
    pub expected: usize,
    /// The length of the slice that differs.
    pub other: usize,
}

impl fmt::Display for LengthMismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (poses, expected, other) = (self.poses, self.expected, self.other);
        write!(f, "{poses} poses need a slice of {expected} elements, not {other}")
    }
}

#[cfg(feature = "std")]
impl std::error::Error for LengthMismatch {}

/// A result made of values of `W` (`f64`, or one of the batch's lanes) in at most two contiguous
/// runs: a matrix or an array of matrices is one run, a pair of them two. The lane loops match a
/// result over lanes with the same result over `f64` run by run, since a pair's fields may lie
/// in either order.
///
/// # Safety
/// Each run `(offset, len)` of [`Segments::runs`] is `len` initialised `W`s starting `offset`
/// `W`s into the value, the runs do not overlap and cover every byte, and the runs of a result
/// over lanes and of the same result over `f64` hold the same entries in the same order.
unsafe trait Segments<W>: Copy {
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
trait Kernel<const M: usize, const E: usize> {
    /// The per-pose result.
    type One: Segments<f64>;
    /// The result over lanes: [`Kernel::One`] with `V` in place of `f64`.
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

/// A [`Kernel`] per generated function with the pose as its only input.
macro_rules! kernels {
    ($($(#[$doc:meta])* $kernel:ident: $method:ident, $lanes:ident -> $One:ty, $Many:ty;)*) => {$(
        $(#[$doc])*
        struct $kernel<'a, R, const N: usize>(&'a R);

        impl<R: ParallelRobot<N, M>, const N: usize, const M: usize> Kernel<M, 0>
            for $kernel<'_, R, N>
        {
            type One = $One;
            #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
            type Many<V: Lanes> = $Many;
            #[inline(always)]
            fn one(&self, x: &SVector<f64, M>, _: &SVector<f64, 0>) -> $One {
                self.0.$method(x)
            }
            #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
            #[inline(always)]
            fn lanes<V: Lanes>(&self, x: &SVector<V, M>, _: &SVector<V, 0>) -> $Many {
                self.0.$lanes(x)
            }
        }
    )*};
}

kernels! {
    /// `θ`.
    Ik: inverse_kinematics, __inverse_kinematics_lanes -> SVector<f64, N>, SVector<V, N>;
    /// `r`.
    Arms: moment_arms, __moment_arms_lanes -> SVector<f64, N>, SVector<V, N>;
    /// `J`.
    Jac: jacobian, __jacobian_lanes -> SMatrix<f64, N, M>, SMatrix<V, N, M>;
    /// `J` and `H`.
    JacHess: jacobian_and_hessian, __jacobian_and_hessian_lanes
        -> (SMatrix<f64, N, M>, [SMatrix<f64, N, M>; M]), (SMatrix<V, N, M>, [SMatrix<V, N, M>; M]);
}

/// `K` with per-pose torques (the extra input) and fixed actuator stiffnesses.
struct Stiff<'a, R, const N: usize> {
    robot: &'a R,
    k: SVector<f64, N>,
}

impl<R: ParallelRobot<N, M>, const N: usize, const M: usize> Kernel<M, N> for Stiff<'_, R, N> {
    type One = SMatrix<f64, M, M>;
    #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
    type Many<V: Lanes> = SMatrix<V, M, M>;
    const WIDE: bool = true;
    #[inline(always)]
    fn one(&self, x: &SVector<f64, M>, tau: &SVector<f64, N>) -> Self::One {
        self.robot.stiffness(x, tau, &self.k)
    }
    #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
    #[inline(always)]
    fn lanes<V: Lanes>(&self, x: &SVector<V, M>, tau: &SVector<V, N>) -> Self::Many<V> {
        self.robot.__stiffness_lanes(x, tau, &self.k.map(V::constant))
    }
}

/// The extra input of pose `p` (zeros where there is none).
#[inline(always)]
fn extra_at<const E: usize>(extra: &[SVector<f64, E>], p: usize) -> SVector<f64, E> {
    extra.get(p).copied().unwrap_or_else(SVector::zeros)
}

/// Where the loops put their results: one result per pose ([`PerPose`]) or entry by entry
/// ([`ByEntry`]).
trait Sink<T: Segments<f64>> {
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
struct PerPose<'a, T>(&'a mut [T]);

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
struct ByEntry<'a> {
    out: &'a mut [f64],
    poses: usize,
}

impl<T: Segments<f64>> Sink<T> for ByEntry<'_> {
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
fn scalar<const M: usize, const E: usize, K: Kernel<M, E>>(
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
fn packed<const M: usize, const E: usize, K: Kernel<M, E>>(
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

/// Evaluates generated functions over slices of poses in one [`Simd`] path.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Batch {
    simd: Simd,
}

impl Default for Batch {
    fn default() -> Self {
        Batch::new()
    }
}

impl Batch {
    /// The widest path this CPU runs ([`Simd::detect`]).
    pub fn new() -> Batch {
        Batch { simd: Simd::detect() }
    }

    /// Exactly `simd`, or `None` where this CPU or build cannot run it (forcing the fallbacks,
    /// for tests and comparisons).
    pub fn forced(simd: Simd) -> Option<Batch> {
        simd.is_available().then_some(Batch { simd })
    }

    /// The path in use.
    pub fn simd(&self) -> Simd {
        self.simd
    }

    /// Runs `kernel` over `poses` and the per-pose `extra` (empty for none) into `sink`, after
    /// checking every length.
    #[inline(always)]
    fn run<const M: usize, const E: usize, K: Kernel<M, E>>(
        &self,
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
        match self.simd {
            Simd::Scalar => scalar(poses, extra, sink, kernel, 0),
            Simd::Portable => packed(poses, extra, sink, kernel),
            #[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
            // SAFETY: a `Batch` holds `Simd::Avx2` only where `is_available` said the CPU has
            // AVX2 and FMA (`new` and `forced` are its only constructors).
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

    /// `θ = IK(x)` (rad) at every pose into `out`.
    ///
    /// # Errors
    /// [`LengthMismatch`] if `out` is not as long as `poses` (nothing is written).
    pub fn inverse_kinematics<R, const N: usize, const M: usize>(
        &self,
        robot: &R,
        poses: &[SVector<f64, M>],
        out: &mut [SVector<f64, N>],
    ) -> Result<(), LengthMismatch>
    where
        R: ParallelRobot<N, M>,
    {
        self.run(poses, &[], PerPose(out), &Ik(robot))
    }

    /// The signed moment arms `r_i` (mm) at every pose into `out`.
    ///
    /// # Errors
    /// [`LengthMismatch`] if `out` is not as long as `poses`.
    pub fn moment_arms<R, const N: usize, const M: usize>(
        &self,
        robot: &R,
        poses: &[SVector<f64, M>],
        out: &mut [SVector<f64, N>],
    ) -> Result<(), LengthMismatch>
    where
        R: ParallelRobot<N, M>,
    {
        self.run(poses, &[], PerPose(out), &Arms(robot))
    }

    /// `J` (`θ̇ = J ẋ`) at every pose into `out`.
    ///
    /// # Errors
    /// [`LengthMismatch`] if `out` is not as long as `poses`.
    pub fn jacobians<R, const N: usize, const M: usize>(
        &self,
        robot: &R,
        poses: &[SVector<f64, M>],
        out: &mut [SMatrix<f64, N, M>],
    ) -> Result<(), LengthMismatch>
    where
        R: ParallelRobot<N, M>,
    {
        self.run(poses, &[], PerPose(out), &Jac(robot))
    }

    /// `J` and `H_k = ∂J/∂X_k` at every pose into `out`, as
    /// [`ParallelRobot::jacobian_and_hessian`].
    ///
    /// # Errors
    /// [`LengthMismatch`] if `out` is not as long as `poses`.
    #[allow(clippy::type_complexity)]
    pub fn jacobians_and_hessians<R, const N: usize, const M: usize>(
        &self,
        robot: &R,
        poses: &[SVector<f64, M>],
        out: &mut [(SMatrix<f64, N, M>, [SMatrix<f64, N, M>; M])],
    ) -> Result<(), LengthMismatch>
    where
        R: ParallelRobot<N, M>,
    {
        self.run(poses, &[], PerPose(out), &JacHess(robot))
    }

    /// The stiffness `K` at every pose, for that pose's torques `taus[p]` (N·mm) and the actuator
    /// stiffnesses `k` (N·mm/rad), into `out`, as [`ParallelRobot::stiffness`].
    ///
    /// # Errors
    /// [`LengthMismatch`] if `taus` or `out` is not as long as `poses`.
    pub fn stiffnesses<R, const N: usize, const M: usize>(
        &self,
        robot: &R,
        poses: &[SVector<f64, M>],
        taus: &[SVector<f64, N>],
        k: &SVector<f64, N>,
        out: &mut [SMatrix<f64, M, M>],
    ) -> Result<(), LengthMismatch>
    where
        R: ParallelRobot<N, M>,
    {
        self.run(poses, taus, PerPose(out), &Stiff { robot, k: *k })
    }

    /// [`Batch::inverse_kinematics`] by entry (see [the module](self)): `θ_i` of pose `p` at
    /// `out[i · poses.len() + p]`.
    ///
    /// # Errors
    /// [`LengthMismatch`] if `out` does not have `N · poses.len()` elements.
    pub fn inverse_kinematics_by_entry<R, const N: usize, const M: usize>(
        &self,
        robot: &R,
        poses: &[SVector<f64, M>],
        out: &mut [f64],
    ) -> Result<(), LengthMismatch>
    where
        R: ParallelRobot<N, M>,
    {
        self.run(poses, &[], ByEntry { out, poses: poses.len() }, &Ik(robot))
    }

    /// [`Batch::moment_arms`] by entry (see [the module](self)): `r_i` of pose `p` at
    /// `out[i · poses.len() + p]`.
    ///
    /// # Errors
    /// [`LengthMismatch`] if `out` does not have `N · poses.len()` elements.
    pub fn moment_arms_by_entry<R, const N: usize, const M: usize>(
        &self,
        robot: &R,
        poses: &[SVector<f64, M>],
        out: &mut [f64],
    ) -> Result<(), LengthMismatch>
    where
        R: ParallelRobot<N, M>,
    {
        self.run(poses, &[], ByEntry { out, poses: poses.len() }, &Arms(robot))
    }

    /// [`Batch::jacobians`] by entry (see [the module](self)): `J[(i, j)]` of pose `p` at
    /// `out[(j · N + i) · poses.len() + p]`.
    ///
    /// # Errors
    /// [`LengthMismatch`] if `out` does not have `N · M · poses.len()` elements.
    pub fn jacobians_by_entry<R, const N: usize, const M: usize>(
        &self,
        robot: &R,
        poses: &[SVector<f64, M>],
        out: &mut [f64],
    ) -> Result<(), LengthMismatch>
    where
        R: ParallelRobot<N, M>,
    {
        self.run(poses, &[], ByEntry { out, poses: poses.len() }, &Jac(robot))
    }

    /// [`Batch::jacobians_and_hessians`] by entry (see [the module](self)): the `N · M` entries
    /// of `J` as in [`Batch::jacobians_by_entry`], then those of `H_0`, …, `H_{M−1}`, each
    /// column-major: `H_k[(i, j)]` of pose `p` at `out[((k + 1) · N · M + j · N + i) ·
    /// poses.len() + p]`.
    ///
    /// # Errors
    /// [`LengthMismatch`] if `out` does not have `N · M · (M + 1) · poses.len()` elements.
    pub fn jacobians_and_hessians_by_entry<R, const N: usize, const M: usize>(
        &self,
        robot: &R,
        poses: &[SVector<f64, M>],
        out: &mut [f64],
    ) -> Result<(), LengthMismatch>
    where
        R: ParallelRobot<N, M>,
    {
        self.run(poses, &[], ByEntry { out, poses: poses.len() }, &JacHess(robot))
    }

    /// [`Batch::stiffnesses`] by entry (see [the module](self)): `K[(i, j)]` of pose `p` at
    /// `out[(j · M + i) · poses.len() + p]` (both off-diagonal entries are stored).
    ///
    /// # Errors
    /// [`LengthMismatch`] if `taus` is not as long as `poses`, or `out` does not have
    /// `M · M · poses.len()` elements.
    pub fn stiffnesses_by_entry<R, const N: usize, const M: usize>(
        &self,
        robot: &R,
        poses: &[SVector<f64, M>],
        taus: &[SVector<f64, N>],
        k: &SVector<f64, N>,
        out: &mut [f64],
    ) -> Result<(), LengthMismatch>
    where
        R: ParallelRobot<N, M>,
    {
        let sink = ByEntry { out, poses: poses.len() };
        self.run(poses, taus, sink, &Stiff { robot, k: *k })
    }
}
