//! `H` and the point task's `K` in closed form (docs/model.md §3): a point-task chain's Hessian
//! from four scalars that reuse `J`'s reciprocal, its stiffness term from three more, and the pose
//! task's `γ` entries by the chain rule.

use super::{lin, lin_sub};
use crate::expr::{ExprId, ExprPool};

/// `∂J_i/∂P` of a point-task row `J_i = (H·perp(d) − σρ·d)/w`, `w = D²H`, `ρ = D² − g`, in
/// closed form (docs/model.md §3): `[[ν dx² − μ dx dy − β, μ dx² + ν dx dy + α], [same, ν dy² +
/// μ dx dy − β]]` with `α = 1/D²`, `β = σρ/w`, `μ = −2α²` and
/// `ν = −(σ/w)((a² − b²)α − ρ(a² − g)/H²)`.
///
/// Symbolic differentiation of `J_i` gets the same values, but as `∂n/w − n·∂w/w²` with two
/// gradients per entry; this form shares four scalars between the three distinct entries and
/// reuses `J`'s reciprocal `1/w` for `1/D²` and `1/H`.
pub(super) fn point_hessian(
    p: &mut ExprPool,
    d: [ExprId; 2],
    d_sq: [ExprId; 2],
    [hh, rest, g]: [ExprId; 3],
    [a2, a2_b2]: [ExprId; 2],
    sigma: f64,
    inv_w: ExprId,
) -> (Vec<Vec<ExprId>>, [ExprId; 3]) {
    let dxdy = p.mul(d[0], d[1]);
    let alpha = p.mul(hh, inv_w);
    let sig = p.constant(sigma);
    let srest = p.mul(sig, rest);
    let beta = p.mul(srest, inv_w);
    let alpha2 = p.powi(alpha, 2);
    let m2 = p.constant(-2.0);
    let mu = p.mul(m2, alpha2);
    // Hash-consing makes this `D²` of the caller.
    let d2 = p.add(d_sq[0], d_sq[1]);
    let inv_h = p.mul(d2, inv_w);
    let inv_h2 = p.powi(inv_h, 2);
    let a2g = p.sub(a2, g);
    let ra = p.mul(rest, a2g);
    let rah = p.mul(ra, inv_h2);
    let ab = p.mul(a2_b2, alpha);
    let inner = p.sub(ab, rah);
    let nsig = p.constant(-sigma);
    let nsw = p.mul(nsig, inv_w);
    let nu = p.mul(nsw, inner);
    let mxy = p.mul(mu, dxdy);
    let ndx = p.mul(nu, d_sq[0]);
    let ndy = p.mul(nu, d_sq[1]);
    let xx = p.sub(ndx, mxy);
    let xx = p.sub(xx, beta);
    let yy = p.add(ndy, mxy);
    let yy = p.sub(yy, beta);
    let mdx = p.mul(mu, d_sq[0]);
    let nxy = p.mul(nu, dxdy);
    let xy = p.add(mdx, nxy);
    let xy = p.add(xy, alpha);
    (vec![vec![xx, xy], vec![xy, yy]], [alpha, beta, nu])
}

/// A point-task chain's term of `K`, `k J Jᵀ + τ H`, from the scalars of [`point_hessian`]. With
/// `J = α perp(d) − β d` and `H = ν d dᵀ + α² Q − β I`, `Q = [[2 dx dy, dy² − dx²], [dy² − dx²,
/// −2 dx dy]] = −(perp(d) dᵀ + d perp(d)ᵀ)`, and `perp(d) perp(d)ᵀ = D² I − d dᵀ`, `αD² = 1`:
/// `k J Jᵀ + τ H = c₁ d dᵀ + c₀ I + c₃ Q` with `c₁ = kβ² + τν − kα²`, `c₀ = kα − τβ`,
/// `c₃ = α(kβ + τα)`. Neither `J` nor `H` is formed.
pub(super) fn point_stiffness(
    p: &mut ExprPool,
    d: [ExprId; 2],
    d_sq: [ExprId; 2],
    [alpha, beta, nu]: [ExprId; 3],
    [tau, k]: [ExprId; 2],
) -> [[ExprId; 2]; 2] {
    let ka = p.mul(k, alpha);
    let kb = p.mul(k, beta);
    let kbb = p.mul(kb, beta);
    let tn = p.mul(tau, nu);
    let kaa = p.mul(ka, alpha);
    let c1 = p.add(kbb, tn);
    let c1 = p.sub(c1, kaa);
    let tb = p.mul(tau, beta);
    let c0 = p.sub(ka, tb);
    let ta = p.mul(tau, alpha);
    let kbta = p.add(kb, ta);
    let c3 = p.mul(alpha, kbta);
    let dxdy = p.mul(d[0], d[1]);
    let c3xy = p.mul(c3, dxdy);
    let two = p.constant(2.0);
    let q = p.mul(two, c3xy);
    let c1x = p.mul(c1, d_sq[0]);
    let xx = p.add(c1x, c0);
    let xx = p.add(xx, q);
    let c1y = p.mul(c1, d_sq[1]);
    let yy = p.add(c1y, c0);
    let yy = p.sub(yy, q);
    let c1xy = p.mul(c1, dxdy);
    let dd = p.sub(d_sq[1], d_sq[0]);
    let c3dd = p.mul(c3, dd);
    let xy = p.add(c1xy, c3dd);
    [[xx, xy], [xy, yy]]
}

/// The pose task's `∂J_i/∂X` from the point-task one `hp = ∂J_i/∂P` by the chain rule, with
/// `∂P/∂γ = perp(q)` and `∂perp(q)/∂γ = −q`: `H[k][γ] = hp[k]·perp(q)` for `k ∈ {x, y}` and
/// `H[γ][γ] = perp(q)ᵀ hp perp(q) − J_P·q`.
pub(super) fn pose_hessian(p: &mut ExprPool, hp: &[Vec<ExprId>], j: &[ExprId], q: [ExprId; 2]) -> Vec<Vec<ExprId>> {
    let kg = [0, 1].map(|k| lin_sub(p, hp[k][1], q[0], hp[k][0], q[1]));
    let curv = lin_sub(p, kg[1], q[0], kg[0], q[1]);
    let jq = lin(p, j[0], q[0], j[1], q[1]);
    let gg = p.sub(curv, jq);
    vec![
        vec![hp[0][0], hp[0][1], kg[0]],
        vec![hp[1][0], hp[1][1], kg[1]],
        vec![kg[0], kg[1], gg],
    ]
}
