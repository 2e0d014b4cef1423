//! [`preloaded`] against the oracle: random soaks (feasible and infeasible, with and without
//! ratings and preloads), the edge of feasibility and tight bounds.

use super::*;

/// What a soak of [`preloaded`] met.
#[derive(Default, Debug)]
struct Tally {
    feasible: usize,
    preload: usize,
    ratings: usize,
    both: usize,
    ambiguous: usize,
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
