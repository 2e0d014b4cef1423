//! [`rated_min_max`] against the oracle: random soaks over the chain counts and tasks, and
//! cases at the boundary of feasibility.

use super::*;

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
