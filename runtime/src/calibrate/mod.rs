//! Kinematic calibration: the robot's geometry and encoder offsets identified from measured poses
//! (docs/model.md §13).
//!
//! A pose sensor (a camera, a laser tracker) measures the end-effector `x_k` at a few dozen poses
//! while the encoders read `θ_k`. The model is `θ_k,i = θ_i(x_k; p) − o_i + noise`, with `p` the
//! robot's [parameters](crate::Parameterized) and `o_i` each encoder's zero offset (rad). [`fit`]
//! minimises `Σ wrap(θ_k,i − θ_i(x_k; p) + o_i)²` by Levenberg–Marquardt, using the generated
//! `∂θ/∂p`, and reports how well the data pin each unknown down: the covariance of the estimate,
//! the rank, and the combinations the data cannot see.
//!
//! **The poses must be measured in the robot's base frame.** With the sensor's own frame unknown,
//! a rigid motion of every base together (and with it the measured poses) leaves the angles
//! unchanged, so the bases are not identifiable; fix them, or measure the frame first.
//!
//! ```
//! use kinegen::calibrate::{fit, Options, Sample};
//! use kinegen::nalgebra::{SVector, Vector2};
//! use kinegen::{ParallelRobot, Robot};
//!
//! #[derive(Robot, Clone)]
//! #[robot(task = "point")]
//! #[chain(base = [0.0, 0.0], proximal = self.a[0], distal = self.b[0], elbow = "left")]
//! #[chain(base = [400.0, 0.0], proximal = self.a[1], distal = self.b[1], elbow = "left")]
//! #[chain(base = [200.0, 346.41016151377545], proximal = self.a[2], distal = self.b[2], elbow = "left")]
//! struct Arm {
//!     a: [f64; 3],
//!     b: [f64; 3],
//! }
//!
//! // The robot as built: links a little off the drawing's 200 mm.
//! let built = Arm { a: [200.3, 199.6, 200.1], b: [199.8, 200.4, 200.2] };
//! let samples: Vec<Sample<3, 2>> = (0..20)
//!     .map(|k| {
//!         let t = k as f64 * 0.7;
//!         let x = Vector2::new(200.0 + 60.0 * t.cos(), 115.0 + 50.0 * (1.3 * t).sin());
//!         Sample { pose: x, angles: built.inverse_kinematics(&x) }
//!     })
//!     .collect();
//! let mut model = Arm { a: [200.0; 3], b: [200.0; 3] };
//! let fitted = fit(&mut model, &samples, &Options::default().without_offsets())?;
//! assert!((model.a[0] - 200.3).abs() < 1e-9);
//! assert_eq!(fitted.rank, 6);
//! # Ok::<(), kinegen::calibrate::CalibrationError>(())
//! ```

mod solve;

use core::fmt;

use nalgebra::{DMatrix, DVector, SVector};

pub use solve::{fit, fit_model};

/// A robot whose angles and their parameter Jacobian are evaluated at run time, for
/// [`fit_model`]: what [`Parameterized`](crate::Parameterized) gives a compiled robot, with the
/// parameter count known only at run time. The methods mirror
/// [`Parameterized`](crate::Parameterized)'s.
pub trait Model<const N: usize, const M: usize> {
    /// The parameters' names, in order.
    fn names(&self) -> Vec<String>;
    /// The current parameters.
    fn values(&self) -> DVector<f64>;
    /// Sets the parameters.
    fn set_values(&mut self, p: &DVector<f64>);
    /// `θ(x; p)` (rad); non-finite where a chain cannot reach.
    fn angles(&self, x: &SVector<f64, M>) -> SVector<f64, N>;
    /// `∂θ/∂p` at `x`, `N × P` (rad/mm).
    fn angle_jacobian(&self, x: &SVector<f64, M>) -> DMatrix<f64>;
}

/// One measurement: the end-effector pose from the external sensor and the encoder readings.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Sample<const N: usize, const M: usize> {
    /// The measured pose in the robot's base frame (mm; and rad for the pose task's `γ`).
    pub pose: SVector<f64, M>,
    /// The encoder readings `θ_k` (rad), offsets not removed.
    pub angles: SVector<f64, N>,
}

/// What [`fit`] estimates and how hard it tries.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Indices of parameters held at their current values.
    pub fixed: Vec<usize>,
    /// Whether to estimate the encoder offsets (otherwise they are taken as zero).
    pub fit_offsets: bool,
    /// The most Levenberg–Marquardt iterations before [`CalibrationError::NoConvergence`].
    pub max_iterations: usize,
}

impl Default for Options {
    /// Every parameter and every offset free, at most 100 iterations.
    fn default() -> Self {
        Options { fixed: Vec::new(), fit_offsets: true, max_iterations: 100 }
    }
}

impl Options {
    /// Holds the parameters at `indices` fixed (indices into
    /// [`Parameterized::parameter_names`](crate::Parameterized::parameter_names)).
    pub fn fix(mut self, indices: &[usize]) -> Self {
        self.fixed.extend_from_slice(indices);
        self
    }

    /// Takes the encoder offsets as zero instead of estimating them.
    pub fn without_offsets(mut self) -> Self {
        self.fit_offsets = false;
        self
    }
}

/// One unknown of the fit.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Unknown {
    /// Parameter `index`, named as written (`self.a[0]`); mm.
    Parameter {
        /// Its index in the robot's parameters.
        index: usize,
        /// Its name (for a generated robot, the expression as written).
        name: String,
    },
    /// The encoder offset of actuator `index` (0-based; shown 1-based, as `A1`); rad.
    Offset(usize),
}

impl fmt::Display for Unknown {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Unknown::Parameter { name, .. } => f.pad(name),
            Unknown::Offset(i) => f.pad(&format!("offset A{}", i + 1)),
        }
    }
}

/// A combination of unknowns the samples cannot determine: moving along it changes no residual
/// (to the rank tolerance). A unit vector in the unknowns' own units (mm, rad), with components
/// below 1e-6 left out.
#[derive(Clone, Debug, PartialEq)]
pub struct Direction {
    /// `(unknown, component)`, largest magnitude first.
    pub components: Vec<(Unknown, f64)>,
}

impl fmt::Display for Direction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, (u, c)) in self.components.iter().enumerate() {
            let sign = match (k, *c < 0.0) {
                (0, true) => "−",
                (0, false) => "",
                (_, true) => " − ",
                (_, false) => " + ",
            };
            write!(f, "{sign}{:.3}·{u}", c.abs())?;
        }
        Ok(())
    }
}

/// The result of [`fit`]; the robot already holds the fitted parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration<const N: usize> {
    /// The fitted parameters (mm), fixed ones unchanged.
    pub parameters: DVector<f64>,
    /// The fitted encoder offsets `o` (rad); zeros when not fitted. Subtract them from nothing:
    /// the model angle is `θ(x; p) = θ_measured + o`.
    pub offsets: SVector<f64, N>,
    /// `sqrt(SSR/m)` over the `m = N·K` residuals at the start (rad).
    pub rms_before: f64,
    /// The same at the fit (rad).
    pub rms: f64,
    /// The free unknowns in order: free parameters, then offsets (when fitted). Rows and columns
    /// of `covariance` follow it.
    pub unknowns: Vec<Unknown>,
    /// `σ̂² (GᵀG)⁻¹` with `σ̂² = SSR/(m − rank)`: the estimate's covariance (mm², mm·rad, rad²),
    /// when every unknown is identifiable (`rank == unknowns.len()`) and `m > rank`.
    pub covariance: Option<DMatrix<f64>>,
    /// The numerical rank of the column-scaled residual Jacobian (tolerance 1e-10 of its largest
    /// singular value).
    pub rank: usize,
    /// The combinations of unknowns the samples do not determine; the fit leaves them at their
    /// starting values.
    pub unidentifiable: Vec<Direction>,
    /// Levenberg–Marquardt iterations taken.
    pub iterations: usize,
}

impl<const N: usize> Calibration<N> {
    /// The standard deviation of each unknown (in `unknowns` order), when the covariance exists.
    pub fn standard_deviations(&self) -> Option<Vec<f64>> {
        self.covariance.as_ref().map(|c| (0..c.nrows()).map(|i| c[(i, i)].sqrt()).collect())
    }

    /// The standard deviation of one unknown, when the covariance exists and it was fitted.
    pub fn standard_deviation(&self, unknown: &Unknown) -> Option<f64> {
        let i = self.unknowns.iter().position(|u| u == unknown)?;
        self.covariance.as_ref().map(|c| c[(i, i)].sqrt())
    }
}

/// Why a calibration could not run or did not converge. Chains and samples are numbered from 0
/// in the fields and shown from 1 (`A1`, sample 1) in the messages.
#[derive(Clone, Debug, PartialEq)]
pub enum CalibrationError {
    /// Fewer residuals (`N` per sample) than free unknowns.
    TooFewSamples {
        /// `N · samples`.
        residuals: usize,
        /// Free parameters plus fitted offsets.
        unknowns: usize,
    },
    /// A sample holds a NaN or an infinity.
    NonFinite {
        /// The sample's index.
        sample: usize,
    },
    /// At the starting parameters a chain cannot reach a sample's pose (or is singular there).
    Unreachable {
        /// The sample's index.
        sample: usize,
        /// The chain's index.
        chain: usize,
    },
    /// A fixed index is not a parameter.
    InvalidFixed {
        /// The index given.
        index: usize,
        /// How many parameters the robot has.
        parameters: usize,
    },
    /// The residual Jacobian became non-finite (a sample at a singular pose of the geometry
    /// reached) or could not be decomposed.
    Degenerate {
        /// The iteration it happened at.
        iterations: usize,
    },
    /// The iteration cap was reached before the step fell below 1e-12 relative.
    NoConvergence {
        /// Iterations taken.
        iterations: usize,
        /// The rms residual reached (rad).
        rms: f64,
    },
}

impl fmt::Display for CalibrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CalibrationError::TooFewSamples { residuals, unknowns } => write!(
                f,
                "too few samples: {residuals} residuals for {unknowns} unknowns (each sample \
                 gives one per actuator)"
            ),
            CalibrationError::NonFinite { sample } => {
                write!(f, "sample {} holds a non-finite value", sample + 1)
            }
            CalibrationError::Unreachable { sample, chain } => write!(
                f,
                "chain A{} cannot reach the pose of sample {} with the starting geometry",
                chain + 1,
                sample + 1
            ),
            CalibrationError::InvalidFixed { index, parameters } => write!(
                f,
                "fixed parameter index {index} is out of range: the robot has {parameters} parameters"
            ),
            CalibrationError::Degenerate { iterations } => write!(
                f,
                "at iteration {iterations} a sample sits at a singular pose of the geometry reached \
                 (its parameter Jacobian is not finite)"
            ),
            CalibrationError::NoConvergence { iterations, rms } => write!(
                f,
                "no convergence after {iterations} iterations (rms residual {rms:e} rad)"
            ),
        }
    }
}

impl std::error::Error for CalibrationError {}
