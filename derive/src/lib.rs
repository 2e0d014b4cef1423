//! The `#[derive(Robot)]` macro of [kinegen](https://docs.rs/kinegen).
//!
//! This crate is a thin shell: parsing, validation and code generation live in
//! `kinegen_codegen::derive`, so tests and the CLI can call them without a compiler plugin.
//! Use it through the `kinegen` crate, which re-exports it.

use proc_macro::TokenStream;

/// Implements `kinegen::ParallelRobot` for a struct declared with `#[robot(..)]` and one
/// `#[chain(..)]` per chain. See the `kinegen` crate documentation for the attribute keys.
#[proc_macro_derive(Robot, attributes(robot, chain))]
pub fn derive_robot(input: TokenStream) -> TokenStream {
    kinegen_codegen::derive::expand(input.into()).into()
}
