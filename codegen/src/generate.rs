//! Model to tokens: the `impl ParallelRobot<N, M>` for a [`Robot`], one lowered [`Program`] per
//! method, all from one expression graph so the programs share their construction.

use std::collections::HashMap;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use crate::emit::{emit_program, float_literal};
use crate::expr::ExprId;
use crate::kinematics::PointKinematics;
use crate::lower::{lower, OpCounts, Program};
use crate::model::{Elbow, Robot, Value};
use crate::share_reciprocals;

/// One generated method: its name and its program (for operation counts and tests).
#[derive(Clone, Debug)]
pub struct GeneratedFunction {
    /// The method name, e.g. `jacobian`.
    pub name: &'static str,
    /// The straight-line program of its body.
    pub program: Program,
}

impl GeneratedFunction {
    /// The operation counts of the body.
    pub fn counts(&self) -> OpCounts {
        self.program.counts()
    }
}

/// What a method returns, so the emitter can build the value from the program's outputs.
enum Shape {
    /// `SVector<T, N>` from one output per chain.
    Vector,
    /// `[SVector<T, 2>; N]` from two outputs per chain.
    Points,
    /// `SMatrix<T, N, M>` from `N·M` outputs, row-major.
    Matrix,
    /// `SMatrix<T, M, M>` from `M·M` outputs, row-major.
    Square,
    /// `[SVector<T, 3>; N]` from three outputs per chain.
    Lines,
    /// `[SMatrix<T, N, M>; M]`, slice-major then row-major.
    Slices,
    /// `(SMatrix<T, N, M>, [SMatrix<T, N, M>; M])`.
    MatrixAndSlices,
}

/// The arguments after `x`.
#[derive(Copy, Clone, PartialEq, Eq)]
enum Args {
    /// `(&self, x)`.
    Pose,
    /// `(&self, x, tau)`.
    Torques,
    /// `(&self, x, tau, k)`.
    TorquesAndStiffnesses,
}

struct Method {
    name: &'static str,
    shape: Shape,
    args: Args,
    outputs: Vec<ExprId>,
}

impl Method {
    fn new(name: &'static str, shape: Shape, outputs: Vec<ExprId>) -> Self {
        Method { name, shape, args: Args::Pose, outputs }
    }

    fn with(mut self, args: Args) -> Self {
        self.args = args;
        self
    }
}

fn methods(k: &PointKinematics) -> Vec<Method> {
    let per_chain = |f: &dyn Fn(&crate::kinematics::ChainExprs) -> Vec<ExprId>| {
        k.chains.iter().flat_map(f).collect::<Vec<_>>()
    };
    let jac = per_chain(&|c| c.jacobian_row.clone());
    let m = k.input.len();
    let hess: Vec<ExprId> =
        (0..m).flat_map(|s| k.chains.iter().flat_map(move |c| c.hessian[s].clone())).collect();
    let both = jac.iter().chain(&hess).copied().collect();
    let square = |m: &[Vec<ExprId>]| m.iter().flatten().copied().collect::<Vec<_>>();
    vec![
        Method::new("inverse_kinematics", Shape::Vector, per_chain(&|c| vec![c.theta])),
        Method::new("attachment_points", Shape::Points, per_chain(&|c| c.attachment.to_vec())),
        Method::new("passive_joints", Shape::Points, per_chain(&|c| c.passive.to_vec())),
        Method::new(
            "distal_directions",
            Shape::Points,
            per_chain(&|c| c.distal_direction.to_vec()),
        ),
        Method::new("moment_arms", Shape::Vector, per_chain(&|c| vec![c.moment_arm])),
        Method::new("deviation_angles", Shape::Vector, per_chain(&|c| vec![c.deviation])),
        Method::new("link_angles", Shape::Vector, per_chain(&|c| vec![c.link_angle])),
        Method::new("jacobian", Shape::Matrix, jac),
        Method::new("hessian", Shape::Slices, hess),
        Method::new("jacobian_and_hessian", Shape::MatrixAndSlices, both),
        Method::new("distal_lines", Shape::Lines, per_chain(&|c| c.line.to_vec())),
        Method::new("line_forces", Shape::Vector, per_chain(&|c| vec![c.line_force]))
            .with(Args::Torques),
        Method::new("stiffness", Shape::Square, square(&k.stiffness))
            .with(Args::TorquesAndStiffnesses),
        Method::new("screw_stiffness", Shape::Square, square(&k.screw_stiffness))
            .with(Args::TorquesAndStiffnesses),
    ]
}

/// Lowers every method of `robot` without emitting tokens: the operation counts and programs.
pub fn functions(robot: &Robot) -> Vec<GeneratedFunction> {
    let mut k = PointKinematics::build(robot);
    methods(&k)
        .into_iter()
        .map(|m| GeneratedFunction { name: m.name, program: lower_method(&mut k, &m) })
        .collect()
}

fn lower_method(k: &mut PointKinematics, m: &Method) -> Program {
    let outputs = share_reciprocals(&mut k.pool, &m.outputs);
    let named: Vec<(String, ExprId)> =
        outputs.iter().enumerate().map(|(i, id)| (format!("out{i}"), *id)).collect();
    lower(&k.pool, &named)
}

/// Generates the `impl ParallelRobot<N, M> for Name` block (and nothing else) for a valid robot.
///
/// # Errors
/// A message when a runtime expression or the runtime path of the model does not parse as Rust
/// (the attribute front end never produces such a model; a hand-built one can).
pub fn generate_impl(robot: &Robot) -> Result<TokenStream, String> {
    generate_impl_spanned(robot, &HashMap::new())
}

/// [`generate_impl`], reading each runtime expression from `runtime` (its original tokens, see
/// [`crate::attr::RuntimeTokens`]) where present, so rustc's errors about it point at the user's
/// code.
///
/// # Errors
/// As [`generate_impl`].
pub fn generate_impl_spanned(
    robot: &Robot,
    runtime: &HashMap<String, TokenStream>,
) -> Result<TokenStream, String> {
    let rt: syn::Path = syn::parse_str(&robot.runtime_path)
        .map_err(|e| format!("runtime path `{}`: {e}", robot.runtime_path))?;
    let name = Ident::new(&robot.name, Span::call_site());
    let (n, m) = (robot.chains.len(), robot.task.dimension());
    // Unsuffixed literals read better in the generated code than `3usize`.
    let (nl, ml) = (Literal::usize_unsuffixed(n), Literal::usize_unsuffixed(m));
    let mut k = PointKinematics::build(robot);
    let params = k
        .params
        .iter()
        .map(|(id, src)| Ok((*id, runtime_expr(src, runtime)?)))
        .collect::<Result<Vec<_>, String>>()?;

    // Where each symbol's value comes from: the arguments `x`, `tau`, `k`, or a runtime
    // parameter read from `self` (converted to `T` once per call).
    let mut sources: Vec<(ExprId, TokenStream)> = Vec::new();
    let args = [("x", &k.input), ("tau", &k.torques), ("k", &k.stiffnesses)];
    for (arg, symbols) in args {
        let arg = Ident::new(arg, Span::call_site());
        for (i, id) in symbols.iter().enumerate() {
            let i = Literal::usize_unsuffixed(i);
            sources.push((*id, quote!(#arg[#i])));
        }
    }
    sources.extend(params.iter().map(|(id, expr)| (*id, quote!(__k::c::<T>(#expr)))));

    let vector = quote!(#rt::nalgebra::SVector);
    let matrix = quote!(#rt::nalgebra::SMatrix);
    let mut fns = TokenStream::new();
    for method in methods(&k) {
        let program = lower_method(&mut k, &method);
        let body = emit_program(&k.pool, &program);
        let statements = body.statements;
        let out = &body.outputs;
        // Bind only the symbols this body reads, so no local is unused.
        let mut bindings = TokenStream::new();
        for (id, source) in &sources {
            let sym = k.pool.as_symbol(*id).expect("sources are symbols");
            if program.symbols.contains(&sym) {
                let local = format_ident!("{}", k.pool.symbol_name(sym));
                bindings.extend(quote!(let #local: T = #source;));
            }
        }
        let matrix_of = |vals: &[TokenStream], rows: usize| {
            // nalgebra's `From<[[T; R]; C]>` takes columns; outputs are row-major.
            let cols = (0..m).map(|c| {
                let col = (0..rows).map(|r| &vals[r * m + c]);
                quote!([#(#col),*])
            });
            let rows = Literal::usize_unsuffixed(rows);
            quote!(#matrix::<T, #rows, #ml>::from([#(#cols),*]))
        };
        let mat = |vals: &[TokenStream]| matrix_of(vals, n);
        let (ret, value) = match method.shape {
            Shape::Vector => {
                (quote!(#vector<T, #nl>), quote!(#vector::<T, #nl>::from([#(#out),*])))
            }
            Shape::Points => {
                let pts = out.chunks(2).map(|p| {
                    let (a, b) = (&p[0], &p[1]);
                    quote!(#vector::<T, 2>::new(#a, #b))
                });
                (quote!([#vector<T, 2>; #nl]), quote!([#(#pts),*]))
            }
            Shape::Matrix => (quote!(#matrix<T, #nl, #ml>), mat(out)),
            Shape::Square => (quote!(#matrix<T, #ml, #ml>), matrix_of(out, m)),
            Shape::Lines => {
                let lines = out.chunks(3).map(|l| {
                    let (a, b, c) = (&l[0], &l[1], &l[2]);
                    quote!(#vector::<T, 3>::new(#a, #b, #c))
                });
                (quote!([#vector<T, 3>; #nl]), quote!([#(#lines),*]))
            }
            Shape::Slices => {
                let slices = out.chunks(n * m).map(mat);
                (quote!([#matrix<T, #nl, #ml>; #ml]), quote!([#(#slices),*]))
            }
            Shape::MatrixAndSlices => {
                let (j, h) = out.split_at(n * m);
                let j = mat(j);
                let slices = h.chunks(n * m).map(mat);
                (
                    quote!((#matrix<T, #nl, #ml>, [#matrix<T, #nl, #ml>; #ml])),
                    quote!((#j, [#(#slices),*])),
                )
            }
        };
        let fname = Ident::new(method.name, Span::call_site());
        let extra = match method.args {
            Args::Pose => quote!(),
            Args::Torques => quote!(, tau: &#vector<T, #nl>),
            Args::TorquesAndStiffnesses => quote!(, tau: &#vector<T, #nl>, k: &#vector<T, #nl>),
        };
        fns.extend(quote! {
            #[inline]
            fn #fname<T: #rt::Real>(&self, x: &#vector<T, #ml> #extra) -> #ret {
                #[allow(unused_imports)]
                use #rt::__private as __k;
                #bindings
                #statements
                #value
            }
        });
    }

    let chains = robot.chains.iter().map(|c| {
        let v = |v: &Value| match v {
            Value::Literal(c) => float_literal(*c),
            Value::Runtime(src) => runtime_expr(src, runtime).expect("checked above"),
        };
        let (bx, by, a, b) = (v(&c.base[0]), v(&c.base[1]), v(&c.proximal), v(&c.distal));
        let elbow = match c.elbow {
            Elbow::Left => quote!(#rt::Elbow::Left),
            Elbow::Right => quote!(#rt::Elbow::Right),
        };
        let platform = match &c.platform {
            Some([cx, cy]) => {
                let (cx, cy) = (v(cx), v(cy));
                quote!(::core::option::Option::Some([#cx, #cy]))
            }
            None => quote!(::core::option::Option::None),
        };
        quote!(#rt::ChainGeometry {
            base: [#bx, #by],
            proximal: #a,
            distal: #b,
            elbow: #elbow,
            platform: #platform,
        })
    });

    Ok(quote! {
        #[automatically_derived]
        #[allow(clippy::all, clippy::pedantic, clippy::nursery)]
        impl #rt::ParallelRobot<#nl, #ml> for #name {
            fn chains(&self) -> [#rt::ChainGeometry; #nl] {
                [#(#chains),*]
            }
            #fns
        }
    })
}

/// The tokens of a runtime expression: the user's own (with spans) if known, else parsed from
/// its source text.
fn runtime_expr(src: &str, runtime: &HashMap<String, TokenStream>) -> Result<TokenStream, String> {
    match runtime.get(src) {
        Some(tokens) => Ok(tokens.clone()),
        None => syn::parse_str::<syn::Expr>(src)
            .map(|e| quote!(#e))
            .map_err(|e| format!("runtime value `{src}`: {e}")),
    }
}
