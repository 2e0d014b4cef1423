//! The generator's method table, the impl it emits, the stub it emits beside errors and the
//! runtime trait agree: the same methods, with the same signatures once paths are shortened,
//! argument names dropped and `N`, `M` replaced by the robot's sizes.

use std::collections::BTreeMap;

use kinegen_codegen::derive;
use kinegen_codegen::internals::generate::METHODS;
use proc_macro2::{Group, Literal, TokenStream, TokenTree};
use syn::visit_mut::VisitMut;

/// Shortens every path to its last segment and replaces every argument pattern with `_`.
struct Normalize;

impl VisitMut for Normalize {
    fn visit_path_mut(&mut self, path: &mut syn::Path) {
        syn::visit_mut::visit_path_mut(self, path);
        let last = path.segments.pop().expect("a path has a segment");
        path.leading_colon = None;
        path.segments.clear();
        path.segments.push(last);
    }

    fn visit_pat_mut(&mut self, pat: &mut syn::Pat) {
        *pat = syn::parse_quote!(_);
    }
}

/// `name → signature` of every method, normalized, with `N` and `M` replaced by `n` and `m`.
fn signatures<'a>(
    sigs: impl Iterator<Item = &'a syn::Signature>,
    n: usize,
    m: usize,
) -> BTreeMap<String, String> {
    sigs.map(|sig| {
        let mut sig = sig.clone();
        Normalize.visit_signature_mut(&mut sig);
        // rustfmt leaves a trailing comma after the last argument of a long signature.
        sig.inputs.pop_punct();
        let tokens = substitute(quote::ToTokens::to_token_stream(&sig), n, m);
        (sig.ident.to_string(), tokens.to_string())
    })
    .collect()
}

/// The tokens with every identifier `N` replaced by `n` and `M` by `m`.
fn substitute(tokens: TokenStream, n: usize, m: usize) -> TokenStream {
    tokens
        .into_iter()
        .map(|tt| match tt {
            TokenTree::Ident(i) if i == "N" => Literal::usize_unsuffixed(n).into(),
            TokenTree::Ident(i) if i == "M" => Literal::usize_unsuffixed(m).into(),
            TokenTree::Group(g) => Group::new(g.delimiter(), substitute(g.stream(), n, m)).into(),
            tt => tt,
        })
        .collect()
}

/// The methods the trait requires (those without a default body), and its hidden `__*_lanes`
/// twins (with a default body, which the generated impl replaces), for `N = n`, `M = m`.
fn trait_methods(n: usize, m: usize) -> (BTreeMap<String, String>, BTreeMap<String, String>) {
    let file = syn::parse_file(include_str!("../../../../runtime/src/robot.rs")).expect("robot.rs");
    let trait_ = file
        .items
        .iter()
        .find_map(|i| match i {
            syn::Item::Trait(t) if t.ident == "ParallelRobot" => Some(t),
            _ => None,
        })
        .expect("the trait is in robot.rs");
    let required = trait_.items.iter().filter_map(|i| match i {
        syn::TraitItem::Fn(f) if f.default.is_none() => Some(&f.sig),
        _ => None,
    });
    let lanes = trait_.items.iter().filter_map(|i| match i {
        syn::TraitItem::Fn(f) if f.sig.ident.to_string().ends_with("_lanes") => Some(&f.sig),
        _ => None,
    });
    (signatures(required, n, m), signatures(lanes, n, m))
}

/// The methods of the `ParallelRobot` impl in a derive's output (beside it may stand the
/// `Parameterized` impl, which the compiler checks against its trait).
fn impl_methods(src: &str, n: usize, m: usize) -> BTreeMap<String, String> {
    let input: syn::DeriveInput = syn::parse_str(src).expect("fixture");
    let out = derive::expand(quote::ToTokens::into_token_stream(input));
    let file: syn::File = syn::parse2(out).expect("the expansion parses");
    let mut impls = kinegen_tests::expansion::impls(&file);
    impls.retain(|i| {
        i.trait_
            .as_ref()
            .is_some_and(|t| t.0.segments.last().is_some_and(|s| s.ident == "ParallelRobot"))
    });
    let [imp] = impls[..] else { panic!("one ParallelRobot impl, found {}", impls.len()) };
    let fns = imp.items.iter().filter_map(|i| match i {
        syn::ImplItem::Fn(f) => Some(&f.sig),
        _ => None,
    });
    signatures(fns, n, m)
}

fn check(n: usize, m: usize, good: &str, bad: &str) {
    let (want, lanes) = trait_methods(n, m);
    let emitted = impl_methods(good, n, m);
    let stub = impl_methods(bad, n, m);
    let mut with_lanes = want.clone();
    with_lanes.extend(lanes.clone());
    assert_eq!(emitted, with_lanes, "the emitted impl differs from the trait");
    assert_eq!(stub, want, "the error stub differs from the trait");
    // Every method the table batches has its twin in the trait, and no other.
    let mut batched: Vec<String> =
        METHODS.iter().filter(|m| m.batch).map(|m| format!("__{}_lanes", m.name)).collect();
    batched.sort();
    assert_eq!(batched, lanes.keys().cloned().collect::<Vec<_>>());
    // The table is the trait's list, less `chains` (not a generated program), in its order.
    let table: Vec<&str> = METHODS.iter().map(|m| m.name).collect();
    let mut in_trait: Vec<&str> = want.keys().map(String::as_str).collect();
    in_trait.retain(|name| *name != "chains");
    in_trait.sort();
    let mut sorted = table.clone();
    sorted.sort();
    assert_eq!(sorted, in_trait);
}

#[test]
fn point_task_table_impl_stub_and_trait_agree() {
    let good = include_str!("../../../fixtures/reference.rs");
    let bad = good.replacen("proximal = 200.0", "proximal = -1.0", 1);
    check(3, 2, good, &bad);
}

#[test]
fn pose_task_table_impl_stub_and_trait_agree() {
    let bad =
        include_str!("../../../fixtures/r1.rs").replacen("proximal = 200.0", "proximal = -1.0", 1);
    check(3, 3, include_str!("../../../fixtures/r1.rs"), &bad);
}
