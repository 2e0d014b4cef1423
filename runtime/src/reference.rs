//! The public reference robots: R0 of the paper's problem (docs/model.md §6) and the pose-task
//! robots R1 and R2 (docs/model.md §9), declared with `#[derive(Robot)]` like any user robot.
//!
//! ```
//! use kinegen::nalgebra::{Vector2, Vector3};
//! use kinegen::reference::{R0, R1};
//! use kinegen::ParallelRobot;
//!
//! let psi = R0.link_angles(&R0::CENTROID);
//! assert!((psi[0].to_degrees() - 70.53).abs() < 0.01);
//! let r = R1.moment_arms(&Vector3::<f64>::zeros());
//! assert!((r[0] + 192.0).abs() < 1e-9);
//! # let _ = Vector2::<f64>::zeros();
//! ```

use nalgebra::Vector2;

use crate::Robot;

/// R0: the reference robot of the paper's problem (docs/model.md §6). Equilateral base of side
/// 400 mm, all links 200 mm, all elbows left. At its base centroid every `ψ_i = 70.53°`,
/// `r_i = −188.56` mm and `cond(J) = 1`.
#[derive(Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
pub struct R0;

impl R0 {
    /// The base centroid `c` (mm), the centre of both of the paper's paths.
    pub const CENTROID: Vector2<f64> = Vector2::new(200.0, 115.47005383792515);
}

/// R0 with moving masses, for dynamics (docs/model.md §12): aluminium links of 200 mm and
/// 0.15 kg each, with a uniform rod's inertia about its centre `m L²/12 = 500` kg·mm², centres of
/// mass at mid-link, and a 0.5 kg payload at the end-effector. Horizontal (no gravity), no rotor
/// inertia. The geometry is [`R0`]'s.
#[derive(Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(task = "point", payload_mass = 0.5)]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", proximal_mass = 0.15, proximal_inertia = 500.0, distal_mass = 0.15, distal_inertia = 500.0)]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", proximal_mass = 0.15, proximal_inertia = 500.0, distal_mass = 0.15, distal_inertia = 500.0)]
#[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left", proximal_mass = 0.15, proximal_inertia = 500.0, distal_mass = 0.15, distal_inertia = 500.0)]
pub struct LoadedR0;

/// R1: the classic 3-RRR with a moving platform (docs/model.md §9, non-redundant). Bases on a
/// circle of radius 300 mm at 90°, 210°, 330°; links 200 mm; attachments on a circle of radius
/// 60 mm at the same angles; all elbows left. At `X = 0`: `ψ_i = 73.7398°`, `r_i = −192` mm.
#[derive(Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(task = "pose")]
#[chain(base = [0.0, 300.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [0.0, 60.0])]
#[chain(base = [-259.8076211353316, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-51.96152422706632, -30.0])]
#[chain(base = [259.8076211353316, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [51.96152422706632, -30.0])]
pub struct R1;

/// R2: a redundantly actuated 4-RRR with a moving platform (docs/model.md §9, 1-D null space).
/// Square base of side 600 mm, links 205 mm, square platform of side 100 mm, elbows left, right,
/// left, right. At `X = 0`: `ψ_i = 119.1574°`, `r_i = ∓179.0234` mm.
#[derive(Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(task = "pose")]
#[chain(base = [-300, -300], proximal = 205, distal = 205, elbow = "left", platform = [-50, -50])]
#[chain(base = [300, -300], proximal = 205, distal = 205, elbow = "right", platform = [50, -50])]
#[chain(base = [300, 300], proximal = 205, distal = 205, elbow = "left", platform = [50, 50])]
#[chain(base = [-300, 300], proximal = 205, distal = 205, elbow = "right", platform = [-50, 50])]
pub struct R2;
