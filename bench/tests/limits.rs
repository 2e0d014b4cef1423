//! The ratings benchmarks' set-ups are what the report says they are (P5 reachable and well
//! conditioned at its centre, the preload signs, which loads are feasible), every sweep runs,
//! and the solvers of the comparison agree with kinegen's `preloaded` to their accuracy.

use kinegen::distribution::__at_jacobian::preload as preloaded;
use kinegen::distribution::kernel::{internal_force_signs, null_space_projector};
use kinegen::distribution::{DistributionError, Limits};
use kinegen::nalgebra::{SVector, Vector2, Vector3};
use kinegen::ParallelRobot;
use kinegen_bench::cases::Inputs;
use kinegen_bench::limits::{
    self, circle_setups, clarabel_direct, first_signs, limits_cases, microlp_direct,
    projected_signs, residual, solver_accuracy, solver_cases, violation, Bench, LimitsFunction,
    LimitsInputs, Setup, Solver,
};
use kinegen_bench::robot::{CENTRE, P5};
use kinegen_bench::{run, Options};

#[test]
fn p5_is_reachable_and_well_conditioned_at_its_centre() {
    let c = Vector2::from(CENTRE);
    P5.check_pose(&c).expect("reachable");
    for (r, psi) in P5.moment_arms(&c).iter().zip(P5.deviation_angles(&c).iter()) {
        assert!(r.abs() > 150.0, "moment arm {r} mm");
        // The deviation angle is far from 0 and ±π, where a chain is singular.
        assert!(psi.sin().abs() > 0.9, "ψ = {psi}");
    }
    let sv = P5.jacobian(&c).singular_values();
    assert!(sv.max() / sv.min() < 1.0 + 1e-12, "cond(J) = {}", sv.max() / sv.min());
    // R0's centroid stance: the same moment arms as R0 (−188.56 mm) to 0.1 mm.
    assert!(P5.moment_arms(&c).iter().all(|r| (r + 188.56).abs() < 0.1));
}

#[test]
fn p5_preload_signs_are_the_all_ones_null_vector() {
    let j = P5.jacobian(&Vector2::from(CENTRE));
    let p1 = null_space_projector(&j) * SVector::<f64, 5>::repeat(1.0);
    assert!((p1 - SVector::<f64, 5>::repeat(1.0)).amax() < 1e-12, "P·1 = {p1}");
    assert_eq!(projected_signs(&j), SVector::<f64, 5>::repeat(1.0));
    assert!(internal_force_signs(&j).is_none(), "three-dimensional null space");
}

/// `preloaded` under `limits` with the preload signs `signs`, the rest of `s` kept.
fn with_signs<const N: usize, const M: usize>(
    s: &Setup<N, M>,
    signs: SVector<f64, N>,
) -> Result<f64, DistributionError>
where
    kinegen::nalgebra::Const<M>: kinegen::task::TaskDim,
{
    let limits =
        Limits::new(s.limits.tau_max).with_preload(signs, SVector::repeat(limits::PRELOAD));
    preloaded(&s.j, &s.w, &limits).map(|r| r.utilisation)
}

#[test]
fn full_load_preload_is_infeasible_for_r0_and_r2_with_either_pattern() {
    let inputs = LimitsInputs::new();
    for signs in internal_force_signs(&inputs.r0.j).unwrap() {
        let e = with_signs(&inputs.r0, signs).unwrap_err();
        let DistributionError::Infeasible { preload_scale, .. } = e else { panic!("{e:?}") };
        assert!((preload_scale - 0.3713).abs() < 1e-3, "{preload_scale}");
    }
    for signs in internal_force_signs(&inputs.r2.j).unwrap() {
        let e = with_signs(&inputs.r2, signs).unwrap_err();
        let DistributionError::Infeasible { preload_scale, .. } = e else { panic!("{e:?}") };
        assert_eq!(preload_scale, 0.0);
    }
    // P5 holds it at the full load, and every robot at the light one.
    assert!(preloaded(&inputs.p5.j, &inputs.p5.w, &inputs.p5.limits).is_ok());
    assert!(preloaded(&inputs.r0_light.j, &inputs.r0_light.w, &inputs.r0_light.limits).is_ok());
    assert!(preloaded(&inputs.r2_light.j, &inputs.r2_light.w, &inputs.r2_light.limits).is_ok());
    assert!(preloaded(&inputs.p5_light.j, &inputs.p5_light.w, &inputs.p5_light.limits).is_ok());
    // The cells that return an error are exactly the full-load preload cells of R0 and R2.
    for case in limits_cases() {
        let error = limits::cell_error(case.function, case.robot, &inputs);
        let expected = case.function == LimitsFunction::Preloaded
            && matches!(case.robot, Bench::R0 | Bench::R2);
        assert_eq!(error.is_some(), expected, "{:?} on {:?}: {error:?}", case.function, case.robot);
    }
}

#[test]
fn every_limits_sweep_runs() {
    let inputs = Inputs::new();
    for case in limits_cases() {
        (case.sweep)(&inputs);
    }
    for case in solver_cases() {
        (case.sweep)(&inputs);
    }
}

#[test]
fn direct_solvers_agree_with_kinegen_at_the_timed_poses() {
    let inputs = LimitsInputs::new();
    fn check<const N: usize>(s: &Setup<N, 2>) {
        let reference = preloaded(&s.j, &s.w, &s.limits).expect("feasible");
        let m = microlp_direct(s).expect("microlp solves it");
        let c = clarabel_direct(s, false).expect("clarabel solves it");
        let t = clarabel_direct(s, true).expect("clarabel solves it at 1e-12");
        for (a, du, name) in [(&m, 1e-11, "microlp"), (&c, 1e-6, "clarabel"), (&t, 1e-10, "tight")]
        {
            assert!((a.u - reference.utilisation).abs() <= du, "{name}: u = {}", a.u);
            assert!(residual(s, a) <= 1e-12, "{name}: residual {:e}", residual(s, a));
            assert!(violation(s, a) <= 1e-9, "{name}: violation {:e}", violation(s, a));
        }
    }
    check(&inputs.r0_light);
    check(&inputs.p5);
    check(&inputs.p5_light);
}

#[test]
fn r0_comparison_accuracy_holds_over_the_circle() {
    // R0's problem is closed-form in kinegen: every circle pose is solved by every solver.
    for (solver, a) in Solver::ALL.into_iter().zip(solver_accuracy(Bench::R0)) {
        assert_eq!((a.poses, a.skipped, a.not_optimal), (361, 0, 0), "{solver:?}");
        assert!(a.residual <= 1e-13 && a.violation <= 1e-11, "{solver:?}: {a:?}");
        let du = if solver == Solver::Clarabel { 1e-6 } else { 1e-10 };
        assert!(a.du <= du, "{solver:?}: {a:?}");
    }
}

/// Every circle pose of P5's comparison that the direct solvers find feasible (`u ≤ 1`),
/// kinegen's `preloaded` solves too. A formulation in null-space coordinates failed at 52 of the
/// 361 poses (microlp gave up on rows whose rounding-level coefficients stood where the exact
/// basis has zeros); this keeps it from coming back.
#[test]
fn preloaded_solves_every_feasible_p5_circle_pose() {
    let setups = circle_setups(&P5, 1.0, projected_signs);
    let failures: Vec<usize> = setups
        .iter()
        .enumerate()
        .filter(|(_, s)| microlp_direct(s).is_some_and(|a| a.u <= 1.0))
        .filter(|(_, s)| preloaded(&s.j, &s.w, &s.limits).is_err())
        .map(|(n, _)| n)
        .collect();
    assert!(failures.is_empty(), "kinegen fails at {} poses: {failures:?}", failures.len());
}

#[test]
fn r0_signs_are_the_first_pattern() {
    let inputs = LimitsInputs::new();
    assert_eq!(inputs.r0.signs(), first_signs(&inputs.r0.j));
    assert_eq!(inputs.r0.signs(), Vector3::repeat(1.0));
}

#[test]
fn quick_report_has_the_limits_section() {
    let report = run(&Options::quick());
    let l = &report.limits;
    assert_eq!(l.rows.len(), LimitsFunction::ALL.len());
    let robots =
        |f| -> Vec<Bench> { l.row(f).expect("row").cells.iter().map(|c| c.robot).collect() };
    use Bench::{P5 as Q5, R0 as Q0, R2 as Q2};
    assert_eq!(robots(LimitsFunction::RatedMinMax), [Q0, Q2, Q5]);
    assert_eq!(robots(LimitsFunction::Inradius), [Q0, Q5]);
    assert_eq!(robots(LimitsFunction::InradiusAtMoment), [Q2]);
    assert_eq!(robots(LimitsFunction::Polygon), [Q0, Q5]);
    assert_eq!(robots(LimitsFunction::PolygonAtMoment), [Q2]);
    assert_eq!(robots(LimitsFunction::Signs), [Q0, Q2]);
    for f in [
        LimitsFunction::Preloaded,
        LimitsFunction::PreloadedLight,
        LimitsFunction::StiffestMinEigenvalue,
        LimitsFunction::StiffestDirection,
    ] {
        assert_eq!(robots(f), [Q0, Q2, Q5]);
    }
    for row in &l.rows {
        for c in &row.cells {
            assert!(c.ns > 0.0 && c.ns.is_finite() && c.min_ns <= c.ns);
        }
    }
    assert_eq!(l.solvers.len(), 8);
    for robot in [Q0, Q5] {
        let kinegen = l.solver(robot, Solver::Kinegen).expect("kinegen row");
        assert_eq!(kinegen.ratio, 1.0);
        let cell = l.row(limits::comparison_row(robot)).unwrap().cell(robot).unwrap();
        assert_eq!(kinegen.ns, cell.ns, "kinegen's row is the preload cell, timed once");
        for solver in Solver::ALL {
            let r = l.solver(robot, solver).expect("row");
            assert!(r.ns > 0.0 && r.accuracy.poses > 0, "{robot:?} {solver:?}");
        }
    }
    let text = report.to_string();
    for needle in ["actuator ratings", "preload LP", "microlp direct", "clarabel direct", "†"] {
        assert!(text.contains(needle), "table lacks {needle}:\n{text}");
    }
    let json: serde_json::Value = serde_json::from_str(&report.to_json()).expect("valid JSON");
    assert_eq!(json["limits"]["rows"][0]["function"], "rated-min-max");
    assert_eq!(json["limits"]["solvers"][1]["solver"], "microlp");
    assert!(json["limits"]["solvers"][0]["accuracy"]["residual"].is_number());
}
