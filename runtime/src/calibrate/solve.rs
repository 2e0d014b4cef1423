//! Levenberg–Marquardt on the column-scaled residual Jacobian, through its SVD: the step is the
//! damped pseudo-inverse restricted to the numerically identifiable subspace, so directions the
//! samples cannot see are never moved (docs/model.md §13).

use core::f64::consts::PI;

use nalgebra::{DMatrix, DVector, SVector};

use super::{Calibration, CalibrationError, Direction, Model, Options, Sample, Unknown};
use crate::Parameterized;

/// Singular values below this fraction of the largest are taken as zero.
const RANK_TOLERANCE: f64 = 1e-10;
/// The fit has converged once a step is below this, relative to the unknowns' size.
const STEP_TOLERANCE: f64 = 1e-12;

/// Fits the robot's free parameters (and, with [`Options::fit_offsets`], the encoder offsets) to
/// `samples` and writes the fitted parameters into `robot`; `robot` is unchanged on `Err`.
///
/// Starts from the robot's current parameters and zero offsets. Each iteration solves the
/// damped least-squares step with the SVD of the residual Jacobian `G` (columns scaled to unit
/// norm), restricted to its numerically identifiable subspace; an iteration whose step does not
/// lower the sum of squares raises the damping and tries again. The fit stops one iteration after
/// a step falls below 1e-12 of the unknowns' norm.
///
/// # Errors
/// [`CalibrationError::TooFewSamples`] when there are fewer residuals than free unknowns,
/// [`NonFinite`](CalibrationError::NonFinite) for a NaN or infinite sample,
/// [`Unreachable`](CalibrationError::Unreachable) when a chain cannot reach a sample's pose at
/// the start, [`InvalidFixed`](CalibrationError::InvalidFixed) for a fixed index that is not a
/// parameter, and [`NoConvergence`](CalibrationError::NoConvergence) at the iteration cap.
pub fn fit<R, const N: usize, const M: usize, const P: usize>(
    robot: &mut R,
    samples: &[Sample<N, M>],
    options: &Options,
) -> Result<Calibration<N>, CalibrationError>
where
    R: Parameterized<N, M, P>,
{
    fit_model(&mut Generated::<R, P>(robot), samples, options)
}

/// [`fit`] for a robot known only at run time, through the [`Model`] it implements (the
/// command line's TOML robots).
///
/// # Errors
/// As [`fit`].
pub fn fit_model<Md, const N: usize, const M: usize>(
    model: &mut Md,
    samples: &[Sample<N, M>],
    options: &Options,
) -> Result<Calibration<N>, CalibrationError>
where
    Md: Model<N, M>,
{
    let start = model.values();
    let result = solve(model, &start, samples, options);
    if result.is_err() {
        model.set_values(&start);
    }
    result
}

/// A generated [`Parameterized`] robot as a [`Model`].
struct Generated<'a, R, const P: usize>(&'a mut R);

impl<R, const N: usize, const M: usize, const P: usize> Model<N, M> for Generated<'_, R, P>
where
    R: Parameterized<N, M, P>,
{
    fn names(&self) -> Vec<String> {
        R::parameter_names().iter().map(|n| (*n).to_string()).collect()
    }

    fn values(&self) -> DVector<f64> {
        DVector::from_column_slice(self.0.parameters().as_slice())
    }

    fn set_values(&mut self, p: &DVector<f64>) {
        self.0.set_parameters(&SVector::from_column_slice(p.as_slice()));
    }

    fn angles(&self, x: &SVector<f64, M>) -> SVector<f64, N> {
        self.0.inverse_kinematics(x)
    }

    fn angle_jacobian(&self, x: &SVector<f64, M>) -> DMatrix<f64> {
        let d = self.0.ik_parameter_jacobian(x);
        DMatrix::from_column_slice(N, P, d.as_slice())
    }
}

fn solve<Md, const N: usize, const M: usize>(
    model: &mut Md,
    start: &DVector<f64>,
    samples: &[Sample<N, M>],
    options: &Options,
) -> Result<Calibration<N>, CalibrationError>
where
    Md: Model<N, M>,
{
    let parameters = start.len();
    if let Some(&index) = options.fixed.iter().find(|&&i| i >= parameters) {
        return Err(CalibrationError::InvalidFixed { index, parameters });
    }
    if let Some(sample) =
        samples.iter().position(|s| s.pose.iter().chain(s.angles.iter()).any(|v| !v.is_finite()))
    {
        return Err(CalibrationError::NonFinite { sample });
    }
    let names = model.names();
    let mut unknowns: Vec<Unknown> = (0..parameters)
        .filter(|j| !options.fixed.contains(j))
        .map(|index| Unknown::Parameter { index, name: names[index].clone() })
        .collect();
    if options.fit_offsets {
        unknowns.extend((0..N).map(Unknown::Offset));
    }
    let residuals = N * samples.len();
    if residuals < unknowns.len() {
        return Err(CalibrationError::TooFewSamples { residuals, unknowns: unknowns.len() });
    }

    let mut problem = Problem { model, start, samples, unknowns: &unknowns };
    let mut u = problem.pack(&SVector::zeros());
    let mut e = match problem.residuals(&u) {
        Ok(e) => e,
        Err((sample, chain)) => return Err(CalibrationError::Unreachable { sample, chain }),
    };
    let rms_of = |e: &DVector<f64>| (e.norm_squared() / residuals.max(1) as f64).sqrt();
    let rms_before = rms_of(&e);
    let mut lambda = 1e-3;
    // Set once a step falls below the tolerance; the fit ends one iteration later.
    let mut finishing = false;
    let mut done = false;
    let mut iterations = 0;
    while iterations < options.max_iterations && !done {
        iterations += 1;
        let scaled = problem.scaled_jacobian(&u);
        let Some(svd) = decompose(scaled.g) else {
            return Err(CalibrationError::Degenerate { iterations });
        };
        let (uu, vt) = (svd.u.as_ref().expect("computed"), svd.v_t.as_ref().expect("computed"));
        let s_max = svd.singular_values.max();
        let projected = uu.transpose() * &e;
        let cost = e.norm_squared();
        let mut small;
        // Raise the damping until a step does not raise the cost, or the step is negligible.
        loop {
            let mut step = DVector::zeros(unknowns.len());
            for (k, &s) in svd.singular_values.iter().enumerate() {
                if s > RANK_TOLERANCE * s_max {
                    let damped = s / (s * s + lambda * s_max * s_max);
                    step -= vt.row(k).transpose() * (damped * projected[k]);
                }
            }
            let step = step.component_div(&scaled.norms);
            small = step.norm() <= STEP_TOLERANCE * (1.0 + u.norm());
            let trial = &u + &step;
            match problem.residuals(&trial) {
                Ok(te) if te.norm_squared() <= cost => {
                    u = trial;
                    e = te;
                    lambda = (lambda / 10.0).max(1e-15);
                    break;
                }
                _ if small => break,
                // No step lowers the cost however short: a minimum, to rounding.
                _ if lambda > 1e20 => {
                    small = true;
                    break;
                }
                _ => lambda *= 10.0,
            }
        }
        done = finishing;
        finishing |= small;
    }
    if !done {
        return Err(CalibrationError::NoConvergence { iterations, rms: rms_of(&e) });
    }

    // The statistics at the solution.
    let scaled = problem.scaled_jacobian(&u);
    let Some(svd) = decompose(scaled.g) else {
        return Err(CalibrationError::Degenerate { iterations });
    };
    let vt = svd.v_t.as_ref().expect("computed");
    let s_max = svd.singular_values.max();
    let rank = svd.singular_values.iter().filter(|&&s| s > RANK_TOLERANCE * s_max).count();
    let ssr = e.norm_squared();
    let unidentifiable = svd
        .singular_values
        .iter()
        .enumerate()
        .filter(|(_, &s)| s <= RANK_TOLERANCE * s_max)
        .map(|(k, _)| direction(&vt.row(k).transpose().component_div(&scaled.norms), &unknowns))
        .collect();
    let covariance = (rank == unknowns.len() && residuals > rank).then(|| {
        let sigma2 = ssr / (residuals - rank) as f64;
        let mut c = DMatrix::zeros(unknowns.len(), unknowns.len());
        for (k, &s) in svd.singular_values.iter().enumerate() {
            let v = vt.row(k).transpose().component_div(&scaled.norms);
            c += (&v * v.transpose()) * (sigma2 / (s * s));
        }
        c
    });
    let (parameters, offsets) = problem.unpack(&u);
    problem.model.set_values(&parameters);
    Ok(Calibration {
        parameters,
        offsets,
        rms_before,
        rms: rms_of(&e),
        unknowns,
        covariance,
        rank,
        unidentifiable,
        iterations,
    })
}

/// The SVD of the scaled residual Jacobian, or `None` when it holds a non-finite entry (a
/// sample at a singular pose of the current geometry) or the iteration does not converge (which
/// an unchecked SVD would never report).
fn decompose(g: DMatrix<f64>) -> Option<nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>> {
    if g.iter().all(|v| v.is_finite()) {
        g.try_svd(true, true, f64::EPSILON, 100_000)
    } else {
        None
    }
}

/// `v` as a unit vector with its components named, small ones left out.
fn direction(v: &DVector<f64>, unknowns: &[Unknown]) -> Direction {
    let v = v.normalize();
    let mut components: Vec<(Unknown, f64)> = unknowns
        .iter()
        .zip(v.iter())
        .filter(|(_, c)| c.abs() > 1e-6)
        .map(|(u, c)| (u.clone(), *c))
        .collect();
    components.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    // A direction and its negative are the same; show the largest component positive.
    if components.first().is_some_and(|(_, c)| *c < 0.0) {
        components.iter_mut().for_each(|(_, c)| *c = -*c);
    }
    Direction { components }
}

/// `a` wrapped into `(−π, π]`.
fn wrap(a: f64) -> f64 {
    let w = a - 2.0 * PI * (a / (2.0 * PI)).round();
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

/// The residual Jacobian with unit-norm columns, and the norms it was divided by (a column of
/// zeros keeps norm 1: that unknown changes nothing and shows up as unidentifiable).
struct Scaled {
    g: DMatrix<f64>,
    norms: DVector<f64>,
}

/// The samples and the unknowns' layout, with the model being fitted.
struct Problem<'a, Md, const N: usize, const M: usize> {
    model: &'a mut Md,
    /// The starting parameters: the fixed ones keep these values.
    start: &'a DVector<f64>,
    samples: &'a [Sample<N, M>],
    unknowns: &'a [Unknown],
}

impl<Md, const N: usize, const M: usize> Problem<'_, Md, N, M>
where
    Md: Model<N, M>,
{
    /// The unknowns' vector at the starting parameters and offsets `o`.
    fn pack(&self, o: &SVector<f64, N>) -> DVector<f64> {
        DVector::from_iterator(
            self.unknowns.len(),
            self.unknowns.iter().map(|u| match *u {
                Unknown::Parameter { index, .. } => self.start[index],
                Unknown::Offset(i) => o[i],
            }),
        )
    }

    /// Parameters and offsets from the unknowns.
    fn unpack(&self, u: &DVector<f64>) -> (DVector<f64>, SVector<f64, N>) {
        let mut p = self.start.clone();
        let mut o = SVector::zeros();
        for (k, unknown) in self.unknowns.iter().enumerate() {
            match *unknown {
                Unknown::Parameter { index, .. } => p[index] = u[k],
                Unknown::Offset(i) => o[i] = u[k],
            }
        }
        (p, o)
    }

    /// `wrap(θ_k,i − θ_i(x_k; p) + o_i)` stacked sample by sample, or the first `(sample,
    /// chain)` whose angle is not finite.
    fn residuals(&mut self, u: &DVector<f64>) -> Result<DVector<f64>, (usize, usize)> {
        let (p, o) = self.unpack(u);
        self.model.set_values(&p);
        let mut e = DVector::zeros(N * self.samples.len());
        for (k, s) in self.samples.iter().enumerate() {
            let theta = self.model.angles(&s.pose);
            for i in 0..N {
                if !theta[i].is_finite() {
                    return Err((k, i));
                }
                e[k * N + i] = wrap(s.angles[i] - theta[i] + o[i]);
            }
        }
        Ok(e)
    }

    /// `∂e/∂u` with unit-norm columns: `−∂θ_i/∂p_j` from the parameter Jacobian, and `+1` on
    /// the rows of actuator `i` for offset `i`.
    fn scaled_jacobian(&mut self, u: &DVector<f64>) -> Scaled {
        let (p, _) = self.unpack(u);
        self.model.set_values(&p);
        let mut g = DMatrix::zeros(N * self.samples.len(), self.unknowns.len());
        for (k, s) in self.samples.iter().enumerate() {
            let d = self.model.angle_jacobian(&s.pose);
            for (c, unknown) in self.unknowns.iter().enumerate() {
                for i in 0..N {
                    g[(k * N + i, c)] = match *unknown {
                        Unknown::Parameter { index, .. } => -d[(i, index)],
                        Unknown::Offset(o) => f64::from(u8::from(o == i)),
                    };
                }
            }
        }
        let norms = DVector::from_iterator(
            g.ncols(),
            g.column_iter().map(|c| {
                let n = c.norm();
                if n > 0.0 {
                    n
                } else {
                    1.0
                }
            }),
        );
        for (mut c, n) in g.column_iter_mut().zip(norms.iter()) {
            c /= *n;
        }
        Scaled { g, norms }
    }
}
