//! Levenberg–Marquardt on the column-scaled residual Jacobian, through its SVD: the step is the
//! damped pseudo-inverse restricted to the numerically identifiable subspace, so directions the
//! samples cannot see are never moved (docs/model.md §13).

use core::f64::consts::PI;

use nalgebra::{DMatrix, DVector, SVector};

use super::{Calibration, CalibrationError, Direction, Options, Sample, Unknown};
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
/// norm); an iteration whose step does not lower the sum of squares raises the damping and tries
/// again. The fit stops one iteration after a step falls below 1e-12 of the unknowns' norm.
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
) -> Result<Calibration<N, P>, CalibrationError>
where
    R: Parameterized<N, M, P> + Clone,
{
    if let Some(&index) = options.fixed.iter().find(|&&i| i >= P) {
        return Err(CalibrationError::InvalidFixed { index, parameters: P });
    }
    if let Some(sample) =
        samples.iter().position(|s| s.pose.iter().chain(s.angles.iter()).any(|v| !v.is_finite()))
    {
        return Err(CalibrationError::NonFinite { sample });
    }
    let names = R::parameter_names();
    let mut unknowns: Vec<Unknown> = (0..P)
        .filter(|j| !options.fixed.contains(j))
        .map(|index| Unknown::Parameter { index, name: names[index] })
        .collect();
    if options.fit_offsets {
        unknowns.extend((0..N).map(Unknown::Offset));
    }
    let residuals = N * samples.len();
    if residuals < unknowns.len() {
        return Err(CalibrationError::TooFewSamples { residuals, unknowns: unknowns.len() });
    }

    let mut problem =
        Problem { model: robot.clone(), start: robot.parameters(), samples, unknowns: &unknowns };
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
        let svd = scaled.g.svd(true, true);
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
    let svd = scaled.g.svd(false, true);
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
    robot.set_parameters(&parameters);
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

/// `v` as a unit vector with its components named, small ones left out.
fn direction(v: &DVector<f64>, unknowns: &[Unknown]) -> Direction {
    let v = v.normalize();
    let mut components: Vec<(Unknown, f64)> = unknowns
        .iter()
        .zip(v.iter())
        .filter(|(_, c)| c.abs() > 1e-6)
        .map(|(u, c)| (*u, *c))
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

/// The samples and the unknowns' layout, with a working copy of the robot.
struct Problem<'a, R, const N: usize, const M: usize, const P: usize> {
    model: R,
    /// The starting parameters: the fixed ones keep these values.
    start: SVector<f64, P>,
    samples: &'a [Sample<N, M>],
    unknowns: &'a [Unknown],
}

impl<R, const N: usize, const M: usize, const P: usize> Problem<'_, R, N, M, P>
where
    R: Parameterized<N, M, P>,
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
    fn unpack(&self, u: &DVector<f64>) -> (SVector<f64, P>, SVector<f64, N>) {
        let mut p = self.start;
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
        self.model.set_parameters(&p);
        let mut e = DVector::zeros(N * self.samples.len());
        for (k, s) in self.samples.iter().enumerate() {
            let theta = self.model.inverse_kinematics(&s.pose);
            for i in 0..N {
                if !theta[i].is_finite() {
                    return Err((k, i));
                }
                e[k * N + i] = wrap(s.angles[i] - theta[i] + o[i]);
            }
        }
        Ok(e)
    }

    /// `∂e/∂u` with unit-norm columns: `−∂θ_i/∂p_j` from the generated parameter Jacobian, and
    /// `+1` on the rows of actuator `i` for offset `i`.
    fn scaled_jacobian(&mut self, u: &DVector<f64>) -> Scaled {
        let (p, _) = self.unpack(u);
        self.model.set_parameters(&p);
        let mut g = DMatrix::zeros(N * self.samples.len(), self.unknowns.len());
        for (k, s) in self.samples.iter().enumerate() {
            let d = self.model.ik_parameter_jacobian(&s.pose);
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
