//! Null spaces of two or more dimensions (docs/model.md §11): the preload and stiffness problems
//! as linear programmes in the null-space coordinates, solved by `microlp`'s simplex method
//! (feature `lp`). A simplex method ends on a vertex, where the active bounds hold to rounding,
//! so the results meet the ratings and the preload to far better than the `1e-9 · τmax`
//! promised; an interior-point solver would stop a tolerance short of them.

use nalgebra::{Const, SMatrix};

use super::limits::{Admissible, Coords};
use super::stiffest::{Family, StiffnessTarget};
use super::task::TaskDim;
use super::DistributionError;

#[cfg(not(feature = "lp"))]
pub(super) fn least_utilisation<const N: usize>(
    space: &Admissible<'_, N>,
) -> Result<Coords<N>, DistributionError> {
    Err(DistributionError::NeedsSolver { null_dim: space.d })
}

#[cfg(not(feature = "lp"))]
pub(super) fn stiffest<const N: usize, const M: usize>(
    space: &Admissible<'_, N>,
    _family: &Family<N, M>,
    _d: &SMatrix<f64, M, M>,
    _target: &StiffnessTarget<M>,
) -> Result<Coords<N>, DistributionError>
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
        ComparisonOp, LinearExpr, OptimizationDirection, Problem, SolveOptions, Variable,
    };

    use super::*;
    use crate::distribution::stiffest::{min_eigenpair, min_eigenvalue};

    /// Absolute feasibility tolerance of the simplex, on bounds scaled by each rating (so it is
    /// `1e-10 · τmax_i` in torque): microlp's smallest.
    const FEASIBILITY: f64 = 1e-10;

    /// Kelley's cutting planes stop once the LP's bound is within this of `λ_min`, relative to
    /// `|K|`.
    const CUT_TOLERANCE: f64 = 1e-10;

    /// At most this many cutting planes.
    const MAX_CUTS: usize = 200;

    fn options() -> SolveOptions {
        let mut options = SolveOptions::default();
        options.tolerances.feasibility = FEASIBILITY;
        options
    }

    /// `Ok(Some(values))`, `Ok(None)` if infeasible, `Err` if the solver failed.
    fn solve(problem: &Problem, vars: &[Variable]) -> Result<Option<Vec<f64>>, DistributionError> {
        match problem.solve_with(options()) {
            Ok(outcome) => match outcome.into_solution() {
                Ok(solution) => Ok(Some(vars.iter().map(|&v| solution.var_value(v)).collect())),
                Err(_) => Err(DistributionError::SolverFailed),
            },
            Err(microlp::Error::Infeasible) => Ok(None),
            Err(_) => Err(DistributionError::SolverFailed),
        }
    }

    /// The preload's scale in the rows: fixed at 1, or a variable `α`.
    #[derive(Copy, Clone)]
    enum Scale {
        One,
        Var(Variable),
    }

    /// `Σ_k t_k B_ik / m_i` and `τ_r,i / m_i` for actuator `i` (scaled by its rating `m_i`).
    fn row<const N: usize>(
        space: &Admissible<'_, N>,
        t: &[Variable],
        i: usize,
        sign: f64,
    ) -> (LinearExpr, f64) {
        let m = space.limits.tau_max[i];
        let expr = t.iter().enumerate().map(|(k, &v)| (v, sign * space.basis[k][i] / m)).collect();
        (expr, sign * space.base[i] / m)
    }

    /// The preload rows `s_i (τ_r,i + B_i t) ≥ α τpre_i`, scaled by `1/m_i`.
    fn add_preload<const N: usize>(
        problem: &mut Problem,
        space: &Admissible<'_, N>,
        t: &[Variable],
        scale: Scale,
    ) {
        let Some(p) = &space.limits.preload else { return };
        for i in 0..N {
            let m = space.limits.tau_max[i];
            let (mut expr, base) = row(space, t, i, p.signs[i]);
            let rhs = match scale {
                Scale::One => p.torque[i] / m - base,
                Scale::Var(alpha) => {
                    expr.add(alpha, -p.torque[i] / m);
                    -base
                }
            };
            problem.add_constraint(expr, ComparisonOp::Ge, rhs);
        }
    }

    /// The rating rows `|τ_r,i + B_i t| ≤ m_i`, or `≤ u m_i` with `u` a variable.
    fn add_ratings<const N: usize>(
        problem: &mut Problem,
        space: &Admissible<'_, N>,
        t: &[Variable],
        u: Option<Variable>,
    ) {
        for i in 0..N {
            for sign in [1.0, -1.0] {
                let (mut expr, base) = row(space, t, i, sign);
                let rhs = match u {
                    Some(u) => {
                        expr.add(u, -1.0);
                        -base
                    }
                    None => 1.0 - base,
                };
                problem.add_constraint(expr, ComparisonOp::Le, rhs);
            }
        }
    }

    fn coords(problem: &mut Problem, d: usize) -> Vec<Variable> {
        (0..d).map(|_| problem.add_var(0.0, (f64::NEG_INFINITY, f64::INFINITY))).collect()
    }

    fn to_coords<const N: usize>(values: &[f64]) -> Coords<N> {
        let mut t = Coords::<N>::zeros();
        for (k, v) in values.iter().enumerate() {
            t[k] = *v;
        }
        t
    }

    /// The largest preload scale `α ∈ [0, 1]` that the ratings admit, 0 if none.
    fn largest_scale<const N: usize>(space: &Admissible<'_, N>) -> Result<f64, DistributionError> {
        let mut problem = Problem::new(OptimizationDirection::Maximize);
        let t = coords(&mut problem, space.d);
        let alpha = problem.add_var(1.0, (0.0, 1.0));
        add_ratings(&mut problem, space, &t, None);
        add_preload(&mut problem, space, &t, Scale::Var(alpha));
        Ok(solve(&problem, &[alpha])?.map_or(0.0, |v| v[0].clamp(0.0, 1.0)))
    }

    /// The diagnosis of an empty admissible set.
    fn diagnose<const N: usize>(space: &Admissible<'_, N>) -> DistributionError {
        let mut problem = Problem::new(OptimizationDirection::Minimize);
        let t = coords(&mut problem, space.d);
        add_preload(&mut problem, space, &t, Scale::One);
        let preload_alone = match solve(&problem, &t) {
            Ok(v) => v.is_some(),
            Err(e) => return e,
        };
        match largest_scale(space) {
            Ok(scale) => space.infeasible(preload_alone, scale),
            Err(e) => e,
        }
    }

    /// `min u` over the preload, with `|τ_i| ≤ u τmax_i`: the least-utilisation coordinates.
    pub(in crate::distribution) fn least_utilisation<const N: usize>(
        space: &Admissible<'_, N>,
    ) -> Result<Coords<N>, DistributionError> {
        let mut problem = Problem::new(OptimizationDirection::Minimize);
        let t = coords(&mut problem, space.d);
        let u = problem.add_var(1.0, (0.0, f64::INFINITY));
        add_ratings(&mut problem, space, &t, Some(u));
        add_preload(&mut problem, space, &t, Scale::One);
        let Some(values) = solve(&problem, &t)? else {
            return Err(diagnose(space));
        };
        let t = to_coords::<N>(&values);
        let rated = space.at(&t);
        if rated.utilisation > 1.0 + 1e-9 {
            return Err(diagnose(space));
        }
        Ok(t)
    }

    /// The admissible rows (ratings and preload at full scale) on `t`.
    fn admissible<const N: usize>(
        problem: &mut Problem,
        space: &Admissible<'_, N>,
        t: &[Variable],
    ) {
        add_ratings(problem, space, t, None);
        add_preload(problem, space, t, Scale::One);
    }

    pub(in crate::distribution) fn stiffest<const N: usize, const M: usize>(
        space: &Admissible<'_, N>,
        family: &Family<N, M>,
        d: &SMatrix<f64, M, M>,
        target: &StiffnessTarget<M>,
    ) -> Result<Coords<N>, DistributionError>
    where
        Const<M>: TaskDim,
    {
        // The admissible set must not be empty; this also gives the fallback of a flat target.
        let start = least_utilisation(space)?;
        let scaled = |k: &SMatrix<f64, M, M>| d * k * d;
        match target {
            StiffnessTarget::Direction(v) => {
                let slope: Vec<f64> =
                    (0..space.d).map(|j| (v.transpose() * family.dk[j] * v)[0]).collect();
                let size = family.k0.norm() * v.norm_squared();
                if slope.iter().all(|s| s.abs() <= 1e-14 * size) {
                    return Ok(start);
                }
                let mut problem = Problem::new(OptimizationDirection::Maximize);
                let t: Vec<Variable> = slope
                    .iter()
                    .map(|&s| problem.add_var(s, (f64::NEG_INFINITY, f64::INFINITY)))
                    .collect();
                admissible(&mut problem, space, &t);
                let values = solve(&problem, &t)?.ok_or(DistributionError::SolverFailed)?;
                Ok(to_coords::<N>(&values))
            }
            _ => {
                // Kelley: max s subject to s ≤ vᵀ K(t) v for every cut v gathered so far; each
                // round adds the eigenvector of λ_min at the LP's optimum. The LP's s bounds
                // λ_min from above, the evaluated λ_min from below.
                let size = scaled(&family.k0).norm()
                    + (0..space.d).map(|j| scaled(&family.dk[j]).norm()).sum::<f64>();
                let mut cuts: Vec<nalgebra::SVector<f64, M>> = (0..M)
                    .map(|k| {
                        nalgebra::SVector::<f64, M>::from_fn(|r, _| f64::from(u8::from(r == k)))
                    })
                    .collect();
                let mut best = (min_eigenvalue(&scaled(&family.at(&start))), start);
                for _ in 0..MAX_CUTS {
                    let mut problem = Problem::new(OptimizationDirection::Maximize);
                    let t = coords(&mut problem, space.d);
                    let s = problem.add_var(1.0, (f64::NEG_INFINITY, f64::INFINITY));
                    for v in &cuts {
                        let mut expr = LinearExpr::empty();
                        expr.add(s, 1.0);
                        for (j, &tj) in t.iter().enumerate() {
                            expr.add(tj, -(v.transpose() * scaled(&family.dk[j]) * v)[0]);
                        }
                        problem.add_constraint(
                            expr,
                            ComparisonOp::Le,
                            (v.transpose() * scaled(&family.k0) * v)[0],
                        );
                    }
                    admissible(&mut problem, space, &t);
                    let mut vars = t.clone();
                    vars.push(s);
                    let values = solve(&problem, &vars)?.ok_or(DistributionError::SolverFailed)?;
                    let tc = to_coords::<N>(&values[..space.d]);
                    let bound = values[space.d];
                    let k = scaled(&family.at(&tc));
                    let (lambda, v) = min_eigenpair(&k);
                    if lambda > best.0 {
                        best = (lambda, tc);
                    }
                    if bound - best.0 <= CUT_TOLERANCE * size {
                        break;
                    }
                    cuts.push(v);
                }
                Ok(best.1)
            }
        }
    }
}
