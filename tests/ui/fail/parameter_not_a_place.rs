// `parameterized = "required"`: a method call cannot be written back by calibration.
use kinegen::Robot;

#[derive(Robot)]
#[robot(task = "point", parameterized = "required")]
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

fn main() {}
