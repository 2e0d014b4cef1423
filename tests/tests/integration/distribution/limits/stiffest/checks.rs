//! [`stiffest`] against fine scans (one-dimensional null space) and sampling of the admissible
//! polytope (two-dimensional).

use super::*;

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
