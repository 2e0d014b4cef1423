//! Declared actuator ratings (`rating = ..` on every chain): what the derive and the TOML front
//! end make of them, and the distribution method that uses them.

use kinegen::distribution::kernel::min_max;
use kinegen::distribution::{distribute, DistributionError, Distributor, Method};
use kinegen::nalgebra::{Vector2, Vector3};
use kinegen::reference::R0;
use kinegen::{ParallelRobot, Robot};

/// R0 with unequal ratings, one of them read from the robot value at run time.
#[derive(Robot)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", rating = 300.0)]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", rating = 150.0)]
#[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left", rating = self.third)]
struct Rated {
    third: f64,
}

const C: [f64; 2] = [200.0, 115.47005383792515];

#[test]
fn declared_ratings_reach_the_trait() {
    let robot = Rated { third: 450.0 };
    assert_eq!(robot.ratings(), Some(Vector3::new(300.0, 150.0, 450.0)));
    assert_eq!(R0.ratings(), None);
}

#[test]
fn the_rated_method_minimises_utilisation_with_the_declared_ratings() {
    let robot = Rated { third: 450.0 };
    let (x, f) = (Vector2::from(C), Vector2::new(1.0, 1.0));
    let tau = distribute(&robot, &x, &f, Method::RatedMinMax).unwrap().tau;
    let explicit = Distributor::new(&robot)
        .with_ratings(Vector3::new(300.0, 150.0, 450.0))
        .distribute(&x, &f, Method::RatedMinMax)
        .unwrap();
    assert_eq!(tau, explicit.tau);
    // An independent check of optimality: the plain min-max of the torques per unit rating,
    // `τ′ = τ / τmax`, on the rows `τmax_i J_i` is the same problem (docs/model.md §11), and its
    // optimum is bounded below by every feasible point's utilisation.
    let j = robot.jacobian(&x);
    assert!((j.transpose() * tau - f).norm() < 1e-12);
    let u = (0..3).map(|i| tau[i].abs() / [300.0, 150.0, 450.0][i]).fold(0.0, f64::max);
    assert!((u - explicit.utilisation.expect("rated")).abs() < 1e-15);
    let equal = min_max(&j, &f);
    let u_equal = (0..3).map(|i| equal[i].abs() / [300.0, 150.0, 450.0][i]).fold(0.0, f64::max);
    assert!(u < u_equal, "rated {u} should beat the unrated min-max's {u_equal}");
    // Along the 1-D null line every torque vector is τ + t n; a scan finds nothing better.
    let n = kinegen::distribution::kernel::null_vector(&j);
    let best_scan = (-20_000..=20_000)
        .map(|k| {
            let t = tau + n * (k as f64 * 1e-3 / n.norm());
            (0..3).map(|i| t[i].abs() / [300.0, 150.0, 450.0][i]).fold(0.0, f64::max)
        })
        .fold(f64::INFINITY, f64::min);
    assert!(u <= best_scan + 1e-12, "{u} vs scan {best_scan}");
}

#[test]
fn the_rated_method_needs_ratings_and_checks_them() {
    let (x, f) = (Vector2::from(C), Vector2::new(1.0, 1.0));
    assert_eq!(
        distribute(&R0, &x, &f, Method::RatedMinMax).map(|d| d.tau),
        Err(DistributionError::NoRatings)
    );
    let bad = Rated { third: f64::NAN };
    assert_eq!(
        distribute(&bad, &x, &f, Method::RatedMinMax).map(|d| d.tau),
        Err(DistributionError::InvalidRating { chain: 2 })
    );
    assert_eq!(
        Distributor::new(&R0)
            .with_ratings(Vector3::new(1.0, 0.0, 1.0))
            .distribute(&x, &f, Method::RatedMinMax)
            .map(|d| d.tau),
        Err(DistributionError::InvalidRating { chain: 1 })
    );
}
