//! The robot's symbolic quantities (docs/model.md §3, §9) built in one expression graph: `P`, `B`, `s`,
//! `θ`, `r`, `φ`, `ψ`, `J`, `H` (closed form from `J`'s reciprocal), `K` and `Ks`.
//!
//! Each chain's point-task quantities are built at its end point `P_i`: `C` for the point task,
//! `C + R(γ)c_i` for the pose task (docs/model.md §9), where `γ` enters through one shared `sin γ`/`cos γ`.
//!
//! Everything is trig-free except the three angles, and division-light: one reciprocal per chain
//! serves `J`. Exact rewrites of docs/model.md §3, checked by the property tests against central
//! differences and the interpreter:
//! - with `g = along·D = (a² − b² + D²)/2` and `H = h·D = sqrt(a²D² − g²)` (polynomials in `C`,
//!   so `D` itself is never needed): `D²(B − A) = g·d + σH·perp(d)` and
//!   `D²(C − B) = (D² − g)·d − σH·perp(d)`;
//! - with `cross(d, perp(d)) = D²` these give `cross(B − A, C − B) = −σH` and
//!   `(B − A)·(C − B) = (g(D² − g) − H²)/D²`, so `r = −σH/b`,
//!   `J_i = (H·perp(d) − σ(D² − g)·d)/(D²H)`, and the angles are `atan2`s of those (positive
//!   common factors cancel in `atan2`).

mod dynamics;
mod forward;
mod hessian;

use std::collections::HashMap;

use self::hessian::{point_hessian, point_stiffness, pose_hessian};
use crate::expr::{ExprId, ExprPool};
use crate::model::{
    Chain, Geometric, Origin, Parameter, ParameterPolicy, RuntimeExpr, Task, ValidRobot, Value,
};

/// The symbolic quantities of one chain.
#[derive(Clone, Debug)]
pub struct ChainExprs {
    /// `P_i`, where the distal link ends, in mm (`C` for the point task).
    pub attachment: [ExprId; 2],
    /// `B_i`, the passive elbow joint, in mm.
    pub passive: [ExprId; 2],
    /// `s_i`, the unit distal direction.
    pub distal_direction: [ExprId; 2],
    /// `θ_i`, the actuated joint angle (rad).
    pub theta: ExprId,
    /// `D_i²(B_i − A_i)`: the proximal direction scaled by a positive factor (`θ_i` is its
    /// angle).
    pub proximal_scaled: [ExprId; 2],
    /// `r_i`, the signed moment arm (mm).
    pub moment_arm: ExprId,
    /// `φ_i`, the signed deviation angle (rad).
    pub deviation: ExprId,
    /// `ψ_i = π − |φ_i|`, the interior angle at `B_i` (rad).
    pub link_angle: ExprId,
    /// Row `i` of `J` (`M` entries): `s_iᵀ / r_i`, and `cross(q_i, s_i)/r_i` for `γ`.
    pub jacobian_row: Vec<ExprId>,
    /// `∂J_i/∂X_k`, indexed `[k][p]`: `hessian[k][p] = ∂J_ip/∂X_k`.
    pub hessian: Vec<Vec<ExprId>>,
    /// The chain's term of `K` for the point task, `k_i J_iᵀJ_i + τ_i ∂J_iᵀ/∂x` (2×2, N/mm), in
    /// the closed form of docs/model.md §3 (no `J` or `H` entries needed).
    pub point_stiffness: [[ExprId; 2]; 2],
    /// `f_i = τ_i / r_i`, the force along the distal line (N).
    pub line_force: ExprId,
    /// Planar Plücker coordinates of the distal line: `[s_x, s_y, cross(P_i, s_i)]` (moment about
    /// the origin in mm).
    pub line: [ExprId; 3],
    /// `1/b_i` (1/mm), shared by `s_i` and the screw stiffness.
    pub inv_distal: ExprId,
    /// `q_i = R(γ) c_i`, the attachment point relative to `C` (mm); pose task only.
    pub platform_offset: Option<[ExprId; 2]>,
    /// `A_i` (mm).
    pub base: [ExprId; 2],
    /// `[a_i, b_i]` (mm).
    pub lengths: [ExprId; 2],
}

/// All symbolic quantities of a robot, sharing one [`ExprPool`].
#[derive(Clone, Debug)]
pub struct Kinematics {
    /// The graph.
    pub pool: ExprPool,
    /// The task coordinates `X`: symbols `__x`, `__y` (mm), and `__gamma` (rad) for the pose task.
    pub input: Vec<ExprId>,
    /// Runtime parameters: symbol and the `self` expression it reads, in first-use order.
    pub params: Vec<(ExprId, RuntimeExpr)>,
    /// Per chain.
    pub chains: Vec<ChainExprs>,
    /// The actuator torques `τ_i` (N·mm), symbols `__tau{i}`.
    pub torques: Vec<ExprId>,
    /// The actuator stiffnesses `k_i` (N·mm/rad), symbols `__k{i}`.
    pub stiffnesses: Vec<ExprId>,
    /// `K = Jᵀ diag(k) J + Σ τ_i ∂(J_iᵀ)/∂X`, row-major `M×M`.
    pub stiffness: Vec<Vec<ExprId>>,
    /// `Ks`, the screw stiffness of docs/model.md §3 (point) or §9 (pose), row-major `M×M`.
    pub screw_stiffness: Vec<Vec<ExprId>>,
    /// Measured actuator angles `θ_i` (rad), symbols `__theta{i}`, the input of the forward step.
    pub angles: Vec<ExprId>,
    /// One Gauss–Newton step of forward kinematics from `X` towards `angles` (docs/model.md §10).
    pub forward_step: Vec<ExprId>,
    /// Task velocities `Ẋ`, symbols `__xd{k}` (mm/s, rad/s).
    pub velocities: Vec<ExprId>,
    /// Task accelerations `Ẍ`, symbols `__xdd{k}` (mm/s², rad/s²).
    pub accelerations: Vec<ExprId>,
    /// `M(X)`, row-major `M×M` (kg, kg·mm, kg·mm²; docs/model.md §12).
    pub mass_matrix: Vec<Vec<ExprId>>,
    /// `W_dyn = 1e-3 (M Ẍ + c + ∂V/∂X)` (N, N·mm).
    pub inverse_dynamics: Vec<ExprId>,
    /// `1e-3 · T` (N·mm).
    pub kinetic_energy: ExprId,
    /// `1e-3 · V` (N·mm).
    pub potential_energy: ExprId,
    /// The parameters under the policy the quantities were built with, each with its symbol:
    /// under [`ParameterPolicy::RuntimeValues`] the geometric runtime values (read by `base`,
    /// `proximal`, `distal` or `platform`, so they change `θ`; the first of `params`), under
    /// [`ParameterPolicy::EveryGeometricValue`] every geometric value (a literal then has a
    /// symbol of its own instead of being a constant).
    pub parameters: Vec<(ExprId, Parameter)>,
    /// `∂θ_i/∂p_j` at fixed `X`, indexed `[i][j]` over `parameters`.
    pub ik_parameter_jacobian: Vec<Vec<ExprId>>,
    /// `∂J_ik/∂p_j` at fixed `X`, indexed `[j][i][k]` over `parameters`.
    pub jacobian_parameter_derivative: Vec<Vec<Vec<ExprId>>>,
}

impl Kinematics {
    /// Builds every quantity of `robot`, its parameters its geometric runtime values
    /// ([`ParameterPolicy::RuntimeValues`]), as the derive's code reads them.
    pub fn build(robot: &ValidRobot) -> Self {
        Self::build_with(robot, ParameterPolicy::RuntimeValues)
    }

    /// Builds every quantity of `robot` with the parameters `policy` says.
    pub fn build_with(robot: &ValidRobot, policy: ParameterPolicy) -> Self {
        Self::build_in(ExprPool::new(), robot, policy)
    }

    /// Builds every quantity of `robot` in `pool`, which may already hold other expressions
    /// (the generator's tests check that those change no method's program).
    pub(crate) fn build_in(
        mut pool: ExprPool,
        robot: &ValidRobot,
        policy: ParameterPolicy,
    ) -> Self {
        let mut input = vec![pool.symbol("__x"), pool.symbol("__y")];
        // sin γ and cos γ once, shared by every chain and every derivative.
        let rotation = match robot.task {
            Task::Point => None,
            Task::Pose => {
                let gamma = pool.symbol("__gamma");
                input.push(gamma);
                Some((pool.cos(gamma), pool.sin(gamma)))
            }
        };
        let mut params = Params { policy, ..Params::default() };
        let n = robot.chains.len();
        let torques: Vec<ExprId> = (0..n).map(|i| pool.symbol(format!("__tau{i}"))).collect();
        let stiffnesses: Vec<ExprId> = (0..n).map(|i| pool.symbol(format!("__k{i}"))).collect();
        let mut chains = Vec::with_capacity(n);
        for (i, chain) in robot.chains.iter().enumerate() {
            let ax = params.geometric(&mut pool, (i, chain), Geometric::BaseX);
            let ay = params.geometric(&mut pool, (i, chain), Geometric::BaseY);
            let a = params.geometric(&mut pool, (i, chain), Geometric::Proximal);
            let b = params.geometric(&mut pool, (i, chain), Geometric::Distal);
            // q_i = R(γ) c_i, P_i = C + q_i.
            let q = match (rotation, &chain.platform) {
                (Some((cg, sg)), Some(_)) => {
                    let cx = params.geometric(&mut pool, (i, chain), Geometric::PlatformX);
                    let cy = params.geometric(&mut pool, (i, chain), Geometric::PlatformY);
                    Some([lin_sub(&mut pool, cg, cx, sg, cy), lin(&mut pool, sg, cx, cg, cy)])
                }
                _ => None,
            };
            let end = match q {
                Some(q) => [pool.add(input[0], q[0]), pool.add(input[1], q[1])],
                None => [input[0], input[1]],
            };
            let sigma = chain.elbow.sigma();
            let mut c =
                build_chain(&mut pool, end, [ax, ay], a, b, sigma, [torques[i], stiffnesses[i]]);
            if let Some(q) = q {
                // ∂θ_i/∂γ = ∇_P θ_i · ∂P_i/∂γ = J_i · perp(q_i) = cross(q_i, s_i)/r_i.
                let jg = lin_sub(&mut pool, q[0], c.jacobian_row[1], q[1], c.jacobian_row[0]);
                c.jacobian_row.push(jg);
            }
            if let Some(q) = q {
                c.hessian = pose_hessian(&mut pool, &c.hessian, &c.jacobian_row, q);
            }
            c.platform_offset = q;
            c.base = [ax, ay];
            c.lengths = [a, b];
            chains.push(c);
        }
        // Only the chain geometry has been read so far: these are the geometric runtime values.
        let geometry_params = params.list.len();
        let parameters = match policy {
            ParameterPolicy::RuntimeValues => params.list[..geometry_params]
                .iter()
                .map(|(s, e)| {
                    (*s, Parameter { name: e.name(), origin: Origin::Runtime(e.clone()) })
                })
                .collect(),
            ParameterPolicy::EveryGeometricValue => std::mem::take(&mut params.geometric),
        };
        let (stiffness, screw_stiffness) =
            build_stiffness(&mut pool, &chains, &torques, &stiffnesses);
        // Built last, so the ids (and the canonical operand order) of everything above do not
        // depend on it.
        let angles: Vec<ExprId> = (0..n).map(|i| pool.symbol(format!("__theta{i}"))).collect();
        let forward_step = forward::forward_step(&mut pool, &chains, &input, &angles);
        let half = pool.constant(0.5);
        let mut bodies = Vec::with_capacity(n);
        for (chain, c) in robot.chains.iter().zip(&chains) {
            let b = &chain.bodies;
            // In key order, so runtime parameters are numbered as declared. A centre of mass
            // not given sits at the middle of its link.
            let proximal_mass = params.value(&mut pool, &b.proximal_mass);
            let proximal_com = match &b.proximal_com {
                Some(v) => params.value(&mut pool, v),
                None => pool.mul(half, c.lengths[0]),
            };
            let proximal_inertia = params.value(&mut pool, &b.proximal_inertia);
            let rotor_inertia = params.value(&mut pool, &b.rotor_inertia);
            let distal_mass = params.value(&mut pool, &b.distal_mass);
            let distal_com = match &b.distal_com {
                Some(v) => params.value(&mut pool, v),
                None => pool.mul(half, c.lengths[1]),
            };
            let distal_inertia = params.value(&mut pool, &b.distal_inertia);
            bodies.push(dynamics::ChainBodyExprs {
                proximal_mass,
                proximal_com,
                proximal_inertia,
                rotor_inertia,
                distal_mass,
                distal_com,
                distal_inertia,
            });
        }
        let rb = &robot.bodies;
        let robot_bodies = dynamics::RobotBodyExprs {
            payload_mass: params.value(&mut pool, &rb.payload_mass),
            platform_mass: params.value(&mut pool, &rb.platform_mass),
            platform_com: [
                params.value(&mut pool, &rb.platform_com[0]),
                params.value(&mut pool, &rb.platform_com[1]),
            ],
            platform_inertia: params.value(&mut pool, &rb.platform_inertia),
            gravity: [
                params.value(&mut pool, &rb.gravity[0]),
                params.value(&mut pool, &rb.gravity[1]),
            ],
        };
        let dynamics =
            dynamics::build(&mut pool, &input, rotation, &chains, &bodies, &robot_bodies);
        // Last of all, so no other quantity's node ids depend on them. `X` is held fixed: the
        // derivatives are partial in the symbols of the parameters.
        let geometry: Vec<ExprId> = parameters.iter().map(|(s, _)| *s).collect();
        let ik_parameter_jacobian = chains
            .iter()
            .map(|c| geometry.iter().map(|&p| pool.diff(c.theta, p)).collect())
            .collect();
        let jacobian_parameter_derivative = geometry
            .iter()
            .map(|&p| {
                chains
                    .iter()
                    .map(|c| c.jacobian_row.iter().map(|&j| pool.diff(j, p)).collect())
                    .collect()
            })
            .collect();
        Kinematics {
            pool,
            input,
            params: params.list,
            chains,
            torques,
            stiffnesses,
            stiffness,
            screw_stiffness,
            angles,
            forward_step,
            velocities: dynamics.velocities,
            accelerations: dynamics.accelerations,
            mass_matrix: dynamics.mass_matrix,
            inverse_dynamics: dynamics.inverse_dynamics,
            kinetic_energy: dynamics.kinetic_energy,
            potential_energy: dynamics.potential_energy,
            parameters,
            ik_parameter_jacobian,
            jacobian_parameter_derivative,
        }
    }
}

/// The runtime values read so far: one symbol per distinct expression, in first-use order; and,
/// under [`ParameterPolicy::EveryGeometricValue`], every geometric value read so far.
struct Params {
    policy: ParameterPolicy,
    list: Vec<(ExprId, RuntimeExpr)>,
    by_source: HashMap<String, ExprId>,
    geometric: Vec<(ExprId, Parameter)>,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            policy: ParameterPolicy::RuntimeValues,
            list: Vec::new(),
            by_source: HashMap::new(),
            geometric: Vec::new(),
        }
    }
}

impl Params {
    /// The geometric value `which` of chain `i`: as [`Params::value`] reads it, except that
    /// under [`ParameterPolicy::EveryGeometricValue`] it is also a parameter, a literal with a
    /// symbol of its own (a runtime value is one parameter however often it is read).
    fn geometric(
        &mut self,
        pool: &mut ExprPool,
        (i, chain): (usize, &Chain),
        which: Geometric,
    ) -> ExprId {
        let v = chain.geometric(which).expect("the kinematics reads only the values the task has");
        if self.policy == ParameterPolicy::RuntimeValues {
            return self.value(pool, v);
        }
        let at = chain.written_at[which as usize].clone();
        let (symbol, origin) = match v {
            Value::Literal(value) => {
                let s = pool.symbol(format!("__g{}", self.geometric.len()));
                (s, Origin::Literal { value: *value, at })
            }
            Value::Runtime(e) => (self.value(pool, v), Origin::Runtime(e.clone())),
        };
        if !self.geometric.iter().any(|(s, _)| *s == symbol) {
            self.geometric.push((symbol, Parameter { name: which.name(i), origin }));
        }
        symbol
    }

    /// A literal as a constant; a runtime value as its parameter's symbol (made on first use).
    fn value(&mut self, pool: &mut ExprPool, v: &Value) -> ExprId {
        match v {
            Value::Literal(c) => pool.constant(*c),
            Value::Runtime(e) => *self.by_source.entry(e.text().to_string()).or_insert_with(|| {
                let s = pool.symbol(format!("__p{}", self.list.len()));
                self.list.push((s, e.clone()));
                s
            }),
        }
    }
}

/// `K` and `Ks` (docs/model.md §3, §9), sharing the passive part `Jᵀ diag(k) J`.
///
/// `Ks = Jᵀ diag(k) J + Σ_i (τ_i/r_i) [g_i g_iᵀ / b_i − (q_i·s_i) e_γ e_γᵀ]`, `g_i = [perp(s_i);
/// q_i·s_i]`; for the point task `g_i = perp(s_i)` and the last term is absent.
fn build_stiffness(
    p: &mut ExprPool,
    chains: &[ChainExprs],
    tau: &[ExprId],
    k: &[ExprId],
) -> (Vec<Vec<ExprId>>, Vec<Vec<ExprId>>) {
    let m = chains.first().map_or(2, |c| c.jacobian_row.len());
    let zero = p.constant(0.0);
    let mut passive = vec![vec![zero; m]; m];
    let mut active = vec![vec![zero; m]; m];
    let mut screw = vec![vec![zero; m]; m];
    for (i, c) in chains.iter().enumerate() {
        let j = &c.jacobian_row;
        let s = c.distal_direction;
        let (inv_b, q) = (c.inv_distal, c.platform_offset);
        let mut g = vec![p.neg(s[1]), s[0]];
        let mut qs = None;
        if let Some(q) = q {
            let d = lin(p, q[0], s[0], q[1], s[1]);
            g.push(d);
            qs = Some(d);
        }
        // f_i / b_i = τ_i / (r_i b_i).
        let w = p.mul(c.line_force, inv_b);
        for a in 0..m {
            for b in a..m {
                let kj = p.mul(k[i], j[a]);
                let kjj = p.mul(kj, j[b]);
                passive[a][b] = p.add(passive[a][b], kjj);
                // ∂(J_iᵀ)/∂X has entry (a, b) = ∂J_ia/∂X_b.
                let th = p.mul(tau[i], c.hessian[b][a]);
                active[a][b] = p.add(active[a][b], th);
                let wg = p.mul(w, g[a]);
                let wgg = p.mul(wg, g[b]);
                screw[a][b] = p.add(screw[a][b], wgg);
            }
        }
        if let Some(qs) = qs {
            let t = p.mul(c.line_force, qs);
            screw[2][2] = p.sub(screw[2][2], t);
        }
    }
    let point = chains.iter().all(|c| c.platform_offset.is_none());
    let mut stiffness = vec![vec![zero; m]; m];
    let mut screw_stiffness = vec![vec![zero; m]; m];
    for a in 0..m {
        for b in a..m {
            stiffness[a][b] = if point {
                // The closed form per chain (no `J` or `H` entries).
                p.sum(chains.iter().map(|c| c.point_stiffness[a][b]))
            } else {
                p.add(passive[a][b], active[a][b])
            };
            screw_stiffness[a][b] = p.add(passive[a][b], screw[a][b]);
            // Both are symmetric (H_i is a Hessian); the lower triangle reuses the upper.
            stiffness[b][a] = stiffness[a][b];
            screw_stiffness[b][a] = screw_stiffness[a][b];
        }
    }
    (stiffness, screw_stiffness)
}

/// The point-task quantities of one chain ending at `c` (docs/model.md §3); the caller adds the `γ`
/// column and the Hessian.
fn build_chain(
    p: &mut ExprPool,
    c: [ExprId; 2],
    base: [ExprId; 2],
    a: ExprId,
    b: ExprId,
    sigma: f64,
    [tau, k]: [ExprId; 2],
) -> ChainExprs {
    let sig = p.constant(sigma);
    let half = p.constant(0.5);
    // d = C − A, D² = |d|².
    let dx = p.sub(c[0], base[0]);
    let dy = p.sub(c[1], base[1]);
    let dx2 = p.powi(dx, 2);
    let dy2 = p.powi(dy, 2);
    let d2 = p.add(dx2, dy2);
    // g = along·D = (a² − b² + D²)/2 and H = h·D = sqrt(a²D² − g²): polynomials in C, no division.
    let a2 = p.powi(a, 2);
    let b2 = p.powi(b, 2);
    let diff = p.sub(a2, b2);
    let sum = p.add(diff, d2);
    let g = p.mul(half, sum);
    let a2d2 = p.mul(a2, d2);
    let g2 = p.powi(g, 2);
    let hh2 = p.sub(a2d2, g2);
    let hh = p.sqrt(hh2);
    let shh = p.mul(sig, hh);
    // D²·(B − A) = g·d + σ·H·perp(d) and D²·(C − B) = (D² − g)·d − σ·H·perp(d), perp(d) = (−dy, dx).
    let px = p.neg(dy);
    let py = dx;
    let rest = p.sub(d2, g);
    let ba_d2 = [lin(p, g, dx, shh, px), lin(p, g, dy, shh, py)];
    let nshh = p.neg(shh);
    let cb_d2 = [lin(p, rest, dx, nshh, px), lin(p, rest, dy, nshh, py)];
    let inv_d2 = p.recip(d2);
    let passive = [0, 1].map(|k| {
        let ba = p.mul(ba_d2[k], inv_d2);
        p.add(base[k], ba)
    });
    let inv_b = p.recip(b);
    let s = [0, 1].map(|k| {
        let cb = p.mul(cb_d2[k], inv_d2);
        p.mul(cb, inv_b)
    });
    // θ = atan2 of B − A; the positive factor 1/D² cancels.
    let theta = p.atan2(ba_d2[1], ba_d2[0]);
    // r = cross(B − A, s) = −σ·H/b.
    let r = p.mul(nshh, inv_b);
    // φ = atan2(cross(u, s), u·s) = atan2(−σ·H·D², g(D² − g) − H²), scaled by a·b·D² > 0.
    let g_rest = p.mul(g, rest);
    let dot = p.sub(g_rest, hh2);
    let cross = p.mul(nshh, d2);
    let deviation = p.atan2(cross, dot);
    // ψ = π − |φ| = atan2(|cross|, −dot) = atan2(H·D², −dot), since H ≥ 0.
    let abs_cross = p.mul(hh, d2);
    let ndot = p.neg(dot);
    let link_angle = p.atan2(abs_cross, ndot);
    // J_i = s_iᵀ / r_i = (H·perp(d) − σ(D² − g)·d) / (D²·H): one reciprocal per chain.
    let inv_d2h = p.recip(abs_cross);
    let nsig = p.constant(-sigma);
    let jacobian_row = [0, 1]
        .map(|k| {
            let num = p.mul(nsig, cb_d2[k]);
            p.mul(num, inv_d2h)
        })
        .to_vec();
    let (hessian, [alpha, beta, nu]) =
        point_hessian(p, [dx, dy], [dx2, dy2], [hh, rest, g], [a2, diff], sigma, inv_d2h);
    let point_stiffness = point_stiffness(p, [dx, dy], [dx2, dy2], [alpha, beta, nu], [tau, k]);
    // f_i = τ_i / r_i = −σ·b·τ_i / H.
    let inv_r = p.recip(r);
    let line_force = p.mul(tau, inv_r);
    let cs1 = p.mul(c[0], s[1]);
    let cs0 = p.mul(c[1], s[0]);
    let moment = p.sub(cs1, cs0);
    ChainExprs {
        attachment: c,
        hessian,
        point_stiffness,
        line_force,
        line: [s[0], s[1], moment],
        passive,
        inv_distal: inv_b,
        platform_offset: None,
        base,
        lengths: [a, b],
        distal_direction: s,
        theta,
        proximal_scaled: ba_d2,
        moment_arm: r,
        deviation,
        link_angle,
        jacobian_row,
    }
}

/// `k1·v1 + k2·v2`.
fn lin(p: &mut ExprPool, k1: ExprId, v1: ExprId, k2: ExprId, v2: ExprId) -> ExprId {
    let l = p.mul(k1, v1);
    let r = p.mul(k2, v2);
    p.add(l, r)
}

/// `k1·v1 − k2·v2`.
fn lin_sub(p: &mut ExprPool, k1: ExprId, v1: ExprId, k2: ExprId, v2: ExprId) -> ExprId {
    let l = p.mul(k1, v1);
    let r = p.mul(k2, v2);
    p.sub(l, r)
}
