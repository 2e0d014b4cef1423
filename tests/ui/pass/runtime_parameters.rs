#![deny(warnings)]

use kinegen::nalgebra::Vector2;
use kinegen::{ParallelRobot, Robot};

/// Every kind of runtime value: a whole base, one coordinate, lengths, a method call.
#[derive(Robot)]
#[robot(task = "point", crate = ::kinegen)]
#[chain(base = self.bases[0], proximal = self.a, distal = self.b(), elbow = "left")]
#[chain(base = [self.x1, -10.0], proximal = self.a, distal = self.b(), elbow = "right")]
pub struct Adjustable {
    bases: [[f64; 2]; 1],
    x1: f64,
    a: f64,
    b_len: f64,
}

impl Adjustable {
    fn b(&self) -> f64 {
        self.b_len
    }
}

fn main() {
    let r = Adjustable { bases: [[-100.0, 0.0]], x1: 100.0, a: 150.0, b_len: 150.0 };
    let theta = r.inverse_kinematics(&Vector2::new(0.0, 150.0));
    assert!(theta.iter().all(|v: &f64| v.is_finite()));
}
