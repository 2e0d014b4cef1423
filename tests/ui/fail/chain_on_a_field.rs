use kinegen::Robot;

// The attributes belong on the struct; on a field they would be silently ignored.
#[derive(Robot)]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct R {
    #[chain(base = [200.0, 346.4], proximal = 200.0, distal = 200.0, elbow = "left")]
    third: f64,
}

fn main() {}
