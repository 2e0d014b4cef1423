//! The batch sweeps of [`crate::cases`]: `kinegen::batch::Batch::new()` over all of R0's poses at
//! once, writing into output slices allocated once per thread (the API writes into the caller's
//! memory; allocating per sweep would time the allocator).

use std::cell::RefCell;
use std::hint::black_box;

use kinegen::batch::Batch;
use kinegen::nalgebra::{Matrix2, Matrix3x2, Vector3};

use crate::cases::Inputs;
use crate::robot::Reference;

thread_local! {
    /// The batch sweeps' output slices, allocated once: the API writes into the caller's memory.
    static BATCH_OUT: RefCell<BatchOut> = RefCell::new(BatchOut::default());
}

/// One output slice per batch function.
#[derive(Default)]
struct BatchOut {
    theta: Vec<Vector3<f64>>,
    j: Vec<Matrix3x2<f64>>,
    jh: Vec<(Matrix3x2<f64>, [Matrix3x2<f64>; 2])>,
    k: Vec<Matrix2<f64>>,
}

/// Runs `f` on the batch output buffers, each sized to `n`.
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
        black_box(Batch::new().inverse_kinematics(&Reference, black_box(&inp.poses), &mut o.theta))
            .ok();
        black_box(&o.theta);
    });
}

/// `J` of every pose by [`Batch::new`].
#[inline(never)]
pub fn j_batch(inp: &Inputs) {
    with_batch_out(inp.poses.len(), |o| {
        black_box(Batch::new().jacobians(&Reference, black_box(&inp.poses), &mut o.j)).ok();
        black_box(&o.j);
    });
}

/// `J` and `H` of every pose by [`Batch::new`].
#[inline(never)]
pub fn jh_batch(inp: &Inputs) {
    with_batch_out(inp.poses.len(), |o| {
        let poses = black_box(&inp.poses);
        black_box(Batch::new().jacobians_and_hessians(&Reference, poses, &mut o.jh)).ok();
        black_box(&o.jh);
    });
}

/// `K` of every pose by [`Batch::new`], each pose with the same `τ`.
#[inline(never)]
pub fn k_batch(inp: &Inputs) {
    with_batch_out(inp.poses.len(), |o| {
        let (poses, taus, k) = (black_box(&inp.poses), black_box(&inp.taus), black_box(&inp.k));
        black_box(Batch::new().stiffnesses(&Reference, poses, taus, k, &mut o.k)).ok();
        black_box(&o.k);
    });
}
