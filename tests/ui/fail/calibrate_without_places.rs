// Without `parameterized = "required"` a robot with a method call implements `ParallelRobot`
// only; asking for its parameters is an error that says why.
use kinegen::{Parameterized, Robot};

#[derive(Robot)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = self.a, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = self.length(), distal = 200.0, elbow = "left")]
struct Arm {
    a: f64,
}

impl Arm {
    fn length(&self) -> f64 {
        self.a
    }
}

fn names<R: Parameterized<2, 2, 2>>() -> [&'static str; 2] {
    R::parameter_names()
}

fn main() {
    let _ = names::<Arm>();
}
