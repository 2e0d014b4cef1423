//! The `impl Parameterized<N, M, P>` block: the robot's geometric runtime values as parameters,
//! and the generated derivatives of `θ` and `J` with respect to them (docs/model.md §13).

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use super::{emit_function, function, Context, GeneratedFunction, PARAMETER_METHODS};
use crate::expr::ExprId;
use crate::kinematics::Kinematics;
use crate::model::{Parameterized, ValidRobot};

/// The impl for `robot`, or `None` when it is not wanted (`parameterized = "no"`) or a geometric
/// runtime value cannot be assigned to (the front end has already refused that under
/// `"required"`).
pub(super) fn parameterized_impl(
    robot: &ValidRobot,
    k: &Kinematics,
    ctx: &Context,
    sources: &[(ExprId, TokenStream)],
) -> Option<TokenStream> {
    if !wanted(robot, k) {
        return None;
    }
    let geometry = &k.params[..k.geometry_params];
    let (rt, nl, ml) = (&ctx.rt, &ctx.n, &ctx.m);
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
        // The table's methods, emitted as the `ParallelRobot` ones are (none is batched).
        let ctx = ctx.with_parameters(p);
        let methods = PARAMETER_METHODS.iter().map(|method| {
            emit_function(&ctx, k, &function(k, method), sources, &quote!(#[inline])).0
        });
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
            #(#methods)*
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

/// The generated functions of `robot`'s `Parameterized` impl ([`PARAMETER_METHODS`]: `∂θ/∂p`
/// and `∂J/∂p`), or `None` when it has none or has no parameters.
pub fn parameter_functions(robot: &ValidRobot) -> Option<Vec<GeneratedFunction>> {
    let k = Kinematics::build(robot);
    if !wanted(robot, &k) || k.geometry_params == 0 {
        return None;
    }
    Some(PARAMETER_METHODS.iter().map(|method| function(&k, method)).collect())
}

/// Whether `robot` gets the impl: not refused, and every geometric runtime value assignable.
fn wanted(robot: &ValidRobot, k: &Kinematics) -> bool {
    robot.parameterized != Parameterized::No
        && k.params[..k.geometry_params].iter().all(|(_, e)| e.is_place())
}
