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
//! One function runs them all, [`Batch::run`]: the method is a marker of [`kernel`]
//! ([`kernel::InverseKinematics`], [`kernel::MomentArms`], [`kernel::Jacobian`],
//! [`kernel::JacobianAndHessian`], [`kernel::Stiffness`]), which says what the method reads and
//! what it gives per pose, and the output's type says where the results go ([`Layout`]).
//!
//! ```
//! use kinegen::batch::kernel::Jacobian;
//! use kinegen::batch::{Batch, Simd};
//! use kinegen::nalgebra::{Matrix3x2, Vector2};
//! use kinegen::reference::R0;
//! use kinegen::ParallelRobot;
//!
//! let poses: Vec<Vector2<f64>> = (0..10).map(|k| Vector2::new(180.0 + k as f64, 110.0)).collect();
//! let mut j = vec![Matrix3x2::zeros(); poses.len()];
//! Batch::new().run(&R0, Jacobian, &poses, &mut j)?;
//! assert_eq!(j[3], R0.jacobian(&poses[3]));
//! // The portable path, whatever the CPU:
//! Batch::forced(Simd::Portable).unwrap().run(&R0, Jacobian, &poses, &mut j)?;
//! # Ok::<(), kinegen::batch::LengthMismatch>(())
//! ```
//!
//! A plain loop over the scalar method into a slice is the thing to compare with: with nothing
//! between two calls the compiler overlaps them, and on x86-64 it may already pack two poses
//! per 128-bit register. The batch gains most over that where a body is long and its results
//! are few (the stiffness: four entries per pose), and least where its results are many
//! (`J` and `H`, eighteen per pose for the point task, each moved from lanes into its pose's
//! matrices) or its body is short (`J`). `bench/README.md` has the measured
//! times of all three.
//!
//! # Outputs by entry
//!
//! Moving four poses' results from lanes into four matrices takes shuffles, which compete with
//! the arithmetic for the same execution port. An output [`ByEntry`] skips them: it stores each
//! entry of every pose contiguously (a structure of arrays), entry `e` of pose `p` at
//! `out[e · poses.len() + p]`, so that one lane value is one store. The entries of a result are
//! numbered as its matrices store them, column by column (nalgebra's order), and for `J` and `H`
//! the entries of `J` come first, then those of `H_0`, `H_1`, … (each marker's documentation
//! gives its indices). This is the layout to pick when the results feed another batch
//! computation, a plot or a columnar file rather than per-pose matrix code; the values are the
//! same bit for bit.
//!
//! ```
//! use kinegen::batch::kernel::JacobianAndHessian;
//! use kinegen::batch::{Batch, ByEntry};
//! use kinegen::nalgebra::Vector2;
//! use kinegen::reference::R0;
//! use kinegen::ParallelRobot;
//!
//! let poses: Vec<Vector2<f64>> = (0..10).map(|k| Vector2::new(180.0 + k as f64, 110.0)).collect();
//! let n = poses.len();
//! let mut jh = vec![0.0; 3 * 2 * 3 * n]; // J and H_0, H_1: 18 entries per pose
//! Batch::new().run(&R0, JacobianAndHessian, &poses, ByEntry(&mut jh))?;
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

use core::fmt;

use nalgebra::SVector;

use crate::ParallelRobot;

pub mod kernel;
mod loops;
#[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
mod simd;

use kernel::Kernel;
use loops::{Entries, Eval, PerPose, Segments};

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

    /// Evaluates the method `kernel` over `inputs` (the poses and whatever else the kernel reads:
    /// [`Kernel::Inputs`]) into `out`, one [`Kernel::Output`] per pose in order, or by entry
    /// ([`Layout`]). Checks every length before it writes; does not allocate.
    ///
    /// # Errors
    /// [`LengthMismatch`] if an output per pose or a per-pose input is not as long as the poses,
    /// or an output [`ByEntry`] does not have the entries of one result times the poses
    /// (nothing is written then).
    ///
    /// # Example
    /// ```
    /// use kinegen::batch::kernel::{Jacobian, MomentArms};
    /// use kinegen::batch::{Batch, ByEntry, LengthMismatch};
    /// use kinegen::nalgebra::{Matrix3x2, Vector2, Vector3};
    /// use kinegen::reference::R0;
    /// use kinegen::ParallelRobot;
    ///
    /// let poses = [Vector2::new(180.0, 110.0), Vector2::new(190.0, 120.0)];
    /// let batch = Batch::new();
    /// let mut j = [Matrix3x2::zeros(); 2];
    /// batch.run(&R0, Jacobian, &poses, &mut j)?;
    /// assert_eq!(j[1], R0.jacobian(&poses[1]));
    /// // By entry: `r_i` of pose `p` at `i · 2 + p`.
    /// let mut r = [0.0; 3 * 2];
    /// batch.run(&R0, MomentArms, &poses, ByEntry(&mut r))?;
    /// assert_eq!(r[2 * 2 + 1], R0.moment_arms(&poses[1])[2]);
    /// // An output of the wrong length is an error.
    /// let mut short = [Vector3::zeros(); 1];
    /// let err = batch.run(&R0, MomentArms, &poses, &mut short).unwrap_err();
    /// assert_eq!(err, LengthMismatch { poses: 2, expected: 2, other: 1 });
    /// # Ok::<(), LengthMismatch>(())
    /// ```
    ///
    /// A flat slice of `f64`s is not an output per pose; say [`ByEntry`]:
    /// ```compile_fail
    /// # use kinegen::batch::{kernel::Jacobian, Batch};
    /// # use kinegen::nalgebra::Vector2;
    /// let poses = [Vector2::new(180.0, 110.0)];
    /// let mut flat = [0.0; 6];
    /// Batch::new().run(&kinegen::reference::R0, Jacobian, &poses, &mut flat)?;
    /// # Ok::<(), kinegen::batch::LengthMismatch>(())
    /// ```
    ///
    /// nor is an output passed by value, whose results would be dropped with it:
    /// ```compile_fail
    /// # use kinegen::batch::{kernel::Jacobian, Batch};
    /// # use kinegen::nalgebra::{Matrix3x2, Vector2};
    /// let poses = [Vector2::new(180.0, 110.0)];
    /// let j = vec![Matrix3x2::zeros(); 1];
    /// Batch::new().run(&kinegen::reference::R0, Jacobian, &poses, j)?;
    /// # Ok::<(), kinegen::batch::LengthMismatch>(())
    /// ```
    #[inline(always)]
    pub fn run<K, R, const N: usize, const M: usize>(
        &self,
        robot: &R,
        kernel: K,
        inputs: K::Inputs<'_>,
        out: impl Layout<K::Output>,
    ) -> Result<(), LengthMismatch>
    where
        K: Kernel<N, M>,
        R: ParallelRobot<N, M>,
    {
        // The marker is a name: its value carries nothing.
        let _ = kernel;
        K::__run(self, robot, inputs, out)
    }
}

/// Where [`Batch::run`] puts its results: one per pose, in a mutable borrow of [`Kernel::Output`]s
/// (`&mut [T]`, `&mut Vec<T>`, `&mut [T; n]`: result `p` in element `p`), or entry by entry in a
/// slice of `f64`s ([`ByEntry`]). Sealed: these are the two layouts the loops know.
#[diagnostic::on_unimplemented(
    message = "`{Self}` is not an output of `Batch::run` for results of type `{T}`",
    label = "not an output for these results",
    note = "pass `&mut` a slice, `Vec` or array of the results per pose, or `ByEntry(&mut f64s)`"
)]
pub trait Layout<T> {
    /// Runs `kernel` over `poses` and the per-pose `extra` into `self` on `batch`'s path.
    #[doc(hidden)]
    fn __run<const M: usize, const E: usize, K: Eval<M, E, One = T>>(
        self,
        batch: &Batch,
        poses: &[SVector<f64, M>],
        extra: &[SVector<f64, E>],
        kernel: &K,
    ) -> Result<(), LengthMismatch>;
}

/// One result per pose: result `p` in element `p`, the lanes moved into each pose's matrices.
/// (A mutable borrow only: a `Vec` or an array passed by value would take the results with it.)
impl<T: Segments<f64>, S: AsMut<[T]> + ?Sized> Layout<T> for &mut S {
    #[inline(always)]
    fn __run<const M: usize, const E: usize, K: Eval<M, E, One = T>>(
        self,
        batch: &Batch,
        poses: &[SVector<f64, M>],
        extra: &[SVector<f64, E>],
        kernel: &K,
    ) -> Result<(), LengthMismatch> {
        // SAFETY: a `Batch` holds only an available path (`new` and `forced` are its only
        // constructors).
        unsafe { loops::run(batch.simd, poses, extra, PerPose(self.as_mut()), kernel) }
    }
}

/// An output entry by entry (see [the module](self)): entry `e` of pose `p` at
/// `out[e · poses + p]`, `poses` times the entries of one result long. Each lane value is one
/// store; nothing is transposed.
#[derive(Debug)]
pub struct ByEntry<'a>(pub &'a mut [f64]);

impl<T: Segments<f64>> Layout<T> for ByEntry<'_> {
    #[inline(always)]
    fn __run<const M: usize, const E: usize, K: Eval<M, E, One = T>>(
        self,
        batch: &Batch,
        poses: &[SVector<f64, M>],
        extra: &[SVector<f64, E>],
        kernel: &K,
    ) -> Result<(), LengthMismatch> {
        let sink = Entries { out: self.0, poses: poses.len() };
        // SAFETY: as for the output per pose.
        unsafe { loops::run(batch.simd, poses, extra, sink, kernel) }
    }
}
