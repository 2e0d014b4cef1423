//! The generated methods of `ParallelRobot` for every implementation that is not generated code:
//! [`parallel_robot_methods!`](crate::parallel_robot_methods), written by `build.rs` from the
//! generator's method table (`kinegen_codegen`'s `METHODS`), expands to their signatures with
//! one-line bodies `$call!(self, name, shape, arguments…)`, and the caller's `$call` macro says
//! what a body does (run a tape, forward to another robot). [`index`] finds a method in the
//! table at compile time, [`decode`] turns a method's flat outputs into its return value, and the
//! tests check that the macro's signatures are the trait's.

use kinegen_codegen::internals::generate::METHODS;

/// The position of the method `name` in the generator's method table. Evaluated in a `const`,
/// so a name the table lacks is a compile error.
pub const fn index(name: &str) -> usize {
    let mut i = 0;
    while i < METHODS.len() {
        if same(METHODS[i].name.as_bytes(), name.as_bytes()) {
            return i;
        }
        i += 1;
    }
    panic!("not a generated method")
}

const fn same(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// A method's flat outputs (in the table's order: vectors element by element, matrices
/// row-major, slices one after another) as its return value, one function per return shape of
/// the table, named after it in snake case.
pub mod decode {
    use kinegen::nalgebra::{SMatrix, SVector};
    use kinegen::Real;

    /// `SVector<T, K>` from `K` outputs.
    pub fn vector<T: Real, const K: usize>(out: &[T]) -> SVector<T, K> {
        SVector::from_column_slice(&out[..K])
    }

    /// A pose or a wrench, `SVector<T, M>`.
    pub fn pose<T: Real, const K: usize>(out: &[T]) -> SVector<T, K> {
        vector(out)
    }

    /// `[SVector<T, D>; K]` from `D` outputs per chain.
    pub fn points<T: Real, const K: usize, const D: usize>(out: &[T]) -> [SVector<T, D>; K] {
        std::array::from_fn(|i| SVector::from_column_slice(&out[i * D..(i + 1) * D]))
    }

    /// Each distal line's three Plücker coordinates, `[SVector<T, 3>; N]`.
    pub fn lines<T: Real, const K: usize>(out: &[T]) -> [SVector<T, 3>; K] {
        points(out)
    }

    /// An `R×C` matrix from row-major outputs.
    pub fn matrix<T: Real, const R: usize, const C: usize>(out: &[T]) -> SMatrix<T, R, C> {
        SMatrix::from_fn(|r, c| out[r * C + c])
    }

    /// The `M×M` matrix of the stiffness and the mass matrix, row-major.
    pub fn square<T: Real, const R: usize, const C: usize>(out: &[T]) -> SMatrix<T, R, C> {
        matrix(out)
    }

    /// `S` matrices one after another, each row-major.
    pub fn slices<T: Real, const R: usize, const C: usize, const S: usize>(
        out: &[T],
    ) -> [SMatrix<T, R, C>; S] {
        std::array::from_fn(|s| matrix(&out[s * R * C..]))
    }

    /// A matrix, then its slices.
    #[allow(clippy::type_complexity)]
    pub fn matrix_and_slices<T: Real, const R: usize, const C: usize, const S: usize>(
        out: &[T],
    ) -> (SMatrix<T, R, C>, [SMatrix<T, R, C>; S]) {
        (matrix(out), slices(&out[R * C..]))
    }

    /// One number.
    pub fn scalar<T: Real>(out: &[T]) -> T {
        out[0]
    }
}

#[cfg(test)]
mod tests {
    use kinegen_codegen::internals::generate::METHODS;

    // The macro's signatures against the trait's are checked by the method-table test of the
    // integration tests, beside the generated impl's.

    #[test]
    fn index_finds_every_method_in_the_table() {
        for (i, m) in METHODS.iter().enumerate() {
            assert_eq!(super::index(m.name), i);
        }
        const J: usize = super::index("jacobian");
        assert_eq!(METHODS[J].name, "jacobian");
    }
}
