//! The workspace's test layout: at most [`MAX_BINARIES`] integration-test binaries, since each
//! one links the whole dependency graph and CI builds them all. A new test goes in a module of
//! its crate's binary (`tests/tests/integration/`, `cli/tests/integration/`,
//! `bench/tests/integration/`), not in a new file directly under a `tests/` directory.

use std::process::Command;

/// The most integration-test binaries `cargo test --workspace` may build.
const MAX_BINARIES: usize = 12;

/// The workspace's `test` targets as Cargo sees them (files and directories it discovers under
/// `tests/`, and `[[test]]` entries), each as `package: source path`.
fn test_targets() -> Vec<String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    let output = Command::new(cargo)
        .args(["metadata", "--no-deps", "--offline", "--format-version", "1"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo metadata runs");
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let metadata: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON");
    let mut targets = Vec::new();
    for package in metadata["packages"].as_array().expect("packages") {
        for target in package["targets"].as_array().expect("targets") {
            let kinds = target["kind"].as_array().expect("kind");
            if kinds.iter().any(|k| k == "test") {
                let path = target["src_path"].as_str().expect("src_path");
                targets.push(format!("{}: {path}", package["name"].as_str().expect("name")));
            }
        }
    }
    targets
}

#[test]
fn at_most_twelve_integration_test_binaries() {
    let targets = test_targets();
    // Not vacuous: the binaries this test knows of are among those found, this one included.
    for known in [
        "tests/tests/integration/main.rs",
        "tests/tests/ui.rs",
        "cli/tests/integration/main.rs",
        "bench/tests/integration/main.rs",
    ] {
        assert!(
            targets.iter().any(|t| t.replace('\\', "/").ends_with(known)),
            "{known} is not among the test targets found: {targets:#?}"
        );
    }
    assert!(
        targets.len() <= MAX_BINARIES,
        "{} integration-test binaries, at most {MAX_BINARIES}: {targets:#?}",
        targets.len()
    );
}
