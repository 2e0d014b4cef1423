//! R0 (SPEC §6) declared with the derive, its declaration as source text for the generator's
//! operation counts, and the benchmark inputs: the circle poses and fixed torques and stiffnesses.

use kinegen::nalgebra::{Vector2, Vector3};

/// Declares the robot and keeps its source text beside it, so the operation counts are those of
/// exactly the declaration the benchmarks run.
macro_rules! declare {
    ($($item:tt)*) => {
        $($item)*

        /// The source of the declaration of [`Reference`], for `kinegen_codegen::attr::parse_robot`.
        pub const R0_SOURCE: &str = stringify!($($item)*);
    };
}

declare! {
    /// R0 of SPEC §6: equilateral base of side 400 mm, all links 200 mm, all elbows left.
    #[derive(kinegen::Robot, Debug, Clone, Copy, Default)]
    #[robot(task = "point")]
    #[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
    #[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
    #[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
    pub struct Reference;
}

/// The number of circle poses (SPEC §6).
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

/// [`TORQUES`] as a vector.
pub fn torques() -> Vector3<f64> {
    Vector3::from(TORQUES)
}

/// [`STIFFNESSES`] as a vector.
pub fn stiffnesses() -> Vector3<f64> {
    Vector3::from(STIFFNESSES)
}
