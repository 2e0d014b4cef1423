//! Test-only robots and helpers shared by the integration tests of kinegen.
//!
//! The tests themselves live in `tests/tests/`; this library holds the robots they share so each
//! is expanded (and compiled) once.

#![deny(warnings)]

pub mod robots;
pub mod sample;
