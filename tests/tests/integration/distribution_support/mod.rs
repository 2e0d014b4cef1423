//! Helpers shared by the distribution test files (`crate::distribution_support`): double-double
//! arithmetic for oracles that must be far more accurate than `f64`, the exact residual of
//! `Jᵀτ = W`, a deterministic random source and the five-bar robot (`N = M = 2`).
//!
//! The double-double type is written here from the textbook algorithms (Dekker, Knuth; the
//! "QD" library's formulas), independently of the runtime's residual check.

#![allow(dead_code)]

use kinegen::nalgebra::{SMatrix, SVector};
use kinegen::Robot;

/// A double-double number `hi + lo` with `|lo| ≤ ulp(hi)/2`: about 106 significand bits.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Dd {
    pub hi: f64,
    pub lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let v = s - a;
    (s, (a - (s - v)) + (b - v))
}

fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

impl Dd {
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };

    pub fn new(v: f64) -> Dd {
        Dd { hi: v, lo: 0.0 }
    }

    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    pub fn abs(self) -> Dd {
        if self.hi < 0.0 || (self.hi == 0.0 && self.lo < 0.0) {
            -self
        } else {
            self
        }
    }

    /// The square root, to double-double accuracy (one Newton step from the `f64` root).
    pub fn sqrt(self) -> Dd {
        if self.hi <= 0.0 {
            return Dd::new(self.hi.max(0.0).sqrt());
        }
        let x = self.hi.sqrt();
        let xd = Dd::new(x);
        // x + (a − x²) / (2x)
        xd + (self - xd * xd) / Dd::new(2.0 * x)
    }
}

impl std::ops::Add for Dd {
    type Output = Dd;
    fn add(self, b: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }
}

impl std::ops::Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd { hi: -self.hi, lo: -self.lo }
    }
}

impl std::ops::Sub for Dd {
    type Output = Dd;
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}

impl std::ops::Mul for Dd {
    type Output = Dd;
    fn mul(self, b: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, b.hi);
        let e = e + (self.hi * b.lo + self.lo * b.hi);
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }
}

impl std::ops::Div for Dd {
    type Output = Dd;
    fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        let r = self - b * Dd::new(q1);
        let q2 = r.hi / b.hi;
        let r = r - b * Dd::new(q2);
        let q3 = r.hi / b.hi;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo } + Dd::new(q3)
    }
}

impl PartialOrd for Dd {
    fn partial_cmp(&self, b: &Dd) -> Option<std::cmp::Ordering> {
        (self.hi, self.lo).partial_cmp(&(b.hi, b.lo))
    }
}

/// `‖Jᵀτ − W‖₂` evaluated in double-double: every product of two `f64` is exact there, so this
/// is the exact residual of the given `f64` numbers to a relative `~1e-30` of `Σ|J||τ|`.
pub fn exact_residual<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    tau: &SVector<f64, N>,
    w: &SVector<f64, M>,
) -> f64 {
    let mut sum = Dd::ZERO;
    for p in 0..M {
        let mut r = Dd::new(w[p]);
        for i in 0..N {
            r = r - Dd::new(j[(i, p)]) * Dd::new(tau[i]);
        }
        sum = sum + r * r;
    }
    sum.sqrt().to_f64()
}

/// `‖ |F| + |J|ᵀ|τ| ‖₂`: how large the terms of `Jᵀτ` are (the scale of its rounding).
pub fn amplitude<const N: usize, const M: usize>(
    j: &SMatrix<f64, N, M>,
    tau: &SVector<f64, N>,
    w: &SVector<f64, M>,
) -> f64 {
    SVector::<f64, M>::from_fn(|p, _| {
        w[p].abs() + (0..N).map(|i| (j[(i, p)] * tau[i]).abs()).sum::<f64>()
    })
    .norm()
}

/// The solution of the square system `A x = b` by Gaussian elimination with partial pivoting in
/// double-double.
pub fn dd_solve<const M: usize>(mut a: [[Dd; M]; M], mut b: [Dd; M]) -> [Dd; M] {
    for k in 0..M {
        let p = (k..M).max_by(|&r, &s| a[r][k].abs().partial_cmp(&a[s][k].abs()).unwrap()).unwrap();
        a.swap(k, p);
        b.swap(k, p);
        for r in k + 1..M {
            let factor = a[r][k] / a[k][k];
            let pivot = a[k];
            for (x, p) in a[r].iter_mut().zip(pivot).skip(k) {
                *x = *x - factor * p;
            }
            b[r] = b[r] - factor * b[k];
        }
    }
    let mut x = [Dd::ZERO; M];
    for k in (0..M).rev() {
        let mut acc = b[k];
        for c in k + 1..M {
            acc = acc - a[k][c] * x[c];
        }
        x[k] = acc / a[k][k];
    }
    x
}

/// Deterministic randomness for the soak tests: the crate's one SplitMix64.
// Not every test binary that includes this module draws random cases.
#[allow(unused_imports)]
pub use kinegen_tests::sample::SplitMix as Rng;

/// A five-bar linkage (`N = M = 2`, not redundant): bases 250 mm apart, all links 200 mm, elbows
/// outwards (chain 0 left, chain 1 right of `A_i → C` for `C` above the bases).
#[derive(Robot, Debug, Clone, Copy, Default)]
#[robot(task = "point")]
#[chain(base = [0.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "left")]
#[chain(base = [250.0, 0.0], proximal = 200.0, distal = 200.0, elbow = "right")]
pub struct FiveBar;
