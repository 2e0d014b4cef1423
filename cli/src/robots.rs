//! The robots the commands run on: the public reference robots of `kinegen::reference`, R0 of
//! docs/model.md §6 and the pose-task robots R1 and R2 of docs/model.md §9, all declared with the
//! derive, or a robot described in a TOML file and evaluated at run time.

use std::path::PathBuf;

pub use kinegen::reference::{R0 as Reference, R1, R2};

pub use kinegen_paper::base_centroid;

/// The reference robots the commands know by name.
#[derive(clap::ValueEnum, Copy, Clone, Debug, PartialEq, Eq)]
pub enum RobotName {
    /// R0, the reference robot of the paper's point-task problem (equilateral base, 200 mm links).
    R0,
    /// R1, the classic 3-RRR with a moving platform.
    R1,
    /// R2, a redundant 4-RRR with a moving platform.
    R2,
}

/// A reference robot by name, or a TOML description.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RobotChoice {
    /// `r0`, `r1` or `r2`.
    Named(RobotName),
    /// A robot description, evaluated without compiling it.
    File(PathBuf),
}

/// `r0`, `r1`, `r2` (any case) or the path of a TOML description.
///
/// # Errors
/// A value that is neither a reference robot's name nor a path ending in `.toml`.
pub fn parse_robot(s: &str) -> Result<RobotChoice, String> {
    match s.to_ascii_lowercase().as_str() {
        "r0" => Ok(RobotChoice::Named(RobotName::R0)),
        "r1" => Ok(RobotChoice::Named(RobotName::R1)),
        "r2" => Ok(RobotChoice::Named(RobotName::R2)),
        l if l.ends_with(".toml") => Ok(RobotChoice::File(PathBuf::from(s))),
        _ => Err(format!("`{s}` is neither r0, r1, r2 nor a robot description ending in .toml")),
    }
}
