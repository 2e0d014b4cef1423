//! Compile-fail and compile-pass cases of `#[derive(Robot)]` (trybuild).
//!
//! One mistake per file in `ui/fail/`, named for the mistake, with the compiler output committed
//! beside it. Regenerate with `TRYBUILD=overwrite cargo test -p kinegen-tests --test ui` and read
//! the diff. The `.stderr` files come from this machine's toolchain.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/fail/*.rs");
    t.pass("ui/pass/*.rs");
}
