//! Snapshots of what `#[derive(Robot)]` generates: the prettyplease-formatted expansion of each
//! fixture in `tests/fixtures/`, and the operation counts of every generated function.
//!
//! Review changes with `cargo insta review` (or run with `INSTA_UPDATE=new` and read the
//! `.snap.new` files) before accepting them: the expansion is the product, so a snapshot diff is a
//! change of the generated code.

use std::fmt::Write as _;

use kinegen_codegen::derive;
use kinegen_codegen::internals::{front, generate};

/// R0 (docs/model.md §6), as declared in `src/robots.rs`.
const REFERENCE: &str = include_str!("../../../fixtures/reference.rs");
/// `Param3` of `src/robots.rs`: every value a runtime parameter, elbows left, right, left.
const PARAM3: &str = include_str!("../../../fixtures/param3.rs");
/// Literals and runtime values mixed in one chain, integer and negative literals, `crate = ..`.
const MIXED: &str = include_str!("../../../fixtures/mixed.rs");
/// R1 (docs/model.md §9) as `kinegen::reference` declares it: the classic 3-RRR with a moving platform.
const R1: &str = include_str!("../../../fixtures/r1.rs");
/// R0 with moving masses (docs/model.md §12), as `kinegen::reference` declares it.
const LOADED_R0: &str = include_str!("../../../fixtures/loaded_r0.rs");
/// R2 (docs/model.md §9) as `kinegen::reference` declares it: a redundant 4-RRR with a moving platform.
const R2: &str = include_str!("../../../fixtures/r2.rs");

fn parse(src: &str) -> syn::DeriveInput {
    syn::parse_str(src).expect("fixtures are valid derive inputs")
}

/// The derive's output for a fixture, formatted as a file.
fn expand(src: &str) -> String {
    let tokens = derive::expand(quote::ToTokens::into_token_stream(parse(src)));
    let file = syn::parse_file(&tokens.to_string()).expect("the expansion parses as a file");
    prettyplease::unparse(&file)
}

/// One line per generated function: its name and operation counts.
fn op_counts(src: &str) -> String {
    let robot = front::derive::parse_robot(&parse(src)).expect("fixture is valid");
    let mut out = String::new();
    for f in generate::functions(&robot) {
        let c = f.counts();
        writeln!(out, "{:<22} {c}, total {}", f.method.name, c.total()).unwrap();
    }
    out
}

#[test]
fn expansion_reference() {
    insta::assert_snapshot!(expand(REFERENCE));
}

#[test]
fn expansion_param3() {
    insta::assert_snapshot!(expand(PARAM3));
}

#[test]
fn expansion_mixed() {
    insta::assert_snapshot!(expand(MIXED));
}

#[test]
fn op_counts_reference() {
    insta::assert_snapshot!(op_counts(REFERENCE));
}

#[test]
fn op_counts_param3() {
    insta::assert_snapshot!(op_counts(PARAM3));
}

#[test]
fn expansion_r1() {
    insta::assert_snapshot!(expand(R1));
}

#[test]
fn expansion_r2() {
    insta::assert_snapshot!(expand(R2));
}

#[test]
fn op_counts_r1() {
    insta::assert_snapshot!(op_counts(R1));
}

#[test]
fn expansion_loaded_r0() {
    insta::assert_snapshot!(expand(LOADED_R0));
}

#[test]
fn op_counts_loaded_r0() {
    insta::assert_snapshot!(op_counts(LOADED_R0));
}

#[test]
fn op_counts_r2() {
    insta::assert_snapshot!(op_counts(R2));
}

/// The fixtures are the robots the other tests compile (`src/robots.rs`), token for token, so the
/// snapshots describe the code under test.
#[test]
fn fixtures_match_the_compiled_robots() {
    let robots = syn::parse_file(include_str!("../../../src/robots.rs")).expect("robots.rs parses");
    let shipped = syn::parse_file(include_str!("../../../../runtime/src/reference.rs"))
        .expect("reference.rs parses");
    for fixture in [REFERENCE, PARAM3, R1, R2, LOADED_R0] {
        let fixture = parse(fixture);
        let compiled = robots
            .items
            .iter()
            .chain(&shipped.items)
            .find_map(|item| match item {
                syn::Item::Struct(s) if s.ident == fixture.ident => Some(s),
                _ => None,
            })
            .unwrap_or_else(|| {
                panic!("`{}` is not in src/robots.rs or reference.rs", fixture.ident)
            });
        let tokens = |t: &dyn quote::ToTokens| t.to_token_stream().to_string();
        assert_eq!(
            tokens(&fixture),
            tokens(compiled),
            "tests/fixtures differs from the compiled declaration of `{}`",
            fixture.ident
        );
    }
}
