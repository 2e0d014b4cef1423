//! Every alternative computes what the generated code computes, so the timing comparison is like
//! for like: at a few circle poses and a few off the circle, to tolerances set by each method's
//! error (rounding for closed forms and AD, truncation and cancellation for differences).
//! wrenfold's generated `J`, `J+H` and `K` are checked against kinegen and against num-dual over
//! the hand-written trig inverse kinematics (an oracle independent of both generators).

use kinegen::distribution::kernel::min_max;
use kinegen::nalgebra::{Matrix3, Matrix3x2, SMatrix, Vector2, Vector3};
use kinegen::{Elbow, ParallelRobot};
use kinegen_bench::cases::{self, lane, Inputs};
use kinegen_bench::robot::{circle_poses, r1_poses, stiffnesses, torques, Reference, R1};
use kinegen_bench::{diff, dual, hand, wrenfold, Function, Method};

/// Every 45th circle pose plus a few elsewhere in the workspace.
fn poses() -> Vec<Vector2<f64>> {
    let mut p: Vec<_> = circle_poses().into_iter().step_by(45).collect();
    p.extend([
        Vector2::new(200.0, 115.47005383792515),
        Vector2::new(170.0, 90.0),
        Vector2::new(240.0, 150.0),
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
fn hand_chains_are_r0() {
    for (h, c) in hand::CHAINS.iter().zip(Reference.chains()) {
        assert_eq!(h.base, c.base);
        assert_eq!((h.proximal, h.distal), (c.proximal, c.distal));
        assert_eq!(h.sigma, if c.elbow == Elbow::Left { 1.0 } else { -1.0 });
    }
}

#[test]
fn hand_inverse_kinematics_matches_modulo_two_pi() {
    for x in poses() {
        let gen = Reference.inverse_kinematics(&x);
        for (i, t) in hand::inverse_kinematics_f64(&x).into_iter().enumerate() {
            let d = (t - gen[i]).rem_euclid(core::f64::consts::TAU);
            let d = d.min(core::f64::consts::TAU - d);
            assert!(d < 1e-12, "θ_{i} at {x:?}: {t} vs {}", gen[i]);
        }
    }
}

#[test]
fn jacobians_match() {
    for x in poses() {
        let gen = Reference.jacobian(&x);
        close(&hand::jacobian(&x), &gen, 1e-12, "hand J");
        close(&hand::jacobian_fused(&x), &gen, 1e-12, "fused J");
        close(&dual::jacobian(&x), &gen, 1e-12, "num-dual J");
        close(&diff::jacobian(&x), &gen, 1e-8, "central-difference J");
    }
}

#[test]
fn jacobians_and_hessians_match() {
    for x in poses() {
        let (j, h) = Reference.jacobian_and_hessian(&x);
        let (jd, hd) = dual::jacobian_and_hessian(&x);
        let (jc, hc) = diff::jacobian_and_hessian(&x);
        close(&jd, &j, 1e-12, "num-dual J");
        close(&jc, &j, 1e-7, "central-difference J");
        for k in 0..2 {
            close(&hd[k], &h[k], 1e-10, "num-dual H");
            close(&hc[k], &h[k], 1e-5, "central-difference H");
        }
        // The generated pair agrees with the separate generated methods.
        close(&j, &Reference.jacobian(&x), 1e-14, "J of J+H");
        let hs = Reference.hessian(&x);
        close(&h[0], &hs[0], 1e-14, "H of J+H");
        close(&h[1], &hs[1], 1e-14, "H of J+H");
    }
}

#[test]
fn stiffnesses_match() {
    let (tau, k) = (torques(), stiffnesses());
    for x in poses() {
        let gen = Reference.stiffness(&x, &tau, &k);
        close(&dual::stiffness(&x, &tau, &k), &gen, 1e-10, "num-dual K");
        close(&diff::stiffness(&x, &tau, &k), &gen, 1e-6, "central-difference K");
    }
}

#[test]
fn lanes_match_scalars() {
    let inputs = Inputs::new();
    for (n, xs) in inputs.lanes.iter().enumerate().step_by(15) {
        let th = Reference.inverse_kinematics(xs);
        let j = Reference.jacobian(xs);
        let (jj, hh) = Reference.jacobian_and_hessian(xs);
        let kk = Reference.stiffness(xs, &inputs.tau_lanes, &inputs.k_lanes);
        let mm = min_max(&inputs.jacobian_lanes[n], &inputs.load_lanes);
        for l in 0..4 {
            let x = inputs.poses[4 * n + l];
            assert_eq!(lane(xs, l), x);
            close(&lane(&th, l), &Reference.inverse_kinematics(&x), 1e-15, "lane θ");
            close(&lane(&j, l), &Reference.jacobian(&x), 1e-15, "lane J");
            let (j1, h1) = Reference.jacobian_and_hessian(&x);
            close(&lane(&jj, l), &j1, 1e-15, "lane J of J+H");
            close(&lane(&hh[0], l), &h1[0], 1e-15, "lane H");
            close(&lane(&hh[1], l), &h1[1], 1e-15, "lane H");
            let k1 = Reference.stiffness(&x, &inputs.tau, &inputs.k);
            close(&lane(&kk, l), &k1, 1e-15, "lane K");
            let m1 = min_max(&inputs.jacobians[4 * n + l], &inputs.load);
            close(&lane(&mm, l), &m1, 1e-12, "lane min_max");
        }
    }
}

#[test]
fn inputs_are_the_circle() {
    let inputs = Inputs::new();
    assert_eq!(inputs.evaluations(), 360);
    assert_eq!(inputs.lanes.len(), 90);
    let j: Matrix3x2<f64> = inputs.jacobians[7];
    assert_eq!(j, Reference.jacobian(&inputs.poses[7]));
}

#[test]
fn every_case_sweeps_and_has_a_name() {
    let inputs = Inputs::new();
    for case in cases::cases() {
        (case.sweep)(&inputs);
        assert_eq!(Function::from_name(case.function.name()), Some(case.function));
        assert_eq!(Method::from_name(case.method.name()), Some(case.method));
        let found = cases::find(case.function, case.method).expect("findable");
        assert_eq!(found.sweep as usize, case.sweep as usize);
    }
    cases::none(&inputs);
    cases::none_x4(&inputs);
}

/// Every 45th of R1's poses plus the centre and two poses off the path.
fn r1_test_poses() -> Vec<Vector3<f64>> {
    let mut p: Vec<_> = r1_poses().into_iter().step_by(45).collect();
    p.extend([Vector3::zeros(), Vector3::new(-15.0, 25.0, 0.2), Vector3::new(30.0, -10.0, -0.25)]);
    p
}

/// `diag(L, L, 1)` with `L` = R1's attachment radius: `J S` and `S H_k S` (times `L` for the
/// `x`, `y` slices) are `J` and `H` in the coordinates `(x / L, y / L, γ)`, where every entry has
/// the same unit (rad per unit), so one relative tolerance fits the whole matrix.
fn r1_scale() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(60.0, 60.0, 1.0))
}

#[test]
fn r1_moment_arms_and_link_angles_at_the_centre() {
    let x = Vector3::<f64>::zeros();
    for (i, r) in R1.moment_arms(&x).iter().enumerate() {
        assert!((r + 192.0).abs() < 1e-9, "r_{i} = {r}");
    }
    for psi in R1.link_angles(&x).iter() {
        assert!((psi.to_degrees() - 73.7398).abs() < 1e-4, "ψ = {}", psi.to_degrees());
    }
}

#[test]
fn r1_poses_are_reachable_and_well_conditioned() {
    let poses = r1_poses();
    assert_eq!(poses.len(), 360);
    for x in &poses {
        R1.check_pose(x).expect("reachable, not singular");
        for (r, c) in R1.moment_arms(x).iter().zip(R1.chains()) {
            assert!(r.abs() > 0.9 * c.proximal, "|r| = {} at {x:?}", r.abs());
        }
        // θ stays clear of the atan2 cut, so no difference wraps (they would be handled).
        assert!(R1.inverse_kinematics(x).amax() < 3.0);
    }
}

#[test]
fn r1_jacobian_and_hessian_match_central_differences() {
    let s = r1_scale();
    for x in r1_test_poses() {
        let (j, h) = R1.jacobian_and_hessian(&x);
        let (jc, hc) = diff::pose_jacobian_and_hessian(&R1, &x);
        close(&(jc * s), &(j * s), 1e-6, "R1 central-difference J");
        for k in 0..3 {
            let sk = s[(k, k)];
            close(&(hc[k] * s * sk), &(h[k] * s * sk), 1e-6, "R1 central-difference H");
        }
        close(&j, &R1.jacobian(&x), 1e-14, "R1 J of J+H");
        let hs = R1.hessian(&x);
        for k in 0..3 {
            close(&h[k], &hs[k], 1e-14, "R1 H of J+H");
        }
    }
}

#[test]
fn r1_stiffness_is_jt_k_j_plus_active_part() {
    let (tau, k, s) = (torques(), stiffnesses(), r1_scale());
    for x in r1_test_poses() {
        let kk = R1.stiffness(&x, &tau, &k);
        let assemble = |j: Matrix3<f64>, h: [Matrix3<f64>; 3]| {
            let mut out = j.transpose() * Matrix3::from_diagonal(&k) * j;
            for (c, hc) in h.iter().enumerate() {
                let col = out.column(c) + hc.transpose() * tau;
                out.set_column(c, &col);
            }
            out
        };
        let (j, h) = R1.jacobian_and_hessian(&x);
        close(&kk, &assemble(j, h), 1e-12, "R1 K from generated J, H");
        let (jc, hc) = diff::pose_jacobian_and_hessian(&R1, &x);
        close(&(s * kk * s), &(s * assemble(jc, hc) * s), 1e-6, "R1 K from differences");
    }
}

#[test]
fn r1_lanes_match_scalars() {
    let inputs = Inputs::new();
    assert_eq!(inputs.r1_poses, r1_poses());
    assert_eq!(inputs.r1_lanes.len(), 90);
    // Lanes take sin γ and cos γ from wide's vector polynomials, not libm: a few ulps apart.
    let tol = 1e-13;
    for (n, xs) in inputs.r1_lanes.iter().enumerate().step_by(15) {
        let j = R1.jacobian(xs);
        let (jj, hh) = R1.jacobian_and_hessian(xs);
        let kk = R1.stiffness(xs, &inputs.tau_lanes, &inputs.k_lanes);
        for l in 0..4 {
            let x = inputs.r1_poses[4 * n + l];
            assert_eq!(lane(xs, l), x);
            close(&lane(&j, l), &R1.jacobian(&x), tol, "R1 lane J");
            let (j1, h1) = R1.jacobian_and_hessian(&x);
            close(&lane(&jj, l), &j1, tol, "R1 lane J of J+H");
            for k in 0..3 {
                close(&lane(&hh[k], l), &h1[k], tol, "R1 lane H");
            }
            let k1 = R1.stiffness(&x, &inputs.tau, &inputs.k);
            close(&lane(&kk, l), &k1, tol, "R1 lane K");
        }
    }
}

#[test]
fn every_r1_case_sweeps_and_is_findable() {
    let inputs = Inputs::new();
    let all = cases::r1_cases();
    assert_eq!(all.len(), 15);
    for case in &all {
        (case.sweep)(&inputs);
        assert!(cases::R1_FUNCTIONS.contains(&case.function));
        let found = cases::find_r1(case.function, case.method).expect("findable");
        assert_eq!(found.sweep as usize, case.sweep as usize);
    }
    cases::r1none(&inputs);
    cases::r1none_x4(&inputs);
    assert_eq!(
        cases::r1_overhead(Method::GeneratedX4) as usize,
        cases::r1none_x4 as fn(&Inputs) as usize
    );
    assert!(cases::find_r1(Function::Ik, Method::Generated).is_none());
}

/// The forward-kinematics inputs: `θ` is the inverse kinematics of each path pose, the guess the
/// previous pose; one step from there gets at least ten times closer to the pose (the path
/// steps 1° at a time and the step converges quadratically), lanes agree with scalars, and the
/// pose is among the assembly modes at `θ`, declared.
#[test]
fn forward_inputs_step_to_the_path() {
    let inputs = Inputs::new();
    assert_eq!((inputs.forward.len(), inputs.r1_forward.len()), (360, 360));
    assert_eq!((inputs.forward_lanes.len(), inputs.r1_forward_lanes.len()), (90, 90));
    for k in (0..360).step_by(37) {
        let (theta, guess) = inputs.forward[k];
        assert_eq!(guess, inputs.poses[(k + 359) % 360]);
        let x = inputs.poses[k];
        assert!((Reference.forward_step(&theta, &guess) - x).norm() < 0.1 * (guess - x).norm());
        let modes = kinegen::forward::assembly_modes(&Reference, &inputs.thetas[k]).unwrap();
        assert!(modes.iter().any(|m| m.declared && (m.pose - x).norm() < 1e-9));
        let (theta, guess) = inputs.r1_forward[k];
        let x = inputs.r1_poses[k];
        assert!((R1.forward_step(&theta, &guess) - x).norm() < 0.1 * (guess - x).norm());
        let modes = kinegen::forward::assembly_modes(&R1, &inputs.r1_thetas[k]).unwrap();
        assert!(modes.iter().any(|m| m.declared && (m.pose - x).norm() < 1e-9));
    }
    for (n, (t, g)) in inputs.r1_forward_lanes.iter().enumerate().step_by(15) {
        let step = R1.forward_step(t, g);
        for l in 0..4 {
            let (t1, g1) = inputs.r1_forward[4 * n + l];
            close(&lane(&step, l), &R1.forward_step(&t1, &g1), 1e-12, "R1 lane forward_step");
        }
    }
    for (n, (t, g)) in inputs.forward_lanes.iter().enumerate().step_by(15) {
        let step = Reference.forward_step(t, g);
        for l in 0..4 {
            let (t1, g1) = inputs.forward[4 * n + l];
            close(&lane(&step, l), &Reference.forward_step(&t1, &g1), 1e-12, "lane forward_step");
        }
    }
}

/// The dynamics cases compute what they claim: the central-difference `W_dyn` (the reference
/// alternative) agrees with the generated one, for R0 and R1 with masses, to the accuracy of its
/// differences (steps 1e-3 mm and 1e-5 rad: truncation ~h², about 1e-6 relative here), and the
/// lanes equal `f64` (to 1e-12: wide's sin/cos for R1's γ are a few ulps from libm).
#[test]
fn dynamics_alternatives_agree() {
    use kinegen_bench::robot::{LoadedR0, LoadedR1};
    let inputs = Inputs::new();
    for (k, m) in inputs.motion.iter().enumerate().step_by(7) {
        let gen = LoadedR0.inverse_dynamics(&m.0, &m.1, &m.2);
        let cd = diff::inverse_dynamics(&LoadedR0, &m.0, &m.1, &m.2);
        close(&cd, &gen, 1e-6, "R0 central-difference W_dyn");
        let lanes = &inputs.motion_lanes[k / 4];
        let wide = LoadedR0.inverse_dynamics(&lanes.0, &lanes.1, &lanes.2);
        close(&lane(&wide, k % 4), &gen, 1e-12, "R0 lane W_dyn");
    }
    for (k, m) in inputs.r1_motion.iter().enumerate().step_by(7) {
        let gen = LoadedR1.inverse_dynamics(&m.0, &m.1, &m.2);
        let cd = diff::inverse_dynamics(&LoadedR1, &m.0, &m.1, &m.2);
        close(&cd, &gen, 1e-6, "R1 central-difference W_dyn");
        let lanes = &inputs.r1_motion_lanes[k / 4];
        let wide = LoadedR1.inverse_dynamics(&lanes.0, &lanes.1, &lanes.2);
        close(&lane(&wide, k % 4), &gen, 1e-12, "R1 lane W_dyn");
        let mass = LoadedR1.mass_matrix(&m.0);
        assert!(mass.symmetric_eigenvalues().min() > 0.0);
    }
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
