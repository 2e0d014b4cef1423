//! TOML robot descriptions (the build-script path): errors with file, line and column, and the
//! same code as the equivalent derive.

use std::path::{Path, PathBuf};

use kinegen_codegen::build::Builder;
use kinegen_codegen::Error;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/toml").join(name)
}

/// `(line, column, message)` of the error for a bad fixture, which has one mistake.
fn error_of(name: &str) -> (usize, usize, String) {
    match Builder::new().emit_rerun_if_changed(false).generate_to_string(fixture(name)) {
        Err(Error::Description { problems, path }) => {
            assert!(path.ends_with(name), "{}", path.display());
            assert_eq!(problems.len(), 1, "{name}: {problems:?}");
            let d = &problems[0];
            (d.line, d.column, d.message.clone())
        }
        Err(e) => panic!("{name}: expected a description error, got {e}"),
        Ok(_) => panic!("{name}: expected an error"),
    }
}

#[test]
fn bad_descriptions_point_at_the_mistake() {
    // Lines and columns are 1-based; each points at the key or value at fault.
    let cases: &[(&str, usize, usize, &str)] = &[
        ("unknown_key.toml", 5, 1, "unknown key `proximl`; did you mean `proximal`?"),
        ("missing_key.toml", 3, 1, "chain 1 is missing `distal`"),
        (
            "wrong_type.toml",
            5,
            12,
            "`proximal` expects a number (mm) or a `self.` expression of type `f64`, found a boolean",
        ),
        ("negative_length.toml", 6, 10, "`distal` must be a finite length > 0 mm, found -5"),
        ("zero_length.toml", 5, 12, "`proximal` must be a finite length > 0 mm, found 0"),
        ("one_chain.toml", 3, 3, "a point robot needs at least two chains, found 1"),
        ("bad_elbow.toml", 7, 9, "`elbow` expects `\"left\"` or `\"right\"`, found `\"up\"`"),
        ("non_finite.toml", 5, 12, "`proximal` must be a finite length > 0 mm, found inf"),
        ("malformed.toml", 5, 1, "missing comma between array elements"),
        ("base_not_pair.toml", 4, 8, "`base` expects a pair `[x, y]`"),
        ("too_far_apart.toml", 4, 8, "chains 1 and 2 can never meet"),
        ("bad_task.toml", 2, 8, "`task` expects `\"point\"` or `\"pose\"`, found `\"spatial\"`"),
        ("bad_expression.toml", 5, 12, "is not a Rust expression"),
        ("platform_on_point.toml", 8, 12, "`platform` is only for `task = \"pose\"`"),
        ("partial_rating.toml", 10, 1, "chain 2 has no `rating`: declare one on every chain or on none"),
        ("zero_rating.toml", 8, 10, "`rating` must be finite and > 0"),
        ("misspelt_table.toml", 9, 3, "unknown table `chian`; did you mean `[[chain]]`?"),
    ];
    let mut failures = Vec::new();
    for &(file, line, column, message) in cases {
        let got = error_of(file);
        println!("{file}: {}:{}: {}", got.0, got.1, got.2);
        if (got.0, got.1) != (line, column) || !got.2.contains(message) {
            failures.push(format!("{file}: expected {line}:{column} `{message}`, got {got:?}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn errors_display_as_file_line_column() {
    let e =
        Builder::new().emit_rerun_if_changed(false).generate_to_string(fixture("bad_elbow.toml"));
    let text = e.expect_err("bad elbow").to_string();
    assert!(text.contains("bad_elbow.toml:7:9: `elbow` expects"), "{text}");
}

#[test]
fn a_missing_file_is_an_io_error() {
    let e = Builder::new().emit_rerun_if_changed(false).generate_to_string(fixture("nope.toml"));
    assert!(matches!(e, Err(Error::Io { .. })));
}

#[test]
fn toml_and_derive_generate_the_same_impl() {
    let from_toml =
        Builder::new().emit_rerun_if_changed(false).load(fixture("reference.toml")).expect("valid");
    let from_derive = derive_model(include_str!("../../../src/robots.rs"), "Reference");
    assert_eq!(from_toml, from_derive);
    let a = kinegen_codegen::internals::generate::generate_impl(&from_toml).to_string();
    let b = kinegen_codegen::internals::generate::generate_impl(&from_derive).to_string();
    assert_eq!(a, b);
}

/// The model of the struct `name` declared with the derive in the Rust source `src`.
fn derive_model(src: &str, name: &str) -> kinegen_codegen::internals::model::ValidRobot {
    let file = syn::parse_file(src).expect("parses");
    let item = file
        .items
        .iter()
        .find_map(|i| match i {
            syn::Item::Struct(s) if s.ident == name => Some(s.clone()),
            _ => None,
        })
        .unwrap_or_else(|| panic!("{name} is declared"));
    let input: syn::DeriveInput = syn::parse_quote!(#item);
    kinegen_codegen::internals::front::derive::parse_robot(&input).expect("valid")
}

#[test]
fn a_pose_robot_from_toml_matches_its_derive() {
    let from_toml =
        Builder::new().emit_rerun_if_changed(false).load(fixture("r1.toml")).expect("valid");
    let from_derive = derive_model(include_str!("../../../../runtime/src/reference.rs"), "R1");
    assert_eq!(from_toml, from_derive);
}

#[test]
fn compile_writes_only_when_the_content_changes() {
    let dir = std::env::temp_dir().join(format!("kinegen-toml-{}", std::process::id()));
    let mut builder = Builder::new();
    builder.emit_rerun_if_changed(false).out_dir(&dir);
    let out = builder.compile(fixture("reference.toml")).expect("compiles");
    assert!(out.ends_with("reference.rs"));
    let code = std::fs::read_to_string(&out).expect("written");
    assert!(code.starts_with("// @generated"));
    let stamp = std::fs::metadata(&out).and_then(|m| m.modified()).expect("mtime");
    std::thread::sleep(std::time::Duration::from_millis(20));
    builder.compile(fixture("reference.toml")).expect("compiles again");
    let again = std::fs::metadata(&out).and_then(|m| m.modified()).expect("mtime");
    assert_eq!(stamp, again, "an unchanged file is not rewritten");
    std::fs::remove_dir_all(&dir).ok();
}

/// Two robots whose names have one snake-case form would write one file: the second is an
/// error that names both, and the first file is kept.
#[test]
fn two_robots_with_one_file_name_are_an_error() {
    let dir = std::env::temp_dir().join(format!("kinegen-clash-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let a = dir.join("a.toml");
    let b = dir.join("b.toml");
    let body = std::fs::read_to_string(fixture("reference.toml")).expect("fixture");
    let body = body.lines().filter(|l| !l.starts_with("name")).collect::<Vec<_>>().join("\n");
    std::fs::write(&a, format!("name = \"HapticShift\"\n{body}\n")).expect("write");
    std::fs::write(&b, format!("name = \"hapticShift\"\n{body}\n")).expect("write");
    let mut builder = Builder::new();
    builder.emit_rerun_if_changed(false).out_dir(dir.join("out"));
    let out = builder.compile(&a).expect("the first compiles");
    assert!(out.ends_with("haptic_shift.rs"));
    let e = builder.compile(&b).expect_err("the second clashes");
    assert!(matches!(e, Error::OutputClash { .. }), "{e}");
    let text = e.to_string();
    assert!(text.contains("a.toml") && text.contains("b.toml") && text.contains("hapticShift"));
    // Compiling the first again is fine (a build script may run twice in one process).
    builder.compile(&a).expect("the same robot again");
    std::fs::remove_dir_all(&dir).ok();
}

/// The dynamics keys read the same from TOML as from the derive: one model, one impl.
#[test]
fn a_robot_with_masses_from_toml_matches_its_derive() {
    let from_toml =
        Builder::new().emit_rerun_if_changed(false).load(fixture("loaded_r0.toml")).expect("valid");
    let from_derive =
        derive_model(include_str!("../../../../runtime/src/reference.rs"), "LoadedR0");
    assert_eq!(from_toml, from_derive);
    let a = kinegen_codegen::internals::generate::generate_impl(&from_toml).to_string();
    let b = kinegen_codegen::internals::generate::generate_impl(&from_derive).to_string();
    assert_eq!(a, b);
    assert!(a.contains("mass_matrix <"), "the dynamics are generated");
}

/// A robot with `self.` values gets no struct from the generated file, which says so where a
/// user looks when rustc cannot find the type; an all-literal robot gets its unit struct.
#[test]
fn a_runtime_robot_is_told_to_declare_its_struct() {
    let gen = |name: &str| {
        Builder::new().emit_rerun_if_changed(false).generate_to_string(fixture(name)).expect(name)
    };
    let runtime = gen("platform_param.toml");
    assert!(runtime.contains("declare `struct PlatformParam` with the fields"), "{runtime}");
    assert!(!runtime.contains("pub struct PlatformParam"));
    let literal = gen("reference.toml");
    assert!(!literal.contains("declare `struct"));
    assert!(literal.contains("pub struct"));
}
