//! `syn` to model: parses `#[robot(..)]` and `#[chain(..)]` on a `DeriveInput` into a
//! [`Robot`], collecting every mistake as a spanned `syn::Error`. The only module that touches
//! `syn::DeriveInput`.

mod errors;
pub mod sym;

pub use errors::Errors;

use std::collections::HashMap;

use proc_macro2::{Span, TokenStream};
use quote::ToTokens;
use syn::ext::IdentExt;
use syn::parse::ParseStream;
use syn::spanned::Spanned;
use syn::{Attribute, Expr, ExprLit, Ident, Lit, Token, UnOp};

use crate::model::{self, Chain, Elbow, Field, Robot, Task, Value};

/// Where the pieces of one chain were written, to point validation errors at them.
struct ChainSpans {
    attr: Span,
    base: Span,
    proximal: Span,
    distal: Span,
    platform: Span,
}

impl ChainSpans {
    /// Every piece at `span` until its key is seen.
    fn at(span: Span) -> Self {
        ChainSpans { attr: span, base: span, proximal: span, distal: span, platform: span }
    }
}

/// Parses and validates the robot declared on `input`.
///
/// # Errors
/// Every problem found, merged into one `syn::Error` (each part with its own span): a derive on
/// something other than a plain struct, unknown, duplicate or missing keys, values of the wrong
/// kind, and the model checks of [`model::validate`].
pub fn parse_robot(input: &syn::DeriveInput) -> Result<Robot, syn::Error> {
    parse_robot_spanned(input).map(|(robot, _)| robot)
}

/// The original tokens (with their spans) of every runtime expression of a model, keyed by the
/// source text its [`Value::Runtime`] holds, so generated code can point rustc's errors (a
/// missing field, a wrong type) at what the user wrote.
pub type RuntimeTokens = HashMap<String, TokenStream>;

/// [`parse_robot`], also returning the [`RuntimeTokens`] of the declaration.
///
/// # Errors
/// As [`parse_robot`].
pub fn parse_robot_spanned(input: &syn::DeriveInput) -> Result<(Robot, RuntimeTokens), syn::Error> {
    parse_with_outline(input).0
}

/// What a declaration says about its shape even when it has mistakes: enough for the derive to
/// emit a stub `impl` of the right `ParallelRobot<N, M>` beside the errors.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// The task, `"point"` where it was missing or misspelt.
    pub task: Task,
    /// The runtime path, the default where it was missing or malformed.
    pub runtime_path: String,
    /// How many `#[chain(..)]` attributes there are, well-formed or not.
    pub chains: usize,
}

/// [`parse_robot_spanned`], also returning the declaration's [`Outline`], which is known even
/// when parsing failed.
pub fn parse_with_outline(
    input: &syn::DeriveInput,
) -> (Result<(Robot, RuntimeTokens), syn::Error>, Outline) {
    let mut errors = Errors::new();
    let mut runtime = RuntimeTokens::new();
    match &input.data {
        syn::Data::Struct(_) => {}
        syn::Data::Enum(e) => {
            errors.error(e.enum_token.span, "`Robot` can only be derived for a struct, not an enum")
        }
        syn::Data::Union(u) => errors
            .error(u.union_token.span, "`Robot` can only be derived for a struct, not a union"),
    }
    if !input.generics.params.is_empty() {
        errors.error(
            input.generics.span(),
            "`Robot` does not support generic structs yet: declare a concrete type",
        );
    }
    let mut task = Task::Point;
    let mut runtime_path = Robot::DEFAULT_RUNTIME_PATH.to_string();
    let mut seen_robot: Option<Span> = None;
    let mut chains = Vec::new();
    let mut spans = Vec::new();
    let mut placeholders = Vec::new();
    for attr in &input.attrs {
        if attr.path().is_ident(sym::ROBOT) {
            if let Some(first) = seen_robot {
                let mut e = syn::Error::new(attr_span(attr), "duplicate `#[robot(..)]` attribute");
                e.combine(syn::Error::new(first, "the first `#[robot(..)]` is here"));
                errors.push(e);
            }
            seen_robot = Some(attr_span(attr));
            for (key, value) in pairs(attr, sym::ROBOT_KEYS, &mut errors) {
                match key.to_string().as_str() {
                    // task = "point" | "pose"
                    sym::TASK => match string(&value).as_deref().map(|t| (t, Task::from_name(t))) {
                        Some((_, Some(t))) => task = t,
                        Some((other, None)) => errors.error(
                            value.span(),
                            format!("unknown task `{other}`, expected `\"point\"` or `\"pose\"`"),
                        ),
                        None => {
                            errors.error(value.span(), "`task` expects `\"point\"` or `\"pose\"`")
                        }
                    },
                    // crate = path::to::kinegen
                    sym::CRATE => match &value {
                        Expr::Path(p) if p.qself.is_none() => {
                            runtime_path = p.path.to_token_stream().to_string().replace(' ', "")
                        }
                        _ => {
                            errors.error(value.span(), "`crate` expects a path such as `::kinegen`")
                        }
                    },
                    _ => unreachable!("pairs() filters unknown keys"),
                }
            }
        } else if attr.path().is_ident(sym::CHAIN) {
            let index = chains.len();
            if let Some((chain, s)) = parse_chain(attr, index, &mut errors, &mut runtime) {
                chains.push(chain);
                spans.push(s);
                placeholders.push(false);
            } else {
                placeholders.push(true);
                // Keep indices aligned with the declaration order for later messages.
                chains.push(placeholder_chain());
                spans.push(ChainSpans::at(attr_span(attr)));
            }
        }
    }
    let robot = Robot { name: input.ident.to_string(), task, chains, runtime_path };
    for problem in model::validate(&robot) {
        // A chain whose attribute already failed is only a stand-in; do not report it twice.
        if problem.chains.iter().any(|&c| placeholders[c]) {
            continue;
        }
        if problem.chains.is_empty() {
            errors.error(input.ident.span(), problem.message);
            continue;
        }
        // Point at every chain involved, the message on the first, a note on the others.
        for (k, &c) in problem.chains.iter().enumerate() {
            let s = &spans[c];
            let span = match problem.field {
                Some(Field::Base) => s.base,
                Some(Field::Proximal) => s.proximal,
                Some(Field::Distal) => s.distal,
                Some(Field::Platform) => s.platform,
                None => s.attr,
            };
            if k == 0 {
                errors.error(span, &problem.message);
            } else {
                errors.error(span, format!("chain {c} is declared here"));
            }
        }
    }
    let outline = Outline {
        task: robot.task,
        runtime_path: robot.runtime_path.clone(),
        chains: robot.chains.len(),
    };
    (errors.finish().map(|()| (robot, runtime)), outline)
}

/// A stand-in for a chain whose attribute had errors, so validation does not report it again.
fn placeholder_chain() -> Chain {
    Chain {
        base: [Value::Runtime("self".into()), Value::Runtime("self".into())],
        proximal: Value::Runtime("self".into()),
        distal: Value::Runtime("self".into()),
        elbow: Elbow::Left,
        platform: None,
    }
}

/// `#[chain(base = [x, y], proximal = a, distal = b, elbow = "left")]`; `None` after an error.
fn parse_chain(
    attr: &Attribute,
    index: usize,
    errors: &mut Errors,
    rt: &mut RuntimeTokens,
) -> Option<(Chain, ChainSpans)> {
    let mut base = None;
    let mut proximal = None;
    let mut distal = None;
    let mut elbow = None;
    let mut spans = ChainSpans::at(attr_span(attr));
    let mut platform = None;
    let mut ok = true;
    for (key, value) in pairs(attr, sym::CHAIN_KEYS, errors) {
        match key.to_string().as_str() {
            // base = [x, y]  or  base = self.bases[i]
            sym::BASE => {
                spans.base = value.span();
                base = pair(&value, sym::BASE, errors, rt);
                ok &= base.is_some();
            }
            // platform = [cx, cy]  or  platform = self.attach[i]  (pose task)
            sym::PLATFORM => {
                spans.platform = value.span();
                platform = pair(&value, sym::PLATFORM, errors, rt);
                ok &= platform.is_some();
            }
            // proximal = 200.0  or  proximal = self.a[0]
            sym::PROXIMAL => {
                spans.proximal = value.span();
                proximal = number(&value, sym::PROXIMAL, errors, rt);
                ok &= proximal.is_some();
            }
            // distal = 200.0  or  distal = self.b[0]
            sym::DISTAL => {
                spans.distal = value.span();
                distal = number(&value, sym::DISTAL, errors, rt);
                ok &= distal.is_some();
            }
            // elbow = "left" | "right"
            sym::ELBOW => {
                elbow = match string(&value).as_deref() {
                    Some("left") => Some(Elbow::Left),
                    Some("right") => Some(Elbow::Right),
                    _ => {
                        errors.error(value.span(), "`elbow` expects `\"left\"` or `\"right\"`");
                        None
                    }
                };
                ok &= elbow.is_some();
            }
            _ => unreachable!("pairs() filters unknown keys"),
        }
    }
    for (key, missing) in [
        (sym::BASE, base.is_none()),
        (sym::PROXIMAL, proximal.is_none()),
        (sym::DISTAL, distal.is_none()),
        (sym::ELBOW, elbow.is_none()),
    ] {
        if missing && !attr_mentions(attr, key) {
            errors.error(attr_span(attr), format!("chain {index} is missing `{key}`"));
            ok = false;
        }
    }
    if !ok {
        return None;
    }
    Some((
        Chain { base: base?, proximal: proximal?, distal: distal?, elbow: elbow?, platform },
        spans,
    ))
}

/// Whether `key` appears in the attribute, or a misspelling of it that the unknown-key error
/// already suggests it for (so neither a bad value nor a typo is also reported as missing).
fn attr_mentions(attr: &Attribute, key: &str) -> bool {
    attr.parse_args_with(|input: ParseStream| {
        let mut found = false;
        while !input.is_empty() {
            let k = input.call(Ident::parse_any)?.to_string();
            found |= k == key || nearest(&k, sym::CHAIN_KEYS) == Some(key);
            input.parse::<Token![=]>()?;
            input.parse::<Expr>()?;
            if !input.is_empty() {
                input.parse::<Token![,]>()?;
            }
        }
        Ok(found)
    })
    .unwrap_or(true)
}

/// Parses `key = expr, ...`, reporting syntax errors, unknown keys (with the nearest known key)
/// and duplicates (at the second use, noting the first). Returns the accepted pairs.
fn pairs(attr: &Attribute, known: &[&str], errors: &mut Errors) -> Vec<(Ident, Expr)> {
    let parsed = attr.parse_args_with(|input: ParseStream| {
        let mut out = Vec::new();
        while !input.is_empty() {
            let key = input.call(Ident::parse_any)?;
            input.parse::<Token![=]>()?;
            let value: Expr = input.parse()?;
            out.push((key, value));
            if !input.is_empty() {
                input.parse::<Token![,]>()?;
            }
        }
        Ok(out)
    });
    let all = match parsed {
        Ok(all) => all,
        Err(e) => {
            errors.push(e);
            return Vec::new();
        }
    };
    let mut accepted: Vec<(Ident, Expr)> = Vec::new();
    for (key, value) in all {
        let name = key.to_string();
        if !known.contains(&name.as_str()) {
            let list = known.iter().map(|k| format!("`{k}`")).collect::<Vec<_>>().join(", ");
            let hint = match nearest(&name, known) {
                Some(k) => format!("; did you mean `{k}`?"),
                None => String::new(),
            };
            errors
                .error(key.span(), format!("unknown key `{name}` (expected one of {list}){hint}"));
        } else if let Some((first, _)) = accepted.iter().find(|(k, _)| *k == key) {
            let mut e = syn::Error::new(key.span(), format!("duplicate key `{name}`"));
            e.combine(syn::Error::new(first.span(), format!("the first `{name}` is here")));
            errors.push(e);
        } else {
            accepted.push((key, value));
        }
    }
    accepted
}

/// A pair `[x, y]` of numbers or `self.` expressions, or one `self.` expression of type
/// `[f64; 2]`; reports anything else.
fn pair(
    value: &Expr,
    key: &str,
    errors: &mut Errors,
    rt: &mut RuntimeTokens,
) -> Option<[Value; 2]> {
    match value {
        Expr::Array(arr) if arr.elems.len() == 2 => {
            let x = number(&arr.elems[0], key, errors, rt);
            let y = number(&arr.elems[1], key, errors, rt);
            x.zip(y).map(|(x, y)| [x, y])
        }
        e if is_self_expr(e) => {
            // `self.b[i]` indexed again needs no parentheses (it is a postfix chain), and then
            // reads exactly like `self.b[i][0]` written out, so both share one symbol.
            let [x, y] = [0usize, 1].map(|i| {
                let i = proc_macro2::Literal::usize_unsuffixed(i);
                let tokens = quote::quote!(#e[#i]);
                let text = tokens.to_string();
                rt.insert(text.clone(), tokens);
                Value::Runtime(text)
            });
            Some([x, y])
        }
        _ => {
            errors.error(
                value.span(),
                format!(
                    "`{key}` expects a pair `[x, y]` of numbers (mm) or a `self.` expression of \
                     type `[f64; 2]`"
                ),
            );
            None
        }
    }
}

/// A number (`200`, `200.0`, `-3.5`) or a `self.` expression; reports anything else.
fn number(e: &Expr, key: &str, errors: &mut Errors, rt: &mut RuntimeTokens) -> Option<Value> {
    let literal = |lit: &Lit| -> Option<f64> {
        match lit {
            Lit::Float(f) => f.base10_parse::<f64>().ok(),
            Lit::Int(i) => i.base10_digits().parse::<f64>().ok(),
            _ => None,
        }
    };
    let value = match e {
        Expr::Lit(ExprLit { lit, .. }) => literal(lit).map(Value::Literal),
        Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => match &*u.expr {
            Expr::Lit(ExprLit { lit, .. }) => literal(lit).map(|v| Value::Literal(-v)),
            _ => None,
        },
        e if is_self_expr(e) => {
            let text = e.to_token_stream().to_string();
            rt.insert(text.clone(), e.to_token_stream());
            Some(Value::Runtime(text))
        }
        _ => None,
    };
    if value.is_none() {
        errors.error(
            e.span(),
            format!("`{key}` expects a number (mm) or a `self.` expression of type `f64`"),
        );
    }
    value
}

/// Whether the expression reads from `self`: `self.a`, `self.a[0]`, `self.len()`, `(self.a)`.
fn is_self_expr(e: &Expr) -> bool {
    match e {
        Expr::Path(p) => p.qself.is_none() && p.path.is_ident("self"),
        Expr::Field(f) => is_self_expr(&f.base),
        Expr::Index(i) => is_self_expr(&i.expr),
        Expr::MethodCall(m) => is_self_expr(&m.receiver),
        Expr::Paren(p) => is_self_expr(&p.expr),
        _ => false,
    }
}

/// The value of a string literal.
fn string(e: &Expr) -> Option<String> {
    match e {
        Expr::Lit(ExprLit { lit: Lit::Str(s), .. }) => Some(s.value()),
        _ => None,
    }
}

/// The known key closest to `name` by edit distance, if it is close enough to be a typo.
fn nearest<'a>(name: &str, known: &[&'a str]) -> Option<&'a str> {
    known
        .iter()
        .map(|k| (edit_distance(name, k), *k))
        .filter(|(d, k)| *d <= 2.max(k.len() / 3))
        .min()
        .map(|(_, k)| k)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// The span of a whole attribute, `[chain(..)]` (the bracket group; on stable a span cannot join
/// the leading `#` with it).
fn attr_span(attr: &Attribute) -> Span {
    attr.bracket_token.span.join()
}
