#![deny(warnings)]

/// Generated code names everything by its full path, so it compiles without the prelude.
#[no_implicit_prelude]
mod bare {
    #[derive(::kinegen::Robot)]
    #[robot(task = "pose")]
    #[chain(base = [0.0, 300.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [0.0, 60.0])]
    #[chain(base = [-259.8, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-52.0, -30.0])]
    #[chain(base = [259.8, -150.0], proximal = 200.0, distal = self.d, elbow = "left", platform = [52.0, -30.0])]
    pub struct Bare {
        pub d: f64,
    }
}

use kinegen::ParallelRobot;

fn main() {
    let r = bare::Bare { d: 200.0 };
    let k = r.stiffness(
        &kinegen::nalgebra::Vector3::new(0.0, 0.0, 0.0),
        &kinegen::nalgebra::Vector3::new(1.0, 2.0, 3.0),
        &kinegen::nalgebra::Vector3::new(1e4, 1e4, 1e4),
    );
    assert!(k.iter().all(|v: &f64| v.is_finite()));
}
