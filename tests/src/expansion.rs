//! Reading the derive's output: its impls sit inside `const _: () = { use .. as
//! __kinegen; impl .. };`, where the runtime is imported once.

/// Every impl in `file`, at top level or inside an anonymous `const` block.
pub fn impls(file: &syn::File) -> Vec<&syn::ItemImpl> {
    let mut out = Vec::new();
    for item in &file.items {
        match item {
            syn::Item::Impl(imp) => out.push(imp),
            syn::Item::Const(c) => {
                if let syn::Expr::Block(b) = &*c.expr {
                    for stmt in &b.block.stmts {
                        if let syn::Stmt::Item(syn::Item::Impl(imp)) = stmt {
                            out.push(imp);
                        }
                    }
                }
            }
            _ => {}
        }
    }
    out
}
