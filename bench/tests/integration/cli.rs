//! The `kinegen-bench` command line: what the arguments mean, and the binary's output.

use std::process::Command;
use std::time::Duration;

use clap::Parser;
use kinegen_bench::cli::Args;
use kinegen_bench::Options;

fn parse(args: &[&str]) -> Result<Args, clap::Error> {
    Args::try_parse_from(std::iter::once("kinegen-bench").chain(args.iter().copied()))
}

fn kinegen_bench() -> Command {
    Command::new(env!("CARGO_BIN_EXE_kinegen-bench"))
}

#[test]
fn options_are_the_defaults_then_quick_then_overrides() {
    assert_eq!(parse(&[]).unwrap().options(), Options::default());
    assert_eq!(parse(&["--quick"]).unwrap().options(), Options::quick());
    let options = parse(&["--samples", "7", "--quick", "--sample-ms", "5"]).unwrap().options();
    assert_eq!(options, Options { samples: 7, sample_time: Duration::from_millis(5) });
}

#[test]
fn bad_arguments_are_rejected() {
    for args in [
        &["--samples"][..],
        &["--samples", "0"],
        &["--samples", "x"],
        &["--sample-ms", "-1"],
        &["--source", "--json"],
        &["--source", "--source-r1"],
        &["--compare", "a.json"],
        &["--against", "b.json"],
        &["--compare", "a.json", "--against", "b.json", "--json"],
        &["--frobnicate"],
    ] {
        assert!(parse(args).is_err(), "{args:?}");
    }
}

#[test]
fn quick_prints_a_table_and_json() {
    let out = kinegen_bench().arg("--quick").output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).expect("utf-8");
    assert!(text.contains("J+H") && text.contains("num-dual") && text.contains("R1"), "{text}");
    let out = kinegen_bench().args(["--quick", "--json"]).output().expect("runs");
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).trim_start().starts_with('{'));
}

#[test]
fn source_prints_the_generated_code_and_a_bad_argument_fails() {
    let out = kinegen_bench().arg("--source-r1").output().expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("ParallelRobot<3, 3> for R1"));
    let out = kinegen_bench().arg("--frobnicate").output().expect("runs");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--frobnicate"));
}

#[test]
fn compare_reads_two_builds_reports_and_names_a_bad_file() {
    let dir = std::env::temp_dir().join(format!("kinegen-bench-compare-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let out = kinegen_bench().args(["--quick", "--json"]).output().expect("runs");
    assert!(out.status.success());
    let report = dir.join("a.json");
    std::fs::write(&report, &out.stdout).expect("written");
    let out = kinegen_bench().arg("--compare").arg(&report).arg("--against").arg(&report).output();
    let out = out.expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    // The same report on both sides: every ratio is exactly 1.
    let rows: Vec<&str> = text.lines().skip(2).collect();
    assert!(rows.len() > 20 && rows.iter().all(|r| r.ends_with(" 1.00")), "{text}");
    assert!(text.contains("R1     jh            generated"), "{text}");
    let missing = dir.join("missing.json");
    let mut compare = kinegen_bench();
    let out = compare.arg("--compare").arg(&report).arg("--against").arg(&missing).output();
    let out = out.expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.json"));
    std::fs::remove_dir_all(&dir).ok();
}
