//! The tables of generated methods: one entry per method whose body is a lowered program, for
//! `ParallelRobot` ([`METHODS`]) and for `Parameterized` ([`PARAMETER_METHODS`]). The emitted
//! impls, the derive's error stub and the test against the runtime trait all read these tables,
//! so a new method is one entry here (and its declaration in the trait).

use crate::expr::ExprId;
use crate::kinematics::{ChainExprs, Kinematics};

/// The arguments after `x`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Args {
    /// `(&self, x)`.
    Pose,
    /// `(&self, x, tau)`.
    Torques,
    /// `(&self, x, tau, k)`.
    TorquesAndStiffnesses,
    /// `(&self, theta, x)`: measured actuator angles, then the pose to start from.
    AnglesThenPose,
    /// `(&self, x, xd)`: the pose and its velocity.
    PoseVelocity,
    /// `(&self, x, xd, xdd)`: the pose, its velocity and its acceleration.
    PoseVelocityAcceleration,
}

/// The length of a vector argument: the chain count `N` or the task dimension `M`.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Dim {
    /// `N`, one entry per chain.
    Chains,
    /// `M`, one entry per task coordinate.
    Task,
}

impl Args {
    /// Every argument after `&self`, in order: its name and its vector length.
    pub fn params(self) -> &'static [(&'static str, Dim)] {
        use Dim::{Chains, Task};
        match self {
            Args::Pose => &[("x", Task)],
            Args::Torques => &[("x", Task), ("tau", Chains)],
            Args::TorquesAndStiffnesses => &[("x", Task), ("tau", Chains), ("k", Chains)],
            Args::AnglesThenPose => &[("theta", Chains), ("x", Task)],
            Args::PoseVelocity => &[("x", Task), ("xd", Task)],
            Args::PoseVelocityAcceleration => &[("x", Task), ("xd", Task), ("xdd", Task)],
        }
    }
}

/// What a method returns, so the emitter can build the value from the program's outputs.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Shape {
    /// `SVector<T, N>` from one output per chain.
    Vector,
    /// `[SVector<T, 2>; N]` from two outputs per chain.
    Points,
    /// `SMatrix<T, N, M>` from `N·M` outputs, row-major.
    Matrix,
    /// `SMatrix<T, M, M>` from `M·M` outputs, row-major.
    Square,
    /// `[SVector<T, 3>; N]` from three outputs per chain.
    Lines,
    /// `[SMatrix<T, N, M>; M]`, slice-major then row-major.
    Slices,
    /// `(SMatrix<T, N, M>, [SMatrix<T, N, M>; M])`.
    MatrixAndSlices,
    /// `SVector<T, M>`, a pose or a wrench.
    Pose,
    /// `T`, one number.
    Scalar,
    /// `SMatrix<T, N, P>` from `N·P` outputs, row-major: one column per parameter.
    ByParameter,
    /// `[SMatrix<T, N, M>; P]`, one slice per parameter, then row-major.
    SlicesByParameter,
}

/// One generated method.
pub struct Method {
    /// The method name, as in the runtime trait.
    pub name: &'static str,
    /// What it computes, with units: the first line of the emitted doc comment.
    pub doc: &'static str,
    /// Its arguments after `&self`.
    pub args: Args,
    /// Its return shape.
    pub shape: Shape,
    /// The expressions it returns, in the order of [`Shape`].
    pub outputs: fn(&Kinematics) -> Vec<ExprId>,
    /// Whether `kinegen::batch` evaluates it on SIMD lanes: the body is then emitted once,
    /// generic over the runtime's `Arith`, and both the method and its `__{name}_lanes` twin of
    /// the trait call it.
    pub batch: bool,
    /// Whether its reciprocals `1/(x·√w)` are computed as `√w · 1/(x·w)`, so that each division
    /// runs beside its square root rather than after it (`share::decouple_square_roots`). It
    /// costs a product per chain, and pays only where the longest dependency chain, not the
    /// operation count, sets the time: measured for `K` (the stiffness sums every chain's terms
    /// into each entry, after every chain's division), not for `J` or `J+H`, which got slower.
    pub decouple: bool,
}

fn per_chain(k: &Kinematics, f: impl Fn(&ChainExprs) -> Vec<ExprId>) -> Vec<ExprId> {
    k.chains.iter().flat_map(f).collect()
}

fn jacobian(k: &Kinematics) -> Vec<ExprId> {
    per_chain(k, |c| c.jacobian_row.clone())
}

fn hessian(k: &Kinematics) -> Vec<ExprId> {
    (0..k.input.len()).flat_map(|s| per_chain(k, |c| c.hessian[s].clone())).collect()
}

/// Every generated method, in the order of the runtime trait.
pub const METHODS: &[Method] = &[
    Method {
        name: "inverse_kinematics",
        doc: "`θ`: the actuated joint angles (rad) that place the end-effector at `x`.",
        args: Args::Pose,
        shape: Shape::Vector,
        outputs: |k| per_chain(k, |c| vec![c.theta]),
        batch: true,
        decouple: false,
    },
    Method {
        name: "attachment_points",
        doc: "`P_i`: where each distal link ends (mm).",
        args: Args::Pose,
        shape: Shape::Points,
        outputs: |k| per_chain(k, |c| c.attachment.to_vec()),
        batch: false,
        decouple: false,
    },
    Method {
        name: "passive_joints",
        doc: "`B_i`: the passive elbow joints (mm).",
        args: Args::Pose,
        shape: Shape::Points,
        outputs: |k| per_chain(k, |c| c.passive.to_vec()),
        batch: false,
        decouple: false,
    },
    Method {
        name: "distal_directions",
        doc: "`s_i = (P_i − B_i)/b_i`: the unit distal directions.",
        args: Args::Pose,
        shape: Shape::Points,
        outputs: |k| per_chain(k, |c| c.distal_direction.to_vec()),
        batch: false,
        decouple: false,
    },
    Method {
        name: "moment_arms",
        doc: "`r_i = cross(B_i − A_i, s_i)`: the signed moment arms (mm).",
        args: Args::Pose,
        shape: Shape::Vector,
        outputs: |k| per_chain(k, |c| vec![c.moment_arm]),
        batch: true,
        decouple: false,
    },
    Method {
        name: "deviation_angles",
        doc: "`φ_i`: the signed deviation of each distal link from its proximal link (rad).",
        args: Args::Pose,
        shape: Shape::Vector,
        outputs: |k| per_chain(k, |c| vec![c.deviation]),
        batch: false,
        decouple: false,
    },
    Method {
        name: "link_angles",
        doc: "`ψ_i = π − |φ_i|`: the interior angles at the elbows (rad).",
        args: Args::Pose,
        shape: Shape::Vector,
        outputs: |k| per_chain(k, |c| vec![c.link_angle]),
        batch: false,
        decouple: false,
    },
    Method {
        name: "jacobian",
        doc: "`J`: row `i` is `∇θ_i`, so `θ̇ = J ẋ` and the load balanced is `Jᵀ τ`.",
        args: Args::Pose,
        shape: Shape::Matrix,
        outputs: jacobian,
        batch: true,
        decouple: false,
    },
    Method {
        name: "hessian",
        doc: "`H_k = ∂J/∂x_k` for each task coordinate `k`.",
        args: Args::Pose,
        shape: Shape::Slices,
        outputs: hessian,
        batch: false,
        decouple: false,
    },
    Method {
        name: "jacobian_and_hessian",
        doc: "`J` and `H` from one body that shares their common work.",
        args: Args::Pose,
        shape: Shape::MatrixAndSlices,
        outputs: |k| [jacobian(k), hessian(k)].concat(),
        batch: true,
        decouple: false,
    },
    Method {
        name: "distal_lines",
        doc: "`[s_x, s_y, cross(P_i, s_i)]`: each distal line's direction and moment about the \
              origin (mm).",
        args: Args::Pose,
        shape: Shape::Lines,
        outputs: |k| per_chain(k, |c| c.line.to_vec()),
        batch: false,
        decouple: false,
    },
    Method {
        name: "line_forces",
        doc: "`f_i = τ_i / r_i`: the force each distal line carries (N) for torques `tau` (N·mm).",
        args: Args::Torques,
        shape: Shape::Vector,
        outputs: |k| per_chain(k, |c| vec![c.line_force]),
        batch: false,
        decouple: false,
    },
    Method {
        name: "stiffness",
        doc: "`K = Jᵀ diag(k) J + Σ_i τ_i ∂(J_iᵀ)/∂x`: the exact stiffness for torques `tau` \
              (N·mm) and actuator stiffnesses `k` (N·mm/rad).",
        args: Args::TorquesAndStiffnesses,
        shape: Shape::Square,
        outputs: |k| k.stiffness.concat(),
        batch: true,
        decouple: true,
    },
    Method {
        name: "screw_stiffness",
        doc: "`Ks`: the screw-theory stiffness of the paper for torques `tau` (N·mm) and actuator \
              stiffnesses `k` (N·mm/rad).",
        args: Args::TorquesAndStiffnesses,
        shape: Shape::Square,
        outputs: |k| k.screw_stiffness.concat(),
        batch: false,
        decouple: false,
    },
    Method {
        name: "forward_step",
        doc: "One Gauss–Newton step of forward kinematics: `x + (JᵀJ)⁻¹ Jᵀ wrap(θ − θ(x))` for \
              measured angles `theta` (rad, any real value) from the pose `x`.",
        args: Args::AnglesThenPose,
        shape: Shape::Pose,
        outputs: |k| k.forward_step.clone(),
        batch: false,
        decouple: false,
    },
    Method {
        name: "mass_matrix",
        doc: "`M(x)`: the task-space mass matrix (kg, kg·mm, kg·mm²), with `T = ½ ẋᵀ M ẋ`.",
        args: Args::Pose,
        shape: Shape::Square,
        outputs: |k| k.mass_matrix.concat(),
        batch: false,
        decouple: false,
    },
    Method {
        name: "inverse_dynamics",
        doc: "`W_dyn = 1e-3 (M ẍ + c(x, ẋ) + ∂V/∂x)`: the load of motion and weight (N, N·mm) for \
              velocity `xd` and acceleration `xdd` (mm/s, mm/s²; rad/s, rad/s² for `γ`).",
        args: Args::PoseVelocityAcceleration,
        shape: Shape::Pose,
        outputs: |k| k.inverse_dynamics.clone(),
        batch: false,
        decouple: false,
    },
    Method {
        name: "kinetic_energy",
        doc: "`1e-3 · T`: the kinetic energy (N·mm) at velocity `xd`.",
        args: Args::PoseVelocity,
        shape: Shape::Scalar,
        outputs: |k| vec![k.kinetic_energy],
        batch: false,
        decouple: false,
    },
    Method {
        name: "potential_energy",
        doc: "`1e-3 · V`: the potential energy of every weight (N·mm), measured from the origin.",
        args: Args::Pose,
        shape: Shape::Scalar,
        outputs: |k| vec![k.potential_energy],
        batch: false,
        decouple: false,
    },
];

/// The generated methods of `Parameterized<N, M, P>` (docs/model.md §13), emitted beside
/// [`METHODS`] when the robot's geometric runtime values are its parameters.
pub const PARAMETER_METHODS: &[Method] = &[
    Method {
        name: "ik_parameter_jacobian",
        doc: "∂θ/∂p at fixed x (rad/mm).",
        args: Args::Pose,
        shape: Shape::ByParameter,
        outputs: |k| k.ik_parameter_jacobian.concat(),
        batch: false,
        decouple: false,
    },
    Method {
        name: "jacobian_parameter_derivative",
        doc: "∂J/∂p_j at fixed x, one slice per parameter.",
        args: Args::Pose,
        shape: Shape::SlicesByParameter,
        outputs: |k| k.jacobian_parameter_derivative.iter().flatten().flatten().copied().collect(),
        batch: false,
        decouple: false,
    },
];
