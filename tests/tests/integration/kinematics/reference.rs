//! R0 (docs/model.md §6) at its base centroid: the numbers docs/model.md states.

use kinegen::nalgebra::Vector2;
use kinegen::ParallelRobot;
use kinegen_tests::robots::Reference;

fn centroid() -> Vector2<f64> {
    Vector2::new(200.0, 115.47005383792515)
}

#[test]
fn link_angles_and_moment_arms_at_centroid() {
    let psi = Reference.link_angles(&centroid());
    let r = Reference.moment_arms(&centroid());
    for i in 0..3 {
        // docs/model.md §6: ψ_i = 70.53°, r_i = −188.56 (elbows left: sign(r) = −σ = −1).
        assert!((psi[i].to_degrees() - 70.53).abs() < 0.01, "ψ_{i} = {}", psi[i].to_degrees());
        assert!((r[i] + 188.56).abs() < 0.01, "r_{i} = {}", r[i]);
    }
}

#[test]
fn jacobian_is_isotropic_at_centroid() {
    let j = Reference.jacobian(&centroid());
    let sv = j.singular_values();
    let cond = sv.max() / sv.min();
    assert!((cond - 1.0).abs() < 1e-9, "cond(J) = {cond}");
}

/// A runtime field read as a whole base and as its coordinates is one symbol: the generated code
/// reads it once.
#[test]
fn one_runtime_value_written_two_ways_is_one_parameter() {
    let input: syn::DeriveInput = syn::parse_quote! {
        #[chain(base = self.base[0], proximal = self.a, distal = self.a, elbow = "left")]
        #[chain(base = [self.base[0][0], self.base[0][1]], proximal = self.a, distal = self.a, elbow = "right")]
        struct Twin { base: [[f64; 2]; 1], a: f64 }
    };
    let robot = kinegen_codegen::internals::front::derive::parse_robot(&input).expect("valid");
    let k = kinegen_codegen::internals::kinematics::Kinematics::build(&robot);
    // base x, base y and a: three parameters, not five.
    assert_eq!(k.params.len(), 3, "{:?}", k.params);
}
