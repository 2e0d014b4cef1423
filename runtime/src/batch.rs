//! Slices of poses at once, on the widest SIMD lanes the CPU offers, chosen at run time.
//!
//! The generated functions are generic over the scalar, so they run on four `f64` lanes
//! ([`WideF64x4`]) as well as on `f64`. A plain build for x86-64 targets SSE2 only, where four
//! lanes are two 128-bit halves and every two-operand instruction needs a register copy; the same
//! code compiled for AVX2 runs on 256-bit registers with three-operand instructions. A [`Batch`]
//! packs the poses four at a time and runs the generated function over them in the best
//! [`Simd`] path available: AVX2 (detected at run time, no `RUSTFLAGS` needed), or the portable
//! lanes of the build's own target features, or one pose at a time over `f64`.
//!
//! Every path computes the same IEEE operations in the same order (the compiler never contracts a
//! multiply and an add into an FMA on its own), so `J`, `J+H`, `K` and the moment arms are
//! bit-for-bit the scalar results. The inverse kinematics is the exception: the lanes' `atan2` is
//! [`wide`](https://docs.rs/wide)'s polynomial, a few ulps from libm's.
//!
//! The module needs the `std` feature (run-time CPU detection, and simba's lanes).
//!
//! Results go into caller-provided slices: the loops do not allocate. A pose that is unreachable
//! or singular gives non-finite entries in its own output only, as for the scalar functions.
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
use simba::simd::{SimdValue, WideF64x4};

use crate::ParallelRobot;

/// Four `f64` lanes: the element type of the packed paths.
pub type Lanes = WideF64x4;

/// How many poses one packed evaluation takes.
pub const LANES: usize = 4;

/// A way of evaluating a batch.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Simd {
    /// One pose at a time over `f64`.
    Scalar,
    /// Four poses at a time over [`WideF64x4`], compiled for the build's target features (SSE2
    /// on a default x86-64 build).
    Portable,
    /// Four poses at a time over [`WideF64x4`] compiled for AVX2 and FMA (x86 and x86-64, where
    /// the CPU has both; detected at run time).
    Avx2,
}

impl Simd {
    /// Every path, narrowest first.
    pub const ALL: [Simd; 3] = [Simd::Scalar, Simd::Portable, Simd::Avx2];

    /// Whether this CPU and build can run the path.
    pub fn is_available(self) -> bool {
        match self {
            Simd::Scalar | Simd::Portable => true,
            Simd::Avx2 => avx2_detected(),
        }
    }

    /// The widest available path.
    pub fn detect() -> Simd {
        if Simd::Avx2.is_available() {
            Simd::Avx2
        } else {
            Simd::Portable
        }
    }
}

#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
fn avx2_detected() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

#[cfg(not(any(target_arch = "x86", target_arch = "x86_64")))]
fn avx2_detected() -> bool {
    false
}

/// An input slice and an output slice of different lengths.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct LengthMismatch {
    /// The number of poses.
    pub poses: usize,
    /// The length of the slice that differs.
    pub other: usize,
}

impl fmt::Display for LengthMismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} poses but a slice of {} entries", self.poses, self.other)
    }
}

impl std::error::Error for LengthMismatch {}

/// A value of packed lanes that splits into one value per pose.
trait Unpack: Sized {
    /// The per-pose value.
    type One;
    /// Lane `l`.
    fn lane(&self, l: usize) -> Self::One;
}

impl<const R: usize, const C: usize> Unpack for SMatrix<Lanes, R, C> {
    type One = SMatrix<f64, R, C>;
    #[inline(always)]
    fn lane(&self, l: usize) -> Self::One {
        self.map(|v| v.extract(l))
    }
}

impl<A: Unpack, const K: usize> Unpack for [A; K] {
    type One = [A::One; K];
    #[inline(always)]
    fn lane(&self, l: usize) -> Self::One {
        core::array::from_fn(|k| self[k].lane(l))
    }
}

impl<A: Unpack, B: Unpack> Unpack for (A, B) {
    type One = (A::One, B::One);
    #[inline(always)]
    fn lane(&self, l: usize) -> Self::One {
        (self.0.lane(l), self.1.lane(l))
    }
}

/// Rows `r` of four consecutive items packed into lanes; a short tail repeats its last item (its
/// lanes are computed and not written).
#[inline(always)]
fn pack<const R: usize, const C: usize>(chunk: &[SMatrix<f64, R, C>]) -> SMatrix<Lanes, R, C> {
    let at = |l: usize| &chunk[l.min(chunk.len() - 1)];
    SMatrix::from_fn(|r, c| {
        Lanes::from([at(0)[(r, c)], at(1)[(r, c)], at(2)[(r, c)], at(3)[(r, c)]])
    })
}

/// One generated function as the packed loop calls it, on one pose or on four. The methods are
/// `#[inline(always)]` so that the generated body lands inside [`packed_avx2`] and is compiled
/// for AVX2 there (a closure, or a call the inliner declines, would run baseline code).
trait Kernel<const M: usize, const E: usize> {
    /// The per-pose result.
    type One;
    /// The result of four poses.
    type Packed: Unpack<One = Self::One>;
    /// At one pose `x` with its extra input `e`.
    fn one(&self, x: &SVector<f64, M>, e: &SVector<f64, E>) -> Self::One;
    /// At four poses.
    fn lanes(&self, x: &SVector<Lanes, M>, e: &SVector<Lanes, E>) -> Self::Packed;
}

/// A [`Kernel`] per generated function: `$name(robot, x)` on both scalars.
macro_rules! kernels {
    ($($(#[$doc:meta])* $kernel:ident: $method:ident -> $One:ty, $Packed:ty;)*) => {$(
        $(#[$doc])*
        struct $kernel<'a, R, const N: usize>(&'a R);

        impl<R: ParallelRobot<N, M>, const N: usize, const M: usize> Kernel<M, 0>
            for $kernel<'_, R, N>
        {
            type One = $One;
            type Packed = $Packed;
            #[inline(always)]
            fn one(&self, x: &SVector<f64, M>, _: &SVector<f64, 0>) -> $One {
                self.0.$method(x)
            }
            #[inline(always)]
            fn lanes(&self, x: &SVector<Lanes, M>, _: &SVector<Lanes, 0>) -> $Packed {
                self.0.$method(x)
            }
        }
    )*};
}

kernels! {
    /// `θ`.
    Ik: inverse_kinematics -> SVector<f64, N>, SVector<Lanes, N>;
    /// `r`.
    Arms: moment_arms -> SVector<f64, N>, SVector<Lanes, N>;
    /// `J`.
    Jac: jacobian -> SMatrix<f64, N, M>, SMatrix<Lanes, N, M>;
    /// `J` and `H`.
    JacHess: jacobian_and_hessian -> (SMatrix<f64, N, M>, [SMatrix<f64, N, M>; M]),
        (SMatrix<Lanes, N, M>, [SMatrix<Lanes, N, M>; M]);
}

/// `K` with per-pose torques (the extra input) and fixed actuator stiffnesses.
struct Stiff<'a, R, const N: usize> {
    robot: &'a R,
    k: SVector<f64, N>,
    k_lanes: SVector<Lanes, N>,
}

impl<R: ParallelRobot<N, M>, const N: usize, const M: usize> Kernel<M, N> for Stiff<'_, R, N> {
    type One = SMatrix<f64, M, M>;
    type Packed = SMatrix<Lanes, M, M>;
    #[inline(always)]
    fn one(&self, x: &SVector<f64, M>, tau: &SVector<f64, N>) -> Self::One {
        self.robot.stiffness(x, tau, &self.k)
    }
    #[inline(always)]
    fn lanes(&self, x: &SVector<Lanes, M>, tau: &SVector<Lanes, N>) -> Self::Packed {
        self.robot.stiffness(x, tau, &self.k_lanes)
    }
}

/// The packed loop: the kernel on four poses (and four of the per-pose extras) at a time.
#[inline(always)]
fn packed<const M: usize, const E: usize, K: Kernel<M, E>>(
    poses: &[SVector<f64, M>],
    extra: &[SVector<f64, E>],
    out: &mut [K::One],
    kernel: &K,
) {
    let chunks = poses.chunks(LANES).zip(out.chunks_mut(LANES));
    for (k, (p, o)) in chunks.enumerate() {
        let e =
            if extra.is_empty() { SVector::zeros() } else { pack(&extra[k * LANES..][..p.len()]) };
        let v = kernel.lanes(&pack(p), &e);
        for (l, slot) in o.iter_mut().enumerate() {
            *slot = v.lane(l);
        }
    }
}

/// [`packed`] compiled for AVX2 and FMA.
///
/// # Safety
/// The CPU must have AVX2 and FMA ([`Simd::Avx2`]`.is_available()`).
#[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
#[target_feature(enable = "avx2,fma")]
unsafe fn packed_avx2<const M: usize, const E: usize, K: Kernel<M, E>>(
    poses: &[SVector<f64, M>],
    extra: &[SVector<f64, E>],
    out: &mut [K::One],
    kernel: &K,
) {
    packed(poses, extra, out, kernel)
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

    /// Runs `kernel` over `poses` and the per-pose `extra` (empty for none) into `out`.
    #[inline(always)]
    fn run<const M: usize, const E: usize, K: Kernel<M, E>>(
        &self,
        poses: &[SVector<f64, M>],
        extra: &[SVector<f64, E>],
        out: &mut [K::One],
        kernel: &K,
    ) -> Result<(), LengthMismatch> {
        let mismatch = |other: usize| LengthMismatch { poses: poses.len(), other };
        if out.len() != poses.len() {
            return Err(mismatch(out.len()));
        }
        if E > 0 && extra.len() != poses.len() {
            return Err(mismatch(extra.len()));
        }
        match self.simd {
            Simd::Scalar => {
                let zero = SVector::zeros();
                for (k, (x, o)) in poses.iter().zip(out.iter_mut()).enumerate() {
                    *o = kernel.one(x, extra.get(k).unwrap_or(&zero));
                }
            }
            Simd::Portable => packed(poses, extra, out, kernel),
            #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
            // SAFETY: a `Batch` holds `Simd::Avx2` only where `is_available` said the CPU has
            // AVX2 and FMA (`new` and `forced` are its only constructors).
            Simd::Avx2 => unsafe { packed_avx2(poses, extra, out, kernel) },
            #[cfg(not(any(target_arch = "x86", target_arch = "x86_64")))]
            Simd::Avx2 => packed(poses, extra, out, kernel),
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
        self.run(poses, &[], out, &Ik(robot))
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
        self.run(poses, &[], out, &Arms(robot))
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
        self.run(poses, &[], out, &Jac(robot))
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
        self.run(poses, &[], out, &JacHess(robot))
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
        let kernel = Stiff { robot, k: *k, k_lanes: k.map(Lanes::splat) };
        self.run(poses, taus, out, &kernel)
    }
}
