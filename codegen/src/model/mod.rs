//! The robot as plain data: [`Robot`], [`Chain`], [`Task`], [`Elbow`], [`Value`], and
//! [`ValidRobot`], a robot that passed the front end's checks; and what its parameters are
//! ([`ParameterPolicy`], [`Parameter`]). No syn types: both front ends (the
//! derive's attributes and the TOML description) produce this model through one validation
//! (`front`), and generation consumes only a [`ValidRobot`].

mod parameters;

use std::fmt;
use std::ops::Deref;

use proc_macro2::{Ident, TokenStream};

pub use parameters::{Geometric, Location, Origin, Parameter, ParameterPolicy};

/// What the end-effector is.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Task {
    /// Every chain's distal link ends at one point `C = (x, y)` (docs/model.md §2); mobility 2.
    Point,
    /// Every distal link ends on one moving platform with pose `X = (x, y, γ)` (docs/model.md §9).
    Pose,
}

impl Task {
    /// The spellings of the tasks, in the order of [`Task::from_index`].
    pub const NAMES: &'static [&'static str] = &["point", "pose"];

    /// The task-space dimension `M` of `ParallelRobot<N, M>`.
    pub fn dimension(self) -> usize {
        match self {
            Task::Point => 2,
            Task::Pose => 3,
        }
    }

    /// The spelling used in attributes and TOML files.
    pub fn as_str(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    /// The task at `index` of [`Task::NAMES`].
    pub fn from_index(index: usize) -> Task {
        if index == 0 {
            Task::Point
        } else {
            Task::Pose
        }
    }

    /// The fewest chains the task needs: 2 for the point task (a five-bar), 3 for the pose task.
    pub fn min_chains(self) -> usize {
        self.dimension()
    }
}

/// The elbow side of a chain: where the passive joint `B_i` lies relative to the directed line
/// `A_i → C`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Elbow {
    /// `B_i` left of `A_i → C`, `σ_i = +1`.
    Left,
    /// `B_i` right of `A_i → C`, `σ_i = −1`.
    Right,
}

impl Elbow {
    /// The spellings of the elbows, in the order of [`Elbow::from_index`].
    pub const NAMES: &'static [&'static str] = &["left", "right"];

    /// `σ_i`: `+1` for left, `−1` for right.
    pub fn sigma(self) -> f64 {
        match self {
            Elbow::Left => 1.0,
            Elbow::Right => -1.0,
        }
    }

    /// The elbow at `index` of [`Elbow::NAMES`].
    pub fn from_index(index: usize) -> Elbow {
        if index == 0 {
            Elbow::Left
        } else {
            Elbow::Right
        }
    }
}

/// A Rust expression on `self` read at run time, as the user wrote it.
///
/// The tokens keep the user's spans (for the derive), so rustc's errors about the expression (a
/// missing field, a wrong type) point at the attribute. Two expressions are one parameter when
/// their token text is equal.
#[derive(Clone)]
pub struct RuntimeExpr {
    tokens: TokenStream,
    text: String,
    /// For one coordinate of a point written whole (`base = self.b[0]`): the whole expression
    /// and the coordinate's index.
    whole: Option<(TokenStream, usize)>,
}

impl RuntimeExpr {
    /// Wraps the tokens of an expression.
    pub fn new(tokens: TokenStream) -> Self {
        let text = tokens.to_string();
        RuntimeExpr { tokens, text, whole: None }
    }

    /// Coordinate `index` of `whole`, an expression of type `[f64; 2]`: the expression
    /// `whole[index]`, remembering that it came from a point written whole.
    pub fn coordinate(whole: &TokenStream, index: usize) -> Self {
        let i = proc_macro2::Literal::usize_unsuffixed(index);
        let mut e = RuntimeExpr::new(quote::quote!(#whole[#i]));
        e.whole = Some((whole.clone(), index));
        e
    }

    /// The whole point this is a coordinate of, with the coordinate's index.
    pub fn whole(&self) -> Option<(&TokenStream, usize)> {
        self.whole.as_ref().map(|(w, i)| (w, *i))
    }

    /// The expression's tokens.
    pub fn tokens(&self) -> &TokenStream {
        &self.tokens
    }

    /// The token text, the identity of the parameter.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The expression as written without spaces (`self.a[0]`): a parameter's name.
    pub fn name(&self) -> String {
        self.text.chars().filter(|c| !c.is_whitespace()).collect()
    }

    /// Whether the expression is a place a value can be assigned to: `self`'s fields and their
    /// indexed elements (`self.a`, `self.b[0].c`, `(self.d)[1]`), not a method call or arithmetic.
    pub fn is_place(&self) -> bool {
        fn place(e: &syn::Expr) -> bool {
            match e {
                syn::Expr::Field(f) => place(&f.base) || is_self(&f.base),
                syn::Expr::Index(i) => place(&i.expr),
                syn::Expr::Paren(p) => place(&p.expr),
                _ => false,
            }
        }
        fn is_self(e: &syn::Expr) -> bool {
            matches!(e, syn::Expr::Path(p) if p.qself.is_none() && p.path.is_ident("self"))
        }
        syn::parse2::<syn::Expr>(self.tokens.clone()).is_ok_and(|e| place(&e))
    }
}

impl PartialEq for RuntimeExpr {
    fn eq(&self, other: &Self) -> bool {
        self.text == other.text
    }
}

impl fmt::Debug for RuntimeExpr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}`", self.text)
    }
}

/// A geometric value: folded into the generated code, or read from the robot value at run time.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A literal (mm for lengths and coordinates).
    Literal(f64),
    /// An expression of type `f64` on `self` (for example `self.a[0]`), read once per call of a
    /// generated function.
    Runtime(RuntimeExpr),
}

impl Value {
    /// The literal, if the value is one.
    pub fn literal(&self) -> Option<f64> {
        match self {
            Value::Literal(v) => Some(*v),
            Value::Runtime(_) => None,
        }
    }
}

/// One RRR chain (docs/model.md §2): base joint `A_i` (actuated), proximal link `a_i`, distal
/// link `b_i`.
#[derive(Clone, Debug)]
pub struct Chain {
    /// `A_i = (x, y)` in mm.
    pub base: [Value; 2],
    /// `a_i`, from `A_i` to `B_i`, in mm.
    pub proximal: Value,
    /// `b_i`, from `B_i` to `C`, in mm.
    pub distal: Value,
    /// The elbow side `σ_i`.
    pub elbow: Elbow,
    /// `c_i`, where the distal link attaches in the platform frame (mm); pose task only.
    pub platform: Option<[Value; 2]>,
    /// The chain's moving bodies, for dynamics (all massless unless declared).
    pub bodies: ChainBodies,
    /// `τmax_i`, the actuator's rating in N·mm, if declared (all chains or none).
    pub rating: Option<Value>,
    /// Where each geometric value is written, indexed in [`Geometric::ALL`] order (`None` for a
    /// value not written, such as the platform of a point robot).
    pub written_at: [Option<Location>; 6],
}

/// Chains compare by their values, not by where they are written.
impl PartialEq for Chain {
    fn eq(&self, other: &Self) -> bool {
        self.base == other.base
            && self.proximal == other.proximal
            && self.distal == other.distal
            && self.elbow == other.elbow
            && self.platform == other.platform
            && self.bodies == other.bodies
            && self.rating == other.rating
    }
}

impl Chain {
    /// The geometric value `which`, `None` for the platform of a point robot.
    pub fn geometric(&self, which: Geometric) -> Option<&Value> {
        match which {
            Geometric::BaseX => Some(&self.base[0]),
            Geometric::BaseY => Some(&self.base[1]),
            Geometric::Proximal => Some(&self.proximal),
            Geometric::Distal => Some(&self.distal),
            Geometric::PlatformX => self.platform.as_ref().map(|p| &p[0]),
            Geometric::PlatformY => self.platform.as_ref().map(|p| &p[1]),
        }
    }

    /// Every value of the chain: the geometry in declaration order (base x, base y, proximal,
    /// distal, platform x, platform y), then the bodies.
    pub fn values(&self) -> impl Iterator<Item = &Value> {
        self.base
            .iter()
            .chain([&self.proximal, &self.distal])
            .chain(self.platform.iter().flatten())
            .chain(self.bodies.values())
            .chain(self.rating.iter())
    }
}

/// The two links of a chain as bodies (docs/model.md §12): masses in kg, distances in mm,
/// inertias in kg·mm². Every value defaults to zero except the centres of mass, which default
/// to the middle of their link.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainBodies {
    /// The proximal link's mass.
    pub proximal_mass: Value,
    /// Its centre of mass, from `A_i` along the link; `None` for `a_i/2`.
    pub proximal_com: Option<Value>,
    /// Its inertia about its centre of mass.
    pub proximal_inertia: Value,
    /// Motor and gear inertia reflected to the joint, about `A_i`.
    pub rotor_inertia: Value,
    /// The distal link's mass.
    pub distal_mass: Value,
    /// Its centre of mass, from `B_i` along the link; `None` for `b_i/2`.
    pub distal_com: Option<Value>,
    /// Its inertia about its centre of mass.
    pub distal_inertia: Value,
}

impl Default for ChainBodies {
    fn default() -> Self {
        let zero = Value::Literal(0.0);
        ChainBodies {
            proximal_mass: zero.clone(),
            proximal_com: None,
            proximal_inertia: zero.clone(),
            rotor_inertia: zero.clone(),
            distal_mass: zero.clone(),
            distal_com: None,
            distal_inertia: zero,
        }
    }
}

impl ChainBodies {
    /// Every value, in key order.
    pub fn values(&self) -> impl Iterator<Item = &Value> {
        [&self.proximal_mass]
            .into_iter()
            .chain(&self.proximal_com)
            .chain([&self.proximal_inertia, &self.rotor_inertia, &self.distal_mass])
            .chain(&self.distal_com)
            .chain([&self.distal_inertia])
    }
}

/// The robot-level bodies and gravity (docs/model.md §12); units as in [`ChainBodies`], gravity
/// in mm/s².
#[derive(Clone, Debug, PartialEq)]
pub struct RobotBodies {
    /// The point task's payload at `C`.
    pub payload_mass: Value,
    /// The pose task's platform mass.
    pub platform_mass: Value,
    /// The platform's centre of mass in the platform frame.
    pub platform_com: [Value; 2],
    /// The platform's inertia about its centre of mass.
    pub platform_inertia: Value,
    /// Gravity, `[0, 0]` unless declared.
    pub gravity: [Value; 2],
}

impl Default for RobotBodies {
    fn default() -> Self {
        let zero = || Value::Literal(0.0);
        RobotBodies {
            payload_mass: zero(),
            platform_mass: zero(),
            platform_com: [zero(), zero()],
            platform_inertia: zero(),
            gravity: [zero(), zero()],
        }
    }
}

impl RobotBodies {
    /// Every value, in key order.
    pub fn values(&self) -> impl Iterator<Item = &Value> {
        self.gravity
            .iter()
            .chain([&self.payload_mass, &self.platform_mass])
            .chain(self.platform_com.iter().chain([&self.platform_inertia]))
    }
}

impl Default for Chain {
    /// The values a chain starts from before its keys are read; every required key overwrites
    /// its field, so these never reach generated code.
    fn default() -> Self {
        Chain {
            base: [Value::Literal(0.0), Value::Literal(0.0)],
            proximal: Value::Literal(1.0),
            distal: Value::Literal(1.0),
            elbow: Elbow::Left,
            platform: None,
            bodies: ChainBodies::default(),
            rating: None,
            written_at: Default::default(),
        }
    }
}

/// A declared robot.
#[derive(Clone, Debug)]
pub struct Robot {
    /// The type the code is generated for.
    pub name: Ident,
    /// The task.
    pub task: Task,
    /// The chains, in declaration order (chain `i` drives actuator `i`).
    pub chains: Vec<Chain>,
    /// The path of the runtime crate in generated code, `::kinegen` unless overridden.
    pub runtime_path: TokenStream,
    /// The payload or platform, and gravity.
    pub bodies: RobotBodies,
    /// Whether to implement `Parameterized`, and whether failing to is an error.
    pub parameterized: Parameterized,
}

/// `parameterized = "auto" | "required" | "no"`: whether the generated code implements the
/// runtime's `Parameterized` (the geometry's runtime values as parameters, docs/model.md §13).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Parameterized {
    /// When every runtime geometry value is an assignable place.
    #[default]
    Auto,
    /// Always; a runtime geometry value that is not an assignable place is an error.
    Required,
    /// Never.
    No,
}

impl Parameterized {
    /// The spellings, in variant order.
    pub const NAMES: &'static [&'static str] = &["auto", "required", "no"];

    /// The choice at `index` of [`Parameterized::NAMES`].
    pub fn from_index(index: usize) -> Self {
        match index {
            0 => Parameterized::Auto,
            1 => Parameterized::Required,
            _ => Parameterized::No,
        }
    }
}

impl Robot {
    /// The default runtime path, `::kinegen`.
    pub const DEFAULT_RUNTIME_PATH: &'static str = "::kinegen";

    /// Whether any value is read from `self` at run time (then the user declares the struct).
    pub fn has_runtime_values(&self) -> bool {
        self.chains
            .iter()
            .flat_map(Chain::values)
            .chain(self.bodies.values())
            .any(|v| matches!(v, Value::Runtime(_)))
    }
}

/// Robots compare by the text of their names and runtime paths and by their chains.
impl PartialEq for Robot {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
            && self.task == other.task
            && self.chains == other.chains
            && self.runtime_path.to_string() == other.runtime_path.to_string()
            && self.bodies == other.bodies
            && self.parameterized == other.parameterized
    }
}

/// A [`Robot`] that passed every check of the front end: the only input generation accepts.
///
/// Made only by the front end's validation, so holding one means: enough chains for the task,
/// every literal length finite and positive, every literal coordinate finite, `platform` exactly
/// where the task needs it, and no two chains whose literal bases are too far apart to meet.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidRobot(Robot);

impl ValidRobot {
    /// Wraps a robot the front end has checked.
    pub(crate) fn new_unchecked(robot: Robot) -> Self {
        ValidRobot(robot)
    }

    /// Overrides the type name (the build script's `Builder::type_name`).
    #[cfg(feature = "build")]
    pub(crate) fn rename(&mut self, name: Ident) {
        self.0.name = name;
    }

    /// Overrides the runtime path (the build script's `Builder::runtime_path`), a path already
    /// checked to be Rust.
    #[cfg(feature = "build")]
    pub(crate) fn set_runtime_path(&mut self, path: TokenStream) {
        self.0.runtime_path = path;
    }
}

impl Deref for ValidRobot {
    type Target = Robot;

    fn deref(&self) -> &Robot {
        &self.0
    }
}
