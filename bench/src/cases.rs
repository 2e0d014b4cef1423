//! What is timed: one [`Case`] per function and method, each a sweep over R0's 360 circle poses
//! ([`cases`]) or R1's 360 poses ([`r1_cases`]) with inputs and outputs behind [`black_box`], so
//! nothing is hoisted out of the loop or removed as dead code. The per-call sweeps here box each
//! result; the batch and plain-loop sweeps (`slice_cases`) write into a slice and box that.
//!
//! Forward kinematics (docs/model.md §10) is timed on the same paths: `forward_step` from the
//! previous pose of the path to the measured `θ = IK(pose)` (what a controller does once per
//! tick), and `kinegen::forward::assembly_modes` at each `θ`.
//!
//! Every sweep is its own `#[inline(never)]` function (`kinegen_bench::cases::j_generated`, …)
//! so the timing harness, the criterion benches and the callgrind loop run the same machine code,
//! and `objdump -d -C` finds each loop by name (R1's are `r1j_generated`, `r1jh_x4`, …). Functions called inside a sweep are inlined into
//! it as they would be in a user's loop.

use std::hint::black_box;

use kinegen::distribution::kernel::min_max;
use kinegen::forward::assembly_modes;
use kinegen::nalgebra::{Matrix3x2, Vector2, Vector3};
use kinegen::simba::simd::{SimdValue, WideF64x4};
use kinegen::ParallelRobot;
use serde::Serialize;

use crate::limits::LimitsInputs;
use crate::robot::{self, LoadedR0, LoadedR1, Reference, R1};
use crate::slice_cases::{
    ik_batch, ik_entries, ik_loop, j_batch, j_entries, j_loop, j_wfloop, jh_batch, jh_entries,
    jh_loop, jh_wfloop, k_batch, k_entries, k_loop, k_wfloop,
};
use crate::{diff, dual, hand, wrenfold};

/// Four poses in SIMD lanes.
pub type Lanes = WideF64x4;

/// A benchmarked function.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Function {
    /// `inverse_kinematics`: `θ`.
    Ik,
    /// `jacobian`: `J`.
    J,
    /// `jacobian_and_hessian`: `J` and `H` from one body.
    Jh,
    /// `stiffness`: `K` for fixed `τ`, `k`.
    K,
    /// `distribution::min_max` on a precomputed `J` and the circle's load.
    MinMax,
    /// `forward_step`: one Gauss–Newton step of forward kinematics from the previous pose.
    ForwardStep,
    /// `forward::assembly_modes`: every pose that closes the loops at the measured `θ`.
    Modes,
    /// `mass_matrix`: `M(x)` of the robot with masses.
    Mass,
    /// `inverse_dynamics`: `W_dyn(x, ẋ, ẍ)` of the robot with masses.
    Dynamics,
}

impl Function {
    /// Every function, in table order.
    pub const ALL: [Function; 9] = [
        Function::Ik,
        Function::J,
        Function::Jh,
        Function::K,
        Function::MinMax,
        Function::ForwardStep,
        Function::Modes,
        Function::Mass,
        Function::Dynamics,
    ];

    /// The short name (`ik`, `j`, `jh`, `k`, `minmax`, `fwd`, `modes`), as the callgrind loop
    /// takes it.
    pub fn name(self) -> &'static str {
        match self {
            Function::Ik => "ik",
            Function::J => "j",
            Function::Jh => "jh",
            Function::K => "k",
            Function::MinMax => "minmax",
            Function::ForwardStep => "fwd",
            Function::Modes => "modes",
            Function::Mass => "mass",
            Function::Dynamics => "dyn",
        }
    }

    /// What it computes, for the table.
    pub fn label(self) -> &'static str {
        match self {
            Function::Ik => "IK (θ)",
            Function::J => "J",
            Function::Jh => "J+H",
            Function::K => "K",
            Function::MinMax => "min_max",
            Function::ForwardStep => "fwd step",
            Function::Modes => "modes",
            Function::Mass => "M (masses)",
            Function::Dynamics => "W_dyn",
        }
    }

    /// The function named `name` (see [`name`](Self::name)).
    pub fn from_name(name: &str) -> Option<Function> {
        Function::ALL.into_iter().find(|f| f.name() == name)
    }
}

/// How a function is computed.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// kinegen's generated code (the runtime's code for `min_max` and `assembly_modes`) over
    /// `f64`.
    Generated,
    /// The same over `WideF64x4`, four poses per call; timed per pose.
    GeneratedX4,
    /// `kinegen::batch::Batch::new()` over the whole sweep: the generated code on four lanes in
    /// the widest path detected at run time (AVX2 on this machine, without `RUSTFLAGS`), into a
    /// preallocated slice; timed per pose.
    Batch,
    /// [`Method::Batch`] with the results stored by entry (`Batch::run` into a `ByEntry`
    /// output: entry `e` of pose `p` at `e · poses + p`), so that the lanes are stored as they
    /// are, without moving each pose's entries into its own matrices; timed per pose.
    BatchByEntry,
    /// A plain `for` loop over the poses calling the generated `f64` method and writing each
    /// result into a preallocated slice, as a user's own sweep would. Nothing stands between two
    /// calls, so the compiler may interleave them or vectorise the loop across poses (it does,
    /// two poses per SSE2 register, for `J`, `J+H` and `K`); timed per pose.
    Loop,
    /// wrenfold 0.5.3's generated Rust from docs/model.md §3's formulas as written
    /// ([`crate::wrenfold`]).
    Wrenfold,
    /// wrenfold's functions in the plain loop of [`Method::Loop`].
    WrenfoldLoop,
    /// num-dual forward-mode AD over the hand-written trig inverse kinematics.
    NumDual,
    /// Central differences over the hand-written trig inverse kinematics.
    CentralDiff,
    /// Hand-written closed form with nalgebra (the trig inverse kinematics for `ik`).
    Hand,
    /// Hand-written closed form with the algebra fused to one division per chain.
    HandFused,
}

impl Method {
    /// Every method, in column order.
    pub const ALL: [Method; 11] = [
        Method::Generated,
        Method::GeneratedX4,
        Method::Batch,
        Method::BatchByEntry,
        Method::Loop,
        Method::Wrenfold,
        Method::WrenfoldLoop,
        Method::NumDual,
        Method::CentralDiff,
        Method::Hand,
        Method::HandFused,
    ];

    /// The short name (`gen`, `x4`, `batch`, `entries`, `loop`, `wf`, `wfloop`, `dual`, `cd`, `hand`,
    /// `fused`), the callgrind loop's suffix.
    pub fn name(self) -> &'static str {
        match self {
            Method::Generated => "gen",
            Method::GeneratedX4 => "x4",
            Method::Batch => "batch",
            Method::BatchByEntry => "entries",
            Method::Loop => "loop",
            Method::Wrenfold => "wf",
            Method::WrenfoldLoop => "wfloop",
            Method::NumDual => "dual",
            Method::CentralDiff => "cd",
            Method::Hand => "hand",
            Method::HandFused => "fused",
        }
    }

    /// The column header.
    pub fn label(self) -> &'static str {
        match self {
            Method::Generated => "kinegen f64",
            Method::GeneratedX4 => "kinegen f64x4",
            Method::Batch => "kinegen batch",
            Method::BatchByEntry => "batch by entry",
            Method::Loop => "kinegen loop",
            Method::Wrenfold => "wrenfold",
            Method::WrenfoldLoop => "wrenfold loop",
            Method::NumDual => "num-dual",
            Method::CentralDiff => "central diff",
            Method::Hand => "hand nalgebra",
            Method::HandFused => "hand fused",
        }
    }

    /// The method named `name` (see [`name`](Self::name)).
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// The inputs every sweep reads: R0's circle poses (and in lanes), the generated `J` at each pose
/// for `min_max`, R1's poses (and in lanes), and the fixed load, torques and stiffnesses (R1's
/// `K` uses the same `τ` and `k` as R0's: both have three chains).
#[derive(Clone, Debug)]
pub struct Inputs {
    /// The 360 circle poses.
    pub poses: Vec<Vector2<f64>>,
    /// The same, four per element (90 elements).
    pub lanes: Vec<Vector2<Lanes>>,
    /// R1's 360 poses `(x, y, γ)` ([`robot::r1_poses`]).
    pub r1_poses: Vec<Vector3<f64>>,
    /// The same, four per element (90 elements).
    pub r1_lanes: Vec<Vector3<Lanes>>,
    /// The generated `J` at each pose.
    pub jacobians: Vec<Matrix3x2<f64>>,
    /// The same, four per element.
    pub jacobian_lanes: Vec<Matrix3x2<Lanes>>,
    /// The load `F` of `min_max` (N).
    pub load: Vector2<f64>,
    /// `F` in every lane.
    pub load_lanes: Vector2<Lanes>,
    /// `τ` of `K` (N·mm).
    pub tau: Vector3<f64>,
    /// `τ` in every lane.
    pub tau_lanes: Vector3<Lanes>,
    /// `τ` once per pose (the batch API takes torques per pose).
    pub taus: Vec<Vector3<f64>>,
    /// `k` of `K` (N·mm/rad).
    pub k: Vector3<f64>,
    /// `k` in every lane.
    pub k_lanes: Vector3<Lanes>,
    /// R0's forward-kinematics inputs per pose: `θ = IK(pose k)` and the guess, pose `k − 1`
    /// (the previous pose of the closed path).
    pub forward: Vec<(Vector3<f64>, Vector2<f64>)>,
    /// The same, four per element.
    pub forward_lanes: Vec<(Vector3<Lanes>, Vector2<Lanes>)>,
    /// R0's `θ = IK(pose)` per pose, for `assembly_modes`.
    pub thetas: Vec<Vector3<f64>>,
    /// R1's forward-kinematics inputs, as [`forward`](Self::forward).
    pub r1_forward: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// The same, four per element.
    pub r1_forward_lanes: Vec<(Vector3<Lanes>, Vector3<Lanes>)>,
    /// R1's `θ = IK(pose)` per pose.
    pub r1_thetas: Vec<Vector3<f64>>,
    /// `(x, ẋ, ẍ)` along R0's circle at one lap per second.
    pub motion: Vec<(Vector2<f64>, Vector2<f64>, Vector2<f64>)>,
    /// The same, four per element.
    pub motion_lanes: Vec<(Vector2<Lanes>, Vector2<Lanes>, Vector2<Lanes>)>,
    /// `(X, Ẋ, Ẍ)` along R1's path at one lap per second.
    pub r1_motion: Vec<(Vector3<f64>, Vector3<f64>, Vector3<f64>)>,
    /// The same, four per element.
    pub r1_motion_lanes: Vec<(Vector3<Lanes>, Vector3<Lanes>, Vector3<Lanes>)>,
    /// The robots, poses, loads and limits of the actuator-ratings benchmarks.
    pub limits: LimitsInputs,
}

impl Default for Inputs {
    fn default() -> Self {
        Inputs::new()
    }
}

impl Inputs {
    /// The circle of docs/model.md §6 with [`robot::LOAD`], [`robot::TORQUES`] and
    /// [`robot::STIFFNESSES`].
    pub fn new() -> Inputs {
        let poses = robot::circle_poses();
        let jacobians: Vec<_> = poses.iter().map(|x| Reference.jacobian(x)).collect();
        let lanes =
            poses.chunks_exact(4).map(|p| Vector2::from_fn(|r, _| pack(p, |x| x[r]))).collect();
        let jacobian_lanes = jacobians
            .chunks_exact(4)
            .map(|j| Matrix3x2::from_fn(|r, c| pack(j, |m| m[(r, c)])))
            .collect();
        let r1_poses = robot::r1_poses();
        let r1_lanes =
            r1_poses.chunks_exact(4).map(|p| Vector3::from_fn(|r, _| pack(p, |x| x[r]))).collect();
        // The harness divides every sweep's time by one evaluation count.
        assert_eq!(r1_poses.len(), poses.len());
        let (load, tau, k) = (Vector2::from(robot::LOAD), robot::torques(), robot::stiffnesses());
        let thetas: Vec<Vector3<f64>> =
            poses.iter().map(|x| Reference.inverse_kinematics(x)).collect();
        let r1_thetas: Vec<Vector3<f64>> =
            r1_poses.iter().map(|x| R1.inverse_kinematics(x)).collect();
        let n = poses.len();
        let forward: Vec<_> = (0..n).map(|k| (thetas[k], poses[(k + n - 1) % n])).collect();
        let r1_forward: Vec<_> =
            (0..n).map(|k| (r1_thetas[k], r1_poses[(k + n - 1) % n])).collect();
        let forward_lanes = forward
            .chunks_exact(4)
            .map(|f| {
                (
                    Vector3::from_fn(|r, _| pack(f, |p| p.0[r])),
                    Vector2::from_fn(|r, _| pack(f, |p| p.1[r])),
                )
            })
            .collect();
        let r1_forward_lanes = r1_forward
            .chunks_exact(4)
            .map(|f| {
                (
                    Vector3::from_fn(|r, _| pack(f, |p| p.0[r])),
                    Vector3::from_fn(|r, _| pack(f, |p| p.1[r])),
                )
            })
            .collect();
        let motion = robot::circle_motion();
        let r1_motion = robot::r1_motion();
        let motion_lanes = motion
            .chunks_exact(4)
            .map(|m| {
                (
                    Vector2::from_fn(|r, _| pack(m, |p| p.0[r])),
                    Vector2::from_fn(|r, _| pack(m, |p| p.1[r])),
                    Vector2::from_fn(|r, _| pack(m, |p| p.2[r])),
                )
            })
            .collect();
        let r1_motion_lanes = r1_motion
            .chunks_exact(4)
            .map(|m| {
                (
                    Vector3::from_fn(|r, _| pack(m, |p| p.0[r])),
                    Vector3::from_fn(|r, _| pack(m, |p| p.1[r])),
                    Vector3::from_fn(|r, _| pack(m, |p| p.2[r])),
                )
            })
            .collect();
        Inputs {
            motion,
            motion_lanes,
            r1_motion,
            r1_motion_lanes,
            poses,
            lanes,
            r1_poses,
            r1_lanes,
            jacobians,
            jacobian_lanes,
            load,
            load_lanes: load.map(Lanes::splat),
            tau,
            tau_lanes: tau.map(Lanes::splat),
            taus: vec![tau; n],
            k,
            k_lanes: k.map(Lanes::splat),
            forward,
            forward_lanes,
            thetas,
            r1_forward,
            r1_forward_lanes,
            r1_thetas,
            limits: LimitsInputs::new(),
        }
    }

    /// The number of evaluations (poses) one sweep makes, R0's or R1's (both 360).
    pub fn evaluations(&self) -> usize {
        self.poses.len()
    }
}

/// Four values, one per lane, read from four consecutive items.
pub fn pack<I>(items: &[I], f: impl Fn(&I) -> f64) -> Lanes {
    Lanes::from([f(&items[0]), f(&items[1]), f(&items[2]), f(&items[3])])
}

/// Lane `lane` of a vector or matrix of lanes.
pub fn lane<const R: usize, const C: usize>(
    m: &kinegen::nalgebra::SMatrix<Lanes, R, C>,
    lane: usize,
) -> kinegen::nalgebra::SMatrix<f64, R, C> {
    m.map(|v| v.extract(lane))
}

/// One benchmarked pair of function and method: a sweep over all poses.
#[derive(Copy, Clone, Debug)]
pub struct Case {
    /// What is computed.
    pub function: Function,
    /// How.
    pub method: Method,
    /// One sweep over the 360 poses.
    pub sweep: fn(&Inputs),
}

/// Sweeps over `poses` calling `$f(x)` (or over lanes), black-boxing input and output.
macro_rules! sweeps {
    ($($(#[$doc:meta])* $name:ident: $field:ident => |$x:ident, $inp:ident| $call:expr;)*) => {
        $(
            $(#[$doc])*
            #[inline(never)]
            pub fn $name($inp: &Inputs) {
                for $x in &$inp.$field {
                    let $x = black_box($x);
                    black_box($call);
                }
            }
        )*
    };
}

// The parameter functions' sweeps use it too (`crate::parameters`).
pub(crate) use sweeps;

sweeps! {
    /// The loop alone, for subtracting its cost from callgrind counts.
    none: poses => |x, inp| x;
    /// The loop alone over lanes.
    none_x4: lanes => |x, inp| x;
    /// Generated `θ`.
    ik_generated: poses => |x, inp| Reference.inverse_kinematics(x);
    /// Generated `θ`, four poses per call.
    ik_x4: lanes => |x, inp| Reference.inverse_kinematics(x);
    /// The hand-written trig `θ`.
    ik_hand: poses => |x, inp| hand::inverse_kinematics_f64(x);
    /// Generated `J`.
    j_generated: poses => |x, inp| Reference.jacobian(x);
    /// Generated `J`, four poses per call.
    j_x4: lanes => |x, inp| Reference.jacobian(x);
    /// wrenfold's `J`.
    j_wf: poses => |x, inp| wrenfold::jacobian(x);
    /// num-dual `J`.
    j_dual: poses => |x, inp| dual::jacobian(x);
    /// Central-difference `J`.
    j_cd: poses => |x, inp| diff::jacobian(x);
    /// Hand-written nalgebra `J`.
    j_hand: poses => |x, inp| hand::jacobian(x);
    /// Hand-written fused `J`.
    j_fused: poses => |x, inp| hand::jacobian_fused(x);
    /// Generated `J` and `H`.
    jh_generated: poses => |x, inp| Reference.jacobian_and_hessian(x);
    /// Generated `J` and `H`, four poses per call.
    jh_x4: lanes => |x, inp| Reference.jacobian_and_hessian(x);
    /// wrenfold's `J` and `H`.
    jh_wf: poses => |x, inp| wrenfold::jacobian_and_hessian(x);
    /// num-dual `J` and `H`.
    jh_dual: poses => |x, inp| dual::jacobian_and_hessian(x);
    /// Central-difference `J` and `H`.
    jh_cd: poses => |x, inp| diff::jacobian_and_hessian(x);
    /// Generated `K`.
    k_generated: poses => |x, inp| Reference.stiffness(x, black_box(&inp.tau), black_box(&inp.k));
    /// Generated `K`, four poses per call.
    k_x4: lanes => |x, inp| Reference.stiffness(x, black_box(&inp.tau_lanes), black_box(&inp.k_lanes));
    /// wrenfold's `K`.
    k_wf: poses => |x, inp| wrenfold::stiffness(x, black_box(&inp.tau), black_box(&inp.k));
    /// num-dual `K`.
    k_dual: poses => |x, inp| dual::stiffness(x, black_box(&inp.tau), black_box(&inp.k));
    /// Central-difference `K`.
    k_cd: poses => |x, inp| diff::stiffness(x, black_box(&inp.tau), black_box(&inp.k));
    /// `min_max` on `f64`.
    minmax_generated: jacobians => |j, inp| min_max(j, black_box(&inp.load));
    /// `min_max` on lanes.
    minmax_x4: jacobian_lanes => |j, inp| min_max(j, black_box(&inp.load_lanes));
    /// Generated `forward_step` from the previous pose.
    fwd_generated: forward => |f, inp| Reference.forward_step(&f.0, &f.1);
    /// Generated `forward_step`, four poses per call.
    fwd_x4: forward_lanes => |f, inp| Reference.forward_step(&f.0, &f.1);
    /// `assembly_modes` at each `θ` (the result is a `Vec`, allocated per call).
    modes_generated: thetas => |t, inp| assembly_modes(&Reference, t).ok();
    /// The loop alone over R1's poses.
    r1none: r1_poses => |x, inp| x;
    /// The loop alone over R1's poses in lanes.
    r1none_x4: r1_lanes => |x, inp| x;
    /// R1's generated `J`.
    r1j_generated: r1_poses => |x, inp| R1.jacobian(x);
    /// R1's generated `J`, four poses per call.
    r1j_x4: r1_lanes => |x, inp| R1.jacobian(x);
    /// R1's generated `J` and `H`.
    r1jh_generated: r1_poses => |x, inp| R1.jacobian_and_hessian(x);
    /// R1's generated `J` and `H`, four poses per call.
    r1jh_x4: r1_lanes => |x, inp| R1.jacobian_and_hessian(x);
    /// R1's `J` and `H` by central differences over the generated `inverse_kinematics` (the
    /// reference alternative).
    r1jh_cd: r1_poses => |x, inp| diff::pose_jacobian_and_hessian(&R1, x);
    /// R1's generated `K`.
    r1k_generated: r1_poses => |x, inp| R1.stiffness(x, black_box(&inp.tau), black_box(&inp.k));
    /// R1's generated `K`, four poses per call.
    r1k_x4: r1_lanes => |x, inp| R1.stiffness(x, black_box(&inp.tau_lanes), black_box(&inp.k_lanes));
    /// R1's generated `forward_step` from the previous pose.
    r1fwd_generated: r1_forward => |f, inp| R1.forward_step(&f.0, &f.1);
    /// R1's generated `forward_step`, four poses per call.
    r1fwd_x4: r1_forward_lanes => |f, inp| R1.forward_step(&f.0, &f.1);
    /// R1's `assembly_modes` at each `θ`.
    r1modes_generated: r1_thetas => |t, inp| assembly_modes(&R1, t).ok();
    /// Generated `M` of R0 with masses.
    mass_generated: poses => |x, inp| LoadedR0.mass_matrix(x);
    /// Generated `M` of R0 with masses, four poses per call.
    mass_x4: lanes => |x, inp| LoadedR0.mass_matrix(x);
    /// Generated `W_dyn` of R0 with masses along the circle at one lap per second.
    dyn_generated: motion => |m, inp| LoadedR0.inverse_dynamics(&m.0, &m.1, &m.2);
    /// Generated `W_dyn`, four poses per call.
    dyn_x4: motion_lanes => |m, inp| LoadedR0.inverse_dynamics(&m.0, &m.1, &m.2);
    /// `W_dyn` by central differences of the generated `M` and `V` (the Christoffel formula).
    dyn_cd: motion => |m, inp| diff::inverse_dynamics(&LoadedR0, &m.0, &m.1, &m.2);
    /// Generated `M` of R1 with masses.
    r1mass_generated: r1_poses => |x, inp| LoadedR1.mass_matrix(x);
    /// Generated `M` of R1 with masses, four poses per call.
    r1mass_x4: r1_lanes => |x, inp| LoadedR1.mass_matrix(x);
    /// Generated `W_dyn` of R1 with masses.
    r1dyn_generated: r1_motion => |m, inp| LoadedR1.inverse_dynamics(&m.0, &m.1, &m.2);
    /// Generated `W_dyn` of R1, four poses per call.
    r1dyn_x4: r1_motion_lanes => |m, inp| LoadedR1.inverse_dynamics(&m.0, &m.1, &m.2);
    /// R1's `W_dyn` by central differences of the generated `M` and `V`.
    r1dyn_cd: r1_motion => |m, inp| diff::inverse_dynamics(&LoadedR1, &m.0, &m.1, &m.2);
}

/// Every case, in table order.
pub fn cases() -> Vec<Case> {
    use Function as F;
    use Method as M;
    let case = |function, method, sweep| Case { function, method, sweep };
    vec![
        case(F::Ik, M::Generated, ik_generated as fn(&Inputs)),
        case(F::Ik, M::GeneratedX4, ik_x4),
        case(F::Ik, M::Batch, ik_batch),
        case(F::Ik, M::BatchByEntry, ik_entries),
        case(F::Ik, M::Loop, ik_loop),
        case(F::Ik, M::Hand, ik_hand),
        case(F::J, M::Generated, j_generated),
        case(F::J, M::GeneratedX4, j_x4),
        case(F::J, M::Batch, j_batch),
        case(F::J, M::BatchByEntry, j_entries),
        case(F::J, M::Loop, j_loop),
        case(F::J, M::Wrenfold, j_wf),
        case(F::J, M::WrenfoldLoop, j_wfloop),
        case(F::J, M::NumDual, j_dual),
        case(F::J, M::CentralDiff, j_cd),
        case(F::J, M::Hand, j_hand),
        case(F::J, M::HandFused, j_fused),
        case(F::Jh, M::Generated, jh_generated),
        case(F::Jh, M::GeneratedX4, jh_x4),
        case(F::Jh, M::Batch, jh_batch),
        case(F::Jh, M::BatchByEntry, jh_entries),
        case(F::Jh, M::Loop, jh_loop),
        case(F::Jh, M::Wrenfold, jh_wf),
        case(F::Jh, M::WrenfoldLoop, jh_wfloop),
        case(F::Jh, M::NumDual, jh_dual),
        case(F::Jh, M::CentralDiff, jh_cd),
        case(F::K, M::Generated, k_generated),
        case(F::K, M::GeneratedX4, k_x4),
        case(F::K, M::Batch, k_batch),
        case(F::K, M::BatchByEntry, k_entries),
        case(F::K, M::Loop, k_loop),
        case(F::K, M::Wrenfold, k_wf),
        case(F::K, M::WrenfoldLoop, k_wfloop),
        case(F::K, M::NumDual, k_dual),
        case(F::K, M::CentralDiff, k_cd),
        case(F::MinMax, M::Generated, minmax_generated),
        case(F::MinMax, M::GeneratedX4, minmax_x4),
        case(F::ForwardStep, M::Generated, fwd_generated),
        case(F::ForwardStep, M::GeneratedX4, fwd_x4),
        case(F::Modes, M::Generated, modes_generated),
        case(F::Mass, M::Generated, mass_generated),
        case(F::Mass, M::GeneratedX4, mass_x4),
        case(F::Dynamics, M::Generated, dyn_generated),
        case(F::Dynamics, M::GeneratedX4, dyn_x4),
        case(F::Dynamics, M::CentralDiff, dyn_cd),
    ]
}

/// R1's cases (task "pose"), in table order: `J`, `J+H`, `K` and `forward_step` generated over
/// `f64` and lanes, `J+H` by central differences for reference, and `assembly_modes`.
pub fn r1_cases() -> Vec<Case> {
    use Function as F;
    use Method as M;
    let case = |function, method, sweep| Case { function, method, sweep };
    vec![
        case(F::J, M::Generated, r1j_generated as fn(&Inputs)),
        case(F::J, M::GeneratedX4, r1j_x4),
        case(F::Jh, M::Generated, r1jh_generated),
        case(F::Jh, M::GeneratedX4, r1jh_x4),
        case(F::Jh, M::CentralDiff, r1jh_cd),
        case(F::K, M::Generated, r1k_generated),
        case(F::K, M::GeneratedX4, r1k_x4),
        case(F::ForwardStep, M::Generated, r1fwd_generated),
        case(F::ForwardStep, M::GeneratedX4, r1fwd_x4),
        case(F::Modes, M::Generated, r1modes_generated),
        case(F::Mass, M::Generated, r1mass_generated),
        case(F::Mass, M::GeneratedX4, r1mass_x4),
        case(F::Dynamics, M::Generated, r1dyn_generated),
        case(F::Dynamics, M::GeneratedX4, r1dyn_x4),
        case(F::Dynamics, M::CentralDiff, r1dyn_cd),
    ]
}

/// The functions R1's cases cover, in table order.
pub const R1_FUNCTIONS: [Function; 7] = [
    Function::J,
    Function::Jh,
    Function::K,
    Function::ForwardStep,
    Function::Modes,
    Function::Mass,
    Function::Dynamics,
];

/// The case of R1's `function` by `method`, if there is one.
pub fn find_r1(function: Function, method: Method) -> Option<Case> {
    r1_cases().into_iter().find(|c| c.function == function && c.method == method)
}

/// The loop-only sweep over R1's poses matching `method`'s layout ([`r1none_x4`] for lanes,
/// else [`r1none`]).
pub fn r1_overhead(method: Method) -> fn(&Inputs) {
    if method == Method::GeneratedX4 {
        r1none_x4
    } else {
        r1none
    }
}

/// The case of `function` by `method`, if there is one.
pub fn find(function: Function, method: Method) -> Option<Case> {
    cases().into_iter().find(|c| c.function == function && c.method == method)
}

/// The loop-only sweep matching `method`'s layout ([`none_x4`] for lanes, else [`none`]).
pub fn overhead(method: Method) -> fn(&Inputs) {
    if method == Method::GeneratedX4 {
        none_x4
    } else {
        none
    }
}
