//! R0 (SPEC §6) and R1 (SPEC §9) declared with the derive, their declarations as source text for
//! the generator's operation counts, and the benchmark inputs: R0's circle poses, R1's poses and
//! fixed torques and stiffnesses.

use kinegen::nalgebra::{Vector2, Vector3};

/// Declares a robot and keeps its source text beside it in the constant `$source`, so the
/// operation counts are those of exactly the declaration the benchmarks run.
macro_rules! declare {
    ($(#[doc = $doc:literal])* $source:ident: $($item:tt)*) => {
        $($item)*

        $(#[doc = $doc])*
        pub const $source: &str = stringify!($($item)*);
    };
}

declare! {
    /// The source of the declaration of [`Reference`], for `kinegen_codegen::attr::parse_robot`.
    R0_SOURCE:
    /// R0 of SPEC §6: equilateral base of side 400 mm, all links 200 mm, all elbows left.
    #[derive(kinegen::Robot, Debug, Clone, Copy, Default)]
    #[robot(task = "point")]
    #[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
    #[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
    #[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
    pub struct Reference;
}

declare! {
    /// The source of the declaration of [`R1`], for `kinegen_codegen::attr::parse_robot`.
    R1_SOURCE:
    /// R1 of SPEC §9: the classic 3-RRR with a moving platform (task "pose", non-redundant).
    /// Bases on a circle of radius 300 mm at 90°, 210°, 330°; links 200 mm; attachments on a
    /// circle of radius 60 mm at the same angles; all elbows left. The same declaration as the
    /// workspace tests' `R1`.
    #[derive(kinegen::Robot, Debug, Clone, Copy, Default)]
    #[robot(task = "pose")]
    #[chain(base = [0.0, 300.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [0.0, 60.0])]
    #[chain(base = [-259.8076211353316, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-51.96152422706632, -30.0])]
    #[chain(base = [259.8076211353316, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [51.96152422706632, -30.0])]
    pub struct R1;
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
