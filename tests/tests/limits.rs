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

use kinegen::distribution::{
    preloaded, rated_min_max, utilisation, DistributionError, Infeasibility, TaskDim,
};
use kinegen::nalgebra::Const;
use kinegen_tests::sample::SplitMix;
use limits_support::{balanced, case, cases, oracle, util, within, Case};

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
            let want_scale = match c.spec.preload {
                Some(_) => oracle::preload_scale(&c.aff, &c.spec),
                None => 0.0,
            };
            if (preload_scale - want_scale).abs() > 1e-8 {
                return fail("wrong preload scale", format!("{got:?}, oracle α = {want_scale}"));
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

/// Every verdict must have been exercised (at the default count or more).
fn covered(t: &Tally, count: usize, needs_both: bool) {
    if count < 1000 {
        return;
    }
    assert!(t.feasible > count / 20, "{t:?}");
    assert!(t.preload > 0 && t.ratings > 0, "{t:?}");
    if needs_both {
        assert!(t.both > 0, "{t:?}");
    }
    assert!(t.ambiguous < count / 100, "{t:?}");
}

// The split of the cases: the wide problems (two or three null-space dimensions) cost the
// runtime's simplex and the oracle's enumeration the most, so they get fewer.

#[test]
fn preloaded_matches_the_lp_3x2() {
    let n = cases() * 3 / 10;
    covered(&preloaded_soak::<3, 2>(11, n), n, true);
}

#[test]
fn preloaded_matches_the_lp_4x2() {
    let n = cases() / 5;
    covered(&preloaded_soak::<4, 2>(12, n), n, true);
}

#[test]
fn preloaded_matches_the_lp_5x2() {
    let n = cases() * 8 / 100;
    covered(&preloaded_soak::<5, 2>(13, n), n, true);
}

#[test]
fn preloaded_matches_the_lp_4x3() {
    let n = cases() / 4;
    covered(&preloaded_soak::<4, 3>(14, n), n, true);
}

#[test]
fn preloaded_matches_the_lp_5x3() {
    let n = cases() * 12 / 100;
    covered(&preloaded_soak::<5, 3>(15, n), n, true);
}

#[test]
fn preloaded_matches_the_lp_square() {
    let n = cases() / 40;
    covered(&preloaded_soak::<2, 2>(16, n), n, false);
    covered(&preloaded_soak::<3, 3>(17, n), n, false);
}
