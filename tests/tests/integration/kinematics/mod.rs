//! The generated kinematics of both tasks: inverse kinematics, `J`, `H`, stiffness, dynamics,
//! parameter derivatives, SIMD lanes and the derivative checker.

mod checker;
mod dynamics;
mod kinematics_prop;
mod lanes;
mod parameters;
mod pose_prop;
mod pose_reference;
mod reference;
mod stiffness;
mod symmetry;
