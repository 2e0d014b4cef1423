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

/// Each chapter of `docs/guide/` as doctests, like the README; `tests/readme.rs` fails when a
/// chapter is missing here, so a new one cannot go untested.
#[cfg(doctest)]
pub mod guide {
    #[doc = include_str!("../../docs/guide/README.md")]
    pub struct Index;
    #[doc = include_str!("../../docs/guide/declaring.md")]
    pub struct Declaring;
    #[doc = include_str!("../../docs/guide/build-script.md")]
    pub struct BuildScript;
    #[doc = include_str!("../../docs/guide/forward.md")]
    pub struct Forward;
    #[doc = include_str!("../../docs/guide/statics.md")]
    pub struct Statics;
    #[doc = include_str!("../../docs/guide/dynamics.md")]
    pub struct Dynamics;
    #[doc = include_str!("../../docs/guide/calibration.md")]
    pub struct Calibration;
    #[doc = include_str!("../../docs/guide/reliability.md")]
    pub struct Reliability;
    #[doc = include_str!("../../docs/guide/cli.md")]
    pub struct Cli;
}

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
