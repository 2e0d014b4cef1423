//! Test-only robots and helpers shared by the integration tests of kinegen.
//!
//! The tests themselves live in `tests/tests/`; this library holds the robots they share so each
//! is expanded (and compiled) once.

#![deny(warnings)]

/// The README's Rust blocks, compiled and run as this crate's doctests (`cargo test
/// --workspace` runs them), so the README cannot go stale. Its TOML and build-script blocks are
/// checked against the files they copy by `tests/readme.rs`.
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
pub struct Readme;

pub mod expansion;
pub mod forward;
pub mod robots;
pub mod sample;

/// The proptest configuration of the property tests: 256 cases unless `PROPTEST_CASES` asks for
/// more, failures saved to `tests/proptest-regressions/<name>.txt` (commit those files).
pub fn proptest_config(name: &str) -> proptest::test_runner::Config {
    let path: &'static str = Box::leak(format!("proptest-regressions/{name}.txt").into_boxed_str());
    proptest::test_runner::Config {
        failure_persistence: Some(Box::new(proptest::test_runner::FileFailurePersistence::Direct(
            path,
        ))),
        ..proptest::test_runner::Config::with_cases(
            proptest::test_runner::Config::default().cases.max(256),
        )
    }
}
