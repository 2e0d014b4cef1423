//! Forward kinematics (assembly modes, the solver, the generated Gauss–Newton step) and
//! calibration.

mod calibrate;
mod complete;
mod geometry_model;
mod modes;
mod step;
