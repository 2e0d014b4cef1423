//! The `impl Parameterized<N, M, P>` block: the robot's geometric runtime values as parameters,
//! and the generated derivatives of `θ` and `J` with respect to them (docs/model.md §13).

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use super::{bindings, lowered, ops_doc, Context};
use crate::emit::emit_program;
use crate::kinematics::Kinematics;
use crate::model::{Parameterized, ValidRobot};

/// The impl for `robot`, or `None` when it is not wanted (`parameterized = "no"`) or a geometric
/// runtime value cannot be assigned to (the front end has already refused that under
/// `"required"`).
pub(super) fn parameterized_impl(
    robot: &ValidRobot,
    k: &mut Kinematics,
    ctx: &Context,
    sources: &[(crate::expr::ExprId, TokenStream)],
) -> Option<TokenStream> {
    if !wanted(robot, k) {
        return None;
    }
    let geometry = &k.params[..k.geometry_params];
    let (rt, nl, ml) = (&ctx.rt, &ctx.n, &ctx.m);
    let (n, m) = ctx.sizes;
    let (vector, matrix) = (ctx.vector(), ctx.matrix());
    let p = geometry.len();
    let pl = Literal::usize_unsuffixed(p);
    let places: Vec<TokenStream> = geometry.iter().map(|(_, e)| e.tokens().clone()).collect();
    let names: Vec<String> = geometry.iter().map(|(_, e)| e.name()).collect();
    // Read and written through the same helpers as the other bodies, so a field of the wrong type
    // gives the same error at the same place (rustc reports it once), not one per method.
    let reads = places.iter().map(|e| quote!(__rt::c::<f64>(#e)));
    let writes = places.iter().enumerate().map(|(i, e)| {
        let i = Literal::usize_unsuffixed(i);
        let span = e.clone().into_iter().next().map_or_else(proc_macro2::Span::call_site, |t| t.span());
        quote::quote_spanned!(span=> __rt::set(&mut #e, p[#i]);)
    });
    let name = &robot.name;

    let fns = if p == 0 {
        // Nothing to differentiate: empty matrices, and arguments the bodies do not read.
        quote! {
            fn parameters(&self) -> #vector<f64, 0> {
                #vector::<f64, 0>::zeros()
            }
            fn set_parameters(&mut self, _p: &#vector<f64, 0>) {}
            fn parameter_names() -> [&'static str; 0] {
                []
            }
            fn ik_parameter_jacobian<T: #rt::Real>(&self, _x: &#vector<T, #ml>) -> #matrix<T, #nl, 0> {
                #matrix::<T, #nl, 0>::zeros()
            }
            fn jacobian_parameter_derivative<T: #rt::Real>(
                &self,
                _x: &#vector<T, #ml>,
            ) -> [#matrix<T, #nl, #ml>; 0] {
                []
            }
        }
    } else {
        // ∂θ/∂p, N×P row-major.
        let [program, program2] = programs(k);
        let body = emit_program(&k.pool, &program);
        let (bind, statements) = (bindings(k, &program, sources), body.statements);
        let value = ctx.matrix_of(&body.outputs, n, p);
        let ops = ops_doc(&program);
        // ∂J/∂p_j, P slices of N×M.
        let body2 = emit_program(&k.pool, &program2);
        let (bind2, statements2) = (bindings(k, &program2, sources), body2.statements);
        let slices = body2.outputs.chunks(n * m).map(|s| ctx.matrix_of(s, n, m));
        let ops2 = ops_doc(&program2);
        quote! {
            fn parameters(&self) -> #vector<f64, #pl> {
                use #rt::__private as __rt;
                ::core::convert::From::from([#(#reads),*])
            }
            fn set_parameters(&mut self, p: &#vector<f64, #pl>) {
                use #rt::__private as __rt;
                #(#writes)*
            }
            fn parameter_names() -> [&'static str; #pl] {
                [#(#names),*]
            }
            #[doc = " ∂θ/∂p at fixed x (rad/mm)."]
            #[doc = ""]
            #[doc = #ops]
            #[inline]
            fn ik_parameter_jacobian<T: #rt::Real>(&self, x: &#vector<T, #ml>) -> #matrix<T, #nl, #pl> {
                #[allow(unused_imports)]
                use #rt::__private as __rt;
                #bind
                #statements
                #value
            }
            #[doc = " ∂J/∂p_j at fixed x, one slice per parameter."]
            #[doc = ""]
            #[doc = #ops2]
            #[inline]
            fn jacobian_parameter_derivative<T: #rt::Real>(
                &self,
                x: &#vector<T, #ml>,
            ) -> [#matrix<T, #nl, #ml>; #pl] {
                #[allow(unused_imports)]
                use #rt::__private as __rt;
                #bind2
                #statements2
                [#(#slices),*]
            }
        }
    };
    Some(quote! {
        #[automatically_derived]
        #[allow(clippy::all, clippy::pedantic, clippy::nursery)]
        impl #rt::Parameterized<#nl, #ml, #pl> for #name {
            #fns
        }
    })
}

/// The lowered programs of `robot`'s `ik_parameter_jacobian` and
/// `jacobian_parameter_derivative` (for operation counts), or `None` when it has no
/// `Parameterized` impl.
pub fn parameter_programs(robot: &ValidRobot) -> Option<[crate::lower::Program; 2]> {
    let mut k = Kinematics::build(robot);
    if !wanted(robot, &k) {
        return None;
    }
    Some(programs(&mut k))
}

/// Whether `robot` gets the impl: not refused, and every geometric runtime value assignable.
fn wanted(robot: &ValidRobot, k: &Kinematics) -> bool {
    robot.parameterized != Parameterized::No
        && k.params[..k.geometry_params].iter().all(|(_, e)| e.is_place())
}

/// The programs of `∂θ/∂p` (N×P row-major) and `∂J/∂p` (P slices of N×M).
fn programs(k: &mut Kinematics) -> [crate::lower::Program; 2] {
    let dtheta: Vec<_> = k.ik_parameter_jacobian.iter().flatten().copied().collect();
    let djac: Vec<_> = k.jacobian_parameter_derivative.iter().flatten().flatten().copied().collect();
    [lowered(k, &dtheta), lowered(k, &djac)]
}
