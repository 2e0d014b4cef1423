#![deny(warnings)]

use kinegen::nalgebra::Vector2;
use kinegen::{ParallelRobot, Robot};

/// R0 with integers and explicit negative zero written as a user might.
#[derive(Robot)]
#[robot(task = "point")]
#[chain(base = [0, 0], proximal = 200, distal = 200, elbow = "left")]
#[chain(base = [400.0, -0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "right")]
pub struct Reference;

fn main() {
    let j = Reference.jacobian(&Vector2::new(200.0, 115.0));
    assert!(j.iter().all(|v: &f64| v.is_finite()));
}
