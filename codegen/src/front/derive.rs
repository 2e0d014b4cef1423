//! The derive's reader: `#[robot(..)]` and `#[chain(..)]` on a `syn::DeriveInput` become a
//! [`Raw`] description for the shared validation, and its problems become spanned
//! `syn::Error`s. The only module that touches `syn::DeriveInput`.

use proc_macro2::Span;
use syn::ext::IdentExt;
use syn::parse::ParseStream;
use syn::spanned::Spanned;
use syn::{Attribute, Expr, ExprLit, Ident, Lit, Token, UnOp};

use crate::front::{self, Entry, Front, Item, Problem, Raw, RawValue, Section};
use crate::model::ValidRobot;

/// `#[robot(..)]`.
const ROBOT: &str = "robot";
/// `#[chain(..)]`.
const CHAIN: &str = "chain";

/// Reads the declaration on `input` into a [`Raw`] description; what it cannot read (a derive
/// on an enum, a generic struct, an attribute that is not `key = value, ...`) is among its
/// problems.
pub fn read(input: &syn::DeriveInput) -> Raw<Span> {
    let mut problems = Vec::new();
    match &input.data {
        syn::Data::Struct(s) => {
            // The attributes belong on the struct; on a field they would silently do nothing.
            for field in &s.fields {
                for attr in &field.attrs {
                    if attr.path().is_ident(ROBOT) || attr.path().is_ident(CHAIN) {
                        problems.push(Problem::new(
                            attr_span(attr),
                            "`#[robot(..)]` and `#[chain(..)]` go on the struct, not on a field",
                        ));
                    }
                }
            }
        }
        syn::Data::Enum(e) => problems.push(Problem::new(
            e.enum_token.span,
            "`Robot` can only be derived for a struct, not an enum",
        )),
        syn::Data::Union(u) => problems.push(Problem::new(
            u.union_token.span,
            "`Robot` can only be derived for a struct, not a union",
        )),
    }
    if !input.generics.params.is_empty() {
        problems.push(Problem::new(
            input.generics.span(),
            "`Robot` does not support generic structs yet: declare a concrete type",
        ));
    }
    let mut robot = Vec::new();
    let mut first_robot: Option<Span> = None;
    let mut chains = Vec::new();
    for attr in &input.attrs {
        if attr.path().is_ident(ROBOT) {
            if let Some(first) = first_robot {
                let mut p = Problem::new(attr_span(attr), "duplicate `#[robot(..)]` attribute");
                p.notes.push((first, "the first `#[robot(..)]` is here".into()));
                problems.push(p);
                continue;
            }
            first_robot = Some(attr_span(attr));
            match entries(attr) {
                Ok(e) => robot = e,
                Err(e) => problems.extend(from_syn(e)),
            }
        } else if attr.path().is_ident(CHAIN) {
            let at = attr_span(attr);
            match entries(attr) {
                Ok(entries) => chains.push(Section { at, entries, unreadable: false }),
                Err(e) => {
                    problems.extend(from_syn(e));
                    chains.push(Section { at, entries: Vec::new(), unreadable: true });
                }
            }
        }
    }
    Raw {
        front: Front::Derive,
        at: input.ident.span(),
        name: Some(input.ident.clone()),
        robot,
        chains,
        problems,
    }
}

/// Reads and validates the robot declared on `input`.
///
/// # Errors
/// Every problem found, merged into one `syn::Error` (each part with its own span).
pub fn parse_robot(input: &syn::DeriveInput) -> Result<ValidRobot, syn::Error> {
    front::validate(read(input)).map_err(render)
}

/// Every problem as one `syn::Error`, notes as further errors at their own spans.
pub fn render(problems: Vec<Problem<Span>>) -> syn::Error {
    let mut all: Option<syn::Error> = None;
    for p in problems {
        let mut e = syn::Error::new(p.at, p.message);
        for (at, note) in p.notes {
            e.combine(syn::Error::new(at, note));
        }
        match &mut all {
            Some(a) => a.combine(e),
            None => all = Some(e),
        }
    }
    all.unwrap_or_else(|| syn::Error::new(Span::call_site(), "invalid robot declaration"))
}

fn from_syn(e: syn::Error) -> impl Iterator<Item = Problem<Span>> {
    e.into_iter().map(|e| Problem::new(e.span(), e.to_string()))
}

/// `key = expr, ...`.
fn entries(attr: &Attribute) -> syn::Result<Vec<Entry<Span>>> {
    attr.parse_args_with(|input: ParseStream| {
        let mut out = Vec::new();
        while !input.is_empty() {
            let key = input.call(Ident::parse_any)?;
            input.parse::<Token![=]>()?;
            let value: Expr = input.parse()?;
            out.push(Entry { key: key.unraw().to_string(), key_at: key.span(), value: item(&value) });
            if !input.is_empty() {
                input.parse::<Token![,]>()?;
            }
        }
        Ok(out)
    })
}

/// A value in the terms both front ends share. Invisible groups (what a `macro_rules!` fragment
/// such as `$e:expr` becomes) are looked through, so values passed through a macro read as if
/// written out.
fn item(e: &Expr) -> Item<Span> {
    let at = e.span();
    let value = match e {
        Expr::Group(g) => return item(&g.expr),
        Expr::Lit(ExprLit { lit, .. }) => match lit {
            Lit::Float(f) => f.base10_parse::<f64>().map_or(RawValue::Other("a float"), RawValue::Number),
            Lit::Int(i) => i.base10_digits().parse::<f64>().map_or(RawValue::Other("an integer"), RawValue::Number),
            Lit::Str(s) => RawValue::Text(s.value()),
            Lit::Bool(_) => RawValue::Other("a boolean"),
            _ => RawValue::Expr(Box::new(e.clone())),
        },
        Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => match item(&u.expr).value {
            RawValue::Number(v) => RawValue::Number(-v),
            _ => RawValue::Expr(Box::new(e.clone())),
        },
        Expr::Array(a) => RawValue::List(a.elems.iter().map(item).collect()),
        _ => RawValue::Expr(Box::new(e.clone())),
    };
    Item { value, at }
}

/// The span of a whole attribute, `[chain(..)]` (the bracket group; on stable a span cannot join
/// the leading `#` with it).
fn attr_span(attr: &Attribute) -> Span {
    attr.bracket_token.span.join()
}
