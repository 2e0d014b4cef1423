use kinegen::Robot;

// A runtime length must be an `f64`; the error points at the expression.
#[derive(Robot)]
#[chain(base = [0.0, 0.0], proximal = self.a, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct R {
    a: f32,
}

fn main() {}
