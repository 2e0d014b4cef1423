//! The robot's symbolic quantities (SPEC §3) built in one expression graph: `B`, `u`, `s`, `θ`,
//! `r`, `φ`, `ψ`, `J`, and `H` by symbolic differentiation of `J`.
//!
//! Everything is trig-free except the three angles, and division-light: one reciprocal per chain
//! serves `J`. Exact rewrites of SPEC §3, checked by the property tests against central
//! differences and the interpreter:
//! - with `g = along·D = (a² − b² + D²)/2` and `H = h·D = sqrt(a²D² − g²)` (polynomials in `C`,
//!   so `D` itself is never needed): `D²(B − A) = g·d + σH·perp(d)` and
//!   `D²(C − B) = (D² − g)·d − σH·perp(d)`;
//! - with `cross(d, perp(d)) = D²` these give `cross(B − A, C − B) = −σH` and
//!   `(B − A)·(C − B) = (g(D² − g) − H²)/D²`, so `r = −σH/b`,
//!   `J_i = (H·perp(d) − σ(D² − g)·d)/(D²H)`, and the angles are `atan2`s of those (positive
//!   common factors cancel in `atan2`).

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
        PointKinematics {
            pool,
            input,
            params,
            chains,
            torques,
            stiffnesses,
            stiffness,
            screw_stiffness,
        }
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
    let jacobian_row = [0, 1].map(|k| {
        let num = p.mul(nsig, cb_d2[k]);
        p.mul(num, inv_d2h)
    });
    let hessian = [
        [p.diff(jacobian_row[0], c[0]), p.diff(jacobian_row[1], c[0])],
        [p.diff(jacobian_row[0], c[1]), p.diff(jacobian_row[1], c[1])],
    ];
    // f_i = τ_i / r_i = −σ·b·τ_i / H.
    let inv_r = p.recip(r);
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
