//! Robots shared by the tests.

use kinegen::Robot;

/// R0 of docs/model.md §6: equilateral base of side 400 mm, all links 200 mm, all elbows left.
#[derive(Robot, Debug, Clone, Copy, Default)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
pub struct Reference;

/// A three-chain robot whose geometry is read at run time.
#[derive(Robot, Debug, Clone, Copy, PartialEq)]
#[robot(task = "point")]
#[chain(base = self.base[0], proximal = self.a[0], distal = self.b[0], elbow = "left")]
#[chain(base = [self.base[1][0], self.base[1][1]], proximal = self.a[1], distal = self.b[1], elbow = "right")]
#[chain(base = self.base[2], proximal = self.a[2], distal = self.b[2], elbow = "left")]
pub struct Param3 {
    /// Base joints `A_i`, mm.
    pub base: [[f64; 2]; 3],
    /// Proximal lengths `a_i`, mm.
    pub a: [f64; 3],
    /// Distal lengths `b_i`, mm.
    pub b: [f64; 3],
}

/// A four-chain robot whose geometry and elbows are read at run time (elbows fixed per chain).
#[derive(Robot, Debug, Clone, Copy, PartialEq)]
#[robot(task = "point")]
#[chain(base = self.base[0], proximal = self.a[0], distal = self.b[0], elbow = "left")]
#[chain(base = self.base[1], proximal = self.a[1], distal = self.b[1], elbow = "right")]
#[chain(base = self.base[2], proximal = self.a[2], distal = self.b[2], elbow = "right")]
#[chain(base = self.base[3], proximal = self.a[3], distal = self.b[3], elbow = "left")]
pub struct Param4 {
    /// Base joints `A_i`, mm.
    pub base: [[f64; 2]; 4],
    /// Proximal lengths `a_i`, mm.
    pub a: [f64; 4],
    /// Distal lengths `b_i`, mm.
    pub b: [f64; 4],
}

/// The pose-task reference robots R1 and R2 of docs/model.md §9, as the runtime ships them.
pub use kinegen::reference::{R1, R2};

/// Declares a pose robot whose geometry, attachments included, is read at run time, one chain per
/// `index: elbow` pair. Written through `macro_rules!` on purpose: the derive must also accept
/// attributes assembled by another macro.
macro_rules! pose_robot {
    ($(#[$doc:meta])* $name:ident, $n:tt, [$($i:tt: $elbow:tt),*]) => {
        $(#[$doc])*
        #[derive(Robot, Debug, Clone, Copy, PartialEq)]
        #[robot(task = "pose")]
        $(#[chain(base = self.base[$i], proximal = self.a[$i], distal = self.b[$i], elbow = $elbow, platform = self.c[$i])])*
        pub struct $name {
            /// Base joints `A_i`, mm.
            pub base: [[f64; 2]; $n],
            /// Proximal lengths `a_i`, mm.
            pub a: [f64; $n],
            /// Distal lengths `b_i`, mm.
            pub b: [f64; $n],
            /// Attachment points `c_i` in the platform frame, mm.
            pub c: [[f64; 2]; $n],
        }
    };
}

pose_robot!(
    /// Three chains, elbows left, right, left, geometry and attachments read at run time.
    PoseParam3, 3, [0: "left", 1: "right", 2: "left"]
);
pose_robot!(
    /// Four chains, elbows left, right, left, right; see [`PoseParam3`].
    PoseParam4, 4, [0: "left", 1: "right", 2: "left", 3: "right"]
);
pose_robot!(
    /// Five chains, elbows left, right, left, right, left; see [`PoseParam3`].
    PoseParam5, 5, [0: "left", 1: "right", 2: "left", 3: "right", 4: "left"]
);
