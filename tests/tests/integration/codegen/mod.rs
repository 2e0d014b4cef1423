//! The front ends (derive attributes, TOML descriptions, build scripts), what they report on bad
//! input, and the code they generate.

mod branch_free;
mod build_script;
mod errors;
mod front_fuzz;
mod front_parity;
mod messages;
mod method_table;
mod reliability;
mod snapshots;
mod toml;
mod toml_runtime;
