//! A TOML robot's literal geometry as parameters, evaluated without compiling the robot: the
//! actuator angles `θ(x; p)` and their parameter Jacobian `∂θ/∂p`, for calibrating a robot the
//! command line knows only from its file (docs/model.md §13).

use std::ops::Range;
use std::path::Path;

use quote::quote;

use super::interpreted::{Tape, F64};
use crate::error::Error;
use crate::front::toml::{self as description, diagnostic};
use crate::front::{self, Item, RawValue};
use crate::kinematics::Kinematics;
use crate::lower::lower;
use crate::model::{RuntimeExpr, ValidRobot, Value};

/// Every geometric number of a TOML description (bases, link lengths, platform attachments) as a
/// parameter, with the compiled-to-program `θ(x; p)` and `∂θ/∂p` that depend on them.
///
/// The parameters are numbered chain by chain: base `x`, base `y`, proximal, distal, and for the
/// pose task platform `x`, `y` (so `P = 4N` or `6N`), named `chain 1 base x` and so on, in mm.
/// Evaluation runs the same straight-line programs the generator would emit, as [`Tape`]s in
/// `f64`.
#[derive(Clone, Debug)]
pub struct GeometryModel {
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
    /// [`Error::Description`] for the mistakes [`Builder::load`](super::Builder::load) reports,
    /// and for a geometric value written as a `self.` expression: those live in a struct only
    /// compiled code has (calibrate such a robot with `kinegen::calibrate::fit`).
    pub fn from_toml(source: &str, path: &Path) -> Result<Self, Error> {
        let robot = description::parse_robot(source, path)?;
        let raw = description::read(source).map_err(|p| Error::Description {
            path: path.to_path_buf(),
            problems: vec![diagnostic(source, p)],
        })?;
        let (mut names, mut nominal, mut spans) = (Vec::new(), Vec::new(), Vec::new());
        let mut problems = Vec::new();
        for (i, section) in raw.chains.iter().enumerate() {
            let find = |key: &str| section.entries.iter().find(|e| e.key == key).map(|e| &e.value);
            let chain = i + 1;
            // The numbers in parameter order, each with its name.
            let mut items: Vec<(&Item<Range<usize>>, String)> = Vec::new();
            let point = |items: &mut Vec<_>, key: &str| {
                if let Some(item) = find(key) {
                    match &item.value {
                        RawValue::List(xy) if xy.len() == 2 => {
                            items.push((&xy[0], format!("chain {chain} {key} x")));
                            items.push((&xy[1], format!("chain {chain} {key} y")));
                        }
                        _ => items.push((item, format!("chain {chain} {key}"))),
                    }
                }
            };
            point(&mut items, "base");
            for key in ["proximal", "distal"] {
                if let Some(item) = find(key) {
                    items.push((item, format!("chain {chain} {key}")));
                }
            }
            point(&mut items, "platform");
            for (item, name) in items {
                match item.value {
                    RawValue::Number(v) => {
                        names.push(name);
                        nominal.push(v);
                        spans.push(item.at.clone());
                    }
                    _ => problems.push(front::Problem::new(
                        item.at.clone(),
                        format!(
                            "{name} is read from `self`, which only a compiled robot has: \
                             calibrate it with `kinegen::calibrate::fit`, or write the nominal \
                             number here"
                        ),
                    )),
                }
            }
        }
        if !problems.is_empty() {
            return Err(Error::Description {
                path: path.to_path_buf(),
                problems: problems.into_iter().map(|p| diagnostic(source, p)).collect(),
            });
        }
        let robot = promoted(&robot);
        let k = Kinematics::build(&robot);
        let angles_out: Vec<_> = k.chains.iter().map(|c| c.theta).collect();
        let jacobian_out: Vec<_> = k.ik_parameter_jacobian.iter().flatten().copied().collect();
        let angles = lower(&k.pool, &angles_out);
        let jacobian = lower(&k.pool, &jacobian_out);
        let symbol = |id| k.pool.as_symbol(id).expect("a symbol");
        let inputs: Vec<_> = k
            .input
            .iter()
            .map(|&id| symbol(id))
            .chain(k.params[..k.geometry_params].iter().map(|(id, _)| symbol(*id)))
            .collect();
        debug_assert_eq!(inputs.len(), k.input.len() + nominal.len());
        Ok(GeometryModel {
            source: source.to_string(),
            chains: robot.chains.len(),
            dimension: robot.task.dimension(),
            names,
            nominal,
            spans,
            angles: Tape::compile(&angles, &inputs),
            jacobian: Tape::compile(&jacobian, &inputs),
        })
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

/// `robot` with every geometric literal turned into a runtime value of its own, in the order of
/// the parameter list (the kinematics numbers runtime values by first use).
fn promoted(robot: &ValidRobot) -> ValidRobot {
    let mut r = (**robot).clone();
    let mut next = 0usize;
    let mut promote = |v: &mut Value| {
        if let Value::Literal(_) = v {
            let i = proc_macro2::Literal::usize_unsuffixed(next);
            *v = Value::Runtime(RuntimeExpr::new(quote!(self.__p[#i])));
            next += 1;
        }
    };
    for c in &mut r.chains {
        c.base.iter_mut().for_each(&mut promote);
        promote(&mut c.proximal);
        promote(&mut c.distal);
        if let Some(p) = &mut c.platform {
            p.iter_mut().for_each(&mut promote);
        }
    }
    ValidRobot::new_unchecked(r)
}
