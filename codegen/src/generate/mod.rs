//! A [`ValidRobot`] to tokens: the `impl ParallelRobot<N, M>` with one lowered [`Program`] per
//! entry of the method table ([`METHODS`]), the `impl Parameterized<N, M, P>` from
//! [`PARAMETER_METHODS`], and the stub `impl` the derive emits beside its errors.
//!
//! Every method's program comes from its own arena: its output expressions are extracted from
//! the one graph [`Kinematics`] builds ([`ExprPool::extract`]) before they are rewritten
//! (`share`) and lowered, so the emitted code of a method depends only on its own expressions,
//! not on the other methods or on what their rewrites made.

mod methods;
mod parameters;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

pub use methods::Dim;
#[cfg(feature = "internals")]
pub use methods::Args;
pub use methods::{Method, Shape, METHODS, PARAMETER_METHODS};
#[cfg(feature = "internals")]
pub use parameters::{parameter_functions, parameter_model, ParameterModel};

use crate::emit::{emit_program, float_literal};
use crate::expr::{ExprId, ExprPool, SymId};
use crate::kinematics::Kinematics;
use crate::lower::{lower, OpCounts, Program};
use crate::model::{Elbow, ValidRobot, Value};
use crate::share::{decouple_square_roots, share_reciprocals, sink_signs};

/// One generated method: its table entry, its program (for operation counts, tests and the
/// run-time tapes) and which symbol is which argument.
pub struct GeneratedFunction {
    /// The method's entry in [`METHODS`] or [`PARAMETER_METHODS`].
    pub method: &'static Method,
    /// The straight-line program of its body.
    pub program: Program,
    /// The symbols of its arguments after `&self`, in argument order ([`Args::params`]), each
    /// vector entry by entry: `x` then `tau`, `k`; or `theta` then `x`; and so on. The program
    /// reads no other symbol except runtime values of the robot (read from `self`).
    pub inputs: Vec<SymId>,
}

impl GeneratedFunction {
    /// The operation counts of the body.
    pub fn counts(&self) -> OpCounts {
        self.program.counts()
    }
}

/// Lowers every method of `robot` without emitting tokens: the operation counts and programs.
pub fn functions(robot: &ValidRobot) -> Vec<GeneratedFunction> {
    let k = Kinematics::build(robot);
    METHODS.iter().map(|method| function(&k, method)).collect()
}

/// The program of `method` and its inputs.
pub(crate) fn function(k: &Kinematics, method: &'static Method) -> GeneratedFunction {
    GeneratedFunction { method, program: program(k, method), inputs: inputs(k, method) }
}

/// The program of `method`'s body, from the method's own arena.
pub(crate) fn program(k: &Kinematics, method: &Method) -> Program {
    lowered(&k.pool, &(method.outputs)(k), method.decouple)
}

/// The straight-line program computing `outputs` of `pool`: extracted into an arena of their
/// own, rewritten there (square-root decoupling where asked, reciprocal sharing, sign sinking)
/// and lowered.
fn lowered(pool: &ExprPool, outputs: &[ExprId], decouple: bool) -> Program {
    let (mut pool, mut outputs) = pool.extract(outputs);
    if decouple {
        outputs = decouple_square_roots(&mut pool, &outputs);
    }
    let outputs = share_reciprocals(&mut pool, &outputs);
    let outputs = sink_signs(&mut pool, &outputs);
    lower(&pool, &outputs)
}

/// Every argument name of [`Args::params`] with its symbols in `k`, entry by entry.
fn arguments(k: &Kinematics) -> [(&'static str, &[ExprId]); 6] {
    [
        ("x", &k.input),
        ("tau", &k.torques),
        ("k", &k.stiffnesses),
        ("theta", &k.angles),
        ("xd", &k.velocities),
        ("xdd", &k.accelerations),
    ]
}

/// The symbols of `method`'s arguments, in argument order.
fn inputs(k: &Kinematics, method: &Method) -> Vec<SymId> {
    let all = arguments(k);
    method
        .args
        .params()
        .iter()
        .flat_map(|(name, _)| {
            let (_, ids) =
                all.iter().find(|(arg, _)| arg == name).expect("every argument is known");
            ids.iter().map(|&id| k.pool.as_symbol(id).expect("arguments are symbols"))
        })
        .collect()
}

/// The operation counts of a body, as the last line of its doc comment.
fn ops_doc(program: &Program) -> String {
    let c = program.counts();
    format!(
        " Operations: {} add, {} mul, {} div, {} neg, {} sqrt, {} trans ({} in all).",
        c.add,
        c.mul,
        c.div,
        c.neg,
        c.sqrt,
        c.transcendental,
        c.total()
    )
}

/// `let` bindings of the symbols `program` reads, from `sources` (so no local is unused).
fn bindings(k: &Kinematics, program: &Program, sources: &[(ExprId, TokenStream)]) -> TokenStream {
    let mut bindings = TokenStream::new();
    for (id, source) in sources {
        let Some(sym) = k.pool.as_symbol(*id) else { continue };
        if program.symbols.contains(&sym) {
            let local = format_ident!("{}", k.pool.symbol_name(sym));
            bindings.extend(quote!(let #local: T = #source;));
        }
    }
    bindings
}

/// The sizes and paths every emitted signature uses.
#[derive(Clone)]
struct Context {
    rt: TokenStream,
    /// `N`, the chain count, as an unsuffixed literal (reads better than `3usize`).
    n: Literal,
    /// `M`, the task dimension.
    m: Literal,
    /// `(N, M)` as numbers.
    sizes: (usize, usize),
    /// `P`, the number of parameters (0 outside the `Parameterized` impl).
    p: Literal,
}

impl Context {
    fn new(rt: &TokenStream, chains: usize, dimension: usize) -> Self {
        Context {
            rt: rt.clone(),
            n: Literal::usize_unsuffixed(chains),
            m: Literal::usize_unsuffixed(dimension),
            sizes: (chains, dimension),
            p: Literal::usize_unsuffixed(0),
        }
    }

    /// The same context with `P = parameters`.
    fn with_parameters(&self, parameters: usize) -> Self {
        Context { p: Literal::usize_unsuffixed(parameters), ..self.clone() }
    }

    fn vector(&self) -> TokenStream {
        let rt = &self.rt;
        quote!(#rt::nalgebra::SVector)
    }

    fn matrix(&self) -> TokenStream {
        let rt = &self.rt;
        quote!(#rt::nalgebra::SMatrix)
    }

    /// `fn name<T: Real>(&self, x: .., ..) -> ..`; with `used == false` the arguments are
    /// named `_x`, `_tau`, `_k` (a stub body reads none of them).
    fn signature(&self, method: &Method, used: bool) -> TokenStream {
        let rt = &self.rt;
        let name = Ident::new(method.name, Span::call_site());
        self.signature_as(method, used, &name, &quote!(#rt::Real))
    }

    /// [`Context::signature`] under another name, with the scalar bound `T: #bound`.
    fn signature_as(
        &self,
        method: &Method,
        used: bool,
        name: &Ident,
        bound: &TokenStream,
    ) -> TokenStream {
        let (n, m, p) = (&self.n, &self.m, &self.p);
        let (vector, matrix) = (self.vector(), self.matrix());
        let args = method.args.params().iter().map(|&(name, dim)| {
            let name = if used { format_ident!("{name}") } else { format_ident!("_{name}") };
            let len = match dim {
                Dim::Chains => n,
                Dim::Task => m,
            };
            quote!(#name: &#vector<T, #len>)
        });
        let ret = match method.shape {
            Shape::Vector => quote!(#vector<T, #n>),
            Shape::Points => quote!([#vector<T, 2>; #n]),
            Shape::Matrix => quote!(#matrix<T, #n, #m>),
            Shape::Square => quote!(#matrix<T, #m, #m>),
            Shape::Lines => quote!([#vector<T, 3>; #n]),
            Shape::Slices => quote!([#matrix<T, #n, #m>; #m]),
            Shape::MatrixAndSlices => quote!((#matrix<T, #n, #m>, [#matrix<T, #n, #m>; #m])),
            Shape::Pose => quote!(#vector<T, #m>),
            Shape::Scalar => quote!(T),
            Shape::ByParameter => quote!(#matrix<T, #n, #p>),
            Shape::SlicesByParameter => quote!([#matrix<T, #n, #m>; #p]),
        };
        quote!(fn #name<T: #bound>(&self, #(#args),*) -> #ret)
    }

    /// The argument names of `method`, for a call that forwards them.
    fn forwarded(method: &Method) -> TokenStream {
        let names = method.args.params().iter().map(|(name, _)| format_ident!("{name}"));
        quote!(#(#names),*)
    }

    /// A `rows×cols` matrix from row-major `vals`, built with `From` by its full path.
    fn matrix_of(&self, vals: &[TokenStream], rows: usize, cols: usize) -> TokenStream {
        // nalgebra's `From<[[T; R]; C]>` takes columns.
        let columns = (0..cols).map(|c| {
            let col = (0..rows).map(|r| &vals[r * cols + c]);
            quote!([#(#col),*])
        });
        quote!(::core::convert::From::from([#(#columns),*]))
    }

    /// The return value of `method` built from the emitted outputs. Matrices and vectors are
    /// built with `From` by its full path (the target type comes from the signature), so the
    /// code also compiles under `#![no_implicit_prelude]`.
    fn value(&self, method: &Method, out: &[TokenStream]) -> TokenStream {
        let (n, m) = self.sizes;
        let vector = self.vector();
        let matrix_of = |vals: &[TokenStream], rows: usize| self.matrix_of(vals, rows, m);
        let points = |dim: usize| {
            let d = Literal::usize_unsuffixed(dim);
            let pts = out.chunks(dim).map(|p| quote!(#vector::<T, #d>::new(#(#p),*)));
            quote!([#(#pts),*])
        };
        match method.shape {
            Shape::Vector | Shape::Pose => quote!(::core::convert::From::from([#(#out),*])),
            Shape::Scalar => out[0].clone(),
            Shape::Points => points(2),
            Shape::Lines => points(3),
            Shape::Matrix => matrix_of(out, n),
            Shape::Square => matrix_of(out, m),
            Shape::Slices => {
                let slices = out.chunks(n * m).map(|s| matrix_of(s, n));
                quote!([#(#slices),*])
            }
            Shape::MatrixAndSlices => {
                let (j, h) = out.split_at(n * m);
                let j = matrix_of(j, n);
                let slices = h.chunks(n * m).map(|s| matrix_of(s, n));
                quote!((#j, [#(#slices),*]))
            }
            Shape::ByParameter => self.matrix_of(out, n, out.len() / n),
            Shape::SlicesByParameter => {
                let slices = out.chunks(n * m).map(|s| matrix_of(s, n));
                quote!([#(#slices),*])
            }
        }
    }
}

/// The `impl ParallelRobot<N, M> for Name` block (and nothing else) for `robot`.
pub fn generate_impl(robot: &ValidRobot) -> TokenStream {
    let ctx = Context::new(&quote!(__kinegen), robot.chains.len(), robot.task.dimension());
    let (rt, nl, ml) = (&ctx.rt, &ctx.n, &ctx.m);
    let name = &robot.name;
    let k = Kinematics::build(robot);

    // Where each symbol's value comes from: the arguments `x`, `tau`, `k`, or a runtime
    // parameter read from `self` (converted to `T` once per call).
    let mut sources: Vec<(ExprId, TokenStream)> = Vec::new();
    for (arg, symbols) in arguments(&k) {
        let arg = Ident::new(arg, Span::call_site());
        for (i, id) in symbols.iter().enumerate() {
            let i = Literal::usize_unsuffixed(i);
            sources.push((*id, quote!(#arg[#i])));
        }
    }
    for (id, expr) in &k.params {
        let expr = expr.tokens();
        sources.push((*id, quote!(__rt::c::<T>(#expr))));
    }

    let mut fns = TokenStream::new();
    let mut bodies = TokenStream::new();
    for method in METHODS {
        // `inline(always)`: a body inlined into its caller's loop is compiled with the caller's
        // target features, which is how `kinegen::batch` runs it on AVX2 lanes without
        // `RUSTFLAGS` (the inliner declines the larger bodies otherwise).
        let (method_fns, shared) =
            emit_function(&ctx, &k, &function(&k, method), &sources, &quote!(#[inline(always)]));
        fns.extend(method_fns);
        bodies.extend(shared);
    }

    let value = |v: &Value| match v {
        Value::Literal(c) => float_literal(*c),
        Value::Runtime(e) => e.tokens().clone(),
    };
    // A point written whole (`base = self.b[0]`) is reported whole, so rustc checks that it is
    // an `[f64; 2]` and points at it when it is not (an index past its end would panic instead).
    let point = |p: &[Value; 2]| match p {
        [Value::Runtime(x), Value::Runtime(y)] => match (x.whole(), y.whole()) {
            (Some((wx, 0)), Some((wy, 1))) if wx.to_string() == wy.to_string() => wx.clone(),
            _ => {
                let (x, y) = (value(&p[0]), value(&p[1]));
                quote!([#x, #y])
            }
        },
        _ => {
            let (x, y) = (value(&p[0]), value(&p[1]));
            quote!([#x, #y])
        }
    };
    let chains = robot.chains.iter().map(|c| {
        let (base, a, b) = (point(&c.base), value(&c.proximal), value(&c.distal));
        let elbow = match c.elbow {
            Elbow::Left => quote!(#rt::Elbow::Left),
            Elbow::Right => quote!(#rt::Elbow::Right),
        };
        let platform = match &c.platform {
            Some(p) => {
                let p = point(p);
                quote!(::core::option::Option::Some(#p))
            }
            None => quote!(::core::option::Option::None),
        };
        quote!(#rt::ChainGeometry {
            base: #base,
            proximal: #a,
            distal: #b,
            elbow: #elbow,
            platform: #platform,
        })
    });

    // Only a rated robot overrides the trait's `None`.
    let ratings = robot.chains.iter().map(|c| c.rating.as_ref()).collect::<Option<Vec<_>>>();
    let ratings = ratings.map(|r| {
        let r = r.into_iter().map(value);
        quote! {
            fn ratings(&self) -> ::core::option::Option<#rt::nalgebra::SVector<f64, #nl>> {
                ::core::option::Option::Some(#rt::nalgebra::SVector::<f64, #nl>::from([#(#r),*]))
            }
        }
    });
    let parameterized = parameters::parameterized_impl(robot, &k, &ctx, &sources);
    within_runtime(
        &robot.runtime_path,
        quote! {
            #[allow(clippy::all, clippy::pedantic, clippy::nursery)]
            impl #name {
                #bodies
            }
            #[automatically_derived]
            #[allow(clippy::all, clippy::pedantic, clippy::nursery)]
            impl #rt::ParallelRobot<#nl, #ml> for #name {
                fn chains(&self) -> [#rt::ChainGeometry; #nl] {
                    [#(#chains),*]
                }
                #ratings
                #fns
            }
            #parameterized
        },
    )
}

/// The emitted method of `f`: its doc comment (the table's line and the operation counts), its
/// signature and its body, as items of the trait impl; and, for a batched method, the body
/// shared by the scalar method and its `__{name}_lanes` twin, as an item of the inherent impl.
/// `inline` is the attribute every emitted body gets.
fn emit_function(
    ctx: &Context,
    k: &Kinematics,
    f: &GeneratedFunction,
    sources: &[(ExprId, TokenStream)],
    inline: &TokenStream,
) -> (TokenStream, TokenStream) {
    let (method, program) = (f.method, &f.program);
    let rt = &ctx.rt;
    let body = emit_program(&k.pool, program);
    let bindings = bindings(k, program, sources);
    let doc = format!(" {}", method.doc);
    let ops = ops_doc(program);
    let signature = ctx.signature(method, true);
    let statements = body.statements;
    let value = ctx.value(method, &body.outputs);
    let body = quote! {
        #[allow(unused_imports)]
        use #rt::__private as __rt;
        #bindings
        #statements
        #value
    };
    let documented = |signature: &TokenStream, body: &TokenStream| {
        quote! {
            #[doc = #doc]
            #[doc = ""]
            #[doc = #ops]
            #inline
            #signature {
                #body
            }
        }
    };
    if !method.batch {
        return (documented(&signature, &body), TokenStream::new());
    }
    // One body for the scalar method and for the batch's SIMD lanes: an inherent method generic
    // over `Arith`, which both trait methods call.
    let shared = format_ident!("__kinegen_{}", method.name);
    let lanes = format_ident!("__{}_lanes", method.name);
    let shared_signature = ctx.signature_as(method, true, &shared, &quote!(#rt::__private::Arith));
    let lanes_signature = ctx.signature_as(method, true, &lanes, &quote!(#rt::__private::Lanes));
    let args = Context::forwarded(method);
    let call = quote!(self.#shared(#args));
    let mut fns = documented(&signature, &call);
    fns.extend(quote! {
        #[inline(always)]
        #lanes_signature {
            #call
        }
    });
    (fns, documented(&shared_signature, &body))
}

/// `items` inside an anonymous `const` with the runtime imported once as `__kinegen`: the runtime
/// path is resolved in one place, so a wrong `crate = ..` path is one error, not one per use, and
/// the alias cannot clash with the user's names.
fn within_runtime(runtime_path: &TokenStream, items: TokenStream) -> TokenStream {
    quote! {
        const _: () = {
            use #runtime_path as __kinegen;
            #items
        };
    }
}

/// `impl ParallelRobot<N, M> for name` with unreachable bodies: what the derive emits beside its
/// errors so that uses of the type do not pile up follow-on errors.
pub fn stub_impl(
    name: &Ident,
    runtime_path: &TokenStream,
    chains: usize,
    dimension: usize,
) -> TokenStream {
    let ctx = Context::new(&quote!(__kinegen), chains, dimension);
    let (rt, nl, ml) = (&ctx.rt, &ctx.n, &ctx.m);
    let fns = METHODS.iter().map(|m| {
        let signature = ctx.signature(m, false);
        quote!(#signature { ::core::unreachable!() })
    });
    within_runtime(
        runtime_path,
        quote! {
            #[automatically_derived]
            impl #rt::ParallelRobot<#nl, #ml> for #name {
                fn chains(&self) -> [#rt::ChainGeometry; #nl] { ::core::unreachable!() }
                #(#fns)*
            }
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ParameterPolicy;

    /// The robots of `tests/fixtures`: literal and runtime values, both tasks, masses.
    fn fixtures() -> Vec<(&'static str, ValidRobot)> {
        ["reference", "param3", "mixed", "r1", "r2", "loaded_r0"]
            .into_iter()
            .map(|name| {
                let path = format!("{}/../tests/fixtures/{name}.rs", env!("CARGO_MANIFEST_DIR"));
                let src = std::fs::read_to_string(path).expect("a fixture");
                let input: syn::DeriveInput = syn::parse_str(&src).expect("a derive input");
                (name, crate::front::derive::parse_robot(&input).expect("a valid robot"))
            })
            .collect()
    }

    /// Every generated method (both tables), in table order.
    fn every_method() -> impl DoubleEndedIterator<Item = &'static Method> {
        METHODS.iter().chain(PARAMETER_METHODS)
    }

    /// The emitted body of `method` (the tokens as text) and its inputs' names.
    fn emitted(k: &Kinematics, method: &'static Method) -> (String, Vec<String>) {
        let f = function(k, method);
        let body = emit_program(&k.pool, &f.program);
        let outputs = body.outputs.iter().map(ToString::to_string).collect::<Vec<_>>();
        let text = format!("{} => {}", body.statements, outputs.join(", "));
        let inputs = f.inputs.iter().map(|&s| k.pool.symbol_name(s).to_string()).collect();
        (text, inputs)
    }

    /// What the rewrites of every method add to a shared pool (as they did when all methods
    /// were rewritten in one pool): afterwards the pool holds, with small ids, nodes that a
    /// method's own rewrites would otherwise make last.
    fn rewrite_every_method_in_place(k: &mut Kinematics) {
        for method in every_method() {
            let mut outputs = (method.outputs)(k);
            if method.decouple {
                outputs = decouple_square_roots(&mut k.pool, &outputs);
            }
            let outputs = share_reciprocals(&mut k.pool, &outputs);
            sink_signs(&mut k.pool, &outputs);
        }
    }

    #[test]
    fn a_method_program_does_not_depend_on_the_other_methods() {
        for (name, robot) in fixtures() {
            let k = Kinematics::build(&robot);
            let alone: Vec<_> = every_method().map(|m| emitted(&k, m)).collect();
            // In reverse table order, from one `Kinematics`.
            let reverse: Vec<_> = every_method().rev().map(|m| emitted(&k, m)).collect();
            // From a pool that every method's rewrites have already run in.
            let mut polluted = Kinematics::build(&robot);
            rewrite_every_method_in_place(&mut polluted);
            let after: Vec<_> = every_method().map(|m| emitted(&polluted, m)).collect();
            for (i, method) in every_method().enumerate() {
                let j = alone.len() - 1 - i;
                assert_eq!(alone[i], reverse[j], "{name}: {} in reverse order", method.name);
                assert_eq!(
                    alone[i], after[i],
                    "{name}: {} after the others' rewrites",
                    method.name
                );
            }
        }
    }

    #[test]
    fn unrelated_expressions_built_first_change_no_program() {
        for (name, robot) in fixtures() {
            let k = Kinematics::build(&robot);
            // Symbols, constants and operations the robot does not use, before everything.
            let mut pool = ExprPool::new();
            let [a, b] = ["__unrelated_a", "__unrelated_b"].map(|s| pool.symbol(s));
            let c = pool.constant(-7.25);
            let ab = pool.mul(a, b);
            let root = pool.sqrt(ab);
            let sum = pool.add(root, c);
            let r = pool.recip(sum);
            let _ = pool.atan2(r, a);
            let crowded = Kinematics::build_in(pool, &robot, ParameterPolicy::RuntimeValues);
            for method in every_method() {
                assert_eq!(
                    emitted(&k, method),
                    emitted(&crowded, method),
                    "{name}: {}",
                    method.name
                );
            }
        }
    }

    #[test]
    fn inputs_are_the_arguments_in_order() {
        let (_, robot) = fixtures().swap_remove(3);
        let k = Kinematics::build(&robot);
        let names = |m: &'static Method| emitted(&k, m).1.join(" ");
        let find = |name: &str| METHODS.iter().find(|m| m.name == name).expect("a method");
        assert_eq!(names(find("jacobian")), "__x __y __gamma");
        assert_eq!(names(find("stiffness")), "__x __y __gamma __tau0 __tau1 __tau2 __k0 __k1 __k2");
        assert_eq!(names(find("forward_step")), "__theta0 __theta1 __theta2 __x __y __gamma");
        assert_eq!(
            names(find("inverse_dynamics")),
            "__x __y __gamma __xd0 __xd1 __xd2 __xdd0 __xdd1 __xdd2"
        );
        for method in every_method() {
            let f = function(&k, method);
            let len: usize = method
                .args
                .params()
                .iter()
                .map(|(_, d)| match d {
                    Dim::Chains => robot.chains.len(),
                    Dim::Task => robot.task.dimension(),
                })
                .sum();
            assert_eq!(f.inputs.len(), len, "{}", method.name);
        }
    }
}
