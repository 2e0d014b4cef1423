//! The generator's operation counts for R0 and R1, per generated method, from
//! `kinegen_codegen::internals::generate::functions` on the same declarations the benchmarks run.

use serde::Serialize;

use crate::robot::REFERENCE_SOURCE;

/// The operations of one generated method's straight-line body.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct OpCount {
    /// The method, e.g. `jacobian`.
    pub function: String,
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions and reciprocals.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Square roots.
    pub sqrt: usize,
    /// `atan2`, `sin`, `cos` calls.
    pub transcendental: usize,
    /// All of them.
    pub total: usize,
}

/// The model of R0 as the derive sees it.
///
/// # Panics
/// If [`REFERENCE_SOURCE`] does not declare `R0`, which the compiled crate rules out.
pub fn r0_model() -> kinegen_codegen::internals::model::ValidRobot {
    model("R0")
}

/// The model of R1 as the derive sees it.
///
/// # Panics
/// As [`r0_model`], for `R1`.
pub fn r1_model() -> kinegen_codegen::internals::model::ValidRobot {
    model("R1")
}

/// The model of the struct `name` declared in `kinegen::reference` (or, for the robots with
/// masses, in this crate's `robot.rs`).
fn model(name: &str) -> kinegen_codegen::internals::model::ValidRobot {
    let source = if name == "LoadedR1" { ROBOT_SOURCE } else { REFERENCE_SOURCE };
    let file = syn::parse_file(source).expect("the source parses");
    let item = file
        .items
        .into_iter()
        .find_map(|item| match item {
            syn::Item::Struct(s) if s.ident == name => Some(s),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no `{name}` in kinegen::reference"));
    let input = syn::DeriveInput::from(item);
    kinegen_codegen::internals::front::derive::parse_robot(&input)
        .expect("the declaration is valid")
}

/// This crate's `robot.rs`, where `LoadedR1` is declared.
const ROBOT_SOURCE: &str = include_str!("robot.rs");

/// The dynamics methods, timed on the robots with masses: their counts come from those.
const DYNAMICS: [&str; 4] =
    ["mass_matrix", "inverse_dynamics", "kinetic_energy", "potential_energy"];

/// The operation counts of every generated method of R0, in the generator's order; the
/// dynamics methods (zero for the massless R0) are `LoadedR0`'s, the robot they are timed on.
pub fn op_counts() -> Vec<OpCount> {
    with_dynamics_of(counts_of(&r0_model()), "LoadedR0")
}

/// The operation counts of every generated method of R1, in the generator's order; the
/// dynamics methods are `LoadedR1`'s.
pub fn r1_op_counts() -> Vec<OpCount> {
    with_dynamics_of(counts_of(&r1_model()), "LoadedR1")
}

/// `counts` with the dynamics rows replaced by those of the robot `loaded`, renamed
/// `method (loaded)`.
fn with_dynamics_of(counts: Vec<OpCount>, loaded: &str) -> Vec<OpCount> {
    let dynamics = counts_of(&model(loaded));
    counts
        .into_iter()
        .map(|c| match dynamics.iter().find(|d| d.function == c.function) {
            Some(d) if DYNAMICS.contains(&c.function.as_str()) => {
                OpCount { function: format!("{} ({loaded})", d.function), ..d.clone() }
            }
            _ => c,
        })
        .collect()
}

fn counts_of(model: &kinegen_codegen::internals::model::ValidRobot) -> Vec<OpCount> {
    kinegen_codegen::internals::generate::functions(model)
        .iter()
        .map(|f| {
            let c = f.counts();
            OpCount {
                function: f.method.name.to_string(),
                add: c.add,
                mul: c.mul,
                div: c.div,
                neg: c.neg,
                sqrt: c.sqrt,
                transcendental: c.transcendental,
                total: c.total(),
            }
        })
        .collect()
}

/// The formatted source of R0's generated `impl` (for reading what the benchmarks run).
///
/// # Panics
/// If generation fails for R0, which the derive compiling rules out.
pub fn generated_source() -> String {
    source_of(&r0_model())
}

/// The formatted source of R1's generated `impl`.
///
/// # Panics
/// If generation fails for R1, which the derive compiling rules out.
pub fn r1_generated_source() -> String {
    source_of(&r1_model())
}

fn source_of(model: &kinegen_codegen::internals::model::ValidRobot) -> String {
    let tokens = kinegen_codegen::internals::generate::generate_impl(model);
    kinegen_codegen::internals::emit::format_file(&tokens)
}
