use kinegen::Robot;

#[derive(Robot)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", rating = 300.0)]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [200.0, 346.4], proximal = 200.0, distal = 200.0, elbow = "left", rating = -1.0)]
struct R;

fn main() {}
