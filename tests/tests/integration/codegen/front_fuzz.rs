//! The build-script path never panics on what a user can type: robot names, `Builder` type names
//! and runtime-expression strings, random or adversarial; every failure is a `file:line:column`
//! description error or a typed option error. And the derive accepts raw identifiers.
//!
//! Case count: `KINEGEN_FUZZ_CASES` (default 300 per test here: each case generates a robot).

use std::path::{Path, PathBuf};

use kinegen_codegen::build::Builder;
use kinegen_codegen::Error;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

fn cases() -> u32 {
    std::env::var("KINEGEN_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(300)
}

/// A two-chain description with `name` and chain 0's `proximal` given verbatim (TOML syntax).
fn description(name: &str, proximal: &str) -> String {
    format!(
        "name = {name}\n[[chain]]\nbase = [0.0, 0.0]\nproximal = {proximal}\ndistal = 200.0\n\
         elbow = \"left\"\n[[chain]]\nbase = [400.0, 0.0]\nproximal = 200.0\ndistal = 200.0\n\
         elbow = \"left\"\n"
    )
}

struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("kinegen-fuzz-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        Scratch(dir)
    }

    fn write(&self, text: &str) -> PathBuf {
        let path = self.0.join("robot.toml");
        std::fs::write(&path, text).expect("write");
        path
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}

/// Generates the code; any panic fails the test, any error must be a typed one.
fn generate(builder: &Builder, path: &Path) -> Result<String, Error> {
    let r = std::panic::catch_unwind(|| builder.generate_to_string(path));
    match r {
        Ok(r) => r,
        Err(_) => panic!("generate panicked on {}", std::fs::read_to_string(path).unwrap()),
    }
}

fn piece() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "Foo", "r#", "match", "self", "Self", "_", " ", "\n", "\t", "\u{feff}", "//", "/*", "*/",
        "é", "0", "-", ".", "::", "<", ">", "[", "]", "(", ")", "\"", "\\", "#", "'", "a", "b",
        "[0]", "x", "{", "}", ";", "\u{200b}",
    ])
}

fn text() -> impl Strategy<Value = String> {
    prop::collection::vec(piece(), 0..8).prop_map(|p| p.concat())
}

/// Escapes `s` as a TOML basic string.
fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[test]
fn random_robot_names_never_panic() {
    let scratch = Scratch::new("names");
    let mut builder = Builder::new();
    builder.emit_rerun_if_changed(false);
    let mut runner = TestRunner::new(Config::with_cases(cases()));
    runner
        .run(&text(), |name| {
            let path = scratch.write(&description(&quoted(&name), "200.0"));
            match generate(&builder, &path) {
                Ok(code) => prop_assert!(code.contains("ParallelRobot")),
                Err(Error::Description { problems, .. }) => {
                    prop_assert!(problems.iter().any(|p| p.message.contains("`name`")))
                }
                Err(e) => prop_assert!(false, "{name:?}: unexpected error {e}"),
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn random_type_names_never_panic() {
    let scratch = Scratch::new("types");
    let path = scratch.write(&description("\"Ok\"", "200.0"));
    let mut runner = TestRunner::new(Config::with_cases(cases()));
    runner
        .run(&text(), |name| {
            let mut builder = Builder::new();
            builder.emit_rerun_if_changed(false).type_name(name.clone());
            match generate(&builder, &path) {
                Ok(code) => {
                    let wanted = format!("for {name}");
                    prop_assert!(code.contains(&wanted), "{}", wanted)
                }
                Err(Error::Option { option, .. }) => prop_assert_eq!(option, "type_name"),
                Err(e) => prop_assert!(false, "{name:?}: unexpected error {e}"),
            }
            Ok(())
        })
        .unwrap();
}

#[test]
fn random_runtime_expressions_never_panic() {
    let scratch = Scratch::new("exprs");
    let mut builder = Builder::new();
    builder.emit_rerun_if_changed(false);
    let mut runner = TestRunner::new(Config::with_cases(cases()));
    let expr = prop::collection::vec(piece(), 0..8).prop_map(|p| format!("self{}", p.concat()));
    runner
        .run(&expr, |e| {
            let path = scratch.write(&description("\"P\"", &quoted(&e)));
            match generate(&builder, &path) {
                Ok(code) => prop_assert!(code.contains("ParallelRobot")),
                Err(Error::Description { problems, .. }) => {
                    prop_assert!(problems.iter().all(|p| p.line >= 1 && p.column >= 1))
                }
                Err(e) => prop_assert!(false, "unexpected error {e}"),
            }
            Ok(())
        })
        .unwrap();
}

/// Names a user might mistype: each is a clear `name` problem, never a panic or a silently
/// different type name.
#[test]
fn near_miss_names_are_rejected_and_raw_names_accepted() {
    let scratch = Scratch::new("near");
    let mut builder = Builder::new();
    builder.emit_rerun_if_changed(false);
    for bad in [" Foo", "Foo ", "Foo\n", "Foo // x", "\u{feff}Foo", "Foo Bar", "match", "1Foo", ""]
    {
        let path = scratch.write(&description(&quoted(bad), "200.0"));
        match generate(&builder, &path) {
            Err(Error::Description { problems, .. }) => assert!(
                problems[0].message.contains("`name` must be a Rust type name"),
                "{bad:?}: {}",
                problems[0].message
            ),
            other => panic!("{bad:?}: expected a name problem, got {other:?}"),
        }
    }
    let path = scratch.write(&description(&quoted("r#match"), "200.0"));
    let code = generate(&builder, &path).expect("a raw identifier is a type name");
    assert!(code.contains("pub struct r#match;"), "{code}");
    let out = scratch.0.join("out");
    builder.out_dir(&out);
    let file = builder.compile(&path).expect("compiles");
    assert!(file.ends_with("match.rs"), "{}", file.display());
}
