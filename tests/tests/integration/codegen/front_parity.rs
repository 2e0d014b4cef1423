//! One front end, two syntaxes: the same bad robot written as derive attributes and as a TOML
//! description gives the same problems (message for message, notes included), each pointing at
//! the same place of its own source.
//!
//! A place is compared by the word found there: the key or value at fault (`proximl`, `-1.0`,
//! `"up"`), or `chain` for a problem about a whole chain (the derive points at `[chain(..)]`,
//! TOML at `[[chain]]`). A runtime value is an expression in the derive and a quoted string in TOML, so its place is
//! compared without the quotes. Problems about the whole robot point at the struct's name in the derive
//! and at the `chain` key in TOML; they are compared by message only.

use std::path::PathBuf;

use kinegen_codegen::build::Builder;
use kinegen_codegen::internals::front;
use kinegen_codegen::Error;

/// A bad robot in both syntaxes. The derive source is the part after `#[derive(Robot)]`.
struct Case {
    name: &'static str,
    derive: &'static str,
    toml: &'static str,
}

/// `(message, word at its place)` of every problem and note, sorted.
type Found = Vec<(String, String)>;

/// The word at 1-based `line`, 0-based `column` (in characters) of `source`: leading `[`, `#`
/// skipped, then up to a delimiter; a string literal is kept whole with its quotes.
fn word_at(source: &str, line: usize, column: usize) -> String {
    let text: String = source.lines().nth(line - 1).unwrap_or("").chars().skip(column).collect();
    let text = text.trim_start_matches(['[', '#']);
    if let Some(rest) = text.strip_prefix('"') {
        return format!("\"{}\"", rest.split('"').next().unwrap_or(""));
    }
    text.split(|c: char| c.is_whitespace() || ",=()[]".contains(c)).next().unwrap_or("").into()
}

/// Robot-level problems point at different things in the two syntaxes (see the module docs).
fn robot_level(message: &str) -> bool {
    message.contains("robot needs at least")
}

fn derive_problems(src: &str) -> Found {
    let input: syn::DeriveInput = syn::parse_str(src).expect("cases parse as derive inputs");
    let problems = match front::validate(front::derive::read(&input)) {
        Ok(_) => panic!("expected problems for\n{src}"),
        Err(p) => p,
    };
    let mut out = Vec::new();
    for p in problems {
        let place = |s: proc_macro2::Span, m: &str| {
            let at = s.start();
            let word =
                if robot_level(m) { String::new() } else { word_at(src, at.line, at.column) };
            (m.to_string(), word)
        };
        out.push(place(p.at, &p.message));
        out.extend(p.notes.iter().map(|(s, m)| place(*s, m)));
    }
    out.sort();
    out
}

fn toml_problems(name: &str, src: &str) -> Found {
    let dir = std::env::temp_dir().join(format!("kinegen-parity-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path: PathBuf = dir.join(format!("{name}.toml"));
    std::fs::write(&path, src).expect("write");
    let result = Builder::new().emit_rerun_if_changed(false).generate_to_string(&path);
    std::fs::remove_file(&path).ok();
    let problems = match result {
        Err(Error::Description { problems, .. }) => problems,
        Err(e) => panic!("{name}: expected a description error, got {e}"),
        Ok(_) => panic!("{name}: expected problems"),
    };
    let mut out = Vec::new();
    for d in problems.iter().flat_map(|d| std::iter::once(d).chain(&d.notes)) {
        let word = if robot_level(&d.message) {
            String::new()
        } else {
            word_at(src, d.line, d.column - 1)
        };
        out.push((d.message.clone(), word));
    }
    out.sort();
    out
}

const CASES: &[Case] = &[
    Case {
        name: "unknown_chain_key",
        derive: r#"
#[chain(base = [0.0, 0.0], proximl = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximl = 200.0
distal = 200.0
elbow = "left"
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "missing_key",
        derive: r#"
#[chain(base = [0.0, 0.0], proximal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximal = 200.0
elbow = "left"
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "negative_length",
        derive: r#"
#[chain(base = [0.0, 0.0], proximal = -1.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximal = -1.0
distal = 200.0
elbow = "left"
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "zero_integer_length",
        derive: r#"
#[chain(base = [0, 0], proximal = 200, distal = 0, elbow = "left")]
#[chain(base = [400, 0], proximal = 200, distal = 200, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0, 0]
proximal = 200
distal = 0
elbow = "left"
[[chain]]
base = [400, 0]
proximal = 200
distal = 200
elbow = "left"
"#,
    },
    Case {
        name: "infinite_length",
        derive: r#"
#[chain(base = [0.0, 0.0], proximal = 1e400, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximal = 1e400
distal = 200.0
elbow = "left"
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "boolean_length",
        derive: r#"
#[chain(base = [0.0, 0.0], proximal = true, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximal = true
distal = 200.0
elbow = "left"
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "unknown_elbow",
        derive: r#"
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "up")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "up"
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "misspelt_elbow",
        derive: r#"
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "lfet")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "lfet"
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "elbow_not_a_string",
        derive: r#"
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = 1)]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = 1
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "unknown_task",
        derive: r#"
#[robot(task = "spatial")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
task = "spatial"
[[chain]]
base = [0.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "unknown_robot_key",
        derive: r#"
#[robot(task = "point", speed = 3)]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        // The derive also knows `crate`, TOML `name`: the lists differ, so the typo is the
        // same distance from neither and the message is compared with its own list below.
        toml: "",
    },
    Case {
        name: "platform_on_a_point_robot",
        derive: r#"
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [1.0, 2.0])]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [1.0, 2.0]
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "pose_robot_without_platform",
        derive: r#"
#[robot(task = "pose")]
#[chain(base = [0.0, 300.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [0.0, 60.0])]
#[chain(base = [-259.8, -150.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [259.8, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [52.0, -30.0])]
struct Bad;"#,
        toml: r#"name = "Bad"
task = "pose"
[[chain]]
base = [0.0, 300.0]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [0.0, 60.0]
[[chain]]
base = [-259.8, -150.0]
proximal = 200.0
distal = 200.0
elbow = "left"
[[chain]]
base = [259.8, -150.0]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [52.0, -30.0]
"#,
    },
    Case {
        name: "base_of_three",
        derive: r#"
#[chain(base = [0.0, 0.0, 1.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0, 1.0]
proximal = 200.0
distal = 200.0
elbow = "left"
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "base_not_finite",
        derive: r#"
#[chain(base = [0.0, 1e999], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 1e999]
proximal = 200.0
distal = 200.0
elbow = "left"
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "platform_not_finite",
        derive: r#"
#[robot(task = "pose")]
#[chain(base = [0.0, 300.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-1e999, 60.0])]
#[chain(base = [-259.8, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-52.0, -30.0])]
#[chain(base = [259.8, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [52.0, -30.0])]
struct Bad;"#,
        toml: r#"name = "Bad"
task = "pose"
[[chain]]
base = [0.0, 300.0]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [-1e999, 60.0]
[[chain]]
base = [-259.8, -150.0]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [-52.0, -30.0]
[[chain]]
base = [259.8, -150.0]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [52.0, -30.0]
"#,
    },
    Case {
        name: "bases_too_far_apart",
        derive: r#"
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [1000.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
[[chain]]
base = [1000.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "one_chain",
        derive: r#"
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "pose_robot_with_two_chains",
        derive: r#"
#[robot(task = "pose")]
#[chain(base = [0.0, 300.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [0.0, 60.0])]
#[chain(base = [-259.8, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-52.0, -30.0])]
struct Bad;"#,
        toml: r#"name = "Bad"
task = "pose"
[[chain]]
base = [0.0, 300.0]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [0.0, 60.0]
[[chain]]
base = [-259.8, -150.0]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [-52.0, -30.0]
"#,
    },
    Case {
        name: "several_mistakes",
        derive: r#"
#[robot(task = "pose")]
#[chain(base = [0.0, 0.0], proximal = 0, distal = 200.0, elbow = "left")]
#[chain(base = [400.0], proximal = 200.0, distl = 200.0, elbow = "rihgt", platform = [1.0, 2.0])]
struct Bad;"#,
        toml: r#"name = "Bad"
task = "pose"
[[chain]]
base = [0.0, 0.0]
proximal = 0
distal = 200.0
elbow = "left"
[[chain]]
base = [400.0]
proximal = 200.0
distl = 200.0
elbow = "rihgt"
platform = [1.0, 2.0]
"#,
    },
    Case {
        name: "negative_mass",
        derive: r#"
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", proximal_mass = -0.1)]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
[[chain]]
base = [0.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
proximal_mass = -0.1
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "platform_mass_on_a_point_robot",
        derive: r#"
#[robot(platform_mass = 1.0, gravity = [0.0, 1e999])]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left", distal_com = 1e999)]
#[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
struct Bad;"#,
        toml: r#"name = "Bad"
platform_mass = 1.0
gravity = [0.0, 1e999]
[[chain]]
base = [0.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
distal_com = 1e999
[[chain]]
base = [400.0, 0.0]
proximal = 200.0
distal = 200.0
elbow = "left"
"#,
    },
    Case {
        name: "payload_on_a_pose_robot",
        derive: r#"
#[robot(task = "pose", payload_mass = 0.5)]
#[chain(base = [0.0, 300.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [0.0, 60.0])]
#[chain(base = [-259.8, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [-52.0, -30.0])]
#[chain(base = [259.8, -150.0], proximal = 200.0, distal = 200.0, elbow = "left", platform = [52.0, -30.0])]
struct Bad;"#,
        toml: r#"name = "Bad"
task = "pose"
payload_mass = 0.5
[[chain]]
base = [0.0, 300.0]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [0.0, 60.0]
[[chain]]
base = [-259.8, -150.0]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [-52.0, -30.0]
[[chain]]
base = [259.8, -150.0]
proximal = 200.0
distal = 200.0
elbow = "left"
platform = [52.0, -30.0]
"#,
    },
];

#[test]
fn derive_and_toml_report_the_same_problems_at_the_same_places() {
    let mut compared = 0;
    let mut failures = Vec::new();
    for case in CASES.iter().filter(|c| !c.toml.is_empty()) {
        let derive = derive_problems(case.derive);
        let toml = toml_problems(case.name, case.toml);
        assert!(!derive.is_empty(), "{}: no problem", case.name);
        if derive != toml {
            failures.push(format!("{}:\n  derive {derive:?}\n  toml   {toml:?}", case.name));
        }
        compared += 1;
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(compared >= 15, "only {compared} pairs");
}

/// The places are real: each case's problems name the words a reader would point at.
#[test]
fn the_places_are_the_values_at_fault() {
    let words = |name: &str| {
        let case = CASES.iter().find(|c| c.name == name).expect("case");
        derive_problems(case.derive).into_iter().map(|(_, w)| w).collect::<Vec<_>>()
    };
    assert_eq!(words("unknown_chain_key"), ["proximl"]);
    assert_eq!(words("missing_key"), ["chain"]);
    assert_eq!(words("negative_length"), ["-1.0"]);
    assert_eq!(words("unknown_elbow"), ["\"up\""]);
    assert_eq!(words("base_not_finite"), ["1e999"]);
    assert_eq!(words("bases_too_far_apart"), ["1000.0", "0.0"]);
    assert_eq!(words("one_chain"), [""]);
}

/// Every problem of a description at once (six here; the parity test shows the derive's are the
/// same).
#[test]
fn every_problem_is_reported_at_once() {
    let case = CASES.iter().find(|c| c.name == "several_mistakes").expect("case");
    let found = toml_problems(case.name, case.toml);
    let messages: Vec<&str> = found.iter().map(|(m, _)| m.as_str()).collect();
    insta::assert_snapshot!(messages.join("\n"), @r#"
    `base` expects a pair `[x, y]` of numbers (mm) or a `self.` expression of type `[f64; 2]`, found an array of one value
    `elbow` expects `"left"` or `"right"`, found `"rihgt"`; did you mean `"right"`?
    `proximal` must be a finite length > 0 mm, found 0
    a pose robot needs at least three chains, found 2
    chain 1 is missing `platform`, required for `task = "pose"`
    unknown key `distl`; did you mean `distal`?
    "#);
}

/// A typo in a robot-level key gets the keys of its own syntax.
#[test]
fn robot_keys_are_listed_per_syntax() {
    let case = CASES.iter().find(|c| c.name == "unknown_robot_key").expect("case");
    let derive = derive_problems(case.derive);
    assert_eq!(derive.len(), 1);
    assert_eq!(derive[0].0, "unknown key `speed` (expected one of `task`, `crate`, `parameterized`, `gravity`, `payload_mass`, `platform_mass`, `platform_com`, `platform_inertia`)");
    let toml = toml_problems(
        "robot_key",
        "name = \"Bad\"\nnaem = 1\n[[chain]]\nbase = [0, 0]\nproximal = 1\ndistal = 1\nelbow = \"left\"\n[[chain]]\nbase = [1, 0]\nproximal = 1\ndistal = 1\nelbow = \"left\"\n",
    );
    assert_eq!(
        toml,
        [("unknown key `naem`; did you mean `name`?".to_string(), "naem".to_string())]
    );
}

/// A runtime value is written bare in the derive and quoted in TOML: the same problem, at the
/// same value, up to the quotes.
#[test]
fn runtime_values_point_at_the_same_expression() {
    let derive = r#"
#[robot(parameterized = "required")]
#[chain(base = [0.0, 0.0], proximal = self.a, distal = 200.0, elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = self.length(), distal = 200.0, elbow = "left")]
struct Bad;"#;
    let toml = r#"name = "Bad"
parameterized = "required"
[[chain]]
base = [0.0, 0.0]
proximal = "self.a"
distal = 200.0
elbow = "left"
[[chain]]
base = [400.0, 0.0]
proximal = "self.length()"
distal = 200.0
elbow = "left"
"#;
    let unquoted = |found: Found| -> Found {
        found
            .into_iter()
            .map(|(m, w)| (m, w.trim_matches('"').trim_end_matches("()").to_string()))
            .collect()
    };
    let (d, t) = (unquoted(derive_problems(derive)), unquoted(toml_problems("not_a_place", toml)));
    assert_eq!(d, t);
    assert_eq!(d.len(), 1);
    assert_eq!(d[0].1, "self.length");
    assert!(d[0]
        .0
        .contains("`proximal` of chain 2 reads `self.length()`, which cannot be assigned to"));
}
