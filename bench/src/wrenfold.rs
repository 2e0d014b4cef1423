//! wrenfold's generated Rust for R0's `J`, `J+H` and `K` (`bench/wrenfold/r0.rs`, made by
//! `bench/wrenfold/gen_r0.py` from docs/model.md §3's formulas as written), behind nalgebra
//! wrappers with the signatures of the generated methods.
//!
//! wrenfold's code reads and writes through the `Span2D` / `OutputSpan2D` traits of its
//! `wrenfold-traits` crate. That crate is not in this workspace's registry snapshot, so the two
//! traits are declared here with the same names and methods, implemented for nalgebra's static
//! matrices (what `wrenfold-traits`' nalgebra feature provides).

use kinegen::nalgebra::{Matrix2, Matrix3x2, SMatrix, Vector2, Vector3};

/// The two traits the generated code names as `wrenfold_traits::…`.
pub mod wrenfold_traits {
    use kinegen::nalgebra::SMatrix;

    /// A read-only `ROWS × COLS` view.
    pub trait Span2D<const ROWS: usize, const COLS: usize> {
        /// The element type.
        type ValueType;
        /// Element `(i, j)`.
        fn get(&self, i: usize, j: usize) -> Self::ValueType;
    }

    /// A writable `ROWS × COLS` view.
    pub trait OutputSpan2D<const ROWS: usize, const COLS: usize> {
        /// The element type.
        type ValueType;
        /// Writes element `(i, j)`.
        fn set(&mut self, i: usize, j: usize, value: Self::ValueType);
    }

    impl<const R: usize, const C: usize> Span2D<R, C> for SMatrix<f64, R, C> {
        type ValueType = f64;
        #[inline(always)]
        fn get(&self, i: usize, j: usize) -> f64 {
            self[(i, j)]
        }
    }

    impl<const R: usize, const C: usize> OutputSpan2D<R, C> for SMatrix<f64, R, C> {
        type ValueType = f64;
        #[inline(always)]
        fn set(&mut self, i: usize, j: usize, value: f64) {
            self[(i, j)] = value;
        }
    }
}

/// The generated functions, untouched (lints of generated code are wrenfold's business).
#[allow(clippy::all, unused_parens, non_snake_case, unused_variables, unused_mut)]
mod generated {
    use super::wrenfold_traits;
    include!("../wrenfold/r0.rs");
}

/// `J` (1/mm) at `x` (mm).
#[inline]
pub fn jacobian(x: &Vector2<f64>) -> Matrix3x2<f64> {
    let mut j = Matrix3x2::zeros();
    generated::r0_jacobian(x, &mut j);
    j
}

/// `J` and `H_k = ∂J/∂x_k` (1/mm²) at `x` (mm).
#[inline]
pub fn jacobian_and_hessian(x: &Vector2<f64>) -> (Matrix3x2<f64>, [Matrix3x2<f64>; 2]) {
    let mut j = Matrix3x2::zeros();
    let mut h: [SMatrix<f64, 3, 2>; 2] = [Matrix3x2::zeros(); 2];
    let [hx, hy] = &mut h;
    generated::r0_jacobian_and_hessian(x, &mut j, hx, hy);
    (j, h)
}

/// `K` (N/mm) at `x` (mm) for torques `tau` (N·mm) and stiffnesses `k` (N·mm/rad).
#[inline]
pub fn stiffness(x: &Vector2<f64>, tau: &Vector3<f64>, k: &Vector3<f64>) -> Matrix2<f64> {
    let mut out = Matrix2::zeros();
    generated::r0_stiffness(x, tau, k, &mut out);
    out
}
