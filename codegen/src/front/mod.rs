//! The front end: both readers (the derive's attributes in [`derive`], the TOML description in
//! `toml`) and the validation they share, in two layers.
//!
//! 1. A reader turns its syntax into a [`Raw`] description: keys and values as written, each with
//!    where it came from (`L`: a `Span` for the derive, a byte range for TOML). Readers decide
//!    nothing about robots; they only report what their syntax cannot express (a malformed
//!    attribute, a TOML syntax error) as [`Problem`]s.
//! 2. [`validate`] checks a [`Raw`] against the key tables of `keys` and the cross-field rules
//!    (chain count, chains that can meet) and returns a [`ValidRobot`] or every problem at once,
//!    with the same messages whichever reader produced it. Each reader then renders problems its
//!    own way (spanned `compile_error!`s, or `file:line:column` lines).

pub mod derive;
pub(crate) mod keys;
mod suggest;
#[cfg(feature = "build")]
pub mod toml;
mod values;

use std::collections::HashMap;

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use crate::model::{Chain, Geometric, Location, Parameterized, Robot, Task, ValidRobot, Value};
use keys::{Key, Kind, Need};
pub(crate) use suggest::nearest;
use values::store;
#[cfg(feature = "build")]
pub(crate) use values::type_name;

/// Which reader produced a [`Raw`]; the few rules that depend on syntax look at it.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Front {
    /// `#[derive(Robot)]` attributes: a runtime value is a Rust expression on `self`.
    Derive,
    /// A TOML description: a runtime value is a string holding a Rust expression on `self`.
    Toml,
}

/// A description as its reader saw it, before any robot rule is checked.
#[derive(Clone)]
pub struct Raw<L> {
    /// The reader.
    pub front: Front,
    /// Where robot-level problems point (the derive's struct name, the TOML file's chains).
    pub at: L,
    /// The type name where the syntax gives it outside the keys (the derive's struct).
    pub name: Option<Ident>,
    /// The robot-level entries.
    pub robot: Vec<Entry<L>>,
    /// One section per chain, in declaration order.
    pub chains: Vec<Section<L>>,
    /// What the reader could not read; reported with the rest.
    pub problems: Vec<Problem<L>>,
}

/// The entries of one chain.
#[derive(Clone)]
pub struct Section<L> {
    /// Where the chain is declared (the attribute, the `[[chain]]` table).
    pub at: L,
    /// Its entries.
    pub entries: Vec<Entry<L>>,
    /// The reader could not read the section (its own problem says why): no further checks.
    pub unreadable: bool,
}

/// `key = value`.
#[derive(Clone)]
pub struct Entry<L> {
    /// The key as written.
    pub key: String,
    /// Where the key is.
    pub key_at: L,
    /// The value.
    pub value: Item<L>,
}

/// A value with where it is.
#[derive(Clone)]
pub struct Item<L> {
    /// The value.
    pub value: RawValue<L>,
    /// Where it is.
    pub at: L,
}

/// A value as written, in terms both syntaxes share.
#[derive(Clone)]
pub enum RawValue<L> {
    /// A number (an integer or float literal, possibly negated).
    Number(f64),
    /// A string.
    Text(String),
    /// Any other Rust expression (the derive only; boxed, it is large).
    Expr(Box<syn::Expr>),
    /// An array.
    List(Vec<Item<L>>),
    /// Something else, named for messages (`boolean`, `table`, ...).
    Other(&'static str),
}

/// One thing wrong with a description: a lower-case message with keys in backticks, where it
/// is, and notes pointing elsewhere.
#[derive(Clone, Debug, PartialEq)]
pub struct Problem<L> {
    /// Where the problem is.
    pub at: L,
    /// What is wrong and what was expected.
    pub message: String,
    /// Related places (a duplicate's first use, the other chain of a pair).
    pub notes: Vec<(L, String)>,
}

impl<L> Problem<L> {
    /// A problem without notes.
    pub fn new(at: L, message: impl Into<String>) -> Self {
        Problem { at, message: message.into(), notes: Vec::new() }
    }

    fn note(mut self, at: L, message: impl Into<String>) -> Self {
        self.notes.push((at, message.into()));
        self
    }
}

/// A reader's place type, as the model records where a value is written.
pub trait Locate: Clone {
    /// The place as a [`Location`].
    fn location(&self) -> Location;
}

impl Locate for Span {
    fn location(&self) -> Location {
        Location::Span(*self)
    }
}

impl Locate for std::ops::Range<usize> {
    fn location(&self) -> Location {
        Location::Bytes(self.clone())
    }
}

/// Where each geometric value of `section` is written, in [`Geometric::ALL`] order: a
/// coordinate of a pair `[x, y]` at its own number, a point written whole at the whole value.
fn written_at<L: Locate>(section: &Section<L>) -> [Option<Location>; 6] {
    Geometric::ALL.map(|which| {
        let item = &section.entries.iter().find(|e| e.key == which.key())?.value;
        match (&item.value, which.coordinate()) {
            (RawValue::List(xy), Some(c)) if xy.len() == 2 => Some(xy[c].at.location()),
            _ => Some(item.at.location()),
        }
    })
}

/// What a description says about its shape even when it has mistakes: enough for the derive to
/// emit a stub `impl` of the right `ParallelRobot<N, M>` beside its errors.
#[derive(Clone, Debug)]
pub struct Outline {
    /// The task, the point task where it is missing or misspelt.
    pub task: Task,
    /// The runtime path, the default where it is missing or malformed.
    pub runtime_path: TokenStream,
    /// How many chains are declared, well-formed or not.
    pub chains: usize,
}

impl<L: Clone> Raw<L> {
    /// The outline, known whatever else is wrong.
    pub fn outline(&self) -> Outline {
        let mut robot = placeholder_robot();
        for entry in &self.robot {
            if let Some(key) = keys::ROBOT.iter().find(|k| k.name == entry.key) {
                if matches!(key.kind, Kind::Choice(..) | Kind::Path(..)) {
                    let _ = store(key, &entry.value, self.front, &mut robot);
                }
            }
        }
        Outline { task: robot.task, runtime_path: robot.runtime_path, chains: self.chains.len() }
    }
}

fn placeholder_robot() -> Robot {
    Robot {
        name: Ident::new("Robot", Span::call_site()),
        task: Task::Point,
        chains: Vec::new(),
        runtime_path: quote!(::kinegen),
        bodies: Default::default(),
        parameterized: Default::default(),
    }
}

/// The most chains a robot may have. Real planar parallel robots have a handful; far beyond
/// this the straight-line bodies grow so long that rustc's debug builds run out of stack (seen
/// from about 150 chains), so the limit is a clear error instead of a compiler crash.
pub const MAX_CHAINS: usize = 32;

/// Checks a description and builds the robot.
///
/// # Errors
/// Every problem found, the reader's own first: unknown, duplicate and missing keys (with the
/// nearest known key for a typo), values of the wrong kind, lengths that are not finite and
/// positive, coordinates that are not finite, a key that does not fit the task, too few chains
/// for the task, and chains whose literal bases are too far apart to ever meet.
pub fn validate<L: Locate>(raw: Raw<L>) -> Result<ValidRobot, Vec<Problem<L>>> {
    // The task decides which keys fit, robot-level ones included, wherever `task` is written.
    let task = raw.outline().task;
    let mut problems = raw.problems;
    let front = raw.front;
    let mut robot = placeholder_robot();
    if let Some(name) = raw.name {
        robot.name = name;
    }
    let _ = read_section(
        &raw.robot,
        keys::ROBOT,
        front,
        (task, None),
        &raw.at,
        &mut robot,
        &mut problems,
    );
    let mut chains = Vec::with_capacity(raw.chains.len());
    // Per chain: where its `base` was written, for the reach check; `None` for a chain that
    // already has a problem, so it is not reported again.
    let mut bases: Vec<Option<L>> = Vec::with_capacity(raw.chains.len());
    // Per chain: whether it writes `rating` (valid or not), for the every-or-none rule.
    let mut rated: Vec<bool> = Vec::with_capacity(raw.chains.len());
    for (i, section) in raw.chains.iter().enumerate() {
        let mut chain = Chain::default();
        rated.push(section.unreadable || section.entries.iter().any(|e| e.key == "rating"));
        let base = if section.unreadable {
            None
        } else {
            let chain_of = (task, Some(i));
            let (ok, at) = read_section(
                &section.entries,
                keys::CHAIN,
                front,
                chain_of,
                &section.at,
                &mut chain,
                &mut problems,
            );
            if robot.parameterized == Parameterized::Required {
                not_places(&chain, i, &at, &section.at, &mut problems);
            }
            chain.written_at = written_at(section);
            ok.then(|| at.get("base").cloned().unwrap_or_else(|| section.at.clone()))
        };
        bases.push(base);
        chains.push(chain);
    }
    let min = task.min_chains();
    if chains.len() < min {
        problems.push(Problem::new(
            raw.at.clone(),
            format!(
                "a {} robot needs at least {} chains, found {}",
                task.as_str(),
                if min == 2 { "two" } else { "three" },
                chains.len()
            ),
        ));
    }
    if chains.len() > MAX_CHAINS {
        problems.push(Problem::new(
            raw.at.clone(),
            format!("kinegen supports robots of up to {MAX_CHAINS} chains, found {}", chains.len()),
        ));
    }
    // Ratings describe the actuator set as a whole: a distribution needs one per actuator.
    let first = raw.chains.iter().zip(&rated).position(|(s, &r)| r && !s.unreadable);
    if let Some(first) = first {
        for (i, section) in raw.chains.iter().enumerate() {
            if !rated[i] {
                problems.push(
                    Problem::new(
                        section.at.clone(),
                        format!(
                            "chain {} has no `rating`: declare one on every chain or on none",
                            i + 1
                        ),
                    )
                    .note(
                        raw.chains[first].at.clone(),
                        format!("chain {} declares one", first + 1),
                    ),
                );
            }
        }
    }
    for (i, j, message) in unreachable_pairs(&chains) {
        if let (Some(a), Some(b)) = (&bases[i], &bases[j]) {
            problems.push(
                Problem::new(a.clone(), message)
                    .note(b.clone(), format!("chain {} is declared here", j + 1)),
            );
        }
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    robot.chains = chains;
    Ok(ValidRobot::new_unchecked(robot))
}

/// With `parameterized = "required"`: a problem at each geometry value of chain `i` read from
/// `self` that cannot be assigned to, since calibration writes the fitted parameters back.
fn not_places<L: Clone>(
    chain: &Chain,
    i: usize,
    at: &HashMap<&'static str, L>,
    section_at: &L,
    problems: &mut Vec<Problem<L>>,
) {
    let mut keys: Vec<(&'static str, &Value)> = vec![
        ("base", &chain.base[0]),
        ("base", &chain.base[1]),
        ("proximal", &chain.proximal),
        ("distal", &chain.distal),
    ];
    if let Some(p) = &chain.platform {
        keys.extend([("platform", &p[0]), ("platform", &p[1])]);
    }
    let mut reported: Vec<&str> = Vec::new();
    for (key, value) in keys {
        let Value::Runtime(e) = value else { continue };
        if e.is_place() || reported.contains(&key) {
            continue;
        }
        reported.push(key);
        let shown = e.whole().map_or_else(|| e.name(), |(w, _)| w.to_string().replace(' ', ""));
        problems.push(Problem::new(
            at.get(key).unwrap_or(section_at).clone(),
            format!(
                "`{key}` of chain {} reads `{shown}`, which cannot be assigned to, and \
                 `parameterized = \"required\"` needs every runtime geometry value to be a field \
                 or an indexed field of `self` (calibration writes the fitted values back)",
                i + 1
            ),
        ));
    }
}

/// Reads the entries of one section into `target` with the key table `keys`; returns whether
/// the section was free of problems and where each key's value was written. `at` is the task
/// and, for a chain section, the chain's index.
fn read_section<T, L: Clone>(
    entries: &[Entry<L>],
    keys: &'static [Key<T>],
    front: Front,
    (actual, chain): (Task, Option<usize>),
    section_at: &L,
    target: &mut T,
    problems: &mut Vec<Problem<L>>,
) -> (bool, HashMap<&'static str, L>) {
    let before = problems.len();
    let known: Vec<&'static str> =
        keys.iter().filter(|k| k.is_for(front)).map(|k| k.name).collect();
    let mut seen: HashMap<&'static str, (L, L)> = HashMap::new();
    for entry in entries {
        let Some(key) = keys.iter().find(|k| k.name == entry.key && k.is_for(front)) else {
            // A likely typo gets its correction; anything else the list of keys.
            let message = match nearest(&entry.key, &known) {
                Some(k) => format!("unknown key `{}`; did you mean `{k}`?", entry.key),
                None => {
                    let list = known.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>();
                    format!("unknown key `{}` (expected one of {})", entry.key, list.join(", "))
                }
            };
            problems.push(Problem::new(entry.key_at.clone(), message));
            continue;
        };
        if let Some((first, _)) = seen.get(key.name) {
            problems.push(
                Problem::new(entry.key_at.clone(), format!("duplicate key `{}`", key.name))
                    .note(first.clone(), format!("the first `{}` is here", key.name)),
            );
            continue;
        }
        seen.insert(key.name, (entry.key_at.clone(), entry.value.at.clone()));
        if let Need::Task { task, why } | Need::OnlyFor { task, why } = key.need {
            if actual != task {
                problems.push(Problem::new(
                    entry.value.at.clone(),
                    format!("`{}` is only for `task = \"{}\"`: {why}", key.name, task.as_str()),
                ));
                continue;
            }
        }
        if let Err(problem) = store(key, &entry.value, front, target) {
            problems.push(problem);
        }
    }
    for key in keys.iter().filter(|k| k.is_for(front)) {
        let required = match key.need {
            Need::Required => true,
            Need::Task { task, .. } => task == actual,
            Need::Optional | Need::OnlyFor { .. } => false,
        };
        // A key written with a typo already has a "did you mean" problem; not also "missing".
        let mentioned =
            entries.iter().any(|e| e.key == key.name || nearest(&e.key, &known) == Some(key.name));
        if required && !mentioned {
            let message = match (key.need, chain) {
                (Need::Task { task, .. }, Some(i)) => format!(
                    "chain {} is missing `{}`, required for `task = \"{}\"`",
                    i + 1,
                    key.name,
                    task.as_str()
                ),
                (_, Some(i)) => format!("chain {} is missing `{}`", i + 1, key.name),
                (_, None) => format!("the robot is missing `{}`", key.name),
            };
            problems.push(Problem::new(section_at.clone(), message));
        }
    }
    let at = seen.into_iter().map(|(k, (_, v))| (k, v)).collect();
    (problems.len() == before, at)
}

/// Pairs of chains that can never share an end point, where everything involved is a literal.
/// With `P_i − P_j = R(γ)(c_i − c_j)` of fixed length `s` (0 for the point task) and each
/// `|P_i − A_i| ≤ a_i + b_i = r_i`, the triangle inequality needs both
/// `|A_i − A_j| ≤ r_i + r_j + s` and `s ≤ |A_i − A_j| + r_i + r_j`.
fn unreachable_pairs(chains: &[Chain]) -> Vec<(usize, usize, String)> {
    let reach = |c: &Chain| {
        let attach = match &c.platform {
            Some([x, y]) => (x.literal()?, y.literal()?),
            None => (0.0, 0.0),
        };
        Some((
            c.base[0].literal()?,
            c.base[1].literal()?,
            c.proximal.literal()? + c.distal.literal()?,
            attach,
        ))
    };
    let mut out = Vec::new();
    for i in 0..chains.len() {
        for j in i + 1..chains.len() {
            let (Some((xi, yi, ri, ci)), Some((xj, yj, rj, cj))) =
                (reach(&chains[i]), reach(&chains[j]))
            else {
                continue;
            };
            // Finite coordinates can still be so far apart that the distance overflows: then
            // it is infinite, and larger than any finite reach.
            let d = ((xi - xj).powi(2) + (yi - yj).powi(2)).sqrt();
            let s = ((ci.0 - cj.0).powi(2) + (ci.1 - cj.1).powi(2)).sqrt();
            let reach = ri + rj;
            if !reach.is_finite() || d.is_nan() || s.is_nan() {
                continue;
            }
            // Messages number chains from 1, as they are declared and as figures label them.
            let (n, m) = (i + 1, j + 1);
            if d > reach + s {
                let message = if s > 0.0 {
                    format!(
                        "chains {n} and {m} can never meet: their bases are {d} mm apart but \
                         their combined reach plus the distance of their attachment points is {} \
                         mm",
                        reach + s
                    )
                } else {
                    format!(
                        "chains {n} and {m} can never meet: their bases are {d} mm apart but \
                         their combined reach is {reach} mm"
                    )
                };
                out.push((i, j, message));
            } else if s > d + reach {
                out.push((
                    i,
                    j,
                    format!(
                        "chains {n} and {m} can never meet: their attachment points are {s} mm \
                         apart but their bases are {d} mm apart and their combined reach is \
                         {reach} mm"
                    ),
                ));
            }
        }
    }
    out
}
