//! The robots the commands run on, declared with the derive: the reference robot R0 of SPEC §6
//! and the pose-task reference robots R1 and R2 of SPEC §9.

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

/// R1 (SPEC §9): the classic 3-RRR with a moving platform. Bases on a circle of radius 300 mm
/// at 90°, 210°, 330°; links 200 mm; attachments on a circle of radius 60 mm; elbows left.
#[derive(Robot, Debug, Clone, Copy, Default)]
#[robot(task = "pose")]
#[chain(base = [0.0, 300.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [0.0, 60.0])]
#[chain(base = [-259.8076211353316, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-51.96152422706632, -30.0])]
#[chain(base = [259.8076211353316, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [51.96152422706632, -30.0])]
pub struct R1;

/// R2 (SPEC §9): a redundantly actuated 4-RRR. Square base of side 600 mm, links 205 mm, square
/// platform of side 100 mm, elbows left, right, left, right.
#[derive(Robot, Debug, Clone, Copy, Default)]
#[robot(task = "pose")]
#[chain(base = [-300, -300], proximal = 205, distal = 205, elbow = "left", platform = [-50, -50])]
#[chain(base = [300, -300], proximal = 205, distal = 205, elbow = "right", platform = [50, -50])]
#[chain(base = [300, 300], proximal = 205, distal = 205, elbow = "left", platform = [50, 50])]
#[chain(base = [-300, 300], proximal = 205, distal = 205, elbow = "right", platform = [-50, 50])]
pub struct R2;
