//! [`stiffest`]: the objectives evaluated here, a case of a stiffness test and the optimum
//! found by scans and sampling; the checks against it are in [`checks`].

use super::*;

mod checks;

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
