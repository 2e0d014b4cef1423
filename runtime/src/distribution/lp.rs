//! Null spaces of two or more dimensions (docs/model.md §11): the preload and stiffness problems
//! as linear programmes in the torques, solved by `microlp`'s simplex method (feature `lp`).
//!
//! The variables are the torques per unit rating `τ′_i = τ_i / τmax_i`, so the ratings are the
//! variable bounds `|τ′_i| ≤ 1` and the preload tightens one side of them; the equilibrium
//! `Jᵀτ = W` is `M` equality rows. A simplex method ends on a vertex, where the active bounds and
//! the equalities hold to rounding, so the results meet them to far better than the promised
//! `1e-9` (an interior-point solver stops a tolerance short; the bench compares both). The torques
//! are used directly rather than null-space coordinates: a computed null-space basis has rounding
//! noise where its exact entries are zero, and such `1e-17` coefficients beside ones of order 1
//! make the simplex give up.

use nalgebra::{Const, SMatrix, SVector};

use super::limits::Admissible;
use super::stiffest::StiffnessTarget;
use super::DistributionError;
use crate::task::TaskDim;

/// `K(τ) = k0 + Σ_i τ_i a_i`: the stiffness as an affine function of the torques.
#[cfg_attr(not(feature = "lp"), allow(dead_code))]
pub(super) struct TorqueFamily<const N: usize, const M: usize> {
    pub(super) k0: SMatrix<f64, M, M>,
    pub(super) a: [SMatrix<f64, M, M>; N],
}

#[cfg(not(feature = "lp"))]
pub(super) fn least_utilisation<const N: usize, const M: usize>(
    space: &Admissible<'_, N, M>,
) -> Result<SVector<f64, N>, DistributionError>
where
    Const<M>: TaskDim,
{
    Err(DistributionError::NeedsSolver { null_dim: space.d })
}

#[cfg(not(feature = "lp"))]
pub(super) fn stiffest<const N: usize, const M: usize>(
    space: &Admissible<'_, N, M>,
    _family: &TorqueFamily<N, M>,
    _d: &SMatrix<f64, M, M>,
    _target: &StiffnessTarget<M>,
) -> Result<SVector<f64, N>, DistributionError>
where
    Const<M>: TaskDim,
{
    Err(DistributionError::NeedsSolver { null_dim: space.d })
}

#[cfg(feature = "lp")]
pub(super) use solver::{least_utilisation, stiffest};

#[cfg(feature = "lp")]
mod solver {
    use alloc::vec::Vec;

    use microlp::{
        ComparisonOp, LinearExpr, OptimizationDirection, Problem, Solution, SolveOptions, Variable,
    };

    use super::*;
    use crate::distribution::kernel::min_norm;
    use crate::distribution::stiffest::min_eigenpair;

    /// Absolute feasibility tolerance of the simplex on the scaled torques (so `1e-10 · τmax_i`
    /// in torque): microlp's smallest.
    const FEASIBILITY: f64 = 1e-10;

    /// Kelley's cutting planes stop once the programme's bound is within this of the best
    /// `λ_min` found, relative to the size of `K` over the admissible set.
    const CUT_TOLERANCE: f64 = 1e-9;

    /// At most this many cutting planes beyond the first set.
    const MAX_CUTS: usize = 400;

    fn options() -> SolveOptions {
        let mut options = SolveOptions::default();
        options.tolerances.feasibility = FEASIBILITY;
        options
    }

    /// The solution, `None` if infeasible, `Err` if the solver failed.
    fn solution(
        outcome: Result<microlp::SolveOutcome, microlp::Error>,
    ) -> Result<Option<Solution>, DistributionError> {
        match outcome {
            Ok(outcome) => {
                outcome.into_solution().map(Some).map_err(|_| DistributionError::SolverFailed)
            }
            Err(microlp::Error::Infeasible) => Ok(None),
            Err(_) => Err(DistributionError::SolverFailed),
        }
    }

    /// The scaled torques `τ′` with the bounds of the ratings (if `ratings`) and of the preload
    /// at full scale (if `preload`), and the equilibrium rows on them. Both together only once
    /// the preload is known to fit the ratings (no crossed bounds).
    fn torques<const N: usize, const M: usize>(
        problem: &mut Problem,
        space: &Admissible<'_, N, M>,
        objective: impl Fn(usize) -> f64,
        ratings: bool,
        preload: bool,
    ) -> Vec<Variable>
    where
        Const<M>: TaskDim,
    {
        let limits = space.limits;
        let vars: Vec<Variable> = (0..N)
            .map(|i| {
                let m = limits.tau_max[i];
                let (mut lo, mut hi) =
                    if ratings { (-1.0, 1.0) } else { (f64::NEG_INFINITY, f64::INFINITY) };
                if let (true, Some(p)) = (preload, &limits.preload) {
                    if p.signs[i] > 0.0 {
                        lo = lo.max(p.torque[i] / m);
                    } else {
                        hi = hi.min(-p.torque[i] / m);
                    }
                }
                problem.add_var(objective(i), (lo, hi))
            })
            .collect();
        equilibrium(problem, space, &vars);
        vars
    }

    /// `Σ_i J_ip τmax_i τ′_i = W_p`, each row scaled to a largest coefficient of 1.
    fn equilibrium<const N: usize, const M: usize>(
        problem: &mut Problem,
        space: &Admissible<'_, N, M>,
        vars: &[Variable],
    ) {
        for p in 0..M {
            let coef: Vec<f64> =
                (0..N).map(|i| space.j[(i, p)] * space.limits.tau_max[i]).collect();
            let size = coef.iter().fold(0.0f64, |m, c| m.max(c.abs()));
            let expr: LinearExpr = vars.iter().zip(&coef).map(|(&v, &c)| (v, c / size)).collect();
            problem.add_constraint(expr, ComparisonOp::Eq, space.w[p] / size);
        }
    }

    /// Whether some torques meet the preload (ratings ignored) and balance the load.
    fn preload_alone_feasible<const N: usize, const M: usize>(
        space: &Admissible<'_, N, M>,
    ) -> Result<bool, DistributionError>
    where
        Const<M>: TaskDim,
    {
        let mut problem = Problem::new(OptimizationDirection::Minimize);
        torques(&mut problem, space, |_| 0.0, false, true);
        Ok(solution(problem.solve_with(options()))?.is_some())
    }

    /// The largest preload scale `α ∈ [0, 1]` that the ratings admit, 0 if none.
    fn largest_scale<const N: usize, const M: usize>(
        space: &Admissible<'_, N, M>,
    ) -> Result<f64, DistributionError>
    where
        Const<M>: TaskDim,
    {
        let Some(p) = &space.limits.preload else { return Ok(0.0) };
        let mut problem = Problem::new(OptimizationDirection::Maximize);
        let tau = torques(&mut problem, space, |_| 0.0, true, false);
        let alpha = problem.add_var(1.0, (0.0, 1.0));
        for (i, &v) in tau.iter().enumerate() {
            // s_i τ′_i ≥ α τpre_i / τmax_i
            let m = space.limits.tau_max[i];
            problem.add_constraint(
                [(v, p.signs[i]), (alpha, -p.torque[i] / m)],
                ComparisonOp::Ge,
                0.0,
            );
        }
        Ok(solution(problem.solve_with(options()))?
            .map_or(0.0, |s| s.var_value(alpha).clamp(0.0, 1.0)))
    }

    /// The diagnosis of an empty admissible set.
    fn diagnose<const N: usize, const M: usize>(space: &Admissible<'_, N, M>) -> DistributionError
    where
        Const<M>: TaskDim,
    {
        let preload_alone = match preload_alone_feasible(space) {
            Ok(ok) => ok,
            Err(e) => return e,
        };
        match largest_scale(space) {
            Ok(scale) => space.infeasible(preload_alone, scale),
            Err(e) => e,
        }
    }

    /// The torques of `vars` in N·mm, with the equilibrium's rounding corrected by a minimum-norm
    /// step (a few ulps: it moves no bound measurably).
    fn read<const N: usize, const M: usize>(
        space: &Admissible<'_, N, M>,
        solution: &Solution,
        vars: &[Variable],
    ) -> SVector<f64, N>
    where
        Const<M>: TaskDim,
    {
        let tau = SVector::<f64, N>::from_fn(|i, _| {
            solution.var_value(vars[i]) * space.limits.tau_max[i]
        });
        let residual = space.w - space.j.transpose() * tau;
        tau + min_norm(&space.j, &residual)
    }

    /// `min u` over the preload, with `|τ_i| ≤ u τmax_i`: the least-utilisation torques.
    pub(in crate::distribution) fn least_utilisation<const N: usize, const M: usize>(
        space: &Admissible<'_, N, M>,
    ) -> Result<SVector<f64, N>, DistributionError>
    where
        Const<M>: TaskDim,
    {
        let mut problem = Problem::new(OptimizationDirection::Minimize);
        let tau = torques(&mut problem, space, |_| 0.0, false, true);
        let u = problem.add_var(1.0, (0.0, f64::INFINITY));
        for &v in &tau {
            problem.add_constraint([(v, 1.0), (u, -1.0)], ComparisonOp::Le, 0.0);
            problem.add_constraint([(v, -1.0), (u, -1.0)], ComparisonOp::Le, 0.0);
        }
        let Some(solution) = solution(problem.solve_with(options()))? else {
            return Err(diagnose(space));
        };
        if solution.var_value(u) > 1.0 + FEASIBILITY {
            return Err(diagnose(space));
        }
        Ok(read(space, &solution, &tau))
    }

    /// `vᵀ K v = c0 + Σ_i c_i τ′_i` for the scaled matrix `D K D`.
    fn along<const N: usize, const M: usize>(
        space: &Admissible<'_, N, M>,
        family: &TorqueFamily<N, M>,
        d: &SMatrix<f64, M, M>,
        v: &SVector<f64, M>,
    ) -> (f64, Vec<f64>) {
        let q = |k: &SMatrix<f64, M, M>| (v.transpose() * d * k * d * v)[0];
        (q(&family.k0), (0..N).map(|i| q(&family.a[i]) * space.limits.tau_max[i]).collect())
    }

    pub(in crate::distribution) fn stiffest<const N: usize, const M: usize>(
        space: &Admissible<'_, N, M>,
        family: &TorqueFamily<N, M>,
        d: &SMatrix<f64, M, M>,
        target: &StiffnessTarget<M>,
    ) -> Result<SVector<f64, N>, DistributionError>
    where
        Const<M>: TaskDim,
    {
        // The admissible set must not be empty; this also gives the fallback of a flat target.
        let start = space.least_utilisation()?.tau;
        let k_at = |tau: &SVector<f64, N>| {
            let mut k = family.k0;
            for i in 0..N {
                k += family.a[i] * tau[i];
            }
            d * k * d
        };
        if let StiffnessTarget::Direction(v) = target {
            let (_, slope) = along(space, family, &SMatrix::identity(), v);
            let size = family.k0.norm() * v.norm_squared();
            if slope.iter().all(|s| s.abs() <= 1e-14 * size) {
                return Ok(start);
            }
            let mut problem = Problem::new(OptimizationDirection::Maximize);
            let tau = torques(&mut problem, space, |i| slope[i], true, true);
            let solution =
                solution(problem.solve_with(options()))?.ok_or(DistributionError::SolverFailed)?;
            return Ok(read(space, &solution, &tau));
        }
        // Kelley: max s subject to s ≤ vᵀ K(τ) v for every cut v gathered so far; each round
        // adds the eigenvector of λ_min at the programme's optimum as a new cut, to the solved
        // programme (the simplex restarts from its last basis). The programme's s bounds λ_min
        // from above, the evaluated λ_min from below.
        let size = k_at(&SVector::zeros()).norm()
            + (0..N).map(|i| (d * family.a[i] * d).norm() * space.limits.tau_max[i]).sum::<f64>();
        let mut problem = Problem::new(OptimizationDirection::Maximize);
        let tau = torques(&mut problem, space, |_| 0.0, true, true);
        let s = problem.add_var(1.0, (f64::NEG_INFINITY, f64::INFINITY));
        let cut = |v: &SVector<f64, M>| {
            let (c0, c) = along(space, family, d, v);
            let mut expr = LinearExpr::empty();
            expr.add(s, 1.0);
            for (i, &vi) in tau.iter().enumerate() {
                expr.add(vi, -c[i]);
            }
            (expr, c0)
        };
        // A first polyhedral picture of λ_min: the axes, their bisectors and the eigenvectors
        // at the least-utilisation torques.
        let mut first: Vec<SVector<f64, M>> = Vec::new();
        for a in 0..M {
            first.push(SVector::from_fn(|r, _| f64::from(u8::from(r == a))));
            for b in a + 1..M {
                for sign in [1.0, -1.0] {
                    first.push(
                        SVector::<f64, M>::from_fn(|r, _| {
                            if r == a {
                                1.0
                            } else if r == b {
                                sign
                            } else {
                                0.0
                            }
                        })
                        .normalize(),
                    );
                }
            }
        }
        first.push(min_eigenpair(&k_at(&start)).1);
        for v in &first {
            let (expr, c0) = cut(v);
            problem.add_constraint(expr, ComparisonOp::Le, c0);
        }
        let mut current =
            solution(problem.solve_with(options()))?.ok_or(DistributionError::SolverFailed)?;
        let mut best = (min_eigenpair(&k_at(&start)).0, start);
        for _ in 0..MAX_CUTS {
            let tau_now = read(space, &current, &tau);
            let (lambda, v) = min_eigenpair(&k_at(&tau_now));
            if lambda > best.0 {
                best = (lambda, tau_now);
            }
            if current.var_value(s) - best.0 <= CUT_TOLERANCE * size {
                break;
            }
            let (expr, c0) = cut(&v);
            current = solution(current.add_constraint(expr, ComparisonOp::Le, c0))?
                .ok_or(DistributionError::SolverFailed)?;
        }
        Ok(best.1)
    }
}
