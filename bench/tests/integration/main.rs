//! The benchmark crate's integration tests, in one test binary (each binary links the whole
//! dependency graph): the alternatives agree with the generated code, the command line, the
//! limits and parameter sections, and the report.

mod agree;
mod cli;
mod limits;
mod parameters;
mod report;
