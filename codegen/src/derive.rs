//! `#[derive(Robot)]`: tokens in, tokens out. The proc-macro crate only converts between
//! `proc_macro` and `proc_macro2` and calls [`expand`].

use proc_macro2::TokenStream;

use crate::front;
use crate::generate::{generate_impl, stub_impl};

/// Expands `#[derive(Robot)]` on `input` (the item the derive is on).
///
/// Never panics on user input. On errors it returns them as `compile_error!` invocations plus,
/// for a plain struct with at least two `#[chain]` attributes, a stub `impl` so uses of the type
/// do not pile up follow-on errors.
pub fn expand(input: TokenStream) -> TokenStream {
    let input: syn::DeriveInput = match syn::parse2(input) {
        Ok(i) => i,
        Err(e) => return e.to_compile_error(),
    };
    let raw = front::derive::read(&input);
    let outline = raw.outline();
    match front::validate(raw) {
        Ok(robot) => generate_impl(&robot),
        Err(problems) => {
            let mut out = front::derive::render(problems).to_compile_error();
            let plain =
                matches!(input.data, syn::Data::Struct(_)) && input.generics.params.is_empty();
            if plain && outline.chains >= 2 {
                out.extend(stub_impl(
                    &input.ident,
                    &outline.runtime_path,
                    outline.chains,
                    outline.task.dimension(),
                ));
            }
            out
        }
    }
}
