//! The premise behind the symmetry of `H`, `K` and `Ks`: each chain's `∂J_i/∂X` is the Hessian of
//! `θ_i`, so `∂J_ip/∂X_k = ∂J_ik/∂X_p`.
//!
//! The generator differentiates only one of each symmetric pair and mirrors it, which makes the
//! generated `H`, `K` and `Ks` symmetric by construction (a test of their symmetry could not
//! fail). This test checks the premise instead: it differentiates *both* orders symbolically,
//! with the engine's own `diff`, on random literal geometries and poses, and evaluates them with
//! the interpreter. Both are computed from different expressions, so they agree only if the
//! premise holds; to rounding (1e-9 of the slice's largest entry, differences of a few hundred
//! operations on well-conditioned poses).

use kinegen::nalgebra::{Vector2, Vector3};
use kinegen_codegen::internals::front::derive::parse_robot;
use kinegen_codegen::internals::kinematics::Kinematics;
use kinegen_codegen::internals::model::ValidRobot;
use kinegen_tests::sample::{place, place_pose, ChainSeed, PoseChainSeed};
use proptest::prelude::*;

/// `#[chain(..)]` with literal values; the elbow is `"left"` or `"right"`.
fn chain(
    base: [f64; 2],
    a: f64,
    b: f64,
    elbow: &str,
    platform: Option<[f64; 2]>,
) -> proc_macro2::TokenStream {
    let [bx, by] = base;
    let platform = platform.map(|[cx, cy]| quote::quote!(, platform = [#cx, #cy]));
    quote::quote!(#[chain(base = [#bx, #by], proximal = #a, distal = #b, elbow = #elbow #platform)])
}

/// The robot declared by `chains` through the derive's front end.
fn robot(task: &str, chains: Vec<proc_macro2::TokenStream>) -> ValidRobot {
    let input: syn::DeriveInput = syn::parse_quote! {
        #[robot(task = #task)]
        #(#chains)*
        struct R;
    };
    parse_robot(&input).expect("placed chains are valid")
}

/// The largest asymmetry of any chain's Hessian, relative to its largest entry, with both orders
/// of every mixed derivative built separately.
fn asymmetry(robot: &ValidRobot, x: &[f64]) -> f64 {
    let mut k = Kinematics::build(robot);
    let m = k.input.len();
    let mut worst: f64 = 0.0;
    for i in 0..k.chains.len() {
        let row = k.chains[i].jacobian_row.clone();
        let mut pairs = Vec::new();
        let mut all = Vec::new();
        for a in 0..m {
            for b in 0..m {
                let d = k.pool.diff(row[b], k.input[a]);
                all.push(d);
                if a < b {
                    pairs.push((d, k.pool.diff(row[a], k.input[b])));
                }
            }
        }
        let mut values = vec![f64::NAN; k.pool.symbol_count()];
        for (id, v) in k.input.iter().zip(x) {
            values[k.pool.as_symbol(*id).expect("input").index()] = *v;
        }
        let ev = |id| k.pool.eval(id, &values);
        let scale = all.iter().map(|&d| ev(d).abs()).fold(0.0, f64::max);
        for (p, q) in pairs {
            worst = worst.max((ev(p) - ev(q)).abs() / scale);
        }
    }
    worst
}

fn seed() -> impl Strategy<Value = ChainSeed> {
    [0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64]
}

fn elbow() -> impl Strategy<Value = &'static str> {
    prop_oneof![Just("left"), Just("right")]
}

proptest! {
    #![proptest_config(kinegen_tests::proptest_config("symmetry"))]

    #[test]
    fn point_hessians_are_symmetric(c in [-100.0..100.0f64, -100.0..100.0],
                                    chains in prop::collection::vec((seed(), elbow()), 2..5)) {
        let x = Vector2::from(c);
        let chains = chains
            .into_iter()
            .map(|(s, e)| {
                let (base, a, b) = place(x, s);
                chain(base, a, b, e, None)
            })
            .collect();
        let robot = robot("point", chains);
        let worst = asymmetry(&robot, x.as_slice());
        prop_assert!(worst <= 1e-9, "asymmetry {worst:e}");
    }

    #[test]
    fn pose_hessians_are_symmetric(x in (-50.0..50.0f64, -50.0..50.0f64, -0.35..0.35f64),
                                   seeds in [(seed(), [0.0..1.0f64, 0.0..1.0]), (seed(), [0.0..1.0f64, 0.0..1.0]),
                                             (seed(), [0.0..1.0f64, 0.0..1.0]), (seed(), [0.0..1.0f64, 0.0..1.0])],
                                   elbows in [elbow(), elbow(), elbow(), elbow()]) {
        let x = Vector3::new(x.0, x.1, x.2);
        let seeds: [PoseChainSeed; 4] = seeds;
        let (base, a, b, c) = place_pose(x, seeds);
        let chains = (0..4).map(|i| chain(base[i], a[i], b[i], elbows[i], Some(c[i]))).collect();
        let robot = robot("pose", chains);
        let worst = asymmetry(&robot, x.as_slice());
        prop_assert!(worst <= 1e-9, "asymmetry {worst:e}");
    }
}
