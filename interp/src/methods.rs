//! The generated methods of `ParallelRobot` for every implementation that is not generated code:
//! [`parallel_robot_methods!`](crate::parallel_robot_methods), written by `build.rs` from the
//! generator's method table (`kinegen_codegen`'s `METHODS`), expands to their signatures with
//! one-line bodies `$call!(self, name, shape, arguments…)`, and the caller's `$call` macro says
//! what a body does (run a tape, forward to another robot). [`index`] finds a method in the
//! table at compile time, [`decode`] turns a method's flat outputs into its return value, and the
//! tests check that the macro's signatures are the trait's.

use kinegen_codegen::internals::generate::METHODS;

/// The position of the method `name` in the generator's method table. Evaluated in a `const`,
/// so a name the table lacks is a compile error.
pub const fn index(name: &str) -> usize {
    let mut i = 0;
    while i < METHODS.len() {
        if same(METHODS[i].name.as_bytes(), name.as_bytes()) {
            return i;
        }
        i += 1;
    }
    panic!("not a generated method")
}

const fn same(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// A method's flat outputs (in the table's order: vectors element by element, matrices
/// row-major, slices one after another) as its return value, one function per return shape of
/// the table, named after it in snake case.
pub mod decode {
    use kinegen::nalgebra::{SMatrix, SVector};
    use kinegen::Real;

    /// `SVector<T, K>` from `K` outputs.
    pub fn vector<T: Real, const K: usize>(out: &[T]) -> SVector<T, K> {
        SVector::from_column_slice(&out[..K])
    }

    /// A pose or a wrench, `SVector<T, M>`.
    pub fn pose<T: Real, const K: usize>(out: &[T]) -> SVector<T, K> {
        vector(out)
    }

    /// `[SVector<T, D>; K]` from `D` outputs per chain.
    pub fn points<T: Real, const K: usize, const D: usize>(out: &[T]) -> [SVector<T, D>; K] {
        std::array::from_fn(|i| SVector::from_column_slice(&out[i * D..(i + 1) * D]))
    }

    /// Each distal line's three Plücker coordinates, `[SVector<T, 3>; N]`.
    pub fn lines<T: Real, const K: usize>(out: &[T]) -> [SVector<T, 3>; K] {
        points(out)
    }

    /// An `R×C` matrix from row-major outputs.
    pub fn matrix<T: Real, const R: usize, const C: usize>(out: &[T]) -> SMatrix<T, R, C> {
        SMatrix::from_fn(|r, c| out[r * C + c])
    }

    /// The `M×M` matrix of the stiffness and the mass matrix, row-major.
    pub fn square<T: Real, const R: usize, const C: usize>(out: &[T]) -> SMatrix<T, R, C> {
        matrix(out)
    }

    /// `S` matrices one after another, each row-major.
    pub fn slices<T: Real, const R: usize, const C: usize, const S: usize>(
        out: &[T],
    ) -> [SMatrix<T, R, C>; S] {
        std::array::from_fn(|s| matrix(&out[s * R * C..]))
    }

    /// A matrix, then its slices.
    #[allow(clippy::type_complexity)]
    pub fn matrix_and_slices<T: Real, const R: usize, const C: usize, const S: usize>(
        out: &[T],
    ) -> (SMatrix<T, R, C>, [SMatrix<T, R, C>; S]) {
        (matrix(out), slices(&out[R * C..]))
    }

    /// One number.
    pub fn scalar<T: Real>(out: &[T]) -> T {
        out[0]
    }
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use kinegen_codegen::internals::generate::{Shape, METHODS};
    use syn::visit_mut::VisitMut;

    /// Shortens every path to its last segment and every argument pattern to `_`.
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

    fn normalized(sig: &syn::Signature) -> String {
        let mut sig = sig.clone();
        Normalize.visit_signature_mut(&mut sig);
        sig.inputs.pop_punct();
        quote::ToTokens::to_token_stream(&sig).to_string()
    }

    /// The methods of the macro's body, as an `impl` block with `$call` read as `call` and
    /// `$crate::__rt::` dropped.
    fn macro_methods() -> Vec<syn::ImplItemFn> {
        let text = include_str!(concat!(env!("OUT_DIR"), "/parallel_robot_methods.rs"));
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

    fn shape_name(s: Shape) -> &'static str {
        match s {
            Shape::Vector => "vector",
            Shape::Points => "points",
            Shape::Matrix => "matrix",
            Shape::Square => "square",
            Shape::Lines => "lines",
            Shape::Slices => "slices",
            Shape::MatrixAndSlices => "matrix_and_slices",
            Shape::Pose => "pose",
            Shape::Scalar => "scalar",
            // `Parameterized` shapes, not in `METHODS`.
            Shape::ByParameter => "by_parameter",
            Shape::SlicesByParameter => "slices_by_parameter",
        }
    }

    /// The macro lists the table's methods in its order, each with the trait's signature, and
    /// each body is `call!(self, <its name>, <its shape>, <its arguments in order>)`.
    #[test]
    fn the_macro_the_table_and_the_trait_agree() {
        let methods = macro_methods();
        let names: Vec<String> = methods.iter().map(|f| f.sig.ident.to_string()).collect();
        let table: Vec<&str> = METHODS.iter().map(|m| m.name).collect();
        assert_eq!(names, table);

        let file = syn::parse_file(include_str!("../../runtime/src/robot.rs")).expect("robot.rs");
        let trait_ = file
            .items
            .iter()
            .find_map(|i| match i {
                syn::Item::Trait(t) if t.ident == "ParallelRobot" => Some(t),
                _ => None,
            })
            .expect("the trait");
        let required: BTreeMap<String, String> = trait_
            .items
            .iter()
            .filter_map(|i| match i {
                syn::TraitItem::Fn(f) if f.default.is_none() => {
                    Some((f.sig.ident.to_string(), normalized(&f.sig)))
                }
                _ => None,
            })
            .collect();
        // `chains` is every implementation's own; everything else the trait requires is here.
        let mut expected = required.clone();
        expected.remove("chains");
        let listed: BTreeMap<String, String> =
            methods.iter().map(|f| (f.sig.ident.to_string(), normalized(&f.sig))).collect();
        assert_eq!(listed, expected);

        for (f, method) in methods.iter().zip(METHODS) {
            let body = quote::ToTokens::to_token_stream(&f.block).to_string();
            let args: Vec<&str> = method.args.params().iter().map(|(a, _)| *a).collect();
            let want = format!(
                "{{ call ! (self , {} , {} , {}) }}",
                method.name,
                shape_name(method.shape),
                args.join(" , ")
            );
            assert_eq!(body, want, "{}", method.name);
        }
    }

    #[test]
    fn index_finds_every_method_in_the_table() {
        for (i, m) in METHODS.iter().enumerate() {
            assert_eq!(super::index(m.name), i);
        }
        const J: usize = super::index("jacobian");
        assert_eq!(METHODS[J].name, "jacobian");
    }
}
