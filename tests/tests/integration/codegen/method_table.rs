//! The generator's method tables, the impls they emit, the stub emitted beside errors and the
//! runtime traits agree: the same methods, with the same signatures once paths are shortened,
//! argument names dropped and `N`, `M` (and `P`) replaced by the robot's sizes.

use std::collections::BTreeMap;

use kinegen_codegen::derive;
use kinegen_codegen::internals::generate::{METHODS, PARAMETER_METHODS};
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

/// The sizes `N`, `M` and `P` of one robot.
type Sizes = (usize, usize, usize);

/// `name → signature` of every method, normalized, with `N`, `M`, `P` replaced by the sizes.
fn signatures<'a>(
    sigs: impl Iterator<Item = &'a syn::Signature>,
    sizes: Sizes,
) -> BTreeMap<String, String> {
    sigs.map(|sig| {
        let mut sig = sig.clone();
        Normalize.visit_signature_mut(&mut sig);
        // rustfmt leaves a trailing comma after the last argument of a long signature.
        sig.inputs.pop_punct();
        let tokens = substitute(quote::ToTokens::to_token_stream(&sig), sizes);
        (sig.ident.to_string(), tokens.to_string())
    })
    .collect()
}

/// The tokens with every identifier `N`, `M` and `P` replaced by its size.
fn substitute(tokens: TokenStream, sizes @ (n, m, p): Sizes) -> TokenStream {
    tokens
        .into_iter()
        .map(|tt| match tt {
            TokenTree::Ident(i) if i == "N" => Literal::usize_unsuffixed(n).into(),
            TokenTree::Ident(i) if i == "M" => Literal::usize_unsuffixed(m).into(),
            TokenTree::Ident(i) if i == "P" => Literal::usize_unsuffixed(p).into(),
            TokenTree::Group(g) => Group::new(g.delimiter(), substitute(g.stream(), sizes)).into(),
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
    (signatures(required, (n, m, 0)), signatures(lanes, (n, m, 0)))
}

/// The methods of the `trait_` impl in a derive's output.
fn impl_methods(src: &str, trait_: &str, sizes: Sizes) -> BTreeMap<String, String> {
    let input: syn::DeriveInput = syn::parse_str(src).expect("fixture");
    let out = derive::expand(quote::ToTokens::into_token_stream(input));
    let file: syn::File = syn::parse2(out).expect("the expansion parses");
    let mut impls = kinegen_tests::expansion::impls(&file);
    impls.retain(|i| {
        i.trait_.as_ref().is_some_and(|t| t.0.segments.last().is_some_and(|s| s.ident == trait_))
    });
    let [imp] = impls[..] else { panic!("one {trait_} impl, found {}", impls.len()) };
    let fns = imp.items.iter().filter_map(|i| match i {
        syn::ImplItem::Fn(f) => Some(&f.sig),
        _ => None,
    });
    signatures(fns, sizes)
}

fn check(n: usize, m: usize, good: &str, bad: &str) {
    let (want, lanes) = trait_methods(n, m);
    let emitted = impl_methods(good, "ParallelRobot", (n, m, 0));
    let stub = impl_methods(bad, "ParallelRobot", (n, m, 0));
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

/// The methods of the run-time robot crate's `parallel_robot_methods!` (written from the table by
/// its build script), as an `impl` block with `$call` read as `call` and `$crate::__rt::`
/// dropped: the signatures, and each body `call!(self, name, shape, arguments…)`.
fn macro_methods() -> Vec<syn::ImplItemFn> {
    let text = kinegen_interp::__PARALLEL_ROBOT_METHODS;
    let start = text.find("($call:ident) => {").expect("the macro's arm");
    let body = &text[start + "($call:ident) => {".len()..];
    let end = body.rfind("    };\n}").expect("the arm's end");
    let body = body[..end].replace("$crate::__rt::", "").replace("$call", "call");
    let block: syn::ItemImpl =
        syn::parse_str(&format!("impl X {{ {body} }}")).expect("the methods parse");
    block
        .items
        .into_iter()
        .map(|i| match i {
            syn::ImplItem::Fn(f) => f,
            other => panic!("not a method: {}", quote::ToTokens::to_token_stream(&other)),
        })
        .collect()
}

/// The macro lists the table's methods in its order, with the trait's signatures (every
/// required method but `chains`), and each body calls `call!` with the method's own name and its
/// arguments in order.
#[test]
fn the_run_time_robots_methods_are_the_tables_and_the_traits() {
    for (n, m) in [(3, 2), (4, 3)] {
        let methods = macro_methods();
        let names: Vec<String> = methods.iter().map(|f| f.sig.ident.to_string()).collect();
        assert_eq!(names, METHODS.iter().map(|m| m.name).collect::<Vec<_>>());
        let (mut want, _) = trait_methods(n, m);
        want.remove("chains");
        let listed = signatures(methods.iter().map(|f| &f.sig), (n, m, 0));
        assert_eq!(listed, want, "the macro's signatures differ from the trait's");
        for (f, method) in methods.iter().zip(METHODS) {
            let body = quote::ToTokens::to_token_stream(&f.block).to_string();
            let args: Vec<&str> = method.args.params().iter().map(|(a, _)| *a).collect();
            let head = format!("{{ call ! (self , {} ,", method.name);
            let tail = format!(", {}) }}", args.join(" , "));
            assert!(body.starts_with(&head) && body.ends_with(&tail), "{}: {body}", method.name);
        }
    }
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

/// `Parameterized`'s methods, all required, for the sizes `sizes`.
fn parameterized_trait(sizes: Sizes) -> BTreeMap<String, String> {
    let file = syn::parse_file(include_str!("../../../../runtime/src/parameters.rs"))
        .expect("parameters.rs");
    let trait_ = file
        .items
        .iter()
        .find_map(|i| match i {
            syn::Item::Trait(t) if t.ident == "Parameterized" => Some(t),
            _ => None,
        })
        .expect("the trait is in parameters.rs");
    let fns = trait_.items.iter().filter_map(|i| match i {
        syn::TraitItem::Fn(f) => Some(&f.sig),
        _ => None,
    });
    signatures(fns, sizes)
}

#[test]
fn parameter_table_impl_and_trait_agree() {
    // Param3: twelve runtime geometric values; R1 of the pose task has none.
    for (fixture, sizes) in [
        (include_str!("../../../fixtures/param3.rs"), (3, 2, 12)),
        (include_str!("../../../fixtures/r1.rs"), (3, 3, 0)),
    ] {
        let want = parameterized_trait(sizes);
        assert_eq!(impl_methods(fixture, "Parameterized", sizes), want);
        // The table is the trait's list less the three accessors (not generated programs).
        let mut table: Vec<&str> = PARAMETER_METHODS.iter().map(|m| m.name).collect();
        table.sort();
        let mut in_trait: Vec<&str> = want.keys().map(String::as_str).collect();
        in_trait.retain(|name| !["parameters", "set_parameters", "parameter_names"].contains(name));
        assert_eq!(table, in_trait);
    }
}
