//! Bad declarations give `compile_error!`s with sensible messages, never a macro panic.
//!
//! Each `tests/fixtures/bad_*.rs` holds one mistake (`bad_many.rs` several, to show they are all
//! reported at once). `derive::expand` runs inside `catch_unwind`, so a panic fails the test with
//! the fixture's name instead of aborting the run. Spans are checked by the compile-fail tests in
//! `tests/ui/`; here the messages are.

use std::panic;

use kinegen_codegen::derive;
use proc_macro2::{TokenStream, TokenTree};

/// Expands a fixture; panics (failing the test) if the derive itself panicked.
fn expand(name: &str, src: &str) -> TokenStream {
    let input: syn::DeriveInput = syn::parse_str(src).expect("fixtures parse as derive inputs");
    let tokens = quote::ToTokens::into_token_stream(input);
    panic::catch_unwind(|| derive::expand(tokens))
        .unwrap_or_else(|_| panic!("`derive::expand` panicked on {name}"))
}

/// The messages of every `compile_error!` in `tokens`, in order, one per line.
fn messages(tokens: TokenStream) -> String {
    fn walk(tokens: TokenStream, out: &mut Vec<String>) {
        let tts: Vec<TokenTree> = tokens.into_iter().collect();
        for (i, tt) in tts.iter().enumerate() {
            match tt {
                TokenTree::Ident(id) if id == "compile_error" => {
                    // `compile_error ! { "message" }` (or with parentheses).
                    if let Some(TokenTree::Group(g)) = tts.get(i + 2) {
                        let lit: syn::LitStr =
                            syn::parse2(g.stream()).expect("compile_error! takes a string");
                        out.push(lit.value());
                    }
                }
                TokenTree::Group(g) => walk(g.stream(), out),
                _ => {}
            }
        }
    }
    let mut out = Vec::new();
    walk(tokens, &mut out);
    out.join("\n")
}

/// Expands a bad fixture, checks the output still parses as items, and returns its messages.
fn errors(name: &str, src: &str) -> String {
    let tokens = expand(name, src);
    syn::parse2::<syn::File>(tokens.clone())
        .unwrap_or_else(|e| panic!("{name}: the error output is not valid items: {e}"));
    let m = messages(tokens);
    assert!(!m.is_empty(), "{name}: no compile_error! in the output");
    m
}

/// Whether the output carries the stub `impl` that keeps uses of the type free of follow-on
/// errors.
fn has_stub(name: &str, src: &str) -> bool {
    let file: syn::File = syn::parse2(expand(name, src)).expect("output parses");
    kinegen_tests::expansion::impls(&file).iter().any(|i| i.trait_.is_some())
}

macro_rules! fixture {
    ($name:literal) => {
        ($name, include_str!(concat!("../../../fixtures/", $name, ".rs")))
    };
}

#[test]
fn unknown_key() {
    let (name, src) = fixture!("bad_unknown_key");
    insta::assert_snapshot!(errors(name, src), @"unknown key `distl`; did you mean `distal`?");
    assert!(has_stub(name, src));
}

#[test]
fn missing_key() {
    let (name, src) = fixture!("bad_missing_key");
    insta::assert_snapshot!(errors(name, src), @"chain 2 is missing `elbow`");
    assert!(has_stub(name, src));
}

#[test]
fn single_chain() {
    let (name, src) = fixture!("bad_single_chain");
    insta::assert_snapshot!(errors(name, src), @"a point robot needs at least two chains, found 1");
}

#[test]
fn negative_length() {
    let (name, src) = fixture!("bad_negative_length");
    insta::assert_snapshot!(errors(name, src), @"`proximal` must be a finite length > 0 mm, found -200");
    assert!(has_stub(name, src));
}

#[test]
fn string_for_a_number() {
    let (name, src) = fixture!("bad_string_number");
    insta::assert_snapshot!(errors(name, src), @"`proximal` expects a number (mm) or a `self.` expression of type `f64`; write the value without quotes");
    assert!(has_stub(name, src));
}

#[test]
fn bases_too_far_apart() {
    let (name, src) = fixture!("bad_bases_too_far");
    insta::assert_snapshot!(errors(name, src), @r#"
    chains 1 and 2 can never meet: their bases are 1000 mm apart but their combined reach is 800 mm
    chain 2 is declared here
    "#);
    assert!(has_stub(name, src));
}

#[test]
fn bad_elbow() {
    let (name, src) = fixture!("bad_elbow");
    insta::assert_snapshot!(errors(name, src), @r#"`elbow` expects `"left"` or `"right"`, found `"up"`"#);
}

#[test]
fn duplicate_key() {
    let (name, src) = fixture!("bad_duplicate_key");
    insta::assert_snapshot!(errors(name, src), @r#"
    duplicate key `proximal`
    the first `proximal` is here
    "#);
}

#[test]
fn not_a_struct() {
    let (name, src) = fixture!("bad_enum");
    insta::assert_snapshot!(errors(name, src), @"`Robot` can only be derived for a struct, not an enum");
    assert!(!has_stub(name, src), "no stub impl for an enum");
}

#[test]
fn every_mistake_is_reported() {
    let (name, src) = fixture!("bad_many");
    insta::assert_snapshot!(errors(name, src), @r#"
    `task` expects `"point"` or `"pose"`, found `"line"`
    unknown key `speed` (expected one of `task`, `crate`, `parameterized`, `gravity`, `payload_mass`, `platform_mass`, `platform_com`, `platform_inertia`)
    `proximal` must be a finite length > 0 mm, found 0
    `base` expects a pair `[x, y]` of numbers (mm) or a `self.` expression of type `[f64; 2]`, found an array of one value
    `distal` must be a finite length > 0 mm, found inf
    "#);
}

/// The stub beside the errors has the declaration's shape: `ParallelRobot<N, M>` with `M` from
/// the task and the runtime path from `crate = ..`, so uses of the type raise no follow-on errors.
#[test]
fn the_stub_follows_the_declared_task_and_runtime_path() {
    let src = r#"
        #[robot(task = "pose", crate = ::my_kinegen)]
        #[chain(base = [0.0, 300.0], proximal = -1.0, distal = 200.0, elbow = "left", platform = [0.0, 60.0])]
        #[chain(base = [-259.8, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-52.0, -30.0])]
        #[chain(base = [259.8, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [52.0, -30.0])]
        struct Platform;
    "#;
    let out = expand("inline pose robot", src).to_string();
    assert!(out.contains("compile_error"), "{out}");
    assert!(out.contains("use :: my_kinegen as __kinegen"), "{out}");
    assert!(out.contains("impl __kinegen :: ParallelRobot < 3 , 3 > for Platform"), "{out}");
}

/// A robot of more chains than kinegen supports is one clear error (rustc's debug builds run out
/// of stack on the code of a few hundred chains); the largest supported one is accepted.
#[test]
fn too_many_chains() {
    let robot = |n: usize| {
        let mut src = String::new();
        for i in 0..n {
            let angle = i as f64 * std::f64::consts::TAU / n as f64;
            let (x, y) = (300.0 * angle.cos(), 300.0 * angle.sin());
            src += &format!(
                "#[chain(base = [{x}, {y}], proximal = 200.0, distal = 200.0, elbow = \"left\")]\n"
            );
        }
        src + "struct Many;"
    };
    let max = kinegen_codegen::internals::front::MAX_CHAINS;
    insta::assert_snapshot!(errors("too many", &robot(max + 1)), @"kinegen supports robots of up to 32 chains, found 33");
    let input: syn::DeriveInput = syn::parse_str(&robot(max)).expect("parses");
    assert!(kinegen_codegen::internals::front::derive::parse_robot(&input).is_ok());
}
