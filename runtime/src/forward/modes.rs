//! Every assembly mode at the measured angles (docs/model.md §10).

use alloc::vec::Vec;
use core::cmp::Ordering;

use nalgebra::{ComplexField, Const, SMatrix, SVector, Vector2};

use super::resultant::{self, Circle, Eliminant};
use super::{
    wrap_angle, AssemblyMode, ForwardError, CLOSURE_TOLERANCE, ORIENTATION_TOLERANCE,
    POSITION_TOLERANCE,
};
use crate::task::TaskDim;
use crate::{ChainGeometry, Elbow, ParallelRobot};

/// A triple whose eliminant is this close to identically zero (relative, see
/// [`Eliminant::measure`]) has a continuum of solutions and cannot locate the modes.
const DEGENERATE_MEASURE: f64 = 1e-10;

/// Candidates further than this (relative to the robot's size) from closing any chain are not
/// polished: a root is found to ~1e-12, a split double root to ~1e-8, the other intersection
/// point of two circles is off by the robot's size.
const CANDIDATE_GATE: f64 = 1e-3;

/// Circles whose centres and radii agree to this (relative to the robot's size) are one circle.
const CONCENTRIC: f64 = 1e-9;

/// Newton iterations of the polish; from a simple root 2 or 3 are used, from a double root
/// (modes about to merge, where convergence is linear) up to about 30.
const POLISH_ITERATIONS: usize = 40;

/// A chain whose two elbow solutions are within this angle (rad) of each other at the base is
/// at a singularity: it is reported on its declared side, where `IK` also gives `θ_i`.
const SAME_ELBOW: f64 = 1e-9;

/// Every assembly mode of `robot` at the measured angles `theta` (docs/model.md §10): every pose
/// that closes all the loops, with either elbow on each chain.
///
/// `theta` are the actuator angles in rad (any real values). Each elbow is then known,
/// `B_i = A_i + a_i (cos θ_i, sin θ_i)`, and a mode is a pose with `|P_i − B_i| = b_i` for
/// every chain, found as follows:
///
/// - **Point task** (`M = 2`): the intersections of two of the circles `(B_i, b_i)` (the pair
///   with the farthest-apart centres), at most 2, kept if every other circle passes through them.
///   A five-bar (`N = 2`) has at most two modes, a robot with `N ≥ 3` usually one.
/// - **Pose task** (`M = 3`, `N ≥ 3`): eliminating `C` from three chains leaves a real
///   trigonometric polynomial of degree 3 in `γ`, at most 6 roots. Its coefficients are the
///   discrete Fourier transform of exact samples; all its roots are the eigenvalues of a
///   companion matrix after a half-angle substitution whose pole is put where `|f|` is largest
///   (so no root is lost at `γ = π`). Each root near the real axis gives `C` as the
///   intersections of two of the circles `(B_i − R(γ) c_i, b_i)`. With `N ≥ 4` the two triples
///   farthest from degenerate are used (a triple can be degenerate where the robot is not).
///
/// Every candidate is polished by Newton's method on the full loop equations (all `N` chains)
/// and kept only if it closes every chain to [`CLOSURE_TOLERANCE`]. Nothing is skipped: every
/// mode's `γ` is a root of the polynomial, every root is an eigenvalue, and every mode at that
/// `γ` is one of the two intersection points.
///
/// The list holds each mode once (modes closer than [`POSITION_TOLERANCE`] in `C` and
/// [`ORIENTATION_TOLERANCE`] in `γ` are one), orientations wrapped to `(−π, π]`. Order: the
/// declared modes (every elbow on its declared side, where `IK(pose) = θ`) first, then by the
/// number of elbows off their declared side, then by `γ`, `x`, `y` ascending. An empty list
/// means no pose closes the loops: the angles are outside the robot's reach, or (with `N > M`)
/// the encoders disagree. For those, [`solve`](super::solve) finds the least-squares pose.
///
/// Near a singularity of the whole robot two modes come together; they are reported as two
/// until they are within the tolerances above, then as one (docs/model.md §10).
///
/// # Errors
/// [`ForwardError::NonFiniteInput`] for a non-finite angle, [`ForwardError::InvalidGeometry`]
/// for a runtime length that is not finite and positive (or a non-finite base or attachment),
/// [`ForwardError::Degenerate`] when the modes form a continuum (also for a pose robot with
/// fewer than 3 chains, which has a degree of freedom left), [`ForwardError::RootFinding`] if
/// the eigenvalue solver fails.
///
/// # Example
/// ```
/// use kinegen::forward::assembly_modes;
/// use kinegen::nalgebra::Vector3;
/// use kinegen::reference::R1;
/// use kinegen::ParallelRobot;
///
/// let theta = R1.inverse_kinematics(&Vector3::zeros());
/// let modes = assembly_modes(&R1, &theta)?;
/// assert_eq!(modes.len(), 2);
/// // Home, and another pose that closes all three loops with the same elbows: γ ≈ −83.27°.
/// // Both are declared, so they are listed by γ.
/// assert!(modes.iter().all(|m| m.declared));
/// assert!(modes[1].pose.norm() < 1e-9);
/// assert!((modes[0].pose.z.to_degrees() + 83.27).abs() < 0.01);
/// # Ok::<(), kinegen::forward::ForwardError>(())
/// ```
pub fn assembly_modes<R, const N: usize, const M: usize>(
    robot: &R,
    theta: &SVector<f64, N>,
) -> Result<Vec<AssemblyMode<N, M>>, ForwardError>
where
    R: ParallelRobot<N, M> + ?Sized,
    Const<M>: TaskDim,
{
    if theta.iter().any(|v| !v.is_finite()) {
        return Err(ForwardError::NonFiniteInput);
    }
    let chains = robot.chains();
    check_geometry(&chains)?;
    let elbows: [Vector2<f64>; N] = core::array::from_fn(|i| {
        let (s, c) = ComplexField::sin_cos(theta[i]);
        Vector2::new(chains[i].base[0], chains[i].base[1]) + chains[i].proximal * Vector2::new(c, s)
    });
    let frame = Frame::new(&chains, &elbows);
    let circles: [Circle; N] = core::array::from_fn(|i| frame.circle(&chains[i], &elbows[i]));

    // Candidate poses (C normalised, γ), before polishing.
    let mut candidates: Vec<([f64; 2], f64)> = Vec::new();
    if M == 2 {
        for c in intersections(&circles, 0.0)? {
            candidates.push((c, 0.0));
        }
    } else {
        if N < 3 {
            return Err(ForwardError::Degenerate);
        }
        for triple in best_triples(&circles)? {
            let mut roots = [0.0; 6];
            let count =
                resultant::real_roots(&triple, &mut roots).ok_or(ForwardError::RootFinding)?;
            for &gamma in &roots[..count] {
                for c in intersections(&circles, gamma)? {
                    candidates.push((c, gamma));
                }
            }
        }
    }

    let mut found: Vec<(AssemblyMode<N, M>, f64)> = Vec::new();
    for (c, gamma) in candidates {
        if !near_closing(&circles, c, gamma) {
            continue;
        }
        let x0 = SVector::<f64, M>::from_fn(|k, _| {
            [frame.origin[0] + frame.scale * c[0], frame.origin[1] + frame.scale * c[1], gamma][k]
        });
        let (x, closure) = polish(robot, &chains, &elbows, x0, frame.scale);
        // (`closure` is never NaN: a NaN residual counts as infinite.)
        if closure > CLOSURE_TOLERANCE {
            continue;
        }
        // A mode where every chain puts C on one circle lies on a continuum of modes (a
        // multiple root, so its γ from the eigenvalues was too rough to tell before polishing).
        let gamma = if M == 3 { x[2] } else { 0.0 };
        if concentric(&circles, gamma) {
            return Err(ForwardError::Degenerate);
        }
        let mode = classify(robot, &chains, &elbows, x);
        match found.iter_mut().find(|(m, _)| same_mode(&m.pose, &mode.pose)) {
            Some(existing) if closure < existing.1 => *existing = (mode, closure),
            Some(_) => {}
            None => found.push((mode, closure)),
        }
    }
    let mut modes: Vec<AssemblyMode<N, M>> = found.into_iter().map(|(m, _)| m).collect();
    let declared: [Elbow; N] = core::array::from_fn(|i| chains[i].elbow);
    modes.sort_by(|a, b| order(&declared, a, b));
    Ok(modes)
}

/// Every length finite and positive, every base and attachment finite.
fn check_geometry(chains: &[ChainGeometry]) -> Result<(), ForwardError> {
    for (chain, c) in chains.iter().enumerate() {
        let ok = c.proximal.is_finite()
            && c.proximal > 0.0
            && c.distal.is_finite()
            && c.distal > 0.0
            && c.base.iter().chain(c.platform.iter().flatten()).all(|v| v.is_finite());
        if !ok {
            return Err(ForwardError::InvalidGeometry { chain });
        }
    }
    Ok(())
}

/// The normalisation of the loop equations: origin at the mean elbow, lengths divided by the
/// largest of every `b_i`, `|c_i|` and `|B_i − origin|`.
struct Frame {
    origin: [f64; 2],
    scale: f64,
}

impl Frame {
    fn new<const N: usize>(chains: &[ChainGeometry; N], elbows: &[Vector2<f64>; N]) -> Frame {
        let mean = elbows.iter().fold(Vector2::zeros(), |s, b| s + b) / N as f64;
        let mut scale: f64 = 0.0;
        for (c, b) in chains.iter().zip(elbows) {
            let attach = c.platform.unwrap_or([0.0; 2]);
            scale = scale
                .max(c.distal)
                .max(ComplexField::hypot(attach[0], attach[1]))
                .max((b - mean).norm());
        }
        Frame { origin: [mean.x, mean.y], scale }
    }

    fn circle(&self, chain: &ChainGeometry, elbow: &Vector2<f64>) -> Circle {
        let attach = chain.platform.unwrap_or([0.0; 2]);
        Circle {
            elbow: [
                (elbow.x - self.origin[0]) / self.scale,
                (elbow.y - self.origin[1]) / self.scale,
            ],
            distal: chain.distal / self.scale,
            attach: [attach[0] / self.scale, attach[1] / self.scale],
        }
    }
}

/// The eliminants of the one or two triples of chains farthest from degenerate.
fn best_triples<const N: usize>(circles: &[Circle; N]) -> Result<Vec<Eliminant>, ForwardError> {
    let mut best: Vec<Eliminant> = Vec::with_capacity(3);
    for i in 0..N {
        for j in i + 1..N {
            for k in j + 1..N {
                let e = resultant::eliminant(&[circles[i], circles[j], circles[k]]);
                if e.measure.is_nan() || e.measure <= DEGENERATE_MEASURE {
                    continue;
                }
                best.push(e);
                best.sort_by(|a, b| b.measure.total_cmp(&a.measure));
                best.truncate(2);
            }
        }
    }
    if best.is_empty() {
        return Err(ForwardError::Degenerate);
    }
    Ok(best)
}

/// The circle chain `l` puts `C` on at orientation `gamma`: centre `B_l − R(γ) c_l`, radius
/// `b_l` (normalised).
fn centre(c: &Circle, cs: (f64, f64)) -> [f64; 2] {
    let (s, co) = cs;
    [
        c.elbow[0] - (co * c.attach[0] - s * c.attach[1]),
        c.elbow[1] - (s * c.attach[0] + co * c.attach[1]),
    ]
}

/// The (at most two) points on both circles of the pair with the farthest-apart centres, at
/// orientation `gamma` (normalised). Every point on all circles is among them. Where the circles
/// miss by a little (a root found to rounding), the tangent point is returned for the polish to
/// decide. All centres in one place: `Degenerate` if every radius is also equal
/// ([`concentric`]), else nothing.
fn intersections<const N: usize>(
    circles: &[Circle; N],
    gamma: f64,
) -> Result<Vec<[f64; 2]>, ForwardError> {
    let cs = ComplexField::sin_cos(gamma);
    let centres: [[f64; 2]; N] = core::array::from_fn(|l| centre(&circles[l], cs));
    let (mut p, mut q, mut far) = (0, 0, -1.0f64);
    for i in 0..N {
        for j in i + 1..N {
            let d =
                ComplexField::hypot(centres[j][0] - centres[i][0], centres[j][1] - centres[i][1]);
            if d > far {
                (p, q, far) = (i, j, d);
            }
        }
    }
    if far.is_nan() || far <= CONCENTRIC {
        if concentric(circles, gamma) {
            return Err(ForwardError::Degenerate);
        }
        return Ok(Vec::new());
    }
    let (o, rp, rq) = (centres[p], circles[p].distal, circles[q].distal);
    let d = [centres[q][0] - o[0], centres[q][1] - o[1]];
    let d2 = d[0] * d[0] + d[1] * d[1];
    // Foot along d (as a fraction of |d|) and the half-chord, both over |d|.
    let along = (rp * rp - rq * rq + d2) / (2.0 * d2);
    let h2 = rp * rp / d2 - along * along;
    let h = ComplexField::sqrt(h2.max(0.0));
    let foot = [o[0] + along * d[0], o[1] + along * d[1]];
    let mut out = Vec::with_capacity(2);
    out.push([foot[0] - h * d[1], foot[1] + h * d[0]]);
    if h > 0.0 {
        out.push([foot[0] + h * d[1], foot[1] - h * d[0]]);
    }
    Ok(out)
}

/// Every circle `(B_l − R(γ) c_l, b_l)` the same circle (normalised, within [`CONCENTRIC`]):
/// then every point of it closes every loop, a continuum of modes.
fn concentric<const N: usize>(circles: &[Circle; N], gamma: f64) -> bool {
    let cs = ComplexField::sin_cos(gamma);
    let o = centre(&circles[0], cs);
    circles.iter().all(|c| {
        let p = centre(c, cs);
        ComplexField::hypot(p[0] - o[0], p[1] - o[1]) <= CONCENTRIC
            && ComplexField::abs(c.distal - circles[0].distal) <= CONCENTRIC
    })
}

/// Whether `(C, γ)` (normalised) is within [`CANDIDATE_GATE`] of closing every chain.
fn near_closing<const N: usize>(circles: &[Circle; N], c: [f64; 2], gamma: f64) -> bool {
    let cs = ComplexField::sin_cos(gamma);
    circles.iter().all(|circle| {
        let o = centre(circle, cs);
        let d = ComplexField::hypot(c[0] - o[0], c[1] - o[1]);
        ComplexField::abs(d - circle.distal) <= CANDIDATE_GATE
    })
}

/// `max_l ||P_l − B_l| − b_l| / b_l` at `x`.
fn closure<R, const N: usize, const M: usize>(
    robot: &R,
    chains: &[ChainGeometry; N],
    elbows: &[Vector2<f64>; N],
    x: &SVector<f64, M>,
) -> f64
where
    R: ParallelRobot<N, M> + ?Sized,
{
    let ends = robot.attachment_points(x);
    let mut worst: f64 = 0.0;
    for l in 0..N {
        let e =
            ComplexField::abs((ends[l] - elbows[l]).norm() - chains[l].distal) / chains[l].distal;
        // A NaN must not pass as closing.
        worst = if e.is_nan() { f64::INFINITY } else { worst.max(e) };
    }
    worst
}

/// Newton's method (Gauss–Newton for `N > M`) on `r_l = (|P_l − B_l|² − b_l²) / (2 b_l)` for
/// every chain, in mm with `γ` scaled by `scale` (mm) so the columns are alike. Returns the
/// iterate that closes best and its [`closure`].
fn polish<R, const N: usize, const M: usize>(
    robot: &R,
    chains: &[ChainGeometry; N],
    elbows: &[Vector2<f64>; N],
    x0: SVector<f64, M>,
    scale: f64,
) -> (SVector<f64, M>, f64)
where
    R: ParallelRobot<N, M> + ?Sized,
{
    let mut x = x0;
    let mut best = (x0, closure(robot, chains, elbows, &x0));
    for _ in 0..POLISH_ITERATIONS {
        if best.1 <= 1e-14 {
            break;
        }
        let ends = robot.attachment_points(&x);
        let mut g = SMatrix::<f64, M, M>::zeros();
        let mut rhs = SVector::<f64, M>::zeros();
        for l in 0..N {
            let b = chains[l].distal;
            let v = ends[l] - elbows[l];
            let r = (v.norm_squared() - b * b) / (2.0 * b);
            let mut row = SVector::<f64, M>::zeros();
            row[0] = v.x / b;
            row[1] = v.y / b;
            if M == 3 {
                // ∂P_l/∂γ = perp(q_l), q_l = P_l − C.
                let q = Vector2::new(ends[l].x - x[0], ends[l].y - x[1]);
                row[2] = (q.x * v.y - q.y * v.x) / (b * scale);
            }
            g += row * row.transpose();
            rhs += row * r;
        }
        let Some(delta) = solve_spd(g, rhs) else { break };
        let mut next = x;
        for k in 0..M {
            next[k] -= if k == 2 { delta[k] / scale } else { delta[k] };
        }
        if next.iter().any(|v| !v.is_finite()) {
            break;
        }
        x = next;
        let e = closure(robot, chains, elbows, &x);
        if e < best.1 {
            best = (x, e);
        }
    }
    best
}

/// `g⁻¹ rhs` for a symmetric positive semi-definite `g` by Cholesky, with a tiny damping
/// (`1e-12 · tr g`) where `g` is singular (a double root: modes merging).
fn solve_spd<const M: usize>(
    g: SMatrix<f64, M, M>,
    rhs: SVector<f64, M>,
) -> Option<SVector<f64, M>> {
    if let Some(ch) = g.cholesky() {
        return Some(ch.solve(&rhs));
    }
    let damped = g + SMatrix::<f64, M, M>::identity() * (1e-12 * g.trace());
    damped.cholesky().map(|ch| ch.solve(&rhs))
}

/// The elbows of the mode at `x` and whether they are the declared ones.
fn classify<R, const N: usize, const M: usize>(
    robot: &R,
    chains: &[ChainGeometry; N],
    elbows: &[Vector2<f64>; N],
    mut x: SVector<f64, M>,
) -> AssemblyMode<N, M>
where
    R: ParallelRobot<N, M> + ?Sized,
{
    if M == 3 {
        x[2] = wrap_angle(x[2]);
    }
    let ends = robot.attachment_points(&x);
    let sides: [Elbow; N] = core::array::from_fn(|l| {
        let a = Vector2::new(chains[l].base[0], chains[l].base[1]);
        let (ap, ab) = (ends[l] - a, elbows[l] - a);
        let cross = ap.x * ab.y - ap.y * ab.x;
        let reach = ap.norm() * chains[l].proximal;
        // The two elbow solutions are 2·asin(h / a) apart as seen from A_l, h = |cross| / |AP|.
        let apart = if reach > 0.0 {
            2.0 * ComplexField::asin((ComplexField::abs(cross) / reach).min(1.0))
        } else {
            0.0
        };
        if apart <= SAME_ELBOW {
            chains[l].elbow
        } else if cross > 0.0 {
            Elbow::Left
        } else {
            Elbow::Right
        }
    });
    let declared = sides.iter().zip(chains).all(|(s, c)| *s == c.elbow);
    AssemblyMode { pose: x, elbows: sides, declared }
}

/// One mode twice: `C` within [`POSITION_TOLERANCE`] and `γ` within [`ORIENTATION_TOLERANCE`].
fn same_mode<const M: usize>(a: &SVector<f64, M>, b: &SVector<f64, M>) -> bool {
    let position = ComplexField::hypot(a[0] - b[0], a[1] - b[1]);
    let orientation = if M == 3 { ComplexField::abs(wrap_angle(a[2] - b[2])) } else { 0.0 };
    position <= POSITION_TOLERANCE && orientation <= ORIENTATION_TOLERANCE
}

/// Declared first, then fewer elbows off their declared side (`declared` holds the declared
/// elbows), then `γ`, `x`, `y` ascending.
fn order<const N: usize, const M: usize>(
    declared: &[Elbow; N],
    a: &AssemblyMode<N, M>,
    b: &AssemblyMode<N, M>,
) -> Ordering {
    let off =
        |m: &AssemblyMode<N, M>| m.elbows.iter().zip(declared).filter(|(e, d)| e != d).count();
    let key = |m: &AssemblyMode<N, M>| {
        let g = if M == 3 { m.pose[2] } else { 0.0 };
        [g, m.pose[0], m.pose[1]]
    };
    let (ka, kb) = (key(a), key(b));
    b.declared
        .cmp(&a.declared)
        .then_with(|| off(a).cmp(&off(b)))
        .then_with(|| ka[0].total_cmp(&kb[0]))
        .then_with(|| ka[1].total_cmp(&kb[1]))
        .then_with(|| ka[2].total_cmp(&kb[2]))
}
