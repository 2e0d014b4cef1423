//! The integration tests of kinegen, in one test binary (each binary links the whole dependency
//! graph, so one per crate keeps CI's build short), with a module per area:
//!
//! - [`codegen`]: the front ends (derive attributes, TOML, build scripts), their errors and
//!   messages, and the code they generate (snapshots, straight-line bodies, the method table);
//! - [`symbolic`]: the expression engine behind the generator;
//! - [`kinematics`]: the generated kinematics, stiffness, dynamics and parameter derivatives;
//! - [`forward`]: forward kinematics and calibration;
//! - [`distribution`]: torque distribution, its oracles, and the ratings and limits API;
//! - [`batch`], [`readme`], and [`layout`] (at most twelve test binaries in the workspace).
//!
//! Run one area or one file with a filter, e.g. `cargo test -p kinegen-tests --test integration
//! -- distribution::limits`. The compile-fail cases are the `ui` binary beside this one.

mod distribution_support;
mod limits_support;

mod batch;
mod codegen;
mod distribution;
mod forward;
mod kinematics;
mod layout;
mod readme;
mod symbolic;
