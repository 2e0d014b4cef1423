//! Property tests of the generated kinematics over random geometries and poses.
//!
//! The robots are `Param3` (elbows left, right, left) and `Param4` (left, right, right, left) of
//! `src/robots.rs`, whose geometry is read at run time, so one compiled robot covers every random
//! geometry and both elbow sides. Each case draws the pose first and then places every chain
//! around it: lengths `a_i, b_i ∈ [100, 300]` mm, the interior angle `ψ_i` with
//! `|sin ψ_i| ≥ 0.21`, and the base at the distance `D_i = sqrt(a² + b² − 2ab cos ψ_i)` from the
//! pose (inside the chain's annulus `|a_i − b_i| ≤ D_i ≤ a_i + b_i`) in a random direction. Since
//! `|r_i| = a_i |sin ψ_i|`, every case is reachable with `min |r_i| / a_i ≥ 0.2` by construction:
//! nothing is rejected. Poses lie in the box `[−100, 100]²` mm and bases within 600 mm of them.
//!
//! Note that `|r_i| ≥ 0.2 a_i` still allows poses about 1 mm from the edge of a chain's annulus
//! (`ψ_i` near 168°: `D_i ≈ a + b − ab(π − ψ)²/(2(a + b))`), where `θ_i` varies like the square
//! root of that distance. That distance, not `|r_i|`, is the length on which the kinematics
//! varies, and it sets the finite-difference steps below.
//!
//! Checked per case: `J` against central differences of `inverse_kinematics` and `H` against
//! central differences of `jacobian`; the generated code against the expression interpreter
//! (`ExprPool::eval` of `Kinematics::build` of the same declaration, parameters bound to the
//! same numbers); the geometric identities of docs/model.md §3; and `kinegen::testing::check_derivatives`.

use std::f64::consts::PI;

use kinegen::nalgebra::{SMatrix, SVector, Vector2};
use kinegen::ParallelRobot;
use kinegen_codegen::internals::front::derive as attr;
use kinegen_codegen::internals::kinematics::Kinematics;
use kinegen_tests::robots::{Param3, Param4};
use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;

/// 256 cases unless `PROPTEST_CASES` asks for more; failures are saved to
/// `tests/proptest-regressions/kinematics_prop.txt` (commit that file).
fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: Some(Box::new(FileFailurePersistence::Direct(
            "proptest-regressions/kinematics_prop.txt",
        ))),
        ..ProptestConfig::with_cases(ProptestConfig::default().cases.max(256))
    }
}

/// One random robot (as the fields of `Param3`/`Param4`) and a reachable pose.
#[derive(Clone, Debug)]
struct Case<const N: usize> {
    base: [[f64; 2]; N],
    a: [f64; N],
    b: [f64; N],
    x: [f64; 2],
}

impl<const N: usize> Case<N> {
    fn pose(&self) -> Vector2<f64> {
        Vector2::from(self.x)
    }
}

/// The smallest `|sin ψ|` drawn; `min |r_i| / a_i ≥ 0.2` with a margin for rounding.
const MIN_SIN_PSI: f64 = 0.21;

/// How far inside every annulus (mm) the cases for `kinegen::testing::check_derivatives` stay.
const CHECK_MARGIN: f64 = 25.0;

/// Random cases; every chain's base is at least `margin` mm inside its annulus (`margin = 0`: the
/// whole reachable set allowed by `|sin ψ| ≥ 0.21`).
fn case<const N: usize>(margin: f64) -> impl Strategy<Value = Case<N>> {
    let chain = (100.0..300.0f64, 100.0..300.0f64).prop_flat_map(move |(a, b)| {
        // ψ for a base-to-pose distance D: cos ψ = (a² + b² − D²) / (2ab).
        let psi_at = |d: f64| ((a * a + b * b - d * d) / (2.0 * a * b)).clamp(-1.0, 1.0).acos();
        let lo = MIN_SIN_PSI.asin().max(psi_at((a - b).abs() + margin));
        let hi = (PI - MIN_SIN_PSI.asin()).min(psi_at(a + b - margin));
        (Just(a), Just(b), lo..hi, -PI..PI)
    });
    let pose = [-100.0..100.0f64, -100.0..100.0f64];
    (proptest::array::uniform::<_, N>(chain), pose).prop_map(|(chains, x)| {
        let mut case = Case { base: [[0.0; 2]; N], a: [0.0; N], b: [0.0; N], x };
        for (i, (a, b, psi, dir)) in chains.into_iter().enumerate() {
            // Law of cosines: the base-to-pose distance that makes the interior angle ψ.
            let d = (a * a + b * b - 2.0 * a * b * psi.cos()).sqrt();
            case.base[i] = [x[0] - d * dir.cos(), x[1] - d * dir.sin()];
            case.a[i] = a;
            case.b[i] = b;
        }
        case
    })
}

impl From<&Case<3>> for Param3 {
    fn from(c: &Case<3>) -> Self {
        Param3 { base: c.base, a: c.a, b: c.b }
    }
}

impl From<&Case<4>> for Param4 {
    fn from(c: &Case<4>) -> Self {
        Param4 { base: c.base, a: c.a, b: c.b }
    }
}

// ---------------------------------------------------------------------------------------------
// J and H against central differences.

/// `a` reduced to `(−π, π]`, for differences of angles.
fn wrap(a: f64) -> f64 {
    a - 2.0 * PI * (a / (2.0 * PI)).round()
}

/// The worst relative errors of `J` and `H` against central differences, each chain relative to
/// its own largest entry (`|J_i| = 1/|r_i|`), so a small row is held to the same standard.
///
/// Step `h = 1e-4 · δ` with `δ` the distance from `x` to the nearest annulus edge of any chain
/// ([`boundary_distance`], at least about 1.1 mm here): near an edge `θ_i` behaves like `sqrt`
/// of that distance, so `δ` is the length `L` of the truncation estimate, and the truncation
/// error of a central difference is about `(h/δ)² = 1e-8` relative. Rounding: `θ` (about π) and
/// `J` carry absolute errors of a few ε times their size; divided by `2h` that is at most
/// `ε · |r_i| / h ≈ 2.2e-16 · 300 / 1.1e-4 ≈ 6e-10` relative. (A step scaled by `min |r_i|`
/// instead is 20 times too long near an edge, and its error reached 6e-6.) Measured over 8000
/// cases, the worst relative errors were 4e-9 (J) and 1.2e-8 (H), so `TOL_FD = 1e-7`, ten times
/// stricter than the 1e-6 the issue asks for, still fails only on a real disagreement.
fn central_difference_errors<R: ParallelRobot<N, 2>, const N: usize>(
    robot: &R,
    x: &Vector2<f64>,
) -> (f64, f64) {
    let h = 1e-4 * boundary_distance(robot, x);
    let j = robot.jacobian(x);
    let hess = robot.hessian(x);
    let (mut j_err, mut h_err) = (0.0f64, 0.0f64);
    for k in 0..2 {
        let mut step = Vector2::zeros();
        step[k] = h;
        let (xp, xm) = (x + step, x - step);
        let dtheta = (robot.inverse_kinematics(&xp) - robot.inverse_kinematics(&xm)).map(wrap)
            / (xp[k] - xm[k]);
        let dj = (robot.jacobian(&xp) - robot.jacobian(&xm)) / (xp[k] - xm[k]);
        for i in 0..N {
            let j_scale = j.row(i).amax();
            let h_scale = (0..2).map(|s| hess[s].row(i).amax()).fold(0.0, f64::max);
            j_err = j_err.max((j[(i, k)] - dtheta[i]).abs() / j_scale);
            for p in 0..2 {
                h_err = h_err.max((hess[k][(i, p)] - dj[(i, p)]).abs() / h_scale);
            }
        }
    }
    (j_err, h_err)
}

const TOL_FD: f64 = 1e-7;

/// The distance (mm) from `x` to the nearest edge of any chain's annulus
/// `|a_i − b_i| ≤ |C − A_i| ≤ a_i + b_i`, where that chain becomes singular.
fn boundary_distance<R: ParallelRobot<N, 2>, const N: usize>(robot: &R, x: &Vector2<f64>) -> f64 {
    robot
        .chains()
        .iter()
        .map(|c| {
            let d = (x - Vector2::from(c.base)).norm();
            (d - (c.proximal - c.distal).abs()).min(c.proximal + c.distal - d)
        })
        .fold(f64::INFINITY, f64::min)
}

// ---------------------------------------------------------------------------------------------
// Generated code against the interpreter.

/// The model of a struct declared in `src/robots.rs`, parsed from the very source the derive
/// compiled, and its symbolic quantities.
fn kinematics(name: &str) -> Kinematics {
    let file = syn::parse_file(include_str!("../../../src/robots.rs")).expect("robots.rs parses");
    let item = file
        .items
        .into_iter()
        .find_map(|item| match item {
            syn::Item::Struct(s) if s.ident == name => Some(s),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no `{name}` in src/robots.rs"));
    let input: syn::DeriveInput =
        syn::parse2(quote::ToTokens::into_token_stream(item)).expect("a struct is a derive input");
    let model = attr::parse_robot(&input).expect("the declaration is valid");
    Kinematics::build(&model)
}

// The model holds the user's tokens, which cannot cross threads: one graph per test thread.
fn param3_kinematics() -> &'static Kinematics {
    thread_local!(static K: &'static Kinematics = Box::leak(Box::new(kinematics("Param3"))));
    K.with(|k| *k)
}

fn param4_kinematics() -> &'static Kinematics {
    thread_local!(static K: &'static Kinematics = Box::leak(Box::new(kinematics("Param4"))));
    K.with(|k| *k)
}

/// A value of a runtime-parameter source (`self.a[0]`, `(self.base[1])[0]`, ...).
enum Field<'a> {
    SelfValue,
    Points(&'a [[f64; 2]]),
    Numbers(&'a [f64]),
    Point([f64; 2]),
    Number(f64),
}

/// Evaluates a parameter source, as the generated code would, on a case's fields.
fn read_source<'a, const N: usize>(e: &syn::Expr, c: &'a Case<N>) -> Field<'a> {
    let index = |e: &syn::Expr| match e {
        syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(i), .. }) => {
            i.base10_parse::<usize>().expect("index")
        }
        other => panic!("unsupported index `{}`", quote::quote!(#other)),
    };
    match e {
        syn::Expr::Paren(p) => read_source(&p.expr, c),
        syn::Expr::Path(p) if p.path.is_ident("self") => Field::SelfValue,
        syn::Expr::Field(f) => {
            let syn::Member::Named(name) = &f.member else { panic!("unnamed field") };
            match (read_source(&f.base, c), name.to_string().as_str()) {
                (Field::SelfValue, "base") => Field::Points(&c.base),
                (Field::SelfValue, "a") => Field::Numbers(&c.a),
                (Field::SelfValue, "b") => Field::Numbers(&c.b),
                (_, other) => panic!("unknown field `{other}`"),
            }
        }
        syn::Expr::Index(i) => match read_source(&i.expr, c) {
            Field::Points(p) => Field::Point(p[index(&i.index)]),
            Field::Numbers(v) => Field::Number(v[index(&i.index)]),
            Field::Point(p) => Field::Number(p[index(&i.index)]),
            _ => panic!("cannot index `{}`", quote::quote!(#i)),
        },
        other => panic!("unsupported source `{}`", quote::quote!(#other)),
    }
}

/// The symbol values for `k` at a case: `__x`, `__y` and every runtime parameter. Other symbols
/// of the graph (the torque and stiffness arguments of the statics methods) stay NaN, so a
/// kinematic quantity that depended on one would show up as non-finite.
fn symbol_values<const N: usize>(k: &Kinematics, c: &Case<N>) -> Vec<f64> {
    let mut values = vec![f64::NAN; k.pool.symbol_count()];
    for (id, v) in k.input.iter().zip(c.x) {
        values[k.pool.as_symbol(*id).expect("input symbol").index()] = v;
    }
    for (id, src) in &k.params {
        let src = src.text();
        let expr: syn::Expr = syn::parse_str(src).expect("parameter source parses");
        let Field::Number(v) = read_source(&expr, c) else { panic!("`{src}` is not a number") };
        values[k.pool.as_symbol(*id).expect("parameter symbol").index()] = v;
    }
    values
}

/// `|got − want| ≤ TOL_EXACT · scale`. The generated code and the interpreter evaluate the same
/// graph operation by operation; they differ only where lowering fused `a · (1/b)` into `a / b`
/// (one rounding instead of two), so the difference is a few ulps of each quantity, amplified at
/// most by the conditioning of the pose. Over 3000 cases the worst was 1.2e-15 of the scale (most
/// quantities agree bit for bit), so 1e-13 leaves a margin of 100.
const TOL_EXACT: f64 = 1e-13;

fn agree(what: &str, i: usize, got: f64, want: f64, scale: f64) -> Result<(), TestCaseError> {
    prop_assert!(want.is_finite(), "chain {}: {} interpreter value {}", i, what, want);
    prop_assert!(
        (got - want).abs() <= TOL_EXACT * scale,
        "chain {}: {} generated {} vs interpreter {} (scale {})",
        i,
        what,
        got,
        want,
        scale
    );
    Ok(())
}

fn matches_interpreter<R: ParallelRobot<N, 2>, const N: usize>(
    robot: &R,
    k: &Kinematics,
    c: &Case<N>,
) -> Result<(), TestCaseError> {
    let x = c.pose();
    let values = symbol_values(k, c);
    let max = k.chains.iter().flat_map(|ch| ch.hessian.iter().flatten()).max().copied();
    let all = k.pool.eval_all(max.expect("chains"), &values);
    let v = |id: kinegen_codegen::internals::expr::ExprId| all[id.index()];
    let (theta, b, s, r) = (
        robot.inverse_kinematics(&x),
        robot.passive_joints(&x),
        robot.distal_directions(&x),
        robot.moment_arms(&x),
    );
    let (phi, psi, j, h) =
        (robot.deviation_angles(&x), robot.link_angles(&x), robot.jacobian(&x), robot.hessian(&x));
    for (i, ch) in k.chains.iter().enumerate() {
        let len = c.a[i] + c.b[i];
        agree("θ", i, wrap(theta[i] - v(ch.theta)), 0.0, PI)?;
        agree("φ", i, wrap(phi[i] - v(ch.deviation)), 0.0, PI)?;
        agree("ψ", i, psi[i], v(ch.link_angle), PI)?;
        agree("r", i, r[i], v(ch.moment_arm), c.a[i])?;
        let j_scale = j.row(i).amax();
        let h_scale = (0..2).map(|s| h[s].row(i).amax()).fold(0.0, f64::max);
        for p in 0..2 {
            agree("B", i, b[i][p], v(ch.passive[p]), len)?;
            agree("s", i, s[i][p], v(ch.distal_direction[p]), 1.0)?;
            agree("J", i, j[(i, p)], v(ch.jacobian_row[p]), j_scale)?;
            for (hk, symbolic) in h.iter().zip(&ch.hessian) {
                agree("H", i, hk[(i, p)], v(symbolic[p]), h_scale)?;
            }
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Geometric identities of docs/model.md §3.

fn cross(u: SVector<f64, 2>, v: SVector<f64, 2>) -> f64 {
    u.x * v.y - u.y * v.x
}

/// Relative tolerance of identities between generated quantities: each is a few dozen roundings
/// of numbers up to about 700 mm (poses and bases), about `ε · 700 / 100 ≈ 1.6e-15` of a link
/// length. They all held at 1e-14 over 3000 cases; 1e-12 leaves a margin of 100.
const TOL_IDENTITY: f64 = 1e-12;

fn geometry_identities<R: ParallelRobot<N, 2>, const N: usize>(
    robot: &R,
    c: &Case<N>,
) -> Result<(), TestCaseError> {
    let x = c.pose();
    let chains = robot.chains();
    let (theta, b, s, r) = (
        robot.inverse_kinematics(&x),
        robot.passive_joints(&x),
        robot.distal_directions(&x),
        robot.moment_arms(&x),
    );
    let (phi, psi, j) = (robot.deviation_angles(&x), robot.link_angles(&x), robot.jacobian(&x));
    let (j2, h2) = robot.jacobian_and_hessian(&x);
    let h = robot.hessian(&x);
    for (i, chain) in chains.iter().enumerate() {
        prop_assert_eq!(chain.base, c.base[i]);
        prop_assert_eq!((chain.proximal, chain.distal), (c.a[i], c.b[i]));
        let a = Vector2::from(chain.base);
        let (pa, pb) = (chain.proximal, chain.distal);
        let sigma = chain.elbow.sigma();
        let tol = TOL_IDENTITY * (pa + pb);
        let ab = b[i] - a;
        let bc = x - b[i];
        prop_assert!(
            (ab.norm() - pa).abs() <= tol,
            "chain {i}: |B − A| = {} ≠ a = {pa}",
            ab.norm()
        );
        prop_assert!(
            (bc.norm() - pb).abs() <= tol,
            "chain {i}: |C − B| = {} ≠ b = {pb}",
            bc.norm()
        );
        prop_assert!((s[i].norm() - 1.0).abs() <= TOL_IDENTITY, "chain {i}: |s| = {}", s[i].norm());
        prop_assert!((s[i] - bc / pb).amax() <= TOL_IDENTITY, "chain {i}: s ≠ (C − B)/b");
        // θ is the angle of B − A.
        let u = Vector2::new(theta[i].cos(), theta[i].sin());
        prop_assert!((ab - pa * u).amax() <= tol, "chain {i}: B − A ≠ a (cos θ, sin θ)");
        // The elbow side: B left of A → C for σ = +1.
        prop_assert!(sigma * cross(x - a, ab) > 0.0, "chain {i}: B on the wrong side");
        // r = cross(B − A, s), sign(r) = −σ, r = a sin φ, ψ = π − |φ|, and the construction's
        // min |r| / a ≥ 0.2.
        prop_assert!((r[i] - cross(ab, s[i])).abs() <= tol, "chain {i}: r ≠ cross(B − A, s)");
        prop_assert_eq!(r[i].signum(), -sigma, "chain {}: sign(r) = {} for σ = {}", i, r[i], sigma);
        prop_assert!((r[i] - pa * phi[i].sin()).abs() <= tol, "chain {i}: r ≠ a sin φ");
        prop_assert!(
            (psi[i] - (PI - phi[i].abs())).abs() <= TOL_IDENTITY * PI,
            "chain {i}: ψ ≠ π − |φ|"
        );
        prop_assert!(r[i].abs() >= 0.2 * pa, "chain {i}: |r| / a = {} < 0.2", r[i].abs() / pa);
        // J_i = s_iᵀ / r_i.
        let j_scale = j.row(i).amax();
        for p in 0..2 {
            prop_assert!(
                (j[(i, p)] - s[i][p] / r[i]).abs() <= TOL_IDENTITY * j_scale,
                "chain {i}: J ≠ s/r"
            );
        }
        // H[k][(i, p)] = H[p][(i, k)] holds by construction (one derivative per symmetric pair
        // is generated and mirrored); kinematics/symmetry.rs checks the premise with both orders.
    }
    // The combined body gives what the separate ones give.
    let close =
        |p: &SMatrix<f64, N, 2>, q: &SMatrix<f64, N, 2>| (p - q).amax() <= TOL_IDENTITY * p.amax();
    prop_assert!(close(&j, &j2), "jacobian_and_hessian's J differs from jacobian");
    prop_assert!(close(&h[0], &h2[0]) && close(&h[1], &h2[1]), "jacobian_and_hessian's H differs");
    Ok(())
}

// ---------------------------------------------------------------------------------------------

fn derivatives<R: ParallelRobot<N, 2>, const N: usize>(
    robot: &R,
    c: &Case<N>,
) -> Result<(), TestCaseError> {
    let (j_err, h_err) = central_difference_errors(robot, &c.pose());
    prop_assert!(j_err <= TOL_FD, "J vs central differences of θ: relative {j_err:e}");
    prop_assert!(h_err <= TOL_FD, "H vs central differences of J: relative {h_err:e}");
    Ok(())
}

/// The runtime's one-line check for users agrees.
fn runtime_check<R: ParallelRobot<N, 2>, const N: usize>(
    robot: &R,
    c: &Case<N>,
) -> Result<(), TestCaseError> {
    let report = kinegen::testing::check_derivatives(robot, &[c.pose()]);
    prop_assert!(report.worst() < 1e-6, "{:?}", report);
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn param3_derivatives_match_central_differences(c in case::<3>(0.0)) {
        derivatives(&Param3::from(&c), &c)?;
    }

    #[test]
    fn param4_derivatives_match_central_differences(c in case::<4>(0.0)) {
        derivatives(&Param4::from(&c), &c)?;
    }

    #[test]
    fn param3_generated_code_matches_interpreter(c in case::<3>(0.0)) {
        matches_interpreter(&Param3::from(&c), param3_kinematics(), &c)?;
    }

    #[test]
    fn param4_generated_code_matches_interpreter(c in case::<4>(0.0)) {
        matches_interpreter(&Param4::from(&c), param4_kinematics(), &c)?;
    }

    #[test]
    fn param3_geometry_identities(c in case::<3>(0.0)) {
        geometry_identities(&Param3::from(&c), &c)?;
    }

    #[test]
    fn param4_geometry_identities(c in case::<4>(0.0)) {
        geometry_identities(&Param4::from(&c), &c)?;
    }

    /// `check_derivatives` chooses each chain's step from its distance to the annulus edge and
    /// compares only the error beyond the stencil's own bound, so it passes here with a wide
    /// margin at least `CHECK_MARGIN` mm inside every annulus...
    #[test]
    fn param3_check_derivatives_agrees(c in case::<3>(CHECK_MARGIN)) {
        runtime_check(&Param3::from(&c), &c)?;
    }

    #[test]
    fn param4_check_derivatives_agrees(c in case::<4>(CHECK_MARGIN)) {
        runtime_check(&Param4::from(&c), &c)?;
    }

    /// ... and within a few mm of an annulus edge, which `|r_i| ≥ 0.2 a_i` allows: there a fixed
    /// step once gave truncation errors of 1e-3; `check_derivatives` now scales its step by the
    /// distance to the edge.
    #[test]
    fn param3_check_derivatives_agrees_near_the_edge(c in case::<3>(0.0)) {
        runtime_check(&Param3::from(&c), &c)?;
    }

    #[test]
    fn param4_check_derivatives_agrees_near_the_edge(c in case::<4>(0.0)) {
        runtime_check(&Param4::from(&c), &c)?;
    }
}
