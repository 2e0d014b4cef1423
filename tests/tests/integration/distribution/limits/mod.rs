//! The ratings, wrench-capability, preload and stiffness-shaping API of
//! `kinegen::distribution` (docs/model.md §11), against oracles written here:
//!
//! - [`rated_min_max`] and [`preloaded`] against vertex enumeration of their linear programmes
//!   on a pivoting parametrisation of `Jᵀτ = W` (`limits_support::oracle`), on random `J`
//!   (3–5 chains, both tasks, near-parallel rows, `N = M`), ratings, signs and preloads,
//!   infeasible cases included: the same optimum, the same verdict, and on infeasible cases
//!   the same cause, preload scale and load margin;
//! - the inradii against dense direction scans, and the polygons against the zonotope built
//!   from its generators and against the oracle's membership;
//! - [`stiffest`] against fine scans (one-dimensional null space) and sampling of the
//!   admissible polytope's vertices and interior (two-dimensional null space);
//! - typed errors, never a panic, on invalid input.
//!
//! Contract tolerances (the brief of this API): every result satisfies `Jᵀτ = W` with each
//! component within `1e-9 (‖W‖ + Σ_i |τ_i| ‖J_i‖)`, and every bound to `1e-9 τmax_i`; optima
//! agree with the oracle to a relative `1e-8`.
//!
//! Case counts: `KINEGEN_CASES` (default 10,000 per soaked function, split over the chain
//! counts and tasks; see `limits_support::cases`).

use crate::limits_support;

use kinegen::distribution::__at_jacobian::preload as preloaded;
use kinegen::distribution::kernel::{
    rated_min_max, utilisation, wrench_inradius, wrench_inradius_at_moment, wrench_polygon,
    wrench_polygon_at_moment,
};
use kinegen::distribution::{
    DistributionError, Infeasibility, Limits, StiffnessTarget, WrenchPolygon,
};
use kinegen::nalgebra::{Const, Matrix2, Matrix3, SMatrix, SVector, Vector2, Vector3};
use kinegen::reference::{R0, R1, R2};
use kinegen::task::TaskDim;
use kinegen::ParallelRobot;
use kinegen_tests::robots::{Param4, PoseParam4, PoseParam5};
use kinegen_tests::sample::{self, PoseChainSeed, SplitMix};
use limits_support::{balanced, case, cases, oracle, stiffest, util, within, Affine, Case, Spec};
use simba::simd::{SimdValue, WideF64x4};

mod edge;
mod preloaded;
mod rated;
mod reproducers;
mod stiffest;
mod wrench;

// Shared by the sections.

/// The oracle's verdict on a case, where it is clear.
#[derive(Copy, Clone, Debug, PartialEq)]
enum Verdict {
    Feasible,
    Infeasible,
    /// Within `1e-9` of a boundary of feasibility: either answer is right.
    Ambiguous,
}

/// Where a decision's quantity is this close to its threshold, the case is ambiguous: the
/// runtime's own slack (`1e-12 τmax`) and the oracle's (`1e-10`) may round it either way.
const MARGIN: f64 = 1e-9;

fn describe<const N: usize, const M: usize>(c: &Case<N, M>) -> String {
    format!(
        "J = {:?}, W = {:?}, τmax = {:?}, preload = {:?}",
        c.j.as_slice(),
        c.w.as_slice(),
        c.spec.tau_max.as_slice(),
        c.spec.preload.map(|(s, p)| (s.as_slice().to_vec(), p.as_slice().to_vec()))
    )
}

/// The failures of a soak, by kind: the count and the first few cases of each, so that one
/// failing kind does not hide another.
#[derive(Default)]
struct Failures(std::collections::BTreeMap<String, (usize, Vec<String>)>);

impl Failures {
    fn record(&mut self, kind: &str, message: String) {
        let entry = self.0.entry(kind.to_string()).or_default();
        entry.0 += 1;
        if entry.1.len() < 3 {
            entry.1.push(message);
        }
    }

    fn check(self, what: &str, count: usize) {
        if self.0.is_empty() {
            return;
        }
        let mut report = format!("{what}: failures in {count} cases\n");
        for (kind, (n, examples)) in &self.0 {
            report += &format!("- {kind}: {n} cases, e.g.\n");
            for e in examples {
                report += &format!("    {e}\n");
            }
        }
        panic!("{report}");
    }
}

/// The oracle's rated optimum for a load (the membership test of `Z`: `u* ≤ 1`).
fn rated_u<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    m: &SVector<f64, N>,
    w: &SVector<f64, M>,
) -> f64 {
    let aff = Affine::new(j, w).expect("full rank");
    oracle::rated(&aff, &Spec { tau_max: *m, preload: None }).0
}

/// `[0, 2π)` polar angle.
fn polar(v: &Vector2<f64>) -> f64 {
    let a = v.y.atan2(v.x);
    if a < 0.0 {
        a + std::f64::consts::TAU
    } else {
        a
    }
}

/// The zonotope `Σ_i [−g_i, g_i]`, `g_i = τmax_i J_i`, from its generators: its vertex in a
/// direction `n` is `Σ_i sign(g_i · n) g_i`, and the vertices are those of the directions
/// between consecutive critical angles (where some `g_i · n` vanishes).
fn zonotope<const N: usize>(j: &SMatrix<f64, N, 2>, m: &SVector<f64, N>) -> Vec<Vector2<f64>> {
    let g: Vec<Vector2<f64>> = (0..N).map(|i| Vector2::new(j[(i, 0)], j[(i, 1)]) * m[i]).collect();
    let mut critical: Vec<f64> = g
        .iter()
        .filter(|g| g.norm() > 0.0)
        .flat_map(|g| {
            let a = polar(&Vector2::new(-g.y, g.x));
            [a, (a + std::f64::consts::PI) % std::f64::consts::TAU]
        })
        .collect();
    critical.sort_by(f64::total_cmp);
    let k = critical.len();
    (0..k)
        .map(|i| {
            let (a, b) = (
                critical[i],
                if i + 1 < k { critical[i + 1] } else { critical[0] + std::f64::consts::TAU },
            );
            let mid = (a + b) / 2.0;
            let n = Vector2::new(mid.cos(), mid.sin());
            g.iter().map(|g| *g * g.dot(&n).signum()).sum()
        })
        .collect()
}
