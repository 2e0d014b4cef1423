//! The robot as plain data: [`Robot`], [`Chain`], [`Task`], [`Elbow`], [`Value`]. No syn types:
//! the attribute parser (`attr`) and the TOML reader both produce this model, and the generator
//! (`generate`) consumes it. [`validate`] holds the checks that do not depend on where the model
//! came from.

mod validate;

pub use validate::{validate, Field, Problem};

/// What the end-effector is.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Task {
    /// Every chain's distal link ends at one point `C = (x, y)` (SPEC §2); mobility 2.
    Point,
    /// Every distal link ends on one moving platform with pose `X = (x, y, γ)` (SPEC §9).
    Pose,
}

impl Task {
    /// The task-space dimension `M` of `ParallelRobot<N, M>`.
    pub fn dimension(self) -> usize {
        match self {
            Task::Point => 2,
            Task::Pose => 3,
        }
    }

    /// The spelling used in attributes and TOML files.
    pub fn as_str(self) -> &'static str {
        match self {
            Task::Point => "point",
            Task::Pose => "pose",
        }
    }

    /// The task spelled `name`, if there is one.
    pub fn from_name(name: &str) -> Option<Task> {
        match name {
            "point" => Some(Task::Point),
            "pose" => Some(Task::Pose),
            _ => None,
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
    /// `σ_i`: `+1` for left, `−1` for right.
    pub fn sigma(self) -> f64 {
        match self {
            Elbow::Left => 1.0,
            Elbow::Right => -1.0,
        }
    }

    /// The spelling used in attributes and TOML files.
    pub fn as_str(self) -> &'static str {
        match self {
            Elbow::Left => "left",
            Elbow::Right => "right",
        }
    }
}

/// A geometric value: folded into the generated code, or read from the robot value at run time.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A literal in mm.
    Literal(f64),
    /// A Rust expression of type `f64` on `self` (for example `self.a[0]`), as source text; read
    /// once per call of a generated function.
    Runtime(String),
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

/// One RRR chain (SPEC §2): base joint `A_i` (actuated), proximal link `a_i`, distal link `b_i`.
#[derive(Clone, Debug, PartialEq)]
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
}

/// A declared robot.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The type name the code is generated for.
    pub name: String,
    /// The task.
    pub task: Task,
    /// The chains, in declaration order (chain `i` drives actuator `i`).
    pub chains: Vec<Chain>,
    /// The path of the runtime crate in generated code, `::kinegen` unless overridden.
    pub runtime_path: String,
}

impl Robot {
    /// The default runtime path, `::kinegen`.
    pub const DEFAULT_RUNTIME_PATH: &'static str = "::kinegen";
}
