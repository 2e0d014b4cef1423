//! A TOML robot's literal geometry as parameters, evaluated without compiling the robot: the
//! actuator angles `θ(x; p)` and their parameter Jacobian `∂θ/∂p`, for calibrating a robot the
//! tool knows only from its file (docs/model.md §13). [`TomlModel`] is that model as a
//! `kinegen::calibrate::Model`, for `kinegen::calibrate::fit_model`.

use std::ops::Range;
use std::path::Path;

use kinegen::calibrate::Model;
use kinegen::nalgebra::{DMatrix, DVector, SVector};
use kinegen_codegen::internals::front::toml::{diagnostic, parse_robot};
use kinegen_codegen::internals::front::Problem;
use kinegen_codegen::internals::generate::parameter_model;
use kinegen_codegen::internals::model::{Geometric, Location, ParameterPolicy, Value};
use kinegen_codegen::Error;

use crate::tape::{Tape, F64};

/// Every geometric number of a TOML description (bases, link lengths, platform attachments) as a
/// parameter, with the compiled-to-program `θ(x; p)` and `∂θ/∂p` that depend on them.
///
/// The parameters are numbered chain by chain: base `x`, base `y`, proximal, distal, and for the
/// pose task platform `x`, `y` (so `P = 4N` or `6N`), named `chain 1 base x` and so on, in mm.
/// Evaluation runs the same straight-line programs the generator would emit, as [`Tape`]s in
/// `f64`.
#[derive(Clone, Debug)]
pub struct GeometryModel {
    name: String,
    source: String,
    chains: usize,
    dimension: usize,
    names: Vec<String>,
    nominal: Vec<f64>,
    /// Where each parameter's number is written in `source`.
    spans: Vec<Range<usize>>,
    /// The tapes of `θ` and `∂θ/∂p`, whose inputs are the task coordinates then the parameters.
    angles: Tape,
    jacobian: Tape,
}

impl GeometryModel {
    /// Reads and validates `source` (`path` is for messages) and prepares its programs.
    ///
    /// # Errors
    /// [`Error::Description`] for the mistakes the description's reader reports,
    /// and for a geometric value written as a `self.` expression: those live in a struct only
    /// compiled code has (calibrate such a robot with `kinegen::calibrate::fit`).
    pub fn from_toml(source: &str, path: &Path) -> Result<Self, Error> {
        let robot = parse_robot(source, path)?;
        // A value read from `self` has no number to start from: refuse it where it is written.
        let mut problems = Vec::new();
        for (i, chain) in robot.chains.iter().enumerate() {
            for (g, at) in Geometric::ALL.iter().zip(&chain.written_at) {
                if let (Some(Value::Runtime(_)), Some(Location::Bytes(at))) =
                    (chain.geometric(*g), at)
                {
                    problems.push(diagnostic(
                        source,
                        Problem::new(
                            at.clone(),
                            format!(
                                "{} is read from `self`, which only a compiled robot has: \
                                 calibrate it with `kinegen::calibrate::fit`, or write the \
                                 nominal number here",
                                g.name(i)
                            ),
                        ),
                    ));
                }
            }
        }
        if !problems.is_empty() {
            return Err(Error::Description { path: path.to_path_buf(), problems });
        }
        let model = parameter_model(&robot, ParameterPolicy::EveryGeometricValue);
        let (mut names, mut nominal, mut spans) = (Vec::new(), Vec::new(), Vec::new());
        for p in &model.parameters {
            // Every geometric value is a literal here (checked above), with its bytes.
            match (p.nominal(), p.location()) {
                (Some(v), Some(Location::Bytes(at))) => {
                    names.push(p.name.clone());
                    nominal.push(v);
                    spans.push(at.clone());
                }
                _ => unreachable!("a literal of a TOML description has its bytes"),
            }
        }
        Ok(GeometryModel {
            name: robot.name.to_string(),
            source: source.to_string(),
            chains: robot.chains.len(),
            dimension: robot.task.dimension(),
            names,
            nominal,
            spans,
            angles: Tape::compile(&model.angles.program, &model.angles.inputs),
            jacobian: Tape::compile(&model.angle_jacobian.program, &model.angle_jacobian.inputs),
        })
    }

    /// The type name the description declares.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// `N`, the number of chains (actuators).
    pub fn chains(&self) -> usize {
        self.chains
    }

    /// `M`: 2 for the point task, 3 for the pose task.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// The parameters' names, in order (`chain 1 base x`, …).
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The values written in the file (mm).
    pub fn nominal(&self) -> &[f64] {
        &self.nominal
    }

    /// `θ(x; p)` (rad), `N` values; NaN where a chain cannot reach `x`.
    ///
    /// # Panics
    /// If `p` does not have one value per parameter or `x` one per task coordinate.
    pub fn angles(&self, p: &[f64], x: &[f64]) -> Vec<f64> {
        self.run(&self.angles, p, x)
    }

    /// `∂θ/∂p` at `x` (rad/mm), `N × P` row-major.
    ///
    /// # Panics
    /// As [`angles`](Self::angles).
    pub fn angle_jacobian(&self, p: &[f64], x: &[f64]) -> Vec<f64> {
        self.run(&self.jacobian, p, x)
    }

    /// The description with every parameter's number replaced by `p` (shortest round-trip
    /// form), everything else (comments, layout) as written.
    ///
    /// # Panics
    /// If `p` does not have one value per parameter.
    pub fn with_values(&self, p: &[f64]) -> String {
        assert_eq!(p.len(), self.spans.len(), "one value per parameter");
        let mut order: Vec<usize> = (0..p.len()).collect();
        order.sort_by_key(|&j| std::cmp::Reverse(self.spans[j].start));
        let mut out = self.source.clone();
        for j in order {
            let text = if p[j].fract() == 0.0 && p[j].abs() < 1e15 {
                format!("{:.1}", p[j])
            } else {
                format!("{}", p[j])
            };
            out.replace_range(self.spans[j].clone(), &text);
        }
        out
    }

    fn run(&self, tape: &Tape, p: &[f64], x: &[f64]) -> Vec<f64> {
        assert_eq!(p.len(), self.nominal.len(), "one value per parameter");
        assert_eq!(x.len(), self.dimension, "one value per task coordinate");
        let inputs: Vec<f64> = x.iter().chain(p).copied().collect();
        let mut scratch = vec![0.0; tape.slots()];
        let mut out = vec![0.0; tape.outputs()];
        tape.eval::<F64>(&inputs, &mut scratch, &mut out);
        out
    }
}

/// A [`GeometryModel`] with its sizes as constants and its current parameter values: a
/// [`kinegen::calibrate::Model`] for [`fit_model`](kinegen::calibrate::fit_model).
#[derive(Clone, Debug)]
pub struct TomlModel<'a, const N: usize, const M: usize> {
    model: &'a GeometryModel,
    p: DVector<f64>,
}

impl<'a, const N: usize, const M: usize> TomlModel<'a, N, M> {
    /// `model` at its nominal values, or `None` when it does not have `N` chains and task
    /// dimension `M`.
    pub fn new(model: &'a GeometryModel) -> Option<Self> {
        (model.chains() == N && model.dimension() == M)
            .then(|| TomlModel { model, p: DVector::from_column_slice(model.nominal()) })
    }

    /// The geometry it describes.
    pub fn geometry(&self) -> &GeometryModel {
        self.model
    }
}

impl<const N: usize, const M: usize> Model<N, M> for TomlModel<'_, N, M> {
    fn names(&self) -> Vec<String> {
        self.model.names().to_vec()
    }
    fn values(&self) -> DVector<f64> {
        self.p.clone()
    }
    fn set_values(&mut self, p: &DVector<f64>) {
        self.p.copy_from(p);
    }
    fn angles(&self, x: &SVector<f64, M>) -> SVector<f64, N> {
        SVector::from_column_slice(&self.model.angles(self.p.as_slice(), x.as_slice()))
    }
    fn angle_jacobian(&self, x: &SVector<f64, M>) -> DMatrix<f64> {
        let d = self.model.angle_jacobian(self.p.as_slice(), x.as_slice());
        DMatrix::from_row_slice(N, self.p.len(), &d)
    }
}
