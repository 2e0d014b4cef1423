//! Torque distribution for both tasks, against independent oracles, and the ratings, wrench
//! capability, preload and stiffness-shaping API (`limits`).

mod equilibrium;
mod lanes;
mod limits;
mod oracles;
mod point;
mod pose;
mod ratings;
mod verbs;
