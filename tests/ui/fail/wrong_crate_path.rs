use kinegen::Robot;

// One error for the path, not one per use of it in the generated code.
#[derive(Robot)]
#[robot(crate = ::kinegen_renamed)]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct R;

fn main() {}
