//! The generated parameter derivatives `∂θ/∂p` and `∂J/∂p` (docs/model.md §13) against central
//! differences of the generated `θ` and `J` in the parameters, over random robots of both tasks,
//! three to five chains, with every kind of parameter: coordinates of a base written whole and
//! written as a pair, proximal and distal lengths, platform attachments, and one scalar shared by
//! several chains.
//!
//! Step and tolerance: the parameters are lengths of 50–400 mm and every sampled pose keeps the
//! interior angles in [30°, 150°] and `C` at least 100 mm from each base. With `h = 1e-4` mm the
//! rounding error `ε·|f|/h` is about 6e-12 rad/mm for `∂θ/∂p` and 1e-14 1/mm² for `∂J/∂p`; the
//! truncation error `h²/6 · f'''` is below 1e-13 even for a 55 mm distal link (measured there:
//! 6e-12 at `h = 1e-3`, falling as h²). The tolerances, `1e-10 + 1e-8·|value|` for `∂θ/∂p` and
//! `1e-12 + 1e-8·|value|` for the `x`, `y` columns of `∂J/∂p`, are more than an order of magnitude
//! above those; a derivative scaled by `1 − 1e-6` fails them.

use kinegen::nalgebra::{SMatrix, SVector, Vector2, Vector3};
use kinegen::{Parameterized, Robot};
use kinegen_tests::robots::{Param3, PoseParam3, PoseParam4, PoseParam5};
use kinegen_tests::sample::{param3, param4, place, place_pose, SplitMix};
use simba::simd::{SimdValue, WideF64x4};

const H: f64 = 1e-4;

/// Three chains sharing one proximal length `self.a`; literal bases, runtime distal lengths.
#[derive(Robot, Debug, Clone, Copy, PartialEq)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = self.a, distal = self.b[0], elbow = "left")]
#[chain(base = [400.0, 0.0], proximal = self.a, distal = self.b[1], elbow = "left")]
#[chain(base = [200.0, self.top], proximal = self.a, distal = self.b[2], elbow = "right")]
struct Shared {
    a: f64,
    b: [f64; 3],
    top: f64,
}

/// Five chains, alternating elbows, bases and lengths read at run time.
#[derive(Robot, Debug, Clone, Copy, PartialEq)]
#[robot(task = "point")]
#[chain(base = self.base[0], proximal = self.a[0], distal = self.b[0], elbow = "left")]
#[chain(base = self.base[1], proximal = self.a[1], distal = self.b[1], elbow = "right")]
#[chain(base = self.base[2], proximal = self.a[2], distal = self.b[2], elbow = "left")]
#[chain(base = self.base[3], proximal = self.a[3], distal = self.b[3], elbow = "right")]
#[chain(base = self.base[4], proximal = self.a[4], distal = self.b[4], elbow = "left")]
struct Point5 {
    base: [[f64; 2]; 5],
    a: [f64; 5],
    b: [f64; 5],
}

/// Literal geometry: no parameters.
type Literal = kinegen_tests::robots::Reference;

/// For `∂θ/∂p` (rad/mm).
fn tolerance(v: f64) -> f64 {
    1e-10 + 1e-8 * v.abs()
}

/// For `∂J_ik/∂p`: columns `x`, `y` of `J` are of order 1/L (1/mm), so their derivatives are in
/// 1/mm²; the `γ` column is dimensionless like `θ`, so its derivative takes the tolerance of
/// `∂θ/∂p`.
fn jacobian_tolerance(k: usize, v: f64) -> f64 {
    if k == 2 {
        tolerance(v)
    } else {
        1e-12 + 1e-8 * v.abs()
    }
}

/// `a − b` wrapped into (−π, π]: a central difference of an angle near ±π.
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = a - b;
    d - (2.0 * std::f64::consts::PI) * (d / (2.0 * std::f64::consts::PI)).round()
}

/// Checks both derivatives of `robot` at `x` against central differences; returns the largest
/// error seen, relative to the tolerance.
fn check<R, const N: usize, const M: usize, const P: usize>(robot: &R, x: &SVector<f64, M>) -> f64
where
    R: Parameterized<N, M, P> + Clone,
{
    let dtheta = robot.ik_parameter_jacobian(x);
    let djac = robot.jacobian_parameter_derivative(x);
    let p0 = robot.parameters();
    let mut worst: f64 = 0.0;
    for j in 0..P {
        let mut plus = robot.clone();
        let mut minus = robot.clone();
        let mut p = p0;
        p[j] += H;
        plus.set_parameters(&p);
        p[j] -= 2.0 * H;
        minus.set_parameters(&p);
        let (tp, tm) = (plus.inverse_kinematics(x), minus.inverse_kinematics(x));
        let (jp, jm) = (plus.jacobian(x), minus.jacobian(x));
        for i in 0..N {
            let numeric = angle_diff(tp[i], tm[i]) / (2.0 * H);
            let e = (dtheta[(i, j)] - numeric).abs();
            assert!(
                e <= tolerance(numeric),
                "∂θ{i}/∂{}: generated {} vs differences {numeric} at {x:?}",
                R::parameter_names()[j],
                dtheta[(i, j)]
            );
            worst = worst.max(e / tolerance(numeric));
            for k in 0..M {
                let numeric = (jp[(i, k)] - jm[(i, k)]) / (2.0 * H);
                let e = (djac[j][(i, k)] - numeric).abs();
                assert!(
                    e <= jacobian_tolerance(k, numeric),
                    "∂J{i}{k}/∂{}: generated {} vs differences {numeric} at {x:?}",
                    R::parameter_names()[j],
                    djac[j][(i, k)]
                );
                worst = worst.max(e / jacobian_tolerance(k, numeric));
            }
        }
    }
    worst
}

fn cases() -> usize {
    std::env::var("KINEGEN_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(1000)
}

fn seed4(rng: &mut SplitMix) -> [f64; 4] {
    [rng.unit(), rng.unit(), rng.unit(), rng.unit()]
}

#[test]
fn names_follow_the_declaration_order() {
    // Written out from the declarations above, in the documented order: per chain base x, base
    // y, proximal, distal; a point written whole split into its coordinates; each value once.
    assert_eq!(
        Param3::parameter_names(),
        [
            "self.base[0][0]",
            "self.base[0][1]",
            "self.a[0]",
            "self.b[0]",
            "self.base[1][0]",
            "self.base[1][1]",
            "self.a[1]",
            "self.b[1]",
            "self.base[2][0]",
            "self.base[2][1]",
            "self.a[2]",
            "self.b[2]",
        ]
    );
    assert_eq!(
        Shared::parameter_names(),
        ["self.a", "self.b[0]", "self.b[1]", "self.top", "self.b[2]"]
    );
    assert_eq!(<Literal as Parameterized<3, 2, 0>>::parameter_names().len(), 0);
    let names = PoseParam3::parameter_names();
    assert_eq!(names.len(), 18);
    assert_eq!(
        &names[..6],
        [
            "self.base[0][0]",
            "self.base[0][1]",
            "self.a[0]",
            "self.b[0]",
            "self.c[0][0]",
            "self.c[0][1]"
        ]
    );
}

#[test]
fn parameters_round_trip_through_the_places() {
    let mut r = Shared { a: 200.0, b: [210.0, 220.0, 230.0], top: 346.0 };
    assert_eq!(r.parameters(), SVector::<f64, 5>::from([200.0, 210.0, 220.0, 346.0, 230.0]));
    r.set_parameters(&SVector::from([1.0, 2.0, 3.0, 4.0, 5.0]));
    assert_eq!(r, Shared { a: 1.0, b: [2.0, 3.0, 5.0], top: 4.0 });
    let mut p = Param3 { base: [[0.0; 2]; 3], a: [0.0; 3], b: [0.0; 3] };
    let v = SVector::<f64, 12>::from_fn(|i, _| i as f64 + 1.0);
    p.set_parameters(&v);
    assert_eq!(p.base, [[1.0, 2.0], [5.0, 6.0], [9.0, 10.0]]);
    assert_eq!(p.a, [3.0, 7.0, 11.0]);
    assert_eq!(p.parameters(), v);
}

#[test]
fn point_robots_match_central_differences() {
    let mut rng = SplitMix(20);
    let mut worst: f64 = 0.0;
    for _ in 0..cases() {
        let c = Vector2::new(rng.range(-200.0, 200.0), rng.range(-200.0, 200.0));
        let r3 = param3(c, [seed4(&mut rng), seed4(&mut rng), seed4(&mut rng)]);
        worst = worst.max(check(&r3, &c));
        let r4 = param4(c, [seed4(&mut rng), seed4(&mut rng), seed4(&mut rng), seed4(&mut rng)]);
        worst = worst.max(check(&r4, &c));
        let mut r5 = Point5 { base: [[0.0; 2]; 5], a: [0.0; 5], b: [0.0; 5] };
        for i in 0..5 {
            (r5.base[i], r5.a[i], r5.b[i]) = place(c, seed4(&mut rng));
        }
        worst = worst.max(check(&r5, &c));
        // The shared proximal length: every chain placed with the first chain's `a`.
        let (mut b, mut top) = ([0.0; 3], 0.0);
        let s0 = seed4(&mut rng);
        let a = place(c, s0).1;
        let mut ok = true;
        for (i, bi) in b.iter_mut().enumerate() {
            let base = [[0.0, 0.0], [400.0, 0.0], [200.0, 0.0]][i];
            // A distal length that closes the chain at `c` with an interior angle in [30°, 150°]:
            // the base is fixed, so choose ψ and solve the law of cosines for b.
            let d = if i == 2 {
                top = rng.range(250.0, 400.0);
                ((c.x - 200.0).powi(2) + (c.y - top).powi(2)).sqrt()
            } else {
                ((c.x - base[0]).powi(2) + (c.y - base[1]).powi(2)).sqrt()
            };
            // b² − 2ab cos ψ + a² − d² = 0 → b = a cos ψ + sqrt(d² − a² sin² ψ).
            let psi = rng.range(30f64, 150.0).to_radians();
            let disc = d * d - (a * psi.sin()).powi(2);
            // Keep `C` away from the base, where D → 0 makes every derivative blow up.
            ok &= disc > 100.0 && d > 100.0;
            *bi = a * psi.cos() + disc.max(0.0).sqrt();
            ok &= *bi > 50.0;
        }
        if ok {
            worst = worst.max(check(&Shared { a, b, top }, &c));
        }
    }
    println!("worst error / tolerance: {worst:.3e}");
}

#[test]
fn pose_robots_match_central_differences() {
    let mut rng = SplitMix(21);
    let mut worst: f64 = 0.0;
    let seed = |rng: &mut SplitMix| (seed4(rng), [rng.unit(), rng.unit()]);
    for _ in 0..cases() / 3 {
        let x =
            Vector3::new(rng.range(-100.0, 100.0), rng.range(-100.0, 100.0), rng.range(-1.0, 1.0));
        let (base, a, b, c) = place_pose(x, [seed(&mut rng), seed(&mut rng), seed(&mut rng)]);
        worst = worst.max(check(&PoseParam3 { base, a, b, c }, &x));
        let (base, a, b, c) = place_pose(x, [(); 4].map(|_| seed(&mut rng)));
        worst = worst.max(check(&PoseParam4 { base, a, b, c }, &x));
        let (base, a, b, c) = place_pose(x, [(); 5].map(|_| seed(&mut rng)));
        worst = worst.max(check(&PoseParam5 { base, a, b, c }, &x));
    }
    println!("worst error / tolerance: {worst:.3e}");
}

/// A literal robot implements `Parameterized` with `P = 0`: a compile-time check (the types
/// below only exist if the impl does); there is nothing to compare at run time.
#[test]
fn literal_robots_implement_it_with_no_parameters() {
    let x = Vector2::new(200.0, 115.0);
    let _: SMatrix<f64, 3, 0> = Literal::default().ik_parameter_jacobian(&x);
    let _: [SMatrix<f64, 3, 2>; 0] = Literal::default().jacobian_parameter_derivative(&x);
}

/// `WideF64x4` lanes run the same IEEE operations as `f64` (see `lanes.rs`), so every lane equals
/// the scalar evaluation exactly.
#[test]
fn lanes_equal_f64() {
    let mut rng = SplitMix(22);
    for _ in 0..50 {
        let c = Vector2::new(rng.range(-50.0, 50.0), rng.range(-50.0, 50.0));
        let r = param3(c, [seed4(&mut rng), seed4(&mut rng), seed4(&mut rng)]);
        let xs: [Vector2<f64>; 4] =
            [(); 4].map(|_| c + Vector2::new(rng.range(-5.0, 5.0), rng.range(-5.0, 5.0)));
        let lanes = Vector2::<WideF64x4>::new(
            WideF64x4::from([xs[0].x, xs[1].x, xs[2].x, xs[3].x]),
            WideF64x4::from([xs[0].y, xs[1].y, xs[2].y, xs[3].y]),
        );
        let dl = r.ik_parameter_jacobian(&lanes);
        let jl = r.jacobian_parameter_derivative(&lanes);
        for (l, x) in xs.iter().enumerate() {
            let ds = r.ik_parameter_jacobian(x);
            let js = r.jacobian_parameter_derivative(x);
            for (i, v) in ds.iter().enumerate() {
                assert_eq!(dl.as_slice()[i].extract(l).to_bits(), v.to_bits());
            }
            for (jl, js) in jl.iter().zip(&js) {
                for (i, v) in js.iter().enumerate() {
                    assert_eq!(jl.as_slice()[i].extract(l).to_bits(), v.to_bits());
                }
            }
        }
    }
}

/// Only geometry keys are parameters: a robot whose only runtime values are masses has none.
#[test]
fn dynamics_values_are_not_parameters() {
    #[derive(Robot)]
    #[robot(task = "point", payload_mass = self.m)]
    #[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
    #[chain(base = [400.0, 0.0], proximal = self.a, distal = 200.0, elbow = "left", distal_mass = self.m)]
    struct Massive {
        m: f64,
        a: f64,
    }
    assert_eq!(Massive::parameter_names(), ["self.a"]);
    let r = Massive { m: 1.0, a: 200.0 };
    assert_eq!(r.parameters()[0], 200.0);
    let _: [f64; 1] = [r.m];
}
