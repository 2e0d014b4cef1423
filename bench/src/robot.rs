//! The robots (the runtime's reference R0 and R1, with their declarations' source for the
//! generator's operation counts) and the benchmark inputs: R0's circle poses, R1's poses and
//! fixed torques and stiffnesses.

use kinegen::nalgebra::{Vector2, Vector3};

/// R0 (docs/model.md §6) and R1 (docs/model.md §9), the runtime's public reference robots.
pub use kinegen::reference::{R0 as Reference, R1};

/// The source of `kinegen::reference`, where [`Reference`] and [`R1`] are declared, so the
/// operation counts are those of exactly the declarations the benchmarks run.
pub const REFERENCE_SOURCE: &str = include_str!("../../runtime/src/reference.rs");

/// The number of circle poses (docs/model.md §6).
pub const POSES: usize = 360;

/// The centre of the circular path, R0's base centroid (mm).
pub const CENTRE: [f64; 2] = [200.0, 115.47005383792515];

/// The radius of the circular path (mm): diameter 100 mm.
pub const RADIUS: f64 = 50.0;

/// The load of the circular path (N), for `min_max`.
pub const LOAD: [f64; 2] = [1.0, 1.0];

/// The fixed actuator torques (N·mm) of the stiffness benchmarks, of the size the circle's
/// minimum-norm torques have.
pub const TORQUES: [f64; 3] = [120.0, -80.0, 45.0];

/// The fixed actuator stiffnesses (N·mm/rad) of the stiffness benchmarks.
pub const STIFFNESSES: [f64; 3] = [1.0e4, 1.2e4, 0.8e4];

/// The 360 poses of R0's circular path: `c + 50 (cos t, sin t)`, `t = 2π k / 360`.
pub fn circle_poses() -> Vec<Vector2<f64>> {
    (0..POSES)
        .map(|k| {
            let t = core::f64::consts::TAU * k as f64 / POSES as f64;
            Vector2::new(CENTRE[0] + RADIUS * t.cos(), CENTRE[1] + RADIUS * t.sin())
        })
        .collect()
}

/// The radius of R1's path of platform centres (mm).
pub const R1_RADIUS: f64 = 20.0;

/// The amplitude of R1's platform rotation along the path (rad): 10°.
pub const R1_ROTATION: f64 = 10.0 * core::f64::consts::PI / 180.0;

/// R1's 360 poses: `(x, y, γ) = (20 cos t, 20 sin t, 10° sin 2t)`, `t = 2π k / 360`; all
/// reachable and well away from singularities (the tests check it).
pub fn r1_poses() -> Vec<Vector3<f64>> {
    (0..POSES)
        .map(|k| {
            let t = core::f64::consts::TAU * k as f64 / POSES as f64;
            Vector3::new(R1_RADIUS * t.cos(), R1_RADIUS * t.sin(), R1_ROTATION * (2.0 * t).sin())
        })
        .collect()
}

/// [`TORQUES`] as a vector (R0's and R1's stiffness benchmarks).
pub fn torques() -> Vector3<f64> {
    Vector3::from(TORQUES)
}

/// [`STIFFNESSES`] as a vector.
pub fn stiffnesses() -> Vector3<f64> {
    Vector3::from(STIFFNESSES)
}
