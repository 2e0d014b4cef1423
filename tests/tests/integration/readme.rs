//! The README and the guide cannot go stale: their `rust` blocks run as doctests of this crate
//! (see `Readme` and `guide` in `src/lib.rs`), and this test checks the rest. Every fenced block
//! names its language; a `rust,ignore` block and each TOML or build-script block is a verbatim
//! copy of (or excerpt from) a file that the workspace compiles and tests; every chapter of the
//! guide is a doctest; every relative link names a file (and heading) that exists.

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
    assert!(open.is_none(), "an unclosed code block");
    out
}

/// The chapters of the guide, as paths from the workspace root, sorted.
fn guide_chapters() -> Vec<String> {
    let dir = root().join("docs/guide");
    let mut out: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("docs/guide: {e}"))
        .map(|e| e.expect("a directory entry").file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".md"))
        .map(|name| format!("docs/guide/{name}"))
        .collect();
    out.sort();
    out
}

/// The documents whose blocks are tested: the README and every chapter of the guide.
fn documents() -> Vec<String> {
    let mut out = vec!["README.md".to_string()];
    out.extend(guide_chapters());
    out
}

/// Every block of every tested document, with the document's path.
fn all_blocks() -> Vec<(String, Block)> {
    documents()
        .into_iter()
        .flat_map(|doc| {
            let found = blocks(&read(&doc));
            found.into_iter().map(move |b| (doc.clone(), b))
        })
        .collect()
}

/// rustdoc compiles an untagged block as Rust and skips `sh`, `text` or `toml`; a block must say
/// which it is, so that a shell line is never mistaken for a test, nor a test for prose.
#[test]
fn every_block_names_its_language() {
    let known = ["rust", "rust,no_run", "rust,ignore", "sh", "text", "toml"];
    let all = all_blocks();
    assert!(all.len() > 20, "only {} blocks found: are the documents read?", all.len());
    for (doc, b) in all {
        assert!(known.contains(&b.info.as_str()), "{doc}:{}: block tagged `{}`", b.line, b.info);
    }
}

/// The build-script walk-through is the `haptic-shift` example crate, which `cargo test
/// --workspace` builds and tests; the runtime-value TOML robot is the fixture the tests crate's
/// build script compiles (and the guide's doctest includes).
#[test]
fn file_blocks_are_the_files_they_show() {
    let all: Vec<Block> = all_blocks().into_iter().map(|(_, b)| b).collect();
    for file in ["examples/haptic-shift/robot.toml", "tests/fixtures/toml/adjustable.toml"] {
        let text = read(file);
        assert!(
            all.iter().any(|b| b.info == "toml" && b.text == text),
            "neither the README nor the guide has a `toml` block equal to {file}"
        );
    }
    let build = read("examples/haptic-shift/build.rs");
    assert!(
        all.iter().any(|b| b.info == "rust,no_run" && b.text == build),
        "neither the README nor the guide has a `rust,no_run` block equal to \
         examples/haptic-shift/build.rs"
    );
}

/// An ignored block cannot be compiled where it stands (it needs a build script's `OUT_DIR`, or
/// it is an excerpt of a longer program), so each is an excerpt of a compiled file: every code
/// line of it appears in that file, in order.
#[test]
fn ignored_blocks_are_excerpts_of_compiled_files() {
    let sources = ["examples/haptic-shift/src/lib.rs", "runtime/examples/track_target.rs"];
    let sources: Vec<(&str, String)> = sources.iter().map(|s| (*s, read(s))).collect();
    let all = all_blocks();
    let ignored: Vec<&(String, Block)> =
        all.iter().filter(|(_, b)| b.info == "rust,ignore").collect();
    assert!(!ignored.is_empty(), "no `rust,ignore` block found: is the guide read?");
    for (doc, b) in ignored {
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
            "{doc}:{}: this `rust,ignore` block is not an excerpt of any of {:?}",
            b.line,
            sources.iter().map(|(p, _)| *p).collect::<Vec<_>>()
        );
    }
}

/// A chapter that `src/lib.rs` does not include would have its Rust blocks go untested.
#[test]
fn every_guide_chapter_is_a_doctest() {
    let lib = read("tests/src/lib.rs");
    let chapters = guide_chapters();
    assert!(chapters.len() >= 8, "the guide has only {chapters:?}");
    for chapter in chapters {
        let include = format!("include_str!(\"../../{chapter}\")");
        assert!(lib.contains(&include), "tests/src/lib.rs does not include {chapter} as doctests");
    }
}

/// GitHub's anchor for a heading: lower case, spaces to `-`, punctuation other than `-` and `_`
/// dropped (`Robots from a file: \`build.rs\`` is `robots-from-a-file-buildrs`).
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a document's headings, outside code blocks.
fn anchors(markdown: &str) -> Vec<String> {
    let mut fenced = false;
    let mut out = Vec::new();
    for line in markdown.lines() {
        if line.starts_with("```") {
            fenced = !fenced;
        } else if !fenced && line.starts_with('#') {
            out.push(anchor(line.trim_start_matches('#')));
        }
    }
    out
}

/// The targets of a document's inline links and images, outside code blocks and code spans.
fn link_targets(markdown: &str) -> Vec<(usize, String)> {
    let mut fenced = false;
    let mut out = Vec::new();
    for (i, line) in markdown.lines().enumerate() {
        if line.starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        // Drop code spans, where `](` may be Rust, not a link.
        let prose: String = line.split('`').step_by(2).collect::<Vec<_>>().join(" ");
        for (at, _) in prose.match_indices("](") {
            let tail = &prose[at + 2..];
            if let Some(end) = tail.find(')') {
                out.push((i + 1, tail[..end].to_string()));
            }
        }
    }
    out
}

/// Moving a chapter must not leave a link behind: every relative link of the README, the guide
/// and the bench README names a file that exists, and a `#heading` in it that exists.
#[test]
fn relative_links_resolve() {
    let mut docs = documents();
    docs.push("bench/README.md".to_string());
    let mut checked = 0;
    for doc in docs {
        let dir = root().join(&doc).parent().expect("a document's directory").to_path_buf();
        for (line, target) in link_targets(&read(&doc)) {
            if target.starts_with("http://") || target.starts_with("https://") {
                continue;
            }
            let (file, heading) = match target.split_once('#') {
                Some((file, heading)) => (file, Some(heading)),
                None => (target.as_str(), None),
            };
            let path = if file.is_empty() { root().join(&doc) } else { dir.join(file) };
            assert!(path.exists(), "{doc}:{line}: the link `{target}` names no file");
            if let Some(heading) = heading {
                let text = std::fs::read_to_string(&path).expect("a linked markdown file");
                assert!(
                    anchors(&text).iter().any(|a| a == heading),
                    "{doc}:{line}: the link `{target}` names no heading of {}",
                    path.display()
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 30, "only {checked} links checked: are the documents read?");
}

#[test]
fn anchors_follow_github() {
    assert_eq!(anchor(" Robots from a file: `build.rs`"), "robots-from-a-file-buildrs");
    assert_eq!(anchor(" Default and native builds"), "default-and-native-builds");
    assert_eq!(
        link_targets("see [a](b.md#c) and `x[0](1)` ![d](../e.svg)"),
        vec![(1, "b.md#c".to_string()), (1, "../e.svg".to_string())]
    );
}
