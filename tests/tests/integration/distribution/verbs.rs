//! The robot-level verbs of the distribution (`distribute`, `Distributor`): the limits they use
//! (the robot's declared ratings unless overridden), the one result type they return, and that
//! each is its kernel on the robot's `J`, checked. The oracles are the kernels on `J` and a
//! utilisation computed here by hand.

use kinegen::distribution::kernel::{
    internal_force_signs, min_max, min_norm, rated_min_max, wrench_inradius,
    wrench_inradius_at_moment,
};
use kinegen::distribution::{
    distribute, DistributionError, Distributor, Limits, Method, StiffnessTarget,
};
use kinegen::nalgebra::{SVector, Vector2, Vector3, Vector4};
use kinegen::reference::{R0, R2};
use kinegen::{ParallelRobot, Robot};

/// R0 with declared ratings of 300, 150 and 450 N·mm.
#[derive(Robot)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", rating = 300.0)]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", rating = 150.0)]
#[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left", rating = 450.0)]
struct Rated;

const DECLARED: [f64; 3] = [300.0, 150.0, 450.0];

/// `max_i |τ_i| / τmax_i`, written out.
fn by_hand<const N: usize>(tau: &SVector<f64, N>, tau_max: &[f64]) -> f64 {
    tau.iter().zip(tau_max).map(|(t, m)| t.abs() / m).fold(0.0, f64::max)
}

#[test]
fn every_method_reports_the_utilisation_under_the_declared_ratings() {
    let (x, f) = (R0::CENTROID + Vector2::new(10.0, -5.0), Vector2::new(1.5, -0.5));
    for method in Method::ALL.into_iter().chain([Method::RatedMinMax]) {
        let d = distribute(&Rated, &x, &f, method).expect("a regular pose");
        let u = d.utilisation.expect("Rated declares ratings");
        assert!((u - by_hand(&d.tau, &DECLARED)).abs() <= 1e-15 * u, "{method}");
        assert!((d.margin().unwrap() - 1.0 / u).abs() <= 1e-12 / u, "{method}");
        assert_eq!(d.peak(), d.tau.iter().fold(0.0, |m: f64, t| m.max(t.abs())));
        assert!(d.stiffness.is_none());
        // The same geometry without ratings gives the same torques and no utilisation.
        if method != Method::RatedMinMax {
            let plain = distribute(&R0, &x, &f, method).expect("R0");
            assert_eq!(plain.tau, d.tau, "{method}");
            assert_eq!(plain.utilisation, None);
        }
    }
    // The rated method is the kernel on J with the declared ratings, bit for bit.
    let j = Rated.jacobian(&x);
    let kernel = rated_min_max(&j, &f, &Vector3::from(DECLARED));
    let d = distribute(&Rated, &x, &f, Method::RatedMinMax).unwrap();
    assert_eq!(d.tau, kernel.tau);
    assert_eq!(d.utilisation, Some(kernel.utilisation));
    assert_eq!(
        distribute(&R0, &x, &f, Method::MinNorm).unwrap().tau,
        min_norm(&R0.jacobian(&x), &f)
    );
    assert_eq!(distribute(&R0, &x, &f, Method::MinMax).unwrap().tau, min_max(&R0.jacobian(&x), &f));
}

#[test]
fn given_ratings_override_the_declared_ones() {
    let (x, f) = (R0::CENTROID, Vector2::new(1.0, 1.0));
    let given = Vector3::new(100.0, 200.0, 50.0);
    let declared = Distributor::new(&Rated);
    assert_eq!(declared.ratings(), Some(Vector3::from(DECLARED)));
    let over = declared.with_ratings(given);
    assert_eq!(over.ratings(), Some(given));
    let d = over.distribute(&x, &f, Method::RatedMinMax).unwrap();
    assert_eq!(d.tau, rated_min_max(&Rated.jacobian(&x), &f, &given).tau);
    assert!((d.utilisation.unwrap() - by_hand(&d.tau, given.as_slice())).abs() < 1e-15);
    // A rating that is not a finite positive number is refused by every verb, not only the
    // rated ones.
    let bad = Distributor::new(&R0).with_ratings(Vector3::new(1.0, f64::NAN, 1.0));
    for method in Method::ALL {
        assert_eq!(
            bad.distribute(&x, &f, method).map(|d| d.tau),
            Err(DistributionError::InvalidRating { chain: 1 })
        );
    }
    assert_eq!(bad.wrench_inradius(&x), Err(DistributionError::InvalidRating { chain: 1 }));
}

#[test]
fn the_rated_verbs_need_ratings() {
    let (x, f) = (R0::CENTROID, Vector2::new(1.0, 1.0));
    let none = Distributor::new(&R0);
    assert_eq!(none.ratings(), None);
    assert_eq!(none.distribute(&x, &f, Method::RatedMinMax), Err(DistributionError::NoRatings));
    assert_eq!(none.preload(&x, &f), Err(DistributionError::NoRatings));
    let k = Vector3::repeat(1e3);
    assert_eq!(
        none.stiffen(&x, &f, &k, StiffnessTarget::MinEigenvalue),
        Err(DistributionError::NoRatings)
    );
    assert_eq!(none.wrench_inradius(&x), Err(DistributionError::NoRatings));
}

#[test]
fn preload_and_stiffen_meet_the_limits_and_report_what_they_found() {
    let (x, f) = (R0::CENTROID, Vector2::new(1.0, 1.0));
    let j = R0.jacobian(&x);
    let [_, s] = internal_force_signs(&j).expect("a one-dimensional null space");
    let pre = Vector3::repeat(5.0);
    let motors = Distributor::new(&R0).with_ratings(Vector3::repeat(300.0)).with_preload(s, pre);
    let least = motors.preload(&x, &f).unwrap();
    let k = Vector3::repeat(1e3);
    let best = motors.stiffen(&x, &f, &k, StiffnessTarget::MinEigenvalue).unwrap();
    for d in [&least, &best] {
        assert!((j.transpose() * d.tau - f).norm() <= 1e-10 * f.norm());
        assert!((0..3).all(|i| s[i] * d.tau[i] >= pre[i] - 1e-9), "{}", d.tau);
        let u = d.utilisation.unwrap();
        assert!(u <= 1.0 + 1e-12 && (u - by_hand(&d.tau, &[300.0; 3])).abs() < 1e-15);
    }
    // `stiffen` reports K at its torques (the generated stiffness) and the target's value.
    let stiffness = best.stiffness.expect("stiffen reports K");
    assert_eq!(stiffness.matrix, R0.stiffness(&x, &best.tau, &k));
    let lambda = |tau| R0.stiffness(&x, tau, &k).symmetric_eigenvalues().min();
    assert!((stiffness.value - lambda(&best.tau)).abs() <= 1e-12 * stiffness.value.abs());
    assert!(stiffness.value >= lambda(&least.tau) - 1e-12);
    assert!(least.stiffness.is_none());
    // `with_limits` is `with_ratings` and `with_preload` together.
    let limits = Limits::new(Vector3::repeat(300.0)).with_preload(s, pre);
    assert_eq!(Distributor::new(&R0).with_limits(limits).preload(&x, &f), Ok(least));
    // A preload the ratings cannot carry is a typed error, not a clipped `Ok`.
    let heavy = Distributor::new(&R0)
        .with_ratings(Vector3::repeat(300.0))
        .with_preload(s, Vector3::repeat(290.0));
    assert!(matches!(heavy.preload(&x, &f), Err(DistributionError::Infeasible { .. })));
}

#[test]
fn the_checked_inradius_is_the_kernels_at_a_reachable_pose() {
    let x = R0::CENTROID;
    let rated = Distributor::new(&Rated);
    let want = wrench_inradius(&Rated.jacobian(&x), &Vector3::from(DECLARED));
    assert_eq!(rated.wrench_inradius(&x), Ok(want));
    assert!(matches!(
        rated.wrench_inradius(&Vector2::new(900.0, 0.0)),
        Err(DistributionError::Kinematics(_))
    ));
    // A point robot has no moment to slice at.
    assert_eq!(rated.wrench_inradius_at_moment(&x, 1.0), Err(DistributionError::NonFiniteInput));
    // The pose task: the force slice at a moment, as the kernel computes it.
    let x3 = Vector3::new(0.0, 0.0, 0.05);
    let tau_max = Vector4::repeat(300.0);
    let r2 = Distributor::new(&R2).with_ratings(tau_max);
    let want = wrench_inradius_at_moment(&R2.jacobian(&x3), &tau_max, 20.0);
    assert_eq!(r2.wrench_inradius_at_moment(&x3, 20.0), Ok(want));
    assert!(want > 0.0);
}
