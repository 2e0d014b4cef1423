//! # kinegen-codegen
//!
//! The generator behind [kinegen](https://docs.rs/kinegen): it turns a declared planar parallel
//! robot (RRR chains) into straight-line Rust for its kinematics and statics. Users meet it in
//! two places, and those are its stable surface:
//!
//! - [`derive::expand`], the body of `#[derive(kinegen::Robot)]` (called by `kinegen-derive`);
//! - [`build`], for `build.rs`: a TOML robot description becomes a file in `OUT_DIR`
//!   ([`build::compile_robot_or_report`], [`build::Builder`], [`Error`]).
//!
//! ```no_run
//! // build.rs: `fn main` calls (a mistake fails the build with
//! // `robot.toml:line:column: message` errors, and no panic)
//! kinegen_codegen::build::compile_robot_or_report("robot.toml");
//! ```
//!
//! Inside, one module per stage, each taking the previous stage's types: `front` holds a reader
//! per syntax (`front::derive` for the attributes, `front::toml` for a description file), each
//! producing one raw description, and the validation they share, which makes a
//! `model::ValidRobot`; `kinematics` builds the robot's quantities in the
//! hash-consed expression graph of `expr` (simplified as it is built, differentiated
//! symbolically); each method of the `generate` tables is extracted from it into an arena of its
//! own, rewritten there (`share`), turned into a straight-line program by `lower` (common
//! subexpressions fall out there) and into tokens generic over the scalar by `emit`.
//! The conventions and formulas are in the repository's `docs/model.md`; `docs/architecture.md`
//! walks through the stages and how to add an attribute key or a generated method.
//!
//! Those stages are reachable through `kinegen_codegen::internals` with the `internals` feature, for the
//! project's own tests, benchmarks and tools. They are not a stable API: any release may change
//! them.
#![warn(missing_docs)]
// Without `internals` the interpreter and other test-facing helpers of the engine have no user.
#![cfg_attr(not(feature = "internals"), allow(dead_code))]

/// Declares the generator's stages: private, or public (hidden at the root, documented through
/// `internals`) with the `internals` feature.
macro_rules! stages {
    ($($stage:ident),* $(,)?) => {$(
        #[cfg(feature = "internals")]
        #[doc(hidden)]
        pub mod $stage;
        #[cfg(not(feature = "internals"))]
        mod $stage;
    )*};
}

stages!(emit, expr, front, generate, kinematics, lower, model, share);

#[cfg(feature = "build")]
pub mod build;
pub mod derive;
mod diff;
#[cfg(feature = "build")]
mod error;
mod simplify;
#[cfg(test)]
mod test_rng;

#[cfg(feature = "build")]
pub use error::{Diagnostic, Error};
pub use lower::OpCounts;

/// The generator's stages, for the project's tests, benchmarks and tools. **Unstable**: not
/// covered by semver; enable the `internals` feature only in code released with this crate.
#[cfg(feature = "internals")]
pub mod internals {
    pub use crate::emit;
    pub use crate::expr;
    pub use crate::front;
    pub use crate::generate;
    pub use crate::kinematics;
    pub use crate::lower;
    pub use crate::model;
    pub use crate::share::{share_reciprocals, sink_signs};
}
