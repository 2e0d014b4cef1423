//! The robots (the runtime's reference R0, R1 and R2, with their declarations' source for the
//! generator's operation counts, and the five-chain P5 of the ratings benchmarks) and the
//! benchmark inputs: R0's circle poses, R1's poses and fixed torques and stiffnesses.

use kinegen::nalgebra::{Vector2, Vector3};

/// R0 (docs/model.md §6), R1 and R2 (docs/model.md §9), the runtime's public reference robots, and
/// R0 with moving masses (docs/model.md §12).
pub use kinegen::reference::{LoadedR0, R0 as Reference, R1, R2};

/// R1 with moving masses, for the dynamics benchmarks: R1's geometry, 0.15 kg links with a rod's
/// inertia (500 kg·mm²), rotors of 50 kg·mm², a 0.3 kg platform with its centre of mass 10 mm
/// off the reference point and 600 kg·mm² about it, standing in a vertical plane.
#[derive(kinegen::Robot, Debug, Clone, Copy, Default)]
#[robot(task = "pose", platform_mass = 0.3, platform_com = [10.0, 0.0], platform_inertia = 600.0, gravity = [0.0, -9810.0])]
#[chain(base = [0.0, 300.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [0.0, 60.0], proximal_mass = 0.15, proximal_inertia = 500.0, rotor_inertia = 50.0, distal_mass = 0.15, distal_inertia = 500.0)]
#[chain(base = [-259.8076211353316, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-51.96152422706632, -30.0], proximal_mass = 0.15, proximal_inertia = 500.0, rotor_inertia = 50.0, distal_mass = 0.15, distal_inertia = 500.0)]
#[chain(base = [259.8076211353316, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [51.96152422706632, -30.0], proximal_mass = 0.15, proximal_inertia = 500.0, rotor_inertia = 50.0, distal_mass = 0.15, distal_inertia = 500.0)]
pub struct LoadedR1;

/// P5: a point robot with five chains, for the preload and stiffness problems whose null space
/// has more than one dimension (here `5 − 2 = 3`: the linear-programme path of
/// `kinegen::distribution`). Bases on a regular pentagon of radius 230.9 mm around R0's base
/// centroid [`CENTRE`] (the first at 90°), links 200 mm, all elbows left: at the centre every
/// chain stands as R0's do (base distance 230.9 mm, about R0's 230.94), so it is reachable and
/// well conditioned there (the crate's tests check it).
#[derive(kinegen::Robot, Debug, Clone, Copy, Default)]
#[robot(task = "point")]
#[chain(base = [200.0, 346.3700538379252], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [-19.598949612550967, 186.82207783910053], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [64.28038524566793, -71.33197016325019], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [335.719614754332, -71.33197016325025], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [419.598949612551, 186.82207783910047], proximal = 200.0, distal = 200.0, elbow = "left")]
pub struct P5;

/// The lap period of the dynamics benchmarks (s): both paths at one lap per second.
pub const LAP: f64 = 1.0;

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

/// `(x, ẋ, ẍ)` along R0's circle at one lap per [`LAP`] (mm, mm/s, mm/s²).
pub fn circle_motion() -> Vec<(Vector2<f64>, Vector2<f64>, Vector2<f64>)> {
    let w = core::f64::consts::TAU / LAP;
    circle_poses()
        .into_iter()
        .map(|x| {
            let r = x - Vector2::from(CENTRE);
            (x, w * Vector2::new(-r.y, r.x), -w * w * r)
        })
        .collect()
}

/// `(X, Ẋ, Ẍ)` along R1's path of [`r1_poses`] at one lap per [`LAP`].
pub fn r1_motion() -> Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)> {
    let w = core::f64::consts::TAU / LAP;
    (0..POSES)
        .map(|k| {
            let t = core::f64::consts::TAU * k as f64 / POSES as f64;
            let (s, c) = t.sin_cos();
            let (s2, c2) = (2.0 * t).sin_cos();
            let x = Vector3::new(R1_RADIUS * c, R1_RADIUS * s, R1_ROTATION * s2);
            let xd = w * Vector3::new(-R1_RADIUS * s, R1_RADIUS * c, 2.0 * R1_ROTATION * c2);
            let xdd = w * w * Vector3::new(-R1_RADIUS * c, -R1_RADIUS * s, -4.0 * R1_ROTATION * s2);
            (x, xd, xdd)
        })
        .collect()
}
