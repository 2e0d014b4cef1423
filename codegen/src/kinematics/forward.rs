//! One Gauss–Newton step of forward kinematics (docs/model.md §10), built in the same graph as
//! `θ(x)` and `J` so the step shares their work:
//! `x + (JᵀJ)⁻¹ Jᵀ wrap(θ − θ(x))`.
//!
//! The wrapped difference needs no second `atan2` of `θ(x)`: with `v_i = D²(B_i − A_i)`, whose
//! angle is `θ_i(x)` (`D² > 0`), `wrap(θ_i − θ_i(x)) = atan2(cross(v_i, e_i), v_i·e_i)` for the
//! measured direction `e_i = (cos θ_i, sin θ_i)`; the common factor `|v_i|` cancels in `atan2`.
//! `(JᵀJ)⁻¹` is the adjugate over one reciprocal of the determinant (`M ≤ 3`).

use super::{lin, lin_sub, ChainExprs};
use crate::expr::{ExprId, ExprPool};

/// The new pose, one expression per task coordinate, for measured angles `angles` (symbols)
/// from the pose `input`.
pub(super) fn forward_step(
    p: &mut ExprPool,
    chains: &[ChainExprs],
    input: &[ExprId],
    angles: &[ExprId],
) -> Vec<ExprId> {
    let m = input.len();
    let residual: Vec<ExprId> = chains
        .iter()
        .zip(angles)
        .map(|(c, &theta)| {
            let (s, co) = (p.sin(theta), p.cos(theta));
            let v = c.proximal_scaled;
            let cross = lin_sub(p, v[0], s, v[1], co);
            let dot = lin(p, v[0], co, v[1], s);
            p.atan2(cross, dot)
        })
        .collect();
    // G = JᵀJ (symmetric; the upper triangle is built and mirrored) and r = Jᵀ wrap(θ − θ(x)).
    let zero = p.constant(0.0);
    let mut g = vec![vec![zero; m]; m];
    let mut r = vec![zero; m];
    for (c, &d) in chains.iter().zip(&residual) {
        let j = &c.jacobian_row;
        for a in 0..m {
            for b in a..m {
                let jj = p.mul(j[a], j[b]);
                g[a][b] = p.add(g[a][b], jj);
                g[b][a] = g[a][b];
            }
            let jd = p.mul(j[a], d);
            r[a] = p.add(r[a], jd);
        }
    }
    let (adj, det) = adjugate(p, &g);
    let inv_det = p.recip(det);
    (0..m)
        .map(|k| {
            let terms: Vec<ExprId> = (0..m).map(|j| p.mul(adj[k][j], r[j])).collect();
            let num = p.sum(terms);
            let step = p.mul(num, inv_det);
            p.add(input[k], step)
        })
        .collect()
}

/// The adjugate and determinant of a symmetric 2×2 or 3×3 matrix.
fn adjugate(p: &mut ExprPool, g: &[Vec<ExprId>]) -> (Vec<Vec<ExprId>>, ExprId) {
    // det2(a, b, c, d) = a·d − b·c
    let det2 = |p: &mut ExprPool, a: ExprId, b: ExprId, c: ExprId, d: ExprId| {
        lin_sub(p, a, d, b, c)
    };
    if g.len() == 2 {
        let det = det2(p, g[0][0], g[0][1], g[1][0], g[1][1]);
        let off = p.neg(g[0][1]);
        return (vec![vec![g[1][1], off], vec![off, g[0][0]]], det);
    }
    // Cofactors of a symmetric 3×3: the adjugate is symmetric too.
    let c00 = det2(p, g[1][1], g[1][2], g[2][1], g[2][2]);
    let c01 = det2(p, g[0][2], g[0][1], g[2][2], g[2][1]);
    let c02 = det2(p, g[0][1], g[0][2], g[1][1], g[1][2]);
    let c11 = det2(p, g[0][0], g[0][2], g[2][0], g[2][2]);
    let c12 = det2(p, g[0][2], g[0][0], g[1][2], g[1][0]);
    let c22 = det2(p, g[0][0], g[0][1], g[1][0], g[1][1]);
    let t0 = p.mul(g[0][0], c00);
    let t1 = p.mul(g[0][1], c01);
    let t2 = p.mul(g[0][2], c02);
    let det = p.sum([t0, t1, t2]);
    (vec![vec![c00, c01, c02], vec![c01, c11, c12], vec![c02, c12, c22]], det)
}
