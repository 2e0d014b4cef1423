use kinegen::Robot;

#[derive(Robot)]
#[robot(task = "point", colour = "red")]
#[chain(base = [0.0, 0.0], proximal = -1.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = "long", elbow = "sideways")]
struct R;

fn main() {}
