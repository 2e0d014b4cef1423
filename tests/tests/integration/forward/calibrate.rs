//! `kinegen::calibrate::fit` on simulated measurements (docs/model.md §13): a robot built off its
//! drawing produces encoder readings at known poses; the fit, started from the drawing, must find
//! the built robot again. The oracle is the simulation itself: the true parameters and offsets
//! are known, and the fit never sees them.

use std::f64::consts::PI;

use kinegen::calibrate::{fit, CalibrationError, Options, Sample, Unknown};
use kinegen::nalgebra::{SVector, Vector2, Vector3};
use kinegen::{ParallelRobot, Parameterized};
use kinegen_tests::robots::{Param3, PoseParam3};
use kinegen_tests::sample::SplitMix;

/// R0's geometry with every base coordinate and length as a parameter.
fn nominal() -> Param3 {
    Param3 {
        base: [[0.0, 0.0], [400.0, 0.0], [200.0, 346.410_161_513_775_45]],
        a: [200.0; 3],
        b: [200.0; 3],
    }
}

/// A robot off `nominal` by up to `mm` in every parameter, and offsets up to `deg`.
fn perturbed<R: Parameterized<N, M, P> + Clone, const N: usize, const M: usize, const P: usize>(
    nominal: &R,
    rng: &mut SplitMix,
    mm: f64,
    deg: f64,
) -> (R, SVector<f64, N>) {
    let mut r = nominal.clone();
    let p = nominal.parameters().map(|v| v + rng.range(-mm, mm));
    r.set_parameters(&p);
    (r, SVector::from_fn(|_, _| rng.range(-deg, deg).to_radians()))
}

/// Encoder readings `θ(x; p_true) − o_true` (plus noise of standard deviation `sigma`) at `poses`.
fn measure<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    offsets: &SVector<f64, N>,
    poses: &[SVector<f64, M>],
    sigma: f64,
    rng: &mut SplitMix,
) -> Vec<Sample<N, M>> {
    poses
        .iter()
        .map(|x| Sample {
            pose: *x,
            angles: robot.inverse_kinematics(x) - offsets
                + SVector::from_fn(|_, _| sigma * gauss(rng)),
        })
        .collect()
}

/// A standard normal sample (Box–Muller).
fn gauss(rng: &mut SplitMix) -> f64 {
    let (u, v) = (rng.unit().max(1e-300), rng.unit());
    (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
}

/// 30 poses spread over R0's central workspace (within 80 mm of the centroid).
fn point_poses(rng: &mut SplitMix, count: usize) -> Vec<Vector2<f64>> {
    (0..count)
        .map(|_| {
            let (r, t) = (80.0 * rng.unit().sqrt(), 2.0 * PI * rng.unit());
            Vector2::new(200.0 + r * t.cos(), 115.470_053_837_925_15 + r * t.sin())
        })
        .collect()
}

#[test]
fn noise_free_samples_recover_the_built_robot() {
    let mut rng = SplitMix(30);
    for _ in 0..20 {
        let (built, offsets) = perturbed(&nominal(), &mut rng, 1.0, 0.5);
        let samples = measure(&built, &offsets, &point_poses(&mut rng, 30), 0.0, &mut rng);
        let mut model = nominal();
        let c = fit(&mut model, &samples, &Options::default()).expect("fit");
        assert_eq!(c.rank, 15, "R0 with offsets is fully identifiable from generic poses");
        assert!(c.unidentifiable.is_empty());
        for j in 0..12 {
            let e = (model.parameters()[j] - built.parameters()[j]).abs();
            assert!(e < 1e-9, "{}: off by {e:e} mm", Param3::parameter_names()[j]);
        }
        assert!(
            (c.offsets - offsets).amax() < 1e-9,
            "offsets off by {:e}",
            (c.offsets - offsets).amax()
        );
        assert!(c.rms < 1e-12 && c.rms_before > 1e-4, "rms {} before {}", c.rms, c.rms_before);
    }
}

#[test]
fn noise_free_pose_samples_recover_the_built_robot() {
    let mut rng = SplitMix(31);
    let r = 300.0;
    let nominal = PoseParam3 {
        base: [0.0, 120.0, 240.0]
            .map(|d: f64| [r * (d + 90.0).to_radians().cos(), r * (d + 90.0).to_radians().sin()]),
        a: [200.0; 3],
        b: [200.0; 3],
        c: [0.0, 120.0, 240.0].map(|d: f64| {
            [60.0 * (d + 90.0).to_radians().cos(), 60.0 * (d + 90.0).to_radians().sin()]
        }),
    };
    for _ in 0..10 {
        let (built, offsets) = perturbed(&nominal, &mut rng, 1.0, 0.5);
        let poses: Vec<Vector3<f64>> = (0..30)
            .map(|_| {
                Vector3::new(rng.range(-40.0, 40.0), rng.range(-40.0, 40.0), rng.range(-0.3, 0.3))
            })
            .collect();
        let samples = measure(&built, &offsets, &poses, 0.0, &mut rng);
        let mut model = nominal;
        let c = fit(&mut model, &samples, &Options::default()).expect("fit");
        assert_eq!(c.rank, 21, "unidentifiable: {:?}", c.unidentifiable);
        assert!((model.parameters() - built.parameters()).amax() < 1e-9);
        assert!((c.offsets - offsets).amax() < 1e-9);
    }
}

/// With encoder noise of σ = 1e-4 rad, each fitted unknown's error against the truth, divided by
/// the reported standard deviation, must behave like a standard normal: within 3σ in at least 95 %
/// of cases (99.7 % expected), and a mean square within 15 % of 1: over 3000 values that is about
/// three standard errors, and it fails a covariance 20 % off (σ̂² divided by m instead of m − rank).
#[test]
fn reported_covariance_matches_the_scatter() {
    let mut rng = SplitMix(32);
    let trials: usize =
        std::env::var("KINEGEN_TRIALS").ok().and_then(|v| v.parse().ok()).unwrap_or(200);
    let (mut within, mut total, mut square) = (0usize, 0usize, 0.0);
    // Trials whose every unknown is within 3σ: for 15 independent normals 0.9973¹⁵ ≈ 96 %, and
    // with σ estimated from the 75 residual degrees of freedom (t tails) about 94.6 %, so this
    // reading is reported, not asserted. Trials whose error lies inside the 3σ-equivalent
    // ellipsoid of the covariance, `errᵀ C⁻¹ err ≤ χ²₁₅(0.9973) ≈ 34.8` (Wilson–Hilferty), are
    // asserted instead.
    let mut whole_trials = 0usize;
    let mut inside = 0usize;
    for _ in 0..trials {
        let (built, offsets) = perturbed(&nominal(), &mut rng, 1.0, 0.5);
        let samples = measure(&built, &offsets, &point_poses(&mut rng, 30), 1e-4, &mut rng);
        let mut model = nominal();
        let c = fit(&mut model, &samples, &Options::default()).expect("fit");
        let sd = c.standard_deviations().expect("full rank");
        let cov = c.covariance.clone().expect("full rank");
        let mut err = kinegen::nalgebra::DVector::zeros(c.unknowns.len());
        let mut all = true;
        for (k, u) in c.unknowns.iter().enumerate() {
            let e = match *u {
                Unknown::Parameter { index, .. } => {
                    model.parameters()[index] - built.parameters()[index]
                }
                Unknown::Offset(i) => c.offsets[i] - offsets[i],
            };
            err[k] = e;
            let z = e / sd[k];
            within += usize::from(z.abs() <= 3.0);
            all &= z.abs() <= 3.0;
            square += z * z;
            total += 1;
        }
        whole_trials += usize::from(all);
        let d2 = (err.transpose() * cov.cholesky().expect("positive definite").solve(&err))[0];
        inside += usize::from(d2 <= 34.8);
    }
    let fraction = within as f64 / total as f64;
    let mean_square = square / total as f64;
    let trial_fraction = whole_trials as f64 / trials as f64;
    let ellipsoid = inside as f64 / trials as f64;
    println!(
        "within 3σ: {fraction:.4} of values, every unknown in {trial_fraction:.3} of trials; \
         inside the 3σ ellipsoid in {ellipsoid:.3} of trials; mean z²: {mean_square:.3}"
    );
    assert!(ellipsoid >= 0.95, "only {ellipsoid} of trials inside the 3σ ellipsoid");
    assert!(fraction >= 0.95, "only {fraction} within 3σ");
    assert!((0.85..1.15).contains(&mean_square), "mean z² = {mean_square}");
}

#[test]
fn repeated_poses_report_what_they_cannot_see() {
    // One pose, measured 20 times: the data fix three combinations (one angle per actuator) and
    // nothing else. The fit must say so and leave the rest where it started.
    let mut rng = SplitMix(33);
    let (built, offsets) = perturbed(&nominal(), &mut rng, 1.0, 0.5);
    let x = Vector2::new(210.0, 120.0);
    let samples = measure(&built, &offsets, &vec![x; 20], 0.0, &mut rng);
    let mut model = nominal();
    let c = fit(&mut model, &samples, &Options::default()).expect("fit");
    assert_eq!(c.rank, 3);
    assert_eq!(c.unidentifiable.len(), 12);
    assert!(c.covariance.is_none());
    assert!(c.rms < 1e-12);
    // Each reported direction is one the data cannot see: moving the fit 1e-3 along it changes
    // the residuals only to second order (≈ 1e-3² × the angles' curvature, about 1e-10), where a
    // direction that is seen changes them by about 1e-3 × |∂θ/∂p| ≈ 5e-6.
    let residuals = |m: &Param3, o: &SVector<f64, 3>| {
        samples.iter().map(|s| (s.angles - m.inverse_kinematics(&s.pose) + o).norm()).sum::<f64>()
    };
    let at_fit = residuals(&model, &c.offsets);
    for d in &c.unidentifiable {
        let (mut moved, mut o) = (model, c.offsets);
        let mut p = model.parameters();
        for (u, v) in &d.components {
            match *u {
                Unknown::Parameter { index, .. } => p[index] += 1e-3 * v,
                Unknown::Offset(i) => o[i] += 1e-3 * v,
            }
        }
        moved.set_parameters(&p);
        let change = (residuals(&moved, &o) - at_fit).abs();
        assert!(change < 1e-8, "moving along {d} changes the residuals by {change:e}");
    }
    // And a direction that is seen (the first proximal length alone) does change them.
    let mut seen = model;
    seen.a[0] += 1e-3;
    assert!((residuals(&seen, &c.offsets) - at_fit).abs() > 1e-7);
}

#[test]
fn fixed_parameters_stay_and_offsets_can_be_left_out() {
    let mut rng = SplitMix(34);
    let (mut built, _) = perturbed(&nominal(), &mut rng, 1.0, 0.5);
    built.base = nominal().base;
    let samples = measure(&built, &SVector::zeros(), &point_poses(&mut rng, 30), 0.0, &mut rng);
    let mut model = nominal();
    let bases = [0, 1, 4, 5, 8, 9];
    let c =
        fit(&mut model, &samples, &Options::default().fix(&bases).without_offsets()).expect("fit");
    assert_eq!(c.unknowns.len(), 6);
    assert_eq!(c.offsets, SVector::<f64, 3>::zeros());
    assert_eq!(model.base, nominal().base);
    assert!((model.parameters() - built.parameters()).amax() < 1e-9);
}

#[test]
fn bad_input_gives_typed_errors_and_leaves_the_robot() {
    let mut rng = SplitMix(35);
    let (built, offsets) = perturbed(&nominal(), &mut rng, 1.0, 0.5);
    let good = measure(&built, &offsets, &point_poses(&mut rng, 30), 0.0, &mut rng);
    let mut model = nominal();
    // 4 samples: 12 residuals for 15 unknowns.
    assert_eq!(
        fit(&mut model, &good[..4], &Options::default()),
        Err(CalibrationError::TooFewSamples { residuals: 12, unknowns: 15 })
    );
    let mut nan = good.clone();
    nan[7].angles[1] = f64::NAN;
    assert_eq!(
        fit(&mut model, &nan, &Options::default()),
        Err(CalibrationError::NonFinite { sample: 7 })
    );
    let mut far = good.clone();
    far[3].pose = Vector2::new(200.0, 900.0);
    assert_eq!(
        fit(&mut model, &far, &Options::default()),
        Err(CalibrationError::Unreachable { sample: 3, chain: 0 })
    );
    assert_eq!(
        fit(&mut model, &good, &Options::default().fix(&[12])),
        Err(CalibrationError::InvalidFixed { index: 12, parameters: 12 })
    );
    let capped = Options { max_iterations: 1, ..Options::default() };
    assert!(matches!(
        fit(&mut model, &good, &capped),
        Err(CalibrationError::NoConvergence { iterations: 1, .. })
    ));
    assert_eq!(model, nominal(), "the robot is written only on success");
    assert_eq!(
        CalibrationError::Unreachable { sample: 3, chain: 0 }.to_string(),
        "chain A1 cannot reach the pose of sample 4 with the starting geometry"
    );
}

/// Encoders that report in [0, 2π) instead of (−π, π], or after whole turns, give the same fit:
/// residuals are wrapped.
#[test]
fn whole_turns_in_the_readings_change_nothing() {
    let mut rng = SplitMix(36);
    let (built, offsets) = perturbed(&nominal(), &mut rng, 1.0, 0.5);
    let samples = measure(&built, &offsets, &point_poses(&mut rng, 30), 0.0, &mut rng);
    let turned: Vec<Sample<3, 2>> = samples
        .iter()
        .enumerate()
        .map(|(k, s)| Sample {
            pose: s.pose,
            angles: s.angles.map(|a| a + 2.0 * PI * ((k % 3) as f64 - 1.0)),
        })
        .collect();
    let (mut a, mut b) = (nominal(), nominal());
    let ca = fit(&mut a, &samples, &Options::default()).expect("fit");
    let cb = fit(&mut b, &turned, &Options::default()).expect("fit");
    assert!((a.parameters() - b.parameters()).amax() < 1e-9);
    assert!((ca.offsets - cb.offsets).amax() < 1e-12);
    assert!((b.parameters() - built.parameters()).amax() < 1e-9);
}

/// A sample where a chain is stretched straight (a singular pose: `∂θ/∂p` is infinite there) is
/// a typed error, not a hang in the SVD.
#[test]
fn a_sample_at_a_singular_pose_is_an_error() {
    let mut rng = SplitMix(37);
    let (built, offsets) = perturbed(&nominal(), &mut rng, 0.0, 0.0);
    let mut samples = measure(&built, &offsets, &point_poses(&mut rng, 30), 0.0, &mut rng);
    // Chain 0 stretched: 400 mm from its base, at 30°.
    let x = Vector2::new(400.0 * 30f64.to_radians().cos(), 400.0 * 30f64.to_radians().sin());
    samples[5] = Sample { pose: x, angles: built.inverse_kinematics(&x) };
    let mut model = nominal();
    let result = fit(&mut model, &samples, &Options::default());
    // Reachable to rounding at the starting geometry, so the fit starts and meets the
    // non-finite Jacobian in its first iteration.
    assert!(matches!(result, Err(CalibrationError::Degenerate { iterations: 1 })), "{result:?}");
    assert_eq!(model, nominal());
}
