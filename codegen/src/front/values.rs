//! One value against its key's kind: numbers, points, choices, paths and type names, and what
//! counts as a runtime expression (a Rust expression on `self`; in TOML, a string holding one).

use proc_macro2::Ident;
use quote::ToTokens;

use super::keys::{Key, Kind};
use super::{nearest, Front, Item, Problem, RawValue};
use crate::model::{RuntimeExpr, Value};

/// Checks `item` against the kind of `key` and stores it in `target`.
pub(super) fn store<T, L: Clone>(
    key: &Key<T>,
    item: &Item<L>,
    front: Front,
    target: &mut T,
) -> Result<(), Problem<L>> {
    let name = key.name;
    match &key.kind {
        // A literal is checked against the kind's range; a runtime value at run time.
        Kind::Length(set) => set(
            target,
            ranged(name, key.unit, item, front, |x| x > 0.0, "must be a finite length > 0 mm")?,
        ),
        Kind::Positive(set) => {
            set(target, ranged(name, key.unit, item, front, |x| x > 0.0, "must be finite and > 0")?)
        }
        Kind::NonNegative(set) => {
            set(target, ranged(name, key.unit, item, front, |x| x >= 0.0, "must be finite and ≥ 0")?)
        }
        Kind::Offset(set) => {
            set(target, ranged(name, key.unit, item, front, |_| true, "must be finite")?)
        }
        Kind::Point(set) => set(target, point(name, key.unit, item, front)?),
        Kind::Choice(names, set) => {
            let expected =
                names.iter().map(|n| format!("`\"{n}\"`")).collect::<Vec<_>>().join(" or ");
            match &item.value {
                RawValue::Text(t) => match names.iter().position(|n| n == t) {
                    Some(i) => set(target, i),
                    None => {
                        let hint = nearest(t, names)
                            .map_or(String::new(), |n| format!("; did you mean `\"{n}\"`?"));
                        return Err(Problem::new(
                            item.at.clone(),
                            format!("`{name}` expects {expected}, found `\"{t}\"`{hint}"),
                        ));
                    }
                },
                _ => return Err(Problem::new(item.at.clone(), format!("`{name}` expects {expected}"))),
            }
        }
        Kind::Path(set) => match &item.value {
            RawValue::Expr(e) => match &**e {
                // A module path: generic arguments (`a::<T>`) name no crate.
                syn::Expr::Path(p)
                    if p.qself.is_none() && p.path.segments.iter().all(|s| s.arguments.is_none()) =>
                {
                    set(target, p.path.to_token_stream())
                }
                _ => {
                    return Err(Problem::new(
                        item.at.clone(),
                        format!("`{name}` expects a path such as `::kinegen`"),
                    ))
                }
            },
            _ => {
                return Err(Problem::new(
                    item.at.clone(),
                    format!("`{name}` expects a path such as `::kinegen`"),
                ))
            }
        },
        Kind::TypeName(set) => match &item.value {
            RawValue::Text(t) => match type_name(t) {
                Some(ident) => set(target, ident),
                None => {
                    return Err(Problem::new(
                        item.at.clone(),
                        format!("`{name}` must be a Rust type name, found `\"{t}\"`"),
                    ))
                }
            },
            _ => {
                return Err(Problem::new(
                    item.at.clone(),
                    format!("`{name}` expects a string holding a Rust type name"),
                ))
            }
        },
    }
    Ok(())
}

/// A number or a runtime `f64`; a literal must be finite and satisfy `ok`, else "`key` `rule`,
/// found x".
fn ranged<L: Clone>(
    key: &str,
    unit: &str,
    item: &Item<L>,
    front: Front,
    ok: fn(f64) -> bool,
    rule: &str,
) -> Result<Value, Problem<L>> {
    let v = scalar(key, unit, item, front)?;
    match v {
        Value::Literal(x) if !x.is_finite() || !ok(x) => {
            Err(Problem::new(item.at.clone(), format!("`{key}` {rule}, found {x}")))
        }
        v => Ok(v),
    }
}

/// A finite number or a runtime `f64` (the caller checks ranges).
fn scalar<L: Clone>(
    key: &str,
    unit: &str,
    item: &Item<L>,
    front: Front,
) -> Result<Value, Problem<L>> {
    if let RawValue::Number(x) = item.value {
        return Ok(Value::Literal(x));
    }
    match runtime(&item.value, front) {
        Some(Ok(e)) => Ok(Value::Runtime(e)),
        Some(Err(problem)) => Err(Problem::new(item.at.clone(), format!("`{key}`: {problem}"))),
        None => Err(Problem::new(
            item.at.clone(),
            format!(
                "`{key}` expects a number{} or a `self.` expression of type `f64`{}",
                in_unit(unit),
                other_hint(&item.value, front)
            ),
        )),
    }
}

/// A pair `[x, y]` of finite numbers or runtime values, or one runtime `[f64; 2]`.
fn point<L: Clone>(
    key: &str,
    unit: &str,
    item: &Item<L>,
    front: Front,
) -> Result<[Value; 2], Problem<L>> {
    match &item.value {
        RawValue::List(xy) if xy.len() == 2 => {
            let coordinate = |c: &Item<L>| {
                let v = scalar(key, unit, c, front)?;
                match v {
                    Value::Literal(x) if !x.is_finite() => Err(Problem::new(
                        c.at.clone(),
                        format!("`{key}` coordinates must be finite, found {x}"),
                    )),
                    v => Ok(v),
                }
            };
            Ok([coordinate(&xy[0])?, coordinate(&xy[1])?])
        }
        value => match runtime(value, front) {
            // `self.b[i]` indexed again needs no parentheses (every accepted expression is a
            // postfix chain or parenthesised), and then reads exactly like `self.b[i][0]`
            // written out, so both share one parameter.
            Some(Ok(e)) => Ok([0, 1].map(|i| Value::Runtime(RuntimeExpr::coordinate(e.tokens(), i)))),
            Some(Err(problem)) => Err(Problem::new(item.at.clone(), format!("`{key}`: {problem}"))),
            None => Err(Problem::new(
                item.at.clone(),
                format!(
                    "`{key}` expects a pair `[x, y]` of numbers{} or a `self.` expression of \
                     type `[f64; 2]`{}",
                    in_unit(unit),
                    other_hint(value, front)
                ),
            )),
        },
    }
}

/// The runtime expression a value holds: `Some(Ok)` for an expression on `self` (a Rust
/// expression in the derive, a string holding one in TOML), `Some(Err)` for a TOML string that
/// reads from `self` but does not parse, `None` for anything else.
fn runtime<L>(value: &RawValue<L>, front: Front) -> Option<Result<RuntimeExpr, String>> {
    match (value, front) {
        (RawValue::Expr(e), Front::Derive) if is_self_expr(e) => {
            Some(Ok(RuntimeExpr::new(e.to_token_stream())))
        }
        (RawValue::Text(s), Front::Toml) => match syn::parse_str::<syn::Expr>(s) {
            Ok(e) if is_self_expr(&e) => Some(Ok(RuntimeExpr::new(e.to_token_stream()))),
            Ok(_) => None,
            Err(e) if s.trim_start().starts_with("self") => {
                Some(Err(format!("`{s}` is not a Rust expression: {e}")))
            }
            Err(_) => None,
        },
        _ => None,
    }
}

/// A hint for the likely mistake behind a value of the wrong kind.
fn other_hint<L>(value: &RawValue<L>, front: Front) -> String {
    match (value, front) {
        (RawValue::Text(_), Front::Derive) => "; write the value without quotes".into(),
        (RawValue::Other(kind), _) => format!(", found {kind}"),
        (RawValue::List(l), _) if l.len() == 1 => ", found an array of one value".into(),
        (RawValue::List(l), _) => format!(", found an array of {} values", l.len()),
        _ => String::new(),
    }
}

/// Whether the expression reads from `self`: `self.a`, `self.a[0]`, `self.len()`, `(self.a)`.
fn is_self_expr(e: &syn::Expr) -> bool {
    match e {
        syn::Expr::Path(p) => p.qself.is_none() && p.path.is_ident("self"),
        syn::Expr::Field(f) => is_self_expr(&f.base),
        syn::Expr::Index(i) => is_self_expr(&i.expr),
        syn::Expr::MethodCall(m) => is_self_expr(&m.receiver),
        syn::Expr::Paren(p) => is_self_expr(&p.expr),
        _ => false,
    }
}


/// `s` as a type name, if it is exactly one identifier (raw ones such as `r#Type` included; no
/// surrounding whitespace, comments or other tokens).
pub(crate) fn type_name(s: &str) -> Option<Ident> {
    syn::parse_str::<Ident>(s).ok().filter(|ident| *ident == s)
}

/// ` (mm)` for a unit, nothing without one.
fn in_unit(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" ({unit})")
    }
}
