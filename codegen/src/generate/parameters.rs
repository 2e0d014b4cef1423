//! The `impl Parameterized<N, M, P>` block: the robot's geometric runtime values as parameters,
//! and the generated derivatives of `θ` and `J` with respect to them (docs/model.md §13).

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use super::{
    emit_function, function, Context, GeneratedFunction, Method, METHODS, PARAMETER_METHODS,
};
use crate::expr::{ExprId, SymId};
use crate::kinematics::Kinematics;
use crate::model::{Parameter, ParameterPolicy, Parameterized, RuntimeExpr, ValidRobot};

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
    let (rt, nl, ml) = (&ctx.rt, &ctx.n, &ctx.m);
    let (vector, matrix) = (ctx.vector(), ctx.matrix());
    let p = k.parameters.len();
    let pl = Literal::usize_unsuffixed(p);
    // Under `RuntimeValues` every parameter is read from `self` (`wanted` checked that each is
    // a place).
    let places: Vec<TokenStream> =
        k.parameters.iter().filter_map(|(_, p)| p.runtime()).map(|e| e.tokens().clone()).collect();
    let names: Vec<&str> = k.parameters.iter().map(|(_, p)| p.name.as_str()).collect();
    // Read and written through the same helpers as the other bodies, so a field of the wrong type
    // gives the same error at the same place (rustc reports it once), not one per method.
    let reads = places.iter().map(|e| quote!(__rt::c::<f64>(#e)));
    let writes = places.iter().enumerate().map(|(i, e)| {
        let i = Literal::usize_unsuffixed(i);
        let span =
            e.clone().into_iter().next().map_or_else(proc_macro2::Span::call_site, |t| t.span());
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
    if !wanted(robot, &k) || k.parameters.is_empty() {
        return None;
    }
    Some(PARAMETER_METHODS.iter().map(|method| function(&k, method)).collect())
}

/// Whether `robot` gets the impl: not refused, and every parameter a runtime value that can be
/// assigned to.
fn wanted(robot: &ValidRobot, k: &Kinematics) -> bool {
    robot.parameterized != Parameterized::No
        && k.parameters.iter().all(|(_, p)| p.runtime().is_some_and(RuntimeExpr::is_place))
}

/// A robot's parameters under a policy, with the programs that evaluate its actuator angles and
/// their parameter Jacobian as functions of the pose and the parameters: what a calibration
/// fits (docs/model.md §13).
pub struct ParameterModel {
    /// The parameters, in order: `p_j` is the `j`-th.
    pub parameters: Vec<Parameter>,
    /// `θ(x, p)` (rad), one output per chain. Its `inputs` are the task coordinates, then the
    /// parameters.
    pub angles: GeneratedFunction,
    /// `∂θ/∂p (x, p)` (rad/mm), `N × P` row-major, with the same `inputs`.
    pub angle_jacobian: GeneratedFunction,
}

/// The parameters of `robot` under `policy` and the lowered programs of `θ(x, p)` and
/// `∂θ/∂p (x, p)`, each from its own arena as every generated method is. Their programs read
/// only their inputs (the task coordinates, then the parameters) and, under
/// [`ParameterPolicy::RuntimeValues`], runtime values that are not geometric (none that `θ`
/// depends on).
pub fn parameter_model(robot: &ValidRobot, policy: ParameterPolicy) -> ParameterModel {
    let k = Kinematics::build_with(robot, policy);
    let symbols: Vec<SymId> = k
        .parameters
        .iter()
        .map(|(id, _)| k.pool.as_symbol(*id).expect("parameters are symbols"))
        .collect();
    let with_parameters = |method: &'static Method| {
        let mut f = function(&k, method);
        f.inputs.extend(&symbols);
        f
    };
    let ik = METHODS.iter().find(|m| m.name == "inverse_kinematics").expect("in the table");
    ParameterModel {
        parameters: k.parameters.iter().map(|(_, p)| p.clone()).collect(),
        angles: with_parameters(ik),
        angle_jacobian: with_parameters(&PARAMETER_METHODS[0]),
    }
}

#[cfg(all(test, feature = "build"))]
mod tests {
    use super::*;
    use crate::model::{Geometric, Location};

    fn toml(name: &str) -> (String, ValidRobot) {
        let path = format!("{}/../tests/fixtures/toml/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        let source = std::fs::read_to_string(&path).expect("a fixture");
        let robot = crate::front::toml::parse_robot(&source, path.as_ref()).expect("valid");
        (source, robot)
    }

    /// `program` at the pose `x` and parameters `p` (the model's input order).
    fn run(model: &ParameterModel, f: &GeneratedFunction, x: &[f64], p: &[f64]) -> Vec<f64> {
        let symbols = f.inputs.iter().map(|s| s.index()).max().map_or(0, |m| m + 1);
        let mut values = vec![f64::NAN; symbols];
        for (s, v) in f.inputs.iter().zip(x.iter().chain(p)) {
            values[s.index()] = *v;
        }
        assert_eq!(f.inputs.len(), x.len() + model.parameters.len());
        f.program.run(&values)
    }

    #[test]
    fn every_geometric_literal_is_a_parameter_where_it_is_written() {
        for (name, chains, per_chain) in [("reference", 3, 4), ("r1", 3, 6)] {
            let (source, robot) = toml(name);
            let model = parameter_model(&robot, ParameterPolicy::EveryGeometricValue);
            assert_eq!(model.parameters.len(), chains * per_chain, "{name}");
            for (j, p) in model.parameters.iter().enumerate() {
                let (chain, which) = (j / per_chain, Geometric::ALL[j % per_chain]);
                assert_eq!(p.name, which.name(chain));
                let Some(Location::Bytes(at)) = p.location() else {
                    panic!("{}: no bytes", p.name)
                };
                let written: f64 = source[at.clone()].parse().expect("the number as written");
                assert_eq!(Some(written), p.nominal(), "{name}: {}", p.name);
                let value = robot.chains[chain].geometric(which).and_then(|v| v.literal());
                assert_eq!(value, p.nominal());
            }
        }
        assert_eq!(Geometric::BaseX.name(0), "chain 1 base x");
        assert_eq!(Geometric::Distal.name(2), "chain 3 distal");
    }

    #[test]
    fn angles_at_the_nominal_values_are_the_generated_ones_and_the_jacobian_their_slope() {
        for (name, x) in [("reference", vec![210.0, 100.0]), ("r1", vec![10.0, -20.0, 0.2])] {
            let (_, robot) = toml(name);
            let model = parameter_model(&robot, ParameterPolicy::EveryGeometricValue);
            let nominal: Vec<f64> = model.parameters.iter().map(|p| p.nominal().unwrap()).collect();
            // The literal robot's own inverse kinematics, with its constants folded.
            let ik = &super::super::functions(&robot)[0];
            assert_eq!(ik.method.name, "inverse_kinematics");
            let mut values = vec![0.0; x.len()];
            for (s, v) in ik.inputs.iter().zip(&x) {
                values[s.index()] = *v;
            }
            let want = ik.program.run(&values);
            let theta = run(&model, &model.angles, &x, &nominal);
            for (t, w) in theta.iter().zip(&want) {
                assert!((t - w).abs() < 1e-12, "{name}: θ {t} against {w}");
            }
            // ∂θ/∂p against central differences of θ(x, p), h = 1e-4 mm (the tolerance of
            // the parameters tests of `kinegen-tests`, where it is derived).
            let d = run(&model, &model.angle_jacobian, &x, &nominal);
            let (n, count) = (robot.chains.len(), nominal.len());
            assert_eq!(d.len(), n * count);
            for j in 0..count {
                let (mut plus, mut minus) = (nominal.clone(), nominal.clone());
                plus[j] += 1e-4;
                minus[j] -= 1e-4;
                let (tp, tm) =
                    (run(&model, &model.angles, &x, &plus), run(&model, &model.angles, &x, &minus));
                for i in 0..n {
                    let numeric = (tp[i] - tm[i]) / 2e-4;
                    let e = (d[i * count + j] - numeric).abs();
                    assert!(
                        e <= 1e-10 + 1e-8 * numeric.abs(),
                        "{name}: ∂θ{i}/∂{}: {} against {numeric}",
                        model.parameters[j].name,
                        d[i * count + j]
                    );
                }
            }
        }
    }

    #[test]
    fn runtime_values_are_the_derive_parameters() {
        let path = format!("{}/../tests/fixtures/param3.rs", env!("CARGO_MANIFEST_DIR"));
        let input: syn::DeriveInput =
            syn::parse_str(&std::fs::read_to_string(path).expect("a fixture")).expect("tokens");
        let robot = crate::front::derive::parse_robot(&input).expect("valid");
        let model = parameter_model(&robot, ParameterPolicy::RuntimeValues);
        let names: Vec<&str> = model.parameters.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names[..4], ["self.base[0][0]", "self.base[0][1]", "self.a[0]", "self.b[0]"]);
        assert_eq!(names.len(), 12);
        assert!(model.parameters.iter().all(|p| p.runtime().is_some() && p.nominal().is_none()));
        // The very program of the generated `ik_parameter_jacobian`.
        let generated = parameter_functions(&robot).expect("param3 is parameterized");
        assert_eq!(model.angle_jacobian.program, generated[0].program);
        assert_eq!(model.angle_jacobian.inputs[..2], generated[0].inputs[..]);
    }
}
