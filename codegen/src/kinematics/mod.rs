//! The robot's symbolic quantities (SPEC §3) built in one expression graph: `B`, `u`, `s`, `θ`,
//! `r`, `φ`, `ψ`, `J`, and `H` by symbolic differentiation of `J`.
//!
//! Everything is trig-free except the three angles. Two exact rewrites keep the graph small, and
//! the property tests check both against central differences:
//! - with `al = along/D = (a² − b² + D²)/(2D²)` and `hd = h/D = sqrt(a²/D² − al²)`, only `D²` is
//!   needed, never `D`: `B − A = al·d + σ·hd·perp(d)` and `C − B = (1 − al)·d − σ·hd·perp(d)`;
//! - with `cross(d, perp(d)) = D²` these give `cross(B − A, C − B) = −σ·hd·D²` and
//!   `(B − A)·(C − B) = D²·(al(1 − al) − hd²)`, so `r = −σ·hd·D²/b`, and the angles are `atan2`s of
//!   those (positive common factors cancel in `atan2`).

use std::collections::HashMap;

use crate::expr::{ExprId, ExprPool};
use crate::model::{Robot, Value};

/// The symbolic quantities of one chain.
#[derive(Clone, Debug)]
pub struct ChainExprs {
    /// `B_i`, the passive elbow joint, in mm.
    pub passive: [ExprId; 2],
    /// `s_i`, the unit distal direction.
    pub distal_direction: [ExprId; 2],
    /// `θ_i`, the actuated joint angle (rad).
    pub theta: ExprId,
    /// `r_i`, the signed moment arm (mm).
    pub moment_arm: ExprId,
    /// `φ_i`, the signed deviation angle (rad).
    pub deviation: ExprId,
    /// `ψ_i = π − |φ_i|`, the interior angle at `B_i` (rad).
    pub link_angle: ExprId,
    /// Row `i` of `J`, `s_iᵀ / r_i` (1/mm).
    pub jacobian_row: [ExprId; 2],
    /// `∂J_i/∂x_k`, indexed `[k][p]`: `hessian[k][p] = ∂J_ip/∂x_k`.
    pub hessian: [[ExprId; 2]; 2],
    /// `f_i = τ_i / r_i`, the force along the distal line (N).
    pub line_force: ExprId,
    /// Planar Plücker coordinates of the distal line: `[s_x, s_y, cross(C, s)]` (moment about the
    /// origin in mm).
    pub line: [ExprId; 3],
}

/// All symbolic quantities of a point robot, sharing one [`ExprPool`].
#[derive(Clone, Debug)]
pub struct PointKinematics {
    /// The graph.
    pub pool: ExprPool,
    /// The end-effector coordinates `x`, `y` (symbols named `__x`, `__y`).
    pub input: [ExprId; 2],
    /// Runtime parameters: symbol and the `self` expression it reads, in first-use order.
    pub params: Vec<(ExprId, String)>,
    /// Per chain.
    pub chains: Vec<ChainExprs>,
    /// The actuator torques `τ_i` (N·mm), symbols `__tau{i}`.
    pub torques: Vec<ExprId>,
    /// The actuator stiffnesses `k_i` (N·mm/rad), symbols `__k{i}`.
    pub stiffnesses: Vec<ExprId>,
    /// `K = Jᵀ diag(k) J + Σ τ_i ∂(J_iᵀ)/∂x`, row-major 2×2 (N/mm).
    pub stiffness: [[ExprId; 2]; 2],
    /// `Ks = Jᵀ diag(k) J + Σ (τ_i/(r_i b_i)) s_i⊥ s_i⊥ᵀ`, row-major 2×2 (N/mm).
    pub screw_stiffness: [[ExprId; 2]; 2],
}

impl PointKinematics {
    /// Builds every quantity of `robot`.
    pub fn build(robot: &Robot) -> Self {
        let mut pool = ExprPool::new();
        let input = [pool.symbol("__x"), pool.symbol("__y")];
        let mut params: Vec<(ExprId, String)> = Vec::new();
        let mut by_source: HashMap<String, ExprId> = HashMap::new();
        let mut value = |pool: &mut ExprPool, v: &Value| match v {
            Value::Literal(c) => pool.constant(*c),
            Value::Runtime(src) => *by_source.entry(src.clone()).or_insert_with(|| {
                let s = pool.symbol(format!("__p{}", params.len()));
                params.push((s, src.clone()));
                s
            }),
        };
        let n = robot.chains.len();
        let torques: Vec<ExprId> = (0..n).map(|i| pool.symbol(format!("__tau{i}"))).collect();
        let stiffnesses: Vec<ExprId> = (0..n).map(|i| pool.symbol(format!("__k{i}"))).collect();
        let mut chains = Vec::with_capacity(n);
        let mut inv_b = Vec::with_capacity(n);
        for (i, chain) in robot.chains.iter().enumerate() {
            let ax = value(&mut pool, &chain.base[0]);
            let ay = value(&mut pool, &chain.base[1]);
            let a = value(&mut pool, &chain.proximal);
            let b = value(&mut pool, &chain.distal);
            let sigma = chain.elbow.sigma();
            chains.push(build_chain(&mut pool, input, [ax, ay], a, b, sigma, torques[i]));
            inv_b.push(pool.recip(b));
        }
        let (stiffness, screw_stiffness) =
            build_stiffness(&mut pool, &chains, &torques, &stiffnesses, &inv_b);
        PointKinematics { pool, input, params, chains, torques, stiffnesses, stiffness, screw_stiffness }
    }
}

/// `K` and `Ks` (SPEC §3), sharing the passive part `Jᵀ diag(k) J`.
fn build_stiffness(
    p: &mut ExprPool,
    chains: &[ChainExprs],
    tau: &[ExprId],
    k: &[ExprId],
    inv_b: &[ExprId],
) -> ([[ExprId; 2]; 2], [[ExprId; 2]; 2]) {
    let zero = p.constant(0.0);
    let mut passive = [[zero; 2]; 2];
    let mut active = [[zero; 2]; 2];
    let mut screw = [[zero; 2]; 2];
    for (i, c) in chains.iter().enumerate() {
        let j = c.jacobian_row;
        // s⊥ = perp(s) = (−s_y, s_x); weight τ_i/(r_i b_i) = f_i / b_i.
        let s = c.distal_direction;
        let sp = [p.neg(s[1]), s[0]];
        let w = p.mul(c.line_force, inv_b[i]);
        for a in 0..2 {
            for b in a..2 {
                let kj = p.mul(k[i], j[a]);
                let kjj = p.mul(kj, j[b]);
                passive[a][b] = p.add(passive[a][b], kjj);
                // ∂(J_iᵀ)/∂x has entry (a, b) = ∂J_ia/∂x_b.
                let th = p.mul(tau[i], c.hessian[b][a]);
                active[a][b] = p.add(active[a][b], th);
                let ws = p.mul(w, sp[a]);
                let wss = p.mul(ws, sp[b]);
                screw[a][b] = p.add(screw[a][b], wss);
            }
        }
    }
    let mut stiffness = [[zero; 2]; 2];
    let mut screw_stiffness = [[zero; 2]; 2];
    for a in 0..2 {
        for b in a..2 {
            stiffness[a][b] = p.add(passive[a][b], active[a][b]);
            screw_stiffness[a][b] = p.add(passive[a][b], screw[a][b]);
        }
    }
    // Both are symmetric by construction (H_i is a Hessian); emit the upper triangle once.
    stiffness[1][0] = stiffness[0][1];
    screw_stiffness[1][0] = screw_stiffness[0][1];
    (stiffness, screw_stiffness)
}

fn build_chain(
    p: &mut ExprPool,
    c: [ExprId; 2],
    base: [ExprId; 2],
    a: ExprId,
    b: ExprId,
    sigma: f64,
    tau: ExprId,
) -> ChainExprs {
    let sig = p.constant(sigma);
    let half = p.constant(0.5);
    let one = p.constant(1.0);
    // d = C − A, D² = |d|², inv = 1/D².
    let dx = p.sub(c[0], base[0]);
    let dy = p.sub(c[1], base[1]);
    let dx2 = p.powi(dx, 2);
    let dy2 = p.powi(dy, 2);
    let d2 = p.add(dx2, dy2);
    let inv = p.recip(d2);
    // al = (a² − b² + D²)/(2D²) = 1/2 + (a² − b²)/(2D²).
    let a2 = p.powi(a, 2);
    let b2 = p.powi(b, 2);
    let diff = p.sub(a2, b2);
    let t = p.mul(diff, inv);
    let t = p.mul(half, t);
    let al = p.add(half, t);
    // hd = sqrt(a²/D² − al²).
    let a2inv = p.mul(a2, inv);
    let al2 = p.powi(al, 2);
    let hd2 = p.sub(a2inv, al2);
    let hd = p.sqrt(hd2);
    let shd = p.mul(sig, hd);
    // perp(d) = (−dy, dx).
    let px = p.neg(dy);
    let py = dx;
    // B − A = al·d + σ·hd·perp(d); C − B = d − (B − A).
    let ba = [lin(p, al, dx, shd, px), lin(p, al, dy, shd, py)];
    let cb = [p.sub(dx, ba[0]), p.sub(dy, ba[1])];
    let passive = [p.add(base[0], ba[0]), p.add(base[1], ba[1])];
    let inv_b = p.recip(b);
    let s = [p.mul(cb[0], inv_b), p.mul(cb[1], inv_b)];
    let theta = p.atan2(ba[1], ba[0]);
    // r = cross(B − A, s) = −σ·hd·D²/b.
    let hd_d2 = p.mul(hd, d2);
    let r = p.mul(hd_d2, inv_b);
    let nsig = p.constant(-sigma);
    let r = p.mul(nsig, r);
    // φ = atan2(cross(u, s), u·s) = atan2(−σ·hd, al(1 − al) − hd²).
    let one_minus_al = p.sub(one, al);
    let al_oma = p.mul(al, one_minus_al);
    let dot = p.sub(al_oma, hd2);
    let nshd = p.neg(shd);
    let deviation = p.atan2(nshd, dot);
    // ψ = π − |φ| = atan2(|cross|, −dot) = atan2(hd, −dot), since hd ≥ 0.
    let ndot = p.neg(dot);
    let link_angle = p.atan2(hd, ndot);
    // J_i = s_iᵀ / r_i.
    let inv_r = p.recip(r);
    let jacobian_row = [p.mul(s[0], inv_r), p.mul(s[1], inv_r)];
    let hessian = [
        [p.diff(jacobian_row[0], c[0]), p.diff(jacobian_row[1], c[0])],
        [p.diff(jacobian_row[0], c[1]), p.diff(jacobian_row[1], c[1])],
    ];
    let line_force = p.mul(tau, inv_r);
    let cs1 = p.mul(c[0], s[1]);
    let cs0 = p.mul(c[1], s[0]);
    let moment = p.sub(cs1, cs0);
    ChainExprs {
        line_force,
        line: [s[0], s[1], moment],
        passive,
        distal_direction: s,
        theta,
        moment_arm: r,
        deviation,
        link_angle,
        jacobian_row,
        hessian,
    }
}

/// `k1·v1 + k2·v2`.
fn lin(p: &mut ExprPool, k1: ExprId, v1: ExprId, k2: ExprId, v2: ExprId) -> ExprId {
    let l = p.mul(k1, v1);
    let r = p.mul(k2, v2);
    p.add(l, r)
}
