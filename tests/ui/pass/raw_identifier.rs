#![deny(warnings)]

use kinegen::nalgebra::Vector2;
use kinegen::{ParallelRobot, Robot};

/// A type whose name is a keyword, written as a raw identifier.
#[derive(Robot)]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[allow(non_camel_case_types)]
pub struct r#match;

fn main() {
    let theta = r#match.inverse_kinematics(&Vector2::new(200.0, 100.0));
    assert!(theta.iter().all(|v: &f64| v.is_finite()));
}
