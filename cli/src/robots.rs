//! The robots the commands run on: the reference robot R0 of SPEC §6, declared with the derive.

use kinegen::nalgebra::Vector2;
use kinegen::Robot;

/// R0 (SPEC §6): equilateral base of side 400 mm, all links 200 mm, all elbows left.
#[derive(Robot, Debug, Clone, Copy, Default)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
pub struct Reference;

/// R0's base centroid `c` (mm), the centre of both of the paper's paths.
pub fn centroid() -> Vector2<f64> {
    Vector2::new(200.0, 115.47005383792515)
}
