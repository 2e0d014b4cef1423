use kinegen::Robot;

#[derive(Robot)]
#[robot(task = "point")]
struct R;

fn main() {}
