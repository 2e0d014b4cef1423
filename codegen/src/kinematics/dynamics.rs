//! The robot's dynamics (docs/model.md §12), derived in the graph from its kinetic and potential
//! energy rather than written out: `M = ∂²T/∂ẋ²`, `c = (∂²T/∂ẋ∂x) ẋ − ∂T/∂x` (the Christoffel
//! form of the Coriolis and centrifugal loads, for `T = ½ ẋᵀ M ẋ`; its first term is the rate of
//! the momenta `∂T/∂ẋ` along `ẋ`, one directional derivative) and `∂V/∂x`, then
//! `W_dyn = 1e-3 · (M ẍ + c + ∂V/∂x)` in N and N·mm (kg·mm/s² = 1e-3 N).
//!
//! Every body velocity is linear in `ẋ` through quantities the kinematics already has, so the
//! dynamics share their work: `θ̇_i = J_i ẋ`, `Ḃ_i = θ̇_i perp(B_i − A_i)`,
//! `Ṗ_i = Ċ + γ̇ perp(q_i)`, `ṡ_i = (Ṗ_i − Ḃ_i)/b_i`, the distal link turns at `cross(s_i, ṡ_i)`.
//! A body whose mass and inertia are literal zeros folds away, so a massless robot gets zeros at
//! no cost.

use super::{lin, lin_sub, ChainExprs};
use crate::expr::{ExprId, ExprPool};

/// A chain's bodies as expressions: the proximal link (mass, centre of mass from `A_i`, inertia
/// about it), the rotor inertia about `A_i`, the distal link (mass, centre from `B_i`, inertia).
pub(super) struct ChainBodyExprs {
    pub proximal_mass: ExprId,
    pub proximal_com: ExprId,
    pub proximal_inertia: ExprId,
    pub rotor_inertia: ExprId,
    pub distal_mass: ExprId,
    pub distal_com: ExprId,
    pub distal_inertia: ExprId,
}

/// The payload (point task) or platform (pose task) and gravity, as expressions.
pub(super) struct RobotBodyExprs {
    pub payload_mass: ExprId,
    pub platform_mass: ExprId,
    pub platform_com: [ExprId; 2],
    pub platform_inertia: ExprId,
    pub gravity: [ExprId; 2],
}

/// The dynamics' outputs and the symbols they read besides `X`.
pub(super) struct Dynamics {
    pub velocities: Vec<ExprId>,
    pub accelerations: Vec<ExprId>,
    pub mass_matrix: Vec<Vec<ExprId>>,
    pub inverse_dynamics: Vec<ExprId>,
    pub kinetic_energy: ExprId,
    pub potential_energy: ExprId,
}

/// `u·v` of two plane vectors.
fn dot(p: &mut ExprPool, u: [ExprId; 2], v: [ExprId; 2]) -> ExprId {
    lin(p, u[0], v[0], u[1], v[1])
}

pub(super) fn build(
    p: &mut ExprPool,
    input: &[ExprId],
    rotation: Option<(ExprId, ExprId)>,
    chains: &[ChainExprs],
    bodies: &[ChainBodyExprs],
    robot: &RobotBodyExprs,
) -> Dynamics {
    let m = input.len();
    let velocities: Vec<ExprId> = (0..m).map(|k| p.symbol(format!("__xd{k}"))).collect();
    let accelerations: Vec<ExprId> = (0..m).map(|k| p.symbol(format!("__xdd{k}"))).collect();
    let half = p.constant(0.5);
    let g = robot.gravity;
    let c = [input[0], input[1]];
    let c_dot = [velocities[0], velocities[1]];
    let gamma_dot = velocities.get(2).copied();
    // 2T and −V, summed over the bodies; halved and negated once at the end.
    let mut t2 = Vec::new();
    let mut minus_v = Vec::new();
    for (chain, body) in chains.iter().zip(bodies) {
        let j = &chain.jacobian_row;
        let terms: Vec<ExprId> = (0..m).map(|k| p.mul(j[k], velocities[k])).collect();
        let theta_dot = p.sum(terms);
        let [ax, ay] = chain.base;
        let ba = [p.sub(chain.passive[0], ax), p.sub(chain.passive[1], ay)];
        // Proximal link and rotor about A_i: (I_p + m_p l_p² + I_r) θ̇².
        let l2 = p.powi(body.proximal_com, 2);
        let ml2 = p.mul(body.proximal_mass, l2);
        let inertia = p.sum([body.proximal_inertia, ml2, body.rotor_inertia]);
        let th2 = p.powi(theta_dot, 2);
        t2.push(p.mul(inertia, th2));
        // Distal link: m_d |Ḃ + l_d ṡ|² + I_d cross(s, ṡ)².
        let nba1 = p.neg(ba[1]);
        let b_dot = [p.mul(theta_dot, nba1), p.mul(theta_dot, ba[0])];
        let p_dot = match (chain.platform_offset, gamma_dot) {
            (Some(q), Some(w)) => {
                let wq1 = p.mul(w, q[1]);
                let wq0 = p.mul(w, q[0]);
                [p.sub(c_dot[0], wq1), p.add(c_dot[1], wq0)]
            }
            _ => c_dot,
        };
        let s_dot = [0, 1].map(|k| {
            let d = p.sub(p_dot[k], b_dot[k]);
            p.mul(d, chain.inv_distal)
        });
        let v = [0, 1].map(|k| {
            let ls = p.mul(body.distal_com, s_dot[k]);
            p.add(b_dot[k], ls)
        });
        let v2 = dot(p, v, v);
        t2.push(p.mul(body.distal_mass, v2));
        let s = chain.distal_direction;
        let omega = lin_sub(p, s[0], s_dot[1], s[1], s_dot[0]);
        let omega2 = p.powi(omega, 2);
        t2.push(p.mul(body.distal_inertia, omega2));
        // Weights: m_p g·(A + (l_p/a)(B − A)) and m_d g·(B + l_d s).
        let inv_a = p.recip(chain.lengths[0]);
        let along = p.mul(body.proximal_com, inv_a);
        let proximal_centre = [0, 1].map(|k| {
            let d = p.mul(along, ba[k]);
            p.add(chain.base[k], d)
        });
        let distal_centre = [0, 1].map(|k| {
            let d = p.mul(body.distal_com, s[k]);
            p.add(chain.passive[k], d)
        });
        let gp = dot(p, g, proximal_centre);
        minus_v.push(p.mul(body.proximal_mass, gp));
        let gd = dot(p, g, distal_centre);
        minus_v.push(p.mul(body.distal_mass, gd));
    }
    match (rotation, gamma_dot) {
        // The platform: m |Ċ + γ̇ perp(w)|² + I γ̇², w = R(γ) c_com; weight m g·(C + w).
        (Some((cg, sg)), Some(w_dot)) => {
            let [cx, cy] = robot.platform_com;
            let w = [lin_sub(p, cg, cx, sg, cy), lin(p, sg, cx, cg, cy)];
            let ww1 = p.mul(w_dot, w[1]);
            let ww0 = p.mul(w_dot, w[0]);
            let v = [p.sub(c_dot[0], ww1), p.add(c_dot[1], ww0)];
            let v2 = dot(p, v, v);
            t2.push(p.mul(robot.platform_mass, v2));
            let w2 = p.powi(w_dot, 2);
            t2.push(p.mul(robot.platform_inertia, w2));
            let centre = [p.add(c[0], w[0]), p.add(c[1], w[1])];
            let gc = dot(p, g, centre);
            minus_v.push(p.mul(robot.platform_mass, gc));
        }
        // The payload at C.
        _ => {
            let v2 = dot(p, c_dot, c_dot);
            t2.push(p.mul(robot.payload_mass, v2));
            let gc = dot(p, g, c);
            minus_v.push(p.mul(robot.payload_mass, gc));
        }
    }
    let t2 = p.sum(t2);
    let t = p.mul(half, t2);
    let minus_v = p.sum(minus_v);
    let v = p.neg(minus_v);

    // Momenta p_k = ∂T/∂ẋ_k (linear in ẋ), then M_kj = ∂p_k/∂ẋ_j (upper triangle, mirrored).
    let momenta: Vec<ExprId> = velocities.iter().map(|&xd| p.diff(t, xd)).collect();
    let zero = p.constant(0.0);
    let mut mass = vec![vec![zero; m]; m];
    for k in 0..m {
        for j in k..m {
            mass[k][j] = p.diff(momenta[k], velocities[j]);
            mass[j][k] = mass[k][j];
        }
    }
    // c = (∂p/∂x) ẋ − ∂T/∂x, the first term one directional derivative along ẋ for all k.
    let seeds: Vec<_> =
        input.iter().zip(&velocities).filter_map(|(&x, &v)| Some((p.as_symbol(x)?, v))).collect();
    let momenta_rate = p.directional(&momenta, &seeds);
    let milli = p.constant(1e-3);
    let inverse_dynamics = (0..m)
        .map(|k| {
            let mut terms: Vec<ExprId> =
                (0..m).map(|j| p.mul(mass[k][j], accelerations[j])).collect();
            terms.push(momenta_rate[k]);
            let dt = p.diff(t, input[k]);
            terms.push(p.neg(dt));
            terms.push(p.diff(v, input[k]));
            let sum = p.sum(terms);
            p.mul(milli, sum)
        })
        .collect();
    Dynamics {
        velocities,
        accelerations,
        mass_matrix: mass,
        inverse_dynamics,
        kinetic_energy: p.mul(milli, t),
        potential_energy: p.mul(milli, v),
    }
}
