//! The robots the commands run on: the public reference robots of `kinegen::reference`, R0 of
//! docs/model.md §6 and the pose-task robots R1 and R2 of docs/model.md §9, all declared with the
//! derive.

use kinegen::nalgebra::Vector2;
pub use kinegen::reference::{R0 as Reference, R1, R2};

/// R0's base centroid `c` (mm), the centre of both of the paper's paths.
pub fn centroid() -> Vector2<f64> {
    kinegen::reference::R0::CENTROID
}
