//! Every generated method's straight-line program (the very one the generated code is emitted
//! from) as a flat [`Tape`] of operations over a small, reused set of slots, run in any scalar
//! through [`Arithmetic`].

use std::collections::HashMap;
use std::marker::PhantomData;
use std::ops::{Add, Div, Mul, Neg, Sub};

use kinegen::nalgebra::convert;
use kinegen::Real;
use kinegen_codegen::internals::expr::SymId;
use kinegen_codegen::internals::lower::{Instr, Operand, Program};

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

/// [`Arithmetic`] in the runtime's scalar `T` (every `kinegen::Real`: `f64`, `f32`, SIMD lanes).
pub struct RealOps<T>(PhantomData<T>);

impl<T: Real> Arithmetic for RealOps<T> {
    type Value = T;
    fn constant(c: f64) -> T {
        convert(c)
    }
    fn sqrt(a: T) -> T {
        a.simd_sqrt()
    }
    fn atan2(y: T, x: T) -> T {
        y.simd_atan2(x)
    }
    fn sin(a: T) -> T {
        a.simd_sin()
    }
    fn cos(a: T) -> T {
        a.simd_cos()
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
    pub(crate) fn compile(program: &Program, inputs: &[SymId]) -> Tape {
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

#[cfg(test)]
mod tests {
    use std::path::Path;

    use kinegen_codegen::build::Builder;
    use kinegen_codegen::internals::generate::functions;

    use super::*;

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

    /// Every method's tape against its program's own interpreter (`Program::run`), bit for bit.
    fn check(path: &Path) {
        let robot = Builder::new().load(path).expect("a valid robot");
        let mut rng = crate::test_rng::SplitMix(7);
        for f in functions(&robot) {
            let (name, program) = (f.method.name, &f.program);
            let tape = Tape::compile(program, &f.inputs);
            let unshared = tape.inputs() + program.instrs.len();
            assert!(tape.slots() <= unshared, "{name}");
            if program.instrs.len() > 20 {
                assert!(tape.slots() < unshared / 2, "{name}: {} slots", tape.slots());
            }
            let symbols = f.inputs.iter().map(|s| s.index() + 1).max().unwrap_or(0);
            let symbols =
                symbols.max(program.symbols.iter().map(|s| s.index() + 1).max().unwrap_or(0));
            for _ in 0..20 {
                let inputs: Vec<f64> =
                    (0..tape.inputs()).map(|_| rng.uniform(-500.0, 500.0)).collect();
                // Any inputs do: the comparison is exact, NaN for NaN, reachable or not.
                let mut values = vec![0.0; symbols];
                for (s, v) in f.inputs.iter().zip(&inputs) {
                    values[s.index()] = *v;
                }
                let want = program.run(&values);
                let mut scratch = vec![f64::NAN; tape.slots()];
                let mut got = vec![0.0; tape.outputs()];
                tape.eval::<F64>(&inputs, &mut scratch, &mut got);
                for (g, w) in got.iter().zip(&want) {
                    assert!(g == w || (g.is_nan() && w.is_nan()), "{name}: {g} vs {w}");
                }
            }
        }
    }
}
