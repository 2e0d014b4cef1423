//! The `kinegen` command's integration tests, in one test binary (each binary links the whole
//! dependency graph), with a module per command or concern: each runs the built binary
//! (`CARGO_BIN_EXE_kinegen`) and reads back what it prints and writes.

mod calibrate;
mod errors;
mod figures;
mod forward;
mod generate;
mod hygiene;
mod map;
mod own_robot;
mod paper;
mod paper_bounds;
