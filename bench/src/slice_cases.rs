//! The sweeps of [`crate::cases`] that write into output slices allocated once per thread
//! (allocating per sweep would time the allocator): `kinegen::batch::Batch::new()` over all of
//! R0's poses at once, per pose and by entry ([`Method::BatchByEntry`](crate::Method::BatchByEntry)),
//! and the plain loops a user would write instead, one call per pose with its result stored into
//! the slice ([`Method::Loop`](crate::Method::Loop)).
//!
//! The loops differ from the per-call sweeps of [`crate::cases`] in one way only: no
//! `black_box` separates one pose's call from the next, so the compiler may overlap and
//! vectorise them, as it would in the user's code.

use std::cell::RefCell;
use std::hint::black_box;

use kinegen::batch::kernel::{InverseKinematics, Jacobian, JacobianAndHessian, Stiffness};
use kinegen::batch::{Batch, ByEntry};
use kinegen::nalgebra::{Matrix2, Matrix3x2, Vector3};

use crate::cases::Inputs;
use kinegen::ParallelRobot;

use crate::robot::Reference;
use crate::wrenfold;

thread_local! {
    /// The output slices, allocated once: the batch API and the loops write into the caller's
    /// memory.
    static BATCH_OUT: RefCell<BatchOut> = RefCell::new(BatchOut::default());
}

/// One output slice per function.
#[derive(Default)]
struct BatchOut {
    theta: Vec<Vector3<f64>>,
    j: Vec<Matrix3x2<f64>>,
    jh: Vec<(Matrix3x2<f64>, [Matrix3x2<f64>; 2])>,
    k: Vec<Matrix2<f64>>,
}

thread_local! {
    /// The output of the batch by entry, allocated once, apart from [`BATCH_OUT`] so that the
    /// other sweeps' instruction counts do not include zeroing it.
    static FLAT_OUT: RefCell<Vec<f64>> = const { RefCell::new(Vec::new()) };
}

/// Runs `f` on the output by entry, sized to `len`.
fn with_flat_out(len: usize, f: impl FnOnce(&mut [f64])) {
    FLAT_OUT.with(|b| {
        let mut b = b.borrow_mut();
        b.resize(len, 0.0);
        f(&mut b);
    });
}

/// Runs `f` on the output buffers, each sized to `n`.
fn with_batch_out(n: usize, f: impl FnOnce(&mut BatchOut)) {
    BATCH_OUT.with(|b| {
        let mut b = b.borrow_mut();
        b.theta.resize(n, Vector3::zeros());
        b.j.resize(n, Matrix3x2::zeros());
        b.jh.resize(n, (Matrix3x2::zeros(), [Matrix3x2::zeros(); 2]));
        b.k.resize(n, Matrix2::zeros());
        f(&mut b);
    });
}

/// `θ` of every pose by [`Batch::new`].
#[inline(never)]
pub fn ik_batch(inp: &Inputs) {
    with_batch_out(inp.poses.len(), |o| {
        let poses = black_box(&inp.poses);
        black_box(Batch::new().run(&Reference, InverseKinematics, poses, &mut o.theta)).ok();
        black_box(&o.theta);
    });
}

/// `J` of every pose by [`Batch::new`].
#[inline(never)]
pub fn j_batch(inp: &Inputs) {
    with_batch_out(inp.poses.len(), |o| {
        black_box(Batch::new().run(&Reference, Jacobian, black_box(&inp.poses), &mut o.j)).ok();
        black_box(&o.j);
    });
}

/// `J` and `H` of every pose by [`Batch::new`].
#[inline(never)]
pub fn jh_batch(inp: &Inputs) {
    with_batch_out(inp.poses.len(), |o| {
        let poses = black_box(&inp.poses);
        black_box(Batch::new().run(&Reference, JacobianAndHessian, poses, &mut o.jh)).ok();
        black_box(&o.jh);
    });
}

/// `K` of every pose by [`Batch::new`], each pose with the same `τ`.
#[inline(never)]
pub fn k_batch(inp: &Inputs) {
    with_batch_out(inp.poses.len(), |o| {
        let (poses, taus, k) = (black_box(&inp.poses), black_box(&inp.taus), black_box(&inp.k));
        let inputs = (&poses[..], &taus[..], k);
        black_box(Batch::new().run(&Reference, Stiffness, inputs, &mut o.k)).ok();
        black_box(&o.k);
    });
}

/// The sweeps of the batch by entry: `$name` writes `$call` (which reads the poses `$poses` and
/// the output `$out`, `$entries` per pose) into [`FLAT_OUT`].
macro_rules! by_entry {
    ($($(#[$doc:meta])* $name:ident: $entries:literal => |$poses:ident, $out:ident, $inp:ident| $call:expr;)*) => {$(
        $(#[$doc])*
        #[inline(never)]
        pub fn $name($inp: &Inputs) {
            with_flat_out($entries * $inp.poses.len(), |$out| {
                let $poses = black_box(&$inp.poses);
                black_box($call).ok();
                black_box($out);
            });
        }
    )*};
}

by_entry! {
    /// `θ` of every pose by [`Batch::new`], by entry.
    ik_entries: 3 => |poses, out, inp| Batch::new().run(&Reference, InverseKinematics, poses, ByEntry(out));
    /// `J` of every pose by [`Batch::new`], by entry.
    j_entries: 6 => |poses, out, inp| Batch::new().run(&Reference, Jacobian, poses, ByEntry(out));
    /// `J` and `H` of every pose by [`Batch::new`], by entry.
    jh_entries: 18 => |poses, out, inp| Batch::new().run(&Reference, JacobianAndHessian, poses, ByEntry(out));
    /// `K` of every pose by [`Batch::new`], by entry, each pose with the same `τ`.
    k_entries: 4 => |poses, out, inp| {
        let (taus, k) = (black_box(&inp.taus), black_box(&inp.k));
        Batch::new().run(&Reference, Stiffness, (&poses[..], &taus[..], k), ByEntry(out))
    };
}

/// Stores `f(x)` for every pose `x` of `inp` into `out`, the pose slice behind a `black_box`
/// (the loop itself is left to the compiler).
#[inline(always)]
fn each<T>(inp: &Inputs, out: &mut [T], f: impl Fn(&kinegen::nalgebra::Vector2<f64>) -> T) {
    for (x, o) in black_box(&inp.poses).iter().zip(out.iter_mut()) {
        *o = f(x);
    }
    black_box(out);
}

/// The plain-loop sweeps: `$name` stores `$call` for every pose `$x` into the slice `$out`. A
/// sweep is `#[inline(never)]` and reached through a function pointer, so its inputs are not
/// constants to fold; within the loop the compiler is free, as in a user's code (it may load
/// `τ` and `k` once).
macro_rules! loops {
    ($($(#[$doc:meta])* $name:ident: $out:ident => |$x:ident, $inp:ident| $call:expr;)*) => {$(
        $(#[$doc])*
        #[inline(never)]
        pub fn $name($inp: &Inputs) {
            with_batch_out($inp.poses.len(), |o| each($inp, &mut o.$out, |$x| $call));
        }
    )*};
}

loops! {
    /// `θ` of every pose, a plain loop over the generated method.
    ik_loop: theta => |x, inp| Reference.inverse_kinematics(x);
    /// `J` of every pose, a plain loop over the generated method.
    j_loop: j => |x, inp| Reference.jacobian(x);
    /// `J` and `H` of every pose, a plain loop over the generated method.
    jh_loop: jh => |x, inp| Reference.jacobian_and_hessian(x);
    /// `K` of every pose, a plain loop over the generated method, each pose with the same `τ`.
    k_loop: k => |x, inp| Reference.stiffness(x, &inp.tau, &inp.k);
    /// wrenfold's `J` of every pose in the loop of [`j_loop`].
    j_wfloop: j => |x, inp| wrenfold::jacobian(x);
    /// wrenfold's `J` and `H` of every pose in the loop of [`jh_loop`].
    jh_wfloop: jh => |x, inp| wrenfold::jacobian_and_hessian(x);
    /// wrenfold's `K` of every pose in the loop of [`k_loop`].
    k_wfloop: k => |x, inp| wrenfold::stiffness(x, &inp.tau, &inp.k);
}
