//! What users read: `Display` of the runtime's types and errors, and the build-script path's
//! report to Cargo.

use std::path::Path;

use kinegen::distribution::{DistributionError, Distributor, Method};
use kinegen::forward::ForwardError;
use kinegen::nalgebra::{Vector2, Vector3};
use kinegen::reference::R0;
use kinegen::KinematicsError;
use kinegen_codegen::build::Builder;

/// `Method` lays out like a `str` in a table: width, alignment and precision are honoured.
#[test]
fn methods_honour_width_and_alignment() {
    for m in Method::ALL.into_iter().chain([Method::RatedMinMax]) {
        let name = m.name();
        assert_eq!(format!("{m:>14}|"), format!("{name:>14}|"));
        assert_eq!(format!("{m:<14}|"), format!("{name:<14}|"));
        assert_eq!(format!("{m:^14}|"), format!("{name:^14}|"));
        assert_eq!(format!("{m:.3}"), name[..3]);
    }
    assert_eq!(format!("[{:>10}]", Method::MinMax), "[   min-max]");
}

/// The number a message prints for `by`: the text between "it is " and " mm".
fn printed_distance(by: f64) -> String {
    let text = KinematicsError::Unreachable { chain: 0, by }.to_string();
    let start = text.find("it is ").expect("distance") + "it is ".len();
    let end = text[start..].find(" mm").expect("unit") + start;
    text[start..end].to_string()
}

/// Significant digits of a decimal or scientific number as written (`0.00123` has 3).
fn significant_digits(text: &str) -> usize {
    let mantissa = text.split(['e', 'E']).next().unwrap_or(text);
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    digits.trim_start_matches('0').len()
}

/// A distance in a message reads back as the number it stands for, to six significant digits,
/// and carries no padding zeros: `500 mm`, not `500.000000 mm`, and a small one is not rounded
/// away to `0.000000`.
#[test]
fn distances_print_with_six_significant_digits() {
    let cases = [
        500.0,
        0.1 + 0.2,
        200.00000000000003,
        1.5e-9,
        2.5e-7,
        0.012345678,
        123456.789,
        987654321.0,
        9.9999996,
        1.0,
    ];
    for by in cases {
        let text = printed_distance(by);
        let back: f64 =
            text.parse().unwrap_or_else(|e| panic!("{by}: `{text}` does not parse: {e}"));
        // Six significant digits round to within half a unit of the sixth: 5e-6 relative.
        assert!(((back - by) / by).abs() <= 5e-6, "{by} printed as `{text}`");
        assert!(significant_digits(&text) <= 6, "{by} printed as `{text}`");
        let mantissa = text.split('e').next().unwrap_or(&text);
        let padded = mantissa.contains('.') && mantissa.ends_with('0');
        assert!(!padded && !mantissa.ends_with('.'), "{by} printed as `{text}` (trailing zeros)");
    }
    assert_eq!(printed_distance(500.0), "500");
    assert_eq!(printed_distance(0.1 + 0.2), "0.3");
}

/// Messages number chains from 1, as the figures label actuators A1, A2, A3; the error values
/// keep the 0-based index.
#[test]
fn runtime_messages_number_chains_from_one() {
    let cases: [(String, &str); 6] = [
        (KinematicsError::InvalidGeometry { chain: 0 }.to_string(), "chain 1 "),
        (KinematicsError::Unreachable { chain: 2, by: 1.0 }.to_string(), "chain 3 "),
        (KinematicsError::Singular { chain: 1, moment_arm: 1e-12 }.to_string(), "chain 2 "),
        (ForwardError::InvalidGeometry { chain: 0 }.to_string(), "chain 1 "),
        (DistributionError::InvalidWeight { chain: 2 }.to_string(), "chain 3 "),
        (DistributionError::InvalidRating { chain: 0 }.to_string(), "chain 1 "),
    ];
    for (text, expected) in cases {
        assert!(text.contains(expected), "`{text}` should name `{expected}`");
    }
    // Through a real call: the third weight of R0 is bad; the message names chain 3.
    let x = Vector2::new(200.0, 115.47005383792515);
    let e = Distributor::new(&R0)
        .distribute_weighted(&x, &Vector2::new(1.0, 0.0), &Vector3::new(1.0, 1.0, -1.0))
        .map(|d| d.tau)
        .expect_err("negative weight");
    assert_eq!(e, DistributionError::InvalidWeight { chain: 2 });
    assert!(e.to_string().contains("chain 3 "), "{e}");
}

/// A description mistake handed to Cargo: one `cargo::error=` instruction per line of the
/// message (Cargo reads one instruction per line), each with `file:line:column`, and nothing
/// lost against the error's own `Display`.
#[test]
fn description_errors_become_one_cargo_error_per_line() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/toml/too_far_apart.toml");
    let e = Builder::new()
        .emit_rerun_if_changed(false)
        .generate_to_string(&path)
        .expect_err("bases too far apart");
    let lines = e.cargo_errors();
    let text = e.to_string();
    // The problem and its note: two lines, each its own instruction.
    assert_eq!(lines.len(), 2, "{lines:#?}");
    assert_eq!(lines.len(), text.lines().count());
    for (line, original) in lines.iter().zip(text.lines()) {
        assert!(!line.contains('\n'));
        assert_eq!(line.strip_prefix("cargo::error="), Some(original));
        assert!(original.contains("too_far_apart.toml:"), "{original}");
    }
    assert!(
        lines[0].contains("too_far_apart.toml:4:8: chains 1 and 2 can never meet"),
        "{lines:#?}"
    );
    assert!(lines[1].contains(": note: chain 2 is declared here"), "{lines:#?}");
}
