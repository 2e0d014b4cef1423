//! wrenfold's generated `J`, `J+H` and `K` (`kinegen_bench::wrenfold`) compute what kinegen's
//! generated methods compute, and what num-dual gets over the hand-written trig inverse
//! kinematics (an oracle independent of both generators), so the timing comparison is like for
//! like. Tolerances are those of `agree.rs` for closed forms: rounding only, relative to the
//! largest entry.

use kinegen::nalgebra::{SMatrix, Vector2};
use kinegen::ParallelRobot;
use kinegen_bench::robot::{circle_poses, stiffnesses, torques, Reference};
use kinegen_bench::{dual, wrenfold};

/// Every 30th circle pose plus a few elsewhere in the workspace.
fn poses() -> Vec<Vector2<f64>> {
    let mut p: Vec<_> = circle_poses().into_iter().step_by(30).collect();
    p.extend([
        Vector2::new(200.0, 115.47005383792515),
        Vector2::new(170.0, 90.0),
        Vector2::new(240.0, 150.0),
        Vector2::new(120.0, 60.0),
    ]);
    p
}

/// `‖a − b‖∞ ≤ tol · ‖b‖∞`.
fn close<const R: usize, const C: usize>(
    a: &SMatrix<f64, R, C>,
    b: &SMatrix<f64, R, C>,
    tol: f64,
    what: &str,
) {
    let err = (a - b).amax();
    assert!(err <= tol * b.amax(), "{what}: error {err:e} vs scale {:e}\n{a}\n{b}", b.amax());
}

#[test]
fn wrenfold_jacobian_matches() {
    for x in poses() {
        let w = wrenfold::jacobian(&x);
        close(&w, &Reference.jacobian(&x), 1e-12, &format!("J vs kinegen at {x:?}"));
        close(&w, &dual::jacobian(&x), 1e-12, &format!("J vs num-dual at {x:?}"));
    }
}

#[test]
fn wrenfold_jacobian_and_hessian_match() {
    for x in poses() {
        let (jw, hw) = wrenfold::jacobian_and_hessian(&x);
        let (j, h) = Reference.jacobian_and_hessian(&x);
        let (_, hd) = dual::jacobian_and_hessian(&x);
        close(&jw, &j, 1e-12, &format!("J vs kinegen at {x:?}"));
        for k in 0..2 {
            close(&hw[k], &h[k], 1e-10, &format!("H_{k} vs kinegen at {x:?}"));
            close(&hw[k], &hd[k], 1e-10, &format!("H_{k} vs num-dual at {x:?}"));
        }
    }
}

#[test]
fn wrenfold_stiffness_matches() {
    let (tau, k) = (torques(), stiffnesses());
    for x in poses() {
        let w = wrenfold::stiffness(&x, &tau, &k);
        close(&w, &Reference.stiffness(&x, &tau, &k), 1e-10, &format!("K vs kinegen at {x:?}"));
        close(&w, &dual::stiffness(&x, &tau, &k), 1e-10, &format!("K vs num-dual at {x:?}"));
    }
}
