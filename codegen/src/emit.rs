//! Emission: a [`Program`] becomes Rust tokens with `quote`, generic over a scalar `T`.
//!
//! The tokens assume two names in scope, which the caller provides: the scalar type parameter `T`
//! (bound by the runtime's `Real`) and `__rt`, an alias of the runtime's `__private` module whose
//! helpers (`c`, `recip`, `sqrt`, `atan2`, `sin`, `cos`) hide the `simba` trait methods. Symbols
//! are referred to by their pool names, so the caller binds a local of that name for each one.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use crate::expr::ExprPool;
use crate::lower::{Instr, Operand, Program};

/// The emitted body of one program: `let` statements, one per instruction, and an expression per
/// output, in the order the outputs were requested.
#[derive(Clone, Debug)]
pub struct Emitted {
    /// `let __tN = ...;` statements in dependency order.
    pub statements: TokenStream,
    /// One expression per output (a temporary, a symbol or a constant).
    pub outputs: Vec<TokenStream>,
}

/// Emits `program`, whose symbols belong to `pool`.
pub fn emit_program(pool: &ExprPool, program: &Program) -> Emitted {
    let operand = |o: Operand| -> TokenStream {
        match o {
            Operand::Const(c) => {
                let lit = float_literal(c);
                quote!(__rt::c::<T>(#lit))
            }
            Operand::Sym(s) => {
                let name = Ident::new(pool.symbol_name(s), Span::call_site());
                quote!(#name)
            }
            Operand::Temp(t) => {
                let name = temp(t);
                quote!(#name)
            }
        }
    };
    let mut statements = TokenStream::new();
    for (i, instr) in program.instrs.iter().enumerate() {
        let value = match *instr {
            Instr::Add(a, b) => binary(operand(a), quote!(+), operand(b)),
            Instr::Sub(a, b) => binary(operand(a), quote!(-), operand(b)),
            Instr::Mul(a, b) => binary(operand(a), quote!(*), operand(b)),
            Instr::Div(a, b) => binary(operand(a), quote!(/), operand(b)),
            Instr::Neg(a) => {
                let a = operand(a);
                quote!(-#a)
            }
            Instr::Recip(a) => call("recip", &[operand(a)]),
            Instr::Sqrt(a) => call("sqrt", &[operand(a)]),
            Instr::Atan2(y, x) => call("atan2", &[operand(y), operand(x)]),
            Instr::Sin(a) => call("sin", &[operand(a)]),
            Instr::Cos(a) => call("cos", &[operand(a)]),
        };
        let name = temp(i);
        statements.extend(quote!(let #name: T = #value;));
    }
    let outputs = program.outputs.iter().map(|o| operand(*o)).collect();
    Emitted { statements, outputs }
}

fn temp(i: usize) -> Ident {
    format_ident!("__t{}", i)
}

fn binary(a: TokenStream, op: TokenStream, b: TokenStream) -> TokenStream {
    quote!(#a #op #b)
}

fn call(name: &str, args: &[TokenStream]) -> TokenStream {
    let f = Ident::new(name, Span::call_site());
    quote!(__rt::#f(#(#args),*))
}

/// An `f64` literal token; non-finite values (which `Literal` cannot hold) become the `core`
/// constants.
pub fn float_literal(c: f64) -> TokenStream {
    if c.is_nan() {
        quote!(::core::f64::NAN)
    } else if c == f64::INFINITY {
        quote!(::core::f64::INFINITY)
    } else if c == f64::NEG_INFINITY {
        quote!(::core::f64::NEG_INFINITY)
    } else if c < 0.0 {
        let lit = Literal::f64_unsuffixed(-c);
        quote!(-#lit)
    } else {
        let lit = Literal::f64_unsuffixed(c);
        quote!(#lit)
    }
}

/// Formats tokens that parse as a file with prettyplease; returns the tokens as a plain string
/// when they do not parse (the caller shows the compiler's error then).
#[cfg(feature = "format")]
pub fn format_file(tokens: &TokenStream) -> String {
    match syn::parse2::<syn::File>(tokens.clone()) {
        Ok(file) => prettyplease::unparse(&file),
        Err(_) => tokens.to_string(),
    }
}
