//! Support for `limits.rs`: the independent LP oracles ([`oracle`]), random cases and the
//! contract checks shared by its tests.

#![allow(dead_code)]

pub mod oracle;

use kinegen::distribution::Limits;
use kinegen::nalgebra::{DMatrix, SMatrix, SVector};
use kinegen_tests::sample::SplitMix;
pub use oracle::{Affine, Spec};

/// How many random cases a soak runs: `KINEGEN_CASES`, default 10,000 (per function; the
/// default keeps `cargo test -p kinegen-tests --test limits` to seconds in the debug profile).
/// Raise it for a soak run, e.g. `KINEGEN_CASES=1000000 cargo test --release -p kinegen-tests
/// --test limits`.
pub fn cases() -> usize {
    std::env::var("KINEGEN_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(10_000)
}

/// A uniformly random index below `n`.
pub fn below(rng: &mut SplitMix, n: usize) -> usize {
    ((rng.unit() * n as f64) as usize).min(n - 1)
}

pub fn coin(rng: &mut SplitMix, p: f64) -> bool {
    rng.unit() < p
}

pub fn pm(rng: &mut SplitMix) -> f64 {
    if coin(rng, 0.5) {
        1.0
    } else {
        -1.0
    }
}

/// The column scaling that makes the pose task's `J` dimensionless (moments in units of 100 mm,
/// the size of the attachment radius the rows are drawn with).
pub fn column_scale<const M: usize>() -> SVector<f64, M> {
    SVector::from_fn(|k, _| if k == 2 { 0.01 } else { 1.0 })
}

/// `cond` of `J diag(column_scale)`.
pub fn cond<const N: usize, const M: usize>(j: &SMatrix<f64, N, M>) -> f64 {
    let s = column_scale::<M>();
    let sv = DMatrix::from_fn(N, M, |r, c| j[(r, c)] * s[c]).singular_values();
    sv.max() / sv.min()
}

/// A random row of `J`: point task `s / r`, pose task `[s, m] / r` (`|r| ∈ [20, 400]` mm,
/// `m ∈ [−100, 100]` mm), the rows of the existing oracles.
pub fn row<const M: usize>(rng: &mut SplitMix) -> SVector<f64, M> {
    let a = rng.range(0.0, std::f64::consts::TAU);
    let r = rng.range(20.0, 400.0) * pm(rng);
    let m = rng.range(-100.0, 100.0);
    SVector::from_fn(|k, _| [a.cos(), a.sin(), m][k] / r)
}

/// A random `J` with `cond ≤ 1e4`; a quarter of them have two rows `10^U(−9, −5)` (relative)
/// from parallel or antiparallel, with a length ratio in `[0.2, 5]`, and for the pose task a
/// quarter have two rows with no (or almost no) moment.
pub fn random_j<const N: usize, const M: usize>(rng: &mut SplitMix) -> SMatrix<f64, N, M> {
    loop {
        let mut j = SMatrix::<f64, N, M>::zeros();
        for i in 0..N {
            j.set_row(i, &row::<M>(rng).transpose());
        }
        if N > M && coin(rng, 0.25) {
            let p = below(rng, N);
            let q = (p + 1 + below(rng, N - 1)) % N;
            let delta = 10f64.powf(rng.range(-9.0, -5.0));
            let lambda = rng.range(0.2, 5.0) * pm(rng);
            let jp = j.row(p).transpose();
            let mut u = SVector::<f64, M>::from_fn(|_, _| rng.range(-1.0, 1.0));
            u -= jp * (u.dot(&jp) / jp.norm_squared());
            let u = u.normalize();
            let jq = (jp + u * (delta * jp.norm())) * lambda;
            j.set_row(q, &jq.transpose());
        }
        if M == 3 && N >= 2 && coin(rng, 0.25) {
            // Two lines through C (no moment arm, exactly or nearly): the zonotope then has
            // facets whose normal is along M_z, parallel to every force slice.
            let p = below(rng, N);
            let q = (p + 1 + below(rng, N - 1)) % N;
            let small = if coin(rng, 0.5) { 0.0 } else { rng.range(-0.5, 0.5) };
            j[(p, M - 1)] = 0.0;
            j[(q, M - 1)] *= small / 100.0;
        }
        if cond(&j) <= 1e4 {
            return j;
        }
    }
}

/// A random direction of load: the point task's unit force, or the pose task's wrench with a
/// moment of order 100 N·mm per newton.
pub fn load_direction<const M: usize>(rng: &mut SplitMix) -> SVector<f64, M> {
    let v =
        SVector::<f64, M>::from_fn(|k, _| rng.range(-1.0, 1.0) * if k == 2 { 100.0 } else { 1.0 });
    if v.norm() == 0.0 {
        return load_direction(rng);
    }
    v
}

/// Ratings `10^U(1.5, 3)` N·mm, each within a factor `10^±0.5` of the others (all equal one time
/// in five).
pub fn ratings<const N: usize>(rng: &mut SplitMix) -> SVector<f64, N> {
    let base = 10f64.powf(rng.range(1.5, 3.0));
    if coin(rng, 0.2) {
        return SVector::repeat(base);
    }
    SVector::from_fn(|_, _| base * 10f64.powf(rng.range(-0.5, 0.5)))
}

/// One random problem of `preloaded`.
#[derive(Clone, Copy, Debug)]
pub struct Case<const N: usize, const M: usize> {
    pub j: SMatrix<f64, N, M>,
    pub w: SVector<f64, M>,
    pub spec: Spec<N>,
    pub aff: Affine<N>,
}

impl<const N: usize, const M: usize> Case<N, M> {
    pub fn limits(&self) -> Limits<N> {
        let l = Limits::new(self.spec.tau_max);
        match self.spec.preload {
            Some((s, p)) => l.with_preload(s, p),
            None => l,
        }
    }
}

/// A random case: `J` from [`random_j`], ratings from [`ratings`], the load scaled so that its
/// rated min-max utilisation (by the oracle) is `U(0.05, 1.6)` (zero one time in thirty), and
/// one time in seven no preload; otherwise signs of the null space (for `d = 1`, either
/// pattern, three times in five) or random signs, and preloads `U(0, 0.5) τmax` (zero one time
/// in five, all zero one time in five).
pub fn case<const N: usize, const M: usize>(rng: &mut SplitMix) -> Case<N, M> {
    let j = random_j::<N, M>(rng);
    let tau_max = ratings::<N>(rng);
    let dir = load_direction::<M>(rng);
    let aff = Affine::new(&j, &dir).expect("cond ≤ 1e4");
    let (u1, _) = oracle::rated(&aff, &Spec { tau_max, preload: None });
    let w =
        if coin(rng, 1.0 / 30.0) { SVector::zeros() } else { dir * (rng.range(0.05, 1.6) / u1) };
    let preload = if coin(rng, 1.0 / 7.0) {
        None
    } else {
        let signs = if aff.d == 1 && coin(rng, 0.6) {
            let n = aff.null_vector() * pm(rng);
            n.map(|v| if v < 0.0 { -1.0 } else { 1.0 })
        } else {
            SVector::from_fn(|_, _| pm(rng))
        };
        let all_zero = coin(rng, 0.2);
        let torque = SVector::from_fn(|i, _| {
            if all_zero || coin(rng, 0.2) {
                0.0
            } else {
                rng.range(0.0, 0.5) * tau_max[i]
            }
        });
        Some((signs, torque))
    };
    let aff = Affine::new(&j, &w).expect("cond ≤ 1e4");
    Case { j, w, spec: Spec { tau_max, preload }, aff }
}

/// The contract's balance: every component of `Jᵀτ − W` within
/// `1e-9 (‖W‖ + Σ_i |τ_i| ‖J_i‖)`.
pub fn balanced<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    tau: &SVector<f64, N>,
    w: &SVector<f64, M>,
) -> Result<(), String> {
    let scale = w.norm() + (0..N).map(|i| tau[i].abs() * j.row(i).norm()).sum::<f64>();
    let r = j.transpose() * tau - w;
    if r.iter().all(|v| v.abs() <= 1e-9 * scale) {
        Ok(())
    } else {
        Err(format!("Jᵀτ − W = {r:?}, over 1e-9 · {scale:e} (τ = {tau:?})"))
    }
}

/// The contract's bounds: `|τ_i| ≤ τmax_i` and `s_i τ_i ≥ τpre_i`, each to `1e-9 τmax_i`.
pub fn within<const N: usize>(tau: &SVector<f64, N>, spec: &Spec<N>) -> Result<(), String> {
    let m = &spec.tau_max;
    for i in 0..N {
        if tau[i].abs() > m[i] * (1.0 + 1e-9) {
            return Err(format!(
                "|τ_{i}| = {} above the rating {} (τ = {tau:?})",
                tau[i].abs(),
                m[i]
            ));
        }
        if let Some((s, p)) = &spec.preload {
            if s[i] * tau[i] < p[i] - 1e-9 * m[i] {
                return Err(format!(
                    "s_{i} τ_{i} = {} below the preload {} (τ = {tau:?})",
                    s[i] * tau[i],
                    p[i]
                ));
            }
        }
    }
    Ok(())
}

/// `max_i |τ_i| / τmax_i`, written here.
pub fn util<const N: usize>(tau: &SVector<f64, N>, m: &SVector<f64, N>) -> f64 {
    (0..N).map(|i| tau[i].abs() / m[i]).fold(0.0, f64::max)
}

/// `Distributor::stiffen` read into the fields these tests check: the torques, their
/// utilisation, `K` at them and the target's value.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Stiffest<const N: usize, const M: usize> {
    pub tau: SVector<f64, N>,
    pub utilisation: f64,
    pub stiffness: SMatrix<f64, M, M>,
    pub value: f64,
}

/// The stiffest admissible torques within `limits`, through the robot-level verb.
pub fn stiffest<R, const N: usize, const M: usize>(
    robot: &R,
    x: &SVector<f64, M>,
    w: &SVector<f64, M>,
    k: &SVector<f64, N>,
    limits: &Limits<N>,
    target: kinegen::distribution::StiffnessTarget<M>,
) -> Result<Stiffest<N, M>, kinegen::distribution::DistributionError>
where
    R: kinegen::ParallelRobot<N, M> + ?Sized,
    kinegen::nalgebra::Const<M>: kinegen::task::TaskDim,
{
    let d = kinegen::distribution::Distributor::new(robot)
        .with_limits(*limits)
        .stiffen(x, w, k, target)?;
    let s = d.stiffness.expect("stiffen reports the stiffness");
    Ok(Stiffest {
        tau: d.tau,
        utilisation: d.utilisation.expect("stiffen reports the utilisation"),
        stiffness: s.matrix,
        value: s.value,
    })
}
