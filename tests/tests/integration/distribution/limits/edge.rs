//! Edge cases: typed errors on invalid input, non-finite input, zero loads, no null space,
//! signs, SIMD lanes.

use super::*;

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
