//! The README cannot go stale: its `rust` blocks run as doctests of this crate (see `Readme` in
//! `src/lib.rs`), and this test checks the rest. Every fenced block names its language; a
//! `rust,ignore` block and each TOML or build-script block is a verbatim copy of (or excerpt
//! from) a file that the workspace compiles and tests.

use std::path::{Path, PathBuf};

/// One fenced block: its info string (`rust,no_run`) and its text, each line ending in `\n`.
struct Block {
    info: String,
    text: String,
    line: usize,
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("workspace root").to_path_buf()
}

fn read(path: &str) -> String {
    std::fs::read_to_string(root().join(path)).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn blocks(markdown: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut open: Option<Block> = None;
    for (i, line) in markdown.lines().enumerate() {
        match (&mut open, line.strip_prefix("```")) {
            (None, Some(info)) => {
                open =
                    Some(Block { info: info.trim().to_string(), text: String::new(), line: i + 1 })
            }
            (Some(_), Some("")) => out.extend(open.take()),
            (Some(b), _) => {
                b.text.push_str(line);
                b.text.push('\n');
            }
            (None, None) => {}
        }
    }
    assert!(open.is_none(), "README.md: an unclosed code block");
    out
}

fn readme_blocks() -> Vec<Block> {
    blocks(&read("README.md"))
}

/// rustdoc compiles an untagged block as Rust and skips `sh`, `text` or `toml`; a block must say
/// which it is, so that a shell line is never mistaken for a test, nor a test for prose.
#[test]
fn every_block_names_its_language() {
    let known = ["rust", "rust,no_run", "rust,ignore", "sh", "text", "toml"];
    for b in readme_blocks() {
        assert!(
            known.contains(&b.info.as_str()),
            "README.md:{}: block tagged `{}`",
            b.line,
            b.info
        );
    }
}

/// The build-script walk-through is the `haptic-shift` example crate, which `cargo test
/// --workspace` builds and tests; the runtime-value TOML robot is the fixture the tests crate's
/// build script compiles (and the README's doctest includes).
#[test]
fn file_blocks_are_the_files_they_show() {
    let all = readme_blocks();
    for file in ["examples/haptic-shift/robot.toml", "tests/fixtures/toml/adjustable.toml"] {
        let text = read(file);
        assert!(
            all.iter().any(|b| b.info == "toml" && b.text == text),
            "README.md has no `toml` block equal to {file}"
        );
    }
    let build = read("examples/haptic-shift/build.rs");
    assert!(
        all.iter().any(|b| b.info == "rust,no_run" && b.text == build),
        "README.md has no `rust,no_run` block equal to examples/haptic-shift/build.rs"
    );
}

/// An ignored block cannot be compiled where it stands (it needs a build script's `OUT_DIR`, or
/// it is an excerpt of a longer program), so each is an excerpt of a compiled file: every code
/// line of it appears in that file, in order.
#[test]
fn ignored_blocks_are_excerpts_of_compiled_files() {
    let sources = ["examples/haptic-shift/src/lib.rs", "runtime/examples/track_target.rs"];
    let sources: Vec<(&str, String)> = sources.iter().map(|s| (*s, read(s))).collect();
    for b in readme_blocks().iter().filter(|b| b.info == "rust,ignore") {
        let code: Vec<&str> = b
            .text
            .lines()
            .map(|l| l.split("//").next().unwrap_or("").trim())
            .filter(|l| !l.is_empty())
            .collect();
        let found = sources.iter().any(|(_, src)| {
            let lines: Vec<String> = src
                .lines()
                .map(|l| {
                    l.split("//")
                        .next()
                        .unwrap_or("")
                        .split_whitespace()
                        .collect::<Vec<_>>()
                        .join(" ")
                })
                .collect();
            let mut at = 0;
            code.iter().all(|c| {
                let c = c.split_whitespace().collect::<Vec<_>>().join(" ");
                match lines[at..].iter().position(|l| *l == c) {
                    Some(k) => {
                        at += k + 1;
                        true
                    }
                    None => false,
                }
            })
        });
        assert!(
            found,
            "README.md:{}: this `rust,ignore` block is not an excerpt of any of {:?}",
            b.line,
            sources.iter().map(|(p, _)| *p).collect::<Vec<_>>()
        );
    }
}
