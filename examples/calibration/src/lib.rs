//! Shared pieces of the two examples: R0 with its geometry as parameters, and a small
//! deterministic random source (the examples print the same numbers on every run).

use kinegen::Robot;

/// R0 (bases of an equilateral triangle of side 400 mm, links of 200 mm, elbows left) with every
/// base coordinate and link length read from the value, so `Parameterized` sees them all.
#[derive(Robot, Debug, Clone, Copy, PartialEq)]
#[robot(task = "point", parameterized = "required")]
#[chain(base = self.base[0], proximal = self.a[0], distal = self.b[0], elbow = "left")]
#[chain(base = self.base[1], proximal = self.a[1], distal = self.b[1], elbow = "left")]
#[chain(base = self.base[2], proximal = self.a[2], distal = self.b[2], elbow = "left")]
pub struct Arm {
    /// Base joints `A_i` (mm).
    pub base: [[f64; 2]; 3],
    /// Proximal lengths `a_i` (mm).
    pub a: [f64; 3],
    /// Distal lengths `b_i` (mm).
    pub b: [f64; 3],
}

impl Arm {
    /// R0 as drawn.
    pub fn nominal() -> Self {
        Arm {
            base: [[0.0, 0.0], [400.0, 0.0], [200.0, 346.410_161_513_775_45]],
            a: [200.0; 3],
            b: [200.0; 3],
        }
    }
}

/// R0's base centroid (mm), the centre of the workspace used here.
pub const CENTROID: [f64; 2] = [200.0, 115.470_053_837_925_15];

/// xorshift64*: uniform and normal draws for the simulation.
pub struct Random(pub u64);

impl Random {
    /// Uniform in `[0, 1)`.
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.unit().max(1e-300), self.unit());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}
