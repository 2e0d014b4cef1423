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
        let mut chains = Vec::with_capacity(robot.chains.len());
        for chain in &robot.chains {
            let ax = value(&mut pool, &chain.base[0]);
            let ay = value(&mut pool, &chain.base[1]);
            let a = value(&mut pool, &chain.proximal);
            let b = value(&mut pool, &chain.distal);
            chains.push(build_chain(&mut pool, input, [ax, ay], a, b, chain.elbow.sigma()));
        }
        PointKinematics { pool, input, params, chains }
    }
}

fn build_chain(
    p: &mut ExprPool,
    c: [ExprId; 2],
    base: [ExprId; 2],
    a: ExprId,
    b: ExprId,
    sigma: f64,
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
    ChainExprs {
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
