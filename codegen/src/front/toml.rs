//! The TOML reader: a description becomes the shared front end's [`Raw`] description, and its
//! problems `file:line:column` diagnostics. The format is documented on `kinegen_codegen::build`.
//! The only module that reads TOML.

use std::ops::Range;
use std::path::Path;

use ::toml::de::{DeTable, DeValue};
use ::toml::Spanned;

use crate::error::{Diagnostic, Error};
use crate::front::{self, Entry, Front, Item, Problem, Raw, RawValue, Section};
use crate::model::ValidRobot;

/// Reads and validates a description; `path` is only used in messages.
///
/// # Errors
/// [`Error::Description`] with every problem, each with its line and column: malformed TOML
/// (only that, since nothing after it can be read), and otherwise every problem the shared
/// validation finds.
pub fn parse_robot(source: &str, path: &Path) -> Result<ValidRobot, Error> {
    let fail = |problems: Vec<Problem<Range<usize>>>| {
        let mut problems: Vec<Diagnostic> =
            problems.into_iter().map(|p| diagnostic(source, p)).collect();
        // In file order, as a compiler lists them (the sort is stable: one place keeps the
        // order the checks found its problems in).
        problems.sort_by_key(|d| (d.line, d.column));
        Error::Description { path: path.to_path_buf(), problems }
    };
    let raw = read(source).map_err(|p| fail(vec![p]))?;
    front::validate(raw).map_err(fail)
}

/// The [`Raw`] description of a TOML file, or its syntax error.
pub fn read(source: &str) -> Result<Raw<Range<usize>>, Problem<Range<usize>>> {
    let table = DeTable::parse(source)
        .map_err(|e| Problem::new(e.span().unwrap_or(0..0), e.message().to_string()))?;
    let mut raw = Raw {
        front: Front::Toml,
        at: 0..0,
        name: None,
        robot: Vec::new(),
        chains: Vec::new(),
        problems: Vec::new(),
    };
    for (key, value) in table.get_ref() {
        if key.get_ref() == "chain" {
            raw.at = key.span();
            match value.get_ref() {
                DeValue::Array(tables) if tables.iter().all(|t| t.get_ref().is_table()) => {
                    for t in tables {
                        let DeValue::Table(entries) = t.get_ref() else { continue };
                        raw.chains.push(Section {
                            at: t.span(),
                            entries: entries.iter().map(|(k, v)| entry(k, v)).collect(),
                            unreadable: false,
                        });
                    }
                }
                _ => raw.problems.push(Problem::new(
                    value.span(),
                    "`chain` expects `[[chain]]` tables, one per chain",
                )),
            }
        } else if is_table(value) && front::nearest(key.get_ref(), &["chain"]).is_some() {
            // A misspelt `[[chain]]` would otherwise be an unknown robot key whose list of
            // expected keys does not mention tables.
            raw.problems.push(Problem::new(
                key.span(),
                format!("unknown table `{}`; did you mean `[[chain]]`?", key.get_ref()),
            ));
        } else {
            raw.robot.push(entry(key, value));
        }
    }
    Ok(raw)
}

/// Whether `value` is written as a table or an array of tables (`[x]`, `[[x]]`).
fn is_table(value: &Spanned<DeValue<'_>>) -> bool {
    match value.get_ref() {
        DeValue::Table(_) => true,
        DeValue::Array(a) => !a.is_empty() && a.iter().all(|t| t.get_ref().is_table()),
        _ => false,
    }
}

fn entry(
    key: &Spanned<std::borrow::Cow<'_, str>>,
    value: &Spanned<DeValue<'_>>,
) -> Entry<Range<usize>> {
    Entry { key: key.get_ref().to_string(), key_at: key.span(), value: item(value) }
}

fn item(value: &Spanned<DeValue<'_>>) -> Item<Range<usize>> {
    let v = match value.get_ref() {
        DeValue::String(s) => RawValue::Text(s.to_string()),
        DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
            .map_or(RawValue::Other("an integer out of range"), |i| RawValue::Number(i as f64)),
        DeValue::Float(f) => {
            f.as_str().parse::<f64>().map_or(RawValue::Other("a float"), RawValue::Number)
        }
        DeValue::Boolean(_) => RawValue::Other("a boolean"),
        DeValue::Datetime(_) => RawValue::Other("a datetime"),
        DeValue::Array(a) => RawValue::List(a.iter().map(item).collect()),
        DeValue::Table(_) => RawValue::Other("a table"),
    };
    Item { value: v, at: value.span() }
}

/// `p` with its byte offsets in `source` turned into 1-based lines and columns.
pub fn diagnostic(source: &str, p: Problem<Range<usize>>) -> Diagnostic {
    let (line, column) = line_column(source, p.at.start);
    let notes = p
        .notes
        .into_iter()
        .map(|(at, message)| {
            let (line, column) = line_column(source, at.start);
            Diagnostic { line, column, message, notes: Vec::new() }
        })
        .collect();
    Diagnostic { line, column, message: p.message, notes }
}

/// 1-based line and column (in characters) of byte offset `at`.
fn line_column(source: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(source.len());
    while !source.is_char_boundary(at) {
        at -= 1;
    }
    let before = &source[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}
