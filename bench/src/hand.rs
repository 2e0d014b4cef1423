//! The hand-written alternatives: a plain trig-based inverse kinematics (the function the
//! num-dual and central-difference baselines differentiate) and two closed-form nalgebra
//! Jacobians, all for R0 with its geometry written in as constants.

use kinegen::nalgebra::{Matrix3x2, RowVector2, Vector2};
use num_dual::DualNum;

/// One chain of R0 as literal constants.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Chain {
    /// `A_i` (mm).
    pub base: [f64; 2],
    /// `a_i` (mm).
    pub proximal: f64,
    /// `b_i` (mm).
    pub distal: f64,
    /// `σ_i`: `+1` for an elbow left of `A_i → C`.
    pub sigma: f64,
}

/// R0's chains (docs/model.md §6), written out by hand; a test checks them against the derive.
pub const CHAINS: [Chain; 3] = [
    Chain { base: [0.0, 0.0], proximal: 200.0, distal: 200.0, sigma: 1.0 },
    Chain { base: [400.0, 0.0], proximal: 200.0, distal: 200.0, sigma: 1.0 },
    Chain { base: [200.0, 346.41016151377545], proximal: 200.0, distal: 200.0, sigma: 1.0 },
];

/// `θ` by the textbook formula: `θ_i = atan2(d_i) + σ_i acos((a_i² − b_i² + D_i²) / (2 a_i D_i))`
/// with `d_i = C − A_i`, `D_i = |d_i|` (law of cosines at `A_i`; `σ_i = +1` turns the proximal
/// link counter-clockwise from `d_i`, putting `B_i` on the left).
///
/// The direction angle is written `atan2(d.y, d.x) = 2 atan(d.y / (D + d.x))` (exact off the
/// negative x-axis, which no chain of R0 reaches) because num-dual 0.15 differentiates `atan2`
/// as `atan(y / x)`: NaN derivatives wherever `d.x = 0`, as for chain 2 at `x = 200`.
///
/// Generic over num-dual's numbers, so the same code gives `θ` (`f64`), `J` (first-order duals)
/// and `H` (second-order duals). Unlike the generated `θ` it is not wrapped into `(−π, π]`.
#[inline]
pub fn inverse_kinematics<D: DualNum<Primitive = f64> + Copy>(x: D, y: D) -> [D; 3] {
    // Three explicit calls: `CHAINS.map` goes through `array::try_map`, which LLVM does not
    // always inline, and a call per pose would be an unfair handicap.
    #[inline(always)]
    fn angle<D: DualNum<Primitive = f64> + Copy>(c: &Chain, x: D, y: D) -> D {
        let dx = x - c.base[0];
        let dy = y - c.base[1];
        let dd = dx * dx + dy * dy;
        let d = dd.sqrt();
        let cos_alpha =
            (dd + (c.proximal * c.proximal - c.distal * c.distal)) / (d * (2.0 * c.proximal));
        (dy / (d + dx)).atan() * 2.0 + cos_alpha.acos() * c.sigma
    }
    [angle(&CHAINS[0], x, y), angle(&CHAINS[1], x, y), angle(&CHAINS[2], x, y)]
}

/// [`inverse_kinematics`] in `f64` on a pose vector.
#[inline]
pub fn inverse_kinematics_f64(x: &Vector2<f64>) -> [f64; 3] {
    inverse_kinematics(x.x, x.y)
}

/// `J` the way a careful person writes it with nalgebra from docs/model.md §3: `B_i` from `D_i²`
/// only (`along_i / D_i = (a_i² − b_i² + D_i²) / (2 D_i²)`, `h_i / D_i = sqrt(a_i² / D_i² −
/// (along_i / D_i)²)`), then `s_i = (C − B_i) / b_i`, `r_i = cross(B_i − A_i, s_i)` and the row
/// `s_iᵀ / r_i`. Per chain one square root and two divisions (`1/D_i²`, `1/r_i`; `1/b_i` folds).
#[inline]
pub fn jacobian(x: &Vector2<f64>) -> Matrix3x2<f64> {
    #[inline(always)]
    fn row(c: &Chain, x: &Vector2<f64>) -> RowVector2<f64> {
        let d = x - Vector2::from(c.base);
        let inv_dd = 1.0 / d.norm_squared();
        let (a2, b2) = (c.proximal * c.proximal, c.distal * c.distal);
        let along = 0.5 + 0.5 * (a2 - b2) * inv_dd;
        let height = (a2 * inv_dd - along * along).sqrt();
        let ab = d * along + Vector2::new(-d.y, d.x) * (c.sigma * height); // B − A
        let s = (d - ab) * (1.0 / c.distal); // (C − B) / b
        let r = ab.x * s.y - ab.y * s.x;
        s.transpose() / r
    }
    Matrix3x2::from_rows(&[row(&CHAINS[0], x), row(&CHAINS[1], x), row(&CHAINS[2], x)])
}

/// `J` with the algebra done by hand to one division and one square root per chain: with
/// `Q_i = a_i² D_i² − ((D_i² + a_i² − b_i²) / 2)²` (so `h_i D_i = sqrt(Q_i)`),
/// `r_i = −σ_i sqrt(Q_i) / b_i` and
/// `J_i = −σ_i [((D_i² − a_i² + b_i²) / 2) d_iᵀ − σ_i sqrt(Q_i) perp(d_i)ᵀ] / (D_i² sqrt(Q_i))`.
/// The floor the generator's division sharing can aim at.
#[inline]
pub fn jacobian_fused(x: &Vector2<f64>) -> Matrix3x2<f64> {
    #[inline(always)]
    fn row(c: &Chain, x: &Vector2<f64>) -> RowVector2<f64> {
        let d = x - Vector2::from(c.base);
        let dd = d.norm_squared();
        let (a2, b2) = (c.proximal * c.proximal, c.distal * c.distal);
        let g = 0.5 * (dd + a2 - b2);
        let q = (a2 * dd - g * g).sqrt();
        let along_c = dd - g; // (D² − a² + b²) / 2
        let w = -c.sigma / (dd * q);
        RowVector2::new(along_c * d.x + c.sigma * q * d.y, along_c * d.y - c.sigma * q * d.x) * w
    }
    Matrix3x2::from_rows(&[row(&CHAINS[0], x), row(&CHAINS[1], x), row(&CHAINS[2], x)])
}
