//! A robot known only at run time, evaluated without compiling it: every generated method's
//! straight-line program (the very one the generated code is emitted from) as a flat [`Tape`]
//! of operations over a small, reused set of slots.
//!
//! ```no_run
//! use kinegen_codegen::build::{Interpreted, F64};
//!
//! let robot = Interpreted::load("robot.toml")?;
//! let ik = robot.tape("inverse_kinematics").expect("every generated method has a tape");
//! let mut scratch = vec![0.0; ik.slots()];
//! let mut theta = vec![0.0; ik.outputs()];
//! ik.eval::<F64>(&[250.0, 120.0], &mut scratch, &mut theta);
//! # Ok::<(), kinegen_codegen::Error>(())
//! ```
//!
//! The runtime crate's `ParallelRobot` trait cannot be implemented here (the runtime depends on
//! this crate through its derive), so a tape evaluates over any scalar through [`Arithmetic`],
//! and the caller wraps the tapes in its own type implementing the trait.

use std::collections::HashMap;
use std::ops::{Add, Div, Mul, Neg, Sub};
use std::path::Path;

use crate::error::Error;
use crate::expr::SymId;
use crate::generate::{program, Args, METHODS};
use crate::kinematics::Kinematics;
use crate::lower::{Instr, Operand, Program};
use crate::model::{Elbow, Value};

/// The scalar operations a [`Tape`] needs, for a scalar type [`Arithmetic::Value`]. Implemented
/// by [`F64`] for `f64`; implement it on a marker type of your own for another scalar.
pub trait Arithmetic {
    /// The scalar; `+`, `-`, `*`, `/` and unary `-` are its own (IEEE for `f64`).
    type Value: Copy
        + Add<Output = Self::Value>
        + Sub<Output = Self::Value>
        + Mul<Output = Self::Value>
        + Div<Output = Self::Value>
        + Neg<Output = Self::Value>;
    /// A literal of the program.
    fn constant(c: f64) -> Self::Value;
    /// `sqrt(a)`.
    fn sqrt(a: Self::Value) -> Self::Value;
    /// `atan2(y, x)` (rad).
    fn atan2(y: Self::Value, x: Self::Value) -> Self::Value;
    /// `sin(a)`, `a` in rad.
    fn sin(a: Self::Value) -> Self::Value;
    /// `cos(a)`, `a` in rad.
    fn cos(a: Self::Value) -> Self::Value;
}

/// [`Arithmetic`] on `f64` with the standard library's functions.
#[derive(Copy, Clone, Debug)]
pub enum F64 {}

impl Arithmetic for F64 {
    type Value = f64;
    fn constant(c: f64) -> f64 {
        c
    }
    fn sqrt(a: f64) -> f64 {
        a.sqrt()
    }
    fn atan2(y: f64, x: f64) -> f64 {
        y.atan2(x)
    }
    fn sin(a: f64) -> f64 {
        a.sin()
    }
    fn cos(a: f64) -> f64 {
        a.cos()
    }
}

/// Where an operation reads a value: a slot or a literal.
#[derive(Copy, Clone, Debug, PartialEq)]
enum Src {
    Slot(u32),
    Const(f64),
}

#[derive(Copy, Clone, Debug, PartialEq)]
enum Op {
    Add(Src, Src),
    Sub(Src, Src),
    Mul(Src, Src),
    Div(Src, Src),
    Neg(Src),
    Recip(Src),
    Sqrt(Src),
    Atan2(Src, Src),
    Sin(Src),
    Cos(Src),
}

/// One generated method as a flat list of operations, each writing one slot.
///
/// The inputs occupy slots `0..inputs()`, in the method's argument order after `&self`: the pose
/// `x` (mm, and rad for `γ`), then `tau` (N·mm) and `k` (N·mm/rad), or `xd` and `xdd`; for
/// `forward_step` the measured angles `theta` (rad) come first, then `x`. A temporary's slot is
/// reused once its last reader has run, so [`slots`](Tape::slots) is the largest number of values
/// live at once, not the length of the program. The outputs come in the generated method's order
/// (vectors element by element, matrices row-major, `hessian` slice by slice).
#[derive(Clone, Debug, PartialEq)]
pub struct Tape {
    ops: Vec<(Op, u32)>,
    outputs: Vec<Src>,
    inputs: usize,
    slots: usize,
}

impl Tape {
    /// The number of input values.
    pub fn inputs(&self) -> usize {
        self.inputs
    }

    /// The number of output values.
    pub fn outputs(&self) -> usize {
        self.outputs.len()
    }

    /// The length of the scratch buffer [`eval`](Tape::eval) needs.
    pub fn slots(&self) -> usize {
        self.slots
    }

    /// The number of operations per evaluation.
    pub fn len(&self) -> usize {
        self.ops.len()
    }

    /// Whether the tape has no operation (its outputs are inputs or literals).
    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// Evaluates the tape: `inputs` in the order of [`Tape`], `scratch` at least
    /// [`slots`](Tape::slots) long (its contents are overwritten; reuse it between calls, nothing
    /// is allocated here), and the results written to `out`.
    ///
    /// # Panics
    /// When `inputs.len() != self.inputs()`, `scratch` is shorter than `self.slots()` or
    /// `out.len() != self.outputs()`: a programming error of the caller, not a data error.
    pub fn eval<A: Arithmetic>(
        &self,
        inputs: &[A::Value],
        scratch: &mut [A::Value],
        out: &mut [A::Value],
    ) {
        assert_eq!(inputs.len(), self.inputs, "wrong number of inputs");
        assert!(scratch.len() >= self.slots, "scratch buffer too short");
        assert_eq!(out.len(), self.outputs.len(), "wrong number of outputs");
        scratch[..self.inputs].copy_from_slice(inputs);
        let get = |s: Src, buf: &[A::Value]| match s {
            Src::Slot(i) => buf[i as usize],
            Src::Const(c) => A::constant(c),
        };
        for &(op, dst) in &self.ops {
            let v = match op {
                Op::Add(a, b) => get(a, scratch) + get(b, scratch),
                Op::Sub(a, b) => get(a, scratch) - get(b, scratch),
                Op::Mul(a, b) => get(a, scratch) * get(b, scratch),
                Op::Div(a, b) => get(a, scratch) / get(b, scratch),
                Op::Neg(a) => -get(a, scratch),
                Op::Recip(a) => A::constant(1.0) / get(a, scratch),
                Op::Sqrt(a) => A::sqrt(get(a, scratch)),
                Op::Atan2(y, x) => A::atan2(get(y, scratch), get(x, scratch)),
                Op::Sin(a) => A::sin(get(a, scratch)),
                Op::Cos(a) => A::cos(get(a, scratch)),
            };
            scratch[dst as usize] = v;
        }
        for (o, s) in out.iter_mut().zip(&self.outputs) {
            *o = get(*s, scratch);
        }
    }

    /// Compiles `program`, whose symbol `inputs[k]` is input `k`.
    pub(super) fn compile(program: &Program, inputs: &[SymId]) -> Tape {
        let input_slot: HashMap<SymId, u32> =
            inputs.iter().enumerate().map(|(k, s)| (*s, k as u32)).collect();
        // The last instruction reading each temporary; an output lives to the end.
        let mut last_use = vec![0usize; program.instrs.len()];
        for (i, instr) in program.instrs.iter().enumerate() {
            for o in instr.operands() {
                if let Operand::Temp(t) = o {
                    last_use[t] = i;
                }
            }
        }
        for o in &program.outputs {
            if let Operand::Temp(t) = *o {
                last_use[t] = usize::MAX;
            }
        }
        let mut slot_of = vec![0u32; program.instrs.len()];
        let mut free: Vec<u32> = Vec::new();
        let mut slots = inputs.len();
        let src = |o: Operand, slot_of: &[u32]| match o {
            Operand::Const(c) => Src::Const(c),
            Operand::Sym(s) => Src::Slot(input_slot[&s]),
            Operand::Temp(t) => Src::Slot(slot_of[t]),
        };
        let mut ops = Vec::with_capacity(program.instrs.len());
        for (i, instr) in program.instrs.iter().enumerate() {
            let s = |o: Operand| src(o, &slot_of);
            let op = match *instr {
                Instr::Add(a, b) => Op::Add(s(a), s(b)),
                Instr::Sub(a, b) => Op::Sub(s(a), s(b)),
                Instr::Mul(a, b) => Op::Mul(s(a), s(b)),
                Instr::Div(a, b) => Op::Div(s(a), s(b)),
                Instr::Neg(a) => Op::Neg(s(a)),
                Instr::Recip(a) => Op::Recip(s(a)),
                Instr::Sqrt(a) => Op::Sqrt(s(a)),
                Instr::Atan2(y, x) => Op::Atan2(s(y), s(x)),
                Instr::Sin(a) => Op::Sin(s(a)),
                Instr::Cos(a) => Op::Cos(s(a)),
            };
            // Operands are read before the result is written, so a slot whose last reader is
            // this instruction may take the result.
            for o in instr.operands() {
                if let Operand::Temp(t) = o {
                    if last_use[t] == i && !free.contains(&slot_of[t]) {
                        free.push(slot_of[t]);
                    }
                }
            }
            let dst = free.pop().unwrap_or_else(|| {
                slots += 1;
                (slots - 1) as u32
            });
            slot_of[i] = dst;
            // A result nobody reads (lowering emits none, but the slot is free either way): a
            // reader always comes after its operand, so `last_use` 0 means none.
            if last_use[i] == 0 {
                free.push(dst);
            }
            ops.push((op, dst));
        }
        let outputs = program.outputs.iter().map(|o| src(*o, &slot_of)).collect();
        Tape { ops, outputs, inputs: inputs.len(), slots }
    }
}

/// The declared geometry of one chain of an [`Interpreted`] robot.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct InterpretedChain {
    /// `A_i`, the actuated base joint (mm).
    pub base: [f64; 2],
    /// `a_i`, the proximal link length (mm).
    pub proximal: f64,
    /// `b_i`, the distal link length (mm).
    pub distal: f64,
    /// `true` for `elbow = "left"` (`σ_i = +1`), `false` for `"right"`.
    pub elbow_left: bool,
    /// `c_i`, the attachment point in the platform frame (mm), for the pose task.
    pub platform: Option<[f64; 2]>,
    /// `τmax_i`, the actuator rating (N·mm), if declared.
    pub rating: Option<f64>,
}

/// A robot description compiled to one [`Tape`] per generated method, for tools that evaluate a
/// robot they only meet at run time. The values agree with the generated code's to rounding:
/// both come from the same lowered programs.
#[derive(Clone, Debug)]
pub struct Interpreted {
    name: String,
    task_dimension: usize,
    chains: Vec<InterpretedChain>,
    tapes: Vec<(&'static str, Tape)>,
}

impl Interpreted {
    /// Reads, validates and compiles the description at `path`.
    ///
    /// # Errors
    /// As [`Builder::generate_to_string`](super::Builder::generate_to_string), and
    /// [`Error::RuntimeValue`] for a value read from `self` (a run-time robot has no `self`).
    ///
    /// # Example
    /// ```no_run
    /// use kinegen_codegen::build::{Interpreted, F64};
    ///
    /// let robot = Interpreted::load("robot.toml")?;
    /// let j = robot.tape("jacobian").expect("a generated method");
    /// let (mut scratch, mut rows) = (vec![0.0; j.slots()], vec![0.0; j.outputs()]);
    /// j.eval::<F64>(&[200.0, 115.0], &mut scratch, &mut rows); // J row-major, 1/mm
    /// # Ok::<(), kinegen_codegen::Error>(())
    /// ```
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let robot = super::Builder::new().load_valid(path)?;
        let literal = |v: &Value| match v {
            Value::Literal(c) => Ok(*c),
            Value::Runtime(e) => Err(Error::RuntimeValue {
                path: path.to_path_buf(),
                expression: e.text().to_string(),
            }),
        };
        let mut chains = Vec::with_capacity(robot.chains.len());
        for c in &robot.chains {
            // The bodies may also read `self`: every value must be a literal.
            for v in c.values() {
                literal(v)?;
            }
            chains.push(InterpretedChain {
                base: [literal(&c.base[0])?, literal(&c.base[1])?],
                proximal: literal(&c.proximal)?,
                distal: literal(&c.distal)?,
                elbow_left: c.elbow == Elbow::Left,
                platform: match &c.platform {
                    Some([x, y]) => Some([literal(x)?, literal(y)?]),
                    None => None,
                },
                rating: c.rating.as_ref().map(literal).transpose()?,
            });
        }
        for v in robot.bodies.values() {
            literal(v)?;
        }
        let k = Kinematics::build(&robot);
        let sym = |ids: &[crate::expr::ExprId], k: &Kinematics| -> Vec<SymId> {
            ids.iter().filter_map(|id| k.pool.as_symbol(*id)).collect()
        };
        let mut tapes = Vec::with_capacity(METHODS.len());
        for method in METHODS {
            let inputs = match method.args {
                Args::Pose => [&k.input[..]].concat(),
                Args::Torques => [&k.input[..], &k.torques].concat(),
                Args::TorquesAndStiffnesses => [&k.input[..], &k.torques, &k.stiffnesses].concat(),
                Args::AnglesThenPose => [&k.angles[..], &k.input].concat(),
                Args::PoseVelocity => [&k.input[..], &k.velocities].concat(),
                Args::PoseVelocityAcceleration => {
                    [&k.input[..], &k.velocities, &k.accelerations].concat()
                }
            };
            let inputs = sym(&inputs, &k);
            let program = program(&k, method);
            tapes.push((method.name, Tape::compile(&program, &inputs)));
        }
        Ok(Interpreted {
            name: robot.name.to_string(),
            task_dimension: robot.task.dimension(),
            chains,
            tapes,
        })
    }

    /// The description's `name`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// `M`: 2 for the point task, 3 for the pose task.
    pub fn task_dimension(&self) -> usize {
        self.task_dimension
    }

    /// `N`, the number of chains.
    pub fn chain_count(&self) -> usize {
        self.chains.len()
    }

    /// The chains, in actuator order.
    pub fn chains(&self) -> &[InterpretedChain] {
        &self.chains
    }

    /// The tape of the generated method `name` (as in the runtime trait, e.g. `"jacobian"`), or
    /// `None` for a name that is not a generated method.
    pub fn tape(&self, name: &str) -> Option<&Tape> {
        self.tapes.iter().find(|(n, _)| *n == name).map(|(_, t)| t)
    }

    /// The names of every generated method, in the order of the runtime trait.
    pub fn methods(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.tapes.iter().map(|(n, _)| *n)
    }

    /// The most scratch slots any of the tapes needs.
    pub fn max_slots(&self) -> usize {
        self.tapes.iter().map(|(_, t)| t.slots()).max().unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_rng::uniform;

    /// Every tape against the program it was compiled from, run by the lowering's own
    /// interpreter ([`Program::run`], one value per instruction, nothing reused): slot reuse must
    /// not change a single value.
    #[test]
    fn tapes_reproduce_their_programs_with_fewer_slots() {
        let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/toml");
        check(&fixtures.join("r1.toml"));
        check(&fixtures.join("loaded_r0.toml"));
        // Six chains on a platform with masses: the largest programs.
        let mut six = String::from("name = \"Six\"\ntask = \"pose\"\nplatform_mass = 0.2\n");
        for i in 0..6 {
            let a = std::f64::consts::TAU * f64::from(i) / 6.0;
            let (c, s) = (a.cos(), a.sin());
            let elbow = if i % 2 == 0 { "right" } else { "left" };
            six += &format!(
                "[[chain]]\nbase = [{}, {}]\nproximal = 200.0\ndistal = 200.0\n\
                 elbow = \"{elbow}\"\nplatform = [{}, {}]\nproximal_mass = 0.1\n\
                 distal_mass = 0.1\nrotor_inertia = 10.0\n",
                300.0 * c,
                300.0 * s,
                60.0 * c,
                60.0 * s
            );
        }
        let path = std::env::temp_dir().join(format!("kinegen-six-{}.toml", std::process::id()));
        std::fs::write(&path, six).expect("a temporary file");
        check(&path);
        let _ = std::fs::remove_file(&path);
    }

    fn check(path: &Path) {
        let robot = super::super::Builder::new().load_valid(path).expect("a valid robot");
        let k = Kinematics::build(&robot);
        let interpreted = Interpreted::load(path).expect("a literal robot");
        let mut state = 7;
        for method in METHODS {
            let program = program(&k, method);
            let tape = interpreted.tape(method.name).expect("a tape per method");
            let unshared = tape.inputs() + program.instrs.len();
            assert!(tape.slots() <= unshared, "{}", method.name);
            if program.instrs.len() > 20 {
                assert!(tape.slots() < unshared / 2, "{}: {} slots", method.name, tape.slots());
            }
            for _ in 0..20 {
                let inputs: Vec<f64> = (0..tape.inputs()).map(|_| uniform(&mut state)).collect();
                // Any inputs do: the comparison is exact, NaN for NaN, reachable or not.
                let mut values = vec![0.0; k.pool.symbol_count()];
                let order = match method.args {
                    Args::Pose => [&k.input[..]].concat(),
                    Args::Torques => [&k.input[..], &k.torques].concat(),
                    Args::TorquesAndStiffnesses => {
                        [&k.input[..], &k.torques, &k.stiffnesses].concat()
                    }
                    Args::AnglesThenPose => [&k.angles[..], &k.input].concat(),
                    Args::PoseVelocity => [&k.input[..], &k.velocities].concat(),
                    Args::PoseVelocityAcceleration => {
                        [&k.input[..], &k.velocities, &k.accelerations].concat()
                    }
                };
                for (id, v) in order.iter().zip(&inputs) {
                    values[k.pool.as_symbol(*id).expect("a symbol").index()] = *v;
                }
                let want = program.run(&values);
                let mut scratch = vec![f64::NAN; tape.slots()];
                let mut got = vec![0.0; tape.outputs()];
                tape.eval::<F64>(&inputs, &mut scratch, &mut got);
                for (g, w) in got.iter().zip(&want) {
                    assert!(g == w || (g.is_nan() && w.is_nan()), "{}: {g} vs {w}", method.name);
                }
            }
        }
    }
}
