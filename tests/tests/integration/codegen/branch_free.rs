//! Every generated function body is straight-line code (docs/model.md §4): no `if`, `match`, `loop`,
//! `while`, `for`, `?` or `return`, which is what lets the same body run on SIMD lanes.
//!
//! The walk is over the parsed expansion (syn), so it sees exactly what the compiler sees. It
//! also rejects the constructs that hide or imply control flow: `break`/`continue`, `let .. else`,
//! the short-circuit operators `&&` and `||`, closures, nested items and macro invocations (whose
//! bodies the walk cannot see, and `panic!` would be one).

use syn::visit::{self, Visit};

const REFERENCE: &str = include_str!("../../../fixtures/reference.rs");
const PARAM3: &str = include_str!("../../../fixtures/param3.rs");
const MIXED: &str = include_str!("../../../fixtures/mixed.rs");

/// Records every control-flow construct met, as `"<fn>: <construct>"`.
#[derive(Default)]
struct Branches {
    function: String,
    found: Vec<String>,
}

impl Branches {
    fn flag(&mut self, what: &str) {
        self.found.push(format!("{}: {what}", self.function));
    }
}

impl<'ast> Visit<'ast> for Branches {
    fn visit_impl_item_fn(&mut self, f: &'ast syn::ImplItemFn) {
        self.function = f.sig.ident.to_string();
        visit::visit_impl_item_fn(self, f);
    }
    fn visit_expr_if(&mut self, e: &'ast syn::ExprIf) {
        self.flag("if");
        visit::visit_expr_if(self, e);
    }
    fn visit_expr_match(&mut self, e: &'ast syn::ExprMatch) {
        self.flag("match");
        visit::visit_expr_match(self, e);
    }
    fn visit_expr_loop(&mut self, e: &'ast syn::ExprLoop) {
        self.flag("loop");
        visit::visit_expr_loop(self, e);
    }
    fn visit_expr_while(&mut self, e: &'ast syn::ExprWhile) {
        self.flag("while");
        visit::visit_expr_while(self, e);
    }
    fn visit_expr_for_loop(&mut self, e: &'ast syn::ExprForLoop) {
        self.flag("for");
        visit::visit_expr_for_loop(self, e);
    }
    fn visit_expr_try(&mut self, e: &'ast syn::ExprTry) {
        self.flag("?");
        visit::visit_expr_try(self, e);
    }
    fn visit_expr_return(&mut self, e: &'ast syn::ExprReturn) {
        self.flag("return");
        visit::visit_expr_return(self, e);
    }
    fn visit_expr_break(&mut self, e: &'ast syn::ExprBreak) {
        self.flag("break");
        visit::visit_expr_break(self, e);
    }
    fn visit_expr_continue(&mut self, e: &'ast syn::ExprContinue) {
        self.flag("continue");
        visit::visit_expr_continue(self, e);
    }
    fn visit_local(&mut self, l: &'ast syn::Local) {
        if l.init.as_ref().is_some_and(|i| i.diverge.is_some()) {
            self.flag("let-else");
        }
        visit::visit_local(self, l);
    }
    fn visit_bin_op(&mut self, op: &'ast syn::BinOp) {
        if matches!(op, syn::BinOp::And(_) | syn::BinOp::Or(_)) {
            self.flag("short-circuit operator");
        }
        visit::visit_bin_op(self, op);
    }
    fn visit_expr_closure(&mut self, e: &'ast syn::ExprClosure) {
        self.flag("closure");
        visit::visit_expr_closure(self, e);
    }
    fn visit_macro(&mut self, m: &'ast syn::Macro) {
        self.flag("macro");
        visit::visit_macro(self, m);
    }
    fn visit_item(&mut self, i: &'ast syn::Item) {
        // The `use .. as __k;` alias is the one item a generated body holds.
        if !matches!(i, syn::Item::Use(_)) {
            self.flag("nested item");
        }
        visit::visit_item(self, i);
    }
}

/// The constructs found in every function of every `impl` in `file` (at top level or in
/// the derive's `const _` block), and the number of functions walked.
fn branches(file: &syn::File) -> (Vec<String>, usize) {
    let mut v = Branches::default();
    let mut functions = 0;
    for imp in kinegen_tests::expansion::impls(file) {
        for item in &imp.items {
            if let syn::ImplItem::Fn(f) = item {
                functions += 1;
                v.visit_impl_item_fn(f);
            }
        }
    }
    (v.found, functions)
}

fn expansion(src: &str) -> syn::File {
    let input: syn::DeriveInput = syn::parse_str(src).expect("fixture parses");
    let tokens = kinegen_codegen::derive::expand(quote::ToTokens::into_token_stream(input));
    syn::parse2(tokens).expect("expansion parses as a file")
}

/// The functions every expansion must contain (docs/model.md §8), so the walk cannot pass on an empty or
/// stubbed-out impl.
const REQUIRED: &[&str] = &[
    "chains",
    "inverse_kinematics",
    "passive_joints",
    "distal_directions",
    "moment_arms",
    "deviation_angles",
    "link_angles",
    "jacobian",
    "hessian",
    "jacobian_and_hessian",
    "forward_step",
];

fn assert_branch_free(name: &str, src: &str) {
    let file = expansion(src);
    let (found, functions) = branches(&file);
    assert!(found.is_empty(), "{name}: generated code branches: {found:#?}");
    let names: Vec<String> = kinegen_tests::expansion::impls(&file)
        .into_iter()
        .flat_map(|imp| &imp.items)
        .filter_map(|i| match i {
            syn::ImplItem::Fn(f) => Some(f.sig.ident.to_string()),
            _ => None,
        })
        .collect();
    assert_eq!(names.len(), functions);
    for required in REQUIRED {
        assert!(names.iter().any(|n| n == required), "{name}: no `{required}` in {names:?}");
    }
}

#[test]
fn reference_is_branch_free() {
    assert_branch_free("R0", REFERENCE);
}

#[test]
fn runtime_parameter_robot_is_branch_free() {
    assert_branch_free("Param3", PARAM3);
}

#[test]
fn mixed_robot_is_branch_free() {
    assert_branch_free("Mixed", MIXED);
}

/// The walk flags each construct in a hand-written body, so the tests above can fail.
#[test]
fn the_walk_flags_branches() {
    let cases: &[(&str, syn::File)] = &[
        (
            "if",
            syn::parse_quote!(impl R { fn f(&self) -> f64 { let t = 1.0; if t > 0.0 { t } else { -t } } }),
        ),
        ("match", syn::parse_quote!(impl R { fn f(&self) -> f64 { match 1 { _ => 0.0 } } })),
        ("loop", syn::parse_quote!(impl R { fn f(&self) { loop {} } })),
        ("while", syn::parse_quote!(impl R { fn f(&self) { while true {} } })),
        ("for", syn::parse_quote!(impl R { fn f(&self) { for _ in 0..1 {} } })),
        (
            "?",
            syn::parse_quote!(impl R { fn f(&self) -> Option<f64> { let t = Some(1.0)?; Some(t) } }),
        ),
        ("return", syn::parse_quote!(impl R { fn f(&self) -> f64 { let t = 1.0; return t; } })),
        (
            "let-else",
            syn::parse_quote!(impl R { fn f(&self) { let Some(_t) = None::<f64> else { panic() }; } }),
        ),
        (
            "short-circuit operator",
            syn::parse_quote!(impl R { fn f(&self) -> bool { a() && b() } }),
        ),
        ("macro", syn::parse_quote!(impl R { fn f(&self) { unreachable!() } })),
        ("closure", syn::parse_quote!(impl R { fn f(&self) -> f64 { (|| 1.0)() } })),
    ];
    for (construct, file) in cases {
        let (found, functions) = branches(file);
        assert_eq!(functions, 1);
        assert!(
            found.iter().any(|f| f == &format!("f: {construct}")),
            "`{construct}` not flagged: {found:?}"
        );
    }
    // A straight-line body of the generated kind passes.
    let clean: syn::File = syn::parse_quote! {
        impl R {
            fn f<T: Real>(&self, x: &SVector<T, 2>) -> T {
                use ::kinegen::__private as __k;
                let __x: T = x[0usize];
                let __t0: T = __k::sqrt(__x * __x + __k::c::<T>(1.0));
                -__t0 / __k::atan2(__t0, __x)
            }
        }
    };
    assert_eq!(branches(&clean), (vec![], 1));
}
