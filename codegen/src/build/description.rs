//! The TOML robot description: the same model and keys as the attributes.
//!
//! ```toml
//! name = "HapticShift"      # the Rust type the code is generated for
//! task = "point"            # optional; "point" (default) or "pose" (a moving platform)
//!
//! [[chain]]                 # one table per chain, in actuator order
//! base = [0.0, 0.0]         # A_i in mm
//! proximal = 200.0          # a_i in mm
//! distal = 200.0            # b_i in mm
//! elbow = "left"            # or "right"
//! # platform = [cx, cy]     # pose task only: the attachment point in the platform frame, mm
//! ```
//!
//! Any number may instead be a string holding an `f64` expression on `self`, a runtime
//! parameter read from the robot value once per call: `proximal = "self.a[0]"`,
//! `base = "self.bases[1]"` (an `[f64; 2]`) or `base = ["self.x0", 0.0]`. A robot with runtime
//! parameters declares its own struct; for an all-literal robot the generated file declares a unit
//! struct.

use std::ops::Range;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::error::Error;
use crate::model::{self, Chain, Elbow, Field, Robot, Task, Value};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    name: Spanned<String>,
    task: Option<Spanned<String>>,
    chain: Option<Spanned<Vec<Spanned<RawChain>>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawChain {
    base: Spanned<toml::Value>,
    proximal: Spanned<toml::Value>,
    distal: Spanned<toml::Value>,
    elbow: Spanned<String>,
    platform: Option<Spanned<toml::Value>>,
}

/// Parses and validates a description; `path` is only used in messages.
///
/// # Errors
/// [`Error::Description`] with the line and column of the first mistake: malformed TOML,
/// unknown or missing keys, a value of the wrong type, a length that is not finite and
/// positive, fewer than two chains, an unknown elbow or task, chains that can never meet.
pub fn parse_description(source: &str, path: &Path, runtime_path: &str) -> Result<Robot, Error> {
    let at = |span: Range<usize>, message: String| {
        let (line, column) = line_column(source, span.start);
        Error::Description { path: path.to_path_buf(), line, column, message }
    };
    let raw: RawRobot = toml::from_str(source).map_err(|e| {
        let message = e.message().to_string();
        at(e.span().unwrap_or(0..0), message)
    })?;
    let name = raw.name.get_ref();
    if syn::parse_str::<syn::Ident>(name).is_err() {
        return Err(at(
            raw.name.span(),
            format!("`name` must be a Rust type name, found `{name}`"),
        ));
    }
    let task = match &raw.task {
        None => Task::Point,
        Some(t) => Task::from_name(t.get_ref()).ok_or_else(|| {
            at(t.span(), format!("unknown task `{}`, expected \"point\" or \"pose\"", t.get_ref()))
        })?,
    };
    let Some(raw_chains) = raw.chain else {
        return Err(at(0..0, "missing `[[chain]]` tables: a robot needs at least two".into()));
    };
    let mut chains = Vec::new();
    let mut spans = Vec::new();
    for c in raw_chains.get_ref() {
        let c = c.get_ref();
        let elbow = match c.elbow.get_ref().as_str() {
            "left" => Elbow::Left,
            "right" => Elbow::Right,
            other => {
                return Err(at(
                    c.elbow.span(),
                    format!("`elbow` expects \"left\" or \"right\", found \"{other}\""),
                ))
            }
        };
        let base = pair(c.base.get_ref(), "base").map_err(|m| at(c.base.span(), m))?;
        let platform = match &c.platform {
            Some(p) => Some(pair(p.get_ref(), "platform").map_err(|m| at(p.span(), m))?),
            None => None,
        };
        let proximal =
            value(c.proximal.get_ref(), "proximal").map_err(|m| at(c.proximal.span(), m))?;
        let distal = value(c.distal.get_ref(), "distal").map_err(|m| at(c.distal.span(), m))?;
        let platform_span = c.platform.as_ref().map_or(c.base.span(), |p| p.span());
        chains.push(Chain { base, proximal, distal, elbow, platform });
        spans.push((c.base.span(), c.proximal.span(), c.distal.span(), platform_span));
    }
    let robot = Robot { name: name.clone(), task, chains, runtime_path: runtime_path.to_string() };
    if let Some(problem) = model::validate(&robot).into_iter().next() {
        let span = match (problem.chains.first(), problem.field) {
            (None, _) => raw_chains.span(),
            (Some(&i), Some(Field::Base) | None) => spans[i].0.clone(),
            (Some(&i), Some(Field::Proximal)) => spans[i].1.clone(),
            (Some(&i), Some(Field::Distal)) => spans[i].2.clone(),
            (Some(&i), Some(Field::Platform)) => spans[i].3.clone(),
        };
        return Err(at(span, problem.message));
    }
    Ok(robot)
}

/// A pair `[x, y]` of values, or a string holding a `self.` expression of type `[f64; 2]`.
fn pair(v: &toml::Value, key: &str) -> Result<[Value; 2], String> {
    match v {
        toml::Value::Array(xy) if xy.len() == 2 => Ok([value(&xy[0], key)?, value(&xy[1], key)?]),
        toml::Value::String(s) if s.trim_start().starts_with("self") => {
            Ok([Value::Runtime(format!("({s})[0]")), Value::Runtime(format!("({s})[1]"))])
        }
        _ => {
            Err(format!("`{key}` expects a pair [x, y] of numbers (mm) or a \"self.\" expression"))
        }
    }
}

/// A number, or a string holding a `self.` expression that parses as Rust.
fn value(v: &toml::Value, key: &str) -> Result<Value, String> {
    match v {
        toml::Value::Float(f) => Ok(Value::Literal(*f)),
        toml::Value::Integer(i) => Ok(Value::Literal(*i as f64)),
        toml::Value::String(s) if s.trim_start().starts_with("self") => {
            match syn::parse_str::<syn::Expr>(s) {
                Ok(_) => Ok(Value::Runtime(s.clone())),
                Err(e) => Err(format!("`{key}`: \"{s}\" is not a Rust expression: {e}")),
            }
        }
        other => Err(format!(
            "`{key}` expects a number (mm) or a \"self.\" expression string, found {}",
            other.type_str()
        )),
    }
}

/// 1-based line and column (in characters) of byte offset `at`.
fn line_column(source: &str, at: usize) -> (usize, usize) {
    let at = at.min(source.len());
    let before = &source[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}
