//! `#[derive(Robot)]`: tokens in, tokens out. The proc-macro crate only converts between
//! `proc_macro` and `proc_macro2` and calls [`expand`].

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::attr;
use crate::generate::generate_impl_spanned;

/// Expands `#[derive(Robot)]` on `input` (the item the derive is on).
///
/// Never panics on user input. On errors it returns them as `compile_error!` invocations plus,
/// when the chain count is known, a stub `impl` so uses of the type do not pile up follow-on
/// errors.
pub fn expand(input: TokenStream) -> TokenStream {
    let input: syn::DeriveInput = match syn::parse2(input) {
        Ok(i) => i,
        Err(e) => return e.to_compile_error(),
    };
    match attr::parse_with_outline(&input) {
        (Ok((robot, runtime)), _) => match generate_impl_spanned(&robot, &runtime) {
            Ok(tokens) => tokens,
            Err(message) => syn::Error::new_spanned(&input.ident, message).to_compile_error(),
        },
        (Err(e), outline) => {
            let mut out = e.to_compile_error();
            out.extend(stub(&input, &outline));
            out
        }
    }
}

/// `impl ParallelRobot<N, M>` with unreachable bodies, shaped by the declaration's outline, for a
/// plain struct with at least two `#[chain]` attributes; nothing otherwise.
fn stub(input: &syn::DeriveInput, outline: &attr::Outline) -> TokenStream {
    let n = Literal::usize_unsuffixed(outline.chains);
    let m = Literal::usize_unsuffixed(outline.task.dimension());
    let plain = matches!(input.data, syn::Data::Struct(_)) && input.generics.params.is_empty();
    let Ok(rt) = syn::parse_str::<syn::Path>(&outline.runtime_path) else {
        return TokenStream::new();
    };
    if outline.chains < 2 || !plain {
        return TokenStream::new();
    }
    let name = &input.ident;
    let v = quote!(#rt::nalgebra::SVector);
    let mat = quote!(#rt::nalgebra::SMatrix);
    quote! {
        #[automatically_derived]
        impl #rt::ParallelRobot<#n, #m> for #name {
            fn chains(&self) -> [#rt::ChainGeometry; #n] { ::core::unreachable!() }
            fn inverse_kinematics<T: #rt::Real>(&self, _: &#v<T, #m>) -> #v<T, #n> { ::core::unreachable!() }
            fn attachment_points<T: #rt::Real>(&self, _: &#v<T, #m>) -> [#v<T, 2>; #n] { ::core::unreachable!() }
            fn passive_joints<T: #rt::Real>(&self, _: &#v<T, #m>) -> [#v<T, 2>; #n] { ::core::unreachable!() }
            fn distal_directions<T: #rt::Real>(&self, _: &#v<T, #m>) -> [#v<T, 2>; #n] { ::core::unreachable!() }
            fn moment_arms<T: #rt::Real>(&self, _: &#v<T, #m>) -> #v<T, #n> { ::core::unreachable!() }
            fn deviation_angles<T: #rt::Real>(&self, _: &#v<T, #m>) -> #v<T, #n> { ::core::unreachable!() }
            fn link_angles<T: #rt::Real>(&self, _: &#v<T, #m>) -> #v<T, #n> { ::core::unreachable!() }
            fn jacobian<T: #rt::Real>(&self, _: &#v<T, #m>) -> #mat<T, #n, #m> { ::core::unreachable!() }
            fn hessian<T: #rt::Real>(&self, _: &#v<T, #m>) -> [#mat<T, #n, #m>; #m] { ::core::unreachable!() }
            fn jacobian_and_hessian<T: #rt::Real>(&self, _: &#v<T, #m>) -> (#mat<T, #n, #m>, [#mat<T, #n, #m>; #m]) { ::core::unreachable!() }
            fn distal_lines<T: #rt::Real>(&self, _: &#v<T, #m>) -> [#v<T, 3>; #n] { ::core::unreachable!() }
            fn line_forces<T: #rt::Real>(&self, _: &#v<T, #m>, _: &#v<T, #n>) -> #v<T, #n> { ::core::unreachable!() }
            fn stiffness<T: #rt::Real>(&self, _: &#v<T, #m>, _: &#v<T, #n>, _: &#v<T, #n>) -> #mat<T, #m, #m> { ::core::unreachable!() }
            fn screw_stiffness<T: #rt::Real>(&self, _: &#v<T, #m>, _: &#v<T, #n>, _: &#v<T, #n>) -> #mat<T, #m, #m> { ::core::unreachable!() }
        }
    }
}
