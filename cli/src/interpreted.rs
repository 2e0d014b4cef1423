//! A robot read from a TOML description at run time, evaluated by running the tapes of
//! [`Interpreted`] in any scalar `T`: it implements [`ParallelRobot`], so every command generic
//! over the trait runs on it unchanged. [`with_robot!`](crate::with_robot) picks the `(N, M)` the
//! description declares.

use std::marker::PhantomData;
use std::path::Path;

use anyhow::{bail, Result};
use kinegen::nalgebra::{convert, SMatrix, SVector, Vector2};
use kinegen::{ChainGeometry, Elbow, ParallelRobot, Real};
use kinegen_codegen::build::{Arithmetic, Interpreted, Tape};

/// The most scratch slots a tape may need: evaluation keeps them on the stack (in the smallest
/// of 64, 256, 1024 or 4096 that fits, so a small tape does not clear a large buffer), and a
/// robot with a larger tape is refused rather than allocating per call. The largest robot the CLI
/// takes, six chains on a platform with masses, needs 584 (its `inverse_dynamics`).
const MAX_SLOTS: usize = 4096;
/// The most outputs of one method: `jacobian_and_hessian` with `N = 6`, `M = 3` has
/// `N·M + M·N·M = 72`.
const MAX_OUTPUTS: usize = 72;
/// The most inputs of one method: `x`, `tau` and `k` with `N = 6`, `M = 3`.
const MAX_INPUTS: usize = 15;

/// The chain counts the CLI evaluates at run time (each `(N, M)` is compiled in).
pub const CHAINS: std::ops::RangeInclusive<usize> = 2..=6;

/// [`Arithmetic`] in the runtime's scalar `T`.
struct RealOps<T>(PhantomData<T>);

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

/// The tapes of the trait's methods, looked up once.
#[derive(Clone, Debug)]
struct Tapes {
    inverse_kinematics: Tape,
    attachment_points: Tape,
    passive_joints: Tape,
    distal_directions: Tape,
    moment_arms: Tape,
    deviation_angles: Tape,
    link_angles: Tape,
    jacobian: Tape,
    hessian: Tape,
    jacobian_and_hessian: Tape,
    distal_lines: Tape,
    line_forces: Tape,
    stiffness: Tape,
    screw_stiffness: Tape,
    forward_step: Tape,
    mass_matrix: Tape,
    inverse_dynamics: Tape,
    kinetic_energy: Tape,
    potential_energy: Tape,
}

/// A robot from a TOML description with `N` chains and task dimension `M`.
#[derive(Clone, Debug)]
pub struct RuntimeRobot<const N: usize, const M: usize> {
    chains: [ChainGeometry; N],
    ratings: Option<SVector<f64, N>>,
    tapes: Tapes,
}

impl<const N: usize, const M: usize> RuntimeRobot<N, M> {
    /// Wraps `robot`, which must have `N` chains and task dimension `M`.
    ///
    /// # Errors
    /// When the sizes differ (a dispatch mistake), or a tape does not fit the buffers.
    pub fn new(robot: &Interpreted) -> Result<Self> {
        if robot.chain_count() != N || robot.task_dimension() != M {
            bail!(
                "{} has {} chains and {} task coordinates, not {N} and {M}",
                robot.name(),
                robot.chain_count(),
                robot.task_dimension()
            );
        }
        let tape = |name: &str| -> Result<Tape> {
            match robot.tape(name) {
                Some(t)
                    if t.outputs() <= MAX_OUTPUTS
                        && t.inputs() <= MAX_INPUTS
                        && t.slots() <= MAX_SLOTS =>
                {
                    Ok(t.clone())
                }
                Some(_) => bail!("`{name}` of {} has more values than the CLI holds", robot.name()),
                None => bail!("the generator has no method `{name}`"),
            }
        };
        let tapes = Tapes {
            inverse_kinematics: tape("inverse_kinematics")?,
            attachment_points: tape("attachment_points")?,
            passive_joints: tape("passive_joints")?,
            distal_directions: tape("distal_directions")?,
            moment_arms: tape("moment_arms")?,
            deviation_angles: tape("deviation_angles")?,
            link_angles: tape("link_angles")?,
            jacobian: tape("jacobian")?,
            hessian: tape("hessian")?,
            jacobian_and_hessian: tape("jacobian_and_hessian")?,
            distal_lines: tape("distal_lines")?,
            line_forces: tape("line_forces")?,
            stiffness: tape("stiffness")?,
            screw_stiffness: tape("screw_stiffness")?,
            forward_step: tape("forward_step")?,
            mass_matrix: tape("mass_matrix")?,
            inverse_dynamics: tape("inverse_dynamics")?,
            kinetic_energy: tape("kinetic_energy")?,
            potential_energy: tape("potential_energy")?,
        };
        let chains = std::array::from_fn(|i| {
            let c = &robot.chains()[i];
            ChainGeometry {
                base: c.base,
                proximal: c.proximal,
                distal: c.distal,
                elbow: if c.elbow_left { Elbow::Left } else { Elbow::Right },
                platform: c.platform,
            }
        });
        let ratings = robot
            .chains()
            .iter()
            .map(|c| c.rating)
            .collect::<Option<Vec<f64>>>()
            .map(|r| SVector::<f64, N>::from_column_slice(&r));
        Ok(RuntimeRobot { chains, ratings, tapes })
    }
}

/// Loads the description at `path` for [`with_robot!`](crate::with_robot).
///
/// # Errors
/// The description's own errors (each with line and column), a value read from `self`, or a
/// chain count the CLI does not evaluate.
pub fn load(path: &Path) -> Result<Interpreted> {
    let robot = Interpreted::load(path)?;
    if !CHAINS.contains(&robot.chain_count()) {
        bail!(
            "{}: {} has {} chains; the command evaluates robots of {} to {} chains",
            path.display(),
            robot.name(),
            robot.chain_count(),
            CHAINS.start(),
            CHAINS.end()
        );
    }
    Ok(robot)
}

/// Runs `$body` with `$r` bound to a `&RuntimeRobot<N, M>` of the sizes `$robot` (an
/// [`Interpreted`] from [`load`]) declares.
#[macro_export]
macro_rules! with_robot {
    ($robot:expr, |$r:ident| $body:expr) => {{
        let robot: &kinegen_codegen::build::Interpreted = $robot;
        $crate::with_robot!(@sizes robot, $r, $body,
            (2, 2) (3, 2) (4, 2) (5, 2) (6, 2) (3, 3) (4, 3) (5, 3) (6, 3))
    }};
    (@sizes $robot:ident, $r:ident, $body:expr, $(($n:literal, $m:literal))*) => {
        match ($robot.chain_count(), $robot.task_dimension()) {
            $(($n, $m) => {
                let $r = &$crate::interpreted::RuntimeRobot::<$n, $m>::new($robot)?;
                $body
            })*
            (n, m) => anyhow::bail!(
                "{}: {n} chains for {m} task coordinates cannot be evaluated (2 to 6 chains, and \
                 at least 3 for a pose robot)",
                $robot.name()
            ),
        }
    };
}

/// Runs `tape` with `S` scratch slots on the stack.
fn run_in<T: Real, const S: usize>(tape: &Tape, inputs: &[T], out: &mut [T]) {
    let mut scratch = [convert::<f64, T>(0.0); S];
    tape.eval::<RealOps<T>>(inputs, &mut scratch, out);
}

/// Runs `tape` on `inputs` and returns its outputs (the first `tape.outputs()` entries).
fn run<T: Real>(tape: &Tape, inputs: &[T]) -> [T; MAX_OUTPUTS] {
    let mut out = [convert(0.0); MAX_OUTPUTS];
    let o = &mut out[..tape.outputs()];
    match tape.slots() {
        0..=64 => run_in::<T, 64>(tape, inputs, o),
        65..=256 => run_in::<T, 256>(tape, inputs, o),
        257..=1024 => run_in::<T, 1024>(tape, inputs, o),
        // `RuntimeRobot::new` refused anything larger.
        _ => run_in::<T, MAX_SLOTS>(tape, inputs, o),
    }
    out
}

/// The concatenation of `parts` on the stack.
fn args<T: Real>(parts: &[&[T]]) -> ([T; MAX_INPUTS], usize) {
    let mut buf = [convert(0.0); MAX_INPUTS];
    let mut n = 0;
    for p in parts {
        buf[n..n + p.len()].copy_from_slice(p);
        n += p.len();
    }
    (buf, n)
}

fn call<T: Real>(tape: &Tape, parts: &[&[T]]) -> [T; MAX_OUTPUTS] {
    let (buf, n) = args(parts);
    run(tape, &buf[..n])
}

fn points<T: Real, const N: usize, const D: usize>(out: &[T]) -> [SVector<T, D>; N] {
    std::array::from_fn(|i| SVector::from_fn(|k, _| out[i * D + k]))
}

/// A `R×C` matrix from row-major values.
fn matrix<T: Real, const R: usize, const C: usize>(out: &[T]) -> SMatrix<T, R, C> {
    SMatrix::from_fn(|r, c| out[r * C + c])
}

fn slices<T: Real, const N: usize, const M: usize>(out: &[T]) -> [SMatrix<T, N, M>; M] {
    std::array::from_fn(|s| matrix(&out[s * N * M..]))
}

impl<const N: usize, const M: usize> ParallelRobot<N, M> for RuntimeRobot<N, M> {
    fn chains(&self) -> [ChainGeometry; N] {
        self.chains
    }

    fn ratings(&self) -> Option<SVector<f64, N>> {
        self.ratings
    }

    fn inverse_kinematics<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N> {
        SVector::from_column_slice(&call(&self.tapes.inverse_kinematics, &[x.as_slice()])[..N])
    }

    fn attachment_points<T: Real>(&self, x: &SVector<T, M>) -> [SVector<T, 2>; N] {
        points(&call(&self.tapes.attachment_points, &[x.as_slice()]))
    }

    fn passive_joints<T: Real>(&self, x: &SVector<T, M>) -> [SVector<T, 2>; N] {
        points(&call(&self.tapes.passive_joints, &[x.as_slice()]))
    }

    fn distal_directions<T: Real>(&self, x: &SVector<T, M>) -> [Vector2<T>; N] {
        points(&call(&self.tapes.distal_directions, &[x.as_slice()]))
    }

    fn moment_arms<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N> {
        SVector::from_column_slice(&call(&self.tapes.moment_arms, &[x.as_slice()])[..N])
    }

    fn deviation_angles<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N> {
        SVector::from_column_slice(&call(&self.tapes.deviation_angles, &[x.as_slice()])[..N])
    }

    fn link_angles<T: Real>(&self, x: &SVector<T, M>) -> SVector<T, N> {
        SVector::from_column_slice(&call(&self.tapes.link_angles, &[x.as_slice()])[..N])
    }

    fn jacobian<T: Real>(&self, x: &SVector<T, M>) -> SMatrix<T, N, M> {
        matrix(&call(&self.tapes.jacobian, &[x.as_slice()]))
    }

    fn hessian<T: Real>(&self, x: &SVector<T, M>) -> [SMatrix<T, N, M>; M] {
        slices(&call(&self.tapes.hessian, &[x.as_slice()]))
    }

    fn jacobian_and_hessian<T: Real>(
        &self,
        x: &SVector<T, M>,
    ) -> (SMatrix<T, N, M>, [SMatrix<T, N, M>; M]) {
        let out = call(&self.tapes.jacobian_and_hessian, &[x.as_slice()]);
        (matrix(&out), slices(&out[N * M..]))
    }

    fn distal_lines<T: Real>(&self, x: &SVector<T, M>) -> [SVector<T, 3>; N] {
        points(&call(&self.tapes.distal_lines, &[x.as_slice()]))
    }

    fn line_forces<T: Real>(&self, x: &SVector<T, M>, tau: &SVector<T, N>) -> SVector<T, N> {
        let out = call(&self.tapes.line_forces, &[x.as_slice(), tau.as_slice()]);
        SVector::from_column_slice(&out[..N])
    }

    fn stiffness<T: Real>(
        &self,
        x: &SVector<T, M>,
        tau: &SVector<T, N>,
        k: &SVector<T, N>,
    ) -> SMatrix<T, M, M> {
        matrix(&call(&self.tapes.stiffness, &[x.as_slice(), tau.as_slice(), k.as_slice()]))
    }

    fn screw_stiffness<T: Real>(
        &self,
        x: &SVector<T, M>,
        tau: &SVector<T, N>,
        k: &SVector<T, N>,
    ) -> SMatrix<T, M, M> {
        matrix(&call(&self.tapes.screw_stiffness, &[x.as_slice(), tau.as_slice(), k.as_slice()]))
    }

    fn forward_step<T: Real>(&self, theta: &SVector<T, N>, x: &SVector<T, M>) -> SVector<T, M> {
        let out = call(&self.tapes.forward_step, &[theta.as_slice(), x.as_slice()]);
        SVector::from_column_slice(&out[..M])
    }

    fn mass_matrix<T: Real>(&self, x: &SVector<T, M>) -> SMatrix<T, M, M> {
        matrix(&call(&self.tapes.mass_matrix, &[x.as_slice()]))
    }

    fn inverse_dynamics<T: Real>(
        &self,
        x: &SVector<T, M>,
        xd: &SVector<T, M>,
        xdd: &SVector<T, M>,
    ) -> SVector<T, M> {
        let out =
            call(&self.tapes.inverse_dynamics, &[x.as_slice(), xd.as_slice(), xdd.as_slice()]);
        SVector::from_column_slice(&out[..M])
    }

    fn kinetic_energy<T: Real>(&self, x: &SVector<T, M>, xd: &SVector<T, M>) -> T {
        call(&self.tapes.kinetic_energy, &[x.as_slice(), xd.as_slice()])[0]
    }

    fn potential_energy<T: Real>(&self, x: &SVector<T, M>) -> T {
        call(&self.tapes.potential_energy, &[x.as_slice()])[0]
    }
}

#[cfg(test)]
#[path = "interpreted_tests.rs"]
mod tests;
