//! The actuator-ratings benchmarks (docs/model.md §11): `kinegen::distribution`'s rated min-max,
//! wrench capability, internal-force signs, preload and stiffness shaping, each timed at one
//! pose of three robots ([`Bench`]), and the solver comparison of the preload problem
//! ([`Solver`]): the same linear programme solved by kinegen's `preloaded`, by microlp straight
//! on the natural formulation, and by clarabel (an interior-point method) on the same.
//!
//! The robots and their poses ([`LimitsInputs::new`]):
//! - R0 at its base centroid `c`, load `F = (1, 1)` N (null space of dimension 1);
//! - R2 (`kinegen::reference::R2`) at `X = 0`, wrench `W = (1, 1, 10)` (N, N, N·mm; dimension 1);
//! - [`P5`] at `c`, `F = (1, 1)` N (dimension 3: the linear-programme path).
//!
//! Every actuator is rated [`TAU_MAX`], preloaded to [`PRELOAD`] and has the stiffness
//! [`ACTUATOR_STIFFNESS`]. The preload signs are R0's and R2's first
//! `internal_force_signs` pattern, and for P5 the signs of `P·1`, the all-ones vector projected
//! on the null space of `Jᵀ` ([`projected_signs`]): at P5's centre that is `1` itself (the five
//! rows `J_i` sum to zero by the pentagon's symmetry), every entry nonzero, so all five
//! actuators push the same way, as R0's three do at `c`.
//!
//! The preload problem of the comparison is
//! `min u  s.t.  Jᵀτ = W,  |τ_i| ≤ u τmax_i,  s_i τ_i ≥ τpre_i`. [`microlp_direct`] and
//! [`clarabel_direct`] write it as a user would, in the variables `(τ, u)` with the equilibrium
//! as equality rows, and build the problem on every call (part of the cost).

use std::hint::black_box;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};
use kinegen::distribution::__at_jacobian::preload as preloaded;
use kinegen::distribution::kernel::{
    internal_force_signs, null_space_projector, rated_min_max, wrench_inradius,
    wrench_inradius_at_moment, wrench_polygon, wrench_polygon_at_moment,
};
use kinegen::distribution::{Distributor, Limits, StiffnessTarget};
use kinegen::nalgebra::{Const, SMatrix, SVector, Vector2, Vector3};
use kinegen::task::TaskDim;
use kinegen::ParallelRobot;
use microlp::{ComparisonOp, OptimizationDirection, Problem, Variable};
use serde::Serialize;

use crate::cases::Inputs;
use crate::robot::{self, Reference, P5, R2};

/// Every actuator's rating `τmax_i` (N·mm).
pub const TAU_MAX: f64 = 300.0;

/// Every actuator's preload `τpre_i` (N·mm).
pub const PRELOAD: f64 = 30.0;

/// Every actuator's stiffness `k_i` (N·mm/rad), for `stiffest`.
pub const ACTUATOR_STIFFNESS: f64 = 1.0e3;

/// R2's wrench `W = (F_x, F_y, M_z)` (N, N, N·mm); `wrench_*_at_moment` take its `M_z`.
pub const R2_WRENCH: [f64; 3] = [1.0, 1.0, 10.0];

/// The factor of the light load: `F / 10`, `W / 10`. At the full load R0 and R2 cannot hold the
/// preload within the ratings with either sign pattern (R0 at most `0.37 PRELOAD`, R2 none at
/// all: the crate's tests check it), so their feasible preload rows and R0's solver comparison
/// use a tenth of it.
pub const LIGHT: f64 = 0.1;

/// Calls per timed sweep (the harness reports ns per call).
pub const CALLS: usize = 8;

/// Calls per sweep of the slowest cell, P5's `stiffest` for `λ_min` (Kelley's cutting planes:
/// a few hundred µs a call).
pub const SLOW_CALLS: usize = 1;

/// One robot at one pose with its load, ratings, preload and stiffnesses.
#[derive(Clone, Debug)]
pub struct Setup<const N: usize, const M: usize> {
    /// The pose.
    pub x: SVector<f64, M>,
    /// `J` at the pose.
    pub j: SMatrix<f64, N, M>,
    /// The load `W` (`F` for a point robot).
    pub w: SVector<f64, M>,
    /// `k` of `stiffest`.
    pub k: SVector<f64, N>,
    /// The ratings with the preload `s_i τ_i ≥ PRELOAD`.
    pub limits: Limits<N>,
    /// The ratings alone (`stiffest`).
    pub ratings: Limits<N>,
    /// `v` of `StiffnessTarget::Direction`: the x axis.
    pub direction: SVector<f64, M>,
}

impl<const N: usize, const M: usize> Setup<N, M>
where
    Const<M>: TaskDim,
{
    /// `robot` at `x` under `w`, preloaded with `signs`.
    pub fn new(
        robot: &impl ParallelRobot<N, M>,
        x: SVector<f64, M>,
        w: SVector<f64, M>,
        signs: impl Fn(&SMatrix<f64, N, M>) -> SVector<f64, N>,
    ) -> Self {
        let j = robot.jacobian(&x);
        let ratings = Limits::new(SVector::repeat(TAU_MAX));
        let limits = ratings.with_preload(signs(&j), SVector::repeat(PRELOAD));
        let direction = SVector::from_fn(|r, _| if r == 0 { 1.0 } else { 0.0 });
        Setup { x, j, w, k: SVector::repeat(ACTUATOR_STIFFNESS), limits, ratings, direction }
    }

    /// The preload signs `s_i`.
    pub fn signs(&self) -> SVector<f64, N> {
        self.limits.preload.expect("every setup is preloaded").signs
    }
}

/// The first sign pattern of `internal_force_signs` (a one-dimensional null space).
pub fn first_signs<const N: usize, const M: usize>(j: &SMatrix<f64, N, M>) -> SVector<f64, N>
where
    Const<M>: TaskDim,
{
    internal_force_signs(j).expect("a one-dimensional null space")[0]
}

/// `sign(P·1)`: the signs of the all-ones vector projected on the null space of `Jᵀ`, `+1`
/// where an entry is zero (P5's preload; see the module's documentation).
pub fn projected_signs<const N: usize, const M: usize>(j: &SMatrix<f64, N, M>) -> SVector<f64, N>
where
    Const<M>: TaskDim,
{
    (null_space_projector(j) * SVector::<f64, N>::repeat(1.0))
        .map(|v| if v < 0.0 { -1.0 } else { 1.0 })
}

/// The three robots of the ratings benchmarks at their poses, under the full and the
/// [`LIGHT`] load.
#[derive(Clone, Debug)]
pub struct LimitsInputs {
    /// R0 at `c` under `F = (1, 1)` N.
    pub r0: Setup<3, 2>,
    /// R2 at `X = 0` under [`R2_WRENCH`].
    pub r2: Setup<4, 3>,
    /// P5 at `c` under `F = (1, 1)` N.
    pub p5: Setup<5, 2>,
    /// R0 under the light load.
    pub r0_light: Setup<3, 2>,
    /// R2 under the light load.
    pub r2_light: Setup<4, 3>,
    /// P5 under the light load.
    pub p5_light: Setup<5, 2>,
}

impl Default for LimitsInputs {
    fn default() -> Self {
        LimitsInputs::new()
    }
}

impl LimitsInputs {
    /// R0 and P5 at [`robot::CENTRE`] under [`robot::LOAD`], R2 at `X = 0` under
    /// [`R2_WRENCH`], and each under [`LIGHT`] times its load.
    pub fn new() -> Self {
        let c = Vector2::from(robot::CENTRE);
        let f = Vector2::from(robot::LOAD);
        let w = Vector3::from(R2_WRENCH);
        LimitsInputs {
            r0: Setup::new(&Reference, c, f, first_signs),
            r2: Setup::new(&R2, Vector3::zeros(), w, first_signs),
            p5: Setup::new(&P5, c, f, projected_signs),
            r0_light: Setup::new(&Reference, c, f * LIGHT, first_signs),
            r2_light: Setup::new(&R2, Vector3::zeros(), w * LIGHT, first_signs),
            p5_light: Setup::new(&P5, c, f * LIGHT, projected_signs),
        }
    }
}

/// A robot of the ratings table.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Bench {
    /// R0 at `c`: 3 chains, point task, null space of dimension 1.
    R0,
    /// R2 at `X = 0`: 4 chains, pose task, dimension 1.
    R2,
    /// P5 at `c`: 5 chains, point task, dimension 3.
    P5,
}

impl Bench {
    /// Every robot, in column order.
    pub const ALL: [Bench; 3] = [Bench::R0, Bench::R2, Bench::P5];

    /// The short name (`r0`, `r2`, `p5`), the criterion bench's.
    pub fn name(self) -> &'static str {
        match self {
            Bench::R0 => "r0",
            Bench::R2 => "r2",
            Bench::P5 => "p5",
        }
    }

    /// The column header.
    pub fn label(self) -> &'static str {
        match self {
            Bench::R0 => "R0 (d=1)",
            Bench::R2 => "R2 (d=1)",
            Bench::P5 => "P5 (d=3)",
        }
    }
}

/// A function of the ratings table.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LimitsFunction {
    /// `rated_min_max(J, W, τmax)`.
    RatedMinMax,
    /// `wrench_inradius(J, τmax)` (point task).
    Inradius,
    /// `wrench_inradius_at_moment(J, τmax, M_z)` (pose task).
    InradiusAtMoment,
    /// `wrench_polygon(J, τmax)` (point task).
    Polygon,
    /// `wrench_polygon_at_moment(J, τmax, M_z)` (pose task).
    PolygonAtMoment,
    /// `internal_force_signs(J)` (null space of dimension 1).
    Signs,
    /// `preloaded(J, W, limits)` at the full load (an `Err(Infeasible)` for R0 and R2).
    Preloaded,
    /// `preloaded(J, W / 10, limits)`: the light load, feasible for every robot.
    PreloadedLight,
    /// `stiffest(…, ratings, StiffnessTarget::MinEigenvalue)`, no preload.
    StiffestMinEigenvalue,
    /// `stiffest(…, ratings, StiffnessTarget::Direction(x axis))`, no preload.
    StiffestDirection,
}

impl LimitsFunction {
    /// Every function, in table order.
    pub const ALL: [LimitsFunction; 10] = [
        LimitsFunction::RatedMinMax,
        LimitsFunction::Inradius,
        LimitsFunction::InradiusAtMoment,
        LimitsFunction::Polygon,
        LimitsFunction::PolygonAtMoment,
        LimitsFunction::Signs,
        LimitsFunction::Preloaded,
        LimitsFunction::PreloadedLight,
        LimitsFunction::StiffestMinEigenvalue,
        LimitsFunction::StiffestDirection,
    ];

    /// The short name, the criterion group's (`limits-rated`, …).
    pub fn name(self) -> &'static str {
        match self {
            LimitsFunction::RatedMinMax => "rated",
            LimitsFunction::Inradius => "inradius",
            LimitsFunction::InradiusAtMoment => "inradius-moment",
            LimitsFunction::Polygon => "polygon",
            LimitsFunction::PolygonAtMoment => "polygon-moment",
            LimitsFunction::Signs => "signs",
            LimitsFunction::Preloaded => "preloaded",
            LimitsFunction::PreloadedLight => "preloaded-light",
            LimitsFunction::StiffestMinEigenvalue => "stiffest-min",
            LimitsFunction::StiffestDirection => "stiffest-dir",
        }
    }

    /// What it computes, for the table.
    pub fn label(self) -> &'static str {
        match self {
            LimitsFunction::RatedMinMax => "rated_min_max",
            LimitsFunction::Inradius => "wrench_inradius",
            LimitsFunction::InradiusAtMoment => "wrench_inradius_at_moment",
            LimitsFunction::Polygon => "wrench_polygon",
            LimitsFunction::PolygonAtMoment => "wrench_polygon_at_moment",
            LimitsFunction::Signs => "internal_force_signs",
            LimitsFunction::Preloaded => "preloaded",
            LimitsFunction::PreloadedLight => "preloaded (load / 10)",
            LimitsFunction::StiffestMinEigenvalue => "stiffest (MinEigenvalue)",
            LimitsFunction::StiffestDirection => "stiffest (Direction x)",
        }
    }
}

/// A solver of the preload comparison.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Solver {
    /// `kinegen::distribution::preloaded`: closed form for a one-dimensional null space, microlp
    /// on the null-space coordinates for more.
    Kinegen,
    /// microlp 0.7 with default options, on `(τ, u)` with `Jᵀτ = W` as equality rows and the
    /// preload as bounds of `τ` ([`microlp_direct`]).
    Microlp,
    /// clarabel 0.11 with default settings (tolerances `1e-8`), on the same
    /// ([`clarabel_direct`]).
    Clarabel,
    /// clarabel with its gap and feasibility tolerances tightened to `1e-12`.
    ClarabelTight,
}

impl Solver {
    /// Every solver, in table order.
    pub const ALL: [Solver; 4] =
        [Solver::Kinegen, Solver::Microlp, Solver::Clarabel, Solver::ClarabelTight];

    /// The short name, the criterion bench's (`kinegen`, `microlp`, `clarabel`,
    /// `clarabel-tight`).
    pub fn name(self) -> &'static str {
        match self {
            Solver::Kinegen => "kinegen",
            Solver::Microlp => "microlp",
            Solver::Clarabel => "clarabel",
            Solver::ClarabelTight => "clarabel-tight",
        }
    }

    /// The row label.
    pub fn label(self) -> &'static str {
        match self {
            Solver::Kinegen => "kinegen preloaded",
            Solver::Microlp => "microlp direct",
            Solver::Clarabel => "clarabel direct",
            Solver::ClarabelTight => "clarabel tol 1e-12",
        }
    }
}

/// One solver's answer to the preload problem.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Solved<const N: usize> {
    /// The torques (N·mm).
    pub tau: SVector<f64, N>,
    /// The utilisation the solver reports: its variable `u` (kinegen's
    /// `max_i |τ_i| / τmax_i`).
    pub u: f64,
    /// Whether the solver reported an optimum at full accuracy (clarabel's `AlmostSolved` is
    /// not).
    pub optimal: bool,
}

/// The preload problem by kinegen's `preloaded`, `None` if it returns an error.
pub fn kinegen_preloaded<const N: usize, const M: usize>(s: &Setup<N, M>) -> Option<Solved<N>>
where
    Const<M>: TaskDim,
{
    let r = preloaded(&s.j, &s.w, &s.limits).ok()?;
    Some(Solved { tau: r.tau, u: r.utilisation, optimal: true })
}

/// The preload problem by microlp on its natural formulation: variables `τ` (the preload as
/// their bounds, `τ_i ≥ τpre_i` or `τ_i ≤ −τpre_i`) and `u ≥ 0`, minimise `u` subject to the
/// `M` rows `Jᵀτ = W` and `±τ_i − τmax_i u ≤ 0`; default options. `None` if microlp fails.
pub fn microlp_direct<const N: usize, const M: usize>(s: &Setup<N, M>) -> Option<Solved<N>> {
    let preload = s.limits.preload.as_ref()?;
    let mut problem = Problem::new(OptimizationDirection::Minimize);
    let tau: Vec<Variable> = (0..N)
        .map(|i| {
            let t = preload.torque[i];
            let bounds =
                if preload.signs[i] > 0.0 { (t, f64::INFINITY) } else { (f64::NEG_INFINITY, -t) };
            problem.add_var(0.0, bounds)
        })
        .collect();
    let u = problem.add_var(1.0, (0.0, f64::INFINITY));
    for k in 0..M {
        let row: Vec<(Variable, f64)> = (0..N).map(|i| (tau[i], s.j[(i, k)])).collect();
        problem.add_constraint(row, ComparisonOp::Eq, s.w[k]);
    }
    for (&t, &m) in tau.iter().zip(s.limits.tau_max.iter()) {
        problem.add_constraint([(t, 1.0), (u, -m)], ComparisonOp::Le, 0.0);
        problem.add_constraint([(t, -1.0), (u, -m)], ComparisonOp::Le, 0.0);
    }
    let solution = problem.solve().ok()?.into_solution().ok()?;
    Some(Solved {
        tau: SVector::from_fn(|i, _| solution.var_value(tau[i])),
        u: solution.var_value(u),
        optimal: true,
    })
}

/// The preload problem by clarabel on the same formulation in its conic form
/// `min qᵀx  s.t.  Ax + s = b, s ∈ K` with `x = (τ, u)`: `M` equality rows `Jᵀτ = W` (the zero
/// cone), then `±τ_i − τmax_i u ≤ 0` and `−s_i τ_i ≤ −τpre_i` (the non-negative cone). Default
/// settings but quiet, or with `tight` the gap and feasibility tolerances at `1e-12`. `None`
/// unless clarabel reports `Solved` or `AlmostSolved`.
pub fn clarabel_direct<const N: usize, const M: usize>(
    s: &Setup<N, M>,
    tight: bool,
) -> Option<Solved<N>> {
    let preload = s.limits.preload.as_ref()?;
    let n = N + 1;
    let rows = M + 3 * N;
    let (mut ri, mut ci, mut v) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::with_capacity(rows);
    let mut push = |r: usize, c: usize, value: f64| {
        ri.push(r);
        ci.push(c);
        v.push(value);
    };
    for k in 0..M {
        for i in 0..N {
            push(k, i, s.j[(i, k)]);
        }
        b.push(s.w[k]);
    }
    for i in 0..N {
        let m = s.limits.tau_max[i];
        push(M + 2 * i, i, 1.0);
        push(M + 2 * i, N, -m);
        push(M + 2 * i + 1, i, -1.0);
        push(M + 2 * i + 1, N, -m);
        b.extend([0.0, 0.0]);
    }
    for i in 0..N {
        push(M + 2 * N + i, i, -preload.signs[i]);
        b.push(-preload.torque[i]);
    }
    let a = CscMatrix::new_from_triplets(rows, n, ri, ci, v);
    let p = CscMatrix::<f64>::zeros((n, n));
    let mut q = vec![0.0; n];
    q[N] = 1.0;
    let cones = [ZeroConeT(M), NonnegativeConeT(3 * N)];
    let mut settings = DefaultSettingsBuilder::default();
    settings.verbose(false);
    if tight {
        settings.tol_gap_abs(1e-12).tol_gap_rel(1e-12).tol_feas(1e-12);
    }
    let settings = settings.build().ok()?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok()?;
    solver.solve();
    let x = &solver.solution.x;
    let status = solver.solution.status;
    matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved).then(|| Solved {
        tau: SVector::from_fn(|i, _| x[i]),
        u: x[N],
        optimal: status == SolverStatus::Solved,
    })
}

/// `solver`'s answer to `s`'s preload problem.
pub fn solve<const N: usize, const M: usize>(solver: Solver, s: &Setup<N, M>) -> Option<Solved<N>>
where
    Const<M>: TaskDim,
{
    match solver {
        Solver::Kinegen => kinegen_preloaded(s),
        Solver::Microlp => microlp_direct(s),
        Solver::Clarabel => clarabel_direct(s, false),
        Solver::ClarabelTight => clarabel_direct(s, true),
    }
}

/// How far an answer is from the problem and from kinegen's `u`, worst case over poses.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Accuracy {
    /// Poses solved (kinegen feasible there).
    pub poses: usize,
    /// Poses skipped: kinegen's `preloaded` returns an error there.
    pub skipped: usize,
    /// The first of those errors (`Display`).
    pub kinegen_error: Option<String>,
    /// Of the skipped poses, those where this solver finds admissible torques (`u ≤ 1 + 1e-9`):
    /// a disagreement with kinegen's error.
    pub disagree: usize,
    /// Poses where the solver gave no answer or a reduced-accuracy one (its values, if any,
    /// still count below).
    pub not_optimal: usize,
    /// The solver's `u` at the timed pose.
    pub u: f64,
    /// `max |u − u_kinegen|`.
    pub du: f64,
    /// `max ‖Jᵀτ − W‖ / ‖W‖`.
    pub residual: f64,
    /// `max_i max(0, |τ_i| − u τmax_i, τpre_i − s_i τ_i) / τmax_i`, the worst bound violation
    /// relative to the rating, with the solver's own `u`.
    pub violation: f64,
}

/// The worst bound violation of `a` relative to the ratings, with its own `u`.
pub fn violation<const N: usize, const M: usize>(s: &Setup<N, M>, a: &Solved<N>) -> f64 {
    let p = s.limits.preload.as_ref().expect("preloaded");
    (0..N)
        .map(|i| {
            let m = s.limits.tau_max[i];
            let rating = a.tau[i].abs() - a.u * m;
            let pre = p.torque[i] - p.signs[i] * a.tau[i];
            rating.max(pre).max(0.0) / m
        })
        .fold(0.0, f64::max)
}

/// `‖Jᵀτ − W‖ / ‖W‖`.
pub fn residual<const N: usize, const M: usize>(s: &Setup<N, M>, a: &Solved<N>) -> f64 {
    (s.j.transpose() * a.tau - s.w).norm() / s.w.norm()
}

/// Every solver of `solvers` against kinegen over `setups` (the first is the timed pose), in
/// the order given. Poses where kinegen has no answer are skipped, but counted, and so is each
/// solver's disagreement there.
pub fn accuracy<const N: usize, const M: usize>(
    solvers: &[Solver],
    setups: &[Setup<N, M>],
) -> Vec<Accuracy>
where
    Const<M>: TaskDim,
{
    let mut out = vec![Accuracy { u: f64::NAN, ..Accuracy::default() }; solvers.len()];
    for (n, s) in setups.iter().enumerate() {
        let reference = preloaded(&s.j, &s.w, &s.limits);
        for (&solver, acc) in solvers.iter().zip(out.iter_mut()) {
            let answer = match (&reference, solver) {
                (Ok(r), Solver::Kinegen) => {
                    Some(Solved { tau: r.tau, u: r.utilisation, optimal: true })
                }
                (Err(_), Solver::Kinegen) => None,
                _ => solve(solver, s),
            };
            let reference = match &reference {
                Ok(r) => r,
                Err(e) => {
                    acc.skipped += 1;
                    acc.kinegen_error.get_or_insert_with(|| e.to_string());
                    acc.disagree += usize::from(answer.is_some_and(|a| a.u <= 1.0 + 1e-9));
                    continue;
                }
            };
            acc.poses += 1;
            let Some(a) = answer else {
                acc.not_optimal += 1;
                continue;
            };
            if n == 0 {
                acc.u = a.u;
            }
            acc.not_optimal += usize::from(!a.optimal);
            acc.du = acc.du.max((a.u - reference.utilisation).abs());
            acc.residual = acc.residual.max(residual(s, &a));
            acc.violation = acc.violation.max(violation(s, &a));
        }
    }
    out
}

/// The accuracy poses of a point robot: the timed pose (`c`) and R0's 360 circle poses, each
/// under `load · (1, 1)` N with its own preload signs.
pub fn circle_setups<const N: usize>(
    robot: &impl ParallelRobot<N, 2>,
    load: f64,
    signs: impl Fn(&SMatrix<f64, N, 2>) -> SVector<f64, N> + Copy,
) -> Vec<Setup<N, 2>> {
    let f = Vector2::from(robot::LOAD) * load;
    core::iter::once(Vector2::from(robot::CENTRE))
        .chain(robot::circle_poses())
        .map(|x| Setup::new(robot, x, f, signs))
        .collect()
}

/// Sweeps of `$calls` calls ([`CALLS`] unless given) on one robot's [`Setup`], black-boxing
/// input and output.
macro_rules! limit_sweeps {
    ($($(#[$doc:meta])* $name:ident: $robot:ident $(* $calls:expr)? => |$s:ident| $call:expr;)*) => {
        $(
            $(#[$doc])*
            #[inline(never)]
            pub fn $name(inp: &Inputs) {
                for _ in 0..limit_sweeps!(@calls $($calls)?) {
                    let $s = black_box(&inp.limits.$robot);
                    let _ = black_box($call);
                }
            }
        )*
    };
    (@calls) => { CALLS };
    (@calls $calls:expr) => { $calls };
}

limit_sweeps! {
    /// R0's `rated_min_max`.
    rated_r0: r0 => |s| rated_min_max(&s.j, &s.w, &s.limits.tau_max);
    /// R2's `rated_min_max`.
    rated_r2: r2 => |s| rated_min_max(&s.j, &s.w, &s.limits.tau_max);
    /// P5's `rated_min_max`.
    rated_p5: p5 => |s| rated_min_max(&s.j, &s.w, &s.limits.tau_max);
    /// R0's `wrench_inradius`.
    inradius_r0: r0 => |s| wrench_inradius(&s.j, &s.limits.tau_max);
    /// P5's `wrench_inradius`.
    inradius_p5: p5 => |s| wrench_inradius(&s.j, &s.limits.tau_max);
    /// R2's `wrench_inradius_at_moment` at `M_z = 10` N·mm.
    inradius_moment_r2: r2 => |s| wrench_inradius_at_moment(&s.j, &s.limits.tau_max, s.w[2]);
    /// R0's `wrench_polygon`.
    polygon_r0: r0 => |s| wrench_polygon(&s.j, &s.limits.tau_max);
    /// P5's `wrench_polygon`.
    polygon_p5: p5 => |s| wrench_polygon(&s.j, &s.limits.tau_max);
    /// R2's `wrench_polygon_at_moment` at `M_z = 10` N·mm.
    polygon_moment_r2: r2 => |s| wrench_polygon_at_moment(&s.j, &s.limits.tau_max, s.w[2]);
    /// R0's `internal_force_signs`.
    signs_r0: r0 => |s| internal_force_signs(&s.j);
    /// R2's `internal_force_signs`.
    signs_r2: r2 => |s| internal_force_signs(&s.j);
    /// R0's `preloaded` at the full load (infeasible: the diagnosis).
    preloaded_r0: r0 => |s| preloaded(&s.j, &s.w, &s.limits);
    /// R2's `preloaded` at the full load (infeasible: the diagnosis).
    preloaded_r2: r2 => |s| preloaded(&s.j, &s.w, &s.limits);
    /// P5's `preloaded` at the full load (microlp on the null-space coordinates).
    preloaded_p5: p5 => |s| preloaded(&s.j, &s.w, &s.limits);
    /// R0's `preloaded` at the light load (closed form).
    preloaded_light_r0: r0_light => |s| preloaded(&s.j, &s.w, &s.limits);
    /// R2's `preloaded` at the light load (closed form).
    preloaded_light_r2: r2_light => |s| preloaded(&s.j, &s.w, &s.limits);
    /// P5's `preloaded` at the light load (microlp on the null-space coordinates).
    preloaded_light_p5: p5_light => |s| preloaded(&s.j, &s.w, &s.limits);
    /// R0's `stiffest` for `λ_min(K)`.
    stiffest_min_r0: r0 => |s| Distributor::new(&Reference).with_limits(s.ratings).stiffen(&s.x, &s.w, &s.k, StiffnessTarget::MinEigenvalue).ok();
    /// R2's `stiffest` for `λ_min(K)`.
    stiffest_min_r2: r2 => |s| Distributor::new(&R2).with_limits(s.ratings).stiffen(&s.x, &s.w, &s.k, StiffnessTarget::MinEigenvalue).ok();
    /// P5's `stiffest` for `λ_min(K)`.
    /// One call per sweep: Kelley's cutting planes, a linear programme per cut.
    stiffest_min_p5: p5 * SLOW_CALLS => |s| Distributor::new(&P5).with_limits(s.ratings).stiffen(&s.x, &s.w, &s.k, StiffnessTarget::MinEigenvalue).ok();
    /// R0's `stiffest` along x.
    stiffest_dir_r0: r0 => |s| Distributor::new(&Reference).with_limits(s.ratings).stiffen(&s.x, &s.w, &s.k, StiffnessTarget::Direction(s.direction)).ok();
    /// R2's `stiffest` along x.
    stiffest_dir_r2: r2 => |s| Distributor::new(&R2).with_limits(s.ratings).stiffen(&s.x, &s.w, &s.k, StiffnessTarget::Direction(s.direction)).ok();
    /// P5's `stiffest` along x.
    stiffest_dir_p5: p5 => |s| Distributor::new(&P5).with_limits(s.ratings).stiffen(&s.x, &s.w, &s.k, StiffnessTarget::Direction(s.direction)).ok();
    /// R0's preload problem (light load) by microlp directly.
    microlp_r0: r0_light => |s| microlp_direct(s);
    /// P5's preload problem by microlp directly.
    microlp_p5: p5 => |s| microlp_direct(s);
    /// R0's preload problem (light load) by clarabel.
    clarabel_r0: r0_light => |s| clarabel_direct(s, false);
    /// P5's preload problem by clarabel.
    clarabel_p5: p5 => |s| clarabel_direct(s, false);
    /// R0's preload problem (light load) by clarabel at tolerance `1e-12`.
    clarabel_tight_r0: r0_light => |s| clarabel_direct(s, true);
    /// P5's preload problem by clarabel at tolerance `1e-12`.
    clarabel_tight_p5: p5 => |s| clarabel_direct(s, true);
}

/// The error a cell's call returns, if it returns one (as `Display`): the preload rows at the
/// full load for R0 and R2. The timing of such a cell is that of the diagnosis.
pub fn cell_error(function: LimitsFunction, robot: Bench, inputs: &LimitsInputs) -> Option<String> {
    fn pre<const N: usize, const M: usize>(s: &Setup<N, M>) -> Option<String>
    where
        Const<M>: TaskDim,
    {
        preloaded(&s.j, &s.w, &s.limits).err().map(|e| e.to_string())
    }
    fn stiff<const N: usize, const M: usize>(
        robot: &impl ParallelRobot<N, M>,
        s: &Setup<N, M>,
        target: StiffnessTarget<M>,
    ) -> Option<String>
    where
        Const<M>: TaskDim,
    {
        Distributor::new(robot)
            .with_limits(s.ratings)
            .stiffen(&s.x, &s.w, &s.k, target)
            .err()
            .map(|e| e.to_string())
    }
    let i = inputs;
    match (function, robot) {
        (LimitsFunction::Preloaded, Bench::R0) => pre(&i.r0),
        (LimitsFunction::Preloaded, Bench::R2) => pre(&i.r2),
        (LimitsFunction::Preloaded, Bench::P5) => pre(&i.p5),
        (LimitsFunction::PreloadedLight, Bench::R0) => pre(&i.r0_light),
        (LimitsFunction::PreloadedLight, Bench::R2) => pre(&i.r2_light),
        (LimitsFunction::PreloadedLight, Bench::P5) => pre(&i.p5_light),
        (LimitsFunction::StiffestMinEigenvalue, Bench::R0) => {
            stiff(&Reference, &i.r0, StiffnessTarget::MinEigenvalue)
        }
        (LimitsFunction::StiffestMinEigenvalue, Bench::R2) => {
            stiff(&R2, &i.r2, StiffnessTarget::MinEigenvalue)
        }
        (LimitsFunction::StiffestMinEigenvalue, Bench::P5) => {
            stiff(&P5, &i.p5, StiffnessTarget::MinEigenvalue)
        }
        (LimitsFunction::StiffestDirection, Bench::R0) => {
            stiff(&Reference, &i.r0, StiffnessTarget::Direction(i.r0.direction))
        }
        (LimitsFunction::StiffestDirection, Bench::R2) => {
            stiff(&R2, &i.r2, StiffnessTarget::Direction(i.r2.direction))
        }
        (LimitsFunction::StiffestDirection, Bench::P5) => {
            stiff(&P5, &i.p5, StiffnessTarget::Direction(i.p5.direction))
        }
        _ => None,
    }
}

/// One timed cell of the ratings table.
#[derive(Copy, Clone, Debug)]
pub struct LimitsCase {
    /// What is computed.
    pub function: LimitsFunction,
    /// On which robot.
    pub robot: Bench,
    /// `calls` calls.
    pub sweep: fn(&Inputs),
    /// Calls per sweep: [`CALLS`], or [`SLOW_CALLS`] for the slow cell.
    pub calls: usize,
}

/// Every cell of the ratings table, in table order.
pub fn limits_cases() -> Vec<LimitsCase> {
    use Bench::{P5 as Q5, R0 as Q0, R2 as Q2};
    use LimitsFunction as F;
    let case = |function, robot, sweep| LimitsCase { function, robot, sweep, calls: CALLS };
    vec![
        case(F::RatedMinMax, Q0, rated_r0 as fn(&Inputs)),
        case(F::RatedMinMax, Q2, rated_r2),
        case(F::RatedMinMax, Q5, rated_p5),
        case(F::Inradius, Q0, inradius_r0),
        case(F::Inradius, Q5, inradius_p5),
        case(F::InradiusAtMoment, Q2, inradius_moment_r2),
        case(F::Polygon, Q0, polygon_r0),
        case(F::Polygon, Q5, polygon_p5),
        case(F::PolygonAtMoment, Q2, polygon_moment_r2),
        case(F::Signs, Q0, signs_r0),
        case(F::Signs, Q2, signs_r2),
        case(F::Preloaded, Q0, preloaded_r0),
        case(F::Preloaded, Q2, preloaded_r2),
        case(F::Preloaded, Q5, preloaded_p5),
        case(F::PreloadedLight, Q0, preloaded_light_r0),
        case(F::PreloadedLight, Q2, preloaded_light_r2),
        case(F::PreloadedLight, Q5, preloaded_light_p5),
        case(F::StiffestMinEigenvalue, Q0, stiffest_min_r0),
        case(F::StiffestMinEigenvalue, Q2, stiffest_min_r2),
        LimitsCase { calls: SLOW_CALLS, ..case(F::StiffestMinEigenvalue, Q5, stiffest_min_p5) },
        case(F::StiffestDirection, Q0, stiffest_dir_r0),
        case(F::StiffestDirection, Q2, stiffest_dir_r2),
        case(F::StiffestDirection, Q5, stiffest_dir_p5),
    ]
}

/// One timed row of the solver comparison.
#[derive(Copy, Clone, Debug)]
pub struct SolverCase {
    /// The robot (R0 or P5).
    pub robot: Bench,
    /// The solver.
    pub solver: Solver,
    /// [`CALLS`] solves at the robot's timed pose.
    pub sweep: fn(&Inputs),
}

/// The solver comparison's rows, in table order: R0 under the light load, P5 under the full
/// one. kinegen's rows are the [`comparison_row`] cells of [`limits_cases`], timed once.
pub fn solver_cases() -> Vec<SolverCase> {
    let case = |robot, solver, sweep| SolverCase { robot, solver, sweep };
    vec![
        case(Bench::R0, Solver::Kinegen, preloaded_light_r0 as fn(&Inputs)),
        case(Bench::R0, Solver::Microlp, microlp_r0),
        case(Bench::R0, Solver::Clarabel, clarabel_r0),
        case(Bench::R0, Solver::ClarabelTight, clarabel_tight_r0),
        case(Bench::P5, Solver::Kinegen, preloaded_p5),
        case(Bench::P5, Solver::Microlp, microlp_p5),
        case(Bench::P5, Solver::Clarabel, clarabel_p5),
        case(Bench::P5, Solver::ClarabelTight, clarabel_tight_p5),
    ]
}

/// The row of the ratings table whose cell is kinegen's in `robot`'s solver comparison: R0's
/// preload problem is the light load's, P5's the full load's.
pub fn comparison_row(robot: Bench) -> LimitsFunction {
    match robot {
        Bench::P5 => LimitsFunction::Preloaded,
        _ => LimitsFunction::PreloadedLight,
    }
}

/// The accuracy of every solver ([`Solver::ALL`], in that order) on `robot`'s preload problem
/// of the comparison over its accuracy poses ([`circle_setups`]; R2, not in the comparison, at
/// its one pose under the light load).
pub fn solver_accuracy(robot: Bench) -> Vec<Accuracy> {
    let all = &Solver::ALL;
    match robot {
        Bench::R0 => accuracy(all, &circle_setups(&Reference, LIGHT, first_signs)),
        Bench::P5 => accuracy(all, &circle_setups(&P5, 1.0, projected_signs)),
        Bench::R2 => accuracy(
            all,
            &[Setup::new(&R2, Vector3::zeros(), Vector3::from(R2_WRENCH) * LIGHT, first_signs)],
        ),
    }
}
