use kinegen::Robot;

#[derive(Robot)]
#[robot(task = "pose")]
#[chain(base = [0.0, 300.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [0.0, 60.0])]
#[chain(base = [-259.8, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-52.0, -30.0])]
struct R;

fn main() {}
