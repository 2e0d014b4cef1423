//! The wrench capability as a polygon (docs/model.md §11): for plots and inspection, not the hot
//! path, so it allocates (`alloc` feature) and branches. The per-pose numbers a map needs, the
//! inradii, are the branch-free functions of [`super::rated`].

use alloc::vec::Vec;

use nalgebra::{RealField, SMatrix, SVector, Vector2};

/// A convex polygon of forces (N): the set of loads the rated actuators can hold.
///
/// Vertices are counter-clockwise, the first at the smallest polar angle `≥ 0` (measured about
/// the origin, in `[0, 2π)`). Empty when no load can be held (a moment that the actuators cannot
/// hold at all, for [`wrench_polygon_at_moment`]).
#[derive(Clone, Debug, PartialEq)]
pub struct WrenchPolygon {
    vertices: Vec<Vector2<f64>>,
}

impl WrenchPolygon {
    /// The vertices (N), counter-clockwise, the first at the smallest polar angle `≥ 0`.
    pub fn vertices(&self) -> &[Vector2<f64>] {
        &self.vertices
    }

    /// Whether no load can be held.
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// The area (N²); 0 for an empty or degenerate polygon.
    pub fn area(&self) -> f64 {
        let n = self.vertices.len();
        (0..n)
            .map(|k| {
                let (a, b) = (self.vertices[k], self.vertices[(k + 1) % n]);
                a.x * b.y - a.y * b.x
            })
            .sum::<f64>()
            / 2.0
    }

    /// Whether the force `f` (N) lies in the polygon (boundary included, to a relative `1e-12`
    /// of the polygon's size).
    pub fn contains(&self, f: &Vector2<f64>) -> bool {
        let n = self.vertices.len();
        if n == 0 {
            return false;
        }
        let size = self.vertices.iter().map(|v| v.norm()).fold(0.0, f64::max);
        (0..n).all(|k| {
            let (a, b) = (self.vertices[k], self.vertices[(k + 1) % n]);
            let edge = b - a;
            let side = edge.x * (f.y - a.y) - edge.y * (f.x - a.x);
            side >= -1e-12 * size * edge.norm()
        })
    }

    /// The distance (N) from the origin to the nearest edge when the origin is inside: the
    /// largest load held in every direction. 0 when the origin is outside or on the boundary.
    pub fn inradius(&self) -> f64 {
        let n = self.vertices.len();
        if n < 3 {
            return 0.0;
        }
        (0..n)
            .map(|k| {
                let (a, b) = (self.vertices[k], self.vertices[(k + 1) % n]);
                let edge = b - a;
                // Signed distance of the origin to the edge's line, positive inside.
                (edge.x * (-a.y) - edge.y * (-a.x)) / edge.norm()
            })
            .fold(f64::INFINITY, f64::min)
            .max(0.0)
    }
}

/// A half-plane `n · F ≤ h` of forces.
#[derive(Copy, Clone)]
struct HalfPlane {
    n: Vector2<f64>,
    h: f64,
}

/// The polygon `{F : n · F ≤ h}` for every half-plane, clipped from a box of half-width
/// `bound` that contains it (Sutherland–Hodgman), with duplicate vertices removed.
fn clip(planes: &[HalfPlane], bound: f64) -> WrenchPolygon {
    let b = bound;
    let mut poly: Vec<Vector2<f64>> =
        [(-b, -b), (b, -b), (b, b), (-b, b)].into_iter().map(|(x, y)| Vector2::new(x, y)).collect();
    for plane in planes {
        if poly.is_empty() {
            break;
        }
        let mut next = Vec::with_capacity(poly.len() + 1);
        for k in 0..poly.len() {
            let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
            let (dp, dq) = (plane.n.dot(&p) - plane.h, plane.n.dot(&q) - plane.h);
            if dp <= 0.0 {
                next.push(p);
            }
            if (dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0) {
                next.push(p + (q - p) * (dp / (dp - dq)));
            }
        }
        poly = next;
    }
    let tol = 1e-12 * bound;
    let mut vertices: Vec<Vector2<f64>> = Vec::with_capacity(poly.len());
    for v in poly {
        if vertices.last().is_none_or(|last| (v - last).norm() > tol) {
            vertices.push(v);
        }
    }
    while vertices.len() > 1 && (vertices[0] - vertices[vertices.len() - 1]).norm() <= tol {
        vertices.pop();
    }
    if vertices.len() < 3 {
        vertices.clear();
    }
    // Counter-clockwise already (the box is, and clipping keeps the orientation).
    start_at_smallest_angle(&mut vertices);
    WrenchPolygon { vertices }
}

/// Rotates `vertices` so that the first has the smallest polar angle in `[0, 2π)`.
fn start_at_smallest_angle(vertices: &mut [Vector2<f64>]) {
    let angle = |v: &Vector2<f64>| {
        let a = RealField::atan2(v.y, v.x);
        if a < 0.0 {
            a + core::f64::consts::TAU
        } else {
            a
        }
    };
    if let Some(first) =
        (0..vertices.len()).min_by(|&a, &b| angle(&vertices[a]).total_cmp(&angle(&vertices[b])))
    {
        vertices.rotate_left(first);
    }
}

/// The point task's wrench capability `Z = {Jᵀτ : |τ_i| ≤ τmax_i}` (N): the exact set of forces
/// the rated actuators hold at the pose of `j` (1/mm), with ratings `tau_max` (N·mm, each
/// `> 0`). A centrally symmetric polygon (a zonotope with generators `τmax_i J_i`) with at most
/// `2N` vertices, counter-clockwise from the smallest polar angle `≥ 0` (docs/model.md §11).
///
/// Its inradius is [`wrench_inradius`](super::kernel::wrench_inradius); a force can be held iff the
/// polygon contains it, iff [`rated_min_max`](super::kernel::rated_min_max) has `u* ≤ 1`. Built from
/// the generators: with each `g_i = τmax_i J_i` turned into the upper half-plane and sorted by
/// angle, vertex `k` is `Σ_{i<k} g_i − Σ_{i≥k} g_i` (and its mirror image), exact to the
/// rounding of one sum however nearly parallel two rows are; a vertex between exactly parallel
/// generators, in the middle of an edge, is dropped. Empty for non-finite input.
///
/// # Example
/// ```
/// use kinegen::distribution::kernel::{wrench_inradius, wrench_polygon};
/// use kinegen::nalgebra::{Matrix3x2, Vector2, Vector3};
///
/// let j = Matrix3x2::<f64>::new(1.0, 0.0, 0.0, 1.0, 1.0, 1.0);
/// let tau_max = Vector3::repeat(1.0);
/// let z = wrench_polygon(&j, &tau_max);
/// assert_eq!(z.vertices().len(), 6);
/// assert!(z.contains(&Vector2::new(2.0, 2.0)) && !z.contains(&Vector2::new(2.1, 2.0)));
/// assert!((z.inradius() - wrench_inradius(&j, &tau_max)).abs() < 1e-12);
/// ```
pub fn wrench_polygon<const N: usize>(
    j: &SMatrix<f64, N, 2>,
    tau_max: &SVector<f64, N>,
) -> WrenchPolygon {
    if j.iter().chain(tau_max.iter()).any(|v| !v.is_finite()) {
        return WrenchPolygon { vertices: Vec::new() };
    }
    // Each generator turned into the upper half-plane (Z is symmetric in each), zero rows
    // dropped, in order of angle: walking from −Σ g along 2 g in that order traces half of Z
    // counter-clockwise, and the other half is its mirror image.
    let angle = |g: &Vector2<f64>| RealField::atan2(g.y, g.x);
    let mut g: Vec<Vector2<f64>> = (0..N)
        .map(|i| Vector2::new(j[(i, 0)], j[(i, 1)]) * tau_max[i])
        .filter(|g| g.x != 0.0 || g.y != 0.0)
        .map(|g| if g.y < 0.0 || (g.y == 0.0 && g.x < 0.0) { -g } else { g })
        .collect();
    g.sort_by(|a, b| angle(a).total_cmp(&angle(b)));
    // Vertex k = Σ_{i<k} g_i − Σ_{i≥k} g_i, each summed from the generators (not as a running
    // sum), so that every vertex is exact to the rounding of one sum of N terms.
    let half: Vec<Vector2<f64>> = (0..g.len())
        .map(|k| {
            g.iter()
                .enumerate()
                .fold(Vector2::zeros(), |acc, (i, gi)| if i < k { acc + gi } else { acc - gi })
        })
        .collect();
    let mut vertices: Vec<Vector2<f64>> =
        half.iter().copied().chain(half.iter().map(|v| -v)).collect();
    // Exactly parallel generators give a vertex in the middle of an edge: drop it.
    let n = vertices.len();
    let keep: Vec<bool> = (0..n)
        .map(|k| {
            let (p, v, q) = (vertices[(k + n - 1) % n], vertices[k], vertices[(k + 1) % n]);
            let (a, b) = (v - p, q - v);
            a.x * b.y - a.y * b.x != 0.0
        })
        .collect();
    let mut k = 0;
    vertices.retain(|_| {
        k += 1;
        keep[k - 1]
    });
    if vertices.len() < 3 {
        vertices.clear();
    }
    start_at_smallest_angle(&mut vertices);
    WrenchPolygon { vertices }
}

/// The pose task's force slice of the wrench capability at the moment `mz` (N·mm, about `C`):
/// the forces `(F_x, F_y)` (N) that the rated actuators hold **together with** `M_z = mz`
/// (docs/model.md §11), for `j` the pose task's `J` ([1/mm, 1/mm, 1]) and ratings `tau_max`
/// (N·mm, each `> 0`). Counter-clockwise from the smallest polar angle `≥ 0`; empty when `mz`
/// alone cannot be held.
///
/// The 3-D zonotope `{Jᵀτ : |τ_i| ≤ τmax_i}` is the intersection of the slabs
/// `|y · W| ≤ Σ_k |g_k · y|` over the facet normals `y = g_a × g_b` of the generator pairs
/// (`g_i = τmax_i J_i`); at `M_z = mz` each slab is a strip of forces. The inradius about the
/// origin is [`wrench_inradius_at_moment`](super::kernel::wrench_inradius_at_moment) (branch-free).
///
/// # Example
/// ```
/// use kinegen::distribution::kernel::{rated_min_max, wrench_polygon_at_moment};
/// use kinegen::nalgebra::{Matrix4x3, Vector3};
///
/// let j = Matrix4x3::<f64>::new(1.0, 0.0, 1.0, 0.0, 1.0, -1.0, -1.0, 0.0, 1.0, 0.0, -1.0, -1.0);
/// let tau_max = kinegen::nalgebra::Vector4::repeat(1.0);
/// let slice = wrench_polygon_at_moment(&j, &tau_max, 1.0);
/// for v in slice.vertices() {
///     // Every vertex is a wrench the actuators hold exactly at their ratings.
///     let u = rated_min_max(&j, &Vector3::new(v.x, v.y, 1.0), &tau_max).utilisation;
///     assert!((u - 1.0).abs() < 1e-9);
/// }
/// assert!(wrench_polygon_at_moment(&j, &tau_max, 4.5).is_empty());
/// ```
pub fn wrench_polygon_at_moment<const N: usize>(
    j: &SMatrix<f64, N, 3>,
    tau_max: &SVector<f64, N>,
    mz: f64,
) -> WrenchPolygon {
    if j.iter().chain(tau_max.iter()).any(|v| !v.is_finite()) || !mz.is_finite() {
        return WrenchPolygon { vertices: Vec::new() };
    }
    let g: [SVector<f64, 3>; N] = core::array::from_fn(|i| {
        SVector::<f64, 3>::new(j[(i, 0)], j[(i, 1)], j[(i, 2)]) * tau_max[i]
    });
    let bound = g.iter().map(|g| g.x.abs() + g.y.abs()).sum::<f64>() * 1.5 + f64::MIN_POSITIVE;
    let mut planes = Vec::with_capacity(N * N);
    for a in 0..N {
        for b in a + 1..N {
            // Accurate to a few ulps of itself (the plain product tilts the facet of nearly
            // parallel generators by ε / sin θ).
            let y = SVector::<f64, 3>::from(super::min_max3::cross_accurate(
                [g[a].x, g[a].y, g[a].z],
                [g[b].x, g[b].y, g[b].z],
            ));
            let scale = y.norm();
            if scale <= 1e-14 * g[a].norm() * g[b].norm() {
                continue; // parallel generators: no facet
            }
            let y = y / scale;
            let h: f64 = g.iter().map(|gk| y.dot(gk).abs()).sum();
            let planar = Vector2::new(y.x, y.y);
            // |planar · F + y_z mz| ≤ h as two half-planes; a facet parallel to the slice
            // (planar = 0) either holds for every F or for none.
            if planar.norm() <= 1e-14 {
                if (y.z * mz).abs() > h {
                    return WrenchPolygon { vertices: Vec::new() };
                }
                continue;
            }
            planes.push(HalfPlane { n: planar, h: h - y.z * mz });
            planes.push(HalfPlane { n: -planar, h: h + y.z * mz });
        }
    }
    let mut slice = clip(&planes, bound);
    for v in slice.vertices.iter_mut() {
        if let Some(exact) = on_an_edge(j, tau_max, &g, *v, mz, bound) {
            *v = exact;
        }
    }
    slice
}

/// The slice vertex near `v` recomputed from the generators: a vertex of the slice is where the
/// plane `M_z = mz` crosses an edge of the 3-D zonotope, the segment
/// `Σ_{i≠a} σ_i g_i + t g_a, |t| ≤ 1`. The rated min-max torques at `(v, mz)` give the signs `σ`
/// (all but the edge's own entry are saturated); each choice of `a` gives `t` from the moment,
/// and the point nearest `v` with `|t| ≤ 1` is kept. Such a point is a combination of the
/// generators with coefficients in `[−1, 1]`, so it lies in the zonotope whatever the rounding,
/// and on its boundary to the rounding of one sum, where the clipping that found `v` loses
/// accuracy with every nearly parallel cut. `None` (keep `v`) if no choice lands within
/// `1e-6` of the polygon's size.
fn on_an_edge<const N: usize>(
    j: &SMatrix<f64, N, 3>,
    tau_max: &SVector<f64, N>,
    g: &[SVector<f64, 3>; N],
    v: Vector2<f64>,
    mz: f64,
    bound: f64,
) -> Option<Vector2<f64>> {
    let w = SVector::<f64, 3>::new(v.x, v.y, mz);
    let unit = super::rated::rated_min_max(j, &w, tau_max).tau.component_div(tau_max);
    (0..N)
        .filter_map(|a| {
            let fixed = (0..N)
                .filter(|&i| i != a)
                .fold(SVector::<f64, 3>::zeros(), |acc, i| acc + g[i] * unit[i].signum());
            let t = (mz - fixed.z) / g[a].z;
            let exact = fixed + g[a] * t;
            let exact = Vector2::new(exact.x, exact.y);
            (t.is_finite() && t.abs() <= 1.0).then_some((exact, (exact - v).norm()))
        })
        .min_by(|p, q| p.1.total_cmp(&q.1))
        .filter(|(_, d)| *d <= 1e-6 * bound)
        .map(|(p, _)| p)
}
