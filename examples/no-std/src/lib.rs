//! Generated kinematics in a `#![no_std]` library: one robot from the derive, one from a TOML
//! description compiled by `build.rs`. Everything here is `core` only and allocation-free.
#![no_std]

use kinegen::nalgebra::{SMatrix, Vector2};
use kinegen::{ParallelRobot, Robot};

include!(concat!(env!("OUT_DIR"), "/five_bar.rs"));

/// A three-chain robot with its link lengths read at run time.
#[derive(Robot)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = self.a, distal = self.b, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = self.a, distal = self.b, elbow = "left")]
#[chain(base = [200.0, 346.41016151377545], proximal = self.a, distal = self.b, elbow = "left")]
pub struct Tripod {
    /// Proximal length, mm.
    pub a: f64,
    /// Distal length, mm.
    pub b: f64,
}

/// The Jacobian of the tripod at `x` (mm), or `None` where it is unreachable or singular.
pub fn tripod_jacobian(robot: &Tripod, x: Vector2<f64>) -> Option<SMatrix<f64, 3, 2>> {
    robot.try_jacobian(&x).ok()
}

/// The joint angles of the five-bar at `x` (mm), in single precision as a microcontroller
/// would use them.
pub fn five_bar_angles(x: Vector2<f32>) -> [f32; 2] {
    FiveBar.inverse_kinematics(&x).into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_robots_evaluate() {
        let t = Tripod { a: 200.0, b: 200.0 };
        let j = tripod_jacobian(&t, Vector2::new(200.0, 115.47005383792515)).expect("reachable");
        let sv = j.singular_values();
        assert!((sv.max() / sv.min() - 1.0).abs() < 1e-9);
        assert!(tripod_jacobian(&t, Vector2::new(2000.0, 0.0)).is_none());
        let angles = five_bar_angles(Vector2::new(0.0, 180.0));
        let exact = FiveBar.inverse_kinematics(&Vector2::<f64>::new(0.0, 180.0));
        for i in 0..2 {
            assert!((f64::from(angles[i]) - exact[i]).abs() < 1e-5);
        }
    }
}
