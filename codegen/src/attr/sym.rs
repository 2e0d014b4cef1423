//! Attribute names and keys, in one place so parser, messages and suggestions agree.

/// `#[robot(..)]`.
pub const ROBOT: &str = "robot";
/// `#[chain(..)]`.
pub const CHAIN: &str = "chain";

/// `task = "point" | "pose"` in `#[robot]`.
pub const TASK: &str = "task";
/// `crate = path` in `#[robot]`.
pub const CRATE: &str = "crate";
/// The keys `#[robot]` accepts.
pub const ROBOT_KEYS: &[&str] = &[TASK, CRATE];

/// `base = [x, y]` in `#[chain]`.
pub const BASE: &str = "base";
/// `proximal = a` in `#[chain]`.
pub const PROXIMAL: &str = "proximal";
/// `distal = b` in `#[chain]`.
pub const DISTAL: &str = "distal";
/// `elbow = "left" | "right"` in `#[chain]`.
pub const ELBOW: &str = "elbow";
/// `platform = [cx, cy]` in `#[chain]`, pose task only.
pub const PLATFORM: &str = "platform";
/// The keys `#[chain]` accepts; all but `platform` are required (that one for the pose task).
pub const CHAIN_KEYS: &[&str] = &[BASE, PROXIMAL, DISTAL, ELBOW, PLATFORM];
