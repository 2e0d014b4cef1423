//! Reliability: the attribute parser never panics on garbage, and checked evaluation never leaks
//! a non-finite number.
//!
//! Case counts: `KINEGEN_FUZZ_CASES` (default 1,000 per fuzz test) and `KINEGEN_POSES` (default
//! 100,000 poses per robot, about a second in a debug build; raise it for a soak run, e.g.
//! `KINEGEN_POSES=1000000 cargo test --release -p kinegen-tests --test integration --
//! codegen::reliability`).

use std::str::FromStr;

use kinegen::distribution::{distribute, Method};
use kinegen::nalgebra::{SVector, Vector2, Vector3};
use kinegen::{KinematicsError, ParallelRobot};
use kinegen_codegen::derive;
use kinegen_codegen::internals::front::derive as attr;
use kinegen_tests::robots::{Param3, Reference, R1, R2};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

fn env_count(name: &str, default: u32) -> u32 {
    std::env::var(name).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

/// Pieces of attribute contents: real keys and misspelt ones, every kind of value, punctuation.
fn piece() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "base",
        "proximal",
        "distal",
        "elbow",
        "task",
        "crate",
        "proximl",
        "self",
        "=",
        ",",
        ",",
        "[",
        "]",
        "(",
        ")",
        "[0.0, 0.0]",
        "[1, 2, 3]",
        "200.0",
        "-200.0",
        "0",
        "1e999",
        "-0.0",
        "\"left\"",
        "\"right\"",
        "\"point\"",
        "\"up\"",
        "self.a",
        "self.a[0]",
        "self.b()",
        "::kinegen",
        "'c'",
        "true",
        "NaN",
        "-",
        ".",
        "#",
        "{}",
        "1u8",
        "0x10",
        "b\"x\"",
    ])
}

fn contents() -> impl Strategy<Value = String> {
    prop::collection::vec(piece(), 0..14).prop_map(|p| p.join(" "))
}

/// Builds a derive input from random attribute contents; `None` if it does not tokenize.
fn derive_input(robot: &str, chains: &[String], item: &str) -> Option<proc_macro2::TokenStream> {
    let mut src = format!("#[robot({robot})]\n");
    for c in chains {
        src += &format!("#[chain({c})]\n");
    }
    src += item;
    proc_macro2::TokenStream::from_str(&src).ok()
}

#[test]
fn random_attribute_contents_never_panic() {
    let mut runner = TestRunner::new(Config::with_cases(env_count("KINEGEN_FUZZ_CASES", 1000)));
    let items = prop::sample::select(vec![
        "struct R;",
        "pub struct R { a: f64 }",
        "enum R { A }",
        "struct R<T>(T);",
        "union R { a: f64 }",
    ]);
    runner
        .run(
            &(contents(), prop::collection::vec(contents(), 0..4), items),
            |(robot, chains, item)| {
                if let Some(tokens) = derive_input(&robot, &chains, item) {
                    // Either a model or errors; the expansion is never empty.
                    if let Ok(input) = syn::parse2::<syn::DeriveInput>(tokens.clone()) {
                        let _ = attr::parse_robot(&input);
                    }
                    prop_assert!(!derive::expand(tokens).is_empty());
                }
                Ok(())
            },
        )
        .unwrap();
}

#[test]
fn random_token_streams_never_panic() {
    let mut runner = TestRunner::new(Config::with_cases(env_count("KINEGEN_FUZZ_CASES", 1000)));
    runner
        .run(&prop::collection::vec(piece(), 0..30), |pieces| {
            if let Ok(tokens) = proc_macro2::TokenStream::from_str(&pieces.join(" ")) {
                let out = derive::expand(tokens);
                // Garbage is a compile error, never a panic and never silence.
                prop_assert!(out.to_string().contains("compile_error"));
            }
            Ok(())
        })
        .unwrap();
}

use kinegen_tests::sample::SplitMix as Rng;

/// A pose inside, outside or on the boundary of some chain's annulus, or a plain non-finite.
fn random_pose<R: ParallelRobot<N, 2>, const N: usize>(robot: &R, rng: &mut Rng) -> Vector2<f64> {
    let chains = robot.chains();
    let c = &chains[(rng.unit() * N as f64) as usize % N];
    let angle = rng.range(0.0, std::f64::consts::TAU);
    let outer = c.proximal + c.distal;
    let inner = (c.proximal - c.distal).abs();
    let radius = match (rng.unit() * 6.0) as u32 {
        0 => outer * (1.0 + rng.range(-1e-9, 1e-9)),
        1 => inner * (1.0 + rng.range(-1e-9, 1e-9)),
        2 => rng.range(0.0, 3.0 * outer),
        3 => outer + rng.range(0.0, 1e-6),
        _ => rng.range(inner, outer),
    };
    let x = Vector2::new(c.base[0] + radius * angle.cos(), c.base[1] + radius * angle.sin());
    match (rng.unit() * 200.0) as u32 {
        0 => Vector2::new(f64::NAN, x.y),
        1 => Vector2::new(x.x, f64::INFINITY),
        _ => x,
    }
}

/// Every checked call on every pose: `Ok` holds finite numbers only, a pose outside a chain's
/// reach is `Unreachable`, nothing panics. Returns how many poses were `Ok`.
fn soak<R: ParallelRobot<N, 2>, const N: usize>(robot: &R, seed: u64) -> usize {
    let mut rng = Rng(seed);
    let count = env_count("KINEGEN_POSES", 100_000);
    let chains = robot.chains();
    let tau = kinegen::nalgebra::SVector::<f64, N>::repeat(10.0);
    let k = kinegen::nalgebra::SVector::<f64, N>::repeat(1e4);
    let (mut ok, mut unreachable, mut singular, mut non_finite) = (0, 0, 0, 0);
    for _ in 0..count {
        let x = random_pose(robot, &mut rng);
        let outside = chains.iter().position(|c| {
            let d = (x - Vector2::from(c.base)).norm();
            d > c.proximal + c.distal || d < (c.proximal - c.distal).abs()
        });
        let ik = robot.try_inverse_kinematics(&x);
        match (&ik, outside) {
            (Err(KinematicsError::NonFiniteInput), _) => {
                assert!(!x.iter().all(|v| v.is_finite()));
                non_finite += 1;
            }
            (Err(KinematicsError::Unreachable { chain, by }), Some(_)) => {
                assert!(*chain < N && *by > 0.0);
                unreachable += 1;
            }
            (_, Some(i)) => panic!("{x:?} is outside chain {i} but gave {ik:?}"),
            (Ok(theta), None) => {
                assert!(theta.iter().all(|v| v.is_finite()));
                ok += 1;
            }
            (Err(KinematicsError::Singular { .. }), None) => singular += 1,
            (Err(e), None) => panic!("{x:?}: unexpected {e:?}"),
        }
        let finite = |m: &[f64]| m.iter().all(|v| v.is_finite());
        if let Ok(j) = robot.try_jacobian(&x) {
            assert!(finite(j.as_slice()), "{x:?}");
        }
        if let Ok(h) = robot.try_hessian(&x) {
            assert!(h.iter().all(|m| finite(m.as_slice())), "{x:?}");
        }
        if let Ok(m) = robot.try_stiffness(&x, &tau, &k) {
            assert!(finite(m.as_slice()), "{x:?}");
        }
        if let Ok(m) = robot.try_screw_stiffness(&x, &tau, &k) {
            assert!(finite(m.as_slice()), "{x:?}");
        }
        for method in
            [Method::MinNorm, Method::WeightedPseudoInverse, Method::Geometric, Method::MinMax]
        {
            if let Ok(t) = distribute(robot, &x, &Vector2::new(1.0, -2.0), method).map(|d| d.tau) {
                assert!(finite(t.as_slice()), "{x:?} {method:?}");
            }
        }
    }
    println!(
        "{count} poses: {ok} ok, {unreachable} unreachable, {singular} singular, \
         {non_finite} non-finite input"
    );
    ok
}

#[test]
fn checked_evaluation_never_leaks_non_finite_numbers() {
    let ok = soak(&Reference, 1);
    // The sampler puts most poses inside an annulus, so a healthy share must be accepted.
    assert!(ok > 0, "no pose was accepted");
    let param = Param3 {
        base: [[0.0, 0.0], [300.0, 20.0], [120.0, 280.0]],
        a: [180.0, 150.0, 200.0],
        b: [150.0, 210.0, 170.0],
    };
    assert!(soak(&param, 2) > 0);
}

/// The pose task: random platform poses in and around the workspace of R1 and R2 (|γ| ≤ 1 rad). Every `Ok` is finite; a pose where some attachment point is outside its chain's
/// annulus is `Unreachable`.
fn soak_pose<R: ParallelRobot<N, 3>, const N: usize>(robot: &R, seed: u64) -> usize {
    let mut rng = Rng(seed);
    let count = env_count("KINEGEN_POSES", 100_000) / 4;
    let chains = robot.chains();
    let (tau, k) = (SVector::<f64, N>::repeat(10.0), SVector::<f64, N>::repeat(1e4));
    let mut ok = 0;
    for _ in 0..count {
        let x =
            Vector3::new(rng.range(-300.0, 300.0), rng.range(-300.0, 300.0), rng.range(-1.0, 1.0));
        let p = robot.attachment_points(&x);
        let outside = chains.iter().zip(&p).any(|(c, p)| {
            let d = (p - Vector2::from(c.base)).norm();
            d > c.proximal + c.distal || d < (c.proximal - c.distal).abs()
        });
        let finite = |m: &[f64]| m.iter().all(|v| v.is_finite());
        match robot.try_jacobian(&x) {
            Ok(j) => {
                assert!(!outside && finite(j.as_slice()), "{x:?}");
                ok += 1;
            }
            Err(KinematicsError::Unreachable { .. }) => assert!(outside, "{x:?}"),
            Err(KinematicsError::Singular { .. }) => assert!(!outside, "{x:?}"),
            Err(e) => panic!("{x:?}: unexpected {e:?}"),
        }
        if let Ok(h) = robot.try_hessian(&x) {
            assert!(h.iter().all(|m| finite(m.as_slice())), "{x:?}");
        }
        let stiffnesses =
            [robot.try_stiffness(&x, &tau, &k), robot.try_screw_stiffness(&x, &tau, &k)];
        for m in stiffnesses.into_iter().flatten() {
            assert!(finite(m.as_slice()), "{x:?}");
        }
        for method in [Method::MinNorm, Method::WeightedPseudoInverse, Method::MinMax] {
            if let Ok(t) =
                distribute(robot, &x, &Vector3::new(1.0, -2.0, 5.0), method).map(|d| d.tau)
            {
                assert!(finite(t.as_slice()), "{x:?} {method:?}");
            }
        }
    }
    println!("{count} platform poses: {ok} ok");
    ok
}

#[test]
fn checked_pose_evaluation_never_leaks_non_finite_numbers() {
    assert!(soak_pose(&R1, 3) > 0);
    assert!(soak_pose(&R2, 4) > 0);
}
