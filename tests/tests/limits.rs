//! The ratings, wrench-capability, preload and stiffness-shaping API of
//! `kinegen::distribution` (docs/model.md §11), against oracles written here:
//!
//! - [`rated_min_max`] and [`preloaded`] against vertex enumeration of their linear programmes
//!   on a pivoting parametrisation of `Jᵀτ = W` (`limits_support::oracle`), on random `J`
//!   (3–5 chains, both tasks, near-parallel rows, `N = M`), ratings, signs and preloads,
//!   infeasible cases included: the same optimum, the same verdict, and on infeasible cases
//!   the same cause, preload scale and load margin;
//! - the inradii against dense direction scans, and the polygons against the zonotope built
//!   from its generators and against the oracle's membership;
//! - [`stiffest`] against fine scans (one-dimensional null space) and sampling of the
//!   admissible polytope's vertices and interior (two-dimensional null space);
//! - typed errors, never a panic, on invalid input.
//!
//! Contract tolerances (the brief of this API): every result satisfies `Jᵀτ = W` with each
//! component within `1e-9 (‖W‖ + Σ_i |τ_i| ‖J_i‖)`, and every bound to `1e-9 τmax_i`; optima
//! agree with the oracle to a relative `1e-8`.
//!
//! Case counts: `KINEGEN_CASES` (default 10,000 per soaked function, split over the chain
//! counts and tasks; see `limits_support::cases`).

mod limits_support;

use kinegen::distribution::__at_jacobian::preload as preloaded;
use kinegen::distribution::kernel::{
    rated_min_max, utilisation, wrench_inradius, wrench_inradius_at_moment, wrench_polygon,
    wrench_polygon_at_moment,
};
use kinegen::distribution::{
    DistributionError, Infeasibility, Limits, StiffnessTarget, WrenchPolygon,
};
use kinegen::nalgebra::{Const, Matrix2, Matrix3, SMatrix, SVector, Vector2, Vector3};
use kinegen::reference::{R0, R1, R2};
use kinegen::task::TaskDim;
use kinegen::ParallelRobot;
use kinegen_tests::robots::{Param4, PoseParam4, PoseParam5};
use kinegen_tests::sample::{self, PoseChainSeed, SplitMix};
use limits_support::{balanced, case, cases, oracle, stiffest, util, within, Affine, Case, Spec};
use simba::simd::{SimdValue, WideF64x4};

/// The oracle's verdict on a case, where it is clear.
#[derive(Copy, Clone, Debug, PartialEq)]
enum Verdict {
    Feasible,
    Infeasible,
    /// Within `1e-9` of a boundary of feasibility: either answer is right.
    Ambiguous,
}

/// Where a decision's quantity is this close to its threshold, the case is ambiguous: the
/// runtime's own slack (`1e-12 τmax`) and the oracle's (`1e-10`) may round it either way.
const MARGIN: f64 = 1e-9;

fn describe<const N: usize, const M: usize>(c: &Case<N, M>) -> String {
    format!(
        "J = {:?}, W = {:?}, τmax = {:?}, preload = {:?}",
        c.j.as_slice(),
        c.w.as_slice(),
        c.spec.tau_max.as_slice(),
        c.spec.preload.map(|(s, p)| (s.as_slice().to_vec(), p.as_slice().to_vec()))
    )
}

fn rated_soak<const N: usize, const M: usize>(seed: u64, count: usize)
where
    Const<M>: TaskDim,
{
    let mut rng = SplitMix(seed);
    for n in 0..count {
        let c = case::<N, M>(&mut rng);
        let got = rated_min_max(&c.j, &c.w, &c.spec.tau_max);
        let (want, _) = oracle::rated(&c.aff, &c.spec);
        let ctx = || format!("rated_min_max {N}×{M}, case {n}: {}", describe(&c));
        if let Err(e) = balanced(&c.j, &got.tau, &c.w) {
            panic!("{}: {e}", ctx());
        }
        let u = util(&got.tau, &c.spec.tau_max);
        assert!(
            (got.utilisation - u).abs() <= 1e-14 * u,
            "{}: utilisation {} of τ {u}",
            ctx(),
            got.utilisation
        );
        assert_eq!(utilisation(&got.tau, &c.spec.tau_max), u, "{}", ctx());
        assert!(
            (got.utilisation - want).abs() <= 1e-8 * want,
            "{}: u = {} but the oracle's optimum is {want}",
            ctx(),
            got.utilisation
        );
        if want == 0.0 {
            assert_eq!(got.utilisation, 0.0, "{}", ctx());
            assert_eq!(got.margin(), f64::INFINITY, "{}", ctx());
        } else {
            assert!(
                (got.margin() * want - 1.0).abs() <= 1e-8,
                "{}: margin {}",
                ctx(),
                got.margin()
            );
        }
    }
}

#[test]
fn rated_min_max_matches_the_lp_3x2() {
    rated_soak::<3, 2>(1, cases() / 5);
}

#[test]
fn rated_min_max_matches_the_lp_4x2() {
    rated_soak::<4, 2>(2, cases() / 5);
}

#[test]
fn rated_min_max_matches_the_lp_5x2() {
    rated_soak::<5, 2>(3, cases() / 5);
}

#[test]
fn rated_min_max_matches_the_lp_4x3() {
    rated_soak::<4, 3>(4, cases() / 5);
}

#[test]
fn rated_min_max_matches_the_lp_5x3() {
    rated_soak::<5, 3>(5, cases() / 5);
}

#[test]
fn rated_min_max_matches_the_lp_square() {
    rated_soak::<2, 2>(6, cases() / 20);
    rated_soak::<3, 3>(7, cases() / 20);
}

/// Loads on the boundary of the wrench capability next to the vertex where the edges of two
/// near-parallel generators meet: `τ_i = ±τmax_i` except `τ_p = ±τmax_p (1 − η)`,
/// `η = 10^U(−10, −5)`, for `p` of the near-parallel pair, times `c = U(0.2, 2)`. There the
/// dual optima of the two rows tie to rounding, and the optimum's torques along the pair are
/// fixed only by the load's last bits.
fn rated_boundary_soak<const N: usize, const M: usize>(seed: u64, count: usize)
where
    Const<M>: TaskDim,
{
    let mut rng = SplitMix(seed);
    let mut failures = Failures::default();
    for n in 0..count {
        let j = loop {
            let j = limits_support::random_j::<N, M>(&mut rng);
            if near_parallel_pair(&j).is_some() {
                break j;
            }
        };
        let (p, _) = near_parallel_pair(&j).unwrap();
        let m = limits_support::ratings::<N>(&mut rng);
        let eta = 10f64.powf(rng.range(-10.0, -5.0));
        let c = rng.range(0.2, 2.0);
        let tau = SVector::<f64, N>::from_fn(|i, _| {
            limits_support::pm(&mut rng) * m[i] * c * if i == p { 1.0 - eta } else { 1.0 }
        });
        let w = j.transpose() * tau;
        let got = rated_min_max(&j, &w, &m);
        let want = rated_u(&j, &m, &w);
        let ctx = format!(
            "case {n}: J = {:?}, W = {:?}, τmax = {:?}",
            j.as_slice(),
            w.as_slice(),
            m.as_slice()
        );
        if let Err(e) = balanced(&j, &got.tau, &w) {
            failures.record("unbalanced", format!("{ctx}: {e}"));
        } else if (got.utilisation - want).abs() > 1e-8 * want {
            failures.record(
                "not the optimum",
                format!(
                    "{ctx}: u = {} but u* = {want} (relative {:e})",
                    got.utilisation,
                    got.utilisation / want - 1.0
                ),
            );
        }
    }
    failures.check(&format!("rated_min_max {N}×{M} at the boundary"), count);
}

/// The first pair of rows within `1e-4` (sine of the angle) of parallel.
fn near_parallel_pair<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
) -> Option<(usize, usize)> {
    for a in 0..N {
        for b in a + 1..N {
            let (u, v) = (j.row(a).normalize(), j.row(b).normalize());
            let cos = u.dot(&v).abs().min(1.0);
            if (1.0 - cos * cos).sqrt() < 1e-4 {
                return Some((a, b));
            }
        }
    }
    None
}

#[test]
fn rated_min_max_at_the_boundary_3x2() {
    rated_boundary_soak::<3, 2>(31, cases() / 20);
}

#[test]
fn rated_min_max_at_the_boundary_5x2() {
    rated_boundary_soak::<5, 2>(32, cases() / 20);
}

#[test]
fn rated_min_max_at_the_boundary_4x3() {
    rated_boundary_soak::<4, 3>(33, cases() / 20);
}

#[test]
fn rated_min_max_at_the_boundary_5x3() {
    rated_boundary_soak::<5, 3>(34, cases() / 20);
}

/// What a soak of [`preloaded`] met.
#[derive(Default, Debug)]
struct Tally {
    feasible: usize,
    preload: usize,
    ratings: usize,
    both: usize,
    ambiguous: usize,
}

/// The failures of a soak, by kind: the count and the first few cases of each, so that one
/// failing kind does not hide another.
#[derive(Default)]
struct Failures(std::collections::BTreeMap<String, (usize, Vec<String>)>);

impl Failures {
    fn record(&mut self, kind: &str, message: String) {
        let entry = self.0.entry(kind.to_string()).or_default();
        entry.0 += 1;
        if entry.1.len() < 3 {
            entry.1.push(message);
        }
    }

    fn check(self, what: &str, count: usize) {
        if self.0.is_empty() {
            return;
        }
        let mut report = format!("{what}: failures in {count} cases\n");
        for (kind, (n, examples)) in &self.0 {
            report += &format!("- {kind}: {n} cases, e.g.\n");
            for e in examples {
                report += &format!("    {e}\n");
            }
        }
        panic!("{report}");
    }
}

/// Checks one case of [`preloaded`] against the oracle; `Err((kind, message))` on a failure.
fn check_preloaded<const N: usize, const M: usize>(
    c: &Case<N, M>,
    tally: &mut Tally,
) -> Result<(), (&'static str, String)>
where
    Const<M>: TaskDim,
{
    let got = preloaded(&c.j, &c.w, &c.limits());
    let (u_rated, _) = oracle::rated(&c.aff, &c.spec);
    let best = oracle::preloaded(&c.aff, &c.spec);
    let sigma = c.spec.preload.map(|_| oracle::preload_margin(&c.j, &c.w, &c.spec));
    let preload_clear = sigma.is_none_or(|s| s.abs() > MARGIN);
    let verdict = match best {
        Some((u, _)) if u <= 1.0 - MARGIN && preload_clear => Verdict::Feasible,
        Some((u, _)) if u >= 1.0 + MARGIN => Verdict::Infeasible,
        None if sigma.is_some_and(|s| s < -MARGIN) => Verdict::Infeasible,
        _ => Verdict::Ambiguous,
    };
    let oracle_says = format!("oracle: u* = {best:?}, σ = {sigma:?}, rated u* = {u_rated}");
    let fail = |kind: &'static str, m: String| Err((kind, format!("{m}; {oracle_says}")));
    match verdict {
        Verdict::Feasible => tally.feasible += 1,
        Verdict::Ambiguous => tally.ambiguous += 1,
        Verdict::Infeasible => {}
    }
    match &got {
        Ok(r) => {
            if verdict == Verdict::Infeasible {
                return fail("Ok on an infeasible case", format!("{r:?}"));
            }
            if let Err(e) = balanced(&c.j, &r.tau, &c.w) {
                return fail("unbalanced", e);
            }
            if let Err(e) = within(&r.tau, &c.spec) {
                return fail("out of bounds", e);
            }
            let u = util(&r.tau, &c.spec.tau_max);
            if (r.utilisation - u).abs() > 1e-14 * u {
                return fail("wrong utilisation field", format!("{} for τ of {u}", r.utilisation));
            }
            let Some((want, _)) = best else {
                return fail("Ok with an infeasible preload", format!("{r:?}"));
            };
            if (r.utilisation - want).abs() > 1e-8 * want {
                return fail("not the least utilisation", format!("u = {}", r.utilisation));
            }
        }
        Err(DistributionError::Infeasible { cause, preload_scale, load_margin }) => {
            if verdict == Verdict::Feasible {
                return fail("Infeasible on a feasible case", format!("{got:?}"));
            }
            let margin_ok = if u_rated == 0.0 {
                *load_margin == f64::INFINITY
            } else {
                (load_margin * u_rated - 1.0).abs() <= 1e-8
            };
            if !margin_ok {
                return fail("wrong load margin", format!("{got:?}"));
            }
            // The scale must be at least the exact one and at most the one the bounds'
            // tolerance (1e-9 τmax) allows: where the admissible set is thin, that tolerance
            // moves α by far more than 1e-9.
            let (exact, relaxed) = match c.spec.preload {
                Some(_) => (
                    oracle::preload_scale(&c.aff, &c.spec, 0.0),
                    oracle::preload_scale(&c.aff, &c.spec, 1e-9),
                ),
                None => (0.0, 0.0),
            };
            if *preload_scale < exact - 1e-8 || *preload_scale > relaxed + 1e-8 {
                return fail(
                    "wrong preload scale",
                    format!("{got:?}, oracle α = {exact} (with the tolerance {relaxed})"),
                );
            }
            let want_cause = match sigma {
                Some(s) if s < 0.0 => Infeasibility::Preload,
                _ if u_rated > 1.0 => Infeasibility::Ratings,
                _ => Infeasibility::PreloadAndRatings,
            };
            let cause_clear =
                preload_clear && (sigma.is_some_and(|s| s < 0.0) || (u_rated - 1.0).abs() > MARGIN);
            if cause_clear && *cause != want_cause {
                return fail("wrong cause", format!("{got:?}, oracle {want_cause:?}"));
            }
            if verdict == Verdict::Infeasible && cause_clear {
                match cause {
                    Infeasibility::Preload => tally.preload += 1,
                    Infeasibility::Ratings => tally.ratings += 1,
                    Infeasibility::PreloadAndRatings => tally.both += 1,
                }
            }
        }
        Err(e) => return fail("unexpected error", format!("{e:?} ({verdict:?})")),
    }
    Ok(())
}

fn preloaded_soak<const N: usize, const M: usize>(seed: u64, count: usize) -> Tally
where
    Const<M>: TaskDim,
{
    let mut rng = SplitMix(seed);
    let mut tally = Tally::default();
    let mut failures = Failures::default();
    for n in 0..count {
        let c = case::<N, M>(&mut rng);
        if let Err((kind, m)) = check_preloaded(&c, &mut tally) {
            failures.record(kind, format!("case {n}: {m}; {}", describe(&c)));
        }
    }
    eprintln!("preloaded {N}×{M}: {tally:?}");
    failures.check(&format!("preloaded {N}×{M}"), count);
    tally
}

/// Cases at the edge of feasibility: the ratings of a random case rescaled so that the
/// oracle's least utilisation under the preload becomes `1 + δ`, `δ = ±10^U(−8, −3)` (the
/// least utilisation scales with `1/τmax`): feasible by a hair or infeasible by a hair, so the
/// verdict is decided at the bounds' tolerance and every `Ok` has tight bounds.
fn preloaded_edge_soak<const N: usize, const M: usize>(seed: u64, count: usize)
where
    Const<M>: TaskDim,
{
    let mut rng = SplitMix(seed);
    let mut tally = Tally::default();
    let mut failures = Failures::default();
    let mut n = 0;
    while n < count {
        let mut c = case::<N, M>(&mut rng);
        if c.spec.preload.is_none() {
            continue;
        }
        let Some((u, _)) = oracle::preloaded(&c.aff, &c.spec) else { continue };
        if !(u > 0.0 && u < 10.0) {
            continue;
        }
        n += 1;
        let delta = 10f64.powf(rng.range(-8.0, -3.0)) * limits_support::pm(&mut rng);
        c.spec.tau_max *= u / (1.0 + delta);
        if let Err((kind, m)) = check_preloaded(&c, &mut tally) {
            failures.record(kind, format!("case {n} (δ = {delta:e}): {m}; {}", describe(&c)));
        }
    }
    eprintln!("preloaded {N}×{M} at the edge: {tally:?}");
    failures.check(&format!("preloaded {N}×{M} at the edge"), count);
    let infeasible = tally.preload + tally.ratings + tally.both;
    assert!(tally.feasible > count / 4 && infeasible > count / 4, "{tally:?}");
}

#[test]
fn preloaded_at_the_edge_of_feasibility() {
    let n = cases() / 50;
    preloaded_edge_soak::<3, 2>(18, n);
    preloaded_edge_soak::<4, 3>(19, n);
    preloaded_edge_soak::<4, 2>(20, n);
    preloaded_edge_soak::<5, 3>(25, n);
}

/// Every bound tight at once: `τ₀` random, `W = Jᵀτ₀`, ratings `|τ₀|`, signs `sign τ₀` and
/// preloads `|τ₀|` on a random half of the chains. `τ₀` is admissible up to the rounding of
/// `W`, far inside the bounds' tolerance, so the answer is `Ok`, at utilisation 1.
fn tight_case<const N: usize, const M: usize>(rng: &mut SplitMix) -> Result<(), String>
where
    Const<M>: TaskDim,
{
    let j = limits_support::random_j::<N, M>(rng);
    let tau0 = SVector::<f64, N>::from_fn(|_, _| rng.range(10.0, 500.0) * limits_support::pm(rng));
    let w = j.transpose() * tau0;
    let m = tau0.abs();
    let signs = tau0.map(f64::signum);
    let pre =
        SVector::<f64, N>::from_fn(|i, _| if limits_support::coin(rng, 0.5) { m[i] } else { 0.0 });
    let spec = Spec { tau_max: m, preload: Some((signs, pre)) };
    let ctx =
        format!("J = {:?}, τ₀ = {:?}, preload {:?}", j.as_slice(), tau0.as_slice(), pre.as_slice());
    let r = preloaded(&j, &w, &Limits::new(m).with_preload(signs, pre))
        .map_err(|e| format!("{e:?}; {ctx}"))?;
    balanced(&j, &r.tau, &w)
        .and_then(|_| within(&r.tau, &spec))
        .map_err(|e| format!("{e}; {ctx}"))?;
    if (r.utilisation - 1.0).abs() > 1e-8 && N == M {
        return Err(format!("u = {}; {ctx}", r.utilisation));
    }
    Ok(())
}

#[test]
fn preloaded_meets_tight_bounds() {
    let mut rng = SplitMix(26);
    let mut failures = Failures::default();
    for n in 0..400 {
        let r = match n % 5 {
            0 => tight_case::<2, 2>(&mut rng),
            1 => tight_case::<3, 2>(&mut rng),
            2 => tight_case::<4, 3>(&mut rng),
            3 => tight_case::<4, 2>(&mut rng),
            _ => tight_case::<5, 3>(&mut rng),
        };
        if let Err(e) = r {
            failures.record(["2×2", "3×2", "4×3", "4×2", "5×3"][n % 5], format!("case {n}: {e}"));
        }
    }
    failures.check("tight bounds", 400);
}

/// Every verdict must have been exercised (at the default count or more).
fn covered(t: &Tally, count: usize, needs_both: bool) {
    if count < 400 {
        return;
    }
    assert!(t.feasible > count / 20, "{t:?}");
    assert!(t.preload > 0 && t.ratings > 0, "{t:?}");
    if needs_both {
        assert!(t.both > 0, "{t:?}");
    }
    // Ambiguous: within MARGIN of a boundary (zero loads with zero preloads among them).
    assert!(t.ambiguous <= count / 50, "{t:?}");
}

// The split of the cases: the wide problems (two or three null-space dimensions) cost the
// runtime's simplex (about a millisecond a solve in the debug profile) and the oracle's
// enumeration the most, so they get fewer: 35 + 12 + 5 + 30 + 8 + 10 = 100 %.

#[test]
fn preloaded_matches_the_lp_3x2() {
    let n = cases() * 35 / 100;
    covered(&preloaded_soak::<3, 2>(11, n), n, true);
}

#[test]
fn preloaded_matches_the_lp_4x2() {
    let n = cases() * 12 / 100;
    covered(&preloaded_soak::<4, 2>(12, n), n, true);
}

#[test]
fn preloaded_matches_the_lp_5x2() {
    let n = cases() * 5 / 100;
    covered(&preloaded_soak::<5, 2>(13, n), n, true);
}

#[test]
fn preloaded_matches_the_lp_4x3() {
    let n = cases() * 30 / 100;
    covered(&preloaded_soak::<4, 3>(14, n), n, true);
}

#[test]
fn preloaded_matches_the_lp_5x3() {
    let n = cases() * 8 / 100;
    covered(&preloaded_soak::<5, 3>(15, n), n, true);
}

#[test]
fn preloaded_matches_the_lp_square() {
    let n = cases() / 20;
    covered(&preloaded_soak::<2, 2>(16, n), n, false);
    covered(&preloaded_soak::<3, 3>(17, n), n, false);
}

// ---------------------------------------------------------------------------------------------
// Reproducers

/// `J` (column-major) and the rest of a failing case of the soak.
fn reproducer<const N: usize>(
    j: &[f64],
    w: &[f64],
    tau_max: &[f64],
    signs: &[f64],
    torque: &[f64],
) -> Case<N, 2> {
    let j = SMatrix::<f64, N, 2>::from_column_slice(j);
    let w = Vector2::from_column_slice(w);
    let spec = Spec {
        tau_max: SVector::from_column_slice(tau_max),
        preload: Some((SVector::from_column_slice(signs), SVector::from_column_slice(torque))),
    };
    Case { j, w, spec, aff: Affine::new(&j, &w).unwrap() }
}

/// Bug: with a null space of two or more dimensions, `preloaded` returns `SolverFailed` on
/// ordinary, well-conditioned cases (about 0.5 % of the 4×2 soak, 3 % of the 5×2 one), feasible
/// and infeasible. microlp reports "constraint 4 spans 5.5e19": the runtime's null-space basis
/// (Gram–Schmidt on the projector's columns) has entries of `~1e-17` where it is exactly zero
/// (at the earlier pivots), and those reach the simplex's rows as coefficients next to ones of
/// order `1/τmax`. Feasible here (the oracle's least utilisation is 0.72).
#[test]
fn preloaded_two_dimensional_null_space_feasible_reproducer() {
    let c = reproducer::<5>(
        &[
            -0.0008779449789961854,
            -4.6243678751673516e-5,
            0.0019127288661949845,
            0.0026605200993733494,
            0.012239679829512698,
            0.003735376518944152,
            -0.004167542125627766,
            0.0024949994880049137,
            -0.0005409663754030518,
            0.005613666507962421,
        ],
        &[-0.5481853790484267, 0.3154903049724019],
        &[
            244.82580145280377,
            79.90225543710618,
            407.08527655619736,
            79.41184136867946,
            77.56510032809685,
        ],
        &[-1.0, -1.0, 1.0, -1.0, -1.0],
        &[
            3.7497715497381803,
            28.616075817109984,
            139.1172401164721,
            16.017101850653383,
            15.685590783157426,
        ],
    );
    let (want, _) = oracle::preloaded(&c.aff, &c.spec).unwrap();
    assert!(want < 0.73, "the case is feasible with room: u* = {want}");
    let r = preloaded(&c.j, &c.w, &c.limits()).expect("a feasible case");
    balanced(&c.j, &r.tau, &c.w).unwrap();
    within(&r.tau, &c.spec).unwrap();
    assert!((r.utilisation - want).abs() <= 1e-8 * want, "{} vs {want}", r.utilisation);
}

/// The same bug on an infeasible case: the preload's signs cannot be met at all (the oracle's
/// margin is −1.48), so the answer is `Infeasible { cause: Preload, preload_scale: 0, .. }`.
#[test]
fn preloaded_two_dimensional_null_space_infeasible_reproducer() {
    let c = reproducer::<4>(
        &[
            -0.002401269685326761,
            0.0004787244471298694,
            0.0011794908050291638,
            0.003765548524670505,
            0.006362604849660978,
            0.008159488929562182,
            -0.003125277402080428,
            0.0036118727079631724,
        ],
        &[1.4682511613176588, -21.157627267095567],
        &[744.2268584412132, 561.7064943457876, 2289.253967144978, 589.2600839484143],
        &[-1.0, 1.0, 1.0, 1.0],
        &[332.93736255828236, 202.91863501954367, 399.90454726065184, 36.63873913187645],
    );
    assert!(oracle::preload_margin(&c.j, &c.w, &c.spec) < -1.0);
    let (u_rated, _) = oracle::rated(&c.aff, &c.spec);
    match preloaded(&c.j, &c.w, &c.limits()) {
        Err(DistributionError::Infeasible { cause, preload_scale, load_margin }) => {
            assert_eq!(cause, Infeasibility::Preload);
            assert_eq!(preload_scale, 0.0);
            assert!((load_margin * u_rated - 1.0).abs() <= 1e-8);
        }
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// Wrench capability: inradii and polygons

/// `h(v) = Σ_i τmax_i |J_i · v|`, the support function of the point task's zonotope.
fn support<const N: usize>(j: &SMatrix<f64, N, 2>, m: &SVector<f64, N>, v: &Vector2<f64>) -> f64 {
    (0..N).map(|i| m[i] * (j[(i, 0)] * v.x + j[(i, 1)] * v.y).abs()).sum()
}

/// The oracle's rated optimum for a load (the membership test of `Z`: `u* ≤ 1`).
fn rated_u<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    m: &SVector<f64, N>,
    w: &SVector<f64, M>,
) -> f64 {
    let aff = Affine::new(j, w).expect("full rank");
    oracle::rated(&aff, &Spec { tau_max: *m, preload: None }).0
}

fn inradius_scan<const N: usize>(rng: &mut SplitMix, cases: usize, directions: usize) {
    for n in 0..cases {
        let mut j = limits_support::random_j::<N, 2>(rng);
        let m = limits_support::ratings::<N>(rng);
        if N > 2 && limits_support::coin(rng, 0.1) {
            // A row of zeros adds no edge and no force.
            j.set_row(limits_support::below(rng, N), &SMatrix::<f64, 1, 2>::zeros());
        }
        let ctx = format!("{N}×2 case {n}: J = {:?}, τmax = {:?}", j.as_slice(), m.as_slice());
        let rho = wrench_inradius(&j, &m);
        // h is π-periodic: scan [0, π).
        let step = std::f64::consts::PI / directions as f64;
        let scan = (0..directions)
            .map(|k| {
                support(&j, &m, &Vector2::new((k as f64 * step).cos(), (k as f64 * step).sin()))
            })
            .fold(f64::INFINITY, f64::min);
        // |dh/dθ| ≤ Σ τmax_i |J_i|, and the minimiser is within step/2 of a scanned direction.
        let lipschitz: f64 = (0..N).map(|i| m[i] * j.row(i).norm()).sum();
        assert!(rho <= scan * (1.0 + 1e-12), "{ctx}: ρ = {rho} above the scan's {scan}");
        assert!(rho >= scan - lipschitz * step / 2.0, "{ctx}: ρ = {rho} below the scan's {scan}");
        // h is concave between the directions where some J_i · v changes sign, so its minimum
        // is at one of them: the worst direction, found here without the closed form's formula.
        let worst = (0..N)
            .filter(|&i| j.row(i).norm() > 0.0)
            .map(|i| Vector2::new(-j[(i, 1)], j[(i, 0)]).normalize())
            .min_by(|a, b| support(&j, &m, a).total_cmp(&support(&j, &m, b)))
            .unwrap();
        assert!((support(&j, &m, &worst) - rho).abs() <= 1e-12 * rho, "{ctx}: ρ = {rho}");
        let f = worst * rho;
        let u = rated_min_max(&j, &f, &m).utilisation;
        assert!((u - 1.0).abs() <= 1e-9, "{ctx}: rated_min_max(ρ v) has u = {u}");
        assert!((rated_u(&j, &m, &f) - 1.0).abs() <= 1e-9, "{ctx}: the oracle's u*(ρ v) ≠ 1");
        // Every force of magnitude ρ is held.
        for k in 0..16 {
            let a = rng.range(0.0, std::f64::consts::TAU) + k as f64;
            let f = Vector2::new(a.cos(), a.sin()) * rho;
            let u = rated_min_max(&j, &f, &m).utilisation;
            assert!(u <= 1.0 + 1e-9, "{ctx}: a force of ρ along {a} rad needs u = {u}");
        }
    }
}

#[test]
fn wrench_inradius_matches_a_direction_scan() {
    let mut rng = SplitMix(21);
    // A dense scan (2·10⁴ directions over the half turn) on a few cases per chain count.
    inradius_scan::<2>(&mut rng, 10, 20_000);
    inradius_scan::<3>(&mut rng, 40, 20_000);
    inradius_scan::<4>(&mut rng, 40, 20_000);
    inradius_scan::<5>(&mut rng, 40, 20_000);
}

/// The pose task's ray scan: `min over 2π of the largest r with (r v, mz) ∈ Z`, by the
/// oracle's LP, against `wrench_inradius_at_moment`. The distance from the origin to the
/// boundary of a convex set around it is the least ray length, and near the nearest edge's
/// foot `r(θ) = ρ / cos(θ − θ*)`: the scan's minimum is in `[ρ, ρ / cos(step/2)]`.
fn slice_scan<const N: usize>(
    rng: &mut SplitMix,
    cases: usize,
    directions: usize,
) -> (usize, usize) {
    let (mut inside, mut outside) = (0, 0);
    let step = std::f64::consts::TAU / directions as f64;
    for n in 0..cases {
        let j = limits_support::random_j::<N, 3>(rng);
        let m = limits_support::ratings::<N>(rng);
        let reach: f64 = (0..N).map(|i| m[i] * j[(i, 2)].abs()).sum();
        let mz =
            reach * rng.range(-1.0, 1.0) * if limits_support::coin(rng, 0.2) { 0.0 } else { 1.0 };
        let ctx =
            format!("{N}×3 case {n}: J = {:?}, τmax = {:?}, mz = {mz}", j.as_slice(), m.as_slice());
        let rho = wrench_inradius_at_moment(&j, &m, mz);
        let u0 = rated_u(&j, &m, &Vector3::new(0.0, 0.0, mz));
        if u0 > 1.0 + 1e-9 {
            assert_eq!(rho, 0.0, "{ctx}: the origin is outside the slice (u* = {u0})");
            outside += 1;
            continue;
        }
        if u0 > 1.0 - 1e-9 {
            continue; // on the boundary
        }
        inside += 1;
        let mut least = f64::INFINITY;
        let phase = rng.range(0.0, step);
        for k in 0..directions {
            let a = phase + k as f64 * step;
            let r = oracle::ray(&j, &m, [a.cos(), a.sin()], mz)
                .unwrap_or_else(|| panic!("{ctx}: no ray"));
            assert!(r >= rho * (1.0 - 1e-9), "{ctx}: along {a} rad only {r} is held, ρ = {rho}");
            least = least.min(r);
        }
        assert!(
            least <= rho / (step / 2.0).cos() * (1.0 + 1e-9),
            "{ctx}: ρ = {rho}, but the scan's least ray is {least}"
        );
    }
    (inside, outside)
}

#[test]
fn wrench_inradius_at_moment_matches_a_ray_scan() {
    let mut rng = SplitMix(22);
    // Dense (10⁴ directions) on a few cases, coarse (90) on many.
    slice_scan::<4>(&mut rng, 2, 10_000);
    slice_scan::<5>(&mut rng, 1, 10_000);
    let mut tally = (0, 0);
    for (i, o) in [
        slice_scan::<3>(&mut rng, 100, 90),
        slice_scan::<4>(&mut rng, 80, 90),
        slice_scan::<5>(&mut rng, 40, 90),
    ] {
        tally = (tally.0 + i, tally.1 + o);
    }
    assert!(tally.0 > 50 && tally.1 > 20, "origin inside / outside: {tally:?}");
}

/// `[0, 2π)` polar angle.
fn polar(v: &Vector2<f64>) -> f64 {
    let a = v.y.atan2(v.x);
    if a < 0.0 {
        a + std::f64::consts::TAU
    } else {
        a
    }
}

/// Counter-clockwise (every turn left or straight, positive area) and starting at the smallest
/// polar angle.
fn check_order(p: &WrenchPolygon, size: f64, ctx: &str) {
    let v = p.vertices();
    let n = v.len();
    assert!(n >= 3, "{ctx}: {n} vertices");
    for k in 0..n {
        let (a, b, c) = (v[k], v[(k + 1) % n], v[(k + 2) % n]);
        let turn = (b - a).perp(&(c - b));
        assert!(
            turn >= -1e-12 * size * size,
            "{ctx}: a right turn at vertex {}: {v:?}",
            (k + 1) % n
        );
    }
    assert!(p.area() > 0.0, "{ctx}: area {}", p.area());
    let first = polar(&v[0]);
    assert!(
        v.iter().all(|w| polar(w) >= first),
        "{ctx}: the first vertex is not at the smallest angle: {v:?}"
    );
}

/// The zonotope `Σ_i [−g_i, g_i]`, `g_i = τmax_i J_i`, from its generators: its vertex in a
/// direction `n` is `Σ_i sign(g_i · n) g_i`, and the vertices are those of the directions
/// between consecutive critical angles (where some `g_i · n` vanishes).
fn zonotope<const N: usize>(j: &SMatrix<f64, N, 2>, m: &SVector<f64, N>) -> Vec<Vector2<f64>> {
    let g: Vec<Vector2<f64>> = (0..N).map(|i| Vector2::new(j[(i, 0)], j[(i, 1)]) * m[i]).collect();
    let mut critical: Vec<f64> = g
        .iter()
        .filter(|g| g.norm() > 0.0)
        .flat_map(|g| {
            let a = polar(&Vector2::new(-g.y, g.x));
            [a, (a + std::f64::consts::PI) % std::f64::consts::TAU]
        })
        .collect();
    critical.sort_by(f64::total_cmp);
    let k = critical.len();
    (0..k)
        .map(|i| {
            let (a, b) = (
                critical[i],
                if i + 1 < k { critical[i + 1] } else { critical[0] + std::f64::consts::TAU },
            );
            let mid = (a + b) / 2.0;
            let n = Vector2::new(mid.cos(), mid.sin());
            g.iter().map(|g| *g * g.dot(&n).signum()).sum()
        })
        .collect()
}

/// The distance from `w` to the boundary of the polygon with vertices `v` (in order).
fn boundary_distance(w: &Vector2<f64>, v: &[Vector2<f64>]) -> f64 {
    (0..v.len())
        .map(|k| {
            let (a, b) = (v[k], v[(k + 1) % v.len()]);
            let e = b - a;
            let t = ((w - a).dot(&e) / e.norm_squared()).clamp(0.0, 1.0);
            (w - (a + e * t)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The angle (rad) between the edges that meet at vertex `k`.
fn turn_angle(v: &[Vector2<f64>], k: usize) -> f64 {
    let n = v.len();
    let (a, b) = (v[k] - v[(k + n - 1) % n], v[(k + 1) % n] - v[k]);
    a.perp(&b).atan2(a.dot(&b)).abs()
}

fn polygon_case<const N: usize>(rng: &mut SplitMix) -> Result<(), (&'static str, String)> {
    let j = limits_support::random_j::<N, 2>(rng);
    let m = limits_support::ratings::<N>(rng);
    let ctx = format!("J = {:?}, τmax = {:?}", j.as_slice(), m.as_slice());
    let p = wrench_polygon(&j, &m);
    let v = p.vertices();
    let size = v.iter().map(|v| v.norm()).fold(0.0, f64::max);
    check_order(&p, size, &ctx);
    if v.len() > 2 * N {
        return Err(("polygon", format!("{} vertices; {ctx}", v.len())));
    }
    let want = zonotope(&j, &m);
    for (k, w) in v.iter().enumerate() {
        let uo = rated_u(&j, &m, w);
        if (uo - 1.0).abs() > 1e-9 {
            return Err(("vertex off the boundary", format!("vertex {w:?} has u* = {uo}; {ctx}")));
        }
        let u = rated_min_max(&j, w, &m).utilisation;
        if (u - 1.0).abs() > 1e-9 {
            return Err((
                "rated_min_max at a vertex",
                format!("vertex {w:?} has u = {u}, oracle {uo}; {ctx}"),
            ));
        }
        // Symmetric and the zonotope as sets, to 1e-9 of its size.
        if boundary_distance(&-w, v) > 1e-9 * size {
            return Err((
                "polygon",
                format!("−{w:?} is not on the boundary (no central symmetry); {ctx}"),
            ));
        }
        if boundary_distance(w, &want) > 1e-9 * size {
            return Err(("polygon", format!("{w:?} is not on the zonotope {want:?}; {ctx}")));
        }
        // Vertex by vertex where the edges meeting there determine it: two edges at an angle
        // δ fix their intersection along them only to ε/δ.
        let near = |a: &Vector2<f64>, set: &[Vector2<f64>]| {
            set.iter().any(|b| (a - b).norm() <= 1e-9 * size)
        };
        if turn_angle(v, k) > 1e-4 && !(near(&-w, v) && near(w, &want)) {
            return Err(("polygon", format!("vertex {w:?} is not a vertex of the zonotope {want:?} or its mirror is missing; {ctx}")));
        }
    }
    for w in &want {
        if boundary_distance(w, v) > 1e-9 * size {
            return Err((
                "polygon",
                format!("the zonotope's vertex {w:?} is off the polygon {v:?}; {ctx}"),
            ));
        }
    }
    let g = |i: usize| Vector2::new(j[(i, 0)], j[(i, 1)]) * m[i];
    let area: f64 = (0..N)
        .flat_map(|a| (a + 1..N).map(move |b| (a, b)))
        .map(|(a, b)| 4.0 * g(a).perp(&g(b)).abs())
        .sum();
    if (p.area() - area).abs() > 1e-9 * area {
        return Err(("polygon", format!("area {} vs {area}; {ctx}", p.area())));
    }
    let rho = wrench_inradius(&j, &m);
    if (p.inradius() - rho).abs() > 1e-9 * rho {
        return Err(("polygon", format!("inradius {} vs {rho}; {ctx}", p.inradius())));
    }
    for _ in 0..20 {
        let a = rng.range(0.0, std::f64::consts::TAU);
        let f = Vector2::new(a.cos(), a.sin()) * size * rng.range(0.0, 1.3);
        let uo = rated_u(&j, &m, &f);
        if (uo - 1.0).abs() > 1e-6 && p.contains(&f) != (uo < 1.0) {
            return Err((
                "polygon",
                format!("contains({f:?}) = {} with u* = {uo}; {ctx}", p.contains(&f)),
            ));
        }
    }
    Ok(())
}

#[test]
fn wrench_polygon_is_the_zonotope() {
    let mut rng = SplitMix(23);
    let mut failures = Failures::default();
    for n in 0..400 {
        let r = match n % 4 {
            0 => polygon_case::<2>(&mut rng),
            1 => polygon_case::<3>(&mut rng),
            2 => polygon_case::<4>(&mut rng),
            _ => polygon_case::<5>(&mut rng),
        };
        if let Err((kind, e)) = r {
            failures.record(kind, format!("case {n}: {e}"));
        }
    }
    failures.check("wrench_polygon", 400);
}

/// One slice: `Ok(k)` with `k` 0 (empty), 1 (origin outside), 2 (origin inside), 3 (skipped).
fn slice_case<const N: usize>(rng: &mut SplitMix) -> Result<usize, String> {
    let j = limits_support::random_j::<N, 3>(rng);
    let m = limits_support::ratings::<N>(rng);
    // The largest moment of Z (its support in the direction of M_z).
    let reach: f64 = (0..N).map(|i| m[i] * j[(i, 2)].abs()).sum();
    // A third of the slices near the top of Z, where the facets with normals close to M_z
    // (rows with little moment) bound them.
    let mz = if limits_support::coin(rng, 0.3) {
        reach * (1.0 - 10f64.powf(rng.range(-5.0, -1.0))) * limits_support::pm(rng)
    } else {
        reach * rng.range(-1.15, 1.15)
    };
    let ctx = format!("J = {:?}, τmax = {:?}, mz = {mz}", j.as_slice(), m.as_slice());
    let p = wrench_polygon_at_moment(&j, &m, mz);
    let rho = wrench_inradius_at_moment(&j, &m, mz);
    if mz.abs() > reach * (1.0 + 1e-9) {
        if !p.is_empty() || rho != 0.0 {
            return Err(format!(
                "no force goes with this moment, but {:?}, ρ = {rho}; {ctx}",
                p.vertices()
            ));
        }
        return Ok(0);
    }
    if mz.abs() > reach * (1.0 - 1e-6) {
        return Ok(3); // a sliver at the top of Z
    }
    if p.is_empty() {
        return Err(format!("empty, but |mz| < {reach}; {ctx}"));
    }
    let v = p.vertices();
    let size = v.iter().map(|v| v.norm()).fold(0.0, f64::max);
    check_order(&p, size, &ctx);
    for w in v {
        let uo = rated_u(&j, &m, &Vector3::new(w.x, w.y, mz));
        if (uo - 1.0).abs() > 1e-9 {
            return Err(format!("vertex {w:?} has u* = {uo}; {ctx}"));
        }
    }
    let u0 = rated_u(&j, &m, &Vector3::new(0.0, 0.0, mz));
    let seen = if u0 > 1.0 + 1e-9 {
        if p.inradius() != 0.0 || rho != 0.0 {
            return Err(format!(
                "the origin is outside, but inradii {} and {rho}; {ctx}",
                p.inradius()
            ));
        }
        1
    } else if u0 < 1.0 - 1e-9 {
        if (p.inradius() - rho).abs() > 1e-9 * size.max(rho) {
            return Err(format!("inradius {} vs {rho}; {ctx}", p.inradius()));
        }
        2
    } else {
        3
    };
    let centre = v.iter().sum::<Vector2<f64>>() / v.len() as f64;
    for _ in 0..20 {
        let a = rng.range(0.0, std::f64::consts::TAU);
        let f = centre + Vector2::new(a.cos(), a.sin()) * size * rng.range(0.0, 1.5);
        let uo = rated_u(&j, &m, &Vector3::new(f.x, f.y, mz));
        if (uo - 1.0).abs() > 1e-6 && p.contains(&f) != (uo < 1.0) {
            return Err(format!("contains({f:?}) = {} with u* = {uo}; {ctx}", p.contains(&f)));
        }
    }
    Ok(seen)
}

#[test]
fn wrench_polygon_at_moment_is_the_slice() {
    let mut rng = SplitMix(24);
    let mut failures = Failures::default();
    let mut seen = [0; 4];
    for n in 0..450 {
        let r = match n % 3 {
            0 => slice_case::<3>(&mut rng),
            1 => slice_case::<4>(&mut rng),
            _ => slice_case::<5>(&mut rng),
        };
        match r {
            Ok(k) => seen[k] += 1,
            Err(e) => failures.record("slice", format!("case {n}: {e}")),
        }
    }
    failures.check("wrench_polygon_at_moment", 450);
    assert!(
        seen[..3].iter().all(|&s| s >= 20),
        "empty / origin outside / inside / skipped: {seen:?}"
    );
}

/// Bug: rows 1 and 2 are `~1e-7` from parallel and the load sits where their dual vertices
/// tie to rounding; `rated_min_max` (the plain `min_max` here: the ratings are equal) saturates
/// the wrong one and returns `u = 1.24941278`, `2.9e-8` above the optimum `1.24941274` that
/// `min_max_value` itself reports and the oracle's torques (balanced) reach.
#[test]
fn rated_min_max_near_parallel_tie_reproducer() {
    let j = SMatrix::<f64, 3, 2>::from_column_slice(&[
        -0.03684228135383472,
        -0.0018804834477832257,
        0.0013698543373662985,
        0.023384946465233664,
        0.0038548270615777025,
        -0.0028080821977393526,
    ]);
    let w = Vector2::new(14.370685363425867, -9.399539254601937);
    let m = SVector::<f64, 3>::repeat(307.9265263770974);
    let aff = Affine::new(&j, &w).unwrap();
    let (want, tau) = oracle::rated(&aff, &Spec { tau_max: m, preload: None });
    balanced(&j, &tau, &w).unwrap();
    assert_eq!(util(&tau, &m), want);
    let got = rated_min_max(&j, &w, &m);
    balanced(&j, &got.tau, &w).unwrap();
    assert!(
        (got.utilisation - want).abs() <= 1e-8 * want,
        "u = {} but u* = {want}",
        got.utilisation
    );
}

// ---------------------------------------------------------------------------------------------
// stiffest

/// `λ_min` of a symmetric matrix: the 2×2 closed form, nalgebra's eigensolver for 3×3.
fn lambda_min<const M: usize>(k: &SMatrix<f64, M, M>) -> f64 {
    if M == 2 {
        let (a, b, c) = (k[(0, 0)], k[(0, 1)], k[(1, 1)]);
        (a + c) / 2.0 - ((a - c) / 2.0).hypot(b)
    } else {
        Matrix3::from_fn(|r, c| k[(r, c)]).symmetric_eigenvalues().min()
    }
}

/// `λ_min` of a symmetric 3×3 matrix without an eigensolver, to check nalgebra's (which the
/// runtime uses too): the largest `λ` with `K − λI` positive definite (Sylvester's leading
/// minors), by bisection between Gershgorin's bound and the least diagonal entry.
fn lambda_min_bisected(k: &Matrix3<f64>) -> f64 {
    // Positive definiteness from the pivots of an LDLᵀ factorisation of K − l I (Sylvester's
    // criterion in the form that stays accurate where eigenvalues nearly coincide, as they do at
    // the stiffest torques: the minors themselves lose ε‖K‖³ / (gap products) there).
    let definite = |l: f64| {
        let a = |r: usize, c: usize| k[(r, c)] - if r == c { l } else { 0.0 };
        let d1 = a(0, 0);
        let l10 = a(1, 0) / d1;
        let l20 = a(2, 0) / d1;
        let d2 = a(1, 1) - l10 * a(1, 0);
        let l21 = (a(2, 1) - l20 * a(1, 0)) / d2;
        let d3 = a(2, 2) - l20 * a(2, 0) - l21 * l21 * d2;
        d1 > 0.0 && d2 > 0.0 && d3 > 0.0
    };
    let mut lo = (0..3)
        .map(|r| k[(r, r)] - (0..3).filter(|&c| c != r).map(|c| k[(r, c)].abs()).sum::<f64>())
        .fold(f64::INFINITY, f64::min);
    let mut hi = (0..3).map(|r| k[(r, r)]).fold(f64::INFINITY, f64::min);
    for _ in 0..200 {
        let mid = (lo + hi) / 2.0;
        if mid <= lo || mid >= hi {
            break;
        }
        if definite(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo + hi) / 2.0
}

/// The objective of a target, evaluated here from `K`.
fn objective<const M: usize>(
    target: &StiffnessTarget<M>,
    d: &SMatrix<f64, M, M>,
    k: &SMatrix<f64, M, M>,
) -> f64 {
    match target {
        StiffnessTarget::Direction(v) => (v.transpose() * k * v)[0],
        _ => lambda_min(&(d * k * d)),
    }
}

/// One pose and load of a stiffness test: the robot's `J`, the limits and the oracle's
/// parametrisation, plus `K` as an affine function of the oracle's coordinates `t`
/// (`K(τ) = Jᵀ diag(k) J + Σ τ_i ∂J_iᵀ/∂x` is affine in `τ`, checked at a random point).
struct StiffCase<const N: usize, const M: usize> {
    x: SVector<f64, M>,
    w: SVector<f64, M>,
    k: SVector<f64, N>,
    spec: Spec<N>,
    aff: Affine<N>,
    j: SMatrix<f64, N, M>,
    /// `D = diag(1, 1, 1/L)` of the scaled target, `L = rms_i |P_i − C|`; the identity for
    /// the point task.
    d_scaled: SMatrix<f64, M, M>,
    k0: SMatrix<f64, M, M>,
    dk: [SMatrix<f64, M, M>; 3],
}

impl<const N: usize, const M: usize> StiffCase<N, M> {
    fn limits(&self) -> Limits<N> {
        let l = Limits::new(self.spec.tau_max);
        match self.spec.preload {
            Some((s, p)) => l.with_preload(s, p),
            None => l,
        }
    }

    fn stiffness_at(&self, t: &oracle::Point) -> SMatrix<f64, M, M> {
        let mut k = self.k0;
        for (dk, tc) in self.dk.iter().zip(t).take(self.aff.d) {
            k += dk * *tc;
        }
        k
    }

    /// `D` of a target.
    fn d(&self, target: &StiffnessTarget<M>) -> SMatrix<f64, M, M> {
        match target {
            StiffnessTarget::ScaledMinEigenvalue => self.d_scaled,
            _ => SMatrix::identity(),
        }
    }
}

/// A random pose's case, `None` if the pose is rejected (reach, conditioning).
fn stiff_case<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    x: SVector<f64, M>,
    rng: &mut SplitMix,
) -> Option<StiffCase<N, M>>
where
    Const<M>: TaskDim,
{
    robot.check_pose(&x).ok()?;
    let j = robot.jacobian(&x);
    if limits_support::cond(&j) > 1e3 {
        return None;
    }
    // Actuator stiffnesses from soft (the torques' term of K dominates) to stiff, equal one
    // time in two (near a symmetric pose, K's smallest eigenvalues then nearly tie, and the
    // optimum is inside the admissible set).
    let base = 10f64.powf(rng.range(0.5, 4.0));
    let equal = limits_support::coin(rng, 0.5);
    let k = SVector::<f64, N>::from_fn(|_, _| {
        if equal {
            base
        } else {
            base * 10f64.powf(rng.range(-0.3, 0.3))
        }
    });
    let tau_max = limits_support::ratings::<N>(rng);
    let dir = limits_support::load_direction::<M>(rng);
    let aff = Affine::new(&j, &dir)?;
    let (u1, _) = oracle::rated(&aff, &Spec { tau_max, preload: None });
    let w = dir * (rng.range(0.05, 0.5) / u1);
    let aff = Affine::new(&j, &w)?;
    let roll = rng.unit();
    let preload = if roll < 0.3 {
        None
    } else {
        // The signs of a random internal force (for d = 1 either pattern), or random signs
        // one time in six (mostly infeasible).
        let signs = if roll < 0.85 {
            let t: [f64; 3] = std::array::from_fn(|_| rng.range(-1.0, 1.0));
            let n = SVector::<f64, N>::from_fn(|i, _| (0..aff.d).map(|c| aff.b[i][c] * t[c]).sum());
            n.map(|v| if v < 0.0 { -1.0 } else { 1.0 })
        } else {
            SVector::from_fn(|_, _| limits_support::pm(rng))
        };
        Some((signs, SVector::from_fn(|i, _| rng.range(0.0, 0.15) * tau_max[i])))
    };
    let length = if M == 3 {
        let p = robot.attachment_points(&x);
        let square: f64 = (0..N).map(|i| (p[i][0] - x[0]).powi(2) + (p[i][1] - x[1]).powi(2)).sum();
        (square / N as f64).sqrt()
    } else {
        1.0
    };
    let d_scaled = SMatrix::<f64, M, M>::from_fn(|r, c| match (r == c, r) {
        (false, _) => 0.0,
        (true, 2) => 1.0 / length,
        (true, _) => 1.0,
    });
    let zero = [0.0; oracle::MAXV];
    let k0 = robot.stiffness(&x, &aff.tau(&zero), &k);
    let dk = std::array::from_fn(|c| {
        if c < aff.d {
            let mut e = zero;
            e[c] = 1.0;
            robot.stiffness(&x, &aff.tau(&e), &k) - k0
        } else {
            SMatrix::zeros()
        }
    });
    let case = StiffCase { x, w, k, spec: Spec { tau_max, preload }, aff, j, d_scaled, k0, dk };
    let mut t = zero;
    for v in t.iter_mut().take(case.aff.d) {
        *v = rng.range(-1.0, 1.0) * tau_max.max();
    }
    let direct = robot.stiffness(&x, &case.aff.tau(&t), &k);
    let err = (direct - case.stiffness_at(&t)).norm();
    assert!(err <= 1e-12 * direct.norm().max(k0.norm()), "K is not affine in τ: {err:e}");
    Some(case)
}

/// The best admissible value this test finds for `target`, and the scale `|D K D|` (times
/// `|v|²` for a direction) for the tolerance: a scan of `scan` points (`d = 1`) or sampling
/// (`d = 2`: the vertices of the admissible polygon, random convex combinations of them and
/// a `scan × scan` grid), refined by a search of its own. `None` if the oracle finds no
/// admissible torques.
fn best_sampled<const N: usize, const M: usize>(
    c: &StiffCase<N, M>,
    target: &StiffnessTarget<M>,
    rng: &mut SplitMix,
    scan: usize,
) -> Option<(f64, f64, bool)> {
    let d = c.d(target);
    let set = oracle::admissible_set(&c.aff, &c.spec);
    let f = |t: &oracle::Point| objective(target, &d, &c.stiffness_at(t));
    let weight = match target {
        StiffnessTarget::Direction(v) => v.norm_squared(),
        _ => 1.0,
    };
    let size = |t: &oracle::Point| (d * c.stiffness_at(t) * d).norm() * weight;
    let vertices = set.vertices();
    if vertices.is_empty() {
        return None;
    }
    let mut best = (f64::NEG_INFINITY, vertices[0]);
    for t in &vertices {
        let v = f(t);
        if v > best.0 {
            best = (v, *t);
        }
    }
    let consider = |t: oracle::Point, best: &mut (f64, oracle::Point)| {
        if set.contains(&t) {
            let v = f(&t);
            if v > best.0 {
                *best = (v, t);
            }
        }
    };
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for t in &vertices {
        for k in 0..c.aff.d {
            lo[k] = lo[k].min(t[k]);
            hi[k] = hi[k].max(t[k]);
        }
    }
    let at = |a: f64, b: f64| {
        let mut t = [0.0; oracle::MAXV];
        t[0] = a;
        t[1] = b;
        t
    };
    if c.aff.d == 1 {
        let step = (hi[0] - lo[0]) / (scan - 1) as f64;
        // The scan on K(t) = K0 + t K1 entry by entry (the same arithmetic as `f`, cheaper).
        let (k0, k1) = (d * c.k0 * d, d * c.dk[0] * d);
        for i in 0..scan {
            let t = lo[0] + i as f64 * step;
            let v = match target {
                StiffnessTarget::Direction(v) => {
                    (v.transpose() * c.stiffness_at(&at(t, 0.0)) * v)[0]
                }
                _ if M == 2 => {
                    let e = |r: usize, q: usize| k0[(r, q)] + t * k1[(r, q)];
                    (e(0, 0) + e(1, 1)) / 2.0 - ((e(0, 0) - e(1, 1)) / 2.0).hypot(e(0, 1))
                }
                _ => f(&at(t, 0.0)),
            };
            if v > best.0 && set.contains(&at(t, 0.0)) {
                best = (v, at(t, 0.0));
            }
        }
        // Golden section around the best point: every objective is concave in t.
        let (mut a, mut b) = ((best.1[0] - step).max(lo[0]), (best.1[0] + step).min(hi[0]));
        let r = (5f64.sqrt() - 1.0) / 2.0;
        for _ in 0..80 {
            let (p, q) = (b - r * (b - a), a + r * (b - a));
            if f(&at(p, 0.0)) >= f(&at(q, 0.0)) {
                b = q;
            } else {
                a = p;
            }
        }
        consider(at((a + b) / 2.0, 0.0), &mut best);
    } else {
        let n = vertices.len();
        for _ in 0..300 {
            let pick: [oracle::Point; 3] =
                std::array::from_fn(|_| vertices[limits_support::below(rng, n)]);
            let wt: [f64; 3] = std::array::from_fn(|_| rng.unit());
            let sum: f64 = wt.iter().sum();
            let t = std::array::from_fn(|k| (0..3).map(|q| wt[q] * pick[q][k]).sum::<f64>() / sum);
            consider(t, &mut best);
        }
        for i in 0..=scan {
            for k in 0..=scan {
                let a = lo[0] + (hi[0] - lo[0]) * i as f64 / scan as f64;
                let b = lo[1] + (hi[1] - lo[1]) * k as f64 / scan as f64;
                consider(at(a, b), &mut best);
            }
        }
        // A compass search from the best sample, inside the polygon.
        let width = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let mut step = width / scan as f64;
        let dirs = [
            (1.0, 0.0),
            (-1.0, 0.0),
            (0.0, 1.0),
            (0.0, -1.0),
            (0.6, 0.8),
            (-0.6, -0.8),
            (0.8, -0.6),
            (-0.8, 0.6),
        ];
        while step > 1e-12 * width {
            let before = best.0;
            for (dx, dy) in dirs {
                consider(at(best.1[0] + dx * step, best.1[1] + dy * step), &mut best);
            }
            if best.0 <= before {
                step /= 2.0;
            }
        }
    }
    let scale = vertices.iter().map(size).fold(size(&best.1), f64::max);
    // Interior: away from every vertex of the admissible set, so only a search finds it.
    let width = (0..c.aff.d).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    let interior = vertices
        .iter()
        .all(|v| (0..c.aff.d).map(|k| (v[k] - best.1[k]).abs()).fold(0.0, f64::max) > 1e-6 * width);
    Some((best.0, scale, interior))
}

/// Checks `stiffest` on one case and target against the sampled optimum: admissible, balanced,
/// its `stiffness` the robot's `K` at its torques and its `value` the objective of that `K`
/// (both evaluated here), and `value ≥ best − tol · |K|`. `Ok(None)` for an infeasible case
/// (with the error `preloaded` gives), else `Ok(Some(interior))`: whether the sampled optimum
/// is inside the admissible set rather than at a vertex.
fn check_stiffest<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robot: &R,
    c: &StiffCase<N, M>,
    target: StiffnessTarget<M>,
    rng: &mut SplitMix,
    scan: usize,
    tol: f64,
) -> Result<Option<bool>, String>
where
    Const<M>: TaskDim,
{
    let got = stiffest(robot, &c.x, &c.w, &c.k, &c.limits(), target);
    let sampled = best_sampled(c, &target, rng, scan);
    let ctx = format!(
        "{target:?} at x = {:?}, W = {:?}, k = {:?}, τmax = {:?}, preload {:?}",
        c.x.as_slice(),
        c.w.as_slice(),
        c.k.as_slice(),
        c.spec.tau_max.as_slice(),
        c.spec.preload
    );
    let (r, (best, scale, interior)) = match (got, sampled) {
        (Ok(r), Some(s)) => (r, s),
        (Err(e), None) => {
            let want = preloaded(&c.j, &c.w, &c.limits());
            return if want == Err(e) {
                Ok(None)
            } else {
                Err(format!("{e:?}, but preloaded gives {want:?}; {ctx}"))
            };
        }
        (Ok(r), None) => {
            return Err(format!("{r:?}, but the oracle finds no admissible torques; {ctx}"))
        }
        (Err(e), Some(_)) => {
            return Err(format!("{e:?}, but the oracle finds admissible torques; {ctx}"))
        }
    };
    balanced(&c.j, &r.tau, &c.w).map_err(|e| format!("{e}; {ctx}"))?;
    within(&r.tau, &c.spec).map_err(|e| format!("{e}; {ctx}"))?;
    let k = robot.stiffness(&c.x, &r.tau, &c.k);
    if (r.stiffness - k).norm() > 1e-12 * k.norm() {
        return Err(format!("stiffness {} but K(τ) = {k}; {ctx}", r.stiffness));
    }
    let u = util(&r.tau, &c.spec.tau_max);
    if (r.utilisation - u).abs() > 1e-14 * u {
        return Err(format!("utilisation {} of τ {u}; {ctx}", r.utilisation));
    }
    let value = objective(&target, &c.d(&target), &k);
    if (r.value - value).abs() > 1e-12 * scale {
        return Err(format!("value {} but the objective of its K is {value}; {ctx}", r.value));
    }
    // The eigenvalue two ways: the 2×2 closed form against nalgebra's solver, nalgebra's 3×3
    // solver (the runtime's too) against a bisection.
    if !matches!(target, StiffnessTarget::Direction(_)) {
        let dkd = c.d(&target) * k * c.d(&target);
        let other = if M == 2 {
            Matrix2::from_fn(|p, q| dkd[(p, q)]).symmetric_eigenvalues().min()
        } else {
            lambda_min_bisected(&Matrix3::from_fn(|p, q| dkd[(p, q)]))
        };
        if (other - value).abs() > 1e-11 * scale {
            return Err(format!("λ_min {value} here, {other} the other way; {ctx}"));
        }
    }
    if r.value < best - tol * scale {
        let by = (best - r.value) / scale;
        return Err(format!(
            "value {} below the sampled {best} (by {by:e} of |K| = {scale:e}); {ctx}",
            r.value
        ));
    }
    Ok(Some(interior))
}

fn stiffest_soak<R: ParallelRobot<N, M>, const N: usize, const M: usize>(
    robots: impl Fn(&mut SplitMix) -> (R, SVector<f64, M>),
    seed: u64,
    count: usize,
    scan: usize,
    tol: f64,
    min_interior: usize,
) where
    Const<M>: TaskDim,
{
    let mut rng = SplitMix(seed);
    let mut failures = Failures::default();
    let (mut feasible, mut infeasible, mut interior, mut n) = (0, 0, 0, 0);
    while n < count {
        let (robot, x) = robots(&mut rng);
        let Some(c) = stiff_case::<R, N, M>(&robot, x, &mut rng) else { continue };
        n += 1;
        let v = SVector::<f64, M>::from_fn(|k, _| {
            rng.range(-1.0, 1.0) * if k == 2 { c.d_scaled[(2, 2)] } else { 1.0 }
        });
        let targets = [
            ("MinEigenvalue", StiffnessTarget::MinEigenvalue),
            ("ScaledMinEigenvalue", StiffnessTarget::ScaledMinEigenvalue),
            ("Direction", StiffnessTarget::Direction(v)),
        ];
        for (name, target) in targets {
            match check_stiffest(&robot, &c, target, &mut rng, scan, tol) {
                Ok(Some(inside)) => {
                    feasible += 1;
                    interior += usize::from(inside && name != "Direction");
                }
                Ok(None) => infeasible += 1,
                Err(e) => failures.record(name, format!("case {n}: {e}")),
            }
        }
        // Flat: a zero direction keeps the least-utilisation torques.
        let flat = stiffest(
            &robot,
            &c.x,
            &c.w,
            &c.k,
            &c.limits(),
            StiffnessTarget::Direction(SVector::zeros()),
        );
        let least = oracle::preloaded(&c.aff, &c.spec).filter(|(u, _)| *u < 1.0 - MARGIN);
        if let (Ok(r), Some((want, _))) = (flat, least) {
            if (r.utilisation - want).abs() > 1e-8 * want {
                failures.record(
                    "flat",
                    format!("case {n}: u = {} but the least is {want}", r.utilisation),
                );
            }
        }
    }
    eprintln!(
        "stiffest {N}×{M}: {feasible} feasible ({interior} eigenvalue optima inside the \
         admissible set), {infeasible} infeasible target runs"
    );
    failures.check(&format!("stiffest {N}×{M}"), count);
    assert!(feasible > count, "{feasible} feasible target runs in {count} cases");
    // The searches (root, golden section, cutting planes) are exercised only by interior optima.
    assert!(interior >= min_interior, "only {interior} interior optima in {count} cases");
}

/// R0 at random reachable points near its centroid (half of them within 5 mm, where `K` is
/// nearly isotropic): a one-dimensional null space, the 2×2
/// closed form, against a 4001-point scan refined by a golden section of its own. Tolerance `1e-10 |K|`: the maximiser is exact to
/// rounding (a root of a quadratic), and `K` and `λ_min` are evaluated to a few `ε |K|` here
/// and there.
#[test]
fn stiffest_r0_matches_a_fine_scan() {
    let robots = |rng: &mut SplitMix| {
        let reach = if limits_support::coin(rng, 0.5) { 5.0 } else { 90.0 };
        let (r, a) = (rng.range(0.0, reach), rng.range(0.0, std::f64::consts::TAU));
        (R0, R0::CENTROID + Vector2::new(a.cos(), a.sin()) * r)
    };
    stiffest_soak::<R0, 3, 2>(robots, 41, 120, 4001, 1e-10, 6);
}

/// R2 (four chains, pose task; half the poses near its symmetric home pose): a one-dimensional
/// null space, the runtime's golden-section
/// search to `1e-13` of the interval, against a 201-point scan refined by a golden section of
/// its own. Tolerance `1e-10 |K|`: the search's deficit is at most the slope times `1e-13` of
/// the width (a `1e-13` part of the objective's variation over the interval), plus rounding.
#[test]
fn stiffest_r2_matches_a_fine_scan() {
    let robots = |rng: &mut SplitMix| {
        let reach = if limits_support::coin(rng, 0.5) { 0.05 } else { 1.0 };
        let x = Vector3::new(
            rng.range(-30.0, 30.0) * reach,
            rng.range(-30.0, 30.0) * reach,
            rng.range(-0.15, 0.15) * reach,
        );
        (R2, x)
    };
    // On R2 the internal force moves K's eigenvalues together: the optimum is at an end of
    // the interval in every case seen, so the random robots below exercise the search.
    stiffest_soak::<R2, 4, 3>(robots, 42, 60, 201, 1e-10, 0);
}

/// Random four-chain pose robots: a one-dimensional null space where the optimum is often
/// inside the interval (the golden-section search), tolerance as for R2.
#[test]
fn stiffest_four_chain_pose_robots_match_a_fine_scan() {
    let robots = |rng: &mut SplitMix| {
        let x = Vector3::new(rng.range(-50.0, 50.0), rng.range(-50.0, 50.0), rng.range(-0.5, 0.5));
        let seeds: [PoseChainSeed; 4] = std::array::from_fn(|_| {
            (std::array::from_fn(|_| rng.unit()), [rng.unit(), rng.unit()])
        });
        let (base, a, b, c) = sample::place_pose(x, seeds);
        (PoseParam4 { base, a, b, c }, x)
    };
    stiffest_soak::<PoseParam4, 4, 3>(robots, 45, 80, 201, 1e-10, 10);
}

/// Random four-chain point robots: a two-dimensional null space, Kelley's cutting planes over
/// microlp. Tolerance `1e-9 |K|`, the accuracy the runtime documents for them; the samples are
/// exact evaluations at admissible points, so any sample above `value + tol` disproves the
/// optimum.
#[test]
fn stiffest_four_chain_point_robots_beat_sampling() {
    let robots = |rng: &mut SplitMix| {
        let c = Vector2::new(rng.range(-100.0, 100.0), rng.range(-100.0, 100.0));
        let seeds = std::array::from_fn(|_| std::array::from_fn(|_| rng.unit()));
        (sample::param4(c, seeds), c)
    };
    stiffest_soak::<Param4, 4, 2>(robots, 43, 25, 30, 1e-9, 4);
}

/// Random five-chain pose robots: a two-dimensional null space, as above.
#[test]
fn stiffest_five_chain_pose_robots_beat_sampling() {
    let robots = |rng: &mut SplitMix| {
        let x = Vector3::new(rng.range(-50.0, 50.0), rng.range(-50.0, 50.0), rng.range(-0.5, 0.5));
        let seeds: [PoseChainSeed; 5] = std::array::from_fn(|_| {
            (std::array::from_fn(|_| rng.unit()), [rng.unit(), rng.unit()])
        });
        let (base, a, b, c) = sample::place_pose(x, seeds);
        (PoseParam5 { base, a, b, c }, x)
    };
    stiffest_soak::<PoseParam5, 5, 3>(robots, 44, 20, 30, 1e-9, 3);
}

// ---------------------------------------------------------------------------------------------
// Edge cases

/// A well-conditioned 3×2 `J` (rows at 0°, 120° and 240°, lengths 1/200 mm⁻¹).
fn tri() -> SMatrix<f64, 3, 2> {
    SMatrix::from_fn(|i, k| {
        let a = i as f64 * std::f64::consts::TAU / 3.0;
        [a.cos(), a.sin()][k] / 200.0
    })
}

#[test]
fn invalid_limits_are_typed_errors() {
    let j = tri();
    let w = Vector2::new(0.1, -0.2);
    let ok = SVector::<f64, 3>::repeat(100.0);
    let signs = SVector::<f64, 3>::repeat(1.0);
    let pre = SVector::<f64, 3>::repeat(1.0);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut jb = j;
        jb[(1, 0)] = bad;
        assert_eq!(preloaded(&jb, &w, &Limits::new(ok)), Err(DistributionError::NonFiniteInput));
        let mut wb = w;
        wb[1] = bad;
        assert_eq!(preloaded(&j, &wb, &Limits::new(ok)), Err(DistributionError::NonFiniteInput));
    }
    for (chain, bad) in [(0, 0.0), (1, -1.0), (2, f64::NAN), (1, f64::INFINITY), (0, -0.0)] {
        let mut m = ok;
        m[chain] = bad;
        let want = Err(DistributionError::InvalidRating { chain });
        assert_eq!(preloaded(&j, &w, &Limits::new(m)), want, "rating {bad}");
        // The rating is checked before the preload.
        assert_eq!(preloaded(&j, &w, &Limits::new(m).with_preload(signs * 0.5, pre)), want);
    }
    for (chain, bad) in
        [(0, 0.0), (1, 0.5), (2, f64::NAN), (1, -2.0), (0, f64::INFINITY), (2, -0.0)]
    {
        let mut s = signs;
        s[chain] = bad;
        let want = Err(DistributionError::InvalidPreload { chain });
        assert_eq!(preloaded(&j, &w, &Limits::new(ok).with_preload(s, pre)), want, "sign {bad}");
    }
    for (chain, bad) in [(0, -1e-3), (1, f64::NAN), (2, f64::INFINITY), (0, f64::NEG_INFINITY)] {
        let mut p = pre;
        p[chain] = bad;
        let want = Err(DistributionError::InvalidPreload { chain });
        assert_eq!(
            preloaded(&j, &w, &Limits::new(ok).with_preload(signs, p)),
            want,
            "preload {bad}"
        );
    }
    // The first chain at fault is named.
    let m = SVector::<f64, 3>::new(1.0, 0.0, -1.0);
    assert_eq!(
        preloaded(&j, &w, &Limits::new(m)),
        Err(DistributionError::InvalidRating { chain: 1 })
    );
    // A negative zero is a zero magnitude: no error about it.
    let p = SVector::<f64, 3>::new(-0.0, 0.0, 0.0);
    let r = preloaded(&j, &w, &Limits::new(ok).with_preload(signs, p));
    assert!(!matches!(r, Err(DistributionError::InvalidPreload { .. })), "{r:?}");
}

#[test]
fn stiffest_invalid_input_is_typed() {
    let x = R0::CENTROID;
    let w = Vector2::new(1.0, 1.0);
    let k = SVector::<f64, 3>::repeat(1e3);
    let limits = Limits::new(SVector::<f64, 3>::repeat(300.0));
    let run = |x: Vector2<f64>,
               w: Vector2<f64>,
               k: SVector<f64, 3>,
               l: &Limits<3>,
               t: StiffnessTarget<2>| { stiffest(&R0, &x, &w, &k, l, t) };
    let min = StiffnessTarget::MinEigenvalue;
    assert!(run(x, w, k, &limits, min).is_ok());
    for bad in [f64::NAN, f64::INFINITY] {
        assert_eq!(
            run(Vector2::new(bad, 0.0), w, k, &limits, min),
            Err(DistributionError::NonFiniteInput)
        );
        assert_eq!(
            run(x, Vector2::new(0.0, bad), k, &limits, min),
            Err(DistributionError::NonFiniteInput)
        );
        let dir = StiffnessTarget::Direction(Vector2::new(1.0, bad));
        assert_eq!(run(x, w, k, &limits, dir), Err(DistributionError::NonFiniteInput));
        let mut kb = k;
        kb[2] = bad;
        assert_eq!(
            run(x, w, kb, &limits, min),
            Err(DistributionError::InvalidStiffness { chain: 2 })
        );
    }
    let mut kb = k;
    kb[1] = -1.0;
    assert_eq!(run(x, w, kb, &limits, min), Err(DistributionError::InvalidStiffness { chain: 1 }));
    kb[1] = 0.0; // a rigid-free actuator is allowed
    assert!(run(x, w, kb, &limits, min).is_ok());
    let zero = Limits::new(SVector::<f64, 3>::new(300.0, 0.0, 300.0));
    assert_eq!(run(x, w, k, &zero, min), Err(DistributionError::InvalidRating { chain: 1 }));
    let bad_sign = limits.with_preload(SVector::<f64, 3>::new(1.0, 0.0, 1.0), SVector::zeros());
    assert_eq!(run(x, w, k, &bad_sign, min), Err(DistributionError::InvalidPreload { chain: 1 }));
    let far = run(Vector2::new(900.0, 0.0), w, k, &limits, min);
    assert!(matches!(far, Err(DistributionError::Kinematics(_))), "{far:?}");
    // Too much load for the ratings: the error of `preloaded`.
    let heavy = Vector2::new(100.0, 0.0);
    let want = preloaded(&R0.jacobian(&x), &heavy, &limits).unwrap_err();
    assert!(matches!(want, DistributionError::Infeasible { cause: Infeasibility::Ratings, .. }));
    assert_eq!(run(x, heavy, k, &limits, min), Err(want));
}

#[test]
fn non_finite_input_reaches_every_output() {
    let j = tri();
    let m = SVector::<f64, 3>::new(100.0, 200.0, 300.0);
    let w = Vector2::new(0.3, -0.4);
    let j3 = SMatrix::<f64, 4, 3>::from_fn(|i, k| {
        [[1.0, 0.0, 50.0], [0.0, 1.0, -40.0], [-1.0, 0.0, 30.0], [0.0, -1.0, 20.0]][i][k] / 200.0
    });
    let m4 = SVector::<f64, 4>::repeat(100.0);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut jb = j;
        jb[(2, 1)] = bad;
        let mut wb = w;
        wb[0] = bad;
        let mut mb = m;
        mb[1] = bad;
        for (jj, ww, mm) in [(jb, w, m), (j, wb, m), (j, w, mb)] {
            let r = rated_min_max(&jj, &ww, &mm);
            assert!(r.tau.iter().all(|v| v.is_nan()) && r.utilisation.is_nan(), "{bad}: {r:?}");
        }
        assert!(wrench_inradius(&jb, &m).is_nan() && wrench_inradius(&j, &mb).is_nan());
        assert!(wrench_polygon(&jb, &m).is_empty() && wrench_polygon(&j, &mb).is_empty());
        assert!(utilisation(&SVector::<f64, 3>::new(1.0, bad, 0.0), &m).is_nan());
        assert!(utilisation(&w.push(0.0), &mb).is_nan());
        assert_eq!(kinegen::distribution::kernel::internal_force_signs(&jb), None);
        let mut j3b = j3;
        j3b[(0, 2)] = bad;
        assert!(wrench_inradius_at_moment(&j3b, &m4, 1.0).is_nan());
        assert!(wrench_inradius_at_moment(&j3, &m4, bad).is_nan());
        assert!(wrench_polygon_at_moment(&j3b, &m4, 1.0).is_empty());
        assert!(wrench_polygon_at_moment(&j3, &m4, bad).is_empty());
    }
}

#[test]
fn zero_load() {
    let j = tri();
    let m = SVector::<f64, 3>::new(100.0, 200.0, 300.0);
    let zero = Vector2::zeros();
    let r = rated_min_max(&j, &zero, &m);
    assert_eq!((r.tau, r.utilisation, r.margin()), (SVector::zeros(), 0.0, f64::INFINITY));
    let r = preloaded(&j, &zero, &Limits::new(m)).unwrap();
    assert_eq!((r.tau, r.utilisation), (SVector::zeros(), 0.0));
    // The internal-force pattern holds a preload with no load; the oracle gives the least u.
    let aff = Affine::new(&j, &zero).unwrap();
    let n = aff.null_vector();
    let s = n.map(|v| if v < 0.0 { -1.0 } else { 1.0 });
    let spec = Spec { tau_max: m, preload: Some((s, SVector::repeat(20.0))) };
    let r = preloaded(&j, &zero, &Limits::new(m).with_preload(s, SVector::repeat(20.0))).unwrap();
    within(&r.tau, &spec).unwrap();
    balanced(&j, &r.tau, &zero).unwrap();
    let (want, _) = oracle::preloaded(&aff, &spec).unwrap();
    assert!((r.utilisation - want).abs() <= 1e-8 * want, "u = {} vs {want}", r.utilisation);
    // Mixed signs cannot be held without a load, whatever the ratings.
    let mixed = SVector::<f64, 3>::new(s[0], -s[1], s[2]);
    match preloaded(&j, &zero, &Limits::new(m).with_preload(mixed, SVector::repeat(20.0))) {
        Err(DistributionError::Infeasible { cause, preload_scale, load_margin }) => {
            assert_eq!(cause, Infeasibility::Preload);
            assert_eq!(load_margin, f64::INFINITY);
            // α = 0 leaves only τ = 0 on the null line (s_i τ_i = 0 ≥ 0), any α > 0 nothing:
            // the largest scale is 0, to the bounds' tolerance.
            assert!(preload_scale.abs() <= 1e-8, "{preload_scale}");
        }
        other => panic!("{other:?}"),
    }
    let best = stiffest(
        &R0,
        &R0::CENTROID,
        &zero,
        &SVector::repeat(1e3),
        &Limits::new(m),
        StiffnessTarget::MinEigenvalue,
    );
    let best = best.unwrap();
    balanced(&R0.jacobian(&R0::CENTROID), &best.tau, &zero).unwrap();
}

fn square_case<const N: usize>(rng: &mut SplitMix)
where
    Const<N>: TaskDim,
{
    let j = limits_support::random_j::<N, N>(rng);
    let m = limits_support::ratings::<N>(rng);
    let w = limits_support::load_direction::<N>(rng) * rng.range(0.01, 0.05);
    let unique = SVector::<f64, N>::from(Affine::new(&j, &w).unwrap().a);
    let ctx = format!("J = {:?}, W = {:?}, τmax = {:?}", j.as_slice(), w.as_slice(), m.as_slice());
    let r = rated_min_max(&j, &w, &m);
    assert!((r.tau - unique).norm() <= 1e-9 * unique.norm(), "{ctx}: {} vs {unique}", r.tau);
    assert_eq!(kinegen::distribution::kernel::internal_force_signs(&j), None);
    let u = util(&unique, &m);
    match preloaded(&j, &w, &Limits::new(m)) {
        Ok(p) => {
            assert!(u <= 1.0 + 1e-9, "{ctx}");
            assert!((p.tau - unique).norm() <= 1e-9 * unique.norm(), "{ctx}");
        }
        Err(DistributionError::Infeasible { cause: Infeasibility::Ratings, .. }) => {
            assert!(u >= 1.0 - 1e-9)
        }
        Err(e) => panic!("{ctx}: {e:?}"),
    }
    // The signs of the unique torques are met; the opposite of one is not, not even with α = 0.
    let s = unique.map(|v| if v < 0.0 { -1.0 } else { 1.0 });
    let held = Limits::new(m * (2.0 * u).max(1.0)).with_preload(s, unique.abs() * 0.5);
    let p = preloaded(&j, &w, &held).unwrap_or_else(|e| panic!("{ctx}: {e:?}"));
    assert!((p.tau - unique).norm() <= 1e-9 * unique.norm(), "{ctx}");
    let mut flipped = s;
    flipped[0] = -s[0];
    match preloaded(&j, &w, &held.with_preload(flipped, SVector::zeros())) {
        Err(DistributionError::Infeasible { cause, preload_scale, .. }) => {
            assert_eq!((cause, preload_scale), (Infeasibility::Preload, 0.0), "{ctx}");
        }
        other => panic!("{ctx}: {other:?}"),
    }
}

#[test]
fn no_null_space() {
    let mut rng = SplitMix(51);
    for _ in 0..200 {
        square_case::<2>(&mut rng);
        square_case::<3>(&mut rng);
    }
    // R1: three chains, pose task; stiffest has nothing to choose.
    let x = Vector3::new(5.0, -3.0, 0.05);
    let w = Vector3::new(0.2, -0.1, 15.0);
    let k = SVector::<f64, 3>::repeat(1e3);
    let limits = Limits::new(SVector::<f64, 3>::repeat(500.0));
    let j = R1.jacobian(&x);
    let unique = SVector::<f64, 3>::from(Affine::new(&j, &w).unwrap().a);
    for target in [
        StiffnessTarget::MinEigenvalue,
        StiffnessTarget::ScaledMinEigenvalue,
        StiffnessTarget::Direction(Vector3::new(1.0, 0.0, 0.0)),
    ] {
        let r = stiffest(&R1, &x, &w, &k, &limits, target).unwrap();
        assert!((r.tau - unique).norm() <= 1e-9 * unique.norm(), "{target:?}: {}", r.tau);
        assert_eq!(r.stiffness, R1.stiffness(&x, &r.tau, &k));
    }
}

#[test]
fn internal_force_signs_are_the_null_vector_signs() {
    let mut rng = SplitMix(52);
    fn check<const N: usize, const M: usize>(rng: &mut SplitMix)
    where
        Const<M>: TaskDim,
    {
        let j = limits_support::random_j::<N, M>(rng);
        let n = Affine::new(&j, &SVector::zeros()).unwrap().null_vector();
        let [s, minus] = kinegen::distribution::kernel::internal_force_signs(&j).unwrap();
        assert_eq!(minus, -s);
        assert_eq!(s[0], 1.0);
        let flip = n[0].signum();
        for i in 0..N {
            // Entries at rounding level of the null vector have no reliable sign.
            if (n[i] * flip).abs() > 1e-12 * n.norm() {
                assert_eq!(s[i], (n[i] * flip).signum(), "J = {:?}, n = {n}", j.as_slice());
            }
        }
    }
    for _ in 0..500 {
        check::<3, 2>(&mut rng);
        check::<4, 3>(&mut rng);
    }
    // A zero entry (a chain the null space cannot reach) gets +1 in the first pattern: rows 1 and
    // 2 parallel, so n = (0, 1, −1)·c.
    let j = SMatrix::<f64, 3, 2>::new(1.0, 0.0, 0.0, 1.0, 0.0, 2.0);
    let [s, _] = kinegen::distribution::kernel::internal_force_signs(&j).unwrap();
    assert_eq!(s[0], 1.0);
    assert_eq!(s[1] * s[2], -1.0);
    // Not one-dimensional: none.
    assert_eq!(
        kinegen::distribution::kernel::internal_force_signs(&SMatrix::<f64, 4, 2>::new(
            1.0, 0.0, 0.0, 1.0, 1.0, 1.0, -1.0, 2.0
        )),
        None
    );
    assert_eq!(
        kinegen::distribution::kernel::internal_force_signs(&SMatrix::<f64, 3, 2>::new(
            1.0, 0.0, 2.0, 0.0, -1.0, 0.0
        )),
        None
    );
    assert_eq!(
        kinegen::distribution::kernel::internal_force_signs(&SMatrix::<f64, 3, 3>::identity()),
        None
    );
}

#[test]
fn rated_functions_run_lane_by_lane() {
    let mut rng = SplitMix(53);
    for _ in 0..50 {
        let js: [SMatrix<f64, 4, 3>; 4] =
            std::array::from_fn(|_| limits_support::random_j::<4, 3>(&mut rng));
        let ws: [SVector<f64, 3>; 4] =
            std::array::from_fn(|_| limits_support::load_direction::<3>(&mut rng));
        let ms: [SVector<f64, 4>; 4] =
            std::array::from_fn(|_| limits_support::ratings::<4>(&mut rng));
        let mut js = js;
        js[2][(1, 1)] = f64::NAN; // one bad lane
        let wide_j = SMatrix::<WideF64x4, 4, 3>::from_fn(|r, c| {
            WideF64x4::from(std::array::from_fn::<f64, 4, _>(|l| js[l][(r, c)]))
        });
        let wide_w = SVector::<WideF64x4, 3>::from_fn(|r, _| {
            WideF64x4::from(std::array::from_fn::<f64, 4, _>(|l| ws[l][r]))
        });
        let wide_m = SVector::<WideF64x4, 4>::from_fn(|r, _| {
            WideF64x4::from(std::array::from_fn::<f64, 4, _>(|l| ms[l][r]))
        });
        let wide = rated_min_max(&wide_j, &wide_w, &wide_m);
        let rho = wrench_inradius_at_moment(&wide_j, &wide_m, WideF64x4::splat(2.0));
        let j2 = wide_j.fixed_columns::<2>(0).into_owned();
        let rho2 = wrench_inradius(&j2, &wide_m);
        for l in 0..4 {
            let scalar = rated_min_max(&js[l], &ws[l], &ms[l]);
            let same = |a: f64, b: f64| a == b || (a.is_nan() && b.is_nan());
            assert!(same(wide.utilisation.extract(l), scalar.utilisation), "lane {l}");
            assert!((0..4).all(|i| same(wide.tau[i].extract(l), scalar.tau[i])), "lane {l}");
            assert!(
                same(rho.extract(l), wrench_inradius_at_moment(&js[l], &ms[l], 2.0)),
                "lane {l}"
            );
            let j2l = js[l].fixed_columns::<2>(0).into_owned();
            assert!(same(rho2.extract(l), wrench_inradius(&j2l, &ms[l])), "lane {l}");
            assert_eq!(l == 2, scalar.utilisation.is_nan());
        }
    }
}

/// Bug: `wrench_polygon_at_moment` (and `wrench_inradius_at_moment`, which shares the
/// construction) takes each facet normal as the plain cross product `g_a × g_b`; for rows 0
/// and 2 here, `8.5e-9` rad from parallel, that loses a relative `ε / 8.5e-9` and tilts the
/// facet, so two vertices of the slice lie outside the wrench capability: the oracle and
/// `rated_min_max` agree on `u* = 1 + 1.02e-9` there, and so does the facet's gauge evaluated
/// with an exact (FMA) cross product.
#[test]
fn wrench_polygon_at_moment_near_parallel_reproducer() {
    let j = SMatrix::<f64, 4, 3>::from_column_slice(&[
        0.0074833515266765835,
        0.002261999162896382,
        -0.030959653643485397,
        -0.00417144421981765,
        -0.017692933497375395,
        0.008073756158172364,
        0.07319804563097804,
        -0.0027275385372144347,
        -1.8428228180274413,
        -0.49080291314078267,
        7.624012575925262,
        0.26288602326565264,
    ]);
    let m = SVector::<f64, 4>::from_column_slice(&[
        146.42997955681977,
        36.492556176580436,
        192.1016863086333,
        86.72971339711637,
    ]);
    let mz = 158.77036413290074;
    let p = wrench_polygon_at_moment(&j, &m, mz);
    assert!(!p.is_empty());
    for v in p.vertices() {
        let u = rated_u(&j, &m, &Vector3::new(v.x, v.y, mz));
        assert!((u - 1.0).abs() <= 1e-9, "vertex {v:?}: u* = {u}");
    }
}
