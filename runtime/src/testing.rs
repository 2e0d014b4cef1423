//! Test helpers for downstream users: check any robot's `J` and `H` against central differences.
//!
//! ```
//! # use kinegen::{Robot, nalgebra::Vector2};
//! #[derive(Robot)]
//! #[robot(task = "point")]
//! #[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
//! #[chain(base = [400.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "right")]
//! struct Pair;
//!
//! let report = kinegen::testing::check_derivatives(&Pair, &[Vector2::new(200.0, 100.0)]);
//! assert!(report.passed(), "{report}");
//! // An empty pose list checks nothing, and is not a pass.
//! assert!(!kinegen::testing::check_derivatives(&Pair, &[]).passed());
//! ```

use core::fmt;

use nalgebra::{ComplexField, SVector};

use crate::{ChainGeometry, ParallelRobot};

/// The relative disagreement, beyond the finite differences' own error bound, above which
/// [`check_derivatives`] reports a failure.
pub const TOLERANCE: f64 = 1e-6;

/// The coarsest error bound (relative) at which a pose still counts as checked. Closer than about
/// 1e-9 mm to an annulus edge the finite differences resolve nothing useful; such a pose counts as
/// [`unresolved`](DerivativeReport::unresolved), not as a pass.
pub const MAX_RESOLUTION: f64 = 1e-2;

// The error bound of the stencil (why `check_pose` accepts what it accepts).
//
// `D_h f = (8(f(x+h) − f(x−h)) − (f(x+2h) − f(x−2h))) / 12h` estimates `f′`, with f = θ_i for a
// column of `J` and f = J_ip for a column of `H`. Its error is at most
//
//     T + 1.5·e_f/h + e_f′,    T = C·(h/δ)⁴·|f′|,    e_f = K·ε·(R·|∇f| + |f|).
//
// Truncation `T`: `f′ − D_h f = −h⁴ f⁽⁵⁾(ξ)/30` for some `|ξ − x| ≤ 2h`. The singularities of θ_i
// are the edges of chain i's annulus (there r_i = 0, docs/model.md §3-4; for a_i = b_i the inner
// edge is the base joint), so f is analytic within δ_i of x, δ_i the distance to the nearer edge.
// Cauchy's estimate on the circle of radius δ/2 about ξ (inside that disc, since 2h ≤ δ/10):
// `|f⁽⁵⁾(ξ)| ≤ 4!·max|f′|/(δ/2)⁴`, and on that circle, at least 0.4δ from the edge, |f′| exceeds
// its value at x by at most 2.5² (|f′| grows at worst like 1/distance², H near a base joint; like
// distance^(−1/2) and ^(−3/2) near the other edges). So `C = 4!·2⁴·2.5²/30 = 80`.
//
// Rounding `1.5·e_f/h`: the stencil weights (1, 8, 8, 1)/12h turn independent absolute errors
// `e_f` of the four values into at most `(18/12)·e_f/h`. A computed value is off by its own last
// rounding, `ε|f|`, plus the rounding of its inputs amplified by the gradient: the coordinates
// (|C|, ℓ_γ|γ|, |c_i|, |A_i|, a_i, b_i; the stencil points themselves are exact, see `dk`), and the
// cancellation in `H_i = sqrt(a_i² D_i² − g_i²)` and `g_i = (a_i² − b_i² + D_i²)/2`
// (docs/model.md §3, trig-free rewrites): θ_i is the angle of `g_i d_i + σ_i H_i perp(d_i)` and
// `|J_i| = b_i/H_i`, so rounding a²D² and g_i (of sizes a²D² and (a² + b² + D²)/2) moves θ_i by
// `|J_i|·ε·(a_i D_i/b_i + (a_i² + b_i² + D_i²)/(2 b_i))`. `R_i` is the sum of these lengths; it is
// what makes thin distal links (a_i ≫ b_i) need a coarser bound. `K` covers the operations in
// between. `|f|` and `|∇f|` are the row scales: `π` and `|J_i|` for θ_i, `|J_i|` and `|H_i|` for
// J_i, `|H_i|` and `2|H_i|/δ_i` for H_i.
//
// The exact value's own rounding `e_f′` is the same model one derivative up.
//
// Measured at 8.25·10⁶ poses within 1e-6 to 1e-3 mm of every edge (base joints included) of the
// reference robots and of random robots with links of 20 to 300 mm (the checker tests of
// `kinegen-tests`), the whole error `|f′ − D_h f|` (truncation included) reached 0.46 times the rounding part alone,
// `1.5·e_f/h + e_f′` with `K = 1`; `K = 2` keeps a factor of four, and `T` comes on top.

/// `K`: the safety factor of the rounding model.
const ROUNDING: f64 = 2.0;

/// `C`: the Cauchy constant of the truncation bound.
const TRUNCATION: f64 = 80.0;

/// The largest step as a fraction of `δ_i`: the stencil reaches `±2h`, so every point it evaluates
/// stays at least `0.9 δ_i` inside the annulus and never straddles its edge (where `θ_i` stops
/// being smooth, and beyond which it does not exist).
const MAX_STEP: f64 = 0.05;

/// What [`check_derivatives`] found over the poses it was given.
///
/// `jacobian` and `hessian` are disagreements the finite differences cannot explain: per entry,
/// the part of `|exact − central difference|` above the stencil's own error bound (truncation
/// plus rounding), relative to the largest entry of that chain's row. A correct robot gives 0;
/// anything above [`TOLERANCE`] is a real disagreement.
///
/// Read it with [`passed`](Self::passed). An empty pose list checks nothing and is **not** a
/// pass: the report then has `poses == 0`, infinite errors (so `worst() < 1e-6` is false too) and
/// prints as "no poses were checked". Nor is a pose too close to an edge to resolve anything
/// ([`unresolved`](Self::unresolved)).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DerivativeReport {
    /// The worst relative disagreement of `J` with fourth-order central differences of the
    /// inverse kinematics, beyond their error bound. `J` from
    /// [`jacobian`](ParallelRobot::jacobian) must also match `J` from
    /// [`jacobian_and_hessian`](ParallelRobot::jacobian_and_hessian).
    pub jacobian: f64,
    /// The same for `H` against central differences of `J`; [`hessian`](ParallelRobot::hessian)
    /// must also match `jacobian_and_hessian`, and each chain's slice must be symmetric.
    pub hessian: f64,
    /// The largest error bound of the central differences, relative, over the poses: a relative
    /// error below `resolution + TOLERANCE` may go unseen. About 1e-10 well inside the workspace,
    /// 2e-6 at 1e-4 mm from an annulus edge and 1e-4 at 1e-6 mm.
    pub resolution: f64,
    /// How many poses were checked.
    pub poses: usize,
    /// How many of them could not be checked: on or outside an annulus edge, a non-finite result,
    /// or an error bound above [`MAX_RESOLUTION`] (closer than about 1e-9 mm to an edge). Each
    /// counts as an infinite error in `jacobian` and `hessian`.
    pub unresolved: usize,
    /// The index (in the pose list) of the pose with the largest disagreement, if any entry
    /// disagreed beyond the error bound at all.
    pub worst_pose: Option<usize>,
}

impl DerivativeReport {
    /// The larger of the two disagreements.
    pub fn worst(&self) -> f64 {
        self.jacobian.max(self.hessian)
    }

    /// Whether at least one pose was checked, every pose could be, and `J` and `H` agree with the
    /// central differences at every one (no disagreement above [`TOLERANCE`]).
    pub fn passed(&self) -> bool {
        self.poses > 0 && self.unresolved == 0 && self.worst() <= TOLERANCE
    }
}

impl fmt::Display for DerivativeReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.poses == 0 {
            return write!(f, "no poses were checked: an empty pose list proves nothing");
        }
        let verdict = if self.passed() { "agree with" } else { "DO NOT agree with" };
        write!(
            f,
            "J and H {verdict} central differences at {} poses: beyond the finite differences' \
             error bound, J is off by {:e} and H by {:e} relative (tolerance {TOLERANCE:e}; \
             resolution {:e})",
            self.poses, self.jacobian, self.hessian, self.resolution
        )?;
        if self.unresolved > 0 {
            write!(f, "; {} poses could not be checked", self.unresolved)?;
        }
        if let Some(i) = self.worst_pose {
            write!(f, "; worst at pose {i}")?;
        }
        Ok(())
    }
}

/// Compares `J` with central differences of the inverse kinematics and `H` with central
/// differences of `J` at each pose, and reports the disagreement the differences' own error
/// cannot explain (see [`DerivativeReport`]).
///
/// Poses must be reachable and regular, strictly inside every chain's annulus
/// `|a_i − b_i| < |P_i − A_i| < a_i + b_i` (docs/model.md §4). Any distance from an edge works,
/// but the closer, the coarser the check ([`DerivativeReport::resolution`]).
///
/// The differences are fourth-order (five-point stencil), per chain with a step chosen from its
/// distance `δ_i` to the nearer edge of its annulus (capped at the mean link length): near an edge
/// `θ_i` varies like the square root of that distance, so it is the length that matters. The step
/// balances the stencil's truncation error, `80·(h/δ_i)⁴` relative, against its rounding error,
/// about `ε·R_i/h` with `R_i` the size of the coordinates and lengths involved, stays below
/// `δ_i/20` (the stencil never straddles the edge) and is the step actually representable at
/// the pose (`(x + h) − x`). An entry fails when its error exceeds that bound by more than
/// [`TOLERANCE`] of its row's largest entry. The orientation `γ` of the pose task is measured as
/// an arc of radius `ℓ_γ = max(mean link, max |c_i|)`, so every column is per mm (docs/model.md
/// §9). Angles wrap at `±π`: differences of `θ` are taken modulo `2π`.
pub fn check_derivatives<R, const N: usize, const M: usize>(
    robot: &R,
    poses: &[SVector<f64, M>],
) -> DerivativeReport
where
    R: ParallelRobot<N, M> + ?Sized,
{
    let mut report = DerivativeReport {
        jacobian: 0.0,
        hessian: 0.0,
        resolution: 0.0,
        poses: poses.len(),
        unresolved: 0,
        worst_pose: None,
    };
    if poses.is_empty() {
        report.jacobian = f64::INFINITY;
        report.hessian = f64::INFINITY;
        report.resolution = f64::INFINITY;
        return report;
    }
    let chains = robot.chains();
    let mut worst = 0.0;
    for (index, x) in poses.iter().enumerate() {
        let mut pose = check_pose(robot, &chains, x);
        // A pose the differences cannot resolve proves nothing: an infinite error, so that
        // `worst() < 1e-6` rejects it as `passed()` does.
        if pose.resolution.is_nan() || pose.resolution > MAX_RESOLUTION {
            report.unresolved += 1;
            pose.jacobian = f64::INFINITY;
            pose.hessian = f64::INFINITY;
        }
        report.jacobian = report.jacobian.max(pose.jacobian);
        report.hessian = report.hessian.max(pose.hessian);
        report.resolution = report.resolution.max(pose.resolution);
        let w = pose.jacobian.max(pose.hessian);
        if w > worst {
            worst = w;
            report.worst_pose = Some(index);
        }
    }
    report
}

/// The result at one pose, as in [`DerivativeReport`].
struct PoseCheck {
    jacobian: f64,
    hessian: f64,
    resolution: f64,
}

impl PoseCheck {
    const FAILED: PoseCheck =
        PoseCheck { jacobian: f64::INFINITY, hessian: f64::INFINITY, resolution: f64::INFINITY };
}

/// One chain's scales at a pose (per mm: `γ` as the arc `ℓ_γ γ`).
#[derive(Copy, Clone, Default)]
struct Scales {
    /// `δ_i`, mm.
    delta: f64,
    /// `R_i`, mm.
    reach: f64,
    /// `|J_i|`: the largest entry of the chain's row of `J`.
    j: f64,
    /// `|H_i|`: the largest entry of the chain's Hessian.
    h: f64,
    /// The step that minimises the error bound, mm.
    step: f64,
}

impl Scales {
    /// `e_f = K·ε·(R·|∇f| + |f|)` for `θ_i`, `J_i` and `H_i` (see the comment on the bound).
    fn rounding(&self) -> (f64, f64, f64) {
        let k = ROUNDING * f64::EPSILON;
        let theta = k * (self.reach * self.j + core::f64::consts::PI);
        let j = k * (self.reach * self.h + self.j);
        let h = k * (self.reach * 2.0 * self.h / self.delta + self.h);
        (theta, j, h)
    }

    /// The error bounds `T + 1.5·e_f/h + e_f′` of the stencil for `J_i` and `H_i` at the step `h`.
    fn bounds(&self, h: f64) -> (f64, f64) {
        let (e_theta, e_j, e_h) = self.rounding();
        let t = TRUNCATION * (h / self.delta).powi(4);
        (t * self.j + 1.5 * e_theta / h + e_j, t * self.h + 1.5 * e_j / h + e_h)
    }
}

fn check_pose<R, const N: usize, const M: usize>(
    robot: &R,
    chains: &[ChainGeometry; N],
    x: &SVector<f64, M>,
) -> PoseCheck
where
    R: ParallelRobot<N, M> + ?Sized,
{
    let ell = chains.iter().map(|c| c.proximal + c.distal).sum::<f64>() / (2 * N) as f64;
    let ell_gamma = chains
        .iter()
        .filter_map(|c| c.platform)
        .fold(ell, |l, c| l.max(ComplexField::hypot(c[0], c[1])));
    // Column weights: `J_ik·w_k` is per mm for every k (x and y in mm, γ as the arc ℓ_γ γ); a
    // step of h in the arc moves every P_i by at most h.
    let w = |k: usize| if k < 2 { 1.0 } else { 1.0 / ell_gamma };
    let coordinates = (0..M).map(|k| ComplexField::abs(x[k]) / w(k)).sum::<f64>();

    let (j, hess) = robot.jacobian_and_hessian(x);
    let j_alone = robot.jacobian(x);
    let h_alone = robot.hessian(x);
    let ends = robot.attachment_points(x);
    let mut scales = [Scales::default(); N];
    for (i, (c, s)) in chains.iter().zip(scales.iter_mut()).enumerate() {
        let p = ends[i];
        let (a, b) = (c.proximal, c.distal);
        let d = ComplexField::hypot(p.x - c.base[0], p.y - c.base[1]);
        s.delta = ell.min(d - ComplexField::abs(a - b)).min(a + b - d);
        s.reach = coordinates
            + ComplexField::hypot(p.x - x[0], p.y - x[1])
            + ComplexField::abs(c.base[0])
            + ComplexField::abs(c.base[1])
            + a
            + b
            + a * d / b
            + (a * a + b * b + d * d) / (2.0 * b);
        for k in 0..M {
            s.j = s.j.max(ComplexField::abs(j[(i, k)]) * w(k));
            for p in 0..M {
                s.h = s.h.max(ComplexField::abs(hess[k][(i, p)]) * w(k) * w(p));
            }
        }
        // On or outside the edge, or a non-finite result: nothing to difference.
        let usable = s.delta > 0.0 && s.reach.is_finite() && s.j.is_finite() && s.h.is_finite();
        if !usable || s.j == 0.0 || s.h == 0.0 {
            return PoseCheck::FAILED;
        }
        // The minimum over h of `C·(h/δ)⁴ + 1.5·K·ε·ρ/h` (relative), ρ the length that turns the
        // rounding of both checks into relative terms.
        let rho = s.reach + core::f64::consts::PI / s.j + s.j / s.h;
        let ratio = 1.5 * ROUNDING * f64::EPSILON * rho / (4.0 * TRUNCATION * s.delta);
        s.step = s.delta * ComplexField::powf(ratio, 0.2).min(MAX_STEP);
    }

    let mut out = PoseCheck { jacobian: 0.0, hessian: 0.0, resolution: 0.0 };
    // The separate methods against the shared body, and the symmetry of each chain's Hessian
    // (docs/model.md §3): two evaluations of one value, each within its rounding bound.
    for (i, s) in scales.iter().enumerate() {
        let (_, e_j, e_h) = s.rounding();
        for k in 0..M {
            let err = ComplexField::abs(j_alone[(i, k)] - j[(i, k)]) * w(k);
            out.jacobian = out.jacobian.max(excess(err, 2.0 * e_j, s.j));
            for p in 0..M {
                let ww = w(k) * w(p);
                let err = ComplexField::abs(h_alone[k][(i, p)] - hess[k][(i, p)]) * ww;
                out.hessian = out.hessian.max(excess(err, 2.0 * e_h, s.h));
                let err = ComplexField::abs(hess[p][(i, k)] - hess[k][(i, p)]) * ww;
                out.hessian = out.hessian.max(excess(err, 2.0 * e_h, s.h));
            }
        }
    }

    // Chains whose steps are within a factor 2 share one stencil, with the group's smallest step.
    let mut done = [false; N];
    while let Some(first) = (0..N).filter(|&i| !done[i]).min_by(|&a, &b| {
        scales[a].step.partial_cmp(&scales[b].step).unwrap_or(core::cmp::Ordering::Equal)
    }) {
        let h0 = scales[first].step;
        let mut group = [false; N];
        for i in 0..N {
            if !done[i] && scales[i].step <= 2.0 * h0 {
                group[i] = true;
                done[i] = true;
            }
        }
        for k in 0..M {
            // The step actually taken: `(x_k + s) − x_k` is exact, so `x_k + dk` is exactly the
            // point evaluated and the quotient divides by the true distance (dividing by the
            // requested step is off by up to ulp(x_k)/s, 1e-6 relative at x_k = 200 mm and
            // s = 1e-8 mm). `x_k − dk` and `x_k ± 2dk` are exact too unless the stencil crosses a
            // power of two, where a point is off by half an ulp, within the rounding bound.
            let dk = (x[k] + h0 * w(k)) - x[k];
            if dk.is_nan() || dk <= 0.0 {
                return PoseCheck::FAILED;
            }
            let h = dk / w(k);
            let at = |t: f64| {
                let mut y = *x;
                y[k] += t * dk;
                (robot.inverse_kinematics(&y), robot.jacobian(&y))
            };
            let (p1, m1, p2, m2) = (at(1.0), at(-1.0), at(2.0), at(-2.0));
            for i in (0..N).filter(|&i| group[i]) {
                let s = &scales[i];
                let (u_j, u_h) = s.bounds(h);
                let dtheta =
                    (wrap(p1.0[i] - m1.0[i]) * 8.0 - wrap(p2.0[i] - m2.0[i])) / (12.0 * dk);
                let err = ComplexField::abs(j[(i, k)] - dtheta) * w(k);
                out.jacobian = out.jacobian.max(excess(err, u_j, s.j));
                for p in 0..M {
                    let dj = ((p1.1[(i, p)] - m1.1[(i, p)]) * 8.0 - (p2.1[(i, p)] - m2.1[(i, p)]))
                        / (12.0 * dk);
                    let err = ComplexField::abs(hess[k][(i, p)] - dj) * w(k) * w(p);
                    out.hessian = out.hessian.max(excess(err, u_h, s.h));
                }
                out.resolution = out.resolution.max(u_j / s.j).max(u_h / s.h);
            }
        }
    }
    out
}

/// How far `err` exceeds `bound`, relative to `scale`: 0 within the bound, infinite if either is
/// not a number (a non-finite result).
fn excess(err: f64, bound: f64, scale: f64) -> f64 {
    let e = (err - bound) / scale;
    if e.is_nan() {
        f64::INFINITY
    } else {
        e.max(0.0)
    }
}

/// `a` reduced to `[−π, π]`.
fn wrap(a: f64) -> f64 {
    let tau = 2.0 * core::f64::consts::PI;
    a - tau * ComplexField::floor(a / tau + 0.5)
}
