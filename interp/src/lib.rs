//! # kinegen-interp
//!
//! A robot known only at run time: a TOML description (the format `build.rs` robots use, see
//! `kinegen_codegen::build`) read, validated and evaluated without compiling it. Every
//! generated method's straight-line program, the very one the generated code is emitted from,
//! runs as a [`Tape`] in any scalar, so a [`RuntimeRobot`] gives the same numbers as the derive
//! of the same robot and implements [`kinegen::ParallelRobot`]: inverse and forward
//! kinematics, `J`, `H`, the stiffness, the dynamics, every distribution method, the batch.
//!
//! ```
//! use kinegen::nalgebra::Vector2;
//! use kinegen::ParallelRobot;
//! use kinegen_interp::RuntimeRobot;
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/robots/four_chain.toml");
//! let robot = RuntimeRobot::<4, 2>::load(path)?;
//! let x = Vector2::new(200.0, 200.0); // mm
//! let theta = robot.inverse_kinematics(&x); // rad, the same as the generated code's
//! let j = robot.jacobian(&x);               // 4×2, 1/mm
//! assert_eq!(j.shape(), (4, 2));
//! // One Gauss–Newton step of forward kinematics from 1.4 mm away lands within a micrometre.
//! let step = robot.forward_step(&theta, &(x + Vector2::new(1.0, -1.0)));
//! assert!((step - x).norm() < 1e-3);
//! # Ok::<(), kinegen_interp::Error>(())
//! ```
//!
//! When the sizes are known only from the file, [`Description::load`] reads it and
//! [`with_robot!`] runs generic code on the robot with its sizes as constants (every chain count
//! of [`CHAINS`]). [`GeometryModel`] and [`TomlModel`] turn the description's geometric numbers
//! into parameters for `kinegen::calibrate::fit_model`.
//!
//! The conventions and units are the runtime's (`kinegen`): lengths in mm, angles in rad,
//! torques in N·mm.
#![warn(missing_docs)]

// First, so that `parallel_robot_methods!` is in scope in the modules below (a macro from
// `include!` is not reachable by path inside its own crate).
include!(concat!(env!("OUT_DIR"), "/parallel_robot_methods.rs"));

mod calibration;
#[doc(hidden)]
pub mod methods;
mod robot;
mod tape;
#[cfg(test)]
mod test_rng;

use std::path::PathBuf;

pub use calibration::{GeometryModel, TomlModel};
pub use robot::{Description, RuntimeRobot, CHAINS, MAX_SLOTS};
pub use tape::{Arithmetic, RealOps, Tape, F64};

/// The text of [`parallel_robot_methods!`] as `build.rs` wrote it, for the method-table test of
/// the project's integration tests, which checks its signatures against the trait's.
#[doc(hidden)]
pub const __PARALLEL_ROBOT_METHODS: &str =
    include_str!(concat!(env!("OUT_DIR"), "/parallel_robot_methods.rs"));

/// The paths [`parallel_robot_methods!`] names, so that it expands anywhere.
#[doc(hidden)]
pub mod __rt {
    pub use kinegen::nalgebra::{SMatrix, SVector};
    pub use kinegen::Real;
}

/// What can go wrong loading a run-time robot.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The file cannot be read, or the description has mistakes (each with line and column).
    #[error(transparent)]
    Description(#[from] kinegen_codegen::Error),
    /// A value is read from `self`, which only a compiled robot has.
    #[error(
        "{}: `{expression}` is read from `self`; a robot evaluated without compiling it needs \
         every value as a number",
        origin.display()
    )]
    RuntimeValue {
        /// The description.
        origin: PathBuf,
        /// The first such expression, for example `self.a[0]`.
        expression: String,
    },
    /// A chain count no run-time robot has (outside [`CHAINS`], or fewer chains than task
    /// coordinates).
    #[error(
        "{name}: {chains} chains for {dimension} task coordinates cannot be evaluated at run time \
         ({} to {} chains, and at least 3 for a pose robot)",
        CHAINS.start(),
        CHAINS.end()
    )]
    Unsupported {
        /// The robot's type name.
        name: String,
        /// Its chains.
        chains: usize,
        /// Its task dimension.
        dimension: usize,
    },
    /// The description has other sizes than the caller asked for.
    #[error(
        "{name} has {chains} chains and {dimension} task coordinates, not {want_chains} and \
         {want_dimension}"
    )]
    Size {
        /// The robot's type name.
        name: String,
        /// Its chains.
        chains: usize,
        /// Its task dimension.
        dimension: usize,
        /// The chains asked for.
        want_chains: usize,
        /// The task dimension asked for.
        want_dimension: usize,
    },
    /// A method's program needs more values than evaluation keeps on the stack.
    #[error("`{method}` of {name} needs more values than a run-time robot holds")]
    TooLarge {
        /// The robot's type name.
        name: String,
        /// The method.
        method: &'static str,
    },
}
