//! Random but well-posed robots for property tests: a pose first, then each chain placed around
//! it, so every sample is reachable with a chosen interior angle and no rejection is needed.

use kinegen::nalgebra::Vector2;

use crate::robots::{Param3, Param4};

/// One chain's free parameters, each in `[0, 1]` (mapped to physical ranges by [`place`]).
pub type ChainSeed = [f64; 4];

/// Places a chain around the end-effector `c`: `a, b ∈ [100, 300]` mm, interior angle
/// `ψ ∈ [30°, 150°]` (so `|r|/a = sin ψ ≥ 0.5`), base in direction `α ∈ [0, 2π)` from `c`.
/// Returns `(base, a, b)`.
pub fn place(c: Vector2<f64>, seed: ChainSeed) -> ([f64; 2], f64, f64) {
    let a = 100.0 + 200.0 * seed[0];
    let b = 100.0 + 200.0 * seed[1];
    let psi = (30.0 + 120.0 * seed[2]).to_radians();
    let alpha = 2.0 * core::f64::consts::PI * seed[3];
    // Law of cosines at B: |C − A|² = a² + b² − 2ab cos ψ.
    let d = (a * a + b * b - 2.0 * a * b * psi.cos()).sqrt();
    ([c.x - d * alpha.cos(), c.y - d * alpha.sin()], a, b)
}

/// A [`Param3`] whose chains all reach `c` well away from singularities.
pub fn param3(c: Vector2<f64>, seeds: [ChainSeed; 3]) -> Param3 {
    let mut r = Param3 { base: [[0.0; 2]; 3], a: [0.0; 3], b: [0.0; 3] };
    for (i, s) in seeds.into_iter().enumerate() {
        (r.base[i], r.a[i], r.b[i]) = place(c, s);
    }
    r
}

/// A [`Param4`] whose chains all reach `c` well away from singularities.
pub fn param4(c: Vector2<f64>, seeds: [ChainSeed; 4]) -> Param4 {
    let mut r = Param4 { base: [[0.0; 2]; 4], a: [0.0; 4], b: [0.0; 4] };
    for (i, s) in seeds.into_iter().enumerate() {
        (r.base[i], r.a[i], r.b[i]) = place(c, s);
    }
    r
}

/// A pose-robot chain seed: the [`ChainSeed`] of [`place`] plus the attachment point `c_i`
/// (each coordinate in `[0, 1]`, mapped to `[−80, 80]` mm).
pub type PoseChainSeed = (ChainSeed, [f64; 2]);

/// Places pose-robot chains around the platform pose `x = (x, y, γ)`: each chain's base is put
/// by [`place`] around its own attachment point `P_i = C + R(γ) c_i`, so every chain reaches
/// with an interior angle in `[30°, 150°]`. Returns `(bases, a, b, c)`.
#[allow(clippy::type_complexity)]
pub fn place_pose<const N: usize>(
    x: kinegen::nalgebra::Vector3<f64>,
    seeds: [PoseChainSeed; N],
) -> ([[f64; 2]; N], [f64; N], [f64; N], [[f64; 2]; N]) {
    let (mut base, mut a, mut b, mut c) = ([[0.0; 2]; N], [0.0; N], [0.0; N], [[0.0; 2]; N]);
    let (sg, cg) = x.z.sin_cos();
    for (i, (seed, attach)) in seeds.into_iter().enumerate() {
        c[i] = [160.0 * attach[0] - 80.0, 160.0 * attach[1] - 80.0];
        let p = Vector2::new(x.x + cg * c[i][0] - sg * c[i][1], x.y + sg * c[i][0] + cg * c[i][1]);
        (base[i], a[i], b[i]) = place(p, seed);
    }
    (base, a, b, c)
}

/// SplitMix64: a few lines of deterministic randomness for soaks that draw many poses without
/// proptest's shrinking machinery.
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next 64 random bits.
    pub fn bits(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// The next value in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        (self.bits() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A fair coin.
    pub fn coin(&mut self) -> bool {
        self.bits() >> 63 == 1
    }

    /// `10^U(lo, hi)`: log-uniform between `10^lo` and `10^hi`.
    pub fn log(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(self.range(lo, hi))
    }

    /// Uniform in `0..n` (`n ≥ 1`).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.unit() * n as f64) as usize).min(n - 1)
    }

    /// The next value in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}
