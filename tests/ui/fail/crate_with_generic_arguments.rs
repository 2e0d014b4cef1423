use kinegen::Robot;

#[derive(Robot)]
#[robot(crate = kinegen::<f64>)]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct R;

fn main() {}
