//! The batched methods, one zero-sized marker each, for [`Batch::run`].
//!
//! A marker names a generated method of [`ParallelRobot`] that the batch evaluates on SIMD lanes:
//! its [`Kernel`] implementation says what the method reads besides the robot
//! ([`Kernel::Inputs`]: the poses, and for [`Stiffness`] the torques and actuator stiffnesses)
//! and what it gives per pose ([`Kernel::Output`]). The layout of the results, one per pose or
//! entry by entry, is the output's type ([`Layout`]).
//!
//! ```
//! use kinegen::batch::kernel::{InverseKinematics, Stiffness};
//! use kinegen::batch::{Batch, ByEntry};
//! use kinegen::nalgebra::{Matrix2, Vector2, Vector3};
//! use kinegen::reference::R0;
//! use kinegen::ParallelRobot;
//!
//! let poses: Vec<Vector2<f64>> = (0..6).map(|k| Vector2::new(180.0 + k as f64, 110.0)).collect();
//! let taus = vec![Vector3::new(100.0, -50.0, 20.0); poses.len()]; // N·mm, per pose
//! let k = Vector3::repeat(1.0e4); // N·mm/rad
//! let batch = Batch::new();
//! let mut ks = vec![Matrix2::zeros(); poses.len()];
//! batch.run(&R0, Stiffness, (&poses, &taus, &k), &mut ks)?;
//! assert_eq!(ks[2], R0.stiffness(&poses[2], &taus[2], &k));
//! let mut theta = vec![0.0; 3 * poses.len()]; // θ_i of pose p at i · 6 + p
//! batch.run(&R0, InverseKinematics, &poses, ByEntry(&mut theta))?;
//! assert_eq!(theta[2 * 6 + 5], R0.inverse_kinematics(&poses[5])[2]);
//! # Ok::<(), kinegen::batch::LengthMismatch>(())
//! ```

use core::marker::PhantomData;

use nalgebra::{SMatrix, SVector};

use super::loops::Eval;
use super::{Batch, Layout, LengthMismatch};
#[cfg(all(feature = "std", any(target_arch = "x86", target_arch = "x86_64")))]
use crate::__private::Lanes;
use crate::ParallelRobot;

mod sealed {
    /// Only this module's markers are kernels: each needs its twin on the lanes in
    /// [`ParallelRobot`](crate::ParallelRobot).
    pub trait Sealed {}
}

/// A method that [`Batch::run`] evaluates over a slice of poses, for a robot with `N` chains and
/// `M` task coordinates. Implemented by this module's markers only (the trait is sealed).
pub trait Kernel<const N: usize, const M: usize>: Copy + sealed::Sealed {
    /// What the method reads besides the robot, borrowed for `'a`: the slice of poses (mm, and
    /// rad for an orientation), and any further inputs, each per-pose input as a slice as long as
    /// the poses.
    type Inputs<'a>: Copy;

    /// The result at one pose, as the scalar method returns it: the element of an output per
    /// pose. By entry, its entries are numbered as its matrices store them (column by column),
    /// the fields of a pair one after the other.
    type Output: Copy;

    /// Runs the method over `inputs` into `out` on `batch`'s path.
    #[doc(hidden)]
    fn __run<R: ParallelRobot<N, M>>(
        batch: &Batch,
        robot: &R,
        inputs: Self::Inputs<'_>,
        out: impl Layout<Self::Output>,
    ) -> Result<(), LengthMismatch>;
}

/// A pose-only kernel `K` bound to its robot, as the loops evaluate it.
struct OnPoses<'a, K, R, const N: usize>(&'a R, PhantomData<K>);

/// A marker per generated method whose only input is the pose, with its [`Kernel`] and the
/// loops' [`Eval`] that calls the scalar method `$method` and its twin on lanes `$lanes`.
macro_rules! pose_kernels {
    ($($(#[$doc:meta])* $Marker:ident: $method:ident, $lanes:ident -> $One:ty, $Many:ty;)*) => {$(
        $(#[$doc])*
        #[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
        pub struct $Marker;

        impl sealed::Sealed for $Marker {}

        impl<const N: usize, const M: usize> Kernel<N, M> for $Marker {
            type Inputs<'a> = &'a [SVector<f64, M>];
            type Output = $One;
            #[inline(always)]
            fn __run<R: ParallelRobot<N, M>>(
                batch: &Batch,
                robot: &R,
                poses: &[SVector<f64, M>],
                out: impl Layout<$One>,
            ) -> Result<(), LengthMismatch> {
                out.__run(batch, poses, &[], &OnPoses::<$Marker, R, N>(robot, PhantomData))
            }
        }

        impl<R: ParallelRobot<N, M>, const N: usize, const M: usize> Eval<M, 0>
            for OnPoses<'_, $Marker, R, N>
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

pose_kernels! {
    /// `θ = IK(x)`, the actuated joint angles (rad) of each pose, as
    /// [`ParallelRobot::inverse_kinematics`]: an `SVector<f64, N>` per pose, or by entry `θ_i`
    /// of pose `p` at `out[i · poses + p]`.
    InverseKinematics: inverse_kinematics, __inverse_kinematics_lanes
        -> SVector<f64, N>, SVector<V, N>;
    /// The signed moment arms `r_i` (mm) of each pose, as [`ParallelRobot::moment_arms`]: an
    /// `SVector<f64, N>` per pose, or by entry `r_i` of pose `p` at `out[i · poses + p]`.
    MomentArms: moment_arms, __moment_arms_lanes -> SVector<f64, N>, SVector<V, N>;
    /// `J` (`θ̇ = J ẋ`; rad/mm, and rad/rad for an orientation) of each pose, as
    /// [`ParallelRobot::jacobian`]: an `SMatrix<f64, N, M>` per pose, or by entry `J[(i, j)]` of
    /// pose `p` at `out[(j · N + i) · poses + p]`.
    Jacobian: jacobian, __jacobian_lanes -> SMatrix<f64, N, M>, SMatrix<V, N, M>;
    /// `J` and `H_k = ∂J/∂X_k` of each pose, as [`ParallelRobot::jacobian_and_hessian`]: a pair
    /// `(J, [H_0, …, H_{M−1}])` per pose, or by entry the `N · M` entries of `J` as for
    /// [`Jacobian`], then those of `H_0`, …, `H_{M−1}`, each column-major: `H_k[(i, j)]` of pose
    /// `p` at `out[((k + 1) · N · M + j · N + i) · poses + p]`, `N · M · (M + 1)` entries per
    /// pose.
    JacobianAndHessian: jacobian_and_hessian, __jacobian_and_hessian_lanes
        -> (SMatrix<f64, N, M>, [SMatrix<f64, N, M>; M]), (SMatrix<V, N, M>, [SMatrix<V, N, M>; M]);
}

/// The stiffness `K` of each pose, as [`ParallelRobot::stiffness`], for that pose's torques and
/// fixed actuator stiffnesses. Its inputs are `(poses, taus, k)`: the poses, the torques
/// `taus[p]` (N·mm) of pose `p`, as many as the poses, and the actuator stiffnesses `k`
/// (N·mm/rad) of every pose. It gives an `SMatrix<f64, M, M>` per pose, or by entry `K[(i, j)]`
/// of pose `p` at `out[(j · M + i) · poses + p]` (both off-diagonal entries are stored).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Stiffness;

impl sealed::Sealed for Stiffness {}

impl<const N: usize, const M: usize> Kernel<N, M> for Stiffness {
    type Inputs<'a> = (&'a [SVector<f64, M>], &'a [SVector<f64, N>], &'a SVector<f64, N>);
    type Output = SMatrix<f64, M, M>;
    #[inline(always)]
    fn __run<R: ParallelRobot<N, M>>(
        batch: &Batch,
        robot: &R,
        (poses, taus, k): Self::Inputs<'_>,
        out: impl Layout<Self::Output>,
    ) -> Result<(), LengthMismatch> {
        out.__run(batch, poses, taus, &Stiff { robot, k: *k })
    }
}

/// `K` with per-pose torques (the extra input) and fixed actuator stiffnesses.
struct Stiff<'a, R, const N: usize> {
    robot: &'a R,
    k: SVector<f64, N>,
}

impl<R: ParallelRobot<N, M>, const N: usize, const M: usize> Eval<M, N> for Stiff<'_, R, N> {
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
