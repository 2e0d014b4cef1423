//! A robot description read at run time ([`Description`]), and the same robot with its sizes as
//! constants ([`RuntimeRobot`]), which implements [`ParallelRobot`] by running the tapes in any
//! scalar `T`, so everything generic over the trait runs on it unchanged.

use std::path::Path;

use kinegen::nalgebra::{convert, SVector};
use kinegen::{ChainGeometry, Elbow, ParallelRobot, Real};
use kinegen_codegen::internals::front::toml::parse_robot as parse_description;
use kinegen_codegen::internals::generate::{functions, METHODS};
use kinegen_codegen::internals::model::{Elbow as ModelElbow, ValidRobot, Value};

use crate::tape::{RealOps, Tape};
use crate::Error;

/// The chain counts a run-time robot may have, for either task: one range for every tool built
/// on this crate (each `(N, M)` in it is compiled in, see [`with_robot!`](crate::with_robot)).
/// A pose robot needs at least three chains.
pub const CHAINS: std::ops::RangeInclusive<usize> = 2..=8;

/// The most scratch slots a tape may need: evaluation keeps them on the stack (in the smallest
/// of 64, 256, 1024 or 4096 that fits, so a small tape does not clear a large buffer), and a
/// robot with a larger tape is refused rather than allocating per call. Eight chains on a
/// platform with masses need about 900 (their `inverse_dynamics`).
pub const MAX_SLOTS: usize = 4096;
/// The most outputs of one method: `jacobian_and_hessian` with `N = 8`, `M = 3` has
/// `N·M + M·N·M = 96`.
const MAX_OUTPUTS: usize = 96;
/// The most inputs of one method: `x`, `tau` and `k` with `N = 8`, `M = 3`.
const MAX_INPUTS: usize = 19;

/// A robot description loaded at run time: its declared geometry and ratings, and one [`Tape`]
/// per generated method, of any size. [`RuntimeRobot`] (through [`with_robot!`](crate::with_robot)
/// or [`Description::robot`]) evaluates it.
#[derive(Clone, Debug)]
pub struct Description {
    name: String,
    task_dimension: usize,
    chains: Vec<ChainGeometry>,
    ratings: Option<Vec<f64>>,
    /// One per entry of the generator's method table, in its order.
    tapes: Vec<Tape>,
}

impl Description {
    /// Reads and compiles the TOML description at `path` (the format of `build.rs` robots; see
    /// `kinegen_codegen::build`).
    ///
    /// # Errors
    /// [`Error::Description`] for a file that cannot be read or a description with mistakes
    /// (each with its line and column), [`Error::RuntimeValue`] for a value read from `self`,
    /// [`Error::Unsupported`] for a chain count outside [`CHAINS`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let source = std::fs::read_to_string(path).map_err(|source| {
            Error::Description(kinegen_codegen::Error::Io { path: path.to_path_buf(), source })
        })?;
        Self::from_toml(&source, path)
    }

    /// [`load`](Self::load) for a description held in memory; `origin` names it in messages
    /// (a path, or `<string>`).
    ///
    /// # Errors
    /// As [`load`](Self::load).
    pub fn from_toml(source: &str, origin: impl AsRef<Path>) -> Result<Self, Error> {
        let origin = origin.as_ref();
        let robot = parse_description(source, origin)?;
        Self::from_valid(&robot, origin)
    }

    fn from_valid(robot: &ValidRobot, origin: &Path) -> Result<Self, Error> {
        let literal = |v: &Value| match v {
            Value::Literal(c) => Ok(*c),
            Value::Runtime(e) => Err(Error::RuntimeValue {
                origin: origin.to_path_buf(),
                expression: e.text().to_string(),
            }),
        };
        // The bodies may read any value, geometry or not: every one must be a number.
        for c in &robot.chains {
            for v in c.values() {
                literal(v)?;
            }
        }
        for v in robot.bodies.values() {
            literal(v)?;
        }
        let name = robot.name.to_string();
        let task_dimension = robot.task.dimension();
        let count = robot.chains.len();
        // The front end already asks three chains of a pose robot.
        if !CHAINS.contains(&count) {
            return Err(Error::Unsupported { name, chains: count, dimension: task_dimension });
        }
        let mut chains = Vec::with_capacity(count);
        let mut ratings = Vec::with_capacity(count);
        for c in &robot.chains {
            chains.push(ChainGeometry {
                base: [literal(&c.base[0])?, literal(&c.base[1])?],
                proximal: literal(&c.proximal)?,
                distal: literal(&c.distal)?,
                elbow: match c.elbow {
                    ModelElbow::Left => Elbow::Left,
                    ModelElbow::Right => Elbow::Right,
                },
                platform: match &c.platform {
                    Some([x, y]) => Some([literal(x)?, literal(y)?]),
                    None => None,
                },
            });
            ratings.push(c.rating.as_ref().map(literal).transpose()?);
        }
        // The front end accepts ratings on every chain or on none.
        let ratings = ratings.into_iter().collect::<Option<Vec<f64>>>();
        let tapes: Vec<Tape> =
            functions(robot).iter().map(|f| Tape::compile(&f.program, &f.inputs)).collect();
        for (tape, method) in tapes.iter().zip(METHODS) {
            if tape.slots() > MAX_SLOTS
                || tape.outputs() > MAX_OUTPUTS
                || tape.inputs() > MAX_INPUTS
            {
                return Err(Error::TooLarge { name, method: method.name });
            }
        }
        Ok(Description { name, task_dimension, chains, ratings, tapes })
    }

    /// The type name the description declares.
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

    /// The declared geometry of every chain (mm).
    pub fn chains(&self) -> &[ChainGeometry] {
        &self.chains
    }

    /// `τmax` of every actuator (N·mm), when the description declares ratings.
    pub fn ratings(&self) -> Option<&[f64]> {
        self.ratings.as_deref()
    }

    /// The tape of the generated method `name` (as in `ParallelRobot`), if there is one.
    pub fn tape(&self, name: &str) -> Option<&Tape> {
        METHODS.iter().position(|m| m.name == name).map(|i| &self.tapes[i])
    }

    /// The most scratch slots any of its tapes needs.
    pub fn max_slots(&self) -> usize {
        self.tapes.iter().map(Tape::slots).max().unwrap_or(0)
    }

    /// The robot with its sizes as constants.
    ///
    /// # Errors
    /// [`Error::Size`] when the description does not have `N` chains and task dimension `M`.
    pub fn robot<const N: usize, const M: usize>(&self) -> Result<RuntimeRobot<N, M>, Error> {
        if self.chain_count() != N || self.task_dimension != M {
            return Err(Error::Size {
                name: self.name.clone(),
                chains: self.chain_count(),
                dimension: self.task_dimension,
                want_chains: N,
                want_dimension: M,
            });
        }
        Ok(RuntimeRobot {
            chains: std::array::from_fn(|i| self.chains[i]),
            ratings: self.ratings.as_deref().map(SVector::from_column_slice),
            tapes: self.tapes.clone(),
        })
    }
}

/// Runs `$body` with the constants `$n` and `$m` set to the chain count and task dimension
/// `($chains, $dimension)`, for every size of [`CHAINS`] (and at least three chains for a pose
/// robot): the one list of sizes every tool compiles in. For another size, the enclosing function
/// returns [`Error::Unsupported`] naming `$name`, converted by `From` (so it may return
/// `anyhow::Result`).
///
/// ```
/// use kinegen_interp::with_sizes;
///
/// fn cells(name: &str, chains: usize, dimension: usize) -> Result<usize, kinegen_interp::Error> {
///     with_sizes!(name, (chains, dimension), |N, M| {
///         // `N` and `M` are constants here: usable as const generic arguments.
///         let j = kinegen::nalgebra::SMatrix::<f64, N, M>::zeros();
///         Ok(j.len())
///     })
/// }
/// assert_eq!(cells("robot", 4, 3).unwrap(), 12);
/// assert!(cells("robot", 2, 3).is_err()); // a pose robot needs three chains
/// ```
#[macro_export]
macro_rules! with_sizes {
    ($name:expr, ($chains:expr, $dimension:expr), |$n:ident, $m:ident| $body:expr) => {
        // `tests::with_robot_covers_every_supported_size` checks the list against `CHAINS`.
        $crate::with_sizes!(@sizes $name, ($chains, $dimension), $n, $m, $body,
            (2, 2) (3, 2) (4, 2) (5, 2) (6, 2) (7, 2) (8, 2)
            (3, 3) (4, 3) (5, 3) (6, 3) (7, 3) (8, 3))
    };
    (@sizes $name:expr, ($chains:expr, $dimension:expr), $n:ident, $m:ident, $body:expr,
     $(($nn:literal, $mm:literal))*) => {
        match ($chains, $dimension) {
            $(($nn, $mm) => {
                const $n: usize = $nn;
                const $m: usize = $mm;
                $body
            })*
            (chains, dimension) => {
                return ::core::result::Result::Err(::core::convert::From::from(
                    $crate::Error::Unsupported {
                        name: ::std::string::ToString::to_string(&$name),
                        chains,
                        dimension,
                    },
                ))
            }
        }
    };
}

/// Runs `$body` with `$r` bound to a `&RuntimeRobot<N, M>` of the sizes the
/// [`Description`] `$robot` declares ([`with_sizes!`](crate::with_sizes)). The enclosing
/// function returns `Result<_, E>` with `E: From<kinegen_interp::Error>` (as `anyhow::Error`
/// is).
///
/// ```
/// use kinegen::ParallelRobot;
/// use kinegen_interp::{with_robot, Description};
///
/// fn first_angle(d: &Description) -> Result<f64, kinegen_interp::Error> {
///     with_robot!(d, |r| {
///         // `r` is a `&RuntimeRobot<N, M>`: every method of the trait, with constant sizes.
///         let x = kinegen::nalgebra::SVector::from_element(10.0);
///         Ok(r.inverse_kinematics(&x)[0])
///     })
/// }
/// # let d = Description::from_toml(include_str!("../../examples/robots/four_chain.toml"), "four_chain.toml")?;
/// # assert!(first_angle(&d)?.is_finite());
/// # Ok::<(), kinegen_interp::Error>(())
/// ```
#[macro_export]
macro_rules! with_robot {
    ($robot:expr, |$r:ident| $body:expr) => {{
        let robot: &$crate::Description = $robot;
        $crate::with_sizes!(
            robot.name(),
            (robot.chain_count(), robot.task_dimension()),
            |__KINEGEN_N, __KINEGEN_M| {
                let $r = &robot.robot::<__KINEGEN_N, __KINEGEN_M>()?;
                $body
            }
        )
    }};
}

/// A robot from a TOML description with `N` chains and task dimension `M`, evaluated by running
/// the generator's programs as tapes: the same values as the generated code of the same
/// description, in any scalar `T` (`f64`, `f32`, SIMD lanes).
#[derive(Clone, Debug)]
pub struct RuntimeRobot<const N: usize, const M: usize> {
    chains: [ChainGeometry; N],
    ratings: Option<SVector<f64, N>>,
    /// One per entry of the generator's method table, in its order.
    tapes: Vec<Tape>,
}

impl<const N: usize, const M: usize> RuntimeRobot<N, M> {
    /// Loads the description at `path`, which must have `N` chains and task dimension `M`.
    ///
    /// # Errors
    /// As [`Description::load`] and [`Description::robot`].
    pub fn load(path: impl AsRef<Path>) -> Result<Self, Error> {
        Description::load(path)?.robot()
    }

    /// Runs the tape of method `method` (its index in the method table) on the concatenation of
    /// `parts`; the outputs are the first `tape.outputs()` entries.
    fn run<T: Real>(&self, method: usize, parts: &[&[T]]) -> [T; MAX_OUTPUTS] {
        let tape = &self.tapes[method];
        let mut inputs = [convert::<f64, T>(0.0); MAX_INPUTS];
        let mut n = 0;
        for p in parts {
            inputs[n..n + p.len()].copy_from_slice(p);
            n += p.len();
        }
        let mut out = [convert(0.0); MAX_OUTPUTS];
        let o = &mut out[..tape.outputs()];
        match tape.slots() {
            0..=64 => run_in::<T, 64>(tape, &inputs[..n], o),
            65..=256 => run_in::<T, 256>(tape, &inputs[..n], o),
            257..=1024 => run_in::<T, 1024>(tape, &inputs[..n], o),
            // `Description::from_valid` refused anything larger.
            _ => run_in::<T, MAX_SLOTS>(tape, &inputs[..n], o),
        }
        out
    }
}

/// Runs `tape` with `S` scratch slots on the stack.
fn run_in<T: Real, const S: usize>(tape: &Tape, inputs: &[T], out: &mut [T]) {
    let mut scratch = [convert::<f64, T>(0.0); S];
    tape.eval::<RealOps<T>>(inputs, &mut scratch, out);
}

/// One method's body: the tape of the method named `$name` (found in the method table at
/// compile time) on the arguments in order, its outputs decoded into the return shape.
macro_rules! tape {
    ($self:ident, $name:ident, $shape:ident, $($arg:ident),+) => {{
        const METHOD: usize = $crate::methods::index(stringify!($name));
        $crate::methods::decode::$shape(&$self.run(METHOD, &[$($arg.as_slice()),+]))
    }};
}

impl<const N: usize, const M: usize> ParallelRobot<N, M> for RuntimeRobot<N, M> {
    fn chains(&self) -> [ChainGeometry; N] {
        self.chains
    }

    fn ratings(&self) -> Option<SVector<f64, N>> {
        self.ratings
    }

    parallel_robot_methods!(tape);
}

#[cfg(test)]
#[path = "robot_tests.rs"]
mod tests;
