#![deny(warnings)]

use kinegen::nalgebra::Vector2;
use kinegen::{ParallelRobot, Robot};

/// Values passed through `macro_rules!` fragments (`$e:expr`, `$l:literal`) arrive wrapped in
/// invisible groups; they read as if written out. (A `self.` value must be written in the
/// macro's body: `self` passed in from outside is another `self` to rustc's hygiene.)
macro_rules! five_bar {
    ($name:ident, $x:expr, $a:literal, $elbow:literal, $b:expr) => {
        #[derive(Robot)]
        #[chain(base = [0.0, 0.0], proximal = $a, distal = $b, elbow = $elbow)]
        #[chain(base = [$x, 0.0], proximal = $a, distal = self.b, elbow = "left")]
        pub struct $name {
            b: f64,
        }
    };
}

five_bar!(Macro, 400.0, 200.0, "left", 200.0);
five_bar!(Negative, -400.0, 200, "right", 2e2);

fn main() {
    let r = Macro { b: 200.0 };
    let theta = r.inverse_kinematics(&Vector2::new(200.0, 100.0));
    assert!(theta.iter().all(|v: &f64| v.is_finite()));
    let n = Negative { b: 200.0 };
    assert!(n.jacobian(&Vector2::new(-200.0, 100.0)).iter().all(|v: &f64| v.is_finite()));
}
