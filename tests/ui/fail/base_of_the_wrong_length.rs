use kinegen::Robot;

// A base written whole must be an `[f64; 2]`; a longer or shorter array is a type error at the
// expression (indexing it would panic at run time instead).
#[derive(Robot)]
#[chain(base = self.bases[0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct R {
    bases: [[f64; 3]; 1],
}

fn main() {}
