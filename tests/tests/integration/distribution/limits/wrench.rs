//! Wrench capability: inradii and polygons.

use super::*;

/// `h(v) = Σ_i τmax_i |J_i · v|`, the support function of the point task's zonotope.
fn support<const N: usize>(j: &SMatrix<f64, N, 2>, m: &SVector<f64, N>, v: &Vector2<f64>) -> f64 {
    (0..N).map(|i| m[i] * (j[(i, 0)] * v.x + j[(i, 1)] * v.y).abs()).sum()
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
