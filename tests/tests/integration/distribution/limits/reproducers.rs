//! Reproducers: failing cases of the soaks, kept as fixed tests.

use super::*;

/// `J` (column-major) and the rest of a failing case of the soak.
fn reproducer<const N: usize>(
    j: &[f64],
    w: &[f64],
    tau_max: &[f64],
    signs: &[f64],
    torque: &[f64],
) -> Case<N, 2> {
    let j = SMatrix::<f64, N, 2>::from_column_slice(j);
    let w = Vector2::from_column_slice(w);
    let spec = Spec {
        tau_max: SVector::from_column_slice(tau_max),
        preload: Some((SVector::from_column_slice(signs), SVector::from_column_slice(torque))),
    };
    Case { j, w, spec, aff: Affine::new(&j, &w).unwrap() }
}

/// Bug: with a null space of two or more dimensions, `preloaded` returns `SolverFailed` on
/// ordinary, well-conditioned cases (about 0.5 % of the 4×2 soak, 3 % of the 5×2 one), feasible
/// and infeasible. microlp reports "constraint 4 spans 5.5e19": the runtime's null-space basis
/// (Gram–Schmidt on the projector's columns) has entries of `~1e-17` where it is exactly zero
/// (at the earlier pivots), and those reach the simplex's rows as coefficients next to ones of
/// order `1/τmax`. Feasible here (the oracle's least utilisation is 0.72).
#[test]
fn preloaded_two_dimensional_null_space_feasible_reproducer() {
    let c = reproducer::<5>(
        &[
            -0.0008779449789961854,
            -4.6243678751673516e-5,
            0.0019127288661949845,
            0.0026605200993733494,
            0.012239679829512698,
            0.003735376518944152,
            -0.004167542125627766,
            0.0024949994880049137,
            -0.0005409663754030518,
            0.005613666507962421,
        ],
        &[-0.5481853790484267, 0.3154903049724019],
        &[
            244.82580145280377,
            79.90225543710618,
            407.08527655619736,
            79.41184136867946,
            77.56510032809685,
        ],
        &[-1.0, -1.0, 1.0, -1.0, -1.0],
        &[
            3.7497715497381803,
            28.616075817109984,
            139.1172401164721,
            16.017101850653383,
            15.685590783157426,
        ],
    );
    let (want, _) = oracle::preloaded(&c.aff, &c.spec).unwrap();
    assert!(want < 0.73, "the case is feasible with room: u* = {want}");
    let r = preloaded(&c.j, &c.w, &c.limits()).expect("a feasible case");
    balanced(&c.j, &r.tau, &c.w).unwrap();
    within(&r.tau, &c.spec).unwrap();
    assert!((r.utilisation - want).abs() <= 1e-8 * want, "{} vs {want}", r.utilisation);
}

/// The same bug on an infeasible case: the preload's signs cannot be met at all (the oracle's
/// margin is −1.48), so the answer is `Infeasible { cause: Preload, preload_scale: 0, .. }`.
#[test]
fn preloaded_two_dimensional_null_space_infeasible_reproducer() {
    let c = reproducer::<4>(
        &[
            -0.002401269685326761,
            0.0004787244471298694,
            0.0011794908050291638,
            0.003765548524670505,
            0.006362604849660978,
            0.008159488929562182,
            -0.003125277402080428,
            0.0036118727079631724,
        ],
        &[1.4682511613176588, -21.157627267095567],
        &[744.2268584412132, 561.7064943457876, 2289.253967144978, 589.2600839484143],
        &[-1.0, 1.0, 1.0, 1.0],
        &[332.93736255828236, 202.91863501954367, 399.90454726065184, 36.63873913187645],
    );
    assert!(oracle::preload_margin(&c.j, &c.w, &c.spec) < -1.0);
    let (u_rated, _) = oracle::rated(&c.aff, &c.spec);
    match preloaded(&c.j, &c.w, &c.limits()) {
        Err(DistributionError::Infeasible { cause, preload_scale, load_margin }) => {
            assert_eq!(cause, Infeasibility::Preload);
            assert_eq!(preload_scale, 0.0);
            assert!((load_margin * u_rated - 1.0).abs() <= 1e-8);
        }
        other => panic!("{other:?}"),
    }
}
