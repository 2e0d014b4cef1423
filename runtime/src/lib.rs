//! # kinegen
//!
//! Closed-form, branch-free kinematics and statics for planar parallel robots built from RRR
//! chains, generated at build time, plus the runtime that uses them.
//!
//! Declare a robot with `#[derive(Robot)]`; the macro builds every quantity symbolically
//! (inverse kinematics, passive joints, moment arms, link angles, the Jacobian `J` and its
//! derivative `H`), simplifies it, shares common subexpressions and emits straight-line Rust that
//! is generic over the scalar, so the same function runs on `f64`, `f32` or SIMD lanes.
//!
//! ```
//! use kinegen::nalgebra::Vector2;
//! use kinegen::{ParallelRobot, Robot};
//!
//! /// The reference robot R0: equilateral base of side 400 mm, all links 200 mm.
//! #[derive(Robot)]
//! #[robot(task = "point")]
//! #[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
//! #[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
//! #[chain(base = [200.0, 346.41016151377545], proximal = 200.0, distal = 200.0, elbow = "left")]
//! pub struct Reference;
//!
//! let x = Vector2::<f64>::new(200.0, 115.47005383792515); // the base centroid, mm
//! let psi = Reference.link_angles(&x);              // interior angles at B_i, rad
//! assert!((psi[0].to_degrees() - 70.53).abs() < 0.01);
//! let j = Reference.jacobian(&x);                   // θ̇ = J ẋ, 1/mm
//! let r = Reference.moment_arms(&x);                // signed, mm
//! assert!((j[(0, 0)] * r[0] - Reference.distal_directions(&x)[0].x).abs() < 1e-12);
//! ```
//!
//! ## Conventions
//! Lengths in mm, forces in N, torques in N·mm, angles in rad (counter-clockwise), actuator
//! stiffness in N·mm/rad. `cross(u, v) = u.x·v.y − u.y·v.x`, `perp(v) = (−v.y, v.x)`.
//! Chain `i` has base joint `A_i` (actuated), proximal link `a_i` to the passive elbow `B_i`,
//! distal link `b_i` to the end-effector `C`, and elbow sign `σ_i` (+1 left of `A_i → C`).
//! `J` has row `i` = `s_iᵀ / r_i` with `s_i` the unit distal direction and `r_i` the signed moment
//! arm (`sign(r_i) = −σ_i`); statics are `F = Jᵀ τ`.
//!
//! ## Failure modes
//! The generated functions never panic and never branch: at an unreachable pose (a chain cannot
//! close) or a singular one (`r_i = 0`) they return non-finite numbers. The `try_` methods of
//! [`ParallelRobot`] check the pose first and return a [`KinematicsError`] instead; an `Ok` from
//! them holds only finite numbers.
//!
//! ## Beyond kinematics
//! The same declaration gives the exact Cartesian stiffness
//! [`stiffness`](ParallelRobot::stiffness) `K = Jᵀ diag(k) J + Σ τ_i ∂(J_iᵀ)/∂x` and the paper's
//! screw model [`screw_stiffness`](ParallelRobot::screw_stiffness) (docs/model.md §3), and with
//! declared masses the mass matrix and the loads of motion.
//!
//! A robot may also come from a TOML file compiled by `build.rs`, with the same keys and checks
//! (no proc macro at the user's compile time; mistakes are `file:line:column` compiler errors):
//!
//! ```ignore
//! // build.rs, with kinegen-codegen in [build-dependencies]
//! fn main() {
//!     kinegen_codegen::build::compile_robot_or_report("robot.toml");
//! }
//! ```
//! and in the crate `include!(concat!(env!("OUT_DIR"), "/haptic_shift.rs"));` (the file is
//! named after the robot's `name`, in snake case). See `kinegen_codegen::build` for the format.
//!
//! [`distribution`] splits a load over redundant actuators: min-norm, weighted, exact min-max,
//! and, with actuator ratings, the rated min-max, the exact wrench capability, anti-backlash
//! preload and stiffness shaping (docs/model.md §11);
//! [`motion`] adds the loads of motion (mass matrix, Coriolis and weights, generated from the
//! declared bodies' energy) for a robot that moves.
//! [`batch`] evaluates slices of poses on the widest SIMD lanes the CPU offers, detected at run
//! time.
//! [`forward`] goes from measured actuator angles back to the pose: [`forward::solve`] (the
//! checked Gauss–Newton loop over the generated [`ParallelRobot::forward_step`]) and
//! `forward::assembly_modes` (every pose that closes the loops; needs the `alloc` feature, on
//! with `std`).
//!
//! ## Features
//! `std` (default; implies `alloc`), `alloc` (heap allocation without `std`: enables
//! `forward::assembly_modes` and the wrench polygons, which return a `Vec`), `lp` (default;
//! implies `std`: the `microlp` simplex solver for preload and stiffness problems whose null
//! space has two or more dimensions) and `derive` (default; re-exports `#[derive(Robot)]`).
//! Without `std` the crate is `no_std` on libm; everything else works without an allocator.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;

// Lets the derive's `::kinegen::…` paths resolve inside this crate (for `reference`).
extern crate self as kinegen;

pub mod batch;
#[cfg(feature = "std")]
pub mod calibrate;
mod checked;
pub mod distribution;
pub mod forward;
pub mod motion;
mod parameters;
#[cfg(feature = "derive")]
pub mod reference;
mod robot;
pub mod task;
pub mod testing;

#[doc(hidden)]
#[path = "private.rs"]
pub mod __private;

pub use checked::{KinematicsError, SINGULAR_RATIO};
pub use parameters::Parameterized;
pub use robot::{ChainGeometry, Elbow, ParallelRobot};

// The macro's own documentation (every key, with its unit) shows here through the re-export.
#[cfg(feature = "derive")]
pub use kinegen_derive::Robot;

pub use nalgebra;
pub use simba;

/// The scalar bound of every generated function: `f32`, `f64` and simba's SIMD lanes (such as
/// `simba::simd::WideF64x4`) qualify.
pub trait Real: nalgebra::SimdRealField + Copy {}

impl<T: nalgebra::SimdRealField + Copy> Real for T {}
